# Seven more seeds (3-9) for the four headline cells on which the paper's claims split at three
# seeds: the inversion on Walker2d P-RN (PPO against TD3) and the multi-step gain on Hopper P-RN
# (MTD3(5) against TD3). The headline's settings (500k steps, every other setting the authors'
# default), trained into results/headline beside seeds 0-2 by the headline's build (abdd8bf):
# 4 cells x 7 seeds = 28 runs, about 12 core-hours on this machine. The Hopper pair comes first,
# so that one claim reaches ten seeds before the other.
#   scripts/sweep config/experiments/headline_seeds.yaml --out results/headline --jobs 1
description: >
  Seeds 3-9 of Hopper P-RN TD3 and MTD3(5) and Walker2d P-RN PPO and TD3; 500k steps, the
  headline's settings.
base:
  steps: 500000
  variant: rn
axes:
  cell:
    - {name: hopper_rn_td3, set: {task: hopper, algo: td3}}
    - {name: hopper_rn_mtd3_5, set: {task: hopper, algo: mtd3, n: 5}}
    - {name: walker2d_rn_ppo, set: {task: walker2d, algo: ppo}}
    - {name: walker2d_rn_td3, set: {task: walker2d, algo: td3}}
seeds: [3, 4, 5, 6, 7, 8, 9]
# The two claims on which ten seeds left the headline undecided, declared before seeds 10 and on:
# the final figure primary, the maximum secondary, one family (Welch's test, Holm's correction).
# `sweep --until-decided` adds seeds in blocks of five to the cells of the claims still `not
# shown`, up to 25 seeds a cell, alpha split over the four planned looks (10, 15, 20, 25 seeds).
claims:
  seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  families:
    split: {test: welch, alpha: 0.05, correction: holm, smallest_effect: {return: 200}}
  sequential: {block: 5, cap: 25}
  list:
    - {name: walker2d_ppo_over_td3_final, better: walker2d_rn_ppo, than: walker2d_rn_td3, figure: final,
       sided: one, family: split}
    - {name: hopper_mtd3_5_over_td3_final, better: hopper_rn_mtd3_5, than: hopper_rn_td3, figure: final,
       sided: one, family: split}
    - {name: walker2d_ppo_over_td3_max, better: walker2d_rn_ppo, than: walker2d_rn_td3, figure: max,
       sided: one, family: split}
    - {name: hopper_mtd3_5_over_td3_max, better: hopper_rn_mtd3_5, than: hopper_rn_td3, figure: max,
       sided: one, family: split}

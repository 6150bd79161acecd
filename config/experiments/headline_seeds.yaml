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

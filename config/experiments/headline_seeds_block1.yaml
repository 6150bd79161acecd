# The first block of seeds added to the two headline claims that ten seeds left undecided
# (Walker2d P-RN PPO against TD3, Hopper P-RN MTD3(5) against TD3): seeds 10-14 of the four
# cells, the headline's settings, trained into results/headline beside seeds 0-9 by the
# headline's build (abdd8bf) from a worktree of its own: 4 cells x 5 seeds = 20 runs.
#   scripts/sweep config/experiments/headline_seeds_block1.yaml --out results/headline --jobs 1 \
#       --train <worktree of abdd8bf>/devel/lib/pomdp_rl/train
# Later blocks are added by `sweep --until-decided` from the claims in headline_seeds.yaml.
description: >
  Seeds 10-14 of Hopper P-RN TD3 and MTD3(5) and Walker2d P-RN PPO and TD3; 500k steps, the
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
seeds: [10, 11, 12, 13, 14]

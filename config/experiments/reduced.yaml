# A reduced reproduction sized for one small machine: the inversion on Hopper and Walker2d with
# random noise, and MTD3(5) against it. 2 tasks x 2 variants x 3 algorithms x 2 seeds = 24 runs of
# 200k steps (a twelfth of the paper's budget, so expect lower returns than its table).
#   rosrun pomdp_rl sweep config/experiments/reduced.yaml --out results/reduced --jobs 2
description: >
  PPO, TD3 and MTD3(5) on the MDP and the random-noise POMDP (sigma=0.1) of Hopper and
  Walker2d; 200k steps, 2 seeds.
base:
  steps: 200000
axes:
  task: [hopper, walker2d]
  variant: [mdp, rn]
  algo:
    - ppo
    - td3
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
seeds: [0, 1]

# Beyond the paper: PPO, TD3 and MTD3(5) under two sensor faults it lacks, quantised encoders
# (qnt) and a drifting bias (bias), alone and together, against the MDP. 2 tasks x 4 variants x
# 3 algorithms x 3 seeds = 72 runs of 1M steps.
#   rosrun pomdp_rl sweep config/experiments/sensor_faults.yaml --out runs/sensor_faults --jobs 2
description: >
  PPO, TD3 and MTD3(5) on Hopper and Walker2d with quantised observations (step 0.05), a drifting
  bias (sigma 0.1, tau 200 steps) and both, against the MDP; 1M steps, 3 seeds.
base:
  steps: 1000000
axes:
  task: [hopper, walker2d]
  variant:
    - mdp
    - {name: qnt, set: {variant: "qnt:step=0.05"}}
    - {name: bias, set: {variant: "bias:sigma=0.1,tau=200"}}
    - {name: qnt_bias, set: {variant: "qnt:step=0.05+bias:sigma=0.1,tau=200"}}
  algo:
    - ppo
    - td3
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
seeds: [0, 1, 2]

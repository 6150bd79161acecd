# Exploration (Hypothesis 4, part 1): TD3 and MTD3(5) with the action noise sigma in
# {0.0001, 0.001, 0.01, 0.1}. The default 0.1 has an empty name, so its runs are paper.yaml's.
# 4 tasks x 5 variants x 2 algorithms x 4 noises x 3 seeds = 480 runs of 2.5M steps.
description: >
  TD3 and MTD3(5) with act_noise 0.0001, 0.001, 0.01 and 0.1 on the MDP and the four POMDP
  versions of Ant, HalfCheetah, Hopper and Walker2d; 2.5M steps, 3 seeds.
base:
  steps: 2500000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [mdp, rv, flk, rn, rsm]
  algo:
    - td3
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
  act_noise:
    - {name: noise0.0001, set: {act_noise: 0.0001}}
    - {name: noise0.001, set: {act_noise: 0.001}}
    - {name: noise0.01, set: {act_noise: 0.01}}
    - {name: "", set: {act_noise: 0.1}}
seeds: [0, 1, 2]

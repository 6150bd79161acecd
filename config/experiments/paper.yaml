# The paper's factorial design (its Table of maximum average returns): 4 tasks x 5 observability
# conditions x 6 algorithms x 3 seeds = 360 runs of 2.5M steps, with the authors' defaults.
#   rosrun pomdp_rl sweep config/experiments/paper.yaml --out runs/paper
description: >
  PPO, TD3, SAC, MTD3(5), MSAC(5) and LSTM-TD3(5) on the MDP and the four POMDP versions
  (remove velocity, flicker p=0.2, random noise sigma=0.1, random sensor missing p=0.1) of
  Ant, HalfCheetah, Hopper and Walker2d; 2.5M steps, 3 seeds.
base:
  steps: 2500000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [mdp, rv, flk, rn, rsm]
  algo:
    - ppo
    - td3
    - sac
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
    - {name: msac_5, set: {algo: msac, n: 5}}
    - {name: lstm_td3_5, set: {algo: lstm_td3, history: 5}}
seeds: [0, 1, 2]

# Every cell of the paper's table at a reduced budget: 4 tasks x 5 observability conditions x
# 6 algorithms x 1 seed = 120 runs. 100k steps per run (a 25th of the paper's 2.5M); LSTM-TD3,
# whose gradient step costs about 9 times TD3's, runs 50k steps. Seed 0 only, so the table has no
# t-tests; it shows which cells learn at this budget and where the paper's ranking holds.
#   rosrun pomdp_rl sweep config/experiments/matrix.yaml --out results/matrix --jobs 2
description: >
  PPO, TD3, SAC, MTD3(5), MSAC(5) and LSTM-TD3(5) on the MDP and the four POMDP versions
  (remove velocity, flicker p=0.2, random noise sigma=0.1, random sensor missing p=0.1) of
  Ant, HalfCheetah, Hopper and Walker2d; 100k steps (LSTM-TD3 50k), seed 0.
base:
  steps: 100000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [mdp, rv, flk, rn, rsm]
  algo:
    - ppo
    - td3
    - sac
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
    - {name: msac_5, set: {algo: msac, n: 5}}
    - {name: lstm_td3_5, set: {algo: lstm_td3, history: 5, steps: 50000}}
seeds: [0]

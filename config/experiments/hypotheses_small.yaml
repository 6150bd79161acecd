# The paper's hypotheses 2-4 on one cell, sized for a 2-core machine: Hopper P-RN (random noise,
# sigma 0.1), seed 0, 100k steps. Beside the five runs of that cell in matrix.yaml (PPO, TD3, SAC,
# MTD3(5), MSAC(5), which this file lists under the same names and settings, so copying their
# folders from results/matrix reuses them), every run the hypotheses need:
#   H2: MTD3(n) and MSAC(n) for n = 2, 3, 4; PPO(R(1), R(1)) and PPO(R(5), R(5));
#   H3: TD3, SAC, MTD3(5) and MSAC(5) learning from avg:5 and sum:5;
#   H4: TD3 and MTD3(5) with act_noise 0.0001, 0.001, 0.01; SAC and MSAC(5) with alpha 0.001,
#       0.01, 0.1; PPO and PPO(R(5), R(5)) with clip 0.5 and 0.99.
# 37 runs (5 reused, 32 to train), about 3 core-hours. Names are those of multistep.yaml,
# ppo_nstep.yaml, accumulated_reward.yaml and the exploration files.
#   cp -r results/matrix/hopper_rn_{ppo,td3,sac,mtd3_5,msac_5}_s0 results/hypotheses_small/
#   rosrun pomdp_rl sweep config/experiments/hypotheses_small.yaml --out results/hypotheses_small
description: >
  Hypotheses 2-4 on Hopper P-RN, seed 0, 100k steps: MTD3(n) and MSAC(n) for n = 2..5, PPO(R(n),
  R(n)) for n = 1 and 5, the rewards avg:5 and sum:5, lower act_noise and alpha, larger PPO clips.
base:
  steps: 100000
axes:
  task: [hopper]
  variant: [rn]
  algo:
    # the matrix's runs of the cell
    - ppo
    - td3
    - sac
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
    - {name: msac_5, set: {algo: msac, n: 5}}
    # H2: the multi-step targets, and PPO's n-step returns
    - {name: mtd3_2, set: {algo: mtd3, n: 2}}
    - {name: mtd3_3, set: {algo: mtd3, n: 3}}
    - {name: mtd3_4, set: {algo: mtd3, n: 4}}
    - {name: msac_2, set: {algo: msac, n: 2}}
    - {name: msac_3, set: {algo: msac, n: 3}}
    - {name: msac_4, set: {algo: msac, n: 4}}
    - {name: ppo_nstep_1, set: {algo: ppo_nstep, n: 1}}
    - {name: ppo_nstep_5, set: {algo: ppo_nstep, n: 5}}
    # H3: the accumulated rewards
    - {name: td3_avg5, set: {algo: td3, reward: "avg:5"}}
    - {name: td3_sum5, set: {algo: td3, reward: "sum:5"}}
    - {name: sac_avg5, set: {algo: sac, reward: "avg:5"}}
    - {name: sac_sum5, set: {algo: sac, reward: "sum:5"}}
    - {name: mtd3_5_avg5, set: {algo: mtd3, n: 5, reward: "avg:5"}}
    - {name: mtd3_5_sum5, set: {algo: mtd3, n: 5, reward: "sum:5"}}
    - {name: msac_5_avg5, set: {algo: msac, n: 5, reward: "avg:5"}}
    - {name: msac_5_sum5, set: {algo: msac, n: 5, reward: "sum:5"}}
    # H4: less exploration for TD3 and SAC, larger clips for PPO
    - {name: td3_noise0.0001, set: {algo: td3, act_noise: 0.0001}}
    - {name: td3_noise0.001, set: {algo: td3, act_noise: 0.001}}
    - {name: td3_noise0.01, set: {algo: td3, act_noise: 0.01}}
    - {name: mtd3_5_noise0.0001, set: {algo: mtd3, n: 5, act_noise: 0.0001}}
    - {name: mtd3_5_noise0.001, set: {algo: mtd3, n: 5, act_noise: 0.001}}
    - {name: mtd3_5_noise0.01, set: {algo: mtd3, n: 5, act_noise: 0.01}}
    - {name: sac_alpha0.001, set: {algo: sac, alpha: 0.001}}
    - {name: sac_alpha0.01, set: {algo: sac, alpha: 0.01}}
    - {name: sac_alpha0.1, set: {algo: sac, alpha: 0.1}}
    - {name: msac_5_alpha0.001, set: {algo: msac, n: 5, alpha: 0.001}}
    - {name: msac_5_alpha0.01, set: {algo: msac, n: 5, alpha: 0.01}}
    - {name: msac_5_alpha0.1, set: {algo: msac, n: 5, alpha: 0.1}}
    - {name: ppo_clip0.5, set: {algo: ppo, clip: 0.5}}
    - {name: ppo_clip0.99, set: {algo: ppo, clip: 0.99}}
    - {name: ppo_nstep_5_clip0.5, set: {algo: ppo_nstep, n: 5, clip: 0.5}}
    - {name: ppo_nstep_5_clip0.99, set: {algo: ppo_nstep, n: 5, clip: 0.99}}
seeds: [0]

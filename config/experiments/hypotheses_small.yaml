# The paper's hypotheses 2-4 on one cell, sized for a 2-core machine: Hopper P-RN (random noise,
# sigma 0.1), seed 0, 100k steps, and H1 on that cell and Hopper's MDP. The eight runs of those
# two cells that matrix.yaml has (PPO, TD3, SAC, MTD3(5), MSAC(5) of P-RN; PPO, TD3 and SAC of the
# MDP, which H1 compares) under the same names and settings, and every run the hypotheses need:
#   H2: MTD3(n) and MSAC(n) for n = 2, 3, 4; PPO(R(1), R(1)) and PPO(R(5), R(5));
#   H3: TD3, SAC, MTD3(5) and MSAC(5) learning from avg:5 and sum:5;
#   H4: TD3 and MTD3(5) with act_noise 0.0001, 0.001, 0.01; SAC and MSAC(5) with alpha 0.001,
#       0.01, 0.1; PPO and PPO(R(5), R(5)) with clip 0.5 and 0.99.
# 40 runs, about 3.5 core-hours, all trained by one build (a study is one build: the matrix's
# folders, of another build, are not copied in; the sweep refuses a tree of two builds). Names are
# those of matrix.yaml, multistep.yaml, ppo_nstep.yaml, accumulated_reward.yaml and the
# exploration files. One axis of bundles, each setting the variant, because the MDP needs three
# of the algorithms only.
#   rosrun pomdp_rl sweep config/experiments/hypotheses_small.yaml --out results/hypotheses_small
description: >
  Hypotheses 2-4 on Hopper P-RN, seed 0, 100k steps: MTD3(n) and MSAC(n) for n = 2..5, PPO(R(n),
  R(n)) for n = 1 and 5, the rewards avg:5 and sum:5, lower act_noise and alpha, larger PPO clips;
  and H1 with Hopper MDP's PPO, TD3 and SAC.
base:
  steps: 100000
axes:
  task: [hopper]
  run:
    # H1's other side: the matrix's runs of Hopper MDP that H1 compares (PPO against TD3 and SAC)
    - {name: mdp_ppo, set: {variant: mdp, algo: ppo}}
    - {name: mdp_td3, set: {variant: mdp, algo: td3}}
    - {name: mdp_sac, set: {variant: mdp, algo: sac}}
    # the matrix's runs of the cell
    - {name: rn_ppo, set: {variant: rn, algo: ppo}}
    - {name: rn_td3, set: {variant: rn, algo: td3}}
    - {name: rn_sac, set: {variant: rn, algo: sac}}
    - {name: rn_mtd3_5, set: {variant: rn, algo: mtd3, n: 5}}
    - {name: rn_msac_5, set: {variant: rn, algo: msac, n: 5}}
    # H2: the multi-step targets, and PPO's n-step returns
    - {name: rn_mtd3_2, set: {variant: rn, algo: mtd3, n: 2}}
    - {name: rn_mtd3_3, set: {variant: rn, algo: mtd3, n: 3}}
    - {name: rn_mtd3_4, set: {variant: rn, algo: mtd3, n: 4}}
    - {name: rn_msac_2, set: {variant: rn, algo: msac, n: 2}}
    - {name: rn_msac_3, set: {variant: rn, algo: msac, n: 3}}
    - {name: rn_msac_4, set: {variant: rn, algo: msac, n: 4}}
    - {name: rn_ppo_nstep_1, set: {variant: rn, algo: ppo_nstep, n: 1}}
    - {name: rn_ppo_nstep_5, set: {variant: rn, algo: ppo_nstep, n: 5}}
    # H3: the accumulated rewards
    - {name: rn_td3_avg5, set: {variant: rn, algo: td3, reward: "avg:5"}}
    - {name: rn_td3_sum5, set: {variant: rn, algo: td3, reward: "sum:5"}}
    - {name: rn_sac_avg5, set: {variant: rn, algo: sac, reward: "avg:5"}}
    - {name: rn_sac_sum5, set: {variant: rn, algo: sac, reward: "sum:5"}}
    - {name: rn_mtd3_5_avg5, set: {variant: rn, algo: mtd3, n: 5, reward: "avg:5"}}
    - {name: rn_mtd3_5_sum5, set: {variant: rn, algo: mtd3, n: 5, reward: "sum:5"}}
    - {name: rn_msac_5_avg5, set: {variant: rn, algo: msac, n: 5, reward: "avg:5"}}
    - {name: rn_msac_5_sum5, set: {variant: rn, algo: msac, n: 5, reward: "sum:5"}}
    # H4: less exploration for TD3 and SAC, larger clips for PPO
    - {name: rn_td3_noise0.0001, set: {variant: rn, algo: td3, act_noise: 0.0001}}
    - {name: rn_td3_noise0.001, set: {variant: rn, algo: td3, act_noise: 0.001}}
    - {name: rn_td3_noise0.01, set: {variant: rn, algo: td3, act_noise: 0.01}}
    - {name: rn_mtd3_5_noise0.0001, set: {variant: rn, algo: mtd3, n: 5, act_noise: 0.0001}}
    - {name: rn_mtd3_5_noise0.001, set: {variant: rn, algo: mtd3, n: 5, act_noise: 0.001}}
    - {name: rn_mtd3_5_noise0.01, set: {variant: rn, algo: mtd3, n: 5, act_noise: 0.01}}
    - {name: rn_sac_alpha0.001, set: {variant: rn, algo: sac, alpha: 0.001}}
    - {name: rn_sac_alpha0.01, set: {variant: rn, algo: sac, alpha: 0.01}}
    - {name: rn_sac_alpha0.1, set: {variant: rn, algo: sac, alpha: 0.1}}
    - {name: rn_msac_5_alpha0.001, set: {variant: rn, algo: msac, n: 5, alpha: 0.001}}
    - {name: rn_msac_5_alpha0.01, set: {variant: rn, algo: msac, n: 5, alpha: 0.01}}
    - {name: rn_msac_5_alpha0.1, set: {variant: rn, algo: msac, n: 5, alpha: 0.1}}
    - {name: rn_ppo_clip0.5, set: {variant: rn, algo: ppo, clip: 0.5}}
    - {name: rn_ppo_clip0.99, set: {variant: rn, algo: ppo, clip: 0.99}}
    - {name: rn_ppo_nstep_5_clip0.5, set: {variant: rn, algo: ppo_nstep, n: 5, clip: 0.5}}
    - {name: rn_ppo_nstep_5_clip0.99, set: {variant: rn, algo: ppo_nstep, n: 5, clip: 0.99}}
seeds: [0]

# The paper's headline cells at a fifth of its budget with its three seeds: Hopper and Walker2d,
# fully observed and under random noise (P-RN, sigma 0.1), PPO against TD3 and SAC, and the
# multi-step forms MTD3(5) and MSAC(5): 2 tasks x 2 variants x 5 algorithms x 3 seeds = 60 runs of
# 500k steps (2.5M in the paper), every other setting the authors' default. About 20 core-hours
# on this machine. The Walker2d P-RN TD3 and MTD3(5) runs, which the paper's coverage figures
# (Figs. 7-8) are made from, keep a record of every 10th training step (record.f32.gz); they
# come first in the file's order, so a sweep trains them first.
#   rosrun pomdp_rl sweep config/experiments/headline.yaml --out results/headline --jobs 2
description: >
  PPO, TD3, SAC, MTD3(5) and MSAC(5) on Hopper and Walker2d, MDP and random noise (sigma 0.1);
  500k steps, seeds 0, 1 and 2; the Walker2d P-RN TD3 and MTD3(5) runs record every 10th step.
base:
  steps: 500000
axes:
  task: [walker2d, hopper]
  variant: [rn, mdp]
  algo:
    - td3
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
    - ppo
    - sac
    - {name: msac_5, set: {algo: msac, n: 5}}
seeds: [0, 1, 2]
where:
  - match: {task: walker2d, variant: rn, algo: [td3, mtd3_5]}
    set: {record_every: 10}
# The paper's claims on these cells, by its figure (the maximum), at this design's three seeds:
# the inversion (PPO above TD3 and SAC under noise), the MDP order (TD3 and SAC above PPO) and the
# multi-step gain (MTD3(5) above TD3, MSAC(5) above SAC under noise), on both tasks; one family,
# Welch's test, Holm's correction.
claims:
  families:
    paper: {test: welch, alpha: 0.05, correction: holm, smallest_effect: {return: 200}}
  list:
    - {name: walker2d_rn_ppo_over_td3, better: walker2d_rn_ppo, than: walker2d_rn_td3, figure: max, sided: one, family: paper}
    - {name: walker2d_rn_ppo_over_sac, better: walker2d_rn_ppo, than: walker2d_rn_sac, figure: max, sided: one, family: paper}
    - {name: walker2d_mdp_td3_over_ppo, better: walker2d_mdp_td3, than: walker2d_mdp_ppo, figure: max, sided: one, family: paper}
    - {name: walker2d_mdp_sac_over_ppo, better: walker2d_mdp_sac, than: walker2d_mdp_ppo, figure: max, sided: one, family: paper}
    - {name: walker2d_rn_mtd3_5_over_td3, better: walker2d_rn_mtd3_5, than: walker2d_rn_td3, figure: max, sided: one, family: paper}
    - {name: walker2d_rn_msac_5_over_sac, better: walker2d_rn_msac_5, than: walker2d_rn_sac, figure: max, sided: one, family: paper}
    - {name: hopper_rn_ppo_over_td3, better: hopper_rn_ppo, than: hopper_rn_td3, figure: max, sided: one, family: paper}
    - {name: hopper_rn_ppo_over_sac, better: hopper_rn_ppo, than: hopper_rn_sac, figure: max, sided: one, family: paper}
    - {name: hopper_mdp_td3_over_ppo, better: hopper_mdp_td3, than: hopper_mdp_ppo, figure: max, sided: one, family: paper}
    - {name: hopper_mdp_sac_over_ppo, better: hopper_mdp_sac, than: hopper_mdp_ppo, figure: max, sided: one, family: paper}
    - {name: hopper_rn_mtd3_5_over_td3, better: hopper_rn_mtd3_5, than: hopper_rn_td3, figure: max, sided: one, family: paper}
    - {name: hopper_rn_msac_5_over_sac, better: hopper_rn_msac_5, than: hopper_rn_sac, figure: max, sided: one, family: paper}

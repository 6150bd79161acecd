# Does a classical estimator close the gap that multi-step targets close? TD3 with an agent-side
# observer (docs/observers.md) on the headline's cells, the headline's settings (500k steps, every
# other setting the authors' default), seeds 0-2, one worktree build:
# - P-RN (sigma 0.1), Hopper and Walker2d: TD3 with a stack of the last four observations, and TD3
#   with the Kalman filter, r = 0.1^2 (the noise's variance) and q = 0.001 (the reasoning is in
#   results/observers/README.md); against the headline's TD3, MTD3(5) and PPO cells: 12 runs;
# - RV, Hopper: TD3, TD3 with finite differences of the positions (dt = 0.008 s, Hopper's control
#   period), MTD3(5) and PPO: 12 runs.
# 24 runs, about 9 core-hours on this machine.
#   rosrun pomdp_rl sweep config/experiments/observers.yaml --out results/observers --jobs 2
description: >
  TD3 with stack:4 and with kf:q=0.001,r=0.01 on Hopper and Walker2d P-RN; TD3, TD3 with
  fd:dt=0.008, MTD3(5) and PPO on Hopper RV; 500k steps, seeds 0, 1 and 2.
base:
  steps: 500000
axes:
  cell:
    - {name: hopper_rn_td3_stack4, set: {task: hopper, variant: rn, algo: td3, observer: 'stack:4'}}
    - {name: hopper_rn_td3_kf, set: {task: hopper, variant: rn, algo: td3, observer: 'kf:q=0.001,r=0.01'}}
    - {name: walker2d_rn_td3_stack4, set: {task: walker2d, variant: rn, algo: td3, observer: 'stack:4'}}
    - {name: walker2d_rn_td3_kf, set: {task: walker2d, variant: rn, algo: td3, observer: 'kf:q=0.001,r=0.01'}}
    - {name: hopper_rv_td3, set: {task: hopper, variant: rv, algo: td3}}
    - {name: hopper_rv_td3_fd, set: {task: hopper, variant: rv, algo: td3, observer: 'fd:dt=0.008'}}
    - {name: hopper_rv_mtd3_5, set: {task: hopper, variant: rv, algo: mtd3, n: 5}}
    - {name: hopper_rv_ppo, set: {task: hopper, variant: rv, algo: ppo}}
seeds: [0, 1, 2]
# Every comparison results/observers/README.md makes: each observer's series against TD3, MTD3(5)
# and PPO of its cell, by the maximum and by the final figure, two-sided (30 claims, one family,
# Welch's test, Holm's correction). The P-RN baselines are the headline's seeds 0-2.
claims:
  trees:
    headline: {path: ../../results/headline, seeds: [0, 1, 2]}
  families:
    observers: {test: welch, alpha: 0.05, correction: holm, smallest_effect: {return: 200}}
  list:
    - {name: hopper_rn_td3_stack4_vs_td3_max, better: hopper_rn_td3_stack4, than: headline/hopper_rn_td3, figure: max, sided: two, family: observers}
    - {name: hopper_rn_td3_stack4_vs_mtd3_5_max, better: hopper_rn_td3_stack4, than: headline/hopper_rn_mtd3_5, figure: max, sided: two, family: observers}
    - {name: hopper_rn_td3_stack4_vs_ppo_max, better: hopper_rn_td3_stack4, than: headline/hopper_rn_ppo, figure: max, sided: two, family: observers}
    - {name: hopper_rn_td3_kf_vs_td3_max, better: hopper_rn_td3_kf, than: headline/hopper_rn_td3, figure: max, sided: two, family: observers}
    - {name: hopper_rn_td3_kf_vs_mtd3_5_max, better: hopper_rn_td3_kf, than: headline/hopper_rn_mtd3_5, figure: max, sided: two, family: observers}
    - {name: hopper_rn_td3_kf_vs_ppo_max, better: hopper_rn_td3_kf, than: headline/hopper_rn_ppo, figure: max, sided: two, family: observers}
    - {name: walker2d_rn_td3_stack4_vs_td3_max, better: walker2d_rn_td3_stack4, than: headline/walker2d_rn_td3, figure: max, sided: two, family: observers}
    - {name: walker2d_rn_td3_stack4_vs_mtd3_5_max, better: walker2d_rn_td3_stack4, than: headline/walker2d_rn_mtd3_5, figure: max, sided: two, family: observers}
    - {name: walker2d_rn_td3_stack4_vs_ppo_max, better: walker2d_rn_td3_stack4, than: headline/walker2d_rn_ppo, figure: max, sided: two, family: observers}
    - {name: walker2d_rn_td3_kf_vs_td3_max, better: walker2d_rn_td3_kf, than: headline/walker2d_rn_td3, figure: max, sided: two, family: observers}
    - {name: walker2d_rn_td3_kf_vs_mtd3_5_max, better: walker2d_rn_td3_kf, than: headline/walker2d_rn_mtd3_5, figure: max, sided: two, family: observers}
    - {name: walker2d_rn_td3_kf_vs_ppo_max, better: walker2d_rn_td3_kf, than: headline/walker2d_rn_ppo, figure: max, sided: two, family: observers}
    - {name: hopper_rv_td3_fd_vs_td3_max, better: hopper_rv_td3_fd, than: hopper_rv_td3, figure: max, sided: two, family: observers}
    - {name: hopper_rv_td3_fd_vs_mtd3_5_max, better: hopper_rv_td3_fd, than: hopper_rv_mtd3_5, figure: max, sided: two, family: observers}
    - {name: hopper_rv_td3_fd_vs_ppo_max, better: hopper_rv_td3_fd, than: hopper_rv_ppo, figure: max, sided: two, family: observers}
    - {name: hopper_rn_td3_stack4_vs_td3_final, better: hopper_rn_td3_stack4, than: headline/hopper_rn_td3, figure: final, sided: two, family: observers}
    - {name: hopper_rn_td3_stack4_vs_mtd3_5_final, better: hopper_rn_td3_stack4, than: headline/hopper_rn_mtd3_5, figure: final, sided: two, family: observers}
    - {name: hopper_rn_td3_stack4_vs_ppo_final, better: hopper_rn_td3_stack4, than: headline/hopper_rn_ppo, figure: final, sided: two, family: observers}
    - {name: hopper_rn_td3_kf_vs_td3_final, better: hopper_rn_td3_kf, than: headline/hopper_rn_td3, figure: final, sided: two, family: observers}
    - {name: hopper_rn_td3_kf_vs_mtd3_5_final, better: hopper_rn_td3_kf, than: headline/hopper_rn_mtd3_5, figure: final, sided: two, family: observers}
    - {name: hopper_rn_td3_kf_vs_ppo_final, better: hopper_rn_td3_kf, than: headline/hopper_rn_ppo, figure: final, sided: two, family: observers}
    - {name: walker2d_rn_td3_stack4_vs_td3_final, better: walker2d_rn_td3_stack4, than: headline/walker2d_rn_td3, figure: final, sided: two, family: observers}
    - {name: walker2d_rn_td3_stack4_vs_mtd3_5_final, better: walker2d_rn_td3_stack4, than: headline/walker2d_rn_mtd3_5, figure: final, sided: two, family: observers}
    - {name: walker2d_rn_td3_stack4_vs_ppo_final, better: walker2d_rn_td3_stack4, than: headline/walker2d_rn_ppo, figure: final, sided: two, family: observers}
    - {name: walker2d_rn_td3_kf_vs_td3_final, better: walker2d_rn_td3_kf, than: headline/walker2d_rn_td3, figure: final, sided: two, family: observers}
    - {name: walker2d_rn_td3_kf_vs_mtd3_5_final, better: walker2d_rn_td3_kf, than: headline/walker2d_rn_mtd3_5, figure: final, sided: two, family: observers}
    - {name: walker2d_rn_td3_kf_vs_ppo_final, better: walker2d_rn_td3_kf, than: headline/walker2d_rn_ppo, figure: final, sided: two, family: observers}
    - {name: hopper_rv_td3_fd_vs_td3_final, better: hopper_rv_td3_fd, than: hopper_rv_td3, figure: final, sided: two, family: observers}
    - {name: hopper_rv_td3_fd_vs_mtd3_5_final, better: hopper_rv_td3_fd, than: hopper_rv_mtd3_5, figure: final, sided: two, family: observers}
    - {name: hopper_rv_td3_fd_vs_ppo_final, better: hopper_rv_td3_fd, than: hopper_rv_ppo, figure: final, sided: two, family: observers}

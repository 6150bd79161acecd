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

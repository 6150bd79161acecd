# A minute's check of the machinery: TD3 and PPO on InvertedPendulum, MDP and random noise,
# 2 seeds x 6000 steps (start_steps and PPO's epoch shortened to fit the budget).
#   rosrun pomdp_rl sweep config/experiments/smoke.yaml --out runs/smoke --jobs 2
#   rosrun pomdp_rl report runs/smoke --out runs/smoke/report
description: TD3 and PPO on the MDP and random-noise InvertedPendulum, 6000 steps, 2 seeds.
base:
  steps: 6000
  eval_every: 1000
axes:
  task: [inverted_pendulum]
  variant: [mdp, rn]
  algo:
    - {name: ppo, set: {algo: ppo, steps_per_epoch: 1000}}
    - {name: td3, set: {algo: td3, start_steps: 1000}}
seeds: [0, 1]

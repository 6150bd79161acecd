# Exploration (Hypothesis 4, part 2): PPO and PPO(R(5), R(5)) with the clip ratio epsilon in
# {0.2, 0.5, 0.99}; a larger clip lets the policy move further per update. The default 0.2 has
# an empty name, so its runs are those of paper.yaml and ppo_nstep.yaml.
# 4 tasks x 5 variants x 2 algorithms x 3 clips x 3 seeds = 360 runs of 2.5M steps.
description: >
  PPO and PPO(R(5), R(5)) with clip 0.2, 0.5 and 0.99 on the MDP and the four POMDP versions of
  Ant, HalfCheetah, Hopper and Walker2d; 2.5M steps, 3 seeds.
base:
  steps: 2500000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [mdp, rv, flk, rn, rsm]
  algo:
    - ppo
    - {name: ppo_nstep_5, set: {algo: ppo_nstep, n: 5}}
  clip:
    - {name: "", set: {clip: 0.2}}
    - {name: clip0.5, set: {clip: 0.5}}
    - {name: clip0.99, set: {clip: 0.99}}
seeds: [0, 1, 2]

# Exploration (Hypothesis 4, part 1): SAC and MSAC(5) with the entropy coefficient alpha in
# {0.001, 0.01, 0.1, 0.2} (fixed). The default 0.2 has an empty name, so its runs are paper.yaml's.
# 4 tasks x 5 variants x 2 algorithms x 4 alphas x 3 seeds = 480 runs of 2.5M steps.
description: >
  SAC and MSAC(5) with alpha 0.001, 0.01, 0.1 and 0.2 on the MDP and the four POMDP versions of
  Ant, HalfCheetah, Hopper and Walker2d; 2.5M steps, 3 seeds.
base:
  steps: 2500000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [mdp, rv, flk, rn, rsm]
  algo:
    - sac
    - {name: msac_5, set: {algo: msac, n: 5}}
  alpha:
    - {name: alpha0.001, set: {alpha: 0.001}}
    - {name: alpha0.01, set: {alpha: 0.01}}
    - {name: alpha0.1, set: {alpha: 0.1}}
    - {name: "", set: {alpha: 0.2}}
seeds: [0, 1, 2]

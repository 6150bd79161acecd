# PPO(R(n), R(n)) (Hypothesis 2, part 2): the n-step return replaces both the lambda-return of the
# advantage and the value target; n = 1 (one-step bootstrapping) and n = 5 beside the original
# PPO, which keeps its name from paper.yaml. 4 x 5 x 3 x 3 = 180 runs of 2.5M steps.
description: >
  PPO, PPO(R(1), R(1)) and PPO(R(5), R(5)) on the MDP and the four POMDP versions of Ant,
  HalfCheetah, Hopper and Walker2d; 2.5M steps, 3 seeds.
base:
  steps: 2500000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [mdp, rv, flk, rn, rsm]
  algo:
    - ppo
    - {name: ppo_nstep_1, set: {algo: ppo_nstep, n: 1}}
    - {name: ppo_nstep_5, set: {algo: ppo_nstep, n: 5}}
seeds: [0, 1, 2]

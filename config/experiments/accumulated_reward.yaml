# Accumulated reward (Hypothesis 3): TD3, SAC, MTD3(5) and MSAC(5) learning from the mean or the
# sum of the last 5 rewards of the episode (evaluation reports the original reward), on the 16
# POMDPs. Their original-reward runs are paper.yaml's. 4 x 4 x 4 x 2 x 3 = 384 runs of 2.5M steps.
description: >
  TD3, SAC, MTD3(5) and MSAC(5) with the rewards avg:5 and sum:5 on the four POMDP versions of
  Ant, HalfCheetah, Hopper and Walker2d; 2.5M steps, 3 seeds.
base:
  steps: 2500000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [rv, flk, rn, rsm]
  algo:
    - td3
    - sac
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
    - {name: msac_5, set: {algo: msac, n: 5}}
  reward:
    - {name: avg5, set: {reward: "avg:5"}}
    - {name: sum5, set: {reward: "sum:5"}}
seeds: [0, 1, 2]

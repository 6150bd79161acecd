# The multi-step sweep (Hypothesis 2, part 1): MTD3(n) and MSAC(n) for n = 1..5 on the 16 POMDPs.
# n = 1 is plain TD3 and SAC, named as in paper.yaml: with the same --out those runs train once.
# 4 tasks x 4 POMDP variants x 10 algorithms x 3 seeds = 480 runs of 2.5M steps.
description: >
  MTD3(n) and MSAC(n), n = 1..5, on the four POMDP versions of Ant, HalfCheetah, Hopper and
  Walker2d; 2.5M steps, 3 seeds.
base:
  steps: 2500000
axes:
  task: [ant, half_cheetah, hopper, walker2d]
  variant: [rv, flk, rn, rsm]
  algo:
    - td3
    - {name: mtd3_2, set: {algo: mtd3, n: 2}}
    - {name: mtd3_3, set: {algo: mtd3, n: 3}}
    - {name: mtd3_4, set: {algo: mtd3, n: 4}}
    - {name: mtd3_5, set: {algo: mtd3, n: 5}}
    - sac
    - {name: msac_2, set: {algo: msac, n: 2}}
    - {name: msac_3, set: {algo: msac, n: 3}}
    - {name: msac_4, set: {algo: msac, n: 4}}
    - {name: msac_5, set: {algo: msac, n: 5}}
seeds: [0, 1, 2]

# Velocities removed, then the remaining position sensors flicker (a variant the paper lacks).
# Use it as: rosrun pomdp_rl rollout --task hopper --variant config/variants/rv_flicker.yaml
stages:
  - {stage: rv}
  - {stage: flk, p: 0.2}

# Sensor faults the paper lacks: encoders that report in steps of 0.01 and a slowly drifting
# offset on every entry (std 0.05, correlation time 200 steps, drawn anew each episode).
#   rosrun pomdp_rl rollout --task hopper --variant config/variants/encoder_faults.yaml
stages:
  - {stage: qnt, step: 0.01}
  - {stage: bias, sigma: 0.05, tau: 200}

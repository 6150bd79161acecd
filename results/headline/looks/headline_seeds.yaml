- look: 1
  seeds:
  - 0
  - 1
  - 2
  - 3
  - 4
  - 5
  - 6
  - 7
  - 8
  - 9
  added: []
  alpha_per_look: 0.0125
  planned_looks: 4
  boundary: alpha split equally over the planned looks (Bonferroni over looks)
  verdicts:
    walker2d_ppo_over_td3_final:
      verdict: not shown
      p_adjusted: 0.165542
      runs:
      - 10
      - 10
    hopper_mtd3_5_over_td3_final:
      verdict: not shown
      p_adjusted: 0.355025
      runs:
      - 10
      - 10
    walker2d_ppo_over_td3_max:
      verdict: not shown
      p_adjusted: 0.889377
      runs:
      - 10
      - 10
    hopper_mtd3_5_over_td3_max:
      verdict: not shown
      p_adjusted: 0.889377
      runs:
      - 10
      - 10

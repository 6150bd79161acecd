# MTD3(5) on Hopper with random noise (sigma 0.1), the paper's settings at its 2.5M-step budget.
# rosrun pomdp_rl train --config config/train/hopper_rn_mtd3.yaml --out runs/hopper_rn_mtd3_5_s0
task: hopper
variant: rn:sigma=0.1
algo: mtd3
n: 5
seed: 0
steps: 2500000

# A quick check that learning works: TD3 on InvertedPendulum reaches 1000 in about 30k steps
# (about a minute here). start_steps is shortened from the paper's 10000.
# rosrun pomdp_rl train --config config/train/inverted_pendulum_smoke.yaml --out runs/ip_smoke
task: inverted_pendulum
algo: td3
steps: 40000
start_steps: 1000
eval_every: 2000

# InvertedPendulum-v4: a cart-pole, a smoke task not in the paper (Gymnasium's v4 semantics;
# docs/tasks.md).
name: inverted_pendulum
title: InvertedPendulum
description: "InvertedPendulum-v4: a cart-pole (a smoke task, not in the paper)"
model: ../../models/inverted_pendulum.xml
frame_skip: 2
max_episode_steps: 1000
observation:            # 4 entries: qpos, qvel
  qpos: all
  qvel: all
reward:
  - {term: alive, healthy: 1.0}
healthy:
  terminate_when_unhealthy: true
  ranges:
    - {qpos: hinge, above: -0.2, below: 0.2, closed: true}
reset_noise:
  qpos: {uniform: 0.01}
  qvel: {uniform: 0.01}

# Hopper-v4: a planar one-legged hopper (Gymnasium's v4 semantics; docs/tasks.md).
name: hopper
title: Hopper
description: "Hopper-v4: a planar one-legged hopper"
model: ../../models/hopper.xml
frame_skip: 4
max_episode_steps: 1000
observation:            # 11 entries: qpos[1:6], clip(qvel, -10, 10)
  qpos: {from: 1}
  qvel: all
  velocity_clip: 10
forward: {qpos: rootx}
reward:
  - {term: forward, forward_velocity: 1.0}
  - {term: healthy, healthy: 1.0}
  - {term: ctrl_cost, control_cost: 1.0e-3}
healthy:
  terminate_when_unhealthy: true
  ranges:
    - {state: {from: 2}, above: -100, below: 100}   # qpos[2:] and qvel
    - {qpos: rootz, above: 0.7}
    - {qpos: rooty, above: -0.2, below: 0.2}
reset_noise:
  qpos: {uniform: 5.0e-3}
  qvel: {uniform: 5.0e-3}

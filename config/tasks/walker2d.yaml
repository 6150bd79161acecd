# Walker2d-v4: a planar biped (Gymnasium's v4 semantics; docs/tasks.md).
name: walker2d
title: Walker2d
description: "Walker2d-v4: a planar biped"
model: ../../models/walker2d.xml
frame_skip: 4
max_episode_steps: 1000
observation:            # 17 entries: qpos[1:9], clip(qvel, -10, 10)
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
    - {qpos: rootz, above: 0.8, below: 2.0}
    - {qpos: rooty, above: -1.0, below: 1.0}
reset_noise:
  qpos: {uniform: 5.0e-3}
  qvel: {uniform: 5.0e-3}

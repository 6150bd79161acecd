# Ant-v4 without contact forces: a quadruped with a floating torso (Gymnasium's v4 semantics;
# docs/tasks.md).
name: ant
title: Ant
description: "Ant-v4 without contact forces: a quadruped with a floating torso"
model: ../../models/ant.xml
frame_skip: 5
max_episode_steps: 1000
observation:            # 27 entries: qpos[2:15] (x and y hidden), qvel
  qpos: {from: 2}
  qvel: all
forward: {body: torso, axis: x}
reward:
  - {term: forward, forward_velocity: 1.0}
  - {term: healthy, healthy: 1.0}
  - {term: ctrl_cost, control_cost: 0.5}
healthy:
  terminate_when_unhealthy: true
  ranges:
    - {qpos: root.z, above: 0.2, below: 1.0, closed: true}
reset_noise:
  qpos: {uniform: 0.1}
  qvel: {normal: 0.1}

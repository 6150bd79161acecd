# This run's copy of /work/main/robots/planar_quadruped/planar_quadruped.yaml
name: planar_quadruped
title: PlanarQuadruped
description: "A planar quadruped written for pomdp_rl: run forward without turning over"
model: planar_quadruped.xml
frame_skip: 5
max_episode_steps: 1000
observation:
  qpos: {from: 1}
  qvel: all
  velocity_clip: 10
forward: {qpos: rootx}
reward:
  - {term: forward, forward_velocity: 1.0}
  - {term: ctrl_cost, control_cost: 0.1}
healthy:
  terminate_when_unhealthy: true
  ranges:
    - {qpos: rooty, above: -1.0, below: 1.0}
reset_noise:
  qpos: {uniform: 0.05}
  qvel: {normal: 0.05}

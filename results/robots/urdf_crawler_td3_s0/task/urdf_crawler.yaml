# This run's copy of /work/main/robots/urdf_crawler/urdf_crawler.yaml
name: urdf_crawler
title: UrdfCrawler
description: "A planar two-legged crawler given as URDF: move forward without turning over"
model: urdf_crawler.urdf
urdf:
  root: planar
  position: [0, 0, 0.48]
  floor: true
  timestep: 0.005
  actuators:
    - {joint: back_hip, gear: 30, ctrl: [-1, 1]}
    - {joint: back_knee, gear: 20, ctrl: [-1, 1]}
    - {joint: front_hip, gear: 30, ctrl: [-1, 1]}
    - {joint: front_knee, gear: 20, ctrl: [-1, 1]}
frame_skip: 4
max_episode_steps: 1000
observation:
  qpos: {from: 1}
  qvel: all
  velocity_clip: 10
forward: {qpos: rootx}
reward:
  - {term: forward, forward_velocity: 1.0}
  - {term: ctrl_cost, control_cost: 0.05}
healthy:
  terminate_when_unhealthy: true
  ranges:
    - {qpos: rooty, above: -1.0, below: 1.0}
reset_noise:
  qpos: {uniform: 0.02}
  qvel: {uniform: 0.02}

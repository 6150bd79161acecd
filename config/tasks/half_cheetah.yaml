# HalfCheetah-v4: a planar runner that never falls (Gymnasium's v4 semantics; docs/tasks.md).
name: half_cheetah
title: HalfCheetah
description: "HalfCheetah-v4: a planar runner that never falls"
model: ../../models/half_cheetah.xml
frame_skip: 5
max_episode_steps: 1000
observation:            # 17 entries: qpos[1:9], qvel
  qpos: {from: 1}
  qvel: all
forward: {qpos: rootx}
reward:
  - {term: forward, forward_velocity: 1.0}
  - {term: ctrl_cost, control_cost: 0.1}
reset_noise:
  qpos: {uniform: 0.1}
  qvel: {normal: 0.1}

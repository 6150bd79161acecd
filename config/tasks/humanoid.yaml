# Humanoid-v4: a 3D biped with arms (Gymnasium's v4 semantics; docs/tasks.md). v4 has a contact
# cost weight but leaves the term out of the reward; so does this file.
name: humanoid
title: Humanoid
description: "Humanoid-v4: a 3D biped with arms (not in the paper)"
model: ../../models/humanoid.xml
frame_skip: 5
max_episode_steps: 1000
observation:            # 376 entries: qpos[2:24], qvel, cinert, cvel, qfrc_actuator, cfrc_ext
  qpos: {from: 2}
  qvel: all
  data: [cinert, cvel, qfrc_actuator, cfrc_ext]
forward: {center_of_mass: x}
reward:
  - {term: forward, forward_velocity: 1.25}
  - {term: healthy, healthy: 5.0}
  - {term: ctrl_cost, control_cost: 0.1}
healthy:
  terminate_when_unhealthy: true
  ranges:
    - {qpos: root.z, above: 1.0, below: 2.0}
reset_noise:
  qpos: {uniform: 1.0e-2}
  qvel: {uniform: 1.0e-2}

description: >
  Robots of one's own, each a task file over its own model (robots/): a planar quadruped in MJCF
  and a crawler given as URDF, TD3 and PPO for 100k steps each, fully observed.
base:
  steps: 100000
axes:
  task:
    - {name: planar_quadruped, set: {task: ../../robots/planar_quadruped/planar_quadruped.yaml}}
    - {name: urdf_crawler, set: {task: ../../robots/urdf_crawler/urdf_crawler.yaml}}
  algo: [td3, ppo]
seeds: [0]

run_id: 922a70028fe5ea2e
build:
  commit: d9da6b574df4da63d65db379525ac57ef893a0f4
  modified: false
  id: d9da6b574df4
results_format: 2
checkpoint_format: 5
versions:
  mujoco: 2.2.2
  libtorch: 1.13.0
  blas: OpenBLAS 0.3.21 NO_LAPACKE DYNAMIC_ARCH NO_AFFINITY Haswell MAX_THREADS=64
  compiler: GCC 12.2.0
cpu: AMD EPYC
host: vm
command:
  - /work/snap_d9da6b5/train
  - --task
  - robots/planar_quadruped/planar_quadruped.yaml
  - --algo
  - ppo
  - --seed
  - 0
  - --steps
  - 100000
  - --out
  - results/robots/planar_quadruped_ppo_s0
started_utc: 2026-12-22T10:01:07Z
resolved:
  variant: mdp
  reward: original
  model:
    path: task/planar_quadruped.xml
    bytes: 4230
    crc32: 95aa0581

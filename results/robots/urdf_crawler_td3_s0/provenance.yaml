run_id: 58dcd5aa3974d5eb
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
  - robots/urdf_crawler/urdf_crawler.yaml
  - --algo
  - td3
  - --seed
  - 0
  - --steps
  - 100000
  - --out
  - results/robots/urdf_crawler_td3_s0
started_utc: 2026-12-22T10:02:46Z
resolved:
  variant: mdp
  reward: original
  model:
    path: task/urdf_crawler.urdf
    bytes: 2559
    crc32: 18bfb389

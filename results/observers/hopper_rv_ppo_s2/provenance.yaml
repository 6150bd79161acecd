run_id: 48201c453d0e8a93
build:
  commit: 29d1850c23d3d13db24cf6b6b6e7d310150c5463
  modified: false
  id: 29d1850c23d3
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
  - /work/observers/devel/lib/pomdp_rl/train
  - --task
  - hopper
  - --variant
  - rv
  - --algo
  - ppo
  - --seed
  - 2
  - --steps
  - 500000
  - --out
  - results/observers/hopper_rv_ppo_s2
started_utc: 2026-12-22T13:49:00Z
resolved:
  variant: rv
  reward: original
  model:
    path: /work/observers/models/hopper.xml
    bytes: 2547
    crc32: d8e46a28

run_id: 5f065859750a7f7a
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
  - --observer
  - fd:dt=0.008
  - --algo
  - td3
  - --seed
  - 2
  - --steps
  - 500000
  - --out
  - results/observers/hopper_rv_td3_fd_s2
started_utc: 2026-12-22T12:46:21Z
resolved:
  variant: rv
  reward: original
  observer: fd:dt=0.008
  model:
    path: /work/observers/models/hopper.xml
    bytes: 2547
    crc32: d8e46a28

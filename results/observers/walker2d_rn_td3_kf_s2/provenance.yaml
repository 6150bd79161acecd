run_id: 1f4cca6f27844d6a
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
  - walker2d
  - --variant
  - rn
  - --observer
  - kf:q=0.001,r=0.01
  - --algo
  - td3
  - --seed
  - 2
  - --steps
  - 500000
  - --out
  - results/observers/walker2d_rn_td3_kf_s2
started_utc: 2026-12-22T09:39:28Z
resolved:
  variant: rn:sigma=0.1
  reward: original
  observer: kf:q=0.001,r=0.01
  model:
    path: /work/observers/models/walker2d.xml
    bytes: 3549
    crc32: 63d64470

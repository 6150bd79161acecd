#!/usr/bin/python3
# python3 results/observers/kf_q_estimate.py results/headline/walker2d_rn_td3_s0 results/headline/walker2d_rn_mtd3_5_s1
import gzip, sys, numpy as np, yaml
# The per-step variance q of the rate's change (the Kalman filter's constant-velocity model) of
# each true observation entry, estimated from a training record thinned to every L steps: for a
# rate that is a random walk of variance q per step, Var(x_{t+L} - 2 x_t + x_{t-L}) ~ q (2 L^3 / 3).
for run in sys.argv[1:]:
    meta = yaml.safe_load(open(run + "/record.yaml"))
    cols = meta["columns"]; n = len(cols); L = meta["every"]
    a = np.frombuffer(gzip.open(run + "/record.f32.gz").read(), dtype='<f4').reshape(-1, n)
    step, ep = a[:, 0], a[:, 1]
    true = [i for i, c in enumerate(cols) if c.startswith("true/")]
    late = step >= 400000
    ok = (ep[2:] - ep[1:-1] == L) & (ep[1:-1] - ep[:-2] == L) & late[2:]
    qs = {}
    for i in true:
        x = a[:, i].astype(float)
        d2 = (x[2:] - 2 * x[1:-1] + x[:-2])[ok]
        qs[cols[i][5:]] = d2.var() / (2 * L ** 3 / 3)
    print(run, "triples", ok.sum())
    for k, q in qs.items(): print(f"  {k:24s} q ~ {q:.3g}")
    v = np.array(list(qs.values()))
    print(f"  median {np.median(v):.3g}; positions {np.median([q for k,q in qs.items() if k.endswith('.pos')]):.3g}; "
          f"velocities {np.median([q for k,q in qs.items() if k.endswith('.vel')]):.3g}")

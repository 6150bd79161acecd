"""The coverage tool's control (coverage --control): how far apart two runs of different
algorithms are in the observations they visit, against how far apart two runs of one algorithm
are, and a run against itself.

The measure, per window of steps: the observations (--observation: seen, or true) of two sets of
points (two runs, or the even and odd rows of one run) standardised together, and for each point
whether its nearest other point (Euclidean, in the observation's own space, no embedding) belongs
to the other set. The
share of such points is near half for two sets drawn alike and near 0 for two sets that visit
different observations. A low share between the algorithms says something about the algorithms
only if it is lower than the share between runs of one algorithm, which differ in their seed
alone; the test here asks that.
"""

import itertools
import json

import numpy as np
from scipy.spatial import cKDTree
from scipy.stats import permutation_test, rankdata

from .errors import BadInput

SELF = "self split"                     # a run's even rows against its odd rows: the "alike" reference
WITHIN = "within"                       # two runs of one algorithm (other seeds)
BETWEEN_SAME_SEED = "between, same seed"    # two algorithms, one seed: the pairs of Figs. 7-8
BETWEEN_OTHER_SEED = "between, other seed"  # two algorithms, two seeds: differ in what within pairs differ in, and more


def neighbour_shares(a, b):
    """For two sets of points, a (na x dim) and b (nb x dim): the share of a's points whose nearest
    other point is one of b's, and the share of b's whose nearest other point is one of a's.
    Both sets are standardised together (per dimension, over the union), so that no entry weighs
    more for its units. A point's nearest other point leaves out the point itself: runs of one
    seed hold the same rows in their random phase, and there each point's twin at distance 0 in
    the other run is its nearest other point."""
    points = np.concatenate([a, b])
    points = (points - points.mean(axis=0)) / np.maximum(points.std(axis=0), 1e-12)
    in_b = np.r_[np.zeros(len(a), bool), np.ones(len(b), bool)]
    _, index = cKDTree(points).query(points, k=2)  # (n x 2): the point itself (or a twin) and the next
    own = np.arange(len(points))
    nearest = np.where(index[:, 0] == own, index[:, 1], index[:, 0])
    cross = in_b[nearest] != in_b
    return float(cross[:len(a)].mean()), float(cross[len(a):].mean())


def algorithm_of(record):
    """The algorithm a run trained, as the paper names it: TD3, MTD3(5), SAC, MSAC(5), ..."""
    n = int(record.config.get("n", 1) or 1)
    name = str(record.config.get("algo")).upper()
    return f"{name}({n})" if n > 1 else name


def pairs_of(records):
    """Every pair the control compares, as (kind, algorithm label, record a, record b): each run
    against its own split; every two runs of one algorithm; every two runs of different algorithms
    (a of the algorithm given first). Refuses runs that are not of exactly two algorithms, or that
    give no two runs of one algorithm to compare."""
    algorithms = list(dict.fromkeys(algorithm_of(r) for r in records))  # in the order given
    if len(algorithms) != 2:
        counts = ", ".join(f"{a}: {sum(algorithm_of(r) == a for r in records)} runs" for a in algorithms)
        raise BadInput(f"control: give runs of exactly two algorithms to compare ({counts})")
    pairs = [(SELF, algorithm_of(r), r, r) for r in records]
    for a, b in itertools.combinations(records, 2):
        if algorithm_of(a) == algorithm_of(b):
            pairs.append((WITHIN, algorithm_of(a), a, b))
    if not any(kind == WITHIN for kind, *_ in pairs):
        raise BadInput("control: give two or more runs of at least one algorithm (other seeds), so that runs "
                       "of one algorithm can be compared with each other")
    first, second = ([r for r in records if algorithm_of(r) == a] for a in algorithms)
    for a, b in itertools.product(first, second):
        kind = BETWEEN_SAME_SEED if a.config.get("seed") == b.config.get("seed") else BETWEEN_OTHER_SEED
        pairs.append((kind, f"{algorithms[0]} vs {algorithms[1]}", a, b))
    return pairs


def window_points(record, observation, window_steps, w):
    """The record's observations (seen or true) of window w (1-based): steps (w-1) x window_steps
    to w x window_steps - 1, as coverage.py cuts them."""
    window_of = (record.steps // window_steps).astype(int) + 1
    return record.part(observation + "/")[window_of == w]


def pair_shares(a, b, observation, window_steps, windows):
    """Per window, the pair's two shares (a's points with a nearest other point of b, and the
    reverse). A run paired with itself is split into its even and odd rows: interleaved, so both
    halves span the window alike."""
    shares = []
    for w in windows:
        points_a = window_points(a, observation, window_steps, w)
        if a is b:
            shares.append(neighbour_shares(points_a[0::2], points_a[1::2]))
        else:
            shares.append(neighbour_shares(points_a, window_points(b, observation, window_steps, w)))
    return shares


def _rank_sum_of_first(x, y):
    """The Mann-Whitney statistic (as the rank sum of x in x and y together, ties at mid-rank)."""
    return rankdata(np.concatenate([x, y]))[:len(x)].sum()


def separation_p(between, within):
    """One-sided exact Mann-Whitney test: the share of all ways of labelling the pairs (as many
    between as there are) whose between shares rank as low as these or lower, were the labels
    exchangeable. Enumerated whole (ties kept at mid-rank, which scipy's exact U does not do);
    random relabellings, seeded, only past 100,000 ways. With 3 between and 6 within pairs its
    smallest value is 1/84 (all 3 below all 6); with 6 and 6, 1/924."""
    result = permutation_test((np.asarray(between, float), np.asarray(within, float)), _rank_sum_of_first,
                              permutation_type="independent", alternative="less", n_resamples=100000,
                              vectorized=False, random_state=0)
    return float(result.pvalue)


def learning_windows(records, windows, window_steps):
    """The windows that start at or after every run's random phase (start_steps), where the
    algorithms' own actions, not uniform noise, choose what is visited."""
    start = max(int(r.config.get("start_steps", 0) or 0) for r in records)
    return [w for w in windows if (w - 1) * window_steps >= start]


def separation_tests(pairs, windows, learning):
    """For each between kind present: the p-value per window, and overall, on each pair's mean
    share over the learning windows (so that each pair counts once)."""
    within = [p for p in pairs if p["kind"] == WITHIN]
    tests = {}
    for kind in (BETWEEN_SAME_SEED, BETWEEN_OTHER_SEED):
        between = [p for p in pairs if p["kind"] == kind]
        if not between:
            continue
        per_window = [separation_p([p["share"][i] for p in between], [p["share"][i] for p in within])
                      for i in range(len(windows))]
        columns = [windows.index(w) for w in learning]
        overall = None
        if columns:
            mean_between = [float(np.mean([p["share"][i] for i in columns])) for p in between]
            mean_within = [float(np.mean([p["share"][i] for i in columns])) for p in within]
            overall = {"windows": learning, "p": separation_p(mean_between, mean_within),
                       "between_means": mean_between, "within_means": mean_within}
        tests[kind] = {"between": len(between), "within": len(within), "p_per_window": per_window,
                       "overall": overall}
    return tests


def control(records, windows, window_steps, observation, out):
    """Computes every pair's shares per window and the tests, then makes the folder out and writes
    control.json and control.png there; returns 0."""
    pairs = []
    for kind, label, a, b in pairs_of(records):
        shares = pair_shares(a, b, observation, window_steps, windows)
        # The pair's share over both sets' points: the mean of its two directions (the sets are of
        # one size), so a pair has one number that does not depend on which run is named first.
        pairs.append({"kind": kind, "algorithm": label, "runs": [a.name, b.name],
                      "seeds": [a.config.get("seed"), b.config.get("seed")],
                      "share": [(x + y) / 2 for x, y in shares],
                      "share_a": [x for x, _ in shares], "share_b": [y for _, y in shares]})
    learning = learning_windows(records, windows, window_steps)
    tests = separation_tests(pairs, windows, learning)
    summary = {"runs": [str(r.folder) for r in records], "task": records[0].config.get("task"),
               "windows": windows, "window_steps": window_steps, "every": records[0].every,
               "observation": observation, "learning_windows": learning, "pairs": pairs, "tests": tests}
    out.mkdir(parents=True, exist_ok=True)
    (out / "control.json").write_text(json.dumps(summary, indent=2) + "\n")
    from . import coverage_plots
    coverage_plots.control_figure(out / "control.png", summary)
    print(f"coverage: wrote {out / 'control.json'} and {out / 'control.png'} ({len(pairs)} pairs x "
          f"{len(windows)} windows)", flush=True)
    for kind, test in tests.items():
        if test["overall"]:
            print(f"coverage: {kind} below within, over windows {learning[0]}-{learning[-1]}: "
                  f"p = {test['overall']['p']:.4f} ({test['between']} against {test['within']} pairs)", flush=True)
    return 0

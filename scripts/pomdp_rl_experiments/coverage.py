"""coverage: what two or more runs saw and did while they trained, from their training records
(record.f32.gz, written by train --set record_every=N), in the form of the paper's Figs. 7 and 8.

- Fig. 7 (coverage.png): for each window of steps (1-10k, 10k-20k, ...), the observations the
  runs' agents saw and the actions they took, each embedded in 2-D (TriMap; t-SNE with --method
  tsne) jointly over every run and window, so that panels compare: one row of observation panels
  and one of action panels, every run in its colour.
- Fig. 8 (neighbours.png): an observation sampled from the first window; for each run, the
  observations within a radius of it in the embedding (over all windows), the actions taken in
  them (sized by when), and the histogram of the rewards those actions earned.
- The control (--control, control.png and control.json; no embedding): per window, the share of
  points whose nearest other observation belongs to the other run, for two algorithms' runs of one
  seed (the pairs of Figs. 7-8), of other seeds, for runs of one algorithm, and for each run's even
  against its odd rows (the reference for sets visited alike); and whether the share between the
  algorithms is lower than within one (one-sided exact Mann-Whitney U, per window and overall).
"""

import argparse
import gzip
import json
import resource
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from .errors import BAD_INPUT_EXIT_CODE, BadInput
from .results import read_config

DESCRIPTION = __doc__.split("\n\n", 1)[1]
WINDOW = 10000  # the paper's window of steps


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="coverage", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="run folders with a training record (two or more, one task)")
    parser.add_argument("--out", required=True, help="folder for coverage.png, neighbours.png and coverage.json "
                                                     "(with --control: control.png and control.json)")
    parser.add_argument("--control", action="store_true",
                        help="the control of the neighbour shares instead of the embeddings: runs of exactly two "
                             "algorithms, two or more runs (seeds) of at least one")
    parser.add_argument("--windows", default="all",
                        help="the windows of --window steps to show, 1-based and comma-separated (e.g. 1,2,10,15), "
                             "or all (default: all that every run has)")
    parser.add_argument("--window", type=int, default=WINDOW, help=f"steps per window (default {WINDOW}, the paper's)")
    parser.add_argument("--observation", choices=("seen", "true"), default="seen",
                        help="which observation: seen, what the agent saw (default, the paper's replay buffer), "
                             "or true, the task's")
    parser.add_argument("--method", choices=("trimap", "tsne"), default="trimap",
                        help="the embedding: trimap (the paper's) or tsne (scikit-learn), default trimap")
    parser.add_argument("--radius", type=float, default=0.02,
                        help="Fig. 8's neighbourhood, in the embedding's units: its central 98%% spans about 2 "
                             "(default 0.02, 1%% of that; the paper's 2 over a range of about 330 is 0.6%%)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the embedding and of the sampled observation")
    parser.add_argument("--iterations", type=int, default=400, help="TriMap iterations (default 400, the paper's)")
    args = parser.parse_args(argv)
    if len(args.runs) < 2:
        parser.error("runs: give two or more run folders to compare")
    return args


def main(argv=None):
    args = parse_arguments(sys.argv[1:] if argv is None else argv)
    try:
        return coverage(args)
    except BadInput as e:
        print(f"error: {e}", file=sys.stderr)
        return BAD_INPUT_EXIT_CODE


class Record:
    """A run's training record: its config, columns and rows."""

    def __init__(self, folder):
        self.folder = Path(folder)
        header_path = self.folder / "record.yaml"
        if not self.folder.is_dir():
            raise BadInput(f"runs: {self.folder} is not a folder (no such run)")
        if not (self.folder / "config.yaml").is_file():
            raise BadInput(f"runs: {self.folder} is not a run folder (it has no config.yaml)")
        if not header_path.is_file():
            raise BadInput(f"{self.folder}: record_every: the run has no training record (record.yaml); train it "
                           "with --set record_every=N")
        self.config = read_config(self.folder)
        header = yaml.safe_load(header_path.read_text())
        self.columns = header["columns"]
        self.every = int(header["every"])
        data = np.frombuffer(gzip.open(self.folder / header["data"]).read(), dtype="<f4")
        if data.size % len(self.columns):
            raise BadInput(f"{self.folder}: record.f32.gz holds {data.size} values, not rows of "
                           f"{len(self.columns)} columns")
        self.rows = data.reshape(-1, len(self.columns)).astype(np.float64)
        self.name = self.folder.name

    def part(self, prefix):
        return self.rows[:, [i for i, c in enumerate(self.columns) if c.startswith(prefix)]]

    @property
    def steps(self):
        return self.rows[:, 0]

    @property
    def length(self):
        return int(self.steps[-1]) + self.every if len(self.rows) else 0  # the steps the rows stand for


def load_records(folders, observation):
    records = [Record(f) for f in folders]
    tasks = {r.config.get("task") for r in records}
    if len(tasks) > 1:
        raise BadInput("task: the runs are of different tasks (" +
                       ", ".join(f"{r.name}: {r.config.get('task')}" for r in records) + "); compare runs of one task")
    sizes = {r.name: r.part(observation + "/").shape[1] for r in records}
    if len(set(sizes.values())) > 1:
        raise BadInput("observation: the records' observation sizes differ (" +
                       ", ".join(f"{name}: {size}" for name, size in sizes.items()) + ")")
    return records


def chosen_windows(text, window, records):
    available = min(r.length for r in records) // window
    if available < 1:
        short = min(records, key=lambda r: r.length)
        raise BadInput(f"window: {short.name} has {short.length} recorded steps, less than one window of {window}")
    if text == "all":
        return list(range(1, available + 1))
    try:
        windows = [int(w) for w in text.split(",")]
    except ValueError:
        raise BadInput(f"windows: expected all or 1-based window numbers such as 1,2,10, got {text!r}")
    for w in windows:
        if w < 1 or w > available:
            short = min(records, key=lambda r: r.length)
            raise BadInput(f"windows: window {w} (steps {(w - 1) * window + 1}-{w * window}) is beyond "
                           f"{short.name}'s {short.length} recorded steps (windows 1 to {available})")
    return windows


def embed(points, method, seed, iterations):
    if method == "tsne":
        from sklearn.manifold import TSNE
        return TSNE(n_components=2, random_state=seed, init="pca", learning_rate="auto").fit_transform(points)
    from .trimap import trimap
    return trimap(points, seed=seed, n_iters=iterations)


def standardised(points):
    return (points - points.mean(axis=0)) / np.maximum(points.std(axis=0), 1e-12)


def robustly_scaled(embedding):
    """The embedding centred on its median and scaled (both axes alike, so its shape stays) so
    that its central 98% spans about 2: a few far points set neither the scale nor, in the
    figures, the view; and observations and actions can share one panel, as in the paper's Fig. 8."""
    low, high = np.percentile(embedding, [1, 99], axis=0)
    return (embedding - np.median(embedding, axis=0)) / max(float(np.max(high - low)) / 2, 1e-12)


def coverage(args):
    records = load_records(args.runs, args.observation)
    windows = chosen_windows(args.windows, args.window, records)
    out = Path(args.out)
    if args.control:
        from .coverage_control import control
        return control(records, windows, args.window, args.observation, out)
    out.mkdir(parents=True, exist_ok=True)
    # The points: every run's rows in the chosen windows, run by run, window by window.
    pieces = []  # (run index, window, rows)
    for r_index, record in enumerate(records):
        window_of = (record.steps // args.window).astype(int) + 1
        for w in windows:
            pieces.append((r_index, w, np.flatnonzero(window_of == w)))
    observations = np.concatenate([records[r].part(args.observation + "/")[rows] for r, _, rows in pieces])
    actions = np.concatenate([records[r].part("action/")[rows] for r, _, rows in pieces])
    rewards = np.concatenate([records[r].part("reward")[rows, 0] for r, _, rows in pieces])
    steps = np.concatenate([records[r].steps[rows] for r, _, rows in pieces])
    run_of = np.concatenate([np.full(len(rows), r) for r, _, rows in pieces])
    window_of = np.concatenate([np.full(len(rows), w) for _, w, rows in pieces])
    print(f"coverage: {len(observations)} points ({len(records)} runs x {len(windows)} windows of {args.window} steps, "
          f"every {records[0].every}th step), embedding with {args.method}", flush=True)
    start = time.perf_counter()
    embedded_observations = robustly_scaled(embed(standardised(observations), args.method, args.seed, args.iterations))
    embedded_actions = robustly_scaled(embed(standardised(actions), args.method, args.seed, args.iterations))
    seconds = time.perf_counter() - start
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    from . import coverage_plots
    coverage_plots.coverage_figure(out / "coverage.png", records, windows, args.window, embedded_observations,
                                   embedded_actions, run_of, window_of, args.method)
    neighbourhood = coverage_plots.neighbours_figure(out / "neighbours.png", records, embedded_observations,
                                                     embedded_actions, run_of, window_of, steps, rewards,
                                                     windows[0], args.radius, args.seed)
    summary = {"runs": [str(r.folder) for r in records], "task": records[0].config.get("task"),
               "windows": windows, "window_steps": args.window, "every": records[0].every,
               "observation": args.observation, "method": args.method, "points": int(len(observations)),
               "embedding_seconds": round(seconds, 1), "peak_memory_mb": round(peak_mb, 1),
               "neighbours": neighbourhood}
    (out / "coverage.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"coverage: wrote {out / 'coverage.png'} and {out / 'neighbours.png'} ({seconds:.0f} s embedding, "
          f"peak {peak_mb:.0f} MB)", flush=True)
    return 0

"""watch: follows a run, or a folder of runs (a sweep's), live from the files the train tool writes
(config.yaml, progress.csv, episodes.csv, train.log, COMPLETE). It only reads: it never takes a
run's lock or writes into its folder, so a run it watches goes on exactly as it would alone.

  rosrun pomdp_rl watch results/headline                 # a table, refreshed every 10 s
  rosrun pomdp_rl watch runs/h --once                    # one table, then exit
  rosrun pomdp_rl watch results/headline --plot curves.png  # and a PNG of the curves, refreshed
  rosrun pomdp_rl watch runs/h --plot                    # and a matplotlib window
"""

import argparse
import math
import os
import re
import sys
import time
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from pathlib import Path

from .errors import BadInput, exit_code_of
from .colours import distinct_colours
from .results import DONE, field, find_run_folders, read_config, whole_rows

# The train tool's progress line, as train.log holds it (docs/training.md).
PROGRESS_LINE = re.compile(r"^step (\d+)/(\d+) \(([\d.]+)%\)\s+(\d+) steps/s\s+ETA (\S+)")
RECENT_EPISODES = 10  # the training return shown: the mean of the last this many episodes


@dataclass
class RunStatus:
    name: str
    state: str  # done, running, stopped (started, no process writes it), new, unreadable (see problem)
    algo: str = ""
    step: int = 0
    steps: int = 0
    steps_per_s: float = math.nan
    eta: str = ""
    last_eval: float = math.nan
    best_eval: float = math.nan
    best_step: int = 0
    train_return: float = math.nan
    updated_s: float = math.nan  # seconds since the run last wrote a file
    eval_steps: list = dataclass_field(default_factory=list)
    eval_returns: list = dataclass_field(default_factory=list)
    problem: str = ""  # why an unreadable run cannot be read: the file, the line and the field


def writer_alive(folder):
    """Whether the process whose PID the run's .lock holds is alive on this machine (read only:
    taking the lock to test it would refuse a train tool that starts at that moment)."""
    try:
        pid = int((Path(folder) / ".lock").read_text().strip())
    except (OSError, ValueError):
        return False
    return Path(f"/proc/{pid}").exists()


def last_progress_line(folder):
    """The last progress line of the run's train.log (a sweep's runs have one), as a match."""
    path = Path(folder) / "train.log"
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            f.seek(max(0, f.tell() - 4096))
            tail = f.read().decode(errors="replace").splitlines()
    except OSError:
        return None
    for line in reversed(tail):
        found = PROGRESS_LINE.match(line)
        if found:
            return found
    return None


def recent_train_return(folder):
    """The mean return of the last RECENT_EPISODES training episodes; nan before the first (a run
    that has just started has no episodes.csv yet)."""
    path = Path(folder) / "episodes.csv"
    if not path.is_file():
        return math.nan
    rows, _ = whole_rows(path, tail_bytes=16384)
    returns = [field(path, r, "return") for r in rows[-RECENT_EPISODES:]]
    return sum(returns) / len(returns) if returns else math.nan


def run_status(folder, name):
    """The RunStatus of one run; a run whose files cannot be read is "unreadable", with the
    message that names the file and the line, and the other runs are watched on."""
    try:
        return _read_status(Path(folder), name)
    except BadInput as e:
        return RunStatus(name, "unreadable", problem=str(e))


def _read_status(folder, name):
    config = read_config(folder)
    status = RunStatus(name, "new", algo=str(config.get("algo", "")), steps=int(config.get("steps", 0)))
    if (folder / "COMPLETE").is_file():
        status.state = DONE
    elif writer_alive(folder):
        status.state = "running"
    elif (folder / "progress.csv").is_file():
        status.state = "stopped"
    progress = folder / "progress.csv"
    rows, _ = whole_rows(progress) if progress.is_file() else ([], False)
    for row in rows:
        status.eval_steps.append(field(progress, row, "step", int))
        status.eval_returns.append(field(progress, row, "eval_return_mean"))
    finite = [(r, s) for r, s in zip(status.eval_returns, status.eval_steps) if math.isfinite(r)]
    if finite:
        status.best_eval, status.best_step = max(finite, key=lambda p: p[0])
        status.last_eval = status.eval_returns[-1]
        status.step = status.eval_steps[-1]
        # The whole run's rate so far: steps over the wall-clock seconds of training (resumes summed).
        wall = field(progress, rows[-1], "wall_time_s") if "wall_time_s" in rows[-1] else math.nan
        status.steps_per_s = status.step / wall if wall > 0 else math.nan
    line = last_progress_line(folder)
    if line and status.state == "running":
        status.step, status.steps_per_s, status.eta = int(line.group(1)), float(line.group(4)), line.group(5)
    elif status.state == "running" and status.steps_per_s > 0:
        # A run started by hand writes its progress lines to its terminal, not to train.log: the
        # time left at its rate so far, in the train tool's format.
        status.eta = eta_text((status.steps - status.step) / status.steps_per_s)
    if status.state == DONE:
        status.step = status.steps
    status.train_return = recent_train_return(folder)
    written = [p.stat().st_mtime for p in (folder / "progress.csv", folder / "train.log", folder / "episodes.csv")
               if p.exists()]
    status.updated_s = time.time() - max(written) if written else math.nan
    return status


def watched_runs(root):
    """[(folder, name)] of a run folder, or of every run under a folder of runs."""
    root = Path(root)
    if not root.is_dir():
        raise BadInput(f"{root}: not a folder")
    if (root / "config.yaml").is_file():
        return [(root, root.name)]
    folders = find_run_folders(root)
    if not folders:
        raise BadInput(f"{root}: not a run (no config.yaml) and no run under it; watch a train tool's results "
                       "folder (--out) or a sweep's")
    return [(f, str(f.relative_to(root))) for f in folders]


def eta_text(seconds):
    """Seconds as the train tool writes its ETA: 0h10m53s."""
    seconds = max(0, int(round(seconds)))
    return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m{seconds % 60:02d}s"


def _number(value, digits=1):
    return "-" if not math.isfinite(value) else f"{value:.{digits}f}"


def _age(seconds):
    if not math.isfinite(seconds):
        return "-"
    if seconds < 120:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.0f} min" if seconds < 7200 else f"{seconds / 3600:.1f} h"


COLUMNS = ("run", "state", "step", "%", "steps/s", "ETA", "last eval", "best eval (step)", "train return", "written")


def table(root, statuses):
    counts = {}
    for s in statuses:
        counts[s.state] = counts.get(s.state, 0) + 1
    summary = ", ".join(f"{n} {state}" for state, n in sorted(counts.items()))
    rows = []
    for s in statuses:
        percent = 100.0 * s.step / s.steps if s.steps else math.nan
        rows.append((s.name, s.state, f"{s.step}/{s.steps}", _number(percent), _number(s.steps_per_s, 0),
                     s.eta or "-", _number(s.last_eval), f"{_number(s.best_eval)} ({s.best_step})"
                     if math.isfinite(s.best_eval) else "-", _number(s.train_return), _age(s.updated_s)))
    widths = [max(len(c), *(len(r[i]) for r in rows)) for i, c in enumerate(COLUMNS)]
    lines = [f"{root}: {len(statuses)} runs ({summary}), {time.strftime('%H:%M:%S')}",
             "  ".join(c.ljust(w) for c, w in zip(COLUMNS, widths))]
    lines += ["  ".join(v.ljust(w) for v, w in zip(r, widths)) for r in rows]
    lines += [f"unreadable: {s.name}: {s.problem}" for s in statuses if s.problem]
    return "\n".join(lines)


def plot(statuses, path, title, figure=None):
    """Every run's evaluations as points joined by a line (no smoothing: a watch shows what is
    there), one colour per run. Into `path` (a PNG), or the open window `figure`."""
    import matplotlib
    if path:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = figure or plt.figure(figsize=(10, 6))
    fig.clf()
    ax = fig.add_subplot(1, 1, 1)
    ax.set_prop_cycle(color=distinct_colours(max(1, len(statuses))))  # no two runs alike
    for s in statuses:
        if s.eval_steps:
            ax.plot(s.eval_steps, s.eval_returns, marker="o", markersize=2.5, linewidth=0.8,
                    label=f"{s.name} ({s.state})")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("mean evaluation return")
    ax.set_title(f"{title}: every evaluation, unsmoothed ({time.strftime('%H:%M:%S')})", fontsize=10)
    ax.grid(alpha=0.3)
    if len(statuses) <= 20:
        ax.legend(fontsize=7)
    fig.tight_layout()
    if path:
        tmp = Path(str(path) + ".tmp.png")
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, path)  # a viewer never reads a half-written PNG
    else:
        plt.pause(0.1)
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="watch", description="Follow a run, or a folder of runs (a sweep's), live from its CSVs and train.log; "
        "reads only, never writes into a run.")
    parser.add_argument("folder", help="a run's results folder (train --out) or a folder of runs")
    parser.add_argument("--interval", type=float, default=10.0, help="seconds between refreshes (default 10)")
    parser.add_argument("--once", action="store_true", help="print one table (and plot once), then exit "
                        "(without it, watch exits once every run it follows is complete)")
    parser.add_argument("--plot", nargs="?", const="", default=None, metavar="PNG",
                        help="also plot the evaluations: into PNG, refreshed, or without PNG in a matplotlib window")
    args = parser.parse_args(argv)

    def run():
        if args.interval <= 0:
            raise BadInput(f"--interval: must be > 0, got {args.interval}")
        if args.plot == "" and not os.environ.get("DISPLAY"):
            raise BadInput("--plot: no display for a window (DISPLAY is not set); give a PNG file: --plot curves.png")
        runs = watched_runs(args.folder)
        figure = None
        complete_before = False
        while True:
            statuses = [run_status(folder, name) for folder, name in runs]
            text = table(args.folder, statuses)
            if sys.stdout.isatty() and not args.once:
                text = "\033[H\033[2J" + text  # redraw in place
            print(text, flush=True)
            if args.plot is not None:
                figure = plot(statuses, args.plot or None, args.folder, figure)
            if args.once:
                return 0
            # Complete at two refreshes in a row: a sweep between two runs has finished one and
            # not yet made the next one's folder.
            complete = bool(statuses) and all(st.state == DONE for st in statuses)
            if complete and complete_before:
                print(f"watch: every run of {args.folder} is complete", flush=True)
                return 0
            complete_before = complete
            time.sleep(args.interval)
            runs = watched_runs(args.folder)  # a sweep adds folders as it starts runs

    return exit_code_of(run)

"""Results folders of the train tool (docs/training.md): config.yaml, progress.csv, COMPLETE."""

import fcntl
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import yaml

from .errors import BadInput

NEW, PARTIAL, DONE = "new", "partial", "done"


def linked_entry(folder):
    """The first entry inside a run folder that is a symbolic link, or None: a run folder's files
    are its own, and a link is read (or written) outside it; every reader refuses one, as the
    train tool does (training/trained_run.h)."""
    for path in sorted(Path(folder).rglob("*")):
        if path.is_symlink():
            return path
    return None


def run_state(folder):
    """new: nothing trained yet; partial: started, not finished (resumable); done: COMPLETE."""
    folder = Path(folder)
    if (folder / "COMPLETE").is_file():
        return DONE
    if (folder / "config.yaml").is_file():
        return PARTIAL
    return NEW


def lock_holder(folder):
    """The PID (text) of the process that holds a run folder's lock (the train tool's flock on the
    folder itself while it writes there; .lock holds its PID), or None when no process holds it."""
    try:
        fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except (FileNotFoundError, NotADirectoryError):
        return None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                return (Path(folder) / ".lock").read_text().strip() or "unknown"
            except OSError:
                return "unknown"
        fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)
    return None


def read_config(folder):
    path = Path(folder) / "config.yaml"
    try:
        config = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise BadInput(f"{path}: cannot read the run's config ({e})")
    if not isinstance(config, dict):
        raise BadInput(f"{path}: expected a mapping of option: value")
    return config


@dataclass
class Evaluations:
    steps: list  # environment step of each evaluation
    returns: list  # eval_return_mean: the mean return of that evaluation's episodes


class Row(dict):
    """One row of a results CSV, column: text, and where it is: `line`, its line number in the file
    (the header is line 1), or None when only the file's tail was read."""

    def __init__(self, fields, line):
        super().__init__(fields)
        self.line = line


def whole_rows(path, tail_bytes=None):
    """The rows of a CSV file the train tool writes (progress.csv, episodes.csv), as Rows, and
    whether a last row cut off (by a write in progress, or a kill) was left out: a row without
    its newline, or with another number of fields than the header. With tail_bytes, only the rows
    in the file's last tail_bytes bytes (a live file's recent rows, read cheaply; their line
    numbers are then unknown). Raises OSError."""
    with open(path, "rb") as f:
        header = f.readline().decode()
        first_line = 2  # the line number of the first row of body
        if tail_bytes is None:
            body = f.read().decode()
        else:
            f.seek(0, os.SEEK_END)
            start = max(len(header), f.tell() - tail_bytes)
            f.seek(start)
            body = f.read().decode(errors="replace")
            if start > len(header):
                body = body.split("\n", 1)[1] if "\n" in body else ""  # a partial first line
                first_line = None
    columns = header.rstrip("\n").split(",")
    lines = body.split("\n")
    cut = lines[-1] != ""  # the last line has no newline yet
    lines = lines[:-1]
    rows = []
    for i, line in enumerate(lines):
        fields = line.split(",")
        if len(fields) != len(columns):
            cut = True
            continue
        rows.append(Row(zip(columns, fields), None if first_line is None else first_line + i))
    return rows, cut


def field(path, row, column, kind=float):
    """The value of one column of a Row as kind (int or float); BadInput naming the file, the row's
    line and the column when the row has no such column or its text is not a number of that kind."""
    where = f"{path}, line {row.line}" if row.line is not None else f"{path}, a row near its end"
    if column not in row:
        raise BadInput(f"{where}: no column {column!r} (columns: {', '.join(row)})")
    try:
        return kind(row[column])
    except ValueError:
        what = "an integer" if kind is int else "a number"
        raise BadInput(f"{where}: {column} is {row[column]!r}, not {what}") from None


def read_evaluations(folder):
    """The run's evaluations from its progress.csv (none when it has only its header); BadInput
    naming the file and the line of a row whose step or return is not a number."""
    path = Path(folder) / "progress.csv"
    try:
        rows, cut = whole_rows(path)
    except OSError as e:
        raise BadInput(f"{path}: cannot read the evaluations ({e})")
    steps = [field(path, row, "step", int) for row in rows]
    returns = [field(path, row, "eval_return_mean") for row in rows]
    if cut:
        print(f"note: {path}: a row cut off mid-line (a run writing, or killed while it wrote) is left out",
              file=sys.stderr)
    return Evaluations(steps, returns)


def max_average_return(evaluations):
    """The paper's figure of a run: the maximum over evaluations of the mean evaluation return."""
    finite = [r for r in evaluations.returns if math.isfinite(r)]
    if not finite:
        return math.nan
    return max(finite)


# The report's second figure of a run: the mean of its last evaluations (the last 20000 steps at one
# every 4000), which one lucky early evaluation cannot lift the way it lifts the maximum.
FINAL_EVALUATIONS = 5


def final_average_return(evaluations, last=FINAL_EVALUATIONS):
    """The mean of the mean evaluation returns of the run's last `last` evaluations (fewer when the
    run has fewer), non-finite ones left out."""
    return finite_mean(evaluations.returns[-last:])


def finite_mean(values):
    """The mean of the finite values, NaN when there is none."""
    finite = [v for v in values if math.isfinite(v)]
    return sum(finite) / len(finite) if finite else math.nan


def max_training_window_return(folder, window):
    """The authors' PPO statistic: the maximum over window-step spans of training (PPO's epochs)
    of the mean return of the training episodes that ended in the span (episodes.csv). An episode
    ending at step k * window belongs to span k, as progress.csv's train_return_mean counts it.
    Raises BadInput when a span up to the run's last whole one has no episode to average."""
    path = Path(folder) / "episodes.csv"
    spans = {}
    try:
        rows, _ = whole_rows(path)
    except OSError as e:
        raise BadInput(f"{path}: cannot read the training episodes ({e})")
    for row in rows:
        spans.setdefault((field(path, row, "end_step", int) - 1) // window, []).append(field(path, row, "return"))
    last = last_step(folder)
    for k in range(last // window):
        if k not in spans:
            raise BadInput(f"{path}: no training episode ended in steps {k * window}-{(k + 1) * window}, so the "
                           "authors' PPO statistic (the mean training return of every "
                           f"{window}-step window) is not defined for this run; report it with --ppo-statistic eval")
    if not spans:
        raise BadInput(f"{path}: no training episode, so the authors' PPO statistic is not defined for this run")
    return max(sum(v) / len(v) for v in spans.values())


def steps_per_second(folder):
    """Whole-run environment steps per second: the last evaluation's step over the run's wall time
    then (progress.csv's wall_time_s, which a resumed run carries on from its checkpoint, so the
    steps redone after a kill count again). NaN when the run has no evaluation yet."""
    path = Path(folder) / "progress.csv"
    try:
        rows, _ = whole_rows(path)
    except OSError as e:
        raise BadInput(f"{path}: cannot read the run's wall time ({e})")
    if not rows:
        return math.nan
    wall = field(path, rows[-1], "wall_time_s")
    return field(path, rows[-1], "step", int) / wall if wall > 0 else math.nan


def last_step(folder):
    """The step of the last evaluation written so far (0 before the first), for progress lines."""
    try:
        with open(Path(folder) / "progress.csv") as f:
            lines = f.read().strip().splitlines()
        return int(lines[-1].split(",")[0]) if len(lines) > 1 else 0
    except (OSError, ValueError, IndexError):
        return 0


def find_run_folders(root, exclude=()):
    """Every folder under root that holds a run (a config.yaml), sorted by path."""
    root = Path(root)
    exclude = [Path(e).resolve() for e in exclude]
    folders = []
    for config in sorted(root.rglob("config.yaml")):
        folder = config.parent
        if "checkpoint" in folder.relative_to(root).parts or folder.name.startswith("checkpoint"):
            continue
        if any(folder.resolve().is_relative_to(e) for e in exclude):
            continue
        folders.append(folder)
    return folders

"""Cells of the report: the seeds of one algorithm setting on one task and variant.

A cell is named from its runs' config.yaml, never from folder names: the task, the variant row
(MDP, P-RN, ...), and a label made of the algorithm (TD3, MTD3(5), PPO(R(1),R(1)), ...), the
learning reward when it is accumulated (+avg(5)), the agent's observer when it has one
(TD3[stack:k=4]) and the exploration setting when it is not the paper's (sigma=0.01). The seeds of a cell must agree on every other option; a results tree where
they do not is refused, naming the runs and the option.
"""

import math
import os
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path

from .errors import BadInput
from .paper_table import paper_order
from .provenance import Provenance, read_provenance
from .registry import registry
from .results import (DONE, final_average_return, find_run_folders, finite_mean, linked_entry, max_average_return,
                      max_training_window_return, read_config, read_evaluations, run_state)

# The exploration options of the exploration study, with the symbol a cell's label gives them; a
# run at its algorithm's default (the paper's table) gets no symbol, other values get cells of their own.
EXPLORATION_SYMBOLS = {"act_noise": "σ", "alpha": "α", "clip": "ε"}

# How a PPO run is scored: "eval", the maximum average return of its deterministic evaluations
# (the paper's stated protocol, for every algorithm), or "train", the authors' code's figure: the
# maximum over PPO's 4000-step epochs of the mean return of the stochastic training episodes.
PPO_STATISTICS = {
    "eval": "PPO scored like every algorithm, by its deterministic evaluations",
    "train": "PPO scored as the authors' code logs it, by the mean return of its stochastic training "
             "episodes in each 4000-step epoch",
}

# Which figure of a run a cell averages: "max", the maximum of the paper's table (PPO by its
# statistic above), or "final", the mean of the run's last evaluations (results.FINAL_EVALUATIONS),
# every algorithm by its deterministic evaluations: where the run ended, which one lucky early
# evaluation cannot lift.
FIGURES = ("max", "final")


@dataclass
class RunResult:
    folder: Path
    name: str  # the folder relative to the results tree
    config: dict
    steps: list  # evaluation steps
    returns: list  # eval_return_mean of each evaluation
    ppo_statistic: str = "eval"  # see PPO_STATISTICS
    figure: str = "max"  # see FIGURES
    provenance: Provenance = Provenance()  # the build that trained it (provenance.yaml); unknown by default

    @cached_property
    def value(self):
        """The run's figure: the maximum average evaluation return, or for a PPO run under the
        "train" statistic, the maximum mean training return of its epochs; or under the "final"
        figure the mean of its last evaluations."""
        if self.figure == "final":
            return final_average_return(self)
        algo = self.config.get("algo")
        if self.ppo_statistic == "train" and registry().is_epoch_based(algo):
            epoch = self.config.get("steps_per_epoch", registry().defaults(algo)["steps_per_epoch"])
            return max_training_window_return(self.folder, int(epoch))
        return max_average_return(self)


@dataclass
class Cell:
    task: str
    variant: str  # the row: MDP, P-RN, ...
    label: str  # TD3, MTD3(5)+avg(5), TD3 σ=0.01, ...
    algorithm: str  # the label's algorithm part: TD3, MTD3(5), ...
    main: bool  # original reward and the paper's exploration: a cell of its table
    runs: list = field(default_factory=list)

    @property
    def values(self):
        return [r.value for r in self.runs]

    @property
    def mean(self):
        return finite_mean(self.values)

    @property
    def seeds(self):
        return sorted(r.config.get("seed") for r in self.runs)


def algorithm_label(config):
    """The registry's label of the run's algorithm: TD3, MTD3(5), SAC auto-α, LSTM-TD3(5), ..."""
    return registry().label(config)


def variant_label(variant):
    """mdp -> MDP, rn -> P-RN, rv+flk:p=0.5 -> P-RV+FLK:P=0.5 (the paper's P- for POMDP)."""
    variant = str(variant)
    if variant == registry().fully_observed:
        return "MDP"
    if variant.endswith((".yaml", ".yml")):
        return "P-" + Path(variant).stem
    return "P-" + variant.upper()


def cell_key(config):
    """(task, variant row, label, algorithm label, main?) of a run's config."""
    algorithm = algorithm_label(config)
    label, main = algorithm, True
    reward = str(config.get("reward", "original"))
    if reward != "original":
        kind, n = reward.split(":")
        label += f"+{kind}({n})"
        main = False
    observer = str(config.get("observer", registry().no_observer))
    if observer != registry().no_observer:
        label += f"[{observer}]"
        main = False
    defaults = registry().defaults(config["algo"]) if registry().algorithm(config.get("algo")) else {}
    for option, symbol in EXPLORATION_SYMBOLS.items():
        value, default = config.get(option), defaults.get(option)
        if value is not None and default is not None and not math.isclose(value, default):
            label += f" {symbol}={value:g}"
            main = False
    return config.get("task"), variant_label(config.get("variant", registry().fully_observed)), label, algorithm, main


def read_results(root, exclude=()):
    """(complete runs, names of the incomplete ones, [(name, why)] of the unreadable ones) under a
    results tree. A complete run is unreadable, and left out, when its progress.csv cannot be read,
    has a row that is no number where one must be (the message names the file and the line), or
    has no evaluation at all (only its header)."""
    complete, incomplete, unreadable = [], [], []
    for folder in find_run_folders(root, exclude):
        name = str(folder.relative_to(root)) if folder != Path(root) else folder.name
        if run_state(folder) != DONE:
            incomplete.append(name)
            continue
        linked = linked_entry(folder)
        if linked:
            unreadable.append((name, f"{linked} is a symbolic link (to {os.readlink(linked)}); a run folder's files "
                                     "are its own"))
            continue
        config = read_config(folder)
        try:
            evaluations = read_evaluations(folder)
        except BadInput as e:
            unreadable.append((name, str(e)))
            continue
        if not evaluations.steps:
            unreadable.append((name, f"{Path(folder) / 'progress.csv'}: no evaluation (only its header)"))
            continue
        complete.append(RunResult(folder, name, config, evaluations.steps, evaluations.returns,
                                  provenance=read_provenance(folder)))
    return complete, incomplete, unreadable


def build_cells(runs, ppo_statistic="eval", figure="max"):
    """Groups runs into cells, scoring each run by figure (see FIGURES) and PPO runs' maximum by
    ppo_statistic (see PPO_STATISTICS); refuses seeds of one cell that differ in another option."""
    if ppo_statistic not in PPO_STATISTICS:
        raise BadInput(f"ppo-statistic: unknown statistic {ppo_statistic!r} (allowed: {', '.join(PPO_STATISTICS)})")
    if figure not in FIGURES:
        raise ValueError(f"figure: {figure!r} is none of {FIGURES}")
    cells = {}
    for run in runs:
        run = replace(run, ppo_statistic=ppo_statistic, figure=figure)
        task, variant, label, algorithm, main = cell_key(run.config)
        cell = cells.setdefault((task, variant, label), Cell(task, variant, label, algorithm, main))
        for other in cell.runs:
            _check_same_setting(cell, other, run)
        cell.runs.append(run)
    return sorted(cells.values(), key=lambda c: (task_rank(c.task), variant_rank(c.variant), label_rank(c.label)))


# Options that say what a run keeps, not how it learns: the seeds of a cell may differ in them.
OUTPUT_OPTIONS = ("record_every",)


@dataclass(frozen=True)
class NamedConfig:
    name: str
    config: dict


def check_cell_settings(named_configs):
    """Refuses runs of one cell (the same task, variant and label) whose settings differ (another
    budget, say) or that repeat a seed, naming the runs and the option: the check of build_cells,
    for runs not trained yet. named_configs: [(run name, config)]."""
    cells = {}
    for name, config in named_configs:
        task, variant, label, algorithm, main = cell_key(config)
        cell = cells.setdefault((task, variant, label), Cell(task, variant, label, algorithm, main))
        run = NamedConfig(name, config)
        for other in cell.runs:
            _check_same_setting(cell, other, run)
        cell.runs.append(run)


def _check_same_setting(cell, first, other):
    where = f"{cell.task} {cell.variant} {cell.label}"
    a, b = _setting(first.config), _setting(other.config)
    for option in list(a) + [k for k in b if k not in a]:
        if a.get(option) != b.get(option):
            raise BadInput(f"runs {first.name} and {other.name} are both {where} but differ in {option} "
                           f"({a.get(option, 'no value')!r} and {b.get(option, 'no value')!r}); the seeds "
                           "of a cell must share every other option")
    if first.config.get("seed") == other.config.get("seed"):
        raise BadInput(f"runs {first.name} and {other.name} are both {where} with seed "
                       f"{first.config.get('seed')}: one run twice, or two runs mislabelled")


def _setting(config):
    setting = {k: v for k, v in config.items() if k != "seed" and k not in OUTPUT_OPTIONS}
    setting["algo"] = registry().family(setting.get("algo"))
    return setting


def task_rank(task):
    tasks = registry().tasks  # the paper's order
    return (tasks.index(task), "") if task in tasks else (len(tasks), str(task))


def variant_rank(variant):
    versions = paper_order()[0]  # the paper's rows first
    return (versions.index(variant), "") if variant in versions else (len(versions), variant)


def label_rank(label):
    columns = paper_order()[1]  # the paper's columns first
    return (columns.index(label), "") if label in columns else (len(columns), label)


def is_paper_column(label):
    return label in paper_order()[1]


def is_pomdp(variant):
    return variant != "MDP"

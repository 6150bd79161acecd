"""Experiment files: a base of train options and axes whose product gives the runs.

    description: MTD3(5) against TD3 and PPO on Hopper with noise
    base:                       # train options of every run
      task: hopper
      steps: 200000
    axes:                       # the product of these, in this order, gives the runs
      variant: [mdp, rn]        # a plain value sets the option named by the axis
      algo:
        - ppo
        - td3
        - {name: mtd3_5, set: {algo: mtd3, n: 5}}   # a named bundle of options
    seeds: [0, 1]
    where:                      # optional: more options for the runs that match by name parts
      - match: {variant: rn, algo: [td3, mtd3_5]}
        set: {record_every: 10}
    claims:                     # optional: what the study claims, declared before its runs (claims.py)
      families: {main: {test: welch, alpha: 0.05, correction: holm}}
      list:
        - {name: mtd3_over_td3, better: rn_mtd3_5, than: rn_td3, figure: max, sided: one, family: main}

A run's name joins the names of its axis values in axis order, then s<seed>:
hopper_rn_mtd3_5_s0 above has no task part because task is not an axis. A plain value names
itself; a bundle names itself by `name`, which may be empty ("") for the bundle that repeats the
base setting, so that its runs keep the names they have in the files without that axis.
Names are stable: the same file always gives the same names, and a run's folder is its name.

A task may be a task file (task: robots/my_robot.yaml, docs/tasks.md), relative to the experiment
file; its runs go by the name the file gives (config.yaml's task), and each keeps a copy of it.
"""

import itertools
import os
import re
from dataclasses import dataclass
from pathlib import Path

import yaml

from . import yaml_input
from .errors import BadInput
from .train_options import REQUIRED, check_option

TOP_LEVEL_KEYS = ("description", "base", "axes", "seeds", "where", "claims")
NAME_PART = re.compile(r"[A-Za-z0-9.\-]+(_[A-Za-z0-9.\-]+)*")


@dataclass(frozen=True)
class Run:
    name: str
    options: dict  # train option -> value, seed included

    def options_without_seed(self):
        return {k: v for k, v in self.options.items() if k != "seed"}


@dataclass(frozen=True)
class Experiment:
    name: str  # the file's stem, e.g. paper
    source: str  # where it came from, for messages
    description: str
    runs: tuple
    claims: object = None  # claims.Claims, when the file declares them

def load_experiment(path):
    """Reads, checks and expands an experiment file; raises BadInput naming the field."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise BadInput(f"{path}: cannot read the experiment file ({e.strerror})")
    try:
        data = yaml_input.load(text)
    except yaml.YAMLError as e:
        where = getattr(e, "problem_mark", None)
        line = f" at line {where.line + 1}" if where else ""
        raise BadInput(f"{path}: not valid YAML{line}: {getattr(e, 'problem', None) or e}")
    return experiment_from_data(data, source=str(path), name=path.stem, folder=path.parent)


def is_task_file(task):
    return isinstance(task, str) and task.endswith((".yaml", ".yml"))


def experiment_from_data(data, source, name, folder=None):
    """Checks and expands experiment data (the parsed YAML of an experiment file); a relative
    task file is relative to `folder` (the experiment file's), or to the working folder."""
    def fail(field, message):
        raise BadInput(f"{source}: {field}: {message}")

    if not isinstance(data, dict):
        raise BadInput(f"{source}: expected a mapping with keys {', '.join(TOP_LEVEL_KEYS)}")
    for key in data:
        if key not in TOP_LEVEL_KEYS:
            fail(key, f"unknown key (allowed: {', '.join(TOP_LEVEL_KEYS)})")

    base = data.get("base") or {}
    if not isinstance(base, dict):
        fail("base", "expected a mapping of train option: value")
    _check_options(base, "base", fail)

    axes = data.get("axes")
    if not isinstance(axes, dict) or not axes:
        fail("axes", "required: a mapping of axis name to a list of values")
    axis_values = [_axis_values(axis, values, fail) for axis, values in axes.items()]

    seeds = data.get("seeds")
    if not isinstance(seeds, list) or not seeds:
        fail("seeds", "required: a list of run seeds, e.g. [0, 1, 2]")
    for i, seed in enumerate(seeds):
        message = check_option("seed", seed)
        if message:
            fail(f"seeds[{i}]", message)
    if len(set(seeds)) != len(seeds):
        fail("seeds", f"a seed is listed twice in {seeds}")

    refinements = _refinements(data.get("where"), axes, axis_values, fail)

    runs, names = [], {}
    for combination in itertools.product(*axis_values):
        options, set_by = dict(base), {}
        for axis, (field, _part, overrides) in zip(axes, combination):
            for option, value in overrides.items():
                if option in set_by and options[option] != value:
                    fail(field, f"sets {option}, which {set_by[option]} sets too")
                options[option], set_by[option] = value, field
        for field, match, overrides in refinements:
            if all(part in match.get(axis, {part}) for axis, (_f, part, _o) in zip(axes, combination)):
                for option, value in overrides.items():
                    if option in set_by and options[option] != value:
                        fail(field, f"sets {option}, which {set_by[option]} sets too")
                    options[option], set_by[option] = value, field
        parts = [part for _field, part, _ in combination if part]
        for option in REQUIRED:
            if option not in options:
                fail("base", f"no {option} for the runs {'_'.join(parts) or '(unnamed)'}: "
                             f"set it in base or in an axis")
        if "seed" in options:
            fail(set_by.get("seed", "base"), "sets seed; list the seeds under seeds instead")
        for seed in seeds:
            run_name = "_".join(parts + [f"s{seed}"])
            if run_name in names:
                fail("axes", f"two runs are named {run_name} ({names[run_name]} and "
                             f"{dict(options, seed=seed)}); give the axis values distinct names")
            if folder is not None and is_task_file(options.get("task")) and not os.path.isabs(options["task"]):
                # absolute: a Slurm task may start in another folder than the sweep
                options["task"] = os.path.abspath(os.path.join(folder, options["task"]))
            names[run_name] = dict(options, seed=seed)
            runs.append(Run(run_name, dict(options, seed=seed)))

    description = data.get("description") or ""
    declared = None
    if "claims" in data:
        from .claims import parse_claims
        cells = {run.name.rsplit("_s", 1)[0] for run in runs}
        declared = parse_claims(data["claims"], source, cells, list(seeds), folder)
    return Experiment(name=name, source=source, description=str(description).strip(), runs=tuple(runs),
                      claims=declared)


def _refinements(where, axes, axis_values, fail):
    """[(field, {axis: set of name parts}, options)] of the where list: options for the runs whose
    axis values have those names (an axis left out matches every value)."""
    if where is None:
        return []
    if not isinstance(where, list):
        fail("where", "expected a list of {match: {axis: name or [names]}, set: {option: value}}")
    out = []
    for i, item in enumerate(where):
        field = f"where[{i}]"
        if not isinstance(item, dict) or set(item) != {"match", "set"} or not isinstance(item["match"], dict) \
                or not isinstance(item["set"], dict):
            fail(field, "expected {match: {axis: name or [names]}, set: {option: value}}")
        match = {}
        for axis, names in item["match"].items():
            if axis not in axes:
                fail(f"{field}.match.{axis}", f"not an axis (axes: {', '.join(map(str, axes))})")
            known = [part for _f, part, _o in axis_values[list(axes).index(axis)]]
            names = names if isinstance(names, list) else [names]
            for name in names:
                if str(name) not in known:
                    fail(f"{field}.match.{axis}", f"no value named '{name}' (allowed: {', '.join(known)})")
            match[axis] = {str(name) for name in names}
        if "seed" in item["set"]:
            fail(f"{field}.set", "sets seed; list the seeds under seeds instead")
        _check_options(item["set"], f"{field}.set", fail)
        out.append((field, match, item["set"]))
    return out


def _axis_values(axis, values, fail):
    """[(field, name part, options)] of one axis."""
    if not isinstance(values, list) or not values:
        fail(f"axes.{axis}", "expected a non-empty list of values")
    out = []
    for i, value in enumerate(values):
        field = f"axes.{axis}[{i}]"
        if isinstance(value, dict):
            unknown = set(value) - {"name", "set"}
            if unknown or "name" not in value or not isinstance(value.get("set"), dict):
                fail(field, "a bundle is {name: PART, set: {option: value, ...}}")
            part, overrides = value["name"], value["set"]
            if part is None:
                part = ""
            if not isinstance(part, str) or (part and not NAME_PART.fullmatch(part)):
                fail(f"{field}.name", f"'{part}' cannot be part of a run name "
                                      "(letters, digits, '.', '-' and single '_')")
            _check_options(overrides, f"{field}.set", fail)
        else:
            if isinstance(value, list):
                fail(field, "expected a value or a bundle {name: PART, set: {...}}")
            if not re.fullmatch(r"[a-z_][a-z0-9_]*", str(axis)):
                fail(field, f"a plain value needs an axis named by an option, not '{axis}'; "
                            "write the values as bundles {name: PART, set: {...}}")
            overrides = {axis: value}
            message = check_option(axis, value)
            if message:
                fail(field, message)
            part = str(value)
            if isinstance(value, bool) or not NAME_PART.fullmatch(part):
                fail(field, f"'{value}' cannot be part of a run name; write it as a bundle "
                            f"{{name: PART, set: {{{axis}: {value}}}}}")
        out.append((field, part, overrides))
    return out


def _check_options(options, field, fail):
    for option, value in options.items():
        if not isinstance(option, str) or not re.fullmatch(r"[a-z_][a-z0-9_]*", option):
            fail(field, f"'{option}' is not an option name")
        message = check_option(option, value)
        if message:
            fail(f"{field}.{option}", message)

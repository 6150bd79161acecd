"""The train tool seen from Python: where it is, the command of a run, and two questions asked
of the tool itself before anything runs:

- does it accept a run's options? (check_options)
- which config.yaml would a run write? (algorithm_defaults and expected_config; compared with the
  run folders that exist)
"""

import os
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

from .errors import BAD_INPUT_EXIT_CODE, BadInput
from .train_options import train_arguments

PACKAGE_ROOT = Path(__file__).resolve().parents[2]

# The options that a defaults run of an algorithm gives values of its own (see algorithm_defaults).
_DEFAULTS_RUN_OPTIONS = {"task": "inverted_pendulum", "steps": 1}


def find_tool(name, path=None):
    """A tool of the package: --NAME PATH, else the one built into the package's devel space."""
    tool = Path(path) if path else PACKAGE_ROOT / "devel" / "lib" / "pomdp_rl" / name
    if not (tool.is_file() and os.access(tool, os.X_OK)):
        how = "" if path else f" (build it with scripts/build, or name it with --{name} PATH)"
        raise BadInput(f"{name}: no {name} tool at {tool}{how}")
    return str(tool.resolve())


def find_train(path=None):
    """The train tool: --train PATH, else the one built into the package's devel space."""
    return find_tool("train", path)


def train_command(train, run, run_folder, resume):
    """The command that trains a run into its folder, or continues it there."""
    return [train] + train_arguments(run.options) + ["--out", str(run_folder)] + (["--resume"] if resume else [])


def check_options(train, runs, jobs=1, progress=None):
    """Lets the train tool check each run's options without training anything.

    Asked to resume from an empty folder, the tool first builds the run's config, task and
    agent, which checks every option, and only then finds no run to resume. So "no run to
    resume" means the options are good; any other exit-2 message is the tool's verdict on them.
    The seed never makes options bad, so runs that differ only by seed are checked once.
    Returns {run name: message} for the runs whose options the tool refuses.
    """
    distinct = {}
    for run in runs:
        distinct.setdefault(repr(sorted(run.options_without_seed().items())), []).append(run)
    groups = list(distinct.values())
    refused = {}
    with tempfile.TemporaryDirectory(prefix="pomdp_rl_check_") as scratch:
        def check(i):
            probe = Path(scratch) / f"probe_{i}"
            result = subprocess.run(train_command(train, groups[i][0], probe, resume=True),
                                    capture_output=True, text=True)
            message = (result.stderr.strip() or result.stdout.strip()).removeprefix("error: ")
            if result.returncode != BAD_INPUT_EXIT_CODE:
                raise RuntimeError(f"the train tool {train} failed (exit {result.returncode}) while "
                                   f"checking options: {message}")
            return None if message.startswith("out: no run to resume") else message

        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            for i, message in enumerate(pool.map(check, range(len(groups)))):
                if progress and (i + 1) % 20 == 0:
                    progress(f"  checked {i + 1}/{len(groups)}")
                if message:
                    for run in groups[i]:
                        refused[run.name] = message
    return refused


_defaults_cache = {}  # (train tool, algo) -> its defaults, for this process


def algorithm_defaults(train, algorithms, jobs=2):
    """{algo: the config.yaml a run of it writes with no options but its algo}.

    Each comes from a one-step run on the smoke task in a scratch folder (about a second). The
    task and steps it was given are left out: a run's own values replace them.
    """
    missing = sorted({a for a in algorithms if (train, a) not in _defaults_cache})
    with tempfile.TemporaryDirectory(prefix="pomdp_rl_defaults_") as scratch:
        def run(algo):
            out = Path(scratch) / algo
            command = [train, "--algo", algo, "--task", _DEFAULTS_RUN_OPTIONS["task"],
                       "--steps", str(_DEFAULTS_RUN_OPTIONS["steps"]), "--quiet", "--out", str(out)]
            result = subprocess.run(command, capture_output=True, text=True)
            if result.returncode != 0:
                raise BadInput(f"algo: the train tool cannot run {algo}: {result.stderr.strip()}")
            config = yaml.safe_load((out / "config.yaml").read_text())
            for option in _DEFAULTS_RUN_OPTIONS:
                config.pop(option)
            return config

        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            for algo, config in zip(missing, pool.map(run, missing)):
                _defaults_cache[(train, algo)] = config
    return {a: _defaults_cache[(train, a)] for a in set(algorithms)}


def expected_config(run, defaults):
    """The config.yaml that the train tool writes for the run (defaults from algorithm_defaults)."""
    return dict(defaults[run.options["algo"]], **run.options)


def config_differences(expected, found):
    """[(option, found value, expected value)] where a run folder's config.yaml differs."""
    differences = []
    for option in list(expected) + [k for k in found if k not in expected]:
        want, have = expected.get(option), found.get(option)
        if not _same_value(want, have):
            differences.append((option, have, want))
    return differences


def _same_value(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool) \
            and not isinstance(b, bool):
        return a == b or abs(a - b) <= 1e-12 * max(abs(a), abs(b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same_value(x, y) for x, y in zip(a, b))
    return a == b

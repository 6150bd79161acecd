"""The train tool seen from Python: the command of a run, and two questions asked of the tool
itself before anything runs:

- does it accept a run's options? (check_options)
- which config.yaml would a run write? (expected_config, from the defaults of train --describe;
  compared with the run folders that exist)
"""

import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .errors import BAD_INPUT_EXIT_CODE
from .registry import find_tool, find_train, registry  # noqa: F401 (find_tool, find_train: where tools are)
from .train_options import train_arguments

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


def expected_config(run):
    """The config.yaml that the train tool writes for the run: its algorithm's defaults and its options."""
    known = registry()
    return dict(known.defaults(run.options["algo"]), format_version=known.results_format_version, **run.options)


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

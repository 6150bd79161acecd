"""The return of a uniformly random policy on each task, from the rollout tool: the floor a run
must clear to count as learned. A random policy ignores what it observes, so its return is the
task's whatever the variant; the report gives it beside every cell of the task.

A run learned when its figure clears the random return by max(2 |random|, 100): three times the
random return where that is positive and large, and at least 100 above it everywhere (on
HalfCheetah and Ant the random return is negative, from the control cost).
"""

import os
import re
import subprocess
from pathlib import Path

from .errors import BadInput

PACKAGE_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_ROLLOUT = PACKAGE_ROOT / "devel" / "lib" / "pomdp_rl" / "rollout"
EPISODES = 20
_SUMMARY = re.compile(r"return (-?[0-9.]+(?:e[+-]?[0-9]+)?) \+- ")


def find_rollout(path=None):
    rollout = Path(path) if path else DEFAULT_ROLLOUT
    if not (rollout.is_file() and os.access(rollout, os.X_OK)):
        how = "" if path else " (build it with scripts/build, or name it with --rollout PATH)"
        raise BadInput(f"rollout: no rollout tool at {rollout}{how}")
    return str(rollout.resolve())


def random_returns(tasks, rollout):
    """{task: mean return of EPISODES episodes of the uniformly random policy, seed 0}."""
    returns = {}
    for task in sorted(set(tasks)):
        command = [rollout, "--task", task, "--policy", "random", "--episodes", str(EPISODES), "--seed", "0",
                   "--quiet"]
        result = subprocess.run(command, capture_output=True, text=True)
        match = _SUMMARY.search(result.stdout)
        if result.returncode != 0 or not match:
            raise BadInput(f"rollout: cannot measure the random policy on {task}: "
                           f"{(result.stderr or result.stdout).strip()}")
        returns[task] = float(match.group(1))
    return returns


def learned_threshold(random_return):
    return random_return + max(2 * abs(random_return), 100.0)


def learned(value, random_return):
    return value >= learned_threshold(random_return)

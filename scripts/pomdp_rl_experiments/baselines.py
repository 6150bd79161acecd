"""The returns of two trivial policies on each task, from the rollout tool: a uniformly random
policy and the zero action (do nothing). Neither looks at what it observes, so each is the task's
figure whatever the variant; the report gives both beside every cell of the task.

A run learned when its figure is clearly above the better of the two, the floor: by at least
max(|floor|, 100), so at least twice a positive floor. On Ant doing nothing earns the healthy
reward for 1000 steps (about 1000), far above random (the control cost of random torques), and a
policy that only stands has not learned to walk.
"""

import re
import subprocess

from .errors import BadInput
from .registry import find_tool

EPISODES = 20
POLICIES = ("random", "zero")
_SUMMARY = re.compile(r"return (-?[0-9.]+(?:e[+-]?[0-9]+)?) \+- ")


def find_rollout(path=None):
    return find_tool("rollout", path)


def trivial_returns(tasks, rollout):
    """{task: {"random": mean return, "zero": mean return}} over EPISODES episodes, seed 0, for
    {task name: what rollout's --task takes}: the name, or a run's copy of its task file."""
    returns = {}
    for task in sorted(tasks):
        returns[task] = {}
        for policy in POLICIES:
            command = [rollout, "--task", tasks[task], "--policy", policy, "--episodes", str(EPISODES), "--seed", "0",
                       "--quiet"]
            result = subprocess.run(command, capture_output=True, text=True)
            match = _SUMMARY.search(result.stdout)
            if result.returncode != 0 or not match:
                raise BadInput(f"rollout: cannot measure the {policy} policy on {task}: "
                               f"{(result.stderr or result.stdout).strip()}")
            returns[task][policy] = float(match.group(1))
    return returns


def floor(trivial):
    """The better of the trivial policies' returns on a task."""
    return max(trivial.values())


def learned_threshold(trivial):
    return floor(trivial) + max(abs(floor(trivial)), 100.0)


def learned(value, trivial):
    return value >= learned_threshold(trivial)

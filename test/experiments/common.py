"""What the experiment tests share: the package's paths, the train tool under test, tiny runs."""

import os
import subprocess
import sys
import unittest
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / "scripts"
sys.path.insert(0, str(SCRIPTS))
from pomdp_rl_experiments import registry  # noqa: E402

# The train tool: ctest passes --train $<TARGET_FILE:train>; run by hand, the devel space's.
TRAIN = str(REPO / "devel" / "lib" / "pomdp_rl" / "train")


def main():
    """unittest.main() after taking --train PATH off the command line."""
    global TRAIN
    argv = list(sys.argv)
    if "--train" in argv:
        i = argv.index("--train")
        TRAIN = argv[i + 1]
        del argv[i:i + 2]
    if not os.access(TRAIN, os.X_OK):
        sys.exit(f"no train tool at {TRAIN}; pass --train PATH")
    registry.use(TRAIN)
    unittest.main(argv=argv, verbosity=2)


def tool(name, *args, env=None, timeout=600):
    """Runs scripts/<name> with args and the train tool under test; returns the CompletedProcess."""
    command = [sys.executable, str(SCRIPTS / name)] + [str(a) for a in args]
    if name in ("sweep", "diagnose") and "--train" not in args:
        command += ["--train", TRAIN]
    return subprocess.run(command, capture_output=True, text=True, env=env, timeout=timeout)


def write_experiment(path, data):
    Path(path).write_text(yaml.safe_dump(data, sort_keys=False))
    return Path(path)


def tiny_experiment(steps=2000, seeds=(0,), algos=("td3", "ppo"), variants=("mdp",), **base):
    """InvertedPendulum runs of a few seconds: evaluations every 1000 steps, TD3's random start and
    PPO's epoch shortened to fit."""
    bundles = {"td3": {"name": "td3", "set": {"algo": "td3", "start_steps": 500}},
               "ppo": {"name": "ppo", "set": {"algo": "ppo", "steps_per_epoch": 1000}},
               "sac": {"name": "sac", "set": {"algo": "sac", "start_steps": 500}}}
    return {"description": "tiny runs for the tests",
            "base": dict({"steps": steps, "eval_every": 1000}, **base),
            "axes": {"task": ["inverted_pendulum"], "variant": list(variants),
                     "algo": [bundles[a] for a in algos]},
            "seeds": list(seeds)}


def without_wall_columns(path):
    """A results CSV's rows without the columns whose names start with wall_ (wall-clock time)."""
    rows = [line.split(",") for line in Path(path).read_text().splitlines()]
    keep = [i for i, name in enumerate(rows[0]) if not name.startswith("wall_")]
    return [[row[i] for i in keep] for row in rows]


def evaluation_steps(folder):
    lines = (Path(folder) / "progress.csv").read_text().strip().splitlines()[1:]
    return [int(line.split(",")[0]) for line in lines]

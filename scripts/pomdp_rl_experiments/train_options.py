"""The train tool's options as an experiment file writes them: the names it accepts, checked early
so that a typo in an experiment file is reported with its place in the file, and the command line
that passes a run's options to the tool.

The train tool itself stays the authority: before anything runs, the sweep also lets it check
every run's options (train_tool.check_options), which catches what these lists do not know
(an option that does not apply to an algorithm, a value out of range).
"""

import re

TASKS = ("ant", "half_cheetah", "hopper", "walker2d", "inverted_pendulum")
ALGORITHMS = ("ppo", "ppo_nstep", "td3", "mtd3", "sac", "msac", "lstm_td3")
VARIANT_STAGES = ("mdp", "rv", "flk", "rn", "rsm", "dly")
REWARD_FORMS = "original, avg:N, sum:N"

# The options every run must state: what it trains, and its budget (the report quotes it).
REQUIRED = ("task", "algo", "steps")

# Options with a flag of their own on the train command line; every other one goes by --set.
FLAGS = ("task", "variant", "algo", "reward", "n", "steps", "seed")


def check_option(name, value):
    """Returns a message when the value cannot be right for the option, else None."""
    if isinstance(value, dict):
        return "expected a value, got a mapping"
    if isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        return "expected a value or a flat list"
    if name == "task" and value not in TASKS:
        return f"unknown task '{value}' (allowed: {', '.join(TASKS)})"
    if name == "algo" and value not in ALGORITHMS:
        return f"unknown algorithm '{value}' (allowed: {', '.join(ALGORITHMS)})"
    if name == "variant":
        return _check_variant(value)
    if name == "reward" and not re.fullmatch(r"original|(avg|sum):[1-9][0-9]*", str(value)):
        return f"unknown reward '{value}' (allowed: {REWARD_FORMS})"
    if name in ("steps", "n", "history") and not _is_int(value, minimum=1):
        return f"must be an integer >= 1, got {value!r}"
    if name == "seed" and not _is_int(value, minimum=0):
        return f"must be an integer >= 0, got {value!r}"
    return None


def _check_variant(value):
    if not isinstance(value, str) or not value:
        return f"expected a variant spec such as rn or rv+flk:p=0.2, got {value!r}"
    if value.endswith((".yaml", ".yml")):
        return None  # a variant file: the train tool reads and checks it
    for stage in value.split("+"):
        name = stage.split(":", 1)[0]
        if name not in VARIANT_STAGES:
            return f"unknown variant stage '{name}' in '{value}' (allowed: {', '.join(VARIANT_STAGES)})"
    return None


def _is_int(value, minimum):
    return isinstance(value, int) and not isinstance(value, bool) and value >= minimum


def yaml_text(value):
    """The value as the train tool reads it back from --set name=VALUE (YAML flow text)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(yaml_text(v) for v in value) + "]"
    return str(value)


def train_arguments(options):
    """The train command-line arguments for a run's options (without --out)."""
    arguments = []
    for name in FLAGS:
        if name in options:
            arguments += [f"--{name}", yaml_text(options[name])]
    for name, value in options.items():
        if name not in FLAGS:
            arguments += ["--set", f"{name}={yaml_text(value)}"]
    return arguments

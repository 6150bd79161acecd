"""The train tool's options as an experiment file writes them: the names it registers (train
--describe), checked early so that a typo in an experiment file is reported with its place in the
file, and the command line that passes a run's options to the tool.

The train tool itself stays the authority: before anything runs, the sweep also lets it check
every run's options (train_tool.check_options), which catches what these checks leave to it
(an option that does not apply to an algorithm, a value out of range).
"""

import re

from .registry import registry

# The options every run must state: what it trains, and its budget (the report quotes it).
REQUIRED = ("task", "algo", "steps")


def check_option(name, value):
    """Returns a message when the value cannot be right for the option, else None."""
    if isinstance(value, dict):
        return "expected a value, got a mapping"
    if isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        return "expected a value or a flat list"
    known = registry()
    if name == "task" and value not in known.tasks and not str(value).endswith((".yaml", ".yml")):
        return f"unknown task '{value}' (allowed: {', '.join(known.tasks)})"
    if name == "algo" and value not in known.algorithms:
        return f"unknown algorithm '{value}' (allowed: {', '.join(known.algorithms)})"
    if name == "variant":
        return _check_variant(value)
    if name == "reward" and not any(re.fullmatch(re.escape(form).replace("N", "[1-9][0-9]*"), str(value))
                                    for form in known.reward_forms):
        return f"unknown reward '{value}' (allowed: {', '.join(known.reward_forms)})"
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
    known = registry()
    if value == known.fully_observed:
        return None
    allowed = [known.fully_observed] + known.stages
    for stage in value.split("+"):
        name = stage.split(":", 1)[0]
        if name not in known.stages:
            return f"unknown variant stage '{name}' in '{value}' (allowed: {', '.join(allowed)})"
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
    flags = registry().flags
    arguments = []
    for name in flags:
        if name in options:
            arguments += [f"--{name}", yaml_text(options[name])]
    for name, value in options.items():
        if name not in flags:
            arguments += ["--set", f"{name}={yaml_text(value)}"]
    return arguments

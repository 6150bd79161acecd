"""What the train tool knows, read from `train --describe`: the registries of tasks, degradation
stages and algorithms, every option with its type and the algorithms it applies to, each
algorithm's defaults and labels, and the reward forms. The Python tools keep no copy of their own;
a tool that takes --train names the tool to ask (use), the others ask the package's own.
"""

import json
import os
import subprocess
from functools import lru_cache
from pathlib import Path

from .errors import BadInput

# The package's folder: the source tree, or <prefix>/share/pomdp_rl of an install space (where the
# scripts and this package are installed under scripts/, as in the source tree).
PACKAGE_ROOT = Path(__file__).resolve().parents[2]
# Where the package's programs are: the source tree's devel space, or the install space's
# <prefix>/lib/pomdp_rl (catkin's layout).
TOOL_FOLDERS = [PACKAGE_ROOT / "devel" / "lib" / "pomdp_rl", PACKAGE_ROOT.parents[1] / "lib" / "pomdp_rl"]

_train_path = None  # set by use(); None: the package's train tool


def find_tool(name, path=None):
    """A tool of the package: --NAME PATH, else the package's own (its devel or install space)."""
    if path:
        tool = Path(path)
    else:
        found = [folder / name for folder in TOOL_FOLDERS if os.access(folder / name, os.X_OK)]
        tool = found[0] if found else TOOL_FOLDERS[0] / name
    if not (tool.is_file() and os.access(tool, os.X_OK)):
        how = "" if path else f" (build it with scripts/build, or name it with --{name} PATH)"
        raise BadInput(f"{name}: no {name} tool at {tool}{how}")
    return str(tool.resolve())


def find_train(path=None):
    """The train tool: --train PATH, else the package's own."""
    return find_tool("train", path)


def use(train):
    """Makes `train` (a path, or None for the package's) the tool whose registries are read."""
    global _train_path
    _train_path = train


def registry():
    """The Registry of the tool chosen with use()."""
    return _describe(find_train(_train_path))


@lru_cache(maxsize=None)
def _describe(train):
    result = subprocess.run([train, "--describe"], capture_output=True, text=True)
    if result.returncode != 0:
        raise BadInput(f"train: {train} --describe failed (exit {result.returncode}): {result.stderr.strip()}")
    return Registry(json.loads(result.stdout))


class Registry:
    def __init__(self, data):
        self.data = data
        self._algorithms = {a["name"]: a for a in data["algorithms"]}
        self._stages = {s["name"]: s for s in data["stages"]}
        self._tasks = {t["name"]: t for t in data["tasks"]}

    @property
    def tasks(self):
        return list(self._tasks)

    @property
    def algorithms(self):
        return list(self._algorithms)

    @property
    def stages(self):
        return list(self._stages)

    @property
    def fully_observed(self):
        return self.data["fully_observed_variant"]

    def canonical_observer(self, spec):
        """An observer spec as the train tool keeps it: every parameter by name, defaults filled in
        ("stack:4" -> "stack:k=4", "hold+fd" -> "hold+fd:dt=1"); a spec this cannot read (an
        unknown name, a value that is no number) is returned as it is, for the train tool to refuse."""
        spec = str(spec)
        if spec == self.no_observer:
            return spec
        observers = {o["name"]: o for o in self.data.get("observers", [])}
        parts = []
        for part in spec.split("+"):
            name, _, given = part.partition(":")
            if name not in observers:
                return spec
            parameters = observers[name]["parameters"]
            values = {}
            for i, item in enumerate(given.split(",") if given else []):
                key, eq, value = item.partition("=")
                if not eq:
                    if i >= len(parameters):
                        return spec
                    key, value = parameters[i]["name"], item
                try:
                    values[key] = float(value)
                except ValueError:
                    return spec
            texts = [f"{p['name']}={_shortest_text(values.get(p['name'], p['default']))}" for p in parameters]
            parts.append(name + (":" + ",".join(texts) if texts else ""))
        return "+".join(parts)

    @property
    def no_observer(self):
        """The observer value of a run without one ("none"; a tool that predates observers has none)."""
        return self.data.get("no_observer", "none")

    @property
    def reward_forms(self):
        """original, avg:N, sum:N: N an integer >= 1."""
        return self.data["reward_forms"]

    @property
    def flags(self):
        """The options with a flag of their own on the train command line."""
        return [o["name"] for o in self.data["options"] if o["flag"]]

    @property
    def build(self):
        """The tool's build id (provenance.yaml's build.id), or None for a tool that predates it."""
        return (self.data.get("build") or {}).get("id")

    @property
    def results_format_version(self):
        """The format_version of the config.yaml this tool writes."""
        return self.data["results_format_version"]

    def task_title(self, task):
        """The task's name in the paper's tables (Ant, HalfCheetah, ...)."""
        return self._tasks[task]["title"] if task in self._tasks else str(task)

    def algorithm(self, algo):
        return self._algorithms.get(algo)

    def family(self, algo):
        """Algorithms of one family are one implementation with other presets (mtd3 is td3, n = 5)."""
        return self._algorithms[algo]["family"] if algo in self._algorithms else algo

    def defaults(self, algo):
        """The config.yaml a run of `algo` writes with no other option."""
        return dict(self._algorithms[algo]["defaults"])

    def label(self, config):
        """The report's label of a run's algorithm: TD3, MTD3(5), LSTM-TD3(5), PPO(R(1),R(1)), ..."""
        algorithm = self._algorithms.get(config.get("algo"))
        if algorithm is None:
            return str(config.get("algo"))
        values = dict(algorithm["defaults"], **config)
        form = algorithm["label"]
        if algorithm["multi_step_label"] and values.get("n", 1) > 1:
            form = algorithm["multi_step_label"]
        label = form.format(**values)
        return label + (" auto-α" if values.get("automatic_alpha") else "")

    def label_order(self):
        """The algorithms' labels at their defaults, in the registry's order (the paper's columns first)."""
        return list(dict.fromkeys(self.label({"algo": a}) for a in self._algorithms))

    def algorithm_labelled(self, label):
        """The algorithm whose label at its defaults is `label` (TD3 -> td3, MTD3(5) -> mtd3)."""
        for algo in self._algorithms:
            if self.label({"algo": algo}) == label:
                return algo
        raise BadInput(f"algo: no registered algorithm is labelled {label} at its defaults")

    def multi_step_form(self, algo):
        """The algorithm of algo's family whose default is a multi-step target (td3 -> mtd3)."""
        for name, a in self._algorithms.items():
            if a["family"] == self.family(algo) and a["defaults"].get("n", 1) > 1:
                return name
        raise BadInput(f"algo: {algo} has no multi-step form")

    def is_epoch_based(self, algo):
        """An on-policy algorithm that trains on epochs of steps_per_epoch steps (PPO and its forms)."""
        return "steps_per_epoch" in self._algorithms.get(algo, {}).get("options", [])


def _shortest_text(value):
    """A number as the train tool writes a stage's parameter (base::shortest_text): %g from 12
    significant digits, more only where needed to read back the same double."""
    for precision in range(12, 18):
        text = f"{value:.{precision}g}"
        if float(text) == value:
            return text
    return text

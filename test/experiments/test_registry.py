#!/usr/bin/env python3
"""The registries have one home, the train tool (train --describe): the Python tools keep no name
of a task, an algorithm or a stage of their own, and the docs' tables list exactly what the tool
registers, with its defaults and ranges."""
import ast
import re
import subprocess
import unittest

import common
from pomdp_rl_experiments import registry
from pomdp_rl_experiments.paper_table import load_paper_table

TOOLS = sorted((common.SCRIPTS / "pomdp_rl_experiments").glob("*.py")) + \
    [common.SCRIPTS / name for name in ("sweep", "report", "diagnose")]


def number(value):
    return f"{value:g}"


class PythonToolsHoldNoNames(unittest.TestCase):
    def test_no_registered_name_is_written_in_a_tool(self):
        known = registry.registry()
        names = set(known.tasks) | set(known.algorithms) | set(known.stages) | {known.fully_observed}
        found = []
        for path in TOOLS:
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.Constant) and isinstance(node.value, str):
                    words = set(re.findall(r"[a-z0-9_]+", node.value))
                    if node.value in names or (words & names and re.fullmatch(r"[a-z0-9_, ]+", node.value)):
                        found.append(f"{path.name}:{node.lineno}: {node.value!r}")
        self.assertEqual(found, [], "names that belong to the train tool's registries")

    def test_the_registry_is_the_tools(self):
        known = registry.registry()
        paper = list(dict.fromkeys(task for task, _, _ in load_paper_table()))  # the table's rows, in order
        self.assertEqual(known.tasks[:len(paper)], paper)  # the paper's robots first, in its order
        self.assertEqual(known.label({"algo": "td3", "n": 3}), "MTD3(3)")
        self.assertEqual(known.label({"algo": "mtd3"}), "MTD3(5)")
        self.assertEqual(known.label({"algo": "lstm_td3"}), "LSTM-TD3(5)")
        self.assertEqual(known.algorithm_labelled("SAC"), "sac")
        self.assertEqual(known.multi_step_form("sac"), "msac")
        self.assertEqual(known.family("msac"), known.family("sac"))


# The tests that may name several registered names in a row: the experiment files' tests name the
# runs each study's design holds, which is the study's, not the registry's.
DESIGN_TESTS = {"test_experiment_files.py"}


def name_lists(text, names):
    """(line, text) of each run of three or more registered names of one kind written in a row,
    apart only by commas, quotes, brackets and spaces, as a hand-written list of them is."""
    alternatives = "|".join(sorted(map(re.escape, names), key=len, reverse=True))
    name = rf"(?<![\w.+:-])(?:{alternatives})(?![\w+:-])"
    found = []
    for match in re.finditer(rf"{name}(?:[\s,\"'\[\](){{}}]+{name}){{2,}}", text):
        if len(set(re.findall(r"[\w]+", match.group(0))) & set(names)) >= 3:
            found.append((text.count("\n", 0, match.start()) + 1, match.group(0)))
    return found


class TestsHoldNoNames(unittest.TestCase):
    """A test builds its lists of tasks, stages and algorithms from the registries (task_names(),
    stage_types(), algorithm_types(), train --describe), so that a new one is covered as added."""

    def files(self):
        return [p for p in sorted((common.REPO / "test").rglob("*"))
                if p.suffix in (".cpp", ".h", ".py", ".sh") and p.name not in DESIGN_TESTS]

    def test_no_test_lists_registered_names(self):
        known = registry.registry()
        kinds = {"task": known.tasks, "algorithm": known.algorithms, "stage": known.stages + [known.fully_observed]}
        found = [f"{path.relative_to(common.REPO)}:{line}: {kind}s {text!r}"
                 for path in self.files() for kind, names in kinds.items()
                 for line, text in name_lists(path.read_text(), names)]
        self.assertEqual(found, [], "lists that belong to the registries")

    def test_the_scan_finds_a_list(self):
        a, b, c, d = registry.registry().tasks[:4]
        names = [a, b, c, d]
        self.assertEqual(len(name_lists(f'TASKS = ["{a}", "{b}",\n "{c}"]', names)), 1)
        self.assertEqual(len(name_lists(f"(allowed: {a}, {b}, {c}, {d})", names)), 1)
        self.assertEqual(name_lists(f'make_task({{"{a}", ""}}); other = "{b}";', names), [])
        self.assertEqual(name_lists(f"{a}+{b}:p=0.3+{c}", names), [])  # joined by '+': a variant's form
        self.assertEqual(name_lists(f"{a}_{b}_{c}", names), [])  # a run's name


class DocsAgreeWithTheRegistry(unittest.TestCase):
    def table_rows(self, path, heading):
        text = (common.REPO / path).read_text()
        section = text[text.index(heading):]
        section = section[:section.index("\n\n", section.index("|---"))]
        lines = [line for line in section.splitlines() if line.startswith("|")][2:]  # below the header
        return [[cell.strip() for cell in line.strip("|").split("|")] for line in lines]

    def test_readme_lists_every_stage_with_its_defaults_and_ranges(self):
        rows = {}
        for spec, _, ranges in self.table_rows("README.md", "## Partial-observability variants"):
            match = re.fullmatch(r"`(\w+)(?:\[:(.*)\])?`", spec)
            self.assertIsNotNone(match, spec)
            rows[match.group(1)] = (match.group(2) or "", ranges)
        stages = registry.registry().data["stages"]
        self.assertEqual(list(rows), ["mdp"] + [s["name"] for s in stages])
        for stage in stages:
            defaults = ",".join(f"{p['name']}={number(p['default'])}" for p in stage["parameters"])
            ranges = ", ".join(("integer " if p["type"] == "integer" else "") + p["name"] +
                               (f" >= {number(p['min'])}" if p["max"] is None
                                else f" in [{number(p['min'])}, {number(p['max'])}]") for p in stage["parameters"])
            self.assertEqual(rows[stage["name"]], (defaults, ranges), stage["name"])

    def test_observer_docs_list_every_observer_with_its_parameters(self):
        rows = self.table_rows("docs/observers.md", "## The observers and their equations")
        documented = [row[0].strip("`") for row in rows]
        observers = registry.registry().data["observers"]
        self.assertEqual(documented, [":".join([o["name"], ",".join(p["name"] for p in o["parameters"])])
                                      if o["parameters"] else o["name"] for o in observers])
        self.assertEqual(registry.registry().no_observer, "none")

    def test_observer_specs_are_made_canonical_as_the_train_tool_writes_them(self):
        known = registry.registry()
        result = subprocess.run([common.TRAIN, "--observer", "hold+fd+stack:3+kf:0.001", "--check"],
                                capture_output=True, text=True, timeout=120)
        self.assertIn("observer hold+fd:dt=1+stack:k=3+kf:q=0.001,r=0.01", result.stdout, result.stderr)
        self.assertEqual(known.canonical_observer("hold+fd+stack:3+kf:0.001"), "hold+fd:dt=1+stack:k=3+kf:q=0.001,r=0.01")
        self.assertEqual(known.canonical_observer("fd:dt=0.008"), "fd:dt=0.008")
        self.assertEqual(known.canonical_observer("none"), "none")
        self.assertEqual(known.canonical_observer("median"), "median")  # the train tool refuses it

    def test_training_docs_list_every_algorithm_and_option(self):
        known = registry.registry()
        algorithms = [row[0].strip("`") for row in self.table_rows("docs/training.md", "## Algorithms")]
        self.assertEqual(sorted(algorithms), sorted(known.algorithms))
        options = {name for row in self.table_rows("docs/training.md", "## Defaults")
                   for name in row[0].split(", ")}
        self.assertEqual(options, {o["name"] for o in known.data["options"]})


if __name__ == "__main__":
    common.main()

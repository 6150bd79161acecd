#!/usr/bin/env python3
"""The registries have one home, the train tool (train --describe): the Python tools keep no name
of a task, an algorithm or a stage of their own, and the docs' tables list exactly what the tool
registers, with its defaults and ranges."""
import ast
import re
import unittest

import common
from pomdp_rl_experiments import registry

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
        self.assertEqual(known.tasks[:4], ["ant", "half_cheetah", "hopper", "walker2d"])  # the paper's order
        self.assertEqual(known.label({"algo": "td3", "n": 3}), "MTD3(3)")
        self.assertEqual(known.label({"algo": "mtd3"}), "MTD3(5)")
        self.assertEqual(known.label({"algo": "lstm_td3"}), "LSTM-TD3(5)")
        self.assertEqual(known.algorithm_labelled("SAC"), "sac")
        self.assertEqual(known.multi_step_form("sac"), "msac")
        self.assertEqual(known.family("msac"), known.family("sac"))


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

    def test_training_docs_list_every_algorithm_and_option(self):
        known = registry.registry()
        algorithms = [row[0].strip("`") for row in self.table_rows("docs/training.md", "## Algorithms")]
        self.assertEqual(sorted(algorithms), sorted(known.algorithms))
        options = {name for row in self.table_rows("docs/training.md", "## Defaults")
                   for name in row[0].split(", ")}
        self.assertEqual(options, {o["name"] for o in known.data["options"]})


if __name__ == "__main__":
    common.main()

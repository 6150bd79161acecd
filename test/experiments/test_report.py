"""The report on a results tree built by hand, whose answers are known: the maximum-average-return
rule, Student t-tests checked against the textbook formulas (t from the pooled variance, p from
the closed form of the t distribution with 2 and 4 degrees of freedom), the table's layout and
markers, the proportion counts (also on the paper's own table, where the paper states them),
the smoothing, the files, and the refusal of a tree whose seeds of one cell disagree; the field's
statistics beside the paper's (IQM and bootstrap intervals, probability of improvement, Welch,
seeds needed) on known data, "not computed" where too few runs are, unreadable run files, and the
builds of the runs from their provenance.yaml."""

import csv
import math
import re
import shutil
import subprocess
import tempfile
import unittest
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml
from scipy.ndimage import gaussian_filter1d

import common
from pomdp_rl_experiments import field_stats
from pomdp_rl_experiments.cell_claims import CellClaim, cell_claims, claims_table
from pomdp_rl_experiments.cells import Cell, RunResult, read_results
from pomdp_rl_experiments.colours import distinct_colours
from pomdp_rl_experiments.field_section import (CLAIM_CSV_COLUMNS, cell_iqm, claim_csv_fields, claim_statistics,
                                                claims_statistics_table, iqm_table)
from pomdp_rl_experiments.hypotheses import compare, summaries, verdicts
from pomdp_rl_experiments.paper_table import load_paper_table
from pomdp_rl_experiments.plots import cell_curve, default_smoothing, seed_markers
from pomdp_rl_experiments.provenance import Provenance, builds_section, cell_builds, read_provenance
from pomdp_rl_experiments.report import one_condition_note, robustness_ratios
from pomdp_rl_experiments.stats import mean_ci95, student_t_test

# The maximum average return of each seed (0, 1, 2) of each cell.
BEST = {
    ("hopper", "mdp", "ppo"): [30, 40, 50], ("hopper", "mdp", "td3"): [100, 120, 110],
    ("hopper", "mdp", "mtd3"): [90, 95, 130],
    ("hopper", "rn", "ppo"): [45, 35, 40], ("hopper", "rn", "td3"): [20, 25, 30],
    ("hopper", "rn", "mtd3"): [50, 60, 70],
    ("walker2d", "mdp", "ppo"): [200, 210, 220], ("walker2d", "mdp", "td3"): [400, 380, 390],
    ("walker2d", "mdp", "mtd3"): [395, 405, 400],
    ("walker2d", "rn", "ppo"): [150, 170, 160], ("walker2d", "rn", "td3"): [60, 50, 55],
    ("walker2d", "rn", "mtd3"): [400, 420, 410],
}


def config(task, variant, algo, seed, **changes):
    c = {"task": task, "model_path": "", "variant": variant, "reward": "original", "algo": algo, "seed": seed,
         "steps": 8000, "eval_every": 2000, "eval_episodes": 5}
    if algo == "ppo":
        c.update(clip=0.2, lam=0.97)
    else:
        c.update(start_steps=10000, n=5 if algo == "mtd3" else 1, act_noise=0.1)
    c.update(changes)
    return c


def make_run(root, name, cfg, returns, complete=True, seconds_per_evaluation=1):
    folder = Path(root) / name
    folder.mkdir(parents=True)
    (folder / "config.yaml").write_text(yaml.safe_dump(cfg))
    with open(folder / "progress.csv", "w") as f:
        f.write("step,eval_return_mean,eval_return_std,eval_length_mean,wall_time_s\n")
        for i, r in enumerate(returns):
            f.write(f"{2000 * (i + 1)},{r},1.0,100,{seconds_per_evaluation * (i + 1)}\n")
    if complete:
        (folder / "COMPLETE").write_text("step: 8000\n")


def series(best):
    """Evaluations whose maximum is `best`, neither the first nor the last."""
    return [0.5 * best, best, 0.9 * best, 0.7 * best]


def student(a, b):
    """t and df of the two-sample t-test with pooled variance, from its formula."""
    na, nb = len(a), len(b)
    ma, mb = sum(a) / na, sum(b) / nb
    pooled = (sum((x - ma) ** 2 for x in a) + sum((x - mb) ** 2 for x in b)) / (na + nb - 2)
    return (ma - mb) / math.sqrt(pooled * (1 / na + 1 / nb)), na + nb - 2


def two_sided_p(t, df):
    """The closed forms of P(|T| > |t|) for 2 and 4 degrees of freedom."""
    if df == 2:
        return 1 - abs(t) / math.sqrt(2 + t * t)
    if df == 4:
        s = abs(t) / math.sqrt(4 + t * t)
        return 1 - 1.5 * s * (1 - s * s / 3)
    raise ValueError(df)


def test_text(a, b):
    t, df = student(a, b)
    return f"t({df})={t:.2f}; p={two_sided_p(t, df):.1e}", two_sided_p(t, df) < 0.05


def mean(values):
    return sum(values) / len(values)


class ReportOnKnownResults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = Path(tempfile.mkdtemp(prefix="report_test_"))
        cls.runs = cls.work / "runs"
        for (task, variant, algo), bests in BEST.items():
            for seed, best in enumerate(bests):
                make_run(cls.runs, f"{task}_{variant}_{algo}_s{seed}", config(task, variant, algo, seed), series(best))
        make_run(cls.runs, "hopper_mdp_td3_s9", config("hopper", "mdp", "td3", 9), [1e6], complete=False)
        cls.out = cls.work / "report"
        cls.result = common.tool("report", cls.runs, "--out", cls.out)
        cls.table = (cls.out / "table_max_avg_return.md").read_text() if cls.result.returncode == 0 else ""
        cls.report = (cls.out / "report.md").read_text() if cls.result.returncode == 0 else ""

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def test_runs(self):
        self.assertEqual(self.result.returncode, 0, self.result.stdout + self.result.stderr)
        self.assertIn("36 complete runs in 12 cells", self.result.stdout)

    def test_maximum_average_return_of_each_run(self):
        with open(self.out / "cells.csv") as f:
            rows = {(r["task"], r["variant"], r["label"]): r for r in csv.DictReader(f)}
        self.assertEqual(len(rows), 12)
        self.assertEqual([float(v) for v in rows[("hopper", "MDP", "PPO")]["values"].split()], [30, 40, 50])
        self.assertEqual(float(rows[("walker2d", "P-RN", "MTD3(5)")]["mean"]), 410.0)
        self.assertEqual(rows[("hopper", "P-RN", "TD3")]["seeds"], "0 1 2")
        self.assertEqual(float(rows[("hopper", "P-RN", "TD3")]["paper"]), 597.15)

    def test_table_layout_and_figures(self):
        lines = self.table.splitlines()
        self.assertEqual(lines[0], "| Task | Version | | PPO | TD3 | MTD3(5) |")
        self.assertEqual(lines[1], "|---|---|---|---:|---:|---:|")
        # Hopper's MDP block: Return, PPO vs, Orig vs; its P-RN block adds MDP vs.
        self.assertEqual(lines[2],
                         "| Hopper | MDP | Return | 40.0 (2602.18) | **✓110.0 (3674.87)** | ✓105.0 (3474.84) |")
        self.assertEqual([line.split("|")[3].strip() for line in lines[2:9]],
                         ["Return", "PPO vs", "Orig vs", "Return", "PPO vs", "Orig vs", "MDP vs"])
        self.assertEqual([part.strip() for part in lines[5].split("|")[1:4]], ["", "P-RN", "Return"])
        self.assertTrue(lines[9].startswith("| Walker2d | MDP | Return |"))
        self.assertEqual(len(lines), 2 + 3 + 4 + 3 + 4)
        walker_rn = lines[12]
        self.assertEqual(walker_rn,
                         "|  | P-RN | Return | 160.0 (2290.53) | ✗55.0 (673.22) | **✓★410.0 (3194.54)** |")

    def test_t_tests_against_the_formulas(self):
        def cell(row, column):
            return self.table.splitlines()[row].split("|")[4 + column].strip()

        def expected(a, b):
            text, significant = test_text(a, b)
            return f"**{text}**" if significant else text

        h = lambda v, a: BEST[("hopper", v, a)]  # noqa: E731
        self.assertEqual(cell(3, 1), expected(h("mdp", "ppo"), h("mdp", "td3")))  # PPO vs TD3
        self.assertEqual(cell(3, 2), expected(h("mdp", "ppo"), h("mdp", "mtd3")))  # PPO vs MTD3(5)
        self.assertEqual(cell(4, 2), expected(h("mdp", "td3"), h("mdp", "mtd3")))  # Orig vs: TD3 vs MTD3(5)
        self.assertEqual(cell(4, 1), "–")
        self.assertEqual(cell(8, 1), expected(h("mdp", "td3"), h("rn", "td3")))  # MDP vs on the POMDP
        self.assertEqual(cell(8, 0), expected(h("mdp", "ppo"), h("rn", "ppo")))
        self.assertEqual(cell(3, 1), "**t(4)=-8.57; p=1.0e-03**")  # as worked out on paper

    def test_proportions_and_hypotheses(self):
        pomdp_td3 = [mean(BEST[(t, "rn", "td3")]) for t in ("hopper", "walker2d")]
        pomdp_mtd3 = [mean(BEST[(t, "rn", "mtd3")]) for t in ("hopper", "walker2d")]
        text, _ = test_text(pomdp_td3, pomdp_mtd3)
        self.assertIn(f"| TD3 < MTD3(5) | POMDPs | 2/2 | {text} | 2/2 |", self.report)
        self.assertIn("| PPO < TD3 | MDPs | 2/2 |", self.report)
        self.assertIn("| TD3 < PPO | POMDPs | 2/2 |", self.report)
        self.assertIn("| H1 | TD3 and SAC beat PPO on MDPs, PPO beats them on POMDPs | supported | supported |",
                      self.report)
        self.assertIn("| H2(1) | MTD3(n) and MSAC(n) with n > 1 beat TD3 and SAC on POMDPs | supported | supported |",
                      self.report)
        self.assertIn("| H3 | an accumulated reward helps TD3 and SAC as much as multi-step targets | not tested |",
                      self.report)

    def test_budget_and_left_out_runs(self):
        self.assertIn("Budget: 8000 steps per run, 3 seed(s) per cell (seeds 0, 1, 2), evaluation every 2000 "
                      "steps over 5 episodes; 36 complete runs in 12 cells.", self.report)
        self.assertIn("Left out, without COMPLETE (1): hopper_mdp_td3_s9.", self.report)
        self.assertNotIn("1000000", self.table)

    def test_latex_and_figures(self):
        tex = (self.out / "table_max_avg_return.tex").read_text()
        self.assertIn(r"\begin{tabular}{lll|rrr}", tex)
        self.assertIn(r"\textbf{\checkmark{}110.0 (3674.87)}", tex)
        self.assertIn(r"\cellcolor{green!25}t(4)=-8.57; p=1.0e-03", tex)
        self.assertIn(r"\cellcolor{gray!25}$\times$55.0 (673.22)", tex)  # TD3 below PPO on a POMDP
        self.assertIn(r"\cellcolor{red!25}\textbf{\checkmark{}$\bigstar$410.0 (3194.54)}", tex)
        names = sorted(p.name for p in (self.out / "curves").glob("*.png"))
        self.assertEqual(names, ["hopper_mdp.png", "hopper_p_rn.png", "walker2d_mdp.png", "walker2d_p_rn.png"])
        for png in list((self.out / "curves").glob("*.png")) + [self.out / "bars" / "average_return_over_tasks.png"]:
            self.assertEqual(png.read_bytes()[:8], b"\x89PNG\r\n\x1a\n", png)
            self.assertIn(f"]({png.relative_to(self.out)})", self.report)

    def test_the_fields_statistics(self):
        from scipy import stats
        with open(self.out / "cells.csv") as f:
            cells = {(r["task"], r["variant"], r["label"]): r for r in csv.DictReader(f)}
        with open(self.out / "claims.csv") as f:
            claims = [r for r in csv.DictReader(f) if r["figure"] == "eval"]
        # Final figure of series(best): the mean of its 4 evaluations, 0.775 best; 3 runs: the IQM is the mean.
        ppo = cells[("hopper", "MDP", "PPO")]
        self.assertAlmostEqual(float(ppo["iqm_final"]), 0.775 * 40, places=3)
        self.assertLess(float(ppo["iqm_final_low"]), float(ppo["iqm_final"]))
        self.assertEqual(ppo["iqm_final_note"], "")
        self.assertEqual(ppo["build_mark"], "unknown build (3 runs without a build id)")
        values = {key: [float(v) for v in row["values"].split()] for key, row in cells.items()}
        checked = 0
        for c in claims:  # those between two algorithms on one variant: "PPO > TD3 on P-RN", "TD3 > PPO on MDP"
            found = re.fullmatch(r"(\S+) > (\S+) on (\S+)", c["claim"])
            if not found:
                continue
            a, b = values[(c["task"], found.group(3), found.group(1))], values[(c["task"], found.group(3), found.group(2))]
            self.assertEqual(float(c["welch_p"]), float(f"{stats.ttest_ind(a, b, equal_var=False).pvalue:.4g}"))
            checked += 1
        self.assertGreaterEqual(checked, 6)
        inversion = next(c for c in claims if c["task"] == "walker2d" and c["claim"] == "PPO > TD3 on P-RN")
        self.assertEqual((inversion["p_improvement"], inversion["p_improvement_low"], inversion["p_improvement_high"]),
                         ("1.0000", "1.0000", "1.0000"))  # 150, 170, 160 against 60, 50, 55
        self.assertIn("## The field's statistics", self.report)
        self.assertIn("| walker2d | PPO > TD3 on P-RN | 3 vs 3 |", self.report)
        for name in ("hopper_mdp", "hopper_p_rn", "walker2d_mdp", "walker2d_p_rn"):
            self.assertIn(f"](profiles/{name}.png)", self.report)
            self.assertEqual((self.out / "profiles" / f"{name}.png").read_bytes()[:8], b"\x89PNG\r\n\x1a\n")
        with open(self.out / "profiles" / "performance_profiles.csv") as f:
            rows = [r for r in csv.DictReader(f) if (r["task"], r["variant"], r["figure"], r["algorithm"]) ==
                    ("hopper", "MDP", "maximum", "PPO")]
        profile = [(float(r["threshold"]), float(r["fraction_above"])) for r in rows]
        np.testing.assert_allclose(profile[:4], [(30, 2 / 3), (40, 1 / 3), (50, 0), (90, 0)], atol=1e-4)
        self.assertEqual(len(profile), 9)  # every run's figure of the panel: PPO's, TD3's and MTD3(5)'s


class ReportRefusesMismatchedSeeds(unittest.TestCase):
    def refused(self, extra_name, extra_config):
        with tempfile.TemporaryDirectory(prefix="report_bad_") as work:
            runs = Path(work) / "runs"
            make_run(runs, "hopper_rn_td3_s0", config("hopper", "rn", "td3", 0), [1, 2])
            make_run(runs, extra_name, extra_config, [1, 2])
            result = common.tool("report", runs, "--out", Path(work) / "report")
            self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
            self.assertFalse((Path(work) / "report").exists())
            return result.stderr

    def test_seeds_of_one_cell_with_another_option(self):
        message = self.refused("hopper_rn_td3_s1", config("hopper", "rn", "td3", 1, start_steps=1000))
        self.assertIn("runs hopper_rn_td3_s0 and hopper_rn_td3_s1 are both hopper P-RN TD3 but differ in "
                      "start_steps (10000 and 1000)", message)

    def test_one_seed_twice(self):
        message = self.refused("copy", config("hopper", "rn", "td3", 0))
        self.assertIn("runs copy and hopper_rn_td3_s0 are both hopper P-RN TD3 with seed 0", message)

    def test_other_settings_are_other_cells(self):
        with tempfile.TemporaryDirectory(prefix="report_cells_") as work:
            runs = Path(work) / "runs"
            make_run(runs, "a", config("hopper", "rn", "td3", 0), [1, 2])
            make_run(runs, "b", config("hopper", "rn", "td3", 0, act_noise=0.01), [3, 4])
            make_run(runs, "c", config("hopper", "rn", "td3", 0, reward="avg:5"), [5, 6])
            make_run(runs, "d", config("hopper", "rn", "mtd3", 0, n=3), [7, 8])
            make_run(runs, "e", config("hopper", "rn", "td3", 0, observer="stack:k=4"), [9, 10])
            result = common.tool("report", runs, "--out", Path(work) / "report")
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(Path(work) / "report" / "cells.csv") as f:
                labels = [r["label"] for r in csv.DictReader(f)]
            self.assertEqual(sorted(labels), ["MTD3(3)", "TD3", "TD3 σ=0.01", "TD3+avg(5)", "TD3[stack:k=4]"])


def write_episodes(folder, episodes):
    """episodes.csv of (end_step, return) pairs."""
    with open(Path(folder) / "episodes.csv", "w") as f:
        f.write("end_step,episode,length,return,learning_return,terminated,truncated,unstable\n")
        for i, (end, value) in enumerate(episodes):
            f.write(f"{end},{i},100,{value},{value},1,0,0\n")


def trivial_return(task, policy):
    out = subprocess.run([str(common.REPO / "devel" / "lib" / "pomdp_rl" / "rollout"), "--task", task, "--policy",
                          policy, "--episodes", "20", "--seed", "0", "--quiet"], capture_output=True, text=True)
    return float(re.search(r"return (-?[0-9.]+) \+- ", out.stdout).group(1))


class ReportOnBothPpoStatistics(unittest.TestCase):
    """PPO scored by its evaluations (default) or, as the authors' code logs it, by the mean return of
    its training episodes in each 4000-step epoch; random baselines, learned cells, robustness."""

    @classmethod
    def setUpClass(cls):
        cls.work = Path(tempfile.mkdtemp(prefix="report_ppo_"))
        cls.runs = cls.work / "runs"
        for variant, td3, ppo in (("mdp", 400, 300), ("rn", 100, 280)):
            make_run(cls.runs, f"hopper_{variant}_td3_s0", config("hopper", variant, "td3", 0), series(td3))
            make_run(cls.runs, f"hopper_{variant}_ppo_s0", config("hopper", variant, "ppo", 0), series(ppo))
        # Epochs 0-4000 and 4000-8000: training means (10 + 30) / 2 = 20 and (50 + 950) / 2 = 500 on
        # the MDP, 20 and 500 under noise.
        write_episodes(cls.runs / "hopper_mdp_ppo_s0", [(1000, 10), (4000, 30), (6000, 50), (8000, 950)])
        write_episodes(cls.runs / "hopper_rn_ppo_s0", [(1000, 10), (4000, 30), (6000, 500), (8000, 500)])
        cls.results = {}
        for statistic in ("eval", "train"):
            out = cls.work / statistic
            result = common.tool("report", cls.runs, "--out", out, "--ppo-statistic", statistic)
            with open(out / "cells.csv") as f:
                cells = {(r["variant"], r["label"]): r for r in csv.DictReader(f)}
            cls.results[statistic] = (result, cells, (out / "report.md").read_text())

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def test_ppo_figure_under_each_statistic(self):
        for statistic in ("eval", "train"):
            self.assertEqual(self.results[statistic][0].returncode, 0, self.results[statistic][0].stderr)
        self.assertEqual(float(self.results["eval"][1][("MDP", "PPO")]["mean"]), 300.0)
        self.assertEqual(float(self.results["train"][1][("MDP", "PPO")]["mean"]), 500.0)
        self.assertEqual(float(self.results["train"][1][("P-RN", "PPO")]["mean"]), 500.0)
        self.assertEqual(float(self.results["train"][1][("P-RN", "TD3")]["mean"]), 100.0)  # not PPO: evaluations

    def test_tables_captions_and_claims_name_the_statistic(self):
        report = self.results["eval"][2]
        self.assertIn("Statistic: PPO scored like every algorithm, by its deterministic evaluations "
                      "(--ppo-statistic eval)", report)
        self.assertIn("### The same table with PPO scored as the authors' code logs it", report)
        self.assertIn("| hopper | eval | supported |", report)  # TD3 400 > PPO 300 on the MDP, 100 < 280 under RN
        self.assertIn("| hopper | train | rejected |", report)  # PPO's 500 beats TD3's 400 on the MDP too
        # Final figures, the mean of all four evaluations of series(): TD3 310 > PPO 232.5 on the MDP,
        # 77.5 < 217 under RN.
        self.assertIn("| hopper | final | supported |", report)
        tex = (self.work / "train" / "table_max_avg_return.tex").read_text()
        self.assertIn("PPO scored as the authors", tex)

    def test_random_baseline_learned_and_robustness(self):
        cells = self.results["eval"][1]
        random, zero = trivial_return("hopper", "random"), trivial_return("hopper", "zero")
        self.assertAlmostEqual(float(cells[("MDP", "TD3")]["random"]), random, places=3)
        self.assertAlmostEqual(float(cells[("MDP", "TD3")]["zero_action"]), zero, places=3)
        floor = max(random, zero)
        threshold = floor + max(abs(floor), 100)
        for key, value in ((("P-RN", "TD3"), 100), (("MDP", "TD3"), 400), (("MDP", "PPO"), 300)):
            self.assertEqual(cells[key]["learned"], "yes" if value >= threshold else "no", key)
        report = self.results["eval"][2]
        self.assertIn("| hopper | TD3 | 0.75 |", report)  # (400 - 100) / 400
        self.assertIn("| hopper | PPO | 0.07 |", report)  # (300 - 280) / 300

    def test_a_statistic_a_run_cannot_give_is_refused(self):
        with tempfile.TemporaryDirectory(prefix="report_no_window_") as work:
            runs = Path(work) / "runs"
            make_run(runs, "hopper_mdp_ppo_s0", config("hopper", "mdp", "ppo", 0), series(300))
            write_episodes(runs / "hopper_mdp_ppo_s0", [(1000, 10)])  # nothing ends in 4000-8000
            result = common.tool("report", runs, "--out", Path(work) / "report", "--ppo-statistic", "train")
            self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
            self.assertIn("no training episode ended in steps 4000-8000", result.stderr)
            self.assertFalse((Path(work) / "report").exists())
            fallback = common.tool("report", runs, "--out", Path(work) / "report")
            self.assertEqual(fallback.returncode, 0, fallback.stderr)
            self.assertIn("Not available for these runs:", (Path(work) / "report" / "report.md").read_text())


def paper_cells():
    """Cells holding the paper's own table, one 'seed' each."""
    cells = []
    for (task, version, label), value in load_paper_table().items():
        run = RunResult(Path(), f"{task}_{version}_{label}", {"seed": 0}, [1], [value])
        cells.append(Cell(task, version, label, label, True, [run]))
    return cells


class CountsOnThePapersTable(unittest.TestCase):
    """The counting rule reproduces the counts the paper states from its own table."""

    def test_counts(self):
        cells, paper = paper_cells(), load_paper_table()
        self.assertEqual(compare(cells, "TD3", "MTD3(5)", "POMDPs", paper).ratio, "14/16")
        self.assertEqual(compare(cells, "SAC", "MSAC(5)", "POMDPs", paper).ratio, "15/16")
        self.assertEqual(compare(cells, "TD3", "PPO", "POMDPs", paper).ratio, "11/16")
        self.assertEqual(compare(cells, "SAC", "PPO", "POMDPs", paper).ratio, "11/16")
        self.assertEqual(compare(cells, "PPO", "TD3", "MDPs", paper).ratio, "4/4")
        over_pomdps = compare(cells, "TD3", "MTD3(5)", "POMDPs", paper).test
        self.assertEqual(over_pomdps.df, 30)

    def test_verdicts_on_the_papers_table_are_the_papers(self):
        found = {v.hypothesis: v for v in verdicts(summaries(paper_cells(), load_paper_table()))}
        self.assertEqual(found["H1"].text, "supported")
        self.assertEqual(found["H2(1)"].text, "supported")
        self.assertEqual(found["H1"].paper, "supported")
        self.assertEqual(found["H2(2)"].text, "not tested")


class OneCondition(unittest.TestCase):
    """A tree of one task and variant (a small hypotheses study): every count is one comparison,
    and the report says what such a tree can decide and what it cannot."""

    def test_what_one_cell_decides(self):
        paper = load_paper_table()
        cells = [c for c in paper_cells() if (c.task, c.variant) in (("hopper", "P-RN"), ("hopper", "MDP"))]
        self.assertEqual(len({(c.task, c.variant) for c in cells}), 2)
        sections = summaries(cells, paper)
        self.assertEqual({c.total for comparisons in sections.values() for c in comparisons}, {1})
        found = verdicts(sections)
        note = " ".join(one_condition_note(sections, found))
        decided = [v.hypothesis for v in found if v.supported is not None]
        self.assertIn("H1", decided)
        self.assertIn("Decided here, each by those single comparisons: " + ", ".join(decided), note)
        self.assertIn("Not decidable on these runs: " + ", ".join(v.hypothesis for v in found if v.supported is None),
                      note)
        self.assertEqual(one_condition_note(summaries(paper_cells(), paper), verdicts(summaries(paper_cells(), paper))),
                         [])


class LargerClip(unittest.TestCase):
    """H4(2) on cells whose answer is known: supported when a larger clip loses to PPO's 0.2 on
    more than half of the (POMDP, clip) pairs, and its evidence counts those losses."""

    def cells(self, returns):
        cells = []
        for (variant, label), value in returns.items():
            run = RunResult(Path(), f"hopper_{variant}_{label}", {"seed": 0}, [1], [value])
            cells.append(Cell("hopper", variant, label, label.split(" ")[0], " " not in label, [run]))
        return cells

    def verdict(self, returns):
        found = verdicts(summaries(self.cells(returns), {}))
        return next(v for v in found if v.hypothesis == "H4(2)")

    def test_a_larger_clip_that_loses_supports_it(self):
        v = self.verdict({("P-RN", "PPO"): 450, ("P-RN", "PPO ε=0.5"): 340, ("P-RN", "PPO ε=0.99"): 430})
        self.assertIs(v.supported, True)
        self.assertEqual(v.evidence, "PPO beats PPO ε=0.5 on 1/1 POMDPs; PPO beats PPO ε=0.99 on 1/1 POMDPs")

    def test_a_larger_clip_that_wins_rejects_it(self):
        v = self.verdict({("P-RN", "PPO"): 480, ("P-RN", "PPO ε=0.5"): 410, ("P-RN", "PPO ε=0.99"): 900})
        self.assertIs(v.supported, False)  # 1 loss of 2 is no majority
        self.assertEqual(v.evidence, "PPO beats PPO ε=0.5 on 1/1 POMDPs; PPO beats PPO ε=0.99 on 0/1 POMDPs")


class OneSeedCells(unittest.TestCase):
    """What a one-seed matrix asks of the statistics: tests with a single value on one side, and a
    robustness ratio whose MDP return is not positive."""

    def test_t_test_with_one_value_on_a_side_is_the_formulas_and_silent(self):
        for a, b in (([400.0], [100.0, 130.0, 160.0]), ([1.0, 3.0], [2.0]), ([1e6 + 1, 1e6 + 2], [1e6 + 1.5])):
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # scipy's own t-test warns here; ours must not
                test = student_t_test(a, b)
            t, df = student(a, b)
            self.assertEqual(test.df, df)
            self.assertAlmostEqual(test.t, t, places=9)
            if df == 2:
                self.assertAlmostEqual(test.p, two_sided_p(t, df), places=12)
        self.assertEqual(student_t_test([5.0], [5.0]).df, 0)
        self.assertFalse(student_t_test([5.0], [5.0]).defined)

    def test_robustness_ratio_only_of_a_positive_mdp_return(self):
        def cell(variant, label, value):
            return Cell("half_cheetah", variant, label, label, True,
                        [RunResult(Path(), f"{variant}_{label}", {"seed": 0}, [4000], [value])])
        ratios = robustness_ratios([cell("MDP", "TD3", 400.0), cell("P-RV", "TD3", 100.0),
                                    cell("MDP", "LSTM-TD3(5)", -130.0), cell("P-RV", "LSTM-TD3(5)", 1150.0),
                                    cell("MDP", "SAC", 0.0), cell("P-RV", "SAC", 8.0), cell("P-RV", "PPO", 5.0)])
        self.assertEqual(ratios[("half_cheetah", "TD3")], {"P-RV": 0.75})
        self.assertEqual(ratios[("half_cheetah", "LSTM-TD3(5)")], {"P-RV": None})
        self.assertEqual(ratios[("half_cheetah", "SAC")], {"P-RV": None})
        self.assertNotIn(("half_cheetah", "PPO"), ratios)  # no MDP run to compare with


class FinalAverageReturn(unittest.TestCase):
    """Each cell's final figure, the mean of its runs' last 5 evaluations, and the cells that learned
    by the maximum only."""

    def test_final_figure_and_the_cells_it_unmasks(self):
        with tempfile.TemporaryDirectory(prefix="report_final_") as work:
            runs = Path(work) / "runs"
            # TD3: one early evaluation far above the rest, then five at about 200, below Hopper's rule
            # (about 307); PPO: three evaluations, all of them averaged.
            make_run(runs, "hopper_mdp_td3_s0", config("hopper", "mdp", "td3", 0),
                     [50, 900, 200, 200, 200, 200, 250])
            make_run(runs, "hopper_mdp_ppo_s0", config("hopper", "mdp", "ppo", 0), [100, 500, 520])
            result = common.tool("report", runs, "--out", Path(work) / "report")
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            with open(Path(work) / "report" / "cells.csv") as f:
                cells = {r["label"]: r for r in csv.DictReader(f)}
            threshold = max(trivial_return("hopper", "random"), trivial_return("hopper", "zero"))
            threshold += max(abs(threshold), 100)
            self.assertLess(210, threshold)  # the rule the figures below are chosen against
            self.assertGreater(373, threshold)
            self.assertEqual(float(cells["TD3"]["mean"]), 900.0)
            self.assertAlmostEqual(float(cells["TD3"]["final"]), (4 * 200 + 250) / 5, places=3)
            self.assertEqual((cells["TD3"]["learned"], cells["TD3"]["learned_final"]), ("yes", "no"))
            self.assertAlmostEqual(float(cells["PPO"]["final"]), (100 + 500 + 520) / 3, places=3)
            self.assertEqual((cells["PPO"]["learned"], cells["PPO"]["learned_final"]), ("yes", "yes"))
            report = (Path(work) / "report" / "report.md").read_text()
            self.assertIn("| Hopper | MDP | Final | **373.3** | ✗210.0 |", report)
            self.assertIn("Learned by the maximum but not by the final figure (1): hopper MDP TD3 (900.0, final "
                          "210.0).", report)


class CellAgainstCell(unittest.TestCase):
    """The paper's claims between two cells, each with its t(4) test between seeds."""

    def cell(self, variant, label, values):
        runs = [RunResult(Path(), f"{variant}_{label}_s{i}", {"seed": i}, [1], [v]) for i, v in enumerate(values)]
        return Cell("hopper", variant, label, label, True, runs)

    def test_each_claim_with_its_test_and_verdict(self):
        cells = [self.cell("MDP", "PPO", [1, 2, 3]), self.cell("MDP", "TD3", [4, 5, 6]),
                 self.cell("P-RN", "PPO", [10, 11, 12]), self.cell("P-RN", "TD3", [1, 2, 3]),
                 self.cell("P-RN", "MTD3(5)", [2, 3, 4])]
        paper = {("hopper", "P-RN", "PPO"): 2000.0, ("hopper", "P-RN", "TD3"): 900.0}
        claims = {c.claim: c for c in cell_claims(cells, paper)}
        self.assertEqual(set(claims), {"TD3 > PPO on MDP", "PPO > TD3 on P-RN", "MTD3(5) > TD3 on P-RN",
                                       "PPO: MDP > P-RN", "TD3: MDP > P-RN"})
        # TD3 [4, 5, 6] against PPO [1, 2, 3]: a difference of 3, pooled variance 1, t = 3 / sqrt(2/3).
        order = claims["TD3 > PPO on MDP"]
        self.assertEqual(order.test.df, 4)
        self.assertAlmostEqual(order.test.t, 3 / math.sqrt(2 / 3), places=12)
        self.assertAlmostEqual(order.test.p, 0.021312, places=5)
        self.assertEqual(order.verdict, "supported")
        inversion = claims["PPO > TD3 on P-RN"]
        self.assertEqual(inversion.verdict, "supported")
        self.assertEqual(inversion.paper_text, "2000.0 vs 900.0 (yes)")
        gain = claims["MTD3(5) > TD3 on P-RN"]
        self.assertAlmostEqual(gain.test.t, 1 / math.sqrt(2 / 3), places=12)
        self.assertEqual(gain.verdict, "not significant")
        self.assertEqual(claims["PPO: MDP > P-RN"].verdict, "reversed (p < 0.05)")
        self.assertNotIn("MTD3(5): MDP > P-RN", claims)  # no MDP cell of MTD3(5)
        self.assertNotIn("PPO > SAC on P-RN", claims)  # no SAC cell


class TrainingSpeed(unittest.TestCase):
    """Whole-run steps per second of each algorithm, from each run's last wall_time_s."""

    def test_mean_slowest_and_fastest_of_each_algorithm(self):
        with tempfile.TemporaryDirectory() as work:
            runs = Path(work) / "runs"
            # 8000 steps in 4, 8 and 16 s (2000, 1000, 500 steps/s) for TD3 on two tasks; PPO in 2 s.
            for name, task, algo, seed, seconds in [("a", "hopper", "td3", 0, 1), ("b", "hopper", "td3", 1, 2),
                                                    ("c", "walker2d", "td3", 0, 4), ("d", "hopper", "ppo", 0, 0.5)]:
                make_run(runs, name, config(task, "mdp", algo, seed), series(100), seconds_per_evaluation=seconds)
            result = common.tool("report", runs, "--out", Path(work) / "report")
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            report = (Path(work) / "report" / "report.md").read_text()
        self.assertIn("| PPO | 1 | 4000.0 | 4000.0 | 4000.0 | 0.01 |", report)
        self.assertIn(f"| TD3 | 3 | {3500 / 3:.1f} | 500.0 | 2000.0 | {100000 / (3500 / 3) / 3600:.2f} |", report)


class Smoothing(unittest.TestCase):
    def test_gaussian_of_sigma_20_with_edge_padding(self):
        rng = np.random.default_rng(0)
        returns = [list(rng.normal(size=120) * 10 + np.arange(120)) for _ in range(3)]
        runs = [RunResult(Path(), f"s{i}", {"seed": i}, list(range(1, 121)), r) for i, r in enumerate(returns)]
        steps, smoothed, _ = cell_curve(Cell("t", "MDP", "TD3", "TD3", True, runs), sigma_steps=20)
        raw = np.mean(returns, axis=0)
        radius = int(4 * 20 + 0.5)
        weights = np.exp(-0.5 * (np.arange(-radius, radius + 1) / 20.0) ** 2)
        weights /= weights.sum()
        padded = np.concatenate([np.full(radius, raw[0]), raw, np.full(radius, raw[-1])])
        by_hand = [float(np.dot(weights, padded[i:i + 2 * radius + 1])) for i in range(len(raw))]
        self.assertEqual(list(steps), list(range(1, 121)))
        np.testing.assert_allclose(smoothed, by_hand, rtol=1e-10)
        _, unsmoothed, _ = cell_curve(Cell("t", "MDP", "TD3", "TD3", True, runs), sigma_steps=0)
        np.testing.assert_allclose(unsmoothed, raw)

    def test_by_default_the_papers_smoothing_at_the_runs_scale(self):
        # The paper: sigma 20 of 625 evaluations; a run of 120 evaluations gets 20 * 120 / 625.
        rng = np.random.default_rng(1)
        runs = [RunResult(Path(), "s0", {"seed": 0}, list(range(1, 121)), list(rng.normal(size=120)))]
        cell = Cell("t", "MDP", "TD3", "TD3", True, runs)
        np.testing.assert_allclose(cell_curve(cell)[1], cell_curve(cell, sigma_steps=20 * 120 / 625)[1], rtol=1e-12)

    def test_the_width_is_in_steps_the_same_for_every_cell(self):
        # Evaluations every 4000 steps: a width of 16000 steps is 4 evaluations, whatever the run's length.
        rng = np.random.default_rng(2)
        short = Cell("t", "MDP", "A", "A", True, [RunResult(Path(), "a", {"seed": 0}, [4000 * (i + 1) for i in range(25)],
                                                            list(rng.normal(size=25)))])
        long = Cell("t", "MDP", "B", "B", True, [RunResult(Path(), "b", {"seed": 0}, [4000 * (i + 1) for i in range(125)],
                                                           list(rng.normal(size=125)))])
        self.assertAlmostEqual(default_smoothing([short, long]), 20 / 625 * 500000)
        for cell in (short, long):
            raw = np.array(cell.runs[0].returns)
            np.testing.assert_allclose(cell_curve(cell, sigma_steps=16000)[1],
                                       gaussian_filter1d(raw, 4.0, mode="nearest"), rtol=1e-12)


def known_cell(variant, label, values, task="hopper"):
    """A cell of one run per value, seeds 0, 1, ..., with the value as its one evaluation."""
    runs = [RunResult(Path(), f"{task}_{variant}_{label}_s{i}", {"seed": i}, [1], [v]) for i, v in enumerate(values)]
    return Cell(task, variant, label, label, True, runs)


class FieldStatisticsOnKnownData(unittest.TestCase):
    """The field's statistics (field_stats) on values whose answers are worked out by hand."""

    def test_interquartile_mean(self):
        self.assertEqual(field_stats.iqm([1, 2, 3, 100]), 2.5)  # a quarter of 4 cut a side: the mean of 2 and 3
        self.assertEqual(field_stats.iqm([8, 1, 7, 2, 6, 3, 5, 4]), 4.5)  # the mean of 3, 4, 5, 6
        self.assertEqual(field_stats.iqm([1, 2, 30]), 11.0)  # int(0.75) = 0 cut: the mean of 3 runs

    def test_bootstrap_interval_of_the_iqm(self):
        # Of the 27 equally likely resamples of [1, 2, 3], one is all 1 and one all 3 (3.7% each, more
        # than the 2.5% a side the 95% interval leaves out): the interval is [1, 3].
        self.assertEqual(field_stats.iqm_interval([1, 2, 3]), field_stats.Interval(2.0, 1.0, 3.0))
        self.assertEqual(field_stats.iqm_interval([5, 5, 5]), field_stats.Interval(5.0, 5.0, 5.0))
        values = [10, 400, 30, 55, 1000, 70, 80, 90, 20, 60]
        first, again = field_stats.iqm_interval(values), field_stats.iqm_interval(values)
        self.assertEqual(first, again)  # a fixed random_state: the same report from the same tree
        self.assertEqual(first.value, float(np.mean([30, 55, 60, 70, 80, 90])))
        self.assertLess(first.low, first.value)
        self.assertGreater(first.high, first.value)
        self.assertLess(first.high, 400)  # the IQM's interval is not pulled up to the outliers

    def test_probability_of_improvement(self):
        poi = field_stats.probability_of_improvement
        self.assertEqual(poi([1, 2, 3], [0, 0, 0]), 1.0)
        self.assertEqual(poi([0, 0, 0], [1, 2, 3]), 0.0)
        self.assertEqual(poi([1, 1], [1, 1]), 0.5)  # ties count half
        self.assertEqual(poi([1, 2, 3], [2, 2, 2]), 0.5)  # (0 + 1/2 + 1) * 3 of 9 pairs
        self.assertAlmostEqual(poi([3, 4, 5], [1, 2, 6]), 6 / 9)
        self.assertEqual(field_stats.improvement_interval([1, 2, 3], [0, 0, 0]),
                         field_stats.Interval(1.0, 1.0, 1.0))
        i = field_stats.improvement_interval([3, 4, 5], [1, 2, 6])
        self.assertLessEqual(i.low, 6 / 9)
        self.assertGreaterEqual(i.high, 6 / 9)

    def test_welch_is_scipys(self):
        from scipy import stats
        for a, b in (([1, 2, 3], [2, 5, 9]), ([100, 120, 110], [30, 40, 50, 45]), ([1, 1.5], [4, 4.1])):
            welch = field_stats.welch_t_test(a, b)
            expected = stats.ttest_ind(a, b, equal_var=False)
            self.assertEqual(welch.p, expected.pvalue)
            self.assertEqual(welch.t, expected.statistic)
        # Welch-Satterthwaite by hand: variances 1 and 37/3 over 3 values each.
        vx, vy = 1 / 3, 37 / 9
        self.assertAlmostEqual(field_stats.welch_t_test([1, 2, 3], [2, 5, 9]).df,
                               (vx + vy) ** 2 / (vx ** 2 / 2 + vy ** 2 / 2), places=12)

    def test_cohens_d_and_seeds_needed(self):
        self.assertEqual(field_stats.cohens_d([1, 2, 3], [4, 5, 6]), -3.0)  # pooled sd 1
        # The textbook's figures for 80% power, two-sided alpha 0.05: d = 0.8, 0.5, 0.2 need 26, 64, 394 a side.
        self.assertEqual([field_stats.seeds_needed(d) for d in (0.8, 0.5, 0.2)], [26, 64, 394])
        effects = [0.05, 0.1, 0.3, 0.5, 0.8, 1.2, 2, 3, 5, 10, 100, 1e9]
        needed = [field_stats.seeds_needed(d) for d in effects]
        self.assertEqual(needed, sorted(needed, reverse=True))  # more seeds for a smaller effect
        self.assertEqual(needed[-1], 2)
        for d, n in zip(effects, needed):
            self.assertGreaterEqual(field_stats.power(d, n), 0.8)
            if n > 2:
                self.assertLess(field_stats.power(d, n - 1), 0.8)
        self.assertEqual(field_stats.seeds_needed(-0.5), 64)  # the size of the effect, whichever way
        self.assertEqual(field_stats.seeds_needed(0.0), math.inf)
        self.assertEqual(field_stats.power(field_stats.LARGE_EFFECT, 2), 1.0)  # why a larger d is computed as it

    def test_no_interval_from_fewer_than_three_values(self):
        for values in ([1.0], [1.0, 2.0]):
            with self.assertRaises(field_stats.TooFew):
                field_stats.iqm_interval(values)
            with self.assertRaises(field_stats.TooFew):
                field_stats.improvement_interval(values, [1.0, 2.0, 3.0])
            self.assertTrue(math.isnan(mean_ci95(values)[1]))  # the bar charts' t interval too
        self.assertTrue(math.isfinite(mean_ci95([1.0, 2.0, 4.0])[1]))

    def test_performance_profile(self):
        self.assertEqual(field_stats.fraction_above([1, 2, 3, 4], [0, 1, 2.5, 4]), [1.0, 0.75, 0.5, 0.0])

    def test_colours_and_seed_markers_are_distinct(self):
        for n in (1, 5, 10, 11, 20, 21, 60, 61, 100):
            colours = distinct_colours(n)
            self.assertEqual(len(colours), n)
            self.assertEqual(len(set(colours)), n, n)
        markers = seed_markers(range(15))
        self.assertEqual(len(set(markers.values())), 15)
        self.assertEqual(seed_markers([2, 0, 1]), {0: "o", 1: "s", 2: "^"})


class FieldStatisticsOfCellsAndClaims(unittest.TestCase):
    """What the report writes of a cell or a claim where a statistic cannot be computed: a message
    that names the cell, never a number from nothing."""

    def test_cell_of_one_run(self):
        e = cell_iqm(known_cell("P-RN", "TD3", [42.0]))
        self.assertEqual(e.value, 42.0)
        self.assertIsNone(e.interval)
        self.assertEqual(e.note, "not computed: cell hopper P-RN TD3 has 1 run (an interval needs 3)")
        table = iqm_table([e, cell_iqm(known_cell("P-RN", "PPO", [1.0, 2.0, 3.0]))])
        self.assertIn("| hopper | P-RN | TD3 | 1 | 42.0 | 42.0 | not computed: cell hopper P-RN TD3 has 1 run", table)
        self.assertIn("| hopper | P-RN | PPO | 3 | 2.0 | 2.0 | [1.0, 3.0] |", table)
        self.assertIn("has 2 runs (an interval needs 3)", cell_iqm(known_cell("MDP", "TD3", [1.0, 2.0])).note)

    def test_claim_with_a_cell_without_runs(self):
        empty = Cell("hopper", "P-RN", "TD3", "TD3", True, [])
        claim = CellClaim("hopper", "PPO > TD3 on P-RN", "inversion", known_cell("P-RN", "PPO", [1, 2, 3]), empty)
        s = claim_statistics(claim)
        self.assertIsNone(s.welch)
        self.assertIsNone(s.improvement)
        self.assertIn("not computed: cell hopper P-RN TD3 has no runs", s.improvement_text())
        self.assertEqual(claim.verdict, "not computed: cell hopper P-RN TD3 has no runs")
        text = claims_statistics_table([s]) + claims_table([claim])
        self.assertIn("not computed: cell hopper P-RN TD3 has no runs", text)
        self.assertNotIn("nan", text.lower())
        self.assertNotIn("nan", ",".join(claim_csv_fields(s)).lower())

    def test_claims_with_too_few_runs_for_each_statistic(self):
        one = CellClaim("hopper", "PPO > TD3 on P-RN", "inversion", known_cell("P-RN", "PPO", [5.0]),
                        known_cell("P-RN", "TD3", [1.0, 2.0, 3.0]))
        s = claim_statistics(one)
        self.assertEqual(s.improvement, 1.0)  # the point estimate needs one run a side
        self.assertEqual(s.improvement_text(), "1.00 (interval not computed: cell hopper P-RN PPO has 1 run (an "
                                               "interval needs 3 a side))")
        self.assertEqual(s.welch_text(), "not computed: cell hopper P-RN PPO has 1 run (Welch's test needs 2 a side)")
        self.assertIn("not computed: cell hopper P-RN PPO has 1 run", s.seeds_text())
        equal = CellClaim("hopper", "PPO > TD3 on P-RN", "inversion", known_cell("P-RN", "PPO", [2.0, 2.0]),
                          known_cell("P-RN", "TD3", [2.0, 2.0]))
        s = claim_statistics(equal)
        self.assertEqual(s.improvement, 0.5)
        self.assertIn("not computed: every run of each side has the same figure", s.welch_text())
        self.assertIn("not computed", s.seeds_text())
        apart = CellClaim("hopper", "PPO > TD3 on P-RN", "inversion", known_cell("P-RN", "PPO", [3.0, 3.0, 3.0]),
                          known_cell("P-RN", "TD3", [1.0, 1.0, 1.0]))
        s = claim_statistics(apart)
        self.assertEqual((s.seeds_text(), s.improvement_text()), ("2", "1.00 [1.00, 1.00]"))
        self.assertEqual(claim_csv_fields(s)[CLAIM_CSV_COLUMNS.index("cohens_d")], "inf")

    def test_claim_statistics_on_known_runs(self):
        claim = CellClaim("hopper", "MTD3(5) > TD3 on P-RN", "multi-step gain", known_cell("P-RN", "MTD3(5)", [4, 5, 6]),
                          known_cell("P-RN", "TD3", [1, 2, 3]))
        s = claim_statistics(claim)
        self.assertEqual((s.d, s.seeds, s.improvement), (3.0, field_stats.seeds_needed(3.0), 1.0))
        row = claims_statistics_table([s]).splitlines()[2]
        self.assertIn("| hopper | MTD3(5) > TD3 on P-RN | 3 vs 3 | t(4)=3.67; p=2.1e-02 | t(4.0)=3.67; p=2.1e-02 | "
                      "1.00 [1.00, 1.00] | 3.00 |", row)


def write_provenance(folder, build=None, **fields):
    """A provenance.yaml in the train tool's format; build None: one without a build (as a file
    added afterwards may be)."""
    data = {"run_id": "9f3c1a7e5b2d4c60", "results_format": 2, "checkpoint_format": 5}
    if build is not None:
        data["build"] = {"commit": build.split("+")[0] + "0" * 28, "modified": "+" in build, "id": build}
    data.update(fields)
    (Path(folder) / "provenance.yaml").write_text(yaml.safe_dump(data))


class Builds(unittest.TestCase):
    """The builds of a tree from the runs' provenance.yaml: each build's runs, the runs of unknown
    build, and the cells whose runs mix builds."""

    def runs(self, work):
        runs = Path(work) / "runs"
        builds = {"s0": "aaaaaaaaaaaa", "s1": "bbbbbbbbbbbb", "s2": None}
        for seed, (suffix, build) in enumerate(builds.items()):
            make_run(runs, f"hopper_rn_td3_{suffix}", config("hopper", "rn", "td3", seed), series(10 + seed))
            if build:
                write_provenance(runs / f"hopper_rn_td3_{suffix}", build)
        for seed in range(2):
            folder = runs / f"hopper_rn_ppo_s{seed}"
            make_run(runs, folder.name, config("hopper", "rn", "ppo", seed), series(20 + seed))
        write_provenance(runs / "hopper_rn_ppo_s0", "aaaaaaaaaaaa",
                         resumes=[{"build": "cccccccccccc+0badf00d", "step": 4000, "utc": "2026-12-19T01:00:00Z"}])
        write_provenance(runs / "hopper_rn_ppo_s1", "aaaaaaaaaaaa", added_afterwards="results/README.md, trained by aaaa")
        return runs

    def test_cells_of_mixed_and_unknown_builds(self):
        with tempfile.TemporaryDirectory() as work:
            runs, _, _ = read_results(self.runs(work))
        by_name = {r.name: r for r in runs}
        td3 = Cell("hopper", "P-RN", "TD3", "TD3", True, [by_name[f"hopper_rn_td3_s{i}"] for i in range(3)])
        ppo = Cell("hopper", "P-RN", "PPO", "PPO", True, [by_name[f"hopper_rn_ppo_s{i}"] for i in range(2)])
        b = cell_builds(td3)
        self.assertTrue(b.mixed)
        self.assertEqual(b.all_builds, ("aaaaaaaaaaaa", "bbbbbbbbbbbb"))
        self.assertEqual(b.unknown, ("hopper_rn_td3_s2",))
        self.assertEqual(b.mark, "mixed builds, unknown build (1 run without a build id)")
        p = cell_builds(ppo)  # one build id for both runs, but one run resumed by another build
        self.assertEqual(p.runs, {"aaaaaaaaaaaa": 2})
        self.assertTrue(p.mixed)
        self.assertEqual(p.resumed, ("hopper_rn_ppo_s0",))
        text = "\n".join(builds_section(runs, [td3, ppo]))
        self.assertIn("| aaaaaaaaaaaa | aaaaaaaaaaaa" + "0" * 28 + " | no | 3 |", text)
        self.assertIn("| bbbbbbbbbbbb |", text)
        self.assertIn("| unknown | – | – | 1 |", text)
        self.assertIn("Build unknown (no provenance.yaml) (1): hopper_rn_td3_s2.", text)
        self.assertIn('Provenance added afterwards (1; its note: "results/README.md, trained by aaaa"): '
                      'hopper_rn_ppo_s1.', text)
        self.assertIn("Resumed by another build (1): hopper_rn_ppo_s0 (built by aaaaaaaaaaaa, resumed by "
                      "cccccccccccc+0badf00d).", text)
        self.assertIn("**Warning:** cell hopper P-RN TD3 mixes builds aaaaaaaaaaaa, bbbbbbbbbbbb", text)
        self.assertIn("**Warning:** cell hopper P-RN PPO mixes builds aaaaaaaaaaaa, cccccccccccc+0badf00d", text)

    def test_one_build(self):
        cell = known_cell("P-RN", "TD3", [1, 2])
        cell.runs = [replace(r, provenance=Provenance("aaaaaaaaaaaa", problem=None)) for r in cell.runs]
        self.assertEqual((cell_builds(cell).mixed, cell_builds(cell).mark), (False, "one build"))

    def test_provenance_that_cannot_be_used(self):
        with tempfile.TemporaryDirectory() as work:
            (Path(work) / "provenance.yaml").write_text("build: [unclosed\n")
            self.assertIsNone(read_provenance(work).build)
            self.assertIn("provenance.yaml unreadable", read_provenance(work).problem)
            write_provenance(work, None, added_afterwards="later")
            p = read_provenance(work)
            self.assertEqual((p.build, p.added_afterwards), (None, "later"))
            self.assertEqual(p.problem, "build unknown (provenance.yaml gives no build.id)")
        self.assertEqual(read_provenance("/nonexistent").problem, "build unknown (no provenance.yaml)")

    def test_in_the_report(self):
        with tempfile.TemporaryDirectory() as work:
            runs = self.runs(work)
            result = common.tool("report", runs, "--out", Path(work) / "report")
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            report = (Path(work) / "report" / "report.md").read_text()
            with open(Path(work) / "report" / "cells.csv") as f:
                cells = {r["label"]: r for r in csv.DictReader(f)}
        self.assertIn("**Warning:** cells whose runs mix builds (2): hopper P-RN PPO, hopper P-RN TD3", report)
        self.assertIn("Build unknown (no provenance.yaml) (1): hopper_rn_td3_s2.", report)
        self.assertEqual(cells["TD3"]["build_mark"], "mixed builds, unknown build (1 run without a build id)")
        self.assertEqual(cells["TD3"]["builds"], "aaaaaaaaaaaa (1 run), bbbbbbbbbbbb (1 run)")


class BadRunFiles(unittest.TestCase):
    """Complete runs whose progress.csv holds only its header, or a step that is no number: each is
    left out with a message naming the file and the line, and the report is made of the others."""

    @classmethod
    def setUpClass(cls):
        cls.work = Path(tempfile.mkdtemp(prefix="report_bad_rows_"))
        cls.runs = cls.work / "runs"
        for seed, best in enumerate([100, 120, 110]):
            make_run(cls.runs, f"hopper_rn_td3_s{seed}", config("hopper", "rn", "td3", seed), series(best))
        make_run(cls.runs, "hopper_rn_ppo_s0", config("hopper", "rn", "ppo", 0), series(300))  # one run: no interval
        make_run(cls.runs, "hopper_rn_ppo_s1", config("hopper", "rn", "ppo", 1), [])  # the header only
        make_run(cls.runs, "hopper_rn_ppo_s2", config("hopper", "rn", "ppo", 2), series(200))
        progress = cls.runs / "hopper_rn_ppo_s2" / "progress.csv"
        lines = progress.read_text().splitlines(keepends=True)
        lines[2] = "foo" + lines[2][lines[2].index(","):]  # the second evaluation's step, on line 3
        progress.write_text("".join(lines))
        cls.result = common.tool("report", cls.runs, "--out", cls.work / "report")
        cls.report = (cls.work / "report" / "report.md").read_text() if cls.result.returncode == 0 else ""

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def test_read_results_names_file_and_line(self):
        runs, incomplete, unreadable = read_results(self.runs)
        self.assertEqual(len(runs), 4)
        why = dict(unreadable)
        self.assertEqual(why["hopper_rn_ppo_s1"],
                         f"{self.runs / 'hopper_rn_ppo_s1' / 'progress.csv'}: no evaluation (only its header)")
        self.assertEqual(why["hopper_rn_ppo_s2"],
                         f"{self.runs / 'hopper_rn_ppo_s2' / 'progress.csv'}, line 3: step is 'foo', not an integer")

    def test_the_report_lists_them_and_is_made_of_the_others(self):
        self.assertEqual(self.result.returncode, 0, self.result.stdout + self.result.stderr)
        self.assertNotIn("Traceback", self.result.stderr)
        self.assertIn("Left out, unreadable (2): ", self.report)
        self.assertIn("hopper_rn_ppo_s2/progress.csv, line 3: step is 'foo', not an integer", self.report)
        self.assertIn("hopper_rn_ppo_s1/progress.csv: no evaluation (only its header)", self.report)
        self.assertIn("4 complete runs in 2 cells", self.result.stdout)

    def test_too_few_runs_say_so_and_no_nan_is_printed(self):
        self.assertIn("not computed: cell hopper P-RN PPO has 1 run (an interval needs 3)", self.report)
        self.assertIn("(interval not computed: cell hopper P-RN PPO has 1 run (an interval needs 3 a side))",
                      self.report)
        self.assertIn("not computed: cell hopper P-RN PPO has 1 run (Welch's test needs 2 a side)", self.report)
        self.assertIsNone(re.search(r"\bnan\b", self.report, re.IGNORECASE))
        for name in ("cells.csv", "claims.csv"):
            self.assertIsNone(re.search(r"\bnan\b", (self.work / "report" / name).read_text(), re.IGNORECASE), name)

    def test_every_run_unreadable_is_refused(self):
        with tempfile.TemporaryDirectory() as work:
            runs = Path(work) / "runs"
            make_run(runs, "hopper_rn_ppo_s1", config("hopper", "rn", "ppo", 1), [])
            result = common.tool("report", runs, "--out", Path(work) / "report")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn("no complete run under", result.stderr)
        self.assertIn("hopper_rn_ppo_s1/progress.csv: no evaluation (only its header)", result.stderr)
        self.assertNotIn("Traceback", result.stderr)


if __name__ == "__main__":
    common.main()

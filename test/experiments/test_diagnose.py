"""The diagnostic with a tiny budget on InvertedPendulum: Stage 1 trains PPO, TD3 and SAC and its
verdict follows from the runs' figures; with returns made to show an inversion, it recommends
Stage 2, then runs it and names the n that recovers the most."""

import shutil
import tempfile
import unittest
from pathlib import Path

import common
from pomdp_rl_experiments import registry
from pomdp_rl_experiments.diagnose import STAGE1
from test_report import student, two_sided_p

TASK = "inverted_pendulum"
ARGS = ["--task", TASK, "--variant", "rn", "--steps", "1500", "--seeds", "2", "--n", "2", "--jobs", "2",
        "--set", "eval_every=500", "--set", "start_steps=500"]


def best(folder):
    lines = (Path(folder) / "progress.csv").read_text().strip().splitlines()[1:]
    return max(float(line.split(",")[1]) for line in lines)


def bests(out, algo):
    return [best(out / f"{TASK}_rn_{algo}_s{seed}") for seed in (0, 1)]


def rewrite_returns(folder, value):
    """Replaces a finished run's evaluation returns, keeping everything else."""
    path = Path(folder) / "progress.csv"
    lines = path.read_text().strip().splitlines()
    rows = [line.split(",") for line in lines[1:]]
    for i, row in enumerate(rows):
        row[1] = str(value if i == len(rows) // 2 else value / 2)
    path.write_text("\n".join([lines[0]] + [",".join(r) for r in rows]) + "\n")


def t_text(a, b):
    t, df = student(a, b)
    return f"t({df})={t:.2f}; p={two_sided_p(t, df):.1e}"


class Diagnose(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = Path(tempfile.mkdtemp(prefix="diagnose_test_"))
        cls.out = cls.work / "diagnose"
        cls.first = common.tool("diagnose", *ARGS, "--out", cls.out, "--recommend-only")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def test_stage1_verdict_follows_from_the_runs(self):
        self.assertEqual(self.first.returncode, 0, self.first.stdout + self.first.stderr)
        for name in ("stage1.yaml", "stage2.yaml", "diagnosis.md"):
            self.assertTrue((self.out / name).is_file(), name)
        stage1 = [registry.registry().algorithm_labelled(label) for label in STAGE1]
        for algo in stage1:
            for seed in (0, 1):
                self.assertTrue((self.out / f"{TASK}_rn_{algo}_s{seed}" / "COMPLETE").is_file())
        returns = {label: bests(self.out, algo) for label, algo in zip(STAGE1, stage1)}
        ppo_best, td3_best, sac_best = (returns[label] for label in STAGE1)
        text = (self.out / "diagnosis.md").read_text()
        self.assertIn(f"| TD3 | {sum(td3_best) / 2:.1f} ± ", text)
        self.assertIn(t_text(ppo_best, td3_best), text)
        self.assertIn(t_text(ppo_best, sac_best), text)
        inversion = all(sum(ppo_best) > sum(other) and two_sided_p(*student(ppo_best, other)) < 0.05 for other in (td3_best, sac_best))
        if inversion:
            self.assertIn("Performance inversion: PPO beats TD3 significantly", text)
            self.assertIn("(recommended, not run)", text)
        else:
            self.assertIn("No performance inversion: ", text)
            self.assertIn("Not needed: without an inversion", text)
        self.assertFalse(list(self.out.glob("*_mtd3_*")), "--recommend-only ran Stage 2")
        self.assertIn(text, self.first.stdout)

    def test_an_inversion_recommends_stage2_then_runs_it(self):
        # On a copy of Stage 1's runs, whose returns are made to show an inversion.
        out = self.work / "inversion"
        shutil.copytree(self.out, out)
        algo = {label: registry.registry().algorithm_labelled(label) for label in STAGE1}
        values = {algo["PPO"]: (100.0, 110.0), algo["TD3"]: (10.0, 14.0), algo["SAC"]: (20.0, 22.0)}
        for name, (v0, v1) in values.items():
            rewrite_returns(out / f"{TASK}_rn_{name}_s0", v0)
            rewrite_returns(out / f"{TASK}_rn_{name}_s1", v1)
        recommended = common.tool("diagnose", *ARGS, "--out", out, "--recommend-only")
        self.assertEqual(recommended.returncode, 0, recommended.stdout + recommended.stderr)
        self.assertIn("6 done, 0 to resume, 0 to start", recommended.stdout)
        text = (out / "diagnosis.md").read_text()
        self.assertIn(f"Performance inversion: PPO beats TD3 significantly ({t_text([100, 110], [10, 14])}); "
                      f"PPO beats SAC significantly ({t_text([100, 110], [20, 22])}). Partial observability is "
                      "suspected.", text)
        self.assertIn(f"rosrun pomdp_rl sweep {out / 'stage2.yaml'} --out {out} --jobs 2", text)
        self.assertFalse(list(out.glob("*_mtd3_*")))

        ran = common.tool("diagnose", *ARGS, "--out", out)
        self.assertEqual(ran.returncode, 0, ran.stdout + ran.stderr)
        text = (out / "diagnosis.md").read_text()
        stage2 = {"MTD3(2)": bests(out, "mtd3_2"), "MSAC(2)": bests(out, "msac_2")}
        vanilla = {"MTD3(2)": [10.0, 14.0], "MSAC(2)": [20.0, 22.0]}
        for label, got in stage2.items():
            gap = 105.0 - sum(vanilla[label]) / 2
            closed = 100.0 * (sum(got) / 2 - sum(vanilla[label]) / 2) / gap
            self.assertIn(f"| {label} | {sum(got) / 2:.1f} ± ", text)
            self.assertIn(f"| {t_text(vanilla[label], got)} | {closed:.0f}% |", text)
        most = max(stage2, key=lambda label: sum(stage2[label]))
        self.assertIn(f"Recovers the most: {most} ({sum(stage2[most]) / 2:.1f} against PPO's 105.0)", text)

    def test_bad_input(self):
        result = common.tool("diagnose", "--task", TASK, "--steps", "100", "--seeds", "1", "--out", self.work / "x")
        self.assertEqual(result.returncode, 2)
        self.assertIn("seeds: at least 2 are needed for a t-test, got 1", result.stderr)
        result = common.tool("diagnose", "--task", "swimmer", "--steps", "100", "--out", self.work / "x")
        self.assertEqual(result.returncode, 2)
        self.assertIn("task: unknown task 'swimmer'", result.stderr)
        self.assertFalse((self.work / "x").exists())
        # A variant the train tool refuses: refused before the stage files are written.
        result = common.tool("diagnose", "--task", TASK, "--variant", "rn:sigma=-1", "--steps", "100",
                             "--out", self.work / "x")
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("rn:sigma must be >= 0, got -1", result.stderr)
        self.assertFalse((self.work / "x").exists())


if __name__ == "__main__":
    common.main()

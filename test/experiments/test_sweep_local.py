"""The sweep runner on this machine, with real train runs of a few seconds: it trains every run
into its folder, skips finished runs, resumes an interrupted sweep, and refuses bad input (exit
2, naming the file and field) before anything runs."""

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

import common
from pomdp_rl_experiments import registry

RUNS = ["inverted_pendulum_mdp_td3_s0", "inverted_pendulum_mdp_ppo_s0"]


class SweepRunsAndSkips(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = Path(tempfile.mkdtemp(prefix="sweep_test_"))
        cls.experiment = common.write_experiment(cls.work / "tiny.yaml", common.tiny_experiment())
        cls.out = cls.work / "runs"
        cls.first = common.tool("sweep", cls.experiment, "--out", cls.out, "--jobs", "2")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def test_trains_every_run_into_its_folder(self):
        self.assertEqual(self.first.returncode, 0, self.first.stdout + self.first.stderr)
        self.assertIn("2 runs of 2000 steps", self.first.stdout)
        self.assertIn("all 2 runs complete", self.first.stdout)
        self.assertEqual(sorted(p.name for p in self.out.iterdir()), sorted(RUNS))
        for name in RUNS:
            folder = self.out / name
            self.assertTrue((folder / "COMPLETE").is_file(), name)
            self.assertEqual(common.evaluation_steps(folder), [1000, 2000], name)
            self.assertIn("done:", (folder / "train.log").read_text())
        config = (self.out / RUNS[0] / "config.yaml").read_text()
        self.assertIn("start_steps: 500\n", config)
        self.assertIn("algo: td3\n", config)

    def test_skips_finished_runs(self):
        before = {name: (self.out / name / "progress.csv").stat().st_mtime_ns for name in RUNS}
        again = common.tool("sweep", self.experiment, "--out", self.out, "--jobs", "2")
        self.assertEqual(again.returncode, 0, again.stdout + again.stderr)
        self.assertIn("2 done, 0 to resume, 0 to start", again.stdout)
        self.assertIn("every run is complete", again.stdout)
        self.assertNotIn("starting", again.stdout)
        after = {name: (self.out / name / "progress.csv").stat().st_mtime_ns for name in RUNS}
        self.assertEqual(before, after)

    def test_dry_run_lists_the_runs_and_their_state(self):
        listing = common.tool("sweep", self.experiment, "--out", self.out, "--dry-run")
        self.assertEqual(listing.returncode, 0, listing.stderr)
        for name in RUNS:
            self.assertIn(f"done   {name}\n", listing.stdout)
        fresh = common.tool("sweep", self.experiment, "--out", self.work / "elsewhere", "--dry-run")
        self.assertIn(f"new    {RUNS[0]}: {common.TRAIN} --task inverted_pendulum --variant mdp --algo td3 "
                      f"--seed 0 --steps 2000 --set eval_every=1000 --set start_steps=500 --out "
                      f"{self.work / 'elsewhere' / RUNS[0]}\n", fresh.stdout)
        self.assertFalse((self.work / "elsewhere").exists())

    def test_a_folder_of_another_run_is_refused(self):
        other = common.tiny_experiment()
        other["axes"]["algo"][0]["set"]["start_steps"] = 400
        experiment = common.write_experiment(self.work / "other.yaml", other)
        before = (self.out / RUNS[0] / "progress.csv").stat().st_mtime_ns
        result = common.tool("sweep", experiment, "--out", self.out)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn(f"{self.out / RUNS[0] / 'config.yaml'}: start_steps: the folder's run has 500, "
                      "the experiment gives 400", result.stderr)
        self.assertNotIn(RUNS[1], result.stderr)  # its config matches
        self.assertEqual((self.out / RUNS[0] / "progress.csv").stat().st_mtime_ns, before)

    def test_a_folder_of_another_results_format_is_named_as_such(self):
        copy = self.work / "old_format"
        shutil.copytree(self.out, copy)
        config = copy / RUNS[1] / "config.yaml"
        config.write_text(config.read_text().replace(f"format_version: {registry.registry().results_format_version}",
                                                     "format_version: 1"))
        (copy / RUNS[1] / "COMPLETE").unlink()  # a run to resume
        before = (copy / RUNS[1] / "progress.csv").stat().st_mtime_ns
        result = common.tool("sweep", self.experiment, "--out", copy)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn(f"{copy / RUNS[1] / 'config.yaml'}: format_version: the folder's run was written in results "
                      f"format 1, the train tool {common.TRAIN} writes format "
                      f"{registry.registry().results_format_version}; resume it with the build that wrote it",
                      result.stderr)
        self.assertEqual((copy / RUNS[1] / "progress.csv").stat().st_mtime_ns, before)  # nothing resumed

    def test_a_checkpoint_this_build_would_not_resume_is_named_before_anything_runs(self):
        # A stopped run whose checkpoint lost its manifest, as a checkpoint of a build before
        # manifests has none, beside a run still to start: the sweep names the run and the
        # file and starts nothing.
        copy = self.work / "no_manifest"
        shutil.copytree(self.out, copy)
        (copy / RUNS[0] / "COMPLETE").unlink()
        (copy / RUNS[0] / "checkpoint" / "manifest.yaml").unlink()
        shutil.rmtree(copy / RUNS[1])
        before = sorted((p.relative_to(copy), p.stat().st_mtime_ns) for p in copy.rglob("*"))
        result = common.tool("sweep", self.experiment, "--out", copy)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn(f"would not resume {RUNS[0]}: checkpoint: {copy / RUNS[0] / 'checkpoint'} has no manifest.yaml",
                      result.stderr)
        self.assertIn("resume them with the build that wrote them (--train)", result.stderr)
        self.assertEqual(sorted((p.relative_to(copy), p.stat().st_mtime_ns) for p in copy.rglob("*")), before)

    def test_a_cell_of_two_budgets_is_refused_before_anything_runs(self):
        mixed = common.tiny_experiment()
        mixed["axes"]["algo"] = [{"name": "td3", "set": {"algo": "td3", "start_steps": 500}},
                                 {"name": "td3_long", "set": {"algo": "td3", "start_steps": 500, "steps": 3000}}]
        experiment = common.write_experiment(self.work / "mixed.yaml", mixed)
        result = common.tool("sweep", experiment, "--out", self.work / "mixed_runs")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn("the seeds of a cell must share every other setting", result.stderr)
        self.assertIn("differ in steps (2000 and 3000)", result.stderr)
        self.assertFalse((self.work / "mixed_runs").exists())


class SweepKeepsAStudyToOneBuild(unittest.TestCase):
    """A run of another build in the results tree (its provenance.yaml names another build id)
    stops the sweep before anything runs, naming both builds; --allow-other-build trains, and the
    new run's provenance.yaml records the override."""

    def setUp(self):
        self.work = Path(tempfile.mkdtemp(prefix="sweep_builds_"))
        self.addCleanup(shutil.rmtree, self.work, True)
        self.experiment = common.write_experiment(self.work / "tiny.yaml", common.tiny_experiment(algos=("td3",)))
        self.out = self.work / "runs"
        first = common.tool("sweep", self.experiment, "--out", self.out)
        self.assertEqual(first.returncode, 0, first.stdout + first.stderr)
        self.build = registry.registry().build
        provenance = (self.out / RUNS[0] / "provenance.yaml").read_text()
        self.assertIn(f"id: {self.build}", provenance)
        # The same run as if another build had trained it, and a second seed to train now.
        (self.out / RUNS[0] / "provenance.yaml").write_text(provenance.replace(f"id: {self.build}", "id: 0123456789ab"))
        common.write_experiment(self.experiment, common.tiny_experiment(algos=("td3",), seeds=(0, 1)))

    def test_a_tree_of_another_build_is_refused_naming_both(self):
        result = common.tool("sweep", self.experiment, "--out", self.out)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn(f"(build {self.build})", result.stderr)
        self.assertIn(f"build 0123456789ab: run {RUNS[0]}", result.stderr)
        self.assertIn("A study is one build", result.stderr)
        self.assertFalse((self.out / "inverted_pendulum_mdp_td3_s1").exists())

    def test_a_run_without_provenance_is_named(self):
        (self.out / RUNS[0] / "provenance.yaml").unlink()
        result = common.tool("sweep", self.experiment, "--out", self.out, "--dry-run")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn(f"build unknown (no provenance.yaml): run {RUNS[0]}", result.stderr)

    def test_the_override_is_recorded_in_the_new_run(self):
        result = common.tool("sweep", self.experiment, "--out", self.out, "--allow-other-build")
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("--allow-other-build", result.stdout)
        provenance = (self.out / "inverted_pendulum_mdp_td3_s1" / "provenance.yaml").read_text()
        self.assertIn("note: added by sweep --allow-other-build to a tree holding runs of builds 0123456789ab",
                      provenance)


class SweepResumes(unittest.TestCase):
    def test_an_interrupted_sweep_resumes_its_run(self):
        with tempfile.TemporaryDirectory(prefix="sweep_resume_") as work:
            work = Path(work)
            experiment = common.write_experiment(work / "one.yaml", common.tiny_experiment(steps=4000, algos=("td3",)))
            out = work / "runs"
            folder = out / "inverted_pendulum_mdp_td3_s0"
            command = [sys.executable, str(common.SCRIPTS / "sweep"), str(experiment), "--out", str(out),
                       "--train", common.TRAIN]
            sweep = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                     start_new_session=True)
            state = folder / "checkpoint" / "trainer_state.yaml"
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline and not (state.is_file() and "step: 1000\n" in state.read_text()):
                time.sleep(0.05)
            os.killpg(sweep.pid, signal.SIGKILL)  # the sweep and its train process
            sweep.wait()
            self.assertTrue(state.is_file(), "the run never wrote its first checkpoint")
            self.assertFalse((folder / "COMPLETE").exists())
            self.assertLess(common.evaluation_steps(folder)[-1], 4000)

            listing = common.tool("sweep", experiment, "--out", out, "--dry-run")
            self.assertIn("resume inverted_pendulum_mdp_td3_s0: ", listing.stdout)
            self.assertIn(" --resume\n", listing.stdout)
            resumed = common.tool("sweep", experiment, "--out", out)
            self.assertEqual(resumed.returncode, 0, resumed.stdout + resumed.stderr)
            self.assertIn("0 done, 1 to resume, 0 to start", resumed.stdout)
            self.assertIn("resuming inverted_pendulum_mdp_td3_s0", resumed.stdout)
            self.assertTrue((folder / "COMPLETE").is_file())
            self.assertEqual(common.evaluation_steps(folder), [1000, 2000, 3000, 4000])
            episodes = [line.split(",")[1] for line in (folder / "episodes.csv").read_text().splitlines()[1:]]
            self.assertEqual(len(episodes), len(set(episodes)), "episodes.csv repeats episodes")


class SweepSkipsALockedFolder(unittest.TestCase):
    def test_a_folder_another_process_writes_is_skipped(self):
        with tempfile.TemporaryDirectory(prefix="sweep_locked_") as work:
            work = Path(work)
            experiment = common.write_experiment(work / "one.yaml", common.tiny_experiment(steps=100000, algos=("td3",)))
            out = work / "runs"
            folder = out / "inverted_pendulum_mdp_td3_s0"
            first = common.tool("sweep", experiment, "--out", out, "--dry-run")
            self.assertEqual(first.returncode, 0, first.stdout + first.stderr)
            command = first.stdout.split("new    inverted_pendulum_mdp_td3_s0: ")[1].splitlines()[0].split()
            writer = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            try:
                deadline = time.monotonic() + 60
                while time.monotonic() < deadline and not ((folder / ".lock").is_file() and (folder / "config.yaml").is_file()):
                    time.sleep(0.05)
                second = common.tool("sweep", experiment, "--out", out)
                self.assertEqual(second.returncode, 0, second.stdout + second.stderr)
                self.assertIn(f"skipping inverted_pendulum_mdp_td3_s0: another process ({writer.pid}) is writing "
                              "its folder", second.stdout)
                self.assertIsNone(writer.poll(), "the first writer was disturbed")
            finally:
                writer.kill()
                writer.wait()


class SweepRefusesBadInput(unittest.TestCase):
    def setUp(self):
        self.work = Path(tempfile.mkdtemp(prefix="sweep_bad_"))
        self.out = self.work / "runs"

    def tearDown(self):
        shutil.rmtree(self.work, ignore_errors=True)

    def refused(self, data, *fragments, args=(), env=None):
        path = self.work / "bad.yaml"
        if isinstance(data, str):
            path.write_text(data)
        else:
            common.write_experiment(path, data)
        result = common.tool("sweep", path, "--out", self.out, *args, env=env)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)
        self.assertFalse(self.out.exists(), "bad input created the results tree")
        return result

    def test_malformed_file(self):
        self.refused("base: {steps: 10\naxes: [", f"error: {self.work / 'bad.yaml'}: not valid YAML at line")

    def test_unknown_algorithm_task_and_variant(self):
        data = common.tiny_experiment()
        data["axes"]["algo"].append({"name": "ddpg", "set": {"algo": "ddpg"}})
        known = registry.registry()  # the names come from the train tool's --describe, listed in full
        self.refused(data, f"axes.algo[2].set.algo: unknown algorithm 'ddpg' (allowed: {', '.join(known.algorithms)})")
        data = common.tiny_experiment()
        data["axes"]["task"] = ["inverted_pendulum", "swimmer"]
        self.refused(data, f"axes.task[1]: unknown task 'swimmer' (allowed: {', '.join(known.tasks)})")
        data = common.tiny_experiment(variants=("mdp", "rv+fog"))
        self.refused(data, "axes.variant[1]: unknown variant stage 'fog' in 'rv+fog' "
                           f"(allowed: mdp, {', '.join(known.stages)})")

    def test_options_the_train_tool_refuses(self):
        data = common.tiny_experiment(algos=("sac",))
        data["axes"]["algo"][0]["set"]["act_noise"] = 0.1
        self.refused(data, "bad.yaml: the train tool refuses the options of run inverted_pendulum_mdp_sac_s0: "
                           "act_noise: does not apply to algorithm 'sac'")
        data = common.tiny_experiment(algos=("td3",))
        data["axes"]["variant"] = [{"name": "flk15", "set": {"variant": "flk:p=1.5"}}]
        self.refused(data, "run inverted_pendulum_flk15_td3_s0: flk:p must be in [0, 1]")

    def test_a_train_tool_without_check_has_the_options_checked_by_an_empty_resume(self):
        # A study's own build may predate train --check: a tool whose --help does not list it.
        older = self.work / "older_train"
        older.write_text("#!/bin/bash\n"
                         "for a in \"$@\"; do [ \"$a\" = --check ] && { echo 'unexpected --check' >&2; exit 3; }; done\n"
                         f"if [ \"$1\" = --help ]; then {common.TRAIN} --help | grep -v -- '--check '; exit 0; fi\n"
                         f"exec {common.TRAIN} \"$@\"\n")
        older.chmod(0o755)
        data = common.tiny_experiment(algos=("sac",))
        data["axes"]["algo"][0]["set"]["act_noise"] = 0.1
        self.refused(data, "run inverted_pendulum_mdp_sac_s0: act_noise: does not apply to algorithm 'sac'",
                     args=("--train", older))
        common.write_experiment(self.work / "good.yaml", common.tiny_experiment(algos=("td3",)))
        result = common.tool("sweep", self.work / "good.yaml", "--out", self.out, "--dry-run", "--train", older)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("new    inverted_pendulum_mdp_td3_s0", result.stdout)

    def test_missing_train_tool(self):
        self.refused(common.tiny_experiment(), "train: no train tool at /nonexistent/train",
                     args=("--train", "/nonexistent/train"))

    def test_slurm_executor_without_slurm(self):
        env = dict(os.environ, PATH=str(self.work))  # neither sbatch nor squeue on PATH
        self.refused(common.tiny_experiment(), "executor: Slurm is not available here: sbatch and squeue not on PATH",
                     args=("--executor", "slurm"), env=env)


if __name__ == "__main__":
    common.main()

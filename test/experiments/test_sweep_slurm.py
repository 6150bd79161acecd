"""The sweep's Slurm executor on a real single-node Slurm started by the test: a two-run sweep of
tiny runs as a job array. One task is signalled mid-run as Slurm does before a time limit or a
preemption: it checkpoints, requeues itself and resumes, and its files equal those of a run that
was never interrupted. The daemons stop at the end, also when the test fails."""

import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

import common
import local_slurm
from pomdp_rl_experiments.experiment import load_experiment
from pomdp_rl_experiments.train_options import train_arguments

RUNS = ["inverted_pendulum_mdp_td3_s0", "inverted_pendulum_mdp_td3_s1"]


class SweepOnSlurm(unittest.TestCase):
    def test_job_array_trains_both_runs_and_a_signalled_task_requeues_and_resumes_exactly(self):
        missing = local_slurm.missing_programs()
        self.assertEqual(missing, [], "install slurm-wlm and munge (scripts/setup)")
        with local_slurm.LocalSlurm() as cluster, tempfile.TemporaryDirectory(prefix="sweep_slurm_") as work:
            work = Path(work)
            experiment = common.write_experiment(
                work / "two.yaml", common.tiny_experiment(steps=5000, seeds=(0, 1), algos=("td3",)))
            out = work / "runs"
            sweep = subprocess.Popen(
                [sys.executable, str(common.SCRIPTS / "sweep"), str(experiment), "--out", str(out),
                 "--executor", "slurm", "--wait", "--train", common.TRAIN],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=cluster.env)
            try:
                # SIGTERM the first task once it has a checkpoint, as a preemption does:
                # it checkpoints where it is, exits 75 and requeues itself.
                state = out / RUNS[0] / "checkpoint" / "trainer_state.yaml"
                deadline = time.monotonic() + 120
                while time.monotonic() < deadline and not (state.is_file() and "step: 1000\n" in state.read_text()):
                    time.sleep(0.05)
                job_id = self.job_id(cluster)
                signalled = subprocess.run(["scancel", "--signal=TERM", "--batch", f"{job_id}_0"], env=cluster.env,
                                           capture_output=True, text=True)
                self.assertEqual(signalled.returncode, 0, signalled.stderr)
                self.wait_until_pending(cluster, f"{job_id}_0")
                # A requeued task waits 2 minutes; start it at once, but in a later second than its
                # cancellation (a credential of the same second counts as revoked).
                time.sleep(2)
                self.scontrol(cluster, "update", f"JobId={job_id}_0", "StartTime=now")
                output, _ = sweep.communicate(timeout=240)
            finally:
                if sweep.poll() is None:
                    sweep.kill()
            self.assertEqual(sweep.returncode, 0, output + cluster.logs())
            script = out / "slurm" / "two.sh"
            self.assertIn(f"submitted {script} as Slurm job {job_id}: 2 array tasks", output)
            self.assertIn("all 2 runs complete", output)

            text = script.read_text()
            for line in ("#SBATCH --array=0-1\n", "#SBATCH --requeue\n", "#SBATCH --cpus-per-task=1\n",
                         "#SBATCH --signal=B:USR1@300",
                         'if [ -f "$folder/config.yaml" ]; then resume=(--resume); fi\n'):
                self.assertIn(line, text)
            for name in RUNS:
                self.assertTrue((out / name / "COMPLETE").is_file(), name)
                self.assertEqual(common.evaluation_steps(out / name), [1000, 2000, 3000, 4000, 5000], name)
            episodes = [line.split(",")[1] for line in (out / RUNS[0] / "episodes.csv").read_text().splitlines()[1:]]
            self.assertEqual(len(episodes), len(set(episodes)), "the resumed run repeats episodes")

            first_log = (out / "slurm" / f"two_{job_id}_0.log").read_text()
            self.assertIn(f"run {RUNS[0]} (array task 0, restart 0)", first_log)
            self.assertIn("stopped by a signal at step", first_log)
            self.assertIn("stopped by a signal with a checkpoint: requeueing", first_log)
            self.assertIn(f"run {RUNS[0]} (array task 0, restart 1)", first_log)
            # The preempted run is the same sample as one never interrupted.
            run = next(r for r in load_experiment(experiment).runs if r.name == RUNS[0])
            whole = work / "whole"
            trained = subprocess.run([common.TRAIN] + train_arguments(run.options) + ["--quiet", "--out", str(whole)],
                                     capture_output=True, text=True)
            self.assertEqual(trained.returncode, 0, trained.stderr)
            for name in ("progress.csv", "episodes.csv"):
                self.assertEqual(common.without_wall_columns(whole / name),
                                 common.without_wall_columns(out / RUNS[0] / name), name)
            second_log = (out / "slurm" / f"two_{job_id}_1.log").read_text()
            self.assertIn(f"run {RUNS[1]} (array task 1, restart 0)", second_log)
            self.assertIn("done: best evaluation", second_log)

            again = common.tool("sweep", experiment, "--out", out, "--executor", "slurm", env=cluster.env)
            self.assertEqual(again.returncode, 0, again.stderr)
            self.assertIn("every run is complete", again.stdout)
            self.assertNotIn("submitted", again.stdout)

    def job_id(self, cluster):
        ids = subprocess.run(["squeue", "-h", "-o", "%F"], env=cluster.env, capture_output=True,
                             text=True).stdout.split()
        self.assertTrue(ids, "no job in the queue")
        return ids[0]

    def scontrol(self, cluster, *args):
        result = subprocess.run(["scontrol", *args], env=cluster.env, capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, f"scontrol {' '.join(args)}: {result.stderr}")

    def wait_until_pending(self, cluster, task, timeout=30.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            state = subprocess.run(["squeue", "-h", "-j", task, "-o", "%T"], env=cluster.env,
                                   capture_output=True, text=True).stdout.strip()
            if state == "PENDING":
                return
            time.sleep(0.2)
        self.fail(f"{task} was not requeued")


if __name__ == "__main__":
    common.main()

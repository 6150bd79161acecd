"""watch: the table of a real run (finished, and while it trains) and of a folder of runs, from the
files alone; the PNG of its curves; a cut-off last row left out; bad input refused; the run's
folder unchanged by watching it."""

import hashlib
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

import common
from common import tool


def snapshot(folder):
    """Every file under folder: its bytes' digest and its modification time."""
    return {str(p.relative_to(folder)): (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
            for p in sorted(Path(folder).rglob("*")) if p.is_file()}


def train(out, steps, algo="td3", *extra):
    return [common.TRAIN, "--task", "inverted_pendulum", "--algo", algo, "--steps", str(steps),
            "--set", "eval_every=1000", "--set", "eval_episodes=2", "--set", "start_steps=500",
            "--out", str(out), *extra]


class Watch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="pomdp_rl_watch_"))
        cls.sweep = cls.tmp / "sweep"
        cls.finished = cls.sweep / "pendulum_td3_s0"
        subprocess.run(train(cls.finished, 3000), check=True, capture_output=True, timeout=600)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def evaluations(self, folder):
        lines = (Path(folder) / "progress.csv").read_text().splitlines()[1:]
        return [float(line.split(",")[1]) for line in lines]

    def row_of(self, output, name):
        rows = [line.split() for line in output.splitlines() if line.startswith(name + " ")]
        self.assertEqual(len(rows), 1, output)
        return rows[0]

    def test_a_finished_run_shows_its_last_and_best_evaluation(self):
        before = snapshot(self.finished)
        r = tool("watch", self.finished, "--once")
        self.assertEqual(r.returncode, 0, r.stderr)
        row = self.row_of(r.stdout, self.finished.name)
        returns = self.evaluations(self.finished)
        self.assertEqual(row[1], "done")
        self.assertEqual(row[2], "3000/3000")
        self.assertAlmostEqual(float(row[6]), returns[-1], delta=0.05)  # last eval, to one decimal
        self.assertAlmostEqual(float(row[7]), max(returns), delta=0.05)  # best eval
        self.assertEqual(before, snapshot(self.finished))

    def test_a_folder_of_runs_lists_each_and_its_png_shows_the_curves(self):
        png = self.tmp / "curves.png"
        r = tool("watch", self.sweep, "--once", "--plot", png)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 runs (1 done)", r.stdout)
        self.row_of(r.stdout, self.finished.name)
        self.assertEqual(png.read_bytes()[:8], b"\x89PNG\r\n\x1a\n")

    def test_a_run_in_progress_is_running_and_stopped_once_killed(self):
        out = self.tmp / "live"
        process = subprocess.Popen(train(out, 200000, "td3"), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            deadline = time.time() + 300
            while time.time() < deadline and len(self.evaluations(out) if (out / "progress.csv").exists() else []) < 2:
                time.sleep(0.5)
            r = tool("watch", out, "--once")
            self.assertEqual(r.returncode, 0, r.stderr)
            row = self.row_of(r.stdout, out.name)
            self.assertEqual(row[1], "running")
            self.assertTrue(row[2].endswith("/200000"), row)
            # Started by hand, the run has no train.log: its time left comes from its rate so far.
            self.assertRegex(row[5], r"^\d+h\d\dm\d\ds$", row)
        finally:
            process.terminate()  # the train tool checkpoints and stops on SIGTERM
            process.wait(timeout=120)
        r = tool("watch", out, "--once")
        self.assertEqual(self.row_of(r.stdout, out.name)[1], "stopped")

    def test_watching_runs_that_are_all_complete_ends(self):
        r = tool("watch", self.sweep, "--interval", "0.2", timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(f"watch: every run of {self.sweep} is complete", r.stdout)

    def test_a_row_cut_off_mid_line_is_left_out(self):
        cut = self.tmp / "cut"
        shutil.copytree(self.finished, cut)
        progress = cut / "progress.csv"
        text = progress.read_text()
        progress.write_text(text + "4000,99999.5,1")  # a row being written: no newline, fields missing
        r = tool("watch", cut, "--once")
        self.assertEqual(r.returncode, 0, r.stderr)
        row = self.row_of(r.stdout, "cut")
        self.assertAlmostEqual(float(row[7]), max(self.evaluations(self.finished)), delta=0.05)
        self.assertNotIn("99999", r.stdout)

    def test_a_folder_that_holds_no_run_is_refused_and_left_as_it_was(self):
        empty = self.tmp / "not_a_run"
        empty.mkdir()
        (empty / "notes.txt").write_text("x")
        before = snapshot(empty)
        r = tool("watch", empty, "--once")
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a run (no config.yaml) and no run under it", r.stderr)
        self.assertEqual(before, snapshot(empty))
        r = tool("watch", self.tmp / "missing", "--once")
        self.assertEqual(r.returncode, 2)
        self.assertIn("missing: not a folder", r.stderr)
        r = tool("watch", self.finished, "--interval", "0")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--interval: must be > 0", r.stderr)


class WatchUnreadableRows(unittest.TestCase):
    """A progress.csv row whose step is no number: the run is listed as unreadable with the file and
    the line, the other runs are watched on, and no traceback."""

    def test_a_step_that_is_no_number(self):
        with tempfile.TemporaryDirectory(prefix="pomdp_rl_watch_bad_") as work:
            for name, step in (("good", "2000"), ("bad", "foo")):
                folder = Path(work) / name
                folder.mkdir()
                (folder / "config.yaml").write_text("algo: td3\nsteps: 4000\n")
                (folder / "progress.csv").write_text("step,eval_return_mean,wall_time_s\n1000,5.5,1.0\n"
                                                     f"{step},7.5,2.0\n")
            r = tool("watch", work, "--once")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertNotIn("Traceback", r.stderr)
            self.assertEqual(tool("watch", Path(work) / "bad", "--once").returncode, 0)
        self.assertEqual(self_row(r.stdout, "bad")[1], "unreadable")
        self.assertEqual(self_row(r.stdout, "good")[7], "7.5")  # its best evaluation
        self.assertIn(f"unreadable: bad: {Path(work) / 'bad' / 'progress.csv'}, line 3: step is 'foo', not an integer",
                      r.stdout)


def self_row(output, name):
    """The table row of run `name`, split at spaces."""
    rows = [line.split() for line in output.splitlines() if line.startswith(name + " ")]
    assert len(rows) == 1, output
    return rows[0]


if __name__ == "__main__":
    common.main()

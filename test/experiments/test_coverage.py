"""The coverage tool and its TriMap: the embedding keeps well-separated clusters apart and is the
same for the same seed, its gradient is the loss's, and the tool makes the paper's two figures
from real training records, refusing what it cannot compare (exit 2, naming the run and field).
Its control (--control) gives the known shares on synthetic records: about half for runs drawn
alike, as for a run's own halves, and 0 for runs drawn apart, which its test then separates."""

import gzip
import json
import shutil
import subprocess
import tempfile
import unittest
from pathlib import Path

import numpy as np
import yaml
from sklearn.neighbors import NearestNeighbors

import common
from pomdp_rl_experiments.coverage_control import neighbour_shares, separation_p
from pomdp_rl_experiments.trimap import _loss_and_gradient, trimap


def clusters(seed=0, count=5, size=150, dim=20):
    rng = np.random.default_rng(seed)
    centres = rng.normal(size=(count, dim)) * 8
    points = np.concatenate([c + rng.normal(size=(size, dim)) for c in centres])
    return points, np.repeat(np.arange(count), size)


def neighbour_agreement(embedding, labels, k=10):
    """The share of each point's k nearest neighbours in the embedding that are of its cluster."""
    index = NearestNeighbors(n_neighbors=k + 1).fit(embedding).kneighbors(embedding)[1][:, 1:]
    return float((labels[index] == labels[:, None]).mean())


class TriMap(unittest.TestCase):
    def test_well_separated_clusters_stay_apart(self):
        points, labels = clusters()
        embedding = trimap(points, seed=0)
        self.assertEqual(embedding.shape, (750, 2))
        self.assertGreater(neighbour_agreement(embedding, labels), 0.98)
        # Each cluster's centre in the embedding is farther from the others' than its points' spread.
        centres = np.array([embedding[labels == c].mean(axis=0) for c in range(5)])
        spread = max(np.linalg.norm(embedding[labels == c] - centres[c], axis=1).mean() for c in range(5))
        gaps = [np.linalg.norm(centres[a] - centres[b]) for a in range(5) for b in range(a + 1, 5)]
        self.assertGreater(min(gaps), 2 * spread)

    def test_the_same_seed_gives_the_same_embedding(self):
        points, _ = clusters(seed=1, size=60)
        first = trimap(points, seed=3, n_iters=60)
        np.testing.assert_array_equal(first, trimap(points, seed=3, n_iters=60))
        self.assertFalse(np.array_equal(first, trimap(points, seed=4, n_iters=60)))

    def test_the_gradient_is_the_losss(self):
        rng = np.random.default_rng(2)
        embedding = rng.normal(size=(15, 2))
        triplets = rng.integers(0, 15, size=(60, 3))
        triplets = triplets[(triplets[:, 0] != triplets[:, 1]) & (triplets[:, 0] != triplets[:, 2])]
        weights = rng.random(len(triplets))
        _, gradient = _loss_and_gradient(embedding, triplets, weights)
        numeric = np.zeros_like(embedding)
        for index in np.ndindex(embedding.shape):
            up, down = embedding.copy(), embedding.copy()
            up[index] += 1e-6
            down[index] -= 1e-6
            numeric[index] = (_loss_and_gradient(up, triplets, weights)[0] -
                              _loss_and_gradient(down, triplets, weights)[0]) / 2e-6
        np.testing.assert_allclose(gradient, numeric, atol=1e-7)


class CoverageTool(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = Path(tempfile.mkdtemp(prefix="coverage_test_"))

        def train(name, *options):
            subprocess.run([common.TRAIN, "--task", "inverted_pendulum", "--steps", "2000", "--quiet",
                            "--set", "eval_every=1000", "--set", "start_steps=500", *options,
                            "--out", str(cls.work / name)], check=True, capture_output=True)
        train("td3", "--algo", "td3", "--variant", "rn", "--set", "record_every=5")
        train("mtd3", "--algo", "mtd3", "--variant", "rn", "--set", "record_every=5")
        train("rv", "--algo", "td3", "--variant", "rv", "--set", "record_every=5")
        train("unrecorded", "--algo", "td3", "--variant", "rn")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def coverage(self, *args):
        return common.tool("coverage", *args)

    def test_the_two_figures_from_two_runs_records(self):
        out = self.work / "figures"
        result = self.coverage(self.work / "td3", self.work / "mtd3", "--window", "500", "--iterations", "50",
                               "--out", out)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        for name in ("coverage.png", "neighbours.png"):
            self.assertGreater((out / name).stat().st_size, 10000, name)
        summary = json.loads((out / "coverage.json").read_text())
        self.assertEqual(summary["windows"], [1, 2, 3, 4])
        self.assertEqual(summary["points"], 2 * 2000 // 5)  # every 5th step of 2000, two runs
        self.assertEqual([r["run"] for r in summary["neighbours"]["runs"]], ["td3", "mtd3"])
        self.assertGreaterEqual(summary["neighbours"]["runs"][0]["neighbours"], 1)  # the sampled one at least

    def test_bad_input_names_the_run_and_the_field(self):
        for runs, options, message in (
                (["td3", "unrecorded"], [], "unrecorded: record_every: the run has no training record"),
                (["td3", "nowhere"], [], "runs: " + str(self.work / "nowhere") + " is not a folder (no such run)"),
                (["td3", "rv"], [], "observation: the records' observation sizes differ (td3: 4, rv: 2)"),
                (["td3", "mtd3"], ["--windows", "1,9", "--window", "500"],
                 "windows: window 9 (steps 4001-4500) is beyond td3's 2000 recorded steps (windows 1 to 4)"),
                (["td3", "mtd3"], [], "window: td3 has 2000 recorded steps, less than one window of 10000")):
            result = self.coverage(*[self.work / r for r in runs], *options, "--out", self.work / "bad")
            self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
            self.assertIn(message, result.stderr)
        self.assertFalse((self.work / "bad" / "coverage.png").exists())

    def test_runs_of_different_tasks_are_refused(self):
        other = self.work / "hopper"
        subprocess.run([common.TRAIN, "--task", "hopper", "--steps", "1000", "--quiet", "--set", "eval_every=1000",
                        "--set", "record_every=5", "--out", str(other)], check=True, capture_output=True)
        result = self.coverage(self.work / "td3", other, "--out", self.work / "bad_task")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertIn("task: the runs are of different tasks (td3: inverted_pendulum, hopper: hopper)", result.stderr)


def write_record(folder, algo, n, seed, observations, start_steps=0, every=10):
    """A run folder holding only what the coverage tool reads: config.yaml and a training record
    whose seen (and true) observations are the given rows (rows x dim), one row per `every` steps."""
    folder.mkdir(parents=True)
    folder.joinpath("config.yaml").write_text(yaml.safe_dump(
        {"task": "synthetic", "variant": "rn", "algo": algo, "n": n, "seed": seed, "start_steps": start_steps}))
    dim = observations.shape[1]
    columns = (["step", "episode_step"] + [f"true/x{i}" for i in range(dim)] + [f"seen/x{i}" for i in range(dim)] +
               ["action/0", "reward"])
    steps = np.arange(len(observations)) * every
    rows = np.column_stack([steps, steps, observations, observations, np.zeros((len(observations), 2))])
    folder.joinpath("record.yaml").write_text(yaml.safe_dump(
        {"every": every, "dtype": "float32 little-endian", "data": "record.f32.gz", "columns": columns}))
    with gzip.open(folder / "record.f32.gz", "wb") as f:
        f.write(rows.astype("<f4").tobytes())
    return folder


class CoverageControl(unittest.TestCase):
    """Six synthetic runs, three seeds of each of two algorithms, 200 rows per window of 2,000
    steps, two windows: drawn alike (every run from one Gaussian) and apart (the second algorithm's
    runs from a Gaussian 10 standard deviations away)."""

    ROWS = 400  # two windows of 200 rows

    @classmethod
    def setUpClass(cls):
        cls.work = Path(tempfile.mkdtemp(prefix="coverage_control_test_"))
        rng = np.random.default_rng(0)
        for case, offset in (("alike", 0.0), ("apart", 10.0)):
            for seed in range(3):
                write_record(cls.work / case / f"td3_s{seed}", "td3", 1, seed, rng.normal(size=(cls.ROWS, 4)))
                write_record(cls.work / case / f"mtd3_s{seed}", "mtd3", 5, seed,
                             rng.normal(size=(cls.ROWS, 4)) + offset)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def control(self, case, *runs):
        out = self.work / f"{case}_out"
        runs = runs or [f"td3_s{s}" for s in range(3)] + [f"mtd3_s{s}" for s in range(3)]
        result = common.tool("coverage", "--control", "--window", "2000",
                             *[self.work / case / r for r in runs], "--out", out)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        return json.loads((out / "control.json").read_text()), out

    def shares(self, summary, kind):
        return np.array([p["share"] for p in summary["pairs"] if p["kind"] == kind])  # (pairs x windows)

    def test_runs_drawn_alike_share_about_half_like_a_runs_own_halves(self):
        summary, out = self.control("alike")
        self.assertEqual(summary["windows"], [1, 2])
        self.assertGreater((out / "control.png").stat().st_size, 10000)
        kinds = [p["kind"] for p in summary["pairs"]]
        self.assertEqual([kinds.count(k) for k in ("self split", "within", "between, same seed",
                                                   "between, other seed")], [6, 6, 3, 6])
        reference = self.shares(summary, "self split").mean()
        self.assertAlmostEqual(reference, 0.5, delta=0.05)
        for kind in ("within", "between, same seed", "between, other seed"):
            np.testing.assert_allclose(self.shares(summary, kind), reference, atol=0.15, err_msg=kind)
        self.assertGreater(summary["tests"]["between, same seed"]["overall"]["p"], 0.05)

    def test_runs_drawn_apart_share_none_and_the_test_separates_them(self):
        summary, _ = self.control("apart")
        np.testing.assert_array_less(self.shares(summary, "between, same seed"), 0.01)
        np.testing.assert_array_less(self.shares(summary, "between, other seed"), 0.01)
        np.testing.assert_allclose(self.shares(summary, "within"), 0.5, atol=0.15)
        same_seed = summary["tests"]["between, same seed"]
        # All 3 between pairs below all 6 within pairs: the least the test can say, 1 in C(9, 3).
        np.testing.assert_allclose(same_seed["p_per_window"], [1 / 84, 1 / 84])
        self.assertAlmostEqual(same_seed["overall"]["p"], 1 / 84)
        self.assertAlmostEqual(summary["tests"]["between, other seed"]["overall"]["p"], 1 / 924)

    def test_the_measure_on_sets_with_known_answers(self):
        rng = np.random.default_rng(1)
        a = rng.normal(size=(300, 3))
        # A set against its own copy: each point's twin (distance 0) is its nearest other point.
        self.assertEqual(neighbour_shares(a, a.copy()), (1.0, 1.0))
        self.assertEqual(neighbour_shares(a, a + 100.0), (0.0, 0.0))
        # Standardised together: an entry in large units (alike in both sets) does not drown the
        # one that sets them apart (10 standard deviations); unscaled, the shares would be near half.
        first = np.column_stack([rng.normal(0, 0.1, 300), rng.normal(0, 1000, 300)])
        second = np.column_stack([rng.normal(1, 0.1, 300), rng.normal(0, 1000, 300)])
        self.assertEqual(neighbour_shares(first, second), (0.0, 0.0))
        self.assertAlmostEqual(separation_p([0.1, 0.2, 0.3], [0.4, 0.5, 0.6, 0.7, 0.8, 0.9]), 1 / 84)
        self.assertAlmostEqual(separation_p([0.7, 0.8, 0.9], [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), 1.0)

    def test_the_random_phase_is_left_out_of_the_overall_test(self):
        rng = np.random.default_rng(2)
        for seed in range(2):
            write_record(self.work / "phase" / f"td3_s{seed}", "td3", 1, seed, rng.normal(size=(self.ROWS, 4)),
                         start_steps=2000)
            write_record(self.work / "phase" / f"mtd3_s{seed}", "mtd3", 5, seed, rng.normal(size=(self.ROWS, 4)),
                         start_steps=2000)
        summary, _ = self.control("phase", "td3_s0", "td3_s1", "mtd3_s0", "mtd3_s1")
        self.assertEqual(summary["learning_windows"], [2])
        self.assertEqual(summary["tests"]["between, same seed"]["overall"]["windows"], [2])

    def test_runs_it_cannot_compare_are_refused(self):
        for runs, message in ((["td3_s0", "td3_s1"], "control: give runs of exactly two algorithms to compare "
                                                     "(TD3: 2 runs)"),
                              (["td3_s0", "mtd3_s0"], "control: give two or more runs of at least one algorithm")):
            out = self.work / "refused"
            result = common.tool("coverage", "--control", "--window", "2000",
                                 *[self.work / "alike" / r for r in runs], "--out", out)
            self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
            self.assertIn(message, result.stderr)
            self.assertFalse(out.exists())


if __name__ == "__main__":
    common.main()

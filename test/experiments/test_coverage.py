"""The coverage tool and its TriMap: the embedding keeps well-separated clusters apart and is the
same for the same seed, its gradient is the loss's, and the tool makes the paper's two figures
from real training records, refusing what it cannot compare (exit 2, naming the run and field)."""

import json
import shutil
import subprocess
import tempfile
import unittest
from pathlib import Path

import numpy as np
from sklearn.neighbors import NearestNeighbors

import common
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


if __name__ == "__main__":
    common.main()

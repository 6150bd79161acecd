"""Claims and their verdicts (pomdp_rl_experiments.claims), on runs built by hand whose answers are
known: each verdict kind (supported, contradicted, equivalent, not shown), Holm's adjusted p
against a hand computation, the report's verdicts.md, the refusals of bad claims (exit 2, nothing
written), and the sequential design of sweep --until-decided: under the null (both series from one
distribution, a normal one and a skewed one like the runs' maxima) the fraction of 10,000
simulated studies that declare `supported` at any look stays at or below alpha."""

import math
import tempfile
import unittest
from pathlib import Path

import numpy as np
import yaml
from scipy import stats

import common
from pomdp_rl_experiments import claims as claims_module
from pomdp_rl_experiments.errors import BadInput
from pomdp_rl_experiments.experiment import experiment_from_data


def make_run(root, name, seed, best, algo="td3"):
    """A COMPLETE run whose maximum (and last evaluation) is `best`."""
    folder = Path(root) / name
    folder.mkdir(parents=True)
    config = {"task": "hopper", "model_path": "", "variant": "rn", "reward": "original", "algo": algo,
              "seed": seed, "steps": 4000, "eval_every": 2000, "eval_episodes": 5}
    (folder / "config.yaml").write_text(yaml.safe_dump(config))
    (folder / "progress.csv").write_text("step,eval_return_mean,eval_return_std,eval_length_mean,wall_time_s\n"
                                         f"2000,{best / 2},1.0,100,1\n4000,{best},1.0,100,2\n")
    (folder / "COMPLETE").write_text("step: 4000\n")


def study(root, cells, claim_list, families=None, sequential=None, seeds=None, algos=None):
    """An experiment whose cells are `cells` ({name: [figure of each seed]}), its runs written
    (each cell's runs as `algos`[cell] trains them, for the report's own cells; TD3 by default)."""
    n = max(len(v) for v in cells.values())
    for cell, values in cells.items():
        for seed, value in enumerate(values):
            make_run(root, f"{cell}_s{seed}", seed, value, (algos or {}).get(cell, "td3"))
    data = {"base": {"task": "hopper", "steps": 4000, "algo": "td3"},
            "axes": {"cell": [{"name": cell, "set": {"variant": "rn"}} for cell in cells]},
            "seeds": seeds or list(range(n)),
            "claims": {"families": families or {"main": {}}, "list": claim_list}}
    if sequential:
        data["claims"]["sequential"] = sequential
    return data


def claim(name, better, than, **more):
    return dict({"name": name, "better": better, "than": than, "figure": "max", "sided": "one", "family": "main"},
                **more)


class VerdictKinds(unittest.TestCase):
    def setUp(self):
        self.root = Path(tempfile.mkdtemp())

    def found(self, cells, claim_list, families=None):
        data = study(self.root, cells, claim_list, families)
        experiment = experiment_from_data(data, "test.yaml", "test")
        return {v.claim.name: v for v in claims_module.verdicts(experiment.claims, self.root)}

    def test_each_kind(self):
        cells = {"ahead": [100, 101, 102, 103, 104, 105], "behind": [50, 51, 52, 53, 54, 55],
                 "level_a": [100, 100.5, 99.5, 100.2, 99.8, 100.1], "level_b": [100.1, 99.6, 100.4, 99.9, 100.3, 99.7],
                 "wide_a": [100, 50, 150, 80, 120, 60], "wide_b": [90, 60, 140, 70, 130, 110]}
        found = self.found(cells, [claim("up", "ahead", "behind"), claim("down", "behind", "ahead"),
                                   claim("same", "level_a", "level_b", sided="two", smallest_effect={"return": 5}),
                                   claim("open", "wide_a", "wide_b", sided="two", smallest_effect={"return": 5})],
                           {"main": {"correction": "none"}})
        self.assertEqual(found["up"].verdict, "supported")
        self.assertEqual(found["down"].verdict, "contradicted")
        self.assertEqual(found["same"].verdict, "equivalent")
        self.assertEqual(found["open"].verdict, "not shown")
        self.assertEqual((found["up"].n_better, found["up"].n_than), (6, 6))
        # The declared direction's p is scipy's one-sided Welch test, on the figures written.
        expected = stats.ttest_ind(cells["ahead"], cells["behind"], equal_var=False, alternative="greater").pvalue
        self.assertAlmostEqual(found["up"].p, expected, places=12)
        # Equivalence within 5 of two cells 0.02 apart: TOST's p is tiny; the open pair's is not.
        self.assertLess(found["same"].p_equivalence_adjusted, 0.05)
        self.assertGreater(found["open"].p_equivalence_adjusted, 0.05)

    def test_holm_against_a_hand_computation(self):
        cells = {"a": [10, 12, 14, 16], "b": [9, 11, 13, 12], "c": [20, 22, 21, 25], "d": [5, 6, 8, 4],
                 "e": [30, 31, 29, 33], "f": [28, 30, 27, 29]}
        found = self.found(cells, [claim("ab", "a", "b"), claim("cd", "c", "d"), claim("ef", "e", "f")])
        raw = {name: stats.ttest_ind(cells[x], cells[y], equal_var=False, alternative="greater").pvalue
               for name, x, y in (("ab", "a", "b"), ("cd", "c", "d"), ("ef", "e", "f"))}
        # Holm: sorted p(1) <= p(2) <= p(3); adjusted p(i) = max over j <= i of (m - j + 1) p(j), at most 1.
        order = sorted(raw, key=raw.get)
        running, by_hand = 0.0, {}
        for i, name in enumerate(order):
            running = max(running, (3 - i) * raw[name])
            by_hand[name] = min(1.0, running)
        for name in raw:
            self.assertAlmostEqual(found[name].p_adjusted, by_hand[name], places=12, msg=name)
        self.assertEqual(found["cd"].verdict, "supported")  # p ~ 1e-4, three times that is below 0.05

    def test_the_report_writes_verdicts(self):
        cells = {"ahead": [100, 101, 102, 103], "behind": [50, 51, 52, 53]}
        data = study(self.root, cells, [claim("up", "ahead", "behind")], algos={"ahead": "ppo", "behind": "td3"})
        path = self.root / "study.yaml"
        path.write_text(yaml.safe_dump(data))
        out = self.root / "report_out"
        result = common.tool("report", self.root, "--out", out, "--claims", path)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = (out / "verdicts.md").read_text()
        self.assertIn("| up | ahead > behind | max | one | 4 + 4 |", text)
        self.assertIn("**supported**", text)


class LinkedRunFiles(unittest.TestCase):
    def test_a_link_in_a_run_folder_is_trusted_by_no_reader(self):
        # A run folder's files are its own: the report leaves out a run whose progress.csv is a
        # link to a file elsewhere, and a verdict that would read it is refused.
        from pomdp_rl_experiments.cells import read_results
        root = Path(tempfile.mkdtemp())
        data = study(root, {"ahead": [100, 101, 102], "behind": [50, 51, 52]}, [claim("up", "ahead", "behind")])
        outside = root / "elsewhere.csv"
        outside.write_text((root / "ahead_s0" / "progress.csv").read_text())
        (root / "ahead_s0" / "progress.csv").unlink()
        (root / "ahead_s0" / "progress.csv").symlink_to(outside)
        complete, _, unreadable = read_results(root)
        self.assertEqual(len(complete), 5)
        self.assertEqual([name for name, _ in unreadable], ["ahead_s0"])
        self.assertIn("is a symbolic link", unreadable[0][1])
        experiment = experiment_from_data(data, "test.yaml", "test")
        with self.assertRaisesRegex(BadInput, "ahead_s0/progress.csv is a symbolic link"):
            claims_module.verdicts(experiment.claims, root)


class BadClaims(unittest.TestCase):
    def setUp(self):
        self.root = Path(tempfile.mkdtemp())
        self.cells = {"ahead": [100, 101, 102], "behind": [50, 51, 52]}

    def refused(self, pattern, claim_list=None, families=None, sequential=None):
        self.count = getattr(self, "count", 0) + 1
        tree = self.root / f"tree{self.count}"
        data = study(tree, self.cells, claim_list or [claim("up", "ahead", "behind")], families, sequential)
        with self.assertRaisesRegex(BadInput, pattern):
            experiment_from_data(data, "test.yaml", "test")
        # The tools refuse it with exit 2, writing nothing.
        path = self.root / "bad.yaml"
        path.write_text(yaml.safe_dump(data))
        out = self.root / "never"
        result = common.tool("report", tree, "--out", out, "--claims", path)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertRegex(result.stderr, pattern)
        self.assertFalse(out.exists())

    def test_refusals(self):
        self.refused(r"claims\.list\.up\.than: 'nowhere' is not a cell of the design",
                     [claim("up", "ahead", "nowhere")])
        self.refused(r"claims\.list\.up\.name: two claims have this name",
                     [claim("up", "ahead", "behind"), claim("up", "behind", "ahead")])
        self.refused(r"claims\.families\.main\.alpha: must be in \(0, 1\), got 1\.5", families={"main": {"alpha": 1.5}})
        self.refused(r"claims\.families\.main\.alpha: must be in \(0, 1\), got 0", families={"main": {"alpha": 0}})
        self.refused(r"claims\.sequential\.block: must be an integer >= 1, got 0", sequential={"block": 0, "cap": 10})
        self.refused(r"claims\.sequential\.cap: must be an integer >= the 3 seeds already there, got 2",
                     sequential={"block": 1, "cap": 2})
        self.refused(r"claims\.list\.up\.family: 'other' is not a family", [claim("up", "ahead", "behind", family="other")])
        self.refused(r"claims\.list\.up\.sidedness: unknown key", [dict(claim("up", "ahead", "behind"), sidedness="one")])
        self.refused(r"claims\.list\.up\.figure: 'mean' \(allowed: max, final\)",
                     [claim("up", "ahead", "behind", figure="mean")])


class CurveBands(unittest.TestCase):
    """The learning curves' bands: the 95% bootstrap interval of the mean over seeds, none below 3."""

    def test_band_is_a_bootstrap_interval_of_the_mean(self):
        from pomdp_rl_experiments.cells import Cell, RunResult
        from pomdp_rl_experiments.plots import cell_curve
        rng = np.random.default_rng(3)
        returns = [list(rng.normal(100 * i, 30, size=40)) for i in range(1, 6)]
        runs = [RunResult(Path(), f"s{i}", {"seed": i}, list(range(1, 41)), r) for i, r in enumerate(returns)]
        _, mean, band = cell_curve(Cell("t", "MDP", "TD3", "TD3", True, runs), sigma_steps=0)
        np.testing.assert_allclose(mean, np.mean(returns, axis=0))
        # An independent bootstrap of the mean at one step, by hand: the same interval to a few percent
        # of the seeds' spread (both from 2000 resamples).
        at = np.array(returns)[:, 7]
        hand = np.random.default_rng(11).choice(at, size=(20000, 5)).mean(axis=1)
        low, high = np.percentile(hand, [2.5, 97.5])
        self.assertAlmostEqual(band[0][7], low, delta=0.05 * at.std())
        self.assertAlmostEqual(band[1][7], high, delta=0.05 * at.std())
        self.assertTrue(np.all(band[0] <= mean) and np.all(mean <= band[1]))
        _, _, none = cell_curve(Cell("t", "MDP", "TD3", "TD3", True, runs[:2]), sigma_steps=0)
        self.assertIsNone(none)


class SequentialNull(unittest.TestCase):
    """sweep --until-decided's design, simulated: looks at 10, 15, 20 and 25 seeds a side, each
    deciding with claims.decide at alpha / 4, a study stopping at its first decided look."""

    STUDIES = 10000
    ALPHA = 0.05

    def rate(self, draw, sided):
        family = claims_module.Family("main", alpha=self.ALPHA)
        one = claims_module.Claim("null", "x", "y", "max", sided, "main")
        k = 1 + math.ceil((25 - 10) / 5)
        rng = np.random.default_rng(7)
        supported = 0
        for _ in range(self.STUDIES):
            x, y = draw(rng, 25), draw(rng, 25)
            for n in (10, 15, 20, 25):
                verdict = claims_module.decide([(one, list(x[:n]), list(y[:n]), math.nan)], family,
                                               self.ALPHA / k)[0].verdict
                if verdict != "not shown":
                    supported += verdict == "supported"
                    break
        return supported / self.STUDIES

    def test_error_rate_at_or_below_alpha(self):
        normal = lambda rng, n: rng.normal(500, 200, n)  # noqa: E731
        # Like the runs' maxima: each the largest of 20 evaluations of a skewed return.
        maxima = lambda rng, n: rng.lognormal(6, 0.8, (n, 20)).max(axis=1)  # noqa: E731
        for name, draw in (("normal", normal), ("maxima", maxima)):
            for sided in ("one", "two"):
                rate = self.rate(draw, sided)
                print(f"null {name} {sided}-sided: {rate:.4f} of {self.STUDIES} studies declared supported")
                self.assertLessEqual(rate, self.ALPHA, f"{name} {sided}")
        # Without the split (each look at alpha), the same design exceeds alpha: the split is what holds it.
        family = claims_module.Family("main", alpha=self.ALPHA)
        one = claims_module.Claim("null", "x", "y", "max", "one", "main")
        rng = np.random.default_rng(7)
        unsplit, studies = 0, 2000
        for _ in range(studies):
            x, y = rng.normal(0, 1, 25), rng.normal(0, 1, 25)
            unsplit += any(claims_module.decide([(one, list(x[:n]), list(y[:n]), math.nan)], family, self.ALPHA)[0]
                           .verdict == "supported" for n in (10, 15, 20, 25))
        print(f"null normal one-sided, every look at alpha: {unsplit / studies:.4f} of {studies} studies")
        self.assertGreater(unsplit / studies, self.ALPHA)


if __name__ == "__main__":
    common.main()

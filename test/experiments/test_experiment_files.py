"""Experiment files: each file under config/experiments expands into the runs of its study, with
stable names; malformed files are refused naming the field (the sweep exits 2)."""

import tempfile
import unittest
from pathlib import Path

import common
from pomdp_rl_experiments import registry
from pomdp_rl_experiments.errors import BadInput
from pomdp_rl_experiments.paper_table import load_paper_table
from pomdp_rl_experiments.experiment import Run, experiment_from_data, load_experiment
from pomdp_rl_experiments.train_tool import check_options, expected_config

EXPERIMENTS = common.REPO / "config" / "experiments"


def paper_design():
    """The paper's robots and POMDP stages, read from its table (data/), in the registry's order,
    which the design files follow: (["ant", ...], ["rv", ...])."""
    cells = load_paper_table()
    known = registry.registry()
    tasks = [task for task in known.tasks if any(cell[0] == task for cell in cells)]
    versions = {cell[1] for cell in cells}
    return tasks, [stage for stage in known.stages if "P-" + stage.upper() in versions]


def names(file_name):
    return [run.name for run in load_experiment(EXPERIMENTS / file_name).runs]


def product(*parts):
    out = [""]
    for values in parts:
        out = [f"{a}_{b}" if a else b for a in out for b in values]
    return out


class ExperimentFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tasks, cls.pomdps = paper_design()

    def test_every_file_is_tested_here(self):
        files = sorted(p.name for p in EXPERIMENTS.glob("*.yaml"))
        self.assertEqual(files, sorted(["paper.yaml", "reduced.yaml", "multistep.yaml", "accumulated_reward.yaml",
                                        "ppo_nstep.yaml", "exploration_td3.yaml", "exploration_sac.yaml",
                                        "exploration_ppo.yaml", "smoke.yaml", "matrix.yaml", "sensor_faults.yaml",
                                        "headline.yaml", "headline_seeds.yaml", "headline_seeds_block1.yaml",
                                        "hypotheses_small.yaml",
                                        "observers.yaml", "robots.yaml"]))

    def test_paper_design(self):
        runs = load_experiment(EXPERIMENTS / "paper.yaml").runs
        self.assertEqual(len(runs), 4 * 5 * 6 * 3)
        algos = ["ppo", "td3", "sac", "mtd3_5", "msac_5", "lstm_td3_5"]
        self.assertEqual([r.name for r in runs],
                         product(self.tasks, ["mdp"] + self.pomdps, algos, ["s0", "s1", "s2"]))
        # every cell of the paper's table, by its task, version and column
        known = registry.registry()
        cells = {(r.options["task"], "MDP" if r.options["variant"] == known.fully_observed
                  else "P-" + r.options["variant"].upper(), known.label(r.options)) for r in runs}
        self.assertEqual(cells, set(load_paper_table()))
        by_name = {r.name: r.options for r in runs}
        self.assertEqual(by_name["hopper_rn_mtd3_5_s0"],
                         {"steps": 2500000, "task": "hopper", "variant": "rn", "algo": "mtd3", "n": 5, "seed": 0})
        self.assertEqual(by_name["ant_rv_lstm_td3_5_s2"]["history"], 5)
        self.assertEqual(by_name["walker2d_flk_ppo_s1"],
                         {"steps": 2500000, "task": "walker2d", "variant": "flk", "algo": "ppo", "seed": 1})

    def test_matrix_is_every_cell_of_the_papers_table_at_a_reduced_budget(self):
        runs = load_experiment(EXPERIMENTS / "matrix.yaml").runs
        algos = ["ppo", "td3", "sac", "mtd3_5", "msac_5", "lstm_td3_5"]
        self.assertEqual([r.name for r in runs], product(self.tasks, ["mdp"] + self.pomdps, algos, ["s0"]))
        paper = {r.name.removesuffix("_s0"): r.options for r in load_experiment(EXPERIMENTS / "paper.yaml").runs
                 if r.name.endswith("_s0")}
        for run in runs:  # the paper's cells, but for the budget
            expected = dict(paper[run.name.removesuffix("_s0")], steps=50000 if "lstm" in run.name else 100000)
            self.assertEqual(run.options, expected, run.name)

    def test_headline_study(self):
        runs = load_experiment(EXPERIMENTS / "headline.yaml").runs
        algos = ["td3", "mtd3_5", "ppo", "sac", "msac_5"]
        self.assertEqual([r.name for r in runs], product(["walker2d", "hopper"], ["rn", "mdp"], algos, ["s0", "s1", "s2"]))
        paper = {r.name: r.options for r in load_experiment(EXPERIMENTS / "paper.yaml").runs}
        recorded = [r.name for r in runs if "record_every" in r.options]
        # Recorded: the runs of the paper's coverage figures, first in the file's order.
        self.assertEqual(recorded, [r.name for r in runs[:6]])
        self.assertEqual(recorded, product(["walker2d_rn"], ["td3", "mtd3_5"], ["s0", "s1", "s2"]))
        for run in runs:  # the paper's runs, but for the budget and the record
            expected = dict(paper[run.name], steps=500000)
            if run.name in recorded:
                expected["record_every"] = 10
            self.assertEqual(run.options, expected, run.name)

    def test_headline_seeds_are_the_headline_cells_settings(self):
        # Seeds 3-9 of the four cells where the claims split, each with the headline's settings
        # of its cell (a cell's seeds share every other setting), under the headline's run names.
        runs = load_experiment(EXPERIMENTS / "headline_seeds.yaml").runs
        cells = ["hopper_rn_td3", "hopper_rn_mtd3_5", "walker2d_rn_ppo", "walker2d_rn_td3"]
        self.assertEqual([r.name for r in runs], [f"{c}_s{s}" for c in cells for s in range(3, 10)])
        headline = {r.name: r.options for r in load_experiment(EXPERIMENTS / "headline.yaml").runs}
        for run in runs:
            cell = run.name.rsplit("_s", 1)[0]
            expected = dict(headline[f"{cell}_s0"], seed=run.options["seed"])
            expected.pop("record_every", None)  # the coverage records are the first three seeds'
            self.assertEqual(run.options, expected, run.name)

    def test_headline_block1_is_the_first_block_until_decided_adds(self):
        # Seeds 10-14 of the four cells, as sweep --until-decided adds them after the ten-seed look
        # (headline_seeds.yaml's claims: a block of five after seeds 0-9), with the same settings.
        seeds = load_experiment(EXPERIMENTS / "headline_seeds.yaml")
        self.assertEqual(seeds.claims.seeds, list(range(10)))
        self.assertEqual((seeds.claims.sequential.block, seeds.claims.sequential.cap), (5, 25))
        cells = sorted({c for claim in seeds.claims.claims for c in (claim.better, claim.than)})
        by_cell = {r.name.rsplit("_s", 1)[0]: r.options for r in seeds.runs}
        block = {r.name: r.options for r in load_experiment(EXPERIMENTS / "headline_seeds_block1.yaml").runs}
        self.assertEqual(block, {f"{c}_s{s}": dict(by_cell[c], seed=s) for c in cells for s in range(10, 15)})

    def test_declared_claims(self):
        # Every comparison of the observers' reading (5 series x 3 baselines x 2 figures), the
        # paper's 12 on the headline's cells, and the two split claims by both figures.
        for name, count in (("observers.yaml", 30), ("headline.yaml", 12), ("headline_seeds.yaml", 4)):
            self.assertEqual(len(load_experiment(EXPERIMENTS / name).claims.claims), count, name)

    def test_observers_study(self):
        # TD3 with each observer, on the headline's P-RN cells with the headline's settings of TD3
        # (so that the headline's TD3, MTD3(5) and PPO runs are its baselines), and the RV cell's
        # four series; seeds 0-2, 500k steps.
        runs = {r.name: r.options for r in load_experiment(EXPERIMENTS / "observers.yaml").runs}
        self.assertEqual(len(runs), 24)
        headline = {r.name: r.options for r in load_experiment(EXPERIMENTS / "headline.yaml").runs}
        for task in ("hopper", "walker2d"):
            for name, observer in (("stack4", "stack:4"), ("kf", "kf:q=0.001,r=0.01")):
                for seed in range(3):
                    td3 = dict(headline[f"{task}_rn_td3_s{seed}"])
                    td3.pop("record_every", None)
                    self.assertEqual(runs[f"{task}_rn_td3_{name}_s{seed}"], dict(td3, observer=observer))
        for name, options in (("td3", {"algo": "td3"}), ("td3_fd", {"algo": "td3", "observer": "fd:dt=0.008"}),
                              ("mtd3_5", {"algo": "mtd3", "n": 5}), ("ppo", {"algo": "ppo"})):
            for seed in range(3):
                self.assertEqual(runs[f"hopper_rv_{name}_s{seed}"],
                                 dict(options, task="hopper", variant="rv", seed=seed, steps=500000))

    def test_hypotheses_small_study(self):
        # Hopper P-RN, seed 0, 100k steps: the matrix's five runs of the cell and its three runs
        # of Hopper MDP that H1 compares, as they are, and every run of that cell in the design
        # files of hypotheses 2-4, under the same names and settings but for the budget.
        runs = {r.name: r.options for r in load_experiment(EXPERIMENTS / "hypotheses_small.yaml").runs}
        matrix = {r.name: r.options for r in load_experiment(EXPERIMENTS / "matrix.yaml").runs}
        reused = ([f"hopper_rn_{a}_s0" for a in ("ppo", "td3", "sac", "mtd3_5", "msac_5")]
                  + [f"hopper_mdp_{a}_s0" for a in ("ppo", "td3", "sac")])
        for name in reused:
            self.assertEqual(runs[name], matrix[name], name)
        design = {}  # the exploration files first: their default values repeat the others' runs
        for file in ("exploration_td3.yaml", "exploration_sac.yaml", "exploration_ppo.yaml", "multistep.yaml",
                     "ppo_nstep.yaml", "accumulated_reward.yaml"):
            design.update({r.name: r.options for r in load_experiment(EXPERIMENTS / file).runs
                           if r.name.startswith("hopper_rn_") and r.name.endswith("_s0")})
        expected = {name: dict(options, steps=100000) for name, options in design.items() if name not in reused}
        self.assertEqual({name: options for name, options in runs.items() if name not in reused}, expected)
        self.assertEqual((len(runs), len(expected)), (40, 32))

    def test_reduced_design(self):
        runs = load_experiment(EXPERIMENTS / "reduced.yaml").runs
        self.assertEqual([r.name for r in runs],
                         product(["hopper", "walker2d"], ["mdp", "rn"], ["ppo", "td3", "mtd3_5"], ["s0", "s1"]))
        self.assertEqual({r.options["steps"] for r in runs}, {200000})

    def test_multistep_sweep(self):
        algos = ["td3", "mtd3_2", "mtd3_3", "mtd3_4", "mtd3_5", "sac", "msac_2", "msac_3", "msac_4", "msac_5"]
        self.assertEqual(names("multistep.yaml"), product(self.tasks, self.pomdps, algos, ["s0", "s1", "s2"]))
        runs = {r.name: r.options for r in load_experiment(EXPERIMENTS / "multistep.yaml").runs}
        self.assertEqual((runs["hopper_rn_msac_3_s0"]["algo"], runs["hopper_rn_msac_3_s0"]["n"]), ("msac", 3))

    def test_accumulated_reward(self):
        got = names("accumulated_reward.yaml")
        self.assertEqual(got, product(self.tasks, self.pomdps, ["td3", "sac", "mtd3_5", "msac_5"], ["avg5", "sum5"],
                                      ["s0", "s1", "s2"]))
        runs = {r.name: r.options for r in load_experiment(EXPERIMENTS / "accumulated_reward.yaml").runs}
        self.assertEqual(runs["ant_flk_sac_sum5_s0"]["reward"], "sum:5")

    def test_exploration_sweeps_share_the_default_runs_with_the_paper_design(self):
        paper = set(names("paper.yaml")) | set(names("ppo_nstep.yaml"))
        cases = {"exploration_td3.yaml": (["td3", "mtd3_5"], ["noise0.0001", "noise0.001", "noise0.01"], 4),
                 "exploration_sac.yaml": (["sac", "msac_5"], ["alpha0.001", "alpha0.01", "alpha0.1"], 4),
                 "exploration_ppo.yaml": (["ppo", "ppo_nstep_5"], ["clip0.5", "clip0.99"], 3)}
        for file_name, (algos, studied, values) in cases.items():
            got = names(file_name)
            self.assertEqual(len(got), 4 * 5 * 2 * values * 3, file_name)
            default_runs = product(self.tasks, ["mdp"] + self.pomdps, algos, ["s0", "s1", "s2"])
            self.assertTrue(set(default_runs) <= set(got), file_name)
            self.assertTrue(set(default_runs) <= paper, file_name)
            self.assertEqual(set(got) - set(default_runs),
                             set(product(self.tasks, ["mdp"] + self.pomdps, algos, studied, ["s0", "s1", "s2"])))
        runs = {r.name: r.options for r in load_experiment(EXPERIMENTS / "exploration_td3.yaml").runs}
        self.assertEqual(runs["hopper_rn_td3_noise0.001_s0"]["act_noise"], 0.001)
        self.assertEqual(runs["hopper_rn_td3_s0"]["act_noise"], 0.1)

    def test_ppo_nstep(self):
        self.assertEqual(names("ppo_nstep.yaml"),
                         product(self.tasks, ["mdp"] + self.pomdps, ["ppo", "ppo_nstep_1", "ppo_nstep_5"], ["s0", "s1", "s2"]))

    def test_smoke(self):
        self.assertEqual(names("smoke.yaml"),
                         product(["inverted_pendulum"], ["mdp", "rn"], ["ppo", "td3"], ["s0", "s1"]))


    def test_sensor_faults(self):
        runs = load_experiment(EXPERIMENTS / "sensor_faults.yaml").runs
        self.assertEqual([r.name for r in runs], product(["hopper", "walker2d"], ["mdp", "qnt", "bias", "qnt_bias"],
                                                         ["ppo", "td3", "mtd3_5"], ["s0", "s1", "s2"]))
        # Its variants are stages with parameters: the train tool checks them as written.
        variants = {r.options["variant"]: r for r in runs if r.options["task"] == "hopper"}
        self.assertEqual(check_options(common.TRAIN, list(variants.values())), {})


class TrainToolAcceptsEveryFile(unittest.TestCase):
    def test_every_algorithm_setting_of_every_file(self):
        """The train tool checks each distinct algorithm setting of the files (on InvertedPendulum; the
        files' tasks and variants are the paper's plain ones, checked by name above)."""
        settings = {}
        for path in sorted(EXPERIMENTS.glob("*.yaml")):
            for run in load_experiment(path).runs:
                options = dict(run.options, task="inverted_pendulum", variant="mdp", seed=0)
                key = repr(sorted(options.items()))
                settings.setdefault(key, Run(f"{path.stem}:{run.name}", options))
        refused = check_options(common.TRAIN, list(settings.values()), jobs=2)
        self.assertEqual(refused, {})
        self.assertGreater(len(settings), 20)

    def test_the_check_catches_what_python_does_not_know(self):
        runs = [Run("a_s0", {"task": "hopper", "algo": "sac", "steps": 10, "act_noise": 0.1, "seed": 0}),
                Run("b_s0", {"task": "hopper", "algo": "td3", "steps": 10, "variant": "flk:p=1.5", "seed": 0}),
                Run("c_s0", {"task": "hopper", "algo": "td3", "steps": 10, "seed": 0})]
        refused = check_options(common.TRAIN, runs)
        self.assertEqual(sorted(refused), ["a_s0", "b_s0"])
        self.assertIn("act_noise: does not apply to algorithm 'sac'", refused["a_s0"])
        self.assertIn("flk:p must be in [0, 1]", refused["b_s0"])


class TaskFilesInExperimentFiles(unittest.TestCase):
    """A task file in an experiment file is relative to the experiment file; its runs go by the
    file's name, and each would keep a copy of it (config.yaml's task_file)."""

    def test_relative_to_the_experiment_file_and_by_its_name(self):
        robots = EXPERIMENTS.parent.parent / "robots"
        runs = load_experiment(EXPERIMENTS / "robots.yaml").runs
        self.assertEqual([r.name for r in runs], ["planar_quadruped_td3_s0", "planar_quadruped_ppo_s0",
                                                  "urdf_crawler_td3_s0", "urdf_crawler_ppo_s0"])
        for run in runs:
            robot = run.name.rsplit("_", 2)[0]  # planar_quadruped, urdf_crawler
            self.assertTrue(Path(run.options["task"]).samefile(robots / robot / f"{robot}.yaml"), run.options["task"])
        expected = expected_config(runs[0])
        self.assertEqual((expected["task"], expected["task_file"]), ("planar_quadruped", "task/planar_quadruped.yaml"))
        self.assertEqual(check_options(common.TRAIN, list(runs)), {})

    def test_a_missing_task_file_is_refused_by_the_train_tool(self):
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "e.yaml"
            path.write_text("base: {steps: 10, task: nowhere/robot.yaml}\naxes: {algo: [td3]}\nseeds: [0]\n")
            runs = load_experiment(path).runs
            self.assertEqual(runs[0].options["task"], str(Path(folder) / "nowhere/robot.yaml"))
            refused = check_options(common.TRAIN, list(runs))
            self.assertIn("task: " + str(Path(folder) / "nowhere/robot.yaml") + " not found", refused["td3_s0"])


class MalformedFiles(unittest.TestCase):
    def refused(self, data, *fragments):
        with self.assertRaises(BadInput) as caught:
            experiment_from_data(data, source="x.yaml", name="x")
        for fragment in fragments:
            self.assertIn(fragment, str(caught.exception))

    def good(self):
        return {"base": {"steps": 10, "task": "hopper"}, "axes": {"algo": ["ppo", "td3"]}, "seeds": [0, 1]}

    def test_a_good_file_expands(self):
        runs = experiment_from_data(self.good(), source="x.yaml", name="x").runs
        self.assertEqual([r.name for r in runs], ["ppo_s0", "ppo_s1", "td3_s0", "td3_s1"])

    def test_unknown_names(self):
        data = self.good()
        data["axes"]["algo"].append({"name": "ddpg", "set": {"algo": "ddpg"}})
        known = registry.registry()
        self.refused(data, f"x.yaml: axes.algo[2].set.algo: unknown algorithm 'ddpg' (allowed: {', '.join(known.algorithms)})")
        data = self.good()
        data["base"]["task"] = "swimmer"
        self.refused(data, f"base.task: unknown task 'swimmer' (allowed: {', '.join(known.tasks)})")
        data = self.good()
        data["axes"]["variant"] = ["rn", "rv+blur:p=0.1"]
        self.refused(data, "axes.variant[1]: unknown variant stage 'blur' in 'rv+blur:p=0.1' "
                           f"(allowed: mdp, {', '.join(known.stages)})")
        data = self.good()
        data["base"]["reward"] = "mean:5"
        self.refused(data, "base.reward: unknown reward 'mean:5' (allowed: original, avg:N, sum:N)")

    def test_structure(self):
        data = self.good()
        del data["seeds"]
        self.refused(data, "seeds: required")
        data = self.good()
        data["seed"] = [0]
        self.refused(data, "seed: unknown key (allowed: description, base, axes, seeds, where, claims)")
        data = self.good()
        data["base"].pop("steps")
        self.refused(data, "no steps for the runs ppo")
        data = self.good()
        data["axes"]["algo"] = [{"name": "mtd3_5", "set": {"algo": "mtd3", "n": 5}},
                                {"name": "mtd3_5", "set": {"algo": "mtd3"}}]
        self.refused(data, "two runs are named mtd3_5_s0")
        data = self.good()
        data["axes"]["variant"] = ["rn:sigma=0.05"]
        self.refused(data, "axes.variant[0]: 'rn:sigma=0.05' cannot be part of a run name")
        data = self.good()
        data["axes"]["noise"] = [{"name": "n", "set": {"algo": "sac"}}]
        self.refused(data, "axes.noise[0]: sets algo, which axes.algo[0] sets too")
        data = self.good()
        data["seeds"] = [0, 0]
        self.refused(data, "seeds: a seed is listed twice")
        data = self.good()
        data["base"]["n"] = 0
        self.refused(data, "base.n: must be an integer >= 1, got 0")

    def test_where_adds_options_to_the_runs_it_matches(self):
        data = dict(self.good(), axes={"variant": ["mdp", "rn"], "algo": ["ppo", "td3"]},
                    where=[{"match": {"variant": "rn", "algo": ["td3"]}, "set": {"record_every": 10}}])
        runs = {r.name: r.options for r in experiment_from_data(data, source="x.yaml", name="x").runs}
        self.assertEqual(sorted(name for name, options in runs.items() if "record_every" in options),
                         ["rn_td3_s0", "rn_td3_s1"])
        for broken, fragment in (
                ({"match": {"task": "hopper"}, "set": {"record_every": 10}}, "where[0].match.task: not an axis"),
                ({"match": {"algo": "sac"}, "set": {"record_every": 10}},
                 "where[0].match.algo: no value named 'sac' (allowed: ppo, td3)"),
                ({"match": {"algo": "td3"}, "set": {"seed": 1}}, "where[0].set: sets seed"),
                ({"match": {"algo": "td3"}, "set": {"algo": "sac"}}, "where[0]: sets algo, which axes.algo[1] sets too"),
                ({"match": {"algo": "td3"}}, "where[0]: expected {match:")):
            self.refused(dict(data, where=[broken]), fragment)

    def test_not_yaml(self):
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "broken.yaml"
            path.write_text("axes: [task: hopper\nseeds: [0]\n")
            with self.assertRaises(BadInput) as caught:
                load_experiment(path)
            self.assertIn(f"{path}: not valid YAML at line", str(caught.exception))


if __name__ == "__main__":
    common.main()

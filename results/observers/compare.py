#!/usr/bin/python3
"""The observers study's table: per cell, each TD3-with-observer series against plain TD3, MTD3(5)
and PPO of the same task and variant, by the maximum (the paper's figure) and the final figure,
with Student's t (the paper's test) and Welch's p, and the field's statistics as the report
computes them (scipy): each series' IQM with its 95% bootstrap interval, and for each observer
against each baseline the probability of improvement with its interval, Cohen's d and the seeds
a side for 80% power. The P-RN baselines are the headline's seeds 0-2
(results/headline), the RV ones this tree's. Only COMPLETE runs count; a series without one is
shown as missing. It also draws each cell's learning curves, every run's evaluations with its
seed's marker (curves_<task>_<variant>.png here). Run from the repository root:
    python3 results/observers/compare.py > results/observers/comparison.md
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))

from pomdp_rl_experiments import plots  # noqa: E402
from pomdp_rl_experiments.cells import build_cells, read_results  # noqa: E402
from pomdp_rl_experiments.field_stats import (NoSpread, cohens_d, improvement_interval, iqm_interval,  # noqa: E402
                                              seeds_needed, welch_t_test)
from pomdp_rl_experiments.results import (DONE, final_average_return, max_average_return,  # noqa: E402
                                          read_config, read_evaluations, run_state)
from pomdp_rl_experiments.stats import student_t_test  # noqa: E402

SEEDS = (0, 1, 2)
HEADLINE, HERE = ROOT / "results/headline", ROOT / "results/observers"
# (task, variant): [(label, tree, run name prefix)], the observers' series first.
CELLS = {
    ("hopper", "rn"): [("TD3[stack:4]", HERE, "hopper_rn_td3_stack4"), ("TD3[kf]", HERE, "hopper_rn_td3_kf"),
                       ("TD3", HEADLINE, "hopper_rn_td3"), ("MTD3(5)", HEADLINE, "hopper_rn_mtd3_5"),
                       ("PPO", HEADLINE, "hopper_rn_ppo")],
    ("walker2d", "rn"): [("TD3[stack:4]", HERE, "walker2d_rn_td3_stack4"), ("TD3[kf]", HERE, "walker2d_rn_td3_kf"),
                         ("TD3", HEADLINE, "walker2d_rn_td3"), ("MTD3(5)", HEADLINE, "walker2d_rn_mtd3_5"),
                         ("PPO", HEADLINE, "walker2d_rn_ppo")],
    ("hopper", "rv"): [("TD3[fd]", HERE, "hopper_rv_td3_fd"), ("TD3", HERE, "hopper_rv_td3"),
                       ("MTD3(5)", HERE, "hopper_rv_mtd3_5"), ("PPO", HERE, "hopper_rv_ppo")],
}
OBSERVED = ("TD3[stack:4]", "TD3[kf]", "TD3[fd]")


def figures(tree, prefix):
    """{"max": [...], "final": [...]} over the COMPLETE runs of seeds 0-2, and the seeds missing."""
    values, missing = {"max": [], "final": []}, []
    for seed in SEEDS:
        folder = tree / f"{prefix}_s{seed}"
        if not folder.is_dir() or run_state(folder) != DONE:
            missing.append(seed)
            continue
        assert read_config(folder).get("seed") == seed, folder
        evaluations = read_evaluations(folder)
        values["max"].append(max_average_return(evaluations))
        values["final"].append(final_average_return(evaluations))
    return values, missing


def test(a, b):
    if len(a) < 2 or len(b) < 2:
        return "-"
    s = student_t_test(a, b)
    try:
        welch = f"{welch_t_test(a, b).p:.2g}"
    except NoSpread:
        welch = "-"
    return f"t({s.df}) = {s.t:.2f}, p = {s.p:.2g}; Welch p = {welch}"


def curves():
    """Per cell of CELLS, one figure of its series' runs (seeds 0-2), drawn as the report draws them."""
    runs = []
    for tree in (HEADLINE, HERE):
        complete, _, _ = read_results(tree)
        runs += [r for r in complete if r.config.get("seed") in SEEDS]
    cells = build_cells(runs)
    for (task, variant), series in CELLS.items():
        wanted = {(tree, prefix) for _, tree, prefix in series}
        here = [c for c in cells if any((r.folder.parent, r.name.rsplit("_s", 1)[0]) in wanted for r in c.runs)]
        if not any(c.label.startswith("TD3[") for c in here):
            continue
        path = HERE / f"curves_{task}_{variant}.png"
        plots._plot_curves(here, path, f"{task} P-{variant.upper()}, seeds {', '.join(map(str, SEEDS))}",
                           plots.default_smoothing(here))
        print(f"wrote {path.relative_to(ROOT)}", file=sys.stderr)


def main():
    print("# The observers study's comparison, as compare.py computes it from the COMPLETE runs\n")
    print("Student's t is the observer's series minus the other; seeds 0-2 on both sides.")
    for figure in ("max", "final"):
        print(f"\n## By the {'maximum' if figure == 'max' else 'final figure'}\n")
        print("| cell | series | seeds | values | mean | against TD3 | against MTD3(5) | against PPO |")
        print("|---|---|---|---|---:|---|---|---|")
        for (task, variant), series in CELLS.items():
            data = {label: figures(tree, prefix) for label, tree, prefix in series}
            for label, _, _ in series:
                (values, missing) = data[label]
                v = values[figure]
                mean = f"{sum(v) / len(v):.1f}" if v else "-"
                against = ([test(v, data[other][0][figure]) for other in ("TD3", "MTD3(5)", "PPO")]
                           if label in OBSERVED else ["", "", ""])
                seeds = f"{len(v)}" + (f" (missing {', '.join(map(str, missing))})" if missing else "")
                print(f"| {task} P-{variant.upper()} | {label} | {seeds} | {', '.join(f'{x:.1f}' for x in v)} | "
                      f"{mean} | " + " | ".join(against) + " |")


def field_statistics():
    """The report's interval statistics (pomdp_rl_experiments.field_stats) on the same figures."""
    print("\n## The field's statistics\n")
    print("As the report computes them (docs/experiments.md): the IQM of 3 runs is their mean, its 95% "
          "interval a percentile bootstrap over them; P(X > Y), the probability that a run of the observer's "
          "series beats a run of the baseline (the Mann-Whitney U over n m), with its 95% bootstrap interval; "
          "Cohen's d over the pooled standard deviation; the seeds a side with which Student's test at 0.05 "
          "would find that d four times in five.")
    for figure in ("max", "final"):
        name = "maximum" if figure == "max" else "final figure"
        print(f"\n### The IQM of the {name}\n")
        print("| cell | series | IQM | 95% interval |\n|---|---|---:|---|")
        for (task, variant), series in CELLS.items():
            for label, tree, prefix in series:
                v = figures(tree, prefix)[0][figure]
                ci = iqm_interval(v)
                print(f"| {task} P-{variant.upper()} | {label} | {ci.value:.1f} | [{ci.low:.1f}, {ci.high:.1f}] |")
        print(f"\n### Each observer against each baseline, by the {name}\n")
        print("| cell | observer | against | P(X > Y) [95% interval] | Cohen's d | seeds a side for 80% power |")
        print("|---|---|---|---|---:|---:|")
        for (task, variant), series in CELLS.items():
            data = {label: figures(tree, prefix)[0][figure] for label, tree, prefix in series}
            for label in (x for x in data if x in OBSERVED):
                for other in ("TD3", "MTD3(5)", "PPO"):
                    ci = improvement_interval(data[label], data[other])
                    d = cohens_d(data[label], data[other])
                    print(f"| {task} P-{variant.upper()} | {label} | {other} | {ci.value:.2f} "
                          f"[{ci.low:.2f}, {ci.high:.2f}] | {d:.2f} | {seeds_needed(d)} |")


if __name__ == "__main__":
    main()
    field_statistics()
    curves()

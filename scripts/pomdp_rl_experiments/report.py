"""report: the paper's tables and figures, made from a results tree of train runs."""

import argparse
import csv
import math
import statistics
import sys
from pathlib import Path

from . import baselines, plots
from .cells import PPO_STATISTICS, build_cells, is_pomdp, label_rank, read_results
from .errors import BAD_INPUT_EXIT_CODE, BadInput
from .cell_claims import cell_claims, claims_table
from .claims import write_verdicts
from .experiment import load_experiment
from .field_section import (CLAIM_CSV_COLUMNS, cell_iqm, claim_csv_fields, claim_statistics,
                            claims_statistics_table, iqm_table, number, profile_panels, write_profiles_csv)
from .field_stats import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, POWER
from .provenance import builds_section, cell_builds
from .stats import MIN_INTERVAL_VALUES
from .hypotheses import summaries, verdicts
from .paper_table import PAPER_TABLE, load_paper_table
from .results import FINAL_EVALUATIONS, steps_per_second
from .return_table import build_table, latex, markdown
from .registry import find_train, registry, use

DESCRIPTION = """\
Reads every run folder under RESULTS (a config.yaml; runs without COMPLETE, and complete runs
whose progress.csv cannot be read or holds no evaluation, are listed and left out) and writes to
--out: report.md with the table of maximum average returns in the layout of the paper's Table 3
(Markdown, and LaTeX in table_max_avg_return.tex), the proportion summaries and the hypotheses,
learning curves (curves/), bar charts (bars/) and performance profiles (profiles/) as PNG,
cells.csv and claims.csv. Beside the paper's Student t-tests, the field's statistics: each
cell's interquartile mean with a bootstrap interval, and per claim Welch's t-test, the
probability of improvement and the seeds a side a study would need. The builds of the runs
(their provenance.yaml) are listed, and cells whose runs mix builds are marked.
Each figure of ours has the paper's beside it where the paper has one. The seeds of one cell
must share every option but the seed; a results tree where they do not is refused (exit 2).

PPO is scored by --ppo-statistic: eval (default), its deterministic evaluations as every
algorithm; or train, the authors' code's figure, the mean return of its stochastic training
episodes in each 4000-step epoch. The table of the other statistic and the claims under both are
written too. Each cell gets the return of a random policy on its task (the rollout tool), whether
it learned, and each POMDP the robustness ratio (R_MDP - R_POMDP) / R_MDP of each algorithm.
Beside the maximum, each cell's final figure (the mean of each run's last 5 evaluations), which
one lucky early evaluation cannot lift, has a table of its own and its own claims.
"""


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="report", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="results tree (e.g. runs/paper), searched for run folders")
    parser.add_argument("--out", help="report folder (default: RESULTS/report)")
    parser.add_argument("--smoothing", type=float, metavar="STEPS",
                        help="width (sigma) of the learning curves' Gaussian smoothing in environment steps, the "
                             "same for every algorithm; 0: none (default: the paper's 20 of 625 evaluations, 3.2%% "
                             "of the longest run)")
    parser.add_argument("--ppo-statistic", choices=sorted(PPO_STATISTICS), default="eval",
                        help="how PPO runs are scored in the main table: eval (default, the paper's protocol) "
                             "or train (the authors' code: mean training return per 4000-step epoch)")
    parser.add_argument("--rollout", help="the rollout tool, for the random policy's returns "
                                          "(default: the package's own)")
    parser.add_argument("--train", help="the train tool whose registries name the tasks and algorithms "
                                        "(default: the package's own)")
    parser.add_argument("--claims", metavar="EXPERIMENT", action="append", default=[],
                        help="an experiment file whose declared claims (claims:) get their verdicts, written to "
                             "OUT/verdicts.md, a section per file (repeatable; docs/experiments.md, \"Claims and "
                             "verdicts\")")
    parser.add_argument("--paper-table", default=str(PAPER_TABLE),
                        help="the paper's table of returns (default: data/paper_table3_max_avg_return.csv)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_arguments(sys.argv[1:] if argv is None else argv)
    try:
        use(find_train(args.train))
        experiments = [load_experiment(path) for path in args.claims]  # checked before anything is written
        for path, experiment in zip(args.claims, experiments):
            if experiment.claims is None:
                raise BadInput(f"claims: {path} declares no claims (claims: in the experiment file)")
        out = Path(args.out) if args.out else Path(args.results) / "report"
        code = write_report(Path(args.results), out, args.smoothing, args.paper_table, args.ppo_statistic,
                            args.rollout)
        if experiments:
            found = write_verdicts(experiments, Path(args.results), out / "verdicts.md")
            print(f"report: verdicts of {len(found)} claims in {out / 'verdicts.md'}")
        return code
    except BadInput as e:
        print(f"error: {e}", file=sys.stderr)
        return BAD_INPUT_EXIT_CODE


def write_report(results, out, sigma, paper_table_path, ppo_statistic="eval", rollout=None):
    if not results.is_dir():
        raise BadInput(f"results: {results} is not a folder")
    runs, incomplete, unreadable = read_results(results, exclude=[out])
    for _, why in unreadable:
        print(f"note: left out, unreadable: {why}", file=sys.stderr)
    if not runs:
        raise BadInput(f"results: no complete run under {results}"
                       + (f" ({len(incomplete)} without COMPLETE)" if incomplete else "")
                       + (f" ({len(unreadable)} unreadable: {'; '.join(why for _, why in unreadable)})"
                          if unreadable else ""))
    cells = build_cells(runs, ppo_statistic)
    for c in cells:
        c.values  # scores every run now: a statistic a run cannot give stops here, before any file
    other_statistic = next(s for s in PPO_STATISTICS if s != ppo_statistic)
    try:
        other_cells = build_cells(runs, other_statistic)
        for c in other_cells:
            c.values
        other_problem = None
    except BadInput as e:
        other_cells, other_problem = None, str(e)
    final_cells = build_cells(runs, ppo_statistic, figure="final")
    # A task given as a file is measured on a run's copy of it (config.yaml's task_file, in the folder).
    sources = {}
    for c in cells:
        for r in c.runs:
            task_file = r.config.get("task_file")
            sources.setdefault(c.task, str(r.folder / task_file) if task_file else c.task)
    random = baselines.trivial_returns(sources, baselines.find_rollout(rollout))
    paper = load_paper_table(paper_table_path)
    out.mkdir(parents=True, exist_ok=True)
    print(f"report: {len(runs)} complete runs in {len(cells)} cells from {results}", flush=True)

    columns, blocks = build_table(cells, paper)
    table_md = markdown(columns, blocks)
    (out / "table_max_avg_return.md").write_text(table_md)
    (out / "table_max_avg_return.tex").write_text(
        latex(columns, blocks, f"Maximum average return ({budget(cells)}; {PPO_STATISTICS[ppo_statistic]}); "
                               "the paper's in parentheses"))
    other_md = None
    if other_cells is not None:
        other_md = markdown(*build_table(other_cells, paper))
        (out / f"table_max_avg_return_ppo_{other_statistic}.md").write_text(other_md)
    final = {(c.task, c.variant, c.label): c for c in final_cells}
    iqms = {(e.cell.task, e.cell.variant, e.cell.label): e for e in map(cell_iqm, final_cells)}
    write_cells_csv(cells, paper, out / "cells.csv", random, final, iqms)

    sections = summaries(cells, paper)
    verdict_list = verdicts(sections)
    scorings = [(ppo_statistic, cells), (other_statistic, other_cells), ("final", final_cells)]
    claims = claims_by_task(scorings, paper)
    pairs = [(name, cell_claims(group, paper)) for name, group in scorings if group is not None]
    field = {name: [claim_statistics(c) for c in found] for name, found in pairs}
    write_claims_csv(pairs, field, out / "claims.csv")
    if sigma is None:
        sigma = plots.default_smoothing(cells)
    figures = {"bars": [], "curves": plots.learning_curves(cells, out / "curves", sigma),
               "profiles": write_profiles(cells, final_cells, out / "profiles")}
    (out / "bars").mkdir(exist_ok=True)
    for path in (plots.average_return_bars(cells, out / "bars" / "average_return_over_tasks.png"),
                 plots.multistep_bars(cells, out / "bars" / "multistep_over_pomdps.png")):
        if path:
            figures["bars"].append(path)

    text = report_text(results, out, cells, (incomplete, unreadable), table_md, sections, verdict_list, figures,
                       sigma, ppo_statistic, (other_statistic, other_md, other_problem, other_cells, paper), random,
                       claims, final_cells, pairs)
    text += "\n".join(field_statistics_section(out, ppo_statistic, iqms, field, figures["profiles"]))
    text += "\n".join(builds_section(runs, cells))
    (out / "report.md").write_text(text)
    print(f"report: wrote {out / 'report.md'}, {len(figures['curves'])} learning curves, "
          f"{len(figures['bars'])} bar charts, {len(figures['profiles'])} performance profiles", flush=True)
    return 0


def write_profiles(cells, final_cells, folder):
    """profiles/<task>_<variant>.png (by the maximum and by the final figure) and
    profiles/performance_profiles.csv; returns the figures written."""
    folder.mkdir(parents=True, exist_ok=True)
    panels = profile_panels(cells, final_cells)
    write_profiles_csv(panels, folder / "performance_profiles.csv")
    written = []
    for (task, variant), by_figure in panels.items():
        titles = {"maximum": "by the maximum (each run's best evaluation)",
                  "final": f"by the final figure (mean of each run's last {FINAL_EVALUATIONS} evaluations)"}
        path = folder / f"{task}_{plots.file_part(variant)}.png"
        written.append(plots.performance_profiles([(titles[f], lines) for f, lines in by_figure], path,
                                                  f"{registry().task_title(task)} {variant}: performance profiles"))
    return written


def budget(cells):
    """What the runs used: steps, seeds per cell, evaluation; several values where cells differ."""
    def values(option):
        found = sorted({r.config.get(option) for c in cells for r in c.runs}, key=str)
        return " or ".join(str(v) for v in found)
    seeds_per_cell = sorted({len(c.runs) for c in cells})
    seeds = sorted({s for c in cells for s in c.seeds}, key=str)
    per_cell = "-".join(str(n) for n in (seeds_per_cell[0], seeds_per_cell[-1])) \
        if len(seeds_per_cell) > 1 else str(seeds_per_cell[0])
    return (f"{values('steps')} steps per run, {per_cell} seed(s) per cell (seeds {', '.join(map(str, seeds))}), "
            f"evaluation every {values('eval_every')} steps over {values('eval_episodes')} episodes")


def write_cells_csv(cells, paper, path, random, final, iqms):
    """cells.csv; final: the cells under the final figure, iqms their CellIqm, both by (task,
    variant, label). A figure that is not there (the std of one run) is an empty field."""
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["task", "variant", "label", "seeds", "mean", "std", "values", "paper", "steps", "runs",
                         "random", "zero_action", "learned", "final", "learned_final", "iqm_final",
                         "iqm_final_low", "iqm_final_high", "iqm_final_note", "builds", "build_mark"])
        for c in cells:
            key = (c.task, c.variant, c.label)
            values, final_mean, iqm, builds = c.values, final[key].mean, iqms[key], cell_builds(c)
            finite = [v for v in values if math.isfinite(v)]
            std = statistics.stdev(finite) if len(finite) > 1 else None
            writer.writerow([c.task, c.variant, c.label, " ".join(map(str, c.seeds)), number(c.mean),
                             number(std), " ".join(number(v) for v in values),
                             paper.get((c.task, c.variant, c.label), ""),
                             c.runs[0].config.get("steps"), " ".join(r.name for r in c.runs),
                             f"{random[c.task]['random']:.3f}", f"{random[c.task]['zero']:.3f}",
                             "yes" if baselines.learned(c.mean, random[c.task]) else "no", number(final_mean),
                             "yes" if baselines.learned(final_mean, random[c.task]) else "no", number(iqm.value),
                             number(iqm.interval.low) if iqm.interval else "",
                             number(iqm.interval.high) if iqm.interval else "", iqm.note, builds.text(),
                             builds.mark])


def final_return_section(main, final_cells, random):
    """The table of final average returns, and the cells that learned by their maximum only."""
    final = [c for c in final_cells if c.main]
    index = {(c.task, c.variant, c.label): c for c in final}
    flattered = []
    for c in main:
        end = index[(c.task, c.variant, c.label)].mean
        if baselines.learned(c.mean, random[c.task]) and not baselines.learned(end, random[c.task]):
            flattered.append(f"{c.task} {c.variant} {c.label} ({c.mean:.1f}, final {end:.1f})")
    return ["## Final average return", "",
            f"Each cell: the mean over seeds of the mean of the run's last {FINAL_EVALUATIONS} evaluations (every "
            "algorithm, PPO included, by its deterministic evaluations; cells.csv, final). The maximum of the "
            "main table is the paper's statistic, but a single evaluation can make it, such as one early policy "
            "that stood still for a whole episode; this figure is where the run ended. The t-test rows as in "
            "the main table, on these figures; no paper figure, since the paper gives only its maximum. Bold: the "
            "row's best, or a test with p < 0.05.", "",
            markdown(*build_table(final, {}, value_row="Final")),
            f"Learned by the maximum but not by the final figure ({len(flattered)}): {', '.join(flattered) or '–'}.",
            ""]


def speed_section(cells):
    """Whole-run environment steps per second of each algorithm over its runs, from their own
    progress.csv (results.steps_per_second)."""
    by_algorithm = {}
    for c in cells:
        by_algorithm.setdefault(c.algorithm, []).extend(steps_per_second(r.folder) for r in c.runs)
    lines = ["## Training speed", "",
             "Whole-run environment steps per second of each algorithm: each run's last evaluation step over "
             "its wall time then (progress.csv, wall_time_s, carried on over resumes), training and evaluation "
             "episodes included; the mean, slowest and fastest of its runs. Measured wherever the runs were "
             "trained, with whatever ran beside them.", "",
             "| algorithm | runs | steps/s, mean | slowest | fastest | hours per 100k steps, mean |",
             "|---|---:|---:|---:|---:|---:|"]
    for algorithm in sorted(by_algorithm, key=label_rank):
        speeds = [v for v in by_algorithm[algorithm] if math.isfinite(v)]
        if not speeds:
            continue
        mean = statistics.fmean(speeds)
        lines.append(f"| {algorithm} | {len(speeds)} | {mean:.1f} | {min(speeds):.1f} | {max(speeds):.1f} | "
                     f"{100000 / mean / 3600:.2f} |")
    return lines + [""]


def robustness_ratios(cells):
    """{(task, label): {POMDP row: (R_MDP - R_POMDP) / R_MDP}} of the table's cells; 0 means as good
    as on the MDP, 1 nothing left of it, below 0 better than on the MDP. None where R_MDP is not
    positive: a share of a return that is zero or a loss means nothing (-130 on the MDP and 1150
    on a POMDP would read as 9.9, "lost almost ten times its return")."""
    main = [c for c in cells if c.main]
    mdp = {(c.task, c.label): c.mean for c in main if not is_pomdp(c.variant)}
    ratios = {}
    for c in main:
        base = mdp.get((c.task, c.label))
        if is_pomdp(c.variant) and base is not None:
            ratios.setdefault((c.task, c.label), {})[c.variant] = (base - c.mean) / base if base > 0 else None
    return ratios


def _ratio_text(row, variant):
    if variant not in row:
        return "–"
    return "n/a" if row[variant] is None else f"{row[variant]:.2f}"


def claims_by_task(scorings, paper):
    """[(task, scoring, [Verdict of H1, H2(1)])] per task and per scoring of the cells: scorings
    is [(name, cells)], the maximum under each PPO statistic and the final figure; cells None
    where a scoring is not available."""
    claims = []
    for task in dict.fromkeys(c.task for c in scorings[0][1]):
        for name, group in scorings:
            if group is None:
                continue
            here = [c for c in group if c.task == task]
            claims.append((task, name, [v for v in verdicts(summaries(here, paper)) if v.hypothesis in ("H1", "H2(1)")]))
    return claims


def write_claims_csv(pairs, field, path):
    """claims.csv: every claim between two cells under every figure, with the paper's test and,
    after it, the field's statistics (field: {figure: [ClaimStatistics]} in the order of pairs)."""
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["figure", "task", "kind", "claim", "better_mean", "worse_mean", "t", "df", "p", "verdict",
                         "paper_better", "paper_worse"] + CLAIM_CSV_COLUMNS)
        for figure, claims in pairs:
            for c, s in zip(claims, field[figure]):
                test = c.test
                writer.writerow([figure, c.task, c.kind, c.claim, number(c.better.mean), number(c.worse.mean),
                                 number(test.t, 4) if test.defined else "", test.df,
                                 f"{test.p:.4g}" if test.defined else "", c.verdict,
                                 "" if c.paper_better is None else c.paper_better,
                                 "" if c.paper_worse is None else c.paper_worse] + claim_csv_fields(s))


def one_condition_note(sections, verdict_list):
    """What a tree with one condition per comparison (one task and variant, as a small study has)
    can decide: each count is a single comparison of two means, and no t-test over conditions."""
    totals = {c.total for comparisons in sections.values() for c in comparisons}
    if not totals or max(totals) > 1:
        return []
    decided = [v.hypothesis for v in verdict_list if v.supported is not None]
    undecided = [v.hypothesis for v in verdict_list if v.supported is None]
    text = ("One condition per comparison: every count is 1/1 or 0/1, one run's figure against another's, and "
            "no t-test over conditions can be made (it needs two conditions a side). ")
    text += (f"Decided here, each by those single comparisons: {', '.join(decided)}. " if decided else "")
    text += (f"Not decidable on these runs: {', '.join(undecided)} (the runs some of its comparisons need are missing; see its evidence)."
             if undecided else "Every part has its runs.")
    return ["", text + " What one cell cannot tell: whether the verdict holds on other tasks and "
            "variants (the paper's rule is a majority of its 16 POMDPs)."]


def report_text(results, out, cells, left_out, table_md, sections, verdict_list, figures, sigma,
                ppo_statistic, other, random, claims, final_cells, pairs):
    other_statistic, other_md, other_problem, other_cells, paper = other
    incomplete, unreadable = left_out
    lines = [f"# Results of {results}", "",
             f"Budget: {budget(cells)}; {sum(len(c.runs) for c in cells)} complete runs in {len(cells)} cells. "
             "The paper's figures (in parentheses and in the paper columns) are its maxima, from 2.5M steps and "
             "3 seeds: a budget other than ours, whatever the statistic a table of ours gives.", ""]
    if incomplete:
        lines += [f"Left out, without COMPLETE ({len(incomplete)}): {', '.join(incomplete)}.", ""]
    if unreadable:
        lines += [f"Left out, unreadable ({len(unreadable)}): " + "; ".join(why for _, why in unreadable) + ".", ""]
    mixed = [f"{c.task} {c.variant} {c.label}" for c in cells if cell_builds(c).mixed]
    if mixed:
        lines += [f"**Warning:** cells whose runs mix builds ({len(mixed)}): {', '.join(mixed)} (see Builds).", ""]
    lines += ["## Maximum average return", "",
              "Each cell: the mean over seeds of the maximum over evaluations of the average return of the "
              "evaluation episodes (progress.csv, eval_return_mean); the paper's figure in parentheses. "
              "t-tests: two-sided two-sample Student t-tests over seeds, t(df); p (df = n1 + n2 - 2, the "
              "paper's t(4) for 3 against 3 seeds). PPO vs: PPO against the column; Orig vs: the vanilla "
              "algorithm (TD3, SAC, PPO) against the column's variant of it; MDP vs: the column's algorithm "
              "on the MDP against this POMDP. Bold: the row's best return, or a test with p < 0.05. ✓/✗: "
              "better/worse than PPO; ★: better on this POMDP than on the MDP. LaTeX: "
              "table_max_avg_return.tex; every cell, with its seeds' values: cells.csv.", "",
              f"Statistic: {PPO_STATISTICS[ppo_statistic]} (--ppo-statistic {ppo_statistic}); every other "
              "algorithm by its deterministic evaluations.", "", table_md]
    lines += [f"### The same table with {PPO_STATISTICS[other_statistic]}", ""]
    if other_md is not None:
        lines += [f"(--ppo-statistic {other_statistic}; table_max_avg_return_ppo_{other_statistic}.md)", "",
                  other_md]
    else:
        lines += [f"Not available for these runs: {other_problem}", ""]

    if any(found for _, found in pairs):
        lines += ["## The paper's claims, cell against cell", "",
                  "Each claim between two cells of a task, tested between their seeds (two-sided Student t-test, "
                  "df = n1 + n2 - 2: the paper's t(4) for 3 seeds against 3). Supported: the claimed order with "
                  "p < 0.05; not significant: the claimed order with p >= 0.05; reversed: the other cell ahead; "
                  "(no test): one seed a side, the order only. "
                  "Paper: its two figures (2.5M steps) and whether they are in the claimed order. Every row is in "
                  "claims.csv too.", ""]
        for name, found in pairs:
            title = (f"the final figure (the mean of each run's last {FINAL_EVALUATIONS} evaluations)"
                     if name == "final" else f"the maximum, {PPO_STATISTICS[name]}")
            lines += [f"### By {title}", "", claims_table(found)]
    lines += ["## Trivial policies and learning", "",
              "Random: the mean return of 20 episodes of a uniformly random policy on the task; zero: of the zero "
              "action (do nothing); rollout tool, seed 0. Neither looks at what it observes, so each is the task's "
              "whatever the variant. Learned: the cell's figure is above the better of the two (the floor) by at "
              "least max(|floor|, 100), so at least twice a positive floor (on Ant doing nothing earns about 1000, "
              "the healthy reward of 1000 steps).", "",
              "| task | random | zero action | learned above | cells learned | cells that did not learn |",
              "|---|---:|---:|---:|---:|---|"]
    main = [c for c in cells if c.main]
    for task in dict.fromkeys(c.task for c in main):
        here = [c for c in main if c.task == task]
        failed = [f"{c.variant} {c.label} ({c.mean:.1f})" for c in here if not baselines.learned(c.mean, random[task])]
        lines.append(f"| {task} | {random[task]['random']:.1f} | {random[task]['zero']:.1f} | "
                     f"{baselines.learned_threshold(random[task]):.1f} | {len(here) - len(failed)}/{len(here)} | "
                     f"{', '.join(failed) or '–'} |")
    lines.append("")
    lines += final_return_section(main, final_cells, random)

    ratios = robustness_ratios(cells)
    if ratios:
        pomdps = sorted({v for r in ratios.values() for v in r})
        lines += ["## Robustness ratio", "",
                  "(R_MDP - R_POMDP) / R_MDP of each algorithm on each task, with the figures of the main table: "
                  "0 keeps all of the MDP's return, 1 loses it all, below 0 does better than on the MDP; n/a where "
                  "R_MDP is not positive, since the ratio is then no share of anything.", "",
                  "| task | algorithm | " + " | ".join(pomdps) + " |", "|---|---|" + "---:|" * len(pomdps)]
        for (task, label), row in ratios.items():
            lines.append(f"| {task} | {label} | " + " | ".join(_ratio_text(row, v) for v in pomdps)
                         + " |")
        lines.append("")

    if claims:
        lines += ["## The paper's claims per task, at this budget", "",
                  "H1 and H2(1) with the rules of the Hypotheses section, on one task's cells at a time: by the "
                  "maximum of the main table under each PPO statistic (eval, train; H2(1) does not involve PPO, so "
                  "it reads the same under both), and by the final figure (final: the mean of each run's last "
                  f"{FINAL_EVALUATIONS} evaluations, every algorithm by its evaluations).", "",
                  "| task | figure | H1 (inversion) | H2(1) (multi-step gain) | evidence |", "|---|---|---|---|---|"]
        for task, statistic, found in claims:
            by = {v.hypothesis: v for v in found}
            lines.append(f"| {task} | {statistic} | {by['H1'].text} | {by['H2(1)'].text} | "
                         f"{by['H1'].evidence}; {by['H2(1)'].evidence} |")
        lines.append("")

    lines += ["## Proportion summaries", "",
              "A < B: on how many of the conditions B's mean is above A's, and the two-sided Student t-test "
              "of A's means against B's over those conditions. Paper: its count on the same conditions, "
              "from its table of returns, or the figure of its own summary table.", ""]
    for title, comparisons in sections.items():
        lines += [f"### {title}", "", "| comparison | on | ours | t-test over conditions | paper |",
                  "|---|---|---|---|---|"]
        for c in comparisons:
            lines.append(f"| {c.title} | {c.on} | {c.ratio} | {c.test.text()} | {c.paper or '–'} |")
        lines.append("")

    lines += ["## Hypotheses", "", "| hypothesis | claim | ours | paper | evidence |", "|---|---|---|---|---|"]
    for v in verdict_list:
        lines.append(f"| {v.hypothesis} | {v.claim} | {v.text} | {v.paper} | {v.evidence} |")
    lines += one_condition_note(sections, verdict_list)
    if other_cells is not None:
        h1 = next(v for v in verdicts(summaries(other_cells, paper)) if v.hypothesis == "H1")
        lines += ["", f"With {PPO_STATISTICS[other_statistic]}: H1 {h1.text} ({h1.evidence})."]
    by_final = {v.hypothesis: v for v in verdicts(summaries(final_cells, paper))}
    lines += ["", f"By the final figure (the mean of each run's last {FINAL_EVALUATIONS} evaluations): "
              f"H1 {by_final['H1'].text} ({by_final['H1'].evidence}); H2(1) {by_final['H2(1)'].text} "
              f"({by_final['H2(1)'].evidence})."]
    lines += ["", "Rules: docs/experiments.md (Report).", ""]

    lines += speed_section(cells)
    lines += ["## Average return", ""]
    for path in figures["bars"]:
        lines += [f"![{path.stem}]({path.relative_to(out)})", ""]
    lines += [f"Error bars: 95% confidence intervals over the tasks (or POMDPs), drawn only where a bar has at "
              f"least {MIN_INTERVAL_VALUES} of them: from two, the t interval's t(1) quantile is 12.7 standard "
              "errors a side and says nothing, so such a panel has no error bars and says why. Brackets: "
              "two-sided Student t-tests, ns p > 0.05, * p <= 0.05, ** <= 0.01, *** <= 0.001, **** <= 0.0001.",
              ""]
    lines += ["## Learning curves", "",
              "Points: each run's evaluations (the average evaluation return), each seed with its own marker "
              "(the legend says which) on a thin line of its own, in its cell's colour (no two cells of a figure "
              "share one). Thick line: their mean over seeds, "
              f"smoothed by a 1-D Gaussian of sigma {plots.smoothing_text(sigma)} for every algorithm (the paper's "
              "20 of 625 evaluations is 3.2% of its budget); band: ±½ standard deviation over seeds, where a "
              "cell has more than one.", ""]
    for path in figures["curves"]:
        lines += [f"![{path.stem}]({path.relative_to(out)})", ""]
    return "\n".join(lines) + "\n"


def field_statistics_section(out, ppo_statistic, iqms, field, profiles):
    """report.md's section of the field's statistics: the IQM of each cell's final figure, the
    claims with Welch's test, the probability of improvement and the seeds needed, by the maximum
    and by the final figure, and the performance profiles."""
    lines = ["## The field's statistics", "",
             "Beside the paper's Student t-tests, the statistics the field has recommended since (Agarwal et al., "
             "\"Deep RL at the edge of the statistical precipice\", NeurIPS 2021, and its library rliable; Colas "
             "et al., \"How many random seeds?\", 2018), each from scipy. A 95% interval needs at least "
             f"{MIN_INTERVAL_VALUES} runs a side; where a cell has fewer, its place says \"not computed\" and why. "
             f"Bootstrap intervals: percentile, {BOOTSTRAP_RESAMPLES} resamples (scipy.stats.bootstrap, "
             f"random_state {BOOTSTRAP_SEED}, so the same tree gives the same report). The bootstrap knows only "
             "the runs there are: with 3 seeds an interval is as wide as what 3 seeds show, and where every run "
             "of one cell is above every run of the other each resample says so too.", "",
             "### Interquartile mean of the final figure", "",
             f"Each cell: the IQM (scipy.stats.trim_mean(x, 0.25), the mean of the middle half of the runs' final "
             f"figures, the mean of each run's last {FINAL_EVALUATIONS} evaluations; with fewer than 4 runs nothing "
             "is trimmed and it is the mean) with its 95% stratified bootstrap interval: with one task a cell, "
             "the bootstrap over the cell's runs. cells.csv: iqm_final, iqm_final_low, iqm_final_high.", "",
             iqm_table(iqms.values()),
             "### The claims, by the field's statistics", "",
             "X: the cell claimed ahead, Y: the other. Student: the paper's test (as above). Welch: "
             "scipy.stats.ttest_ind(equal_var=False), unequal variances, fractional df. P(X > Y): the "
             "probability of improvement, that a run of X beats a run of Y (the Mann-Whitney U over n m, a tie "
             "counting half; 0.5 no difference, 1 every run of X above every run of Y), with its 95% bootstrap "
             "interval, each side's runs resampled on their own. Cohen's d: the difference of the means over the "
             f"pooled standard deviation. Seeds a side for {POWER:.0%} power: the fewest seeds a side with which "
             "a two-sided Student t-test at alpha 0.05 finds an effect of that d four times in five (the "
             "noncentral t, scipy.special.nctdtr); where the runs reverse the claim (d < 0), the seeds to find "
             "that reversal. d from 3 seeds is itself uncertain, and a large observed d from few seeds tends to "
             "overstate the true one, so read it as an order of magnitude. "
             "claims.csv: welch_t, welch_df, welch_p, p_improvement(_low, _high), cohens_d, seeds_80_power.", ""]
    titles = {ppo_statistic: f"By the maximum, {PPO_STATISTICS[ppo_statistic]}",
              "final": f"By the final figure (the mean of each run's last {FINAL_EVALUATIONS} evaluations)"}
    for name, title in titles.items():
        if name in field:
            lines += [f"#### {title}", "", claims_statistics_table(field[name])]
    lines += ["### Performance profiles", "",
              "Per task and variant, the fraction of each algorithm's runs whose figure is above each threshold "
              "(rliable's performance profile, on one task's returns): by the maximum and by the final figure. A "
              "line further right is better at every threshold; lines that cross say the order depends on the "
              "threshold. profiles/performance_profiles.csv: the fractions at every run's figure, where the "
              "profile steps.", ""]
    for path in profiles:
        lines += [f"![{path.stem}]({path.relative_to(out)})", ""]
    return lines + [""]

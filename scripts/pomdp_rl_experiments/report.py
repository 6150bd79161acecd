"""report: the paper's tables and figures, made from a results tree of train runs."""

import argparse
import csv
import math
import statistics
import sys
from pathlib import Path

from . import plots
from .cells import build_cells, read_results
from .errors import BAD_INPUT_EXIT_CODE, BadInput
from .hypotheses import summaries, verdicts
from .paper_table import PAPER_TABLE, load_paper_table
from .return_table import build_table, latex, markdown

DESCRIPTION = """\
Reads every run folder under RESULTS (a config.yaml; runs without COMPLETE are listed and left
out) and writes to --out: report.md with the table of maximum average returns in the layout of
the paper's Table 3 (Markdown, and LaTeX in table_max_avg_return.tex), the proportion summaries
and the hypotheses, learning curves (curves/) and bar charts (bars/) as PNG, and cells.csv.
Each figure of ours has the paper's beside it where the paper has one. The seeds of one cell
must share every option but the seed; a results tree where they do not is refused (exit 2).
"""


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="report", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="results tree (e.g. runs/paper), searched for run folders")
    parser.add_argument("--out", help="report folder (default: RESULTS/report)")
    parser.add_argument("--sigma", type=float, default=20.0,
                        help="Gaussian smoothing of the learning curves, in evaluations (default 20, the paper's)")
    parser.add_argument("--paper-table", default=str(PAPER_TABLE),
                        help="the paper's table of returns (default: data/paper_table3_max_avg_return.csv)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_arguments(sys.argv[1:] if argv is None else argv)
    try:
        return write_report(Path(args.results), Path(args.out) if args.out else Path(args.results) / "report",
                            args.sigma, args.paper_table)
    except BadInput as e:
        print(f"error: {e}", file=sys.stderr)
        return BAD_INPUT_EXIT_CODE


def write_report(results, out, sigma, paper_table_path):
    if not results.is_dir():
        raise BadInput(f"results: {results} is not a folder")
    runs, incomplete = read_results(results, exclude=[out])
    if not runs:
        raise BadInput(f"results: no complete run under {results}"
                       + (f" ({len(incomplete)} without COMPLETE)" if incomplete else ""))
    cells = build_cells(runs)
    paper = load_paper_table(paper_table_path)
    out.mkdir(parents=True, exist_ok=True)
    print(f"report: {len(runs)} complete runs in {len(cells)} cells from {results}", flush=True)

    columns, blocks = build_table(cells, paper)
    table_md = markdown(columns, blocks)
    (out / "table_max_avg_return.md").write_text(table_md)
    (out / "table_max_avg_return.tex").write_text(
        latex(columns, blocks, f"Maximum average return ({budget(cells)}); the paper's in parentheses"))
    write_cells_csv(cells, paper, out / "cells.csv")

    sections = summaries(cells, paper)
    verdict_list = verdicts(sections)
    figures = {"bars": [], "curves": plots.learning_curves(cells, out / "curves", sigma)}
    (out / "bars").mkdir(exist_ok=True)
    for path in (plots.average_return_bars(cells, out / "bars" / "average_return_over_tasks.png"),
                 plots.multistep_bars(cells, out / "bars" / "multistep_over_pomdps.png")):
        if path:
            figures["bars"].append(path)

    text = report_text(results, out, cells, incomplete, table_md, sections, verdict_list, figures, sigma)
    (out / "report.md").write_text(text)
    print(f"report: wrote {out / 'report.md'}, {len(figures['curves'])} learning curves, "
          f"{len(figures['bars'])} bar charts", flush=True)
    return 0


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


def write_cells_csv(cells, paper, path):
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["task", "variant", "label", "seeds", "mean", "std", "values", "paper", "steps", "runs"])
        for c in cells:
            values = c.values
            std = statistics.stdev(values) if len(values) > 1 else math.nan
            writer.writerow([c.task, c.variant, c.label, " ".join(map(str, c.seeds)), f"{c.mean:.3f}",
                             f"{std:.3f}", " ".join(f"{v:.3f}" for v in values),
                             paper.get((c.task, c.variant, c.label), ""),
                             c.runs[0].config.get("steps"), " ".join(r.name for r in c.runs)])


def report_text(results, out, cells, incomplete, table_md, sections, verdict_list, figures, sigma):
    lines = [f"# Results of {results}", "",
             f"Budget: {budget(cells)}; {sum(len(c.runs) for c in cells)} complete runs in {len(cells)} cells. "
             "The paper's figures (in parentheses and in the paper columns) are from 2.5M steps and 3 seeds, "
             "so at a smaller budget ours are expected lower.", ""]
    if incomplete:
        lines += [f"Left out, without COMPLETE ({len(incomplete)}): {', '.join(incomplete)}.", ""]
    lines += ["## Maximum average return", "",
              "Each cell: the mean over seeds of the maximum over evaluations of the average return of the "
              "evaluation episodes (progress.csv, eval_return_mean); the paper's figure in parentheses. "
              "t-tests: two-sided two-sample Student t-tests over seeds, t(df); p (df = n1 + n2 - 2, the "
              "paper's t(4) for 3 against 3 seeds). PPO vs: PPO against the column; Orig vs: the vanilla "
              "algorithm (TD3, SAC, PPO) against the column's variant of it; MDP vs: the column's algorithm "
              "on the MDP against this POMDP. Bold: the row's best return, or a test with p < 0.05. ✓/✗: "
              "better/worse than PPO; ★: better on this POMDP than on the MDP. LaTeX: "
              "table_max_avg_return.tex; every cell, with its seeds' values: cells.csv.", "", table_md]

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
    lines += ["", "Rules: docs/experiments.md (Report).", ""]

    lines += ["## Average return", ""]
    for path in figures["bars"]:
        lines += [f"![{path.stem}]({path.relative_to(out)})", ""]
    lines += ["Error bars: 95% confidence intervals over the tasks (or POMDPs); brackets: two-sided Student "
              "t-tests, ns p > 0.05, * p <= 0.05, ** <= 0.01, *** <= 0.001, **** <= 0.0001.", ""]
    lines += ["## Learning curves", "",
              f"Mean over seeds of the average evaluation return, smoothed by a 1-D Gaussian of sigma {sigma:g} "
              "evaluations; the band is ±½ standard deviation.", ""]
    for path in figures["curves"]:
        lines += [f"![{path.stem}]({path.relative_to(out)})", ""]
    return "\n".join(lines)

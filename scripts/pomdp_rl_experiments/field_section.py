"""The report's statistics of the field beside the paper's (field_stats): each cell's IQM of the
final figure with its interval, and for each claim between two cells Welch's t-test, the
probability of improvement with its interval, Cohen's d and the seeds a side for 80% power.
Where a statistic cannot be computed (too few runs, no spread) its place says "not computed" and
why, naming the cell; never a number from nothing."""

import csv
import math
from dataclasses import dataclass

from .field_stats import (MAX_SEEDS, MIN_INTERVAL_VALUES, POWER, NoSpread, cohens_d, fraction_above,
                          improvement_interval, iqm, iqm_interval, probability_of_improvement, seeds_needed,
                          welch_t_test)


def finite_values(cell):
    return [v for v in cell.values if math.isfinite(v)]


def cell_name(cell):
    return f"{cell.task} {cell.variant} {cell.label}"


def _runs(n):
    return "no runs" if n == 0 else f"{n} run{'s' if n > 1 else ''}"


def shortage(cells, needed, why):
    """'not computed: cell X has 1 run (why)' when a cell has fewer than `needed` runs with a
    figure, else None."""
    short = [f"cell {cell_name(c)} has {_runs(len(finite_values(c)))}" for c in cells if len(finite_values(c)) < needed]
    return f"not computed: {', '.join(short)} ({why})" if short else None


def number(value, digits=3):
    """A CSV field: the number, or empty when there is none (never the text nan)."""
    return "" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


@dataclass(frozen=True)
class CellIqm:
    cell: object
    value: float  # the IQM of the cell's runs; None when it has none
    interval: object  # field_stats.Interval, or None
    note: str  # why the interval (or the IQM) is not there; "" when it is

    def interval_text(self):
        return f"[{self.interval.low:.1f}, {self.interval.high:.1f}]" if self.interval else self.note


def cell_iqm(cell):
    """The IQM of the cell's runs' figures, with its interval where the cell has enough runs."""
    values = finite_values(cell)
    note = shortage([cell], MIN_INTERVAL_VALUES, f"an interval needs {MIN_INTERVAL_VALUES}")
    if not values:
        return CellIqm(cell, None, None, note)
    if note:
        return CellIqm(cell, iqm(values), None, note)
    return CellIqm(cell, iqm(values), iqm_interval(values), "")


def iqm_table(iqms):
    lines = ["| task | variant | algorithm | runs | mean | IQM | 95% interval of the IQM |",
             "|---|---|---|---:|---:|---:|---|"]
    for e in iqms:
        c = e.cell
        mean = f"{c.mean:.1f}" if math.isfinite(c.mean) else "–"
        value = f"{e.value:.1f}" if e.value is not None else "–"
        lines.append(f"| {c.task} | {c.variant} | {c.label} | {len(finite_values(c))} | {mean} | {value} | "
                     f"{e.interval_text()} |")
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class ClaimStatistics:
    """The field's statistics of one claim (cell_claims.CellClaim): X the cell claimed ahead, Y the
    other. Each is None where it is not computed, and its note says why."""
    claim: object
    welch: object  # field_stats.WelchTest
    welch_note: str
    improvement: float  # P(X > Y)
    improvement_interval: object  # field_stats.Interval
    improvement_note: str
    d: float  # Cohen's d of X against Y
    seeds: float  # seeds a side for 80% power at d: an int, or math.inf
    d_note: str

    def welch_text(self):
        return self.welch.text() if self.welch else self.welch_note

    def improvement_text(self):
        if self.improvement is None:
            return self.improvement_note
        if self.improvement_interval is None:
            return f"{self.improvement:.2f} (interval {self.improvement_note})"
        i = self.improvement_interval
        return f"{i.value:.2f} [{i.low:.2f}, {i.high:.2f}]"

    def d_text(self):
        if self.d is None:
            return self.d_note
        return f"{'-' if self.d < 0 else ''}∞ (each side's runs all equal)" if math.isinf(self.d) else f"{self.d:.2f}"

    def seeds_text(self):
        if self.d is None:
            return self.d_note
        return seeds_text(self.d, self.seeds)


def seeds_text(d, seeds):
    if d == 0:
        return "never (no difference)"
    if math.isinf(seeds):
        return f"more than {MAX_SEEDS:,}"
    return str(seeds)


def claim_statistics(claim):
    """ClaimStatistics of a claim; a claim whose cells have no runs gets only its note."""
    x, y = finite_values(claim.better), finite_values(claim.worse)
    cells = (claim.better, claim.worse)
    empty = shortage(cells, 1, f"claim {claim.claim} on {claim.task}")
    if empty:
        return ClaimStatistics(claim, None, empty, None, None, empty, None, None, empty)
    welch_note = shortage(cells, 2, "Welch's test needs 2 a side") or ""
    welch = None
    if not welch_note:
        try:
            welch = welch_t_test(x, y)
        except NoSpread as e:
            welch_note = f"not computed: {e}"
    improvement = probability_of_improvement(x, y)
    interval_note = shortage(cells, MIN_INTERVAL_VALUES, f"an interval needs {MIN_INTERVAL_VALUES} a side") or ""
    interval = None if interval_note else improvement_interval(x, y)
    d_note = shortage(cells, 2, "the pooled standard deviation needs 2 a side") or ""
    d = seeds = None
    if not d_note:
        try:
            d = cohens_d(x, y)
            seeds = seeds_needed(d)
        except NoSpread as e:
            d_note = f"not computed: {e}"
    return ClaimStatistics(claim, welch, welch_note, improvement, interval, interval_note, d, seeds, d_note)


def claims_statistics_table(found):
    """Markdown rows of ClaimStatistics: the paper's Student test beside the field's."""
    lines = ["| task | claim | runs | Student t(df); p | Welch t(df); p | P(X > Y) [95% interval] | Cohen's d | "
             f"seeds a side for {POWER:.0%} power |", "|---|---|---|---|---|---|---:|---|"]
    for s in found:
        c = s.claim
        runs = f"{len(finite_values(c.better))} vs {len(finite_values(c.worse))}"
        lines.append(f"| {c.task} | {c.claim} | {runs} | {c.test.text()} | {s.welch_text()} | {s.improvement_text()} | "
                     f"{s.d_text()} | {s.seeds_text()} |")
    return "\n".join(lines) + "\n"


CLAIM_CSV_COLUMNS = ["welch_t", "welch_df", "welch_p", "p_improvement", "p_improvement_low", "p_improvement_high",
                     "cohens_d", "seeds_80_power", "field_note"]


def claim_csv_fields(s):
    """The fields of CLAIM_CSV_COLUMNS for one ClaimStatistics; empty where not computed, and the
    notes of what is not in the last."""
    w, i = s.welch, s.improvement_interval
    seeds = "" if s.d is None else ("inf" if math.isinf(s.seeds) else str(s.seeds))
    notes = "; ".join(dict.fromkeys(n for n in (s.welch_note, s.improvement_note, s.d_note) if n))
    return [number(w.t, 4) if w else "", number(w.df, 2) if w else "", f"{w.p:.4g}" if w else "",
            number(s.improvement, 4), number(i.low, 4) if i else "", number(i.high, 4) if i else "",
            _effect_field(s.d), seeds, notes]


def _effect_field(d):
    if d is None:
        return ""
    return ("-inf" if d < 0 else "inf") if math.isinf(d) else f"{d:.4f}"


def profile_panels(cells, final_cells):
    """{(task, variant): [(figure name, [(label, [run scores])])]} of the table's cells: the
    performance profiles by the maximum (cells) and by the final figure (final_cells). A cell with
    no run with a figure draws no line."""
    panels = {}
    for name, group in (("maximum", cells), ("final", final_cells)):
        for c in group:
            if c.main and finite_values(c):
                lines = panels.setdefault((c.task, c.variant), {}).setdefault(name, [])
                lines.append((c.label, finite_values(c)))
    return {key: list(by_figure.items()) for key, by_figure in panels.items()}


def write_profiles_csv(panels, path):
    """performance_profiles.csv: for each task, variant, figure and algorithm, the fraction of its
    runs above each threshold, at every run score of the panel: the profile is a step function
    that changes only there (and is 1 below the lowest)."""
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["task", "variant", "figure", "algorithm", "runs", "threshold", "fraction_above"])
        for (task, variant), by_figure in panels.items():
            for figure, lines in by_figure:
                thresholds = sorted({v for _, scores in lines for v in scores})
                for label, scores in lines:
                    for t, fraction in zip(thresholds, fraction_above(scores, thresholds)):
                        writer.writerow([task, variant, figure, label, len(scores), f"{t:.3f}", f"{fraction:.4f}"])

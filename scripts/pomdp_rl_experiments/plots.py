"""The report's figures: learning curves, each evaluation a point (its seed's marker) under a line
smoothed as in the paper (a 1-D Gaussian, sigma 20 of its 625 evaluations, as a width in steps),
bar charts of the average return over tasks with 95% confidence intervals and t-test brackets,
and performance profiles (the fraction of runs above each threshold)."""

import math
import re

import matplotlib

matplotlib.use("Agg")  # files only; no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from scipy.ndimage import gaussian_filter1d  # noqa: E402

from .cells import is_paper_column, is_pomdp, label_rank  # noqa: E402
from .colours import distinct_colours  # noqa: E402
from .field_stats import fraction_above  # noqa: E402
from .registry import registry  # noqa: E402
from .return_table import original_of  # noqa: E402
from .stats import MIN_INTERVAL_VALUES, mean_ci95, stars, student_t_test  # noqa: E402


# The paper smooths its curves of 625 evaluations (2.5M steps, one every 4000) with sigma 20
# evaluations: 3.2% of its budget. The report smooths every curve of one figure by the same width
# in steps, by default that share of the longest budget among the report's runs (16,000 steps at
# 500k, 3,200 at 100k), so that algorithms evaluated as often are smoothed alike and a short run's
# curve is not flattened into a line.
PAPER_SIGMA, PAPER_EVALUATIONS = 20.0, 625


def default_smoothing(cells):
    """The paper's smoothing width, in steps, at the scale of the longest run of `cells`."""
    longest = max(max(r.steps) for c in cells for r in c.runs if r.steps)
    return PAPER_SIGMA / PAPER_EVALUATIONS * longest


def smoothing_text(sigma_steps):
    return f"{sigma_steps:,.0f} steps"


# The band of a curve: a 95% percentile bootstrap interval of the mean over seeds at each step,
# from this many resamples of the cell's runs, with one fixed stream (the same tree, the same figure).
BAND_RESAMPLES = 2000
BAND_SEED = 0


def cell_curve(cell, sigma_steps=None):
    """(steps, smoothed mean, band) over the cell's seeds, on the steps all seeds have: each run's
    curve smoothed by a Gaussian of sigma_steps environment steps (None: default_smoothing of the
    cell; 0: none; edges padded with the end values), their mean, and the band, (low, high) of the
    95% bootstrap interval of that mean over the runs, or None below MIN_INTERVAL_VALUES runs."""
    common = sorted(set.intersection(*(set(r.steps) for r in cell.runs)))
    table = np.array([[dict(zip(r.steps, r.returns))[s] for s in common] for r in cell.runs], dtype=float)
    if sigma_steps is None:
        sigma_steps = default_smoothing([cell])
    if sigma_steps > 0 and len(common) > 1:
        sigma = sigma_steps / float(np.median(np.diff(common)))  # in evaluations
        table = gaussian_filter1d(table, sigma, axis=1, mode="nearest")
    mean = table.mean(axis=0)
    band = None
    if len(table) >= MIN_INTERVAL_VALUES:
        rng = np.random.default_rng(BAND_SEED)
        picks = rng.integers(0, len(table), size=(BAND_RESAMPLES, len(table)))
        means = table[picks].mean(axis=1)  # (resamples, steps)
        band = (np.percentile(means, 2.5, axis=0), np.percentile(means, 97.5, axis=0))
    return np.array(common), mean, band


def learning_curves(cells, folder, sigma_steps=None):
    """One figure per task and variant with the table's algorithms, and one per algorithm family
    that has studied settings beside the paper's columns (other n, accumulated reward,
    exploration); every curve smoothed by sigma_steps (None: default_smoothing of all the cells);
    returns the files written."""
    folder.mkdir(parents=True, exist_ok=True)
    if sigma_steps is None:
        sigma_steps = default_smoothing(cells)
    written = []
    for task, variant in dict.fromkeys((c.task, c.variant) for c in cells):
        here = [c for c in cells if c.task == task and c.variant == variant]
        name = f"{task}_{file_part(variant)}"
        groups = {name: [c for c in here if c.main]}
        for family in dict.fromkeys(_family(c) for c in here if not c.main or not is_paper_column(c.label)):
            groups[f"{name}_{family}"] = [c for c in here if _family(c) == family]
        for file_name, group in groups.items():
            if len(group) >= (1 if file_name == name else 2):
                path = folder / f"{file_name}.png"
                _plot_curves(group, path, f"{registry().task_title(task)} {variant}", sigma_steps)
                written.append(path)
    return written


def _family(cell):
    return registry().family(cell.runs[0].config.get("algo"))


# One marker per seed of a figure (filled ones, which stay visible without an edge); beyond 15
# seeds they repeat, and the legend says so.
SEED_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "*", "<", ">", "h", "p", "d", "8", "H")


def seed_markers(seeds):
    """{seed: marker} for the seeds of one figure, in the order of the seeds."""
    return {seed: SEED_MARKERS[i % len(SEED_MARKERS)] for i, seed in enumerate(sorted(seeds, key=str))}


def _plot_curves(cells, path, title, sigma_steps):
    """Each run's evaluations as its seed's marker on a thin line of its own (so a seed can be
    followed, and a maximum stays visible), the seeds' mean smoothed as a thick line, and the 95%
    bootstrap interval of that mean as a band where the cell has at least MIN_INTERVAL_VALUES seeds;
    one colour per cell, no two alike."""
    cells = sorted(cells, key=lambda c: label_rank(c.label))
    markers = seed_markers({r.config.get("seed") for c in cells for r in c.runs})
    fig, ax = plt.subplots(figsize=(8.4, 4.4))
    series = []
    for cell, colour in zip(cells, distinct_colours(len(cells))):
        for run in cell.runs:
            ax.plot(run.steps, run.returns, color=colour, linewidth=0.4, alpha=0.6,
                    marker=markers[run.config.get("seed")], markersize=3.2, markeredgewidth=0)
        steps, mean, band = cell_curve(cell, sigma_steps)
        seeds = len(cell.runs)
        series.append(ax.plot(steps, mean, color=colour, linewidth=1.8,
                              label=f"{cell.label} ({seeds} seed{'s' if seeds > 1 else ''})")[0])
        if band is not None:
            ax.fill_between(steps, band[0], band[1], color=colour, alpha=0.15, linewidth=0)
    band = (f", band: 95% bootstrap interval of the mean over seeds (cells of {MIN_INTERVAL_VALUES}+ seeds)"
            if any(len(c.runs) >= MIN_INTERVAL_VALUES for c in cells) else "")
    ax.set_title(f"{title}: each run's evaluations (its seed's marker, thin line),\nmean over seeds smoothed by "
                 f"σ = {smoothing_text(sigma_steps)}{band}")  # two lines: one is cut off at the figure's width
    ax.title.set_fontsize(9)
    ax.set_xlabel("environment steps")
    ax.set_ylabel("average evaluation return")
    ax.grid(alpha=0.3)
    _series_and_seed_legend(ax, series, markers)
    _save(fig, path, dpi=150)  # markers of 3 points stay tellable apart


def _series_and_seed_legend(ax, series, markers):
    """One legend right of the plot, where it hides no point: the series' colours, then which
    marker is which seed."""
    seeds = [Line2D([], [], color="0.3", linestyle="none", marker=m, markersize=5, label=f"seed {s}")
             for s, m in markers.items()]
    title = "series (mean); seed (marker)"
    if len(markers) > len(SEED_MARKERS):
        title += f",\nmarkers repeating every {len(SEED_MARKERS)} seeds"
    ax.legend(handles=series + seeds, fontsize=7, title=title, title_fontsize=7, loc="upper left",
              bbox_to_anchor=(1.01, 1.0), ncol=1 if len(series) + len(seeds) <= 24 else 2)


def performance_profiles(panels, path, title):
    """The fraction of runs above each threshold, one step line per algorithm, one panel per
    figure: panels is [(panel title, [(label, [run scores])])]; a colour per label, the same in
    every panel."""
    labels = list(dict.fromkeys(label for _, lines in panels for label, _ in lines))
    colour = dict(zip(labels, distinct_colours(len(labels))))
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels) + 1.6, 3.8), squeeze=False)
    for ax, (panel, lines) in zip(axes[0], panels):
        everything = sorted({v for _, scores in lines for v in scores})
        pad = 0.05 * ((everything[-1] - everything[0]) or abs(everything[0]) or 1.0)
        grid = [everything[0] - pad] + everything + [everything[-1] + pad]
        for label, scores in lines:
            ax.step(grid, fraction_above(scores, grid), where="post", color=colour[label], linewidth=1.4,
                    label=f"{label} ({len(scores)} runs)")
        ax.set_title(panel, fontsize=9)
        ax.set_xlabel("threshold (return)")
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("fraction of runs above the threshold")
    axes[0][-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.suptitle(title, fontsize=10)
    _save(fig, path)
    return path


def average_return_bars(cells, path):
    """Bars of the average over tasks of the table's cells, one panel per variant; brackets test
    PPO against every other algorithm and each variant against its vanilla algorithm."""
    main = [c for c in cells if c.main]
    variants = list(dict.fromkeys(c.variant for c in main))
    if not variants:
        return None
    fig, axes = plt.subplots(1, len(variants), figsize=(3.2 * len(variants) + 1, 4.2), squeeze=False)
    for ax, variant in zip(axes[0], variants):
        here = [c for c in main if c.variant == variant]
        labels = sorted({c.label for c in here}, key=label_rank)
        means = {label: [c.mean for c in here if c.label == label] for label in labels}
        pairs = [("PPO", lbl) for lbl in labels if lbl != "PPO" and "PPO" in labels]
        pairs += [(original_of(lbl), lbl) for lbl in labels if original_of(lbl) in labels and original_of(lbl) != "PPO"]
        note = _bars_with_brackets(ax, labels, means, pairs, "tasks")
        tasks = sorted({c.task for c in here})
        ax.set_title(f"{variant} ({len(tasks)} task{'s' if len(tasks) > 1 else ''})" + (f"\n{note}" if note else ""),
                     fontsize=9 if not note else 7)
    axes[0][0].set_ylabel(f"average return over tasks\n(95% CI from {MIN_INTERVAL_VALUES} tasks on)")
    _save(fig, path)
    return path


def multistep_bars(cells, path):
    """Bars of the average over POMDPs for each multi-step size n; brackets test n = 1 against n."""
    rows = {"TD3": r"MTD3\((\d+)\)", "SAC": r"MSAC\((\d+)\)"}
    panels = []
    for vanilla, pattern in rows.items():
        labels = sorted({c.label for c in cells if c.main and re.fullmatch(pattern, c.label)},
                        key=lambda lbl: int(re.fullmatch(pattern, lbl).group(1)))
        if vanilla in {c.label for c in cells} and len(labels) >= 2:
            panels.append((vanilla, [vanilla] + labels))
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(5.0 * len(panels), 4.2), squeeze=False)
    for ax, (vanilla, labels) in zip(axes[0], panels):
        pomdps = [(c.task, c.variant) for c in cells if c.label == vanilla and is_pomdp(c.variant)]
        index = {(c.task, c.variant, c.label): c for c in cells}
        means = {lbl: [index[p + (lbl,)].mean for p in pomdps if p + (lbl,) in index] for lbl in labels}
        note = _bars_with_brackets(ax, labels, means, [(vanilla, lbl) for lbl in labels[1:]], "POMDPs")
        ax.set_title(f"{vanilla} family over {len(pomdps)} POMDPs" + (f"\n{note}" if note else ""),
                     fontsize=9 if not note else 7)
    axes[0][0].set_ylabel(f"average return over POMDPs\n(95% CI from {MIN_INTERVAL_VALUES} POMDPs on)")
    _save(fig, path)
    return path


def _save(fig, path, dpi=110):
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, bbox_inches="tight")  # "tight": legends right of a plot are kept whole
    plt.close(fig)


def _bars_with_brackets(ax, labels, values, pairs, what):
    """Bars of the means with their 95% intervals, only where a bar has MIN_INTERVAL_VALUES values,
    and the t-test brackets; returns the note for the panel's title that says which bars have no
    interval and why, or "" when every bar has one."""
    x = np.arange(len(labels))
    stats_ = [mean_ci95(values[lbl]) for lbl in labels]
    heights = [m for m, _ in stats_]
    errors = [0.0 if math.isnan(h) else h for _, h in stats_]
    ax.bar(x, heights, color=distinct_colours(len(labels)))
    with_interval = [i for i, (_, h) in enumerate(stats_) if math.isfinite(h)]
    if with_interval:
        ax.errorbar(x[with_interval], [heights[i] for i in with_interval], yerr=[errors[i] for i in with_interval],
                    fmt="none", ecolor="black", capsize=3)
    without = sorted({len(values[lbl]) for lbl in labels if len(values[lbl]) < MIN_INTERVAL_VALUES})
    ax.set_xticks(x)
    ax.set_xticklabels(labels, rotation=45, ha="right", fontsize=7)
    top = max((m + e for m, e in zip(heights, errors) if math.isfinite(m)), default=1.0)
    step = 0.08 * (abs(top) or 1.0)
    level = top + step
    for left, right in pairs:
        test = student_t_test(values[left], values[right])
        i, j = labels.index(left), labels.index(right)
        ax.plot([i, i, j, j], [level - step / 3, level, level, level - step / 3], color="black", lw=0.8)
        ax.text((i + j) / 2, level, stars(test.p) if test.defined else "n/a", ha="center", va="bottom", fontsize=7)
        level += step
    ax.set_ylim(top=level + step)
    if without:
        return (f"no 95% interval over {' or '.join(map(str, without))} {what}: "
                f"an interval needs {MIN_INTERVAL_VALUES}")
    return ""


def file_part(variant):
    return re.sub(r"[^A-Za-z0-9.]+", "_", variant).strip("_").lower()

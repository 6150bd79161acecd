"""The report's figures: learning curves, each evaluation a point under a line smoothed as in the
paper (a 1-D Gaussian, sigma 20 of its 625 evaluations, as a width in steps) and bar charts of the average return over tasks with 95% confidence intervals and
t-test brackets."""

import math
import re

import matplotlib

matplotlib.use("Agg")  # files only; no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.ndimage import gaussian_filter1d  # noqa: E402

from .cells import is_paper_column, is_pomdp, label_rank  # noqa: E402
from .registry import registry  # noqa: E402
from .return_table import original_of  # noqa: E402
from .stats import mean_ci95, stars, student_t_test  # noqa: E402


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


def cell_curve(cell, sigma_steps=None):
    """(steps, smoothed mean, smoothed std) over the cell's seeds, on the steps all seeds have;
    sigma_steps: the Gaussian's width in environment steps (None: default_smoothing of the cell),
    0 for none. Edges are padded with the end values."""
    common = sorted(set.intersection(*(set(r.steps) for r in cell.runs)))
    table = np.array([[dict(zip(r.steps, r.returns))[s] for s in common] for r in cell.runs])
    mean, std = table.mean(axis=0), table.std(axis=0)
    if sigma_steps is None:
        sigma_steps = default_smoothing([cell])
    if sigma_steps > 0 and len(common) > 1:
        sigma = sigma_steps / float(np.median(np.diff(common)))  # in evaluations
        mean = gaussian_filter1d(mean, sigma, mode="nearest")
        std = gaussian_filter1d(std, sigma, mode="nearest")
    return np.array(common), mean, std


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
        name = f"{task}_{_file_part(variant)}"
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


def _plot_curves(cells, path, title, sigma_steps):
    """Each run's evaluations as points (a maximum stays visible), the seeds' mean smoothed as a
    line, and ±½ std as a band where the cell has more than one seed."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for cell in sorted(cells, key=lambda c: label_rank(c.label)):
        steps, mean, std = cell_curve(cell, sigma_steps)
        seeds = len(cell.runs)
        line, = ax.plot(steps, mean, label=f"{cell.label} ({seeds} seed{'s' if seeds > 1 else ''})")
        for run in cell.runs:
            ax.scatter(run.steps, run.returns, s=10, color=line.get_color(), alpha=0.6, linewidths=0)
        if seeds > 1:
            ax.fill_between(steps, mean - std / 2, mean + std / 2, color=line.get_color(), alpha=0.2)
    band = ", ±½ std" if any(len(c.runs) > 1 for c in cells) else ""
    ax.set_title(f"{title}: evaluations (points),\nmean over seeds smoothed by σ = {smoothing_text(sigma_steps)}"
                 f"{band}")  # two lines: one is cut off at the figure's width
    ax.title.set_fontsize(9)
    ax.set_xlabel("environment steps")
    ax.set_ylabel("average evaluation return")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    _save(fig, path)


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
        _bars_with_brackets(ax, labels, means, pairs)
        tasks = sorted({c.task for c in here})
        ax.set_title(f"{variant} ({len(tasks)} task{'s' if len(tasks) > 1 else ''})", fontsize=9)
    axes[0][0].set_ylabel("average return over tasks (95% CI)")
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
        _bars_with_brackets(ax, labels, means, [(vanilla, lbl) for lbl in labels[1:]])
        ax.set_title(f"{vanilla} family over {len(pomdps)} POMDPs", fontsize=9)
    axes[0][0].set_ylabel("average return over POMDPs (95% CI)")
    _save(fig, path)
    return path


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _bars_with_brackets(ax, labels, values, pairs):
    x = np.arange(len(labels))
    stats_ = [mean_ci95(values[lbl]) for lbl in labels]
    heights = [m for m, _ in stats_]
    errors = [0.0 if math.isnan(h) else h for _, h in stats_]
    ax.bar(x, heights, yerr=errors, capsize=3, color=[f"C{i}" for i in range(len(labels))])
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


def _file_part(variant):
    return re.sub(r"[^A-Za-z0-9.]+", "_", variant).strip("_").lower()

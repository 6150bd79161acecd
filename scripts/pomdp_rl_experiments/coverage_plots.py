"""The coverage tool's figures (coverage.py): the paper's Fig. 7 (observations and actions by
window) and Fig. 8 (the actions taken near one observation, and their rewards), and the control of
the neighbour shares (coverage_control.py)."""

import math

import matplotlib

matplotlib.use("Agg")  # files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .coverage_control import BETWEEN_OTHER_SEED, BETWEEN_SAME_SEED, SELF, WITHIN  # noqa: E402

COLUMNS = 10  # windows per row of panels


def _limits(points):
    """The view: the central 99% of the points, padded (the few far points of an embedding would
    otherwise shrink the rest to a dot)."""
    low, high = np.percentile(points, [0.5, 99.5], axis=0)
    pad = 0.05 * (high - low)
    return (low[0] - pad[0], high[0] + pad[0]), (low[1] - pad[1], high[1] + pad[1])


def coverage_figure(path, records, windows, window_steps, observations, actions, run_of, window_of, method):
    """Per window: a panel of the embedded observations and one of the embedded actions, each run
    in its colour, on limits shared by every panel of a row kind."""
    blocks = math.ceil(len(windows) / COLUMNS)
    columns = min(len(windows), COLUMNS)
    fig, axes = plt.subplots(2 * blocks, columns, figsize=(2.1 * columns + 0.6, 2.2 * 2 * blocks), squeeze=False)
    limits = {"observations": _limits(observations), "actions": _limits(actions)}
    for n, w in enumerate(windows):
        block, column = divmod(n, COLUMNS)
        for row, (kind, points) in enumerate((("observations", observations), ("actions", actions))):
            ax = axes[2 * block + row][column]
            for r, record in enumerate(records):
                here = (run_of == r) & (window_of == w)
                ax.scatter(points[here, 0], points[here, 1], s=1.5, alpha=0.35, color=f"C{r}", linewidths=0,
                           label=record.name if n == 0 and row == 0 else None)
            ax.set_xlim(*limits[kind][0])
            ax.set_ylim(*limits[kind][1])
            ax.set_xticks([])
            ax.set_yticks([])
            if row == 0:
                ax.set_title(f"steps {(w - 1) * window_steps + 1:,}-{w * window_steps:,}", fontsize=7)
            if column == 0:
                ax.set_ylabel(kind, fontsize=8)
    for n in range(len(windows), blocks * COLUMNS):
        block, column = divmod(n, COLUMNS)
        if column < columns:
            for row in range(2):
                axes[2 * block + row][column].axis("off")
    fig.legend(loc="upper center", ncol=len(records), fontsize=8, markerscale=6, frameon=False)
    fig.suptitle(f"{records[0].config.get('task')} {records[0].config.get('variant')}: what the agents saw and did, "
                 f"{method} over every run and window jointly (every {records[0].every}th step)", fontsize=9, y=0.995)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def neighbours_figure(path, records, observations, actions, run_of, window_of, steps, rewards, first_window, radius,
                      seed):
    """One observation sampled from the first window (of the first run); per run, its observations
    within `radius` of it in the embedding, the actions taken there sized by when, and the
    histogram of their rewards. Returns what each panel shows, for coverage.json."""
    rng = np.random.default_rng(seed)
    pool = np.flatnonzero((run_of == 0) & (window_of == first_window))
    sampled = int(rng.choice(pool))
    reach = radius
    distance = np.linalg.norm(observations - observations[sampled], axis=1)
    fig, axes = plt.subplots(1, len(records), figsize=(5.2 * len(records), 4.8), squeeze=False)
    summary = {"sampled_step": int(steps[sampled]), "sampled_run": records[0].name, "radius": reach, "runs": []}
    largest = max(1.0, float(steps.max()))
    for r, record in enumerate(records):
        ax = axes[0][r]
        near = np.flatnonzero((run_of == r) & (distance <= reach))
        ax.scatter(observations[:, 0], observations[:, 1], s=0.5, color="gold", alpha=0.25, linewidths=0,
                   label="observations (all)")
        ax.scatter(actions[:, 0], actions[:, 1], s=0.5, color="pink", alpha=0.25, linewidths=0, label="actions (all)")
        ax.scatter(observations[near, 0], observations[near, 1], s=6, color="green", label="neighbour observations")
        ax.scatter(actions[near, 0], actions[near, 1], s=4 + 40 * steps[near] / largest, color="blue", alpha=0.6,
                   linewidths=0, label="their actions (larger: later)")
        ax.scatter([observations[sampled, 0]], [observations[sampled, 1]], s=40, color="red", marker="x",
                   label=f"sampled observation (step {int(steps[sampled])})")
        ax.set_title(f"{record.name}: {len(near)} neighbours", fontsize=9)
        both = np.concatenate([observations, actions])
        xlim, ylim = _limits(both)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_xticks([])
        ax.set_yticks([])
        inset = ax.inset_axes([0.64, 0.04, 0.34, 0.26])
        if len(near):
            inset.hist(rewards[near], bins=15, color="blue", alpha=0.7)
        inset.set_title("reward", fontsize=7)
        inset.tick_params(labelsize=6)
        if r == 0:
            ax.legend(loc="upper left", fontsize=6, markerscale=2)
        summary["runs"].append({"run": record.name, "neighbours": int(len(near)),
                                "reward_mean": float(rewards[near].mean()) if len(near) else None,
                                "reward_std": float(rewards[near].std()) if len(near) else None,
                                "steps": [int(steps[near].min()), int(steps[near].max())] if len(near) else None})
    fig.suptitle(f"Actions taken near one observation (within {radius:g} in the embedding, whose central 98% spans "
                 "about 2) and the rewards they earned", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return summary


# The control's pair kinds, each in its colour; within a kind, each pair has its own marker.
CONTROL_COLOURS = {SELF: "0.55", BETWEEN_SAME_SEED: "tab:red", BETWEEN_OTHER_SEED: "tab:purple"}
WITHIN_COLOURS = ("tab:blue", "tab:green")  # the first algorithm's within pairs, the second's
MARKERS = "os^Dv<>P*X"


def _pair_series(ax, pairs, colour_of, window_numbers):
    """One series per pair (its share per window), coloured by kind, marked by its place in its kind."""
    placed = {}  # pairs drawn so far, by kind
    for pair in pairs:
        colour, kind_label = colour_of(pair)
        marker = MARKERS[placed.get(kind_label, 0) % len(MARKERS)]
        placed[kind_label] = placed.get(kind_label, 0) + 1
        runs = pair["runs"][0] if pair["runs"][0] == pair["runs"][1] else " vs ".join(pair["runs"])
        ax.plot(window_numbers, pair["share"], color=colour, marker=marker, markersize=3.5, linewidth=0.6,
                alpha=0.85, label=f"{kind_label}: {runs}")


def control_figure(path, summary):
    """The control: per window, every pair's neighbour share (top: the same-seed pairs of
    Figs. 7-8 against the within-algorithm pairs and the self split; middle: the other-seed
    between pairs against the same within pairs), and the one-sided p-value per window of
    between below within (bottom)."""
    pairs, windows = summary["pairs"], summary["windows"]
    algorithms = list(dict.fromkeys(p["algorithm"] for p in pairs if p["kind"] == WITHIN))

    def colour_of(pair):
        if pair["kind"] == WITHIN:
            return WITHIN_COLOURS[algorithms.index(pair["algorithm"]) % 2], f"within {pair['algorithm']}"
        return CONTROL_COLOURS[pair["kind"]], pair["kind"]

    fig, axes = plt.subplots(3, 1, figsize=(14, 12), sharex=True, gridspec_kw={"height_ratios": [3, 3, 1.6]})
    panels = ((axes[0], (SELF, WITHIN, BETWEEN_SAME_SEED)), (axes[1], (WITHIN, BETWEEN_OTHER_SEED)))
    for ax, kinds in panels:
        _pair_series(ax, [p for p in pairs if p["kind"] in kinds], colour_of, windows)
        ax.axhline(0.5, color="0.3", linestyle=":", linewidth=0.8)
        ax.set_ylim(0, 1.02)
        ax.set_ylabel("share of points whose nearest\nother point is the other set's", fontsize=8)
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.005, 1.0))  # beside, not over, the points
        ax.grid(alpha=0.3)
    axes[0].set_title("the pairs of Figs. 7-8 (two algorithms, one seed) against runs of one algorithm "
                      "(other seeds) and each run's even against odd rows", fontsize=9)
    axes[1].set_title("two algorithms, two seeds against the same within-algorithm pairs", fontsize=9)
    ax = axes[2]
    for kind, test in summary["tests"].items():
        ax.plot(windows, test["p_per_window"], marker="o", markersize=3, linewidth=0.8,
                color=CONTROL_COLOURS[kind], label=f"{kind} below within ({test['between']} vs {test['within']} pairs)")
    ax.axhline(0.05, color="0.3", linestyle=":", linewidth=0.8)
    ax.set_yscale("log")
    ax.set_ylabel("one-sided p\n(Mann-Whitney U, exact)", fontsize=8)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.005, 1.0))
    ax.grid(alpha=0.3)
    ax.set_xlabel(f"window ({summary['window_steps']:,} steps each; recorded every {summary['every']}th step)")
    fig.suptitle(f"{summary['task']}: nearest-neighbour shares of the {summary['observation']} observations, "
                 "per window (0.5: visited alike; 0: apart)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(path, dpi=110)
    plt.close(fig)

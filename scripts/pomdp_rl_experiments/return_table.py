"""The table of maximum average returns in the layout of the paper's Table 3: for each task and
variant a Return row and its t-test rows, one column per algorithm, and the paper's figure in
parentheses beside ours where the paper has one.

- Return: the mean over seeds of each run's maximum average evaluation return.
- PPO vs: the t-test of PPO against the column's algorithm (t > 0: PPO ahead).
- Orig vs: the t-test of the vanilla algorithm against its variant, as in the paper: TD3 against
  MTD3(n) and LSTM-TD3, SAC against MSAC(n), PPO against PPO(R(n),R(n)).
- MDP vs (POMDP rows only): the t-test of the same algorithm on the MDP against this POMDP.
Markers as in the paper: bold for the row's best, ✓/✗ for better/worse than PPO, ★ for better
on the POMDP than on the MDP; a t-test with p < 0.05 is bold (green in LaTeX).
"""

import math
from dataclasses import dataclass

from .cells import is_pomdp, label_rank
from .registry import registry
from .stats import student_t_test

TEST_ROWS = ("PPO vs", "Orig vs", "MDP vs")


@dataclass
class Entry:
    text: str  # what the cell shows
    best: bool = False
    significant: bool = False
    shade: str = ""  # LaTeX: gray (TD3/SAC below PPO), red (a multi-step variant above its vanilla)


def original_of(label):
    """The vanilla algorithm a column is compared with in the Orig vs row, or None."""
    if label.startswith("MTD3(") or label.startswith("LSTM-TD3("):
        return "TD3"
    if label.startswith("MSAC("):
        return "SAC"
    if label.startswith("PPO(R("):
        return "PPO"
    return None


def build_table(cells, paper, value_row="Return"):
    """(columns, blocks): blocks are (task, variant, {row name: [Entry per column]}); value_row
    names the row of the cells' figures (Return, or Final for the final figure)."""
    main = [c for c in cells if c.main]
    columns = sorted({c.label for c in main}, key=label_rank)
    index = {(c.task, c.variant, c.label): c for c in main}
    blocks = []
    for task, variant in dict.fromkeys((c.task, c.variant) for c in main):
        row = {label: index.get((task, variant, label)) for label in columns}
        ppo, mdp_row = row.get("PPO"), {label: index.get((task, "MDP", label)) for label in columns}
        present = [c for c in row.values() if c is not None and math.isfinite(c.mean)]
        best = max((c.mean for c in present), default=None)
        entries = {name: [] for name in (value_row,) + TEST_ROWS}
        for label in columns:
            cell = row[label]
            entries[value_row].append(_return_entry(cell, ppo, mdp_row[label], best, paper, task, variant,
                                                   row.get(original_of(label))))
            entries["PPO vs"].append(_test_entry(ppo, cell) if label != "PPO" else Entry("–"))
            original = row.get(original_of(label)) if original_of(label) else None
            entries["Orig vs"].append(_test_entry(original, cell) if original_of(label) else Entry("–"))
            entries["MDP vs"].append(_test_entry(mdp_row[label], cell))
        if not is_pomdp(variant):
            del entries["MDP vs"]
        blocks.append((task, variant, entries))
    return columns, blocks


def _return_entry(cell, ppo, mdp, best, paper, task, variant, original):
    if cell is None or not math.isfinite(cell.mean):  # no cell, or none of its runs has a finite figure
        return Entry("–")
    marks = ""
    if ppo is not None and cell is not ppo:
        marks += "✓" if cell.mean > ppo.mean else "✗"
    if is_pomdp(variant) and mdp is not None and cell.mean > mdp.mean:
        marks += "★"
    text = f"{marks}{cell.mean:.1f}"
    figure = paper.get((task, variant, cell.label))
    if figure is not None:
        text += f" ({figure:.2f})"
    shade = ""
    if cell.label in ("TD3", "SAC") and ppo is not None and cell.mean < ppo.mean:
        shade = "gray"
    elif original is not None and cell.label.startswith(("MTD3(", "MSAC(")) and cell.mean > original.mean:
        shade = "red"
    return Entry(text, best=cell.mean == best, shade=shade)


def _test_entry(a, b):
    if a is None or b is None:
        return Entry("–")
    test = student_t_test(a.values, b.values)
    return Entry(test.text(), significant=test.significant)


def markdown(columns, blocks):
    lines = ["| Task | Version | | " + " | ".join(columns) + " |",
             "|---|---|---|" + "---:|" * len(columns)]
    last_task = None
    for task, variant, entries in blocks:
        for i, (name, row) in enumerate(entries.items()):
            task_text = registry().task_title(task) if task != last_task and i == 0 else ""
            texts = [f"**{e.text}**" if (e.best or e.significant) else e.text for e in row]
            lines.append(f"| {task_text} | {variant if i == 0 else ''} | {name} | " + " | ".join(texts) + " |")
        last_task = task
    return "\n".join(lines) + "\n"


def latex(columns, blocks, caption):
    """A tabular for a document with \\usepackage[table]{xcolor} and \\usepackage{amssymb}."""
    def escape(text):
        return (text.replace("✓", r"\checkmark{}").replace("✗", r"$\times$").replace("★", r"$\bigstar$")
                .replace("–", "--").replace("_", r"\_").replace("%", r"\%").replace("α", r"$\alpha$"))

    lines = [r"% The maximum average return, in the layout of the paper's Table 3.",
             r"% Needs \usepackage[table]{xcolor} and \usepackage{amssymb}.",
             r"\begin{table}[htp]", r"\centering", r"\scriptsize", f"\\caption{{{escape(caption)}}}",
             r"\begin{tabular}{lll|" + "r" * len(columns) + "}", r"\hline",
             "Task & Version & & " + " & ".join(escape(c) for c in columns) + r" \\", r"\hline"]
    last_task = None
    for task, variant, entries in blocks:
        for i, (name, row) in enumerate(entries.items()):
            task_text = registry().task_title(task) if task != last_task and i == 0 else ""
            texts = []
            for e in row:
                text = escape(e.text)
                if e.best:
                    text = f"\\textbf{{{text}}}"
                if e.significant:
                    text = f"\\cellcolor{{green!25}}{text}"
                elif e.shade:
                    text = f"\\cellcolor{{{e.shade}!25}}{text}"
                texts.append(text)
            lines.append(f"{task_text} & {variant if i == 0 else ''} & {name} & " + " & ".join(texts) + r" \\")
        lines.append(r"\hline")
        last_task = task
    lines += [r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"

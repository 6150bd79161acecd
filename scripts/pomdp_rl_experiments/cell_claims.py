"""The paper's claims between pairs of cells, each tested between seeds with the paper's t-test
(two-sided Student, df = n1 + n2 - 2: t(4) for 3 seeds against 3), on whichever cells a results
tree has:

- the inversion: PPO above TD3 and above SAC on each POMDP;
- the MDP order: TD3 and SAC above PPO on the MDP;
- the multi-step gain: MTD3(n) above TD3 and MSAC(n) above SAC on each POMDP;
- robustness: each algorithm's MDP cell above its POMDP cell.

A claim is supported when the claimed order holds with p < 0.05; "not significant" when the
order holds but p >= 0.05; "reversed" when the other cell is ahead (significantly or not, as the
test says); with one seed a side there is no test, and the verdict says only the order. Beside ours, the paper's two figures and whether its order is the claimed one.
"""

import math
import re
from dataclasses import dataclass

from .cells import is_pomdp
from .stats import student_t_test


@dataclass(frozen=True)
class CellClaim:
    task: str
    claim: str  # e.g. "PPO > TD3 on P-RN"
    kind: str  # inversion, MDP order, multi-step gain, robustness
    better: object  # the cell claimed ahead
    worse: object
    paper_better: float = None
    paper_worse: float = None

    @property
    def test(self):
        return student_t_test(self.better.values, self.worse.values)

    @property
    def empty(self):
        """'cell X has no runs' when a side has no run with a figure, else None."""
        empty = [c for c in (self.better, self.worse) if not any(math.isfinite(v) for v in c.values)]
        return ", ".join(f"cell {c.task} {c.variant} {c.label} has no runs" for c in empty) or None

    @property
    def verdict(self):
        if self.empty:
            return f"not computed: {self.empty}"
        test = self.test
        if not test.defined:  # one seed a side: the order, untested
            return "holds (no test)" if self.better.mean > self.worse.mean else "reversed (no test)"
        if self.better.mean > self.worse.mean:
            return "supported" if test.significant else "not significant"
        return "reversed" + (" (p < 0.05)" if test.significant else "")

    @property
    def paper_text(self):
        if self.paper_better is None or self.paper_worse is None:
            return "–"
        agrees = "yes" if self.paper_better > self.paper_worse else "no"
        return f"{self.paper_better:.1f} vs {self.paper_worse:.1f} ({agrees})"


def cell_claims(cells, paper):
    """[CellClaim] of the table's cells (original reward, the paper's exploration)."""
    main = {(c.task, c.variant, c.label): c for c in cells if c.main}
    claims = []

    def add(task, kind, claim, better, worse):
        a, b = main.get((task,) + better), main.get((task,) + worse)
        if a is not None and b is not None:
            claims.append(CellClaim(task, claim, kind, a, b, paper.get((task,) + better), paper.get((task,) + worse)))

    for task, variant in dict.fromkeys((c.task, c.variant) for c in main.values()):
        labels = sorted({label for (t, v, label) in main if t == task and v == variant})
        if is_pomdp(variant):
            for other in ("TD3", "SAC"):
                add(task, "inversion", f"PPO > {other} on {variant}", (variant, "PPO"), (variant, other))
            for label in labels:
                vanilla = "TD3" if re.fullmatch(r"MTD3\(\d+\)", label) else \
                    "SAC" if re.fullmatch(r"MSAC\(\d+\)", label) else None
                if vanilla:
                    add(task, "multi-step gain", f"{label} > {vanilla} on {variant}", (variant, label), (variant, vanilla))
            for label in labels:
                add(task, "robustness", f"{label}: MDP > {variant}", ("MDP", label), (variant, label))
        else:
            for other in ("TD3", "SAC"):
                add(task, "MDP order", f"{other} > PPO on MDP", (variant, other), (variant, "PPO"))
    return claims


def claims_table(claims):
    """Markdown rows: task, claim, ours (means), t(df); p, verdict, the paper's (its maxima, the only
    statistic it gives, whichever statistic ours are)."""
    lines = ["| task | claim | ours | t-test | verdict | paper's maxima (agrees?) |", "|---|---|---|---|---|---|"]
    for c in claims:
        ours = "–" if c.empty else f"{c.better.mean:.1f} vs {c.worse.mean:.1f}"
        lines.append(f"| {c.task} | {c.claim} | {ours} | {c.test.text()} | {c.verdict} | {c.paper_text} |")
    return "\n".join(lines) + "\n"

"""The paper's proportion summaries and its four hypotheses, checked on a results tree.

A comparison "A < B" over a set of (task, variant) conditions counts the conditions where B's
mean is above A's (k of N), and tests the N means of A against the N means of B with the
two-sided Student t-test (t(2N-2), as the paper's t(30) over 16 POMDPs). The paper's own count
on the same conditions comes from its table where it has both columns.

Verdicts (the paper's rules made explicit; "more than half" is the paper's "majority"):
- H1 supported when, of the comparisons there are runs for, TD3 and SAC each beat PPO on more
  than half of the MDPs and PPO beats each of them on more than half of the POMDPs.
- H2(1) supported when every MTD3(n) beats TD3 and every MSAC(n) beats SAC on more than half of
  the POMDPs.
- H2(2) supported when PPO beats PPO(R(1),R(1)) on more than half of the POMDPs.
- H3 supported when TD3+(.) beats TD3 and SAC+(.) beats SAC on more than half of the POMDPs, and
  none of them is significantly below MTD3(5) or MSAC(5) (the paper's "comparable").
- H4(1) supported when a lower exploration (sigma of TD3, alpha of SAC) beats the default on more
  than half of all (POMDP, value) pairs.
- H4(2) supported when a larger PPO clip loses to the default 0.2 on more than half of all
  (POMDP, value) pairs.
"""

import re
from dataclasses import dataclass

from .cells import is_pomdp
from .paper_table import ACCUMULATED_REWARD, N_SWEEP_PROPORTIONS, VERDICTS
from .stats import student_t_test


@dataclass
class Comparison:
    left: str
    right: str
    on: str  # "MDPs" or "POMDPs"
    wins: int  # conditions where right is above left
    total: int
    test: object  # stats.TTest of left's means against right's
    paper: str  # the paper's figure for the same comparison, or ""

    @property
    def title(self):
        return f"{self.left} < {self.right}"

    @property
    def ratio(self):
        return f"{self.wins}/{self.total}"

    @property
    def majority(self):
        return self.wins * 2 > self.total


@dataclass
class Verdict:
    hypothesis: str
    claim: str
    supported: object  # True, False, or None when not tested
    evidence: str

    @property
    def text(self):
        return {True: "supported", False: "rejected", None: "not tested"}[self.supported]

    @property
    def paper(self):
        return "supported" if VERDICTS[self.hypothesis] else "rejected"


def compare(cells, left, right, on, paper_table):
    """The comparison left < right over the MDPs or the POMDPs that have both; None if none."""
    index = {(c.task, c.variant, c.label): c for c in cells}
    pairs = sorted({(c.task, c.variant) for c in cells if (is_pomdp(c.variant) == (on == "POMDPs"))})
    pairs = [p for p in pairs if (p + (left,)) in index and (p + (right,)) in index]
    if not pairs:
        return None
    a = [index[p + (left,)].mean for p in pairs]
    b = [index[p + (right,)].mean for p in pairs]
    wins = sum(1 for x, y in zip(a, b) if y > x)
    return Comparison(left, right, on, wins, len(pairs), student_t_test(a, b),
                      _paper_figure(left, right, pairs, paper_table))


def _paper_figure(left, right, pairs, paper_table):
    figures = [(paper_table.get(p + (left,)), paper_table.get(p + (right,))) for p in pairs]
    if all(x is not None and y is not None for x, y in figures):
        return f"{sum(1 for x, y in figures if y > x)}/{len(pairs)}"
    if left in ("TD3", "SAC") and right in N_SWEEP_PROPORTIONS:
        return f"{N_SWEEP_PROPORTIONS[right]} (its 16 POMDPs)"
    if (left, right) in ACCUMULATED_REWARD:
        ratio, test = ACCUMULATED_REWARD[(left, right)]
        return f"{ratio} ({test}, its 16 POMDPs)"
    return ""


def summaries(cells, paper_table):
    """{section title: [Comparison]} of the comparisons the results tree has runs for."""
    labels = sorted({c.label for c in cells})
    sections = {}

    def add(section, left, right, on):
        comparison = compare(cells, left, right, on, paper_table)
        if comparison:
            sections.setdefault(section, []).append(comparison)

    h1 = "H1: the performance inversion"
    for algo in ("TD3", "SAC"):
        add(h1, "PPO", algo, "MDPs")
    for algo in ("TD3", "SAC"):
        add(h1, algo, "PPO", "POMDPs")

    h2 = "H2(1): multi-step bootstrapping in TD3 and SAC (n > 1 against n = 1)"
    for label in _numbered(labels, r"MTD3\((\d+)\)"):
        add(h2, "TD3", label, "POMDPs")
    for label in _numbered(labels, r"MSAC\((\d+)\)"):
        add(h2, "SAC", label, "POMDPs")

    h22 = "H2(2): PPO with n-step returns, PPO(R(n),R(n)) < PPO(G(λ),R)"
    for label in _numbered(labels, r"PPO\(R\((\d+)\),R\(\d+\)\)"):
        add(h22, label, "PPO", "POMDPs")

    h3 = "H3: accumulated reward"
    for kind in ("avg", "sum"):
        for base in ("TD3", "SAC", "MTD3(5)", "MSAC(5)"):
            shaped = [lbl for lbl in labels if re.fullmatch(re.escape(base) + rf"\+{kind}\(\d+\)", lbl)]
            for label in shaped:
                add(h3, base, label, "POMDPs")
                if base in ("TD3", "SAC"):
                    add(h3, "M" + base + "(5)", label, "POMDPs")

    h41 = "H4(1): less exploration in TD3 and SAC"
    for base, symbol in (("TD3", "σ"), ("MTD3(5)", "σ"), ("SAC", "α"), ("MSAC(5)", "α")):
        for label in _studied(labels, base, symbol):
            add(h41, base, label, "POMDPs")

    h42 = "H4(2): more exploration in PPO (larger clip)"
    for base in ("PPO", "PPO(R(5),R(5))"):
        for label in _studied(labels, base, "ε"):
            add(h42, label, base, "POMDPs")
    return sections


def _numbered(labels, pattern):
    """The labels that match pattern, in the order of the number it captures."""
    found = sorted((int(m.group(1)), label) for label in labels if (m := re.fullmatch(pattern, label)))
    return [label for _, label in found]


def _studied(labels, base, symbol):
    """The labels of the base algorithm at other exploration values, in the order of the value."""
    pattern = re.escape(base) + rf" {symbol}=([0-9.e+-]+)"
    found = sorted((float(m.group(1)), label) for label in labels if (m := re.fullmatch(pattern, label)))
    return [label for _, label in found]


def verdicts(sections):
    """[Verdict] of the six parts of the paper's hypotheses, from the summaries."""
    def section(prefix):
        return next((v for k, v in sections.items() if k.startswith(prefix)), [])

    def evidence(comparisons):
        return "; ".join(f"{c.title} on {c.ratio} {c.on}" for c in comparisons) or "no runs to compare"

    def majority_of(comparisons, predicate=lambda c: True):
        chosen = [c for c in comparisons if predicate(c)]
        return (all(c.majority for c in chosen) if chosen else None), chosen

    h1 = section("H1")
    mdp = [c for c in h1 if c.on == "MDPs"]
    pomdp = [c for c in h1 if c.on == "POMDPs"]
    h1_supported = all(c.majority for c in h1) if mdp and pomdp else None

    h21, chosen21 = majority_of(section("H2(1)"))

    h22_all = section("H2(2)")
    h22, chosen22 = majority_of(h22_all, lambda c: c.left == "PPO(R(1),R(1))")

    h3_all = section("H3")
    own = [c for c in h3_all if c.left in ("TD3", "SAC")]
    against_multi = [c for c in h3_all if c.left in ("MTD3(5)", "MSAC(5)") and
                     c.right.startswith(("TD3+", "SAC+"))]
    h3 = None
    if own:
        comparable = all(not (c.test.significant and c.test.t > 0) for c in against_multi)
        h3 = all(c.majority for c in own) and comparable

    h41_all = [c for c in section("H4(1)") if c.left in ("TD3", "SAC")]
    h41 = (sum(c.wins for c in h41_all) * 2 > sum(c.total for c in h41_all)) if h41_all else None

    # Each H4(2) comparison is "PPO ε=x < PPO": its wins are the POMDPs where the larger clip lost.
    h42_all = [c for c in section("H4(2)") if c.right == "PPO"]
    h42 = (sum(c.wins for c in h42_all) * 2 > sum(c.total for c in h42_all)) if h42_all else None

    return [
        Verdict("H1", "TD3 and SAC beat PPO on MDPs, PPO beats them on POMDPs", h1_supported, evidence(h1)),
        Verdict("H2(1)", "MTD3(n) and MSAC(n) with n > 1 beat TD3 and SAC on POMDPs", h21, evidence(chosen21)),
        Verdict("H2(2)", "one-step returns make PPO worse on POMDPs", h22, evidence(chosen22)),
        Verdict("H3", "an accumulated reward helps TD3 and SAC as much as multi-step targets", h3,
                evidence(own + against_multi)),
        Verdict("H4(1)", "less exploration makes TD3 and SAC more robust on POMDPs", h41, evidence(h41_all)),
        Verdict("H4(2)", "more exploration (a larger clip) makes PPO worse on POMDPs", h42,
                "; ".join(f"{c.right} beats {c.left} on {c.wins}/{c.total} POMDPs" for c in h42_all)
                or "no runs to compare"),
    ]

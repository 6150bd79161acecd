"""Claims declared in an experiment file before its runs, and the verdicts the report gives them.

    claims:
      seeds: [0, 1, 2, 3]        # optional: the seeds the verdicts read (default: the file's seeds)
      trees:                     # optional: other studies' trees whose cells a claim may name
        headline: {path: ../../results/headline, seeds: [0, 1, 2]}   # relative to this file
      families:
        split:
          test: welch            # welch (default) or student (the paper's)
          alpha: 0.05            # default 0.05, in (0, 1)
          correction: holm       # holm (default), bonferroni, fdr_bh or none, over the family
          smallest_effect: {return: 200}   # or {d: 0.5}: the smallest effect of interest
      sequential: {block: 5, cap: 25}      # optional: sweep --until-decided
      list:
        - name: walker2d_rn_ppo_over_td3_final
          better: walker2d_rn_ppo          # a cell: a run name without _s<seed>, or TREE/cell
          than: walker2d_rn_td3
          figure: final                    # max (the paper's) or final
          sided: one                       # one: better > than; two: they differ
          family: split
          smallest_effect: {return: 200}   # optional, overrides the family's

A claim's verdict (verdict_of), from the COMPLETE runs of its two cells at the declared seeds:
- supported: the test in the declared direction, its p adjusted over the family, below alpha;
- contradicted: the test the other way, adjusted likewise, below alpha;
- equivalent: both one-sided tests of equivalence within the smallest effect of interest (TOST,
  statsmodels' ttost_ind), adjusted likewise, below alpha;
- not shown: none of these. "Not shown" is never "no effect": it says the runs cannot tell.

Under a sequential design (sweep --until-decided) a study looks at its claims after each block
of seeds, up to the cap; alpha is split equally over the planned looks (Bonferroni over looks:
each look tests at alpha / K), so the chance that any look declares a claim supported when it is
false stays at or below alpha whatever the data (the union bound; test_report checks it by
simulation). A claim decided at a look stays decided.
"""

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats

from .errors import BadInput
from .field_stats import TooFew, improvement_interval, iqm_interval
from .results import DONE, final_average_return, linked_entry, max_average_return, read_evaluations, run_state

TESTS = ("welch", "student")
CORRECTIONS = ("holm", "bonferroni", "fdr_bh", "none")
FIGURES = ("max", "final")
SIDES = ("one", "two")
CLAIM_KEYS = ("name", "better", "than", "figure", "sided", "family", "smallest_effect")
FAMILY_KEYS = ("test", "alpha", "correction", "smallest_effect")
TOP_KEYS = ("seeds", "trees", "families", "sequential", "list")
VERDICTS = ("supported", "contradicted", "equivalent", "not shown")
POWER_TARGET = 0.8


@dataclass(frozen=True)
class Family:
    name: str
    test: str = "welch"
    alpha: float = 0.05
    correction: str = "holm"
    smallest_effect: tuple = None  # ("return", R) or ("d", D)


@dataclass(frozen=True)
class Claim:
    name: str
    better: str
    than: str
    figure: str
    sided: str
    family: str
    smallest_effect: tuple = None


@dataclass(frozen=True)
class Sequential:
    block: int
    cap: int


@dataclass
class Claims:
    seeds: list
    trees: dict  # alias -> (path, seeds or None)
    families: dict  # name -> Family
    claims: list  # [Claim]
    sequential: Sequential = None
    cells: set = field(default_factory=set)  # the design's own cells

    def family_of(self, claim):
        return self.families[claim.family]

    def smallest_effect(self, claim):
        return claim.smallest_effect or self.family_of(claim).smallest_effect

    def cell_seeds(self, cell, extra=()):
        """The seeds a cell's verdicts read: a tree's declared ones for TREE/cell, else the claims'."""
        alias = cell.split("/", 1)[0] if "/" in cell else None
        if alias and self.trees[alias][1] is not None:
            return list(self.trees[alias][1])
        return sorted(set(self.seeds) | set(extra))


def _effect(value, where, fail):
    if not isinstance(value, dict) or len(value) != 1 or next(iter(value)) not in ("return", "d"):
        fail(where, "expected {return: R} or {d: D}, R or D > 0")
    kind, size = next(iter(value.items()))
    if isinstance(size, bool) or not isinstance(size, (int, float)) or not math.isfinite(size) or size <= 0:
        fail(f"{where}.{kind}", f"must be a number > 0, got {size!r}")
    return (kind, float(size))


def parse_claims(data, source, design_cells, design_seeds, folder):
    """Claims of an experiment file's `claims:` (the parsed YAML), checked against the design's
    cells (run names without _s<seed>); BadInput naming the claim and the field."""
    def fail(where, message):
        raise BadInput(f"{source}: claims.{where}: {message}")

    if not isinstance(data, dict):
        fail("", f"expected a mapping with keys {', '.join(TOP_KEYS)}")
    for key in data:
        if key not in TOP_KEYS:
            fail(key, f"unknown key (allowed: {', '.join(TOP_KEYS)})")
    seeds = data.get("seeds", design_seeds)
    if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) and s >= 0 for s in seeds):
        fail("seeds", f"expected a list of run seeds, got {seeds!r}")
    trees = {}
    for alias, tree in (data.get("trees") or {}).items():
        if not isinstance(tree, dict) or "path" not in tree or set(tree) - {"path", "seeds"}:
            fail(f"trees.{alias}", "expected {path: FOLDER, seeds: [..]} (seeds optional)")
        path = Path(folder or ".") / str(tree["path"])
        if not path.is_dir():
            fail(f"trees.{alias}.path", f"{path} is not a folder")
        trees[str(alias)] = (path, tree.get("seeds"))
    families = {}
    raw_families = data.get("families")
    if not isinstance(raw_families, dict) or not raw_families:
        fail("families", "required: a mapping of family name to {test, alpha, correction, smallest_effect}")
    for name, spec in raw_families.items():
        where = f"families.{name}"
        spec = spec or {}
        if not isinstance(spec, dict):
            fail(where, f"expected a mapping with keys {', '.join(FAMILY_KEYS)}")
        for key in spec:
            if key not in FAMILY_KEYS:
                fail(f"{where}.{key}", f"unknown key (allowed: {', '.join(FAMILY_KEYS)})")
        test = spec.get("test", "welch")
        if test not in TESTS:
            fail(f"{where}.test", f"'{test}' (allowed: {', '.join(TESTS)})")
        alpha = spec.get("alpha", 0.05)
        if isinstance(alpha, bool) or not isinstance(alpha, (int, float)) or not 0 < alpha < 1:
            fail(f"{where}.alpha", f"must be in (0, 1), got {alpha!r}")
        correction = spec.get("correction", "holm")
        if correction not in CORRECTIONS:
            fail(f"{where}.correction", f"'{correction}' (allowed: {', '.join(CORRECTIONS)})")
        effect = _effect(spec["smallest_effect"], f"{where}.smallest_effect", fail) if "smallest_effect" in spec else None
        families[str(name)] = Family(str(name), test, float(alpha), correction, effect)
    sequential = None
    if "sequential" in data:
        spec = data["sequential"]
        if not isinstance(spec, dict) or set(spec) != {"block", "cap"}:
            fail("sequential", "expected {block: B, cap: C}")
        block, cap = spec["block"], spec["cap"]
        if isinstance(block, bool) or not isinstance(block, int) or block < 1:
            fail("sequential.block", f"must be an integer >= 1, got {block!r}")
        if isinstance(cap, bool) or not isinstance(cap, int) or cap < len(seeds):
            fail("sequential.cap", f"must be an integer >= the {len(seeds)} seeds already there, got {cap!r}")
        sequential = Sequential(block, cap)
    raw = data.get("list")
    if not isinstance(raw, list) or not raw:
        fail("list", "required: a list of claims {name, better, than, figure, sided, family}")
    claims, names = [], set()
    for i, item in enumerate(raw):
        label = item.get("name", f"[{i}]") if isinstance(item, dict) else f"[{i}]"
        where = f"list.{label}"
        if not isinstance(item, dict):
            fail(f"list[{i}]", "expected a mapping {name, better, than, figure, sided, family}")
        for key in item:
            if key not in CLAIM_KEYS:
                fail(f"{where}.{key}", f"unknown key (allowed: {', '.join(CLAIM_KEYS)})")
        for key in ("name", "better", "than", "family"):
            if key not in item:
                fail(f"{where}.{key}", "required")
        name = str(item["name"])
        if name in names:
            fail(f"{where}.name", "two claims have this name; give each its own")
        names.add(name)
        for side in ("better", "than"):
            cell = str(item[side])
            if "/" in cell:
                alias, own = cell.split("/", 1)
                if alias not in trees:
                    fail(f"{where}.{side}", f"'{cell}': no tree '{alias}' (trees: {', '.join(trees) or 'none'})")
                if not any(trees[alias][0].glob(f"{own}_s*")):
                    fail(f"{where}.{side}", f"'{cell}': {trees[alias][0]} has no runs of cell {own}")
            elif cell not in design_cells:
                fail(f"{where}.{side}", f"'{cell}' is not a cell of the design (cells: {', '.join(sorted(design_cells))})")
        if item["better"] == item["than"]:
            fail(f"{where}.than", "the same cell as better")
        figure = item.get("figure", "max")
        if figure not in FIGURES:
            fail(f"{where}.figure", f"'{figure}' (allowed: {', '.join(FIGURES)})")
        sided = item.get("sided", "one")
        if sided not in SIDES:
            fail(f"{where}.sided", f"'{sided}' (allowed: {', '.join(SIDES)})")
        family = str(item["family"])
        if family not in families:
            fail(f"{where}.family", f"'{family}' is not a family (families: {', '.join(families)})")
        effect = _effect(item["smallest_effect"], f"{where}.smallest_effect", fail) if "smallest_effect" in item else None
        claims.append(Claim(name, str(item["better"]), str(item["than"]), figure, sided, family, effect))
    return Claims(list(seeds), trees, families, claims, sequential, set(design_cells))


def cell_figures(claims, tree, cell, figure, extra_seeds=()):
    """{seed: figure} of the COMPLETE runs of `cell` at its seeds (a run not there is left out)."""
    if "/" in cell:
        alias, name = cell.split("/", 1)
        root = claims.trees[alias][0]
    else:
        root, name = Path(tree), cell
    values = {}
    for seed in claims.cell_seeds(cell, extra_seeds):
        folder = Path(root) / f"{name}_s{seed}"
        if folder.is_dir() and run_state(folder) == DONE:
            linked = linked_entry(folder)
            if linked:  # a verdict never rests on a file from outside the run
                raise BadInput(f"{linked} is a symbolic link; a run folder's files are its own")
            evaluations = read_evaluations(folder)
            value = max_average_return(evaluations) if figure == "max" else final_average_return(evaluations)
            if math.isfinite(value):
                values[seed] = value
    return values


def one_sided_p(x, y, test, greater=True):
    """p of the one-sided test that mean(x) > mean(y) (or <), Welch's or Student's."""
    if len(x) < 2 or len(y) < 2:
        return math.nan
    result = stats.ttest_ind(x, y, equal_var=(test == "student"), alternative="greater" if greater else "less")
    return float(result.pvalue) if math.isfinite(result.pvalue) else math.nan


def two_sided_p(x, y, test):
    if len(x) < 2 or len(y) < 2:
        return math.nan
    result = stats.ttest_ind(x, y, equal_var=(test == "student"))
    return float(result.pvalue) if math.isfinite(result.pvalue) else math.nan


def pooled_sd(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    return math.sqrt(((len(x) - 1) * x.var(ddof=1) + (len(y) - 1) * y.var(ddof=1)) / (len(x) + len(y) - 2))


def tost_p(x, y, bound, test):
    """p of equivalence within (-bound, bound) in return units (statsmodels' ttost_ind)."""
    from statsmodels.stats.weightstats import ttost_ind
    if len(x) < 2 or len(y) < 2 or not bound > 0:
        return math.nan
    p, _, _ = ttost_ind(np.asarray(x, float), np.asarray(y, float), -bound, bound,
                        usevar="unequal" if test == "welch" else "pooled")
    return float(p)


def adjusted(pvalues, method, alpha):
    """The family's p-values adjusted by `method` (statsmodels' multipletests); nan stays nan and
    takes no part."""
    from statsmodels.stats.multitest import multipletests
    finite = [i for i, p in enumerate(pvalues) if math.isfinite(p)]
    out = [math.nan] * len(pvalues)
    if not finite:
        return out
    if method == "none" or len(finite) == 1:  # a family of one: every correction leaves its p as it is
        for i in finite:
            out[i] = pvalues[i]
        return out
    _, corrected, _, _ = multipletests([pvalues[i] for i in finite], alpha=alpha, method=method)
    for i, p in zip(finite, corrected):
        out[i] = float(p)
    return out


@dataclass
class Verdict:
    claim: Claim
    n_better: int
    n_than: int
    mean_better: float
    mean_than: float
    p: float  # the declared direction's (one- or two-sided) raw p
    p_adjusted: float
    p_reverse_adjusted: float
    p_equivalence_adjusted: float
    welch_p: float  # Welch's two-sided p, beside whatever the family tests with
    student_p: float
    alpha: float
    verdict: str
    improvement: str  # P(X > Y) [95%]
    iqm_better: str
    iqm_than: str
    power: float  # at the smallest effect of interest
    seeds_needed: float  # a side, for 80% power at it


def _interval_text(function, *args):
    try:
        return function(*args).text(2 if function is improvement_interval else 1)
    except TooFew as e:
        return f"not computed ({e})"


def power_at(effect, sd, n_better, n_than, alpha, sided):
    """(power, seeds a side for 80% power) of the family's test at the smallest effect of interest
    (statsmodels' TTestIndPower, Student's noncentral t)."""
    from statsmodels.stats.power import TTestIndPower
    if effect is None or n_better < 2 or n_than < 2:
        return math.nan, math.nan
    kind, size = effect
    d = size if kind == "d" else (size / sd if sd > 0 else math.inf)
    if not math.isfinite(d):
        return 1.0, 2
    alternative = "larger" if sided == "one" else "two-sided"
    analysis = TTestIndPower()
    with warnings.catch_warnings():  # scipy's noncentral t and statsmodels' root search warn on the way
        warnings.simplefilter("ignore")
        return _power_and_seeds(analysis, d, n_better, n_than, alpha, alternative)


def _power_and_seeds(analysis, d, n_better, n_than, alpha, alternative):
    power = float(analysis.power(effect_size=d, nobs1=n_better, ratio=n_than / n_better, alpha=alpha,
                                 alternative=alternative))
    try:
        needed = float(analysis.solve_power(effect_size=d, power=POWER_TARGET, alpha=alpha, ratio=1.0,
                                            alternative=alternative))
        needed = max(2, math.ceil(needed))
    except Exception:  # no solution in statsmodels' bracket
        needed = math.inf
    return power, needed


@dataclass
class Decision:
    """A claim's verdict at one look, and the p-values it rests on."""
    claim: Claim
    a: list  # the better cell's figures
    b: list
    p: float
    p_adjusted: float
    p_reverse_adjusted: float
    p_equivalence_adjusted: float
    alpha: float
    verdict: str


def decide(rows, family, alpha):
    """[Decision] of one family's claims at `alpha`; rows are (claim, a, b, bound), bound the
    smallest effect of interest in return units (nan: none declared)."""
    found = []
    for claim, a, b, bound in rows:
        if claim.sided == "one":
            p, reverse = one_sided_p(a, b, family.test, True), one_sided_p(a, b, family.test, False)
        else:
            p = reverse = two_sided_p(a, b, family.test)
        found.append((claim, a, b, p, reverse, tost_p(a, b, bound, family.test) if math.isfinite(bound) else math.nan))
    p_adj = adjusted([f[3] for f in found], family.correction, alpha)
    reverse_adj = adjusted([f[4] for f in found], family.correction, alpha)
    equivalence_adj = adjusted([f[5] for f in found], family.correction, alpha)
    out = []
    for (claim, a, b, p, _, _), pa, ra, ea in zip(found, p_adj, reverse_adj, equivalence_adj):
        ahead = bool(a) and bool(b) and np.mean(a) > np.mean(b)
        if pa < alpha and (claim.sided == "one" or ahead):
            verdict = "supported"
        elif ra < alpha and (claim.sided == "one" or not ahead):
            verdict = "contradicted"
        elif ea < alpha:
            verdict = "equivalent"
        else:
            verdict = "not shown"
        out.append(Decision(claim, a, b, p, pa, ra, ea, alpha, verdict))
    return out


def verdicts(claims, tree, alpha_share=1.0, extra_seeds=()):
    """[Verdict] of every claim from the runs in `tree`; each family tests at alpha x alpha_share
    (1 / the planned looks under a sequential design), its p-values adjusted over the family."""
    out = []
    for name, family in claims.families.items():
        rows = []
        for claim in (c for c in claims.claims if c.family == name):
            a = list(cell_figures(claims, tree, claim.better, claim.figure, extra_seeds).values())
            b = list(cell_figures(claims, tree, claim.than, claim.figure, extra_seeds).values())
            effect = claims.smallest_effect(claim)
            sd = pooled_sd(a, b) if len(a) >= 2 and len(b) >= 2 else math.nan
            bound = (effect[1] if effect[0] == "return" else effect[1] * sd) if effect else math.nan
            rows.append((claim, a, b, bound))
        for d in decide(rows, family, family.alpha * alpha_share):
            a, b = d.a, d.b
            effect = claims.smallest_effect(d.claim)
            sd = pooled_sd(a, b) if len(a) >= 2 and len(b) >= 2 else math.nan
            power, needed = power_at(effect, sd, len(a), len(b), d.alpha, d.claim.sided)
            out.append(Verdict(d.claim, len(a), len(b), float(np.mean(a)) if a else math.nan,
                               float(np.mean(b)) if b else math.nan, d.p, d.p_adjusted, d.p_reverse_adjusted,
                               d.p_equivalence_adjusted, two_sided_p(a, b, "welch"), two_sided_p(a, b, "student"),
                               d.alpha, d.verdict, _interval_text(improvement_interval, a, b),
                               _interval_text(iqm_interval, a), _interval_text(iqm_interval, b), power, needed))
    order = {c.name: i for i, c in enumerate(claims.claims)}
    return sorted(out, key=lambda v: order[v.claim.name])


def _p(value):
    return "-" if not math.isfinite(value) else (f"{value:.3f}" if value >= 0.001 else f"{value:.1e}")


def effect_text(effect):
    return "none declared" if effect is None else (f"{effect[1]:g} return" if effect[0] == "return" else f"d = {effect[1]:g}")


def verdicts_markdown(claims, found, title, look=None):
    """verdicts.md: the table of every declared claim, then how each family tests."""
    lines = [f"# {title}", "",
             "Written by the report from the declared claims (the experiment file's `claims:`) and the COMPLETE "
             "runs; nothing here is by hand. `supported` / `contradicted`: the declared test, its p adjusted over "
             "the family, below alpha in the declared direction / the other way; `equivalent`: both one-sided "
             "tests of equivalence within the smallest effect of interest (TOST) below alpha; `not shown`: the "
             "runs cannot tell, which is not evidence of no effect.", ""]
    if look:
        lines += [look, ""]
    lines += ["| claim | better > than | figure | sided | seeds | means | p | adjusted p | alpha | verdict | "
              "Welch p (two-sided) | Student p (two-sided) | P(X > Y) [95%] | IQM better [95%] | IQM than [95%] | "
              "power at the smallest effect | seeds a side for 80% |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for v in found:
        c = v.claim
        needed = "-" if not math.isfinite(v.seeds_needed) and math.isnan(v.seeds_needed) else (
            "more than any" if math.isinf(v.seeds_needed) else f"{v.seeds_needed:.0f}")
        power = "-" if not math.isfinite(v.power) else f"{v.power:.2f}"
        lines.append(f"| {c.name} | {c.better} > {c.than} | {c.figure} | {c.sided} | {v.n_better} + {v.n_than} | "
                     f"{v.mean_better:.1f} / {v.mean_than:.1f} | {_p(v.p)} | {_p(v.p_adjusted)} | {v.alpha:.4g} | "
                     f"**{v.verdict}** | {_p(v.welch_p)} | {_p(v.student_p)} | {v.improvement} | {v.iqm_better} | "
                     f"{v.iqm_than} | {power} | {needed} |")
    lines += ["", "| family | test | alpha | correction | smallest effect of interest | claims |", "|---|---|---|---|---|---|"]
    for name, f in claims.families.items():
        members = [v.claim.name for v in found if v.claim.family == name]
        lines.append(f"| {name} | {f.test} | {f.alpha:g} | {f.correction} | {effect_text(f.smallest_effect)} | "
                     f"{len(members)} |")
    counts = {k: sum(v.verdict == k for v in found) for k in VERDICTS}
    lines += ["", "Verdicts: " + ", ".join(f"{n} {k}" for k, n in counts.items()) + f" of {len(found)} claims.", ""]
    return "\n".join(lines)


def planned_looks(claims):
    """The looks a sequential design plans: the seeds there now, then a block at a time to the cap."""
    if claims.sequential is None:
        return 1
    start = len(claims.seeds)
    return 1 + math.ceil(max(0, claims.sequential.cap - start) / claims.sequential.block)


def looks_path(tree, experiment_name):
    """Where sweep --until-decided records its looks: TREE/looks/<experiment>.yaml."""
    return Path(tree) / "looks" / f"{experiment_name}.yaml"


def read_looks(tree, experiment_name):
    import yaml
    path = looks_path(tree, experiment_name)
    if not path.is_file():
        return []
    looks = yaml.safe_load(path.read_text()) or []
    if not isinstance(looks, list):
        raise BadInput(f"{path}: expected a list of looks")
    return looks


def current_verdicts(claims, tree, experiment_name, added=None):
    """(verdicts, looks) at the tree's latest look: with a sequential design each family tests at
    alpha / the planned looks, over the declared seeds and `added` (default: those the last
    recorded look added); a claim decided at an earlier look keeps that look's verdict."""
    looks = read_looks(tree, experiment_name) if claims.sequential else []
    if added is None:
        added = looks[-1]["added"] if looks else []
    share = 1.0 / planned_looks(claims)
    found = verdicts(claims, tree, share, added)
    decided = {}
    for look in looks:
        if sorted(look.get("added", [])) == sorted(added):
            continue  # this look itself, recorded before
        for name, entry in (look.get("verdicts") or {}).items():
            if name not in decided and entry.get("verdict") != "not shown":
                decided[name] = (look["look"], entry["verdict"])
    for v in found:
        if v.claim.name in decided:
            v.verdict = f"{decided[v.claim.name][1]} (at look {decided[v.claim.name][0]})"
    return found, looks


def write_verdicts(experiments, tree, path):
    """verdicts.md of the experiments' claims over the runs in `tree`, a section per experiment
    file, at `path`; returns every Verdict."""
    sections, every = [], []
    for experiment in experiments:
        claims = experiment.claims
        found, looks = current_verdicts(claims, tree, experiment.name)
        look = None
        if claims.sequential:
            look = (f"Sequential design: blocks of {claims.sequential.block} seeds up to {claims.sequential.cap} a "
                    f"cell, {planned_looks(claims)} planned looks, alpha split equally over them (each look tests at "
                    f"alpha / {planned_looks(claims)}); looks recorded so far: {len(looks)} "
                    f"(looks/{experiment.name}.yaml).")
        sections.append(verdicts_markdown(claims, found, f"Verdicts of {experiment.source}", look))
        every += found
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(sections))
    return every

"""The field's statistics beside the paper's t-tests, each from scipy:

- the interquartile mean (IQM) of a cell's runs with a 95% percentile bootstrap interval (Agarwal
  et al., "Deep RL at the edge of the statistical precipice", NeurIPS 2021, and its rliable
  library: a stratified bootstrap, which with one task per cell is the bootstrap over the cell's
  runs);
- the probability of improvement P(X > Y), the Mann-Whitney U statistic over n * m (ties count
  half), with a 95% bootstrap interval that resamples each side's runs on its own (rliable's);
- Welch's t-test (unequal variances), which Colas et al. ("How many random seeds?", 2018)
  recommend over Student's when the two sides' spreads may differ;
- Cohen's d from the pooled standard deviation, and the number of seeds per side a two-sided
  Student t-test at alpha 0.05 needs for 80% power at that effect size (the noncentral t).

Every interval needs at least MIN_INTERVAL_VALUES values a side: with two, the bootstrap's 95%
interval is only the range of the two (and the t interval's t(1) quantile is 12.7), a figure of
nothing. A function given too few values raises TooFew; the report then writes "not computed"
and why, never a number from nothing.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy import special, stats

from .stats import MIN_INTERVAL_VALUES  # the report's one rule for every interval

CONFIDENCE = 0.95
BOOTSTRAP_RESAMPLES = 10000  # scipy's default is 9999; rliable's 50000 buys no digit the report prints
BOOTSTRAP_SEED = 0  # one fixed stream: the same tree gives the same report
IQM_CUT = 0.25  # the IQM: the mean of the middle half (scipy.stats.trim_mean cuts int(0.25 n) a side)
POWER, ALPHA = 0.8, 0.05
MAX_SEEDS = 1_000_000  # the search for the seeds needed stops here


class TooFew(ValueError):
    """Too few values for the statistic; `count` is how many there were, `needed` how many it needs."""

    def __init__(self, count, needed):
        super().__init__(f"{count} value{'s' if count != 1 else ''}, {needed} needed")
        self.count, self.needed = count, needed


@dataclass(frozen=True)
class Interval:
    value: float
    low: float
    high: float

    def text(self, digits=1):
        return f"{self.value:.{digits}f} [{self.low:.{digits}f}, {self.high:.{digits}f}]"


def _values(values, needed):
    values = np.asarray([float(v) for v in values if math.isfinite(v)])
    if len(values) < needed:
        raise TooFew(len(values), needed)
    return values


def iqm(values):
    """The interquartile mean: scipy.stats.trim_mean cutting a quarter each side (nothing is cut
    below 4 values, so the IQM of 3 runs is their mean)."""
    return float(stats.trim_mean(_values(values, 1), IQM_CUT))


def _iqm_along(x, axis=-1):
    return stats.trim_mean(x, IQM_CUT, axis=axis)


def iqm_interval(values):
    """The IQM with its 95% percentile bootstrap interval over the values (a cell's runs)."""
    x = _values(values, MIN_INTERVAL_VALUES)
    ci = _bootstrap((x,), _iqm_along)
    return Interval(float(stats.trim_mean(x, IQM_CUT)), ci.low, ci.high)


def _improvement_along(x, y, axis=-1):
    """P(X > Y) along axis: U of x over n * m. The asymptotic method gives the same U as the exact
    one without computing the exact p-value of every resample, which is what costs."""
    u = stats.mannwhitneyu(x, y, axis=axis, method="asymptotic").statistic
    return u / (x.shape[axis] * y.shape[axis])


def probability_of_improvement(x, y):
    """P(X > Y) + P(X = Y) / 2 for a run X of one side and a run Y of the other."""
    return float(_improvement_along(_values(x, 1), _values(y, 1)))


def improvement_interval(x, y):
    """P(X > Y) with its 95% bootstrap interval, each side's runs resampled on their own."""
    a, b = _values(x, MIN_INTERVAL_VALUES), _values(y, MIN_INTERVAL_VALUES)
    ci = _bootstrap((a, b), _improvement_along)
    return Interval(float(_improvement_along(a, b)), ci.low, ci.high)


def _bootstrap(samples, statistic):
    result = stats.bootstrap(samples, statistic, vectorized=True, n_resamples=BOOTSTRAP_RESAMPLES,
                             confidence_level=CONFIDENCE, method="percentile", random_state=BOOTSTRAP_SEED)
    return Interval(math.nan, float(result.confidence_interval.low), float(result.confidence_interval.high))


@dataclass(frozen=True)
class WelchTest:
    t: float
    df: float  # Welch-Satterthwaite, fractional
    p: float

    def text(self):
        return f"t({self.df:.1f})={self.t:.2f}; p={self.p:.1e}"


class NoSpread(ValueError):
    """Every value of each side is equal: a variance-based statistic has nothing to divide by."""


def welch_t_test(a, b):
    """Two-sided Welch t-test (scipy.stats.ttest_ind, equal_var=False); the sign of t is that of
    mean(a) - mean(b). At least 2 values a side; NoSpread when both sides are constant (scipy
    would give nan and a warning)."""
    x, y = _values(a, 2), _values(b, 2)
    if np.ptp(x) == 0 and np.ptp(y) == 0:
        raise NoSpread("every run of each side has the same figure")
    result = stats.ttest_ind(x, y, equal_var=False)
    df = getattr(result, "df", None)  # scipy >= 1.11 returns it; Debian's 1.10 does not
    if df is None:  # the Welch-Satterthwaite df that scipy's p-value used
        vx, vy = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
        df = (vx + vy) ** 2 / (vx ** 2 / (len(x) - 1) + vy ** 2 / (len(y) - 1))
    return WelchTest(float(result.statistic), float(df), float(result.pvalue))


def cohens_d(a, b):
    """(mean(a) - mean(b)) / the pooled standard deviation; at least 2 values a side; inf (with
    the sign of the difference) when both sides are constant and differ, NoSpread when they are
    constant and equal."""
    x, y = _values(a, 2), _values(b, 2)
    pooled = math.sqrt(((len(x) - 1) * x.var(ddof=1) + (len(y) - 1) * y.var(ddof=1)) / (len(x) + len(y) - 2))
    difference = float(x.mean() - y.mean())
    if pooled == 0.0:
        if difference == 0.0:
            raise NoSpread("every run of both sides has the same figure")
        return math.copysign(math.inf, difference)
    return difference / pooled


def power(d, n, alpha=ALPHA):
    """The power of the two-sided two-sample Student t-test with n values a side when the true
    effect is d (Cohen's d): P(|T| > t crit) for T noncentral t with df 2n - 2 and noncentrality
    d sqrt(n / 2). From scipy.special.nctdtr (cdflib): the boost code behind scipy.stats.nct in
    scipy 1.10 returns nan at df 2, noncentrality 5, and aborts the process at 1e9."""
    df = 2 * n - 2
    crit = stats.t.ppf(1 - alpha / 2, df)
    nc = min(abs(d), LARGE_EFFECT) * math.sqrt(n / 2)
    return float(1.0 - special.nctdtr(df, nc, crit) + special.nctdtr(df, nc, -crit))


# Power grows with |d|, and at d = 50 two seeds a side already give a power of 1 to double
# precision, so a larger d is computed as 50 (cdflib gives nan near d = 1e9).
LARGE_EFFECT = 50.0


def seeds_needed(d, target=POWER, alpha=ALPHA):
    """The fewest seeds per side (at least 2) for which power(d, n) >= target; math.inf when d is
    0 (no number of seeds finds a difference that is not there) or when more than MAX_SEEDS would
    be needed. Power grows with n, so n doubles until it is enough and a bisection finds the
    first n that is."""
    if math.isnan(d) or d == 0:
        return math.inf
    if math.isinf(d) or power(d, 2, alpha) >= target:
        return 2
    low, high = 2, 4  # power(low) < target
    while power(d, high, alpha) < target:
        if high >= MAX_SEEDS:
            return math.inf
        low, high = high, min(2 * high, MAX_SEEDS)
    while high - low > 1:
        middle = (low + high) // 2
        if power(d, middle, alpha) >= target:
            high = middle
        else:
            low = middle
    return high


def fraction_above(values, thresholds):
    """The performance profile of runs: for each threshold, the fraction of the values above it."""
    values = np.asarray([float(v) for v in values if math.isfinite(v)])
    if len(values) == 0:
        raise TooFew(0, 1)
    return [float(np.mean(values > t)) for t in thresholds]

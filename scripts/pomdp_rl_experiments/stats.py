"""The statistics of the paper's tables: two-sided two-sample Student t-tests, 95% confidence
intervals, and the significance labels of its bar charts."""

import math
from dataclasses import dataclass

from scipy import stats

SIGNIFICANCE = 0.05  # the paper's threshold: p < 0.05


@dataclass(frozen=True)
class TTest:
    t: float
    df: int
    p: float

    @property
    def defined(self):
        return math.isfinite(self.p)

    @property
    def significant(self):
        return self.defined and self.p < SIGNIFICANCE

    def text(self):
        """The paper's format, t(df)=t-value; p=p-value, or n/a when there is nothing to test."""
        if not self.defined:
            return "n/a"
        return f"t({self.df})={self.t:.2f}; p={self.p:.1e}"


def student_t_test(a, b):
    """Two-sided two-sample t-test with pooled variance (Student's), the paper's test: its df is
    n_a + n_b - 2 (t(4) for 3 against 3 seeds, t(30) for 16 against 16 tasks). The sign of t is
    that of mean(a) - mean(b). t comes from the pooled variance itself rather than from
    scipy.stats.ttest_ind, which warns when one side has a single value (its own variance divides
    by n - 1 = 0) even though the pooled variance is defined."""
    a, b = [float(x) for x in a], [float(x) for x in b]
    df = len(a) + len(b) - 2
    if len(a) < 1 or len(b) < 1 or df < 1:
        return TTest(math.nan, max(df, 0), math.nan)
    difference = sum(a) / len(a) - sum(b) / len(b)
    pooled = _pooled_variance(a, b)
    if pooled == 0.0:
        # Every value of each side equal: no spread to test against.
        if difference == 0.0:
            return TTest(math.nan, df, math.nan)
        return TTest(math.copysign(math.inf, difference), df, 0.0)
    t = difference / math.sqrt(pooled * (1.0 / len(a) + 1.0 / len(b)))
    return TTest(t, df, float(2.0 * stats.t.sf(abs(t), df)))


def _pooled_variance(a, b):
    def squares(x):
        m = sum(x) / len(x)
        return sum((v - m) ** 2 for v in x)
    return (squares(a) + squares(b)) / (len(a) + len(b) - 2)


# The fewest values an interval is computed from: from two, the 95% t interval uses t(1)'s
# quantile, 12.7 standard errors each side, and says nothing.
MIN_INTERVAL_VALUES = 3


def mean_ci95(values):
    """(mean, half width of the 95% confidence interval from the t distribution); the half width
    is nan for fewer than MIN_INTERVAL_VALUES values."""
    values = [float(v) for v in values]
    n = len(values)
    if n == 0:
        return math.nan, math.nan
    mean = sum(values) / n
    if n < MIN_INTERVAL_VALUES:
        return mean, math.nan
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return mean, float(stats.t.ppf(0.975, n - 1)) * sd / math.sqrt(n)


def stars(p):
    """The bar charts' labels: ns p > 0.05, * p <= 0.05, ** <= 0.01, *** <= 0.001, **** <= 0.0001."""
    if not math.isfinite(p) or p > 0.05:
        return "ns"
    for label, bound in (("****", 1e-4), ("***", 1e-3), ("**", 1e-2)):
        if p <= bound:
            return label
    return "*"

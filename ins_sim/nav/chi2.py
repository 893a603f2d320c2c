"""The chi^2 distribution of an integer number of degrees of freedom: its distribution
function and quantiles, for the filter's innovation gate (nav.aided) and the consistency
bands (analysis.consistency), without a statistics library at run time.

P(chi^2_k <= x) is the regularised lower incomplete gamma function P(k/2, x/2), summed by
its series P(a, z) = z^a e^-z / Gamma(a + 1) * sum_n z^n / ((a + 1)...(a + n))
(Abramowitz and Stegun, *Handbook of Mathematical Functions*, 1964, eqs. 6.5.29 and 26.4.19),
in logarithms so that large k and x do not overflow; the quantile by bisection to 1e-12.
"""

import math

MAX_TERMS = 100_000


def chi2_cdf(x, dof):
    """P(chi^2 with ``dof`` degrees of freedom <= x)."""
    if x <= 0.0:
        return 0.0
    a = 0.5 * dof
    z = 0.5 * x
    term = 1.0
    total = 1.0
    for n in range(1, MAX_TERMS):
        term *= z / (a + n)
        total += term
        if term < total * 1e-17:
            break
    log_p = a * math.log(z) - z - math.lgamma(a + 1.0) + math.log(total)
    return min(1.0, math.exp(log_p))


def chi2_quantile(p, dof):
    """The x with chi2_cdf(x, dof) = p, for 0 < p < 1."""
    if not 0.0 < p < 1.0:
        raise ValueError(f"a probability in (0, 1) is needed, found {p}")
    low, high = 0.0, float(dof) + 10.0 * math.sqrt(2.0 * dof) + 50.0
    while chi2_cdf(high, dof) < p:
        high *= 2.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        if chi2_cdf(mid, dof) < p:
            low = mid
        else:
            high = mid
        if high - low < 1e-12 * max(1.0, high):
            break
    return 0.5 * (low + high)

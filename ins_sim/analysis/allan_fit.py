"""The Allan deviation of a sensor channel with its confidence interval, the curve the
sensor-error model predicts, and the model's terms fitted back to the measured curve.

Overlapping Allan deviation: analysis.allan.allan_deviation, at cluster sizes m spaced
CLUSTERS_PER_DECADE per decade up to a tenth of the record. Confidence interval of each
point: sigma (1 -+ d), d = 1/sqrt(2 (K - 1)), K = floor(n/m) the number of independent
clusters (IEEE Std 952-1997 annex C; El-Sheimy, Hou and Niu, IEEE Trans. Instrum. Meas.
57(1), 2008, eq. 11), about one standard error.

The model's Allan variance is the sum of its independent terms (analysis.allan):

    sigma^2(tau) = q^2/(4 tau^2) + N^2/tau + sigma_m^2 G(tau/T) + K^2 tau/3

quantisation of the increments with the remainder carried (an angle error uniform within
+-q/2, independent from sample to sample: (1 + 4 + 1) q^2/12 over 2 tau^2; IEEE 952's
3 Q^2/tau^2 with Q = q/sqrt(12)), white noise N (slope -1/2), the first-order Gauss-Markov
bias of steady sigma_m and correlation time T (analysis.allan.markov_deviation, peaking at
about 0.62 sigma_m near tau = 1.9 T: the bias-instability hump), and the random walk K (slope
+1/2). The fit: for each T of a log-spaced grid, the non-negative weighted least squares of
the four coefficients (each point weighted by 1/d^2 on the relative residual), exact by trying
every subset of active coefficients; the T of the smallest residual wins, refined on a finer
grid between its neighbours.

A term the data do not support is "not detected": one whose fitted coefficient lies within
DETECTION_SE standard errors of zero (its confidence interval reaches zero). The standard
errors are those of weighted least squares, (J^T J)^-1 s^2 (Bar-Shalom, Li and Kirubarajan
2001, section 3.4), J the weighted design of the active coefficients (with the derivative in
ln T of the Markov term's when it is active, T being fitted too), s^2 the larger of the
residuals' mean square and RESIDUAL_VARIANCE, the variance a point's weighted relative residual
has when the curve is off by its confidence half-width d (the variance's relative error 2d,
weighted by 1/d). The weakest undetected term is dropped and the rest fitted again, until
every remaining term is detected. Neighbouring points of the curve are correlated (the
overlapping clusters share samples), so the errors are not independent and the bound is set
wider than a normal law would ask: in a Monte Carlo of white noise alone (60 records of 30 min
at 100 Hz, one fit each), a spurious quantisation term passed 2 standard errors in 8 % of the
records, 3 in 2 % and 4 in none; tests/test_allan.py checks that none does in other records.
"""

import itertools
from dataclasses import dataclass

import numpy as np

from ins_sim.analysis.allan import allan_deviation, markov_deviation

CLUSTERS_PER_DECADE = 8
MIN_CLUSTERS = 10
"""The longest tau keeps this many independent clusters (d <= 24 %)."""
TIME_GRID = 48
"""Correlation times tried by the fit, log-spaced from 2 dt to a third of the record."""
REFINE = 17
"""Correlation times tried between the best grid time's neighbours."""
TERMS = ("quantum", "white", "markov", "walk")
DETECTION_SE = 4.0
"""A fitted coefficient within this many standard errors of zero is not detected."""
RESIDUAL_VARIANCE = 4.0
"""Variance of a point's weighted relative residual when the curve is off by d (module doc)."""
LN_STEP = 1e-4
"""Step in ln T of the Markov term's numerical derivative."""


def cluster_sizes(n_samples):
    """Cluster sizes m (ints, increasing) from 1 to n_samples / MIN_CLUSTERS."""
    top = max(1, n_samples // MIN_CLUSTERS)
    count = int(np.log10(top) * CLUSTERS_PER_DECADE) + 1 if top > 1 else 1
    return np.unique(np.round(np.logspace(0, np.log10(top), count)).astype(np.int64))


@dataclass(frozen=True)
class Curve:
    """tau (s), the overlapping Allan deviation (n_tau, channels) and its relative
    confidence half-width d (n_tau,)."""

    tau_s: np.ndarray
    adev: np.ndarray
    half_width: np.ndarray


def measure(y, dt_s):
    """The Allan deviation of samples y (n, channels) of interval dt_s, with confidence."""
    y = np.asarray(y, dtype=float)
    m = cluster_sizes(len(y))
    clusters = len(y) // m
    return Curve(m * dt_s, allan_deviation(y, dt_s, m), 1.0 / np.sqrt(2.0 * (clusters - 1)))


def basis(tau_s, time_s):
    """(n_tau, 4): the Allan variance per unit coefficient of each of TERMS; the coefficients
    are q^2, N^2, sigma_m^2 and K^2 (a Markov column of zeros for time_s None)."""
    tau = np.asarray(tau_s, dtype=float)
    markov = np.zeros_like(tau) if time_s is None else markov_deviation(1.0, time_s, tau) ** 2
    return np.column_stack([1.0 / (4.0 * tau**2), 1.0 / tau, markov, tau / 3.0])


def model_deviation(coefficients, time_s, tau_s):
    """The model's Allan deviation at tau_s for coefficients (q^2, N^2, sigma_m^2, K^2)."""
    return np.sqrt(basis(tau_s, time_s) @ np.asarray(coefficients, dtype=float))


def _nonnegative_fit(a, b, allowed):
    """argmin |a x - b| over x >= 0 with x zero outside the columns ``allowed``: the best
    unconstrained fit on each subset of those columns whose solution is non-negative (exact for
    a convex problem)."""
    best, best_x = np.inf, np.zeros(a.shape[1])
    for size in range(1, len(allowed) + 1):
        for subset in itertools.combinations(allowed, size):
            x_sub, *_ = np.linalg.lstsq(a[:, subset], b, rcond=None)
            if np.any(x_sub < 0.0):
                continue
            x = np.zeros(a.shape[1])
            x[list(subset)] = x_sub
            residual = float(np.sum((a @ x - b) ** 2))
            if residual < best:
                best, best_x = residual, x
    return best_x, best


@dataclass(frozen=True)
class Fit:
    """Fitted terms of one channel, in the channel's units: q (quantum of the increment, units
    times s), N (units sqrt(s)), sigma_m (units), T (s, None without a Markov term), K (units
    per sqrt(s)); ``detected``, a fit's {term of TERMS: detected} (None for settings)."""

    quantum: float
    white: float
    markov_sigma: float
    markov_time_s: float | None
    walk: float
    detected: dict | None = None

    @property
    def coefficients(self):
        return (self.quantum**2, self.white**2, self.markov_sigma**2, self.walk**2)


def _weighted(curve, channel, time_s):
    """(design, weights): the basis at time_s divided by the measured variance, each row
    weighted by 1/d, and the weights 1/d (the fit's relative residuals)."""
    weight = 1.0 / curve.half_width
    measured = curve.adev[:, channel] ** 2
    return basis(curve.tau_s, time_s) / measured[:, None] * weight[:, None], weight


def _fit_with(curve, channel, times, allowed):
    """(coefficients, T, residual) of the best fit over the correlation times ``times`` (and
    none), refined between the best's neighbours, with the columns ``allowed``."""
    best = (np.inf, None, None)
    for time_s in (None, *times):
        if time_s is not None and 2 not in allowed:
            break
        a, weight = _weighted(curve, channel, time_s)
        x, residual = _nonnegative_fit(a, weight, allowed)
        if residual < best[0]:
            best = (residual, x, time_s)
    if best[2] is not None:  # refine T between the neighbours of the best on the grid
        k = int(np.searchsorted(times, best[2]))
        low, high = times[max(k - 1, 0)], times[min(k + 1, len(times) - 1)]
        for time_s in np.logspace(np.log10(low), np.log10(high), REFINE):
            a, weight = _weighted(curve, channel, time_s)
            x, residual = _nonnegative_fit(a, weight, allowed)
            if residual < best[0]:
                best = (residual, x, time_s)
    residual, x, time_s = best
    return x, (time_s if x[2] > 0.0 else None), residual


def standard_errors(curve, channel, x, time_s):
    """The standard error of each coefficient of TERMS (module doc), NaN for those not
    active (zero)."""
    a, weight = _weighted(curve, channel, time_s)
    active = np.flatnonzero(x > 0.0)
    columns = [a[:, active]]
    if time_s is not None and x[2] > 0.0:
        tau = curve.tau_s
        up = markov_deviation(1.0, time_s * np.exp(LN_STEP), tau) ** 2
        down = markov_deviation(1.0, time_s * np.exp(-LN_STEP), tau) ** 2
        d_variance = x[2] * (up - down) / (2.0 * LN_STEP)
        columns.append((d_variance / curve.adev[:, channel] ** 2 * weight)[:, None])
    design = np.column_stack(columns)
    residual = a @ x - weight
    dof = max(len(weight) - design.shape[1], 1)
    scale = max(RESIDUAL_VARIANCE, float(residual @ residual) / dof)
    covariance = scale * np.linalg.pinv(design.T @ design)
    out = np.full(len(TERMS), np.nan)
    out[active] = np.sqrt(np.diag(covariance)[: len(active)])
    return out


def fit(curve, channel, dt_s, duration_s):
    """Fit the model to one channel of a Curve, dropping the terms not detected (the
    module's docstring). A channel whose Allan deviation is zero at every tau (a log without
    errors on it: a constant reading) detects no term; the taus where it is zero are left out
    of the relative fit otherwise."""
    seen = curve.adev[:, channel] > 0.0
    if not seen.any():
        return Fit(0.0, 0.0, 0.0, None, 0.0, detected={term: False for term in TERMS})
    if not seen.all():
        curve = Curve(curve.tau_s[seen], curve.adev[seen], curve.half_width[seen])
    times = np.logspace(np.log10(2.0 * dt_s), np.log10(duration_s / 3.0), TIME_GRID)
    allowed = list(range(len(TERMS)))
    while True:
        x, time_s, _ = _fit_with(curve, channel, times, allowed)
        errors = standard_errors(curve, channel, x, time_s)
        weak = [k for k in np.flatnonzero(x > 0.0) if x[k] <= DETECTION_SE * errors[k]]
        if not weak:
            break
        allowed.remove(min(weak, key=lambda k: x[k] / errors[k]))
    return Fit(
        quantum=float(np.sqrt(x[0])),
        white=float(np.sqrt(x[1])),
        markov_sigma=float(np.sqrt(x[2])),
        markov_time_s=None if time_s is None else float(time_s),
        walk=float(np.sqrt(x[3])),
        detected={term: bool(x[k] > 0.0) for k, term in enumerate(TERMS)},
    )

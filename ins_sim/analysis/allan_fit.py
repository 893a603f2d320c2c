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


def _nonnegative_fit(a, b):
    """argmin |a x - b| over x >= 0 for few columns: the best unconstrained fit on each subset
    of columns whose solution is non-negative (exact for a convex problem)."""
    best, best_x = np.inf, np.zeros(a.shape[1])
    for size in range(1, a.shape[1] + 1):
        for subset in itertools.combinations(range(a.shape[1]), size):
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
    per sqrt(s))."""

    quantum: float
    white: float
    markov_sigma: float
    markov_time_s: float | None
    walk: float

    @property
    def coefficients(self):
        return (self.quantum**2, self.white**2, self.markov_sigma**2, self.walk**2)


def fit(curve, channel, dt_s, duration_s):
    """Fit the model to one channel of a Curve (the module's docstring). A channel whose
    Allan deviation is zero at every tau (a log without errors on it: a constant reading)
    fits no term; the taus where it is zero are left out of the relative fit otherwise."""
    measured = curve.adev[:, channel] ** 2
    seen = measured > 0.0
    if not seen.any():
        return Fit(quantum=0.0, white=0.0, markov_sigma=0.0, markov_time_s=None, walk=0.0)
    if not seen.all():
        curve = Curve(curve.tau_s[seen], curve.adev[seen], curve.half_width[seen])
        measured = measured[seen]
    weight = 1.0 / curve.half_width
    times = np.logspace(np.log10(2.0 * dt_s), np.log10(duration_s / 3.0), TIME_GRID)
    best = (np.inf, None, None)
    for time_s in (None, *times):
        a = basis(curve.tau_s, time_s) / measured[:, None] * weight[:, None]
        x, residual = _nonnegative_fit(a, weight)
        if residual < best[0]:
            best = (residual, x, time_s)
    if best[2] is not None:  # refine T between the neighbours of the best on the grid
        k = int(np.searchsorted(times, best[2]))
        low, high = times[max(k - 1, 0)], times[min(k + 1, TIME_GRID - 1)]
        for time_s in np.logspace(np.log10(low), np.log10(high), REFINE):
            a = basis(curve.tau_s, time_s) / measured[:, None] * weight[:, None]
            x, residual = _nonnegative_fit(a, weight)
            if residual < best[0]:
                best = (residual, x, time_s)
    _, x, time_s = best
    if x[2] == 0.0:
        time_s = None
    return Fit(
        quantum=float(np.sqrt(x[0])),
        white=float(np.sqrt(x[1])),
        markov_sigma=float(np.sqrt(x[2])),
        markov_time_s=None if time_s is None else float(time_s),
        walk=float(np.sqrt(x[3])),
    )

"""Is a filter consistent? The Monte Carlo tests of Bar-Shalom, Li and Kirubarajan,
*Estimation with Applications to Tracking and Navigation*, 2001, section 5.4: the averaged
normalised estimation error squared (NEES) of N runs against its chi^2 band, the averaged
normalised innovation squared (NIS) likewise, and the innovations' time autocorrelation.

For N independent runs of an n-dimensional error e with the filter's covariance P, N times
the averaged NEES mean_i e_i^T P_i^-1 e_i is chi^2(N n) when the filter is consistent, so its
two-sided band of probability p is [chi^2_{(1-p)/2}(N n), chi^2_{(1+p)/2}(N n)] / N (eq.
5.4.2-5); likewise the NIS with the measurement's dimension. Whitened innovations of a
consistent filter are white: their sample autocorrelation at a lag, over N runs and K times,
lies within +-1.96/sqrt(N K) with probability 0.95 (eq. 5.4.2-9 for large N K).
"""

import numpy as np
from scipy.stats import chi2

PROBABILITY = 0.95


def nees(errors, covariances):
    """e^T P^-1 e for errors (..., n) and covariances (..., n, n)."""
    e = np.asarray(errors, dtype=float)
    x = np.linalg.solve(np.asarray(covariances, dtype=float), e[..., None])[..., 0]
    return np.einsum("...i,...i->...", e, x)


def averaged_band(n_runs, dof, probability=PROBABILITY):
    """(low, high): the band of the average of n_runs values each chi^2(dof)."""
    total = int(n_runs) * int(dof)
    tail = 0.5 * (1.0 - probability)
    return chi2.ppf(tail, total) / n_runs, chi2.ppf(1.0 - tail, total) / n_runs


def share_inside(averaged, band):
    """The fraction of the averaged values (K,) inside the band (low, high)."""
    a = np.asarray(averaged, dtype=float)
    return float(np.mean((a >= band[0]) & (a <= band[1])))


def autocorrelation(white, lags):
    """The sample autocorrelation of whitened innovations white (N runs, K times, m) at each
    lag of ``lags``, pooled over runs and components: sum w(k) . w(k + l) over sum w(k) . w(k),
    the estimator of a zero-mean series (Box and Jenkins, Time Series Analysis, 1976, chapter
    2), NaN entries (past an update's dimension) counted as zeros. Returns (len(lags),) and
    the 95 % bound 1.96/sqrt(D), D the finite entries (N K m when all are). The Monte Carlo
    sums the same terms run by run (montecarlo.consistency.whiteness)."""
    finite = np.isfinite(np.asarray(white, dtype=float))
    w = np.where(finite, white, 0.0)
    squares = np.sum(w * w)
    rho = [float(np.sum(w[:, : w.shape[1] - lag] * w[:, lag:]) / squares) for lag in lags]
    return np.array(rho), 1.96 / np.sqrt(np.count_nonzero(finite))

"""Overlapping Allan deviation of a sensor's output, and the closed forms of the noise terms.

For samples y_k (each the mean over dt) and the integral theta_k = dt (y_0 + ... + y_{k-1}),
theta_0 = 0, the overlapping Allan variance at tau = m dt is (IEEE Std 952-1997, annex C;
El-Sheimy, Hou and Niu, "Analysis and modeling of inertial sensors using Allan variance",
IEEE Trans. Instrum. Meas. 57(1), 2008)

    sigma^2(tau) = sum_{k=0}^{N-2m} (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2
                   / (2 tau^2 (N - 2m + 1)),

N + 1 the number of integral points. Units are those of y.
"""

import numpy as np


def allan_deviation(y, dt_s, m):
    """Overlapping Allan deviation of y (n,) or (n, k) at cluster sizes m (ints); returns
    (len(m),) or (len(m), k). tau = m dt_s."""
    y = np.asarray(y, dtype=float)
    theta = np.concatenate([np.zeros((1,) + y.shape[1:]), np.cumsum(y, axis=0) * dt_s])
    n = len(theta) - 1
    out = []
    for size in np.atleast_1d(m):
        size = int(size)
        if not 1 <= size <= n // 2:
            raise ValueError(f"cluster size {size} outside [1, {n // 2}] for {n} samples")
        d = theta[2 * size :] - 2.0 * theta[size:-size] + theta[: -2 * size]
        out.append(np.sqrt((d**2).sum(axis=0) / (2.0 * (size * dt_s) ** 2 * len(d))))
    return np.array(out)


def white_deviation(density, tau_s):
    """Allan deviation of white noise of density N (units/sqrt(s)): N/sqrt(tau)."""
    return density / np.sqrt(tau_s)


def walk_deviation(density, tau_s):
    """Allan deviation of a random walk y' = K w of density K (units of y per sqrt(s)):
    K sqrt(tau/3)."""
    return density * np.sqrt(np.asarray(tau_s) / 3.0)


def markov_deviation(sigma, time_s, tau_s):
    """Allan deviation of a first-order Gauss-Markov process of steady sigma, correlation time T.

    From its autocovariance sigma^2 exp(-|t|/T): the variance of the integral over t is
    D(t) = 2 sigma^2 T (t - T (1 - exp(-t/T))), and the Allan variance of adjacent means over
    tau is (4 D(tau) - D(2 tau))/(2 tau^2).
    """
    tau_s = np.asarray(tau_s, dtype=float)

    def integral_variance(t):
        return 2.0 * sigma**2 * time_s * (t - time_s * -np.expm1(-t / time_s))

    return np.sqrt(
        (4.0 * integral_variance(tau_s) - integral_variance(2.0 * tau_s)) / (2.0 * tau_s**2)
    )

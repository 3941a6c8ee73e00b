"""Measures of one eigenvalue lambda [1/s]: log decrement, damping ratio, the round-off band.

The bottom of :mod:`bevelrotor.analysis`: functions of eigenvalue arrays only (no model), used by
:mod:`.modal`, :mod:`.damping`, :mod:`.stability` and :mod:`.critical`. The round-off band
(:func:`growth_tolerance`) is derived in :mod:`bevelrotor.analysis.stability`'s docstring.
"""

from __future__ import annotations

import numpy as np


def log_decrement(lam) -> np.ndarray:
    """delta = -2 pi Re(lambda) / |Im(lambda)| [-]; +inf for real roots (no oscillation)."""
    lam = np.asarray(lam, dtype=complex)
    w = np.abs(lam.imag)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(w > 0, -2 * np.pi * lam.real / np.where(w > 0, w, 1.0), np.inf)


def damping_ratio(lam) -> np.ndarray:
    """zeta = -Re(lambda) / |lambda| [-] (0 for lambda = 0)."""
    lam = np.asarray(lam, dtype=complex)
    mag = np.abs(lam)
    return np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), 0.0)


def log_decrement_from_zeta(zeta) -> np.ndarray:
    """delta = 2 pi zeta / sqrt(1 - zeta^2) [-] (inf for zeta >= 1): the one-DOF identity."""
    z = np.asarray(zeta, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(z) < 1, 2 * np.pi * z / np.sqrt(np.maximum(1 - z * z, 0.0)), np.inf)


NEUTRAL = 1e-9  # relative round-off band |Re lambda| / |lambda| of a simple eigenvalue
ROUNDOFF = 100.0  # safety factor on eps omega_max^2 / |lambda| (perturbation and split Jordan pairs)
OSCILLATING = 1e-6  # |Im lambda| / |lambda| above which a root oscillates (sets omega_max)


def growth_tolerance(lam) -> np.ndarray:
    """Round-off band [1/s] of each eigenvalue's real part (see the module docstring).

    Parameters
    ----------
    lam : ndarray of complex
        Eigenvalues [1/s] of one first-order system (all of them: the largest sets the scale).
    """
    lam = np.asarray(lam)
    mag = np.abs(lam)
    if mag.size == 0:
        return mag
    eps = np.finfo(float).eps
    # omega_max^2 stands for |M^-1 K|: take it from the oscillating roots only. A real root of an
    # overdamped element (an oil film at rest: lambda ~ -c/m ~ -5e9 1/s at 1 rpm) measures
    # |M^-1 C|, whose rounding moves the others by ~ eps |lambda_real| only; squaring it made the
    # band swallow modes with log decrement 10 (level1 "undamped at Q = 0" at 1 rpm).
    osc = np.abs(lam.imag) > OSCILLATING * mag
    wmax = float(mag[osc].max()) if osc.any() else float(mag.max())
    wdamp = float(mag[~osc].max()) if (~osc).any() else 0.0
    return np.maximum(
        np.maximum(NEUTRAL * mag, ROUNDOFF * eps * wdamp),
        ROUNDOFF * eps * wmax**2 / np.maximum(mag, 1e-300),
    )

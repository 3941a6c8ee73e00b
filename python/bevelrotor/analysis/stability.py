"""Stability threshold speed on speed-dependent (oil-film) bearings.

Definition: the threshold speed is the lowest rotor-1 speed in the searched range at which the
largest real part of the flexible eigenvalues turns positive, with every bearing's coefficients
re-evaluated at its own rotor's speed (tilting pads condensed synchronously).

Undamped modes (axial and torsional modes carry no damping at all; shaft modes with nodes at the
bearings hardly any) sit exactly on the imaginary axis, where rounding puts their real parts at
+-eps-level values; rigid-body modes that do not decouple exactly (a free lateral mode coupled by
gyroscopics, a 1e-3 N/m spring, a 1e20 N/m penalty) are 2x2 Jordan blocks at zero that rounding
splits into lambda ~ +-sqrt(eps) omega_max. Neither is growth. A mode counts as growing only when
its real part leaves the round-off band

    tol_k = max(NEUTRAL |lambda_k|, ROUNDOFF eps omega_max^2 / |lambda_k|, ROUNDOFF eps sigma_max),

where omega_max = max |lambda| over the oscillating roots (|Im| > 1e-6 |lambda|: ~ sqrt of the
norm of M^-1 K): a first-order perturbation of lambda_k by a relative eps of the matrices moves
it by ~ eps omega_max^2 / |lambda_k| (delta lambda = phi^T dK phi / (2 lambda phi^T M phi)), which
is also the size of a split Jordan pair; sigma_max = max |lambda| over the real roots (an
overdamped film, lambda ~ -c/m: the norm of M^-1 C, whose rounding moves a root by
~ eps sigma_max). Squaring sigma_max instead (the spectral radius as omega_max) put the band at
1 rpm on the films at 8e5 1/s, every mode "neutral" there. Inside the band a mode is *neutral* ("neutrally
stable"); the search runs on the instability index g = max_k (Re(lambda_k) - tol_k) / |lambda_k|,
continuous in speed: a sign change is bracketed on a grid and refined by Brent's method to
``xtol`` (default 0.01 rad/s, about 0.1 rpm, inside the 1 rpm requirement).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from bevelrotor.analysis.eigenvalue_measures import NEUTRAL, ROUNDOFF, growth_tolerance  # noqa: F401 (re-exported)
from bevelrotor.analysis.modal import eigenvalues as _sync_eigenvalues
from bevelrotor.analysis.modal import modes as _sync_modes


def eigenvalues(model, speed: float) -> np.ndarray:
    """Flexible eigenvalues at ``speed``: synchronous pad condensation (the paper's), or each mode's
    own eigenvalue for tilting pads with ``condensation = "whirl"`` (:mod:`.pad_whirl`)."""
    from bevelrotor.analysis import pad_whirl

    if pad_whirl.uses_whirl(model):
        lam = pad_whirl.whirl_modes(model, speed).eigenvalues
        osc = lam[lam.imag > 0]
        return np.r_[lam, np.conj(osc)]
    return _sync_eigenvalues(model, speed)


def modes(model, speed: float, shapes: bool = False):
    """Modes at ``speed`` with the pad condensation the model asks for (see :func:`eigenvalues`)."""
    from bevelrotor.analysis import pad_whirl

    if pad_whirl.uses_whirl(model):
        return pad_whirl.whirl_modes(model, speed)
    return _sync_modes(model, speed, shapes=shapes)


@dataclass
class Threshold:
    """Result of a threshold search.

    Attributes
    ----------
    speed : float or None
        Threshold [rad/s of rotor 1]; None when stable over the whole range.
    range : (float, float)
        Searched range [rad/s].
    whirl_frequency : float or None
        Frequency of the mode going unstable at onset [rad/s].
    whirl_ratio : float or None
        whirl_frequency / rotor-1 speed at onset [-] (for a mode on rotor 2, divide by its
        speed ratio to get the ratio to its own speed).
    unstable_at_start : bool
        True when already unstable at the lowest speed of the range.
    bracket : (float, float) or None
        Final Brent bracket [rad/s].
    """

    speed: float | None
    range: tuple
    whirl_frequency: float | None = None
    whirl_ratio: float | None = None
    unstable_at_start: bool = False
    bracket: tuple | None = None
    undamped: bool = False  # every mode neutral (no damping anywhere in the model)
    neutral_modes: int = 0  # modes inside the round-off band at the top of the range (no growth, no decay)
    start_note: str = ""  # why the search started above the requested speed (oil film at rest)

    @property
    def rpm(self):
        return None if self.speed is None else self.speed * 30 / np.pi

    def describe(self) -> str:
        lo, hi = (r * 30 / np.pi for r in self.range)
        if self.unstable_at_start:
            return f"unstable already at {lo:.0f} rpm"
        if self.speed is None:
            if self.undamped:
                return f"no damping in the model: neutrally stable (no growing mode) up to {hi:.0f} rpm"
            if self.neutral_modes:
                return (
                    f"neutrally stable up to {hi:.0f} rpm: no growing mode, {self.neutral_modes} undamped "
                    "(real part within round-off)"
                )
            return f"stable up to {hi:.0f} rpm"
        return f"threshold {self.rpm:.1f} rpm (whirl {self.whirl_frequency / (2 * np.pi):.2f} Hz)"


def classify(lam):
    """(growing, neutral) boolean masks of eigenvalues ``lam``: Re above / within the round-off band."""
    lam = np.asarray(lam)
    tol = growth_tolerance(lam)
    return lam.real > tol, np.abs(lam.real) <= tol


def max_real_part(model, speed: float) -> float:
    """Largest real part of the flexible eigenvalues at ``speed`` [1/s]."""
    return float(np.max(eigenvalues(model, speed).real))


def instability_index(model, speed: float) -> float:
    """max_k (Re(lambda_k) - tol_k) / |lambda_k| at ``speed`` [-]; > 0 means a mode grows.

    ``tol_k`` is the round-off band of :func:`growth_tolerance`; -1 for a model without
    flexible modes.
    """
    lam = eigenvalues(model, speed)
    lam = lam[np.abs(lam) > 0]
    if lam.size == 0:
        return -1.0
    tol = growth_tolerance(lam)
    return float(np.max((lam.real - tol) / np.abs(lam)))


def threshold_speed(model, speed_range, samples: int = 60, xtol: float = 1e-2, progress=None) -> Threshold:
    """Lowest speed in ``speed_range`` [rad/s] where the system turns unstable.

    A range starting below ``model.min_speed`` (oil-film bearings: no film at rest) starts at it
    (``Threshold.start_note`` says so). The first grid cell whose end is unstable is refined; an instability that opens and closes
    again inside one grid cell (between two samples) is not seen: raise ``samples`` to resolve
    narrow unstable windows.
    """
    if samples < 2:
        raise ValueError("samples must be >= 2")
    lo, hi = map(float, speed_range)
    note = ""
    if lo < model.min_speed:
        note = (
            f"oil-film bearings carry no film at rest: the search starts at "
            f"{model.min_speed * 30 / np.pi:g} rpm instead of {lo * 30 / np.pi:g} rpm"
        )
        lo = model.min_speed
        if not hi > lo:
            raise ValueError(f"speed range ends at or below {model.min_speed * 30 / np.pi:g} rpm")
    grid = np.linspace(lo, hi, samples)
    f = lambda s: instability_index(model, s)
    prev = f(grid[0])
    if progress:
        progress(1, samples)
    if prev > 0:
        return Threshold(lo, (lo, hi), unstable_at_start=True, start_note=note)
    for i in range(1, samples):
        cur = f(grid[i])
        if progress:
            progress(i + 1, samples)
        if cur > 0:
            a, b = grid[i - 1], grid[i]
            r = optimize.brentq(f, a, b, xtol=xtol, rtol=1e-12)
            md = modes(model, r + xtol, shapes=False)
            ev = md.eigenvalues  # one of each conjugate pair: the same largest |lambda|
            tol = growth_tolerance(ev)
            k = int(np.argmax((ev.real - tol) / np.maximum(np.abs(ev), 1e-300)))
            wf = float(abs(md.eigenvalues[k].imag))
            return Threshold(float(r), (lo, hi), wf, wf / r if r > 0 else None, False, (a, b), start_note=note)
    lam = eigenvalues(model, hi)
    _, neutral = classify(lam)
    undamped = bool(lam.size and np.all(neutral))
    # conjugate pairs: count modes, not eigenvalues
    n_neutral = int(np.count_nonzero(neutral & (lam.imag >= 0)))
    return Threshold(None, (lo, hi), undamped=undamped, neutral_modes=n_neutral, start_note=note)


def stability_curve(model, speeds) -> np.ndarray:
    """Largest real part [1/s] at each speed [rad/s] (for plots)."""
    return np.array([max_real_part(model, s) for s in speeds])

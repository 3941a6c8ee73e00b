"""Stability threshold speed on speed-dependent (oil-film) bearings.

Definition: the threshold speed is the lowest rotor-1 speed in the searched range at which the
largest real part of the flexible eigenvalues turns positive, with every bearing's coefficients
re-evaluated at its own rotor's speed (tilting pads condensed synchronously).

Undamped modes (axial and torsional modes carry no damping at all; shaft modes with nodes at the
bearings hardly any) sit exactly on the imaginary axis, where rounding puts their real parts at
+-1e-11 |lambda|. The search therefore runs on the instability index
g = max_k Re(lambda_k) / |lambda_k| (= minus the smallest damping ratio, same sign as the real
part) and calls the system unstable when g > 1e-9: far above rounding, and it moves a physical
root by ~1e-5 rad/s. g is continuous in speed: a sign change is bracketed on a grid and refined
by Brent's method to ``xtol`` (default 0.01 rad/s, about 0.1 rpm, inside the 1 rpm requirement).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from bevelrotor.analysis.modal import eigenvalues, modes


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
            return f"stable up to {hi:.0f} rpm"
        return f"threshold {self.rpm:.1f} rpm (whirl {self.whirl_frequency / (2 * np.pi):.2f} Hz)"


NEUTRAL = 1e-9  # instability index above which a mode counts as growing


def max_real_part(model, speed: float) -> float:
    """Largest real part of the flexible eigenvalues at ``speed`` [1/s]."""
    return float(np.max(eigenvalues(model, speed).real))


def instability_index(model, speed: float) -> float:
    """max_k Re(lambda_k)/|lambda_k| - NEUTRAL at ``speed`` [-]; > 0 means unstable."""
    lam = eigenvalues(model, speed)
    lam = lam[np.abs(lam) > 0]
    return float(np.max(lam.real / np.abs(lam))) - NEUTRAL


def threshold_speed(model, speed_range, samples: int = 60, xtol: float = 1e-2, progress=None) -> Threshold:
    """Lowest speed in ``speed_range`` [rad/s] where the system turns unstable.

    The first grid cell whose end is unstable is refined; an instability that opens and closes
    again inside one grid cell (between two samples) is not seen: raise ``samples`` to resolve
    narrow unstable windows.
    """
    if samples < 2:
        raise ValueError("samples must be >= 2")
    lo, hi = map(float, speed_range)
    grid = np.linspace(lo, hi, samples)
    f = lambda s: instability_index(model, s)
    prev = f(grid[0])
    if progress:
        progress(1, samples)
    if prev > 0:
        return Threshold(lo, (lo, hi), unstable_at_start=True)
    for i in range(1, samples):
        cur = f(grid[i])
        if progress:
            progress(i + 1, samples)
        if cur > 0:
            a, b = grid[i - 1], grid[i]
            r = optimize.brentq(f, a, b, xtol=xtol, rtol=1e-12)
            md = modes(model, r + xtol, shapes=False)
            k = int(np.argmax(md.eigenvalues.real / np.maximum(np.abs(md.eigenvalues), 1e-300)))
            wf = float(abs(md.eigenvalues[k].imag))
            return Threshold(float(r), (lo, hi), wf, wf / r if r > 0 else None, False, (a, b))
    lam = eigenvalues(model, hi)
    undamped = bool(np.all(np.abs(lam.real) <= 1e-9 * np.abs(lam)))
    return Threshold(None, (lo, hi), undamped=undamped)


def stability_curve(model, speeds) -> np.ndarray:
    """Largest real part [1/s] at each speed [rad/s] (for plots)."""
    return np.array([max_real_part(model, s) for s in speeds])

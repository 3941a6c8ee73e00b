"""Closed-form (Lund / Routh-Hurwitz) stability of a rigid rotor on two journal bearings."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from bevelrotor import BevelRotorError
from bevelrotor.elements.bearings.journal import PlainJournalBearing
from bevelrotor.elements.bearings.stability import (
    characteristic_coefficients,
    lund_threshold,
    routh_hurwitz_margin,
    threshold_speed,
)

D, L, PSI, MU = 0.1, 0.05, 0.002, 0.0221
G = 9.81


def max_real_eigenvalue(K, C, m):
    """Largest real part of the eigenvalues of the 4x4 first-order system (independent)."""
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.asarray(K) / m, -np.asarray(C) / m]])
    return np.linalg.eigvals(a).real.max()


def random_systems(n, seed=1):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        k = rng.normal(size=(2, 2)) * 1e7 + np.diag(rng.uniform(0.5, 3, 2)) * 1e7
        c = rng.normal(size=(2, 2)) * 1e4
        c = c @ c.T + np.diag(rng.uniform(0.1, 1, 2)) * 1e5  # positive-definite part
        c = c + rng.normal(size=(2, 2)) * 2e4  # general, non-symmetric damping
        yield k, c, rng.uniform(1.0, 500.0)


def test_characteristic_polynomial_equals_determinant():
    for K, C, m in random_systems(5):
        a = characteristic_coefficients(K, C, m)
        for s in (0.3 + 2j, -5.0 + 700j, 1e3 + 0j):
            det = np.linalg.det(m * s * s * np.eye(2) + C * s + K)
            assert np.polyval(a, s) == pytest.approx(det, rel=1e-10)


def test_lund_form_is_the_hurwitz_determinant():
    # D3 = m (Cxx + Cyy)^2 det(C) (K_eq - m gamma^2), checked numerically.
    for K, C, m in random_systems(20):
        a4, a3, a2, a1, a0 = characteristic_coefficients(K, C, m)
        d3 = a3 * a2 * a1 - a4 * a1**2 - a3**2 * a0
        lund = lund_threshold(K, C, m)
        rhs = m * np.trace(C) ** 2 * np.linalg.det(C) * lund.margin
        assert d3 == pytest.approx(rhs, rel=1e-9, abs=1e-12 * abs(a3 * a2 * a1))


def test_margin_sign_agrees_with_eigenvalues():
    n_stable = n_unstable = 0
    for K, C, m in random_systems(300, seed=7):
        margin = routh_hurwitz_margin(K, C, m)
        lam = max_real_eigenvalue(K, C, m)
        if abs(lam) < 1e-9 * math.sqrt(abs(np.linalg.det(K))) / m:
            continue
        assert (margin > 0) == (lam < 0)
        assert lund_threshold(K, C, m).stable == (lam < 0)
        n_stable += lam < 0
        n_unstable += lam > 0
    assert n_stable > 20 and n_unstable > 20  # both branches exercised


def test_critical_mass_puts_a_root_on_the_imaginary_axis():
    b = PlainJournalBearing(D, L, PSI, MU)
    omega = 900.0
    K, C = b.coefficients(500.0, omega)
    lund = lund_threshold(K, C, 1.0, speed=omega)
    m = lund.critical_mass
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-K / m, -C / m]])
    lam = np.linalg.eigvals(a)
    i = np.argmax(lam.real)
    assert abs(lam[i].real) < 1e-9 * abs(lam[i].imag)
    assert abs(lam[i].imag) == pytest.approx(lund.whirl_frequency, rel=1e-9)
    assert m * lund.whirl_frequency**2 == pytest.approx(lund.k_eq, rel=1e-12)
    assert routh_hurwitz_margin(K, C, 0.99 * m) > 0 > routh_hurwitz_margin(K, C, 1.01 * m)


def eigen_threshold(b, load, m, lo=10.0, hi=1e5):
    def f(speed):
        K, C = b.coefficients(load, speed)
        return max_real_eigenvalue(K, C, m)

    grid = np.geomspace(lo, hi, 400)
    values = np.array([f(s) for s in grid])
    i = np.flatnonzero(values > 0)[0]
    return brentq(f, grid[i - 1], grid[i], xtol=1e-10)


@pytest.mark.parametrize("load", [100.0, 300.0, 1000.0, 3000.0, 10000.0])
def test_threshold_speed_equals_eigenvalue_crossing(load):
    b = PlainJournalBearing(D, L, PSI, MU)
    m = load / G  # gravity-loaded rigid rotor: each bearing carries m g
    speed = threshold_speed(b, load, m, (10.0, 1e5))
    assert speed == pytest.approx(eigen_threshold(b, load, m), rel=5e-3)
    K, C = b.coefficients(load, speed)
    lund = lund_threshold(K, C, m, speed=speed)
    assert 0.4 < lund.whirl_ratio < 0.55
    assert m * lund.whirl_frequency**2 == pytest.approx(lund.k_eq, rel=1e-8)


def test_light_load_threshold_limit():
    # eps -> 0: K_eq -> 6 W / (pi c), whirl -> Omega / 2, so with m = W / g the onset
    # m (Omega/2)^2 = K_eq gives Omega_th -> sqrt(24 g / (pi c)) for every short bearing.
    b = PlainJournalBearing(D, L, PSI, MU)
    load = 10.0
    speed = threshold_speed(b, load, load / G, (10.0, 1e5))
    assert speed == pytest.approx(math.sqrt(24 * G / (math.pi * b.clearance)), rel=1e-3)
    K, C = b.coefficients(load, speed)
    assert lund_threshold(K, C, load / G, speed).whirl_ratio == pytest.approx(0.5, abs=1e-3)


def test_threshold_speed_errors_name_parameter():
    b = PlainJournalBearing(D, L, PSI, MU)
    with pytest.raises(BevelRotorError, match="speed_range"):
        threshold_speed(b, 1000.0, 1000.0 / G, (2000.0, 1e5))  # already unstable
    with pytest.raises(BevelRotorError, match="speed_range"):
        threshold_speed(b, 1000.0, 1000.0 / G, (10.0, 100.0))  # stable throughout
    with pytest.raises(BevelRotorError, match="speed_range"):
        threshold_speed(b, 1000.0, 1000.0 / G, (100.0, 10.0))
    with pytest.raises(BevelRotorError, match="mass"):
        routh_hurwitz_margin(np.eye(2), np.eye(2), -1.0)
    with pytest.raises(BevelRotorError, match="K"):
        lund_threshold(np.eye(3), np.eye(2), 1.0)

"""Finite-length journal bearing (Reynolds equation on a grid, Guembel film): its two limits.

* L/D -> 0: the short-bearing (Ocvirk) closed form of journal_nonlinear (the difference falls
  with L/D);
* L/D -> infinity: the infinitely long (Sommerfeld) bearing with the same Guembel clip, whose
  1-D Reynolds equation d/dtheta(h^3 dp/dtheta) = 6 mu Omega R^2 dh/dtheta is integrated exactly:
  p = 6 mu Omega R^2 (int h^-2 - h_m int h^-3), h_m = int h^-2 / int h^-3 over the period;
* grid refinement converges.
The published finite-bearing table (Raimondi & Boyd 1958) uses the Reynolds (Swift-Stieber)
rupture condition, not the Guembel clip: tests/test_journal_finite_reynolds.py compares it.
"""

import math

import numpy as np

from bevelrotor.elements.bearings.journal import PlainJournalBearing
from bevelrotor.elements.bearings.journal_finite import FiniteJournalFilm
from bevelrotor.elements.bearings.journal_nonlinear import ShortBearingFilm

W = 300.0  # spin [rad/s]


def bearing(l_over_d):
    return PlainJournalBearing(0.1, l_over_d * 0.1, 0.002, 0.0221)


def long_bearing_force(b, eps, n=100000):
    c, R, mu, L = b.clearance, b.radius, b.viscosity, b.length
    th = (np.arange(n) + 0.5) * 2 * np.pi / n
    h = c + eps * c * np.sin(th)  # journal at (0, -e c)
    i2, i3 = np.cumsum(h**-2) * 2 * np.pi / n, np.cumsum(h**-3) * 2 * np.pi / n
    p = 6 * mu * W * R**2 * (i2 - i2[-1] / i3[-1] * i3)
    p = np.maximum(p - p.mean(), 0.0)  # full Sommerfeld solution (antisymmetric: zero mean), Guembel clip
    return np.array([-R * L * np.sum(p * np.cos(th)), -R * L * np.sum(p * np.sin(th))]) * 2 * np.pi / n


def ratio(F, G):
    return np.linalg.norm(F) / np.linalg.norm(G), math.degrees(math.atan2(F[0], F[1]) - math.atan2(G[0], G[1]))


def test_short_bearing_is_the_limit_of_a_short_finite_bearing():
    err = {}
    for ld in (0.1, 0.05):
        b = bearing(ld)
        F = np.array(FiniteJournalFilm(b, 72, 12).force(0.0, -0.5 * b.clearance, 0.0, 0.0, W))
        S = np.array([float(v) for v in ShortBearingFilm(b).force(0.0, -0.5 * b.clearance, 0.0, 0.0, W)])
        r, ang = ratio(F, S)
        err[ld] = abs(1 - r)
        assert abs(ang) < 0.5
    assert err[0.05] < 0.01 and err[0.05] < 0.5 * err[0.1]


def test_long_bearing_is_the_limit_of_a_long_finite_bearing():
    err = {}
    for ld in (4.0, 16.0):
        b = bearing(ld)
        F = np.array(FiniteJournalFilm(b, 72, 40).force(0.0, -0.5 * b.clearance, 0.0, 0.0, W))
        r, ang = ratio(F, long_bearing_force(b, 0.5))
        err[ld] = abs(1 - r)
    assert err[16.0] < 0.07 and err[16.0] < 0.35 * err[4.0]  # end leakage ~ D/L


def test_grid_refinement_converges_and_paper_bearing_carries_less_than_short_theory():
    b = bearing(0.5)
    F = [
        np.array(FiniteJournalFilm(b, nt, nz).force(0.0, -0.5 * b.clearance, 0.0, 0.0, W))
        for nt, nz in ((36, 6), (72, 12), (144, 24))
    ]
    d1, d2 = np.linalg.norm(F[0] - F[1]), np.linalg.norm(F[1] - F[2])
    assert d2 < 0.5 * d1
    S = np.array([float(v) for v in ShortBearingFilm(b).force(0.0, -0.5 * b.clearance, 0.0, 0.0, W)])
    r, _ = ratio(F[2], S)
    assert 0.75 < r < 0.82  # L/D = 0.5, eps = 0.5: the short-bearing model overstates the film force by ~27 %

"""Finite journal bearing with the Reynolds (Swift-Stieber) film rupture against Raimondi & Boyd.

Reference: A. A. Raimondi and J. Boyd, "A solution for the finite journal bearing and its
application to analysis and design", ASLE Transactions 1(1), 1958, Part III (full 360 deg bearing),
as tabulated in Shigley's Mechanical Engineering Design (chapter "Lubrication and journal
bearings", table of the Raimondi-Boyd dimensionless performance parameters for full journal
bearings). Compared: the Sommerfeld number S = (R/c)^2 mu N / P (N [rev/s], P = W / (2 R L)) and
the attitude angle phi (load line to line of centres) at eccentricity ratio eps = 1 - h0/c.
Raimondi & Boyd use the Reynolds condition p = dp/dtheta = 0 at rupture and start the film at the
maximum film thickness (p = 0 there), i.e. ``cavitation="reynolds", film_start="hmax"``.
Tolerances: S 2 %, phi 1 deg (the 1958 relaxation solution's own precision; our converged values
differ from the table by at most 1.35 % and 0.53 deg). The table is self-consistent (S and phi fall
monotonically with eps, phi -> 90 deg and S -> infinity as eps -> 0); no value was tuned to it.
"""

import math

import numpy as np
import pytest

from bevelrotor import BevelRotorError
from bevelrotor.elements.bearings.journal import PlainJournalBearing
from bevelrotor.elements.bearings.journal_finite import FiniteJournalFilm
from bevelrotor.elements.bearings.journal_nonlinear import ShortBearingFilm

# (L/D, eps): (S, phi [deg]), Raimondi & Boyd (1958) via Shigley
RAIMONDI_BOYD = {
    (1.0, 0.2): (0.631, 74.02),
    (1.0, 0.4): (0.264, 63.10),
    (1.0, 0.6): (0.121, 50.58),
    (1.0, 0.8): (0.0446, 36.24),
    (1.0, 0.9): (0.0188, 26.45),
    (0.5, 0.2): (2.03, 74.94),
    (0.5, 0.4): (0.779, 61.45),
    (0.5, 0.6): (0.319, 48.14),
    (0.5, 0.8): (0.0923, 33.31),
    (0.5, 0.9): (0.0313, 23.66),
}


def bearing(l_over_d):
    return PlainJournalBearing(0.1, l_over_d * 0.1, 0.002, 0.0221)


def film(l_over_d, nt=144, nz=24, **kw):
    return FiniteJournalFilm(bearing(l_over_d), nt, nz, **kw)


def test_reference_table_is_self_consistent():
    for ld in (1.0, 0.5):
        rows = [RAIMONDI_BOYD[(ld, e)] for e in (0.2, 0.4, 0.6, 0.8, 0.9)]
        assert all(a[0] > b[0] and a[1] > b[1] for a, b in zip(rows, rows[1:]))
    # a shorter bearing needs a larger S (more side leakage) at the same eccentricity
    assert all(RAIMONDI_BOYD[(0.5, e)][0] > RAIMONDI_BOYD[(1.0, e)][0] for e in (0.2, 0.4, 0.6, 0.8, 0.9))


@pytest.mark.parametrize(("l_over_d", "eps"), sorted(RAIMONDI_BOYD))
def test_sommerfeld_number_and_attitude_match_raimondi_boyd(l_over_d, eps):
    S_ref, phi_ref = RAIMONDI_BOYD[(l_over_d, eps)]
    S, phi = film(l_over_d, cavitation="reynolds", film_start="hmax").sommerfeld_attitude(eps)
    assert abs(S / S_ref - 1) < 0.02
    assert abs(phi - phi_ref) < 1.0


def test_reynolds_film_converges_with_the_grid():
    S = [
        film(1.0, nt, nz, cavitation="reynolds", film_start="hmax").sommerfeld_attitude(0.8)[0]
        for nt, nz in ((36, 6), (72, 12), (144, 24))
    ]
    d1, d2 = abs(S[0] - S[1]), abs(S[1] - S[2])
    assert d2 < 0.35 * d1 and d2 / S[2] < 0.005


def test_discrete_solution_is_the_complementarity_solution():
    """p >= 0; the Reynolds equation holds where p > 0; the multiplier b - A p >= 0 where p = 0."""
    f = film(1.0, 72, 12, cavitation="reynolds")
    x, y = 0.3e-4, -0.6e-4
    p, full = f.pressure(x, y, 0.0, 0.0, 300.0)
    A, b = f._system(x, y, 0.0, 0.0, 300.0)
    q = p[:, :-1].ravel()
    lam = b - A @ q
    scale = np.max(np.abs(b))
    assert np.all(q >= 0.0) and np.min(full) < 0.0  # there is a cavitated zone to speak of
    assert np.max(np.abs(lam[q > 0])) < 1e-9 * scale
    assert np.min(lam[q == 0]) > -1e-9 * scale
    assert 0.2 < np.mean(q == 0) < 0.6


@pytest.mark.parametrize("film_start", ["free", "hmax"])
def test_reynolds_film_tends_to_the_short_bearing_as_l_over_d_goes_to_zero(film_start):
    """At L/D -> 0 axial flow dominates and the film ruptures where dh/dtheta = 0: the pi-film."""
    err = {}
    for ld in (0.1, 0.05):
        b = bearing(ld)
        F = np.array(FiniteJournalFilm(b, 72, 12, "reynolds", film_start).force(0.0, -0.5 * b.clearance, 0, 0, 300.0))
        S = np.array([float(v) for v in ShortBearingFilm(b).force(0.0, -0.5 * b.clearance, 0.0, 0.0, 300.0)])
        err[ld] = np.linalg.norm(F - S) / np.linalg.norm(S)
    assert err[0.05] < 0.015 and err[0.05] < 0.6 * err[0.1]


def test_guembel_film_carries_less_than_the_reynolds_film():
    """The clip throws away the positive pressure past the minimum film; the difference grows with eps
    (L/D = 1, both with the free film start: S +8 % at eps 0.2, +21 % at eps 0.9; attitude +2.1
    ... +5.1 deg)."""
    dS = []
    for eps in (0.2, 0.6, 0.9):
        Sg, phig = film(1.0, cavitation="guembel").sommerfeld_attitude(eps)
        Sr, phir = film(1.0, cavitation="reynolds").sommerfeld_attitude(eps)
        assert phig > phir + 1.5
        dS.append(Sg / Sr - 1)
    assert 0.03 < dS[0] < dS[1] < dS[2] < 0.3


def test_free_film_start_reaches_upstream_of_the_maximum_film_thickness():
    """Without the feed line at h_max the film starts a little upstream: same S to ~1.5 %, phi larger
    (the pressure there pushes the journal along the line of centres; 3.6 deg at eps 0.2)."""
    for eps in (0.2, 0.8):
        Sf, phif = film(1.0, cavitation="reynolds").sommerfeld_attitude(eps)
        Sh, phih = film(1.0, cavitation="reynolds", film_start="hmax").sommerfeld_attitude(eps)
        assert abs(Sf / Sh - 1) < 0.02 and 0.2 < phif - phih < 5.0


def test_equilibrium_with_the_reynolds_film_reproduces_its_sommerfeld_number():
    f = film(0.5, 72, 12, cavitation="reynolds", film_start="hmax")
    S, phi = f.sommerfeld_attitude(0.6)
    b, speed = f.bearing, 300.0
    load = (b.radius / b.clearance) ** 2 * b.viscosity * speed / (2 * math.pi) * 2 * b.radius * b.length / S
    x, y = f.equilibrium(load, speed)
    assert abs(math.hypot(x, y) / b.clearance - 0.6) < 1e-6
    assert abs(math.degrees(math.atan2(abs(x), -y)) - phi) < 1e-4


@pytest.mark.parametrize(
    ("kw", "key"),
    [
        ({"cavitation": "jfo"}, "cavitation"),
        ({"film_start": "groove"}, "film_start"),
        ({"cavitation": "guembel", "film_start": "hmax"}, "film_start"),
    ],
)
def test_bad_film_options_give_one_line_errors(kw, key):
    with pytest.raises(BevelRotorError, match=key) as e:
        film(1.0, 36, 6, **kw)
    assert "\n" not in str(e.value)


def test_eccentricity_outside_the_clearance_is_refused():
    with pytest.raises(BevelRotorError, match="eps"):
        film(1.0, 36, 6, cavitation="reynolds").sommerfeld_attitude(1.0)

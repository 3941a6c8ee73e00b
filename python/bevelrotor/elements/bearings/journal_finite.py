r"""Finite-length plain journal bearing: the Reynolds equation on a grid, Guembel or Reynolds film rupture.

Same frame, conventions and film thickness as :mod:`bevelrotor.elements.bearings.journal`
(``h = c - x cos(theta) - y sin(theta)``, spin Omega about +z, force on the journal). The full
isoviscous Reynolds equation with circumferential and axial pressure flow::

    (1/R^2) d/dtheta (h^3 dp/dtheta) + d/dz (h^3 dp/dz) = 6 mu Omega dh/dtheta + 12 mu dh/dt

with ``p = 0`` at the bearing edges ``z = +-L/2`` and periodic in theta, is discretised by
central finite differences (conservative: h^3 at the cell faces) on ``n_theta`` x ``n_z`` nodes
(symmetric in z: only ``0 <= z <= L/2`` is solved, ``dp/dz = 0`` at the midplane) and solved as
one sparse linear system. Cavitation (``cavitation=``):

* ``"guembel"`` (default): the **Guembel (half-Sommerfeld) condition**, the negative pressures of
  the full solution set to zero afterwards (the same film model as the short-bearing pi-film of
  the rest of the project; it violates mass conservation at the rupture boundary).
* ``"reynolds"``: the **Reynolds (Swift-Stieber) condition** ``p >= 0`` with ``p = dp/dn = 0`` on
  the rupture boundary, as the discrete linear complementarity problem ``p >= 0``,
  ``b - A p >= 0``, ``p (b - A p) = 0`` (what Christopherson's projected relaxation converges to),
  solved exactly by a primal-dual active-set iteration (a few sparse solves). ``film_start="hmax"``
  adds ``p = 0`` on the axial line of maximum film thickness (Raimondi & Boyd's 360 deg bearing).
  Not mass conserving at film reformation either (no JFO / Elrod model).

Force ``F = -R int int p (cos, sin) dtheta dz`` (trapezoid in theta, Simpson-like trapezoid in z).

Validation (tests/test_journal_finite.py): the short-bearing closed form is the limit L/D -> 0
(the difference falls like (L/D)^2), the infinitely long (Sommerfeld, Guembel) bearing the limit
L/D -> infinity (its pressure ``p = (6 mu Omega R^2 / c^2) eps sin(theta') (2 + eps cos(theta')) /
((2 + eps^2) (1 + eps cos(theta'))^2)``, integrated), and grid refinement converges at second
order; the Reynolds film with ``film_start="hmax"`` reproduces Raimondi & Boyd's (1958) table of S
and attitude angle for L/D = 1 and 1/2 (tests/test_journal_finite_reynolds.py). At the paper's
L/D = 0.5 the finite bearing carries less than the short-bearing model says (docs/bearings.md).

Cost: one sparse solve per force evaluation (~10 ms at 72 x 16 nodes; a few with ``"reynolds"``); it is a reference and a
static/linearised model, not used in the time integration (which uses the closed-form short
bearing).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import sparse
from scipy.sparse import linalg as sla

from bevelrotor import BevelRotorError

__all__ = ["CAVITATION_MODELS", "FILM_STARTS", "FiniteJournalFilm"]

CAVITATION_MODELS = ("guembel", "reynolds")
FILM_STARTS = ("free", "hmax")


class FiniteJournalFilm:
    """Finite-length film of a :class:`~bevelrotor.elements.bearings.journal.PlainJournalBearing`.

    Parameters
    ----------
    bearing : PlainJournalBearing
        Geometry and lubricant.
    n_theta, n_z : int
        Grid nodes around the bearing and over the half length (midplane to edge, both included).
    cavitation : {"guembel", "reynolds"}
        Film rupture model: ``"guembel"`` (default, half-Sommerfeld clip: the pi-film of the
        short-bearing model the rest of the project uses) or ``"reynolds"`` (Swift-Stieber:
        ``p >= 0`` with ``p = dp/dn = 0`` at rupture, the condition of Raimondi & Boyd's tables).
    film_start : {"free", "hmax"}
        Where the pressure film begins (``"reynolds"`` only). ``"free"`` (default): wherever the
        complementarity problem puts it (it reaches a little upstream of the maximum film
        thickness). ``"hmax"``: ``p = 0`` on the axial line through the maximum film thickness (an
        ambient-pressure axial feed groove there), Raimondi & Boyd's assumption for the 360 deg
        bearing; the grid then turns with the journal so that the line is a grid line.
    """

    max_active_set_iterations = 200

    def __init__(
        self, bearing, n_theta: int = 72, n_z: int = 16, cavitation: str = "guembel", film_start: str = "free"
    ):
        if n_theta < 8 or n_z < 3:
            raise BevelRotorError(f"finite journal: n_theta {n_theta} >= 8 and n_z {n_z} >= 3 needed")
        if cavitation not in CAVITATION_MODELS:
            raise BevelRotorError(
                f"finite journal: cavitation {cavitation!r} unknown (one of {', '.join(CAVITATION_MODELS)})"
            )
        if film_start not in FILM_STARTS:
            raise BevelRotorError(
                f"finite journal: film_start {film_start!r} unknown (one of {', '.join(FILM_STARTS)})"
            )
        if film_start == "hmax" and cavitation != "reynolds":
            raise BevelRotorError(f"finite journal: film_start 'hmax' needs cavitation 'reynolds', not {cavitation!r}")
        self.cavitation, self.film_start = cavitation, film_start
        self.bearing = bearing
        self.R, self.L, self.c, self.mu = bearing.radius, bearing.length, bearing.clearance, bearing.viscosity
        self.nt, self.nz = int(n_theta), int(n_z)
        self.theta = 2 * np.pi * np.arange(self.nt) / self.nt
        self.z = np.linspace(0.0, 0.5 * self.L, self.nz)  # 0 = midplane, last = edge (p = 0)

    def grid_theta(self, x, y):
        """Angles [rad] of the grid nodes: fixed, or (``film_start="hmax"``) starting on the line of
        maximum film thickness, so that the ``p = 0`` feed line there moves with the journal."""
        if self.film_start == "hmax" and (x != 0.0 or y != 0.0):
            return self.theta + math.atan2(-y, -x)
        return self.theta

    def _system(self, x, y, vx, vy, speed):
        """Sparse matrix A and right-hand side b of the discrete Reynolds equation ``A p = b``."""
        c = self.c
        if math.hypot(x, y) >= c:
            raise BevelRotorError(f"finite journal: journal position ({x!r}, {y!r}) m outside the clearance {c!r} m")
        nt, nz, R, mu = self.nt, self.nz, self.R, self.mu
        dth = 2 * np.pi / nt
        dz = self.z[1] - self.z[0]
        th = self.grid_theta(x, y)
        h = c - x * np.cos(th) - y * np.sin(th)
        hf = c - x * np.cos(th + 0.5 * dth) - y * np.sin(th + 0.5 * dth)  # h at theta_{i+1/2}
        dh_dth = x * np.sin(th) - y * np.cos(th)
        dh_dt = -vx * np.cos(th) - vy * np.sin(th)
        rhs_t = 6 * mu * speed * dh_dth + 12 * mu * dh_dt  # (nt,)
        # unknowns: p[i, k] for k = 0 .. nz-2 (the edge k = nz-1 is p = 0); index i * m + k
        m = nz - 1
        a_e = hf**3 / (R * dth) ** 2  # to i+1
        a_w = np.roll(hf, 1) ** 3 / (R * dth) ** 2  # to i-1
        a_z = h**3 / dz**2
        rows, cols, vals = [], [], []
        ii = np.arange(nt)
        for k in range(m):
            idx = ii * m + k
            diag = -(a_e + a_w) - 2 * a_z
            rows += [idx, idx, idx]
            cols += [((ii + 1) % nt) * m + k, ((ii - 1) % nt) * m + k, idx]
            vals += [a_e, a_w, diag]
            # axial neighbours: k+1 (edge -> 0 when k + 1 == m), k-1 (mirror at the midplane)
            if k + 1 < m:
                rows.append(idx)
                cols.append(idx + 1)
                vals.append(a_z)
            if k == 0:
                rows.append(idx)
                cols.append(idx + 1 if m > 1 else idx)
                vals.append(a_z if m > 1 else 0 * a_z)
            else:
                rows.append(idx)
                cols.append(idx - 1)
                vals.append(a_z)
        A = sparse.csr_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(nt * m, nt * m)
        )
        return A, np.repeat(rhs_t, m)

    def pressure(self, x, y, vx, vy, speed):
        """Pressure field (n_theta, n_z) [Pa] with the chosen cavitation, and the full (unclipped) one.

        ``"guembel"``: the full solution with its negative part set to zero. ``"reynolds"``: the
        linear complementarity problem ``p >= 0``, ``lam = b - A p >= 0``, ``p lam = 0`` (the
        discrete obstacle problem of Christopherson's projected relaxation, whose solution meets
        ``p = dp/dn = 0`` on the rupture boundary), solved exactly by a primal-dual active-set
        iteration (finite and monotone for the M-matrix ``-A``); it stops when the active set
        repeats.
        """
        A, b = self._system(x, y, vx, vy, speed)
        nt, m = self.nt, self.nz - 1
        p = sla.spsolve(A.tocsc(), b)
        fixed = np.zeros(nt * m, bool)
        if self.film_start == "hmax":
            fixed[:m] = True  # node row i = 0: the axial line through h_max
        full = np.zeros((nt, self.nz))
        full[:, :m] = p.reshape(nt, m)
        if self.cavitation == "guembel":
            return np.maximum(full, 0.0), full
        active = (p < 0.0) | fixed
        dscale = float(np.mean(np.abs(A.diagonal())))
        pscale = float(np.max(np.abs(p))) or 1.0
        for _ in range(self.max_active_set_iterations):
            free = ~active
            q = np.zeros_like(b)
            if free.any():
                Af = A[free][:, free].tocsc()
                q[free] = sla.spsolve(Af, b[free]) if free.sum() > 1 else b[free] / Af.toarray().ravel()
            lam = b - A @ q
            lam[free] = 0.0
            # active where the multiplier is positive or p < 0 (lam / diag has pressure units)
            new = ((lam / dscale - q) > 1e-12 * pscale) | fixed
            if np.array_equal(new, active):
                break
            active = new
        else:
            raise BevelRotorError(
                f"finite journal: Reynolds cavitation active set did not settle in "
                f"{self.max_active_set_iterations} iterations"
            )
        out = np.zeros((nt, self.nz))
        out[:, :m] = np.maximum(q, 0.0).reshape(nt, m)
        return out, full

    def force(self, x, y, vx, vy, speed):
        """(Fx, Fy) [N] on the journal (both halves of the bearing)."""
        p, _ = self.pressure(x, y, vx, vy, speed)
        dth = 2 * np.pi / self.nt
        wz = np.full(self.nz, self.z[1] - self.z[0])
        wz[0] *= 0.5
        wz[-1] *= 0.5
        P = 2.0 * (p @ wz)  # axially integrated pressure [Pa m], both halves
        th = self.grid_theta(x, y)
        fx = -self.R * dth * float(np.sum(P * np.cos(th)))
        fy = -self.R * dth * float(np.sum(P * np.sin(th)))
        return fx, fy

    def sommerfeld_attitude(self, eps):
        """Sommerfeld number and attitude angle of the steady film at eccentricity ratio ``eps``.

        ``S = (R/c)^2 mu N / P`` with ``N = Omega / (2 pi)`` [rev/s] and ``P = W / (2 R L)``, the
        load ``W`` that the film carries with the journal at ``e = eps c`` (independent of Omega);
        the attitude angle [deg] is between the load and the line of centres (Raimondi & Boyd's phi).

        Returns
        -------
        S : float
        phi : float
            [deg]
        """
        if not 0.0 <= eps < 1.0:
            raise BevelRotorError(f"finite journal: eccentricity ratio eps {eps!r} outside [0, 1)")
        speed = 100.0
        fx, fy = self.force(0.0, -eps * self.c, 0.0, 0.0, speed)
        w = math.hypot(fx, fy)
        S = (self.R / self.c) ** 2 * self.mu * speed / (2 * math.pi) * 2 * self.R * self.L / w
        # the load on the journal is -F; the journal centre is at (0, -e): angle between them
        phi = math.degrees(math.acos(max(-1.0, min(1.0, fy / w))))
        return S, phi

    def jacobian(self, x, y, vx, vy, speed, rel=1e-6):
        """(dF/dq, dF/dv) (2 x 2 each) by central differences."""
        hq, hv = rel * self.c, rel * self.c * max(abs(speed), 1.0)
        p = np.array([x, y, vx, vy], float)
        steps = [hq, hq, hv, hv]
        J = np.zeros((2, 4))
        for j in range(4):
            a, b = p.copy(), p.copy()
            a[j] += steps[j]
            b[j] -= steps[j]
            J[:, j] = (np.array(self.force(*a, speed)) - np.array(self.force(*b, speed))) / (2 * steps[j])
        return J[:, :2], J[:, 2:]

    def equilibrium(self, load, speed, start=None):
        """Journal centre [m] carrying ``load`` [N] (downwards positive); Newton as the short film's."""
        from bevelrotor.elements.bearings.journal_nonlinear import equilibrium_position

        self.clearance, self.who = self.c, "finite journal"
        if start is None:
            start = self.bearing.static_position(load, speed)
        return equilibrium_position(self, load, speed, start, tol=1e-10)

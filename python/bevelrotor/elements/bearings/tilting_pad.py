r"""N-pad tilting-pad journal bearing, short-bearing theory per pad, pads condensed out.

Conventions are those of :mod:`bevelrotor.elements.bearings.journal` (x horizontal, y up,
gravity ``-y``, spin ``Omega > 0`` about ``+z``, ``theta`` from ``+x`` towards ``+y``,
``dF = -(K dq + C dq_dot)``).

Geometry and assumptions (defaults for what the reference paper does not give)
-----------------------------------------------------------------------------
* ``pads`` identical rigid pads (default 5), arc ``pad_arc`` (default 60 deg), pivot offset
  ``alpha = pivot_offset`` (default 0.5, centrally pivoted): leading edge at
  ``theta_p - alpha*beta``, trailing edge at ``theta_p + (1 - alpha)*beta`` (the journal
  surface moves from leading to trailing edge).
* Pad clearance ``c_p = clearance_ratio * R`` (pad bore radius ``R + c_p``), preload ``m``
  (default 0): pivot-circle (assembled) clearance ``c_b = (1 - m) c_p``.  With ``m = 0`` the
  pad radius equals the bearing bore radius ``R + c``.
* Load between pads (default): pivots at ``theta_k = -pi/2 + pi/N + 2 pi k/N``, symmetric
  about the ``-y`` load line; ``load_on_pad=True``: ``theta_k = -pi/2 + 2 pi k/N``.
* Pivot on the pad surface, frictionless, rigid; pad tilt ``delta_k`` [rad] small, positive
  about ``+z`` (moves the trailing edge towards the journal); pad and pivot inertia and pad
  radial/pivot compliance neglected; isoviscous, laminar, thin film (``R_pad ~ R`` in lever
  arms and areas, an ``O(c/R)`` approximation).

Film of pad k (``phi = theta - theta_k``)::

    h = c_p - x cos(theta) - y sin(theta) - m c_p cos(phi) - R delta_k sin(phi),

i.e. the pad sees the journal at the *effective* position ``q + m c_p e_p + R delta e_t``
(``e_p``, ``e_t`` radial and tangential unit vectors at the pivot).  The short-bearing
pressure (see the journal module) is integrated over the pad arc only, with the pi-film
clipping; short-bearing theory does not enforce ``p = 0`` at the pad's circumferential edges.
The film moment on the pad about its pivot is ``M_k = R e_t . F_k`` with ``F_k`` the film
force on the journal, so ``M_k = 0`` means the pad force passes through the pivot.

Pad equilibrium: the film depends on the approach ``r = q . e_p + m c_p`` and on
``u = q . e_t + R delta``; the tilt is the stable root (``dM/du < 0``) of ``M(u) = 0``.
For ``pivot_offset <= 0.5`` a loaded root exists iff ``r > 0``; otherwise the pad tilts
into a fully diverging, cavitated film: it carries no force, adds no stiffness or damping,
and its tilt is indeterminate (reported as NaN).  For ``pivot_offset > 0.5`` the loaded
branch already carries load at ``r = 0`` (the offset acts like a preload) and survives a
small retreat ``r < 0`` down to a fold, beyond which the pad unloads (the model follows the
loaded branch while it exists: no hysteresis is tracked).  The eccentricity ratio
``|q|/c_b`` may exceed 1 because the journal can move between two pads.

The bearing object caches its last static equilibrium; treat its attributes as immutable.

Linearisation and condensation
------------------------------
Per loaded pad the 3x3 coefficients for ``u = (x, y, delta)`` are integrals of the
analytical derivatives of the clipped pressure (the moving rupture boundary contributes
nothing because the pressure is zero there).  Without pad inertia the pad equation
``Z_dq dq + Z_dd d_delta = 0`` holds exactly at every frequency, with
``Z = K + i omega C``; eliminating the tilt gives the exact, frequency-dependent reduction

    Z_red(omega) = Z_qq - Z_qd Z_dd^-1 Z_dq,   K = Re Z_red,   C = Im Z_red / omega.

``whirl_frequency=None`` means synchronous reduction (``omega = Omega``); ``0`` gives the
static limit (with ``C`` from the first-order term in ``omega``).  Because a pad only pushes
through its pivot, each reduced pad impedance is ``z_k e_p e_p^T``: ``K`` and ``C`` are
symmetric, and for the symmetric load-between-pads case the cross terms vanish.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from bevelrotor import BevelRotorError
from bevelrotor.elements.bearings.journal import (
    check_finite,
    check_positive,
    composite_gauss,
    positive_film_arcs,
)

__all__ = ["TiltingPadBearing", "TiltingPadEquilibrium"]

_WHO = "tilting-pad bearing"
_N_PANELS = 8
_N_GAUSS = 16


@dataclass
class TiltingPadEquilibrium:
    """Static equilibrium of a tilting-pad bearing.

    Attributes: ``x, y`` journal centre [m]; ``tilts`` (N,) pad tilts [rad], NaN = unloaded;
    ``loaded`` (N,) bool; ``pad_forces`` (N, 2) film force of each pad on the journal [N];
    ``pad_moments`` (N,) film moment about each pivot [N m] (zero); ``eccentricity_ratio``
    ``|q|/c_b`` [-]; ``attitude_angle`` from the load line to the journal position, positive
    in the spin sense [rad]; ``iterations`` Newton iterations used.
    """

    x: float
    y: float
    tilts: np.ndarray
    loaded: np.ndarray
    pad_forces: np.ndarray
    pad_moments: np.ndarray
    eccentricity_ratio: float
    attitude_angle: float
    iterations: int


class TiltingPadBearing:
    """Tilting-pad journal bearing with short-bearing pads.

    Parameters
    ----------
    diameter : float
        Journal diameter D [m].
    length : float
        Pad axial length L [m].
    clearance_ratio : float
        Relative pad clearance psi0 [-]: pad clearance ``c_p = psi0 D / 2`` [m].
    viscosity : float
        Dynamic viscosity [Pa s].
    pads : int, optional
        Number of pads N >= 2 (default 5).
    pad_arc : float, optional
        Pad arc beta [rad] (default 60 deg), ``N beta <= 2 pi``.
    pivot_offset : float, optional
        Pivot position as a fraction of the arc from the leading edge, in (0, 1)
        (default 0.5).
    preload : float, optional
        Preload factor m in [0, 1) (default 0): ``c_b = (1 - m) c_p``.
    load_on_pad : bool, optional
        Put a pivot on the ``-y`` load line instead of between two pads (default False).

    Raises
    ------
    BevelRotorError
        For invalid parameters (message names the parameter).
    """

    def __init__(
        self,
        diameter,
        length,
        clearance_ratio,
        viscosity,
        pads=5,
        pad_arc=math.radians(60.0),
        pivot_offset=0.5,
        preload=0.0,
        load_on_pad=False,
    ):
        self.diameter = check_positive(_WHO, "diameter", diameter)
        self.length = check_positive(_WHO, "length", length)
        self.clearance_ratio = check_positive(_WHO, "clearance_ratio", clearance_ratio)
        if self.clearance_ratio >= 0.1:
            raise BevelRotorError(
                f"{_WHO}: clearance_ratio must be < 0.1 for a thin film (got {clearance_ratio!r})"
            )
        self.viscosity = check_positive(_WHO, "viscosity", viscosity)
        if isinstance(pads, bool) or not isinstance(pads, (int, np.integer)) or pads < 2:
            raise BevelRotorError(f"{_WHO}: pads must be an integer >= 2 (got {pads!r})")
        self.pads = int(pads)
        self.pad_arc = check_positive(_WHO, "pad_arc", pad_arc)
        if self.pads * self.pad_arc > 2.0 * math.pi * (1.0 + 1e-12):
            raise BevelRotorError(
                f"{_WHO}: pad_arc must satisfy pads * pad_arc <= 2 pi (got {pad_arc!r} rad "
                f"for {self.pads} pads)"
            )
        self.pivot_offset = check_finite(_WHO, "pivot_offset", pivot_offset)
        if not 0.0 < self.pivot_offset < 1.0:
            raise BevelRotorError(f"{_WHO}: pivot_offset must be in (0, 1) (got {pivot_offset!r})")
        self.preload = check_finite(_WHO, "preload", preload)
        if not 0.0 <= self.preload < 1.0:
            raise BevelRotorError(f"{_WHO}: preload must be in [0, 1) (got {preload!r})")
        if not isinstance(load_on_pad, (bool, np.bool_)):
            raise BevelRotorError(f"{_WHO}: load_on_pad must be a bool (got {load_on_pad!r})")
        self.load_on_pad = bool(load_on_pad)
        k = np.arange(self.pads)
        shift = 0.0 if self.load_on_pad else math.pi / self.pads
        self.pivot_angles = -0.5 * math.pi + shift + 2.0 * math.pi * k / self.pads

    def __repr__(self):
        names = ("diameter", "length", "clearance_ratio", "viscosity", "pads", "pad_arc",
                 "pivot_offset", "preload", "load_on_pad")
        return f"TiltingPadBearing({', '.join(f'{n}={getattr(self, n)!r}' for n in names)})"

    @property
    def radius(self):
        """Journal radius R [m]."""
        return 0.5 * self.diameter

    @property
    def pad_clearance(self):
        """Pad machined clearance c_p = psi0 R [m]."""
        return self.clearance_ratio * self.radius

    @property
    def bearing_clearance(self):
        """Pivot-circle (assembled) clearance c_b = (1 - m) c_p [m]."""
        return (1.0 - self.preload) * self.pad_clearance

    def _speed(self, speed):
        s = check_finite(_WHO, "speed", speed)
        if not s > 0.0:
            raise BevelRotorError(
                f"{_WHO}: speed must be > 0, no hydrodynamic film at rest (got {speed!r})"
            )
        return s

    def force_scale(self, speed):
        """Force scale ``mu R Omega L^3 / c_p^2`` [N] for ``speed`` Omega [rad/s] > 0."""
        omega = self._speed(speed)
        return self.viscosity * self.radius * omega * self.length**3 / self.pad_clearance**2

    # ------------------------------------------------------------------ one pad
    def _pad_film(self, k, x, y, tilt, speed, vx=0.0, vy=0.0, tilt_rate=0.0, derivatives=False):
        """Film force/moment of pad ``k`` and optionally its 3x3 coefficients.

        Returns ``(F (2,), M)`` or ``(F, M, K3, C3)`` with ``u = (x, y, tilt)``.
        """
        tp = self.pivot_angles[k]
        ct, st = math.cos(tp), math.sin(tp)
        r_ = self.radius
        cp = self.pad_clearance
        pre = self.preload * cp
        # Effective journal position/velocity relative to the pad's centre of curvature.
        xe = x + pre * ct - r_ * tilt * st
        ye = y + pre * st + r_ * tilt * ct
        vxe = vx - r_ * tilt_rate * st
        vye = vy + r_ * tilt_rate * ct
        lead = tp - self.pivot_offset * self.pad_arc
        trail = tp + (1.0 - self.pivot_offset) * self.pad_arc
        self._check_film(k, xe, ye, lead, trail)
        a = 0.5 * speed * xe - vye
        b = -0.5 * speed * ye - vxe
        theta, w = composite_gauss(positive_film_arcs(a, b, lead, trail), _N_PANELS, _N_GAUSS)
        cos_t, sin_t = np.cos(theta), np.sin(theta)
        h = cp - xe * cos_t - ye * sin_t
        g = a * sin_t + b * cos_t
        mul3 = self.viscosity * self.length**3
        p_axial = mul3 * np.maximum(-g, 0.0) / h**3
        force = -r_ * np.array([np.sum(w * p_axial * cos_t), np.sum(w * p_axial * sin_t)])
        moment = r_ * (-force[0] * st + force[1] * ct)
        if not derivatives:
            return force, moment
        sin_phi = sin_t * ct - cos_t * st
        cos_phi = cos_t * ct + sin_t * st
        basis = np.array([cos_t, sin_t, r_ * sin_phi])
        dbasis = np.array([-sin_t, cos_t, r_ * cos_phi])
        # dP/du_j = mu L^3 [(Omega/2) a_j'/h^3 - 3 G a_j/h^4];  dP/du_dot_j = mu L^3 a_j/h^3.
        dpdu = mul3 * (0.5 * speed * dbasis / h**3 - 3.0 * g * basis / h**4)
        dpdv = mul3 * basis / h**3
        K3 = r_ * np.einsum("in,jn,n->ij", basis, dpdu, w)
        C3 = r_ * np.einsum("in,jn,n->ij", basis, dpdv, w)
        return force, moment, K3, C3

    def _check_film(self, k, xe, ye, lead, trail):
        """Raise unless h > 0 on the whole arc of pad k (max of a sinusoid on an arc)."""
        rho = math.hypot(xe, ye)
        zeta = math.atan2(ye, xe)
        rel = (zeta - lead) % (2.0 * math.pi)
        if rel <= trail - lead:
            closest = rho
        else:
            closest = rho * max(math.cos(lead - zeta), math.cos(trail - zeta))
        if closest >= self.pad_clearance:
            raise BevelRotorError(
                f"{_WHO}: journal position or tilt closes the film of pad {k} (x, y) "
                f"effective = ({xe!r}, {ye!r}) m"
            )

    def pad_film(self, k, x, y, tilt, speed, vx=0.0, vy=0.0, tilt_rate=0.0):
        """Film force on the journal and film moment about the pivot of one pad.

        Parameters
        ----------
        k : int
            Pad index, ``0 <= k < pads`` (pivot angle ``pivot_angles[k]``).
        x, y : float
            Journal centre [m].
        tilt : float
            Pad tilt [rad].
        speed : float
            Spin speed [rad/s] (any finite value).
        vx, vy : float, optional
            Journal centre velocity [m/s].
        tilt_rate : float, optional
            Pad tilt rate [rad/s].

        Returns
        -------
        force : ndarray, shape (2,)
            [N].
        moment : float
            [N m], positive about +z.
        """
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < self.pads:
            raise BevelRotorError(f"{_WHO}: k must be a pad index in [0, {self.pads}) (got {k!r})")
        vals = [check_finite(_WHO, n, v) for n, v in
                (("x", x), ("y", y), ("tilt", tilt), ("speed", speed), ("vx", vx), ("vy", vy),
                 ("tilt_rate", tilt_rate))]
        force, moment = self._pad_film(int(k), *vals[:4], *vals[4:])
        return force, float(moment)

    def pad_forces(self, x, y, tilts, speed, vx=0.0, vy=0.0, tilt_rates=None):
        """Film force of every pad on the journal and film moment about every pivot.

        As :meth:`pad_film` for all pads, with ``tilts`` and ``tilt_rates`` (default 0)
        arrays of shape (N,) [rad, rad/s].  Returns ``forces`` (N, 2) [N] and ``moments``
        (N,) [N m].
        """
        omega = check_finite(_WHO, "speed", speed)
        tilts = self._per_pad("tilts", tilts)
        rates = np.zeros(self.pads)
        if tilt_rates is not None:
            rates = self._per_pad("tilt_rates", tilt_rates)
        forces = np.zeros((self.pads, 2))
        moments = np.zeros(self.pads)
        for k in range(self.pads):
            forces[k], moments[k] = self._pad_film(k, x, y, tilts[k], omega, vx, vy, rates[k])
        return forces, moments

    def pad_coefficients(self, x, y, tilts, speed):
        """Unreduced 3x3 coefficients of every pad for ``u = (x, y, tilt_k)``.

        ``d(Fx, Fy, M_k) = -(K3_k du + C3_k du_dot)``; units N/m, N/rad, N m/m, N m/rad
        (stiffness) and the same per second (damping).

        Returns
        -------
        K3, C3 : ndarray, shape (N, 3, 3)
        """
        omega = check_finite(_WHO, "speed", speed)
        tilts = self._per_pad("tilts", tilts)
        K3 = np.zeros((self.pads, 3, 3))
        C3 = np.zeros((self.pads, 3, 3))
        for k in range(self.pads):
            _, _, K3[k], C3[k] = self._pad_film(k, x, y, tilts[k], omega, derivatives=True)
        return K3, C3

    def _per_pad(self, name, values):
        arr = np.asarray(values, dtype=float).reshape(-1)
        if arr.size != self.pads or not np.all(np.isfinite(arr)):
            raise BevelRotorError(
                f"{_WHO}: {name} must be {self.pads} finite values (got {values!r})"
            )
        return arr

    # ------------------------------------------------------------------ pad equilibrium
    def _tilt_equilibrium(self, k, x, y, speed):
        """Tilt [rad] with zero pivot moment for pad k, or NaN if the pad is unloaded.

        The film depends on ``r`` (approach towards the pad, incl. preload) and
        ``u = q . e_t + R tilt``; the stable root of ``M(u)`` (``dM/du < 0``) is returned.
        For ``r > 0``: at ``u = 0`` the film converges only ahead of the pivot (``M > 0``) and
        ``M -> -inf`` as the film closes on the trailing side, with one root in between.
        For ``r <= 0`` and ``pivot_offset <= 0.5`` no loaded equilibrium exists; for an offset
        pivot (> 0.5) the loaded branch survives a small retreat of the journal down to a
        fold, located from the maximum of ``M(u)``.
        """
        tp = self.pivot_angles[k]
        ct, st = math.cos(tp), math.sin(tp)
        cp = self.pad_clearance
        r_eff = x * ct + y * st + self.preload * cp  # effective approach towards the pad
        s_j = -x * st + y * ct
        if r_eff >= cp:
            raise BevelRotorError(
                f"{_WHO}: journal touches pad {k} at its pivot (x, y) = ({x!r}, {y!r}) m"
            )
        approaching = r_eff > 1e-12 * cp
        if r_eff <= -cp or (not approaching and self.pivot_offset <= 0.5):
            return math.nan
        phi_t = (1.0 - self.pivot_offset) * self.pad_arc
        if math.acos(r_eff / cp) <= phi_t:  # minimum film can sit inside the arc
            u_max = math.sqrt(cp * cp - r_eff * r_eff)
        else:
            u_max = (cp - r_eff * math.cos(phi_t)) / math.sin(phi_t)
        r_ = self.radius

        def moment(u):
            return self._pad_film(k, x, y, (u - s_j) / r_, speed)[1]

        hi = u_max * (1.0 - 1e-9)
        lo = 0.0
        if not approaching:
            grid = np.linspace(0.0, hi, 41)[1:-1]
            values = np.array([moment(u) for u in grid])
            j = int(np.argmax(values))
            if values[j] <= 0.0:
                res = minimize_scalar(
                    lambda u: -moment(u),
                    bounds=(grid[max(j - 1, 0)], grid[min(j + 1, grid.size - 1)]),
                    method="bounded",
                    options={"xatol": 1e-12 * cp},
                )
                if -res.fun <= 0.0:
                    return math.nan  # beyond the fold: the pad unloads
                lo = res.x
            else:
                lo = grid[j]
        if not (moment(lo) > 0.0 > moment(hi)):
            raise BevelRotorError(
                f"{_WHO}: no tilt equilibrium for pad {k} at (x, y) = ({x!r}, {y!r}) m"
            )
        u = brentq(moment, lo, hi, xtol=1e-14 * cp, rtol=4.0 * np.finfo(float).eps, maxiter=500)
        return (u - s_j) / r_

    def equilibrate_pads(self, x, y, speed):
        """Pad tilts [rad] with zero film moment about every pivot (NaN = unloaded pad).

        Parameters
        ----------
        x, y : float
            Journal centre [m].
        speed : float
            Spin speed [rad/s], > 0.
        """
        omega = self._speed(speed)
        x = check_finite(_WHO, "x", x)
        y = check_finite(_WHO, "y", y)
        return np.array([self._tilt_equilibrium(k, x, y, omega) for k in range(self.pads)])

    def _statics(self, x, y, speed):
        """Re-equilibrated tilts, pad forces (N, 2) [N] and moments (N,) [N m]."""
        tilts = self.equilibrate_pads(x, y, speed)
        forces = np.zeros((self.pads, 2))
        moments = np.zeros(self.pads)
        for k in np.flatnonzero(np.isfinite(tilts)):
            forces[k], moments[k] = self._pad_film(k, x, y, tilts[k], speed)
        return tilts, forces, moments

    def static_force(self, x, y, speed):
        """Total film force ``(Fx, Fy)`` [N] on the journal at ``(x, y)`` [m] with all pads
        re-equilibrated (zero pivot moments), at spin speed ``speed`` [rad/s] > 0."""
        f = self._statics(x, y, speed)[1].sum(axis=0)
        return float(f[0]), float(f[1])

    def _reduced(self, x, y, tilts, speed, omega_w):
        """Sum of condensed pad coefficients (K, C) at whirl frequency omega_w [rad/s]."""
        K = np.zeros((2, 2))
        C = np.zeros((2, 2))
        for k in np.flatnonzero(np.isfinite(tilts)):
            _, _, k3, c3 = self._pad_film(k, x, y, tilts[k], speed, derivatives=True)
            kqq, kqd, kdq, kdd = k3[:2, :2], k3[:2, 2], k3[2, :2], k3[2, 2]
            cqq, cqd, cdq, cdd = c3[:2, :2], c3[:2, 2], c3[2, :2], c3[2, 2]
            if omega_w == 0.0:
                # Static limit of the exact reduction; C from its first order in omega.
                K += kqq - np.outer(kqd, kdq) / kdd
                C += (
                    cqq
                    - (np.outer(cqd, kdq) + np.outer(kqd, cdq)) / kdd
                    + np.outer(kqd, kdq) * cdd / kdd**2
                )
            else:
                z = k3 + 1j * omega_w * c3
                zr = z[:2, :2] - np.outer(z[:2, 2], z[2, :2]) / z[2, 2]
                K += zr.real
                C += zr.imag / omega_w
        return K, C

    # ------------------------------------------------------------------ bearing level
    def equilibrium(self, load, speed, max_iter=60):
        """Journal position and pad tilts balancing the static load.

        Newton iteration on the journal position using the exact static reduced stiffness
        as Jacobian (pads re-equilibrated at each iterate), with backtracking.

        Parameters
        ----------
        load : float
            Static load W [N], positive downwards (``-y``); film force = ``(0, +W)``.
        speed : float
            Spin speed Omega [rad/s], > 0.
        max_iter : int, optional
            Newton iteration limit.

        Returns
        -------
        TiltingPadEquilibrium
        """
        w = check_finite(_WHO, "load", load)
        omega = self._speed(speed)
        if w == 0.0 and self.preload == 0.0 and self.pivot_offset <= 0.5:
            raise BevelRotorError(
                f"{_WHO}: load must be nonzero when preload is 0 and pivot_offset <= 0.5 "
                f"(all pads unloaded, got {load!r})"
            )
        target = np.array([0.0, w])
        q = self._load_line_guess(w, omega)

        def evaluate(pos):
            state = self._statics(pos[0], pos[1], omega)
            # Force level of the convergence test: preload forces count, not only W.
            size = abs(w) + np.linalg.norm(state[1], axis=1).sum()
            return state, state[1].sum(axis=0) - target, size

        state, res, size = evaluate(q)
        for it in range(max_iter + 1):
            if np.linalg.norm(res) <= 1e-12 * size:
                break
            if it == max_iter:
                raise BevelRotorError(f"{_WHO}: static equilibrium not found for load {load!r} N")
            K, _ = self._reduced(q[0], q[1], state[0], omega, 0.0)
            # F(q + dq) ~ F(q) - K dq = target.
            dq = np.linalg.lstsq(K, res, rcond=None)[0]
            lam = 1.0
            while True:
                trial = q + lam * dq
                try:
                    t_new, r_new, s_new = evaluate(trial)
                    if np.linalg.norm(r_new) < (1.0 - 1e-4 * lam) * np.linalg.norm(res):
                        break
                except BevelRotorError:
                    pass  # step left the admissible region: shorten it
                lam *= 0.5
                if lam < 1e-12:
                    raise BevelRotorError(
                        f"{_WHO}: static equilibrium not found for load {load!r} N"
                    )
            q, state, res, size = trial, t_new, r_new, s_new
        tilts, forces, moments = state
        e = math.hypot(q[0], q[1])
        down = -1.0 if w >= 0 else 1.0  # unit load direction along y
        att = math.atan2(q[0] * -down, q[1] * down) if e > 0 else 0.0
        return TiltingPadEquilibrium(
            x=float(q[0]),
            y=float(q[1]),
            tilts=tilts,
            loaded=np.isfinite(tilts),
            pad_forces=forces,
            pad_moments=moments,
            eccentricity_ratio=e / self.bearing_clearance,
            attitude_angle=att,
            iterations=it,
        )

    def _load_line_guess(self, w, omega):
        """Start for Newton: journal on the load line where the vertical film force ~ W.

        Log-bisection on the displacement: with zero preload a pad's force grows like the
        square root of the journal's approach, so Newton from a fixed start converges
        slowly (or leaves the admissible region) at light loads.
        """
        if w == 0.0:
            return np.zeros(2)
        sgn = math.copysign(1.0, w)
        lo, hi = math.log(1e-12), math.log(2.0)  # displacement / c_b
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            try:
                fy = self.static_force(0.0, -sgn * math.exp(mid) * self.bearing_clearance, omega)[1]
                too_far = sgn * fy > abs(w)
            except BevelRotorError:
                too_far = True  # a pad film closes: beyond the equilibrium
            lo, hi = (lo, mid) if too_far else (mid, hi)
            # Within a factor 2, from below: Newton then converges monotonically on the
            # concave force-displacement curve and backtracking handles convex ones.
            if hi - lo < math.log(2.0):
                break
        return np.array([0.0, -sgn * math.exp(lo) * self.bearing_clearance])

    def eccentricity(self, load, speed):
        """Static eccentricity ratio ``|q|/c_b`` [-] and attitude angle [rad] for ``load`` [N]
        (positive downwards) at ``speed`` [rad/s]."""
        eq = self.equilibrium(load, speed)
        return eq.eccentricity_ratio, eq.attitude_angle

    def coefficients(self, load, speed, whirl_frequency=None):
        """Reduced 2x2 stiffness and damping with the pad tilts condensed out exactly.

        Parameters
        ----------
        load : float
            Static load W [N], positive downwards.
        speed : float
            Spin speed Omega [rad/s], > 0.
        whirl_frequency : float, optional
            Whirl frequency omega [rad/s] of the reduction; ``None`` (default) =
            synchronous (``omega = Omega``); ``0`` = static limit.

        Returns
        -------
        K : ndarray, shape (2, 2)
            [N/m], ``Re Z_red(omega)``.
        C : ndarray, shape (2, 2)
            [N s/m], ``Im Z_red(omega) / omega``.
        """
        omega = self._speed(speed)
        if whirl_frequency is None:
            omega_w = omega
        else:
            omega_w = check_finite(_WHO, "whirl_frequency", whirl_frequency)
        key = (check_finite(_WHO, "load", load), omega)
        cached = getattr(self, "_last_equilibrium", None)
        # Reuse the statics when only the whirl frequency changes (frequency sweeps).
        if cached is None or cached[0] != key:
            cached = (key, self.equilibrium(load, omega))
            self._last_equilibrium = cached
        eq = cached[1]
        return self._reduced(eq.x, eq.y, eq.tilts, omega, omega_w)

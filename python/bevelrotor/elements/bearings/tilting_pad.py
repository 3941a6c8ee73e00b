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
_TWO_PI = 2.0 * math.pi
_XG, _WG = np.polynomial.legendre.leggauss(_N_GAUSS)
_PANEL_STEPS = np.arange(_N_PANELS + 1, dtype=float)
_ARC_CANDIDATES = np.array([-1.0, 0.0, 1.0])
# Nodes and weights of composite_gauss on [lo, lo + span], as fractions of span.
_TAU = (((np.arange(_N_PANELS) + 0.5) / _N_PANELS)[:, None] + _XG / (2 * _N_PANELS)).ravel()
_OMEGA_W = np.tile(_WG / (2 * _N_PANELS), _N_PANELS)
# Entries (cc, cs, ss) = (0, 1, 2) of the 2x2 moment matrices, row-major.
_VV_INDEX = np.array([2, 3, 3, 4])
_VVD_INDEX = np.array([3, 2, 4, 3])
_VVD_SIGN = np.array([-1.0, 1.0, -1.0, 1.0])
_MAX_NEWTON = 60  # per pad-tilt solve; then the bracketing reference method takes over
_WARM_START_SIZE = 64  # stored solutions per bearing (starting guesses only)
_WARM_START_RANGE = 3.0  # max |log| distance in nondimensional load to reuse one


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
        # Per-pad constants of the vectorised film integration.
        self._ct = np.cos(self.pivot_angles)
        self._st = np.sin(self.pivot_angles)
        self._lead = self.pivot_angles - self.pivot_offset * self.pad_arc
        self._trail = self.pivot_angles + (1.0 - self.pivot_offset) * self.pad_arc
        # A pad arc <= pi meets at most one positive-pressure arc of the sinusoid G.
        self._n_arcs = 1 if self.pad_arc <= math.pi else 2
        # basis (cos, sin, R sin(phi)) = T (cos, sin) per pad.
        self._T = np.zeros((self.pads, 3, 2))
        self._T[:, 0, 0] = self._T[:, 1, 1] = 1.0
        self._T[:, 2, 0] = -self.radius * self._st
        self._T[:, 2, 1] = self.radius * self._ct
        self._starts = []  # nondimensional equilibria: starting guesses for Newton
        self._r_unloaded = -math.inf  # largest r/c_p found beyond the fold (offset pivots)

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

    # ------------------------------------------------------------------ all pads at once
    def _films(self, idx, xe, ye, speed, vxe=None, vye=None, derivatives=0, check=True):
        """Vectorised :meth:`_pad_film` for pads ``idx`` at *effective* journal positions.

        ``idx`` (n,) pad indices (repeats allowed), ``xe, ye`` (n,) effective journal
        position (``q + m c_p e_p + R delta e_t``), ``vxe, vye`` effective velocities
        (default 0).  Same quadrature as :meth:`_pad_film` (composite Gauss-Legendre,
        ``_N_PANELS`` x ``_N_GAUSS`` nodes on each positive-pressure arc), evaluated in one
        numpy pass.  All coefficients are weighted sums of ``(cos, sin)`` and their products
        over the nodes: with ``v = (cos, sin)``, ``v' = (-sin, cos)`` and the pad map
        ``T = [[1, 0], [0, 1], [-R sin(theta_k), R cos(theta_k)]]`` (``basis = T v``),

            K3 = R T [sum w1 v v'^T - sum w2 v v^T] T^T,   C3 = R T [sum w3 v v^T] T^T,

        ``w1 = w (Omega/2) mu L^3/h^3``, ``w2 = 3 w G mu L^3/h^4``, ``w3 = w mu L^3/h^3``.
        ``check=False`` skips the film-closure test (callers that stay inside ``u_max``).
        Returns ``(F (n, 2), M (n,))``, plus ``K3 (n, 3, 3)`` for ``derivatives >= 1`` and
        ``C3 (n, 3, 3)`` for ``derivatives >= 2``.
        """
        lead = self._lead[idx]
        trail = self._trail[idx]
        if check:
            self._check_films(idx, xe, ye, lead, trail)
        a = 0.5 * speed * xe
        b = -0.5 * speed * ye
        if vye is not None:
            a = a - vye
        if vxe is not None:
            b = b - vxe
        n = idx.size
        # Positive-pressure arcs (as positive_film_arcs): -G = rho sin(theta + beta) > 0.
        beta = np.arctan2(-b, -a)
        if self._n_arcs == 1:
            # A pad arc <= pi meets one positive half period of the sinusoid at most.
            sigma = np.mod(lead + beta, _TWO_PI)
            late = sigma >= math.pi  # the pad's leading edge is in a diverging film
            lo = lead + late * (_TWO_PI - sigma)
            span = np.minimum(trail, lo + (math.pi - (~late) * sigma)) - lo
            span *= (span > 1e-14) & ((a != 0.0) | (b != 0.0))
            theta = lo[:, None] + span[:, None] * _TAU
            w = span[:, None] * _OMEGA_W
        else:
            kk = np.floor((lead + beta) / _TWO_PI)
            base = _TWO_PI * (kk[:, None] + _ARC_CANDIDATES) - beta[:, None]
            lo = np.maximum(lead[:, None], base)
            span = np.minimum(trail[:, None], base + math.pi) - lo
            valid = (span > 1e-14) & ((a != 0.0) | (b != 0.0))[:, None]
            span = np.where(valid, span, 0.0)
            pick = np.argsort(-span, axis=1, kind="stable")[:, : self._n_arcs]
            span = np.take_along_axis(span, pick, axis=1)
            lo = np.where(span > 0.0, np.take_along_axis(lo, pick, axis=1), lead[:, None])
            theta = (lo[..., None] + span[..., None] * _TAU).reshape(n, -1)
            w = (span[..., None] * _OMEGA_W).reshape(n, -1)
        trig = np.empty((5,) + theta.shape)
        cos_t = np.cos(theta, out=trig[0])
        sin_t = np.sin(theta, out=trig[1])
        h = self.pad_clearance - xe[:, None] * cos_t - ye[:, None] * sin_t
        g = a[:, None] * sin_t + b[:, None] * cos_t
        wih3 = w * (self.viscosity * self.length**3) / (h * h * h)
        r_ = self.radius
        ct, st = self._ct[idx], self._st[idx]
        if not derivatives:
            force = -r_ * np.einsum("nm,anm->na", np.maximum(-g, 0.0) * wih3, trig[:2])
            moment = r_ * (-force[:, 0] * st + force[:, 1] * ct)
            return force, moment
        np.multiply(cos_t, cos_t, out=trig[2])
        np.multiply(cos_t, sin_t, out=trig[3])
        np.multiply(sin_t, sin_t, out=trig[4])
        wts = np.empty((3,) + theta.shape)
        np.multiply(np.maximum(-g, 0.0), wih3, out=wts[0])
        wts[1] = wih3
        np.multiply(wih3 / h, g, out=wts[2])
        sums = np.einsum("anm,bnm->nab", wts, trig)  # (n, 3, 5): (p, w3, w2/3) x (c, s, cc, cs, ss)
        force = -r_ * sums[:, 0, :2]
        moment = r_ * (-force[:, 0] * st + force[:, 1] * ct)
        # sum w1 v v'^T = (Omega/2) [[-cs, cc], [-ss, cs]],  sum w v v^T = [[cc, cs], [cs, ss]].
        a12 = (0.5 * speed) * sums[:, 1, _VVD_INDEX] * _VVD_SIGN - 3.0 * sums[:, 2, _VV_INDEX]
        T = self._T[idx]
        Tt = T.transpose(0, 2, 1)
        K3 = np.matmul(np.matmul(T, (r_ * a12).reshape(n, 2, 2)), Tt)
        if derivatives < 2:
            return force, moment, K3
        C3 = np.matmul(np.matmul(T, (r_ * sums[:, 1, _VV_INDEX]).reshape(n, 2, 2)), Tt)
        return force, moment, K3, C3

    def _check_films(self, idx, xe, ye, lead, trail):
        """Vectorised :meth:`_check_film`: raise unless h > 0 on every listed pad arc."""
        rho = np.hypot(xe, ye)
        zeta = np.arctan2(ye, xe)
        rel = np.mod(zeta - lead, _TWO_PI)
        closest = np.where(
            rel <= trail - lead, rho, rho * np.maximum(np.cos(lead - zeta), np.cos(trail - zeta))
        )
        bad = closest >= self.pad_clearance
        if bad.any():
            j = int(np.argmax(bad))
            raise BevelRotorError(
                f"{_WHO}: journal position or tilt closes the film of pad {int(idx[j])} (x, y) "
                f"effective = ({float(xe[j])!r}, {float(ye[j])!r}) m"
            )

    def _effective(self, idx, x, y, tilts):
        """Effective journal positions (xe, ye) seen by pads ``idx`` with ``tilts``."""
        pre = self.preload * self.pad_clearance
        ct, st = self._ct[idx], self._st[idx]
        rt = self.radius * tilts
        return x + pre * ct - rt * st, y + pre * st + rt * ct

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
    def _u_max(self, r_eff):
        """Tangential position ``u`` at which the film of a pad with approach ``r_eff`` closes."""
        cp = self.pad_clearance
        phi_t = (1.0 - self.pivot_offset) * self.pad_arc
        r_eff = np.asarray(r_eff, dtype=float)
        inside = np.arccos(np.clip(r_eff / cp, -1.0, 1.0)) <= phi_t
        return np.where(
            inside,
            np.sqrt(np.maximum(cp * cp - r_eff * r_eff, 0.0)),
            (cp - r_eff * math.cos(phi_t)) / math.sin(phi_t),
        )

    def _tilt_equilibrium(self, k, x, y, speed):
        """Tilt [rad] with zero pivot moment for pad k, or NaN if the pad is unloaded.

        Bracketing reference method (used where the Newton iteration of :meth:`_solve_pads`
        has no trusted answer).  The film depends on ``r`` (approach towards the pad, incl.
        preload) and ``u = q . e_t + R tilt``; the stable root of ``M(u)`` (``dM/du < 0``) is
        returned.  For ``r > 0``: at ``u = 0`` the film converges only ahead of the pivot
        (``M > 0``) and ``M -> -inf`` as the film closes on the trailing side, with one root
        in between.  For ``r <= 0`` and ``pivot_offset <= 0.5`` no loaded equilibrium
        exists; for an offset pivot (> 0.5) the loaded branch survives a small retreat of the
        journal down to a fold, located from the maximum of ``M(u)``.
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
            idx = np.full(grid.size, k)
            values = self._films(idx, *self._effective(idx, x, y, (grid - s_j) / r_), speed)[1]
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

    def _solve_pads(self, x, y, speed, guess=None):
        """Re-equilibrate all pads at journal centre ``(x, y)``: the fast path.

        The stable root of each loaded pad's pivot moment is found by a safeguarded Newton
        iteration, vectorised over the pads, on ``f(u) = M(u) (u_max - u)^2`` (same root;
        the factor removes the pole of ``M`` where the film closes), using the analytical
        ``dM/du``.  It stops when the Newton correction is below the reference tolerance
        (``1e-14 c_p + 4 eps |u|``) and keeps the last evaluated point, so forces, moments
        and ``K3`` are consistent with the returned tilts.  A root is accepted only with
        ``dM/du < 0`` (the stable, loaded branch, unique on ``(0, u_max)``); anything else
        falls back to the bracketing :meth:`_tilt_equilibrium`.

        ``guess`` (N,) start tilts [rad], NaN = none (then a fraction of ``u_max``).
        Returns tilts (N,) (NaN = unloaded), forces (N, 2), moments (N,), ``K3`` (N, 3, 3)
        (zero for unloaded pads).
        """
        n = self.pads
        cp = self.pad_clearance
        r_ = self.radius
        ct, st = self._ct, self._st
        r_all = x * ct + y * st + self.preload * cp
        s_all = -x * st + y * ct
        tilts = np.full(n, math.nan)
        forces = np.zeros((n, 2))
        moments = np.zeros(n)
        K3 = np.zeros((n, 3, 3))
        touch = r_all >= cp
        if touch.any():
            k = int(np.argmax(touch))
            raise BevelRotorError(
                f"{_WHO}: journal touches pad {k} at its pivot (x, y) = ({x!r}, {y!r}) m"
            )
        approaching = r_all > 1e-12 * cp
        cand = approaching.copy()
        if self.pivot_offset > 0.5:
            # Offset pivot: a retreating pad may still be on its loaded branch (above the
            # fold).  All pads share one geometry, and the fold is a single threshold of
            # r/c_p: an approach at or below one already found unloaded is unloaded too.
            cand |= (r_all > -cp) & (r_all > self._r_unloaded * cp)
        idx = np.flatnonzero(cand)
        if idx.size == 0:
            return tilts, forces, moments, K3
        r = r_all[idx]
        s_j = s_all[idx]
        u_max = self._u_max(r)
        hi = u_max * (1.0 - 1e-9)
        lo = np.zeros(idx.size)
        # Start: the guess where it is inside the bracket, else a fraction of u_max.
        u = np.where(r > 0.0, 0.4, 0.15) * u_max
        if guess is not None:
            ug = s_j + r_ * np.asarray(guess, dtype=float)[idx]
            ok = np.isfinite(ug) & (ug > 0.0) & (ug < hi)
            u = np.where(ok, ug, u)
        tol_abs = 1e-14 * cp
        eps4 = 4.0 * np.finfo(float).eps
        act = np.arange(idx.size)
        fallback = []
        for _ in range(_MAX_NEWTON):
            k_act = idx[act]
            ua = u[act]
            t_act = (ua - s_j[act]) / r_
            try:
                fa, ma, ka = self._films(k_act, *self._effective(k_act, x, y, t_act), speed,
                                         derivatives=1)
            except BevelRotorError:  # cannot happen inside (0, u_max); be safe
                fallback.extend(act.tolist())
                act = act[:0]
                break
            dm = -ka[:, 2, 2] / r_
            d = u_max[act] - ua
            f = ma * d * d
            df = dm * d * d - 2.0 * ma * d
            # The stable root lies to the right where M > 0 or M rises (left of the
            # maximum), to the left where M < 0 and falls.
            left = (f > 0.0) | (dm >= 0.0)
            lo_a = np.where(left, np.maximum(lo[act], ua), lo[act])
            hi_a = np.where(left, hi[act], np.minimum(hi[act], ua))
            lo[act], hi[act] = lo_a, hi_a
            newton = df < 0.0
            step = np.where(newton, -f / np.where(newton, df, -1.0), 0.0)
            tol = tol_abs + eps4 * np.abs(ua)
            conv = newton & (dm < 0.0) & ((np.abs(step) <= tol) | (f == 0.0))
            if conv.any():
                kc = k_act[conv]
                tilts[kc] = t_act[conv]
                forces[kc] = fa[conv]
                moments[kc] = ma[conv]
                K3[kc] = ka[conv]
            u_new = ua + step
            inside = newton & (u_new > lo_a) & (u_new < hi_a)
            u_new = np.where(inside, u_new, 0.5 * (lo_a + hi_a))
            u[act] = u_new
            # Give up on pads whose bracket collapsed without a stable root.
            stuck = ~conv & (hi_a - lo_a <= tol)
            fallback.extend(act[stuck].tolist())
            act = act[~conv & ~stuck]
            if act.size == 0:
                break
        fallback.extend(act.tolist())
        for j in fallback:
            k = int(idx[j])
            t = self._tilt_equilibrium(k, x, y, speed)
            if math.isnan(t):
                if not r[j] > 1e-12 * cp:
                    self._r_unloaded = max(self._r_unloaded, r[j] / cp)
                continue
            kk = np.array([k])
            fk, mk, kk3 = self._films(kk, *self._effective(kk, x, y, np.array([t])), speed,
                                      derivatives=1)
            tilts[k], forces[k], moments[k], K3[k] = t, fk[0], mk[0], kk3[0]
        return tilts, forces, moments, K3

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
        return self._solve_pads(x, y, omega)[0]

    def _statics(self, x, y, speed):
        """Re-equilibrated tilts, pad forces (N, 2) [N] and moments (N,) [N m]."""
        return self._solve_pads(x, y, speed)[:3]

    def static_force(self, x, y, speed):
        """Total film force ``(Fx, Fy)`` [N] on the journal at ``(x, y)`` [m] with all pads
        re-equilibrated (zero pivot moments), at spin speed ``speed`` [rad/s] > 0."""
        f = self._statics(x, y, speed)[1].sum(axis=0)
        return float(f[0]), float(f[1])

    @staticmethod
    def _condense(k3, c3, omega_w):
        """Sum over pads of the condensed coefficients (K, C) from stacked ``k3``/``c3``."""
        kqq, kqd, kdq, kdd = k3[:, :2, :2], k3[:, :2, 2], k3[:, 2, :2], k3[:, 2, 2]
        if c3 is None:
            return (kqq - kqd[:, :, None] * kdq[:, None, :] / kdd[:, None, None]).sum(axis=0), None
        cqq, cqd, cdq, cdd = c3[:, :2, :2], c3[:, :2, 2], c3[:, 2, :2], c3[:, 2, 2]
        if omega_w == 0.0:
            # Static limit of the exact reduction; C from its first order in omega.
            kk = kqd[:, :, None] * kdq[:, None, :]
            K = kqq - kk / kdd[:, None, None]
            C = (
                cqq
                - (cqd[:, :, None] * kdq[:, None, :] + kqd[:, :, None] * cdq[:, None, :])
                / kdd[:, None, None]
                + kk * (cdd / kdd**2)[:, None, None]
            )
            return K.sum(axis=0), C.sum(axis=0)
        z = k3 + 1j * omega_w * c3
        zr = z[:, :2, :2] - z[:, :2, 2][:, :, None] * z[:, 2, :2][:, None, :] / z[:, 2, 2][:, None, None]
        zr = zr.sum(axis=0)
        return zr.real, zr.imag / omega_w

    def _reduced(self, x, y, tilts, speed, omega_w):
        """Sum of condensed pad coefficients (K, C) at whirl frequency omega_w [rad/s]."""
        idx = np.flatnonzero(np.isfinite(tilts))
        if idx.size == 0:
            return np.zeros((2, 2)), np.zeros((2, 2))
        _, _, k3, c3 = self._films(idx, *self._effective(idx, x, y, tilts[idx]), speed,
                                   derivatives=2)
        return self._condense(k3, c3, omega_w)

    # ------------------------------------------------------------------ bearing level
    def equilibrium(self, load, speed, max_iter=60):
        """Journal position and pad tilts balancing the static load.

        Newton iteration on the journal position using the exact static reduced stiffness
        as Jacobian (pads re-equilibrated at each iterate), with backtracking.  The start is
        the nearest earlier solution of this bearing in the nondimensional load
        ``W / force_scale(speed)`` (the static problem depends on nothing else), else a
        log-bisection along the load line.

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
        zeta = w / self.force_scale(omega)
        result = None
        start = self._warm_start(zeta)
        if start is not None:
            try:
                result = self._newton(w, omega, start[:2], start[2], max_iter, load)
            except BevelRotorError:
                result = None  # e.g. a pad set change on the way: start again, cold
        if result is None:
            q0, guess = self._load_line_guess(w, omega)
            result = self._newton(w, omega, q0, guess, max_iter, load)
        q, (tilts, forces, moments, _), it = result
        self._remember(zeta, q, tilts)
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

    def _newton(self, w, omega, q, guess, max_iter, load):
        """Newton iteration on the journal position (the reference scheme, fast pad solves).

        Returns ``(q, (tilts, forces, moments, K3), iterations)``.
        """
        target = np.array([0.0, w])
        q = np.asarray(q, dtype=float)

        def evaluate(pos, tilt_guess):
            state = self._solve_pads(pos[0], pos[1], omega, tilt_guess)
            # Force level of the convergence test: preload forces count, not only W.
            size = abs(w) + np.linalg.norm(state[1], axis=1).sum()
            return state, state[1].sum(axis=0) - target, size

        state, res, size = evaluate(q, guess)
        for it in range(max_iter + 1):
            if np.linalg.norm(res) <= 1e-12 * size:
                break
            if it == max_iter:
                raise BevelRotorError(f"{_WHO}: static equilibrium not found for load {load!r} N")
            tilts, _, _, k3 = state
            loaded = np.isfinite(tilts)
            K, _ = self._condense(k3[loaded], None, 0.0)
            # F(q + dq) ~ F(q) - K dq = target.
            dq = np.linalg.lstsq(K, res, rcond=None)[0]
            # First-order tilt change of the loaded pads along dq (pad moment equations).
            dtilt = np.full(self.pads, math.nan)
            dtilt[loaded] = -(k3[loaded, 2, :2] @ dq) / k3[loaded, 2, 2]
            lam = 1.0
            res_norm = np.linalg.norm(res)
            while True:
                trial = q + lam * dq
                try:
                    s_new, r_new, z_new = evaluate(trial, tilts + lam * dtilt)
                    if np.linalg.norm(r_new) < (1.0 - 1e-4 * lam) * res_norm:
                        break
                except BevelRotorError:
                    pass  # step left the admissible region: shorten it
                lam *= 0.5
                if lam < 1e-12:
                    raise BevelRotorError(
                        f"{_WHO}: static equilibrium not found for load {load!r} N"
                    )
            q, state, res, size = trial, s_new, r_new, z_new
        return q, state, it

    def _warm_start(self, zeta):
        """Start ``(x, y, tilts)`` from the stored solution nearest in nondimensional load.

        Positions scale with ``c_p`` and ``R tilt / c_p`` is dimensionless; only a start
        for Newton, never the answer.
        """
        if zeta == 0.0 or not self._starts:
            return None
        lz = math.log(abs(zeta))
        best = None
        for entry in self._starts:
            if entry[0] == (zeta > 0.0):
                dist = abs(entry[1] - lz)
                if best is None or dist < best[0]:
                    best = (dist, entry)
        if best is None or best[0] > _WARM_START_RANGE:
            return None
        cp = self.pad_clearance
        entry = best[1]
        return entry[2] * cp, entry[3] * cp, entry[4] * (cp / self.radius)

    def _remember(self, zeta, q, tilts):
        if zeta == 0.0:
            return
        cp = self.pad_clearance
        entry = (zeta > 0.0, math.log(abs(zeta)), q[0] / cp, q[1] / cp,
                 tilts * (self.radius / cp))
        self._starts.append(entry)
        if len(self._starts) > _WARM_START_SIZE:
            del self._starts[0]

    def _load_line_guess(self, w, omega):
        """Start for Newton: journal on the load line where the vertical film force ~ W.

        Log-bisection on the displacement: with zero preload a pad's force grows like the
        square root of the journal's approach, so Newton from a fixed start converges
        slowly (or leaves the admissible region) at light loads.  Returns the start and the
        pad tilts there (a start for the pad iterations).
        """
        if w == 0.0:
            return np.zeros(2), None
        sgn = math.copysign(1.0, w)
        lo, hi = math.log(1e-12), math.log(2.0)  # displacement / c_b
        cp, cb, r_ = self.pad_clearance, self.bearing_clearance, self.radius
        ct, st = self._ct, self._st
        u_frac = np.full(self.pads, math.nan)  # last pad solution, as a fraction of u_max
        guess_lo = None
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            y = -sgn * math.exp(mid) * cb
            # Start the pads at the fractions of u_max found at the previous point.
            r_eff = y * st + self.preload * cp
            guess = (u_frac * self._u_max(r_eff) - y * ct) / r_
            try:
                tilts, forces = self._solve_pads(0.0, y, omega, guess)[:2]
                too_far = sgn * forces[:, 1].sum() > abs(w)
                with np.errstate(invalid="ignore"):
                    u_frac = (y * ct + r_ * tilts) / self._u_max(r_eff)
            except BevelRotorError:
                too_far = True  # a pad film closes: beyond the equilibrium
            if too_far:
                hi = mid
            else:
                lo = mid
                guess_lo = tilts
            # Within a factor 2, from below: Newton then converges monotonically on the
            # concave force-displacement curve and backtracking handles convex ones.
            if hi - lo < math.log(2.0):
                break
        return np.array([0.0, -sgn * math.exp(lo) * cb]), guess_lo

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

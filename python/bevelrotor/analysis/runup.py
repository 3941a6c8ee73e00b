"""Run-up and coast-down through the critical speeds: speed-scheduled equations of motion.

With the rotor-1 speed Omega(t) and angle phi(t) prescribed by a :class:`SpeedProfile`, the
reduced equations

    M q'' + (C(Omega) + Omega G1) q' + (K(Omega) + Omega' K_st) q = T^T Q(t)

are integrated with the bearing coefficients interpolated on a speed grid
(:mod:`bevelrotor.analysis.speed_grid`, rule stated there) and an exponential integrator with the
speed frozen per step (:mod:`bevelrotor.analysis.runup_step`). K_st, the angular-acceleration
stiffness of the spinning sections (:func:`speed_grid.accel_stiffness`; derivation in
docs/runup.md), is the one-sided half of the gyroscopic matrix: K_st - K_st^T = G1.

Loads (the force definitions of :mod:`bevelrotor.analysis.harmonic`, so a constant-speed run is
the steady response of eq. (16)):

* **unbalance** m e at a node of rotor i, turning with rotor i's angle phi_i = r_i phi (+ phase):
  the point mass at e (cos phi_i, s_i sin phi_i) has acceleration
  e (-phi_i'^2 (cos, s_i sin) + phi_i'' (-sin, s_i cos)), so the force it puts on the shaft is

      F_x = m e (Omega_i^2 cos phi_i + Omega_i' sin phi_i),
      F_y = s_i m e (Omega_i^2 sin phi_i - Omega_i' cos phi_i),

  i.e. Q(t) = Re(m e (Omega_i^2 - j Omega_i') e^{j phi_i} [1, -j s_i]). (The angular-acceleration
  term has this sign: it keeps the centre of mass of a free rotor at rest, which a test checks;
  written as +Omega' [-sin, cos] it would have the opposite sign.)
* **torque**, eq. (18) at the rotor's own angle: M0 sin(n phi_i) on the node's theta,
  Q = Re(-j M0 e^{j n phi_i}).

Both are Re(a(t) Qhat e^{j nu phi(t)}) with nu = r_i (times n for the torque) and a slowly varying
complex amplitude a(t) = Omega_i^2 - j Omega_i' (unbalance) or 1 (torque).

Envelope: the response is cut into excitation cycles (nu phi advances by 2 pi). Per cycle the
lateral amplitude is the largest radial displacement sqrt(x^2 + y^2) -- at steady state the
major semi-axis of the orbit, the ``lateral`` amplitude of eq. (17) -- and the axial and
torsional amplitudes are half the peak-to-peak value (the steady |Z|, |Theta|, unaffected by a
slow rigid-body drift). Each cycle is placed at its mean speed.

Quasi-steady sweep rate: a mode of natural frequency w_n and damping ratio zeta passes its
resonance quasi-statically when the dimensionless sweep rate eta = |Omega'| / w_n^2 is well below
zeta^2 (the time to sweep the half-power band, 2 zeta w_n / |Omega'|, is then long against the
decay time 1 / (zeta w_n)); :func:`quasi_steady_rate` returns 0.05 zeta^2 w_n^2, at which the
peak differs from the steady one by well under 1 % (checked in the tests).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bevelrotor import BevelRotorError
from bevelrotor.analysis import harmonic
from bevelrotor.analysis.runup_step import PROP_TOL, Propagators, forcing, march
from bevelrotor.analysis.speed_grid import TOLERANCE, build_grid

RPM = np.pi / 30.0
DEFAULT_STEP = 1e-4
#: steps per block over which the state matrix is frozen at the block's midpoint speed
REFREEZE = 10


# ---------------------------------------------------------------------- speed profiles
MAX_PROFILE_BYTES = 10_000_000  #: largest --profile file read [bytes] (a regular file only)
MAX_PROFILE_ROWS = 100_000  #: most (time, speed) points of a --profile


class SpeedProfile:
    """Piecewise-linear rotor-1 speed Omega(t) [rad/s] through (time [s], speed [rad/s]) points.

    Constant speed and a linear ramp are the one- and two-segment cases. The angle
    phi(t) = int_t0^t Omega is exact (piecewise quadratic), phi(t0) = 0. Past the last point the
    speed is held.
    """

    def __init__(self, times, speeds, source: str = "profile"):
        t = np.asarray(times, float)
        w = np.asarray(speeds, float)
        if t.ndim != 1 or t.shape != w.shape or len(t) < 2:
            raise BevelRotorError(f"{source}: a speed profile needs at least two (time, speed) points")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
            raise BevelRotorError(f"{source}: times and speeds must be finite numbers")
        if np.any(np.diff(t) <= 0):
            i = int(np.argmax(np.diff(t) <= 0)) + 1
            raise BevelRotorError(f"{source}: row {i + 1}: times must increase (got {t[i]:g} s after {t[i - 1]:g} s)")
        if np.any(w < 0):
            i = int(np.argmax(w < 0))
            raise BevelRotorError(
                f"{source}: row {i + 1}: speed {w[i] / RPM:g} rpm is negative (rotor 1 turns "
                "forwards; a reversal is not modelled)"
            )
        self.t, self.w = t, w
        self.slope = np.diff(w) / np.diff(t)
        self.phi = np.r_[0.0, np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))]

    @classmethod
    def constant(cls, speed, duration):
        return cls([0.0, duration], [speed, speed])

    @classmethod
    def ramp(cls, start, stop, duration):
        return cls([0.0, duration], [start, stop])

    @classmethod
    def from_csv(cls, path):
        """Two columns, ``time_s`` and ``speed_rpm`` (a header row with these names, or none)."""
        import os
        import stat

        p = Path(path)
        try:
            st = os.stat(p)
            if not stat.S_ISREG(st.st_mode):
                raise BevelRotorError(f"--profile {path}: not a regular file (a FIFO, device or folder is never read)")
            if st.st_size > MAX_PROFILE_BYTES:
                raise BevelRotorError(
                    f"--profile {path}: {st.st_size} bytes, more than the {MAX_PROFILE_BYTES} a speed profile may have"
                )
            with open(p, encoding="utf-8") as fh:
                text = fh.read(MAX_PROFILE_BYTES + 1)
            rows = list(csv.reader(text.splitlines()))
        except (OSError, UnicodeDecodeError, csv.Error) as e:
            raise BevelRotorError(
                f"--profile {path}: cannot read the speed profile ({getattr(e, 'strerror', None) or e})"
            ) from None
        if len(rows) > MAX_PROFILE_ROWS:
            raise BevelRotorError(f"--profile {path}: {len(rows)} rows, more than {MAX_PROFILE_ROWS}")
        rows = [r for r in rows if r and not r[0].lstrip().startswith("#")]
        if rows and not _is_number(rows[0][0]):
            head = [c.strip() for c in rows[0]]
            if head[:2] != ["time_s", "speed_rpm"]:
                raise BevelRotorError(f"{path}: row 1: header must be time_s,speed_rpm (got {','.join(head)})")
            rows = rows[1:]
        t, w = [], []
        for i, r in enumerate(rows):
            if len(r) < 2 or not (_is_number(r[0]) and _is_number(r[1])):
                raise BevelRotorError(f"{path}: row {i + 1}: expected two numbers time_s,speed_rpm, got {','.join(r)}")
            t.append(float(r[0]))
            w.append(float(r[1]) * RPM)
        return cls(t, w, source=str(path))

    @property
    def start(self) -> float:
        return float(self.t[0])

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def _seg(self, t):
        return np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2)

    def speed(self, t):
        t = np.asarray(t, float)
        k = self._seg(t)
        tt = np.clip(t, self.t[0], self.t[-1])
        return self.w[k] + self.slope[k] * (tt - self.t[k])

    def accel(self, t):
        t = np.asarray(t, float)
        a = self.slope[self._seg(t)]
        return np.where((t < self.t[0]) | (t > self.t[-1]), 0.0, a)

    def angle(self, t):
        t = np.asarray(t, float)
        k = self._seg(t)
        tt = np.clip(t, self.t[0], self.t[-1])
        d = tt - self.t[k]
        base = self.phi[k] + self.w[k] * d + 0.5 * self.slope[k] * d * d
        return base + self.w[-1] * np.maximum(t - self.t[-1], 0.0)


def _is_number(s) -> bool:
    try:
        return math.isfinite(float(s))
    except ValueError:
        return False


# ---------------------------------------------------------------------- loads
@dataclass
class Load:
    """A load Re(a(t) Qhat e^{j nu phi(t)}) on the full coordinates (see the module doc)."""

    kind: str  # "unbalance" | "torque"
    node: object
    Qhat: np.ndarray  # (n_full,) complex [kg m (unbalance) or N m]
    nu: float  # carrier factor: the load's frequency is nu * Omega [rad/s]
    ratio: float = 1.0  # speed ratio of the loaded rotor

    def amplitude(self, speed, accel):
        """a(t) for rotor-1 speed [rad/s] and acceleration [rad/s^2] (arrays)."""
        if self.kind == "unbalance":
            w = self.ratio * np.asarray(speed)
            return w * w - 1j * self.ratio * np.asarray(accel)
        return np.ones(np.shape(speed), complex)


def check_cycles(profile: SpeedProfile, loads) -> None:
    """One-line error (naming --duration / --profile) when the run spans less than one cycle of
    its slowest excitation: the envelope (one value per cycle) would be empty."""
    if not loads:
        return
    nu = min(abs(ld.nu) for ld in loads)
    cycles = float(profile.angle(profile.t[-1])) * nu / (2 * np.pi)
    if not cycles >= 1.0:
        mean = float(profile.angle(profile.t[-1])) / max(profile.duration, 1e-300)
        need = 2 * np.pi / (nu * mean) if mean > 0 else math.inf
        raise BevelRotorError(
            f"--duration {profile.duration:g}: the run spans {cycles:.3g} excitation cycles; the "
            f"envelope needs at least one (at this mean speed, --duration >= {need:.3g} s)"
        )


def unbalance_load(model, node, mass_eccentricity: float, phase: float = 0.0) -> Load:
    """The unbalance of :func:`harmonic.unbalance` (m e [kg m], phase [rad]) as a time load."""
    exc = harmonic.unbalance(model, node, mass_eccentricity, 1.0, phase)
    r = exc.omega  # the rotor's speed at 1 rad/s of rotor 1
    return Load("unbalance", node, exc.Q / r**2, r, r)


def torque_load(model, node, amplitude: float, order: int) -> Load:
    """The torque M0 sin(n phi_i) of :func:`harmonic.torque` (eq. (18)) as a time load."""
    exc = harmonic.torque(model, node, amplitude, order, 1.0)
    return Load("torque", node, exc.Q, exc.omega, exc.omega / order)


def scenario_loads(model, sc, kind: str) -> list[Load]:
    """The scenario's ``excitations.<kind>`` (as ``response --excitation``) as time loads."""
    ex = sc.excitations.get(kind)
    if ex is None:
        raise BevelRotorError(f"{sc.train.source or sc.name}: excitations.{kind}: not defined in the scenario")
    if kind == "unbalance":
        return [unbalance_load(model, ex["node"], ex["mass_eccentricity"], ex.get("phase", 0.0))]
    return [torque_load(model, ex["node"], ex["amplitude"], ex["order"])]


# ---------------------------------------------------------------------- the run
@dataclass
class RunupResult:
    """Time series (every ``decimate``-th step) and per-cycle envelopes of a run-up.

    ``outputs`` maps (node, direction) to the displacement [m or rad]; ``envelope`` has
    ``speed`` [rad/s], ``time`` [s] per excitation cycle and, per node, ``lateral``, ``axial``
    [m], ``torsional`` [rad].
    """

    time: np.ndarray
    speed: np.ndarray
    outputs: dict
    envelope: dict
    nodes: list
    grid: object
    props: object
    final_state: np.ndarray
    info: dict = field(default_factory=dict)


def state_loads(grid, model, loads):
    """(b (nx, L) complex, nu (L,)) of the loads in state coordinates [q_r; q_r']."""
    n = grid.n
    b = np.zeros((2 * n, len(loads)), complex)
    for l, ld in enumerate(loads):
        b[n:, l] = np.linalg.solve(grid.M, grid.T.T @ ld.Qhat)
    return b, np.array([ld.nu for ld in loads], float)


def output_rows(model, grid, nodes):
    """Rows (x, y, z, theta per node) mapping the state to full displacements, and their keys
    (the export's displacement ports, :mod:`bevelrotor.export.output_rows`; a rigidly held DOF
    is a zero row)."""
    from bevelrotor.export import output_rows as orows
    from bevelrotor.export.ports import Output

    keys = [(nd, d) for nd in nodes for d in ("x", "y", "z", "theta")]
    r = orows.output_rows(model, float(grid.speeds[0]), [], [Output("dof", k) for k in keys])
    return np.hstack([r.Cq, r.Cv]), keys


def simulate(
    model,
    profile: SpeedProfile,
    loads,
    nodes,
    *,
    step: float = DEFAULT_STEP,
    duration=None,
    grid=None,
    grid_tol: float = TOLERANCE,
    prop_tol: float = PROP_TOL,
    props=None,
    x0=None,
    decimate: int = 1,
    refreeze: int = REFREEZE,
    progress=None,
    mean_mesh_ok: bool = False,
) -> RunupResult:
    """Integrate the run-up from rest (or ``x0``) over the profile (or ``duration`` [s]).

    Parameters
    ----------
    model : RotorTrain
    profile : SpeedProfile
    loads : list of Load
    nodes : list of node labels whose x, y, z, theta are recorded
    step : float
        Time step h [s].
    grid, props : optional prebuilt SpeedGrid / Propagators (reused across runs)
    x0 : ndarray, "orbit" or None
        Start state: None = at rest, "orbit" = on the steady orbit at the start speed
        (:func:`orbit_state`), or a state vector [q_r; q_r'].
    refreeze : int
        The state propagator E is frozen at the midpoint speed of blocks of this many steps
        (1: every step at its own midpoint, the exponential midpoint rule); the loads always
        use each step's own midpoint.
    decimate : int
        Keep every ``decimate``-th sample in the returned time series (envelopes use all).
    mean_mesh_ok : bool
        Accept a ``[meshes.periodic]`` table (integrated as its mean mesh): only for a table that
        changes nothing (:func:`bevelrotor.analysis.mesh_runup.is_mean_mesh`).
    """
    for i, (m, _) in enumerate(model.meshes):
        if getattr(m, "periodic", None) is not None and not mean_mesh_ok:  # never silently constant
            raise BevelRotorError(
                f"{model.locate(('meshes', i, 'periodic'))}: this integrator has no periodic mesh: "
                "use analysis.mesh_runup.runup_result (the runup command does)"
            )
    T = profile.duration if duration is None else float(duration)
    if not (step > 0 and math.isfinite(step)):
        raise BevelRotorError(f"--step {step:g}: must be a positive time step [s]")
    N = int(round(T / step))
    if N < 1 or abs(N * step - T) > 1e-9 * max(T, 1.0):
        raise BevelRotorError(f"--duration {T:g}: must be a positive whole number of steps of {step:g} s")
    t = profile.start + step * np.arange(N + 1)
    tm = t[:-1] + 0.5 * step
    wm = profile.speed(tm)
    if grid is None:
        grid = build_grid(model, float(profile.speed(t).min()), float(profile.speed(t).max()), grid_tol)
    wm_eval = np.maximum(wm, grid.speeds[0])  # oil film at rest: evaluated at the lowest grid speed
    if props is None:
        b, nu = state_loads(grid, model, loads)
        props = Propagators(grid, b, nu, step, prop_tol).build(float(wm_eval.min()), float(wm_eval.max()))
    first, weights = props.locate(wm_eval)
    K = max(int(refreeze), 1)
    tb = profile.start + step * (K * np.arange(-(-N // K)) + 0.5 * np.minimum(K, N - K * np.arange(-(-N // K))))
    bfirst, bweights = props.locate(np.maximum(profile.speed(tb), grid.speeds[0]))
    phi_n = profile.angle(t[:-1])
    am = profile.accel(tm)
    gamma = np.zeros((N, len(loads)), complex)
    for l, ld in enumerate(loads):
        gamma[:, l] = ld.amplitude(wm, am) * np.exp(1j * ld.nu * phi_n)
    rows, keys = output_rows(model, grid, nodes)
    speed0 = profile.speed(t[0])
    if x0 is None or (isinstance(x0, str) and x0 == "orbit"):
        xs = (
            orbit_state(grid, model, loads, max(float(speed0), float(grid.speeds[0])), float(profile.accel(t[0])))
            if x0 == "orbit"
            else np.zeros(2 * grid.n)
        )
    else:
        xs = np.asarray(x0, float)
    kick = (grid.accel_block(), am, step) if grid.Kst1 is not None else None
    Y, xf = march(
        props, xs, bfirst, bweights, forcing(props, first, weights, gamma), rows, progress=progress, kick=kick
    )
    speed = profile.speed(t)
    env = envelope(Y, keys, nodes, speed, profile.angle(t) * (loads[0].nu if loads else 1.0), t)
    dec = max(int(decimate), 1)
    outs = {k: Y[::dec, i] for i, k in enumerate(keys)}
    info = {
        "steps": N,
        "step_s": step,
        "grid_nodes": len(grid.speeds),
        "grid_max_error": grid.max_error,
        "propagator_cells": props.n_cells,
        "propagator_max_error": props.max_error,
        "matrix_exponentials": props.n_expm,
    }
    return RunupResult(t[::dec], speed[::dec], outs, env, list(nodes), grid, props, xf, info)


def orbit_state(grid, model, loads, speed: float, accel: float = 0.0) -> np.ndarray:
    """Start state on the steady orbit at ``speed`` [rad/s], phi = 0: x0 = Re X,
    (j nu Omega I - A) X = a b per load (the run then starts without a transient). At 0 rpm
    the matrix is -A, singular on a train with a rigid-body mode (a free twist): the static
    load m e alpha of an accelerating unbalance then has the minimum-norm deflection (no
    rigid-body part) when it does not drive that mode, and no orbit when it does."""
    A = grid.state_matrix(speed, accel)
    b, nu = state_loads(grid, model, loads)
    x = np.zeros(A.shape[0])
    for l, ld in enumerate(loads):
        a = complex(ld.amplitude(speed, accel))
        if a == 0:
            continue
        S, f = 1j * nu[l] * speed * np.eye(A.shape[0]) - A, a * b[:, l]
        try:
            X = np.linalg.solve(S, f)
        except np.linalg.LinAlgError:  # exactly singular: consistent only without a rigid-mode load
            X = np.linalg.lstsq(S, f, rcond=None)[0]
            if np.linalg.norm(S @ X - f) > 1e-8 * np.linalg.norm(f):
                X = X * np.nan
        if not np.all(np.isfinite(X)):
            raise BevelRotorError(
                f"--from / --speed {speed * 30 / math.pi:g} rpm: the excitation drives a rigid-body mode at "
                "its frequency, so there is no steady orbit to start on: use --from-rest"
            )
        x += X.real
    return x


def envelope(Y, keys, nodes, speed, carrier, time):
    """Per-cycle envelopes (module doc) from every-step samples Y (N+1, 4 per node)."""
    cyc = np.floor(carrier / (2 * np.pi) + 1e-12).astype(np.int64)
    starts = np.r_[0, np.nonzero(np.diff(cyc))[0] + 1]
    # complete cycles only: the last one may be cut by the end of the run
    bounds = list(zip(starts[:-1], starts[1:]))
    if not bounds:
        return {
            "speed": np.zeros(0),
            "time": np.zeros(0),
            **{nd: {"lateral": np.zeros(0), "axial": np.zeros(0), "torsional": np.zeros(0)} for nd in nodes},
        }
    s0 = np.array([a for a, _ in bounds])
    cnt = np.array([b - a for a, b in bounds])
    s_end = s0[-1] + cnt[-1]
    Yc = Y[:s_end]

    def red_max(v):
        return np.maximum.reduceat(v[:s_end], s0)

    def red_min(v):
        return np.minimum.reduceat(v[:s_end], s0)

    out = {"speed": np.add.reduceat(speed[:s_end], s0) / cnt, "time": np.add.reduceat(time[:s_end], s0) / cnt}
    idx = {k: i for i, k in enumerate(keys)}
    for nd in nodes:
        x, y = Yc[:, idx[(nd, "x")]], Yc[:, idx[(nd, "y")]]
        z, th = Yc[:, idx[(nd, "z")]], Yc[:, idx[(nd, "theta")]]
        out[nd] = {
            "lateral": red_max(np.hypot(x, y)),
            "axial": 0.5 * (red_max(z) - red_min(z)),
            "torsional": 0.5 * (red_max(th) - red_min(th)),
        }
    return out


def steady_curve(model, loads, nodes, speeds):
    """The steady response of eq. (16) (:func:`harmonic.response`) for the same loads, per speed."""
    rows = []
    for s in speeds:
        q = np.zeros(model.n, complex)
        for ld in loads:
            a = complex(ld.amplitude(s, 0.0))
            q = q + harmonic.response(model, s, harmonic.Excitation(a * ld.Qhat, ld.nu * s))
        rows.append(harmonic.amplitudes(model, q, nodes))
    return rows


def quasi_steady_rate(natural_frequency: float, damping_ratio: float) -> float:
    """Sweep rate [rad/s^2] at which a mode (w_n [rad/s], zeta) is passed quasi-statically (doc)."""
    return 0.05 * damping_ratio**2 * natural_frequency**2


def peak_speeds(speed, amp, min_prominence=0.05):
    """Speeds of the local maxima of ``amp`` with a prominence above ``min_prominence`` of its max."""
    from scipy.signal import find_peaks

    if len(amp) < 3:
        return np.zeros(0)
    i, _ = find_peaks(amp, prominence=min_prominence * float(np.max(amp)))
    return np.asarray(speed)[i]

"""Time integration with nonlinear plain journal bearings: fixed speed and run-up.

The plain journal bearings of a model are taken out of its linear matrices (their eight
coefficients subtracted) and put back as the nonlinear short-bearing film force
(:mod:`bevelrotor.elements.bearings.journal_nonlinear`) through the hook of
:mod:`bevelrotor.analysis.nonlinear_newmark`. Tilting-pad bearings stay linear (their
eight-coefficient model, condensed at the rotor's speed): stated, not hidden.

Coordinates. As in every linear analysis, q is measured from the static equilibrium: the journal
of a bearing is at ``p = p0(Omega) + z`` (``z = B^T q`` its x, y), ``p0`` the static position of
the bearing under its static load at the rotor's speed (:mod:`bevelrotor.analysis.clearance`),
and the force on the shaft is the film force minus the static one::

    dF = Q F'(Q^T (p0 + z), Q^T z', Omega_i) - Q F'(Q^T p0, 0, Omega_i)

(``F'`` in the bearing's load frame, ``Q`` the load frame of :mod:`bevelrotor.elements.supports`,
mirrored for a rotor spinning about -z). Linearised, ``dF = -(K z + C z')``: the linear model is
the small-orbit limit exactly (the Jacobian of the film force at the equilibrium is the eight
coefficients), and below the stability threshold a small unbalance gives the linear response.
In a run-up ``p0`` follows the speed quasi-statically (frozen per block, like the linear part);
the velocity of the static point (micrometres per second) is neglected, as in the linear run-up.

Validity: the journal must stay inside its clearance (``e/c < 1``): a step that leaves it is a
one-line error naming the bearing, the time and the speed (the model has no contact/rub).
"""

from __future__ import annotations

import math

import numpy as np

from bevelrotor import BevelRotorError
from bevelrotor.analysis import nonlinear_newmark as nm

RPM = math.pi / 30.0
#: largest e/c accepted during a run (the film force is singular at e/c = 1)
ECC_MAX = 0.999


class JournalBearings:
    """The model's plain journal bearings as one nonlinear element of :mod:`nonlinear_newmark`."""

    def __init__(self, model, supports=None):
        from bevelrotor.elements.bearings.journal_nonlinear import force_jacobian

        self._fj = force_jacobian
        self.model = model
        self.supports = [s for s in model.supports if s.kind == "journal"] if supports is None else list(supports)
        if not self.supports:
            raise BevelRotorError("--bearings nonlinear: the model has no plain journal bearing (kind = \"journal\")")
        T = model.T
        cols, self.Q, self.k, self.c, self.names = [], [], [], [], []
        for s in self.supports:
            ix, iy = s._xy()
            cols += [T[ix], T[iy]]
            Q = s.load_frame()
            if model.spin[model.rotor_of(s.node)] < 0:
                Q = Q @ np.diag([-1.0, 1.0])
            self.Q.append(Q)
            b = s.bearing
            self.k.append(b.viscosity * b.radius * b.length**3 / b.clearance**2)
            self.c.append(b.clearance)
            self.names.append(s.spec.name or s.describe())
        self.dofs = np.array(cols).T
        self.m = 2 * len(self.supports)
        self.force_scale = max(max(abs(s.load) for s in self.supports), 1.0)
        self.speed = None
        self._Qt = [((float(Q[0, 0]), float(Q[0, 1])), (float(Q[1, 0]), float(Q[1, 1]))) for Q in self.Q]
        self._ident = [bool(np.array_equal(Q, np.eye(2))) for Q in self.Q]
        self.last = np.zeros((len(self.supports), 2))
        self._eps = {}

    # ------------------------------------------------------------------ linear part
    def stamps(self, speed: float):
        """(K_j, C_j) reduced: the journals' eight-coefficient stamps at rotor-1 speed [rad/s]."""
        rs = self.model.rotor_speeds(speed)
        n = self.dofs.shape[0]
        K, C = np.zeros((n, n)), np.zeros((n, n))
        for j, s in enumerate(self.supports):
            k2, c2 = s.coefficients(rs)
            Bj = self.dofs[:, 2 * j : 2 * j + 2]
            K += Bj @ k2 @ Bj.T
            C += Bj @ c2 @ Bj.T
        return K, C

    # ------------------------------------------------------------------ the hook
    def set_speed(self, speed):
        rs = self.model.rotor_speeds(max(float(speed), self.model.min_speed or 0.0))
        self.speed = float(speed)
        self.w, self.p0, self.f0 = [], [], []
        for j, (s, k, c) in enumerate(zip(self.supports, self.k, self.c)):
            w = s.own_speed(rs)
            p0 = self._static_position(j, s, w)
            fx, fy, _, _ = self._fj(p0[0], p0[1], 0.0, 0.0, w, k, c)
            self.w.append(w)
            self.p0.append(p0)
            self.f0.append((fx, fy))
        self._p0t = [(float(p[0]), float(p[1])) for p in self.p0]

    def _static_position(self, j, s, w):
        """Static journal centre in the load frame: :meth:`PlainJournalBearing.static_position`,
        the load equation f(eps) = 4 W / A solved by Newton from the previous block's eps (a run-up
        moves it little per block; brentq, as there, on the first call or if Newton strays)."""
        from bevelrotor.elements.bearings.journal import (
            short_bearing_attitude_angle,
            short_bearing_load_function,
        )

        b = s.bearing
        target = 4.0 * abs(s.load) / b.force_scale(w)
        eps = self._eps.get(j)
        ok = False
        if eps is not None:
            for _ in range(20):
                f = float(short_bearing_load_function(eps)) - target
                d = 1e-7
                df = (float(short_bearing_load_function(eps + d)) - float(short_bearing_load_function(eps - d))) / (
                    2 * d
                )
                step = f / df
                eps -= step
                if not 0 < eps < 1:
                    break
                if abs(step) < 1e-15:
                    ok = True
                    break
        if not ok:
            eps = b.eccentricity(s.load, w)[0]
        self._eps[j] = eps
        att = float(short_bearing_attitude_angle(eps))
        e = eps * b.clearance
        sign = -1.0 if s.load < 0 else 1.0
        return np.array([sign * e * math.sin(att), -sign * e * math.cos(att)])

    def positions(self, z):
        """Journal centres (nb, 2) [m] in the load frames for bearing DOFs z (m,)."""
        return np.array([Q.T @ z[2 * j : 2 * j + 2] + p0 for j, (Q, p0) in enumerate(zip(self.Q, self.p0))])

    def _fail(self, j, ecc, t):
        ok = float(np.max(np.hypot(self.last[:, 0], self.last[:, 1]) / np.array(self.c)))
        raise nm.OutsideRange(
            f"{self.names[j]} (node {self.supports[j].node}): the journal reaches e/c = {ecc:.4g} >= {ECC_MAX} "
            f"at t = {t:.6g} s, {self.speed / RPM:.6g} rpm (last accepted state e/c = {ok:.4g}): the step cannot "
            "keep the journal inside its clearance (the orbit reaches the clearance, or the load is too violent for "
            "this step: reduce --step); contact/rub is not modelled, the run stops here"
        )

    def evaluate(self, z, w, t):
        """Film forces minus the static ones on the journal DOFs, their Jacobians; the journal
        positions of this call are kept in ``last`` (nb, 2) and e/c checked (< ``ECC_MAX``)."""
        F, J = self.evaluate_stacked(np.r_[z, w], t)
        return F, J[:, : self.m], J[:, self.m :]

    def evaluate_stacked(self, zw, t):
        """:meth:`evaluate` on ``zw = [z; w]``, the Jacobian as one (m, 2m) array ``[J_z, J_w]``."""
        m = self.m
        F = [0.0] * m
        J = [[0.0] * (2 * m) for _ in range(m)]  # filled as floats, converted once (small m)
        fj = self._fj
        zl = zw.tolist()
        for j in range(len(self.supports)):
            (q00, q01), (q10, q11) = self._Qt[j]
            zx, zy, wx, wy = zl[2 * j], zl[2 * j + 1], zl[m + 2 * j], zl[m + 2 * j + 1]
            # load frame: p' = Q^T z + p0, v' = Q^T w
            px = q00 * zx + q10 * zy + self._p0t[j][0]
            py = q01 * zx + q11 * zy + self._p0t[j][1]
            ecc = math.hypot(px, py) / self.c[j]
            if not ecc < ECC_MAX:
                self._fail(j, ecc, t)
            self.last[j, 0], self.last[j, 1] = px, py
            vx = q00 * wx + q10 * wy
            vy = q01 * wx + q11 * wy
            fx, fy, jq, jv = fj(px, py, vx, vy, self.w[j], self.k[j], self.c[j])
            fx -= self.f0[j][0]
            fy -= self.f0[j][1]
            if not self._ident[j]:  # back to the rotor frame: F = Q F', J = Q J' Q^T
                Q = self.Q[j]
                fx, fy = (Q @ (fx, fy)).tolist()
                jq = (Q @ np.array(jq) @ Q.T).tolist()
                jv = (Q @ np.array(jv) @ Q.T).tolist()
            i = 2 * j
            F[i], F[i + 1] = fx, fy
            J[i][i], J[i][i + 1] = jq[0]
            J[i + 1][i], J[i + 1][i + 1] = jq[1]
            J[i][m + i], J[i][m + i + 1] = jv[0]
            J[i + 1][m + i], J[i + 1][m + i + 1] = jv[1]
        return np.array(F), np.array(J)


def check_bearings(model):
    """One-line errors for bad bearing data relevant to the nonlinear film (the scenario checks
    positivity; this names the key for a programmatic model too)."""
    for s in model.supports:
        if s.kind != "journal":
            continue
        b = s.bearing
        for key, val in (("radial_clearance", b.clearance), ("viscosity", b.viscosity)):
            if not (math.isfinite(val) and val > 0):
                raise BevelRotorError(f"{s.where()}: {key} = {val!r}: must be > 0 for the nonlinear film")


class Linear:
    """The linear part ``(K, D)(speed, t)``: the model's reduced matrices (bearings interpolated on
    the run-up's speed grid, :mod:`bevelrotor.analysis.speed_grid`, its cubic rule; exact at one
    speed) minus the journal stamps, plus the gyroscopics and, when ``accel`` (``accel(t)``
    [rad/s^2], the profile's) is given, the angular-acceleration stiffness Omega' K_st of the
    linear run-up."""

    def __init__(self, model, journals, lo, hi=None, accel=None):
        from bevelrotor.analysis.speed_grid import build_grid

        self.grid = build_grid(model, lo, lo if hi is None else hi)
        gs = self.grid.speeds
        st = [journals.stamps(w) for w in gs]
        self.K = self.grid.K - np.array([a for a, _ in st])
        self.C = self.grid.C - np.array([b for _, b in st])
        self.G1 = self.grid.G1
        self.M = self.grid.M
        self.Kst1 = getattr(self.grid, "Kst1", None)
        self.accel = accel

    def __call__(self, speed, t=None):
        g = self.grid
        if len(g.speeds) == 1:
            K, C = self.K[0], self.C[0]
        else:
            j, w = g.weights(float(speed))
            K = np.tensordot(w, self.K[j : j + len(w)], axes=1)
            C = np.tensordot(w, self.C[j : j + len(w)], axes=1)
        if self.accel is not None and t is not None and self.Kst1 is not None:
            a = float(self.accel(t))
            if a:
                K = K + a * self.Kst1
        return K, C + speed * self.G1


def time_grid(profile, step, duration=None):
    """Steps of a run over ``profile``: ``(N, t, speed)``, N steps of ``step`` [s] over ``duration``
    [s] (default: the profile's), ``t`` (N + 1,) [s] and the rotor-1 speed there [rad/s].  Bad
    ``--step`` / ``--duration`` raise :class:`BevelRotorError` naming the option."""
    T = profile.duration if duration is None else float(duration)
    if not (step > 0 and math.isfinite(step)):
        raise BevelRotorError(f"--step {step:g}: must be a positive time step [s]")
    N = int(round(T / step))
    if N < 1:
        raise BevelRotorError(f"--duration {T:g}: must be at least one step of {step:g} s")
    t = profile.start + step * np.arange(N + 1)
    return N, t, profile.speed(t)


def external_load(model, loads, profile, t, sp, phi, n):
    """``(accel, F)``: the rotor-1 acceleration [rad/s^2] at ``t`` and the reduced external load
    F (len(t), n) of ``loads`` (amplitude(speed, accel) e^{i nu phi} along their Qhat, real part)."""
    Tt = model.T.T
    Qr = [Tt @ ld.Qhat for ld in loads]
    am = profile.accel(t)
    amp = (
        np.array([ld.amplitude(sp, am) * np.exp(1j * ld.nu * phi) for ld in loads]) if loads else np.zeros((0, len(t)))
    )
    Fext = (amp.T @ np.array(Qr)).real if loads else np.zeros((len(t), n))
    return am, Fext


def march_profile(lin, elements, Fext, profile, step, N, xs, refreeze, record, progress):
    """:func:`nonlinear_newmark.march` of ``lin`` (a :class:`Linear`) with ``elements`` from the
    state ``xs`` = [q; q'] over N steps along ``profile``'s speed, under the load rows ``Fext``."""
    n = lin.M.shape[0]
    return nm.march(
        lin.M,
        lin,
        elements,
        lambda k: Fext[k],
        lambda tt: float(profile.speed(tt)),
        step,
        N,
        q0=xs[:n],
        v0=xs[n:],
        refreeze=refreeze,
        record=record,
        t0=profile.start,
        progress=progress,
    )


def run(
    model, profile, loads, nodes, *, step, duration=None, x0=None, refreeze=nm.REFREEZE, progress=None, keep_every=1
):
    """Nonlinear run over a :class:`~bevelrotor.analysis.runup.SpeedProfile` (constant speed or a
    ramp) under :class:`~bevelrotor.analysis.runup.Load` s.

    Parameters
    ----------
    x0 : None, "orbit" or ndarray
        Start at rest, on the *linear* steady orbit at the start speed (then the nonlinear run
        starts with a small transient where the two differ), or a state [q; q'].

    Returns
    -------
    dict with ``time``, ``speed`` [rad/s] (every ``keep_every``-th step), ``Y`` (per step, rows of
    x, y, z, theta per node: :func:`bevelrotor.analysis.runup.output_rows`), ``keys``, the journal
    positions ``journal`` (n_t, nb, 2) [m] in the load frames, ``ecc`` (n_t, nb) e/c, ``names``,
    ``envelope`` (per excitation cycle, as :func:`bevelrotor.analysis.runup.envelope`), the final
    state ``x`` and ``info``.
    """
    from bevelrotor.analysis import runup as ru

    check_bearings(model)
    for i, (m, _) in enumerate(model.meshes):
        if getattr(m, "periodic", None) is not None:  # issue 18's k(t) is not in this stepper: never silently constant
            raise BevelRotorError(
                f"{model.locate(('meshes', i, 'periodic'))}: this stepper has no periodic mesh: use "
                "analysis.mesh_runup.run(..., bearings='nonlinear') (runup and simulate do)"
            )
    N, t, sp = time_grid(profile, step, duration)
    lo, hi = float(sp.min()), float(sp.max())
    if lo <= 0:
        raise BevelRotorError("--bearings nonlinear: the speed must stay > 0 (no hydrodynamic film at rest)")
    jb = JournalBearings(model)
    lin = Linear(model, jb, lo, hi if hi > lo else None, accel=profile.accel)
    n = lin.M.shape[0]
    ph = profile.angle(t)
    am, Fext = external_load(model, loads, profile, t, sp, ph, n)
    rows, keys = ru.output_rows(model, lin.grid, nodes)
    if isinstance(x0, str) and x0 == "orbit":
        xs = ru.orbit_state(lin.grid, model, loads, float(sp[0]), float(am[0]))
    elif x0 is None:
        xs = np.zeros(2 * n)
    else:
        xs = np.asarray(x0, float)
    Y = np.empty((N + 1, rows.shape[0]))
    nb = len(jb.supports)
    J = np.empty((N + 1, nb, 2))
    xbuf = np.empty(2 * n)

    def record(k, q, v, a, u):
        xbuf[:n], xbuf[n:] = q, v
        Y[k] = rows @ xbuf
        J[k] = jb.last  # the last Newton iterate: within the Newton tolerance of the step's state

    q, v, a, u = march_profile(lin, [jb], Fext, profile, step, N, xs, refreeze, record, progress)
    ecc = np.hypot(J[..., 0], J[..., 1]) / np.array(jb.c)
    env = ru.envelope(Y, keys, nodes, sp, ph * (loads[0].nu if loads else 1.0), t)
    ke = max(int(keep_every), 1)
    return {
        "time": t[::ke],
        "speed": sp[::ke],
        "Y": Y[::ke],
        "keys": keys,
        "journal": J[::ke],
        "ecc": ecc[::ke],
        "names": jb.names,
        "bearing_nodes": [s.node for s in jb.supports],
        "envelope": env,
        "x": np.r_[q, v],
        "info": {
            "steps": N,
            "step_s": step,
            "grid_nodes": len(lin.grid.speeds),
            "refreeze": refreeze,
            "max_eccentricity_ratio": ecc.max(axis=0).tolist(),
            "newton_iterations_per_step": nm.march.newton_iterations,
        },
    }


def runup_result(model, profile, loads, nodes, *, step, x0="orbit", decimate=1, progress=None):
    """:func:`run` packed as a :class:`~bevelrotor.analysis.runup.RunupResult` (the linear
    run-up's result type: the CLI, envelope and figure code are shared). ``info`` adds, per
    journal bearing, the exact e/c per excitation cycle (``journal_eccentricity``: speed and
    ratio arrays) and the largest e/c of the run."""
    from bevelrotor.analysis.runup import RunupResult

    r = run(model, profile, loads, nodes, step=step, x0=x0, progress=progress)
    dec = max(int(decimate), 1)
    outs = {k: r["Y"][::dec, i] for i, k in enumerate(r["keys"])}
    info = dict(r["info"])
    info["bearings"] = "journal bearings nonlinear (short bearing, pi-film); other bearings linear"
    info["journal_eccentricity"] = cycle_max(r, loads)
    res = RunupResult(
        r["time"][::dec], r["speed"][::dec], outs, r["envelope"], list(nodes), _GridInfo(r), None, r["x"], info
    )
    res.raw = r  # the full run (journal positions, e/c per step) for the whirl analysis
    return res


class _GridInfo:
    """The speed grid's ``speeds`` for the run-up CLI (the nonlinear run has no propagators)."""

    def __init__(self, r):
        self.speeds = np.array([r["speed"].min(), r["speed"].max()])


def cycle_max(r, loads):
    """Per journal bearing the largest e/c in each excitation cycle of a :func:`run` result, at
    the cycle's mean speed: {node: {"speed_rpm": [...], "eccentricity_ratio": [...]}}."""
    t, sp, ecc = r["time"], r["speed"], r["ecc"]
    nu = loads[0].nu if loads else 1.0
    # the carrier angle of the envelope: cycles of nu * phi, phi integrated from the speeds
    phi = np.r_[0.0, np.cumsum(0.5 * (sp[1:] + sp[:-1]) * np.diff(t))] * nu
    cyc = np.floor(phi / (2 * np.pi) + 1e-12).astype(np.int64)
    starts = np.r_[0, np.nonzero(np.diff(cyc))[0] + 1]
    out = {}
    for j, node in enumerate(r["bearing_nodes"]):
        e = np.maximum.reduceat(ecc[:, j], starts)
        s = np.add.reduceat(sp, starts) / np.diff(np.r_[starts, len(sp)])
        out[node] = {"speed_rpm": (s / RPM).tolist(), "eccentricity_ratio": e.tolist()}
    return out


def fixed_speed(
    sc,
    model,
    speed,
    duration,
    step,
    *,
    excitation="torque",
    amplitude=None,
    from_rest=False,
    progress=None,
    runner=None,
):
    """``simulate --master newmark --bearings nonlinear``: the scenario's excitation at one speed.

    Returns (t [s], outputs {port name: series} -- ``n<node>_x/_y/_z/_theta`` of
    ``analysis.outputs`` and of every journal bearing node, plus ``n<node>_ecc`` (e/c) per journal
    --, info {``input``, ``amplitude``, ``omega``, ``max_eccentricity_ratio``}). ``runner``: the
    run function (default :func:`run`; :func:`bevelrotor.analysis.mesh_runup.run` with
    ``bearings="nonlinear"`` for a periodic mesh, whose ``mesh<i>_dte`` / ``mesh<i>_force`` series
    [m, N] and ``mesh`` summary are added).
    """
    from bevelrotor.analysis import runup as ru
    from bevelrotor.export.ports import ident

    ex = sc.excitations.get(excitation)
    if ex is None:
        raise BevelRotorError(f"{sc.name}: excitations.{excitation}: not defined in the scenario")
    if excitation == "torque":
        M0 = ex["amplitude"] if amplitude is None else float(amplitude)
        loads = [ru.torque_load(model, ex["node"], M0, ex["order"])]
        name, omega = f"n{ident(ex['node'])}_torque", loads[0].nu * speed
    else:
        me = ex["mass_eccentricity"] if amplitude is None else float(amplitude)
        loads = [ru.unbalance_load(model, ex["node"], me, ex.get("phase", 0.0))]
        name, omega, M0 = f"n{ident(ex['node'])}_unbalance", loads[0].nu * speed, me
    jn = [s.node for s in model.supports if s.kind == "journal"]
    nodes = list(dict.fromkeys(list(sc.analysis["outputs"]) + jn))
    prof = ru.SpeedProfile.constant(speed, duration)
    r = (runner or run)(model, prof, loads, nodes, step=step, x0=None if from_rest else "orbit", progress=progress)
    outs = {f"n{ident(nd)}_{d}": r["Y"][:, i] for i, (nd, d) in enumerate(r["keys"])}
    for j, nd in enumerate(r["bearing_nodes"]):
        outs[f"n{ident(nd)}_ecc"] = r["ecc"][:, j]
    info = {
        "input": name,
        "amplitude": M0,
        "omega": omega,
        "max_eccentricity_ratio": dict(zip(r["bearing_nodes"], r["info"]["max_eccentricity_ratio"])),
    }
    if "mesh" in r:
        i = r["mesh"]["mesh"]
        outs[f"mesh{i}_dte"], outs[f"mesh{i}_force"] = r["dte"], r["mesh_force"]
        info["mesh"] = r["mesh"]
    return r["time"], outs, info

"""Run-up (and fixed speed) with the periodic mesh k(tau), e(tau) and backlash, linear or nonlinear journals.

Equations (reduced coordinates q; the run-up's linear part of :mod:`bevelrotor.analysis.runup`:
bearing coefficients on its speed grid, gyroscopics Omega G1, the angular-acceleration stiffness
Omega' K_st, the mean mesh spring k0 w w^T inside K)::

    M q'' + D(Omega) q' + K(Omega, Omega') q = T^T Q(t) + u_mesh w [+ B u_journals]
    u_mesh = -(k(tau) g(w . q - e(tau)) - k0 w . q),      tau = z1 phi_g1(t) = order * phi1(t)

with phi1 the rotor-1 angle integrated from the prescribed speed (exact for the piecewise-linear
profile, :class:`bevelrotor.analysis.runup.SpeedProfile`), g the mesh deflection law of
:mod:`bevelrotor.analysis.mesh_transient` (full contact, the hard backlash dead zone or its
regularised variant) and w = T^T v the line of action. As in the fixed-speed integrator the mesh
angle is the nominal (rigid-body) one; the torsional perturbation enters through the deflection
w . q (its effect on the phase of k would be second order: theta z1 ~ 1e-3 rad of mesh phase).

The mesh is one more nonlinear element (m = 1: its DOF is the deflection w . q, its force along
w) of the Newmark/Newton stepper :mod:`bevelrotor.analysis.nonlinear_newmark`; with
``bearings="nonlinear"`` it is stacked with the plain journals of
:mod:`bevelrotor.analysis.nonlinear_bearings`, so one Newton iteration per step solves the bearing
forces and the mesh contact state together (block-diagonal element Jacobians, coupled through the
linear step's S^-1). At constant speed this is the fixed-speed integrator
:func:`bevelrotor.analysis.mesh_transient.integrate` (the same Newmark scheme and mesh law; tested
to 1e-8).

A periodic table that changes nothing (no stiffness variation, no STE, no backlash) is the mean
mesh: :func:`runup_result` then runs today's exponential run-up (:func:`runup.simulate`) unless
``method="newmark"`` is asked for.
"""

from __future__ import annotations

import math

import numpy as np

from bevelrotor import BevelRotorError
from bevelrotor.analysis import nonlinear_newmark as nm
from bevelrotor.analysis.mesh_periodic import PeriodicMesh, reduced_vector
from bevelrotor.analysis.mesh_transient import deflection_law

RPM = math.pi / 30.0
#: fewest steps per mesh period (at the top speed) a run accepts: Newmark's relative period error
#: (omega h)^2 / 12 is 3.3 % there (0.4 % at 30 steps); fewer would alias the mesh excitation
MIN_STEPS_PER_MESH_PERIOD = 10
_CHUNK = 50_000  #: mesh angles per block when evaluating k(tau), e(tau) (memory)


def _series(fun, tau):
    out = np.empty(len(tau))
    for a in range(0, len(tau), _CHUNK):
        out[a : a + _CHUNK] = fun(tau[a : a + _CHUNK])
    return out


class MeshElement:
    """The periodic mesh as a nonlinear element of :mod:`nonlinear_newmark` (module notes).

    Parameters
    ----------
    model : RotorTrain
    pm : PeriodicMesh
    tau : ndarray (N + 1,)
        Mesh angle [rad] at the step times t_k = t0 + k h.
    t0, h : float
        First time and step [s] (``evaluate`` looks k(tau), e(tau) up by step index).
    backlash, smoothing : float
        2 b and eps [m] of the deflection law.
    """

    def __init__(self, model, pm: PeriodicMesh, tau, t0: float, h: float, backlash=0.0, smoothing=0.0):
        self.w = reduced_vector(model, pm)
        self.dofs = self.w[:, None]
        self.m = 1
        self.kt = _series(pm.stiffness, np.asarray(tau, float))
        self.et = _series(pm.ste, np.asarray(tau, float))
        self.k0, self.hb, self.eps = pm.k_mean, 0.5 * float(backlash), float(smoothing)
        self.t0, self.h = float(t0), float(h)
        amp = 2.0 * float(np.abs(pm.e[1:]).sum()) + self.hb
        # Newton's tolerance is relative to this force: the STE / band times k0, at least 1 nm of deflection
        self.force_scale = self.k0 * max(amp, 1e-9)

    def set_speed(self, speed):
        pass  # k(tau) follows the angle, not the block speed

    def law(self, d, j):
        """(force k g, dforce/dd) [N, N/m] at deflection w . q = ``d`` [m] and step ``j``."""
        g, dg = deflection_law(d - self.et[j], self.hb, self.eps)
        return self.kt[j] * g, self.kt[j] * dg

    def evaluate(self, z, w, t):
        j = int(round((t - self.t0) / self.h))
        f, df = self.law(float(z[0]), j)
        return (
            np.array([self.k0 * float(z[0]) - f]),
            np.array([[self.k0 - df]]),
            np.zeros((1, 1)),
        )


def is_mean_mesh(pm: PeriodicMesh, spec) -> bool:
    """True when the periodic table changes nothing: no variation, no STE, no backlash."""
    return not (np.any(pm.k[1:]) or np.any(pm.e) or spec.periodic.get("backlash", 0.0) > 0)


class _NoJournals:
    """Stand-in for :class:`nonlinear_bearings.JournalBearings` in :class:`nonlinear_bearings.Linear`
    when the bearings stay linear: nothing is subtracted."""

    def __init__(self, n):
        self.z = np.zeros((n, n))

    def stamps(self, speed):
        return self.z, self.z


def run(
    model,
    profile,
    loads,
    nodes,
    *,
    step,
    duration=None,
    x0=None,
    bearings="linear",
    refreeze=nm.REFREEZE,
    progress=None,
    keep_every=1,
):
    """Run over a :class:`~bevelrotor.analysis.runup.SpeedProfile` with the periodic mesh.

    Parameters as :func:`bevelrotor.analysis.nonlinear_bearings.run` plus ``bearings``
    ("linear": every bearing by its eight coefficients on the run-up's speed grid; "nonlinear":
    the plain journals by their film force). ``x0="orbit"``: the linear steady orbit of the loads
    at the start speed plus the harmonic-balance orbit of the STE (full contact, mesh angle 0).

    Returns
    -------
    dict as :func:`nonlinear_bearings.run` (``journal``/``ecc``/``names``/``bearing_nodes`` only
    with nonlinear bearings) plus ``dte`` (w . q [m]), ``mesh_force`` (k g [N]) and ``tau`` (mesh
    angle [rad]) per kept step, ``mesh`` (the mesh's summary) and the mesh envelope in ``envelope["mesh"]``.
    """
    from bevelrotor.analysis import mesh_transient
    from bevelrotor.analysis import nonlinear_bearings as nb
    from bevelrotor.analysis import runup as ru
    from bevelrotor.analysis.mesh_periodic import single_periodic_mesh

    if bearings not in ("linear", "nonlinear"):
        raise BevelRotorError(f"--bearings {bearings!r}: choose linear or nonlinear")
    pm = single_periodic_mesh(model)
    spec = model.meshes[pm.index][0].periodic
    N, t, sp = nb.time_grid(profile, step, duration)
    lo, hi = float(sp.min()), float(sp.max())
    spp = 2 * math.pi / (abs(pm.order) * max(hi, 1e-300) * step)
    if spp < MIN_STEPS_PER_MESH_PERIOD and not is_mean_mesh(pm, model.meshes[pm.index][0]):
        raise BevelRotorError(
            f"--step {step:g}: {spp:.3g} steps per mesh period at {hi / RPM:.6g} rpm (mesh order {pm.order:g}); "
            f"the periodic mesh needs at least {MIN_STEPS_PER_MESH_PERIOD}: "
            f"--step <= {2 * math.pi / (abs(pm.order) * hi * MIN_STEPS_PER_MESH_PERIOD):.3g} s"
        )
    jb = None
    if bearings == "nonlinear":
        nb.check_bearings(model)
        if lo <= 0:
            raise BevelRotorError("--bearings nonlinear: the speed must stay > 0 (no hydrodynamic film at rest)")
        jb = nb.JournalBearings(model)
    lin = nb.Linear(
        model, jb if jb is not None else _NoJournals(model.n_reduced), lo, hi if hi > lo else None, accel=profile.accel
    )
    n = lin.M.shape[0]
    phi = profile.angle(t)
    tau = pm.order * phi
    backlash = spec.get("backlash", 0.0)
    mesh = MeshElement(model, pm, tau, profile.start, step, backlash, spec.get("backlash_smoothing", 0.0))
    am, Fext = nb.external_load(model, loads, profile, t, sp, phi, n)
    rows, keys = ru.output_rows(model, lin.grid, nodes)
    if isinstance(x0, str) and x0 == "orbit":
        s0 = max(float(sp[0]), float(lin.grid.speeds[0]))
        xs = ru.orbit_state(lin.grid, model, loads, s0, float(am[0]))
        qm, vm = mesh_transient.periodic_start(model, s0, pm)
        xs = xs + np.r_[qm, vm]
    elif x0 is None:
        xs = np.zeros(2 * n)
    else:
        xs = np.asarray(x0, float)
    Y = np.empty((N + 1, rows.shape[0]))
    dte = np.empty(N + 1)
    force = np.empty(N + 1)
    nbj = len(jb.supports) if jb is not None else 0
    J = np.empty((N + 1, nbj, 2))
    xbuf = np.empty(2 * n)
    w = mesh.w

    def record(k, q, v, a, u):
        xbuf[:n], xbuf[n:] = q, v
        Y[k] = rows @ xbuf
        d = float(w @ q)
        dte[k] = d
        force[k] = mesh.law(d, k)[0]
        if jb is not None:
            J[k] = jb.last

    elements = [jb, mesh] if jb is not None else [mesh]
    q, v, a, u = nb.march_profile(lin, elements, Fext, profile, step, N, xs, refreeze, record, progress)
    env = ru.envelope(Y, keys, nodes, sp, phi * (loads[0].nu if loads else 1.0), t)
    hb = backlash / 2
    loss = np.abs(dte - mesh.et) < hb if hb > 0 else np.zeros(N + 1, bool)
    env["mesh"] = cycle_envelope(phi * (loads[0].nu if loads else pm.order), dte, force, loss)
    ke = max(int(keep_every), 1)
    info = {
        "steps": N,
        "step_s": step,
        "grid_nodes": len(lin.grid.speeds),
        "refreeze": refreeze,
        "newton_iterations_per_step": nm.march.newton_iterations,
        "integrator": "Newmark average acceleration, Newton on the mesh" + (" and journal" if jb else "") + " DOFs",
    }
    summary = {
        "mesh": pm.index + 1,
        "mesh_order": pm.order,
        "backlash_m": backlash,
        "dte_max_m": float(np.abs(dte).max()),
        "mesh_force_max_N": float(np.abs(force).max()),
        "contact_loss_fraction": float(loss.mean()),
        "steps_per_mesh_period_at_top_speed": spp,
    }
    out = {
        "time": t[::ke],
        "speed": sp[::ke],
        "Y": Y[::ke],
        "keys": keys,
        "envelope": env,
        "x": np.r_[q, v],
        "dte": dte[::ke],
        "mesh_force": force[::ke],
        "tau": tau[::ke],
        "ste": mesh.et[::ke],
        "mesh": summary,
        "info": info,
    }
    if jb is not None:
        ecc = np.hypot(J[..., 0], J[..., 1]) / np.array(jb.c)
        info["max_eccentricity_ratio"] = ecc.max(axis=0).tolist()
        out.update(journal=J[::ke], ecc=ecc[::ke], names=jb.names, bearing_nodes=[s.node for s in jb.supports])
    return out


def cycle_envelope(carrier, dte, force, loss):
    """Per cycle of ``carrier`` (cycles where carrier / 2 pi advances by one; the last, cut one
    dropped): half the peak-to-peak DTE [m], the largest |mesh force| [N] and the fraction of
    samples in contact loss."""
    cyc = np.floor(np.asarray(carrier) / (2 * np.pi) + 1e-12).astype(np.int64)
    starts = np.r_[0, np.nonzero(np.diff(cyc))[0] + 1]
    if len(starts) < 2:
        return {"dte": np.zeros(0), "force": np.zeros(0), "contact_loss": np.zeros(0)}
    s0, end = starts[:-1], starts[-1]
    cnt = np.diff(starts)
    return {
        "dte": 0.5 * (np.maximum.reduceat(dte[:end], s0) - np.minimum.reduceat(dte[:end], s0)),
        "force": np.maximum.reduceat(np.abs(force[:end]), s0),
        "contact_loss": np.add.reduceat(loss[:end].astype(float), s0) / cnt,
    }


def mesh_cycles(r):
    """Per mesh period of a :func:`run` result (kept every step): mean speed [rad/s] and half
    the peak-to-peak DTE [m] (the steady amplitude the harmonic balance gives per speed)."""
    tau = r["tau"]
    cyc = np.floor(tau / (2 * np.pi) + 1e-12).astype(np.int64)
    starts = np.r_[0, np.nonzero(np.diff(cyc))[0] + 1]
    s0, end = starts[:-1], starts[-1]
    cnt = np.diff(starts)
    d = r["dte"]
    half = 0.5 * (np.maximum.reduceat(d[:end], s0) - np.minimum.reduceat(d[:end], s0))
    return np.add.reduceat(r["speed"][:end], s0) / cnt, half


def runup_result(
    model, profile, loads, nodes, *, step, x0="orbit", decimate=1, progress=None, bearings="linear", method="auto"
):
    """:func:`run` packed as a :class:`~bevelrotor.analysis.runup.RunupResult` (the run-up CLI's
    type), ``info["mesh"]`` the mesh summary and the per-cycle mesh envelope (``speed_rpm``,
    ``dte_m``, ``mesh_force_N``, ``contact_loss_fraction``). ``method``: "auto" runs today's
    exponential run-up when the table is the mean mesh (:func:`is_mean_mesh`) and the bearings are
    linear, "newmark" always this integrator."""
    from bevelrotor.analysis import nonlinear_bearings as nb
    from bevelrotor.analysis import runup as ru
    from bevelrotor.analysis.mesh_periodic import single_periodic_mesh

    if method not in ("auto", "newmark"):
        raise BevelRotorError(f"method {method!r}: choose auto or newmark")
    pm = single_periodic_mesh(model)
    spec = model.meshes[pm.index][0]
    if method == "auto" and bearings == "linear" and is_mean_mesh(pm, spec):
        res = ru.simulate(
            model, profile, loads, nodes, step=step, x0=x0, decimate=decimate, progress=progress, mean_mesh_ok=True
        )
        res.info["mesh"] = {
            "mesh": pm.index + 1,
            "note": "no variation, STE or backlash: the mean mesh (exponential run-up)",
        }
        return res
    r = run(model, profile, loads, nodes, step=step, x0=x0, progress=progress, bearings=bearings)
    dec = max(int(decimate), 1)
    outs = {k: r["Y"][::dec, i] for i, k in enumerate(r["keys"])}
    info = dict(r["info"])
    env = r["envelope"]
    me = env.pop("mesh")
    info["mesh"] = dict(
        r["mesh"],
        envelope={
            "speed_rpm": (env["speed"] / RPM).tolist(),
            "dte_m": me["dte"].tolist(),
            "mesh_force_N": me["force"].tolist(),
            "contact_loss_fraction": me["contact_loss"].tolist(),
        },
    )
    if bearings == "nonlinear":
        info["bearings"] = "journal bearings nonlinear (short bearing, pi-film); other bearings linear"
        info["journal_eccentricity"] = nb.cycle_max(r, loads)
    res = ru.RunupResult(
        r["time"][::dec], r["speed"][::dec], outs, env, list(nodes), nb._GridInfo(r), None, r["x"], info
    )
    res.raw = r
    return res

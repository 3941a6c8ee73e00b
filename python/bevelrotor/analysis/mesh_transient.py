"""Time response at one speed with the periodic mesh k(t), e(t) and backlash (Newmark).

The reduced equations with one periodic mesh (:mod:`bevelrotor.analysis.mesh_periodic`) are

    M q'' + D q' + (K - k0 w w^T) q + k(t) g(w . q - e(t)) w = T^T b u(t),

K containing the mean mesh spring k0 w w^T (w = T^T v), tau = omega_m t the mesh angle at
constant speed, and g the mesh-deflection law: g(d) = d (full contact: the linear
time-varying mesh of the harmonic balance) or, with backlash 2 b (the total clearance along
the line of action), the dead zone g = d - b (d > b), 0 (|d| <= b), d + b (d < -b) (Kahraman &
Singh's form: contact loss inside the band, back-flank contact below it) or its regularised
variant g_s = eps [softplus((d - b) / eps) - softplus(-(d + b) / eps)] (C-infinity, monotone,
-> the dead zone as eps -> 0).

Newmark's average acceleration (beta = 1/4, gamma = 1/2) as in
:mod:`bevelrotor.analysis.transient`, or its HHT-alpha variant (alpha in [-1/3, 0], beta =
(1 - alpha)^2 / 4, gamma = 1/2 - alpha) with the mesh force N(q, t) = (k(t) g(w . q - e(t)) -
k0 w . q) w weighted as an internal force, like D v + K q:

    M a_n+1 + (1 + alpha) (D v + K q + N(q, t))_n+1 - alpha (D v + K q + N(q, t))_n
        = (1 + alpha) f_n+1 - alpha f_n

(the standard nonlinear HHT form: consistent, second order, alpha = 0 is Newmark; its numerical
damping acts on the linear and the mesh stiffness alike). The mesh term is solved per step by
Newton on the new acceleration with the Jacobian S + (1 + alpha) beta h^2 (k(t) g'(d) - k0) w w^T,
S the constant iteration
matrix of the linear part (factored once, dense or banded): a rank-one change, applied by
Sherman-Morrison with z = S^-1 w. Without backlash one Newton step is exact. This module is a
separate integrator (a hook for ``simulate --master newmark`` on scenarios with a periodic
mesh), not a change of :mod:`bevelrotor.analysis.transient`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg, sparse

from bevelrotor import BevelRotorError
from bevelrotor.analysis.mesh_periodic import PeriodicMesh, reduced_vector


def deflection_law(d, half_band: float = 0.0, smoothing: float = 0.0):
    """(g(d), g'(d)) of the mesh deflection law (module notes) [m, -]."""
    if half_band <= 0.0:
        return d, 1.0
    b = half_band
    if smoothing <= 0.0:
        if d > b:
            return d - b, 1.0
        if d < -b:
            return d + b, 1.0
        return 0.0, 0.0
    e = smoothing
    up, lo = (d - b) / e, -(d + b) / e
    g = e * (np.logaddexp(0.0, up) - np.logaddexp(0.0, lo))
    dg = 0.5 * (1 + np.tanh(up / 2)) + 0.5 * (1 + np.tanh(lo / 2))
    return float(g), float(dg)


def _zone(d: float, b: float) -> int:
    return 1 if d > b else (-1 if d < -b else 0)


@dataclass
class MeshRun:
    """Time series of one run: t [s], outputs by port, the mesh deflection and force, final state."""

    t: np.ndarray
    y: np.ndarray
    ports: tuple
    dte: np.ndarray  # w . q [m]
    mesh_force: np.ndarray  # k(t) g(w . q - e(t)) [N]
    q: np.ndarray
    v: np.ndarray
    alpha: float = 0.0
    method: str = "newmark"  # the stepper, as TransientRun.method
    states: tuple | None = None  # (Q, V) reduced displacements, velocities per kept step (keep_states)

    @property
    def outputs(self) -> dict:
        return {p.name: self.y[:, k] for k, p in enumerate(self.ports)}


def periodic_start(model, speed: float, pm: PeriodicMesh, harmonics: int = 12):
    """Reduced (q0, v0) on the harmonic-balance periodic orbit under the STE (no backlash)."""
    from bevelrotor.analysis import mesh_hill

    res = mesh_hill.response(model, speed, pm, harmonics)
    p = np.arange(-res.harmonics, res.harmonics + 1)
    Q = res.Q[:, model.independent_dofs]
    return np.real(Q.sum(axis=0)), np.real((1j * res.omega * p) @ Q)


def integrate(
    model,
    speed: float,
    pm: PeriodicMesh,
    inputs,
    u,
    duration: float,
    step: float,
    *,
    outputs=(),
    q0=None,
    v0=None,
    backlash: float = 0.0,
    smoothing: float = 0.0,
    decimate: int = 1,
    progress=None,
    tol: float = 1e-12,
    max_iter: int = 50,
    alpha: float = 0.0,
    keep_states: bool = False,
) -> MeshRun:
    """Integrate the train at rotor-1 speed ``speed`` [rad/s] with the periodic mesh ``pm``.

    Parameters as :func:`bevelrotor.analysis.transient.integrate`, plus ``backlash`` 2 b [m]
    (total clearance along the line of action, >= 0), ``smoothing`` eps [m] (0: the hard
    dead zone) and the HHT ``alpha`` in [-1/3, 0] (module notes: the mesh force is weighted
    like the linear internal forces, (1 + alpha) at t_n+1 and -alpha at t_n); ``keep_states``:
    also return the reduced q, q' of every kept step (``MeshRun.states``, for energy balances).
    """
    from bevelrotor.export.output_rows import input_matrix, output_rows

    if not (np.isfinite(step) and step > 0 and np.isfinite(duration) and duration > 0):
        raise BevelRotorError(f"step {step:g} s, duration {duration:g} s: both must be finite and > 0")
    if not (np.isfinite(backlash) and backlash >= 0):
        raise BevelRotorError(f"backlash {backlash!r}: must be >= 0 [m]")
    if not (np.isfinite(alpha) and -1.0 / 3.0 - 1e-12 <= alpha <= 0.0):
        raise BevelRotorError(f"alpha {alpha:g}: the HHT parameter must lie in [-1/3, 0]")
    nsteps = int(round(duration / step))
    h = float(step)
    beta, gamma = (1 - alpha) ** 2 / 4.0, 0.5 - alpha
    ap = 1.0 + alpha
    from bevelrotor.analysis.transient import _operators  # the same factorisation as the linear stepper

    solve, D, K, M = _operators(model, speed, ap * gamma * h, ap * beta * h * h)
    w = reduced_vector(model, pm)
    z = solve(w)
    wz = float(w @ z)
    Br = sparse.csr_matrix(model.T_sparse.T @ input_matrix(model, inputs))
    U = (
        np.array([np.atleast_1d(u(k * h)) for k in range(nsteps + 1)], dtype=float)
        if callable(u)
        else np.asarray(u, dtype=float)
    )
    if U.shape != (nsteps + 1, len(inputs)):
        raise BevelRotorError(f"inputs: {U.shape} samples given, expected ({nsteps + 1}, {len(inputs)})")
    n = len(w)
    q = np.zeros(n) if q0 is None else np.array(q0, dtype=float)
    v = np.zeros(n) if v0 is None else np.array(v0, dtype=float)
    om, k0, hb = pm.mesh_frequency(speed), pm.k_mean, backlash / 2
    kt = pm.stiffness(om * h * np.arange(nsteps + 1))
    et = pm.ste(om * h * np.arange(nsteps + 1))

    def mesh(qq, j):
        g, dg = deflection_law(float(w @ qq) - et[j], hb, smoothing)
        return kt[j] * g, kt[j] * dg

    rows = output_rows(model, speed, inputs, list(outputs))
    fm, _ = mesh(q, 0)
    f = Br @ U[0]
    r0 = f - D @ v - K @ q + (k0 * (w @ q) - fm) * w
    if model.is_sparse:
        from bevelrotor.analysis import banded

        a = banded.factor(model, M.tocsr()).solve(r0)
    else:
        a = linalg.solve(M, r0, assume_a="pos")
    dec = int(decimate)
    keep = np.arange(0, nsteps + 1, dec)
    Y = np.empty((len(keep), len(rows.ports)))
    dte, force = np.empty(len(keep)), np.empty(len(keep))
    Y[0], dte[0], force[0] = rows.evaluate(q, v, a, U[0]), w @ q, fm
    Qs = np.empty((len(keep), n) if keep_states else (0, n))
    Vs = np.empty_like(Qs)
    if keep_states:
        Qs[0], Vs[0] = q, v
    row, report = 1, max(1, nsteps // 100)
    c2 = beta * h * h
    fprev, nprev = f, fm - k0 * (w @ q)  # the t_n terms of the HHT average (alpha != 0)
    for j in range(1, nsteps + 1):
        f = Br @ U[j]
        qp = q + h * v + (0.5 - beta) * h * h * a  # predictors: q = qp + c2 a_new, v = vp + gamma h a_new
        vp = v + (1 - gamma) * h * a
        rhs_lin = ap * (f - D @ vp - K @ qp)
        if alpha:
            rhs_lin += -alpha * fprev + alpha * (D @ v + K @ q + nprev * w)
        an = a.copy()
        scale = max(np.abs(qp).max() / (h * h), np.abs(vp).max() / h, np.abs(a).max(), 1e-300)
        for _ in range(max_iter):
            qn = qp + c2 * an
            fm, dfm = mesh(qn, j)
            # residual of M a + D v + K q - k0 (w.q) w + fm w = f (HHT: the internal forces at
            # t_n+alpha), with S a = rhs the linear part
            res = rhs_lin + ap * (k0 * (w @ qn) - fm) * w - (M @ an + ap * (gamma * h * (D @ an) + c2 * (K @ an)))
            # Newton: (S + (1 + alpha) c2 (dfm - k0) w w^T) da = res
            y = solve(res)
            s = ap * c2 * (dfm - k0)
            da = y - (s * (w @ y) / (1 + s * wz)) * z
            an = an + da
            if hb <= 0.0:
                break  # full contact: the mesh term is linear in a, one Newton step is exact
            if smoothing <= 0.0:
                # the hard law is linear on each side of the band: the step is exact when the
                # updated iterate lies in the zone the Jacobian was taken in
                if _zone(float(w @ (qp + c2 * an)) - et[j], hb) == _zone(float(w @ qn) - et[j], hb):
                    break
            elif np.abs(da).max() <= tol * scale:
                break
        else:
            raise BevelRotorError(
                f"mesh time step {j}: Newton did not converge (backlash contact chatter?): "
                "shorten the step or give a smoothing width"
            )
        q, v, a = qp + c2 * an, vp + gamma * h * an, an
        if alpha:
            fprev, nprev = f, mesh(q, j)[0] - k0 * (w @ q)
        if j % dec == 0:
            fm, _ = mesh(q, j)
            Y[row], dte[row], force[row] = rows.evaluate(q, v, a, U[j]), w @ q, fm
            if keep_states:
                Qs[row], Vs[row] = q, v
            row += 1
        if progress and j % report == 0:
            progress(j, nsteps)
    return MeshRun(keep * h, Y, rows.ports, dte, force, q, v, alpha, states=(Qs, Vs) if keep_states else None)


def has_periodic_mesh(model) -> bool:
    return any(getattr(m, "periodic", None) is not None for m, _ in model.meshes)


def torque_run(
    sc,
    model,
    speed: float,
    duration: float,
    step: float,
    *,
    amplitude: float | None = None,
    from_rest: bool = False,
    decimate: int = 1,
    progress=None,
    alpha: float = 0.0,
):
    """``simulate --master newmark [--alpha A]`` on a scenario with a periodic mesh: the eq. (18) torque of
    ``[excitations.torque]`` plus the mesh's k(t), e(t) and backlash.

    Starts on the harmonic-balance periodic orbit of the transmission error (full contact) plus
    the eq. (16) orbit of the torque with the mean mesh stiffness, unless ``from_rest`` (the
    torque's frequency is in general no multiple of the mesh frequency: there is no common
    periodic orbit, but the rigid twist, which the mesh does not deflect, starts on its orbit and
    does not drift). Returns (run, None,
    info) like :func:`bevelrotor.analysis.transient.torque_run` (no eq. (16) envelope) with
    ``info["mesh"]``: the mesh frequency, the largest dynamic transmission error and mesh force
    and the fraction of samples in contact loss.
    """
    from bevelrotor.analysis.mesh_periodic import single_periodic_mesh
    from bevelrotor.analysis.transient import _port_id, torque_excitation
    from bevelrotor.export import ports
    from bevelrotor.export.statespace import final_outputs

    pm = single_periodic_mesh(model)
    spec = model.meshes[pm.index][0].periodic
    ins, outs = ports.resolve(sc, model, speed)
    tq = torque_excitation(sc)
    key = (tq["node"], "theta")
    if key not in ins:
        raise BevelRotorError(f"excitations.torque.node {tq['node']!r}: not an input port of the export")
    M0 = tq["amplitude"] if amplitude is None else float(amplitude)
    omega = tq["order"] * float(model.rotor_speeds(speed)[model.rotor_of(tq["node"])])
    amps = np.zeros(len(ins))
    amps[ins.index(key)] = M0
    q0 = v0 = None
    if not from_rest:
        from bevelrotor.analysis import transient

        q0, v0 = periodic_start(model, speed, pm)
        # plus the torque's orbit with the mean mesh: the variation never acts on the rigid twist
        # (no mesh deflection), so the train does not drift; what k(t) adds to the torque
        # response is a decaying transient
        qt, vt, _ = transient.periodic_start(model, speed, ins, amps, omega)
        q0, v0 = q0 + qt, v0 + vt
    run = integrate(
        model,
        speed,
        pm,
        ins,
        lambda t: amps * np.sin(omega * t),
        duration,
        step,
        outputs=final_outputs(model, ins, (), outs),
        q0=q0,
        v0=v0,
        backlash=spec.get("backlash", 0.0),
        smoothing=spec.get("backlash_smoothing", 0.0),
        decimate=decimate,
        progress=progress,
        alpha=alpha,
    )
    hb = spec.get("backlash", 0.0) / 2
    loss = float(np.mean(np.abs(run.dte - pm.ste(pm.mesh_frequency(speed) * run.t)) < hb)) if hb > 0 else 0.0
    mesh = {
        "mesh": pm.index + 1,
        "mesh_frequency_rad_s": pm.mesh_frequency(speed),
        "dte_max_m": float(np.abs(run.dte).max()),
        "mesh_force_max_N": float(np.abs(run.mesh_force).max()),
        "backlash_m": spec.get("backlash", 0.0),
        "contact_loss_fraction": loss,
    }
    return run, None, {"input": f"n{_port_id(tq['node'])}_torque", "amplitude": M0, "omega": omega, "mesh": mesh}

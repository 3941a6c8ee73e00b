"""Long runs of the SSP drivetrain (rotor + motor + load) and the physics a long run must keep.

Three masters run the same package for minutes of simulated time:

* :func:`libcosim_run`: libcosim (libcosimpy) on the ``.ssp``, stepped in chunks; the outputs are
  read every ``every`` steps and at every step of the final averaging window;
* :func:`ecos_run`: ecospy (Vico's ecos) on the same ``.ssp``. ecospy ignores the SSP parameter
  sets unless the simulation is initialised with one: ``sim.init(parameter_set="default")`` (our
  ``.ssv`` files are all named ``default``); without it the motor set-point step and the rotor's
  source parameters are silently left at their start values;
* :func:`jacobi_run`: the project's own Python master, the exact replica of libcosim's Jacobi
  scheme (:func:`bevelrotor.cosim.system.simulate_jacobi`) written as one linear map on the
  augmented state z = [x; u_connected; a sin(w t_k); a cos(w t_k)], z_k+1 = M z_k, so that
  minutes of simulated time cost a few matrix squarings (z at the window start by repeated
  squaring, then step by step through the window).

:func:`drivetrain_balance` takes the run and returns what a long run must keep, over a final
window of whole source periods (so that the periodic part of every mean cancels):

* speed ratio: mean(omega_load) / mean(omega_drive) of the perturbation speeds, which must equal
  the gear ratio Omega_2 / Omega_1 (3 for the paper: both the operating point and the perturbed
  point turn at the ratio; a drift of an axial slide shows as a ratio that decays);
* power balance: P_drive = P_load + P_diss + dE/dt, with P_drive = (tau_motor + source) omega_drive,
  P_load = -tau_load omega_load (perturbation torques times perturbation speeds), measured as the
  energy each port delivers over a step (the held torque times the exact angle increment
  phi_k+1 - phi_k of the flange, divided by h; the sample product tau_k omega_k is off by O(w h))
  and averaged by a least-squares fit of [1, cos wt, sin wt, cos 2wt, sin 2wt] (:func:`_periodic_mean`). Over whole
  periods of the periodic steady state dE/dt averages to zero (E the stored energy at the window
  ends is the same), the constant part of the motion (rigid rotation at the new speed, static
  twist) dissipates nothing, and the periodic part dissipates P_diss = 1/2 Re sum_p conj(U_p) W_p
  over the rotor's torque ports p, from the closed-loop frequency response at the source frequency
  (:func:`harmonic_dissipation`, an independent frequency-domain computation). The residual
  |mean P_drive - mean P_load - P_diss| / mean P_drive is reported;
* drift: the largest axial displacement of the load flange's rotor (``n<node>_z`` outputs) over
  the run and its change over the last half, against the static axial deflection.
"""

from __future__ import annotations

import math
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.export.ssp import LOAD, MOTOR, ROTOR, SystemSpec, read_ssd


@dataclass
class LongRun:
    """Sparse samples over the whole run and dense samples over the final window.

    ``t``, ``y[instance][name]``: every ``every`` steps; ``tw``, ``yw``: every step of the window.
    """

    t: np.ndarray
    y: dict
    tw: np.ndarray
    yw: dict
    master: str
    step: float


def _sampled_steps(step, read, nsteps: int, every: int, nw: int):
    """Step a master ``nsteps`` times, sampling ``read()`` after the first step, every ``every``
    steps, and at each of the last ``nw`` steps (the window). ``step(n)`` advances n steps.

    Returns the step indices and samples of the coarse record and of the window.
    """
    step(1)
    k = 1
    ks, Ys = [k], [read()]
    while k + every <= nsteps - nw:
        step(every)
        k += every
        ks.append(k), Ys.append(read())
    if nsteps - nw - k > 0:
        step(nsteps - nw - k)
        k = nsteps - nw
    kw, Yw = [k], [read()]
    for _ in range(nw):
        step(1)
        k += 1
        kw.append(k), Yw.append(read())
    return ks, Ys, kw, Yw


def _window_steps(step: float, omega: float | None, window: float) -> int:
    """Steps of a window of whole source periods, closest to ``window`` [s]."""
    if not omega:
        return max(1, int(round(window / step)))
    per = 2 * math.pi / omega
    n_per = max(1, int(round(window / per)))
    return max(1, int(round(n_per * per / step)))


def _names(spec: SystemSpec):
    return {inst: [p.name for p in lm.outputs] for inst, lm in spec.components.items()}


# ---------------------------------------------------------------------------------- Python master


def jacobi_map_full(spec: SystemSpec, h: float):
    """(M, z0, Cy, Dy) of the Jacobi replica as one autonomous linear map z_k+1 = M z_k.

    z = [x; u_conn; s; c] with (s, c) = a (sin w t_k, cos w t_k) of the rotor's built-in source (if
    any). The outputs at t_k are y_k = Cy z_k. z0 is the state after libcosim's initialisation
    (the same rounds as :func:`bevelrotor.cosim.system.simulate_jacobi`).
    """
    from bevelrotor.cosim import system as S

    L = S._layout(spec)
    Phi, Gam, Gs = S._jacobi_parts(L, h, spec)
    nx, nu = L.xo[-1], L.uo[-1]
    conn, Sc = L.conn, L.S[L.conn]
    nc = len(conn)
    if len(L.sources) > 1:
        raise BevelRotorError("jacobi_map_full: at most one built-in source")
    ns = 2 if L.sources else 0
    Ein = np.zeros((nu, ns))  # source input direction: u_eff = u + Ein [s; c]
    Gsrc = np.zeros((nx, ns))
    w = 0.0
    if ns:
        j, _, w = L.sources[0]
        Ein[j, 0] = 1.0
        k = int(np.searchsorted(L.uo, j, side="right") - 1)
        Gsrc[L.xo[k] : L.xo[k + 1]] = Gs[k]
    # u = e (constants) + P u_conn: constants carried by one extra state equal to 1
    P = np.zeros((nu, nc))
    P[conn, np.arange(nc)] = 1.0
    e = L.e.copy()
    e[conn] = 0.0
    n = nx + nc + ns + 1
    M = np.zeros((n, n))
    ix, iu, isc, i1 = slice(0, nx), slice(nx, nx + nc), slice(nx + nc, nx + nc + ns), nx + nc + ns
    R = np.array([[math.cos(w * h), math.sin(w * h)], [-math.sin(w * h), math.cos(w * h)]]) if ns else np.zeros((0, 0))
    M[ix, ix] = Phi
    M[ix, iu] = Gam @ P
    M[ix, i1] = Gam @ e
    M[ix, isc] = Gsrc
    M[isc, isc] = R
    M[i1, i1] = 1.0
    # y_k+1 = C x_k+1 + D (u_k + Ein src_k+1)  (the input held over the step, the source at t_k+1)
    Cy = np.zeros((L.yo[-1], n))
    Cy[:, ix] = L.C
    Cy[:, iu] = L.D @ P
    Cy[:, i1] = L.D @ e
    Cy[:, isc] = L.D @ Ein
    My = Cy @ M
    # ... except that the D term holds u_k, not u_k+1: y_k+1 = C (M z)_x + D (P u_k + e + Ein (R src_k))
    My[:, ix] = L.C @ Phi
    My[:, iu] = L.C @ Gam @ P + L.D @ P
    My[:, i1] = L.C @ Gam @ e + L.D @ e
    My[:, isc] = L.C @ Gsrc + (L.D @ Ein @ R if ns else 0.0)
    M[iu] = Sc @ My
    # outputs that feed a connection are exactly the connected inputs they set (D with the held
    # input included); the others: C x_k + D (u_k + source), exact for outputs without feedthrough
    for ci, g in enumerate(conn):
        jy = int(np.flatnonzero(L.S[g])[0])
        Cy[jy] = 0.0
        Cy[jy, nx + ci] = 1.0
    # initial state: the init rounds of simulate_jacobi
    t0 = spec.start
    src0 = np.array([L.sources[0][1] * math.sin(w * t0), L.sources[0][1] * math.cos(w * t0)]) if ns else np.zeros(0)
    u = L.e.copy()
    for _ in range(len(L.models)):
        u[conn] = Sc @ (L.C @ L.x0_init + L.D @ (u + Ein @ src0))
    u[conn] = Sc @ (L.C @ L.x0 + L.D @ (u + Ein @ src0))
    z0 = np.concatenate([L.x0, u[conn], src0, [1.0]])
    return M, z0, Cy, L


def jacobi_run(
    spec: SystemSpec, stop: float, *, step: float | None = None, every: int = 1000, window: float = 1.0
) -> LongRun:
    """The Python replica of libcosim's Jacobi scheme over [start, stop] (module docstring)."""
    h = spec.step if step is None else float(step)
    nsteps = int(round((stop - spec.start) / h))
    M, z0, Cy, L = jacobi_map_full(spec, h)
    src = spec.components[ROTOR].source
    nw = min(nsteps, _window_steps(h, src.omega if src is not None else None, window))
    Me = np.linalg.matrix_power(M, every)
    ks = list(range(0, nsteps - nw + 1, every))
    Z = np.empty((len(ks), len(z0)))
    z = z0.copy()
    for i in range(len(ks)):
        Z[i] = z
        z = Me @ z
    z = np.linalg.matrix_power(M, nsteps - nw) @ z0
    Zw = np.empty((nw + 1, len(z0)))
    Zw[0] = z
    for i in range(nw):
        z = M @ z
        Zw[i + 1] = z
    Y, Yw = Z @ Cy.T, Zw @ Cy.T
    # the t_0 sample: outputs read after initialisation (the D term with the initial inputs)
    out, outw = {}, {}
    for k, (inst, m) in enumerate(zip(L.names, L.models)):
        out[inst] = {p.name: Y[:, L.yo[k] + i] for i, p in enumerate(m.outputs)}
        outw[inst] = {p.name: Yw[:, L.yo[k] + i] for i, p in enumerate(m.outputs)}
    t = spec.start + np.array(ks) * h
    tw = spec.start + (nsteps - nw + np.arange(nw + 1)) * h
    return LongRun(t, out, tw, outw, "jacobi-replica", h)


# ---------------------------------------------------------------------------------- libcosim, ecos


def _unpacked(ssp_path):
    ssp_path = Path(ssp_path)
    if not ssp_path.exists():
        raise BevelRotorError(f"{ssp_path}: no such SSP package")
    tmp = tempfile.TemporaryDirectory(prefix="bevelrotor_long_")
    with zipfile.ZipFile(ssp_path) as zf:
        zf.extractall(tmp.name)
    return tmp


def libcosim_run(
    ssp_path,
    stop: float,
    *,
    step: float | None = None,
    every: int = 1000,
    window: float = 1.0,
    omega: float | None = None,
) -> LongRun:
    """libcosim on the package over [0, stop]: sparse samples, then every step of the window."""
    from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    info = read_ssd(ssp_path)
    h = float(step if step is not None else info["default_experiment"]["step"])
    if omega is None:
        omega = info["parameters"].get(ROTOR, {}).get("source_omega")
    nsteps = int(round(stop / h))
    nw = min(nsteps, _window_steps(h, omega, window))
    log_output_level(CosimLogLevel.ERROR)
    tmp = _unpacked(ssp_path)
    try:
        ex = CosimExecution.from_ssp_file(tmp.name, step_size=int(round(h * 1e9)))
        obs = CosimObserver.create_last_value()
        ex.add_observer(observer=obs)
        slaves = {}
        for s in ex.slave_infos():
            outs = [
                (v.name.decode(), v.reference)
                for v in ex.slave_variables(s.index)
                if v.causality == CosimVariableCausality.OUTPUT.value and v.type == CosimVariableType.REAL.value
            ]
            slaves[s.name.decode()] = (s.index, outs)

        def read():
            return {n: np.array(obs.last_real_values(i, [r for _, r in o])) for n, (i, o) in slaves.items()}

        ks, Ys, kw, Yw = _sampled_steps(ex.step, read, nsteps, every, nw)
    finally:
        tmp.cleanup()

    def pack(rows):
        return {
            n: {name: np.array([r[n][i] for r in rows]) for i, (name, _) in enumerate(o)}
            for n, (_, o) in slaves.items()
        }

    return LongRun(np.array(ks) * h, pack(Ys), np.array(kw) * h, pack(Yw), "libcosim", h)


def ecos_run(
    ssp_path,
    stop: float,
    *,
    step: float | None = None,
    every: int = 1000,
    window: float = 1.0,
    outputs: dict | None = None,
    parameter_set: str | None = "default",
) -> LongRun:
    """ecospy on the package; ``parameter_set`` is passed to ``init`` (None: ecospy's default, which
    ignores the SSP parameter sets). ``outputs``: {instance: [names]} to read (default: the
    motor and load torques and the rotor's flange speeds and z outputs)."""
    from ecospy import EcosSimulation

    info = read_ssd(ssp_path)
    h = float(step if step is not None else info["default_experiment"]["step"])
    omega = info["parameters"].get(ROTOR, {}).get("source_omega")
    nsteps = int(round(stop / h))
    nw = min(nsteps, _window_steps(h, omega, window))
    if outputs is None:
        rot = [
            n
            for n, (kind, _) in info["components"][ROTOR]["connectors"].items()
            if kind == "output" and n.endswith(("_omega", "_z"))
        ]
        outputs = {ROTOR: rot, MOTOR: ["tau"], LOAD: ["tau"]}
    ids = [(inst, n, f"{inst}::{n}") for inst, names in outputs.items() for n in names]
    tmp = _unpacked(ssp_path)
    try:
        sim = EcosSimulation(ssp_path=tmp.name, step_size=h)
        try:
            sim.init(parameter_set=parameter_set) if parameter_set else sim.init()

            def read():
                return [sim.get_real(i) for _, _, i in ids]

            ks, Ys, kw, Yw = _sampled_steps(sim.step, read, nsteps, every, nw)
            sim.terminate()
        finally:
            sim.free()
    finally:
        tmp.cleanup()

    def pack(rows):
        out = {}
        for c, (inst, n, _) in enumerate(ids):
            out.setdefault(inst, {})[n] = np.array([r[c] for r in rows])
        return out

    return LongRun(np.array(ks) * h, pack(Ys), np.array(kw) * h, pack(Yw), "ecos", h)


# ---------------------------------------------------------------------------------- physics


def harmonic_dissipation(spec: SystemSpec) -> float:
    """Mean power the rotor dissipates in the periodic steady state of its built-in source [W].

    The monolithic closed loop (connections eliminated) driven by the source a sin(w t) on its
    input: the rotor's port torques U_p (connected inputs plus the source) and port speeds W_p as
    phasors; mean port power 1/2 Re sum_p conj(U_p) W_p = mean dissipation (the stored energy is
    periodic). 0 without a source.
    """
    from bevelrotor.cosim import system as S

    rot = spec.components[ROTOR]
    if rot.source is None:
        return 0.0
    a = float(spec.parameters.get(ROTOR, {}).get("source_amplitude", rot.source.amplitude))
    w = float(spec.parameters.get(ROTOR, {}).get("source_omega", rot.source.omega))
    A, _, Cc, _, Bs, Ds, L = S._closed_loop(spec)
    k = L.names.index(ROTOR)
    # source a sin(w t) = Re(-j a e^{jwt})
    X = linalg.solve(1j * w * np.eye(A.shape[0]) - A, Bs[:, 0] * (-1j * a))
    Y = Cc @ X + Ds[:, 0] * (-1j * a)
    U = L.S @ Y
    U[L.uo[k] + rot.input_index(rot.source.input)] += -1j * a
    p = 0.0
    for f in rot.flanges:
        tq = U[L.uo[k] + rot.input_index(f.torque_input)]
        sp = Y[L.yo[k] + rot.output_index(f.speed_output)]
        p += 0.5 * float(np.real(np.conj(tq) * sp))
    return p


def _source_omega(spec: SystemSpec) -> float | None:
    rot = spec.components[ROTOR]
    if rot.source is None:
        return None
    return float(spec.parameters.get(ROTOR, {}).get("source_omega", rot.source.omega))


def _periodic_mean(p: np.ndarray, t: np.ndarray, omega: float | None) -> float:
    """Mean of a power sequence in the periodic steady state of a source at ``omega`` [rad/s].

    Torque and speed are each a constant (the set-point step's new steady speed) plus a term at
    omega, so their product is a constant plus terms at omega and 2 omega. A window of whole
    periods cannot be whole steps as well, and the half-step left over lets those terms leak into
    a plain mean; they are large: the source's 100 N m times the speed step's 1.5 rad/s is 73 W of
    oscillating power beside a 0.24 W mean for the unloaded paper train. The least-squares fit of
    [1, cos wt, sin wt, cos 2wt, sin 2wt] removes them exactly.
    """
    if not omega:
        return float(np.mean(p))
    wt = omega * t
    X = np.column_stack([np.ones_like(t), np.cos(wt), np.sin(wt), np.cos(2 * wt), np.sin(2 * wt)])
    return float(np.linalg.lstsq(X, p, rcond=None)[0][0])


def drivetrain_balance(run: LongRun, spec: SystemSpec) -> dict:
    """Speed ratio, power balance and axial drift of a long run (module docstring)."""
    rot = spec.components[ROTOR]
    d_out = next(c.start_connector for c in spec.connections if c.end_element == MOTOR)
    l_out = next(c.start_connector for c in spec.connections if c.end_element == LOAD)
    yw = run.yw
    w_d, w_l = yw[ROTOR][d_out], yw[ROTOR][l_out]
    tau_m, tau_l = yw[MOTOR]["tau"], yw[LOAD]["tau"]
    src = np.zeros_like(run.tw)
    if rot.source is not None:
        a = float(spec.parameters.get(ROTOR, {}).get("source_amplitude", rot.source.amplitude))
        w = float(spec.parameters.get(ROTOR, {}).get("source_omega", rot.source.omega))
        src = a * np.sin(w * run.tw)  # the source torque at the sample times

    # means over whole periods: the window's first and last samples share a phase, so one is left out
    def mean(v):
        return float(np.mean(v[1:]))

    speeds = rot.meta.get("flange_speeds_rad_s") or {}
    l_in = next(c.end_connector for c in spec.connections if c.start_element == LOAD)
    d_in = next(c.end_connector for c in spec.connections if c.start_element == MOTOR)
    ratio_ref = (speeds[l_in] / speeds[d_in]) if l_in in speeds and d_in in speeds else None
    ratio = mean(w_l) / mean(w_d)
    angles = {f.speed_output: f.angle_output for f in rot.flanges}
    if angles.get(d_out) in yw[ROTOR] and angles.get(l_out) in yw[ROTOR]:
        # the energy each port delivers over step k: the held torque times the exact angle increment
        h = run.step
        th_d, th_l = yw[ROTOR][angles[d_out]], yw[ROTOR][angles[l_out]]
        p_m = tau_m[:-1] * np.diff(th_d) / h
        p_s = 0.5 * (src[:-1] * w_d[:-1] + src[1:] * w_d[1:])  # the source is a continuous sine
        p_drive = _periodic_mean(p_m + p_s, run.tw[:-1] + h / 2, _source_omega(spec))
        p_load = _periodic_mean(-tau_l[:-1] * np.diff(th_l) / h, run.tw[:-1] + h / 2, _source_omega(spec))
    else:
        p_drive = mean((tau_m + src) * w_d)
        p_load = mean(-tau_l * w_l)
    p_diss = harmonic_dissipation(spec)
    res = {
        "ratio": ratio,
        "ratio_ref": ratio_ref,
        "ratio_error": abs(ratio - ratio_ref) if ratio_ref is not None else None,
        "p_drive_W": p_drive,
        "p_load_W": p_load,
        "p_diss_W": p_diss,
        "power_balance": abs(p_drive - p_load - p_diss) / abs(p_drive) if p_drive else None,
        "window_s": float(run.tw[-1] - run.tw[0]),
    }
    zs = [n for n in run.y[ROTOR] if n.endswith("_z")]
    if zs:
        z_all = np.concatenate([np.abs(run.y[ROTOR][n]) for n in zs])
        half = len(run.t) // 2
        res["z_max_m"] = float(z_all.max())
        res["z_change_last_half_m"] = float(max(np.ptp(run.y[ROTOR][n][half:]) for n in zs))
    return res

"""Time response at one speed: the exact discrete-time map (small models) or HHT-alpha / Newmark (sparse).

:func:`integrate` (``method="auto"``) uses the exact map of :mod:`bevelrotor.analysis.exact_map`
(matrix exponential of the state matrix, no time-step error, the FMU's stepping) at or below
``system.DENSE_MAX`` reduced DOF and the banded HHT/Newmark scheme above it or when an
HHT ``alpha`` < 0 is asked for; ``method="exact"`` or ``"newmark"`` forces either.

The reduced equations M q'' + D q' + K q = T^T b u(t) (D = C + G at the speed) are integrated
with the HHT-alpha scheme (alpha in [-1/3, 0]; alpha = 0 is Newmark's average acceleration,
beta = 1/4, gamma = 1/2):

    M a_{n+1} + (1+alpha)(D v_{n+1} + K q_{n+1}) - alpha (D v_n + K q_n) = (1+alpha) f_{n+1} - alpha f_n
    q_{n+1} = q_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1})
    v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1}),   beta = (1 - alpha)^2 / 4, gamma = 1/2 - alpha

Each step solves S a_{n+1} = rhs with the constant S = M + (1+alpha) gamma h D + (1+alpha) beta
h^2 K: one real banded LU per run (:mod:`bevelrotor.analysis.banded`, O(n b^2)), then O(n b) per
step -- no dense 2n x 2n exponential, memory O(nnz). Small (dense) models use a dense LU.

Accuracy (stated, and tested against the exact exponential solution on the paper system):
second order, unconditionally stable for linear systems; alpha = 0 has no numerical damping and
a relative period error of about (omega h)^2 / 12 for a mode of circular frequency omega, so a
mode sampled at 20 steps per period carries ~0.8 % phase error per period, and the amplitude of a
forced steady response at frequency w is off by about (w h)^2 / 12 relative (0.8 % at 20 steps
per excitation period, 0.03 % at 100). alpha < 0 damps modes with omega h >> 1 (the unresolved
high-frequency content of a fine mesh) at O(alpha (omega h)^3) cost to the resolved ones.

Outputs are the export's ports (:mod:`bevelrotor.export.output_rows`), evaluated on q, q', q''
of each step: displacements, velocities, support loads, tooth forces and shaft torques.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg, sparse

from bevelrotor import BevelRotorError


@dataclass
class TransientRun:
    """Time series of one run: t [s] (n_t,), outputs (n_t, n_out) by port, final state."""

    t: np.ndarray
    y: np.ndarray
    ports: tuple
    q: np.ndarray
    v: np.ndarray
    alpha: float
    method: str = "newmark"

    @property
    def outputs(self) -> dict:
        return {p.name: self.y[:, k] for k, p in enumerate(self.ports)}


def _operators(model, speed, c_d, c_k):
    """(solve S x = b, D @, K @, M @, Br) at ``speed`` for S = M + c_d D + c_k K."""
    from bevelrotor.analysis import banded

    red = model.reduced(speed)
    if not model.is_sparse:
        M, D, K = red.M, red.C + red.G, red.K
        lu = linalg.lu_factor(M + c_d * D + c_k * K)
        return (lambda b: linalg.lu_solve(lu, b, check_finite=False)), D, K, M
    M, D, K = red.Ms, (red.Cs + red.Gs).tocsr(), red.Ks
    fac = banded.dynamic(model, speed, c_k, 1.0, c_d)
    return fac.solve, D, K, M


def periodic_start(model, speed: float, inputs, amplitudes, omega: float):
    """q0, v0 [reduced] on the periodic orbit of u_j = amplitudes_j sin(omega t) (no transient).

    The steady solution is q = Re(X e^{j w t}) with (K - w^2 M + j w D) X = T^T b (-j u0): the
    harmonic response of eq. (16) (:func:`bevelrotor.analysis.harmonic.response`).
    """
    from bevelrotor.analysis import harmonic
    from bevelrotor.export.output_rows import input_matrix

    Q = input_matrix(model, inputs) @ (-1j * np.asarray(amplitudes, dtype=float))
    # harmonic.response solves exactly this (dense or banded); on the independent DOFs the full
    # solution is the reduced one (T is a selection there)
    X = harmonic.response(model, speed, harmonic.Excitation(np.asarray(Q, dtype=complex), omega))[
        model.independent_dofs
    ]
    return X.real.copy(), (1j * omega * X).real.copy(), X


def integrate(
    model,
    speed: float,
    inputs,
    u,
    duration: float,
    step: float,
    *,
    outputs=(),
    alpha: float = 0.0,
    q0=None,
    v0=None,
    decimate: int = 1,
    progress=None,
    method: str = "auto",
) -> TransientRun:
    """Integrate the train at rotor-1 speed ``speed`` [rad/s] under inputs ``u``.

    Parameters
    ----------
    inputs : list of (node, direction)
        Input DOFs (torque: "theta"; forces "x", "y", "z").
    u : callable, :class:`bevelrotor.analysis.exact_map.Harmonic` or ndarray
        ``u(t)`` -> (n_in,) [N m, N] for scalar t [s], or samples (n_steps + 1, n_in) at t_k = k h
        (the exact map holds samples first-order: piecewise linear), or a harmonic (exact).
    outputs : list of :class:`bevelrotor.export.ports.Output`
        Ports evaluated every ``decimate``-th step.
    alpha : float
        HHT parameter in [-1/3, 0] (0: Newmark average acceleration).
    q0, v0 : ndarray, optional
        Initial reduced displacement and velocity (default rest).
    method : {"auto", "exact", "newmark"}
        "auto": the exact map at or below ``system.DENSE_MAX`` reduced DOF with alpha = 0,
        Newmark otherwise.
    """
    from bevelrotor.analysis import exact_map
    from bevelrotor.export.output_rows import input_matrix, output_rows

    if not -1.0 / 3.0 - 1e-12 <= alpha <= 0.0:
        raise BevelRotorError(f"alpha {alpha:g}: the HHT parameter must lie in [-1/3, 0]")
    if not (np.isfinite(step) and step > 0 and np.isfinite(duration) and duration > 0):
        raise BevelRotorError(f"step {step:g} s, duration {duration:g} s: both must be finite and > 0")
    if int(decimate) < 1:
        raise BevelRotorError(f"decimate {decimate}: must be an integer >= 1")
    if method not in ("auto", "exact", "newmark"):
        raise BevelRotorError(f"method {method!r}: choose from 'auto', 'exact', 'newmark'")
    if method == "exact" and alpha != 0.0:
        raise BevelRotorError(f"alpha {alpha:g}: HHT damping applies to method 'newmark', not 'exact'")
    nsteps = int(round(duration / step))
    h = float(step)
    if method == "exact" or (method == "auto" and alpha == 0.0 and not model.is_sparse):
        t, Y, ports, q, v = exact_map.integrate(
            model, speed, inputs, u, nsteps, h, outputs=outputs, q0=q0, v0=v0, decimate=decimate
        )
        if progress:
            progress(nsteps, nsteps)
        return TransientRun(t, Y, ports, q, v, 0.0, "exact")
    beta, gamma = (1 - alpha) ** 2 / 4.0, 0.5 - alpha
    solve, D, K, M = _operators(model, speed, (1 + alpha) * gamma * h, (1 + alpha) * beta * h * h)
    Br = sparse.csr_matrix(model.T_sparse.T @ input_matrix(model, inputs))
    U = exact_map.samples(u, nsteps, h, len(inputs))
    n = M.shape[0]
    q = np.zeros(n) if q0 is None else np.array(q0, dtype=float)
    v = np.zeros(n) if v0 is None else np.array(v0, dtype=float)
    rows = output_rows(model, speed, inputs, list(outputs))
    f = Br @ U[0]
    # a_0 from the equation of motion itself (M a = f - D v - K q): consistent start.
    if model.is_sparse:
        from bevelrotor.analysis import banded

        a = banded.factor(model, M.tocsr()).solve(f - D @ v - K @ q)
    else:
        a = linalg.solve(M, f - D @ v - K @ q, assume_a="pos")
    dec = int(decimate)
    keep = np.arange(0, nsteps + 1, dec)
    Y = np.empty((len(keep), len(rows.ports)))
    Y[0] = rows.evaluate(q, v, a, U[0])
    c1, c2 = (1 + alpha) * h * (1 - gamma), (1 + alpha)
    b2 = h * h * (0.5 - beta)
    row = 1
    report = max(1, nsteps // 100)
    for k in range(1, nsteps + 1):
        f_new = Br @ U[k]
        rhs = (1 + alpha) * f_new - alpha * f - D @ (v + c1 * a) - K @ (q + c2 * (h * v + b2 * a))
        a_new = solve(rhs)
        q = q + h * v + b2 * a + (h * h * beta) * a_new
        v = v + h * ((1 - gamma) * a + gamma * a_new)
        a, f = a_new, f_new
        if k % dec == 0:
            Y[row] = rows.evaluate(q, v, a, U[k])
            row += 1
        if progress and k % report == 0:
            progress(k, nsteps)
    return TransientRun(keep * h, Y, rows.ports, q, v, alpha, "newmark")


def torque_excitation(sc) -> dict:
    """The scenario's ``[excitations.torque]`` (eq. (18)); a torque run without one is refused
    before any work, naming the key (a scenario such as ross_two_shaft.toml has none)."""
    tq = sc.excitations.get("torque")
    if tq is None:
        raise BevelRotorError(
            f"{sc.train.source or sc.name}: excitations.torque: not defined in the scenario (a torque run "
            "drives eq. (18): add [excitations.torque] node, amplitude, order)"
        )
    return tq


def torque_run(
    sc,
    model,
    speed: float,
    duration: float,
    step: float,
    *,
    amplitude: float | None = None,
    alpha: float = 0.0,
    from_rest: bool = False,
    decimate: int = 1,
    progress=None,
    method: str = "auto",
):
    """The eq. (18) torque run of a scenario through :func:`integrate` (``simulate --master
    exact|newmark|auto``; ``method`` as there, the torque a :class:`~bevelrotor.analysis.exact_map.Harmonic`).

    Ports as the export's (``[export]`` table or defaults); the torque M0 sin(n Omega_i t) acts on the
    excitation node's port, other inputs are zero. Starts on the periodic orbit unless ``from_rest``.

    Returns
    -------
    run : TransientRun
    envelope : dict
        eq. (16) steady amplitude of every output [SI] (the exact periodic solution).
    info : dict
        ``input`` (port name), ``amplitude`` M0 [N m], ``omega`` [rad/s].
    """
    from bevelrotor.export import ports
    from bevelrotor.export.output_rows import output_rows
    from bevelrotor.export.statespace import final_outputs

    ins, outs = ports.resolve(sc, model, speed)
    tq = torque_excitation(sc)
    key = (tq["node"], "theta")
    if key not in ins:
        raise BevelRotorError(
            f"excitations.torque.node {tq['node']!r}: not an input port of the export "
            f"({', '.join(f'{d}:{n}' for n, d in ins)})"
        )
    M0 = tq["amplitude"] if amplitude is None else float(amplitude)
    omega = tq["order"] * float(model.rotor_speeds(speed)[model.rotor_of(tq["node"])])
    amps = np.zeros(len(ins))
    amps[ins.index(key)] = M0
    final = final_outputs(model, ins, (), outs)
    q0, v0, X = periodic_start(model, speed, ins, amps, omega)
    rows = output_rows(model, speed, ins, final)
    U = -1j * amps
    Y = rows.Cq @ X + rows.Cv @ (1j * omega * X) + rows.Ca @ (-(omega**2) * X) + rows.Du @ U
    from bevelrotor.analysis.exact_map import Harmonic

    run = integrate(
        model,
        speed,
        ins,
        Harmonic(omega, sin=tuple(amps)),
        duration,
        step,
        outputs=final,
        alpha=alpha,
        q0=None if from_rest else q0,
        v0=None if from_rest else v0,
        decimate=decimate,
        progress=progress,
        method=method,
    )
    envelope = {p.name: float(abs(y)) for p, y in zip(rows.ports, Y)}
    return run, envelope, {"input": f"n{_port_id(tq['node'])}_torque", "amplitude": M0, "omega": omega}


def _port_id(node) -> str:
    from bevelrotor.export.ports import ident

    return ident(node)

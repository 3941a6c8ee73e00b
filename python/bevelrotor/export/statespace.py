"""First-order state space of the reduced train at one speed, as python-control ``ss``.

State x = [q_r; dq_r/dt] (reduced coordinates, see :mod:`bevelrotor.system`), so

    A = [[0, I], [-M_r\\K_r, -M_r\\(C_r + G_r)]],   B = [[0], [M_r\\(T^T b)]]

with b the full-coordinate direction of each input (a unit torque or force on one DOF). The
solves use one Cholesky factorisation of M_r; no inverse is formed.

Ports are chosen in :mod:`bevelrotor.export.ports` (``[export]`` table, CLI flags, defaults);
:func:`from_scenario` adds the operating point, built-in source, nominals and DefaultExperiment
(:mod:`bevelrotor.export.operating`). Every port is a perturbation about steady rotation.

Outputs (names stable and human-readable, SI):

* ``n<node>_<dir>`` : displacement x, y, z [m] and theta [rad] at each output node
  (default: the scenario's ``analysis.outputs``, the bearing nodes 1, 3, 6, 8 of the paper);
* ``n<node>_omega`` : angular velocity d theta/dt [rad/s] at each torque port;
* ``mesh<k>_force`` : dynamic tooth force of mesh k along its line of action [N], positive when
  gear 1 pushes gear 2 (a positive driving torque on gear 1 gives F = T / d1 statically).
  For a rigid mesh it is the constraint force: the residual of the full equations of motion
  r = M q'' + (C + G) q' + K q - b u lies along the line-of-action vector v, and
  F = -v.r / (v.v). For a penalty mesh it is -k_m v.q - c_m v.q'.

* ``n<node>_v<dir>`` : velocities [m/s, rad/s];
* ``<support>_F<dir>`` / ``_M<dir>`` : load the shaft puts on a support [N, N m];
* ``shaft_<a>_<b>_torque`` : elastic torque of a shaft segment [N m].

Inputs: ``n<node>_torque`` [N m] on each torque port (default: the scenario's torque
excitation node, gear 1 for the paper, and the far end of the last rotor) and any
``n<node>_f<dir>`` force ports requested.
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

from bevelrotor.export.description import Flange, LinearModel, Port
from bevelrotor.export.output_rows import UNITS, VUNITS, output_rows  # noqa: F401 (re-exported)
from bevelrotor.export.ports import Output, ident


def _ident(label) -> str:
    return ident(label)


_PERT = "perturbation about steady rotation"


def final_outputs(model, inputs, output_nodes=(), outputs=None) -> list:
    """The exported output list, in order: the ``output_nodes``' x, y, z, theta (free DOFs), the
    DOF outputs asked for, angle and speed at every torque input (the flanges), then the rest."""
    wanted = [
        Output("dof", (node, d))
        for node in output_nodes
        for d in ("x", "y", "z", "theta")
        if model.dof(node, d) not in model.fixed_dofs
    ]
    flange_outs = []
    for node, d in inputs:
        if d == "theta":
            flange_outs += [Output("dof", (node, "theta"), 0), Output("dof", (node, "theta"), 1)]
    extra = list(outputs or [])
    dof_extra = [o for o in extra if o.kind == "dof"]
    order = wanted + [o for o in dof_extra if o not in wanted] + flange_outs + [o for o in extra if o.kind != "dof"]
    seen, final = set(), []
    for o in order:
        if o not in seen:
            seen.add(o)
            final.append(o)
    return final


def linear_model(
    model,
    speed: float,
    *,
    inputs,
    output_nodes=(),
    outputs=None,
    name: str = "BevelRotorTrain",
    description: str = "",
    meta=None,
    speed_label: str = "",
) -> LinearModel:
    """The exported :class:`LinearModel` of ``model`` at rotor-1 speed ``speed`` [rad/s].

    Parameters
    ----------
    inputs : list of (node, direction)
        Torque ports are (node, "theta"); forces (node, "x"/"y"/"z").
    output_nodes : list of node labels
        Nodes whose x, y, z, theta displacements are outputs (kept for callers that do not use
        :mod:`bevelrotor.export.ports`; rigidly held directions are skipped).
    outputs : list of :class:`bevelrotor.export.ports.Output`, optional
        Resolved output ports, appended after ``output_nodes``'s. The angle and angular speed at
        every torque input are always added (they make the flanges).
    speed_label : str
        Appended to every port description (e.g. "at 2800 rpm").
    """
    red = model.reduced(speed)
    T = red.T
    n = T.shape[1]
    D = red.C + red.G
    cho = linalg.cho_factor(red.M)
    at = f" ({_PERT}{' ' + speed_label if speed_label else ''})"
    bfull = np.zeros((model.n, len(inputs)))
    in_ports = []
    for j, (node, d) in enumerate(inputs):
        bfull[model.dof(node, d), j] = 1.0
        if d == "theta":
            in_ports.append(
                Port(f"n{_ident(node)}_torque", "N.m", f"torque on node {node} about its rotor's +z axis{at}")
            )
        else:
            in_ports.append(Port(f"n{_ident(node)}_f{d}", "N", f"force on node {node} along {d}{at}"))
    Br = T.T @ bfull
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -linalg.cho_solve(cho, red.K)
    A[n:, n:] = -linalg.cho_solve(cho, D)
    B = np.zeros((2 * n, len(inputs)))
    B[n:] = linalg.cho_solve(cho, Br)

    final = final_outputs(model, inputs, output_nodes, outputs)

    rows = output_rows(model, speed, inputs, final, at)
    # q_r'' = A[n:] x + B[n:] u turns the acceleration rows into state-space rows.
    Cmat = np.hstack([rows.Cq, rows.Cv]) + rows.Ca @ A[n:]
    Dmat = rows.Du + rows.Ca @ B[n:]
    out_ports = list(rows.ports)
    names = [f"q{i + 1}" for i in range(n)] + [f"v{i + 1}" for i in range(n)]
    flanges = tuple(
        Flange(
            f"n{_ident(node)}",
            f"n{_ident(node)}_torque",
            f"n{_ident(node)}_theta",
            f"n{_ident(node)}_omega",
            f"rotational flange at node {node}",
        )
        for node, d in inputs
        if d == "theta"
    )
    return LinearModel(
        name,
        A,
        B,
        Cmat,
        Dmat,
        tuple(in_ports),
        tuple(out_ports),
        state_names=tuple(names),
        description=description or f"geared rotor train at {speed * 30 / np.pi:.6g} rpm of rotor 1",
        meta={"speed_rad_s": float(speed), **(meta or {})},
        flanges=flanges,
    )


def speed_tag(rpm: float) -> str:
    """``2800`` -> ``2800rpm``, ``2800.5`` -> ``2800p5rpm`` (identifier-safe)."""
    txt = f"{rpm:.6g}"
    if "e" in txt:
        txt = f"{rpm:.0f}"
    return txt.replace(".", "p").replace("-", "m") + "rpm"


def check_exportable(model, periodic: bool = False) -> None:
    """Refuse a periodic mesh the exported model cannot carry (issue 18: only ``export --fmu``
    carries one, ``periodic``), before any work."""
    for i, (m, _) in enumerate(model.meshes):
        if getattr(m, "periodic", None) is not None and not periodic:  # the FMU only (mesh_fmu)
            from bevelrotor import BevelRotorError

            raise BevelRotorError(
                f"{model.locate(('meshes', i, 'periodic'))}: this state-space model has no periodic "
                "mesh (not implemented; only export --fmu carries one): remove the [meshes.periodic] "
                "table for the mean mesh stiffness, or integrate it with simulate --master newmark"
            )


def from_scenario(
    sc,
    model,
    speed: float,
    name: str | None = None,
    *,
    inputs=None,
    outputs=None,
    periodic: bool = False,
    mesh_steps=None,
    what: str = "export",
) -> LinearModel:
    """The exported model with the scenario's ports (``[export]`` table or the defaults).

    Carries the operating point (name ``BevelRotor_<scenario>_<speed>rpm[_<torque>Nm]``, read-only
    ``speed_rpm`` and every rotor's speed), the rigid-body modes in its description, the
    built-in eq. (18) source on the torque excitation port (amplitude M0, frequency n Omega_i),
    per-state nominals and a DefaultExperiment (see :mod:`bevelrotor.export.operating`).
    ``inputs``/``outputs`` are port texts (CLI flags) that replace the scenario's. ``periodic``:
    carry a ``[meshes.periodic]`` mesh as :attr:`LinearModel.mesh` (the FMU only,
    :mod:`bevelrotor.export.mesh_fmu`; ``mesh_steps`` its Co-Simulation sub-steps per mesh period);
    else such a mesh is refused. ``what`` names the command for the size check
    (:func:`bevelrotor.export.limits.check_export_size`).
    """
    from bevelrotor.export import operating, ports, rigid
    from bevelrotor.export.limits import check_export_size

    check_exportable(model, periodic)
    check_export_size(model, what, speed=speed)
    rpm = float(f"{speed * 30 / np.pi:.12g}")  # the rpm the user typed, without the rad/s round trip
    ins, outs = ports.resolve(sc, model, speed, inputs, outputs)
    from bevelrotor.export.operating_point import torque_tag

    torque = float(getattr(model.train, "torque", 0.0) or 0.0)
    ident_ = name or (f"BevelRotor_{_ident(sc.name)}_{speed_tag(rpm)}" + (f"_{torque_tag(torque)}" if torque else ""))
    label = f"at {rpm:.6g} rpm of rotor 1" + (f", {torque:.6g} N m transmitted" if torque else "")
    lm = linear_model(
        model,
        speed,
        inputs=ins,
        outputs=outs,
        name=ident_,
        speed_label=label,
        meta={"scenario": sc.name, "speed_rpm": float(rpm)},
    )
    # rigid-body modes as exact integrators (no round-off eigenvalues at +1e-4 1/s)
    lm = rigid.deflate(lm, model, speed)
    lm = operating.finish(sc, model, speed, lm)
    if periodic and any(getattr(m, "periodic", None) is not None for m, _ in model.meshes):
        from bevelrotor.export import mesh_fmu

        kw = {} if mesh_steps is None else {"steps_per_period": mesh_steps}
        lm.mesh = mesh_fmu.mesh_table(lm, model, speed, ins, final_outputs(model, ins, (), outs), **kw)
        lm.constants = lm.constants + mesh_fmu.mesh_constants(lm.mesh)
        lm.description += (
            f". Periodic mesh {lm.mesh.mesh_index + 1}: k(tau), e(tau) at tau = {lm.mesh.omega_m:.6g} t "
            f"(Co-Simulation: trapezoidal = Newmark average acceleration, sub-step <= {lm.mesh.max_step:.6g} s)"
        )
        lm.validate()
    return lm


def to_control(lm: LinearModel):
    """python-control ``StateSpace`` with the LinearModel's named inputs, outputs and states."""
    import control

    return control.ss(
        lm.A,
        lm.B,
        lm.C,
        lm.D,
        inputs=[p.name for p in lm.inputs],
        outputs=[p.name for p in lm.outputs],
        states=list(lm.state_names),
        name=lm.name,
    )


def steady_state_x0(lm: LinearModel, input_name: str, amplitude: float, omega: float) -> np.ndarray:
    """Initial state that makes the response to u = amplitude sin(omega t) periodic from t = 0.

    For u = Re(-j M0 e^{jwt}) the periodic solution is x = Re(X e^{jwt}) with
    (jw I - A) X = B (-j M0); x(0) = Re X. Starting there there is no transient and no
    rigid-body drift (a free twist otherwise picks up M0 / (J w) t from a start at rest).
    """
    j = lm.input_index(input_name)
    X = linalg.solve(1j * omega * np.eye(lm.nx) - lm.A, lm.B[:, j] * (-1j * amplitude))
    return X.real.copy()

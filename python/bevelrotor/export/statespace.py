"""First-order state space of the reduced train at one speed, as python-control ``ss``.

State x = [q_r; dq_r/dt] (reduced coordinates, see :mod:`bevelrotor.system`), so

    A = [[0, I], [-M_r\\K_r, -M_r\\(C_r + G_r)]],   B = [[0], [M_r\\(T^T b)]]

with b the full-coordinate direction of each input (a unit torque or force on one DOF). The
solves use one Cholesky factorisation of M_r; no inverse is formed.

Outputs (names stable and human-readable, SI):

* ``n<node>_<dir>`` : displacement x, y, z [m] and theta [rad] at each output node
  (default: the scenario's ``analysis.outputs``, the bearing nodes 1, 3, 6, 8 of the paper);
* ``n<node>_omega`` : angular velocity d theta/dt [rad/s] at each torque port;
* ``mesh<k>_force`` : dynamic tooth force of mesh k along its line of action [N], positive when
  gear 1 pushes gear 2 (a positive driving torque on gear 1 gives F = T / d1 statically).
  For a rigid mesh it is the constraint force: the residual of the full equations of motion
  r = M q'' + (C + G) q' + K q - b u lies along the line-of-action vector v, and
  F = -v.r / (v.v). For a penalty mesh it is -k_m v.q - c_m v.q'.

Inputs: ``n<node>_torque`` [N m] on each torque port (default: the scenario's torque
excitation node, gear 1 for the paper) and any ``n<node>_f<dir>`` force ports requested.
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.export.description import LinearModel, Port

UNITS = {"x": "m", "y": "m", "z": "m", "theta": "rad", "phi": "rad", "psi": "rad"}


def _ident(label) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in str(label))


def port_spec(model, inputs=None, outputs=None, torque_nodes=None):
    """Normalise the port lists: inputs as (node, dir) pairs, outputs as (node, dirs)."""
    if inputs is None:
        inputs = [(n, "theta") for n in (torque_nodes or [])]
    for n, d in inputs:
        model.dof(n, d)
    if outputs is None:
        outputs = []
    return list(inputs), list(outputs)


def linear_model(model, speed: float, *, inputs, output_nodes, name: str = "BevelRotorTrain",
                 description: str = "", meta=None) -> LinearModel:
    """The exported :class:`LinearModel` of ``model`` at rotor-1 speed ``speed`` [rad/s].

    Parameters
    ----------
    inputs : list of (node, direction)
        Torque ports are (node, "theta"); forces (node, "x"/"y"/"z").
    output_nodes : list of node labels
        Nodes whose x, y, z, theta displacements are outputs.
    """
    red = model.reduced(speed)
    T = red.T
    n = T.shape[1]
    D = red.C + red.G
    cho = linalg.cho_factor(red.M)
    bfull = np.zeros((model.n, len(inputs)))
    in_ports = []
    for j, (node, d) in enumerate(inputs):
        bfull[model.dof(node, d), j] = 1.0
        if d == "theta":
            in_ports.append(Port(f"n{_ident(node)}_torque", "N.m", f"torque on node {node} about its rotor axis"))
        else:
            in_ports.append(Port(f"n{_ident(node)}_f{d}", "N", f"force on node {node} along {d}"))
    Br = T.T @ bfull
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -linalg.cho_solve(cho, red.K)
    A[n:, n:] = -linalg.cho_solve(cho, D)
    B = np.zeros((2 * n, len(inputs)))
    B[n:] = linalg.cho_solve(cho, Br)
    rows, drows, out_ports = [], [], []
    for node in output_nodes:
        for d in ("x", "y", "z", "theta"):
            c = np.zeros(2 * n)
            c[:n] = T[model.dof(node, d)]
            rows.append(c)
            drows.append(np.zeros(len(inputs)))
            out_ports.append(Port(f"n{_ident(node)}_{d}", UNITS[d], f"{d} displacement at node {node}"))
    for (node, d) in inputs:
        if d != "theta":
            continue
        c = np.zeros(2 * n)
        c[n:] = T[model.dof(node, "theta")]
        rows.append(c)
        drows.append(np.zeros(len(inputs)))
        out_ports.append(Port(f"n{_ident(node)}_omega", "rad/s", f"angular velocity of node {node}"))
    M, Cf, G, K = model.matrices(speed)
    for k, (mesh, geo) in enumerate(model.meshes):
        v, idx = model.mesh_vector(mesh, geo)
        vf = np.zeros(model.n)
        vf[idx] = v
        if mesh.stiffness is None:
            # r = M T qdd + (C+G) T qd + K T q - b u, with qdd = A[n:] x + B[n:] u. At rigidly
            # held DOFs r also carries the support reactions, so project on the free DOFs only
            # (there r = v F exactly).
            MT = M @ T
            r_x = MT @ A[n:] + np.hstack([K @ T, (Cf + G) @ T])
            r_u = MT @ B[n:] - bfull
            vp = vf.copy()
            vp[model.fixed_dofs] = 0.0
            c = -(vp @ r_x) / (vp @ vp)
            dd = -(vp @ r_u) / (vp @ vp)
        else:
            c = -np.r_[mesh.stiffness * (vf @ T), mesh.damping * (vf @ T)]
            dd = np.zeros(len(inputs))
        rows.append(c)
        drows.append(dd)
        out_ports.append(Port(f"mesh{k + 1}_force", "N", f"dynamic tooth force of mesh {k + 1} along its line of action"))
    Cmat = np.array(rows) if rows else np.zeros((0, 2 * n))
    Dmat = np.array(drows) if drows else np.zeros((0, len(inputs)))
    names = [f"q{i + 1}" for i in range(n)] + [f"v{i + 1}" for i in range(n)]
    return LinearModel(name, A, B, Cmat, Dmat, tuple(in_ports), tuple(out_ports), state_names=tuple(names),
                       description=description or f"geared rotor train at {speed * 30 / np.pi:.6g} rpm of rotor 1",
                       meta={"speed_rad_s": float(speed), **(meta or {})})


def from_scenario(sc, model, speed: float, name: str | None = None) -> LinearModel:
    """Exported model with the scenario's default ports (torque excitation node, output nodes)."""
    tq = sc.excitations.get("torque")
    if tq is None:
        raise BevelRotorError("excitations.torque: the scenario declares no torque port to export")
    ident = name or "BevelRotor_" + _ident(sc.name)
    return linear_model(model, speed, inputs=[(tq["node"], "theta")], output_nodes=sc.analysis["outputs"],
                        name=ident, description=sc.description, meta={"scenario": sc.name})


def to_control(lm: LinearModel):
    """python-control ``StateSpace`` with the LinearModel's named inputs, outputs and states."""
    import control

    return control.ss(lm.A, lm.B, lm.C, lm.D, inputs=[p.name for p in lm.inputs],
                      outputs=[p.name for p in lm.outputs], states=list(lm.state_names), name=lm.name)


def steady_state_x0(lm: LinearModel, input_name: str, amplitude: float, omega: float) -> np.ndarray:
    """Initial state that makes the response to u = amplitude sin(omega t) periodic from t = 0.

    For u = Re(-j M0 e^{jwt}) the periodic solution is x = Re(X e^{jwt}) with
    (jw I - A) X = B (-j M0); x(0) = Re X. Starting there there is no transient and no
    rigid-body drift (a free twist otherwise picks up M0 / (J w) t from a start at rest).
    """
    j = lm.input_index(input_name)
    X = linalg.solve(1j * omega * np.eye(lm.nx) - lm.A, lm.B[:, j] * (-1j * amplitude))
    return X.real.copy()

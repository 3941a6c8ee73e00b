"""The operating point and the solver data of an exported model.

A model exported at one speed is linear about steady rotation: every port is a perturbation.
:func:`finish` makes that explicit and gives the generators what a co-simulation user needs:

* **Operating point.** Read-only constants ``speed_rpm`` (rotor 1) and ``<rotor>_speed_rpm``
  for every further rotor; a description naming the speed, the rotor speeds and the rigid-body
  modes (with the scenario key that removes each, from
  :func:`bevelrotor.analysis.modal.rigid_body_modes`).
* **Built-in source.** The scenario's torque excitation, eq. (18) M0 sin(n Omega_i t), on its
  port: ``source_amplitude`` = M0 [N m], ``source_omega`` = n Omega_i [rad/s].
* **Nominals.** One scale per state from the model itself (:func:`state_nominals`): the
  amplitude of the state's steady response to the built-in source -- and to every other input at
  a reference size -- at the source frequency, floored at 1e-3 of the largest state of its kind
  (translation, rotation; their velocities) so that a state the source hardly moves still gets
  a tolerance of its kind's scale. Solvers use absolute tolerance = rtol x nominal.
* **DefaultExperiment.** Five source periods (or five periods of the slowest flexible mode),
  a step of 1/20 of the period of the fastest retained oscillatory mode (rounded down to 1, 2 or 5
  x 10^k s; at most 1/40 of the source period) and a relative tolerance of 1e-6.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import linalg

from bevelrotor.export.description import Constant, DefaultExperiment, LinearModel, SineSource
from bevelrotor.export.ports import ident

#: force-input reference size: the reference torque at this arm [m]
FORCE_ARM = 0.1
#: torque-input reference size when the model has no source [N m]
TORQUE_REF = 100.0
NOMINAL_FLOOR = 1e-3
TOLERANCE = 1e-6


def nice_floor(x: float) -> float:
    """Largest 1, 2 or 5 x 10^k not above x."""
    e = math.floor(math.log10(x))
    for m in (5.0, 2.0, 1.0):
        v = m * 10.0**e
        if v <= x * (1 + 1e-12):
            return v
    return 10.0 ** (e - 1) * 5.0


def reference_frequency(lm: LinearModel) -> float:
    """The source frequency, else half the slowest nonzero eigenvalue magnitude [rad/s]."""
    if lm.source is not None and lm.source.omega > 0:
        return float(lm.source.omega)
    mag = np.abs(linalg.eigvals(lm.A))
    nz = mag[mag > 1e-6 * max(mag.max(), 1e-300)]
    return 0.5 * float(nz.min()) if nz.size else 1.0


def state_nominals(lm: LinearModel, groups=None) -> np.ndarray:
    """Per-state nominal values [state units] (see the module docstring).

    Parameters
    ----------
    lm : LinearModel
    groups : sequence of int, optional
        Kind of every state (states of one kind share a floor); default: all one kind.
    """
    n = lm.nx
    w = reference_frequency(lm)
    ref = abs(lm.source.amplitude) if lm.source is not None and lm.source.amplitude else TORQUE_REF
    scales = np.array([ref if p.unit == "N.m" else ref / FORCE_ARM for p in lm.inputs])
    with warnings.catch_warnings():
        # near a resonance (an undamped model, a stiff penalty mesh) the solve is ill-conditioned;
        # a nominal is a scale, so its leading digits are all that matter
        warnings.simplefilter("ignore", linalg.LinAlgWarning)
        X = linalg.solve(1j * w * np.eye(n) - lm.A, lm.B * scales[None, :])
    X[~np.isfinite(X)] = 0.0
    nom = np.abs(X).max(axis=1) if lm.nu else np.zeros(n)
    groups = np.zeros(n, int) if groups is None else np.asarray(groups)
    for g in np.unique(groups):
        sel = groups == g
        top = nom[sel].max()
        if top > 0:
            nom[sel] = np.maximum(nom[sel], NOMINAL_FLOOR * top)
    nom[nom <= 0] = 1.0
    return nom


def default_experiment(lm: LinearModel) -> DefaultExperiment:
    """Five source periods at a step resolving the fastest retained eigenvalue."""
    lam = linalg.eigvals(lm.A)
    # Overdamped real roots (oil-film damping on a light journal) need no resolution in time: the
    # exact CS step and stiff ME solvers integrate them; the step resolves oscillatory modes.
    osc = lam[np.abs(lam.imag) > 1e-6 * np.abs(lam)]
    pool = osc if osc.size else lam
    fastest = float(np.abs(pool).max()) if pool.size else 1.0
    step = 2 * np.pi / max(fastest, 1e-300) / 20
    if lm.source is not None and lm.source.omega > 0:
        period = 2 * np.pi / lm.source.omega
    else:
        period = 2 * np.pi / reference_frequency(lm) / 2
    step = nice_floor(min(step, period / 40))
    stop = math.ceil(5 * period / step) * step
    return DefaultExperiment(0.0, float(stop), float(step), TOLERANCE)


def state_groups(model, lm: LinearModel) -> list[int]:
    """Kinds of the states q_r, v_r of :func:`bevelrotor.export.statespace.linear_model` (or of
    its deflated form, :func:`bevelrotor.export.rigid.state_groups`)."""
    from bevelrotor.export import rigid

    if rigid.rigid_count(lm) or lm.meta.get("flexible_parts") is not None:
        return rigid.state_groups(lm)
    _ = model.T
    kind = [0 if model.dof_names[i][2] in ("x", "y", "z") else 1 for i in model.independent_dofs]
    return kind + [k + 2 for k in kind]


def _flange_speeds(model, speed: float, lm: LinearModel) -> dict:
    """{flange torque input: steady angular speed of its rotor [rad/s]} (the SSP's load speed)."""
    w = model.rotor_speeds(speed)
    by_ident = {f"n{ident(nd.label)}_torque": nd.label for nd in model.nodes if nd.user}
    return {
        f.torque_input: float(w[model.rotor_of(by_ident[f.torque_input])])
        for f in lm.flanges
        if f.torque_input in by_ident
    }


def finish(sc, model, speed: float, lm: LinearModel, groups=None) -> LinearModel:
    """Add operating point, source, nominals and DefaultExperiment to a scenario's model
    (``groups``: the states' kinds for the nominals; default :func:`state_groups`)."""
    from bevelrotor.analysis.modal import rigid_body_modes

    rpm = float(f"{speed * 30 / np.pi:.12g}")  # the rpm the user gave, without rad/s round-off
    speeds = [float(f"{v:.12g}") for v in model.rotor_speeds(speed) * 30 / np.pi]
    names = [r.name for r in model.train.rotors]
    consts = [
        Constant(
            "speed_rpm",
            float(rpm),
            "rpm",
            f"speed of {names[0]} at the operating point [rpm]; "
            "every port is a perturbation about steady rotation at this speed",
        )
    ]
    for r, s in list(zip(names, speeds))[1:]:
        consts.append(Constant(f"{ident(r)}_speed_rpm", float(s), "rpm", f"speed of {r} at the operating point [rpm]"))
    torque = float(getattr(model.train, "torque", 0.0) or 0.0)
    power = torque * float(speed)
    if torque:
        consts.append(
            Constant(
                "torque_Nm",
                torque,
                "N.m",
                "torque transmitted at the operating point, on "
                f"{names[0]} about its +z [N m] (its tooth forces load the bearings statically)",
            )
        )
        consts.append(Constant("power_W", power, "W", "power transmitted at the operating point [W]"))
    lm.constants = tuple(consts)
    tq = sc.excitations.get("torque")
    if tq is not None:
        port = f"n{ident(tq['node'])}_torque"
        if port in [p.name for p in lm.inputs]:
            omega = tq["order"] * float(model.rotor_speeds(speed)[model.rotor_of(tq["node"])])
            lm.source = SineSource(port, float(tq["amplitude"]), omega)
    rig = rigid_body_modes(model, speed)
    lm.meta = {
        **lm.meta,
        "rigid_body_modes": rig["count"],
        "torque_Nm": torque,
        "power_W": power,
        "flange_speeds_rad_s": _flange_speeds(model, speed, lm),
        "rigid_body_mechanisms": [{k: m[k] for k in ("kind", "rotors", "text", "remove")} for m in rig["mechanisms"]],
    }
    parts = [f"{sc.name}: linear model of the perturbations about steady rotation at {rpm:.6g} rpm of {names[0]}"]
    if len(names) > 1:
        parts[0] += " (" + ", ".join(f"{r} {s:.6g} rpm" for r, s in zip(names, speeds)) + ")"
    parts[0] += (
        f", transmitting {torque:.6g} N m ({power / 1e3:.6g} kW; the tooth forces in the static bearing "
        "loads and so in the oil-film coefficients)"
        if torque
        else ", transmitting no torque "
        "(bearings loaded by gravity only; [operating] torque or --torque/--power sets it)"
    )
    thrust = [
        s
        for s in model.train.supports
        if s.kind == "spring" and s.params.get("direction") == "z" and s.name.startswith("thrust bearing (")
    ]
    for s in thrust:
        parts.append(
            f"{s.name}: axial spring k = {s.params['k']:g} N/m, c = {s.params.get('c') or 0.0:g} N s/m at node {s.node}"
        )
    if rig["count"]:
        parts.append(
            f"{rig['count']} rigid-body mode(s): "
            + "; ".join(f"{m['text']}, removed by {m['remove']}" for m in rig["mechanisms"])
        )
    else:
        parts.append("no rigid-body modes")
    if lm.source is not None:
        parts.append(
            f"built-in source: {lm.source.amplitude:g} N m sin({lm.source.omega:.6g} t) on {lm.source.input} "
            "(eq. 18; set source_amplitude = 0 when a connected model drives the port)"
        )
    lm.description = ". ".join(parts)
    lm.nominals = state_nominals(lm, state_groups(model, lm) if groups is None else groups)
    lm.default_experiment = default_experiment(lm)
    lm.validate()
    return lm

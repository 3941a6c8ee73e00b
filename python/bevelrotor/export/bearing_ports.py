"""``export --bearing-ports``: the rotor without its plain journal bearings, the journals as ports.

The nonlinear oil film of a plain journal bearing cannot live in a linear FMU, so the rotor is
exported without it and the film is a separate component (the bearing FMU, or the Python film of
:mod:`bevelrotor.analysis.nonlinear_bearings` in the project's own master) connected through ports:

* the journals' eight coefficients are **removed** from the exported model (the same stamps
  :class:`~bevelrotor.analysis.nonlinear_bearings.JournalBearings` subtracts for the Python
  nonlinear integration: the two linear parts are identical);
* for each plain journal at node N the rotor gets the **outputs** ``nN_x``, ``nN_y`` [m] and
  ``nN_vx``, ``nN_vy`` [m/s] (the journal's lateral displacement and velocity, ports ``x:N``,
  ``y:N``, ``vx:N``, ``vy:N`` of :mod:`bevelrotor.export.ports`) and the **inputs** ``nN_fx``,
  ``nN_fy`` [N] (``force_x:N``, ``force_y:N``): the film force on the journal;
* **tilting-pad bearings stay linear** (their eight coefficients at the export speed are in the
  rotor model), as in ``simulate --bearings nonlinear``.

Static equilibrium. Every exported value is a perturbation about the static equilibrium at the
export speed, as in every other export. The static bearing loads are balanced inside the linear
rotor (they do not appear in it); the bearing component is told its static journal position
``(x0, y0)`` (global lateral axes of the rotor, :func:`bearing_parameters`) and returns the
perturbation force ``F(x0 + x, y0 + y, vx, vy) - F(x0, y0, 0, 0)``, zero at zero input. Linearised,
that force is ``-(K z + C z')`` with the removed eight coefficients: connected to
:func:`linearised_bearing` components the ports model is the ordinary export exactly.

Held only through the ports. Without its journals a rotor is usually laterally free (the paper's
rotor 1 and a Jeffcott rotor have nothing else holding them sideways): the exported component has
zero-stiffness lateral modes of its own, which the gyroscopic coupling keeps from being deflated
into exact integrators (:mod:`bevelrotor.export.rigid` deflates only modes that decouple exactly).
It is a valid component of a system -- the film closes those modes -- but not a model to run
alone; :func:`free_lateral_modes` counts them and the export says so instead of printing a
stand-alone stable step.
"""

from __future__ import annotations

import math

import numpy as np

from bevelrotor import BevelRotorError
from bevelrotor.export.description import LinearModel, Port
from bevelrotor.export.ports import ident

#: output quantities of a journal port, in order
JOURNAL_OUTPUTS = ("x", "y", "vx", "vy")
#: input quantities of a journal port
JOURNAL_INPUTS = ("force_x", "force_y")


def journal_supports(model, where: str = "--bearing-ports") -> list:
    """The plain journal supports of ``model``; a one-line error when there is none."""
    js = [s for s in model.supports if s.kind == "journal"]
    if not js:
        kinds = sorted({s.kind for s in model.supports})
        raise BevelRotorError(
            f"{where}: the scenario has no plain journal bearing (kind = \"journal\"; its supports are "
            f"{', '.join(kinds) or 'none'}); tilting pads stay linear, so there is nothing to turn into ports"
        )
    nodes = [s.node for s in js]
    dup = {n for n in nodes if nodes.count(n) > 1}
    if dup:
        raise BevelRotorError(f"{where}: two journal bearings at node {sorted(dup)[0]}: one port per node")
    return js


class WithoutJournals:
    """``model`` with the plain journals' eight coefficients taken out of :meth:`reduced`.

    Everything else is delegated, so the export (:mod:`~bevelrotor.export.statespace`, rigid-mode
    deflation, nominals) sees one consistent set of matrices. Dense models only.
    """

    def __init__(self, model):
        from bevelrotor.analysis.nonlinear_bearings import JournalBearings

        if model.is_sparse:
            raise BevelRotorError(
                f"--bearing-ports: the model has {model.n_reduced} reduced DOF (sparse); ports on the journals "
                "are built for dense models only"
            )
        self._model = model
        self.journals = JournalBearings(model, journal_supports(model))

    def __getattr__(self, name):
        return getattr(self._model, name)

    def reduced(self, speed: float, whirl: float | None = None):
        from bevelrotor.system.reduced import Reduced

        red = self._model.reduced(speed, whirl)
        Kj, Cj = self.journals.stamps(speed)
        return Reduced(red.M, red.C - Cj, red.G, red.K - Kj, red.T, speed)


def journal_port_texts(model) -> tuple[list[str], list[str]]:
    """(input texts, output texts) of the journal ports (:mod:`bevelrotor.export.ports` syntax)."""
    ins, outs = [], []
    for s in journal_supports(model):
        ins += [f"{q}:{s.node}" for q in JOURNAL_INPUTS]
        outs += [f"{q}:{s.node}" for q in JOURNAL_OUTPUTS]
    return ins, outs


def journal_port_names(model) -> list[dict]:
    """Per journal: node, support name and the rotor's port names (``fx``, ``fy``, ``x``, ...)."""
    out = []
    for s in journal_supports(model):
        n = f"n{ident(s.node)}"
        out.append(
            {
                "node": s.node,
                "name": s.spec.name or s.describe(),
                "fx": f"{n}_fx",
                "fy": f"{n}_fy",
                "x": f"{n}_x",
                "y": f"{n}_y",
                "vx": f"{n}_vx",
                "vy": f"{n}_vy",
            }
        )
    return out


def _check_outputs(texts):
    from bevelrotor.export.ports import DISPLACEMENTS, VELOCITIES, _split

    ok = set(DISPLACEMENTS) | set(VELOCITIES) | {"displacements", "velocities"}
    for t in texts:
        q, _ = _split(t, "--output")
        if q not in ok:
            raise BevelRotorError(
                f"--output {t!r}: with --bearing-ports only displacement/velocity outputs (the removed "
                "journals would make reactions and mesh forces wrong)"
            )


def port_model(sc, model, speed: float, *, inputs=None, outputs=None, name: str | None = None) -> LinearModel:
    """The exported rotor with its plain journals as ports (module docstring).

    Parameters
    ----------
    sc : Scenario
    model : RotorTrain
    speed : float
        Rotor-1 speed [rad/s] of the operating point.
    inputs, outputs : list of str, optional
        Extra port texts (``--input``/``--output``), added after the journal ports. Outputs are
        limited to displacements and velocities (reactions and mesh forces would need the film).
    name : str, optional
        Model identifier; default ``BevelRotor_<scenario>_<speed>rpm[_<torque>Nm]_ports``.
    """
    from bevelrotor.export.statespace import from_scenario, speed_tag

    wj = WithoutJournals(model)
    j_in, j_out = journal_port_texts(model)
    extra_in = list(inputs or [])
    extra_out = list(outputs or [])
    _check_outputs(extra_out)
    outs = j_out + [f"displacements:{n}" for n in sc.analysis["outputs"]] + extra_out
    rpm = float(f"{speed * 30 / np.pi:.12g}")
    if name is None:
        from bevelrotor.export.operating_point import torque_tag

        torque = float(getattr(model.train, "torque", 0.0) or 0.0)
        name = f"BevelRotor_{ident(sc.name)}_{speed_tag(rpm)}" + (f"_{torque_tag(torque)}" if torque else "") + "_ports"
    lm = from_scenario(sc, wj, speed, name=name, inputs=j_in + extra_in, outputs=outs)
    ports = journal_port_names(model)
    free = free_lateral_modes(lm, wj, speed)
    own = train_rigid_modes(model, speed)
    lm.meta = {
        **lm.meta,
        "bearing_ports": ports,
        "free_modes_without_journals": free,
        "train_rigid_body_modes": own,
    }
    if own and not lm.meta.get("rigid_body_modes"):  # finish() looked at the journal-free split only
        lm.description = lm.description.replace("no rigid-body modes", f"{own} rigid-body mode(s) of the train")
        lm.meta["rigid_body_modes"] = own
        lm.meta["rigid_body_modes_deflated"] = False
    pads = [s.spec.name or s.describe() for s in model.supports if s.kind == "tilting_pad"]
    lm.description += (
        ". Bearing ports: the plain journal bearings ("
        + ", ".join(f"{p['name']} at node {p['node']}" for p in ports)
        + ") are removed; their nodes have displacement/velocity outputs and force inputs for a bearing "
        "FMU returning the perturbation film force about the static equilibrium"
        + (f"; tilting pads ({', '.join(pads)}) stay linear" if pads else "")
        + (
            f"; without the journals the component has {free} more free (zero-stiffness) mode(s), held only "
            "through the bearing ports: it does not run on its own"
            if free
            else ""
        )
        + (
            f"; the train's own {own} rigid-body mode(s) (twist, axial slide) are not deflated here (the "
            "gyroscopically coupled lateral free modes prevent the exact split)"
            if own and lm.meta.get("rigid_body_modes_deflated") is False
            else ""
        )
    )
    return lm


def free_lateral_modes(lm: LinearModel, model, speed: float) -> int:
    """Zero-stiffness modes of the journal-free model that the bearing ports hold.

    The dimension of the null space of the journal-free reduced stiffness minus that of the model
    with its journals (the train's own rigid-body modes -- a free twist, an axial slide -- which no
    journal holds; they are counted by ``rigid_body_modes``/:func:`train_rigid_modes`).
    """
    from bevelrotor.analysis.modal import rigid_body_basis

    red = model.reduced(speed)
    return int(rigid_body_basis(red.M, red.K).shape[1]) - train_rigid_modes(model, speed)


def train_rigid_modes(model, speed: float) -> int:
    """Rigid-body modes of the train *with* its journals (twist, axial slide): not the ports' business."""
    from bevelrotor.analysis.modal import rigid_body_basis

    base = model._model if isinstance(model, WithoutJournals) else model
    red = base.reduced(speed)
    return int(rigid_body_basis(red.M, red.K).shape[1])


def bearing_parameters(model, speed: float) -> list[dict]:
    """Parameters of each journal's bearing component at rotor-1 speed ``speed`` [rad/s].

    Returns
    -------
    list of dict, one per plain journal (the order of :func:`journal_port_names`):
    ``node``, ``name``, ``radius``, ``length``, ``clearance`` [m], ``viscosity`` [Pa s], ``speed``
    [rad/s] (the journal's spin about its rotor's +z axis, signed: negative for a rotor spinning
    about -z), ``x0``, ``y0`` [m] (the static journal centre in the rotor's global lateral axes)
    and the static film force ``Fx0``, ``Fy0`` [N] there (balancing the static load).
    """
    from bevelrotor.analysis.nonlinear_bearings import JournalBearings

    jb = JournalBearings(model, journal_supports(model))
    jb.set_speed(speed)
    out = []
    for j, s in enumerate(jb.supports):
        b = s.bearing
        Q = jb.Q[j]
        p0 = Q @ jb.p0[j]
        f0 = Q @ np.asarray(jb.f0[j])
        sign = float(np.sign(model.spin[model.rotor_of(s.node)]) or 1.0)
        out.append(
            {
                "node": s.node,
                "name": jb.names[j],
                "radius": float(b.radius),
                "length": float(b.length),
                "clearance": float(b.clearance),
                "viscosity": float(b.viscosity),
                "speed": sign * float(jb.w[j]),
                "x0": float(p0[0]),
                "y0": float(p0[1]),
                "Fx0": float(f0[0]),
                "Fy0": float(f0[1]),
                "eccentricity_ratio": float(math.hypot(*p0) / b.clearance),
            }
        )
    return out


def linearised_bearing(model, speed: float, node, name: str | None = None) -> LinearModel:
    """The journal at ``node`` as a linear, stateless component: its eight coefficients.

    Inputs ``x``, ``y`` [m], ``vx``, ``vy`` [m/s] (the journal's perturbation), outputs ``Fx``,
    ``Fy`` [N] = -(K z + C z'): the small-orbit limit of the bearing FMU (the same interface), so
    the ports model closed with these components is the ordinary export.
    """
    s = next((s for s in journal_supports(model) if s.node == node), None)
    if s is None:
        raise BevelRotorError(f"node {node!r}: no plain journal bearing there")
    k2, c2 = s.coefficients(model.rotor_speeds(speed))
    D = -np.hstack([np.asarray(k2, float), np.asarray(c2, float)])
    ins = tuple(
        Port(n, u, f"journal {d} at node {node} (perturbation)")
        for n, u, d in (("x", "m", "x"), ("y", "m", "y"), ("vx", "m/s", "vx"), ("vy", "m/s", "vy"))
    )
    outs = (
        Port("Fx", "N", f"film force on the journal at node {node}, x (linearised)"),
        Port("Fy", "N", f"film force on the journal at node {node}, y (linearised)"),
    )
    return LinearModel(
        name or f"LinearJournal_n{ident(node)}",
        np.zeros((0, 0)),
        np.zeros((0, 4)),
        np.zeros((2, 0)),
        D,
        ins,
        outs,
        description=f"eight-coefficient model of {s.spec.name or s.describe()} at node {node}",
    )


#: lead of the predicted journal outputs, in communication steps (see :func:`with_predicted_outputs`)
LEAD_STEPS = 1.5
PRED = "_pred"


def with_predicted_outputs(lm: LinearModel, step: float, ports: list[dict], lead: float = LEAD_STEPS) -> LinearModel:
    """``lm`` plus, per journal, the outputs ``nN_x_pred``, ``nN_y_pred``, ``nN_vx_pred``, ``nN_vy_pred``:
    the journal state predicted ``lead * step`` ahead by the rotor's own exact map under the force
    it holds.

    Why. In a fixed-step Jacobi master (libcosim) the bearing component, stateless with direct
    feedthrough, answers with the force of the journal state at the start of its step, and the
    rotor holds that force over the following step: the film force acts 1.5 steps late on average
    (half a step of zero-order hold, one step of the feedthrough). A delayed stiff, cross-coupled
    film force changes the whirl's growth rate by O(step) (8 1/s -> 8.8 1/s at 1e-5 s for the
    Jeffcott rotor), i.e. a first-order coupling error. The rotor is linear and its step exact, so
    it can predict where the journal will be at the middle of the interval over which that force
    will act, ``t + 1.5 h``, assuming its present input stays (the error of that assumption is
    O(h^2)): ``y_pred = C_z (e^{A tau} x + Gamma(tau) u)``, ``tau = lead * step``,
    ``Gamma(tau) = int_0^tau e^{A s} ds B``. Connected to the bearings instead of the true outputs,
    the coupling becomes second order (measured: docs/ssp.md). The predicted outputs depend on
    the communication step: they are exact only at the step they were built for (the SSP's).
    """
    from scipy import linalg

    from bevelrotor.export.description import Port as _Port

    if not (math.isfinite(step) and step > 0 and lead >= 0):
        raise BevelRotorError(f"step {step!r}, lead {lead!r}: need a step > 0 [s] and a lead >= 0")
    n, m = lm.nx, lm.nu
    Mx = np.zeros((n + m, n + m))
    Mx[:n, :n], Mx[:n, n:] = lm.A, lm.B
    E = linalg.expm(lead * step * Mx)
    Phi, Gam = E[:n, :n], E[:n, n:]
    rows, ports_new = [], []
    for p in ports:
        for q in JOURNAL_OUTPUTS:
            i = lm.output_index(p[q])
            rows.append(i)
            unit = lm.outputs[i].unit
            ports_new.append(
                _Port(
                    p[q] + PRED,
                    unit,
                    f"{p[q]} predicted {lead:g} x {step:g} s ahead under the held inputs (coupling-delay "
                    "compensation for a Jacobi master at this communication step; connect to the bearing)",
                )
            )
    Cz = lm.C[rows]
    if np.any(lm.D[rows]):
        raise BevelRotorError(f"{lm.name}: journal outputs with direct feedthrough cannot be predicted")
    import dataclasses

    out = dataclasses.replace(
        lm,
        C=np.vstack([lm.C, Cz @ Phi]),
        D=np.vstack([lm.D, Cz @ Gam]),
        outputs=tuple(lm.outputs) + tuple(ports_new),
        meta={**lm.meta, "predicted_step_s": float(step), "predicted_lead_steps": float(lead)},
    )
    out.validate()
    return out

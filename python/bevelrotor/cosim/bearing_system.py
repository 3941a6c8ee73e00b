"""The rotor with nonlinear journal-bearing components: the system of ``export --bearing-ports --ssp``.

Components: ``rotor`` (the ports model of :mod:`bevelrotor.export.bearing_ports`, linear) and one
``bearing_n<node>`` per plain journal (stateless, direct feedthrough: x, y, vx, vy in; Fx, Fy out,
the perturbation film force about the static equilibrium). Connections per journal::

    rotor.n<N>_x  -> bearing_n<N>.x      rotor.n<N>_vx -> bearing_n<N>.vx
    rotor.n<N>_y  -> bearing_n<N>.y      rotor.n<N>_vy -> bearing_n<N>.vy
    bearing_n<N>.Fx -> rotor.n<N>_fx     bearing_n<N>.Fy -> rotor.n<N>_fy

No drive motor and no load: the system runs at the fixed export speed (the film coefficients, the
static journal positions and the gyroscopics are those of that speed), like
``simulate --bearings nonlinear``; its free twist (and rotor 2's axial slide, if any) are exact
integrators that lateral motion does not excite through a linear model at constant speed.

Excitation: an initial perturbation, the rotor released from the static deflection under equal
forces along +y at the journals scaled to ``kick`` [m] at the largest journal displacement
(:func:`kick_state`); it is the rotor FMU's start state. Above the stability threshold the oil
whirl grows from it to its limit cycle, below it the orbit decays.

:func:`simulate` is the project's replica of libcosim's fixed-step Jacobi scheme for this system
(as :func:`bevelrotor.cosim.system.simulate_jacobi` for linear components): per macro step the
rotor steps exactly under the held forces (matrix exponential), each bearing's output is computed
from the inputs it held during the step (the rotor's outputs at the step's start: a direct-
feedthrough component answers one step late in libcosim), then outputs are transferred. The film
is the Python closed form (:class:`~bevelrotor.analysis.nonlinear_bearings.JournalBearings`, which
the bearing FMU reproduces to 1e-12) or, ``film="linear"``, its eight coefficients.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.cosim.system import SystemRun, _check, _zoh
from bevelrotor.export.description import LinearModel

ROTOR = "rotor"


def bearing_instance(node) -> str:
    """SSP instance name of the bearing component at ``node``."""
    from bevelrotor.export.ports import ident

    return f"bearing_n{ident(node)}"


@dataclass
class BearingSystem:
    """Rotor ports model, its journals' parameters, the start state, the original model."""

    rotor: LinearModel
    bearings: list  # bearing_parameters(...) merged with journal_port_names(...)
    model: object  # the RotorTrain (with its journals)
    speed: float  # [rad/s]
    X0: np.ndarray  # physical start state [q_r; v_r] of the reduced coordinates
    kick: float = 0.0
    meta: dict = field(default_factory=dict)
    predicted_step: float | None = None  # the step the rotor's *_pred outputs are built for

    def feed(self, b: dict, q: str) -> str:
        """The rotor output that feeds bearing input q: the predicted one when the rotor has it."""
        return b[q] + "_pred" if self.predicted_step is not None else b[q]

    @property
    def connections(self) -> list[tuple[str, str, str, str]]:
        out = []
        for b in self.bearings:
            inst = bearing_instance(b["node"])
            out += [(ROTOR, self.feed(b, q), inst, q) for q in ("x", "y", "vx", "vy")]
            out += [(inst, "Fx", ROTOR, b["fx"]), (inst, "Fy", ROTOR, b["fy"])]
        return out


def kick_state(model, speed: float, kick: float) -> np.ndarray:
    """Start state [q_r; 0]: the static deflection of the rotor *with* its linear bearings under
    equal +y forces at the journals, scaled so that the largest journal displacement is ``kick``
    [m] (a physically smooth shape; zero velocity)."""
    from bevelrotor.export.bearing_ports import journal_supports

    red = model.reduced(speed)
    T = model.T
    b = np.zeros(model.n)
    for s in journal_supports(model):
        b[model.dof(s.node, "y")] = 1.0
    # least squares: K is singular along a free twist or axial slide, which the lateral push does not load
    q = linalg.lstsq(red.K, T.T @ b)[0]
    z = np.array([T[model.dof(s.node, "y")] @ q for s in journal_supports(model)])
    q *= kick / np.abs(z).max() if kick else 0.0
    return np.r_[q, np.zeros_like(q)]


def build(
    sc, model, speed: float, *, kick: float = 0.0, step: float | None = None, inputs=None, outputs=None
) -> BearingSystem:
    """The system at rotor-1 speed ``speed`` [rad/s] with the start perturbation ``kick`` [m].

    With ``step`` [s] the rotor gets the predicted journal outputs for that communication step
    (:func:`bevelrotor.export.bearing_ports.with_predicted_outputs`) and the bearings are fed
    from them (second-order coupling); without, from the true outputs (first order)."""
    from bevelrotor.export import rigid
    from bevelrotor.export.bearing_ports import (
        WithoutJournals,
        bearing_parameters,
        journal_port_names,
        port_model,
    )

    if not (math.isfinite(kick) and abs(kick) >= 0):
        raise BevelRotorError(f"--kick {kick!r}: must be a finite displacement [m]")
    lm = port_model(sc, model, speed, inputs=inputs, outputs=outputs)
    pars = bearing_parameters(model, speed)
    names = journal_port_names(model)
    bearings = [{**p, **n} for p, n in zip(pars, names)]
    X0 = kick_state(model, speed, kick)
    for b in bearings:
        if abs(kick) >= b["clearance"] - math.hypot(b["x0"], b["y0"]):
            raise BevelRotorError(
                f"--kick {kick:g}: moves {b['name']} (node {b['node']}) outside its clearance "
                f"({b['clearance']:g} m, static e/c {b['eccentricity_ratio']:.3g})"
            )
    lm.x0 = np.asarray(rigid.from_physical(lm, WithoutJournals(model), speed, X0), float)
    if step is not None:
        from bevelrotor.export.bearing_ports import with_predicted_outputs

        lm = with_predicted_outputs(lm, step, names)
    return BearingSystem(lm, bearings, model, float(speed), X0, float(kick), predicted_step=step)


class _Film:
    """The journals' perturbation forces for the stacked rotor outputs (x, y, vx, vy per journal)."""

    def __init__(self, sys_: BearingSystem, film: str):
        from bevelrotor.analysis.nonlinear_bearings import JournalBearings
        from bevelrotor.export.bearing_ports import journal_supports

        self.jb = JournalBearings(sys_.model, journal_supports(sys_.model))
        self.jb.set_speed(sys_.speed)
        self.film = film
        nb = len(sys_.bearings)
        if film == "linear":
            rs = sys_.model.rotor_speeds(sys_.speed)
            self.KC = [np.hstack(s.coefficients(rs)) for s in self.jb.supports]
        elif film != "python":
            raise BevelRotorError(f"film {film!r}: python or linear")
        self.nb = nb

    def __call__(self, u4: np.ndarray, t: float) -> np.ndarray:
        """u4 (nb, 4) = x, y, vx, vy per journal -> (nb, 2) Fx, Fy."""
        if self.film == "linear":
            return np.array([-(kc @ u) for kc, u in zip(self.KC, u4)])
        zw = np.r_[u4[:, :2].reshape(-1), u4[:, 2:].reshape(-1)]
        F, _ = self.jb.evaluate_stacked(zw, t)
        return F.reshape(self.nb, 2)


def simulate(sys_: BearingSystem, step: float, stop: float, *, film: str = "python", record=None) -> SystemRun:
    """libcosim's Jacobi scheme on ``sys_`` (module docstring), Python film; start time 0.

    Returns a :class:`~bevelrotor.cosim.system.SystemRun` with every rotor output (``rotor``) and
    each bearing's ``Fx``, ``Fy``, ``eccentricity_ratio`` (``bearing_n<node>``) at t_0 .. t_N.
    """
    nsteps = _check(step, stop, 0.0)
    lm = sys_.rotor
    if sys_.predicted_step is not None and abs(step - sys_.predicted_step) > 1e-12 * step:
        raise BevelRotorError(
            f"step {step:g} s: the rotor's predicted outputs are built for {sys_.predicted_step:g} s (rebuild the system)"
        )
    Phi, Gam, _ = _zoh(lm, step)
    C, D = lm.C, lm.D
    fil = _Film(sys_, film)
    nb = len(sys_.bearings)
    yi = np.array([[lm.output_index(sys_.feed(b, q)) for q in ("x", "y", "vx", "vy")] for b in sys_.bearings])
    ui = np.array([[lm.input_index(b["fx"]), lm.input_index(b["fy"])] for b in sys_.bearings])
    u = np.zeros(lm.nu)
    x = lm.x0.copy()
    # initialisation as libcosim's: N = nb + 1 rounds (one per component) in initialisation mode
    # and one after it, each round computing every output from the inputs of the previous round
    # and then transferring all of them (Jacobi); with the predicted outputs' feedthrough the
    # count matters (at 1e-8), so it is mirrored exactly
    held = np.zeros((nb, 4))
    for _ in range(nb + 2):
        y = C @ x + D @ u
        Fb = fil(held, 0.0)
        held = y[yi]
        u[ui] = Fb
    Y = np.empty((nsteps + 1, lm.ny))
    FB = np.empty((nsteps + 1, nb, 2))
    E = np.empty((nsteps + 1, nb))
    Y[0], FB[0] = y, Fb
    E[0] = np.hypot(fil.jb.last[:, 0], fil.jb.last[:, 1]) / np.array(fil.jb.c) if film == "python" else 0.0
    for k in range(nsteps):
        t1 = (k + 1) * step
        x = Phi @ x + Gam @ u
        Fb = fil(held, t1)  # the bearings' outputs after their step: from the inputs they held
        y = C @ x + D @ u
        Y[k + 1], FB[k + 1] = y, Fb
        if film == "python":
            E[k + 1] = np.hypot(fil.jb.last[:, 0], fil.jb.last[:, 1]) / np.array(fil.jb.c)
        held = y[yi]
        u[ui] = Fb
    outs = {ROTOR: {p.name: Y[:, i] for i, p in enumerate(lm.outputs)}}
    for j, b in enumerate(sys_.bearings):
        outs[bearing_instance(b["node"])] = {"Fx": FB[:, j, 0], "Fy": FB[:, j, 1], "eccentricity_ratio": E[:, j]}
    return SystemRun(step * np.arange(nsteps + 1), outs, f"jacobi-replica ({film} film)")


def newmark_reference(sys_: BearingSystem, step: float, stop: float, nodes=None) -> dict:
    """The Python nonlinear Newmark integration (:func:`bevelrotor.analysis.nonlinear_bearings.run`)
    of the same rotor from the same start state, no external load: {``t``, outputs by the rotor's
    port names (``n<node>_x`` ...), ``ecc`` (n_t, nb)}."""
    from bevelrotor.analysis import nonlinear_bearings as nb
    from bevelrotor.analysis import runup as ru
    from bevelrotor.export.ports import ident

    nodes = list(nodes or [b["node"] for b in sys_.bearings])
    prof = ru.SpeedProfile.constant(sys_.speed, stop)
    r = nb.run(sys_.model, prof, [], nodes, step=step, x0=sys_.X0)
    out = {f"n{ident(nd)}_{d}": r["Y"][:, i] for i, (nd, d) in enumerate(r["keys"])}
    return {"t": r["time"], "outputs": out, "ecc": r["ecc"]}


def orbit_radius(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Distance of the journal from its static equilibrium [m] per sample."""
    return np.hypot(x, y)


def linear_spec(sys_: BearingSystem, step: float, stop: float, *, predicted: bool = True):
    """The system with the eight-coefficient bearings as a :class:`~bevelrotor.export.ssp.SystemSpec`
    (all components linear): its closed loop is the ordinary export, its Jacobi growth rate
    (:func:`bevelrotor.cosim.coupling.coupling_growth`) the stability of the coupling at ``step``."""
    from bevelrotor.export.bearing_ports import linearised_bearing
    from bevelrotor.export.ssp import Connection, SystemSpec

    comps = {ROTOR: sys_.rotor}
    for b in sys_.bearings:
        inst = bearing_instance(b["node"])
        comps[inst] = linearised_bearing(sys_.model, sys_.speed, b["node"], name=f"LinearJournal_{inst}")
    conns = [Connection(*c) for c in sys_.connections]
    if not predicted:  # the true journal outputs: the continuous closed loop is the physics
        conns = [Connection(a, ao.removesuffix("_pred"), b, bi) for a, ao, b, bi in sys_.connections]
    return SystemSpec(f"{sys_.rotor.name}_bearings", comps, conns, {}, start=0.0, stop=stop, step=step)


def coupling_report(sys_: BearingSystem, step: float) -> dict:
    """Growth rates [1/s]: the physical one (largest real part of the rotor on its eight-coefficient
    bearings, the ordinary export's closed loop) and the Jacobi co-simulation's at ``step``
    (linearised bearings): the coupling adds their difference; a large one is an unstable step."""
    from bevelrotor.cosim.coupling import coupling_growth
    from bevelrotor.cosim.system import closed_loop

    spec = linear_spec(sys_, step, 100 * step)
    lam = np.linalg.eigvals(closed_loop(linear_spec(sys_, step, 100 * step, predicted=False))[0])
    return {"physical_growth_1_s": float(lam.real.max()), "cosim_growth_1_s": float(coupling_growth(spec, step))}

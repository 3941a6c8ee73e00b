"""The thrust bearing an SSP drivetrain gets by default when a rotor would slide axially.

A rotor with no axial support whose axial motion the bevel mesh ties to the twist has a free
axial slide (a rigid-body mode, :func:`bevelrotor.analysis.modal.rigid_body_modes`). In a drive
system (motor + load on the torque ports) nothing holds it and the co-simulation drifts (issue 16:
the paper's rotor 2 slides 38 cm in 2 s and the speed ratio decays from 3). A real machine has a
thrust bearing on that rotor, so ``bevelrotor export --ssp`` adds one when, and only when, the
rotor's unheld rigid-body modes are all axial slides (a lateral mechanism is still refused), and
says so in one line. ``--axial-support NODE:K`` chooses it, ``--axial-support none`` refuses
instead (:func:`bevelrotor.export.ssp_checks.check_rigid_modes`). The standalone ``--fmu`` export
adds nothing (it states its rigid-body modes).

Rule (where)
    For each axial slide: the rotor held is the one carrying the SSP's load flange (the last
    torque input, :func:`bevelrotor.export.ports.resolve`) when it is among the sliding rotors,
    else the last sliding rotor; the node is that rotor's bearing node (a node with a support
    acting laterally: a journal, tilting-pad or linear bearing, a lateral spring or rigid support)
    nearest the load flange along the rotor axis, or, with the load flange on another rotor,
    nearest the rotor's far end from its gear (its last node). A thrust collar sits next to a
    journal bearing, where the housing takes the axial load; at the load end it carries the
    load's thrust without loading the mesh. The paper train: rotor 2, node 8 (bearing 4, the
    load flange).

Stiffness (how stiff)
    :data:`DEFAULT_STIFFNESS` = 1e9 N/m, an axial spring with no damping (``kind = "spring",
    direction = "z", k = 1e9, c = 0``). Justification: a hydrodynamic tilting-pad thrust bearing
    for a 100 mm shaft carrying a few tens of kN runs at film thicknesses of tens of micrometres,
    which gives film stiffnesses of 1e8 .. 1e10 N/m; 1e9 N/m is also of the order of the shaft's
    own axial stiffness (paper rotor 2: E A / L = 206e9 x 7.85e-3 / 1.23 = 1.3e9 N/m), so the
    axial support neither puts a soft axial mode into the drivetrain's band nor a mode far above
    the rest of the model. No damping is added: the film damping of a thrust bearing is not given
    by the paper, and the axial mode keeps the damping the mesh couples into it from the journal
    bearings (every eigenvalue of the oil-film paper train with it has Re < 0; tested).
"""

from __future__ import annotations

from dataclasses import dataclass

from bevelrotor.scenario.schema import BEARING_KINDS

#: default axial stiffness of the thrust bearing [N/m] (module docstring)
DEFAULT_STIFFNESS = 1.0e9
#: name of the support the SSP export adds by default
DEFAULT_NAME = "thrust bearing (export --ssp default)"


@dataclass(frozen=True)
class ThrustBearing:
    """One thrust bearing the SSP export adds: ``text`` is its ``--axial-support`` value."""

    rotor: str
    node: object
    k: float

    @property
    def text(self) -> str:
        return f"{self.node}:{self.k:g}"

    def line(self) -> str:
        """The one line ``export`` prints."""
        return (
            f"{self.rotor} slides axially: the SSP holds it with a thrust bearing at node {self.node}, "
            f"k = {self.k:g} N/m (axial spring, no damping); --axial-support NODE:K to choose, "
            "--axial-support none to refuse instead"
        )


def _lateral_nodes(model, rotor) -> list:
    """Nodes of ``rotor`` with a support acting laterally (a bearing), in node order."""
    nodes = set()
    for s in model.train.supports:
        if s.node not in rotor.nodes:
            continue
        p = s.params
        if (
            s.kind in BEARING_KINDS
            or s.kind == "rigid"
            and {"x", "y"} & set(p.get("directions", ()))
            or s.kind == "spring"
            and p.get("direction") in ("x", "y")
        ):
            nodes.add(s.node)
    return [n for n in rotor.nodes if n in nodes]


def choose(model, speed: float, load_node=None) -> list[ThrustBearing] | None:
    """The thrust bearings that hold every axial slide of ``model`` at ``speed`` [rad/s].

    Returns None when some unheld rigid-body mode is not an axial slide (a lateral mechanism: no
    thrust bearing helps; the SSP refuses it), an empty list when nothing slides.
    """
    from bevelrotor.analysis.modal import rigid_body_modes

    mechs = [m for m in rigid_body_modes(model, speed)["mechanisms"] if m["kind"] != "twist"]
    if any(m["kind"] != "axial" for m in mechs):
        return None
    names = [r.name for r in model.train.rotors]
    load_rotor = None if load_node is None else names[model.rotor_of(load_node)]
    out = []
    for m in mechs:
        rname: str = load_rotor if load_rotor is not None and load_rotor in m["rotors"] else m["rotors"][-1]
        rotor = model.train.rotors[names.index(rname)]
        pos = dict(zip(rotor.nodes, rotor.positions))
        ref = pos[load_node] if load_rotor == rname else pos[rotor.nodes[-1]]
        cands = _lateral_nodes(model, rotor) or list(rotor.nodes)
        node = min(cands, key=lambda n: (abs(pos[n] - ref), -rotor.nodes.index(n)))
        out.append(ThrustBearing(rname, node, DEFAULT_STIFFNESS))
    return out


def load_node(sc, model, speed: float, inputs=None):
    """The node of the SSP's load flange: the last torque input of the export (None: none)."""
    from bevelrotor.export.ports import resolve

    ins, _ = resolve(sc, model, speed, inputs=inputs)
    tq = [n for n, d in ins if d == "theta"]
    return tq[-1] if len(tq) >= 2 else None

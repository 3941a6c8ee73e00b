"""Parsing a raw scenario dict into the :mod:`bevelrotor.model.spec` dataclasses: :class:`Scenario`."""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from bevelrotor.model import kinematics
from bevelrotor.model.spec import Disk, Material, Mesh, Rotor, Segment, Train
from bevelrotor.scenario.dump import dumps_toml
from bevelrotor.scenario.nodes import _Nodes
from bevelrotor.scenario.operating import _parse_operating
from bevelrotor.scenario.schema import (
    BEARING_KINDS,
    DEFAULT_CRITICAL_COUNT,
    DEG,
    MAGNITUDES,
    MAX_DOF,
    RPM,
    _array,
    _Ctx,
    _fmt_path,
    _label,
    _labels_text,
    _magnitude,
    _number,
    _show,
    _Table,
    dof_budget_text,
)
from bevelrotor.scenario.supports import _check_support_conflicts, _parse_support, linear_coefficients  # noqa: F401 (re-exported)

#: relative mismatch between the tooth-count ratio and the base-radius ratio that is an error
TEETH_RATIO_TOL = 1e-3

# ---------------------------------------------------------------------------------------------
# The result
# ---------------------------------------------------------------------------------------------


@dataclass
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    path : Path or None
        The scenario file (resolved), None for :func:`parse_scenario`.
    name, description : str
    train : bevelrotor.model.spec.Train
        SI units, angles in rad. Segments are in axial order. Support ``params`` per kind:
        rigid ``{"directions": [...]}`` (in :data:`bevelrotor.model.spec.DIRECTIONS` order);
        linear ``{"k": 2x2, "c": 2x2, "table": None}`` or, with a speed table,
        ``{"k": None, "c": None, "table": [(speed [rad/s of the rotor carrying the node], k 2x2,
        c 2x2), ...]}`` in increasing speed (use :func:`linear_coefficients`);
        spring ``{"direction", "k", "c"}``; journal ``{"diameter", "length", "clearance_ratio",
        "clearance_key", "viscosity", "load"}`` (clearance_ratio = c/R from whichever of
        radial_clearance, relative_clearance, clearance_ratio the file gave, named by
        clearance_key; load [N] or None = from the statics); tilting_pad as journal plus
        ``{"pads", "pad_arc" [rad], "pivot_offset", "preload", "load_on_pad", "condensation"}``.
    excitations : dict
        Only the entries present: ``"unbalance": {"node", "mass_eccentricity" [kg m],
        "phase" [rad]}``, ``"torque": {"node", "amplitude" [N m], "order" (int >= 1),
        "phase" [rad]}``.
    analysis : dict
        ``{"speed": rad/s of rotor 1 or None, "speed_range": (lo, hi) rad/s or None,
        "critical_count": int, "outputs": [node labels]}``.
    export : dict
        ``{"inputs": [port text] or None, "outputs": [port text] or None, "max_frequency":
        Hz or None}`` from the ``[export]`` table (ports resolved by :mod:`bevelrotor.export.ports`).
    raw : dict
        The merged TOML dict after ``extends`` and overrides (``extends`` removed), suitable for
        :func:`dumps_toml`.
    files : list of Path
        Every file read, the scenario file first, then its ``extends`` chain.
    """

    path: Path | None
    name: str
    description: str
    train: Train
    excitations: dict
    analysis: dict
    raw: dict
    export: dict = field(default_factory=dict)
    files: list = field(default_factory=list)

    def to_toml(self) -> str:
        """The merged scenario (after overrides) as TOML text; loads back to the same scenario."""
        return dumps_toml(self.raw)


# ---------------------------------------------------------------------------------------------
# Parsing a raw dict
# ---------------------------------------------------------------------------------------------


def _parse_material(ctx, name, value, path) -> Material:
    t = _Table(ctx, value, path, "material")
    E = t.num("E", gt=0)
    G = t.num("G", gt=0)
    rho = t.num("density", gt=0)
    nu = E / (2.0 * G) - 1.0
    if not -1.0 < nu < 0.5:
        raise ctx.error(path, f"Poisson ratio E/(2G) - 1 = {nu:.4g} is outside (-1, 0.5): check E and G")
    return Material(name=name, E=E, G=G, density=rho)


def _parse_rotor_nodes(ctx, value, path, index, nodes: _Nodes):
    """First pass: the rotor's name and node labels (so later references see every node)."""
    t = _Table(ctx, value, path, "rotor")
    name = t.str("name", nonempty=True)
    if name in nodes.rotor_names:
        first = nodes.rotor_names.index(name)
        raise ctx.error(t.p("name"), f"rotor name {json.dumps(name)} is already used by rotors[{first}]")
    nodes.rotor_names.append(name)

    labels = t.array("nodes")
    if not labels:
        raise ctx.error(t.p("nodes"), "a rotor needs at least one node")
    for i, lab in enumerate(labels):
        _label(ctx, lab, t.p("nodes") + (i,))
        if lab in nodes.where:
            r, j = nodes.where[lab]
            other = "this rotor" if r == index else f"rotor {json.dumps(nodes.rotor_names[r])}"
            first = ("rotors", r, "nodes", j)
            src = ctx.where(first)
            at = _fmt_path(first) + ("" if src == ctx.where(t.p("nodes") + (i,)) else f" in {src}")
            raise ctx.error(
                t.p("nodes") + (i,),
                f"node {_show(lab)} is already used by {other} at {at} (labels are unique over the whole train)",
            )
        nodes.where[lab] = (index, i)


def _parse_rotor(ctx, value, path, index, nodes: _Nodes, materials: dict) -> Rotor:
    """Second pass: positions, segments, disks (names and nodes already checked)."""
    t = _Table(ctx, value, path, "rotor")
    name = value["name"]
    labels = value["nodes"]

    positions_raw = t.array("positions")
    if len(positions_raw) != len(labels):
        raise ctx.error(
            t.p("positions"),
            f"has {len(positions_raw)} entries but nodes has {len(labels)} (one position per node)",
        )
    positions = []
    for i, z in enumerate(positions_raw):
        x = _number(ctx, z, t.p("positions") + (i,))
        if abs(x) > MAGNITUDES["position"][1]:
            raise ctx.error(
                t.p("positions") + (i,), f"{x!r} m is outside the plausible range +-{MAGNITUDES['position'][1]:g} m"
            )
        if positions and not x > positions[-1]:
            raise ctx.error(
                t.p("positions") + (i,),
                f"positions must be strictly increasing ({x!r} after {positions[-1]!r})",
            )
        if positions and x - positions[-1] < MAGNITUDES["position"][0]:
            raise ctx.error(
                t.p("positions") + (i,),
                f"{x - positions[-1]!r} m after the previous node: shorter than {MAGNITUDES['position'][0]:g} m",
            )
        positions.append(x)

    # Segments: each consecutive pair exactly once, in axial order.
    pair_index = {(labels[i], labels[i + 1]): i for i in range(len(labels) - 1)}
    by_pair: dict = {}
    seg_list = t.array("segments", [])
    for j, sv in enumerate(seg_list):
        sp = t.p("segments") + (j,)
        s = _Table(ctx, sv, sp, "segment")
        ends = []
        for key in ("start", "stop"):
            lab = _label(ctx, s.raw(key), s.p(key))
            if lab not in nodes.where or nodes.where[lab][0] != index:
                raise ctx.error(
                    s.p(key),
                    f"node {_show(lab)} is not on rotor {json.dumps(name)} (its nodes: {_labels_text(labels)})",
                )
            ends.append(lab)
        start, stop = ends
        if (start, stop) not in pair_index:
            if (stop, start) in pair_index:
                reason = (
                    f"start {_show(start)} and stop {_show(stop)} are reversed (start must come first on the rotor)"
                )
            else:
                reason = f"nodes {_show(start)} and {_show(stop)} are not consecutive on rotor {json.dumps(name)}"
            raise ctx.error(sp, reason)
        if (start, stop) in by_pair:
            raise ctx.error(
                sp, f"segment {_show(start)}-{_show(stop)} is already given by segments[{by_pair[(start, stop)][0]}]"
            )
        od = s.num("outer_diameter", gt=0)
        idia = s.num("inner_diameter", 0.0, ge=0)
        if not idia < od:
            raise ctx.error(s.p("inner_diameter"), f"must be < outer_diameter {od!r} (got {idia!r})")
        if od - idia < 1e-6 * od:
            raise ctx.error(s.p("inner_diameter"), f"wall thinner than 1e-6 of outer_diameter (got {idia!r} in {od!r})")
        mat = s.str("material")
        if mat not in materials:
            defined = ", ".join(json.dumps(m) for m in materials) or "none"
            raise ctx.error(s.p("material"), f"unknown material {json.dumps(mat)}; defined: {defined}")
        seg = Segment(
            start=start,
            stop=stop,
            outer_diameter=od,
            inner_diameter=idia,
            material=mat,
            elements=s.int("elements", 1, ge=1),
            shear=s.bool("shear", True),
        )
        by_pair[(start, stop)] = (j, seg)
    for (a, b), _i in pair_index.items():
        if (a, b) not in by_pair:
            raise ctx.error(t.p("segments"), f"no segment between nodes {_show(a)} and {_show(b)}")
    segments = [by_pair[p][1] for p in sorted(by_pair, key=pair_index.__getitem__)]

    disks = []
    disk_at: dict = {}
    for j, dv in enumerate(t.array("disks", [])):
        dp = t.p("disks") + (j,)
        d = _Table(ctx, dv, dp, "disk")
        lab = _label(ctx, d.raw("node"), d.p("node"))
        if lab not in nodes.where or nodes.where[lab][0] != index:
            exists = "exists on another rotor" if lab in nodes.where else "does not exist"
            raise ctx.error(
                d.p("node"),
                f"node {_show(lab)} {exists}; the disks of rotor {json.dumps(name)} must be on its nodes: {_labels_text(labels)}",
            )
        if lab in disk_at:
            raise ctx.error(d.p("node"), f"node {_show(lab)} already has a disk (disks[{disk_at[lab]}])")
        disk_at[lab] = j
        disks.append(
            Disk(
                node=lab,
                mass=d.num("mass", ge=0),
                Jd=d.num("Jd", ge=0),
                Jp=d.num("Jp", ge=0),
                name=d.str("name", ""),
            )
        )
    axis = y_axis = None
    if t.has("axis"):
        axis = _direction(ctx, t.raw("axis"), t.p("axis"))
        if abs(axis[1]) > 1e-9 * math.hypot(*axis):
            raise ctx.error(
                t.p("axis"),
                f"must be horizontal, perpendicular to gravity along the global -Y "
                f"(got {_show(t.raw('axis'))}): inclined and vertical rotors are not modelled",
            )
    if t.has("y_axis"):
        if axis is None:
            raise ctx.error(t.p("y_axis"), "needs axis (the global direction of the rotor's +z)")
        y_axis = _direction(ctx, t.raw("y_axis"), t.p("y_axis"))
        dot = sum(a * b for a, b in zip(axis, y_axis)) / (math.hypot(*axis) * math.hypot(*y_axis))
        if abs(dot) > 1e-9:
            raise ctx.error(
                t.p("y_axis"), f"must be perpendicular to axis {_show(t.raw('axis'))} (got {_show(t.raw('y_axis'))})"
            )
    return Rotor(
        name=name, nodes=list(labels), positions=positions, segments=segments, disks=disks, axis=axis, y_axis=y_axis
    )


def _direction(ctx, v, path) -> tuple:
    """A global direction [X, Y, Z] (Y up): three numbers, not all zero."""
    v = _array(ctx, v, path)
    if len(v) != 3:
        raise ctx.error(path, f"must be [X, Y, Z], three numbers (got {len(v)} values)")
    x = tuple(_number(ctx, c, tuple(path) + (i,)) for i, c in enumerate(v))
    if not any(x):
        raise ctx.error(path, "must not be [0, 0, 0]")
    return x


def _parse_mesh(ctx, value, path, nodes: _Nodes, driven: dict) -> Mesh:
    t = _Table(ctx, value, path, "mesh")
    g1 = nodes.ref(t.raw("gear1"), t.p("gear1"))
    g2 = nodes.ref(t.raw("gear2"), t.p("gear2"))
    r1, r2 = nodes.rotor_of(g1), nodes.rotor_of(g2)
    if r1 == r2:
        raise ctx.error(
            t.p("gear2"),
            f"gear1 {_show(g1)} and gear2 {_show(g2)} are on the same rotor {json.dumps(nodes.rotor_names[r1])}; a mesh joins two rotors",
        )
    if g2 in driven:
        raise ctx.error(
            t.p("gear2"),
            f"node {_show(g2)} is already the driven gear2 of meshes[{driven[g2]}] (its theta can be eliminated only once)",
        )
    driven[g2] = path[-1]
    kind = t.choice("kind", kinematics.MESH_KINDS, None)
    c1 = t.num("cone_angle1_deg", 0.0, ge=0, le=90)
    c2 = t.num("cone_angle2_deg", 0.0, ge=0, le=90)
    if (c1 == 0.0) != (c2 == 0.0):
        raise ctx.error(
            t.p("cone_angle2_deg" if c1 else "cone_angle1_deg"),
            f"cone angles must both be 0 (parallel axes) or both > 0 (bevel) (got {c1!r} and {c2!r})",
        )
    if kind in kinematics.PARALLEL_KINDS and c1 > 0:
        raise ctx.error(
            t.p("cone_angle1_deg"), f"a parallel-axis ({kind}) pair has no pitch cones: must be 0 (got {c1!r})"
        )
    if kind == "bevel" and c1 == 0:
        raise ctx.error(t.p("cone_angle1_deg"), "a bevel pair needs its pitch cone angles delta1, delta2 > 0")
    bevel = kind == "bevel" or (kind is None and c1 > 0)
    what = "bevel" if bevel else (kind or "external")

    # pressure angle: the paper's alpha for bevel pairs; transverse or normal for helical ones
    given = [
        k for k in ("pressure_angle_deg", "normal_pressure_angle_deg", "transverse_pressure_angle_deg") if t.has(k)
    ]
    if not given:
        raise ctx.error(t.p("pressure_angle_deg"), "missing required key (the pressure angle)")
    if len(given) > 1:
        raise ctx.error(t.p(given[1]), f"give only one pressure angle (also {given[0]} given)")
    pkey = given[0]
    if bevel and pkey != "pressure_angle_deg":
        raise ctx.error(t.p(pkey), "a bevel pair uses the paper's pressure angle alpha: give pressure_angle_deg")
    if bevel:
        if t.has("helix_angle_deg"):
            raise ctx.error(t.p("helix_angle_deg"), "a bevel pair has a mid-spiral angle: give spiral_angle_deg")
        beta = t.num("spiral_angle_deg", 0.0, ge=0, lt=90)
    else:
        if t.has("spiral_angle_deg") and t.num("spiral_angle_deg", ge=0, lt=90) != 0.0:
            raise ctx.error(
                t.p("spiral_angle_deg"),
                f"a parallel-axis ({what}) pair has a helix angle: give helix_angle_deg "
                "(and normal_ or transverse_pressure_angle_deg)",
            )
        beta = t.num("helix_angle_deg", 0.0, ge=0, lt=90)
        if beta > 0 and pkey == "pressure_angle_deg":
            raise ctx.error(
                t.p(pkey),
                f"ambiguous for a helical pair (helix_angle_deg = {beta:g}): give "
                "normal_pressure_angle_deg or transverse_pressure_angle_deg",
            )
    alpha = t.num(pkey, gt=0, lt=90)
    rb1, rb2 = t.num("base_radius1", gt=0), t.num("base_radius2", gt=0)
    if kind == "internal" and not rb2 > rb1:
        raise ctx.error(
            t.p("base_radius2"),
            f"gear2 of an internal pair is the ring gear: must be > base_radius1 {rb1!r} (got {rb2!r})",
        )
    teeth = [t.int(k, None, ge=1) for k in ("teeth1", "teeth2")]
    if (teeth[0] is None) != (teeth[1] is None):
        missing = "teeth2" if teeth[1] is None else "teeth1"
        raise ctx.error(t.p(missing), "missing: give both tooth counts or neither")
    if teeth[0] is not None:
        mismatch = (rb1 / rb2) / (teeth[0] / teeth[1]) - 1.0
        if abs(mismatch) > TEETH_RATIO_TOL:
            raise ctx.error(
                t.p("teeth2"),
                f"tooth ratio {teeth[0]}/{teeth[1]} = {teeth[0] / teeth[1]:.6g} and base-radius ratio "
                f"{rb1:g}/{rb2:g} = {rb1 / rb2:.6g} differ by {abs(mismatch):.2g} (more than {TEETH_RATIO_TOL:g}): "
                f"for these teeth base_radius2 = {rb1 * teeth[1] / teeth[0]:.6g}",
            )
    from bevelrotor.scenario.mesh_teeth import parse_mesh_teeth

    geometry, periodic, stiffness = parse_mesh_teeth(
        ctx, t, what, alpha * DEG, beta * DEG, c1 * DEG, c2 * DEG, teeth, pkey == "normal_pressure_angle_deg"
    )
    if t.has("damping") and stiffness is None:
        raise ctx.error(t.p("damping"), "only allowed together with stiffness (the rigid mesh has no damping)")
    return Mesh(
        gear1=g1,
        gear2=g2,
        pressure_angle=alpha * DEG,
        spiral_angle=beta * DEG,
        hand=t.choice("hand", ("left", "right"), "left"),
        cone_angle1=c1 * DEG,
        cone_angle2=c2 * DEG,
        base_radius1=rb1,
        base_radius2=rb2,
        stiffness=stiffness,
        damping=t.num("damping", 0.0, ge=0),
        name=t.str("name", ""),
        kind=kind,
        teeth1=teeth[0],
        teeth2=teeth[1],
        pressure_plane="normal" if pkey == "normal_pressure_angle_deg" else "transverse",
        gear_geometry=geometry,
        periodic=periodic,
    )


def _parse_excitations(ctx, value, nodes: _Nodes, rotors, fixed) -> dict:
    t = _Table(ctx, value, ("excitations",), "excitations")
    out = {}
    if t.has("unbalance"):
        u = _Table(ctx, t.raw("unbalance"), t.p("unbalance"), "unbalance")
        node = nodes.ref(u.raw("node"), u.p("node"))
        if u.has("eccentricity") and u.has("mass_eccentricity"):
            raise ctx.error(u.p("mass_eccentricity"), "give either eccentricity or mass_eccentricity, not both")
        if u.has("mass_eccentricity"):
            me = u.num("mass_eccentricity", ge=0)
        elif u.has("eccentricity"):
            e = u.num("eccentricity", ge=0)
            disk = next((d for r in rotors for d in r.disks if d.node == node), None)
            if disk is None:
                raise ctx.error(
                    u.p("eccentricity"),
                    f"node {_show(node)} has no disk: give mass_eccentricity [kg m] instead",
                )
            if disk.mass == 0.0:
                raise ctx.error(
                    u.p("eccentricity"),
                    f"the disk at node {_show(node)} is massless: give mass_eccentricity [kg m] instead",
                )
            me = disk.mass * e
        else:
            raise ctx.error(
                u.p("eccentricity"), "missing: give eccentricity [m] (with the disk mass) or mass_eccentricity [kg m]"
            )
        if (node, "x") in fixed and (node, "y") in fixed:
            raise ctx.error(
                u.p("node"), f"x and y of node {_show(node)} are fixed rigidly: the unbalance would have no effect"
            )
        out["unbalance"] = {"node": node, "mass_eccentricity": me, "phase": u.num("phase_deg", 0.0) * DEG}
    if t.has("torque"):
        q = _Table(ctx, t.raw("torque"), t.p("torque"), "torque")
        node = nodes.ref(q.raw("node"), q.p("node"))
        if (node, "theta") in fixed:
            raise ctx.error(
                q.p("node"), f"theta of node {_show(node)} is fixed rigidly: the torque would have no effect"
            )
        out["torque"] = {
            "node": node,
            "amplitude": q.num("amplitude"),
            "order": q.int("order", 1, ge=1),
            "phase": q.num("phase_deg", 0.0) * DEG,
        }
    return out


def _parse_analysis(ctx, value, nodes: _Nodes, supports) -> dict:
    t = _Table(ctx, value, ("analysis",), "analysis")
    speed = t.num("speed_rpm", None, gt=0)
    rng = None
    if t.has("speed_range_rpm"):
        pr = t.array("speed_range_rpm")
        if len(pr) != 2:
            raise ctx.error(t.p("speed_range_rpm"), f"must be [low, high] (got {len(pr)} values)")
        lo = _number(ctx, pr[0], t.p("speed_range_rpm") + (0,), ge=0)
        hi = _number(ctx, pr[1], t.p("speed_range_rpm") + (1,), gt=0)
        _magnitude(ctx, lo, t.p("speed_range_rpm") + (0,), "speed_rpm")
        _magnitude(ctx, hi, t.p("speed_range_rpm") + (1,), "speed_rpm")
        if not hi > lo:
            raise ctx.error(t.p("speed_range_rpm"), f"high must be > low (got [{lo!r}, {hi!r}])")
        rng = (lo * RPM, hi * RPM)
    if t.has("outputs"):
        outs = []
        for i, v in enumerate(t.array("outputs")):
            lab = nodes.ref(v, t.p("outputs") + (i,))
            if lab in outs:
                raise ctx.error(t.p("outputs") + (i,), f"node {_show(lab)} is listed twice")
            outs.append(lab)
    else:
        outs = []
        for s in supports:
            if s.kind in BEARING_KINDS and s.node not in outs:
                outs.append(s.node)
    return {
        "speed": None if speed is None else speed * RPM,
        "speed_range": rng,
        "critical_count": t.int("critical_count", DEFAULT_CRITICAL_COUNT, ge=1),
        "outputs": outs,
    }


def _parse_export(ctx, value) -> dict:
    t = _Table(ctx, value, ("export",), "export")
    out = {"inputs": None, "outputs": None, "max_frequency": t.num("max_frequency_hz", None, gt=0)}
    for key in ("inputs", "outputs"):
        if t.has(key):
            items = t.array(key)
            for i, v in enumerate(items):
                if not isinstance(v, str) or ":" not in v and v not in ("reactions", "mesh_forces"):
                    raise ctx.error(t.p(key) + (i,), f"{_show(v)}: a port is a string QUANTITY:TARGET, e.g. 'torque:4'")
            out[key] = list(items)
    return out


def _parse(raw, source, origins=None, path=None, files=()) -> Scenario:
    ctx = _Ctx(source, origins)
    top = _Table(ctx, raw, (), "scenario")
    if top.has("extends"):
        raise ctx.error(("extends",), "only allowed in a scenario file read by load_scenario")
    default_name = Path(path).stem if path is not None else "scenario"
    name = top.str("name", default_name, nonempty=True)
    description = top.str("description", "")
    gravity = top.num("gravity", 9.81, ge=0)

    materials = {}
    mats = top.raw("materials", {})
    if not isinstance(mats, dict):
        raise ctx.error(("materials",), f"must be a table of named materials (got {_show(mats)})")
    for mname, mv in mats.items():
        materials[mname] = _parse_material(ctx, mname, mv, ("materials", mname))

    nodes = _Nodes(ctx)
    rotor_list = top.array("rotors")
    if not rotor_list:
        raise ctx.error(("rotors",), "a train needs at least one rotor")
    for i, rv in enumerate(rotor_list):
        _parse_rotor_nodes(ctx, rv, ("rotors", i), i, nodes)
    rotors = [_parse_rotor(ctx, rv, ("rotors", i), i, nodes, materials) for i, rv in enumerate(rotor_list)]

    n_dof = 6 * sum(len(r.nodes) + sum(g.elements - 1 for g in r.segments) for r in rotors)
    if n_dof > MAX_DOF:
        worst = max(
            ((i, j, g.elements) for i, r in enumerate(rotors) for j, g in enumerate(r.segments)),
            key=lambda t: t[2],
            default=None,
        )
        if worst is not None and worst[2] > 1:
            ri, _, el = worst
            sj = next(
                j
                for j, sv in enumerate(rotor_list[ri].get("segments", []))
                if isinstance(sv, dict) and sv.get("elements") == el
            )
            where = ("rotors", ri, "segments", sj, "elements")
        else:
            where = ("rotors",)
        raise ctx.error(where, dof_budget_text(n_dof))

    driven: dict = {}
    meshes = [_parse_mesh(ctx, mv, ("meshes", i), nodes, driven) for i, mv in enumerate(top.array("meshes", []))]
    supports = [_parse_support(ctx, sv, ("supports", i), nodes) for i, sv in enumerate(top.array("supports", []))]
    fixed = _check_support_conflicts(ctx, supports)
    excitations = _parse_excitations(ctx, top.raw("excitations", {}), nodes, rotors, fixed)
    analysis = _parse_analysis(ctx, top.raw("analysis", {}), nodes, supports)
    export = _parse_export(ctx, top.raw("export", {}))
    operating = _parse_operating(ctx, top.raw("operating", {}), analysis["speed"])

    train = Train(
        name=name,
        rotors=rotors,
        meshes=meshes,
        supports=supports,
        materials=materials,
        gravity=gravity,
        source=source,
        origins=dict(origins or {}),
        torque=operating["torque"],
        power=operating["power"],
    )
    frames, explicit = kinematics.rotor_frames(train, nodes.rotor_of)
    for i, key, reason in kinematics.frame_problems(train, nodes.rotor_of, frames, explicit):
        raise ctx.error(("meshes", i, key), reason)
    return Scenario(
        path=Path(path).resolve() if path is not None else None,
        name=name,
        description=description,
        train=train,
        excitations=excitations,
        analysis=analysis,
        raw=raw,
        export=export,
        files=list(files),
    )


def parse_scenario(raw: dict, source: str = "<string>") -> Scenario:
    """Validate a scenario given as an already-parsed TOML dict (no files, no ``extends``).

    ``source`` names the input in error messages. The dict is not modified.
    """
    raw = copy.deepcopy(raw)
    return _parse(raw, source)

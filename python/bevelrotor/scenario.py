"""Scenario files: TOML (read with :mod:`tomllib`) -> validated, SI-unit :class:`Scenario`.

A scenario file describes a geared rotor train (:class:`bevelrotor.spec.Train`), its external
excitations and the analysis settings. The full format is documented in
``docs/scenario-format.md``; the short version is in ``scenarios/README.md``.

Units: the file is SI, except keys ending in ``_deg`` (degrees) and ``_rpm`` (revolutions per
minute). Inside, everything is SI with angles in radians and speeds in rad/s; the ``_deg`` /
``_rpm`` suffix is dropped from the name (``pressure_angle_deg`` -> ``Mesh.pressure_angle``).

Every user mistake raises :class:`bevelrotor.BevelRotorError` with a single-line message
``<file>: <key path>: <reason>``, e.g. ``paper.toml: meshes[0].base_radius1: must be > 0 (got 0.0)``.
The file named is the one the offending value came from (the base file of an ``extends`` chain,
or ``--set`` for a command-line override).

Public API
----------
:func:`load_scenario`      read a file (with ``extends`` and overrides) and validate it
:func:`parse_scenario`     validate an already-parsed dict (no files involved)
:func:`apply_overrides`    apply ``KEY=VALUE`` overrides to a raw dict (returns a new dict)
:func:`dumps_toml`         write a raw dict back as TOML text
:func:`linear_coefficients` evaluate a ``linear`` support's k, c at a speed
"""

from __future__ import annotations

import copy
import json
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from bevelrotor import BevelRotorError
from bevelrotor.spec import DIRECTIONS, Disk, Material, Mesh, Rotor, Segment, Support, Train

RPM = 2.0 * math.pi / 60.0  #: rad/s per rpm
DEG = math.pi / 180.0  #: rad per degree

# ---------------------------------------------------------------------------------------------
# Schema: the allowed keys of every table. Used both by validation (unknown keys) and by
# overrides (which keys may be set or created). Kinds: _V a value (scalar or array of values),
# ("table", name) a sub-table, ("array", name) an array of tables, ("map", name) a table of
# user-named sub-tables (materials).
# ---------------------------------------------------------------------------------------------

_V = ("value",)

LINEAR_COEFFICIENTS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")
BEARING_KINDS = ("linear", "journal", "tilting_pad")  #: kinds acting on x, y (reported as bearings)

_JOURNAL_KEYS = {"diameter": _V, "length": _V, "clearance_ratio": _V, "viscosity": _V, "load": _V}

_SUPPORT_KIND_KEYS = {
    "rigid": {"directions": _V},
    "linear": {**{k: _V for k in LINEAR_COEFFICIENTS}, "table": ("array", "table_row")},
    "spring": {"direction": _V, "k": _V, "c": _V},
    "journal": dict(_JOURNAL_KEYS),
    "tilting_pad": {
        **_JOURNAL_KEYS,
        "pads": _V,
        "pad_arc_deg": _V,
        "pivot_offset": _V,
        "preload": _V,
        "load_on_pad": _V,
    },
}
SUPPORT_KINDS = tuple(_SUPPORT_KIND_KEYS)
_SUPPORT_COMMON = {"node": _V, "kind": _V, "name": _V}

_SCHEMA = {
    "scenario": {
        "name": _V,
        "description": _V,
        "gravity": _V,
        "extends": _V,
        "materials": ("map", "material"),
        "rotors": ("array", "rotor"),
        "meshes": ("array", "mesh"),
        "supports": ("array", "support"),
        "excitations": ("table", "excitations"),
        "analysis": ("table", "analysis"),
    },
    "material": {"E": _V, "G": _V, "density": _V},
    "rotor": {
        "name": _V,
        "nodes": _V,
        "positions": _V,
        "segments": ("array", "segment"),
        "disks": ("array", "disk"),
    },
    "segment": {
        "start": _V,
        "stop": _V,
        "outer_diameter": _V,
        "inner_diameter": _V,
        "material": _V,
        "elements": _V,
        "shear": _V,
    },
    "disk": {"node": _V, "mass": _V, "Jd": _V, "Jp": _V, "name": _V},
    "mesh": {
        "gear1": _V,
        "gear2": _V,
        "pressure_angle_deg": _V,
        "spiral_angle_deg": _V,
        "hand": _V,
        "cone_angle1_deg": _V,
        "cone_angle2_deg": _V,
        "base_radius1": _V,
        "base_radius2": _V,
        "stiffness": _V,
        "damping": _V,
        "name": _V,
    },
    "table_row": {"speed_rpm": _V, **{k: _V for k in LINEAR_COEFFICIENTS}},
    "excitations": {"unbalance": ("table", "unbalance"), "torque": ("table", "torque")},
    "unbalance": {"node": _V, "eccentricity": _V, "mass_eccentricity": _V, "phase_deg": _V},
    "torque": {"node": _V, "amplitude": _V, "order": _V, "phase_deg": _V},
    "analysis": {"speed_rpm": _V, "speed_range_rpm": _V, "critical_count": _V, "outputs": _V},
}

DEFAULT_CRITICAL_COUNT = 10


def _keys_for(schema_name: str, table) -> dict:
    """Allowed keys of a table of the given schema (supports depend on their ``kind``)."""
    if schema_name == "support":
        kind = table.get("kind") if isinstance(table, dict) else None
        if isinstance(kind, str) and kind in _SUPPORT_KIND_KEYS:
            return {**_SUPPORT_COMMON, **_SUPPORT_KIND_KEYS[kind]}
        union = dict(_SUPPORT_COMMON)
        for keys in _SUPPORT_KIND_KEYS.values():
            union.update(keys)
        return union
    return _SCHEMA[schema_name]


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
    train : bevelrotor.spec.Train
        SI units, angles in rad. Segments are in axial order. Support ``params`` per kind:
        rigid ``{"directions": [...]}`` (in :data:`bevelrotor.spec.DIRECTIONS` order);
        linear ``{"k": 2x2, "c": 2x2, "table": None}`` or, with a speed table,
        ``{"k": None, "c": None, "table": [(speed [rad/s of the rotor carrying the node], k 2x2,
        c 2x2), ...]}`` in increasing speed (use :func:`linear_coefficients`);
        spring ``{"direction", "k", "c"}``; journal ``{"diameter", "length", "clearance_ratio",
        "viscosity", "load"}`` (load [N] or None = from gravity statics); tilting_pad as journal
        plus ``{"pads", "pad_arc" [rad], "pivot_offset", "preload", "load_on_pad"}``.
    excitations : dict
        Only the entries present: ``"unbalance": {"node", "mass_eccentricity" [kg m],
        "phase" [rad]}``, ``"torque": {"node", "amplitude" [N m], "order" (int >= 1),
        "phase" [rad]}``.
    analysis : dict
        ``{"speed": rad/s of rotor 1 or None, "speed_range": (lo, hi) rad/s or None,
        "critical_count": int, "outputs": [node labels]}``.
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
    files: list = field(default_factory=list)

    def to_toml(self) -> str:
        """The merged scenario (after overrides) as TOML text; loads back to the same scenario."""
        return dumps_toml(self.raw)


# ---------------------------------------------------------------------------------------------
# Messages
# ---------------------------------------------------------------------------------------------

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _fmt_path(path) -> str:
    out = ""
    for p in path:
        if isinstance(p, int):
            out += f"[{p}]"
        else:
            s = p if _BARE_KEY.match(p) else json.dumps(p)
            out += ("." if out else "") + s
    return out


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _show(v) -> str:
    """A short TOML-like rendering of a user value for messages."""
    if isinstance(v, dict):
        return "a table"
    try:
        s = _toml_value(v)
    except Exception:  # pragma: no cover - defensive
        s = repr(v)
    s = _one_line(s)
    return s if len(s) <= 60 else s[:57] + "..."


def _g(x) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def _labels_text(labels) -> str:
    labels = list(labels)
    shown = ", ".join(_show(n) for n in labels[:16])
    return shown + (f", ... ({len(labels)} in all)" if len(labels) > 16 else "")


class _Ctx:
    """Error formatting with per-key provenance (which file a value came from)."""

    def __init__(self, source: str, origins: dict | None = None):
        self.source = source
        self.origins = origins or {}

    def where(self, path) -> str:
        path = tuple(path)
        for n in range(len(path), -1, -1):
            o = self.origins.get(path[:n])
            if o is not None:
                return o
        return self.source

    def error(self, path, reason) -> BevelRotorError:
        path = tuple(path)
        where = self.where(path)
        text = f"{where}: {_fmt_path(path)}: {reason}" if path else f"{where}: {reason}"
        return BevelRotorError(_one_line(text))


_REQUIRED = object()


# ---------------------------------------------------------------------------------------------
# Value checks
# ---------------------------------------------------------------------------------------------


def _bounds_text(gt, ge, lt, le) -> str:
    lo = ("(", gt) if gt is not None else ("[", ge) if ge is not None else None
    hi = (")", lt) if lt is not None else ("]", le) if le is not None else None
    if lo and hi:
        return f"in {lo[0]}{_g(lo[1])}, {_g(hi[1])}{hi[0]}"
    if lo:
        return f"{'>' if lo[0] == '(' else '>='} {_g(lo[1])}"
    return f"{'<' if hi[0] == ')' else '<='} {_g(hi[1])}"


def _check_bounds(ctx, x, path, gt, ge, lt, le, shown):
    bad = (
        (gt is not None and not x > gt)
        or (ge is not None and not x >= ge)
        or (lt is not None and not x < lt)
        or (le is not None and not x <= le)
    )
    if bad:
        raise ctx.error(path, f"must be {_bounds_text(gt, ge, lt, le)} (got {shown})")


def _number(ctx, v, path, *, gt=None, ge=None, lt=None, le=None) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ctx.error(path, f"must be a number (got {_show(v)})")
    try:
        x = float(v)
    except OverflowError:
        raise ctx.error(path, f"must be finite (got {_show(v)})") from None
    if not math.isfinite(x):
        raise ctx.error(path, f"must be finite (got {_show(v)})")
    _check_bounds(ctx, x, path, gt, ge, lt, le, repr(x))
    return x


def _integer(ctx, v, path, *, ge=None, le=None) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise ctx.error(path, f"must be an integer (got {_show(v)})")
    _check_bounds(ctx, v, path, None, ge, None, le, str(v))
    return v


def _boolean(ctx, v, path) -> bool:
    if not isinstance(v, bool):
        raise ctx.error(path, f"must be true or false (got {_show(v)})")
    return v


def _string(ctx, v, path, *, nonempty=False) -> str:
    if not isinstance(v, str):
        raise ctx.error(path, f"must be a string (got {_show(v)})")
    if nonempty and not v.strip():
        raise ctx.error(path, "must not be empty")
    return v


def _choice(ctx, v, path, choices) -> str:
    if not isinstance(v, str) or v not in choices:
        allowed = ", ".join(json.dumps(c) for c in choices)
        raise ctx.error(path, f"must be one of {allowed} (got {_show(v)})")
    return v


def _array(ctx, v, path) -> list:
    if not isinstance(v, list):
        raise ctx.error(path, f"must be an array (got {_show(v)})")
    return v


def _label(ctx, v, path):
    """A node label: an integer or a non-empty string."""
    if isinstance(v, bool) or not isinstance(v, (int, str)):
        raise ctx.error(path, f"node label must be an integer or a string (got {_show(v)})")
    if isinstance(v, str) and not v.strip():
        raise ctx.error(path, "node label must not be empty")
    return v


class _Table:
    """Typed access to one TOML table with unknown-key and required-key checks."""

    def __init__(self, ctx: _Ctx, value, path, schema_name: str):
        if not isinstance(value, dict):
            raise ctx.error(path, f"must be a table (got {_show(value)})")
        self.ctx, self.d, self.path = ctx, value, tuple(path)
        allowed = _keys_for(schema_name, value)
        for k in value:
            if k not in allowed:
                extra = hint = ""
                if schema_name == "support" and isinstance(value.get("kind"), str):
                    extra = f" for kind {json.dumps(value['kind'])}"
                    kind_from = ctx.where(self.path + ("kind",))
                    if kind_from != ctx.where(self.path + (k,)):
                        hint = (
                            f" (kind comes from {kind_from}: to change a support's kind, set the whole"
                            f" element, e.g. --set '{'.'.join(str(p) for p in self.path)}={{node = ..., kind = ...}}')"
                        )
                raise ctx.error(
                    self.path + (k,), f"unknown key{extra}; allowed: {', '.join(allowed)}{hint}"
                )

    def has(self, key) -> bool:
        return key in self.d

    def p(self, key):
        return self.path + (key,)

    def _get(self, key, default):
        if key in self.d:
            return self.d[key], True
        if default is _REQUIRED:
            raise self.ctx.error(self.p(key), "missing required key")
        return default, False

    def num(self, key, default=_REQUIRED, **bounds):
        v, present = self._get(key, default)
        return _number(self.ctx, v, self.p(key), **bounds) if present else v

    def int(self, key, default=_REQUIRED, **bounds):
        v, present = self._get(key, default)
        return _integer(self.ctx, v, self.p(key), **bounds) if present else v

    def bool(self, key, default=_REQUIRED):
        v, present = self._get(key, default)
        return _boolean(self.ctx, v, self.p(key)) if present else v

    def str(self, key, default=_REQUIRED, nonempty=False):
        v, present = self._get(key, default)
        return _string(self.ctx, v, self.p(key), nonempty=nonempty) if present else v

    def choice(self, key, choices, default=_REQUIRED):
        v, present = self._get(key, default)
        return _choice(self.ctx, v, self.p(key), choices) if present else v

    def array(self, key, default=_REQUIRED):
        v, present = self._get(key, default)
        return _array(self.ctx, v, self.p(key)) if present else v

    def raw(self, key, default=_REQUIRED):
        return self._get(key, default)[0]


# ---------------------------------------------------------------------------------------------
# Parsing a raw dict
# ---------------------------------------------------------------------------------------------


class _Nodes:
    """Node labels of the train: label -> (rotor index, index on the rotor)."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.where: dict = {}
        self.rotor_names: list = []

    def ref(self, v, path):
        """Validate a reference to an existing node and return the label."""
        _label(self.ctx, v, path)
        if v not in self.where:
            hint = ""
            if isinstance(v, str) and v.strip().lstrip("+-").isdigit() and int(v) in self.where:
                hint = f" (did you mean {int(v)} without quotes?)"
            elif isinstance(v, int) and str(v) in self.where:
                hint = f' (did you mean "{v}" in quotes?)'
            raise self.ctx.error(
                path, f"node {_show(v)} does not exist{hint}; nodes: {_labels_text(self.where)}"
            )
        return v

    def rotor_of(self, label) -> int:
        return self.where[label][0]


def _parse_material(ctx, name, value, path) -> Material:
    t = _Table(ctx, value, path, "material")
    E = t.num("E", gt=0)
    G = t.num("G", gt=0)
    rho = t.num("density", gt=0)
    nu = E / (2.0 * G) - 1.0
    if not -1.0 < nu < 0.5:
        raise ctx.error(
            path, f"Poisson ratio E/(2G) - 1 = {nu:.4g} is outside (-1, 0.5): check E and G"
        )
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
        if positions and not x > positions[-1]:
            raise ctx.error(
                t.p("positions") + (i,),
                f"positions must be strictly increasing ({x!r} after {positions[-1]!r})",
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
                reason = f"start {_show(start)} and stop {_show(stop)} are reversed (start must come first on the rotor)"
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
    for (a, b), i in pair_index.items():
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
    return Rotor(name=name, nodes=list(labels), positions=positions, segments=segments, disks=disks)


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
    c1 = t.num("cone_angle1_deg", 0.0, ge=0, le=90)
    c2 = t.num("cone_angle2_deg", 0.0, ge=0, le=90)
    if (c1 == 0.0) != (c2 == 0.0):
        raise ctx.error(
            t.p("cone_angle2_deg" if c1 else "cone_angle1_deg"),
            f"cone angles must both be 0 (parallel axes) or both > 0 (bevel) (got {c1!r} and {c2!r})",
        )
    stiffness = t.num("stiffness", None, gt=0)
    if t.has("damping") and stiffness is None:
        raise ctx.error(t.p("damping"), "only allowed together with stiffness (the rigid mesh has no damping)")
    return Mesh(
        gear1=g1,
        gear2=g2,
        pressure_angle=t.num("pressure_angle_deg", gt=0, lt=90) * DEG,
        spiral_angle=t.num("spiral_angle_deg", 0.0, ge=0, lt=90) * DEG,
        hand=t.choice("hand", ("left", "right"), "left"),
        cone_angle1=c1 * DEG,
        cone_angle2=c2 * DEG,
        base_radius1=t.num("base_radius1", gt=0),
        base_radius2=t.num("base_radius2", gt=0),
        stiffness=stiffness,
        damping=t.num("damping", 0.0, ge=0),
        name=t.str("name", ""),
    )


def _bearing_params(t: _Table) -> dict:
    load = t.num("load", None, gt=0)
    return {
        "diameter": t.num("diameter", gt=0),
        "length": t.num("length", gt=0),
        "clearance_ratio": t.num("clearance_ratio", gt=0, lt=1),
        "viscosity": t.num("viscosity", gt=0),
        "load": load,
    }


def _coefficients(t: _Table):
    v = {k: t.num(k, 0.0) for k in LINEAR_COEFFICIENTS}
    k = [[v["kxx"], v["kxy"]], [v["kyx"], v["kyy"]]]
    c = [[v["cxx"], v["cxy"]], [v["cyx"], v["cyy"]]]
    return k, c


def _parse_support(ctx, value, path, nodes: _Nodes) -> Support:
    if not isinstance(value, dict):
        raise ctx.error(path, f"must be a table (got {_show(value)})")
    if "kind" not in value:
        raise ctx.error(tuple(path) + ("kind",), f"missing required key; one of: {', '.join(SUPPORT_KINDS)}")
    kind = _choice(ctx, value["kind"], tuple(path) + ("kind",), SUPPORT_KINDS)
    t = _Table(ctx, value, path, "support")
    node = nodes.ref(t.raw("node"), t.p("node"))
    if kind == "rigid":
        dirs = t.array("directions")
        if not dirs:
            raise ctx.error(t.p("directions"), f"must list at least one of {', '.join(DIRECTIONS)}")
        seen = set()
        for i, d in enumerate(dirs):
            _choice(ctx, d, t.p("directions") + (i,), DIRECTIONS)
            if d in seen:
                raise ctx.error(t.p("directions") + (i,), f"direction {json.dumps(d)} is listed twice")
            seen.add(d)
        params = {"directions": [d for d in DIRECTIONS if d in seen]}
    elif kind == "linear":
        if t.has("table"):
            given = [k for k in LINEAR_COEFFICIENTS if t.has(k)]
            if given:
                raise ctx.error(
                    t.p(given[0]), "constant coefficients and a speed table are exclusive: put the values in the table rows"
                )
            rows_raw = t.array("table")
            if not rows_raw:
                raise ctx.error(t.p("table"), "must have at least one row")
            rows = []
            for i, rv in enumerate(rows_raw):
                r = _Table(ctx, rv, t.p("table") + (i,), "table_row")
                speed = r.num("speed_rpm", ge=0) * RPM
                if rows and not speed > rows[-1][0]:
                    raise ctx.error(r.p("speed_rpm"), "table speeds must be strictly increasing")
                k, c = _coefficients(r)
                rows.append((speed, k, c))
            params = {"k": None, "c": None, "table": rows}
        else:
            k, c = _coefficients(t)
            params = {"k": k, "c": c, "table": None}
    elif kind == "spring":
        params = {
            "direction": t.choice("direction", DIRECTIONS),
            "k": t.num("k", ge=0),
            "c": t.num("c", 0.0, ge=0),
        }
    elif kind == "journal":
        params = _bearing_params(t)
    else:  # tilting_pad
        params = _bearing_params(t)
        pads = t.int("pads", 5, ge=3)
        arc_deg = t.num("pad_arc_deg", 60.0, gt=0)
        if arc_deg * pads > 360.0:
            raise ctx.error(
                t.p("pad_arc_deg"),
                f"{pads} pads of {arc_deg:g} deg do not fit in 360 deg (must be <= {360.0 / pads:g})",
            )
        params.update(
            pads=pads,
            pad_arc=arc_deg * DEG,
            pivot_offset=t.num("pivot_offset", 0.5, gt=0, lt=1),
            preload=t.num("preload", 0.0, ge=0, lt=1),
            load_on_pad=t.bool("load_on_pad", False),
        )
    return Support(node=node, kind=kind, params=params, name=t.str("name", ""))


def _check_support_conflicts(ctx, supports: list):
    """No DOF fixed twice; nothing acting on a rigidly fixed DOF; one bearing per node."""
    fixed: dict = {}  # (node, direction) -> support index
    for i, s in enumerate(supports):
        if s.kind == "rigid":
            for d in s.params["directions"]:
                if (s.node, d) in fixed:
                    raise ctx.error(
                        ("supports", i, "directions"),
                        f"direction {d} of node {_show(s.node)} is already fixed by supports[{fixed[(s.node, d)]}]",
                    )
                fixed[(s.node, d)] = i
    bearing_at: dict = {}
    for i, s in enumerate(supports):
        if s.kind == "rigid":
            continue
        acts = [s.params["direction"]] if s.kind == "spring" else ["x", "y"]
        for d in acts:
            if (s.node, d) in fixed:
                raise ctx.error(
                    ("supports", i),
                    f"{s.kind} at node {_show(s.node)} acts on {d}, which supports[{fixed[(s.node, d)]}] fixes rigidly (it would have no effect)",
                )
        if s.kind in BEARING_KINDS:
            if s.node in bearing_at:
                raise ctx.error(
                    ("supports", i), f"node {_show(s.node)} already has a bearing (supports[{bearing_at[s.node]}])"
                )
            bearing_at[s.node] = i
    return fixed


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
            raise ctx.error(u.p("eccentricity"), "missing: give eccentricity [m] (with the disk mass) or mass_eccentricity [kg m]")
        if (node, "x") in fixed and (node, "y") in fixed:
            raise ctx.error(u.p("node"), f"x and y of node {_show(node)} are fixed rigidly: the unbalance would have no effect")
        out["unbalance"] = {"node": node, "mass_eccentricity": me, "phase": u.num("phase_deg", 0.0) * DEG}
    if t.has("torque"):
        q = _Table(ctx, t.raw("torque"), t.p("torque"), "torque")
        node = nodes.ref(q.raw("node"), q.p("node"))
        if (node, "theta") in fixed:
            raise ctx.error(q.p("node"), f"theta of node {_show(node)} is fixed rigidly: the torque would have no effect")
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
    rotors = [
        _parse_rotor(ctx, rv, ("rotors", i), i, nodes, materials) for i, rv in enumerate(rotor_list)
    ]

    driven: dict = {}
    meshes = [
        _parse_mesh(ctx, mv, ("meshes", i), nodes, driven) for i, mv in enumerate(top.array("meshes", []))
    ]
    supports = [
        _parse_support(ctx, sv, ("supports", i), nodes) for i, sv in enumerate(top.array("supports", []))
    ]
    fixed = _check_support_conflicts(ctx, supports)
    excitations = _parse_excitations(ctx, top.raw("excitations", {}), nodes, rotors, fixed)
    analysis = _parse_analysis(ctx, top.raw("analysis", {}), nodes, supports)

    train = Train(
        name=name, rotors=rotors, meshes=meshes, supports=supports, materials=materials, gravity=gravity
    )
    return Scenario(
        path=Path(path).resolve() if path is not None else None,
        name=name,
        description=description,
        train=train,
        excitations=excitations,
        analysis=analysis,
        raw=raw,
        files=list(files),
    )


def parse_scenario(raw: dict, source: str = "<string>") -> Scenario:
    """Validate a scenario given as an already-parsed TOML dict (no files, no ``extends``).

    ``source`` names the input in error messages. The dict is not modified.
    """
    raw = copy.deepcopy(raw)
    return _parse(raw, source)


# ---------------------------------------------------------------------------------------------
# Overrides
# ---------------------------------------------------------------------------------------------


def _parse_value(text: str):
    """A TOML value; anything that is not a single valid TOML value is taken as a bare string."""
    try:
        parsed = tomllib.loads(f"v = {text}")
    except tomllib.TOMLDecodeError:
        return text
    if set(parsed) != {"v"}:
        return text
    return parsed["v"]


def _apply(raw: dict, overrides, source: str):
    if isinstance(overrides, str):
        overrides = [overrides]
    out = copy.deepcopy(raw)
    touched = []
    for item in overrides:
        if not isinstance(item, str) or "=" not in item:
            raise BevelRotorError(_one_line(f"{source}: {item!r}: expected KEY=VALUE, e.g. analysis.speed_rpm=3000"))
        key, _, text = item.partition("=")
        key, text = key.strip(), text.strip()
        parts = key.split(".")
        if not key or any(not p.strip() for p in parts):
            raise BevelRotorError(_one_line(f"{source}: {key!r}: empty key component in {item!r}"))
        if text == "":
            raise BevelRotorError(_one_line(f"{source}: {key}: missing value (use {key}=\"\" for an empty string)"))
        touched.append(_set_path(out, [p.strip() for p in parts], _parse_value(text), source))
    return out, touched


def _set_path(root: dict, parts: list, value, source: str) -> tuple:
    def err(path, reason):
        return BevelRotorError(_one_line(f"{source}: {_fmt_path(path)}: {reason}"))

    node, schema, path = root, ("table", "scenario"), ()
    if parts[0] == "extends":
        raise err(("extends",), "cannot be overridden (it is resolved when the file is read)")
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not re.fullmatch(r"[0-9]+", part):
                raise err(path, f"is an array: {part!r} is not a 0-based integer index")
            key = int(part)
            if key >= len(node):
                raise err(path + (key,), f"index {key} out of range ({_fmt_path(path)} has {len(node)} element(s))")
            child = ("table", schema[1]) if schema[0] == "array" else _V
        elif isinstance(node, dict):
            key = part
            if schema[0] == "map":
                child = ("table", schema[1])
            elif schema[0] == "table":
                allowed = _keys_for(schema[1], node)
                if key not in allowed:
                    shown = [k for k in allowed if not (path == () and k == "extends")]
                    raise err(path + (key,), f"unknown key; allowed: {', '.join(shown)}")
                child = allowed[key]
            else:
                raise err(path, "is a value, not a table")
        else:
            raise err(path, f"is a value ({_show(node)}), not a table or array: cannot set {part!r} in it")
        path += (key,)
        if last:
            node[key] = value
            return path
        if isinstance(node, dict) and key not in node:
            if child[0] in ("table", "map"):
                node[key] = {}
            elif child[0] == "array":
                raise err(path, "does not exist, so it cannot be indexed (set the whole array instead)")
            else:
                raise err(path, "does not exist")
        node, schema = node[key], child
    raise AssertionError("unreachable")  # pragma: no cover


def apply_overrides(raw: dict, overrides: list[str], source: str = "--set") -> dict:
    """Apply ``KEY=VALUE`` overrides to a raw scenario dict and return a new dict.

    KEY is a dotted path; array elements are addressed by 0-based index
    (``meshes.0.spiral_angle_deg=20``, ``supports.2.k=1e6``, ``analysis.speed_rpm=3000``).
    VALUE is a TOML value (``1e6``, ``true``, ``"left"``, ``[1, 2]``, ``{node = 1, kind = "rigid",
    directions = ["z"]}``); anything else (a bare word such as ``left``) is taken as a string.
    Keys the schema does not know are errors; optional keys the schema knows may be created
    (``meshes.0.stiffness=1e9``); indexing past the end of an array is an error. The input dict
    is not modified; the result is not validated (use :func:`parse_scenario`).
    """
    return _apply(raw, overrides, source)[0]


# ---------------------------------------------------------------------------------------------
# Files and extends
# ---------------------------------------------------------------------------------------------


def _units(d: dict, prefix: tuple, display: str, out: dict):
    for k, v in d.items():
        p = prefix + (k,)
        out[p] = display
        if isinstance(v, dict):
            _units(v, p, display, out)
    return out


def _lookup(d, path):
    for p in path:
        if not isinstance(d, dict) or p not in d:
            return None
        d = d[p]
    return d


def _deep_merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _drop_below(origins: dict, p: tuple):
    n = len(p)
    for q in [q for q in origins if len(q) > n and q[:n] == p]:
        del origins[q]


_TOML_POS = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")


def _read_toml(path: Path, display: str, referrer: str | None) -> dict:
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        if referrer:
            raise BevelRotorError(_one_line(f"{referrer}: extends: file not found: {display}")) from None
        raise BevelRotorError(_one_line(f"{display}: file not found")) from None
    except OSError as e:
        raise BevelRotorError(_one_line(f"{display}: cannot read file ({e.strerror or e})")) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise BevelRotorError(_one_line(f"{display}: not UTF-8 text (byte {e.start})")) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        m = _TOML_POS.search(msg)
        if m:
            where = f"line {m.group(1)}, column {m.group(2)}"
            msg = msg[: m.start()]
        else:
            lines = text.count("\n") + (0 if text.endswith("\n") else 1)
            where = f"line {max(lines, 1)} (end of document)"
            msg = re.sub(r"\s*\(at end of document\)\s*$", "", msg)
        raise BevelRotorError(_one_line(f"{display}: {where}: TOML syntax error: {msg}")) from None


def _load_chain(path: Path, display: str, chain: tuple, referrer: str | None):
    """Read a file and its extends chain: (merged raw without extends, origins, files)."""
    real = path.resolve()
    for r, d in chain:
        if r == real:
            cycle = " -> ".join([c[1] for c in chain] + [display])
            raise BevelRotorError(_one_line(f"{referrer}: extends: cycle {cycle}"))
    raw = _read_toml(path, display, referrer)
    chain = chain + ((real, display),)
    if "extends" not in raw:
        return raw, _units(raw, (), display, {}), [real]
    ext = raw.pop("extends")
    if not isinstance(ext, str) or not ext.strip():
        raise BevelRotorError(
            _one_line(f"{display}: extends: must be a non-empty string path (got {_show(ext)})")
        )
    base_path = Path(ext) if Path(ext).is_absolute() else path.parent / ext
    base_raw, base_origins, base_files = _load_chain(base_path, str(base_path), chain, display)
    merged = _deep_merge(base_raw, raw)
    origins = dict(base_origins)
    for p, disp in _units(raw, (), display, {}).items():
        if isinstance(_lookup(base_raw, p), dict) and isinstance(_lookup(raw, p), dict):
            continue  # a table merged key by key: its own keys carry their origins
        _drop_below(origins, p)
        origins[p] = disp
    return merged, origins, [real] + base_files


def load_scenario(path, overrides=()) -> Scenario:
    """Read, merge (``extends``), override and validate a scenario file.

    Parameters
    ----------
    path : str or Path
        The TOML file. Error messages name it as given.
    overrides : sequence of str
        ``KEY=VALUE`` strings (see :func:`apply_overrides`), applied after ``extends``; the file
        is never modified.

    Raises
    ------
    bevelrotor.BevelRotorError
        One line, ``<file>: <key path>: <reason>``, for any problem with the input.
    """
    path = Path(path)
    display = str(path)
    raw, origins, files = _load_chain(path, display, (), None)
    origins[()] = display
    if overrides:
        raw, touched = _apply(raw, overrides, "--set")
        for p in touched:
            _drop_below(origins, p)
            origins[p] = "--set"
    return _parse(raw, display, origins, path=path, files=files)


# ---------------------------------------------------------------------------------------------
# Linear supports with a speed table
# ---------------------------------------------------------------------------------------------


def linear_coefficients(params: dict, speed: float):
    """Stiffness and damping 2x2 lists of a ``linear`` support at ``speed`` [rad/s of its rotor].

    Constant coefficients are returned as they are; a speed table is interpolated linearly,
    and held constant beyond its first and last rows.
    """
    table = params.get("table")
    if not table:
        return params["k"], params["c"]
    if speed <= table[0][0]:
        return table[0][1], table[0][2]
    for (s0, k0, c0), (s1, k1, c1) in zip(table, table[1:]):
        if speed <= s1:
            w = (speed - s0) / (s1 - s0)
            mix = lambda a, b: [[a[i][j] + w * (b[i][j] - a[i][j]) for j in range(2)] for i in range(2)]  # noqa: E731
            return mix(k0, k1), mix(c0, c1)
    return table[-1][1], table[-1][2]


# ---------------------------------------------------------------------------------------------
# Writing TOML back
# ---------------------------------------------------------------------------------------------


def _toml_key(k: str) -> str:
    return k if _BARE_KEY.match(k) else json.dumps(k, ensure_ascii=False)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if hasattr(v, "isoformat"):
        return v.isoformat()
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def _is_aot(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _dump_table(d: dict, prefix: list, out: list):
    for k, v in d.items():
        if not isinstance(v, dict) and not _is_aot(v):
            out.append(f"{_toml_key(k)} = {_toml_value(v)}")
    for k, v in d.items():
        name = ".".join(_toml_key(p) for p in prefix + [k])
        if isinstance(v, dict):
            out.append(f"\n[{name}]")
            _dump_table(v, prefix + [k], out)
        elif _is_aot(v):
            for item in v:
                out.append(f"\n[[{name}]]")
                _dump_table(item, prefix + [k], out)


def dumps_toml(raw: dict) -> str:
    """TOML text for a raw scenario dict (as in :attr:`Scenario.raw`); ``tomllib`` reads it back equal."""
    out: list = []
    _dump_table(raw, [], out)
    return "\n".join(out).lstrip("\n") + "\n"

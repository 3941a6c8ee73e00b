"""The scenario schema: units, the allowed keys of every table, error messages and value checks."""

from __future__ import annotations

import json
import math
import re

from bevelrotor import BevelRotorError
from bevelrotor.scenario.dump import _BARE_KEY, _toml_value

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

_JOURNAL_KEYS = {
    "diameter": _V,
    "length": _V,
    "clearance_ratio": _V,
    "relative_clearance": _V,
    "radial_clearance": _V,
    "viscosity": _V,
    "load": _V,
}
#: The clearance keys, exactly one per oil-film bearing: c/R (``clearance_ratio`` is the paper's
#: psi0 = c/R under its older name) or the radial gap c [m]. "clearance" alone is refused: a
#: diametral value (2c) would slip in.
CLEARANCE_KEYS = ("clearance_ratio", "relative_clearance", "radial_clearance")
AMBIGUOUS_CLEARANCE_KEYS = ("clearance", "diametral_clearance", "clearance_diametral")
PAD_CONDENSATION = ("synchronous", "whirl")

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
        "condensation": _V,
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
        "export": ("table", "export"),
        "operating": ("table", "operating"),
        # A scenario may declare its own study; `bevelrotor study` validates that table.
        "study": _V,
    },
    "material": {"E": _V, "G": _V, "density": _V},
    "rotor": {
        "name": _V,
        "nodes": _V,
        "positions": _V,
        "segments": ("array", "segment"),
        "disks": ("array", "disk"),
        "axis": _V,
        "y_axis": _V,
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
        "kind": _V,
        "pressure_angle_deg": _V,
        "normal_pressure_angle_deg": _V,
        "transverse_pressure_angle_deg": _V,
        "spiral_angle_deg": _V,
        "helix_angle_deg": _V,
        "teeth1": _V,
        "teeth2": _V,
        "hand": _V,
        "cone_angle1_deg": _V,
        "cone_angle2_deg": _V,
        "base_radius1": _V,
        "base_radius2": _V,
        "stiffness": _V,
        "damping": _V,
        "name": _V,
        "gear_geometry": ("table", "gear_geometry"),
        "periodic": ("table", "mesh_periodic"),
    },
    # tooth geometry (ISO 6336 / ISO 10300 mesh stiffness) and the periodic mesh: scenario/mesh_teeth.py
    "gear_geometry": {
        "module": _V,
        "outer_module": _V,
        "face_width": _V,
        "profile_shift1": _V,
        "profile_shift2": _V,
        "addendum": _V,
        "dedendum": _V,
        "E1": _V,
        "E2": _V,
        "effective_width": _V,
    },
    "mesh_periodic": {
        "stiffness_variation": _V,
        "amplitude": _V,
        "duty": _V,
        "table": _V,
        "phase_deg": _V,
        "ste": _V,
        "backlash": _V,
        "backlash_smoothing": _V,
    },
    "table_row": {"speed_rpm": _V, **{k: _V for k in LINEAR_COEFFICIENTS}},
    "excitations": {"unbalance": ("table", "unbalance"), "torque": ("table", "torque")},
    "unbalance": {"node": _V, "eccentricity": _V, "mass_eccentricity": _V, "phase_deg": _V},
    "torque": {"node": _V, "amplitude": _V, "order": _V, "phase_deg": _V},
    "export": {"inputs": _V, "outputs": _V, "max_frequency_hz": _V},
    "operating": {"torque": _V, "power": _V},
    "analysis": {"speed_rpm": _V, "speed_range_rpm": _V, "critical_count": _V, "outputs": _V},
}

DEFAULT_CRITICAL_COUNT = 10

# Plausible magnitudes: a nonzero value outside [lo, hi] (SI) is no machine, and past these the
# element formulas underflow (d^4 = 0 at d = 1e-80), overflow, or lose every digit to rounding
# (a 1e-200 m clearance). Zero stays allowed where the key's own bounds allow it. ``_rpm`` keys
# are checked in rpm.
MAGNITUDES = {
    "E": (1e3, 1e16),
    "G": (1e3, 1e16),
    "density": (1e-6, 1e6),
    "outer_diameter": (1e-5, 1e2),
    "inner_diameter": (1e-6, 1e2),
    "mass": (1e-9, 1e9),
    "Jd": (1e-12, 1e9),
    "Jp": (1e-12, 1e9),
    "base_radius1": (1e-5, 1e2),
    "base_radius2": (1e-5, 1e2),
    "stiffness": (1e-3, 1e20),
    "damping": (1e-9, 1e15),
    "diameter": (1e-4, 1e1),
    "length": (1e-5, 1e1),
    "clearance_ratio": (1e-6, 0.1),
    "relative_clearance": (1e-6, 0.1),
    "radial_clearance": (1e-9, 1.0),
    "viscosity": (1e-7, 1e4),
    "load": (1e-6, 1e10),
    **{k: (1e-6, 1e20) for k in ("kxx", "kxy", "kyx", "kyy", "k")},
    **{k: (1e-9, 1e15) for k in ("cxx", "cxy", "cyx", "cyy", "c")},
    "eccentricity": (1e-12, 1.0),
    "mass_eccentricity": (1e-12, 1e6),
    "amplitude": (1e-9, 1e12),
    "gravity": (1e-6, 1e4),
    "speed_rpm": (1e-6, 1e7),
    "phase_deg": (0.0, 1e6),
    "max_frequency_hz": (1e-6, 1e9),
    "position": (1e-6, 1e4),
    "torque": (1e-6, 1e10),
    "power": (1e-6, 1e13),
}

MAX_DOF = 24000  #: full DOF a scenario may ask for (6 per node); see :func:`dof_budget_text`
#: reduced DOF up to which a whole-spectrum (dense first-order) eigen-solve is attempted
DENSE_EIG_MAX_DOF = 1800


def dense_eig_gb(n: int) -> float:
    """Memory [GB] of a dense first-order eigen-solve of n DOF: several (2n)^2 matrices."""
    return 6 * (2 * n) ** 2 * 8 / 1e9


def dof_budget_text(n: int) -> str:
    """Why ``n`` full DOF are refused: beyond MAX_DOF even the sparse paths (banded factorisations,
    lowest-k Arnoldi with its dense projected problems, per-speed stamps) outgrow what this tool
    is tested for on one machine, and every whole-spectrum analysis is dense."""
    return (
        f"{n} DOF: more than {MAX_DOF} DOF (a whole-spectrum eigen-solve would need about "
        f"{dense_eig_gb(n):.3g} GB; sparse lowest-mode analyses are tested up to about 6000 DOF): use fewer elements"
    )


def _magnitude(ctx, x, path, key):
    rng = MAGNITUDES.get(key)
    if rng is None or x == 0:
        return
    lo, hi = rng
    if not lo <= abs(x) <= hi:
        raise ctx.error(path, f"|{x!r}| is outside the plausible range [{lo:g}, {hi:g}]")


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
# Messages
# ---------------------------------------------------------------------------------------------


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


_BAD_CHARS = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")
"""Characters no exported file can carry: XML 1.0 forbids them (C0 controls other than tab, line
feed and carriage return, lone surrogates, U+FFFE, U+FFFF), so a name holding one would make
modelDescription.xml / SSD invalid; refused at the scenario, where the key is known."""


def _text_ok(ctx, v: str, path) -> str:
    m = _BAD_CHARS.search(v)
    if m:
        raise ctx.error(
            path,
            f"character U+{ord(m.group()):04X} at position {m.start()} is not allowed (control "
            "characters other than tab and newline, U+FFFE, U+FFFF: exported XML cannot hold them)",
        )
    return v


def _string(ctx, v, path, *, nonempty=False) -> str:
    if not isinstance(v, str):
        raise ctx.error(path, f"must be a string (got {_show(v)})")
    _text_ok(ctx, v, path)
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
    if isinstance(v, str):
        _text_ok(ctx, v, path)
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
                raise ctx.error(self.path + (k,), f"unknown key{extra}; allowed: {', '.join(allowed)}{hint}")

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
        if not present:
            return v
        x = _number(self.ctx, v, self.p(key), **bounds)
        _magnitude(self.ctx, x, self.p(key), key)
        return x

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

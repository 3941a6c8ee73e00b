"""``modelDescription.xml`` for FMI 2.0 and FMI 3.0 from one :class:`LinearModel`.

Both versions list the same variables with the same value references
(:meth:`LinearModel.value_references`), units, nominals, start values and model structure; FMI
3.0 adds the independent variable ``time`` (required there) with the next free value reference.

Variables (both versions):

* inputs ``causality="input"``, start 0; outputs ``initial="calculated"``;
* states ``causality="local"``, start = x0, ``nominal`` from :attr:`LinearModel.nominals`;
  ``initial="exact"``, or ``"approx"`` when the model has a built-in source (with
  ``source_on_orbit`` the FMU moves the state onto the periodic orbit at the end of
  initialisation, so the start value is not the initial state);
* derivatives ``initial="calculated"`` with ``derivative`` pointing at the state;
* constants ``causality="calculatedParameter" variability="fixed" initial="calculated"``: read
  only, readable after instantiation; the value is also in the provenance annotation;
* ``source_amplitude`` [unit of its input], ``source_omega`` [rad/s]: tunable parameters;
  ``source_on_orbit``: fixed Boolean parameter.

Model structure: the dependencies of the outputs and state derivatives are the structural nonzeros
of ``[C D]`` and ``[A B]``; in FMI 3.0, where the independent variable is a known, the unknowns the
built-in source reaches directly also depend on ``time`` (see :func:`_structure_dependencies`).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np

from bevelrotor import BevelRotorError, __version__
from bevelrotor.export.description import LinearModel, SineSource

__all__ = [
    "variables",
    "render_model_description",
    "render_build_description",
    "base_unit",
    "fmi3_time_vr",
    "VR_KINDS",
    "C_UNITS",
    "c_units",
]

#: translation units (in build order), per FMI version
C_UNITS = {v: (f"fmi{v}_glue.c", "br_model.c", "br_instance.c", "br_linalg.c") for v in (2, 3)}


def c_units(model: LinearModel, fmi_version: int) -> tuple:
    """Translation units of ``model``'s FMU: :data:`C_UNITS`, plus ``br_sched.c`` if scheduled."""
    return (
        C_UNITS[fmi_version]
        + (("br_sched.c",) if model.schedule is not None else ())
        + (("br_mesh.c",) if getattr(model, "mesh", None) is not None else ())
    )


#: value-reference kinds as written into model_data.h (the C code only uses the BR_VR_* macros)
VR_KINDS = {
    "none": 0,
    "input": 1,
    "output": 2,
    "state": 3,
    "derivative": 4,
    "constant": 5,
    "src_amplitude": 6,
    "src_omega": 7,
    "src_on_orbit": 8,
    "parameter": 9,
}

LOG_CATEGORIES = (
    ("logStatusError", "Errors (always reported)"),
    ("logStatusWarning", "Warnings (always reported)"),
    ("logCalls", "Debug trace, e.g. recomputation of the transition matrices"),
)

_SOURCE_KINDS = {"source_amplitude": "src_amplitude", "source_omega": "src_omega", "source_on_orbit": "src_on_orbit"}


def num(v) -> str:
    """Full-precision (round-trip) decimal for XML and C; never ``np.float64(...)``."""
    f = float(v)
    if not np.isfinite(f):
        raise BevelRotorError(f"cannot write non-finite number {f!r}")
    s = repr(f)
    assert float(s) == f  # repr is the shortest round-trip string (at most 17 digits)
    return s


# --------------------------------------------------------------------------------------------
# units

SI_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_SYMBOLS: dict[str, tuple[float, dict[str, int]]] = {
    "1": (1.0, {}),
    "kg": (1.0, {"kg": 1}),
    "g": (1e-3, {"kg": 1}),
    "m": (1.0, {"m": 1}),
    "mm": (1e-3, {"m": 1}),
    "s": (1.0, {"s": 1}),
    "A": (1.0, {"A": 1}),
    "K": (1.0, {"K": 1}),
    "mol": (1.0, {"mol": 1}),
    "cd": (1.0, {"cd": 1}),
    "rad": (1.0, {"rad": 1}),
    "deg": (np.pi / 180.0, {"rad": 1}),
    "rpm": (np.pi / 30.0, {"rad": 1, "s": -1}),  # revolutions per minute -> rad/s
    "N": (1.0, {"kg": 1, "m": 1, "s": -2}),
    "Pa": (1.0, {"kg": 1, "m": -1, "s": -2}),
    "J": (1.0, {"kg": 1, "m": 2, "s": -2}),
    "W": (1.0, {"kg": 1, "m": 2, "s": -3}),
    "Hz": (1.0, {"s": -1}),
    "V": (1.0, {"kg": 1, "m": 2, "s": -3, "A": -1}),
}


def base_unit(unit: str) -> tuple[float, dict[str, int]] | None:
    """Parse a Modelica unit string ("N.m", "rad/s", "kg.m2", "N.s/m", "m/s2", "rpm") into a factor
    and SI base exponents; None if it uses symbols not known here (declared without BaseUnit)."""

    def factors(expr: str):
        expr = expr.strip()
        if expr.startswith("(") and expr.endswith(")"):
            expr = expr[1:-1]
        fac, exps = 1.0, {}
        for term in expr.split("."):
            mt = re.fullmatch(r"([A-Za-z]+|1)(-?\d+)?", term)
            if not mt or mt.group(1) not in _SYMBOLS:
                return None
            f, base = _SYMBOLS[mt.group(1)]
            e = int(mt.group(2)) if mt.group(2) else 1
            fac *= f**e
            for k, v in base.items():
                exps[k] = exps.get(k, 0) + v * e
        return fac, exps

    parts = unit.split("/")
    if len(parts) > 2 or not unit:
        return None
    n = factors(parts[0])
    if n is None:
        return None
    fac, exps = n
    if len(parts) == 2:
        den = factors(parts[1])
        if den is None:
            return None
        fac /= den[0]
        for k, v in den[1].items():
            exps[k] = exps.get(k, 0) - v
    return fac, {k: v for k, v in exps.items() if v != 0}


def _unit_of(u: str) -> str:
    """The unit attribute to write: none for dimensionless numbers ("" or "1")."""
    return "" if u in ("", "1") else u


# --------------------------------------------------------------------------------------------
# variable table


def fmi3_time_vr(model: LinearModel) -> int:
    """Value reference of FMI 3.0's independent variable ``time``: the next free one."""
    return len(model.value_references())


def variables(model: LinearModel) -> list[dict]:
    """ModelVariables in value-reference order: name, kind, index, unit, description, vr, mv_index."""
    refs = model.value_references()
    entries = []
    for i, p in enumerate(model.inputs):
        entries.append(dict(name=p.name, kind="input", index=i, unit=p.unit, description=p.description))
    for i, p in enumerate(model.outputs):
        entries.append(dict(name=p.name, kind="output", index=i, unit=p.unit, description=p.description))
    for i, s in enumerate(model.state_names):
        entries.append(dict(name=s, kind="state", index=i, unit="", description=f"state {i + 1}"))
    for i, s in enumerate(model.state_names):
        entries.append(dict(name=f"der({s})", kind="derivative", index=i, unit="", description=f"d/dt {s}"))
    for i, c in enumerate(model.constants):
        entries.append(dict(name=c.name, kind="constant", index=i, unit=_unit_of(c.unit), description=c.description))
    for i, c in enumerate(model.parameters):
        entries.append(dict(name=c.name, kind="parameter", index=i, unit=_unit_of(c.unit), description=c.description))
    src = model.source
    if src is not None:
        unit_in = model.inputs[model.input_index(src.input)].unit
        texts = {
            "source_amplitude": (unit_in, f"amplitude a of the built-in source: {src.input} gets u + a sin(w t)"),
            "source_omega": ("rad/s", "angular frequency w of the built-in source"),
            "source_on_orbit": ("", "start on the periodic orbit of the source (no transient, no rigid-body drift)"),
        }
        for name in SineSource.PARAMETERS:
            unit, desc = texts[name]
            entries.append(dict(name=name, kind=_SOURCE_KINDS[name], index=0, unit=unit, description=desc))
    names = [e["name"] for e in entries]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise BevelRotorError(f"variable names {dup}: used twice (ports and states must differ)")
    if set(refs) != set(names):
        raise BevelRotorError("value_references(): names do not match the model's variables")
    for e in entries:
        vr = refs[e["name"]]
        if not isinstance(vr, (int, np.integer)) or vr < 0 or vr > 2**31:
            raise BevelRotorError(f"value reference of {e['name']!r}: {vr!r} is not a valid index")
        e["vr"] = int(vr)
    vrs = [e["vr"] for e in entries]
    if len(set(vrs)) != len(vrs):
        raise BevelRotorError("value_references(): two variables share a value reference")
    entries.sort(key=lambda e: e["vr"])
    for k, e in enumerate(entries):
        e["mv_index"] = k + 1  # 1-based index in FMI 2.0 ModelVariables
    return entries


def _structured_ok(name: str) -> bool:
    ident = r"[A-Za-z_][A-Za-z0-9_]*(\[\d+(,\d+)*\])?"
    return re.fullmatch(rf"(der\()?{ident}(\.{ident})*\)?", name) is not None and (
        name.startswith("der(") == name.endswith(")")
    )


def _start_of(model: LinearModel, v: dict) -> str | None:
    kind = v["kind"]
    if kind == "input":
        return num(model.input_start[v["index"]])
    if kind == "parameter":
        return num(model.parameters[v["index"]].value)
    if kind == "state":
        return num(model.x0[v["index"]])
    if kind == "src_amplitude":
        return num(model.source.amplitude)
    if kind == "src_omega":
        return num(model.source.omega)
    if kind == "src_on_orbit":
        return "true" if model.source.on_orbit else "false"
    return None


def _causality(model: LinearModel, v: dict) -> dict:
    """causality / variability / initial, identical in both versions."""
    kind = v["kind"]
    state_initial = "approx" if model.source is not None else "exact"
    return {
        "input": dict(causality="input", variability="continuous"),
        "output": dict(causality="output", variability="continuous", initial="calculated"),
        "state": dict(causality="local", variability="continuous", initial=state_initial),
        "derivative": dict(causality="local", variability="continuous", initial="calculated"),
        "constant": dict(causality="calculatedParameter", variability="fixed", initial="calculated"),
        "src_amplitude": dict(causality="parameter", variability="tunable", initial="exact"),
        "src_omega": dict(causality="parameter", variability="tunable", initial="exact"),
        "src_on_orbit": dict(causality="parameter", variability="fixed", initial="exact"),
        "parameter": dict(causality="parameter", variability="fixed", initial="exact"),
    }[kind]


def _provenance(model: LinearModel) -> list[tuple[str, str]]:
    items = [
        ("generator", f"bevelrotor.export.fmu {__version__}"),
        ("shape", f"nx={model.nx} nu={model.nu} ny={model.ny}"),
    ]
    items += [(str(k), str(v)) for k, v in sorted(model.meta.items(), key=lambda kv: str(kv[0]))]
    items += [(f"constant {c.name}", f"{num(c.value)} {c.unit}".strip()) for c in model.constants]
    return items


def _units(model: LinearModel, vars_: list[dict]) -> list[str]:
    return sorted({v["unit"] for v in vars_ if v["unit"]})


def _unit_definitions(root, units):
    if not units:
        return
    ud = ET.SubElement(root, "UnitDefinitions")
    for u in units:
        el = ET.SubElement(ud, "Unit", {"name": u})
        parsed = base_unit(u)
        if parsed is not None:
            fac, exps = parsed
            attrs = {k: str(exps[k]) for k in SI_BASE if k in exps}
            if fac != 1.0:
                attrs["factor"] = num(fac)
            ET.SubElement(el, "BaseUnit", attrs)


def _default_experiment(root, model: LinearModel):
    de = model.default_experiment
    if de is None:
        return
    ET.SubElement(
        root,
        "DefaultExperiment",
        {
            "startTime": num(de.start),
            "stopTime": num(de.stop),
            "tolerance": num(de.tolerance),
            "stepSize": num(de.step),
        },
    )


def _by_kind(vars_: list[dict]) -> dict:
    """``{kind: {index: variable}}`` of the variable table."""
    by_kind = {k: {} for k in VR_KINDS}
    for v in vars_:
        by_kind[v["kind"]][v["index"]] = v
    return by_kind


def _structure_dependencies(model: LinearModel, by_kind: dict, key: str, time_ref: int | None = None):
    """Dependency attributes of the outputs and of the state derivatives: ``({i: attrs}, {i: attrs})``.

    The knowns are the structural nonzeros of ``[C D]`` and ``[A B]`` (``dependenciesKind="constant"``),
    referenced by ``key`` (FMI 2.0: ``mv_index``, FMI 3.0: ``vr``). ``time_ref`` (FMI 3.0: the value
    reference of the independent variable ``time``, a known there) adds the dependency on time of the
    unknowns the built-in source reaches directly, through its input's column of ``D`` or ``B``
    (``dependent``: ``a sin(w t)``).
    """
    src_col = None
    if time_ref is not None and model.source is not None:
        src_col = model.input_index(model.source.input)

    def deps(row_x, row_u) -> dict:
        refs = [(by_kind["state"][j][key], "constant") for j in np.flatnonzero(row_x)]
        refs += [(by_kind["input"][k][key], "constant") for k in np.flatnonzero(row_u)]
        if src_col is not None and row_u[src_col] != 0:
            refs.append((time_ref, "dependent"))
        refs.sort()
        return {
            "dependencies": " ".join(str(r) for r, _ in refs),
            "dependenciesKind": " ".join(kind for _, kind in refs),
        }

    mesh = getattr(model, "mesh", None)

    def mesh_deps(d: dict, col: float) -> dict:
        """A periodic mesh's term col s(t, x): its states (and time) enter time-varyingly."""
        if mesh is None or col == 0:
            return d
        refs = dict(zip(d["dependencies"].split(), d["dependenciesKind"].split()))
        for j in np.flatnonzero(mesh.c):
            refs[str(by_kind["state"][j][key])] = "dependent"
        if time_ref is not None:
            refs[str(time_ref)] = "dependent"
        keys = sorted(refs, key=int)
        return {"dependencies": " ".join(keys), "dependenciesKind": " ".join(refs[r] for r in keys)}

    out_deps = {i: deps(model.C[i], model.D[i]) for i in range(model.ny)}
    if mesh is not None:
        out_deps = {i: mesh_deps(d, mesh.ym[i]) for i, d in out_deps.items()}
    if model.schedule is not None:
        return out_deps, model.schedule.derivative_dependencies(model, by_kind, key)
    der_deps = {i: deps(model.A[i], model.B[i]) for i in range(model.nx)}
    if mesh is not None:
        der_deps = {i: mesh_deps(d, mesh.b[i]) for i, d in der_deps.items()}
    return out_deps, der_deps


def _finish(root) -> str:
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


# --------------------------------------------------------------------------------------------
# FMI 2.0


def _render_fmi2(model: LinearModel, guid: str) -> str:
    vars_ = variables(model)
    by_kind = _by_kind(vars_)
    convention = "structured" if all(_structured_ok(v["name"]) for v in vars_) else "flat"
    root = ET.Element(
        "fmiModelDescription",
        {
            "fmiVersion": "2.0",
            "modelName": model.name,
            "guid": guid,
            "description": model.description,
            "generationTool": f"bevelrotor.export.fmu {__version__}",
            "variableNamingConvention": convention,
            "numberOfEventIndicators": "0",
        },
    )
    common = {
        "modelIdentifier": model.name,
        "needsExecutionTool": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canNotUseMemoryManagementFunctions": "false",
        "canGetAndSetFMUstate": "true",
        "canSerializeFMUstate": "true",
        "providesDirectionalDerivative": "false" if model.schedule is not None else "true",
    }
    me = ET.SubElement(root, "ModelExchange", {**common, "completedIntegratorStepNotNeeded": "true"})
    sf = ET.SubElement(me, "SourceFiles")
    for f in c_units(model, 2):
        ET.SubElement(sf, "File", {"name": f})
    cs = ET.SubElement(
        root,
        "CoSimulation",
        {
            "modelIdentifier": model.name,
            "needsExecutionTool": "false",
            "canHandleVariableCommunicationStepSize": "true",
            "canInterpolateInputs": "true",
            "maxOutputDerivativeOrder": "0",
            "canRunAsynchronuously": "false",
            **{k: v for k, v in common.items() if k not in ("modelIdentifier", "needsExecutionTool")},
        },
    )
    sf = ET.SubElement(cs, "SourceFiles")
    for f in c_units(model, 2):
        ET.SubElement(sf, "File", {"name": f})
    _unit_definitions(root, _units(model, vars_))
    lc = ET.SubElement(root, "LogCategories")
    for name, desc in LOG_CATEGORIES:
        ET.SubElement(lc, "Category", {"name": name, "description": desc})
    _default_experiment(root, model)
    va = ET.SubElement(root, "VendorAnnotations")
    tool = ET.SubElement(va, "Tool", {"name": "bevelrotor"})
    prov = ET.SubElement(tool, "Provenance")
    for k, v in _provenance(model):
        ET.SubElement(prov, "Entry", {"key": k, "value": v})

    mv = ET.SubElement(root, "ModelVariables")
    for v in vars_:
        attrs = {"name": v["name"], "valueReference": str(v["vr"])}
        if v["description"]:
            attrs["description"] = v["description"]
        attrs.update(_causality(model, v))
        typ = {}
        start = _start_of(model, v)
        if start is not None:
            typ["start"] = start
        if v["kind"] == "derivative":
            typ["derivative"] = str(by_kind["state"][v["index"]]["mv_index"])
        if v["unit"] and v["kind"] != "src_on_orbit":
            typ["unit"] = v["unit"]
        if v["kind"] == "state":
            typ["nominal"] = num(model.nominals[v["index"]])
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        ET.SubElement(sv, "Boolean" if v["kind"] == "src_on_orbit" else "Real", typ)

    ms = ET.SubElement(root, "ModelStructure")
    out_deps, der_deps = _structure_dependencies(model, by_kind, "mv_index")
    if model.ny:
        el = ET.SubElement(ms, "Outputs")
        for i in sorted(range(model.ny), key=lambda i: by_kind["output"][i]["mv_index"]):
            ET.SubElement(el, "Unknown", {"index": str(by_kind["output"][i]["mv_index"]), **out_deps[i]})
    if model.nx:
        el = ET.SubElement(ms, "Derivatives")
        for i in range(model.nx):  # in state order: defines the continuous-state vector
            ET.SubElement(el, "Unknown", {"index": str(by_kind["derivative"][i]["mv_index"]), **der_deps[i]})
    initial = _initial_unknowns(model, by_kind, out_deps, der_deps, key="mv_index")
    if initial:
        el = ET.SubElement(ms, "InitialUnknowns")
        for idx, d in sorted(initial, key=lambda t: t[0]):
            ET.SubElement(el, "Unknown", {"index": str(idx), **d})
    return _finish(root)


def _initial_unknowns(model, by_kind, out_deps, der_deps, key):
    """(index or vr, dependency attributes) of every InitialUnknown.

    With a built-in source the states are initial="approx" unknowns themselves (the orbit start
    depends on the source parameters), so nothing depends only on the knowns any more: no
    dependency list is given (= depends on all knowns)."""
    approx = model.source is not None
    initial = []
    for i in range(model.ny):
        initial.append((by_kind["output"][i][key], {} if approx else out_deps[i]))
    for i in range(model.nx):
        # a scheduled model's derivatives also depend on its parameters: no list (= all knowns)
        initial.append((by_kind["derivative"][i][key], {} if approx or model.schedule is not None else der_deps[i]))
        if approx:
            initial.append((by_kind["state"][i][key], {}))
    for i in range(len(model.constants)):
        initial.append((by_kind["constant"][i][key], {"dependencies": "", "dependenciesKind": ""}))
    return initial


# --------------------------------------------------------------------------------------------
# FMI 3.0


def _render_fmi3(model: LinearModel, guid: str) -> str:
    vars_ = variables(model)
    by_kind = _by_kind(vars_)
    t_vr = fmi3_time_vr(model)
    if "time" in {v["name"] for v in vars_}:
        raise BevelRotorError("variable name 'time': reserved for FMI 3.0's independent variable")
    convention = "structured" if all(_structured_ok(v["name"]) for v in vars_) else "flat"
    root = ET.Element(
        "fmiModelDescription",
        {
            "fmiVersion": "3.0",
            "modelName": model.name,
            "instantiationToken": guid,
            "description": model.description,
            "generationTool": f"bevelrotor.export.fmu {__version__}",
            "variableNamingConvention": convention,
        },
    )
    common = {
        "modelIdentifier": model.name,
        "canGetAndSetFMUState": "true",
        "canSerializeFMUState": "true",
        "providesDirectionalDerivatives": "false" if model.schedule is not None else "true",
    }
    ET.SubElement(root, "ModelExchange", {**common, "needsCompletedIntegratorStep": "false"})
    ET.SubElement(
        root,
        "CoSimulation",
        {
            **common,
            "canHandleVariableCommunicationStepSize": "true",
            "maxOutputDerivativeOrder": "0",
            "hasEventMode": "false",
        },
    )
    _unit_definitions(root, sorted(set(_units(model, vars_)) | {"s"}))  # "s": unit of time
    lc = ET.SubElement(root, "LogCategories")
    for name, desc in LOG_CATEGORIES:
        ET.SubElement(lc, "Category", {"name": name, "description": desc})
    _default_experiment(root, model)

    mv = ET.SubElement(root, "ModelVariables")
    ET.SubElement(
        mv,
        "Float64",
        {
            "name": "time",
            "valueReference": str(t_vr),
            "causality": "independent",
            "variability": "continuous",
            "description": "simulation time",
            "unit": "s",
        },
    )
    for v in vars_:
        attrs = {"name": v["name"], "valueReference": str(v["vr"])}
        if v["description"]:
            attrs["description"] = v["description"]
        attrs.update(_causality(model, v))
        if v["unit"] and v["kind"] != "src_on_orbit":
            attrs["unit"] = v["unit"]
        if v["kind"] == "state":
            attrs["nominal"] = num(model.nominals[v["index"]])
        if v["kind"] == "derivative":
            attrs["derivative"] = str(by_kind["state"][v["index"]]["vr"])
        start = _start_of(model, v)
        if start is not None:
            attrs["start"] = start
        ET.SubElement(mv, "Boolean" if v["kind"] == "src_on_orbit" else "Float64", attrs)

    ms = ET.SubElement(root, "ModelStructure")
    out_deps, der_deps = _structure_dependencies(model, by_kind, "vr", time_ref=t_vr)
    for i in sorted(range(model.ny), key=lambda i: by_kind["output"][i]["vr"]):
        ET.SubElement(ms, "Output", {"valueReference": str(by_kind["output"][i]["vr"]), **out_deps[i]})
    for i in range(model.nx):  # in state order: defines the continuous-state vector
        ET.SubElement(
            ms, "ContinuousStateDerivative", {"valueReference": str(by_kind["derivative"][i]["vr"]), **der_deps[i]}
        )
    for vr, d in sorted(_initial_unknowns(model, by_kind, out_deps, der_deps, key="vr"), key=lambda t: t[0]):
        ET.SubElement(ms, "InitialUnknown", {"valueReference": str(vr), **d})

    ann = ET.SubElement(root, "Annotations")
    a = ET.SubElement(ann, "Annotation", {"type": "org.bevelrotor.provenance"})
    for k, v in _provenance(model):
        ET.SubElement(a, "Entry", {"key": k, "value": v})
    return _finish(root)


def render_model_description(model: LinearModel, guid: str, fmi_version: int = 2) -> str:
    """The ``modelDescription.xml`` of ``model`` for FMI ``fmi_version`` (2 or 3), as a string."""
    if fmi_version == 2:
        return _render_fmi2(model, guid)
    if fmi_version == 3:
        return _render_fmi3(model, guid)
    raise BevelRotorError(f"fmi_version {fmi_version!r}: choose 2 or 3")


def render_build_description(model: LinearModel, fmi_version: int = 2) -> str:
    """``sources/buildDescription.xml`` (FMI 3.0 build-description format, read for both versions)."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    bc = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": model.name})
    sfs = ET.SubElement(bc, "SourceFileSet", {"language": "C99"})
    for f in c_units(model, fmi_version):
        ET.SubElement(sfs, "SourceFile", {"name": f})
    return _finish(root)

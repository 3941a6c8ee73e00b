"""Native FMI 2.0 FMU (Model Exchange and Co-Simulation in one binary) for a :class:`LinearModel`.

Everything model specific is generated from the one :class:`~bevelrotor.export.description.LinearModel`:

* ``modelDescription.xml`` (variables in :meth:`LinearModel.value_references` order, units,
  model structure with sparsity-exact dependencies, GUID),
* ``sources/model_data.h`` (n, m, p, A, B, C, D, x0, value-reference table, names, GUID),

and compiled together with the hand-written, model-independent C99 glue in
``fmu_build/src`` (``fmi2_glue.c``, ``br_linalg.c``/``.h``) against the FMI 2.0 headers that ship
with fmpy (``fmpy/c-code``).  The Co-Simulation ``fmi2DoStep`` is exact for the linear system
(matrix exponential of the augmented matrix, zero- or first-order hold), see
``fmu_build/README.md``.

Public API
----------
``build_fmu(model, out_path, *, sanitize=False, keep_dir=None) -> Path``
``build_driver(build_dir, *, sanitize=True, out=None) -> Path`` (C test driver, see README)
``model_guid(model)``, ``render_model_description(model)``, ``render_model_data_header(model)``
``fmu_build_root()``, ``fmi2_header_dir()``
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np

from bevelrotor import BevelRotorError, __version__
from bevelrotor.export.description import LinearModel

__all__ = [
    "build_fmu",
    "build_driver",
    "model_guid",
    "render_model_description",
    "render_model_data_header",
    "render_build_description",
    "fmu_build_root",
    "fmi2_header_dir",
    "FMI2_HEADERS",
    "GLUE_SOURCES",
    "CFLAGS",
    "SANITIZE_FLAGS",
]

#: hand-written, model-independent sources copied from ``fmu_build/src`` into ``sources/``
GLUE_SOURCES = ("fmi2_glue.c", "br_linalg.c", "br_linalg.h")
#: translation units (in build order)
C_UNITS = ("fmi2_glue.c", "br_linalg.c")
#: FMI 2.0 headers taken from fmpy's ``c-code`` folder
FMI2_HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-fPIC", "-shared")
SANITIZE_FLAGS = (
    "-fsanitize=address,undefined",
    "-fno-omit-frame-pointer",
    "-fno-sanitize-recover=all",
    "-g",
)

# value-reference kinds as written into model_data.h (must match nothing by hand: the glue only
# uses the BR_VR_* macros defined in the generated header)
_VR_KINDS = {"none": 0, "input": 1, "output": 2, "state": 3, "derivative": 4}

_LOG_CATEGORIES = (
    ("logStatusError", "Errors (always reported)"),
    ("logStatusWarning", "Warnings (always reported)"),
    ("logCalls", "Debug trace, e.g. recomputation of the transition matrices"),
)


# --------------------------------------------------------------------------------------------
# locations


def fmu_build_root() -> Path:
    """The ``fmu_build`` folder (hand-written C sources, C test driver, bench program).

    Taken from ``$BEVELROTOR_FMU_BUILD`` if set, else the repository checkout this package lives
    in (editable install).
    """
    env = os.environ.get("BEVELROTOR_FMU_BUILD")
    if env:
        root = Path(env)
    else:
        root = Path(__file__).resolve().parents[3] / "fmu_build"
    if not (root / "src" / "fmi2_glue.c").is_file():
        raise BevelRotorError(
            f"fmu_build: C sources not found under {root} (set BEVELROTOR_FMU_BUILD to the "
            "fmu_build folder of a bevelrotor checkout)"
        )
    return root


def fmi2_header_dir() -> Path:
    """fmpy's folder of FMI headers (``fmpy/c-code``); nothing is downloaded."""
    import fmpy

    d = Path(os.path.dirname(fmpy.__file__)) / "c-code"
    missing = [h for h in FMI2_HEADERS if not (d / h).is_file()]
    if missing:
        raise BevelRotorError(f"fmpy c-code: FMI 2.0 headers {missing} not found in {d}")
    return d


def _platform() -> tuple[str, str]:
    import fmpy

    return fmpy.platform, fmpy.sharedLibraryExtension


# --------------------------------------------------------------------------------------------
# formatting helpers


def _num(v) -> str:
    """Full-precision (round-trip) decimal for XML and C; never ``np.float64(...)``."""
    f = float(v)
    if not np.isfinite(f):
        raise BevelRotorError(f"cannot write non-finite number {f!r}")
    s = repr(f)
    # repr is the shortest string that round-trips; check it (17 significant digits at most)
    assert float(s) == f
    return s


def _c_string(s: str) -> str:
    out = ['"']
    for ch in s:
        o = ord(ch)
        if ch == "\\":
            out.append("\\\\")
        elif ch == '"':
            out.append('\\"')
        elif ch == "?":
            out.append("\\?")  # no trigraphs in -std=c99
        elif 32 <= o < 127:
            out.append(ch)
        else:
            for b in ch.encode("utf-8"):
                out.append(f"\\{b:03o}")
    out.append('"')
    return "".join(out)


def _c_comment(s: str) -> str:
    return re.sub(r"[^\x20-\x7e]", "?", s).replace("*/", "* /").replace("/*", "/ *")


def _c_array(ctype: str, name: str, values: list[str], per_line: int = 4, comment: str = "") -> str:
    if not values:
        values = ["0"]  # C99 has no zero-length arrays; the glue never reads the pad
        comment = (comment + " " if comment else "") + "(empty, padded)"
    lines = [f"/* {comment} */"] if comment else []
    lines.append(f"static const {ctype} {name}[{len(values)}] = {{")
    for k in range(0, len(values), per_line):
        lines.append("    " + ", ".join(values[k : k + per_line]) + ",")
    lines.append("};")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# model tables


def _variables(model: LinearModel) -> list[dict]:
    """ModelVariables in value-reference order, with kind and matrix index."""
    refs = model.value_references()
    entries = []
    for i, p in enumerate(model.inputs):
        entries.append(dict(name=p.name, kind="input", index=i, unit=p.unit, description=p.description))
    for i, p in enumerate(model.outputs):
        entries.append(dict(name=p.name, kind="output", index=i, unit=p.unit, description=p.description))
    for i, s in enumerate(model.state_names):
        entries.append(dict(name=s, kind="state", index=i, unit="", description=f"state {i + 1}"))
    for i, s in enumerate(model.state_names):
        entries.append(
            dict(name=f"der({s})", kind="derivative", index=i, unit="", description=f"d/dt {s}")
        )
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
        e["mv_index"] = k + 1  # 1-based index in ModelVariables
    return entries


def _glue_digest() -> str:
    h = hashlib.sha256()
    src = fmu_build_root() / "src"
    for name in GLUE_SOURCES:
        h.update(name.encode())
        h.update((src / name).read_bytes())
    return h.hexdigest()


def model_guid(model: LinearModel) -> str:
    """GUID = hash of the model content (+ generator version and glue sources).

    Any change of a matrix entry (bit-exact), x0, a name, unit, description or the meta data gives a
    new GUID, so a stale binary can never be loaded against a new modelDescription.xml.
    """
    model.validate()
    content = {
        "generator": f"bevelrotor.export.fmu {__version__}",
        "glue": _glue_digest(),
        "name": model.name,
        "description": model.description,
        "A": [float(v).hex() for v in model.A.ravel()],
        "B": [float(v).hex() for v in model.B.ravel()],
        "C": [float(v).hex() for v in model.C.ravel()],
        "D": [float(v).hex() for v in model.D.ravel()],
        "shape": [model.nx, model.nu, model.ny],
        "x0": [float(v).hex() for v in model.x0],
        "inputs": [[p.name, p.unit, p.description] for p in model.inputs],
        "outputs": [[p.name, p.unit, p.description] for p in model.outputs],
        "states": list(model.state_names),
        "refs": sorted(model.value_references().items()),
        "meta": sorted((str(k), repr(v)) for k, v in model.meta.items()),
    }
    digest = hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()
    return "{%s-%s-%s-%s-%s}" % (digest[:8], digest[8:12], digest[12:16], digest[16:20], digest[20:32])


# --------------------------------------------------------------------------------------------
# units

_SI_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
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
    "N": (1.0, {"kg": 1, "m": 1, "s": -2}),
    "Pa": (1.0, {"kg": 1, "m": -1, "s": -2}),
    "J": (1.0, {"kg": 1, "m": 2, "s": -2}),
    "W": (1.0, {"kg": 1, "m": 2, "s": -3}),
    "Hz": (1.0, {"s": -1}),
    "V": (1.0, {"kg": 1, "m": 2, "s": -3, "A": -1}),
}


def _base_unit(unit: str) -> tuple[float, dict[str, int]] | None:
    """Parse a Modelica unit string ("N.m", "rad/s", "kg.m2", "N.s/m", "m/s2", "1") into SI base
    exponents; None if it uses symbols not known here (the Unit is then declared without BaseUnit)."""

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
    num = factors(parts[0])
    if num is None:
        return None
    fac, exps = num
    if len(parts) == 2:
        den = factors(parts[1])
        if den is None:
            return None
        fac /= den[0]
        for k, v in den[1].items():
            exps[k] = exps.get(k, 0) - v
    return fac, {k: v for k, v in exps.items() if v != 0}


# --------------------------------------------------------------------------------------------
# generated files


def _structured_ok(name: str) -> bool:
    ident = r"[A-Za-z_][A-Za-z0-9_]*(\[\d+(,\d+)*\])?"
    return re.fullmatch(rf"(der\()?{ident}(\.{ident})*\)?", name) is not None and (
        name.startswith("der(") == name.endswith(")")
    )


def render_model_description(model: LinearModel, guid: str | None = None) -> str:
    """The FMI 2.0 ``modelDescription.xml`` for ``model`` (string)."""
    guid = guid or model_guid(model)
    variables = _variables(model)
    by_kind = {k: {} for k in _VR_KINDS}
    for v in variables:
        by_kind[v["kind"]][v["index"]] = v

    convention = "structured" if all(_structured_ok(v["name"]) for v in variables) else "flat"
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
    sources = [f for f in C_UNITS]
    common = {
        "modelIdentifier": model.name,
        "needsExecutionTool": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canNotUseMemoryManagementFunctions": "false",
        "canGetAndSetFMUstate": "true",
        "canSerializeFMUstate": "true",
        "providesDirectionalDerivative": "false",
    }
    me = ET.SubElement(root, "ModelExchange", {**common, "completedIntegratorStepNotNeeded": "true"})
    sf = ET.SubElement(me, "SourceFiles")
    for f in sources:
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
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "false",
            "canGetAndSetFMUstate": "true",
            "canSerializeFMUstate": "true",
            "providesDirectionalDerivative": "false",
        },
    )
    sf = ET.SubElement(cs, "SourceFiles")
    for f in sources:
        ET.SubElement(sf, "File", {"name": f})

    units = sorted({v["unit"] for v in variables if v["unit"]})
    if units:
        ud = ET.SubElement(root, "UnitDefinitions")
        for u in units:
            el = ET.SubElement(ud, "Unit", {"name": u})
            parsed = _base_unit(u)
            if parsed is not None:
                fac, exps = parsed
                attrs = {k: str(exps[k]) for k in _SI_BASE if k in exps}
                if fac != 1.0:
                    attrs["factor"] = _num(fac)
                ET.SubElement(el, "BaseUnit", attrs)

    lc = ET.SubElement(root, "LogCategories")
    for name, desc in _LOG_CATEGORIES:
        ET.SubElement(lc, "Category", {"name": name, "description": desc})

    va = ET.SubElement(root, "VendorAnnotations")
    tool = ET.SubElement(va, "Tool", {"name": "bevelrotor"})
    prov = ET.SubElement(tool, "Provenance")
    ET.SubElement(prov, "Entry", {"key": "generator", "value": f"bevelrotor.export.fmu {__version__}"})
    ET.SubElement(prov, "Entry", {"key": "shape", "value": f"nx={model.nx} nu={model.nu} ny={model.ny}"})
    for k, v in sorted(model.meta.items(), key=lambda kv: str(kv[0])):
        ET.SubElement(prov, "Entry", {"key": str(k), "value": str(v)})

    mv = ET.SubElement(root, "ModelVariables")
    for v in variables:
        attrs = {"name": v["name"], "valueReference": str(v["vr"])}
        if v["description"]:
            attrs["description"] = v["description"]
        real = {}
        if v["kind"] == "input":
            attrs.update(causality="input", variability="continuous")
            real["start"] = "0.0"
        elif v["kind"] == "output":
            attrs.update(causality="output", variability="continuous", initial="calculated")
        elif v["kind"] == "state":
            attrs.update(causality="local", variability="continuous", initial="exact")
            real["start"] = _num(model.x0[v["index"]])
        else:
            attrs.update(causality="local", variability="continuous", initial="calculated")
            real["derivative"] = str(by_kind["state"][v["index"]]["mv_index"])
        if v["unit"]:
            real["unit"] = v["unit"]
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        ET.SubElement(sv, "Real", real)

    def deps(row_x: np.ndarray, row_u: np.ndarray) -> dict:
        idx = [by_kind["state"][j]["mv_index"] for j in np.flatnonzero(row_x)]
        idx += [by_kind["input"][k]["mv_index"] for k in np.flatnonzero(row_u)]
        idx.sort()
        return {
            "dependencies": " ".join(str(i) for i in idx),
            "dependenciesKind": " ".join("constant" for _ in idx),
        }

    ms = ET.SubElement(root, "ModelStructure")
    out_deps = {i: deps(model.C[i], model.D[i]) for i in range(model.ny)}
    der_deps = {i: deps(model.A[i], model.B[i]) for i in range(model.nx)}
    if model.ny:
        el = ET.SubElement(ms, "Outputs")
        for i in sorted(range(model.ny), key=lambda i: by_kind["output"][i]["mv_index"]):
            ET.SubElement(el, "Unknown", {"index": str(by_kind["output"][i]["mv_index"]), **out_deps[i]})
    if model.nx:
        el = ET.SubElement(ms, "Derivatives")
        for i in range(model.nx):  # in state order: defines the continuous-state vector
            ET.SubElement(
                el, "Unknown", {"index": str(by_kind["derivative"][i]["mv_index"]), **der_deps[i]}
            )
    initial = [(by_kind["output"][i]["mv_index"], out_deps[i]) for i in range(model.ny)]
    initial += [(by_kind["derivative"][i]["mv_index"], der_deps[i]) for i in range(model.nx)]
    if initial:
        el = ET.SubElement(ms, "InitialUnknowns")
        for idx, d in sorted(initial, key=lambda t: t[0]):
            ET.SubElement(el, "Unknown", {"index": str(idx), **d})

    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def render_model_data_header(model: LinearModel, guid: str | None = None) -> str:
    """The generated C header ``model_data.h`` (all model data the glue needs)."""
    guid = guid or model_guid(model)
    variables = _variables(model)
    nvr = max((v["vr"] for v in variables), default=-1) + 1
    kind = ["BR_VR_NONE"] * nvr
    index = ["0u"] * nvr
    names = ['"?"'] * nvr
    for v in variables:
        kind[v["vr"]] = "BR_VR_" + v["kind"].upper()
        index[v["vr"]] = f"{v['index']}u"
        names[v["vr"]] = _c_string(v["name"])

    def mat(name, M, what):
        vals = [_num(x) for x in np.asarray(M, dtype=float).ravel()]
        return _c_array("double", name, vals, 4, what)

    lines = [
        "/* model_data.h - GENERATED by bevelrotor.export.fmu from one LinearModel; do not edit.",
        f" * model {_c_comment(model.name)}: {_c_comment(model.description)}",
        f" * nx = {model.nx}, nu = {model.nu}, ny = {model.ny}",
        " * dx/dt = A x + B u, y = C x + D u; matrices row-major. */",
        "#ifndef MODEL_DATA_H",
        "#define MODEL_DATA_H",
        "",
        f"#define MODEL_IDENTIFIER_STRING {_c_string(model.name)}",
        f"#define MODEL_GUID {_c_string(guid)}",
        f"#define MODEL_NX {model.nx}",
        f"#define MODEL_NU {model.nu}",
        f"#define MODEL_NY {model.ny}",
        f"#define MODEL_NVR {nvr}",
        "",
    ]
    for k, v in _VR_KINDS.items():
        lines.append(f"#define BR_VR_{k.upper()} {v}")
    lines += [
        "",
        mat("MODEL_A", model.A, f"A ({model.nx} x {model.nx})"),
        mat("MODEL_B", model.B, f"B ({model.nx} x {model.nu})"),
        mat("MODEL_C", model.C, f"C ({model.ny} x {model.nx})"),
        mat("MODEL_D", model.D, f"D ({model.ny} x {model.nu})"),
        mat("MODEL_X0", model.x0, f"x0 ({model.nx})"),
        "",
        "/* value-reference table (from LinearModel.value_references()), indexed by vr */",
        _c_array("unsigned char", "MODEL_VR_KIND", kind, 4),
        _c_array("unsigned int", "MODEL_VR_INDEX", index, 8),
        _c_array("char *const", "MODEL_VR_NAME", names, 4),
        "",
        "#endif /* MODEL_DATA_H */",
        "",
    ]
    return "\n".join(lines)


def render_build_description(model: LinearModel) -> str:
    """``sources/buildDescription.xml`` (FMI 3.0 build-description format, for tools reading it)."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    bc = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": model.name})
    sfs = ET.SubElement(bc, "SourceFileSet", {"language": "C99"})
    for f in C_UNITS:
        ET.SubElement(sfs, "SourceFile", {"name": f})
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


# --------------------------------------------------------------------------------------------
# compile and package


def _compiler() -> str:
    cc = os.environ.get("CC", "gcc")
    if shutil.which(cc) is None:
        raise BevelRotorError(f"C compiler {cc!r} not found (set CC or install gcc)")
    return cc


def _run(cmd: list[str], what: str) -> None:
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise BevelRotorError(
            f"{what} failed (exit {proc.returncode}):\n  {' '.join(cmd)}\n{proc.stdout}{proc.stderr}"
        )


def _stage(model: LinearModel, build_dir: Path, guid: str) -> Path:
    """Write modelDescription.xml and sources/ (all sources and headers) into build_dir."""
    src = fmu_build_root() / "src"
    hdr = fmi2_header_dir()
    sources = build_dir / "sources"
    sources.mkdir(parents=True, exist_ok=True)
    for name in GLUE_SOURCES:
        shutil.copyfile(src / name, sources / name)
    for name in FMI2_HEADERS:
        shutil.copyfile(hdr / name, sources / name)
    (sources / "model_data.h").write_text(render_model_data_header(model, guid))
    (sources / "buildDescription.xml").write_text(render_build_description(model))
    (build_dir / "modelDescription.xml").write_text(render_model_description(model, guid))
    return sources


def build_fmu(
    model: LinearModel,
    out_path,
    *,
    sanitize: bool = False,
    keep_dir=None,
) -> Path:
    """Generate, compile and zip a native FMI 2.0 FMU (ME + CS) for ``model``.

    Parameters
    ----------
    model : LinearModel
        The model; all generated files come from it.
    out_path : path-like
        The ``.fmu`` file to write (parent folders are created).
    sanitize : bool
        Compile with ``-fsanitize=address,undefined`` (such an FMU can only be loaded into a
        process that has the ASan runtime, e.g. the C test driver from :func:`build_driver`).
    keep_dir : path-like, optional
        Build in this folder and keep it (``modelDescription.xml``, ``sources/``,
        ``binaries/<platform>/``); default: a temporary folder.

    Returns
    -------
    Path of the FMU.
    """
    model.validate()
    out_path = Path(out_path)
    cc = _compiler()
    platform, ext = _platform()
    guid = model_guid(model)
    tmp = None
    if keep_dir is None:
        tmp = tempfile.TemporaryDirectory(prefix="bevelrotor_fmu_")
        build_dir = Path(tmp.name)
    else:
        build_dir = Path(keep_dir)
        if (build_dir / "binaries").exists():
            shutil.rmtree(build_dir / "binaries")
        if (build_dir / "sources").exists():
            shutil.rmtree(build_dir / "sources")
        build_dir.mkdir(parents=True, exist_ok=True)
    try:
        sources = _stage(model, build_dir, guid)
        bindir = build_dir / "binaries" / platform
        bindir.mkdir(parents=True, exist_ok=True)
        lib = bindir / f"{model.name}{ext}"
        cmd = [cc, *CFLAGS]
        if sanitize:
            cmd += list(SANITIZE_FLAGS)
        else:
            cmd += ["-Wl,-z,defs"]  # every symbol resolved at link time (no hidden libm needs)
        cmd += ["-I", str(fmi2_header_dir()), "-I", str(sources)]
        cmd += [str(sources / u) for u in C_UNITS]
        cmd += ["-o", str(lib), "-lm"]
        _run(cmd, f"compiling FMU {model.name}")

        out_path.parent.mkdir(parents=True, exist_ok=True)
        files = [build_dir / "modelDescription.xml", lib] + sorted(sources.iterdir())
        tmp_zip = out_path.with_name(out_path.name + ".part")
        with zipfile.ZipFile(tmp_zip, "w", zipfile.ZIP_DEFLATED) as zf:
            for f in files:
                zf.write(f, f.relative_to(build_dir).as_posix())
        os.replace(tmp_zip, out_path)
    finally:
        if tmp is not None:
            tmp.cleanup()
    return out_path


def build_driver(build_dir, *, sanitize: bool = True, out=None) -> Path:
    """Compile the C test driver ``fmu_build/tests/driver.c`` against a kept FMU build folder.

    ``build_dir`` is the ``keep_dir`` of :func:`build_fmu` (the driver includes its
    ``sources/model_data.h``).  Run the driver as ``driver <path to the FMU .so>``; it exits
    nonzero on the first failed check.  With ``sanitize`` the driver is built with ASan+UBSan,
    which is required to load a sanitized FMU binary.
    """
    build_dir = Path(build_dir)
    sources = build_dir / "sources"
    if not (sources / "model_data.h").is_file():
        raise BevelRotorError(f"{sources}: no model_data.h (build the FMU with keep_dir first)")
    driver_src = fmu_build_root() / "tests" / "driver.c"
    out = Path(out) if out is not None else build_dir / ("driver_asan" if sanitize else "driver")
    cmd = [_compiler(), "-std=c99", "-O0", "-g", "-Wall", "-Wextra", "-Werror", "-Wno-type-limits"]
    if sanitize:
        cmd += list(SANITIZE_FLAGS)
    cmd += ["-I", str(fmi2_header_dir()), "-I", str(sources), str(driver_src), "-o", str(out), "-ldl"]
    _run(cmd, "compiling the C test driver")
    return out


# --------------------------------------------------------------------------------------------
# command line: python -m bevelrotor.export.fmu


def main(argv=None) -> int:
    from bevelrotor.export.description import demo_model

    ap = argparse.ArgumentParser(prog="python -m bevelrotor.export.fmu", description=__doc__.split("\n")[0])
    ap.add_argument("out", help="FMU file to write")
    ap.add_argument("--nx", type=int, default=6)
    ap.add_argument("--nu", type=int, default=2)
    ap.add_argument("--ny", type=int, default=3)
    ap.add_argument("--sanitize", action="store_true", help="ASan+UBSan build")
    ap.add_argument("--keep-dir", help="keep the build folder here")
    ap.add_argument("--driver", action="store_true", help="also build and run the C test driver (needs --keep-dir)")
    args = ap.parse_args(argv)
    model = demo_model(nx=args.nx, nu=args.nu, ny=args.ny)
    try:
        path = build_fmu(model, args.out, sanitize=args.sanitize, keep_dir=args.keep_dir)
        print(f"wrote {path} (GUID {model_guid(model)})")
        if args.driver:
            if not args.keep_dir:
                raise BevelRotorError("--driver needs --keep-dir")
            platform, ext = _platform()
            drv = build_driver(args.keep_dir, sanitize=args.sanitize)
            lib = Path(args.keep_dir) / "binaries" / platform / f"{model.name}{ext}"
            env = dict(os.environ)
            env.setdefault("ASAN_OPTIONS", "detect_leaks=1")
            rc = subprocess.run([str(drv), str(lib)], env=env).returncode
            print(f"driver exit code {rc}")
            return rc
    except BevelRotorError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

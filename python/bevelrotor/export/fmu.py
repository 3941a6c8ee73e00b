"""Native FMU (FMI 2.0 or FMI 3.0, Model Exchange and Co-Simulation in one binary) for a
:class:`LinearModel`.

Everything model specific is generated from the one :class:`~bevelrotor.export.description.LinearModel`:

* ``modelDescription.xml`` (:mod:`bevelrotor.export.fmi_xml`: variables in
  :meth:`LinearModel.value_references` order, units, nominals, constants, source parameters,
  DefaultExperiment, model structure with sparsity-exact dependencies, GUID),
* ``sources/model_data.h`` (n, m, p, A, B, C, D, x0, nominals, constants, source, value-reference
  table, names, GUID),

and compiled together with the hand-written, model-independent C99 core ``br_model.c`` (model
equations, exact Co-Simulation step incl. the built-in sine source, orbit start, directional
derivatives, FMU state) and one thin API layer, ``fmi2_glue.c`` or ``fmi3_glue.c``, against the FMI
headers that ship with fmpy (``fmpy/c-code``).  See ``fmu_build/README.md``.

Public API
----------
``build_fmu(model, out_path, *, sanitize=False, keep_dir=None, fmi_version=2) -> Path``
``build_driver(build_dir, *, sanitize=True, out=None) -> Path`` (C test driver, see README)
``build_pair_driver(out, *, sanitize=True) -> Path`` (two-model state/instance isolation driver)
``model_guid(model, fmi_version=2)``, ``render_model_description(model, guid=None, fmi_version=2)``,
``render_model_data_header(model, guid=None, fmi_version=2)``, ``fmu_build_root()``, ``fmi2_header_dir()``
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
import zipfile
from pathlib import Path

import numpy as np

from bevelrotor import BevelRotorError, __version__
from bevelrotor.export import fmi_xml
from bevelrotor.export.description import LinearModel
from bevelrotor.export.fmi_xml import C_UNITS, VR_KINDS, c_units, fmi3_time_vr, render_build_description
from bevelrotor.export.fmi_xml import num as _num

__all__ = [
    "build_fmu",
    "build_driver",
    "build_pair_driver",
    "model_guid",
    "render_model_description",
    "render_model_data_header",
    "render_build_description",
    "fmu_build_root",
    "fmi2_header_dir",
    "FMI2_HEADERS",
    "FMI3_HEADERS",
    "GLUE_SOURCES",
    "C_UNITS",
    "CFLAGS",
    "SANITIZE_FLAGS",
]

#: hand-written, model-independent sources copied from ``fmu_build/src`` into ``sources/``
GLUE_SOURCES = {
    v: (f"fmi{v}_glue.c", "br_model.c", "br_model.h", "br_instance.c", "br_instance.h", "br_linalg.c", "br_linalg.h")
    for v in (2, 3)
}
#: FMI headers taken from fmpy's ``c-code`` folder
FMI2_HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
FMI3_HEADERS = ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h")
_HEADERS = {2: FMI2_HEADERS, 3: FMI3_HEADERS}
CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-fPIC", "-shared")
SANITIZE_FLAGS = (
    "-fsanitize=address,undefined",
    "-fno-omit-frame-pointer",
    "-fno-sanitize-recover=all",
    "-g",
)


def _check_version(fmi_version) -> int:
    if fmi_version not in (2, 3):
        raise BevelRotorError(f"fmi_version {fmi_version!r}: choose 2 or 3")
    return int(fmi_version)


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
    if not (root / "src" / "br_model.c").is_file():
        raise BevelRotorError(
            f"fmu_build: C sources not found under {root} (set BEVELROTOR_FMU_BUILD to the "
            "fmu_build folder of a bevelrotor checkout)"
        )
    return root


def fmi2_header_dir() -> Path:
    """fmpy's folder of FMI headers (``fmpy/c-code``); nothing is downloaded."""
    import fmpy

    d = Path(os.path.dirname(fmpy.__file__)) / "c-code"
    missing = [h for h in FMI2_HEADERS + FMI3_HEADERS if not (d / h).is_file()]
    if missing:
        raise BevelRotorError(f"fmpy c-code: FMI headers {missing} not found in {d}")
    return d


def _platform() -> tuple[str, str]:
    import fmpy

    return fmpy.platform, fmpy.sharedLibraryExtension


# --------------------------------------------------------------------------------------------
# formatting helpers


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


def _sources(model: LinearModel, fmi_version: int) -> tuple:
    """The hand-written sources of ``model``'s FMU (a scheduled model adds ``br_sched.[ch]``, a
    periodic mesh ``br_mesh.[ch]``)."""
    return (
        GLUE_SOURCES[fmi_version]
        + (("br_sched.c", "br_sched.h") if model.schedule is not None else ())
        + (("br_mesh.c", "br_mesh.h") if getattr(model, "mesh", None) is not None else ())
    )


def _glue_digest(fmi_version: int, model: LinearModel | None = None) -> str:
    h = hashlib.sha256()
    src = fmu_build_root() / "src"
    names = GLUE_SOURCES[fmi_version] if model is None else _sources(model, fmi_version)
    for name in names:
        h.update(name.encode())
        h.update((src / name).read_bytes())
    return h.hexdigest()


def model_guid(model: LinearModel, fmi_version: int = 2) -> str:
    """GUID / instantiationToken = hash of the model content (+ FMI version, generator version and
    the C sources).

    Any change of a matrix entry (bit-exact), x0, a nominal, constant, source default, default
    experiment, a name, unit, description or the meta data gives a new GUID, so a stale binary can
    never be loaded against a new modelDescription.xml; the FMI 2.0 and 3.0 FMUs of one model differ.
    """
    model.validate()
    fmi_version = _check_version(fmi_version)
    hx = lambda a: [float(v).hex() for v in np.asarray(a, dtype=float).ravel()]  # noqa: E731
    src = model.source
    de = model.default_experiment
    content = {
        "generator": f"bevelrotor.export.fmu {__version__}",
        "fmi": fmi_version,
        "glue": _glue_digest(fmi_version, model),
        "name": model.name,
        "description": model.description,
        "A": hx(model.A),
        "B": hx(model.B),
        "C": hx(model.C),
        "D": hx(model.D),
        "shape": [model.nx, model.nu, model.ny],
        "x0": hx(model.x0),
        "nominals": hx(model.nominals),
        "inputs": [[p.name, p.unit, p.description] for p in model.inputs],
        "outputs": [[p.name, p.unit, p.description] for p in model.outputs],
        "states": list(model.state_names),
        "constants": [[c.name, float(c.value).hex(), c.unit, c.description] for c in model.constants],
        "source": None
        if src is None
        else [src.input, float(src.amplitude).hex(), float(src.omega).hex(), bool(src.on_orbit)],
        "default_experiment": None if de is None else hx([de.start, de.stop, de.step, de.tolerance]),
        "refs": sorted(model.value_references().items()),
        "meta": sorted((str(k), repr(v)) for k, v in model.meta.items()),
    }
    if model.parameters or model.schedule is not None:
        content["parameters"] = [[c.name, float(c.value).hex(), c.unit, c.description] for c in model.parameters]
        content["input_start"] = hx(model.input_start)
        content["schedule"] = None if model.schedule is None else model.schedule.digest()
    if getattr(model, "mesh", None) is not None:
        content["mesh"] = model.mesh.digest()
    digest = hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()
    return "{%s-%s-%s-%s-%s}" % (digest[:8], digest[8:12], digest[12:16], digest[16:20], digest[20:32])  # noqa: UP031 (the braces of a GUID)


# --------------------------------------------------------------------------------------------
# generated files


def render_model_description(model: LinearModel, guid: str | None = None, fmi_version: int = 2) -> str:
    """The ``modelDescription.xml`` for ``model`` (string), FMI 2.0 or 3.0."""
    fmi_version = _check_version(fmi_version)
    return fmi_xml.render_model_description(model, guid or model_guid(model, fmi_version), fmi_version)


def _mesh_header_lines(mt) -> list[str]:
    """``model_data.h`` lines of a periodic mesh (:class:`bevelrotor.export.mesh_fmu.MeshTable`)."""

    def arr(name, vals, what):
        return _c_array("double", name, [_num(x) for x in np.asarray(vals, float).ravel()] or ["0.0"], 4, what)

    return [
        "/* periodic gear mesh (bevelrotor.export.mesh_fmu): s = -(k - k0) c.x + k e along b */",
        "#define MODEL_MESH 1",
        f"#define MODEL_MESH_NH {len(mt.k) - 1}",
        f"#define MODEL_MESH_OMEGA {_num(mt.omega_m)}",
        f"#define MODEL_MESH_MAX_STEP {_num(mt.max_step)}",
        arr("MODEL_MESH_K", np.column_stack([mt.k.real, mt.k.imag]), "k_m [N/m] (re, im), m = 0..NH"),
        arr("MODEL_MESH_E", np.column_stack([mt.e.real, mt.e.imag]), "e_m [m] (re, im), m = 0..NH"),
        arr("MODEL_MESH_B", mt.b, "b: state column of a unit force along the line of action"),
        arr("MODEL_MESH_C", mt.c, "c: c . x = mesh deflection w . q [m]"),
        arr("MODEL_MESH_Y", mt.ym, "y_m: output column of s"),
        "",
    ]


def render_model_data_header(model: LinearModel, guid: str | None = None, fmi_version: int = 2) -> str:
    """The generated C header ``model_data.h`` (all model data the C core needs)."""
    fmi_version = _check_version(fmi_version)
    guid = guid or model_guid(model, fmi_version)
    variables = fmi_xml.variables(model)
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

    src = model.source
    lines = [
        "/* model_data.h - GENERATED by bevelrotor.export.fmu from one LinearModel; do not edit.",
        f" * model {_c_comment(model.name)}: {_c_comment(model.description)}",
        f" * nx = {model.nx}, nu = {model.nu}, ny = {model.ny}, FMI {fmi_version}.0",
        " * dx/dt = A x + B u_eff, y = C x + D u_eff; matrices row-major. */",
        "#ifndef MODEL_DATA_H",
        "#define MODEL_DATA_H",
        "",
        f"#define MODEL_IDENTIFIER_STRING {_c_string(model.name)}",
        f"#define MODEL_GUID {_c_string(guid)}",
        f"#define MODEL_FMI_VERSION {fmi_version}",
        f"#define MODEL_NX {model.nx}",
        f"#define MODEL_NU {model.nu}",
        f"#define MODEL_NY {model.ny}",
        f"#define MODEL_NVR {nvr}",
        f"#define MODEL_NCONST {len(model.constants)}",
        "/* FMI 3.0 independent variable 'time' (not a variable in FMI 2.0) */",
        f"#define MODEL_VR_TIME {fmi3_time_vr(model)}u",
        "/* built-in source u_eff[MODEL_SRC_INPUT] = u + a sin(w t): defaults of its parameters */",
        f"#define MODEL_HAS_SOURCE {0 if src is None else 1}",
        f"#define MODEL_SRC_INPUT {0 if src is None else model.input_index(src.input)}u",
        f"#define MODEL_SRC_AMPLITUDE {_num(0.0 if src is None else src.amplitude)}",
        f"#define MODEL_SRC_OMEGA {_num(0.0 if src is None else src.omega)}",
        f"#define MODEL_SRC_ON_ORBIT {0 if src is None or not src.on_orbit else 1}",
        "",
    ]
    if model.schedule is not None:
        lines += model.schedule.header_lines(model, guid)
    else:
        lines += ["#define MODEL_SCHED 0", ""]
    if getattr(model, "mesh", None) is not None:
        lines += _mesh_header_lines(model.mesh)
    else:
        lines += ["#define MODEL_MESH 0", ""]
    for k, v in VR_KINDS.items():
        lines.append(f"#define BR_VR_{k.upper()} {v}")
    lines += [
        "",
        mat("MODEL_A", model.A, f"A ({model.nx} x {model.nx})"),
        mat("MODEL_B", model.B, f"B ({model.nx} x {model.nu})"),
        mat("MODEL_C", model.C, f"C ({model.ny} x {model.nx})"),
        mat("MODEL_D", model.D, f"D ({model.ny} x {model.nu})"),
        mat("MODEL_X0", model.x0, f"x0 ({model.nx})"),
        mat("MODEL_NOMINALS", model.nominals, f"state nominals ({model.nx})"),
        mat("MODEL_CONST_VALUE", [c.value for c in model.constants], f"constants ({len(model.constants)})"),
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
        raise BevelRotorError(f"{what} failed (exit {proc.returncode}):\n  {' '.join(cmd)}\n{proc.stdout}{proc.stderr}")


def _stage(model: LinearModel, build_dir: Path, guid: str, fmi_version: int) -> Path:
    """Write modelDescription.xml and sources/ (all sources and headers) into build_dir."""
    src = fmu_build_root() / "src"
    hdr = fmi2_header_dir()
    sources = build_dir / "sources"
    sources.mkdir(parents=True, exist_ok=True)
    for name in _sources(model, fmi_version):
        shutil.copyfile(src / name, sources / name)
    if model.schedule is not None:
        res = build_dir / "resources"
        res.mkdir(parents=True, exist_ok=True)
        model.schedule.write_resource(res, guid)
    for name in _HEADERS[fmi_version]:
        shutil.copyfile(hdr / name, sources / name)
    (sources / "model_data.h").write_text(render_model_data_header(model, guid, fmi_version))
    (sources / "buildDescription.xml").write_text(render_build_description(model, fmi_version))
    (build_dir / "modelDescription.xml").write_text(render_model_description(model, guid, fmi_version))
    return sources


def build_fmu(
    model: LinearModel,
    out_path,
    *,
    sanitize: bool = False,
    keep_dir=None,
    fmi_version: int = 2,
    opt_level: int | None = None,
) -> Path:
    """Generate, compile and zip a native FMU (ME + CS in one binary) for ``model``.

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
    fmi_version : {2, 3}
        FMI 2.0 (``fmi2_glue.c``) or FMI 3.0 (``fmi3_glue.c``); both from the same C core.
    opt_level : {0, 1, 2, 3}, optional
        Optimisation level instead of the default ``-O2`` (tests build sanitized binaries with
        ``0``: about three times faster to compile).

    Returns
    -------
    Path of the FMU.
    """
    fmi_version = _check_version(fmi_version)
    model.validate()
    out_path = Path(out_path)
    cc = _compiler()
    platform, ext = _platform()
    if fmi_version == 3:
        platform = _platform3()
    guid = model_guid(model, fmi_version)
    tmp = None
    if keep_dir is None:
        tmp = tempfile.TemporaryDirectory(prefix="bevelrotor_fmu_")
        build_dir = Path(tmp.name)
    else:
        build_dir = Path(keep_dir)
        if (build_dir / "binaries").exists():
            shutil.rmtree(build_dir / "binaries")
        for sub in ("sources", "resources"):
            if (build_dir / sub).exists():
                shutil.rmtree(build_dir / sub)
        build_dir.mkdir(parents=True, exist_ok=True)
    try:
        sources = _stage(model, build_dir, guid, fmi_version)
        bindir = build_dir / "binaries" / platform
        bindir.mkdir(parents=True, exist_ok=True)
        lib = bindir / f"{model.name}{ext}"
        cmd = [cc, *CFLAGS]
        if opt_level is not None:
            if opt_level not in (0, 1, 2, 3):
                raise BevelRotorError(f"opt_level {opt_level!r}: choose 0, 1, 2 or 3")
            cmd = [f"-O{opt_level}" if c == "-O2" else c for c in cmd]
        if sanitize:
            cmd += list(SANITIZE_FLAGS)
        else:
            cmd += ["-Wl,-z,defs"]  # every symbol resolved at link time (no hidden libm needs)
        cmd += ["-I", str(sources)]
        cmd += [str(sources / u) for u in c_units(model, fmi_version)]
        cmd += ["-o", str(lib), "-lm"]
        _run(cmd, f"compiling FMU {model.name} (FMI {fmi_version}.0)")

        out_path.parent.mkdir(parents=True, exist_ok=True)
        files = [build_dir / "modelDescription.xml", lib] + sorted(sources.iterdir())
        if model.schedule is not None:
            files += sorted((build_dir / "resources").iterdir())
        tmp_zip = out_path.with_name(out_path.name + ".part")
        with zipfile.ZipFile(tmp_zip, "w", zipfile.ZIP_DEFLATED) as zf:
            for f in files:
                zf.write(f, f.relative_to(build_dir).as_posix())
        os.replace(tmp_zip, out_path)
    finally:
        if tmp is not None:
            tmp.cleanup()
    return out_path


def _platform3() -> str:
    """FMI 3.0 platform tuple of this machine (``x86_64-linux``), as fmpy loads it."""
    from fmpy import platform_tuple

    return platform_tuple


def build_driver(build_dir, *, sanitize: bool = True, out=None) -> Path:
    """Compile the C test driver against a kept FMU build folder.

    ``build_dir`` is the ``keep_dir`` of :func:`build_fmu`; the driver includes its
    ``sources/model_data.h`` and is ``fmu_build/tests/driver.c`` (FMI 2.0) or
    ``fmu_build/tests/driver3.c`` (FMI 3.0), chosen from ``MODEL_FMI_VERSION`` in that header.
    Run it as ``driver <path to the FMU .so>``; it exits nonzero if a check failed.  With
    ``sanitize`` the driver is built with ASan+UBSan, which is required to load a sanitized FMU.
    """
    build_dir = Path(build_dir)
    sources = build_dir / "sources"
    header = sources / "model_data.h"
    if not header.is_file():
        raise BevelRotorError(f"{sources}: no model_data.h (build the FMU with keep_dir first)")
    m = re.search(r"#define MODEL_FMI_VERSION (\d)", header.read_text())
    version = int(m.group(1)) if m else 2
    driver_src = fmu_build_root() / "tests" / ("driver.c" if version == 2 else "driver3.c")
    out = Path(out) if out is not None else build_dir / ("driver_asan" if sanitize else "driver")
    cmd = [_compiler(), "-std=c99", "-O0", "-g", "-Wall", "-Wextra", "-Werror", "-Wno-type-limits"]
    if sanitize:
        cmd += list(SANITIZE_FLAGS)
    cmd += ["-I", str(fmi2_header_dir()), "-I", str(sources), str(driver_src), "-o", str(out), "-ldl", "-lm"]
    _run(cmd, "compiling the C test driver")
    return out


def build_pair_driver(out, *, sanitize: bool = True) -> Path:
    """Compile ``fmu_build/tests/driver_pair.c``: the model-independent C driver that loads TWO
    different models' FMU binaries into one process and checks that neither accepts the other's
    states, serialized states or instances (plus garbage blobs, non-finite times, many instances).

    Run it as ``driver_pair <2|3> <libA> <guidA> <libB> <guidB>``; it exits nonzero if a check
    failed.  With ``sanitize`` (default) it is built with ASan+UBSan, as the sanitized FMUs need.
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    src = fmu_build_root() / "tests" / "driver_pair.c"
    cmd = [_compiler(), "-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror"]
    if sanitize:
        cmd += list(SANITIZE_FLAGS)
    cmd += ["-I", str(fmi2_header_dir()), str(src), "-o", str(out), "-ldl"]
    _run(cmd, "compiling the two-model C test driver")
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
    ap.add_argument("--fmi-version", type=int, choices=(2, 3), default=2)
    ap.add_argument(
        "--extras",
        action="store_true",
        help="demo model with constants, built-in source, nominals and a DefaultExperiment",
    )
    args = ap.parse_args(argv)
    model = demo_model(nx=args.nx, nu=args.nu, ny=args.ny, **({"extras": True} if args.extras else {}))
    try:
        path = build_fmu(model, args.out, sanitize=args.sanitize, keep_dir=args.keep_dir, fmi_version=args.fmi_version)
        print(f"wrote {path} (GUID {model_guid(model, args.fmi_version)})")
        if args.driver:
            if not args.keep_dir:
                raise BevelRotorError("--driver needs --keep-dir")
            platform, ext = _platform()
            if args.fmi_version == 3:
                platform = _platform3()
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

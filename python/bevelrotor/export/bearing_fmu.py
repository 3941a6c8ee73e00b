"""Nonlinear journal-bearing FMU (FMI 2.0 or 3.0, Model Exchange and Co-Simulation in one binary):
the short-bearing (Ocvirk) pi-film force of one plain journal bearing of a scenario, for a
co-simulation with a rotor exported with bearing ports (issue 17 part 5).

Interface (:mod:`bevelrotor.export.bearing_xml` lists it):

* inputs ``x``, ``y`` [m], ``vx``, ``vy`` [m/s]: the journal's perturbation from its static
  equilibrium, in the rotor's lateral axes at the bearing node (the axes of the rotor model's x, y
  DOFs there);
* outputs ``Fx``, ``Fy`` [N]: the perturbation film force on the journal,
  ``F(x0 + x, y0 + y, vx, vy) - F(x0, y0, 0, 0)`` (zero at zero input: the static load stays
  balanced inside the linear rotor); ``Fx_total``, ``Fy_total`` [N]: the whole film force;
  ``eccentricity_ratio`` [-];
* fixed parameters ``radius``, ``length``, ``clearance`` [m], ``viscosity`` [Pa s], ``speed``
  [rad/s], ``x0``, ``y0`` [m].

Frames. The project's bearing models work in a load frame (static film force along +y', spin
about +z'; :mod:`bevelrotor.elements.supports`): the force on the rotor is ``Q F'(Q^T p, Q^T v,
Omega)`` with ``Q`` the load frame, mirrored (``Q diag(-1, 1)``) on a rotor spinning about its -z.
The film force is equivariant under rotations and, with the spin reversed, under reflections,
so this is the same film written in the node's axes, ``F(p, v, det(Q) Omega)``: the FMU takes the
equilibrium ``(x0, y0) = Q p0'`` and the signed ``speed = det(Q) Omega`` and evaluates the closed
form of :func:`~bevelrotor.elements.bearings.journal_nonlinear.short_bearing_force` there (both
identities are tested). ``p0'`` is the static equilibrium under the bearing's static load at the
operating speed: :meth:`PlainJournalBearing.static_position` (the linear model's), polished by the
Newton solve on the film force itself (:func:`equilibrium_position`), so that the FMU's static force
balances the load to rounding.

Public API
----------
``build_bearing_fmu(source, node, path, *, speed, fmi_version=2, name=None, sanitize=False, keep_dir=None) -> Path``
``describe_bearing(source, node, speed, name=None) -> BearingDescription``
``journal_nodes(model) -> list``
``build_bearing_driver(build_dir, *, sanitize=True, out=None) -> Path`` (C test driver, ASan+UBSan)
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bevelrotor import BevelRotorError, __version__
from bevelrotor.export import bearing_xml as bx

__all__ = [
    "BearingDescription",
    "build_bearing_driver",
    "build_bearing_fmu",
    "describe_bearing",
    "journal_nodes",
    "bearing_guid",
]

RPM = math.pi / 30.0
MODEL_TEXT = "short bearing (Ocvirk), pi-film (half-Sommerfeld) cavitation, closed form; no contact (e/c < 1)"


@dataclass
class BearingDescription:
    """Everything a bearing FMU is generated from (XML, header, GUID)."""

    name: str
    description: str
    parameters: dict  # name -> value [SI], in bearing_xml.PARAMETERS order
    node: object = None
    model: str = MODEL_TEXT
    meta: dict = field(default_factory=dict)
    load_frame: np.ndarray | None = None  # Q (2x2): columns x', y' in the node's x, y
    spin_speed: float = 0.0  # Omega of the journal [rad/s] (> 0, in the load frame)
    load: float = 0.0  # static load [N]

    def validate(self):
        if list(self.parameters) != list(bx.PARAMETERS):
            raise BevelRotorError(f"bearing FMU parameters {list(self.parameters)}: expected {list(bx.PARAMETERS)}")
        for k, v in self.parameters.items():
            if not math.isfinite(float(v)):
                raise BevelRotorError(f"bearing FMU parameter {k} = {v!r}: not finite")
        for k in ("radius", "length", "clearance", "viscosity"):
            if not self.parameters[k] > 0:
                raise BevelRotorError(f"bearing FMU parameter {k} = {self.parameters[k]!r}: must be > 0")
        if not self.name.isidentifier() or not self.name.isascii():
            raise BevelRotorError(f"bearing FMU name {self.name!r}: must be an ASCII identifier")


# --------------------------------------------------------------------------------------------
# the bearing of a scenario


def _model_of(source):
    """A :class:`RotorTrain` and the scenario's name from a model, a scenario or a scenario path."""
    from bevelrotor.system import RotorTrain

    if hasattr(source, "supports") and hasattr(source, "rotor_speeds"):
        return source, getattr(getattr(source, "train", None), "name", None) or "model"
    if isinstance(source, (str, os.PathLike)):
        from bevelrotor.scenario import load_scenario

        source = load_scenario(source, [])
    if hasattr(source, "train"):
        return RotorTrain(source.train), source.name
    raise BevelRotorError(f"bearing FMU: {type(source).__name__} is not a model, a scenario or a scenario file")


def journal_nodes(model) -> list:
    """Nodes that carry a plain journal bearing (``kind = "journal"``)."""
    return [s.node for s in model.supports if s.kind == "journal"]


def _support(model, node):
    for s in model.supports:
        if s.kind == "journal" and str(s.node) == str(node):
            return s
    have = journal_nodes(model)
    listed = ", ".join(str(n) for n in have) if have else "none"
    there = [s.kind for s in model.supports if str(s.node) == str(node)]
    has = f" (its supports: {', '.join(there)}; tilting pads stay linear)" if there else ""
    raise BevelRotorError(
        f"--bearing-fmu {node}: node {node} has no plain journal bearing{has}; journal bearings at nodes: {listed}"
    )


def describe_bearing(source, node, speed: float, name: str | None = None) -> BearingDescription:
    """The bearing FMU of the plain journal bearing at ``node`` at rotor-1 speed ``speed`` [rad/s].

    Parameters
    ----------
    source : RotorTrain, Scenario or path
        The model (or the scenario it is built from).
    node : node label
        A node with a ``kind = "journal"`` support.
    speed : float
        Rotor-1 speed [rad/s] of the operating point (> 0).
    name : str, optional
        modelIdentifier (default ``Bearing_<scenario>_n<node>_<speed>rpm``).
    """
    from bevelrotor.elements.bearings.journal_nonlinear import ShortBearingFilm
    from bevelrotor.export.ports import ident
    from bevelrotor.export.statespace import speed_tag

    speed = float(speed)
    if not (math.isfinite(speed) and speed > 0):
        raise BevelRotorError(f"--speed {speed / RPM:g} rpm: the bearing FMU needs a speed > 0 (no film at rest)")
    model, scen = _model_of(source)
    s = _support(model, node)
    b = s.bearing
    rs = model.rotor_speeds(speed)
    w = float(s.own_speed(rs))
    load = float(s.load)
    Q = np.asarray(s.load_frame(), dtype=float)
    if model.spin[model.rotor_of(s.node)] < 0:
        Q = Q @ np.diag([-1.0, 1.0])
    where = s.spec.name or s.describe()
    try:
        start = b.static_position(load, w)
        p0 = ShortBearingFilm(b, who=where).equilibrium(load, w, start=start)
        eps, att = b.eccentricity(load, w)
    except BevelRotorError as e:
        raise BevelRotorError(f"{s.where()} at {w / RPM:.6g} rpm: {e}") from None
    det = float(np.sign(np.linalg.det(Q)))
    x0, y0 = (Q @ p0).tolist()
    params = {
        "radius": float(b.radius),
        "length": float(b.length),
        "clearance": float(b.clearance),
        "viscosity": float(b.viscosity),
        "speed": det * w,
        "x0": float(x0),
        "y0": float(y0),
    }
    rpm = speed / RPM
    nm = name or f"Bearing_{ident(scen)}_n{ident(s.node)}_{speed_tag(rpm)}"
    text = (
        f"{where} (node {s.node}) of {scen}: {MODEL_TEXT}. Operating point {rpm:.6g} rpm of rotor 1 "
        f"(journal {w / RPM:.6g} rpm), static load {load:.6g} N, e/c = {eps:.6g}, attitude {math.degrees(att):.4g} deg. "
        "Inputs: perturbation from the static equilibrium in the node's x, y axes; outputs Fx, Fy: perturbation "
        "film force on the journal (zero at zero input)"
    )
    meta = {
        "scenario": scen,
        "node": str(s.node),
        "bearing": where,
        "speed_rpm": float(rpm),
        "journal_speed_rad_s": w,
        "static_load_N": load,
        "eccentricity_ratio": float(eps),
        "attitude_deg": float(math.degrees(att)),
        "load_frame": json.dumps(Q.tolist()),
    }
    desc = BearingDescription(nm, text, params, s.node, meta=meta, load_frame=Q, spin_speed=w, load=load)
    desc.validate()
    return desc


# --------------------------------------------------------------------------------------------
# build


def bearing_guid(desc: BearingDescription, fmi_version: int) -> str:
    """GUID / instantiationToken: a hash of the description, the FMI version and the C sources."""
    from bevelrotor.export.fmu import fmu_build_root

    h = hashlib.sha256()
    for f in bx.SOURCES[fmi_version]:
        h.update(f.encode())
        h.update((fmu_build_root() / "src" / f).read_bytes())
    content = {
        "generator": f"bevelrotor.export.bearing_fmu {__version__}",
        "fmi": fmi_version,
        "sources": h.hexdigest(),
        "name": desc.name,
        "description": desc.description,
        "parameters": [[k, float(v).hex()] for k, v in desc.parameters.items()],
        "variables": [list(v) for v in bx.VARIABLES],
        "meta": sorted((str(k), repr(v)) for k, v in desc.meta.items()),
    }
    d = hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()
    return "{%s-%s-%s-%s-%s}" % (d[:8], d[8:12], d[12:16], d[16:20], d[20:32])  # noqa: UP031 (the braces of a GUID)


def build_bearing_fmu(
    source,
    node,
    path,
    *,
    speed: float | None = None,
    fmi_version: int = 2,
    name: str | None = None,
    sanitize: bool = False,
    keep_dir=None,
) -> Path:
    """Generate, compile and zip the bearing FMU of the journal bearing at ``node``.

    Parameters
    ----------
    source : RotorTrain, Scenario, path or BearingDescription
        The model/scenario (then ``speed`` is required), or a ready description.
    node : node label
        The bearing node (ignored for a description).
    path : path-like
        The ``.fmu`` to write (parent folders created; an existing file is replaced: the CLI
        checks ``--force`` before calling).
    speed : float
        Rotor-1 speed [rad/s] of the operating point.
    fmi_version : {2, 3}
    name : str, optional
        modelIdentifier.
    sanitize : bool
        ASan+UBSan build (loadable only by a process with the ASan runtime, e.g. the C driver).
    keep_dir : path-like, optional
        Build folder to keep (``modelDescription.xml``, ``sources/``, ``binaries/``).

    Returns
    -------
    Path of the FMU.
    """
    from bevelrotor.export import fmu as F

    if fmi_version not in (2, 3):
        raise BevelRotorError(f"fmi_version {fmi_version!r}: choose 2 or 3")
    if isinstance(source, BearingDescription):
        desc = source
        desc.validate()
    else:
        if speed is None:
            raise BevelRotorError("build_bearing_fmu: speed [rad/s] is required (the operating point)")
        desc = describe_bearing(source, node, speed, name)
    guid = bearing_guid(desc, fmi_version)
    out = Path(path)
    cc = F._compiler()
    platform, ext = F._platform()
    if fmi_version == 3:
        platform = F._platform3()
    tmp = tempfile.TemporaryDirectory(prefix="bevelrotor_bearing_fmu_") if keep_dir is None else None
    build_dir = Path(tmp.name) if tmp is not None else Path(keep_dir)
    try:
        for sub in ("binaries", "sources"):
            if (build_dir / sub).exists():
                shutil.rmtree(build_dir / sub)
        src = build_dir / "sources"
        src.mkdir(parents=True, exist_ok=True)
        for f in bx.SOURCES[fmi_version]:
            shutil.copyfile(F.fmu_build_root() / "src" / f, src / f)
        for f in F._HEADERS[fmi_version]:
            shutil.copyfile(F.fmi2_header_dir() / f, src / f)
        (src / "model_data.h").write_text(bx.render_header(desc, guid, fmi_version, F._c_string, F._c_comment))
        (src / "buildDescription.xml").write_text(bx.render_build_description(desc, fmi_version))
        (build_dir / "modelDescription.xml").write_text(bx.render_model_description(desc, guid, fmi_version))
        bindir = build_dir / "binaries" / platform
        bindir.mkdir(parents=True, exist_ok=True)
        lib = bindir / f"{desc.name}{ext}"
        cmd = [cc, *F.CFLAGS, *(F.SANITIZE_FLAGS if sanitize else ("-Wl,-z,defs",)), "-I", str(src)]
        cmd += [str(src / u) for u in bx.C_UNITS[fmi_version]] + ["-o", str(lib), "-lm"]
        F._run(cmd, f"compiling bearing FMU {desc.name} (FMI {fmi_version}.0)")
        out.parent.mkdir(parents=True, exist_ok=True)
        part = out.with_name(out.name + ".part")
        try:
            with zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as zf:
                for item in [build_dir / "modelDescription.xml", lib, *sorted(src.iterdir())]:
                    zf.write(item, item.relative_to(build_dir).as_posix())
            os.replace(part, out)
        finally:
            if part.exists():
                part.unlink()
    finally:
        if tmp is not None:
            tmp.cleanup()
    return out


def build_bearing_driver(build_dir, *, sanitize: bool = True, out=None) -> Path:
    """Compile ``fmu_build/tests/driver_bearing.c`` against a kept bearing-FMU build folder (its
    ``sources/model_data.h`` picks FMI 2.0 or 3.0). Run it as ``driver_bearing <lib>``; it exits
    nonzero if a check failed. With ``sanitize`` (default) it is built with ASan+UBSan, as the
    sanitized FMUs need."""
    from bevelrotor.export import fmu as F

    build_dir = Path(build_dir)
    src = build_dir / "sources"
    if not (src / "model_data.h").is_file() or "MODEL_BEARING 1" not in (src / "model_data.h").read_text():
        raise BevelRotorError(f"{src}: no bearing model_data.h (build the bearing FMU with keep_dir first)")
    out = Path(out) if out is not None else build_dir / ("driver_bearing_asan" if sanitize else "driver_bearing")
    cmd = [F._compiler(), "-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror"]
    if sanitize:
        cmd += list(F.SANITIZE_FLAGS)
    cmd += ["-I", str(F.fmi2_header_dir()), "-I", str(src), "-I", str(F.fmu_build_root() / "tests")]
    cmd += [str(F.fmu_build_root() / "tests" / "driver_bearing.c"), "-o", str(out), "-ldl", "-lm"]
    F._run(cmd, "compiling the bearing C test driver")
    return out

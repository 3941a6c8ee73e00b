"""``export --bearing-ports --ssp``: the rotor FMU and one bearing FMU per plain journal, as SSP 1.0.

The system of :mod:`bevelrotor.cosim.bearing_system` written as a package libcosim and the
project's masters load: ``SystemStructure.ssd`` (same dialect as :mod:`bevelrotor.export.ssp`:
literal ``ssd:``/``ssc:``/``ssv:``/``osp:`` prefixes, the step as ``osp:FixedStepAlgorithm``),
``resources/<Model>.fmu`` and one ``resources/<instance>.ssv`` parameter set per bearing (radius,
length, clearance, viscosity, speed, x0, y0 of :func:`bevelrotor.export.bearing_ports.bearing_parameters`).

The bearing components are the nonlinear bearing FMU (``film="nonlinear"``, built by
:func:`bevelrotor.export.bearing_fmu.build_bearing_fmu`) or their eight-coefficient linearisation
(``film="linear"``, :func:`bevelrotor.export.bearing_ports.linearised_bearing`, an FMU of the
project's linear generator with the same connectors x, y, vx, vy -> Fx, Fy): the second closes the
ports rotor into the ordinary export, the check of the ports themselves.
"""

from __future__ import annotations

import os
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from bevelrotor import BevelRotorError, __version__
from bevelrotor.cosim.bearing_system import ROTOR, BearingSystem, bearing_instance
from bevelrotor.export import ssp as S

#: connectors of the bearing FMU (its fixed interface)
BEARING_INPUTS = (("x", "m"), ("y", "m"), ("vx", "m/s"), ("vy", "m/s"))
BEARING_OUTPUTS = (("Fx", "N"), ("Fy", "N"), ("Fx_total", "N"), ("Fy_total", "N"), ("eccentricity_ratio", ""))
BEARING_PARAMETERS = (
    ("radius", "m"),
    ("length", "m"),
    ("clearance", "m"),
    ("viscosity", "Pa.s"),
    ("speed", "rad/s"),
    ("x0", "m"),
    ("y0", "m"),
)


@dataclass
class Component:
    """One SSD component: its FMU file, connectors {name: (kind, unit)}, parameter values."""

    fmu: Path
    model_name: str
    connectors: dict
    description: str = ""
    parameters: dict = field(default_factory=dict)


def bearing_components(sys_: BearingSystem, tmp: Path, film: str) -> dict:
    """{instance: Component} for the bearings, FMUs built into ``tmp``."""
    out = {}
    for b in sys_.bearings:
        inst = bearing_instance(b["node"])
        if film == "linear":
            from bevelrotor.export.bearing_ports import linearised_bearing
            from bevelrotor.export.fmu import build_fmu

            lm = linearised_bearing(sys_.model, sys_.speed, b["node"], name=f"LinearJournal_{inst}")
            cons = {p.name: ("input", p.unit) for p in lm.inputs} | {p.name: ("output", p.unit) for p in lm.outputs}
            out[inst] = Component(build_fmu(lm, tmp / f"{lm.name}.fmu"), lm.name, cons, lm.description)
        elif film == "nonlinear":
            from bevelrotor.export.bearing_fmu import build_bearing_fmu, describe_bearing

            name = f"JournalBearing_{inst}"
            desc = describe_bearing(sys_.model, b["node"], sys_.speed, name)
            path = build_bearing_fmu(desc, None, tmp / f"{name}.fmu")
            cons = {n: ("input", u) for n, u in BEARING_INPUTS} | {n: ("output", u) for n, u in BEARING_OUTPUTS}
            cons |= {n: ("parameter", u) for n, u in BEARING_PARAMETERS}
            out[inst] = Component(Path(path), name, cons, desc.description)
            # the parameter set carries the FMU's own values (the SSP states the operating point)
            out[inst].parameters = {n: float(desc.parameters[n]) for n, _ in BEARING_PARAMETERS}
        else:
            raise BevelRotorError(f"film {film!r}: nonlinear or linear")
    return out


def write_bearing_ssp(sys_: BearingSystem, path, *, step: float, stop: float, film: str = "nonlinear", force=False):
    """Write the ``.ssp`` of ``sys_`` (module docstring); returns its path."""
    from bevelrotor.export.fmu import build_fmu

    path = Path(path)
    if path.suffix.lower() != ".ssp":
        raise BevelRotorError(f"--ssp {path}: the file name must end in .ssp")
    if path.exists() and not force:
        raise BevelRotorError(f"--ssp {path}: exists; pass --force to overwrite it")
    if abs(round(step * 1e9) - step * 1e9) > 1e-6 or step <= 0:
        raise BevelRotorError(f"--comm-step {step!r} s: libcosim needs a whole number of nanoseconds > 0")
    lm = sys_.rotor
    name = f"{lm.name}_bearings"
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="bevelrotor_bssp_") as td:
        tmp = Path(td)
        cons = {p.name: ("input", p.unit) for p in lm.inputs} | {p.name: ("output", p.unit) for p in lm.outputs}
        comps = {ROTOR: Component(build_fmu(lm, tmp / f"{lm.name}.fmu"), lm.name, cons, lm.description)}
        comps.update(bearing_components(sys_, tmp, film))
        for a, ao, b, bi in sys_.connections:
            ka, kb = comps[a].connectors.get(ao), comps[b].connectors.get(bi)
            if ka is None or kb is None or ka[0] != "output" or kb[0] != "input" or ka[1] != kb[1]:
                raise BevelRotorError(f"connection {a}.{ao} -> {b}.{bi}: connectors {ka} -> {kb} do not match")
        ssd = render(name, comps, sys_.connections, step, stop, film)
        part = path.with_name(path.name + ".part")
        with zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as zf:
            zf.writestr(S.SSD_NAME, ssd)
            for inst, c in comps.items():
                zf.write(c.fmu, f"resources/{c.model_name}.fmu")
                if c.parameters:
                    zf.writestr(S.ssv_resource(inst), _ssv(c))
        os.replace(part, path)
    return path


def _ssv(c: Component) -> str:
    root = ET.Element(S._q("ssv", "ParameterSet"), {"version": "1.0", "name": "default"})
    ps = ET.SubElement(root, S._q("ssv", "Parameters"))
    for n, v in c.parameters.items():
        p = ET.SubElement(ps, S._q("ssv", "Parameter"), {"name": n})
        unit = c.connectors[n][1]
        ET.SubElement(p, S._q("ssv", "Real"), {"value": S._num(v), **({"unit": unit} if unit else {})})
    return S._indent_xml(root)


def render(name: str, comps: dict, connections, step: float, stop: float, film: str) -> str:
    """The ``SystemStructure.ssd`` text."""
    root = ET.Element(
        S._q("ssd", "SystemStructureDescription"),
        {
            "version": "1.0",
            "name": name,
            "generationTool": f"bevelrotor {__version__}",
            "description": f"rotor with its plain journal bearings as {film} film components (bearing ports)",
        },
    )
    system = ET.SubElement(root, S._q("ssd", "System"), {"name": name, "description": comps[ROTOR].description})
    elements = ET.SubElement(system, S._q("ssd", "Elements"))
    units = set()
    for inst, c in comps.items():
        el = ET.SubElement(
            elements,
            S._q("ssd", "Component"),
            {
                "name": inst,
                "type": S.FMU_TYPE,
                "source": f"resources/{c.model_name}.fmu",
                "implementation": "CoSimulation",
                "description": c.description,
            },
        )
        ce = ET.SubElement(el, S._q("ssd", "Connectors"))
        for vname, (kind, unit) in c.connectors.items():
            x = ET.SubElement(ce, S._q("ssd", "Connector"), {"name": vname, "kind": kind})
            ET.SubElement(x, S._q("ssc", "Real"), {"unit": unit} if unit else {})
            if unit:
                units.add(unit)
        if c.parameters:
            pb = ET.SubElement(el, S._q("ssd", "ParameterBindings"))
            ET.SubElement(pb, S._q("ssd", "ParameterBinding"), {"type": S.SSV_TYPE, "source": S.ssv_resource(inst)})
    ce = ET.SubElement(system, S._q("ssd", "Connections"))
    for a, ao, b, bi in connections:
        ET.SubElement(
            ce,
            S._q("ssd", "Connection"),
            {"startElement": a, "startConnector": ao, "endElement": b, "endConnector": bi},
        )
    ud = ET.SubElement(root, S._q("ssd", "Units"))
    for u in sorted(units):
        ue = ET.SubElement(ud, S._q("ssc", "Unit"), {"name": u})
        parsed = S._base_unit(u)
        if parsed is not None:
            fac, exps = parsed
            attrs = {k: str(v) for k, v in sorted(exps.items())}
            if fac != 1.0:
                attrs["factor"] = S._num(fac)
            ET.SubElement(ue, S._q("ssc", "BaseUnit"), attrs)
    de = ET.SubElement(root, S._q("ssd", "DefaultExperiment"), {"startTime": "0.0", "stopTime": S._num(stop)})
    an = ET.SubElement(
        ET.SubElement(de, S._q("ssd", "Annotations")), S._q("ssc", "Annotation"), {"type": S.OSP_ANNOTATION}
    )
    alg = ET.SubElement(an, S._q("osp", "Algorithm"))
    ET.SubElement(alg, S._q("osp", "FixedStepAlgorithm"), {"baseStepSize": S._num(step)})
    return S._indent_xml(root)

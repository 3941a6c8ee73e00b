"""``modelDescription.xml`` (FMI 2.0 and 3.0) and ``model_data.h`` of a bearing FMU, both from one
:class:`~bevelrotor.export.bearing_fmu.BearingDescription` (its :data:`VARIABLES` table).

Variables, in value-reference order (the C core ``fmu_build/src/br_bearing.c`` reads the same
table from the generated header):

* inputs ``x``, ``y`` [m], ``vx``, ``vy`` [m/s] (``causality="input"``, start 0): the journal's
  perturbation from its static equilibrium, in the node's lateral axes;
* outputs ``Fx``, ``Fy`` [N] (perturbation film force on the journal, zero at zero input),
  ``Fx_total``, ``Fy_total`` [N] (the whole film force), ``eccentricity_ratio`` [1];
* fixed parameters ``radius``, ``length``, ``clearance`` [m], ``viscosity`` [Pa.s], ``speed``
  [rad/s] (signed: spin about +z of the node's axes), ``x0``, ``y0`` [m] (static equilibrium).

Model structure: every output depends on its inputs nonlinearly (``dependenciesKind="dependent"``):
the forces on all four inputs, ``eccentricity_ratio`` on ``x``, ``y`` only. No states, no event
indicators; exact directional derivatives of the outputs with respect to the inputs; no FMU state
(declared false).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from bevelrotor import __version__
from bevelrotor.export.fmi_xml import LOG_CATEGORIES, _finish, _unit_definitions, num

#: (name, kind, unit, description) in value-reference order; indices within a kind are the C
#: core's (br_bearing.c: U_X.., Y_FX.., P_RADIUS..)
VARIABLES = (
    ("x", "input", "m", "journal displacement from its static equilibrium, node x axis"),
    ("y", "input", "m", "journal displacement from its static equilibrium, node y axis"),
    ("vx", "input", "m/s", "journal velocity, node x axis"),
    ("vy", "input", "m/s", "journal velocity, node y axis"),
    ("Fx", "output", "N", "perturbation film force on the journal, x: F(x0 + x, y0 + y, vx, vy) - F(x0, y0, 0, 0)"),
    ("Fy", "output", "N", "perturbation film force on the journal, y"),
    ("Fx_total", "output", "N", "whole film force on the journal, x (static part included)"),
    ("Fy_total", "output", "N", "whole film force on the journal, y (static part included)"),
    ("eccentricity_ratio", "output", "1", "e/c = |(x0 + x, y0 + y)| / clearance (the FMU fails at e/c >= 1)"),
    ("radius", "parameter", "m", "journal radius R"),
    ("length", "parameter", "m", "bearing length L"),
    ("clearance", "parameter", "m", "radial clearance c"),
    ("viscosity", "parameter", "Pa.s", "dynamic viscosity of the oil"),
    ("speed", "parameter", "rad/s", "journal spin about +z of the node's x, y axes (negative: about -z)"),
    ("x0", "parameter", "m", "static equilibrium of the journal centre, node x axis"),
    ("y0", "parameter", "m", "static equilibrium of the journal centre, node y axis"),
)
INPUTS = tuple(v[0] for v in VARIABLES if v[1] == "input")
OUTPUTS = tuple(v[0] for v in VARIABLES if v[1] == "output")
PARAMETERS = tuple(v[0] for v in VARIABLES if v[1] == "parameter")
#: FMI 3.0's independent variable: the next free value reference
TIME_VR = len(VARIABLES)
#: value-reference kinds as the C core reads them (the subset of fmi_xml.VR_KINDS it uses)
KINDS = {"none": 0, "input": 1, "output": 2, "parameter": 9}
#: translation units of the bearing FMU, per FMI version
C_UNITS = {v: (f"fmi{v}_glue.c", "br_bearing.c", "br_instance.c") for v in (2, 3)}
#: every hand-written file copied into sources/ (br_linalg.h: br_instance.h includes it)
SOURCES = {v: C_UNITS[v] + ("br_model.h", "br_instance.h", "br_linalg.h") for v in (2, 3)}


def _deps(name: str, key) -> dict:
    ins = ("x", "y") if name == "eccentricity_ratio" else INPUTS
    refs = sorted(key(n) for n in ins)
    return {"dependencies": " ".join(map(str, refs)), "dependenciesKind": " ".join(["dependent"] * len(refs))}


def _attrs(kind: str) -> dict:
    return {
        "input": dict(causality="input", variability="continuous"),
        "output": dict(causality="output", variability="continuous", initial="calculated"),
        "parameter": dict(causality="parameter", variability="fixed", initial="exact"),
    }[kind]


def _start(desc, name: str, kind: str) -> str | None:
    if kind == "input":
        return "0.0"
    if kind == "parameter":
        return num(desc.parameters[name])
    return None


def _provenance(desc) -> list[tuple[str, str]]:
    items = [("generator", f"bevelrotor.export.bearing_fmu {__version__}"), ("model", desc.model)]
    return items + [(str(k), str(v)) for k, v in sorted(desc.meta.items(), key=lambda kv: str(kv[0]))]


def render_model_description(desc, guid: str, fmi_version: int) -> str:
    """The bearing FMU's ``modelDescription.xml`` (FMI ``fmi_version`` 2 or 3) as a string."""
    units = sorted({u for _, _, u, _ in VARIABLES if u != "1"} | ({"s"} if fmi_version == 3 else set()))
    head = {
        "fmiVersion": f"{fmi_version}.0",
        "modelName": desc.name,
        ("guid" if fmi_version == 2 else "instantiationToken"): guid,
        "description": desc.description,
        "generationTool": f"bevelrotor.export.bearing_fmu {__version__}",
        "variableNamingConvention": "structured",
    }
    if fmi_version == 2:
        head["numberOfEventIndicators"] = "0"
    root = ET.Element("fmiModelDescription", head)
    if fmi_version == 2:
        common = {
            "modelIdentifier": desc.name,
            "needsExecutionTool": "false",
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "false",
            "canGetAndSetFMUstate": "false",
            "canSerializeFMUstate": "false",
            "providesDirectionalDerivative": "true",
        }
        me = ET.SubElement(root, "ModelExchange", {**common, "completedIntegratorStepNotNeeded": "true"})
        cs_extra = {
            "canHandleVariableCommunicationStepSize": "true",
            "canInterpolateInputs": "false",
            "maxOutputDerivativeOrder": "0",
            "canRunAsynchronuously": "false",
        }
        cs = ET.SubElement(root, "CoSimulation", {**common, **cs_extra})
        for el in (me, cs):
            sf = ET.SubElement(el, "SourceFiles")
            for f in C_UNITS[2]:
                ET.SubElement(sf, "File", {"name": f})
    else:
        common = {
            "modelIdentifier": desc.name,
            "canGetAndSetFMUState": "false",
            "canSerializeFMUState": "false",
            "providesDirectionalDerivatives": "true",
        }
        ET.SubElement(root, "ModelExchange", {**common, "needsCompletedIntegratorStep": "false"})
        cs3 = {
            "canHandleVariableCommunicationStepSize": "true",
            "maxOutputDerivativeOrder": "0",
            "hasEventMode": "false",
        }
        ET.SubElement(root, "CoSimulation", {**common, **cs3})
    _unit_definitions(root, units)
    lc = ET.SubElement(root, "LogCategories")
    for name, text in LOG_CATEGORIES:
        ET.SubElement(lc, "Category", {"name": name, "description": text})
    if fmi_version == 2:
        prov = ET.SubElement(
            ET.SubElement(ET.SubElement(root, "VendorAnnotations"), "Tool", {"name": "bevelrotor"}), "Provenance"
        )
        for k, v in _provenance(desc):
            ET.SubElement(prov, "Entry", {"key": k, "value": v})

    mv = ET.SubElement(root, "ModelVariables")
    if fmi_version == 3:
        ET.SubElement(
            mv,
            "Float64",
            {
                "name": "time",
                "valueReference": str(TIME_VR),
                "causality": "independent",
                "variability": "continuous",
                "description": "simulation time",
                "unit": "s",
            },
        )
    for vr, (name, kind, unit, text) in enumerate(VARIABLES):
        attrs = {"name": name, "valueReference": str(vr), "description": text, **_attrs(kind)}
        start = _start(desc, name, kind)
        if fmi_version == 2:
            typ = {} if unit == "1" else {"unit": unit}
            if start is not None:
                typ["start"] = start
            ET.SubElement(ET.SubElement(mv, "ScalarVariable", attrs), "Real", typ)
        else:
            if unit != "1":
                attrs["unit"] = unit
            if start is not None:
                attrs["start"] = start
            ET.SubElement(mv, "Float64", attrs)

    ms = ET.SubElement(root, "ModelStructure")
    outs = [(vr, v[0]) for vr, v in enumerate(VARIABLES) if v[1] == "output"]
    if fmi_version == 2:
        index = lambda n: 1 + [v[0] for v in VARIABLES].index(n)  # 1-based ScalarVariable index
        el = ET.SubElement(ms, "Outputs")
        for _, n in outs:
            ET.SubElement(el, "Unknown", {"index": str(index(n)), **_deps(n, index)})
        el = ET.SubElement(ms, "InitialUnknowns")  # no dependency list: on every known (parameters too)
        for _, n in outs:
            ET.SubElement(el, "Unknown", {"index": str(index(n))})
    else:
        vref = lambda n: [v[0] for v in VARIABLES].index(n)
        for vr, n in outs:
            ET.SubElement(ms, "Output", {"valueReference": str(vr), **_deps(n, vref)})
        for vr, _ in outs:
            ET.SubElement(ms, "InitialUnknown", {"valueReference": str(vr)})
        ann = ET.SubElement(ET.SubElement(root, "Annotations"), "Annotation", {"type": "org.bevelrotor.provenance"})
        for k, v in _provenance(desc):
            ET.SubElement(ann, "Entry", {"key": k, "value": v})
    return _finish(root)


def render_build_description(desc, fmi_version: int) -> str:
    """``sources/buildDescription.xml`` (FMI 3.0 build-description format, read for both versions)."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    bc = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": desc.name})
    sfs = ET.SubElement(bc, "SourceFileSet", {"language": "C99"})
    for f in C_UNITS[fmi_version]:
        ET.SubElement(sfs, "SourceFile", {"name": f})
    return _finish(root)


def render_header(desc, guid: str, fmi_version: int, c_string, c_comment) -> str:
    """The generated ``model_data.h`` of the bearing FMU (what br_bearing.c and the glue read)."""
    index: dict[str, int] = {}
    kind, idx, names = [], [], []
    for name, k, _, _ in VARIABLES:
        index[k] = index.get(k, -1) + 1
        kind.append(f"BR_VR_{k.upper()}")
        idx.append(f"{index[k]}u")
        names.append(c_string(name))
    par = ", ".join(num(desc.parameters[p]) for p in PARAMETERS)
    lines = [
        "/* model_data.h - GENERATED by bevelrotor.export.bearing_fmu; do not edit.",
        f" * {c_comment(desc.name)}: {c_comment(desc.description)}",
        f" * nonlinear journal-bearing FMU, FMI {fmi_version}.0: no states, 4 inputs, 5 outputs, 7 parameters */",
        "#ifndef MODEL_DATA_H",
        "#define MODEL_DATA_H",
        "",
        "#define MODEL_BEARING 1",
        f"#define MODEL_IDENTIFIER_STRING {c_string(desc.name)}",
        f"#define MODEL_GUID {c_string(guid)}",
        f"#define MODEL_FMI_VERSION {fmi_version}",
        "#define MODEL_NX 0",
        f"#define MODEL_NU {len(INPUTS)}",
        f"#define MODEL_NY {len(OUTPUTS)}",
        f"#define MODEL_NPAR {len(PARAMETERS)}",
        f"#define MODEL_NVR {len(VARIABLES)}",
        f"#define MODEL_VR_TIME {TIME_VR}u",
        "",
        *(f"#define BR_VR_{k.upper()} {v}" for k, v in KINDS.items()),
        "",
        f"/* {', '.join(PARAMETERS)} [SI] */",
        f"static const double MODEL_PAR_DEFAULT[{len(PARAMETERS)}] = {{{par}}};",
        f"static const unsigned char MODEL_VR_KIND[{len(VARIABLES)}] = {{{', '.join(kind)}}};",
        f"static const unsigned int MODEL_VR_INDEX[{len(VARIABLES)}] = {{{', '.join(idx)}}};",
        f"static const char *const MODEL_VR_NAME[{len(VARIABLES)}] = {{{', '.join(names)}}};",
        "",
        "#endif /* MODEL_DATA_H */",
        "",
    ]
    return "\n".join(lines)

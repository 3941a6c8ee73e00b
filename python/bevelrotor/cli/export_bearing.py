"""``bevelrotor export SCENARIO --speed RPM --bearing-fmu NODE --fmu OUT.fmu``: the nonlinear
journal-bearing FMU of one bearing node (:mod:`bevelrotor.export.bearing_fmu`)."""

from __future__ import annotations

import json
from pathlib import Path

from bevelrotor import BevelRotorError
from bevelrotor.cli.common import _located, _positive_speed, _scenario_model
from bevelrotor.util.outputs import check_output

#: export options that belong to the rotor's linear model, not to a bearing FMU
_NOT_WITH = (
    ("scheduled", "--scheduled"),
    ("modelica", "--modelica"),
    ("ssp", "--ssp"),
    ("input", "--input"),
    ("output", "--output"),
    ("max_frequency", "--max-frequency"),
)


def add_arguments(sp, cmd_export):
    """Add ``--bearing-fmu`` to the ``export`` parser; it dispatches here when given."""
    sp.add_argument(
        "--bearing-fmu",
        metavar="NODE",
        help="write --fmu as the nonlinear journal-bearing FMU (short bearing, pi-film) of the plain "
        "journal bearing at NODE, at --speed, instead of the rotor",
    )

    def dispatch(args):
        if getattr(args, "bearing_fmu", None) is not None:
            return cmd_export_bearing(args)
        return cmd_export(args)

    sp.set_defaults(func=dispatch)


def cmd_export_bearing(args):
    from bevelrotor.export.bearing_fmu import build_bearing_fmu, describe_bearing
    from bevelrotor.export.bearing_xml import INPUTS, OUTPUTS

    for key, opt in _NOT_WITH:
        if getattr(args, key, None):
            raise BevelRotorError(
                f"--bearing-fmu: {opt} does not apply (the bearing FMU has fixed ports x, y, vx, vy -> Fx, Fy)"
            )
    if not args.fmu:
        raise BevelRotorError("--bearing-fmu: give --fmu OUT.fmu (the bearing FMU to write)")
    if args.speed is None:
        raise BevelRotorError("--bearing-fmu: give --speed RPM (the operating point of the bearing)")
    speed = _positive_speed(args.speed, "--speed", zero=False)
    check_output(args.fmu, "--fmu", args.force)
    sc, model = _scenario_model(args)
    with _located(args.scenario):
        desc = describe_bearing(model, _node(model, args.bearing_fmu), speed)
    desc.meta["scenario"] = sc.name
    out = Path(args.fmu)
    try:
        path = build_bearing_fmu(desc, None, out, fmi_version=args.fmi_version)
    except OSError as e:
        raise BevelRotorError(f"--fmu {out}: cannot write ({e.strerror or e})") from None
    p = desc.parameters
    done = {
        "model": desc.name,
        "fmu": str(path),
        "fmi_version": args.fmi_version,
        "node": desc.meta["node"],
        "bearing": desc.meta["bearing"],
        "description": desc.description,
        "inputs": list(INPUTS),
        "outputs": list(OUTPUTS),
        "parameters": dict(p),
        "speed_rpm": args.speed,
        "static_load_N": desc.load,
        "eccentricity_ratio": desc.meta["eccentricity_ratio"],
    }
    if args.json:
        print(json.dumps(done, indent=2, default=float))
        return
    print(
        f"exported {desc.name}: nonlinear journal bearing ({desc.meta['bearing']}, node {desc.meta['node']}), "
        f"short bearing, pi-film, at {args.speed:g} rpm of rotor 1: static load {desc.load:.6g} N, "
        f"e/c = {desc.meta['eccentricity_ratio']:.4g}, equilibrium (x0, y0) = ({p['x0'] * 1e6:.4g}, {p['y0'] * 1e6:.4g}) um; "
        f"inputs {', '.join(INPUTS)} (perturbation), outputs {', '.join(OUTPUTS)}"
    )
    print(f"  fmu: {path} (FMI {args.fmi_version}.0, ME + CS)")


def _node(model, text):
    """The node label of ``--bearing-fmu`` as the model spells it (labels may be numbers)."""
    for s in model.supports:
        if str(s.node) == str(text).strip():
            return s.node
    return text  # describe_bearing refuses it, listing the journal nodes

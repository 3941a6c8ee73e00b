"""``bevelrotor export SCENARIO --speed RPM --bearing-ports [--fmu r.fmu] [--ssp s.ssp]``: parse and print.

The rotor with its plain journal bearings as ports (:mod:`bevelrotor.export.bearing_ports`) and the
SSP of that rotor with one nonlinear bearing FMU per journal (:mod:`bevelrotor.cosim.bearing_ssp`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from bevelrotor import BevelRotorError
from bevelrotor.util.outputs import check_output

#: default SSP communication step [s] (see docs/ssp.md: the accuracy of the Jacobi coupling)
SSP_STEP = 1e-6
#: default SSP stop time [s]
SSP_STOP = 0.5
#: default start perturbation, as a fraction of the smallest journal clearance
KICK_FRACTION = 0.1


def _speed(v):
    from bevelrotor.cli.common import MAX_RPM

    if v is None or not math.isfinite(v) or v <= 0 or v > MAX_RPM:
        raise BevelRotorError(f"--speed {v}: must be a speed in (0, {MAX_RPM:g}] rpm")
    return v * math.pi / 30.0


def _refuse_combos(args):
    if getattr(args, "scheduled", False):
        raise BevelRotorError("--bearing-ports: not with --scheduled (the run-up FMU keeps its bearings linear)")
    if args.modelica:
        raise BevelRotorError("--bearing-ports: not with --modelica (give --fmu and/or --ssp)")
    if args.max_frequency is not None:
        raise BevelRotorError(
            "--bearing-ports: not with --max-frequency (a modal reduction would drop the journals' local modes "
            "that the film force acts on)"
        )
    if args.from_ is not None or args.to is not None:
        raise BevelRotorError("--bearing-ports: --from/--to belong to --scheduled")
    if not args.fmu and not args.ssp:
        raise BevelRotorError("export --bearing-ports: give --fmu OUT.fmu and/or --ssp OUT.ssp")


def cmd_export_ports(args):
    from bevelrotor.cli.common import _located, _scenario_model
    from bevelrotor.cosim import bearing_system as bs
    from bevelrotor.export.fmu import build_fmu

    _refuse_combos(args)
    speed = _speed(args.speed)
    step = SSP_STEP if args.step is None else args.step
    stop = SSP_STOP if args.duration is None else args.duration
    for what, v in (("--step", step), ("--duration", stop)):
        if not (math.isfinite(v) and v > 0):
            raise BevelRotorError(f"{what} {v:g}: must be a positive time [s]")
    if stop < step:
        raise BevelRotorError(f"--duration {stop:g}: shorter than one --step {step:g} s")
    if args.fmu:
        check_output(args.fmu, "--fmu", args.force)
    if args.ssp:
        check_output(args.ssp, "--ssp", args.force)
    sc, model = _scenario_model(args)
    with _located(args.scenario):
        from bevelrotor.export.bearing_ports import journal_supports

        js = journal_supports(model)
        kick = args.kick if args.kick is not None else KICK_FRACTION * min(s.bearing.clearance for s in js)
        io = {"inputs": args.input or None, "outputs": args.output or None}
        # the SSP's rotor carries the journal outputs predicted for its step (second-order coupling)
        pred = args.ssp and args.coupling == "predicted"
        sys_ = bs.build(sc, model, speed, kick=kick, step=step if pred else None, **io)
        plain = bs.build(sc, model, speed, **io).rotor if args.fmu and args.ssp else sys_.rotor
    lm = sys_.rotor
    rep = bs.coupling_report(sys_, step)
    g, g0 = rep["cosim_growth_1_s"], rep["physical_growth_1_s"]
    if args.ssp and g > g0 + 0.1 * abs(g0) + 1.0:
        raise BevelRotorError(
            f"--step {step:g}: the explicit co-simulation coupling (Jacobi, predicted journal outputs) grows a mode "
            f"at {g:.3g} 1/s, the rotor on its linearised bearings at {g0:.3g} 1/s: reduce --step"
        )
    done = {
        "model": lm.name,
        "states": lm.nx,
        "inputs": [p.name for p in lm.inputs],
        "outputs": [p.name for p in lm.outputs],
        "predicted_outputs_step_s": sys_.predicted_step,
        "speed_rpm": args.speed,
        "bearing_ports": sys_.bearings,
        "tilting_pads_linear": [s.spec.name or s.describe() for s in model.supports if s.kind == "tilting_pad"],
        "rigid_body_modes": lm.meta.get("rigid_body_modes", 0),
        "free_modes_without_journals": lm.meta["free_modes_without_journals"],
        "kick_m": kick,
        "step_s": step,
        **rep,
    }
    if args.fmu:
        import numpy as np

        fmu_lm = plain
        if np.any(fmu_lm.x0):  # the stand-alone component starts at its equilibrium; the SSP's carries the kick
            import dataclasses

            fmu_lm = dataclasses.replace(fmu_lm, x0=np.zeros(fmu_lm.nx))
        kw = {"fmi_version": args.fmi_version} if args.fmi_version != 2 else {}
        try:
            done["fmu"] = str(build_fmu(fmu_lm, Path(args.fmu), **kw))
        except OSError as e:
            raise BevelRotorError(f"--fmu {args.fmu}: cannot write ({e.strerror or e})") from None
    if args.ssp:
        from bevelrotor.cosim.bearing_ssp import write_bearing_ssp

        done["ssp"] = str(write_bearing_ssp(sys_, args.ssp, step=step, stop=stop, force=args.force))
        done["duration_s"] = stop
    if args.json:
        print(json.dumps(done, indent=2, default=float))
        return
    print(
        f"exported {lm.name}: {lm.nx} states, a linear model of perturbations about the static equilibrium at "
        f"{args.speed:g} rpm WITHOUT its plain journal bearings; bearing ports at "
        + ", ".join(
            f"node {b['node']} ({b['name']}: {b['fx']}, {b['fy']} in; {b['x']}, {b['y']}, {b['vx']}, "
            f"{b['vy']} out; static e/c {b['eccentricity_ratio']:.3g})"
            for b in sys_.bearings
        )
    )
    if done["tilting_pads_linear"]:
        print(f"  tilting pads stay linear (eight coefficients in the rotor): {', '.join(done['tilting_pads_linear'])}")
    free = done["free_modes_without_journals"]
    if free:
        print(
            f"  on its own the component is free: {free} zero-stiffness mode(s) held only through the bearing "
            "ports (no stand-alone stability or stable step: connect the bearings)"
        )
    if lm.meta.get("rigid_body_modes_deflated") is False:
        print(
            f"  {lm.meta['rigid_body_modes']} rigid-body mode(s) of the train (free twist, axial slide: held by nothing "
            "here, as in simulate --bearings nonlinear) are not deflated into exact integrators in this component "
            "(the lateral free modes prevent the exact split): round-off eigenvalues of order 1e-4 1/s"
        )
    print(
        f"  with the eight-coefficient bearings in the loop: growth rate {rep['physical_growth_1_s']:.4g} 1/s "
        f"(the ordinary export; > 0: above the oil-whirl threshold); the Jacobi co-simulation at "
        f"{step:g} s: {rep['cosim_growth_1_s']:.4g} 1/s"
        + ("" if g <= g0 + 0.1 * abs(g0) + 1.0 else "  (UNSTABLE COUPLING: reduce --step)")
    )
    for k in ("fmu", "ssp"):
        if k in done:
            print(f"  {k}: {done[k]}")
    if "ssp" in done:
        print(
            f"  ssp: rotor + {len(sys_.bearings)} bearing FMU(s), step {step:g} s, stop {stop:g} s, start: the "
            f"rotor released from a {kick:g} m static push at the journals (no motor/load: fixed speed); the "
            + (
                f"bearings are fed the journal state predicted 1.5 steps ahead (*_pred outputs, valid at {step:g} s only)"
                if sys_.predicted_step is not None
                else "bearings are fed the true journal outputs (--coupling plain: first order in the step)"
            )
        )


def add_arguments(sp):
    """The ``--bearing-ports`` options of ``export`` (``--step`` is shared with ``--scheduled``)."""
    sp.add_argument(
        "--bearing-ports",
        action="store_true",
        help="plain journal bearings as ports (displacement/velocity out, force in; their coefficients removed); "
        "--ssp packs the rotor with one nonlinear bearing FMU per journal (docs/ssp.md)",
    )
    sp.add_argument(
        "--kick",
        type=float,
        metavar="M",
        help="--bearing-ports --ssp: start perturbation, largest journal displacement [m] (default 0.1 c)",
    )
    sp.add_argument(
        "--coupling",
        choices=["predicted", "plain"],
        default="predicted",
        help="--bearing-ports --ssp: feed the bearings the journal state the rotor predicts 1.5 steps ahead "
        "(default; second order in the step) or its true outputs (first order)",
    )
    sp.add_argument(
        "--duration",
        type=float,
        metavar="S",
        help=f"--bearing-ports --ssp: stop time of the SSP's DefaultExperiment [s] (default {SSP_STOP:g})",
    )

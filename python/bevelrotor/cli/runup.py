"""The ``bevelrotor runup`` subcommand (registered by :func:`register`): parse, run, print.

Speeds are rpm of rotor 1 on the command line and in the output; amplitudes mm (lateral, axial)
and rad (torsional), as ``response``.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from bevelrotor import BevelRotorError

RPM = np.pi / 30.0
MAX_STEPS = 20_000_000


def _profile(args):
    from bevelrotor.analysis.runup import SpeedProfile
    from bevelrotor.cli.common import _positive_speed

    if args.profile:
        if args.from_ is not None or args.to is not None or args.duration is not None:
            raise BevelRotorError("runup: give --profile CSV or --from/--to/--duration, not both")
        return SpeedProfile.from_csv(args.profile)
    if args.from_ is None or args.to is None or args.duration is None:
        raise BevelRotorError("runup: give --from RPM --to RPM --duration S (or --profile CSV)")
    a = _positive_speed(args.from_, "--from")
    b = _positive_speed(args.to, "--to")
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise BevelRotorError(f"--duration {args.duration:g}: must be a positive time [s]")
    return SpeedProfile.ramp(a, b, args.duration)


def _csv_envelope(res, kinds):
    head = ["speed_rpm", "time_s"] + [f"n{nd}_{k}_{u}" for nd in res.nodes for k, u in kinds]
    lines = [",".join(head)]
    env = res.envelope
    for i in range(len(env["speed"])):
        row = [f"{env['speed'][i] / RPM:.6g}", f"{env['time'][i]:.6g}"]
        for nd in res.nodes:
            for k, u in kinds:
                row.append(f"{env[nd][k][i] * (1e3 if u == 'mm' else 1.0):.6e}")
        lines.append(",".join(row))
    return "\n".join(lines)


def cmd_runup(args):
    from bevelrotor.analysis import runup as ru
    from bevelrotor.cli.common import _emit, _load, _progress
    from bevelrotor.report.tables import text_table
    from bevelrotor.util.outputs import check_output, check_plot, write_output

    prof = _profile(args)
    if not (math.isfinite(args.step) and args.step > 0):
        raise BevelRotorError(f"--step {args.step:g}: must be a positive time step [s]")
    n_steps = prof.duration / args.step
    if n_steps > MAX_STEPS:
        raise BevelRotorError(
            f"--step {args.step:g}: {n_steps:.3g} steps over {prof.duration:g} s, more than {MAX_STEPS}"
        )
    if abs(n_steps - round(n_steps)) > 1e-6 * max(n_steps, 1.0):
        raise BevelRotorError(f"--duration {prof.duration:g}: must be a whole number of --step {args.step:g} s")
    if not 1 <= args.decimate <= MAX_STEPS:
        raise BevelRotorError(f"--decimate {args.decimate}: must be an integer in [1, {MAX_STEPS}]")
    plot = check_plot(args.plot, "--plot", args.force)
    spectrogram = check_plot(args.spectrogram, "--spectrogram", args.force) if args.spectrogram else None
    if spectrogram and args.bearings != "nonlinear":
        raise BevelRotorError("--spectrogram: only with --bearings nonlinear (the linear model has no limit cycle)")
    series = check_output(args.series, "--series", args.force) if args.series else None
    sc, model = _load(args)
    nodes = sc.analysis["outputs"]
    if not nodes:
        raise BevelRotorError(
            f"{sc.train.source}: analysis.outputs: no nodes to report: list the nodes, "
            "e.g. --set 'analysis.outputs=[1]'"
        )
    loads = ru.scenario_loads(model, sc, args.excitation)
    ru.check_cycles(prof, loads)  # an envelope needs at least one excitation cycle: before any work
    pr = _progress(args, "run-up", max(int(round(n_steps)), 1))
    from bevelrotor.analysis import clearance

    extra = [n for n in clearance.bearing_nodes(model) if n not in nodes]  # e/c of every oil-film bearing
    start = None if args.from_rest else "orbit"
    from bevelrotor.analysis import mesh_transient

    if mesh_transient.has_periodic_mesh(model):  # k(tau), e(tau), backlash: Newmark with the mesh (issue 18)
        from bevelrotor.analysis import mesh_runup

        res = mesh_runup.runup_result(
            model,
            prof,
            loads,
            nodes + extra,
            step=args.step,
            x0=start,
            decimate=args.decimate,
            progress=pr,
            bearings=args.bearings,
        )
    elif args.bearings == "nonlinear":
        from bevelrotor.analysis import nonlinear_bearings as nb

        res = nb.runup_result(
            model, prof, loads, nodes + extra, step=args.step, x0=start, decimate=args.decimate, progress=pr
        )
    else:
        res = ru.simulate(
            model, prof, loads, nodes + extra, step=args.step, x0=start, decimate=args.decimate, progress=pr
        )
    pr.close()
    brg, exceed, gaps = clearance.runup_bearings(model, res)
    res.nodes = list(nodes)
    res.outputs = {k: v for k, v in res.outputs.items() if k[0] in nodes}
    if exceed is not None:
        print(clearance.warning_line(exceed), file=sys.stderr)
    env = res.envelope
    kinds = [("lateral", "mm"), ("axial", "mm"), ("torsional", "rad")]
    peaks = {str(nd): [float(p / RPM) for p in ru.peak_speeds(env["speed"], env[nd]["lateral"])] for nd in nodes}
    data = {
        "scenario": sc.name,
        "excitation": args.excitation,
        "bearings": args.bearings,
        "profile": {"time_s": prof.t.tolist(), "speed_rpm": (prof.w / RPM).tolist()},
        "step_s": args.step,
        "start": "rest" if args.from_rest else "steady orbit at the start speed",
        "units": {"lateral": "mm", "axial": "mm", "torsional": "rad"},
        "info": res.info,
        "speed_grid_rpm": (res.grid.speeds / RPM).tolist(),
        "lateral_peak_speeds_rpm": peaks,
        "envelope": {
            "speed_rpm": (env["speed"] / RPM).tolist(),
            "time_s": env["time"].tolist(),
            "nodes": [
                {"node": nd, **{f"{k}_{u}": (env[nd][k] * (1e3 if u == "mm" else 1.0)).tolist() for k, u in kinds}}
                for nd in nodes
            ],
            "bearings": brg,
        },
        "linear_limit_gap_ratio": clearance.LINEAR_LIMIT,
        "linear_range_exceeded": exceed,
    }
    if series:

        def write_series(p):
            head = ["time_s", "speed_rpm"] + [f"n{nd}_{d}_{'rad' if d == 'theta' else 'mm'}" for nd, d in res.outputs]
            cols = [res.time, res.speed / RPM] + [
                v * (1.0 if d == "theta" else 1e3) for (nd, d), v in res.outputs.items()
            ]
            p.write_text(
                ",".join(head)
                + "\n"
                + "\n".join(",".join(f"{c[i]:.9g}" for c in cols) for i in range(len(res.time)))
                + "\n"
            )

        write_output(series, "--series", write_series)
    if plot:
        from bevelrotor.analysis.critical import critical_speeds
        from bevelrotor.report.runup_figures import runup_figure

        lo, hi = float(res.grid.speeds[0]), float(res.grid.speeds[-1])
        crit = [c.rpm for c in critical_speeds(model, count=30, speed_max=max(hi, lo * 1.01)) if lo <= c.speed <= hi]
        speeds = np.linspace(lo, hi, 120)
        steady = (speeds, ru.steady_curve(model, loads, nodes, speeds))
        write_output(
            plot,
            "--plot",
            lambda p: runup_figure(
                res,
                p,
                steady=steady,
                critical_rpm=crit,
                title=f"{sc.name}: {args.excitation} run-up",
                clearance=(gaps, clearance.LINEAR_LIMIT),
                mesh=res.info.get("mesh", {}).get("envelope"),
            ),
        )
        data["critical_speeds_rpm"] = crit
    if spectrogram:
        from bevelrotor.analysis import whirl
        from bevelrotor.report.whirl_figures import whirl_figure

        wd = whirl.whirl_data(model, prof, loads, run=res.raw, step=args.step)
        title = f"{sc.name}: oil whirl, {args.excitation} run"
        write_output(spectrogram, "--spectrogram", lambda p: whirl_figure(wd, p, title=title))
        data["whirl"] = {k: wd[k] for k in whirl.SUMMARY}
    if args.csv and not args.json:
        print(_csv_envelope(res, kinds))
        return
    every = max(1, len(env["speed"]) // 40)
    rows = []
    for i in range(0, len(env["speed"]), every):
        for nd in nodes:
            rows.append(
                [
                    env["speed"][i] / RPM,
                    env["time"][i],
                    nd,
                    env[nd]["lateral"][i] * 1e3,
                    env[nd]["axial"][i] * 1e3,
                    env[nd]["torsional"][i],
                ]
            )
    text = text_table(
        ["speed (rpm)", "time (s)", "node", "lateral (mm)", "axial (mm)", "torsional (rad)"],
        rows,
        f"{args.excitation} run-up envelope ({len(env['speed'])} excitation cycles, every {every}th shown; "
        "--json or --csv for all)",
    )
    text += "\nlateral peaks (rpm): " + "; ".join(
        f"node {k}: {', '.join(f'{p:.0f}' for p in v) or '-'}" for k, v in peaks.items()
    )
    mi = res.info.get("mesh")
    if mi and "dte_max_m" in mi:
        text += (
            f"\nmesh {mi['mesh']}: largest dynamic transmission error {mi['dte_max_m'] * 1e6:.4g} um, mesh force "
            f"{mi['mesh_force_max_N']:.4g} N, contact loss {100 * mi['contact_loss_fraction']:.3g} % of the time"
        )
    _emit(args, data, text)


def register(sub):
    """Add ``runup`` to the ``bevelrotor`` subparsers."""
    sp = sub.add_parser(
        "runup",
        help="run-up / coast-down through the critical speeds (time domain, speed-scheduled bearings and gyroscopics)",
        description="Integrate the equations of motion with the rotor-1 speed following a ramp "
        "(--from/--to/--duration) or a table (--profile CSV with time_s,speed_rpm), the bearing "
        "coefficients interpolated on a speed grid, and print the envelope of every output "
        "against speed. Method: docs/runup.md.",
    )
    from bevelrotor.cli.common import scenario_args

    scenario_args(sp)
    sp.add_argument("--from", dest="from_", type=float, metavar="RPM", help="start speed, rpm of rotor 1")
    sp.add_argument("--to", type=float, metavar="RPM", help="end speed, rpm of rotor 1 (below --from: a coast-down)")
    sp.add_argument("--duration", type=float, metavar="S", help="duration of the ramp [s]")
    sp.add_argument(
        "--profile", metavar="CSV", help="speed profile table: columns time_s,speed_rpm (linear in between)"
    )
    sp.add_argument(
        "--excitation",
        choices=["unbalance", "torque"],
        default="unbalance",
        help="the scenario's excitations.unbalance (default) or excitations.torque (eq. (18))",
    )
    sp.add_argument("--step", type=float, default=1e-4, help="time step [s] (default 1e-4)")
    sp.add_argument(
        "--bearings",
        choices=["linear", "nonlinear"],
        default="linear",
        help="linear: eight coefficients on a speed grid (default); nonlinear: plain journal bearings by the "
        "short-bearing pi-film force, Newmark with Newton on the bearing DOFs (tilting pads stay linear; docs/runup.md)",
    )
    sp.add_argument(
        "--spectrogram",
        metavar="PNG",
        help="--bearings nonlinear: write the oil-whirl figure (waterfall spectrogram of the first journal, e/c of "
        "run-up and coast-down, whirl onset/end)",
    )
    sp.add_argument(
        "--from-rest",
        action="store_true",
        help="start at rest (default: on the steady orbit at the start speed, no start transient)",
    )
    sp.add_argument("--decimate", type=int, default=10, help="keep every N-th step in --series (default 10)")
    sp.add_argument("--series", metavar="CSV", help="write the time series (decimated) to this CSV file")
    sp.add_argument("--csv", action="store_true", help="print the envelope as CSV instead of a table")
    sp.add_argument("--plot", help="write the envelope figure (PNG/SVG), steady curve and critical speeds overlaid")
    sp.add_argument("--force", action="store_true", help="overwrite existing --plot/--series/--spectrogram files")
    sp.set_defaults(func=cmd_runup)
    return sp

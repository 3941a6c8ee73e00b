"""``bevelrotor export | simulate | crosscheck``: the FMU / Modelica side of the command line."""

from __future__ import annotations

import functools
import json
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

from bevelrotor import BevelRotorError
from bevelrotor.cli.common import _located, _scenario_model  # noqa: F401 (shared with export_scheduled)
from bevelrotor.report.tables import text_table
from bevelrotor.util.outputs import check_output, check_output_dir, check_plot, write_output

RPM = np.pi / 30.0


MAX_STEPS = 10_000_000  # time steps of one simulate run (the time series is held in memory)


def _finite(v, what, positive=False):
    if v is None:
        return v
    if not math.isfinite(v) or (positive and not v > 0):
        raise BevelRotorError(f"{what} {v:g}: must be a finite number" + (" > 0" if positive else ""))
    return v


def _speed(v, what="--speed"):
    from bevelrotor.cli.common import MAX_RPM

    if v is None or not math.isfinite(v) or v <= 0 or v > MAX_RPM:
        raise BevelRotorError(f"{what} {v}: must be a speed in (0, {MAX_RPM:g}] rpm")
    return v * RPM


def export_model(args, sc, model, speed):
    """The model to export (full or reduced) and a summary of what it is (for the CLI)."""
    from bevelrotor.export import mesh_fmu
    from bevelrotor.export.build import exported_model

    fc, pk = mesh_fmu.export_options(sc, model, args)  # --max-frequency; a periodic mesh: the FMU only
    return exported_model(sc, model, speed, fc, inputs=args.input or None, outputs=args.output or None, **pk)


def cmd_export(args):
    from bevelrotor.export.fmu import build_fmu

    if getattr(args, "bearing_ports", False):
        from bevelrotor.cli.export_ports import cmd_export_ports

        return cmd_export_ports(args)
    if getattr(args, "scheduled", False):
        from bevelrotor.cli.export_scheduled import cmd_export_scheduled

        return cmd_export_scheduled(args)
    if args.from_ is not None or args.to is not None or args.step is not None:
        raise BevelRotorError("export: --from/--to/--step belong to --scheduled (a run-up FMU)")
    if not args.fmu and not args.modelica and not getattr(args, "ssp", None):
        raise BevelRotorError("export: give --fmu OUT.fmu, --modelica DIR and/or --ssp OUT.ssp")
    speed = _speed(args.speed)
    # every output checked before the (slow) build: nothing half-written, nothing overwritten
    if args.fmu:
        check_output(args.fmu, "--fmu", args.force)
    if getattr(args, "ssp", None):
        check_output(args.ssp, "--ssp", args.force)
    if args.modelica:
        check_output_dir(args.modelica, "--modelica", args.force)
    sc, model = _scenario_model(args)
    with _located(args.scenario):
        lm, info = export_model(args, sc, model, speed)
    done = {
        "model": lm.name,
        "states": lm.nx,
        "inputs": [p.name for p in lm.inputs],
        "outputs": [p.name for p in lm.outputs],
        "speed_rpm": args.speed,
        "parameters": {c.name: c.value for c in lm.constants},
        "source": None
        if lm.source is None
        else {"input": lm.source.input, "amplitude": lm.source.amplitude, "omega_rad_s": lm.source.omega},
        "default_experiment": None if lm.default_experiment is None else vars(lm.default_experiment),
        "rigid_body_modes": lm.meta.get("rigid_body_modes", 0),
        "thrust_bearings": getattr(args, "thrust_bearings", []),
        **info,
    }
    if args.fmu:
        out = Path(args.fmu)
        check_output(out, "--fmu", args.force)
        kw = {"fmi_version": args.fmi_version} if args.fmi_version != 2 else {}
        try:
            done["fmu"] = str(build_fmu(lm, out, **kw))
        except OSError as e:
            raise BevelRotorError(f"--fmu {out}: cannot write ({e.strerror or e})") from None
    if args.modelica:
        done["modelica"] = _write_modelica(lm, Path(args.modelica), args.force, sc)
    if getattr(args, "ssp", None):
        with _located(args.scenario):
            done["ssp"] = _write_ssp(lm, Path(args.ssp), args.force, args.power_tolerance)
    if args.json:
        print(json.dumps(done, indent=2, default=float))
        return
    print(
        f"exported {lm.name}: {lm.nx} states, inputs {', '.join(done['inputs'])}; "
        f"{len(done['outputs'])} outputs; a linear model of perturbations about steady rotation at "
        f"{args.speed:g} rpm of rotor 1"
        + (
            f", transmitting {lm.meta['torque_Nm']:.6g} N m ({lm.meta['power_W'] / 1e3:.6g} kW)"
            if lm.meta.get("torque_Nm")
            else ", transmitting no torque"
        )
    )
    if "max_frequency_hz" in info:
        worst = max(info["reduced_error"].values(), key=lambda e: e["max_rel_error"])
        print(
            f"  reduced: {lm.nx} of {info['states_full']} states (eigenvalues up to {info['max_frequency_hz']:g} Hz "
            f"kept, static correction); worst port error at the source frequency {worst['max_rel_error']:.2g} "
            f"({worst['output']} from {worst['input']})"
        )
        if info.get("reduction") == "sparse" and worst["max_rel_error"] >= 1e-2:
            print("  a port above 1 % at the source frequency needs a higher --max-frequency (keeps its local mode)")
        if info.get("cutoff_for_1_percent_hz"):
            print(
                f"  every port within 1 % at the source frequency needs --max-frequency "
                f"{info['cutoff_for_1_percent_hz']:.5g} (a port on a light shaft end keeps its local mode)"
            )
    from bevelrotor.export.reduce import explicit_steps_text

    steps = explicit_steps_text(info["explicit_step_s"])
    print(f"  fastest eigenvalue {info['fastest_eigenvalue_hz']:.4g} Hz; largest stable explicit step: {steps}")
    if lm.meta.get("rigid_body_modes"):
        from bevelrotor.analysis.modal import rigid_body_modes

        for mech in rigid_body_modes(model, speed)["mechanisms"]:
            print(f"  rigid-body mode: {mech['text']}; removed by {mech['remove']}")
    if lm.source is not None:
        print(
            f"  built-in source: source_amplitude {lm.source.amplitude:g} N m, source_omega {lm.source.omega:.6g} rad/s "
            f"on {lm.source.input} (set source_amplitude = 0 when a connected model drives it)"
        )
    for k in ("fmu", "modelica", "ssp"):
        if k in done:
            v = done[k]
            if isinstance(v, dict):  # the Modelica folder: its root and the generated package
                v = f"{v['root']} (library BevelRotor, package {v['package_name']}, model {v['model_class']})"
            print(f"  {k}: {v}")


def _write_ssp(lm, out: Path, force: bool, power_tolerance) -> str:
    """SSP package: the rotor with a drive motor on its first flange and a propeller-like load at
    the rotor's operating point on its last (:func:`bevelrotor.cosim.ssp_export.write_ssp`)."""
    from bevelrotor.cosim.ssp_export import write_ssp

    check_output(out, "--ssp", force)
    if len(lm.flanges) < 2:
        raise BevelRotorError("--ssp: needs two torque ports (drive and load), e.g. --input torque:4 --input torque:8")
    if power_tolerance is not None and not (power_tolerance >= 0):
        raise BevelRotorError(f"--power-tolerance {power_tolerance:g}: must be >= 0 (inf: no check)")
    check = power_tolerance is None or math.isfinite(power_tolerance)
    return str(write_ssp(lm, out, force=force, power_tolerance=power_tolerance, check_power=check))


def _write_modelica(lm, d: Path, force: bool, sc):
    """The self-contained Modelica folder (library copied + a package named after scenario and
    speed); refuses to replace what is there without --force."""
    from bevelrotor.export import modelica
    from bevelrotor.util.outputs import check_output_dir

    pname = modelica.default_package_name(lm)
    check_output_dir(d, "--modelica", force, names=(modelica.LIBRARY_PACKAGE, pname))
    paths = modelica.write_modelica_package(lm, d, package_name=pname)
    return {k: str(v) for k, v in paths.items()}


def cmd_simulate(args):
    from bevelrotor.cosim import runs, steady

    src = Path(args.source)
    speed = _speed(args.speed)
    if not 1 <= args.order <= 1000:
        raise BevelRotorError(f"--order {args.order}: must be an integer in [1, 1000]")
    _finite(args.amplitude, "--amplitude")
    _finite(args.duration, "--duration", positive=True)
    _finite(args.step, "--step", positive=True)
    if args.duration / args.step > MAX_STEPS:
        raise BevelRotorError(
            f"--duration {args.duration:g} --step {args.step:g}: {args.duration / args.step:.3g} "
            f"steps; at most {MAX_STEPS:g} (lengthen --step or shorten --duration)"
        )
    csv_out = check_output(args.csv, "--csv", args.force)
    plot_out = check_plot(args.plot, "--plot", args.force)
    tmp = None
    x0 = None
    envelope = None  # eq. (16) amplitudes, known when the source is a scenario
    run = None
    if args.alpha is not None and args.master != "newmark":
        raise BevelRotorError(f"--alpha: only with --master newmark, not {args.master}")
    if args.alpha is not None and not (math.isfinite(args.alpha) and -1 / 3 <= args.alpha <= 0):
        raise BevelRotorError(f"--alpha {args.alpha:g}: the HHT parameter must lie in [-1/3, 0]")
    if args.bearings == "nonlinear" and args.alpha:
        raise BevelRotorError("--alpha: not with --bearings nonlinear (its stepper is Newmark's alpha = 0)")
    if args.bearings == "nonlinear" and args.master != "newmark":
        raise BevelRotorError(f"--bearings nonlinear: only with --master newmark, not {args.master}")
    if args.excitation == "unbalance" and args.bearings != "nonlinear":
        raise BevelRotorError(
            "--excitation unbalance: only with --master newmark --bearings nonlinear "
            "(the linear unbalance response is `response` / `runup`)"
        )
    if args.bearings == "nonlinear":
        if src.suffix.lower() == ".fmu":
            raise BevelRotorError(f"--bearings nonlinear integrates a scenario, not an FMU ({src})")
        from bevelrotor.analysis.nonlinear_bearings import fixed_speed
        from bevelrotor.cosim.runs import Run
        from bevelrotor.util.progress import Progress

        args.scenario = str(src)
        sc, model = _scenario_model(args)
        from bevelrotor.analysis import mesh_runup, mesh_transient

        periodic = mesh_transient.has_periodic_mesh(model)  # the mesh and the journals in one Newton step
        runner = functools.partial(mesh_runup.run, bearings="nonlinear") if periodic else None
        pr = Progress("simulate", int(round(args.duration / args.step)), quiet=args.quiet or args.json)
        with _located(args.scenario):
            t, outs, info = fixed_speed(
                sc,
                model,
                speed,
                args.duration,
                args.step,
                excitation=args.excitation,
                amplitude=args.amplitude,
                from_rest=args.from_rest,
                progress=pr,
                runner=runner,
            )
        pr.close()
        run = Run(t, outs, "newmark, nonlinear journal bearings" + (", periodic mesh" if runner else ""))
        u_name, M0, omega = info["input"], info["amplitude"], info["omega"]
        x0 = None if args.from_rest else {}
    elif args.master in ("newmark", "exact", "auto"):
        if src.suffix.lower() == ".fmu":
            raise BevelRotorError(f"--master {args.master} integrates a scenario, not an FMU ({src})")
        from bevelrotor.analysis.transient import torque_run
        from bevelrotor.cosim.runs import Run
        from bevelrotor.util.progress import Progress

        args.scenario = str(src)
        sc, model = _scenario_model(args)
        pr = Progress("simulate", int(round(args.duration / args.step)), quiet=args.quiet or args.json)
        from bevelrotor.analysis import mesh_transient

        with _located(args.scenario):
            if mesh_transient.has_periodic_mesh(model):  # k(t), e(t), backlash: its own integrator (issue 18)
                if args.master == "exact":
                    raise BevelRotorError(
                        "--master exact: a periodic mesh makes the model time-varying (no exact map); "
                        "use --master newmark or auto"
                    )
                tr, envelope, info = mesh_transient.torque_run(
                    sc,
                    model,
                    speed,
                    args.duration,
                    args.step,
                    amplitude=args.amplitude,
                    from_rest=args.from_rest,
                    progress=pr,
                    alpha=args.alpha or 0.0,
                )
            else:
                tr, envelope, info = torque_run(
                    sc,
                    model,
                    speed,
                    args.duration,
                    args.step,
                    amplitude=args.amplitude,
                    alpha=args.alpha or 0.0,
                    from_rest=args.from_rest,
                    progress=pr,
                    method=args.master,
                )
        pr.close()
        run = Run(tr.t, tr.outputs, f"newmark (HHT alpha = {tr.alpha:g})" if tr.alpha else tr.method)
        u_name, M0, omega = info["input"], info["amplitude"], info["omega"]
        x0 = None if args.from_rest else {}
    elif src.suffix.lower() == ".fmu":
        if not src.exists():
            raise BevelRotorError(f"{src}: file not found")
        if args.set:
            raise BevelRotorError("--set applies to scenario files, not to an FMU")
        from fmpy import read_model_description

        try:
            md = read_model_description(str(src))
        except Exception as e:  # a zip without modelDescription.xml, bad XML, not a zip at all
            raise BevelRotorError(f"{src}: not a valid FMU ({type(e).__name__}: {e})") from None
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        u_name = args.input or (inputs[0] if inputs else None)
        if u_name not in inputs:
            raise BevelRotorError(f"--input {u_name!r}: the FMU's inputs are {inputs}")
        M0 = args.amplitude if args.amplitude is not None else 100.0
        omega = args.order * speed
        fmu_path = src
    else:
        from bevelrotor.export.fmu import build_fmu
        from bevelrotor.export.statespace import from_scenario, steady_state_x0

        args.scenario = str(src)
        sc, model = _scenario_model(args)
        from bevelrotor.analysis.transient import torque_excitation

        tq = torque_excitation(sc)
        lm = from_scenario(sc, model, speed, what="simulate")
        M0 = args.amplitude if args.amplitude is not None else tq["amplitude"]
        omega = tq["order"] * float(model.rotor_speeds(speed)[model.rotor_of(tq["node"])])
        u_name = lm.source.input if lm.source is not None else lm.inputs[0].name
        if not args.from_rest:
            x0 = dict(zip(lm.state_names, steady_state_x0(lm, u_name, M0, omega)))
        from bevelrotor.cosim.crosscheck import frequency_domain

        yc, _, M0_sc = frequency_domain(sc, model, lm, speed)
        envelope = {p.name: float(abs(v)) * M0 / M0_sc for p, v in zip(lm.outputs, yc)}
        tmp = tempfile.TemporaryDirectory()
        fmu_path = build_fmu(lm, Path(tmp.name) / f"{lm.name}.fmu", fmi_version=3 if args.master == "fmpy3" else 2)
    if args.foh and args.master != "fmpy":
        raise BevelRotorError(f"--foh: only with --master fmpy (FMI 2.0 input derivatives), not {args.master}")
    try:
        if run is not None:
            pass
        elif args.master == "libcosim":
            run = runs.libcosim(fmu_path, u_name, M0, omega, args.duration, args.step, x0)
        elif args.master == "fmpy-me":
            run = runs.fmpy_me(fmu_path, u_name, M0, omega, args.duration, args.step, x0)
        elif args.master == "fmpy3":
            run = runs.fmpy3_cs(fmu_path, u_name, M0, omega, args.duration, args.step, x0)
        else:
            run = runs.fmpy_cs(fmu_path, u_name, M0, omega, args.duration, args.step, x0, foh=args.foh)
    except BevelRotorError:
        raise
    except Exception as e:  # a user's FMU that loads but does not run (no binary, wrong platform, ...)
        if tmp is not None:
            raise
        raise BevelRotorError(
            f"{src}: the FMU failed to run under {args.master} ({type(e).__name__}: {' '.join(str(e).split())[:200]})"
        ) from None
    finally:
        if tmp is not None:
            tmp.cleanup()
    names = list(run.outputs)
    if csv_out:
        data = np.column_stack([run.t] + [run.outputs[n] for n in names])
        write_output(
            csv_out,
            "--csv",
            lambda p: np.savetxt(p, data, delimiter=",", header=",".join(["time_s"] + names), comments=""),
        )
    periods = int(args.duration * omega / (2 * np.pi))
    amps = steady.amplitudes(run, omega, min(4, periods)) if periods >= 1 else {}
    if plot_out:
        from bevelrotor.report import export_figures

        # envelope: eq. (16) for a scenario; for a bare FMU only this run's own fitted amplitudes
        write_output(
            plot_out,
            "--plot",
            lambda p: export_figures.time_response_figure(
                {"t": run.t, "outputs": run.outputs},
                envelope or amps,
                p,
                title=f"{run.master}: torque {M0:g} N m at {omega:.4g} rad/s",
            ),
        )
    res = {
        "master": run.master,
        "steps": len(run.t) - 1,
        "excitation": {"input": u_name, "amplitude_Nm": M0, "omega_rad_s": omega},
        "start": "rest" if x0 is None else "periodic orbit",
        "amplitudes": amps,
    }
    if args.excitation == "unbalance":
        res["excitation"] = {"input": u_name, "mass_eccentricity_kg_m": M0, "omega_rad_s": omega}
    if src.suffix.lower() != ".fmu":  # a scenario: its bearings' clearances are known
        from bevelrotor.analysis import clearance

        nl = args.bearings == "nonlinear"
        res["bearings"], res["bearings_not_recorded"], exceed = clearance.simulate_report(
            model, speed, run.t, run.outputs, nl
        )
        res["linear_limit_gap_ratio"], res["linear_range_exceeded"] = clearance.LINEAR_LIMIT, exceed
        if exceed is not None:
            print(clearance.warning_line(exceed), file=sys.stderr)
    if run is not None and args.master == "newmark" and "mesh" in info:
        res["mesh"] = info["mesh"]
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        what = f"unbalance {M0:g} kg m" if args.excitation == "unbalance" else f"torque {M0:g} N m"
        print(
            f"{run.master}: {len(run.t) - 1} steps of {args.step:g} s, {what} at {omega:.4g} rad/s, start: {res['start']}"
        )
        if amps:
            print(
                text_table(
                    ["output", "steady amplitude (SI)"],
                    [[n, amps[n]] for n in names],
                    f"amplitudes fitted over the last {min(4, periods)} periods",
                )
            )


def cmd_crosscheck(args):
    from bevelrotor.cosim.crosscheck import MASTERS, METHODS_ALL, crosscheck
    from bevelrotor.util.progress import Progress

    masters = tuple(m.strip() for m in args.masters.split(",")) if args.masters is not None else tuple(MASTERS)
    bad = [m for m in masters if m not in MASTERS]
    if bad:
        raise BevelRotorError(f"--masters {bad[0]!r}: choose from {', '.join(MASTERS)}")
    _speed(args.speed)
    tol = args.tolerance
    if not (math.isfinite(tol) and tol > 0):
        raise BevelRotorError(f"--tolerance {tol:g}: must be a finite number > 0")
    pr = Progress("crosscheck", len(masters), quiet=args.quiet)
    with _located(args.scenario):
        res = crosscheck(args.scenario, args.speed, overrides=args.set or [], masters=masters, progress=pr)
    pr.close()
    series = res.pop("time_series")
    if args.series:
        res["time_series"] = series
    err = res.get("max_rel_error")
    passed = err is not None and math.isfinite(err) and err <= tol
    res["tolerance"] = tol
    res["passed"] = passed
    if args.json:
        print(json.dumps(res, indent=2, default=_finite_or_none))
        return 0 if passed else 1
    heads = {
        "control_freqresp": "control",
        "fmu_fmpy_cs": "fmpy CS (FMI 2)",
        "fmu_fmpy3_cs": "fmpy CS (FMI 3)",
        "fmu_libcosim": "libcosim",
        "modelica_rumoca": "rumoca",
    }
    cols = ["control_freqresp"] + [
        c for c in METHODS_ALL if c != "control_freqresp" and any(o.get(c) is not None for o in res["outputs"])
    ]
    rows = [[o["name"], o["freq_domain"], *[o.get(c) for c in cols]] for o in res["outputs"]]
    print(
        text_table(
            ["output", "eq. (16)", *[heads.get(c, c) for c in cols]],
            rows,
            f"steady amplitudes (SI) at {res['speed_rpm']:g} rpm, torque {res['excitation']['amplitude_Nm']:g} N m",
        )
    )
    w = res["worst"]
    print(
        f"max rel. error {res['max_rel_error']:.3g}"
        + (f" ({w['output']}, {w['method']})" if w else "")
        + (f": within the tolerance {tol:g}" if passed else f": ABOVE the tolerance {tol:g} (exit status 1)")
    )
    return 0 if passed else 1


def _finite_or_none(o):
    return o.item() if hasattr(o, "item") else str(o)


def register(sub):
    sp = sub.add_parser("export", help="write the state space as an FMU (FMI 2.0 ME+CS) and Modelica")
    sp.add_argument("scenario")
    sp.add_argument("--speed", type=float, help="rpm of rotor 1 (the operating point; not with --scheduled)")
    sp.add_argument("--scheduled", action="store_true", help="run-up FMU: rotor-1 speed an input over --from..--to rpm")
    sp.add_argument("--mesh-steps", type=int, metavar="N", help="periodic mesh: CS sub-steps per mesh period (2048)")
    sp.add_argument("--from", dest="from_", type=float, metavar="RPM", help="--scheduled: lowest speed [rpm]")
    sp.add_argument("--to", type=float, metavar="RPM", help="--scheduled: highest speed [rpm]")
    sp.add_argument(
        "--step", type=float, metavar="S", help="--scheduled: table step [s] (1e-4); --bearing-ports: SSP step (1e-6)"
    )
    sp.add_argument("--fmu", help="output .fmu path")
    sp.add_argument("--modelica", help="output folder: a self-contained Modelica package (library copied)")
    sp.add_argument("--ssp", help="output .ssp: the rotor FMU with a drive motor and a load (SSP 1.0)")
    sp.add_argument("--fmi-version", type=int, choices=[2, 3], default=2, help="FMI version of --fmu (default 2)")
    sp.add_argument(
        "--torque",
        type=float,
        metavar="NM",
        help="transmitted torque on rotor 1 [N m] (replaces [operating] torque): the operating point",
    )
    sp.add_argument("--power", type=float, metavar="W", help="transmitted power [W]: torque = P / Omega at --speed")
    sp.add_argument(
        "--axial-support",
        metavar="NODE:K",
        help="add a thrust bearing: axial spring K [N/m] at NODE (= [[supports]] kind = 'spring', "
        "direction = 'z'); --ssp adds one by default to a rotor that slides axially (none: refuse it)",
    )
    sp.add_argument(
        "--power-tolerance",
        type=float,
        metavar="FRAC",
        help="--ssp: largest relative difference of the load's and the rotor's power (default 0.01; inf: off)",
    )
    sp.add_argument(
        "--input",
        action="append",
        metavar="PORT",
        help="input port, e.g. torque:4, force_x:7 (repeatable; replaces the scenario's)",
    )
    sp.add_argument(
        "--output",
        action="append",
        metavar="PORT",
        help="output port, e.g. x:6, omega:8, reaction:'bearing 1', mesh_force:1, shaft_torque:3-4, "
        "reactions (repeatable; replaces the scenario's)",
    )
    sp.add_argument(
        "--max-frequency",
        type=float,
        metavar="HZ",
        help="reduce: keep eigenvalues up to HZ, static correction for the rest",
    )
    sp.add_argument("--set", action="append", metavar="KEY=VALUE")
    sp.add_argument("--force", action="store_true", help="overwrite existing files")
    sp.add_argument("--json", action="store_true")
    __import__("bevelrotor.cli.export_ports", fromlist=["x"]).add_arguments(sp)  # --bearing-ports (issue 17)
    from bevelrotor.cli.export_bearing import add_arguments  # --bearing-fmu NODE (issue 17): dispatches there

    add_arguments(sp, cmd_export)

    sp = sub.add_parser("simulate", help="time-domain run of the torque of eq. (18) through the FMU")
    sp.add_argument("source", help="scenario .toml or an exported .fmu")
    sp.add_argument(
        "--excitation",
        choices=["torque", "unbalance"],
        default="torque",
        help="torque of eq. (18) (default); unbalance: the scenario's, with --bearings nonlinear only",
    )
    sp.add_argument(
        "--bearings",
        choices=["linear", "nonlinear"],
        default="linear",
        help="--master newmark: plain journal bearings linear (default) or by the nonlinear short-bearing film "
        "force (tilting pads stay linear; docs/runup.md)",
    )
    sp.add_argument("--speed", type=float, required=True, help="rpm of rotor 1")
    sp.add_argument("--duration", type=float, required=True, help="[s]")
    sp.add_argument("--step", type=float, required=True, help="communication step [s]")
    sp.add_argument(
        "--master",
        choices=["fmpy", "fmpy3", "fmpy-me", "libcosim", "newmark", "exact", "auto"],
        default="fmpy",
        help="fmpy (FMI 2.0 CS), fmpy3 (FMI 3.0 CS), fmpy-me (FMI 2.0 ME, CVode), libcosim (FMI 2.0 CS); "
        "no FMU, a scenario: newmark (sparse HHT/Newmark, for large models), exact (exact discrete-time map, "
        "small models), auto (exact up to system.DENSE_MAX reduced DOF, newmark above)",
    )
    sp.add_argument("--alpha", type=float, help="--master newmark: HHT parameter in [-1/3, 0] (default 0: Newmark)")
    sp.add_argument("--foh", action="store_true", help="fmpy CS: send input derivatives (first-order hold)")
    sp.add_argument("--from-rest", action="store_true", help="start at rest instead of on the periodic orbit")
    sp.add_argument("--amplitude", type=float, help="M0 [N m] (default: the scenario's, or 100 for an FMU)")
    sp.add_argument("--order", type=int, default=1, help="n for an FMU source (default 1)")
    sp.add_argument("--input", help="input variable for an FMU source (default: its first input)")
    sp.add_argument("--csv", help="write the time series")
    sp.add_argument("--plot", help="write a figure")
    sp.add_argument("--set", action="append", metavar="KEY=VALUE")
    sp.add_argument("--force", action="store_true")
    sp.add_argument("--json", action="store_true")
    sp.add_argument("--quiet", action="store_true", help="no progress bar (--master newmark draws one)")
    sp.set_defaults(func=cmd_simulate)

    sp = sub.add_parser("crosscheck", help="time vs frequency domain on every output (FMU, libcosim, rumoca)")
    sp.add_argument("scenario")
    sp.add_argument("--speed", type=float, required=True, help="rpm of rotor 1")
    sp.add_argument("--masters", help="comma list of fmpy, fmpy3 (FMI 3.0), libcosim, rumoca (default all)")
    sp.add_argument("--series", action="store_true", help="include the fmpy time series in --json")
    sp.add_argument(
        "--tolerance",
        type=float,
        default=5e-3,
        help="largest acceptable relative error (default 5e-3); above it the exit status is 1",
    )
    sp.add_argument("--set", action="append", metavar="KEY=VALUE")
    sp.add_argument("--json", action="store_true")
    sp.add_argument("--quiet", action="store_true")
    sp.set_defaults(func=cmd_crosscheck)

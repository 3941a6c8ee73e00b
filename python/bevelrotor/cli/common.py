"""What every command shares: loading the scenario, checking speeds and counts, emitting text or
JSON, the progress line, the arguments of a scenario command. The bottom of :mod:`bevelrotor.cli`:
it imports no command module.

Speeds on the command line and in the output are r.p.m. of rotor 1 (labelled); everything
inside is SI.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

import bevelrotor  # noqa: F401  (single-threaded BLAS before numpy)
from bevelrotor import BevelRotorError
from bevelrotor.util.outputs import check_plot as _output_path  # noqa: F401 (used by the commands)
from bevelrotor.util.outputs import write_output as _write_output  # noqa: F401 (used by the commands)
from bevelrotor.util.progress import Progress

RPM = np.pi / 30.0
MAX_RPM = 1e7  # no machine turns faster; beyond it the eigenvalues overflow into inf / nan
MAX_POINTS = 100000  # speeds of a sweep, samples of a search: the memory and time a run may ask for


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        raise BevelRotorError(message)


def start_stop_count(text: str, what: str, example: str):
    """``START:STOP:COUNT`` -> (float, float, int), or a one-line error naming ``what``."""
    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        return float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise BevelRotorError(f"{what} {text!r}: expected START:STOP:COUNT {example}") from None


def _speeds(text: str, what: str = "--speeds"):
    """START:STOP:COUNT in rpm -> array [rad/s]."""
    a, b, n = start_stop_count(text, what, "in rpm, e.g. 0:5000:101")
    if not (math.isfinite(a) and math.isfinite(b)) or a < 0 or b <= a or n < 2:
        raise BevelRotorError(f"{what} {text!r}: need 0 <= START < STOP and COUNT >= 2")
    if b > MAX_RPM:
        raise BevelRotorError(f"{what} {text!r}: STOP must be <= {MAX_RPM:g} rpm")
    if n > MAX_POINTS:
        raise BevelRotorError(f"{what} {text!r}: COUNT must be <= {MAX_POINTS}")
    return np.linspace(a, b, n) * RPM


def _range(text: str, what="--range"):
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        a, b = float(parts[0]), float(parts[1])
    except ValueError:
        raise BevelRotorError(f"{what} {text!r}: expected START:STOP in rpm, e.g. 100:30000") from None
    if not (math.isfinite(a) and math.isfinite(b)) or a < 0 or b <= a:
        raise BevelRotorError(f"{what} {text!r}: need 0 <= START < STOP")
    if b > MAX_RPM:
        raise BevelRotorError(f"{what} {text!r}: STOP must be <= {MAX_RPM:g} rpm")
    return a * RPM, b * RPM


def _rpm(speed: float) -> float:
    """rad/s -> rpm, rounded to 1e-9 rpm so grid values print as typed."""
    return float(np.round(speed / RPM, 9))


def _positive_speed(v: float, what="--speed", zero=True) -> float:
    """A speed option in rpm -> rad/s: finite, >= 0 (> 0 unless ``zero``), <= MAX_RPM."""
    if not math.isfinite(v) or v < 0 or (not zero and v == 0):
        raise BevelRotorError(f"{what} {v:g}: must be a finite speed {'>=' if zero else '>'} 0 rpm")
    if v > MAX_RPM:
        raise BevelRotorError(f"{what} {v:g}: must be <= {MAX_RPM:g} rpm")
    return v * RPM


def _count(v, what, lo=1, hi=MAX_POINTS):
    """An integer option in [lo, hi]."""
    if v is None or not lo <= v <= hi:
        raise BevelRotorError(f"{what} {v}: must be an integer in [{lo}, {hi}]")
    return v


def _film_note(model, speed):
    """Note when ``speed`` [rad/s] is raised to the model's lowest speed (oil film at rest)."""
    if speed < model.min_speed:
        return (
            f"oil-film bearings carry no film at rest: {speed / RPM:g} rpm is evaluated at "
            f"{model.min_speed / RPM:g} rpm"
        )
    return ""


def _load(args):
    from bevelrotor.cli.limits import check_model_size
    from bevelrotor.scenario import load_scenario
    from bevelrotor.system import RotorTrain

    sc = load_scenario(args.scenario, args.set or [])
    axial = getattr(args, "axial_support", None)
    refuse_slide = axial is not None and str(axial).strip().lower() == "none"  # --axial-support none
    if refuse_slide:
        axial = None
    speed = getattr(args, "speed", None)
    speed = speed * math.pi / 30 if speed and math.isfinite(speed) and speed > 0 else None
    given = any(getattr(args, k, None) is not None for k in ("torque", "power")) or axial is not None
    if given or (sc.train.power is not None and getattr(args, "command", None) == "export" and speed is not None):
        from bevelrotor.export import operating_point  # export's operating point: --torque, --power, --axial-support

        sc = operating_point.apply(
            sc,
            speed=speed,
            torque=getattr(args, "torque", None),
            power=getattr(args, "power", None),
            axial_support=axial,
        )
    model = RotorTrain(sc.train)
    check_model_size(model, getattr(args, "command", None))
    # the drivetrain SSP only: its motor and load hold the twist, so an axial slide is all that is
    # left to hold; a --bearing-ports SSP has neither (its free modes are stated, not held)
    drivetrain = getattr(args, "ssp", None) and not getattr(args, "bearing_ports", False)
    if drivetrain and axial is None and not refuse_slide and speed is not None:
        sc, model = _default_thrust_bearing(args, sc, model, speed)
    return sc, model


def _default_thrust_bearing(args, sc, model, speed):
    """--ssp of a rotor that slides axially: add the default thrust bearing and say so in one line
    (:mod:`bevelrotor.export.thrust_bearing`)."""
    from bevelrotor.export import operating_point, thrust_bearing
    from bevelrotor.system import RotorTrain

    with _located(args.scenario):
        tbs = thrust_bearing.choose(model, speed, thrust_bearing.load_node(sc, model, speed, args.input or None))
    if not tbs:
        return sc, model
    for tb in tbs:
        sc = operating_point.apply(sc, axial_support=tb.text, support_name=thrust_bearing.DEFAULT_NAME)
        print(f"bevelrotor: {tb.line()}", file=sys.stderr)
    args.thrust_bearings = [{"rotor": tb.rotor, "node": tb.node, "k_N_m": tb.k} for tb in tbs]
    return sc, RotorTrain(sc.train)


def _finite(o, where=""):
    """``o`` with numpy scalars/arrays as Python values and +-inf as null (no such value, e.g. a
    mode that does not exist); a NaN is a numerical failure and an error, never printed."""
    if isinstance(o, dict):
        return {k: _finite(v, f"{where}.{k}" if where else str(k)) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite(v, f"{where}[{i}]") for i, v in enumerate(o)]
    if isinstance(o, np.ndarray):
        return _finite(o.tolist(), where)
    if isinstance(o, (np.floating, np.integer)):
        o = o.item()
    if isinstance(o, float) and not math.isfinite(o):
        if math.isnan(o):
            raise BevelRotorError(
                f"result {where}: not a number (NaN): the model is numerically degenerate "
                "(check extreme stiffness, mass or size values)"
            )
        return None
    return o


def _emit(args, data, text: str):
    data = _finite(data)
    if args.json:
        print(json.dumps(data, indent=2, default=_jsonable, allow_nan=False))
    else:
        print(text)


def _jsonable(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def _progress(args, label, total):
    return Progress(label, total, quiet=getattr(args, "quiet", False))


# ------------------------------------------------------------------ subcommands


def scenario_args(sp):
    """The arguments every scenario command takes: the file, --set, --json, --quiet."""
    sp.add_argument("scenario", help="scenario TOML file")
    sp.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a scenario value by dotted path (repeatable), e.g. meshes.0.spiral_angle_deg=20",
    )
    sp.add_argument("--json", action="store_true", help="machine-readable JSON output")
    sp.add_argument("--quiet", action="store_true", help="no progress bar")
    return sp


def _located(scenario):
    """Re-raise a :class:`BevelRotorError` from the export / harness modules with the scenario
    file in front when it names no file or option of its own (``export.inputs[0]: ...``)."""
    import contextlib

    @contextlib.contextmanager
    def ctx():
        try:
            yield
        except BevelRotorError as e:
            msg = str(e)
            head = msg.split(":", 1)[0]
            if scenario and not (head.startswith("--") or head.endswith((".toml", ".fmu", ".ssp")) or "/" in head):
                raise BevelRotorError(f"{scenario}: {msg}") from None
            raise

    return ctx()


def _scenario_model(args):
    """The scenario and model of ``args.scenario`` (:func:`_load`, under the name the export commands use)."""
    return _load(args)

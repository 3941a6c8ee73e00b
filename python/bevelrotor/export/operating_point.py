"""One operating point for the whole train: speed, transmitted torque, and the supports a system needs.

An exported rotor is a linear model about steady rotation at one speed *and one transmitted
torque*: the torque's tooth forces load the bearings statically (:mod:`bevelrotor.analysis.statics`),
which sets the oil-film eccentricities and so the bearing coefficients, i.e. the dynamics.
A drivetrain co-simulation must put the motor and the load at the same point; this module
carries the point from the command line into the scenario:

* ``torque`` T [N m] on rotor 1 (``[operating] torque`` in the scenario, ``--torque``), or
  ``power`` P [W] (``--power``), converted at the export speed Omega_1: T = P / Omega_1 (rotor 1
  spins about its +z; T > 0 puts the power in at rotor 1 and takes it out at the load end);
* ``axial_support`` (``--axial-support NODE:K``): a thrust bearing, an axial spring of stiffness
  K [N/m] at NODE, i.e. exactly the scenario entry ``[[supports]] node = NODE, kind = "spring",
  direction = "z", k = K`` (that entry is the scenario key). A rotor without an axial support
  whose axial motion the bevel mesh ties to the twist has a free axial slide (a rigid-body mode):
  a system with it drifts, and :func:`bevelrotor.export.ssp.write_ssp` refuses it.

The scenario is re-validated with the added keys, so a bad node or a conflicting support gets the
scenario's own one-line error.
"""

from __future__ import annotations

import copy
import math

from bevelrotor import BevelRotorError

#: name of the support ``--axial-support`` adds
THRUST_BEARING = "thrust bearing (--axial-support)"


def torque_tag(torque: float) -> str:
    """``3410.4`` -> ``3410Nm``, ``-50`` -> ``m50Nm`` (identifier-safe, 4 significant digits)."""
    txt = f"{torque:.4g}"
    if "e" in txt:
        txt = f"{torque:.0f}"
    return txt.replace(".", "p").replace("-", "m").replace("+", "") + "Nm"


def parse_axial_support(text: str) -> tuple[str, float]:
    """``"8:1e9"`` -> ("8", 1e9): node label and axial stiffness [N/m] of ``--axial-support``."""
    node, sep, k = str(text).rpartition(":")
    try:
        kv = float(k)
    except ValueError:
        kv = math.nan
    if not sep or not node or not (math.isfinite(kv) and kv > 0):
        raise BevelRotorError(
            f"--axial-support {text!r}: expected NODE:K with K > 0 the axial stiffness in N/m, e.g. 8:1e9"
        )
    return node, kv


def _node_value(sc, label: str):
    """The node label as the scenario spells it (an integer label when the scenario uses them)."""
    for r in sc.train.rotors:
        for nd in r.nodes:
            if str(nd) == label:
                return nd
    raise BevelRotorError(f"--axial-support {label}:...: no node {label!r} in the scenario")


def apply(
    sc,
    *,
    speed: float | None = None,
    torque: float | None = None,
    power: float | None = None,
    axial_support: str | None = None,
    support_name: str = THRUST_BEARING,
):
    """The scenario at the operating point given on the command line (a new, re-validated Scenario).

    Parameters
    ----------
    sc : Scenario
    speed : float, optional
        Rotor-1 speed [rad/s]; needed for ``power``.
    torque : float, optional
        Transmitted torque on rotor 1 [N m]; replaces ``[operating] torque``.
    power : float, optional
        Transmitted power [W]: torque = power / speed.
    axial_support : str, optional
        ``NODE:K``: add a thrust bearing (axial spring K [N/m]) at NODE.
    support_name : str
        Its name in the scenario (the SSP export's default one says so,
        :data:`bevelrotor.export.thrust_bearing.DEFAULT_NAME`).
    """
    what = "--power"
    scenario_power = getattr(sc.train, "power", None)
    if torque is None and power is None and scenario_power is not None and speed is not None:
        power, what = scenario_power, "operating.power"  # converted at the export speed
    if torque is None and power is None and not axial_support:
        return sc
    from bevelrotor.scenario.parse import (
        _parse,  # the loader's own validation, keeping the file's path
    )
    from bevelrotor.scenario.schema import MAGNITUDES

    raw = copy.deepcopy(sc.raw)
    if torque is not None and power is not None:
        raise BevelRotorError("--torque, --power: give one of them (the torque is P / Omega at the export speed)")
    lo, hi = MAGNITUDES["torque"]
    if power is not None:
        if not math.isfinite(power):
            raise BevelRotorError(f"{what} {power}: must be a finite number [W]")
        if speed is None:
            raise BevelRotorError(f"{what}: needs --speed (the torque is P / Omega); give --torque with --scheduled")
        torque = float(power) / float(speed)
        if torque and not lo <= abs(torque) <= hi:
            raise BevelRotorError(
                f"{what} {power:g}: at {float(speed) * 30 / math.pi:g} rpm a torque of {torque:g} N m, outside the "
                f"plausible range [{lo:g}, {hi:g}] N m"
            )
    elif torque is not None:
        if not math.isfinite(torque):
            raise BevelRotorError(f"--torque {torque}: must be a finite number [N m]")
        if torque and not lo <= abs(torque) <= hi:
            raise BevelRotorError(f"--torque {torque:g}: outside the plausible range [{lo:g}, {hi:g}] N m")
    if torque is not None:
        op = raw.setdefault("operating", {})
        op.pop("power", None)  # --torque/--power (or the export speed) replace [operating] power
        op["torque"] = float(torque)
    if axial_support:
        label, k = parse_axial_support(axial_support)
        node = _node_value(sc, label)
        sups = raw.setdefault("supports", [])
        for s in sups:
            if s.get("node") == node and (
                s.get("kind") == "rigid"
                and "z" in s.get("directions", ())
                or s.get("kind") == "spring"
                and s.get("direction") == "z"
            ):
                raise BevelRotorError(
                    f"--axial-support {axial_support}: node {label} already has an axial "
                    f"support ({s.get('name') or s.get('kind')})"
                )
        sups.append({"name": support_name, "node": node, "kind": "spring", "direction": "z", "k": float(k)})
    src = str(sc.path) if sc.path is not None else sc.name
    return _parse(raw, src, path=sc.path)


def operating_power(lm) -> float | None:
    """The rotor model's transmitted power at its operating point [W] (None: not stated)."""
    p = lm.meta.get("power_W")
    return None if p is None else float(p)

"""``[operating]``: the steady torque (or power) the train transmits, whose tooth forces load the bearings."""

from __future__ import annotations

import math

from bevelrotor.scenario.schema import MAGNITUDES, _Table


def _parse_operating(ctx, value, speed) -> dict:
    """``{"torque": T, "power": P or None}``: ``power`` [W] is the torque P / Omega_1 at the
    scenario's speed ``speed`` [rad/s of rotor 1] (None: no speed; the torque stays None and the
    export speed converts it); both keys given is an error naming both."""
    t = _Table(ctx, value, ("operating",), "operating")
    if t.has("torque") and t.has("power"):
        raise ctx.error(
            ("operating",), "operating.torque, operating.power: give one of them (the torque is P / Omega_1)"
        )
    if not t.has("power"):
        return {"torque": t.num("torque", 0.0), "power": None}
    p = t.num("power")
    if not p or speed is None:
        return {"torque": 0.0 if not p else None, "power": p}
    torque = p / speed
    lo, hi = MAGNITUDES["torque"]
    if not lo <= abs(torque) <= hi:
        raise ctx.error(
            t.p("power"),
            f"{p:g} W at {speed * 30 / math.pi:g} rpm is a torque of {torque:g} N m, outside the plausible "
            f"range [{lo:g}, {hi:g}] N m",
        )
    return {"torque": torque, "power": p}

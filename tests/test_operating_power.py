"""``[operating] power`` (issue 16 item 1): the transmitted power as the operating point, T = P / Omega_1.

The same model, bit for bit, as ``--power P`` and as ``[operating] torque = P / Omega_1`` at the
export speed; at the scenario's ``[analysis] speed_rpm`` for the other analyses; refused (one line,
naming the key or the option) when both keys are given, when the torque it makes is implausible,
and when there is no speed to convert it at.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest

from bevelrotor import BevelRotorError
from bevelrotor.export import operating_point as op
from bevelrotor.export.statespace import from_scenario
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

CMD = [sys.executable, "-m", "bevelrotor.cli"]
SC = "scenarios/paper_oilfilm.toml"
RPM = math.pi / 30


def run(*args):
    return subprocess.run([*CMD, *args], capture_output=True, text=True)


def _model(sc, speed):
    return from_scenario(sc, RotorTrain(sc.train), speed)


@pytest.mark.parametrize("rpm", [2800.0, 2000.0])
def test_power_key_is_the_torque_P_over_Omega_at_the_export_speed(rpm):
    """--power P, [operating] power = P and [operating] torque = P / Omega_1: one model (2800 rpm is
    also the scenario's [analysis] speed; at 2000 rpm the export speed replaces it)."""
    w, P = rpm * RPM, 1e6
    by_key = op.apply(load_scenario(SC, [f"operating.power={P!r}"]), speed=w)
    by_flag = op.apply(load_scenario(SC), speed=w, power=P)
    by_torque = load_scenario(SC, [f"operating.torque={P / w!r}"])
    a, b, c = _model(by_key, w), _model(by_flag, w), _model(by_torque, w)
    assert by_key.train.torque == pytest.approx(P / w, rel=1e-15)
    assert a.name == b.name == c.name and a.name.endswith(f"_{int(rpm)}rpm_{P / w:.0f}Nm")
    assert np.array_equal(a.A, b.A) and np.array_equal(a.A, c.A)
    assert a.meta["power_W"] == pytest.approx(P, rel=1e-12)


def test_power_key_uses_the_analysis_speed_for_the_other_analyses():
    sc = load_scenario(SC, ["operating.power=1e6"])
    assert sc.analysis["speed"] == pytest.approx(2800 * RPM)
    assert sc.train.torque == pytest.approx(1e6 / (2800 * RPM), rel=1e-15) and sc.train.power == 1e6
    # the bearings see the tooth forces of that torque: the static loads change
    idle = RotorTrain(load_scenario(SC).train)
    loaded = RotorTrain(sc.train)
    ra, rb = loaded.static_reactions, idle.static_reactions
    assert max(float(np.max(np.abs(np.asarray(ra[k]) - np.asarray(rb[k])))) for k in rb) > 100.0  # N


def test_power_without_a_speed_is_refused_naming_the_key():
    sc = load_scenario(SC)
    train = dataclasses.replace(sc.train, torque=None, power=1e6)
    with pytest.raises(BevelRotorError, match=r"operating\.power 1e\+06 W: .*needs a speed.*operating\.torque"):
        RotorTrain(train)


def test_both_keys_refused_in_one_line(tmp_path):
    r = run(
        "export", SC, "--speed", "2800", "--set", "operating.power=1e6", "--set", "operating.torque=3",
        "--fmu", str(tmp_path / "x.fmu"),
    )  # fmt: skip
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "operating.torque, operating.power: give one of them" in r.stderr


@pytest.mark.parametrize(
    "args,message",
    [
        (["--power", "1e30"], "--power 1e+30: at 2800 rpm a torque of 3.41046e+27 N m, outside the plausible range"),
        (["--torque", "1e30"], "--torque 1e+30: outside the plausible range"),
        (["--set", "operating.power=1e30"], "operating.power: |1e+30| is outside the plausible range"),
    ],
)
def test_implausible_power_names_the_option_or_the_key(args, message, tmp_path):
    r = run("export", SC, "--speed", "2800", *args, "--fmu", str(tmp_path / "x.fmu"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and message in r.stderr, r.stderr


def test_power_key_out_of_range_at_the_export_speed_names_the_key(tmp_path):
    """1e12 W is a plausible power, but at 1 rpm it is a 9.5e12 N m torque: refused, naming operating.power."""
    r = run("export", SC, "--speed", "1", "--set", "operating.power=1e12", "--fmu", str(tmp_path / "x.fmu"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "operating.power 1e+12: at 1 rpm a torque of 9.5493e+12 N m, outside the plausible range" in r.stderr

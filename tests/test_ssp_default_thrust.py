"""The default ``bevelrotor export --ssp`` of the paper scenario (issue 16 item 2): a rotor that only
slides axially gets a thrust bearing at its bearing node nearest the load (rotor 2, node 8,
k = 1e9 N/m), the command says so in one line, and the package runs 60 s with the speed ratio at
the gear ratio 3 and the power balanced."""

from __future__ import annotations

import math
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from bevelrotor.cosim import longrun as LR
from bevelrotor.export import operating_point as op
from bevelrotor.export import thrust_bearing as tb
from bevelrotor.export.ssp import read_ssd, system_spec
from bevelrotor.export.statespace import from_scenario
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

CMD = [sys.executable, "-m", "bevelrotor.cli"]
SC = "scenarios/paper_oilfilm.toml"
SPEED = 2800 * math.pi / 30


def run(*args):
    return subprocess.run([*CMD, *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def default_package(tmp_path_factory):
    out = tmp_path_factory.mktemp("default_ssp") / "t.ssp"
    r = run("export", SC, "--speed", "2800", "--ssp", str(out))
    assert r.returncode == 0, r.stderr
    return out, r


def test_default_ssp_adds_the_thrust_bearing_and_says_so_in_one_line(default_package):
    out, r = default_package
    lines = [ln for ln in r.stderr.splitlines() if "slides axially" in ln]
    assert lines == [
        "bevelrotor: rotor2 slides axially: the SSP holds it with a thrust bearing at node 8, k = 1e+09 N/m "
        "(axial spring, no damping); --axial-support NODE:K to choose, --axial-support none to refuse instead"
    ]
    assert "free axial slide" not in r.stdout  # only the twist is left, closed by the motor and the load
    with zipfile.ZipFile(out) as z:
        ssd = z.read("SystemStructure.ssd").decode()
    assert "thrust bearing (export --ssp default): axial spring k = 1e+09 N/m, c = 0 N s/m at node 8" in ssd


def test_axial_support_none_refuses_naming_the_mode_and_the_key(tmp_path):
    out = tmp_path / "x.ssp"
    r = run("export", SC, "--speed", "2800", "--ssp", str(out), "--axial-support", "none")
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "free axial slide of rotor2" in r.stderr and "--axial-support 8:K" in r.stderr
    assert not out.exists()


def test_standalone_fmu_is_unchanged_and_states_its_slide(tmp_path):
    r = run("export", SC, "--speed", "2800", "--fmu", str(tmp_path / "r.fmu"), "--json")
    assert r.returncode == 0, r.stderr
    assert "slides axially" not in r.stderr
    import json

    res = json.loads(r.stdout)
    assert res["rigid_body_modes"] == 2 and res["thrust_bearings"] == []


@pytest.mark.parametrize(
    "scenario,rotor,node",
    [("scenarios/paper_oilfilm.toml", "rotor2", 8), ("scenarios/paper.toml", "rotor2", 8)],
)
def test_the_rule_picks_the_bearing_node_nearest_the_load_flange(scenario, rotor, node):
    sc = load_scenario(scenario)
    model = RotorTrain(sc.train)
    got = tb.choose(model, SPEED, tb.load_node(sc, model, SPEED))
    assert [(t.rotor, t.node, t.k) for t in got] == [(rotor, node, tb.DEFAULT_STIFFNESS)]
    # with the load flange elsewhere on rotor 2 (node 6's bearing side), the thrust bearing follows it
    assert tb.choose(model, SPEED, 6)[0].node == 6
    # a rotor held axially: nothing to add
    held = RotorTrain(op.apply(sc, axial_support="8:1e9").train)
    assert tb.choose(held, SPEED, 8) == []


def _default_rotor():
    """The rotor the default command packs (the same scenario entries, the same model)."""
    sc = op.apply(load_scenario(SC), axial_support="8:1e9", support_name=tb.DEFAULT_NAME)
    return from_scenario(sc, RotorTrain(sc.train), SPEED)


def test_default_package_60s_ratio_and_power_balance(default_package):
    """60 s of the package as packed (full 92-state model, default step 1e-5 s) in the Python
    replica of libcosim's Jacobi scheme: the speed ratio within 1e-6 of 3 and no drift. The power
    balance converges as O(h) (the explicit coupling's delay): 2.6e-4 at the default 1e-5 s (the
    unloaded train's mean power is 0.24 W beside 73 W of oscillating power), < 1e-4 at 2.5e-6 s."""
    out, _ = default_package
    lm = _default_rotor()
    info = read_ssd(out)
    assert info["default_experiment"]["step"] == pytest.approx(1e-5)
    assert f'"{lm.name}' in zipfile.ZipFile(out).read("SystemStructure.ssd").decode()
    res = {}
    for h in (1e-5, 2.5e-6):
        spec = system_spec(lm, step=h, stop=60.0)
        runh = LR.jacobi_run(spec, 60.0, every=20000, window=1.0)
        res[h] = LR.drivetrain_balance(runh, spec)
        assert res[h]["ratio_error"] < 1e-6
        assert res[h]["z_max_m"] < 1e-5 and res[h]["z_change_last_half_m"] < 1e-7
    assert res[1e-5]["power_balance"] < 5e-4
    assert res[2.5e-6]["power_balance"] < 1e-4
    assert res[2.5e-6]["power_balance"] < 0.5 * res[1e-5]["power_balance"]  # converging with h


def test_default_package_runs_in_libcosim_as_the_replica(default_package):
    out, _ = default_package
    spec = system_spec(_default_rotor(), step=1e-5, stop=0.05)
    lc = LR.libcosim_run(out, 0.05, every=1000, window=0.02)
    py = LR.jacobi_run(spec, 0.05, every=1000, window=0.02)
    for inst, name in (("motor", "tau"), ("rotor", "n4_omega"), ("rotor", "n8_omega"), ("rotor", "n8_z")):
        ref = py.yw[inst][name]
        assert np.max(np.abs(lc.yw[inst][name] - ref)) <= 1e-8 * np.max(np.abs(ref))

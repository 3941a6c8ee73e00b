"""Nonlinear journal bearings together with the periodic mesh (one Newton iteration per step over
the journal DOFs and the mesh deflection; analysis/mesh_runup.py, scenarios/paper_mesh_oilfilm.toml).

Checks that can fail:

* small bearing amplitudes (STE 1 nm, journal orbits ~1e-13..1e-10 m in a 50 um clearance): the
  nonlinear-film run equals the linear-bearing periodic-mesh run (the same stepper, the eight
  coefficients in the linear part) to 1e-3 on every output, and the difference doubles with the
  STE (second order: the film's nonlinearity, not a mismatch of the linear limit);
* no variation, no STE, no backlash: the stacked run equals today's nonlinear-bearing run
  (nonlinear_bearings.run on the scenario without the table) to 1e-8;
* the CLI (simulate and runup with --bearings nonlinear) keeps the clearance outputs
  (eccentricity ratio per journal) and adds the mesh block.
"""

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bevelrotor.analysis import mesh_runup
from bevelrotor.analysis import nonlinear_bearings as nb
from bevelrotor.analysis import runup as ru
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper_mesh_oilfilm.toml"
RPM = np.pi / 30
NODES = [1, 3, 4, 6, 8]


def _scenario(sets=()):
    sc = load_scenario(SCENARIO, list(sets))
    return sc, RotorTrain(sc.train)


def _worst(a, b):
    return max(
        np.abs(b["Y"][:, i] - a["Y"][:, i]).max() / np.abs(a["Y"][:, i]).max()
        for i in range(len(a["keys"]))
        if np.abs(a["Y"][:, i]).max() > 0
    )


def test_small_orbits_nonlinear_film_equals_linear_bearings_with_the_periodic_mesh():
    errs = []
    for ste in (1e-9, 2e-9):
        sc, model = _scenario([f'meshes.0.periodic={{stiffness_variation="iso", ste=[[1, {ste}, 0.0]]}}'])
        prof = ru.SpeedProfile.constant(2800 * RPM, 0.01)
        lin = mesh_runup.run(model, prof, [], NODES, step=1e-5, x0="orbit", bearings="linear")
        non = mesh_runup.run(model, prof, [], NODES, step=1e-5, x0="orbit", bearings="nonlinear")
        errs.append(_worst(lin, non))
        assert np.abs(non["dte"] - lin["dte"]).max() < 1e-6 * np.abs(lin["dte"]).max()
        assert len(non["info"]["max_eccentricity_ratio"]) == 2  # the two journals, e/c recorded
    assert errs[0] < 1e-3
    assert errs[1] / errs[0] == pytest.approx(2.0, rel=0.05)


def test_constant_mesh_table_equals_todays_nonlinear_bearing_run():
    sc, model = _scenario(['meshes.0.periodic={stiffness_variation="none"}'])
    m = dataclasses.replace(sc.train.meshes[0], periodic=None)
    plain = RotorTrain(dataclasses.replace(sc.train, meshes=[m]))
    loads = ru.scenario_loads(model, sc, "unbalance")
    prof = ru.SpeedProfile.ramp(2800 * RPM, 2900 * RPM, 0.02)
    today = nb.run(plain, prof, loads, NODES, step=1e-4, x0="orbit")
    both = mesh_runup.run(model, prof, loads, NODES, step=1e-4, x0="orbit", bearings="nonlinear")
    assert _worst(today, both) < 1e-8
    assert np.abs(both["ecc"] - today["ecc"]).max() < 1e-10


def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "bevelrotor.cli", *map(str, args)], capture_output=True, text=True, cwd=ROOT
    )


def test_simulate_and_runup_cli_with_both_nonlinearities():
    p = _cli(
        "simulate", SCENARIO, "--master", "newmark", "--bearings", "nonlinear", "--excitation", "unbalance",
        "--speed", "2800", "--duration", "0.005", "--step", "1e-5", "--json",
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["mesh"]["dte_max_m"] > 0 and "periodic mesh" in d["master"]
    ecc = {b["node"]: b for b in d["bearings"]}
    assert {1, 3} <= set(ecc) and all("eccentricity_ratio" in ecc[n] for n in (1, 3))
    p = _cli(
        "runup", SCENARIO, "--bearings", "nonlinear", "--from", "2800", "--to", "2850",
        "--duration", "0.025", "--step", "2e-5", "--json",
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["info"]["mesh"]["dte_max_m"] > 0
    brg = {b["node"]: b for b in d["envelope"]["bearings"]}
    assert brg[1]["model"] == "nonlinear" and len(brg[1]["eccentricity_ratio"]) == len(d["envelope"]["speed_rpm"])

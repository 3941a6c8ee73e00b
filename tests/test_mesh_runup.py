"""Run-up with the periodic mesh k(tau), e(tau) and backlash (analysis/mesh_runup.py).

Checks that can fail:

* at constant speed the run-up (Newmark/Newton hook, mesh angle from the integrated speed, loads
  of the run-up) equals the fixed-speed integrator of ``simulate --master newmark``
  (mesh_transient.torque_run), full contact and with backlash, to 1e-8;
* a table that varies nothing gives today's run-up (the exponential integrator on the scenario
  without the table) to 1e-10; forced through the Newmark path it converges to it as h^2;
* a slow run-up through the paper system's mesh-order resonance (the mesh mode at 12870 rad/s,
  zeta = 2.8 %) peaks at the harmonic-balance steady amplitude (mesh_hill) within 2 % at the
  dimensionless sweep rate eta = z1 Omega' / omega_n^2 = 0.033 zeta^2 (quasi-static: eta << zeta^2),
  and a fast one (eta = 0.33 zeta^2) stays 5 % below it (the tolerance can tell them apart).
"""

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from bevelrotor import BevelRotorError
from bevelrotor.analysis import mesh_hill, mesh_runup, mesh_transient
from bevelrotor.analysis import mesh_periodic as mp
from bevelrotor.analysis import runup as ru
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

ROOT = Path(__file__).resolve().parents[1]
RPM = np.pi / 30
SINE = 'meshes.0.periodic={stiffness_variation="sine", amplitude=0.1, ste=[[1, 1e-6, 0.0], [2, 3e-7, 0.0]]%s}'


def _scenario(sets=()):
    sc = load_scenario(ROOT / "scenarios" / "paper_mesh.toml", list(sets))
    return sc, RotorTrain(sc.train)


@pytest.mark.parametrize("backlash", [0.0, 3e-6])
def test_constant_speed_runup_equals_simulate_newmark(backlash):
    sc, model = _scenario([SINE % (f", backlash={backlash}" if backlash else "")])
    speed, h, T = 2800 * RPM, 5e-6, 0.006
    ref, _, info = mesh_transient.torque_run(sc, model, speed, T, h)
    loads = ru.scenario_loads(model, sc, "torque")
    r = mesh_runup.run(model, ru.SpeedProfile.constant(speed, T), loads, [4, 8], step=h, x0="orbit")
    from bevelrotor.export.ports import ident

    out = ref.outputs
    worst = 0.0
    for i, (nd, d) in enumerate(r["keys"]):
        name = f"n{ident(nd)}_{d}"
        if name in out:
            worst = max(worst, np.abs(r["Y"][:, i] - out[name]).max() / np.abs(out[name]).max())
    worst = max(worst, np.abs(r["dte"] - ref.dte).max() / np.abs(ref.dte).max())
    worst = max(worst, np.abs(r["mesh_force"] - ref.mesh_force).max() / np.abs(ref.mesh_force).max())
    assert worst < 1e-8
    if backlash:  # the band is crossed: the comparison includes the contact state
        assert 0 < r["mesh"]["contact_loss_fraction"] == pytest.approx(info["mesh"]["contact_loss_fraction"])


def _without_table(sc):
    m = dataclasses.replace(sc.train.meshes[0], periodic=None)
    return RotorTrain(dataclasses.replace(sc.train, meshes=[m] + list(sc.train.meshes[1:])))


def test_mean_mesh_table_is_todays_runup_and_newmark_converges_to_it():
    sc, model = _scenario(['meshes.0.periodic={stiffness_variation="none"}'])
    plain = _without_table(sc)
    prof = ru.SpeedProfile.ramp(2800 * RPM, 2900 * RPM, 0.03)
    loads = ru.scenario_loads(model, sc, "torque")
    nodes = [1, 4, 8]
    today = ru.simulate(plain, prof, loads, nodes, step=1e-5, x0="orbit")
    res = mesh_runup.runup_result(model, prof, loads, nodes, step=1e-5, x0="orbit")
    for k, v in today.outputs.items():
        assert np.abs(res.outputs[k] - v).max() <= 1e-10 * max(np.abs(v).max(), 1e-300)
    with pytest.raises(BevelRotorError, match="periodic"):
        ru.simulate(model, prof, loads, nodes, step=1e-5)  # never silently the mean mesh
    # the Newmark path with the same (constant) mesh: Newmark's h^2 error against the exact steps
    errs = []
    for h in (1e-5, 5e-6):
        ex = ru.simulate(plain, prof, loads, nodes, step=h, x0="orbit")
        nw = mesh_runup.runup_result(model, prof, loads, nodes, step=h, x0="orbit", method="newmark")
        k = (8, "theta")
        errs.append(np.abs(nw.outputs[k] - ex.outputs[k]).max() / np.abs(ex.outputs[k]).max())
    assert errs[1] < 1e-3
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.25)


def _hb_half_pp(model, pm, rpm):
    r = mesh_hill.response(model, rpm * RPM, pm, 6)
    t = np.linspace(0, 2 * np.pi / r.omega, 400)
    p = np.arange(-6, 7)
    d = np.real(np.exp(1j * r.omega * np.multiply.outer(t, p)) @ r.dte)
    return 0.5 * (d.max() - d.min())


@pytest.fixture(scope="module")
def resonance():
    sc, model = _scenario(['meshes.0.periodic={stiffness_variation="sine", amplitude=0.1, ste=[[1, 1e-6, 0.0]]}'])
    pm = mp.single_periodic_mesh(model)
    o = minimize_scalar(lambda x: -_hb_half_pp(model, pm, x), bounds=(1990, 2100), method="bounded")
    return model, o.x, -o.fun


@pytest.mark.parametrize("duration, quasi_static", [(0.25, True), (0.025, False)])
def test_slow_runup_peaks_at_the_harmonic_balance_amplitude(resonance, duration, quasi_static):
    """1980 -> 2150 rpm (mesh orders 60 x: 12440 -> 13500 rad/s, through the 2042 rpm mesh-mode
    peak only; the lightly damped modes at 11584 and 12110 rad/s lie below). 0.25 s is 680 rpm/s,
    eta = 60 Omega' / omega_n^2 = 2.6e-5 = 0.033 zeta^2."""
    model, rpm_peak, amp_peak = resonance
    prof = ru.SpeedProfile.ramp(1980 * RPM, 2150 * RPM, duration)
    r = mesh_runup.run(model, prof, [], [4], step=2e-5, x0="orbit")
    s, a = mesh_runup.mesh_cycles(r)
    i = int(a.argmax())
    if quasi_static:
        assert a[i] == pytest.approx(amp_peak, rel=0.02)
        assert s[i] / RPM == pytest.approx(rpm_peak, rel=0.005)
    else:
        assert a[i] < 0.97 * amp_peak  # too fast: the resonance is not built up (measured -5 %)


def test_runup_cli_with_the_periodic_mesh():
    cmd = [sys.executable, "-m", "bevelrotor.cli", "runup", str(ROOT / "scenarios" / "paper_mesh.toml")]
    args = ["--from", "2800", "--to", "2900", "--duration", "0.045", "--step", "2e-5", "--json"]
    p = subprocess.run(cmd + args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    m = d["info"]["mesh"]
    assert m["dte_max_m"] > 0 and m["contact_loss_fraction"] == 0.0
    assert len(m["envelope"]["dte_m"]) == len(d["envelope"]["speed_rpm"]) >= 2
    p = subprocess.run(cmd + args + ["--bearings", "nonlinear"], capture_output=True, text=True)
    assert p.returncode == 2 and "no plain journal bearing" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    p = subprocess.run(cmd + args[:-3] + ["--step", "1e-4"], capture_output=True, text=True)  # 3.4 steps per period
    assert p.returncode == 2 and "steps per mesh period" in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_runup_figure_gets_the_mesh_row(tmp_path):
    from bevelrotor.report.runup_figures import runup_figure

    sc, model = _scenario()
    prof = ru.SpeedProfile.ramp(2800 * RPM, 2900 * RPM, 0.045)
    res = mesh_runup.runup_result(model, prof, ru.scenario_loads(model, sc, "unbalance"), [4, 8], step=2e-5)
    env = res.info["mesh"]["envelope"]
    fig = runup_figure(res, tmp_path / "r.png", mesh=env)
    assert (tmp_path / "r.png").exists()
    np.testing.assert_allclose(fig.data["mesh"]["dte_m"], env["dte_m"])
    assert np.all(np.asarray(env["mesh_force_N"]) > 0)

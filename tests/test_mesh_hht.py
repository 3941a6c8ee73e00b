"""HHT-alpha with the periodic mesh and backlash (mesh_transient.integrate(alpha=...), simulate --alpha).

Checks that can fail:

* the integrator is the HHT scheme with the mesh force weighted as an internal force
  ((1 + alpha) at t_n+1, -alpha at t_n): on the Mathieu pair (time-varying k) it equals the
  textbook three-equation matrix form of the scheme (written out here with k(t_n), k(t_n+1)) to
  1e-12;
* numerical damping: with the mode unresolved (omega h = 78.5) the amplitude falls per step by
  Hilber-Hughes-Taylor's rho_inf = (1 + alpha) / (1 - alpha) (within 1 %);
* the resolved parametric growth is kept: inside the Mathieu pair's first tongue the growth rate
  per mesh period with alpha = -0.1 and alpha = 0 equal the Floquet exponent within 0.2 % at 64
  steps per mesh period (measured 0.08 %, 0.11 %) and 1 % at 32 (0.4 %, 0.6 %);
* with backlash (vibro-impact pair) alpha = -0.05 keeps the closed-form period 2 pi / omega0 +
  4 b / V to 1e-3 and converges to alpha = 0 as the step falls.
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bevelrotor.analysis import mesh_floquet, mesh_transient
from bevelrotor.analysis import mesh_periodic as mp
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

ROOT = Path(__file__).resolve().parents[1]
SPEED = 500.0  # rad/s: the first tongue's centre (omega_m = 2 omega0)


def _model(sets=()):
    model = RotorTrain(load_scenario(ROOT / "scenarios" / "mathieu_mesh.toml", list(sets)).train)
    return model, mp.single_periodic_mesh(model)


def _free(model, pm, alpha, spp, periods, q0=0.0, v0=1.0, **kw):
    h = 2 * np.pi / pm.mesh_frequency(SPEED) / spp
    return mesh_transient.integrate(
        model, SPEED, pm, [], lambda t: np.zeros(0), periods * spp * h, h, q0=[q0], v0=[v0], alpha=alpha, **kw
    )


@pytest.mark.parametrize("alpha", [-0.1, -1.0 / 3.0])
def test_hht_is_the_textbook_scheme_with_the_time_varying_mesh(alpha):
    model, pm = _model()
    w = mp.reduced_vector(model, pm)[0]
    M = model.reduced(SPEED).M[0, 0]
    spp, P = 40, 10
    r = _free(model, pm, alpha, spp, P)
    om = pm.mesh_frequency(SPEED)
    h = 2 * np.pi / om / spp
    b, g = (1 - alpha) ** 2 / 4, 0.5 - alpha
    k = lambda t: float(pm.stiffness(om * t)) * w * w  # noqa: E731
    X = np.array([0.0, 1.0, 0.0])
    for n in range(spp * P):
        # unknowns (d, v, a)_n+1: the Newmark updates and M a + (1 + alpha) K d_n+1 - alpha K d_n = 0
        A1 = np.array([[1, 0, -b * h * h], [0, 1, -g * h], [(1 + alpha) * k((n + 1) * h), 0, M]])
        A0 = np.array([[1, h, (0.5 - b) * h * h], [0, 1, (1 - g) * h], [alpha * k(n * h), 0, 0]])
        X = np.linalg.solve(A1, A0 @ X)
    assert abs(r.q[0] - X[0]) <= 1e-12 * np.abs(r.dte / w).max()
    assert abs(r.v[0] - X[1]) <= 1e-12 * abs(X[1])


@pytest.mark.parametrize("alpha", [-0.1, -0.3])
def test_hht_damps_unresolved_mesh_modes_by_rho_infinity(alpha):
    model, pm = _model(["meshes.0.stiffness=1e14", 'meshes.0.periodic={stiffness_variation="none"}'])
    r = _free(model, pm, alpha, 40, 5, q0=1e-6, v0=0.0)  # omega0 h = 78.5
    d = np.abs(r.dte)
    assert (d[150] / d[50]) ** (1 / 100) == pytest.approx((1 + alpha) / (1 - alpha), rel=0.01)
    r0 = _free(model, pm, 0.0, 40, 5, q0=1e-6, v0=0.0)
    assert np.abs(r0.dte[100:]).max() == pytest.approx(np.abs(r0.dte[:100]).max(), rel=1e-6)  # Newmark: none


def _growth(r, spp, P):
    d = r.dte
    return np.log(np.abs(d[(P - 10) * spp :]).max() / np.abs(d[(P - 20) * spp : (P - 10) * spp]).max()) / 10


@pytest.mark.parametrize("spp, tol", [(32, 1e-2), (64, 2e-3)])
def test_hht_keeps_the_parametric_growth_rate_in_the_tongue(spp, tol):
    model, pm = _model()
    floquet = np.log(np.abs(mesh_floquet.multipliers(model, SPEED, pm, 512).multipliers).max())
    g0 = _growth(_free(model, pm, 0.0, spp, 60), spp, 60)
    g1 = _growth(_free(model, pm, -0.1, spp, 60), spp, 60)
    assert g0 == pytest.approx(floquet, rel=tol)
    assert g1 == pytest.approx(floquet, rel=tol)
    assert g1 < g0  # the numerical damping takes a little off, never adds


def test_hht_with_backlash_keeps_the_vibro_impact_period():
    model, pm = _model(['meshes.0.periodic={stiffness_variation="none"}'])
    w = mp.reduced_vector(model, pm)[0]
    b, V = 1e-5, 0.05
    T = 2 * np.pi / 5000.0 + 4 * b / V
    runs = {}
    for alpha in (0.0, -0.05):
        for n in (800, 1600):
            r = mesh_transient.integrate(
                model, 100.0, pm, [], lambda t: np.zeros(0), 2.5 * T, T / n, q0=[0.0], v0=[V / w], backlash=2 * b,
                alpha=alpha,
            )  # fmt: skip
            x = r.dte
            i = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
            tc = r.t[i] - x[i] * (r.t[i + 1] - r.t[i]) / (x[i + 1] - x[i])
            runs[alpha, n] = (np.diff(tc), x)
    np.testing.assert_allclose(runs[-0.05, 1600][0], T, rtol=1e-3)
    d2 = np.abs(runs[-0.05, 800][1] - runs[0.0, 800][1]).max()
    d4 = np.abs(runs[-0.05, 1600][1] - runs[0.0, 1600][1]).max()
    assert d4 < 0.5 * d2  # HHT -> Newmark as h -> 0 (both second order)


def test_simulate_alpha_with_the_periodic_mesh_cli():
    cmd = [sys.executable, "-m", "bevelrotor.cli", "simulate", str(ROOT / "scenarios" / "paper_mesh.toml")]
    args = ["--master", "newmark", "--speed", "2800", "--duration", "0.003", "--step", "5e-6", "--json"]
    p = subprocess.run(cmd + args + ["--alpha", "-0.1"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert "HHT alpha = -0.1" in d["master"] and d["mesh"]["dte_max_m"] > 0
    p = subprocess.run(
        cmd[:-1]
        + [str(ROOT / "scenarios" / "paper_mesh_oilfilm.toml")]
        + args
        + ["--alpha", "-0.1", "--bearings", "nonlinear"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2 and "--alpha" in p.stderr and len(p.stderr.strip().splitlines()) == 1

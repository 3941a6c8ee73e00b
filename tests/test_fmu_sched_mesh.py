"""The periodic mesh k(tau), e(tau) in the speed-scheduled (run-up) FMU (issue 18, item 5).

``export --scheduled`` on a scenario with a periodic mesh (export/sched_mesh.py, br_sched.c under
MODEL_SCHED_MESH). Checks that can fail:

* Co-Simulation (FMI 2.0 and 3.0): a run-up from rest through 500..600 rpm of the paper system with
  the ISO mesh-stiffness variation and the STE of ``paper_mesh.toml`` and its unbalance equals the
  Python run-up with the periodic mesh (analysis/mesh_runup.run: Newmark/Newton, mesh angle from
  the integrated speed) at the same step on the same speed grid, to 1e-8 of the peak (the issue's
  target; measured 2.4e-14): the DTE w . q per step, the final state, the integrated angle;
* one communication step of ten table steps equals ten steps;
* the mesh term matters: the same run-up with the mean mesh (the table's variation and STE
  removed) differs by far more than the tolerance;
* Model Exchange: the FMU's derivative at an arbitrary state, speed, rate and angle equals the
  equations written out in Python (grid matrices + alpha K_st, the unbalance, and
  M^-1 w (-(k(tau) - k0) w . q + k(tau) e(tau)), tau = order phi) to 1e-12;
* one-line refusals: backlash, too few steps per mesh period at --to, --output mesh_force:1.
"""

import ctypes
import os
from pathlib import Path

import numpy as np
import pytest

from bevelrotor import BevelRotorError
from bevelrotor.analysis import mesh_runup
from bevelrotor.analysis import runup as ru
from bevelrotor.analysis.mesh_periodic import reduced_vector, single_periodic_mesh
from bevelrotor.export.fmu import build_fmu
from bevelrotor.export.scheduled import scheduled_model
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

fmpy = pytest.importorskip("fmpy")

ROOT = Path(__file__).resolve().parents[1]
RPM = np.pi / 30
H = 1e-4
LO, HI, T = 500 * RPM, 600 * RPM, 0.01  # 16.7 steps per mesh period at 600 rpm (mesh order 60)


def _scenario(sets=()):
    sc = load_scenario(ROOT / "scenarios" / "paper_mesh.toml", list(sets))
    return sc, RotorTrain(sc.train)


class Built:
    def __init__(self, sc, model, d: Path):
        self.sc, self.model = sc, model
        self.lm = scheduled_model(sc, model, LO, HI, step=H)
        self.fmu = {v: build_fmu(self.lm, d / f"{self.lm.name}_{v}.fmu", fmi_version=v) for v in (2, 3)}
        self.unz = {v: fmpy.extract(str(p), str(d / f"unz{v}")) for v, p in self.fmu.items()}
        self.md = {v: fmpy.read_model_description(str(p)) for v, p in self.fmu.items()}
        self.vr = {v.name: v.valueReference for v in self.md[2].modelVariables}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    sc, model = _scenario()
    return Built(sc, model, tmp_path_factory.mktemp("sched_mesh"))


def _slave(b: Built, version: int):
    md = b.md[version]
    if version == 2:
        from fmpy.fmi2 import FMU2Slave

        f = FMU2Slave(guid=md.guid, unzipDirectory=b.unz[2], modelIdentifier=md.coSimulation.modelIdentifier)
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.set, f.get = f.setReal, f.getReal
    else:
        from fmpy.fmi3 import FMU3Slave

        f = FMU3Slave(guid=md.guid, unzipDirectory=b.unz[3], modelIdentifier=md.coSimulation.modelIdentifier)
        f.instantiate()
        f.set, f.get = f.setFloat64, f.getFloat64
    return f


def run_cs(b: Built, version: int, prof, n_steps: int, per_step: int = 1):
    """States (n_steps + 1, nx) from rest, omega and alpha set before every communication step
    of ``per_step`` table steps."""
    f = _slave(b, version)
    f.enterInitializationMode()
    f.exitInitializationMode()
    xs = [b.vr[n] for n in b.lm.state_names]
    X = [f.get(xs)]
    hc = per_step * H
    for k in range(n_steps // per_step):
        t = k * hc
        f.set([b.vr["omega"], b.vr["alpha"]], [float(prof.speed(t)), float(prof.accel(t + hc / 2))])
        f.doStep(t, hc)
        X.append(f.get(xs))
    f.terminate()
    f.freeInstance()
    return np.array(X)


def _python(b: Built, prof, model=None):
    model = model or b.model
    ex = b.sc.excitations["unbalance"]
    load = ru.unbalance_load(model, ex["node"], ex["mass_eccentricity"], ex.get("phase", 0.0))
    return mesh_runup.run(model, prof, [load], [ex["node"]], step=H)


@pytest.fixture(scope="module")
def reference(built):
    prof = ru.SpeedProfile.ramp(LO, HI, T)
    return prof, _python(built, prof)


@pytest.mark.parametrize("version", [2, 3])
def test_validator_clean_and_mesh_rows_depend_on_the_angle(built, version):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(built.fmu[version])) == []
    md = built.md[2]
    phi = next(i for i, v in enumerate(md.modelVariables) if v.name == "phi")
    n = (built.lm.nx - 1) // 2
    rows = [d for d in md.derivatives if d.variable.name.startswith("der(v")]
    mesh_rows = np.flatnonzero(built.lm.schedule.mesh.bv)
    assert len(mesh_rows) > 0 and len(rows) == n
    for i in mesh_rows:
        assert md.modelVariables[phi] in rows[i].dependencies


@pytest.mark.parametrize("version", [2, 3])
def test_cs_runup_with_periodic_mesh_equals_python_mesh_runup_to_1e8(built, reference, version):
    prof, r = reference
    N = int(round(T / H))
    X = run_cs(built, version, prof, N)
    n = (built.lm.nx - 1) // 2
    w = reduced_vector(built.model, single_periodic_mesh(built.model))
    dte = X[:, :n] @ w
    assert np.abs(dte - r["dte"]).max() < 1e-8 * np.abs(r["dte"]).max()
    assert np.abs(X[-1, : 2 * n] - r["x"]).max() < 1e-8 * np.abs(r["x"]).max()
    assert X[-1, -1] == pytest.approx(float(prof.angle(T)), rel=1e-12)


def test_one_communication_step_of_ten_table_steps_equals_ten_steps(built, reference):
    prof, _ = reference
    N = int(round(T / H))
    a = run_cs(built, 2, prof, N)[::10]
    b = run_cs(built, 2, prof, N, per_step=10)
    assert np.abs(a - b).max() <= 1e-12 * np.abs(a[:, :-1]).max()


def test_the_mesh_variation_and_ste_change_the_runup_far_beyond_the_tolerance(built, reference):
    prof, r = reference
    sc, model = _scenario(['meshes.0.periodic={stiffness_variation="sine", amplitude=0.0, ste=[]}'])
    mean = _python(built, prof, model)
    assert np.abs(mean["dte"] - r["dte"]).max() > 1e-2 * np.abs(r["dte"]).max()


def _me_derivative(b: Built, x, omega, alpha):
    from fmpy.fmi2 import FMU2Model

    md = b.md[2]
    f = FMU2Model(guid=md.guid, unzipDirectory=b.unz[2], modelIdentifier=md.modelExchange.modelIdentifier)
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    f.enterContinuousTimeMode()
    f.setReal([b.vr["omega"], b.vr["alpha"]], [omega, alpha])
    nx = len(x)
    f.setContinuousStates((ctypes.c_double * nx)(*x), nx)
    dx = (ctypes.c_double * nx)()
    f.getDerivatives(dx, nx)
    f.terminate()
    f.freeInstance()
    return np.array(dx)


def test_me_derivative_includes_the_periodic_mesh_term_exactly(built):
    lm, model, sc = built.lm, built.model, built.sc
    g = lm.schedule.grid
    n = g.n
    rng = np.random.default_rng(18)
    q = 1e-6 * rng.standard_normal(n)
    v = 1e-3 * rng.standard_normal(n)
    phi, omega, alpha = 0.37, 550 * RPM, 800 * RPM
    dx = _me_derivative(built, np.r_[q, v, phi], omega, alpha)
    pm = single_periodic_mesh(model)
    w = reduced_vector(model, pm)
    tau = pm.order * phi
    um = -(pm.stiffness(tau) - pm.k_mean) * (w @ q) + pm.stiffness(tau) * pm.ste(tau)
    mesh = np.linalg.solve(g.M, w) * float(um)
    ex = sc.excitations["unbalance"]
    load = ru.unbalance_load(model, ex["node"], ex["mass_eccentricity"], ex.get("phase", 0.0))
    b_, nu = ru.state_loads(g, model, [load])
    gamma = load.amplitude(omega, alpha) * np.exp(1j * nu[0] * phi)
    lin = g.state_matrix(omega, alpha)[n:] @ np.r_[q, v] + (gamma * b_[n:, 0]).real
    ref = lin + mesh
    assert np.abs(dx[:n] - v).max() == 0.0
    assert np.abs(dx[n : 2 * n] - ref).max() < 1e-12 * np.abs(ref).max()
    assert np.abs(mesh).max() > 1e-3 * np.abs(ref).max()  # the term is there (the check can fail)
    assert dx[-1] == pytest.approx(omega, rel=1e-15)


@pytest.mark.parametrize(
    "sets, kw, msg",
    [
        (["meshes.0.periodic.backlash=3e-6"], {}, "backlash"),
        ([], {"step": 2e-4}, "steps per mesh period"),
        ([], {"outputs": ["mesh_force:1"]}, "mesh_force:1"),
    ],
)
def test_scheduled_export_with_periodic_mesh_refuses_in_one_line(sets, kw, msg):
    sc, model = _scenario(sets)
    with pytest.raises(BevelRotorError, match=msg) as e:
        scheduled_model(sc, model, LO, HI, **kw)
    assert "\n" not in str(e.value)


def test_cli_scheduled_export_with_periodic_mesh(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "r.fmu"
    env = dict(os.environ)
    p = subprocess.run(
        [sys.executable, "-m", "bevelrotor.cli", "export", str(ROOT / "scenarios" / "paper_mesh.toml"), "--scheduled"]
        + ["--from", "500", "--to", "600", "--fmu", str(out), "--json"],
        capture_output=True,
        text=True,
        env=env,
    )
    assert p.returncode == 0, p.stderr
    md = fmpy.read_model_description(str(out))
    names = {v.name for v in md.modelVariables}
    assert {"omega", "alpha", "phi", "mesh1_order"} <= names
    assert "mesh1_force" not in names

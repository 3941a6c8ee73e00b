"""The periodic gear mesh k(tau), e(tau) in the exported FMU (issue 18, item 5; export/mesh_fmu.py,
fmu_build/src/br_mesh.c).

* Co-Simulation (FMI 2.0 and 3.0 through fmpy) equals the Python time domain
  (``mesh_transient.integrate``, Newmark average acceleration) at the same step to 1e-8 of every
  output's peak (the issue's target): the FMU's trapezoidal sub-step is the same scheme, so the
  difference is round-off. Paper system with 10 % sinusoidal stiffness variation and STE at mesh
  orders 1 and 2, started on the built-in torque source's mean-mesh orbit; the Mathieu pair.
* Zero variation and no STE: Model Exchange gives today's (LTI) FMU's output to 1e-12 (the
  time-varying term vanishes identically).
* Model Exchange through fmpy's CVode matches Co-Simulation; the difference is the CS scheme's
  h^2 error (it falls 4x per halved step), CVode at rtol 1e-10.
* Mathieu pair inside its first tongue: the FMU's response grows at the Floquet rate (to 1e-3).
* Bad input: one-line errors naming the key or option.
"""

from pathlib import Path

import numpy as np
import pytest

from bevelrotor.analysis import mesh_floquet, mesh_transient, transient
from bevelrotor.analysis import mesh_periodic as mp
from bevelrotor.export import ports
from bevelrotor.export.fmu import build_fmu
from bevelrotor.export.statespace import final_outputs, from_scenario
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

fmpy = pytest.importorskip("fmpy")

ROOT = Path(__file__).resolve().parents[1]
RPM = np.pi / 30
PAPER_SINE = 'meshes.0.periodic={stiffness_variation="sine", amplitude=0.1, ste=[[1, 1e-6, 0.0], [2, 3e-7, 0.0]]}'
MATHIEU_STE = 'meshes.0.periodic={stiffness_variation="sine", amplitude=0.05, ste=[[1, 1e-7, 0.3]]}'


def _load(path, sets=()):
    sc = load_scenario(ROOT / "scenarios" / path, list(sets))
    return sc, RotorTrain(sc.train)


def _python_run(sc, model, speed, lm, periods, on_orbit=True):
    """mesh_transient.integrate at the FMU's sub-step, with the FMU's source and start."""
    pm = mp.single_periodic_mesh(model)
    ins, outs = ports.resolve(sc, model, speed)
    h = lm.mesh.max_step
    n = int(round(periods * 2 * np.pi / lm.mesh.omega_m / h))
    amps, w, q0, v0 = np.zeros(len(ins)), 0.0, None, None
    if lm.source is not None:
        amps[lm.input_index(lm.source.input)] = lm.source.amplitude
        w = lm.source.omega
        if on_orbit:
            q0, v0, _ = transient.periodic_start(model, speed, ins, amps, w)
    run = mesh_transient.integrate(
        model, speed, pm, ins, lambda t: amps * np.sin(w * t), n * h, h, outputs=final_outputs(model, ins, (), outs),
        q0=q0, v0=v0,
    )  # fmt: skip
    y = run.y.copy()
    for k, p in enumerate(lm.outputs):
        if p.name == f"mesh{pm.index + 1}_force":  # the FMU's is the true tooth force (mesh_fmu)
            y[:, k] += pm.k_mean * run.dte - run.mesh_force
    return run.t, y, n * h, h


def _fmu_run(path, lm, stop, step, fmi_type="CoSimulation", **kw):
    res = fmpy.simulate_fmu(
        str(path), fmi_type=fmi_type, stop_time=stop, output_interval=step, output=[p.name for p in lm.outputs], **kw
    )
    return res["time"], np.column_stack([res[p.name] for p in lm.outputs])


def _worst(y_fmu, y_py) -> float:
    peak = np.abs(y_py).max(axis=0)
    keep = peak > 0
    return float((np.abs(y_fmu - y_py).max(axis=0)[keep] / peak[keep]).max())


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    sc, model = _load("paper_mesh.toml", [PAPER_SINE])
    speed = 2800 * RPM
    lm = from_scenario(sc, model, speed, periodic=True, mesh_steps=128)
    d = tmp_path_factory.mktemp("paper_mesh")
    return sc, model, speed, lm, {v: build_fmu(lm, d / f"p{v}.fmu", fmi_version=v, opt_level=0) for v in (2, 3)}


@pytest.mark.parametrize("fmi", [2, 3])
def test_cs_equals_newmark_paper_system_10_percent_variation(paper, fmi):
    sc, model, speed, lm, fmus = paper
    assert lm.source is not None  # the eq. (18) torque runs too, started on its orbit
    t, y, stop, h = _python_run(sc, model, speed, lm, periods=12)
    tf, yf = _fmu_run(fmus[fmi], lm, stop, 8 * h)  # 8 sub-steps per communication step
    assert len(tf) == len(t[::8])
    assert _worst(yf, y[::8]) < 1e-8  # measured 3.9e-11 (round-off; the target 1e-8)


def test_cs_equals_newmark_paper_mesh_as_shipped_iso_variation(tmp_path):
    """scenarios/paper_mesh.toml unchanged: the ISO contact-line stiffness (48 % peak to peak, 24
    harmonics) and its STE."""
    sc, model = _load("paper_mesh.toml")
    speed = 2800 * RPM
    lm = from_scenario(sc, model, speed, periodic=True, mesh_steps=64)
    f = build_fmu(lm, tmp_path / "iso.fmu", opt_level=0)
    t, y, stop, h = _python_run(sc, model, speed, lm, periods=8)
    tf, yf = _fmu_run(f, lm, stop, 4 * h)
    assert _worst(yf, y[::4]) < 1e-8


def test_cs_equals_newmark_mathieu_pair(tmp_path):
    sc, model = _load("mathieu_mesh.toml", [MATHIEU_STE])
    speed = 4500 * RPM  # outside the tongue: bounded response to the STE
    lm = from_scenario(sc, model, speed, periodic=True, mesh_steps=256)
    f = build_fmu(lm, tmp_path / "m.fmu", opt_level=0)
    t, y, stop, h = _python_run(sc, model, speed, lm, periods=40)
    tf, yf = _fmu_run(f, lm, stop, h)
    assert _worst(yf, y) < 1e-8


def test_zero_variation_model_exchange_is_todays_fmu(tmp_path):
    sc, model = _load("paper_mesh.toml", ['meshes.0.periodic={stiffness_variation="none"}'])
    today, model0 = _load("paper_mesh.toml")
    for m in today.train.meshes:
        m.periodic = None  # the same scenario without the table: today's LTI export
    model0 = RotorTrain(today.train)
    speed = 2800 * RPM
    lm = from_scenario(sc, model, speed, periodic=True)
    lm0 = from_scenario(today, model0, speed)
    assert lm0.mesh is None and np.array_equal(lm.A, lm0.A) and np.array_equal(lm.C, lm0.C)
    a = build_fmu(lm, tmp_path / "a.fmu", opt_level=0)
    b = build_fmu(lm0, tmp_path / "b.fmu", opt_level=0)
    kw = {"fmi_type": "ModelExchange", "relative_tolerance": 1e-8}
    ta, ya = _fmu_run(a, lm, 0.004, 2e-5, **kw)
    tb, yb = _fmu_run(b, lm0, 0.004, 2e-5, **kw)
    assert np.array_equal(ta, tb)
    assert _worst(ya, yb) <= 1e-12


def test_model_exchange_cvode_matches_co_simulation(tmp_path):
    """ME (the exact derivative with k(t), e(t); CVode rtol 1e-10) vs CS: the gap is the CS step's
    h^2 error (4x smaller per halved sub-step), below 1e-3 of the peak at 256 steps per period."""
    sc, model = _load("mathieu_mesh.toml", [MATHIEU_STE])
    speed = 4500 * RPM
    errs = []
    for n in (128, 256):
        lm = from_scenario(sc, model, speed, periodic=True, mesh_steps=n)
        f = build_fmu(lm, tmp_path / f"m{n}.fmu", opt_level=0)
        dt = 8 * 2 * np.pi / lm.mesh.omega_m / 128
        stop = 20 * 128 * dt / 8
        _, ycs = _fmu_run(f, lm, stop, dt)
        _, yme = _fmu_run(f, lm, stop, dt, fmi_type="ModelExchange", relative_tolerance=1e-10)
        errs.append(_worst(ycs, yme))
    assert errs[1] < 1e-3
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.15)


def test_mathieu_inside_the_tongue_grows_at_the_floquet_rate(tmp_path):
    sc, model = _load("mathieu_mesh.toml")  # no STE: the free motion from a start twist
    speed = 500 * 1.004  # rad/s: inside the first tongue (omega_m = 2 omega0 at 500 rad/s)
    lm = from_scenario(sc, model, speed, periodic=True, mesh_steps=512)
    f = build_fmu(lm, tmp_path / "m.fmu", opt_level=0)
    T = 2 * np.pi / lm.mesh.omega_m
    periods = 200
    _, y = _fmu_run(f, lm, periods * T, T, start_values={lm.state_names[0]: 1e-6})
    theta = np.abs(y[:, [p.name for p in lm.outputs].index("ng2_theta")])
    k = np.arange(periods // 2, periods + 1)  # the forced part and 1/mu have died out
    rate = np.polyfit(k * T, np.log(theta[k]), 1)[0]
    pm = mp.single_periodic_mesh(model)
    floq = mesh_floquet.multipliers(model, speed, pm, 2048)
    assert floq.unstable and theta[-1] > 300 * theta[0]  # |mu|^200 = 1600 (less the 1/mu part)
    assert rate == pytest.approx(floq.growth_rate, rel=1e-3)


def _cli(*args):
    import subprocess
    import sys

    env = {"PYTHONPATH": str(ROOT / "python"), "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "bevelrotor.cli", *args], capture_output=True, text=True, env=env)


def test_cli_export_fmu_with_a_periodic_mesh(tmp_path):
    out = tmp_path / "m.fmu"
    r = _cli("export", str(ROOT / "scenarios/mathieu_mesh.toml"), "--speed", "4500", "--fmu", str(out), "--json")
    assert r.returncode == 0, r.stderr
    import json

    done = json.loads(r.stdout)
    assert done["parameters"]["mesh_max_step"] == pytest.approx(
        2 * np.pi / done["parameters"]["mesh1_frequency"] / 2048
    )
    names = fmpy.read_model_description(str(out)).modelVariables
    assert {"mesh1_frequency", "mesh_max_step"} <= {v.name for v in names}


@pytest.mark.parametrize(
    "extra, sets, says",
    [
        (["--modelica", "M"], (), ("--modelica:", "meshes[0].periodic: only the FMU")),
        (["--ssp", "m.ssp"], (), ("--ssp:", "meshes[0].periodic: only the FMU")),
        (["--max-frequency", "2000"], (), "--max-frequency 2000"),
        (["--mesh-steps", "1"], (), "--mesh-steps 1"),
        (["--scheduled", "--from", "1000", "--to", "2000"], (), "periodic"),
        ([], ["meshes.0.periodic.backlash=1e-5"], "backlash"),
        ([], ['meshes.0.periodic={stiffness_variation="table", table=[1.1, 0.9, 1.0, 1.05]}'], "not periodic"),
    ],
)
def test_refusals_are_one_line_errors(tmp_path, extra, sets, says):
    path = "paper_mesh.toml" if "--scheduled" in extra else "mathieu_mesh.toml"  # the run-up needs an unbalance
    args = ["export", str(ROOT / "scenarios" / path), "--fmu", str(tmp_path / "m.fmu")]
    if "--scheduled" not in extra:
        args += ["--speed", "4500"]
    for s in sets:
        args += ["--set", s]
    r = _cli(*args, *[str(tmp_path / e) if e in ("M", "m.ssp") else e for e in extra])
    assert r.returncode == 2, (r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    says = (says,) if isinstance(says, str) else says
    assert len(lines) == 1 and all(s in lines[0] for s in says), r.stderr
    assert not (tmp_path / "m.fmu").exists()


def test_sanitizer_driver_runs_the_periodic_mesh_fmu(tmp_path):
    """fmu_build/tests/driver_mesh2.c under ASan + UBSan (allocations through its own callbacks):
    CS sub-steps within one call equal single steps, FMU state round trip, ME derivatives vary in
    time and the directional derivatives (with the -dk(t) b c^T term) equal difference quotients.
    In CI (CI set) missing sanitizers FAIL this test instead of skipping it."""
    import os
    import subprocess
    import zipfile

    import fmu_helpers as FH
    from bevelrotor.export.fmu import SANITIZE_FLAGS, _compiler, fmi2_header_dir, fmu_build_root

    ok, reason = FH.have_sanitizers(os.environ.get("CC", "gcc"))
    if not ok:
        if os.environ.get("CI"):
            pytest.fail(f"CI needs ASan+UBSan: {reason}")
        pytest.skip(reason)
    sc, model = _load("paper_mesh.toml", [PAPER_SINE])
    lm = from_scenario(sc, model, 2800 * RPM, periodic=True, mesh_steps=64)
    fmu = build_fmu(lm, tmp_path / "san.fmu", sanitize=True, opt_level=0)
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp_path / "unz")
    so = next((tmp_path / "unz" / "binaries").rglob("*.so"))
    drv = tmp_path / "driver_mesh2"
    cmd = [_compiler(), "-std=c99", "-O0", "-g", "-Wall", "-Wextra", "-Werror", *SANITIZE_FLAGS]
    cmd += ["-I", str(fmi2_header_dir()), str(fmu_build_root() / "tests" / "driver_mesh2.c"), "-o", str(drv)]
    subprocess.run([*cmd, "-ldl", "-lm"], check=True, capture_output=True, text=True)
    s0, d0 = lm.state_names[0], f"der({lm.state_names[0]})"
    assert [vr[f"der({n})"] - vr[d0] for n in lm.state_names] == list(range(lm.nx))
    assert [vr[n] - vr[s0] for n in lm.state_names] == list(range(lm.nx))
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:halt_on_error=1", UBSAN_OPTIONS="halt_on_error=1")
    args = [str(drv), str(so), md.guid, str(lm.nx), str(vr[s0]), str(vr[d0]), str(vr["mesh_max_step"]), "40"]
    proc = subprocess.run(args, capture_output=True, text=True, env=env, timeout=300)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0 and "MESH FMI2 C DRIVER OK" in out, out[-3000:]
    assert "AddressSanitizer" not in out and "runtime error" not in out, out[-3000:]

"""`bevelrotor export` as a systems engineer runs it: FMU with its operating point, reduced model
with its report, Modelica folder, SSP package that libcosim runs; nothing overwritten."""

import json
import subprocess
import sys
import zipfile

import numpy as np
import pytest

CMD = [sys.executable, "-m", "bevelrotor.cli"]
SC = "scenarios/paper_oilfilm.toml"


def run(*args):
    return subprocess.run([*CMD, *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def reduced_export(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_export")
    # README's SSP command: the real operating point (1 MW); --ssp adds the thrust bearing on rotor 2
    r = run(
        "export",
        SC,
        "--speed",
        "2800",
        "--power",
        "1e6",
        "--max-frequency",
        "300",
        "--fmu",
        str(d / "r.fmu"),
        "--ssp",
        str(d / "r.ssp"),
        "--modelica",
        str(d / "mo"),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    assert "rotor2 slides axially: the SSP holds it with a thrust bearing at node 8, k = 1e+09 N/m" in r.stderr
    return d, json.loads(r.stdout)


def test_export_json_names_the_operating_point_and_the_reduction(reduced_export):
    d, res = reduced_export
    assert res["model"] == "BevelRotor_paper_oilfilm_2800rpm_3410Nm_upto300Hz"
    assert res["parameters"]["speed_rpm"] == 2800.0
    assert res["parameters"]["power_W"] == pytest.approx(1e6)
    assert res["parameters"]["torque_Nm"] == pytest.approx(1e6 / (2800 * np.pi / 30))
    assert res["rigid_body_modes"] == 1  # the twist only: the thrust bearing holds rotor 2 axially
    assert res["thrust_bearings"] == [{"rotor": "rotor2", "node": 8, "k_N_m": 1e9}]
    assert res["inputs"] == ["n4_torque", "n8_torque"]
    assert res["states"] < res["states_full"] == 92
    assert res["fastest_eigenvalue_hz"] <= 300.0
    assert res["explicit_step_s"]["rk4"] > 1e-3
    assert res["source"]["input"] == "n4_torque" and res["source"]["amplitude"] == 100.0
    de = res["default_experiment"]
    assert de["stop"] == pytest.approx(5 * 2 * np.pi / res["source"]["omega_rad_s"], rel=0.05)
    # the load port's velocity needs its local mode: the report says so and how high to go
    assert res["reduced_error"]["n4_torque"]["max_rel_error"] < 1e-2
    assert res["cutoff_for_1_percent_hz"] > 1000


def test_exported_fmu_runs_its_default_experiment_on_the_orbit(reduced_export):
    from fmpy import read_model_description, simulate_fmu

    d, res = reduced_export
    md = read_model_description(str(d / "r.fmu"))
    assert md.modelName == res["model"] and "2800 rpm" in md.description
    r = simulate_fmu(str(d / "r.fmu"))
    de = md.defaultExperiment
    assert r["time"][-1] == pytest.approx(float(de.stopTime), abs=float(de.stepSize))
    y = r["n4_omega"]
    assert np.ptp(y) > 0 and np.all(np.isfinite(y))


def test_exported_ssp_runs_in_libcosim(reduced_export):
    from bevelrotor.cosim.system import run_libcosim

    d, _ = reduced_export
    with zipfile.ZipFile(d / "r.ssp") as z:
        assert "SystemStructure.ssd" in z.namelist()
    run_ = run_libcosim(str(d / "r.ssp"))
    w = np.asarray(run_.outputs["rotor"]["n4_omega"])[1:]  # t_0: libcosim's observer has no sample yet
    assert np.all(np.isfinite(w)) and np.ptp(w) > 0


def test_nothing_is_overwritten_without_force(reduced_export):
    d, _ = reduced_export
    before = (d / "r.fmu").read_bytes()
    for flag, path in (("--fmu", d / "r.fmu"), ("--ssp", d / "r.ssp"), ("--modelica", d / "mo")):
        r = run("export", SC, "--speed", "2800", flag, str(path))
        assert r.returncode == 2 and "--force" in r.stderr and r.stderr.count("\n") == 1
    assert (d / "r.fmu").read_bytes() == before


def test_ssp_of_a_sliding_rotor_or_a_mismatched_load_is_refused_in_one_line(tmp_path):
    out = tmp_path / "x.ssp"
    r = run(
        "export",
        SC,
        "--speed",
        "2800",
        "--power",
        "1e6",
        "--max-frequency",
        "300",
        "--ssp",
        str(out),
        "--axial-support",
        "none",
    )
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "free axial slide of rotor2" in r.stderr and "--axial-support 8:K" in r.stderr
    r = run("export", SC, "--speed", "2800", "--torque", "1", "--power", "1e6", "--ssp", str(out))
    assert r.returncode == 2 and "--torque, --power" in r.stderr
    r = run("export", SC, "--scheduled", "--from", "1250", "--to", "1450", "--power", "1e6", "--fmu", str(out))
    assert r.returncode == 2 and "--power: needs --speed" in r.stderr
    r = run("export", SC, "--speed", "2800", "--axial-support", "8", "--ssp", str(out))
    assert r.returncode == 2 and "--axial-support '8': expected NODE:K" in r.stderr
    assert not out.exists()


def test_bad_port_flag_is_one_line_exit_2():
    r = run("export", SC, "--speed", "2800", "--fmu", "/tmp/never.fmu", "--output", "z:1")
    assert r.returncode == 2 and "axial stop" in r.stderr and r.stderr.count("\n") == 1


def test_simulate_fmi3_equals_fmi2_and_json_is_clean():
    res = {}
    for m in ("fmpy", "fmpy3", "fmpy-me"):
        r = run("simulate", SC, "--speed", "2800", "--duration", "0.03", "--step", "1e-4", "--master", m, "--json")
        assert r.returncode == 0, r.stderr
        res[m] = json.loads(r.stdout)["amplitudes"]
    for k, v in res["fmpy"].items():
        assert res["fmpy3"][k] == pytest.approx(v, rel=1e-9)
    assert set(res["fmpy-me"]) == set(res["fmpy"])  # ME: clean JSON (fmpy's input table has every input)
    r = run("simulate", SC, "--speed", "2800", "--duration", "0.03", "--step", "1e-4", "--master", "fmpy3", "--foh")
    assert r.returncode == 2 and "--foh" in r.stderr

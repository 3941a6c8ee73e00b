"""`bevelrotor mesh`, `mesh-response`, `parametric`: outputs, JSON, one-line errors (exit 2)."""

import json
import math
import subprocess
import sys

import pytest

CMD = [sys.executable, "-m", "bevelrotor.cli"]
PAPER_MESH = "scenarios/paper_mesh.toml"
MATHIEU = "scenarios/mathieu_mesh.toml"


def run(*args, check=False):
    return subprocess.run([*CMD, *args], capture_output=True, text=True, check=check)


def test_mesh_json_reports_contact_ratios_stiffness_and_mesh_frequency():
    from bevelrotor.model.gear_mesh_stiffness import BevelPair

    d = json.loads(run("mesh", PAPER_MESH, "--json", check=True).stdout)
    m = d["meshes"][0]
    ref = BevelPair(
        60, 20, math.radians(70), math.radians(20), 0.08, math.radians(20), 0.0, mean_normal_module=0.010642
    ).summary()
    assert m["iso"]["eps_alpha"] == pytest.approx(ref["eps_alpha"], rel=1e-12)
    assert m["stiffness_along_line_of_action"] == pytest.approx(ref["k_mean_transverse"], rel=1e-12)
    assert m["mesh_frequency_hz_per_rpm"] == pytest.approx(1.0)  # 60 teeth on rotor 1
    assert m["iso"]["mean_base_radius1"] == pytest.approx(0.3, rel=1e-4)  # the paper's r_b
    assert 0.3 < m["periodic"]["variation_peak_to_peak"] < 0.6
    text = run("mesh", PAPER_MESH, check=True).stdout
    assert "eps_alpha 1.7377" in text and "Hz per rotor-1 rpm" in text


def test_parametric_finds_the_mathieu_tongue(tmp_path):
    png = tmp_path / "chart.png"
    d = json.loads(
        run(
            "parametric", MATHIEU, "--speeds", "4600:4950:36", "--json", "--quiet", "--plot", str(png), check=True
        ).stdout
    )
    assert len(d["unstable_ranges_rpm"]) == 1
    lo, hi = d["unstable_ranges_rpm"][0]
    assert lo <= 4774.6 <= hi and hi - lo == pytest.approx(110.0, abs=20.0)  # 2.5 % of 4775 rpm
    assert d["predicted_tongues"][0]["speed_rpm"] == pytest.approx(4774.65, rel=1e-5)
    assert png.stat().st_size > 1000
    r = run("parametric", MATHIEU, "--speeds", "4600:4950:3", "--plot", str(png), "--quiet")
    assert r.returncode == 2 and "--force" in r.stderr


def test_mesh_response_json_orders():
    d = json.loads(
        run(
            "mesh-response", PAPER_MESH, "--speeds", "1000:3000:3", "--orders", "2", "--json", "--quiet", check=True
        ).stdout
    )
    assert d["orders"] == [1, 2] and len(d["dte"]) == 3 and len(d["dte"][0]) == 2
    assert all(x > 0 for row in d["force"] for x in row)


BAD = [
    (["--set", "meshes.0.teeth1=0"], "meshes[0].teeth1"),
    (["--set", "meshes.0.gear_geometry.addendum=0.3"], "contact ratio"),
    (["--set", "meshes.0.gear_geometry.face_width=-0.01"], "meshes[0].gear_geometry.face_width"),
    (
        [
            "--set",
            "meshes.0.periodic.stiffness_variation=\"table\"",
            "--set",
            "meshes.0.periodic.table=[1.1, 0.9, 1.0, 0.95]",
        ],
        "not periodic",
    ),
    (["--set", "meshes.0.periodic.ste=[[0, 1e-6, 0]]"], "meshes[0].periodic.ste[0]"),
    (
        ["--set", "meshes.0.gear_geometry.module=0.01", "--set", "meshes.0.gear_geometry.outer_module=0.012"],
        "exactly one of",
    ),
]


@pytest.mark.parametrize("sets, message", BAD)
def test_bad_mesh_input_is_a_one_line_error(sets, message):
    r = run("mesh", PAPER_MESH, *sets)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr


def test_periodic_needs_a_finite_stiffness_and_iso_needs_geometry():
    r = run(
        "mesh",
        "scenarios/paper.toml",
        "--set",
        "meshes.0.teeth1=60",
        "--set",
        "meshes.0.teeth2=20",
        "--set",
        "meshes.0.periodic={}",
    )
    assert r.returncode == 2 and "finite mesh stiffness" in r.stderr
    r = run("mesh", "scenarios/paper.toml", "--set", 'meshes.0.stiffness="iso"')
    assert r.returncode == 2 and "gear_geometry" in r.stderr
    r = run("parametric", "scenarios/paper.toml", "--speeds", "100:200:2")
    assert r.returncode == 2 and "periodic" in r.stderr


def test_simulate_newmark_integrates_the_periodic_mesh_and_export_refuses_it():
    d = json.loads(
        run(
            "simulate",
            PAPER_MESH,
            "--master",
            "newmark",
            "--speed",
            "2800",
            "--duration",
            "0.002",
            "--step",
            "5e-6",
            "--json",
            "--quiet",
            check=True,
        ).stdout
    )
    assert d["mesh"]["mesh_frequency_rad_s"] == pytest.approx(60 * 2800 * math.pi / 30)
    assert 1e-7 < d["mesh"]["dte_max_m"] < 1e-4 and d["mesh"]["contact_loss_fraction"] == 0.0
    r = run("simulate", PAPER_MESH, "--speed", "2800", "--duration", "0.001", "--step", "1e-5", "--quiet")
    assert r.returncode == 2 and "meshes[0].periodic" in r.stderr and "not implemented" in r.stderr
    # runup integrates the periodic mesh (tests/test_mesh_runup.py) but not at the default step
    r = run("runup", PAPER_MESH, "--from", "2800", "--to", "2900", "--duration", "0.2", "--quiet")
    assert r.returncode == 2 and "--step" in r.stderr and "steps per mesh period" in r.stderr


def test_parametric_variation_chart_tongue_widens_with_the_variation():
    """Speed x variation chart of the Mathieu pair: no tongue at zero variation, and the first
    tongue's width grows in proportion to the amplitude (2.5 % of the speed per 0.05)."""
    d = json.loads(
        run(
            "parametric", MATHIEU, "--speeds", "4500:5050:56", "--variation", "0:2:3", "--json", "--quiet", check=True
        ).stdout
    )
    rpm = d["speeds_rpm"]
    widths = []
    for row in d["max_modulus"]:
        unstable = [r for r, mu in zip(rpm, row) if mu > 1 + 1e-6]
        widths.append(unstable[-1] - unstable[0] if unstable else 0.0)
    assert widths[0] == 0.0
    assert widths[1] == pytest.approx(0.025 * 4774.6, abs=20.0)  # a = 0.05
    assert widths[2] == pytest.approx(2 * widths[1], abs=20.0)  # a = 0.10


def test_mesh_campbell_crossings_lie_on_the_mesh_order_lines():
    """Mesh order 60 (teeth1 on rotor 1): order p crosses where f [Hz] = 60 p rpm / 60 = p rpm;
    the torsional mesh mode (about 2046 Hz) is crossed by order 1 near 2046 rpm."""
    d = json.loads(
        run(
            "mesh-campbell", PAPER_MESH, "--speeds", "100:6000:40", "--orders", "2", "--json", "--quiet", check=True
        ).stdout
    )
    assert d["mesh_order"] == 60
    for p, xs in d["crossings"].items():
        assert xs and all(x["frequency_hz"] == pytest.approx(int(p) * x["speed_rpm"], rel=1e-9) for x in xs)
    assert any(abs(x["speed_rpm"] - 2046) < 40 for x in d["crossings"]["1"])

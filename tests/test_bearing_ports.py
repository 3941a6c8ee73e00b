"""Nonlinear journal bearings in the co-simulation: ``export --bearing-ports [--ssp]`` (issue 17 part 5).

Checks that can fail:
(a) the ports rotor (journal coefficients removed) closed by the journals' eight coefficients is
    the ordinary export: the same eigenvalues (1e-9) and the same frequency response (1e-9), on the
    Jeffcott rotor and on the paper's oil-film system; the co-simulation with eight-coefficient
    bearing components converges to the ordinary export's exact response, at first order in the
    communication step with the plain coupling (the Jacobi scheme's 1.5-step delay of the film
    force: ratio 2 per halving) and at second order with the predicted journal outputs (ratio 4);
(b) the co-simulated nonlinear system (rotor + nonlinear bearing FMUs, the bearings fed the
    journal state the rotor predicts 1.5 steps ahead) equals the Python nonlinear Newmark
    integration (``analysis/nonlinear_bearings.run``) to 1e-3 of the orbit over a 10 ms window of a
    growing oil-whirl orbit (e/c 0.15 -> 0.4) at the communication step 5e-6 s, in libcosim and in
    the project's fmpy master running the SSP, both equal to the Python Jacobi replica to 1e-11;
(c) above the threshold the orbit grows from the SSP's start perturbation towards the whirl
    limit cycle (e/c < 1), below it decays (bench/bench_bearing_ssp.py runs the limit cycle itself
    in libcosim and compares its amplitude with the Python one);
plus the static equilibrium of the bearing components and the one-line errors of the CLI.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.cli import main
from bevelrotor.cosim import bearing_system as bs
from bevelrotor.export import bearing_ports as bp
from bevelrotor.export import rigid
from bevelrotor.export.statespace import from_scenario
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

RPM = math.pi / 30
SCEN = Path(__file__).resolve().parents[1] / "scenarios"
JEFF = SCEN / "jeffcott_oilfilm.toml"
OIL = SCEN / "paper_oilfilm.toml"
#: linear oil-whirl threshold of the Jeffcott scenario [rpm] (tests/test_nonlinear_transient.py: 9139)
JEFF_THRESHOLD = 9139.0


def load(path):
    sc = load_scenario(path)
    return sc, RotorTrain(sc.train)


@pytest.fixture(scope="module")
def jeff():
    return load(JEFF)


def closed_with_coefficients(lm, model, speed):
    """A of the ports rotor with every journal's force input fed by -(K z + C z') (continuous)."""
    A, B, C = lm.A.copy(), lm.B, lm.C
    for p in bp.journal_port_names(model):
        lb = bp.linearised_bearing(model, speed, p["node"])
        rows = [lm.output_index(p[q]) for q in ("x", "y", "vx", "vy")]
        cols = [lm.input_index(p["fx"]), lm.input_index(p["fy"])]
        A += B[:, cols] @ lb.D @ C[rows]
    return A


@pytest.mark.parametrize("path, rpm", [(JEFF, 8000.0), (JEFF, 9600.0), (OIL, 2800.0), (OIL, 4500.0)])
def test_ports_rotor_closed_by_the_eight_coefficients_is_the_ordinary_export(path, rpm):
    sc, model = load(path)
    w = rpm * RPM
    journals = [s.node for s in model.supports if s.kind == "journal"]
    probe = [f"force_x:{next(nd.label for nd in model.nodes if nd.user and nd.label not in journals)}"]
    lm = bp.port_model(sc, model, w, inputs=probe)
    ref = from_scenario(sc, model, w, inputs=probe)
    A = closed_with_coefficients(lm, model, w)
    lam, lam_ref = np.linalg.eigvals(A), np.linalg.eigvals(ref.A)
    scale = np.abs(lam_ref).max()
    # matched eigenvalues (greedy nearest: the sets are equal to round-off)
    left = list(lam)
    worst = 0.0
    for z in lam_ref:
        j = int(np.argmin(np.abs(np.array(left) - z)))
        worst = max(worst, abs(left.pop(j) - z) / scale)
    assert worst < 1e-9
    # frequency response of a shared output to the probe force, at the first whirl-ish frequency
    out = next(p.name for p in ref.outputs if p.name.endswith("_x"))
    s = 1j * 0.4 * w
    iu, iu_r = lm.input_index(lm.inputs[-1].name), ref.input_index(ref.inputs[-1].name)
    g = lm.C[lm.output_index(out)] @ linalg.solve(s * np.eye(lm.nx) - A, lm.B[:, iu])
    g_ref = ref.C[ref.output_index(out)] @ linalg.solve(s * np.eye(ref.nx) - ref.A, ref.B[:, iu_r])
    assert abs(g - g_ref) < 1e-9 * abs(g_ref)


def test_journal_coefficients_removed_and_tilting_pads_kept():
    sc, model = load(OIL)
    w = 3000 * RPM
    wj = bp.WithoutJournals(model)
    red, redj = model.reduced(w), wj.reduced(w)
    Kj, Cj = wj.journals.stamps(w)
    np.testing.assert_allclose(red.K - redj.K, Kj, atol=1e-6 * np.abs(red.K).max())
    # the journals' rows (nodes 1, 3) change, the tilting pads' (nodes 6, 8) do not
    T = model.T
    for node, changed in ((1, True), (3, True), (6, False), (8, False)):
        r = T[model.dof(node, "x")]
        d = np.abs(r @ (red.K - redj.K)).max()
        assert (d > 1e3) == changed, (node, d)
    lm = bp.port_model(sc, model, w)
    assert lm.meta["free_modes_without_journals"] >= 4  # rotor 1 is laterally free without its journals
    assert "tilting pads (bearing 3, bearing 4) stay linear" in lm.description


def test_static_equilibrium_is_consistent_with_the_bearing_fmu(jeff):
    from bevelrotor.elements.bearings.journal_nonlinear import short_bearing_force
    from bevelrotor.export.bearing_fmu import describe_bearing

    sc, model = jeff
    w = 9600 * RPM
    for b in bp.bearing_parameters(model, w):
        sup = next(s for s in model.supports if s.node == b["node"])
        # the static film force balances the static load (gravity up on the journal: +y)
        f = short_bearing_force(
            b["x0"], b["y0"], 0, 0, b["speed"], b["radius"], b["length"], b["clearance"], b["viscosity"]
        )
        np.testing.assert_allclose(np.ravel(f), [0.0, sup.load], atol=1e-9 * abs(sup.load))
        d = describe_bearing(model, b["node"], w)
        for k in ("x0", "y0"):
            assert abs(d.parameters[k] - b[k]) < 1e-9 * b["clearance"]
        assert d.parameters["speed"] == pytest.approx(b["speed"], rel=1e-15)


def exact_response(sc, model, w, X0, h, n, out="n2_x"):
    ref = from_scenario(sc, model, w, inputs=["force_x:2"])
    x = rigid.from_physical(ref, model, w, X0)
    Phi, y = linalg.expm(ref.A * h), []
    for _ in range(n):
        y.append(ref.C[ref.output_index(out)] @ x)
        x = Phi @ x
    return np.array(y)


@pytest.mark.parametrize("predicted, order", [(False, 1), (True, 2)])
def test_linear_film_cosim_converges_to_the_ordinary_export(jeff, predicted, order):
    """Eight-coefficient bearing components in libcosim's Jacobi scheme: the error against the
    ordinary export's exact response halves (plain coupling: the 1.5-step delay) or quarters
    (predicted journal outputs) with the step."""
    sc, model = jeff
    w = 8000 * RPM  # below the threshold: the kick decays
    T, errs = 0.01, []
    for h in (4e-6, 2e-6):
        S = bs.build(sc, model, w, kick=2e-6, step=h if predicted else None)
        r = bs.simulate(S, h, T, film="linear")
        y = exact_response(sc, model, w, S.X0, h, len(r.t))
        errs.append(np.abs(r.get("rotor", "n2_x") - y).max() / np.abs(y).max())
    assert errs[1] < (2e-3 if order == 1 else 5e-5), errs
    assert errs[0] / errs[1] == pytest.approx(2.0**order, rel=0.15), errs


#: the SSP's communication step in (b): with the predicted journal outputs 1e-3 holds up to it
STEP = 5e-6


@pytest.fixture(scope="module")
def growing(jeff):
    sc, model = jeff
    return bs.build(sc, model, 9600 * RPM, kick=1e-5, step=STEP)


@pytest.fixture(scope="module")
def newmark(growing):
    return bs.newmark_reference(growing, STEP / 2, 0.01, nodes=[1, 2, 3])


def assert_equals_newmark(run, ref, tol=1e-3):
    for n in ("n1_x", "n1_y", "n3_x", "n3_y", "n2_x", "n2_y"):
        a, b = run.get("rotor", n), ref["outputs"][n][::2]
        assert np.abs(a - b).max() < tol * np.abs(b).max(), (n, np.abs(a - b).max() / np.abs(b).max())


def test_nonlinear_cosim_equals_python_newmark_to_1e_3(growing, newmark):
    r = bs.simulate(growing, STEP, 0.01)
    ecc = r.get("bearing_n1", "eccentricity_ratio")
    assert 0.14 < ecc[0] < 0.16 and ecc.max() > 0.35  # a large orbit, growing (oil whirl)
    assert_equals_newmark(r, newmark)


def test_orbit_decays_below_and_grows_above_the_threshold(jeff):
    sc, model = jeff
    T, h = 0.12, 1e-5  # a qualitative check: the plain coupling at 1e-5 s (growth 8.8 vs 8.0 1/s)
    amp = {}
    for rpm in (0.95 * JEFF_THRESHOLD, 1.05 * JEFF_THRESHOLD):
        r = bs.simulate(bs.build(sc, model, rpm * RPM, kick=5e-6), h, T)
        rad = np.hypot(r.get("rotor", "n1_x"), r.get("rotor", "n1_y"))
        n = len(rad) // 6
        amp[rpm] = (rad[:n].max(), rad[-n:].max(), r.get("bearing_n1", "eccentricity_ratio").max())
    (a0, a1, _), (b0, b1, e) = amp.values()
    assert a1 < 0.5 * a0  # decays
    assert b1 > 1.5 * b0 and e < 1.0  # the whirl grows (~8 1/s), inside the clearance


@pytest.fixture(scope="module")
def ssp(tmp_path_factory, capsys_module=None):
    d = tmp_path_factory.mktemp("bssp")
    out = d / "jeff.ssp"
    rc = main(
        [
            "export",
            str(JEFF),
            "--speed",
            "9600",
            "--bearing-ports",
            "--ssp",
            str(out),
            "--step",
            str(STEP),
            "--duration",
            "0.01",
            "--kick",
            "1e-5",
            "--json",
        ]
    )
    assert rc in (None, 0)
    return out


def test_ssp_in_libcosim_and_the_own_master_equals_the_replica_and_newmark(ssp, growing, newmark):
    pytest.importorskip("libcosimpy")
    from bevelrotor.cosim.ssp_master import run_ssp
    from bevelrotor.cosim.system import run_libcosim
    from bevelrotor.export.ssp import read_ssd

    info = read_ssd(ssp)
    assert set(info["components"]) == {"rotor", "bearing_n1", "bearing_n3"}
    assert len(info["connections"]) == 12
    assert info["parameters"]["bearing_n1"]["clearance"] == pytest.approx(5e-5)
    lc = run_libcosim(ssp)
    own = run_ssp(ssp)
    rep = bs.simulate(growing, STEP, 0.01)
    for inst, names in (("rotor", ("n1_x", "n1_y", "n3_vx", "n2_x")), ("bearing_n1", ("Fx", "Fy"))):
        for n in names:
            ref = rep.get(inst, n)
            scale = np.abs(ref).max()
            assert np.abs(lc.get(inst, n) - ref).max() < 1e-11 * scale, (inst, n)
            assert np.abs(own.get(inst, n) - lc.get(inst, n)).max() <= 1e-13 * scale, (inst, n)
    e = lc.get("bearing_n1", "eccentricity_ratio")
    np.testing.assert_allclose(e, rep.get("bearing_n1", "eccentricity_ratio"), rtol=1e-10)
    assert_equals_newmark(lc, newmark)  # libcosim itself: the Python nonlinear integration to 1e-3


def cli(capsys, *args):
    rc = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--scheduled", "--from", "500", "--to", "900"], "not with --scheduled"),
        (["--max-frequency", "300"], "not with --max-frequency"),
        (["--modelica", "m"], "not with --modelica"),
        (["--output", "reactions"], "only displacement/velocity outputs"),
        (["--kick", "1e-3"], "outside its clearance"),
        ([], "give --fmu OUT.fmu and/or --ssp"),
    ],
)
def test_bad_combinations_are_one_line_errors(capsys, tmp_path, extra, needle):
    args = ["export", JEFF, "--bearing-ports", *extra]
    if "--scheduled" not in extra:
        args += ["--speed", "9000"]
    if extra and extra[0] in ("--output", "--kick"):
        args += ["--ssp", tmp_path / "x.ssp"]
    elif extra and extra[0] != "--scheduled":
        args += ["--fmu", tmp_path / "x.fmu"]
    rc, _, err = cli(capsys, *args)
    lines = [ln for ln in err.strip().splitlines() if ln.startswith("bevelrotor: error:")]
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, err
    assert needle in lines[0], lines[0]
    assert not (tmp_path / "x.ssp").exists() and not (tmp_path / "x.fmu").exists()


def test_scenario_without_plain_journals_is_a_one_line_error(capsys, tmp_path):
    rc, _, err = cli(
        capsys, "export", SCEN / "paper.toml", "--speed", "3000", "--bearing-ports", "--fmu", tmp_path / "x.fmu"
    )
    assert rc == 2 and "no plain journal bearing" in err and "Traceback" not in err


def test_no_journals_in_the_api_is_an_error():
    sc, model = load(SCEN / "paper.toml")
    with pytest.raises(BevelRotorError, match="no plain journal"):
        bp.port_model(sc, model, 3000 * RPM)


def test_json_reports_ports_and_coupling(capsys, tmp_path, jeff):
    # the stand-alone rotor FMU: no kick in it, the ports named as in export/ports.py
    rc, out, _ = cli(
        capsys, "export", JEFF, "--speed", "9600", "--bearing-ports", "--fmu", tmp_path / "r.fmu", "--json"
    )
    d = json.loads(out)
    assert d["inputs"] == ["n1_fx", "n1_fy", "n3_fx", "n3_fy"]
    assert d["outputs"][:8] == ["n1_x", "n1_y", "n1_vx", "n1_vy", "n3_x", "n3_y", "n3_vx", "n3_vy"]
    assert d["free_modes_without_journals"] == 4
    assert d["physical_growth_1_s"] > 1.0  # above the threshold
    assert d["cosim_growth_1_s"] == pytest.approx(d["physical_growth_1_s"], rel=0.05)
    from fmpy import read_model_description

    md = read_model_description(str(tmp_path / "r.fmu"))
    starts = [float(v.start) for v in md.modelVariables if v.causality == "local" and v.start is not None]
    assert starts and not any(starts)


@pytest.mark.parametrize(
    "opt, value", [("--speed", "-5"), ("--step", "0"), ("--step", "nan"), ("--duration", "-1"), ("--kick", "inf")]
)
def test_bad_numbers_name_the_option(capsys, tmp_path, opt, value):
    args = {"--speed": "9000", "--step": "5e-6", "--duration": "0.01", "--kick": "1e-6"}
    args[opt] = value
    flat = [x for kv in args.items() for x in kv]
    rc, _, err = cli(capsys, "export", JEFF, "--bearing-ports", "--ssp", tmp_path / "x.ssp", *flat)
    lines = [ln for ln in err.strip().splitlines() if ln.startswith("bevelrotor: error:")]
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, err
    assert opt in lines[0], lines[0]
    assert not (tmp_path / "x.ssp").exists()

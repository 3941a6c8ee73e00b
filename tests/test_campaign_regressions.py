"""Issue 20's campaign (scripts/campaign.py): the classes of failure it found, each checked
against something independent, and a CI-sized seeded slice of the campaign itself, so that a
new traceback, hang or wrong-verdict class fails CI.

Found on main by the campaign: the round-off band of stability.py squared the largest
eigenvalue magnitude as omega_max^2 even when that root was a real, overdamped film root
(lambda ~ -c/m, -5.6e9 1/s at 1 rpm on paper_oilfilm.toml): the band reached 8e5 1/s at 1 rpm
and 13 1/s at 30 rpm, so every mode was "neutral" at low speed and ``level1 --speed 30`` said
"the first forward lateral mode is undamped at Q = 0 ... any cross-coupling destabilises it" of
a mode with log decrement 9.8 (zeta 0.84).
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from bevelrotor.analysis.eigenvalue_measures import growth_tolerance, log_decrement
from bevelrotor.cli import main

ROOT = Path(__file__).resolve().parents[1]
OIL = str(ROOT / "scenarios" / "paper_oilfilm.toml")


def _campaign():
    spec = importlib.util.spec_from_file_location("campaign", ROOT / "scripts" / "campaign.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["campaign"] = mod
    spec.loader.exec_module(mod)
    return mod


def run_json(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([str(a) for a in argv] + ["--json", "--quiet"])
    assert rc == 0, err.getvalue()
    return json.loads(out.getvalue())


# ---------------------------------------------------------------------- the round-off band
def test_overdamped_root_does_not_widen_the_band():
    """A damped pair (zeta 0.85, 0.07 Hz) next to an overdamped root at -5.6e9 1/s and an
    undamped mode at 29000 rad/s: the pair's real part (-0.37 1/s) is far outside the band
    (it is 1e-4 1/s: eps-level perturbations of K and C), so it is not neutral; the undamped
    mode's eps-level real part stays inside."""
    w = 2 * np.pi * 0.0695
    pair = complex(-0.85 * w / np.sqrt(1 - 0.85**2), w)
    lam = np.array([pair, pair.conjugate(), -5.6e9, -0.2, 29017j + 1e-9, -29017j + 1e-9])
    tol = growth_tolerance(lam)
    assert tol[0] < 1e-3 * abs(pair.real)
    assert abs(lam[4].real) <= tol[4]
    assert tol[2] >= 1e-9 * 5.6e9  # the real root's own relative band is unchanged


def test_undamped_spectrum_band_unchanged():
    """With no real root the band is the derived eps omega_max^2 / |lambda| (stability.py), and
    a split Jordan pair at zero (+-sqrt(eps) omega_max) stays inside it."""
    wmax = 3e4
    split = np.sqrt(np.finfo(float).eps) * wmax
    lam = np.array([1j * wmax, -1j * wmax, 100j, -100j, split, -split])
    tol = growth_tolerance(lam)
    eps = np.finfo(float).eps
    assert tol[2] == pytest.approx(100 * eps * wmax**2 / 100)
    assert tol[4] >= split


@pytest.mark.parametrize("rpm", [30.0, 100.0])
def test_level1_at_low_speed_on_films_agrees_with_modes(rpm):
    """level1 at low speed: the tracked first forward mode has the log decrement `modes` gives
    (9.8 at 30 rpm: the film is overdamped), so it is not "undamped at Q = 0", and Q0 is not 0
    (before: the band called it neutral and Q0 = 0)."""
    l1 = run_json("level1", OIL, "--speed", rpm, "--points", "3")["nodes"][0]
    md = run_json("modes", OIL, "--speed", rpm)["modes"]
    f0 = l1["first_forward_mode"]["frequency_hz"]
    ld = min(md, key=lambda m: abs(m["frequency_hz"] - f0))["log_decrement"]
    assert l1["log_decrement"][0] == pytest.approx(ld, rel=1e-6)
    assert ld > 1.0
    assert not l1["undamped_at_zero_q"]
    assert l1["q0_system_N_per_m"] is None or l1["q0_system_N_per_m"] > 1e4


def test_stability_at_low_speed_counts_only_undamped_modes_neutral():
    """At 40 rpm on the films the neutral modes are exactly those `modes` shows with
    |zeta| <= 1e-9 (the relative band; before, the band was 1.3 1/s there and took 9 modes),
    the least damped mode's log decrement is positive and the verdict is stable."""
    from bevelrotor.analysis.modal import eigenvalues
    from bevelrotor.scenario import load_scenario
    from bevelrotor.system import RotorTrain

    st = run_json("stability", OIL, "--range", "30:40", "--samples", "3")
    m = RotorTrain(load_scenario(OIL).train)
    lam = eigenvalues(m, m.evaluated_speed(40 * np.pi / 30))
    undamped = (lam.imag > 0) & (np.abs(lam.real) <= 1.001e-9 * np.abs(lam))
    assert st["threshold_rpm"] is None and not st["unstable_at_start"] and not st["undamped"]
    assert st["neutral_modes"] == int(undamped.sum()) == 5
    lam = complex(*st["least_damped_mode"]["eigenvalue"])
    assert log_decrement(lam) > 0


# ---------------------------------------------------------------------- the CI slice
CI_COMMANDS = {"info", "modes", "critical", "campbell", "stability", "response", "ucs", "level1", "mesh"}


def test_campaign_slice_has_no_traceback_hang_or_wrong_verdict(tmp_path):
    """40 seeded campaign cases (the cheap commands, in-process): each is ok or a one-line
    error naming its key or option; never a traceback, hang, other exit code, several lines,
    NaN in the JSON or a verdict contradicting itself."""
    camp = _campaign()
    cases = [c for c in camp.make_cases(160, 2020) if c["cmd"] in CI_COMMANDS][:40]
    assert len(cases) == 40
    bad = []
    for i, case in enumerate(cases):
        d = tmp_path / str(i)
        d.mkdir()
        cls, detail, argv = camp.run_inprocess(case, d, timeout=60)
        if cls not in ("ok", "error"):
            bad.append(f"[{cls}] {' '.join(argv)} {case['what']}: {detail}")
    assert not bad, "\n".join(bad)


# ---------------------------------------------------------------------- missing excitation
def _one_line(argv, *needles):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([str(a) for a in argv])
    lines = [ln for ln in err.getvalue().splitlines() if ln.strip()]
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err.getvalue(), err.getvalue()
    for n in needles:
        assert n in lines[0], lines[0]
    assert out.getvalue() == ""


@pytest.mark.parametrize(
    "scenario, extra",
    [
        ("ross_two_shaft.toml", ["--master", "exact"]),
        ("ross_two_shaft.toml", ["--master", "newmark"]),
        ("ross_two_shaft.toml", ["--master", "fmpy"]),
        ("paper_mesh.toml", ["--master", "newmark", "--set", "excitations={}"]),
    ],
    ids=["exact", "newmark", "fmpy", "periodic-mesh"],
)
def test_simulate_without_a_torque_excitation_is_one_line(scenario, extra):
    """A torque run (eq. (18)) on a scenario without [excitations.torque] (before: KeyError
    'torque' in transient.torque_run, mesh_transient.torque_run, cli/export.py)."""
    sc = ROOT / "scenarios" / scenario
    argv = ["simulate", sc, "--speed", "1000", "--duration", "0.01", "--step", "1e-4", *extra, "--json"]
    _one_line(argv, f"{scenario}: excitations.torque", "not defined")


# ---------------------------------------------------------------------- run-up from standstill
def test_runup_from_standstill_on_a_free_train_starts_on_the_static_deflection():
    """ross_two_shaft.toml (linear bearings, a free twist: -A singular at 0 rpm) from 0 rpm
    (before: LinAlgError in runup.orbit_state, printed as "numerically degenerate"). The start
    state solves -A x = a b (a = m e alpha, the accelerating unbalance's static load) with no
    rigid-body part; the run's envelope stays within 10 % of the one from rest (they differ by
    the free vibration the start from rest leaves: 5 % here, the run spans ~1.3 revolutions)."""
    from bevelrotor.analysis import runup
    from bevelrotor.scenario import load_scenario
    from bevelrotor.system import RotorTrain

    sc = load_scenario(ROOT / "scenarios" / "ross_two_shaft.toml")
    m = RotorTrain(sc.train)
    grid = runup.build_grid(m, 0.0, 800 * np.pi / 30, runup.TOLERANCE)
    loads = [runup.unbalance_load(m, 2, 1e-4)]
    alpha = 800 * np.pi / 30 / 0.2
    x = runup.orbit_state(grid, m, loads, 0.0, alpha)
    A = grid.state_matrix(0.0, alpha)
    b, _ = runup.state_loads(grid, m, loads)
    f = (complex(loads[0].amplitude(0.0, alpha)) * b[:, 0]).real
    assert np.all(np.isfinite(x)) and np.linalg.norm(-A @ x - f) <= 1e-8 * np.linalg.norm(f)
    runs = [
        run_json(
            "runup", ROOT / "scenarios" / "ross_two_shaft.toml", "--from", "0", "--to", "800", "--duration", "0.2", *r
        )
        for r in ([], ["--from-rest"])
    ]
    a, c = (np.array([n["lateral_mm"] for n in r["envelope"]["nodes"]]) for r in runs)
    assert a.shape == c.shape and a.size and np.abs(a - c).max() <= 0.1 * np.abs(c).max()


def test_simulate_nonlinear_films_at_1rpm_starts_on_its_orbit():
    """The near-singular orbit solve at 1 rpm (a free twist at 0.1 rad/s) is backward stable and
    accepted (the campaign caught a residual check that refused it); the run's outputs are
    finite."""
    d = run_json(
        "simulate",
        OIL,
        "--speed",
        "1",
        "--duration",
        "0.01",
        "--step",
        "1e-4",
        "--master",
        "newmark",
        "--bearings",
        "nonlinear",
    )
    camp = _campaign()
    assert camp._walk_bad(d) == []


@pytest.mark.parametrize("masters", ["", ",", "fmpy,"])
def test_crosscheck_empty_master_list_is_refused(masters):
    """An empty --masters (or an empty item) once meant "all four masters" silently: a ~100 s
    run the campaign timed out as a hang. Now one line naming --masters, before any work."""
    _one_line(["crosscheck", OIL, "--speed", "1000", "--masters", masters, "--json"], "--masters")

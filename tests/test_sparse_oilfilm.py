"""Large models on oil-film and tilting-pad bearings: the sparse path (more than
``system.DENSE_MAX`` reduced DOF) against the dense one, the reference (the same train built with
``DENSE_MAX`` raised), to 1e-8 of each command's numbers; 0 rpm on both paths evaluated at 1 rpm
of rotor 1 (no film at rest, README "Zero speed").

Models: paper_oilfilm.toml with its second segment of rotor 1 refined to 44 elements (304
reduced DOF) and to 190 elements (1180 DOF); the run-up on the 46-DOF model with DENSE_MAX lowered
(its dense exponential integrator from standstill takes minutes at 160 DOF). No timings here.
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np
import pytest

from bevelrotor.analysis import api617, runup, ucs
from bevelrotor.analysis.critical import campbell, critical_speeds
from bevelrotor.analysis.modal import eigenvalues, modes
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain
from bevelrotor.system import assembly as system  # DENSE_MAX is read there

SCEN = Path(__file__).resolve().parents[1] / "scenarios"
RPM = np.pi / 30
TOL = 1e-8


@contextlib.contextmanager
def dense_path():
    """Every model used inside runs dense (is_sparse reads DENSE_MAX at each call)."""
    old = system.DENSE_MAX
    system.DENSE_MAX = 10**6
    try:
        yield
    finally:
        system.DENSE_MAX = old


def _train(elements):
    return load_scenario(SCEN / "paper_oilfilm.toml", [f"rotors.0.segments.1.elements={elements}"]).train


@pytest.fixture(scope="module", params=[44, 190], ids=["304dof", "1180dof"])
def pair(request):
    tr = _train(request.param)
    sp = RotorTrain(tr)
    with dense_path():
        de = RotorTrain(tr)
        assert not de.is_sparse
    assert sp.is_sparse and sp.n_reduced == de.n_reduced
    return tr, sp, de


@pytest.fixture(scope="module")
def pair300():
    tr = _train(44)
    sp = RotorTrain(tr)
    with dense_path():
        de = RotorTrain(tr)
    assert sp.is_sparse and sp.n_reduced == 304
    return tr, sp, de


def _rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.mark.parametrize("rpm", [0.0, 3000.0])
def test_lowest_modes_sparse_equal_dense_at_rest_and_speed(pair300, rpm):
    """The 8 lowest modes, 0 rpm evaluated at 1 rpm on both paths: same eigenvalues and the same
    rigid-body count (the dense round-off band no longer swallows modes at 1 rpm, where the film
    damping puts overdamped roots at ~1e10 1/s)."""
    _, sp, de = pair300
    a = modes(sp, sp.evaluated_speed(rpm * RPM), count=8, shapes=False)
    with dense_path():
        b = modes(de, de.evaluated_speed(rpm * RPM), count=8, shapes=False)
    assert _rel(a.eigenvalues, b.eigenvalues) <= TOL
    assert a.n_rigid == b.n_rigid == 2  # free twist, axial slide of rotor 2
    if rpm == 0.0:
        assert a.eigenvalues[0].imag < 1.0  # the film's slow pair at 1 rpm is a mode, not "rigid"


def test_campbell_from_zero_sparse_equals_dense(pair300):
    _, sp, de = pair300
    speeds = [0.0, 1500 * RPM, 3000 * RPM]
    a = campbell(sp, speeds, nmodes=6)
    with dense_path():
        b = campbell(de, speeds, nmodes=6)
    assert a.speeds[0] == b.speeds[0] == RotorTrain.OIL_FILM_MIN_SPEED
    assert _rel(a.frequency, b.frequency) <= TOL
    assert _rel(a.damping_ratio, b.damping_ratio) <= TOL


def test_sparse_critical_speeds_are_dense_crossings(pair300):
    """The sparse root search's critical speeds: at each, a dense damped natural frequency equals
    the speed to 1e-8 (the dense search itself takes minutes at 304 DOF; its agreement,
    7e-10, was measured once)."""
    _, sp, de = pair300
    cs = critical_speeds(sp, count=2, samples=31, xtol=1e-10)
    assert len(cs) == 2
    with dense_path():
        for c in cs:
            lam = eigenvalues(de, c.speed)
            assert np.min(np.abs(lam.imag - c.speed)) <= TOL * c.speed


def test_ucs_map_sparse_equals_dense(pair):
    """The undamped critical speeds (shift-invert Arnoldi vs the Hermitian dense solve)."""
    tr, sp, _ = pair
    ks = [1e7, 1e9] if sp.n_reduced < 500 else [1e8]
    a = ucs.ucs_map(tr, ks, count=4)
    with dense_path():
        b = ucs.ucs_map(tr, ks, count=4)
    assert np.all(np.isfinite(a.speeds))
    assert _rel(a.speeds, b.speeds) <= TOL
    assert _rel(a.rigid_speeds, b.rigid_speeds) <= TOL
    assert np.abs(a.whirl - b.whirl).max() <= 1e-6


@pytest.mark.parametrize("rpm", [0.0, 30.0, 1800.0])
def test_api617_amplitudes_sparse_equal_dense(pair, rpm):
    """The unbalance response api617 sweeps (banded LU vs dense LU); at rest an unbalance puts
    no force, so the response is exactly 0 on both paths (matrices at 1 rpm)."""
    _, sp, de = pair
    place = {
        "unbalances": [{"node": 2, "U_kg_m": 1e-4, "phase_deg": 0.0}, {"node": 4, "U_kg_m": 5e-5, "phase_deg": 90.0}]
    }
    probes = [1, 3]
    a = api617._amplitudes(sp, [place], rpm * RPM, probes)
    with dense_path():
        b = api617._amplitudes(de, [place], rpm * RPM, probes)
    if rpm == 0.0:
        assert not a.any() and not b.any()
    else:
        assert np.all(a > 0) and _rel(a, b) <= TOL


def test_runup_from_rest_sparse_equals_dense(monkeypatch):
    """A short run-up from 0 rpm on the films (evaluated at the lowest grid speed, 1 rpm): the
    sparse assembly (DENSE_MAX lowered below the 46 DOF of paper_oilfilm.toml while it runs;
    the integrator's cost at 160 DOF is minutes) against the dense one."""
    tr = load_scenario(SCEN / "paper_oilfilm.toml").train
    prof = runup.SpeedProfile.ramp(0.0, 600 * RPM, 0.02)
    res = []
    for dense_max in (system.DENSE_MAX, 20):
        monkeypatch.setattr(system, "DENSE_MAX", dense_max)
        m = RotorTrain(tr)
        assert m.is_sparse == (dense_max == 20)
        res.append(runup.simulate(m, prof, [runup.unbalance_load(m, 2, 1e-4)], [2, 6]))
    b, a = res
    assert a.outputs.keys() == b.outputs.keys()
    for k in a.outputs:
        assert np.abs(a.outputs[k]).max() > 0
        assert _rel(a.outputs[k], b.outputs[k]) <= TOL


def test_level1_sparse_equals_dense_at_rest(pair):
    """0 rpm at 304 and 1180 DOF (see :func:`_level1_sparse_equals_dense`)."""
    _level1_sparse_equals_dense(pair, 0.0)


def test_level1_sparse_equals_dense_through_q0(pair300):
    """2800 rpm through Q0 at 304 DOF (at 1180 DOF each dense step is a 2360-state eigen-solve:
    too long for CI)."""
    _level1_sparse_equals_dense(pair300, 2800.0)


def _level1_sparse_equals_dense(pair, rpm):
    """API 617 level 1 on the films: the tracked first forward mode's log decrement and
    frequency on a fixed Q grid, and Q0 (its zero crossing), sparse (lowest-k Arnoldi and the
    follower) against the dense whole-spectrum path, to 1e-8; 0 rpm evaluated at 1 rpm, where
    the dense band once called the mode (log dec 10) undamped, on a Q grid below any crossing
    (each dense step at 1180 DOF is a 2360-state eigen-solve); 2800 rpm through Q0 at 304 DOF."""
    from bevelrotor.analysis.level1 import level1

    tr, sp, _ = pair
    q_max = 4e7 if rpm else 1e4  # 2800 rpm: through the crossing (Q0); at rest a grid below it
    a = level1(tr, 2, rpm * RPM, q_max=q_max, points=3)
    with dense_path():
        b = level1(tr, 2, rpm * RPM, q_max=q_max, points=3)
    assert a.neutral_at_zero == b.neutral_at_zero
    assert a.speed == b.speed > 0
    assert _rel(a.log_decrement, b.log_decrement) <= TOL
    assert _rel(a.frequency, b.frequency) <= TOL
    assert (a.q0 is None) == (b.q0 is None)
    if a.q0 is not None:
        assert abs(a.q0 - b.q0) <= TOL * b.q0

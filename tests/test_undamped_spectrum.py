"""Exact spectra of every exported model of every scenario (issue 16 item 3), undamped ones included.

An undamped part of a rotor train (no damping matrix; symmetric stiffness; gyroscopic G) conserves
its energy, so its eigenvalues are exactly imaginary; the export carries such a part in energy
coordinates (an exactly skew block, :mod:`bevelrotor.export.conservative`) and its spectrum is
computed from that structure: no eigenvalue with 0 < Re < 1e-9 |lambda| (round-off growth), the
rigid-body modes exact zeros, and the printed forward-Euler step "none (undamped modes)" instead
of a 1e-17 s step from a 1e-13 round-off damping ratio. The transfer functions are those of the
physical model (the change of coordinates is exact).
"""

from __future__ import annotations

import glob
import math

import numpy as np
import pytest
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.export import ports, reduce
from bevelrotor.export.conservative import eigenvalues
from bevelrotor.export.rigid import spurious_eigenvalues
from bevelrotor.export.statespace import from_scenario, linear_model
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

EXPORTABLE = []
for f in sorted(glob.glob("scenarios/*.toml")):
    try:
        sc = load_scenario(f)
    except BevelRotorError:  # study files (a [study] over a base scenario), not scenarios
        continue
    EXPORTABLE.append(f)


def _export(f):
    sc = load_scenario(f)
    model = RotorTrain(sc.train)
    w = sc.analysis["speed"] or 2800 * math.pi / 30
    # a periodic mesh: the FMU's LTI part (the mean mesh) is what its eigenvalues describe
    periodic = any(getattr(m, "periodic", None) is not None for m, _ in model.meshes)
    return sc, model, w, from_scenario(sc, model, w, periodic=periodic)


@pytest.fixture(scope="module", params=EXPORTABLE)
def exported(request):
    return _export(request.param)


@pytest.mark.parametrize("fc", [None, 1000.0])
def test_no_roundoff_growth_in_any_exported_model(exported, fc):
    sc, model, w, lm = exported
    fastest = np.abs(eigenvalues(lm.A)).max() / (2 * np.pi)
    m = reduce.truncate(lm, fc) if fc and fastest > fc else lm  # the Mathieu pair: all modes below 1 kHz
    lam = eigenvalues(m.A)
    assert spurious_eigenvalues(m.A).size == 0
    assert np.sum(lam == 0) == 2 * lm.meta["rigid_body_modes"]
    assert np.all(lam.real <= 0)  # every scenario here is stable (no real instability)
    assert lam.size == m.nx


@pytest.mark.parametrize(
    "scenario,parts",
    [
        ("scenarios/paper.toml", [[36, "skew"]]),  # rigid journal supports: the whole train undamped
        ("scenarios/ross_two_shaft.toml", [[44, "general"], [4, "skew"], [3, "skew"]]),  # axial DOFs undamped
    ],
)
def test_undamped_parts_are_exactly_skew_and_imaginary(scenario, parts):
    sc, model, w, lm = _export(scenario)
    assert lm.meta["flexible_parts"] == parts
    o = 2 * lm.meta["rigid_states"]
    for m, kind in parts:
        blk = lm.A[o : o + 2 * m, o : o + 2 * m]
        if kind == "skew":
            assert np.array_equal(blk, -blk.T)
            lam = eigenvalues(blk)
            assert np.all(lam.real == 0) and np.all(lam.imag != 0)
        o += 2 * m
    for fc in (None, 1000.0):
        st = reduce.explicit_steps((reduce.truncate(lm, fc) if fc else lm).A)
        assert st["euler"] == 0.0  # undamped: no forward-Euler step is stable (not a 1e-17 s one)
        assert 0 < st["rk4"] < np.inf
    if scenario.endswith("paper.toml"):
        # RK4's imaginary-axis limit 2 sqrt(2) / omega_max, with omega_max exact from the structure
        lam = eigenvalues(lm.A)
        assert st_full_rk4(lm) == pytest.approx(2 * math.sqrt(2) / np.abs(lam).max(), rel=1e-3)


def st_full_rk4(lm):
    return reduce.explicit_steps(lm.A)["rk4"]


@pytest.mark.parametrize("scenario", ["scenarios/paper.toml", "scenarios/ross_two_shaft.toml"])
def test_energy_coordinates_keep_the_physical_transfer_functions(scenario):
    """Exported (parts, energy coordinates) and physical [q; v] models: the same response at
    frequencies around the modes, to 1e-9; the 1000 Hz reduction within its static-correction
    error."""
    sc, model, w, lm = _export(scenario)
    ins, outs = ports.resolve(sc, model, w)
    phys = linear_model(model, w, inputs=ins, outputs=outs)
    assert [p.name for p in phys.outputs] == [p.name for p in lm.outputs]

    def H(m, s):
        return m.C @ linalg.solve(s * np.eye(m.nx) - m.A, m.B) + m.D

    lam = eigenvalues(lm.A)
    for s in (1j * 0.37 * w, 1j * 2.3 * w, 1j * 2 * np.pi * 400.0, 0.5 * np.abs(lam).max() * 1j):
        ref, got = H(phys, s), H(lm, s)
        assert np.max(np.abs(got - ref)) <= 1e-9 * np.max(np.abs(ref))
    red = reduce.truncate(lm, 1000.0)
    s = 1j * 2 * np.pi * 100.0
    ref = H(phys, s)
    assert np.max(np.abs(H(red, s) - ref)) <= 1e-3 * np.max(np.abs(ref))


def test_a_damped_model_keeps_its_general_form():
    """The oil-film paper train (every lateral DOF on a damped bearing) is one general part:
    exported exactly as before (no parts key)."""
    sc, model, w, lm = _export("scenarios/paper_oilfilm.toml")
    assert "flexible_parts" not in lm.meta
    lam = eigenvalues(lm.A)
    assert np.sum(lam == 0) == 2 * lm.meta["rigid_body_modes"] and np.all(lam[lam != 0].real < 0)

"""Exports of large models (issue 20): ``--max-frequency`` reduces from the sparse matrices, and a
full export is refused by its work estimate.

The sparse reduction (:mod:`bevelrotor.export.sparse_reduce`: shift-invert Arnoldi on the
first-order pencil, left and right invariant subspaces, static correction by a bordered sparse
solve) is checked against two independent computations on paper_oilfilm.toml (journal and
tilting-pad bearings: non-symmetric K and C, gyroscopics) with its second segment refined so that
both paths run:

* the dense path (:func:`bevelrotor.export.reduce.truncate`: ordered real Schur form of the full
  A, Sylvester decoupling), on the ports' frequency responses and the kept eigenvalues;
* complex modal superposition with LAPACK's left and right eigenvectors of the full A
  (H_red = H_full - G_trunc(j w) + G_trunc(0)), which shares neither algorithm.

Coverage: the kept eigenvalues are exactly those of the full A (dense eigvals) with |lambda| <=
2 pi f_c. Rigid-body modes stay exact integrators ([[0, I], [0, 0]], eigenvalues exactly 0).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import linalg

from bevelrotor.export import reduce, rigid, sparse_reduce, statespace
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

ROOT = Path(__file__).resolve().parents[1]
SCEN = ROOT / "scenarios" / "paper_oilfilm.toml"
RPM = np.pi / 30
TOL = 1e-8


def _model(elements):
    sc = load_scenario(SCEN, [f"rotors.0.segments.1.elements={elements}"])
    return sc, RotorTrain(sc.train)


@pytest.fixture(scope="module", params=[(20, 3000.0, 500.0), (24, 5000.0, 1200.0)], ids=["20el-500Hz", "24el-1200Hz"])
def pair(request):
    elements, rpm, fc = request.param
    sc, model = _model(elements)
    speed = rpm * RPM
    full = statespace.from_scenario(sc, model, speed)
    dense = reduce.truncate(full, fc)
    sparse_lm, info = sparse_reduce.from_scenario_reduced(sc, model, speed, fc)
    return {"model": model, "full": full, "dense": dense, "sparse": sparse_lm, "info": info, "fc": fc}


def _omegas(fc):
    wc = 2 * np.pi * fc
    return [31.4159, 314.159, 0.3 * wc, 0.7 * wc, 1.5 * wc]


def _pair_errors(H_ref, H):
    """Largest |H - H_ref| over every (output, input) pair, relative to that pair's largest
    |H_ref| over the frequency grid (pairs below 1e-6 of the largest of their unit skipped)."""
    Hr, Hx = np.array(H_ref), np.array(H)  # (n_w, n_out, n_in)
    peak = np.abs(Hr).max(axis=0)
    return peak, np.abs(Hx - Hr).max(axis=0)


def _rel(full, peak, err):
    units = np.array([p.unit for p in full.outputs])
    worst = 0.0
    for u in set(units):
        sel = units == u
        p, e = peak[sel], err[sel]
        ok = p >= 1e-6 * p.max(axis=0, keepdims=True)
        worst = max(worst, float(np.max(np.where(ok, e / np.where(ok, p, 1.0), 0.0))))
    return worst


def test_sparse_reduction_equals_dense_schur_truncation_on_the_ports(pair):
    d, s = pair["dense"], pair["sparse"]
    assert s.nx == d.nx and [p.name for p in s.outputs] == [p.name for p in d.outputs]
    ws = _omegas(pair["fc"])
    peak, err = _pair_errors([sparse_reduce.response(d, w) for w in ws], [sparse_reduce.response(s, w) for w in ws])
    assert _rel(d, peak, err) <= TOL


def test_sparse_reduction_equals_complex_modal_superposition(pair):
    """Third method: LAPACK eig with left and right eigenvectors of the full deflated A."""
    full, s, fc = pair["full"], pair["sparse"], pair["fc"]
    p = 2 * rigid.rigid_count(full)
    Af = full.A[p:, p:]
    lam, WL, VR = linalg.eig(Af, left=True, right=True)
    tr = np.abs(lam) > 2 * np.pi * fc
    Bz = WL.conj().T @ full.B[p:]
    Cz = full.C[:, p:] @ VR / np.sum(WL.conj() * VR, axis=0)[None, :]

    def g_trunc(x):
        return (Cz[:, tr] / (x - lam[tr])[None, :]) @ Bz[tr]

    ws = _omegas(fc)
    ref = [sparse_reduce.response(full, w) - g_trunc(1j * w) + g_trunc(0.0) for w in ws]
    peak, err = _pair_errors(ref, [sparse_reduce.response(s, w) for w in ws])
    assert _rel(full, peak, err) <= TOL


def test_every_eigenvalue_below_the_cut_off_is_kept_and_no_other(pair):
    full, s, fc = pair["full"], pair["sparse"], pair["fc"]
    lam_full = linalg.eigvals(full.A)
    below = np.sort_complex(lam_full[(np.abs(lam_full) <= 2 * np.pi * fc) & (lam_full != 0)])
    kept = np.sort_complex(pair["info"]["eigenvalues"])
    assert len(kept) == len(below)
    assert np.max(np.abs(kept - below) / np.abs(below)) <= TOL
    lam_red = linalg.eigvals(s.A)
    lam_red = np.sort_complex(lam_red[lam_red != 0])
    assert np.max(np.abs(lam_red - below) / np.abs(below)) <= TOL


def test_rigid_body_modes_stay_exact_integrators(pair):
    s, d = pair["sparse"], pair["dense"]
    k = rigid.rigid_count(s)
    assert k == rigid.rigid_count(d) == 2  # free twist and rotor 2's axial slide
    blk = s.A[: 2 * k, : 2 * k]
    assert np.array_equal(blk, np.block([[np.zeros((k, k)), np.eye(k)], [np.zeros((k, k)), np.zeros((k, k))]]))
    assert not np.any(s.A[: 2 * k, 2 * k :]) and not np.any(s.A[2 * k :, : 2 * k])
    assert np.sum(linalg.eigvals(s.A) == 0) == 2 * k


def test_reported_port_error_equals_the_dense_one(pair):
    """The sparse path's full response (one sparse solve) gives the dense path's port errors."""
    errs = reduce.port_errors(pair["full"], pair["dense"])
    for name, e in pair["info"]["reduced_error"].items():
        assert e["output"] == errs[name]["output"]
        assert e["max_rel_error"] == pytest.approx(errs[name]["max_rel_error"], rel=1e-6, abs=1e-12)


def _cli(*args, env=None):
    return subprocess.run(
        [sys.executable, "-m", "bevelrotor.cli", *args],
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        timeout=600,
    )


def test_a_full_export_over_the_estimate_is_refused_in_one_line_naming_max_frequency(tmp_path):
    out = tmp_path / "x.fmu"
    r = _cli("export", str(SCEN), "--speed", "3000", "--set", "rotors.0.segments.1.elements=220", "--fmu", str(out))
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr
    msg = lines[0]
    assert "states" in msg and "estimated" in msg and "--max-frequency" in msg and "BEVELROTOR_FORCE_SIZE=1" in msg
    assert not out.exists()
    # the suggested cut-off is a number the user can paste
    fc = float(msg.split("--max-frequency ")[1].split()[0])
    assert fc > 0


def test_a_large_model_exports_reduced_from_the_sparse_matrices(tmp_path):
    """130 elements (1640 states, 5 min dense under load): --max-frequency 500 exports from sparse."""
    out = tmp_path / "x.fmu"
    r = _cli(
        "export",
        str(SCEN),
        "--speed",
        "3000",
        "--set",
        "rotors.0.segments.1.elements=130",
        "--max-frequency",
        "500",
        "--fmu",
        str(out),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    import json

    done = json.loads(r.stdout)
    assert done["reduction"] == "sparse" and done["states_full"] > 1500 and done["states"] == 46
    assert out.exists()

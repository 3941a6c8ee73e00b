#!/usr/bin/env python3
"""Reconstruct the paper's missing Figure 3: fit the six shaft segment lengths to Table 2, beta = 0.

The paper gives every mass, inertia, gear and bearing datum (Table 1) but not the shaft lengths.
This script fits the six segment lengths (rotor 1: 1-2, 2-3, 3-4; rotor 2: 5-6, 6-7, 7-8) to the
eight critical speeds of Table 2's beta = 0 row (1st..7th and 11th, r.p.m. of rotor 1) and to
nothing else. Everything else is as in scenarios/paper.toml (density 7850 kg/m^3 assumed,
Timoshenko shafts, one element per segment, rigid journal supports, rigid axial support at node 1).

Critical speeds for the fit come from the exact direct eigenproblem
K v = Omega^2 (M - j G_1) v (forward and backward crossings both counted, the paper's ordinal
taken as the ordinal of that list), which the test suite checks against the root-found Campbell
crossings. The residual is the log ratio, so each speed weighs by its relative error.

Run:  python scripts/fit_geometry.py [--starts 12] [--write]
With --write it rewrites only the two ``positions = [...]`` lines of scenarios/paper.toml (asking
first, unless --yes) and prints the table for scenarios/paper-geometry.md.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

import bevelrotor  # noqa: F401  (single-threaded BLAS)
import numpy as np
from scipy.optimize import least_squares

from bevelrotor.analysis.critical import critical_speeds_direct
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper.toml"
TABLE2_BETA0 = np.array([1399.0, 1743.0, 2265.0, 2694.0, 2706.0, 3347.0, 3501.0, 16086.0])
ORDINALS = [1, 2, 3, 4, 5, 6, 7, 11]
RPM = 30.0 / np.pi


def positions_overrides(lengths):
    p1 = np.r_[0.0, np.cumsum(lengths[:3])]
    p2 = np.r_[0.0, np.cumsum(lengths[3:])]
    fmt = lambda p: "[" + ", ".join(f"{float(v):.6f}" for v in p) + "]"
    return [f"rotors.0.positions={fmt(p1)}", f"rotors.1.positions={fmt(p2)}"]


def predict(lengths, path=SCENARIO):
    """The 1st..7th and 11th critical speeds [rpm] for segment lengths [m]."""
    sc = load_scenario(path, positions_overrides(lengths))
    cs = critical_speeds_direct(RotorTrain(sc.train)) * RPM
    if len(cs) < max(ORDINALS):
        return np.full(len(ORDINALS), 1e9)
    return cs[np.array(ORDINALS) - 1]


def fit(starts: int = 12, seed: int = 1):
    rng = np.random.default_rng(seed)
    lo, hi = np.log(0.03), np.log(3.0)
    fun = lambda x: np.log(predict(np.exp(x)) / TABLE2_BETA0)
    best = None
    for _ in range(starts):
        x0 = np.log(rng.uniform(0.1, 1.2, 6))
        r = least_squares(fun, x0, bounds=(lo, hi), diff_step=1e-4)
        if best is None or r.cost < best.cost:
            best = r
    return np.exp(best.x), best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--starts", type=int, default=12, help="random starts (default 12)")
    ap.add_argument("--write", action="store_true", help="write the fitted positions into scenarios/paper.toml")
    ap.add_argument("--yes", action="store_true", help="do not ask before writing")
    a = ap.parse_args(argv)
    t0 = time.time()
    L, res = fit(a.starts)
    pred = predict(L)
    rel = pred / TABLE2_BETA0 - 1
    print(f"fit over {a.starts} starts in {time.time() - t0:.1f} s")
    print("segment lengths [m]: rotor1 1-2 %.4f, 2-3 %.4f, 3-4 %.4f; rotor2 5-6 %.4f, 6-7 %.4f, 7-8 %.4f" % tuple(L))
    print("| ordinal | paper [rpm] | fitted model [rpm] | rel. error |")
    print("|---|---|---|---|")
    for o, p, m, e in zip(ORDINALS, TABLE2_BETA0, pred, rel):
        print(f"| {o} | {p:.0f} | {m:.0f} | {100 * e:+.2f} % |")
    print(f"rms rel. error {100 * np.sqrt(np.mean(rel**2)):.2f} %, max {100 * np.abs(rel).max():.2f} %")
    for o in positions_overrides(L):
        print("  --set", o)
    if a.write:
        text = SCENARIO.read_text()
        new = text
        for k, o in enumerate(positions_overrides(L)):
            vals = o.split("=", 1)[1]
            pat = re.compile(r"^(positions = )\[[^\]]*\](.*)$", re.M)
            matches = list(pat.finditer(new))
            m = matches[k]
            new = new[: m.start()] + f"positions = {vals}   # m; fitted by scripts/fit_geometry.py" + new[m.end():]
        if new != text:
            if not a.yes:
                ans = input(f"rewrite the positions lines of {SCENARIO}? [y/N] ")
                if ans.strip().lower() != "y":
                    print("not written")
                    return 0
            SCENARIO.write_text(new)
            print(f"wrote {SCENARIO}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

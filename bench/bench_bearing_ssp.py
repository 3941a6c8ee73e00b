"""The oil-whirl limit cycle in libcosim: ``export --bearing-ports --ssp`` against the Python nonlinear run.

    PYTHONPATH=python python bench/bench_bearing_ssp.py [--rpm 9600] [--stop 0.6] [--steps 5e-6 2e-6 1e-6]
        [--below 8700] [--scenario scenarios/jeffcott_oilfilm.toml] [--kick 1e-5] [--coupling predicted|plain]

For each communication step: writes the SSP (rotor FMU + one nonlinear bearing FMU per journal,
:mod:`bevelrotor.cosim.bearing_ssp`), runs it in libcosim, and compares the limit cycle with the
Python nonlinear Newmark integration of the same rotor from the same start
(:func:`bevelrotor.cosim.bearing_system.newmark_reference`, step ``--newmark-step``): the orbit
radius at the first journal (distance from the static equilibrium, largest value in each 50 ms
window) and its e/c range over the last 50 ms. The Jacobi coupling's error is first order in the
step, so the two finest steps are also extrapolated to h -> 0 (Richardson, 2 A(h) - A(2h) for
steps in ratio 2). With ``--below RPM`` a run below the threshold shows the decay. Prints wall-clock
times and the machine's load (a shared 2-core machine: times vary).
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from bevelrotor.cosim import bearing_system as bs
from bevelrotor.cosim.bearing_ssp import write_bearing_ssp
from bevelrotor.cosim.system import run_libcosim
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

ROOT = Path(__file__).resolve().parents[1]
RPM = math.pi / 30


def windows(t, x, y, w=0.05):
    r = np.hypot(x, y)
    return [float(r[(t >= a) & (t < a + w)].max()) for a in np.arange(0.0, t[-1] - 1e-9, w)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "jeffcott_oilfilm.toml"))
    ap.add_argument("--rpm", type=float, default=9600.0)
    ap.add_argument("--below", type=float, default=8700.0)
    ap.add_argument("--stop", type=float, default=0.6)
    ap.add_argument("--kick", type=float, default=1e-5)
    ap.add_argument("--steps", type=float, nargs="+", default=[5e-6, 2e-6, 1e-6])
    ap.add_argument("--newmark-step", type=float, default=1e-5)
    ap.add_argument("--coupling", choices=["predicted", "plain"], default="predicted")
    a = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    sc = load_scenario(a.scenario)
    model = RotorTrain(sc.train)
    S = bs.build(sc, model, a.rpm * RPM, kick=a.kick)
    n1 = S.bearings[0]
    t0 = time.perf_counter()
    ref = bs.newmark_reference(S, a.newmark_step, a.stop)
    tn = time.perf_counter() - t0
    rr = windows(ref["t"], ref["outputs"][n1["x"]], ref["outputs"][n1["y"]])
    m = int(0.05 / a.newmark_step)
    print(
        f"{sc.name} at {a.rpm:g} rpm, kick {a.kick:g} m; Python Newmark (step {a.newmark_step:g} s, {tn:.1f} s): "
        f"orbit radius per 50 ms [um] {' '.join(f'{v * 1e6:.3f}' for v in rr)}; "
        f"e/c over the last 50 ms {ref['ecc'][-m:, 0].min():.4f}..{ref['ecc'][-m:, 0].max():.4f}"
    )
    amps = {}
    with tempfile.TemporaryDirectory() as td:
        for h in a.steps:
            p = Path(td) / f"s{h:g}.ssp"
            t0 = time.perf_counter()
            if a.coupling == "predicted":  # the rotor's journal outputs predicted for this step
                S = bs.build(sc, model, a.rpm * RPM, kick=a.kick, step=h)
            write_bearing_ssp(S, p, step=h, stop=a.stop)
            tw = time.perf_counter() - t0
            t0 = time.perf_counter()
            r = run_libcosim(p)
            tl = time.perf_counter() - t0
            rc = windows(r.t, r.get("rotor", n1["x"]), r.get("rotor", n1["y"]))
            e = r.get(f"bearing_n{n1['node']}", "eccentricity_ratio")[-int(0.05 / h) :]
            amps[h] = rc[-1]
            print(
                f"libcosim {a.coupling} h = {h:g} s ({int(round(a.stop / h))} steps, build {tw:.1f} s, run {tl:.1f} s): radius "
                f"{' '.join(f'{v * 1e6:.3f}' for v in rc)}; last {rc[-1] * 1e6:.4f} um vs Python {rr[-1] * 1e6:.4f} "
                f"(rel {abs(rc[-1] - rr[-1]) / rr[-1]:.2e}); e/c {e.min():.4f}..{e.max():.4f}",
                flush=True,
            )
        hs = sorted(amps)
        if len(hs) >= 2 and abs(hs[1] / hs[0] - 2) < 1e-9:
            ex = 2 * amps[hs[0]] - amps[hs[1]]
            print(
                f"Richardson (first order) from {hs[0]:g}, {hs[1]:g} s: {ex * 1e6:.4f} um vs Python "
                f"{rr[-1] * 1e6:.4f} um (rel {abs(ex - rr[-1]) / rr[-1]:.2e})"
            )
        if a.below:
            h = max(a.steps)
            Sb = bs.build(sc, model, a.below * RPM, kick=a.kick, step=h if a.coupling == "predicted" else None)
            p = Path(td) / "below.ssp"
            write_bearing_ssp(Sb, p, step=h, stop=min(a.stop, 0.3))
            t0 = time.perf_counter()
            r = run_libcosim(p)
            rc = windows(r.t, r.get("rotor", n1["x"]), r.get("rotor", n1["y"]))
            print(
                f"below the threshold, {a.below:g} rpm, libcosim h = {h:g} s ({time.perf_counter() - t0:.1f} s): "
                f"radius per 50 ms [um] {' '.join(f'{v * 1e6:.3f}' for v in rc)} (decays)"
            )


if __name__ == "__main__":
    main()

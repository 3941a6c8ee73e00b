"""Benchmark ``export --max-frequency`` of a large oil-film model (issue 20: "in seconds").

    python bench/bench_export_large.py [--elements 500] [--max-frequency 500] [--speed 3000] [--json out.json]

Runs ``bevelrotor export scenarios/paper_oilfilm.toml --set rotors.0.segments.1.elements=N
--max-frequency F --fmu OUT`` (FMI 2.0) in a child process and reports its wall time, CPU time
(user + system of the child: what the machine's load does not inflate), peak memory (ru_maxrss)
and the 1-minute load average before and after. The reduction runs on the sparse matrices
(:mod:`bevelrotor.export.sparse_reduce`); the full dense export of the same model is refused by
its work estimate (:mod:`bevelrotor.export.limits`), whose line is timed too (``--refusal``).
Target: an export of the 500-element model (3040 reduced DOF, 6080 states) in seconds of CPU.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(args: list[str]) -> dict:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "bevelrotor.cli", *args], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {
        "returncode": r.returncode,
        "wall_s": wall,
        "cpu_s": cpu,
        "peak_rss_MB": after.ru_maxrss / 1024,
        "stdout_all": r.stdout,
        "stderr": r.stderr.strip().splitlines()[-1:] if r.stderr.strip() else [],
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, default=500)
    ap.add_argument("--max-frequency", type=float, default=500.0)
    ap.add_argument("--speed", type=float, default=3000.0)
    ap.add_argument("--refusal", action="store_true", help="also time the refusal of the full export")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    scen = str(ROOT / "scenarios" / "paper_oilfilm.toml")
    common = [scen, "--speed", f"{a.speed:g}", "--set", f"rotors.0.segments.1.elements={a.elements}"]
    out = {"elements": a.elements, "max_frequency_hz": a.max_frequency, "load_before": os.getloadavg()[0]}
    with tempfile.TemporaryDirectory() as d:
        fmu = str(Path(d) / "large.fmu")
        res = run(["export", *common, "--max-frequency", f"{a.max_frequency:g}", "--fmu", fmu, "--json"])
        out["export"] = res
        if res["returncode"] == 0:
            done = json.loads(res.pop("stdout_all"))
            out["states"], out["states_full"] = done["states"], done["states_full"]
            out["worst_port_error"] = max(v["max_rel_error"] for v in done["reduced_error"].values())
        if a.refusal:
            out["refusal"] = run(["export", *common, "--fmu", str(Path(d) / "full.fmu")])
    out["load_after"] = os.getloadavg()[0]
    e = out["export"]
    print(
        f"export --max-frequency {a.max_frequency:g} of {a.elements} elements: exit {e['returncode']}, "
        f"wall {e['wall_s']:.1f} s, CPU {e['cpu_s']:.1f} s, peak {e['peak_rss_MB']:.0f} MB "
        f"(load {out['load_before']:.1f} -> {out['load_after']:.1f} on {os.cpu_count()} cores)"
    )
    if "states" in out:
        print(
            f"  {out['states']} of {out['states_full']} states kept; worst port error at the source frequency {out['worst_port_error']:.2g}"
        )
    if e["returncode"]:
        print("  " + " ".join(e["stderr"]))
    if "refusal" in out:
        f = out["refusal"]
        print(f"refusal of the full export: exit {f['returncode']}, wall {f['wall_s']:.1f} s, CPU {f['cpu_s']:.1f} s")
        print("  " + " ".join(f["stderr"]))
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=2, default=float))
    return 0 if e["returncode"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

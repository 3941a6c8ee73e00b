"""The hostile-user campaign of issue 20: seeded mutations of the shipped scenarios and of the
command-line options, every subcommand run as a subprocess with a timeout, each outcome
classified.

    python scripts/campaign.py N SEED [--jobs 2] [--timeout 90] [--out results.jsonl] [--package DIR]

Classes (one per case, the first that applies):

``traceback``     "Traceback" on stderr (any exit code)
``hang``          no exit within the timeout (the process group is killed)
``exit-other``    an exit code other than 0 and 2
``multi-line``    exit 2 with more than one line on stderr
``unlocated``     exit 2, one line, but it names neither a file, an option nor a key
``wrong-verdict`` a verdict group (stability / level1 / modes on one mutant) that disagrees
``suspicious``    exit 0 with NaN/inf in the JSON, a negative frequency, or no JSON at all
``error``         exit 2 with one ``bevelrotor: error:`` line naming a key/option (the rule)
``ok``            exit 0 with finite JSON (or the file it was asked to write)

Mutations of a scenario (one to three per mutant, seeded): a numeric value scaled by 1e-12 ..
1e300, set to 0, negated, NaN, +-inf, 1e-300, of the wrong type (string, bool, list, table),
deleted, a string holding control characters, a list lengthened, shortened or emptied. Options:
each command's own options set to 0, negative, NaN, inf, huge, tiny, text, empty, malformed
ranges. The mutant is written as TOML by this script (inline tables, not the project's writer).
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures as cf
import copy
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
PYTHONPATH = str(ROOT / "python")  # the package under test (--package: another checkout's)
SCEN = ROOT / "scenarios"
MODELS = ["paper.toml", "paper_oilfilm.toml", "ross_two_shaft.toml", "ross_two_shaft_helical.toml"]
MESHED = ["paper_mesh.toml", "mathieu_mesh.toml"]
STUDIES = ["study_boundary.toml", "study_spiral_angle.toml"]

# (command, scenarios, base arguments): each cheap on the shipped models (2-20 s).
COMMANDS = [
    ("info", MODELS + MESHED, []),
    ("modes", MODELS, ["--speed", "3000"]),
    ("modes", MODELS, ["--speed", "3000", "--count", "4"]),
    ("critical", MODELS, ["--count", "2"]),
    ("campbell", MODELS, ["--speeds", "0:3000:3"]),
    ("stability", MODELS, ["--samples", "3"]),
    ("response", MODELS, ["--excitation", "unbalance", "--speeds", "0:3000:3"]),
    ("response", MODELS, ["--excitation", "torque", "--speed", "2800"]),
    ("ucs", MODELS, ["--count", "3"]),
    ("api617", MODELS, ["--mcs", "3000", "--points", "20"]),
    ("level1", MODELS, ["--points", "3"]),
    ("runup", MODELS, ["--from", "500", "--to", "1000", "--duration", "0.1"]),
    ("runup", ["paper_oilfilm.toml", "ross_two_shaft.toml"], ["--from", "0", "--to", "800", "--duration", "0.2"]),
    (
        "runup",
        ["paper_oilfilm.toml"],
        ["--from", "500", "--to", "1000", "--duration", "0.1", "--bearings", "nonlinear"],
    ),
    ("simulate", MODELS, ["--speed", "1000", "--duration", "0.01", "--step", "1e-4", "--master", "newmark"]),
    ("simulate", MODELS, ["--speed", "1000", "--duration", "0.01", "--step", "1e-4", "--master", "exact"]),
    (
        "simulate",
        ["paper_oilfilm.toml"],
        ["--speed", "1000", "--duration", "0.01", "--step", "1e-4", "--master", "newmark", "--bearings", "nonlinear"],
    ),
    ("export", MODELS, ["--speed", "1000", "--fmu", "{tmp}/x.fmu"]),
    ("export", MODELS, ["--speed", "1000", "--modelica", "{tmp}/x.mo"]),
    ("export", ["paper_oilfilm.toml"], ["--speed", "1000", "--ssp", "{tmp}/x.ssp", "--axial-support", "8:1e8"]),
    ("export", ["paper_oilfilm.toml"], ["--scheduled", "--from", "500", "--to", "1000", "--fmu", "{tmp}/y.fmu"]),
    ("crosscheck", ["paper.toml", "paper_oilfilm.toml"], ["--speed", "1000", "--masters", "fmpy"]),
    ("mesh", MESHED, []),
    ("mesh-response", MESHED, ["--speeds", "1000:2000:3"]),
    ("mesh-campbell", MESHED, ["--speeds", "1000:2000:3"]),
    ("parametric", MESHED, ["--speeds", "1000:2000:3"]),
    ("study", STUDIES, ["--out", "{tmp}/study", "--no-figures"]),
    ("paper", [None], ["--no-crosscheck", "--sweep-points", "5", "--campbell-points", "5"]),
]
NO_JSON: set[str] = set()  # every command prints JSON with --json
NO_QUIET = {"export"}  # no progress bar to silence

NUM = ["0", "-1", "nan", "inf", "-inf", "1e300", "1e-300", "abc", "", "18446744073709551616", "1e7", "0.5"]
SPEEDS = ["0", "-5", "nan", "inf", "1e300", "1e-300", "abc", "", "1e7", "10000000.5", "1"]
GRIDS = ["0:1:1", "0:1e300:5", "1:0:3", "0:10:18446744073709551616", "x", "1:2", "nan:1:3", "0:0:3", "5:5:1"]
RANGES = ["0:1", "5:1", "nan:5", "0:1e300", "a:b", "1:2:3", "0:0", "-1:5"]
OPTIONS = {
    "--speed": SPEEDS,
    "--count": NUM,
    "--samples": NUM,
    "--points": NUM,
    "--mcs": SPEEDS,
    "--min-speed": SPEEDS,
    "--trip": SPEEDS,
    "--max": SPEEDS,
    "--from": SPEEDS,
    "--to": SPEEDS,
    "--duration": NUM,
    "--step": NUM + ["1e-9", "0.3"],
    "--decimate": NUM,
    "--speeds": GRIDS,
    "--range": RANGES,
    "--order": NUM,
    "--modes": NUM,
    "--node": ["0", "-1", "99", "x", "1.5", "4"],
    "--q-max": NUM,
    "--qa": NUM,
    "--stage": NUM,
    "--stiffness": ["1:2:3", "1e20:1e30:5", "1e6:1e9:1", "1e6:1e9:100000", "nan:1:3", "x", "0:1e8:3"],
    "--max-frequency": NUM,
    "--torque": NUM,
    "--axial-support": ["8:0", "8:-1", "99:1e8", "x", "8:nan", "8"],
    "--amplitude": NUM,
    "--alpha": NUM,
    "--masters": ["", "x", "fmpy,fmpy", "rumoca,x"],
    "--tolerance": NUM,
    "--orders": NUM,
    "--harmonics": NUM,
    "--mesh": NUM,
    "--steps": NUM,
    "--workers": ["0", "-1", "1000", "x", "1"],
    "--scheduler": [
        "tcp://127.0.0.1:9",
        "tcp://10.0.0.1:8786",
        "tcp://127.0.0.1:8786#@10.0.0.1:8786",
        "x",
        "inproc://",
    ],
    "--sweep-points": NUM,
    "--campbell-points": NUM,
    "--excitation": ["x", ""],
    "--bearings": ["x"],
    "--master": ["x"],
    "--fmi-version": ["1", "4", "x"],
    "--power-tolerance": NUM,
    "--profile": ["/dev/null", "{tmp}", "{tmp}/missing.csv", "{tmp}/bad.csv", "{tmp}/fifo"],
}
# options each command takes (added when absent)
EXTRA = {
    "modes": ["--count"],
    "critical": ["--order", "--max"],
    "campbell": ["--modes"],
    "stability": ["--range"],
    "ucs": ["--stiffness"],
    "api617": ["--min-speed", "--trip", "--max"],
    "level1": ["--node", "--speed", "--q-max", "--qa", "--stage"],
    "runup": ["--step", "--decimate", "--profile"],
    "simulate": ["--amplitude", "--alpha"],
    "export": ["--max-frequency", "--torque", "--axial-support", "--fmi-version", "--power-tolerance"],
    "crosscheck": ["--tolerance"],
    "mesh-response": ["--orders", "--harmonics"],
    "mesh-campbell": ["--orders", "--mesh"],
    "parametric": ["--steps"],
    "study": ["--workers", "--scheduler"],
    "paper": [],
}

NUMERIC_FACTORS = [0.0, -1.0, 1e-12, 1e-6, 1e-3, 0.1, 0.5, 2.0, 10.0, 1e3, 1e6, 1e12, 1e300]
CONTROL = ["a\u0001b", "x\u0000", "\u001b[31mred", "tab\there", "new\nline", "\uffff", 'q"uote<&>', "x" * 2000]
WRONG = ["s", True, [], {}, [1, 2], {"a": 1}]


# ------------------------------------------------------------------ a TOML writer of its own
def _key(k):
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else json.dumps(k)


def _val(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        out = []
        for ch in v:
            o = ord(ch)
            if ch in '"\\':
                out.append("\\" + ch)
            elif o < 0x20 or o == 0x7F or 0xD800 <= o <= 0xDFFF:
                out.append(f"\\u{o:04x}")
            else:
                out.append(ch)
        return '"' + "".join(out) + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_val(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_val(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def dumps(d):
    return "".join(f"{_key(k)} = {_val(v)}\n" for k, v in d.items())


# ------------------------------------------------------------------ mutations
def _leaves(d, prefix=()):
    out = []
    if isinstance(d, dict):
        items = d.items()
    elif isinstance(d, list):
        items = enumerate(d)
    else:
        return out
    for k, v in items:
        out.append((prefix + (k,), v))
        out += _leaves(v, prefix + (k,))
    return out


def mutate(rng, raw):
    """``raw`` with one to three mutations; returns (dict, [descriptions])."""
    d = copy.deepcopy(raw)
    what = []
    for _ in range(rng.choice((1, 1, 1, 2, 3))):
        leaves = _leaves(d)
        if not leaves:
            break
        path, v = rng.choice(leaves)
        parent = d
        for p in path[:-1]:
            parent = parent[p]
        last = path[-1]
        name = ".".join(map(str, path))
        r = rng.random()
        if r < 0.12:
            del parent[last]
            what.append(f"del {name}")
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float, str, list, dict)):
            new = rng.choice(WRONG + [0, -1.0])
        elif isinstance(v, (int, float)):
            r2 = rng.random()
            if r2 < 0.55:
                f = rng.choice(NUMERIC_FACTORS)
                new = v * f
                if isinstance(v, int) and abs(new) < 2**62:
                    new = int(new)
            elif r2 < 0.8:
                new = rng.choice([math.nan, math.inf, -math.inf, 1e-300, -1e-300, 1e308, 2**63, -(2**63)])
            else:
                new = rng.choice(WRONG + [str(v)])
        elif isinstance(v, str):
            new = rng.choice(CONTROL + [1, 0.0, [], ""])
        elif isinstance(v, list):
            r2 = rng.random()
            if r2 < 0.3 and v:
                new = v + [copy.deepcopy(v[-1])]
            elif r2 < 0.6 and v:
                new = v[:-1]
            elif r2 < 0.8:
                new = []
            else:
                new = v * 50 if v else [0]
        else:  # a table
            new = rng.choice([{}, [], 1, "x"])
        parent[last] = new
        what.append(f"{name}={_val(new)[:60]}")
    return d, what


def verdict_baseline():
    """The verdict groups on every shipped model, unmutated, at 30 and 2800 rpm (24 cases): the
    random draws rarely leave a mutant valid enough to reach a verdict."""
    cases = []
    for sc in MODELS:
        for rpm in (30, 2800):
            gid = f"{sc}@{rpm}"
            for cmd, extra in (
                ("stability", ["--range", f"{rpm - 10}:{rpm}", "--samples", "3"]),
                ("level1", ["--speed", str(rpm), "--points", "3"]),
                ("modes", ["--speed", str(rpm)]),
            ):
                cases.append(dict(cmd=cmd, scenario=sc, args=extra, mutant=None, what=[], group=gid))
    return cases


def make_cases(n, seed):
    """``n`` cases: dict(cmd, scenario, args, mutant, what, group)."""
    rng = random.Random(seed)
    raws = {s: tomllib.loads((SCEN / s).read_text()) for s in MODELS + MESHED + STUDIES}
    cases = []
    while len(cases) < n:
        if rng.random() < 0.08:  # a verdict group: stability, level1, modes on one mutant
            sc = rng.choice(MODELS)
            mut, what = mutate(rng, raws[sc])
            gid = len(cases)
            rpm = rng.choice([2800, 2800, 30])  # at 30 rpm the films are overdamped
            for cmd, extra in (
                ("stability", ["--range", f"{rpm - 10}:{rpm}", "--samples", "3"]),
                ("level1", ["--speed", str(rpm), "--points", "3"]),
                ("modes", ["--speed", str(rpm)]),
            ):
                cases.append(dict(cmd=cmd, scenario=sc, args=extra, mutant=mut, what=what, group=gid))
            continue
        cmd, scs, base = rng.choice(COMMANDS)
        sc = rng.choice(scs)
        args = list(base)
        mut, what = None, []
        r = rng.random()
        if sc is not None and r < 0.6:
            mut, what = mutate(rng, raws[sc])
        if sc is None or r >= 0.5:
            opts = [o for o in args if o in OPTIONS] + EXTRA.get(cmd, [])
            if opts:
                opt = rng.choice(opts)
                val = rng.choice(OPTIONS[opt])
                if opt == "--profile":  # a profile replaces the ramp
                    for o in ("--from", "--to", "--duration"):
                        if o in args:
                            del args[args.index(o) : args.index(o) + 2]
                if opt in args:
                    args[args.index(opt) + 1] = val
                else:
                    args += [opt, val]
                what.append(f"{opt} {val!r}")
        cases.append(dict(cmd=cmd, scenario=sc, args=args, mutant=mut, what=what, group=None))
    return cases


# ------------------------------------------------------------------ running and classifying
LOCATED = re.compile(
    r"^bevelrotor: error: (\S+\.toml: |--set: |--[a-z][\w-]*[ :=]|argument --[a-z][\w-]*: "
    r"|argument [a-z][\w-]*: |unrecognized arguments: |[a-z_]+(\[\d+\]|\.[a-z_0-9]+)+|\S+: )"
)


def _walk_bad(x, key=""):
    """(NaN/inf found, negative frequency found) in a parsed JSON document."""
    if isinstance(x, dict):
        return [b for k, v in x.items() for b in _walk_bad(v, k)]
    if isinstance(x, list):
        return [b for v in x for b in _walk_bad(v, key)]
    if isinstance(x, float):
        if not math.isfinite(x):
            return [f"non-finite {key}"]
        if x < 0 and ("frequency" in key or key.endswith("_hz")):
            return [f"negative {key}"]
    return []


def run_case(i, case, tmp_root, timeout):
    tmp = Path(tempfile.mkdtemp(prefix=f"c{i}_", dir=tmp_root))
    for f in SCEN.glob("*.toml"):
        shutil.copy(f, tmp / f.name)
    (tmp / "bad.csv").write_text("t,rpm\n0,100\nx,nan\n")
    try:
        os.mkfifo(tmp / "fifo")
    except OSError:
        pass
    sc = case["scenario"]
    if case["mutant"] is not None:
        name = "mutant.toml"
        (tmp / name).write_text(dumps(case["mutant"]))
        sc = str(tmp / name)
    elif sc is not None:
        sc = str(tmp / sc)
    cmd = case["cmd"]
    argv = [cmd] + ([sc] if sc else []) + [a.replace("{tmp}", str(tmp)) for a in case["args"]]
    if cmd not in NO_JSON:
        argv.append("--json")
    if cmd not in NO_QUIET:
        argv.append("--quiet")
    env = dict(os.environ, PYTHONPATH=PYTHONPATH, MPLBACKEND="Agg", OMP_NUM_THREADS="1")
    env.pop("CI", None)
    t0 = time.time()
    p = subprocess.Popen(
        ["nice", PY, "-m", "bevelrotor.cli", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        stdin=subprocess.DEVNULL,
        cwd=tmp,
        env=env,
        start_new_session=True,
    )
    try:
        out, err = p.communicate(timeout=timeout)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        rc = None
    dt = time.time() - t0
    out, err = out.decode(errors="replace"), err.decode(errors="replace")
    shutil.rmtree(tmp, ignore_errors=True)
    res = dict(case, argv=argv, rc=rc, seconds=round(dt, 2), stderr=err[-3000:], stdout_head=out[:300])
    res.pop("mutant")
    res["cls"], res["detail"] = classify(cmd, rc, out, err)
    res["verdict"] = verdict(cmd, rc, out, err)
    return res


def _argv(case, tmp):
    """The command line of ``case`` with its files written into scratch folder ``tmp``."""
    sc = case["scenario"]
    if case["mutant"] is not None:
        for f in SCEN.glob("*.toml"):  # a mutant's `extends` names its neighbours
            shutil.copy(f, tmp / f.name)
        (tmp / "mutant.toml").write_text(dumps(case["mutant"]))
        sc = str(tmp / "mutant.toml")
    elif sc is not None:
        sc = str(SCEN / sc)
    cmd = case["cmd"]
    argv = [cmd] + ([sc] if sc else []) + [a.replace("{tmp}", str(tmp)) for a in case["args"]]
    return argv + (["--json"] if cmd not in NO_JSON else []) + (["--quiet"] if cmd not in NO_QUIET else [])


def run_inprocess(case, tmp, timeout=60):
    """One case in this process (the CI slice: no interpreter start-up per case); a hang is an
    alarm after ``timeout`` s. Returns (class, detail, argv)."""
    import contextlib
    import io
    import traceback

    from bevelrotor.cli import main as cli_main

    argv = _argv(case, Path(tmp))

    def alarm(*_):
        raise TimeoutError(f"hang: no exit within {timeout} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(int(timeout))
    out, err = io.StringIO(), io.StringIO()
    rc = None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = cli_main(argv)
            except SystemExit as e:
                rc = e.code
    except TimeoutError:
        rc = None
    except BaseException:  # noqa: BLE001 - a traceback is what the campaign looks for
        err.write(traceback.format_exc())
        rc = 1
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    cls, detail = classify(case["cmd"], rc, out.getvalue(), err.getvalue())
    return cls, detail, argv


def classify(cmd, rc, out, err):
    if "Traceback" in err:
        last = [ln for ln in err.strip().splitlines() if ln.strip()][-1]
        frames = re.findall(r'File "([^"]*bevelrotor[^"]*)", line (\d+)', err)
        where = f"{Path(frames[-1][0]).name}:{frames[-1][1]}" if frames else "?"
        return "traceback", f"{last[:160]} @ {where}"
    if rc is None:
        return "hang", ""
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    if rc == 2 and lines and lines[0].startswith("usage:"):  # argparse: usage, then one line
        lines = [ln for ln in lines if ln.startswith("bevelrotor") or not ln.startswith(" ")][1:]
    if rc == 2:
        if len(lines) != 1:
            return "multi-line", " | ".join(lines[-3:])[:300]
        if not LOCATED.match(lines[0]):
            return "unlocated", lines[0][:300]
        if "numerically degenerate" in lines[0]:
            return "error", lines[0][:300]
        return "error", lines[0][:200]
    if rc != 0:
        return "exit-other", f"exit {rc}: {' | '.join(lines[-2:])[:300]}"
    if cmd in NO_JSON:
        return "ok", ""
    try:
        doc = json.loads(out, parse_constant=lambda c: float(c))
    except ValueError:
        return "suspicious", "exit 0 without JSON"
    bad = _walk_bad(doc)
    if bad:
        return "suspicious", "; ".join(sorted(set(bad))[:4])
    if cmd == "level1":  # "undamped at Q = 0" must be a mode with no damping
        for nd in doc.get("nodes", []):
            z = (nd.get("first_forward_mode") or {}).get("damping_ratio")
            if nd.get("undamped_at_zero_q") and isinstance(z, float) and abs(z) > 1e-6:
                return "wrong-verdict", f"node {nd.get('node')}: undamped at Q = 0 with zeta {z:.3g}"
    return "ok", ""


def verdict(cmd, rc, out, err):
    """The verdict a command gives on growth at its speed: 'growing', 'not-growing' or None."""
    if cmd == "level1":
        if rc == 2 and "grows already without cross-coupling" in err:
            return "growing"
        return "not-growing" if rc == 0 else None
    if rc != 0:
        return None
    try:
        doc = json.loads(out, parse_constant=lambda c: float(c))
    except ValueError:
        return None
    if cmd == "stability":
        t = doc.get("threshold_rpm")
        return "growing" if (doc.get("unstable_at_start") or t is not None) else "not-growing"
    if cmd == "modes":
        z = [m.get("damping_ratio") for m in doc.get("modes", [])]
        z = [x for x in z if isinstance(x, float)]
        if any(x < -1e-6 for x in z):
            return "growing"
        if all(x > -1e-9 for x in z):
            return "not-growing"
        return "unclear"
    return None


def check_groups(results):
    """Mark the members of a verdict group whose clear verdicts disagree as wrong-verdict."""
    groups = collections.defaultdict(list)
    for r in results:
        if r["group"] is not None:
            groups[r["group"]].append(r)
    for members in groups.values():
        v = {r["cmd"]: r["verdict"] for r in members}
        clear = {c: x for c, x in v.items() if x in ("growing", "not-growing")}
        if len(set(clear.values())) > 1:
            for r in members:
                if r["cls"] in ("ok", "error"):
                    r["cls"], r["detail"] = "wrong-verdict", f"{clear}"


CLASSES = [
    "ok",
    "error",
    "traceback",
    "hang",
    "exit-other",
    "multi-line",
    "unlocated",
    "suspicious",
    "wrong-verdict",
]


def summary(results):
    c = collections.Counter(r["cls"] for r in results)
    lines = ["| class | cases |", "|---|---|"] + [f"| {k} | {c.get(k, 0)} |" for k in CLASSES]
    per = collections.defaultdict(collections.Counter)
    for r in results:
        per[r["cmd"]][r["cls"]] += 1
    lines += ["", "| command | " + " | ".join(CLASSES) + " |", "|---" * (len(CLASSES) + 1) + "|"]
    for cmd in sorted(per):
        lines.append(f"| {cmd} | " + " | ".join(str(per[cmd].get(k, 0)) for k in CLASSES) + " |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("n", type=int)
    ap.add_argument("seed", type=int)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=90.0)
    ap.add_argument("--out", default="campaign.jsonl")
    ap.add_argument("--only", default=None, help="comma list of commands to keep")
    ap.add_argument("--verdicts", action="store_true", help="add the 24 unmutated verdict-group cases")
    ap.add_argument("--package", default=None, help="python/ folder of the checkout to test (default: this one)")
    a = ap.parse_args(argv)
    if a.package:
        global PYTHONPATH
        PYTHONPATH = str(Path(a.package).resolve())
    cases = make_cases(a.n, a.seed) + (verdict_baseline() if a.verdicts else [])
    if a.only:
        keep = set(a.only.split(","))
        cases = [c for c in cases if c["cmd"] in keep]
    tmp_root = tempfile.mkdtemp(prefix="campaign_")
    t0 = time.time()
    results = []
    with open(a.out, "w") as fh, cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = {ex.submit(run_case, i, c, tmp_root, a.timeout): i for i, c in enumerate(cases)}
        for f in cf.as_completed(futs):
            r = f.result()
            results.append(r)
            fh.write(json.dumps(r) + "\n")
            fh.flush()
            if r["cls"] not in ("ok", "error"):
                print(f"[{r['cls']}] {r['seconds']}s {' '.join(r['argv'])} {r['what']}\n    {r['detail']}", flush=True)
    check_groups(results)
    with open(a.out, "w") as fh:
        for r in sorted(results, key=lambda r: r["argv"]):
            fh.write(json.dumps(r) + "\n")
    shutil.rmtree(tmp_root, ignore_errors=True)
    print(f"\n{len(results)} cases, seed {a.seed}, {time.time() - t0:.0f} s, jobs {a.jobs}\n")
    print(summary(results))
    for r in results:
        if r["cls"] == "wrong-verdict":
            print(f"[wrong-verdict] {' '.join(r['argv'])} {r['what']} {r['detail']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

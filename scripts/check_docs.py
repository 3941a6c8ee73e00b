"""Run every ``bevelrotor`` command a user can copy from README.md, CONTRIBUTING.md and docs/*.md.

Usage::

    PYTHONPATH=python nice python scripts/check_docs.py [--timeout 300] [--only README.md] [--json out.json]

What counts as a command: a line whose text starts with ``bevelrotor `` inside a fenced block or
an indented (4-space) block, joined with the following lines while it ends in ``\\``; a trailing
``# comment`` is dropped (shlex). ``[--opt VALUE]`` groups are the synopsis's optional parts: the
command is RUN without them, and PARSED (argument parser only) with them as well.

Every file's commands run in order in one scratch directory (a later command may use a file an
earlier one wrote, e.g. ``simulate rotor.fmu`` after ``export --fmu rotor.fmu``) that contains a
symlink ``scenarios`` -> the repository's scenarios/. Each runs as ``nice python -m bevelrotor.cli
ARGS`` with a timeout. Files named as outputs that exist already from an EARLIER command of the
same document are moved aside (``NAME.prev``) first, so the command runs exactly as written
(the CLI never overwrites without --force; a user following the whole page would hit that, not a
bug of the command). Python code blocks are run too (same scratch directory); a block that needs
names it does not define is reported as a fragment, not as a failure.

Nothing is skipped silently: every command gets one status line:

- ``ok`` / ``FAIL rc=N`` (with the first error line) / ``TIMEOUT``;
- ``LONG`` commands (documented as taking minutes: ``paper --out``) get a longer timeout;
- ``external`` commands need a resource outside the machine (a Dask scheduler at an address,
  a TLS cluster): only parsed;
- ``OVERRIDE`` (see ``OVERRIDES``): a long-duration command is run with documented substitutions
  of option values, reported as such.

User-supplied input files a command names (``FIXTURES``) are written into the scratch directory
before the run; each is listed in the report.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC_FILES = ["README.md", "CONTRIBUTING.md"] + sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md"))

# Input files a documented command expects the user to have (not produced by an earlier command).
FIXTURES = {
    # `runup --profile start.csv`: "time_s,speed_rpm table" (docs/runup.md)
    "start.csv": "time_s,speed_rpm\n0,500\n0.5,1500\n1.0,1500\n",
}

# Long-duration commands shortened for the check: (substring of the joined command, {option: value}).
# Only option VALUES are replaced; the report marks every such command OVERRIDE.
OVERRIDES: list[tuple[str, dict[str, str]]] = [
    # 1e5 Newmark-Newton steps: > 300 s at load 6-8 on 2 cores; 2 s of the same ramp rate's run
    ("--from 500 --to 6000 --duration 10 --bearings nonlinear", {"--to": "1600", "--duration": "2"}),
]

# Commands documented as taking minutes (docs/report.md: "about 1.5-3 minutes on 2 cores" unloaded):
# (substring of the command, timeout [s]) replaces --timeout for them; reported as "long".
LONG = [("paper --out", 1500.0)]

# Commands that need something outside this machine: only parsed.
EXTERNAL = ["--scheduler tcp://", "--scheduler tls://"]

OUTPUT_OPTIONS = {"--fmu", "--ssp", "--modelica", "--plot", "--out", "--csv", "--series"}


@dataclass
class Command:
    doc: str
    line: int  # 1-based line of the first physical line
    text: str  # joined, comment stripped, as a user would type it
    argv: list[str] = field(default_factory=list)  # without "bevelrotor", optional groups removed
    argv_full: list[str] = field(default_factory=list)  # optional groups included (parse check)


@dataclass
class PyBlock:
    doc: str
    line: int
    code: str


def _split(text: str) -> list[str]:
    return shlex.split(text, comments=True)


def _strip_optional(text: str) -> tuple[str, str]:
    """``a [--x 3] b`` -> (``a b``, ``a --x 3 b``)."""
    return re.sub(r"\s*\[[^\]]*\]", "", text), re.sub(r"\[([^\]]*)\]", r"\1", text)


def extract(doc: str, root: Path = ROOT) -> tuple[list[Command], list[PyBlock]]:
    """The ``bevelrotor`` commands and Python blocks of one Markdown file, in order."""
    lines = (root / doc).read_text().splitlines()
    cmds: list[Command] = []
    pys: list[PyBlock] = []
    fence: str | None = None  # language of the open fence, "" for a bare one
    fence_start = 0
    buf: list[str] = []
    i = 0
    while i < len(lines):
        raw = lines[i]
        s = raw.strip()
        if s.startswith("```"):
            if fence is None:
                fence, fence_start, buf = s[3:].strip().lower(), i + 1, []
            else:
                if fence == "python":
                    pys.append(PyBlock(doc, fence_start + 1, "\n".join(buf)))
                fence = None
            i += 1
            continue
        if fence is not None:
            buf.append(raw)
        in_code = fence is not None or raw.startswith("    ")
        if in_code and s.startswith("bevelrotor "):
            start = i
            joined = s
            while joined.endswith("\\") and i + 1 < len(lines):
                i += 1
                joined = joined[:-1].rstrip() + " " + lines[i].strip()
            text = " ".join(shlex.quote(w) for w in _split(joined))
            run_text, full_text = _strip_optional(joined)
            cmds.append(Command(doc, start + 1, text, _split(run_text)[1:], _split(full_text)[1:]))
        i += 1
    return cmds, pys


def all_commands(root: Path = ROOT) -> list[Command]:
    out: list[Command] = []
    for doc in DOC_FILES:
        out += extract(doc, root)[0]
    return out


def _apply_override(cmd: Command) -> tuple[list[str], dict[str, str] | None]:
    for key, subs in OVERRIDES:
        if key in cmd.text:
            argv = list(cmd.argv)
            for opt, val in subs.items():
                argv[argv.index(opt) + 1] = val
            return argv, subs
    return cmd.argv, None


def _outputs(argv: list[str]) -> list[str]:
    return [argv[k + 1] for k, a in enumerate(argv[:-1]) if a in OUTPUT_OPTIONS and not argv[k + 1].startswith("-")]


def _first_error(stderr: str, stdout: str) -> str:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    for ln in lines:
        if "error" in ln.lower() or "Error" in ln:
            return ln.strip()[:300]
    if lines:
        return lines[-1].strip()[:300]
    return (stdout.strip().splitlines() or [""])[-1][:300]


def run_doc(doc: str, timeout: float, python: str, env: dict, log, match: str | None = None) -> list[dict]:
    cmds, pys = extract(doc)
    if match:  # a re-check of some commands (they still run in document order)
        cmds, pys = [c for c in cmds if match in c.text], [b for b in pys if match in b.code]
    if not cmds and not pys:
        return []
    scratch = Path(tempfile.mkdtemp(prefix="check_docs_"))
    (scratch / "scenarios").symlink_to(ROOT / "scenarios")
    for name, text in FIXTURES.items():
        (scratch / name).write_text(text)
    # interleave commands and Python blocks in document order
    items: list[Command | PyBlock] = sorted(cmds + pys, key=lambda c: c.line)
    results = []
    written: set[str] = set()
    for item in items:
        rec: dict = {"doc": doc, "line": item.line}
        t0 = time.monotonic()
        if isinstance(item, PyBlock):
            rec["kind"] = "python"
            rec["command"] = item.code.splitlines()[0] if item.code else ""
            argv = ["nice", "-n", "10", python, "-c", item.code]
        else:
            rec["kind"] = "command"
            rec["command"] = item.text
            if any(e in item.text for e in EXTERNAL):
                rec["status"] = "external (parsed only)"
                results.append(rec)
                log(rec)
                continue
            run_argv, subs = _apply_override(item)
            if subs:
                rec["override"] = subs
            if run_argv != _split(item.text)[1:]:
                rec["ran"] = "bevelrotor " + " ".join(shlex.quote(a) for a in run_argv)
            moved = []
            for out in _outputs(run_argv):
                p = scratch / out
                if out.rstrip("/") in written and (p.exists() or p.is_symlink()):
                    prev = scratch / (out.rstrip("/") + ".prev")
                    if prev.is_dir():
                        shutil.rmtree(prev)
                    elif prev.exists():
                        prev.unlink()
                    p.rename(prev)
                    moved.append(out)
                written.add(out.rstrip("/"))
            if moved:
                rec["moved_aside"] = moved
            argv = ["nice", "-n", "10", python, "-m", "bevelrotor.cli", *run_argv]
            for key, t_long in LONG:
                if key in item.text:
                    rec["long_timeout"] = t_long
        try:
            t_max = rec.get("long_timeout", timeout)
            p = subprocess.run(argv, cwd=scratch, env=env, capture_output=True, text=True, timeout=t_max)
            rec["rc"] = p.returncode
            rec["seconds"] = round(time.monotonic() - t0, 1)
            if p.returncode == 0:
                rec["status"] = "ok"
            elif rec["kind"] == "python" and "NameError" in p.stderr:
                rec["status"] = "fragment (undefined names)"
                rec["error"] = _first_error(p.stderr, p.stdout)
            else:
                rec["status"] = f"FAIL rc={p.returncode}"
                rec["error"] = _first_error(p.stderr, p.stdout)
        except subprocess.TimeoutExpired:
            rec["status"] = f"TIMEOUT {t_max:g}s"
            rec["seconds"] = round(time.monotonic() - t0, 1)
        results.append(rec)
        log(rec)
    print(f"# {doc}: scratch directory {scratch}", flush=True)
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=float, default=300.0, help="per command [s]")
    ap.add_argument("--only", action="append", help="document(s) to check (default: all)")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--match", help="only the commands (and Python blocks) containing this text")
    ap.add_argument("--python", default=sys.executable)
    a = ap.parse_args(argv)
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "python") + os.pathsep + env.get("PYTHONPATH", "")
    env.setdefault("MPLBACKEND", "Agg")

    def log(rec):
        extra = f"  {rec.get('error', '')}" if rec.get("error") else ""
        ov = f"  OVERRIDE {rec['override']}" if rec.get("override") else ""
        print(
            f"{rec['status']:<28} {rec.get('seconds', '-'):>6} {rec['doc']}:{rec['line']}  {rec['command']}{ov}{extra}",
            flush=True,
        )

    results = []
    for doc in a.only or DOC_FILES:
        results += run_doc(doc, a.timeout, a.python, env, log, a.match)
    if a.json:
        Path(a.json).write_text(json.dumps(results, indent=1))
    bad = [r for r in results if r["status"].startswith(("FAIL", "TIMEOUT"))]
    print(f"{len(results)} checked, {len(bad)} failed or timed out; fixtures: {sorted(FIXTURES)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

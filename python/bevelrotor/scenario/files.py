"""Reading scenario files (:func:`load_scenario`): TOML, ``extends`` chains, overrides.

Every key remembers which file (or ``--set``) it came from, so that error messages name it.
"""

from __future__ import annotations

import copy
import re
import tomllib
from pathlib import Path

from bevelrotor import BevelRotorError
from bevelrotor.scenario.overrides import _apply
from bevelrotor.scenario.parse import Scenario, _parse
from bevelrotor.scenario.schema import _one_line, _show

# ---------------------------------------------------------------------------------------------
# Files and extends
# ---------------------------------------------------------------------------------------------


def _units(d: dict, prefix: tuple, display: str, out: dict):
    for k, v in d.items():
        p = prefix + (k,)
        out[p] = display
        if isinstance(v, dict):
            _units(v, p, display, out)
    return out


def _lookup(d, path):
    for p in path:
        if not isinstance(d, dict) or p not in d:
            return None
        d = d[p]
    return d


def _deep_merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _drop_below(origins: dict, p: tuple):
    n = len(p)
    for q in [q for q in origins if len(q) > n and q[:n] == p]:
        del origins[q]


_TOML_POS = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")


def _read_toml(path: Path, display: str, referrer: str | None) -> dict:
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        if referrer:
            raise BevelRotorError(_one_line(f"{referrer}: extends: file not found: {display}")) from None
        raise BevelRotorError(_one_line(f"{display}: file not found")) from None
    except OSError as e:
        raise BevelRotorError(_one_line(f"{display}: cannot read file ({e.strerror or e})")) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise BevelRotorError(_one_line(f"{display}: not UTF-8 text (byte {e.start})")) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        m = _TOML_POS.search(msg)
        if m:
            where = f"line {m.group(1)}, column {m.group(2)}"
            msg = msg[: m.start()]
        else:
            lines = text.count("\n") + (0 if text.endswith("\n") else 1)
            where = f"line {max(lines, 1)} (end of document)"
            msg = re.sub(r"\s*\(at end of document\)\s*$", "", msg)
        raise BevelRotorError(_one_line(f"{display}: {where}: TOML syntax error: {msg}")) from None


def _load_chain(path: Path, display: str, chain: tuple, referrer: str | None):
    """Read a file and its extends chain: (merged raw without extends, origins, files)."""
    real = path.resolve()
    for r, d in chain:
        if r == real:
            cycle = " -> ".join([c[1] for c in chain] + [display])
            raise BevelRotorError(_one_line(f"{referrer}: extends: cycle {cycle}"))
    raw = _read_toml(path, display, referrer)
    chain = chain + ((real, display),)
    if "extends" not in raw:
        return raw, _units(raw, (), display, {}), [real]
    ext = raw.pop("extends")
    if not isinstance(ext, str) or not ext.strip():
        raise BevelRotorError(
            _one_line(f"{display}: extends: must be a non-empty string path (got {_show(ext)})")
        )
    base_path = Path(ext) if Path(ext).is_absolute() else path.parent / ext
    base_raw, base_origins, base_files = _load_chain(base_path, str(base_path), chain, display)
    merged = _deep_merge(base_raw, raw)
    origins = dict(base_origins)
    for p, disp in _units(raw, (), display, {}).items():
        if isinstance(_lookup(base_raw, p), dict) and isinstance(_lookup(raw, p), dict):
            continue  # a table merged key by key: its own keys carry their origins
        _drop_below(origins, p)
        origins[p] = disp
    return merged, origins, [real] + base_files


def load_scenario(path, overrides=()) -> Scenario:
    """Read, merge (``extends``), override and validate a scenario file.

    Parameters
    ----------
    path : str or Path
        The TOML file. Error messages name it as given.
    overrides : sequence of str
        ``KEY=VALUE`` strings (see :func:`apply_overrides`), applied after ``extends``; the file
        is never modified.

    Raises
    ------
    bevelrotor.BevelRotorError
        One line, ``<file>: <key path>: <reason>``, for any problem with the input.
    """
    path = Path(path)
    display = str(path)
    raw, origins, files = _load_chain(path, display, (), None)
    origins[()] = display
    if overrides:
        raw, touched = _apply(raw, overrides, "--set")
        for p in touched:
            _drop_below(origins, p)
            origins[p] = "--set"
    return _parse(raw, display, origins, path=path, files=files)

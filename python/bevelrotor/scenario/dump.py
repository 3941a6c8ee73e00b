"""Writing a raw scenario dict back as TOML text (:func:`dumps_toml`)."""

from __future__ import annotations

import json
import math
import re

# ---------------------------------------------------------------------------------------------
# Writing TOML back
# ---------------------------------------------------------------------------------------------

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _toml_key(k: str) -> str:
    return k if _BARE_KEY.match(k) else json.dumps(k, ensure_ascii=False)


def _toml_value(v) -> str:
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
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if hasattr(v, "isoformat"):
        return v.isoformat()
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


toml_value = _toml_value  # public: one TOML value as text (also the VALUE of --set KEY=VALUE)


def _is_aot(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _dump_table(d: dict, prefix: list, out: list):
    for k, v in d.items():
        if not isinstance(v, dict) and not _is_aot(v):
            out.append(f"{_toml_key(k)} = {_toml_value(v)}")
    for k, v in d.items():
        name = ".".join(_toml_key(p) for p in prefix + [k])
        if isinstance(v, dict):
            out.append(f"\n[{name}]")
            _dump_table(v, prefix + [k], out)
        elif _is_aot(v):
            for item in v:
                out.append(f"\n[[{name}]]")
                _dump_table(item, prefix + [k], out)


def dumps_toml(raw: dict) -> str:
    """TOML text for a raw scenario dict (as in :attr:`Scenario.raw`); ``tomllib`` reads it back equal."""
    out: list = []
    _dump_table(raw, [], out)
    return "\n".join(out).lstrip("\n") + "\n"

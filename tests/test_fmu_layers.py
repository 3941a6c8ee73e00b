"""The C core of the FMUs points one way (issue 19): glue -> LTI core (br_model) -> scheduled core
(br_sched) -> instance data (br_instance) -> linear algebra (br_linalg).  A file may include and
call only what is below it; the scheduled core never reaches back into the LTI core.

Read from the sources themselves (``#include`` lines and the function names each header declares),
so a new upward include or call fails here."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "fmu_build" / "src"
# layer of each unit, top first; a unit may use units of a strictly lower layer only
LAYERS = {
    "fmi2_glue": 4,
    "fmi3_glue": 4,
    "br_model": 3,
    "br_bearing": 3,
    "br_sched": 2,
    "br_mesh": 2,
    "br_instance": 1,
    "br_linalg": 0,
}
# the bearing FMU's core is a second implementation of br_model.h (compiled instead of br_model.c):
# it includes that header and defines its functions as br_model.c does
IMPLEMENTS = {"br_bearing": "br_model"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"(br_\w+)\.h"', re.MULTILINE)
DECL = re.compile(r"^BR_INTERNAL\s+[\w\s\*]+?\b(br_\w+)\s*\(", re.MULTILINE)


def _text(unit: str, ext: str) -> str:
    p = SRC / f"{unit}.{ext}"
    return p.read_text() if p.is_file() else ""


def _declared(unit: str) -> set[str]:
    return set(DECL.findall(_text(unit, "h")))


def test_every_core_file_is_in_a_layer():
    units = {p.stem for p in SRC.glob("*.[ch]")}
    assert units == set(LAYERS), units ^ set(LAYERS)


@pytest.mark.parametrize("unit", sorted(LAYERS))
def test_includes_point_down(unit):
    for ext in ("c", "h"):
        for inc in INCLUDE.findall(_text(unit, ext)):
            if inc == unit or IMPLEMENTS.get(unit) == inc:
                continue  # a unit's own header (or the interface it implements)
            assert LAYERS[inc] < LAYERS[unit], f"{unit}.{ext} includes {inc}.h (layer {LAYERS[inc]} >= {LAYERS[unit]})"


@pytest.mark.parametrize("unit", sorted(LAYERS))
def test_calls_point_down(unit):
    """No function declared by a header of the same or a higher layer is named in this unit."""
    code = _text(unit, "c") + _text(unit, "h")
    for other, layer in LAYERS.items():
        if other == unit or layer < LAYERS[unit] or IMPLEMENTS.get(unit) == other:
            continue
        used = {f for f in _declared(other) if re.search(rf"\b{f}\s*\(", code)}
        assert not used, f"{unit} calls {sorted(used)} of {other} (layer {layer} >= {LAYERS[unit]})"


def test_the_declaration_scan_sees_the_interfaces():
    """The check above is only as good as the scan: it must find the cores' entry points."""
    assert {"br_do_step", "br_state_get", "br_model_create"} <= _declared("br_model")
    assert {"br_sched_do_step", "br_sched_load"} <= _declared("br_sched")
    assert "br_fail" in _declared("br_instance") and "br_expm" in _declared("br_linalg")

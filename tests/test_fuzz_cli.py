"""Property-based fuzz of every subcommand's numeric options and of scenario keys (hypothesis,
derandomized: the same examples every CI run). Property: a value outside the option's allowed
range is exit 2 with exactly one ``bevelrotor: error:`` line that NAMES the option (or the
scenario key), no traceback, and nothing printed on stdout, before any analysis runs (so each
example takes well under a second). A message stripped of its key, or a value that slips
through to the analysis, fails here. The whole file stays under ~60 s."""

from __future__ import annotations

import contextlib
import io
import math
import os

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from bevelrotor.cli import main  # noqa: E402

OIL = "scenarios/paper_oilfilm.toml"
STUDY = "scenarios/study_spiral_angle.toml"
SETTINGS = settings(
    max_examples=25,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


def run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as e:  # argparse
            rc = e.code
    return rc, out.getvalue(), err.getvalue()


def assert_names(argv, needle):
    rc, out, err = run(argv)
    lines = [ln for ln in err.splitlines() if ln.startswith("bevelrotor: error:")]
    assert rc == 2, f"{argv}: exit {rc}\n{err[-2000:]}"
    assert len(lines) == 1 and "Traceback" not in err, f"{argv}:\n{err[-2000:]}"
    assert needle in lines[0], f"{argv}: the error does not name {needle!r}: {lines[0]}"
    assert out == "", f"{argv}: printed a result: {out[:200]}"


def fmt(x):
    return repr(x) if isinstance(x, float) and math.isfinite(x) else str(x)


# Values no speed / duration / count may take.
bad_speed = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf]),
    st.floats(min_value=1.0000001e7, max_value=1e308),
    st.floats(min_value=-1e308, max_value=-1e-6),
)
bad_positive = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 0.0]), st.floats(min_value=-1e308, max_value=-1e-9)
)
bad_count = st.one_of(st.integers(max_value=0), st.integers(min_value=10**8, max_value=10**18))

# (command, option, strategy, the other arguments it needs). Every numeric option of every
# subcommand that has a bounded domain (speeds in rpm, positive times, counts).
SPEED_OPTIONS = [
    ("info", "--speed", []),
    ("modes", "--speed", []),
    ("response", "--speed", ["--excitation", "unbalance"]),
    ("export", "--speed", ["--fmu", "{tmp}/x.fmu"]),
    ("export", "--speed", ["--bearing-fmu", "1", "--fmu", "{tmp}/b.fmu"]),
    ("export", "--speed", ["--bearing-ports", "--ssp", "{tmp}/w.ssp", "--step", "1e-6", "--duration", "1e-3"]),
    ("simulate", "--speed", ["--duration", "0.01", "--step", "1e-4"]),
    ("crosscheck", "--speed", []),
    ("level1", "--speed", []),
    ("api617", "--mcs", []),
    ("api617", "--min-speed", ["--mcs", "3000"]),
    ("api617", "--trip", ["--mcs", "3000"]),
    ("api617", "--max", ["--mcs", "3000"]),
    ("critical", "--max", []),
    ("runup", "--from", ["--to", "1000", "--duration", "0.5"]),
    ("runup", "--to", ["--from", "500", "--duration", "0.5"]),
]
POSITIVE_OPTIONS = [
    ("runup", "--duration", ["--from", "500", "--to", "1000"]),
    ("runup", "--step", ["--from", "500", "--to", "1000", "--duration", "0.5"]),
    ("simulate", "--duration", ["--speed", "1000", "--step", "1e-4"]),
    ("simulate", "--step", ["--speed", "1000", "--duration", "0.01"]),
    ("simulate", "--duration", ["--speed", "1000", "--step", "1e-4", "--master", "newmark", "--bearings", "nonlinear"]),
    ("simulate", "--duration", ["--speed", "1000", "--step", "1e-4", "--master", "exact"]),
    ("runup", "--step", ["--from", "500", "--to", "1000", "--duration", "0.5", "--bearings", "nonlinear"]),
    ("export", "--max-frequency", ["--speed", "3000", "--fmu", "{tmp}/x.fmu"]),
    ("export", "--step", ["--speed", "4500", "--bearing-ports", "--ssp", "{tmp}/w.ssp", "--duration", "1e-3"]),
    ("export", "--duration", ["--speed", "4500", "--bearing-ports", "--ssp", "{tmp}/w.ssp", "--step", "1e-6"]),
]
COUNT_OPTIONS = [
    ("modes", "--count", ["--speed", "1000"]),
    ("critical", "--count", []),
    ("critical", "--order", []),
    ("campbell", "--modes", ["--speeds", "0:3000:5"]),
    ("stability", "--samples", []),
    ("ucs", "--count", []),
    ("api617", "--points", ["--mcs", "3000"]),
    ("level1", "--points", []),
    ("runup", "--decimate", ["--from", "500", "--to", "1000", "--duration", "0.5"]),
]


def _argv(cmd, opt, value, rest, tmp):
    rest = [r.replace("{tmp}", str(tmp)) for r in rest]
    argv = [cmd, OIL, *rest]
    if "--speed" == opt and cmd == "modes":
        argv = [cmd, OIL]
    return [*argv, opt, fmt(value)]


@pytest.mark.parametrize("cmd, opt, rest", SPEED_OPTIONS, ids=[f"{c}{o}" for c, o, _ in SPEED_OPTIONS])
@SETTINGS
@given(value=bad_speed)
def test_speed_outside_range_names_the_option(tmp_path, cmd, opt, rest, value):
    assert_names(_argv(cmd, opt, value, rest, tmp_path), opt)


@pytest.mark.parametrize("cmd, opt, rest", POSITIVE_OPTIONS, ids=[f"{c}{o}" for c, o, _ in POSITIVE_OPTIONS])
@SETTINGS
@given(value=bad_positive)
def test_time_or_frequency_not_positive_names_the_option(tmp_path, cmd, opt, rest, value):
    assert_names(_argv(cmd, opt, value, rest, tmp_path), opt)


@pytest.mark.parametrize("cmd, opt, rest", COUNT_OPTIONS, ids=[f"{c}{o}" for c, o, _ in COUNT_OPTIONS])
@SETTINGS
@given(value=bad_count)
def test_count_outside_range_names_the_option(tmp_path, cmd, opt, rest, value):
    assert_names(_argv(cmd, opt, value, rest, tmp_path), opt)


MESH = "scenarios/paper_mesh.toml"
# the gear-mesh commands (issue 18) on the scenario with a periodic mesh
MESH_COUNT_OPTIONS = [
    ("mesh-response", "--orders"),
    ("mesh-response", "--harmonics"),
    ("mesh-campbell", "--orders"),
    ("mesh-campbell", "--mesh"),
    ("parametric", "--steps"),
]


@pytest.mark.parametrize("cmd, opt", MESH_COUNT_OPTIONS, ids=[f"{c}{o}" for c, o in MESH_COUNT_OPTIONS])
@SETTINGS
@given(value=bad_count)
def test_mesh_command_count_outside_range_names_the_option(cmd, opt, value):
    assert_names([cmd, MESH, "--speeds", "1000:2000:3", opt, value], opt)


@SETTINGS
@given(value=st.integers(max_value=1))
def test_mesh_fmu_sub_steps_below_two_name_the_option(tmp_path, value):
    # the periodic-mesh FMU (export --fmu of a [meshes.periodic] scenario)
    assert_names(
        ["export", MESH, "--speed", "2800", "--fmu", tmp_path / "m.fmu", "--mesh-steps", value], "--mesh-steps"
    )


@pytest.mark.parametrize("cmd", ["mesh-response", "mesh-campbell", "parametric"])
@SETTINGS
@given(spec=st.sampled_from(["1000:2000:0", "2000:1000:3", "-5:10:3", "a:b:c", "1:2", "nan:1:3", "1:inf:3"]))
def test_mesh_command_bad_speed_grid_names_the_option(cmd, spec):
    assert_names([cmd, MESH, "--speeds", spec], "--speeds")


@SETTINGS
@given(value=st.one_of(st.integers(max_value=0), st.integers(min_value=(os.cpu_count() or 1) + 1, max_value=10**9)))
def test_study_workers_outside_cores_names_the_option(tmp_path, value):
    assert_names(["study", STUDY, "--workers", value, "--out", tmp_path / "o", "--quiet"], "--workers")


@SETTINGS
@given(
    text=st.one_of(
        st.text(max_size=40), st.from_regex(r"(tcp|tls|ws|inproc|ucx)://[a-z0-9.@#:\[\]/]{0,30}", fullmatch=True)
    )
)
def test_scheduler_addresses_are_loopback_or_refused_in_one_line(tmp_path, text):
    """Any text: either dask's parse says loopback tcp (or tls with certificates: none given
    here, so refused), or one line naming --scheduler. Never a connection attempt elsewhere."""
    from bevelrotor import BevelRotorError
    from bevelrotor.study.cluster import parse_scheduler

    try:
        t = parse_scheduler(text)
    except BevelRotorError as e:
        assert str(e).startswith("--scheduler") and "\n" not in str(e)
        return
    import ipaddress

    from distributed.comm import parse_address, parse_host_port

    scheme, loc = parse_address(t.address)
    host, _ = parse_host_port(loc, default_port=8786)
    assert scheme == "tcp" and ipaddress.ip_address(host).is_loopback


KEYS = [
    "rotors.0.segments.0.E",
    "rotors.0.segments.1.outer_diameter",
    "supports.1.viscosity",
    "supports.1.clearance_ratio",
    "supports.3.pads",
    "meshes.0.spiral_angle_deg",
    "gravity",
    "rotors.0.segments.1.elements",
    "supports.1.diameter",
    "meshes.0.stiffness",
]
bad_value = st.sampled_from(
    ["nan", "inf", "-inf", "-1", "1e400", "-1e-300", '"text"', "[1, 2]", "{a = 1}", "true", "0x", "1e999999"]
)


@SETTINGS
@given(key=st.sampled_from(KEYS), value=bad_value)
def test_hostile_scenario_values_name_the_key(tmp_path, key, value):
    """A hostile --set on a numeric key: one line naming the key's path (rotors[0].segments[0].E)
    -- or, for a value the key legitimately takes, a result (then nothing to check here)."""
    import re

    shown = re.sub(r"\.(\d+)", r"[\1]", key)
    rc, out, err = run(["info", OIL, "--set", f"{key}={value}", "--json"])
    if rc == 0:
        return
    lines = [ln for ln in err.splitlines() if ln.startswith("bevelrotor: error:")]
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, err[-2000:]
    assert shown in lines[0] or key in lines[0], f"{key}={value}: {lines[0]}"

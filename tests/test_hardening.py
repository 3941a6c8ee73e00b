"""Issue 20: the new commands and the large-model paths under hostile input. Every case is a
one-line error (exit 2) naming the option or key and its allowed range, checked before any
work (these run in seconds because the check comes first), or a sane result; the CLI's
catch-all maps only known numerical failures and lets programming errors through."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest

from bevelrotor import BevelRotorError
from bevelrotor.cli import main

OIL = "scenarios/paper_oilfilm.toml"
ROSS = "scenarios/ross_two_shaft.toml"
STUDY = "scenarios/study_spiral_angle.toml"


def cli(capsys, *args):
    rc = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return rc, out, err


def one_line_error(rc, err, *needles):
    lines = [ln for ln in err.strip().splitlines() if ln.startswith("bevelrotor: error:")]
    assert rc == 2, err
    assert len(lines) == 1 and "Traceback" not in err, err
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


# ---------------------------------------------------------------------- catch-all
@pytest.mark.parametrize(
    "exc, mapped",
    [
        (np.linalg.LinAlgError("singular"), True),
        (FloatingPointError("overflow"), True),
        (ZeroDivisionError("float division by zero"), False),
        (IndexError("tuple index out of range"), False),
        (ValueError("bug"), False),
    ],
)
def test_catch_all_maps_only_known_numerical_failures(monkeypatch, capsys, exc, mapped):
    """A numerical failure is the 'numerically degenerate' line; any other exception is a bug
    and propagates (a test then fails on it, as it must)."""
    from bevelrotor.cli import parser as cli_mod

    def boom(args):
        raise exc

    real = cli_mod.build_parser

    def parser():
        p = real()
        p.parse_args = lambda argv: type("A", (), {"func": staticmethod(boom), "scenario": OIL})()
        return p

    monkeypatch.setattr(cli_mod, "build_parser", parser)
    if mapped:
        rc, _, err = cli(capsys, "info", OIL)
        one_line_error(rc, err, OIL, "numerically degenerate", type(exc).__name__)
    else:
        with pytest.raises(type(exc)):
            main(["info", OIL])


def test_memory_error_is_not_called_degenerate(monkeypatch, capsys):
    from bevelrotor.cli import parser as cli_mod

    def boom(args):
        raise MemoryError()

    real = cli_mod.build_parser

    def parser():
        p = real()
        p.parse_args = lambda argv: type("A", (), {"func": staticmethod(boom), "scenario": OIL, "command": "modes"})()
        return p

    monkeypatch.setattr(cli_mod, "build_parser", parser)
    rc, _, err = cli(capsys, "info", OIL)
    line = one_line_error(rc, err, "out of memory", "modes", "elements")
    assert "degenerate" not in line


# ---------------------------------------------------------------------- model size
@pytest.mark.parametrize(
    "args, needles",
    [
        (["modes", "--speed", "1000"], ["modes", "reduced DOF", "6000", "BEVELROTOR_FORCE_SIZE=1"]),
        (["runup", "--from", "500", "--to", "3000", "--duration", "1"], ["runup", "reduced DOF", "400"]),
        (
            ["export", "--speed", "3000", "--fmu", "never.fmu"],
            ["export", "states", "estimated", "elements", "FORCE_SIZE=1"],
        ),
    ],
)
def test_oversized_models_refused_before_work(capsys, tmp_path, args, needles):
    t0 = time.perf_counter()
    args = [a if a != "never.fmu" else tmp_path / a for a in args]
    rc, _, err = cli(capsys, args[0], OIL, "--set", "rotors.0.segments.1.elements=1200", *args[1:])
    one_line_error(rc, err, *needles)
    assert time.perf_counter() - t0 < 60  # the assembly only: no analysis ran
    assert not (tmp_path / "never.fmu").exists()


# ---------------------------------------------------------------------- ucs
@pytest.mark.parametrize("stiffness", ["1:2:3", "1e20:1e30:5", "1e-3:1e12:4"])
def test_ucs_stiffness_outside_the_resolvable_range(capsys, stiffness):
    rc, _, err = cli(capsys, "ucs", OIL, "--stiffness", stiffness, "--quiet")
    one_line_error(rc, err, "--stiffness", "N/m", "[")


def test_ucs_more_curves_than_roots_prints_a_full_table(capsys):
    rc, out, err = cli(capsys, "ucs", OIL, "--count", "33", "--stiffness", "1e6:1e9:3", "--quiet")
    assert rc == 0, err
    assert "rigid" in out and "Traceback" not in err


def test_ucs_single_bearing_is_one_line(capsys):
    sup = (
        'supports=[{node=1,kind="rigid",directions=["x","y","z"]},{node=3,kind="linear",kxx=1e8,kyy=1e8},'
        '{node=6,kind="rigid",directions=["x","y"]},{node=8,kind="rigid",directions=["x","y"]}]'
    )
    rc, out, err = cli(capsys, "ucs", OIL, "--set", sup, "--stiffness", "1e6:1e9:3", "--quiet")
    assert rc in (0, 2) and "Traceback" not in err
    if rc == 2:
        one_line_error(rc, err, "stiffness")


# ---------------------------------------------------------------------- runup
def test_runup_shorter_than_one_cycle_is_refused(capsys):
    rc, out, err = cli(capsys, "runup", OIL, "--from", "100", "--to", "1600", "--duration", "0.05", "--quiet")
    one_line_error(rc, err, "--duration", "excitation cycles", "0.0706")
    assert out == ""


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this OS")
def test_profile_fifo_is_refused_not_read(capsys, tmp_path):
    fifo = tmp_path / "p.csv"
    os.mkfifo(fifo)
    t0 = time.perf_counter()
    rc, _, err = cli(capsys, "runup", OIL, "--profile", fifo, "--quiet")
    one_line_error(rc, err, "--profile", "not a regular file")
    assert time.perf_counter() - t0 < 20


@pytest.mark.parametrize("path", ["/dev/urandom", "/dev/zero"])
def test_profile_device_is_refused(capsys, path):
    if not os.path.exists(path):
        pytest.skip(f"no {path}")
    rc, _, err = cli(capsys, "runup", OIL, "--profile", path, "--quiet")
    one_line_error(rc, err, "--profile", "not a regular file")


def test_profile_long_line_and_size(capsys, tmp_path):
    p = tmp_path / "long.csv"
    p.write_text("time_s,speed_rpm\n0," + "1" * 140000 + "\n")
    rc, _, err = cli(capsys, "runup", OIL, "--profile", p, "--quiet")
    one_line_error(rc, err, "--profile", "field")
    big = tmp_path / "big.csv"
    with open(big, "wb") as fh:
        fh.truncate(11_000_000)
    rc, _, err = cli(capsys, "runup", OIL, "--profile", big, "--quiet")
    one_line_error(rc, err, "--profile", "bytes")


# ---------------------------------------------------------------------- names in exported files
@pytest.mark.parametrize("ch", ["\\u0000", "\\u0001", "\\u001b", "\\uffff", "\\ufffe", "\\u000b"])
def test_names_that_no_xml_can_hold_are_refused(capsys, tmp_path, ch):
    rc, _, err = cli(
        capsys, "export", OIL, "--speed", "3000", "--set", f'supports.2.name="a{ch}b"', "--fmu", tmp_path / "x.fmu"
    )
    one_line_error(rc, err, "supports[2].name", "U+")
    assert not (tmp_path / "x.fmu").exists()


def test_names_with_markup_and_newlines_export_valid_xml(capsys, tmp_path):
    import xml.etree.ElementTree as ET
    import zipfile

    rc, _, err = cli(
        capsys,
        "export",
        OIL,
        "--speed",
        "3000",
        "--set",
        'supports.2.name="a\\nb<&\\"x\'\\ty"',
        "--fmu",
        tmp_path / "x.fmu",
        "--ssp",
        tmp_path / "x.ssp",
        "--axial-support",
        "8:1e8",
    )
    assert rc == 0, err
    for f, member in ((tmp_path / "x.fmu", "modelDescription.xml"), (tmp_path / "x.ssp", "SystemStructure.ssd")):
        with zipfile.ZipFile(f) as z:
            ET.fromstring(z.read(member))  # well-formed


# ---------------------------------------------------------------------- studies
def _study(tmp_path, body):
    p = tmp_path / "s.toml"
    p.write_text(f'[study]\nname = "s"\nscenario = "{os.path.abspath(OIL)}"\n' + body)
    return p


def test_study_grid_product_bounded_before_it_is_built(capsys, tmp_path):
    vals = "[" + ",".join(str(1 + i * 1e-3) for i in range(1000)) + "]"
    body = "".join(f'[[study.parameters]]\nname = "p{i}"\nkeys = ["gravity"]\nvalues = {vals}\n' for i in range(4))
    body += '[[study.analyses]]\nkind = "critical"\n'
    t0 = time.perf_counter()
    rc, _, err = cli(capsys, "study", _study(tmp_path, body), "--out", tmp_path / "o", "--quiet")
    one_line_error(rc, err, "study.parameters", "1e+12", "10000")
    assert time.perf_counter() - t0 < 10


@pytest.mark.parametrize("n", [9223372036854775807, 100001])
def test_study_random_samples_bounded(capsys, tmp_path, n):
    body = (
        f'[study.random]\nsamples = {n}\n[[study.random.parameters]]\nkeys = ["gravity"]\n'
        'distribution = "uniform"\nlow = 9.0\nhigh = 10.0\n[[study.analyses]]\nkind = "critical"\n'
    )
    rc, _, err = cli(capsys, "study", _study(tmp_path, body), "--out", tmp_path / "o", "--quiet")
    one_line_error(rc, err, "study.random.samples", "[1, 100000]")


def test_study_workers_bounded_by_cores(capsys, tmp_path):
    rc, _, err = cli(capsys, "study", STUDY, "--workers", "1000", "--out", tmp_path / "o", "--quiet")
    one_line_error(rc, err, "--workers 1000", f"[1, {os.cpu_count()}]", "--force-workers")


@pytest.mark.parametrize(
    "address, needle",
    [
        ("tcp://127.0.0.1:8786#@10.0.0.1:8786", "--scheduler"),
        ("tcp://10.0.0.1:8786", "loopback"),
        ("tcp://user@10.0.0.1:8786", "host"),
        ("tcp://127.0.0.1:8786@10.0.0.1", "--scheduler"),
        ("tcp://0.0.0.0:8786", "loopback"),
        ("tls://10.0.0.1:8786", "--tls-ca-file"),
        ("inproc://127.0.0.1/1", "scheme"),
        ("ws://127.0.0.1:8786", "scheme"),
        ("tcp://127.0.0.1:70000", "--scheduler"),
    ],
)
def test_scheduler_address_checked_on_what_dask_parses(capsys, tmp_path, address, needle):
    rc, _, err = cli(capsys, "study", STUDY, "--scheduler", address, "--out", tmp_path / "o", "--quiet")
    one_line_error(rc, err, needle)


def test_checked_address_is_what_dask_reads():
    """The Client gets the address rebuilt from dask's own parse: the host checked is the host
    dask connects to, for every accepted form."""
    from distributed.comm import parse_address, parse_host_port

    from bevelrotor.study.cluster import parse_scheduler

    for text in ("tcp://127.0.0.1:8786", "127.0.0.1:8786", "localhost:8786", "tcp://[::1]:8786", "tcp://127.0.0.5"):
        t = parse_scheduler(text)
        scheme, loc = parse_address(t.address)
        host, port = parse_host_port(loc, default_port=8786)
        assert (scheme, host, port) == ("tcp", t.host, t.port)
        import ipaddress

        assert ipaddress.ip_address(host).is_loopback


def test_unanswering_scheduler_is_one_line_within_the_timeout(capsys, tmp_path):
    from bevelrotor.study.cluster import CONNECT_TIMEOUT

    t0 = time.perf_counter()
    rc, _, err = cli(capsys, "study", STUDY, "--scheduler", "tcp://127.0.0.1:9", "--out", tmp_path / "o", "--quiet")
    one_line_error(rc, err, "--scheduler", "no answer within")
    assert time.perf_counter() - t0 < CONNECT_TIMEOUT + 15


def test_tls_options_need_a_tls_scheduler(capsys, tmp_path):
    rc, _, err = cli(capsys, "study", STUDY, "--tls-ca-file", "x.pem", "--out", tmp_path / "o", "--quiet")
    one_line_error(rc, err, "--tls-ca-file", "tls://")
    with pytest.raises(BevelRotorError, match="--tls-ca-file"):
        from bevelrotor.study.cluster import parse_scheduler

        parse_scheduler("tls://127.0.0.1:8786", ca_file=tmp_path / "missing.pem", cert=__file__, key=__file__)


# ---------------------------------------------------------------------- run-ups from standstill
def test_forcing_integral_exact_at_a_rigid_body_eigenvalue():
    """Phi = int_0^h e^{A (h-s)} b e^{j w s} ds for A = [[0, 1], [0, 0]] (a free rigid body,
    the Jordan pair at zero a run-up from standstill meets): closed form
    Phi_1 = int (h - s) e^{j w s} ds, Phi_2 = int e^{j w s} ds, at w -> 0 and at w = 5/h."""
    from bevelrotor.analysis.runup_step import Propagators

    h = 1e-4
    pr = object.__new__(Propagators)
    pr.nx, pr.h, pr.n_expm = 2, h, 0
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    b = np.array([0.0, 1.0])
    from scipy import linalg

    E = linalg.expm(h * A)
    for w in (1e-9, 5.0 / h):
        phi = pr._phi(A, E, np.eye(2), w, b)
        jw = 1j * w
        p2 = (np.exp(jw * h) - 1) / jw if w > 1e-6 else h + jw * h**2 / 2
        p1 = (np.exp(jw * h) - 1 - jw * h) / jw**2 if w > 1e-6 else h**2 / 2 + jw * h**3 / 6
        assert abs(phi[1] - p2) <= 1e-12 * abs(p2)
        assert abs(phi[0] - p1) <= 1e-10 * abs(p1)


@pytest.mark.parametrize(
    "scenario, args",
    [
        (OIL, ["--from", "0", "--to", "3000", "--duration", "1", "--from-rest"]),
        (ROSS, ["--from", "500", "--to", "3000", "--duration", "1"]),
    ],
)
def test_runups_from_standstill_and_the_ross_scenario_run(capsys, scenario, args):
    """Were refused after 25-90 s of work ("one-step maps need more than 6000 nodes"): the forcing
    integral's closed form lost its digits near w = 0 and at undamped resonances."""
    import json

    rc, out, err = cli(capsys, "runup", scenario, *args, "--quiet", "--json")
    assert rc == 0, err
    data = json.loads(out)
    env = data["envelope"]
    assert len(env["speed_rpm"]) > 10
    lat = np.array([n["lateral_mm"] for n in env["nodes"]])
    assert np.all(np.isfinite(lat)) and lat.max() > 0

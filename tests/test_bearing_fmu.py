"""Issue 17 part 5: the nonlinear journal-bearing FMU (bevelrotor.export.bearing_fmu,
fmu_build/src/br_bearing.c), FMI 2.0 and 3.0, Model Exchange and Co-Simulation, driven through
fmpy.

What is checked, against what:

* the FMU's film force equals the Python closed form ``short_bearing_force`` (an independent
  implementation in numpy) to 1e-12 on a grid of positions up to e/c = 0.95 and of velocities
  (squeeze, forward and backward whirl), in all four (version, interface) combinations;
* zero input gives exactly zero perturbation force; the static total force is the bearing's
  static load (along the load frame's y') to 1e-9 and the static e/c the closed-form one;
* the Jacobian of the FMU output, by central differences through the FMU, is minus the eight
  coefficients the linear rotor uses at that speed (``supports.coefficients``) to 1e-6;
* the FMU's perturbation force is the force the Python nonlinear integration puts on the shaft
  (``JournalBearings.evaluate``, frames and static subtraction included) to 1e-9;
* the frame identities the export relies on (rotation equivariance; a reflection reverses the
  spin) hold for the closed form to 1e-12;
* e/c >= 1 is an error status with a logged message, never NaN; bad parameters fail
  ExitInitializationMode naming the parameter; the CLI refuses bad input in one line, exit 2.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Model, FMU2Slave  # noqa: E402
from fmpy.fmi3 import FMU3Model, FMU3Slave  # noqa: E402

import fmu_helpers as H  # noqa: E402
from bevelrotor import BevelRotorError  # noqa: E402
from bevelrotor.cli import main  # noqa: E402
from bevelrotor.elements.bearings.journal_nonlinear import short_bearing_force  # noqa: E402
from bevelrotor.export.bearing_fmu import build_bearing_fmu, describe_bearing  # noqa: E402
from bevelrotor.export.bearing_xml import INPUTS, OUTPUTS, PARAMETERS  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OIL = ROOT / "scenarios" / "paper_oilfilm.toml"
RPM = math.pi / 30
SPEED = 3000 * RPM
NODE = 3  # bearing 2 of the paper's oil-film system, e/c ~ 0.6 at 3000 rpm
KINDS = [(2, "ME"), (2, "CS"), (3, "ME"), (3, "CS")]


@pytest.fixture(scope="module")
def model():
    from bevelrotor.scenario import load_scenario
    from bevelrotor.system import RotorTrain

    return RotorTrain(load_scenario(OIL, []).train)


@pytest.fixture(scope="module")
def fmus(model, tmp_path_factory):
    d = tmp_path_factory.mktemp("bearing_fmu")
    return {v: build_bearing_fmu(model, NODE, d / f"b{v}.fmu", speed=SPEED, fmi_version=v) for v in (2, 3)}


class Bearing:
    """One instance of a bearing FMU through fmpy's low-level classes, initialised."""

    def __init__(self, path, version, kind, init=True):
        md = read_model_description(str(path))
        self.messages: list[str] = []
        self._seen2 = []
        self.version = version
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.start = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
        cls = {(2, "ME"): FMU2Model, (2, "CS"): FMU2Slave, (3, "ME"): FMU3Model, (3, "CS"): FMU3Slave}[version, kind]
        ident = (md.modelExchange if kind == "ME" else md.coSimulation).modelIdentifier
        token = md.guid if version == 2 else md.instantiationToken
        self.fmu = cls(guid=token, unzipDirectory=extract(str(path)), modelIdentifier=ident, instanceName="bearing")
        if version == 2:
            self.log = H.LogCapture()  # records every message (errors always reach the logger)
            self.fmu.instantiate(callbacks=self.log.callbacks)
        else:

            def cb(env, status, category, message):
                self.messages.append((message or b"").decode())

            self._cb = cb
            self.fmu.instantiate(loggingOn=True, logMessage=cb)
        if version == 2:
            self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        if init:
            self.fmu.exitInitializationMode()

    def set(self, values: dict):
        f = self.fmu.setReal if self.version == 2 else self.fmu.setFloat64
        f([self.vr[k] for k in values], [float(v) for v in values.values()])

    def get(self, names):
        f = self.fmu.getReal if self.version == 2 else self.fmu.getFloat64
        return np.array(f([self.vr[n] for n in names]))

    def outputs(self, x, y, vx, vy):
        self.set(dict(zip(INPUTS, (x, y, vx, vy))))
        return self.get(OUTPUTS)

    def msgs(self) -> list[str]:
        if self.version == 2:
            self.messages.extend(m for _, _, m in self.log.messages[len(self._seen2) :])
            self._seen2 = list(self.log.messages)
        return self.messages

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def _python(par, x, y, vx, vy):
    """The Python closed form at the FMU's parameters: (perturbation, total) force."""
    args = (par["speed"], par["radius"], par["length"], par["clearance"], par["viscosity"])
    F = np.array(short_bearing_force(par["x0"] + x, par["y0"] + y, vx, vy, *args), dtype=float)
    F0 = np.array(short_bearing_force(par["x0"], par["y0"], 0.0, 0.0, *args), dtype=float)
    return F - F0, F


def _grid(par):
    """(x, y, vx, vy) perturbations: total positions on e/c in {0, 0.1, 0.5, 0.8, 0.95} x 7
    angles, velocities 0, radial/tangential squeeze, whirl at +-Omega/2 and +Omega."""
    c, w = par["clearance"], par["speed"]
    pts = []
    for eps in (0.0, 0.1, 0.5, 0.8, 0.95):
        for k in range(7 if eps else 1):
            a = 2 * math.pi * k / 7 + 0.3
            px, py = eps * c * math.cos(a), eps * c * math.sin(a)
            for vx, vy in (
                (0, 0),
                (0.3 * c * w, 0),
                (0, -0.2 * c * w),
                (-0.5 * w * py, 0.5 * w * px),
                (0.5 * w * py, -0.5 * w * px),
                (-w * py, w * px),
            ):
                pts.append((px - par["x0"], py - par["y0"], vx, vy))
    return pts


# ---------------------------------------------------------------------------------- the XML
@pytest.mark.parametrize("version", [2, 3])
def test_model_description_is_schema_valid_and_names_the_model(fmus, version):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmus[version])) == []
    md = read_model_description(str(fmus[version]), validate=True)
    names = {v.name: v for v in md.modelVariables}
    for n in INPUTS:
        assert names[n].causality == "input"
    for n in OUTPUTS:
        assert names[n].causality == "output"
    for n in PARAMETERS:
        assert names[n].causality == "parameter" and names[n].variability == "fixed"
    assert [names[n].unit for n in ("x", "vx", "Fx", "viscosity", "speed")] == ["m", "m/s", "N", "Pa.s", "rad/s"]
    assert md.modelExchange is not None and md.coSimulation is not None
    if version == 2:  # (fmpy misreads FMI 3's providesDirectionalDerivatives)
        assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    assert md.numberOfContinuousStates == 0
    for word in ("short bearing", "Ocvirk", "pi-film", "3000 rpm", "static load", "e/c"):
        assert word in md.description


# ---------------------------------------------------------------------------------- the force
@pytest.mark.parametrize("version, kind", KINDS)
def test_film_force_equals_python_closed_form_to_1e12(fmus, version, kind):
    b = Bearing(fmus[version], version, kind)
    par = b.start
    worst = 0.0
    for x, y, vx, vy in _grid(par):
        out = b.outputs(x, y, vx, vy)
        dF, F = _python(par, x, y, vx, vy)
        scale = max(np.hypot(*F), np.hypot(*(F - dF)))
        worst = max(worst, np.max(np.abs(out[2:4] - F)) / scale, np.max(np.abs(out[0:2] - dF)) / scale)
        assert out[4] == pytest.approx(
            math.hypot(par["x0"] + x, par["y0"] + y) / par["clearance"], rel=1e-14, abs=1e-15
        )
    b.close()
    assert worst < 1e-12, worst


@pytest.mark.parametrize("version, kind", KINDS)
def test_zero_input_gives_zero_force_and_the_static_load(model, fmus, version, kind):
    b = Bearing(fmus[version], version, kind)
    out = b.outputs(0.0, 0.0, 0.0, 0.0)
    b.close()
    assert out[0] == 0.0 and out[1] == 0.0
    s = next(s for s in model.supports if s.node == NODE and s.kind == "journal")
    Q = s.load_frame()
    static = s.load * Q[:, 1]  # the film carries the load along +y' of the load frame
    np.testing.assert_allclose(out[2:4], static, rtol=0, atol=1e-9 * s.load)
    eps, _ = s.bearing.eccentricity(s.load, s.own_speed(model.rotor_speeds(SPEED)))
    assert out[4] == pytest.approx(eps, rel=1e-9)


@pytest.mark.parametrize("version, kind", [(2, "ME"), (3, "CS")])
def test_jacobian_through_the_fmu_is_the_eight_coefficients(model, fmus, version, kind):
    b = Bearing(fmus[version], version, kind)
    c, w = b.start["clearance"], abs(b.start["speed"])
    steps = np.array([1e-6 * c, 1e-6 * c, 1e-6 * c * w, 1e-6 * c * w])
    J = np.empty((2, 4))
    for j in range(4):
        d = np.zeros(4)
        d[j] = steps[j]
        J[:, j] = (b.outputs(*d)[:2] - b.outputs(*(-d))[:2]) / (2 * steps[j])
    b.close()
    s = next(s for s in model.supports if s.node == NODE and s.kind == "journal")
    K, C = s.coefficients(model.rotor_speeds(SPEED))
    np.testing.assert_allclose(-J[:, :2], K, rtol=0, atol=1e-6 * np.abs(K).max())
    np.testing.assert_allclose(-J[:, 2:], C, rtol=0, atol=1e-6 * np.abs(C).max())


@pytest.mark.parametrize("version, kind", [(2, "ME"), (3, "CS")])
def test_directional_derivatives_are_the_exact_jacobian(model, fmus, version, kind):
    """The FMU's exact directional derivatives = journal_nonlinear.force_jacobian (the Python
    analytic Jacobian) on the grid to 1e-10, and at zero input minus the eight coefficients."""
    from bevelrotor.elements.bearings.journal_nonlinear import force_jacobian

    b = Bearing(fmus[version], version, kind)
    par = b.start
    k = par["viscosity"] * par["radius"] * par["length"] ** 3 / par["clearance"] ** 2
    unknowns = [b.vr[n] for n in OUTPUTS]
    knowns = [b.vr[n] for n in INPUTS]

    def jacobian():
        cols = []
        for j in range(4):
            seed = [1.0 if i == j else 0.0 for i in range(4)]
            if version == 2:
                cols.append(b.fmu.getDirectionalDerivative(unknowns, knowns, seed))
            else:
                cols.append(b.fmu.getDirectionalDerivative(unknowns, knowns, seed, len(unknowns)))
        return np.array(cols).T  # (5 outputs, 4 inputs)

    for u in _grid(par)[::3]:
        b.set(dict(zip(INPUTS, u)))
        J = jacobian()
        px, py = par["x0"] + u[0], par["y0"] + u[1]
        _, _, jq, jv = force_jacobian(px, py, u[2], u[3], par["speed"], k, par["clearance"])
        ref = np.hstack([np.array(jq), np.array(jv)])
        scale = np.abs(ref[:, :2]).max(), np.abs(ref[:, 2:]).max()
        for rows in (J[0:2], J[2:4]):  # perturbation and total force: the same derivatives
            np.testing.assert_allclose(rows[:, :2], ref[:, :2], rtol=0, atol=1e-10 * scale[0])
            np.testing.assert_allclose(rows[:, 2:], ref[:, 2:], rtol=0, atol=1e-10 * scale[1])
        e = math.hypot(px, py)
        if e > 0:
            np.testing.assert_allclose(
                J[4], [px / e / par["clearance"], py / e / par["clearance"], 0, 0], rtol=1e-14, atol=1e-3
            )
    b.set(dict(zip(INPUTS, (0.0, 0.0, 0.0, 0.0))))
    J = jacobian()
    b.close()
    s = next(s for s in model.supports if s.node == NODE and s.kind == "journal")
    K, C = s.coefficients(model.rotor_speeds(SPEED))
    np.testing.assert_allclose(-J[:2, :2], K, rtol=0, atol=1e-9 * np.abs(K).max())
    np.testing.assert_allclose(-J[:2, 2:], C, rtol=0, atol=1e-9 * np.abs(C).max())


def test_fmu_force_is_the_python_integrations_bearing_force(model, fmus):
    """The force the Newmark integration (analysis.nonlinear_bearings) applies at the node's
    x, y DOFs for journal displacement z and velocity v: the FMU's Fx, Fy for the same inputs."""
    from bevelrotor.analysis.nonlinear_bearings import JournalBearings

    s = next(s for s in model.supports if s.node == NODE and s.kind == "journal")
    jb = JournalBearings(model, [s])
    jb.set_speed(SPEED)
    b = Bearing(fmus[2], 2, "CS")
    c, w = b.start["clearance"], b.start["speed"]
    rng = np.random.default_rng(17)
    for _ in range(20):
        z = rng.uniform(-0.3, 0.3, 2) * c
        v = rng.uniform(-0.3, 0.3, 2) * c * w
        F, _, _ = jb.evaluate(z, v, 0.0)
        np.testing.assert_allclose(b.outputs(*z, *v)[:2], F, rtol=0, atol=1e-9 * s.load)
    b.close()


@pytest.mark.parametrize("reflect", [False, True])
def test_film_in_any_frame_is_the_same_film_reflection_reverses_spin(reflect):
    """Q F(Q^T p, Q^T v, W) = F(p, v, det(Q) W): why x0, y0 = Q p0' and speed = det(Q) W."""
    rng = np.random.default_rng(3)
    R, L, c, mu, W = 0.05, 0.05, 1e-4, 0.02, 300.0
    for _ in range(25):
        a = rng.uniform(0, 2 * math.pi)
        Q = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        if reflect:
            Q = Q @ np.diag([-1.0, 1.0])
        p = rng.uniform(-0.6, 0.6, 2) * c
        v = rng.uniform(-1, 1, 2) * c * W
        pl, vl = Q.T @ p, Q.T @ v
        Fl = np.array(short_bearing_force(pl[0], pl[1], vl[0], vl[1], W, R, L, c, mu), dtype=float)
        Fg = np.array(short_bearing_force(p[0], p[1], v[0], v[1], np.linalg.det(Q) * W, R, L, c, mu), dtype=float)
        np.testing.assert_allclose(Q @ Fl, Fg, rtol=0, atol=1e-12 * np.hypot(*Fg))


def _mirror_scenario(tmp_path) -> Path:
    """ROSS's two-shaft pair (rotor 2 spins about its -z) with bearing 3 (node 6, rotor 2) a plain
    journal: the load frame is mirrored there, the FMU's speed must come out negative."""
    text = (ROOT / "scenarios" / "ross_two_shaft.toml").read_text()
    old = 'node = 6\nkind = "linear"\nkxx = 10.1e6\nkyy = 41.6e6\ncxx = 3e3\ncyy = 3e3'
    assert old in text
    new = 'node = 6\nkind = "journal"\ndiameter = 0.1\nlength = 0.05\nclearance_ratio = 0.002\nviscosity = 0.0221'
    p = tmp_path / "mirror.toml"
    p.write_text(text.replace(old, new))
    return p


@pytest.mark.parametrize("case", ["tooth_forces_rotate_the_load", "counter_rotating_rotor_mirrors_it"])
def test_frames_the_rotor_uses_when_the_load_frame_is_not_the_identity(tmp_path, case):
    """Static force along the load direction, Jacobian = the rotated/mirrored eight coefficients,
    and the force = the Python integration's, in a frame turned by the tooth forces of 3000 N m
    (Q a 12 degree rotation) and on a rotor spinning about -z (Q a reflection)."""
    from bevelrotor.analysis.nonlinear_bearings import JournalBearings
    from bevelrotor.export import operating_point
    from bevelrotor.scenario import load_scenario
    from bevelrotor.system import RotorTrain

    if case.startswith("tooth"):
        sc = operating_point.apply(load_scenario(OIL, []), speed=SPEED, torque=3000.0, power=None, axial_support=None)
        node, speed, det = 1, SPEED, 1.0
    else:
        sc = load_scenario(_mirror_scenario(tmp_path), [])
        node, speed, det = 6, 100.0, -1.0
    m = RotorTrain(sc.train)
    s = next(s for s in m.supports if s.node == node and s.kind == "journal")
    Q = s.load_frame() @ np.diag([det, 1.0])
    assert np.linalg.det(Q) == pytest.approx(det) and not np.allclose(Q, np.eye(2))
    b = Bearing(build_bearing_fmu(m, node, tmp_path / "b.fmu", speed=speed), 2, "CS")
    assert math.copysign(1.0, b.start["speed"]) == det
    np.testing.assert_allclose(b.outputs(0, 0, 0, 0)[2:4], s.load * Q[:, 1], rtol=0, atol=1e-9 * s.load)
    c, w = b.start["clearance"], abs(b.start["speed"])
    steps = np.array([1e-6 * c, 1e-6 * c, 1e-6 * c * w, 1e-6 * c * w])
    J = np.array(
        [
            (b.outputs(*(np.eye(4)[j] * steps[j]))[:2] - b.outputs(*(-np.eye(4)[j] * steps[j]))[:2]) / (2 * steps[j])
            for j in range(4)
        ]
    ).T
    K, C = s.coefficients(m.rotor_speeds(speed))
    np.testing.assert_allclose(-J[:, :2], K, rtol=0, atol=1e-6 * np.abs(K).max())
    np.testing.assert_allclose(-J[:, 2:], C, rtol=0, atol=1e-6 * np.abs(C).max())
    jb = JournalBearings(m, [s])
    jb.set_speed(speed)
    rng = np.random.default_rng(5)
    for _ in range(10):
        z, v = rng.uniform(-0.3, 0.3, 2) * c, rng.uniform(-0.3, 0.3, 2) * c * w
        np.testing.assert_allclose(b.outputs(*z, *v)[:2], jb.evaluate(z, v, 0.0)[0], rtol=0, atol=1e-9 * s.load)
    b.close()


# ---------------------------------------------------------------------------------- Co-Simulation
@pytest.mark.parametrize("version", [2, 3])
def test_cs_step_only_advances_time_outputs_follow_the_inputs(fmus, version):
    b = Bearing(fmus[version], version, "CS")
    c = b.start["clearance"]
    x = (0.1 * c, -0.05 * c, 0.0, 0.0)
    before = b.outputs(*x)
    t = 0.0
    for h in (1e-4, 2.5e-4, 1e-3):
        b.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        np.testing.assert_array_equal(b.get(OUTPUTS), before)
    b.close()


@pytest.mark.parametrize("version", [2, 3])
def test_simulate_fmu_with_an_orbit_input(fmus, version):
    """A master runs it: fmpy's simulate_fmu (CS) with a whirl orbit as input, force = Python's."""
    from fmpy import simulate_fmu

    md = read_model_description(str(fmus[version]))
    par = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    c, w = par["clearance"], par["speed"]
    t = np.linspace(0, 0.02, 41)
    r, om = 0.2 * c, 0.45 * w
    sig = np.zeros(len(t), dtype=[("time", float), ("x", float), ("y", float), ("vx", float), ("vy", float)])
    sig["time"] = t
    sig["x"], sig["y"] = r * np.cos(om * t), r * np.sin(om * t)
    sig["vx"], sig["vy"] = -r * om * np.sin(om * t), r * om * np.cos(om * t)
    res = simulate_fmu(
        str(fmus[version]),
        fmi_type="CoSimulation",
        stop_time=0.02,
        output_interval=5e-4,
        input=sig,
        output=list(OUTPUTS),
    )
    # fmpy's CS loop sets the inputs at t_k, steps to t_k+1 and records there: with direct
    # feedthrough the output recorded at t_k+1 is the force of the input at t_k (a sample point)
    assert len(res) == len(t)
    np.testing.assert_allclose(res["time"], t, rtol=0, atol=1e-12)
    for k in range(1, len(t)):
        dF, _ = _python(par, sig["x"][k - 1], sig["y"][k - 1], sig["vx"][k - 1], sig["vy"][k - 1])
        np.testing.assert_allclose([res["Fx"][k], res["Fy"][k]], dF, rtol=0, atol=1e-12 * 5e3)
    assert np.ptp(res["Fx"]) > 100  # the orbit really loads the film


def test_libcosim_steps_it_and_stops_at_the_clearance(fmus):
    """libcosim (the SSP's master) loads the FMI 2 CS binary: outputs = Python's force of the
    inputs set before the step; an input beyond the clearance makes the step fail."""
    pytest.importorskip("libcosimpy")
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    md = read_model_description(str(fmus[2]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    par = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    c = par["clearance"]
    ex = CosimExecution.from_step_size(step_size=100_000)
    idx = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(fmus[2]), instance_name="bearing"))
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    man = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=man)
    for k in range(4):
        u = (0.1 * c, -0.1 * c * k, 0.01 * c * 300, 0.0)
        man.slave_real_values(idx, [vr[n] for n in INPUTS], list(u))
        assert ex.step()
        out = obs.last_real_values(slave_index=idx, variable_references=[vr["Fx"], vr["Fy"]])
        np.testing.assert_allclose(out, _python(par, *u)[0], rtol=0, atol=1e-12 * 2e4)
    man.slave_real_values(idx, [vr["y"]], [-2 * c])
    assert not ex.step()


# ---------------------------------------------------------------------------------- errors
@pytest.mark.parametrize("version, kind", KINDS)
@pytest.mark.parametrize("ecc", [1.0, 1.5])
def test_journal_at_or_outside_clearance_is_an_error_status_not_nan(fmus, version, kind, ecc):
    from fmpy.fmi1 import FMICallException

    b = Bearing(fmus[version], version, kind)
    c = b.start["clearance"]
    b.set({"x": ecc * c - b.start["x0"], "y": -b.start["y0"]})
    with pytest.raises(FMICallException) as ex:
        b.get(OUTPUTS)
    assert "error" in str(ex.value).lower()
    assert any("outside its clearance" in m and "e/c" in m for m in b.msgs()), b.msgs()
    if kind == "CS":  # a step taken with such inputs fails too (a master may read outputs later)
        with pytest.raises(FMICallException):
            b.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("key, value", [("clearance", 0.0), ("viscosity", -1.0), ("x0", 1.0)])
def test_bad_parameters_fail_exit_initialization_naming_them(fmus, version, key, value):
    from fmpy.fmi1 import FMICallException

    b = Bearing(fmus[version], version, "CS", init=False)
    b.set({key: value})
    with pytest.raises(FMICallException):
        b.fmu.exitInitializationMode()
    assert any(("clearance" if key == "x0" else f"parameter {key}") in m for m in b.msgs()), b.msgs()


@pytest.mark.parametrize("version", [2, 3])
def test_parameters_are_fixed_after_initialization(fmus, version):
    from fmpy.fmi1 import FMICallException

    b = Bearing(fmus[version], version, "ME")
    with pytest.raises(FMICallException):
        b.set({"speed": 1.0})
    assert any("fixed parameter 'speed'" in m for m in b.msgs()), b.msgs()


def test_describe_refuses_a_node_without_a_journal(model):
    with pytest.raises(BevelRotorError, match=r"node 6 has no plain journal bearing .*tilting_pad.*nodes: 1, 3"):
        describe_bearing(model, 6, SPEED)
    with pytest.raises(BevelRotorError, match="speed > 0"):
        describe_bearing(model, 1, 0.0)


# ---------------------------------------------------------------------------------- the CLI
def _cli(capsys, *args):
    rc = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_writes_the_bearing_fmu(tmp_path, capsys, model):
    out = tmp_path / "b.fmu"
    rc, text, err = _cli(capsys, "export", OIL, "--speed", 3000, "--bearing-fmu", 1, "--fmu", out, "--fmi-version", 3)
    assert rc in (0, None), err
    assert "short bearing, pi-film" in text and "node 1" in text
    md = read_model_description(str(out), validate=True)
    par = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    ref = describe_bearing(model, 1, SPEED).parameters
    assert par == ref


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--bearing-fmu", 6, "--fmu", "X"], "node 6 has no plain journal bearing"),
        (["--bearing-fmu", "nope", "--fmu", "X"], "journal bearings at nodes: 1, 3"),
        (["--bearing-fmu", 1], "--fmu OUT.fmu"),
        (["--bearing-fmu", 1, "--fmu", "X", "--ssp", "Y.ssp"], "--ssp does not apply"),
        (["--bearing-fmu", 1, "--fmu", "EXISTS"], "--force"),
    ],
)
def test_cli_bad_input_one_line_exit_2(tmp_path, capsys, extra, needle):
    (tmp_path / "EXISTS").write_text("")
    args = [str(tmp_path / a) if a in ("X", "EXISTS", "Y.ssp") else a for a in extra]
    rc, _, err = _cli(capsys, "export", OIL, "--speed", 3000, *args)
    lines = [ln for ln in err.strip().splitlines() if ln.startswith("bevelrotor: error:")]
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, err
    assert needle in lines[0], lines[0]
    assert not (tmp_path / "X").exists()


# ---------------------------------------------------------------------------------- sanitizers
@pytest.mark.parametrize("version", [2, 3])
def test_sanitizer_driver_against_the_quadrature_of_the_pressure(model, tmp_path, version):
    """fmu_build/tests/driver_bearing.c under ASan+UBSan: the force against a numerical
    quadrature of the pi-film pressure (no closed form) to 1e-8, misuse -> error + log, no leak."""
    import os
    import re
    import subprocess

    from bevelrotor.export.bearing_fmu import build_bearing_driver

    ok, reason = H.have_sanitizers(os.environ.get("CC", "gcc"))
    if not ok:
        pytest.skip(reason)
    kd = tmp_path / "build"
    build_bearing_fmu(model, 1, tmp_path / "b.fmu", speed=SPEED, fmi_version=version, sanitize=True, keep_dir=kd)
    driver = build_bearing_driver(kd, sanitize=True)
    (lib,) = (kd / "binaries").rglob(f"*{fmpy.sharedLibraryExtension}")
    env = dict(os.environ)
    env["ASAN_OPTIONS"] = "detect_leaks=1:abort_on_error=0:halt_on_error=1"
    env["UBSAN_OPTIONS"] = "halt_on_error=1:print_stacktrace=1"
    env.pop("LD_PRELOAD", None)
    proc = subprocess.run([str(driver), str(lib)], capture_output=True, text=True, env=env, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert re.search(r"\d+ checks, 0 failures", out), out
    assert "ERROR: AddressSanitizer" not in out and "runtime error" not in out, out

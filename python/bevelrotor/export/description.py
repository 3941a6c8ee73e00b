"""The one description of an exported linear model.

Everything that leaves the project as a model (python-control ``ss``, the Modelica source, the
FMU's ``modelDescription.xml`` and its C model data) is generated from a single
:class:`LinearModel`. Nothing is kept in sync by hand: the dimensions, names, units and value
references all come from here.

State-space convention::

    dx/dt = A x + B u
        y = C x + D u

Value references (FMI 2.0 and 3.0) are assigned deterministically by
:meth:`LinearModel.value_references`: inputs first, then outputs, then states, then state
derivatives, then the read-only constants, then the built-in source's parameters, each block in
order.

Beyond A, B, C, D a model carries what a co-simulation user needs to run it without reading the
code (every generator writes all of it):

* ``constants``: read-only informational parameters (``speed_rpm`` of the operating point, ...);
* ``source``: an optional built-in sine source, eq. (18), adding ``source_amplitude *
  sin(source_omega * t)`` to one input; both are tunable parameters. With the fixed Boolean
  parameter ``source_on_orbit`` (default true) the state at the end of initialisation is the
  start state plus the source's periodic orbit Re(X e^{j w t0}), (j w I - A) X = B_j (-j a), so
  the run starts in steady state (no transient, no rigid-body drift);
* ``nominals``: one positive scale per state [state unit], for solvers' absolute tolerances;
* ``default_experiment``: start/stop time, communication step and relative tolerance;
* ``flanges``: torque ports grouped as (torque input, angle output, speed output), which the
  Modelica export turns into rotational flanges.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from bevelrotor import BevelRotorError

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

# Modelica keywords that may not be used as variable names.
_MODELICA_KEYWORDS = frozenset(
    """algorithm and annotation block break class connect connector constant constrainedby der
    discrete each else elseif elsewhen encapsulated end enumeration equation expandable extends
    external false final flow for function if import impure in initial inner input loop model not
    operator or outer output package parameter partial protected public pure record redeclare
    replaceable return stream then true type when while within""".split()
)


@dataclass(frozen=True)
class Port:
    """A named scalar input or output of the exported model.

    Parameters
    ----------
    name : str
        Identifier, valid in C, Modelica and FMI (``[A-Za-z_][A-Za-z0-9_]*``).
    unit : str
        SI unit string as used by Modelica's ``unit`` attribute, e.g. ``"m"``, ``"rad"``,
        ``"N.m"``, ``"rad/s"``, ``"N"``.
    description : str
        Human-readable one-line description.
    """

    name: str
    unit: str
    description: str = ""


@dataclass(frozen=True)
class Constant:
    """A read-only (calculated) parameter that documents the model, e.g. its speed.

    Parameters
    ----------
    name : str
        Identifier (same rules as :class:`Port`).
    value : float
        Value [unit].
    unit : str
        SI unit string, or ``"1"``/``""`` for a number; r.p.m. values are labelled ``rpm``
        in the name and carry ``unit = "rpm"`` (a non-SI display unit, factor pi/30 to rad/s).
    description : str
    """

    name: str
    value: float
    unit: str
    description: str = ""


@dataclass(frozen=True)
class SineSource:
    """Built-in excitation u_eff[input] = u[input] + amplitude * sin(omega * t).

    Parameters
    ----------
    input : str
        Name of the input the source adds to.
    amplitude : float
        Default of the tunable parameter ``source_amplitude`` [unit of that input].
    omega : float
        Default of the tunable parameter ``source_omega`` [rad/s].
    on_orbit : bool
        Default of the fixed Boolean parameter ``source_on_orbit``.
    """

    input: str
    amplitude: float
    omega: float
    on_orbit: bool = True

    #: names of the parameters the source adds to the model (fixed, also in value_references)
    PARAMETERS = ("source_amplitude", "source_omega", "source_on_orbit")


@dataclass(frozen=True)
class DefaultExperiment:
    """FMI DefaultExperiment: start/stop time [s], communication/output step [s], rel. tolerance."""

    start: float
    stop: float
    step: float
    tolerance: float


@dataclass(frozen=True)
class Flange:
    """A torque port seen as a rotational flange: torque in, angle and angular speed out.

    Sign convention (Modelica.Mechanics.Rotational): ``tau`` is the torque acting on the rotor
    at this flange about the rotor's +z, ``phi`` the rotor's angle there (perturbation about
    steady rotation).
    """

    name: str
    torque_input: str
    angle_output: str
    speed_output: str
    description: str = ""


@dataclass
class LinearModel:
    """A continuous-time LTI model with named, unit-carrying ports.

    Parameters
    ----------
    name : str
        Model identifier (FMU ``modelIdentifier`` and Modelica class name).
    A, B, C, D : ndarray
        State-space matrices, shapes (n, n), (n, m), (p, n), (p, m).
    inputs, outputs : sequence of Port
        m inputs and p outputs, in matrix order.
    x0 : ndarray, optional
        Initial state [SI], default zeros.
    state_names : sequence of str, optional
        Names of the states (default ``x1..xn``), used for documentation and FMI state variables.
    description : str
        One-line description written into every generated artefact.
    meta : dict
        Free-form provenance (scenario, speed [rad/s], ...) recorded as annotations/comments.
    constants : sequence of Constant
        Read-only informational parameters (e.g. ``speed_rpm``).
    source : SineSource, optional
        Built-in sine source on one input.
    nominals : ndarray, optional
        Positive state scales (default ones).
    default_experiment : DefaultExperiment, optional
    flanges : sequence of Flange
        Torque ports as flanges (Modelica export).
    parameters : sequence of Constant
        Fixed Real parameters (settable before initialisation; ``value`` is the start value),
        e.g. the unbalances of a speed-scheduled model.
    input_start : ndarray, optional
        Start values of the inputs (default zeros).
    schedule : object, optional
        A speed-scheduled model's tables (:class:`bevelrotor.export.scheduled.Schedule`); then
        A, B are those at the lowest grid speed and the FMU evaluates A(omega) (FMU export only).
    mesh : object, optional
        A periodic gear mesh (:class:`bevelrotor.export.mesh_fmu.MeshTable`): A holds its mean
        stiffness, the FMU adds the time-varying force (FMU export only).
    """

    name: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    inputs: tuple[Port, ...]
    outputs: tuple[Port, ...]
    x0: np.ndarray | None = None
    state_names: tuple[str, ...] | None = None
    description: str = ""
    meta: dict = field(default_factory=dict)
    constants: tuple[Constant, ...] = ()
    source: SineSource | None = None
    nominals: np.ndarray | None = None
    default_experiment: DefaultExperiment | None = None
    flanges: tuple[Flange, ...] = ()
    parameters: tuple[Constant, ...] = ()
    input_start: np.ndarray | None = None
    schedule: object | None = None
    mesh: object | None = None

    def __post_init__(self):
        self.A = np.array(self.A, dtype=float, ndmin=2)
        self.B = np.array(self.B, dtype=float, ndmin=2)
        self.C = np.array(self.C, dtype=float, ndmin=2)
        self.D = np.array(self.D, dtype=float, ndmin=2)
        self.inputs = tuple(self.inputs)
        self.outputs = tuple(self.outputs)
        n = self.A.shape[0]
        if self.x0 is None:
            self.x0 = np.zeros(n)
        self.x0 = np.asarray(self.x0, dtype=float).reshape(-1)
        if self.state_names is None:
            self.state_names = tuple(f"x{i + 1}" for i in range(n))
        self.state_names = tuple(self.state_names)
        if self.nominals is None:
            self.nominals = np.ones(n)
        self.nominals = np.asarray(self.nominals, dtype=float).reshape(-1)
        self.constants = tuple(self.constants)
        self.flanges = tuple(self.flanges)
        self.parameters = tuple(self.parameters)
        self.input_start = (
            np.zeros(len(self.inputs))
            if self.input_start is None
            else np.asarray(self.input_start, dtype=float).reshape(-1)
        )
        self.validate()

    @property
    def nx(self) -> int:
        return self.A.shape[0]

    @property
    def nu(self) -> int:
        return self.B.shape[1]

    @property
    def ny(self) -> int:
        return self.C.shape[0]

    def validate(self) -> None:
        """Raise :class:`BevelRotorError` naming the first inconsistency found."""
        if not _IDENT.match(self.name) or self.name in _MODELICA_KEYWORDS:
            raise BevelRotorError(f"model name {self.name!r}: not a valid identifier")
        n = self.A.shape[0]
        m = len(self.inputs)
        p = len(self.outputs)
        for label, mat, shape in (
            ("A", self.A, (n, n)),
            ("B", self.B, (n, m)),
            ("C", self.C, (p, n)),
            ("D", self.D, (p, m)),
        ):
            if mat.shape != shape:
                raise BevelRotorError(f"matrix {label}: shape {mat.shape}, expected {shape}")
            if not np.all(np.isfinite(mat)):
                raise BevelRotorError(f"matrix {label}: contains NaN or infinite entries")
        if self.x0.shape != (n,) or not np.all(np.isfinite(self.x0)):
            raise BevelRotorError(f"x0: expected {n} finite values")
        if len(self.state_names) != n:
            raise BevelRotorError(f"state_names: {len(self.state_names)} names for {n} states")
        seen = set()
        for port in (*self.inputs, *self.outputs):
            if not _IDENT.match(port.name) or port.name in _MODELICA_KEYWORDS:
                raise BevelRotorError(f"port name {port.name!r}: not a valid identifier")
            if port.name in seen:
                raise BevelRotorError(f"port name {port.name!r}: used twice")
            seen.add(port.name)
        if self.nominals.shape != (n,) or not np.all(np.isfinite(self.nominals)) or np.any(self.nominals <= 0):
            raise BevelRotorError(f"nominals: expected {n} finite values > 0")
        for c in self.constants:
            if not _IDENT.match(c.name) or c.name in _MODELICA_KEYWORDS:
                raise BevelRotorError(f"constant name {c.name!r}: not a valid identifier")
            if c.name in seen:
                raise BevelRotorError(f"constant name {c.name!r}: used twice")
            if not np.isfinite(c.value):
                raise BevelRotorError(f"constant {c.name!r}: value {c.value!r} is not finite")
            seen.add(c.name)
        for c in self.parameters:
            if not _IDENT.match(c.name) or c.name in _MODELICA_KEYWORDS or c.name in seen:
                raise BevelRotorError(f"parameter name {c.name!r}: not a valid identifier or used twice")
            if not np.isfinite(c.value):
                raise BevelRotorError(f"parameter {c.name!r}: value {c.value!r} is not finite")
            seen.add(c.name)
        if self.input_start.shape != (m,) or not np.all(np.isfinite(self.input_start)):
            raise BevelRotorError(f"input_start: expected {m} finite values")
        if self.source is not None:
            src = self.source
            if src.input not in [p.name for p in self.inputs]:
                raise BevelRotorError(f"source.input {src.input!r}: no such input")
            if not (np.isfinite(src.amplitude) and np.isfinite(src.omega) and src.omega >= 0):
                raise BevelRotorError("source: amplitude must be finite and omega finite and >= 0")
            for name in SineSource.PARAMETERS:
                if name in seen:
                    raise BevelRotorError(f"{name!r}: name taken by a port or constant")
                seen.add(name)
        de = self.default_experiment
        if de is not None:
            vals = (de.start, de.stop, de.step, de.tolerance)
            if not all(np.isfinite(v) for v in vals) or not (
                de.stop > de.start and 0 < de.step <= de.stop - de.start and 0 < de.tolerance < 1
            ):
                raise BevelRotorError(
                    f"default_experiment {de}: needs start < stop, 0 < step <= stop - start, 0 < tolerance < 1"
                )
        ins = {p.name: p for p in self.inputs}
        outs = {p.name: p for p in self.outputs}
        for fl in self.flanges:
            for what, name, pool, unit in (
                ("torque_input", fl.torque_input, ins, "N.m"),
                ("angle_output", fl.angle_output, outs, "rad"),
                ("speed_output", fl.speed_output, outs, "rad/s"),
            ):
                if name not in pool or pool[name].unit != unit:
                    raise BevelRotorError(f"flange {fl.name!r}: {what} {name!r} is not a port with unit {unit}")

    def value_references(self) -> dict[str, int]:
        """FMI value references: inputs, outputs, states, derivatives (0-based, in order)."""
        refs = {}
        k = 0
        for port in self.inputs:
            refs[port.name] = k
            k += 1
        for port in self.outputs:
            refs[port.name] = k
            k += 1
        for s in self.state_names:
            refs[s] = k
            k += 1
        for s in self.state_names:
            refs[f"der({s})"] = k
            k += 1
        for c in self.constants:
            refs[c.name] = k
            k += 1
        for c in self.parameters:
            refs[c.name] = k
            k += 1
        if self.source is not None:
            for name in SineSource.PARAMETERS:
                refs[name] = k
                k += 1
        return refs

    def input_index(self, name: str) -> int:
        for i, port in enumerate(self.inputs):
            if port.name == name:
                return i
        raise BevelRotorError(f"input {name!r}: no such input (have {[p.name for p in self.inputs]})")

    def output_index(self, name: str) -> int:
        for i, port in enumerate(self.outputs):
            if port.name == name:
                return i
        raise BevelRotorError(f"output {name!r}: no such output")


def demo_model(nx: int = 6, nu: int = 2, ny: int = 3, seed: int = 0, extras: bool = False) -> LinearModel:
    """A small stable, non-square, non-symmetric test model (a chain of damped oscillators).

    Used by the export tests so that dimension bugs cannot hide behind square defaults. With
    ``extras`` the model also carries everything beyond A, B, C, D: two constants (``speed_rpm``
    [rpm], ``mass_kg`` [kg]), a built-in source of amplitude 2 at 7 rad/s on the last input (whose
    D column is nonzero), distinct state nominals and a DefaultExperiment (0..3 s, step 0.01 s).
    """
    if nx % 2:
        raise ValueError("nx must be even")
    rng = np.random.default_rng(seed)
    k = nx // 2
    wn = np.linspace(5.0, 40.0, k)
    K = np.diag(wn**2)
    K += np.diag(-0.3 * wn[:-1] ** 2, 1) + np.diag(-0.3 * wn[:-1] ** 2, -1)
    Cd = np.diag(0.04 * wn) + 0.01 * np.eye(k)
    A = np.block([[np.zeros((k, k)), np.eye(k)], [-K, -Cd]])
    B = np.vstack([np.zeros((k, nu)), rng.normal(size=(k, nu))])
    C = rng.normal(size=(ny, nx))
    D = np.zeros((ny, nu))
    D[0, -1] = 0.5
    return LinearModel(
        name="Demo",
        A=A,
        B=B,
        C=C,
        D=D,
        inputs=tuple(Port(f"u{i + 1}", "N.m", f"test input {i + 1}") for i in range(nu)),
        outputs=tuple(Port(f"y{i + 1}", "m", f"test output {i + 1}") for i in range(ny)),
        description="non-square non-symmetric test model",
        **(_demo_extras(nx, nu) if extras else {}),
    )


def _demo_extras(nx: int, nu: int) -> dict:
    return dict(
        constants=(
            Constant("speed_rpm", 2800.0, "rpm", "operating speed of the demo"),
            Constant("mass_kg", 12.5, "kg", "a second, SI constant"),
        ),
        source=SineSource(input=f"u{nu}", amplitude=2.0, omega=7.0, on_orbit=True),
        nominals=np.geomspace(1e-3, 1.0, nx),
        default_experiment=DefaultExperiment(start=0.0, stop=3.0, step=0.01, tolerance=1e-6),
    )

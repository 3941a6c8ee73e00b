"""The one description of an exported linear model.

Everything that leaves the project as a model (python-control ``ss``, the Modelica source, the
FMU's ``modelDescription.xml`` and its C model data) is generated from a single
:class:`LinearModel`. Nothing is kept in sync by hand: the dimensions, names, units and value
references all come from here.

State-space convention::

    dx/dt = A x + B u
        y = C x + D u

Value references (FMI 2.0) are assigned deterministically by :meth:`LinearModel.value_references`:
inputs first, then outputs, then states, then state derivatives, each block in order.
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


def demo_model(nx: int = 6, nu: int = 2, ny: int = 3, seed: int = 0) -> LinearModel:
    """A small stable, non-square, non-symmetric test model (a chain of damped oscillators).

    Used by the export tests so that dimension bugs cannot hide behind square defaults.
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
    )

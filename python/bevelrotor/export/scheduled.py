"""Speed-scheduled (run-up) FMU model: rotor-1 speed as an input, unbalance from the integrated angle.

The exported component integrates the run-up equations of :mod:`bevelrotor.analysis.runup`
(reduced physical coordinates, so the state basis does not change with speed)::

    q' = v
    v' = -M^-1 (K(omega) + alpha K_st) q - M^-1 (C(omega) + omega G1) v + M^-1 T^T b u + sum_l Re(gamma_l) b_l
    phi' = omega,       gamma_l = m_l e_l e^{j phase_l} ((r_l omega)^2 - j r_l alpha) e^{j r_l phi}

State ``x = [q1..qn, v1..vn, phi]``; inputs ``omega`` [rad/s] (rotor-1 speed), ``alpha``
[rad/s2] (its rate d omega/dt, used by the unbalance's angular-acceleration term and, in
Co-Simulation, as the speed's ramp over a step), then the torque ports of the fixed-speed export;
fixed parameters ``unbalance<l>_me`` [kg.m] and ``unbalance<l>_phase`` [rad] per unbalance (node
fixed at export: the scenario's ``excitations.unbalance``).

One source of truth: K(omega), C(omega) are the speed grid of :mod:`bevelrotor.analysis.speed_grid`
(cubic Lagrange interpolation, rule and error bound stated there), K_st its angular-acceleration
stiffness (``MODEL_SCHED_DV`` = -M^-1 K_st in ``model_data.h``; Co-Simulation applies it as the
run-up's Strang kick around each table step); the Co-Simulation one-step maps are the cubic-Lagrange
tables of :class:`bevelrotor.analysis.runup_step.Propagators` (plus the torque-input columns G0,
G1 of the same augmented exponential), for the step ``h`` of the DefaultExperiment. Both are
written, bit-exact, to ``resources/sched.bin`` (little-endian float64, after an 8-byte magic and
the 48-byte GUID: the lower rows of A per grid speed, E per map node, the other columns per map node); the sizes, grid speeds, sub-cell edges and load vectors go to ``model_data.h``.

Outputs: those of the fixed-speed export whose rows do not depend on speed or on accelerations
(displacements, velocities, shaft torques, penalty-mesh forces); oil-film reactions and constraint
forces would need the speed-dependent rows and the unbalance in the residual and are left out
(refused when asked for explicitly).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.analysis import nonlinear_newmark as nm
from bevelrotor.analysis import runup as ru
from bevelrotor.analysis.runup_step import PROP_TOL, Propagators
from bevelrotor.analysis.speed_grid import build_grid
from bevelrotor.export.description import Constant, DefaultExperiment, LinearModel, Port
from bevelrotor.export.fmi_xml import num
from bevelrotor.export.sched_mesh import sched_mesh

RESOURCE = "sched.bin"
MAGIC = b"BRSCHED1"
GUID_LEN = 48
#: Co-Simulation step of the tables [s] (the run-up's default step)
STEP = ru.DEFAULT_STEP
RPM = np.pi / 30.0


class InputPropagators(Propagators):
    """:class:`Propagators` whose one-step map also carries the input columns G0, G1.

    From one exponential of the augmented matrix [[A, B, 0], [0, 0, I], [0, 0, 0]] h: the state
    map E and, for inputs u + du tau over the step, x(h) = E x + G0 u + G1 du (the exact hold of
    the fixed-speed FMU's step). Columns: [E | Re Phi_l, -Im Phi_l | G0 | G1].
    """

    def __init__(self, grid, b, nu, h, Bq, prop_tol=PROP_TOL):
        super().__init__(grid, b, nu, h, prop_tol)
        self.Bq = np.asarray(Bq, float)

    def exact(self, speed: float) -> np.ndarray:
        A = self.grid.state_matrix(speed)
        nq, m = self.nx, self.Bq.shape[1]
        Z = np.zeros((nq + 2 * m, nq + 2 * m))
        Z[:nq, :nq] = A
        Z[:nq, nq : nq + m] = self.Bq
        Z[nq : nq + m, nq + m :] = np.eye(m)
        X = linalg.expm(self.h * Z)
        self.n_expm += 1
        E = X[:nq, :nq]
        cols = [E]
        I = np.eye(nq)
        for l in range(self.b.shape[1]):
            w = self.nu[l] * speed
            Xl = linalg.solve(1j * w * I - A, self.b[:, l])
            Phi = np.exp(1j * w * self.h) * Xl - E @ Xl
            cols += [Phi.real[:, None], -Phi.imag[:, None]]
        return np.hstack(cols + [X[:nq, nq:]])

    def _blocks(self):
        rows, cols = super()._blocks()
        m, c0 = self.Bq.shape[1], self.nx + 2 * self.b.shape[1]
        return rows, cols + [slice(c0, c0 + m), slice(c0 + m, c0 + 2 * m)]

    def load_view(self):
        """A plain :class:`Propagators` view (E and load columns) for :func:`runup_step.march`."""
        p = Propagators(self.grid, self.b, self.nu, self.h, self.tol)
        p.edges, p.P = self.edges, np.ascontiguousarray(self.P[:, :, : self.nx + 2 * self.b.shape[1]])
        return p


@dataclass
class Schedule:
    """The tables of a speed-scheduled model (see the module doc)."""

    grid: object
    props: InputPropagators
    b: np.ndarray  # (nq, L) complex unit-load directions in state coordinates
    nu: np.ndarray  # (L,) carrier factors
    ratios: np.ndarray  # (L,) speed ratios of the loaded rotors
    speed_input: int
    alpha_input: int
    step: float
    refreeze: int = ru.REFREEZE
    mesh: object = None  # a periodic mesh (:class:`bevelrotor.export.sched_mesh.SchedMesh`): Newmark CS

    @property
    def nq(self) -> int:
        return 2 * self.grid.n

    def alow(self) -> np.ndarray:
        """Lower block rows of A at every grid speed (g, n, nq)."""
        n = self.grid.n
        return np.array([self.grid.state_matrix(w)[n:] for w in self.grid.speeds])

    def _blob(self) -> bytes:
        # E and the forcing columns as two contiguous tables (the C blends each one contiguously)
        nq = self.nq
        return (
            np.ascontiguousarray(self.alow(), "<f8").tobytes()
            + np.ascontiguousarray(self.props.P[:, :, :nq], "<f8").tobytes()
            + np.ascontiguousarray(self.props.P[:, :, nq:], "<f8").tobytes()
        )

    def digest(self) -> str:
        h = hashlib.sha256(self._blob())
        for a in (self.grid.speeds, self.props.edges, self.b.real, self.b.imag, self.nu, self.ratios):
            h.update(np.ascontiguousarray(a, "<f8").tobytes())
        h.update(np.ascontiguousarray(self.grid.accel_block(), "<f8").tobytes())
        h.update(repr((self.speed_input, self.alpha_input, float(self.step).hex(), self.refreeze)).encode())
        if self.mesh is not None:
            h.update(self.mesh.digest())
        return h.hexdigest()

    def write_resource(self, folder, guid: str) -> None:
        g = guid.encode().ljust(GUID_LEN, b"\0")
        (folder / RESOURCE).write_bytes(MAGIC + g + self._blob())

    def header_lines(self, model: LinearModel, guid: str) -> list[str]:
        from bevelrotor.export.fmu import _c_array

        n, L = self.grid.n, self.b.shape[1]
        refs = model.value_references()

        def arr(name, vals, what):
            return _c_array("double", name, [num(v) for v in np.asarray(vals, float).ravel()], 4, what)

        return [
            "/* speed-scheduled model (bevelrotor.export.scheduled): tables in resources/" + RESOURCE + " */",
            "#define MODEL_SCHED 1",
            f'#define MODEL_SCHED_RESOURCE "{RESOURCE}"',
            f"#define MODEL_SCHED_NQ {2 * n}",
            f"#define MODEL_SCHED_NG {len(self.grid.speeds)}",
            f"#define MODEL_SCHED_NE {len(self.props.edges)}",
            f"#define MODEL_SCHED_NL {L}",
            f"#define MODEL_SCHED_NCOL {self.props.P.shape[2]}",
            f"#define MODEL_SCHED_H {num(self.step)}",
            f"#define MODEL_SCHED_REFREEZE {int(self.refreeze)}u",
            f"#define MODEL_SCHED_IN_SPEED {self.speed_input}u",
            f"#define MODEL_SCHED_IN_ALPHA {self.alpha_input}u",
            f"#define MODEL_SCHED_VR_SPEED {refs[model.inputs[self.speed_input].name]}u",
            f"#define MODEL_SCHED_VR_ALPHA {refs[model.inputs[self.alpha_input].name]}u",
            arr("MODEL_SCHED_SPEEDS", self.grid.speeds, "grid speeds [rad/s]"),
            arr("MODEL_SCHED_EDGES", self.props.edges, "propagator sub-cell edges [rad/s]"),
            arr("MODEL_SCHED_LOAD_NU", self.nu, "carrier factor of each load"),
            arr("MODEL_SCHED_LOAD_RATIO", self.ratios, "speed ratio of each loaded rotor"),
            arr("MODEL_SCHED_DV", self.grid.accel_block(), "-M^-1 K_st (velocity rows, q columns) [1/rad]"),
            arr("MODEL_SCHED_LOAD_BR", self.b[n:].real.T, "Re b_l (velocity rows), per load"),
            arr("MODEL_SCHED_LOAD_BI", self.b[n:].imag.T, "Im b_l (velocity rows), per load"),
            arr("MODEL_PARAM_DEFAULT", [p.value for p in model.parameters], "parameter defaults"),
            "",
        ] + ([] if self.mesh is None else self.mesh.header_lines(arr) + [""])

    def derivative_dependencies(self, model: LinearModel, by_kind: dict, key: str) -> dict:
        """ModelStructure of the derivatives: der(q) = v; der(v) on q, v, phi, omega, alpha
        (nonlinearly: ``dependent``) and the torque inputs (``constant``); der(phi) = omega."""
        n = self.grid.n
        nq = 2 * n
        pattern = np.zeros((n, nq), bool)
        for A in self.alow():
            pattern |= A != 0
        loaded = np.any(self.b[n:] != 0, axis=1)
        if self.mesh is not None:  # k(order phi), e(order phi): the mesh rows depend on phi
            loaded = loaded | (self.mesh.bv != 0)
        kicked = np.any(self.grid.accel_block() != 0, axis=1)
        out = {}

        def fmt(refs):
            refs.sort()
            return {"dependencies": " ".join(str(r) for r, _ in refs), "dependenciesKind": " ".join(k for _, k in refs)}

        for i in range(n):
            out[i] = fmt([(by_kind["state"][n + i][key], "constant")])
        for i in range(n):
            refs = [(by_kind["state"][j][key], "dependent") for j in np.flatnonzero(pattern[i])]
            if loaded[i]:
                refs.append((by_kind["state"][nq][key], "dependent"))
            refs.append((by_kind["input"][self.speed_input][key], "dependent"))
            if loaded[i] or kicked[i]:
                refs.append((by_kind["input"][self.alpha_input][key], "dependent"))
            refs += [
                (by_kind["input"][j][key], "constant")
                for j in np.flatnonzero(model.B[n + i])
                if j not in (self.speed_input, self.alpha_input)
            ]
            out[n + i] = fmt(refs)
        out[nq] = fmt([(by_kind["input"][self.speed_input][key], "constant")])
        return out


def _constant_rows(model, lo, hi, ins, outs):
    """The outputs whose rows do not depend on speed or accelerations (and the others)."""
    from bevelrotor.export.output_rows import output_rows

    a = output_rows(model, lo, ins, outs)
    b = output_rows(model, hi, ins, outs)
    keep, drop = [], []
    for i, o in enumerate(outs):
        same = all(np.array_equal(x[i], y[i]) for x, y in ((a.Cq, b.Cq), (a.Cv, b.Cv), (a.Du, b.Du)))
        (keep if same and not np.any(a.Ca[i]) and not np.any(a.Du[i]) else drop).append(o)
    return keep, drop, a


def scheduled_model(
    sc,
    model,
    lo: float,
    hi: float,
    *,
    inputs=None,
    outputs=None,
    step: float = STEP,
    name: str | None = None,
    progress=None,
) -> LinearModel:
    """The speed-scheduled :class:`LinearModel` (with its :class:`Schedule`) for rotor-1 speeds
    [lo, hi] [rad/s]; ``inputs``/``outputs`` are port texts (CLI flags) as for the fixed export."""
    from bevelrotor.export import operating, ports
    from bevelrotor.export.limits import check_export_size
    from bevelrotor.export.operating_point import torque_tag
    from bevelrotor.export.statespace import final_outputs, linear_model, speed_tag

    check_export_size(model, "export --scheduled")
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise BevelRotorError(f"--from {lo / RPM:g} --to {hi / RPM:g}: the scheduled FMU needs 0 < from < to [rpm]")
    if not (np.isfinite(step) and step > 0):
        raise BevelRotorError(f"--step {step:g}: must be a positive time step [s]")
    if model.evaluated_speed(lo) >= hi:
        raise BevelRotorError(
            f"--to {hi / RPM:g}: must be above the model's lowest speed {model.evaluated_speed(lo) / RPM:g} rpm"
        )
    ex = sc.excitations.get("unbalance")
    if ex is None:
        raise BevelRotorError(
            f"{sc.train.source or sc.name}: excitations.unbalance: the scheduled FMU needs the "
            "unbalance node (set its m e and phase as FMU parameters)"
        )
    grid = build_grid(model, lo, hi)
    mesh = sched_mesh(model, grid, hi, step)
    ins, outs = ports.resolve(sc, model, grid.speeds[0], inputs, outputs)
    outs = final_outputs(model, ins, (), outs)
    keep, drop, _ = _constant_rows(model, grid.speeds[0], grid.speeds[-1], ins, outs)
    if mesh is not None:  # its force row is the mean mesh's: the tooth force would need k(tau), e(tau)
        own = [o for o in keep if o.kind == "mesh" and o.target in (mesh.mesh_index, (mesh.mesh_index,))]
        keep, drop = [o for o in keep if o not in own], own + drop
        if own and (bool(outputs) or (getattr(sc, "export", None) or {}).get("outputs") is not None):
            raise BevelRotorError(
                f"--output mesh_force:{mesh.mesh_index + 1}: the periodic mesh's tooth force is not an output "
                "of the scheduled FMU (its row is the mean mesh's); export the mesh deflection's DOFs instead"
            )
    explicit = bool(outputs) or (getattr(sc, "export", None) or {}).get("outputs") is not None
    if drop and explicit:
        raise BevelRotorError(
            f"--output: {drop[0].kind} {drop[0].target}: depends on speed or on accelerations; "
            "the scheduled FMU exports displacements, velocities, shaft torques and penalty-mesh "
            "forces only"
        )
    rpm_lo, rpm_hi = float(f"{lo / RPM:.12g}"), float(f"{hi / RPM:.12g}")
    fixed = linear_model(
        model, grid.speeds[0], inputs=ins, outputs=keep, name="tmp", speed_label="about the scheduled run-up"
    )
    n = grid.n
    nq = 2 * n
    load = ru.unbalance_load(model, ex["node"], 1.0, 0.0)
    b, nu = ru.state_loads(grid, model, [load])
    ntq = len(ins)
    nu_all = ntq + 2
    A = np.zeros((nq + 1, nq + 1))
    A[:nq, :nq] = grid.state_matrix(grid.speeds[0])
    B = np.zeros((nq + 1, nu_all))
    B[:nq, 2:] = fixed.B
    B[nq, 0] = 1.0
    C = np.hstack([fixed.C, np.zeros((fixed.ny, 1))])
    D = np.zeros((fixed.ny, nu_all))
    in_ports = (
        Port(
            "omega",
            "rad/s",
            f"speed of {model.train.rotors[0].name} (rotor 1), {grid.speeds[0]:.6g}..{grid.speeds[-1]:.6g} rad/s",
        ),
        Port(
            "alpha",
            "rad/s2",
            "rate d omega/dt of the rotor-1 speed: unbalance angular-acceleration "
            "term and, in Co-Simulation, the ramp of omega over a step",
        ),
    ) + tuple(fixed.inputs)
    props = InputPropagators(grid, b, nu, step, B[:nq]).build(grid.speeds[0], grid.speeds[-1], progress)
    # a periodic mesh steps as mesh_runup (nonlinear_newmark's blocks), else as the exponential run-up
    refreeze = ru.REFREEZE if mesh is None else nm.REFREEZE
    sched = Schedule(grid, props, b, nu, np.array([load.ratio]), 0, 1, step, refreeze=refreeze, mesh=mesh)
    params = (
        Constant(
            "unbalance1_me",
            float(ex["mass_eccentricity"]),
            "kg.m",
            f"mass x eccentricity m e of the unbalance at node {ex['node']}",
        ),
        Constant(
            "unbalance1_phase",
            float(ex.get("phase", 0.0)),
            "rad",
            f"phase of the unbalance at node {ex['node']} (angle of its mass at phi = 0)",
        ),
    )
    names = tuple(f"q{i + 1}" for i in range(n)) + tuple(f"v{i + 1}" for i in range(n)) + ("phi",)
    ident = name or (
        f"BevelRotor_{ports.ident(sc.name)}_runup_{speed_tag(rpm_lo)}_{speed_tag(rpm_hi)}"
        + (f"_{torque_tag(model.train.torque)}" if getattr(model.train, "torque", 0.0) else "")
    )
    desc = (
        f"{sc.name}: speed-scheduled run-up model, rotor-1 speed input omega in {rpm_lo:.6g}..{rpm_hi:.6g} rpm "
        f"({len(grid.speeds)} grid speeds, bearing coefficients interpolated by cubic Lagrange polynomials, "
        f"error bound {grid.max_error:.1e} of each coefficient's range; angular-acceleration stiffness "
        f"alpha K_st); unbalance at node "
        f"{ex['node']} from the integrated angle phi; ports are motions about rigid rotation"
    )
    if drop:
        desc += f"; {len(drop)} speed-dependent output(s) (reactions, constraint forces) not exported"
    if mesh is not None:
        desc += (
            f"; periodic mesh {mesh.mesh_index + 1} k(tau), e(tau) with tau = {mesh.order:g} phi "
            "(Co-Simulation: Newmark average acceleration, as analysis.mesh_runup)"
        )
    lm = LinearModel(
        ident,
        A,
        B,
        C,
        D,
        in_ports,
        fixed.outputs,
        state_names=names,
        description=desc,
        meta={
            "scenario": sc.name,
            "speed_from_rpm": rpm_lo,
            "speed_to_rpm": rpm_hi,
            "grid_nodes": len(grid.speeds),
            "grid_interpolation_error": float(grid.max_error),
            "propagator_cells": props.n_cells,
        },
        constants=(
            Constant("speed_from_rpm", rpm_lo, "rpm", "lowest speed of the grid [rpm]"),
            Constant("speed_to_rpm", rpm_hi, "rpm", "highest speed of the grid [rpm]"),
        )
        + (() if mesh is None else mesh.constants()),
        parameters=params,
        input_start=np.r_[grid.speeds[0], np.zeros(nu_all - 1)],
        flanges=fixed.flanges,
        schedule=sched,
    )
    lm.nominals = _nominals(sc, model, grid, b, nu, fixed, float(ex["mass_eccentricity"]))
    lm.default_experiment = DefaultExperiment(0.0, 1.0, float(step), operating.TOLERANCE)
    lm.validate()
    return lm


def _nominals(sc, model, grid, b, nu, fixed, me):
    """State scales: the fixed-speed export's nominals (torque ports) and the steady unbalance
    response over the grid speeds, per state, floored at 1e-3 of the largest of its kind; phi: 1 rad."""
    from bevelrotor.export import operating

    groups = np.asarray(operating.state_groups(model, fixed))
    nom = operating.state_nominals(fixed, groups)
    nq = 2 * grid.n
    for w in grid.speeds:
        A = grid.state_matrix(w)
        X = np.linalg.solve(1j * nu[0] * w * np.eye(nq) - A, me * (nu[0] * w) ** 2 * b[:, 0])
        nom = np.maximum(nom, np.abs(X))
    for g in np.unique(groups):
        sel = groups == g
        nom[sel] = np.maximum(nom[sel], operating.NOMINAL_FLOOR * nom[sel].max())
    return np.r_[nom, 1.0]

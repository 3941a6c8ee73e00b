"""The periodic gear mesh k(tau), e(tau) in the speed-scheduled (run-up) FMU (issue 18, item 5).

The scheduled FMU's matrices (the speed grid of :mod:`bevelrotor.export.scheduled`) hold the mean
mesh k0 w w^T; the periodic mesh adds, along the line of action w (reduced coordinates, w = T^T v),
the scalar force of :mod:`bevelrotor.analysis.mesh_runup` (full contact)::

    u_mesh = -(k(tau) - k0) (w . q) + k(tau) e(tau),     tau = order * phi,

phi the FMU's integrated rotor-1 angle state (the nominal rigid rotation, as ``mesh_runup``), so
that v' = (the scheduled model's right-hand side) + M^-1 w u_mesh. k and e travel as their
Fourier coefficients (m = 0..H, the :class:`~bevelrotor.analysis.mesh_periodic.PeriodicMesh`
ones) in ``model_data.h``.

Model Exchange: the derivative includes u_mesh exactly (an evaluation at the state's phi).
Co-Simulation: not the exponential integrator of the plain scheduled FMU but the stepper of
``mesh_runup`` itself: Newmark's average acceleration (beta = 1/4, gamma = 1/2) at the table step
h, the linear part frozen per block of ``REFREEZE`` steps at the block's midpoint speed (the grid's
cubic Lagrange interpolation, plus alpha K_st), the acceleration carried across blocks as
``nonlinear_newmark.march`` carries it, the loads and the mesh force at the new time (the mesh
term, linear in full contact, solved exactly by Sherman-Morrison instead of Newton). The FMU then
equals ``mesh_runup.run`` on the same grid to round-off (tests/test_fmu_sched_mesh.py).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

from bevelrotor import BevelRotorError


@dataclass
class SchedMesh:
    """The periodic mesh of a scheduled FMU (module notes)."""

    mesh_index: int
    order: float  # mesh order relative to rotor 1 (tau = order phi)
    k: np.ndarray  # complex (H + 1,) [N/m]
    e: np.ndarray  # complex (H + 1,) [m]
    w: np.ndarray  # (n,) line of action on q (w . q = mesh deflection)
    bv: np.ndarray  # (n,) M^-1 w: velocity rows of a unit force along w

    def digest(self) -> bytes:
        h = hashlib.sha256()
        for a in (self.k, self.e, self.w, self.bv, [self.order, self.mesh_index]):
            h.update(np.ascontiguousarray(np.asarray(a)).tobytes())
        return h.digest()

    def header_lines(self, arr) -> list[str]:
        kk = np.column_stack([self.k.real, self.k.imag])
        ee = np.column_stack([self.e.real, self.e.imag])
        return [
            "/* periodic gear mesh of the scheduled FMU (bevelrotor.export.sched_mesh) */",
            "#define MODEL_SCHED_MESH 1",
            f"#define MODEL_SCHED_MESH_NH {len(self.k) - 1}",
            f"#define MODEL_SCHED_MESH_ORDER {float(self.order)!r}",
            arr("MODEL_SCHED_MESH_K", kk, "k_m [N/m] (re, im), m = 0..NH"),
            arr("MODEL_SCHED_MESH_E", ee, "e_m [m] (re, im), m = 0..NH"),
            arr("MODEL_SCHED_MESH_W", self.w, "w: line of action on q (w . q = deflection [m])"),
            arr("MODEL_SCHED_MESH_BV", self.bv, "M^-1 w: velocity rows of a unit force along w"),
        ]

    def constants(self) -> tuple:
        from bevelrotor.export.description import Constant

        i = self.mesh_index + 1
        return (
            Constant(
                f"mesh{i}_order", float(self.order), "1", f"mesh order of the periodic mesh {i} (tau = order phi)"
            ),
            Constant(f"mesh{i}_stiffness_mean", float(self.k[0].real), "N/m", f"mean stiffness k0 of mesh {i} [N/m]"),
        )


def sched_mesh(model, grid, hi: float, step: float) -> SchedMesh | None:
    """The :class:`SchedMesh` of the model's periodic mesh (None without one); one-line errors for
    backlash and for fewer than ``mesh_runup.MIN_STEPS_PER_MESH_PERIOD`` steps per mesh period at
    the top speed ``hi`` [rad/s]."""
    from bevelrotor.analysis import mesh_runup
    from bevelrotor.analysis.mesh_periodic import reduced_vector, single_periodic_mesh

    if not any(getattr(m, "periodic", None) is not None for m, _ in model.meshes):
        return None
    pm = single_periodic_mesh(model)
    spec = model.meshes[pm.index][0].periodic
    if spec.get("backlash", 0.0) > 0:
        raise BevelRotorError(
            f"{model.locate(('meshes', pm.index, 'periodic', 'backlash'))} = {spec['backlash']:g}: the scheduled "
            "FMU's periodic mesh has full tooth contact (no backlash): set backlash = 0, or run `runup`"
        )
    spp = 2 * math.pi / (abs(pm.order) * hi * step)
    if spp < mesh_runup.MIN_STEPS_PER_MESH_PERIOD:
        raise BevelRotorError(
            f"--step {step:g}: {spp:.3g} steps per mesh period at --to (mesh order {pm.order:g}); the periodic "
            f"mesh needs at least {mesh_runup.MIN_STEPS_PER_MESH_PERIOD}: --step <= "
            f"{2 * math.pi / (abs(pm.order) * hi * mesh_runup.MIN_STEPS_PER_MESH_PERIOD):.3g} s"
        )
    w = reduced_vector(model, pm)
    bv = np.linalg.solve(grid.M, w)
    return SchedMesh(pm.index, float(pm.order), pm.k.copy(), pm.e.copy(), np.asarray(w, float), bv)

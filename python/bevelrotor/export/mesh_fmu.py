"""The periodic gear mesh k(tau), e(tau) in the fixed-speed FMU (issue 18, item 5).

The exported state space x' = A x + B u holds the mean mesh k0 w w^T (w = T^T v, the line of
action on the reduced coordinates, :mod:`bevelrotor.analysis.mesh_periodic`). The periodic mesh
adds the scalar force along w

    s(t, x) = -(k(tau) - k0) (c . x) + k(tau) e(tau),     tau = omega_m t,

so that the FMU's equations are

    x' = A x + B u_eff + b s(t, x),        y = C x + D u_eff + y_m s(t, x),

with, in the exported state coordinates (the rigid-body deflation of :mod:`bevelrotor.export.rigid`
applied to the physical [q; v] vectors):

* c: the row with c . x = w . q (the mesh deflection, the dynamic transmission error);
* b: the column x' gets from a unit force along w (v' = M^-1 w);
* y_m: the outputs' acceleration rows applied to M^-1 w (the constraint and support-reaction
  outputs see the mesh force, as :mod:`bevelrotor.analysis.mesh_transient` evaluates them), plus 1
  on the mesh's own ``mesh<k>_force`` output: that output is the true dynamic tooth force
  -k(tau) (v.q - e(tau)) - c_m v.q' (the mean-stiffness row of the LTI export plus s).

The mesh angle at the fixed speed is tau = omega_m t (omega_m = z1 ratio_1 Omega, as
:func:`bevelrotor.analysis.mesh_transient.integrate` takes it: the rigid rotation, no torsional
perturbation), t the FMU time. k and e travel as their Fourier coefficients k_m, e_m (m = 0..H,
two-sided, the :class:`~bevelrotor.analysis.mesh_periodic.PeriodicMesh` ones) in ``model_data.h``
and are summed in C exactly as :meth:`PeriodicMesh.stiffness` sums them.

Model Exchange: the derivative and outputs include s(t, x) exactly (an evaluation).
Co-Simulation: the trapezoidal rule with fixed sub-steps h_s <= ``max_step`` (the communication
step divided into ceil(H / max_step) equal parts), which for M q'' + D q' + K q = f is exactly
Newmark's average acceleration (beta = 1/4, gamma = 1/2) of ``mesh_transient`` (the same scheme,
in other state coordinates: it is invariant under the constant change of coordinates), so the FMU
and the Python time domain agree to round-off at the same step. The new state solves
(I - h_s/2 A0 + h_s/2 dk(t1) b c^T) x1 = (I + h_s/2 A0) x0 + h_s/2 (B (u0 + u1) + b (s0 + k1 e1)):
one LU of (I - h_s/2 A0) per sub-step size, Sherman-Morrison for the rank-one mesh term (as
``mesh_transient``). Inputs over a step: held, or ramped by the FMI 2 input derivatives; the
built-in source is evaluated at the sub-step ends. Error: second order, Newmark's (the default
``max_step`` is one mesh period / :data:`STEPS_PER_PERIOD`).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError

#: default Co-Simulation sub-steps per mesh period (Newmark's error ~ 1.6e-5 of the amplitude)
STEPS_PER_PERIOD = 2048


@dataclass
class MeshTable:
    """A periodic mesh as the FMU carries it (module notes)."""

    mesh_index: int  # index in model.meshes
    omega_m: float  # mesh frequency [rad/s]
    k: np.ndarray  # complex (H + 1,): k_m [N/m]
    e: np.ndarray  # complex (H + 1,): e_m [m]
    b: np.ndarray  # (nx,) state column of a unit force along w
    c: np.ndarray  # (nx,) state row of w . q
    ym: np.ndarray  # (ny,) output column of s
    max_step: float  # largest Co-Simulation sub-step [s]

    @property
    def k_mean(self) -> float:
        return float(self.k[0].real)

    def digest(self) -> str:
        h = hashlib.sha256()
        for a in (self.k, self.e, self.b, self.c, self.ym, [self.omega_m, self.max_step, self.mesh_index]):
            h.update(np.ascontiguousarray(np.asarray(a)).tobytes())
        return h.hexdigest()


def _state_vectors(lm, model, speed: float, w: np.ndarray):
    """(b, c) in ``lm``'s state coordinates for the reduced line of action ``w``."""
    from bevelrotor.analysis.modal import split_rigid
    from bevelrotor.export.rigid import rigid_count

    red = model.reduced(speed)
    M = red.M
    n = M.shape[0]
    k = rigid_count(lm)
    b = np.zeros(2 * n)
    c = np.zeros(2 * n)
    if k == 0 or lm.meta.get("flexible_parts") is not None:
        b[n:] = linalg.solve(M, w, assume_a="pos")
        c[:n] = w
    if lm.meta.get("flexible_parts") is not None:
        return _parted_vectors(lm, model, speed, b, c, k)
    if k == 0:
        return b, c
    sp = split_rigid(M, red.C + red.G, red.K)
    N, Q = sp.N, sp.Q
    if N.shape[1] != k:
        raise BevelRotorError(f"{lm.name}: {k} rigid modes at export, {N.shape[1]} now")
    # the mesh never deflects under a rigid-body mode (K N = 0 holds the mean mesh): its
    # components there are round-off, set to zero as deflate sets the coupling blocks
    if np.abs(N.T @ w).max() > 1e-8 * np.abs(w).max() * max(np.abs(N).max(), 1e-300) * n:
        raise BevelRotorError(f"{lm.name}: the periodic mesh deflects under a rigid-body mode (not exportable)")
    nf = n - k
    Mf = Q.T @ M @ Q
    Mf = 0.5 * (Mf + Mf.T)
    ib, ivb = slice(2 * k, 2 * k + nf), slice(2 * k + nf, 2 * n)
    b[ivb] = linalg.cho_solve(linalg.cho_factor(Mf), Q.T @ w)
    c[ib] = Q.T @ w
    return b, c


def _parted_vectors(lm, model, speed: float, b: np.ndarray, c: np.ndarray, k: int):
    """(b, c) of a model exported part by part (export.conservative: an undamped part in energy
    coordinates): physical x = Tx x', so b' = Tx^-1 b and c'^T x' = c^T Tx x'."""
    from bevelrotor.export.rigid import _parted_parts

    red = model.reduced(speed)
    n = red.M.shape[0]
    got = _parted_parts(model, speed, red, np.zeros((n, 1)), k)
    if got is None:
        raise BevelRotorError(f"{lm.name}: exported in parts, one part now")
    Tx = got[2]
    bp, cp = np.linalg.solve(Tx, b), Tx.T @ c
    if k:
        # the mesh never deflects under a rigid-body mode: round-off there, zeroed as deflate does
        if np.abs(cp[: 2 * k]).max() > 1e-8 * np.abs(c).max() * n:
            raise BevelRotorError(f"{lm.name}: the periodic mesh deflects under a rigid-body mode (not exportable)")
        cp[: 2 * k] = 0.0
    return bp, cp


def mesh_table(lm, model, speed: float, inputs, outputs, steps_per_period: int = STEPS_PER_PERIOD) -> MeshTable:
    """The :class:`MeshTable` of the scenario's one periodic mesh for the exported ``lm``.

    ``inputs``/``outputs``: the resolved ports ``lm`` was built with, ``outputs`` the final list
    (:func:`bevelrotor.export.statespace.final_outputs`).
    """
    from bevelrotor.analysis.mesh_periodic import reduced_vector, single_periodic_mesh
    from bevelrotor.export.output_rows import output_rows

    pm = single_periodic_mesh(model)
    spec = model.meshes[pm.index][0].periodic
    if spec.get("backlash", 0.0) > 0:
        raise BevelRotorError(
            f"{model.locate(('meshes', pm.index, 'periodic', 'backlash'))} = {spec['backlash']:g}: the FMU's "
            "periodic mesh has full tooth contact (no backlash): set backlash = 0, or integrate it with "
            "simulate --master newmark"
        )
    if not (isinstance(steps_per_period, int) and steps_per_period >= 2):
        raise BevelRotorError(f"--mesh-steps {steps_per_period!r}: an integer >= 2 (sub-steps per mesh period)")
    w = reduced_vector(model, pm)
    b, c = _state_vectors(lm, model, speed, w)
    red = model.reduced(speed)
    rows = output_rows(model, speed, inputs, outputs)
    if [p.name for p in rows.ports] != [p.name for p in lm.outputs]:
        raise BevelRotorError(f"{lm.name}: output rows do not match the exported outputs")
    ym = rows.Ca @ linalg.solve(red.M, w, assume_a="pos")
    own = f"mesh{pm.index + 1}_force"
    for i, p in enumerate(lm.outputs):
        if p.name == own:
            ym[i] += 1.0  # the true tooth force: the mean row plus s
    om = pm.mesh_frequency(speed)
    if not om > 0:
        raise BevelRotorError(f"--speed: the mesh frequency {om:g} rad/s must be > 0 for a periodic mesh")
    return MeshTable(pm.index, float(om), pm.k.copy(), pm.e.copy(), b, c, ym, float(2 * np.pi / om / steps_per_period))


def mesh_constants(mt: MeshTable) -> tuple:
    """Read-only constants that describe the FMU's periodic mesh."""
    from bevelrotor.export.description import Constant

    i = mt.mesh_index + 1
    return (
        Constant(f"mesh{i}_frequency", mt.omega_m, "rad/s", f"tooth-mesh frequency of the periodic mesh {i} [rad/s]"),
        Constant(f"mesh{i}_stiffness_mean", mt.k_mean, "N/m", f"mean stiffness k0 of the periodic mesh {i} [N/m]"),
        Constant(
            "mesh_max_step",
            mt.max_step,
            "s",
            "largest Co-Simulation sub-step of the periodic mesh's trapezoidal (Newmark average "
            "acceleration) integrator [s]",
        ),
    )


def fmu_carries_mesh(model, fc=None, *, modelica=None, ssp=None, mesh_steps=None) -> bool:
    """True if the exported FMU carries a periodic mesh; the Modelica and SSP exports and a reduced
    model (``fc``: ``--max-frequency``) refuse one in one line naming the table."""
    if not any(getattr(m, "periodic", None) is not None for m, _ in model.meshes):
        if mesh_steps is not None:
            raise BevelRotorError("--mesh-steps: the scenario has no periodic mesh (meshes.N.periodic)")
        return False
    i = next(i for i, (m, _) in enumerate(model.meshes) if getattr(m, "periodic", None) is not None)
    key = model.locate(("meshes", i, "periodic"))
    for opt, given in (("--modelica", modelica), ("--ssp", ssp)):
        if given:
            raise BevelRotorError(f"{opt}: {key}: only the FMU (--fmu) carries a periodic mesh")
    if fc is not None:
        raise BevelRotorError(
            f"--max-frequency {fc:g}: {key}: a reduced model with a periodic mesh is not supported "
            "(the mesh acts on the full coordinates): export the full model"
        )
    return True


def export_options(sc, model, args) -> tuple:
    """(fc, keywords) of the export command's options: ``fc`` the reduction cut-off [Hz]
    (``args.max_frequency``, else the scenario's ``[export] max_frequency``, else None) and the
    ``from_scenario`` keywords of a periodic mesh (``args.modelica``, ``args.ssp``,
    ``args.mesh_steps``; read with getattr): see :func:`fmu_carries_mesh`."""
    fc = getattr(args, "max_frequency", None)
    fc = fc if fc is not None else (getattr(sc, "export", None) or {}).get("max_frequency")
    ms = getattr(args, "mesh_steps", None)
    kw = {"modelica": getattr(args, "modelica", None), "ssp": getattr(args, "ssp", None), "mesh_steps": ms}
    return fc, {"periodic": fmu_carries_mesh(model, fc, **kw), "mesh_steps": ms}

"""Exact rigid-body modes in the exported state space: the rigid coordinates as pure integrators.

The reduced second-order system M q'' + D q' + K q = b u (D = C + G) of a train with rigid-body
modes (a free twist, a free axial slide) has K N = 0, D N = 0 and N^T D = 0 for the rigid basis N
(:func:`bevelrotor.analysis.modal.split_rigid`, M-orthonormal). In the physical coordinates
x = [q; v] the matrix A = [[0, I], [-M\\K, -M\\D]] holds these modes only to round-off, and a
double zero eigenvalue (a Jordan block: position and velocity of the rigid motion) is split by a
perturbation eps into +-sqrt(eps) |A|: the exported models had eigenvalues at +1e-5 .. +2e-4 1/s,
which a stability test reads as a growing mode and a 10-minute run as e^(2e-4 t).

:func:`deflate` changes coordinates so that the rigid-body modes are structural,

    q = N a + Q b,        Q: orthonormal basis of the null space of N^T M,

so that N^T M Q = 0, K N = 0, N^T K = 0 and the same for D, and builds the first-order model on
x' = [a; da/dt; b; db/dt] directly from the blocks:

    d/dt a = va,   d/dt va = (N^T M N)^-1 N^T b u                 (rigid: exact integrators)
    d/dt b = vb,   d/dt vb = -Mf^-1 (Kf b + Df vb) + Mf^-1 Q^T b u  (flexible: Mf = Q^T M Q, ...)

The coupling blocks, zero in exact arithmetic, are set to zero: A is block diagonal with the
rigid block [[0, I], [0, 0]] exactly, so its eigenvalues are exact zeros (LAPACK's balancing
isolates the zero columns) and every other eigenvalue is one of the flexible block's, whose real
part is that of the physics (negative with damping; a positive one is a real instability). The
outputs are unchanged: C' = C T (T the change of coordinates), D' = D.

States: ``r1..rk`` the rigid amplitudes (M-normalised: q = N a, so [sqrt(kg) m] in the units of
the rigid motion's kinetic energy, a^T a = 2 x kinetic energy / (velocity)^2), ``vr1..vrk`` their
rates, ``q1..q(n-k)`` and ``v1..v(n-k)`` the flexible coordinates (an orthonormal basis of the
M-complement of the rigid motion; not physical DOFs: the outputs are). ``meta["rigid_states"]``
= k; the first 2k states are the rigid block (positions, then velocities).

A model whose reduced DOFs fall into parts no matrix couples, or that has an undamped part, is
split part by part instead (:mod:`bevelrotor.export.conservative`): the rigid block as above, then
each part's flexible states, an undamped part in energy coordinates ``s1..``, ``v1..`` (an exactly
skew block); ``meta["flexible_parts"]`` lists them.
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.export.description import LinearModel

#: meta key: number k of rigid-body modes carried as the first 2k states (a, then da/dt)
RIGID_KEY = "rigid_states"


def rigid_count(lm: LinearModel) -> int:
    """k of a deflated model (0 if its rigid modes, if any, are not structural)."""
    return int(lm.meta.get(RIGID_KEY, 0))


def deflate(lm: LinearModel, model, speed: float) -> LinearModel:
    """The same model with its rigid-body modes as exact integrators (see the module docstring).

    Parameters
    ----------
    lm : LinearModel
        :func:`bevelrotor.export.statespace.linear_model` of ``model`` at ``speed`` (states q_r, v_r).
    model : RotorTrain
    speed : float
        Rotor-1 speed [rad/s].

    Returns
    -------
    LinearModel
        ``lm`` itself when the model has no rigid-body mode (or one that does not decouple
        exactly, which :func:`~bevelrotor.analysis.modal.split_rigid` refuses to split), else a new
        model with the states of the module docstring and ``meta["rigid_states"] = k``.
    """
    from bevelrotor.analysis.modal import split_rigid

    red = model.reduced(speed)
    M, D, K = red.M, red.C + red.G, red.K
    n = M.shape[0]
    if lm.nx != 2 * n:
        raise BevelRotorError(f"{lm.name}: {lm.nx} states, expected 2 x {n} (q_r, v_r) to deflate")
    sp = split_rigid(M, D, K)
    N, Q = sp.N, sp.Q
    k = N.shape[1]
    Br = M @ lm.B[n:]  # T^T b: the generalised input directions (lm.B[n:] = M^-1 T^T b)
    parted = _parted(lm, model, speed, red, Br, k)
    if parted is not None:
        return parted
    if k == 0:
        return lm
    nf = n - k
    Mf = Q.T @ M @ Q
    Mf = 0.5 * (Mf + Mf.T)
    cho = linalg.cho_factor(Mf)
    Mr = N.T @ M @ N
    ia, iva, ib, ivb = slice(0, k), slice(k, 2 * k), slice(2 * k, 2 * k + nf), slice(2 * k + nf, 2 * n)
    A = np.zeros((2 * n, 2 * n))
    A[ia, iva] = np.eye(k)
    A[ib, ivb] = np.eye(nf)
    A[ivb, ib] = -linalg.cho_solve(cho, Q.T @ K @ Q)
    A[ivb, ivb] = -linalg.cho_solve(cho, Q.T @ D @ Q)
    B = np.zeros((2 * n, lm.nu))
    B[iva] = linalg.solve(Mr, N.T @ Br, assume_a="pos")
    B[ivb] = linalg.cho_solve(cho, Q.T @ Br)
    Tx = np.zeros((2 * n, 2 * n))  # old x = [q; v] = Tx x'
    Tx[:n, ia], Tx[:n, ib], Tx[n:, iva], Tx[n:, ivb] = N, Q, N, Q
    names = (
        tuple(f"r{i + 1}" for i in range(k))
        + tuple(f"vr{i + 1}" for i in range(k))
        + tuple(f"q{i + 1}" for i in range(nf))
        + tuple(f"v{i + 1}" for i in range(nf))
    )
    x0_old = np.zeros(2 * n) if lm.x0 is None else np.asarray(lm.x0, dtype=float)
    x0 = np.linalg.solve(Tx, x0_old) if np.any(x0_old) else np.zeros(2 * n)
    return LinearModel(
        lm.name,
        A,
        B,
        lm.C @ Tx,
        lm.D.copy(),
        lm.inputs,
        lm.outputs,
        x0=x0,
        state_names=names,
        description=lm.description,
        meta={**lm.meta, RIGID_KEY: int(k)},
        constants=lm.constants,
        source=lm.source,
        flanges=lm.flanges,
    )


def _parted_parts(model, speed: float, red, Br: np.ndarray, k: int):
    """(A, B, Tx, names, parts meta) of the part-by-part coordinates (None: one general part)."""
    from bevelrotor.export.conservative import split_parts

    split = split_parts(model, speed, red, Br, k)
    if split is None:
        return None
    N, parts = split
    n = N.shape[0]
    nu = Br.shape[1]
    A = np.zeros((2 * n, 2 * n))
    B = np.zeros((2 * n, nu))
    Tx = np.zeros((2 * n, 2 * n))  # old x = [q; v] = Tx x'
    A[:k, k : 2 * k] = np.eye(k)
    if k:
        B[k : 2 * k] = linalg.solve(N.T @ red.M @ N, N.T @ Br, assume_a="pos")
    Tx[:n, :k], Tx[n:, k : 2 * k] = N, N
    names = [f"r{i + 1}" for i in range(k)] + [f"vr{i + 1}" for i in range(k)]
    o, meta, iq = 2 * k, [], 0
    for pt in parts:
        m = pt.Wq.shape[1]
        A[o : o + 2 * m, o : o + 2 * m] = pt.A
        B[o : o + 2 * m] = pt.B
        Tx[:n, o : o + m], Tx[n:, o + m : o + 2 * m] = pt.Wq, pt.Wv
        pq = "s" if pt.kind == "skew" else "q"  # s: energy coordinates (conservative.py)
        names += [f"{pq}{iq + i + 1}" for i in range(m)] + [f"v{iq + i + 1}" for i in range(m)]
        meta.append([int(m), pt.kind])
        o, iq = o + 2 * m, iq + m
    return A, B, Tx, tuple(names), meta


def _parted(lm: LinearModel, model, speed: float, red, Br: np.ndarray, k: int):
    """The model in part-by-part coordinates (:mod:`bevelrotor.export.conservative`), or None."""
    from bevelrotor.export.conservative import PARTS_KEY

    got = _parted_parts(model, speed, red, Br, k)
    if got is None:
        return None
    A, B, Tx, names, meta = got
    x0_old = np.zeros(lm.nx) if lm.x0 is None else np.asarray(lm.x0, dtype=float)
    x0 = np.linalg.solve(Tx, x0_old) if np.any(x0_old) else np.zeros(lm.nx)
    return LinearModel(
        lm.name,
        A,
        B,
        lm.C @ Tx,
        lm.D.copy(),
        lm.inputs,
        lm.outputs,
        x0=x0,
        state_names=names,
        description=lm.description,
        meta={**lm.meta, RIGID_KEY: int(k), PARTS_KEY: meta},
        constants=lm.constants,
        source=lm.source,
        flanges=lm.flanges,
    )


def from_physical(lm: LinearModel, model, speed: float, X: np.ndarray) -> np.ndarray:
    """The model's state for the physical state X = [q_r; v_r] (real or complex, (2n,) or (2n, m)).

    Identity for a model that is not deflated; else x' = T^-1 X with the change of coordinates of
    :func:`deflate` (recomputed: :func:`~bevelrotor.analysis.modal.split_rigid` is deterministic).
    """
    k = rigid_count(lm)
    if lm.meta.get("flexible_parts") is not None:
        red = model.reduced(speed)
        n = red.M.shape[0]
        # Br only sets B, not Tx: any input matrix gives the same change of coordinates
        got = _parted_parts(model, speed, red, np.zeros((n, 1)), k)
        if got is None:
            raise BevelRotorError(f"{lm.name}: exported in parts, one part now")
        return np.linalg.solve(got[2], X)
    if k == 0:
        return X
    from bevelrotor.analysis.modal import split_rigid

    red = model.reduced(speed)
    sp = split_rigid(red.M, red.C + red.G, red.K)
    if sp.N.shape[1] != k:
        raise BevelRotorError(f"{lm.name}: {k} rigid modes at export, {sp.N.shape[1]} now")
    n = red.M.shape[0]
    W = np.hstack([sp.N, sp.Q])
    q, v = linalg.solve(W, X[:n]), linalg.solve(W, X[n:])
    return np.concatenate([q[:k], v[:k], q[k:], v[k:]])


def state_groups(lm: LinearModel) -> list[int]:
    """Kinds of the states of a deflated model for the nominals: rigid positions, rigid rates,
    flexible positions, flexible rates (0, 1, 2, 3)."""
    k = rigid_count(lm)
    parts = lm.meta.get("flexible_parts")
    if parts is not None:
        return [0] * k + [1] * k + [g for m, _ in parts for g in [2] * m + [3] * m]
    nf = lm.nx // 2 - k
    return [0] * k + [1] * k + [2] * nf + [3] * nf


def spurious_eigenvalues(A: np.ndarray, rel: float = 1e-9) -> np.ndarray:
    """Eigenvalues with 0 < Re < rel |lambda|: a mode that grows at round-off level [1/s]."""
    from bevelrotor.export.conservative import eigenvalues

    lam = eigenvalues(A)  # block by block: exactly imaginary on the undamped (skew) blocks
    return lam[(lam.real > 0) & (lam.real < rel * np.abs(lam))]

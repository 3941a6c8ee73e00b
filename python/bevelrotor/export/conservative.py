"""Undamped parts of an exported model in a form whose spectrum is exactly imaginary.

An undamped rotor (no damping matrix: M q'' + G q' + K q = b u with M, K symmetric positive
definite on the flexible motion and G skew, the gyroscopic matrix) conserves its energy, so every
flexible eigenvalue lies exactly on the imaginary axis. In the physical first-order form
[[0, I], [-M\\K, -M\\G]] LAPACK returns them with real parts of +-1e-13 |lambda|, which a
stability test reads as growth and a forward-Euler step bound as 1e-17 s. Here the structure is
kept instead of hoped for:

Parts
    The reduced DOFs split into the connected components of the sparsity pattern of M, C, G, K
    (exact zeros: DOFs that no matrix couples, e.g. the axial DOFs of a spur-gear train). A part
    is *conservative* when its damping block is exactly zero and its full-DOF stiffness
    (K0 + the speed-dependent support stamps) is exactly symmetric; M, K0 of the finite elements
    are symmetric and G skew by construction, so in exact arithmetic the reduced blocks are too:
    they are symmetrised (M, K) and antisymmetrised (G) to remove the assembly's round-off
    (3.6e-15 of 25 in the paper's G), as :mod:`bevelrotor.export.rigid` zeroes its coupling blocks.
Energy coordinates
    For a conservative part with M_f = L L^T, Kt = L^-1 K_f L^-T = V diag(l) V^T (l > 0: the
    flexible stiffness is positive definite, which proves stability) and S = V diag(sqrt l) V^T,
    the states s = S L^T b, w = L^T db/dt give

        d/dt [s; w] = [[0, S], [-S, -Gt]] [s; w] + [0; L^-1 Q^T b] u,   Gt = L^-1 G_f L^-T,

    an exactly skew-symmetric block (the energy is (s^T s + w^T w) / 2). Its eigenvalues are
    i eigvalsh(-i H): real parts exactly zero, no tolerance. A part whose stiffness is not
    positive definite keeps the general form (a real instability is reported as one).
Spectrum (:func:`eigenvalues`)
    From A alone: the connected components of its pattern; an exactly skew block by the Hermitian
    solver, every other block (the rigid integrators [[0, 1], [0, 0]], damped parts) by the general
    one. Used by the stability and stable-step numbers :func:`bevelrotor.export.reduce.explicit_steps`
    and :func:`bevelrotor.export.rigid.spurious_eigenvalues`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg
from scipy.sparse.csgraph import connected_components

#: meta key: the flexible parts of a deflated model, [[m, "skew" | "general"], ...] in state order
PARTS_KEY = "flexible_parts"


def components(pattern: np.ndarray) -> list[np.ndarray]:
    """Index sets of the connected components of a square boolean pattern (symmetrised), in
    order of their first index."""
    P = pattern | pattern.T
    nc, lab = connected_components(P, directed=False)
    comps = [np.flatnonzero(lab == c) for c in range(nc)]
    return sorted(comps, key=lambda ix: int(ix[0]))


def eigenvalues(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of A block by block (module docstring): exactly imaginary on skew blocks."""
    A = np.asarray(A, dtype=float)
    if A.size == 0:
        return np.zeros(0, dtype=complex)
    out = []
    for ix in components(A != 0):
        B = A[np.ix_(ix, ix)]
        if ix.size > 1 and np.array_equal(B, -B.T):
            out.append(1j * linalg.eigvalsh(-1j * B))
        else:
            out.append(linalg.eigvals(B).astype(complex))
    return np.concatenate(out)


def is_conservative(model, speed: float, red, ix: np.ndarray) -> bool:
    """Whether reduced DOFs ``ix`` form an undamped, non-circulatory part (module docstring)."""
    if np.any(red.C[np.ix_(ix, ix)]):
        return False
    rows = np.flatnonzero(np.any(red.T[:, ix] != 0, axis=1))  # the full DOFs behind the part
    dK, dC = model.speed_stamps(speed)
    Kf = (model.K0_sparse + dK)[rows][:, rows].toarray()
    Cf = (model.C0_sparse + dC)[rows][:, rows].toarray()
    return bool(np.array_equal(Kf, Kf.T) and not np.any(Cf))


@dataclass
class Part:
    """One flexible part in the model's coordinates: q = Wq s, dq/dt = Wv w (n x m each), its
    first-order block ``A`` (2m x 2m) and input block ``B`` (2m x nu)."""

    kind: str
    Wq: np.ndarray
    Wv: np.ndarray
    A: np.ndarray
    B: np.ndarray


def energy_part(Mf, Gf, Kf, Q, Br) -> Part | None:
    """The energy coordinates of a conservative part (None: stiffness not positive definite).

    Mf, Gf, Kf: the part's flexible blocks (m x m); Q (n x m): its flexible basis in the reduced
    DOFs; Br (n x nu): generalised input directions.
    """
    m = Mf.shape[0]
    L = linalg.cholesky(0.5 * (Mf + Mf.T), lower=True)

    def congruent(X):  # L^-1 X L^-T
        return linalg.solve_triangular(L, linalg.solve_triangular(L, X.T, lower=True).T, lower=True)

    Kt, Gt = congruent(0.5 * (Kf + Kf.T)), congruent(0.5 * (Gf - Gf.T))
    Kt, Gt = 0.5 * (Kt + Kt.T), 0.5 * (Gt - Gt.T)
    lam, V = linalg.eigh(Kt)
    if not lam.min() > 0:
        return None
    S = (V * np.sqrt(lam)) @ V.T
    S = 0.5 * (S + S.T)
    Si = (V / np.sqrt(lam)) @ V.T
    H = np.zeros((2 * m, 2 * m))
    H[:m, m:] = S
    H[m:, :m] = -S
    H[m:, m:] = -Gt
    H = 0.5 * (H - H.T)  # exactly skew
    LiT = linalg.solve_triangular(L.T, np.eye(m), lower=False)  # L^-T
    B = np.zeros((2 * m, Br.shape[1]))
    B[m:] = linalg.solve_triangular(L, Q.T @ Br, lower=True)
    return Part("skew", Q @ LiT @ Si, Q @ LiT, H, B)


def skew_truncate(H: np.ndarray, B: np.ndarray, C: np.ndarray, wc: float):
    """Truncation of an exactly skew block above ``wc`` [rad/s], keeping the structure.

    H = U diag(i mu) U^H (U unitary: a normal matrix, so the kept and the dropped invariant
    subspaces are orthogonal and decouple exactly); each kept pair +-i mu becomes the real block
    [[0, mu], [-mu, 0]] in the basis sqrt(2) (Re u, Im u). Returns (T11, B1, C1, D_static) with
    D_static = -C2 T22^-1 B2 the dropped part's static contribution, and Z1 (the kept basis:
    z = Z1^T x).
    """
    mu, U = linalg.eigh(-1j * H)
    pos = mu > 0
    mu, U = mu[pos], U[:, pos]

    def real_form(sel):
        u = U[:, sel]
        Z = np.empty((H.shape[0], 2 * u.shape[1]))
        Z[:, 0::2], Z[:, 1::2] = np.sqrt(2) * u.real, np.sqrt(2) * u.imag
        T = np.zeros((Z.shape[1], Z.shape[1]))
        for j, m_ in enumerate(mu[sel]):
            T[2 * j, 2 * j + 1], T[2 * j + 1, 2 * j] = m_, -m_
        return Z, T

    keep = mu <= wc
    Z1, T11 = real_form(keep)
    Z2, T22 = real_form(~keep)
    Dst = np.zeros((C.shape[0], B.shape[1]))
    if Z2.shape[1]:
        Dst = -(C @ Z2) @ linalg.solve(T22, Z2.T @ B)
    return T11, Z1.T @ B, C @ Z1, Dst, Z1


def general_part(Mf, Df, Kf, Q, Br) -> Part:
    """A part in the physical first-order form [[0, I], [-Mf^-1 Kf, -Mf^-1 Df]] (as before)."""
    m = Mf.shape[0]
    cho = linalg.cho_factor(0.5 * (Mf + Mf.T))
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    A[m:, :m] = -linalg.cho_solve(cho, Kf)
    A[m:, m:] = -linalg.cho_solve(cho, Df)
    B = np.zeros((2 * m, Br.shape[1]))
    B[m:] = linalg.cho_solve(cho, Q.T @ Br)
    return Part("general", Q, Q, A, B)


def split_parts(model, speed: float, red, Br: np.ndarray, k_total: int):
    """(N, parts): the rigid basis (n x k) and the flexible parts of the reduced model, part by
    part (module docstring); None when the model is one general part, or when the parts' rigid
    modes do not add up to the whole model's ``k_total`` (then :func:`bevelrotor.export.rigid.deflate`
    keeps its one-part split)."""
    from bevelrotor.analysis.modal import split_rigid

    if model.is_sparse:
        return None
    M, C, G, K = red.M, red.C, red.G, red.K
    n = M.shape[0]
    comps = components((M != 0) | (C != 0) | (G != 0) | (K != 0))
    cons = [is_conservative(model, speed, red, ix) for ix in comps]
    if len(comps) == 1 and not cons[0]:
        return None
    Ns, parts = [], []
    for ix, c in zip(comps, cons):
        Mc, Gc, Kc, Cc = (X[np.ix_(ix, ix)] for X in (M, G, K, C))
        if c:
            Mc, Kc, Gc = 0.5 * (Mc + Mc.T), 0.5 * (Kc + Kc.T), 0.5 * (Gc - Gc.T)
        sp = split_rigid(Mc, Cc + Gc, Kc)
        E = np.zeros((n, ix.size))
        E[ix, np.arange(ix.size)] = 1.0
        Ns.append(E @ sp.N)
        if sp.Q.shape[1] == 0:
            continue
        Q = E @ sp.Q
        Mf, Kf, Df = (sp.Q.T @ X @ sp.Q for X in (Mc, Kc, Cc + Gc))
        p = energy_part(Mf, Df, Kf, Q, Br) if c else None
        parts.append(p if p is not None else general_part(Mf, Df, Kf, Q, Br))
    N = np.hstack(Ns) if Ns else np.zeros((n, 0))
    if N.shape[1] != k_total:
        return None
    return N, parts

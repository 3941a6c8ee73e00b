"""Modal truncation of a large model from its sparse matrices: the full dense A is never built.

:func:`bevelrotor.export.reduce.truncate` reduces a dense :class:`LinearModel` with a real Schur
form of the full A: O(states^3) time and O(states^2) memory (a 500-element model, 6000 states:
hours, several GB). The reduction is the spectral projection onto the invariant subspace of the
eigenvalues with |lambda| <= w_c = 2 pi f_c plus the truncated part's DC gain as feedthrough; this
module computes exactly that projection from the sparse reduced M, D = C + G, K (non-symmetric:
oil-film bearings, gyroscopics) and builds only the reduced dense state space.

Right subspace. Shift-invert Arnoldi on the first-order pencil A' z = lambda B z,
A' = [[0, I], [-K, -D]], B = diag(I, M), real shift sigma < 0 below the lowest flexible
frequency, one banded LU of K + sigma D + sigma^2 M (as :mod:`bevelrotor.analysis.sparse_modal`);
every application is projected on the M-complement of the rigid-body basis N (so the rigid
modes, exact zeros, are never found and are carried structurally, as in
:mod:`bevelrotor.export.rigid`). **Coverage**: ARPACK returns the nev eigenvalues nearest sigma,
so every eigenvalue with |lambda - sigma| < rho = max found |lambda - sigma| is among them; nev
grows until rho > w_c + |sigma|, which contains the disc |lambda| <= w_c. Nothing below the
cut-off can be missed, whatever its damping (overdamped oil-film roots included).

Left subspace. A left eigenvector y of the pencil (y^T A' = lambda y^T B) is built from a right
eigenvector [z1; z2] of the transposed system (M, D^T, K^T), found the same way:
y = [M z2 + D^T z1; z1]. With real bases V (right) and Y (left) of the kept subspaces the
reduced flexible model is the Petrov-Galerkin projection

    S = Y^T B V,   A_r = S^-1 Y^T A' V,   B_r = S^-1 Y^T B_f,   C_r = C V,

exact on the invariant subspace (A_r's eigenvalues are the kept ones). B_f is the input's
flexible part (b' = b - M N N^T b, the rigid-body inertia relief). The outputs
y = Cq q + Cv v + Ca a + Du u (:mod:`bevelrotor.export.output_rows`) take the acceleration
a = M^-1 (-K q - D v + b u) of the kept motion.

Static correction. The truncated flexible part's DC gain G_f(0) - G_1(0) becomes feedthrough:
G_f(0) = Cq q_s - Ca M^-1 b' with K q_s = b', N^T M q_s = 0 (a bordered sparse solve), and
G_1(0) = C_r (-A_r)^-1 B_r, so D_r = Du + Ca N N^T b + Cq q_s - C_r (-A_r)^-1 B_r: the same
matrix the dense path gets from its Sylvester decoupling, D - C2 T22^-1 B2.

The reduced states are rotated to the real Schur form of A_r (``z1..zk``, modal coordinates,
the rigid ``r``/``vr`` block first), their nominals and DefaultExperiment come from the reduced
model (:mod:`bevelrotor.export.operating`), as in the dense path. tests/test_export_large.py
checks both paths against each other (ports' frequency responses and kept eigenvalues to 1e-8).
"""

from __future__ import annotations

import numpy as np
from scipy import linalg, sparse
from scipy.sparse import linalg as sla

from bevelrotor import BevelRotorError
from bevelrotor.export.description import Flange, LinearModel, Port

ARPACK_TOL = 1e-13
MAX_KEPT_STATES = 800
"""Largest reduced state count the sparse path computes (ARPACK's work grows like the square of
the eigenvalues wanted: ~400 kept states of the 500-element model took ~1 min of CPU)."""


def _real_basis(lam: np.ndarray, Z: np.ndarray, what: str, scale: float) -> np.ndarray:
    """Real basis of the span of the eigenvectors Z = [q; v] (columns) of a real matrix: Re, Im of
    one of each conjugate pair, Re of the real ones; orthonormal in the norm |q|^2 + |v/scale|^2
    (v ~ lambda q: without the scale the displacement halves would be lost to rounding)."""
    tol = 1e-12 * np.maximum(np.abs(lam), 1e-300)
    real = np.abs(lam.imag) <= tol
    up = lam.imag > tol
    if up.sum() != (lam.imag < -tol).sum():
        raise BevelRotorError(f"{what}: a complex eigenvalue below the cut-off came without its conjugate")
    n = Z.shape[0] // 2
    X = np.hstack([Z[:, real].real, Z[:, up].real, Z[:, up].imag])
    X[n:] /= scale
    Q, _ = linalg.qr(X, mode="economic")
    Q[n:] *= scale
    return Q


def kept_subspace(model, M, D, K, N, wc: float, sigma: float, what: str):
    """Eigenvalues with |lambda| <= wc of the flexible pencil (M, D, K) and a real orthonormal basis
    (2n, k) of their invariant subspace in x = [q; v] (see the module docstring: coverage)."""
    from bevelrotor.analysis import banded
    from bevelrotor.export.limits import FORCE_ENV, forced

    n = M.shape[0]
    fac = banded.factor(model, (K + sigma * D + sigma**2 * M).tocsr())
    R = sparse.hstack([-(D + sigma * M), -M]).tocsr()
    MN = (M @ N).T if N.shape[1] else None

    def project(y):
        return y - N @ (MN @ y) if MN is not None else y

    def matvec(x):
        x = np.asarray(x).ravel()
        y1 = fac.solve(R @ x)
        return np.concatenate([project(y1), project(x[:n] + sigma * y1)])

    op = sla.LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=float)
    v0 = np.random.default_rng(2).standard_normal(2 * n)
    v0 = np.concatenate([project(v0[:n]), project(v0[n:])])
    need = wc + abs(sigma)
    nflex = 2 * (n - N.shape[1])
    nev = min(24, nflex - 3)
    while True:
        if nev < 1 or nev >= 2 * n - 2:
            raise BevelRotorError(
                f"--max-frequency {wc / 2 / np.pi:g}: (nearly) every mode of the model is below the cut-off; "
                "lower it, or export the full model"
            )
        ncv = min(2 * n, nev + max(20, nev // 2))
        theta, Zv = sla.eigs(op, k=nev, which="LM", v0=v0, ncv=ncv, tol=ARPACK_TOL)
        big = np.abs(theta) > 1e-300
        lam, Zv = sigma + 1.0 / theta[big], Zv[:, big]
        rho = np.abs(lam - sigma).max() if lam.size else 0.0
        if rho > need * (1 + 1e-9):
            break
        # doubling (not a linear extrapolation of the count: modes crowd at low frequency, so
        # that overshoots tenfold); the wanted count is bounded before ARPACK is asked for it
        cap = int(1.25 * MAX_KEPT_STATES) + 40
        if (np.sum(np.abs(lam) <= wc) > MAX_KEPT_STATES or nev >= cap) and not forced():
            raise BevelRotorError(
                f"--max-frequency {wc / 2 / np.pi:g}: more than {MAX_KEPT_STATES} states below the cut-off "
                f"(~10 minutes of eigen-solves); lower it ({FORCE_ENV}=1 forces it)"
            )
        grow = 2 * nev if forced() else min(2 * nev, cap)
        nev = min(grow, nflex - 3, 2 * n - 3)
    keep = np.abs(lam) <= wc
    return lam[keep], _real_basis(lam[keep], Zv[:, keep], what, wc), float(rho)


def _bordered_static(model, K, M, N, rhs):
    """q with K q = rhs - M N N^T rhs and N^T M q = 0 (the flexible static deflection)."""
    from bevelrotor.analysis import banded

    k = N.shape[1]
    if k == 0:
        return banded.factor(model, K.tocsr()).solve(rhs)
    MN = sparse.csr_matrix(M @ N)
    Kb = sparse.bmat([[K, MN], [MN.T, None]], format="csc")
    x = sla.splu(Kb).solve(np.vstack([rhs, np.zeros((k, rhs.shape[1]))]))
    return x[: K.shape[0]]


def reduce_sparse(model, speed: float, wc: float, inputs, final, at: str):
    """Reduced (A, B, C, D, state names, rigid count, ports, kept eigenvalues) at rotor-1 speed
    ``speed`` [rad/s], eigenvalues up to ``wc`` [rad/s] kept (see the module docstring)."""
    from bevelrotor.analysis import banded
    from bevelrotor.analysis.sparse_modal import rigid_basis
    from bevelrotor.export.output_rows import input_matrix, output_rows

    red = model.reduced(speed)
    M, K = red.Ms, red.Ks
    D = (red.Cs + red.Gs).tocsr()
    n = M.shape[0]
    rg = rigid_basis(model, red)
    N = rg.N
    kr = N.shape[1]
    sigma = -0.5 * np.sqrt(max(rg.w2_flex, 1e-300))
    lam, V, _ = kept_subspace(model, M, D, K, N, wc, sigma, "right eigenvectors")
    lam_t, Zt, _ = kept_subspace(model, M, D.T.tocsr(), K.T.tocsr(), N, wc, sigma, "left eigenvectors")
    k = V.shape[1]
    if k == 0:
        raise BevelRotorError(
            f"--max-frequency {wc / 2 / np.pi:g}: no flexible mode of the model is that slow "
            "(only rigid-body modes would be kept); raise the cut-off"
        )
    if Zt.shape[1] != k:
        raise BevelRotorError(
            f"--max-frequency {wc / 2 / np.pi:g}: {k} right and {Zt.shape[1]} left eigenvalues below the "
            "cut-off (an eigenvalue on the cut-off): move the cut-off a little"
        )
    Vq, Vv = V[:n], V[n:]
    Y1 = M @ Zt[n:] + D.T @ Zt[:n]
    Y2 = Zt[:n]
    S = Y1.T @ Vq + Y2.T @ (M @ Vv)
    force = -(K @ Vq) - D @ Vv  # M a of the kept motion
    Ar = linalg.solve(S, Y1.T @ Vv + Y2.T @ force)
    bfull = input_matrix(model, inputs)
    b = np.asarray((red.Ts.T @ bfull).todense())
    MNb = (M @ N) @ (N.T @ b) if kr else np.zeros_like(b)
    Br = linalg.solve(S, Y2.T @ (b - MNb))
    rows = output_rows(model, speed, inputs, final, at)
    fm = banded.factor(model, M.tocsr())
    Cr = rows.Cq @ Vq + rows.Cv @ Vv + rows.Ca @ fm.solve(force)
    qs = _bordered_static(model, K, M, N, b)
    Dr = rows.Du + rows.Cq @ qs - Cr @ linalg.solve(-Ar, Br)
    if kr:
        Dr = Dr + rows.Ca @ (N @ (N.T @ b))
    # modal coordinates: the real Schur form of A_r (quasi-triangular, as the dense path's T11)
    T, U = linalg.schur(Ar, output="real")
    Ar, Br, Cr = T, U.T @ Br, Cr @ U
    p = 2 * kr
    A = np.zeros((p + k, p + k))
    A[:kr, kr:p] = np.eye(kr)
    A[p:, p:] = Ar
    B = np.vstack([np.zeros((kr, b.shape[1])), N.T @ b, Br])
    C = np.hstack([rows.Cq @ N, rows.Cv @ N, Cr])
    names = tuple(f"r{i + 1}" for i in range(kr)) + tuple(f"vr{i + 1}" for i in range(kr))
    names += tuple(f"z{i + 1}" for i in range(k))
    return A, B, C, Dr, names, kr, rows.ports, lam, lam_t


def from_scenario_reduced(sc, model, speed: float, max_frequency_hz: float, *, inputs=None, outputs=None):
    """The exported model of :func:`bevelrotor.export.statespace.from_scenario` reduced above
    ``max_frequency_hz`` [Hz] as :func:`bevelrotor.export.reduce.truncate` would, built from the
    sparse matrices (see the module docstring).

    Returns
    -------
    (LinearModel, dict)
        The reduced model and ``{"eigenvalues": kept flexible eigenvalues [1/s],
        "reduced_error": reduce.port_errors of it against the full model}`` (the full model's
        response from one sparse solve, :func:`full_response`).
    """
    from bevelrotor.export import operating, ports, rigid
    from bevelrotor.export.operating_point import torque_tag
    from bevelrotor.export.statespace import _PERT, _ident, check_exportable, final_outputs, speed_tag

    if not (np.isfinite(max_frequency_hz) and max_frequency_hz > 0):
        raise BevelRotorError(f"--max-frequency {max_frequency_hz}: must be a frequency > 0 Hz")
    from bevelrotor.export.limits import check_sparse_size

    check_exportable(model)
    check_sparse_size(model)
    rpm = float(f"{speed * 30 / np.pi:.12g}")
    ins, outs = ports.resolve(sc, model, speed, inputs, outputs)
    torque = float(getattr(model.train, "torque", 0.0) or 0.0)
    ident_ = f"BevelRotor_{_ident(sc.name)}_{speed_tag(rpm)}" + (f"_{torque_tag(torque)}" if torque else "")
    label = f"at {rpm:.6g} rpm of rotor 1" + (f", {torque:.6g} N m transmitted" if torque else "")
    at = f" ({_PERT} {label})"
    in_ports = [
        Port(f"n{_ident(nd)}_torque", "N.m", f"torque on node {nd} about its rotor's +z axis{at}")
        if d == "theta"
        else Port(f"n{_ident(nd)}_f{d}", "N", f"force on node {nd} along {d}{at}")
        for nd, d in ins
    ]
    final = final_outputs(model, ins, (), outs)
    wc = 2 * np.pi * max_frequency_hz
    A, B, C, D, names, kr, out_ports, lam, _ = reduce_sparse(model, speed, wc, ins, final, at)
    flanges = tuple(
        Flange(
            f"n{_ident(nd)}",
            f"n{_ident(nd)}_torque",
            f"n{_ident(nd)}_theta",
            f"n{_ident(nd)}_omega",
            f"rotational flange at node {nd}",
        )
        for nd, d in ins
        if d == "theta"
    )
    nx_full = 2 * model.n_reduced
    lm = LinearModel(
        ident_,
        A,
        B,
        C,
        D,
        tuple(in_ports),
        tuple(out_ports),
        state_names=names,
        description=f"geared rotor train at {rpm:.6g} rpm of rotor 1",
        meta={"speed_rad_s": float(speed), "scenario": sc.name, "speed_rpm": rpm, rigid.RIGID_KEY: int(kr)},
        flanges=flanges,
    )
    k = len(names) - 2 * kr
    lm = operating.finish(sc, model, speed, lm, groups=[0] * kr + [1] * kr + [2] * k)
    fc_txt = f"{max_frequency_hz:.6g}".replace(".", "p")
    lm.name = f"{lm.name}_upto{fc_txt}Hz"
    lm.description = (
        f"{lm.description}. Reduced for co-simulation: {lm.nx} of {nx_full} states, eigenvalues up to "
        f"{max_frequency_hz:.6g} Hz kept, the faster ones' static contribution as feedthrough "
        "(modal truncation with static correction, from the sparse matrices); states are modal coordinates"
    )
    lm.meta = {
        **lm.meta,
        "reduced_from": ident_,
        "states_full": nx_full,
        "states_reduced": int(lm.nx),
        "max_frequency_hz": float(max_frequency_hz),
    }
    lm.validate()
    from bevelrotor.export.operating import reference_frequency
    from bevelrotor.export.reduce import errors_from_responses

    w = reference_frequency(lm)
    errs = errors_from_responses(lm.inputs, lm.outputs, full_response(model, speed, ins, final, w), response(lm, w), w)
    return lm, {"eigenvalues": lam, "reduced_error": errs}


def full_response(model, speed: float, inputs, final, omega: float) -> np.ndarray:
    """The full model's port frequency response H(j omega) (n_out, n_in) from one sparse complex
    solve of (K + j omega D - omega^2 M) Q = b (no state matrix)."""
    from bevelrotor.analysis import banded
    from bevelrotor.export.output_rows import input_matrix, output_rows

    red = model.reduced(speed)
    Dm = (red.Cs + red.Gs).tocsr()
    Z = (red.Ks + 1j * omega * Dm - omega**2 * red.Ms).tocsr()
    b = np.asarray((red.Ts.T @ input_matrix(model, inputs)).todense())
    Q = banded.factor(model, Z).solve(b.astype(complex))
    rows = output_rows(model, speed, inputs, final, "")
    return rows.Cq @ Q + 1j * omega * (rows.Cv @ Q) - omega**2 * (rows.Ca @ Q) + rows.Du


def response(lm: LinearModel, omega: float) -> np.ndarray:
    """H(j omega) = C (j omega I - A)^-1 B + D of a (small) dense model."""
    return lm.C @ linalg.solve(1j * omega * np.eye(lm.nx) - lm.A, lm.B) + lm.D

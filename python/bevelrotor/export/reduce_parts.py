"""Modal truncation of a model exported in parts (:mod:`bevelrotor.export.conservative`).

:func:`bevelrotor.export.reduce.truncate` hands a model over when one of its flexible parts is an
undamped (exactly skew) block: each part is truncated on its own, so the block structure, and
with it the exactly imaginary spectrum of the undamped parts, survives the reduction:

* a skew part by its orthogonal eigenbasis (:func:`~bevelrotor.export.conservative.skew_truncate`:
  kept pairs as exact [[0, mu], [-mu, 0]] blocks, the dropped ones' static contribution as
  feedthrough);
* a general part by the ordered real Schur form and the Sylvester decoupling of
  :func:`~bevelrotor.export.reduce.truncate`, in its nominal-scaled states.

The parts are decoupled in A exactly, so truncating them one by one is the same spectral
projection as truncating the whole flexible block (the dropped parts' static contributions add).
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError


def _general(A, B, C, x0, nom, wc):
    """(T11, B1, C1, D_static, z0) of one general part (scaled by its nominals)."""
    As = (A * nom[None, :]) / nom[:, None]
    Bs, Cs = B / nom[:, None], C * nom[None, :]
    T, Z, k = linalg.schur(As, output="real", sort=lambda re, im: np.hypot(re, im) <= wc)
    n = A.shape[0]
    if k == n:
        return T, Z.T @ Bs, Cs @ Z, np.zeros((C.shape[0], B.shape[1])), Z.T @ (x0 / nom)
    T11, T12, T22 = T[:k, :k], T[:k, k:], T[k:, k:]
    X = linalg.solve_sylvester(T11, -T22, -T12) if k else np.zeros((0, n - k))
    Bz, Cz = Z.T @ Bs, Cs @ Z
    B1, B2 = Bz[:k] - X @ Bz[k:], Bz[k:]
    C1, C2 = Cz[:, :k], Cz[:, :k] @ X + Cz[:, k:]
    x0s = Z.T @ (x0 / nom)
    return T11, B1, C1, -C2 @ linalg.solve(T22, B2), x0s[:k] - X @ x0s[k:]


def truncate_parts(lm, max_frequency_hz: float, wc: float, p: int, build):
    """The reduced model of a parted ``lm`` (module docstring); ``build`` makes the LinearModel
    (:func:`bevelrotor.export.reduce._reduced_model`)."""
    from bevelrotor.export.conservative import skew_truncate

    blocks, o = [], p
    Dr = lm.D.copy()
    for m, kind in lm.meta["flexible_parts"]:
        sl = slice(o, o + 2 * m)
        A, B, C, x0 = lm.A[sl, sl], lm.B[sl], lm.C[:, sl], lm.x0[sl]
        if kind == "skew" and np.array_equal(A, -A.T):
            T11, B1, C1, Dst, Z1 = skew_truncate(A, B, C, wc)
            z0 = Z1.T @ x0
        else:
            T11, B1, C1, Dst, z0 = _general(A, B, C, x0, lm.nominals[sl], wc)
        Dr = Dr + Dst
        blocks.append((T11, B1, C1, z0))
        o += 2 * m
    k = sum(b[0].shape[0] for b in blocks)
    if k == 0:
        raise BevelRotorError(
            f"--max-frequency {max_frequency_hz:g}: no flexible mode of {lm.name} is that slow "
            "(only rigid-body modes would be kept); raise the cut-off"
        )
    if k == lm.nx - p:
        raise BevelRotorError(
            f"--max-frequency {max_frequency_hz:g}: every mode of {lm.name} is below the cut-off; nothing to truncate"
        )
    T11 = linalg.block_diag(*[b[0] for b in blocks])
    B1 = np.vstack([b[1] for b in blocks])
    C1 = np.hstack([b[2] for b in blocks])
    z0 = np.concatenate([b[3] for b in blocks])
    red = build(lm, max_frequency_hz, p, T11, B1, C1, Dr, z0)
    red.meta["flexible_parts"] = None  # the reduced states are modal coordinates, not parts
    return red

"""Reduced models for co-simulation: modal truncation with a static correction.

A rotor FE model has modes far above anything a drivetrain co-simulation resolves (the paper
system: oscillatory modes up to ~4.6 kHz and overdamped oil-film roots up to ~70 kHz). They make
explicit solvers and explicit couplings unstable at practical steps. :func:`truncate` keeps the
eigenvalues with |lambda| <= 2 pi f_c and replaces the rest by their static contribution:

1. scale the states by their nominals (x = N xs), so the basis mixes O(1) numbers, and balance
   the flexible block (LAPACK's diagonal scaling by powers of 2, exact): without it an oil-film
   model's |A| ~ 4e10 limits the kept subspace to eps |A| / |lambda_kept| ~ 3e-8;
2. ordered real Schur form of N^-1 A N with the kept eigenvalues first, A_s = Z [[T11, T12],
   [0, T22]] Z^T, and the Sylvester equation T11 X - X T22 = -T12, which decouples the two
   invariant subspaces exactly (the spectral projection: the same result as modal truncation
   with left and right eigenvectors, without forming an eigenvector basis);
3. the reduced model is (T11, B1, C1, D - C2 T22^-1 B2): the truncated subsystem's DC gain
   (its residual flexibility) becomes feedthrough, so the static and low-frequency response is
   exact and the error grows like (omega / omega_truncated)^2 above it.

Rigid-body modes (lambda = 0) are always kept. The states of the reduced model are coordinates
of the kept invariant subspace (``z1..zk``), not physical DOFs: outputs stay physical.

:func:`explicit_steps` gives the largest stable step of forward Euler and classical RK4 for a
model (what a fixed-step master can use); :func:`coupling_step` the largest communication step
of an explicit (zero-order-hold) co-simulation coupling of one output to one input through a
gain, e.g. a viscous load u = -c y.
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

from bevelrotor import BevelRotorError
from bevelrotor.export.description import LinearModel
from bevelrotor.export.operating import default_experiment, state_nominals


def truncate(lm: LinearModel, max_frequency_hz: float) -> LinearModel:
    """Modal truncation of ``lm`` above ``max_frequency_hz`` [Hz] with static correction.

    Returns a new :class:`LinearModel` with the same ports, constants, source and flanges, new
    states, nominals and DefaultExperiment; ``meta`` records the full and reduced state counts.
    """
    if not (np.isfinite(max_frequency_hz) and max_frequency_hz > 0):
        raise BevelRotorError(f"--max-frequency {max_frequency_hz}: must be a frequency > 0 Hz")
    wc = 2 * np.pi * max_frequency_hz
    from bevelrotor.export.rigid import RIGID_KEY, rigid_count

    # a deflated model's rigid block (first 2 k states, exact integrators, decoupled from the rest
    # in A) is carried over unchanged: its zero eigenvalues stay exactly zero
    p = 2 * rigid_count(lm)
    nom = np.array(lm.nominals, dtype=float)
    if p < lm.nx:
        # and balanced (exact powers of 2): an oil-film model's |A| (~4e10: stiff films, ~70 kHz
        # overdamped roots) would otherwise perturb the kept eigenvalues (|lambda| ~ 3e3) by
        # eps |A|, 1e-6 of the weak cross-couplings' responses (tests/test_export_large.py)
        flex = (lm.A[p:, p:] * nom[None, p:]) / nom[p:, None]
        _, (dscale, _) = linalg.matrix_balance(flex, permute=False, separate=True)
        nom[p:] *= dscale
    As = (lm.A * nom[None, :]) / nom[:, None]
    Bs = lm.B / nom[:, None]
    Cs = lm.C * nom[None, :]
    if p and (np.any(As[:p, p:]) or np.any(As[p:, :p])):
        raise BevelRotorError(f"{lm.name}: meta {RIGID_KEY} = {p // 2}, but its rigid block is coupled in A")
    if any(kind == "skew" for _, kind in lm.meta.get("flexible_parts") or ()):
        from bevelrotor.export.reduce_parts import truncate_parts

        return truncate_parts(lm, max_frequency_hz, wc, p, _reduced_model)
    T, Z, k = linalg.schur(As[p:, p:], output="real", sort=lambda re, im: np.hypot(re, im) <= wc)
    n = lm.nx - p
    kept = linalg.eigvals(T[:k, :k]) if k else np.zeros(0)
    scale = np.abs(linalg.eigvals(As[p:, p:])).max()
    if k == 0 or np.all(np.abs(kept) <= 1e-6 * scale):
        raise BevelRotorError(
            f"--max-frequency {max_frequency_hz:g}: no flexible mode of {lm.name} is that slow "
            "(only rigid-body modes would be kept); raise the cut-off"
        )
    if k == n:
        raise BevelRotorError(
            f"--max-frequency {max_frequency_hz:g}: every mode of {lm.name} is below the "
            f"cut-off (fastest {np.abs(linalg.eigvals(lm.A)).max() / 2 / np.pi:.4g} Hz); "
            "nothing to truncate"
        )
    T11, T12, T22 = T[:k, :k], T[:k, k:], T[k:, k:]
    X = linalg.solve_sylvester(T11, -T22, -T12)
    # z = S^-1 Z^T xs with S = [[I, X], [0, I]]
    Bz = Z.T @ Bs[p:]
    B1 = Bz[:k] - X @ Bz[k:]
    B2 = Bz[k:]
    Cz = Cs[:, p:] @ Z
    C1 = Cz[:, :k]
    C2 = Cz[:, :k] @ X + Cz[:, k:]
    Dr = lm.D - C2 @ linalg.solve(T22, B2)
    x0s = Z.T @ (lm.x0[p:] / nom[p:])
    z0 = x0s[:k] - X @ x0s[k:]
    return _reduced_model(lm, max_frequency_hz, p, T11, B1, C1, Dr, z0)


def _reduced_model(lm, max_frequency_hz, p, T11, B1, C1, Dr, z0):
    """The reduced LinearModel: lm's rigid block (first p states) and the kept block T11."""
    k = T11.shape[0]
    # the rigid block in the original (unscaled) states, the flexible part in the scaled basis
    Ar = np.zeros((p + k, p + k))
    Ar[:p, :p] = lm.A[:p, :p]
    Ar[p:, p:] = T11
    Br_ = np.vstack([lm.B[:p], B1])
    Cr_ = np.hstack([lm.C[:, :p], C1])
    x0r = np.concatenate([lm.x0[:p], z0])
    rigid_names = tuple(lm.state_names[:p]) if p else ()
    fc_txt = f"{max_frequency_hz:.6g}".replace(".", "p")
    red = LinearModel(
        name=f"{lm.name}_upto{fc_txt}Hz",
        A=Ar,
        B=Br_,
        C=Cr_,
        D=Dr,
        inputs=lm.inputs,
        outputs=lm.outputs,
        x0=x0r,
        state_names=rigid_names + tuple(f"z{i + 1}" for i in range(k)),
        description=(
            f"{lm.description}. Reduced for co-simulation: {p + k} of {lm.nx} states, eigenvalues up to "
            f"{max_frequency_hz:.6g} Hz kept, the faster ones' static contribution as feedthrough "
            "(modal truncation with static correction); states are modal coordinates"
        ),
        meta={
            **lm.meta,
            "reduced_from": lm.name,
            "states_full": lm.nx,
            "states_reduced": int(p + k),
            "max_frequency_hz": float(max_frequency_hz),
            "flexible_parts": None,
        },
        constants=lm.constants,
        source=lm.source,
        flanges=lm.flanges,
    )
    red.nominals = state_nominals(red, [0] * (p // 2) + [1] * (p // 2) + [2] * k)
    red.default_experiment = default_experiment(red)
    red.validate()
    return red


_RK4 = np.array([1 / 24, 1 / 6, 1 / 2, 1.0, 1.0])  # R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24


def explicit_steps(A: np.ndarray) -> dict:
    """Largest stable fixed step [s] of forward Euler and classical RK4 on dx/dt = A x.

    Zero eigenvalues (rigid-body modes, exact zeros in an exported model: see
    :mod:`bevelrotor.export.rigid`) are marginal for every step and are left out; no tolerance
    decides which eigenvalues count: an eigenvalue on or right of the imaginary axis (an undamped
    mode, whose real part is +-1e-13 |lambda| in floating point, or a growing one) leaves forward
    Euler no stable step (0); RK4's region is scanned with |R(z)| <= 1 + 1e-12 (the rounding of
    the polynomial), so an undamped mode is inside it up to its imaginary-axis limit and a mode
    that grows faster than 1e-12 |lambda| leaves RK4 no step.
    """
    from bevelrotor.export.conservative import eigenvalues

    lam = eigenvalues(A)  # block by block: an undamped (skew) block's are exactly imaginary
    lam = lam[lam != 0]
    if lam.size == 0:
        return {"euler": np.inf, "rk4": np.inf, "euler_mode_hz": None, "euler_mode_damping_ratio": None}
    zeta = -lam.real / np.abs(lam)
    h_euler = 2 * zeta / np.abs(lam)
    k = int(np.argmin(h_euler))
    euler = max(float(h_euler[k]), 0.0)
    t = np.linspace(1e-4, 3.2, 6400)
    rk = np.inf
    for lv in lam:
        z = t * lv / abs(lv)
        R = np.abs(np.polyval(_RK4, z))
        bad = np.nonzero(R > 1 + 1e-12)[0]
        r = t[bad[0] - 1] if bad.size and bad[0] > 0 else (0.0 if bad.size else t[-1])
        rk = min(rk, r / abs(lv))
    # the mode that sets forward Euler's step, so a user sees when it is an undamped mode whose
    # round-off damping (1e-13) gives a step of 1e-17 s rather than a usable one
    return {
        "euler": euler,
        "rk4": float(rk),
        "euler_mode_hz": float(abs(lam[k]) / (2 * np.pi)),
        "euler_mode_damping_ratio": float(zeta[k]),
    }


def explicit_steps_text(st: dict) -> str:
    """One line of :func:`explicit_steps`: the two steps [s] and the mode that sets Euler's."""
    text = f"RK4 {st['rk4']:.3g} s, forward Euler "
    text += f"{st['euler']:.3g} s" if st["euler"] > 0 else "none (undamped modes)"
    if st.get("euler_mode_hz") is not None and 0 < st["euler"] < np.inf:
        text += f" (set by the {st['euler_mode_hz']:.4g} Hz mode, damping ratio {st['euler_mode_damping_ratio']:.2g})"
    return text


def zoh(A, B, h):
    """Exact zero-order-hold discretisation (Phi, Gamma) of (A, B) at step h [s]."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n] = A * h
    M[:n, n:] = B * h
    E = linalg.expm(M)
    return E[:n, :n], E[:n, n:]


def coupling_matrix(lm: LinearModel, input_name: str, output_name: str, gain: float, h: float):
    """Discrete closed loop of an explicit ZOH coupling u_k = -gain * y_k at step h [s]."""
    j, i = lm.input_index(input_name), lm.output_index(output_name)
    Phi, Gam = zoh(lm.A, lm.B[:, [j]], h)
    c, d = lm.C[i], lm.D[i, j]
    k = gain / (1.0 + gain * d)  # y_k = c x_k + d u_k  ->  u_k = -k c x_k
    return Phi - k * np.outer(Gam[:, 0], c)


def spectral_radius(M) -> float:
    return float(np.abs(linalg.eigvals(M)).max())


def coupling_step(
    lm: LinearModel, input_name: str, output_name: str, gain: float, h_min: float = 1e-7, h_max: float = 1e-1
) -> float:
    """Largest step [s] (within [h_min, h_max]) below which the explicit coupling is stable.

    Stable: spectral radius <= 1 + 1e-12. Rigid-body modes the coupling leaves free give the
    radius 1 exactly in an exported model (its rigid coordinates are exact integrators,
    :mod:`bevelrotor.export.rigid`); the 1e-12 is the rounding of the step's exponential only.
    (With round-off rigid eigenvalues a tolerance of 1e-6 was needed, and the 500 Hz paper model
    read as stable only up to 7e-3 s; it is stable to 0.1 s.) Scanned on a log grid of 60 points per
    decade from h_min, refined by bisection at the first unstable grid point.
    """

    def ok(h):
        return spectral_radius(coupling_matrix(lm, input_name, output_name, gain, h)) <= 1 + 1e-12

    grid = np.logspace(np.log10(h_min), np.log10(h_max), int(60 * np.log10(h_max / h_min)) + 1)
    if not ok(grid[0]):
        return 0.0
    prev = grid[0]
    for h in grid[1:]:
        if not ok(h):
            lo, hi = prev, h
            for _ in range(40):
                mid = np.sqrt(lo * hi)
                lo, hi = (mid, hi) if ok(mid) else (lo, mid)
            return float(lo)
        prev = h
    return float(h_max)


def port_errors(full: LinearModel, red: LinearModel, omega: float | None = None) -> dict:
    """Per input: the largest relative error of the reduced frequency response at ``omega``
    [rad/s] (default: the source frequency) over the outputs that respond to that input (at
    least 1e-6 of its largest output of the same unit)."""
    from bevelrotor.export.operating import reference_frequency

    w = reference_frequency(full) if omega is None else omega

    def H(lm):
        return lm.C @ linalg.solve(1j * w * np.eye(lm.nx) - lm.A, lm.B) + lm.D

    return errors_from_responses(full.inputs, full.outputs, H(full), H(red), w)


def errors_from_responses(inputs, outputs, Hf, Hr, w: float) -> dict:
    """:func:`port_errors` from the full and reduced responses Hf, Hr (n_out, n_in) at ``w`` [rad/s]."""
    out = {}
    units = np.array([p.unit for p in outputs])
    for j, p in enumerate(inputs):
        worst, name = 0.0, ""
        for u in set(units):
            sel = np.nonzero(units == u)[0]
            ref = np.abs(Hf[sel, j]).max()
            for i in sel:
                if ref > 0 and abs(Hf[i, j]) >= 1e-6 * ref:
                    e = abs(Hr[i, j] - Hf[i, j]) / abs(Hf[i, j])
                    if e > worst:
                        worst, name = float(e), outputs[i].name
        out[p.name] = {"input": p.name, "output": name, "max_rel_error": worst, "omega_rad_s": float(w)}
    return out


def suggest_cutoff(full: LinearModel, target: float = 1e-2) -> float | None:
    """Smallest cut-off [Hz] (at an eigenvalue magnitude) at which every port's error at the source
    frequency (:func:`port_errors`) is below ``target``; None if only the full model meets it.

    A port on a light end of a shaft (the paper's node 8) has a local mode far above the source
    frequency whose residual flexibility still matters for its *velocity*: a state-space model
    cannot carry the term j w F_res u (it would need the input's derivative), so that port needs
    its local mode kept. Bisection over the sorted eigenvalue magnitudes, one truncation each.
    """
    mags = np.unique(np.round(np.abs(linalg.eigvals(full.A)) / (2 * np.pi), 9))
    mags = mags[mags > 1e-6 * mags.max()]
    cands = [float(m) * (1 + 1e-9) for m in mags[:-1]]

    def ok(fc):
        try:
            errs = port_errors(full, truncate(full, fc))
        except BevelRotorError:
            return False
        return max(e["max_rel_error"] for e in errs.values()) < target

    lo, hi = 0, len(cands) - 1
    if not cands or not ok(cands[hi]):
        return None
    while lo < hi:
        mid = (lo + hi) // 2
        if ok(cands[mid]):
            hi = mid
        else:
            lo = mid + 1
    return cands[lo]

"""Model size an export accepts: a work estimate, checked before any matrix is built.

A full (unreduced) exported FMU / SSP / Modelica model carries the dense state-space matrices
(A is 2 n_r x 2 n_r): their construction, eigenvalues (nominals, DefaultExperiment, explicit
steps) and the generated C cost O(states^3) time and O(states^2) memory. :func:`dense_estimate`
is that cost, fitted on the 2-core CI machine under load (docs/limits.md gives the measurements);
:func:`check_export_size` refuses, in one line, an export whose estimate exceeds
:data:`TIME_BUDGET` or :data:`MEMORY_BUDGET`, and names the way out: ``--max-frequency HZ``,
which on a large model reduces from the sparse matrices (:mod:`bevelrotor.export.sparse_reduce`,
seconds, the full dense A is never built) -- with the cut-off that keeps about
:data:`SUGGESTED_STATES` states -- or ``BEVELROTOR_FORCE_SIZE=1`` to build it anyway.
"""

from __future__ import annotations

import os

import numpy as np

from bevelrotor import BevelRotorError

FORCE_ENV = "BEVELROTOR_FORCE_SIZE"
TIME_BUDGET = 600.0
"""Seconds an export may be estimated to take on default options (~10 minutes)."""
MEMORY_BUDGET = 4e9
"""Bytes an export may be estimated to need (~4 GB)."""
SECONDS_PER_STATE3 = 4e-8
"""Dense export time / states^3 [s]: twice the CPU time measured (docs/limits.md: 12.6 s at 608
states, 30.8 s at 1040, i.e. 8 s + 2e-8 states^3), for a 2-core machine shared with one other job."""
BASE_SECONDS = 16.0
BYTES_PER_STATE2 = 220.0
"""Peak memory / states^2 [bytes] (158 MB at 608 states, 314 MB at 1040: ~27 copies of A)."""
BASE_BYTES = 1e8
SUGGESTED_STATES = 200
"""States the suggested --max-frequency keeps (about)."""
FIXED_MAX_STATES = 800
"""Largest state count of what runs the full model beyond building it, not covered by
:func:`dense_estimate`: a speed-scheduled export (``--scheduled``, matrix exponentials per
speed-grid node), ``crosscheck`` and ``simulate`` of a scenario (FMU runs of every master);
608 states were measured."""
SPARSE_MAX_DOF = 6000
"""Reduced DOF up to which the sparse reduction (--max-frequency) is run on default options."""


def dense_estimate(states: int) -> tuple[float, float]:
    """Estimated time [s] and memory [bytes] of a full dense export of ``states`` states."""
    return BASE_SECONDS + SECONDS_PER_STATE3 * states**3, BASE_BYTES + BYTES_PER_STATE2 * states**2


def forced() -> bool:
    return os.environ.get(FORCE_ENV) == "1"


def _human(t: float, b: float) -> str:
    tt = f"{t:.0f} s" if t < 120 else (f"{t / 60:.0f} min" if t < 7200 else f"{t / 3600:.1f} h")
    return f"~{tt} and ~{b / 1e9:.1g} GB"


def suggest_max_frequency(model, speed: float, states: int = SUGGESTED_STATES) -> float | None:
    """A cut-off [Hz] that keeps about ``states`` states: the undamped frequency of the
    (states / 2)-th flexible mode of the symmetric part (K_s, M) (shift-invert Lanczos, seconds;
    damping, gyroscopics and overdamped film roots change the count by a few percent), rounded
    down to two digits. None when the model has fewer modes."""
    from scipy.sparse import linalg as sla

    from bevelrotor.analysis import banded

    red = model.reduced(speed)
    M, K = red.Ms, red.Ks
    n = M.shape[0]
    m = states // 2 + 8
    if m >= n - 2:
        return None
    dm, dk = M.diagonal(), np.abs(K.diagonal())
    kappa = float(np.max(dk[dm > 0] / dm[dm > 0])) if np.any(dm > 0) else 1.0
    s0 = 1e-9 * kappa
    Ks = ((K + K.T) * 0.5).tocsr()
    fac = banded.factor(model, (Ks + s0 * M).tocsr())
    op = sla.LinearOperator((n, n), matvec=lambda x: fac.solve(np.asarray(x).ravel()), dtype=float)
    w2 = sla.eigsh(Ks, k=m, M=M, sigma=-s0, OPinv=op, which="LM", tol=1e-8, return_eigenvectors=False)
    w2 = np.sort(w2[w2 > 1e-12 * kappa])
    if w2.size < states // 2:
        return None
    f = float(np.sqrt(w2[states // 2 - 1]) / (2 * np.pi))
    e = 10 ** np.floor(np.log10(f) - 1)
    return float(np.floor(f / e) * e)


def check_export_size(model, what: str = "export", speed: float | None = None) -> None:
    """Refuse (one line, before any dense matrix) a full export whose :func:`dense_estimate`
    exceeds the budgets, unless ``BEVELROTOR_FORCE_SIZE=1``."""
    n = 2 * model.n_reduced
    t, b = dense_estimate(n)
    if what != "export":
        if n > FIXED_MAX_STATES and not forced():
            raise BevelRotorError(
                f"{what}: the model has {model.n_reduced} reduced DOF ({n} states): {what} runs the full dense "
                f"state space, at most {FIXED_MAX_STATES} states: use fewer elements "
                f"(rotors.N.segments.M.elements); {FORCE_ENV}=1 forces it"
            )
        return
    if (t <= TIME_BUDGET and b <= MEMORY_BUDGET) or forced():
        return
    how = "use fewer elements (rotors.N.segments.M.elements)"
    if what == "export" and speed is not None and model.n_reduced <= SPARSE_MAX_DOF:
        fc = suggest_max_frequency(model, speed)
        if fc is not None:
            how = (
                f"reduce it: export --max-frequency {fc:g} keeps about {SUGGESTED_STATES} states "
                "(built from the sparse matrices in seconds)"
            )
        else:
            how = "reduce it with --max-frequency HZ (built from the sparse matrices)"
    raise BevelRotorError(
        f"{what}: the model has {model.n_reduced} reduced DOF ({n} states): its full dense state space is estimated at "
        f"{_human(t, b)} (more than ~10 min or 4 GB): {how}; {FORCE_ENV}=1 forces it"
    )


def check_sparse_size(model) -> None:
    """Refuse a --max-frequency (sparse) reduction of a model above :data:`SPARSE_MAX_DOF`."""
    n = model.n_reduced
    if n > SPARSE_MAX_DOF and not forced():
        raise BevelRotorError(
            f"export --max-frequency: the model has {n} reduced DOF, more than the {SPARSE_MAX_DOF} the sparse "
            f"reduction runs within ~10 minutes and ~4 GB: use fewer elements (rotors.N.segments.M.elements); "
            f"{FORCE_ENV}=1 forces it"
        )

"""The model an ``export`` writes: full, or reduced by ``--max-frequency`` (dense or sparse path).

Small models (up to ``system.DENSE_MAX`` reduced DOF) build the full dense state space and reduce
it with :func:`bevelrotor.export.reduce.truncate`; larger ones with a cut-off are reduced from
the sparse matrices (:mod:`bevelrotor.export.sparse_reduce`), the full dense A never built; a
large full export is refused by its work estimate (:mod:`bevelrotor.export.limits`).
"""

from __future__ import annotations

import numpy as np


def exported_model(sc, model, speed: float, fc: float | None, *, inputs=None, outputs=None, **pk):
    """(LinearModel, info) at rotor-1 speed ``speed`` [rad/s], reduced above ``fc`` [Hz] if given.

    ``info``: ``states_full``, and with a cut-off ``max_frequency_hz``, ``reduced_error`` (each
    port's error at the source frequency), ``cutoff_for_1_percent_hz`` (dense path, when a port is
    above 1 %) or ``reduction = "sparse"``; always ``fastest_eigenvalue_hz`` and
    ``explicit_step_s`` of the exported model.
    """
    from bevelrotor.export import reduce
    from bevelrotor.export.statespace import from_scenario

    if fc is not None and model.is_sparse and not pk.get("periodic"):  # from the sparse matrices: no dense A
        from bevelrotor.export.sparse_reduce import from_scenario_reduced

        lm, extra = from_scenario_reduced(sc, model, speed, fc, inputs=inputs, outputs=outputs)
        info = {"states_full": lm.meta["states_full"], "max_frequency_hz": float(fc), "reduction": "sparse"}
        info["reduced_error"] = extra["reduced_error"]
    else:
        lm = from_scenario(sc, model, speed, inputs=inputs, outputs=outputs, **pk)
        info = {"states_full": lm.nx}
    if fc is not None and "reduction" not in info:
        full = lm
        lm = reduce.truncate(full, fc)
        info["max_frequency_hz"] = float(fc)
        info["reduced_error"] = reduce.port_errors(full, lm)
        if max(e["max_rel_error"] for e in info["reduced_error"].values()) >= 1e-2:
            info["cutoff_for_1_percent_hz"] = reduce.suggest_cutoff(full)
    lam = np.linalg.eigvals(lm.A)
    info["fastest_eigenvalue_hz"] = float(np.abs(lam).max() / (2 * np.pi)) if lam.size else 0.0
    info["explicit_step_s"] = reduce.explicit_steps(lm.A)
    return lm, info

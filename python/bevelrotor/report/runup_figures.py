"""Run-up figure: amplitude envelope against rotor-1 speed, per bearing, the steady curve overlaid.

Same conventions as :mod:`bevelrotor.report.figures` (Figure without pyplot, fixed size, PNG/SVG, speeds
in rpm of rotor 1, lateral and axial mm, torsional rad). Critical speeds are marked as vertical
lines and the stability threshold, when given, as a shaded band above it.
"""

from __future__ import annotations

import numpy as np

from bevelrotor.report.figures import DPI, SIZES, FigureResult, amplitude_panel, save  # noqa: F401

RPM = np.pi / 30.0
SIZE = SIZES["runup"]


def runup_figure(
    result,
    path=None,
    *,
    steady=None,
    critical_rpm=(),
    threshold_rpm=None,
    title=None,
    bearing_names=None,
    formats=None,
    clearance=None,
    mesh=None,
) -> FigureResult:
    """Envelope of each output against speed for a :class:`~bevelrotor.analysis.runup.RunupResult`.

    Parameters
    ----------
    result : RunupResult
    steady : (speeds [rad/s], rows) optional
        The steady response (:func:`bevelrotor.analysis.runup.steady_curve`) to overlay.
    critical_rpm : sequence of float
        Critical speeds [rpm] to mark.
    threshold_rpm : float, optional
        Stability threshold [rpm]: speeds above it are shaded (the envelope there is self-excited).
    clearance : (gaps, limit), optional
        {node: static film gap [m] per envelope cycle} of the oil-film bearing nodes and the
        linearity limit: drawn on the lateral panels, speeds beyond the limit shaded red
        (:mod:`bevelrotor.report.clearance_figures`).
    mesh : dict, optional
        A periodic mesh's per-cycle envelope (``speed_rpm``, ``dte_m``, ``mesh_force_N``, as
        ``info["mesh"]["envelope"]`` of :func:`bevelrotor.analysis.mesh_runup.runup_result`): a fourth
        row with the dynamic transmission error and the mesh force.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=SIZE, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    nodes = result.nodes
    env = result.envelope
    axes = fig.subplots(3 + (mesh is not None), len(nodes), squeeze=False, sharex=True)
    rpm = np.asarray(env["speed"]) / RPM
    names = bearing_names or [f"node {n}" for n in nodes]
    kinds = [("lateral", 1e3, "lateral (mm)"), ("axial", 1e3, "axial (mm)"), ("torsional", 1.0, "torsional (rad)")]
    data = {
        "speed_rpm": rpm,
        "nodes": list(nodes),
        "envelope": {},
        "steady": None,
        "critical_rpm": list(critical_rpm),
        "threshold_rpm": threshold_rpm,
    }
    st_rpm = st = None
    if steady is not None:
        st_rpm = np.asarray(steady[0]) / RPM
        st = steady[1]
        data["steady"] = {"speed_rpm": st_rpm}
    for j, nd in enumerate(nodes):
        data["envelope"][nd] = {}
        for ki, (key, scale, ylabel) in enumerate(kinds):
            ax = axes[ki][j]
            v = np.asarray(env[nd][key]) * scale
            data["envelope"][nd][key] = v
            vv = np.where(v > 0, v, np.nan)
            if not np.all(np.isnan(vv)):
                ax.plot(rpm, vv, "-", color="#1f77b4", lw=1.0, label="run-up envelope")
            if st is not None:
                sv = np.array([row[j][key] for row in st]) * scale
                data["steady"].setdefault(nd, {})[key] = sv
                sv = np.where(sv > 0, sv, np.nan)
                if not np.all(np.isnan(sv)):
                    ax.plot(st_rpm, sv, "--", color="#d62728", lw=1.1, label="steady, eq. (16)")
            plotted = bool(ax.lines)
            if clearance is not None and ki == 0 and nd in clearance[0] and plotted:
                from bevelrotor.report.clearance_figures import draw_clearance

                gap_mm = np.asarray(clearance[0][nd]) * 1e3
                data.setdefault("clearance", {})[nd] = draw_clearance(ax, rpm, v, gap_mm, clearance[1], label=False)
            for c in critical_rpm:
                if rpm.size and rpm.min() <= c <= rpm.max():
                    ax.axvline(c, color="0.55", lw=0.7, ls=":")
            if threshold_rpm is not None and rpm.size and threshold_rpm < rpm.max():
                ax.axvspan(threshold_rpm, rpm.max(), color="#ff7f0e", alpha=0.08, lw=0)
            amplitude_panel(ax, ki, j, names[j], ylabel, "rotor-1 speed (rpm)", plotted=plotted)
    if mesh is not None:
        _mesh_row(axes[3], mesh, data)
    axes[0][0].legend(fontsize=8, loc="best")
    sub = "dotted: critical speeds" + ("; shaded: above the stability threshold" if threshold_rpm else "")
    if data.get("clearance"):
        sub += "; grey: static film gap, dashed: linear limit, red: linear film model out of range"
    fig.suptitle((title or "run-up: amplitude envelope against speed") + f"\n{sub}", fontsize=11)
    return FigureResult("runup", fig, data, save(fig, path, formats))


def _mesh_row(row, mesh, data):
    """DTE (half peak-to-peak per cycle, um) and the largest mesh force (N) against speed."""
    rpm = np.asarray(mesh["speed_rpm"])
    cols = [("dte_m", 1e6, "DTE (um, half p-p)"), ("mesh_force_N", 1.0, "mesh force (N, max)")]
    for j, ax in enumerate(row):
        if j >= len(cols):
            ax.set_axis_off()
            continue
        key, scale, label = cols[j]
        ax.plot(rpm, np.asarray(mesh[key]) * scale, "-", color="#2ca02c", lw=1.0)
        ax.set_ylabel(label)
        ax.set_xlabel("rotor-1 speed (rpm)")
        ax.grid(True, alpha=0.3)
    data["mesh"] = {k: np.asarray(mesh[k]) for k in ("speed_rpm", "dte_m", "mesh_force_N")}

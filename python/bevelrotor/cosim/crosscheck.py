"""Time domain against frequency domain for the torque of eq. (18), on every exported output.

Five numbers per output, all amplitudes of the steady response to M = M0 sin(n Omega t) on the
scenario's torque port at one speed:

* ``freq_domain``      eq. (16) from the core solver (:mod:`bevelrotor.analysis.harmonic`),
                       mapped to the output through the exported C, D (displacements directly);
* ``control_freqresp`` python-control's frequency response of the exported ``ss`` at n Omega;
* ``fmu_fmpy_cs``      the FMU under fmpy (co-simulation, exact matrix-exponential steps);
* ``fmu_libcosim``     the same FMU under libcosim;
* ``fmu_fmpy3_cs``     the FMI 3.0 FMU of the same model under fmpy (``FMU3Slave``, master
                       ``"fmpy3"``);
* ``modelica_rumoca``  the generated Modelica test wrapper simulated by rumoca.

Time-domain amplitudes come from a least-squares fit over the last whole periods
(:mod:`bevelrotor.cosim.steady`); runs start on the periodic orbit (see
:mod:`bevelrotor.cosim.runs` for why: the free torsional rigid-body mode). ``max_rel_error``
is the largest |A - A_freq| / A_freq over every method and every output whose amplitude is at
least 1e-3 of the largest output of its kind (lateral x/y, axial, torsional, angular velocity,
mesh force).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from bevelrotor import BevelRotorError
from bevelrotor.analysis import harmonic
from bevelrotor.cosim import runs, steady
from bevelrotor.export.statespace import from_scenario, steady_state_x0, to_control
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

RPM = np.pi / 30.0
METHODS = ("control_freqresp", "fmu_fmpy_cs", "fmu_libcosim", "modelica_rumoca")
#: every column the cross-check can fill (METHODS is what the command line prints today)
METHODS_ALL = METHODS + ("fmu_fmpy3_cs",)
MASTERS = ("fmpy", "libcosim", "rumoca", "fmpy3")


def kind_of(name: str) -> str:
    tail = name.rsplit("_", 1)[-1]
    return {
        "x": "lateral",
        "y": "lateral",
        "z": "axial",
        "theta": "torsional",
        "omega": "angular_velocity",
        "force": "mesh_force",
    }.get(tail, tail)


def excitation_input(sc, lm) -> str:
    """Name of the input the scenario's torque excitation acts on (``n<node>_torque``)."""
    from bevelrotor.export.statespace import _ident

    name = f"n{_ident(sc.excitations['torque']['node'])}_torque"
    lm.input_index(name)  # a clear error if the export has no such port
    return name


def frequency_domain(sc, model, lm, speed):
    """Complex output amplitudes from eq. (16): (y_c (p,), omega [rad/s], M0 [N m]).

    The torque acts on its own port (:func:`excitation_input`); every other input is zero.
    """
    tq = sc.excitations["torque"]
    exc = harmonic.torque(model, tq["node"], tq["amplitude"], tq["order"], speed)
    Z, red = harmonic.dynamic_matrix(model, speed, exc.omega)
    from scipy import linalg

    qr = linalg.solve(Z, red.T.T @ exc.Q)
    from bevelrotor.export.rigid import from_physical

    X = from_physical(lm, model, speed, np.r_[qr, 1j * exc.omega * qr])  # the exported model's states
    u = np.zeros(lm.nu, dtype=complex)
    u[lm.input_index(excitation_input(sc, lm))] = -1j * tq["amplitude"]
    return lm.C @ X + lm.D @ u, exc.omega, tq["amplitude"]


def crosscheck(
    scenario_path,
    speed_rpm: float,
    overrides=(),
    masters=("fmpy", "libcosim", "rumoca"),
    work_dir=None,
    periods: int = 6,
    fit_periods: int = 4,
    steps_per_period: int = 400,
    progress=None,
) -> dict:
    """Run the cross-check; returns the JSON-ready dict (see module doc) plus ``time_series``.

    ``masters`` is any subset of :data:`MASTERS` (``"fmpy3"``: the FMI 3.0 FMU under fmpy). The
    FMUs keep their built-in source but every runner switches it off and drives the input itself
    (see :mod:`bevelrotor.cosim.runs`).
    """
    from bevelrotor.export.fmu import build_fmu

    bad = [m for m in masters if m not in MASTERS]
    if bad:
        raise BevelRotorError(f"masters {bad[0]!r}: choose from {', '.join(MASTERS)}")
    sc = load_scenario(scenario_path, list(overrides))
    if "torque" not in sc.excitations:
        raise BevelRotorError("excitations.torque: the cross-check needs a torque excitation")
    model = RotorTrain(sc.train)
    speed = speed_rpm * RPM
    if speed <= 0:
        raise BevelRotorError(f"--speed {speed_rpm}: the cross-check needs a speed > 0 rpm")
    lm = from_scenario(sc, model, speed, what="crosscheck")
    yc, omega, M0 = frequency_domain(sc, model, lm, speed)
    u_name = excitation_input(sc, lm)
    x0 = steady_state_x0(lm, u_name, M0, omega)
    lm.x0 = x0
    x0_dict = dict(zip(lm.state_names, x0))
    sysc = to_control(lm)
    H = np.asarray(sysc(1j * omega)).reshape(lm.ny, lm.nu)[:, lm.input_index(u_name)]
    cols = {"freq_domain": np.abs(yc), "control_freqresp": np.abs(H) * M0}
    period = 2 * np.pi / omega
    h = period / steps_per_period
    h = round(h * 1e9) * 1e-9  # whole nanoseconds, so fmpy and libcosim take identical steps
    duration = round(periods * period / h) * h
    timing = {}
    series = None
    tmp = tempfile.TemporaryDirectory() if work_dir is None else None
    wd = Path(work_dir or tmp.name)
    wd.mkdir(parents=True, exist_ok=True)
    try:
        fmu_path = build_fmu(lm, wd / f"{lm.name}.fmu")
        if "fmpy" in masters:
            t0 = time.perf_counter()
            r = runs.fmpy_cs(fmu_path, u_name, M0, omega, duration, h, x0_dict)
            timing["fmu_fmpy_cs_s"] = time.perf_counter() - t0
            a = steady.amplitudes(r, omega, fit_periods)
            cols["fmu_fmpy_cs"] = np.array([a[p.name] for p in lm.outputs])
            series = {"t": r.t.tolist(), "outputs": {k: v.tolist() for k, v in r.outputs.items()}}
            if progress:
                progress()
        if "libcosim" in masters:
            t0 = time.perf_counter()
            r = runs.libcosim(fmu_path, u_name, M0, omega, duration, h, x0_dict)
            timing["fmu_libcosim_s"] = time.perf_counter() - t0
            a = steady.amplitudes(r, omega, fit_periods)
            cols["fmu_libcosim"] = np.array([a[p.name] for p in lm.outputs])
            if progress:
                progress()
        if "fmpy3" in masters:
            t0 = time.perf_counter()
            fmu3 = build_fmu(lm, wd / f"{lm.name}_fmi3.fmu", fmi_version=3)
            r = runs.fmpy3_cs(fmu3, u_name, M0, omega, duration, h, x0_dict)
            timing["fmu_fmpy3_cs_s"] = time.perf_counter() - t0
            a = steady.amplitudes(r, omega, fit_periods)
            cols["fmu_fmpy3_cs"] = np.array([a[p.name] for p in lm.outputs])
            if progress:
                progress()
        if "rumoca" in masters:
            from bevelrotor.cosim.rumoca_run import simulate_modelica
            from bevelrotor.export.modelica import write_modelica

            t0 = time.perf_counter()
            paths = write_modelica(lm, wd / "modelica", excitation_input=u_name, amplitude=M0, omega=omega)
            tt, ys = simulate_modelica(paths, f"{lm.name}_Test", duration, h)
            timing["modelica_rumoca_s"] = time.perf_counter() - t0
            r = runs.Run(np.asarray(tt), {k: np.asarray(v) for k, v in ys.items()}, "rumoca")
            a = steady.amplitudes(r, omega, fit_periods)
            cols["modelica_rumoca"] = np.array([a.get(p.name, np.nan) for p in lm.outputs])
            if progress:
                progress()
    finally:
        if tmp is not None:
            tmp.cleanup()
    names = [p.name for p in lm.outputs]
    kinds = [kind_of(n) for n in names]
    ref = cols["freq_domain"]
    biggest = {k: max(ref[i] for i in range(len(names)) if kinds[i] == k) for k in set(kinds)}
    max_err = 0.0
    worst = None
    outputs = []
    for i, n in enumerate(names):
        row = {"name": n, "kind": kinds[i]}
        for c in ("freq_domain", *METHODS_ALL):
            row[c] = float(cols[c][i]) if c in cols else None
        counted = ref[i] >= 1e-3 * biggest[kinds[i]] and ref[i] > 0
        row["counted"] = bool(counted)
        if counted:
            for c in METHODS_ALL:
                if c in cols:
                    e = abs(cols[c][i] - ref[i]) / ref[i]
                    if not np.isfinite(e):
                        e = np.inf
                    if e > max_err:
                        max_err, worst = e, (n, c)
        outputs.append(row)
    return {
        "scenario": sc.name,
        "speed_rpm": float(speed_rpm),
        "excitation": {"input": u_name, "amplitude_Nm": float(M0), "omega_rad_s": float(omega)},
        "step_s": h,
        "duration_s": duration,
        "outputs": outputs,
        "max_rel_error": float(max_err),
        "worst": None if worst is None else {"output": worst[0], "method": worst[1]},
        "timing": timing,
        "time_series": series,
    }

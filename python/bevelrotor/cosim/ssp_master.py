"""The project's own master for any ``.ssp`` of FMI 2.0 Co-Simulation FMUs: libcosim's scheme in fmpy.

:func:`run_ssp` loads the package (:func:`bevelrotor.export.ssp.read_ssd`: components, connections,
parameter sets, DefaultExperiment), instantiates every FMU with fmpy (``FMU2Slave``) and runs the
fixed-step **Jacobi** scheme of libcosim's ``fixed_step_algorithm`` (see
:mod:`bevelrotor.cosim.system`):

* initialisation: the parameter-set values are set after instantiation (before
  ``enterInitializationMode``: they are parameters or inputs), then N rounds (N = number of
  components) of reading every output and setting the connected inputs in initialisation mode,
  ``exitInitializationMode``, and one more round;
* each macro step: every FMU steps from t_k to t_k + h with the inputs it holds; then all outputs
  are read, recorded and transferred to the connected inputs.

So a component without states but with direct feedthrough (the bearing FMU) answers with the
outputs of the inputs it held during the step, as in libcosim. Unlike
:func:`bevelrotor.cosim.system.simulate_jacobi` nothing here needs the components' matrices: it
runs the FMUs themselves, nonlinear ones included.
"""

from __future__ import annotations

import math
import shutil
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from bevelrotor import BevelRotorError
from bevelrotor.cosim.system import SystemRun, _check
from bevelrotor.export.ssp import read_ssd


def run_ssp(ssp_path, *, step: float | None = None, stop: float | None = None) -> SystemRun:
    """Run an ``.ssp`` package with fmpy in libcosim's Jacobi scheme (module docstring).

    Returns every real output of every component at t_0 .. t_N (t_0: after initialisation).
    """
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    ssp_path = Path(ssp_path)
    if not ssp_path.exists():
        raise BevelRotorError(f"{ssp_path}: no such SSP package")
    info = read_ssd(ssp_path)
    de = info["default_experiment"]
    start = float(de.get("start", 0.0))
    step = float(step if step is not None else de.get("step", math.nan))
    stop = float(stop if stop is not None else de.get("stop", math.nan))
    nsteps = _check(step, stop, start)
    tmp = tempfile.mkdtemp(prefix="bevelrotor_sspm_")
    slaves, names = {}, list(info["components"])
    try:
        with zipfile.ZipFile(ssp_path) as zf:
            zf.extractall(tmp)
        vr, outs = {}, {}
        for inst in names:
            c = info["components"][inst]
            fmu = str(Path(tmp) / c["source"])
            md = read_model_description(fmu)
            vr[inst] = {v.name: v.valueReference for v in md.modelVariables}
            outs[inst] = [v.name for v in md.modelVariables if v.causality == "output"]
            s = FMU2Slave(
                guid=md.guid,
                unzipDirectory=extract(fmu, unzipdir=str(Path(tmp) / f"_{inst}")),
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName=inst,
            )
            s.instantiate()
            s.setupExperiment(startTime=start)
            for n, v in info["parameters"].get(inst, {}).items():
                if isinstance(v, bool):
                    s.setBoolean([vr[inst][n]], [v])
                else:
                    s.setReal([vr[inst][n]], [float(v)])
            slaves[inst] = s
        conns = [
            (c.start_element, vr[c.start_element][c.start_connector], c.end_element, vr[c.end_element][c.end_connector])
            for c in info["connections"]
        ]

        def read():
            return {
                i: np.array(slaves[i].getReal([vr[i][n] for n in outs[i]])) if outs[i] else np.zeros(0) for i in names
            }

        def transfer():
            vals = {(a, ra): slaves[a].getReal([ra])[0] for a, ra, _, _ in conns}
            for a, ra, b, rb in conns:
                slaves[b].setReal([rb], [vals[(a, ra)]])

        for s in slaves.values():
            s.enterInitializationMode()
        for _ in range(len(names)):
            transfer()
        for s in slaves.values():
            s.exitInitializationMode()
        transfer()
        Y = {i: np.empty((nsteps + 1, len(outs[i]))) for i in names}
        y = read()
        for i in names:
            Y[i][0] = y[i]
        for k in range(nsteps):
            t = start + k * step
            for i in names:
                try:  # fmpy raises on an error status (e.g. a journal leaving the clearance)
                    slaves[i].doStep(currentCommunicationPoint=t, communicationStepSize=step)
                except Exception as e:
                    raise BevelRotorError(
                        f"{i}: doStep failed at t = {t:.6g} s ({' '.join(str(e).split())[:160]})"
                    ) from None
            y = read()
            for i in names:
                Y[i][k + 1] = y[i]
            transfer()
    finally:
        for s in slaves.values():
            try:
                s.terminate()
                s.freeInstance()
            except Exception:  # an FMU that already failed: nothing to release
                pass
        shutil.rmtree(tmp, ignore_errors=True)
    outputs = {i: {n: Y[i][:, j] for j, n in enumerate(outs[i])} for i in names}
    return SystemRun(start + np.arange(nsteps + 1) * step, outputs, "fmpy-jacobi")

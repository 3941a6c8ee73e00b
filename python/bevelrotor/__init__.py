"""bevelrotor: coupled axial-lateral-torsional dynamics of bevel-geared rotor-bearing trains."""

import os as _os

# The matrices here are small (tens to a few hundred DOF): a multi-threaded BLAS spends more time
# waking threads than computing (measured 8x slower on 2 cores for the paper's 94-state eigen-
# solves). Default to one thread unless the user chose otherwise; effective when bevelrotor is
# imported before numpy (the CLI and the tests do).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")

__version__ = "0.1.0"


class BevelRotorError(ValueError):
    """A user-facing error: bad input, named key, one line. The CLI prints it and exits 2."""

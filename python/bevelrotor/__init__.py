"""bevelrotor: coupled axial-lateral-torsional dynamics of bevel-geared rotor-bearing trains."""

__version__ = "0.1.0"


class BevelRotorError(ValueError):
    """A user-facing error: bad input, named key, one line. The CLI prints it and exits 2."""

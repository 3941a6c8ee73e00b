"""Rigid disk / gear body lumped at a node (6 DOF: x, y, z, phi, psi, theta).

Gyroscopic sign: see :mod:`bevelrotor.elements.shaft` (G[phi, psi] = +Jp per unit speed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bevelrotor.elements.shaft import PHI, PSI


@dataclass
class RigidDisk:
    """Rigid disk or gear body lumped at a node.

    Parameters
    ----------
    mass : float  [kg]
    Jd : float  diametral moment of inertia [kg m^2]
    Jp : float  polar moment of inertia [kg m^2]
    """

    mass: float
    Jd: float
    Jp: float

    def mass_matrix(self) -> np.ndarray:
        """6x6 node mass matrix."""
        return np.diag([self.mass, self.mass, self.mass, self.Jd, self.Jd, self.Jp])

    def gyroscopic(self) -> np.ndarray:
        """6x6 gyroscopic matrix per unit spin speed: G[phi, psi] = Jp, G[psi, phi] = -Jp."""
        G = np.zeros((6, 6))
        G[PHI, PSI] = self.Jp
        G[PSI, PHI] = -self.Jp
        return G

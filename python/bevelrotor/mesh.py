"""Gear-mesh geometry: the line-of-action coefficients of the paper's eqs. (1)-(6).

The kinematic constraint of a rigid mesh (no tooth deformation, contact at mid-face width) is

    a1 x1 + b1 y1 + c1 z1 + d1 theta1 = a2 x2 + b2 y2 + c2 z2 + d2 theta2          (5)

in each gear's own rotor frame. It is *derived* here rather than transcribed: the gear-centre
displacement (x, y, z) is turned by the spiral rotation (3) about x by beta_i and the cone
rotation (2) about y by delta_i into the virtual cylindrical gear's frame (x_e, y_e, z_e), and
projected on the line of action of the virtual spur pair, eq. (1):
x_e sin(alpha) + y_e cos(alpha) + r_b theta. With beta_i = (beta, -beta) and
delta_i = (delta1, -delta2) this reproduces eq. (6) exactly; the test suite checks both.

Hand convention: ``hand = "left"`` (gear 1 left-handed, the paper's Figure 2(b)) gives
beta_1 = +beta, beta_2 = -beta; ``"right"`` swaps the signs. Spur/helical gears on parallel
shafts are delta1 = delta2 = 0 (beta = helix angle); beta = delta = 0 gives eq. (1) itself.

Kinematics: with theta_i positive about each rotor's own +z, eq. (5) with all translations zero
gives d1 theta1 = d2 theta2, so the driven rotor turns at Omega2 = Omega1 * r_b1 / r_b2 about its
own +z (the physical sense of rotation is carried by the choice of the local frames).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def projection(alpha: float, beta_i: float, delta_i: float) -> np.ndarray:
    """Line-of-action row (a, b, c) of one gear, from the coordinate transforms (2)-(3).

    Parameters
    ----------
    alpha : float
        Pressure angle [rad].
    beta_i : float
        Signed mid-spiral angle of this gear [rad].
    delta_i : float
        Signed pitch cone angle of this gear [rad].

    Returns
    -------
    ndarray (3,)
        (a, b, c) such that x_e sin(alpha) + y_e cos(alpha) = a x + b y + c z.
    """
    cd, sd = np.cos(delta_i), np.sin(delta_i)
    cb, sb = np.cos(beta_i), np.sin(beta_i)
    R_delta = np.array([[cd, 0.0, sd], [0.0, 1.0, 0.0], [-sd, 0.0, cd]])  # eq. (2)
    R_beta = np.array([[1.0, 0.0, 0.0], [0.0, cb, -sb], [0.0, sb, cb]])  # eq. (3)
    los = np.array([np.sin(alpha), np.cos(alpha), 0.0])  # eq. (1): x_e sin a + y_e cos a
    return los @ R_delta @ R_beta


@dataclass(frozen=True)
class MeshGeometry:
    """Geometry of one bevel (or parallel-axis) gear pair.

    Parameters
    ----------
    alpha : float
        Pressure angle [rad].
    beta : float
        Mid-spiral angle [rad] (helix angle for parallel axes), >= 0.
    delta1, delta2 : float
        Pitch cone angles [rad], >= 0; 0 for parallel axes.
    rb1, rb2 : float
        Base radii r_b1, r_b2 [m].
    hand : str
        Hand of gear 1, "left" (beta_1 = +beta) or "right" (beta_1 = -beta).
    """

    alpha: float
    beta: float
    delta1: float
    delta2: float
    rb1: float
    rb2: float
    hand: str = "left"
    explicit: tuple | None = None  # (a1, b1, c1, d1, a2, b2, c2, d2) given directly

    @property
    def signed_spiral(self) -> tuple[float, float]:
        """(beta_1, beta_2) [rad]."""
        s = 1.0 if self.hand == "left" else -1.0
        return s * self.beta, -s * self.beta

    def coefficients(self) -> dict[str, float]:
        """a1, b1, c1, d1, a2, b2, c2, d2 of eq. (5) [-, -, -, m]."""
        if self.explicit is not None:
            return dict(zip(("a1", "b1", "c1", "d1", "a2", "b2", "c2", "d2"), map(float, self.explicit)))
        b1s, b2s = self.signed_spiral
        a1, b1, c1 = projection(self.alpha, b1s, self.delta1)
        a2, b2, c2 = projection(self.alpha, b2s, -self.delta2)
        return dict(a1=a1, b1=b1, c1=c1, d1=self.rb1, a2=a2, b2=b2, c2=c2, d2=self.rb2)

    def paper_coefficients(self) -> dict[str, float]:
        """Eq. (6) as printed (left hand), for cross-checking :meth:`coefficients`."""
        a, b, d1, d2 = self.alpha, self.beta, self.delta1, self.delta2
        sa, ca, sb, cb = np.sin(a), np.cos(a), np.sin(b), np.cos(b)
        return dict(
            a1=sa * np.cos(d1),
            b1=ca * cb + sa * sb * np.sin(d1),
            c1=-(ca * sb - sa * cb * np.sin(d1)),
            d1=self.rb1,
            a2=sa * np.cos(d2),
            b2=ca * cb + sa * sb * np.sin(d2),
            c2=ca * sb - sa * cb * np.sin(d2),
            d2=self.rb2,
        )

    def line_of_action(self) -> np.ndarray:
        """8-vector v over (x1, y1, z1, theta1, x2, y2, z2, theta2) with v . q = 0 the constraint.

        Also the direction of the penalty (finite mesh stiffness) spring: K_mesh = k_m v v^T,
        and v . q is the relative displacement along the line of action (the dynamic mesh
        deflection) [m].
        """
        c = self.coefficients()
        return np.array([c["a1"], c["b1"], c["c1"], c["d1"], -c["a2"], -c["b2"], -c["c2"], -c["d2"]])

    @property
    def ratio(self) -> float:
        """Speed ratio Omega2 / Omega1 = d1 / d2 = r_b1 / r_b2 [-]."""
        c = self.coefficients()
        return c["d1"] / c["d2"]

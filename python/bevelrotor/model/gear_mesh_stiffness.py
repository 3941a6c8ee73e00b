"""Mesh stiffness from the tooth geometry: ISO 6336-1 (cylindrical) and ISO 10300 virtual gears (bevel).

Cylindrical pairs (spur, helical; external only), ISO 6336-1:2006 clause 9, method B:

* transverse pressure angle tan(alpha_t) = tan(alpha_n) / cos(beta), base helix angle
  tan(beta_b) = tan(beta) cos(alpha_t), working pressure angle from the profile shifts,
  inv(alpha_wt) = inv(alpha_t) + 2 tan(alpha_n) (x1 + x2) / (z1 + z2), centre distance
  a_w = a cos(alpha_t) / cos(alpha_wt), tip radii r_a = r + m_n (h_a* + x) (no tip shortening);
* transverse contact ratio eps_alpha = (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2)
  - a_w sin(alpha_wt)) / p_bt, p_bt = pi m_t cos(alpha_t); overlap ratio
  eps_beta = b sin(beta) / (pi m_n);
* theoretical single stiffness c'_th = 1 / q', q' = C1 + C2/zn1 + C3/zn2 + C4 x1 + C5 x1/zn1
  + C6 x2 + C7 x2/zn2 + C8 x1^2 + C9 x2^2 [mm um / N], zn = z / (cos^2(beta_b) cos(beta)) (the
  coefficients C1..C9 of ISO 6336-1 table 8, :data:`ISO_Q`; the virtual number of teeth as
  ISO/TR 6336-30 example 1 evaluates it, tests/test_gear_mesh_iso_example.py);
* single stiffness c' = c'_th C_M C_R C_B cos(beta) (E_eq / E_steel): C_M = 0.8 (theoretical to
  measured), C_R gear-blank factor (1: solid), basic-rack factor
  C_B = (1 + 0.5 (1.2 - h_fP/m_n)) (1 - 0.02 (20 - alpha_n[deg])), E_eq = 2 E1 E2 / (E1 + E2),
  E_steel = 206 GPa. The specific load is assumed >= 100 N/mm (ISO's full-stiffness range: no
  load factor);
* mesh stiffness (mean over a mesh period) c_gamma_alpha = c' (0.75 eps_alpha + 0.25).

c' and c_gamma are stiffness per unit face width in the transverse plane along the base tangent
(the load F_t / b, the deflection along the transverse line of action): k_t = c b [N/m] acts on
the transverse deflection r_b1 theta1 - r_b2 theta2 (+ translations). :func:`line_of_action`
converts to bevelrotor's line-of-action vector (module :mod:`bevelrotor.mesh`): the bevel model's
torsional arm is r_b (transverse, k = k_t); the parallel-axis model's is r_b cos(beta_b) (the
tooth normal), so k_n = k_t / cos^2(beta_b).

The variation over one mesh period (ISO gives only c' and the mean c_gamma). The contact lines
in the field of action (length g_alpha = eps_alpha p_bt in the profile direction, b across the
face, inclined at beta_b) move by one base pitch per mesh period; L(tau) is the length of all
contact lines inside the field, projected on the face width (so L = n b for spur gears with n
pairs in contact). The model

    k(tau) = c' (0.75 L(tau) + 0.25 b),     tau = z1 phi1 the mesh angle,

has the mean c' b (0.75 eps_alpha + 0.25) = c_gamma_alpha b for every eps_alpha, eps_beta: ISO's
mean is reproduced exactly, and a spur pair with 1 < eps_alpha < 2 is the square wave with one
pair at c' b (ISO: c' is the single-pair stiffness) and two pairs at 1.75 c' b. Its Fourier
coefficients are closed-form (:func:`contact_length_fourier`, derived by integrating the
periodised indicator of the field over the face width):

    L_m = b (1 - exp(-2 pi i m eps_alpha)) / (2 pi i m) exp(-i pi m eps_beta) sinc(m eps_beta),

|L_m| = b |sin(pi m eps_alpha)| |sinc(m eps_beta)| / (pi m): harmonic m vanishes for integer
m eps_alpha or m eps_beta (the classical result for helical gears). tau = 0 is a contact line
entering the field at the front face.

Bevel pairs (ISO 10300-1:2014 virtual cylindrical gears, method-B-like): from the outer transverse
module m_et (or the mean normal module m_mn), the face width b, the pitch cone angles delta_i and
the mean spiral angle beta_m: R_e = m_et z1 / (2 sin delta1), R_m = R_e - b/2,
m_mn = m_et (R_m / R_e) cos(beta_m); the virtual cylindrical gears have z_v = z / cos(delta),
helix angle beta_m, normal module m_mn and the mean addendum m_mn (h_a* + x_hm); the cylindrical
formulae above then give eps_valpha, eps_vbeta, c' and c_gamma, with the stiffness acting on the
effective face width b_eff = 0.85 b (ISO 10300's default contact-pattern width).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: ISO 6336-1 table 8: C1..C9 of the flexibility q' [mm um / N].
ISO_Q = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)
E_STEEL = 206e9  #: ISO 6336-1 reference modulus [Pa]
C_M = 0.8  #: ISO 6336-1 theoretical-to-measured correction factor
ISO_UNIT = 1e9  #: 1 N/(mm um) in N/m^2


class GeometryError(ValueError):
    """A tooth-geometry input out of range; ``key`` names it."""

    def __init__(self, key: str, reason: str):
        super().__init__(f"{key}: {reason}")
        self.key, self.reason = key, reason


def involute(a: float) -> float:
    return math.tan(a) - a


def inverse_involute(v: float) -> float:
    """alpha with inv(alpha) = v (Newton from Cheng's start) [rad]."""
    a = (3.0 * v) ** (1.0 / 3.0) if v > 0 else 1e-6
    for _ in range(50):
        f = math.tan(a) - a - v
        d = math.tan(a) ** 2
        step = f / d
        a -= step
        if abs(step) < 1e-15:
            break
    return a


@dataclass(frozen=True)
class CylindricalPair:
    """An external spur/helical pair (also the virtual pair of a bevel set).

    Parameters
    ----------
    z1, z2 : float
        Tooth numbers (virtual numbers of a bevel set need not be integers) [-].
    module : float
        Normal module m_n [m].
    face_width : float
        Face width b used for the overlap ratio [m].
    alpha_n : float
        Normal pressure angle [rad].
    beta : float
        Helix angle at the reference cylinder [rad].
    x1, x2 : float
        Profile shift coefficients [-].
    addendum, dedendum : float
        h_a* and h_fP/m_n of the basic rack [-] (1, 1.25: ISO 53 profile A).
    E1, E2 : float
        Young's moduli [Pa].
    blank_factor : float
        C_R (1: solid blanks).
    stiffness_width : float or None
        Face width the stiffness acts on [m] (None: ``face_width``; bevel: b_eff).
    """

    z1: float
    z2: float
    module: float
    face_width: float
    alpha_n: float
    beta: float = 0.0
    x1: float = 0.0
    x2: float = 0.0
    addendum: float = 1.0
    dedendum: float = 1.25
    E1: float = E_STEEL
    E2: float = E_STEEL
    blank_factor: float = 1.0
    stiffness_width: float | None = None

    def __post_init__(self):
        for key in ("z1", "z2", "module", "face_width", "E1", "E2", "blank_factor"):
            v = getattr(self, key)
            if not (np.isfinite(v) and v > 0):
                raise GeometryError(key, f"must be > 0 (got {v!r})")
        if not 0 < self.alpha_n < math.pi / 2:
            raise GeometryError("alpha_n", f"must be in (0, 90) deg (got {math.degrees(self.alpha_n):g})")
        if not 0 <= self.beta < math.pi / 2:
            raise GeometryError("beta", f"must be in [0, 90) deg (got {math.degrees(self.beta):g})")

    # -------------------------------------------------------------- geometry
    @property
    def alpha_t(self) -> float:
        return math.atan(math.tan(self.alpha_n) / math.cos(self.beta))

    @property
    def beta_b(self) -> float:
        return math.atan(math.tan(self.beta) * math.cos(self.alpha_t))

    @property
    def transverse_module(self) -> float:
        return self.module / math.cos(self.beta)

    @property
    def radii(self) -> dict:
        """Reference r, base r_b and tip r_a radii of both gears [m]."""
        mt, mn = self.transverse_module, self.module
        r1, r2 = mt * self.z1 / 2, mt * self.z2 / 2
        ca = math.cos(self.alpha_t)
        return {
            "r1": r1,
            "r2": r2,
            "rb1": r1 * ca,
            "rb2": r2 * ca,
            "ra1": r1 + mn * (self.addendum + self.x1),
            "ra2": r2 + mn * (self.addendum + self.x2),
        }

    @property
    def working_pressure_angle(self) -> float:
        inv = involute(self.alpha_t) + 2 * math.tan(self.alpha_n) * (self.x1 + self.x2) / (self.z1 + self.z2)
        return inverse_involute(inv)

    @property
    def centre_distance(self) -> float:
        a0 = self.transverse_module * (self.z1 + self.z2) / 2
        return a0 * math.cos(self.alpha_t) / math.cos(self.working_pressure_angle)

    @property
    def base_pitch(self) -> float:
        """Transverse base pitch p_bt [m]."""
        return math.pi * self.transverse_module * math.cos(self.alpha_t)

    @property
    def contact_ratios(self) -> dict:
        """eps_alpha, eps_beta, eps_gamma [-] and the length of the path of contact g_alpha [m]."""
        r = self.radii
        awt = self.working_pressure_angle
        g1 = math.sqrt(r["ra1"] ** 2 - r["rb1"] ** 2)
        g2 = math.sqrt(r["ra2"] ** 2 - r["rb2"] ** 2)
        t = self.centre_distance * math.sin(awt)
        if g1 > t or g2 > t:
            which = "1" if g2 > t else "2"  # gear 2's tip reaches below gear 1's base-circle tangent point
            raise GeometryError(
                f"x{which}",
                "the path of contact runs past the interference point (the tip of "
                f"the mate cuts below the base circle of gear {which}): increase x{which}",
            )
        g = g1 + g2 - t
        ea = g / self.base_pitch
        eb = self.face_width * math.sin(self.beta) / (math.pi * self.module)
        return {"eps_alpha": ea, "eps_beta": eb, "eps_gamma": ea + eb, "g_alpha": g}

    # -------------------------------------------------------------- ISO 6336-1 stiffness
    @property
    def virtual_teeth(self) -> tuple[float, float]:
        """zn = z / (cos^2(beta_b) cos(beta)): ISO 6336's virtual number of teeth (the value
        ISO/TR 6336-30 example 1 uses in q'; z / cos^3(beta) is its usual approximation)."""
        c = math.cos(self.beta_b) ** 2 * math.cos(self.beta)
        return self.z1 / c, self.z2 / c

    @property
    def flexibility(self) -> float:
        """q' [mm um / N] (ISO 6336-1 eq. for the minimum flexibility of a tooth pair)."""
        n1, n2 = self.virtual_teeth
        return iso_flexibility(n1, n2, self.x1, self.x2)

    @property
    def basic_rack_factor(self) -> float:
        return (1 + 0.5 * (1.2 - self.dedendum)) * (1 - 0.02 * (20.0 - math.degrees(self.alpha_n)))

    @property
    def single_stiffness(self) -> float:
        """c' [N/m^2] (per metre face width)."""
        e_eq = 2 * self.E1 * self.E2 / (self.E1 + self.E2)
        c_th = 1.0 / self.flexibility
        return c_th * C_M * self.blank_factor * self.basic_rack_factor * math.cos(self.beta) * e_eq / E_STEEL * ISO_UNIT

    @property
    def mesh_stiffness_per_width(self) -> float:
        """c_gamma_alpha [N/m^2]."""
        return self.single_stiffness * (0.75 * self.contact_ratios["eps_alpha"] + 0.25)

    @property
    def width(self) -> float:
        return self.face_width if self.stiffness_width is None else self.stiffness_width

    def check(self):
        """Raise :class:`GeometryError` for a contact ratio below 1."""
        ea = self.contact_ratios["eps_alpha"]
        if ea < 1.0:
            raise GeometryError(
                "eps_alpha",
                f"transverse contact ratio {ea:.4g} < 1: the teeth lose contact "
                "between pairs (more teeth, a larger addendum or a smaller pressure angle)",
            )
        return self

    # -------------------------------------------------------------- variation over a mesh period
    def stiffness_fourier(self, harmonics: int) -> np.ndarray:
        """Complex Fourier coefficients k_m, m = 0..harmonics, of k(tau) [N/m] (transverse):
        k(tau) = k_0 + 2 Re sum_{m>=1} k_m exp(i m tau)."""
        cr = self.contact_ratios
        L = contact_length_fourier(cr["eps_alpha"], cr["eps_beta"], harmonics)
        cp = self.single_stiffness * self.width
        k = 0.75 * cp * L  # L per unit face width
        k[0] = cp * (0.75 * L[0].real + 0.25)
        return k

    def stiffness_table(self, points: int = 256) -> tuple[np.ndarray, np.ndarray]:
        """(tau, k(tau)) over one mesh period [rad, N/m], from counting the contact lines
        (independent of :meth:`stiffness_fourier`; the tests compare the two)."""
        cr = self.contact_ratios
        tau = np.linspace(0.0, 2 * np.pi, points, endpoint=False)
        L = contact_length_table(cr["eps_alpha"], cr["eps_beta"], tau)
        return tau, self.single_stiffness * self.width * (0.75 * L + 0.25)

    def summary(self) -> dict:
        cr = self.contact_ratios
        kt = self.mesh_stiffness_per_width * self.width
        tau, kk = self.stiffness_table(1024)
        return {
            **cr,
            "alpha_t_deg": math.degrees(self.alpha_t),
            "alpha_wt_deg": math.degrees(self.working_pressure_angle),
            "beta_b_deg": math.degrees(self.beta_b),
            "zn1": self.virtual_teeth[0],
            "zn2": self.virtual_teeth[1],
            "q_prime": self.flexibility,
            "C_B": self.basic_rack_factor,
            "c_prime": self.single_stiffness / ISO_UNIT,
            "c_gamma_alpha": self.mesh_stiffness_per_width / ISO_UNIT,
            "stiffness_width": self.width,
            "k_mean_transverse": kt,
            "k_min_transverse": float(kk.min()),
            "k_max_transverse": float(kk.max()),
            "centre_distance": self.centre_distance,
            **self.radii,
        }


def iso_flexibility(zn1: float, zn2: float, x1: float, x2: float) -> float:
    """ISO 6336-1 minimum flexibility of a tooth pair q' [mm um / N] from the virtual numbers of
    teeth and the profile shifts (coefficients :data:`ISO_Q`)."""
    C = ISO_Q
    return (
        C[0]
        + C[1] / zn1
        + C[2] / zn2
        + C[3] * x1
        + C[4] * x1 / zn1
        + C[5] * x2
        + C[6] * x2 / zn2
        + C[7] * x1**2
        + C[8] * x2**2
    )


def contact_length_fourier(eps_alpha: float, eps_beta: float, harmonics: int) -> np.ndarray:
    """Fourier coefficients L_m (m = 0..harmonics) of the contact length per unit face width [-]."""
    m = np.arange(harmonics + 1, dtype=float)
    out = np.empty(harmonics + 1, complex)
    out[0] = eps_alpha
    mm = m[1:]
    out[1:] = (
        (1 - np.exp(-2j * np.pi * mm * eps_alpha))
        / (2j * np.pi * mm)
        * np.exp(-1j * np.pi * mm * eps_beta)
        * np.sinc(mm * eps_beta)
    )
    return out


def contact_length_table(eps_alpha: float, eps_beta: float, tau, samples: int = 4000) -> np.ndarray:
    """L(tau) per unit face width by counting the contact lines in the field of action [-].

    In base pitches: a line sits at s = theta + k - w eps_beta (theta = tau / 2 pi, w in [0, 1]
    across the face), inside the field when 0 <= s <= eps_alpha; L = int_0^1 n(w) dw (midpoint rule).
    """
    w = (np.arange(samples) + 0.5) / samples
    th = np.asarray(tau, float)[:, None] / (2 * np.pi)
    u = th - w[None, :] * eps_beta
    n = np.floor(eps_alpha - u) - np.ceil(-u) + 1
    return n.mean(axis=1)


@dataclass(frozen=True)
class BevelPair:
    """A bevel pair (straight, zerol, spiral) and its virtual cylindrical pair (ISO 10300-1).

    Parameters
    ----------
    z1, z2 : int
        Tooth numbers.
    delta1, delta2 : float
        Pitch cone angles [rad].
    face_width : float
        b [m].
    alpha_n : float
        Normal pressure angle at the mean point [rad] (the paper's alpha).
    beta_m : float
        Mean spiral angle [rad].
    outer_module, mean_normal_module : float or None
        m_et or m_mn [m]; exactly one.
    x1, x2 : float
        Mean profile shift coefficients x_hm1, x_hm2 (default x2 = -x1: no change of the cones).
    effective_width : float
        b_eff / b (ISO 10300 default 0.85).
    """

    z1: int
    z2: int
    delta1: float
    delta2: float
    face_width: float
    alpha_n: float
    beta_m: float = 0.0
    outer_module: float | None = None
    mean_normal_module: float | None = None
    x1: float = 0.0
    x2: float | None = None
    addendum: float = 1.0
    dedendum: float = 1.25
    E1: float = E_STEEL
    E2: float = E_STEEL
    effective_width: float = 0.85
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        if (self.outer_module is None) == (self.mean_normal_module is None):
            raise GeometryError("module", "give exactly one of outer_module (m_et) and module (mean normal m_mn)")
        for key in ("z1", "z2", "face_width"):
            v = getattr(self, key)
            if not v > 0:
                raise GeometryError(key, f"must be > 0 (got {v!r})")
        if not 0 < self.effective_width <= 1:
            raise GeometryError("effective_width", f"must be in (0, 1] (got {self.effective_width!r})")
        if self.face_width >= self.outer_cone_distance:
            raise GeometryError("face_width", f"must be < the outer cone distance {self.outer_cone_distance:.4g} m")

    @property
    def mmn(self) -> float:
        """Mean normal module m_mn [m]."""
        if self.mean_normal_module is not None:
            return self.mean_normal_module
        met = float(self.outer_module or 0.0)  # exactly one of the two is given (__post_init__)
        Re = met * self.z1 / (2 * math.sin(self.delta1))
        return met * (Re - self.face_width / 2) / Re * math.cos(self.beta_m)

    @property
    def outer_cone_distance(self) -> float:
        if self.outer_module is not None:
            return self.outer_module * self.z1 / (2 * math.sin(self.delta1))
        mmn = float(self.mean_normal_module or 0.0)
        Rm = mmn * self.z1 / (2 * math.sin(self.delta1) * math.cos(self.beta_m))
        return Rm + self.face_width / 2

    @property
    def mean_pitch_radii(self) -> tuple[float, float]:
        mmt = self.mmn / math.cos(self.beta_m)
        return mmt * self.z1 / 2, mmt * self.z2 / 2

    def virtual(self) -> CylindricalPair:
        zv1, zv2 = self.z1 / math.cos(self.delta1), self.z2 / math.cos(self.delta2)
        return CylindricalPair(
            zv1,
            zv2,
            self.mmn,
            self.face_width,
            self.alpha_n,
            self.beta_m,
            self.x1,
            -self.x1 if self.x2 is None else self.x2,
            self.addendum,
            self.dedendum,
            self.E1,
            self.E2,
            1.0,
            self.effective_width * self.face_width,
        )

    def summary(self) -> dict:
        v = self.virtual()
        r1, r2 = self.mean_pitch_radii
        ca = math.cos(v.alpha_t)
        return {
            **v.summary(),
            "zv1": v.z1,
            "zv2": v.z2,
            "mean_normal_module": self.mmn,
            "outer_cone_distance": self.outer_cone_distance,
            "mean_pitch_radius1": r1,
            "mean_pitch_radius2": r2,
            "mean_base_radius1": r1 * ca,
            "mean_base_radius2": r2 * ca,
        }


def line_of_action(k_transverse, kind: str, beta_b: float):
    """Stiffness along bevelrotor's line-of-action vector from the transverse one [N/m]
    (bevel: the same; parallel kinds: / cos^2(beta_b), see the module notes)."""
    if kind == "bevel":
        return k_transverse
    return k_transverse / math.cos(beta_b) ** 2


def make_pair(geometry: dict):
    """:class:`CylindricalPair` or :class:`BevelPair` (checked: contact ratio >= 1) from the
    scenario's parsed ``gear_geometry`` dict (``type`` = "cylindrical" or "bevel")."""
    kw = {k: v for k, v in geometry.items() if k != "type"}
    if geometry["type"] == "bevel":
        pair = BevelPair(**kw)
        pair.virtual().check()
        return pair
    return CylindricalPair(**kw).check()


def mesh_period_stiffness(geometry: dict, harmonics: int):
    """(k_m m = 0..harmonics [N/m, transverse], beta_b [rad]) of a scenario mesh's tooth geometry."""
    pair = make_pair(geometry)
    v = pair.virtual() if geometry["type"] == "bevel" else pair
    return v.stiffness_fourier(harmonics), v.beta_b

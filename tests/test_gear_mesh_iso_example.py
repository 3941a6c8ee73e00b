"""ISO 6336-1 mesh stiffness against the worked example ISO/TR 6336-30, example 1.

Reference: ISO/TR 6336-30:2017 (and :2022), "Calculation of load capacity of spur and helical
gears - Calculation examples for the application of ISO 6336 parts 1, 2, 3, 5", Annex A,
example 1 "Single helical case carburized gear pair": z 17/103, m_n 8 mm, alpha_n 20 deg,
beta 15.8 deg, b 100 mm, a 500 mm (x1 = 0.14522 from a, x2 = 0), basic rack h_aP = 1 m_n,
h_fP = 1.4 m_n, steel E = 206 GPa, solid blanks. The TR itself was not available to this
project; its printed values are taken as transcribed in two independent open-source codes:

* gfsReboucas/Drivetrain (MATLAB), MATISO_6336.m, ``example_01`` (commit 2d6597118d51), its
  "Reference" column: z_n 18.905 / 114.543, c'_th 17.85584, c' 12.37047, c_gamma_alpha 17.46485
  (and c_gamma_beta 14.84512 = 0.85 c_gamma_alpha) [N/(mm um)];
* a C# test harness "IsoExample1Test" (ISO/TR 6336-30:2022 example 1, Table 4 and Annex A.6;
  repository not identified): eps_alpha 1.55, eps_beta 1.08, eps_gamma 2.63, g_alpha 37.845 mm,
  alpha_t 20.720 deg, alpha_wt 21.066 deg, beta_b 14.825 deg, p_bt 24.430 mm, d_a 159.66 / 872.35
  mm, d_b 132.20 / 800.97 mm.

The two are consistent with each other: c_gamma_alpha / c' = 0.75 eps_alpha + 0.25 gives
eps_alpha = 1.5491 = g_alpha / p_bt. Tolerances: the printed digits for the geometry; 1e-4 for
c'_th and c' (the q' polynomial, C_M = 0.8, C_B = 0.9 for h_fP = 1.4 m_n, cos(beta)); 5e-4 for
eps_alpha and c_gamma_alpha, whose path of contact the TR evaluates from its tip diameters rounded
to 0.01 mm (our exact tip circles give g_alpha 37.854 mm; the TR's rounded ones give 37.845 mm).
The TR's q' uses the virtual numbers of teeth z / (cos^2(beta_b) cos(beta)); the approximation
z / cos^3(beta) would be 0.17 % stiffer here (checked below, so the test can tell them apart).
"""

import math

import pytest

from bevelrotor.model.gear_mesh_stiffness import CylindricalPair, iso_flexibility

DEG = math.pi / 180
TR = {  # ISO/TR 6336-30 example 1 (see the module docstring for the sources)
    "zn1": 18.905,
    "zn2": 114.543,
    "c_th": 17.85584,
    "c_prime": 12.37047,
    "c_gamma_alpha": 17.46485,
    "eps_alpha": 1.55,
    "eps_beta": 1.08,
    "eps_gamma": 2.63,
    "g_alpha_mm": 37.845,
    "alpha_t_deg": 20.720,
    "alpha_wt_deg": 21.066,
    "beta_b_deg": 14.825,
    "p_bt_mm": 24.430,
    "da_mm": (159.66, 872.35),
    "db_mm": (132.20, 800.97),
}


@pytest.fixture(scope="module")
def pair():
    return CylindricalPair(17, 103, 0.008, 0.100, 20 * DEG, 15.8 * DEG, x1=0.14522, x2=0.0, dedendum=1.4)


def test_example_centre_distance_is_the_tr_input(pair):
    assert pair.centre_distance == pytest.approx(0.500, abs=1e-7)


@pytest.mark.parametrize(
    ("key", "tol"),
    [("alpha_t_deg", 6e-4), ("alpha_wt_deg", 6e-4), ("beta_b_deg", 6e-4), ("eps_beta", 0.005), ("eps_gamma", 0.005)],
)
def test_geometry_equals_the_tr_to_its_printed_digits(pair, key, tol):
    assert pair.summary()[key] == pytest.approx(TR[key], abs=tol)


def test_base_pitch_tip_and_base_diameters(pair):
    r = pair.radii
    assert pair.base_pitch * 1e3 == pytest.approx(TR["p_bt_mm"], abs=6e-4)
    assert (2e3 * r["ra1"], 2e3 * r["ra2"]) == pytest.approx(TR["da_mm"], abs=6e-3)
    assert (2e3 * r["rb1"], 2e3 * r["rb2"]) == pytest.approx(TR["db_mm"], abs=6e-3)


def test_transverse_contact_ratio_and_path_of_contact(pair):
    cr = pair.contact_ratios
    assert cr["eps_alpha"] == pytest.approx(TR["eps_alpha"], abs=0.005)
    assert cr["g_alpha"] * 1e3 == pytest.approx(TR["g_alpha_mm"], rel=5e-4)
    assert cr["eps_alpha"] == pytest.approx(TR["g_alpha_mm"] / TR["p_bt_mm"], rel=5e-4)


def test_virtual_numbers_of_teeth(pair):
    zn1, zn2 = pair.virtual_teeth
    assert zn1 == pytest.approx(TR["zn1"], rel=1e-4) and zn2 == pytest.approx(TR["zn2"], rel=1e-4)


def test_flexibility_polynomial_at_the_tr_virtual_teeth_gives_its_c_th():
    """The q' polynomial alone (C1..C9) at the TR's printed zn and x1 = 0.145 (its q' input)."""
    assert 1.0 / iso_flexibility(TR["zn1"], TR["zn2"], 0.145, 0.0) == pytest.approx(TR["c_th"], rel=1e-5)


def test_cos_cubed_approximation_of_zn_would_miss_the_example():
    zc = math.cos(15.8 * DEG) ** 3
    assert abs(1.0 / iso_flexibility(17 / zc, 103 / zc, 0.145, 0.0) / TR["c_th"] - 1) > 1e-3


def test_single_and_mesh_stiffness_equal_the_tr(pair):
    s = pair.summary()
    assert 1.0 / s["q_prime"] == pytest.approx(TR["c_th"], rel=1e-4)
    assert s["C_B"] == pytest.approx(0.9, rel=1e-12)
    assert s["c_prime"] == pytest.approx(TR["c_prime"], rel=1e-4)
    assert s["c_gamma_alpha"] == pytest.approx(TR["c_gamma_alpha"], rel=5e-4)

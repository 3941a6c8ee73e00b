"""Physics tests of the short-bearing plain journal bearing (closed form vs numerical film)."""

import math

import numpy as np
import pytest

from bevelrotor import BevelRotorError
from bevelrotor.elements.bearings.journal import PlainJournalBearing, short_bearing_load_function

# Paper, Table 1: D0 = 100 mm, L0/D0 = 0.5, psi0 = 0.002, mu = 0.0221 Pa s.
D, L, PSI, MU = 0.1, 0.05, 0.002, 0.0221
OMEGA = 2800.0 * 2.0 * math.pi / 60.0  # 2800 rpm [rad/s]


@pytest.fixture
def bearing():
    return PlainJournalBearing(diameter=D, length=L, clearance_ratio=PSI, viscosity=MU)


def fd_coefficients(b, x, y, speed, rel_step=1e-5):
    """Central differences of the numerically integrated film force, K and C."""
    h = rel_step * b.clearance
    hv = h * speed  # velocity step of the same size as a whirl at spin speed
    K = np.zeros((2, 2))
    C = np.zeros((2, 2))
    for j in range(2):
        d = np.zeros(2)
        d[j] = 1.0
        fp = np.array(b.film_force(x + h * d[0], y + h * d[1], 0.0, 0.0, speed))
        fm = np.array(b.film_force(x - h * d[0], y - h * d[1], 0.0, 0.0, speed))
        K[:, j] = -(fp - fm) / (2.0 * h)
        fp = np.array(b.film_force(x, y, hv * d[0], hv * d[1], speed))
        fm = np.array(b.film_force(x, y, -hv * d[0], -hv * d[1], speed))
        C[:, j] = -(fp - fm) / (2.0 * hv)
    return K, C


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.6, 0.85])
def test_coefficients_equal_finite_differences_of_film_force(bearing, eps):
    load = bearing.load_capacity(eps, OMEGA)
    K, C = bearing.coefficients(load, OMEGA)
    x, y = bearing.static_position(load, OMEGA)
    K_fd, C_fd = fd_coefficients(bearing, x, y, OMEGA)
    # Dominant terms to rel 1e-5; small terms against the largest term of the matrix.
    np.testing.assert_allclose(K, K_fd, rtol=1e-5, atol=1e-6 * np.abs(K_fd).max())
    np.testing.assert_allclose(C, C_fd, rtol=1e-5, atol=1e-6 * np.abs(C_fd).max())


@pytest.mark.parametrize("load", [10.0, 500.0, 3000.0, 20000.0, -3000.0])
def test_static_film_force_balances_load(bearing, load):
    x, y = bearing.static_position(load, OMEGA)
    fx, fy = bearing.film_force(x, y, 0.0, 0.0, OMEGA)
    assert abs(fx) < 1e-9 * abs(load)
    assert fy == pytest.approx(load, rel=1e-9)
    eps, att = bearing.eccentricity(load, OMEGA)
    assert math.hypot(x, y) == pytest.approx(eps * bearing.clearance, rel=1e-12)
    # Journal displaced from the load line in the direction of rotation (CCW): towards +x
    # for a downward load.
    assert math.copysign(1.0, x) == math.copysign(1.0, load)
    assert 0.0 < att < math.pi / 2


def test_load_relation_inverts():
    b = PlainJournalBearing(D, L, PSI, MU)
    for eps in np.linspace(0.05, 0.95, 19):
        load = b.load_capacity(eps, OMEGA)
        eps_back, _ = b.eccentricity(load, OMEGA)
        assert eps_back == pytest.approx(eps, rel=1e-9)


def test_forward_relation_equals_numerical_film_force(bearing):
    # Independent of the inversion: place the journal at eps along the closed-form attitude
    # and integrate the film numerically.
    c = bearing.clearance
    for eps in (0.05, 0.5, 0.95):
        att = math.atan2(math.pi * math.sqrt(1 - eps**2), 4 * eps)
        fx, fy = bearing.film_force(eps * c * math.sin(att), -eps * c * math.cos(att), 0, 0, OMEGA)
        w = bearing.load_capacity(eps, OMEGA)
        assert abs(fx) < 1e-10 * w
        assert fy == pytest.approx(w, rel=1e-10)


def test_paper_bearing_at_3000N_2800rpm(bearing):
    # Regression values of this model (see docs/bearings.md).
    eps, att = bearing.eccentricity(3000.0, OMEGA)
    K, C = bearing.coefficients(3000.0, OMEGA)
    assert eps == pytest.approx(0.497374611, rel=1e-8)
    assert math.degrees(att) == pytest.approx(53.8715970, rel=1e-8)
    K_ref = [[6.63884281e7, 2.62156287e7], [-1.19259385e8, 8.70560288e7]]
    C_ref = [[3.15035924e5, -2.29967449e5], [-2.29967449e5, 6.77238397e5]]
    np.testing.assert_allclose(K, K_ref, rtol=1e-8)
    np.testing.assert_allclose(C, C_ref, rtol=1e-8)


@pytest.mark.parametrize("eps", [0.05, 0.4, 0.8])
def test_agrees_with_published_load_frame_closed_form(bearing, eps):
    # Friswell, Penny, Garvey, Lees, Dynamics of Rotating Machines (2010), sec. 5.5:
    # short bearing, x horizontal, y along the load, K c / W and C c Omega / W.
    a0 = 1.0 / (math.pi**2 * (1 - eps**2) + 16 * eps**2) ** 1.5
    e2, q, s = eps**2, 1 - eps**2, math.sqrt(1 - eps**2)
    pi2 = math.pi**2
    k = a0 * np.array(
        [
            [4 * (pi2 * (2 - e2) + 16 * e2), math.pi * (pi2 * q**2 - 16 * e2**2) / (eps * s)],
            [
                -math.pi * (pi2 * q * (1 + 2 * e2) + 32 * e2 * (1 + e2)) / (eps * s),
                4 * (pi2 * (1 + 2 * e2) + 32 * e2 * (1 + e2) / q),
            ],
        ]
    )
    cxy = -8 * a0 * (pi2 * (1 + 2 * e2) - 16 * e2)
    d = np.array(
        [
            [2 * math.pi * a0 * s * (pi2 * (1 + 2 * e2) - 16 * e2) / eps, cxy],
            [cxy, 2 * math.pi * a0 * (pi2 * q**2 + 48 * e2) / (eps * s)],
        ]
    )
    load = bearing.load_capacity(eps, OMEGA)
    K, C = bearing.coefficients(load, OMEGA)
    c = bearing.clearance
    np.testing.assert_allclose(K * c / load, k, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(C * c * OMEGA / load, d, rtol=1e-12, atol=1e-12)


def test_light_load_limit_cross_coupling_dominates(bearing):
    load = bearing.load_capacity(1e-4, OMEGA)
    K, C = bearing.coefficients(load, OMEGA)
    kc = MU * bearing.radius * OMEGA * L**3 * math.pi / (4 * bearing.clearance**3)
    assert K[0, 1] == pytest.approx(kc, rel=1e-6)
    assert K[1, 0] == pytest.approx(-kc, rel=1e-6)
    assert abs(K[0, 0]) < 1e-3 * kc and abs(K[1, 1]) < 1e-3 * kc
    # Centred journal: isotropic damping 2 kc / Omega, i.e. whirl ratio 1/2.
    np.testing.assert_allclose(C, 2 * kc / OMEGA * np.eye(2), rtol=1e-6, atol=1e-3 * kc / OMEGA)
    # Zero load is the exact limit.
    K0, C0 = bearing.coefficients(0.0, OMEGA)
    np.testing.assert_allclose(K0, [[0, kc], [-kc, 0]], atol=1e-9 * kc)


@pytest.mark.parametrize("eps", [0.01, 0.3, 0.6, 0.9])
def test_damping_symmetric_and_positive_definite(bearing, eps):
    K, C = bearing.coefficients(bearing.load_capacity(eps, OMEGA), OMEGA)
    assert C[0, 1] == C[1, 0]
    assert np.all(np.linalg.eigvalsh(C) > 0)
    assert K[0, 0] > 0 and K[1, 1] > 0 and K[1, 0] < 0


def test_spin_direction_mirror_symmetry(bearing):
    # Reversing the spin and mirroring x -> -x mirrors the force: the numerical film knows
    # the spin direction (this fixes the sign of the cross-coupling independently).
    x, y, vx, vy = 3e-5, -4e-5, 0.002, -0.001
    fx, fy = bearing.film_force(x, y, vx, vy, OMEGA)
    gx, gy = bearing.film_force(-x, y, -vx, vy, -OMEGA)
    assert gx == pytest.approx(-fx, rel=1e-12)
    assert gy == pytest.approx(fy, rel=1e-12)


def test_pure_squeeze_film_at_zero_speed(bearing):
    # No spin: a journal moving down is pushed back up, and the force is linear in velocity.
    f1 = bearing.film_force(0.0, -2e-5, 0.0, -1e-4, 0.0)
    f2 = bearing.film_force(0.0, -2e-5, 0.0, -2e-4, 0.0)
    assert abs(f1[0]) < 1e-9 * f1[1] and f1[1] > 0
    assert f2[1] == pytest.approx(2 * f1[1], rel=1e-12)


def test_sommerfeld_number_relation(bearing):
    for eps in (0.1, 0.5, 0.9):
        load = bearing.load_capacity(eps, OMEGA)
        s = bearing.sommerfeld(load, OMEGA)
        expected = 1 / (math.pi * short_bearing_load_function(eps))
        assert s * (L / D) ** 2 == pytest.approx(expected, rel=1e-12)


def test_negative_load_mirrors_position_keeps_coefficients(bearing):
    K1, C1 = bearing.coefficients(3000.0, OMEGA)
    K2, C2 = bearing.coefficients(-3000.0, OMEGA)
    np.testing.assert_allclose(K1, K2, rtol=1e-14)
    np.testing.assert_allclose(C1, C2, rtol=1e-14)
    x1, y1 = bearing.static_position(3000.0, OMEGA)
    x2, y2 = bearing.static_position(-3000.0, OMEGA)
    assert (x2, y2) == pytest.approx((-x1, -y1), rel=1e-14)


@pytest.mark.parametrize("speed", [0.0, -10.0, float("nan")])
def test_zero_or_bad_speed_raises(bearing, speed):
    with pytest.raises(BevelRotorError, match="speed"):
        bearing.coefficients(1000.0, speed)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(diameter=-0.1), "diameter"),
        (dict(length=0.0), "length"),
        (dict(clearance_ratio=0.0), "clearance_ratio"),
        (dict(clearance_ratio=0.5), "clearance_ratio"),
        (dict(viscosity=-1.0), "viscosity"),
        (dict(viscosity="oil"), "viscosity"),
        (dict(diameter=float("inf")), "diameter"),
    ],
)
def test_bad_geometry_names_parameter(kwargs, name):
    args = dict(diameter=D, length=L, clearance_ratio=PSI, viscosity=MU)
    args.update(kwargs)
    with pytest.raises(BevelRotorError, match=f"journal bearing: {name}") as info:
        PlainJournalBearing(**args)
    assert "\n" not in str(info.value)


def test_bad_call_arguments_name_parameter(bearing):
    with pytest.raises(BevelRotorError, match="load"):
        bearing.coefficients(float("nan"), OMEGA)
    with pytest.raises(BevelRotorError, match="load"):
        bearing.eccentricity(1e25, OMEGA)  # film would close (eps > 1 - 1e-9)
    with pytest.raises(BevelRotorError, match="clearance"):
        bearing.film_force(bearing.clearance, 0.0, 0.0, 0.0, OMEGA)
    with pytest.raises(BevelRotorError, match="eps"):
        bearing.load_capacity(1.0, OMEGA)
    assert issubclass(BevelRotorError, ValueError)

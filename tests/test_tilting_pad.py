"""Physics tests of the tilting-pad journal bearing (short-bearing pads, tilts condensed)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bevelrotor import BevelRotorError
from bevelrotor.elements.bearings.journal import PlainJournalBearing
from bevelrotor.elements.bearings.tilting_pad import TiltingPadBearing

D, L, PSI, MU = 0.1, 0.05, 0.002, 0.0221
OMEGA = 2800.0 * 2.0 * math.pi / 60.0
W = 3000.0


def make(**kw):
    return TiltingPadBearing(diameter=D, length=L, clearance_ratio=PSI, viscosity=MU, **kw)


def offdiag_ratio(M):
    return max(abs(M[0, 1]), abs(M[1, 0])) / max(abs(M[0, 0]), abs(M[1, 1]))


@pytest.mark.parametrize("preload", [0.0, 0.3])
@pytest.mark.parametrize("whirl", [None, 0.0, 0.5 * OMEGA, 3.0 * OMEGA])
def test_load_between_pads_has_no_cross_coupling(preload, whirl):
    b = make(preload=preload)
    K, C = b.coefficients(W, OMEGA, whirl_frequency=whirl)
    assert offdiag_ratio(K) < 1e-6
    assert offdiag_ratio(C) < 1e-6
    assert K[0, 0] > 0 and K[1, 1] > 0 and C[0, 0] > 0 and C[1, 1] > 0
    # The load direction is the stiffer one.
    assert K[1, 1] > K[0, 0]


def test_default_geometry_and_pivots():
    b = make()
    assert b.pads == 5 and b.pad_arc == pytest.approx(math.radians(60))
    assert b.pivot_offset == 0.5 and b.preload == 0.0 and not b.load_on_pad
    deg = np.sort(np.degrees(b.pivot_angles) % 360)
    np.testing.assert_allclose(deg, [18, 90, 162, 234, 306], atol=1e-12)
    lop = np.sort(np.degrees(make(load_on_pad=True).pivot_angles) % 360)
    np.testing.assert_allclose(lop, [54, 126, 198, 270, 342], atol=1e-12)


@pytest.mark.parametrize(
    "kw", [dict(), dict(preload=0.3), dict(load_on_pad=True), dict(pivot_offset=0.6, pads=4)]
)
def test_static_force_balance(kw):
    b = make(**kw)
    eq = b.equilibrium(W, OMEGA)
    total = eq.pad_forces.sum(axis=0)
    assert abs(total[0]) < 1e-10 * W
    assert total[1] == pytest.approx(W, rel=1e-10)
    # Zero film moment about every pivot: each pad force passes through its pivot.
    lever = b.radius * np.linalg.norm(eq.pad_forces, axis=1).max()
    assert np.all(np.abs(eq.pad_moments) < 1e-10 * lever)
    # Unloaded pads carry nothing, loaded pads push the journal away from themselves.
    assert np.all(eq.pad_forces[~eq.loaded] == 0.0)
    e_p = np.column_stack([np.cos(b.pivot_angles), np.sin(b.pivot_angles)])
    assert np.all(np.einsum("ij,ij->i", eq.pad_forces[eq.loaded], e_p[eq.loaded]) < 0)
    assert eq.y < 0 and 0 < eq.eccentricity_ratio < 1


def test_symmetric_lbp_equilibrium_is_on_load_line():
    eq = make().equilibrium(W, OMEGA)
    assert abs(eq.x) < 1e-9 * abs(eq.y)
    # Zero preload: only the two pads either side of the load line are loaded.
    np.testing.assert_array_equal(eq.loaded, [True, False, False, False, True])
    # Mirror-image pad forces; both pads see the same effective tangential journal position
    # u = q . e_t + R tilt (tilts themselves are absolute angles and differ).
    f0, f4 = eq.pad_forces[0], eq.pad_forces[4]
    assert f0[0] == pytest.approx(-f4[0], rel=1e-9) and f0[1] == pytest.approx(f4[1], rel=1e-9)
    b = make()
    tp = b.pivot_angles
    u = [-eq.x * math.sin(tp[k]) + eq.y * math.cos(tp[k]) + b.radius * eq.tilts[k] for k in (0, 4)]
    assert u[0] == pytest.approx(u[1], rel=1e-8)


@pytest.mark.parametrize(
    "kw",
    [dict(), dict(preload=0.3), dict(load_on_pad=True), dict(pivot_offset=0.6),
     dict(pivot_offset=0.4)],
)
def test_reduced_static_stiffness_equals_fd_with_pads_reequilibrated(kw):
    b = make(**kw)
    eq = b.equilibrium(W, OMEGA)
    K, _ = b.coefficients(W, OMEGA, whirl_frequency=0.0)
    h = 1e-6 * b.pad_clearance
    K_fd = np.zeros((2, 2))
    for j in range(2):
        d = np.zeros(2)
        d[j] = h
        fp = np.array(b.static_force(eq.x + d[0], eq.y + d[1], OMEGA))
        fm = np.array(b.static_force(eq.x - d[0], eq.y - d[1], OMEGA))
        K_fd[:, j] = -(fp - fm) / (2 * h)
    np.testing.assert_allclose(K, K_fd, rtol=1e-6, atol=1e-7 * np.abs(K_fd).max())


def test_pad_coefficients_equal_fd_of_pad_forces():
    b = make(preload=0.2, pivot_offset=0.6)
    eq = b.equilibrium(W, OMEGA)
    K3, C3 = b.pad_coefficients(eq.x, eq.y, eq.tilts, OMEGA)
    h = 1e-6 * b.pad_clearance
    ht = h / b.radius
    for k in range(b.pads):
        def gen(x, y, tilt, vx=0.0, vy=0.0, rate=0.0):
            tilts = eq.tilts.copy()
            rates = np.zeros(b.pads)
            tilts[k], rates[k] = tilt, rate
            f, m = b.pad_forces(x, y, tilts, OMEGA, vx, vy, rates)
            return np.array([f[k, 0], f[k, 1], m[k]])

        u0 = np.array([eq.x, eq.y, eq.tilts[k]])
        steps = np.array([h, h, ht])
        K_fd = np.zeros((3, 3))
        C_fd = np.zeros((3, 3))
        for j in range(3):
            du = np.zeros(3)
            du[j] = steps[j]
            K_fd[:, j] = -(gen(*(u0 + du)) - gen(*(u0 - du))) / (2 * steps[j])
            dv = du * OMEGA
            C_fd[:, j] = -(gen(*u0, *dv) - gen(*u0, *(-dv))) / (2 * dv[j])
        scale = np.abs(K_fd).max()
        np.testing.assert_allclose(K3[k], K_fd, rtol=1e-6, atol=1e-7 * scale)
        np.testing.assert_allclose(C3[k], C_fd, rtol=1e-6, atol=1e-7 * np.abs(C_fd).max())
        # Pad damping is symmetric (squeeze film).
        np.testing.assert_allclose(C3[k], C3[k].T, rtol=1e-12, atol=1e-14 * np.abs(C3[k]).max())


def test_fixed_pads_covering_the_circle_reproduce_plain_bearing():
    # Four 90-degree pads held at zero tilt and zero preload form a plain 360-degree bearing.
    b = make(pads=4, pad_arc=math.pi / 2)
    plain = PlainJournalBearing(D, L, PSI, MU)
    x, y = plain.static_position(W, OMEGA)
    f, _ = b.pad_forces(x, y, np.zeros(4), OMEGA, 0.003, -0.002)
    f_plain = plain.film_force(x, y, 0.003, -0.002, OMEGA)
    np.testing.assert_allclose(f.sum(axis=0), f_plain, rtol=1e-12)
    K3, C3 = b.pad_coefficients(x, y, np.zeros(4), OMEGA)
    K, C = plain.coefficients(W, OMEGA)
    np.testing.assert_allclose(K3.sum(axis=0)[:2, :2], K, rtol=1e-10)
    np.testing.assert_allclose(C3.sum(axis=0)[:2, :2], C, rtol=1e-10)


def time_domain_coefficients(b, speed, whirl, periods=3, samples=64):
    """K, C from a small harmonic journal orbit with the nonlinear pads integrated in time.

    Without pad inertia the tilt rate follows from the pivot moment being zero at every
    instant; it is solved per pad with a secant iteration on the nonlinear film moment.
    """
    eq = b.equilibrium(W, speed)
    loaded = np.flatnonzero(eq.loaded)
    a = 1e-5 * b.pad_clearance
    r = b.radius
    period = 2 * math.pi / whirl

    def pad_moment(k, x, y, v, tilt, rate):
        return b.pad_film(k, x, y, tilt, speed, v[0], v[1], rate)[1]

    def journal(t, j):
        d = np.zeros(2)
        v = np.zeros(2)
        d[j] = a * math.cos(whirl * t)
        v[j] = -a * whirl * math.sin(whirl * t)
        return eq.x + d[0], eq.y + d[1], v

    def rates(t, s, j):
        x, y, v = journal(t, j)
        out = np.zeros_like(s)
        for i, k in enumerate(loaded):
            tilt = eq.tilts[k] + s[i] * a / r
            r0, r1 = 0.0, a * whirl / r
            m0, m1 = pad_moment(k, x, y, v, tilt, r0), pad_moment(k, x, y, v, tilt, r1)
            for _ in range(30):
                if m1 == 0.0 or m1 == m0 or abs(r1 - r0) < 1e-13 * a * whirl / r:
                    break
                r0, m0, r1 = r1, m1, r1 - m1 * (r1 - r0) / (m1 - m0)
                m1 = pad_moment(k, x, y, v, tilt, r1)
            out[i] = r1 * r / a
        return out

    K = np.zeros((2, 2))
    C = np.zeros((2, 2))
    for j in range(2):
        sol = solve_ivp(lambda t, s: rates(t, s, j), (0, periods * period), np.zeros(loaded.size),
                        method="DOP853", rtol=1e-6, atol=1e-8, dense_output=True)
        ts = np.linspace((periods - 1) * period, periods * period, samples + 1)[:-1]
        force = np.zeros((samples, 2))
        for n, t in enumerate(ts):
            x, y, v = journal(t, j)
            s = sol.sol(t)
            rt = rates(t, s, j)
            for i, k in enumerate(loaded):
                tilt = eq.tilts[k] + s[i] * a / r
                force[n] += b.pad_film(k, x, y, tilt, speed, v[0], v[1], rt[i] * a / r)[0]
            force[n] -= [0.0, W]
        K[:, j] = -2 * np.mean(force * np.cos(whirl * ts)[:, None], axis=0) / a
        C[:, j] = 2 * np.mean(force * np.sin(whirl * ts)[:, None], axis=0) / (a * whirl)
    return K, C


@pytest.mark.parametrize("kw, ratio", [(dict(), 1.0), (dict(load_on_pad=True), 0.5)])
def test_frequency_dependent_reduction_matches_time_domain_pads(kw, ratio):
    b = make(**kw)
    whirl = ratio * OMEGA
    K, C = b.coefficients(W, OMEGA, whirl_frequency=whirl if ratio != 1.0 else None)
    K_td, C_td = time_domain_coefficients(b, OMEGA, whirl)
    # Limited by the ODE tolerance (1e-6) and the orbit amplitude (1e-5 c, nonlinearity).
    np.testing.assert_allclose(K, K_td, rtol=1e-5, atol=1e-5 * np.abs(K).max())
    np.testing.assert_allclose(C, C_td, rtol=1e-5, atol=1e-5 * np.abs(C).max())


def test_reduction_is_frequency_dependent_and_continuous_at_zero():
    b = make()
    K0, C0 = b.coefficients(W, OMEGA, whirl_frequency=0.0)
    Ks, Cs = b.coefficients(W, OMEGA, whirl_frequency=1e-4)
    np.testing.assert_allclose(Ks, K0, rtol=1e-8, atol=1e-8 * np.abs(K0).max())
    np.testing.assert_allclose(Cs, C0, rtol=1e-6, atol=1e-6 * np.abs(C0).max())
    K1, _ = b.coefficients(W, OMEGA)
    assert abs(K1[1, 1] / K0[1, 1] - 1) > 0.1  # massless pads: coefficients depend on omega
    Kn, Cn = b.coefficients(W, OMEGA, whirl_frequency=-OMEGA)
    np.testing.assert_allclose(Kn, K1, rtol=1e-12)  # Z(-w) = conj(Z(w))


def test_reduced_coefficients_symmetric_for_asymmetric_layout():
    # A pad pushes only through its pivot, so every reduced pad impedance is z e_p e_p^T:
    # symmetric K and C even without a symmetry of the layout.
    b = make(load_on_pad=True, pads=4, pivot_offset=0.6)
    for whirl in (None, 0.0, 0.3 * OMEGA):
        K, C = b.coefficients(W, OMEGA, whirl_frequency=whirl)
        assert abs(K[0, 1] - K[1, 0]) < 1e-8 * np.abs(K).max()
        assert abs(C[0, 1] - C[1, 0]) < 1e-8 * np.abs(C).max()


def test_preloaded_bearing_centred_at_zero_load():
    b = make(preload=0.4)
    eq = b.equilibrium(0.0, OMEGA)
    assert eq.x == 0.0 and eq.y == 0.0 and np.all(eq.loaded)
    K, C = b.coefficients(0.0, OMEGA)
    assert K[0, 0] == pytest.approx(K[1, 1], rel=1e-10)  # 5 equal pads: isotropic
    assert offdiag_ratio(K) < 1e-10


def test_offset_pivot_pads_carry_load_at_the_centre():
    # Pivot downstream of the pad centre: the pads find a loaded tilt even with the journal
    # centred (an effective preload); centrally pivoted pads without preload do not.
    b = make(pivot_offset=0.6)
    eq = b.equilibrium(0.0, OMEGA)
    assert np.all(eq.loaded)
    forces = np.linalg.norm(eq.pad_forces, axis=1)
    np.testing.assert_allclose(forces, forces[0], rtol=1e-9)
    assert forces[0] > 0
    K, C = b.coefficients(0.0, OMEGA)
    assert K[0, 0] == pytest.approx(K[1, 1], rel=1e-9) and offdiag_ratio(K) < 1e-9
    assert np.all(np.isnan(make().equilibrate_pads(0.0, 0.0, OMEGA)))


def test_zero_load_without_preload_raises():
    with pytest.raises(BevelRotorError, match="load"):
        make().coefficients(0.0, OMEGA)


@pytest.mark.parametrize("speed", [0.0, -1.0])
def test_zero_speed_raises(speed):
    with pytest.raises(BevelRotorError, match="speed"):
        make().coefficients(W, speed)


@pytest.mark.parametrize(
    "kw, name",
    [
        (dict(pads=1), "pads"),
        (dict(pads=2.5), "pads"),
        (dict(pad_arc=0.0), "pad_arc"),
        (dict(pads=5, pad_arc=math.radians(80)), "pad_arc"),
        (dict(pivot_offset=1.0), "pivot_offset"),
        (dict(preload=-0.1), "preload"),
        (dict(preload=1.0), "preload"),
        (dict(load_on_pad="yes"), "load_on_pad"),
    ],
)
def test_bad_input_names_parameter(kw, name):
    with pytest.raises(BevelRotorError, match=f"tilting-pad bearing: {name}"):
        make(**kw)
    with pytest.raises(BevelRotorError, match="tilting-pad bearing: viscosity"):
        TiltingPadBearing(D, L, PSI, 0.0)
    with pytest.raises(BevelRotorError, match="whirl_frequency"):
        make().coefficients(W, OMEGA, whirl_frequency=float("nan"))

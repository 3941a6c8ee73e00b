"""Backlash rattle: contact loss under a light load, and the energy balance of the mesh with k(t), e(t).

The one-DOF Mathieu pair (gear 1 held, gear 2 turning: J theta'' + c_m w^2 theta' +
k(t) g(w theta - e(t)) w = T, w = r_b2) with mesh damping c_m (zeta = 2.5 %), a 5 % sinusoidal
stiffness variation, an STE of 20 um at mesh order 1 and a backlash band 2 b = 20 um, under a
constant torque T (the preload). With U(d, t) = k(t) G(d), G(d) = int_0^d g = (|d| - b)^2 / 2
outside the band (0 inside), multiplying the equation by q' gives

    d/dt [ 1/2 q'^T M q' + 1/2 q^T K' q + k G(d) ] = f . q'  +  k'(t) G(d)  -  k g(d) e'(t)  -  q'^T C q'

(K' = K - k0 w w^T the rest of the stiffness, d = w . q - e): energy in = the load's work, the
parametric pumping of the varying stiffness and the work of the moving STE "base"; dissipated =
the mesh damper. Checks that can fail: under the light load (the preload deflects the mesh 5 um
past the band edge, the STE moves it 20 um) the teeth separate (contact-loss fraction > 0, and
the mesh force is exactly 0 there); under a 40x load they never do; in both the balance closes
over the second half of the run (15 mesh periods) to 1e-3 of the energy in (light load: 1.1e-4
at the 200 steps per mesh period used here, 4.9e-4 at 100; 40x load: 3.3e-4 at 100; the
residual is the O(h^2) quadrature and Newmark error; dropping the pumping term k' G alone leaves
1e-2, a wrong sign on the STE work 2).
"""

from pathlib import Path

import numpy as np
import pytest
from scipy import sparse
from scipy.integrate import trapezoid

from bevelrotor.analysis import mesh_periodic as mp
from bevelrotor.analysis import mesh_transient
from bevelrotor.export.output_rows import input_matrix
from bevelrotor.scenario import load_scenario
from bevelrotor.system import RotorTrain

ROOT = Path(__file__).resolve().parents[1]
B = 1e-5  # half band b [m]
SPEED = 200.0  # rad/s of rotor 1: mesh frequency 4000 rad/s, below omega0 = 5000 and the tongues


def _fourier(c, tau, om):
    """(value, time derivative) of the two-sided Fourier series c over the mesh angle tau."""
    m = np.arange(1, len(c))
    E = np.exp(1j * np.multiply.outer(tau, m))
    return c[0].real + 2 * np.real(E @ c[1:]), 2 * np.real(E @ (1j * m * om * c[1:]))


@pytest.mark.parametrize("preload, rattles", [(0.5e-5, True), (2e-4, False)])
def test_rattle_contact_loss_and_energy_balance(preload, rattles):
    sets = [
        "meshes.0.damping=1000",
        f'meshes.0.periodic={{stiffness_variation="sine", amplitude=0.05, ste=[[1, 2e-5, 0.0]], backlash={2 * B}}}',
    ]
    model = RotorTrain(load_scenario(ROOT / "scenarios" / "mathieu_mesh.toml", sets).train)
    pm = mp.single_periodic_mesh(model)
    w = mp.reduced_vector(model, pm)
    k0, om = pm.k_mean, pm.mesh_frequency(SPEED)
    torque = k0 * w[0] * preload  # static mesh deflection b + preload along the line of action
    Tm = 2 * np.pi / om
    ins = [("g2", "theta")]
    r = mesh_transient.integrate(
        model, SPEED, pm, ins, lambda t: np.array([torque]), 30 * Tm, Tm / 200, q0=[(B + preload) / w[0]],
        backlash=2 * B, keep_states=True,
    )  # fmt: skip
    Q, V = r.states
    t = r.t
    red = model.reduced(SPEED)
    M, C, K = red.M, red.C, red.K
    Bm = input_matrix(model, ins)
    b_in = np.asarray(model.T_sparse.T @ (Bm.toarray() if sparse.issparse(Bm) else Bm))[:, 0]
    k, kd = _fourier(pm.k, om * t, om)
    e, ed = _fourier(pm.e, om * t, om)
    d = Q @ w - e
    ad = np.maximum(np.abs(d) - B, 0.0)
    G, g = 0.5 * ad**2, np.sign(d) * ad
    np.testing.assert_allclose(r.mesh_force, k * g, atol=1e-12 * np.abs(r.mesh_force).max())
    loss = np.abs(d) < B
    if rattles:
        assert loss.mean() > 0.02
        assert np.all(r.mesh_force[loss] == 0.0)
    else:
        assert not loss.any()
    p_in = (V @ b_in) * torque + kd * G - k * g * ed
    p_diss = np.einsum("ij,jk,ik->i", V, C, V)
    energy = 0.5 * np.einsum("ij,jk,ik->i", V, M, V) + 0.5 * np.einsum("ij,jk,ik->i", Q, K - k0 * np.outer(w, w), Q)
    energy += k * G
    i0 = len(t) // 2
    w_in, w_diss = trapezoid(p_in[i0:], t[i0:]), trapezoid(p_diss[i0:], t[i0:])
    assert w_diss > 0
    assert abs(w_in - w_diss - (energy[-1] - energy[i0])) < 1e-3 * abs(w_in)
    pump = trapezoid((kd * G)[i0:], t[i0:])
    assert abs(pump) > 2e-3 * abs(w_in)  # the pumping term matters at this tolerance

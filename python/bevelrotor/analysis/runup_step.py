"""The time step of a speed-scheduled run-up: exponential integrator with the speed frozen per step.

Equations (reduced coordinates, x = [q_r; q_r'], the speed grid of :mod:`speed_grid`):

    x' = A(Omega(t)) x + sum_l Re( a_l(t) e^{j nu_l phi(t)} b_l ),   b_l = [0; M_r^-1 T^T Qhat_l]

with phi the rotor-1 angle, nu_l the load's carrier factor (the loaded rotor's speed ratio, times
the torque order) and a_l(t) its slowly varying complex amplitude (see :mod:`runup`).

One step t_n -> t_n + h freezes the speed at the step midpoint, Omega_m = Omega(t_n + h/2), and
the amplitude a_l at a_l(t_n + h/2); the carrier is then the sinusoid e^{j nu Omega_m tau} started
at the exact angle phi(t_n). For that frozen problem the step is exact:

    x_n+1 = E x_n + sum_l Re( gamma_l Phi_l ),   E = expm(h A),
    Phi_l = (e^{j w_l h} I - E) (j w_l I - A)^-1 b_l,  w_l = nu_l Omega_m,  gamma_l = a_l e^{j nu_l phi_n}

(the exact solution of x' = A x + b e^{j w tau} from x = 0 is (e^{j w tau} - e^{A tau}) X with
(j w I - A) X = b). It is the exponential midpoint rule: second order in h for the speed
variation, exact at constant speed (this is what makes a constant-speed run equal the fixed-speed
state space to round-off), and unconditionally stable for the stiff bearing modes (|lambda| h of
order 100 on the paper's oil films at 1e-4 s).

Computing E per step would cost one matrix exponential per step. Instead the one-step map
P(Omega) = [E | Re Phi_1 | -Im Phi_1 | ...] is tabulated at *propagator nodes* and interpolated
with cubic Lagrange polynomials: every cell of the coefficient grid is split into sub-cells, each
with nodes at 0, 1/3, 2/3 and 1 of its width (sub-cells never straddle a grid speed, where A(Omega)
has a kink). A sub-cell is halved until the interpolated map at 1/6 of its width (near the maximum
of the Lagrange error polynomial) differs from the exact one by less than ``prop_tol`` relative to
each block (rows q / q'; columns q / q' / each load). Nodes are built only for the speed range a
run visits and cached per step size.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy import linalg

#: default interpolation tolerance of the one-step map (relative to each block)
PROP_TOL = 1e-8
_NODE_T = np.array([0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0])
_TEST_T = 1.0 / 6.0
_MAX_SPLIT = 40
#: most one-step maps a run or an exported FMU may tabulate (each nx x (nx + 2L) doubles)
MAX_MAP_NODES = 6000


def lagrange_weights(t):
    """Cubic Lagrange weights (..., 4) for local positions ``t`` in [0, 1], nodes 0, 1/3, 2/3, 1."""
    t = np.asarray(t, dtype=float)[..., None]
    out = np.ones(t.shape[:-1] + (4,))
    for i, ti in enumerate(_NODE_T):
        for j, tj in enumerate(_NODE_T):
            if i != j:
                out[..., i] *= ((t - tj) / (ti - tj))[..., 0]
    return out


class Propagators:
    """One-step maps P(Omega) for a step ``h`` [s] on a :class:`SpeedGrid`, interpolated as above.

    Parameters
    ----------
    grid : SpeedGrid
    b : ndarray (nx, L) complex
        Load directions in state coordinates.
    nu : ndarray (L,)
        Carrier factor of each load (carrier frequency nu * Omega [rad/s]).
    h : float
        Step [s].
    """

    def __init__(self, grid, b, nu, h, prop_tol=PROP_TOL):
        self.grid, self.b, self.nu, self.h, self.tol = grid, np.asarray(b, complex), np.asarray(nu, float), h, prop_tol
        self.nx = 2 * grid.n
        self.edges = None
        self.P = None
        self.n_expm = 0
        self.max_error = 0.0

    # ------------------------------------------------------------------ exact map
    def exact(self, speed: float) -> np.ndarray:
        """P(speed) = [E | Re Phi_l | -Im Phi_l ...] (nx x (nx + 2L)) with A from the grid."""
        A = self.grid.state_matrix(speed)
        E = linalg.expm(self.h * A)
        self.n_expm += 1
        cols = [E]
        I = np.eye(self.nx)
        for l in range(self.b.shape[1]):
            w = self.nu[l] * speed
            Phi = self._phi(A, E, I, w, self.b[:, l])
            cols += [Phi.real[:, None], -Phi.imag[:, None]]
        return np.hstack(cols)

    def _phi(self, A, E, I, w, b):
        """Phi = int_0^h e^{A (h - s)} b e^{j w s} ds [state per unit load].

        Closed form X = (j w I - A)^{-1} b, Phi = e^{j w h} X - E X, when j w I - A is well
        conditioned (rcond > 1e-6). Near a resonance of an undamped mode or a rigid-body
        eigenvalue at w -> 0 (a run-up from standstill) that formula cancels digits although
        Phi itself is smooth in w; there Phi is the top-right block of the exponential of the
        augmented matrix [[A, b], [0, j w]] (Van Loan), exact at any w.
        """
        M = 1j * w * I - A
        with warnings.catch_warnings():  # exactly singular at w = 0 on a free train: rcond says so
            warnings.simplefilter("ignore", linalg.LinAlgWarning)
            lu = linalg.lu_factor(M, check_finite=False)
        anorm = float(np.abs(M).sum(axis=0).max())
        rcond = linalg.lapack.zgecon(lu[0].astype(complex), anorm)[0] if anorm > 0 else 0.0
        if rcond > 1e-6:
            X = linalg.lu_solve(lu, b.astype(complex), check_finite=False)
            return np.exp(1j * w * self.h) * X - E @ X
        n = self.nx
        aug = np.zeros((n + 1, n + 1), complex)
        aug[:n, :n] = A
        aug[:n, n] = b
        aug[n, n] = 1j * w
        self.n_expm += 1
        return linalg.expm(self.h * aug)[:n, n]

    def _blocks(self):
        n, nx = self.grid.n, self.nx
        rows = [slice(0, n), slice(n, nx)]
        cols = [slice(0, n), slice(n, nx)] + [slice(nx + 2 * l, nx + 2 * l + 2) for l in range(self.b.shape[1])]
        return rows, cols

    def _rel_error(self, approx, exact):
        rows, cols = self._blocks()
        e = 0.0
        for r in rows:
            for c in cols:
                ref = np.abs(exact[r, c]).max()
                if ref > 0:
                    e = max(e, float(np.abs(approx[r, c] - exact[r, c]).max() / ref))
        return e

    # ------------------------------------------------------------------ table
    def build(self, lo: float, hi: float, progress=None):
        """Tabulate the maps for speeds in [lo, hi] [rad/s] (clamped to the grid)."""
        g = self.grid.speeds
        lo, hi = max(lo, g[0]), min(hi, g[-1])
        if len(g) == 1 or hi <= lo:
            self.edges = np.array([lo])
            self.P = self.exact(lo)[None]
            return self
        k0 = int(np.clip(np.searchsorted(g, lo, side="right") - 1, 0, len(g) - 2))
        k1 = int(np.clip(np.searchsorted(g, hi, side="left"), 1, len(g) - 1))
        edges, mats = [], []
        cache = {}

        def node(w):
            if w not in cache:
                if len(cache) >= MAX_MAP_NODES:
                    from bevelrotor import BevelRotorError

                    rpm = np.pi / 30
                    raise BevelRotorError(
                        f"speed range {g[k0] / rpm:.6g}..{g[k1] / rpm:.6g} rpm: the one-step maps at step "
                        f"{self.h:g} s need more than {MAX_MAP_NODES} nodes (about "
                        f"{MAX_MAP_NODES * self.nx * (self.nx + 2 * len(self.nu)) * 8 / 1e6:.0f} MB): "
                        "narrow the speed range"
                    )
                cache[w] = self.exact(w)
            return cache[w]

        for k in range(k0, k1):
            stack = [(g[k], g[k + 1], 0)]
            cells = []
            while stack:
                a, b, depth = stack.pop()
                Pn = [node(a + t * (b - a)) for t in _NODE_T]
                test = node(a + _TEST_T * (b - a))
                approx = np.tensordot(lagrange_weights(_TEST_T), np.array(Pn), axes=1)
                err = self._rel_error(approx, test)
                if err > self.tol and depth < _MAX_SPLIT:
                    m = 0.5 * (a + b)
                    stack += [(m, b, depth + 1), (a, m, depth + 1)]
                    continue
                self.max_error = max(self.max_error, err)
                cells.append((a, b, Pn))
            for a, b, Pn in sorted(cells, key=lambda c: c[0]):
                if not edges:
                    edges.append(a)
                    mats.append(Pn[0])
                edges.append(b)
                mats += Pn[1:]
            if progress:
                progress(k - k0 + 1, k1 - k0)
        self.edges = np.array(edges)
        self.P = np.ascontiguousarray(np.array(mats))
        return self

    @property
    def n_cells(self) -> int:
        return max(len(self.edges) - 1, 0)

    def locate(self, speeds):
        """Index of the first node of each speed's sub-cell (nodes 3c..3c+3) and the 4 weights."""
        speeds = np.asarray(speeds, float)
        if len(self.edges) == 1:
            return np.zeros(speeds.shape, int), np.ones(speeds.shape + (1,))
        w = np.clip(speeds, self.edges[0], self.edges[-1])
        c = np.clip(np.searchsorted(self.edges, w, side="right") - 1, 0, len(self.edges) - 2)
        t = (w - self.edges[c]) / (self.edges[c + 1] - self.edges[c])
        return 3 * c, lagrange_weights(t)

    def at(self, speed: float) -> np.ndarray:
        """The interpolated one-step map at ``speed`` [rad/s]."""
        i, w = self.locate(np.array([speed]))
        k = w.shape[-1]
        return np.tensordot(w[0], self.P[i[0] : i[0] + k], axes=1)


def forcing(props: Propagators, first, weights, gamma, chunk=None) -> np.ndarray:
    """Per-step load contributions f_n = sum_k w_k sum_l Re(gamma_l Phi_l,k) (N, nx).

    They do not depend on the state, so they are formed for all steps at once; the march is
    then x_n+1 = E(Omega_m) x_n + f_n."""
    nx = props.nx
    N = len(first)
    L = gamma.shape[1]
    f = np.zeros((N, nx))
    if L == 0:
        return f
    k = weights.shape[-1]
    g = np.empty((N, 2 * L))
    g[:, 0::2] = gamma.real
    g[:, 1::2] = gamma.imag
    F = props.P[:, :, nx:]  # (nodes, nx, 2L)
    first = np.asarray(first)
    order = np.argsort(first, kind="stable")
    cells, starts = np.unique(first[order], return_index=True)
    ends = np.r_[starts[1:], N]
    for c, a, b in zip(cells, starts, ends):
        idx = order[a:b]  # the steps in this sub-cell
        for j in range(k):
            f[idx] += (weights[idx, j, None] * g[idx]) @ F[c + j].T
    return f


def march(props: Propagators, x0, first, weights, f, out_rows, progress=None, chunk=20000, kick=None):
    """March x_n+1 = E_n x_n + f_n; returns the outputs (N+1, p) and the final state.

    ``first``/``weights`` (per *block* of steps, from :meth:`Propagators.locate` at the block
    midpoint speeds): E_n = sum_k w_k E_k is blended once per block and used for its steps
    (``len(f) / len(first)`` steps per block, the last block possibly shorter); ``f`` (N, nx) from
    :func:`forcing`; ``out_rows`` (p, nx) output rows applied to every state (recorded at every
    step: envelopes need every sample).

    ``kick = (Dv, alpha, h)``: the angular-acceleration term x' = ... + alpha(t) D x with
    D = [[0, 0], [Dv, 0]] (Dv = -M^-1 K_st, n x n) by Strang splitting around each step:
    x <- (I + h/2 alpha_n D) x before and after it (exact flows of the kick, D^2 = 0), alpha_n
    (N,) the rate at the step midpoint. Second order and explicit; the kick is ~1e-3 of the
    stiffness, far inside the splitting's stability.
    """
    nx = props.nx
    N = len(f)
    nb = len(first)
    K = -(-N // nb)
    k = weights.shape[-1]
    E = np.ascontiguousarray(props.P[:, :, :nx])
    x = np.array(x0, dtype=float)
    Y = np.empty((N + 1, out_rows.shape[0]))
    Y[0] = out_rows @ x
    chunk = max(K, (chunk // K) * K)
    buf = np.empty((min(chunk, N), nx))
    Eb = np.empty((nx, nx))
    merged = False
    if kick is not None:
        Dv, alpha, hk = kick
        half = 0.5 * hk * np.asarray(alpha, float)
        nh = nx // 2
        tmp = np.empty(nx)
        kv = np.empty(nh)
        if not np.any(half):
            kick = None
        # The kick changes velocities only: when no output reads a velocity, the closing half
        # kick of step n and the opening one of step n+1 act on the same displacements and are
        # applied as one (one n x n mat-vec per step instead of two); the last is closed below.
        merged = kick is not None and not np.any(out_rows[:, nh:])
        prev = 0.0
    done = 0
    while done < N:
        m = min(chunk, N - done)
        fc = f[done : done + m]
        for s in range(m):
            n = done + s
            if n % K == 0:
                b = n // K
                a = int(first[b])
                if k == 1:
                    Eb = E[a]
                else:
                    np.dot(weights[b], E[a : a + k].reshape(k, nx * nx), out=Eb.reshape(nx * nx))
            # in place: the new state is written straight into its buffer row (no temporaries)
            row = buf[s]
            if merged:
                c = prev + half[n]
                if c:
                    np.dot(Dv, x[:nh], out=kv)
                    kv *= c
                    x[nh:] += kv  # x is the previous (already recorded) row, or the start copy
                np.dot(Eb, x, out=row)
                row += fc[s]
                prev = half[n]
            elif kick is not None and half[n]:
                tmp[:] = x
                tmp[nh:] += half[n] * (Dv @ x[:nh])
                np.dot(Eb, tmp, out=row)
                row += fc[s]
                row[nh:] += half[n] * (Dv @ row[:nh])
            else:
                np.dot(Eb, x, out=row)
                row += fc[s]
            x = row
        x = x.copy()  # the buffer is reused by the next chunk
        Y[done + 1 : done + m + 1] = buf[:m] @ out_rows.T
        done += m
        if progress:
            progress(done, N)
    if merged and prev:
        x[nh:] += prev * (Dv @ x[:nh])  # the last step's closing half kick
    return Y, x.copy()


def reference(grid, b, nu, amplitude, profile, t_eval, x0=None, rtol=1e-9, atol=None, method="Radau", accel_term=True):
    """The same equations integrated by ``scipy.integrate.solve_ivp`` (implicit, exact Jacobian).

    An independent check of the stepping: A(Omega(t), Omega'(t)) from the same grid at every t
    (the grid's interpolation of its matrices, built once, plus Omega' times the K_st block
    unless ``accel_term`` is False), the loads Re(a_l(t) e^{j nu_l phi(t)} b_l) evaluated exactly
    at t (no frozen speed, no interpolated map). ``amplitude(l, speed, accel)`` gives a_l.
    Returns the states at ``t_eval`` (len(t_eval), nx).
    """
    from scipy.integrate import solve_ivp

    nx = b.shape[0]
    n = nx // 2
    As = np.array([grid.state_matrix(w) for w in grid.speeds])
    sp = grid.speeds
    Dst = np.zeros((nx, nx))
    if accel_term:
        Dst[n:, :n] = grid.accel_block()

    def A_of(t):
        w = float(profile.speed(t))
        ac = float(profile.accel(t)) * Dst
        if len(sp) == 1:
            return As[0] + (w - sp[0]) * _gyro_block(grid) + ac
        j, wt = grid.weights(w)
        return np.tensordot(wt, As[j : j + len(wt)], axes=1) + ac

    def rhs(t, x):
        w, a, ph = float(profile.speed(t)), float(profile.accel(t)), float(profile.angle(t))
        f = np.zeros(nx)
        for l in range(b.shape[1]):
            f += (amplitude(l, w, a) * np.exp(1j * nu[l] * ph) * b[:, l]).real
        return A_of(t) @ x + f

    if atol is None:
        # a small fraction of the forced response scale: |b| / w^2 (displacement), |b| / w (velocity)
        w_hi = max(float(np.max(profile.speed(t_eval))), 1.0)
        amp = float(np.max(np.abs([amplitude(l, w_hi, 0.0) for l in range(b.shape[1])]))) if b.shape[1] else 1.0
        scale = np.abs(b[n:]).max() * amp
        atol = np.r_[np.full(n, 1e-6 * rtol * scale / w_hi**2), np.full(n, 1e-6 * rtol * scale / w_hi)]
    x0 = np.zeros(nx) if x0 is None else x0
    sol = solve_ivp(
        rhs, (t_eval[0], t_eval[-1]), x0, method=method, t_eval=t_eval, rtol=rtol, atol=atol, jac=lambda t, x: A_of(t)
    )
    if not sol.success:
        raise RuntimeError(f"solve_ivp: {sol.message}")
    return sol.y.T


def _gyro_block(grid):
    n = grid.n
    out = np.zeros((2 * n, 2 * n))
    out[n:, n:] = -grid._Minv @ grid.G1
    return out

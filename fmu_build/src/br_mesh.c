/*
 * br_mesh.c - the periodic gear mesh of a fixed-speed FMU (see br_mesh.h).
 *
 * One Co-Simulation sub-step t0 -> t1 = t0 + hs (trapezoidal rule):
 *
 *     (I - hs/2 A + hs/2 dk1 b c^T) x1 = (I + hs/2 A) x0 + hs/2 (B (u0 + u1) + b (s0 + k1 e1)),
 *
 * s0 = s(t0, x0), dk1 = k(tau1) - k0, k1 e1 = k(tau1) e(tau1).  With
 * [P | G | z] = (I - hs/2 A)^-1 [I + hs/2 A | hs/2 B | b] (one factorisation per sub-step size):
 *     y = P x0 + G (u0 + u1) + hs/2 (s0 + k1 e1) z,
 *     x1 = y - (hs/2 dk1 (c . y) / (1 + hs/2 dk1 (c . z))) z.
 * This is bevelrotor.analysis.mesh_transient.integrate's Newmark step (average acceleration,
 * Sherman-Morrison on the same rank-one term) in the exported state coordinates.
 */
#include "br_mesh.h"

#include <string.h>

#include "model_data.h"

static const size_t mx = (size_t)MODEL_NX;
static const size_t mu = (size_t)MODEL_NU;
static const size_t my = (size_t)MODEL_NY;
#define NC (mx + mu + 1u) /* columns of [P | G | z] */
#define BR_MESH_RTOL 1e-14

typedef char br_check_mesh_b[(sizeof(MODEL_MESH_B) / sizeof(double) >= (size_t)MODEL_NX) ? 1 : -1];
typedef char br_check_mesh_k[(sizeof(MODEL_MESH_K) / sizeof(double) >= 2u * (MODEL_MESH_NH + 1u)) ? 1 : -1];

typedef struct {
    double h;   /* sub-step the factors are for (0: none yet) */
    double *S;  /* NX x NX work: I - h/2 A, overwritten by its factors */
    double *Q;  /* NX x NC: [(I - h/2 A)^-1 | unused | z = (I - h/2 A)^-1 b] */
    double *r;  /* NX */
    double *y;  /* NX */
    double *ue; /* NU: u0 + u1 */
} BrMesh;

static BrMesh *MS(const BrModel *m) { return (BrMesh *)m->mesh; }
static double dabs(double v) { return v < 0.0 ? -v : v; }

int br_mesh_create(BrModel *m)
{
    BrMesh *w;
    if (!m->cs) return 0;
    w = (BrMesh *)m->calloc_fn(1, sizeof(BrMesh));
    if (!w) return 1;
    m->mesh = w;
    w->S = (double *)m->calloc_fn(mx * mx + 1u, sizeof(double));
    w->Q = (double *)m->calloc_fn(mx * NC + 1u, sizeof(double));
    w->y = (double *)m->calloc_fn(mx + 1u, sizeof(double));
    w->r = (double *)m->calloc_fn(mx + 1u, sizeof(double));
    w->ue = (double *)m->calloc_fn(mu + 1u, sizeof(double));
    return (!w->S || !w->Q || !w->y || !w->r || !w->ue) ? 1 : 0;
}

void br_mesh_destroy(BrModel *m)
{
    BrMesh *w = MS(m);
    if (!w) return;
    if (w->S) m->free_fn(w->S);
    if (w->Q) m->free_fn(w->Q);
    if (w->y) m->free_fn(w->y);
    if (w->r) m->free_fn(w->r);
    if (w->ue) m->free_fn(w->ue);
    m->free_fn(w);
    m->mesh = NULL;
}

/* k(tau) - k0 and e(tau) from the series at tau = omega t (br_mesh_fourier) */
static void series(double t, double *dk, double *e)
{
    br_mesh_fourier(MODEL_MESH_OMEGA * t, (unsigned)MODEL_MESH_NH, MODEL_MESH_K, MODEL_MESH_E, dk, e);
}

double br_mesh_dk(double t)
{
    double dk, e;
    series(t, &dk, &e);
    return dk;
}

static double cdot(const double *x)
{
    size_t j;
    double s = 0.0;
    for (j = 0; j < mx; ++j) s += MODEL_MESH_C[j] * x[j];
    return s;
}

double br_mesh_force(double t, const double *x)
{
    double dk, e;
    series(t, &dk, &e);
    return -dk * cdot(x) + (MODEL_MESH_K[0] + dk) * e;
}

void br_mesh_add_derivatives(const BrModel *m, double *dx)
{
    const double s = br_mesh_force(m->time, m->x);
    size_t i;
    for (i = 0; i < mx; ++i) dx[i] += MODEL_MESH_B[i] * s;
}

double br_mesh_output(const BrModel *m, size_t i)
{
    if (i >= my || MODEL_MESH_Y[i] == 0.0) return 0.0;
    return MODEL_MESH_Y[i] * br_mesh_force(m->time, m->x);
}

double br_mesh_jacobian(const BrModel *m, size_t i, size_t j, int derivative)
{
    const double col = derivative ? MODEL_MESH_B[i] : (i < my ? MODEL_MESH_Y[i] : 0.0);
    if (col == 0.0 || MODEL_MESH_C[j] == 0.0) return 0.0;
    return -br_mesh_dk(m->time) * col * MODEL_MESH_C[j];
}

static int factor(BrModel *m, const char *fn, double hs)
{
    BrMesh *w = MS(m);
    const double a = 0.5 * hs;
    size_t i, j;
    for (i = 0; i < mx; ++i) {
        for (j = 0; j < mx; ++j) {
            const double aij = MODEL_A[i * mx + j];
            w->S[i * mx + j] = (i == j ? 1.0 : 0.0) - a * aij;
            w->Q[i * NC + j] = i == j ? 1.0 : 0.0;
        }
        for (j = 0; j < mu; ++j) w->Q[i * NC + mx + j] = 0.0;
        w->Q[i * NC + mx + mu] = MODEL_MESH_B[i];
    }
    if (br_solve_n(mx, w->S, NC, w->Q, BR_MESH_RTOL) != 0) {
        w->h = 0.0;
        return br_fail(m, "%s: the mesh step matrix I - h/2 A is singular for the sub-step %.17g s", fn, hs);
    }
    w->h = hs;
    return 0;
}

/* u_eff at time t of a step starting at tc: held or ramped input plus the source */
static void inputs_at(const BrModel *m, double tc, double t, double *ue, int add)
{
    size_t j;
    for (j = 0; j < mu; ++j) {
        double v = m->u[j] + (m->haveDu ? m->du[j] * (t - tc) : 0.0);
        if (MODEL_HAS_SOURCE && j == (size_t)MODEL_SRC_INPUT && m->srcAmp != 0.0) {
            double s, c;
            br_sincos(m->srcOmega * t, &s, &c);
            v += m->srcAmp * s;
        }
        ue[j] = add ? ue[j] + v : v;
    }
}

int br_mesh_do_step(BrModel *m, const char *fn, double tc, double h)
{
    BrMesh *w = MS(m);
    const double r = h / MODEL_MESH_MAX_STEP;
    size_t n, k, i, j;
    double hs, cz = 0.0;
    if (!w) return br_fail(m, "%s: no mesh buffers (not a Co-Simulation instance)", fn);
    if (!(r < 1e9))
        return br_fail(m, "%s: communicationStepSize = %g s is more than 1e9 mesh sub-steps of %g s", fn, h,
                       (double)MODEL_MESH_MAX_STEP);
    n = (size_t)r;
    if ((double)n < r * (1.0 - 1e-9)) n++; /* a step of k max steps (up to round-off) is k sub-steps */
    if (n == 0) n = 1;
    hs = h / (double)n;
    if (w->h == 0.0 || dabs(hs - w->h) > 1e-12 * hs) {
        if (factor(m, fn, hs)) return 1;
    }
    for (j = 0; j < mx; ++j) cz += MODEL_MESH_C[j] * w->Q[j * NC + mx + mu];
    for (k = 0; k < n; ++k) {
        const double t0 = tc + (double)k * hs, t1 = (k + 1 == n) ? tc + h : tc + (double)(k + 1) * hs;
        const double a = 0.5 * w->h;
        double dk0, e0, dk1, e1, cx, cy, f;
        series(t0, &dk0, &e0);
        series(t1, &dk1, &e1);
        inputs_at(m, tc, t0, w->ue, 0);
        inputs_at(m, tc, t1, w->ue, 1);
        cx = cdot(m->x);
        /* r = 2 A x0 + B (u0 + u1) + b (-(dk0 + dk1) c.x0 + k0 e0 + k1 e1); the increment form
         * (I - a A(t1)) (x1 - x0) = a r keeps the round-off of the update relative to x1 - x0 */
        f = -(dk0 + dk1) * cx + (MODEL_MESH_K[0] + dk0) * e0 + (MODEL_MESH_K[0] + dk1) * e1;
        for (i = 0; i < mx; ++i) {
            double s = 0.0;
            for (j = 0; j < mx; ++j) s += MODEL_A[i * mx + j] * m->x[j];
            for (j = 0; j < mu; ++j) s += 0.5 * MODEL_B[i * mu + j] * w->ue[j];
            w->r[i] = 2.0 * s + f * MODEL_MESH_B[i];
        }
        for (i = 0; i < mx; ++i) {
            const double *q = w->Q + i * NC;
            double s = 0.0;
            for (j = 0; j < mx; ++j) s += q[j] * w->r[j];
            w->y[i] = a * s;
        }
        cy = cdot(w->y);
        f = a * dk1 * cy / (1.0 + a * dk1 * cz);
        for (i = 0; i < mx; ++i) m->x[i] += w->y[i] - f * w->Q[i * NC + mx + mu];
        if (!br_all_finite(mx, m->x))
            return br_fail(m, "%s: state became non-finite at t = %.17g", fn, t1);
    }
    if (m->haveDu) {
        for (i = 0; i < mu; ++i) m->u[i] += m->du[i] * h; /* input at the end of the ramp */
    }
    return 0;
}

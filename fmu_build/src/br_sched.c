/*
 * br_sched.c - speed-scheduled model: interpolated A(omega), unbalance from the integrated angle,
 * and the Co-Simulation step (see br_sched.h and docs/runup.md, "Speed-scheduled FMU").
 *
 * Co-Simulation: the exponential midpoint integrator of bevelrotor.analysis.runup_step, with the
 * same tables.  One internal step h0 (MODEL_SCHED_H, the table's step) from t_n:
 *
 *     x_n+1 = E(omega_b) x_n + sum_l Re(gamma_l Phi_l(omega_m)) + G0(omega_m) u + G1(omega_m) du
 *
 * omega_m the speed at the step midpoint (loads, inputs), omega_b the speed at the midpoint of the
 * current block of MODEL_SCHED_REFREEZE steps (E, blended once per block), gamma_l from omega_m,
 * alpha and the exact angle phi_n.  E, Phi, G0, G1 are the one-step maps tabulated at cubic
 * Lagrange nodes of sub-cells of the speed grid (exact for the frozen speed, interpolated to
 * 1e-9 per block), computed by scipy at export.  The speed over a communication step is the
 * input's ramp omega(t) = omega_c + alpha (t - tc); a step is a whole number of internal steps.
 */
#include "br_sched.h"

#include <stdio.h>
#include <string.h>

#include "model_data.h"

#define NQ ((size_t)MODEL_SCHED_NQ)
#define NH ((size_t)MODEL_SCHED_NQ / 2u)
#define NL ((size_t)MODEL_SCHED_NL)
#define NG ((size_t)MODEL_SCHED_NG)
#define NE ((size_t)MODEL_SCHED_NE)
#define NCOL ((size_t)MODEL_SCHED_NCOL) /* NQ + 2 NL + 2 NU */
#define NF (NCOL - NQ)
#define NPN (NE > 1 ? 3u * (NE - 1u) + 1u : 1u) /* propagator nodes */
#define PHI ((size_t)MODEL_SCHED_NQ)           /* index of the angle state */
#define IW ((size_t)MODEL_SCHED_IN_SPEED)
#define IA ((size_t)MODEL_SCHED_IN_ALPHA)
#define NU_ ((size_t)MODEL_NU)
#define BR_PI 3.14159265358979323846
#if defined(__GNUC__)
#define BR_RESTRICT __restrict__
#else
#define BR_RESTRICT restrict
#endif

#ifndef MODEL_SCHED_MESH
#define MODEL_SCHED_MESH 0
#endif

typedef char br_check_sched_nx[(MODEL_NX == MODEL_SCHED_NQ + 1) ? 1 : -1];
typedef char br_check_sched_ncol[(MODEL_SCHED_NCOL == MODEL_SCHED_NQ + 2 * MODEL_SCHED_NL + 2 * MODEL_NU) ? 1 : -1];

#define BR_RES_MAGIC "BRSCHED1"

typedef struct {
    double par[2 * MODEL_SCHED_NL + 1];
    double *Alow; /* NG x NH x NQ: lower block rows of A at each grid speed */
    double *PE;   /* NPN x NQ x NQ: E per propagator node */
    double *PF;   /* NPN x NQ x NF: [Re Phi_l, -Im Phi_l | G0 | G1] per propagator node */
    double wF;    /* speed of the current F blend */
    double *Eb;   /* NQ x NQ: E blended for the current block */
    double *F;    /* NQ x NF: forcing columns blended at the step midpoint */
    double g[2 * MODEL_SCHED_NL + 2 * MODEL_NU + 1];
    double xn[MODEL_SCHED_NQ];
    double xk[MODEL_SCHED_NQ]; /* the state after the first half kick */
    int blockValid;
    unsigned blockLeft;
    double blockAlpha, blockSpeed, nextSpeed;
#if MODEL_SCHED_MESH
    double *Ab;  /* NH x NQ: lower rows of A (+ alpha D_v) frozen for the current Newmark block */
    double *Sn;  /* NH x NH work: I - h/2 A_v - h^2/4 A_q, overwritten by its factors */
    double *Qn;  /* NH x (NH + 1): [S^-1 | S^-1 M^-1 w] */
    double acc[MODEL_SCHED_NQ / 2]; /* the Newmark acceleration carried between steps */
    double qt[MODEL_SCHED_NQ];      /* [q~; v~] predictors */
    double rn[MODEL_SCHED_NQ / 2];
    int accValid;
#endif
} BrSched;


static double dabs(double v) { return v < 0.0 ? -v : v; }
static int is_finite(double v) { return (v - v) == 0.0; }

static BrSched *S(const BrModel *m) { return (BrSched *)m->sched; }

/* ------------------------------------------------------------------------- */
/* resources                                                                 */

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* the file path of resources/<MODEL_SCHED_RESOURCE> from an FMI 2 URI or FMI 3 path */
static int resource_path(const char *loc, int isUri, char *out, size_t cap)
{
    size_t k = 0;
    const char *p = loc;
    if (isUri) {
        if (strncmp(p, "file://", 7) == 0) {
            p += 7;
            if (strncmp(p, "localhost/", 10) == 0) p += 9;
        } else if (strncmp(p, "file:", 5) == 0) {
            p += 5;
        }
    }
    while (*p && k + 1 < cap) {
        if (isUri && p[0] == '%' && hexval(p[1]) >= 0 && hexval(p[2]) >= 0) {
            out[k++] = (char)(hexval(p[1]) * 16 + hexval(p[2]));
            p += 3;
        } else {
            out[k++] = *p++;
        }
    }
    if (k > 0 && out[k - 1] != '/' && k + 1 < cap) out[k++] = '/';
    if (k + sizeof(MODEL_SCHED_RESOURCE) > cap) return 1;
    memcpy(out + k, MODEL_SCHED_RESOURCE, sizeof(MODEL_SCHED_RESOURCE));
    return 0;
}

static int read_doubles(FILE *f, double *dst, size_t n)
{
    return fread(dst, sizeof(double), n, f) == n ? 0 : 1;
}

int br_sched_load(BrModel *m, const char *fn, const char *location, int isUri)
{
    char path[4096], head[8 + BR_GUID_CAP];
    FILE *f;
    BrSched *s;
    size_t npn = NPN;
    int bad;
    m->sched = m->calloc_fn(1, sizeof(BrSched));
    if (!m->sched) return br_fail(m, "%s: out of memory", fn);
    s = S(m);
    if (!location || !location[0])
        return br_fail(m, "%s: no resource location given: the speed-scheduled FMU needs resources/%s", fn,
                    MODEL_SCHED_RESOURCE);
    if (resource_path(location, isUri, path, sizeof(path)))
        return br_fail(m, "%s: resource location too long", fn);
    f = fopen(path, "rb");
    if (!f) return br_fail(m, "%s: cannot open the schedule tables %s", fn, path);
    bad = fread(head, 1, sizeof(head), f) != sizeof(head) || memcmp(head, BR_RES_MAGIC, 8) != 0 ||
          memcmp(head + 8, MODEL_GUID, sizeof(MODEL_GUID)) != 0;
    if (bad) {
        fclose(f);
        return br_fail(m, "%s: %s is not the schedule table of this FMU (magic or GUID differ)", fn, path);
    }
    s->Alow = (double *)m->calloc_fn(NG * NH * NQ, sizeof(double));
    if (m->cs) {
        s->PE = (double *)m->calloc_fn(npn * NQ * NQ, sizeof(double));
        s->PF = (double *)m->calloc_fn(npn * NQ * NF, sizeof(double));
        s->Eb = (double *)m->calloc_fn(NQ * NQ, sizeof(double));
        s->F = (double *)m->calloc_fn(NQ * NF, sizeof(double));
    }
#if MODEL_SCHED_MESH
    if (m->cs) {
        s->Ab = (double *)m->calloc_fn(NH * NQ, sizeof(double));
        s->Sn = (double *)m->calloc_fn(NH * NH, sizeof(double));
        s->Qn = (double *)m->calloc_fn(NH * (NH + 1u), sizeof(double));
        if (!s->Ab || !s->Sn || !s->Qn) {
            fclose(f);
            return br_fail(m, "%s: out of memory for the mesh step", fn);
        }
    }
#endif
    if (!s->Alow || (m->cs && (!s->PE || !s->PF || !s->Eb || !s->F))) {
        fclose(f);
        return br_fail(m, "%s: out of memory for the schedule tables", fn);
    }
    bad = read_doubles(f, s->Alow, NG * NH * NQ);
    if (!bad && m->cs) bad = read_doubles(f, s->PE, npn * NQ * NQ);
    if (!bad && m->cs) bad = read_doubles(f, s->PF, npn * NQ * NF);
    fclose(f);
    if (bad) return br_fail(m, "%s: %s is truncated", fn, path);
    if (!br_all_finite(NG * NH * NQ, s->Alow) ||
        (m->cs && !(br_all_finite(npn * NQ * NQ, s->PE) && br_all_finite(npn * NQ * NF, s->PF))))
        return br_fail(m, "%s: %s holds non-finite numbers", fn, path);
    br_sched_reset(m);
    return 0;
}

void br_sched_destroy(BrModel *m)
{
    BrSched *s = S(m);
    if (!s) return;
    if (s->Alow) m->free_fn(s->Alow);
    if (s->PE) m->free_fn(s->PE);
    if (s->PF) m->free_fn(s->PF);
    if (s->Eb) m->free_fn(s->Eb);
    if (s->F) m->free_fn(s->F);
#if MODEL_SCHED_MESH
    if (s->Ab) m->free_fn(s->Ab);
    if (s->Sn) m->free_fn(s->Sn);
    if (s->Qn) m->free_fn(s->Qn);
#endif
    m->free_fn(s);
    m->sched = NULL;
}

void br_sched_reset(BrModel *m)
{
    size_t k;
    BrSched *s = S(m);
    if (!s) return;
    for (k = 0; k < 2 * NL; ++k) s->par[k] = MODEL_PARAM_DEFAULT[k];
    m->u[IW] = MODEL_SCHED_SPEEDS[0];
    s->blockValid = 0;
#if MODEL_SCHED_MESH
    s->accValid = 0;
#endif
}

void br_sched_invalidate(BrModel *m)
{
    if (S(m)) S(m)->blockValid = 0;
#if MODEL_SCHED_MESH
    if (S(m)) S(m)->accValid = 0; /* a restored state: the acceleration from its equation again */
#endif
}

int br_sched_check_input(BrModel *m, const char *fn, size_t k, double value)
{
    const double lo = MODEL_SCHED_SPEEDS[0], hi = MODEL_SCHED_SPEEDS[NG - 1];
    if (k != IW || !is_finite(value)) return 0;
    if (!(value >= lo * (1 - 1e-12) && value <= hi * (1 + 1e-12)))
        return br_fail(m,
                    "%s: %s = %.6g rad/s (%.6g rpm) is outside the speed grid of this FMU, "
                    "%.6g..%.6g rad/s (%.6g..%.6g rpm); export it with a wider speed range",
                    fn, MODEL_VR_NAME[MODEL_SCHED_VR_SPEED], value, value * 30 / BR_PI, lo, hi,
                    lo * 30 / BR_PI, hi * 30 / BR_PI);
    return 0;
}

int br_sched_check_param(BrModel *m, const char *fn, size_t k, double value)
{
    (void)m;
    (void)fn;
    (void)k;
    (void)value;
    return 0;
}

double br_sched_get_param(const BrModel *m, size_t k) { return S(m)->par[k]; }

void br_sched_set_param(BrModel *m, size_t k, double value) { S(m)->par[k] = value; }

/* ------------------------------------------------------------------------- */
/* model equations                                                           */

/* cell k and fraction t of speed w on the sorted nodes v[0..n-1] (clamped) */
static size_t locate(const double *v, size_t n, double w, double *t)
{
    size_t lo = 0, hi = n - 1;
    if (n < 2) {
        *t = 0.0;
        return 0;
    }
    if (w <= v[0]) {
        *t = 0.0;
        return 0;
    }
    if (w >= v[n - 1]) {
        *t = 1.0;
        return n - 2;
    }
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (v[mid] <= w) lo = mid;
        else hi = mid;
    }
    *t = (w - v[lo]) / (v[lo + 1] - v[lo]);
    return lo;
}

/* the coefficient interpolation of bevelrotor.analysis.speed_grid.stencil_weights: cubic Lagrange
 * through grid speeds first..first+3 (k-1..k+2 for the cell k, shifted inwards at the ends),
 * linear on fewer than four speeds; *nw = number of weights */
static size_t grid_stencil(double w, double wt[4], size_t *nw)
{
    const double *sp = MODEL_SCHED_SPEEDS;
    double t;
    size_t k, j0, i, j;
    if (NG < 2) {
        wt[0] = 1.0;
        *nw = 1;
        return 0;
    }
    if (w < sp[0]) w = sp[0];
    if (w > sp[NG - 1]) w = sp[NG - 1];
    k = locate(sp, NG, w, &t);
    if (NG < 4) {
        wt[0] = 1.0 - t;
        wt[1] = t;
        *nw = 2;
        return k;
    }
    j0 = k > 0 ? k - 1 : 0;
    if (j0 > NG - 4) j0 = NG - 4;
    for (i = 0; i < 4; ++i) {
        wt[i] = 1.0;
        for (j = 0; j < 4; ++j)
            if (j != i) wt[i] *= (w - sp[j0 + j]) / (sp[j0 + i] - sp[j0 + j]);
    }
    *nw = 4;
    return j0;
}

/* v[0..NH) += c * Dv q[0..NH): the angular-acceleration stiffness term -M^-1 K_st q, scaled */
static void accel_term(const double *q, double *v, double c)
{
    size_t i, j;
    if (c == 0.0) return;
    for (i = 0; i < NH; ++i) {
        double acc = 0.0;
        for (j = 0; j < NH; ++j) acc += MODEL_SCHED_DV[i * NH + j] * q[j];
        v[i] += c * acc;
    }
}

#if !MODEL_SCHED_MESH
/* the kick x <- (I + c D) x, D = [[0, 0], [Dv, 0]] (exact: D^2 = 0) */
static void accel_kick(double *x, double c) { accel_term(x, x + NH, c); }
#endif

/* Re(gamma_l), Im(gamma_l): the complex force amplitude of load l at speed w, rate a, angle phi */
static void gamma_of(const BrSched *s, size_t l, double w, double a, double phi, double *gr,
                     double *gi)
{
    const double r = MODEL_SCHED_LOAD_RATIO[l];
    const double me = s->par[2 * l];
    double sn, cs, ar, ai, pr, pi;
    br_sincos(MODEL_SCHED_LOAD_NU[l] * phi + s->par[2 * l + 1], &sn, &cs);
    ar = r * w * r * w;
    ai = -r * a;
    pr = me * cs;
    pi = me * sn;
    *gr = ar * pr - ai * pi;
    *gi = ar * pi + ai * pr;
}


#if MODEL_SCHED_MESH
/* ------------------------------------------------------------------------- */
/* periodic mesh (bevelrotor.export.sched_mesh): u = -(k(tau) - k0) w.q + k(tau) e(tau) along
 * M^-1 w, tau = MODEL_SCHED_MESH_ORDER phi                                                      */

/* k(tau) - k0 and e(tau) at the rotor-1 angle phi (br_mesh_fourier) */
static void mesh_series(double phi, double *dk, double *e)
{
    br_mesh_fourier(MODEL_SCHED_MESH_ORDER * phi, (unsigned)MODEL_SCHED_MESH_NH, MODEL_SCHED_MESH_K,
                    MODEL_SCHED_MESH_E, dk, e);
}

static double wdot(const double *q)
{
    size_t j;
    double d = 0.0;
    for (j = 0; j < NH; ++j) d += MODEL_SCHED_MESH_W[j] * q[j];
    return d;
}

/* the mesh force u [N] at angle phi and displacements q */
static double mesh_force(double phi, const double *q)
{
    double dk, e;
    mesh_series(phi, &dk, &e);
    return -dk * wdot(q) + (MODEL_SCHED_MESH_K[0] + dk) * e;
}
#endif

void br_sched_derivatives(const BrModel *m, double *dx)
{
    const BrSched *s = S(m);
    const double w = m->u[IW], a = m->u[IA], phi = m->x[PHI];
    double wt[4];
    size_t nw;
    const size_t k0 = grid_stencil(w, wt, &nw);
    size_t i, j, l, c;
    for (i = 0; i < NH; ++i) dx[i] = m->x[NH + i];
    for (i = 0; i < NH; ++i) {
        double acc = 0.0;
        for (c = 0; c < nw; ++c) {
            const double *Ar = s->Alow + (k0 + c) * NH * NQ + i * NQ;
            double sc = 0.0;
            for (j = 0; j < NQ; ++j) sc += Ar[j] * m->x[j];
            acc += wt[c] * sc;
        }
        dx[NH + i] = acc;
    }
    accel_term(m->x, dx + NH, a); /* v' += alpha (-M^-1 K_st) q */
    dx[PHI] = 0.0;
    for (i = NH; i < NQ + 1; ++i) {
        for (j = 0; j < NU_; ++j) dx[i] += MODEL_B[i * MODEL_NU + j] * m->u[j];
    }
    for (l = 0; l < NL; ++l) {
        double gr, gi;
        gamma_of(s, l, w, a, phi, &gr, &gi);
        for (i = 0; i < NH; ++i)
            dx[NH + i] += gr * MODEL_SCHED_LOAD_BR[l * NH + i] - gi * MODEL_SCHED_LOAD_BI[l * NH + i];
    }
#if MODEL_SCHED_MESH
    {
        const double um = mesh_force(phi, m->x);
        for (i = 0; i < NH; ++i) dx[NH + i] += MODEL_SCHED_MESH_BV[i] * um;
    }
#endif
}

/* ------------------------------------------------------------------------- */
/* Co-Simulation                                                             */

#if !MODEL_SCHED_MESH /* the exponential integrator (a periodic mesh steps with Newmark below) */
/* cubic Lagrange weights at nodes 0, 1/3, 2/3, 1 */
static void lagrange(double t, double wt[4])
{
    static const double n[4] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0};
    size_t i, j;
    for (i = 0; i < 4; ++i) {
        wt[i] = 1.0;
        for (j = 0; j < 4; ++j)
            if (j != i) wt[i] *= (t - n[j]) / (n[i] - n[j]);
    }
}

/* out (n doubles) = sum_k w_k T_k at speed w (clamped to the table), T_k the n-double table of
 * propagator node k (contiguous, restrict pointers) */
static void blend(const double *BR_RESTRICT T, size_t n, double w, double *BR_RESTRICT out)
{
    double wt[4] = {1.0, 0.0, 0.0, 0.0}, t;
    const size_t nw = NE > 1 ? 4u : 1u;
    size_t c, j;
    const double *BR_RESTRICT t0;
    c = locate(MODEL_SCHED_EDGES, NE, w, &t);
    if (nw == 4) lagrange(t, wt);
    t0 = T + 3 * c * n;
    if (nw == 1) {
        for (j = 0; j < n; ++j) out[j] = t0[j];
        return;
    }
    {
        /* one pass, four read streams, one write: the tables come from memory, not cache */
        const double *BR_RESTRICT t1 = t0 + n, *BR_RESTRICT t2 = t0 + 2 * n, *BR_RESTRICT t3 = t0 + 3 * n;
        const double w0 = wt[0], w1 = wt[1], w2 = wt[2], w3 = wt[3];
        for (j = 0; j < n; ++j) out[j] = (w0 * t0[j] + w1 * t1[j]) + (w2 * t2[j] + w3 * t3[j]);
    }
}

/* y = M x for the NQ x NQ block (compile-time size).  Four independent partial sums per row:
 * with two (one SSE2 vector accumulator after vectorisation) the row sum is one chain of
 * dependent additions, latency-bound, and its speed depended on where the linker happened to
 * place the loop (measured: the same code 11 us or 17-24 us per doStep in two builds, which made
 * the FMI 3.0 binary ~1.5x slower than the FMI 2.0 one); four sums keep the adder pipeline full
 * in any placement. */
static void matvec_q(const double *BR_RESTRICT M, const double *BR_RESTRICT x, double *BR_RESTRICT y)
{
    size_t i, j;
    for (i = 0; i < NQ; ++i) {
        const double *BR_RESTRICT r = M + i * NQ;
        double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
        for (j = 0; j + 3 < NQ; j += 4) {
            a0 += r[j] * x[j];
            a1 += r[j + 1] * x[j + 1];
            a2 += r[j + 2] * x[j + 2];
            a3 += r[j + 3] * x[j + 3];
        }
        for (; j < NQ; ++j) a0 += r[j] * x[j];
        y[i] = (a0 + a1) + (a2 + a3);
    }
}

static int substep(BrModel *m, const char *fn, double t0, double h, double w0, double a)
{
    BrSched *s = S(m);
    const double lo = MODEL_SCHED_EDGES[0], hi = MODEL_SCHED_EDGES[NE - 1];
    const double wm = w0 + 0.5 * a * h, phi = m->x[PHI];
    size_t i, j, l;
    if (!(wm >= lo * (1 - 1e-9) && wm <= hi * (1 + 1e-9)))
        return br_fail(m,
                    "%s: the speed %.6g rad/s (%.6g rpm) at t = %.9g s (%s ramped by alpha = %g "
                    "rad/s2) is outside the speed grid %.6g..%.6g rpm of this FMU",
                    fn, wm, wm * 30 / BR_PI, t0 + 0.5 * h, MODEL_VR_NAME[MODEL_SCHED_VR_SPEED], a,
                    lo * 30 / BR_PI, hi * 30 / BR_PI);
    if (!s->blockValid || s->blockLeft == 0 || a != s->blockAlpha ||
        dabs(w0 - s->nextSpeed) > 1e-9 * (dabs(w0) + 1.0)) {
        /* a new block: E frozen at the speed of its midpoint (the run-up stepper's blocks) */
        double wb = w0 + 0.5 * a * h * (double)MODEL_SCHED_REFREEZE;
        if (wb < lo) wb = lo;
        if (wb > hi) wb = hi;
        /* at constant speed the block map is the same: blend it once */
        if (!s->blockValid || wb != s->blockSpeed) blend(s->PE, NQ * NQ, wb, s->Eb);
        s->blockSpeed = wb;
        s->blockValid = 1;
        s->blockLeft = MODEL_SCHED_REFREEZE;
        s->blockAlpha = a;
    }
    if (!s->blockValid || s->blockLeft == MODEL_SCHED_REFREEZE || wm != s->wF) {
        s->wF = wm; /* at constant speed the same columns every step */
        blend(s->PF, NQ * NF, wm < lo ? lo : (wm > hi ? hi : wm), s->F);
    }
    for (l = 0; l < NL; ++l) gamma_of(s, l, wm, a, phi, &s->g[2 * l], &s->g[2 * l + 1]);
    for (j = 0; j < NU_; ++j) {
        s->g[2 * NL + j] = m->u[j];
        s->g[2 * NL + NU_ + j] = (j == IW || j == IA) ? 0.0 : m->du[j];
    }
    s->g[2 * NL + IW] = 0.0; /* the speed and its rate drive phi only (zero columns anyway) */
    s->g[2 * NL + IA] = 0.0;
    /* Strang splitting of the angular-acceleration term (runup_step.march's kick): half a kick,
     * the exact frozen step, half a kick */
    for (i = 0; i < NQ; ++i) s->xk[i] = m->x[i];
    accel_kick(s->xk, 0.5 * h * a);
    matvec_q(s->Eb, s->xk, s->xn);
    for (i = 0; i < NQ; ++i) {
        double acc = 0.0;
        for (j = 0; j < NF; ++j) acc += s->F[i * NF + j] * s->g[j];
        s->xn[i] += acc;
    }
    accel_kick(s->xn, 0.5 * h * a);
    if (!br_all_finite(NQ, s->xn)) return br_fail(m, "%s: state became non-finite at t = %.17g", fn, t0 + h);
    for (i = 0; i < NQ; ++i) m->x[i] = s->xn[i];
    m->x[PHI] = phi + w0 * h + 0.5 * a * h * h;
    for (j = 0; j < NU_; ++j)
        if (j != IW && j != IA) m->u[j] += m->du[j] * h; /* torque inputs on their ramps */
    s->blockLeft--;
    s->nextSpeed = w0 + a * h;
    return 0;
}
#endif

#if MODEL_SCHED_MESH
/* Newmark (average acceleration) Co-Simulation with the periodic mesh: the step of
 * bevelrotor.analysis.mesh_runup / nonlinear_newmark.march in M^-1-scaled form.  Per block of
 * MODEL_SCHED_REFREEZE steps the lower rows A_b = [A_q | A_v] (the grid's cubic Lagrange blend at
 * the block's midpoint speed, A_q += alpha D_v) and S = I - h/2 A_v - h^2/4 A_q; per step
 *     q~ = q + h v + h^2/4 a,   v~ = v + h/2 a,
 *     S a1 = A_q q~ + A_v v~ + f(t1) + M^-1 w u1,   u1 = -dk1 w.(q~ + h^2/4 a1) + k1 e1,
 *     q1 = q~ + h^2/4 a1,   v1 = v~ + h/2 a1,
 * u1 solved exactly (it is linear in full contact: Sherman-Morrison on S^-1 M^-1 w). */

/* r = A_b x + sum_l Re(gamma_l) b_l + B_v u: the velocity rows without the mesh */
static void nm_rhs(const BrSched *s, const double *x, double w, double a, double phi, const double *u, double *r)
{
    size_t i, j, l;
    double g[2 * MODEL_SCHED_NL];
    for (l = 0; l < NL; ++l) gamma_of(s, l, w, a, phi, &g[2 * l], &g[2 * l + 1]);
    for (i = 0; i < NH; ++i) {
        const double *Ar = s->Ab + i * NQ;
        double acc = 0.0;
        for (j = 0; j < NQ; ++j) acc += Ar[j] * x[j];
        for (j = 0; j < NU_; ++j)
            if (j != IW && j != IA) acc += MODEL_B[(NH + i) * MODEL_NU + j] * u[j];
        for (l = 0; l < NL; ++l)
            acc += g[2 * l] * MODEL_SCHED_LOAD_BR[l * NH + i] - g[2 * l + 1] * MODEL_SCHED_LOAD_BI[l * NH + i];
        r[i] = acc;
    }
}

static int nm_block(BrModel *m, const char *fn, double wb, double a, double h)
{
    BrSched *s = S(m);
    const double gh = 0.5 * h, bh2 = 0.25 * h * h;
    double wt[4];
    size_t nw, c, i, j;
    const size_t k0 = grid_stencil(wb, wt, &nw);
    for (i = 0; i < NH * NQ; ++i) s->Ab[i] = 0.0;
    for (c = 0; c < nw; ++c) {
        const double *T = s->Alow + (k0 + c) * NH * NQ;
        for (i = 0; i < NH * NQ; ++i) s->Ab[i] += wt[c] * T[i];
    }
    for (i = 0; i < NH; ++i) {
        for (j = 0; j < NH; ++j) s->Ab[i * NQ + j] += a * MODEL_SCHED_DV[i * NH + j];
        for (j = 0; j < NH; ++j) {
            s->Sn[i * NH + j] = (i == j ? 1.0 : 0.0) - gh * s->Ab[i * NQ + NH + j] - bh2 * s->Ab[i * NQ + j];
            s->Qn[i * (NH + 1) + j] = i == j ? 1.0 : 0.0;
        }
        s->Qn[i * (NH + 1) + NH] = MODEL_SCHED_MESH_BV[i];
    }
    if (br_solve_n(NH, s->Sn, NH + 1, s->Qn, 1e-14) != 0)
        return br_fail(m, "%s: the Newmark step matrix is singular at %.6g rad/s", fn, wb);
    return 0;
}

static int substep_newmark(BrModel *m, const char *fn, double t0, double h, double w0, double a)
{
    BrSched *s = S(m);
    const double lo = MODEL_SCHED_SPEEDS[0], hi = MODEL_SCHED_SPEEDS[NG - 1];
    const double gh = 0.5 * h, bh2 = 0.25 * h * h, phi = m->x[PHI];
    const double w1 = w0 + a * h, phi1 = phi + w0 * h + 0.5 * a * h * h;
    double u1[MODEL_NU + 1], dk, e, d0, wz, um;
    size_t i, j;
    const double wm = w0 + 0.5 * a * h;
    if (!(wm >= lo * (1 - 1e-9) && wm <= hi * (1 + 1e-9)))
        return br_fail(m,
                    "%s: the speed %.6g rad/s (%.6g rpm) at t = %.9g s (%s ramped by alpha = %g "
                    "rad/s2) is outside the speed grid %.6g..%.6g rpm of this FMU",
                    fn, wm, wm * 30 / BR_PI, t0 + 0.5 * h, MODEL_VR_NAME[MODEL_SCHED_VR_SPEED], a,
                    lo * 30 / BR_PI, hi * 30 / BR_PI);
    if (!s->blockValid || s->blockLeft == 0 || a != s->blockAlpha ||
        dabs(w0 - s->nextSpeed) > 1e-9 * (dabs(w0) + 1.0)) {
        /* a new block: the linear part frozen at the speed of its midpoint (march's blocks) */
        double wb = w0 + 0.5 * a * h * (double)MODEL_SCHED_REFREEZE;
        if (wb < lo) wb = lo;
        if (wb > hi) wb = hi;
        if (!s->blockValid || wb != s->blockSpeed || a != s->blockAlpha) {
            if (nm_block(m, fn, wb, a, h)) return 1;
        }
        s->blockSpeed = wb;
        s->blockValid = 1;
        s->blockLeft = MODEL_SCHED_REFREEZE;
        s->blockAlpha = a;
    }
    if (!s->accValid) {
        /* consistent start: the acceleration of the equation at t0 (march's a0, first block) */
        nm_rhs(s, m->x, w0, a, phi, m->u, s->acc);
        um = mesh_force(phi, m->x);
        for (i = 0; i < NH; ++i) s->acc[i] += MODEL_SCHED_MESH_BV[i] * um;
        s->accValid = 1;
    }
    for (i = 0; i < NH; ++i) {
        s->qt[i] = m->x[i] + h * m->x[NH + i] + bh2 * s->acc[i];
        s->qt[NH + i] = m->x[NH + i] + gh * s->acc[i];
    }
    for (j = 0; j < NU_; ++j) u1[j] = (j == IW || j == IA) ? 0.0 : m->u[j] + m->du[j] * h;
    nm_rhs(s, s->qt, w1, a, phi1, u1, s->rn);
    for (i = 0; i < NH; ++i) {
        const double *Qr = s->Qn + i * (NH + 1);
        double acc = 0.0;
        for (j = 0; j < NH; ++j) acc += Qr[j] * s->rn[j];
        s->acc[i] = acc; /* a0 = S^-1 r */
    }
    d0 = wdot(s->qt) + bh2 * wdot(s->acc);
    wz = 0.0;
    for (i = 0; i < NH; ++i) wz += MODEL_SCHED_MESH_W[i] * s->Qn[i * (NH + 1) + NH];
    mesh_series(phi1, &dk, &e);
    um = (-dk * d0 + (MODEL_SCHED_MESH_K[0] + dk) * e) / (1.0 + dk * bh2 * wz);
    for (i = 0; i < NH; ++i) {
        s->acc[i] += s->Qn[i * (NH + 1) + NH] * um;
        m->x[i] = s->qt[i] + bh2 * s->acc[i];
        m->x[NH + i] = s->qt[NH + i] + gh * s->acc[i];
    }
    if (!br_all_finite(NQ, m->x)) return br_fail(m, "%s: state became non-finite at t = %.17g", fn, t0 + h);
    m->x[PHI] = phi1;
    for (j = 0; j < NU_; ++j)
        if (j != IW && j != IA) m->u[j] += m->du[j] * h;
    s->blockLeft--;
    s->nextSpeed = w1;
    return 0;
}
#endif

int br_sched_do_step(BrModel *m, const char *fn, double tc, double h)
{
    const double h0 = MODEL_SCHED_H;
    const double kd = h / h0;
    const double w0 = m->u[IW], a = m->u[IA];
    unsigned long k, n = (unsigned long)(kd + 0.5);
    if (!m->cs || !S(m)->PE) return br_fail(m, "%s: not a Co-Simulation instance", fn);
    if (n < 1 || dabs((double)n * h0 - h) > 1e-9 * h)
        return br_fail(m,
                    "%s: communicationStepSize = %.17g s is not a whole multiple of the step "
                    "h = %.17g s this FMU's Co-Simulation tables were made for",
                    fn, h, h0);
    for (k = 0; k < n; ++k) {
        const double t0 = tc + (double)k * h0;
#if MODEL_SCHED_MESH
        if (substep_newmark(m, fn, t0, h0, w0 + a * (double)k * h0, a)) return 1;
#else
        if (substep(m, fn, t0, h0, w0 + a * (double)k * h0, a)) return 1;
#endif
    }
    m->u[IW] = w0 + a * (double)n * h0; /* the speed input at the end of its ramp */
    return 0;
}

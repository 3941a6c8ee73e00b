/*
 * br_model.c - model-independent LTI core (see br_model.h), shared by fmi2_glue.c and
 * fmi3_glue.c.
 *
 * Co-Simulation step, exact for the linear system with the input held (zero-order hold),
 * ramped (first-order hold, FMI 2 input derivatives) and the built-in sine source:
 *
 *     z = [x; u; s1; s2; du],  s1 = a sin(w t), s2 = a cos(w t)
 *     dz/dt = Maug z,  Maug = [[A, B, B_j 0, 0], [0, 0, 0, I], [0, 0, [[0, w], [-w, 0]], 0], [0 ...]]
 *     x(t+h) = first NX rows of expm(h Maug) z(t)
 *
 * The oscillator block makes the sine exact in the same exponential that handles the
 * hold; it depends on w only, so the cache is keyed on (h, w) (the amplitude is part of
 * the state z, not of the matrix).  Hand-written C99, no libm, no global mutable state.
 */
#include "br_model.h"

#include <stdio.h>
#include <string.h>

#include "model_data.h"

#ifndef MODEL_SCHED
#define MODEL_SCHED 0
#endif
#if MODEL_SCHED
#include "br_sched.h" /* speed-scheduled model: the hooks below under "#if MODEL_SCHED" */
#endif
#ifndef MODEL_MESH
#define MODEL_MESH 0
#endif
#if MODEL_MESH
#include "br_mesh.h" /* periodic gear mesh: the hooks below under "#if MODEL_MESH" */
#endif

/* ------------------------------------------------------------------------- */
/* compile-time consistency of the generated header                          */

#define BR_ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))
typedef char br_check_A[(BR_ARRAY_LEN(MODEL_A) >= (size_t)MODEL_NX * MODEL_NX) ? 1 : -1];
typedef char br_check_B[(BR_ARRAY_LEN(MODEL_B) >= (size_t)MODEL_NX * MODEL_NU) ? 1 : -1];
typedef char br_check_C[(BR_ARRAY_LEN(MODEL_C) >= (size_t)MODEL_NY * MODEL_NX) ? 1 : -1];
typedef char br_check_D[(BR_ARRAY_LEN(MODEL_D) >= (size_t)MODEL_NY * MODEL_NU) ? 1 : -1];
typedef char br_check_X0[(BR_ARRAY_LEN(MODEL_X0) >= (size_t)MODEL_NX) ? 1 : -1];
typedef char br_check_NOM[(BR_ARRAY_LEN(MODEL_NOMINALS) >= (size_t)MODEL_NX) ? 1 : -1];
typedef char br_check_CONST[(BR_ARRAY_LEN(MODEL_CONST_VALUE) >= (size_t)MODEL_NCONST) ? 1 : -1];
typedef char br_check_VR[(BR_ARRAY_LEN(MODEL_VR_KIND) >= (size_t)MODEL_NVR &&
                          BR_ARRAY_LEN(MODEL_VR_INDEX) >= (size_t)MODEL_NVR &&
                          BR_ARRAY_LEN(MODEL_VR_NAME) >= (size_t)MODEL_NVR)
                             ? 1
                             : -1];
typedef char br_check_SRC[(!MODEL_HAS_SOURCE || MODEL_SRC_INPUT < MODEL_NU) ? 1 : -1];

/* dimensions as objects, not macros: loops like "i < NX" then stay warning-free
 * (-Wtype-limits) when a dimension is 0 */
static const size_t br_nx = (size_t)MODEL_NX;
static const size_t br_nu = (size_t)MODEL_NU;
static const size_t br_ns = MODEL_HAS_SOURCE ? 2u : 0u; /* oscillator states */
#define NX br_nx
#define NU br_nu
#define NS br_ns
#define NAUG (NX + NU + NS + NU) /* [x; u; s1; s2; du] */

/* relative tolerance for reusing the cached transition matrices */
#define BR_H_REL_TOL 1e-9
/* relative tolerance for currentCommunicationPoint vs the internal time */
#define BR_T_REL_TOL 1e-9
/* pivots below this fraction of max|P| make the orbit system singular (a rigid-body mode
 * at w = 0 gives pivots at rounding level, ~1e-16 relative) */
#define BR_ORBIT_RTOL 1e-13

#define BR_STATE_MAGIC 0x42525332u /* "BRS2" */

static int is_finite(double v) { return (v - v) == 0.0; }
static double dabs(double v) { return v < 0.0 ? -v : v; }

static void *alloc(const BrModel *m, size_t n, size_t size)
{
    return m->calloc_fn(n > 0 ? n : 1, size);
}

static void release(const BrModel *m, void *p)
{
    if (p) m->free_fn(p);
}

/* ------------------------------------------------------------------------- */
/* life cycle                                                                */

static void set_oscillator(BrModel *m, double w)
{
    const size_t N = NAUG, r = NX + NU;
    if (!NS) return;
    m->Maug[r * N + r + 1] = w;
    m->Maug[(r + 1) * N + r] = -w;
}

int br_model_create(BrModel *m, br_calloc_fn alloc_fn, br_free_fn free_fn, const char *api, int cs,
                    int hasTimeVar)
{
    size_t i, j;
    memset(m, 0, sizeof(*m));
    m->nx = (unsigned)NX;
    m->nu = (unsigned)NU;
    memcpy(m->guid, MODEL_GUID, sizeof(MODEL_GUID)); /* zero padded by the memset */
    m->calloc_fn = alloc_fn;
    m->free_fn = free_fn;
    m->api = api;
    m->cs = cs ? 1 : 0;
    m->hasTimeVar = hasTimeVar ? 1 : 0;
    m->mode = BR_M_INSTANTIATED;
    m->loggingOn = 0;
    m->logMask = BR_LOG_ALL;
    m->x = (double *)alloc(m, NX, sizeof(double));
    m->u = (double *)alloc(m, NU, sizeof(double));
    m->du = (double *)alloc(m, NU, sizeof(double));
    if (!m->x || !m->u || !m->du) return 1;
    if (m->cs) {
        const size_t N = NAUG;
        m->Maug = (double *)alloc(m, N * N, sizeof(double));
        for (i = 0; i < BR_EXPM_CACHE; ++i) {
            m->cache[i].E = (double *)alloc(m, N * N, sizeof(double));
            if (!m->cache[i].E) return 1;
        }
        m->E = m->cache[0].E;
        m->work = (double *)alloc(m, br_expm_work_size(N), sizeof(double));
        m->z = (double *)alloc(m, N, sizeof(double));
        m->xn = (double *)alloc(m, NX, sizeof(double));
        if (!m->Maug || !m->work || !m->z || !m->xn) return 1;
        for (i = 0; i < N * N; ++i) m->Maug[i] = 0.0;
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) m->Maug[i * N + j] = MODEL_A[i * NX + j];
            for (j = 0; j < NU; ++j) m->Maug[i * N + NX + j] = MODEL_B[i * NU + j];
            /* the source enters through its input's column of B */
            if (NS) m->Maug[i * N + NX + NU] = MODEL_B[i * NU + (size_t)MODEL_SRC_INPUT];
        }
        for (i = 0; i < NU; ++i) m->Maug[(NX + i) * N + NX + NU + NS + i] = 1.0;
    }
#if MODEL_MESH
    if (br_mesh_create(m)) return 1;
#endif
    br_model_reset(m);
    return 0;
}

int br_model_resources(BrModel *m, const char *fn, const char *location, int isUri)
{
#if MODEL_SCHED
    return br_sched_load(m, fn, location, isUri);
#else
    (void)m;
    (void)fn;
    (void)location;
    (void)isUri;
    return 0;
#endif
}

void br_model_destroy(BrModel *m)
{
#if MODEL_SCHED
    br_sched_destroy(m);
#endif
#if MODEL_MESH
    br_mesh_destroy(m);
#endif
    release(m, m->x);
    release(m, m->u);
    release(m, m->du);
    release(m, m->Maug);
    {
        size_t k;
        for (k = 0; k < BR_EXPM_CACHE; ++k) {
            release(m, m->cache[k].E);
            m->cache[k].E = NULL;
            m->cache[k].valid = 0;
        }
    }
    release(m, m->work);
    release(m, m->z);
    release(m, m->xn);
    m->x = m->u = m->du = m->Maug = m->E = m->work = m->z = m->xn = NULL;
}

/* the GUID of this model, zero padded to BR_GUID_CAP: what instances and states carry */
typedef char br_check_guid_cap[(sizeof(MODEL_GUID) <= BR_GUID_CAP) ? 1 : -1];

static int is_our_guid(const char *g) { return br_guid_is(g, MODEL_GUID, sizeof(MODEL_GUID)); }

int br_model_is_ours(const BrModel *m)
{
    return m->nx == (unsigned)NX && m->nu == (unsigned)NU && is_our_guid(m->guid);
}

void br_model_reset(BrModel *m)
{
    size_t i;
    for (i = 0; i < NX; ++i) m->x[i] = MODEL_X0[i];
    for (i = 0; i < NU; ++i) {
        m->u[i] = 0.0;
        m->du[i] = 0.0;
    }
    m->haveDu = 0;
    m->time = 0.0;
    m->startTime = 0.0;
    m->srcAmp = MODEL_SRC_AMPLITUDE;
    m->srcOmega = MODEL_SRC_OMEGA;
    m->srcOnOrbit = MODEL_SRC_ON_ORBIT;
    m->mode = BR_M_INSTANTIATED;
#if MODEL_SCHED
    br_sched_reset(m);
#endif
}

/* ------------------------------------------------------------------------- */
/* states (shared by the FMI 2.0 and 3.0 glue; arguments, logging, modes, time: br_instance.c) */

int br_check_nx(BrModel *m, const char *fn, size_t n, const char *what)
{
    if (n != NX) return br_fail(m, "%s: %s = %u, the model has %u", fn, what, (unsigned)n, (unsigned)NX);
    return 0;
}

int br_set_states(BrModel *m, const char *fn, const double *x)
{
    size_t i;
    for (i = 0; i < NX; ++i) {
        if (!is_finite(x[i])) return br_fail(m, "%s: x[%u] = %g is not finite", fn, (unsigned)i, x[i]);
    }
    for (i = 0; i < NX; ++i) m->x[i] = x[i];
    return 0;
}

void br_get_states(const BrModel *m, double *x)
{
    size_t i;
    for (i = 0; i < NX; ++i) x[i] = m->x[i];
}

/* ------------------------------------------------------------------------- */
/* variables                                                                 */

int br_check_vr(BrModel *m, const char *fn, unsigned vr)
{
    if (m->hasTimeVar && vr == (unsigned)MODEL_VR_TIME) return 0;
    if ((size_t)vr >= (size_t)MODEL_NVR || MODEL_VR_KIND[vr] == BR_VR_NONE)
        return br_fail(m, "%s: unknown value reference %u", fn, vr);
    return 0;
}

int br_is_float_vr(unsigned vr)
{
    if (vr == (unsigned)MODEL_VR_TIME) return 1;
    return (size_t)vr < (size_t)MODEL_NVR && MODEL_VR_KIND[vr] != BR_VR_NONE &&
           MODEL_VR_KIND[vr] != BR_VR_SRC_ON_ORBIT;
}

const char *br_vr_name(unsigned vr)
{
    if (vr == (unsigned)MODEL_VR_TIME) return "time";
    return (size_t)vr < (size_t)MODEL_NVR ? MODEL_VR_NAME[vr] : "?";
}

double br_u_eff(const BrModel *m, size_t j)
{
    double v = m->u[j];
    if (NS && j == (size_t)MODEL_SRC_INPUT && m->srcAmp != 0.0) {
        double s, c;
        br_sincos(m->srcOmega * m->time, &s, &c);
        v += m->srcAmp * s;
    }
    return v;
}

/* u_eff for all inputs at once (one sine evaluation) */
static void u_eff_all(const BrModel *m, double *ue)
{
    size_t j;
    for (j = 0; j < NU; ++j) ue[j] = m->u[j];
    if (NS && NU && m->srcAmp != 0.0) ue[(size_t)MODEL_SRC_INPUT] = br_u_eff(m, (size_t)MODEL_SRC_INPUT);
}

double br_output(const BrModel *m, size_t i)
{
    size_t j;
    double s = 0.0;
    for (j = 0; j < NX; ++j) s += MODEL_C[i * NX + j] * m->x[j];
    for (j = 0; j < NU; ++j) {
        if (MODEL_D[i * NU + j] != 0.0) s += MODEL_D[i * NU + j] * br_u_eff(m, j);
    }
#if MODEL_MESH
    s += br_mesh_output(m, i);
#endif
    return s;
}

double br_derivative(const BrModel *m, size_t i)
{
    size_t j;
    double s = 0.0;
#if MODEL_SCHED
    if (1) {
        double dx[MODEL_NX];
        br_sched_derivatives(m, dx);
        return dx[i];
    }
#endif
#if MODEL_MESH
    if (1) {
        double dx[MODEL_NX];
        br_derivatives(m, dx);
        return dx[i];
    }
#endif
    for (j = 0; j < NX; ++j) s += MODEL_A[i * NX + j] * m->x[j];
    for (j = 0; j < NU; ++j) {
        if (MODEL_B[i * NU + j] != 0.0) s += MODEL_B[i * NU + j] * br_u_eff(m, j);
    }
    return s;
}

void br_derivatives(const BrModel *m, double *dx)
{
    size_t i, j;
    double ue[MODEL_NU + 1];
#if MODEL_SCHED
    if (1) {
        br_sched_derivatives(m, dx);
        return;
    }
#endif
    u_eff_all(m, ue);
    for (i = 0; i < NX; ++i) {
        double s = 0.0;
        for (j = 0; j < NX; ++j) s += MODEL_A[i * NX + j] * m->x[j];
        for (j = 0; j < NU; ++j) s += MODEL_B[i * NU + j] * ue[j];
        dx[i] = s;
    }
#if MODEL_MESH
    br_mesh_add_derivatives(m, dx);
#endif
}

void br_nominals(double *nominals)
{
    size_t i;
    for (i = 0; i < NX; ++i) nominals[i] = MODEL_NOMINALS[i];
}

static int get_float(BrModel *m, const char *fn, unsigned vr, double *value)
{
    size_t k;
    if (br_check_vr(m, fn, vr)) return 1;
    if (m->hasTimeVar && vr == (unsigned)MODEL_VR_TIME) {
        *value = m->time;
        return 0;
    }
    k = MODEL_VR_INDEX[vr];
    switch (MODEL_VR_KIND[vr]) {
    case BR_VR_INPUT: *value = m->u[k]; break;
    case BR_VR_OUTPUT: *value = br_output(m, k); break;
    case BR_VR_STATE: *value = m->x[k]; break;
    case BR_VR_DERIVATIVE: *value = br_derivative(m, k); break;
    case BR_VR_CONSTANT: *value = MODEL_CONST_VALUE[k]; break;
    case BR_VR_SRC_AMPLITUDE: *value = m->srcAmp; break;
    case BR_VR_SRC_OMEGA: *value = m->srcOmega; break;
#if MODEL_SCHED
    case BR_VR_PARAMETER: *value = br_sched_get_param(m, k); break;
#endif
    default:
        return br_fail(m, "%s: '%s' (vr %u) is a Boolean variable", fn, MODEL_VR_NAME[vr], vr);
    }
    return 0;
}

static int check_set_float(BrModel *m, const char *fn, unsigned vr, double value)
{
    unsigned kind;
    if (br_check_vr(m, fn, vr)) return 1;
    if (m->hasTimeVar && vr == (unsigned)MODEL_VR_TIME)
        return br_fail(m, "%s: variable 'time' (vr %u) is not settable", fn, vr);
    kind = MODEL_VR_KIND[vr];
    switch (kind) {
    case BR_VR_INPUT:
#if MODEL_SCHED
        if (br_sched_check_input(m, fn, MODEL_VR_INDEX[vr], value)) return 1;
#endif
        break;
#if MODEL_SCHED
    case BR_VR_PARAMETER:
        if (!(m->mode & (BR_M_INSTANTIATED | BR_M_INIT)))
            return br_fail(m,
                        "%s: fixed parameter '%s' (vr %u) can only be set before "
                        "%sExitInitializationMode (state is %s)",
                        fn, MODEL_VR_NAME[vr], vr, m->api, br_mode_name(m->mode));
        break;
#endif
    case BR_VR_STATE:
        if (!(m->mode & (BR_M_INSTANTIATED | BR_M_INIT)))
            return br_fail(m,
                        "%s: state '%s' (vr %u) can only be set before %sExitInitializationMode "
                        "(state is %s)",
                        fn, MODEL_VR_NAME[vr], vr, m->api, br_mode_name(m->mode));
        break;
    case BR_VR_SRC_AMPLITUDE:
    case BR_VR_SRC_OMEGA:
        /* tunable: between steps (CS) or in event mode (ME), never while integrating */
        if (!(m->mode & (BR_M_INSTANTIATED | BR_M_INIT | BR_M_EVENT | BR_M_STEP)))
            return br_fail(m, "%s: tunable parameter '%s' (vr %u) cannot be set in state %s", fn,
                        MODEL_VR_NAME[vr], vr, br_mode_name(m->mode));
        if (kind == BR_VR_SRC_OMEGA && is_finite(value) && value < 0.0)
            return br_fail(m, "%s: source_omega = %g must be >= 0 rad/s", fn, value);
        break;
    case BR_VR_SRC_ON_ORBIT:
        return br_fail(m, "%s: '%s' (vr %u) is a Boolean variable", fn, MODEL_VR_NAME[vr], vr);
    default:
        return br_fail(m, "%s: variable '%s' (vr %u) is not settable", fn, MODEL_VR_NAME[vr], vr);
    }
    if (!is_finite(value))
        return br_fail(m, "%s: value %g for '%s' (vr %u) is not finite", fn, value, MODEL_VR_NAME[vr],
                    vr);
    return 0;
}

static void apply_set_float(BrModel *m, unsigned vr, double value)
{
    const size_t k = MODEL_VR_INDEX[vr];
    switch (MODEL_VR_KIND[vr]) {
    case BR_VR_INPUT: m->u[k] = value; break;
    case BR_VR_STATE: m->x[k] = value; break;
    case BR_VR_SRC_AMPLITUDE: m->srcAmp = value; break;
    case BR_VR_SRC_OMEGA: m->srcOmega = value; break; /* the CS cache is keyed on w */
#if MODEL_SCHED
    case BR_VR_PARAMETER: br_sched_set_param(m, k, value); break;
#endif
    default: break;
    }
}

int br_get_bool(BrModel *m, const char *fn, unsigned vr, int *value)
{
    if (br_check_vr(m, fn, vr)) return 1;
    if (vr == (unsigned)MODEL_VR_TIME || MODEL_VR_KIND[vr] != BR_VR_SRC_ON_ORBIT)
        return br_fail(m, "%s: '%s' (vr %u) is not a Boolean variable", fn, br_vr_name(vr), vr);
    *value = m->srcOnOrbit;
    return 0;
}

static int check_set_bool(BrModel *m, const char *fn, unsigned vr)
{
    if (br_check_vr(m, fn, vr)) return 1;
    if (vr == (unsigned)MODEL_VR_TIME || MODEL_VR_KIND[vr] != BR_VR_SRC_ON_ORBIT)
        return br_fail(m, "%s: '%s' (vr %u) is not a Boolean variable", fn, br_vr_name(vr), vr);
    if (!(m->mode & (BR_M_INSTANTIATED | BR_M_INIT)))
        return br_fail(m,
                    "%s: fixed parameter '%s' (vr %u) can only be set before "
                    "%sExitInitializationMode (state is %s)",
                    fn, MODEL_VR_NAME[vr], vr, m->api, br_mode_name(m->mode));
    return 0;
}

void br_apply_set_bool(BrModel *m, unsigned vr, int value)
{
    (void)vr;
    m->srcOnOrbit = value ? 1 : 0;
}

int br_get_floats(BrModel *m, const char *fn, const char *type, const unsigned *vr, size_t n,
                  double *value)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (br_check_vr(m, fn, vr[i])) return 1;
        if (!br_is_float_vr(vr[i]))
            return br_fail(m, "%s: '%s' (vr %u) is not a %s variable", fn, br_vr_name(vr[i]), vr[i],
                        type);
    }
    for (i = 0; i < n; ++i) {
        if (get_float(m, fn, vr[i], &value[i])) return 1;
    }
    return 0;
}

int br_set_floats(BrModel *m, const char *fn, const unsigned *vr, size_t n, const double *value)
{
    size_t i;
    /* validate everything first: a rejected call changes nothing */
    for (i = 0; i < n; ++i) {
        if (check_set_float(m, fn, vr[i], value[i])) return 1;
    }
    for (i = 0; i < n; ++i) apply_set_float(m, vr[i], value[i]);
    return 0;
}

int br_check_get_bools(BrModel *m, const char *fn, const unsigned *vr, size_t n)
{
    size_t i;
    int v;
    for (i = 0; i < n; ++i) {
        if (br_get_bool(m, fn, vr[i], &v)) return 1;
    }
    return 0;
}

int br_check_set_bools(BrModel *m, const char *fn, const unsigned *vr, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (check_set_bool(m, fn, vr[i])) return 1;
    }
    return 0;
}

int br_set_input_derivatives(BrModel *m, const char *fn, const unsigned *vr, size_t nvr,
                             const int *order, const double *value)
{
    size_t i;
    for (i = 0; i < nvr; ++i) {
        if (br_check_vr(m, fn, vr[i])) return 1;
        if (vr[i] == (unsigned)MODEL_VR_TIME || MODEL_VR_KIND[vr[i]] != BR_VR_INPUT)
            return br_fail(m, "%s: '%s' (vr %u) is not an input", fn, br_vr_name(vr[i]), vr[i]);
        if (order[i] != 1)
            return br_fail(m, "%s: order %d for '%s' not supported (only 1)", fn, order[i],
                        MODEL_VR_NAME[vr[i]]);
        if (!is_finite(value[i]))
            return br_fail(m, "%s: value %g for '%s' is not finite", fn, value[i], MODEL_VR_NAME[vr[i]]);
#if MODEL_SCHED
        if (MODEL_VR_INDEX[vr[i]] == MODEL_SCHED_IN_SPEED || MODEL_VR_INDEX[vr[i]] == MODEL_SCHED_IN_ALPHA)
            return br_fail(m, "%s: '%s' takes no input derivative: the speed ramps with the input '%s'",
                        fn, MODEL_VR_NAME[vr[i]], MODEL_VR_NAME[MODEL_SCHED_VR_ALPHA]);
#endif
    }
    for (i = 0; i < nvr; ++i) m->du[MODEL_VR_INDEX[vr[i]]] = value[i];
    m->haveDu = 0;
    for (i = 0; i < NU; ++i) {
        if (m->du[i] != 0.0) m->haveDu = 1;
    }
    return 0;
}

/* ------------------------------------------------------------------------- */
/* start on the periodic orbit                                               */

int br_exit_initialization(BrModel *m)
{
    /* (jw I - A) X = B_j (-j a), X = Xr + j Xi, as one real 2n system
     *   [[-A, -w I], [w I, -A]] [Xr; Xi] = [0; -a b_j]
     * x += Re(X e^{j w t0}) = Xr cos(w t0) - Xi sin(w t0). */
    const size_t n2 = 2 * NX;
    const double w = m->srcOmega, a = m->srcAmp;
    double *P, *q, s, c;
    size_t i, j;
    int rc;
    if (!NS || !m->srcOnOrbit || a == 0.0 || NX == 0) return 0;
    P = (double *)alloc(m, n2 * n2, sizeof(double));
    q = (double *)alloc(m, n2, sizeof(double));
    if (!P || !q) {
        release(m, P);
        release(m, q);
        return br_fail(m, "%sExitInitializationMode: out of memory for the periodic orbit", m->api);
    }
    for (i = 0; i < n2 * n2; ++i) P[i] = 0.0;
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) {
            P[i * n2 + j] = -MODEL_A[i * NX + j];
            P[(NX + i) * n2 + NX + j] = -MODEL_A[i * NX + j];
        }
        P[i * n2 + NX + i] = -w;
        P[(NX + i) * n2 + i] = w;
        q[i] = 0.0;
        q[NX + i] = -a * MODEL_B[i * NU + (size_t)MODEL_SRC_INPUT];
    }
    rc = br_solve_n(n2, P, 1, q, BR_ORBIT_RTOL);
    release(m, P);
    if (rc != 0) {
        release(m, q);
        return br_fail(m,
                    "%sExitInitializationMode: source_on_orbit: (j w I - A) is singular for "
                    "source_omega = %g rad/s (a rigid-body mode at w = 0?); set source_on_orbit "
                    "= false or choose w > 0",
                    m->api, w);
    }
    br_sincos(w * m->time, &s, &c);
    for (i = 0; i < NX; ++i) m->x[i] += q[i] * c - q[NX + i] * s;
    release(m, q);
    if (!br_all_finite(NX, m->x))
        return br_fail(m, "%sExitInitializationMode: the periodic orbit is not finite", m->api);
    return 0;
}

/* ------------------------------------------------------------------------- */
/* Co-Simulation step                                                        */

/* the cache entry for (h, w): the valid entry of this w whose step size is within
 * BR_H_REL_TOL h of h (the closest if several: communication points t_k = k h give step sizes
 * t_{k+1} - t_k with ulp jitter, which must not recompute), else -1 */
static int cache_find(const BrModel *m, double h, double w)
{
    int k, best = -1;
    double bestd = 0.0;
    for (k = 0; k < BR_EXPM_CACHE; ++k) {
        const BrExpmEntry *e = &m->cache[k];
        double d;
        if (!e->valid || (NS && e->w != w)) continue;
        d = dabs(h - e->h);
        if (d <= BR_H_REL_TOL * h && (best < 0 || d < bestd)) {
            best = k;
            bestd = d;
        }
    }
    return best;
}

/* the entry to overwrite: an empty one, else the least recently used */
static int cache_victim(const BrModel *m)
{
    int k, v = 0;
    for (k = 0; k < BR_EXPM_CACHE; ++k) {
        if (!m->cache[k].valid) return k;
        if (m->cache[k].used < m->cache[v].used) v = k;
    }
    return v;
}

static int update_transition(BrModel *m, const char *fn, double h, int *recomputed)
{
    int rc, sq = 0, k;
    BrExpmEntry *e;
    double hOld = 0.0;
    int evicted;
    *recomputed = 0;
    k = cache_find(m, h, m->srcOmega);
    if (k >= 0) {
        e = &m->cache[k];
        e->used = ++m->useClock;
        m->E = e->E;
        return 0;
    }
    k = cache_victim(m);
    e = &m->cache[k];
    evicted = e->valid;
    hOld = e->h;
    e->valid = 0; /* until the new exponential is complete */
    set_oscillator(m, m->srcOmega);
    rc = br_expm(NAUG, m->Maug, h, e->E, m->work, &sq);
    if (rc != 0) return br_fail(m, "%s: matrix exponential for h = %.17g failed (code %d)", fn, h, rc);
    e->valid = 1;
    e->h = h;
    e->w = m->srcOmega;
    e->used = ++m->useClock;
    m->E = e->E;
    m->nExpm++;
    *recomputed = 1;
    if (evicted)
        snprintf(m->msg, sizeof(m->msg),
                 "%s: transition matrices for h = %.17g, source_omega = %.17g (%d squarings; cache "
                 "entry %d of %d, replacing the least recently used h = %.17g)",
                 fn, h, m->srcOmega, sq, k + 1, BR_EXPM_CACHE, hOld);
    else
        snprintf(m->msg, sizeof(m->msg),
                 "%s: transition matrices for h = %.17g, source_omega = %.17g (%d squarings; cache "
                 "entry %d of %d)",
                 fn, h, m->srcOmega, sq, k + 1, BR_EXPM_CACHE);
    return 0;
}

int br_do_step(BrModel *m, const char *fn, double tc, double h, int *recomputed)
{
    double tol, dt, at;
    size_t i, cols;
    *recomputed = 0;
    if (!is_finite(h) || !(h > 0.0))
        return br_fail(m, "%s: communicationStepSize = %g must be positive and finite", fn, h);
    if (!is_finite(tc)) return br_fail(m, "%s: currentCommunicationPoint is not finite", fn);
    if (!is_finite(m->time))
        return br_fail(m, "%s: the FMU time %g is not finite (corrupt state)", fn, m->time);
    if (!is_finite(tc + h) || !(tc + h > tc))
        return br_fail(m,
                    "%s: currentCommunicationPoint + communicationStepSize = %.17g + %.17g "
                    "does not advance time (overflow or below its resolution)",
                    fn, tc, h);
    at = dabs(m->time);
    tol = BR_T_REL_TOL * (at > h ? at : h);
    dt = tc - m->time;
    /* written so that a NaN anywhere fails the check instead of passing it */
    if (!(dabs(dt) <= tol))
        return br_fail(m, "%s: currentCommunicationPoint = %.17g does not match the FMU time %.17g",
                    fn, tc, m->time);
#if MODEL_SCHED
    if (br_sched_do_step(m, fn, tc, h)) return 1;
    m->time = tc + h;
    return 0;
#endif
#if MODEL_MESH
    if (br_mesh_do_step(m, fn, tc, h)) return 1;
    m->time = tc + h;
    return 0;
#endif
    if (update_transition(m, fn, h, recomputed)) return 1;

    for (i = 0; i < NX; ++i) m->z[i] = m->x[i];
    for (i = 0; i < NU; ++i) {
        m->z[NX + i] = m->u[i];
        m->z[NX + NU + NS + i] = m->du[i];
    }
    if (NS) {
        double s, c;
        br_sincos(m->srcOmega * tc, &s, &c);
        m->z[NX + NU] = m->srcAmp * s;
        m->z[NX + NU + 1] = m->srcAmp * c;
    }
    /* only the columns that can be nonzero: [Phi G0] (+ source) (+ G1 for first-order hold) */
    cols = m->haveDu ? NAUG : (NS && m->srcAmp != 0.0 ? NX + NU + NS : NX + NU);
    br_matvec(NX, cols, NAUG, m->E, m->z, m->xn);
    if (!br_all_finite(NX, m->xn))
        return br_fail(m, "%s: state became non-finite at t = %.17g", fn, tc + h);
    for (i = 0; i < NX; ++i) m->x[i] = m->xn[i];
    if (m->haveDu) {
        for (i = 0; i < NU; ++i) m->u[i] += m->du[i] * h; /* input at the end of the ramp */
    }
    m->time = tc + h;
    return 0;
}

/* ------------------------------------------------------------------------- */
/* directional derivatives                                                   */

int br_directional_derivative(BrModel *m, const char *fn, const unsigned *unknowns,
                              size_t nUnknown, const unsigned *knowns, size_t nKnown,
                              const double *seed, double *sensitivity)
{
    size_t i, k;
#if MODEL_SCHED
    if (1) return br_fail(m, "%s: the speed-scheduled model provides no directional derivatives", fn);
#endif
    for (i = 0; i < nUnknown; ++i) {
        const unsigned vr = unknowns[i];
        if (br_check_vr(m, fn, vr)) return 1;
        if (vr == (unsigned)MODEL_VR_TIME ||
            (MODEL_VR_KIND[vr] != BR_VR_DERIVATIVE && MODEL_VR_KIND[vr] != BR_VR_OUTPUT))
            return br_fail(m, "%s: unknown '%s' (vr %u) is not a state derivative or an output", fn,
                        br_vr_name(vr), vr);
    }
    for (k = 0; k < nKnown; ++k) {
        const unsigned vr = knowns[k];
        if (br_check_vr(m, fn, vr)) return 1;
        if (vr == (unsigned)MODEL_VR_TIME ||
            (MODEL_VR_KIND[vr] != BR_VR_STATE && MODEL_VR_KIND[vr] != BR_VR_INPUT))
            return br_fail(m, "%s: known '%s' (vr %u) is not a state or an input", fn, br_vr_name(vr),
                        vr);
        if (!is_finite(seed[k]))
            return br_fail(m, "%s: seed %g for '%s' is not finite", fn, seed[k], MODEL_VR_NAME[vr]);
    }
    for (i = 0; i < nUnknown; ++i) {
        const size_t r = MODEL_VR_INDEX[unknowns[i]];
        const int der = MODEL_VR_KIND[unknowns[i]] == BR_VR_DERIVATIVE;
        double s = 0.0;
        for (k = 0; k < nKnown; ++k) {
            const size_t col = MODEL_VR_INDEX[knowns[k]];
            double jac;
            if (MODEL_VR_KIND[knowns[k]] == BR_VR_STATE) {
                jac = der ? MODEL_A[r * NX + col] : MODEL_C[r * NX + col];
#if MODEL_MESH
                jac += br_mesh_jacobian(m, r, col, der);
#endif
            }
            else
                jac = der ? MODEL_B[r * NU + col] : MODEL_D[r * NU + col];
            s += jac * seed[k];
        }
        sensitivity[i] = s;
    }
    return 0;
}

/* ------------------------------------------------------------------------- */
/* FMU state                                                                 */

typedef struct {
    unsigned magic;
    unsigned nx, nu;        /* sizes of the model that made it: v holds nx + 2 nu doubles */
    char guid[BR_GUID_CAP]; /* MODEL_GUID of the model that made it */
    br_free_fn free_fn;     /* release of the instance that allocated it */
    unsigned mode;
    int cs;
    int haveDu;
    int srcOnOrbit;
    double time;
    double startTime;
    double srcAmp;
    double srcOmega;
    double *v; /* x (NX), u (NU), du (NU) */
} BrSnapshot;

static BrSnapshot *snapshot_new(const BrModel *m)
{
    BrSnapshot *st = (BrSnapshot *)alloc(m, 1, sizeof(BrSnapshot));
    if (!st) return NULL;
    memset(st, 0, sizeof(*st));
    st->v = (double *)alloc(m, NX + 2 * NU, sizeof(double));
    if (!st->v) {
        release(m, st);
        return NULL;
    }
    st->magic = BR_STATE_MAGIC;
    st->nx = (unsigned)NX;
    st->nu = (unsigned)NU;
    memcpy(st->guid, MODEL_GUID, sizeof(MODEL_GUID));
    st->free_fn = m->free_fn;
    return st;
}

static void snapshot_delete(BrSnapshot *st)
{
    br_free_fn f;
    if (!st) return;
    f = st->free_fn; /* the allocating instance's release (another instance may free it) */
    st->magic = 0;
    if (st->v) f(st->v);
    f(st);
}

static BrSnapshot *as_snapshot(BrModel *m, const char *fn, void *p)
{
    BrSnapshot *st = (BrSnapshot *)p;
    if (st == NULL) {
        br_fail(m, "%s: the FMU state is NULL", fn);
        return NULL;
    }
    if (st->magic != BR_STATE_MAGIC) {
        br_fail(m, "%s: not an FMU state of this FMU", fn);
        return NULL;
    }
    /* a state of another bevelrotor model (same layout, other GUID / sizes): its value
     * buffer has another length, so nothing of it may be read or written */
    if (st->nx != (unsigned)NX || st->nu != (unsigned)NU || !is_our_guid(st->guid) ||
        st->free_fn == NULL) {
        char g[BR_GUID_CAP + 1];
        size_t i;
        for (i = 0; i < BR_GUID_CAP && st->guid[i] != '\0'; ++i)
            g[i] = (st->guid[i] >= 32 && st->guid[i] < 127) ? st->guid[i] : '?';
        g[i] = '\0';
        br_fail(m,
             "%s: the FMU state belongs to another model (GUID '%s', nx = %u, nu = %u; this "
             "model: GUID '%s', nx = %u, nu = %u)",
             fn, g, st->nx, st->nu, MODEL_GUID, (unsigned)NX, (unsigned)NU);
        return NULL;
    }
    return st;
}

static void snapshot_save(BrSnapshot *st, const BrModel *m)
{
    size_t i;
    st->mode = m->mode;
    st->cs = m->cs;
    st->haveDu = m->haveDu;
    st->srcOnOrbit = m->srcOnOrbit;
    st->time = m->time;
    st->startTime = m->startTime;
    st->srcAmp = m->srcAmp;
    st->srcOmega = m->srcOmega;
    for (i = 0; i < NX; ++i) st->v[i] = m->x[i];
    for (i = 0; i < NU; ++i) {
        st->v[NX + i] = m->u[i];
        st->v[NX + NU + i] = m->du[i];
    }
}

static void snapshot_load(BrModel *m, const BrSnapshot *st)
{
    size_t i;
    m->mode = st->mode;
    m->haveDu = st->haveDu;
    m->srcOnOrbit = st->srcOnOrbit;
    m->time = st->time;
    m->startTime = st->startTime;
    m->srcAmp = st->srcAmp;
    m->srcOmega = st->srcOmega; /* a different w invalidates the CS cache by itself */
    for (i = 0; i < NX; ++i) m->x[i] = st->v[i];
    for (i = 0; i < NU; ++i) {
        m->u[i] = st->v[NX + i];
        m->du[i] = st->v[NX + NU + i];
    }
#if MODEL_SCHED
    br_sched_invalidate(m); /* the next step starts a new frozen-speed block */
#endif
}

/* serialized layout: magic[8] | guid[48] | 8 x uint32 (nx, nu, mode, cs, haveDu, onOrbit, 0, 0)
 * | double time, startTime, srcAmp, srcOmega | doubles x, u, du */
#define BR_SER_MAGIC "BRFMUS2"
#define BR_SER_GUID_LEN 48
#define BR_SER_NHDR 8
#define BR_SER_NTT 4
#define BR_SER_HEADER (8 + BR_SER_GUID_LEN + BR_SER_NHDR * 4)
typedef char br_check_guid_len[(BR_GUID_CAP == BR_SER_GUID_LEN) ? 1 : -1];

static size_t serialized_size(void)
{
    return BR_SER_HEADER + (BR_SER_NTT + NX + 2 * NU) * sizeof(double);
}

static void serialize(const BrSnapshot *st, unsigned char *p)
{
    unsigned int hdr[BR_SER_NHDR];
    double tt[BR_SER_NTT];
    memset(p, 0, BR_SER_HEADER);
    memcpy(p, BR_SER_MAGIC, 8);
    memcpy(p + 8, MODEL_GUID, sizeof(MODEL_GUID));
    hdr[0] = (unsigned int)NX;
    hdr[1] = (unsigned int)NU;
    hdr[2] = st->mode;
    hdr[3] = (unsigned int)st->cs;
    hdr[4] = (unsigned int)st->haveDu;
    hdr[5] = (unsigned int)st->srcOnOrbit;
    hdr[6] = hdr[7] = 0;
    memcpy(p + 8 + BR_SER_GUID_LEN, hdr, sizeof(hdr));
    tt[0] = st->time;
    tt[1] = st->startTime;
    tt[2] = st->srcAmp;
    tt[3] = st->srcOmega;
    memcpy(p + BR_SER_HEADER, tt, sizeof(tt));
    memcpy(p + BR_SER_HEADER + sizeof(tt), st->v, (NX + 2 * NU) * sizeof(double));
}

static int deserialize(BrModel *m, const char *fn, const unsigned char *p, size_t size, BrSnapshot *st)
{
    unsigned int hdr[BR_SER_NHDR];
    double tt[BR_SER_NTT];
    size_t i;
    unsigned allowed;
    int anyDu = 0;
    if (size != serialized_size())
        return br_fail(m, "%s: %u bytes is not the size of a serialized state of this model (%u)", fn,
                    (unsigned)size, (unsigned)serialized_size());
    if (memcmp(p, BR_SER_MAGIC, 8) != 0 || !is_our_guid((const char *)(p + 8)))
        return br_fail(m, "%s: not a serialized state of this model (magic or GUID differ)", fn);
    memcpy(hdr, p + 8 + BR_SER_GUID_LEN, sizeof(hdr));
    memcpy(tt, p + BR_SER_HEADER, sizeof(tt));
    /* modes an instance of the recorded type can be in */
    allowed = BR_M_INSTANTIATED | BR_M_INIT | BR_M_TERMINATED |
              (hdr[3] == 1u ? (unsigned)BR_M_STEP : (unsigned)(BR_M_EVENT | BR_M_CONT));
    if (hdr[0] != (unsigned int)NX || hdr[1] != (unsigned int)NU || (hdr[2] & allowed) == 0 ||
        (hdr[2] & (hdr[2] - 1)) != 0 || hdr[3] > 1 || hdr[4] > 1 || hdr[5] > 1 || hdr[6] != 0 ||
        hdr[7] != 0)
        return br_fail(m, "%s: corrupt header", fn);
    if (!br_all_finite(BR_SER_NTT, tt) || tt[3] < 0.0)
        return br_fail(m, "%s: corrupt state: time, start time or source parameters not finite "
                       "(or source_omega < 0)", fn);
    /* the values, checked before anything is written to st (a reused state stays intact) */
    for (i = 0; i < NX + 2 * NU; ++i) {
        double v;
        memcpy(&v, p + BR_SER_HEADER + sizeof(tt) + i * sizeof(double), sizeof(double));
        if (!is_finite(v))
            return br_fail(m, "%s: corrupt state: value %u (of x, u, du) is not finite", fn,
                        (unsigned)i);
        if (i >= NX + NU && v != 0.0) anyDu = 1;
    }
    if ((unsigned)anyDu != hdr[4] || (anyDu && hdr[3] != 1u))
        return br_fail(m, "%s: corrupt state: input derivatives inconsistent", fn);
    st->mode = hdr[2];
    st->cs = (int)hdr[3];
    st->haveDu = (int)hdr[4];
    st->srcOnOrbit = (int)hdr[5];
    st->time = tt[0];
    st->startTime = tt[1];
    st->srcAmp = tt[2];
    st->srcOmega = tt[3];
    memcpy(st->v, p + BR_SER_HEADER + sizeof(tt), (NX + 2 * NU) * sizeof(double));
    return 0;
}

/* ------------------------------------------------------------------------- */
/* FMU state API (the glue checks its own state-pointer argument first)      */

/* the state to write into: *state reused if it is one of this model's, else a new one */
static BrSnapshot *target_state(BrModel *m, const char *fn, void **state, int *fresh)
{
    BrSnapshot *st;
    *fresh = 0;
    if (*state != NULL) return as_snapshot(m, fn, *state);
    st = snapshot_new(m);
    if (!st) {
        br_fail(m, "%s: out of memory", fn);
        return NULL;
    }
    *fresh = 1;
    return st;
}

int br_state_get(BrModel *m, const char *fn, void **state)
{
    int fresh;
    BrSnapshot *st = target_state(m, fn, state, &fresh);
    if (!st) return 1;
    snapshot_save(st, m);
    *state = st;
    return 0;
}

int br_state_set(BrModel *m, const char *fn, void *state)
{
    const BrSnapshot *st = as_snapshot(m, fn, state);
    if (!st) return 1;
    if (st->cs != m->cs)
        return br_fail(m, "%s: state belongs to a %s instance", fn,
                    st->cs ? "Co-Simulation" : "Model Exchange");
    snapshot_load(m, st);
    return 0;
}

int br_state_free(BrModel *m, const char *fn, void **state)
{
    BrSnapshot *st;
    if (state == NULL || *state == NULL) return 0;
    st = as_snapshot(m, fn, *state);
    if (!st) return 1;
    snapshot_delete(st);
    *state = NULL;
    return 0;
}

int br_state_size(BrModel *m, const char *fn, void *state, size_t *size)
{
    if (!as_snapshot(m, fn, state) || br_check_array(m, fn, size, 1, "size")) return 1;
    *size = serialized_size();
    return 0;
}

int br_state_serialize(BrModel *m, const char *fn, void *state, unsigned char *buf, size_t size)
{
    const BrSnapshot *st = as_snapshot(m, fn, state);
    if (!st || br_check_array(m, fn, buf, 1, "serializedState")) return 1;
    if (size < serialized_size())
        return br_fail(m, "%s: buffer of %u bytes, need %u", fn, (unsigned)size,
                    (unsigned)serialized_size());
    serialize(st, buf);
    return 0;
}

int br_state_deserialize(BrModel *m, const char *fn, const unsigned char *buf, size_t size,
                         void **state)
{
    int fresh;
    BrSnapshot *st = target_state(m, fn, state, &fresh);
    if (!st) return 1;
    if (deserialize(m, fn, buf, size, st)) {
        if (fresh) snapshot_delete(st);
        return 1;
    }
    *state = st;
    return 0;
}

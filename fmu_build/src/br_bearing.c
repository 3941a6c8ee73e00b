/*
 * br_bearing.c - the nonlinear journal-bearing core: a second implementation of br_model.h, so
 * the FMI 2.0 and 3.0 glue (fmi2_glue.c, fmi3_glue.c) serve it unchanged.  Compiled INSTEAD of
 * br_model.c into a bearing FMU (bevelrotor.export.bearing_fmu); the generated "model_data.h"
 * then has MODEL_BEARING 1, no states (MODEL_NX 0), four inputs, five outputs, seven parameters.
 *
 * Model: short-bearing (Ocvirk) pi-film (half-Sommerfeld / Gumbel cavitation) force on the
 * journal, the closed form of bevelrotor.elements.bearings.journal_nonlinear.short_bearing_force
 * (derivation there), in the node's lateral axes (x, y), the journal spinning at `speed` about
 * +z of those axes (negative: about -z):
 *
 *     p = (x0 + x, y0 + y),  v = (vx, vy),
 *     Fx_total, Fy_total = F(p, v),     Fx, Fy = F(p, v) - F(x0, y0, 0, 0),
 *     eccentricity_ratio = |p| / c.
 *
 * Outputs are algebraic functions of the current inputs and parameters (direct feedthrough, no
 * states): Model Exchange has nothing to integrate, a Co-Simulation step only advances time.  A
 * journal at or outside the clearance (e/c >= 1: the film force is singular there, the model has
 * no contact) fails the call that asks for an output, and a Co-Simulation step taken with such
 * inputs, with a one-line reason; nothing returns NaN.
 * Parameters are fixed (settable before ExitInitializationMode) and checked there.  Directional
 * derivatives of the outputs with respect to the inputs are exact (the analytic Jacobian of
 * journal_nonlinear.force_jacobian).  No FMU state, no input derivatives (the modelDescription
 * says so).
 *
 * The instance data is the BrModel of br_instance.h (u: the four inputs); the parameters live in
 * a BrBearing the `sched` pointer (model-specific data) points to.  Uses libm (sqrt, atan2, sin,
 * cos, fmod, the same functions the Python reference calls).
 */
#include "br_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model_data.h"

#if !defined(MODEL_BEARING) || !MODEL_BEARING
#error "br_bearing.c needs the model_data.h of a bearing FMU (MODEL_BEARING 1)"
#endif

#define BR_ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))
typedef char br_check_VR[(BR_ARRAY_LEN(MODEL_VR_KIND) >= (size_t)MODEL_NVR &&
                          BR_ARRAY_LEN(MODEL_VR_INDEX) >= (size_t)MODEL_NVR &&
                          BR_ARRAY_LEN(MODEL_VR_NAME) >= (size_t)MODEL_NVR)
                             ? 1
                             : -1];
typedef char br_check_sizes[(MODEL_NX == 0 && MODEL_NU == 4 && MODEL_NY == 5 && MODEL_NPAR == 7) ? 1 : -1];
typedef char br_check_PAR[(BR_ARRAY_LEN(MODEL_PAR_DEFAULT) == (size_t)MODEL_NPAR) ? 1 : -1];
typedef char br_check_guid_cap[(sizeof(MODEL_GUID) <= BR_GUID_CAP) ? 1 : -1];

/* parameter, input and output indices (the order of bevelrotor.export.bearing_fmu) */
enum { P_RADIUS, P_LENGTH, P_CLEARANCE, P_VISCOSITY, P_SPEED, P_X0, P_Y0 };
enum { U_X, U_Y, U_VX, U_VY };
enum { Y_FX, Y_FY, Y_FX_TOTAL, Y_FY_TOTAL, Y_ECC };

#define BR_T_REL_TOL 1e-9
#define BR_PI 3.14159265358979323846

typedef struct {
    double par[MODEL_NPAR];
} BrBearing;

static int is_finite(double v) { return (v - v) == 0.0; }
static double dabs(double v) { return v < 0.0 ? -v : v; }

static BrBearing *bearing(const BrModel *m) { return (BrBearing *)m->sched; }

/* ------------------------------------------------------------------------- */
/* the film force (closed form, see journal_nonlinear.py)                     */

static double sommerfeld_angle(double theta, double beta)
{
    /* eccentric anomaly: continuous in theta (1 + beta cos > 0 for beta < 1) */
    return theta - 2.0 * atan2(beta * sin(theta), 1.0 + beta * cos(theta));
}

/* film force on the journal at centre (x, y), velocity (vx, vy); eps = |p|/c < 1 (the caller checks) */
static void film_force(const double *par, double x, double y, double vx, double vy, double *fx, double *fy)
{
    const double c = par[P_CLEARANCE], w = par[P_SPEED];
    const double e = hypot(x, y), eps = e / c;
    double cp = 1.0, sp = 0.0, vr, vt, a_s, b_c, delta, q, sq, beta, g1, g2, dg, s1, s2, c1, c2;
    double d_s2, i_ss, i_sc, i_cc, k, f_r, f_t;
    if (e > 0.0) { /* a centred journal takes phi = 0 (every formula is continuous there) */
        cp = x / e;
        sp = y / e;
    }
    vr = vx * cp + vy * sp;
    vt = -vx * sp + vy * cp;
    a_s = 0.5 * w * eps - vt / c;
    b_c = -vr / c;
    delta = atan2(b_c, a_s);
    q = 1.0 - eps * eps;
    sq = sqrt(q);
    beta = eps / (1.0 + sq);
    g1 = sommerfeld_angle(-delta, beta);
    g2 = sommerfeld_angle(BR_PI - delta, beta);
    /* the pi-film arc maps to an advance of gamma in (0, 2 pi): floor modulo, as numpy's mod */
    dg = fmod(g2 - g1, 2.0 * BR_PI);
    if (dg != 0.0 && dg < 0.0) dg += 2.0 * BR_PI;
    g2 = g1 + dg;
    s1 = sin(g1);
    s2 = sin(g2);
    c1 = cos(g1);
    c2 = cos(g2);
    dg = g2 - g1;
    d_s2 = 0.5 * (s2 * c2 - s1 * c1);
    i_ss = (0.5 * dg - d_s2) / (q * sq);
    i_sc = (0.5 * (s2 * s2 - s1 * s1) + eps * (c2 - c1)) / (q * q);
    i_cc = (0.5 * dg + d_s2 - 2.0 * eps * (s2 - s1) + eps * eps * dg) / (q * q * sq);
    k = par[P_VISCOSITY] * par[P_RADIUS] * par[P_LENGTH] * par[P_LENGTH] * par[P_LENGTH] / (c * c);
    f_r = k * (a_s * i_sc + b_c * i_cc);
    f_t = k * (a_s * i_ss + b_c * i_sc);
    *fx = f_r * cp - f_t * sp;
    *fy = f_r * sp + f_t * cp;
}

/* the exact Jacobian of the film force (journal_nonlinear.force_jacobian: the pressure
 * differentiated under the integral on the fixed pi-film arc, four more integrals over
 * (1 + eps cos)^4): jq = dF/d(x, y) [N/m], jv = dF/d(vx, vy) [N s/m], row-major 2 x 2 */
static void film_jacobian(const double *par, double x, double y, double vx, double vy, double *jq, double *jv)
{
    const double c = par[P_CLEARANCE], w = par[P_SPEED];
    const double e = hypot(x, y), eps = e / c;
    double cp = 1.0, sp = 0.0, vr, vt, a_s, b_c, delta, q, sq, q2, beta, g1, g2, dg, s1, s2, c1, c2;
    double ds2, i_ss, i_sc, i_cc, s13, s23, c13, c23, l_sss, l_ssc, l_scc, l_ccc, kc, hw;
    double rt[2][4]; /* (rr, rt, tr, tt) of the position and velocity Jacobians in the e frame */
    int k;
    if (e > 0.0) {
        cp = x / e;
        sp = y / e;
    }
    vr = vx * cp + vy * sp;
    vt = -vx * sp + vy * cp;
    a_s = 0.5 * w * eps - vt / c;
    b_c = -vr / c;
    delta = atan2(b_c, a_s);
    q = 1.0 - eps * eps;
    sq = sqrt(q);
    q2 = q * q;
    beta = eps / (1.0 + sq);
    g1 = sommerfeld_angle(-delta, beta);
    g2 = sommerfeld_angle(BR_PI - delta, beta);
    dg = fmod(g2 - g1, 2.0 * BR_PI);
    if (dg < 0.0) dg += 2.0 * BR_PI;
    g2 = g1 + dg;
    s1 = sin(g1);
    s2 = sin(g2);
    c1 = cos(g1);
    c2 = cos(g2);
    dg = g2 - g1;
    ds2 = 0.5 * (s2 * c2 - s1 * c1);
    i_ss = (0.5 * dg - ds2) / (q * sq);
    i_sc = (0.5 * (s2 * s2 - s1 * s1) + eps * (c2 - c1)) / q2;
    i_cc = (0.5 * dg + ds2 - 2.0 * eps * (s2 - s1) + eps * eps * dg) / (q2 * sq);
    s13 = s1 * s1 * s1;
    s23 = s2 * s2 * s2;
    c13 = c1 * c1 * c1;
    c23 = c2 * c2 * c2;
    l_sss = (-(c2 - c1) + (c23 - c13) / 3.0) / q2;
    l_ssc = ((s23 - s13) / 3.0 - eps * (0.5 * dg - ds2)) / (q2 * sq);
    l_scc = (-((c2 - eps) * (c2 - eps) * (c2 - eps) - (c1 - eps) * (c1 - eps) * (c1 - eps)) / 3.0) / (q2 * q);
    l_ccc = ((s2 - s1) - (s23 - s13) / 3.0 - 3.0 * eps * (0.5 * dg + ds2) + 3.0 * eps * eps * (s2 - s1) -
             eps * eps * eps * dg) /
            (q2 * q * sq);
    kc = par[P_VISCOSITY] * par[P_RADIUS] * par[P_LENGTH] * par[P_LENGTH] * par[P_LENGTH] / (c * c) / c;
    hw = 0.5 * w;
    rt[0][0] = kc * (hw * i_sc - 3.0 * (a_s * l_scc + b_c * l_ccc));
    rt[0][1] = kc * (-hw * i_cc - 3.0 * (a_s * l_ssc + b_c * l_scc));
    rt[0][2] = kc * (hw * i_ss - 3.0 * (a_s * l_ssc + b_c * l_scc));
    rt[0][3] = kc * (-hw * i_sc - 3.0 * (a_s * l_sss + b_c * l_ssc));
    rt[1][0] = -kc * i_cc;
    rt[1][1] = -kc * i_sc;
    rt[1][2] = -kc * i_sc;
    rt[1][3] = -kc * i_ss;
    for (k = 0; k < 2; ++k) { /* T J T^T, T = [[cp, -sp], [sp, cp]] (columns e_r, e_t) */
        const double *j = rt[k];
        const double a = cp * j[0] - sp * j[2], b = cp * j[1] - sp * j[3];
        const double cc = sp * j[0] + cp * j[2], d = sp * j[1] + cp * j[3];
        double *o = k ? jv : jq;
        o[0] = a * cp - b * sp;
        o[1] = a * sp + b * cp;
        o[2] = cc * cp - d * sp;
        o[3] = cc * sp + d * cp;
    }
}

/* the parameters make a bearing: positive finite geometry, the equilibrium inside the clearance */
static int check_parameters(BrModel *m, const char *fn)
{
    static const char *const names[4] = {"radius", "length", "clearance", "viscosity"};
    const double *par = bearing(m)->par;
    size_t i;
    double ecc0;
    for (i = 0; i < 4; ++i) {
        if (!(par[i] > 0.0) || !is_finite(par[i]))
            return br_fail(m, "%s: parameter %s = %g must be > 0 and finite", fn, names[i], par[i]);
    }
    ecc0 = hypot(par[P_X0], par[P_Y0]) / par[P_CLEARANCE];
    if (!(ecc0 < 1.0))
        return br_fail(m,
                       "%s: the equilibrium (x0, y0) = (%g, %g) m is outside the clearance %g m "
                       "(e/c = %g >= 1)",
                       fn, par[P_X0], par[P_Y0], par[P_CLEARANCE], ecc0);
    return 0;
}

/* all five outputs from the current inputs; fails (e/c >= 1, bad parameters) with the reason */
static int outputs(BrModel *m, const char *fn, double *y)
{
    const double *par = bearing(m)->par;
    const double px = par[P_X0] + m->u[U_X], py = par[P_Y0] + m->u[U_Y];
    double ecc, f0x, f0y;
    if (check_parameters(m, fn)) return 1;
    ecc = hypot(px, py) / par[P_CLEARANCE];
    if (!(ecc < 1.0))
        return br_fail(m,
                       "%s: journal outside its clearance at t = %.17g: e/c = %.6g >= 1 (x0 + x, y0 + y) = "
                       "(%.6g, %.6g) m, clearance %.6g m: the short-bearing film has no contact model",
                       fn, m->time, ecc, px, py, par[P_CLEARANCE]);
    film_force(par, px, py, m->u[U_VX], m->u[U_VY], &y[Y_FX_TOTAL], &y[Y_FY_TOTAL]);
    film_force(par, par[P_X0], par[P_Y0], 0.0, 0.0, &f0x, &f0y);
    y[Y_FX] = y[Y_FX_TOTAL] - f0x;
    y[Y_FY] = y[Y_FY_TOTAL] - f0y;
    y[Y_ECC] = ecc;
    if (!is_finite(y[0]) || !is_finite(y[1]) || !is_finite(y[2]) || !is_finite(y[3]))
        return br_fail(m, "%s: the film force is not finite at e/c = %.6g (inputs not finite?)", fn, ecc);
    return 0;
}

/* ------------------------------------------------------------------------- */
/* life cycle                                                                */

int br_model_create(BrModel *m, br_calloc_fn alloc_fn, br_free_fn free_fn, const char *api, int cs,
                    int hasTimeVar)
{
    memset(m, 0, sizeof(*m));
    m->nx = (unsigned)MODEL_NX;
    m->nu = (unsigned)MODEL_NU;
    memcpy(m->guid, MODEL_GUID, sizeof(MODEL_GUID)); /* zero padded by the memset */
    m->calloc_fn = alloc_fn;
    m->free_fn = free_fn;
    m->api = api;
    m->cs = cs ? 1 : 0;
    m->hasTimeVar = hasTimeVar ? 1 : 0;
    m->mode = BR_M_INSTANTIATED;
    m->logMask = BR_LOG_ALL;
    m->u = (double *)alloc_fn(MODEL_NU, sizeof(double));
    m->sched = alloc_fn(1, sizeof(BrBearing));
    if (!m->u || !m->sched) return 1;
    br_model_reset(m);
    return 0;
}

int br_model_resources(BrModel *m, const char *fn, const char *location, int isUri)
{
    (void)m;
    (void)fn;
    (void)location;
    (void)isUri;
    return 0;
}

void br_model_destroy(BrModel *m)
{
    if (m->u) m->free_fn(m->u);
    if (m->sched) m->free_fn(m->sched);
    m->u = NULL;
    m->sched = NULL;
}

static int is_our_guid(const char *g) { return br_guid_is(g, MODEL_GUID, sizeof(MODEL_GUID)); }

int br_model_is_ours(const BrModel *m)
{
    return m->nx == (unsigned)MODEL_NX && m->nu == (unsigned)MODEL_NU && is_our_guid(m->guid);
}

void br_model_reset(BrModel *m)
{
    size_t i;
    for (i = 0; i < MODEL_NU; ++i) m->u[i] = 0.0;
    for (i = 0; i < MODEL_NPAR; ++i) bearing(m)->par[i] = MODEL_PAR_DEFAULT[i];
    m->time = 0.0;
    m->startTime = 0.0;
    m->mode = BR_M_INSTANTIATED;
}

/* ------------------------------------------------------------------------- */
/* the states argument (logging, modes, time: br_instance.c, shared with br_model.c) */

int br_check_nx(BrModel *m, const char *fn, size_t n, const char *what)
{
    if (n != 0) return br_fail(m, "%s: %s = %u, the model has 0 (a bearing FMU has no states)", fn, what, (unsigned)n);
    return 0;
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
    return (size_t)vr < (size_t)MODEL_NVR && MODEL_VR_KIND[vr] != BR_VR_NONE;
}

const char *br_vr_name(unsigned vr)
{
    if (vr == (unsigned)MODEL_VR_TIME) return "time";
    return (size_t)vr < (size_t)MODEL_NVR ? MODEL_VR_NAME[vr] : "?";
}

int br_get_floats(BrModel *m, const char *fn, const char *type, const unsigned *vr, size_t n,
                  double *value)
{
    size_t i;
    int need = 0;
    double y[MODEL_NY];
    for (i = 0; i < n; ++i) {
        if (br_check_vr(m, fn, vr[i])) return 1;
        if (!br_is_float_vr(vr[i]))
            return br_fail(m, "%s: '%s' (vr %u) is not a %s variable", fn, br_vr_name(vr[i]), vr[i], type);
        if (!(m->hasTimeVar && vr[i] == (unsigned)MODEL_VR_TIME) && MODEL_VR_KIND[vr[i]] == BR_VR_OUTPUT)
            need = 1;
    }
    /* one evaluation for all outputs of the call; a failure writes nothing */
    if (need && outputs(m, fn, y)) return 1;
    for (i = 0; i < n; ++i) {
        const unsigned r = vr[i];
        if (m->hasTimeVar && r == (unsigned)MODEL_VR_TIME) {
            value[i] = m->time;
            continue;
        }
        switch (MODEL_VR_KIND[r]) {
        case BR_VR_INPUT: value[i] = m->u[MODEL_VR_INDEX[r]]; break;
        case BR_VR_OUTPUT: value[i] = y[MODEL_VR_INDEX[r]]; break;
        default: value[i] = bearing(m)->par[MODEL_VR_INDEX[r]]; break; /* BR_VR_PARAMETER */
        }
    }
    return 0;
}

static int check_set_float(BrModel *m, const char *fn, unsigned vr, double value)
{
    if (br_check_vr(m, fn, vr)) return 1;
    if (m->hasTimeVar && vr == (unsigned)MODEL_VR_TIME)
        return br_fail(m, "%s: variable 'time' (vr %u) is not settable", fn, vr);
    switch (MODEL_VR_KIND[vr]) {
    case BR_VR_INPUT: break;
    case BR_VR_PARAMETER:
        if (!(m->mode & (BR_M_INSTANTIATED | BR_M_INIT)))
            return br_fail(m,
                           "%s: fixed parameter '%s' (vr %u) can only be set before "
                           "%sExitInitializationMode (state is %s)",
                           fn, MODEL_VR_NAME[vr], vr, m->api, br_mode_name(m->mode));
        break;
    default: return br_fail(m, "%s: variable '%s' (vr %u) is not settable", fn, MODEL_VR_NAME[vr], vr);
    }
    if (!is_finite(value))
        return br_fail(m, "%s: value %g for '%s' (vr %u) is not finite", fn, value, MODEL_VR_NAME[vr], vr);
    return 0;
}

int br_set_floats(BrModel *m, const char *fn, const unsigned *vr, size_t n, const double *value)
{
    size_t i;
    for (i = 0; i < n; ++i) { /* validate everything first: a rejected call changes nothing */
        if (check_set_float(m, fn, vr[i], value[i])) return 1;
    }
    for (i = 0; i < n; ++i) {
        const size_t k = MODEL_VR_INDEX[vr[i]];
        if (MODEL_VR_KIND[vr[i]] == BR_VR_INPUT)
            m->u[k] = value[i];
        else
            bearing(m)->par[k] = value[i];
    }
    return 0;
}

static int no_bools(BrModel *m, const char *fn, const unsigned *vr, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (br_check_vr(m, fn, vr[i])) return 1;
        return br_fail(m, "%s: '%s' (vr %u) is not a Boolean variable", fn, br_vr_name(vr[i]), vr[i]);
    }
    return 0;
}

int br_check_get_bools(BrModel *m, const char *fn, const unsigned *vr, size_t n) { return no_bools(m, fn, vr, n); }
int br_check_set_bools(BrModel *m, const char *fn, const unsigned *vr, size_t n) { return no_bools(m, fn, vr, n); }

int br_get_bool(BrModel *m, const char *fn, unsigned vr, int *value)
{
    *value = 0;
    return no_bools(m, fn, &vr, 1);
}

void br_apply_set_bool(BrModel *m, unsigned vr, int value)
{
    (void)m;
    (void)vr;
    (void)value;
}

int br_set_input_derivatives(BrModel *m, const char *fn, const unsigned *vr, size_t nvr,
                             const int *order, const double *value)
{
    (void)vr;
    (void)order;
    (void)value;
    if (nvr == 0) return 0;
    return br_fail(m, "%s: not supported (canInterpolateInputs = false: the force follows the inputs "
                      "as set)", fn);
}

/* ------------------------------------------------------------------------- */
/* time, (no) states, steps                                                  */

int br_set_states(BrModel *m, const char *fn, const double *x)
{
    (void)m;
    (void)fn;
    (void)x;
    return 0;
}

void br_get_states(const BrModel *m, double *x)
{
    (void)m;
    (void)x;
}

void br_derivatives(const BrModel *m, double *dx)
{
    (void)m;
    (void)dx;
}

void br_nominals(double *nominals) { (void)nominals; }

int br_exit_initialization(BrModel *m)
{
    char fn[48];
    snprintf(fn, sizeof(fn), "%sExitInitializationMode", m->api);
    return check_parameters(m, fn);
}

int br_do_step(BrModel *m, const char *fn, double tc, double h, int *recomputed)
{
    double at, tol, y[MODEL_NY];
    *recomputed = 0;
    if (!is_finite(h) || !(h > 0.0))
        return br_fail(m, "%s: communicationStepSize = %g must be positive and finite", fn, h);
    if (!is_finite(tc)) return br_fail(m, "%s: currentCommunicationPoint is not finite", fn);
    if (!is_finite(tc + h) || !(tc + h > tc))
        return br_fail(m,
                       "%s: currentCommunicationPoint + communicationStepSize = %.17g + %.17g "
                       "does not advance time (overflow or below its resolution)",
                       fn, tc, h);
    at = dabs(m->time);
    tol = BR_T_REL_TOL * (at > h ? at : h);
    if (!(dabs(tc - m->time) <= tol))
        return br_fail(m, "%s: currentCommunicationPoint = %.17g does not match the FMU time %.17g", fn, tc,
                       m->time);
    /* the inputs of this step must be a journal inside its clearance: a master that reads the
     * outputs only later still stops at the step that left the bearing */
    if (outputs(m, fn, y)) return 1;
    m->time = tc + h; /* no states: the outputs follow the inputs of the next exchange */
    return 0;
}

int br_directional_derivative(BrModel *m, const char *fn, const unsigned *unknowns, size_t nUnknown,
                              const unsigned *knowns, size_t nKnown, const double *seed,
                              double *sensitivity)
{
    /* d(outputs)/d(inputs) at the current inputs, exact: J = [jq jv] for Fx, Fy and the totals
     * (the static force is a constant), d(e/c)/d(x, y) = (x0 + x, y0 + y) / (e c) (0 at e = 0,
     * where e/c has no derivative) */
    const double *par = bearing(m)->par;
    double y[MODEL_NY], jq[4], jv[4], row[MODEL_NY][MODEL_NU], px, py, e;
    size_t i, k;
    for (k = 0; k < nKnown; ++k) {
        if (br_check_vr(m, fn, knowns[k])) return 1;
        if ((m->hasTimeVar && knowns[k] == (unsigned)MODEL_VR_TIME) || MODEL_VR_KIND[knowns[k]] != BR_VR_INPUT)
            return br_fail(m, "%s: known '%s' (vr %u) is not an input", fn, br_vr_name(knowns[k]), knowns[k]);
        if (!is_finite(seed[k]))
            return br_fail(m, "%s: seed %g for '%s' is not finite", fn, seed[k], br_vr_name(knowns[k]));
    }
    for (i = 0; i < nUnknown; ++i) {
        if (br_check_vr(m, fn, unknowns[i])) return 1;
        if ((m->hasTimeVar && unknowns[i] == (unsigned)MODEL_VR_TIME) || MODEL_VR_KIND[unknowns[i]] != BR_VR_OUTPUT)
            return br_fail(m, "%s: unknown '%s' (vr %u) is not an output", fn, br_vr_name(unknowns[i]), unknowns[i]);
    }
    if (outputs(m, fn, y)) return 1; /* the same checks as the outputs: e/c < 1, parameters */
    px = par[P_X0] + m->u[U_X];
    py = par[P_Y0] + m->u[U_Y];
    film_jacobian(par, px, py, m->u[U_VX], m->u[U_VY], jq, jv);
    for (i = 0; i < 2; ++i) {
        for (k = 0; k < 2; ++k) {
            row[Y_FX + i][k] = row[Y_FX_TOTAL + i][k] = jq[2 * i + k];
            row[Y_FX + i][2 + k] = row[Y_FX_TOTAL + i][2 + k] = jv[2 * i + k];
        }
    }
    e = hypot(px, py);
    row[Y_ECC][0] = e > 0.0 ? px / (e * par[P_CLEARANCE]) : 0.0;
    row[Y_ECC][1] = e > 0.0 ? py / (e * par[P_CLEARANCE]) : 0.0;
    row[Y_ECC][2] = row[Y_ECC][3] = 0.0;
    for (i = 0; i < nUnknown; ++i) {
        double sum = 0.0;
        for (k = 0; k < nKnown; ++k) sum += row[MODEL_VR_INDEX[unknowns[i]]][MODEL_VR_INDEX[knowns[k]]] * seed[k];
        sensitivity[i] = sum;
    }
    return 0;
}

/* ------------------------------------------------------------------------- */
/* FMU state: not supported (canGetAndSetFMUstate = false)                    */

static int no_state(BrModel *m, const char *fn)
{
    return br_fail(m, "%s: not supported by the bearing FMU (canGetAndSetFMUstate = false; it has no "
                      "state besides its inputs)", fn);
}

int br_state_get(BrModel *m, const char *fn, void **state)
{
    (void)state;
    return no_state(m, fn);
}

int br_state_set(BrModel *m, const char *fn, void *state)
{
    (void)state;
    return no_state(m, fn);
}

int br_state_free(BrModel *m, const char *fn, void **state)
{
    if (state == NULL || *state == NULL) return 0;
    return no_state(m, fn);
}

int br_state_size(BrModel *m, const char *fn, void *state, size_t *size)
{
    (void)state;
    (void)size;
    return no_state(m, fn);
}

int br_state_serialize(BrModel *m, const char *fn, void *state, unsigned char *buf, size_t size)
{
    (void)state;
    (void)buf;
    (void)size;
    return no_state(m, fn);
}

int br_state_deserialize(BrModel *m, const char *fn, const unsigned char *buf, size_t size, void **state)
{
    (void)buf;
    (void)size;
    (void)state;
    return no_state(m, fn);
}

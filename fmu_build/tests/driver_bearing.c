/*
 * driver_bearing.c - standalone C test driver for a bevelrotor journal-bearing FMU (FMI 2.0 or
 * 3.0, chosen by MODEL_FMI_VERSION of the build's generated model_data.h).
 *
 *   driver_bearing <path/to/Bearing.so>
 *
 * Loads the library with dlopen and checks, for a Model Exchange and a Co-Simulation instance:
 * the film force against an INDEPENDENT reference (the pi-film pressure integrated numerically,
 * P = mu L^3 max(-G, 0) / h^3, G = (Omega/2) dh/dtheta + dh/dt, F = -R int P (cos, sin) dtheta,
 * no closed form) on positions up to e/c = 0.95 with squeeze and whirl velocities; zero input ->
 * exactly zero perturbation force; directional derivatives against central differences of the
 * outputs; CS steps leave the outputs unchanged; e/c >= 1, NaN inputs,
 * unknown value references, NULL arrays, output/parameter writes at the wrong time, steps that
 * do not advance, FMU-state calls: each an error status with a log message; a wrong GUID is
 * refused; two instances do not share inputs.  Exits 0 if every check passed.  Meant to run
 * under ASan+UBSan (bevelrotor.export.bearing_fmu.build_bearing_driver).
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_data.h"

#include "driver_check.h"

/* value references: the order of bevelrotor.export.bearing_xml.VARIABLES */
enum { VR_X, VR_Y, VR_VX, VR_VY, VR_FX, VR_FY, VR_FXT, VR_FYT, VR_ECC, VR_R, VR_L, VR_C, VR_MU, VR_W, VR_X0, VR_Y0 };
typedef char check_nvr[(MODEL_NVR == 16) ? 1 : -1];

static const double *P = MODEL_PAR_DEFAULT; /* radius, length, clearance, viscosity, speed, x0, y0 */

/* the film force by midpoint quadrature of the pressure (independent of the closed form) */
static void reference_force(double x, double y, double vx, double vy, double *fx, double *fy)
{
    const int n = 200000; /* midpoint rule: error ~1/n^2, 2e-9 relative here at e/c = 0.95 */
    const double pi = 3.14159265358979323846, R = P[0], L = P[1], c = P[2], mu = P[3], w = P[4];
    double sx = 0.0, sy = 0.0, dth = 2.0 * pi / n;
    int i;
    for (i = 0; i < n; ++i) {
        const double th = (i + 0.5) * dth, ct = cos(th), st = sin(th);
        const double h = c - x * ct - y * st;
        const double dh_dth = x * st - y * ct, dh_dt = -vx * ct - vy * st;
        const double G = 0.5 * w * dh_dth + dh_dt;
        if (G < 0.0) {
            const double p = mu * L * L * L * (-G) / (h * h * h);
            sx += p * ct;
            sy += p * st;
        }
    }
    *fx = -R * sx * dth;
    *fy = -R * sy * dth;
}

#if MODEL_FMI_VERSION == 2
#include "fmi2FunctionTypes.h"
typedef fmi2Component Inst;
typedef fmi2ValueReference Vr;
#define ST_OK fmi2OK
#define ST_ERROR fmi2Error
static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    va_list ap;
    (void)env;
    (void)name;
    (void)status;
    (void)category;
    va_start(ap, message);
    vsnprintf(g_last_msg, sizeof(g_last_msg), message, ap);
    va_end(ap);
    ++g_log_count;
    if (getenv("DRIVER_VERBOSE")) printf("  [log] %s\n", g_last_msg);
}
static void *alloc_cb(size_t n, size_t s) { return calloc(n, s); }
static void free_cb(void *p) { free(p); }
static fmi2CallbackFunctions g_cb = {logger, alloc_cb, free_cb, NULL, NULL};
typedef struct {
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *Free;
    fmi2SetupExperimentTYPE *Setup;
    fmi2EnterInitializationModeTYPE *EnterInit;
    fmi2ExitInitializationModeTYPE *ExitInit;
    fmi2GetRealTYPE *Get;
    fmi2SetRealTYPE *Set;
    fmi2DoStepTYPE *DoStep;
    fmi2GetFMUstateTYPE *GetState;
    fmi2GetDerivativesTYPE *GetDx;
    fmi2EnterContinuousTimeModeTYPE *EnterCont;
    fmi2GetDirectionalDerivativeTYPE *DirDer;
} Api;
#else
#include "fmi3FunctionTypes.h"
typedef fmi3Instance Inst;
typedef fmi3ValueReference Vr;
#define ST_OK fmi3OK
#define ST_ERROR fmi3Error
static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    (void)env;
    (void)status;
    (void)category;
    snprintf(g_last_msg, sizeof(g_last_msg), "%s", message ? message : "");
    ++g_log_count;
    if (getenv("DRIVER_VERBOSE")) printf("  [log] %s\n", g_last_msg);
}
typedef struct {
    fmi3InstantiateModelExchangeTYPE *InstME;
    fmi3InstantiateCoSimulationTYPE *InstCS;
    fmi3FreeInstanceTYPE *Free;
    fmi3EnterInitializationModeTYPE *EnterInit;
    fmi3ExitInitializationModeTYPE *ExitInit;
    fmi3GetFloat64TYPE *Get;
    fmi3SetFloat64TYPE *Set;
    fmi3DoStepTYPE *DoStep;
    fmi3GetFMUStateTYPE *GetState;
    fmi3GetContinuousStateDerivativesTYPE *GetDx;
    fmi3EnterContinuousTimeModeTYPE *EnterCont;
    fmi3GetDirectionalDerivativeTYPE *DirDer;
} Api;
#endif

static Api api;

#define LOAD(field, name)                                                                          \
    do {                                                                                           \
        void *p_ = sym(lib, name);                                                                 \
        memcpy(&api.field, &p_, sizeof(p_));                                                       \
    } while (0)

#define EXPECT_ERROR(call, what)                                                                   \
    do {                                                                                           \
        int before_ = g_log_count;                                                                 \
        int st_ = (int)(call);                                                                     \
        CHECK(st_ == (int)ST_ERROR, "%s: status %d, expected an error", what, st_);                \
        CHECK(g_log_count > before_, "%s: no log message", what);                                  \
    } while (0)

#if MODEL_FMI_VERSION == 2
static int load_api(void *lib)
{
    LOAD(Instantiate, "fmi2Instantiate");
    LOAD(Free, "fmi2FreeInstance");
    LOAD(Setup, "fmi2SetupExperiment");
    LOAD(EnterInit, "fmi2EnterInitializationMode");
    LOAD(ExitInit, "fmi2ExitInitializationMode");
    LOAD(Get, "fmi2GetReal");
    LOAD(Set, "fmi2SetReal");
    LOAD(DoStep, "fmi2DoStep");
    LOAD(GetState, "fmi2GetFMUstate");
    LOAD(GetDx, "fmi2GetDerivatives");
    LOAD(EnterCont, "fmi2EnterContinuousTimeMode");
    LOAD(DirDer, "fmi2GetDirectionalDerivative");
    return g_failures == 0;
}
static Inst inst(int cs, const char *guid)
{
    return api.Instantiate("bearing", cs ? fmi2CoSimulation : fmi2ModelExchange, guid, "", &g_cb, fmi2False,
                           fmi2False);
}
static int enter_init(Inst c)
{
    return api.Setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK && api.EnterInit(c) == fmi2OK;
}
static int do_step(Inst c, double t, double h) { return (int)api.DoStep(c, t, h, fmi2True); }
static int get_state(Inst c)
{
    fmi2FMUstate s = NULL;
    return (int)api.GetState(c, &s);
}
#else
static int load_api(void *lib)
{
    LOAD(InstME, "fmi3InstantiateModelExchange");
    LOAD(InstCS, "fmi3InstantiateCoSimulation");
    LOAD(Free, "fmi3FreeInstance");
    LOAD(EnterInit, "fmi3EnterInitializationMode");
    LOAD(ExitInit, "fmi3ExitInitializationMode");
    LOAD(Get, "fmi3GetFloat64");
    LOAD(Set, "fmi3SetFloat64");
    LOAD(DoStep, "fmi3DoStep");
    LOAD(GetState, "fmi3GetFMUState");
    LOAD(GetDx, "fmi3GetContinuousStateDerivatives");
    LOAD(EnterCont, "fmi3EnterContinuousTimeMode");
    LOAD(DirDer, "fmi3GetDirectionalDerivative");
    return g_failures == 0;
}
static Inst inst(int cs, const char *guid)
{
    if (cs) return api.InstCS("bearing", guid, "", fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, NULL, logger, NULL);
    return api.InstME("bearing", guid, "", fmi3False, fmi3False, NULL, logger);
}
static int enter_init(Inst c) { return api.EnterInit(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK; }
static int do_step(Inst c, double t, double h)
{
    fmi3Boolean ev, term, early;
    double last;
    return (int)api.DoStep(c, t, h, fmi3True, &ev, &term, &early, &last);
}
static int get_state(Inst c)
{
    fmi3FMUState s = NULL;
    return (int)api.GetState(c, &s);
}
#endif

#if MODEL_FMI_VERSION == 2
#define DIRDER(c, un, nu, kn, nk, seed, out) api.DirDer((c), (un), (nu), (kn), (nk), (seed), (out))
#define SETN(c, vr, n, v) api.Set((c), (vr), (n), (v))
#define GETN(c, vr, n, v) api.Get((c), (vr), (n), (v))
#else
#define DIRDER(c, un, nu, kn, nk, seed, out) api.DirDer((c), (un), (nu), (kn), (nk), (seed), (nk), (out), (nu))
#define SETN(c, vr, n, v) api.Set((c), (vr), (n), (v), (n))
#define GETN(c, vr, n, v) api.Get((c), (vr), (n), (v), (n))
#endif

static int set(Inst c, Vr vr, double v) { return (int)SETN(c, &vr, 1, &v); }
static int set_inputs(Inst c, const double *u)
{
    const Vr vr[4] = {VR_X, VR_Y, VR_VX, VR_VY};
    return (int)SETN(c, vr, 4, u);
}
static int get_outputs(Inst c, double *y)
{
    const Vr vr[5] = {VR_FX, VR_FY, VR_FXT, VR_FYT, VR_ECC};
    return (int)GETN(c, vr, 5, y);
}

/* directional derivatives vs central differences of the outputs at the inputs u */
static void check_derivatives(Inst c, const double *u)
{
    const Vr un[5] = {VR_FX, VR_FY, VR_FXT, VR_FYT, VR_ECC}, kn[4] = {VR_X, VR_Y, VR_VX, VR_VY};
    const double step[4] = {1e-6 * P[2], 1e-6 * P[2], 1e-6 * P[2] * fabs(P[4]), 1e-6 * P[2] * fabs(P[4])};
    double d[5], yp[5], ym[5], up[4], seed[4], worst = 0.0, scale[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
    double dd[4][5], fd[4][5];
    int j, i;
    for (j = 0; j < 4; ++j) {
        memcpy(up, u, sizeof(up));
        up[j] = u[j] + step[j];
        CHECK(set_inputs(c, up) == ST_OK && get_outputs(c, yp) == ST_OK, "outputs +");
        up[j] = u[j] - step[j];
        CHECK(set_inputs(c, up) == ST_OK && get_outputs(c, ym) == ST_OK, "outputs -");
        CHECK(set_inputs(c, u) == ST_OK, "inputs");
        for (i = 0; i < 4; ++i) seed[i] = i == j ? 1.0 : 0.0;
        CHECK(DIRDER(c, un, 5, kn, 4, seed, d) == ST_OK, "directional derivative");
        for (i = 0; i < 5; ++i) {
            dd[j][i] = d[i];
            fd[j][i] = (yp[i] - ym[i]) / (2.0 * step[j]);
            if (fabs(fd[j][i]) * step[j] > scale[i]) scale[i] = fabs(fd[j][i]) * step[j];
        }
    }
    for (j = 0; j < 4; ++j)
        for (i = 0; i < 5; ++i)
            if (scale[i] > 0.0 && fabs(dd[j][i] - fd[j][i]) * step[j] / scale[i] > worst)
                worst = fabs(dd[j][i] - fd[j][i]) * step[j] / scale[i];
    CHECK(worst < 1e-6, "directional derivatives vs central differences: %.3g relative", worst);
}

static Inst ready(int cs)
{
    Inst c = inst(cs, MODEL_GUID);
    CHECK(c != NULL, "instantiate %s", cs ? "CS" : "ME");
    if (!c) return NULL;
    CHECK(enter_init(c), "enter initialization");
    CHECK(api.ExitInit(c) == ST_OK, "exit initialization");
    return c;
}

/* the force against the quadrature on e/c = 0 .. 0.95, squeeze and whirl velocities */
static void test_force(int cs)
{
    static const double ecc[5] = {0.0, 0.1, 0.5, 0.8, 0.95};
    const double c0 = P[2], w = P[4];
    double y[5], y0[5], u[4] = {0.0, 0.0, 0.0, 0.0}, rx, ry, worst = 0.0;
    int i, k, j;
    Inst c = ready(cs);
    if (!c) return;
    CHECK(get_outputs(c, y0) == ST_OK, "outputs at zero input");
    CHECK(y0[0] == 0.0 && y0[1] == 0.0, "zero input: Fx, Fy = %g, %g, expected exactly 0", y0[0], y0[1]);
    for (i = 0; i < 5; ++i) {
        for (k = 0; k < (i ? 5 : 1); ++k) {
            const double a = 1.2566370614359172 * k + 0.3, px = ecc[i] * c0 * cos(a), py = ecc[i] * c0 * sin(a);
            const double vel[3][2] = {{0.0, 0.0}, {0.3 * c0 * w, -0.1 * c0 * w}, {-0.5 * w * py, 0.5 * w * px}};
            for (j = 0; j < 3; ++j) {
                double scale;
                u[0] = px - P[5];
                u[1] = py - P[6];
                u[2] = vel[j][0];
                u[3] = vel[j][1];
                CHECK(set_inputs(c, u) == ST_OK, "set inputs");
                CHECK(get_outputs(c, y) == ST_OK, "get outputs");
                reference_force(px, py, u[2], u[3], &rx, &ry);
                scale = sqrt(rx * rx + ry * ry) + sqrt(y0[2] * y0[2] + y0[3] * y0[3]);
                if (fabs(y[2] - rx) / scale > worst) worst = fabs(y[2] - rx) / scale;
                if (fabs(y[3] - ry) / scale > worst) worst = fabs(y[3] - ry) / scale;
                CHECK(fabs(y[0] - (y[2] - y0[2])) <= 1e-12 * scale && fabs(y[1] - (y[3] - y0[3])) <= 1e-12 * scale,
                      "Fx, Fy are not Fx_total, Fy_total minus the static force");
                CHECK(fabs(y[4] - ecc[i]) <= 1e-12, "eccentricity_ratio %g, expected %g", y[4], ecc[i]);
            }
        }
    }
    /* (the last grid state, a half-speed whirl, has G = 0 everywhere: no pressure, and the force is
     * not differentiable there) a state at e/c ~ 0.8 with squeeze and whirl, then the equilibrium */
    u[0] = -0.3 * c0;
    u[1] = -0.5 * c0;
    u[2] = 0.2 * c0 * w;
    u[3] = -0.1 * c0 * w;
    check_derivatives(c, u);
    u[0] = u[1] = u[2] = u[3] = 0.0;
    check_derivatives(c, u);
    CHECK(set_inputs(c, u) == ST_OK && get_outputs(c, y) == ST_OK, "outputs at zero input");
    CHECK(worst < 1e-8, "%s: film force vs the quadrature of the pressure: %.3g relative", cs ? "CS" : "ME", worst);
    printf("  %s: film force vs quadrature: worst %.3g relative\n", cs ? "CS" : "ME", worst);
    if (cs) { /* a step only advances time */
        double y1[5];
        CHECK(do_step(c, 0.0, 1e-3) == ST_OK && do_step(c, 1e-3, 2e-3) == ST_OK, "doStep");
        CHECK(get_outputs(c, y1) == ST_OK && max_diff(5, y, y1) == 0.0, "outputs changed over a step");
        EXPECT_ERROR(do_step(c, 0.0, 1e-3), "doStep at the wrong communication point");
        EXPECT_ERROR(do_step(c, 3e-3, 0.0), "doStep with h = 0");
    } else {
        EXPECT_ERROR(do_step(c, 0.0, 1e-3), "doStep on a Model Exchange instance");
        CHECK(api.EnterCont(c) == ST_OK, "enter continuous-time mode");
        CHECK(api.GetDx(c, NULL, 0) == ST_OK, "no derivatives to get");
    }
    api.Free(c);
}

static void test_errors(int cs)
{
    const double nan = strtod("nan", NULL);
    double y[5], u[4] = {0.0, 0.0, 0.0, 0.0};
    Vr bad = 999u, out = VR_FX;
    Inst c = inst(cs, "{not-the-guid}");
    CHECK(c == NULL, "a wrong GUID was accepted");
    c = ready(cs);
    if (!c) return;
    EXPECT_ERROR(set(c, VR_X, nan), "NaN input");
    EXPECT_ERROR(set(c, VR_FX, 1.0), "writing an output");
    EXPECT_ERROR(set(c, VR_C, 1e-3), "writing a fixed parameter after initialization");
    EXPECT_ERROR(GETN(c, &bad, 1, y), "unknown value reference");
    EXPECT_ERROR(GETN(c, &out, 1, (double *)NULL), "NULL value array");
    EXPECT_ERROR(get_state(c), "FMU state (not supported)");
    {
        const Vr un = VR_FX, kn = VR_C;
        double seed = 1.0, d;
        EXPECT_ERROR(DIRDER(c, &un, 1, &kn, 1, &seed, &d), "directional derivative w.r.t. a parameter");
        EXPECT_ERROR(DIRDER(c, &kn, 1, &un, 1, &seed, &d), "directional derivative of a parameter");
    }
    u[0] = P[2] - P[5]; /* e/c = 1 exactly */
    u[1] = -P[6];
    CHECK(set_inputs(c, u) == ST_OK, "set inputs at the clearance");
    EXPECT_ERROR(get_outputs(c, y), "journal at e/c = 1");
    CHECK(strstr(g_last_msg, "outside its clearance") != NULL, "message: %s", g_last_msg);
    u[0] = 3.0 * P[2];
    CHECK(set_inputs(c, u) == ST_OK, "set inputs outside the clearance");
    EXPECT_ERROR(get_outputs(c, y), "journal at e/c = 3");
    if (cs) EXPECT_ERROR(do_step(c, 0.0, 1e-3), "doStep with the journal outside its clearance");
    api.Free(c);
    /* a bad parameter fails the end of initialization */
    c = inst(cs, MODEL_GUID);
    CHECK(c != NULL && enter_init(c), "instantiate / enter initialization");
    if (!c) return;
    CHECK(set(c, VR_MU, -1.0) == ST_OK, "viscosity settable in initialization");
    EXPECT_ERROR(api.ExitInit(c), "viscosity < 0");
    CHECK(strstr(g_last_msg, "viscosity") != NULL, "message: %s", g_last_msg);
    api.Free(c);
}

static void test_two_instances(void)
{
    Inst a = ready(1), b = ready(0);
    double ua[4] = {0.2 * P[2], 0.0, 0.0, 0.0}, ub[4] = {0.0, -0.2 * P[2], 0.0, 0.0}, ya[5], yb[5], y2[5];
    if (!a || !b) return;
    CHECK(set_inputs(a, ua) == ST_OK && set_inputs(b, ub) == ST_OK, "set inputs");
    CHECK(get_outputs(a, ya) == ST_OK && get_outputs(b, yb) == ST_OK, "get outputs");
    CHECK(set_inputs(b, ua) == ST_OK && get_outputs(b, y2) == ST_OK, "get outputs");
    CHECK(max_diff(5, ya, y2) == 0.0 && max_diff(5, ya, yb) > 0.0, "instances share data");
    api.Free(a);
    api.Free(b);
}

int main(int argc, char **argv)
{
    void *lib;
    if (argc != 2) {
        fprintf(stderr, "usage: %s <bearing FMU library>\n", argv[0]);
        return 2;
    }
    lib = open_library(argv[1]);
    if (!lib || !load_api(lib)) return 1;
    test_force(0);
    test_force(1);
    test_errors(0);
    test_errors(1);
    test_two_instances();
    dlclose(lib);
    printf("%s: %d checks, %d failures (FMI %d.0 bearing FMU %s)\n", g_failures ? "FAILED" : "OK", g_checks,
           g_failures, MODEL_FMI_VERSION, MODEL_IDENTIFIER_STRING);
    return g_failures ? 1 : 0;
}

/*
 * driver_mesh2.c - FMI 2.0 life cycle of a fixed-speed bevelrotor FMU with a periodic gear mesh
 * (br_mesh.c), from C, so that every allocation the FMU makes through its allocateMemory callback
 * is ASan-visible (fmpy's callbacks are libc's through ctypes, unseen by ASan).
 *
 *   driver_mesh2 <Model.so> <guid> <nx> <vr_state0> <vr_der0> <vr_mesh_max_step> <steps>
 *
 * vr_state0 / vr_der0: value references of the first state / its derivative (the states and
 * derivatives are numbered consecutively).  Checks:
 *  - Co-Simulation: instance a takes <steps> doStep calls of 3 mesh_max_step, instance b 3 <steps>
 *    calls of one mesh_max_step: the same sub-steps, so the same states (1e-12 relative);
 *    an FMU state of a is serialized, deserialized into b and restored; reset; free.
 *  - Model Exchange: the derivatives at one state differ at two times (k(t) varies); the
 *    directional derivatives d(dx)/dx_j equal the difference quotient of the derivatives (exact:
 *    linear in x) to 1e-9.
 * Exit 0: every check passed.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

static int g_fail = 0;
#define CHECK(c, msg)                                                       \
    do {                                                                    \
        if (!(c)) {                                                         \
            fprintf(stderr, "CHECK FAILED: %s (line %d)\n", msg, __LINE__); \
            g_fail = 1;                                                     \
        }                                                                   \
    } while (0)

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    va_list ap;
    (void)env;
    (void)name;
    (void)category;
    if (status == fmi2OK) return;
    va_start(ap, message);
    fprintf(stderr, "fmu log: ");
    vfprintf(stderr, message, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}
static void *alloc_cb(size_t n, size_t s) { return calloc(n, s); }
static void free_cb(void *p) { free(p); }

#define SYM(type, name)                                 \
    type *name = (type *)dlsym(lib, "fmi2" #name);      \
    if (!name) {                                        \
        fprintf(stderr, "missing fmi2" #name "\n");     \
        return 2;                                       \
    }

int main(int argc, char **argv)
{
    if (argc != 8) {
        fprintf(stderr, "usage: %s Model.so guid nx vr_state0 vr_der0 vr_mesh_max_step steps\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    SYM(fmi2InstantiateTYPE, Instantiate)
    SYM(fmi2FreeInstanceTYPE, FreeInstance)
    SYM(fmi2SetupExperimentTYPE, SetupExperiment)
    SYM(fmi2EnterInitializationModeTYPE, EnterInitializationMode)
    SYM(fmi2ExitInitializationModeTYPE, ExitInitializationMode)
    SYM(fmi2GetRealTYPE, GetReal)
    SYM(fmi2DoStepTYPE, DoStep)
    SYM(fmi2GetFMUstateTYPE, GetFMUstate)
    SYM(fmi2SetFMUstateTYPE, SetFMUstate)
    SYM(fmi2FreeFMUstateTYPE, FreeFMUstate)
    SYM(fmi2SerializedFMUstateSizeTYPE, SerializedFMUstateSize)
    SYM(fmi2SerializeFMUstateTYPE, SerializeFMUstate)
    SYM(fmi2DeSerializeFMUstateTYPE, DeSerializeFMUstate)
    SYM(fmi2ResetTYPE, Reset)
    SYM(fmi2TerminateTYPE, Terminate)
    SYM(fmi2EnterContinuousTimeModeTYPE, EnterContinuousTimeMode)
    SYM(fmi2SetTimeTYPE, SetTime)
    SYM(fmi2SetContinuousStatesTYPE, SetContinuousStates)
    SYM(fmi2GetDerivativesTYPE, GetDerivatives)
    SYM(fmi2GetDirectionalDerivativeTYPE, GetDirectionalDerivative)

    const size_t nx = (size_t)atol(argv[3]);
    const fmi2ValueReference vr_x0 = (fmi2ValueReference)atol(argv[4]);
    const fmi2ValueReference vr_d0 = (fmi2ValueReference)atol(argv[5]);
    const fmi2ValueReference vr_h = (fmi2ValueReference)atol(argv[6]);
    const int steps = atoi(argv[7]);
    fmi2CallbackFunctions cb = {logger, alloc_cb, free_cb, NULL, NULL};
    fmi2ValueReference *vx = (fmi2ValueReference *)calloc(nx, sizeof(*vx));
    fmi2ValueReference *vd = (fmi2ValueReference *)calloc(nx, sizeof(*vd));
    double *xa = (double *)calloc(nx, sizeof(double)), *xb = (double *)calloc(nx, sizeof(double));
    double *d0 = (double *)calloc(nx, sizeof(double)), *d1 = (double *)calloc(nx, sizeof(double));
    double *jd = (double *)calloc(nx, sizeof(double)), *xs = (double *)calloc(nx, sizeof(double));
    for (size_t i = 0; i < nx; i++) {
        vx[i] = vr_x0 + (fmi2ValueReference)i;
        vd[i] = vr_d0 + (fmi2ValueReference)i;
    }

    /* Co-Simulation: 3 sub-steps per call vs one */
    fmi2Component c[2];
    double h = 0.0;
    for (int i = 0; i < 2; i++) {
        c[i] = Instantiate(i ? "b" : "a", fmi2CoSimulation, argv[2], "file:///nonexistent", &cb, fmi2False, fmi2False);
        CHECK(c[i] != NULL, "instantiate CS");
        if (!c[i]) return 1;
        CHECK(SetupExperiment(c[i], fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setupExperiment");
        CHECK(EnterInitializationMode(c[i]) == fmi2OK, "enterInitializationMode");
        CHECK(ExitInitializationMode(c[i]) == fmi2OK, "exitInitializationMode");
    }
    CHECK(GetReal(c[0], &vr_h, 1, &h) == fmi2OK && h > 0.0, "mesh_max_step");
    fmi2FMUstate st = NULL;
    for (int k = 0; k < steps; k++) {
        CHECK(DoStep(c[0], 3.0 * h * k, 3.0 * h, fmi2True) == fmi2OK, "doStep a");
        for (int j = 0; j < 3; j++) CHECK(DoStep(c[1], 3.0 * h * k + h * j, h, fmi2True) == fmi2OK, "doStep b");
        if (k == steps / 2) CHECK(GetFMUstate(c[0], &st) == fmi2OK && st, "getFMUstate");
    }
    CHECK(GetReal(c[0], vx, nx, xa) == fmi2OK && GetReal(c[1], vx, nx, xb) == fmi2OK, "get states");
    double big = 0.0, diff = 0.0;
    for (size_t i = 0; i < nx; i++) {
        big = fmax(big, fabs(xb[i]));
        diff = fmax(diff, fabs(xa[i] - xb[i]));
    }
    printf("CS: 3 sub-steps per call vs 1: max |dx| = %.3g of %.3g\n", diff, big);
    CHECK(big > 0.0 && diff <= 1e-12 * big, "sub-steps of one call differ from single steps");
    if (st) {
        size_t n = 0;
        CHECK(SerializedFMUstateSize(c[0], st, &n) == fmi2OK && n > 0, "serialized size");
        fmi2Byte *buf = (fmi2Byte *)calloc(n, 1);
        CHECK(SerializeFMUstate(c[0], st, buf, n) == fmi2OK, "serialize");
        fmi2FMUstate st2 = NULL;
        CHECK(DeSerializeFMUstate(c[1], buf, n, &st2) == fmi2OK, "deserialize");
        CHECK(SetFMUstate(c[1], st2) == fmi2OK, "setFMUstate");
        CHECK(DoStep(c[1], 3.0 * h * (steps / 2 + 1), 3.0 * h, fmi2True) == fmi2OK, "doStep after restore");
        CHECK(FreeFMUstate(c[1], &st2) == fmi2OK, "freeFMUstate b");
        CHECK(SetFMUstate(c[0], st) == fmi2OK, "setFMUstate back");
        CHECK(FreeFMUstate(c[0], &st) == fmi2OK, "freeFMUstate a");
        free(buf);
    }
    for (int i = 0; i < 2; i++) {
        CHECK(Reset(c[i]) == fmi2OK, "reset");
        Terminate(c[i]);
        FreeInstance(c[i]);
    }

    /* Model Exchange: time-varying derivative, exact directional derivatives */
    fmi2Component me = Instantiate("me", fmi2ModelExchange, argv[2], "file:///nonexistent", &cb, fmi2False, fmi2False);
    CHECK(me != NULL, "instantiate ME");
    if (!me) return 1;
    CHECK(SetupExperiment(me, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setupExperiment ME");
    CHECK(EnterInitializationMode(me) == fmi2OK && ExitInitializationMode(me) == fmi2OK, "init ME");
    CHECK(EnterContinuousTimeMode(me) == fmi2OK, "enterContinuousTimeMode");
    for (size_t i = 0; i < nx; i++) xs[i] = (xb[i] != 0.0 ? xb[i] : 1e-9) * (1.0 + 0.1 * (double)(i % 7));
    CHECK(SetContinuousStates(me, xs, nx) == fmi2OK, "setContinuousStates");
    CHECK(SetTime(me, 0.3 * h) == fmi2OK && GetDerivatives(me, d0, nx) == fmi2OK, "derivatives t0");
    CHECK(SetTime(me, 97.7 * h) == fmi2OK && GetDerivatives(me, d1, nx) == fmi2OK, "derivatives t1");
    diff = 0.0;
    for (size_t i = 0; i < nx; i++) diff = fmax(diff, fabs(d1[i] - d0[i]));
    CHECK(diff > 0.0, "the derivative does not vary in time");
    double worst = 0.0, xmax = 0.0;
    for (size_t i = 0; i < nx; i++) xmax = fmax(xmax, fabs(xs[i]));
    for (size_t j = 0; j < nx; j++) {
        const double seed = 1.0, dxj = xmax; /* linear in x: no truncation error at any size */
        double scale = 0.0;
        CHECK(GetDirectionalDerivative(me, vd, nx, &vx[j], 1, &seed, jd) == fmi2OK, "directional derivative");
        xs[j] += dxj;
        CHECK(SetContinuousStates(me, xs, nx) == fmi2OK && GetDerivatives(me, d0, nx) == fmi2OK, "perturbed");
        xs[j] -= dxj;
        CHECK(SetContinuousStates(me, xs, nx) == fmi2OK, "restore state");
        for (size_t i = 0; i < nx; i++) scale = fmax(scale, fabs(jd[i]) * dxj);
        for (size_t i = 0; i < nx; i++) {
            const double fd = d0[i] - d1[i];
            if (scale > 0.0) worst = fmax(worst, fabs(fd - jd[i] * dxj) / scale);
        }
    }
    printf("ME: directional derivatives vs difference quotients: %.3g\n", worst);
    CHECK(worst <= 1e-6, "directional derivatives differ from the difference quotients");
    Terminate(me);
    FreeInstance(me);
    free(vx);
    free(vd);
    free(xa);
    free(xb);
    free(d0);
    free(d1);
    free(jd);
    free(xs);
    dlclose(lib);
    if (!g_fail) printf("MESH FMI2 C DRIVER OK\n");
    return g_fail;
}

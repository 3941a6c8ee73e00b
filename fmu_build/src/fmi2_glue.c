/*
 * fmi2_glue.c - model-independent FMI 2.0 glue (Model Exchange AND Co-Simulation in
 * one binary) for a continuous LTI model
 *
 *     dx/dt = A x + B u,      y = C x + D u.
 *
 * Everything model specific (n, m, p, A, B, C, D, x0, names, value-reference table,
 * GUID) comes from the generated header "model_data.h", written by
 * bevelrotor.export.fmu from the same LinearModel object as modelDescription.xml.
 * Nothing in this file is edited per model.
 *
 * Co-Simulation fmi2DoStep is exact for the linear system: with the input held
 * (zero-order hold) or ramped (first-order hold, after fmi2SetRealInputDerivatives
 * with order 1) over [t, t+h],
 *
 *     x(t+h) = Phi x + Gamma0 u + Gamma1 du,
 *     [Phi Gamma0 Gamma1] = first n rows of expm(h [[A, B, 0], [0, 0, I], [0, 0, 0]]).
 *
 * The exponential (br_linalg.c) is cached per step size; a step size within a
 * relative 1e-9 of the cached one reuses it (so the round-off jitter of
 * t_next - t does not trigger a recomputation).
 *
 * Misuse (wrong state, wrong interface type, unknown value reference, NaN/Inf,
 * non-positive step, inconsistent communication point, bad GUID, NULL callbacks)
 * returns fmi2Error (NULL from fmi2Instantiate) with a message through the logger
 * when one is available.  A rejected call has no effect on the instance.
 *
 * Hand-written C99, no libm calls, no global mutable state (any number of instances).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "br_linalg.h"
#include "model_data.h"

/* ------------------------------------------------------------------------- */
/* compile-time consistency of the generated header                          */

#define BR_ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))
typedef char br_check_A[(BR_ARRAY_LEN(MODEL_A) >= (size_t)MODEL_NX * MODEL_NX) ? 1 : -1];
typedef char br_check_B[(BR_ARRAY_LEN(MODEL_B) >= (size_t)MODEL_NX * MODEL_NU) ? 1 : -1];
typedef char br_check_C[(BR_ARRAY_LEN(MODEL_C) >= (size_t)MODEL_NY * MODEL_NX) ? 1 : -1];
typedef char br_check_D[(BR_ARRAY_LEN(MODEL_D) >= (size_t)MODEL_NY * MODEL_NU) ? 1 : -1];
typedef char br_check_X0[(BR_ARRAY_LEN(MODEL_X0) >= (size_t)MODEL_NX) ? 1 : -1];
typedef char br_check_VR[(BR_ARRAY_LEN(MODEL_VR_KIND) >= (size_t)MODEL_NVR &&
                          BR_ARRAY_LEN(MODEL_VR_INDEX) >= (size_t)MODEL_NVR &&
                          BR_ARRAY_LEN(MODEL_VR_NAME) >= (size_t)MODEL_NVR)
                             ? 1
                             : -1];

/* dimensions as objects, not macros: loops like "i < NX" then stay warning-free
 * (-Wtype-limits) when a dimension is 0 (no inputs, no states) */
static const size_t br_nx = (size_t)MODEL_NX;
static const size_t br_nu = (size_t)MODEL_NU;
static const size_t br_ny = (size_t)MODEL_NY;
#define NX br_nx
#define NU br_nu
#define NY br_ny
#define NAUG (NX + 2 * NU) /* size of the augmented matrix [[A B 0][0 0 I][0 0 0]] */

/* relative tolerance for reusing the cached transition matrices */
#define BR_H_REL_TOL 1e-9
/* relative tolerance for currentCommunicationPoint vs the internal time */
#define BR_T_REL_TOL 1e-9

/* ------------------------------------------------------------------------- */
/* instance                                                                  */

enum {
    M_INSTANTIATED = 1u << 0,
    M_INIT = 1u << 1,
    M_EVENT = 1u << 2,      /* ME event mode */
    M_CONT = 1u << 3,       /* ME continuous-time mode */
    M_STEP = 1u << 4,       /* CS step complete */
    M_TERMINATED = 1u << 5
};
#define M_ANY (M_INSTANTIATED | M_INIT | M_EVENT | M_CONT | M_STEP | M_TERMINATED)
#define M_AFTER_INIT (M_EVENT | M_CONT | M_STEP)

enum { LOG_ERROR = 1u << 0, LOG_WARNING = 1u << 1, LOG_CALLS = 1u << 2 };
static const char *const br_log_category_names[3] = {"logStatusError", "logStatusWarning",
                                                     "logCalls"};

#define BR_INSTANCE_MAGIC 0x42524D31u /* "BRM1" */
#define BR_STATE_MAGIC 0x42525331u    /* "BRS1" */

typedef struct {
    unsigned magic;
    fmi2Type type;
    char *instanceName;
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2ComponentEnvironment env;
    fmi2Boolean loggingOn;
    unsigned logMask;
    unsigned mode;
    double time;
    double startTime;
    double *x;  /* NX states */
    double *u;  /* NU inputs (values at the current time) */
    double *du; /* NU input derivatives (CS first-order hold), 0 unless set */
    int haveDu;
    /* CS transition cache: E = expm(hCached * Maug), first NX rows = [Phi G0 G1] */
    int cacheValid;
    double hCached;
    unsigned long nExpm; /* number of exponentials computed (diagnostics) */
    double *Maug;
    double *E;
    double *work;
    double *z;  /* [x; u; du] */
    double *xn; /* new state */
} Instance;

typedef struct {
    unsigned magic;
    unsigned mode;
    fmi2Type type;
    int haveDu;
    double time;
    double startTime;
    double *v; /* x (NX), u (NU), du (NU) */
} FmuState;

static const char *mode_name(unsigned mode)
{
    switch (mode) {
    case M_INSTANTIATED: return "instantiated";
    case M_INIT: return "initializationMode";
    case M_EVENT: return "eventMode";
    case M_CONT: return "continuousTimeMode";
    case M_STEP: return "stepComplete";
    case M_TERMINATED: return "terminated";
    default: return "unknown";
    }
}

/* ------------------------------------------------------------------------- */
/* logging                                                                   */

#if defined(__GNUC__)
#define BR_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define BR_PRINTF(a, b)
#endif

static void vlog_raw(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name,
                     fmi2Status status, const char *category, const char *fmt, va_list ap)
{
    char buf[1024];
    char esc[2 * sizeof(buf)];
    size_t i, k = 0;
    if (!logger) return;
    vsnprintf(buf, sizeof(buf), fmt, ap);
    buf[sizeof(buf) - 1] = '\0';
    /* the message is passed as the logger's format string: escape '%' */
    for (i = 0; buf[i] != '\0' && k + 2 < sizeof(esc); ++i) {
        if (buf[i] == '%') esc[k++] = '%';
        esc[k++] = buf[i];
    }
    esc[k] = '\0';
    logger(env, name ? name : "?", status, category, esc);
}

static void log_raw(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name,
                    fmi2Status status, const char *category, const char *fmt, ...) BR_PRINTF(6, 7);
static void log_raw(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name,
                    fmi2Status status, const char *category, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog_raw(logger, env, name, status, category, fmt, ap);
    va_end(ap);
}

/* errors and warnings are always reported; call tracing only with debug logging on */
static void logmsg(const Instance *c, fmi2Status status, const char *fmt, ...) BR_PRINTF(3, 4);
static void logmsg(const Instance *c, fmi2Status status, const char *fmt, ...)
{
    va_list ap;
    const char *category;
    if (status >= fmi2Discard) {
        category = br_log_category_names[0];
    } else if (status == fmi2Warning) {
        category = br_log_category_names[1];
    } else {
        if (!c->loggingOn || !(c->logMask & LOG_CALLS)) return;
        category = br_log_category_names[2];
    }
    va_start(ap, fmt);
    vlog_raw(c->logger, c->env, c->instanceName, status, category, fmt, ap);
    va_end(ap);
}

/* ------------------------------------------------------------------------- */
/* helpers                                                                   */

static int is_finite(double v) { return (v - v) == 0.0; }

static void *br_alloc(const Instance *c, size_t n, size_t size)
{
    return c->allocateMemory(n > 0 ? n : 1, size);
}

static void br_free(const Instance *c, void *p)
{
    if (p) c->freeMemory(p);
}

/* validate the component pointer; cannot log without an instance */
static Instance *as_instance(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (c == NULL || c->magic != BR_INSTANCE_MAGIC) return NULL;
    return c;
}

static int check_mode(const Instance *c, const char *fn, unsigned allowed)
{
    if (!(c->mode & allowed)) {
        logmsg(c, fmi2Error, "%s: not allowed in state %s", fn, mode_name(c->mode));
        return 0;
    }
    return 1;
}

static int check_type(const Instance *c, const char *fn, fmi2Type type)
{
    if (c->type != type) {
        logmsg(c, fmi2Error, "%s: only available for %s, this instance is %s", fn,
               type == fmi2CoSimulation ? "Co-Simulation" : "Model Exchange",
               c->type == fmi2CoSimulation ? "Co-Simulation" : "Model Exchange");
        return 0;
    }
    return 1;
}

static int check_array(const Instance *c, const char *fn, const void *p, size_t n, const char *what)
{
    if (n > 0 && p == NULL) {
        logmsg(c, fmi2Error, "%s: argument %s is NULL", fn, what);
        return 0;
    }
    return 1;
}

static int check_vr(const Instance *c, const char *fn, fmi2ValueReference vr)
{
    if ((size_t)vr >= (size_t)MODEL_NVR || MODEL_VR_KIND[vr] == BR_VR_NONE) {
        logmsg(c, fmi2Error, "%s: unknown value reference %u", fn, (unsigned)vr);
        return 0;
    }
    return 1;
}

static double output_value(const Instance *c, size_t i)
{
    size_t j;
    double s = 0.0;
    for (j = 0; j < NX; ++j) s += MODEL_C[i * NX + j] * c->x[j];
    for (j = 0; j < NU; ++j) s += MODEL_D[i * NU + j] * c->u[j];
    return s;
}

static double derivative_value(const Instance *c, size_t i)
{
    size_t j;
    double s = 0.0;
    for (j = 0; j < NX; ++j) s += MODEL_A[i * NX + j] * c->x[j];
    for (j = 0; j < NU; ++j) s += MODEL_B[i * NU + j] * c->u[j];
    return s;
}

static void reset_values(Instance *c)
{
    size_t i;
    for (i = 0; i < NX; ++i) c->x[i] = MODEL_X0[i];
    for (i = 0; i < NU; ++i) {
        c->u[i] = 0.0;
        c->du[i] = 0.0;
    }
    c->haveDu = 0;
    c->time = 0.0;
    c->startTime = 0.0;
}

static void update_have_du(Instance *c)
{
    size_t i;
    c->haveDu = 0;
    for (i = 0; i < NU; ++i) {
        if (c->du[i] != 0.0) c->haveDu = 1;
    }
}

static void free_instance(Instance *c)
{
    if (!c) return;
    c->magic = 0;
    br_free(c, c->x);
    br_free(c, c->u);
    br_free(c, c->du);
    br_free(c, c->Maug);
    br_free(c, c->E);
    br_free(c, c->work);
    br_free(c, c->z);
    br_free(c, c->xn);
    br_free(c, c->instanceName);
    c->freeMemory(c);
}

/* allocate the Co-Simulation buffers and the augmented matrix */
static int setup_cs(Instance *c)
{
    size_t i, j;
    const size_t N = NAUG;
    c->Maug = (double *)br_alloc(c, N * N, sizeof(double));
    c->E = (double *)br_alloc(c, N * N, sizeof(double));
    c->work = (double *)br_alloc(c, br_expm_work_size(N), sizeof(double));
    c->z = (double *)br_alloc(c, N, sizeof(double));
    c->xn = (double *)br_alloc(c, NX, sizeof(double));
    if (!c->Maug || !c->E || !c->work || !c->z || !c->xn) return 0;
    for (i = 0; i < N * N; ++i) c->Maug[i] = 0.0;
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) c->Maug[i * N + j] = MODEL_A[i * NX + j];
        for (j = 0; j < NU; ++j) c->Maug[i * N + NX + j] = MODEL_B[i * NU + j];
    }
    for (i = 0; i < NU; ++i) c->Maug[(NX + i) * N + NX + NU + i] = 1.0;
    c->cacheValid = 0;
    return 1;
}

/* ------------------------------------------------------------------------- */
/* common functions                                                          */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    Instance *c = as_instance(comp);
    size_t i, k;
    unsigned mask = 0;
    if (!c) return fmi2Error;
    if (!check_array(c, "fmi2SetDebugLogging", categories, nCategories, "categories"))
        return fmi2Error;
    for (i = 0; i < nCategories; ++i) {
        int found = 0;
        if (categories[i] == NULL) {
            logmsg(c, fmi2Error, "fmi2SetDebugLogging: category %u is NULL", (unsigned)i);
            return fmi2Error;
        }
        for (k = 0; k < BR_ARRAY_LEN(br_log_category_names); ++k) {
            if (strcmp(categories[i], br_log_category_names[k]) == 0) {
                mask |= 1u << k;
                found = 1;
            }
        }
        if (!found) {
            logmsg(c, fmi2Error, "fmi2SetDebugLogging: unknown log category '%s'", categories[i]);
            return fmi2Error;
        }
    }
    c->loggingOn = loggingOn ? fmi2True : fmi2False;
    c->logMask = nCategories == 0 ? (LOG_ERROR | LOG_WARNING | LOG_CALLS) : mask;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    Instance *c;
    const char *nm = instanceName ? instanceName : "?";
    size_t len;
    (void)fmuResourceLocation;
    (void)visible;

    if (functions == NULL || functions->logger == NULL) return NULL; /* cannot even log */
    if (functions->allocateMemory == NULL || functions->freeMemory == NULL) {
        log_raw(functions->logger, functions->componentEnvironment, nm, fmi2Error,
                "logStatusError", "fmi2Instantiate: allocateMemory/freeMemory callback is NULL");
        return NULL;
    }
    if (instanceName == NULL || instanceName[0] == '\0') {
        log_raw(functions->logger, functions->componentEnvironment, nm, fmi2Error,
                "logStatusError", "fmi2Instantiate: missing instance name");
        return NULL;
    }
    if (fmuType != fmi2ModelExchange && fmuType != fmi2CoSimulation) {
        log_raw(functions->logger, functions->componentEnvironment, nm, fmi2Error,
                "logStatusError", "fmi2Instantiate: unsupported fmuType %d", (int)fmuType);
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, MODEL_GUID) != 0) {
        log_raw(functions->logger, functions->componentEnvironment, nm, fmi2Error,
                "logStatusError", "fmi2Instantiate: wrong GUID '%s', expected '%s'",
                fmuGUID ? fmuGUID : "(null)", MODEL_GUID);
        return NULL;
    }

    c = (Instance *)functions->allocateMemory(1, sizeof(Instance));
    if (!c) {
        log_raw(functions->logger, functions->componentEnvironment, nm, fmi2Error,
                "logStatusError", "fmi2Instantiate: out of memory");
        return NULL;
    }
    memset(c, 0, sizeof(*c));
    c->magic = BR_INSTANCE_MAGIC;
    c->type = fmuType;
    c->logger = functions->logger;
    c->allocateMemory = functions->allocateMemory;
    c->freeMemory = functions->freeMemory;
    c->env = functions->componentEnvironment;
    c->loggingOn = loggingOn ? fmi2True : fmi2False;
    c->logMask = LOG_ERROR | LOG_WARNING | LOG_CALLS;
    c->mode = M_INSTANTIATED;

    len = strlen(instanceName);
    c->instanceName = (char *)br_alloc(c, len + 1, 1);
    c->x = (double *)br_alloc(c, NX, sizeof(double));
    c->u = (double *)br_alloc(c, NU, sizeof(double));
    c->du = (double *)br_alloc(c, NU, sizeof(double));
    if (!c->instanceName || !c->x || !c->u || !c->du ||
        (fmuType == fmi2CoSimulation && !setup_cs(c))) {
        log_raw(functions->logger, functions->componentEnvironment, nm, fmi2Error,
                "logStatusError", "fmi2Instantiate: out of memory");
        free_instance(c);
        return NULL;
    }
    memcpy(c->instanceName, instanceName, len + 1);
    reset_values(c);
    logmsg(c, fmi2OK, "fmi2Instantiate: %s instance of %s (n=%u, m=%u, p=%u)",
           fmuType == fmi2CoSimulation ? "Co-Simulation" : "Model Exchange", MODEL_IDENTIFIER_STRING,
           (unsigned)NX, (unsigned)NU, (unsigned)NY);
    return (fmi2Component)c;
}

void fmi2FreeInstance(fmi2Component comp)
{
    Instance *c = as_instance(comp);
    if (!c) return;
    logmsg(c, fmi2OK, "fmi2FreeInstance (%lu matrix exponentials computed)", c->nExpm);
    free_instance(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    Instance *c = as_instance(comp);
    (void)toleranceDefined;
    (void)tolerance;
    if (!c) return fmi2Error;
    if (!check_mode(c, "fmi2SetupExperiment", M_INSTANTIATED)) return fmi2Error;
    if (!is_finite(startTime)) {
        logmsg(c, fmi2Error, "fmi2SetupExperiment: startTime is not finite");
        return fmi2Error;
    }
    if (stopTimeDefined && !(stopTime >= startTime)) {
        logmsg(c, fmi2Error, "fmi2SetupExperiment: stopTime %.17g < startTime %.17g", stopTime,
               startTime);
        return fmi2Error;
    }
    c->startTime = startTime;
    c->time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    Instance *c = as_instance(comp);
    if (!c) return fmi2Error;
    if (!check_mode(c, "fmi2EnterInitializationMode", M_INSTANTIATED)) return fmi2Error;
    c->mode = M_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    Instance *c = as_instance(comp);
    if (!c) return fmi2Error;
    if (!check_mode(c, "fmi2ExitInitializationMode", M_INIT)) return fmi2Error;
    c->mode = c->type == fmi2CoSimulation ? M_STEP : M_EVENT;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
    Instance *c = as_instance(comp);
    if (!c) return fmi2Error;
    if (!check_mode(c, "fmi2Terminate", M_AFTER_INIT)) return fmi2Error;
    c->mode = M_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp)
{
    Instance *c = as_instance(comp);
    if (!c) return fmi2Error;
    reset_values(c);
    c->mode = M_INSTANTIATED;
    return fmi2OK; /* the transition cache stays valid: the matrices do not change */
}

/* ------------------------------------------------------------------------- */
/* getting and setting values                                                */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    Instance *c = as_instance(comp);
    size_t i;
    if (!c) return fmi2Error;
    if (!check_mode(c, "fmi2GetReal", M_ANY & ~M_INSTANTIATED)) return fmi2Error;
    if (!check_array(c, "fmi2GetReal", vr, nvr, "vr") ||
        !check_array(c, "fmi2GetReal", value, nvr, "value"))
        return fmi2Error;
    for (i = 0; i < nvr; ++i) {
        if (!check_vr(c, "fmi2GetReal", vr[i])) return fmi2Error;
    }
    for (i = 0; i < nvr; ++i) {
        const size_t k = MODEL_VR_INDEX[vr[i]];
        switch (MODEL_VR_KIND[vr[i]]) {
        case BR_VR_INPUT: value[i] = c->u[k]; break;
        case BR_VR_OUTPUT: value[i] = output_value(c, k); break;
        case BR_VR_STATE: value[i] = c->x[k]; break;
        case BR_VR_DERIVATIVE: value[i] = derivative_value(c, k); break;
        default: value[i] = 0.0; break;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    Instance *c = as_instance(comp);
    size_t i;
    if (!c) return fmi2Error;
    if (!check_mode(c, "fmi2SetReal", M_INSTANTIATED | M_INIT | M_AFTER_INIT)) return fmi2Error;
    if (!check_array(c, "fmi2SetReal", vr, nvr, "vr") ||
        !check_array(c, "fmi2SetReal", value, nvr, "value"))
        return fmi2Error;
    /* validate everything first: a rejected call changes nothing */
    for (i = 0; i < nvr; ++i) {
        const unsigned char kind = (size_t)vr[i] < (size_t)MODEL_NVR ? MODEL_VR_KIND[vr[i]] : 0;
        if (!check_vr(c, "fmi2SetReal", vr[i])) return fmi2Error;
        if (kind == BR_VR_STATE) {
            if (!(c->mode & (M_INSTANTIATED | M_INIT))) {
                logmsg(c, fmi2Error,
                       "fmi2SetReal: state '%s' (vr %u) can only be set before "
                       "fmi2ExitInitializationMode (state is %s)",
                       MODEL_VR_NAME[vr[i]], (unsigned)vr[i], mode_name(c->mode));
                return fmi2Error;
            }
        } else if (kind != BR_VR_INPUT) {
            logmsg(c, fmi2Error, "fmi2SetReal: variable '%s' (vr %u) is not settable",
                   MODEL_VR_NAME[vr[i]], (unsigned)vr[i]);
            return fmi2Error;
        }
        if (!is_finite(value[i])) {
            logmsg(c, fmi2Error, "fmi2SetReal: value %g for '%s' (vr %u) is not finite", value[i],
                   MODEL_VR_NAME[vr[i]], (unsigned)vr[i]);
            return fmi2Error;
        }
    }
    for (i = 0; i < nvr; ++i) {
        const size_t k = MODEL_VR_INDEX[vr[i]];
        if (MODEL_VR_KIND[vr[i]] == BR_VR_INPUT)
            c->u[k] = value[i];
        else
            c->x[k] = value[i];
    }
    return fmi2OK;
}

/* no Integer/Boolean/String variables: any value reference is unknown */
static fmi2Status no_variables(fmi2Component comp, const char *fn, const fmi2ValueReference vr[],
                               size_t nvr, unsigned allowed)
{
    Instance *c = as_instance(comp);
    if (!c) return fmi2Error;
    if (!check_mode(c, fn, allowed)) return fmi2Error;
    if (!check_array(c, fn, vr, nvr, "vr")) return fmi2Error;
    if (nvr > 0) {
        logmsg(c, fmi2Error, "%s: unknown value reference %u (the model has no such variables)",
               fn, (unsigned)vr[0]);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    (void)value;
    return no_variables(c, "fmi2GetInteger", vr, nvr, M_ANY & ~M_INSTANTIATED);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    (void)value;
    return no_variables(c, "fmi2GetBoolean", vr, nvr, M_ANY & ~M_INSTANTIATED);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    (void)value;
    return no_variables(c, "fmi2GetString", vr, nvr, M_ANY & ~M_INSTANTIATED);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    (void)value;
    return no_variables(c, "fmi2SetInteger", vr, nvr, M_ANY & ~M_TERMINATED);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    (void)value;
    return no_variables(c, "fmi2SetBoolean", vr, nvr, M_ANY & ~M_TERMINATED);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    (void)value;
    return no_variables(c, "fmi2SetString", vr, nvr, M_ANY & ~M_TERMINATED);
}

/* ------------------------------------------------------------------------- */
/* FMU state                                                                 */

static FmuState *as_state(fmi2FMUstate s)
{
    FmuState *st = (FmuState *)s;
    if (st == NULL || st->magic != BR_STATE_MAGIC) return NULL;
    return st;
}

static void state_from_instance(FmuState *st, const Instance *c)
{
    size_t i;
    st->mode = c->mode;
    st->type = c->type;
    st->haveDu = c->haveDu;
    st->time = c->time;
    st->startTime = c->startTime;
    for (i = 0; i < NX; ++i) st->v[i] = c->x[i];
    for (i = 0; i < NU; ++i) {
        st->v[NX + i] = c->u[i];
        st->v[NX + NU + i] = c->du[i];
    }
}

static void instance_from_state(Instance *c, const FmuState *st)
{
    size_t i;
    c->mode = st->mode;
    c->haveDu = st->haveDu;
    c->time = st->time;
    c->startTime = st->startTime;
    for (i = 0; i < NX; ++i) c->x[i] = st->v[i];
    for (i = 0; i < NU; ++i) {
        c->u[i] = st->v[NX + i];
        c->du[i] = st->v[NX + NU + i];
    }
}

static FmuState *new_state(const Instance *c)
{
    FmuState *st = (FmuState *)br_alloc(c, 1, sizeof(FmuState));
    if (!st) return NULL;
    memset(st, 0, sizeof(*st));
    st->v = (double *)br_alloc(c, NX + 2 * NU, sizeof(double));
    if (!st->v) {
        br_free(c, st);
        return NULL;
    }
    st->magic = BR_STATE_MAGIC;
    return st;
}

static void delete_state(const Instance *c, FmuState *st)
{
    if (!st) return;
    st->magic = 0;
    br_free(c, st->v);
    br_free(c, st);
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    Instance *c = as_instance(comp);
    FmuState *st;
    if (!c) return fmi2Error;
    if (!check_array(c, "fmi2GetFMUstate", FMUstate, 1, "FMUstate")) return fmi2Error;
    if (*FMUstate != NULL) {
        st = as_state(*FMUstate); /* reuse a state previously returned */
        if (!st) {
            logmsg(c, fmi2Error, "fmi2GetFMUstate: *FMUstate is not a state of this FMU");
            return fmi2Error;
        }
    } else {
        st = new_state(c);
        if (!st) {
            logmsg(c, fmi2Error, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
    }
    state_from_instance(st, c);
    *FMUstate = (fmi2FMUstate)st;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate FMUstate)
{
    Instance *c = as_instance(comp);
    const FmuState *st;
    if (!c) return fmi2Error;
    st = as_state(FMUstate);
    if (!st) {
        logmsg(c, fmi2Error, "fmi2SetFMUstate: not a valid FMU state");
        return fmi2Error;
    }
    if (st->type != c->type) {
        logmsg(c, fmi2Error, "fmi2SetFMUstate: state belongs to a %s instance",
               st->type == fmi2CoSimulation ? "Co-Simulation" : "Model Exchange");
        return fmi2Error;
    }
    instance_from_state(c, st);
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    Instance *c = as_instance(comp);
    FmuState *st;
    if (!c) return fmi2Error;
    if (FMUstate == NULL || *FMUstate == NULL) return fmi2OK;
    st = as_state(*FMUstate);
    if (!st) {
        logmsg(c, fmi2Error, "fmi2FreeFMUstate: not a valid FMU state");
        return fmi2Error;
    }
    delete_state(c, st);
    *FMUstate = NULL;
    return fmi2OK;
}

/* serialized layout: magic[8] | guid[48] | 6 x uint32 (nx, nu, mode, type, haveDu, 0) |
 * double time, startTime | doubles x, u, du */
#define BR_SER_MAGIC "BRFMU2S"
#define BR_SER_GUID_LEN 48
#define BR_SER_HEADER (8 + BR_SER_GUID_LEN + 6 * 4)
#define BR_SER_SIZE (BR_SER_HEADER + (2 + NX + 2 * NU) * sizeof(double))
typedef char br_check_guid_len[(sizeof(MODEL_GUID) <= BR_SER_GUID_LEN) ? 1 : -1];

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate FMUstate, size_t *size)
{
    Instance *c = as_instance(comp);
    if (!c) return fmi2Error;
    if (!as_state(FMUstate)) {
        logmsg(c, fmi2Error, "fmi2SerializedFMUstateSize: not a valid FMU state");
        return fmi2Error;
    }
    if (!check_array(c, "fmi2SerializedFMUstateSize", size, 1, "size")) return fmi2Error;
    *size = BR_SER_SIZE;
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate FMUstate,
                                 fmi2Byte serializedState[], size_t size)
{
    Instance *c = as_instance(comp);
    const FmuState *st;
    unsigned char *p = (unsigned char *)serializedState;
    unsigned int hdr[6];
    double tt[2];
    if (!c) return fmi2Error;
    st = as_state(FMUstate);
    if (!st) {
        logmsg(c, fmi2Error, "fmi2SerializeFMUstate: not a valid FMU state");
        return fmi2Error;
    }
    if (!check_array(c, "fmi2SerializeFMUstate", serializedState, 1, "serializedState"))
        return fmi2Error;
    if (size < BR_SER_SIZE) {
        logmsg(c, fmi2Error, "fmi2SerializeFMUstate: buffer of %u bytes, need %u", (unsigned)size,
               (unsigned)BR_SER_SIZE);
        return fmi2Error;
    }
    memset(p, 0, BR_SER_HEADER);
    memcpy(p, BR_SER_MAGIC, 8);
    memcpy(p + 8, MODEL_GUID, sizeof(MODEL_GUID));
    hdr[0] = (unsigned int)NX;
    hdr[1] = (unsigned int)NU;
    hdr[2] = st->mode;
    hdr[3] = (unsigned int)st->type;
    hdr[4] = (unsigned int)st->haveDu;
    hdr[5] = 0;
    memcpy(p + 8 + BR_SER_GUID_LEN, hdr, sizeof(hdr));
    tt[0] = st->time;
    tt[1] = st->startTime;
    memcpy(p + BR_SER_HEADER, tt, sizeof(tt));
    memcpy(p + BR_SER_HEADER + sizeof(tt), st->v, (NX + 2 * NU) * sizeof(double));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate)
{
    Instance *c = as_instance(comp);
    const unsigned char *p = (const unsigned char *)serializedState;
    unsigned int hdr[6];
    double tt[2];
    FmuState *st;
    if (!c) return fmi2Error;
    if (!check_array(c, "fmi2DeSerializeFMUstate", serializedState, 1, "serializedState") ||
        !check_array(c, "fmi2DeSerializeFMUstate", FMUstate, 1, "FMUstate"))
        return fmi2Error;
    if (size != BR_SER_SIZE || memcmp(p, BR_SER_MAGIC, 8) != 0 ||
        memcmp(p + 8, MODEL_GUID, sizeof(MODEL_GUID)) != 0) {
        logmsg(c, fmi2Error,
               "fmi2DeSerializeFMUstate: not a serialized state of this model (%u bytes)",
               (unsigned)size);
        return fmi2Error;
    }
    memcpy(hdr, p + 8 + BR_SER_GUID_LEN, sizeof(hdr));
    if (hdr[0] != (unsigned int)NX || hdr[1] != (unsigned int)NU ||
        (hdr[2] & M_ANY) == 0 || (hdr[2] & (hdr[2] - 1)) != 0 ||
        (hdr[3] != (unsigned int)fmi2ModelExchange && hdr[3] != (unsigned int)fmi2CoSimulation)) {
        logmsg(c, fmi2Error, "fmi2DeSerializeFMUstate: corrupt header");
        return fmi2Error;
    }
    if (*FMUstate != NULL) {
        st = as_state(*FMUstate);
        if (!st) {
            logmsg(c, fmi2Error, "fmi2DeSerializeFMUstate: *FMUstate is not a state of this FMU");
            return fmi2Error;
        }
    } else {
        st = new_state(c);
        if (!st) {
            logmsg(c, fmi2Error, "fmi2DeSerializeFMUstate: out of memory");
            return fmi2Error;
        }
    }
    st->mode = hdr[2];
    st->type = (fmi2Type)hdr[3];
    st->haveDu = hdr[4] ? 1 : 0;
    memcpy(tt, p + BR_SER_HEADER, sizeof(tt));
    st->time = tt[0];
    st->startTime = tt[1];
    memcpy(st->v, p + BR_SER_HEADER + sizeof(tt), (NX + 2 * NU) * sizeof(double));
    *FMUstate = (fmi2FMUstate)st;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    Instance *c = as_instance(comp);
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    if (!c) return fmi2Error;
    logmsg(c, fmi2Error,
           "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative=false)");
    return fmi2Error;
}

/* ------------------------------------------------------------------------- */
/* Model Exchange                                                            */

#define ME_PROLOGUE(fn, allowed)                                                                   \
    Instance *c = as_instance(comp);                                                               \
    if (!c) return fmi2Error;                                                                      \
    if (!check_type(c, fn, fmi2ModelExchange) || !check_mode(c, fn, allowed)) return fmi2Error

fmi2Status fmi2EnterEventMode(fmi2Component comp)
{
    ME_PROLOGUE("fmi2EnterEventMode", M_EVENT | M_CONT);
    c->mode = M_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *eventInfo)
{
    ME_PROLOGUE("fmi2NewDiscreteStates", M_EVENT);
    if (!check_array(c, "fmi2NewDiscreteStates", eventInfo, 1, "eventInfo")) return fmi2Error;
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    eventInfo->valuesOfContinuousStatesChanged = fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp)
{
    ME_PROLOGUE("fmi2EnterContinuousTimeMode", M_EVENT);
    c->mode = M_CONT;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation)
{
    ME_PROLOGUE("fmi2CompletedIntegratorStep", M_CONT);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!check_array(c, "fmi2CompletedIntegratorStep", enterEventMode, 1, "enterEventMode") ||
        !check_array(c, "fmi2CompletedIntegratorStep", terminateSimulation, 1,
                     "terminateSimulation"))
        return fmi2Error;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time)
{
    ME_PROLOGUE("fmi2SetTime", M_EVENT | M_CONT);
    if (!is_finite(time)) {
        logmsg(c, fmi2Error, "fmi2SetTime: time is not finite");
        return fmi2Error;
    }
    c->time = time;
    return fmi2OK;
}

static int check_nx(const Instance *c, const char *fn, size_t n, const char *what)
{
    if (n != NX) {
        logmsg(c, fmi2Error, "%s: %s = %u, the model has %u", fn, what, (unsigned)n, (unsigned)NX);
        return 0;
    }
    return 1;
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx)
{
    size_t i;
    ME_PROLOGUE("fmi2SetContinuousStates", M_EVENT | M_CONT);
    if (!check_nx(c, "fmi2SetContinuousStates", nx, "nx") ||
        !check_array(c, "fmi2SetContinuousStates", x, nx, "x"))
        return fmi2Error;
    for (i = 0; i < nx; ++i) {
        if (!is_finite(x[i])) {
            logmsg(c, fmi2Error, "fmi2SetContinuousStates: x[%u] = %g is not finite", (unsigned)i,
                   x[i]);
            return fmi2Error;
        }
    }
    for (i = 0; i < nx; ++i) c->x[i] = x[i];
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real derivatives[], size_t nx)
{
    size_t i;
    ME_PROLOGUE("fmi2GetDerivatives", M_INIT | M_EVENT | M_CONT | M_TERMINATED);
    if (!check_nx(c, "fmi2GetDerivatives", nx, "nx") ||
        !check_array(c, "fmi2GetDerivatives", derivatives, nx, "derivatives"))
        return fmi2Error;
    for (i = 0; i < NX; ++i) derivatives[i] = derivative_value(c, i);
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real eventIndicators[], size_t ni)
{
    ME_PROLOGUE("fmi2GetEventIndicators", M_INIT | M_EVENT | M_CONT | M_TERMINATED);
    (void)eventIndicators;
    if (ni != 0) {
        logmsg(c, fmi2Error, "fmi2GetEventIndicators: ni = %u, the model has 0 event indicators",
               (unsigned)ni);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx)
{
    size_t i;
    ME_PROLOGUE("fmi2GetContinuousStates", M_INIT | M_EVENT | M_CONT | M_TERMINATED);
    if (!check_nx(c, "fmi2GetContinuousStates", nx, "nx") ||
        !check_array(c, "fmi2GetContinuousStates", x, nx, "x"))
        return fmi2Error;
    for (i = 0; i < NX; ++i) x[i] = c->x[i];
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx)
{
    size_t i;
    ME_PROLOGUE("fmi2GetNominalsOfContinuousStates", M_ANY);
    if (!check_nx(c, "fmi2GetNominalsOfContinuousStates", nx, "nx") ||
        !check_array(c, "fmi2GetNominalsOfContinuousStates", x_nominal, nx, "x_nominal"))
        return fmi2Error;
    for (i = 0; i < NX; ++i) x_nominal[i] = 1.0;
    return fmi2OK;
}

/* ------------------------------------------------------------------------- */
/* Co-Simulation                                                             */

#define CS_PROLOGUE(fn, allowed)                                                                   \
    Instance *c = as_instance(comp);                                                               \
    if (!c) return fmi2Error;                                                                      \
    if (!check_type(c, fn, fmi2CoSimulation) || !check_mode(c, fn, allowed)) return fmi2Error

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    size_t i;
    CS_PROLOGUE("fmi2SetRealInputDerivatives", M_INSTANTIATED | M_INIT | M_STEP);
    if (!check_array(c, "fmi2SetRealInputDerivatives", vr, nvr, "vr") ||
        !check_array(c, "fmi2SetRealInputDerivatives", order, nvr, "order") ||
        !check_array(c, "fmi2SetRealInputDerivatives", value, nvr, "value"))
        return fmi2Error;
    for (i = 0; i < nvr; ++i) {
        if (!check_vr(c, "fmi2SetRealInputDerivatives", vr[i])) return fmi2Error;
        if (MODEL_VR_KIND[vr[i]] != BR_VR_INPUT) {
            logmsg(c, fmi2Error, "fmi2SetRealInputDerivatives: '%s' (vr %u) is not an input",
                   MODEL_VR_NAME[vr[i]], (unsigned)vr[i]);
            return fmi2Error;
        }
        if (order[i] != 1) {
            logmsg(c, fmi2Error,
                   "fmi2SetRealInputDerivatives: order %d for '%s' not supported (only 1)",
                   (int)order[i], MODEL_VR_NAME[vr[i]]);
            return fmi2Error;
        }
        if (!is_finite(value[i])) {
            logmsg(c, fmi2Error, "fmi2SetRealInputDerivatives: value %g for '%s' is not finite",
                   value[i], MODEL_VR_NAME[vr[i]]);
            return fmi2Error;
        }
    }
    for (i = 0; i < nvr; ++i) c->du[MODEL_VR_INDEX[vr[i]]] = value[i];
    update_have_du(c);
    return fmi2OK;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    CS_PROLOGUE("fmi2GetRealOutputDerivatives", M_STEP | M_TERMINATED);
    (void)vr;
    (void)order;
    (void)value;
    if (nvr == 0) return fmi2OK;
    logmsg(c, fmi2Error, "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder=0)");
    return fmi2Error;
}

static int update_transition(Instance *c, double h)
{
    int rc, sq = 0;
    if (c->cacheValid) {
        const double d = h - c->hCached;
        if ((d < 0.0 ? -d : d) <= BR_H_REL_TOL * h) return 1;
    }
    c->cacheValid = 0;
    rc = br_expm(NAUG, c->Maug, h, c->E, c->work, &sq);
    if (rc != 0) {
        logmsg(c, fmi2Error, "fmi2DoStep: matrix exponential for h = %.17g failed (code %d)", h, rc);
        return 0;
    }
    c->cacheValid = 1;
    c->hCached = h;
    c->nExpm++;
    logmsg(c, fmi2OK, "fmi2DoStep: transition matrices for h = %.17g (%d squarings)", h, sq);
    return 1;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    const double h = communicationStepSize;
    const double tc = currentCommunicationPoint;
    double tol, dt;
    size_t i, cols;
    CS_PROLOGUE("fmi2DoStep", M_STEP);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!is_finite(h) || !(h > 0.0)) {
        logmsg(c, fmi2Error, "fmi2DoStep: communicationStepSize = %g must be positive and finite",
               h);
        return fmi2Error;
    }
    if (!is_finite(tc)) {
        logmsg(c, fmi2Error, "fmi2DoStep: currentCommunicationPoint is not finite");
        return fmi2Error;
    }
    tol = BR_T_REL_TOL * ((c->time < 0.0 ? -c->time : c->time) > h
                              ? (c->time < 0.0 ? -c->time : c->time)
                              : h);
    dt = tc - c->time;
    if ((dt < 0.0 ? -dt : dt) > tol) {
        logmsg(c, fmi2Error,
               "fmi2DoStep: currentCommunicationPoint = %.17g does not match the FMU time %.17g",
               tc, c->time);
        return fmi2Error;
    }
    if (!update_transition(c, h)) return fmi2Error;

    for (i = 0; i < NX; ++i) c->z[i] = c->x[i];
    for (i = 0; i < NU; ++i) {
        c->z[NX + i] = c->u[i];
        c->z[NX + NU + i] = c->du[i];
    }
    /* zero-order hold needs only [Phi Gamma0] */
    cols = c->haveDu ? NAUG : NX + NU;
    br_matvec(NX, cols, NAUG, c->E, c->z, c->xn);
    if (!br_all_finite(NX, c->xn)) {
        logmsg(c, fmi2Error, "fmi2DoStep: state became non-finite at t = %.17g", tc + h);
        return fmi2Error;
    }
    for (i = 0; i < NX; ++i) c->x[i] = c->xn[i];
    if (c->haveDu) {
        for (i = 0; i < NU; ++i) c->u[i] += c->du[i] * h; /* input at the end of the ramp */
    }
    c->time = tc + h;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    CS_PROLOGUE("fmi2CancelStep", M_STEP);
    logmsg(c, fmi2Error, "fmi2CancelStep: fmi2DoStep is synchronous, nothing to cancel");
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value)
{
    CS_PROLOGUE("fmi2GetStatus", M_STEP | M_TERMINATED);
    (void)value;
    logmsg(c, fmi2Discard, "fmi2GetStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value)
{
    CS_PROLOGUE("fmi2GetRealStatus", M_STEP | M_TERMINATED);
    if (s == fmi2LastSuccessfulTime && value != NULL) {
        *value = c->time;
        return fmi2OK;
    }
    logmsg(c, fmi2Discard, "fmi2GetRealStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value)
{
    CS_PROLOGUE("fmi2GetIntegerStatus", M_STEP | M_TERMINATED);
    (void)value;
    logmsg(c, fmi2Discard, "fmi2GetIntegerStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value)
{
    CS_PROLOGUE("fmi2GetBooleanStatus", M_STEP | M_TERMINATED);
    if (s == fmi2Terminated && value != NULL) {
        *value = fmi2False;
        return fmi2OK;
    }
    logmsg(c, fmi2Discard, "fmi2GetBooleanStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value)
{
    CS_PROLOGUE("fmi2GetStringStatus", M_STEP | M_TERMINATED);
    (void)value;
    logmsg(c, fmi2Discard, "fmi2GetStringStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

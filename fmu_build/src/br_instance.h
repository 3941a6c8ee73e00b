/*
 * br_instance.h - the instance data of the FMU core, the one interface the two cores share.
 *
 * Layering (each file includes only what is below it):
 *
 *     fmi2_glue.c, fmi3_glue.c    FMI 2.0 / 3.0 API: types, status codes, logger, state machine
 *        |
 *     br_model.c (br_model.h)     LTI core: equations, exact CS step, FMU state, shared checks;
 *        |                        calls the scheduled core through br_sched.h under MODEL_SCHED
 *     br_sched.c (br_sched.h)     speed-scheduled (run-up) core: A(omega), unbalance, CS tables;
 *     br_mesh.c (br_mesh.h)       or the periodic gear mesh of a fixed-speed model (same layer)
 *        |
 *     br_instance.c (this header) BrModel, modes, br_fail; the model-independent checks
 *        |                        (arguments, logging, modes, time) every core shares
 *        |
 *     br_linalg.c (br_linalg.h)   expm, solves, mat-vec, sin/cos, the mesh Fourier series
 *
 * The scheduled core never calls the LTI core: both work on the BrModel defined here and
 * report failures through br_fail.  Nothing here depends on model_data.h, so the layout of
 * BrModel is the same for every model (instances and states of another model loaded into the
 * same process are recognised by their GUID and sizes, the first fields).
 */
#ifndef BR_INSTANCE_H
#define BR_INSTANCE_H

#include <stddef.h>

#include "br_linalg.h"

/* modes of an instance (the glue owns the transitions; the core checks what may be set) */
enum {
    BR_M_INSTANTIATED = 1u << 0,
    BR_M_INIT = 1u << 1,
    BR_M_EVENT = 1u << 2, /* ME event mode */
    BR_M_CONT = 1u << 3,  /* ME continuous-time mode */
    BR_M_STEP = 1u << 4,  /* CS step complete / step mode */
    BR_M_TERMINATED = 1u << 5
};
#define BR_M_ANY (BR_M_INSTANTIATED | BR_M_INIT | BR_M_EVENT | BR_M_CONT | BR_M_STEP | BR_M_TERMINATED)
#define BR_M_AFTER_INIT (BR_M_EVENT | BR_M_CONT | BR_M_STEP)

typedef void *(*br_calloc_fn)(size_t n, size_t size);
typedef void (*br_free_fn)(void *p);

/* log categories, the same in FMI 2.0 and 3.0: logStatusError, logStatusWarning, logCalls */
enum { BR_LOG_ERROR = 1u << 0, BR_LOG_WARNING = 1u << 1, BR_LOG_CALLS = 1u << 2 };
#define BR_LOG_ALL (BR_LOG_ERROR | BR_LOG_WARNING | BR_LOG_CALLS)
/* severity of a message, mapped from the API's status code by the glue */
enum { BR_SEV_OK = 0, BR_SEV_WARNING = 1, BR_SEV_ERROR = 2 };

/* room for MODEL_GUID ("{8-4-4-4-12}" + NUL) in instances, states and serialized states */
#define BR_GUID_CAP 48

/* number of cached transition matrices (distinct step sizes / source frequencies) per
 * Co-Simulation instance: a master alternating a few step sizes (variable steps, a last short
 * step, a controller at a multiple rate) recomputes no exponential after the first of each */
#define BR_EXPM_CACHE 4

typedef struct {
    double h;            /* step size [s] the exponential was computed for */
    double w;            /* source_omega [rad/s] it was computed with */
    unsigned long used;  /* useClock of its last use: the smallest is replaced first */
    int valid;
    double *E;           /* NAUG x NAUG */
} BrExpmEntry;

typedef struct {
    /* identity of the model this instance belongs to: an instance (or a state) of another
     * model, e.g. from another FMU loaded into the same process, has another GUID or other
     * sizes and is refused (the layout of this struct is the same for every model) */
    unsigned nx, nu;
    char guid[BR_GUID_CAP];
    br_calloc_fn calloc_fn;
    br_free_fn free_fn;
    const char *api;  /* "fmi2" or "fmi3": prefix of function names in messages */
    int cs;           /* 1: Co-Simulation instance (transition buffers allocated) */
    int hasTimeVar;   /* 1: MODEL_VR_TIME is a variable (FMI 3 independent variable) */
    unsigned mode;
    int loggingOn;    /* fmiXSetDebugLogging: debug logging on */
    unsigned logMask; /* BR_LOG_* categories selected by fmiXSetDebugLogging */
    double time;
    double startTime;
    double *x;        /* NX states */
    double *u;        /* NU inputs as set by the environment (without the source) */
    double *du;       /* NU input derivatives (FMI 2 CS first-order hold) */
    int haveDu;
    double srcAmp;    /* source_amplitude [unit of the input] */
    double srcOmega;  /* source_omega [rad/s] */
    int srcOnOrbit;   /* source_on_orbit */
    /* CS transition cache: BR_EXPM_CACHE entries E_k = expm(h_k * Maug(w_k)), least recently
     * used one replaced (variable step sizes cost one exponential per distinct (h, w)) */
    BrExpmEntry cache[BR_EXPM_CACHE];
    unsigned long useClock; /* stamps BrExpmEntry.used */
    unsigned long nExpm;
    double *Maug;
    double *E;        /* the entry of the current step (points into cache[k].E) */
    double *work;
    double *z;        /* [x; u; s1; s2; du] */
    double *xn;
    void *sched;      /* speed-scheduled model data (br_sched.c), NULL for a fixed-speed model */
    void *mesh;       /* periodic-mesh Co-Simulation buffers (br_mesh.c), NULL without one */
    char msg[512];    /* reason of the last failure, or the trace line of a recomputation */
} BrModel;

#if defined(__GNUC__)
#define BR_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define BR_PRINTF(a, b)
#endif

/* Writes a one-line message into m->msg (the glue logs it) and returns 1: the error path of every
 * core function, shared by br_model.c and br_sched.c. */
BR_INTERNAL int br_fail(BrModel *m, const char *fmt, ...) BR_PRINTF(2, 3);

/* the name of a mode in messages ("initializationMode", ...; "unknown" if not one mode) */
BR_INTERNAL const char *br_mode_name(unsigned mode);
/* 1 if g (BR_GUID_CAP bytes) holds guid (size bytes incl. its NUL) zero padded, else 0 */
BR_INTERNAL int br_guid_is(const char *g, const char *guid, size_t size);

/* arguments, logging, modes and time: model independent, shared by the glue layers through
 * br_model.h (every core takes them from here) */
/* p may be NULL only if n == 0 ("argument <what> is NULL") */
BR_INTERNAL int br_check_array(BrModel *m, const char *fn, const void *p, size_t n, const char *what);
/* fmiXSetDebugLogging: validate the category names, then set m->loggingOn and m->logMask */
BR_INTERNAL int br_set_debug_logging(BrModel *m, const char *fn, int loggingOn,
                                     const char *const categories[], size_t nCategories);
/* the category a message of this severity is logged under, or NULL if it is not logged
 * (errors and warnings always are; BR_SEV_OK only with debug logging and logCalls on) */
BR_INTERNAL const char *br_log_category(const BrModel *m, int severity);
/* the instance's mode is one of `allowed` ("<fn>: not allowed in state <name>", the API's name of
 * the mode from modeNames[log2(mode)], BR_M_INSTANTIATED .. BR_M_TERMINATED) */
BR_INTERNAL int br_check_mode(BrModel *m, const char *fn, unsigned allowed,
                              const char *const modeNames[6]);
/* the instance is of the interface type `cs` (1: Co-Simulation, 0: Model Exchange) */
BR_INTERNAL int br_check_interface(BrModel *m, const char *fn, int cs);
/* start (and current) time from SetupExperiment / EnterInitializationMode */
BR_INTERNAL int br_setup_experiment(BrModel *m, const char *fn, double startTime,
                                    int stopTimeDefined, double stopTime);
BR_INTERNAL int br_set_time(BrModel *m, const char *fn, double time);

#endif /* BR_INSTANCE_H */

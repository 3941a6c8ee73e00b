/*
 * br_instance.c - what every core (br_model.c, br_bearing.c, br_sched.c, br_mesh.c) needs of an
 * instance besides its model: the failure path, the names of its modes, the GUID it carries, and
 * the model-independent checks and settings the FMI 2.0 and 3.0 glue share (argument arrays,
 * debug-logging categories, mode and interface-type checks, start time and time).  See
 * br_instance.h for the layering.  Nothing here depends on model_data.h.
 */
#include "br_instance.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int is_finite(double v) { return (v - v) == 0.0; }

int br_fail(BrModel *m, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(m->msg, sizeof(m->msg), fmt, ap);
    va_end(ap);
    return 1;
}

const char *br_mode_name(unsigned mode)
{
    switch (mode) {
    case BR_M_INSTANTIATED: return "instantiated";
    case BR_M_INIT: return "initializationMode";
    case BR_M_EVENT: return "eventMode";
    case BR_M_CONT: return "continuousTimeMode";
    case BR_M_STEP: return "stepMode";
    case BR_M_TERMINATED: return "terminated";
    default: return "unknown";
    }
}

int br_guid_is(const char *g, const char *guid, size_t size)
{
    size_t i;
    if (memcmp(g, guid, size) != 0) return 0;
    for (i = size; i < BR_GUID_CAP; ++i) {
        if (g[i] != '\0') return 0;
    }
    return 1;
}

/* ------------------------------------------------------------------------- */
/* arguments, logging, modes, time (shared by the FMI 2.0 and 3.0 glue)      */

static const char *const br_log_names[3] = {"logStatusError", "logStatusWarning", "logCalls"};
#define BR_LOG_NCAT (sizeof(br_log_names) / sizeof(br_log_names[0]))

int br_check_array(BrModel *m, const char *fn, const void *p, size_t n, const char *what)
{
    if (n > 0 && p == NULL) return br_fail(m, "%s: argument %s is NULL", fn, what);
    return 0;
}

int br_set_debug_logging(BrModel *m, const char *fn, int loggingOn, const char *const categories[],
                         size_t nCategories)
{
    size_t i, k;
    unsigned mask = 0;
    if (br_check_array(m, fn, categories, nCategories, "categories")) return 1;
    for (i = 0; i < nCategories; ++i) {
        int found = 0;
        if (categories[i] == NULL) return br_fail(m, "%s: category %u is NULL", fn, (unsigned)i);
        for (k = 0; k < BR_LOG_NCAT; ++k) {
            if (strcmp(categories[i], br_log_names[k]) == 0) {
                mask |= 1u << k;
                found = 1;
            }
        }
        if (!found) return br_fail(m, "%s: unknown log category '%s'", fn, categories[i]);
    }
    m->loggingOn = loggingOn ? 1 : 0;
    m->logMask = nCategories == 0 ? (unsigned)BR_LOG_ALL : mask;
    return 0;
}

const char *br_log_category(const BrModel *m, int severity)
{
    if (severity >= BR_SEV_ERROR) return br_log_names[0];
    if (severity == BR_SEV_WARNING) return br_log_names[1];
    if (!m->loggingOn || !(m->logMask & BR_LOG_CALLS)) return NULL;
    return br_log_names[2];
}

int br_check_mode(BrModel *m, const char *fn, unsigned allowed, const char *const modeNames[6])
{
    unsigned k = 0;
    if (m->mode & allowed) return 0;
    while (k < 6 && m->mode != (1u << k)) ++k;
    return br_fail(m, "%s: not allowed in state %s", fn, k < 6 ? modeNames[k] : "unknown");
}

int br_check_interface(BrModel *m, const char *fn, int cs)
{
    if (m->cs == (cs ? 1 : 0)) return 0;
    return br_fail(m, "%s: only available for %s, this instance is %s", fn,
                   cs ? "Co-Simulation" : "Model Exchange", m->cs ? "Co-Simulation" : "Model Exchange");
}

int br_setup_experiment(BrModel *m, const char *fn, double startTime, int stopTimeDefined,
                        double stopTime)
{
    if (!is_finite(startTime)) return br_fail(m, "%s: startTime is not finite", fn);
    if (stopTimeDefined && !(stopTime >= startTime))
        return br_fail(m, "%s: stopTime %.17g < startTime %.17g", fn, stopTime, startTime);
    m->startTime = startTime;
    m->time = startTime;
    return 0;
}

int br_set_time(BrModel *m, const char *fn, double time)
{
    if (!is_finite(time)) return br_fail(m, "%s: time is not finite", fn);
    m->time = time;
    return 0;
}

/*
 * br_model.h - the model-independent LTI core shared by the FMI 2.0 and FMI 3.0 glue.
 *
 *     dx/dt = A x + B u_eff,      y = C x + D u_eff,
 *     u_eff[j] = u[j] + a sin(w t) for the built-in source's input j (u_eff = u otherwise).
 *
 * Everything model specific comes from the generated "model_data.h".  This layer knows
 * nothing about FMI types: it holds the instance data (states, inputs, source parameters,
 * the Co-Simulation transition cache), evaluates derivatives and outputs, takes the exact
 * Co-Simulation step, moves the start state onto the source's periodic orbit, evaluates
 * directional derivatives and snapshots/serializes the state; it also holds the checks and
 * messages the FMI 2.0 and 3.0 APIs share (arguments, debug logging, bulk get/set, FMU state),
 * so each glue only translates types and status codes.  Functions that can fail
 * return 0 on success and nonzero otherwise, with a one-line reason in m->msg; the FMI glue
 * logs it and maps it to its status codes.  All memory comes from the callbacks given to
 * br_model_create.  No global mutable state, no libm.
 */
#ifndef BR_MODEL_H
#define BR_MODEL_H

#include <stddef.h>

#include "br_instance.h" /* BrModel, modes, br_fail, the shared checks */

/* life cycle; br_model_create returns 0, or 1 when out of memory (then call br_model_destroy) */
BR_INTERNAL int br_model_create(BrModel *m, br_calloc_fn alloc, br_free_fn release, const char *api,
                                int cs, int hasTimeVar);
BR_INTERNAL void br_model_destroy(BrModel *m);
BR_INTERNAL void br_model_reset(BrModel *m); /* start values, t = 0; the cache stays valid */
/* after br_model_create: read what the model needs from the FMU's resources (the tables of a
 * speed-scheduled model; nothing for a fixed-speed one).  location: FMI 2 fmuResourceLocation
 * (a file URI, isUri = 1) or FMI 3 resourcePath (a path, isUri = 0). */
BR_INTERNAL int br_model_resources(BrModel *m, const char *fn, const char *location, int isUri);
/* 1 if m was created by this model's br_model_create (GUID and sizes match), else 0 */
BR_INTERNAL int br_model_is_ours(const BrModel *m);

/* arguments and logging, shared by the glue layers (br_check_array, br_set_debug_logging,
 * br_log_category, br_check_mode, br_check_interface, br_setup_experiment, br_set_time: in
 * br_instance.h, the same for every core) */
/* n must be the number of states ("<what> = n, the model has NX") */
BR_INTERNAL int br_check_nx(BrModel *m, const char *fn, size_t n, const char *what);

/* value references */
BR_INTERNAL int br_check_vr(BrModel *m, const char *fn, unsigned vr);
BR_INTERNAL int br_is_float_vr(unsigned vr); /* Real / Float64 variable (incl. FMI 3 time) */
BR_INTERNAL const char *br_vr_name(unsigned vr);
/* bulk access: every value reference is checked before anything is read or written; type is
 * the API's name of the floating-point type ("Real", "Float64") */
BR_INTERNAL int br_get_floats(BrModel *m, const char *fn, const char *type, const unsigned *vr,
                              size_t n, double *value);
BR_INTERNAL int br_set_floats(BrModel *m, const char *fn, const unsigned *vr, size_t n,
                              const double *value);
/* Booleans: check all, then the glue converts one by one with br_get_bool / br_apply_set_bool */
BR_INTERNAL int br_check_get_bools(BrModel *m, const char *fn, const unsigned *vr, size_t n);
BR_INTERNAL int br_get_bool(BrModel *m, const char *fn, unsigned vr, int *value);
BR_INTERNAL int br_check_set_bools(BrModel *m, const char *fn, const unsigned *vr, size_t n);
BR_INTERNAL void br_apply_set_bool(BrModel *m, unsigned vr, int value);
BR_INTERNAL int br_set_input_derivatives(BrModel *m, const char *fn, const unsigned *vr, size_t nvr,
                                         const int *order, const double *value);

/* time and continuous states */
/* x holds NX values (checked by the caller with br_check_nx) */
BR_INTERNAL int br_set_states(BrModel *m, const char *fn, const double *x);
BR_INTERNAL void br_get_states(const BrModel *m, double *x);

/* model equations at m->time */
BR_INTERNAL double br_u_eff(const BrModel *m, size_t j);
BR_INTERNAL double br_output(const BrModel *m, size_t i);
BR_INTERNAL double br_derivative(const BrModel *m, size_t i);
BR_INTERNAL void br_derivatives(const BrModel *m, double *dx);
BR_INTERNAL void br_nominals(double *nominals);

/* end of initialization: move x onto the source's periodic orbit if source_on_orbit */
BR_INTERNAL int br_exit_initialization(BrModel *m);

/* exact CS step over [tc, tc + h]; *recomputed = 1 if the exponential was (re)computed (then
 * m->msg holds a trace line) */
BR_INTERNAL int br_do_step(BrModel *m, const char *fn, double tc, double h, int *recomputed);

/* dvUnknown = J dvKnown with J the exact partial derivatives (entries of A, B, C, D) */
BR_INTERNAL int br_directional_derivative(BrModel *m, const char *fn, const unsigned *unknowns,
                                          size_t nUnknown, const unsigned *knowns, size_t nKnown,
                                          const double *seed, double *sensitivity);

/* FMU state (fmiXGetFMUstate ... fmiXDeSerializeFMUstate): an opaque snapshot of x, u, du,
 * time, source parameters and mode, owned by the model that made it.  A state that is NULL
 * where one is needed, not a state, or a state of another model (GUID or sizes differ) is
 * refused with the reason in m->msg.  Pointer arguments named differently in the two APIs
 * (the state pointer itself) are checked by the glue before the call. */
/* *state == NULL: a new state; else a state of this model to overwrite */
BR_INTERNAL int br_state_get(BrModel *m, const char *fn, void **state);
BR_INTERNAL int br_state_set(BrModel *m, const char *fn, void *state);
/* state == NULL or *state == NULL: nothing to do; on success *state = NULL */
BR_INTERNAL int br_state_free(BrModel *m, const char *fn, void **state);
BR_INTERNAL int br_state_size(BrModel *m, const char *fn, void *state, size_t *size);
BR_INTERNAL int br_state_serialize(BrModel *m, const char *fn, void *state, unsigned char *buf,
                                   size_t size);
/* buf and state are non-NULL (checked by the glue, in the API's argument order); the blob is
 * validated completely before anything is written; *state as for br_state_get */
BR_INTERNAL int br_state_deserialize(BrModel *m, const char *fn, const unsigned char *buf,
                                     size_t size, void **state);


#endif /* BR_MODEL_H */

/*
 * br_mesh.h - the periodic gear mesh of a fixed-speed FMU, compiled only into FMUs whose
 * model_data.h defines MODEL_MESH 1 (bevelrotor.export.mesh_fmu).  br_model.c calls these hooks
 * under "#if MODEL_MESH"; the direction is one way: this core sees only the instance data
 * (br_instance.h), never br_model.
 *
 * The LTI matrices hold the mean mesh stiffness k0; the mesh adds the scalar force
 *
 *     s(t, x) = -(k(tau) - k0) (c . x) + k(tau) e(tau),   tau = MODEL_MESH_OMEGA t,
 *
 * k and e the Fourier series of model_data.h (MODEL_MESH_K, MODEL_MESH_E, m = 0..MODEL_MESH_NH):
 *
 *     x' = A x + B u_eff + b s(t, x),     y = C x + D u_eff + y_m s(t, x).
 *
 * Co-Simulation: the trapezoidal rule (= Newmark's average acceleration on the second-order
 * equations) with equal sub-steps <= MODEL_MESH_MAX_STEP, the rank-one mesh term at the new time
 * by Sherman-Morrison on one LU of (I - h/2 A) per sub-step size.
 */
#ifndef BR_MESH_H
#define BR_MESH_H

#include "br_instance.h"

/* Co-Simulation buffers (m->mesh); 0 on success, 1 when out of memory */
BR_INTERNAL int br_mesh_create(BrModel *m);
BR_INTERNAL void br_mesh_destroy(BrModel *m);
/* s(t, x) [N], and the stiffness variation k(tau) - k0 [N/m] at time t */
BR_INTERNAL double br_mesh_force(double t, const double *x);
BR_INTERNAL double br_mesh_dk(double t);
/* dx += b s(m->time, m->x) */
BR_INTERNAL void br_mesh_add_derivatives(const BrModel *m, double *dx);
/* y_m[i] s(m->time, m->x) */
BR_INTERNAL double br_mesh_output(const BrModel *m, size_t i);
/* d(b_i s)/dx_j (derivative) or d(y_m,i s)/dx_j (output) at m->time */
BR_INTERNAL double br_mesh_jacobian(const BrModel *m, size_t i, size_t j, int derivative);
/* CS step over [tc, tc + h] (arguments already checked by br_do_step) */
BR_INTERNAL int br_mesh_do_step(BrModel *m, const char *fn, double tc, double h);

#endif /* BR_MESH_H */

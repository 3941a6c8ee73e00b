/*
 * br_linalg.h - small dense linear algebra for the bevelrotor LTI FMU.
 *
 * Hand-written, model-independent C99, no external libraries and no libm calls
 * (so the shared library has no dependency beyond libc).
 *
 * All matrices are dense, row-major, double precision.  Element (i, j) of a matrix
 * with leading dimension ld is M[i*ld + j].
 */
#ifndef BR_LINALG_H
#define BR_LINALG_H

#include <stddef.h>

#if defined(__GNUC__) && !defined(_WIN32)
#define BR_INTERNAL __attribute__((visibility("hidden")))
#else
#define BR_INTERNAL
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Number of doubles of workspace br_expm needs for an N x N matrix. */
BR_INTERNAL size_t br_expm_work_size(size_t N);

/*
 * E = expm(scale * M) for an N x N matrix M (row-major, leading dimension N).
 *
 * The matrix is first balanced by a diagonal similarity D^-1 (scale M) D with D powers of two
 * (Parlett-Reinsch, exact), then scaling and squaring with diagonal Pade approximants of degree
 * 3, 5, 7, 9 or 13 chosen from the 1-norm of the balanced matrix (Higham, SIAM J. Matrix Anal.
 * Appl. 26(4), 2005, Algorithm 2.3), and E = D expm(.) D^-1.  Internally in extended
 * precision where long double is the x87 80-bit format (see br_linalg.c), rounded to double once
 * at the end.  The Pade denominator system is solved by Gaussian elimination
 * with partial pivoting.  work must hold br_expm_work_size(N) doubles; E must not
 * alias M or work.  Optionally returns the number of squarings in *squarings.
 *
 * Returns 0 on success, 1 if the input contains NaN/Inf, 2 if the Pade
 * denominator is singular (cannot happen for finite input in exact arithmetic),
 * 3 if the result is not finite (overflow).
 */
BR_INTERNAL int br_expm(size_t N, const double *M, double scale, double *E, double *work,
                        int *squarings);

/* 1 if br_expm computes in extended precision (x87 80-bit long double), 0 if in double. */
BR_INTERNAL int br_expm_extended(void);

/* y = M x, with M rows x cols, leading dimension ld (>= cols).  y must not alias x. */
BR_INTERNAL void br_matvec(size_t rows, size_t cols, size_t ld, const double *M,
                           const double *x, double *y);

/* C = A * B for N x N matrices (leading dimension N).  C must not alias A or B. */
BR_INTERNAL void br_matmul(size_t N, const double *A, const double *B, double *C);

/* 1-norm (maximum absolute column sum) of an N x N matrix. */
BR_INTERNAL double br_norm1(size_t N, const double *A);

/*
 * Solve P X = Q in place for N x N P and Q (Gaussian elimination with partial
 * pivoting, P is overwritten by its factors, Q by the solution X).
 * Returns 0 on success, nonzero if P is (numerically) singular.
 */
BR_INTERNAL int br_solve(size_t N, double *P, double *Q);

/*
 * Solve P X = Q in place for N x N P and N x nrhs Q (row-major, leading dimensions N and
 * nrhs).  A pivot <= rtol * max|P| counts as zero (rtol = 0: only exact zeros).  Returns 0 on
 * success, nonzero if P is (numerically) singular or the solution is not finite.
 */
BR_INTERNAL int br_solve_n(size_t N, double *P, size_t nrhs, double *Q, double rtol);

/*
 * *s = sin(x), *c = cos(x) without libm (fdlibm kernels, Cody-Waite reduction): about 1 ulp
 * for |x| < 1.6e6, gradually less accurate beyond; NaN for non-finite x or |x| > 1e15.
 */
BR_INTERNAL void br_sincos(double x, double *s, double *c);

/*
 * The real periodic pair of a mesh's Fourier series at the angle tau [rad] (PeriodicMesh._eval:
 * c0 + 2 Re sum c_m e^{i m tau}): *dk = 2 Re sum_{m=1..nh} k_m e^{i m tau} (k(tau) - k0) and
 * *e = e_0 + 2 Re sum_{m=1..nh} e_m e^{i m tau}; K and E hold (re, im) of m = 0..nh.  tau is
 * first reduced by 2 pi n (Cody-Waite) so that m tau stays where br_sincos is accurate however
 * long the run; harmonics with k_m = e_m = 0 are skipped.  Shared by br_mesh.c and br_sched.c.
 */
BR_INTERNAL void br_mesh_fourier(double tau, unsigned nh, const double *K, const double *E, double *dk,
                                 double *e);

/* 1 if all n values are finite, else 0. */
BR_INTERNAL int br_all_finite(size_t n, const double *v);

#ifdef __cplusplus
}
#endif

#endif /* BR_LINALG_H */

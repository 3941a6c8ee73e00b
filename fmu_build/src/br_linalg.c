/*
 * br_linalg.c - dense matrix exponential (scaling and squaring + Pade), Gaussian
 * elimination with partial pivoting, matrix-vector products.  See br_linalg.h.
 *
 * Hand-written C99, model-independent, no libm calls.
 */
#include "br_linalg.h"

#include <float.h>
#include <string.h>

/*
 * Working precision of the matrix exponential.  Scaling and squaring amplifies the rounding
 * error of the Pade approximant (and of every squaring) by about 2^s, s ~ log2(h rho / 5.4):
 * for the paper model at h = 1e-2 s (h rho ~ 4e3, s = 11) that leaves ~7e-12 relative error on
 * single outputs in double precision even after balancing, and any intermediate rounded to
 * double already costs ~1.5e-12.  With the x87 80-bit format (64-bit mantissa, 2048 times finer
 * than double) the same algorithm is good to the double rounding of the result (~1e-15) at
 * about 2.3 times the cost.  Used where long double IS that format (x86 gcc/clang); elsewhere
 * (long double = double, or a slow software quad) the exponential runs in double.
 * -DBR_EXPM_DOUBLE forces double.
 */
#if defined(LDBL_MANT_DIG) && LDBL_MANT_DIG == 64 && !defined(BR_EXPM_DOUBLE)
typedef long double br_xreal;
#define BR_XREAL_IS_LONG_DOUBLE 1
#else
typedef double br_xreal;
#define BR_XREAL_IS_LONG_DOUBLE 0
#endif

static double br_abs(double v) { return v < 0.0 ? -v : v; }

/* finite <=> v - v == 0 (NaN - NaN and Inf - Inf are NaN); no libm needed */
static int br_finite(double v) { return (v - v) == 0.0; }

int br_all_finite(size_t n, const double *v)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!br_finite(v[i])) return 0;
    }
    return 1;
}

/* 8 N x N matrices and the balancing vector, in br_xreal, counted in doubles */
size_t br_expm_work_size(size_t N)
{
    return ((8u * N * N + N) * sizeof(br_xreal) + sizeof(double) - 1) / sizeof(double);
}

int br_expm_extended(void) { return BR_XREAL_IS_LONG_DOUBLE; }

double br_norm1(size_t N, const double *A)
{
    size_t i, j;
    double best = 0.0;
    for (j = 0; j < N; ++j) {
        double s = 0.0;
        for (i = 0; i < N; ++i) s += br_abs(A[i * N + j]);
        if (s > best || !br_finite(s)) best = s;
        if (!br_finite(best)) return best;
    }
    return best;
}

void br_matmul(size_t N, const double *A, const double *B, double *C)
{
    size_t i, k, j;
    for (i = 0; i < N; ++i) {
        double *c = C + i * N;
        const double *a = A + i * N;
        for (j = 0; j < N; ++j) c[j] = 0.0;
        for (k = 0; k < N; ++k) {
            const double aik = a[k];
            const double *b = B + k * N;
            if (aik == 0.0) continue;
            for (j = 0; j < N; ++j) c[j] += aik * b[j];
        }
    }
}

static br_xreal br_xabs(br_xreal v) { return v < 0 ? -v : v; }
static int br_xfinite(br_xreal v) { return (v - v) == 0; }

static br_xreal br_xnorm1(size_t N, const br_xreal *A)
{
    size_t i, j;
    br_xreal best = 0;
    for (j = 0; j < N; ++j) {
        br_xreal s = 0;
        for (i = 0; i < N; ++i) s += br_xabs(A[i * N + j]);
        if (s > best || !br_xfinite(s)) best = s;
        if (!br_xfinite(best)) return best;
    }
    return best;
}

static void br_xmatmul(size_t N, const br_xreal *A, const br_xreal *B, br_xreal *C)
{
    /* 2 x 2 register blocks: four independent sums per pair of A and B loads (x87 has no
     * vector units; this is ~2x the naive loop).  Odd edges by the plain loop. */
    size_t i, k, j;
    const size_t N2 = N & ~(size_t)1;
    for (i = 0; i < N2; i += 2) {
        const br_xreal *a0 = A + i * N, *a1 = a0 + N;
        for (j = 0; j < N2; j += 2) {
            br_xreal s00 = 0, s01 = 0, s10 = 0, s11 = 0;
            for (k = 0; k < N; ++k) {
                const br_xreal x0 = a0[k], x1 = a1[k];
                const br_xreal b0 = B[k * N + j], b1 = B[k * N + j + 1];
                s00 += x0 * b0;
                s01 += x0 * b1;
                s10 += x1 * b0;
                s11 += x1 * b1;
            }
            C[i * N + j] = s00;
            C[i * N + j + 1] = s01;
            C[(i + 1) * N + j] = s10;
            C[(i + 1) * N + j + 1] = s11;
        }
        for (; j < N; ++j) {
            br_xreal s0 = 0, s1 = 0;
            for (k = 0; k < N; ++k) {
                s0 += a0[k] * B[k * N + j];
                s1 += a1[k] * B[k * N + j];
            }
            C[i * N + j] = s0;
            C[(i + 1) * N + j] = s1;
        }
    }
    for (; i < N; ++i) {
        for (j = 0; j < N; ++j) {
            br_xreal s0 = 0;
            for (k = 0; k < N; ++k) s0 += A[i * N + k] * B[k * N + j];
            C[i * N + j] = s0;
        }
    }
}

/* P X = Q for N x N P and Q (Gaussian elimination with partial pivoting, in place) */
static int br_xsolve(size_t N, br_xreal *P, br_xreal *Q)
{
    size_t k, i, j;
    for (k = 0; k < N; ++k) {
        size_t piv = k;
        br_xreal best = br_xabs(P[k * N + k]);
        for (i = k + 1; i < N; ++i) {
            const br_xreal v = br_xabs(P[i * N + k]);
            if (v > best) {
                best = v;
                piv = i;
            }
        }
        if (!(best > 0) || !br_xfinite(best)) return 1;
        if (piv != k) {
            for (j = 0; j < N; ++j) {
                br_xreal t = P[k * N + j];
                P[k * N + j] = P[piv * N + j];
                P[piv * N + j] = t;
                t = Q[k * N + j];
                Q[k * N + j] = Q[piv * N + j];
                Q[piv * N + j] = t;
            }
        }
        {
            const br_xreal *pk = P + k * N;
            const br_xreal *qk = Q + k * N;
            const br_xreal inv = 1 / pk[k];
            for (i = k + 1; i < N; ++i) {
                br_xreal *pi = P + i * N;
                br_xreal *qi = Q + i * N;
                const br_xreal l = pi[k] * inv;
                if (l == 0) continue;
                pi[k] = l;
                for (j = k + 1; j < N; ++j) pi[j] -= l * pk[j];
                for (j = 0; j < N; ++j) qi[j] -= l * qk[j];
            }
        }
    }
    for (i = N; i-- > 0;) {
        br_xreal *qi = Q + i * N;
        const br_xreal *pi = P + i * N;
        const br_xreal inv = 1 / pi[i];
        for (k = i + 1; k < N; ++k) {
            const br_xreal u = pi[k];
            const br_xreal *qk = Q + k * N;
            if (u == 0) continue;
            for (j = 0; j < N; ++j) qi[j] -= u * qk[j];
        }
        for (j = 0; j < N; ++j) qi[j] *= inv;
    }
    for (i = 0; i < N * N; ++i) {
        if (!br_xfinite(Q[i])) return 1;
    }
    return 0;
}

void br_matvec(size_t rows, size_t cols, size_t ld, const double *M, const double *x, double *y)
{
    size_t i = 0, j;
    /* four rows at a time: independent accumulators, x[j] loaded once */
    for (; i + 4 <= rows; i += 4) {
        const double *r0 = M + i * ld;
        const double *r1 = r0 + ld;
        const double *r2 = r1 + ld;
        const double *r3 = r2 + ld;
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        for (j = 0; j < cols; ++j) {
            const double xj = x[j];
            s0 += r0[j] * xj;
            s1 += r1[j] * xj;
            s2 += r2[j] * xj;
            s3 += r3[j] * xj;
        }
        y[i] = s0;
        y[i + 1] = s1;
        y[i + 2] = s2;
        y[i + 3] = s3;
    }
    for (; i < rows; ++i) {
        const double *r = M + i * ld;
        double s = 0.0;
        for (j = 0; j < cols; ++j) s += r[j] * x[j];
        y[i] = s;
    }
}

int br_solve_n(size_t N, double *P, size_t nrhs, double *Q, double rtol)
{
    size_t k, i, j;
    double pmax = 0.0, thresh;
    for (i = 0; i < N * N; ++i) {
        const double v = br_abs(P[i]);
        if (!br_finite(v)) return 1;
        if (v > pmax) pmax = v;
    }
    /* a pivot at or below rtol * max|P| counts as zero: with rtol > 0 a matrix that is singular
     * in exact arithmetic (e.g. a rigid-body mode at w = 0) is reported instead of "solved" */
    thresh = rtol * pmax;
    for (k = 0; k < N; ++k) {
        /* partial pivoting: largest |P[i][k]| for i >= k */
        size_t piv = k;
        double best = br_abs(P[k * N + k]);
        for (i = k + 1; i < N; ++i) {
            const double v = br_abs(P[i * N + k]);
            if (v > best) {
                best = v;
                piv = i;
            }
        }
        if (!(best > thresh) || !(best > 0.0) || !br_finite(best)) return 1;
        if (piv != k) {
            for (j = 0; j < N; ++j) {
                const double t = P[k * N + j];
                P[k * N + j] = P[piv * N + j];
                P[piv * N + j] = t;
            }
            for (j = 0; j < nrhs; ++j) {
                const double t = Q[k * nrhs + j];
                Q[k * nrhs + j] = Q[piv * nrhs + j];
                Q[piv * nrhs + j] = t;
            }
        }
        {
            const double *pk = P + k * N;
            const double *qk = Q + k * nrhs;
            const double inv = 1.0 / pk[k];
            for (i = k + 1; i < N; ++i) {
                double *pi = P + i * N;
                double *qi = Q + i * nrhs;
                const double l = pi[k] * inv;
                if (l == 0.0) continue;
                pi[k] = l;
                for (j = k + 1; j < N; ++j) pi[j] -= l * pk[j];
                for (j = 0; j < nrhs; ++j) qi[j] -= l * qk[j];
            }
        }
    }
    /* back substitution, row-oriented over all right-hand sides */
    for (i = N; i-- > 0;) {
        double *qi = Q + i * nrhs;
        const double *pi = P + i * N;
        const double inv = 1.0 / pi[i];
        for (k = i + 1; k < N; ++k) {
            const double u = pi[k];
            const double *qk = Q + k * nrhs;
            if (u == 0.0) continue;
            for (j = 0; j < nrhs; ++j) qi[j] -= u * qk[j];
        }
        for (j = 0; j < nrhs; ++j) qi[j] *= inv;
    }
    return br_all_finite(N * nrhs, Q) ? 0 : 1;
}

int br_solve(size_t N, double *P, double *Q) { return br_solve_n(N, P, N, Q, 0.0); }

/* ------------------------------------------------------------------------- */
/* sin and cos without libm (fdlibm / FreeBSD msun kernels, public domain)   */

/* sin(x + y) for |x + y| <= pi/4, y the tail of the reduced argument */
static double br_ksin(double x, double y)
{
    static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    const double z = x * x, v = z * x;
    const double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

/* cos(x + y) for |x + y| <= pi/4 */
static double br_kcos(double x, double y)
{
    static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    const double z = x * x;
    const double r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    const double hz = 0.5 * z, w = 1.0 - hz;
    return w + (((1.0 - w) - hz) + (z * r - x * y));
}

void br_sincos(double x, double *s, double *c)
{
    /* Cody-Waite reduction x = n pi/2 + (y0 + y1) with pi/2 split in three 33-bit pieces
     * (fdlibm __ieee754_rem_pio2, medium case): exact products for |n| < 2^20, i.e. about
     * 1 ulp for |x| < 1.6e6 rad; beyond that the reduction loses accuracy gradually. */
    static const double invpio2 = 6.36619772367581382433e-01;
    static const double pio2_1 = 1.57079632673412561417e+00;
    static const double pio2_2 = 6.07710050630396597660e-11, pio2_2t = 2.02226624879595063154e-21;
    static const double pio2_3 = 2.02226624871116645580e-21, pio2_3t = 8.47842766036889956997e-32;
    double fn, r, w, t, y0, y1, ks, kc;
    long long n;
    if (!br_finite(x) || br_abs(x) > 1e15) {
        /* no meaningful phase left (or NaN/Inf in): NaN tells the caller */
        const double zero = x - x;
        *s = *c = br_finite(x) ? zero / zero : zero;
        return;
    }
    t = x * invpio2;
    n = (long long)(t < 0.0 ? t - 0.5 : t + 0.5);
    fn = (double)n;
    r = x - fn * pio2_1; /* exact for |n| < 2^20 */
    t = r;
    w = fn * pio2_2;
    r = t - w;
    w = fn * pio2_2t - ((t - r) - w);
    t = r;
    w = fn * pio2_3;
    r = t - w;
    w = fn * pio2_3t - ((t - r) - w);
    y0 = r - w;
    y1 = (r - y0) - w;
    ks = br_ksin(y0, y1);
    kc = br_kcos(y0, y1);
    switch ((int)(n & 3)) {
    case 0: *s = ks; *c = kc; break;
    case 1: *s = kc; *c = -ks; break;
    case 2: *s = -ks; *c = -kc; break;
    default: *s = -kc; *c = ks; break;
    }
}

/* tau - 2 pi n in [-pi, pi] (Cody-Waite: n HI is exact for n < 2^29 mesh periods), so that
 * m tau stays where br_sincos is accurate to 1 ulp however long the run */
#define BR_2PI_HI 6.283185482025146484375
#define BR_2PI_LO (-1.748455600074497e-07)
static double reduce_angle(double tau)
{
    double n = tau * 0.15915494309189533577;
    if (!(n > -1e15 && n < 1e15)) return tau; /* non-finite or beyond any run: br_sincos's NaN */
    n = n >= 0.0 ? (double)(long long)(n + 0.5) : -(double)(long long)(0.5 - n);
    return (tau - n * BR_2PI_HI) - n * BR_2PI_LO;
}

void br_mesh_fourier(double tau, unsigned nh, const double *K, const double *E, double *dk, double *e)
{
    const double tr = reduce_angle(tau);
    double sk = 0.0, se = 0.0;
    unsigned k;
    for (k = 1; k <= nh; ++k) {
        const double kr = K[2 * k], ki = K[2 * k + 1];
        const double er = E[2 * k], ei = E[2 * k + 1];
        double s, c;
        if (kr == 0.0 && ki == 0.0 && er == 0.0 && ei == 0.0) continue;
        br_sincos(tr * (double)k, &s, &c);
        sk += c * kr - s * ki;
        se += c * er - s * ei;
    }
    *dk = 2.0 * sk;
    *e = E[0] + 2.0 * se;
}

/* X = a*A + b*B + c*C (+ d on the diagonal); any of A, B, C may be NULL */
static void br_lincomb(size_t N, br_xreal *X, double a, const br_xreal *A, double b,
                       const br_xreal *B, double c, const br_xreal *C, double d)
{
    size_t i, nn = N * N;
    for (i = 0; i < nn; ++i) {
        br_xreal v = 0;
        if (A) v += a * A[i];
        if (B) v += b * B[i];
        if (C) v += c * C[i];
        X[i] = v;
    }
    for (i = 0; i < N; ++i) X[i * N + i] += d;
}

/* X += Y */
static void br_add(size_t nn, br_xreal *X, const br_xreal *Y)
{
    size_t i;
    for (i = 0; i < nn; ++i) X[i] += Y[i];
}

static const double br_theta[5] = {
    1.495585217958292e-2, /* m = 3  */
    2.539398330063230e-1, /* m = 5  */
    9.504178996162932e-1, /* m = 7  */
    2.097847961257068e0,  /* m = 9  */
    5.371920351148152e0   /* m = 13 */
};

static const double br_b3[4] = {120.0, 60.0, 12.0, 1.0};
static const double br_b5[6] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
static const double br_b7[8] = {17297280.0, 8648640.0, 1995840.0, 277200.0,
                                25200.0,    1512.0,    56.0,      1.0};
static const double br_b9[10] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0,
                                 30270240.0,    2162160.0,    110880.0,     3960.0,
                                 90.0,          1.0};
static const double br_b13[14] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                                  1187353796428800.0,  129060195264000.0,   10559470521600.0,
                                  670442572800.0,      33522128640.0,       1323241920.0,
                                  40840800.0,          960960.0,            16380.0,
                                  182.0,               1.0};

/*
 * Diagonal balancing (Parlett & Reinsch 1969, EISPACK balanc / LAPACK dgebal without
 * permutations): find D = diag(d), d[i] powers of two, such that the off-diagonal row and column
 * 1-norms of D^-1 A D are about equal, and overwrite A with D^-1 A D (exact: only the exponents
 * change).  A mechanical model [[0, I], [-K/m, -C/m]] has 1-norm ~ max K/m but spectral radius
 * ~ sqrt(K/m); balancing brings the norm down to the order of the spectral radius, so scaling and
 * squaring needs far fewer squarings (each one amplifies the rounding errors) and the Pade
 * approximant sees a well scaled matrix.  Rows or columns without off-diagonal entries are left
 * alone; d stays within [2^-400, 2^400].
 */
static void br_balance(size_t N, br_xreal *A, br_xreal *d)
{
    const double lo = 3.872591914849318e-121, hi = 2.5822498780869086e120; /* 2^-400, 2^400 */
    size_t i, j;
    int sweep, changed = 1;
    for (i = 0; i < N; ++i) d[i] = 1;
    for (sweep = 0; changed && sweep < 200; ++sweep) {
        changed = 0;
        for (i = 0; i < N; ++i) {
            br_xreal c = 0, r = 0, f = 1, g, sum;
            for (j = 0; j < N; ++j) {
                if (j == i) continue;
                c += br_xabs(A[j * N + i]);
                r += br_xabs(A[i * N + j]);
            }
            if (c == 0 || r == 0 || !br_xfinite(c + r)) continue;
            sum = c + r;
            g = r * 0.5;
            while (c < g && d[i] * f < hi) {
                f *= 2.0;
                c *= 4.0;
            }
            g = r * 2.0;
            while (c >= g && d[i] * f > lo) {
                f *= 0.5;
                c *= 0.25;
            }
            /* column i times f, row i divided by f: new off-diagonal norms c (already
             * scaled) and r / f; accept only a real improvement */
            if (f != 1 && c + r / f < 0.95 * sum) {
                const br_xreal fi = 1 / f; /* exact: f is a power of two */
                d[i] *= f;
                for (j = 0; j < N; ++j) {
                    A[j * N + i] *= f;
                    A[i * N + j] *= fi;
                }
                changed = 1;
            }
        }
    }
}

int br_expm(size_t N, const double *M, double scale, double *E, double *work, int *squarings)
{
    const size_t nn = N * N;
    /* the caller's work array (br_expm_work_size doubles, from calloc) holds br_xreal values */
    br_xreal *As = (br_xreal *)(void *)work;
    br_xreal *A2 = As + nn;
    br_xreal *A4 = A2 + nn;
    br_xreal *A6 = A4 + nn;
    br_xreal *T1 = A6 + nn;
    br_xreal *T2 = T1 + nn;
    br_xreal *U = T2 + nn;
    br_xreal *V = U + nn;
    br_xreal *d = V + nn; /* balancing: As = D^-1 (scale M) D */
    br_xreal nrm;
    int s = 0, k;
    size_t i;

    if (squarings) *squarings = 0;
    if (N == 0) return 0;
    if (!br_finite(scale)) return 1;
    for (i = 0; i < nn; ++i) {
        As[i] = (br_xreal)scale * (br_xreal)M[i];
        if (!br_xfinite(As[i])) return 1;
    }
    br_balance(N, As, d); /* exp(D^-1 A D) = D^-1 exp(A) D: undone at the end */

    nrm = br_xnorm1(N, As);
    if (!br_xfinite(nrm)) return 1;

    br_xmatmul(N, As, As, A2);

    if (nrm <= br_theta[3]) {
        /* low degree: U = As * sum b[2j+1] A^(2j), V = sum b[2j] A^(2j) */
        const double *b;
        int deg;
        if (nrm <= br_theta[0]) {
            b = br_b3;
            deg = 3;
        } else if (nrm <= br_theta[1]) {
            b = br_b5;
            deg = 5;
        } else if (nrm <= br_theta[2]) {
            b = br_b7;
            deg = 7;
        } else {
            b = br_b9;
            deg = 9;
        }
        br_lincomb(N, T1, b[3], A2, 0.0, NULL, 0.0, NULL, b[1]);
        br_lincomb(N, V, b[2], A2, 0.0, NULL, 0.0, NULL, b[0]);
        if (deg >= 5) {
            br_xmatmul(N, A2, A2, A4);
            for (i = 0; i < nn; ++i) {
                T1[i] += b[5] * A4[i];
                V[i] += b[4] * A4[i];
            }
        }
        if (deg >= 7) {
            br_xmatmul(N, A4, A2, A6);
            for (i = 0; i < nn; ++i) {
                T1[i] += b[7] * A6[i];
                V[i] += b[6] * A6[i];
            }
        }
        if (deg >= 9) {
            br_xmatmul(N, A4, A4, T2); /* A8 */
            for (i = 0; i < nn; ++i) {
                T1[i] += b[9] * T2[i];
                V[i] += b[8] * T2[i];
            }
        }
        br_xmatmul(N, As, T1, U);
    } else {
        const double *b = br_b13;
        /* scale so that ||As / 2^s||_1 <= theta13; halving is exact */
        br_xreal t = nrm, f = 1;
        while (t > br_theta[4] && s < 2000) {
            t *= 0.5;
            f *= 0.5;
            ++s;
        }
        if (s > 0) {
            for (i = 0; i < nn; ++i) As[i] *= f;
            /* A2 scales by f^2 */
            for (i = 0; i < nn; ++i) A2[i] *= f * f;
        }
        br_xmatmul(N, A2, A2, A4);
        br_xmatmul(N, A4, A2, A6);
        /* U = As * (A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I) */
        br_lincomb(N, T1, b[13], A6, b[11], A4, b[9], A2, 0.0);
        br_xmatmul(N, A6, T1, T2);
        br_lincomb(N, T1, b[7], A6, b[5], A4, b[3], A2, b[1]);
        br_add(nn, T2, T1);
        br_xmatmul(N, As, T2, U);
        /* V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I */
        br_lincomb(N, T1, b[12], A6, b[10], A4, b[8], A2, 0.0);
        br_xmatmul(N, A6, T1, V);
        br_lincomb(N, T1, b[6], A6, b[4], A4, b[2], A2, b[0]);
        br_add(nn, V, T1);
    }

    /* (V - U) X = (V + U), X in U */
    for (i = 0; i < nn; ++i) {
        const br_xreal v = V[i], u = U[i];
        T1[i] = v - u;
        U[i] = v + u;
    }
    if (br_xsolve(N, T1, U) != 0) return 2;

    for (k = 0; k < s; ++k) {
        br_xreal *t;
        br_xmatmul(N, U, U, T2);
        t = U;
        U = T2;
        T2 = t;
    }
    /* undo the balancing, E = D X D^-1 (exact scaling by powers of two), round once */
    for (i = 0; i < N; ++i) {
        size_t j;
        for (j = 0; j < N; ++j) E[i * N + j] = (double)(U[i * N + j] * (d[i] / d[j]));
    }
    if (squarings) *squarings = s;
    if (!br_all_finite(nn, E)) return 3;
    return 0;
}

/*
 * br_linalg.c - dense matrix exponential (scaling and squaring + Pade), Gaussian
 * elimination with partial pivoting, matrix-vector products.  See br_linalg.h.
 *
 * Hand-written C99, model-independent, no libm calls.
 */
#include "br_linalg.h"

#include <string.h>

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

size_t br_expm_work_size(size_t N) { return 8u * N * N; }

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

int br_solve(size_t N, double *P, double *Q)
{
    size_t k, i, j;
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
        if (!(best > 0.0) || !br_finite(best)) return 1;
        if (piv != k) {
            for (j = 0; j < N; ++j) {
                double t = P[k * N + j];
                P[k * N + j] = P[piv * N + j];
                P[piv * N + j] = t;
                t = Q[k * N + j];
                Q[k * N + j] = Q[piv * N + j];
                Q[piv * N + j] = t;
            }
        }
        {
            const double *pk = P + k * N;
            const double *qk = Q + k * N;
            const double inv = 1.0 / pk[k];
            for (i = k + 1; i < N; ++i) {
                double *pi = P + i * N;
                double *qi = Q + i * N;
                const double l = pi[k] * inv;
                if (l == 0.0) continue;
                pi[k] = l;
                for (j = k + 1; j < N; ++j) pi[j] -= l * pk[j];
                for (j = 0; j < N; ++j) qi[j] -= l * qk[j];
            }
        }
    }
    /* back substitution, row-oriented over all right-hand sides */
    for (i = N; i-- > 0;) {
        double *qi = Q + i * N;
        const double *pi = P + i * N;
        const double inv = 1.0 / pi[i];
        for (k = i + 1; k < N; ++k) {
            const double u = pi[k];
            const double *qk = Q + k * N;
            if (u == 0.0) continue;
            for (j = 0; j < N; ++j) qi[j] -= u * qk[j];
        }
        for (j = 0; j < N; ++j) qi[j] *= inv;
    }
    return 0;
}

/* X = a*A + b*B + c*C (+ d on the diagonal); any of A, B, C may be NULL */
static void br_lincomb(size_t N, double *X, double a, const double *A, double b, const double *B,
                       double c, const double *C, double d)
{
    size_t i, nn = N * N;
    for (i = 0; i < nn; ++i) {
        double v = 0.0;
        if (A) v += a * A[i];
        if (B) v += b * B[i];
        if (C) v += c * C[i];
        X[i] = v;
    }
    for (i = 0; i < N; ++i) X[i * N + i] += d;
}

/* X += Y */
static void br_add(size_t nn, double *X, const double *Y)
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

int br_expm(size_t N, const double *M, double scale, double *E, double *work, int *squarings)
{
    const size_t nn = N * N;
    double *As = work;
    double *A2 = As + nn;
    double *A4 = A2 + nn;
    double *A6 = A4 + nn;
    double *T1 = A6 + nn;
    double *T2 = T1 + nn;
    double *U = T2 + nn;
    double *V = U + nn;
    double nrm;
    int s = 0, k;
    size_t i;

    if (squarings) *squarings = 0;
    if (N == 0) return 0;
    if (!br_finite(scale)) return 1;
    for (i = 0; i < nn; ++i) As[i] = scale * M[i];
    if (!br_all_finite(nn, As)) return 1;

    nrm = br_norm1(N, As);
    if (!br_finite(nrm)) return 1;

    br_matmul(N, As, As, A2);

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
            br_matmul(N, A2, A2, A4);
            for (i = 0; i < nn; ++i) {
                T1[i] += b[5] * A4[i];
                V[i] += b[4] * A4[i];
            }
        }
        if (deg >= 7) {
            br_matmul(N, A4, A2, A6);
            for (i = 0; i < nn; ++i) {
                T1[i] += b[7] * A6[i];
                V[i] += b[6] * A6[i];
            }
        }
        if (deg >= 9) {
            br_matmul(N, A4, A4, T2); /* A8 */
            for (i = 0; i < nn; ++i) {
                T1[i] += b[9] * T2[i];
                V[i] += b[8] * T2[i];
            }
        }
        br_matmul(N, As, T1, U);
    } else {
        const double *b = br_b13;
        /* scale so that ||As / 2^s||_1 <= theta13; halving is exact */
        double t = nrm, f = 1.0;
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
        br_matmul(N, A2, A2, A4);
        br_matmul(N, A4, A2, A6);
        /* U = As * (A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I) */
        br_lincomb(N, T1, b[13], A6, b[11], A4, b[9], A2, 0.0);
        br_matmul(N, A6, T1, T2);
        br_lincomb(N, T1, b[7], A6, b[5], A4, b[3], A2, b[1]);
        br_add(nn, T2, T1);
        br_matmul(N, As, T2, U);
        /* V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I */
        br_lincomb(N, T1, b[12], A6, b[10], A4, b[8], A2, 0.0);
        br_matmul(N, A6, T1, V);
        br_lincomb(N, T1, b[6], A6, b[4], A4, b[2], A2, b[0]);
        br_add(nn, V, T1);
    }

    /* (V - U) E = (V + U) */
    for (i = 0; i < nn; ++i) {
        T1[i] = V[i] - U[i];
        E[i] = V[i] + U[i];
    }
    if (br_solve(N, T1, E) != 0) return 2;

    for (k = 0; k < s; ++k) {
        br_matmul(N, E, E, T2);
        memcpy(E, T2, nn * sizeof(double));
    }
    if (squarings) *squarings = s;
    if (!br_all_finite(nn, E)) return 3;
    return 0;
}

/* Tests of the SE(3) utilities (MATH §1, D1, D2).
 *
 * Every check compares against an independent computation:
 *   - matrix exponentials in long double (64-bit mantissa, eps_L = 1.1e-19) by scaling and
 *     squaring of a Taylor series, written here from scratch (complex long double, so that the
 *     same routine gives derivatives by the complex step, which has no cancellation);
 *   - dexp_{∓u} = φ(∓ad_u), φ(x) = (eˣ − 1)/x, as the upper-right block of exp([[X, I], [0, 0]])
 *     (Van Loan) and as the long-double series Σ (−ad_u)ⁿ/(n+1)!;
 *   - its derivative along w by the complex step: Im φ(−ad_{u + i h w})/h, h = 1e-40;
 *   - rotations built from quaternions (not from the exponential) for log tests.
 * Tolerances are in units of EPS = DBL_EPSILON relative to a stated scale (per 3x3 block: the
 * largest entry of the reference block), with the reason next to each.  The references are
 * ~1e-18 accurate, so the measured error is the library's.  Set SE3_REPORT=1 to print the
 * measured worst errors. */
#include <complex.h>
#include <float.h>
#include <string.h>
#include "testutil.h"
#include "reissner/se3.h"

typedef long double ld;
typedef long double complex cld;

/* The references need long double to be wider than double (x86-64: 64-bit mantissa).  Where it
 * is not (valgrind emulates x87 arithmetic in double precision; some ABIs have long double ==
 * double) the accuracy assertions cannot be meant at the eps level: every tolerance is then
 * widened 1000x, so that such runs still exercise every code path (memory checks) and catch gross
 * errors. */
static double ld_slack(void)
{
    static double slack = 0;
    if (slack == 0) {
        volatile ld one = 1.0L, tiny = 0x1p-60L;
        volatile ld sum = one + tiny;
        slack = (LDBL_MANT_DIG >= 64 && sum != one) ? 1.0 : 1e3;
    }
    return slack;
}

#define PI 3.14159265358979323846
/* The unit of every tolerance below (DBL_EPSILON where long double is wide enough). */
#define EPS (DBL_EPSILON * ld_slack())

static int report(void)
{
    const char *s = getenv("SE3_REPORT");
    return s && *s && *s != '0';
}

static void note(const char *what, double err_eps)
{
    if (report()) fprintf(stderr, "  se3: %-44s worst %.3g eps\n", what, err_eps);
}

/* ---------------------------------------------------------------------------------------------
 * Long-double references */

/* C = A B, n x n complex long double (C may not alias). */
static void cmul(int n, const cld *A, const cld *B, cld *C)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            cld acc = 0;
            for (int k = 0; k < n; k++) acc += A[n * i + k] * B[n * k + j];
            C[n * i + j] = acc;
        }
}

#define NMAX 12

/* E = exp(X), n ≤ 12, scaling by 2^s and squaring; 24 Taylor terms.  The caller picks s so that
 * the rotation part of X/2^s is ≤ 0.25 (the translation parts enter linearly: scaling by the
 * full norm would square a 1e6 translation's rounding up by 2^20). */
static void cexpm(int n, const cld *X, int s, cld *E)
{
    cld Y[NMAX * NMAX], T[NMAX * NMAX], U[NMAX * NMAX];
    ld sc = ldexpl(1.0L, -s);
    for (int i = 0; i < n * n; i++) Y[i] = X[i] * sc;
    /* Horner: E = I + Y (I + Y/2 (I + Y/3 (...))) */
    for (int i = 0; i < n * n; i++) E[i] = (i % (n + 1) == 0) ? 1.0L : 0.0L;
    for (int k = 24; k >= 1; k--) {
        cmul(n, Y, E, T);
        for (int i = 0; i < n * n; i++) E[i] = T[i] / (ld)k + ((i % (n + 1) == 0) ? 1.0L : 0.0L);
    }
    for (int j = 0; j < s; j++) {
        cmul(n, E, E, U);
        memcpy(E, U, sizeof(cld) * (size_t)(n * n));
    }
}

static int scale_for(ld theta)
{
    int s = 0;
    while (theta > 0.25L) {
        theta *= 0.5L;
        s++;
    }
    return s;
}

static ld norm3l(const double a[3])
{
    return sqrtl((ld)a[0] * a[0] + (ld)a[1] * a[1] + (ld)a[2] * a[2]);
}

/* skew(v) into the 3x3 block at row ro, column co of the 6x6 M. */
static void cskew_at(cld M[36], int ro, int co, const cld v[3])
{
    M[6 * (ro + 0) + co + 1] = -v[2]; M[6 * (ro + 0) + co + 2] = v[1];
    M[6 * (ro + 1) + co + 0] = v[2];  M[6 * (ro + 1) + co + 2] = -v[0];
    M[6 * (ro + 2) + co + 0] = -v[1]; M[6 * (ro + 2) + co + 1] = v[0];
}

/* ad_u = [[skew(a), 0], [skew(b), skew(a)]] (6x6) for complex u (written from MATH §1). */
static void cad(const cld u[6], cld M[36])
{
    memset(M, 0, sizeof(cld) * 36);
    cskew_at(M, 0, 0, u);
    cskew_at(M, 3, 3, u);
    cskew_at(M, 3, 0, u + 3);
}

/* phi(X) = Σ Xⁿ/(n+1)! as the upper-right block of exp([[X, I], [0, 0]]) (12x12). */
static void cphi6(const cld X[36], int s, cld P[36])
{
    cld Z[144] = {0}, E[144];
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) Z[12 * i + j] = X[6 * i + j];
        Z[12 * i + 6 + i] = 1.0L;
    }
    cexpm(12, Z, s, E);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) P[6 * i + j] = E[12 * i + 6 + j];
}

/* Reference φ(sign·ad_u): sign = −1 gives dexp_{-u}, sign = +1 gives dexp_{+u}. */
static void ref_dexp(const double u[6], int sign, ld M[36])
{
    cld cu[6], A[36], P[36];
    for (int i = 0; i < 6; i++) cu[i] = (ld)sign * (ld)u[i];
    cad(cu, A);
    cphi6(A, scale_for(norm3l(u)), P);
    for (int i = 0; i < 36; i++) M[i] = creall(P[i]);
}

/* Reference d/ds dexp_{-(u + s w)} by the complex step (error O(h²) = 1e-80, no cancellation). */
static void ref_dexp_deriv(const double u[6], const double w[6], ld D[36])
{
    const ld h = 1e-40L;
    cld cu[6], A[36], P[36];
    for (int i = 0; i < 6; i++) cu[i] = -((ld)u[i] + I * h * (ld)w[i]);
    cad(cu, A);
    cphi6(A, scale_for(norm3l(u)), P);
    for (int i = 0; i < 36; i++) D[i] = cimagl(P[i]) / h;
}

/* Long-double series Σ (sign·ad_u)ⁿ/(n+1)!, nterms terms (for moderate |u| only). */
static void series_dexp(const double u[6], int sign, int nterms, ld M[36])
{
    cld cu[6], X[36], P[36], T[36];
    for (int i = 0; i < 6; i++) cu[i] = (ld)sign * (ld)u[i];
    cad(cu, X);
    ld fact = 1.0L;
    for (int i = 0; i < 36; i++) {
        P[i] = (i % 7 == 0) ? 1.0L : 0.0L;
        M[i] = creall(P[i]);
    }
    for (int n = 1; n < nterms; n++) {
        cmul(6, X, P, T);
        memcpy(P, T, sizeof T);
        fact *= (ld)(n + 1);
        for (int i = 0; i < 36; i++) M[i] += creall(P[i]) / fact;
    }
}

/* Reference exp(û) (4x4); with a complex step along v when h != 0 (then returns Im/h). */
static void ref_exp4(const double u[6], const double v[6], ld h, ld G[16])
{
    cld H[16] = {0}, E[16];
    cld a[3], b[3];
    for (int i = 0; i < 3; i++) {
        a[i] = (ld)u[i] + (v ? I * h * (ld)v[i] : 0);
        b[i] = (ld)u[3 + i] + (v ? I * h * (ld)v[3 + i] : 0);
    }
    H[1] = -a[2]; H[2] = a[1]; H[3] = b[0];
    H[4] = a[2]; H[6] = -a[0]; H[7] = b[1];
    H[8] = -a[1]; H[9] = a[0]; H[11] = b[2];
    cexpm(4, H, scale_for(norm3l(u)), E);
    for (int i = 0; i < 16; i++) G[i] = v ? cimagl(E[i]) / h : creall(E[i]);
}

/* Reference exp(ad_u) (6x6). */
static void ref_exp_ad(const double u[6], ld M[36])
{
    cld cu[6], A[36], E[36];
    for (int i = 0; i < 6; i++) cu[i] = u[i];
    cad(cu, A);
    cexpm(6, A, scale_for(norm3l(u)), E);
    for (int i = 0; i < 36; i++) M[i] = creall(E[i]);
}

/* ---------------------------------------------------------------------------------------------
 * Error measures */

/* Error of 3x3 block (bi, bj) of the n x n matrix M against R, relative to the block's largest
 * reference entry (absolute when the reference block is zero). */
static double blk_err(int n, const double *M, const ld *R, int bi, int bj)
{
    ld e = 0, s = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int k = n * (3 * bi + i) + 3 * bj + j;
            ld d = fabsl((ld)M[k] - R[k]);
            if (d > e) e = d;
            if (fabsl(R[k]) > s) s = fabsl(R[k]);
        }
    return (double)(e / (s > 0 ? s : 1.0L)) / EPS;
}

/* Worst block error (in eps) of a 6x6 [[A, 0], [Q, A]] matrix; the upper-right block must be
 * exactly zero. */
static double mat6_err(const double M[36], const ld R[36])
{
    for (int i = 0; i < 3; i++)
        for (int j = 3; j < 6; j++) ck_assert_msg(M[6 * i + j] == 0.0, "upper-right block != 0");
    return fmax(fmax(blk_err(6, M, R, 0, 0), blk_err(6, M, R, 1, 0)), blk_err(6, M, R, 1, 1));
}

/* ---------------------------------------------------------------------------------------------
 * Inputs */

static void rand_unit(unsigned long long *s, double n[3])
{
    double r2;
    do {
        for (int i = 0; i < 3; i++) n[i] = tu_rand(s, -1, 1);
        r2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    } while (r2 > 1.0 || r2 < 1e-4);
    double r = sqrt(r2);
    for (int i = 0; i < 3; i++) n[i] /= r;
}

/* u with rotation angle θ (random axis) and translation of length bl (random direction). */
static void make_u(unsigned long long *s, double theta, double bl, double u[6])
{
    double n[3], m[3];
    rand_unit(s, n);
    rand_unit(s, m);
    for (int i = 0; i < 3; i++) {
        u[i] = theta * n[i];
        u[3 + i] = bl * m[i];
    }
}

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* Rotation angles that every test visits: the extremes, the series switch angles of se3.c
 * (F1 1.25, C1 2, DI 2.25, C2 2.5, E1 3.25, C4 4, EE1 4.25, E4 5; five/eight-term tiers at
 * 0.1, 0.5; log branch at 2π/3), each with its neighbours, and large angles. */
static const double ANGLES[] = {
    0.0, 1e-300, 1e-160, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.01, 0.0999, 0.1, 0.1001, 0.3, 0.4999,
    0.5, 0.5001, 0.9, 1.0, 1.2499, 1.25, 1.2501, 1.5, 1.9999, 2.0, 2.0001, 2.0943951, 2.1,
    2.2499, 2.25, 2.2501, 2.4999, 2.5, 2.5001, 2.8, 3.0, 3.1415926, 3.2499, 3.25, 3.2501, 3.6,
    3.9999, 4.0, 4.0001, 4.2499, 4.25, 4.2501, 4.6, 4.9999, 5.0, 5.0001, 5.5, 6.0, 7.5, 10.0,
};
#define NANGLES ((int)(sizeof ANGLES / sizeof ANGLES[0]))
/* Reduced runs (valgrind, REISSNER_QUICK=1) visit every 4th angle. */
#define STRIDE (tu_quick() ? 4 : 1)

/* ---------------------------------------------------------------------------------------------
 * Scalar coefficients */

/* f_n(t) = Σ_k (−1)^k t^k/(2k+n)! in long double (60 terms: enough for t ≤ 9 by far; the terms
 * fall after k = 1 and the sum loses at most a factor cosh(3)/min f_n ≈ 10 to cancellation). */
static ld fser(int n, ld t)
{
    ld term = 1.0L, sum;
    for (int k = 2; k <= n; k++) term /= (ld)k;
    sum = term;
    for (int k = 0; k < 60; k++) {
        term *= -t / ((ld)(2 * k + n + 1) * (ld)(2 * k + n + 2));
        sum += term;
    }
    return sum;
}

/* The nine functions of reissner_se3_coefficients, in long double, written from their
 * definitions: for θ ≤ 3 through f_n (c1 = f2, c2 = f3, c3 = f4, c4 = ½(f4 − 3 f5); and with
 * (1/θ) d f_n/dθ = n f_{n+2} − f_{n+1}: E1 = 2 f4 − f3, E4 = ½(7 f6 − f5 − 15 f7),
 * EE1 = 8 f6 − 5 f5 + f4; the combinations cancel by ≤ 13x: ~1e-18), above 3 by the closed forms
 * of MATH D2 and their derivatives (cancellation ≤ 15x there).  DI = (1 − x cot x)/(4x²),
 * x = θ/2, as g(x)/(4 f1(x²)) with g = (sin x − x cos x)/x³ = Σ (−1)^m 2(m+1) x^{2m}/(2m+3)!:
 * no cancellation for θ < 2π. */
static void ref_coefficients(ld th, ld K[9])
{
    ld t = th * th;
    if (th <= 3.0L) {
        ld f[8];
        for (int n = 1; n < 8; n++) f[n] = fser(n, t);
        K[0] = f[1]; K[1] = f[2]; K[2] = f[3]; K[3] = f[4];
        K[4] = 0.5L * (f[4] - 3 * f[5]);
        K[5] = 2 * f[4] - f[3];
        K[6] = 0.5L * (7 * f[6] - f[5] - 15 * f[7]);
        K[7] = 8 * f[6] - 5 * f[5] + f[4];
    } else {
        ld sn = sinl(th), cs = cosl(th);
        K[0] = sn / th;
        K[1] = (1 - cs) / t;
        K[2] = (th - sn) / (t * th);
        K[3] = (t + 2 * cs - 2) / (2 * t * t);
        K[4] = (2 * th - 3 * sn + th * cs) / (2 * t * t * th);
        K[5] = (th * sn + 2 * cs - 2) / (t * t);
        K[6] = (15 * sn - 8 * th - 7 * th * cs - t * sn) / (2 * t * t * t * th);
        K[7] = (t * cs - 5 * th * sn + 8 * (1 - cs)) / (t * t * t);
    }
    ld x2 = 0.25L * t, term = 2.0L / 6.0L, g = term;
    for (int m = 0; m < 60; m++) {
        term *= -x2 * (ld)(m + 2) / ((ld)(m + 1) * (ld)(2 * m + 4) * (ld)(2 * m + 5));
        g += term;
    }
    K[8] = g / (4 * fser(1, x2));
}

/* c1, c2, c4, E1 and DI closed forms on a complex angle (for the complex-step self-check). */
static cld cclosed(int which, cld th)
{
    cld t = th * th, sn = csinl(th), cs = ccosl(th);
    switch (which) {
    case 1: return (1 - cs) / t;
    case 2: return (th - sn) / (t * th);
    case 4: return (2 * th - 3 * sn + th * cs) / (2 * t * t * th);
    case 5: return (th * sn + 2 * cs - 2) / (t * t);
    default: return (1 - 0.5L * th * ccosl(0.5L * th) / csinl(0.5L * th)) / t;
    }
}

START_TEST(se3_coefficient_reference)
{
    /* Self-check of the long-double reference: (i) both branches agree at θ = 3 (to 1e-17,
     * their cancellation bounds); (ii) the derivative definitions, by the complex step on the
     * closed forms (h = 1e-30): (1/θ) c1' = E1, (1/θ) c2' = −2 c4, (1/θ) c4' = E4, (1/θ) E1' = EE1,
     * to 1e-15 (at θ = 1.5 the closed form of c4 cancels ~13x and the quotient rule another
     * ~20x: ~1e-16 measured; a wrong relation would be off by O(1)); (iii) DI against its closed
     * form (1 − (θ/2) cot(θ/2))/θ² at θ ≥ 1.5 (cancellation ≤ 10 eps_L). */
    ld A[9], B[9];
    ref_coefficients(3.0L, A);
    ld t = 9.0L, sn = sinl(3.0L), cs = cosl(3.0L);
    B[0] = sn / 3; B[1] = (1 - cs) / t; B[2] = (3 - sn) / 27; B[3] = (t + 2 * cs - 2) / (2 * t * t);
    B[4] = (6 - 3 * sn + 3 * cs) / (2 * t * t * 3);
    B[5] = (3 * sn + 2 * cs - 2) / (t * t);
    B[6] = (15 * sn - 24 - 21 * cs - t * sn) / (2 * t * t * t * 3);
    B[7] = (t * cs - 15 * sn + 8 * (1 - cs)) / (t * t * t);
    for (int i = 0; i < 8; i++) ck_assert_rel((double)A[i], (double)B[i], 1e-17 * ld_slack(), 0);
    const ld h = 1e-30L;
    for (ld th = 1.5L; th < 6.0L; th += 1.0L) {
        ld K[9];
        ref_coefficients(th, K);
        cld z = th + I * h;
        double tol = 1e-15 * ld_slack();
        ck_assert_rel((double)(cimagl(cclosed(1, z)) / h / th), (double)K[5], tol, 0);
        ck_assert_rel((double)(cimagl(cclosed(2, z)) / h / th), (double)(-2 * K[4]), tol, 0);
        ck_assert_rel((double)(cimagl(cclosed(4, z)) / h / th), (double)K[6], tol, 0);
        ck_assert_rel((double)(cimagl(cclosed(5, z)) / h / th), (double)K[7], tol, 0);
        ck_assert_rel((double)creall(cclosed(8, th)), (double)K[8], 0.1 * tol, 0);
    }
}
END_TEST

START_TEST(se3_coefficients)
{
    /* The nine scalar functions against the long-double reference, relative error, at every angle
     * of ANGLES up to 6, on a dense scan of [0, 6], and across every switch point
     * (θ_s (1 + j·1e-5), j = −50..50, and the doubles next to θ_s).  The offline study that chose
     * the switch angles (header of se3.c) found ≤ 3.1 ulps anywhere (the closed form of E4 at
     * 5..6 is the worst: ~10 roundings); tolerance 5 eps, leaving room for a libm whose sin/cos
     * differ by an ulp.  The worst errors just below and just above a switch may not differ by
     * more than 2 eps (no accuracy step).  For scale: with the closed forms everywhere the errors
     * at θ = 0.5 would be 10 eps (c2) to 3e5 eps (E4). */
    static const char *names[9] = {"sinc", "c1", "c2", "c3", "c4", "E1", "E4", "EE1", "DI"};
    static const double sw[9] = {1.25, 2.0, 2.5, 3.0, 4.0, 3.25, 5.0, 4.25, 2.25};
    double worst[9] = {0};
    for (int k = 0; k < NANGLES; k += STRIDE) {
        if (ANGLES[k] > 6.0) continue;
        double K[9];
        ld R[9];
        reissner_se3_coefficients(ANGLES[k], K);
        ref_coefficients(ANGLES[k], R);
        for (int i = 0; i < 9; i++) {
            double e = (double)(fabsl((ld)K[i] - R[i]) / fabsl(R[i])) / EPS;
            ck_assert_msg(e <= 5, "%s(%.17g): %g eps", names[i], ANGLES[k], e);
            worst[i] = fmax(worst[i], e);
        }
    }
    /* A dense scan of [0, 6] (4000 angles, jittered): wherever the switches are, ≤ 4 eps. */
    unsigned long long seed = 7;
    for (int k = 0; k < 4000; k += STRIDE) {
        double th = 6.0 * (k + tu_rand(&seed, 0, 1)) / 4000.0, K[9];
        ld R[9];
        reissner_se3_coefficients(th, K);
        ref_coefficients(th, R);
        for (int i = 0; i < 9; i++) {
            double e = (double)(fabsl((ld)K[i] - R[i]) / fabsl(R[i])) / EPS;
            ck_assert_msg(e <= 5, "%s(%.17g): %g eps", names[i], th, e);
            worst[i] = fmax(worst[i], e);
        }
    }
    /* Negative θ: the functions are even. */
    double Kp[9], Km[9];
    reissner_se3_coefficients(2.7, Kp);
    reissner_se3_coefficients(-2.7, Km);
    for (int i = 0; i < 9; i++) ck_assert(Kp[i] == Km[i]);
    const double tiers[] = {0.1, 0.5};
    for (int f = 0; f < 9 + 2; f++) {
        double th_s = f < 9 ? sw[f] : tiers[f - 9];
        double below[9] = {0}, above[9] = {0};
        for (int j = -52; j <= 52; j++) {
            double th = j == -52 ? nextafter(th_s, 0) : j == 52 ? nextafter(th_s, 10)
                                                                : th_s * (1 + j * 1e-5);
            double K[9];
            ld R[9];
            reissner_se3_coefficients(th, K);
            ref_coefficients(th, R);
            for (int i = 0; i < 9; i++) {
                double e = (double)(fabsl((ld)K[i] - R[i]) / fabsl(R[i])) / EPS;
                if (th * th < th_s * th_s) below[i] = fmax(below[i], e);
                else above[i] = fmax(above[i], e);
                worst[i] = fmax(worst[i], e);
            }
        }
        for (int i = 0; i < 9; i++) {
            ck_assert_msg(below[i] <= 5 && above[i] <= 5, "%s at %g: below %g, above %g eps",
                          names[i], th_s, below[i], above[i]);
            if (f < 9 && i != f) continue; /* the step: for the function that switches here */
            ck_assert_msg(fabs(below[i] - above[i]) <= 2, "%s at %g: step %g -> %g eps",
                          names[i], th_s, below[i], above[i]);
            if (report() && f < 9)
                fprintf(stderr, "  se3: %-4s switch %-5g  below %.2f eps  above %.2f eps\n",
                        names[i], th_s, below[i], above[i]);
        }
    }
    for (int i = 0; i < 9; i++) {
        char what[64];
        snprintf(what, sizeof what, "coefficient %s (theta <= 6)", names[i]);
        note(what, worst[i]);
    }
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * skew / hat */

START_TEST(se3_skew_hat)
{
    unsigned long long s = 11;
    for (int it = 0; it < 200; it++) {
        double a[3], w[3], S[9], r[3];
        for (int i = 0; i < 3; i++) {
            a[i] = tu_rand(&s, -3, 3);
            w[i] = tu_rand(&s, -3, 3);
        }
        reissner_skew(a, S);
        /* S w against the cross product written out; the same products summed in another
         * order: at most 1 rounding apart (2 eps·|a||w| bounds it). */
        double cx[3] = {a[1] * w[2] - a[2] * w[1], a[2] * w[0] - a[0] * w[2],
                        a[0] * w[1] - a[1] * w[0]};
        for (int i = 0; i < 3; i++)
            ck_assert_close(S[3 * i] * w[0] + S[3 * i + 1] * w[1] + S[3 * i + 2] * w[2], cx[i],
                            2 * EPS * norm3(a) * norm3(w));
        /* unskew(skew(a)) = ½(a − (−a)) is exact in IEEE arithmetic; so is the antisymmetric
         * part of skew(a) + a symmetric matrix when that matrix is exactly symmetric and its
         * entries are small integers (no rounding in the sums). */
        reissner_unskew(S, r);
        for (int i = 0; i < 3; i++) ck_assert(r[i] == a[i]);
        double T[9];
        for (int i = 0; i < 9; i++) T[i] = S[i];
        T[1] += 2; T[3] += 2; T[2] -= 1; T[6] -= 1; T[0] += 5;
        reissner_unskew(T, r);
        for (int i = 0; i < 3; i++) ck_assert_close(r[i], a[i], 4 * EPS * 3);
        /* hat/vee: exact round trip; û (p, 1) = (a × p + b, 0). */
        double u[6], H[16], v[6], p[3];
        for (int i = 0; i < 6; i++) u[i] = tu_rand(&s, -1e6, 1e6);
        for (int i = 0; i < 3; i++) p[i] = tu_rand(&s, -2, 2);
        reissner_se3_hat(u, H);
        reissner_se3_vee(H, v);
        for (int i = 0; i < 6; i++) ck_assert(v[i] == u[i]);
        for (int i = 0; i < 4; i++) ck_assert(H[12 + i] == 0.0);
        double ap[3] = {u[1] * p[2] - u[2] * p[1], u[2] * p[0] - u[0] * p[2],
                        u[0] * p[1] - u[1] * p[0]};
        for (int i = 0; i < 3; i++)
            ck_assert_close(H[4 * i] * p[0] + H[4 * i + 1] * p[1] + H[4 * i + 2] * p[2] +
                                H[4 * i + 3],
                            ap[i] + u[3 + i], 8 * EPS * 1e6 * 3);
    }
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * exp, V, log */

START_TEST(se3_exp_reference)
{
    /* exp(û) against the long-double exponential of the 4x4 matrix.  Entries of R are ≤ 1 and each
     * is d + e aᵢaⱼ + f a_k with coefficients within 1.5 ulp (header of se3.c): a few eps.  The
     * translation V b: relative to |b| (V's entries are ≤ 1), a few eps as well.  Tolerances:
     * 6 eps (R), 8 eps·|b| (translation). */
    unsigned long long s = 21;
    const double blen[] = {0.0, 1.0, 1e3, 1e6};
    double worst_r = 0, worst_t = 0, worst_o = 0;
    for (int k = 0; k < NANGLES; k += STRIDE)
        for (int rep = 0; rep < 4; rep++) {
            double u[6], G[16];
            ld R[16];
            make_u(&s, ANGLES[k], blen[rep], u);
            reissner_se3_exp(u, G);
            ref_exp4(u, NULL, 0, R);
            double er = 0, et = 0;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++)
                    er = fmax(er, (double)fabsl((ld)G[4 * i + j] - R[4 * i + j]) / EPS);
                et = fmax(et, (double)fabsl((ld)G[4 * i + 3] - R[4 * i + 3]) /
                                  (EPS * fmax(blen[rep], 1e-300)));
            }
            if (blen[rep] == 0.0) et = (G[3] == 0 && G[7] == 0 && G[11] == 0) ? 0 : 1e300;
            ck_assert(G[12] == 0 && G[13] == 0 && G[14] == 0 && G[15] == 1);
            ck_assert_msg(er <= 6, "theta %g: R err %g eps", ANGLES[k], er);
            ck_assert_msg(et <= 8, "theta %g |b| %g: translation err %g eps", ANGLES[k],
                          blen[rep], et);
            /* so3_exp is the same R (same code path, so: identical). */
            double R3[9];
            reissner_so3_exp(u, R3);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) ck_assert(R3[3 * i + j] == G[4 * i + j]);
            /* Orthogonality RᵀR = I: an independent property; rounding of R (≤ 6 eps per entry)
             * gives ≤ 3·2·6 eps; allow 24 eps. */
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double acc = 0;
                    for (int m = 0; m < 3; m++) acc += R3[3 * m + i] * R3[3 * m + j];
                    double e = fabs(acc - (i == j)) / EPS;
                    worst_o = fmax(worst_o, e);
                    ck_assert_msg(e <= 24, "theta %g: orthogonality %g eps", ANGLES[k], e);
                }
            worst_r = fmax(worst_r, er);
            worst_t = fmax(worst_t, et);
        }
    note("exp: rotation block vs long double", worst_r);
    note("exp: translation vs long double (rel |b|)", worst_t);
    note("exp: orthogonality of R", worst_o);
}
END_TEST

START_TEST(se3_left_jacobian)
{
    /* V(a) = Σ âⁿ/(n+1)! against the long-double φ(â): the rotation-rotation block of φ(ad_u)
     * with b = 0.  Entries ≤ 1, a few ulps of coefficient error: 6 eps. */
    unsigned long long s = 31;
    double worst = 0;
    for (int k = 0; k < NANGLES; k += STRIDE) {
        double u[6], V[9];
        ld M[36];
        make_u(&s, ANGLES[k], 0.0, u);
        reissner_so3_left_jacobian(u, V);
        ref_dexp(u, +1, M);
        double e = 0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                e = fmax(e, (double)fabsl((ld)V[3 * i + j] - M[6 * i + j]) / EPS);
        ck_assert_msg(e <= 6, "theta %g: V err %g eps", ANGLES[k], e);
        worst = fmax(worst, e);
    }
    note("V vs long double", worst);
}
END_TEST

START_TEST(se3_log_of_exp)
{
    /* log(exp(u)) = u for θ < π.  The log is well conditioned for θ < π (its derivative is the
     * inverse right Jacobian, bounded by ~π/2 there), so the round trip should be accurate to a
     * few eps·max(θ, 1) on the rotation and a few eps·|b| on the translation: tolerances 8 eps,
     * using R from the library's exp (itself ≤ 6 eps). */
    unsigned long long s = 41;
    const double extra[] = {PI - 1e-9, PI - 1e-6, PI - 1e-3, 3.1, 2.0943951023931953};
    const double blen[] = {0.0, 1.0, 1e6};
    double worst_a = 0, worst_b = 0;
    for (int k = 0; k < NANGLES + 5; k += STRIDE) {
        double th = k < NANGLES ? ANGLES[k] : extra[k - NANGLES];
        if (th >= PI - 1e-12) continue;
        for (int rep = 0; rep < 3; rep++) {
            double u[6], G[16], v[6];
            make_u(&s, th, blen[rep], u);
            reissner_se3_exp(u, G);
            reissner_se3_log(G, v);
            double ea = 0, eb = 0;
            for (int i = 0; i < 3; i++) {
                ea = fmax(ea, fabs(v[i] - u[i]) / (EPS * fmax(th, 1.0)));
                eb = fmax(eb, fabs(v[3 + i] - u[3 + i]) / (EPS * fmax(blen[rep], 1e-300)));
            }
            ck_assert_msg(ea <= 8, "theta %.17g: log rotation err %g eps", th, ea);
            ck_assert_msg(eb <= 8, "theta %.17g: log translation err %g eps", th, eb);
            worst_a = fmax(worst_a, ea);
            worst_b = fmax(worst_b, blen[rep] > 0 ? eb : 0);
        }
    }
    /* Tiny angles keep their relative accuracy: R's off-diagonal entries carry θ exactly. */
    double u[6] = {3e-12, -4e-12, 1.2e-11, 0, 0, 0}, G[16], v[6];
    reissner_se3_exp(u, G);
    reissner_se3_log(G, v);
    for (int i = 0; i < 3; i++) ck_assert_rel(v[i], u[i], 4 * EPS, 0);
    note("log(exp(u)): rotation (rel max(theta,1))", worst_a);
    note("log(exp(u)): translation (rel |b|)", worst_b);
}
END_TEST

/* Rigid transform from a quaternion (q0, q) (normalised here) and a translation r: independent of
 * the exponential.  R = (q0² − |q|²) I + 2 q qᵀ + 2 q0 skew(q). */
static void quat_transform(const double q_in[4], const double r[3], double G[16])
{
    ld q[4], n = 0;
    for (int i = 0; i < 4; i++) n += (ld)q_in[i] * q_in[i];
    n = sqrtl(n);
    for (int i = 0; i < 4; i++) q[i] = q_in[i] / n;
    ld d = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
    ld R[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[3 * i + j] = (i == j ? d : 0) + 2 * q[1 + i] * q[1 + j];
    R[1] -= 2 * q[0] * q[3]; R[2] += 2 * q[0] * q[2];
    R[3] += 2 * q[0] * q[3]; R[5] -= 2 * q[0] * q[1];
    R[6] -= 2 * q[0] * q[2]; R[7] += 2 * q[0] * q[1];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) G[4 * i + j] = (double)R[3 * i + j];
        G[4 * i + 3] = r[i];
    }
    G[12] = G[13] = G[14] = 0;
    G[15] = 1;
}

START_TEST(se3_exp_of_log)
{
    /* exp(log(G)) = G for rigid transforms built from quaternions, including rotation angles
     * π − 1e-9 (q0 = sin(5e-10)) and exactly π (q0 = 0), translations up to 1e6.  The rotation
     * angle returned must be in [0, π].  G's entries are ≤ 1 (R) and |r|: tolerances 10 eps and
     * 10 eps·|r| (log ≤ 8 eps, then exp). */
    unsigned long long s = 51;
    double worst_r = 0, worst_t = 0;
    for (int it = 0; it < 300; it++) {
        double n[3], q[4], r[3], G[16], u[6], G2[16];
        rand_unit(&s, n);
        double half;
        switch (it % 6) {
        case 0: half = 0.5 * PI; q[0] = 0.0; break;                 /* θ = π exactly */
        case 1: half = 0.5 * (PI - 1e-9); q[0] = sin(0.5e-9); break; /* θ = π − 1e-9 */
        case 2: half = 0.5 * tu_rand(&s, 0, 1e-6); q[0] = cos(half); break;
        default: half = 0.5 * tu_rand(&s, 0, PI); q[0] = cos(half); break;
        }
        for (int i = 0; i < 3; i++) q[1 + i] = sin(half) * n[i];
        double rl = (it % 3 == 0) ? 1e6 : tu_rand(&s, 0, 10);
        rand_unit(&s, r);
        for (int i = 0; i < 3; i++) r[i] *= rl;
        quat_transform(q, r, G);
        reissner_se3_log(G, u);
        double th = norm3(u);
        ck_assert_msg(th <= PI * (1 + 2 * EPS), "log angle %.17g > pi", th);
        if (it % 6 == 0) ck_assert_rel(th, PI, 4 * EPS, 0);
        if (it % 6 == 1) ck_assert_close(th, PI - 1e-9, 8 * EPS);
        reissner_se3_exp(u, G2);
        double er = 0, et = 0;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) er = fmax(er, fabs(G2[4 * i + j] - G[4 * i + j]) / EPS);
            et = fmax(et, fabs(G2[4 * i + 3] - G[4 * i + 3]) / (EPS * fmax(rl, 1e-300)));
        }
        ck_assert_msg(er <= 10, "it %d: exp(log) R err %g eps", it, er);
        ck_assert_msg(et <= 10, "it %d: exp(log) r err %g eps", it, et);
        worst_r = fmax(worst_r, er);
        worst_t = fmax(worst_t, rl > 0 ? et : 0);
    }
    note("exp(log(G)): rotation", worst_r);
    note("exp(log(G)): translation (rel |r|)", worst_t);
}
END_TEST

START_TEST(se3_log_at_pi)
{
    /* θ = π: the axis comes from the symmetric part; a = ±π n (sign arbitrary).  Axes along the
     * coordinate axes and diagonals, where one or two components vanish. */
    const double axes[][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, -1, 1},
                              {1, 1, 1}, {-1, 2, 0.5}};
    for (size_t k = 0; k < sizeof axes / sizeof axes[0]; k++) {
        double q[4] = {0, axes[k][0], axes[k][1], axes[k][2]}, r[3] = {1, -2, 3}, G[16], u[6];
        quat_transform(q, r, G);
        reissner_se3_log(G, u);
        double nn = norm3(axes[k]), sgn = u[0] * axes[k][0] + u[1] * axes[k][1] +
                                          u[2] * axes[k][2] >= 0 ? 1 : -1;
        /* Both signs are valid logs; |a| = π and a ∥ n to a few eps. */
        for (int i = 0; i < 3; i++) ck_assert_close(u[i], sgn * PI * axes[k][i] / nn, 8 * EPS);
        double G2[16];
        reissner_se3_exp(u, G2);
        for (int i = 0; i < 12; i++) ck_assert_close(G2[i], G[i], 16 * EPS);
    }
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * dexp */

START_TEST(se3_dexp_series)
{
    /* dexp_{-u} and dexp_{+u} against the long-double series Σ (∓ad_u)ⁿ/(n+1)! with 80 terms, for
     * θ ≤ 3.25 (largest series term ~3.25⁴/5!·n·|b|: the series itself loses < 1e-17 there), and
     * against the Van Loan reference (an independent construction) for every angle.  Per block,
     * relative to the block's largest entry: each entry is ≤ 6 terms with ≤ 2 ulps coefficients,
     * tolerance 8 eps. */
    unsigned long long s = 61;
    const double blen[] = {0.0, 1.0, 1e6};
    double worst_s = 0, worst_v = 0;
    for (int k = 0; k < NANGLES; k += STRIDE)
        for (int rep = 0; rep < 3; rep++) {
            double u[6], M[36], P[36];
            ld Rs[36], Rv[36];
            make_u(&s, ANGLES[k], blen[rep], u);
            reissner_se3_dexp_neg(u, M);
            reissner_se3_dexp_pos(u, P);
            ref_dexp(u, -1, Rv);
            double ev = mat6_err(M, Rv);
            ref_dexp(u, +1, Rv);
            ev = fmax(ev, mat6_err(P, Rv));
            ck_assert_msg(ev <= 8, "theta %g |b| %g: dexp vs Van Loan %g eps", ANGLES[k],
                          blen[rep], ev);
            worst_v = fmax(worst_v, ev);
            if (ANGLES[k] <= 3.25) {
                series_dexp(u, -1, 80, Rs);
                double es = mat6_err(M, Rs);
                series_dexp(u, +1, 80, Rs);
                es = fmax(es, mat6_err(P, Rs));
                ck_assert_msg(es <= 8, "theta %g |b| %g: dexp vs series %g eps", ANGLES[k],
                              blen[rep], es);
                worst_s = fmax(worst_s, es);
            }
        }
    note("dexp_neg/pos vs long-double series", worst_s);
    note("dexp_neg/pos vs Van Loan (all angles)", worst_v);
}
END_TEST

START_TEST(se3_dexp_defining_identity)
{
    /* (D1): exp(−û) d/dt exp(û + t v̂)|₀ = (dexp_{-u} v)^, the derivative by the complex step on
     * the long-double 4x4 exponential (h = 1e-40: truncation h², no cancellation), so the
     * reference is independent of the series.  Compare the 6 components of the twist, relative to
     * |v|·max(1, |b|): 8 eps (dexp entries a few eps of their block, times |v|). */
    unsigned long long s = 71;
    double worst = 0;
    for (int k = 0; k < NANGLES; k += STRIDE)
        for (int rep = 0; rep < 2; rep++) {
            double u[6], v[6], M[36], Tv[6];
            double bl = rep ? 1e3 : 1.0;
            make_u(&s, ANGLES[k], bl, u);
            for (int i = 0; i < 6; i++) v[i] = tu_rand(&s, -1, 1);
            ld dG[16], Gi[16], X[16];
            double mu[6];
            for (int i = 0; i < 6; i++) mu[i] = -u[i];
            ref_exp4(u, v, 1e-40L, dG);
            ref_exp4(mu, NULL, 0, Gi);
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++) {
                    ld acc = 0;
                    for (int m = 0; m < 4; m++) acc += Gi[4 * i + m] * dG[4 * m + j];
                    X[4 * i + j] = acc;
                }
            ld t[6] = {0.5L * (X[9] - X[6]), 0.5L * (X[2] - X[8]), 0.5L * (X[4] - X[1]),
                       X[3], X[7], X[11]};
            reissner_se3_dexp_neg(u, M);
            reissner_mat6_vec(M, v, Tv);
            double e = 0;
            for (int i = 0; i < 6; i++)
                e = fmax(e, (double)fabsl((ld)Tv[i] - t[i]) / (EPS * (i < 3 ? 1.0 : bl)));
            /* The hat of the result has zero bottom row and a skew rotation block. */
            ck_assert_msg(fabsl(X[1] + X[4]) < 1e-15L * bl && fabsl(X[12]) < 1e-15L * bl,
                          "reference not in se(3)");
            ck_assert_msg(e <= 8, "theta %g: D1 identity err %g eps", ANGLES[k], e);
            worst = fmax(worst, e);
        }
    note("dexp_neg vs exp(-u) d/dt exp(u) (complex step)", worst);
}
END_TEST

START_TEST(se3_dexp_pos_relations)
{
    /* dexp_{+u} = dexp_{-(-u)} (same code: exactly equal) and dexp_{+u} = Ad_{exp u} dexp_{-u}
     * ((eˣ)(1 − e⁻ˣ)/x = (eˣ − 1)/x).  The product of two matrices each a few eps of their
     * blocks: compared per block relative to the reference blocks (Van Loan): 16 eps for θ ≤ 5
     * (|Ad| ≤ 1 + |b|, and its translation block sums ~|b| terms). */
    unsigned long long s = 81;
    double worst = 0;
    for (int k = 0; k < NANGLES; k += STRIDE) {
        if (ANGLES[k] > 5.0) continue;
        double u[6], mu[6], P[36], N[36], Nm[36], G[16], Ad[36], C[36];
        ld R[36];
        make_u(&s, ANGLES[k], 1.0, u);
        for (int i = 0; i < 6; i++) mu[i] = -u[i];
        reissner_se3_dexp_pos(u, P);
        reissner_se3_dexp_neg(mu, Nm);
        for (int i = 0; i < 36; i++) ck_assert(P[i] == Nm[i]);
        reissner_se3_dexp_neg(u, N);
        reissner_se3_exp(u, G);
        reissner_se3_Ad(G, Ad);
        reissner_mat6_mul(Ad, N, C);
        ref_dexp(u, +1, R);
        double e = mat6_err(C, R);
        ck_assert_msg(e <= 16, "theta %g: Ad dexp_neg vs dexp_pos %g eps", ANGLES[k], e);
        worst = fmax(worst, e);
    }
    note("Ad_exp(u) dexp_neg(u) vs dexp_pos(u)", worst);
}
END_TEST

START_TEST(se3_dexp_inverse)
{
    /* dexp_neg_inv · (reference dexp_{-u}) = I, formed in long double.  The inverse is singular at
     * θ = 2π; its norm grows like |A⁻¹| ~ θ/(2|sin(θ/2)|), so the tolerance is
     * 8 eps·κ, κ = (1 + |A⁻¹|)·(1 + |b|) per block (entries of A⁻¹ a few eps, times the
     * reference).  Also the product in the other order, in double (8 eps·κ + 6 eps·κ rounding). */
    unsigned long long s = 91;
    double worst = 0;
    for (int k = 0; k < NANGLES; k += STRIDE) {
        if (ANGLES[k] > 6.0) continue;
        for (int rep = 0; rep < 2; rep++) {
            double bl = rep ? 1e3 : 1.0;
            double u[6], Mi[36], M[36], P[36];
            ld R[36];
            make_u(&s, ANGLES[k], bl, u);
            reissner_se3_dexp_neg_inv(u, Mi);
            reissner_se3_dexp_neg(u, M);
            ref_dexp(u, -1, R);
            double th = ANGLES[k];
            double ainv = th < 1e-3 ? 1.0 : fmax(1.0, 0.5 * th / fabs(sin(0.5 * th)));
            double kap = (1 + ainv) * (1 + ainv) * (1 + bl);
            double e = 0;
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++) {
                    ld acc = 0;
                    for (int m = 0; m < 6; m++) acc += (ld)Mi[6 * i + m] * R[6 * m + j];
                    e = fmax(e, (double)fabsl(acc - (i == j)) / (EPS * kap));
                }
            reissner_mat6_mul(M, Mi, P);
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++)
                    e = fmax(e, fabs(P[6 * i + j] - (i == j)) / (EPS * kap * 2));
            for (int i = 0; i < 3; i++)
                for (int j = 3; j < 6; j++) ck_assert(Mi[6 * i + j] == 0.0);
            ck_assert_msg(e <= 8, "theta %g |b| %g: inverse err %g eps*kappa", th, bl, e);
            worst = fmax(worst, e);
        }
    }
    note("dexp_neg_inv * dexp_neg - I (eps*kappa)", worst);
}
END_TEST

/* Worst block error (eps) of reissner_se3_dexp_neg_deriv against the complex-step reference. */
static double deriv_err(const double u[6], const double w[6])
{
    double D[36];
    ld R[36];
    reissner_se3_dexp_neg_deriv(u, w, D);
    ref_dexp_deriv(u, w, R);
    return mat6_err(D, R);
}

START_TEST(se3_dexp_deriv_reference)
{
    /* D = d/ds dexp_{-(u+sw)} against the complex step on the Van Loan reference (exact to
     * ~1e-18), at every angle of ANGLES (θ = 0, tiny, each switch point ± 1e-4, large), with
     * random w and b up to 1e6.  Per block relative to the reference block: the blocks are sums
     * of ~15 terms with coefficients ≤ 2.6 ulps, tolerance 16 eps. */
    unsigned long long s = 101;
    const double blen[] = {0.0, 1.0, 1e6};
    double worst = 0;
    for (int k = 0; k < NANGLES; k += STRIDE)
        for (int rep = 0; rep < 3; rep++) {
            double u[6], w[6];
            make_u(&s, ANGLES[k], blen[rep], u);
            for (int i = 0; i < 6; i++) w[i] = tu_rand(&s, -1, 1);
            double e = deriv_err(u, w);
            ck_assert_msg(e <= 16, "theta %g |b| %g: deriv err %g eps", ANGLES[k], blen[rep], e);
            worst = fmax(worst, e);
        }
    note("dexp_neg_deriv vs complex step", worst);
}
END_TEST

START_TEST(se3_dexp_deriv_fd)
{
    /* D against the 4th-order central difference of dexp_neg itself,
     *   [8 (M(h) − M(−h)) − (M(2h) − M(−2h))]/(12 h):
     * truncation ≈ h⁴ |M⁽⁵⁾|/30, rounding ≈ 1.5·(few eps)·|M|/h.  With |w| ≈ 1 and θ ≤ 10 the
     * derivatives are O(1) per unit |w| (per unit |b| in the Q block), so h = 1e-3 balances the
     * two near 1e-13; tolerance 1e-10 of the block scale (max(1, |b|)) leaves a margin of ~100. */
    unsigned long long s = 111;
    const double th_list[] = {0.0, 1e-12, 1e-6, 0.1, 1.25, 2.0, 2.5, 3.25, 4.0, 4.25, 5.0, 10.0};
    const double h = 1e-3;
    double worst = 0;
    for (size_t k = 0; k < sizeof th_list / sizeof th_list[0]; k++)
        for (int rep = 0; rep < 4; rep++) {
            double u[6], w[6], D[36], Mp[36], Mm[36], Mp2[36], Mm2[36], x[6];
            double bl = rep < 2 ? 1.0 : 1e3;
            make_u(&s, rep == 3 ? tu_rand(&s, 0, 3) : th_list[k], bl, u);
            for (int i = 0; i < 6; i++) w[i] = tu_rand(&s, -1, 1);
            reissner_se3_dexp_neg_deriv(u, w, D);
            for (int i = 0; i < 6; i++) x[i] = u[i] + h * w[i];
            reissner_se3_dexp_neg(x, Mp);
            for (int i = 0; i < 6; i++) x[i] = u[i] - h * w[i];
            reissner_se3_dexp_neg(x, Mm);
            for (int i = 0; i < 6; i++) x[i] = u[i] + 2 * h * w[i];
            reissner_se3_dexp_neg(x, Mp2);
            for (int i = 0; i < 6; i++) x[i] = u[i] - 2 * h * w[i];
            reissner_se3_dexp_neg(x, Mm2);
            double e = 0;
            for (int i = 0; i < 36; i++) {
                double fd = (8 * (Mp[i] - Mm[i]) - (Mp2[i] - Mm2[i])) / (12 * h);
                double scale = (i / 6 >= 3 && i % 6 < 3) ? bl : 1.0;
                e = fmax(e, fabs(D[i] - fd) / scale);
            }
            ck_assert_msg(e <= 1e-10, "theta %g: deriv vs FD %g", norm3(u), e);
            worst = fmax(worst, e / EPS);
        }
    note("dexp_neg_deriv vs 4th-order FD (h = 1e-3)", worst);
}
END_TEST

START_TEST(se3_switch_sweeps)
{
    /* Sweep θ across every series switch point of se3.c (and the term-count tiers and the log
     * branch), 41 angles θ_s (1 + j·2.5e-5), j = −20..20, plus θ_s itself: the worst error just
     * below and just above must both stay within the tolerances of the individual tests, and
     * must not differ by more than a few eps (no accuracy step).  Quantities: R and V b (exp),
     * dexp_neg, dexp_neg_deriv, dexp_neg_inv (times the reference), log(exp(u)).  (c3 switches at
     * 3.0 but enters no matrix: se3_coefficients sweeps it.) */
    const double sw[] = {0.1, 0.5, 1.25, 2.0, 2.0943951023931953, 2.25, 2.5, 3.25, 4.0, 4.25, 5.0};
    unsigned long long s = 121;
    for (size_t k = 0; k < sizeof sw / sizeof sw[0]; k++) {
        double below = 0, above = 0;
        for (int j = -20; j <= 20; j += STRIDE) {
            double th = sw[k] * (1 + j * 2.5e-5);
            double u[6], w[6], G[16], M[36], Mi[36], v[6];
            ld R[36], G4[16];
            make_u(&s, th, 10.0, u);
            for (int i = 0; i < 6; i++) w[i] = tu_rand(&s, -1, 1);
            double thu = norm3(u);
            double e = 0;
            reissner_se3_exp(u, G);
            ref_exp4(u, NULL, 0, G4);
            for (int i = 0; i < 3; i++) {
                for (int m = 0; m < 3; m++)
                    e = fmax(e, (double)fabsl((ld)G[4 * i + m] - G4[4 * i + m]) / EPS);
                e = fmax(e, (double)fabsl((ld)G[4 * i + 3] - G4[4 * i + 3]) / (10 * EPS));
            }
            if (thu < PI) {
                reissner_se3_log(G, v);
                for (int i = 0; i < 6; i++)
                    e = fmax(e, fabs(v[i] - u[i]) / (EPS * (i < 3 ? fmax(thu, 1) : 10.0)));
            }
            reissner_se3_dexp_neg(u, M);
            ref_dexp(u, -1, R);
            e = fmax(e, mat6_err(M, R));
            reissner_se3_dexp_neg_inv(u, Mi);
            double ei = 0;
            for (int i = 0; i < 6; i++)
                for (int m = 0; m < 6; m++) {
                    ld acc = 0;
                    for (int l = 0; l < 6; l++) acc += (ld)Mi[6 * i + l] * R[6 * l + m];
                    ei = fmax(ei, (double)fabsl(acc - (i == m)) / (EPS * 10));
                }
            e = fmax(e, ei);
            e = fmax(e, deriv_err(u, w) / 2); /* D's tolerance is twice the others' */
            if (thu < sw[k]) below = fmax(below, e);
            else above = fmax(above, e);
        }
        char what[64];
        snprintf(what, sizeof what, "sweep at %.4g: below", sw[k]);
        note(what, below);
        snprintf(what, sizeof what, "sweep at %.4g: above", sw[k]);
        note(what, above);
        ck_assert_msg(below <= 8 && above <= 8, "switch %g: below %g eps, above %g eps", sw[k],
                      below, above);
        ck_assert_msg(fabs(below - above) <= 5, "switch %g: step %g -> %g eps", sw[k], below,
                      above);
    }
}
END_TEST

/* ---------------------------------------------------------------------------------------------
 * Lie-algebra identities */

START_TEST(se3_ad_identities)
{
    /* ad_u w = [u, w] = vee(ûŵ − ŵû), the 4x4 commutator formed here (products of O(1) numbers:
     * 4 eps·|u||w|); bracket antisymmetry (the same products with negated signs: ≤ 2 eps·|u||w|);
     * Jacobi identity (three nested brackets: 12 eps·|u||v||w|); adᵀ against the transpose of the
     * ad matrix and the duality ⟨ad_uᵀ w, v⟩ = ⟨w, [u, v]⟩ (4 eps·|u||v||w|·6). */
    unsigned long long s = 131;
    for (int it = 0; it < 200; it++) {
        double u[6], v[6], w[6], M[36], b1[6], b2[6], b3[6], Hu[16], Hw[16];
        for (int i = 0; i < 6; i++) {
            u[i] = tu_rand(&s, -2, 2);
            v[i] = tu_rand(&s, -2, 2);
            w[i] = tu_rand(&s, -2, 2);
        }
        double nu = 0, nv = 0, nw = 0;
        for (int i = 0; i < 6; i++) {
            nu += u[i] * u[i];
            nv += v[i] * v[i];
            nw += w[i] * w[i];
        }
        nu = sqrt(nu); nv = sqrt(nv); nw = sqrt(nw);
        reissner_se3_ad(u, M);
        reissner_mat6_vec(M, w, b1);
        reissner_se3_bracket(u, w, b2);
        reissner_se3_hat(u, Hu);
        reissner_se3_hat(w, Hw);
        double C[16];
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double acc = 0;
                for (int m = 0; m < 4; m++)
                    acc += Hu[4 * i + m] * Hw[4 * m + j] - Hw[4 * i + m] * Hu[4 * m + j];
                C[4 * i + j] = acc;
            }
        reissner_se3_vee(C, b3);
        for (int i = 0; i < 6; i++) {
            ck_assert_close(b1[i], b2[i], 4 * EPS * nu * nw);
            ck_assert_close(b3[i], b2[i], 4 * EPS * nu * nw);
        }
        reissner_se3_bracket(w, u, b3);
        for (int i = 0; i < 6; i++) ck_assert_close(b3[i], -b2[i], 2 * EPS * nu * nw);
        /* Jacobi */
        double x1[6], x2[6], x3[6], t[6];
        reissner_se3_bracket(v, w, t);
        reissner_se3_bracket(u, t, x1);
        reissner_se3_bracket(w, u, t);
        reissner_se3_bracket(v, t, x2);
        reissner_se3_bracket(u, v, t);
        reissner_se3_bracket(w, t, x3);
        for (int i = 0; i < 6; i++)
            ck_assert_close(x1[i] + x2[i] + x3[i], 0.0, 12 * EPS * nu * nv * nw);
        /* adᵀ */
        double a1[6];
        reissner_se3_adT(u, w, a1);
        for (int i = 0; i < 6; i++) {
            double acc = 0;
            for (int m = 0; m < 6; m++) acc += M[6 * m + i] * w[m];
            ck_assert_close(a1[i], acc, 4 * EPS * nu * nw);
        }
        double l = 0, r = 0;
        reissner_se3_bracket(u, v, t);
        for (int i = 0; i < 6; i++) {
            l += a1[i] * v[i];
            r += w[i] * t[i];
        }
        ck_assert_close(l, r, 24 * EPS * nu * nv * nw);
        /* ad matrix layout: [[â, 0], [b̂, â]]. */
        double S[9], Sb[9];
        reissner_skew(u, S);
        reissner_skew(u + 3, Sb);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                ck_assert(M[6 * i + j] == S[3 * i + j] && M[6 * (3 + i) + 3 + j] == S[3 * i + j]);
                ck_assert(M[6 * (3 + i) + j] == Sb[3 * i + j] && M[6 * i + 3 + j] == 0.0);
            }
    }
}
END_TEST

START_TEST(se3_Ad_identities)
{
    /* Ad_{exp u} = exp(ad_u) (long-double exponential of the 6x6 ad matrix): per block relative
     * to the reference block, entries of R and skew(r)R carry ≤ 6 eps of R plus the product:
     * 12 eps.  Ad of a product = product of Ads (G1 G2 formed here; both sides in double, each
     * ~6 eps of |Ad|, times |Ad| ≤ 1 + |r|): 24 eps of max(1, |r|)². */
    unsigned long long s = 141;
    double worst = 0;
    for (int k = 0; k < NANGLES; k += STRIDE) {
        double u[6], G[16], Ad[36];
        ld R[36];
        make_u(&s, ANGLES[k], 3.0, u);
        reissner_se3_exp(u, G);
        reissner_se3_Ad(G, Ad);
        ref_exp_ad(u, R);
        double e = mat6_err(Ad, R);
        ck_assert_msg(e <= 12, "theta %g: Ad vs exp(ad) %g eps", ANGLES[k], e);
        worst = fmax(worst, e);
    }
    note("Ad_exp(u) vs exp(ad_u)", worst);
    for (int it = 0; it < 100; it++) {
        double u1[6], u2[6], G1[16], G2[16], G12[16], A1[36], A2[36], A12[36], P[36];
        make_u(&s, tu_rand(&s, 0, 6), tu_rand(&s, 0, 5), u1);
        make_u(&s, tu_rand(&s, 0, 6), tu_rand(&s, 0, 5), u2);
        reissner_se3_exp(u1, G1);
        reissner_se3_exp(u2, G2);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double acc = 0;
                for (int m = 0; m < 4; m++) acc += G1[4 * i + m] * G2[4 * m + j];
                G12[4 * i + j] = acc;
            }
        reissner_se3_Ad(G1, A1);
        reissner_se3_Ad(G2, A2);
        reissner_se3_Ad(G12, A12);
        reissner_mat6_mul(A1, A2, P);
        double sc = 1 + norm3(u1 + 3) + norm3(u2 + 3);
        for (int i = 0; i < 36; i++) ck_assert_close(P[i], A12[i], 24 * EPS * sc * sc);
    }
}
END_TEST

START_TEST(se3_mat6_helpers)
{
    /* y = M x and C = A B against long-double sums: 6 products of O(1) numbers, ≤ 6 eps·|.|. */
    unsigned long long s = 151;
    double A[36], B[36], C[36], x[6], y[6];
    for (int i = 0; i < 36; i++) {
        A[i] = tu_rand(&s, -1, 1);
        B[i] = tu_rand(&s, -1, 1);
    }
    for (int i = 0; i < 6; i++) x[i] = tu_rand(&s, -1, 1);
    reissner_mat6_vec(A, x, y);
    reissner_mat6_mul(A, B, C);
    for (int i = 0; i < 6; i++) {
        ld acc = 0;
        for (int j = 0; j < 6; j++) acc += (ld)A[6 * i + j] * x[j];
        ck_assert_close(y[i], (double)acc, 6 * EPS);
        for (int j = 0; j < 6; j++) {
            ld c = 0;
            for (int m = 0; m < 6; m++) c += (ld)A[6 * i + m] * B[6 * m + j];
            ck_assert_close(C[6 * i + j], (double)c, 6 * EPS);
        }
    }
}
END_TEST

Suite *se3_suite(void)
{
    Suite *s = suite_create("se3");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 30);
    tcase_add_test(tc, se3_coefficient_reference);
    tcase_add_test(tc, se3_coefficients);
    tcase_add_test(tc, se3_skew_hat);
    tcase_add_test(tc, se3_exp_reference);
    tcase_add_test(tc, se3_left_jacobian);
    tcase_add_test(tc, se3_log_of_exp);
    tcase_add_test(tc, se3_exp_of_log);
    tcase_add_test(tc, se3_log_at_pi);
    tcase_add_test(tc, se3_dexp_series);
    tcase_add_test(tc, se3_dexp_defining_identity);
    tcase_add_test(tc, se3_dexp_pos_relations);
    tcase_add_test(tc, se3_dexp_inverse);
    tcase_add_test(tc, se3_dexp_deriv_reference);
    tcase_add_test(tc, se3_dexp_deriv_fd);
    tcase_add_test(tc, se3_switch_sweeps);
    tcase_add_test(tc, se3_ad_identities);
    tcase_add_test(tc, se3_Ad_identities);
    tcase_add_test(tc, se3_mat6_helpers);
    suite_add_tcase(s, tc);
    return s;
}

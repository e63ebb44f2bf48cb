/* Tests of the exact one-step resonator map (D8; MATH §6, "Resonators" and "Holds").
 *
 * Every test compares with a truth computed independently of libreissner/src/resonator.c:
 *  - GSL's matrix exponential of the Van Loan augmented matrix (3x3 ZOH, 4x4 FOH);
 *  - a long-double Taylor series with scaling and squaring of the same augmented matrix;
 *  - long-double closed forms (eigenvalue formulas for well-separated real roots, the critical
 *    closed forms for σ = ω, the free mass for ω = 0), and analytic impulse/step/ramp responses;
 *  - invariants: det Φ = e^{−2σh} (Liouville), FOH with g0 = g1 equals ZOH, energy for σ = 0.
 *
 * Coefficients are compared in the balanced, step-scaled coordinates X = (p·x, h·ẋ) with
 * p = max(ωh, 1), τ = t/h, in which  dX/dτ = [[0, p], [−w/p, −2u]] X + (0, h²g),  u = σh,
 * w = (ωh)².  Unless σh ≫ 1 every block (Φ, γ0, γ1) is O(1) there, and "relative to the block"
 * is the natural accuracy of a matrix exponential; the stiff and critical tests are entrywise.
 *
 * Under valgrind (REISSNER_QUICK=1) long double is emulated with double precision, which weakens
 * the long-double truths (and the implementation's guard digits): tolerances that rely on long
 * double are widened by qf() = 2000, and the long loops are shortened. */
#include <complex.h>
#include <string.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_mode.h>
#include "testutil.h"
#include "reissner/resonator.h"
#include "internal.h"

#define PI_D 3.14159265358979323846

typedef long double ld;

/* Tolerance factor for the tests that rely on long double (1 normally, ~2000 under valgrind,
 * where long double is 53-bit: eps 1.1e-16 instead of 5.4e-20). */
static double qf(void) { return tu_quick() ? 2000.0 : 1.0; }

/* ---------------------------------------------------------------------------------------- */
/* Scaled coefficient vector: c[0..3] = Φ̃ (row-major), c[4..5] = γ̃0, c[6..7] = γ̃1.        */

static double bal_p(double omega, double h) { return fmax(omega * h, 1.0); }

/* The implementation's coefficients, converted to the balanced coordinates. */
static void design_scaled(double omega, double sigma, double h, reissner_hold hold, ld c[8])
{
    reissner_resonator r;
    char err[REISSNER_ERRLEN];
    ld p = bal_p(omega, h), hl = h;
    ck_assert_msg(reissner_resonator_design(omega, sigma, h, hold, &r, err) == REISSNER_OK, "%s",
                  err);
    c[0] = r.phi[0];
    c[1] = (ld)r.phi[1] * p / hl;
    c[2] = (ld)r.phi[2] * hl / p;
    c[3] = r.phi[3];
    c[4] = (ld)r.g0[0] * p / (hl * hl);
    c[5] = (ld)r.g0[1] / hl;
    c[6] = (ld)r.g1[0] * p / (hl * hl);
    c[7] = (ld)r.g1[1] / hl;
}

/* Van Loan augmented matrix (4x4, row-major) in balanced coordinates:
 * [[M, e2, 0], [0, 0, 1], [0, 0, 0]]; its exponential is [[Φ̃, φ1(M)e2, φ2(M)e2], [0, 1, 1], [0, 0, 1]]
 * (Van Loan 1978), so ZOH γ̃0 = φ1 e2, FOH γ̃1 = φ2 e2, FOH γ̃0 = (φ1 − φ2) e2. */
static void vanloan(double omega, double sigma, double h, int n, ld *A)
{
    ld p = bal_p(omega, h), u = (ld)sigma * h, wh = (ld)omega * h;
    memset(A, 0, sizeof(ld) * n * n);
    A[0 * n + 1] = p;
    A[1 * n + 0] = -(wh * wh) / p;
    A[1 * n + 1] = -2 * u;
    A[1 * n + 2] = 1;
    if (n == 4) A[2 * n + 3] = 1;
}

static void from_aug(const ld *E, int n, reissner_hold hold, ld c[8])
{
    c[0] = E[0];
    c[1] = E[1];
    c[2] = E[n];
    c[3] = E[n + 1];
    if (hold == REISSNER_HOLD_ZOH) {
        c[4] = E[2];
        c[5] = E[n + 2];
        c[6] = c[7] = 0;
    } else {
        c[6] = E[3];
        c[7] = E[n + 3];
        c[4] = E[2] - E[3];
        c[5] = E[n + 2] - E[n + 3];
    }
}

/* Truth 1: GSL's exponential (scaling and squaring + Taylor, GSL_PREC_DOUBLE). */
static void truth_gsl(double omega, double sigma, double h, reissner_hold hold, ld c[8])
{
    int n = hold == REISSNER_HOLD_ZOH ? 3 : 4, i;
    ld A[16], E[16];
    gsl_matrix *ga = gsl_matrix_alloc(n, n), *ge = gsl_matrix_alloc(n, n);
    vanloan(omega, sigma, h, n, A);
    for (i = 0; i < n * n; i++) ga->data[(i / n) * ga->tda + i % n] = (double)A[i];
    ck_assert_int_eq(gsl_linalg_exponential_ss(ga, ge, GSL_PREC_DOUBLE), 0);
    for (i = 0; i < n * n; i++) E[i] = ge->data[(i / n) * ge->tda + i % n];
    from_aug(E, n, hold, c);
    gsl_matrix_free(ga);
    gsl_matrix_free(ge);
}

/* Truth 2: long-double Taylor series of the 4x4 augmented matrix, scaled to norm ≤ 1/4 and
 * squared back (30 terms: truncation < 0.25^30/30! ≈ 1e-51). */
static void ld_expm4(const ld *A, ld *E)
{
    ld B[16], T[16], R[16], nrm = 0, sc = 1;
    int s = 0, i, j, k, m;
    for (i = 0; i < 4; i++) {
        ld row = 0;
        for (j = 0; j < 4; j++) row += fabsl(A[4 * i + j]);
        if (row > nrm) nrm = row;
    }
    while (nrm / sc > 0.25L) {
        sc *= 2;
        s++;
    }
    for (i = 0; i < 16; i++) {
        B[i] = A[i] / sc;
        E[i] = T[i] = (i % 5 == 0);
    }
    for (m = 1; m <= 30; m++) {
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) {
                ld acc = 0;
                for (k = 0; k < 4; k++) acc += T[4 * i + k] * B[4 * k + j];
                R[4 * i + j] = acc / m;
            }
        for (i = 0; i < 16; i++) {
            T[i] = R[i];
            E[i] += T[i];
        }
    }
    while (s-- > 0) {
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) {
                ld acc = 0;
                for (k = 0; k < 4; k++) acc += E[4 * i + k] * E[4 * k + j];
                R[4 * i + j] = acc;
            }
        memcpy(E, R, sizeof R);
    }
}

static void truth_taylor(double omega, double sigma, double h, reissner_hold hold, ld c[8])
{
    ld A[16], E[16];
    vanloan(omega, sigma, h, 4, A);
    ld_expm4(A, E);
    from_aug(E, 4, hold, c);
}

/* Truth 3: closed forms for distinct real eigenvalues, in long double, for σ ≥ 2ω (well
 * separated: a − b ≥ √3·σh).  λ1 = −ω²/(σ + √(σ²−ω²)) (the cancellation-free root),
 * λ2 = −σ − √(σ²−ω²); with a, b = λ1 h, λ2 h every coefficient is a divided difference
 * (f(a) − f(b))/(a − b) of f = exp, x·exp, φ1 = (eˣ−1)/x, φ2 = (eˣ−1−x)/x², ψ = φ1 − φ2 and
 * xψ = eˣ − φ1, f evaluated by its Taylor series for |x| < 1/2 (60 terms) and by the closed form
 * otherwise (which then loses at most a factor ~10).  The separation keeps the differences
 * free of cancellation except where the coefficient itself crosses zero. */
static ld t_fun(int which, ld x)
{
    if (fabsl(x) < 0.5L) {
        /* Σ c_k x^k with c_k = 1/(k+1)!, 1/(k+2)!, (k+1)/(k+2)!, k/(k+1)! (xψ) */
        ld s = 0, xk = 1, fk1 = 1, fk2 = 2; /* (k+1)!, (k+2)! */
        int k;
        for (k = 0; k < 60; k++) {
            ld ck = which == 0 ? 1 / fk1 : which == 1 ? 1 / fk2 : which == 2 ? (k + 1) / fk2
                                                                                  : k / fk1;
            s += ck * xk;
            xk *= x;
            fk1 *= k + 2;
            fk2 *= k + 3;
        }
        return s;
    }
    switch (which) {
    case 0: return (expl(x) - 1) / x;
    case 1: return (expl(x) - 1 - x) / (x * x);
    case 2: return ((x - 1) * expl(x) + 1) / (x * x);
    default: return ((x - 1) * expl(x) + 1) / x;
    }
}

static void truth_real(double omega, double sigma, double h, reissner_hold hold, ld c[8])
{
    ld s = sigma, o = omega, hl = h, p = bal_p(omega, h);
    ld rt = sqrtl((s - o) * (s + o));
    ld a = -(o * o) / (s + rt) * hl, b = (-s - rt) * hl, d = a - b;
    ld w = (o * hl) * (o * hl);
    ld ea = expl(a), eb = expl(b);
    ld be = (ea - eb) / d;               /* e[a,b] */
    ld xe = (a * ea - b * eb) / d;       /* (x eˣ)[a,b] = Φ̃11 */
    ld f[4];
    int j;
    for (j = 0; j < 4; j++) f[j] = (t_fun(j, a) - t_fun(j, b)) / d;
    c[0] = (a * eb - b * ea) / d;        /* α: e^M = α I + e[a,b] M */
    c[1] = be * p;
    c[2] = -w * be / p;
    c[3] = xe;
    if (hold == REISSNER_HOLD_ZOH) {
        c[4] = f[0] * p;
        c[5] = be;
        c[6] = c[7] = 0;
    } else {
        c[4] = f[2] * p;
        c[5] = f[3];
        c[6] = f[1] * p;
        c[7] = f[0];
    }
}

/* Truth 4: critical damping σ = ω: e^{M} = e^{−u}[(1 + u) I + M] and the divided differences at
 * the double root −u are derivatives: φ1'(x) = ∫₀¹ s e^{xs} ds, φ2'(x) = ∫₀¹ s(1−s) e^{xs} ds,
 * in closed form for x = −u (valid for u ≥ 1; all terms have one sign there up to e^{−u}). */
static void truth_critical(double omega, double h, reissner_hold hold, ld c[8])
{
    ld u = (ld)omega * h, p = bal_p(omega, h), eu = expl(-u);
    ld be = eu, al = eu * (1 + u);
    ld d1 = (1 - (1 + u) * eu) / (u * u);                         /* ∫ s e^{−us} */
    ld d2 = ((u - 2) + (u + 2) * eu) / (u * u * u);               /* ∫ s(1−s) e^{−us} */
    c[0] = al;
    c[1] = be * p;
    c[2] = -u * u * be / p;
    c[3] = al - 2 * u * be;
    if (hold == REISSNER_HOLD_ZOH) {
        c[4] = d1 * p;
        c[5] = be;
        c[6] = c[7] = 0;
    } else {
        c[6] = d2 * p;
        c[7] = d1;
        c[4] = (d1 - d2) * p;
        c[5] = be - d1;
    }
}

/* Compare every coefficient: |c − t| ≤ rtol·max(|c|, |t|, floor·scale(block), afloor), the block
 * scale being the largest magnitude in Φ̃, γ̃0 or γ̃1 of the truth.  floor = 1 is normwise accuracy
 * of the block; floor ≪ 1 demands entrywise relative accuracy down to that fraction of the block.
 * afloor is an absolute floor: 1 for the normwise accuracy of the whole augmented exponential
 * (whose norm is ≥ 1), otherwise 1e-290 (below that double is subnormal or underflows to 0 while
 * a long-double truth is still representable). */
#define AFLOOR 1e-290
static void compare(const ld *c, const ld *t, double rtol, double floor_, double afloor,
                    const char *what, double omega, double sigma, double h, int hold)
{
    static const int blk[8] = {0, 0, 0, 0, 1, 1, 2, 2};
    ld sc[3] = {0, 0, 0};
    int i;
    for (i = 0; i < 8; i++)
        if (fabsl(t[i]) > sc[blk[i]]) sc[blk[i]] = fabsl(t[i]);
    for (i = 0; i < 8; i++) {
        ld m = fmaxl(fmaxl(fmaxl(fabsl(c[i]), fabsl(t[i])), floor_ * sc[blk[i]]), afloor);
        ld e = fabsl(c[i] - t[i]);
        ck_assert_msg(e <= rtol * m && isfinite((double)c[i]),
                      "%s: omega=%.17g sigma=%.17g h=%.17g hold=%d coef %d: got %.17Lg truth "
                      "%.17Lg (err %.3Lg > %.3g of %.3Lg)",
                      what, omega, sigma, h, hold, i, c[i], t[i], e, rtol, m);
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Coefficients against GSL's Van Loan exponential over random (ω, σ, h) with ωh, σh ≤ 20.
 * Tolerance 1e-12 relative to max(|entry|, 1): GSL_PREC_DOUBLE scaling and squaring of a matrix
 * of norm ≤ 40 (≤ 8 squarings) is accurate to a few 1e-15 of the norm of the augmented
 * exponential (≥ 1, its identity part); the implementation is better than that (measured ≤ 2 ulp
 * against 50-digit references), so this check is limited by GSL.  The entrywise checks follow. */
START_TEST(coef_vs_gsl_random)
{
    unsigned long long seed = 0x9e3779b97f4a7c15ULL;
    int i, hold;
    int ncase = tu_quick() ? 300 : 3000;
    for (i = 0; i < ncase; i++) {
        double h = pow(10, tu_rand(&seed, -7, -1));
        double wh = pow(10, tu_rand(&seed, -6, log10(20.0)));
        double kind = tu_rand(&seed, 0, 1), uh;
        if (kind < 0.3)
            uh = pow(10, tu_rand(&seed, -6, log10(20.0)));
        else if (kind < 0.6)
            uh = wh * (1 + (tu_rand(&seed, 0, 1) < 0.5 ? -1 : 1) *
                               pow(10, tu_rand(&seed, -15, -1)));
        else if (kind < 0.8)
            uh = wh * tu_rand(&seed, 0, 2);
        else if (kind < 0.9)
            uh = 0;
        else {
            uh = tu_rand(&seed, 0, 20);
            wh = 0;
        }
        if (uh > 20) uh = 20;
        double omega = wh / h, sigma = uh / h;
        for (hold = 0; hold < 2; hold++) {
            ld c[8], t[8];
            design_scaled(omega, sigma, h, (reissner_hold)hold, c);
            truth_gsl(omega, sigma, h, (reissner_hold)hold, t);
            compare(c, t, 1e-12, 1.0, 1.0, "gsl", omega, sigma, h, hold);
        }
    }
}
END_TEST

/* Entrywise against the long-double Taylor truth at the listed extremes.  The truth is
 * normwise accurate to ~2^s·5e-20 (s ≤ 13 squarings here: ≤ 5e-16); entries are required to
 * 1e-13 relative down to 1e-3 of their block (below that, normwise 1e-16: such entries are
 * near a zero crossing, e.g. sin(3π) = O(ulp), where no entrywise truth is meaningful). */
START_TEST(coef_vs_taylor_extremes)
{
    const double h = 1.0 / 48000;
    static const double cases[][2] = {
        /* ωh, σh */
        {0.999 * PI_D, 0},    {3 * PI_D, 0},     {1e3, 0},       {1e-8, 0},    {0.3, 0},
        {0.999 * PI_D, 1e-3}, {3 * PI_D, 0.5},   {1e3, 1e-3},    {1e3, 3},     {1e-8, 1e-8},
        {0, 0},               {0, 1e-9},         {0, 0.5},       {0, 30},      {1e-6, 2},
        {1e-8, 1},            {0.5, 0.5},        {2, 2},         {30, 30},     {1e-8, 1e-8 * (1 + 1e-9)},
        {1, 1 + 1e-12},       {1, 1 - 1e-12},    {3, 3 * (1 + 1e-6)}, {10, 9.999}, {1, 50},
        {5, 50},              {50, 10},          {0.01, 0.005},  {20, 1e-6},   {7, 7 + 1e-14},
    };
    size_t i;
    int hold;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double omega = cases[i][0] / h, sigma = cases[i][1] / h;
        for (hold = 0; hold < 2; hold++) {
            ld c[8], t[8];
            design_scaled(omega, sigma, h, (reissner_hold)hold, c);
            truth_taylor(omega, sigma, h, (reissner_hold)hold, t);
            compare(c, t, 1e-13 * qf(), 1e-3, AFLOOR, "taylor", omega, sigma, h, hold);
        }
    }
}
END_TEST

/* Over-damped and stiff (σ ≫ ω, e^{−σh} underflows): every coefficient entrywise to 1e-13
 * relative (no floor but the subnormal one) against the real-eigenvalue closed forms in long
 * double.  None of these cases sits on a zero crossing of a coefficient. */
START_TEST(coef_overdamped)
{
    static const double cases[][3] = {
        /* ω, σ, h */
        {1e7, 1e9, 1.0 / 48000}, {1e3, 1e9, 1.0 / 48000}, {1e8, 1e12, 1.0 / 48000},
        {1e4, 1e5, 1.0 / 48000}, {1, 1e9, 1.0 / 48000},   {2000, 4001, 1.0 / 44100},
        {1, 2, 1},               {1, 3, 10},              {30, 1e5, 1e-3},
        {5e5, 1e9, 2e-5},        {1e9, 1e14, 1e-6},       {3, 7, 0.1},
        {1e5, 1e12, 1e-5}, /* u = 1e7, ωh = 1: slow root a = −5e-8 (FOH velocity weight ≈ 0) */
    };
    size_t i;
    int hold;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double omega = cases[i][0], sigma = cases[i][1], h = cases[i][2];
        for (hold = 0; hold < 2; hold++) {
            ld c[8], t[8];
            design_scaled(omega, sigma, h, (reissner_hold)hold, c);
            truth_real(omega, sigma, h, (reissner_hold)hold, t);
            compare(c, t, 1e-13 * qf(), 0, AFLOOR, "real", omega, sigma, h, hold);
        }
    }
}
END_TEST

/* σ = ω exactly against the critical closed forms (u = σh ≥ 1.5, where they do not cancel):
 * entrywise 1e-13 relative (subnormal floor only); includes the stiff u = 1e4 (e^{−u} = 0 in
 * double). */
START_TEST(coef_critical_exact)
{
    static const double us[] = {1.5, 2, 3.7, 10, 55, 300, 1e4};
    const double h = 1.0 / 48000;
    size_t i;
    int hold;
    for (i = 0; i < sizeof us / sizeof us[0]; i++) {
        double omega = us[i] / h;
        for (hold = 0; hold < 2; hold++) {
            ld c[8], t[8];
            design_scaled(omega, omega, h, (reissner_hold)hold, c);
            truth_critical(omega, h, (reissner_hold)hold, t);
            compare(c, t, 1e-13 * qf(), 0, AFLOOR, "critical", omega, omega, h, hold);
        }
    }
}
END_TEST

/* Heavy damping near σ = ω (u = σh ≥ 1000, |z| = |u² − w| ≪ u²: both roots near −u, e^{root} <
 * e^{−700} is negligible even next to the smallest weight ~1/u⁴): the weights reduce to the
 * rational parts of the φ-functions at the roots, in closed form without cancellation:
 *   Φ = 0,  ZOH γ̃0 = (p/w, 0),  FOH γ̃1 = (p(w − 2u)/w², 1/w),  FOH γ̃0 = (2pu/w², −1/w)
 * (from φ1 = (eˣ − 1)/x → −1/x, φ2 → −(1 + x)/x², with (1/x)[a,b] = −1/w, (1/x²)[a,b] = 2u/w²).
 * Entrywise to 1e-13 (with the subnormal floor for Φ). */
START_TEST(coef_heavy_near_critical)
{
    static const double us[] = {1e3, 1e4, 2e6, 1e8};
    static const double zs[] = {-1e4, -100, -2, -0.5, 0, 0.5, 2, 100, 1e4};
    const double h = 1.0 / 48000;
    size_t i, j;
    int hold;
    for (i = 0; i < sizeof us / sizeof us[0]; i++)
        for (j = 0; j < sizeof zs / sizeof zs[0]; j++) {
            ld u = us[i], w = u * u - zs[j], p, c[8], t[8];
            double sigma = us[i] / h, omega = (double)(sqrtl(w) / h);
            /* the realised (u, w) after rounding ω to double */
            w = ((ld)omega * h) * ((ld)omega * h);
            u = (ld)sigma * h;
            p = bal_p(omega, h);
            for (hold = 0; hold < 2; hold++) {
                design_scaled(omega, sigma, h, (reissner_hold)hold, c);
                t[0] = t[1] = t[2] = t[3] = 0;
                if (hold == REISSNER_HOLD_ZOH) {
                    t[4] = p / w;
                    t[5] = 0;
                    t[6] = t[7] = 0;
                } else {
                    t[4] = 2 * p * u / (w * w);
                    t[5] = -1 / w;
                    t[6] = p * (w - 2 * u) / (w * w);
                    t[7] = 1 / w;
                }
                compare(c, t, 1e-13 * qf(), 0, AFLOOR, "heavy", omega, sigma, h, hold);
            }
        }
}
END_TEST

/* Continuity across σ = ω: for σ = ω(1 ± 10^-k), k = 1..15, (a) every coefficient matches the
 * long-double Taylor truth to 1e-13 of its block (u ≤ 30, where that truth is accurate), and
 * (b) its distance to the σ = ω value shrinks with the perturbation: in the linear regime
 * |Δz| = 2u²·10^-k ≤ 1 it is ≤ 4(1 + u)²·10^-k of the block + 1e-15 (the coefficients are entire
 * in (u, z = u² − w) with |∂c/∂ln σ| ≲ (1 + u)² there).  A branch switch carrying an error would
 * show up as a floor far above 1e-15 at k = 15. */
START_TEST(critical_continuity)
{
    static const double whs[] = {1e-3, 0.5, 1, 2, 30, 300, 1e4};
    const double h = 1.0 / 48000;
    static const int blk[8] = {0, 0, 0, 0, 1, 1, 2, 2};
    size_t i;
    int k, sgn, hold, j;
    for (i = 0; i < sizeof whs / sizeof whs[0]; i++) {
        double omega = whs[i] / h, u = whs[i];
        for (hold = 0; hold < 2; hold++) {
            ld c0[8], sc[3] = {0, 0, 0};
            design_scaled(omega, omega, h, (reissner_hold)hold, c0);
            for (j = 0; j < 8; j++)
                if (fabsl(c0[j]) > sc[blk[j]]) sc[blk[j]] = fabsl(c0[j]);
            for (k = 1; k <= 15; k++)
                for (sgn = -1; sgn <= 1; sgn += 2) {
                    double del = pow(10, -k), sigma = omega * (1 + sgn * del);
                    ld c[8], t[8];
                    design_scaled(omega, sigma, h, (reissner_hold)hold, c);
                    if (u <= 30) {
                        truth_taylor(omega, sigma, h, (reissner_hold)hold, t);
                        compare(c, t, 1e-13 * qf(), 1.0, AFLOOR, "near-critical", omega, sigma, h,
                                hold);
                    }
                    if (2 * u * u * del > 1) continue;
                    for (j = 0; j < 8; j++) {
                        ld d = fabsl(c[j] - c0[j]);
                        ld bound = (4 * (1 + u) * (1 + u) * del + 1e-15 * qf()) * sc[blk[j]];
                        ck_assert_msg(d <= bound,
                                      "step at sigma = omega(1%+de-%d), u=%g hold %d coef %d: "
                                      "%.3Lg > %.3Lg",
                                      sgn, k, u, hold, j, d, bound);
                    }
                }
        }
    }
}
END_TEST

/* Identities: Φ does not depend on the hold (bitwise), and FOH with g0 = g1 is ZOH, γ0 + γ1 =
 * γ0(ZOH), to 3 ulp of the largest of the three (a constant input is the same function under
 * both holds; each weight is within ~1 ulp and the sum rounds once, but the FOH pair can cancel,
 * e.g. the velocity weights when e^{−σh} ≪ 1). */
START_TEST(coef_foh_sum_is_zoh)
{
    unsigned long long seed = 12345;
    int i, j;
    for (i = 0; i < 2000; i++) {
        double h = pow(10, tu_rand(&seed, -8, 0));
        double omega = pow(10, tu_rand(&seed, -6, 5)) / h;
        double sigma = tu_rand(&seed, 0, 1) < 0.2 ? 0 : pow(10, tu_rand(&seed, -6, 5)) / h;
        reissner_resonator z, f;
        ck_assert_int_eq(reissner_resonator_design(omega, sigma, h, REISSNER_HOLD_ZOH, &z, NULL),
                         REISSNER_OK);
        ck_assert_int_eq(reissner_resonator_design(omega, sigma, h, REISSNER_HOLD_FOH, &f, NULL),
                         REISSNER_OK);
        for (j = 0; j < 4; j++) ck_assert(z.phi[j] == f.phi[j]);
        ck_assert(z.g1[0] == 0 && z.g1[1] == 0);
        ck_assert(z.g0[1] == z.phi[1]); /* ∫₀ʰ k' = k(h): velocity weight = position of Φe2 */
        for (j = 0; j < 2; j++)
            ck_assert_rel(f.g0[j] + f.g1[j], z.g0[j], 6.7e-16, fmax(fabs(f.g0[j]), fabs(f.g1[j])));
    }
}
END_TEST

/* ---------------------------------------------------------------------------------------- */
/* Analytic responses.  Roots λ1,2 = −σ ± √(σ² − ω²) (complex allowed; critical: limit). */

typedef struct {
    double omega, sigma;
} osc;

/* impulse k(t), step s(t) = ∫k, ramp r(t) = ∫s and their derivatives, zero before t = 0. */
static void responses(osc o, ld t, ld *k, ld *kd, ld *s, ld *r)
{
    ld sg = o.sigma, om = o.omega;
    if (t <= 0) {
        *k = *kd = *s = *r = 0;
        return;
    }
    if (sg == om) { /* double root −σ */
        ld e = expl(-sg * t);
        *k = t * e;
        *kd = (1 - sg * t) * e;
        *s = (1 - (1 + sg * t) * e) / (sg * sg);
        *r = (t - 2 / sg + (t + 2 / sg) * e) / (sg * sg);
        return;
    }
    {
        long double complex rt = csqrtl((long double complex)(sg * sg - om * om));
        long double complex l1 = -sg + rt, l2 = -sg - rt, d = l1 - l2;
        long double complex e1 = cexpl(l1 * t), e2 = cexpl(l2 * t);
        *k = creall((e1 - e2) / d);
        *kd = creall((l1 * e1 - l2 * e2) / d);
        *s = creall(((e1 - 1) / l1 - (e2 - 1) / l2) / d);
        *r = creall(((e1 - 1 - l1 * t) / (l1 * l1) - (e2 - 1 - l2 * t) / (l2 * l2)) / d);
    }
}

static const osc test_osc[] = {
    {2 * PI_D * 440, 5},        /* under-damped string partial */
    {2 * PI_D * 3000, 2000},    /* strongly damped */
    {2 * PI_D * 1000, 2 * PI_D * 1000}, /* σ = ω exactly */
    {2000, 9000},               /* over-damped */
    {0.999 * PI_D * 48000, 3},  /* ωh = 0.999π */
    {3 * PI_D * 48000, 30},     /* ωh = 3π (aliased but exact at the samples) */
    {1e3 * 48000, 100},         /* ωh = 1e3 */
};

/* Impulse response: from (x, v) = (0, 1) with no input the state follows (k, k̇) exactly.
 * 2000 steps; tolerance 1e-12 of the response's scale, max(max_n |k(nh)|, 1/√(ω² + σ²)) (resp.
 * max(max|k̇|, 1)): the recursion adds O(n·eps) relative rounding to an exact map
 * (2000·1.1e-16 = 2.2e-13).  The floor matters for ωh = 3π, whose samples are all tiny. */
START_TEST(impulse_response)
{
    const double h = 1.0 / 48000;
    size_t i;
    int n;
    for (i = 0; i < sizeof test_osc / sizeof test_osc[0]; i++) {
        osc o = test_osc[i];
        reissner_resonator r;
        double x = 0, v = 1, kmax = 0, kdmax = 0;
        ld k, kd, s, rr;
        ck_assert_int_eq(reissner_resonator_design(o.omega, o.sigma, h, REISSNER_HOLD_ZOH, &r, NULL),
                         REISSNER_OK);
        for (n = 1; n <= 2000; n++) {
            responses(o, (ld)n * h, &k, &kd, &s, &rr);
            kmax = fmax(kmax, fabs((double)k));
            kdmax = fmax(kdmax, fabs((double)kd));
        }
        kmax = fmax(kmax, 1 / hypot(o.omega, o.sigma));
        kdmax = fmax(kdmax, 1);
        for (n = 1; n <= 2000; n++) {
            reissner_resonator_step(&r, &x, &v, 0, 0);
            responses(o, (ld)n * h, &k, &kd, &s, &rr);
            ck_assert_close(x, (double)k, 1e-12 * qf() * kmax);
            ck_assert_close(v, (double)kd, 1e-12 * qf() * kdmax);
        }
    }
}
END_TEST

/* ZOH reproduces a piecewise-constant input exactly: random held levels g_n (one per step),
 * truth = Σ_j (g_j − g_{j−1}) s(t − t_j) from rest.  1000 steps; tolerance 1e-11 of the scale
 * max(max|x|, max|g|/(ω² + σ²)) (resp. max(max|v|, max|g|/√(ω² + σ²))): the recursion's rounding
 * O(n·eps) (the superposition is evaluated in long double). */
START_TEST(zoh_piecewise_constant)
{
    const double h = 1.0 / 48000;
    enum { N = 1000 };
    static double g[N];
    size_t i;
    int n, j;
    unsigned long long seed = 99;
    for (n = 0; n < N; n++) g[n] = tu_rand(&seed, -1, 1);
    for (i = 0; i < sizeof test_osc / sizeof test_osc[0]; i++) {
        osc o = test_osc[i];
        reissner_resonator r;
        static double xt[N + 1], vt[N + 1];
        double x = 0, v = 0, xmax = 0, vmax = 0;
        ck_assert_int_eq(reissner_resonator_design(o.omega, o.sigma, h, REISSNER_HOLD_ZOH, &r, NULL),
                         REISSNER_OK);
        static ld sn[N + 1], kn[N + 1];
        for (n = 0; n <= N; n++) {
            ld kd, rr;
            responses(o, (ld)n * h, &kn[n], &kd, &sn[n], &rr);
        }
        for (n = 1; n <= N; n++) {
            ld X = 0, V = 0;
            for (j = 0; j < n; j++) {
                ld dg = g[j] - (j ? g[j - 1] : 0);
                X += dg * sn[n - j];
                V += dg * kn[n - j];
            }
            xt[n] = (double)X;
            vt[n] = (double)V;
            xmax = fmax(xmax, fabs(xt[n]));
            vmax = fmax(vmax, fabs(vt[n]));
        }
        xmax = fmax(xmax, 1 / (o.omega * o.omega + o.sigma * o.sigma));
        vmax = fmax(vmax, 1 / hypot(o.omega, o.sigma));
        for (n = 1; n <= N; n++) {
            reissner_resonator_step(&r, &x, &v, g[n - 1], 12345.0 /* ignored by ZOH */);
            ck_assert_close(x, xt[n], 1e-11 * qf() * xmax);
            ck_assert_close(v, vt[n], 1e-11 * qf() * vmax);
        }
    }
}
END_TEST

/* FOH reproduces a piecewise-linear input exactly: a triangle pulse g = r(t) − 2r(t − T) +
 * r(t − 2T) (kinks at sample times) followed by a ramp, truth = the same superposition of
 * analytic ramp responses.  Tolerance 1e-11 of the scale, as above.  ZOH on the same input must be
 * visibly wrong (it delays by half a sample): error > 1e-4 of max|x|. */
START_TEST(foh_piecewise_linear)
{
    const double h = 1.0 / 48000;
    enum { N = 600, T = 40 };
    /* g(t) = Σ_q c_q · (t − t_q)_+ with kinks at sample times. */
    static const int kq[] = {0, T, 2 * T, 300};
    static const double cq[] = {1, -2, 1, 0.5};
    size_t i;
    int n, q;
    for (i = 0; i < sizeof test_osc / sizeof test_osc[0]; i++) {
        osc o = test_osc[i];
        reissner_resonator rf, rz;
        double x = 0, v = 0, xz = 0, vz = 0, xmax = 0, vmax = 0, gmax = 0, zerr = 0;
        static double xt[N + 1], vt[N + 1], gs[N + 1];
        ck_assert_int_eq(reissner_resonator_design(o.omega, o.sigma, h, REISSNER_HOLD_FOH, &rf, NULL),
                         REISSNER_OK);
        ck_assert_int_eq(reissner_resonator_design(o.omega, o.sigma, h, REISSNER_HOLD_ZOH, &rz, NULL),
                         REISSNER_OK);
        for (n = 0; n <= N; n++) {
            ld X = 0, V = 0, G = 0;
            for (q = 0; q < 4; q++) {
                ld k, kd, s, rr, tt = (ld)(n - kq[q]) * h;
                responses(o, tt, &k, &kd, &s, &rr);
                X += cq[q] * rr;
                V += cq[q] * s;
                if (tt > 0) G += cq[q] * tt;
            }
            xt[n] = (double)X;
            vt[n] = (double)V;
            gs[n] = (double)G;
            xmax = fmax(xmax, fabs(xt[n]));
            vmax = fmax(vmax, fabs(vt[n]));
            gmax = fmax(gmax, fabs(gs[n]));
        }
        xmax = fmax(xmax, gmax / (o.omega * o.omega + o.sigma * o.sigma));
        vmax = fmax(vmax, gmax / hypot(o.omega, o.sigma));
        for (n = 1; n <= N; n++) {
            reissner_resonator_step(&rf, &x, &v, gs[n - 1], gs[n]);
            reissner_resonator_step(&rz, &xz, &vz, gs[n - 1], gs[n]);
            ck_assert_close(x, xt[n], 1e-11 * qf() * xmax);
            ck_assert_close(v, vt[n], 1e-11 * qf() * vmax);
            zerr = fmax(zerr, fabs(xz - xt[n]));
        }
        ck_assert_msg(zerr > 1e-4 * xmax, "ZOH unexpectedly exact on a ramp (osc %zu)", i);
    }
}
END_TEST

/* ---------------------------------------------------------------------------------------- */
/* σ = 0: the energy E = ½(v² + ω²x²) over 10^7 free steps.  The exact map conserves E; the
 * double coefficients are a rotation up to rounding (|det Φ − 1| ≤ 1 ulp of 1, asserted), and each
 * step rounds the state by ≤ 1 ulp, coherently from step to step when ωh is near a multiple of π
 * (Φ ≈ ±I).  So E may drift by at most ~n·(|det Φ − 1| + 2·1.1e-16) ≈ 3e-9: bound 1e-8 (measured
 * ≤ 1.2e-9, at ωh = 3π).  A dissipative or unstable discretisation would be off by O(1). */
START_TEST(undamped_energy)
{
    static const double whs[] = {0.3, 0.999 * PI_D, 3 * PI_D, 1e3, 1e-4};
    const double h = 1.0 / 48000;
    long nsteps = tu_quick() ? 100000 : 10000000, n;
    size_t i;
    for (i = 0; i < sizeof whs / sizeof whs[0]; i++) {
        double omega = whs[i] / h, x = 1.0 / omega, v = 0.3, e0, e1;
        ld det;
        reissner_resonator r;
        ck_assert_int_eq(reissner_resonator_design(omega, 0, h, REISSNER_HOLD_FOH, &r, NULL),
                         REISSNER_OK);
        det = (ld)r.phi[0] * r.phi[3] - (ld)r.phi[1] * r.phi[2];
        ck_assert_msg(fabsl(det - 1) <= 2.2e-16 * qf(), "det - 1 = %.3Lg", det - 1);
        e0 = 0.5 * (v * v + omega * omega * x * x);
        for (n = 0; n < nsteps; n++) reissner_resonator_step(&r, &x, &v, 0, 0);
        e1 = 0.5 * (v * v + omega * omega * x * x);
        ck_assert_msg(fabs(e1 / e0 - 1) <= 1e-8,
                      "omega h = %g: energy ratio - 1 = %.3g after %ld steps (det - 1 = %.3Lg)",
                      whs[i], e1 / e0 - 1, nsteps, det - 1);
    }
}
END_TEST

/* Stiff σ ≫ ω (σ = 1e9, ω = 1e7, h = 1/48000: e^{−σh} = 0): finite coefficients, and a unit
 * step held (ZOH) from rest settles on the static deflection 1/ω² (slow root −ω²/2σ = −5e4/s:
 * after 2000 steps e^{−2083} = 0), to 1e-13 relative; the velocity to 0 within 1e-13/ω²·(ω²/2σ). */
START_TEST(stiff_step)
{
    const double omega = 1e7, sigma = 1e9, h = 1.0 / 48000;
    reissner_resonator r;
    double x = 0, v = 0;
    int n, j;
    for (j = 0; j < 2; j++) {
        ck_assert_int_eq(reissner_resonator_design(omega, sigma, h, (reissner_hold)j, &r, NULL),
                         REISSNER_OK);
        for (n = 0; n < 4; n++) ck_assert(isfinite(r.phi[n]));
        ck_assert(isfinite(r.g0[0]) && isfinite(r.g0[1]) && isfinite(r.g1[0]) && isfinite(r.g1[1]));
    }
    ck_assert_int_eq(reissner_resonator_design(omega, sigma, h, REISSNER_HOLD_ZOH, &r, NULL),
                     REISSNER_OK);
    for (n = 0; n < 2000; n++) reissner_resonator_step(&r, &x, &v, 1, 1);
    ck_assert_rel(x, 1 / (omega * omega), 1e-13, 0);
    ck_assert_close(v, 0, 1e-13 / (omega * omega) * (omega * omega / (2 * sigma)));
}
END_TEST

/* ω = 0 (free mass).  σ = 0: Φ = [[1, h], [0, 1]] and the exact weights (h²/2, h) (ZOH),
 * FOH γ0 = (h²/3, h/2), γ1 = (h²/6, h/2), all to 1 ulp; a constant g over N steps gives
 * x = g t²/2, v = g t to 5n·eps relative after n steps (each step rounds a few times).  σ > 0:
 * v → g/(2σ) and x(t) = (g/2σ)(t − (1 − e^{−2σt})/(2σ)), against the closed form to the same
 * bound (at least 1e-13). */
/* y − (1 − e^{−y}) without cancellation (series for small y), so that the truth stays accurate
 * when long double is only double (valgrind). */
static ld ymem(ld y)
{
    if (y < 0.5L) {
        ld t = y * y / 2, s = 0;
        int k;
        for (k = 2; k < 40; k++) {
            s += t;
            t *= -y / (k + 1);
        }
        return s;
    }
    return y + expm1l(-y);
}

START_TEST(free_mass)
{
    const double h = 1.0 / 48000, g = 2.5;
    reissner_resonator z, f;
    double x = 0, v = 0;
    int n;
    ck_assert_int_eq(reissner_resonator_design(0, 0, h, REISSNER_HOLD_ZOH, &z, NULL), REISSNER_OK);
    ck_assert_int_eq(reissner_resonator_design(0, 0, h, REISSNER_HOLD_FOH, &f, NULL), REISSNER_OK);
    ck_assert_rel(z.phi[0], 1, 1.2e-16, 0);
    ck_assert_rel(z.phi[1], h, 1.2e-16, 0);
    ck_assert(z.phi[2] == 0);
    ck_assert_rel(z.phi[3], 1, 1.2e-16, 0);
    ck_assert_rel(z.g0[0], h * h / 2, 2.3e-16, 0);
    ck_assert_rel(z.g0[1], h, 1.2e-16, 0);
    ck_assert_rel(f.g0[0], h * h / 3, 2.3e-16, 0);
    ck_assert_rel(f.g0[1], h / 2, 1.2e-16, 0);
    ck_assert_rel(f.g1[0], h * h / 6, 2.3e-16, 0);
    ck_assert_rel(f.g1[1], h / 2, 1.2e-16, 0);
    for (n = 1; n <= 10000; n++) {
        double t = n * h;
        reissner_resonator_step(&z, &x, &v, g, g);
        ck_assert_rel(x, g * t * t / 2, fmax(1e-13, 5.6e-16 * n), 0);
        ck_assert_rel(v, g * t, fmax(1e-13, 5.6e-16 * n), 0);
    }
    {
        static const double sigmas[] = {1e-3, 1, 300, 1e5, 1e9};
        size_t i;
        for (i = 0; i < sizeof sigmas / sizeof sigmas[0]; i++) {
            double s = sigmas[i];
            long nn, nmax = (long)fmin(2e5, fmax(1e3, 20.0 / (2 * s * h)));
            x = v = 0;
            ck_assert_int_eq(reissner_resonator_design(0, s, h, REISSNER_HOLD_FOH, &f, NULL),
                             REISSNER_OK);
            for (nn = 1; nn <= nmax; nn++) {
                ld t = (ld)nn * h;
                ld y = 2 * s * t, em = -expm1l(-y); /* 1 − e^{−y} */
                reissner_resonator_step(&f, &x, &v, g, g);
                if (nn % 97 == 0 || nn == nmax) {
                    double tol = fmax(1e-13, 5.6e-16 * nn);
                    ck_assert_rel(v, (double)(g * em / (2 * s)), tol, 0);
                    ck_assert_rel(x, (double)(g / (4 * s * s) * ymem(y)), tol, 0);
                }
            }
            if (2 * s * nmax * h >= 20) ck_assert_rel(v, g / (2 * s), 1e-8, 0);
        }
    }
}
END_TEST

/* Stability over a random sweep including huge ωh and σh (1e-8 .. 1e8): the spectral radius of
 * the double matrix Φ, computed in long double from disc = ((Φ0 − Φ3)/2)² + Φ1Φ2 (which keeps
 * the sign of the discriminant), is ≤ 1 + 1e-15 (σ = 0: |eig| = 1 up to rounding of the
 * coefficients), and det Φ = e^{−2σh} (Liouville) to 1e-14 of |Φ0Φ3| + |Φ1Φ2| (or 1e-300 where
 * both underflow). */
START_TEST(stability_sweep)
{
    unsigned long long seed = 777;
    int i;
    int ncase = tu_quick() ? 2000 : 20000;
    for (i = 0; i < ncase; i++) {
        double h = pow(10, tu_rand(&seed, -6, 0));
        double wh = tu_rand(&seed, 0, 1) < 0.05 ? 0 : pow(10, tu_rand(&seed, -8, 8));
        double sel = tu_rand(&seed, 0, 1), uh;
        if (sel < 0.2)
            uh = 0;
        else if (sel < 0.4)
            uh = wh * (1 + tu_rand(&seed, -1e-6, 1e-6));
        else
            uh = pow(10, tu_rand(&seed, -8, 8));
        double omega = wh / h, sigma = uh / h;
        reissner_resonator r;
        char err[REISSNER_ERRLEN];
        ck_assert_msg(reissner_resonator_design(omega, sigma, h, REISSNER_HOLD_FOH, &r, err) ==
                          REISSNER_OK,
                      "%s", err);
        ld p0 = r.phi[0], p1 = r.phi[1], p2 = r.phi[2], p3 = r.phi[3];
        ld m = (p0 + p3) / 2, hd = (p0 - p3) / 2, disc = hd * hd + p1 * p2, rad;
        if (disc < 0)
            rad = sqrtl(m * m - disc);
        else
            rad = fabsl(m) + sqrtl(disc);
        ck_assert_msg(rad <= 1 + 1e-15, "omega h = %g, sigma h = %g: spectral radius - 1 = %.3Lg",
                      wh, uh, rad - 1);
        {
            ld det = p0 * p3 - p1 * p2, ref = expl(-2 * (ld)sigma * h);
            ld scale = fabsl(p0 * p3) + fabsl(p1 * p2);
            ck_assert_msg(fabsl(det - ref) <= 1e-14 * scale + 1e-300,
                          "omega h = %g, sigma h = %g: det = %.17Lg, e^-2u = %.17Lg", wh, uh, det,
                          ref);
        }
        ck_assert(isfinite(r.g0[0]) && isfinite(r.g0[1]) && isfinite(r.g1[0]) && isfinite(r.g1[1]));
    }
}
END_TEST

/* Extreme but valid arguments never give NaN: either OK with finite coefficients or REISSNER_ENUM
 * with a message. */
START_TEST(extreme_arguments)
{
    static const double vals[] = {0, 1e-300, 1e-10, 1, 1e10, 1e300};
    static const double hs[] = {1e-300, 1e-10, 1, 1e10, 1e300};
    size_t a, b, c;
    int hold;
    for (a = 0; a < 6; a++)
        for (b = 0; b < 6; b++)
            for (c = 0; c < 5; c++)
                for (hold = 0; hold < 2; hold++) {
                    reissner_resonator r;
                    char err[REISSNER_ERRLEN] = "";
                    reissner_status st = reissner_resonator_design(vals[a], vals[b], hs[c],
                                                                   (reissner_hold)hold, &r, err);
                    if (st == REISSNER_OK) {
                        int j;
                        for (j = 0; j < 4; j++) ck_assert(isfinite(r.phi[j]));
                        ck_assert(isfinite(r.g0[0]) && isfinite(r.g0[1]));
                        ck_assert(isfinite(r.g1[0]) && isfinite(r.g1[1]));
                    } else {
                        ck_assert_int_eq(st, REISSNER_ENUM);
                        ck_assert(strstr(err, "omega") != NULL);
                    }
                }
}
END_TEST

/* Bad arguments: REISSNER_EINVAL, a message naming the argument, its value and the range; the
 * output is left untouched; err = NULL is allowed. */
START_TEST(bad_arguments)
{
    static const struct {
        double omega, sigma, h;
        int hold;
        const char *name, *value;
    } cases[] = {
        {NAN, 1, 1e-3, 0, "omega", "nan"},      {-1, 1, 1e-3, 0, "omega", "-1"},
        {INFINITY, 1, 1e-3, 1, "omega", "inf"}, {1, NAN, 1e-3, 0, "sigma", "nan"},
        {1, -1, 1e-3, 1, "sigma", "-1"},        {1, -INFINITY, 1e-3, 0, "sigma", "-inf"},
        {1, 1, 0, 0, "h", "0"},                 {1, 1, -1e-3, 1, "h", "-0.001"},
        {1, 1, NAN, 0, "h", "nan"},             {1, 1, INFINITY, 0, "h", "inf"},
        {1, 1, 1e-3, 2, "hold", "2"},           {1, 1, 1e-3, -1, "hold", "-1"},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        reissner_resonator r;
        char err[REISSNER_ERRLEN] = "", want[64];
        memset(&r, 0x5a, sizeof r);
        ck_assert_int_eq(reissner_resonator_design(cases[i].omega, cases[i].sigma, cases[i].h,
                                                   (reissner_hold)cases[i].hold, &r, err),
                         REISSNER_EINVAL);
        snprintf(want, sizeof want, "%s = %s", cases[i].name, cases[i].value);
        ck_assert_msg(strstr(err, want) != NULL, "message '%s' lacks '%s'", err, want);
        ck_assert_msg(strstr(err, "must be") != NULL, "message '%s' lacks the range", err);
        ck_assert_msg(strstr(err, "resonator") != NULL, "message '%s' lacks the module", err);
        {
            reissner_resonator ref;
            memset(&ref, 0x5a, sizeof ref);
            ck_assert(memcmp(&r, &ref, sizeof r) == 0);
        }
        ck_assert_int_eq(reissner_resonator_design(cases[i].omega, cases[i].sigma, cases[i].h,
                                                   (reissner_hold)cases[i].hold, &r, NULL),
                         REISSNER_EINVAL);
    }
    {
        char err[REISSNER_ERRLEN] = "";
        ck_assert_int_eq(reissner_resonator_design(1, 1, 1e-3, REISSNER_HOLD_ZOH, NULL, err),
                         REISSNER_EINVAL);
        ck_assert(strstr(err, "r is NULL") != NULL);
    }
}
END_TEST


/* The polynomial-hold moments (D12, rs_resonator_moments) against independent truths:
 *  - Φ and the FOH/ZOH weights of reissner_resonator_design (its own closed forms and series):
 *    FOH γ0 = Γ0 − Γ1, γ1 = Γ1, ZOH γ0 = Γ0; relative to the block's size, 1e-12 over ωh ≤ 20
 *    (a few hundred ulp: the Taylor exponential squares up to 6 times);
 *  - ω = σ = 0: Γ_r = (h²/((r+1)(r+2)), h/(r+1)) exactly (to 1e-15);
 *  - Γ2, Γ3 of an undamped and a damped mode by 40-point Gauss–Legendre quadrature of the impulse
 *    response against (τ/h)^r (an entire integrand: the rule is exact to rounding), 1e-12. */
static void impulse_xv(double w, double sg, double t, double *x, double *v)
{
    /* response at time t to a unit impulse in ẋ: x = e^{−σt} sin(ωd t)/ωd, v = ẋ (underdamped) */
    double wd = sqrt(w * w - sg * sg), e = exp(-sg * t);
    *x = e * sin(wd * t) / wd;
    *v = e * (cos(wd * t) - sg * sin(wd * t) / wd);
}

START_TEST(moments_vs_design)
{
    unsigned seed = 12345;
    for (int it = 0; it < 400; it++) {
        seed = seed * 1103515245u + 12345u;
        double wh = 20.0 * (double)(seed >> 8) / (double)(1u << 24);
        seed = seed * 1103515245u + 12345u;
        double uh = (it % 4 == 0 ? 0.0 : 5.0 * (double)(seed >> 8) / (double)(1u << 24));
        const double h = 1.0 / 48000.0, w = wh / h, sg = uh / h;
        double phi[4], gam[4][2];
        char err[REISSNER_ERRLEN];
        ck_assert_int_eq(rs_resonator_moments(w, sg, h, phi, gam, err), REISSNER_OK);
        reissner_resonator f, z;
        ck_assert_int_eq(reissner_resonator_design(w, sg, h, REISSNER_HOLD_FOH, &f, err), 0);
        ck_assert_int_eq(reissner_resonator_design(w, sg, h, REISSNER_HOLD_ZOH, &z, err), 0);
        double pscale = fmax(fabs(f.phi[0]) + fabs(f.phi[1]) * w, 1.0);
        for (int i = 0; i < 4; i++) {
            const double sc = (i == 1 ? pscale / fmax(w, 1.0 / h) : i == 2 ? pscale * w : pscale);
            ck_assert_msg(fabs(phi[i] - f.phi[i]) <= 1e-12 * fmax(sc, fabs(f.phi[i])),
                          "phi[%d] %.17g vs %.17g (wh %g uh %g)", i, phi[i], f.phi[i], wh, uh);
        }
        for (int c = 0; c < 2; c++) {
            const double sc = fabs(z.g0[c]) + fabs(f.g0[c]) + fabs(f.g1[c]) + 1e-300;
            ck_assert_msg(fabs(gam[0][c] - gam[1][c] - f.g0[c]) <= 1e-12 * sc, "FOH g0[%d]", c);
            ck_assert_msg(fabs(gam[1][c] - f.g1[c]) <= 1e-12 * sc, "FOH g1[%d] wh %g", c, wh);
            ck_assert_msg(fabs(gam[0][c] - z.g0[c]) <= 1e-12 * sc, "ZOH g0[%d]", c);
        }
    }
}
END_TEST

START_TEST(moments_free_mass_and_quadrature)
{
    const double h = 1.0 / 96000.0;
    double phi[4], gam[4][2];
    char err[REISSNER_ERRLEN];
    ck_assert_int_eq(rs_resonator_moments(0, 0, h, phi, gam, err), REISSNER_OK);
    for (int r = 0; r < 4; r++) {
        ck_assert(fabs(gam[r][0] - h * h / ((r + 1.0) * (r + 2.0))) <= 1e-15 * h * h);
        ck_assert(fabs(gam[r][1] - h / (r + 1.0)) <= 1e-15 * h);
    }
    gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(40);
    const double cases[3][2] = {{2 * M_PI * 440, 0}, {2 * M_PI * 15000, 300}, {2 * M_PI * 4e4, 5e3}};
    for (int cse = 0; cse < 3; cse++) {
        const double w = cases[cse][0], sg = cases[cse][1];
        ck_assert_int_eq(rs_resonator_moments(w, sg, h, phi, gam, err), REISSNER_OK);
        for (int r = 2; r < 4; r++) {
            double qx = 0, qv = 0, sx = 0;
            for (size_t i = 0; i < 40; i++) {
                double tau, wt, x, v;
                gsl_integration_glfixed_point(0, h, i, &tau, &wt, gl);
                impulse_xv(w, sg, h - tau, &x, &v);
                qx += wt * x * pow(tau / h, r);
                qv += wt * v * pow(tau / h, r);
                sx += wt * fabs(x);
            }
            ck_assert_msg(fabs(gam[r][0] - qx) <= 1e-12 * sx, "x r=%d case %d: %.17g %.17g", r, cse,
                          gam[r][0], qx);
            ck_assert_msg(fabs(gam[r][1] - qv) <= 1e-12 * h, "v r=%d case %d", r, cse);
        }
    }
    gsl_integration_glfixed_table_free(gl);
    ck_assert_int_eq(rs_resonator_moments(-1, 0, h, phi, gam, err), REISSNER_EINVAL);
    ck_assert(strstr(err, "omega") != NULL);
}
END_TEST

Suite *resonator_suite(void)
{
    Suite *s = suite_create("resonator");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, coef_vs_gsl_random);
    tcase_add_test(tc, coef_vs_taylor_extremes);
    tcase_add_test(tc, coef_overdamped);
    tcase_add_test(tc, coef_critical_exact);
    tcase_add_test(tc, coef_heavy_near_critical);
    tcase_add_test(tc, critical_continuity);
    tcase_add_test(tc, coef_foh_sum_is_zoh);
    tcase_add_test(tc, impulse_response);
    tcase_add_test(tc, zoh_piecewise_constant);
    tcase_add_test(tc, foh_piecewise_linear);
    tcase_add_test(tc, undamped_energy);
    tcase_add_test(tc, stiff_step);
    tcase_add_test(tc, free_mass);
    tcase_add_test(tc, stability_sweep);
    tcase_add_test(tc, extreme_arguments);
    tcase_add_test(tc, bad_arguments);
    tcase_add_test(tc, moments_vs_design);
    tcase_add_test(tc, moments_free_mass_and_quadrature);
    suite_add_tcase(s, tc);
    return s;
}

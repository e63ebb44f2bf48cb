/* Tests of the jet (Taylor-truncated) operators (MATH §5, D1–D5, D7), each against an
 * independent truth:
 *  - the Taylor coefficients of the EXACT pointwise model (operators.h) along the polynomial path,
 *    extracted by Chebyshev interpolation in the amplitude (no jet code involved);
 *  - the explicit linear weak form (order 1), derived by hand in jets.h;
 *  - the scaling law (order-m inputs × c^m ⇒ order-n outputs × c^n);
 *  - the Volterra source structure "u_n := 0" (P_n = linear(u_n) + source);
 *  - MATH's hand-expanded D7 (R1, R2, R3 and the order-3 cross term), coded from the text.
 * REISSNER_VERBOSE=1 prints the measured accuracy figures and the timing. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <string.h>
#include <time.h>
#include "testutil.h"
#include "reissner/beam.h"
#include "reissner/jets.h"
#include "reissner/operators.h"
#include "reissner/se3.h"

#define PI 3.14159265358979323846
#define MAXD 12     /* dimension of the fitted vector functions */
#define MAXM 15     /* highest degree of the Chebyshev interpolant */
/* The truth of the Taylor-coefficient tests: Chebyshev interpolation of the exact operator along
 * the path, degree FIT_M on [−FIT_E0, FIT_E0] (e = 1 is the realistic amplitude).  Extracting
 * Taylor coefficients from real samples is ill-conditioned both ways: a wide interval aliases
 * the (entire, but slowly decaying: the e² u_2 term reaches degree 16 only at its 8th power)
 * coefficients above FIT_M into the low ones, a narrow one amplifies rounding by e0^−n.  Measured
 * worst error over all tests, relative to max(|coefficient block|, 1e-4 × the block's largest
 * coefficient over the orders), per order n = 0..5 (M = 15):
 *   e0 = 0.15: 4e-12 2e-12 7e-11 4e-8 9e-10 3e-7   (rounding-bound at n = 5)
 *   e0 = 0.25: 1e-11 3e-12 8e-11 1e-8 5e-10 4e-8   (chosen)
 *   e0 = 0.5 : 8e-9  4e-10 4e-9  3e-9 3e-8  >1e-7  (aliasing-bound)
 * and relative to the block's largest coefficient ≤ 5e-10 at e0 = 0.25.  Tolerance FIT_TOL =
 * 2e-7 on the first measure: 5× the worst measured, and far below any missing term (a wrong
 * factor in one term of the jets moves a coefficient by O(1) of itself). */
#define FIT_M 15
#define FIT_E0 0.25
#define FIT_TOL 2e-7
#define FIT_FLOOR 1e-4

static reissner_beam make_beam(double radius, double tension)
{
    reissner_beam_params p;
    reissner_beam_params_default(&p);
    p.radius = radius;
    p.tension = tension;
    reissner_beam b;
    ck_assert_int_eq(reissner_beam_init(&b, &p, NULL), 0);
    return b;
}

static void rand6(unsigned long long *s, double *v, double ra, double rb)
{
    for (int i = 0; i < 3; i++) v[i] = tu_rand(s, -ra, ra);
    for (int i = 3; i < 6; i++) v[i] = tu_rand(s, -rb, rb);
}

/* Random jets at realistic scales (steel string): rotations O(0.1), translations O(1e-3) m, X
 * derivatives by a wavenumber k ~ 10/m, time derivatives by ω ~ 1e3/s; each order m gets its own
 * random magnitude in [0.3, 1.5]. Orders above N and order 0 are left zero (order 0 is garbage
 * when poison != 0: it must not be read). */
static void rand_jetpoint(unsigned long long *s, int N, reissner_jetpoint *p, int poison)
{
    memset(p, 0, sizeof *p);
    const double k = 10, w = 1e3;
    for (int m = 1; m <= N; m++) {
        double g = tu_rand(s, 0.3, 1.5), ra = 0.1 * g, rb = 1e-3 * g;
        rand6(s, p->u.c[m], ra, rb);
        rand6(s, p->du.c[m], ra * k, rb * k);
        rand6(s, p->ddu.c[m], ra * k * k, rb * k * k);
        rand6(s, p->ut.c[m], ra * w, rb * w);
        rand6(s, p->utt.c[m], ra * w * w, rb * w * w);
    }
    if (poison) {
        reissner_jet6 *j[5] = {&p->u, &p->du, &p->ddu, &p->ut, &p->utt};
        for (int f = 0; f < 5; f++) rand6(s, j[f]->c[0], 1e3, 1e3);
    }
}

static void rand_load(unsigned long long *s, reissner_jetload *ld, int follower)
{
    for (int i = 0; i < 3; i++) {
        ld->f[i] = tu_rand(s, -300, 300); /* N/m: a 3 N hammer over 1 cm */
        ld->tau[i] = tu_rand(s, -0.3, 0.3);
    }
    ld->follower = follower;
}

/* The exact point and load on the path at amplitude e: u(e) = Σ_{m≥1} e^m u_m, load e (τ, f). */
static void path_point(const reissner_jetpoint *jp, int N, double e, reissner_point *p)
{
    memset(p, 0, sizeof *p);
    double em = 1;
    for (int m = 1; m <= N; m++) {
        em *= e;
        for (int i = 0; i < 6; i++) {
            p->u[i] += em * jp->u.c[m][i];
            p->du[i] += em * jp->du.c[m][i];
            p->ddu[i] += em * jp->ddu.c[m][i];
            p->ut[i] += em * jp->ut.c[m][i];
            p->utt[i] += em * jp->utt.c[m][i];
        }
    }
}

static void path_load(const reissner_jetload *jl, double e, reissner_load *l)
{
    for (int i = 0; i < 3; i++) {
        l->f[i] = e * jl->f[i];
        l->tau[i] = e * jl->tau[i];
    }
    l->follower = jl->follower;
}

/* What is evaluated exactly along the path. */
typedef struct {
    const reissner_beam *b;
    const reissner_jetpoint *jp;
    const reissner_jetload *jl; /* NULL: no load */
    int N;
    int what; /* 0: weak vectors (P, Q); 1: strong residual; 2: dexp_{-u} w, dexp_{-u}ᵀ w with
                 w = u̇; 3: Ṫ and (∂X dexp_{-u})ᵀ u̇; 4: the load wrench W */
} path_ctx;

static int path_dim(const path_ctx *c)
{
    return c->what == 1 || c->what == 4 ? 6 : 12;
}

static void path_eval(const path_ctx *c, double e, double *out)
{
    reissner_point p;
    reissner_load l;
    path_point(c->jp, c->N, e, &p);
    if (c->jl) path_load(c->jl, e, &l);
    const reissner_load *lp = c->jl ? &l : NULL;
    double D[36], Dd[36];
    switch (c->what) {
    case 0:
        reissner_exact_weak_vectors(c->b, &p, lp, out, out + 6);
        break;
    case 1:
        reissner_exact_strong_residual(c->b, &p, lp, out);
        break;
    case 2:
        reissner_se3_dexp_neg(p.u, D);
        reissner_mat6_vec(D, p.ut, out);
        for (int i = 0; i < 6; i++) {
            out[6 + i] = 0;
            for (int k = 0; k < 6; k++) out[6 + i] += D[6 * k + i] * p.ut[k];
        }
        break;
    case 4: {
        reissner_fields fl;
        reissner_exact_fields(c->b, &p, lp, &fl);
        memcpy(out, fl.W, 6 * sizeof(double));
        break;
    }
    default: {
        reissner_fields fl;
        reissner_exact_fields(c->b, &p, NULL, &fl);
        memcpy(out, fl.Tdot, 6 * sizeof(double));
        reissner_se3_dexp_neg_deriv(p.u, p.du, Dd);
        for (int i = 0; i < 6; i++) {
            out[6 + i] = 0;
            for (int k = 0; k < 6; k++) out[6 + i] += Dd[6 * k + i] * p.ut[k];
        }
    }
    }
}

/* Taylor coefficients c[n][i], n = 0..M, of the function along the path, by Chebyshev
 * interpolation of degree M on [−e0, e0] (M+1 Chebyshev points of the first kind), converted to
 * monomials.  Interpolation error: the aliased coefficients of degree > M, ~ |c_{M+1}| e0^{M+1−n};
 * rounding: ~ DBL_EPSILON max|f| · max|T_j coefficient| (≤ 2^{M−1}) / e0^n. */
static void cheb_fit(const path_ctx *c, int M, double e0, double coef[MAXM + 1][MAXD])
{
    int d = path_dim(c);
    double f[MAXM + 1][MAXD], a[MAXM + 1][MAXD];
    for (int k = 0; k <= M; k++) path_eval(c, e0 * cos(PI * (k + 0.5) / (M + 1)), f[k]);
    for (int j = 0; j <= M; j++)
        for (int i = 0; i < d; i++) {
            double s = 0;
            for (int k = 0; k <= M; k++) s += f[k][i] * cos(PI * j * (k + 0.5) / (M + 1));
            a[j][i] = s * (j ? 2.0 : 1.0) / (M + 1);
        }
    /* T_j monomial coefficients by T_{j+1} = 2x T_j − T_{j−1} */
    double T[MAXM + 1][MAXM + 1];
    memset(T, 0, sizeof T);
    T[0][0] = 1;
    if (M >= 1) T[1][1] = 1;
    for (int j = 1; j < M; j++)
        for (int m = 0; m <= j + 1; m++)
            T[j + 1][m] = (m ? 2 * T[j][m - 1] : 0) - T[j - 1][m];
    for (int m = 0; m <= M; m++) {
        double sc = pow(e0, -m);
        for (int i = 0; i < d; i++) {
            double s = 0;
            for (int j = m; j <= M; j++) s += a[j][i] * T[j][m];
            coef[m][i] = s * sc;
        }
    }
}

/* Max |x| over block [i0, i0+3) of coefficient rows 0..N. */
static double blk_max(const double *x)
{
    return fmax(fabs(x[0]), fmax(fabs(x[1]), fabs(x[2])));
}

/* Compare a jet (rows c[n][0..d)) against fitted coefficients, per order n and per 3-block
 * (a block has one physical unit): the error is measured relative to
 * s = max(|jet block at order n|, floor × S_blk), S_blk the block's largest coefficient over the
 * orders 0..N; returns the worst error / s. */
static double compare_fit(int N, int d, const double (*jet)[6], const double (*jet2)[6],
                          double fit[MAXM + 1][MAXD], double floor_)
{
    double worst = 0;
    for (int bk = 0; bk < d; bk += 3) {
        double S = 0;
        for (int n = 0; n <= N; n++) {
            const double *x = bk < 6 ? jet[n] + bk : jet2[n] + bk - 6;
            S = fmax(S, blk_max(x));
        }
        for (int n = 0; n <= N; n++) {
            const double *x = bk < 6 ? jet[n] + bk : jet2[n] + bk - 6;
            double s = fmax(blk_max(x), floor_ * S);
            if (s == 0) continue;
            for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(x[i] - fit[n][bk + i]) / s);
        }
    }
    return worst;
}

/* 1. Taylor coefficients of the jet operators (weak vectors P, Q and the strong residual) equal
 * those of the exact operators along the path, N = 1..5, two beams (steel string 0.5 mm / 70 N
 * and 2 mm / 900 N), dead, follower and no load, order-0 input coefficients poisoned (they must
 * not be read).  Truth and tolerance: FIT_* above. */
START_TEST(jets_taylor_vs_exact)
{
    reissner_beam bs[2] = {make_beam(0.5e-3, 70), make_beam(2e-3, 900)};
    unsigned long long seed = 2024;
    double worst_all[3] = {0};
    for (int ib = 0; ib < 2; ib++)
        for (int N = 1; N <= REISSNER_JET_MAX; N++)
            for (int lk = 0; lk < 3; lk++) /* 0 dead, 1 follower, 2 none */
                for (int trial = 0; trial < 2; trial++) {
                    reissner_jetpoint jp;
                    reissner_jetload jl;
                    rand_jetpoint(&seed, N, &jp, 1);
                    rand_load(&seed, &jl, lk == 1);
                    path_ctx c = {&bs[ib], &jp, lk == 2 ? NULL : &jl, N, 0};
                    double fit[MAXM + 1][MAXD];
                    reissner_jet6 P, Q, R;
                    reissner_jet_weak_vectors(&bs[ib], N, &jp, c.jl, &P, &Q);
                    cheb_fit(&c, FIT_M, FIT_E0, fit);
                    double w = compare_fit(N, 12, (const double(*)[6])P.c,
                                           (const double(*)[6])Q.c, fit, FIT_FLOOR);
                    ck_assert_msg(w <= FIT_TOL, "weak: beam %d N %d load %d: rel err %.3g", ib, N,
                                  lk, w);
                    worst_all[0] = fmax(worst_all[0], w);
                    c.what = 1;
                    reissner_jet_strong_residual(&bs[ib], N, &jp, c.jl, &R);
                    cheb_fit(&c, FIT_M, FIT_E0, fit);
                    w = compare_fit(N, 6, (const double(*)[6])R.c, NULL, fit, FIT_FLOOR);
                    ck_assert_msg(w <= FIT_TOL, "strong: beam %d N %d load %d: rel err %.3g", ib,
                                  N, lk, w);
                    worst_all[1] = fmax(worst_all[1], w);
                }
    if (tu_verbose())
        fprintf(stderr, "jets_taylor_vs_exact: worst rel err weak %.3g, strong %.3g\n",
                worst_all[0], worst_all[1]);
}
END_TEST

/* The elementary series against the exact closed forms of se3.c along the path: T = dexp_{-u} u̇,
 * dexp_{-u}ᵀ u̇ (D1, D2), Ṫ (tangent with du = u̇, dw = ü) and (∂X dexp_{-u})ᵀ u̇ (tangent with
 * du = u′), plus the dead-load wrench (Rᵀτ, Rᵀf).  Same fit and tolerance as above. */
START_TEST(jets_series_vs_exact)
{
    reissner_beam b = make_beam(0.5e-3, 70);
    unsigned long long seed = 77;
    double worst = 0;
    for (int N = 1; N <= REISSNER_JET_MAX; N++)
        for (int trial = 0; trial < 3; trial++) {
            reissner_jetpoint jp;
            rand_jetpoint(&seed, N, &jp, 0);
            double fit[MAXM + 1][MAXD];
            reissner_jet6 A, B, Td, S, X;
            path_ctx c = {&b, &jp, NULL, N, 2};
            reissner_jet6_dexp_neg(N, &jp.u, &jp.ut, &A);
            reissner_jet6_dexp_neg_T(N, &jp.u, &jp.ut, &B);
            cheb_fit(&c, FIT_M, FIT_E0, fit);
            double w = compare_fit(N, 12, (const double(*)[6])A.c, (const double(*)[6])B.c,
                                   fit, FIT_FLOOR);
            ck_assert_msg(w <= FIT_TOL, "dexp: N %d rel err %.3g", N, w);
            worst = fmax(worst, w);
            c.what = 3;
            reissner_jet6_dexp_neg_tangent(N, &jp.u, &jp.ut, &jp.ut, &jp.utt, &X, &Td);
            reissner_jet6_dexp_neg_T_tangent(N, &jp.u, &jp.du, &jp.ut, NULL, &X, &S);
            cheb_fit(&c, FIT_M, FIT_E0, fit);
            w = compare_fit(N, 12, (const double(*)[6])Td.c, (const double(*)[6])S.c, fit,
                            FIT_FLOOR);
            ck_assert_msg(w <= FIT_TOL, "tangent: N %d rel err %.3g", N, w);
            worst = fmax(worst, w);
            /* the tangent's value is the plain series */
            for (int n = 0; n <= N; n++)
                for (int i = 0; i < 6; i++) ck_assert_rel(X.c[n][i], B.c[n][i], 1e-15, 1e-300);
        }
    /* dead load: W = (Rᵀτ, Rᵀf) of the exact fields along the path, load e (τ, f) */
    for (int N = 1; N <= REISSNER_JET_MAX; N++) {
        reissner_jetpoint jp;
        reissner_jetload jl;
        rand_jetpoint(&seed, N, &jp, 1);
        rand_load(&seed, &jl, 0);
        reissner_jet6 W;
        reissner_jet_load_wrench(N, &jp.u, &jl, &W);
        path_ctx c = {&b, &jp, &jl, N, 4};
        double fit[MAXM + 1][MAXD];
        cheb_fit(&c, FIT_M, FIT_E0, fit);
        double w = compare_fit(N, 6, (const double(*)[6])W.c, NULL, fit, FIT_FLOOR);
        ck_assert_msg(w <= FIT_TOL, "load: N %d rel err %.3g", N, w);
        worst = fmax(worst, w);
    }
    if (tu_verbose()) fprintf(stderr, "jets_series_vs_exact: worst rel err %.3g\n", worst);
}
END_TEST

/* The explicit order-1 weak vectors (jets.h):
 *   P_1 = J ü + ad_{ξ0}ᵀ Σ ε1 + ad_{ε1}ᵀ Λ0 − W_1 − ½ ad_{u′}ᵀ Λ0,   Q_1 = Σ ε1 − ½ ad_uᵀ Λ0.
 * Derivation: F = J Ṫ − ad_Tᵀ JT − W + ad_Ξᵀ Λ has F_0 = ad_{ξ0}ᵀ Λ0 = 0 and
 * F_1 = J ü + ad_{ξ0}ᵀ Σ ε1 + ad_{ε1}ᵀ Λ0 − W_1; dexp_{-u}ᵀ = I − ½ ad_uᵀ + ..., so
 * (dexp_{-u}ᵀ F)_1 = F_1, ((∂X dexp_{-u})ᵀ Λ)_1 = −½ ad_{u′}ᵀ Λ0, Q_1 = Σ ε1 − ½ ad_uᵀ Λ0.
 * The −½ terms are a null Lagrangian (φ·ad_{u′}ᵀΛ0 + φ′·ad_uᵀΛ0 = ∂X(Λ0·[u, φ]), checked here
 * too), so the integrated weak form is the textbook φ·(Jü + ad_{ξ0}ᵀΣε1 + ad_{ε1}ᵀΛ0 − W_1)
 * + φ′·Σε1 for pinned ends.  Only rounding separates the two: tolerance 1e-13 of the terms. */
static void linear_PQ(const reissner_beam *b, const double u[6], const double du[6],
                      const double utt[6], const double W1[6], double P[6], double Q[6])
{
    const double xi0[6] = {0, 0, 0, b->lambda, 0, 0}, L0[6] = {0, 0, 0, b->N0, 0, 0};
    double e1[6], Se[6], t1[6], t2[6], t3[6], t4[6];
    reissner_se3_bracket(xi0, u, e1);
    for (int i = 0; i < 6; i++) e1[i] += du[i], Se[i] = b->Sigma[i] * e1[i];
    reissner_se3_adT(xi0, Se, t1);
    reissner_se3_adT(e1, L0, t2);
    reissner_se3_adT(du, L0, t3);
    reissner_se3_adT(u, L0, t4);
    for (int i = 0; i < 6; i++) {
        P[i] = b->J[i] * utt[i] + t1[i] + t2[i] - W1[i] - 0.5 * t3[i];
        Q[i] = Se[i] - 0.5 * t4[i];
    }
}

START_TEST(jets_order1_is_linear)
{
    reissner_beam b = make_beam(0.5e-3, 70);
    unsigned long long seed = 31;
    for (int trial = 0; trial < 40; trial++) {
        int N = 1 + trial % REISSNER_JET_MAX;
        reissner_jetpoint jp;
        reissner_jetload jl;
        rand_jetpoint(&seed, N, &jp, 1);
        rand_load(&seed, &jl, trial & 1);
        reissner_jet6 P, Q;
        /* N = 0: the prestressed state, P_0 = 0, Q_0 = Λ0 */
        reissner_jet_weak_vectors(&b, 0, &jp, &jl, &P, &Q);
        for (int i = 0; i < 6; i++) {
            ck_assert(P.c[0][i] == 0);
            ck_assert(Q.c[0][i] == (i == 3 ? b.N0 : 0.0));
        }
        reissner_jet_weak_vectors(&b, N, &jp, &jl, &P, &Q);
        double W1[6] = {jl.tau[0], jl.tau[1], jl.tau[2], jl.f[0], jl.f[1], jl.f[2]};
        double Pl[6], Ql[6];
        linear_PQ(&b, jp.u.c[1], jp.du.c[1], jp.utt.c[1], W1, Pl, Ql);
        double sP = 0, sQ = 0;
        for (int i = 0; i < 6; i++) sP = fmax(sP, fabs(Pl[i])), sQ = fmax(sQ, fabs(Ql[i]));
        /* scale: the largest term (ad_{ξ0}ᵀ Σ ε1 ~ λ GA × shear strain) */
        for (int i = 0; i < 6; i++) {
            ck_assert_close(P.c[0][i], 0.0, 0.0);
            ck_assert_close(Q.c[0][i], i == 3 ? b.N0 : 0.0, 0.0);
            ck_assert_close(P.c[1][i], Pl[i], 1e-13 * sP);
            ck_assert_close(Q.c[1][i], Ql[i], 1e-13 * sQ);
        }
        /* null Lagrangian: φ·ad_{u′}ᵀΛ0 + φ′·ad_uᵀΛ0 = Λ0·[u′, φ] + Λ0·[u, φ′] */
        double phi[6], dphi[6], t3[6], t4[6], b1[6], b2[6];
        const double L0[6] = {0, 0, 0, b.N0, 0, 0};
        rand6(&seed, phi, 1, 1);
        rand6(&seed, dphi, 10, 10);
        reissner_se3_adT(jp.du.c[1], L0, t3);
        reissner_se3_adT(jp.u.c[1], L0, t4);
        reissner_se3_bracket(jp.du.c[1], phi, b1);
        reissner_se3_bracket(jp.u.c[1], dphi, b2);
        double lhs = 0, rhs = 0, mag = 0;
        for (int i = 0; i < 6; i++) {
            lhs += phi[i] * t3[i] + dphi[i] * t4[i];
            rhs += L0[i] * (b1[i] + b2[i]);
            mag += fabs(phi[i] * t3[i]) + fabs(dphi[i] * t4[i]);
        }
        ck_assert_close(lhs, rhs, 1e-14 * mag);
    }
}
END_TEST

static void scale_jets(reissner_jetpoint *p, int N, double c)
{
    reissner_jet6 *j[5] = {&p->u, &p->du, &p->ddu, &p->ut, &p->utt};
    for (int f = 0; f < 5; f++) {
        double cm = 1;
        for (int m = 1; m <= N; m++) {
            cm *= c;
            for (int i = 0; i < 6; i++) j[f]->c[m][i] *= cm;
        }
    }
}

/* Homogeneity: order-m inputs × c^m, load × c ⇒ order-n outputs × c^n.  For c = 2 every
 * product of inputs is scaled by an exact power of two, so the outputs must agree bit for bit
 * (no over/underflow at these magnitudes); for c = 0.3 to rounding: 1e-13 of the block's size
 * at that order (a handful of operations of relative error ε per term, ~N² terms). */
START_TEST(jets_homogeneity)
{
    reissner_beam b = make_beam(0.5e-3, 70);
    unsigned long long seed = 5;
    const double cs[2] = {2.0, 0.3};
    for (int trial = 0; trial < 20; trial++)
        for (int ic = 0; ic < 2; ic++) {
            int N = 1 + trial % REISSNER_JET_MAX;
            double c = cs[ic];
            reissner_jetpoint jp, jc;
            reissner_jetload jl, lc;
            rand_jetpoint(&seed, N, &jp, 0);
            rand_load(&seed, &jl, trial & 1);
            jc = jp;
            lc = jl;
            scale_jets(&jc, N, c);
            for (int i = 0; i < 3; i++) lc.f[i] *= c, lc.tau[i] *= c;
            reissner_jet6 P, Q, Pc, Qc, R, Rc;
            reissner_jet_weak_vectors(&b, N, &jp, &jl, &P, &Q);
            reissner_jet_weak_vectors(&b, N, &jc, &lc, &Pc, &Qc);
            reissner_jet_strong_residual(&b, N, &jp, &jl, &R);
            reissner_jet_strong_residual(&b, N, &jc, &lc, &Rc);
            for (int n = 0; n <= N; n++) {
                double cn = pow(c, n);
                const double *x[3] = {P.c[n], Q.c[n], R.c[n]}, *y[3] = {Pc.c[n], Qc.c[n], Rc.c[n]};
                for (int v = 0; v < 3; v++)
                    for (int bk = 0; bk < 6; bk += 3) {
                        double s = blk_max(x[v] + bk) * cn;
                        for (int i = bk; i < bk + 3; i++) {
                            if (ic == 0)
                                ck_assert_msg(y[v][i] == cn * x[v][i],
                                              "c = 2: n %d v %d i %d: %.17g vs %.17g", n, v, i,
                                              y[v][i], cn * x[v][i]);
                            else
                                ck_assert_close(y[v][i], cn * x[v][i], 1e-13 * s);
                        }
                    }
            }
        }
}
END_TEST

/* Volterra sources (MATH §5, "u_n := 0"): with the order-n coefficients of all five jets
 * zeroed, orders < n are unchanged, and the order-n output plus the linear map (linear_PQ, no
 * load) of the order-n inputs gives back the full order-n output.  Rounding only: 1e-13 of the
 * block's size. */
START_TEST(jets_volterra_source)
{
    reissner_beam b = make_beam(0.5e-3, 70);
    unsigned long long seed = 11;
    const double zero[6] = {0};
    for (int trial = 0; trial < 24; trial++) {
        int N = 2 + trial % (REISSNER_JET_MAX - 1);
        reissner_jetpoint jp, jz;
        reissner_jetload jl;
        rand_jetpoint(&seed, N, &jp, 0);
        rand_load(&seed, &jl, trial & 1);
        for (int n = 2; n <= N; n++) {
            jz = jp;
            reissner_jet6 *j[5] = {&jz.u, &jz.du, &jz.ddu, &jz.ut, &jz.utt};
            for (int f = 0; f < 5; f++) memset(j[f]->c[n], 0, sizeof j[f]->c[n]);
            reissner_jet6 P, Q, Pz, Qz;
            reissner_jet_weak_vectors(&b, n, &jp, &jl, &P, &Q);
            reissner_jet_weak_vectors(&b, n, &jz, &jl, &Pz, &Qz);
            double Pl[6], Ql[6];
            linear_PQ(&b, jp.u.c[n], jp.du.c[n], jp.utt.c[n], zero, Pl, Ql);
            for (int m = 0; m < n; m++)
                for (int i = 0; i < 6; i++) {
                    ck_assert(P.c[m][i] == Pz.c[m][i]);
                    ck_assert(Q.c[m][i] == Qz.c[m][i]);
                }
            for (int bk = 0; bk < 6; bk += 3) {
                double sP = fmax(blk_max(P.c[n] + bk), blk_max(Pl + bk));
                double sQ = fmax(blk_max(Q.c[n] + bk), blk_max(Ql + bk));
                for (int i = bk; i < bk + 3; i++) {
                    ck_assert_close(Pz.c[n][i] + Pl[i], P.c[n][i], 1e-13 * sP);
                    ck_assert_close(Qz.c[n][i] + Ql[i], Q.c[n][i], 1e-13 * sQ);
                }
            }
        }
    }
}
END_TEST

/* --- D7 written out from MATH §5 (strong form, u = ε u1, dead force f at order 1) --- */
static void br(const double *x, const double *y, double *o) { reissner_se3_bracket(x, y, o); }
static void adT(const double *x, const double *y, double *o) { reissner_se3_adT(x, y, o); }
static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

typedef struct {
    double u[6], du[6], ddu[6], ut[6], utt[6];
} d7pt;

/* R1, R2, R3 of D7 for the order-1 field x and force f (f = NULL: none). */
static void d7(const reissner_beam *b, const d7pt *x, const double *f, double R1[6],
               double R2[6], double R3[6])
{
    const double xi0[6] = {0, 0, 0, b->lambda, 0, 0}, L0[6] = {0, 0, 0, b->N0, 0, 0};
    const double *J = b->J, *S = b->Sigma;
    double e1[6], de1[6], t[6], t2[6];
    br(xi0, x->u, e1);
    br(xi0, x->du, de1);
    for (int i = 0; i < 6; i++) e1[i] += x->du[i], de1[i] += x->ddu[i];
    /* ε2 = −½[u, ε1], ε3 = ⅙[u, [u, ε1]] and their X-derivatives (product rule) */
    double ue1[6], e2[6], de2[6], e3[6], de3[6], uue1[6];
    br(x->u, e1, ue1);
    for (int i = 0; i < 6; i++) e2[i] = -0.5 * ue1[i];
    br(x->du, e1, t);
    br(x->u, de1, t2);
    double due1[6]; /* [u, ε1]′ */
    for (int i = 0; i < 6; i++) due1[i] = t[i] + t2[i], de2[i] = -0.5 * due1[i];
    br(x->u, ue1, uue1);
    for (int i = 0; i < 6; i++) e3[i] = uue1[i] / 6;
    br(x->du, ue1, t);
    br(x->u, due1, t2);
    for (int i = 0; i < 6; i++) de3[i] = (t[i] + t2[i]) / 6;
    /* T2 = −½[u, u̇], Ṫ3 = ⅙([u̇, [u, u̇]] + [u, [u, ü]]) */
    double T2[6], uut[6], uutt[6], Td3[6];
    br(x->u, x->ut, uut);
    for (int i = 0; i < 6; i++) T2[i] = -0.5 * uut[i];
    br(x->u, x->utt, uutt);
    br(x->ut, uut, t);
    br(x->u, uutt, t2);
    for (int i = 0; i < 6; i++) Td3[i] = (t[i] + t2[i]) / 6;
    double Se1[6], Se2[6], Se3[6], Ju[6], JT2[6];
    for (int i = 0; i < 6; i++)
        Se1[i] = S[i] * e1[i], Se2[i] = S[i] * e2[i], Se3[i] = S[i] * e3[i],
        Ju[i] = J[i] * x->ut[i], JT2[i] = J[i] * T2[i];
    double af[3] = {0}, aaf[3] = {0};
    if (f) {
        cross3(x->u, f, af);
        cross3(x->u, af, aaf);
    }
    /* R1 = Jü − Σε1′ + ad_{ξ0}ᵀ Σ ε1 + ad_{ε1}ᵀ Λ0 − (0, f) */
    double a1[6], a2[6], a3[6], a4[6];
    adT(xi0, Se1, a1);
    adT(e1, L0, a2);
    for (int i = 0; i < 6; i++)
        R1[i] = J[i] * x->utt[i] - S[i] * de1[i] + a1[i] + a2[i] - (i >= 3 && f ? f[i - 3] : 0);
    /* R2 = −½ J[u, ü] − ad_{u̇}ᵀ J u̇ + ½ Σ[u, ε1]′ − ½ ad_{ξ0}ᵀ Σ[u, ε1] + ad_{ε1}ᵀ Σ ε1
     *      − ½ ad_{[u,ε1]}ᵀ Λ0 + (0, a×f) */
    double Sue1[6];
    for (int i = 0; i < 6; i++) Sue1[i] = S[i] * ue1[i];
    adT(x->ut, Ju, a1);
    adT(xi0, Sue1, a2);
    adT(e1, Se1, a3);
    adT(ue1, L0, a4);
    for (int i = 0; i < 6; i++)
        R2[i] = -0.5 * J[i] * uutt[i] - a1[i] + 0.5 * S[i] * due1[i] - 0.5 * a2[i] + a3[i] -
                0.5 * a4[i] + (i >= 3 ? af[i - 3] : 0);
    /* R3 = J Ṫ3 − ad_{u̇}ᵀ J T2 − ad_{T2}ᵀ J u̇ − Σ ε3′ + ad_{ξ0}ᵀ Σ ε3 + ad_{ε1}ᵀ Σ ε2
     *      + ad_{ε2}ᵀ Σ ε1 + ad_{ε3}ᵀ Λ0 − (0, ½ a×(a×f)) */
    double c1[6], c2[6], c3[6], c4[6], c5[6], c6[6];
    adT(x->ut, JT2, c1);
    adT(T2, Ju, c2);
    adT(xi0, Se3, c3);
    adT(e1, Se2, c4);
    adT(e2, Se1, c5);
    adT(e3, L0, c6);
    for (int i = 0; i < 6; i++)
        R3[i] = J[i] * Td3[i] - c1[i] - c2[i] - S[i] * de3[i] + c3[i] + c4[i] + c5[i] + c6[i] -
                (i >= 3 ? 0.5 * aaf[i - 3] : 0);
    (void)de2;
}

static void d7_from_jet(const reissner_jetpoint *jp, int m, d7pt *x)
{
    memcpy(x->u, jp->u.c[m], sizeof x->u);
    memcpy(x->du, jp->du.c[m], sizeof x->du);
    memcpy(x->ddu, jp->ddu.c[m], sizeof x->ddu);
    memcpy(x->ut, jp->ut.c[m], sizeof x->ut);
    memcpy(x->utt, jp->utt.c[m], sizeof x->utt);
}

/* D7 against (a) the Chebyshev fit of the exact strong residual along u = ε u1 (independent
 * truth: tolerance as in jets_taylor_vs_exact) and (b) the jet strong residual (rounding:
 * 1e-12 of the block).  Then the order-3 cross term of §5: for u = ε u1 + ε² u2,
 * R_3 = R3(u1) + 2 R2^sym((u1, f), (u2, 0)), with the polarisation
 * 2 R2^sym = R2(u1 + u2; f) − R2(u1; f) − R2(u2; 0) (the force belongs to the order-1 slot). */
START_TEST(jets_d7_strong_pieces)
{
    reissner_beam bs[2] = {make_beam(0.5e-3, 70), make_beam(2e-3, 900)};
    unsigned long long seed = 4242;
    double worst_fit = 0, worst_jet = 0;
    for (int ib = 0; ib < 2; ib++)
        for (int trial = 0; trial < 10; trial++) {
            const reissner_beam *b = &bs[ib];
            int N = 3;
            reissner_jetpoint jp;
            reissner_jetload jl;
            rand_jetpoint(&seed, 1, &jp, 0); /* u = ε u1 only */
            rand_load(&seed, &jl, 0);
            for (int i = 0; i < 3; i++) jl.tau[i] = 0; /* D7 has a force only */
            d7pt x;
            d7_from_jet(&jp, 1, &x);
            double R[4][6];
            memset(R[0], 0, sizeof R[0]);
            d7(b, &x, jl.f, R[1], R[2], R[3]);
            /* the path of u = ε u1 with N = 3: orders 2, 3 of the inputs are zero */
            path_ctx c = {b, &jp, &jl, 1, 1};
            double fit[MAXM + 1][MAXD];
            cheb_fit(&c, FIT_M, FIT_E0, fit);
            double w = compare_fit(N, 6, (const double(*)[6])R, NULL, fit, FIT_FLOOR);
            ck_assert_msg(w <= FIT_TOL, "D7 vs exact: beam %d trial %d: rel err %.3g", ib, trial,
                          w);
            worst_fit = fmax(worst_fit, w);
            reissner_jet6 Rj;
            reissner_jet_strong_residual(b, N, &jp, &jl, &Rj);
            for (int n = 1; n <= N; n++)
                for (int bk = 0; bk < 6; bk += 3) {
                    double s = blk_max(R[n] + bk);
                    for (int i = bk; i < bk + 3; i++) {
                        ck_assert_close(Rj.c[n][i], R[n][i], 1e-12 * s);
                        worst_jet = fmax(worst_jet, fabs(Rj.c[n][i] - R[n][i]) / s);
                    }
                }
            /* order-3 cross term with an order-2 field u2 */
            rand_jetpoint(&seed, 2, &jp, 0);
            d7pt x1, x2, x12;
            d7_from_jet(&jp, 1, &x1);
            d7_from_jet(&jp, 2, &x2);
            double *p12 = (double *)&x12;
            const double *p1 = (const double *)&x1, *p2 = (const double *)&x2;
            for (int i = 0; i < 30; i++) p12[i] = p1[i] + p2[i];
            double r1[6], r2a[6], r2b[6], r2c[6], r3[6], dummy[6];
            d7(b, &x1, jl.f, r1, r2a, r3);
            d7(b, &x12, jl.f, dummy, r2b, dummy);
            d7(b, &x2, NULL, dummy, r2c, dummy);
            double R3t[6];
            for (int i = 0; i < 6; i++) R3t[i] = r3[i] + r2b[i] - r2a[i] - r2c[i];
            reissner_jet_strong_residual(b, 3, &jp, &jl, &Rj);
            c.N = 2;
            cheb_fit(&c, FIT_M, FIT_E0, fit);
            for (int bk = 0; bk < 6; bk += 3) {
                double s = fmax(blk_max(R3t + bk), blk_max(fit[3] + bk));
                for (int i = bk; i < bk + 3; i++) {
                    ck_assert_close(Rj.c[3][i], R3t[i], 1e-12 * s);
                    ck_assert_close(fit[3][i], R3t[i], FIT_TOL * s);
                }
            }
        }
    if (tu_verbose())
        fprintf(stderr, "jets_d7_strong_pieces: D7 vs exact fit %.3g, D7 vs jets %.3g\n",
                worst_fit, worst_jet);
}
END_TEST

/* Elementary jet arithmetic against polynomial evaluation: (x y)(e) = x(e) y(e) + O(e^{N+1}),
 * checked exactly through the Cauchy formula on a hand example, and bracket/adᵀ bilinearity. */
START_TEST(jets_elementary)
{
    reissner_jet x = {{1, 2, 3, 0, 0, 0}}, y = {{4, 5, 0, 0, 0, 0}}, z, s;
    reissner_jet_mul(3, &x, &y, &z); /* (1 + 2e + 3e²)(4 + 5e) = 4 + 13e + 22e² + 15e³ */
    ck_assert(z.c[0] == 4 && z.c[1] == 13 && z.c[2] == 22 && z.c[3] == 15);
    reissner_jet_add(2, &x, &y, &s);
    ck_assert(s.c[0] == 5 && s.c[1] == 7 && s.c[2] == 3);
    reissner_jet_scale(2, 2, &x, &s);
    ck_assert(s.c[0] == 2 && s.c[1] == 4 && s.c[2] == 6);
    unsigned long long seed = 3;
    reissner_jet6 a, bb, o, t, sum;
    for (int n = 0; n <= REISSNER_JET_MAX; n++) {
        rand6(&seed, a.c[n], 1, 1);
        rand6(&seed, bb.c[n], 1, 1);
    }
    int N = REISSNER_JET_MAX;
    reissner_jet6_bracket(N, &a, &bb, &o);
    reissner_jet6_adT(N, &a, &bb, &t);
    reissner_jet6_add(N, &a, &bb, &sum);
    reissner_jet6_axpy(N, -1.0, &bb, &sum);
    for (int n = 0; n <= N; n++) {
        double ref[6] = {0}, reft[6] = {0}, q[6];
        for (int i = 0; i <= n; i++) {
            br(a.c[i], bb.c[n - i], q);
            for (int k = 0; k < 6; k++) ref[k] += q[k];
            adT(a.c[i], bb.c[n - i], q);
            for (int k = 0; k < 6; k++) reft[k] += q[k];
        }
        for (int k = 0; k < 6; k++) {
            ck_assert_close(o.c[n][k], ref[k], 1e-14);
            ck_assert_close(t.c[n][k], reft[k], 1e-14);
            ck_assert_close(sum.c[n][k], a.c[n][k], 1e-15);
        }
    }
    reissner_jet6_scale(N, 0.5, &a, &o);
    ck_assert(o.c[3][2] == 0.5 * a.c[3][2]);
}
END_TEST

/* Timing (printed with REISSNER_VERBOSE=1; no assertion: the suite also runs under sanitizers
 * and valgrind). */
START_TEST(jets_timing)
{
    reissner_beam b = make_beam(0.5e-3, 70);
    unsigned long long seed = 9;
    reissner_jetpoint jp;
    reissner_jetload jl;
    reissner_jet6 P, Q;
    int reps = tu_quick() ? 200 : 20000;
    double sink = 0;
    for (int N = 1; N <= REISSNER_JET_MAX; N++) {
        rand_jetpoint(&seed, N, &jp, 0);
        rand_load(&seed, &jl, 0);
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (int r = 0; r < reps; r++) {
            jp.u.c[1][0] += 1e-9; /* defeat hoisting */
            reissner_jet_weak_vectors(&b, N, &jp, &jl, &P, &Q);
            sink += P.c[N][1];
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        double ns = ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec)) / reps;
        if (tu_verbose())
            fprintf(stderr, "jets_timing: N = %d: %.0f ns per reissner_jet_weak_vectors (dead)\n",
                    N, ns);
    }
    ck_assert(isfinite(sink));
}
END_TEST

Suite *jets_suite(void)
{
    Suite *s = suite_create("jets");
    TCase *tc = tcase_create("jets");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, jets_elementary);
    tcase_add_test(tc, jets_taylor_vs_exact);
    tcase_add_test(tc, jets_series_vs_exact);
    tcase_add_test(tc, jets_order1_is_linear);
    tcase_add_test(tc, jets_homogeneity);
    tcase_add_test(tc, jets_volterra_source);
    tcase_add_test(tc, jets_d7_strong_pieces);
    tcase_add_test(tc, jets_timing);
    suite_add_tcase(s, tc);
    return s;
}

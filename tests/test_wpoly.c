/* The compiled pointwise polynomials of the order-n weak vectors (libreissner/src/wpoly.c)
 * against the generic jets they were extracted from (jets.h reissner_jet_weak_vectors, itself
 * tested against the exact operator in test_jets.c): random pointwise data, every component
 * active (the densest case) and the planar subset, orders 2 and 3, on three beams (the default
 * string, a thick bar, a tensionless beam).  Tolerance 1e-13 relative to the largest term
 * magnitude of the row (Σ |c| |z|…, the scale rounding acts on): extraction by polarisation
 * cancels the diagonal values, a few ulps; the jets' own rounding is the same order. */
#include <string.h>
#include "testutil.h"
#include "reissner/jets.h"
#include "reissner/modal.h"
#include "reissner/scene.h"
#include "internal.h"
#include "outputs.h"
#include "wpoly.h"

static void check_beam(const char *preset, int planar)
{
    char err[REISSNER_ERRLEN];
    reissner_scene sc;
    ck_assert_int_eq(reissner_scene_preset(&sc, preset, err), REISSNER_OK);
    reissner_beam b;
    ck_assert_msg(reissner_beam_init(&b, &sc.beam, err) == REISSNER_OK, "%s", err);
    for (int n = 2; n <= 3; n++) {
        int comps[4][6];
        memset(comps, 0, sizeof comps);
        for (int m = 1; m <= 3; m++)
            for (int c = 0; c < 6; c++) {
                int fam = reissner_component_family(c);
                int odd = m & 1;
                comps[m][c] = !planar ? 1
                              : odd   ? fam == REISSNER_FAM_PLANE2
                                      : fam == REISSNER_FAM_AXIAL;
            }
        rs_wpoly w;
        ck_assert_msg(rs_wpoly_build(&w, &b, n, comps, comps[n], err) == REISSNER_OK, "%s", err);
        if (getenv("REISSNER_VERBOSE"))
            fprintf(stderr, "wpoly %s %s order %d: %d terms\n", preset, planar ? "planar" : "full",
                    n, w.nterm);
        enum { NP = 7 };
        static double fld[3 * 30 * NP], PQ[12 * NP], wt[NP];
        unsigned long long seed = 1234 + (unsigned long long)n;
        memset(fld, 0, sizeof fld);
        for (int p = 0; p < NP; p++) wt[p] = tu_rand(&seed, 0.5, 1.5);
        for (int m = 1; m < n; m++)
            for (int f = 0; f < 5; f++)
                for (int c = 0; c < 6; c++)
                    for (int p = 0; p < NP; p++) {
                        /* physical scales: u ~ 1e-3, u′ ~ 1e-1, u̇ ~ 1, ü ~ 1e3 */
                        static const double sc5[5] = {1e-3, 1e-1, 0, 1, 1e3};
                        double val = comps[m][c] ? sc5[f] * tu_rand(&seed, -1, 1) : 0.0;
                        fld[(size_t)(m - 1) * 30 * NP + (size_t)(f * 6 + c) * NP + p] = val;
                    }
        static double fle[3 * 30 * NP]; /* the u′ rows as strains ε1 */
        memcpy(fle, fld, sizeof fld);
        for (int m = 1; m < n; m++) rs_wpoly_strain(fle + (size_t)(m - 1) * 30 * NP, NP, NP, b.lambda);
        rs_wpoly_eval(&w, fle, NP, NP, wt, PQ);
        for (int p = 0; p < NP; p++) {
            reissner_jetpoint jp;
            memset(&jp, 0, sizeof jp);
            for (int m = 1; m < n; m++)
                for (int c = 0; c < 6; c++) {
                    const double *f = fld + (size_t)(m - 1) * 30 * NP;
                    jp.u.c[m][c] = f[(0 * 6 + c) * NP + p];
                    jp.du.c[m][c] = f[(1 * 6 + c) * NP + p];
                    jp.ut.c[m][c] = f[(3 * 6 + c) * NP + p];
                    jp.utt.c[m][c] = f[(4 * 6 + c) * NP + p];
                }
            reissner_jet6 P, Q;
            reissner_jet_weak_vectors(&b, n, &jp, NULL, &P, &Q);
            double scale = 0;
            for (int c = 0; c < 6; c++)
                scale = fmax(scale, fmax(fabs(P.c[n][c]), fabs(Q.c[n][c])));
            for (int c = 0; c < 6; c++) {
                double ep = fabs(PQ[c * NP + p] - wt[p] * P.c[n][c]);
                double eq = fabs(PQ[(6 + c) * NP + p] - wt[p] * Q.c[n][c]);
                ck_assert_msg(ep <= 1e-13 * wt[p] * scale && eq <= 1e-13 * wt[p] * scale,
                              "%s order %d point %d comp %d: P %g vs %g, Q %g vs %g", preset, n,
                              p, c, PQ[c * NP + p], wt[p] * P.c[n][c], PQ[(6 + c) * NP + p],
                              wt[p] * Q.c[n][c]);
                if (planar && !comps[n][c]) /* parity: exactly zero */
                    ck_assert(P.c[n][c] == 0 && Q.c[n][c] == 0);
            }
        }
        rs_wpoly_free(&w);
    }
}

START_TEST(wpoly_vs_jets)
{
    const char *presets[] = {"steel-e2", "rubber-bar", "steel-bar"};
    for (int i = 0; i < 3; i++)
        for (int planar = 0; planar <= 1; planar++) check_beam(presets[i], planar);
}
END_TEST

/* The compiled outputs (outputs.c rs_output_compile) against the jet expansion they come from
 * (rs_output_jet): random data of orders 1..n−1 at the point, order n zero (its linear part is
 * the runtime's c_oj η_n,j), every nonlinear quantity (x1..x3 with their rates, the six support
 * components), every component active; tolerance 1e-13 of the largest monomial's magnitude. */
START_TEST(output_poly_vs_jets)
{
    char err[REISSNER_ERRLEN];
    const char *presets[] = {"steel-e2", "rubber-bar"};
    const char *qty[] = {"x1", "x2", "x3", "x2.vel", "x3.acc", "support.f1", "support.f2",
                         "support.f3", "support.m1", "support.m2", "support.m3"};
    for (int pi = 0; pi < 2; pi++) {
        reissner_scene sc;
        ck_assert_int_eq(reissner_scene_preset(&sc, presets[pi], err), REISSNER_OK);
        reissner_beam b;
        ck_assert_msg(reissner_beam_init(&b, &sc.beam, err) == REISSNER_OK, "%s", err);
        int comps[4][6];
        for (int m = 0; m < 4; m++)
            for (int c = 0; c < 6; c++) comps[m][c] = 1;
        for (size_t q = 0; q < sizeof qty / sizeof qty[0]; q++) {
            reissner_output o;
            memset(&o, 0, sizeof o);
            ck_assert_int_eq(reissner_output_parse(qty[q], &o, err), REISSNER_OK);
            for (int n = 2; n <= 3; n++) {
                rs_wpoly w;
                ck_assert_msg(rs_output_compile(&w, &b, &o, n, comps, err) == REISSNER_OK, "%s",
                              err);
                unsigned long long seed = 99 + 7 * q + (unsigned long long)n;
                for (int trial = 0; trial < 20; trial++) {
                    double fld[3 * 30] = {0}, fle[3 * 30], PQ[12], one = 1;
                    static const double sc5[5] = {1e-3, 1e-1, 0, 1, 1e3};
                    for (int m = 1; m < n; m++)
                        for (int f = 0; f < 5; f++)
                            for (int c = 0; c < 6; c++)
                                fld[(m - 1) * 30 + f * 6 + c] = sc5[f] * tu_rand(&seed, -1, 1);
                    memcpy(fle, fld, sizeof fld);
                    for (int m = 1; m < n; m++) rs_wpoly_strain(fle + (m - 1) * 30, 1, 1, b.lambda);
                    rs_wpoly_eval(&w, fle, 1, 1, &one, PQ);
                    reissner_jetpoint jp;
                    memset(&jp, 0, sizeof jp);
                    for (int m = 1; m < n; m++)
                        for (int c = 0; c < 6; c++) {
                            jp.u.c[m][c] = fld[(m - 1) * 30 + 0 * 6 + c];
                            jp.du.c[m][c] = fld[(m - 1) * 30 + 1 * 6 + c];
                            jp.ut.c[m][c] = fld[(m - 1) * 30 + 3 * 6 + c];
                            jp.utt.c[m][c] = fld[(m - 1) * 30 + 4 * 6 + c];
                        }
                    double y[4] = {0};
                    rs_output_jet(&b, &o, &jp, n, y);
                    /* the scale rounding acts on: Σ |c| |monomial| */
                    double scale = 0;
                    for (int t = 0; t < w.nterm; t++) {
                        double mono = fabs(w.coef[t]);
                        for (int k = 0; k < 3 && (k < 2 || w.fm[t][2]); k++)
                            mono *= fabs(fle[(w.fm[t][k] - 1) * 30 + w.frow[t][k]]);
                        scale += mono;
                    }
                    ck_assert_msg(fabs(PQ[0] - y[n - 1]) <= 1e-13 * fmax(scale, 1e-300) + 1e-300,
                                  "%s %s order %d: compiled %.17g, jets %.17g", presets[pi],
                                  qty[q], n, PQ[0], y[n - 1]);
                }
                rs_wpoly_free(&w);
            }
        }
    }
}
END_TEST

START_TEST(wpoly_bad_order)
{
    char err[REISSNER_ERRLEN];
    reissner_scene sc;
    reissner_scene_default(&sc);
    reissner_beam b;
    ck_assert_int_eq(reissner_beam_init(&b, &sc.beam, err), REISSNER_OK);
    int comps[4][6] = {{0}};
    rs_wpoly w;
    ck_assert_int_eq(rs_wpoly_build(&w, &b, 4, comps, comps[1], err), REISSNER_EUNSUP);
    ck_assert_ptr_nonnull(strstr(err, "order 4"));
}
END_TEST

/* rs_gauss_legendre (common.c): Σ w_i x_i^k = ∫ x^k on [0, 1] = 1/(k + 1) for k < 2n (exact
 * moments, long-double sums), and ∫ cos(pπx) = 0 for 0 < p below the rule's reach, at sizes GSL
 * does and does not tabulate.  Tolerance 4e-15: the weights sum to 1 within a few ulps (measured
 * 1e-16 natively; 1.1e-15 at n = 1200 under valgrind, which runs long double as double), where
 * GSL's computed tables are off by 1.3e-10 at n = 258, the reason for this rule. */
START_TEST(gauss_legendre_rule)
{
    static const int ns[] = {1, 2, 3, 7, 22, 64, 137, 258, 581, 1200};
    for (size_t a = 0; a < sizeof ns / sizeof ns[0]; a++) {
        int n = ns[a];
        double *x = malloc((size_t)n * sizeof *x), *w = malloc((size_t)n * sizeof *w);
        ck_assert_int_eq(rs_gauss_legendre(n, 0.0, 1.0, x, w), 0);
        long double sw = 0;
        for (int i = 0; i < n; i++) {
            sw += w[i];
            ck_assert(w[i] > 0 && x[i] > 0 && x[i] < 1);
            if (i) ck_assert(x[i] > x[i - 1]);
        }
        ck_assert_msg(fabsl(sw - 1) < 4e-15, "n %d: sum of weights - 1 = %Lg", n, sw - 1);
        for (int k = 1; k < 2 * n && k < 24; k++) {
            long double m = 0;
            for (int i = 0; i < n; i++) m += w[i] * powl(x[i], k);
            ck_assert_msg(fabsl(m - 1.0L / (k + 1)) < 4e-15, "n %d moment %d: %Lg", n, k,
                          m - 1.0L / (k + 1));
        }
        /* trigonometric reach: about (4/π)(n − 9 n^{1/3})… use p ≤ n (degree 2n − 1 ≫ p) */
        for (int p = 1; p <= n && n >= 22; p++) {
            long double c = 0;
            for (int i = 0; i < n; i++) c += w[i] * cosl(3.14159265358979323846L * p * x[i]);
            if (p < n / 2) ck_assert_msg(fabsl(c) < 1e-14, "n %d: cos %d -> %Lg", n, p, c);
        }
        free(x);
        free(w);
    }
    double x1[1], w1[1];
    ck_assert_int_eq(rs_gauss_legendre(0, 0, 1, x1, w1), -1);
    ck_assert_int_eq(rs_gauss_legendre(1, 0, 1, NULL, w1), -1);
    ck_assert_int_eq(rs_gauss_legendre(1, 2, 4, x1, w1), 0);
    ck_assert(x1[0] == 3 && w1[0] == 2);
}
END_TEST

Suite *wpoly_suite(void)
{
    Suite *s = suite_create("wpoly");
    TCase *tc = tcase_create("wpoly");
    tcase_add_test(tc, wpoly_vs_jets);
    tcase_add_test(tc, wpoly_bad_order);
    tcase_add_test(tc, output_poly_vs_jets);
    tcase_add_test(tc, gauss_legendre_rule);
    suite_add_tcase(s, tc);
    return s;
}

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
        rs_wpoly_eval(&w, fld, NP, NP, wt, PQ);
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

Suite *wpoly_suite(void)
{
    Suite *s = suite_create("wpoly");
    TCase *tc = tcase_create("wpoly");
    tcase_add_test(tc, wpoly_vs_jets);
    tcase_add_test(tc, wpoly_bad_order);
    suite_add_tcase(s, tc);
    return s;
}

/* The library's order-2 kernel (reissner/kernel.h) against the time-domain Volterra runtime: a
 * two-tone input A(cos ωa t + cos ωb t) gives order-2 components at fa + fb and fb − fa of
 * complex amplitude A² H2(fa, fb) and A² H2(fb, −fa).  Outputs: b1 (u component: the linear map
 * of η2 only), support.f1 (also the direct quadratic term of the wrench in the order-1 fields)
 * and x1 (world displacement: ½ a × b).  The scene and the tolerance (0.5 %) are those of
 * tests/test_kernel.c, whose independent prediction this function mirrors: the FOH reconstruction
 * (≈ 1e-4), the modes the runtime treats quasi-statically ((Ω/ω)² ≈ 1e-3 at most). */
#include <complex.h>
#include <string.h>
#include "testutil.h"
#include "reissner/kernel.h"
#include "reissner/synth.h"

#define PI 3.14159265358979323846

START_TEST(h2_two_tone)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s;
    reissner_scene_default(&s);
    const char *kv[][2] = {{"synth.modes", "6"},       {"synth.order", "2"},
                           {"synth.oversample", "2"},  {"loss.sigma0", "300"},
                           {"loss.sigma1", "1e-8"},    {"excite.kind", "signal"},
                           {"excite.hold", "foh"},     {"listen.quantity", "b1,support.f1,x1,b2"},
                           {"listen.position", "0.3"}, {"excite.position", "0.37"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        ck_assert_msg(reissner_scene_set(&s, kv[i][0], kv[i][1], err) == 0, "%s", err);
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    const double fs = 48000, fa = 300, fb = 460, A = 0.5;
    enum { NT = 9600, NW = 2400, NO = 4 };
    static double in[NT], y[2 * NO][NT];
    for (int t = 0; t < NT; t++) in[t] = A * (cos(2 * PI * fa * t / fs) + cos(2 * PI * fb * t / fs));
    double *outs[2 * NO];
    for (int i = 0; i < 2 * NO; i++) outs[i] = y[i];
    ck_assert_int_eq(reissner_synth_process_orders(sy, in, outs, NT), REISSNER_OK);
    int lat = reissner_synth_latency(sy);
    const char *names[NO] = {"b1", "support.f1", "x1", "b2"};
    for (int o = 0; o < NO; o++) {
        reissner_kernel *k;
        ck_assert_msg(reissner_kernel_create(m, o, &k, err) == 0, "%s", err);
        ck_assert_int_eq(reissner_kernel_vanishes(k), o == 3); /* b2: parity */
        for (int comb = 0; comb < 2; comb++) {
            double g1 = comb ? fb : fa, g2 = comb ? -fa : fb, re, im;
            ck_assert_msg(reissner_kernel_h2(k, g1, g2, &re, &im, err) == 0, "%s", err);
            double complex Y = A * A * (re + I * im), Ym = 0;
            double W = 2 * PI * (g1 + g2);
            for (int t = NT - NW; t < NT; t++) Ym += y[o * 2 + 1][t] * cexp(-I * W * (t - lat) / fs);
            Ym *= 2.0 / NW;
            if (getenv("REISSNER_VERBOSE"))
                printf("H2 %-10s at %.0f Hz: kernel %.6e%+.6ei, runtime %.6e%+.6ei, rel. %.2e\n",
                       names[o], g1 + g2, creal(Y), cimag(Y), creal(Ym), cimag(Ym),
                       cabs(Y) > 0 ? cabs(Ym - Y) / cabs(Y) : cabs(Ym));
            if (o == 3) { /* transverse: zero by parity */
                ck_assert_msg(cabs(Y) == 0 && cabs(Ym) == 0, "b2: %g %g", cabs(Y), cabs(Ym));
                continue;
            }
            /* support.f1: the wrench's own quadratic term is only 0.2-0.3 % of H2 here (without it
             * the errors are 3.9e-3 and 2.3e-3), so its tolerance is 1.5e-3, twice the measured
             * 7.2e-4, to check that term too; at x1 the term ½ a × b is 60 % of H2 */
            double rel = cabs(Ym - Y) / cabs(Y), tol = o == 1 ? 1.5e-3 : 5e-3;
            ck_assert_msg(rel < tol, "H2 %s at %.0f Hz: relative error %.3g", names[o], g1 + g2, rel);
        }
        reissner_kernel_free(k);
    }
    /* symmetry H2(f1, f2) = H2(f2, f1) and the conjugate H2(−f1, −f2) = conj H2(f1, f2) */
    reissner_kernel *k;
    ck_assert(reissner_kernel_create(m, 1, &k, err) == 0);
    double r1, i1, r2, i2, r3, i3;
    ck_assert(reissner_kernel_h2(k, 200, 700, &r1, &i1, err) == 0);
    ck_assert(reissner_kernel_h2(k, 700, 200, &r2, &i2, err) == 0);
    ck_assert(reissner_kernel_h2(k, -200, -700, &r3, &i3, err) == 0);
    ck_assert_rel(r1, r2, 1e-10, hypot(r1, i1));
    ck_assert_rel(i1, i2, 1e-10, hypot(r1, i1));
    ck_assert_rel(r1, r3, 1e-10, hypot(r1, i1));
    ck_assert_rel(i1, -i3, 1e-10, hypot(r1, i1));
    ck_assert(reissner_kernel_h2(k, NAN, 1, &r1, &i1, err) == REISSNER_EINVAL);
    ck_assert(reissner_kernel_h2(k, 1, 1, NULL, &i1, err) == REISSNER_EINVAL);
    reissner_kernel_free(k);
    ck_assert(reissner_kernel_create(m, 9, &k, err) == REISSNER_EINVAL);
    ck_assert_msg(strstr(err, "output = 9") != NULL, "%s", err);
    reissner_synth_free(sy);
    reissner_model_free(m);
    /* an order-1 model: EUNSUP */
    reissner_scene_default(&s);
    ck_assert(reissner_model_create(&s, &m, err) == 0);
    ck_assert(reissner_kernel_create(m, 0, &k, err) == REISSNER_EUNSUP);
    ck_assert_msg(strstr(err, "synth.order = 1") != NULL, "%s", err);
    reissner_model_free(m);
}
END_TEST

Suite *h2_suite(void)
{
    Suite *s = suite_create("h2");
    TCase *tc = tcase_create("kernel");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, h2_two_tone);
    suite_add_tcase(s, tc);
    return s;
}

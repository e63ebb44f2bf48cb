/* Tests of the renormalised engine's own indicator of its remaining error, ρ_rn (MATH §10, D25;
 * reissner_synth_status.renorm_rho): its harmonic-balance coefficient against the closed form of
 * the thin string's Kirchhoff–Carrier self term, its scaling law F² at small strikes, its
 * monotony in force, zero for the truncated series, and the warning counted above the limit. */
#include <string.h>
#include "testutil.h"
#include "reissner/reference.h"
#include "reissner/synth.h"
#include "internal.h"
#include "model.h"
#include "renorm.h"

/* steel-e2, `modes` modes, twist fixed, x2 at 0.3, order 1; lossless unless `lossy` */
static reissner_scene scene(const char *series, const char *modes, int lossy)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "synth.modes", modes);
    tu_set(&s, "string.twist", "fixed");
    if (!lossy) {
        tu_set(&s, "loss.sigma0", "0");
        tu_set(&s, "loss.sigma1", "0");
    }
    tu_set(&s, "listen.quantity", "x2");
    tu_set(&s, "listen.position", "0.3");
    tu_set(&s, "synth.order", "1");
    tu_set(&s, "synth.series", series);
    return s;
}

/* The status after a strike of amplitude F rendered over n samples in blocks of 256. */
static reissner_synth_status run(const reissner_scene *s0, double F, size_t n)
{
    reissner_scene s = *s0;
    char err[REISSNER_ERRLEN], v[32];
    snprintf(v, sizeof v, "%.17g", F);
    tu_set(&s, "excite.amplitude", v);
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    double *in = malloc(n * sizeof *in), *y = malloc(n * sizeof *y);
    reissner_scene_excitation(&s, s.sample_rate, 0, n, in);
    for (size_t p = 0; p < n; p += 256) {
        double *out[1] = {y + p};
        ck_assert_int_eq(reissner_synth_process(sy, in + p, out, n - p < 256 ? n - p : 256),
                         REISSNER_OK);
    }
    reissner_synth_status st;
    reissner_synth_get_status(sy, &st);
    free(in), free(y);
    reissner_synth_free(sy);
    reissner_model_free(m);
    return st;
}

/* Γ_kj of the thin string in the Kirchhoff–Carrier form (MATH §10, D20's check): q_k² q_j²
 * (EA − N0)/(8ρA) c_j² (1 + ½δ_kj), c_j the b2 coefficient of mode j. */
static double gamma_kc(const reissner_modal *mb, double N0, int k, int j)
{
    const reissner_mode *mk = &mb->modes[k], *mj = &mb->modes[j];
    return mk->q * mk->q * mj->q * mj->q * (mb->beam.Sigma[3] - N0) / (8.0 * mb->beam.J[3]) *
           mj->coef[4] * mj->coef[4] * (k == j ? 1.5 : 1.0);
}

/* The energy norm's time mean of a cosine of amplitude X at frequency Ω in a mode of frequency
 * ω: (ω² + Ω²) X²/2. */
static double ecos(double w, double Om, double X) { return 0.5 * (w * w + Om * Om) * X * X; }

/* D25 against closed forms, the thin string (steel-e2, 8 modes, twist fixed, lossless).  With the
 * axial response quasi-static the exact string's cubic force is the Kirchhoff–Carrier one, mode
 * k's −Σ_j K_kj η_j² η_k with K_kj = 2Γ_kj (j ≠ k), K_kk = (4/3)Γ_kk (D22).
 * Self term: η̈ + ω²η + κη³ = 0, κ = (4/3)Γ_aa; η = A cos θ leaves the non-resonant −(κ/4)A³ cos 3θ,
 * whose response (κ/4)A³/(9ω² − ω²) cos 3θ has the energy norm (ω² + 9ω²)/2 · (κA³/(32ω²))², so
 * e_aa = 5κ²/(1024ω²) = 5Γ_aa²/(576ω²) (a single mode: ρ_rn = (√5/24) Γ_aa A²/ω²).
 * Pair term, e_ab (the coefficient of A_a⁴A_b²): mode b's force −K_ba η_a² η_b has, besides its
 * resonant part, A_a²A_b/4 cos(2θ_a ± θ_b), whose responses have the energy norms
 * ecos(ω_b, 2ω_a ± ω_b, (K_ba/4)/(ω_b² − (2ω_a ± ω_b)²)); no other mode is driven by the pair.
 * Tolerance 1 % on every self term (measured 0.19–0.23 %: Γ itself is within 0.09 %, squared,
 * and the exact beam's quasi-static shear branch), 5 % on the pairs a, b ≤ 3 (measured 0.2–0.8 %,
 * and 3.5 % at (3, 1): the pair's responses also reach the shear branch (2 MHz, quasi-static),
 * mode 5 (426 Hz) next to 2ω_3 − ω_1 = 417 Hz, and the other modes at ω_1 and ω_3 — the beam
 * beyond Kirchhoff–Carrier, about 1 % each; mode 1's own response is within 1.1 % of it). */
START_TEST(rnind_closed_form)
{
    reissner_scene s = scene("renormalised", "8", 0);
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_model_modal(m);
    const int n = m->rn_n;
    ck_assert_int_eq(n, 8);
    const double N0 = s.beam.tension;
    double worst_s = 0, worst_p = 0;
    for (int a = 0; a < n; a++) {
        const int ja = m->rn_mode[a];
        const double wa = mb->modes[ja].omega, g = gamma_kc(mb, N0, ja, ja);
        const double cf = 5.0 * g * g / (576.0 * wa * wa), e = m->rn_e3[(size_t)a * n + a];
        TU_REPORT("e_aa(%d) / closed form %.5f\n", a + 1, e / cf);
        ck_assert_msg(fabs(e / cf - 1) < 0.01, "e_aa(%d) = %g, closed form %g", a + 1, e, cf);
        worst_s = fmax(worst_s, fabs(e / cf - 1));
        for (int b = 0; b < 3 && a < 3; b++) {
            if (b == a) continue;
            const int jb = m->rn_mode[b];
            const double wb = mb->modes[jb].omega, K = 2.0 * gamma_kc(mb, N0, jb, ja);
            double cp = 0;
            for (int sg = -1; sg <= 1; sg += 2) {
                const double Om = 2 * wa + sg * wb;
                cp += ecos(wb, Om, 0.25 * K / (wb * wb - Om * Om));
            }
            const double ep = m->rn_e3[(size_t)a * n + b];
            TU_REPORT("e_ab(%d,%d) / closed form %.5f\n", a + 1, b + 1, ep / cp);
            ck_assert_msg(fabs(ep / cp - 1) < 0.05, "e_ab(%d,%d) = %g, closed form %g", a + 1,
                          b + 1, ep, cp);
            worst_p = fmax(worst_p, fabs(ep / cp - 1));
        }
    }
    TU_REPORT("closed forms: self terms within %.3f %%, pairs (<= 3) within %.3f %%\n",
              100 * worst_s, 100 * worst_p);
    reissner_model_free(m);
}
END_TEST

/* The scaling law: the response left out is of degree 3 in the amplitude, the motion of degree
 * 1, so ρ_rn ∝ A² ∝ F² for small strikes (the glide changes the amplitude estimate's Ω² by
 * 1e-5 relative at 0.1 N): ρ(2F)/ρ(F) = 4 within 1e-3, at 0.05 and 0.1 N, lossless and lossy. */
START_TEST(rnind_scaling)
{
    const int lossy = _i;
    reissner_scene s = scene("renormalised", "8", lossy);
    const reissner_synth_status a = run(&s, 0.05, 9600), b = run(&s, 0.1, 9600),
                                c = run(&s, 0.2, 9600);
    TU_REPORT("scaling (%s): rho_max %.6g, %.6g, %.6g: ratios %.6f, %.6f\n",
              lossy ? "lossy" : "lossless", a.renorm_rho_max, b.renorm_rho_max, c.renorm_rho_max,
              b.renorm_rho_max / a.renorm_rho_max, c.renorm_rho_max / b.renorm_rho_max);
    ck_assert(a.renorm_rho_max > 0);
    ck_assert_rel(b.renorm_rho_max / a.renorm_rho_max, 4.0, 1e-3, 0);
    ck_assert_rel(c.renorm_rho_max / b.renorm_rho_max, 4.0, 1e-3, 0);
}
END_TEST

/* Monotone in force (0.1 .. 30 N, steel-e2 lossless), zero for the truncated series (which has
 * kc_ratio instead), and the warnings: every block that ends above REISSNER_RENORM_RHO_LIMIT
 * counted (against the per-block value read back), none below; the Kirchhoff–Carrier warning
 * never counted for the renormalised series (its glide is in the resonators) while the truncated
 * series at the same strike counts it. */
START_TEST(rnind_monotone_warnings)
{
    reissner_scene s = scene("renormalised", "8", 0);
    const double F[] = {0.1, 0.3, 1, 3, 10, 30};
    double last = 0;
    for (int i = 0; i < 6; i++) {
        reissner_scene t = s;
        char v[32];
        snprintf(v, sizeof v, "%g", F[i]);
        tu_set(&t, "excite.amplitude", v);
        char err[REISSNER_ERRLEN];
        reissner_model *m;
        reissner_synth *sy;
        ck_assert_msg(reissner_model_create(&t, &m, err) == 0, "%s", err);
        ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
        const size_t n = 14400;
        double *in = malloc(n * sizeof *in), y[256];
        reissner_scene_excitation(&t, t.sample_rate, 0, n, in);
        unsigned long above = 0;
        for (size_t p = 0; p < n; p += 256) {
            double *out[1] = {y};
            ck_assert_int_eq(reissner_synth_process(sy, in + p, out, n - p < 256 ? n - p : 256),
                             REISSNER_OK);
            reissner_synth_status b;
            reissner_synth_get_status(sy, &b);
            if (b.renorm_rho > REISSNER_RENORM_RHO_LIMIT) above++;
        }
        reissner_synth_status st;
        reissner_synth_get_status(sy, &st);
        TU_REPORT("%g N: rho_rn %.4g (max %.4g), %lu warnings; kc max %.3g, %lu kc warnings\n",
                  F[i], st.renorm_rho, st.renorm_rho_max, st.renorm_rho_warnings,
                  st.kc_ratio_max, st.kc_warnings);
        ck_assert_msg(st.renorm_rho_max > last, "%g N: rho_rn max %g after %g", F[i],
                      st.renorm_rho_max, last);
        last = st.renorm_rho_max;
        ck_assert_uint_eq(st.renorm_rho_warnings, above);
        ck_assert_uint_eq(st.renorm_rho_warnings > 0, st.renorm_rho_max > REISSNER_RENORM_RHO_LIMIT);
        ck_assert_uint_eq(st.kc_warnings, 0);
        if (F[i] == 30) { /* far above the limit; lossless: every block from the strike's end */
            ck_assert_uint_ge(st.renorm_rho_warnings, n / 256 - 1);
            ck_assert(st.kc_ratio_max > 1);
        }
        if (F[i] == 0.1) ck_assert_uint_eq(st.renorm_rho_warnings, 0);
        free(in);
        reissner_synth_free(sy);
        reissner_model_free(m);
    }
    reissner_scene t = scene("truncated", "8", 0);
    const reissner_synth_status st = run(&t, 3.0, 4800);
    ck_assert(st.renorm_rho == 0 && st.renorm_rho_max == 0 && st.renorm_rho_warnings == 0);
    ck_assert(st.kc_warnings > 0); /* lossless: kc_ratio infinite */
}
END_TEST

/* While the input is active (D25 in MATH §10): the indicator is evaluated every 1024 samples
 * (RS_RENORM_INTERVAL · RS_RENORM_RHO_EVERY) on the state's amplitude estimate, so that a
 * continuous input (Pd's signal inlet) has one.  A sine of 100 Hz (between modes 1 and 2) for
 * 0.2 s, never zero: ρ_rn > 0 from the block after the first 1024 samples on, and it scales as F²
 * (a forced linear motion: 4 within 1e-3 between 0.01 and 0.02 N; at 0.05 and 0.1 N it is 3.97,
 * the coupling shifting the response of the modes next to 100 Hz). */
START_TEST(rnind_continuous_input)
{
    reissner_scene s = scene("renormalised", "8", 1);
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    const size_t n = 9600;
    double *in = malloc(n * sizeof *in), y[256], rho[2];
    for (int k = 0; k < 2; k++) {
        const double F = 0.01 * (k + 1);
        for (size_t i = 0; i < n; i++) in[i] = F * sin(2 * RS_PI * 100.0 * (i + 0.5) / s.sample_rate);
        reissner_synth_reset(sy);
        reissner_synth_status st;
        for (size_t p = 0; p < n; p += 256) {
            double *out[1] = {y};
            ck_assert_int_eq(reissner_synth_process(sy, in + p, out, n - p < 256 ? n - p : 256),
                             REISSNER_OK);
            reissner_synth_get_status(sy, &st);
            if (p >= RS_RENORM_INTERVAL * RS_RENORM_RHO_EVERY) ck_assert_msg(st.renorm_rho > 0, "no indicator at sample %zu", p);
        }
        rho[k] = st.renorm_rho;
        TU_REPORT("continuous input, %g N at 100 Hz: rho_rn %.5g at the end (max %.5g)\n", F,
                  st.renorm_rho, st.renorm_rho_max);
    }
    ck_assert_rel(rho[1] / rho[0], 4.0, 1e-3, 0);
    free(in);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

/* The calibration (reissner-bench --domain, ACCURACY.md): at small strikes the renormalised order
 * 1's error against the exact reference is the non-resonant part ρ_rn measures.  steel-e2, 8
 * modes, lossless, x2 at 0.3, 1 N over 0.3 s (0.1 s quick), the reference at its defaults:
 * measured error − 20 log10 ρ_rn = −1.7 dB (−2.1 at 0.1 and 0.3 N; +5.5 at 3 N, where the
 * remaining frequency error's phase takes over).  Asserted: within [−5, +1] dB. */
START_TEST(rnind_against_reference)
{
    const size_t NS = tu_quick() ? 4800 : 14400;
    reissner_scene s = scene("truncated", "8", 0);
    tu_set(&s, "excite.amplitude", "1");
    char err[REISSNER_ERRLEN];
    double *in = malloc(NS * sizeof *in), *ref = malloc(NS * sizeof *ref),
           *y = malloc(NS * sizeof *y);
    reissner_scene_excitation(&s, s.sample_rate, 0, NS, in);
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    double *op[1] = {ref};
    ck_assert_int_eq(reissner_reference_process(r, in, op, NS), REISSNER_OK);
    reissner_reference_free(r);
    reissner_scene rs = scene("renormalised", "8", 0);
    tu_set(&rs, "excite.amplitude", "1");
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&rs, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    double *out[1] = {y};
    ck_assert_int_eq(reissner_synth_process(sy, in, out, NS), REISSNER_OK);
    reissner_synth_status st;
    reissner_synth_get_status(sy, &st);
    double a = 0, e = 0;
    for (size_t i = 0; i < NS; i++) a += ref[i] * ref[i], e += (y[i] - ref[i]) * (y[i] - ref[i]);
    const double db = 10 * log10(e / a), d = db - 20 * log10(st.renorm_rho_max);
    TU_REPORT("1 N, %.0f ms: error %.1f dB, rho_rn %.4g (%.1f dB): error - rho_rn %.1f dB\n",
              1e3 * NS / s.sample_rate, db, st.renorm_rho_max, 20 * log10(st.renorm_rho_max), d);
    ck_assert_msg(d > -5 && d < 1, "error %.1f dB against rho_rn %.4g: %.1f dB", db,
                  st.renorm_rho_max, d);
    free(in), free(ref), free(y);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

Suite *rnindicator_suite(void)
{
    Suite *s = suite_create("rnindicator");
    TCase *tc = tcase_create("rnindicator");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, rnind_closed_form);
    tcase_add_loop_test(tc, rnind_scaling, 0, 2);
    tcase_add_test(tc, rnind_monotone_warnings);
    tcase_add_test(tc, rnind_continuous_input);
    tcase_add_test(tc, rnind_against_reference);
    suite_add_tcase(s, tc);
    return s;
}

/* Tests of the renormalised series' plan (MATH §10, D26): Γ with the pairs that cannot matter to
 * the design strike skipped, within synth.tolerance's share, against the full Γ (every pair, the
 * second method: rs_renorm_gamma); synth.tolerance = 0 exact; the pair count shrinks with a
 * looser tolerance; Γ computed once per plan (the chosen feeding set's model takes the first
 * build's Γ, which is what a fresh computation gives).  No timing here (the bench, ACCURACY.md). */
#include <string.h>
#include "testutil.h"
#include "reissner/synth.h"
#include "internal.h"
#include "model.h"
#include "renorm.h"

/* steel-e2, 32 modes (the full Γ in 0.2 s; 64 modes take 2 s), lossless, x2 at 0.3 and the
 * support's transverse force (the displacement weighs the low modes, the force the high ones) */
static reissner_scene scene(double F, const char *tol)
{
    reissner_scene s;
    char v[32];
    reissner_scene_default(&s);
    tu_set(&s, "synth.modes", "32");
    tu_set(&s, "loss.sigma0", "0");
    tu_set(&s, "loss.sigma1", "0");
    tu_set(&s, "listen.quantity", "x2, support.f2");
    tu_set(&s, "listen.position", "0.3, 0");
    tu_set(&s, "synth.series", "renormalised");
    tu_set(&s, "synth.tolerance", tol);
    snprintf(v, sizeof v, "%.17g", F);
    tu_set(&s, "excite.amplitude", v);
    return s;
}

/* m's outputs for its scene's strike over n samples (y: n_out × n) */
static void render(const reissner_model *m, size_t n, double *y)
{
    char err[REISSNER_ERRLEN];
    reissner_synth *sy;
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    double *in = malloc(n * sizeof *in), *op[REISSNER_MAX_OUTPUTS];
    const reissner_scene *s = reissner_model_scene(m);
    reissner_scene_excitation(s, s->sample_rate, 0, n, in);
    for (int o = 0; o < m->n_out; o++) op[o] = y + (size_t)o * n;
    ck_assert_int_eq(reissner_synth_process(sy, in, op, n), REISSNER_OK);
    free(in);
    reissner_synth_free(sy);
}

/* The full Γ of m's renormalised modes (every pair: rs_renorm_gamma), rn_n² */
static double *full_gamma(const reissner_model *m)
{
    char err[REISSNER_ERRLEN];
    const size_t nn = (size_t)m->rn_n * (size_t)m->rn_n;
    double *G = malloc(nn * sizeof *G);
    ck_assert_msg(rs_renorm_gamma(&m->scene, &m->modal, m->rn_n, m->rn_mode, G, NULL, err) == 0,
                  "%s", err);
    return G;
}

/* The restricted Γ's render against the full Γ's, at 1 and 3 N (lossless 0.3 s, where a phase
 * error grows without decay): every output within the skipped pairs' budget, synth.tolerance −
 * 6 dB (rs_gamma_budget_db: −66 dB at the default −60 dB).  The bound D26 enforces holds on its
 * estimate of Γ (RS_RENORM_GEST R_kj √|Γ_kk Γ_jj|, 12 times Kirchhoff–Carrier's away from a
 * resonance), so the render is measured, not the estimate (32 modes: about −150/−118 dB at 1 N,
 * −140/−105 dB at 3 N on x2/support.f2; the margin is wide where the engine holds, and the test
 * would catch an estimate or a budget that stopped bounding the render).  The plan must skip pairs (else the test proves nothing) and keep the computed ones
 * exactly (bit-identical to the full Γ's entries; the skipped ones are 0). */
START_TEST(rnplan_render_budget)
{
    static const double force[] = {1.0, 3.0};
    const double F = force[_i];
    char err[REISSNER_ERRLEN];
    reissner_scene s = scene(F, "-60");
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    const int n = m->rn_n, tp = n * (n - 1) / 2;
    ck_assert_int_gt(n, 30);
    ck_assert_int_lt(m->rn_pairs, tp);
    ck_assert_int_gt(m->rn_pairs, 0);
    ck_assert(m->rn_budget_db == rs_gamma_budget_db(-60.0));
    double *G = full_gamma(m);
    int kept = 0;
    for (int a = 0; a < n; a++) {
        ck_assert(m->rn_gamma[(size_t)a * n + a] == G[(size_t)a * n + a]);
        for (int b = a + 1; b < n; b++) {
            const double r1 = m->rn_gamma[(size_t)a * n + b], r2 = m->rn_gamma[(size_t)b * n + a];
            if (r1 == 0 && r2 == 0 && (G[(size_t)a * n + b] != 0 || G[(size_t)b * n + a] != 0))
                continue; /* skipped */
            ck_assert(r1 == G[(size_t)a * n + b] && r2 == G[(size_t)b * n + a]);
            kept++;
        }
    }
    ck_assert_int_eq(kept, m->rn_pairs);
    const size_t ns = (size_t)(0.3 * s.sample_rate);
    const int no = m->n_out;
    double *yr = malloc((size_t)no * ns * sizeof *yr), *yf = malloc((size_t)no * ns * sizeof *yf);
    render(m, ns, yr);
    memcpy(m->rn_gamma, G, (size_t)n * (size_t)n * sizeof *G);
    render(m, ns, yf);
    const double budget = pow(10.0, rs_gamma_budget_db(-60.0) / 20.0);
    for (int o = 0; o < no; o++) {
        double e = 0, a = 0;
        for (size_t i = 0; i < ns; i++) {
            const double d = yr[(size_t)o * ns + i] - yf[(size_t)o * ns + i];
            e += d * d, a += yf[(size_t)o * ns + i] * yf[(size_t)o * ns + i];
        }
        ck_assert(a > 0);
        TU_REPORT("%g N, output %d: %d of %d pairs, restricted against full %.1f dB (budget %.1f)",
                  F, o, m->rn_pairs, tp, 10.0 * log10(e / a), 20.0 * log10(budget));
        ck_assert_msg(sqrt(e / a) <= budget, "%g N, output %d: %.1f dB over the budget %.1f dB", F,
                      o, 10.0 * log10(e / a), 20.0 * log10(budget));
    }
    free(yr), free(yf), free(G);
    reissner_model_free(m);
}
END_TEST

/* synth.tolerance = 0 keeps every pair: Γ bit-identical to rs_renorm_gamma's (the plan of
 * before D26), the count n(n − 1)/2; excite.kind = signal (no design strike) too. */
START_TEST(rnplan_tolerance0_exact)
{
    char err[REISSNER_ERRLEN];
    for (int c = 0; c < 2; c++) {
        reissner_scene s = scene(3.0, c ? "-60" : "0");
        if (c) tu_set(&s, "excite.kind", "signal");
        reissner_model *m;
        ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
        const int n = m->rn_n;
        ck_assert_int_eq(m->rn_pairs, n * (n - 1) / 2);
        ck_assert(!isfinite(m->rn_budget_db));
        double *G = full_gamma(m);
        ck_assert(memcmp(G, m->rn_gamma, (size_t)n * (size_t)n * sizeof *G) == 0);
        free(G);
        reissner_model_free(m);
    }
}
END_TEST

/* The pair count shrinks as synth.tolerance loosens (the budget, −6 dB, with it), and grows with
 * the strike (the shift Γ A² grows as F²): strictly, between the ends of the range. */
START_TEST(rnplan_pairs_shrink)
{
    static const char *tol[] = {"-150", "-100", "-60", "-30", "-10"};
    char err[REISSNER_ERRLEN];
    int last = 1 << 30, first = 0;
    for (size_t t = 0; t < sizeof tol / sizeof *tol; t++) {
        reissner_scene s = scene(1.0, tol[t]);
        reissner_model *m;
        ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
        TU_REPORT("synth.tolerance = %s: %d of %d pairs", tol[t], m->rn_pairs,
                  m->rn_n * (m->rn_n - 1) / 2);
        ck_assert_int_le(m->rn_pairs, last);
        if (t == 0) first = m->rn_pairs;
        last = m->rn_pairs;
        reissner_model_free(m);
    }
    ck_assert_int_lt(last, first);
    int p[2];
    for (int f = 0; f < 2; f++) {
        reissner_scene s = scene(f ? 10.0 : 0.3, "-60");
        reissner_model *m;
        ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
        p[f] = m->rn_pairs;
        reissner_model_free(m);
    }
    ck_assert_int_lt(p[0], p[1]);
}
END_TEST

/* Γ once per plan: at order 2 the plan measures the feeding set on the every-mode model and
 * builds the chosen set's (plan.c), which takes the first build's Γ (rs_model_rebuild).  That Γ
 * must be what the chosen set's model computes itself (Γ does not depend on the feeding set:
 * rs_model_build of the same Kfeed computes it afresh), bit for bit, and so the order-1 plan's. */
START_TEST(rnplan_once_per_plan)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s = scene(1.0, "-40"); /* 24 modes: the feeding set k <= 13 */
    tu_set(&s, "synth.modes", "24");
    tu_set(&s, "synth.order", "2");
    tu_set(&s, "listen.quantity", "x2, support.f1");
    reissner_model *m, *f, *o1;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    const int kf = m->modal.set.Kfeed;
    TU_REPORT("order 2: Kfeed %d of K %d, %d of %d pairs", kf, m->modal.set.K, m->rn_pairs,
              m->rn_n * (m->rn_n - 1) / 2);
    ck_assert_int_lt(kf, m->modal.set.K); /* the rebuild happened */
    ck_assert_msg(rs_model_build(&s, kf, 0, &f, err) == 0, "%s", err);
    reissner_scene s1 = s;
    tu_set(&s1, "synth.order", "1");
    ck_assert_msg(reissner_model_create(&s1, &o1, err) == 0, "%s", err);
    const int n = m->rn_n;
    ck_assert_int_eq(f->rn_n, n);
    ck_assert_int_eq(o1->rn_n, n);
    ck_assert_int_eq(f->rn_pairs, m->rn_pairs);
    ck_assert(memcmp(f->rn_gamma, m->rn_gamma, (size_t)n * (size_t)n * sizeof(double)) == 0);
    ck_assert(memcmp(o1->rn_gamma, m->rn_gamma, (size_t)n * (size_t)n * sizeof(double)) == 0);
    reissner_model_free(m), reissner_model_free(f), reissner_model_free(o1);
}
END_TEST

Suite *rnplan_suite(void)
{
    Suite *s = suite_create("rnplan");
    TCase *tc = tcase_create("rnplan");
    tcase_set_timeout(tc, 600);
    tcase_add_loop_test(tc, rnplan_render_budget, 0, 2);
    tcase_add_test(tc, rnplan_tolerance0_exact);
    tcase_add_test(tc, rnplan_pairs_shrink);
    tcase_add_test(tc, rnplan_once_per_plan);
    suite_add_tcase(s, tc);
    return s;
}

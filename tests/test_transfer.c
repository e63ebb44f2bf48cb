/* Tests of reissner_synth_transfer (transfer.h): carrying a ringing order-1 state into another
 * plan, as the Pd external does at every re-plan.
 *
 * Truths: for changes that keep the mode shapes (positions, loss, sample rate) the projection is
 * the identity, so the carried state equals the source state to rounding (P_ii = 1 from the mass
 * normalisation, 1e-12); for a tension change the displacement field is carried, so the value at
 * a point just after the change equals the value just before within the change of the main
 * branch's mode shape and of one sample's motion; a lower cutoff drops the modes above it (the
 * dropped energy is reported). */
#include <string.h>
#include "testutil.h"

/* Print measured values (REISSNER_VERBOSE=1). */
static int verbose_(void)
{
    const char *v = getenv("REISSNER_VERBOSE");
    return v && *v && *v != '0';
}
#define REPORT(...) \
    do { \
        if (verbose_()) fprintf(stderr, __VA_ARGS__); \
    } while (0)
#include "reissner/reissner.h"

typedef struct {
    reissner_model *m;
    reissner_synth *s;
} rig;

static rig rig_make(const char *const *kv)
{
    char err[REISSNER_ERRLEN];
    reissner_scene sc;
    reissner_scene_default(&sc);
    ck_assert(reissner_scene_set(&sc, "listen.quantity", "b2 support.f2", err) == REISSNER_OK);
    ck_assert(reissner_scene_set(&sc, "listen.position", "0.3 0", err) == REISSNER_OK);
    for (int i = 0; kv && kv[i]; i += 2)
        ck_assert_msg(reissner_scene_set(&sc, kv[i], kv[i + 1], err) == REISSNER_OK, "%s", err);
    rig r;
    ck_assert_msg(reissner_model_create(&sc, &r.m, err) == REISSNER_OK, "%s", err);
    ck_assert_msg(reissner_synth_create(r.m, &r.s, err) == REISSNER_OK, "%s", err);
    return r;
}

static void rig_free(rig *r)
{
    reissner_synth_free(r->s);
    reissner_model_free(r->m);
}

/* Strike (the scene's pulse) and ring for n samples. */
static void ring(rig *r, size_t n)
{
    double *in = calloc(n, sizeof *in), *y0 = calloc(n, sizeof *y0), *y1 = calloc(n, sizeof *y1);
    double *out[2] = {y0, y1};
    reissner_scene_excitation(reissner_model_scene(r->m), reissner_model_sample_rate(r->m), 0, n,
                              in);
    ck_assert(reissner_synth_process(r->s, in, out, n) == REISSNER_OK);
    free(in), free(y0), free(y1);
}

/* Max |η_b − η_a| over a's modes, matched by (family, branch, k); *scale = max |η_a|. */
static double state_diff(const rig *a, const rig *b, double *scale)
{
    const reissner_modal *ma = reissner_model_modal(a->m), *mb = reissner_model_modal(b->m);
    double *ea = calloc((size_t)ma->n, sizeof *ea), *eb = calloc((size_t)mb->n, sizeof *eb);
    reissner_mode_index *ib;
    char err[REISSNER_ERRLEN];
    ck_assert(reissner_mode_index_create(b->m, &ib, err) == REISSNER_OK);
    ck_assert(reissner_synth_get_state(a->s, 1, ea, NULL) == REISSNER_OK);
    ck_assert(reissner_synth_get_state(b->s, 1, eb, NULL) == REISSNER_OK);
    double d = 0, s = 0;
    for (int j = 0; j < ma->n; j++) {
        const reissner_mode *md = &ma->modes[j];
        if (!md->dynamic) continue;
        int i = reissner_mode_index_find(ib, md->family, md->branch, md->k);
        ck_assert_msg(i >= 0, "mode %d has no counterpart", j);
        d = fmax(d, fabs(ea[j] - eb[i]));
        s = fmax(s, fabs(ea[j]));
    }
    reissner_mode_index_free(ib);
    free(ea), free(eb);
    *scale = s;
    return d;
}

START_TEST(transfer_identity_cases)
{
    static const char *const same[] = {NULL};
    static const char *const pos[] = {"excite.position", "0.31", "listen.position", "0.4 0",
                                      NULL};
    static const char *const loss[] = {"loss.t60_low", "3", NULL};
    static const char *const rate[] = {"synth.sample_rate", "44100", NULL};
    static const char *const order2[] = {"synth.order", "2", "synth.modes", "8", NULL};
    const char *const *cases[] = {same, pos, loss, rate, order2};
    const char *names[] = {"same scene", "positions", "loss", "sample rate", "order 2"};
    for (int c = 0; c < 5; c++) {
        static const char *const cap8[] = {"synth.modes", "8", NULL};
        rig a = rig_make(c == 4 ? cap8 : NULL), b = rig_make(cases[c]);
        ring(&a, 3000);
        reissner_transfer_info info;
        char err[REISSNER_ERRLEN];
        ck_assert_msg(reissner_synth_transfer(b.s, b.m, a.s, a.m, &info, err) == REISSNER_OK,
                      "%s", err);
        double scale, d = state_diff(&a, &b, &scale);
        int nd = reissner_model_modal(a.m)->n_dynamic;
        REPORT("transfer %s: carried %d of %d, max |eta' - eta| = %.3g (of %.3g)\n",
                names[c], info.carried, nd, d, scale);
        ck_assert_msg(scale > 0 && d <= 1e-12 * scale, "%s: %g of %g", names[c], d, scale);
        ck_assert_int_eq(info.dropped, 0);
        ck_assert(info.e_src > 0 && info.e_dropped == 0);
        if (c != 4) ck_assert_int_eq(info.carried, nd);
        rig_free(&a), rig_free(&b);
    }
}
END_TEST

START_TEST(transfer_tension_keeps_the_field)
{
    static const char *const t72[] = {"string.tension", "72", NULL};
    rig a = rig_make(NULL), b = rig_make(t72);
    ring(&a, 2400); /* 50 ms after the strike */
    reissner_transfer_info info;
    char err[REISSNER_ERRLEN];
    ck_assert(reissner_synth_transfer(b.s, b.m, a.s, a.m, &info, err) == REISSNER_OK);
    double ya[2], yb[2], *oa[2] = {&ya[0], &ya[1]}, *ob[2] = {&yb[0], &yb[1]}, z = 0;
    ck_assert(reissner_synth_process(a.s, &z, oa, 1) == REISSNER_OK);
    ck_assert(reissner_synth_process(b.s, &z, ob, 1) == REISSNER_OK);
    REPORT("transfer tension 70 -> 72 N: b2(0.3) %.6g -> %.6g (rel %.3g)\n", ya[0],
            yb[0], fabs(yb[0] - ya[0]) / fabs(ya[0]));
    ck_assert(fabs(ya[0]) > 1e-6);
    ck_assert_rel(yb[0], ya[0], 1e-3, 0);
    rig_free(&a), rig_free(&b);
}
END_TEST

START_TEST(transfer_cutoff_drops)
{
    static const char *const cut[] = {"synth.cutoff", "5000", NULL};
    rig a = rig_make(NULL), b = rig_make(cut);
    ring(&a, 500);
    reissner_mode_index *ia, *ib;
    char err[REISSNER_ERRLEN];
    ck_assert(reissner_mode_index_create(a.m, &ia, err) == REISSNER_OK);
    ck_assert(reissner_mode_index_create(b.m, &ib, err) == REISSNER_OK);
    /* modes in model order: family, then k, then branch; k = 0 has only the shear branch */
    ck_assert_int_eq(reissner_mode_index_find(ia, REISSNER_FAM_PLANE2, REISSNER_BRANCH_SHEAR, 0),
                     0);
    ck_assert_int_eq(reissner_mode_index_find(ia, REISSNER_FAM_PLANE2, REISSNER_BRANCH_MAIN, 1),
                     1);
    ck_assert_int_eq(reissner_mode_index_find(ia, REISSNER_FAM_PLANE2, REISSNER_BRANCH_MAIN, 0),
                     -1);
    ck_assert_int_eq(reissner_mode_index_find(ia, REISSNER_FAM_AXIAL, REISSNER_BRANCH_MAIN, 1),
                     -1);
    ck_assert_int_eq(reissner_synth_transfer_indexed(b.s, ib, a.s, ib, NULL), REISSNER_EINVAL);
    reissner_transfer_info info;
    ck_assert(reissner_synth_transfer_indexed(b.s, ib, a.s, ia, &info) == REISSNER_OK);
    int na = reissner_model_modal(a.m)->n_dynamic, nb = reissner_model_modal(b.m)->n_dynamic;
    REPORT("transfer cutoff 20 k -> 5 kHz: carried %d, dropped %d (of %d), energy "
                    "dropped %.3g of %.3g\n", info.carried, info.dropped, na, info.e_dropped,
            info.e_src);
    ck_assert_int_eq(info.carried, nb);
    ck_assert_int_eq(info.dropped, na - nb);
    ck_assert(info.e_dropped > 0 && info.e_dropped < info.e_src);
    reissner_mode_index_free(ia);
    reissner_mode_index_free(ib);
    rig_free(&a), rig_free(&b);
}
END_TEST

Suite *transfer_suite(void)
{
    Suite *s = suite_create("transfer");
    TCase *tc = tcase_create("transfer");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, transfer_identity_cases);
    tcase_add_test(tc, transfer_tension_keeps_the_field);
    tcase_add_test(tc, transfer_cutoff_drops);
    suite_add_tcase(s, tc);
    return s;
}

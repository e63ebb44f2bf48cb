/* Tests of the light keys (reissner_scene_key_weight, reissner_scene_heavy_difference) against what
 * they promise: for every key of the scene table, a running synth retuned to a scene that differs
 * in that key alone (reissner_synth_retune) either renders what a synth of a fresh plan of that
 * scene renders, with the same modes, or refuses naming the key.  The truth is the fresh plan
 * (reissner_model_create on the changed scene), independent of the key table.
 *
 * The new value of each key is derived from its current value as reissner_scene_write gives it
 * (numbers scaled or shifted, lists moved, names from a list of every enumerated value), the first
 * candidate that reissner_scene_set accepts, that validates, that changes the written scene and
 * that plans.  scene.preset is the one key set in the struct: reissner_scene_set("preset") resets
 * the whole scene to the preset, which is a change of every key, not of one. */
#include <string.h>
#include "testutil.h"
#include "reissner/model.h"
#include "reissner/scene.h"
#include "reissner/synth.h"

#define REPORT TU_REPORT

#define NS 256 /* samples rendered per comparison */

static void sset(reissner_scene *s, const char *key, const char *value)
{
    char err[REISSNER_ERRLEN];
    ck_assert_msg(reissner_scene_set(s, key, value, err) == REISSNER_OK, "%s = %s: %s", key,
                  value, err);
}

/* The scene as reissner_scene_write gives it, in a malloc'd string. */
static char *scene_text(const reissner_scene *s)
{
    FILE *f = tmpfile();
    ck_assert_ptr_nonnull(f);
    reissner_scene_write(s, f);
    long n = ftell(f);
    ck_assert(n > 0);
    char *t = malloc((size_t)n + 1);
    rewind(f);
    ck_assert(fread(t, 1, (size_t)n, f) == (size_t)n);
    t[n] = '\0';
    fclose(f);
    return t;
}

/* The written value of key "section.key" (a commented line counts: the derived σ0/σ1 in T60 mode),
 * without the unit comment, into v. */
static void key_value(const reissner_scene *s, const char *key, char *v, size_t n)
{
    char sec[32], hdr[40], *text = scene_text(s);
    const char *dot = strchr(key, '.');
    ck_assert_ptr_nonnull(dot);
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - key), key);
    const char *name = dot + 1, *p;
    v[0] = '\0';
    snprintf(hdr, sizeof hdr, "[%s]\n", sec);
    p = strcmp(sec, "scene") == 0 ? text : strstr(text, hdr);
    ck_assert_msg(p != NULL, "%s: no section", key);
    for (p = strchr(p, '\n'); p && *p; p = strchr(p + 1, '\n')) {
        const char *l = p + 1;
        if (*l == '[') break;
        if (strncmp(l, "; ", 2) == 0) l += 2;
        size_t nl = strlen(name);
        if (strncmp(l, name, nl) == 0 && strncmp(l + nl, " = ", 3) == 0) {
            const char *b = l + nl + 3, *e = strchr(b, '\n');
            const char *u = strstr(b, " ; ");
            if (u && (!e || u < e)) e = u;
            size_t len = e ? (size_t)(e - b) : strlen(b);
            snprintf(v, n, "%.*s", (int)len, b);
            free(text);
            return;
        }
    }
    free(text);
    ck_abort_msg("%s: not written", key);
}

static int is_number(const char *t, double *x)
{
    char *e;
    if (!*t) return 0;
    *x = strtod(t, &e);
    return *e == '\0';
}

/* Candidate new values of a key whose written value is cur, into c[] (at most 24). */
static int candidates(const char *cur, char c[][128])
{
    static const char *const words[] = {"fixed",      "free",    "strike", "signal", "force",
                                        "torque",     "dead",    "follower", "zoh",  "foh",
                                        "volterra",   "reference", "auto", "quadrature", "fft",
                                        "tensor",     "all",     "on",     "off",
                                        "stiff",      "collocation", "truncated", "renormalised",
                                        "cubic"};
    static const char *const qtys[] = {"b3", "b2.vel", "b1", "support.f2", "support.f1"};
    int k = 0;
    double x;
    if (!*cur) { /* an empty text: excite.file */
        snprintf(c[k++], 128, "strike.wav");
    } else if (is_number(cur, &x)) {
        int integral = strpbrk(cur, ".eE") == NULL;
        if (x == 0) {
            static const char *const z[] = {"0.001", "4", "1", "0.5"};
            for (int i = 0; i < 4; i++) snprintf(c[k++], 128, "%s", z[i]);
        } else { /* integers shifted first (a real key written as an integer takes them too) */
            static const double f[] = {1.1, 0.9, 0.5, 2.0};
            if (integral) {
                snprintf(c[k++], 128, "%.17g", x + 1);
                snprintf(c[k++], 128, "%.17g", x - 1);
            }
            for (int i = 0; i < 4; i++) snprintf(c[k++], 128, "%.17g", f[i] * x);
        }
    } else if (strchr(cur, ',')) { /* a list: positions (numbers) or quantities */
        char first[64];
        const char *rest = strchr(cur, ',');
        snprintf(first, sizeof first, "%.*s", (int)(rest - cur), cur);
        if (is_number(first, &x)) { /* every position moved: x -> 0.9 x + 0.05 */
            char buf[128] = "";
            const char *p = cur;
            while (p && *p) {
                char *e;
                double y = strtod(p, &e);
                size_t u = strlen(buf);
                snprintf(buf + u, sizeof buf - u, "%s%.17g", u ? ", " : "", 0.9 * y + 0.05);
                p = strchr(e, ',');
                if (p) p++;
            }
            snprintf(c[k++], 128, "%s", buf);
        } else { /* the first quantity replaced */
            for (size_t i = 0; i < sizeof qtys / sizeof *qtys; i++)
                if (strcmp(qtys[i], first) != 0) snprintf(c[k++], 128, "%s%s", qtys[i], rest);
        }
    } else if (strchr(cur, ' ')) { /* a direction */
        static const char *const d[] = {"0 0.6 0.8", "0 0 1", "1 0 0", "0 1 0"};
        for (int i = 0; i < 4; i++) snprintf(c[k++], 128, "%s", d[i]);
    } else { /* a name */
        for (size_t i = 0; i < sizeof words / sizeof *words; i++)
            if (strcmp(words[i], cur) != 0) snprintf(c[k++], 128, "%s", words[i]);
    }
    return k;
}

/* s2 = base with key i changed to a valid, different value that plans (model into *m2);
 * 0 if no candidate does.  The value used into val. */
static int changed_scene(const reissner_scene *base, int i, reissner_scene *s2,
                         reissner_model **m2, char *val, size_t nv)
{
    char key[48], cur[2048], cand[24][128], err[REISSNER_ERRLEN];
    reissner_scene_key_name(i, key, sizeof key);
    char *t0 = scene_text(base);
    int found = 0;
    if (strcmp(key, "scene.preset") == 0) { /* the name alone (see the head of the file) */
        const char *const *pn = reissner_preset_names();
        for (int j = 0; pn[j] && !found; j++) {
            if (strcmp(pn[j], base->preset) == 0) continue;
            *s2 = *base;
            snprintf(s2->preset, sizeof s2->preset, "%s", pn[j]);
            snprintf(val, nv, "%.64s (the name only)", pn[j]);
            found = reissner_model_create(s2, m2, err) == REISSNER_OK;
        }
        free(t0);
        return found;
    }
    key_value(base, key, cur, sizeof cur);
    int nc = candidates(cur, cand);
    for (int c = 0; c < nc && !found; c++) {
        reissner_scene v;
        *s2 = *base;
        if (reissner_scene_set(s2, key, cand[c], err) != REISSNER_OK) continue;
        v = *s2;
        if (reissner_scene_validate(&v, err) != REISSNER_OK) continue;
        char *t1 = scene_text(s2);
        int differs = strcmp(t0, t1) != 0;
        free(t1);
        if (!differs) continue;
        if (reissner_model_create(s2, m2, err) != REISSNER_OK) {
            REPORT("  %s = %s does not plan: %s\n", key, cand[c], err);
            continue;
        }
        snprintf(val, nv, "%.120s (was %.120s)", cand[c], cur);
        found = 1;
    }
    free(t0);
    return found;
}

static void render(const reissner_model *m, reissner_synth *sy, const double *in, double **out)
{
    ck_assert_int_eq(reissner_synth_process(sy, in, out, NS), REISSNER_OK);
    (void)m;
}

static double **outs_alloc(int n)
{
    double **o = calloc((size_t)n, sizeof *o);
    for (int c = 0; c < n; c++) o[c] = calloc(NS, sizeof **o);
    return o;
}

static void outs_free(double **o, int n)
{
    for (int c = 0; c < n; c++) free(o[c]);
    free(o);
}

/* The base: the default scene at synth.order = order, synth.modes = 8, listening to a transverse
 * displacement inside the string and a support force (so that listen.position moves something):
 * the transverse one at order 1, the axial one at order 2 (silent at order 1: the F² path). */
static reissner_scene base_scene(int order)
{
    reissner_scene s;
    char v[8];
    reissner_scene_default(&s);
    snprintf(v, sizeof v, "%d", order);
    sset(&s, "synth.order", v);
    sset(&s, "synth.modes", "8");
    sset(&s, "listen.position", "0.3, 0");
    sset(&s, "listen.quantity", order > 1 ? "b2, support.f1" : "b2, support.f2");
    return s;
}

static void every_key_case(int order)
{
    char err[REISSNER_ERRLEN], key[48], val[300];
    reissner_scene s1 = base_scene(order);
    reissner_model *m1;
    ck_assert_msg(reissner_model_create(&s1, &m1, err) == REISSNER_OK, "%s", err);
    const int n1 = reissner_model_modal(m1)->n, no = reissner_model_n_outputs(m1);
    int n_light = 0, n_heavy = 0, n_skip = 0, n_bitwise = 0;
    REPORT("retune vs replan, order %d, %d modes:\n", order, n1);
    for (int i = 0; i < reissner_scene_key_count(); i++) {
        reissner_scene s2;
        reissner_model *m2 = NULL;
        reissner_scene_key_name(i, key, sizeof key);
        if (!changed_scene(&s1, i, &s2, &m2, val, sizeof val)) {
            /* only string.area/inertia/polar: nonzero needs radius = 0, a change of two keys
             * (synth.series plans at every order: MATH §10) */
            REPORT("  %-22s skipped: no valid different value plans\n", key);
            ck_assert_msg(strcmp(key, "string.area") == 0 || strcmp(key, "string.inertia") == 0 ||
                              strcmp(key, "string.polar") == 0,
                          "%s: no candidate value (the test's candidates need extending)", key);
            n_skip++;
            continue;
        }
        reissner_synth *a, *b;
        ck_assert_msg(reissner_synth_create(m1, &a, err) == REISSNER_OK, "%s", err);
        reissner_status st = reissner_synth_retune(a, &s2, err);
        if (st == REISSNER_EUNSUP) {
            char want[80];
            snprintf(want, sizeof want, "retune: %s differs", key);
            ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "%s = %s: refused as \"%s\"", key,
                          val, err);
            REPORT("  %-22s = %s: heavy (refused)\n", key, val);
            n_heavy++;
        } else {
            ck_assert_msg(st == REISSNER_OK, "%s = %s: retune status %d: %s", key, val, (int)st,
                          err);
            const int n2 = reissner_model_modal(m2)->n;
            ck_assert_msg(n1 == n2, "%s = %s: retuned, keeps %d modes where a fresh plan has %d",
                          key, val, n1, n2);
            ck_assert_int_eq(reissner_model_n_outputs(m2), no);
            ck_assert_msg(reissner_synth_create(m2, &b, err) == REISSNER_OK, "%s", err);
            /* the changed scene's strike (the base's if the change silences it: kind = signal) */
            double in[NS], peak_in = 0;
            reissner_scene_excitation(&s2, s2.sample_rate, 0, NS, in);
            for (int j = 0; j < NS; j++) peak_in = fmax(peak_in, fabs(in[j]));
            if (peak_in == 0) reissner_scene_excitation(&s1, s1.sample_rate, 0, NS, in);
            double **ya = outs_alloc(no), **yb = outs_alloc(no);
            render(m1, a, in, ya);
            render(m2, b, in, yb);
            double worst = 0;
            int bitwise = 1;
            for (int c = 0; c < no; c++) {
                double pk = 0, e = 0;
                for (int j = 0; j < NS; j++) {
                    pk = fmax(pk, fabs(yb[c][j]));
                    e = fmax(e, fabs(ya[c][j] - yb[c][j]));
                    if (ya[c][j] != yb[c][j]) bitwise = 0;
                }
                ck_assert_msg(pk > 0, "%s = %s: output %d silent", key, val, c);
                ck_assert_msg(e <= 1e-12 * pk, "%s = %s: output %d differs from a fresh plan by "
                              "%.3g of its peak %.3g", key, val, c, e, pk);
                worst = fmax(worst, e / pk);
            }
            REPORT("  %-22s = %s: light, %s (%.2g of the peak)\n", key, val,
                   bitwise ? "bitwise" : "not bitwise", worst);
            n_light++;
            n_bitwise += bitwise;
            outs_free(ya, no);
            outs_free(yb, no);
            reissner_synth_free(b);
        }
        reissner_synth_free(a);
        reissner_model_free(m2);
    }
    REPORT("order %d: %d light (%d bitwise), %d heavy, %d skipped of %d keys\n", order, n_light,
           n_bitwise, n_heavy, n_skip, reissner_scene_key_count());
    ck_assert_int_eq(n_light + n_heavy + n_skip, reissner_scene_key_count());
    ck_assert(n_light > 0 && n_heavy > 0);
    reissner_model_free(m1);
}

START_TEST(every_key_order1) { every_key_case(1); }
END_TEST
START_TEST(every_key_order2) { every_key_case(2); }
END_TEST

/* The bug that the key table fixes: reference.cap caps the synth's modes of the families reached
 * at order 2 (the axial ones, from a transverse strike), so 0 -> 4 changes the plan (33 modes to
 * 21 at synth.modes = 8); retune accepted it and kept 33. */
START_TEST(reference_cap_is_heavy)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s1 = base_scene(2), s2 = s1;
    sset(&s2, "reference.cap", "4");
    reissner_model *m1, *m2;
    reissner_synth *a;
    ck_assert_msg(reissner_model_create(&s1, &m1, err) == REISSNER_OK, "%s", err);
    ck_assert_msg(reissner_model_create(&s2, &m2, err) == REISSNER_OK, "%s", err);
    REPORT("reference.cap 0 -> 4: %d modes -> %d\n", reissner_model_modal(m1)->n,
           reissner_model_modal(m2)->n);
    ck_assert_int_ne(reissner_model_modal(m1)->n, reissner_model_modal(m2)->n);
    ck_assert_msg(reissner_synth_create(m1, &a, err) == REISSNER_OK, "%s", err);
    ck_assert_int_eq(reissner_synth_retune(a, &s2, err), REISSNER_EUNSUP);
    const char *want = "retune: reference.cap differs";
    ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "%s", err);
    reissner_synth_free(a);
    reissner_model_free(m1);
    reissner_model_free(m2);
}
END_TEST

/* The table's enumeration and comparison: names unique and settable, a scene has no heavy
 * difference from itself (every preset), the light-key text names each light key. */
START_TEST(key_table)
{
    char a[48], b[48], text[1024];
    const int n = reissner_scene_key_count();
    ck_assert_int_gt(n, 40);
    reissner_scene_light_keys_text(text, sizeof text);
    for (int i = 0; i < n; i++) {
        reissner_scene_key_name(i, a, sizeof a);
        ck_assert_msg(strchr(a, '.') != NULL, "key %d: %s", i, a);
        for (int j = 0; j < i; j++) ck_assert_str_ne(a, reissner_scene_key_name(j, b, sizeof b));
        if (reissner_scene_key_weight(i) != REISSNER_KEY_HEAVY) {
            /* as itself, as section.*, or as one of section.a/b/c */
            char sec[48];
            const char *dot = strchr(a, '.');
            snprintf(sec, sizeof sec, "%.*s.*", (int)(dot - a), a);
            ck_assert_msg(strstr(text, a) || strstr(text, sec) || strstr(text, dot + 1),
                          "%s not in \"%s\"", a, text);
        }
    }
    ck_assert_str_eq(reissner_scene_key_name(n, a, sizeof a), "");
    ck_assert_int_eq(reissner_scene_key_weight(-1), REISSNER_KEY_HEAVY);
    ck_assert_int_eq(reissner_scene_heavy_difference(NULL, NULL), -1);
    for (const char *const *p = reissner_preset_names(); *p; p++) {
        reissner_scene s, t;
        char err[REISSNER_ERRLEN];
        ck_assert_int_eq(reissner_scene_preset(&s, *p, err), REISSNER_OK);
        t = s;
        ck_assert_int_eq(reissner_scene_heavy_difference(&s, &t), -1);
    }
    REPORT("light keys: %s\n", text);
}
END_TEST

Suite *retune_suite(void)
{
    Suite *s = suite_create("retune");
    TCase *tc = tcase_create("keys");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, key_table);
    tcase_add_test(tc, reference_cap_is_heavy);
    tcase_add_test(tc, every_key_order1);
    tcase_add_test(tc, every_key_order2);
    suite_add_tcase(s, tc);
    return s;
}

/* The feeding set (MATH §6): which modes feed the products of orders >= 2, chosen at plan time
 * from synth.tolerance and the design strike.
 *
 * - the key: default -60 dB, 0 = every mode feeds, out-of-range values refused by name;
 * - synth.feed, the set given (feed_key): the auto plan's choices given reproduce its samples bit
 *   for bit; above K every mode feeds;
 * - the selection: a tighter tolerance never feeds fewer modes; at 0 every input-family mode
 *   feeds; the predicted share is within the budget;
 * - accuracy, the promise itself: on the full mode set the planned run (its feeding set and its
 *   source interval) is within its tolerance of the run where every mode feeds at every step, on
 *   support.f1 and support.f2, orders 2 and 3, at 0.03, 0.3 and 1 N, on three presets (a steel
 *   string, the nylon string, a bar), over 60 ms; and within 3 dB of the errors the plan
 *   measured (scene amplitude, strike + 20 ms; feeding and interval added in power);
 * - the runtime report: the design strike stays within the budget, a click (far richer in high
 *   modes than the 1 ms strike) is counted in feed_warnings;
 * - determinism: two renders in separate processes (fft strategy, order 2) give the same samples
 *   bit for bit (FFTW_ESTIMATE plans: the same arithmetic in every process). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "reissner/reissner.h"
#include "testutil.h"

START_TEST(tolerance_key)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    ck_assert_close(s.tolerance, -60.0, 0);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.tolerance", "-5", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "synth.tolerance"));
    ck_assert_ptr_nonnull(strstr(err, "-5"));
    ck_assert_int_eq(reissner_scene_set(&s, "synth.tolerance", "-300", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "synth.tolerance"));
    ck_assert_int_eq(reissner_scene_set(&s, "synth.tolerance", "nan", err), REISSNER_EINVAL);
    tu_set(&s, "synth.tolerance", "0");
    tu_set(&s, "synth.tolerance", "-200");
    tu_set(&s, "synth.tolerance", "-10");
}
END_TEST

/* Feeding modes of the default scene at order 2 for a tolerance (Kfeed into *kf). */
static int feeding(const char *tol, int *kf, double *drop_db, int *K)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    tu_set(&s, "synth.order", "2");
    tu_set(&s, "synth.tolerance", tol);
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    int n = reissner_model_feeding(m, kf, drop_db, NULL);
    if (K) *K = reissner_model_modal(m)->set.K;
    reissner_model_free(m);
    return n;
}

START_TEST(feeding_selection)
{
    int kf0, kf40, kf60, kf80, K;
    double d0, d40, d60, d80;
    feeding("0", &kf0, &d0, &K);
    feeding("-40", &kf40, &d40, NULL);
    feeding("-60", &kf60, &d60, NULL);
    feeding("-80", &kf80, &d80, NULL);
    ck_assert_int_eq(kf0, K);      /* every mode feeds */
    ck_assert(isinf(d0) && d0 < 0);
    ck_assert_int_lt(kf60, K);     /* the default strike needs fewer than the 64 that ring */
    ck_assert_int_le(kf40, kf60);  /* tighter: never fewer */
    ck_assert_int_le(kf60, kf80);
    /* the error the plan measured is within the tolerance */
    double p40, p60, p80;
    reissner_scene sc;
    char err[REISSNER_ERRLEN];
    const char *tols[3] = {"-40", "-60", "-80"};
    double *pp[3] = {&p40, &p60, &p80};
    for (int i = 0; i < 3; i++) {
        reissner_scene_default(&sc);
        tu_set(&sc, "synth.order", "2");
        tu_set(&sc, "synth.tolerance", tols[i]);
        reissner_model *m;
        ck_assert_msg(reissner_model_create(&sc, &m, err) == 0, "%s", err);
        reissner_model_feeding(m, NULL, NULL, pp[i]);
        reissner_model_free(m);
    }
    ck_assert(p40 <= -40 && p60 <= -60 && p80 <= -80);
}
END_TEST

#define NS 2880 /* 60 ms at 48 kHz */

/* Per-order outputs of a preset's strike with extra keys (render_kv, below); render() is the
 * feeding set's: tolerance tol, every step. */
static void render_kv(const char *preset, int order, double amp, const char *const (*kv)[2],
                      int nkv, const double *input, double *tot, double *nl, int *lat, int *D,
                      double *pred, double *feed_pred);

/* Render a preset's strike at order N, amplitude A, tolerance tol, everything else the plan's
 * (the feeding set, the source interval: at tolerance 0 every mode feeds, every step): y[c] the
 * output of channel c (support.f2, support.f1), nl[c] its orders >= 2; *pred_db the plan's
 * measured errors (feeding and interval, added in power), *lat the latency. */
static void render(const char *preset, int order, double amp, const char *tol, double *y,
                   double *nl, double *pred_db, int *lat)
{
    const char *const kv[][2] = {{"synth.tolerance", tol}};
    double feed, time;
    int D;
    render_kv(preset, order, amp, kv, 1, NULL, y, nl, lat, &D, &time, &feed);
    *pred_db = 10 * log10((isfinite(feed) ? pow(10, feed / 10) : 0) +
                          (D > 1 && isfinite(time) ? pow(10, time / 10) : 0) + 1e-300);
}

/* The error of y against r, shifted by sh samples (y later), relative to ref, in dB. */
static double rel_db(const double *y, const double *r, const double *ref, size_t n, int sh)
{
    double e = 0, a = 0;
    for (size_t i = 0; i + (size_t)sh < n; i++) {
        const double d = y[i + (size_t)sh] - r[i];
        e += d * d, a += ref[i] * ref[i];
    }
    return a > 0 ? 10 * log10(e / a + 1e-300) : -300;
}

START_TEST(capped_within_tolerance)
{
    static const char *const presets[] = {"steel-e2", "nylon-g3", "steel-bar"};
    static const double amps[] = {0.03, 0.3, 1.0};
    static double y[2 * NS], r[2 * NS], ny[2 * NS], nr[2 * NS];
    const int np = tu_quick() ? 1 : 3;
    for (int p = 0; p < np; p++)
        for (int order = 2; order <= 3; order++)
            for (int a = 0; a < 3; a++) {
                double pred, pred0;
                int lr, ly;
                render(presets[p], order, amps[a], "0", r, nr, &pred0, &lr);
                render(presets[p], order, amps[a], "-60", y, ny, &pred, &ly);
                ck_assert(ly >= lr && ly - lr < 16); /* the source interval's chunk, later */
                for (int c = 0; c < 2; c++) {
                    /* against the output (the tolerance's reference) and against the orders
                     * >= 2 themselves (the prediction's) */
                    double e = rel_db(y + c * NS, r + c * NS, r + c * NS, NS, ly - lr);
                    double enl = rel_db(ny + c * NS, nr + c * NS, nr + c * NS, NS, ly - lr);
                    if (getenv("REISSNER_VERBOSE"))
                        fprintf(stderr, "feeding: %s order %d %g N %s: error %.1f dB re the "
                                        "output (tolerance -60), %.1f dB re orders >= 2 "
                                        "(predicted %.1f)\n",
                                presets[p], order, amps[a], c ? "support.f1" : "support.f2", e,
                                enl, pred);
                    ck_assert_msg(e <= -60.0, "%s order %d %g N channel %d: %.1f dB > -60",
                                  presets[p], order, amps[a], c, e);
                    /* the plan measured the error at the scene's amplitude over the strike and
                     * 20 ms: 60 ms and other amplitudes stay within 3 dB of it */
                    ck_assert_msg(e <= pred + 3.0, "%s order %d %g N channel %d: %.1f dB above "
                                                   "the plan's measured %.1f dB",
                                  presets[p], order, amps[a], c, e, pred);
                }
            }
}
END_TEST

START_TEST(runtime_report)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    tu_set(&s, "synth.order", "2");
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    static double in[NS], y0[NS], y1[NS];
    double *out[2] = {y0, y1};
    reissner_scene_excitation(reissner_model_scene(m), reissner_model_sample_rate(m), 0, NS, in);
    for (size_t i = 0; i < NS; i += 256)
        reissner_synth_process(sy, in + i, (double *[]){y0 + i, y1 + i}, NS - i < 256 ? NS - i : 256);
    reissner_synth_status st;
    reissner_synth_get_status(sy, &st);
    ck_assert_uint_eq(st.feed_warnings, 0); /* the design strike */
    ck_assert(st.feed_share_max > 0 && st.feed_share_max <= st.feed_budget);
    reissner_synth_reset(sy);
    memset(in, 0, sizeof in);
    in[10] = 1.0; /* a click: its spectrum is flat, the strike's falls above 1 kHz */
    ck_assert_int_eq(reissner_synth_process(sy, in, out, NS), 0);
    reissner_synth_get_status(sy, &st);
    ck_assert_uint_gt(st.feed_warnings, 0);
    ck_assert(st.feed_share_max > st.feed_budget);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

static const char *bin(void)
{
    const char *b = getenv("REISSNER_BIN");
    return b && *b ? b : "build/bin";
}

/* The sample data of a sound file (all channels interleaved) into a malloc'd buffer. */
static double *read_samples(const char *path, sf_count_t *n)
{
    SF_INFO info;
    memset(&info, 0, sizeof info);
    SNDFILE *f = sf_open(path, SFM_READ, &info);
    ck_assert_msg(f != NULL, "%s: %s", path, sf_strerror(NULL));
    *n = info.frames * info.channels;
    double *y = malloc((size_t)*n * sizeof *y);
    ck_assert(y != NULL);
    ck_assert_int_eq(sf_read_double(f, y, *n), *n);
    sf_close(f);
    return y;
}

START_TEST(renders_deterministic)
{
    char dir[] = "/tmp/reissner-feed-XXXXXX", cmd[1024], a[128], b[128];
    ck_assert(mkdtemp(dir) != NULL);
    snprintf(a, sizeof a, "%s/a.wav", dir);
    snprintf(b, sizeof b, "%s/b.wav", dir);
    for (int i = 0; i < 2; i++) {
        snprintf(cmd, sizeof cmd,
                 "%s/reissner-render --quiet --set synth.order=2 --set synth.strategy=fft "
                 "--set synth.duration=0.05 --format float -o %s",
                 bin(), i ? b : a);
        ck_assert_int_eq(system(cmd), 0);
    }
    sf_count_t na, nb;
    double *ya = read_samples(a, &na), *yb = read_samples(b, &nb);
    ck_assert_int_eq(na, nb);
    ck_assert_int_gt(na, 1000);
    ck_assert(memcmp(ya, yb, (size_t)na * sizeof *ya) == 0);
    double peak = 0;
    for (sf_count_t i = 0; i < na; i++) peak = fmax(peak, fabs(ya[i]));
    ck_assert(peak > 0);
    free(ya);
    free(yb);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}
END_TEST


/* synth.hold = cubic and synth.source_interval (D12): ranges, and the pair refused together. */
START_TEST(interval_keys)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    ck_assert_int_eq(s.synth_hold, REISSNER_HOLD_CUBIC);
    ck_assert_int_eq(s.source_interval, 0);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.source_interval", "17", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "synth.source_interval"));
    ck_assert_ptr_nonnull(strstr(err, "17"));
    ck_assert_int_eq(reissner_scene_set(&s, "synth.source_interval", "-1", err), REISSNER_EINVAL);
    /* the cubic is a hold of the internal sources only */
    ck_assert_int_ne(reissner_scene_set(&s, "excite.hold", "cubic", err), REISSNER_OK);
    ck_assert_ptr_nonnull(strstr(err, "excite.hold"));
    tu_set(&s, "synth.source_interval", "4");
    tu_set(&s, "synth.hold", "foh");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "synth.source_interval = 4"));
    ck_assert_ptr_nonnull(strstr(err, "synth.hold = cubic"));
    tu_set(&s, "synth.source_interval", "1");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
}
END_TEST

/* The plan of a preset at an order and strike amplitude, listening to support.f2 and
 * support.f1, with the extra keys kv. */
static reissner_model *plan_kv(const char *preset, int order, double amp,
                               const char *const (*kv)[2], int nkv)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN], v[32];
    ck_assert_int_eq(reissner_scene_preset(&s, preset, err), 0);
    snprintf(v, sizeof v, "%d", order);
    tu_set(&s, "synth.order", v);
    snprintf(v, sizeof v, "%g", amp);
    tu_set(&s, "excite.amplitude", v);
    tu_set(&s, "listen.quantity", "support.f2 support.f1");
    for (int i = 0; i < nkv; i++) tu_set(&s, kv[i][0], kv[i][1]);
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    return m;
}

/* Per-order outputs (2 channels × order) of a scene with extra keys, and the synth's latency. */
static void render_kv(const char *preset, int order, double amp, const char *const (*kv)[2],
                      int nkv, const double *input, double *tot, double *nl, int *lat, int *D,
                      double *pred, double *feed_pred)
{
    char err[REISSNER_ERRLEN];
    reissner_model *m = plan_kv(preset, order, amp, kv, nkv);
    reissner_synth *sy;
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    if (D) *D = reissner_model_source_interval(m, pred);
    if (feed_pred) reissner_model_feeding(m, NULL, NULL, feed_pred);
    static double in[NS], parts[6][NS];
    if (input) memcpy(in, input, sizeof in);
    else reissner_scene_excitation(reissner_model_scene(m), reissner_model_sample_rate(m), 0, NS, in);
    double *out[6];
    for (int q = 0; q < 2 * order; q++) out[q] = parts[q];
    ck_assert_int_eq(reissner_synth_process_orders(sy, in, out, NS), 0);
    for (int c = 0; c < 2; c++)
        for (int i = 0; i < NS; i++) {
            double a = 0;
            for (int k = 2; k <= order; k++) a += parts[c * order + k - 1][i];
            if (nl) nl[c * NS + i] = a;
            tot[c * NS + i] = a + parts[c * order][i];
        }
    *lat = reissner_synth_latency(sy);
    reissner_synth_free(sy);
    reissner_model_free(m);
}

/* synth.feed (the feeding set given, not measured; reissner-sweep pins it): out-of-range values
 * refused by name, value and range; a plan given the auto plan's choices (synth.feed = its Kfeed,
 * synth.source_interval = its D) renders the auto plan's samples bit for bit (the same build, no
 * measurement) and reports the set with no measured error; a value above K feeds every mode
 * (the samples of synth.tolerance = 0); with the set given and the interval auto, the interval's
 * measured error is within all of the tolerance less 3 dB. 32 modes a family, 60 ms. */
START_TEST(feed_key)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN], kfs[16], Ds[16];
    reissner_scene_default(&s);
    ck_assert_int_eq(s.feed, 0);
    static const char *const bad[] = {"-1", "100001", "2.5", "x"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ck_assert_int_eq(reissner_scene_set(&s, "synth.feed", bad[i], err), REISSNER_EINVAL);
        ck_assert_msg(strstr(err, "synth.feed") && strstr(err, bad[i]) &&
                          strstr(err, "0 to 100000"),
                      "%s", err);
    }
    tu_set(&s, "synth.feed", "100000");
    /* the auto plan's choices */
    const char *const autokv[][2] = {{"synth.modes", "32"}};
    reissner_model *m = plan_kv("steel-e2", 2, 0.3, autokv, 1);
    int kf0, kf1;
    double ferr0, ferr1, terr;
    const int nf0 = reissner_model_feeding(m, &kf0, NULL, &ferr0);
    const int Dauto = reissner_model_source_interval(m, NULL), K = reissner_model_modal(m)->set.K;
    reissner_model_free(m);
    TU_REPORT("feed_key: auto plan: Kfeed %d of K = %d (%d modes feed, %.1f dB), D = %d\n", kf0,
              K, nf0, ferr0, Dauto);
    ck_assert_msg(kf0 < K && Dauto > 1, "the auto plan feeds every mode or takes D = 1: no test");
    /* the choices given: the same samples, nothing measured */
    snprintf(kfs, sizeof kfs, "%d", kf0);
    snprintf(Ds, sizeof Ds, "%d", Dauto);
    const char *const pinkv[][2] = {{"synth.modes", "32"}, {"synth.feed", kfs},
                                    {"synth.source_interval", Ds}};
    m = plan_kv("steel-e2", 2, 0.3, pinkv, 3);
    ck_assert_int_eq(reissner_model_feeding(m, &kf1, NULL, &ferr1), nf0);
    ck_assert_int_eq(kf1, kf0);
    ck_assert(ferr1 == -INFINITY);
    char *sum = NULL;
    size_t sn = 0;
    FILE *mf = open_memstream(&sum, &sn);
    reissner_model_print_summary(m, mf);
    fclose(mf);
    ck_assert_msg(strstr(sum, "(given: synth.feed = ") != NULL, "%s", sum);
    free(sum);
    reissner_model_free(m);
    static double ya[2 * NS], yb[2 * NS];
    int la, lb;
    render_kv("steel-e2", 2, 0.3, autokv, 1, NULL, ya, NULL, &la, NULL, NULL, NULL);
    render_kv("steel-e2", 2, 0.3, pinkv, 3, NULL, yb, NULL, &lb, NULL, NULL, NULL);
    ck_assert_int_eq(la, lb);
    ck_assert_msg(memcmp(ya, yb, sizeof ya) == 0, "synth.feed = %d, source_interval = %d: the "
                  "samples differ from the auto plan's", kf0, Dauto);
    /* the set given, the interval auto: budgeted with all of the tolerance (-60 dB) less 3 dB */
    const char *const givenkv[][2] = {{"synth.modes", "32"}, {"synth.feed", kfs}};
    m = plan_kv("steel-e2", 2, 0.3, givenkv, 2);
    const int Dgiven = reissner_model_source_interval(m, &terr);
    reissner_model_free(m);
    TU_REPORT("feed_key: synth.feed = %d, interval auto: D = %d, measured %.1f dB (budget "
              "-63 dB)\n", kf0, Dgiven, terr);
    ck_assert_msg(Dgiven >= 1 && terr <= -63.0, "D = %d, %.1f dB", Dgiven, terr);
    /* above K: every mode, the samples of synth.tolerance = 0 (both at every step) */
    const char *const allkv[][2] = {{"synth.modes", "32"}, {"synth.feed", "100000"},
                                    {"synth.source_interval", "1"}};
    const char *const tol0kv[][2] = {{"synth.modes", "32"}, {"synth.tolerance", "0"},
                                     {"synth.source_interval", "1"}};
    m = plan_kv("steel-e2", 2, 0.3, allkv, 3);
    reissner_model_feeding(m, &kf1, NULL, NULL);
    ck_assert_int_eq(kf1, K);
    reissner_model_free(m);
    render_kv("steel-e2", 2, 0.3, allkv, 3, NULL, ya, NULL, &la, NULL, NULL, NULL);
    render_kv("steel-e2", 2, 0.3, tol0kv, 3, NULL, yb, NULL, &lb, NULL, NULL, NULL);
    ck_assert_int_eq(la, lb);
    ck_assert_msg(memcmp(ya, yb, sizeof ya) == 0, "synth.feed = 100000: not every mode feeding");
}
END_TEST

/* The plan's source interval keeps its promise beyond its window (D12): the auto choice against
 * every step (source_interval = 1), 60 ms (the plan measured the design strike and 20 ms), at the
 * design amplitude and at 3× it, orders 2 and 3: within its budget of the output (what the
 * feeding set's measured error leaves of synth.tolerance, in power, less 3 dB), +3 dB (the
 * window and the amplitude differ from the plan's), and within 3 dB of the plan's own figure.
 * The later run is compared shifted by its extra latency. */
START_TEST(interval_within_budget)
{
    static const char *const presets[] = {"steel-e2", "nylon-g3", "steel-bar"};
    static const char *const one[][2] = {{"synth.source_interval", "1"}};
    static double a[2 * NS], b[2 * NS];
    const int np = tu_quick() ? 1 : 3;
    int chosen_above_1 = 0;
    const int top = tu_quick() ? 2 : 3, na = tu_quick() ? 1 : 2; /* valgrind: the core case */
    for (int p = 0; p < np; p++)
        for (int order = 2; order <= top; order++)
            for (int ia = 0; ia < na; ia++) {
                const double amp = ia ? 0.9 : 0.3;
                int la, lb, D;
                double pred, feed;
                render_kv(presets[p], order, amp, NULL, 0, NULL, a, NULL, &la, &D, &pred, &feed);
                /* the budget, restated: 10^(-60/10) less the feeding set's share, -3 dB */
                const double rest = 1e-6 - (isfinite(feed) ? pow(10, feed / 10) : 0);
                ck_assert(rest > 0);
                const double budget = 10 * log10(rest) - 3.0;
                render_kv(presets[p], order, amp, one, 1, NULL, b, NULL, &lb, NULL, NULL, NULL);
                chosen_above_1 += D > 1;
                const int sh = la - lb;
                ck_assert(sh >= 0 && sh < 16);
                for (int c = 0; c < 2; c++) {
                    double e = 0, n = 0;
                    for (int i = 0; i + sh < NS; i++) {
                        const double d = a[c * NS + i + sh] - b[c * NS + i];
                        e += d * d, n += b[c * NS + i] * b[c * NS + i];
                    }
                    const double db = n > 0 ? 10 * log10(e / n + 1e-300) : -300;
                    if (getenv("REISSNER_VERBOSE"))
                        fprintf(stderr, "interval: %s order %d %g N D = %d channel %d: %.1f dB "
                                        "(plan %.1f)\n",
                                presets[p], order, amp, D, c, db, pred);
                    ck_assert_msg(db <= budget + 3.0, "%s order %d %g N D %d ch %d: %.1f dB "
                                  "(budget %.1f dB)", presets[p], order, amp, D, c, db, budget);
                    ck_assert_msg(db <= pred + 3.0, "%s order %d %g N D %d ch %d: %.1f dB, plan "
                                  "%.1f dB", presets[p], order, amp, D, c, db, pred);
                    if (D > 1) ck_assert(pred <= budget);
                }
            }
    ck_assert_int_gt(chosen_above_1, 0); /* the interval is used somewhere */
}
END_TEST

/* While the input is active every chunk replays its steps with the FOH: under a continuous input
 * (a white-noise signal) source_interval = 4 with the cubic hold equals source_interval = 1 with
 * the FOH sample for sample, shifted by its chunk's latency (⌈3/M⌉ samples). */
START_TEST(interval_replay_is_foh)
{
    static double noise[NS], a[2 * NS], b[2 * NS];
    unsigned r = 1;
    for (int i = 0; i < NS; i++) {
        r = r * 1103515245u + 12345u;
        noise[i] = 0.05 * ((double)(r >> 8) / (double)(1u << 24) - 0.5) + 0.01; /* never 0 */
    }
    static const char *const cub[][2] = {{"synth.source_interval", "4"}, {"synth.modes", "16"}};
    static const char *const foh[][2] = {{"synth.hold", "foh"}, {"synth.modes", "16"}};
    for (int order = 2; order <= 3; order++) {
        int la, lb;
        render_kv("steel-e2", order, 0.3, cub, 2, noise, a, NULL, &la, NULL, NULL, NULL);
        render_kv("steel-e2", order, 0.3, foh, 2, noise, b, NULL, &lb, NULL, NULL, NULL);
        const int sh = la - lb;
        ck_assert_int_eq(sh, (3 + order - 1) / order); /* M = N by default */
        for (int c = 0; c < 2; c++)
            for (int i = 0; i + sh < NS; i++)
                ck_assert_msg(a[c * NS + i + sh] == b[c * NS + i],
                              "order %d channel %d sample %d: %.17g vs %.17g", order, c, i,
                              a[c * NS + i + sh], b[c * NS + i]);
    }
}
END_TEST

Suite *feeding_suite(void)
{
    Suite *s = suite_create("feeding");
    TCase *tc = tcase_create("feeding");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, tolerance_key);
    tcase_add_test(tc, feeding_selection);
    tcase_add_test(tc, capped_within_tolerance);
    tcase_add_test(tc, runtime_report);
    tcase_add_test(tc, renders_deterministic);
    tcase_add_test(tc, interval_keys);
    tcase_add_test(tc, feed_key);
    tcase_add_test(tc, interval_within_budget);
    tcase_add_test(tc, interval_replay_is_foh);
    suite_add_tcase(s, tc);
    return s;
}

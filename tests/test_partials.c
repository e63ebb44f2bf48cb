/* Partial estimation (reissner/partials.h) on noise-free synthetic sums of damped sinusoids:
 *   x[n] = Σ a_k e^{−σ_k t} cos(2π f_k t + φ_k), t = n/fs, 48 kHz, 2 s, T60 = 3 ln10/σ in [0.2, 10] s,
 * amplitudes at t = 0.  Targets (issue #7): frequency within 0.1 cent for partials more than
 * 8 bins (fs/N) apart, amplitude within 0.1 dB, T60 within 2 %.  Measured errors are printed with
 * REISSNER_VERBOSE=1. */
#include <string.h>
#include "testutil.h"
#include "reissner/partials.h"

#define PI 3.14159265358979323846
#define FS 48000.0
#define NSIG 96000

typedef struct {
    double f, a, t60, ph;
} tone;

static void synth(const tone *t, int k, double *x, size_t n)
{
    memset(x, 0, n * sizeof(double));
    for (int i = 0; i < k; i++) {
        double s = 3 * log(10.0) / t[i].t60;
        for (size_t m = 0; m < n; m++) {
            double tt = (double)m / FS;
            x[m] += t[i].a * exp(-s * tt) * cos(2 * PI * t[i].f * tt + t[i].ph);
        }
    }
}

static double worst_c, worst_db, worst_t60;

/* Estimate and compare every tone; the partials found must be exactly the tones. */
static void check_case_at(const tone *t, int k, const char *name, size_t start)
{
    static double x[NSIG];
    synth(t, k, x, NSIG);
    char err[REISSNER_ERRLEN];
    reissner_partials_config c;
    reissner_partials_config_default(&c, FS);
    reissner_analyzer *an;
    ck_assert_msg(reissner_analyzer_create(&c, &an, err) == 0, "%s", err);
    reissner_partial p[64];
    int np = 0;
    ck_assert_msg(reissner_partials_estimate(an, x, NSIG, start, p, 64, &np, err) == 0, "%s", err);
    ck_assert_msg(np == k, "%s: found %d partials, expected %d", name, np, k);
    double mc = 0, mdb = 0, mt = 0;
    for (int i = 0; i < k; i++) {
        int best = 0;
        for (int q = 1; q < np; q++)
            if (fabs(p[q].freq - t[i].f) < fabs(p[best].freq - t[i].f)) best = q;
        double ec = 1200 * log2(p[best].freq / t[i].f);
        double edb = p[best].level_db - 20 * log10(t[i].a);
        double et = p[best].t60 / t[i].t60 - 1;
        mc = fmax(mc, fabs(ec)), mdb = fmax(mdb, fabs(edb)), mt = fmax(mt, fabs(et));
        ck_assert_msg(fabs(ec) < 0.1 && fabs(edb) < 0.1 && fabs(et) < 0.02,
                      "%s: tone %d (%.3f Hz, %.1f dB, T60 %.3f s): found %.5f Hz (%.3g cent), "
                      "%.3f dB (%.3g dB), T60 %.4f s (%.3g)", name, i, t[i].f, 20 * log10(t[i].a),
                      t[i].t60, p[best].freq, ec, p[best].level_db, edb, p[best].t60, et);
        double dph = remainder(p[best].phase - t[i].ph, 2 * PI);
        ck_assert_msg(fabs(dph) < 1e-3, "%s: tone %d phase error %.3g rad", name, i, dph);
    }
    worst_c = fmax(worst_c, mc), worst_db = fmax(worst_db, mdb), worst_t60 = fmax(worst_t60, mt);
    if (getenv("REISSNER_VERBOSE"))
        printf("partials %-14s %d tones: max |err| %.2e cent, %.2e dB, T60 %.2e\n", name, k, mc, mdb, mt);
    reissner_analyzer_free(an);
}

static void check_case(const tone *t, int k, const char *name) { check_case_at(t, k, name, 0); }

START_TEST(partials_random)
{
    unsigned long long seed = 0x9e3779b97f4a7c15ULL;
    const double bin = FS / 8192;
    int ncases = tu_quick() ? 2 : 12;
    for (int cs = 0; cs < ncases; cs++) {
        tone t[8];
        int k = 3 + cs % 6;
        for (int i = 0; i < k; i++) {
            int ok;
            do { /* more than 10 bins from every other tone */
                t[i].f = exp(tu_rand(&seed, log(60.0), log(15000.0)));
                ok = 1;
                for (int q = 0; q < i; q++)
                    if (fabs(t[i].f - t[q].f) < 10 * bin) ok = 0;
            } while (!ok);
            t[i].a = pow(10.0, tu_rand(&seed, -40, 0) / 20);
            t[i].t60 = exp(tu_rand(&seed, log(0.2), log(10.0)));
            t[i].ph = tu_rand(&seed, -PI, PI);
        }
        char name[32];
        snprintf(name, sizeof name, "random %d", cs);
        check_case(t, k, name);
    }
    if (getenv("REISSNER_VERBOSE"))
        printf("partials: worst over the cases %.2e cent, %.2e dB, T60 %.2e\n", worst_c, worst_db, worst_t60);
}
END_TEST

START_TEST(partials_hard)
{
    const double bin = FS / 8192;
    /* close: 8.2 bins apart, equal level, one short */
    tone close[2] = {{1000.0, 1.0, 1.5, 0.3}, {1000.0 + 8.2 * bin, 0.5, 0.4, -1.0}};
    check_case(close, 2, "close 8 bins");
    /* very short and very long T60 */
    tone tl[3] = {{220.0, 1.0, 0.2, 0.1}, {523.25, 0.3, 10.0, 2.0}, {3150.0, 0.1, 0.2, -2.5}};
    check_case(tl, 3, "T60 0.2/10 s");
    /* a partial 60 dB down between two loud ones, 12 bins either side */
    tone lo[3] = {{2000.0, 1.0, 2.0, 0.0}, {2000.0 + 12 * bin, 1e-3, 3.0, 1.0}, {2000.0 + 24 * bin, 1.0, 1.0, 2.0}};
    check_case(lo, 3, "60 dB down");
    /* analysis from 0.05 s on: amplitudes and phases still refer to t = 0 of the array */
    check_case_at(tl, 3, "start 0.05 s", 2400);
}
END_TEST

/* An exact stiff-string series f_k = k f0 √(1 + B k²), k = 1..30: the fit on k ≤ 20 recovers f0 and
 * B to rounding (the line fit in (k², (f_k/k)²) is exact for exact data; tolerance 1e-9 relative
 * on f0, 1e-7 on B, which leaves room for the cancellation in the slope), with the k given and
 * assigned automatically; and from the estimator's partials of that series rendered as damped
 * sinusoids: f0 within 0.01 cent, B within 1e-3 relative.  A relative frequency error ε moves
 * y = (f_k/k)² by 2ε and the slope f0² B by about 6ε f0²/k_max², so B by ≈ 6ε/(B k_max²) ≈ 5ε
 * here: the B tolerance corresponds to ~0.3 cent, the f0 one to 0.01 cent (measured ~1e-12). */
START_TEST(partials_stiff)
{
    char err[REISSNER_ERRLEN];
    const double f0 = 82.117, B = 3.28e-3;
    double f[30];
    int k[30];
    for (int i = 0; i < 30; i++) k[i] = i + 1, f[i] = k[i] * f0 * sqrt(1 + B * k[i] * k[i]);
    double ef0, eB, rms;
    int used;
    ck_assert_msg(reissner_partials_fit_stiff(f, k, 30, 20, &ef0, &eB, &rms, &used, err) == 0, "%s", err);
    ck_assert_int_eq(used, 20);
    ck_assert_rel(ef0, f0, 1e-9, 0);
    ck_assert_rel(eB, B, 1e-7, 0);
    ck_assert(rms < 1e-6);
    ck_assert_msg(reissner_partials_fit_stiff(f, NULL, 30, 20, &ef0, &eB, &rms, &used, err) == 0, "%s", err);
    ck_assert_int_eq(used, 20);
    ck_assert_rel(ef0, f0, 1e-9, 0);
    ck_assert_rel(eB, B, 1e-7, 0);
    /* from estimated partials */
    static double x[NSIG];
    tone t[20];
    for (int i = 0; i < 20; i++) t[i] = (tone){f[i], 1.0 / (i + 1), 3.0 / (1 + 0.1 * i), 0.1 * i};
    synth(t, 20, x, NSIG);
    reissner_partials_config c;
    reissner_partials_config_default(&c, FS);
    reissner_analyzer *an;
    ck_assert(reissner_analyzer_create(&c, &an, err) == 0);
    reissner_partial p[64];
    int np;
    ck_assert_msg(reissner_partials_estimate(an, x, NSIG, 0, p, 64, &np, err) == 0, "%s", err);
    ck_assert_int_eq(np, 20);
    double fm[20];
    for (int i = 0; i < 20; i++) fm[i] = p[i].freq;
    ck_assert(reissner_partials_fit_stiff(fm, NULL, 20, 20, &ef0, &eB, &rms, &used, err) == 0);
    if (getenv("REISSNER_VERBOSE"))
        printf("stiff fit from estimates: f0 %.9g (%.2e cent), B %.6g (rel %.2e), rms %.2e cent\n", ef0,
               1200 * log2(ef0 / f0), eB, eB / B - 1, rms);
    ck_assert(fabs(1200 * log2(ef0 / f0)) < 0.01);
    ck_assert_rel(eB, B, 1e-3, 0);
    reissner_analyzer_free(an);
    /* errors */
    ck_assert(reissner_partials_fit_stiff(f, k, 1, 20, &ef0, &eB, NULL, NULL, err) == REISSNER_EINVAL);
    ck_assert(reissner_partials_fit_stiff(f, k, 30, 1, &ef0, &eB, NULL, NULL, err) == REISSNER_EINVAL);
    ck_assert(strstr(err, "kmax = 1") != NULL);
}
END_TEST

START_TEST(partials_tracks)
{
    char err[REISSNER_ERRLEN];
    static double x[NSIG];
    tone t[3] = {{440.0, 1.0, 1.0, 0}, {1330.0, 0.5, 3.0, 1}, {5000.0, 0.2, 0.5, 2}};
    synth(t, 3, x, NSIG);
    reissner_partials_config c;
    reissner_partials_config_default(&c, FS);
    c.window = 4096;
    c.threshold_db = 60;
    reissner_analyzer *an;
    ck_assert(reissner_analyzer_create(&c, &an, err) == 0);
    const reissner_track *tr;
    int nt;
    ck_assert_msg(reissner_partials_track(an, x, NSIG, 2048, 20, 16, &tr, &nt, err) == 0, "%s", err);
    ck_assert_int_eq(nt, 3);
    for (int i = 0; i < 3; i++) {
        if (getenv("REISSNER_VERBOSE"))
            printf("track %d: %.3f Hz, %d frames, T60 %.4f s (true %.2f), amp %.4f\n", i, tr[i].freq,
                   tr[i].n_frames, tr[i].t60, t[i].t60, tr[i].amp);
        ck_assert(fabs(tr[i].freq - t[i].f) < 0.5);
        /* amplitude per frame follows the decay: the window-decay product biases a frame's level
         * by a constant, so the slope (T60) is right to a few % (5 % allowed) */
        ck_assert_rel(tr[i].t60, t[i].t60, 0.05, 0);
        ck_assert(tr[i].n_frames >= 3);
    }
    reissner_analyzer_free(an);
}
END_TEST

START_TEST(partials_match_phantoms)
{
    char err[REISSNER_ERRLEN];
    reissner_partial p[5];
    memset(p, 0, sizeof p);
    double fr[5] = {100, 230, 330, 130.02, 460};
    for (int i = 0; i < 5; i++) p[i].freq = fr[i], p[i].level_db = -10.0 * i;
    double prim[2] = {100, 230};
    reissner_phantom ph[8];
    int n;
    ck_assert(reissner_partials_phantoms(p, 5, prim, 2, 3, ph, 8, &n, err) == 0);
    /* 330 = 100 + 230, 130.02 ≈ 230 − 100 (0.27 cent), 460 = 2·230, 100/230 = nothing (2·100 = 200 no) */
    ck_assert_int_eq(n, 3);
    ck_assert_int_eq(ph[0].index, 2);
    ck_assert_int_eq(ph[0].sign, 1);
    ck_assert_int_eq(ph[1].index, 3);
    ck_assert_int_eq(ph[1].sign, -1);
    ck_assert_int_eq(ph[2].index, 4);
    ck_assert(ph[2].i == 1 && ph[2].j == 1);
    double mf[3] = {100.05, 229.0, 800}, cents[3];
    int match[3];
    ck_assert_int_eq(reissner_partials_match(p, 5, mf, 3, 10, match, cents, err), 2);
    ck_assert_int_eq(match[0], 0);
    ck_assert_int_eq(match[1], 1);
    ck_assert_int_eq(match[2], -1);
    ck_assert_close(cents[0], 1200 * log2(100 / 100.05), 1e-12);
}
END_TEST

START_TEST(partials_errors)
{
    char err[REISSNER_ERRLEN];
    reissner_partials_config c;
    reissner_partials_config_default(&c, 0);
    reissner_analyzer *an = (reissner_analyzer *)&c;
    ck_assert(reissner_analyzer_create(&c, &an, err) == REISSNER_EINVAL);
    ck_assert(an == NULL);
    ck_assert_msg(strstr(err, "fs = 0") != NULL, "%s", err);
    reissner_partials_config_default(&c, FS);
    c.window = 10;
    ck_assert(reissner_analyzer_create(&c, &an, err) == REISSNER_EINVAL);
    ck_assert_msg(strstr(err, "window = 10") != NULL, "%s", err);
    reissner_partials_config_default(&c, FS);
    c.fmax = FS;
    ck_assert(reissner_analyzer_create(&c, &an, err) == REISSNER_EINVAL);
    ck_assert(reissner_analyzer_create(NULL, &an, err) == REISSNER_EINVAL);
    reissner_partials_config_default(&c, FS);
    c.window = 1024;
    ck_assert(reissner_analyzer_create(&c, &an, err) == 0);
    static double x[4096];
    reissner_partial p[4];
    int np = 7;
    ck_assert(reissner_partials_estimate(an, NULL, 4096, 0, p, 4, &np, err) == REISSNER_EINVAL);
    ck_assert(np == 0);
    ck_assert(reissner_partials_estimate(an, x, 0, 0, p, 4, &np, err) == REISSNER_EINVAL);
    ck_assert(reissner_partials_estimate(an, x, 1000, 0, p, 4, &np, err) == REISSNER_EINVAL);
    ck_assert_msg(strstr(err, "n = 1000") != NULL, "%s", err);
    ck_assert(reissner_partials_estimate(an, x, 4096, 0, p, 0, &np, err) == REISSNER_EINVAL);
    /* silence: no partial, no error */
    ck_assert(reissner_partials_estimate(an, x, 4096, 0, p, 4, &np, err) == 0);
    ck_assert_int_eq(np, 0);
    x[5] = NAN;
    ck_assert(reissner_partials_estimate(an, x, 4096, 0, p, 4, &np, err) == REISSNER_EINVAL);
    x[5] = 0;
    const reissner_track *tr;
    ck_assert(reissner_partials_track(an, x, 4096, 0, 10, 4, &tr, &np, err) == REISSNER_EINVAL);
    ck_assert(reissner_partials_track(an, x, 4096, 512, 0, 4, &tr, &np, err) == REISSNER_EINVAL);
    ck_assert(reissner_partials_track(an, x, 4096, 512, 10, 4, &tr, &np, err) == 0);
    ck_assert_int_eq(np, 0);
    reissner_analyzer_free(an);
    reissner_analyzer_free(NULL);
    ck_assert(reissner_t60_from_sigma(0) == INFINITY);
    ck_assert_close(reissner_t60_from_sigma(3 * log(10.0)), 1.0, 1e-15);
}
END_TEST

Suite *partials_suite(void)
{
    Suite *s = suite_create("partials");
    TCase *tc = tcase_create("estimate");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, partials_random);
    tcase_add_test(tc, partials_hard);
    tcase_add_test(tc, partials_stiff);
    tcase_add_test(tc, partials_tracks);
    tcase_add_test(tc, partials_match_phantoms);
    tcase_add_test(tc, partials_errors);
    suite_add_tcase(s, tc);
    return s;
}

/* The Pure Data external reissner~ in real Pd: the patches of tests/pd/ run under
 * `pd -nogui -noaudio -noprefs` (batch mode, or real time for the storm), record through writesf~,
 * and are compared here with reissner-render.  Needs `make pd` (make check builds it) and the
 * puredata-core package.  Skipped, with the reason printed, under SAN=1 (a sanitized external
 * cannot load into the uninstrumented pd) and under `make valgrind`. */
#define _XOPEN_SOURCE 700
#include <limits.h>
#include <sndfile.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "testutil.h"
#include "reissner/synth.h"

#if defined(__SANITIZE_ADDRESS__)
#define PD_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PD_SANITIZED 1
#endif
#endif
#ifndef PD_SANITIZED
#define PD_SANITIZED 0
#endif

#define PD_SR 44100

static const char *env_or(const char *name, const char *def)
{
    const char *v = getenv(name);
    return v && *v ? v : def;
}

/* Non-zero (and the reason printed) when the Pd tests cannot run here. */
static int pd_skip(const char *test)
{
    const char *why = NULL;
    if (PD_SANITIZED)
        why = "built with AddressSanitizer (SAN=1): a sanitized external cannot be loaded by the "
              "uninstrumented pd binary; `make check` runs these tests";
    else if (getenv("REISSNER_VALGRIND"))
        why = "under valgrind (make valgrind): pd runs as an uninstrumented child; `make check` "
              "runs these tests";
    else if (system("command -v pd >/dev/null 2>&1") != 0)
        why = "no `pd` on the PATH (scripts/install-deps.sh installs puredata-core)";
    if (why) fprintf(stderr, "test_pd: %s skipped: %s\n", test, why);
    return why != NULL;
}

static void copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    ck_assert_msg(a && b, "cannot copy %s to %s", from, to);
    char buf[8192];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, a)) > 0) ck_assert(fwrite(buf, 1, n, b) == n);
    fclose(a);
    fclose(b);
}

typedef struct {
    char dir[PATH_MAX];
    char ext[PATH_MAX];
    char log[PATH_MAX + 16];
} pdrun;

/* A temporary directory holding copies of the given files of tests/pd/. */
static void pd_setup(pdrun *r, const char *const *files)
{
    char ext[PATH_MAX], tmpl[] = "/tmp/reissner-pd-XXXXXX";
    const char *e = env_or("REISSNER_PD_EXTERNAL", "pd_external");
    ck_assert_msg(realpath(e, ext) != NULL, "external directory %s not found", e);
    snprintf(r->ext, sizeof r->ext, "%s", ext);
    char so[PATH_MAX + 32];
    snprintf(so, sizeof so, "%s/reissner~.pd_linux", r->ext);
    struct stat st;
    ck_assert_msg(stat(so, &st) == 0, "%s is missing: run `make pd` (make check does)", so);
    ck_assert(mkdtemp(tmpl) != NULL);
    snprintf(r->dir, sizeof r->dir, "%s", tmpl);
    const char *src = env_or("REISSNER_PD_TESTS", "tests/pd");
    for (int i = 0; files[i]; i++) {
        char a[PATH_MAX + 64], b[PATH_MAX + 64];
        snprintf(a, sizeof a, "%s/%s", src, files[i]);
        snprintf(b, sizeof b, "%s/%s", r->dir, files[i]);
        copy_file(a, b);
    }
    snprintf(r->log, sizeof r->log, "%s/pd.log", r->dir);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Run pd on a patch of the run's directory; returns the wall time.  extra: more pd flags. */
static double pd_run(const pdrun *r, const char *patch, int batch, const char *extra)
{
    char cmd[4 * PATH_MAX];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && timeout 120 pd %s -nogui -noaudio -noprefs -r %d -stderr -path '%s' "
             "-open %s %s > pd.log 2>&1",
             r->dir, batch ? "-batch" : "", PD_SR, r->ext, patch, extra ? extra : "");
    double t0 = now_s();
    int rc = system(cmd);
    double t = now_s() - t0;
    ck_assert_msg(rc == 0, "pd failed (status %d): %s; see %s", rc, cmd, r->log);
    return t;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    ck_assert_msg(f != NULL, "cannot read %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    ck_assert(s && fread(s, 1, (size_t)n, f) == (size_t)n);
    s[n] = 0;
    fclose(f);
    return s;
}

typedef struct {
    int ch;
    sf_count_t n;
    double *x; /* interleaved */
} wav;

static wav wav_read(const char *dir, const char *name)
{
    char p[PATH_MAX + 64];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    SF_INFO info;
    memset(&info, 0, sizeof info);
    SNDFILE *f = sf_open(p, SFM_READ, &info);
    ck_assert_msg(f != NULL, "cannot open %s: %s", p, sf_strerror(NULL));
    wav w = {info.channels, info.frames, malloc(sizeof(double) * (size_t)(info.frames * info.channels + 1))};
    ck_assert(w.x != NULL);
    sf_command(f, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    ck_assert(sf_readf_double(f, w.x, info.frames) == info.frames);
    ck_assert_int_eq(info.samplerate, PD_SR);
    sf_close(f);
    return w;
}

static void render(const pdrun *r, const char *args, const char *out)
{
    char cmd[4 * PATH_MAX];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && '%s/reissner-render' %s --set synth.sample_rate=%d "
             "--set synth.duration=1 -o %s --quiet 2>>render.log",
             r->dir, getenv("REISSNER_BIN_ABS"), args, PD_SR, out);
    ck_assert_msg(system(cmd) == 0, "render failed: %s", cmd);
}

static void bin_abs(void)
{
    char b[PATH_MAX];
    const char *bin = env_or("REISSNER_BIN", "build/bin");
    ck_assert_msg(realpath(bin, b) != NULL, "REISSNER_BIN %s not found", bin);
    setenv("REISSNER_BIN_ABS", b, 1);
}

/* Max |pd − render| over the common frames, relative to the render's peak; checks the length. */
static double compare(const wav *pd, const wav *ref, sf_count_t min_frames, const char *what)
{
    ck_assert_int_eq(pd->ch, ref->ch);
    ck_assert_msg(pd->n >= min_frames, "%s: pd wrote %ld frames, expected >= %ld", what,
                  (long)pd->n, (long)min_frames);
    sf_count_t n = pd->n < ref->n ? pd->n : ref->n;
    double peak = 0, md = 0;
    for (sf_count_t i = 0; i < n * pd->ch; i++) {
        peak = fmax(peak, fabs(ref->x[i]));
        double d = fabs(pd->x[i] - ref->x[i]);
        ck_assert_msg(isfinite(pd->x[i]), "%s: non-finite sample %ld", what, (long)i);
        md = fmax(md, d);
    }
    ck_assert_msg(peak > 0, "%s: the reference is silent", what);
    fprintf(stderr, "test_pd: %s: %ld frames, max |pd - render| = %.3g (%.3g of the peak %.4g)\n",
            what, (long)n, md, md / peak, peak);
    return md / peak;
}

/* Float rounding: both sides compute in double and store 32-bit floats; 4 float ulps of the peak
 * (measured: 0, bit-identical). */
#define PD_TOL (4.0 * 1.1920929e-07)

START_TEST(pd_strike_equals_render)
{
    if (pd_skip("pd_strike_equals_render")) return;
    static const char *const files[] = {"strike.pd", "scene.ini", NULL};
    pdrun r;
    pd_setup(&r, files);
    bin_abs();
    pd_run(&r, "strike.pd", 1, NULL);
    render(&r, "--preset steel-e2", "ref_strike.wav");
    render(&r, "scene.ini", "ref_scene.wav");
    wav a = wav_read(r.dir, "pd_strike.wav"), ra = wav_read(r.dir, "ref_strike.wav");
    wav b = wav_read(r.dir, "pd_scene.wav"), rb = wav_read(r.dir, "ref_scene.wav");
    ck_assert_msg(compare(&a, &ra, 44000, "steel-e2 (2 outlets)") <= PD_TOL, "pd != render");
    ck_assert_msg(compare(&b, &rb, 44000, "scene.ini (b2.vel at 0.3)") <= PD_TOL,
                  "pd != render");
    char *log = slurp(r.log);
    ck_assert_msg(strstr(log, "status: modes 64 129 0"), "no modes status line:\n%s", log);
    /* scene.ini strikes at 0.5 N: beyond the series' domain, the control outlet says so */
    ck_assert_msg(strstr(log, "status: convergence"), "no convergence status:\n%s", log);
    free(log);
    free(a.x), free(ra.x), free(b.x), free(rb.x);
}
END_TEST

START_TEST(pd_bad_messages)
{
    if (pd_skip("pd_bad_messages")) return;
    static const char *const files[] = {"errors.pd", NULL};
    pdrun r;
    pd_setup(&r, files);
    bin_abs();
    pd_run(&r, "errors.pd", 1, NULL);
    char *log = slurp(r.log);
    /* each refused message: a Pd error naming the parameter, the value and the accepted range */
    static const char *const expect[] = {
        "error: reissner~: string.tension = 'abc' is not a number (accepted: 0 to 1e+09 N",
        "error: reissner~: string.tensoin is not a key (did you mean string.tension?",
        "error: reissner~: string.tension = 1e+12 is out of range (accepted: 0 to 1e+09 N",
        "error: reissner~: synth.order = 7 is out of range (accepted: an integer from 1 to 3)",
        "error: reissner~: order: the Volterra order 'foo' needs one number, got a symbol",
        "error: reissner~: synth.cutoff = 30000 Hz is at or above the Nyquist frequency 22050 Hz",
        "error: reissner~: excite.position = 1.5 is out of range (accepted: strictly between 0",
        "error: reissner~: listen.position: item 1 = 2 is out of range",
        "error: reissner~: listen.quantity: item 1: unknown listen quantity 'foo'",
        "error: reissner~: strike: amplitude 'abc' is not a number (accepted: -1e+06 to 1e+06 N",
        "error: reissner~: strike: duration -1 s is out of range (accepted: (0, 10] s)",
        "error: reissner~: preset: preset = 'nope' is not a known preset (accepted: steel-e2",
        "error: reissner~: set synth.sample_rate 48000: reissner~ runs at Pd's sample rate",
        "error: reissner~: set synth.engine reference: the exact reference solver",
        "error: reissner~: set: no key and no value (accepted: set section.key value...",
        "error: reissner~: unknown message 'bogus' (accepted: strike set preset order",
        "error: reissner~: string.tension = 70 N exceeds the yield stress times the area of the section",
        "error: reissner~: listen.quantity = 'b2 b3 b1",
        /* a NaN force before the strike: reset to silence, counted, reported */
        "error: reissner~: a non-finite input or state was met: reset to silence (",
        "status: fault ",
        NULL};
    for (int i = 0; expect[i]; i++)
        ck_assert_msg(strstr(log, expect[i]) != NULL, "missing in pd's output: %s\n--- log:\n%s",
                      expect[i], log);
    /* info on the message side; nothing was planned for the refused messages */
    ck_assert_msg(strstr(log, "reissner~:   plane2   main      64 modes"), "no info:\n%s", log);
    ck_assert_msg(strstr(log, "reissner~: plans: 1 made, 0 coalesced"), "planned:\n%s", log);
    free(log);
    /* ... and the object plays on, unchanged: the strike after the errors equals the render */
    render(&r, "--preset steel-e2", "ref.wav");
    wav a = wav_read(r.dir, "pd_errors.wav"), ra = wav_read(r.dir, "ref.wav");
    ck_assert_msg(compare(&a, &ra, 22000, "after 18 bad messages and a NaN input") <= PD_TOL, "pd != render");
    free(a.x), free(ra.x);
}
END_TEST

typedef struct {
    double peak, dmax, d2max, rms_tail;
} sigstats;

static sigstats stats(const wav *w, int c, sf_count_t from, sf_count_t tail)
{
    sigstats s = {0, 0, 0, 0};
    for (sf_count_t i = from; i < w->n; i++) {
        double y = w->x[i * w->ch + c];
        ck_assert_msg(isfinite(y), "non-finite sample %ld of channel %d", (long)i, c);
        s.peak = fmax(s.peak, fabs(y));
        if (i > from) s.dmax = fmax(s.dmax, fabs(y - w->x[(i - 1) * w->ch + c]));
        if (i > from + 1)
            s.d2max = fmax(s.d2max, fabs(y - 2 * w->x[(i - 1) * w->ch + c] +
                                         w->x[(i - 2) * w->ch + c]));
        if (i >= w->n - tail) s.rms_tail += y * y;
    }
    s.rms_tail = sqrt(s.rms_tail / (double)tail);
    return s;
}

START_TEST(pd_storm)
{
    if (pd_skip("pd_storm")) return;
    static const char *const files[] = {"storm.pd", NULL};
    pdrun r;
    pd_setup(&r, files);
    double wall = pd_run(&r, "storm.pd", 0, NULL); /* real time: 2.35 s of sound */
    struct rusage ru;
    ck_assert(getrusage(RUSAGE_CHILDREN, &ru) == 0); /* this test's children: pd is the largest */
    long rss_kb = ru.ru_maxrss;
    char *log = slurp(r.log);
    const char *p = strstr(log, "reissner~: plans: ");
    ck_assert_msg(p != NULL, "no plans line:\n%s", log);
    unsigned long made = 0, coalesced = 0, failed = 0;
    long alive = -1;
    ck_assert(sscanf(p, "reissner~: plans: %lu made, %lu coalesced (superseded), %lu failed; %ld "
                        "alive", &made, &coalesced, &failed, &alive) == 4);
    ck_assert_msg(!strstr(log, "error:"), "errors in the storm:\n%s", log);
    free(log);
    wav w = wav_read(r.dir, "pd_storm.wav");
    ck_assert_msg(w.n >= (sf_count_t)(2.2 * PD_SR), "only %ld frames", (long)w.n);
    sf_count_t tail = (sf_count_t)(0.1 * PD_SR);
    sigstats s = stats(&w, 0, 0, tail), c = stats(&w, 1, 0, tail);
    fprintf(stderr,
            "test_pd: storm (%.2f s wall): %lu plans made, %lu superseded, %lu failed, %ld "
            "alive at the end; stormed: peak %.3g max|dy| %.3g max|d2y| %.3g; calm twin: peak "
            "%.3g max|dy| %.3g max|d2y| %.3g; pd's peak RSS %ld kB\n",
            wall, made, coalesced, failed, alive, s.peak, s.dmax, s.d2max, c.peak, c.dmax,
            c.d2max, rss_kb);
    /* memory: a plan of steel-e2 is tens of kB, so keeping the ~1500 made would take tens of MB;
     * pd with both objects needs about 10 MB */
    ck_assert_msg(rss_kb < 32 * 1024, "pd's peak RSS %ld kB", rss_kb);
    /* the changes were planned and swapped in, and every retired plan was freed */
    ck_assert_msg(made >= 50, "only %lu plans made", made);
    ck_assert_int_eq(failed, 0);
    ck_assert_msg(alive >= 1 && alive <= 2, "%ld plans alive after the storm", alive);
    /* no glitch: no sample step or curvature beyond what the calm twin (same strikes, no changes)
     * has, with room for the ±7 % tension sweep and the moving strike and listening points */
    ck_assert_msg(s.dmax <= 2.0 * c.dmax, "step %.3g vs calm %.3g", s.dmax, c.dmax);
    ck_assert_msg(s.d2max <= 2.0 * c.d2max, "curvature %.3g vs calm %.3g", s.d2max, c.d2max);
    ck_assert_msg(s.peak <= 3.0 * c.peak && s.peak >= c.peak / 3.0, "peak %.3g vs %.3g", s.peak,
                  c.peak);
    ck_assert_msg(s.rms_tail > 1e-3 * s.peak, "silent after the storm (rms %.3g)", s.rms_tail);
    free(w.x);
}
END_TEST

START_TEST(pd_messages)
{
    if (pd_skip("pd_messages")) return;
    static const char *const files[] = {"messages.pd", "messages.txt", NULL};
    pdrun r;
    pd_setup(&r, files);
    pd_run(&r, "messages.pd", 0, NULL); /* real time, 0.9 s: the plans swap in within ms */
    char *log = slurp(r.log);
    /* the one error: synth.strategy tensor (with twist free, at order 1) passes the scene's
     * checks but fails on the worker, reported on the message side and at the control outlet; the old
     * plan plays on */
    const char *e = strstr(log, "error: reissner~: plan failed: synth.strategy = tensor needs "
                                "synth.order = 2 (the sparse tensors are the order-2 couplings; "
                                "accepted at order 1: auto, quadrature, fft) (the current plan "
                                "keeps running; the scene is back to the one playing)");
    ck_assert_msg(e != NULL, "no plan failure:\n%s", log);
    ck_assert_msg(!strstr(e + 1, "error:") && strstr(log, "error:") == e, "another error:\n%s",
                  log);
    ck_assert_msg(strstr(log, "status: error synth.strategy"), "no error status:\n%s", log);
    /* preset, cutoff and listen were planned and swapped in (modes: 52 for piano-c4 at 44.1
     * kHz, 26 below 8 kHz); info shows the last plan */
    ck_assert_msg(strstr(log, "status: modes 52 105 0"), "no piano-c4 plan:\n%s", log);
    ck_assert_msg(strstr(log, "status: modes 26 53 0"), "no 8 kHz plan:\n%s", log);
    ck_assert_msg(strstr(log, "reissner~: scene: preset piano-c4, order 1, 44100 Hz (internal "
                              "44100 Hz), cutoff 8000 Hz"), "info:\n%s", log);
    free(log);
    wav w = wav_read(r.dir, "pd_messages.wav");
    ck_assert_int_eq(w.ch, 2);
    ck_assert_msg(w.n >= (sf_count_t)(0.79 * PD_SR), "only %ld frames", (long)w.n);
    for (int c = 0; c < 2; c++) {
        /* `reset` at 500 ms: exact silence until the strike at 600 ms, sound after it */
        double quiet = 0, after = 0;
        for (sf_count_t i = 0; i < w.n; i++) {
            double y = w.x[i * 2 + c];
            ck_assert(isfinite(y));
            if (i >= (sf_count_t)(0.505 * PD_SR) && i < (sf_count_t)(0.595 * PD_SR))
                quiet = fmax(quiet, fabs(y));
            if (i >= (sf_count_t)(0.61 * PD_SR)) after = fmax(after, fabs(y));
        }
        fprintf(stderr, "test_pd: messages: channel %d: max %.3g after reset, %.3g after the "
                        "next strike\n", c + 1, quiet, after);
        ck_assert_msg(quiet == 0.0, "channel %d not silent after reset: %g", c + 1, quiet);
        ck_assert_msg(after > 0.0, "channel %d silent after the strike", c + 1);
    }
    free(w.x);
}
END_TEST

START_TEST(pd_cost)
{
    if (pd_skip("pd_cost")) return;
    static const char *const files[] = {"bench.pd", NULL};
    pdrun r;
    pd_setup(&r, files);
    const double sec = tu_quick() ? 5 : 30;
    char extra[64];
    pd_run(&r, "bench.pd", 1, "-send \"bench-seconds 0\""); /* pd's own start-up */
    double t0 = pd_run(&r, "bench.pd", 1, "-send \"bench-seconds 0\"");
    snprintf(extra, sizeof extra, "-send \"bench-seconds %g\"", sec);
    double t = pd_run(&r, "bench.pd", 1, extra);
    double rate = sec / fmax(t - t0, 1e-6);
    char *log = slurp(r.log);
    const char *c = strstr(log, "reissner~: cost: ");
    double pct = -1;
    ck_assert_msg(c && sscanf(c, "reissner~: cost: %lf%%", &pct) == 1, "no cost line:\n%s", log);
    free(log);
    fprintf(stderr, "test_pd: cost measured inside the perform routine: %.3f%% of real time "
                    "(%.0fx real time)\n", pct, pct > 0 ? 100 / pct : 0.0);
    fprintf(stderr, "test_pd: cost: steel-e2, order 1, 64 modes, 2 outlets, %d Hz, batch mode: "
                    "%g s of sound in %.3f s (start-up %.3f s): %.0f audio seconds per wall "
                    "second\n", PD_SR, sec, t - t0, t0, rate);
    ck_assert_msg(rate > 1.0, "slower than real time: %.2f", rate);
}
END_TEST


/* Polyphony: six [reissner~] voices at order 2 in one Pd, inside [clone] (tests/pd/poly.pd with
 * pd_external/reissner-voice.pd: the default string at the default synth.tolerance, struck in
 * turn every 100 ms), keep up in batch mode with margin: at least 1.5 audio seconds per wall
 * second.  A functional bound (the six voices play live), not a benchmark: the library measures
 * 1.85 µs of CPU per sample and voice at 48 kHz (docs/PERFORMANCE.md), 6 × 1.85 = 11 µs of the
 * 22.7 µs a sample lasts at 44.1 kHz. */
START_TEST(pd_polyphony)
{
    if (pd_skip("pd_polyphony")) return;
    static const char *const files[] = {"poly.pd", NULL};
    pdrun r;
    pd_setup(&r, files);
    const double sec = tu_quick() ? 4 : 10;
    char extra[64];
    double t0 = pd_run(&r, "poly.pd", 1, "-send \"bench-seconds 0\""); /* start-up, 6 plans */
    snprintf(extra, sizeof extra, "-send \"bench-seconds %g\"", sec);
    double t = pd_run(&r, "poly.pd", 1, extra);
    double rate = sec / fmax(t - t0, 1e-6);
    char *log = slurp(r.log);
    ck_assert_msg(strstr(log, "error") == NULL, "pd reported an error:\n%s", log);
    free(log);
    fprintf(stderr, "test_pd: polyphony: 6 voices of steel-e2 at order 2 (default tolerance) in "
                    "[clone], %d Hz, batch mode: %g s of sound in %.3f s (start-up %.3f s): %.2f "
                    "audio seconds per wall second\n", PD_SR, sec, t - t0, t0, rate);
    ck_assert_msg(rate >= 1.5, "six voices keep up only %.2f audio s per wall s", rate);
}
END_TEST


/* The load warning reports the measured figure (issue: it said 100 % while info said 128 %): a
 * scene far beyond real time on any machine (tests/pd/heavy.ini: nylon-g3 at order 3, every mode
 * feeding) warns once with the ratio over a whole second, and info's smoothed figure at the end
 * agrees with it within 35 % (both measure the same perform routine; the warning's second is an
 * earlier one). */
START_TEST(pd_load_warning)
{
    if (pd_skip("pd_load_warning")) return;
    static const char *const files[] = {"heavy.pd", "heavy.ini", NULL};
    pdrun r;
    pd_setup(&r, files);
    pd_run(&r, "heavy.pd", 1, "-send \"bench-seconds 3\"");
    char *log = slurp(r.log);
    const char *w = strstr(log, "the synth needs "), *c = strstr(log, "reissner~: cost: ");
    double need = -1, cost = -1;
    ck_assert_msg(w && sscanf(w, "the synth needs %lf%%", &need) == 1, "no load warning:\n%s", log);
    ck_assert_msg(c && sscanf(c, "reissner~: cost: %lf%%", &cost) == 1, "no cost line:\n%s", log);
    ck_assert_ptr_null(strstr(w + 1, "the synth needs ")); /* once */
    free(log);
    fprintf(stderr, "test_pd: load warning %.0f %%, info %.0f %%\n", need, cost);
    ck_assert(need > 100 && cost > 100);
    ck_assert_msg(fabs(need - cost) <= 0.35 * cost, "warning %.0f %% against info %.0f %%", need,
                  cost);
}
END_TEST


/* Reproducible in batch mode (issue: "order 2, strike" at loadbang started the order-2 sound
 * 0.33–0.73 s late, differently on every run, the plan arriving from the worker whenever it was
 * done): with -sync the plan is made on the message thread, so tests/pd/sync.pd played twice
 * gives the same samples bit for bit, and the axial force (order 2 only: 0 at order 1) reaches
 * reissner-render's peak at Pd's rate within 5 % from the first block on. */
START_TEST(pd_sync_deterministic)
{
    if (pd_skip("pd_sync_deterministic")) return;
    bin_abs();
    static const char *const files[] = {"sync.pd", NULL};
    pdrun r;
    pd_setup(&r, files);
    pd_run(&r, "sync.pd", 1, NULL);
    wav a = wav_read(r.dir, "pd_sync.wav");
    char from[PATH_MAX + 32], to[PATH_MAX + 32];
    snprintf(from, sizeof from, "%s/pd_sync.wav", r.dir);
    snprintf(to, sizeof to, "%s/pd_sync1.wav", r.dir);
    ck_assert_int_eq(rename(from, to), 0);
    pd_run(&r, "sync.pd", 1, NULL);
    wav b = wav_read(r.dir, "pd_sync.wav");
    ck_assert_int_eq(a.ch, 2);
    ck_assert_int_eq(b.ch, 2);
    ck_assert_int_eq((int)a.n, (int)b.n);
    ck_assert_int_gt((int)a.n, PD_SR / 4);
    ck_assert(memcmp(a.x, b.x, (size_t)a.n * 2 * sizeof(double)) == 0);
    render(&r, "--preset steel-e2 --set synth.order=2", "ref_sync.wav");
    wav c = wav_read(r.dir, "ref_sync.wav");
    double pa = 0, pc = 0;
    for (sf_count_t i = 0; i < a.n; i++) pa = fmax(pa, fabs(a.x[2 * i + 1]));
    for (sf_count_t i = 0; i < c.n && i < a.n; i++) pc = fmax(pc, fabs(c.x[2 * i + 1]));
    fprintf(stderr, "test_pd: -sync: support.f1 peak %.6g in Pd, %.6g from reissner-render; two "
                    "runs bit-identical\n", pa, pc);
    ck_assert_msg(fabs(pa - pc) <= 0.05 * pc, "support.f1 peak %g against %g", pa, pc);
    free(a.x);
    free(b.x);
    free(c.x);
}
END_TEST

/* The renormalised series in Pd (MATH §10, D25; docs/PD.md): a 10 N strike of steel-e2 (8 modes)
 * puts its own indicator ρ_rn near 0.06, above REISSNER_RENORM_RHO_LIMIT: the warning names it and
 * what helps, the status outlet sends `renormalised RHO WARNINGS` (on the crossing and on `info`),
 * and the Kirchhoff–Carrier ratio (far above 1 here: the truncated series' domain) neither warns
 * nor counts. */
START_TEST(pd_renormalised_indicator)
{
    if (pd_skip("pd_renormalised_indicator")) return;
    static const char *const files[] = {"renorm.pd", "renorm.ini", NULL};
    pdrun r;
    pd_setup(&r, files);
    pd_run(&r, "renorm.pd", 1, NULL);
    char *log = slurp(r.log);
    const char *w = strstr(log, "remaining-error indicator rho_rn ");
    ck_assert_msg(w && strstr(log, "strike softer"), "no indicator warning:\n%s", log);
    double rho = 0, kc = 0, kcw = -1;
    const char *st = strstr(log, "status: renormalised ");
    ck_assert_msg(st && sscanf(st, "status: renormalised %lf", &rho) == 1, "no status:\n%s", log);
    ck_assert_msg(rho > REISSNER_RENORM_RHO_LIMIT, "rho_rn %g", rho);
    ck_assert_msg(strstr(st + 1, "status: renormalised "), "no status on info:\n%s", log);
    ck_assert_ptr_null(strstr(log, "warning: convergence: Kirchhoff"));
    const char *c = strstr(log, "status: convergence ");
    ck_assert_msg(c && sscanf(c, "status: convergence %lf %lf", &kc, &kcw) == 2, "%s", log);
    ck_assert_msg(kc > 1 && kcw == 0, "kc %g, %g warnings", kc, kcw);
    free(log);
}
END_TEST

Suite *pd_suite(void)
{
    Suite *s = suite_create("pd");
    TCase *tc = tcase_create("pd");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, pd_strike_equals_render);
    tcase_add_test(tc, pd_bad_messages);
    tcase_add_test(tc, pd_storm);
    tcase_add_test(tc, pd_messages);
    tcase_add_test(tc, pd_cost);
    tcase_add_test(tc, pd_polyphony);
    tcase_add_test(tc, pd_load_warning);
    tcase_add_test(tc, pd_sync_deterministic);
    tcase_add_test(tc, pd_renormalised_indicator);
    suite_add_tcase(s, tc);
    return s;
}

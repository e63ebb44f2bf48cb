/* reissner-analyze and the estimator on rendered scenes:
 *  - a render → analyze round trip recovers the default scene's modal frequencies (damped,
 *    ω_d = √(ω² − σ²)) in-process and through the tools (WAV file, CSV output);
 *  - phantom partials: an order-2 render at support.f1 has components at f_i + f_j of the
 *    transverse modes; order-1 renders have none (support.f1 is exactly 0, support.f2 has only
 *    modal partials);
 *  - the pictures are valid PNGs of the requested size and not blank (read back with cairo);
 *  - errors exit with status 2. */
#define _POSIX_C_SOURCE 200809L
#include <cairo.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "testutil.h"
#include "reissner/partials.h"
#include "reissner/reissner.h"

#define PI 3.14159265358979323846

static const char *bin(void)
{
    const char *b = getenv("REISSNER_BIN");
    return b && *b ? b : "build/bin";
}

static char tmpdir[64];

static void mk_tmp(void)
{
    if (tmpdir[0]) return;
    strcpy(tmpdir, "/tmp/reissner-analyze-XXXXXX");
    ck_assert(mkdtemp(tmpdir) != NULL);
    /* under `make sanitize` the tools are ASan builds: fontconfig (behind cairo's text) keeps
     * its caches to the end of the process, which LeakSanitizer reports; suppress that library
     * only, so that leaks of our own still fail the runs */
    static char opt[256], supp[128];
    snprintf(supp, sizeof supp, "%s/lsan.supp", tmpdir);
    FILE *f = fopen(supp, "w");
    ck_assert(f != NULL);
    fputs("leak:libfontconfig\n", f);
    fclose(f);
    snprintf(opt, sizeof opt, "suppressions=%s:print_suppressions=0", supp);
    setenv("LSAN_OPTIONS", opt, 1);
}

static int run(const char *cmd)
{
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Run cmd, capture its stdout into buf (NUL-terminated). */
static int capture(const char *cmd, char *buf, size_t n)
{
    FILE *f = popen(cmd, "r");
    ck_assert(f != NULL);
    size_t got = fread(buf, 1, n - 1, f);
    buf[got] = 0;
    int st = pclose(f);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The default scene's damped frequencies of the order-1 modes, ascending, with their
 * projections (to skip the modes the strike does not excite). */
static int scene_modes(const reissner_model *m, double *f, double *pj, double *sg, int max)
{
    const reissner_modal *mb = reissner_model_modal(m);
    int n = 0;
    for (int j = 0; j < mb->n && n < max; j++) {
        const reissner_mode *md = &mb->modes[j];
        if (!md->dynamic || md->branch != REISSNER_BRANCH_MAIN) continue;
        f[n] = sqrt(md->omega * md->omega - md->sigma * md->sigma) / (2 * PI);
        sg[n] = md->sigma;
        pj[n++] = fabs(reissner_model_projection(m, j) * reissner_model_output_coef(m, 0, j));
    }
    return n;
}

/* Tolerance 0.01 cent on the first 10 excited modes (measured ≤ 1e-4 cent): the resonators are
 * exact (ZOH), so after the 1 ms strike the signal is a noise-free sum of damped sinusoids at
 * ω_d; what the model of the fit leaves out — the strike itself (inside the Blackman–Harris
 * taper, weight < 1e-6) and the partials below the 80 dB threshold — is all the error there is.
 * T60 within 0.1 % (measured ≤ 1e-5). */
START_TEST(analyze_roundtrip_library)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s;
    reissner_scene_default(&s);
    ck_assert_msg(reissner_scene_set(&s, "listen.position", "0", err) == 0, "%s", err);
    ck_assert_msg(reissner_scene_set(&s, "listen.quantity", "support.f2", err) == 0, "%s", err);
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert(reissner_synth_create(m, &sy, err) == 0);
    const size_t n = tu_quick() ? 24000 : 96000; /* 0.5 s under valgrind, else 2 s */
    double *x = malloc(n * sizeof(double)), *in = malloc(n * sizeof(double));
    reissner_scene_excitation(reissner_model_scene(m), 48000, 0, n, in);
    double *outs[1] = {x};
    ck_assert(reissner_synth_process(sy, in, outs, n) == REISSNER_OK);
    reissner_partials_config c;
    reissner_partials_config_default(&c, 48000);
    reissner_analyzer *an;
    ck_assert(reissner_analyzer_create(&c, &an, err) == 0);
    reissner_partial p[64];
    int np;
    ck_assert(reissner_partials_estimate(an, x, n, 0, p, 64, &np, err) == 0);
    double f[64], pj[64], sg[64], mxp = 0, worst = 0, worst_t = 0;
    int nm = scene_modes(m, f, pj, sg, 64), checked = 0;
    for (int i = 0; i < nm; i++) mxp = fmax(mxp, pj[i]);
    for (int i = 0; i < nm && checked < 10; i++) {
        if (pj[i] < 1e-3 * mxp) continue; /* k = 7: the strike at 1/7 is on its node */
        int best = -1;
        for (int q = 0; q < np; q++)
            if (best < 0 || fabs(p[q].freq - f[i]) < fabs(p[best].freq - f[i])) best = q;
        ck_assert(best >= 0);
        double cents = 1200 * log2(p[best].freq / f[i]);
        double t60 = 3 * log(10.0) / sg[i];
        worst = fmax(worst, fabs(cents));
        worst_t = fmax(worst_t, fabs(p[best].t60 / t60 - 1));
        ck_assert_msg(fabs(cents) < 0.01, "mode %d: %.6f Hz vs %.6f Hz (%.3g cents)", i + 1, p[best].freq, f[i], cents);
        ck_assert_msg(fabs(p[best].t60 / t60 - 1) < 1e-3, "mode %d: T60 %.6g vs %.6g", i + 1, p[best].t60, t60);
        checked++;
    }
    ck_assert_int_eq(checked, 10);
    if (getenv("REISSNER_VERBOSE"))
        printf("round trip (library): first 10 excited modes within %.2e cents, T60 within %.2e\n", worst, worst_t);
    /* stiff fit of the rendered partials: B near the MATH §4 figure 3.28e-3 (the law is asymptotic:
     * 7e-4 relative at k = 20, so 5 % here) */
    double fr[64], f0, B, rms;
    int used;
    for (int q = 0; q < np; q++) fr[q] = p[q].freq;
    ck_assert(reissner_partials_fit_stiff(fr, NULL, np, 20, &f0, &B, &rms, &used, err) == 0);
    ck_assert_rel(B, 3.28e-3, 0.05, 0);
    ck_assert(fabs(1200 * log2(f0 * sqrt(1 + B) / f[0])) < 1.0);
    free(x);
    free(in);
    reissner_analyzer_free(an);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

/* The same through the tools: reissner-render → WAV (float) → reissner-analyze --format csv. */
START_TEST(analyze_roundtrip_tool)
{
    mk_tmp();
    char cmd[1024];
    static char out[1 << 16];
    snprintf(cmd, sizeof cmd, "%s/reissner-render --preset steel-e2 --set synth.duration=2 -o %s/o1.wav --quiet",
             bin(), tmpdir);
    ck_assert_int_eq(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s/reissner-analyze %s/o1.wav --preset steel-e2 --format csv", bin(), tmpdir);
    ck_assert_int_eq(capture(cmd, out, sizeof out), 0);
    int nmodel = 0, matched = 0;
    double worst = 0;
    for (char *line = strtok(out, "\n"); line; line = strtok(NULL, "\n")) {
        if (strncmp(line, "model,", 6)) continue;
        nmodel++;
        int k;
        double fm, mf, cents;
        /* model,k,freq,level,,t60,sigma,,,model_hz,cents, */
        if (sscanf(line, "model,%d,%lf,%*[^,],,%*[^,],%*[^,],,,%lf,%lf", &k, &fm, &mf, &cents) == 4 && k <= 11) {
            matched++;
            worst = fmax(worst, fabs(cents));
            ck_assert_msg(fabs(cents) < 0.01, "k = %d: %g cents", k, cents);
        }
    }
    ck_assert_int_ge(nmodel, 20);
    ck_assert_int_eq(matched, 10); /* k = 1..11 but 7 */
    /* JSON: well formed at first sight */
    snprintf(cmd, sizeof cmd, "%s/reissner-analyze %s/o1.wav --preset steel-e2 --format json --tracks --phantoms",
             bin(), tmpdir);
    ck_assert_int_eq(capture(cmd, out, sizeof out), 0);
    ck_assert(out[0] == '{');
    int depth = 0, ok = 1;
    for (char *q = out; *q; q++) {
        if (*q == '{' || *q == '[') depth++;
        if (*q == '}' || *q == ']') depth--;
        if (depth < 0) ok = 0;
    }
    ck_assert(ok && depth == 0);
    ck_assert(strstr(out, "\"partials\": [") && strstr(out, "\"model\": [") && strstr(out, "\"tracks\": [") &&
              strstr(out, "\"phantoms\": [\n  ]"));
    /* table: readable lines */
    snprintf(cmd, sizeof cmd, "%s/reissner-analyze %s/o1.wav", bin(), tmpdir);
    ck_assert_int_eq(capture(cmd, out, sizeof out), 0);
    ck_assert(strstr(out, "stiff string (k <= 20") != NULL);
}
END_TEST

static int count_csv(const char *out, const char *kind)
{
    int n = 0;
    size_t l = strlen(kind);
    for (const char *q = out; (q = strstr(q, kind)); q += l)
        if (q == out || q[-1] == '\n') n++;
    return n;
}

START_TEST(analyze_phantoms)
{
    mk_tmp();
    char cmd[1024];
    static char out[1 << 16];
    /* order 2 (8 modes, 0.5 s): the axial force has components at f_i + f_j, |f_i − f_j| */
    snprintf(cmd, sizeof cmd,
             "%s/reissner-render --set synth.order=2 --set synth.modes=8 --set synth.duration=0.5 "
             "--set listen.quantity=support.f1,support.f2 -o %s/o2.wav --quiet", bin(), tmpdir);
    ck_assert_int_eq(run(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "%s/reissner-analyze %s/o2.wav --channel 1 --set synth.modes=8 --phantoms --threshold 60 "
             "--format csv", bin(), tmpdir);
    ck_assert_int_eq(capture(cmd, out, sizeof out), 0);
    int npart = count_csv(out, "partial,"), nph = count_csv(out, "phantom,");
    if (getenv("REISSNER_VERBOSE")) printf("order 2, support.f1: %d partials, %d phantoms\n", npart, nph);
    ck_assert_int_ge(nph, 5);
    /* 2 f1 and f1 + f2 are there (primaries 1 and 2 are k = 1, 2) */
    ck_assert(strstr(out, ",1+1\n") != NULL);
    ck_assert(strstr(out, ",1+2\n") != NULL);
    /* order 1: support.f1 is exactly zero: no partial, no phantom */
    snprintf(cmd, sizeof cmd,
             "%s/reissner-render --set synth.modes=8 --set synth.duration=0.5 "
             "--set listen.quantity=support.f1,support.f2 -o %s/o1p.wav --quiet", bin(), tmpdir);
    ck_assert_int_eq(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s/reissner-analyze %s/o1p.wav --channel 1 --set synth.modes=8 --phantoms --format csv",
             bin(), tmpdir);
    ck_assert_int_eq(capture(cmd, out, sizeof out), 0);
    ck_assert_int_eq(count_csv(out, "partial,"), 0);
    ck_assert_int_eq(count_csv(out, "phantom,"), 0);
    /* order 1, support.f2: only modal partials */
    snprintf(cmd, sizeof cmd, "%s/reissner-analyze %s/o1p.wav --channel 2 --set synth.modes=8 --phantoms --format csv",
             bin(), tmpdir);
    ck_assert_int_eq(capture(cmd, out, sizeof out), 0);
    ck_assert_int_ge(count_csv(out, "partial,"), 6);
    ck_assert_int_eq(count_csv(out, "phantom,"), 0);
}
END_TEST

/* Read a PNG back: its size, and the fraction of pixels that differ from white. */
static double png_ink(const char *path, int W, int H)
{
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    ck_assert_msg(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS, "%s: %s", path,
                  cairo_status_to_string(cairo_surface_status(s)));
    ck_assert_int_eq(cairo_image_surface_get_width(s), W);
    ck_assert_int_eq(cairo_image_surface_get_height(s), H);
    cairo_surface_flush(s);
    const unsigned char *d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    long ink = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            unsigned v = ((const unsigned *)(d + (size_t)y * stride))[x] & 0xffffffu;
            if (v != 0xffffffu) ink++;
        }
    cairo_surface_destroy(s);
    return (double)ink / ((double)W * H);
}

START_TEST(analyze_pictures)
{
    mk_tmp();
    char cmd[2048], path[256];
    snprintf(cmd, sizeof cmd,
             "%s/reissner-render --preset steel-e2 --set synth.duration=1 --set synth.modes=16 -o %s/p.wav --quiet",
             bin(), tmpdir);
    ck_assert_int_eq(run(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "%s/reissner-analyze %s/p.wav --quiet --set synth.modes=16 --size 640x400 --spectrogram %s/sg.png "
             "--spectrum %s/sp.png --decay %s/dc.png --kernel %s/k.png --shape %s/sh.png --times 0.001,0.002",
             bin(), tmpdir, tmpdir, tmpdir, tmpdir, tmpdir, tmpdir);
    ck_assert_int_eq(run(cmd), 0);
    const char *names[] = {"sg", "sp", "dc", "k", "sh"};
    /* minimum ink: the spectrogram and the kernel map fill their plot area; line plots less */
    const double min_ink[] = {0.5, 0.04, 0.03, 0.5, 0.03};
    for (int i = 0; i < 5; i++) {
        snprintf(path, sizeof path, "%s/%s.png", tmpdir, names[i]);
        double ink = png_ink(path, 640, 400);
        if (getenv("REISSNER_VERBOSE")) printf("%s.png: %.1f %% non-white pixels\n", names[i], 100 * ink);
        ck_assert_msg(ink > min_ink[i], "%s: only %.2f %% non-white", path, 100 * ink);
        unlink(path);
    }
    /* the kernel of a transverse output is zero: the map is refused? no, drawn flat — check it is
     * produced all the same (a uniform field) */
    snprintf(cmd, sizeof cmd, "%s/reissner-analyze --set synth.modes=8 --kernel %s/kb.png --kernel-output b2 2>/dev/null",
             bin(), tmpdir);
    ck_assert_int_eq(run(cmd), 0);
    snprintf(path, sizeof path, "%s/kb.png", tmpdir);
    ck_assert(png_ink(path, 800, 500) > 0.05);
    unlink(path);
}
END_TEST

START_TEST(analyze_errors)
{
    mk_tmp();
    char cmd[1024];
    const char *bad[] = {"--bogus", "--format xml %s/p.wav", "--window 10 %s/p.wav", "%s/none.wav",
                         "%s/p.wav --channel 3", "--shape %s/x.png --preset steel-e2", "--kernel %s/x.png",
                         "%s/p.wav --set string.tension=-1", "%s/p.wav --window 4194304"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char args[256];
        snprintf(args, sizeof args, bad[i], tmpdir);
        snprintf(cmd, sizeof cmd, "%s/reissner-analyze %s >/dev/null 2>&1", bin(), args);
        ck_assert_msg(run(cmd) == 2, "'%s' should exit with 2", args);
    }
    snprintf(cmd, sizeof cmd, "%s/reissner-analyze --help >/dev/null", bin());
    ck_assert_int_eq(run(cmd), 0);
}
END_TEST

static void cleanup(void)
{
    if (!tmpdir[0]) return;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (run(cmd)) fprintf(stderr, "could not remove %s\n", tmpdir);
    tmpdir[0] = 0;
}

Suite *analyze_suite(void)
{
    Suite *s = suite_create("analyze");
    TCase *tc = tcase_create("roundtrip");
    tcase_set_timeout(tc, 120);
    tcase_add_unchecked_fixture(tc, NULL, cleanup);
    tcase_add_test(tc, analyze_roundtrip_library);
    tcase_add_test(tc, analyze_roundtrip_tool);
    tcase_add_test(tc, analyze_phantoms);
    tcase_add_test(tc, analyze_pictures);
    tcase_add_test(tc, analyze_errors);
    suite_add_tcase(s, tc);
    return s;
}

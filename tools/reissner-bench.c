/* reissner-bench — cost of the order-1 synth (MATH §8).
 *
 *   reissner-bench [--quick] [--csv FILE] [--plot FILE.png] [--help]
 *   reissner-bench --orders [--preset NAME] [--quick] [--csv FILE]   (common_vbench.c)
 *
 * (a)  ns per output sample of the order-1 synth against the number of modes, beside the floor:
 *      a bare bank of two-pole resonators of the same size, y_j[n] = a1_j y_j[n-1] +
 *      a2_j y_j[n-2] + b_j x[n] summed to one output (SoA arrays, written plainly, compiled here
 *      with the same flags as the library, the synth's poles), and their ratio.
 * (a') the same at 200 modes with other settings (first-order hold, more outputs, velocity).
 * (b)  the default scene (preset steel-e2, order 1, 48 kHz) rendered from rest as
 *      reissner-render does: real-time factor on one thread and ns per output sample (one sample
 *      = one frame of every output channel).
 *
 * Method (the machine may be shared): the contenders run side by side in one process.  Each of
 * the repetitions goes over the whole input in CHUNKS turns, synth and floor alternating (and
 * which goes first alternating too), so that both see the same share of other load.  ns/sample
 * is the median over all turns, the ratio the median of the per-turn ratios (synth / floor on the
 * same samples, one right after the other).
 *
 * The sweep scene is a long, thin, slack steel string (10 m, r = 0.127 mm, 10 N: f1 ≈ 7.9 Hz)
 * planned with synth.modes = N, so that N transverse modes (one family) lie below the 20 kHz
 * cutoff at 48 kHz; one output (support.f2), hold zoh as in the default scene; driven by white
 * noise (±0.1 N) in blocks of 256 samples. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "reissner/reissner.h"
#include "bench_util.h"
#include <cairo.h>

#ifndef REISSNER_BUILD_FLAGS
#define REISSNER_BUILD_FLAGS "(unknown: built without REISSNER_BUILD_FLAGS)"
#endif

#define BENCH_PI 3.14159265358979323846
enum { BLOCK = 256, CHUNKS = 24, VARIANT_MODES = 200 };
static const int SWEEP[] = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
#define NSWEEP ((int)(sizeof SWEEP / sizeof SWEEP[0]))


/* Median of v[0..n) (sorts v). */
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bu_cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int fail(const char *msg)
{
    fprintf(stderr, "reissner-bench: %s\n", msg);
    return 2;
}

/* ---------------------------------------------------------------------------------------------
 * The floor: a bare two-pole bank, y_j[n] = a1_j y_j[n-1] + a2_j y_j[n-2] + b_j x[n], summed. */

typedef struct {
    int n;
    double *a1, *a2, *b, *y1, *y2;
} floor_bank;

static void floor_process(floor_bank *restrict fb, const double *restrict x, double *restrict y,
                          size_t n)
{
    const int nm = fb->n;
    const double *restrict a1 = fb->a1, *restrict a2 = fb->a2, *restrict b = fb->b;
    double *restrict y1 = fb->y1, *restrict y2 = fb->y2;
    for (size_t t = 0; t < n; t++) {
        const double xt = x[t];
        double acc = 0;
        for (int j = 0; j < nm; j++) {
            double yj = a1[j] * y1[j] + a2[j] * y2[j] + b[j] * xt;
            y2[j] = y1[j];
            y1[j] = yj;
            acc += yj;
        }
        y[t] = acc;
    }
}

/* The floor's poles are the synth's: r = e^{-σh}, a1 = 2r cos(ω_d h), a2 = -r², b = p h². */
static int floor_create(floor_bank *fb, const reissner_model *m)
{
    const reissner_modal *mb = reissner_model_modal(m);
    double h = 1.0 / reissner_model_sample_rate(m);
    int nd = 0;
    for (int j = 0; j < mb->n; j++) nd += mb->modes[j].dynamic;
    size_t nn = (size_t)(nd > 0 ? nd : 1);
    double *blk = calloc(5 * nn, sizeof *blk);
    if (!blk) return -1;
    fb->n = nd;
    fb->a1 = blk;
    fb->a2 = blk + nn;
    fb->b = blk + 2 * nn;
    fb->y1 = blk + 3 * nn;
    fb->y2 = blk + 4 * nn;
    for (int j = 0, i = 0; j < mb->n; j++) {
        const reissner_mode *md = &mb->modes[j];
        if (!md->dynamic) continue;
        double r = exp(-md->sigma * h);
        double wd2 = md->omega * md->omega - md->sigma * md->sigma;
        double wd = wd2 > 0 ? sqrt(wd2) : 0.0;
        fb->a1[i] = 2.0 * r * cos(wd * h);
        fb->a2[i] = -r * r;
        fb->b[i] = reissner_model_projection(m, j) * h * h;
        i++;
    }
    return 0;
}

static void floor_reset(floor_bank *fb)
{
    memset(fb->y1, 0, (size_t)fb->n * sizeof(double));
    memset(fb->y2, 0, (size_t)fb->n * sizeof(double));
}

/* ---------------------------------------------------------------------------------------------
 * Contenders, timed over a fixed input. */

typedef struct {
    reissner_model *model;
    reissner_synth *synth;
    floor_bank fb;
    int n_out, nd;
    const double *in;   /* input, `len` samples */
    size_t len;
    double *out[REISSNER_MAX_OUTPUTS]; /* BLOCK samples each */
    double sink;        /* keeps the outputs alive */
} bench_case;

/* Seconds to run the synth over input samples [pos, pos + len), in blocks of BLOCK. */
static double time_synth(bench_case *c, size_t pos, size_t len)
{
    double *out[REISSNER_MAX_OUTPUTS];
    double t0 = bu_now();
    for (size_t p = pos; p < pos + len; p += BLOCK) {
        size_t n = pos + len - p < BLOCK ? pos + len - p : BLOCK;
        for (int o = 0; o < c->n_out; o++) out[o] = c->out[o];
        reissner_synth_process(c->synth, c->in + p, out, n);
    }
    double dt = bu_now() - t0;
    for (int o = 0; o < c->n_out; o++) c->sink += c->out[o][0];
    return dt;
}

static double time_floor(bench_case *c, size_t pos, size_t len)
{
    double t0 = bu_now();
    for (size_t p = pos; p < pos + len; p += BLOCK) {
        size_t n = pos + len - p < BLOCK ? pos + len - p : BLOCK;
        floor_process(&c->fb, c->in + p, c->out[0], n);
    }
    double dt = bu_now() - t0;
    c->sink += c->out[0][0];
    return dt;
}

static double sink_total; /* every output sample read, so nothing is optimised away */

static int case_open(bench_case *c, const reissner_scene *sc, char *err)
{
    memset(c, 0, sizeof *c);
    if (reissner_model_create(sc, &c->model, err)) return -1;
    if (reissner_synth_create(c->model, &c->synth, err)) return -1;
    if (floor_create(&c->fb, c->model)) {
        snprintf(err, REISSNER_ERRLEN, "out of memory");
        return -1;
    }
    c->n_out = reissner_model_n_outputs(c->model);
    c->nd = c->fb.n;
    for (int o = 0; o < c->n_out; o++)
        if (!(c->out[o] = calloc(BLOCK, sizeof(double)))) {
            snprintf(err, REISSNER_ERRLEN, "out of memory");
            return -1;
        }
    return 0;
}

static void case_close(bench_case *c)
{
    reissner_synth_free(c->synth);
    reissner_model_free(c->model);
    free(c->fb.a1);
    for (int o = 0; o < REISSNER_MAX_OUTPUTS; o++) free(c->out[o]);
}

typedef struct {
    double synth_ns, floor_ns, ratio; /* medians; ns per output sample */
    size_t samples;
    int reps, turns;
} bench_result;

/* Repetitions over the whole input, each split into chunks of `chunk` samples (a multiple of
 * BLOCK) that go to the synth and the floor in turn, in alternating order, so that both see the
 * same share of whatever else the machine is doing.  ns/sample: median over every chunk of every
 * repetition (a burst of load on a shared machine spoils a few chunks, not a whole repetition);
 * ratio: median over the pairs of neighbouring chunks (synth and floor on the same samples).
 * `fresh` resets both to rest before every repetition (a rendering from rest); otherwise the
 * states run on. */
static int run_case(bench_case *c, int reps, size_t chunk, int fresh, bench_result *r)
{
    size_t nch = (c->len + chunk - 1) / chunk, cap = (size_t)reps * nch;
    double *ts = malloc(3 * cap * sizeof *ts), *tf = ts + cap, *tr = ts + 2 * cap;
    if (!ts) return -1;
    int np = 0;
    for (int k = 0; k < reps; k++) {
        if (fresh) {
            reissner_synth_reset(c->synth);
            floor_reset(&c->fb);
        }
        for (size_t pos = 0, q = 0; pos < c->len; pos += chunk, q++) {
            size_t m = c->len - pos < chunk ? c->len - pos : chunk;
            double da, db;
            if ((k + q) % 2 == 0) da = time_synth(c, pos, m), db = time_floor(c, pos, m);
            else db = time_floor(c, pos, m), da = time_synth(c, pos, m);
            ts[np] = 1e9 * da / (double)m;
            tf[np] = 1e9 * db / (double)m;
            tr[np] = da / fmax(db, 1e-12);
            np++;
        }
    }
    r->synth_ns = median(ts, np);
    r->floor_ns = median(tf, np);
    r->ratio = median(tr, np);
    r->samples = c->len;
    r->reps = reps;
    r->turns = np;
    free(ts);
    return 0;
}

/* Chunks of about 1/CHUNKS of the input, whole blocks. */
static size_t chunk_of(size_t len)
{
    size_t ch = (len / CHUNKS + BLOCK - 1) / BLOCK * BLOCK;
    return ch < BLOCK ? BLOCK : ch;
}

/* White noise in [-amp, amp] (xorshift64*), deterministic. */
static void noise(double *buf, size_t n, double amp)
{
    uint64_t s = 0x9E3779B97F4A7C15ull;
    for (size_t i = 0; i < n; i++) {
        s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
        uint64_t r = s * 0x2545F4914F6CDD1Dull;
        buf[i] = amp * (2.0 * (double)(r >> 11) * (1.0 / 9007199254740992.0) - 1.0);
    }
}

/* The sweep scene with `modes` modes, then `n_extra` more settings. */
static int sweep_scene(reissner_scene *sc, int modes, const char *const (*extra)[2], int n_extra,
                       char *err)
{
    reissner_scene_default(sc);
    static const char *const kv[][2] = {
        {"string.length", "10"},       {"string.radius", "0.127e-3"},
        {"string.tension", "10"},      {"listen.position", "0"},
        {"listen.quantity", "support.f2"},
        {"synth.sample_rate", "48000"}, {"synth.order", "1"},
    };
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        if (reissner_scene_set(sc, kv[i][0], kv[i][1], err)) return -1;
    char v[32];
    snprintf(v, sizeof v, "%d", modes);
    if (reissner_scene_set(sc, "synth.modes", v, err)) return -1;
    for (int i = 0; i < n_extra; i++)
        if (reissner_scene_set(sc, extra[i][0], extra[i][1], err)) return -1;
    return 0;
}

/* Measure a scene driven by the noise `in` (at most maxlen samples): the length is calibrated
 * so that one repetition of the synth takes about `target` seconds. */
static int measure_noise(const reissner_scene *sc, int modes, const double *in, size_t maxlen,
                         int reps, double target, bench_result *r, int *n_out, char *err)
{
    bench_case c;
    if (case_open(&c, sc, err)) return -1;
    if (c.nd != modes) {
        snprintf(err, REISSNER_ERRLEN, "the sweep scene has %d dynamic modes, expected %d", c.nd,
                 modes);
        case_close(&c);
        return -1;
    }
    /* calibrate: the fastest of three warm-up passes of 8192 samples */
    c.in = in;
    c.len = 8192;
    double t = INFINITY;
    for (int w = 0; w < 3; w++) {
        t = fmin(t, time_synth(&c, 0, c.len));
        time_floor(&c, 0, c.len);
    }
    size_t len = (size_t)(target / fmax(t, 1e-9) * 8192.0);
    len = (len + BLOCK - 1) / BLOCK * BLOCK;
    if (len < 8192) len = 8192;
    if (len > maxlen) len = maxlen;
    c.len = len;
    int st = run_case(&c, reps, chunk_of(len), 0, r);
    if (st) snprintf(err, REISSNER_ERRLEN, "out of memory");
    *n_out = c.n_out;
    sink_total += c.sink;
    case_close(&c);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Output: machine, table, CSV, plot. */

static void cpu_model(char *buf, size_t n)
{
    snprintf(buf, n, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10)) continue;
        const char *p = strchr(line, ':');
        if (!p) break;
        p++;
        while (*p == ' ' || *p == '\t') p++;
        snprintf(buf, n, "%s", p);
        buf[strcspn(buf, "\n")] = 0;
        break;
    }
    fclose(f);
}

static double lmap(double v, double lo, double hi, double a, double b)
{
    return a + (b - a) * (log10(v) - log10(lo)) / (log10(hi) - log10(lo));
}

static int plot_png(const char *path, const bench_result *res, const char *cpu, char *err)
{
    const int W = 900, H = 600;
    const double L = 90, R = 30, T = 50, B = 70; /* margins */
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
    cairo_t *cr = cairo_create(sf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    double ymin = INFINITY, ymax = 0;
    for (int i = 0; i < NSWEEP; i++) {
        ymin = fmin(ymin, fmin(res[i].synth_ns, res[i].floor_ns));
        ymax = fmax(ymax, fmax(res[i].synth_ns, res[i].floor_ns));
    }
    double ylo = pow(10, floor(log10(ymin))), yhi = pow(10, ceil(log10(ymax)));
    if (yhi <= ylo) yhi = 10 * ylo;
    double xlo = 1, xhi = 1000;
    double x0 = L, x1 = W - R, y0 = H - B, y1 = T;
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 14);
    cairo_text_extents_t te;
    char lab[64];
    /* grid and ticks: decades labelled, 2..9 light */
    cairo_set_line_width(cr, 1);
    for (double d = xlo; d <= xhi * 1.0001; d *= 10)
        for (int k = 1; k <= 9; k++) {
            double v = d * k;
            if (v > xhi * 1.0001) break;
            double px = lmap(v, xlo, xhi, x0, x1);
            cairo_set_source_rgb(cr, k == 1 ? 0.75 : 0.9, k == 1 ? 0.75 : 0.9, k == 1 ? 0.75 : 0.9);
            cairo_move_to(cr, px, y0);
            cairo_line_to(cr, px, y1);
            cairo_stroke(cr);
            if (k == 1) {
                snprintf(lab, sizeof lab, "%g", v);
                cairo_text_extents(cr, lab, &te);
                cairo_set_source_rgb(cr, 0, 0, 0);
                cairo_move_to(cr, px - te.width / 2, y0 + 20);
                cairo_show_text(cr, lab);
            }
        }
    for (double d = ylo; d <= yhi * 1.0001; d *= 10)
        for (int k = 1; k <= 9; k++) {
            double v = d * k;
            if (v > yhi * 1.0001) break;
            double py = lmap(v, ylo, yhi, y0, y1);
            cairo_set_source_rgb(cr, k == 1 ? 0.75 : 0.9, k == 1 ? 0.75 : 0.9, k == 1 ? 0.75 : 0.9);
            cairo_move_to(cr, x0, py);
            cairo_line_to(cr, x1, py);
            cairo_stroke(cr);
            if (k == 1) {
                snprintf(lab, sizeof lab, "%g", v);
                cairo_text_extents(cr, lab, &te);
                cairo_set_source_rgb(cr, 0, 0, 0);
                cairo_move_to(cr, x0 - 8 - te.width, py + te.height / 2);
                cairo_show_text(cr, lab);
            }
        }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, x0, y1, x1 - x0, y0 - y1);
    cairo_stroke(cr);
    /* axis labels and title */
    const char *xl = "modes (order-1 resonators)";
    cairo_text_extents(cr, xl, &te);
    cairo_move_to(cr, (x0 + x1) / 2 - te.width / 2, H - 25);
    cairo_show_text(cr, xl);
    const char *yl = "ns per output sample";
    cairo_text_extents(cr, yl, &te);
    cairo_save(cr);
    cairo_move_to(cr, 28, (y0 + y1) / 2 + te.width / 2);
    cairo_rotate(cr, -BENCH_PI / 2);
    cairo_show_text(cr, yl);
    cairo_restore(cr);
    cairo_set_font_size(cr, 16);
    char title[400];
    snprintf(title, sizeof title, "libreissner order-1 cost, 48 kHz, one thread: %s", cpu);
    cairo_text_extents(cr, title, &te);
    cairo_move_to(cr, (x0 + x1) / 2 - te.width / 2, 30);
    cairo_show_text(cr, title);
    /* curves */
    static const double col[2][3] = {{0.80, 0.15, 0.10}, {0.10, 0.35, 0.75}};
    for (int c = 0; c < 2; c++) {
        cairo_set_source_rgb(cr, col[c][0], col[c][1], col[c][2]);
        cairo_set_line_width(cr, 2.5);
        if (c == 1) {
            double dash[] = {8, 5};
            cairo_set_dash(cr, dash, 2, 0);
        }
        for (int i = 0; i < NSWEEP; i++) {
            double v = c == 0 ? res[i].synth_ns : res[i].floor_ns;
            double px = lmap(SWEEP[i], xlo, xhi, x0, x1), py = lmap(v, ylo, yhi, y0, y1);
            if (i == 0) cairo_move_to(cr, px, py);
            else cairo_line_to(cr, px, py);
        }
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        for (int i = 0; i < NSWEEP; i++) {
            double v = c == 0 ? res[i].synth_ns : res[i].floor_ns;
            double px = lmap(SWEEP[i], xlo, xhi, x0, x1), py = lmap(v, ylo, yhi, y0, y1);
            if (c == 0) cairo_arc(cr, px, py, 4.5, 0, 2 * BENCH_PI);
            else cairo_rectangle(cr, px - 4, py - 4, 8, 8);
            cairo_fill(cr);
        }
    }
    /* the ratio above each synth point */
    cairo_set_font_size(cr, 11);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    for (int i = 0; i < NSWEEP; i++) {
        double px = lmap(SWEEP[i], xlo, xhi, x0, x1);
        double py = lmap(fmax(res[i].synth_ns, res[i].floor_ns), ylo, yhi, y0, y1);
        snprintf(lab, sizeof lab, "%.2fx", res[i].ratio);
        cairo_text_extents(cr, lab, &te);
        double lx0 = fmin(fmax(px - te.width / 2, x0 + 2), x1 - te.width - 2);
        cairo_move_to(cr, lx0, py - 10);
        cairo_show_text(cr, lab);
    }
    /* legend (top left, inside the frame) */
    const char *names[3] = {"reissner synth (order 1, support.f2)",
                            "floor: bare two-pole bank, same flags",
                            "labels: synth / floor, side by side"};
    cairo_set_font_size(cr, 14);
    double lx = x0 + 15, ly = y1 + 15;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_rectangle(cr, lx, ly, 330, 80);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, lx, ly, 330, 80);
    cairo_stroke(cr);
    for (int c = 0; c < 2; c++) {
        double yy = ly + 18 + 24 * c;
        cairo_set_source_rgb(cr, col[c][0], col[c][1], col[c][2]);
        cairo_set_line_width(cr, 2.5);
        if (c == 1) {
            double dash[] = {8, 5};
            cairo_set_dash(cr, dash, 2, 0);
        }
        cairo_move_to(cr, lx + 10, yy);
        cairo_line_to(cr, lx + 45, yy);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        if (c == 0) cairo_arc(cr, lx + 27.5, yy, 4.5, 0, 2 * BENCH_PI);
        else cairo_rectangle(cr, lx + 23.5, yy - 4, 8, 8);
        cairo_fill(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, lx + 55, yy + 5);
        cairo_show_text(cr, names[c]);
    }
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_move_to(cr, lx + 55, ly + 18 + 48 + 5);
    cairo_show_text(cr, names[2]);
    cairo_destroy(cr);
    cairo_status_t cs = cairo_surface_write_to_png(sf, path);
    cairo_surface_destroy(sf);
    cairo_debug_reset_static_data(); /* cairo's font caches: leak checkers stay quiet */
    if (cs != CAIRO_STATUS_SUCCESS) {
        snprintf(err, REISSNER_ERRLEN, "--plot '%s': %s", path, cairo_status_to_string(cs));
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * --decay: the cost per sample, second by second, while a strike decays into silence (subnormal
 * numbers, were they to appear in the states, would slow the arithmetic by 10-100x).  The default
 * scene with a short T60 so that the states pass 1e-300 within the run: order 1 at 48 kHz, and
 * order 2 (synth.modes = 4) at 8 kHz.  Per second of sound: ns per output sample (the median
 * over its blocks of 256, so that preemption on a shared machine does not show), the largest
 * |eta| over every order, and the count of subnormal outputs and states. */
static int decay_run(int order, double seconds, double fs, const char *t60, int modes, FILE *csvf,
                     char *err)
{
    reissner_scene sc;
    reissner_scene_default(&sc);
    char buf[64];
    snprintf(buf, sizeof buf, "%d", order);
    if (reissner_scene_set(&sc, "synth.order", buf, err)) return -1;
    snprintf(buf, sizeof buf, "%g", fs);
    if (reissner_scene_set(&sc, "synth.sample_rate", buf, err)) return -1;
    if (reissner_scene_set(&sc, "loss.t60_high", t60, err) ||
        reissner_scene_set(&sc, "loss.t60_low", t60, err))
        return -1;
    snprintf(buf, sizeof buf, "%d", modes);
    if (modes > 0 && reissner_scene_set(&sc, "synth.modes", buf, err)) return -1;
    reissner_model *m;
    reissner_synth *s;
    if (reissner_model_create(&sc, &m, err)) return -1;
    if (reissner_synth_create(m, &s, err)) {
        reissner_model_free(m);
        return -1;
    }
    const reissner_scene *ms = reissner_model_scene(m);
    const int nout = reissner_model_n_outputs(m), nm = reissner_model_modal(m)->n;
    double in[BLOCK], ob[REISSNER_MAX_OUTPUTS][BLOCK], *out[REISSNER_MAX_OUTPUTS];
    for (int o = 0; o < nout; o++) out[o] = ob[o];
    double *eta = malloc((size_t)nm * sizeof *eta), *etad = malloc((size_t)nm * sizeof *etad);
    double *bt = malloc(((size_t)llround(fs) / BLOCK + 2) * sizeof *bt); /* block times */
    if (!eta || !etad || !bt) {
        free(eta);
        free(etad);
        free(bt);
        reissner_synth_free(s);
        reissner_model_free(m);
        snprintf(err, REISSNER_ERRLEN, "out of memory");
        return -1;
    }
    printf("  order %d: preset %s, %g Hz, %d dynamic modes, T60 %s s, %d outputs, blocks of %d\n",
           order, ms->preset, fs, reissner_model_modal(m)->n_dynamic, t60, nout, BLOCK);
    printf("  %7s %12s %12s %10s %10s\n", "second", "ns/sample", "max |eta|", "subn. out",
           "subn. state");
    const size_t per = (size_t)llround(fs);
    size_t pos = 0;
    double first = 0, lo = INFINITY, hi = 0;
    for (int sec = 0; sec < (int)ceil(seconds); sec++) {
        size_t subo = 0, subs = 0;
        int nb = 0;
        for (size_t i = 0; i < per; i += BLOCK, pos += BLOCK) {
            reissner_scene_excitation(ms, fs, pos, BLOCK, in);
            double t0 = bu_now();
            reissner_synth_process(s, in, out, BLOCK);
            bt[nb++] = bu_now() - t0;
            for (int o = 0; o < nout; o++)
                for (int k = 0; k < BLOCK; k++) subo += fpclassify(ob[o][k]) == FP_SUBNORMAL;
        }
        double emax = 0;
        for (int k = 1; k <= order; k++) {
            reissner_synth_get_state(s, k, eta, etad);
            for (int j = 0; j < nm; j++) {
                subs += (fpclassify(eta[j]) == FP_SUBNORMAL) + (fpclassify(etad[j]) == FP_SUBNORMAL);
                emax = fmax(emax, fabs(eta[j]));
            }
        }
        double ns = 1e9 * median(bt, nb) / BLOCK; /* robust to preemption on a shared machine */
        if (sec == 0) first = ns;
        else lo = fmin(lo, ns), hi = fmax(hi, ns);
        printf("  %7d %12.2f %12.3g %10zu %10zu\n", sec + 1, ns, emax, subo, subs);
        fflush(stdout);
        if (csvf)
            fprintf(csvf, "decay,%d,%d,%.4f,%.6g,%zu,%zu\n", order, sec + 1, ns, emax, subo, subs);
    }
    printf("  seconds 2..%d: %.2f to %.2f ns/sample (max/min %.2f); second 1 (the strike) %.2f\n\n",
           (int)ceil(seconds), lo, hi, hi / lo, first);
    free(eta);
    free(etad);
    free(bt);
    reissner_synth_free(s);
    reissner_model_free(m);
    return 0;
}

static int decay_bench(double seconds, FILE *csvf, char *err)
{
    printf("decay: cost per sample while a strike decays into silence (states flushed to zero "
           "before they turn subnormal)\n");
    if (csvf) fprintf(csvf, "scene,order,second,ns_per_sample,max_eta,subnormal_outputs,"
                            "subnormal_states\n");
    if (decay_run(1, seconds, 48000, "0.5", 0, csvf, err)) return -1;
    if (decay_run(2, fmax(1.0, seconds / 4), 8000, "0.1", 4, csvf, err)) return -1;
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: reissner-bench [--quick] [--csv FILE] [--plot FILE.png] [--decay [SECONDS]]\n"
            "                      [--help]\n"
            "       reissner-bench --orders [--preset NAME] [--quick] [--csv FILE]\n"
            "       reissner-bench --accuracy [--preset NAME] [--quick] [--csv FILE] [--plot PREFIX]\n"
            "                      [--cache DIR] [--truth 8|full]\n"
            "       reissner-bench --domain [--preset NAME] [--quick] [--csv FILE]\n"
            "                      [--plot PREFIX] [--cache DIR]\n"
            "       reissner-bench --polar [--preset NAME] [--quick] [--csv FILE] [--cache DIR]\n"
            "       reissner-bench --reference [--quick] [--csv FILE]\n"
            "  Order-1 synth cost (ns per output sample) against the number of modes, beside a\n"
            "  bare two-pole resonator bank of the same size (the floor), interleaved, medians;\n"
            "  then the real-time factor of the default scene (steel-e2, order 1, 48 kHz).\n"
            "  --quick       fewer and shorter repetitions (a rough figure in a few seconds)\n"
            "  --csv FILE    also write the table as CSV\n"
            "  --plot FILE   draw ns/sample against modes (log-log) to a PNG file\n"
            "  --orders      cost of Volterra orders 1-3 per strategy and mode cap, with the time\n"
            "                split (resonators, fields, sources, outputs, decimation)\n"
            "  --preset NAME the scene of --orders, --accuracy, --domain (default steel-e2)\n"
            "  --accuracy    error against the exact reference and cost of every knob (order,\n"
            "                modes, oversample, hold, strategy) over strike amplitudes; --plot\n"
            "                PREFIX draws PREFIX-pareto.png and PREFIX-amplitude.png; references\n"
            "                are cached in --cache DIR (default ./reissner-ref-cache); --truth\n"
            "                full takes the reference on the scene's full mode set instead of\n"
            "                the K = 8 one (modal truncation included in the error)\n"
            "  --domain      the amplitude where order 3 stops improving on order 1, with the\n"
            "                convergence indicators there (their thresholds' calibration); then\n"
            "                playing dynamics: truncated and renormalised orders 1-3 against\n"
            "                the reference, 0.1-30 N, lossless 0.3 s and (not --quick)\n"
            "                lossy 2 s, x2 and support.f1, the glide of partial 1, the -40/-20 dB\n"
            "                edges (CSV: a second block);\n"
            "                --plot PREFIX draws PREFIX-dynamics.png\n"
            "  --polar       non-planar strikes (strike turned 0, 20, 45 deg about the axis;\n"
            "                8 modes per family): truncated orders 1, 3 and the renormalised\n"
            "                order 1 (its degenerate pairs turned, MATH D28) against the\n"
            "                reference, 0.3-10 N, lossless 0.3 s and (not --quick) lossy 2 s:\n"
            "                x2 and x3 errors, glide of partial 1, out-of-plane leak\n"
            "  --reference   the exact reference solver: CPU and wall seconds of compute per\n"
            "                second of sound of both integrators (default and 8-mode scenes,\n"
            "                0.001-10 N), unconverged steps, and the stiff integrator's error\n"
            "                against 4x its substeps over 20 ms at 0.3 N\n"
            "  --decay [S]   instead: ns/sample per second of a decaying strike, order 1 for S\n"
            "                seconds (default 60, 1 to 3600) and order 2 for S/4 (denormals)\n"
            "  --help        this text\n");
}

int vbench_orders(const char *preset, int quick, FILE *csv); /* common_vbench.c */
int abench_accuracy(const char *preset, int quick, FILE *csv, const char *plot_prefix,
                    const char *cache_dir);
int abench_domain(const char *preset, int quick, FILE *csv, const char *plot_prefix,
                  const char *cache_dir);
int rbench_reference(int quick, FILE *csv); /* common_rbench.c */
int pbench_polar(const char *preset, int quick, FILE *csv, const char *cache_dir); /* pbench */
void abench_set_truth_full(int on);         /* common_abench.c */

int main(int argc, char **argv)
{
    const char *csv = NULL, *plot = NULL, *preset = "steel-e2", *cache = "reissner-ref-cache";
    int quick = 0, orders = 0, accuracy = 0, domain = 0, reference = 0, polar = 0;
    double decay = 0;
    char err[REISSNER_ERRLEN], msg[REISSNER_ERRLEN + 64];
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--quick")) {
            quick = 1;
        } else if (!strcmp(a, "--orders")) {
            orders = 1;
        } else if (!strcmp(a, "--accuracy")) {
            accuracy = 1;
        } else if (!strcmp(a, "--polar")) {
            polar = 1;
        } else if (!strcmp(a, "--domain")) {
            domain = 1;
        } else if (!strcmp(a, "--reference")) {
            reference = 1;
        } else if (!strcmp(a, "--truth")) {
            if (i + 1 >= argc || !argv[i + 1][0]) return fail("option --truth needs 8 or full");
            const char *v = argv[++i];
            if (!strcmp(v, "full")) abench_set_truth_full(1);
            else if (!strcmp(v, "8")) abench_set_truth_full(0);
            else {
                snprintf(msg, sizeof msg, "--truth '%s': unknown (accepted: 8, full)", v);
                return fail(msg);
            }
        } else if (!strcmp(a, "--cache")) {
            if (i + 1 >= argc || !argv[i + 1][0]) return fail("option --cache needs a directory");
            cache = argv[++i];
        } else if (!strcmp(a, "--preset")) {
            if (i + 1 >= argc || !argv[i + 1][0]) return fail("option --preset needs a name");
            preset = argv[++i];
        } else if (!strcmp(a, "--decay")) {
            decay = 60;
            if (i + 1 < argc && argv[i + 1][0] != '-') {
                char *end;
                const char *v = argv[++i];
                decay = strtod(v, &end);
                if (end == v || *end || !(decay >= 1 && decay <= 3600)) {
                    snprintf(msg, sizeof msg,
                             "--decay '%s': not a number of seconds in range (accepted: 1 to "
                             "3600)",
                             v);
                    return fail(msg);
                }
            }
        } else if (!strcmp(a, "--csv") || !strcmp(a, "--plot")) {
            if (i + 1 >= argc || !argv[i + 1][0]) {
                snprintf(msg, sizeof msg, "option %s needs a file name (see --help)", a);
                return fail(msg);
            }
            if (!strcmp(a, "--csv")) csv = argv[++i];
            else plot = argv[++i];
        } else {
            snprintf(msg, sizeof msg, "unknown %s '%s' (see --help)",
                     a[0] == '-' ? "option" : "argument", a);
            return fail(msg);
        }
    }
    if (reference) {
        FILE *cf = NULL;
        if (csv && !(cf = fopen(csv, "w"))) {
            snprintf(msg, sizeof msg, "--csv '%s': cannot open for writing", csv);
            return fail(msg);
        }
        int rc = rbench_reference(quick, cf) ? 1 : 0;
        if (cf && fclose(cf) != 0) rc = fail("--csv: write failed");
        return rc;
    }
    if (polar) {
        FILE *cf = NULL;
        if (csv && !(cf = fopen(csv, "w"))) {
            snprintf(msg, sizeof msg, "--csv '%s': cannot open for writing", csv);
            return fail(msg);
        }
        int rc = pbench_polar(preset, quick, cf, cache) ? 1 : 0;
        if (cf && fclose(cf) != 0) rc = fail("--csv: write failed");
        return rc;
    }
    if (accuracy || domain) {
        FILE *cf = NULL;
        if (csv && !(cf = fopen(csv, "w"))) {
            snprintf(msg, sizeof msg, "--csv '%s': cannot open for writing", csv);
            return fail(msg);
        }
        int rc = accuracy ? abench_accuracy(preset, quick, cf, plot, cache)
                          : abench_domain(preset, quick, cf, plot, cache);
        if (cf && fclose(cf) != 0) rc = fail("--csv: write failed");
        return rc;
    }
    if (plot) { /* fail now rather than after the run */
        FILE *pf = fopen(plot, "ab");
        if (!pf) {
            snprintf(msg, sizeof msg, "--plot '%s': cannot open for writing", plot);
            return fail(msg);
        }
        fclose(pf);
    }
    FILE *csvf = NULL;
    if (csv && !(csvf = fopen(csv, "w"))) {
        snprintf(msg, sizeof msg, "--csv '%s': cannot open for writing", csv);
        return fail(msg);
    }
    if (orders) {
        int rc = vbench_orders(preset, quick, csvf);
        if (csvf && fclose(csvf) != 0) rc = fail("--csv: write failed");
        return rc;
    }

    if (decay > 0) {
        if (plot) return fail("--plot draws the sweep; it does not go with --decay");
        int r = decay_bench(decay, csvf, err);
        if (csvf && fclose(csvf)) return fail("--csv: write failed");
        return r ? fail(err) : 0;
    }
    const int reps = quick ? 5 : 15;          /* repetitions per contender (odd: a true median) */
    const double target = quick ? 0.006 : 0.030; /* seconds per repetition of the synth */
    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    printf("reissner-bench (libreissner %s)%s\n", reissner_version(), quick ? " --quick" : "");
    printf("cpu:      %s (one thread)\n", cpu);
    printf("compiler: %s\n", __VERSION__);
    printf("flags:    %s\n", REISSNER_BUILD_FLAGS);
    printf("method:   %d repetitions of >= %.0f ms each; within each, synth and floor take turns "
           "every 1/%d of the input;\n          ns/sample = median over all turns, ratio = median "
           "over the pairs of neighbouring turns\n\n",
           reps, 1e3 * target, CHUNKS);

    /* (a) the sweep */
    size_t maxlen = 1u << 22;
    double *in = malloc(maxlen * sizeof *in);
    if (!in) return fail("out of memory");
    noise(in, maxlen, 0.1);
    bench_result res[NSWEEP];
    printf("(a) order 1 against the number of modes (scene: 10 m thin string, 1 output, hold "
           "zoh, white-noise input)\n");
    printf("  %6s %14s %14s %8s %10s %9s\n", "modes", "synth ns/smp", "floor ns/smp", "ratio",
           "RTF@48k", "samples");
    if (csvf)
        fprintf(csvf, "scene,modes,outputs,synth_ns_per_sample,floor_ns_per_sample,ratio,"
                      "rtf_at_fs,fs,samples,repeats\n");
    for (int k = 0; k < NSWEEP; k++) {
        reissner_scene sc;
        int n_out;
        if (sweep_scene(&sc, SWEEP[k], NULL, 0, err) ||
            measure_noise(&sc, SWEEP[k], in, maxlen, reps, target, &res[k], &n_out, err))
            return fail(err);
        double rtf = 1e9 / (res[k].synth_ns * 48000.0);
        printf("  %6d %14.2f %14.2f %8.2f %10.1f %9zu\n", SWEEP[k], res[k].synth_ns,
               res[k].floor_ns, res[k].ratio, rtf, res[k].samples);
        fflush(stdout);
        if (csvf)
            fprintf(csvf, "sweep,%d,%d,%.4f,%.4f,%.4f,%.2f,48000,%zu,%d\n", SWEEP[k], n_out,
                    res[k].synth_ns, res[k].floor_ns, res[k].ratio, rtf, res[k].samples, reps);
    }
    double worst = 0;
    for (int k = 0; k < NSWEEP; k++)
        if (SWEEP[k] >= 10) worst = fmax(worst, res[k].ratio);
    printf("  worst ratio for >= 10 modes: %.2f (target <= 1.5)\n\n", worst);

    /* (a') other settings of the same scene, at VARIANT_MODES modes */
    {
        static const char *const foh[][2] = {{"excite.hold", "foh"}};
        static const char *const two[][2] = {{"listen.position", "0"},
                                             {"listen.quantity", "support.f2, support.f1"}};
        static const char *const vel[][2] = {{"listen.position", "0.3"},
                                             {"listen.quantity", "b2.vel"}};
        static const char *const four[][2] = {
            {"listen.position", "0.3"}, {"listen.quantity", "b2, b2.vel, b2.acc, support.f2"},
            {"excite.hold", "foh"}};
        static const struct {
            const char *label;
            const char *const (*kv)[2];
            int n;
        } var[] = {{"hold foh, support.f2", foh, 1},
                   {"zoh, 2 outputs: support.f2, support.f1", two, 2},
                   {"zoh, 1 output: b2.vel at 0.3", vel, 2},
                   {"foh, 4 outputs: b2, b2.vel, b2.acc, support.f2", four, 3}};
        printf("(a') the same scene at %d modes, other settings (the floor has 1 output)\n",
               VARIANT_MODES);
        printf("  %-48s %12s %12s %7s\n", "settings", "synth ns", "floor ns", "ratio");
        for (size_t k = 0; k < sizeof var / sizeof var[0]; k++) {
            reissner_scene sc;
            bench_result r;
            int n_out;
            if (sweep_scene(&sc, VARIANT_MODES, var[k].kv, var[k].n, err) ||
                measure_noise(&sc, VARIANT_MODES, in, maxlen, reps, target, &r, &n_out, err))
                return fail(err);
            printf("  %-48s %12.2f %12.2f %7.2f\n", var[k].label, r.synth_ns, r.floor_ns,
                   r.ratio);
            fflush(stdout);
            if (csvf)
                fprintf(csvf, "\"variant: %s\",%d,%d,%.4f,%.4f,%.4f,%.2f,48000,%zu,%d\n",
                        var[k].label, VARIANT_MODES, n_out, r.synth_ns, r.floor_ns, r.ratio,
                        1e9 / (r.synth_ns * 48000.0), r.samples, reps);
        }
        printf("\n");
    }

    /* (b) the default scene, rendered as reissner-render does: its own strike, from rest */
    {
        reissner_scene sc;
        bench_case c;
        reissner_scene_default(&sc);
        if (case_open(&c, &sc, err)) return fail(err);
        const reissner_scene *ms = reissner_model_scene(c.model);
        double fs = reissner_model_sample_rate(c.model);
        size_t total = (size_t)llround(ms->duration * fs);
        double *ex = malloc(total * sizeof *ex + 1);
        if (!ex) return fail("out of memory");
        reissner_scene_excitation(ms, fs, 0, total, ex);
        c.in = ex;
        c.len = total;
        time_synth(&c, 0, total);
        time_floor(&c, 0, total);
        bench_result r;
        if (run_case(&c, reps, chunk_of(total), 1, &r)) return fail("out of memory");
        double rtf = 1e9 / (r.synth_ns * fs);
        char outs[256] = "";
        for (int o = 0; o < c.n_out; o++) {
            char nm[64];
            reissner_output_name(&ms->outputs[o], nm, sizeof nm);
            snprintf(outs + strlen(outs), sizeof outs - strlen(outs), "%s%s", o ? ", " : "", nm);
        }
        printf("(b) default scene: preset %s, order %d, %g Hz, %d modes, %d outputs (%s), hold "
               "%s, %.3g s strike rendering\n",
               ms->preset, ms->order, fs, c.nd, c.n_out, outs,
               ms->excite_hold == REISSNER_HOLD_ZOH ? "zoh" : "foh", ms->duration);
        printf("  real-time factor %.1fx at %g Hz on one thread: %.2f ns per output sample "
               "(all %d channels); floor (%d modes) %.2f ns, ratio %.2f\n",
               rtf, fs, r.synth_ns, c.n_out, c.nd, r.floor_ns, r.ratio);
        if (csvf)
            fprintf(csvf, "%s,%d,%d,%.4f,%.4f,%.4f,%.2f,%g,%zu,%d\n", ms->preset, c.nd, c.n_out,
                    r.synth_ns, r.floor_ns, r.ratio, rtf, fs, total, reps);
        sink_total += c.sink;
        free(ex);
        case_close(&c);
    }
    free(in);
    if (sink_total == 12345.678) printf(" "); /* keeps every output alive */
    if (csvf) {
        if (fclose(csvf)) {
            snprintf(msg, sizeof msg, "--csv '%s': write failed", csv);
            return fail(msg);
        }
        printf("wrote %s\n", csv);
    }
    if (plot) {
        if (plot_png(plot, res, cpu, err)) return fail(err);
        printf("wrote %s\n", plot);
    }
    return 0;
}

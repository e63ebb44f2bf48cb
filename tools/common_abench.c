/* reissner-bench --accuracy: the measured speed/accuracy trade of the Volterra knobs (MATH §8).
 *
 * The scene: a preset (default steel-e2, 48 kHz, its raised-cosine strike at 1/7 of the length),
 * listening to the support force's axial and transverse components (support.f1, support.f2: both
 * parities), the first T = 10 ms (20 ms without --quick) from rest.  The truth: the exact
 * reference solver (reference.h) on the mode set of K = 8 transverse modes (and every wavenumber
 * the orders reach), at the synth's internal rate M·fs, fed the same held input and decimated by
 * the same linear-phase filter (MATH §6), cached on disk (keyed by the scene text, M, T and the
 * library version).  For every strike amplitude, order N ∈ {1, 2, 3}, oversample M ∈ {2, 3},
 * hold of the internal sources (zoh, foh; order ≥ 2), strategy (quadrature, fft) and mode cap
 * (synth.modes = 4: modal truncation against the K = 8 truth; 8): the cost (ns per output sample,
 * median of 3 renders) and the error 10 log10(Σ (y − r)² / Σ r²) over both channels (dB, §8),
 * per channel too, with the convergence indicators (Kirchhoff–Carrier ratio, ρ31) at the end.
 * Output: a table, a CSV (--csv), and two PNG plots (--plot PREFIX: PREFIX-pareto.png, error
 * against cost at one amplitude; PREFIX-amplitude.png, error against amplitude per order). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <cairo.h>
#include "reissner/partials.h"
#include "reissner/reissner.h"
#include "bench_util.h"
#include "reissner/decimator.h"

int abench_accuracy(const char *preset, int quick, FILE *csv, const char *plot_prefix,
                    const char *cache_dir);

enum { AB_MAXNS = 96000, AB_MAXROWS = 512 };

typedef struct {
    double amp;
    int order, modes, M, foh, fft;
    int hold, D; /* 0 zoh, 1 foh, 2 cubic; synth.source_interval */
    double ns, rt, err, err1, err2, kc, rho, cents;
    double rho_rn; /* the renormalised engine's indicator, its largest (MATH D25) */
    unsigned long clamps;
} ab_row;

static int ab_set(reissner_scene *s, const char *k, const char *v, char *err)
{
    return reissner_scene_set(s, k, v, err) != REISSNER_OK;
}

static int ab_setd(reissner_scene *s, const char *k, double v, char *err)
{
    char b[64];
    snprintf(b, sizeof b, "%.17g", v);
    return ab_set(s, k, b, err);
}

/* The sweeps' scene: the preset with K = 8 modes, listening to support.f1 and support.f2 at the
 * support, T seconds; 0, or 1 after printing the error. */
static int ab_base(const char *preset, double T, reissner_scene *base)
{
    char err[REISSNER_ERRLEN];
    if (reissner_scene_preset(base, preset, err) || ab_set(base, "synth.modes", "8", err) ||
        ab_set(base, "listen.quantity", "support.f1, support.f2", err) ||
        ab_set(base, "listen.position", "0, 0", err) || ab_setd(base, "synth.duration", T, err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    return 0;
}

/* FNV-1a of the scene as written, plus M and the length */
static uint64_t ab_key(const reissner_scene *s, int M, int ns)
{
    uint64_t h = 1469598103934665603ull;
    FILE *f = tmpfile();
    if (f) {
        reissner_scene_write(s, f);
        fprintf(f, "M=%d ns=%d lib=%s\n", M, ns, reissner_version());
        rewind(f);
        int c;
        while ((c = fgetc(f)) != EOF) h = (h ^ (uint64_t)(unsigned char)c) * 1099511628211ull;
        fclose(f);
    }
    return h;
}

/* The truth: the reference on the sweep's K = 8 mode set (0), or on the scene's full mode set
 * (1: --truth full, synth.modes = 0 for the reference only). */
static int ab_truth_full;
void abench_set_truth_full(int on);
void abench_set_truth_full(int on) { ab_truth_full = on; }

/* The reference's two channels at the output rate (ns samples), from the cache or computed. */
static int ab_reference(const reissner_scene *s0, int M, int ns, const char *dir, double *r0,
                        double *r1, double *secs, char *err)
{
    reissner_scene sfull = *s0;
    if (ab_truth_full && reissner_scene_set(&sfull, "synth.modes", "0", err)) return -1;
    return bench_reference_cached(&sfull, M, ns, dir, r0, r1, secs, err);
}

int bench_reference_cached(const reissner_scene *s, int M, int ns, const char *dir, double *r0,
                           double *r1, double *secs, char *err)
{
    char path[1024]; /* the cache key is this scene's text */
    snprintf(path, sizeof path, "%s/ref-%016llx.bin", dir,
             (unsigned long long)ab_key(s, M, ns));
    FILE *f = fopen(path, "rb");
    *secs = 0;
    if (f) {
        size_t a = fread(r0, sizeof(double), (size_t)ns, f),
               b = fread(r1, sizeof(double), (size_t)ns, f);
        fclose(f);
        if (a == (size_t)ns && b == (size_t)ns) return 0;
    }
    double t0 = bu_now();
    reissner_reference *ref;
    reissner_scene sm = *s;
    char mv[16];
    snprintf(mv, sizeof mv, "%d", M);
    /* the reference runs at M·fs (the synth's internal rate for that oversampling) and decimates
     * by the synth's filter itself */
    if (reissner_scene_set(&sm, "synth.oversample", mv, err) ||
        reissner_reference_create(&sm, &ref, err))
        return -1;
    double *in = calloc((size_t)ns + 1, sizeof *in);
    if (!in) {
        reissner_reference_free(ref);
        snprintf(err, REISSNER_ERRLEN, "bench: out of memory");
        return -1;
    }
    reissner_scene_excitation(s, s->sample_rate, 0, (size_t)ns + 1, in);
    int rc = 0;
    for (int t = 0; t < ns && !rc; t++) {
        double *zo[2] = {&r0[t], &r1[t]};
        if (reissner_reference_process(ref, &in[t], zo, 1) != REISSNER_OK) {
            snprintf(err, REISSNER_ERRLEN, "reference did not converge at sample %d", t);
            rc = -1;
        }
    }
    free(in);
    reissner_reference_free(ref);
    if (rc) return -1;
    *secs = bu_now() - t0;
    mkdir(dir, 0777);
    if ((f = fopen(path, "wb"))) {
        fwrite(r0, sizeof(double), (size_t)ns, f);
        fwrite(r1, sizeof(double), (size_t)ns, f);
        fclose(f);
    }
    return 0;
}

/* One Volterra run: cost (median of `reps` renders) and error against (r0, r1); the two channels
 * aligned with the reference into o0, o1 (ns samples, the tail past the latency zero) unless
 * NULL. */
static int ab_run_out(const reissner_scene *s, int ns, const double *r0, const double *r1,
                      ab_row *row, int reps, double *o0, double *o1, char *err)
{
    reissner_model *m;
    reissner_synth *sy;
    if (reissner_model_create(s, &m, err)) return -1;
    if (reissner_synth_create(m, &sy, err)) {
        reissner_model_free(m);
        return -1;
    }
    static double in[AB_MAXNS], y0[AB_MAXNS], y1[AB_MAXNS];
    double t[3];
    if (reps < 1 || reps > 3) reps = 3;
    reissner_scene_excitation(s, s->sample_rate, 0, (size_t)ns, in);
    for (int rep = 0; rep < reps; rep++) {
        reissner_synth_reset(sy);
        double a = bu_now();
        for (int pos = 0; pos < ns; pos += 256) {
            int n = ns - pos < 256 ? ns - pos : 256;
            double *o[2] = {y0 + pos, y1 + pos};
            reissner_synth_process(sy, in + pos, o, (size_t)n);
        }
        t[rep] = bu_now() - a;
    }
    qsort(t, (size_t)reps, sizeof t[0], bu_cmp_double);
    row->ns = 1e9 * t[reps / 2] / ns;
    row->rt = ns / s->sample_rate / t[reps / 2];
    /* the synth's latency beyond the reference's decimator (the chunk of a source interval > 1,
     * D12): compare y[i + extra] with r[i] */
    int extra = 0;
    if (s->order > 1 || s->oversample > 1) {
        reissner_decimator *d;
        double pass = fmin(reissner_scene_effective_cutoff(s), 0.45 * s->sample_rate);
        if (reissner_decimator_create(reissner_model_oversample(m), 2, s->sample_rate, pass, 120.0,
                                      &d, err) == REISSNER_OK) {
            extra = reissner_synth_latency(sy) - reissner_decimator_delay(d);
            reissner_decimator_free(d);
        }
        if (extra < 0 || extra >= ns) extra = 0;
    }
    double e0 = 0, e1 = 0, n0 = 0, n1 = 0;
    for (int i = 0; i + extra < ns; i++) {
        e0 += (y0[i + extra] - r0[i]) * (y0[i + extra] - r0[i]);
        e1 += (y1[i + extra] - r1[i]) * (y1[i + extra] - r1[i]);
        n0 += r0[i] * r0[i];
        n1 += r1[i] * r1[i];
    }
    for (int i = 0; i < ns && (o0 || o1); i++) {
        if (o0) o0[i] = i + extra < ns ? y0[i + extra] : 0.0;
        if (o1) o1[i] = i + extra < ns ? y1[i + extra] : 0.0;
    }
    row->err = 10 * log10((e0 + e1) / (n0 + n1));
    row->err1 = n0 > 0 ? 10 * log10(e0 / n0) : 0;
    row->err2 = n1 > 0 ? 10 * log10(e1 / n1) : 0;
    reissner_synth_status st;
    reissner_synth_get_status(sy, &st);
    row->kc = st.kc_ratio_max;
    row->rho = st.rho31_max;
    row->cents = st.renorm_cents_max;
    row->rho_rn = st.renorm_rho_max;
    row->clamps = st.renorm_clamps;
    reissner_synth_free(sy);
    reissner_model_free(m);
    return 0;
}

static int ab_run(const reissner_scene *s, int ns, const double *r0, const double *r1, ab_row *row,
                  char *err)
{
    return ab_run_out(s, ns, r0, r1, row, 3, NULL, NULL, err);
}

/* ---- plots ---------------------------------------------------------------------------------- */

static const double ab_col[4][3] = {{0, 0, 0}, {0.12, 0.47, 0.71}, {0.84, 0.37, 0.05},
                                    {0.17, 0.63, 0.17}};

static void ab_frame(cairo_t *cr, double x0, double x1, double y0, double y1, double xlo,
                     double xhi, double ylo, double yhi, const char *xl, const char *yl,
                     const char *title, int W, int H)
{
    char lab[32];
    cairo_text_extents_t te;
    cairo_set_font_size(cr, 13);
    cairo_set_line_width(cr, 1);
    for (double d = pow(10, floor(log10(xlo))); d <= xhi * 1.0001; d *= 10)
        for (int k = 1; k <= 9; k++) {
            double v = d * k;
            if (v < xlo * 0.9999 || v > xhi * 1.0001) continue;
            double px = x0 + (log10(v) - log10(xlo)) / (log10(xhi) - log10(xlo)) * (x1 - x0);
            double g = k == 1 ? 0.75 : 0.92;
            cairo_set_source_rgb(cr, g, g, g);
            cairo_move_to(cr, px, y0);
            cairo_line_to(cr, px, y1);
            cairo_stroke(cr);
            if (k == 1 || (xhi / xlo < 100 && (k == 2 || k == 5))) {
                snprintf(lab, sizeof lab, "%g", v);
                cairo_text_extents(cr, lab, &te);
                cairo_set_source_rgb(cr, 0, 0, 0);
                cairo_move_to(cr, px - te.width / 2, y0 + 18);
                cairo_show_text(cr, lab);
            }
        }
    for (double v = ceil(ylo / 20) * 20; v <= yhi + 1e-9; v += 20) {
        double py = y0 + (v - ylo) / (yhi - ylo) * (y1 - y0);
        cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
        cairo_move_to(cr, x0, py);
        cairo_line_to(cr, x1, py);
        cairo_stroke(cr);
        snprintf(lab, sizeof lab, "%g", v);
        cairo_text_extents(cr, lab, &te);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, x0 - 8 - te.width, py + te.height / 2);
        cairo_show_text(cr, lab);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, x0, y1, x1 - x0, y0 - y1);
    cairo_stroke(cr);
    cairo_text_extents(cr, xl, &te);
    cairo_move_to(cr, (x0 + x1) / 2 - te.width / 2, H - 18);
    cairo_show_text(cr, xl);
    cairo_text_extents(cr, yl, &te);
    cairo_save(cr);
    cairo_move_to(cr, 22, (y0 + y1) / 2 + te.width / 2);
    cairo_rotate(cr, -3.14159265358979323846 / 2);
    cairo_show_text(cr, yl);
    cairo_restore(cr);
    cairo_set_font_size(cr, 15);
    cairo_text_extents(cr, title, &te);
    cairo_move_to(cr, W / 2.0 - te.width / 2, 26);
    cairo_show_text(cr, title);
}

static double ab_px(double v, double lo, double hi, double a, double b)
{
    return a + (log10(v) - log10(lo)) / (log10(hi) - log10(lo)) * (b - a);
}

static double ab_py(double v, double lo, double hi, double a, double b)
{
    return a + (v - lo) / (hi - lo) * (b - a);
}

/* The next vertex of a polyline: a move for the first (then *first = 0), a line after. */
static void ab_vertex(cairo_t *cr, int *first, double px, double py)
{
    if (*first) cairo_move_to(cr, px, py);
    else cairo_line_to(cr, px, py);
    *first = 0;
}

/* A white W × H canvas with the plots' font (cr on *sf). */
static cairo_t *ab_canvas(int W, int H, cairo_surface_t **sf)
{
    *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
    cairo_t *cr = cairo_create(*sf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    return cr;
}

/* Write the canvas to PREFIX-NAME.png and free it; 0, or −1 with the error. */
static int ab_png(cairo_t *cr, cairo_surface_t *sf, const char *prefix, const char *name,
                  char *err)
{
    char path[1024];
    snprintf(path, sizeof path, "%s-%s.png", prefix, name);
    cairo_status_t cs = cairo_surface_write_to_png(sf, path);
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
    if (cs != CAIRO_STATUS_SUCCESS) {
        snprintf(err, REISSNER_ERRLEN, "--plot '%.300s': %s", path, cairo_status_to_string(cs));
        return -1;
    }
    return 0;
}

static int ab_plots(const char *prefix, const char *preset, const ab_row *r, int nr,
                    double amp_pareto, char *err)
{
    const int W = 900, H = 560;
    const double x0 = 80, x1 = W - 190, y0 = H - 60, y1 = 45;
    for (int pl = 0; pl < 2; pl++) {
        cairo_surface_t *sf;
        cairo_t *cr = ab_canvas(W, H, &sf);
        double xlo = INFINITY, xhi = 0, ylo = INFINITY, yhi = -INFINITY;
        for (int i = 0; i < nr; i++) {
            if (pl == 0 && r[i].amp != amp_pareto) continue;
            double x = pl == 0 ? r[i].ns : r[i].amp;
            xlo = fmin(xlo, x), xhi = fmax(xhi, x);
            ylo = fmin(ylo, r[i].err), yhi = fmax(yhi, r[i].err);
            if (pl == 1) ylo = fmin(ylo, fmin(r[i].err1, r[i].err2));
        }
        if (!(xhi > 0)) {
            cairo_destroy(cr);
            cairo_surface_destroy(sf);
            continue;
        }
        xlo = pow(10, floor(log10(xlo) * 2) / 2), xhi = pow(10, ceil(log10(xhi) * 2) / 2);
        ylo = floor(ylo / 20) * 20, yhi = fmax(0, ceil(yhi / 20) * 20);
        char title[160];
        if (pl == 0)
            snprintf(title, sizeof title,
                     "error against cost, %s, strike %g N (support.f1 + support.f2)", preset,
                     amp_pareto);
        else
            snprintf(title, sizeof title,
                     "error per channel against strike amplitude (modes 8, oversample 3, fft, foh)");
        ab_frame(cr, x0, x1, y0, y1, xlo, xhi, ylo, yhi,
                 pl == 0 ? "ns per output sample (log)" : "strike amplitude [N] (log)",
                 "error against the exact reference [dB]", title, W, H);
        if (pl == 0) {
            /* every configuration: colour = order, filled = 8 modes, open = 4 */
            for (int i = 0; i < nr; i++) {
                if (r[i].amp != amp_pareto) continue;
                double px = ab_px(r[i].ns, xlo, xhi, x0, x1), py = ab_py(r[i].err, ylo, yhi, y0, y1);
                const double *c = ab_col[r[i].order];
                cairo_set_source_rgb(cr, c[0], c[1], c[2]);
                cairo_new_sub_path(cr);
                cairo_arc(cr, px, py, 4.5, 0, 6.2832);
                if (r[i].modes == 8) cairo_fill(cr);
                else cairo_stroke(cr);
            }
            /* the Pareto front: the lowest error for at most the cost */
            int idx[AB_MAXROWS], m = 0;
            for (int i = 0; i < nr; i++)
                if (r[i].amp == amp_pareto) idx[m++] = i;
            for (int a = 1; a < m; a++)
                for (int b = a; b > 0 && r[idx[b]].ns < r[idx[b - 1]].ns; b--) {
                    int t = idx[b];
                    idx[b] = idx[b - 1];
                    idx[b - 1] = t;
                }
            double best = INFINITY;
            int first = 1;
            cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
            cairo_set_line_width(cr, 1.5);
            for (int a = 0; a < m; a++) {
                const ab_row *q = &r[idx[a]];
                if (q->err >= best) continue;
                double px = ab_px(q->ns, xlo, xhi, x0, x1);
                if (!first) cairo_line_to(cr, px, ab_py(best, ylo, yhi, y0, y1));
                best = q->err;
                double py = ab_py(best, ylo, yhi, y0, y1);
                if (first) cairo_move_to(cr, px, py);
                else cairo_line_to(cr, px, py);
                first = 0;
            }
            cairo_stroke(cr);
        } else {
            /* per channel: solid the transverse support.f2 (odd orders), dashed the axial
             * support.f1 (even orders; order 1 has none: 0 dB, not drawn) */
            for (int ch = 0; ch < 2; ch++)
                for (int N = 1; N <= 3; N++) {
                    if (ch == 1 && N == 1) continue;
                    const double *c = ab_col[N];
                    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
                    cairo_set_line_width(cr, 2);
                    double dash[2] = {7, 4};
                    cairo_set_dash(cr, dash, ch ? 2 : 0, 0);
                    int first = 1;
                    cairo_new_path(cr);
                    for (int i = 0; i < nr; i++) {
                        const ab_row *q = &r[i];
                        if (q->order != N || q->modes != 8 || q->M != 3 ||
                            (N > 1 && (!q->fft || !q->foh)))
                            continue;
                        double e = ch ? q->err1 : q->err2;
                        ab_vertex(cr, &first, ab_px(q->amp, xlo, xhi, x0, x1),
                                  ab_py(e, ylo, yhi, y0, y1));
                    }
                    cairo_stroke(cr);
                    cairo_set_dash(cr, NULL, 0, 0);
                    for (int i = 0; i < nr; i++) {
                        const ab_row *q = &r[i];
                        if (q->order != N || q->modes != 8 || q->M != 3 ||
                            (N > 1 && (!q->fft || !q->foh)))
                            continue;
                        double e = ch ? q->err1 : q->err2;
                        cairo_new_sub_path(cr);
                        cairo_arc(cr, ab_px(q->amp, xlo, xhi, x0, x1), ab_py(e, ylo, yhi, y0, y1),
                                  4, 0, 6.2832);
                        cairo_fill(cr);
                    }
                }
        }
        /* legend */
        cairo_new_path(cr);
        cairo_set_font_size(cr, 13);
        for (int N = 1; N <= 3; N++) {
            const double *c = ab_col[N];
            cairo_set_source_rgb(cr, c[0], c[1], c[2]);
            cairo_new_sub_path(cr);
            cairo_arc(cr, x1 + 25, y1 + 20 + 22 * N, 5, 0, 6.2832);
            cairo_fill(cr);
            char lab[32];
            snprintf(lab, sizeof lab, "order %d", N);
            cairo_set_source_rgb(cr, 0, 0, 0);
            cairo_move_to(cr, x1 + 38, y1 + 25 + 22 * N);
            cairo_show_text(cr, lab);
        }
        if (pl == 0) {
            cairo_move_to(cr, x1 + 18, y1 + 125);
            cairo_show_text(cr, "filled: 8 modes");
            cairo_move_to(cr, x1 + 18, y1 + 145);
            cairo_show_text(cr, "open: 4 modes");
            cairo_move_to(cr, x1 + 18, y1 + 165);
            cairo_show_text(cr, "line: Pareto front");
        } else {
            cairo_move_to(cr, x1 + 18, y1 + 125);
            cairo_show_text(cr, "solid: support.f2");
            cairo_move_to(cr, x1 + 18, y1 + 145);
            cairo_show_text(cr, "  (transverse)");
            cairo_move_to(cr, x1 + 18, y1 + 165);
            cairo_show_text(cr, "dashed: support.f1");
            cairo_move_to(cr, x1 + 18, y1 + 185);
            cairo_show_text(cr, "  (axial)");
        }
        if (ab_png(cr, sf, prefix, pl == 0 ? "pareto" : "amplitude", err)) return -1;
    }
    return 0;
}


/* Partials of the transverse support force, rendering against reference: the 8 strongest
 * partials of r (reissner_partials, window 2048 from t = 0), each matched to the nearest partial
 * of y; the largest |frequency error| [cents] and |amplitude error| [dB] over them. */
static int ab_partial_errors(const double *y, const double *r, int ns, double fs, double *cents,
                             double *db, char *err)
{
    reissner_partials_config c;
    reissner_partials_config_default(&c, fs);
    c.window = 2048;
    c.max_partials = 8;
    c.threshold_db = 60;
    c.fmin = 40;
    c.fmax = 2000;
    reissner_analyzer *a;
    if (reissner_analyzer_create(&c, &a, err)) return -1;
    reissner_partial pr[8], py[8];
    int nr = 0, ny = 0;
    if (reissner_partials_estimate(a, r, (size_t)ns, 0, pr, 8, &nr, err) ||
        reissner_partials_estimate(a, y, (size_t)ns, 0, py, 8, &ny, err)) {
        reissner_analyzer_free(a);
        return -1;
    }
    reissner_analyzer_free(a);
    *cents = 0, *db = 0;
    for (int i = 0; i < nr; i++) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < ny; j++) {
            double d = fabs(1200 * log2(py[j].freq / pr[i].freq));
            if (d < bd) bd = d, best = j;
        }
        if (best < 0 || bd > 50) { /* a partial of the truth not found */
            *cents = INFINITY;
            continue;
        }
        *cents = fmax(*cents, bd);
        *db = fmax(*db, fabs(20 * log10(py[best].amp / pr[i].amp)));
    }
    return 0;
}

/* The partial table: 0.3 N and 1 N, orders 1-3, 8 modes, M = 3, foh, fft, the first 100 ms. */
static int ab_partials(const reissner_scene *base, const char *cache_dir)
{
    char err[REISSNER_ERRLEN];
    const double T = 0.1;
    const int ns = (int)(T * base->sample_rate);
    static double r0[AB_MAXNS], r1[AB_MAXNS], y0[AB_MAXNS], y1[AB_MAXNS];
    static const double amps[2] = {0.3, 1.0};
    printf("\nPartials of support.f2 over the first 100 ms (8 strongest of the reference, window "
           "2048, least-squares refined): largest errors\n");
    printf("%9s %5s %14s %14s\n", "amplitude", "order", "freq [cents]", "amp [dB]");
    for (int ia = 0; ia < 2; ia++) {
        reissner_scene s = *base;
        if (ab_setd(&s, "excite.amplitude", amps[ia], err) || ab_setd(&s, "synth.duration", T, err) ||
            ab_set(&s, "synth.oversample", "3", err) || ab_set(&s, "synth.order", "3", err))
            return -1;
        double secs;
        if (ab_reference(&s, 3, ns, cache_dir, r0, r1, &secs, err)) {
            fprintf(stderr, "reissner-bench: reference: %s\n", err);
            return -1;
        }
        if (secs > 0)
            fprintf(stderr, "(100 ms reference at %g N computed in %.1f s and cached)\n", amps[ia],
                    secs);
        for (int N = 1; N <= 3; N++) {
            reissner_scene v = s;
            char o[16];
            snprintf(o, sizeof o, "%d", N);
            if (ab_set(&v, "synth.order", o, err)) return -1;
            reissner_model *m;
            reissner_synth *sy;
            if (reissner_model_create(&v, &m, err) || reissner_synth_create(m, &sy, err)) {
                fprintf(stderr, "reissner-bench: %s\n", err);
                return -1;
            }
            static double in[AB_MAXNS];
            reissner_scene_excitation(&v, v.sample_rate, 0, (size_t)ns, in);
            double *out[2] = {y0, y1};
            reissner_synth_process(sy, in, out, (size_t)ns);
            reissner_synth_free(sy);
            reissner_model_free(m);
            double cents, db;
            if (ab_partial_errors(y1, r1, ns, v.sample_rate, &cents, &db, err)) {
                fprintf(stderr, "reissner-bench: partials: %s\n", err);
                return -1;
            }
            if (isinf(cents))
                printf("%9g %5d %14s %14.3g   (a partial of the reference has no match within "
                       "50 cents)\n", amps[ia], N, "missing", db);
            else
                printf("%9g %5d %14.3g %14.3g\n", amps[ia], N, cents, db);
        }
    }
    return 0;
}

int abench_accuracy(const char *preset, int quick, FILE *csv, const char *plot_prefix,
                    const char *cache_dir)
{
    char err[REISSNER_ERRLEN];
    static const double amps_full[] = {0.03, 0.1, 0.3, 1, 3}, amps_quick[] = {0.1, 0.3, 1};
    const double *amps = quick ? amps_quick : amps_full;
    const int namp = quick ? 3 : 5;
    static const int Ms_full[] = {1, 2, 3}, Ms_quick[] = {1, 3};
    const int *Ms = quick ? Ms_quick : Ms_full, nM = quick ? 2 : 3;
    const double T = quick ? 0.01 : 0.02;
    reissner_scene base;
    if (ab_base(preset, T, &base)) return 1;
    const int ns = (int)(T * base.sample_rate);
    static ab_row rows[AB_MAXROWS];
    int nr = 0;
    printf("Speed/accuracy of the Volterra knobs: %s, its strike, support.f1 + support.f2, "
           "first %.0f ms;\ntruth: the exact reference (integrator %s) on %s at the same "
           "internal rate and decimator (cached in %s)\n\n",
           preset, 1e3 * T,
           base.ref_integrator == REISSNER_REF_STIFF ? "stiff" : "collocation",
           ab_truth_full ? "the scene's full mode set (--truth full; modes 0 = all)"
                         : "K = 8 transverse modes",
           cache_dir);
    printf("%9s %5s %5s %4s %8s %-10s %10s %9s %9s %9s %9s %8s %8s\n", "amplitude", "order",
           "modes", "M", "hold", "strategy", "ns/sample", "x rt", "err [dB]", "f1 [dB]",
           "f2 [dB]", "KC", "rho31");
    if (csv)
        fprintf(csv, "scene,amplitude,order,modes,oversample,hold,strategy,ns_per_sample,"
                     "rt_factor,error_db,error_f1_db,error_f2_db,kc_ratio,rho31\n");
    static double r0[AB_MAXNS], r1[AB_MAXNS];
    for (int ia = 0; ia < namp; ia++)
        for (int im = 0; im < nM; im++) {
            reissner_scene s = base;
            if (ab_setd(&s, "excite.amplitude", amps[ia], err) ||
                ab_setd(&s, "synth.oversample", Ms[im], err) || ab_set(&s, "synth.order", "3", err)) {
                fprintf(stderr, "reissner-bench: %s\n", err);
                return 1;
            }
            double secs;
            if (ab_reference(&s, Ms[im], ns, cache_dir, r0, r1, &secs, err)) {
                fprintf(stderr, "reissner-bench: reference: %s\n", err);
                return 1;
            }
            if (secs > 0)
                fprintf(stderr, "(reference at %g N, M = %d computed in %.1f s and cached)\n",
                        amps[ia], Ms[im], secs);
            /* the holds of the internal sources: (hold, source interval) */
            static const int hv[][2] = {{1, 1}, {0, 1}, {2, 1}, {2, 2}, {2, 4}, {2, 8}};
            static const char *const hname[] = {"zoh", "foh", "cubic"};
            for (int N = 1; N <= 3; N++)
                for (int ih = 0; ih < 6; ih++)
                    for (int fft = 0; fft <= 1; fft++)
                        for (int mi = 0; mi < 2; mi++) {
                            /* K = 8 truth: modes 4 (truncation) and 8; full truth: 8 and all (0) */
                            const int modes = ab_truth_full ? (mi ? 0 : 8) : (mi ? 8 : 4);
                            const int main_row = mi == 1; /* the truth's own mode set */
                            const int hold = hv[ih][0], D = hv[ih][1], foh = hold == 1 && D == 1;
                            if (N == 1 && (ih > 0 || fft || Ms[im] == 1)) continue; /* no internal sources */
                            if (N > 1 && Ms[im] == 1 && hold == 0) continue;
                            if (N > 1 && (!main_row || !fft) && hold != 1) continue;
                            if (quick && (modes == 4 || (hold == 0 && N > 1) || !fft || D == 2 || D == 8) && N > 1) continue;
                            if (nr >= AB_MAXROWS) break;
                            char dstr[8];
                            snprintf(dstr, sizeof dstr, "%d", D);
                            reissner_scene v = s;
                            char o[16];
                            snprintf(o, sizeof o, "%d", N);
                            if (ab_set(&v, "synth.order", o, err) ||
                                ab_setd(&v, "synth.modes", modes, err) ||
                                ab_set(&v, "synth.hold", hname[hold], err) ||
                                ab_set(&v, "synth.source_interval", dstr, err) ||
                                ab_set(&v, "synth.strategy", fft ? "auto" : "quadrature", err)) {
                                fprintf(stderr, "reissner-bench: %s\n", err);
                                return 1;
                            }
                            ab_row *q = &rows[nr];
                            memset(q, 0, sizeof *q);
                            q->amp = amps[ia], q->order = N, q->modes = modes, q->M = Ms[im];
                            q->foh = foh, q->fft = fft, q->hold = hold, q->D = D;
                            if (ab_run(&v, ns, r0, r1, q, err)) {
                                fprintf(stderr, "reissner-bench: %s\n", err);
                                return 1;
                            }
                            const char *strat = N == 1 ? "-" : fft ? "fft" : "quadrature";
                            char hl[16];
                            snprintf(hl, sizeof hl, D > 1 ? "%s/%d" : "%s", hname[hold], D);
                            printf("%9g %5d %5d %4d %8s %-10s %10.0f %9.3g %9.1f %9.1f %9.1f %8.3g "
                                   "%8.3g\n",
                                   q->amp, N, modes, q->M, N == 1 ? "-" : hl,
                                   strat, q->ns, q->rt, q->err, q->err1, q->err2, q->kc, q->rho);
                            if (csv)
                                fprintf(csv, "%s,%g,%d,%d,%d,%s,%s,%.6g,%.6g,%.4f,%.4f,%.4f,"
                                             "%.6g,%.6g\n",
                                        preset, q->amp, N, modes, q->M, N == 1 ? "none" : hl,
                                        N == 1 ? "none" : fft ? "fft" : "quadrature", q->ns, q->rt,
                                        q->err, q->err1, q->err2, q->kc, q->rho);
                            fflush(stdout);
                            nr++;
                        }
        }
    if (plot_prefix && ab_plots(plot_prefix, preset, rows, nr, 0.3, err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    if (!quick && ab_partials(&base, cache_dir)) return 1;
    return 0;
}

/* ---- playing dynamics (issue 16): the engines against the reference over strike forces ---- */

enum { AB_NENG = 6, AB_NDYN = 6 };
static const char *const ab_eng_name[AB_NENG] = {"truncated 1",    "truncated 2",
                                                 "truncated 3",    "renormalised 1",
                                                 "renormalised 2", "renormalised 3"};
static const int ab_eng_order[AB_NENG] = {1, 2, 3, 1, 2, 3};
static const int ab_eng_rn[AB_NENG] = {0, 0, 0, 1, 1, 1};
static const double ab_eng_col[AB_NENG][3] = {{0.12, 0.47, 0.71}, {0.84, 0.37, 0.05},
                                              {0.17, 0.63, 0.17}, {0.80, 0.08, 0.10},
                                              {0.58, 0.40, 0.74}, {0.10, 0.10, 0.10}};
enum { AB_RN1 = 3 }; /* the engine whose shift and clamps the table reports */

typedef struct {
    double amp;
    double ex[AB_NENG], ea[AB_NENG]; /* error [dB]: transverse x2 at 0.3, axial support.f1 */
    double glide[AB_NENG + 1];       /* partial 1 against the linear f1 [cents]; [AB_NENG]: ref */
    double cents;                    /* the renormalised engine's largest shift */
    double rho[AB_NENG];             /* ρ31 = |u3|/|u1| of the order-3 engines (max) */
    double rho_rn;                   /* its indicator's largest (MATH D25) */
    unsigned long clamps;
    double ref_secs;                 /* the reference's compute (0: from the cache) */
} ab_dyn;

/* The frequency of partial 1 of y fitted over y[start .. start + len): the lowest of the refined
 * partials above 0.6 f_lin within 30 dB of the strongest of them (least squares over the whole
 * window, reissner_partials; partial 1 glides up, by 19 % at 10 N on steel-e2, and nothing of
 * the transverse motion lies between 0.6 f1 and f1); NAN when y is not finite there. */
double bench_partial1(const double *y, size_t start, size_t len, double fs, double f_lin)
{
    for (size_t i = start; i < start + len; i++)
        if (!isfinite(y[i])) return NAN;
    if (len < 4096) return NAN;
    reissner_partials_config c;
    reissner_partials_config_default(&c, fs);
    c.window = 4096;
    while (c.window * 2 <= len) c.window *= 2;
    c.fit_length = len;
    c.max_partials = 16;
    c.threshold_db = 30;
    c.fmin = 0.6 * f_lin;
    c.fmax = fmin(6 * f_lin, 0.45 * fs);
    char err[REISSNER_ERRLEN];
    reissner_analyzer *a;
    if (reissner_analyzer_create(&c, &a, err)) return NAN;
    reissner_partial p[16];
    int np = 0;
    double f = NAN;
    if (!reissner_partials_estimate(a, y, start + len, start, p, 16, &np, err) && np > 0)
        f = p[0].freq; /* sorted by frequency */
    reissner_analyzer_free(a);
    return f;
}

/* The largest force up to which e ≤ thr (e over the forces F[0..n), increasing): the first
 * crossing, interpolated in log F; 0 when already F[0] is above, INFINITY when never crossed. */
static double ab_edge(const double *F, const double *e, int n, double thr)
{
    if (!(e[0] <= thr)) return 0;
    for (int i = 1; i < n; i++)
        if (!(e[i] <= thr)) {
            if (!isfinite(e[i])) return F[i - 1];
            const double u = (thr - e[i - 1]) / (e[i] - e[i - 1]);
            return exp(log(F[i - 1]) + u * (log(F[i]) - log(F[i - 1])));
        }
    return INFINITY;
}

static void ab_edge_str(double f, double flast, char *b, size_t nb)
{
    if (f == 0) snprintf(b, nb, "below range");
    else if (isinf(f)) snprintf(b, nb, ">= %g N", flast);
    else snprintf(b, nb, "%.2g N", f);
}

/* The picture: error against strike force, one line per engine (solid transverse, dashed
 * axial), the −40 and −20 dB levels and each engine's transverse edges on them. */
static int ab_dyn_plot(const char *prefix, const char *preset, const ab_dyn *d, int nd,
                       char *err)
{
    const int W = 900, H = 560;
    const double x0 = 80, x1 = W - 230, y0 = H - 60, y1 = 45;
    double F[AB_NDYN], e[AB_NDYN];
    cairo_surface_t *sf;
    cairo_t *cr = ab_canvas(W, H, &sf);
    const double xlo = 0.1, xhi = 100;
    double ylo = 0;
    for (int i = 0; i < nd; i++)
        for (int k = 0; k < AB_NENG; k++) {
            if (isfinite(d[i].ex[k])) ylo = fmin(ylo, d[i].ex[k]);
            if (ab_eng_order[k] >= 2) ylo = fmin(ylo, d[i].ea[k]);
        }
    ylo = floor(ylo / 20) * 20;
    const double yhi = 40; /* the truncated series' secular growth beyond: clipped */
    char title[200];
    snprintf(title, sizeof title, "error against strike force, %s, 8 modes, lossless, 0.3 s",
             preset);
    ab_frame(cr, x0, x1, y0, y1, xlo, xhi, ylo, yhi, "strike force [N] (log)",
             "error against the exact reference [dB]", title, W, H);
    /* the domain levels */
    const double lev[2] = {-40, -20};
    for (int l = 0; l < 2; l++) {
        double py = ab_py(lev[l], ylo, yhi, y0, y1), dash[2] = {3, 3};
        cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
        cairo_set_line_width(cr, 1);
        cairo_set_dash(cr, dash, 2, 0);
        cairo_move_to(cr, x0, py);
        cairo_line_to(cr, x1, py);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
    }
    cairo_save(cr);
    cairo_rectangle(cr, x0, y1, x1 - x0, y0 - y1);
    cairo_clip(cr);
    for (int k = 0; k < AB_NENG; k++)
        for (int ch = 0; ch < 2; ch++) {
            if (ch == 1 && ab_eng_order[k] == 1) continue; /* order 1: no axial output (0 dB) */
            const double *c = ab_eng_col[k];
            cairo_set_source_rgb(cr, c[0], c[1], c[2]);
            /* orders 1 and 2 coincide on x2 and 2 and 3 on support.f1 (parity): the lower
             * order drawn wide beneath the higher */
            const int wide = (ch == 0 && (k == 0 || k == 3)) || (ch == 1 && (k == 1 || k == 4));
            cairo_set_line_width(cr, wide ? 6 : ab_eng_rn[k] ? 2.5 : 2);
            double dash[2] = {7, 4};
            cairo_set_dash(cr, dash, ch ? 2 : 0, 0);
            cairo_new_path(cr);
            int first = 1;
            for (int i = 0; i < nd; i++) {
                double v = ch ? d[i].ea[k] : d[i].ex[k];
                if (!isfinite(v)) v = yhi + 40;
                ab_vertex(cr, &first, ab_px(d[i].amp, xlo, xhi, x0, x1), ab_py(v, ylo, yhi, y0, y1));
            }
            cairo_stroke(cr);
            cairo_set_dash(cr, NULL, 0, 0);
            for (int i = 0; i < nd; i++) {
                double v = ch ? d[i].ea[k] : d[i].ex[k];
                if (!isfinite(v)) continue;
                cairo_new_sub_path(cr);
                cairo_arc(cr, ab_px(d[i].amp, xlo, xhi, x0, x1), ab_py(v, ylo, yhi, y0, y1),
                          ch ? 3 : 4, 0, 6.2832);
                cairo_fill(cr);
            }
        }
    /* the transverse edges: a triangle on each level at the interpolated force */
    for (int i = 0; i < nd; i++) F[i] = d[i].amp;
    for (int k = 0; k < AB_NENG; k++) {
        for (int i = 0; i < nd; i++) e[i] = d[i].ex[k];
        for (int l = 0; l < 2; l++) {
            double f = ab_edge(F, e, nd, lev[l]);
            if (!(f > 0) || isinf(f)) continue;
            double px = ab_px(f, xlo, xhi, x0, x1), py = ab_py(lev[l], ylo, yhi, y0, y1);
            const double *c = ab_eng_col[k];
            cairo_set_source_rgb(cr, c[0], c[1], c[2]);
            cairo_move_to(cr, px, py);
            cairo_line_to(cr, px - 6, py - 11);
            cairo_line_to(cr, px + 6, py - 11);
            cairo_close_path(cr);
            cairo_fill(cr);
        }
    }
    cairo_restore(cr);
    /* legend, with the edges */
    cairo_set_font_size(cr, 13);
    double ly = y1 + 20;
    for (int k = 0; k < AB_NENG; k++) {
        const double *c = ab_eng_col[k];
        cairo_set_source_rgb(cr, c[0], c[1], c[2]);
        cairo_set_line_width(cr, 2.5);
        cairo_move_to(cr, x1 + 14, ly - 4);
        cairo_line_to(cr, x1 + 34, ly - 4);
        cairo_stroke(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, x1 + 40, ly);
        cairo_show_text(cr, ab_eng_name[k]);
        for (int i = 0; i < nd; i++) e[i] = d[i].ex[k];
        char a40[32], a20[32], lab[96];
        ab_edge_str(ab_edge(F, e, nd, -40), F[nd - 1], a40, sizeof a40);
        ab_edge_str(ab_edge(F, e, nd, -20), F[nd - 1], a20, sizeof a20);
        snprintf(lab, sizeof lab, "-40 dB: %s, -20 dB: %s", a40, a20);
        cairo_set_font_size(cr, 11);
        cairo_move_to(cr, x1 + 40, ly + 15);
        cairo_show_text(cr, lab);
        cairo_set_font_size(cr, 13);
        ly += 36;
    }
    static const char *const notes[] = {"solid: transverse x2 at 0.3", "dashed: axial support.f1",
                                        "  (orders 2, 3; order 1 has none)",
                                        "triangles: the -40 / -20 dB", "  edges (transverse)",
                                        "lines above +40 dB: clipped",
                                        "orders 1 = 2 on x2, 2 = 3 on",
                                        "  support.f1 (wide beneath),",
                                        "  in either series"};
    for (int i = 0; i < 9; i++) {
        cairo_move_to(cr, x1 + 14, ly + 10 + 18 * i);
        cairo_show_text(cr, notes[i]);
    }
    return ab_png(cr, sf, prefix, "dynamics", err);
}

/* The playing-dynamics table (issue 16, MATH §10): the preset with 8 modes, twist fixed, its
 * planar strike at 0.1 .. 30 N, listening to x2 at 0.3 (transverse) and support.f1 (axial),
 * lossless over T = 0.3 s or (lossy) with the preset's loss over 2 s; the reference 3×
 * oversampled through the synth's decimator (cached); per engine (truncated orders 1, 2, 3:
 * oversample 3, the scene's hold and strategy; renormalised order 1) the relative L2 error per
 * channel and the glide of partial 1: lossless, fitted over [0.05, 0.3] s against the truncated
 * order 1's partial 1 (the linear f1, same fit); lossy, its change between the windows [0, 0.2]
 * and [1.8, 2] s (centred at 0.1 and 1.9 s); the −40 and −20 dB edges of each engine's
 * transverse error. */
static int ab_dynamics(const char *preset, int quick, int lossy, FILE *csv,
                       const char *plot_prefix, const char *cache_dir)
{
    char err[REISSNER_ERRLEN];
    static const double forces_full[AB_NDYN] = {0.1, 0.3, 1, 3, 10, 30},
                        forces_quick[] = {0.3, 1, 3, 10};
    const double *forces = quick ? forces_quick : forces_full;
    const int nf = quick ? 4 : AB_NDYN;
    const double T = lossy ? 2.0 : 0.3;
    reissner_scene base;
    if (reissner_scene_preset(&base, preset, err) || ab_set(&base, "synth.modes", "8", err) ||
        ab_set(&base, "string.twist", "fixed", err) ||
        (!lossy && (ab_set(&base, "loss.sigma0", "0", err) ||
                    ab_set(&base, "loss.sigma1", "0", err))) ||
        ab_set(&base, "listen.quantity", "x2, support.f1", err) ||
        ab_set(&base, "listen.position", "0.3, 0", err) ||
        ab_setd(&base, "synth.duration", T, err) ||
        ab_set(&base, "synth.oversample", "3", err) || ab_set(&base, "synth.order", "3", err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    const int ns = (int)(T * base.sample_rate);
    if (ns > AB_MAXNS) {
        fprintf(stderr, "reissner-bench: --domain: %d samples exceed %d\n", ns, AB_MAXNS);
        return 1;
    }
    static double r0[AB_MAXNS], r1[AB_MAXNS], y0[AB_MAXNS], y1[AB_MAXNS];
    static ab_dyn d[AB_NDYN];
    printf("\nPlaying dynamics: %s, 8 modes, twist fixed, %s, its planar strike, the first "
           "%.1f s;\nrelative L2 error [dB] of x2 at 0.3 (transverse) / support.f1 (axial) "
           "against the exact reference (3x oversampled, cached);\nglide: %s [cents]\n\n",
           preset, lossy ? "the preset's loss" : "lossless", T,
           lossy ? "partial 1 fitted over [0, 0.2] s against [1.8, 2] s"
                 : "partial 1 fitted over [0.05, 0.3] s against the truncated order 1's");
    printf("%6s", "force");
    for (int k = 0; k < AB_NENG; k++) printf(" %15s", ab_eng_name[k]);
    printf(" %8s %8s %8s %8s %8s %7s %9s %8s %8s\n", "glide:ref", "renorm 1", "renorm 3",
           "trunc 3", "shift[c]", "clamps", "rho_rn", "rho31:t3", "rn3");
    if (csv)
        fprintf(csv, "\nlossy,seconds,force,engine,order,error_x2_db,error_f1_db,glide_cents,"
                     "reference_glide_cents,renorm_cents,renorm_clamps,renorm_rho,rho31\n");
    int nd = 0;
    for (int ia = 0; ia < nf; ia++) {
        ab_dyn *q = &d[nd];
        memset(q, 0, sizeof *q);
        q->amp = forces[ia];
        reissner_scene s = base;
        if (ab_setd(&s, "excite.amplitude", q->amp, err)) return 1;
        if (ab_reference(&s, 3, ns, cache_dir, r0, r1, &q->ref_secs, err)) {
            printf("%6g  (the reference does not converge: %s)\n", q->amp, err);
            continue;
        }
        if (q->ref_secs > 0)
            fprintf(stderr, "(reference at %g N over %.1f s computed in %.1f s and cached)\n",
                    q->amp, T, q->ref_secs);
        double f_lin = NAN;
        for (int k = 0; k < AB_NENG; k++) {
            reissner_scene v = s;
            ab_row row;
            memset(&row, 0, sizeof row);
            char o[16];
            snprintf(o, sizeof o, "%d", ab_eng_order[k]);
            if (ab_set(&v, "synth.order", o, err) ||
                ab_set(&v, "synth.series", ab_eng_rn[k] ? "renormalised" : "truncated", err) ||
                ab_run_out(&v, ns, r0, r1, &row, 1, y0, y1, err)) {
                fprintf(stderr, "reissner-bench: %s\n", err);
                return 1;
            }
            q->ex[k] = isfinite(row.err1) ? row.err1 : INFINITY;
            q->ea[k] = isfinite(row.err2) ? row.err2 : INFINITY;
            const size_t n0 = (size_t)(0.05 * s.sample_rate), nw = (size_t)(0.2 * s.sample_rate);
            if (k == 0) {
                /* the linear f1: mode 1's frequency, refined on the linear run itself */
                reissner_model *m;
                if (reissner_model_create(&v, &m, err)) return 1;
                const reissner_modal *mb = reissner_model_modal(m);
                double w = INFINITY;
                for (int j = 0; j < mb->n; j++)
                    if (mb->modes[j].omega > 0 && mb->modes[j].omega < w) w = mb->modes[j].omega;
                reissner_model_free(m);
                f_lin = bench_partial1(y0, n0, (size_t)ns - n0, s.sample_rate,
                                    w / (2 * 3.14159265358979323846));
            }
            for (int rf = k == 0; rf >= 0; rf--) { /* the reference's (with k = 0), the engine's */
                const double *yy = rf ? r0 : y0, fs = s.sample_rate;
                double g = lossy ? bench_partial1(yy, 0, nw, fs, f_lin) /
                                       bench_partial1(yy, (size_t)ns - nw, nw, fs, f_lin)
                                 : bench_partial1(yy, n0, (size_t)ns - n0, fs, f_lin) / f_lin;
                q->glide[rf ? AB_NENG : k] = 1200 * log2(g);
            }
            if (k == AB_RN1) q->cents = row.cents, q->clamps = row.clamps, q->rho_rn = row.rho_rn;
            q->rho[k] = row.rho;
        }
        printf("%6g", q->amp);
        for (int k = 0; k < AB_NENG; k++) {
            char b[32];
            if (ab_eng_order[k] == 1) snprintf(b, sizeof b, "%.1f / -", q->ex[k]);
            else snprintf(b, sizeof b, "%.1f / %.1f", q->ex[k], q->ea[k]);
            printf(" %15s", b);
        }
        printf(" %8.2f %8.2f %8.2f %8.2f %8.3g %7lu %9.3g %8.3g %8.3g\n", q->glide[AB_NENG],
               q->glide[AB_RN1], q->glide[5], q->glide[2], q->cents, q->clamps, q->rho_rn,
               q->rho[2], q->rho[5]);
        if (csv)
            for (int k = 0; k < AB_NENG; k++)
                fprintf(csv, "%d,%g,%g,%s,%d,%.4f,%.4f,%.4f,%.4f,%.6g,%lu,%.6g,%.6g\n", lossy, T,
                        q->amp, ab_eng_rn[k] ? "renormalised" : "truncated", ab_eng_order[k],
                        q->ex[k], ab_eng_order[k] == 1 ? 0.0 : q->ea[k], q->glide[k],
                        q->glide[AB_NENG], k == AB_RN1 ? q->cents : 0.0,
                        k == AB_RN1 ? q->clamps : 0ul, k == AB_RN1 ? q->rho_rn : 0.0, q->rho[k]);
        fflush(stdout);
        nd++;
    }
    if (nd == 0) return 0;
    double F[AB_NDYN], e[AB_NDYN];
    for (int i = 0; i < nd; i++) F[i] = d[i].amp;
    printf("\ndomain edges (transverse, interpolated in log force):\n");
    for (int k = 0; k < AB_NENG; k++) {
        for (int i = 0; i < nd; i++) e[i] = d[i].ex[k];
        char a40[32], a20[32];
        ab_edge_str(ab_edge(F, e, nd, -40), F[nd - 1], a40, sizeof a40);
        ab_edge_str(ab_edge(F, e, nd, -20), F[nd - 1], a20, sizeof a20);
        printf("  %-15s within -40 dB up to %-12s within -20 dB up to %s\n", ab_eng_name[k], a40,
               a20);
    }
    /* the indicator's calibration (MATH D25): its value where the renormalised order 1's error
     * crosses -40 and -20 dB and where it reaches the truncated order 3's -20 dB level (rho_rn
     * ∝ F², interpolated in log F), and the error against 20 log10 rho_rn per force */
    {
        double er[AB_NDYN], lr[AB_NDYN];
        for (int i = 0; i < nd; i++)
            er[i] = d[i].ex[AB_RN1], lr[i] = log(fmax(d[i].rho_rn, 1e-300));
        printf("renormalised order 1's indicator rho_rn (largest over the run) against its error:\n"
               "  error - 20 log10(rho_rn) [dB]:");
        for (int i = 0; i < nd; i++)
            printf(" %g N %+.1f;", d[i].amp,
                   d[i].ex[AB_RN1] - 20 * log10(fmax(d[i].rho_rn, 1e-300)));
        printf("\n");
        const double lev[2] = {-40, -20};
        for (int l = 0; l < 2; l++) {
            const double f = ab_edge(F, er, nd, lev[l]);
            if (!(f > 0) || isinf(f)) {
                printf("  at the %g dB edge: not crossed in range\n", lev[l]);
                continue;
            }
            int i = 1;
            while (i < nd - 1 && F[i] < f) i++;
            const double u = log(f / F[i - 1]) / log(F[i] / F[i - 1]);
            printf("  at the %g dB edge (%.3g N): rho_rn = %.3g\n", lev[l], f,
                   exp(lr[i - 1] + u * (lr[i] - lr[i - 1])));
        }
    }
    for (int k = AB_RN1; k < AB_NENG; k += 2) {
        printf("glide of partial 1, %s against the reference:", ab_eng_name[k]);
        for (int i = 0; i < nd; i++)
            if (d[i].amp >= 1)
                printf(" %g N %+.1f %%;", d[i].amp,
                       100 * (d[i].glide[k] - d[i].glide[AB_NENG]) / d[i].glide[AB_NENG]);
        printf("\n");
    }
    if (!lossy && plot_prefix && ab_dyn_plot(plot_prefix, preset, d, nd, err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    return 0;
}

/* reissner-bench --domain: the convergence domain of the default scene.  Strike amplitudes
 * doubling from 0.25 N, orders 1 and 3 (modes 8, oversample 3, fft, foh) against the cached
 * reference over the first T = 20 ms: the transverse (support.f2) error per order, the gain of
 * order 3 over order 1, and the online indicators at the end of the run (the largest
 * Kirchhoff–Carrier ratio δω/σ, the largest ρ31).  The amplitude where order 3 stops improving
 * on order 1 (gain < 0 dB) is the measured edge of the series' domain over this window; the
 * indicators' values there calibrate their thresholds. */
int abench_domain(const char *preset, int quick, FILE *csv, const char *plot_prefix,
                  const char *cache_dir);

int abench_domain(const char *preset, int quick, FILE *csv, const char *plot_prefix,
                  const char *cache_dir)
{
    char err[REISSNER_ERRLEN];
    const double T = 0.02;
    const int namp = quick ? 5 : 8;
    reissner_scene base;
    if (ab_base(preset, T, &base)) return 1;
    if (ab_set(&base, "synth.oversample", "3", err) || ab_set(&base, "synth.order", "3", err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    const int ns = (int)(T * base.sample_rate);
    static double r0[AB_MAXNS], r1[AB_MAXNS];
    printf("Convergence domain: %s, modes 8, oversample 3, first %.0f ms; error of the "
           "transverse support.f2 per order\n\n",
           preset, 1e3 * T);
    printf("%9s %12s %12s %12s %12s %12s %14s %10s\n", "amplitude", "order 1 [dB]",
           "order 3 [dB]", "gain [dB]", "KC dw/sigma", "rho31", "renorm 1 [dB]", "shift [c]");
    if (csv)
        fprintf(csv, "amplitude,error1_db,error3_db,gain_db,kc_ratio,rho31,renorm1_db,"
                     "renorm_cents\n");
    double edge = 0, edge_kc = 0, edge_rho = 0, last_kc = 0, last_rho = 0;
    for (int ia = 0; ia < namp; ia++) {
        double amp = 0.25 * pow(2.0, ia);
        reissner_scene s = base;
        if (ab_setd(&s, "excite.amplitude", amp, err)) return 1;
        double secs;
        if (ab_reference(&s, 3, ns, cache_dir, r0, r1, &secs, err)) {
            printf("%9g  (the reference does not converge: %s)\n", amp, err);
            break;
        }
        ab_row q1, q3, qr;
        memset(&q1, 0, sizeof q1);
        memset(&q3, 0, sizeof q3);
        memset(&qr, 0, sizeof qr);
        reissner_scene v = s, w = s;
        /* the renormalised series at order 1 (MATH §10): its bank runs at fs, its outputs
         * delayed by the same decimator latency as the truncated order 1's */
        if (ab_set(&v, "synth.order", "1", err) || ab_run(&v, ns, r0, r1, &q1, err) ||
            ab_run(&s, ns, r0, r1, &q3, err) || ab_set(&w, "synth.order", "1", err) ||
            ab_set(&w, "synth.series", "renormalised", err) || ab_run(&w, ns, r0, r1, &qr, err)) {
            fprintf(stderr, "reissner-bench: %s\n", err);
            return 1;
        }
        double gain = q1.err2 - q3.err2;
        printf("%9g %12.1f %12.1f %12.1f %12.3g %12.3g %14.1f %10.3g\n", amp, q1.err2, q3.err2,
               gain, q3.kc, q3.rho, qr.err2, qr.cents);
        if (csv)
            fprintf(csv, "%g,%.4f,%.4f,%.4f,%.6g,%.6g,%.4f,%.6g\n", amp, q1.err2, q3.err2, gain,
                    q3.kc, q3.rho, qr.err2, qr.cents);
        fflush(stdout);
        if (gain < 0 && edge == 0) {
            /* the edge lies between the last amplitude where order 3 won and this one; the
             * amplitudes above it still measure the renormalised series */
            edge = amp, edge_kc = q3.kc, edge_rho = q3.rho;
        }
        if (edge == 0) last_kc = q3.kc, last_rho = q3.rho;
    }
    if (edge > 0)
        printf("\norder 3 stops improving on order 1 between %g N and %g N; there the "
               "Kirchhoff-Carrier ratio is %.3g .. %.3g and rho31 %.3g .. %.3g\n",
               edge / 2, edge, last_kc, edge_kc, last_rho, edge_rho);
    else
        printf("\norder 3 improves on order 1 over the whole range (up to %g N)\n",
               0.25 * pow(2.0, namp - 1));
    if (ab_dynamics(preset, quick, 0, csv, plot_prefix, cache_dir)) return 1;
    return quick ? 0 : ab_dynamics(preset, quick, 1, csv, plot_prefix, cache_dir);
}

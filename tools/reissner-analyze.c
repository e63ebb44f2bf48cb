/* reissner-analyze — partials, stiff-string fit, model comparison, phantom partials and pictures
 * of a sound file (or of a scene).  See README.md, section reissner-analyze.
 *
 * The estimator is the library's (reissner/partials.h); the kernel map uses reissner/kernel.h;
 * the deformed shape runs the scene's synth and evaluates the modal fields through SE(3).
 * Pictures are drawn with cairo. */
#define _POSIX_C_SOURCE 200809L
#include <cairo.h>
#include <math.h>
#include <sndfile.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "reissner/partials.h"
#include "reissner/reissner.h"

#define PI 3.14159265358979323846

static void usage(FILE *f)
{
    fprintf(f,
            "usage: reissner-analyze [FILE.wav] [options]\n"
            "  FILE              sound file to analyse (any format libsndfile reads)\n"
            "  --channel N       channel to analyse, 1-based (default 1)\n"
            "  --format F        table (default), csv or json\n"
            "  --window N        FFT frame length in samples (default 8192)\n"
            "  --partials N      at most N partials (default 64)\n"
            "  --threshold DB    peaks within DB of the strongest (default 80)\n"
            "  --start S         analysis starts at S seconds (default 0; amplitudes and phases\n"
            "                    are given at t = 0 of the file)\n"
            "  --fmin HZ, --fmax HZ   band searched (default 20 .. fs/2)\n"
            "  --no-refine       interpolated peaks only (no least-squares fit)\n"
            "  --tracks          partial tracks over time (hop window/4)\n"
            "  --kmax K          stiff-string fit on partials k <= K (default 20)\n"
            "  --scene FILE | --preset NAME   compare with the scene's modal frequencies\n"
            "  --set K=V         override a scene key (after --scene/--preset)\n"
            "  --phantoms        combination components f_i + f_j, |f_i - f_j| of the primaries\n"
            "                    (the scene's order-1 modes with a scene, else the partials)\n"
            "  --tol CENTS       tolerance of --phantoms (default 3) and of the model match (50)\n"
            "  --spectrogram PNG, --spectrum PNG, --decay PNG   pictures of the file\n"
            "  --kernel PNG      |H2(f1, f2)| map of the scene (needs a scene)\n"
            "  --kernel-output Q output quantity of the map (default support.f1)\n"
            "  --kernel-position X   its position, fraction of the length (default 0.3)\n"
            "  --shape PNG --times T1,T2,..   deformed centroid line of the scene at those times\n"
            "  --shape-scale S   displacement magnification (default: a round factor, 1, 2 or 5\n"
            "                    x 10^n, bringing the peak to 6-15 %% of the length)\n"
            "  --plot-fmax HZ    upper frequency of the spectrum pictures (default min(fs/2, 5000))\n"
            "  --size WxH        picture size in pixels (default 800x500)\n"
            "  --quiet           no table (pictures and errors only)\n"
            "Exit status: 0 success, 2 on any error.\n");
}

static int fail(const char *msg)
{
    fprintf(stderr, "reissner-analyze: %s\n", msg);
    return 2;
}

/* ---------------------------------------------------------------------------------------- */
/* plotting helpers                                                                           */

typedef struct {
    cairo_t *cr;
    double x0, y0, x1, y1; /* plot rectangle in pixels: x0 left, y0 bottom, x1 right, y1 top */
    double xmin, xmax, ymin, ymax;
} axes;

static double AX(const axes *a, double x) { return a->x0 + (x - a->xmin) / (a->xmax - a->xmin) * (a->x1 - a->x0); }
static double AY(const axes *a, double y) { return a->y0 + (y - a->ymin) / (a->ymax - a->ymin) * (a->y1 - a->y0); }

static double nice_step(double range, int target)
{
    double raw = range / target, p = pow(10, floor(log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

static void fmt_tick(char *buf, size_t n, double v, double step)
{
    if (fabs(v) < 1e-12 * step) v = 0;
    int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (fabs(v) >= 1e5 || (fabs(v) > 0 && fabs(v) < 1e-3 && step < 1e-3)) snprintf(buf, n, "%.3g", v);
    else snprintf(buf, n, "%.*f", dec, v);
}

static void text_at(cairo_t *cr, double x, double y, const char *s, double ax, double ay)
{
    cairo_text_extents_t te;
    cairo_text_extents(cr, s, &te);
    cairo_move_to(cr, x - ax * te.width - te.x_bearing, y + ay * te.height);
    cairo_show_text(cr, s);
}

static void new_picture(int W, int H, cairo_surface_t **sf, cairo_t **cr)
{
    *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
    *cr = cairo_create(*sf);
    cairo_set_source_rgb(*cr, 1, 1, 1);
    cairo_paint(*cr);
    cairo_select_font_face(*cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

/* Frame, grid, ticks, labels and title. */
static void draw_axes(axes *a, const char *title, const char *xl, const char *yl, int grid)
{
    cairo_t *cr = a->cr;
    cairo_set_font_size(cr, 12);
    cairo_set_line_width(cr, 1);
    double sx = nice_step(a->xmax - a->xmin, 8), sy = nice_step(a->ymax - a->ymin, 6);
    char lab[32];
    for (double v = ceil(a->xmin / sx - 1e-9) * sx; v <= a->xmax + 1e-9 * sx; v += sx) {
        double px = AX(a, v);
        if (grid) {
            cairo_set_source_rgba(cr, 0, 0, 0, 0.12);
            cairo_move_to(cr, px, a->y0);
            cairo_line_to(cr, px, a->y1);
            cairo_stroke(cr);
        }
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, px, a->y0);
        cairo_line_to(cr, px, a->y0 + 5);
        cairo_stroke(cr);
        fmt_tick(lab, sizeof lab, v, sx);
        text_at(cr, px, a->y0 + 9, lab, 0.5, 1.0);
    }
    for (double v = ceil(a->ymin / sy - 1e-9) * sy; v <= a->ymax + 1e-9 * sy; v += sy) {
        double py = AY(a, v);
        if (grid) {
            cairo_set_source_rgba(cr, 0, 0, 0, 0.12);
            cairo_move_to(cr, a->x0, py);
            cairo_line_to(cr, a->x1, py);
            cairo_stroke(cr);
        }
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, a->x0 - 5, py);
        cairo_line_to(cr, a->x0, py);
        cairo_stroke(cr);
        fmt_tick(lab, sizeof lab, v, sy);
        text_at(cr, a->x0 - 8, py, lab, 1.0, 0.5);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, a->x0, a->y1, a->x1 - a->x0, a->y0 - a->y1);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 13);
    text_at(cr, 0.5 * (a->x0 + a->x1), a->y0 + 30, xl, 0.5, 1.0);
    cairo_save(cr);
    cairo_translate(cr, a->x0 - 52, 0.5 * (a->y0 + a->y1));
    cairo_rotate(cr, -PI / 2);
    text_at(cr, 0, 0, yl, 0.5, 0.5);
    cairo_restore(cr);
    cairo_set_font_size(cr, 15);
    text_at(cr, 0.5 * (a->x0 + a->x1), a->y1 - 12, title, 0.5, 0.0);
}

static void clip_axes(const axes *a)
{
    cairo_save(a->cr);
    cairo_rectangle(a->cr, a->x0, a->y1, a->x1 - a->x0, a->y0 - a->y1);
    cairo_clip(a->cr);
}

/* A perceptually ordered colour map (viridis, 9 control points), t in [0, 1]. */
static void colormap(double t, double *r, double *g, double *b)
{
    static const double c[9][3] = {{0.267, 0.005, 0.329}, {0.282, 0.140, 0.458}, {0.254, 0.265, 0.530},
                                   {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                                   {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318}, {0.993, 0.906, 0.144}};
    if (!(t > 0)) t = 0;
    if (t > 1) t = 1;
    double u = t * 8;
    int i = (int)u;
    if (i > 7) i = 7;
    double f = u - i;
    *r = c[i][0] + f * (c[i + 1][0] - c[i][0]);
    *g = c[i][1] + f * (c[i + 1][1] - c[i][1]);
    *b = c[i][2] + f * (c[i + 1][2] - c[i][2]);
}

/* Palette for curves. */
static void curve_color(cairo_t *cr, int i)
{
    static const double c[10][3] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17},
                                    {0.84, 0.15, 0.16}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                                    {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}, {0.74, 0.74, 0.13},
                                    {0.09, 0.75, 0.81}};
    cairo_set_source_rgb(cr, c[i % 10][0], c[i % 10][1], c[i % 10][2]);
}

/* A vertical colour bar at x, from dB lo to hi. */
static void colorbar(cairo_t *cr, double x, double ybot, double ytop, double lo, double hi,
                     const char *label)
{
    for (int py = (int)ytop; py < (int)ybot; py++) {
        double r, g, b;
        colormap((ybot - py) / (ybot - ytop), &r, &g, &b);
        cairo_set_source_rgb(cr, r, g, b);
        cairo_rectangle(cr, x, py, 14, 1);
        cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, x, ytop, 14, ybot - ytop);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 11);
    double st = nice_step(hi - lo, 5);
    char lab[32];
    for (double v = ceil(lo / st) * st; v <= hi + 1e-9; v += st) {
        double py = ybot - (v - lo) / (hi - lo) * (ybot - ytop);
        snprintf(lab, sizeof lab, "%.0f", v);
        text_at(cr, x + 18, py, lab, 0.0, 0.5);
    }
    cairo_save(cr);
    cairo_translate(cr, x + 56, 0.5 * (ybot + ytop));
    cairo_rotate(cr, -PI / 2);
    cairo_set_font_size(cr, 12);
    text_at(cr, 0, 0, label, 0.5, 0.5);
    cairo_restore(cr);
}

static int finish_picture(cairo_surface_t *sf, cairo_t *cr, const char *path)
{
    cairo_destroy(cr);
    cairo_status_t st = cairo_surface_write_to_png(sf, path);
    cairo_surface_destroy(sf);
    cairo_debug_reset_static_data(); /* cairo's font caches (for leak checkers) */
    if (st != CAIRO_STATUS_SUCCESS) {
        fprintf(stderr, "reissner-analyze: cannot write '%s': %s\n", path, cairo_status_to_string(st));
        return 2;
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------- */
/* model frequencies                                                                          */

typedef struct {
    double f, t60;
    int k;
    reissner_family fam;
} modef;

/* Damped frequencies √(ω² − σ²)/2π of the dynamic main-branch modes of the families the input
 * reaches at order 1, ascending. */
static int model_freqs(const reissner_model *m, modef *out, int max)
{
    const reissner_modal *mb = reissner_model_modal(m);
    int n = 0;
    for (int j = 0; j < mb->n && n < max; j++) {
        const reissner_mode *md = &mb->modes[j];
        if (!md->dynamic || md->branch != REISSNER_BRANCH_MAIN || md->omega <= md->sigma) continue;
        if (mb->set.first_order[md->family] != 1) continue;
        modef q = {sqrt(md->omega * md->omega - md->sigma * md->sigma) / (2 * PI),
                   reissner_t60_from_sigma(md->sigma), md->k, md->family};
        int i = n++;
        while (i > 0 && out[i - 1].f > q.f) out[i] = out[i - 1], i--;
        out[i] = q;
    }
    return n;
}

/* ---------------------------------------------------------------------------------------- */
/* pictures                                                                                   */

static int pic_spectrogram(const char *path, int W, int H, const double *x, size_t n, double fs,
                           double fmax, const char *name)
{
    char err[REISSNER_ERRLEN];
    reissner_partials_config c;
    reissner_partials_config_default(&c, fs);
    c.window = 2048;
    while (c.window > 64 && c.window > n) c.window /= 2;
    if (n < c.window) return fail("--spectrogram: the signal is too short");
    reissner_analyzer *an;
    if (reissner_analyzer_create(&c, &an, err)) return fail(err);
    size_t hop = c.window / 8, nfr = (n - c.window) / hop + 1, nb = c.window / 2 + 1;
    double *S = malloc(nfr * nb * sizeof(double)), mx = -300;
    if (!S) return fail("out of memory");
    for (size_t f = 0; f < nfr; f++) {
        reissner_partials_spectrum(an, x, n, f * hop, S + f * nb, err);
        for (size_t k = 0; k < nb; k++) {
            double v = 20 * log10(S[f * nb + k] + 1e-300);
            S[f * nb + k] = v;
            if (v > mx) mx = v;
        }
    }
    reissner_analyzer_free(an);
    cairo_surface_t *sf;
    cairo_t *cr;
    new_picture(W, H, &sf, &cr);
    axes a = {cr, 80, H - 60.0, W - 100.0, 40, 0, (double)n / fs, 0, fmax};
    double range = 90;
    int pw = (int)(a.x1 - a.x0), ph = (int)(a.y0 - a.y1);
    cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pw, ph);
    unsigned char *d = cairo_image_surface_get_data(img);
    int stride = cairo_image_surface_get_stride(img);
    cairo_surface_flush(img);
    for (int py = 0; py < ph; py++) {
        double f = fmax * (ph - 0.5 - py) / ph;
        size_t k = (size_t)lround(f / fs * (double)c.window);
        if (k >= nb) k = nb - 1;
        for (int px = 0; px < pw; px++) {
            double t = (double)n / fs * (px + 0.5) / pw;
            double fr = (t * fs - 0.5 * c.window) / hop;
            long fi = lround(fr);
            if (fi < 0) fi = 0;
            if ((size_t)fi >= nfr) fi = (long)nfr - 1;
            double v = (S[(size_t)fi * nb + k] - (mx - range)) / range, r, g, b;
            colormap(v, &r, &g, &b);
            uint32_t *pix = (uint32_t *)(d + (size_t)py * stride) + px;
            *pix = ((uint32_t)(r * 255) << 16) | ((uint32_t)(g * 255) << 8) | (uint32_t)(b * 255);
        }
    }
    cairo_surface_mark_dirty(img);
    cairo_set_source_surface(cr, img, a.x0, a.y1);
    cairo_paint(cr);
    cairo_surface_destroy(img);
    free(S);
    char title[400];
    snprintf(title, sizeof title, "Spectrogram of %s (Blackman-Harris %zu, hop %zu)", name, c.window, hop);
    draw_axes(&a, title, "time [s]", "frequency [Hz]", 0);
    char lab[64];
    snprintf(lab, sizeof lab, "level [dB re max]");
    colorbar(cr, a.x1 + 14, a.y0, a.y1, -range, 0, lab);
    return finish_picture(sf, cr, path);
}

/* The analysed channel's quantity and unit, from reissner-render's comment "reissner channels:
 * NAME [UNIT]; ..." (empty for other files): the pictures' titles and axes name them. */
static char ch_quantity[96], ch_unit[32] = "unit";

static int pic_spectrum(const char *path, int W, int H, const double *mag, size_t N, double fs,
                        double fhi, const reissner_partial *p, int np, const modef *mf, int nmf,
                        const char *name)
{
    cairo_surface_t *sf;
    cairo_t *cr;
    new_picture(W, H, &sf, &cr);
    double mx = -300;
    for (size_t k = 0; k <= N / 2; k++) mx = fmax(mx, 20 * log10(mag[k] + 1e-300));
    const int silent = !(mx > -299);
    if (silent) mx = 0;
    double top = ceil(mx / 10) * 10 + 5;
    axes a = {cr, 80, H - 60.0, W - 30.0, 40, 0, fhi, top - 110, top};
    char title[400];
    snprintf(title, sizeof title, "Spectrum of %s (Blackman-Harris %zu)%s", name, N,
             silent ? ": silent" : "");
    char ylab[64];
    snprintf(ylab, sizeof ylab, "amplitude [dB re 1 %s]", ch_unit);
    draw_axes(&a, title, "frequency [Hz]", ylab, 1);
    if (silent) { /* say so on the picture, not an empty frame */
        cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
        cairo_set_font_size(cr, 16);
        cairo_move_to(cr, 0.5 * (a.x0 + a.x1) - 170, 0.5 * (a.y0 + a.y1));
        cairo_show_text(cr, "this channel is silent: every sample is 0");
        fprintf(stderr, "reissner-analyze: note: %s is silent (every sample 0): the spectrum "
                        "is empty\n", name);
    }
    clip_axes(&a);
    /* theoretical modes */
    double dash[2] = {4, 3};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgba(cr, 0.84, 0.15, 0.16, 0.7);
    for (int i = 0; i < nmf; i++) {
        if (mf[i].f > fhi) continue;
        cairo_move_to(cr, AX(&a, mf[i].f), a.y0);
        cairo_line_to(cr, AX(&a, mf[i].f), a.y1);
        cairo_stroke(cr);
    }
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_source_rgb(cr, 0.12, 0.3, 0.6);
    cairo_set_line_width(cr, 1.2);
    for (size_t k = 0; k <= N / 2; k++) {
        double f = k * fs / N;
        if (f > fhi) break;
        double v = 20 * log10(mag[k] + 1e-300);
        if (v < a.ymin - 10) v = a.ymin - 10;
        if (k == 0) cairo_move_to(cr, AX(&a, f), AY(&a, v));
        else cairo_line_to(cr, AX(&a, f), AY(&a, v));
    }
    cairo_stroke(cr);
    /* estimated partials: level at the frame's start */
    cairo_set_source_rgb(cr, 0.9, 0.5, 0.0);
    for (int i = 0; i < np; i++) {
        if (p[i].freq > fhi) continue;
        double v = p[i].level_db;
        cairo_arc(cr, AX(&a, p[i].freq), AY(&a, v), 3, 0, 2 * PI);
        cairo_fill(cr);
    }
    cairo_restore(cr);
    /* legend */
    double lx = a.x1 - 250, ly = a.y1 + 12;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, lx - 6, ly - 4, 250, nmf ? 62 : 44);
    cairo_fill(cr);
    cairo_set_font_size(cr, 12);
    cairo_set_source_rgb(cr, 0.12, 0.3, 0.6);
    cairo_move_to(cr, lx, ly + 8);
    cairo_line_to(cr, lx + 24, ly + 8);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text_at(cr, lx + 30, ly + 8, "windowed magnitude (frame)", 0, 0.5);
    cairo_set_source_rgb(cr, 0.9, 0.5, 0.0);
    cairo_arc(cr, lx + 12, ly + 26, 3, 0, 2 * PI);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text_at(cr, lx + 30, ly + 26, "fitted partials (level at frame centre)", 0, 0.5);
    if (nmf) {
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_source_rgba(cr, 0.84, 0.15, 0.16, 0.7);
        cairo_move_to(cr, lx, ly + 44);
        cairo_line_to(cr, lx + 24, ly + 44);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text_at(cr, lx + 30, ly + 44, "scene's modes (damped frequency)", 0, 0.5);
    }
    return finish_picture(sf, cr, path);
}

static int pic_decay(const char *path, int W, int H, const reissner_track *tr, int nt, double dur,
                     const char *name)
{
    cairo_surface_t *sf;
    cairo_t *cr;
    new_picture(W, H, &sf, &cr);
    /* the 8 loudest tracks (by amplitude at t = 0), drawn in frequency order */
    int sel[8], ns = 0;
    for (int i = 0; i < nt; i++) {
        int pos = ns;
        while (pos > 0 && tr[sel[pos - 1]].amp < tr[i].amp) pos--;
        if (pos >= 8) continue;
        for (int q = (ns < 8 ? ns : 7); q > pos; q--) sel[q] = sel[q - 1];
        sel[pos] = i;
        if (ns < 8) ns++;
    }
    for (int i = 1; i < ns; i++)
        for (int q = i; q > 0 && tr[sel[q - 1]].freq > tr[sel[q]].freq; q--) {
            int t = sel[q]; sel[q] = sel[q - 1]; sel[q - 1] = t;
        }
    double mx = -300;
    for (int s = 0; s < ns; s++)
        for (int m = 0; m < tr[sel[s]].n_frames; m++) mx = fmax(mx, tr[sel[s]].a_db[m]);
    if (mx < -299) mx = 0;
    double top = ceil(mx / 10) * 10 + 5;
    axes a = {cr, 80, H - 60.0, W - 210.0, 40, 0, dur, top - 90, top};
    char title[400];
    snprintf(title, sizeof title, "Partial decay of %s (tracked peaks, fitted lines)", name);
    char ylab[64];
    snprintf(ylab, sizeof ylab, "peak amplitude [dB re 1 %s]", ch_unit);
    draw_axes(&a, title, "time [s]", ylab, 1);
    clip_axes(&a);
    for (int s = 0; s < ns; s++) {
        const reissner_track *t = &tr[sel[s]];
        curve_color(cr, s);
        cairo_set_line_width(cr, 1.6);
        for (int m = 0; m < t->n_frames; m++) {
            if (m == 0) cairo_move_to(cr, AX(&a, t->t[m]), AY(&a, t->a_db[m]));
            else cairo_line_to(cr, AX(&a, t->t[m]), AY(&a, t->a_db[m]));
        }
        cairo_stroke(cr);
        int every = t->n_frames / 12 + 1; /* markers: the measured frames (thinned) */
        for (int m = 0; m < t->n_frames; m += every) {
            cairo_arc(cr, AX(&a, t->t[m]), AY(&a, t->a_db[m]), 2.5, 0, 2 * PI);
            cairo_fill(cr);
        }
        double dash[2] = {5, 4};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_line_width(cr, 1);
        double l0 = 20 * log10(t->amp), slope = -t->sigma * 20 / log(10.0);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, AX(&a, t->t[0]), AY(&a, l0 + slope * t->t[0]));
        cairo_line_to(cr, AX(&a, t->t[t->n_frames - 1]), AY(&a, l0 + slope * t->t[t->n_frames - 1]));
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
    }
    cairo_restore(cr);
    cairo_set_font_size(cr, 12);
    for (int s = 0; s < ns; s++) {
        const reissner_track *t = &tr[sel[s]];
        double ly = a.y1 + 10 + 20 * s;
        curve_color(cr, s);
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, a.x1 + 10, ly);
        cairo_line_to(cr, a.x1 + 32, ly);
        cairo_stroke(cr);
        char lab[64];
        if (isfinite(t->t60)) snprintf(lab, sizeof lab, "%.1f Hz, T60 %.2f s", t->freq, t->t60);
        else snprintf(lab, sizeof lab, "%.1f Hz, no decay", t->freq);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text_at(cr, a.x1 + 38, ly, lab, 0, 0.5);
    }
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    text_at(cr, a.x1 + 10, a.y1 + 20 + 20 * ns, "dots: frames, dashed: fit", 0, 0.5);
    return finish_picture(sf, cr, path);
}

static int pic_kernel(const char *path, int W, int H, const reissner_scene *scene0,
                      const char *quantity, double position, double fmaxk)
{
    char err[REISSNER_ERRLEN], buf[64];
    reissner_scene s = *scene0;
    if (s.order < 2 && reissner_scene_set(&s, "synth.order", "2", err)) return fail(err);
    snprintf(buf, sizeof buf, "%.17g", position);
    if (reissner_scene_set(&s, "listen.quantity", quantity, err) ||
        reissner_scene_set(&s, "listen.position", buf, err) ||
        reissner_scene_set(&s, "synth.engine", "volterra", err))
        return fail(err);
    reissner_model *m;
    if (reissner_model_create(&s, &m, err)) return fail(err);
    reissner_kernel *k;
    if (reissner_kernel_create(m, 0, &k, err)) {
        reissner_model_free(m);
        return fail(err);
    }
    if (!(fmaxk > 0)) { /* default: past the 6th order-1 mode */
        modef mf[8];
        int n = model_freqs(m, mf, 8);
        fmaxk = n >= 6 ? 1.05 * mf[5].f : n > 0 ? 1.5 * mf[n - 1].f : 1000;
    }
    const int vanishes = reissner_kernel_vanishes(k);
    enum { G = 61 };
    static double Hdb[2 * G - 1][G];
    double mx = -400;
    for (int i = 0; i < G; i++) { /* f1 ≥ 0 on x; f2 ∈ [−F, F] on y */
        double f1 = fmaxk * i / (G - 1);
        for (int q = 0; q < 2 * G - 1; q++) {
            double f2 = fmaxk * (q - (G - 1)) / (G - 1), re, im;
            if (q - (G - 1) >= 0 && q - (G - 1) < i) { /* H2(f1, f2) = H2(f2, f1) */
                Hdb[q][i] = Hdb[i + G - 1][q - (G - 1)];
                continue;
            }
            if (reissner_kernel_h2(k, f1, f2, &re, &im, err)) {
                reissner_kernel_free(k);
                reissner_model_free(m);
                return fail(err);
            }
            double v = 20 * log10(hypot(re, im) + 1e-300);
            Hdb[q][i] = v;
            if (v > mx) mx = v;
        }
    }
    reissner_kernel_free(k);
    cairo_surface_t *sf;
    cairo_t *cr;
    new_picture(W, H, &sf, &cr);
    axes a = {cr, 80, H - 60.0, W - 100.0, 40, 0, fmaxk, -fmaxk, fmaxk};
    double range = 80;
    int pw = (int)(a.x1 - a.x0), ph = (int)(a.y0 - a.y1);
    cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pw, ph);
    unsigned char *d = cairo_image_surface_get_data(img);
    int stride = cairo_image_surface_get_stride(img);
    cairo_surface_flush(img);
    for (int py = 0; py < ph; py++) {
        double fy = (ph - 0.5 - py) / ph * (2 * G - 2);
        int q = (int)fy;
        if (q > 2 * G - 3) q = 2 * G - 3;
        double wy = fy - q;
        for (int px = 0; px < pw; px++) {
            double fx = (px + 0.5) / pw * (G - 1);
            int i = (int)fx;
            if (i > G - 2) i = G - 2;
            double wx = fx - i;
            double v = (1 - wy) * ((1 - wx) * Hdb[q][i] + wx * Hdb[q][i + 1]) +
                       wy * ((1 - wx) * Hdb[q + 1][i] + wx * Hdb[q + 1][i + 1]);
            double r, g, b;
            colormap((v - (mx - range)) / range, &r, &g, &b);
            uint32_t *pix = (uint32_t *)(d + (size_t)py * stride) + px;
            *pix = ((uint32_t)(r * 255) << 16) | ((uint32_t)(g * 255) << 8) | (uint32_t)(b * 255);
        }
    }
    cairo_surface_mark_dirty(img);
    cairo_set_source_surface(cr, img, a.x0, a.y1);
    cairo_paint(cr);
    cairo_surface_destroy(img);
    int zero = vanishes; /* H2 = 0 everywhere (parity) */
    if (zero) {
        cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
        cairo_rectangle(cr, a.x0, a.y1, a.x1 - a.x0, a.y0 - a.y1);
        cairo_fill(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_set_font_size(cr, 16);
        char msg[160];
        snprintf(msg, sizeof msg, "H2 = 0 at %s: the order-2 part of this output vanishes by parity", quantity);
        text_at(cr, 0.5 * (a.x0 + a.x1), 0.5 * (a.y0 + a.y1), msg, 0.5, 0.5);
    }
    /* the order-1 modes as thin lines: ridges where f1 or |f2| is a mode */
    modef mf[64];
    int nm = model_freqs(m, mf, 64);
    clip_axes(&a);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.35);
    cairo_set_line_width(cr, 0.8);
    for (int i = 0; i < nm; i++) {
        if (mf[i].f > fmaxk) break;
        cairo_move_to(cr, AX(&a, mf[i].f), a.y0);
        cairo_line_to(cr, AX(&a, mf[i].f), a.y1);
        cairo_move_to(cr, a.x0, AY(&a, mf[i].f));
        cairo_line_to(cr, a.x1, AY(&a, mf[i].f));
        cairo_move_to(cr, a.x0, AY(&a, -mf[i].f));
        cairo_line_to(cr, a.x1, AY(&a, -mf[i].f));
        cairo_stroke(cr);
    }
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, a.x0, AY(&a, 0));
    cairo_line_to(cr, a.x1, AY(&a, 0));
    cairo_stroke(cr);
    cairo_restore(cr);
    reissner_model_free(m);
    char title[400], lab[96];
    snprintf(title, sizeof title, "|H2(f1, f2)| at %s (%s, order-2 kernel)", quantity, s.preset);
    draw_axes(&a, title, "f1 [Hz]", "f2 [Hz]  (f2 < 0: difference tone f1 - |f2|)", 0);
    snprintf(lab, sizeof lab, "dB re max (%.3g units/N^2)", pow(10, mx / 20));
    if (!zero) colorbar(cr, a.x1 + 14, a.y0, a.y1, -range, 0, lab);
    cairo_set_font_size(cr, 11);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text_at(cr, 8, H - 8.0, "thin lines: the order-1 modes (ridges where f1 or |f2| is a mode)", 0, 0);
    return finish_picture(sf, cr, path);
}

/* Deformed centroid line at the given times: world position of H0(X) exp(û(X)),
 * H0(X) = (I, λX e1), u(X) = Σ_n Σ_j η_nj φ_j(X) (every Volterra order of the synth summed). */
static int pic_shape(const char *path, int W, int H, const reissner_scene *scene,
                     const double *times, int nt, double scale_user)
{
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    if (reissner_model_create(scene, &m, err)) return fail(err);
    if (reissner_synth_create(m, &sy, err)) {
        reissner_model_free(m);
        return fail(err);
    }
    const reissner_modal *mb = reissner_model_modal(m);
    const reissner_scene *s = reissner_model_scene(m);
    const double fs = reissner_model_sample_rate(m), L = mb->beam.L, lam = mb->beam.lambda;
    enum { NX = 201 };
    const int n = mb->n, nout = reissner_model_n_outputs(m), N = s->order;
    double *pos = malloc((size_t)nt * NX * 3 * sizeof(double)), *eta = malloc((size_t)n * sizeof(double)),
           *et = malloc((size_t)n * sizeof(double));
    double *obuf = malloc((size_t)nout * 256 * sizeof(double)), *ob[REISSNER_MAX_OUTPUTS], in[256];
    if (!pos || !eta || !et || !obuf) return fail("out of memory");
    for (int o = 0; o < nout; o++) ob[o] = obuf + (size_t)o * 256;
    size_t done = 0;
    for (int it = 0; it < nt; it++) {
        size_t target = (size_t)llround(times[it] * fs) + 1; /* state after sample round(t fs) */
        while (done < target) {
            size_t b = target - done < 256 ? target - done : 256;
            reissner_scene_excitation(s, fs, done, b, in);
            reissner_synth_process(sy, in, ob, b);
            done += b;
        }
        memset(eta, 0, (size_t)n * sizeof(double));
        for (int ord = 1; ord <= N; ord++) {
            reissner_synth_get_state(sy, ord, et, NULL);
            for (int j = 0; j < n; j++) eta[j] += et[j];
        }
        for (int q = 0; q < NX; q++) {
            double X = L * q / (NX - 1), u[6] = {0}, G[16];
            for (int j = 0; j < n; j++) {
                if (eta[j] == 0) continue;
                double phi[6];
                reissner_mode_eval(mb, j, X, phi, NULL, NULL);
                for (int c = 0; c < 6; c++) u[c] += eta[j] * phi[c];
            }
            reissner_se3_exp(u, G);
            double *p = pos + ((size_t)it * NX + q) * 3;
            p[0] = lam * X + G[3];
            p[1] = G[7];
            p[2] = G[11];
        }
    }
    reissner_synth_free(sy);
    reissner_model_free(m);
    free(eta), free(et), free(obuf);
    /* displacement magnification */
    double dmax = 0, ell = lam * L;
    for (int it = 0; it < nt; it++)
        for (int q = 0; q < NX; q++) {
            const double *p = pos + ((size_t)it * NX + q) * 3;
            dmax = fmax(dmax, hypot(p[1], p[2]));
        }
    double S = scale_user > 0 ? scale_user : dmax > 0 ? 0.15 * ell / dmax : 1.0;
    if (scale_user <= 0 && S > 1) { /* a round factor 1, 2 or 5 × 10^n at most S: 6-15 % */
        const double e = pow(10, floor(log10(S))), m = S / e;
        S = e * (m >= 5 ? 5 : m >= 2 ? 2 : 1);
    }
    cairo_surface_t *sf;
    cairo_t *cr;
    new_picture(W, H, &sf, &cr);
    double lim = fmax(dmax * S * 1.25, 1e-3 * ell);
    double ph = (H - 60.0 - 50.0 - 55.0) / 2;
    char vl[2][64];
    snprintf(vl[0], sizeof vl[0], "x2 (x %.3g) [mm]", S);
    snprintf(vl[1], sizeof vl[1], "x3 (x %.3g) [mm]", S);
    char title[2][200];
    snprintf(title[0], sizeof title[0], "Deformed centroid line, view x1-x2 (displacement x %.3g)", S);
    snprintf(title[1], sizeof title[1], "view x1-x3 (same scale)");
    for (int v = 0; v < 2; v++) {
        double ytop = 40 + v * (ph + 55);
        axes a = {cr, 80, ytop + ph, W - 170.0, ytop, 0, ell, -lim * 1e3, lim * 1e3};
        draw_axes(&a, title[v], v ? "x1 [m]  (world, along the string)" : "", vl[v], 1);
        clip_axes(&a);
        cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
        double dash[2] = {3, 3};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_move_to(cr, AX(&a, 0), AY(&a, 0));
        cairo_line_to(cr, AX(&a, ell), AY(&a, 0));
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        for (int it = 0; it < nt; it++) {
            curve_color(cr, it);
            cairo_set_line_width(cr, 1.8);
            for (int q = 0; q < NX; q++) {
                const double *p = pos + ((size_t)it * NX + q) * 3;
                double x1 = lam * L * q / (NX - 1) + S * (p[0] - lam * L * q / (NX - 1));
                double yv = S * p[1 + v] * 1e3;
                if (q == 0) cairo_move_to(cr, AX(&a, x1), AY(&a, yv));
                else cairo_line_to(cr, AX(&a, x1), AY(&a, yv));
            }
            cairo_stroke(cr);
        }
        cairo_restore(cr);
    }
    cairo_set_font_size(cr, 12);
    for (int it = 0; it < nt; it++) {
        double ly = 50 + 20 * it;
        curve_color(cr, it);
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, W - 160.0, ly);
        cairo_line_to(cr, W - 138.0, ly);
        cairo_stroke(cr);
        char lab[48];
        snprintf(lab, sizeof lab, "t = %.4g ms", times[it] * 1e3);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text_at(cr, W - 132.0, ly, lab, 0, 0.5);
    }
    char lab[160];
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_font_size(cr, 11);
    snprintf(lab, sizeof lab, "true peak: %.3g mm", dmax * 1e3);
    text_at(cr, W - 160.0, 60 + 20 * nt, lab, 0, 0.5);
    snprintf(lab, sizeof lab, "drawn: x %.3g", S);
    text_at(cr, W - 160.0, 76 + 20 * nt, lab, 0, 0.5);
    text_at(cr, W - 160.0, 92 + 20 * nt, "x = H0 exp(u) centroid", 0, 0.5);
    free(pos);
    return finish_picture(sf, cr, path);
}

/* ---------------------------------------------------------------------------------------- */

static int parse_size(const char *s, int *W, int *H)
{
    char x;
    return sscanf(s, "%d%c%d", W, &x, H) == 3 && (x == 'x' || x == 'X') && *W >= 200 && *W <= 4000 &&
           *H >= 150 && *H <= 4000;
}

static int parse_num(const char *opt, const char *v, double lo, double hi, double *out)
{
    char *end;
    double d = strtod(v, &end);
    if (end == v || *end || !(d >= lo && d <= hi)) {
        fprintf(stderr, "reissner-analyze: %s '%s' out of range (accepted: %g .. %g)\n", opt, v, lo, hi);
        return 0;
    }
    *out = d;
    return 1;
}

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\') fprintf(f, "\\%c", ch);
        else if (ch < 0x20) fprintf(f, "\\u%04x", ch);
        else fputc(ch, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.10g", v);
    else fprintf(f, "null");
}

int main(int argc, char **argv)
{
    char err[REISSNER_ERRLEN];
    const char *file = NULL, *format = "table", *scenefile = NULL, *preset = NULL;
    const char *p_spec = NULL, *p_spectrum = NULL, *p_decay = NULL, *p_kernel = NULL, *p_shape = NULL;
    const char *times_s = NULL, *kout = "support.f1";
    double window = 8192, npart = 64, thr = 80, start_s = 0, fmin_hz = 20, fmax_hz = 0, kmax = 20;
    double tol = -1, kpos = 0.3, shape_scale = 0, plot_fmax = 0, channel = 1;
    int refine = 1, tracks = 0, phantoms = 0, quiet = 0, W = 800, H = 500, have_scene = 0;
    reissner_scene scene;
    reissner_scene_default(&scene);
    /* pass 1: options and where the scene starts */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        static const char *valued[] = {"--channel", "--format", "--window", "--partials", "--threshold",
                                       "--start", "--fmin", "--fmax", "--kmax", "--scene", "--preset",
                                       "--set", "--tol", "--spectrogram", "--spectrum", "--decay",
                                       "--kernel", "--kernel-output", "--kernel-position", "--shape",
                                       "--times", "--shape-scale", "--plot-fmax", "--size", NULL};
        int isv = 0;
        for (int q = 0; valued[q]; q++) isv |= !strcmp(a, valued[q]);
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        }
        if (isv) {
            if (i + 1 >= argc) {
                snprintf(err, sizeof err, "option %s needs a value", a);
                return fail(err);
            }
            const char *v = argv[++i];
            int ok = 1;
            if (!strcmp(a, "--channel")) ok = parse_num(a, v, 1, 1024, &channel);
            else if (!strcmp(a, "--format")) format = v;
            else if (!strcmp(a, "--window")) ok = parse_num(a, v, 64, 4194304, &window);
            else if (!strcmp(a, "--partials")) ok = parse_num(a, v, 1, 4096, &npart);
            else if (!strcmp(a, "--threshold")) ok = parse_num(a, v, 1, 200, &thr);
            else if (!strcmp(a, "--start")) ok = parse_num(a, v, 0, 1e6, &start_s);
            else if (!strcmp(a, "--fmin")) ok = parse_num(a, v, 0, 1e7, &fmin_hz);
            else if (!strcmp(a, "--fmax")) ok = parse_num(a, v, 0, 1e7, &fmax_hz);
            else if (!strcmp(a, "--kmax")) ok = parse_num(a, v, 2, 1000, &kmax);
            else if (!strcmp(a, "--scene")) scenefile = v;
            else if (!strcmp(a, "--preset")) preset = v;
            else if (!strcmp(a, "--tol")) ok = parse_num(a, v, 1e-6, 1200, &tol);
            else if (!strcmp(a, "--spectrogram")) p_spec = v;
            else if (!strcmp(a, "--spectrum")) p_spectrum = v;
            else if (!strcmp(a, "--decay")) p_decay = v;
            else if (!strcmp(a, "--kernel")) p_kernel = v;
            else if (!strcmp(a, "--kernel-output")) kout = v;
            else if (!strcmp(a, "--kernel-position")) ok = parse_num(a, v, 0, 1, &kpos);
            else if (!strcmp(a, "--shape")) p_shape = v;
            else if (!strcmp(a, "--times")) times_s = v;
            else if (!strcmp(a, "--shape-scale")) ok = parse_num(a, v, 1e-6, 1e12, &shape_scale);
            else if (!strcmp(a, "--plot-fmax")) ok = parse_num(a, v, 1, 1e7, &plot_fmax);
            else if (!strcmp(a, "--size")) {
                if (!parse_size(v, &W, &H)) {
                    snprintf(err, sizeof err, "--size '%s' (accepted: WxH, 200..4000 x 150..4000)", v);
                    return fail(err);
                }
            }
            if (!ok) return 2;
        } else if (!strcmp(a, "--no-refine")) refine = 0;
        else if (!strcmp(a, "--tracks")) tracks = 1;
        else if (!strcmp(a, "--phantoms")) phantoms = 1;
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (a[0] == '-' && a[1]) {
            snprintf(err, sizeof err, "unknown option '%s' (see --help)", a);
            return fail(err);
        } else if (file) {
            snprintf(err, sizeof err, "more than one input file: '%s' and '%s'", file, a);
            return fail(err);
        } else file = a;
    }
    int fmt = !strcmp(format, "table") ? 0 : !strcmp(format, "csv") ? 1 : !strcmp(format, "json") ? 2 : -1;
    if (fmt < 0) {
        snprintf(err, sizeof err, "--format '%s' is not one of table, csv, json", format);
        return fail(err);
    }
    if (scenefile && preset) return fail("give either --scene FILE or --preset NAME, not both");
    if (preset && reissner_scene_preset(&scene, preset, err)) return fail(err);
    if (scenefile && reissner_scene_load_file(&scene, scenefile, err)) return fail(err);
    have_scene = scenefile || preset;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--set")) continue;
        const char *kv = argv[++i], *eq = strchr(kv, '=');
        if (!eq || eq == kv) {
            snprintf(err, sizeof err, "--set '%s': expected section.key=value", kv);
            return fail(err);
        }
        char key[128];
        size_t kl = (size_t)(eq - kv);
        if (kl >= sizeof key) return fail("--set: key too long");
        memcpy(key, kv, kl);
        key[kl] = 0;
        if (reissner_scene_set(&scene, key, eq + 1, err)) {
            char msg[REISSNER_ERRLEN + 16];
            snprintf(msg, sizeof msg, "--set: %s", err);
            return fail(msg);
        }
        have_scene = 1;
    }
    if (have_scene && reissner_scene_validate(&scene, err)) return fail(err);
    if ((p_kernel || p_shape) && !have_scene)
        return fail("--kernel and --shape need a scene: give --scene FILE or --preset NAME");
    if (p_shape && !times_s) return fail("--shape needs --times T1,T2,... (seconds)");
    double times[16];
    int ntimes = 0;
    if (times_s) {
        const char *p = times_s;
        while (*p) {
            char *end;
            double t = strtod(p, &end);
            if (end == p || !(t >= 0 && t <= 3600) || ntimes == 16) {
                snprintf(err, sizeof err, "--times '%s': expected up to 16 times in [0, 3600] s, comma-separated", times_s);
                return fail(err);
            }
            times[ntimes++] = t;
            p = *end == ',' ? end + 1 : end;
            if (*end && *end != ',') {
                snprintf(err, sizeof err, "--times '%s': unexpected '%c'", times_s, *end);
                return fail(err);
            }
        }
    }
    int status = 0;
    if (p_kernel && (status = pic_kernel(p_kernel, W, H, &scene, kout, kpos, 0))) return status;
    if (p_kernel) printf("wrote %s: the order-2 kernel map (%dx%d)\n", p_kernel, W, H);
    if (p_shape && (status = pic_shape(p_shape, W, H, &scene, times, ntimes, shape_scale))) return status;
    if (p_shape) printf("wrote %s: the beam's shape at %d times (%dx%d)\n", p_shape, ntimes, W, H);
    if (!file) {
        if (p_kernel || p_shape) return 0;
        return fail("no input file (see --help)");
    }

    /* --- the sound file --- */
    SF_INFO info;
    memset(&info, 0, sizeof info);
    SNDFILE *sfh = sf_open(file, SFM_READ, &info);
    if (!sfh) {
        snprintf(err, sizeof err, "'%s': %s", file, sf_strerror(NULL));
        return fail(err);
    }
    if ((int)channel > info.channels) {
        snprintf(err, sizeof err, "--channel %d: '%s' has %d channel%s", (int)channel, file, info.channels,
                 info.channels == 1 ? "" : "s");
        sf_close(sfh);
        return fail(err);
    }
    {
        const char *com = sf_get_string(sfh, SF_STR_COMMENT);
        const char *tag = "reissner channels:";
        if (com && !strncmp(com, tag, strlen(tag))) {
            const char *p = com + strlen(tag);
            for (int c = 1; c < (int)channel && p; c++) p = strchr(p, ';') ? strchr(p, ';') + 1 : NULL;
            if (p) {
                while (*p == ' ') p++;
                const char *b = strchr(p, '['), *e = b ? strchr(b, ']') : NULL, *sc = strchr(p, ';');
                if (b && e && (!sc || e < sc)) {
                    /* NAME[k] may carry an order index before the unit's bracket */
                    const char *ub = b;
                    const char *b2 = strchr(b + 1, '[');
                    if (b2 && (!sc || b2 < sc) && b[1] >= '0' && b[1] <= '9') ub = b2, e = strchr(b2, ']');
                    if (e) {
                        snprintf(ch_quantity, sizeof ch_quantity, "%.*s", (int)(ub - p), p);
                        size_t ql = strlen(ch_quantity);
                        while (ql && ch_quantity[ql - 1] == ' ') ch_quantity[--ql] = 0;
                        snprintf(ch_unit, sizeof ch_unit, "%.*s", (int)(e - ub - 1), ub + 1);
                    }
                }
            }
        }
    }
    size_t n = (size_t)info.frames;
    double *buf = malloc(n * (size_t)info.channels * sizeof(double) + 1), *x = malloc(n * sizeof(double) + 1);
    if (!buf || !x) return fail("out of memory reading the file");
    n = (size_t)sf_readf_double(sfh, buf, info.frames);
    sf_close(sfh);
    for (size_t t = 0; t < n; t++) x[t] = buf[t * (size_t)info.channels + (size_t)channel - 1];
    free(buf);
    const double fs = info.samplerate;
    if (have_scene && fabs(scene.sample_rate - fs) > 0)
        fprintf(stderr, "reissner-analyze: warning: the file's rate %g Hz differs from the scene's %g Hz\n", fs,
                scene.sample_rate);
    reissner_partials_config c;
    reissner_partials_config_default(&c, fs);
    c.window = (size_t)window;
    c.max_partials = (int)npart;
    c.threshold_db = thr;
    c.fmin = fmin_hz;
    c.fmax = fmax_hz > fs / 2 ? fs / 2 : fmax_hz;
    c.refine = refine;
    reissner_analyzer *an;
    if (reissner_analyzer_create(&c, &an, err)) return fail(err);
    size_t start = (size_t)llround(start_s * fs);
    if (start + c.window > n) {
        snprintf(err, sizeof err,
                 "'%s': %zu frames from --start %g s: fewer than the window (%zu); give a smaller --window",
                 file, n, start_s, c.window);
        return fail(err);
    }
    reissner_partial *p = malloc((size_t)c.max_partials * sizeof *p);
    int np = 0;
    if (!p) return fail("out of memory");
    if (reissner_partials_estimate(an, x, n, start, p, c.max_partials, &np, err)) return fail(err);

    /* stiff-string fit on the partials up to kmax */
    double f0 = NAN, B = NAN, rms = NAN;
    int nused = 0, stiff_ok = 0;
    {
        double *fr = malloc(((size_t)np + 1) * sizeof(double));
        for (int i = 0; i < np; i++) fr[i] = p[i].freq;
        stiff_ok = np >= 2 && reissner_partials_fit_stiff(fr, NULL, np, (int)kmax, &f0, &B, &rms, &nused, NULL) == 0;
        free(fr);
    }
    /* the scene's modes */
    reissner_model *model = NULL;
    modef mf[512];
    int nmf = 0, *match = NULL;
    double *cents = NULL;
    if (have_scene) {
        reissner_scene s1 = scene;
        if (reissner_scene_set(&s1, "synth.engine", "volterra", err)) return fail(err);
        if (reissner_model_create(&s1, &model, err)) return fail(err);
        nmf = model_freqs(model, mf, 512);
        double *mff = malloc(((size_t)nmf + 1) * sizeof(double));
        match = malloc(((size_t)nmf + 1) * sizeof(int));
        cents = malloc(((size_t)nmf + 1) * sizeof(double));
        for (int i = 0; i < nmf; i++) mff[i] = mf[i].f;
        reissner_partials_match(p, np, mff, nmf, tol > 0 ? tol : 50, match, cents, NULL);
        free(mff);
    }
    reissner_phantom *ph = NULL;
    int nph = 0;
    if (phantoms) {
        ph = malloc(((size_t)np + 1) * sizeof *ph);
        double *prim = NULL;
        if (nmf) {
            prim = malloc((size_t)nmf * sizeof(double));
            for (int i = 0; i < nmf; i++) prim[i] = mf[i].f;
        }
        if (reissner_partials_phantoms(p, np, prim, nmf, tol > 0 ? tol : 3, ph, np, &nph, err)) return fail(err);
        free(prim);
    }
    const reissner_track *tr = NULL;
    int ntr = 0;
    if (tracks || p_decay) {
        if (reissner_partials_track(an, x, n, c.window / 4, 4 * fs / c.window, c.max_partials, &tr, &ntr, err))
            return fail(err);
    }

    /* --- report --- */
    FILE *o = stdout;
    if (!quiet && fmt == 0) {
        printf("file: %s, %g Hz, %zu frames, channel %d of %d\n", file, fs, n, (int)channel, info.channels);
        printf("analysis: Blackman-Harris window %zu (%.3f Hz bins) at %.4f s, %s fit over %zu samples\n", c.window,
               fs / c.window, start / fs, refine ? "least-squares" : "no", reissner_analyzer_config(an)->fit_length);
        printf("partials: %d (amplitude a and phase at t = 0 of the file; x = a e^(-sigma t) cos(2 pi f t + phase))\n", np);
        printf("    #     freq [Hz]  level [dB]     amplitude    T60 [s]  sigma [1/s]  phase [rad]  fit\n");
        for (int i = 0; i < np; i++)
            printf("  %3d  %12.4f  %10.2f  %12.5g  %9.4g  %11.5g  %11.4f  %s\n", i + 1, p[i].freq, p[i].level_db,
                   p[i].amp, p[i].t60, p[i].sigma, p[i].phase, p[i].refined ? "lsq" : "interp");
        if (stiff_ok)
            printf("stiff string (k <= %d, %d partials): f0 = %.5f Hz, B = %.5g, rms deviation %.3f cents\n",
                   (int)kmax, nused, f0, B, rms);
        else printf("stiff string: no fit (fewer than 2 partials)\n");
        if (have_scene) {
            printf("scene %s: measured against the modal frequencies (damped, sqrt(w^2 - s^2)/2pi) of the "
                   "order-1 families\n", scene.preset);
            printf("    k  family     model [Hz]  measured [Hz]   error [cents]  model T60 [s]  meas. T60 [s]\n");
            int shown = 0;
            for (int i = 0; i < nmf && shown < 40; i++) {
                if (mf[i].f > fs / 2) break;
                shown++;
                if (match[i] >= 0)
                    printf("  %3d  %-8s %12.4f  %13.4f  %14.4f  %13.4g  %13.4g\n", mf[i].k, reissner_family_name(mf[i].fam),
                           mf[i].f, p[match[i]].freq, cents[i], mf[i].t60, p[match[i]].t60);
                else
                    printf("  %3d  %-8s %12.4f  %13s  %14s  %13.4g  %13s\n", mf[i].k, reissner_family_name(mf[i].fam),
                           mf[i].f, "-", "-", mf[i].t60, "-");
            }
        }
        if (phantoms) {
            printf("phantom partials (%d): combinations of the %s within %g cents\n", nph,
                   nmf ? "scene's order-1 modes" : "measured partials", tol > 0 ? tol : 3);
            printf("     freq [Hz]  level [dB]  combination              predicted [Hz]  error [cents]\n");
            for (int i = 0; i < nph; i++) {
                char comb[64];
                snprintf(comb, sizeof comb, "%s %d %c %s %d", nmf ? "f" : "p", ph[i].i + 1, ph[i].sign > 0 ? '+' : '-',
                         nmf ? "f" : "p", ph[i].j + 1);
                printf("  %12.4f  %10.2f  %-22s  %14.4f  %13.4f\n", ph[i].freq, ph[i].level_db, comb, ph[i].predicted,
                       ph[i].cents);
            }
        }
        if (tracks) {
            printf("tracks (%d, hop %zu): \n     freq [Hz]  frames   start [s]    end [s]   level(0) [dB]  T60 [s]\n", ntr,
                   c.window / 4);
            for (int i = 0; i < ntr; i++)
                printf("  %12.4f  %6d  %10.4f  %9.4f  %14.2f  %7.4g\n", tr[i].freq, tr[i].n_frames, tr[i].t[0],
                       tr[i].t[tr[i].n_frames - 1], 20 * log10(tr[i].amp), tr[i].t60);
        }
    } else if (!quiet && fmt == 1) {
        fprintf(o, "kind,index,freq_hz,level_db,amplitude,t60_s,sigma,phase_rad,refined,model_hz,cents,combination\n");
        for (int i = 0; i < np; i++)
            fprintf(o, "partial,%d,%.10g,%.6g,%.8g,%.8g,%.8g,%.8g,%d,,,\n", i + 1, p[i].freq, p[i].level_db, p[i].amp,
                    p[i].t60, p[i].sigma, p[i].phase, p[i].refined);
        if (stiff_ok) fprintf(o, "stiff,%d,%.10g,,,,%.8g,,,,%.6g,\n", nused, f0, B, rms);
        for (int i = 0; i < nmf; i++) {
            if (mf[i].f > fs / 2) break;
            if (match[i] >= 0)
                fprintf(o, "model,%d,%.10g,%.6g,,%.8g,%.8g,,,%.10g,%.6g,\n", mf[i].k, p[match[i]].freq,
                        p[match[i]].level_db, p[match[i]].t60, p[match[i]].sigma, mf[i].f, cents[i]);
            else fprintf(o, "model,%d,,,,,,,,%.10g,,\n", mf[i].k, mf[i].f);
        }
        for (int i = 0; i < nph; i++)
            fprintf(o, "phantom,%d,%.10g,%.6g,,,,,,%.10g,%.6g,%d%c%d\n", ph[i].index + 1, ph[i].freq, ph[i].level_db,
                    ph[i].predicted, ph[i].cents, ph[i].i + 1, ph[i].sign > 0 ? '+' : '-', ph[i].j + 1);
        if (tracks)
            for (int i = 0; i < ntr; i++)
                fprintf(o, "track,%d,%.10g,%.6g,%.8g,%.8g,%.8g,,,,,\n", tr[i].n_frames, tr[i].freq, 20 * log10(tr[i].amp),
                        tr[i].amp, tr[i].t60, tr[i].sigma);
    } else if (!quiet) {
        fprintf(o, "{\n  \"file\": ");
        json_str(o, file);
        fprintf(o, ", \"sample_rate\": %g, \"frames\": %zu, \"channel\": %d,\n", fs, n, (int)channel);
        fprintf(o, "  \"window\": %zu, \"start_s\": %g, \"refined\": %s,\n  \"partials\": [", c.window, start / fs,
                refine ? "true" : "false");
        for (int i = 0; i < np; i++) {
            fprintf(o, "%s\n    {\"freq\": ", i ? "," : "");
            json_num(o, p[i].freq);
            fprintf(o, ", \"level_db\": ");
            json_num(o, p[i].level_db);
            fprintf(o, ", \"amplitude\": ");
            json_num(o, p[i].amp);
            fprintf(o, ", \"t60\": ");
            json_num(o, p[i].t60);
            fprintf(o, ", \"sigma\": ");
            json_num(o, p[i].sigma);
            fprintf(o, ", \"phase\": ");
            json_num(o, p[i].phase);
            fprintf(o, ", \"refined\": %s}", p[i].refined ? "true" : "false");
        }
        fprintf(o, "\n  ],\n  \"stiff\": ");
        if (stiff_ok) {
            fprintf(o, "{\"kmax\": %d, \"used\": %d, \"f0\": ", (int)kmax, nused);
            json_num(o, f0);
            fprintf(o, ", \"B\": ");
            json_num(o, B);
            fprintf(o, ", \"rms_cents\": ");
            json_num(o, rms);
            fprintf(o, "}");
        } else fprintf(o, "null");
        if (have_scene) {
            fprintf(o, ",\n  \"model\": [");
            int first = 1;
            for (int i = 0; i < nmf; i++) {
                if (mf[i].f > fs / 2) break;
                fprintf(o, "%s\n    {\"k\": %d, \"family\": \"%s\", \"model_hz\": ", first ? "" : ",", mf[i].k,
                        reissner_family_name(mf[i].fam));
                first = 0;
                json_num(o, mf[i].f);
                fprintf(o, ", \"measured_hz\": ");
                json_num(o, match[i] >= 0 ? p[match[i]].freq : NAN);
                fprintf(o, ", \"cents\": ");
                json_num(o, cents[i]);
                fprintf(o, "}");
            }
            fprintf(o, "\n  ]");
        }
        if (phantoms) {
            fprintf(o, ",\n  \"phantoms\": [");
            for (int i = 0; i < nph; i++) {
                fprintf(o, "%s\n    {\"freq\": ", i ? "," : "");
                json_num(o, ph[i].freq);
                fprintf(o, ", \"level_db\": ");
                json_num(o, ph[i].level_db);
                fprintf(o, ", \"i\": %d, \"j\": %d, \"sign\": %d, \"predicted\": ", ph[i].i + 1, ph[i].j + 1, ph[i].sign);
                json_num(o, ph[i].predicted);
                fprintf(o, ", \"cents\": ");
                json_num(o, ph[i].cents);
                fprintf(o, "}");
            }
            fprintf(o, "\n  ]");
        }
        if (tracks) {
            fprintf(o, ",\n  \"tracks\": [");
            for (int i = 0; i < ntr; i++) {
                fprintf(o, "%s\n    {\"freq\": ", i ? "," : "");
                json_num(o, tr[i].freq);
                fprintf(o, ", \"frames\": %d, \"amplitude\": ", tr[i].n_frames);
                json_num(o, tr[i].amp);
                fprintf(o, ", \"t60\": ");
                json_num(o, tr[i].t60);
                fprintf(o, "}");
            }
            fprintf(o, "\n  ]");
        }
        fprintf(o, "\n}\n");
    }

    /* --- pictures of the file --- */
    const char *base = strrchr(file, '/') ? strrchr(file, '/') + 1 : file;
    char name[300];
    if (ch_quantity[0])
        snprintf(name, sizeof name, "%s [%s] (%s, ch %d)", ch_quantity, ch_unit, base, (int)channel);
    else
        snprintf(name, sizeof name, "%s, ch %d", base, (int)channel);
    double pf = plot_fmax > 0 ? fmin(plot_fmax, fs / 2) : fmin(fs / 2, 5000);
    if (p_spec && (status = pic_spectrogram(p_spec, W, H, x, n, fs, pf, name))) return status;
    if (p_spectrum) {
        double *mag = malloc((c.window / 2 + 1) * sizeof(double));
        reissner_partials_spectrum(an, x, n, start, mag, err);
        /* the fitted partials' levels at the frame: a e^{−σ t} at the frame centre */
        reissner_partial *q = malloc(((size_t)np + 1) * sizeof *q);
        double tc = (start + 0.5 * c.window) / fs;
        for (int i = 0; i < np; i++) q[i] = p[i], q[i].level_db = 20 * log10(p[i].amp * exp(-p[i].sigma * tc));
        status = pic_spectrum(p_spectrum, W, H, mag, c.window, fs, pf, q, np, mf, nmf, name);
        free(q);
        free(mag);
        if (status) return status;
    }
    if (p_decay && (status = pic_decay(p_decay, W, H, tr, ntr, n / fs, name))) return status;
    reissner_analyzer_free(an);
    reissner_model_free(model);
    free(match), free(cents), free(ph), free(p), free(x);
    return 0;
}

/* reissner-bench --polar: strikes out of a principal plane (issue 16, MATH §10 D28).
 *
 * The scene: a preset (default steel-e2, a round section: b2 and b3 of one wavenumber share one
 * frequency) with 8 modes per family, twist fixed, its strike turned by an angle a about the
 * string axis, excite.direction = (0, cos a, sin a), listening to x2 and x3 at 0.3 of the length;
 * lossless over 0.3 s (and, not --quick, the preset's loss over 2 s).  The truth: the exact
 * reference (reference.h; its mode set holds every family the strike reaches: b2 and b3) at 3x
 * the rate through the synth's decimator, cached on disk like --domain's (keyed by the scene
 * text, M, the length and the library version).  Per engine (truncated orders 1 and 3, 3x
 * oversampled; renormalised order 1, whose degenerate pairs turn into their principal axes, D28): the
 * relative L2 error of x2, x3 and both (dB), the glide of partial 1 of the in-plane displacement
 * cos a x2 + sin a x3 (fitted over [0.05, 0.3] s against the linear f1; lossy: its change from
 * [0, 0.2] to [1.8, 2] s), and the out-of-plane leak: the energy of −sin a x2 + cos a x3
 * relative to that of the in-plane displacement (dB; the exact motion stays in its plane). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "reissner/partials.h"
#include "reissner/reissner.h"
#include "reissner/decimator.h"
#include "bench_util.h"

int pbench_polar(const char *preset, int quick, FILE *csv, const char *cache_dir);

static int pb_set(reissner_scene *s, const char *k, const char *v, char *err)
{
    return reissner_scene_set(s, k, v, err) != REISSNER_OK;
}

static int pb_setd(reissner_scene *s, const char *k, double v, char *err)
{
    char b[64];
    snprintf(b, sizeof b, "%.17g", v);
    return pb_set(s, k, b, err);
}

/* One synth run of s over ns samples into y0, y1, aligned with the reference (the synth's
 * latency beyond the reference's decimator removed, the tail zero). */
static int pb_run(const reissner_scene *s, int ns, double *y0, double *y1, char *err)
{
    reissner_model *m;
    reissner_synth *sy;
    if (reissner_model_create(s, &m, err)) return -1;
    if (reissner_synth_create(m, &sy, err)) {
        reissner_model_free(m);
        return -1;
    }
    double *in = calloc((size_t)ns, sizeof *in), *a = calloc((size_t)ns, sizeof *a),
           *b = calloc((size_t)ns, sizeof *b);
    int rc = 0;
    if (!in || !a || !b) {
        snprintf(err, REISSNER_ERRLEN, "bench: out of memory");
        rc = -1;
        goto done;
    }
    reissner_scene_excitation(s, s->sample_rate, 0, (size_t)ns, in);
    for (int pos = 0; pos < ns; pos += 256) {
        int n = ns - pos < 256 ? ns - pos : 256;
        double *o[2] = {a + pos, b + pos};
        reissner_synth_process(sy, in + pos, o, (size_t)n);
    }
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
    for (int i = 0; i < ns; i++) {
        y0[i] = i + extra < ns ? a[i + extra] : 0.0;
        y1[i] = i + extra < ns ? b[i + extra] : 0.0;
    }
done:
    free(in), free(a), free(b);
    reissner_synth_free(sy);
    reissner_model_free(m);
    return rc;
}

enum { PB_NENG = 3 };
static const char *const pb_name[PB_NENG] = {"truncated 1", "truncated 3", "renormalised 1"};

/* The measures of one run (y0, y1) against the reference (r0, r1): errors [dB] of x2, x3, both,
 * the in-plane displacement's partial 1 glide [cents] and the out-of-plane leak [dB]. */
typedef struct {
    double e2, e3, e, glide, leak;
} pb_meas;

static void pb_measure(const double *y0, const double *y1, const double *r0, const double *r1,
                       int ns, double ca, double sa, double fs, double f_lin, int lossy, double *w,
                       pb_meas *q)
{
    double a2 = 0, a3 = 0, n2 = 0, n3 = 0, ein = 0, eout = 0;
    for (int i = 0; i < ns; i++) {
        a2 += (y0[i] - r0[i]) * (y0[i] - r0[i]), n2 += r0[i] * r0[i];
        a3 += (y1[i] - r1[i]) * (y1[i] - r1[i]), n3 += r1[i] * r1[i];
        const double u = ca * y0[i] + sa * y1[i], v = -sa * y0[i] + ca * y1[i];
        ein += u * u, eout += v * v;
        w[i] = u;
    }
    q->e2 = n2 > 0 ? 10 * log10(a2 / n2) : NAN;
    q->e3 = n3 > 0 ? 10 * log10(a3 / n3) : NAN;
    q->e = 10 * log10((a2 + a3) / (n2 + n3));
    q->leak = eout > 0 ? 10 * log10(eout / ein) : -INFINITY;
    const size_t n0 = (size_t)(0.05 * fs), nw = (size_t)(0.2 * fs);
    const double g = lossy ? bench_partial1(w, 0, nw, fs, f_lin) /
                                 bench_partial1(w, (size_t)ns - nw, nw, fs, f_lin)
                           : bench_partial1(w, n0, (size_t)ns - n0, fs, f_lin) / f_lin;
    q->glide = 1200 * log2(g);
}

static int pb_table(const char *preset, int quick, int lossy, FILE *csv, const char *cache_dir)
{
    char err[REISSNER_ERRLEN];
    static const double angles[] = {0, 20, 45}, forces_full[] = {0.3, 1, 3, 10},
                        forces_quick[] = {0.3, 1, 3};
    const double *forces = quick ? forces_quick : forces_full;
    const int nf = quick ? 3 : 4, na = 3;
    const double T = lossy ? 2.0 : 0.3;
    reissner_scene base;
    if (reissner_scene_preset(&base, preset, err) || pb_set(&base, "synth.modes", "8", err) ||
        pb_set(&base, "string.twist", "fixed", err) ||
        (!lossy && (pb_set(&base, "loss.sigma0", "0", err) ||
                    pb_set(&base, "loss.sigma1", "0", err))) ||
        pb_set(&base, "listen.quantity", "x2, x3", err) ||
        pb_set(&base, "listen.position", "0.3, 0.3", err) ||
        pb_setd(&base, "synth.duration", T, err) || pb_set(&base, "synth.oversample", "3", err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    const int ns = (int)(T * base.sample_rate);
    const double fs = base.sample_rate;
    double *r0 = calloc((size_t)ns, sizeof(double)), *r1 = calloc((size_t)ns, sizeof(double)),
           *y0 = calloc((size_t)ns, sizeof(double)), *y1 = calloc((size_t)ns, sizeof(double)),
           *w = calloc((size_t)ns, sizeof(double));
    int rc = 0;
    if (!r0 || !r1 || !y0 || !y1 || !w) {
        fprintf(stderr, "reissner-bench: out of memory\n");
        rc = 1;
        goto done;
    }
    printf("\nNon-planar strikes: %s, 8 modes per family, twist fixed, %s, %.1f s; the strike\n"
           "turned by a about the axis, direction (0, cos a, sin a); relative L2 error [dB] of\n"
           "x2 / x3 at 0.3 against the exact reference (3x oversampled, cached); glide: partial 1\n"
           "of cos a x2 + sin a x3, %s [cents]; leak: energy of the out-of-plane displacement\n"
           "-sin a x2 + cos a x3 relative to the in-plane one [dB]\n\n",
           preset, lossy ? "the preset's loss" : "lossless", T,
           lossy ? "[0, 0.2] s against [1.8, 2] s" : "over [0.05, 0.3] s against the linear f1");
    printf("%4s %6s", "a", "force");
    for (int k = 0; k < PB_NENG; k++) printf(" %16s", pb_name[k]);
    printf(" | %9s %9s %7s | %8s %8s\n", "glide:ref", "renorm", "ratio", "leak:ref", "renorm");
    if (csv)
        fprintf(csv, "\nlossy,seconds,angle_deg,force,engine,error_x2_db,error_x3_db,error_db,"
                     "glide_cents,leak_db,reference_glide_cents,reference_leak_db\n");
    for (int ia = 0; ia < na; ia++)
        for (int iff = 0; iff < nf; iff++) {
            const double a = angles[ia] * 3.14159265358979323846 / 180.0, ca = cos(a), sa = sin(a);
            reissner_scene s = base;
            char dir[96];
            snprintf(dir, sizeof dir, "0 %.17g %.17g", ca, sa);
            if (pb_set(&s, "excite.direction", dir, err) ||
                pb_setd(&s, "excite.amplitude", forces[iff], err)) {
                fprintf(stderr, "reissner-bench: %s\n", err);
                rc = 1;
                goto done;
            }
            double secs;
            if (bench_reference_cached(&s, 3, ns, cache_dir, r0, r1, &secs, err)) {
                printf("%4g %6g  (the reference does not converge: %s)\n", angles[ia],
                       forces[iff], err);
                continue;
            }
            if (secs > 0)
                fprintf(stderr, "(reference at %g deg, %g N over %.1f s computed in %.1f s and "
                                "cached)\n", angles[ia], forces[iff], T, secs);
            /* the linear f1: mode 1's frequency, refined on the truncated order 1's in-plane
             * displacement */
            double f_lin = NAN;
            pb_meas q[PB_NENG], qr;
            for (int k = 0; k < PB_NENG; k++) {
                reissner_scene v = s;
                if (pb_set(&v, "synth.order", k == 1 ? "3" : "1", err) ||
                    pb_set(&v, "synth.series", k >= 2 ? "renormalised" : "truncated", err) ||
                    pb_run(&v, ns, y0, y1, err)) {
                    fprintf(stderr, "reissner-bench: %s\n", err);
                    rc = 1;
                    goto done;
                }
                if (k == 0) {
                    reissner_model *m;
                    if (reissner_model_create(&v, &m, err)) {
                        fprintf(stderr, "reissner-bench: %s\n", err);
                        rc = 1;
                        goto done;
                    }
                    const reissner_modal *mb = reissner_model_modal(m);
                    double om = INFINITY;
                    for (int j = 0; j < mb->n; j++)
                        if (mb->modes[j].omega > 0 && mb->modes[j].omega < om)
                            om = mb->modes[j].omega;
                    reissner_model_free(m);
                    const size_t n0 = (size_t)(0.05 * fs);
                    for (int i = 0; i < ns; i++) w[i] = ca * y0[i] + sa * y1[i];
                    f_lin = bench_partial1(w, n0, (size_t)ns - n0, fs,
                                        om / (2 * 3.14159265358979323846));
                }
                pb_measure(y0, y1, r0, r1, ns, ca, sa, fs, f_lin, lossy, w, &q[k]);
            }
            pb_measure(r0, r1, r0, r1, ns, ca, sa, fs, f_lin, lossy, w, &qr);
            printf("%4g %6g", angles[ia], forces[iff]);
            for (int k = 0; k < PB_NENG; k++) {
                char b[40];
                if (ia == 0) snprintf(b, sizeof b, "%.1f / -", q[k].e2);
                else snprintf(b, sizeof b, "%.1f / %.1f", q[k].e2, q[k].e3);
                printf(" %16s", b);
            }
            printf(" | %9.2f %9.2f %7.4f | %8.1f %8.1f\n", qr.glide, q[2].glide,
                   q[2].glide / qr.glide, qr.leak, q[2].leak);
            if (csv)
                for (int k = 0; k < PB_NENG; k++)
                    fprintf(csv, "%d,%g,%g,%g,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", lossy, T,
                            angles[ia], forces[iff], pb_name[k], q[k].e2, q[k].e3, q[k].e,
                            q[k].glide, q[k].leak, qr.glide, qr.leak);
            fflush(stdout);
        }
done:
    free(r0), free(r1), free(y0), free(y1), free(w);
    return rc;
}

/* The CPU seconds (thread clock) of rendering len samples of s's strike from rest, blocks of 256 */
static double pb_cpu(reissner_synth *sy, const reissner_scene *s, size_t len, double *sink)
{
    enum { B = 256 };
    double in[B], b0[B], b1[B], *out[2] = {b0, b1};
    reissner_synth_reset(sy);
    const double c0 = bu_cpu_now();
    for (size_t pos = 0; pos < len; pos += B) {
        const size_t n = len - pos < B ? len - pos : B;
        reissner_scene_excitation(s, s->sample_rate, pos, n, in);
        reissner_synth_process(sy, in, out, n);
        *sink += b0[n - 1];
    }
    return bu_cpu_now() - c0;
}

/* The cost of the turned pairs: the preset (its loss) struck at 45°, 8 / 16 / 32 modes per
 * family, the bank (truncated order 1) and the renormalised order 1 rendered interleaved over the
 * strike and 50 ms (the window of --orders) and over 1 s; then the planar strike with 16 / 32 / 64
 * modes (banks of the same size without pairs: the turn's own share); CPU medians of 7 (3
 * quick). */
static int pb_cost(const char *preset, int quick, FILE *csv)
{
    char err[REISSNER_ERRLEN];
    /* 45° with 8/16/32 per family, then planar with 16/32/64 (the same bank sizes, no pair) */
    static const int caps[] = {8, 16, 32, 16, 32, 64};
    const int reps = quick ? 3 : 7;
    printf("\nCost of the turned pairs (MATH D28): %s, the preset's loss, struck at 45 deg, x2 and x3 "
           "at 0.3;\nns per output sample (thread CPU, medians of %d, interleaved): the bank "
           "(truncated order 1)\nagainst the renormalised order 1, over the strike and 50 ms and "
           "over 1 s;\nbelow, the planar strike on banks of the same size (no pair)\n\n"
           "%6s %12s %9s %9s %7s %9s %9s %7s\n",
           preset, reps, "strike", "modes/family", "bank", "renorm", "ratio", "bank 1s",
           "renorm 1s", "ratio");
    if (csv) fprintf(csv, "\nangle_deg,modes_per_family,seconds,bank_ns,renorm_ns,ratio\n");
    for (int ci = 0; ci < 6; ci++) {
        reissner_scene s;
        char cv[16];
        snprintf(cv, sizeof cv, "%d", caps[ci]);
        if (reissner_scene_preset(&s, preset, err) || pb_set(&s, "synth.modes", cv, err) ||
            pb_set(&s, "excite.direction", ci < 3 ? "0 1 1" : "0 1 0", err) ||
            pb_set(&s, "listen.quantity", "x2, x3", err) ||
            pb_set(&s, "listen.position", "0.3, 0.3", err)) {
            fprintf(stderr, "reissner-bench: %s\n", err);
            return 1;
        }
        reissner_model *m[2] = {NULL, NULL};
        reissner_synth *sy[2] = {NULL, NULL};
        int rc = 0;
        for (int k = 0; k < 2 && !rc; k++) {
            reissner_scene v = s;
            if (pb_set(&v, "synth.series", k ? "renormalised" : "truncated", err) ||
                reissner_model_create(&v, &m[k], err) || reissner_synth_create(m[k], &sy[k], err))
                rc = 1;
        }
        double res[2][2] = {{0, 0}, {0, 0}}, sink = 0;
        for (int w = 0; w < 2 && !rc; w++) {
            const size_t len = (size_t)((w ? 1.0 : 0.05) * s.sample_rate);
            double t[2][7];
            for (int r = 0; r < reps; r++)
                for (int k = 0; k < 2; k++) t[k][r] = pb_cpu(sy[k], &s, len, &sink);
            for (int k = 0; k < 2; k++) {
                qsort(t[k], (size_t)reps, sizeof t[k][0], bu_cmp_double);
                res[w][k] = 1e9 * t[k][reps / 2] / (double)len;
            }
        }
        for (int k = 0; k < 2; k++) {
            reissner_synth_free(sy[k]);
            reissner_model_free(m[k]);
        }
        if (rc) {
            fprintf(stderr, "reissner-bench: %s\n", err);
            return 1;
        }
        printf("%6s %12d %9.1f %9.1f %7.2f %9.1f %9.1f %7.2f\n", ci < 3 ? "45" : "0",
               caps[ci], res[0][0], res[0][1], res[0][1] / res[0][0], res[1][0], res[1][1],
               res[1][1] / res[1][0]);
        if (csv)
            for (int w = 0; w < 2; w++)
                fprintf(csv, "%d,%d,%g,%.3f,%.3f,%.4f\n", ci < 3 ? 45 : 0, caps[ci],
                        w ? 1.0 : 0.05, res[w][0], res[w][1], res[w][1] / res[w][0]);
    }
    return 0;
}

int pbench_polar(const char *preset, int quick, FILE *csv, const char *cache_dir)
{
    if (pb_cost(preset, quick, csv)) return 1;
    if (pb_table(preset, quick, 0, csv, cache_dir)) return 1;
    return quick ? 0 : pb_table(preset, quick, 1, csv, cache_dir);
}

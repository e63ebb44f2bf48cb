/* reissner-bench --orders: the cost of Volterra orders 1, 2, 3 (MATH §5, §6, §8).
 *
 * For a scene (default: the default scene, steel-e2 at 48 kHz, its built-in strike), each order
 * N = 1, 2, 3 with every evaluation strategy it accepts (quadrature; fft where exact) and a sweep
 * of mode caps (synth.modes = 8, 16, 32 and the full cutoff set), rendered from rest through
 * reissner_synth_process in blocks of 256 samples: ns per output sample (median of the
 * repetitions), the real-time factor, and the time split that the synth's profiler measures
 * (resonators, fields, sources, outputs, decimation: ns per output sample, from a separate
 * profiled run) with the plan's estimated operation count per output sample.
 * Shared machines are noisy: compare rows of one run, not figures across runs. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "reissner/reissner.h"
#include "bench_util.h"

int vbench_orders(const char *preset, int quick, FILE *csv);

typedef struct {
    double ns, cpu_ns, rt, split[5], ops[5];
    int modes, dyn, points, latency, feed;
    char strategy[16];
} vb_row;

/* Render `len` samples of the scene's strike from rest; seconds of wall time, or < 0; *cpu
 * receives the thread's CPU seconds. */
static double vb_render(reissner_synth *sy, const reissner_scene *sc, int nout, size_t len,
                        double *sink, double *cpu)
{
    enum { B = 256 };
    double in[B], buf[8][B], *out[8];
    for (int o = 0; o < nout && o < 8; o++) out[o] = buf[o];
    reissner_synth_reset(sy);
    double t0 = bu_now(), c0 = bu_cpu_now();
    for (size_t pos = 0; pos < len; pos += B) {
        size_t n = len - pos < B ? len - pos : B;
        reissner_scene_excitation(sc, sc->sample_rate, pos, n, in);
        if (reissner_synth_process(sy, in, out, n) != REISSNER_OK) return -1;
        *sink += out[0][n - 1];
    }
    *cpu = bu_cpu_now() - c0;
    return bu_now() - t0;
}

static int vb_case(const reissner_scene *base, int order, const char *strategy, int modes,
                   int reps, double dur, const char *series, vb_row *r, char *err)
{
    reissner_scene sc = *base;
    char v[32];
    snprintf(v, sizeof v, "%d", order);
    if (reissner_scene_set(&sc, "synth.order", v, err) ||
        reissner_scene_set(&sc, "synth.strategy", strategy, err) ||
        reissner_scene_set(&sc, "synth.series", series, err))
        return -1;
    snprintf(v, sizeof v, "%d", modes);
    if (reissner_scene_set(&sc, "synth.modes", v, err)) return -1;
    reissner_model *m;
    reissner_synth *sy;
    if (reissner_model_create(&sc, &m, err)) return 1; /* not accepted: skip */
    if (reissner_synth_create(m, &sy, err)) {
        reissner_model_free(m);
        return 1;
    }
    const reissner_modal *mb = reissner_model_modal(m);
    const int nout = reissner_model_n_outputs(m);
    const size_t len = (size_t)(dur * sc.sample_rate);
    double sink = 0, *t = malloc(2 * (size_t)reps * sizeof *t), *c = t ? t + reps : NULL;
    if (!t || nout > 8) {
        free(t);
        reissner_synth_free(sy);
        reissner_model_free(m);
        snprintf(err, REISSNER_ERRLEN, "bench: out of memory or more than 8 outputs");
        return -1;
    }
    for (int i = 0; i < reps; i++) t[i] = vb_render(sy, &sc, nout, len, &sink, &c[i]);
    qsort(t, (size_t)reps, sizeof *t, bu_cmp_double);
    qsort(c, (size_t)reps, sizeof *c, bu_cmp_double);
    double med = t[reps / 2], cmed = c[reps / 2];
    free(t);
    memset(r, 0, sizeof *r);
    r->ns = 1e9 * med / (double)len;
    r->cpu_ns = 1e9 * cmed / (double)len;
    r->rt = (double)len / sc.sample_rate / med;
    r->modes = mb->n;
    r->feed = order > 1 ? reissner_model_feeding(m, NULL, NULL, NULL) : 0;
    r->dyn = mb->n_dynamic;
    r->latency = reissner_synth_latency(sy);
    snprintf(r->strategy, sizeof r->strategy, "%s",
             sc.series == REISSNER_SERIES_RENORMALISED ? "renorm"
             : order == 1 && sc.oversample <= 1      ? "bank"
                                                     : strategy);
    /* the split, from one more (profiled) run */
    reissner_synth_set_profiling(sy, 1);
    double cpu_prof;
    vb_render(sy, &sc, nout, len, &sink, &cpu_prof);
    reissner_synth_profile p;
    reissner_synth_get_profile(sy, &p);
    double M = p.steps > 0 ? (double)p.steps / (double)len : 1.0; /* internal steps per sample */
    double sp[5] = {p.resonators_ns, p.fields_ns, p.sources_ns, p.outputs_ns, p.decimation_ns};
    double op[5] = {p.resonators_ops, p.fields_ops, p.sources_ops, p.outputs_ops,
                    p.decimation_ops};
    for (int k = 0; k < 5; k++) {
        r->split[k] = p.steps > 0 ? sp[k] / (double)len : (k == 0 ? r->ns : 0.0);
        r->ops[k] = op[k] * M;
    }
    r->points = 0;
    if (sink == 12345.678) fprintf(stderr, " "); /* keep the outputs alive */
    reissner_synth_free(sy);
    reissner_model_free(m);
    return 0;
}

int vbench_orders(const char *preset, int quick, FILE *csv)
{
    char err[REISSNER_ERRLEN];
    reissner_scene base;
    if (reissner_scene_preset(&base, preset, err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    const int reps = quick ? 3 : 5;
    const double dur = quick ? 0.02 : 0.05;
    static const int caps[] = {8, 16, 32, 0};
    static const char *const strategies[] = {"quadrature", "fft"};
    printf("Volterra orders: preset %s, %g Hz, its strike from rest, %.0f ms, median of %d runs\n",
           preset, base.sample_rate, 1e3 * dur, reps);
    printf("ns/sample split: resonators / fields / sources / outputs / decimation (a profiled run); "
           "ops: the plan's estimated flops per output sample\n\n");
    printf("%-5s %-10s %5s %6s %5s %5s %10s %10s %9s  %-42s %10s\n", "order", "strategy", "cap",
           "modes", "dyn", "feed", "wall ns", "cpu ns", "x rt(cpu)", "split [ns/sample]",
           "ops/sample");
    if (csv)
        fprintf(csv, "scene,order,strategy,modes_cap,modes,dynamic,ns_per_sample,rt_factor,"
                     "resonators_ns,fields_ns,sources_ns,outputs_ns,decimation_ns,ops_per_sample,"
                     "latency,cpu_ns_per_sample,feeding_modes\n");
    /* order 1 twice: the bank (si 0) and the renormalised bank (si 1, synth.series, MATH §10);
     * orders 2 and 3 a third time: the renormalised series with quadrature (si 2) */
    for (int order = 1; order <= 3; order++)
        for (int si = 0; si < (order >= 2 ? 3 : 2); si++) {
            const int rn = (order == 1 && si == 1) || si == 2;
            for (size_t ci = 0; ci < sizeof caps / sizeof caps[0]; ci++) {
                vb_row r;
                int rc = vb_case(&base, order, order == 1 ? "auto" : strategies[si % 2],
                                 caps[ci], reps, dur, rn ? "renormalised" : "truncated", &r, err);
                if (rc < 0) {
                    fprintf(stderr, "reissner-bench: %s\n", err);
                    return 1;
                }
                if (rc > 0) {
                    printf("%-5d %-10s %5d  (not available: %s)\n", order,
                           rn ? "renorm" : order == 1 ? "bank" : strategies[si],
                           caps[ci], err);
                    break;
                }
                double ops = 0;
                for (int k = 0; k < 5; k++) ops += r.ops[k];
                char split[96], cap[16];
                snprintf(split, sizeof split, "%.0f / %.0f / %.0f / %.0f / %.0f", r.split[0],
                         r.split[1], r.split[2], r.split[3], r.split[4]);
                snprintf(cap, sizeof cap, "%s", caps[ci] ? "" : "full");
                if (caps[ci]) snprintf(cap, sizeof cap, "%d", caps[ci]);
                printf("%-5d %-10s %5s %6d %5d %5d %10.0f %10.0f %9.3g  %-42s %10.3g\n", order,
                       r.strategy, cap, r.modes, r.dyn, r.feed, r.ns, r.cpu_ns,
                       1e9 / (r.cpu_ns * base.sample_rate), split, ops);
                if (csv)
                    fprintf(csv,
                            "%s,%d,%s,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%d\n",
                            preset, order, r.strategy, caps[ci], r.modes, r.dyn, r.ns, r.rt,
                            r.split[0], r.split[1], r.split[2], r.split[3], r.split[4], ops,
                            r.latency, r.cpu_ns, r.feed);
                fflush(stdout);
            }
        }
    /* what a player hears: one note, the strike and its ring, at the plan's own settings (the
     * table above is the strike's first window, where the source interval replays every step
     * while the input is active: MATH §6, D12) */
    static const double target_ns[4] = {0, 0, 2100, 10000};
    printf("\none note (the strike and %s of ring), the preset's settings, CPU ns per output sample "
           "(median of %d):\n%-5s %-12s %12s %12s %12s %10s\n",
           quick ? "0.25 s" : "1 s", reps, "order", "series", "strike 20ms",
           quick ? "note 0.25s" : "note 1s", "x rt (note)", "target");
    for (int order = 1; order <= 3; order++)
        for (int rn = 0; rn <= 1; rn++) {
            const char *series = rn ? "renormalised" : "truncated";
            vb_row a, b;
            int rc = vb_case(&base, order, "auto", 0, reps, 0.02, series, &a, err);
            if (!rc)
                rc = vb_case(&base, order, "auto", 0, reps, quick ? 0.25 : 1.0, series, &b, err);
            if (rc) {
                fprintf(stderr, "reissner-bench: %s\n", err);
                return 1;
            }
            char tg[32] = "-";
            if (target_ns[order] > 0 && !strcmp(preset, "steel-e2"))
                snprintf(tg, sizeof tg, "%s %.0f",
                         b.cpu_ns <= target_ns[order] ? "meets" : "misses", target_ns[order]);
            printf("%-5d %-12s %12.0f %12.0f %12.3g %10s\n", order, series, a.cpu_ns, b.cpu_ns,
                   1e9 / (b.cpu_ns * base.sample_rate), tg);
            if (csv)
                fprintf(csv, "%s,%d,note%s,0,%d,%d,%.6g,%.6g,,,,,,,%d,%.6g,%d\n", preset, order,
                        rn ? "-renormalised" : "", b.modes, b.dyn, b.ns, b.rt, b.latency,
                        b.cpu_ns, b.feed);
        }
    printf("\ntargets (default scene, 48 kHz, one core, CPU time): order 2 >= 10x real time "
           "(<= 2.1 us per sample), order 3 >= 2x (<= 10 us)\n");
    return 0;
}

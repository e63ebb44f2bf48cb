/* reissner-bench --reference: the exact reference solver's cost and accuracy (MATH D9, D13).
 *
 * Cost in seconds of compute per second of sound, CPU time of the thread (the machine may be
 * shared) beside wall time, for the default scene (steel-e2, 48 kHz, order 1, 257 reference modes)
 * at 1 mN and 0.3 N over 5 ms, and for the 8-mode scene (synth.modes = 8, synth.order = 3: 3x
 * oversampled, lossless) at 0.3, 1, 3 and 10 N and the lossless default scene at 1, 3 and 10 N
 * over 20 ms, with the stiff integrator (the default) and the
 * collocation one (over a shorter window: it is 100x slower); the fixed point's iterations per
 * step, refined and unconverged steps and resets.  Then the accuracy of the stiff integrator at
 * its automatic step against itself at 4x the substeps (the converged solution), over 20 ms at
 * 0.3 N: 10 log10(Σ (y − r)² / Σ r²) over support.f1 and support.f2 (MATH §8); and its observed
 * order on the default scene, three step sizes against a fourth. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "reissner/reissner.h"
#include "bench_util.h"

int rbench_reference(int quick, FILE *csv);

typedef struct {
    double cpu, wall;
    reissner_reference_stats st;
    int substeps, modes, points;
} rb_run;

static int rb_set(reissner_scene *s, const char *k, const char *v)
{
    char err[REISSNER_ERRLEN];
    if (reissner_scene_set(s, k, v, err)) {
        fprintf(stderr, "reissner-bench: %s\n", err);
        return 1;
    }
    return 0;
}

/* The scene: the default (eight = 0), the default without loss (eight = 2) or the lossless
 * 8-mode one at order 3 (eight = 1), listening to support.f1 and support.f2, at amplitude amp,
 * with the integrator and substeps given. */
static int rb_scene(reissner_scene *s, int eight, const char *amp, const char *integ, int sub)
{
    char b[32];
    reissner_scene_default(s);
    snprintf(b, sizeof b, "%d", sub);
    if (rb_set(s, "listen.quantity", "support.f1, support.f2") ||
        rb_set(s, "listen.position", "0, 0") || rb_set(s, "excite.amplitude", amp) ||
        rb_set(s, "reference.integrator", integ) || rb_set(s, "reference.substeps", b))
        return 1;
    if (eight == 1 && (rb_set(s, "synth.modes", "8") || rb_set(s, "synth.order", "3")))
        return 1;
    if (eight && (rb_set(s, "loss.sigma0", "0") || rb_set(s, "loss.sigma1", "0"))) return 1;
    return 0;
}

/* Render T seconds of the scene's strike by the reference into y0, y1 (may be NULL). */
static int rb_render(const reissner_scene *s, double T, double *y0, double *y1, rb_run *run)
{
    char err[REISSNER_ERRLEN];
    reissner_reference *r;
    if (reissner_reference_create(s, &r, err)) {
        fprintf(stderr, "reissner-bench: reference: %s\n", err);
        return 1;
    }
    const size_t ns = (size_t)llround(T * s->sample_rate);
    double *in = calloc(ns + 1, sizeof *in), *a = calloc(ns + 1, sizeof *a),
           *b = calloc(ns + 1, sizeof *b);
    if (!in || !a || !b) {
        free(in), free(a), free(b);
        reissner_reference_free(r);
        fprintf(stderr, "reissner-bench: out of memory\n");
        return 1;
    }
    reissner_scene_excitation(s, s->sample_rate, 0, ns, in);
    double *out[2] = {y0 ? y0 : a, y1 ? y1 : b};
    double w0 = bu_now(), c0 = bu_cpu_now();
    reissner_reference_process(r, in, out, ns); /* failures are counted in the stats */
    run->cpu = (bu_cpu_now() - c0) / T;
    run->wall = (bu_now() - w0) / T;
    reissner_reference_get_stats(r, &run->st);
    run->substeps = reissner_reference_substeps(r);
    run->modes = reissner_reference_modal(r)->n;
    run->points = reissner_reference_n_points(r);
    reissner_reference_free(r);
    free(in), free(a), free(b);
    return 0;
}

int rbench_reference(int quick, FILE *csv)
{
    struct {
        const char *name;
        int eight;
        const char *amp, *integ;
        double T, Tquick;
    } cases[] = {
        {"default", 0, "0.001", "stiff", 5e-3, 1e-3},
        {"default", 0, "0.3", "stiff", 5e-3, 1e-3},
        {"default", 0, "0.3", "collocation", 5e-4, 2e-4},
        {"8-mode", 1, "0.3", "stiff", 20e-3, 5e-3},
        {"8-mode", 1, "1", "stiff", 5e-3, 2e-3},
        {"8-mode", 1, "3", "stiff", 5e-3, 2e-3},
        {"8-mode", 1, "10", "stiff", 5e-3, 2e-3},
        {"8-mode", 1, "0.3", "collocation", 2e-3, 5e-4},
        {"8-mode", 1, "3", "collocation", 3e-3, 5e-4},
        {"lossless", 2, "1", "stiff", 20e-3, 1e-3},
        {"lossless", 2, "3", "stiff", 20e-3, 1e-3},
        {"lossless", 2, "10", "stiff", 20e-3, 1e-3},
    };
    printf("Reference solver cost (s of compute per s of sound; CPU of this thread, wall beside)\n"
           "%-8s %6s %-11s %7s %5s %6s %5s %9s %9s %7s %7s %7s %6s\n", "scene", "amp N",
           "integrator", "T ms", "modes", "points", "subs", "CPU s/s", "wall s/s", "it/step",
           "refined", "unconv", "resets");
    if (csv)
        fprintf(csv, "scene,amplitude,integrator,T,modes,points,substeps,cpu_s_per_s,"
                     "wall_s_per_s,iterations_per_step,refined,unconverged,resets\n");
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        reissner_scene s;
        rb_run run;
        double T = quick ? cases[i].Tquick : cases[i].T;
        if (rb_scene(&s, cases[i].eight, cases[i].amp, cases[i].integ, 0) ||
            rb_render(&s, T, NULL, NULL, &run))
            return 1;
        double ips = run.st.steps ? (double)run.st.iterations / run.st.steps : 0;
        printf("%-8s %6s %-11s %7.2f %5d %6d %5d %9.4g %9.4g %7.2f %7lu %7lu %6lu\n",
               cases[i].name, cases[i].amp, cases[i].integ, 1e3 * T, run.modes, run.points,
               run.substeps, run.cpu, run.wall, ips, run.st.refined, run.st.failures,
               run.st.resets);
        if (csv)
            fprintf(csv, "%s,%s,%s,%g,%d,%d,%d,%.6g,%.6g,%.4g,%lu,%lu,%lu\n", cases[i].name,
                    cases[i].amp, cases[i].integ, T, run.modes, run.points, run.substeps, run.cpu,
                    run.wall, ips, run.st.refined, run.st.failures, run.st.resets);
        fflush(stdout);
    }
    /* accuracy at the automatic step against 4x the substeps, 0.3 N, 20 ms (5 ms quick) */
    printf("\nStiff integrator at its automatic step against 4x its substeps (the converged "
           "solution), 0.3 N\n%-8s %7s %5s %5s %9s %9s %9s\n", "scene", "T ms", "subs", "x4",
           "f1 dB", "f2 dB", "both dB");
    for (int eight = 1; eight >= 0; eight--) {
        double T = quick ? 5e-3 : 20e-3;
        size_t ns = (size_t)llround(T * 48000);
        double *y[4];
        for (int k = 0; k < 4; k++) y[k] = calloc(ns + 1, sizeof(double));
        if (!y[0] || !y[1] || !y[2] || !y[3]) {
            for (int k = 0; k < 4; k++) free(y[k]);
            fprintf(stderr, "reissner-bench: out of memory\n");
            return 1;
        }
        reissner_scene s;
        rb_run a, b;
        int bad = rb_scene(&s, eight, "0.3", "stiff", 0) || rb_render(&s, T, y[0], y[1], &a) ||
                  rb_scene(&s, eight, "0.3", "stiff", 4 * a.substeps) ||
                  rb_render(&s, T, y[2], y[3], &b);
        if (!bad) {
            double e[2] = {0, 0}, r[2] = {0, 0};
            for (int c = 0; c < 2; c++)
                for (size_t t = 0; t < ns; t++)
                    e[c] += pow(y[c][t] - y[c + 2][t], 2), r[c] += y[c + 2][t] * y[c + 2][t];
            printf("%-8s %7.1f %5d %5d %9.1f %9.1f %9.1f\n", eight ? "8-mode" : "default",
                   1e3 * T, a.substeps, b.substeps, 10 * log10(e[0] / r[0]),
                   10 * log10(e[1] / r[1]), 10 * log10((e[0] + e[1]) / (r[0] + r[1])));
            fflush(stdout);
        }
        for (int k = 0; k < 4; k++) free(y[k]);
        if (bad) return 1;
    }
    /* the observed order on the default scene: three step sizes (2, 4, 8 substeps) against 16,
     * the fixed point tightened (reference.tolerance = 1e-13) so that its error stays below the
     * step's, 0.3 N, 3 ms (1 ms quick: the strike) */
    {
        const double T = quick ? 1e-3 : 3e-3;
        const size_t ns = (size_t)llround(T * 48000);
        static const int subs[4] = {2, 4, 8, 16};
        double *y[8];
        int bad = 0;
        for (int k = 0; k < 8; k++) bad |= !(y[k] = calloc(ns + 1, sizeof(double)));
        for (int k = 0; k < 4 && !bad; k++) {
            reissner_scene s;
            rb_run run;
            bad = rb_scene(&s, 0, "0.3", "stiff", subs[k]) ||
                  rb_set(&s, "reference.tolerance", "1e-13") ||
                  rb_render(&s, T, y[2 * k], y[2 * k + 1], &run);
        }
        if (!bad) {
            printf("\nObserved order, default scene, 0.3 N, %.0f ms, reference.tolerance = 1e-13: "
                   "error against 16 substeps\n%5s %9s %9s %7s %7s\n", 1e3 * T, "subs", "f1 dB",
                   "f2 dB", "f1 ord", "f2 ord");
            double prev[2] = {0, 0};
            for (int k = 0; k < 3; k++) {
                double d[2];
                for (int c = 0; c < 2; c++) {
                    double e = 0, r = 0;
                    for (size_t t = 0; t < ns; t++)
                        e += pow(y[2 * k + c][t] - y[6 + c][t], 2), r += y[6 + c][t] * y[6 + c][t];
                    d[c] = 10 * log10(e / r);
                }
                if (k)
                    printf("%5d %9.1f %9.1f %7.2f %7.2f\n", subs[k], d[0], d[1],
                           (prev[0] - d[0]) / (20 * log10(2.0)), (prev[1] - d[1]) / (20 * log10(2.0)));
                else
                    printf("%5d %9.1f %9.1f %7s %7s\n", subs[k], d[0], d[1], "", "");
                prev[0] = d[0], prev[1] = d[1];
            }
        }
        for (int k = 0; k < 8; k++) free(y[k]);
        if (bad) return 1;
    }
    return 0;
}

/* Small helpers shared by the benchmark parts of the tools (header only). */
#ifndef REISSNER_TOOLS_BENCH_UTIL_H
#define REISSNER_TOOLS_BENCH_UTIL_H
#include <stddef.h>
#include <time.h>
#include "reissner/scene.h"

/* Monotonic wall time in seconds (needs _POSIX_C_SOURCE >= 199309L in the including file). */
static inline double bu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the calling thread in seconds (CLOCK_THREAD_CPUTIME_ID): what a shared machine's
 * other jobs do not inflate. */
static inline double bu_cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* qsort comparison of doubles, ascending. */
static inline int bu_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The exact reference of scene s (its excitation; two output channels) at the output rate, ns
 * samples into r0, r1: from the cache dir (keyed by the scene's text, M, ns and the library's
 * version) or computed at M·fs through the synth's decimator and cached; *secs its compute
 * (0 from the cache).  0, or -1 with err (e.g. the reference did not converge).  common_abench.c */
int bench_reference_cached(const reissner_scene *s, int M, int ns, const char *dir, double *r0,
                           double *r1, double *secs, char *err);
/* The frequency of partial 1 of y fitted over y[start .. start + len): the lowest refined
 * partial above 0.6 f_lin within 30 dB of the strongest; NAN when y is not finite there or the
 * window is shorter than 4096 samples.  common_abench.c */
double bench_partial1(const double *y, size_t start, size_t len, double fs, double f_lin);
#endif

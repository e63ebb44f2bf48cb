/* Small helpers shared by the benchmark parts of the tools (header only). */
#ifndef REISSNER_TOOLS_BENCH_UTIL_H
#define REISSNER_TOOLS_BENCH_UTIL_H
#include <time.h>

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
#endif

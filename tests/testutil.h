/* Shared helpers for the Check test suite.  Every test file tests/test_NAME.c defines
 * `Suite *NAME_suite(void);` and is picked up by the Makefile automatically. */
#ifndef REISSNER_TESTUTIL_H
#define REISSNER_TESTUTIL_H
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include "reissner/scene.h"

/* Assert |a - b| <= tol, printing both values and the tolerance on failure. */
#define ck_assert_close(a, b, tol)                                                          \
    do {                                                                                    \
        double ca_a_ = (double)(a), ca_b_ = (double)(b), ca_t_ = (double)(tol);             \
        ck_assert_msg(fabs(ca_a_ - ca_b_) <= ca_t_ && isfinite(ca_a_) && isfinite(ca_b_),   \
                      "%s = %.17g, %s = %.17g, |diff| = %.3g > tol %.3g", #a, ca_a_, #b,    \
                      ca_b_, fabs(ca_a_ - ca_b_), ca_t_);                                   \
    } while (0)

/* Assert |a - b| <= rtol * max(|a|, |b|, floor). */
#define ck_assert_rel(a, b, rtol, floor_)                                                   \
    do {                                                                                    \
        double cr_a_ = (double)(a), cr_b_ = (double)(b);                                    \
        double cr_s_ = fmax(fmax(fabs(cr_a_), fabs(cr_b_)), (double)(floor_));              \
        ck_assert_msg(fabs(cr_a_ - cr_b_) <= (rtol) * cr_s_ && isfinite(cr_a_) &&           \
                          isfinite(cr_b_),                                                  \
                      "%s = %.17g, %s = %.17g, rel diff = %.3g > rtol %.3g", #a, cr_a_, #b, \
                      cr_b_, fabs(cr_a_ - cr_b_) / cr_s_, (double)(rtol));                  \
    } while (0)

/* Deterministic uniform random numbers in [lo, hi) (xorshift64*), independent of libc. */
static inline double tu_rand(unsigned long long *s, double lo, double hi)
{
    unsigned long long x = *s;
    x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
    *s = x;
    return lo + (hi - lo) * ((double)((x * 2685821657736338717ULL) >> 11) / 9007199254740992.0);
}

/* Non-zero when the tests print their measured figures (REISSNER_VERBOSE=1); TU_REPORT prints
 * then. */
static inline int tu_verbose(void)
{
    const char *v = getenv("REISSNER_VERBOSE");
    return v && *v && *v != '0';
}
#define TU_REPORT(...)                                                                          \
    do {                                                                                        \
        if (tu_verbose()) fprintf(stderr, __VA_ARGS__);                                         \
    } while (0)

/* Set one scene key, failing the test with the library's message if it is refused. */
static inline void tu_set(reissner_scene *s, const char *k, const char *v)
{
    char err[REISSNER_ERRLEN];
    ck_assert_msg(reissner_scene_set(s, k, v, err) == REISSNER_OK, "%s = %s: %s", k, v, err);
}

/* Non-zero for the long runs of make check-long (REISSNER_LONG=1). */
static inline int tu_long(void)
{
    const char *v = getenv("REISSNER_LONG");
    return v && *v && *v != '0';
}

/* Non-zero when the suite runs in its reduced form (valgrind, REISSNER_QUICK=1). */
static inline int tu_quick(void)
{
    const char *q = getenv("REISSNER_QUICK");
    return q && *q && *q != '0';
}
#endif

/* The real-time promise of reissner_synth_process, checked: no heap call while it runs, at any
 * preset, order and evaluation strategy.
 *
 * The allocator is interposed in this executable itself: malloc, calloc, realloc, free, memalign,
 * posix_memalign, aligned_alloc, valloc and pvalloc are defined here and forward to glibc's
 * __libc_* entry points.  Symbols of the executable take precedence over libc's for every shared
 * library too, so libfftw3's own calls (it imports memalign) are seen — which `-Wl,--wrap` would
 * not see.  Counting is switched on only around reissner_synth_process (thread-local flag).
 *
 * A separate executable (build/tests/noalloc), not a suite of run_tests: an interposed allocator
 * cannot coexist with AddressSanitizer's or valgrind's, which replace the same symbols; make
 * check runs it except under SAN=1 (make sanitize) and valgrind. */
#include <check.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "reissner/reissner.h"

extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t m);
extern void *__libc_realloc(void *p, size_t n);
extern void __libc_free(void *p);
extern void *__libc_memalign(size_t a, size_t n);

static __thread int counting;
static __thread unsigned long heap_calls;

void *malloc(size_t n)
{
    heap_calls += counting;
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t m)
{
    heap_calls += counting;
    return __libc_calloc(n, m);
}
void *realloc(void *p, size_t n)
{
    heap_calls += counting;
    return __libc_realloc(p, n);
}
void free(void *p)
{
    heap_calls += counting && p;
    __libc_free(p);
}
void *memalign(size_t a, size_t n)
{
    heap_calls += counting;
    return __libc_memalign(a, n);
}
void *aligned_alloc(size_t a, size_t n)
{
    heap_calls += counting;
    return __libc_memalign(a, n);
}
int posix_memalign(void **p, size_t a, size_t n)
{
    heap_calls += counting;
    void *q = __libc_memalign(a, n);
    if (!q) return ENOMEM;
    *p = q;
    return 0;
}
void *valloc(size_t n)
{
    heap_calls += counting;
    return __libc_memalign(4096, n);
}
void *pvalloc(size_t n)
{
    heap_calls += counting;
    return __libc_memalign(4096, (n + 4095) & ~(size_t)4095);
}

/* The interposer itself counts: an allocation inside the counted window is seen. */
START_TEST(interposer_counts)
{
    counting = 1;
    heap_calls = 0;
    /* through volatile pointers, so that the compiler cannot elide the pair */
    void *(*volatile m)(size_t) = malloc;
    void (*volatile f)(void *) = free;
    void *p = m(32), *q = NULL;
    int r = posix_memalign(&q, 64, 128);
    f(p);
    f(q);
    counting = 0;
    ck_assert_int_eq(r, 0);
    ck_assert_uint_eq(heap_calls, 4);
}
END_TEST

#define BLOCK 64

/* synth.source_interval of the runs ("0": the plan's choice) */
static const char *interval = "0";
/* synth.series of the runs */
static const char *series = "truncated";
/* excite.direction of the runs (NULL: the preset's) */
static const char *direction = NULL;

/* Heap calls of reissner_synth_process over `blocks` blocks of the scene's strike (and the
 * ring-out after it), for one preset, order, strategy and mode cap; -1 if the scene is refused
 * (a strategy the scene cannot take). */
static long process_heap_calls(const char *preset, int order, const char *strategy, int modes,
                               int blocks, char *what, size_t nwhat)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN], v[32];
    ck_assert_int_eq(reissner_scene_preset(&s, preset, err), 0);
    snprintf(v, sizeof v, "%d", order);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.order", v, err), 0);
    snprintf(v, sizeof v, "%d", modes);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.modes", v, err), 0);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.strategy", strategy, err), 0);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.source_interval", interval, err), 0);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.series", series, err), 0);
    if (direction) ck_assert_int_eq(reissner_scene_set(&s, "excite.direction", direction, err), 0);
    reissner_model *m;
    reissner_synth *sy;
    snprintf(what, nwhat, "%s order %d strategy %s modes %d source_interval %s series %s%s%s",
             preset, order, strategy, modes, interval, series, direction ? " direction " : "",
             direction ? direction : "");
    if (reissner_model_create(&s, &m, err) != REISSNER_OK) return -1;
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s: %s", what, err);
    const int no = reissner_model_n_outputs(m);
    double in[BLOCK], buf[REISSNER_MAX_OUTPUTS][BLOCK], *out[REISSNER_MAX_OUTPUTS];
    for (int o = 0; o < no; o++) out[o] = buf[o];
    unsigned long calls = 0;
    for (int b = 0; b < blocks; b++) {
        reissner_scene_excitation(reissner_model_scene(m), reissner_model_sample_rate(m),
                                  (size_t)b * BLOCK, BLOCK, in);
        heap_calls = 0;
        counting = 1;
        reissner_status st = reissner_synth_process(sy, in, out, BLOCK);
        counting = 0;
        calls += heap_calls;
        ck_assert_msg(st == REISSNER_OK, "%s: process returned %d", what, st);
    }
    reissner_synth_free(sy);
    reissner_model_free(m);
    return (long)calls;
}

/* Every preset at orders 1-3 with every strategy it accepts, at a mode cap of 16 and with the
 * full mode set: not one heap call inside process. */
START_TEST(process_never_allocates)
{
    static const char *const strategies[] = {"auto", "quadrature", "fft", "tensor"};
    const char *const *presets = reissner_preset_names();
    int runs = 0, failures = 0;
    char what[160];
    for (int p = 0; presets[p]; p++)
        for (int order = 1; order <= 3; order++)
            for (int si = 0; si < 4; si++)
                for (int full = 0; full <= 1; full++) {
                    /* the full mode set at order 3 with Gauss-Legendre quadrature takes seconds
                     * per block: its allocations are the same code path as at a cap of 16 */
                    if (full && order == 3 && si == 1) continue;
                    long c = process_heap_calls(presets[p], order, strategies[si],
                                                full ? 0 : 16, full ? 3 : 6, what, sizeof what);
                    if (c < 0) continue;
                    runs++;
                    if (c > 0) {
                        failures++;
                        fprintf(stderr, "noalloc: %s: %ld heap calls in process\n", what, c);
                    }
                }
    /* the renormalised series (every order: MATH §10): the strike (the coupling every 8 samples:
     * D22) and the ring-out (every 256: D21), 24 blocks of 64 samples; a cap of 16 modes keeps
     * the plan's Γ cheap (the process path is the same at any count) */
    series = "renormalised";
    for (int p = 0; presets[p]; p++)
        for (int order = 1; order <= 3; order++) { /* orders 2, 3: the runtime's resonators glide */
            long c = process_heap_calls(presets[p], order, "auto", 16, 24, what, sizeof what);
            ck_assert_msg(c >= 0, "%s: refused", what);
            runs++;
            if (c > 0) {
                failures++;
                fprintf(stderr, "noalloc: %s: %ld heap calls in process\n", what, c);
            }
        }
    /* a strike out of the principal plane: the b2/b3 pairs turn at every update (MATH D28) */
    direction = "0 1 1";
    for (int order = 1; order <= 2; order++) {
        long c = process_heap_calls(presets[0], order, "auto", 8, 24, what, sizeof what);
        ck_assert_msg(c >= 0, "%s: refused", what);
        runs++;
        if (c > 0) {
            failures++;
            fprintf(stderr, "noalloc: %s: %ld heap calls in process\n", what, c);
        }
    }
    direction = NULL;
    series = "truncated";
    fprintf(stderr, "noalloc: %d configurations, %d with heap calls in process\n", runs,
            failures);
    ck_assert_int_gt(runs, 60);
    ck_assert_int_eq(failures, 0);
}
END_TEST

/* The cubic chunks at explicit intervals (D12): the strike's FOH replay, the switch and the
 * cubic steps, every preset at orders 2 and 3 with the default strategy. */
START_TEST(process_never_allocates_intervals)
{
    static const char *const intervals[] = {"1", "3", "16"};
    const char *const *presets = reissner_preset_names();
    int runs = 0, failures = 0;
    char what[160];
    for (int i = 0; i < 3; i++) {
        interval = intervals[i];
        for (int p = 0; presets[p]; p++)
            for (int order = 2; order <= 3; order++) {
                long c = process_heap_calls(presets[p], order, "auto", 16, 8, what, sizeof what);
                if (c < 0) continue;
                runs++;
                if (c > 0) {
                    failures++;
                    fprintf(stderr, "noalloc: %s: %ld heap calls in process\n", what, c);
                }
            }
    }
    interval = "0";
    ck_assert_int_gt(runs, 12);
    ck_assert_int_eq(failures, 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("noalloc");
    TCase *tc = tcase_create("process");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, interposer_counts);
    tcase_add_test(tc, process_never_allocates);
    tcase_add_test(tc, process_never_allocates_intervals);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

/* The FFTW planner lock (reissner_fftw_lock, common.h): analyzers (libreissner-analysis), synths
 * on the FFT strategy and uniform field grids (libreissner) created, used and freed in 4 threads
 * at once, 50 times each, give results bit-identical to the same work done in one thread.
 *
 * FFTW's planner is not thread-safe: without the lock, concurrent plan creation and destruction
 * corrupt FFTW's tables.  This test is not guaranteed to fail when the lock is missing (a race
 * need not happen); with reissner_fftw_lock made a no-op it crashed (heap corruption, SIGSEGV,
 * SIGFPE), failed to plan or hung (the tcase timeout) in 30 of 30 runs on a 2-core machine, but
 * fewer or slower cores may see none.  Its value is also under the sanitizers (make sanitize:
 * ASan catches the use-after-free or double free an unlocked planner produces) and as a check that
 * planning from several threads gives the single-threaded arithmetic (FFTW_ESTIMATE plans are
 * deterministic). */
#include <pthread.h>
#include <stdint.h>
#include <string.h>
#include "testutil.h"
#include "fieldgrid.h"
#include "reissner/partials.h"
#include "reissner/scene.h"
#include "reissner/synth.h"

enum { NTHREADS = 4, NITER = 50, NSIG = 4096, NSYNTH = 64 };

static double signal_[NSIG];
static reissner_model *model_; /* shared, read-only: one plan, synths created from it in threads */
static double modal_x[256];    /* a fixed modal vector for the grids' fields */

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

/* One piece of work, the same whatever thread runs it: iteration i creates an analyzer (window
 * 64 · 2^(i mod 5)), takes one spectrum and frees it; creates a uniform grid (a size depending on
 * i), evaluates the fields of modal_x and frees it; every fifth iteration also creates a synth
 * (FFT strategy: it plans its own uniform grid), renders NSYNTH samples and frees it.  Returns a
 * hash of every number computed, 0 on a failure (err says which). */
static uint64_t work(int i, char *err)
{
    uint64_t h = 1469598103934665603ull;
    /* analyzer */
    reissner_partials_config c;
    reissner_partials_config_default(&c, 48000.0);
    c.window = (size_t)64 << (i % 5);
    reissner_analyzer *an;
    if (reissner_analyzer_create(&c, &an, err)) return 0;
    double mag[1024 / 2 + 1];
    size_t start = (size_t)(i % 7) * 64;
    reissner_status st = reissner_partials_spectrum(an, signal_, NSIG, start, mag, err);
    reissner_analyzer_free(an);
    if (st) return 0;
    h = fnv(h, mag, (c.window / 2 + 1) * sizeof(double));
    /* uniform grid */
    const reissner_modal *mb = reissner_model_modal(model_);
    int kmax = 0;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
    rs_grid g;
    if (rs_grid_init_uniform(&g, mb, rs_fft_size(kmax + 1 + 5 * (i % 9)), err)) return 0;
    double *amp = calloc(6 * g.K1, sizeof(double));
    double *fld = calloc(5 * 6 * (size_t)g.np, sizeof(double));
    if (amp && fld) {
        rs_grid_amp(&g, mb, modal_x, amp);
        rs_grid_fields(&g, amp, NULL, NULL, fld);
        h = fnv(h, fld, 5 * 6 * (size_t)g.np * sizeof(double));
    }
    int ok = amp && fld;
    free(amp);
    free(fld);
    rs_grid_free(&g);
    if (!ok) return snprintf(err, REISSNER_ERRLEN, "out of memory"), 0;
    /* synth */
    if (i % 5 == 0) {
        reissner_synth *s;
        if (reissner_synth_create(model_, &s, err)) return 0;
        double in[NSYNTH], y[NSYNTH];
        double *out[1] = {y};
        reissner_scene_excitation(reissner_model_scene(model_), reissner_model_sample_rate(model_),
                                  0, NSYNTH, in);
        st = reissner_synth_process(s, in, out, NSYNTH);
        reissner_synth_free(s);
        if (st) return snprintf(err, REISSNER_ERRLEN, "synth_process: status %d", (int)st), 0;
        h = fnv(h, y, sizeof y);
    }
    return h ? h : 1;
}

static uint64_t expected[NITER];
static int niter_; /* NITER, or 10 under valgrind (REISSNER_QUICK) */

typedef struct {
    int t;
    uint64_t got[NITER];
    char err[REISSNER_ERRLEN];
} job;

static void *run(void *arg)
{
    job *jb = arg;
    /* each thread walks the iterations from its own offset: different sizes planned at once */
    for (int n = 0; n < niter_; n++) {
        int i = (n + jb->t * 13) % niter_;
        jb->got[i] = work(i, jb->err);
        if (!jb->got[i]) break;
    }
    return NULL;
}

START_TEST(concurrent_plans)
{
    char err[REISSNER_ERRLEN];
    unsigned long long seed = 2024;
    for (int n = 0; n < NSIG; n++)
        signal_[n] = 0.5 * cos(0.0731 * n) + 0.25 * sin(0.41 * n + 1) + tu_rand(&seed, -1e-3, 1e-3);
    reissner_scene s;
    reissner_scene_default(&s);
    const char *kv[][2] = {{"string.twist", "free"}, {"synth.strategy", "fft"},
                           {"synth.order", "2"},     {"synth.modes", "8"},
                           {"listen.quantity", "support.f2"}, {"listen.position", "0"}};
    for (size_t k = 0; k < sizeof kv / sizeof kv[0]; k++)
        ck_assert_msg(reissner_scene_set(&s, kv[k][0], kv[k][1], err) == 0, "%s = %s: %s",
                      kv[k][0], kv[k][1], err);
    ck_assert_msg(reissner_model_create(&s, &model_, err) == 0, "%s", err);
    ck_assert_int_eq(reissner_model_n_outputs(model_), 1);
    const reissner_modal *mb = reissner_model_modal(model_);
    ck_assert(mb->n <= (int)(sizeof modal_x / sizeof modal_x[0]));
    for (int j = 0; j < mb->n; j++) modal_x[j] = tu_rand(&seed, -1e-3, 1e-3) / (1 + mb->modes[j].k);

    niter_ = tu_quick() ? 10 : NITER;
    for (int i = 0; i < niter_; i++) {
        expected[i] = work(i, err);
        ck_assert_msg(expected[i] != 0, "single-threaded iteration %d: %s", i, err);
    }

    static job jobs[NTHREADS];
    pthread_t th[NTHREADS];
    for (int t = 0; t < NTHREADS; t++) {
        memset(&jobs[t], 0, sizeof jobs[t]);
        jobs[t].t = t;
        ck_assert_int_eq(pthread_create(&th[t], NULL, run, &jobs[t]), 0);
    }
    for (int t = 0; t < NTHREADS; t++) ck_assert_int_eq(pthread_join(th[t], NULL), 0);
    for (int t = 0; t < NTHREADS; t++)
        for (int i = 0; i < niter_; i++)
            ck_assert_msg(jobs[t].got[i] == expected[i],
                          "thread %d, iteration %d: %s (hash %016llx, single-threaded %016llx)", t,
                          i, jobs[t].got[i] ? "a result differs" : jobs[t].err,
                          (unsigned long long)jobs[t].got[i], (unsigned long long)expected[i]);
    reissner_model_free(model_);
    model_ = NULL;
}
END_TEST

Suite *fftwlock_suite(void)
{
    Suite *s = suite_create("fftwlock");
    TCase *tc = tcase_create("concurrent");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, concurrent_plans);
    suite_add_tcase(s, tc);
    return s;
}

/* The extremes (issue #9): one axis at a time from the default scene (steel-e2), then corner
 * combinations.  Every case states what must happen:
 *   OK    the model plans, the run gives finite output, no fault, and a bounded peak;
 *   WARN  as OK, and the convergence warning fires (reissner_synth_status.kc_warnings > 0);
 *   ERR   planning fails with a status and a message that names the offending key (`msg`);
 *   FAULT the run resets itself (faults > 0) and still emits only finite values;
 *   SPIN  as OK, and the rigid-spin report fires (twist free, a torque about e1 turning the
 *         whole string past 1 rad: reissner_synth_status.spin_warnings > 0).
 * On every run, outputs and the modal states of orders 1..N (reissner_synth_get_state) must be
 * finite and never subnormal.  `make check` runs the cases marked Q (quick); `make check-long`
 * (REISSNER_LONG=1) runs all of them.  REISSNER_VERBOSE=1 prints one line per case: the table of
 * the README's "Accepted parameter envelope" section comes from it. */
#include <string.h>
#include <time.h>
#include "testutil.h"
#include "reissner/scene.h"
#include "reissner/synth.h"

enum { OK, WARN, ERR, FAULT, SPIN };
enum { LONG = 0, Q = 1 };

typedef struct {
    const char *name;
    const char *kv[14]; /* "section.key=value", NULL-terminated, applied to the default scene */
    double dur;         /* seconds of sound (0: 0.05 s) */
    int expect;
    const char *msg;    /* ERR: substring the message must contain */
    int quick;          /* Q: part of make check; LONG: make check-long only */
} xcase;

static int long_run(void)
{
    const char *v = getenv("REISSNER_LONG");
    return v && *v && *v != '0';
}

/* small planning sets for the slow orders */
#define O2 "synth.order=2", "synth.modes=4"
#define O3 "synth.order=3", "synth.modes=3"
#define UNDAMPED "loss.sigma0=0", "loss.sigma1=0"
#define TORQUE "excite.type=torque", "excite.direction=1 0 0", "listen.position=0.3", \
               "listen.quantity=a1"

static const xcase CASES[] = {
    /* --- one axis at a time ------------------------------------------------------------ */
    {"default", {NULL}, 0.2, OK, NULL, Q},
    /* materials (E, G, density; tension kept where the yield allows it) */
    {"rubber", {"string.density=1100", "string.young=1e7", "string.shear=3.4e6",
                "string.yield=1.5e7", "string.tension=1"}, 0, WARN, NULL, Q},
    {"nylon", {"string.density=1140", "string.young=4e9", "string.shear=0",
               "string.poisson=0.4", "string.yield=3e8"}, 0, OK, NULL, Q},
    {"aluminium", {"string.density=2700", "string.young=6.9e10", "string.shear=2.6e10",
                   "string.yield=2.7e8", "string.tension=50"}, 0, OK, NULL, Q},
    {"tungsten", {"string.density=19300", "string.young=4.11e11", "string.shear=1.61e11",
                  "string.yield=1.5e9"}, 0, OK, NULL, Q},
    {"rubber at 70 N (beyond its yield)", {"string.density=1100", "string.young=1e7",
                                           "string.shear=3.4e6", "string.yield=1.5e7"},
     0, ERR, "string.tension", Q},
    /* radius */
    {"radius 1e-5, 70 N", {"string.radius=1e-5"}, 0, ERR, "string.tension", Q},
    {"radius 1e-5, 0.5 N", {"string.radius=1e-5", "string.tension=0.5"}, 0, WARN, NULL, Q},
    {"radius 1e-4", {"string.radius=1e-4", "string.tension=40"}, 0, OK, NULL, Q},
    {"radius 1e-2", {"string.radius=1e-2"}, 0, OK, NULL, Q},
    {"radius 1e-1", {"string.radius=1e-1"}, 0, OK, NULL, Q},
    /* length */
    {"length 1e-2", {"string.length=1e-2"}, 0, OK, NULL, Q},
    {"length 0.1", {"string.length=0.1"}, 0, OK, NULL, Q},
    {"length 3", {"string.length=3"}, 0, OK, NULL, Q},
    {"length 10", {"string.length=10"}, 0.1, OK, NULL, Q},
    /* tension */
    {"tension 0 (pure beam)", {"string.tension=0"}, 0, WARN, NULL, Q},
    {"tension 1e-6", {"string.tension=1e-6"}, 0, WARN, NULL, Q},
    {"steel-e4, tension 0", {"scene.preset=steel-e4", "string.tension=0"}, 0, WARN, NULL, Q},
    {"piano-c4, tension 0", {"scene.preset=piano-c4", "string.tension=0"}, 0, WARN, NULL, Q},
    {"nylon-g3, tension 0", {"scene.preset=nylon-g3", "string.tension=0"}, 0, WARN, NULL, Q},
    {"tension 0.99 yield*A", {"string.tension=1555"}, 0, OK, NULL, Q},
    {"tension 1.01 yield*A", {"string.tension=1587"}, 0, ERR, "yield", Q},
    {"tension, yield unchecked, pre-strain 0.2", {"string.yield=0", "string.tension=31415"},
     0, OK, NULL, Q},
    {"tension past pre-strain 0.2", {"string.yield=0", "string.tension=31500"}, 0, ERR,
     "pre-strain", Q},
    /* loss */
    {"undamped, order 1", {UNDAMPED}, 0.2, WARN, NULL, Q},
    {"light loss (T60 1000 s / 100 s)", {"loss.t60_low=1000", "loss.t60_high=100"}, 0, WARN, NULL,
     Q},
    {"heavy loss (T60 1 ms)", {"loss.t60_low=1e-3", "loss.t60_high=1e-3"}, 0, OK, NULL, Q},
    {"overdamped (sigma0 1e9)", {"loss.sigma0=1e9"}, 0, OK, NULL, Q},
    {"overdamped (sigma1 1)", {"loss.sigma1=1"}, 0, OK, NULL, Q},
    /* sample rate */
    {"fs 8 kHz", {"synth.sample_rate=8000"}, 0, OK, NULL, Q},
    {"fs 22.05 kHz", {"synth.sample_rate=22050"}, 0, OK, NULL, Q},
    {"fs 96 kHz", {"synth.sample_rate=96000"}, 0, OK, NULL, Q},
    {"fs 384 kHz", {"synth.sample_rate=384000"}, 0, OK, NULL, Q},
    {"fs 384 kHz, cutoff 150 kHz", {"synth.sample_rate=384000", "synth.cutoff=150000"}, 0, OK,
     NULL, Q},
    /* modes */
    {"modes 1", {"synth.modes=1"}, 0, OK, NULL, Q},
    {"modes 10", {"synth.modes=10"}, 0, OK, NULL, Q},
    {"modes 1000 (10 m thin slack string)", {"synth.modes=1000", "string.length=10",
                                             "string.radius=1.27e-4", "string.tension=10"},
     0.1, WARN, NULL, Q},
    /* input amplitude */
    {"amplitude 1e-12 N", {"excite.amplitude=1e-12"}, 0, OK, NULL, Q},
    {"amplitude 1e-6 N", {"excite.amplitude=1e-6"}, 0, OK, NULL, Q},
    {"amplitude 3 N", {"excite.amplitude=3"}, 0, WARN, NULL, Q},
    {"amplitude 1e4 N", {"excite.amplitude=1e4"}, 0, WARN, NULL, Q},
    {"amplitude 1e6 N, .acc output", {"excite.amplitude=1e6", "listen.position=0.3",
                                      "listen.quantity=b2.acc"}, 0, WARN, NULL, Q},
    /* twist BCs */
    {"twist fixed", {"string.twist=fixed"}, 0, OK, NULL, Q},
    {"twist free, torque 1e-6 N m", {TORQUE, "excite.amplitude=1e-6"}, 0, OK, NULL, Q},
    {"twist fixed, torque 1e-6 N m", {TORQUE, "excite.amplitude=1e-6", "string.twist=fixed"},
     0, OK, NULL, Q},
    {"twist free, torque 0.3 N m (rigid spin)", {TORQUE}, 0, SPIN, NULL, Q},
    {"twist free, torque 0.3 N m, undamped", {TORQUE, UNDAMPED}, 0.2, SPIN, NULL, Q},
    {"twist free, torque 0.3 N m, order 2", {O2, TORQUE}, 0.01, SPIN, NULL, Q},
    {"twist fixed, torque 0.3 N m", {TORQUE, "string.twist=fixed"}, 0, OK, NULL, Q},
    /* orders */
    {"order 2", {O2}, 0.01, OK, NULL, Q},
    {"order 3", {O3}, 0.01, OK, NULL, Q},
    {"order 2, default modes", {"synth.order=2"}, 0.2, OK, NULL, LONG},
    {"order 3, default modes", {"synth.order=3"}, 0.1, OK, NULL, LONG},
    {"order 3, default modes, undamped", {"synth.order=3", UNDAMPED}, 0.05, WARN, NULL, LONG},
    {"order 3, default modes, 1e4 N", {"synth.order=3", "excite.amplitude=1e4"}, 0.05, WARN,
     NULL, LONG},
    {"order 2, default modes, twist fixed, fs 96 kHz", {"synth.order=2", "string.twist=fixed",
                                                        "synth.sample_rate=96000"}, 0.05, OK,
     NULL, LONG},
    {"order 1, 10 min decay at 8 kHz", {"synth.sample_rate=8000"}, 600, OK, NULL, LONG},
    {"order 2, 60 s decay at 8 kHz, T60 0.5 s", {O2, "synth.sample_rate=8000",
                                                 "loss.t60_low=0.5", "loss.t60_high=0.5"}, 60, OK,
     NULL, LONG},

    /* --- corners --------------------------------------------------------------------- */
    {"rubber bar preset, order 2", {"scene.preset=rubber-bar", O2}, 0.01, OK, NULL, Q},
    {"tungsten wire r 1e-5, l 1e-2, 0.95 yield", {"string.density=19300", "string.young=4.11e11",
                                                 "string.shear=1.61e11", "string.yield=1.5e9",
                                                 "string.radius=1e-5", "string.length=1e-2",
                                                 "string.tension=0.4477"}, 0, OK, NULL, Q},
    {"stub r 0.1, l 0.01 (radius > length)", {"string.radius=0.1", "string.length=0.01"}, 0, OK,
     NULL, Q},
    {"stub at 384 kHz", {"string.radius=0.1", "string.length=0.01", "synth.sample_rate=384000"},
     0, OK, NULL, Q},
    {"10 m, r 1e-5, 1 mN, 1000 modes, 8 kHz", {"string.length=10", "string.radius=1e-5",
                                               "string.tension=1e-3", "synth.modes=1000",
                                               "synth.sample_rate=8000"}, 0.2, WARN, NULL, Q},
    {"10 m rubber, tension 0", {"scene.preset=rubber-bar", "string.length=10"}, 0.1, OK, NULL,
     Q},
    {"beam at 8 kHz, modes 1", {"string.tension=0", "synth.sample_rate=8000", "synth.modes=1"},
     0, WARN, NULL, Q},
    {"undamped, order 3 (must warn)", {O3, UNDAMPED}, 0.01, WARN, NULL, Q},
    {"undamped, order 2", {O2, UNDAMPED}, 0.01, WARN, NULL, Q},
    {"overdamped, order 2", {O2, "loss.sigma0=1e9"}, 0.01, OK, NULL, Q},
    {"order 3, 1e-12 N", {O3, "excite.amplitude=1e-12"}, 0.01, OK, NULL, Q},
    {"order 3, 1e4 N (far past the domain)", {O3, "excite.amplitude=1e4"}, 0.01, WARN, NULL, Q},
    {"order 2, 1e6 N, support", {O2, "excite.amplitude=1e6"}, 0.01, WARN, NULL, Q},
    {"order 2, fs 8 kHz", {O2, "synth.sample_rate=8000"}, 0.02, OK, NULL, Q},
    {"order 2, fs 384 kHz", {O2, "synth.sample_rate=384000"}, 0.05, OK, NULL, LONG},
    {"order 2, twist fixed, torque", {O2, TORQUE, "excite.amplitude=1e-6", "string.twist=fixed"},
     0.01, OK, NULL, Q},
    {"order 2, follower, width 0.2", {O2, "excite.frame=follower", "excite.width=0.2"}, 0.01, OK,
     NULL, Q},
    {"order 3, beam (tension 0)", {O3, "string.tension=0"}, 0.01, WARN, NULL, Q},
    {"order 3, rubber bar", {"scene.preset=rubber-bar", O3}, 0.5, OK, NULL, LONG},
    {"order 3, tungsten near yield", {O3, "string.density=19300", "string.young=4.11e11",
                                      "string.shear=1.61e11", "string.yield=1.5e9",
                                      "string.tension=1100"}, 0.5, OK, NULL, LONG},
    {"nylon at 0.95 yield, fs 384 kHz", {"scene.preset=nylon-g3", "string.tension=58.2",
                                        "synth.sample_rate=384000"}, 0, OK, NULL, Q},
    {"steel-e4, 384 kHz, 1000 modes cap", {"scene.preset=steel-e4", "synth.sample_rate=384000",
                                          "synth.cutoff=150000", "synth.modes=1000"}, 0.05, OK,
     NULL, Q},
    {"piano-c4, twist fixed, undamped torque", {"scene.preset=piano-c4", TORQUE,
                                                "excite.amplitude=1e-6", "string.twist=fixed",
                                                UNDAMPED}, 0, OK, NULL, Q},
    {"steel-bar, 1e6 N, .acc at 384 kHz", {"scene.preset=steel-bar", "excite.amplitude=1e6",
                                           "synth.sample_rate=384000", "listen.position=0.4",
                                           "listen.quantity=b2.acc"}, 0, WARN, NULL, Q},
    {"all families, every output", {"synth.families=all", "excite.direction=1 1 1",
                                    "listen.position=0.3",
                                    "listen.quantity=a1 a2 a3 b1 b2 b3 x1 x2 x3 support.f1 "
                                    "support.f2 support.f3 support.m1 support.m2 support.m3 "
                                    "b2.acc"}, 0, OK, NULL, Q},
    {"order 2, all families, every output", {O2, "synth.families=all", "excite.direction=1 1 1",
                                             "listen.position=0.3",
                                             "listen.quantity=a1 a2.vel a3.acc b1 b2 b3 x1 x2 "
                                             "x3 support.f1 support.f2 support.m1 support.m3"},
     0.01, OK, NULL, Q},
};
#define NCASES ((int)(sizeof CASES / sizeof CASES[0]))

typedef struct {
    reissner_status st;
    char err[REISSNER_ERRLEN];
    double peak, kc_max, seconds;
    unsigned long faults, kc_warnings, spin_warnings;
    double spin_max;
    size_t nonfinite, subnormal, state_bad;
    int modes, order;
} xresult;

/* Plan and run one case; every output and (per block) every state of every order is checked. */
static void run_case(const xcase *c, xresult *r)
{
    memset(r, 0, sizeof *r);
    reissner_scene sc;
    reissner_scene_default(&sc);
    for (int i = 0; c->kv[i]; i++) {
        char key[64];
        const char *eq = strchr(c->kv[i], '=');
        ck_assert_ptr_nonnull(eq);
        memcpy(key, c->kv[i], (size_t)(eq - c->kv[i]));
        key[eq - c->kv[i]] = 0;
        ck_assert_msg(reissner_scene_set(&sc, key, eq + 1, r->err) == REISSNER_OK, "%s: %s: %s",
                      c->name, c->kv[i], r->err);
    }
    clock_t t0 = clock();
    reissner_model *m = NULL;
    reissner_synth *s = NULL;
    r->st = reissner_model_create(&sc, &m, r->err);
    if (r->st == REISSNER_OK) r->st = reissner_synth_create(m, &s, r->err);
    if (r->st != REISSNER_OK) {
        reissner_model_free(m);
        return;
    }
    const reissner_scene *ms = reissner_model_scene(m);
    const double fs = reissner_model_sample_rate(m);
    const int nout = reissner_model_n_outputs(m), nm = reissner_model_modal(m)->n;
    r->modes = reissner_model_modal(m)->n_dynamic;
    r->order = ms->order;
    enum { B = 256 };
    double in[B], *out[REISSNER_MAX_OUTPUTS];
    double *buf = calloc((size_t)nout * B, sizeof *buf);
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    ck_assert(buf && eta && etad);
    for (int o = 0; o < nout; o++) out[o] = buf + (size_t)o * B;
    size_t total = (size_t)ceil((c->dur > 0 ? c->dur : 0.05) * fs);
    for (size_t pos = 0; pos < total; pos += B) {
        size_t n = total - pos < B ? total - pos : B;
        reissner_scene_excitation(ms, fs, pos, n, in);
        reissner_synth_process(s, in, out, n);
        for (int o = 0; o < nout; o++)
            for (size_t i = 0; i < n; i++) {
                double y = out[o][i];
                if (!isfinite(y)) r->nonfinite++;
                else if (fpclassify(y) == FP_SUBNORMAL) r->subnormal++;
                else if (fabs(y) > r->peak) r->peak = fabs(y);
            }
        for (int k = 1; k <= ms->order; k++) {
            ck_assert_int_eq(reissner_synth_get_state(s, k, eta, etad), REISSNER_OK);
            for (int j = 0; j < nm; j++)
                if (!isfinite(eta[j]) || !isfinite(etad[j]) ||
                    fpclassify(eta[j]) == FP_SUBNORMAL || fpclassify(etad[j]) == FP_SUBNORMAL)
                    r->state_bad++;
        }
    }
    reissner_synth_status ss;
    reissner_synth_get_status(s, &ss);
    r->faults = ss.faults;
    r->kc_warnings = ss.kc_warnings;
    r->kc_max = ss.kc_ratio_max;
    r->spin_warnings = ss.spin_warnings;
    r->spin_max = ss.spin_max;
    r->seconds = (double)(clock() - t0) / CLOCKS_PER_SEC;
    free(buf);
    free(eta);
    free(etad);
    reissner_synth_free(s);
    reissner_model_free(m);
}

static const char *const EXPECT_NAME[] = {"ok", "warn", "error", "fault", "spin"};

START_TEST(extremes_table)
{
    const int all = long_run();
    int ran = 0, failed = 0;
    char first[2 * REISSNER_ERRLEN] = "";
/* record a failed expectation, print it, and go on to the next case */
#define CHECK(cond, ...)                                                                      \
    if (!(cond)) {                                                                            \
        char m_[2 * REISSNER_ERRLEN];                                                         \
        snprintf(m_, sizeof m_, __VA_ARGS__);                                                 \
        fprintf(stderr, "extremes: FAILED %s\n", m_);                                         \
        if (!failed++) snprintf(first, sizeof first, "%s", m_);                               \
        continue;                                                                             \
    }
    for (int k = 0; k < NCASES; k++) {
        const xcase *c = &CASES[k];
        if (!all && c->quick != Q) continue;
        if (tu_quick() && c->quick == Q && c->kv[0] && !strncmp(c->kv[0], "synth.order", 11))
            continue; /* valgrind: orders >= 2 are covered by test_volterra's quick cases */
        xresult r;
        run_case(c, &r);
        ran++;
        if (tu_verbose())
            fprintf(stderr,
                    "extremes: %-44s %-5s st %2d modes %4d peak %-10.3g kc %-9.3g warn %3lu "
                    "spin %-8.3g faults %lu  %.2f s%s%s\n",
                    c->name, EXPECT_NAME[c->expect], (int)r.st, r.modes, r.peak, r.kc_max,
                    r.kc_warnings, r.spin_max, r.faults, r.seconds, r.st ? "  | " : "",
                    r.st ? r.err : "");
        if (c->expect == ERR) {
            CHECK(r.st != REISSNER_OK, "%s: expected an error, planning succeeded",
                          c->name);
            CHECK(strstr(r.err, c->msg) != NULL, "%s: message '%s' does not name '%s'",
                          c->name, r.err, c->msg);
            continue;
        }
        CHECK(r.st == REISSNER_OK, "%s: planning failed: %s", c->name, r.err);
        CHECK(r.nonfinite == 0, "%s: %zu non-finite output samples", c->name,
                      r.nonfinite);
        CHECK(r.subnormal == 0, "%s: %zu subnormal output samples", c->name, r.subnormal);
        CHECK(r.state_bad == 0, "%s: %zu non-finite or subnormal state entries", c->name,
                      r.state_bad);
        if (c->expect == FAULT) {
            CHECK(r.faults > 0, "%s: expected a fault", c->name);
            continue;
        }
        CHECK(r.faults == 0, "%s: %lu faults", c->name, r.faults);
        CHECK(r.peak < 1e30, "%s: peak %g", c->name, r.peak);
        if (c->expect == SPIN) {
            CHECK(r.spin_warnings > 0, "%s: no rigid-spin report (spin max %g rad)", c->name,
                  r.spin_max);
            continue;
        }
        CHECK(r.spin_warnings == 0, "%s: unexpected rigid-spin report (%g rad)", c->name,
              r.spin_max);
        if (c->expect == WARN) {
            CHECK(r.kc_warnings > 0, "%s: no convergence warning (kc max %g)", c->name,
                          r.kc_max);
        } else {
            CHECK(r.kc_warnings == 0, "%s: unexpected convergence warning (kc max %g)",
                          c->name, r.kc_max);
        }
    }
    ck_assert(ran > 0);
    ck_assert_msg(failed == 0, "%d of %d cases failed; the first: %s", failed, ran, first);
}
END_TEST

Suite *extremes_suite(void)
{
    Suite *s = suite_create("extremes");
    TCase *tc = tcase_create("table");
    tcase_set_timeout(tc, long_run() ? 3600 : 120);
    tcase_add_test(tc, extremes_table);
    suite_add_tcase(s, tc);
    return s;
}

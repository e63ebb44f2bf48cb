/* Tests of the order-1 synth (MATH §4–§7; D8 resonator bank in libreissner/src/synth.c).
 *
 * Every test compares with a truth computed independently of synth.c:
 *  - closed-form convolution of a held (ZOH/FOH) input with the analytic damped-sinusoid impulse
 *    response, with ω from the closed-form blocks (reissner_block_omegas), σ = σ0 + σ1 ω² from the
 *    literal loss values, and mass-normalised mode shapes solved here from the 2x2 block (D6);
 *  - least-squares fits of the free response (two-pole recursion) against σ_j and ω_d;
 *  - linearity, time invariance, reciprocity (Maxwell–Betti), energy balance, sample-rate
 *    independence: identities that hold for the exact discretisation whatever its coefficients;
 *  - statics: the lever rule for the support force, exact in the linear model (see the test).
 * Each tolerance states where it comes from. */
#include <complex.h>
#include <float.h>
#include <string.h>
#include "testutil.h"
#include "reissner/beam.h"
#include "reissner/modal.h"
#include "reissner/scene.h"
#include "reissner/synth.h"

#define PI_D 3.14159265358979323846

#define REPORT TU_REPORT

/* ------------------------------------------------------------------------------------------ */
/* Scene and rig helpers                                                                        */

static void sset(reissner_scene *s, const char *key, const char *value)
{
    char err[REISSNER_ERRLEN];
    ck_assert_msg(reissner_scene_set(s, key, value, err) == REISSNER_OK, "%s = %s: %s", key,
                  value, err);
}

static void sset_d(reissner_scene *s, const char *key, double v)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g", v);
    sset(s, key, buf);
}

/* Default string (steel-e2) driven by an external signal. */
static reissner_scene scene_base(void)
{
    reissner_scene s;
    reissner_scene_default(&s);
    sset(&s, "excite.kind", "signal");
    return s;
}

static void listen(reissner_scene *s, const char *positions, const char *quantities)
{
    sset(s, "listen.position", positions);
    sset(s, "listen.quantity", quantities);
}

typedef struct {
    reissner_model *m;
    reissner_synth *s;
    int nout;
    const reissner_modal *mb;
} rig;

static rig rig_make(const reissner_scene *sc)
{
    rig r;
    char err[REISSNER_ERRLEN];
    ck_assert_msg(reissner_model_create(sc, &r.m, err) == REISSNER_OK, "%s", err);
    ck_assert_msg(reissner_synth_create(r.m, &r.s, err) == REISSNER_OK, "%s", err);
    r.nout = reissner_model_n_outputs(r.m);
    r.mb = reissner_model_modal(r.m);
    return r;
}

static void rig_free(rig *r)
{
    reissner_synth_free(r->s);
    reissner_model_free(r->m);
}

static double **outs_alloc(int nout, size_t n)
{
    double **o = calloc((size_t)nout, sizeof *o);
    ck_assert_ptr_nonnull(o);
    for (int i = 0; i < nout; i++) {
        o[i] = calloc(n > 0 ? n : 1, sizeof(double));
        ck_assert_ptr_nonnull(o[i]);
    }
    return o;
}

static void outs_free(double **o, int nout)
{
    for (int i = 0; i < nout; i++) free(o[i]);
    free(o);
}

/* Run a fresh rig over in[0..n) (one call), outputs into a new buffer set. */
static double **render(const reissner_scene *sc, const double *in, size_t n)
{
    rig r = rig_make(sc);
    double **o = outs_alloc(r.nout, n);
    ck_assert_int_eq(reissner_synth_process(r.s, in, o, n), REISSNER_OK);
    rig_free(&r);
    return o;
}

static double maxabs(const double *x, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++) m = fmax(m, fabs(x[i]));
    return m;
}

/* The validated beam of a scene (reissner_beam_init, tested in test_modal). */
static reissner_beam scene_beam(const reissner_scene *sc)
{
    reissner_scene v = *sc;
    reissner_beam b;
    char err[REISSNER_ERRLEN];
    ck_assert_msg(reissner_scene_validate(&v, err) == REISSNER_OK, "%s", err);
    ck_assert_msg(reissner_beam_init(&b, &v.beam, err) == REISSNER_OK, "%s", err);
    return b;
}

/* Independent mass-normalised bending mode of the PLANE2 block k (D6): b2 = B sin qX,
 * a3 = A cos qX with (K − ω²M)(B, A) = 0, first row: (κs GA q² − ω² ρA) B − κ q A = 0, and
 * (ρA B² + ρIa A²) L/2 = 1, B > 0 (the library's sign choice; the tests use products anyway). */
static void plane2_shape(const reissner_beam *b, int k, double omega, double *B, double *A)
{
    double q = k * PI_D / b->L;
    double r = (b->Sigma[4] * q * q - omega * omega * b->J[3]) / (b->kappa * q); /* A/B */
    *B = 1.0 / sqrt((b->J[3] + b->J[1] * r * r) * 0.5 * b->L);
    *A = r * *B;
}

/* ------------------------------------------------------------------------------------------ */
/* Analytic response of one unit-mass mode  η̈ + 2σ η̇ + ω² η = F(t)  to a piecewise-linear F.  */

/* I0 = ∫0^Δ e^{λr} dr, I1 = ∫0^Δ r e^{λr} dr by their power series in z = λΔ (|z| ≤ 1 here:
 * no cancellation), closed forms otherwise. */
static void seg_integrals(double complex lam, double D, double complex *I0, double complex *I1)
{
    double complex z = lam * D;
    if (cabs(z) <= 1.0) {
        double complex s0 = 0, s1 = 0, zn = 1;
        double fact = 1; /* n! */
        for (int n = 0; n < 30; n++) {
            s0 += zn / (fact * (n + 1));
            s1 += zn / (fact * (n + 2));
            zn *= z;
            fact *= n + 1;
        }
        *I0 = D * s0;
        *I1 = D * D * s1;
    } else {
        double complex e = cexp(z);
        *I0 = (e - 1.0) / lam;
        *I1 = D * e / lam - (e - 1.0) / (lam * lam);
    }
}

/* η(t_N) for the held input F[0..N) sampled at step h, starting at rest:
 * ZOH: F(τ) = F[n] on [t_n, t_{n+1});  FOH: linear between (t_{n-1}, F[n-1]) and (t_n, F[n]),
 * with F[-1] = 0 (the synth starts from a zero previous input); FOH reads F[0..N] (N+1 values).
 * η(t) = ∫ F(τ) e^{−σ(t−τ)} sin(ω_d (t−τ))/ω_d dτ = Im ∫ F(τ) e^{λ(t−τ)} dτ / ω_d,
 * λ = −σ + iω_d.  For a segment [τ0, τ1] with end values F0, F1 and t ≥ τ1 (r = τ1 − τ):
 *   ∫ = e^{λ(t−τ1)} (F1 I0 + (F0 − F1)/Δ I1). */
static double mode_response(double omega, double sigma, double h, reissner_hold hold,
                            const double *F, size_t N)
{
    double wd = sqrt((omega - sigma) * (omega + sigma));
    double complex lam = -sigma + I * wd, I0, I1, acc = 0;
    seg_integrals(lam, h, &I0, &I1);
    if (hold == REISSNER_HOLD_ZOH) {
        for (size_t n = 0; n < N; n++) { /* segment [t_n, t_{n+1}], ends at t_{n+1} <= t_N */
            if (F[n] == 0) continue;
            acc += cexp(lam * ((double)(N - n - 1) * h)) * (F[n] * I0);
        }
    } else {
        for (size_t n = 0; n <= N; n++) { /* segment [t_{n-1}, t_n]: F[n-1] -> F[n] */
            double F0 = n > 0 ? F[n - 1] : 0.0, F1 = F[n];
            if (F0 == 0 && F1 == 0) continue;
            acc += cexp(lam * ((double)(N - n) * h)) * (F1 * I0 + (F0 - F1) / h * I1);
        }
    }
    return cimag(acc) / wd;
}

/* ------------------------------------------------------------------------------------------ */
/* 1. One mode's impulse response against the analytic damped sinusoid.                        */

static void one_mode_case(reissner_hold hold)
{
    const double sigma0 = 5.0, sigma1 = 1e-6, xe = 0.3, xb = 0.55, amp = 0.7, fs = 48000;
    reissner_scene sc = scene_base();
    sset(&sc, "synth.modes", "1");
    sset_d(&sc, "loss.sigma0", sigma0);
    sset_d(&sc, "loss.sigma1", sigma1);
    sset_d(&sc, "excite.position", xe);
    sset(&sc, "excite.hold", hold == REISSNER_HOLD_ZOH ? "zoh" : "foh");
    listen(&sc, "0.55", "b2");
    rig r = rig_make(&sc);
    ck_assert_int_eq(r.mb->n_dynamic, 1);

    /* Truth: ω from the closed-form block, σ from the literal loss, shape from the 2x2 block. */
    reissner_beam b = scene_beam(&sc);
    double w[2], B, A;
    ck_assert_int_eq(reissner_block_omegas(&b, REISSNER_FAM_PLANE2, 1, w), 2);
    double omega = w[0], sigma = sigma0 + sigma1 * omega * omega;
    plane2_shape(&b, 1, omega, &B, &A);
    double q = PI_D / b.L, p = B * sin(q * xe * b.L), c = B * sin(q * xb * b.L);

    const size_t N = 4800, m0 = 3; /* 0.1 s, about 8 periods and a 0.6 decay */
    double *F = calloc(N + 1, sizeof *F);
    F[m0] = amp;
    double **o = outs_alloc(1, N);
    ck_assert_int_eq(reissner_synth_process(r.s, F, o, N), REISSNER_OK);
    double peak = 0, errmax = 0;
    size_t first = hold == REISSNER_HOLD_ZOH ? m0 + 1 : m0; /* first sample that sees the input */
    const double h = 1.0 / fs, wd = sqrt((omega - sigma) * (omega + sigma));
    double ecf = 0;
    for (size_t n = 0; n < N; n++) {
        double t = p * c * mode_response(omega, sigma, h, hold, F, n);
        if (hold == REISSNER_HOLD_ZOH && n >= first) {
            /* The closed form of the rectangular pulse of height amp on [t_m0, t_m0 + h):
             * y(t) = p c amp/ω_d ∫_{t−t_m0−h}^{t−t_m0} e^{−σs} sin(ω_d s) ds
             *      = p c amp/ω_d [G(t − t_m0) − G(t − t_m0 − h)],
             * G(s) = −e^{−σs} (σ sin ω_d s + ω_d cos ω_d s)/ω²   (G' = e^{−σs} sin ω_d s).
             * The difference cancels by 1/(ωh) ≈ 90, which amplifies the rounding of the
             * phases ω_d s ≈ 50 rad (50 ε): ~5e-13 relative (measured 2.9e-13), so 2e-12. */
            double s2 = (double)(n - m0) * h, s1 = s2 - h;
            double G2 = -exp(-sigma * s2) * (sigma * sin(wd * s2) + wd * cos(wd * s2)),
                   G1 = -exp(-sigma * s1) * (sigma * sin(wd * s1) + wd * cos(wd * s1));
            double cf = p * c * amp / wd * (G2 - G1) / (omega * omega);
            ecf = fmax(ecf, fabs(cf - t));
        }
        /* strictly before the input sample: exactly 0 (from sample m0 on, the quasi-static shear
         * partner feeds the input through at once, ~1e-17 of the peak here) */
        if (n < m0) ck_assert_msg(o[0][n] == 0.0, "y[%zu] = %g before the input", n, o[0][n]);
        peak = fmax(peak, fabs(t));
        errmax = fmax(errmax, fabs(o[0][n] - t));
    }
    /* Tolerance 1e-11 of the peak: the library's coefficients are exact to ~1e-15 (test_resonator),
     * the recursion adds ~ε per step (≤ 4800 ε ≈ 1e-12), the GSL and closed-form ω differ by
     * ~1e-15 relative, i.e. a phase error ω t δω/ω ≈ 5e-14 at t = 0.1 s. */
    REPORT("synth one mode %s: max err %.3g of peak %.3g (rel %.3g); series vs closed form "
           "%.3g\n",
           hold == REISSNER_HOLD_ZOH ? "zoh" : "foh", errmax, peak, errmax / peak, ecf / peak);
    ck_assert_msg(ecf <= 2e-12 * peak, "truth: series vs closed form %.3g of %.3g", ecf, peak);
    ck_assert_msg(peak > 0 && errmax <= 1e-11 * peak, "%s: max err %.3g, peak %.3g",
                  hold == REISSNER_HOLD_ZOH ? "zoh" : "foh", errmax, peak);
    outs_free(o, 1);
    free(F);
    rig_free(&r);
}

START_TEST(one_mode_zoh) { one_mode_case(REISSNER_HOLD_ZOH); }
END_TEST
START_TEST(one_mode_foh) { one_mode_case(REISSNER_HOLD_FOH); }
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 2. Decay rates and damped frequencies of every transverse mode, fitted from the free        */
/*    response of the states after a strike.                                                   */

/* Least-squares fit of x_{n+1} = a1 x_n + a2 x_{n−1} over x[0..n), in the well-conditioned
 * form  x_{n+1} − 2x_n + x_{n−1} = c1 x_n + c2 d_n,  d_n = x_n − x_{n−1}  (the columns x, d are
 * nearly orthogonal, unlike x_n, x_{n−1}): c1 = a1 + a2 − 1, c2 = −(a2 + 1).  Returns
 * σ = −ln(−a2)/(2h) = −log1p(c2)/(2h) with −a2 = 1 + c2, and
 * ω_d h = acos(a1/(2√−a2)) = 2 asin(√((1 − a1/(2√−a2))/2)), the latter evaluated without
 * cancellation:  1 − a1/(2√(1+c2)) = (2√(1+c2) − 2 − c2 − c1)/(2√(1+c2)),
 * 2√(1+c2) − 2 − c2 = 2c2/(1 + √(1+c2)) − c2. */
static void fit_two_pole(const double *x, size_t n, double h, double *sigma, double *wd)
{
    double Sxx = 0, Sxd = 0, Sdd = 0, Sxy = 0, Sdy = 0;
    for (size_t i = 1; i + 1 < n; i++) {
        double d = x[i] - x[i - 1], y = x[i + 1] - 2.0 * x[i] + x[i - 1];
        Sxx += x[i] * x[i];
        Sxd += x[i] * d;
        Sdd += d * d;
        Sxy += x[i] * y;
        Sdy += d * y;
    }
    double det = Sxx * Sdd - Sxd * Sxd;
    double c1 = (Sxy * Sdd - Sdy * Sxd) / det;
    double c2 = (Sxx * Sdy - Sxd * Sxy) / det;
    double sq = sqrt(1.0 + c2);
    *sigma = -log1p(c2) / (2.0 * h);
    double num = 2.0 * c2 / (1.0 + sq) - c2 - c1; /* 2√(1+c2) − 2 − c2 − c1 */
    *wd = 2.0 * asin(sqrt(num / (4.0 * sq))) / h;
}

START_TEST(decay_rates)
{
    const double sigma0 = 3.0, sigma1 = 2e-8, fs = 48000, h = 1.0 / fs;
    reissner_scene sc = scene_base();
    sset(&sc, "excite.kind", "strike");
    sset_d(&sc, "loss.sigma0", sigma0);
    sset_d(&sc, "loss.sigma1", sigma1);
    sset(&sc, "excite.position", "0.1234"); /* no mode has a node there below k = 100 */
    sset(&sc, "excite.direction", "0 1 0.6"); /* both transverse planes */
    listen(&sc, "0.3", "b2");
    rig r = rig_make(&sc);
    const reissner_modal *mb = r.mb;
    const int nm = mb->n;
    const size_t nstrike = 60, nfit = tu_quick() ? 600 : 2400; /* strike: 48 samples */
    const size_t N = nstrike + nfit;
    double *F = calloc(N, sizeof *F);
    reissner_scene_excitation(reissner_model_scene(r.m), fs, 0, N, F);
    double *eta = calloc((size_t)nm, sizeof *eta), *hist = calloc((size_t)nm * nfit, sizeof *hist);
    double **o = outs_alloc(1, 1);
    for (size_t n = 0; n < N; n++) {
        ck_assert_int_eq(reissner_synth_process(r.s, F + n, o, 1), REISSNER_OK);
        ck_assert_int_eq(reissner_synth_get_state(r.s, 1, eta, NULL), REISSNER_OK);
        if (n >= nstrike)
            for (int j = 0; j < nm; j++) hist[(size_t)j * nfit + (n - nstrike)] = eta[j];
    }
    reissner_beam b = scene_beam(&sc);
    int checked = 0;
    double es = 0, ew = 0;
    for (int j = 0; j < nm; j++) {
        const reissner_mode *md = &mb->modes[j];
        if (!md->dynamic) continue;
        ck_assert(md->family == REISSNER_FAM_PLANE2 || md->family == REISSNER_FAM_PLANE3);
        ck_assert_int_eq(md->branch, REISSNER_BRANCH_MAIN);
        double w[2];
        ck_assert_int_eq(reissner_block_omegas(&b, md->family, md->k, w), 2);
        double sig = sigma0 + sigma1 * w[0] * w[0], wd = sqrt((w[0] - sig) * (w[0] + sig));
        double sf, wf;
        fit_two_pole(hist + (size_t)j * nfit, nfit, h, &sf, &wf);
        es = fmax(es, fabs(sf - sig) / sig);
        ew = fmax(ew, fabs(wf - wd) / wd);
        /* σ: the fit recovers −a2 = e^{−2σh} = det Φ to a few ε (rounding of the library's
         * Φ entries and of the states), i.e. δσ/σ ≈ ε/(2σh) ≈ 1e-12 for σh = 6e-5, somewhat
         * amplified by the fit at low ωh (k = 1: ωh = 0.011; measured 1e-11): tolerance 1e-9.
         * ω_d: δ(ωh) ≈ ε/(ωh), relative ε/(ωh)² ≈ 1e-12 (measured 1.4e-13): tolerance 1e-11.
         * A wrong σ1 ω² law or a hold/step error shows at 1e-4 and above. */
        ck_assert_msg(fabs(sf - sig) <= 1e-9 * sig, "%s k=%d: sigma fit %.15g vs %.15g",
                      reissner_family_name(md->family), md->k, sf, sig);
        ck_assert_msg(fabs(wf - wd) <= 1e-11 * wd, "%s k=%d: omega_d fit %.15g vs %.15g",
                      reissner_family_name(md->family), md->k, wf, wd);
        checked++;
    }
    REPORT("synth decay fits: %d modes, max rel err sigma %.3g, omega_d %.3g\n", checked, es, ew);
    ck_assert_int_ge(checked, 2 * 60); /* 64 modes per plane below 20 kHz */
    outs_free(o, 1);
    free(F);
    free(eta);
    free(hist);
    rig_free(&r);
}
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 3. Superposition and time invariance, multi-output, random inputs.                          */

static const char *const MULTI_POS = "0.3, 0.61, 0.77, 0, 0.45";
static const char *const MULTI_Q = "b2, x2.vel, a3.acc, support.f2, a3.vel";

START_TEST(superposition_time_invariance)
{
    for (int hold = 0; hold < 2; hold++) {
        reissner_scene sc = scene_base();
        sset(&sc, "excite.hold", hold ? "foh" : "zoh");
        sset(&sc, "excite.position", "0.21");
        listen(&sc, MULTI_POS, MULTI_Q);
        const size_t N = tu_quick() ? 1000 : 6000, D = 37;
        const double a = 0.7, bb = -1.9;
        unsigned long long seed = 12345 + hold;
        double *x1 = calloc(N, sizeof *x1), *x2 = calloc(N, sizeof *x2),
               *x3 = calloc(N, sizeof *x3), *xd = calloc(N + D, sizeof *xd);
        for (size_t i = 0; i < N; i++) {
            x1[i] = tu_rand(&seed, -1, 1);
            x2[i] = tu_rand(&seed, -1, 1);
            x3[i] = a * x1[i] + bb * x2[i];
            xd[i + D] = x1[i];
        }
        double **y1 = render(&sc, x1, N), **y2 = render(&sc, x2, N), **y3 = render(&sc, x3, N),
               **yd = render(&sc, xd, N + D);
        int nout = sc.n_outputs;
        /* Block size is irrelevant: the same input in random blocks (1 to 300 samples, and
         * n = 0 calls) gives the bitwise-same output (the per-block flush acts below 1e-200). */
        {
            rig rb = rig_make(&sc);
            double **yb = outs_alloc(nout, N);
            size_t pos = 0;
            while (pos < N) {
                size_t len = (size_t)tu_rand(&seed, 0, 300);
                if (len > N - pos) len = N - pos;
                double *ob[REISSNER_MAX_OUTPUTS];
                for (int o = 0; o < nout; o++) ob[o] = yb[o] + pos;
                ck_assert_int_eq(reissner_synth_process(rb.s, x1 + pos, ob, len), REISSNER_OK);
                pos += len;
            }
            for (int o = 0; o < nout; o++)
                for (size_t i = 0; i < N; i++)
                    ck_assert_msg(yb[o][i] == y1[o][i], "blocks: out %d sample %zu", o, i);
            outs_free(yb, nout);
            rig_free(&rb);
        }
        for (int o = 0; o < nout; o++) {
            double scale = fabs(a) * maxabs(y1[o], N) + fabs(bb) * maxabs(y2[o], N), e = 0;
            for (size_t i = 0; i < N; i++)
                e = fmax(e, fabs(y3[o][i] - (a * y1[o][i] + bb * y2[o][i])));
            /* Rounding only: every state is a sum of ~N rounded products; the relative error
             * of a lightly damped recursion grows at most like N ε ≈ 1e-12 (measured 1e-14). */
            REPORT("synth superposition %s out %d: rel err %.3g\n", hold ? "foh" : "zoh", o,
                   e / scale);
            ck_assert_msg(scale > 0 && e <= 1e-11 * scale, "out %d: err %.3g scale %.3g", o, e,
                          scale);
            /* Time invariance: zero input keeps zero states exactly, so a delayed input gives
             * the bitwise-same output, delayed. */
            for (size_t i = 0; i < D; i++) ck_assert(yd[o][i] == 0.0);
            for (size_t i = 0; i < N; i++)
                ck_assert_msg(yd[o][i + D] == y1[o][i], "out %d sample %zu: %.17g vs %.17g", o,
                              i, yd[o][i + D], y1[o][i]);
        }
        outs_free(y1, nout);
        outs_free(y2, nout);
        outs_free(y3, nout);
        outs_free(yd, nout);
        free(x1);
        free(x2);
        free(x3);
        free(xd);
    }
}
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 4. Reciprocity (Maxwell–Betti): the transfer from a load at A to the conjugate output at B  */
/*    is Σ_j φ_j(A) φ_j(B) H_j, symmetric in A and B.                                          */

static double **recip_run(const char *type, const char *dir, double xa, const char *q,
                          double xb, const double *in, size_t N)
{
    reissner_scene sc = scene_base();
    sset(&sc, "excite.type", type);
    sset(&sc, "excite.direction", dir);
    sset_d(&sc, "excite.position", xa);
    char pos[32];
    snprintf(pos, sizeof pos, "%.17g", xb);
    listen(&sc, pos, q);
    return render(&sc, in, N);
}

START_TEST(reciprocity)
{
    const size_t N = tu_quick() ? 1000 : 4800;
    const double A = 0.23, B = 0.71;
    unsigned long long seed = 777;
    double *in = calloc(N, sizeof *in);
    for (size_t i = 0; i < N / 4; i++) in[i] = tu_rand(&seed, -1, 1);
    /* (load at A, output at B) vs (load at B, output at A), for: force e2 -> b2, torque e3 ->
     * a3, and the cross pair force e2 -> a3 vs torque e3 -> b2 (the work-conjugate pairs). */
    static const struct { const char *t1, *d1, *q1, *t2, *d2, *q2; } pairs[] = {
        {"force", "0 1 0", "b2", "force", "0 1 0", "b2"},
        {"torque", "0 0 1", "a3", "torque", "0 0 1", "a3"},
        {"force", "0 1 0", "a3", "torque", "0 0 1", "b2"},
        {"force", "0 0 1", "b3", "force", "0 0 1", "b3"},
    };
    for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++) {
        double **yab = recip_run(pairs[k].t1, pairs[k].d1, A, pairs[k].q1, B, in, N);
        double **yba = recip_run(pairs[k].t2, pairs[k].d2, B, pairs[k].q2, A, in, N);
        double scale = maxabs(yab[0], N), e = 0;
        for (size_t i = 0; i < N; i++) e = fmax(e, fabs(yab[0][i] - yba[0][i]));
        /* Rounding only: the same modal sums, with the factors φ_j(A), φ_j(B) applied at input
         * and output in swapped roles, so each state rounds differently: ≲ N ε relative
         * (measured ~1e-15). */
        REPORT("synth reciprocity %s->%s: rel err %.3g\n", pairs[k].q1, pairs[k].q2, e / scale);
        ck_assert_msg(scale > 0 && e <= 1e-12 * scale, "pair %zu: err %.3g scale %.3g", k, e,
                      scale);
        outs_free(yab, 1);
        outs_free(yba, 1);
    }
    free(in);
}
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 5. Linear energy balance: W = E + D with                                                    */
/*    W = ∫ F Σ p_j η̇_j dt (work of the input), E = Σ ½(η̇_j² + ω_j² η_j²) (stored),           */
/*    D = ∫ Σ 2σ_j η̇_j² dt (dissipated); and E against the physical energy of the fields.      */

/* Physical linear energy of the PLANE2 field (D6): kinetic ½∫(ρA ḃ2² + ρIa ȧ3²) and strain
 * ½∫(κsGA b2'² − 2κ b2' a3 + EIa a3'² + λκ a3²) — the quadratic form whose per-wavenumber matrix
 * is K of D6.  Every integrand is a cos·cos or sin·sin product of wavenumbers ≤ K, so the
 * trapezoid rule on n > K intervals is exact. */
static double physical_energy(const reissner_modal *mb, const double *eta, const double *etad)
{
    const reissner_beam *b = &mb->beam;
    int K = 0;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].dynamic && mb->modes[j].k > K) K = mb->modes[j].k;
    int n = 2 * K + 8;
    double E = 0;
    for (int i = 0; i <= n; i++) {
        double X = b->L * i / n, wq = (i == 0 || i == n) ? 0.5 : 1.0;
        double b2 = 0, db2 = 0, a3 = 0, da3 = 0, vb2 = 0, va3 = 0;
        for (int j = 0; j < mb->n; j++) {
            if (!mb->modes[j].dynamic) continue;
            double phi[6], dphi[6];
            reissner_mode_eval(mb, j, X, phi, dphi, NULL);
            b2 += phi[4] * eta[j];
            db2 += dphi[4] * eta[j];
            a3 += phi[2] * eta[j];
            da3 += dphi[2] * eta[j];
            vb2 += phi[4] * etad[j];
            va3 += phi[2] * etad[j];
        }
        double kin = b->J[3] * vb2 * vb2 + b->J[1] * va3 * va3;
        double pot = b->Sigma[4] * db2 * db2 - 2.0 * b->kappa * db2 * a3 + b->Sigma[1] * da3 * da3 +
                     b->lambda * b->kappa * a3 * a3;
        E += wq * 0.5 * (kin + pot);
    }
    return E * b->L / n;
}

static void energy_case(int damped)
{
    const double fs = 192000, h = 1.0 / fs;
    reissner_scene sc = scene_base();
    sset(&sc, "excite.kind", "strike");
    sset(&sc, "excite.hold", "foh");
    sset_d(&sc, "synth.sample_rate", fs);
    sset(&sc, "synth.cutoff", "5000");
    sset(&sc, "excite.position", "0.19");
    sset_d(&sc, "loss.sigma0", damped ? 20.0 : 0.0);
    sset_d(&sc, "loss.sigma1", damped ? 1e-6 : 0.0);
    listen(&sc, "0.5", "b2");
    rig r = rig_make(&sc);
    const reissner_modal *mb = r.mb;
    const int nm = mb->n;
    const size_t N = (size_t)(0.021 * fs), nin = (size_t)(0.001 * fs) + 2; /* strike: 1 ms */
    double *F = calloc(N, sizeof *F);
    reissner_scene_excitation(reissner_model_scene(r.m), fs, 0, N, F);
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    double *P = calloc(N + 1, sizeof *P), *Q = calloc(N + 1, sizeof *Q),
           *E = calloc(N + 1, sizeof *E);
    double **o = outs_alloc(1, 1);
    /* Sample 0 of the arrays is the rest state at t_{-1} (F = 0 there, the synth's fprev). */
    for (size_t n = 0; n < N; n++) {
        ck_assert_int_eq(reissner_synth_process(r.s, F + n, o, 1), REISSNER_OK);
        ck_assert_int_eq(reissner_synth_get_state(r.s, 1, eta, etad), REISSNER_OK);
        double pv = 0, q = 0, e = 0;
        for (int j = 0; j < nm; j++) {
            const reissner_mode *md = &mb->modes[j];
            if (!md->dynamic) continue;
            pv += reissner_model_projection(r.m, j) * etad[j];
            q += 2.0 * md->sigma * etad[j] * etad[j];
            e += 0.5 * (etad[j] * etad[j] + md->omega * md->omega * eta[j] * eta[j]);
        }
        P[n + 1] = F[n] * pv;
        Q[n + 1] = q;
        E[n + 1] = e;
        if (n == nin || n == N - 1) {
            double Ep = physical_energy(mb, eta, etad);
            /* Exact quadrature of an exact identity (mass-normalised K-orthogonal modes):
             * rounding only. */
            REPORT("synth energy: modal %.15g physical %.15g (rel %.3g)\n", e, Ep,
                   fabs(e - Ep) / e);
            ck_assert_rel(Ep, e, 1e-12, 0);
        }
    }
    /* Trapezoid integrals and their error estimates: the composite trapezoid error is
     * −(h²/12) ∫ f'' dt (per step −h³/12 f''), bounded here by (h²/12) Σ |Δ²f|/h from the data;
     * a priori f'' ~ (ω h)² relative, (2π·5 kHz/192 kHz)²/12 = 2.2e-3 per oscillation, but the
     * oscillating parts cancel over a step sum, so the a-posteriori bound is the sharp one. */
    double W = 0, Dsp = 0, bw = 0, bd = 0, Emax = 0;
    double worst = 0;
    for (size_t n = 1; n <= N; n++) {
        W += 0.5 * h * (P[n - 1] + P[n]);
        Dsp += 0.5 * h * (Q[n - 1] + Q[n]);
        if (n >= 2 && n < N) {
            bw += fabs(P[n + 1] - 2 * P[n] + P[n - 1]) / h;
            bd += fabs(Q[n + 1] - 2 * Q[n] + Q[n - 1]) / h;
        }
        Emax = fmax(Emax, E[n]);
        double tol = (h * h / 12.0) * (bw + bd) * 2.0 + 1e-13 * Emax;
        double res = fabs(W - E[n] - Dsp);
        if (tol > 0) worst = fmax(worst, res / tol);
        ck_assert_msg(res <= tol, "%s, n = %zu: W %.15g, E %.15g, D %.15g, |W-E-D| %.3g > %.3g",
                      damped ? "damped" : "undamped", n, W, E[n], Dsp, res, tol);
    }
    REPORT("synth energy %s: W %.6g, E %.6g, D %.6g, final |W-E-D|/W %.3g (tolerance %.3g), "
           "max residual/tolerance %.3g\n",
           damped ? "damped" : "undamped", W, E[N], Dsp, fabs(W - E[N] - Dsp) / W,
           ((h * h / 12.0) * (bw + bd) * 2.0 + 1e-13 * Emax) / W, worst);
    if (!damped) {
        /* Undamped, after the input: E constant to rounding (|eig Φ| = 1 to ε). */
        for (size_t n = nin + 2; n <= N; n++) ck_assert_rel(E[n], E[N], 1e-12, 0);
    } else {
        ck_assert(Dsp > 0.05 * W); /* the damping is visible */
    }
    outs_free(o, 1);
    free(F);
    free(eta);
    free(etad);
    free(P);
    free(Q);
    free(E);
    rig_free(&r);
}

START_TEST(energy_undamped) { energy_case(0); }
END_TEST
START_TEST(energy_damped) { energy_case(1); }
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 6. Output quantities: x2 = b2 at order 1; .vel and .acc against central differences of the  */
/*    value; support.f2 of a slowly applied force against the lever rule.                      */

START_TEST(outputs_derivatives)
{
    const double fs = 192000, h = 1.0 / fs;
    reissner_scene sc = scene_base();
    sset(&sc, "excite.kind", "strike");
    sset(&sc, "excite.hold", "foh");
    sset_d(&sc, "synth.sample_rate", fs);
    sset(&sc, "synth.cutoff", "5000");
    sset(&sc, "excite.position", "0.19");
    listen(&sc, "0.37", "b2, x2, b2.vel, b2.acc, x2.vel, x2.acc, support.m3, support.m2");
    rig r = rig_make(&sc);
    const reissner_modal *mb = r.mb;
    const int nm = mb->n;
    const size_t N = tu_quick() ? 1500 : 6000, nin = (size_t)(0.001 * fs) + 1;
    double *F = calloc(N, sizeof *F);
    reissner_scene_excitation(reissner_model_scene(r.m), fs, 0, N, F);
    double **o = outs_alloc(r.nout, N);
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    double bvel = 0, bacc = 0; /* a-priori bounds of the difference errors, free response */
    for (size_t n = 0; n < N; n++) {
        double *on[8];
        for (int k = 0; k < 8; k++) on[k] = o[k] + n;
        ck_assert_int_eq(reissner_synth_process(r.s, F + n, on, 1), REISSNER_OK);
        if (n == nin + 1) {
            /* Each free mode is Re(C e^{λt}); the central differences are exact up to the
             * factors sinh(λh)/(λh) − 1 ≈ (λh)²/6 (first) and (sinh(λh/2)/(λh/2))² − 1
             * ≈ (λh)²/12 (second).  With amplitudes |C λ| ≈ √(η̇² + ω²η²) non-increasing in
             * the free response, the error is bounded by Σ_j |c_j| √(η̇_j² + ω_j²η_j²) times
             * (ω_j h)²/6 (vel) and ω_j (ω_j h)²/12 (acc); 1.1 covers the O((σh)(ωh)) terms. */
            ck_assert_int_eq(reissner_synth_get_state(r.s, 1, eta, etad), REISSNER_OK);
            for (int j = 0; j < nm; j++) {
                const reissner_mode *md = &mb->modes[j];
                if (!md->dynamic) continue;
                double amp = fabs(reissner_model_output_coef(r.m, 0, j)) *
                             sqrt(etad[j] * etad[j] + md->omega * md->omega * eta[j] * eta[j]);
                double wh = md->omega * h;
                bvel += 1.1 * amp * wh * wh / 6.0;
                bacc += 1.1 * amp * md->omega * wh * wh / 12.0;
            }
        }
    }
    /* x2 is b2 at order 1 (V(a)b linearised is b): same coefficients, bitwise equal.
     * The bending moments vanish at the pinned support (a3' ∝ sin 0 = 0): support.m3 and
     * support.m2 are exactly 0. */
    for (size_t n = 0; n < N; n++) {
        ck_assert(o[1][n] == o[0][n]);
        ck_assert(o[4][n] == o[2][n]);
        ck_assert(o[5][n] == o[3][n]);
        ck_assert(o[6][n] == 0 && o[7][n] == 0);
    }
    ck_assert(maxabs(o[0], N) > 0);
    double ev = 0, ea = 0, ev_all = 0, ea_all = 0;
    double vmax = maxabs(o[2], N), amax = maxabs(o[3], N);
    for (size_t n = 1; n + 1 < N; n++) {
        double cd = (o[0][n + 1] - o[0][n - 1]) / (2 * h);
        double cdd = (o[0][n + 1] - 2 * o[0][n] + o[0][n - 1]) / (h * h);
        double dv = fabs(cd - o[2][n]), da = fabs(cdd - o[3][n]);
        ev_all = fmax(ev_all, dv);
        ea_all = fmax(ea_all, da);
        if (n > nin + 1) {
            ev = fmax(ev, dv);
            ea = fmax(ea, da);
        }
    }
    REPORT("synth derivatives free: vel err %.3g (bound %.3g), acc err %.3g (bound %.3g); "
           "whole run rel: vel %.3g acc %.3g\n",
           ev, bvel, ea, bacc, ev_all / vmax, ea_all / amax);
    ck_assert_msg(ev <= bvel, "vel: %.3g > %.3g", ev, bvel);
    ck_assert_msg(ea <= bacc, "acc: %.3g > %.3g", ea, bacc);
    /* During the strike too (FOH: the input's slope kinks at the samples add O(h²) terms of the
     * same order): (ω_cut h)²/6 = 0.0045 and (ω_cut h)²/12 = 0.0022 of the peak, ×2.  The
     * .acc feed-through p F is checked here: without it the error is the full p F term. */
    double whc = 2 * PI_D * 5000 * h;
    ck_assert_msg(ev_all <= 2 * whc * whc / 6 * vmax, "vel: %.3g of %.3g", ev_all, vmax);
    ck_assert_msg(ea_all <= 2 * whc * whc / 12 * amax, "acc: %.3g of %.3g", ea_all, amax);
    outs_free(o, r.nout);
    free(F);
    free(eta);
    free(etad);
    rig_free(&r);
}
END_TEST

/* support.f2 under a slowly applied force F at ξ (fraction of the length).
 * Truth (lever rule, exact in the linear model): with n2 := κsGA(b2' − λa3) + N0 a3, the
 * linear equations of D6 read ρA b̈2 = n2' + f and EIa a3'' + λ n2 − N0 b2' = 0; statically
 * n2 is piecewise constant with a jump −F at ξ, and integrating the second over [0, L] with
 * pinned ends (a3' = 0, b2 = 0) gives ∫ n2 dX = 0, hence n2 = F(1 − ξ) on [0, ξL).
 * n2(0) is the force that the segment beyond X = 0 exerts across the section, i.e. the force
 * of the string on the support at X = 0: support.f2 = +F(1 − ξ) (the support pushes back on
 * the string with −F(1 − ξ)).  The support output reads exactly n2(0) per mode.
 * Modal truncation: n2 = Σ_k (2F/(kπ)) sin(kπξ) Ŵ_k cos(kπX/L) for the ideal string (Ŵ_k = 1
 * for a point load; Ŵ_k the window's cosine transform), so the tail at X = 0 is bounded by
 * (Abel) 2F/(π (K+1) sin(πξ/2)) for a point load and by Σ_{k>K} 2F|Ŵ_k|/(kπ) for a window. */
static double raised_cos_ft(double k, double w)
{
    /* ∫ (1 + cos(2πs/W))/W cos(qs) ds over |s| < W/2 with q = kπ/L, W = wL: x = qW/2 = kπw/2,
     * sin(x)/x · π²/(π² − x²) (the 0/0 at x = π has the limit 1/2). */
    double x = k * PI_D * w / 2;
    if (fabs(x - PI_D) < 1e-9) return 0.5;
    return (x == 0 ? 1.0 : sin(x) / x) * PI_D * PI_D / (PI_D * PI_D - x * x);
}

static void lever_case(double xi, double width, double *err_out, double *bound_out)
{
    const double fs = 48000, F0 = 1.3, Tr = 0.05, T = tu_quick() ? 0.35 : 0.5, sigma0 = 40;
    reissner_scene sc = scene_base();
    sset_d(&sc, "excite.position", xi);
    sset_d(&sc, "excite.width", width);
    sset_d(&sc, "loss.sigma0", sigma0);
    sset(&sc, "loss.sigma1", "0");
    sset(&sc, "excite.hold", "foh");
    listen(&sc, "0", "support.f2");
    rig r = rig_make(&sc);
    const size_t N = (size_t)(T * fs);
    double *F = calloc(N, sizeof *F);
    for (size_t n = 0; n < N; n++) {
        double t = n / fs;
        F[n] = t < Tr ? F0 * 0.5 * (1 - cos(PI_D * t / Tr)) : F0;
    }
    double **o = outs_alloc(1, N);
    ck_assert_int_eq(reissner_synth_process(r.s, F, o, N), REISSNER_OK);
    double f2 = o[0][N - 1];
    /* (a) Against the statics of the synth's own modes, Σ_j c_j p_j F/ω_j² over the dynamic and
     * the quasi-static (residual flexibility) modes: the remaining ringing is e^{−σ0 (T − Tr)}
     * ≤ 1e-6 of the response to the ramp's onset (itself small). */
    const reissner_modal *mb = r.mb;
    double sdyn = 0, sqs = 0;
    int K = 0;
    for (int j = 0; j < mb->n; j++) {
        const reissner_mode *md = &mb->modes[j];
        double cj = reissner_model_output_coef(r.m, 0, j) * reissner_model_projection(r.m, j) *
                    F0 / (md->omega * md->omega);
        if (md->dynamic) sdyn += cj, K = md->k > K ? md->k : K;
        else sqs += cj;
    }
    ck_assert_msg(fabs(f2 - (sdyn + sqs)) <= 1e-6 * fabs(F0), "f2 %.15g vs modal statics %.15g",
                  f2, sdyn + sqs);
    /* (b) Against the lever rule, within the truncation bound of the ideal-string series, ×2
     * for the stiffness corrections of the real modes. */
    double bound;
    if (width == 0) bound = 2 * F0 / (PI_D * (K + 1) * sin(PI_D * xi / 2));
    else {
        /* Sum to M = 20000, then the remainder: for x = kπw/2 ≥ √2 π, |Ŵ_k| ≤ 2π²/x³, so
         * Σ_{k>M} 2|Ŵ_k|/(kπ) ≤ 32/(π² w³) Σ_{k>M} k⁻⁴ ≤ 32/(3π² w³ M³). */
        const int M = 20000;
        bound = 32 / (3 * PI_D * PI_D * pow(width, 3) * pow(M, 3));
        for (int k = K + 1; k <= M; k++) bound += 2 * fabs(raised_cos_ft(k, width)) / (k * PI_D);
        bound *= F0;
    }
    bound *= 2;
    double truth = F0 * (1 - xi);
    REPORT("synth lever xi=%.3g w=%.3g: f2 %.9g, lever %.9g, err %.3g (bound %.3g), "
           "dynamic-statics diff %.3g, quasi-static modes' share %.3g (K=%d)\n",
           xi, width, f2, truth, f2 - truth, bound, f2 - sdyn, sqs, K);
    *err_out = fabs(f2 - truth);
    *bound_out = bound;
    outs_free(o, 1);
    free(F);
    rig_free(&r);
}

START_TEST(support_lever_rule)
{
    double e, b;
    lever_case(0.3, 0.0, &e, &b);
    ck_assert_msg(e <= b, "point load: err %.3g > bound %.3g", e, b);
    lever_case(0.37, 0.2, &e, &b);
    ck_assert_msg(e <= b, "window: err %.3g > bound %.3g", e, b);
}
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 7. Sample-rate independence: an FOH input linear between the 48 kHz samples is the same     */
/*    continuous force at 48 and 96 kHz, and both discretisations are exact for it.            */

START_TEST(sample_rate_independence)
{
    const size_t N = tu_quick() ? 1200 : 4800, nin = N / 3;
    unsigned long long seed = 4242;
    double *x48 = calloc(N, sizeof *x48), *x96 = calloc(2 * N, sizeof *x96);
    for (size_t i = 1; i < nin; i++) x48[i] = tu_rand(&seed, -1, 1); /* x48[0] = 0: F(t_{-1}) = 0 */
    for (size_t i = 0; i < N; i++) {
        x96[2 * i] = x48[i];
        x96[2 * i + 1] = i + 1 < N ? 0.5 * (x48[i] + x48[i + 1]) : 0.5 * x48[i];
    }
    reissner_scene s48 = scene_base(), s96;
    sset(&s48, "excite.hold", "foh");
    sset(&s48, "synth.cutoff", "20000"); /* the same modes at both rates */
    sset(&s48, "excite.position", "0.29");
    listen(&s48, MULTI_POS, MULTI_Q);
    s96 = s48;
    sset(&s48, "synth.sample_rate", "48000");
    sset(&s96, "synth.sample_rate", "96000");
    double **y48 = render(&s48, x48, N), **y96 = render(&s96, x96, 2 * N);
    for (int o = 0; o < s48.n_outputs; o++) {
        double scale = maxabs(y48[o], N), e = 0;
        for (size_t i = 0; i < N; i++) e = fmax(e, fabs(y48[o][i] - y96[o][2 * i]));
        /* Both runs are exact samplings of the same continuous solution; only rounding differs
         * (coefficients to ~1e-15, N to 2N recursion steps): 1e-11 of the peak (measured
         * ~1e-13).  The .acc channel also reads the same F(t_n) feed-through. */
        REPORT("synth 48 vs 96 kHz out %d: rel err %.3g\n", o, e / scale);
        ck_assert_msg(scale > 0 && e <= 1e-11 * scale, "out %d: err %.3g, scale %.3g", o, e,
                      scale);
    }
    outs_free(y48, s48.n_outputs);
    outs_free(y96, s96.n_outputs);
    free(x48);
    free(x96);
}
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 8. Bad arguments and non-finite input.                                                      */

START_TEST(api_bad_arguments)
{
    reissner_scene sc = scene_base();
    listen(&sc, "0.3, 0", "b2, support.f2");
    rig r = rig_make(&sc);
    double in[16] = {0}, b0[16], b1[16], *out[2] = {b0, b1};
    in[0] = 1.0;
    ck_assert_int_eq(reissner_synth_process(NULL, in, out, 16), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_process(r.s, in, NULL, 16), REISSNER_EINVAL);
    reissner_synth_status st;
    reissner_synth_get_status(r.s, &st);
    ck_assert_uint_eq(st.samples, 0);
    ck_assert_uint_eq(st.faults, 0);
    /* n = 0: a no-op, even with NULL buffers. */
    ck_assert_int_eq(reissner_synth_process(r.s, NULL, NULL, 0), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_process(r.s, in, out, 0), REISSNER_OK);
    reissner_synth_get_status(r.s, &st);
    ck_assert_uint_eq(st.samples, 0);
    /* get_state: only order 1, NULL synth refused. */
    int nm = r.mb->n;
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    ck_assert_int_eq(reissner_synth_get_state(NULL, 1, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_get_state(r.s, 2, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_get_state(r.s, 0, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_get_state(r.s, 1, eta, etad), REISSNER_OK);
    for (int j = 0; j < nm; j++) ck_assert(eta[j] == 0 && etad[j] == 0);
    /* in = NULL is silence. */
    ck_assert_int_eq(reissner_synth_process(r.s, NULL, out, 16), REISSNER_OK);
    for (int k = 0; k < 16; k++) ck_assert(b0[k] == 0 && b1[k] == 0);

    /* NaN and infinite inputs: counted as faults, outputs stay finite, the synth is reset to
     * silence and REISSNER_ENUM returned (volterra.h: "A non-finite input or state resets the
     * synth to silence, increments the fault counter and returns REISSNER_ENUM"). */
    double bad[3] = {NAN, INFINITY, -INFINITY};
    unsigned long faults = 0;
    for (int k = 0; k < 3; k++) {
        ck_assert_int_eq(reissner_synth_process(r.s, in, out, 16), REISSNER_OK);
        double x[16];
        for (int i = 0; i < 16; i++) x[i] = 0.1 * i;
        x[5] = bad[k];
        reissner_status ret = reissner_synth_process(r.s, x, out, 16);
        faults++;
        for (int i = 0; i < 16; i++) ck_assert(isfinite(b0[i]) && isfinite(b1[i]));
        reissner_synth_get_status(r.s, &st);
        ck_assert_uint_eq(st.faults, faults);
        ck_assert_int_eq(ret, REISSNER_ENUM);
        /* "resets to silence": from the bad sample on, the output is that of a synth at rest
         * fed 0 then x[6..15] (bitwise: the same operations on the same zero state). */
        {
            rig f = rig_make(&sc);
            double c0[11], c1[11], *cout[2] = {c0, c1};
            x[5] = 0.0;
            ck_assert_int_eq(reissner_synth_process(f.s, x + 5, cout, 11), REISSNER_OK);
            for (int i = 0; i < 11; i++) ck_assert(c0[i] == b0[5 + i] && c1[i] == b1[5 + i]);
            rig_free(&f);
        }
        /* and the synth runs on, finite */
        ck_assert_int_eq(reissner_synth_process(r.s, in, out, 16), REISSNER_OK);
        for (int i = 0; i < 16; i++) ck_assert(isfinite(b0[i]) && isfinite(b1[i]));
    }
    reissner_synth_get_status(r.s, &st);
    ck_assert_uint_eq(st.samples, 16 + 3 * 48);
    /* reset: back to rest */
    reissner_synth_reset(r.s);
    ck_assert_int_eq(reissner_synth_get_state(r.s, 1, eta, etad), REISSNER_OK);
    for (int j = 0; j < nm; j++) ck_assert(eta[j] == 0 && etad[j] == 0);
    free(eta);
    free(etad);
    rig_free(&r);
}
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 9. Long silence after a strike: outputs finite, states never subnormal (0 or ≥ 1e-300),     */
/*    and eventually exactly zero.                                                             */

START_TEST(long_silence)
{
    const int quick = tu_quick();
    const double fs = 8000, T = quick ? 20.0 : 200.0, sigma0 = quick ? 50.0 : 5.0;
    /* σ0 chosen so that the states pass 1e-300 well within T: 1e-3 → 1e-300 takes
     * ln(1e297)/σ0 = 137 s (σ0 = 5) or 14 s (σ0 = 50). */
    reissner_scene sc = scene_base();
    sset(&sc, "excite.kind", "strike");
    sset_d(&sc, "synth.sample_rate", fs);
    sset_d(&sc, "loss.sigma0", sigma0);
    sset(&sc, "loss.sigma1", "1e-9");
    listen(&sc, "0.4, 0, 0.4", "b2, support.f2, b2.acc");
    rig r = rig_make(&sc);
    const size_t B = 64, nblocks = (size_t)(T * fs) / B;
    const int nm = r.mb->n;
    double *in = calloc(B, sizeof *in), **o = outs_alloc(r.nout, B);
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    double peak = 0;
    size_t subnormal = 0, nonfinite = 0;
    for (size_t blk = 0; blk < nblocks; blk++) {
        reissner_scene_excitation(reissner_model_scene(r.m), fs, blk * B, B, in);
        ck_assert_int_eq(reissner_synth_process(r.s, in, o, B), REISSNER_OK);
        for (int k = 0; k < r.nout; k++)
            for (size_t i = 0; i < B; i++) {
                if (!isfinite(o[k][i])) nonfinite++;
                if (fpclassify(o[k][i]) == FP_SUBNORMAL) subnormal++;
                if (k == 0) peak = fmax(peak, fabs(o[k][i]));
            }
        ck_assert_int_eq(reissner_synth_get_state(r.s, 1, eta, etad), REISSNER_OK);
        for (int j = 0; j < nm; j++) {
            ck_assert_msg(eta[j] == 0 || fabs(eta[j]) >= 1e-300, "block %zu mode %d eta %g", blk,
                          j, eta[j]);
            ck_assert_msg(etad[j] == 0 || fabs(etad[j]) >= 1e-300, "block %zu mode %d etad %g",
                          blk, j, etad[j]);
        }
    }
    ck_assert(peak > 0);
    ck_assert_uint_eq(nonfinite, 0);
    ck_assert_uint_eq(subnormal, 0);
    /* Everything has decayed far below any audible level and been flushed to exact zero. */
    for (int j = 0; j < nm; j++) ck_assert(eta[j] == 0 && etad[j] == 0);
    for (int k = 0; k < r.nout; k++)
        for (size_t i = 0; i < B; i++) ck_assert(o[k][i] == 0);
    reissner_synth_status st;
    reissner_synth_get_status(r.s, &st);
    ck_assert_uint_eq(st.faults, 0);
    ck_assert_uint_eq(st.samples, nblocks * B);
    free(in);
    outs_free(o, r.nout);
    free(eta);
    free(etad);
    rig_free(&r);
}
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 10. State transfer: get_state after k samples, set_state on a fresh synth of the same model,  */
/*     then free decay: identical to the uninterrupted run.  Order 1 (fast bank, bit-exact: the  */
/*     same operations on the same state) and the oversampled runtime (order 1, M = 2: the      */
/*     decimator's history is not carried, so only samples past its length are compared, and    */
/*     to rounding).  Bad arguments are refused and leave the state unchanged.                  */

static void state_transfer_case(int oversample)
{
    reissner_scene sc = scene_base();
    listen(&sc, "0.3, 0", "b2, support.f2");
    sset(&sc, "synth.modes", "12");
    if (oversample > 1) sset_d(&sc, "synth.oversample", oversample);
    const size_t k = 300, n = 2000;
    double *in = calloc(n, sizeof *in);
    for (size_t i = 0; i < 40; i++) in[i] = reissner_strike_force(i / 48000.0, 1.0, 40 / 48000.0);
    double **ref = render(&sc, in, n);
    rig a = rig_make(&sc), b = rig_make(&sc);
    double **oa = outs_alloc(a.nout, n), **ob = outs_alloc(b.nout, n);
    ck_assert_int_eq(reissner_synth_process(a.s, in, oa, k), REISSNER_OK);
    const int nm = a.mb->n;
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    ck_assert_int_eq(reissner_synth_get_state(a.s, 1, eta, etad), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_set_state(b.s, 2, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_set_state(b.s, 1, NULL, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_set_state(NULL, 1, eta, etad), REISSNER_EINVAL);
    double keep = eta[0];
    eta[0] = NAN;
    ck_assert_int_eq(reissner_synth_set_state(b.s, 1, eta, etad), REISSNER_EINVAL);
    eta[0] = keep;
    ck_assert_int_eq(reissner_synth_set_state(b.s, 1, eta, etad), REISSNER_OK);
    double *e2 = calloc((size_t)nm, sizeof *e2), *ed2 = calloc((size_t)nm, sizeof *ed2);
    ck_assert_int_eq(reissner_synth_get_state(b.s, 1, e2, ed2), REISSNER_OK);
    for (int j = 0; j < nm; j++) ck_assert(e2[j] == eta[j] && ed2[j] == etad[j]);
    ck_assert_int_eq(reissner_synth_process(b.s, in + k, ob, n - k), REISSNER_OK);
    const size_t skip = oversample > 1 ? 200 : 0; /* decimator history (latency 2D/M < 200) */
    double peak = maxabs(ref[1], n), err = 0;
    for (int o = 0; o < b.nout; o++)
        for (size_t i = skip; i < n - k; i++) {
            if (oversample <= 1) ck_assert(ob[o][i] == ref[o][k + i]);
            err = fmax(err, fabs(ob[o][i] - ref[o][k + i]));
        }
    REPORT("state transfer M=%d: max error %.3g (peak %.3g)\n", oversample, err, peak);
    ck_assert(err <= 1e-12 * peak);
    free(in);
    free(eta);
    free(etad);
    free(e2);
    free(ed2);
    outs_free(ref, a.nout);
    outs_free(oa, a.nout);
    outs_free(ob, b.nout);
    rig_free(&a);
    rig_free(&b);
}

START_TEST(state_transfer) { state_transfer_case(1); }
END_TEST
START_TEST(state_transfer_oversampled) { state_transfer_case(2); }
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 11. Light changes in place (reissner_synth_retune): a synth planned for scene 1 and retuned to */
/*     scene 2 (another strike point, listening points and loss) renders what a synth planned for */
/*     scene 2 renders: the same resonator designs, projections and output coefficients         */
/*     (order 1: to 1e-14 of the peak, the same operations; the Volterra runtime at order 2: 1e-12,  */
/*     its moved load and output points differ from fresh ones by the rounding of X).  A ringing */
/*     state is kept; heavy changes are refused, naming the key, with nothing changed.            */

static void retune_case(int order)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s1 = scene_base(), s2;
    listen(&s1, "0.3, 0", "b2, support.f2");
    sset(&s1, "synth.modes", "10");
    if (order > 1) {
        sset_d(&s1, "synth.order", order);
        listen(&s1, "0.3, 0", "b2.acc, support.f1");
        /* the source interval fixed: the auto one is measured on each scene's own strike, and
         * a retune keeps the plan's */
        sset(&s1, "synth.source_interval", "4");
    }
    s2 = s1;
    sset(&s2, "excite.position", "0.23");
    sset(&s2, "listen.position", "0.41, 0");
    /* (order 1 reads b2 and support.f2; order 2 b2.acc and the axial support.f1) */
    sset(&s2, "loss.sigma0", "3.5");
    sset(&s2, "loss.sigma1", "2e-9");
    const size_t n = 1500;
    double *in = calloc(n, sizeof *in);
    for (size_t i = 0; i < 30; i++) in[i] = reissner_strike_force(i / 48000.0, 0.5, 30 / 48000.0);
    double **ref = render(&s2, in, n);
    rig a = rig_make(&s1);
    ck_assert_msg(reissner_synth_retune(a.s, &s2, err) == REISSNER_OK, "%s", err);
    ck_assert(reissner_synth_scene(a.s)->excite_position == 0.23);
    ck_assert_ptr_eq(reissner_synth_model(a.s), a.m);
    double **o = outs_alloc(a.nout, n);
    ck_assert_int_eq(reissner_synth_process(a.s, in, o, n), REISSNER_OK);
    for (int c = 0; c < a.nout; c++) {
        double pk = maxabs(ref[c], n), e = 0;
        for (size_t i = 0; i < n; i++) e = fmax(e, fabs(o[c][i] - ref[c][i]));
        REPORT("retune order %d out %d: max diff %.3g of peak %.3g\n", order, c, e, pk);
        ck_assert(pk > 0);
        ck_assert_msg(e <= (order > 1 ? 1e-12 : 1e-14) * pk, "out %d: %g of %g", c, e, pk);
    }
    /* ringing: the state is kept across a retune back to scene 1 */
    const int nm = a.mb->n;
    double *e1 = calloc((size_t)nm, sizeof *e1), *d1 = calloc((size_t)nm, sizeof *d1),
           *e2 = calloc((size_t)nm, sizeof *e2), *d2 = calloc((size_t)nm, sizeof *d2);
    ck_assert_int_eq(reissner_synth_get_state(a.s, 1, e1, d1), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_retune(a.s, &s1, err), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_get_state(a.s, 1, e2, d2), REISSNER_OK);
    for (int j = 0; j < nm; j++) ck_assert(e1[j] == e2[j] && d1[j] == d2[j]);
    /* heavy changes: refused, naming the key; the light settings stay */
    reissner_scene h = s2;
    sset(&h, "string.tension", "71");
    ck_assert_int_eq(reissner_synth_retune(a.s, &h, err), REISSNER_EUNSUP);
    ck_assert_msg(strstr(err, "string.tension") != NULL, "%s", err);
    ck_assert(reissner_synth_scene(a.s)->excite_position == s1.excite_position);
    h = s2;
    sset(&h, "listen.quantity", "b3, support.f2");
    ck_assert_int_eq(reissner_synth_retune(a.s, &h, err), REISSNER_EUNSUP);
    ck_assert_msg(strstr(err, "listen.quantity") != NULL, "%s", err);
    h = s2;
    sset(&h, "synth.cutoff", "9000");
    ck_assert_int_eq(reissner_synth_retune(a.s, &h, err), REISSNER_EUNSUP);
    ck_assert_msg(strstr(err, "synth.cutoff") != NULL, "%s", err);
    ck_assert_int_eq(reissner_synth_retune(NULL, &s2, err), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_retune(a.s, NULL, err), REISSNER_EINVAL);
    free(e1);
    free(d1);
    free(e2);
    free(d2);
    free(in);
    outs_free(ref, a.nout);
    outs_free(o, a.nout);
    rig_free(&a);
}

START_TEST(retune_light) { retune_case(1); }
END_TEST
START_TEST(retune_light_volterra) { retune_case(2); }
END_TEST

/* ------------------------------------------------------------------------------------------ */
/* 12. Modal truncation (MATH §6, §8): the distance between renderings at K and at the full    */
/*     cutoff set (64 modes) falls as K grows (4, 8, 16, 32), for a displacement (b2 at 0.3) and */
/*     the support force (whose modal series converges slowest), on the default strike.         */

START_TEST(modal_truncation_decreases)
{
    reissner_scene s = scene_base();
    sset(&s, "excite.kind", "strike");
    listen(&s, "0.3, 0", "b2, support.f2");
    const size_t n = 2400;
    double *in = calloc(n, sizeof *in);
    reissner_scene_excitation(&s, 48000, 0, n, in);
    double **ref = render(&s, in, n);
    static const int Ks[] = {4, 8, 16, 32};
    double prev[2] = {INFINITY, INFINITY};
    for (size_t a = 0; a < 4; a++) {
        reissner_scene t = s;
        sset_d(&t, "synth.modes", Ks[a]);
        double **y = render(&t, in, n);
        for (int c = 0; c < 2; c++) {
            double e = 0, r = 0;
            for (size_t i = 0; i < n; i++) {
                e += (y[c][i] - ref[c][i]) * (y[c][i] - ref[c][i]);
                r += ref[c][i] * ref[c][i];
            }
            double db = 10 * log10(e / r);
            REPORT("modal truncation K = %d, output %d: %.1f dB\n", Ks[a], c, db);
            ck_assert_msg(db < prev[c] - 1.0, "K = %d output %d: %.2f dB, not below %.2f", Ks[a],
                          c, db, prev[c]);
            prev[c] = db;
        }
        outs_free(y, 2);
    }
    outs_free(ref, 2);
    free(in);
}
END_TEST

Suite *synth_suite(void)
{
    Suite *s = suite_create("synth");
    TCase *tc = tcase_create("order1");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, one_mode_zoh);
    tcase_add_test(tc, one_mode_foh);
    tcase_add_test(tc, decay_rates);
    tcase_add_test(tc, superposition_time_invariance);
    tcase_add_test(tc, reciprocity);
    tcase_add_test(tc, energy_undamped);
    tcase_add_test(tc, energy_damped);
    tcase_add_test(tc, outputs_derivatives);
    tcase_add_test(tc, support_lever_rule);
    tcase_add_test(tc, sample_rate_independence);
    tcase_add_test(tc, api_bad_arguments);
    tcase_add_test(tc, long_silence);
    tcase_add_test(tc, state_transfer);
    tcase_add_test(tc, state_transfer_oversampled);
    tcase_add_test(tc, retune_light);
    tcase_add_test(tc, retune_light_volterra);
    tcase_add_test(tc, modal_truncation_decreases);
    suite_add_tcase(s, tc);
    return s;
}

/* The order-2 Volterra kernel in the frequency domain (MATH §5): a two-tone input must give the
 * time-domain runtime's components at f1 + f2 and f2 − f1 as predicted by
 *   H2(s1, s2) = H1(s1 + s2) · [−projected quadratic form of the order-1 responses to e^{s1 t},
 *   e^{s2 t}],   H1_j(s) = 1/(s² + 2σ_j s + ω_j²).
 * The prediction is built here independently of the runtime's code path: its own Gauss–Legendre
 * rule, mode shapes summed point by point (reissner_mode_eval), the jets of jets.h for the
 * pointwise quadratic form (itself tested against the exact operator), complex polarisation, and
 * the continuous-time H1.  The runtime instead integrates the resonators in time at 2 × 48 kHz
 * with FOH sources and decimates. */
#include <complex.h>
#include <string.h>
#include <gsl/gsl_integration.h>
#include "testutil.h"
#include "reissner/jets.h"
#include "reissner/synth.h"

#define PI 3.14159265358979323846

typedef struct {
    const reissner_model *m;
    const reissner_modal *mb;
    int np;
    double *X, *w;
} kctx;

/* The modal order-2 source g2 (n entries) for real order-1 data: modal (η, η̇, η̈) and force F. */
static void order2_source(const kctx *c, const double *x, const double *xd, const double *xa,
                          double F, double *g)
{
    const reissner_modal *mb = c->mb;
    const reissner_scene *s = reissner_model_scene(c->m);
    const int n = mb->n;
    memset(g, 0, (size_t)n * sizeof(double));
    for (int p = 0; p <= c->np; p++) { /* p = np: the load node */
        int load = p == c->np;
        double X = load ? s->excite_position * mb->beam.L : c->X[p];
        reissner_jetpoint jp;
        memset(&jp, 0, sizeof jp);
        for (int j = 0; j < n; j++) {
            double phi[6], dphi[6], ddphi[6];
            reissner_mode_eval(mb, j, X, phi, dphi, ddphi);
            for (int q = 0; q < 6; q++) {
                jp.u.c[1][q] += x[j] * phi[q];
                jp.du.c[1][q] += x[j] * dphi[q];
                jp.ddu.c[1][q] += x[j] * ddphi[q];
                jp.ut.c[1][q] += xd[j] * phi[q];
                jp.utt.c[1][q] += xa[j] * phi[q];
            }
        }
        reissner_jet6 P, Q;
        if (!load) {
            reissner_jet_weak_vectors(&mb->beam, 2, &jp, NULL, &P, &Q);
        } else {
            reissner_jetload ld;
            memset(&ld, 0, sizeof ld);
            for (int q = 0; q < 3; q++) ld.f[q] = F * s->excite_direction[q];
            reissner_jet6 W;
            reissner_jet_load_wrench(2, &jp.u, &ld, &W);
            reissner_jet6_dexp_neg_T(2, &jp.u, &W, &P);
            for (int q = 0; q < 6; q++) P.c[2][q] = -P.c[2][q], Q.c[2][q] = 0;
        }
        double wp = load ? 1.0 : c->w[p];
        for (int j = 0; j < n; j++) {
            double phi[6], dphi[6];
            reissner_mode_eval(mb, j, X, phi, dphi, NULL);
            double r = 0;
            for (int q = 0; q < 6; q++) r += phi[q] * P.c[2][q] + dphi[q] * Q.c[2][q];
            g[j] -= wp * r;
        }
    }
}

/* Complex bilinear form B(a, b) by real polarisation of the quadratic source. */
static void bilinear(const kctx *c, const double complex *xa_, const double complex *xb_,
                     double complex Fa, double complex Fb, double w_a, double w_b,
                     double complex *out)
{
    const int n = c->mb->n;
    double *tmp[3], *q0 = calloc((size_t)n, sizeof(double)), *qa = calloc((size_t)n, sizeof(double)),
           *qb = calloc((size_t)n, sizeof(double));
    for (int k = 0; k < 3; k++) tmp[k] = calloc((size_t)n * 2, sizeof(double));
    /* B(x, y) = ½ [Q(x + y) − Q(x) − Q(y)] for real x, y; fields e^{iωt}: η̇ = iω η, η̈ = −ω² η */
    double complex *res = calloc((size_t)n, sizeof(double complex));
    for (int part = 0; part < 4; part++) {
        int ia = part & 1, ib = part >> 1; /* take Re (0) or Im (1) of each */
        double *X1 = tmp[0], *V1 = tmp[0] + n, *A1 = tmp[1], *X2 = tmp[1] + n, *V2 = tmp[2], *A2 = tmp[2] + n;
        for (int j = 0; j < n; j++) {
            double complex ya = xa_[j], yb = xb_[j];
            double complex va = I * w_a * ya, vb = I * w_b * yb, aa = -w_a * w_a * ya, ab = -w_b * w_b * yb;
            X1[j] = ia ? cimag(ya) : creal(ya);
            V1[j] = ia ? cimag(va) : creal(va);
            A1[j] = ia ? cimag(aa) : creal(aa);
            X2[j] = ib ? cimag(yb) : creal(yb);
            V2[j] = ib ? cimag(vb) : creal(vb);
            A2[j] = ib ? cimag(ab) : creal(ab);
        }
        double F1 = ia ? cimag(Fa) : creal(Fa), F2 = ib ? cimag(Fb) : creal(Fb);
        double *sx = calloc((size_t)n, sizeof(double)), *sv = calloc((size_t)n, sizeof(double)),
               *sa = calloc((size_t)n, sizeof(double));
        for (int j = 0; j < n; j++) sx[j] = X1[j] + X2[j], sv[j] = V1[j] + V2[j], sa[j] = A1[j] + A2[j];
        order2_source(c, sx, sv, sa, F1 + F2, q0);
        order2_source(c, X1, V1, A1, F1, qa);
        order2_source(c, X2, V2, A2, F2, qb);
        /* Re·Re − Im·Im real part, Re·Im + Im·Re imaginary part */
        double complex wgt = part == 0 ? 1.0 : part == 3 ? -1.0 : I;
        for (int j = 0; j < n; j++) res[j] += wgt * 0.5 * (q0[j] - qa[j] - qb[j]);
        free(sx);
        free(sv);
        free(sa);
    }
    memcpy(out, res, (size_t)n * sizeof(double complex));
    free(res);
    free(q0);
    free(qa);
    free(qb);
    for (int k = 0; k < 3; k++) free(tmp[k]);
}

/* Tolerance 0.5% of the component (measured 6e-4 at f1 + f2, 4e-4 at f2 − f1): the FOH reconstruction of the tones and of the sources
 * (≈ (ωh)²/12 ≈ 1e-4), the decimator ripple (1e-6), the residual transient after 0.15 s at
 * σ ≥ 300/s (e^{−45}), and the DFT window (integer periods: exact) are far below; the margin
 * covers the modes that the runtime treats quasi-statically (the order-1 shear branch, axial modes
 * above the internal band) and the prediction leaves out or treats exactly: (Ω/ω)² ≈ 1e-3. */
START_TEST(kernel_two_tone)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s;
    reissner_scene_default(&s);
    const char *kv[][2] = {{"synth.modes", "6"},       {"synth.order", "2"},
                           {"synth.oversample", "2"},  {"loss.sigma0", "300"},
                           {"loss.sigma1", "1e-8"},    {"excite.kind", "signal"},
                           {"excite.hold", "foh"},     {"listen.quantity", "b1,b2"},
                           {"listen.position", "0.3"}, {"excite.position", "0.37"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        ck_assert_msg(reissner_scene_set(&s, kv[i][0], kv[i][1], err) == 0, "%s", err);
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    const double fs = 48000, fa = 300, fb = 460, A = 0.5;
    enum { NT = 9600, NW = 2400 }; /* 0.2 s, analysis over the last 50 ms (15, 23, 38, 8 periods) */
    static double in[NT], y[4][NT];
    for (int t = 0; t < NT; t++) in[t] = A * (cos(2 * PI * fa * t / fs) + cos(2 * PI * fb * t / fs));
    double *outs[4] = {y[0], y[1], y[2], y[3]}; /* b1[1], b1[2], b2[1], b2[2] */
    ck_assert_int_eq(reissner_synth_process_orders(sy, in, outs, NT), REISSNER_OK);
    int lat = reissner_synth_latency(sy);

    /* prediction */
    const reissner_modal *mb = reissner_model_modal(m);
    const int n = mb->n;
    kctx c = {m, mb, 160, NULL, NULL};
    c.X = calloc((size_t)c.np, sizeof(double));
    c.w = calloc((size_t)c.np, sizeof(double));
    gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc((size_t)c.np);
    for (int p = 0; p < c.np; p++) gsl_integration_glfixed_point(0, mb->beam.L, (size_t)p, &c.X[p], &c.w[p], gl);
    gsl_integration_glfixed_table_free(gl);
    double complex *Ua = calloc((size_t)n, sizeof *Ua), *Ub = calloc((size_t)n, sizeof *Ub),
                   *Uac = calloc((size_t)n, sizeof *Uac), *G = calloc((size_t)n, sizeof *G);
    double wa = 2 * PI * fa, wb = 2 * PI * fb;
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &mb->modes[j];
        double pj = reissner_model_projection(m, j);
        double complex sa = I * wa, sb = I * wb;
        Ua[j] = md->dynamic ? pj * A / (sa * sa + 2 * md->sigma * sa + md->omega * md->omega) : 0;
        Ub[j] = md->dynamic ? pj * A / (sb * sb + 2 * md->sigma * sb + md->omega * md->omega) : 0;
        Uac[j] = conj(Ua[j]);
    }
    const double freqs[2] = {fa + fb, fb - fa};
    for (int comb = 0; comb < 2; comb++) {
        if (comb == 0) bilinear(&c, Ua, Ub, A, A, wa, wb, G);
        else bilinear(&c, Ub, Uac, A, A, wb, -wa, G);
        double W = 2 * PI * freqs[comb];
        double complex Y = 0;
        for (int j = 0; j < n; j++) {
            const reissner_mode *md = &mb->modes[j];
            double complex sW = I * W;
            double complex H = 1.0 / (sW * sW + 2 * md->sigma * sW + md->omega * md->omega);
            Y += reissner_model_output_coef(m, 0, j) * H * G[j];
        }
        /* measured: DFT of the order-2 part of b1 over the last NW samples, times shifted by the
         * decimator latency */
        double complex Ym = 0;
        for (int t = NT - NW; t < NT; t++) Ym += y[1][t] * cexp(-I * W * (t - lat) / fs);
        Ym *= 2.0 / NW;
        double rel = cabs(Ym - Y) / cabs(Y);
        if (getenv("REISSNER_VERBOSE"))
            printf("H2 at %.0f Hz: predicted %.6e%+.6ei, measured %.6e%+.6ei, rel. error %.2e\n",
                   freqs[comb], creal(Y), cimag(Y), creal(Ym), cimag(Ym), rel);
        ck_assert_msg(rel < 5e-3, "H2 at %.0f Hz: relative error %.3g", freqs[comb], rel);
    }
    /* parity: the order-2 part of the transverse b2 is zero */
    for (int t = 0; t < NT; t++) ck_assert_msg(y[3][t] == 0.0, "b2 order 2 at %d: %g", t, y[3][t]);
    free(Ua);
    free(Ub);
    free(Uac);
    free(G);
    free(c.X);
    free(c.w);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

Suite *kernel_suite(void)
{
    Suite *s = suite_create("kernel");
    TCase *tc = tcase_create("h2");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, kernel_two_tone);
    suite_add_tcase(s, tc);
    return s;
}

/* Tests of the Volterra runtime (orders 2, 3; MATH §5, §6), against independent truth: the
 * exact reference solver (same internal rate, same held input, same decimator), the homogeneity
 * law u_n(c f) = cⁿ u_n(f), parity (odd orders transverse, even orders axial) and planarity. */
#include <string.h>
#include "testutil.h"
#include "reissner/decimator.h"
#include "reissner/reference.h"
#include "reissner/synth.h"
#include "strategy.h"
#include "volterra.h"

static reissner_scene base(const char *amp, int order)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "synth.modes", "8");
    tu_set(&s, "synth.oversample", "3");
    tu_set(&s, "excite.amplitude", amp);
    char o[16];
    snprintf(o, sizeof o, "%d", order);
    tu_set(&s, "synth.order", o);
    tu_set(&s, "listen.quantity", "support.f2,support.f1");
    tu_set(&s, "listen.position", "0,0");
    return s;
}

enum { NS = 480 }; /* 10 ms at 48 kHz */

/* Per-order outputs of the synth: y[o][k][t]. */
static void run_orders(const reissner_scene *s, double y[2][3][NS], int *latency)
{
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    int N = s->order;
    double *outs[6];
    for (int o = 0; o < 2; o++)
        for (int k = 0; k < N; k++) outs[o * N + k] = y[o][k];
    static double in[NS];
    reissner_scene_excitation(s, s->sample_rate, 0, NS, in);
    ck_assert_int_eq(reissner_synth_process_orders(sy, in, outs, NS), REISSNER_OK);
    *latency = reissner_synth_latency(sy);
    reissner_synth_free(sy);
    reissner_model_free(m);
}

/* u_n(c f) = cⁿ u_n(f): each order's part scales with the n-th power of the input, to rounding
 * (1e-9 of the part's peak: the jets are exact polynomials; rounding of the quadrature sums). */
START_TEST(volterra_homogeneity)
{
    static double a[2][3][NS], b[2][3][NS];
    int lat;
    reissner_scene s1 = base("0.1", 3), s2 = base("0.25", 3);
    /* one source interval for both (auto measures it per amplitude): the cubic chunks too */
    tu_set(&s1, "synth.source_interval", "3");
    tu_set(&s2, "synth.source_interval", "3");
    run_orders(&s1, a, &lat);
    run_orders(&s2, b, &lat);
    for (int o = 0; o < 2; o++)
        for (int k = 0; k < 3; k++) {
            double c = pow(2.5, k + 1), pk = 0, e = 0;
            for (int t = 0; t < NS; t++) {
                pk = fmax(pk, fabs(b[o][k][t]));
                e = fmax(e, fabs(b[o][k][t] - c * a[o][k][t]));
            }
            if (tu_verbose()) printf("homogeneity: channel %d order %d: peak %.3e, err %.3e\n", o, k + 1, pk, e);
            /* parity: support.f2 (transverse) has only odd orders, support.f1 only even */
            int zero = (o == 0) == (k == 1);
            if (zero) ck_assert_msg(pk < 1e-12 * 0.3, "channel %d order %d must vanish: %g", o, k + 1, pk);
            else ck_assert_msg(e <= 1e-9 * pk, "channel %d order %d: %.3g of %.3g", o, k + 1, e, pk);
        }
}
END_TEST

/* Against the exact reference at small amplitudes: the reference is fed the same held input at
 * the internal rate (3 × 48 kHz) and decimated by the same filter.  The relative error of the
 * transverse support force falls as F² for orders 1–2 and F⁴ for order 3; of the axial force
 * as F² for orders 2–3 (MATH §5: 2⌈N/2⌉, 2⌊N/2⌋).  Two amplitudes a factor 3 apart: slopes
 * in dB per decade, asserted within ±10 for orders 1, 2 and above 60 for order 3 (measured
 * 40.0, 39.9, 78); order 3 beats order 1 by more than 40 dB at 0.3 N. */
static void errors(const char *amp, double err[3][2])
{
    reissner_scene s = base(amp, 3);
    /* the runtime's own error (synth.tolerance: its source interval) far below the series'
     * truncation at 0.1 N, whose law this measures */
    tu_set(&s, "synth.tolerance", "-100");
    static double y[3][2][3][NS];
    int lat[4] = {0};
    for (int N = 1; N <= 3; N++) {
        reissner_scene sn = s;
        char o[16];
        snprintf(o, sizeof o, "%d", N);
        tu_set(&sn, "synth.order", o);
        run_orders(&sn, y[N - 1], &lat[N]);
    }
    /* the reference at the internal rate (it holds the input and decimates by the same filter) */
    char errs[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, errs) == 0, "%s", errs);
    /* the synth's delay: the reference's (the same decimator), plus a source interval's chunk
     * (D12) */
    const int dd = reissner_reference_latency(r);
    for (int N = 1; N <= 3; N++) ck_assert(lat[N] >= dd && lat[N] < dd + 16);
    static double in[NS], ref[2][NS];
    reissner_scene_excitation(&s, 48000, 0, NS, in);
    double *zo[2] = {ref[0], ref[1]};
    reissner_reference_process(r, in, zo, NS);
    reissner_reference_free(r);
    for (int N = 1; N <= 3; N++)
        for (int o = 0; o < 2; o++) {
            double e = 0, sref = 0;
            const int sh = lat[N] - dd;
            for (int t = 0; t + sh < NS; t++) {
                double sum = 0;
                for (int k = 0; k < N; k++) sum += y[N - 1][o][k][t + sh];
                e += (sum - ref[o][t]) * (sum - ref[o][t]);
                sref += ref[o][t] * ref[o][t];
            }
            err[N - 1][o] = 10 * log10(e / sref);
        }
}

START_TEST(volterra_against_reference)
{
    double lo[3][2], hi[3][2], big[3][2];
    errors("0.1", lo);
    errors("0.3", hi);
    errors("1.0", big);
    const char *nm[2] = {"support.f2", "support.f1"};
    for (int N = 1; N <= 3; N++)
        for (int o = 0; o < 2; o++)
            if (tu_verbose())
                printf("vs reference: order %d %s: %.1f dB at 0.1 N, %.1f dB at 0.3 N (slope %.1f "
                       "dB/decade)\n",
                       N, nm[o], lo[N - 1][o], hi[N - 1][o],
                       (hi[N - 1][o] - lo[N - 1][o]) / log10(3.0));
    /* order 3's transverse error at 0.1 N (−130 dB) sits on the reference's rounding floor:
     * its slope is taken between 0.3 N and 1 N */
    double sl = (hi[0][0] - lo[0][0]) / log10(3.0), s3 = (big[2][0] - hi[2][0]) / log10(1.0 / 0.3);
    if (tu_verbose())
        printf("vs reference at 1 N: order 1 %.1f dB, order 3 %.1f dB (transverse); order 2 axial "
               "%.1f dB; order-3 slope %.1f\n", big[0][0], big[2][0], big[1][1], s3);
    /* MATH §5: the error falls as F^(2⌈N/2⌉) on the transverse output and F^(2⌊N/2⌋) on the
     * axial one; fitted exponents (slope in dB/decade over 20) within ±0.1 (measured 2.00, 2.00,
     * 1.99, 1.99 and 3.99) */
    const double dec = log10(3.0);
    const double ex[5] = {sl / 20, (hi[1][0] - lo[1][0]) / dec / 20, (hi[1][1] - lo[1][1]) / dec / 20,
                          (hi[2][1] - lo[2][1]) / dec / 20, s3 / 20};
    const double want[5] = {2, 2, 2, 2, 4};
    const char *what[5] = {"order 1 transverse", "order 2 transverse", "order 2 axial",
                           "order 3 axial", "order 3 transverse (0.3 -> 1 N)"};
    for (int i = 0; i < 5; i++)
        ck_assert_msg(fabs(ex[i] - want[i]) <= 0.1, "%s: exponent %.3f (%g expected)", what[i],
                      ex[i], want[i]);
    /* order 3 beats order 1 on the transverse force at every amplitude of the weakly nonlinear
     * range (the Kirchhoff–Carrier ratio is below 1 up to ~0.45 N here, and order 3 still wins
     * at 1 N) */
    ck_assert_msg(lo[2][0] < lo[0][0] - 40, "order 3 must beat order 1 at 0.1 N");
    ck_assert_msg(hi[2][0] < hi[0][0] - 40, "order 3 must beat order 1 on the transverse force");
    ck_assert_msg(big[2][0] < big[0][0], "order 3 must beat order 1 at 1 N too");
    ck_assert_msg(hi[1][1] < -50, "order 2 axial force vs reference %.1f dB", hi[1][1]);
}
END_TEST

/* With every family forced on, a planar strike (force along e2) keeps the motion planar at
 * every order: the out-of-plane (b3, a2) and torsion (a1) components stay exactly zero (the
 * mirror x3 → −x3 is a symmetry of the input), while b1 (even orders) and b2 (odd) do not. */
START_TEST(volterra_planar_strike)
{
    reissner_scene s = base("0.3", 3);
    tu_set(&s, "synth.families", "all");
    tu_set(&s, "listen.quantity", "b3,a2,a1,b1,b2");
    tu_set(&s, "listen.position", "0.3");
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    static double in[NS], y[5][NS];
    double *o[5] = {y[0], y[1], y[2], y[3], y[4]};
    reissner_scene_excitation(&s, 48000, 0, NS, in);
    ck_assert_int_eq(reissner_synth_process(sy, in, o, NS), REISSNER_OK);
    double pk[5] = {0};
    for (int c = 0; c < 5; c++)
        for (int t = 0; t < NS; t++) pk[c] = fmax(pk[c], fabs(y[c][t]));
    if (tu_verbose()) printf("planar: peaks b3 %g a2 %g a1 %g b1 %g b2 %g\n", pk[0], pk[1], pk[2], pk[3], pk[4]);
    for (int c = 0; c < 3; c++) ck_assert_msg(pk[c] == 0.0, "component %d: %g", c, pk[c]);
    ck_assert(pk[3] > 0 && pk[4] > 0);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

/* The Kirchhoff–Carrier convergence indicator: quadratic in the input (the mean slope² of the
 * order-1 state, scaling law to rounding), the same at orders 1 and 3 (it reads order 1 only),
 * and infinite — a warning — for an undamped run (MATH §5). */
static reissner_synth_status kc_run(const char *amp, int order, int undamped)
{
    reissner_scene s = base(amp, order);
    if (undamped) tu_set(&s, "loss.sigma0", "0"), tu_set(&s, "loss.sigma1", "0");
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    static double in[NS], y[2][NS];
    double *o[2] = {y[0], y[1]};
    reissner_scene_excitation(&s, 48000, 0, NS, in);
    reissner_synth_process(sy, in, o, NS);
    reissner_synth_status st;
    reissner_synth_get_status(sy, &st);
    reissner_synth_free(sy);
    reissner_model_free(m);
    return st;
}

START_TEST(volterra_convergence_indicator)
{
    reissner_synth_status a = kc_run("0.3", 1, 0), b = kc_run("0.9", 1, 0), c = kc_run("0.3", 3, 0);
    if (tu_verbose()) printf("kc: 0.3 N %.6g, 0.9 N %.6g, order 3 %.6g\n", a.kc_ratio, b.kc_ratio, c.kc_ratio);
    ck_assert(a.kc_ratio > 0 && isfinite(a.kc_ratio));
    ck_assert_rel(b.kc_ratio / a.kc_ratio, 9.0, 1e-9, 0);
    ck_assert_rel(c.kc_ratio, a.kc_ratio, 1e-6, 0); /* order 1's state, oversampled or not */
    /* ρ31 is the ratio of the order-3 and order-1 energy norms: it scales as F² exactly */
    reissner_synth_status d = kc_run("0.9", 3, 0);
    if (tu_verbose()) printf("rho31: 0.3 N %.6g, 0.9 N %.6g\n", c.rho31, d.rho31);
    ck_assert(c.rho31 > 0 && a.rho31 == 0);
    ck_assert_rel(d.rho31 / c.rho31, 9.0, 1e-9, 0);
    reissner_synth_status u = kc_run("0.3", 3, 1);
    ck_assert_msg(isinf(u.kc_ratio_max) && u.kc_warnings > 0, "undamped run must warn");
}
END_TEST

/* The quasi-static modes matter (MATH §6, residual flexibility): at 16 kHz (internal 48 kHz)
 * the axial modes above 21.6 kHz are quasi-static; dropping them (synth.quasistatic = off) must
 * break the agreement of the order-2 axial force with the reference, keeping them must not. */
static double axial_error(int qs_on)
{
    reissner_scene s = base("0.3", 2);
    tu_set(&s, "synth.sample_rate", "16000");
    if (!qs_on) tu_set(&s, "synth.quasistatic", "off");
    enum { N16 = 320 }; /* 20 ms */
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    int nqs = 0;
    for (int j = 0; j < reissner_model_modal(m)->n; j++)
        nqs += reissner_model_modal(m)->modes[j].family == REISSNER_FAM_AXIAL &&
               !reissner_model_modal(m)->modes[j].dynamic;
    ck_assert_int_gt(nqs, 5);
    static double in[N16], y[2][N16], ref[2][N16];
    static int have_ref = 0, ref_delay = 0; /* the reference is the same for both calls */
    double *yo[2] = {y[0], y[1]}, *zo[2] = {ref[0], ref[1]};
    reissner_scene_excitation(&s, 16000, 0, N16, in);
    reissner_synth_process(sy, in, yo, N16);
    if (!have_ref) {
        reissner_scene sr = s;
        tu_set(&sr, "synth.quasistatic", "on");
        reissner_reference *r;
        ck_assert_msg(reissner_reference_create(&sr, &r, err) == 0, "%s", err);
        ref_delay = reissner_reference_latency(r);
        reissner_reference_process(r, in, zo, N16);
        reissner_reference_free(r);
        have_ref = 1;
    }
    double e = 0, sref = 0;
    /* the synth's delay beyond the reference's (a source interval's chunk, D12) */
    const int extra = reissner_synth_latency(sy) - ref_delay;
    ck_assert(extra >= 0 && extra < 16);
    for (int t = 0; t + extra < N16; t++)
        e += pow(y[1][t + extra] - ref[1][t], 2), sref += ref[1][t] * ref[1][t];
    reissner_synth_free(sy);
    reissner_model_free(m);
    return 10 * log10(e / sref);
}

START_TEST(volterra_quasistatic_modes_matter)
{
    double on = axial_error(1), off = axial_error(0);
    if (tu_verbose()) printf("quasi-static axial modes: kept %.1f dB, dropped %.1f dB\n", on, off);
    ck_assert_msg(on < -40, "with the quasi-static modes: %.1f dB", on);
    ck_assert_msg(off > on + 20, "dropping them must break the agreement: %.1f vs %.1f dB", off, on);
}
END_TEST

/* The evaluation strategies agree (MATH §6: "all exact for the truncated modal system and
 * required to agree to ~1e-12"): Gauss–Legendre quadrature against the r2r transforms on the
 * uniform grid, per order, on point loads: a planar strike (string.twist = fixed: the torsion
 * family is absent, so the transforms are exact) and, with twist = free, an oblique force and a
 * torque that reach every family.  Tolerance 1e-12 of each order's peak: both rules integrate
 * the same trigonometric integrand exactly, so they differ by rounding of sums of ~150–300
 * terms.  Measured: 1e-15 … 1e-13 of each channel's peak (up to 1e-11 of an order-3 part that is
 * 200× smaller than the channel).  The scale is the channel's largest order: an order that is
 * physically ~1e-16 of it (e.g. twist at order 2 from an oblique force) is pure rounding. */
static void strategy_case(const char *const (*kv)[2], int nkv, const char *quantities,
                          const char *positions, const char *second)
{
    enum { NT = 240 };
    static double y[2][8 * 3][NT];
    int N = 0, nout = 0;
    for (int strat = 0; strat < 2; strat++) {
        reissner_scene s = base("1", 3);
        for (int i = 0; i < nkv; i++) tu_set(&s, kv[i][0], kv[i][1]);
        tu_set(&s, "listen.quantity", quantities);
        tu_set(&s, "listen.position", positions);
        tu_set(&s, "synth.strategy", strat ? second : "quadrature");
        char err[REISSNER_ERRLEN];
        reissner_model *m;
        reissner_synth *sy;
        ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
        ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
        int npts;
        ck_assert_int_eq(rs_strategy_choose(reissner_model_modal(m), reissner_model_scene(m), &npts)->id,
                         !strat                      ? REISSNER_STRATEGY_QUADRATURE
                         : !strcmp(second, "tensor") ? REISSNER_STRATEGY_TENSOR
                                                     : REISSNER_STRATEGY_FFT);
        N = s.order;
        nout = reissner_model_n_outputs(m);
        ck_assert(nout * N <= 24);
        if (strat && !strcmp(second, "tensor") && tu_verbose()) reissner_model_print_summary(m, stdout);
        double *o[24];
        for (int i = 0; i < nout * N; i++) o[i] = y[strat][i];
        static double in[NT];
        reissner_scene_excitation(&s, s.sample_rate, 0, NT, in);
        ck_assert_int_eq(reissner_synth_process_orders(sy, in, o, NT), REISSNER_OK);
        reissner_synth_free(sy);
        reissner_model_free(m);
    }
    for (int o = 0; o < nout; o++) {
        double pk = 0; /* the channel's scale: its largest order's peak */
        for (int i = o * N; i < (o + 1) * N; i++)
            for (int t = 0; t < NT; t++) pk = fmax(pk, fabs(y[0][i][t]));
        for (int i = o * N; i < (o + 1) * N; i++) {
            double d = 0, pki = 0;
            for (int t = 0; t < NT; t++) {
                pki = fmax(pki, fabs(y[0][i][t]));
                d = fmax(d, fabs(y[0][i][t] - y[1][i][t]));
            }
            if (tu_verbose())
                printf("strategies %s: output %d order %d: peak %.3e, |quadrature - fft| %.3e "
                       "(%.2e of the order, %.2e of the channel)\n",
                       quantities, o, i % N + 1, pki, d, pki > 0 ? d / pki : 0.0,
                       pk > 0 ? d / pk : 0.0);
            ck_assert_msg(d <= 1e-12 * pk, "output %d order %d: difference %g, channel peak %g", o,
                          i % N + 1, d, pk);
        }
    }
}

START_TEST(volterra_strategies_agree)
{
    static const char *const planar[][2] = {{"string.twist", "fixed"}};
    strategy_case(planar, 1, "support.f2,support.f1,b1,b2,x2,support.m3", "0,0,0.3,0.3,0.41,0", "auto");
    /* 24 modes: the uniform grid's fields and projections go through the r2r transforms (fewer
     * wavenumbers take table sums, fieldgrid.c use_direct) */
    static const char *const planar24[][2] = {{"string.twist", "fixed"}, {"synth.modes", "24"}};
    strategy_case(planar24, 2, "support.f2,support.f1,b2", "0,0,0.3", "auto");
    static const char *const oblique[][2] = {{"string.twist", "free"},
                                             {"excite.direction", "0, 1, 0.6"},
                                             {"synth.modes", "5"}};
    strategy_case(oblique, 3, "support.f1,support.f2,support.f3,b1,b3,support.m2",
                  "0,0,0,0.3,0.3,0", "fft");
    /* strategy tensor (order 2): planar and oblique, twist free */
    static const char *const tens_planar[][2] = {{"string.twist", "free"}, {"synth.order", "2"}};
    strategy_case(tens_planar, 2, "support.f1,support.f2,b1,x1", "0,0,0.3,0.41", "tensor");
    static const char *const tens_obl[][2] = {{"string.twist", "free"},
                                              {"excite.direction", "0, 1, 0.6"},
                                              {"synth.order", "2"}, {"synth.modes", "5"}};
    strategy_case(tens_obl, 4, "support.f1,support.f2,support.f3,b1", "0,0,0,0.3", "tensor");
    static const char *const torque[][2] = {{"string.twist", "free"},  {"excite.type", "torque"},
                                            {"excite.direction", "1, 0.5, 0"},
                                            {"excite.amplitude", "0.01"}, {"synth.modes", "5"}};
    strategy_case(torque, 5, "support.f1,support.m1,a1,b2,b3", "0,0,0.3,0.3,0.3", "fft");
}
END_TEST

/* Rates at orders ≥ 2 against the reference's exact rates (0.1 N, 10 ms, 8 modes, 3×): the
 * axial velocity b1.vel and world velocity x1.vel at order 2, the transverse world velocity and
 * acceleration x2.vel, x2.acc at order 3 (tangent propagation through V(a) b).  At 48 kHz every
 * axial mode is a resonator; at 16 kHz (internal 48 kHz) those above 21.6 kHz are quasi-static
 * and their rates come from the held source's slope, η̇ = ġ/ω² (left at 0 they cost b1.vel
 * −14.6 dB against −42.3 dB with them).  Asserted below −40 dB (48 kHz) and −30 dB (16 kHz). */
static void rates_case(double fs, double limit, int qs_rates_expected, double out_db[4])
{
    reissner_scene s = base("0.1", 3);
    char fsb[32];
    snprintf(fsb, sizeof fsb, "%g", fs);
    tu_set(&s, "synth.sample_rate", fsb);
    tu_set(&s, "listen.quantity", "b1.vel,x1.vel,x2.vel,x2.acc");
    tu_set(&s, "listen.position", "0.37,0.37,0.37,0.37");
    const int nq = 4, ord[4] = {2, 2, 3, 3}, ns = (int)(NS * fs / 48000);
    static double y[3][4][3][NS];
    int lat[4] = {0};
    for (int N = 2; N <= 3; N++) {
        reissner_scene sn = s;
        char o[16];
        snprintf(o, sizeof o, "%d", N);
        tu_set(&sn, "synth.order", o);
        char err[REISSNER_ERRLEN];
        reissner_model *m;
        reissner_synth *sy;
        ck_assert_msg(reissner_model_create(&sn, &m, err) == 0, "%s", err);
        ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
        lat[N] = reissner_synth_latency(sy);
        int nqs = 0;
        for (int j = 0; j < reissner_model_modal(m)->n; j++)
            nqs += reissner_model_modal(m)->modes[j].family == REISSNER_FAM_AXIAL &&
                   !reissner_model_modal(m)->modes[j].dynamic;
        ck_assert_int_eq(nqs > 0, qs_rates_expected);
        double *outs[12];
        for (int q = 0; q < nq; q++)
            for (int k = 0; k < N; k++) outs[q * N + k] = y[N - 1][q][k];
        static double in[NS];
        reissner_scene_excitation(&sn, fs, 0, (size_t)ns, in);
        ck_assert_int_eq(reissner_synth_process_orders(sy, in, outs, (size_t)ns), REISSNER_OK);
        reissner_synth_free(sy);
        reissner_model_free(m);
    }
    char errs[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, errs) == 0, "%s", errs);
    const int dd = reissner_reference_latency(r);
    static double in[NS], ref[4][NS];
    reissner_scene_excitation(&s, fs, 0, (size_t)ns, in);
    double *zo[4] = {ref[0], ref[1], ref[2], ref[3]};
    reissner_reference_process(r, in, zo, (size_t)ns);
    reissner_reference_free(r);
    const char *nm[4] = {"b1.vel", "x1.vel", "x2.vel", "x2.acc"};
    for (int q = 0; q < nq; q++) {
        int N = ord[q];
        /* the synth's delay beyond the reference's (a source interval's chunk, D12) */
        const int extra = lat[N] - dd;
        ck_assert(extra >= 0 && extra < 16);
        double e = 0, sr = 0;
        for (int t = 0; t + extra < ns; t++) {
            double sum = 0;
            for (int k = 0; k < N; k++) sum += y[N - 1][q][k][t + extra];
            e += (sum - ref[q][t]) * (sum - ref[q][t]);
            sr += ref[q][t] * ref[q][t];
        }
        double db = 10 * log10(e / sr);
        out_db[q] = db;
        if (tu_verbose()) printf("rates vs reference at %g Hz: %s at order %d: %.1f dB\n", fs, nm[q], N, db);
        ck_assert_msg(db < limit, "%g Hz: %s at order %d: %.1f dB", fs, nm[q], N, db);
    }
}

START_TEST(volterra_rates_against_reference)
{
    double db[4];
    rates_case(48000, -40, 0, db);
    rates_case(16000, -30, 1, db);
}
END_TEST

Suite *volterra_suite(void)
{
    Suite *s = suite_create("volterra");
    TCase *tc = tcase_create("orders");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, volterra_homogeneity);
    tcase_add_test(tc, volterra_planar_strike);
    tcase_add_test(tc, volterra_strategies_agree);
    tcase_add_test(tc, volterra_convergence_indicator);
    if (!tu_quick()) {
        tcase_add_test(tc, volterra_against_reference);
        tcase_add_test(tc, volterra_quasistatic_modes_matter);
        tcase_add_test(tc, volterra_rates_against_reference);
    }
    suite_add_tcase(s, tc);
    return s;
}

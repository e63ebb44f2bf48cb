/* Tests of the renormalised series for strikes out of a principal plane (MATH §10, D28): the
 * degenerate b2/b3 pairs of a round section turned into their principal axes.  Independent truth:
 * the Kirchhoff–Carrier ratio of the pair's Γ (closed form), the exact reference solver, the
 * section's rotational symmetry (a turned strike is the planar one turned), and the state API's
 * round trip. */
#include <string.h>
#include "testutil.h"
#include "reissner/partials.h"
#include "reissner/reference.h"
#include "reissner/synth.h"
#include "internal.h"
#include "model.h"
#include "renorm.h"

/* steel-e2, 8 modes per family, twist fixed, lossless, listening to x2 and x3 at 0.3, its strike
 * turned by `deg` degrees about the string axis: direction (0, cos, sin), amplitude F */
static reissner_scene scene(const char *series, double deg, double F)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "synth.modes", "8");
    tu_set(&s, "string.twist", "fixed");
    tu_set(&s, "loss.sigma0", "0");
    tu_set(&s, "loss.sigma1", "0");
    tu_set(&s, "listen.quantity", "x2, x3");
    tu_set(&s, "listen.position", "0.3, 0.3");
    tu_set(&s, "synth.order", "1");
    tu_set(&s, "synth.series", series);
    char v[96];
    const double a = deg * RS_PI / 180.0;
    snprintf(v, sizeof v, "0 %.17g %.17g", cos(a), deg == 0 ? 0.0 : sin(a));
    tu_set(&s, "excite.direction", v);
    snprintf(v, sizeof v, "%.17g", F);
    tu_set(&s, "excite.amplitude", v);
    return s;
}

/* The synth of s over n samples into y2, y3 (D28 on, or off for the comparison: polar 0) */
static void render(const reissner_scene *s, size_t n, double *y2, double *y3, int polar, int *pairs)
{
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    ck_assert_msg(reissner_model_create(s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    rs_renorm *r = rs_synth_renorm(sy);
    if (r && !polar) rs_renorm_set_polar(r, 0);
    if (pairs) *pairs = rs_renorm_pairs(r);
    double *in = malloc(n * sizeof *in);
    reissner_scene_excitation(s, s->sample_rate, 0, n, in);
    double *out[2] = {y2, y3};
    ck_assert_int_eq(reissner_synth_process(sy, in, out, n), REISSNER_OK);
    free(in);
    reissner_synth_free(sy);
    reissner_model_free(m);
}

/* The exact reference of s over n samples into y2, y3 (at the output rate, order 1: M = 1) */
static void reference_run(const reissner_scene *s, size_t n, double *y2, double *y3)
{
    char err[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(s, &r, err) == 0, "%s", err);
    /* the reference carries both polarisations: b2 and b3 in its mode set */
    const reissner_modal *rb = reissner_reference_modal(r);
    int n2 = 0, n3 = 0;
    for (int j = 0; j < rb->n; j++)
        n2 += rb->modes[j].family == REISSNER_FAM_PLANE2,
        n3 += rb->modes[j].family == REISSNER_FAM_PLANE3;
    ck_assert(n2 > 0);
    ck_assert(s->excite_direction[2] == 0 || n3 == n2);
    double *in = malloc(n * sizeof *in), *op[2] = {y2, y3};
    reissner_scene_excitation(s, s->sample_rate, 0, n, in);
    ck_assert_int_eq(reissner_reference_process(r, in, op, n), REISSNER_OK);
    reissner_reference_stats st;
    reissner_reference_get_stats(r, &st);
    ck_assert_int_eq(st.failures, 0);
    reissner_reference_free(r);
    free(in);
}

/* 10 log10 Σ (a − b)² / Σ b² over two channels */
static double err_db(const double *a2, const double *a3, const double *b2, const double *b3,
                     size_t n)
{
    double e = 0, s = 0;
    for (size_t i = 0; i < n; i++) {
        e += (a2[i] - b2[i]) * (a2[i] - b2[i]) + (a3[i] - b3[i]) * (a3[i] - b3[i]);
        s += b2[i] * b2[i] + b3[i] * b3[i];
    }
    return 10 * log10(e / s);
}

/* Partial 1 of y over [n0, n): the lowest refined partial above 0.6 f_lin within 30 dB of the
 * strongest (as reissner-bench --domain) */
static double partial1(const double *y, size_t n, size_t n0, double fs, double f_lin)
{
    reissner_partials_config c;
    reissner_partials_config_default(&c, fs);
    c.window = 4096;
    while (c.window * 2 <= n - n0) c.window *= 2;
    c.fit_length = n - n0;
    c.max_partials = 16;
    c.threshold_db = 30;
    c.fmin = 0.6 * f_lin;
    c.fmax = 6 * f_lin;
    char err[REISSNER_ERRLEN];
    reissner_analyzer *a;
    ck_assert_msg(reissner_analyzer_create(&c, &a, err) == 0, "%s", err);
    reissner_partial p[16];
    int np = 0;
    ck_assert_msg(reissner_partials_estimate(a, y, n, n0, p, 16, &np, err) == 0, "%s", err);
    reissner_analyzer_free(a);
    ck_assert_int_gt(np, 0);
    return p[0].freq;
}

/* The pairs (D28): a 45° strike reaches b2 and b3, 16 renormalised modes in 8 pairs, whose Γ has
 * the Kirchhoff–Carrier structure of a thin round string: Γ(b2_k, b3_k) = (2/3) Γ(b2_k, b2_k)
 * (the mean tension of the other polarisation against the self-term's extra ½, MATH §10 D20;
 * within 1 %, the tolerance of D20's Kirchhoff–Carrier check) and Γ(b3_k, b3_k) = Γ(b2_k, b2_k)
 * within 1e-6 (the symmetry the pairing checks).  A planar strike has no pair (b3 is not
 * planned), so its renders are those of D21/D22 unchanged. */
START_TEST(rnpolar_pairs)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s = scene("renormalised", 45, 1);
    /* every pair computed (D26 leaves out those the strike cannot hear, e.g. k = 7 at its node,
     * whose Γ_c is then 0) */
    tu_set(&s, "synth.tolerance", "0");
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_model_modal(m);
    ck_assert_int_eq(reissner_model_renormalised(m), 16);
    int found = 0;
    for (int a = 0; a < 16; a++) {
        const int ja = reissner_model_renormalised_mode(m, a);
        if (mb->modes[ja].family != REISSNER_FAM_PLANE2) continue;
        for (int c = 0; c < 16; c++) {
            const int jc = reissner_model_renormalised_mode(m, c);
            if (mb->modes[jc].family != REISSNER_FAM_PLANE3 || mb->modes[jc].k != mb->modes[ja].k)
                continue;
            const double gs = reissner_model_gamma(m, ja, ja), gc = reissner_model_gamma(m, ja, jc);
            TU_REPORT("k = %d: Gamma_c / Gamma_s = %.5f\n", mb->modes[ja].k, gc / gs);
            ck_assert_rel(gc / gs, 2.0 / 3.0, 0.01, 0);
            ck_assert_rel(reissner_model_gamma(m, jc, jc), gs, 1e-6, 0);
            found++;
        }
    }
    ck_assert_int_eq(found, 8);
    reissner_synth *sy;
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    ck_assert_int_eq(rs_renorm_pairs(rs_synth_renorm(sy)), 8);
    reissner_synth_free(sy);
    reissner_model_free(m);
    s = scene("renormalised", 0, 1);
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_int_eq(reissner_model_renormalised(m), 8);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    ck_assert_int_eq(rs_renorm_pairs(rs_synth_renorm(sy)), 0);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

/* The turned strike against the reference and the planar strike (loop: 1 N, 3 N; 0.3 s, 0.1 s
 * quick).  By the section's symmetry the exact motion of a strike at 45° is the planar one
 * turned: x2(45°) = x2(0°) cos 45°, x3(45°) = x2(0°) sin 45°.  Asserted:
 *  - the reference obeys it within −100 dB (measured −195 / −150 dB: its fixed-point
 *    tolerance; the planar reference has neither b3 nor the torsion modes b2·b3 reaches);
 *  - the renormalised engine (D28) obeys it within −150 dB (measured −293 / −274 dB: the turned
 *    pairs carry the planar motion in their u slots, to rounding), where without the turn (D21
 *    with the pair as two modes: each at A/√2, so the self-term counts 5/6 of the true shift,
 *    Γ_s/2 + Γ_c/2 = (5/6) Γ_s) it is −33.7 / −15.3 dB off;
 *  - its error against the 45° reference is that of the planar engine (−50 dB at 1 N, −30 dB at
 *    3 N, as renorm_against_reference; measured −64.0 / −37.9 dB), at least 15 dB better than
 *    without the turn (measured −33.8 / −15.8 dB);
 *  - (0.3 s) the glide of partial 1 of the in-plane displacement within 1 % of the reference's
 *    (measured 0.2 % / 0.15 %: 4.137 / 35.54 against 4.145 / 35.60 cents; without the turn
 *    4.076 / 35.05, 1.7 % / 1.5 % low: the 5/6 of the self-term, diluted by the isotropic mean
 *    tension of the other modes, which makes most of partial 1's shift). */
START_TEST(rnpolar_reference_45)
{
    const size_t NS = tu_quick() ? 4800 : 14400;
    const double F = _i == 0 ? 1.0 : 3.0, lim = _i == 0 ? -50 : -30;
    double *r2 = calloc(NS, sizeof *r2), *r3 = calloc(NS, sizeof *r3),
           *p2 = calloc(NS, sizeof *p2), *p3 = calloc(NS, sizeof *p3),
           *t2 = calloc(NS, sizeof *t2), *t3 = calloc(NS, sizeof *t3),
           *y2 = calloc(NS, sizeof *y2), *y3 = calloc(NS, sizeof *y3),
           *z2 = calloc(NS, sizeof *z2), *z3 = calloc(NS, sizeof *z3),
           *e2 = calloc(NS, sizeof *e2), *e3 = calloc(NS, sizeof *e3),
           *u = calloc(NS, sizeof *u);
    const double c45 = sqrt(0.5);
    reissner_scene s45 = scene("renormalised", 45, F), s0 = scene("renormalised", 0, F);
    /* the reference: 45° and planar, the planar one turned */
    reference_run(&s45, NS, r2, r3);
    reference_run(&s0, NS, p2, p3);
    for (size_t i = 0; i < NS; i++) t2[i] = c45 * p2[i], t3[i] = c45 * p2[i];
    const double sym_ref = err_db(r2, r3, t2, t3, NS);
    /* the engine: 45° with and without the turn, planar */
    int pairs = -1;
    render(&s45, NS, y2, y3, 1, &pairs);
    ck_assert_int_eq(pairs, 8);
    render(&s45, NS, z2, z3, 0, NULL);
    render(&s0, NS, e2, e3, 1, NULL);
    for (size_t i = 0; i < NS; i++) t2[i] = c45 * e2[i], t3[i] = c45 * e2[i];
    const double sym_eng = err_db(y2, y3, t2, t3, NS), sym_off = err_db(z2, z3, t2, t3, NS);
    const double er = err_db(y2, y3, r2, r3, NS), eoff = err_db(z2, z3, r2, r3, NS);
    TU_REPORT("45 deg, %g N, %.0f ms: symmetry reference %.1f dB, engine %.1f dB (no turn %.1f "
              "dB); against the reference %.1f dB (no turn %.1f dB)\n",
              F, 1e3 * NS / s45.sample_rate, sym_ref, sym_eng, sym_off, er, eoff);
    ck_assert_msg(sym_ref < -100, "reference: 45 deg against the planar strike turned %.1f dB",
                  sym_ref);
    ck_assert_msg(sym_eng < -150, "engine: 45 deg against the planar strike turned %.1f dB",
                  sym_eng);
    ck_assert_msg(er < lim && er < eoff - 15, "renormalised %.1f dB (without the turn %.1f dB)",
                  er, eoff);
    if (!tu_quick()) {
        const double fs = s45.sample_rate;
        const size_t n0 = (size_t)(0.05 * fs);
        reissner_scene l = scene("truncated", 45, F);
        render(&l, NS, e2, e3, 1, NULL); /* the linear f1, refined on the linear run */
        for (size_t i = 0; i < NS; i++) u[i] = c45 * (e2[i] + e3[i]);
        reissner_model *m;
        char err[REISSNER_ERRLEN];
        ck_assert_msg(reissner_model_create(&l, &m, err) == 0, "%s", err);
        const reissner_modal *mb = reissner_model_modal(m);
        double w1 = INFINITY;
        for (int j = 0; j < mb->n; j++)
            if (mb->modes[j].omega > 0) w1 = fmin(w1, mb->modes[j].omega);
        reissner_model_free(m);
        const double fl = partial1(u, NS, n0, fs, w1 / (2 * RS_PI));
        double g[3];
        const double *ch[3][2] = {{r2, r3}, {y2, y3}, {z2, z3}};
        for (int k = 0; k < 3; k++) {
            for (size_t i = 0; i < NS; i++) u[i] = c45 * (ch[k][0][i] + ch[k][1][i]);
            g[k] = 1200 * log2(partial1(u, NS, n0, fs, fl) / fl);
        }
        TU_REPORT("  glide of partial 1: reference %.3f, renormalised %.3f, without the turn %.3f "
                  "cents\n", g[0], g[1], g[2]);
        ck_assert_msg(fabs(g[1] - g[0]) < 0.01 * g[0], "glide %.4g against the reference's %.4g",
                      g[1], g[0]);
        ck_assert_msg(fabs(g[2] - g[0]) > fabs(g[1] - g[0]), "without the turn %.4g", g[2]);
    }
    free(r2), free(r3), free(p2), free(p3), free(t2), free(t3), free(y2), free(y3), free(z2);
    free(z3), free(e2), free(e3), free(u);
}
END_TEST

/* The engine alone at 20° and 70° (principal axes away from the pair's diagonal, where without the
 * turn the two modes of a pair glide apart and the motion leaves its plane), 3 N, 0.1 s: the
 * planar engine turned within −150 dB (measured −287 / −284 dB); without the turn the leak out
 * of the plane (energy of −sin a x2 + cos a x3 against the in-plane one) is above −40 dB
 * (measured −30.7 dB over 0.1 s, −21 dB over 0.3 s at 20°, `reissner-bench --polar`), with the
 * turn below −150 dB (measured −324 / −323 dB). */
START_TEST(rnpolar_symmetry_engine)
{
    const size_t NS = 4800;
    const double deg = _i == 0 ? 20 : 70, a = deg * RS_PI / 180.0, ca = cos(a), sa = sin(a);
    double *y2 = calloc(NS, sizeof *y2), *y3 = calloc(NS, sizeof *y3),
           *z2 = calloc(NS, sizeof *z2), *z3 = calloc(NS, sizeof *z3),
           *e2 = calloc(NS, sizeof *e2), *e3 = calloc(NS, sizeof *e3),
           *t2 = calloc(NS, sizeof *t2), *t3 = calloc(NS, sizeof *t3);
    reissner_scene s = scene("renormalised", deg, 3), s0 = scene("renormalised", 0, 3);
    render(&s, NS, y2, y3, 1, NULL);
    render(&s, NS, z2, z3, 0, NULL);
    render(&s0, NS, e2, e3, 1, NULL);
    for (size_t i = 0; i < NS; i++) t2[i] = ca * e2[i], t3[i] = sa * e2[i];
    double lin = 0, lout = 0, zin = 0, zout = 0;
    for (size_t i = 0; i < NS; i++) {
        const double u = ca * y2[i] + sa * y3[i], v = -sa * y2[i] + ca * y3[i];
        const double zu = ca * z2[i] + sa * z3[i], zv = -sa * z2[i] + ca * z3[i];
        lin += u * u, lout += v * v, zin += zu * zu, zout += zv * zv;
    }
    const double sym = err_db(y2, y3, t2, t3, NS), leak = 10 * log10(lout / lin + 1e-300),
                 zleak = 10 * log10(zout / zin);
    TU_REPORT("%g deg, 3 N, 100 ms: engine against the planar one turned %.1f dB; leak %.1f dB "
              "(without the turn %.1f dB)\n", deg, sym, leak, zleak);
    ck_assert_msg(sym < -150, "%.1f dB", sym);
    ck_assert_msg(leak < -150 && zleak > -40, "leak %.1f dB, without the turn %.1f dB", leak,
                  zleak);
    free(y2), free(y3), free(z2), free(z3), free(e2), free(e3), free(t2), free(t3);
}
END_TEST

/* The state API in the model's frame: after a 30° strike (the pairs turned), get_state gives the
 * model's coordinates (η_b3 / η_b2 = tan 30° for every k with a motion, within 1e-9: the motion
 * is planar), set_state then get_state of a fresh synth gives them back exactly, and the fresh
 * synth continues the render within −40 dB over the next 0.05 s (measured −49.3 dB, the same as
 * for a planar strike, which has no pair: the fresh synth's coefficients are rewritten at its
 * first update, not at the first one's times; a state read or set in the turned frame would put
 * the motion in another plane, an error near 0 dB). */
START_TEST(rnpolar_state_frame)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s = scene("renormalised", 30, 3);
    reissner_model *m;
    reissner_synth *a, *b;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &a, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &b, err) == 0, "%s", err);
    enum { N1 = 2400, N2 = 2400 };
    static double in[N1], ya2[N2], ya3[N2], yb2[N2], yb3[N2], d2[N1], d3[N1];
    reissner_scene_excitation(&s, s.sample_rate, 0, N1, in);
    double *o[2] = {d2, d3};
    ck_assert_int_eq(reissner_synth_process(a, in, o, N1), REISSNER_OK);
    const reissner_modal *mb = reissner_model_modal(m);
    double *eta = calloc((size_t)mb->n, sizeof *eta), *etad = calloc((size_t)mb->n, sizeof *etad);
    ck_assert_int_eq(reissner_synth_get_state(a, 1, eta, etad), REISSNER_OK);
    int checked = 0;
    for (int j = 0; j < mb->n; j++) {
        if (mb->modes[j].family != REISSNER_FAM_PLANE2 || !mb->modes[j].dynamic) continue;
        for (int c = 0; c < mb->n; c++)
            if (mb->modes[c].family == REISSNER_FAM_PLANE3 && mb->modes[c].k == mb->modes[j].k &&
                mb->modes[c].branch == mb->modes[j].branch && fabs(eta[j]) > 1e-9) {
                ck_assert_rel(eta[c] / eta[j], tan(RS_PI / 6), 1e-9, 0);
                checked++;
            }
    }
    ck_assert_int_ge(checked, 4);
    ck_assert_int_eq(reissner_synth_set_state(b, 1, eta, etad), REISSNER_OK);
    double *eb = calloc((size_t)mb->n, sizeof *eb), *ebd = calloc((size_t)mb->n, sizeof *ebd);
    ck_assert_int_eq(reissner_synth_get_state(b, 1, eb, ebd), REISSNER_OK);
    for (int j = 0; j < mb->n; j++) {
        ck_assert(eb[j] == eta[j]);
        ck_assert(ebd[j] == etad[j]);
    }
    double *oa[2] = {ya2, ya3}, *ob[2] = {yb2, yb3};
    ck_assert_int_eq(reissner_synth_process(a, NULL, oa, N2), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_process(b, NULL, ob, N2), REISSNER_OK);
    const double e = err_db(yb2, yb3, ya2, ya3, N2);
    TU_REPORT("state round trip at 30 deg: continuation %.1f dB\n", e);
    ck_assert_msg(e < -40, "set_state continuation off by %.1f dB", e);
    free(eta), free(etad), free(eb), free(ebd);
    reissner_synth_free(a);
    reissner_synth_free(b);
    reissner_model_free(m);
}
END_TEST

/* The frequency of x over NS samples at fs from its zero crossings (first to last, linear
 * interpolation), in rad/s */
static double crossing_omega(const double *x, int ns, double fs)
{
    double first = -1, last = -1;
    int nz = 0;
    for (int t = 1; t < ns; t++)
        if ((x[t - 1] > 0) != (x[t] > 0)) {
            const double tc = (t - 1 + x[t - 1] / (x[t - 1] - x[t])) / fs;
            if (first < 0) first = tc;
            last = tc, nz++;
        }
    ck_assert_int_ge(nz, 6);
    return RS_PI * (nz - 1) / (last - first);
}

/* A circular whirl (D28's elliptical part, which no planar strike tests): mode 1 of both
 * polarisations a quarter period apart, η_b2 = A, η̇_b3 = ω A (steel-e2, 2 modes per family,
 * twist fixed, lossless, free for 0.1 s = 8 periods).  By the pair's resonant form its frequency
 * is Ω² = ω² + 2Γ_c A² (Kirchhoff–Carrier: κ|q|², constant on a circle), where D21 alone gives
 * ω² + (Γ_s + Γ_c) A² (25 % more shift for Γ_c = 2/3 Γ_s).  Asserted, with A for a shift of
 * about 1 % (Γ_s A² = 0.02 ω²): the reference's shift (zero crossings of η_b2) within 2 % of
 * 2Γ_c A² (D20's harmonic balance is first order in A²: the bar backbone's 1 %, and the whirl
 * hands some energy to the axial and torsion modes), the engine's within 2 % of the reference's,
 * and without the turn more than 15 % off.  Measured: reference 6.788 rad/s, 2Γ_c A² 6.835
 * (0.7 %), engine 6.790 (0.03 % of the reference's), without the turn 8.424 (+24 %). */
START_TEST(rnpolar_whirl)
{
    reissner_scene s = scene("renormalised", 45, 1);
    tu_set(&s, "synth.modes", "2");
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_model_modal(m);
    int j2 = -1, j3 = -1;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].k == 1 && mb->modes[j].branch == REISSNER_BRANCH_MAIN) {
            if (mb->modes[j].family == REISSNER_FAM_PLANE2) j2 = j;
            if (mb->modes[j].family == REISSNER_FAM_PLANE3) j3 = j;
        }
    ck_assert(j2 >= 0 && j3 >= 0);
    const double w = mb->modes[j2].omega, Gs = reissner_model_gamma(m, j2, j2),
                 Gc = reissner_model_gamma(m, j2, j3);
    const double A = sqrt(0.02 * w * w / Gs);
    enum { NS = 4800 };
    static double xr[NS], xe[NS], xo[NS];
    /* the reference */
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    const reissner_modal *rb = reissner_reference_modal(r);
    int r2 = -1, r3 = -1;
    for (int j = 0; j < rb->n; j++)
        if (rb->modes[j].k == 1 && rb->modes[j].branch == REISSNER_BRANCH_MAIN) {
            if (rb->modes[j].family == REISSNER_FAM_PLANE2) r2 = j;
            if (rb->modes[j].family == REISSNER_FAM_PLANE3) r3 = j;
        }
    ck_assert(r2 >= 0 && r3 >= 0);
    double *eta = calloc((size_t)rb->n, sizeof *eta), *etad = calloc((size_t)rb->n, sizeof *etad);
    eta[r2] = A, etad[r3] = w * A;
    reissner_reference_set_state(r, eta, etad);
    double y[REISSNER_MAX_OUTPUTS], *op[REISSNER_MAX_OUTPUTS], zero[1] = {0.0};
    for (int o = 0; o < REISSNER_MAX_OUTPUTS; o++) op[o] = &y[o];
    for (int t = 0; t < NS; t++) {
        ck_assert_int_eq(reissner_reference_process(r, zero, op, 1), REISSNER_OK);
        reissner_reference_get_state(r, eta, etad);
        xr[t] = eta[r2];
    }
    reissner_reference_free(r);
    free(eta), free(etad);
    /* the engine, with and without the turn */
    eta = calloc((size_t)mb->n, sizeof *eta), etad = calloc((size_t)mb->n, sizeof *etad);
    for (int pass = 0; pass < 2; pass++) {
        reissner_synth *sy;
        ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
        if (pass) rs_renorm_set_polar(rs_synth_renorm(sy), 0);
        memset(eta, 0, (size_t)mb->n * sizeof *eta), memset(etad, 0, (size_t)mb->n * sizeof *etad);
        eta[j2] = A, etad[j3] = w * A;
        ck_assert_int_eq(reissner_synth_set_state(sy, 1, eta, etad), REISSNER_OK);
        double b2[1], b3[1], *ob[2] = {b2, b3};
        for (int t = 0; t < NS; t++) {
            ck_assert_int_eq(reissner_synth_process(sy, NULL, ob, 1), REISSNER_OK);
            ck_assert_int_eq(reissner_synth_get_state(sy, 1, eta, etad), REISSNER_OK);
            (pass ? xo : xe)[t] = eta[j2];
        }
        reissner_synth_free(sy);
    }
    free(eta), free(etad);
    const double fs = s.sample_rate;
    const double sr = crossing_omega(xr, NS, fs) - w, se = crossing_omega(xe, NS, fs) - w,
                 so = crossing_omega(xo, NS, fs) - w, pred = sqrt(w * w + 2 * Gc * A * A) - w;
    TU_REPORT("whirl: shift reference %.4f, 2Gc A^2 %.4f, engine %.4f, without the turn %.4f "
              "rad/s (Gc/Gs %.4f)\n", sr, pred, se, so, Gc / Gs);
    ck_assert_msg(fabs(sr / pred - 1) < 0.02, "reference %.4g against 2Gc A^2 %.4g", sr, pred);
    ck_assert_msg(fabs(se / sr - 1) < 0.02, "engine %.4g against the reference %.4g", se, sr);
    ck_assert_msg(fabs(so / sr - 1) > 0.15, "without the turn %.4g", so);
    reissner_model_free(m);
}
END_TEST

/* Orders 2 and 3 on the renormalised state (D24, D27) with turned pairs (order 3's take-back at
 * the same mean): the runtime of orders ≥ 2 carries
 * the pairs unturned, both modes at the pair's mean Ω² (D28), exact for the linear polarisation
 * of a planar strike in any direction.  A 45° strike at 3 N (lossless, 0.1 s): x2, x3 at 0.3 are
 * the planar x2 times cos/sin 45°, and support.f1 (the axial phantoms, even in the turn) the planar
 * one, within −120 dB (measured −283.6 and −264.8 dB; before D28, by reissner-render over 0.3 s,
 * −15.3 and −14.0 dB). */
START_TEST(rnpolar_order2_symmetry)
{
    enum { NS = 4800 };
    static double a[3][NS], p[3][NS], in[NS];
    for (int pass = 0; pass < 2; pass++) {
        reissner_scene s = scene("renormalised", pass ? 0 : 45, 3);
        tu_set(&s, "synth.order", _i ? "3" : "2");
        tu_set(&s, "listen.quantity", "x2, x3, support.f1");
        tu_set(&s, "listen.position", "0.3, 0.3, 0");
        char err[REISSNER_ERRLEN];
        reissner_model *m;
        reissner_synth *sy;
        ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
        ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
        ck_assert_int_eq(rs_renorm_pairs(rs_synth_renorm(sy)), pass ? 0 : 8);
        reissner_scene_excitation(&s, s.sample_rate, 0, NS, in);
        double (*y)[NS] = pass ? p : a;
        double *out[3] = {y[0], y[1], y[2]};
        ck_assert_int_eq(reissner_synth_process(sy, in, out, NS), REISSNER_OK);
        reissner_synth_free(sy);
        reissner_model_free(m);
    }
    const double c45 = sqrt(0.5);
    double e = 0, n = 0, ef = 0, nf = 0;
    for (int i = 0; i < NS; i++) {
        e += (a[0][i] - c45 * p[0][i]) * (a[0][i] - c45 * p[0][i]) +
             (a[1][i] - c45 * p[0][i]) * (a[1][i] - c45 * p[0][i]);
        n += p[0][i] * p[0][i];
        ef += (a[2][i] - p[2][i]) * (a[2][i] - p[2][i]), nf += p[2][i] * p[2][i];
    }
    const double dx = 10 * log10(e / n + 1e-300), df = 10 * log10(ef / nf + 1e-300);
    TU_REPORT("order %d, 45 deg, 3 N, 100 ms: x2, x3 against the planar turned %.1f dB, "
              "support.f1 %.1f dB\n", 2 + _i, dx, df);
    ck_assert_msg(dx < -120 && df < -120, "x2, x3 %.1f dB, support.f1 %.1f dB", dx, df);
}
END_TEST

/* A light retune while the turned pairs ring (the loss, 50 ms after a 45° strike at 3 N): the
 * bank's weights are rewritten in the model's frame and D28 turns the pairs' back (rs_renorm_rebase);
 * the render stays the planar strike's (retuned alike) turned, within −150 dB over 0.1 s
 * (measured −284.5 dB; with the pairs' weights left in the model's frame after the retune, as a
 * mutation of rs_renorm_rebase: −5.8 dB). */
START_TEST(rnpolar_retune_turned)
{
    enum { NS = 4800, NR = 2400 };
    static double a[2][NS], p[2][NS], in[NS];
    for (int pass = 0; pass < 2; pass++) {
        reissner_scene s = scene("renormalised", pass ? 0 : 45, 3), t;
        t = s;
        tu_set(&t, "loss.sigma0", "3");
        char err[REISSNER_ERRLEN];
        reissner_model *m;
        reissner_synth *sy;
        ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
        ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
        reissner_scene_excitation(&s, s.sample_rate, 0, NS, in);
        double (*y)[NS] = pass ? p : a;
        double *o1[2] = {y[0], y[1]}, *o2[2] = {y[0] + NR, y[1] + NR};
        ck_assert_int_eq(reissner_synth_process(sy, in, o1, NR), REISSNER_OK);
        ck_assert_msg(reissner_synth_retune(sy, &t, err) == 0, "%s", err);
        ck_assert_int_eq(reissner_synth_process(sy, in + NR, o2, NS - NR), REISSNER_OK);
        reissner_synth_free(sy);
        reissner_model_free(m);
    }
    const double c45 = sqrt(0.5);
    double t2[NS], t3[NS];
    for (int i = 0; i < NS; i++) t2[i] = c45 * p[0][i], t3[i] = c45 * p[0][i];
    const double e = err_db(a[0], a[1], t2, t3, NS);
    TU_REPORT("retune while turned: 45 deg against the planar turned %.1f dB\n", e);
    ck_assert_msg(e < -150, "%.1f dB", e);
}
END_TEST

Suite *rnpolar_suite(void)
{
    Suite *s = suite_create("rnpolar");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, rnpolar_pairs);
    tcase_add_loop_test(tc, rnpolar_reference_45, 0, 2);
    tcase_add_loop_test(tc, rnpolar_symmetry_engine, 0, 2);
    tcase_add_test(tc, rnpolar_state_frame);
    tcase_add_test(tc, rnpolar_whirl);
    tcase_add_loop_test(tc, rnpolar_order2_symmetry, 0, 2);
    tcase_add_test(tc, rnpolar_retune_turned);
    suite_add_tcase(s, tc);
    return s;
}

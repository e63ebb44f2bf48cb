/* Tests of the beam parameters and the linear modal model (MATH §2, §4). */
#include <string.h>
#include "testutil.h"
#include "reissner/beam.h"
#include "reissner/modal.h"

#define PI 3.14159265358979323846

static reissner_beam steel(double radius)
{
    reissner_beam_params p;
    reissner_beam_params_default(&p);
    p.radius = radius;
    reissner_beam b;
    ck_assert_int_eq(reissner_beam_init(&b, &p, NULL), REISSNER_OK);
    return b;
}

static void build(reissner_modal *mb, const reissner_beam *b, unsigned fam, int order,
                  double cutoff, int all)
{
    reissner_modeset ms;
    char err[REISSNER_ERRLEN];
    ck_assert_msg(reissner_modeset_rule(b, fam, order, cutoff, 0, 0, all, &ms, err) == 0, "%s",
                  err);
    ck_assert_msg(reissner_modal_build(mb, b, &ms, err) == 0, "%s", err);
}

/* Derived quantities against their definitions (§2). */
START_TEST(beam_derived)
{
    reissner_beam b = steel(0.5e-3);
    double A = PI * 0.25e-6;
    ck_assert_rel(b.A, A, 1e-15, 0);
    ck_assert_rel(b.lambda, 1.0 + 70.0 / (2e11 * A), 1e-15, 0);
    ck_assert_rel(b.L * b.lambda, 0.65, 1e-15, 0);
    ck_assert_rel(b.J[0], 7850 * 2 * b.Ia, 1e-15, 0);
    ck_assert_rel(b.Sigma[4], 8e10 * A, 1e-15, 0);
    ck_assert_rel(b.kappa, b.lambda * 8e10 * A - 70.0, 1e-15, 0);
    /* T60 6 s at 82 Hz, 1 s at 2 kHz reproduced by σ0 + σ1 ω² (σ = 3 ln 10/T60). */
    double s82 = b.sigma0 + b.sigma1 * pow(2 * PI * 82, 2);
    double s2k = b.sigma0 + b.sigma1 * pow(2 * PI * 2000, 2);
    ck_assert_rel(3 * log(10) / s82, 6.0, 1e-12, 0);
    ck_assert_rel(3 * log(10) / s2k, 1.0, 1e-12, 0);
}
END_TEST

/* Every bad parameter is refused with a message naming it. */
START_TEST(beam_bad)
{
    static const struct { const char *field; double value; const char *name; } cases[] = {
        {"length", 0.0, "string.length"},     {"length", NAN, "string.length"},
        {"radius", -1e-3, "string.radius"},   {"density", INFINITY, "string.density"},
        {"young", -2e11, "string.young"},     {"shear", 1.0, "string.shear"},
        {"tension", -1.0, "string.tension"},  {"tension", 1e5, "string.tension"},
        {"sigma0", -0.1, "loss.sigma0"},      {"sigma1", NAN, "loss.sigma1"},
        {"poisson", 0.7, "string.poisson"},   {"shear_coef", 0.0, "string.shear_coef"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        reissner_beam_params p;
        reissner_beam_params_default(&p);
        double *f = NULL;
        if (!strcmp(cases[i].field, "length")) f = &p.length;
        if (!strcmp(cases[i].field, "radius")) f = &p.radius;
        if (!strcmp(cases[i].field, "density")) f = &p.density;
        if (!strcmp(cases[i].field, "young")) f = &p.young;
        if (!strcmp(cases[i].field, "shear")) f = &p.shear;
        if (!strcmp(cases[i].field, "tension")) f = &p.tension;
        if (!strcmp(cases[i].field, "sigma0")) f = &p.sigma0;
        if (!strcmp(cases[i].field, "sigma1")) f = &p.sigma1;
        if (!strcmp(cases[i].field, "shear_coef")) f = &p.shear_coef;
        if (!strcmp(cases[i].field, "poisson")) { p.shear = 0; f = &p.poisson; }
        *f = cases[i].value;
        reissner_beam b;
        char err[REISSNER_ERRLEN] = "";
        ck_assert_int_eq(reissner_beam_init(&b, &p, err), REISSNER_EINVAL);
        ck_assert_msg(strstr(err, cases[i].name) != NULL, "case %zu: '%s' lacks '%s'", i, err,
                      cases[i].name);
    }
    double s0, s1;
    char err[REISSNER_ERRLEN] = "";
    /* T60 longer at the higher frequency needs σ1 < 0 */
    ck_assert_int_eq(reissner_loss_from_t60(1, 100, 5, 1000, &s0, &s1, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "t60_high"));
}
END_TEST

/* GSL's generalised eigen-solution against the closed-form 2x2 roots (D6), to 1e-10. */
START_TEST(modal_closed_form_blocks)
{
    reissner_beam b = steel(0.5e-3);
    reissner_modal mb;
    build(&mb, &b, 0xF, 1, 20000, 1);
    int checked = 0;
    for (int j = 0; j < mb.n; j++) {
        const reissner_mode *m = &mb.modes[j];
        double w[2];
        int nb = reissner_block_omegas(&b, m->family, m->k, w);
        ck_assert_int_ge(nb, 1);
        double expect = (nb == 2 && m->branch == REISSNER_BRANCH_SHEAR) ? w[1] : w[0];
        ck_assert_rel(m->omega, expect, 1e-10, 0);
        /* the mode solves the block: (K − ω² M) φ = 0 for the PLANE blocks, written out (D6) */
        if (m->family == REISSNER_FAM_PLANE2 && m->k > 0) {
            double q = m->q, B = m->coef[4], A = m->coef[2], w2 = m->omega * m->omega;
            double r1 = (b.Sigma[4] * q * q - w2 * b.J[3]) * B - b.kappa * q * A;
            double r2 = -b.kappa * q * B + (b.Sigma[1] * q * q + b.lambda * b.kappa - w2 * b.J[1]) * A;
            double sc = b.Sigma[4] * q * q * fabs(B) + b.kappa * q * fabs(A) + w2 * b.J[3] * fabs(B);
            ck_assert_msg(fabs(r1) < 1e-10 * sc && fabs(r2) < 1e-10 * sc, "k=%d r=%g %g", m->k, r1, r2);
        }
        checked++;
    }
    ck_assert_int_gt(checked, 100);
    reissner_modal_free(&mb);
}
END_TEST

/* Mass normalisation ∫ φ·Jφ dX = 1 and J-orthogonality, by 2000-point midpoint quadrature
 * (exact for these trigonometric integrands up to rounding when the grid resolves them). */
START_TEST(modal_mass_normalised)
{
    reissner_beam b = steel(0.5e-3);
    reissner_modal mb;
    build(&mb, &b, 0xF, 1, 3000, 1);
    const int N = 4000;
    for (int i = 0; i < mb.n; i++)
        for (int j = i; j < mb.n; j += 7) {
            double s = 0;
            for (int t = 0; t < N; t++) {
                double X = (t + 0.5) * b.L / N, pi_[6], pj[6];
                reissner_mode_eval(&mb, i, X, pi_, NULL, NULL);
                reissner_mode_eval(&mb, j, X, pj, NULL, NULL);
                for (int c = 0; c < 6; c++) s += pi_[c] * b.J[c] * pj[c];
            }
            s *= b.L / N;
            ck_assert_close(s, i == j ? 1.0 : 0.0, 1e-9);
        }
    reissner_modal_free(&mb);
}
END_TEST

/* The figures of MATH §4 for the steel guitar string. */
START_TEST(modal_design_figures)
{
    reissner_beam b = steel(0.5e-3);
    double w[2];
    reissner_block_omegas(&b, REISSNER_FAM_PLANE2, 1, w);
    ck_assert_close(w[0] / (2 * PI), 82.117, 5e-4);      /* f1 = 82.117 Hz (3 decimals given) */
    ck_assert_close(w[1] / (2 * PI) / 1e6, 2.03, 5e-3);  /* shear branch 2.03 MHz */
    reissner_block_omegas(&b, REISSNER_FAM_PLANE2, 70, w);
    ck_assert_close(w[0] / (2 * PI), 23430, 5);          /* k = 70 at 23.43 kHz */
    double Bc = PI * PI * b.E * b.Ia / (b.lambda * b.N0 * b.L * b.L);
    ck_assert_close(Bc, 3.28e-3, 5e-6);
    reissner_block_omegas(&b, REISSNER_FAM_AXIAL, 1, w);
    ck_assert_close(w[0] / (2 * PI), 3884.5, 0.05);
    reissner_block_omegas(&b, REISSNER_FAM_TORSION, 1, w);
    ck_assert_close(w[0] / (2 * PI), 2456.75, 0.05);
    /* mode counts below 24 kHz and 20 kHz: 70/6/9 and 64/5/8 (torsion free: k = 0 rigid spin
     * is also kept, so the torsion family holds one more mode) */
    static const struct { double fc; int tr, ax, to; } cnt[] = {{24000, 70, 6, 9}, {20000, 64, 5, 8}};
    for (int c = 0; c < 2; c++) {
        reissner_modeset ms;
        ck_assert_int_eq(reissner_modeset_rule(&b, 0xF, 1, cnt[c].fc, 0, 0, 0, &ms, NULL), 0);
        ck_assert_int_eq(ms.kmax[REISSNER_FAM_PLANE2], cnt[c].tr);
        ck_assert_int_eq(ms.kmax[REISSNER_FAM_PLANE3], cnt[c].tr);
        ck_assert_int_eq(ms.kmax[REISSNER_FAM_AXIAL], cnt[c].ax);
        ck_assert_int_eq(ms.kmax[REISSNER_FAM_TORSION], cnt[c].to);
    }
}
END_TEST

/* Bending branch = pinned Timoshenko beam with tension on the vibrating length ℓ with
 * ρA → ρA/λ, ρI → ρIa/λ, EI → λ EIa, kGA → λGA − N0, P = N0 (MATH §4), written here from the
 * classical Timoshenko equations, for several beams including a thick soft one. */
static double timoshenko_bending(double rhoA, double rhoI, double EI, double kGA, double P,
                                 double ell, int k)
{
    /* ρA ẅ = kGA (w'' − ψ') + P w'',  ρI ψ̈ = EI ψ'' + kGA (w' − ψ);  w = W sin, ψ = Ψ cos */
    double q = k * PI / ell;
    double k11 = (kGA + P) * q * q, k12 = -kGA * q, k22 = EI * q * q + kGA;
    double a = rhoA * rhoI, bb = -(rhoA * k22 + rhoI * k11), c = k11 * k22 - k12 * k12;
    double disc = sqrt(bb * bb - 4 * a * c);
    double big = (-bb + disc) / (2 * a);
    return sqrt(c / (a * big));
}

START_TEST(modal_timoshenko_identity)
{
    double radii[] = {0.5e-3, 5e-3, 3e-2};
    double tensions[] = {70.0, 0.0, 2000.0};
    for (int r = 0; r < 3; r++) {
        reissner_beam_params p;
        reissner_beam_params_default(&p);
        p.radius = radii[r];
        p.tension = tensions[r];
        reissner_beam b;
        ck_assert_int_eq(reissner_beam_init(&b, &p, NULL), 0);
        for (int k = 1; k <= 60; k += 3) {
            double w[2];
            reissner_block_omegas(&b, REISSNER_FAM_PLANE3, k, w);
            double wt = timoshenko_bending(b.J[3] / b.lambda, b.J[1] / b.lambda,
                                           b.lambda * b.Sigma[1], b.kappa, b.N0, b.ell, k);
            ck_assert_rel(w[0], wt, 1e-11, 0);
        }
    }
}
END_TEST

/* The stiff-string law f_k = k f0 √(1 + B k²) is asymptotic: its error falls as R². */
START_TEST(modal_stiff_string_asymptotic)
{
    double R[3] = {0.1e-3, 0.05e-3, 0.025e-3}, e[3];
    for (int i = 0; i < 3; i++) {
        reissner_beam_params p;
        reissner_beam_params_default(&p);
        p.radius = R[i];
        p.yield = 0; /* 70 N on R = 0.1 mm exceeds the yield stress; irrelevant to this law */
        reissner_beam b;
        ck_assert_int_eq(reissner_beam_init(&b, &p, NULL), 0);
        double f0 = sqrt(b.N0 / (b.lambda * b.J[3])) / (2 * b.L);
        double B = PI * PI * b.E * b.Ia / (b.lambda * b.N0 * b.L * b.L);
        int k = 20;
        double w[2];
        reissner_block_omegas(&b, REISSNER_FAM_PLANE2, k, w);
        e[i] = fabs(w[0] / (2 * PI) / (k * f0 * sqrt(1 + B * k * k)) - 1);
    }
    /* Halving R divides the error by 4 (±3%: higher-order terms; the R² regime needs
     * B k² ≪ 1, here B k² < 2e-3 — at R = 0.4 mm and k = 20 the ratio is still 6.9). */
    ck_assert_rel(e[0] / e[1], 4.0, 0.03, 0);
    ck_assert_rel(e[1] / e[2], 4.0, 0.03, 0);
}
END_TEST

/* The mode-set rule: parity classes and n·K wavenumbers (MATH §5, §6). */
START_TEST(modal_modeset_rule)
{
    reissner_beam b = steel(0.5e-3);
    reissner_modeset ms;
    double e2[3] = {0, 1, 0}, e23[3] = {0, 0.6, 0.8};
    ck_assert_int_eq(reissner_modeset_rule(&b, reissner_input_families(REISSNER_LOAD_FORCE, e2), 3,
                                           20000, 0, 0, 0, &ms, NULL), 0);
    /* planar strike: PLANE2 at order 1, AXIAL first at order 2 up to 2K, nothing else */
    ck_assert_int_eq(ms.first_order[REISSNER_FAM_PLANE2], 1);
    ck_assert_int_eq(ms.first_order[REISSNER_FAM_AXIAL], 2);
    ck_assert_int_eq(ms.first_order[REISSNER_FAM_PLANE3], 0);
    ck_assert_int_eq(ms.first_order[REISSNER_FAM_TORSION], 0);
    ck_assert_int_eq(ms.kmax[REISSNER_FAM_PLANE2], 64);
    ck_assert_int_eq(ms.kmax[REISSNER_FAM_AXIAL], 128);
    ck_assert_int_eq(ms.kmax[REISSNER_FAM_TORSION], -1);
    /* out-of-plane strike: both planes at 1, axial and torsion (whirl) at 2 */
    ck_assert_int_eq(reissner_modeset_rule(&b, reissner_input_families(REISSNER_LOAD_FORCE, e23),
                                           2, 20000, 0, 0, 0, &ms, NULL), 0);
    ck_assert_int_eq(ms.first_order[REISSNER_FAM_TORSION], 2);
    ck_assert_int_eq(ms.first_order[REISSNER_FAM_AXIAL], 2);
    /* order 1: only the input families */
    ck_assert_int_eq(reissner_modeset_rule(&b, reissner_input_families(REISSNER_LOAD_FORCE, e2), 1,
                                           20000, 10, 0, 0, &ms, NULL), 0);
    ck_assert_int_eq(ms.kmax[REISSNER_FAM_AXIAL], -1);
    ck_assert_int_eq(ms.kmax[REISSNER_FAM_PLANE2], 10); /* capped by modes = 10 */
}
END_TEST

/* Point-load projection is φ at X_e; a narrow raised-cosine window tends to it as w², and a
 * window's projection equals a brute-force midpoint integral. */
START_TEST(modal_projection_window)
{
    reissner_beam b = steel(0.5e-3);
    reissner_modal mb;
    build(&mb, &b, 1u << REISSNER_FAM_PLANE2, 1, 20000, 0);
    double d[3] = {0, 1, 0};
    for (int j = 0; j < mb.n; j += 5) {
        double phi[6];
        reissner_mode_eval(&mb, j, b.L / 7, phi, NULL, NULL);
        ck_assert_close(reissner_mode_project_load(&mb, j, REISSNER_LOAD_FORCE, d, 1.0 / 7, 0),
                        phi[4], 1e-15 * fabs(phi[4]) + 1e-300);
        double w = 0.05, s = 0;
        int N = 20000;
        for (int t = 0; t < N; t++) {
            double xi = -0.5 * w * b.L + (t + 0.5) * w * b.L / N;
            reissner_mode_eval(&mb, j, b.L / 7 + xi, phi, NULL, NULL);
            s += phi[4] * (1 + cos(2 * PI * xi / (w * b.L))) / (w * b.L) * (w * b.L / N);
        }
        ck_assert_close(reissner_mode_project_load(&mb, j, REISSNER_LOAD_FORCE, d, 1.0 / 7, w), s,
                        1e-8 * fabs(phi[4]) + 1e-9 * fabs(s) + 1e-12);
    }
    reissner_modal_free(&mb);
}
END_TEST

Suite *modal_suite(void)
{
    Suite *s = suite_create("modal");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, beam_derived);
    tcase_add_test(tc, beam_bad);
    tcase_add_test(tc, modal_closed_form_blocks);
    tcase_add_test(tc, modal_mass_normalised);
    tcase_add_test(tc, modal_design_figures);
    tcase_add_test(tc, modal_timoshenko_identity);
    tcase_add_test(tc, modal_stiff_string_asymptotic);
    tcase_add_test(tc, modal_modeset_rule);
    tcase_add_test(tc, modal_projection_window);
    suite_add_tcase(s, tc);
    return s;
}

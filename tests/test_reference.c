/* Tests of the exact reference solver (reference.h, MATH §3, §6), each against independent
 * truth: the order-1 synth at tiny amplitude, energy conservation converging at the integrator's
 * order, conservation of the spatial angular momentum about e1 (the sign of the gyroscopic
 * term), the Kirchhoff–Carrier pitch glide, and axial motion at the sums and differences of the
 * transverse frequencies. */
#include <string.h>
#include "testutil.h"
#include "operators_planar.h"
#include "reissner/operators.h"
#include "reissner/reference.h"
#include "reissner/synth.h"

#define PI 3.14159265358979323846

static double rel_db(const double *y, const double *r, size_t n)
{
    double e = 0, s = 0;
    for (size_t i = 0; i < n; i++) e += (y[i] - r[i]) * (y[i] - r[i]), s += r[i] * r[i];
    return 10 * log10(e / s);
}

/* At tiny amplitude the exact solution is the linear one: reference vs order-1 synth on the
 * transverse support force and a transverse displacement.  What limits the agreement: the
 * nonlinear part itself (−135 dB at 3 mN by the measured F² law) and the reference's rounding
 * floor from the cancellation of the shear-stiffness terms in N (−120 dB measured on
 * support.f2); the synth's quasi-static shear modes carry its residual flexibility (without
 * them the gap is −98 dB).  Asserted: below −100 dB on both. */
START_TEST(reference_tiny_equals_linear)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "synth.modes", "8");
    tu_set(&s, "excite.amplitude", "0.003");
    tu_set(&s, "listen.quantity", "support.f2,b2,x2.vel");
    tu_set(&s, "listen.position", "0,0.3,0.55");
    tu_set(&s, "reference.substeps", "2");
    char err[REISSNER_ERRLEN];
    reissner_model *m;
    reissner_synth *sy;
    reissner_reference *r;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    ck_assert_msg(reissner_synth_create(m, &sy, err) == 0, "%s", err);
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    enum { N = 480 };
    static double in[N], y[3][N], z[3][N];
    double *yo[3] = {y[0], y[1], y[2]}, *zo[3] = {z[0], z[1], z[2]};
    reissner_scene_excitation(&s, 48000, 0, N, in);
    reissner_synth_process(sy, in, yo, N);
    reissner_reference_process(r, in, zo, N);
    for (int c = 0; c < 3; c++) {
        double d = rel_db(y[c], z[c], N);
        if (tu_verbose()) printf("tiny: channel %d: %.1f dB\n", c, d);
        ck_assert_msg(d < -100, "channel %d: reference vs linear %.1f dB", c, d);
    }
    reissner_reference_stats st;
    reissner_reference_get_stats(r, &st);
    ck_assert_msg(st.iterations < 8 * st.steps, "fixed point: %lu iterations in %lu steps",
                  st.iterations, st.steps);
    reissner_reference_free(r);
    reissner_synth_free(sy);
    reissner_model_free(m);
}
END_TEST

/* Undamped, after a strong strike: the exact energy (the solver's quadrature of D4's energy) is
 * conserved by the semi-discrete system, so its drift measures the time integrator alone and
 * must fall at its order as the step halves, three step sizes: 2s − 1 = 3 for the collocation
 * integrator (two Radau nodes, D9), 5 for the stiff one (three Radau IIA nodes, D13; on this bar
 * every mode has ω h ≤ 1.5, so every mode is integrated exponentially at all three steps).
 * Asserted: measured order ≥ 3 − 0.2 and ≥ 5 − 0.2, at steps where the drift is far above
 * rounding (measured 2.99, 3.00 and 5.00, 4.92). */
static void energy_order(const char *integrator, double order)
{
    double drift[3];
    int subs[3] = {1, 2, 4};
    for (int t = 0; t < 3; t++) {
        /* the soft thick bar: every mode (shear and axial included) resolved by the step */
        reissner_scene s;
        reissner_scene_default(&s);
        tu_set(&s, "preset", "rubber-bar");
        tu_set(&s, "synth.modes", "4");
        tu_set(&s, "synth.sample_rate", "8000");
        tu_set(&s, "loss.sigma0", "0");
        tu_set(&s, "loss.sigma1", "0");
        tu_set(&s, "excite.amplitude", "50");
        tu_set(&s, "excite.duration", "0.002");
        tu_set(&s, "reference.integrator", integrator);
        tu_set(&s, "reference.tolerance", "1e-14"); /* the fixed point far below the drifts */
        char sub[8];
        snprintf(sub, sizeof sub, "%d", subs[t]);
        tu_set(&s, "reference.substeps", sub);
        char err[REISSNER_ERRLEN];
        reissner_reference *r;
        ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
        enum { N = 800, NS = 24 };
        static double in[N], y[2][N];
        double *yo[2] = {y[0], y[1]};
        reissner_scene_excitation(&s, 8000, 0, N, in);
        reissner_reference_process(r, in, yo, NS); /* strike: 2 ms = 16 samples */
        double e0 = reissner_reference_energy(r);
        reissner_reference_process(r, in + NS, yo, N - NS);
        double e1 = reissner_reference_energy(r);
        drift[t] = fabs(e1 - e0) / e0;
        if (tu_verbose()) {
            const reissner_modal *mb = reissner_reference_modal(r);
            double wmax = 0;
            for (int j = 0; j < mb->n; j++) wmax = fmax(wmax, mb->modes[j].omega);
            printf("energy (%s): substeps %d: %d modes, max omega h %.3f, E = %.6e, drift %.3e\n",
                   integrator, subs[t], mb->n, wmax / (8000.0 * subs[t]), e0, drift[t]);
        }
        reissner_reference_free(r);
    }
    double p1 = log2(drift[0] / drift[1]), p2 = log2(drift[1] / drift[2]);
    if (tu_verbose()) printf("energy (%s): observed orders %.2f %.2f\n", integrator, p1, p2);
    ck_assert_msg(p1 >= order - 0.2 && p2 >= order - 0.2,
                  "%s: observed orders %.2f %.2f (drifts %.3e %.3e %.3e)", integrator, p1, p2,
                  drift[0], drift[1], drift[2]);
}

START_TEST(reference_energy_order)
{
    energy_order("collocation", 3.0);
    energy_order("stiff", 5.0);
}
END_TEST

static int find_mode(const reissner_modal *mb, reissner_family f, reissner_branch b, int k)
{
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].family == f && mb->modes[j].branch == b && mb->modes[j].k == k) return j;
    return -1;
}

/* Spatial angular momentum about e1 is conserved for ball-jointed ends and no load (the support
 * reactions act on the axis, so their moment about it vanishes).  A whirling, twisting initial
 * state couples torsion and both bending planes through the gyroscopic term ad_Tᵀ J T; a wrong
 * sign would break conservation, which energy cannot see.  The modal subspace is not invariant
 * under rotations about e1 (u ↦ log(R exp û) is not linear), so the truncated system conserves L1
 * only up to the modal truncation (measured: the drift does not change with the step).  Asserted:
 * with the same initial state (k ≤ 2), the drift falls tenfold from K = 3 to K = 6 modes per
 * family, and is tiny beside the change of the non-conserved L2, L3. */
static double momentum_drift(int modes, double *other)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "preset", "rubber-bar");
    char md[8];
    snprintf(md, sizeof md, "%d", modes);
    tu_set(&s, "synth.modes", md);
    tu_set(&s, "synth.sample_rate", "8000");
    tu_set(&s, "synth.families", "all");
    tu_set(&s, "string.twist", "free");
    tu_set(&s, "excite.direction", "0 0.6 0.8");
    tu_set(&s, "loss.sigma0", "0");
    tu_set(&s, "loss.sigma1", "0");
    tu_set(&s, "reference.substeps", "4");
    char err[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_reference_modal(r);
    double eta[256] = {0}, ed[256] = {0};
    ck_assert_int_le(mb->n, 256);
    unsigned long long seed = 5;
    for (int j = 0; j < mb->n; j++) {
        const reissner_mode *m = &mb->modes[j];
        if (m->branch != REISSNER_BRANCH_MAIN || m->family == REISSNER_FAM_AXIAL || m->k > 2)
            continue;
        /* the same initial state at every truncation: k ≤ 2 only, in a fixed order */
        seed = 5 + 131 * (unsigned long long)(m->family * 8 + m->k);
        /* transverse displacement ~ 4 mm, twist ~ 0.2 rad: strongly nonlinear */
        double c = 0;
        for (int q = 0; q < 6; q++) c = fmax(c, fabs(m->coef[q]));
        double amp = (m->family == REISSNER_FAM_TORSION ? 0.2 : 4e-3) / c;
        eta[j] = tu_rand(&seed, -amp, amp);
        ed[j] = tu_rand(&seed, -amp, amp) * fmax(m->omega, 50.0);
    }
    reissner_reference_set_state(r, eta, ed);
    double L0[3], L1[3];
    reissner_reference_angular_momentum(r, L0);
    enum { N = 200 };
    static double y[2][N];
    double *yo[2] = {y[0], y[1]};
    reissner_reference_process(r, NULL, yo, N);
    reissner_reference_angular_momentum(r, L1);
    double nL = sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
    if (tu_verbose())
        printf("momentum: modes %d: L0 = (%.9e %.9e %.9e), L1 = (%.9e %.9e %.9e)\n", modes,
               L0[0], L0[1], L0[2], L1[0], L1[1], L1[2]);
    ck_assert_msg(fabs(L0[0]) > 0.02 * nL, "L1 too small to test: %g of %g", L0[0], nL);
    *other = (fabs(L1[1] - L0[1]) + fabs(L1[2] - L0[2])) / nL;
    reissner_reference_free(r);
    return fabs(L1[0] - L0[0]) / nL;
}

START_TEST(reference_angular_momentum)
{
    double o3, o6;
    double d3 = momentum_drift(3, &o3), d6 = momentum_drift(6, &o6);
    if (tu_verbose()) printf("momentum: drift %.3e (K = 3) %.3e (K = 6), L2/L3 change %.3e\n", d3, d6, o6);
    ck_assert_msg(d6 < 0.1 * d3, "L1 drift %.3e, %.3e does not fall with the truncation", d3, d6);
    ck_assert_msg(d6 < 1e-5 * o6, "L1 drift %.3e not small beside the L2, L3 change %.3e", d6, o6);
}
END_TEST

/* Pitch glide in the thin-string limit: one transverse mode of amplitude a, free, nearly
 * undamped.  The Kirchhoff–Carrier string (axial motion quasi-static, ends fixed) gives the
 * tension ΔN = EA q² A²/(4λ), hence the Duffing equation Ä + ω0² A + β A³ = 0 with
 * β = EA q⁴/(4 λ² ρA) (natural coordinates), whose frequency is ω0 + 3 β a²/(8 ω0).  Measured from
 * zero crossings over 0.25 s.  Tolerance 2% of the shift: bending and shear corrections O(B),
 * axial inertia (2ω/ω_axial)² ≈ 5e-4, and the next Duffing term O(δω/ω) ≈ 5e-3.  The shift must
 * be positive (pitch rises) and scale as a² (ratio 4 ± 1%). */
static double glide(double a, double *predicted)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "synth.modes", "1");
    tu_set(&s, "synth.sample_rate", "8000");
    tu_set(&s, "loss.sigma0", "0");
    tu_set(&s, "loss.sigma1", "3.6e-8"); /* damps the axial and shear modes, not mode 1 (σ ≈ 0.01) */
    char err[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_reference_modal(r);
    int j1 = find_mode(mb, REISSNER_FAM_PLANE2, REISSNER_BRANCH_MAIN, 1);
    ck_assert_int_ge(j1, 0);
    const reissner_mode *m = &mb->modes[j1];
    double eta[64] = {0}, ed[64] = {0};
    eta[j1] = a / m->coef[4];
    reissner_reference_set_state(r, eta, ed);
    const reissner_beam *b = &mb->beam;
    double q = PI / b->L, w0 = m->omega;
    double beta = b->Sigma[3] * pow(q, 4) / (4 * b->lambda * b->lambda * b->J[3]);
    *predicted = 3 * beta * a * a / (8 * w0);
    int N = tu_quick() ? 1000 : 2000;
    double prev = eta[j1], t0 = -1, t1 = -1, y[2], *yo[2] = {&y[0], &y[1]};
    int crossings = 0;
    for (int i = 1; i <= N; i++) {
        reissner_reference_process(r, NULL, yo, 1);
        reissner_reference_get_state(r, eta, ed);
        double cur = eta[j1];
        if ((prev < 0) != (cur < 0)) {
            double t = (i - 1 + prev / (prev - cur)) / 8000.0;
            if (t0 < 0) t0 = t;
            t1 = t;
            crossings++;
        }
        prev = cur;
    }
    reissner_reference_free(r);
    double w = PI * (crossings - 1) / (t1 - t0);
    return w - w0;
}

START_TEST(reference_pitch_glide)
{
    double p1, p2;
    double d1 = glide(1e-3, &p1), d2 = glide(0.5e-3, &p2);
    if (tu_verbose())
        printf("glide: a = 1 mm: %.6f rad/s (KC %.6f); 0.5 mm: %.6f (KC %.6f); ratio %.4f\n", d1,
               p1, d2, p2, d1 / d2);
    ck_assert_msg(d1 > 0, "pitch must rise with amplitude (shift %g)", d1);
    ck_assert_rel(d1, p1, 0.02, 0);
    ck_assert_rel(d1 / d2, 4.0, 0.01, 0);
}
END_TEST

/* Axial motion at the sums and differences of the transverse frequencies (the even orders, the
 * "phantom" partials), and none at the transverse frequencies themselves (parity): a bar (no
 * tension, so f2 ≈ 4 f1 and the combinations stand apart from the modes) with modes k = 1, 2 set ringing; the support's axial force is analysed
 * with a Hann window.  Asserted: each of 2f1, f2 − f1, f1 + f2, 2f2 stands > 40 dB above the level
 * at f1 and f2. */
START_TEST(reference_phantom_partials)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "preset", "rubber-bar"); /* every mode resolved at a few substeps: fast */
    tu_set(&s, "synth.modes", "2");
    tu_set(&s, "synth.sample_rate", "8000");
    tu_set(&s, "listen.quantity", "support.f1");
    tu_set(&s, "listen.position", "0");
    char err[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_reference_modal(r);
    int j1 = find_mode(mb, REISSNER_FAM_PLANE2, REISSNER_BRANCH_MAIN, 1);
    int j2 = find_mode(mb, REISSNER_FAM_PLANE2, REISSNER_BRANCH_MAIN, 2);
    ck_assert(j1 >= 0 && j2 >= 0);
    double eta[64] = {0}, ed[64] = {0};
    eta[j1] = 2e-3 / mb->modes[j1].coef[4];
    eta[j2] = 1e-3 / mb->modes[j2].coef[4];
    reissner_reference_set_state(r, eta, ed);
    enum { N = 1600 };
    static double y[N];
    double *yo[1] = {y};
    reissner_reference_process(r, NULL, yo, N);
    double f1 = mb->modes[j1].omega / (2 * PI), f2 = mb->modes[j2].omega / (2 * PI);
    reissner_reference_free(r);
    double fr[6] = {2 * f1, f2 - f1, f1 + f2, 2 * f2, f1, f2}, lev[6];
    for (int c = 0; c < 6; c++) {
        double re = 0, im = 0;
        for (int i = 0; i < N; i++) {
            double w = 0.5 - 0.5 * cos(2 * PI * i / (N - 1));
            re += w * y[i] * cos(2 * PI * fr[c] * i / 8000.0);
            im += w * y[i] * sin(2 * PI * fr[c] * i / 8000.0);
        }
        lev[c] = 10 * log10(re * re + im * im + 1e-300);
    }
    if (tu_verbose())
        printf("phantom: f1 %.2f f2 %.2f: 2f1 %.1f, f2-f1 %.1f, f1+f2 %.1f, 2f2 %.1f, at f1 %.1f, f2 "
               "%.1f dB\n", f1, f2, lev[0], lev[1], lev[2], lev[3], lev[4], lev[5]);
    double floor_ = fmax(lev[4], lev[5]);
    for (int c = 0; c < 4; c++)
        ck_assert_msg(lev[c] > floor_ + 40, "combination %d at %.1f Hz: %.1f dB vs %.1f", c, fr[c],
                      lev[c], floor_);
}
END_TEST

/* The planar operators (operators_planar.h) against the general ones on planar states: the
 * default steel string's beam, random states in the e1–e2 plane with rotations up to 3 rad (the
 * series and the closed forms of D2 both), displacements up to 2 mm and their rates at audio and
 * MHz scales.  Asserted: the general operators' out-of-plane components vanish (the invariance the
 * planar path rests on) and the in-plane ones agree within 1e-13 of each vector's largest term
 * (measured: 1.6e-15). */
START_TEST(reference_planar_operators)
{
    reissner_scene s;
    reissner_scene_default(&s);
    char err[REISSNER_ERRLEN];
    reissner_beam b;
    ck_assert_msg(reissner_beam_init(&b, &s.beam, err) == 0, "%s", err);
    unsigned long long seed = 17;
    double worst = 0, off = 0;
    for (int t = 0; t < 2000; t++) {
        const double th = t < 1000 ? 1e-3 : 3.0, d = 2e-3, w = 2 * PI * 2e4;
        reissner_point pt;
        memset(&pt, 0, sizeof pt);
        double *f[4] = {pt.u, pt.du, pt.ut, pt.utt};
        const double sc[4] = {1.0, 30.0, w, w * w}; /* per field: X-derivative, rates */
        for (int q = 0; q < 4; q++) {
            f[q][2] = tu_rand(&seed, -th, th) * sc[q];
            f[q][3] = tu_rand(&seed, -d, d) * sc[q];
            f[q][4] = tu_rand(&seed, -d, d) * sc[q];
        }
        double P[6], Q[6], p3[3], q3[3], in[4][3];
        for (int q = 0; q < 4; q++)
            for (int c = 0; c < 3; c++) in[q][c] = f[q][2 + c];
        reissner_exact_weak_vectors(&b, &pt, NULL, P, Q);
        rs_exact_weak_vectors_planar(&b, in[0], in[1], in[2], in[3], p3, q3);
        double sp = 0, sq = 0, e = 0;
        for (int c = 0; c < 6; c++) sp = fmax(sp, fabs(P[c])), sq = fmax(sq, fabs(Q[c]));
        for (int c = 0; c < 3; c++)
            e = fmax(e, fmax(fabs(P[2 + c] - p3[c]) / sp, fabs(Q[2 + c] - q3[c]) / sq));
        const int out[3] = {0, 1, 5};
        for (int c = 0; c < 3; c++)
            off = fmax(off, fmax(fabs(P[out[c]]) / sp, fabs(Q[out[c]]) / sq));
        worst = fmax(worst, e);
    }
    if (tu_verbose()) printf("planar: largest difference %.3e, out of plane %.3e\n", worst, off);
    ck_assert_msg(off == 0, "out-of-plane components %.3e", off);
    ck_assert_msg(worst < 1e-13, "planar against general operators: %.3e", worst);
}
END_TEST

/* Step-size resonances (D13): the 1-mode steel string, undamped (5 modes: bending k = 1, the two
 * MHz shear modes, axial k = 1, 2), with the sample rate chosen so that the axial k = 2 mode sits
 * at ω h = π, 2π or 3π, each ± 1 %, and the bending mode set ringing at 0.5 mm (its tension
 * modulation drives the axial modes: the nonlinear coupling).  The exponential collocation (D9)
 * resonates there (measured: non-finite after 193 steps at ω h = π and 1 mm); the stiff
 * integrator takes those modes by the L-stable collocation.  The axial modes start away from
 * their quasi-static response to the bending state, and that free oscillation, 8.2e-4 of the
 * energy, is damped within the first steps; after 200 steps the energy must stay within 1e-6 of
 * its value, with no unconverged step, over 2·10⁴ steps (10⁶ in make check-long).  Measured over
 * 2·10⁴ steps: 3.7e-9 at π, 4.8e-10 at 2π, 4.0e-9 at 3π, the last from the bending mode's own
 * error at ω h = 0.1, growing linearly; over 10⁶ steps 1.8e-7, 2.4e-8 and 2.1e-7 (at π 4.6e-10
 * with the three-node initial guess, which made the fixed point iterate further below its
 * tolerance; 9.3e-7 at 3π with the mode at 1 mm, too near the bound: hence 0.5 mm).
 * And the collocation integrator must fail the same test at π (so that it can fail). */
static double resonance_drift(const char *integrator, double target, long nsteps, int *bad)
{
    reissner_scene s;
    reissner_scene_default(&s);
    tu_set(&s, "synth.modes", "1");
    tu_set(&s, "loss.sigma0", "0");
    tu_set(&s, "loss.sigma1", "0");
    tu_set(&s, "reference.substeps", "1");
    tu_set(&s, "reference.integrator", integrator);
    tu_set(&s, "listen.quantity", "b2");
    tu_set(&s, "listen.position", "0.3");
    char err[REISSNER_ERRLEN], buf[64];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_reference_modal(r);
    int ja = find_mode(mb, REISSNER_FAM_AXIAL, REISSNER_BRANCH_MAIN, 2);
    ck_assert_int_ge(ja, 0);
    double wa = mb->modes[ja].omega;
    reissner_reference_free(r);
    snprintf(buf, sizeof buf, "%.17g", wa / target); /* h = 1/fs: ω_a h = target */
    tu_set(&s, "synth.sample_rate", buf);
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    mb = reissner_reference_modal(r);
    ck_assert_int_eq(reissner_reference_substeps(r), 1);
    ck_assert(fabs(mb->modes[ja].omega / reissner_reference_sample_rate(r) - target) < 1e-9);
    int j1 = find_mode(mb, REISSNER_FAM_PLANE2, REISSNER_BRANCH_MAIN, 1);
    ck_assert_int_ge(j1, 0);
    double eta[16] = {0}, ed[16] = {0};
    ck_assert_int_le(mb->n, 16);
    eta[j1] = 0.5e-3 / mb->modes[j1].coef[4];
    reissner_reference_set_state(r, eta, ed);
    double y, *yo[1] = {&y}, e0 = 0, dmax = 0;
    *bad = 0;
    for (long t = 1; t <= nsteps; t++) {
        if (reissner_reference_process(r, NULL, yo, 1) != REISSNER_OK) {
            *bad = 1;
            dmax = INFINITY;
            break;
        }
        if (t == 200) e0 = reissner_reference_energy(r);
        if (t > 200 && (t % 100 == 0 || t == nsteps)) {
            double e = reissner_reference_energy(r);
            dmax = fmax(dmax, isfinite(e) ? fabs(e - e0) / e0 : INFINITY);
        }
    }
    reissner_reference_stats st;
    reissner_reference_get_stats(r, &st);
    if (st.failures) *bad = 1;
    reissner_reference_free(r);
    return dmax;
}

START_TEST(reference_resonance)
{
    const long N = tu_long() ? 1000000 : tu_quick() ? 2000 : 20000;
    const double f[3] = {0.99, 1.0, 1.01};
    for (int m = 1; m <= 3; m++)
        for (int i = 0; i < 3; i++) {
            int bad;
            double target = m * PI * f[i], d = resonance_drift("stiff", target, N, &bad);
            if (tu_verbose())
                printf("resonance: omega h = %d pi x %.2f: drift %.3e over %ld steps%s\n", m,
                       f[i], d, N, bad ? " (failed steps)" : "");
            ck_assert_msg(!bad, "omega h = %g: unconverged or non-finite steps", target);
            ck_assert_msg(d < 1e-6, "omega h = %g: energy drift %.3e", target, d);
        }
    int bad;
    double d = resonance_drift("collocation", PI, 2000, &bad);
    if (tu_verbose()) printf("resonance: collocation at pi: drift %.3e%s\n", d, bad ? " (failed)" : "");
    ck_assert_msg(bad || d > 1e-6, "the collocation integrator should resonate at pi (drift %.3e)", d);
}
END_TEST

/* The two integrators agree where both converge: the 8-mode steel string (synth.order = 3, so
 * 3× oversampled), undamped, the default 0.3 N strike, 1.5 ms (the strike and its start),
 * support.f1 and support.f2 (both parities), the stiff integrator at its automatic step (1 per
 * internal sample) against the collocation one at its own (89 per sample).  What limits it: the
 * stiff integrator's error at one step per sample (−109 dB measured against itself at 8 steps over
 * 20 ms) and the fixed points' tolerances.  Asserted: below −100 dB (measured −120 dB over 2 ms).
 * And at 10 N (where the collocation integrator does not converge from 3 N on) the stiff one
 * converges at every step, with the energy after the strike conserved to 1e-6. */
static void eight_mode_scene(reissner_scene *s, const char *amp)
{
    reissner_scene_default(s);
    tu_set(s, "synth.modes", "8");
    tu_set(s, "synth.order", "3");
    tu_set(s, "loss.sigma0", "0");
    tu_set(s, "loss.sigma1", "0");
    tu_set(s, "excite.amplitude", amp);
    tu_set(s, "listen.quantity", "support.f1, support.f2");
    tu_set(s, "listen.position", "0, 0");
}

START_TEST(reference_stiff_agrees)
{
    enum { NS = 72 }; /* 1.5 ms at 48 kHz (the reference runs at 144 kHz and decimates) */
    static double in[NS + 1], y[2][NS], z[2][NS];
    double *yo[2] = {y[0], y[1]}, *zo[2] = {z[0], z[1]};
    const char *integ[2] = {"stiff", "collocation"};
    char err[REISSNER_ERRLEN];
    for (int v = 0; v < 2; v++) {
        reissner_scene s;
        eight_mode_scene(&s, "0.3");
        tu_set(&s, "reference.integrator", integ[v]);
        reissner_reference *r;
        ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
        ck_assert(fabs(reissner_reference_internal_rate(r) - 144000) < 1e-6);
        ck_assert(fabs(reissner_reference_sample_rate(r) - 48000) < 1e-6);
        reissner_scene_excitation(&s, 48000, 0, NS, in);
        ck_assert_int_eq(reissner_reference_process(r, in, v ? zo : yo, NS), REISSNER_OK);
        reissner_reference_stats st;
        reissner_reference_get_stats(r, &st);
        if (tu_verbose())
            printf("agree: %s: %d steps per sample, %.2f iterations per step\n", integ[v],
                   reissner_reference_substeps(r), (double)st.iterations / st.steps);
        ck_assert_int_eq(st.failures, 0);
        reissner_reference_free(r);
    }
    double d1 = rel_db(y[0], z[0], NS), d2 = rel_db(y[1], z[1], NS);
    double e = 0, a = 0;
    for (int c = 0; c < 2; c++)
        for (int i = 0; i < NS; i++) e += pow(y[c][i] - z[c][i], 2), a += z[c][i] * z[c][i];
    if (tu_verbose())
        printf("agree: stiff vs collocation: %.1f dB (f1 %.1f, f2 %.1f)\n", 10 * log10(e / a), d1, d2);
    ck_assert_msg(10 * log10(e / a) < -100, "stiff vs collocation %.1f dB", 10 * log10(e / a));
}
END_TEST

START_TEST(reference_strong_strike)
{
    reissner_scene s;
    eight_mode_scene(&s, "10");
    char err[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    enum { NS = 144 }; /* 3 ms at 48 kHz; the strike lasts 1 ms */
    static double in[NS], y[2][NS];
    double *yo[2] = {y[0], y[1]};
    reissner_scene_excitation(&s, 48000, 0, NS, in);
    ck_assert_int_eq(reissner_reference_process(r, in, yo, 54), REISSNER_OK);
    double e0 = reissner_reference_energy(r);
    ck_assert_int_eq(reissner_reference_process(r, in + 54, yo, NS - 54), REISSNER_OK);
    double e1 = reissner_reference_energy(r);
    reissner_reference_stats st;
    reissner_reference_get_stats(r, &st);
    if (tu_verbose())
        printf("10 N: %lu steps, %.2f iterations per step, %lu refined, %lu unconverged, E %.6e -> "
               "%.6e (drift %.2e)\n", st.steps, (double)st.iterations / st.steps, st.refined,
               st.failures, e0, e1, fabs(e1 - e0) / e0);
    ck_assert_int_eq(st.failures, 0);
    ck_assert_msg(fabs(e1 - e0) < 1e-6 * e0, "energy drift %.3e", fabs(e1 - e0) / e0);
    reissner_reference_free(r);
}
END_TEST

/* Energy over a long lossless ring-out (D13): the 8-mode scene, undamped, the default 0.3 N
 * strike; from 2 ms (after the strike) the exact energy must stay within 1e-6 relative, with no
 * unconverged step, over 1 s in make check-long (measured 1.15e-9; 1.9e-11 with
 * reference.tolerance = 1e-12, before the five-node initial guess) and 50 ms in make check (the drift grows with the fixed point's
 * tolerance and the step's error, both far below the bound here). */
START_TEST(reference_energy_drift)
{
    reissner_scene s;
    eight_mode_scene(&s, "0.3");
    char err[REISSNER_ERRLEN];
    reissner_reference *r;
    ck_assert_msg(reissner_reference_create(&s, &r, err) == 0, "%s", err);
    const size_t N = tu_long() ? 48000 : tu_quick() ? 480 : 2400, B = 480;
    static double in[480], y[2][480];
    double *yo[2] = {y[0], y[1]};
    reissner_scene_excitation(&s, 48000, 0, 96, in);
    ck_assert_int_eq(reissner_reference_process(r, in, yo, 96), REISSNER_OK); /* 2 ms */
    double e0 = reissner_reference_energy(r), dmax = 0;
    for (size_t t = 96; t < N; t += B) {
        size_t n = N - t < B ? N - t : B;
        ck_assert_int_eq(reissner_reference_process(r, NULL, yo, n), REISSNER_OK);
        dmax = fmax(dmax, fabs(reissner_reference_energy(r) - e0) / e0);
    }
    reissner_reference_stats st;
    reissner_reference_get_stats(r, &st);
    if (tu_verbose())
        printf("drift: %.3f s lossless at 0.3 N: relative energy drift %.3e, %.2f iterations per "
               "step, %lu unconverged\n", N / 48000.0, dmax, (double)st.iterations / st.steps,
               st.failures);
    ck_assert_int_eq(st.failures, 0);
    ck_assert_msg(dmax < 1e-6, "relative energy drift %.3e", dmax);
    reissner_reference_free(r);
}
END_TEST

Suite *reference_suite(void)
{
    Suite *s = suite_create("reference");
    TCase *tc = tcase_create("exact");
    tcase_set_timeout(tc, tu_long() ? 7200 : 300);
    tcase_add_test(tc, reference_tiny_equals_linear);
    tcase_add_test(tc, reference_planar_operators);
    tcase_add_test(tc, reference_resonance);
    if (!tu_quick()) { /* the long runs (20 s) stay out of valgrind's quick pass */
        tcase_add_test(tc, reference_energy_order);
        tcase_add_test(tc, reference_angular_momentum);
        tcase_add_test(tc, reference_pitch_glide);
        tcase_add_test(tc, reference_phantom_partials);
        tcase_add_test(tc, reference_stiff_agrees);
        tcase_add_test(tc, reference_strong_strike);
        tcase_add_test(tc, reference_energy_drift);
    }
    suite_add_tcase(s, tc);
    return s;
}

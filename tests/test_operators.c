/* Tests of the exact Reissner model (MATH §2–§3: D3, D4, D5), each against an independent
 * computation: Euler's rigid-body equations, the explicit linear operator (D6), finite
 * differences of the centroid position (virtual work), integration by parts (weak vs strong),
 * and the local energy balance ∂e/∂t = T·R + T·W + ∂X(T·Λ). */
#include <string.h>
#include <gsl/gsl_integration.h>
#include "testutil.h"
#include "reissner/beam.h"
#include "reissner/operators.h"
#include "reissner/se3.h"

#define PI 3.14159265358979323846

static reissner_beam make_beam(double radius, double tension, reissner_twist tw)
{
    reissner_beam_params p;
    reissner_beam_params_default(&p);
    p.radius = radius;
    p.tension = tension;
    p.twist = tw;
    reissner_beam b;
    ck_assert_int_eq(reissner_beam_init(&b, &p, NULL), 0);
    return b;
}

static void rand6(unsigned long long *s, double *v, double ra, double rb)
{
    for (int i = 0; i < 3; i++) v[i] = tu_rand(s, -ra, ra);
    for (int i = 3; i < 6; i++) v[i] = tu_rand(s, -rb, rb);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* The straight prestressed state u = 0 is an equilibrium: R = 0 exactly. */
START_TEST(exact_equilibrium)
{
    reissner_beam b = make_beam(0.5e-3, 70, REISSNER_TWIST_FREE);
    reissner_point p;
    memset(&p, 0, sizeof p);
    double R[6];
    reissner_exact_strong_residual(&b, &p, NULL, R);
    for (int i = 0; i < 6; i++) ck_assert_close(R[i], 0.0, 1e-12 * b.N0);
    /* its energy density is the prestress energy ½ EA (λ − 1)² */
    ck_assert_rel(reissner_exact_energy_density(&b, &p),
                  0.5 * b.Sigma[3] * pow(b.lambda - 1, 2), 1e-12, 0);
}
END_TEST

/* Rigid-body limit (Σ = 0, no prestress): R = J Ṫ − ad_Tᵀ J T must be Euler's equations
 * (I ω̇ + ω × I ω, m (v̇ + ω × v)), with Ṫ from 5-point finite differences of T(t) along
 * u(t) = u + t u̇ + t²/2 ü.  This checks the sign of the gyroscopic term, which energy cannot
 * see (ω × Iω does no work), and dexp's derivative.  Tolerance 1e-8 relative: the FD
 * truncation error (h = 1e-3, O(h⁴) ≈ 1e-12) and rounding (1e-16/h ≈ 1e-13) are far below. */
START_TEST(exact_rigid_body_euler)
{
    reissner_beam b = make_beam(3e-3, 0, REISSNER_TWIST_FREE);
    for (int i = 0; i < 6; i++) b.Sigma[i] = 0;
    b.N0 = 0;
    unsigned long long seed = 12345;
    for (int trial = 0; trial < 50; trial++) {
        reissner_point p;
        memset(&p, 0, sizeof p);
        rand6(&seed, p.u, 1.5, 0.5);
        rand6(&seed, p.ut, 2.0, 1.0);
        rand6(&seed, p.utt, 3.0, 1.0);
        double R[6];
        reissner_exact_strong_residual(&b, &p, NULL, R);
        double h = 1e-3, Td[6] = {0}, T0[6] = {0};
        const double c[4] = {1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12};
        const double off[4] = {-2, -1, 1, 2};
        for (int s = -1; s < 4; s++) {
            double t = s < 0 ? 0 : off[s] * h, u[6], ut[6], D[36], T[6];
            for (int i = 0; i < 6; i++) {
                u[i] = p.u[i] + t * p.ut[i] + 0.5 * t * t * p.utt[i];
                ut[i] = p.ut[i] + t * p.utt[i];
            }
            reissner_se3_dexp_neg(u, D);
            reissner_mat6_vec(D, ut, T);
            if (s < 0) memcpy(T0, T, sizeof T);
            else
                for (int i = 0; i < 6; i++) Td[i] += c[s] * T[i] / h;
        }
        double *w = T0, *v = T0 + 3, Iw[3] = {b.J[0] * w[0], b.J[1] * w[1], b.J[2] * w[2]};
        double g[3], wv[3];
        cross(w, Iw, g);
        cross(w, v, wv);
        double euler[6];
        for (int i = 0; i < 3; i++) {
            euler[i] = b.J[i] * Td[i] + g[i];
            euler[3 + i] = b.J[3 + i] * (Td[3 + i] + wv[i]);
        }
        double scale = 0;
        for (int i = 0; i < 6; i++) scale = fmax(scale, fabs(euler[i]));
        for (int i = 0; i < 6; i++) ck_assert_close(R[i], euler[i], 1e-8 * scale);
    }
}
END_TEST

/* Linearisation of the exact residual equals the linear operator (D6) component by component.
 * Central difference in the amplitude, ε = 1e-5: the cubic remainder is O(ε²) = 1e-10 relative;
 * tolerance 1e-8 of the size of the terms. */
START_TEST(exact_linearisation_is_d6)
{
    reissner_beam bs[3] = {make_beam(0.5e-3, 70, REISSNER_TWIST_FREE),
                           make_beam(5e-3, 0, REISSNER_TWIST_FIXED),
                           make_beam(2e-3, 900, REISSNER_TWIST_FREE)};
    unsigned long long seed = 99;
    for (int ib = 0; ib < 3; ib++) {
        const reissner_beam *b = &bs[ib];
        double lam = b->lambda, kap = b->kappa;
        for (int trial = 0; trial < 20; trial++) {
            reissner_point p, pp, pm;
            memset(&p, 0, sizeof p);
            rand6(&seed, p.u, 1, 1);
            rand6(&seed, p.du, 10, 10);
            rand6(&seed, p.ddu, 100, 100);
            rand6(&seed, p.ut, 1, 1);
            rand6(&seed, p.utt, 1000, 1000);
            double eps = 1e-5, Rp[6], Rm[6];
            pp = p;
            pm = p;
            for (int i = 0; i < 6; i++) {
                pp.u[i] *= eps; pp.du[i] *= eps; pp.ddu[i] *= eps; pp.ut[i] *= eps; pp.utt[i] *= eps;
                pm.u[i] *= -eps; pm.du[i] *= -eps; pm.ddu[i] *= -eps; pm.ut[i] *= -eps; pm.utt[i] *= -eps;
            }
            reissner_exact_strong_residual(b, &pp, NULL, Rp);
            reissner_exact_strong_residual(b, &pm, NULL, Rm);
            const double *a = p.u, *da = p.du, *db = p.du + 3, *dda = p.ddu,
                         *ddb = p.ddu + 3, *aa = p.utt, *ab = p.utt + 3;
            /* D6 written out */
            double L[6] = {
                b->J[0] * aa[0] - b->Sigma[0] * dda[0],
                b->J[1] * aa[1] - b->Sigma[1] * dda[1] + kap * (db[2] + lam * a[1]),
                b->J[2] * aa[2] - b->Sigma[2] * dda[2] - kap * (db[1] - lam * a[2]),
                b->J[3] * ab[0] - b->Sigma[3] * ddb[0],
                b->J[4] * ab[1] - b->Sigma[4] * ddb[1] + kap * da[2],
                b->J[5] * ab[2] - b->Sigma[5] * ddb[2] - kap * da[1],
            };
            double terms[6] = {
                fabs(b->J[0] * aa[0]) + fabs(b->Sigma[0] * dda[0]),
                fabs(b->J[1] * aa[1]) + fabs(b->Sigma[1] * dda[1]) + fabs(kap * db[2]) + fabs(kap * lam * a[1]),
                fabs(b->J[2] * aa[2]) + fabs(b->Sigma[2] * dda[2]) + fabs(kap * db[1]) + fabs(kap * lam * a[2]),
                fabs(b->J[3] * ab[0]) + fabs(b->Sigma[3] * ddb[0]),
                fabs(b->J[4] * ab[1]) + fabs(b->Sigma[4] * ddb[1]) + fabs(kap * da[2]),
                fabs(b->J[5] * ab[2]) + fabs(b->Sigma[5] * ddb[2]) + fabs(kap * da[1]),
            };
            for (int i = 0; i < 6; i++)
                ck_assert_msg(fabs((Rp[i] - Rm[i]) / (2 * eps) - L[i]) <= 1e-8 * terms[i],
                              "beam %d comp %d: %.12g vs %.12g", ib, i, (Rp[i] - Rm[i]) / (2 * eps), L[i]);
        }
    }
}
END_TEST

/* Dead loads: W·η equals the virtual work of the world force on the centroid's virtual
 * displacement, f·δx, and of the world torque on the virtual rotation δθ (δR Rᵀ = skew δθ),
 * with η = dexp_{-u} δu, δx and δR by central differences (h = 1e-6: O(h²) ≈ 1e-12). */
START_TEST(exact_dead_load_virtual_work)
{
    reissner_beam b = make_beam(0.5e-3, 70, REISSNER_TWIST_FREE);
    unsigned long long seed = 7;
    for (int trial = 0; trial < 100; trial++) {
        double u[6], du[6], D[36], eta[6];
        rand6(&seed, u, 2.0, 0.1);
        rand6(&seed, du, 1.0, 0.1);
        reissner_load ld = {{0}, {0}, 0};
        for (int i = 0; i < 3; i++) {
            ld.f[i] = tu_rand(&seed, -1, 1);
            ld.tau[i] = tu_rand(&seed, -1, 1);
        }
        reissner_point p;
        memset(&p, 0, sizeof p);
        memcpy(p.u, u, sizeof u);
        reissner_fields fl;
        reissner_exact_fields(&b, &p, &ld, &fl);
        reissner_se3_dexp_neg(u, D);
        reissner_mat6_vec(D, du, eta);
        double lhs = 0;
        for (int i = 0; i < 6; i++) lhs += fl.W[i] * eta[i];
        double h = 1e-6, up[6], um[6], xp[3], xm[3], Rp[9], Rm[9], R0[9], x0[3];
        for (int i = 0; i < 6; i++) up[i] = u[i] + h * du[i], um[i] = u[i] - h * du[i];
        double X = 0.3;
        reissner_exact_centroid(&b, X, up, xp, Rp);
        reissner_exact_centroid(&b, X, um, xm, Rm);
        reissner_exact_centroid(&b, X, u, x0, R0);
        double rhs = 0, dR[9], W[9];
        for (int i = 0; i < 3; i++) rhs += ld.f[i] * (xp[i] - xm[i]) / (2 * h);
        for (int i = 0; i < 9; i++) dR[i] = (Rp[i] - Rm[i]) / (2 * h);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                W[3 * i + j] = 0;
                for (int k = 0; k < 3; k++) W[3 * i + j] += dR[3 * i + k] * R0[3 * j + k];
            }
        double dth[3] = {W[7], W[2], W[3]}; /* unskew(δR Rᵀ) */
        for (int i = 0; i < 3; i++) rhs += ld.tau[i] * dth[i];
        ck_assert_close(lhs, rhs, 1e-8);
        /* follower loads: W = (τ, f) unchanged by the rotation */
        ld.follower = 1;
        reissner_exact_fields(&b, &p, &ld, &fl);
        for (int i = 0; i < 3; i++) {
            ck_assert_close(fl.W[i], ld.tau[i], 0);
            ck_assert_close(fl.W[3 + i], ld.f[i], 0);
        }
    }
}
END_TEST

/* A smooth field satisfying the pinned BCs (b ∝ sin, a2, a3 ∝ cos, a1 per twist), with
 * time-quadratic amplitudes: u(X, t) = Σ_m (α + β t + γ t²/2) basis_m(X). */
typedef struct {
    double L, amp[6][4][3];
    int twist_free;
} field;

static int comp_cos(const field *f, int c) { return c == 0 ? f->twist_free : (c == 1 || c == 2); }

static void field_eval(const field *f, double X, double t, reissner_point *p)
{
    memset(p, 0, sizeof *p);
    for (int c = 0; c < 6; c++)
        for (int m = 0; m < 4; m++) {
            int k = m + 1;
            double q = k * PI / f->L, s = sin(q * X), co = cos(q * X);
            const double *A = f->amp[c][m];
            double A0 = A[0] + A[1] * t + 0.5 * A[2] * t * t, A1 = A[1] + A[2] * t, A2 = A[2];
            double bv = comp_cos(f, c) ? co : s;
            double b1 = comp_cos(f, c) ? -q * s : q * co;
            double b2 = -q * q * bv;
            p->u[c] += A0 * bv;
            p->du[c] += A0 * b1;
            p->ddu[c] += A0 * b2;
            p->ut[c] += A1 * bv;
            p->utt[c] += A2 * bv;
        }
}

static void field_random(field *f, unsigned long long *seed, double L, double ra, double rb,
                         int twist_free)
{
    f->L = L;
    f->twist_free = twist_free;
    for (int c = 0; c < 6; c++)
        for (int m = 0; m < 4; m++)
            for (int d = 0; d < 3; d++) {
                double r = c < 3 ? ra : rb;
                f->amp[c][m][d] = tu_rand(seed, -r, r) / (m + 1) * (d == 0 ? 1 : 30.0 * (d + 1));
            }
}

/* ∫ r(φ) dX (D5) = ∫ η·R dX (D4): integration by parts, the boundary term [η·Λ] vanishing at
 * pinned ends (η_b = A φ_b = 0 where b = 0, moments vanish for cos families).  300-point
 * Gauss–Legendre on smooth integrands of wavenumber ≤ 12: exact to rounding; tolerance 1e-9
 * of the integral of the absolute value. */
START_TEST(exact_weak_equals_strong)
{
    unsigned long long seed = 2024;
    gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(300);
    for (int tw = 0; tw < 2; tw++) {
        reissner_beam b = make_beam(2e-3, 70, tw ? REISSNER_TWIST_FREE : REISSNER_TWIST_FIXED);
        for (int trial = 0; trial < 6; trial++) {
            field f;
            field_random(&f, &seed, b.L, 0.3, 0.01 * b.L, tw);
            field phi;
            field_random(&phi, &seed, b.L, 1, 1, tw);
            reissner_load ld = {{0, 0.5, 0.2}, {0.01, 0, 0}, trial % 2};
            double weak = 0, strong = 0, absw = 0;
            for (size_t i = 0; i < 300; i++) {
                double X, w;
                gsl_integration_glfixed_point(0, b.L, i, &X, &w, gl);
                reissner_point p, ph;
                field_eval(&f, X, 0.0, &p);
                field_eval(&phi, X, 0.0, &ph);
                double r = reissner_exact_weak_integrand(&b, &p, &ld, ph.u, ph.du);
                /* the projection form φ·P + φ′·Q is the same integrand */
                double Pv[6], Qv[6], rv = 0, ra = 0;
                reissner_exact_weak_vectors(&b, &p, &ld, Pv, Qv);
                for (int c = 0; c < 6; c++) {
                    rv += ph.u[c] * Pv[c] + ph.du[c] * Qv[c];
                    ra += fabs(ph.u[c] * Pv[c]) + fabs(ph.du[c] * Qv[c]);
                }
                /* same terms summed in another order: rounding of the largest terms */
                ck_assert_close(rv, r, 1e-13 * ra);
                double R[6], D[36], eta[6];
                reissner_exact_strong_residual(&b, &p, &ld, R);
                reissner_se3_dexp_neg(p.u, D);
                reissner_mat6_vec(D, ph.u, eta);
                double s = 0;
                for (int c = 0; c < 6; c++) s += eta[c] * R[c];
                weak += w * r;
                strong += w * s;
                absw += w * fabs(r);
            }
            /* boundary term [η·Λ]_0^L: zero for twist free; for twist fixed the torsional
             * moment GIp Ξ1 meets η1 = (A φ_a)_1 ≠ 0 at the ends (a2, a3 ≠ 0 there) */
            double bnd = 0;
            for (int e = 0; e < 2; e++) {
                reissner_point p, ph;
                field_eval(&f, e ? b.L : 0.0, 0.0, &p);
                field_eval(&phi, e ? b.L : 0.0, 0.0, &ph);
                reissner_fields fl;
                reissner_exact_fields(&b, &p, &ld, &fl);
                double D[36], eta[6], s = 0;
                reissner_se3_dexp_neg(p.u, D);
                reissner_mat6_vec(D, ph.u, eta);
                for (int c = 0; c < 6; c++) s += eta[c] * fl.Lam[c];
                bnd += e ? s : -s;
            }
            if (tw) ck_assert_close(bnd, 0.0, 1e-12 * absw);
            ck_assert_close(weak, strong + bnd, 1e-9 * absw);
        }
    }
    gsl_integration_glfixed_table_free(gl);
}
END_TEST

/* Local energy balance of (D4): ∂e/∂t = T·R + T·W + ∂X(T·Λ) (the gyroscopic term does no work,
 * ad_Ξᵀ Λ pairs with Ξ̇ = T′ + ad_Ξ T), at large amplitude.  ∂t and ∂X by 4th-order central
 * differences (h·q ≈ 1e-3: truncation ≈ 1e-12 relative); tolerance 1e-7 of the largest term. */
START_TEST(exact_energy_balance)
{
    unsigned long long seed = 77;
    for (int tw = 0; tw < 2; tw++) {
        reissner_beam b = make_beam(1e-3, 100, tw ? REISSNER_TWIST_FREE : REISSNER_TWIST_FIXED);
        for (int trial = 0; trial < 10; trial++) {
            field f;
            field_random(&f, &seed, b.L, 0.5, 0.02 * b.L, tw);
            reissner_load ld = {{0.3, -0.2, 0.1}, {0.01, 0.02, -0.01}, trial % 2};
            double X = tu_rand(&seed, 0.05, 0.95) * b.L, ht = 1e-5, hx = 1e-4 * b.L;
            const double c[4] = {1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12}, o[4] = {-2, -1, 1, 2};
            double dedt = 0, dTL = 0;
            for (int s = 0; s < 4; s++) {
                reissner_point p;
                field_eval(&f, X, o[s] * ht, &p);
                dedt += c[s] * reissner_exact_energy_density(&b, &p) / ht;
                field_eval(&f, X + o[s] * hx, 0.0, &p);
                reissner_fields fl;
                reissner_exact_fields(&b, &p, NULL, &fl);
                double tl = 0;
                for (int i = 0; i < 6; i++) tl += fl.T[i] * fl.Lam[i];
                dTL += c[s] * tl / hx;
            }
            reissner_point p;
            field_eval(&f, X, 0.0, &p);
            reissner_fields fl;
            reissner_exact_fields(&b, &p, &ld, &fl);
            double R[6];
            reissner_exact_strong_residual(&b, &p, &ld, R);
            double TR = 0, TW = 0;
            for (int i = 0; i < 6; i++) TR += fl.T[i] * R[i], TW += fl.T[i] * fl.W[i];
            double scale = fmax(fabs(dedt), fmax(fabs(TR), fabs(dTL)));
            ck_assert_close(dedt, TR + TW + dTL, 1e-7 * scale);
        }
    }
}
END_TEST

Suite *operators_suite(void)
{
    Suite *s = suite_create("operators");
    TCase *tc = tcase_create("exact");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, exact_equilibrium);
    tcase_add_test(tc, exact_rigid_body_euler);
    tcase_add_test(tc, exact_linearisation_is_d6);
    tcase_add_test(tc, exact_dead_load_virtual_work);
    tcase_add_test(tc, exact_weak_equals_strong);
    tcase_add_test(tc, exact_energy_balance);
    suite_add_tcase(s, tc);
    return s;
}

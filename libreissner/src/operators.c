/* libreissner — the exact Reissner beam model, pointwise (MATH §2–§3, D1, D3–D5). */
#include <math.h>
#include <string.h>
#include "reissner/operators.h"
#include "reissner/se3.h"
#include "operators_planar.h"

static void vec6_axpy(double *y, double a, const double *x)
{
    for (int i = 0; i < 6; i++) y[i] += a * x[i];
}

/* Body-frame load wrench: dead W = (Rᵀτ, Rᵀf), follower W = (τ, f). */
static void load_wrench(const reissner_load *load, const double a[3], double W[6])
{
    memset(W, 0, 6 * sizeof(double));
    if (!load) return;
    if (load->follower) {
        memcpy(W, load->tau, 3 * sizeof(double));
        memcpy(W + 3, load->f, 3 * sizeof(double));
        return;
    }
    double R[9];
    reissner_so3_exp(a, R);
    for (int i = 0; i < 3; i++) {
        W[i] = R[0 + i] * load->tau[0] + R[3 + i] * load->tau[1] + R[6 + i] * load->tau[2];
        W[3 + i] = R[0 + i] * load->f[0] + R[3 + i] * load->f[1] + R[6 + i] * load->f[2];
    }
}

/* The fields, also returning dexp_{-u} (D) and its X-derivative ∂X dexp_{-u} (DX) for reuse. */
static void fields_dexp(const reissner_beam *b, const reissner_point *p, const reissner_load *load,
                        reissner_fields *fl, double D[36], double DX[36])
{
    const double xi0[6] = {0, 0, 0, b->lambda, 0, 0};
    double Dd[36], e1[6], de1[6], tmp[6];

    reissner_se3_dexp_neg(p->u, D);
    /* T = dexp_{-u} u̇;  Ṫ = dexp_{-u} ü + (d/dt dexp_{-u}) u̇ */
    reissner_mat6_vec(D, p->ut, fl->T);
    reissner_se3_dexp_neg_deriv(p->u, p->ut, Dd);
    reissner_mat6_vec(D, p->utt, fl->Tdot);
    reissner_mat6_vec(Dd, p->ut, tmp);
    vec6_axpy(fl->Tdot, 1.0, tmp);

    /* ε1 = u′ + ad_{ξ0} u,  ε1′ = u″ + ad_{ξ0} u′ */
    reissner_se3_bracket(xi0, p->u, e1);
    vec6_axpy(e1, 1.0, p->du);
    reissner_se3_bracket(xi0, p->du, de1);
    vec6_axpy(de1, 1.0, p->ddu);
    /* Ξ = ξ0 + dexp_{-u} ε1,  Ξ′ = (∂_X dexp_{-u}) ε1 + dexp_{-u} ε1′ */
    reissner_mat6_vec(D, e1, fl->Xi);
    double dev3 = fl->Xi[3];
    fl->Xi[3] += b->lambda;
    reissner_se3_dexp_neg_deriv(p->u, p->du, DX);
    reissner_mat6_vec(DX, e1, fl->dXi);
    reissner_mat6_vec(D, de1, tmp);
    vec6_axpy(fl->dXi, 1.0, tmp);

    /* Λ = Σ (Ξ − ξn) = Λ0 + Σ dexp_{-u} ε1 (Λ0 = (0, N0 e1) exactly: the small strain is not
     * rounded against λ), Λ′ = Σ Ξ′ */
    for (int i = 0; i < 6; i++) {
        double dev = i == 3 ? dev3 : fl->Xi[i];
        fl->Lam[i] = b->Sigma[i] * dev + (i == 3 ? b->N0 : 0.0);
        fl->dLam[i] = b->Sigma[i] * fl->dXi[i];
    }
    load_wrench(load, p->u, fl->W);
}

void reissner_exact_fields(const reissner_beam *b, const reissner_point *p,
                           const reissner_load *load, reissner_fields *fl)
{
    double D[36], DX[36];
    fields_dexp(b, p, load, fl, D, DX);
}

void reissner_exact_strong_residual(const reissner_beam *b, const reissner_point *p,
                                    const reissner_load *load, double R[6])
{
    reissner_fields fl;
    double JT[6], g[6], s[6];
    reissner_exact_fields(b, p, load, &fl);
    for (int i = 0; i < 6; i++) JT[i] = b->J[i] * fl.T[i];
    reissner_se3_adT(fl.T, JT, g);
    reissner_se3_adT(fl.Xi, fl.Lam, s);
    for (int i = 0; i < 6; i++)
        R[i] = b->J[i] * fl.Tdot[i] - g[i] - fl.dLam[i] + s[i] - fl.W[i];
}

double reissner_exact_weak_integrand(const reissner_beam *b, const reissner_point *p,
                                     const reissner_load *load, const double phi[6],
                                     const double dphi[6])
{
    reissner_fields fl;
    double D[36], Dd[36], eta[6], deta[6], tmp[6], JT[6], g[6], s[6];
    reissner_exact_fields(b, p, load, &fl);
    /* η = dexp_{-u} φ,  η′ = (∂_X dexp_{-u}) φ + dexp_{-u} φ′ */
    reissner_se3_dexp_neg(p->u, D);
    reissner_mat6_vec(D, phi, eta);
    reissner_se3_dexp_neg_deriv(p->u, p->du, Dd);
    reissner_mat6_vec(Dd, phi, deta);
    reissner_mat6_vec(D, dphi, tmp);
    vec6_axpy(deta, 1.0, tmp);
    for (int i = 0; i < 6; i++) JT[i] = b->J[i] * fl.T[i];
    reissner_se3_adT(fl.T, JT, g);
    reissner_se3_adT(fl.Xi, fl.Lam, s);
    double r = 0;
    for (int i = 0; i < 6; i++)
        r += eta[i] * (b->J[i] * fl.Tdot[i] - g[i] - fl.W[i] + s[i]) + deta[i] * fl.Lam[i];
    return r;
}

static void mat6T_vec(const double M[36], const double x[6], double y[6])
{
    for (int i = 0; i < 6; i++) {
        double a = 0;
        for (int k = 0; k < 6; k++) a += M[6 * k + i] * x[k];
        y[i] = a;
    }
}

void reissner_exact_weak_vectors(const reissner_beam *b, const reissner_point *p,
                                 const reissner_load *load, double P[6], double Q[6])
{
    reissner_fields fl;
    double D[36], Dd[36], JT[6], g[6], s[6], F[6], tmp[6];
    fields_dexp(b, p, load, &fl, D, Dd);
    for (int i = 0; i < 6; i++) JT[i] = b->J[i] * fl.T[i];
    reissner_se3_adT(fl.T, JT, g);
    reissner_se3_adT(fl.Xi, fl.Lam, s);
    for (int i = 0; i < 6; i++) F[i] = b->J[i] * fl.Tdot[i] - g[i] - fl.W[i] + s[i];
    mat6T_vec(D, F, P);
    mat6T_vec(Dd, fl.Lam, tmp);
    vec6_axpy(P, 1.0, tmp);
    mat6T_vec(D, fl.Lam, Q);
}

double reissner_exact_energy_density(const reissner_beam *b, const reissner_point *p)
{
    reissner_fields fl;
    reissner_exact_fields(b, p, NULL, &fl);
    double e = 0;
    for (int i = 0; i < 6; i++) {
        double d = fl.Xi[i] - (i == 3 ? 1.0 : 0.0);
        e += 0.5 * b->J[i] * fl.T[i] * fl.T[i] + 0.5 * b->Sigma[i] * d * d;
    }
    return e;
}

void reissner_exact_centroid(const reissner_beam *b, double X, const double u[6], double x[3],
                             double R[9])
{
    double V[9];
    reissner_so3_left_jacobian(u, V);
    for (int i = 0; i < 3; i++) x[i] = V[3 * i] * u[3] + V[3 * i + 1] * u[4] + V[3 * i + 2] * u[5];
    x[0] += b->lambda * X;
    if (R) reissner_so3_exp(u, R);
}

/* The weak vectors of reissner_exact_weak_vectors (no load) for a state in the e1–e2 plane,
 * u = (0, 0, θ, b1, b2, 0) and its rates likewise: the same closed forms (D1–D3, D5) restricted to
 * the plane, which they leave invariant (a ∥ e3 ⊥ b, so s = a·b = 0):
 *   dexp_{-u} = [[1, 0], [d, A2]] on (θ; b1, b2), A2 = [[α, β], [−β, α]], d = Q(a, b) e3
 *   = (γ b1 − δ b2, δ b1 + γ b2), α = sin θ/θ = 1 − c2 θ², β = c1 θ, γ = c2 θ, δ = c1, and its
 *   derivative along w: [[0, 0], [w_θ (γ′ b1 − δ′ b2, δ′ b1 + γ′ b2) + (γ w1 − δ w2, δ w1 + γ w2),
 *   w_θ A2′]], α′ = −2 c2 θ + 2 c4 θ³, β′ = c1 + E1 θ², γ′ = c2 − 2 c4 θ², δ′ = E1 θ;
 *   ad_xᵀ y = (y1 x2 − y2 x1; y2 x_θ, −y1 x_θ).
 * The scalar functions are reissner_se3_coefficients' (D2's switches).  u, du, ut, utt, P, Q hold
 * the components (θ, b1, b2). */
void rs_exact_weak_vectors_planar(const reissner_beam *b, const double u[3], const double du[3],
                                  const double ut[3], const double utt[3], double P[3],
                                  double Q[3])
{
    double k[9];
    const double th = u[0], b1 = u[1], b2 = u[2], lam = b->lambda;
    reissner_se3_coefficients(th, k);
    const double c1 = k[1], c2 = k[2], c4 = k[4], E1 = k[5], t2 = th * th;
    const double al = k[0], be = c1 * th, ga = c2 * th, de = c1;
    const double alp = 2.0 * th * (c4 * t2 - c2), bep = c1 + E1 * t2, gap = c2 - 2.0 * c4 * t2,
                 dep = E1 * th;
    const double d1 = ga * b1 - de * b2, d2 = de * b1 + ga * b2;
    /* the derivative's θ column without its w_θ part: (γ′ b1 − δ′ b2, δ′ b1 + γ′ b2) */
    const double e1p = gap * b1 - dep * b2, e2p = dep * b1 + gap * b2;
    /* T = D u̇; Ṫ = D ü + D′[u̇] u̇ */
    const double wt = ut[0], w1 = ut[1], w2 = ut[2];
    const double T0 = wt, T1 = d1 * wt + al * w1 + be * w2, T2 = d2 * wt - be * w1 + al * w2;
    const double dd1 = wt * e1p + ga * w1 - de * w2, dd2 = wt * e2p + de * w1 + ga * w2;
    const double Td0 = utt[0];
    const double Td1 = d1 * utt[0] + al * utt[1] + be * utt[2] + dd1 * wt +
                       wt * (alp * w1 + bep * w2);
    const double Td2 = d2 * utt[0] - be * utt[1] + al * utt[2] + dd2 * wt +
                       wt * (-bep * w1 + alp * w2);
    /* ε1 = u′ + ad_{ξ0} u = (θ′, b1′, b2′ − λθ); Ξ = ξ0 + D ε1; Λ = Λ0 + Σ D ε1 */
    const double x0 = du[0], x1 = du[1], x2 = du[2] - lam * th;
    const double X0 = x0, dev1 = d1 * x0 + al * x1 + be * x2, X2 = d2 * x0 - be * x1 + al * x2;
    const double X1 = dev1 + lam;
    const double L0 = b->Sigma[2] * X0, L1 = b->Sigma[3] * dev1 + b->N0, L2 = b->Sigma[4] * X2;
    /* F = J Ṫ − ad_Tᵀ J T + ad_Ξᵀ Λ */
    const double J0 = b->J[2] * T0, J1 = b->J[3] * T1, J2 = b->J[4] * T2;
    const double F0 = b->J[2] * Td0 - (J1 * T2 - J2 * T1) + (L1 * X2 - L2 * X1);
    const double F1 = b->J[3] * Td1 - J2 * T0 + L2 * X0;
    const double F2 = b->J[4] * Td2 + J1 * T0 - L1 * X0;
    (void)J0;
    /* P = Dᵀ F + (D′[u′])ᵀ Λ,  Q = Dᵀ Λ */
    const double q1 = x0 * e1p + ga * du[1] - de * du[2], q2 = x0 * e2p + de * du[1] + ga * du[2];
    P[0] = F0 + d1 * F1 + d2 * F2 + q1 * L1 + q2 * L2;
    P[1] = al * F1 - be * F2 + x0 * (alp * L1 - bep * L2);
    P[2] = be * F1 + al * F2 + x0 * (bep * L1 + alp * L2);
    Q[0] = L0 + d1 * L1 + d2 * L2;
    Q[1] = al * L1 - be * L2;
    Q[2] = be * L1 + al * L2;
}

/* libreissner — the exact Reissner beam model, pointwise (MATH §2–§3, D1, D3–D5). */
#include <math.h>
#include <string.h>
#include "reissner/operators.h"
#include "reissner/se3.h"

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

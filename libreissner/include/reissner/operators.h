/* libreissner — the exact (untruncated) Reissner beam model, pointwise (MATH §2, §3).
 *
 * H(X, t) = H0(X) exp(û(X, t)),  H0 = [[I, λ X e1], [0, 1]].
 *   T  = dexp_{-u} u̇                                    velocity twist (D1)
 *   Ξ  = ξ0 + dexp_{-u} ε1,  ε1 = u′ + ad_{ξ0} u         strain twist (D3), ξ0 = (0, λ e1)
 *   Λ  = Σ (Ξ − ξn),  ξn = (0, e1)                       internal wrench (Λ0 = (0, N0 e1))
 *   R(u) = J Ṫ − ad_Tᵀ (J T) − Λ′ + ad_Ξᵀ Λ − W          balance law (D4)
 *   weak form, test function φ, η = dexp_{-u} φ:
 *     r(φ) = η·(J Ṫ − ad_Tᵀ J T − W) + η′·Λ + η·ad_Ξᵀ Λ   (D5), ∫0^L r dX = 0
 * Loads (per natural length): a dead force f (fixed in space) at the centroid is W = (0, Rᵀ f),
 * a dead torque τ is W = (Rᵀ τ, 0), R = exp(skew(a)); follower loads are W = (τ, f).
 * Energy density e = ½ T·JT + ½ (Ξ − ξn)·Σ(Ξ − ξn)  (it includes the constant prestress energy).
 * Nothing here is truncated: this is the yardstick of the Taylor-truncated operators. */
#ifndef REISSNER_OPERATORS_H
#define REISSNER_OPERATORS_H
#include "beam.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The state of the field at one point X: u and its derivatives. */
typedef struct {
    double u[6];   /* u */
    double du[6];  /* u′ = ∂u/∂X */
    double ddu[6]; /* u″ */
    double ut[6];  /* u̇ */
    double utt[6]; /* ü */
} reissner_point;

/* A distributed load density at one point. */
typedef struct {
    double f[3];   /* force per natural length [N/m] */
    double tau[3]; /* torque per natural length [N] */
    int follower;  /* 0: dead (world frame), 1: follower (body frame) */
} reissner_load;

/* Kinematic and constitutive fields at a point (all body-frame twists/wrenches). */
typedef struct {
    double T[6], Tdot[6];   /* velocity twist and its time derivative */
    double Xi[6], dXi[6];   /* strain twist and its X-derivative */
    double Lam[6], dLam[6]; /* internal wrench and its X-derivative */
    double W[6];            /* body-frame load wrench */
} reissner_fields;

/* Compute all fields at a point (load may be NULL: no load). (D1, D3, D4) */
REISSNER_API void reissner_exact_fields(const reissner_beam *b, const reissner_point *p,
                                        const reissner_load *load, reissner_fields *fl);

/* Pointwise strong residual R (D4), no damping term. */
REISSNER_API void reissner_exact_strong_residual(const reissner_beam *b, const reissner_point *p,
                                                 const reissner_load *load, double R[6]);

/* Weak-form integrand r(φ) (D5) for a test function with value phi and X-derivative dphi. */
REISSNER_API double reissner_exact_weak_integrand(const reissner_beam *b, const reissner_point *p,
                                                  const reissner_load *load, const double phi[6],
                                                  const double dphi[6]);

/* The weak integrand as r(φ) = φ·P + φ′·Q for every test function φ (D5):
 *   P = dexp_{-u}ᵀ (J Ṫ − ad_Tᵀ J T − W + ad_Ξᵀ Λ) + (∂X dexp_{-u})ᵀ Λ,   Q = dexp_{-u}ᵀ Λ.
 * This is what a projection onto many modes needs (one pointwise evaluation for all modes). */
REISSNER_API void reissner_exact_weak_vectors(const reissner_beam *b, const reissner_point *p,
                                              const reissner_load *load, double P[6], double Q[6]);

/* Energy density e (kinetic + elastic, including the prestress energy). */
REISSNER_API double reissner_exact_energy_density(const reissner_beam *b, const reissner_point *p);

/* World position of the centroid, λ X e1 + V(a) b, and the rotation R = exp(skew(a)). */
REISSNER_API void reissner_exact_centroid(const reissner_beam *b, double X, const double u[6],
                                          double x[3], double R[9]);

#ifdef __cplusplus
}
#endif
#endif

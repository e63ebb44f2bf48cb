/* libreissner — SE(3) / se(3) utilities (MATH §1, D1, D2).
 *
 * Twists u = (a, b) ∈ R^6: a = rotation part, b = translation part.
 * hat:  û = [[skew(a), b], [0, 0]] (4x4).
 * ad_u = [[skew(a), 0], [skew(b), skew(a)]] (6x6), ad_u w = [u, w].
 * Ad_g for g = (R, r): [[R, 0], [skew(r) R, R]].
 * All matrices row-major.  All functions are pure, allocation-free and thread-safe; input and
 * output arrays may not alias unless stated. */
#ifndef REISSNER_SE3_H
#define REISSNER_SE3_H
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* S = skew(a): S w = a × w. */
REISSNER_API void reissner_skew(const double a[3], double S[9]);
/* a = unskew(S) for a skew-symmetric S (uses the antisymmetric part). */
REISSNER_API void reissner_unskew(const double S[9], double a[3]);
/* H = û (4x4), and its inverse map u = vee(H). */
REISSNER_API void reissner_se3_hat(const double u[6], double H[16]);
REISSNER_API void reissner_se3_vee(const double H[16], double u[6]);

/* R = exp(skew(a)) (Rodrigues, series near θ = 0). */
REISSNER_API void reissner_so3_exp(const double a[3], double R[9]);
/* a = log(R), |a| ∈ [0, π]; robust near θ = 0 and θ = π (at θ = π the sign of a is arbitrary). */
REISSNER_API void reissner_so3_log(const double R[9], double a[3]);
/* V(a) = Σ skew(a)^n/(n+1)!: exp(û) = [[R, V b], [0, 1]]. */
REISSNER_API void reissner_so3_left_jacobian(const double a[3], double V[9]);
/* G = exp(û) (4x4 homogeneous), closed form. */
REISSNER_API void reissner_se3_exp(const double u[6], double G[16]);
/* u = log(G) for a rigid transform G (4x4), rotation angle in [0, π]. */
REISSNER_API void reissner_se3_log(const double G[16], double u[6]);

/* ad_u (6x6), and the products ad_u w = [u, w] and ad_uᵀ w (no matrix formed). */
REISSNER_API void reissner_se3_ad(const double u[6], double M[36]);
REISSNER_API void reissner_se3_bracket(const double u[6], const double w[6], double out[6]);
REISSNER_API void reissner_se3_adT(const double u[6], const double w[6], double out[6]);
/* Ad_g (6x6) for g = (R, r) given as a 4x4 transform. */
REISSNER_API void reissner_se3_Ad(const double G[16], double M[36]);

/* dexp_{-u} = Σ_{n≥0} (−ad_u)^n/(n+1)! (6x6), closed form (D2) with Taylor series near θ = 0.
 * exp(−û) d/dt exp(û) = (dexp_{-u} u̇)^   (D1). */
REISSNER_API void reissner_se3_dexp_neg(const double u[6], double M[36]);
/* dexp_{+u} = Σ ad_u^n/(n+1)! = dexp_{-(-u)}: d/dt exp(û) exp(−û) = (dexp_{u} u̇)^. */
REISSNER_API void reissner_se3_dexp_pos(const double u[6], double M[36]);
/* The inverse of dexp_{-u} (6x6), closed form; singular at θ = 2π k, k ≥ 1. */
REISSNER_API void reissner_se3_dexp_neg_inv(const double u[6], double M[36]);
/* Directional derivative D = d/ds dexp_{-(u + s w)} at s = 0 (6x6), closed form with series near
 * θ = 0: needed for Ṫ = dexp_{-u} ü + D[u̇] u̇ and Ξ′ (D3, D4). */
REISSNER_API void reissner_se3_dexp_neg_deriv(const double u[6], const double w[6], double D[36]);

/* The scalar functions of θ behind D2 and its derivative, as this module evaluates them (Taylor
 * series in θ² below a switch angle, closed form above; relative error measured ≤ 3.1 DBL_EPSILON
 * for |θ| ≤ 6):
 *   k[0] = sin θ/θ,  k[1..4] = c1, c2, c3, c4 of D2,
 *   k[5] = (1/θ) dc1/dθ = 2 c3 − c2,  k[6] = (1/θ) dc4/dθ,  k[7] = (1/θ) d k[5]/dθ,
 *   k[8] = (1 − (θ/2) cot(θ/2))/θ², so that V(a)⁻¹ = I − ½ â + k[8] â² (singular at θ = 2π).
 * Also (1/θ) dc2/dθ = −2 c4.  For callers that assemble the blocks themselves, and for the
 * tests of the series switch points. */
REISSNER_API void reissner_se3_coefficients(double theta, double k[9]);

/* Small dense helpers used throughout (row-major): y = M x (6x6), C = A B (6x6). */
REISSNER_API void reissner_mat6_vec(const double M[36], const double x[6], double y[6]);
REISSNER_API void reissner_mat6_mul(const double A[36], const double B[36], double C[36]);

#ifdef __cplusplus
}
#endif
#endif

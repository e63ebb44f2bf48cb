/* libreissner — Taylor-truncated ("jet") weak-form operators, generic in the order (MATH §5).
 *
 * A jet is a truncated power series in the amplitude ε: x(ε) = Σ_{n=0}^{N} ε^n x_n, stored as the
 * coefficients x_0..x_N (N ≤ REISSNER_JET_MAX).  Every operation here returns the exact Taylor
 * coefficients of order 0..N of the corresponding exact expression along the path (Cauchy
 * products truncated at N); coefficients above N are neither read nor written.
 *
 * The expansion is about the straight prestressed state H0 (u = 0): the order-0 coefficient of
 * every displacement jet (u and its derivatives u′, u″, u̇, ü) is zero and is NEVER READ (it is
 * taken as 0 whatever it holds).  The order-0 parts of the model are the reference strain
 * ξ0 = (0, λ e1) and the prestress Λ0 = (0, N0 e1) (D3).  Because u has no order-0 part, every
 * series in ad_u terminates for jets: (ad_u)^k w has no coefficient below order k, so
 *   dexp_{-u} w = Σ_{k=0}^{N} (−ad_u)^k w/(k+1)!                                      (D1, D2)
 * is exact to order N (k stops at N − (lowest order of w)).
 *
 * Derivatives (Ṫ, Ξ′, ∂X dexp_{-u}) are taken by tangent ("dual number") propagation through the
 * same series: with a second parameter s along which u moves by du and w by dw,
 *   d/ds [(−ad_u)^k w/(k+1)!] obeys v_k = −ad_u v_{k−1}/(k+1),
 *   v̇_k = −(ad_u v̇_{k−1} + ad_du v_{k−1})/(k+1),
 * which is O(N) brackets per order instead of the O(N²) of the expanded product rule.  With
 * du = u̇, w = u̇, dw = ü this is Ṫ = (d/dt dexp_{-u}) u̇ + dexp_{-u} ü (D1, D4); with du = u′ it is
 * ∂X dexp_{-u}, needed for Ξ′ (D3) and for the weak vector P (D5).
 *
 * Layout: fixed-size arrays, coefficient-major (c[n][0..5]), no allocation; all functions are
 * pure and thread-safe.  Unless stated, outputs may not alias inputs.  0 ≤ N ≤ REISSNER_JET_MAX
 * is the caller's responsibility (checked by assert only). */
#ifndef REISSNER_JETS_H
#define REISSNER_JETS_H
#include "beam.h"

#ifdef __cplusplus
extern "C" {
#endif

#define REISSNER_JET_MAX 5

/* Scalar jet: c[n] is the coefficient of ε^n. */
typedef struct {
    double c[REISSNER_JET_MAX + 1];
} reissner_jet;

/* 6-vector jet (twist or wrench, rotation part first): c[n][i] is component i of ε^n. */
typedef struct {
    double c[REISSNER_JET_MAX + 1][6];
} reissner_jet6;

/* Jets of the field at one point X (each order-0 coefficient is not read: expansion about H0).
 * The five jets are independent inputs pointwise; in a modal run, the order-m coefficients are
 * u_m and its derivatives from the basis and the resonator states (MATH §5). */
typedef struct {
    reissner_jet6 u;   /* u */
    reissner_jet6 du;  /* u′ = ∂u/∂X */
    reissner_jet6 ddu; /* u″ (only the strong residual reads it) */
    reissner_jet6 ut;  /* u̇ */
    reissner_jet6 utt; /* ü */
} reissner_jetpoint;

/* A load density that enters at order 1: the load is ε·(tau, f) (the input is an order-1 jet,
 * MATH §5).  follower = 0: dead load (world frame), W = (Rᵀ τ, Rᵀ f) with R = exp(skew a);
 * follower = 1: W = (τ, f) in the body frame (operators.h). */
typedef struct {
    double f[3];   /* force per natural length [N/m], order-1 coefficient */
    double tau[3]; /* torque per natural length [N], order-1 coefficient */
    int follower;
} reissner_jetload;

/* --- elementary jet arithmetic (all O(N) or O(N²) in the order; out may alias x or y for the
 * linear operations add/scale/axpy, not for the products) --- */

/* out = x + y.  (scalar jets) */
REISSNER_API void reissner_jet_add(int N, const reissner_jet *x, const reissner_jet *y,
                                   reissner_jet *out);
/* out = s x. */
REISSNER_API void reissner_jet_scale(int N, double s, const reissner_jet *x, reissner_jet *out);
/* out = x y: out_n = Σ_{i=0}^{n} x_i y_{n−i} (Cauchy product truncated at N). */
REISSNER_API void reissner_jet_mul(int N, const reissner_jet *x, const reissner_jet *y,
                                   reissner_jet *out);

/* out = x + y (6-vector jets). */
REISSNER_API void reissner_jet6_add(int N, const reissner_jet6 *x, const reissner_jet6 *y,
                                    reissner_jet6 *out);
/* out = s x. */
REISSNER_API void reissner_jet6_scale(int N, double s, const reissner_jet6 *x, reissner_jet6 *out);
/* y += s x. */
REISSNER_API void reissner_jet6_axpy(int N, double s, const reissner_jet6 *x, reissner_jet6 *y);

/* out = [x, y] = ad_x y, out_n = Σ_i [x_i, y_{n−i}]  (§1: [x, y] = (ax × ay, ax × by + bx × ay)).
 * Unlike the operators below, these read every coefficient of x and y, order 0 included. */
REISSNER_API void reissner_jet6_bracket(int N, const reissner_jet6 *x, const reissner_jet6 *y,
                                        reissner_jet6 *out);
/* out = ad_xᵀ y, out_n = Σ_i ad_{x_i}ᵀ y_{n−i}  (§1: ad_xᵀ y = (ya × ax + yb × bx, yb × ax)). */
REISSNER_API void reissner_jet6_adT(int N, const reissner_jet6 *x, const reissner_jet6 *y,
                                    reissner_jet6 *out);

/* --- dexp_{-u} on jets (u: order-0 coefficient not read) --- */

/* out = dexp_{-u} w = Σ_k (−ad_u)^k w/(k+1)!   (D1, D2; matrix-free; w read from order 0). */
REISSNER_API void reissner_jet6_dexp_neg(int N, const reissner_jet6 *u, const reissner_jet6 *w,
                                         reissner_jet6 *out);
/* out = dexp_{-u}ᵀ w = Σ_k (−ad_uᵀ)^k w/(k+1)!   (the transpose of D1, used for η = dexp_{-u}φ
 * in D5: φ·P = η·F  ⇔  P = dexp_{-u}ᵀ F). */
REISSNER_API void reissner_jet6_dexp_neg_T(int N, const reissner_jet6 *u, const reissner_jet6 *w,
                                           reissner_jet6 *out);
/* Value and tangent along a parameter s (∂s u = du, ∂s w = dw; du's order-0 coefficient is not
 * read, dw may be NULL for ∂s w = 0):
 *   out = dexp_{-u} w,   dout = ∂s(dexp_{-u} w) = D[du] w + dexp_{-u} dw
 * (D[du] = the directional derivative of dexp_{-u}, se3.h reissner_se3_dexp_neg_deriv).
 *   Ṫ  = tangent with (du, w, dw) = (u̇, u̇, ü)                (D1, D4)
 *   Ξ′ = tangent with (du, w, dw) = (u′, ε1, ε1′)             (D3) */
REISSNER_API void reissner_jet6_dexp_neg_tangent(int N, const reissner_jet6 *u,
                                                 const reissner_jet6 *du, const reissner_jet6 *w,
                                                 const reissner_jet6 *dw, reissner_jet6 *out,
                                                 reissner_jet6 *dout);
/* The same for the transpose: out = dexp_{-u}ᵀ w, dout = D[du]ᵀ w + dexp_{-u}ᵀ dw.
 * With du = u′, dw = NULL: dout = (∂X dexp_{-u})ᵀ w, the second term of P in D5. */
REISSNER_API void reissner_jet6_dexp_neg_T_tangent(int N, const reissner_jet6 *u,
                                                   const reissner_jet6 *du, const reissner_jet6 *w,
                                                   const reissner_jet6 *dw, reissner_jet6 *out,
                                                   reissner_jet6 *dout);

/* Body-frame load wrench of an order-1 load ε·(τ, f) (§2):
 *   dead:     W = (Rᵀ τ, Rᵀ f), Rᵀ = exp(−skew a) = Σ_k (−â)^k/k!  (W_n = ((−â)^{n−1}/(n−1)!)(τ, f)
 *             Cauchy-expanded; a = rotation part of the jet u, order 0 not read);
 *   follower: W = (τ, f) at order 1 only.
 * ld = NULL: W = 0. */
REISSNER_API void reissner_jet_load_wrench(int N, const reissner_jet6 *u,
                                           const reissner_jetload *ld, reissner_jet6 *W);

/* --- the beam operators on jets --- */

/* The weak vectors of D5 along the path, truncated at order N:
 *   P = dexp_{-u}ᵀ (J Ṫ − ad_Tᵀ J T − W + ad_Ξᵀ Λ) + (∂X dexp_{-u})ᵀ Λ,   Q = dexp_{-u}ᵀ Λ,
 * with T = dexp_{-u} u̇ and Ṫ (D1), Ξ = ξ0 + dexp_{-u} ε1, ε1 = u′ + ad_{ξ0} u (D3),
 * Λ = Λ0 + Σ dexp_{-u} ε1, W as reissner_jet_load_wrench (ld may be NULL).  P_n, Q_n are exactly
 * the ε^n Taylor coefficients of reissner_exact_weak_vectors evaluated along
 * u(ε) = Σ ε^m u_m, u′(ε) = Σ ε^m u′_m, ..., load ε (τ, f).  P_0 = 0, Q_0 = Λ0.  u″ is not read.
 *
 * Order 1 (the linear operator; tests/test_jets.c checks it against this formula):
 *   P_1 = J ü_1 + ad_{ξ0}ᵀ Σ ε1 + ad_{ε1}ᵀ Λ0 − W_1 − ½ ad_{u′}ᵀ Λ0,
 *   Q_1 = Σ ε1 − ½ ad_uᵀ Λ0        (ε1, u, u′ at order 1).
 * The two −½ terms are pointwise a null Lagrangian: φ·ad_{u′}ᵀΛ0 + φ′·ad_uᵀΛ0 = ∂X(Λ0·[u, φ]),
 * which integrates to the boundary term [Λ0·[u, φ]]₀ᴸ = 0 for pinned ends (b = 0, φ_b = 0).
 *
 * Volterra sources (MATH §5, "u_n := 0"): the order-n coefficient of P, Q is affine in the
 * order-n inputs, P_n = P_1-map(u_n) + s_P,n(u_1..u_{n−1}), because order-n inputs can only
 * multiply order-0 quantities.  To get the order-n source integrand, call this function with
 * the order-n coefficients of ALL FIVE jets (u, u′, u″, u̇, ü) set to zero (u′_n, u″_n are
 * derivatives of u_n) and orders 1..n−1 filled in; then P_n, Q_n = s_P,n, s_Q,n and the modal
 * force of order n is g_n,j = −∫ (φ_j·P_n + φ_j′·Q_n) dX.  For n = 1 this gives −W_1 (the input).
 * Orders above n of that call are meaningless and may be skipped by passing N = n.
 * Cost (measured, gcc -O2, dead load, one core): ~0.15 µs at N = 1, ~0.4 µs at N = 2,
 * ~0.8 µs at N = 3, ~1.4 µs at N = 4, ~2.2 µs at N = 5 (REISSNER_VERBOSE=1 build/tests/run_tests
 * jets prints it). */
REISSNER_API void reissner_jet_weak_vectors(const reissner_beam *b, int N,
                                            const reissner_jetpoint *p, const reissner_jetload *ld,
                                            reissner_jet6 *P, reissner_jet6 *Q);

/* The strong residual of D4 along the path, truncated at N (no damping term):
 *   R = J Ṫ − ad_Tᵀ (J T) − Λ′ + ad_Ξᵀ Λ − W,   Λ′ = Σ Ξ′ (Ξ′ by the tangent with du = u′,
 *   w = ε1, dw = ε1′ = u″ + ad_{ξ0} u′).
 * The Taylor coefficients of reissner_exact_strong_residual; R_0 = 0.  For u = ε u_1 (orders ≥ 2
 * of the inputs zero) R_2, R_3 are the R2, R3 of D7. */
REISSNER_API void reissner_jet_strong_residual(const reissner_beam *b, int N,
                                               const reissner_jetpoint *p,
                                               const reissner_jetload *ld, reissner_jet6 *R);

#ifdef __cplusplus
}
#endif
#endif

/* libreissner — internal: the evaluations of the output quantities (outputs.c), for the modal
 * model, the Volterra runtime, the order-2 kernel and the reference solver (MATH §7). */
#ifndef REISSNER_OUTPUTS_INTERNAL_H
#define REISSNER_OUTPUTS_INTERNAL_H
#include "fieldgrid.h"
#include "wpoly.h"
#include "reissner/jets.h"
#include "reissner/modal.h"
#include "reissner/operators.h"
#include "reissner/outputs.h"

/* Order 1: reissner_mode_output_coef (declared in reissner/modal.h, defined in outputs.c): the
 * value of output o per unit η_j: φ_j,c(X) for u, its translation part for x (V(a) b ≈ b), and
 * for the support wrench Σ ε1(φ_j) + â N0 e1 at X = 0 with ε1 = φ′ + ad_ξ0 φ (D3). */

/* Orders 1..N of a nonlinear output (kinds x and support) from the jets of u, u′, u̇, ü at its
 * point, into y[0..N−1]:
 *   x:        V(a) b = Σ_q â^q b/(q+1)!, its rates by tangent propagation (D3);
 *   support:  R(0) Λ(0) − Λ0, Λ = Λ0 + Σ dexp_{-u} ε1, ε1 = u′ + [ξ0, u] (D3, D4). */
void rs_output_jet(const reissner_beam *b, const reissner_output *o, const reissner_jetpoint *jp,
                   int N, double *y);

/* The order-n part of a nonlinear output (kinds x and support) without its linear term in u_n,
 * compiled to a polynomial in the lower orders' fields at the point (wpoly.h, by polarisation of
 * rs_output_jet; the u′ variables are the strains ε1, as for the sources): the order-n part is
 * Σ_j c_oj η_n,j (the linear coefficient, of η̇ or η̈ for x.vel, x.acc) plus row 0 of w. */
reissner_status rs_output_compile(rs_wpoly *w, const reissner_beam *b, const reissner_output *o,
                                  int n, int comps[4][6], char *err);

/* The exact value of output o at X from the fields of the point (reference solver): u
 * components, the world centroid displacement x(X) − λ X e1 and its rates R T_v, d/dt(R T_v),
 * the support wrench R(0) Λ(0) − N0 e1 (D4). */
double rs_output_exact(const reissner_beam *b, const reissner_output *o, double X,
                       const reissner_point *p);
#endif

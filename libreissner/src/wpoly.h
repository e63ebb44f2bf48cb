/* libreissner — internal: the order-n weak vectors as compiled pointwise polynomials.
 *
 * With u_n := 0 (MATH §5), the order-n Taylor coefficients P_n, Q_n of the weak vectors (D5,
 * jets.h reissner_jet_weak_vectors, no load) are, at every point, polynomials with constant
 * coefficients (a uniform beam: J, Σ, ξ0, Λ0 do not depend on X) in the pointwise data
 * z_m = (u_m, u′_m, u̇_m, ü_m) of the lower orders m < n, homogeneous of weight n (z_m has weight
 * m):
 *   n = 2:  P_2 = Σ_{i≤j} c_ij z1_i z1_j,
 *   n = 3:  P_3 = Σ_{i≤j≤k} c_ijk z1_i z1_j z1_k + Σ_{i,l} d_il z1_i z2_l.
 * The coefficients are extracted once, at plan time, from the jets themselves by exact
 * polarisation (D7 by construction: the jets carry every cross term, dexp_{-u}φ included):
 *   c_ii = p(e_i),  c_ij = p(e_i + e_j) − p(e_i) − p(e_j),
 *   cubic: c_iii = p(e_i), c_iij, c_ijj from p(±e_i + e_j), c_ijk by inclusion–exclusion over
 *   {i, j, k}, and d_il = p(e_i + f_l) − p(e_i)  (no pure-z2 term has weight 3).
 * The variables of field 1 are the linear strains ε1 = u′ + ad_ξ0 u (D3) rather than u′: the
 * large shear stiffness κs G A then multiplies the small shear strains b2′ − λ a3, b3′ + λ a2
 * formed once per point, instead of monomials in u′ and u that would cancel to ~ε·κs G A.
 * Extraction noise (cancellation of large diagonal values) is dropped below 16 ε times the
 * magnitudes it was computed from.  Only the variables of families reachable at order m (parity
 * classes, MATH §5) and the outputs reachable at order n are kept: the others are exactly zero.
 * Then evaluating the source on np points costs (number of terms) × np multiply-adds, against the
 * generic jets' O(N² · 6²) per point. */
#ifndef REISSNER_WPOLY_H
#define REISSNER_WPOLY_H
#include "reissner/beam.h"
#include "reissner/jets.h"
#include "reissner/common.h"

typedef struct {
    int n;          /* order of the source */
    int nterm;
    /* term t: out row (0..5 P, 6..11 Q), coefficient, up to three factors as (order m, row
     * f·6 + c of the field layout of fieldgrid.h), factor 3 absent when fm[t][2] = 0 */
    int *out;
    double *coef;
    int (*fm)[3], (*frow)[3];
    int outs[12];   /* rows written by some term */
    unsigned long rows[4]; /* per order m: the field rows (bit f·6 + c) some term reads */
} rs_wpoly;

/* Build the order-n polynomial (n = 2 or 3) for a beam.  comps[m][c] (m = 1..n−1) is 1 when
 * component c may be nonzero at order m; outs[c] (0..5) when P_n, Q_n component c may be nonzero. */
reissner_status rs_wpoly_build(rs_wpoly *w, const reissner_beam *b, int n, int comps[4][6],
                               const int outs[6], char *err);
/* The same extraction for another function of the jets: fn(ctx, n, jp, out) writes the order-n
 * coefficients of its rows (out[r], r < 12; outs[r % 6] selects the rows kept) at the jet point
 * jp, whose order-n entries are zero (u_n := 0).  Used for the outputs (outputs.c). */
typedef void (*rs_wpoly_fn)(const void *ctx, int n, const reissner_jetpoint *jp, double out[12]);
reissner_status rs_wpoly_build_fn(rs_wpoly *w, const reissner_beam *b, int n, int comps[4][6],
                                  const int outs[6], rs_wpoly_fn fn, const void *ctx, char *err);
void rs_wpoly_free(rs_wpoly *w);

/* Turn the u′ rows of one order's fields (layout as above, rows f·6 + c) into ε1 = u′ + ad_ξ0 u:
 * b2′ − λ a3 and b3′ + λ a2 (the other components of ad_ξ0 u vanish). */
void rs_wpoly_strain(double *fld, size_t ld, size_t np, double lambda);

/* PQ[row][p] = w[p] · (the polynomial's row at point p), rows 0..11 (P then Q), p < np, from the
 * per-order fields fld (order m at fld + (m − 1)·30·ld, row r at + r·ld, ld ≥ np the leading
 * dimension; the u′ rows holding ε1, rs_wpoly_strain).  Rows no term writes are zeroed. */
void rs_wpoly_eval(const rs_wpoly *w, const double *fld, size_t ld, size_t np, const double *wt,
                   double *PQ);
/* The same for the rows some term writes only (w->outs[r]); the others are left as they are (the
 * sources' projection skips them: rs_grid_project_some). */
void rs_wpoly_eval_some(const rs_wpoly *w, const double *fld, size_t ld, size_t np,
                        const double *wt, double *PQ);
#endif

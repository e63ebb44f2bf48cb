/* libreissner — internal: the renormalised series (MATH §10, D40–D42), implemented by renorm.c.
 *
 * Γ_kj (D40): the frequency shift of mode k per squared amplitude of mode j, Ω_k² = ω_k² +
 * Σ_j Γ_kj A_j², computed at plan time by a harmonic-balance projection of the model's own
 * order-2 and order-3 sources (rs_volterra_source_at of an order-3 plan of the same scene). */
#ifndef REISSNER_RENORM_INTERNAL_H
#define REISSNER_RENORM_INTERNAL_H
#include "reissner/model.h"

/* Γ over n modes of the basis mb (their indices modes[0..n-1] in mb, matched in the order-3 plan
 * by family, branch and wavenumber): gamma[a * n + b] = Γ_{modes[a], modes[b]}, in 1/(s²·η²)
 * (η the mass-normalised modal coordinate).  A mode that cannot be found in the order-3 plan, or
 * whose harmonic balance is singular, gets a zero row and column.  Plans and frees its own
 * order-3 model (FFTW plans, rule): O(n² · 50) source evaluations. */
reissner_status rs_renorm_gamma(const reissner_scene *scene, const reissner_modal *mb, int n,
                                const int *modes, double *gamma, char *err);
#endif

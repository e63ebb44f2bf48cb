/* libreissner — exact discretisation of one modal resonator (MATH §5, §6).
 *
 *   ẍ + 2σ ẋ + ω² x = g(t),   σ ≥ 0, ω ≥ 0,
 *
 * over one step of length h with g reconstructed by a hold:
 *   ZOH: g(t_n + τ) = g0                       (τ ∈ [0, h))
 *   FOH: g(t_n + τ) = g0 + (g1 − g0) τ/h       (g0 = right limit at t_n, g1 = left limit at t_{n+1})
 * The state s = (x, ẋ) advances exactly:
 *   s_{n+1} = Φ s_n + γ0 g0 + γ1 g1,   Φ = e^{Ah},  A = [[0, 1], [−ω², −2σ]],
 *   γ0 = ∫0^h e^{A(h−τ)} (1 − τ/h) dτ e2,  γ1 = ∫0^h e^{A(h−τ)} (τ/h) dτ e2   (FOH),
 *   γ0 = ∫0^h e^{Aτ} dτ e2,  γ1 = 0                                           (ZOH).   (D8)
 * Every regime is covered (under-, critically and over-damped, ω = 0, σ = 0, any ωh): the closed
 * forms are replaced by their series where they cancel.  Unconditionally stable: |eig Φ| ≤ 1. */
#ifndef REISSNER_RESONATOR_H
#define REISSNER_RESONATOR_H
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double phi[4]; /* Φ, row-major: x' = phi[0] x + phi[1] v + ..., v' = phi[2] x + phi[3] v + ... */
    double g0[2];  /* γ0: weight of the start-of-step input value */
    double g1[2];  /* γ1: weight of the end-of-step input value (zero for ZOH) */
} reissner_resonator;

/* Design the exact one-step map (D8) for ω ≥ 0, σ ≥ 0, h > 0, all finite.
 * Returns REISSNER_EINVAL (with a message naming the argument) otherwise, and REISSNER_ENUM when a
 * weight is not representable in double (e.g. h²/2 with ω = σ = 0 and h = 1e300). */
REISSNER_API reissner_status reissner_resonator_design(double omega, double sigma, double h,
                                                       reissner_hold hold, reissner_resonator *r,
                                                       char *err);

/* One exact step of the state (x, v) with start/end input values g0, g1 (g1 ignored by ZOH
 * coefficients since γ1 = 0). */
static inline void reissner_resonator_step(const reissner_resonator *r, double *x, double *v,
                                           double g0, double g1)
{
    double xn = r->phi[0] * *x + r->phi[1] * *v + r->g0[0] * g0 + r->g1[0] * g1;
    double vn = r->phi[2] * *x + r->phi[3] * *v + r->g0[1] * g0 + r->g1[1] * g1;
    *x = xn;
    *v = vn;
}

#ifdef __cplusplus
}
#endif
#endif

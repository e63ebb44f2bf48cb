/* libreissner — the exact reference solver: the yardstick of every approximation (MATH §3, §6).
 *
 * The exact weak form (D5), with no Taylor truncation, on the modal basis of the scene's
 * reference mode set (reissner_modeset_rule with [reference] order: every family reached up to
 * that order, wavenumbers up to n·K for a family first reached at order n, all modes dynamic):
 *   η̈_j + 2σ_j η̇_j + ω_j² η_j = p_j F(t) + N_j(η, η̇, η̈, F),
 *   N_j = −(r_j − η̈_j − ω_j² η_j + p_j F),   r_j = ∫0^L r(φ_j) dX  (D5, exact closed-form dexp),
 * i.e. Lagrange's equations of the Reissner beam restricted to the modal subspace (with the modal
 * loss).  r_j is assembled by Gauss–Legendre quadrature of the pointwise weak vectors (P, Q) and
 * the load by its own rule on the load's support (a point load: one node).
 *
 * Time integration ([reference] integrator):
 *   stiff (default, D13): Radau IIA collocation with s = 3 nodes per internal step; each mode
 *     with ω h ≤ 2 is integrated exactly (exponentially) for the polynomial forcing through the
 *     node values, each faster mode (the shear branch, high axial modes) by the classical,
 *     L-stable collocation of its own linear equation, so the step is set by the audio band's
 *     sources (reference.order × cutoff at ω h ≤ 2), not by the fastest mode;
 *   collocation (D9): exponential Radau collocation with s = 2 nodes c = (1/3, 1), every mode's
 *     flow exact, every mode resolved (ω h ≤ 1) or damped within a step (σ h ≥ 1).
 * Either way the node values of N solve a fixed point (Anderson acceleration) to changes below
 * 1e-9 (stiff) or 1e-12 (collocation) of the linear terms, or to stagnation at the rounding floor;
 * the stiff integrator redoes a step that does not get there as two halves (up to 5 times), and a
 * step that still does not is counted (reissner_reference_stats.failures).  The input samples are reconstructed by the scene's
 * [excite] hold, exactly as in the synth.  Outputs are the exact nonlinear quantities: u, the
 * world displacement V(a) b and its rates, the support wrench R(0) Λ(0) − Λ0. */
#ifndef REISSNER_REFERENCE_H
#define REISSNER_REFERENCE_H
#include "common.h"
#include "decimator.h"
#include "modal.h"
#include "scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct reissner_reference reissner_reference;

/* Plan the reference solver of a scene (validated first, copied).  It runs at the synth's
 * internal rate, the scene's synth.sample_rate times the synth's oversampling M (1 at order 1),
 * with [reference] substeps internal steps per internal sample (0 = automatic: stiff, every mode
 * up to the cutoff at ω h ≤ 2; collocation, every mode resolved, ω h ≤ 1, or damped within a
 * step, σ h ≥ 1), and takes its input and gives its outputs at synth.sample_rate, like the synth:
 * the input held or interpolated over the internal samples by the scene's [excite] hold, the
 * outputs decimated by the synth's linear-phase filter (D10; latency below). */
REISSNER_API reissner_status reissner_reference_create(const reissner_scene *scene,
                                                       reissner_reference **out, char *err);
REISSNER_API void reissner_reference_free(reissner_reference *r);
REISSNER_API void reissner_reference_reset(reissner_reference *r);

/* The reference's modal basis (all modes dynamic); the rate of process() (the scene's
 * synth.sample_rate) and the internal rate (M times it); internal steps per internal sample; the
 * points of the pointwise rule; the outputs' delay in samples (the decimator's, as
 * reissner_synth_latency; 0 for M = 1): output i represents time (i − latency)/fs. */
REISSNER_API const reissner_modal *reissner_reference_modal(const reissner_reference *r);
REISSNER_API double reissner_reference_sample_rate(const reissner_reference *r);
REISSNER_API double reissner_reference_internal_rate(const reissner_reference *r);
REISSNER_API int reissner_reference_substeps(const reissner_reference *r);
REISSNER_API int reissner_reference_n_points(const reissner_reference *r);
REISSNER_API int reissner_reference_latency(const reissner_reference *r);

/* The pointwise rule's own error: with the stiff integrator the rule (the uniform grid's trapezoid
 * rule, by r2r transforms, where every term keeps its sin/cos parity: twist free or no torsion
 * mode; else Gauss–Legendre) is sized at plan time by a doubling check (from the points that
 * integrate the linear terms exactly, growing by half until the nonlinear forcing N at a test
 * state, the static deflection under twice the scene's force amplitude, agrees with a rule of
 * twice the points within 1e-9 of its size); this returns that relative difference (NaN for the collocation integrator, whose rule is P = (order + 2) kmax
 * unchecked).  And the number of modes the stiff integrator takes by the L-stable collocation
 * (ω h > 2; 0 for the collocation integrator). */
REISSNER_API double reissner_reference_rule_error(const reissner_reference *r);
REISSNER_API int reissner_reference_stiff_modes(const reissner_reference *r);

/* Process n samples at synth.sample_rate (same contract as reissner_synth_process): in[i] the
 * input force (NULL = silence), out[o][i] the exact outputs, decimated when M > 1.  Returns
 * REISSNER_ENUM when a step's fixed point did not converge (stats.failures) or a value went
 * non-finite (the solver then resets to rest, stats.resets; that output sample is 0). */
REISSNER_API reissner_status reissner_reference_process(reissner_reference *r, const double *in,
                                                        double *const *out, size_t n);

/* Modal state (η, η̇) in the reference's mode order: read or set (for tests; setting it keeps
 * the decimator's history and the input's hold, so with M > 1 the next latency's outputs mix). */
REISSNER_API void reissner_reference_get_state(const reissner_reference *r, double *eta,
                                               double *etadot);
REISSNER_API void reissner_reference_set_state(reissner_reference *r, const double *eta,
                                               const double *etadot);

/* Exact energy ∫ e dX (D4's energy, minus the constant prestress energy) by the solver's
 * quadrature, and the spatial angular momentum about the origin ∫ x × ρA ẋ + R J_a ω dX. */
REISSNER_API double reissner_reference_energy(const reissner_reference *r);
REISSNER_API void reissner_reference_angular_momentum(const reissner_reference *r, double Lw[3]);

/* Diagnostics: total fixed-point iterations and steps so far (refined steps counted at their
 * own length), the unconverged steps (failures: the fixed point did not converge, the step was
 * taken with its last iterate; a rendering with any is not a reference), the steps the stiff
 * integrator redid as two of half the length (refined), the resets to rest after a non-finite
 * value (resets), and the largest final residual. */
typedef struct {
    unsigned long steps, iterations, failures, refined, resets;
    double max_residual;
} reissner_reference_stats;
REISSNER_API void reissner_reference_get_stats(const reissner_reference *r,
                                               reissner_reference_stats *st);

#ifdef __cplusplus
}
#endif
#endif

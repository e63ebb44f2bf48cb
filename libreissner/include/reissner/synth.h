/* libreissner — run: the Volterra synthesiser of a planned model (MATH §5–§7).
 *
 *   reissner_model_create(scene)  — plan once: validate, beam, mode set, projections, couplings
 *   reissner_synth_create(model)  — run state; reissner_synth_process(in, out, n) per block
 *
 * Order 1 is a bank of exact modal resonators (D8):  η̈_j + 2σ_j η̇_j + ω_j² η_j = p_j F(t),
 * p_j = ∫ φ_j·W dX the projected unit load and F the input force in newtons (or torque in N·m).
 * Order n ≥ 2 is the same bank driven by g_n (D11): minus the order-n Taylor coefficient of the
 * projected weak residual (jets.h) with u_n := 0, from orders 1..n−1, sample by sample at the
 * internal rate synth.oversample·fs (default N), decimated by a linear-phase filter.
 * Output sample y[n] is the output at t_n = n/fs after the input samples F[0..n]. */
#ifndef REISSNER_SYNTH_H
#define REISSNER_SYNTH_H
#include <stddef.h>
#include "common.h"
#include "model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct reissner_synth reissner_synth;

/* Create the run state of a model (at rest).  The model must outlive the synth. */
REISSNER_API reissner_status reissner_synth_create(const reissner_model *m, reissner_synth **out,
                                                   char *err);
REISSNER_API void reissner_synth_free(reissner_synth *s);
/* Back to rest (all states zero). Real-time safe. */
REISSNER_API void reissner_synth_reset(reissner_synth *s);

/* Process n samples: in[i] is the input force (NULL = silence); out[o][i] receives output channel
 * o (reissner_model_n_outputs channels).  Never allocates, locks or prints.  A non-finite input
 * or state resets the synth to silence, increments the fault counter and returns REISSNER_ENUM;
 * n = 0 is a no-op. */
REISSNER_API reissner_status reissner_synth_process(reissner_synth *s, const double *in,
                                                    double *const *out, size_t n);

/* The same, with every order's part separately: out_orders[o * N + k − 1] receives order k of
 * output channel o (N = synth.order); their sum is what reissner_synth_process writes. */
REISSNER_API reissner_status reissner_synth_process_orders(reissner_synth *s, const double *in,
                                                           double *const *out_orders, size_t n);

/* Delay of the outputs in samples: the decimator's D/M for an oversampled run, 0 otherwise.
 * Output sample i represents time (i − latency)/fs. */
REISSNER_API int reissner_synth_latency(const reissner_synth *s);

/* Runtime status: number of recovered faults since creation. */
typedef struct {
    unsigned long faults;     /* non-finite values detected and recovered from */
    unsigned long samples;    /* samples processed */
    /* Convergence margin (MATH §5), Kirchhoff–Carrier estimate from the order-1 state at the
     * end of the last block:  ΔN = (EA/2ℓ) ⟨∫ (transverse slope)² dx⟩ (time mean per mode:
     * ½ (η² + η̇²/ω²)), δω_j = q_j² ΔN / (2 λ ρA ω_j), ratio = max_j δω_j/σ_j over the
     * transverse modes (infinite for an undamped mode under way).  Above 1 the series is outside
     * its domain (pitch glide no longer small over the decay time). */
    double kc_ratio;          /* at the end of the last block */
    double kc_ratio_max;      /* largest since creation or reset */
    unsigned long kc_warnings;/* blocks that ended with kc_ratio > 1 (the truncated series only:
                                 the renormalised series holds the glide in its resonators, so
                                 kc_ratio is not its domain; see renorm_rho) */
    /* Same-parity ratio (N ≥ 3): ρ31 = √(⟨E3⟩/⟨E1⟩), E_n = Σ_j ω_j² η_nj² + η̇_nj² the modal energy
     * norm of order n, ⟨·⟩ a 50 ms leaky average; 0 below order 3.  Threshold
     * REISSNER_RHO31_LIMIT, calibrated against the reference (reissner-bench --domain, default
     * scene, 8 modes, 20 ms): order 3 stops improving on order 1 near 5.3 N, where ρ31 ≈ 1.5;
     * ρ31 = 1 is reached at 4.25 N, 0.8 of that edge (MATH §5's prototype: 0.5–0.55). */
    double rho31;             /* at the end of the last block */
    double rho31_max;
    unsigned long rho31_warnings; /* blocks that ended with rho31 > REISSNER_RHO31_LIMIT (the
                                     renormalised series: > REISSNER_RHO31_RENORM_LIMIT) */
    /* The feeding set (orders ≥ 2, MATH §6): the share of the order-1 slope energy
     * Σ q_j² c_j² (η_j² + η̇_j²/ω_j²) that lies in the modes that do not feed the products, at the
     * end of the last block (0 at order 1 or when every mode feeds).  Above feed_budget (the
     * plan's, from synth.tolerance) the input is not what the feeding set was chosen for (a
     * shorter strike, another signal): the products miss more than the tolerance. */
    double feed_share;
    double feed_share_max;
    double feed_budget;
    unsigned long feed_warnings; /* blocks that ended with feed_share > feed_budget */
    /* Rigid spin (string.twist = free: the k = 0 torsion mode, ω = 0, no restoring force).  A
     * torque about e1 turns the whole string; the angle settles at p ∫F dt / (2σ0), and grows
     * without bound when σ0 = 0.  A free rotation, not a fault, and exact at order 1; but the
     * Volterra series expands in the rotation, so past about 1 rad orders ≥ 2 mean nothing. */
    double spin;              /* |a1| of the rigid spin at the end of the last block [rad] */
    double spin_max;          /* largest since creation or reset */
    unsigned long spin_warnings; /* blocks that ended with spin > 1 rad */
    /* synth.series = renormalised (MATH §10): the largest frequency shift of a gliding mode,
     * max_k |1200 log2(Ω_k/ω_k)| in cents, at the last coefficient update of the block (and the
     * largest since creation or reset); the updates whose Ω_k² fell outside the stable range
     * (ω_d between 1/10 of its linear value and 0.45 of the sample rate) and were clamped to
     * it, since creation.  All 0 for the truncated series. */
    double renorm_cents;
    double renorm_cents_max;
    unsigned long renorm_clamps;
    /* synth.series = renormalised: the engine's own indicator of its remaining error (MATH §10,
     * D25), ρ_rn = √(E3/E1): the energy norm E3 of the fast, non-resonant order-3 response the
     * renormalised order 1 (and 2) leave out — every mode's steady response to the harmonics of
     * the cubic coupling other than the resonant ones, whose coefficients the plan's harmonic
     * balance computes beside Γ — against E1 = Σ_a ω_a² A_a², the energy of the gliding motion.
     * Evaluated every 1024 samples with the amplitudes of the coefficient update (D21) and at
     * the first update after the input; while the input is active every 1024 samples on the
     * state's amplitude estimate (so that a continuous input has one; a strike is held from its
     * first sample, 0, until its end).  It scales as A² (F² for a strike); for a single mode it
     * is (√5/12) δω/ω.  At small strikes it is the error itself (see the limit below).  All 0 for
     * the truncated series, which has kc_ratio and rho31 instead. */
    double renorm_rho;            /* at the end of the last block */
    double renorm_rho_max;        /* largest since creation or reset */
    unsigned long renorm_rho_warnings; /* blocks that ended with renorm_rho > the limit */
} reissner_synth_status;

/* Above this ρ31 the order-3 series is at the edge of its domain (see the status above). */
#define REISSNER_RHO31_LIMIT 1.0
/* Far beyond it (10× the edge): the order-3 terms dominate the output and grow without bound
 * (secular terms); reissner-render treats a run that reaches it as diverged (an error, exit
 * status 3, unless --keep-diverged). */
#define REISSNER_RHO31_DIVERGED 10.0
/* The renormalised order 3 (MATH §10, D27): its ρ31 measures the fast, non-resonant correction
 * itself (no secular term).  Above this limit the correction is no longer small and order 3 is
 * worse than the renormalised order 1: calibrated on reissner-bench --domain (steel-e2, 8 modes,
 * x2 at 0.3): at 10 N ρ31 = 0.065–0.068 and order 3 equals order 1 (−8.6 against −8.7 dB
 * lossless over 0.3 s, +2.0 both lossy over 2 s); at 30 N ρ31 = 2.3–14 and it is worse (+19.3
 * against −1.3 dB, +5.2 against +2.9 dB).  Above REISSNER_RHO31_DIVERGED a renormalised order-3
 * run is treated as diverged too (30 N lossless: 14). */
#define REISSNER_RHO31_RENORM_LIMIT 0.3
/* Above this ρ_rn the renormalised series' error against the exact reference exceeds about
 * −20 dB: calibrated on the playing-dynamics tables of reissner-bench --domain (8 modes, twist
 * fixed, x2 at 0.3; docs/ACCURACY.md): the −20 dB edge lies at ρ_rn = 0.012 on steel-e2 with its
 * loss over 2 s (0.026 lossless over 0.3 s) and near 0.01 on nylon-g3 (lossless 0.3 s,
 * extrapolated from 3 N).  Below about 1e-3 the relative L2 error on x2 is ρ_rn itself, within
 * −2 dB (steel-e2) to +5 dB (nylon-g3: the strike sets its first axial mode ringing, and that
 * ring's difference tones with the transverse modes, which ρ_rn does not hold, add to it);
 * above, the remaining frequency error's phase takes over and the error grows faster than ρ_rn.
 * REISSNER_RENORM_RHO_MEANING is what the tools print about it. */
#define REISSNER_RENORM_RHO_LIMIT 0.01
#define REISSNER_RENORM_RHO_MEANING                                                            \
    "where its error against the exact reference reaches about -20 dB: steel-e2 over 2 s, "    \
    "nylon-g3 over 0.3 s, reissner-bench --domain"
REISSNER_API void reissner_synth_get_status(const reissner_synth *s, reissner_synth_status *st);

/* Modal state of order `order` (1..synth.order): η_nj, η̇_nj of the dynamic modes in model order
 * (quasi-static modes report 0).  Arrays of reissner_modal.n entries; either may be NULL. */
REISSNER_API reissner_status reissner_synth_get_state(const reissner_synth *s, int order,
                                                      double *eta, double *etadot);

/* Light changes without a new plan, applied from the next sample on with the ringing state kept:
 * the differences between `scene` and the planned scene may only be in the excitation position
 * (of a point load: excite.width = 0), the built-in excitation's amplitude, duration, time, kind
 * and file, the listening positions (the same quantities), the loss (σ_j = σ0 + σ1 ω_j² anew: the
 * resonators are redesigned, D8), durations, the reference solver's order and substeps (not
 * reference.cap, which the plan uses), string.yield and the preset name: the keys the scene's
 * key table calls light (reissner_scene_key_weight, reissner_scene_heavy_difference).
 * The projections p_j (D6 load projection), output coefficients and the Kirchhoff–Carrier
 * coefficient are recomputed, and in the Volterra runtime the load nodes and output points move.
 * Anything else returns REISSNER_EUNSUP naming the first key that differs (plan a new model).
 * No allocation, no lock; O(modes) work with transcendental functions (about 1 µs per mode):
 * real-time safe for live control.  The model is not changed (other synths of it keep their
 * settings); reissner_synth_scene reports the synth's. */
REISSNER_API reissner_status reissner_synth_retune(reissner_synth *s, const reissner_scene *scene,
                                                   char *err);
/* The scene of the synth's current light settings (the model's scene until a retune). */
REISSNER_API const reissner_scene *reissner_synth_scene(const reissner_synth *s);
/* The model the synth runs. */
REISSNER_API const reissner_model *reissner_synth_model(const reissner_synth *s);

/* Where the time goes (for benchmarks): cumulative wall-clock ns per section of the Volterra
 * runtime's internal steps since profiling was switched on.  resonators: the exact modal steps
 * of every order (D8) and the quasi-static modes; fields: modal amplitudes and the fields of the
 * lower orders on the quadrature or uniform grid; sources: the compiled pointwise polynomials,
 * projection and modal gather (D11), load term; outputs: jet-expanded outputs (D3); decimation:
 * the linear-phase decimator.  Only runs through the Volterra runtime (order ≥ 2 or
 * oversampled) are profiled; the order-1 bank reports steps = 0. */
typedef struct {
    double resonators_ns, fields_ns, sources_ns, outputs_ns, decimation_ns;
    unsigned long steps; /* internal steps timed */
    /* the plan's estimated floating-point operations per internal step, same sections */
    double resonators_ops, fields_ops, sources_ops, outputs_ops, decimation_ops;
} reissner_synth_profile;
/* Switch profiling on (1) or off (0); either clears the counters.  The timer costs two clock
 * reads per section (about 0.1 µs per internal step). */
REISSNER_API reissner_status reissner_synth_set_profiling(reissner_synth *s, int on);
REISSNER_API reissner_status reissner_synth_get_profile(const reissner_synth *s,
                                                        reissner_synth_profile *p);

/* Set the order-1 modal state (η_j, η̇_j over the model's modes, as reissner_synth_get_state
 * reports it; entries of quasi-static modes are ignored) and zero orders ≥ 2, whose sources
 * restart from it.  For carrying a ringing state into a re-planned model.  Real-time safe.
 * EINVAL for order ≠ 1, NULL arrays or non-finite entries (the state is then left unchanged). */
REISSNER_API reissner_status reissner_synth_set_state(reissner_synth *s, int order,
                                                      const double *eta, const double *etadot);

#ifdef __cplusplus
}
#endif
#endif

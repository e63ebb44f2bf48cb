/* libreissner — the order-2 Volterra kernel in the frequency domain (MATH §5).
 *
 * For a model planned at synth.order ≥ 2 and one of its output channels o, the symmetric
 * order-2 kernel
 *
 *   H2(s1, s2) = (s1 + s2)^d · [ Σ_j c_oj H1_j(s1 + s2) G_j(s1, s2) + B_o(U(s1), U(s2)) ],
 *   H1_j(s) = 1/(s² + 2σ_j s + ω_j²),   U_j(s) = p_j H1_j(s)  (the order-1 modal response),
 *   G_j(s1, s2) = −∫0^L (φ_j·P2 + φ_j′·Q2) dX − (the load term at the excitation),
 *
 * with (P2, Q2) the complex bilinear form of the ε² coefficients of the weak vectors (jets.h,
 * reissner_jet_weak_vectors; the dead load's rotation R(a)ᵀ f through reissner_jet_load_wrench),
 * evaluated on the order-1 fields u = Σ_j U_j φ_j, u′, u̇ = s u, ü = s² u, polarised
 * B(x, y) = [Q(x + y) − Q(x − y)]/4 on the real and imaginary parts; c_oj the linear output
 * coefficient (reissner_model_output_coef); B_o the bilinear form of the output's own quadratic
 * term (zero for u components; ½ a × b for the world displacement x; for support.* the ε²
 * coefficient of R(0) Λ(0) − Λ0, Λ = Λ0 + Σ dexp_{-u} ε1, as the runtime expands it); d the
 * output's time derivative (0, 1, 2).  s = 2πi f.
 *
 * Meaning: an input F(t) = Re(A1 e^{iω1 t}) + Re(A2 e^{iω2 t}) (ω1 ≠ ±ω2) produces at order 2
 * the component Re(A1 A2 H2(iω1, iω2) e^{i(ω1+ω2)t}) at f1 + f2, and with f2 → −f2 (and A2 →
 * conj A2) the one at f1 − f2; a single tone Re(A e^{iωt}) gives Re(½ A² H2(iω, iω) e^{2iωt}).
 *
 * Every mode of the model's set takes part with its exact continuous-time H1 (the runtime treats
 * the modes above the cutoff quasi-statically: the difference is O((Ω/ω_j)²)).  The integral uses
 * its own Gauss–Legendre rule (πD/4 + 9 D^{1/3} nodes, D = 2 K1 + K2 the largest wavenumber of
 * the integrand: K1 of the driven modes, K2 of the observed ones) and the mode shapes of
 * reissner_mode_eval; the load its own nodes (one for a point load, a raised-cosine window's
 * Gauss–Legendre nodes otherwise).  Cost per (f1, f2): O(nodes · modes) plus 8 jet evaluations per
 * node; the fields of the last two frequencies are cached (keep f1 fixed in an inner loop over f2). */
#ifndef REISSNER_KERNEL_H
#define REISSNER_KERNEL_H
#include "common.h"
#include "synth.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct reissner_kernel reissner_kernel;

/* Plan the kernel of output channel `output` (0 .. reissner_model_n_outputs − 1) of m, which
 * must outlive it.  EUNSUP if the model was planned at synth.order < 2 (its mode set lacks the
 * families first reached at order 2: plan it with synth.order = 2); EINVAL for a bad output. */
REISSNER_API reissner_status reissner_kernel_create(const reissner_model *m, int output,
                                                    reissner_kernel **out, char *err);
REISSNER_API void reissner_kernel_free(reissner_kernel *k);

/* H2(2πi f1, 2πi f2) of the planned output, in output units per N² (or (N·m)² for a torque
 * input); f1, f2 in Hz, finite, either sign.  Writes re and im. */
REISSNER_API reissner_status reissner_kernel_h2(reissner_kernel *k, double f1, double f2,
                                                double *re, double *im, char *err);

/* 1 if H2 of the planned output is zero by parity (reissner_family_parity): order 2 reaches the
 * classes p_a XOR p_b of the input families a, b only, and the output reads one family (a
 * transverse output of a transverse strike: b2, x2, support.f2, ...).  reissner_kernel_h2 then
 * returns exactly 0 without computing (the computed value is rounding, ~1e-13 relative). */
REISSNER_API int reissner_kernel_vanishes(const reissner_kernel *k);

/* One-shot convenience: create, evaluate, free. */
REISSNER_API reissner_status reissner_kernel_h2_once(const reissner_model *m, int output, double f1,
                                                     double f2, double *re, double *im, char *err);

#ifdef __cplusplus
}
#endif
#endif

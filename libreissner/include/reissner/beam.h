/* libreissner — beam material, section and prestress (MATH §2).
 *
 * The user gives SI parameters (reissner_beam_params); reissner_beam_init validates every one of
 * them and derives the quantities of the model:
 *   λ = 1 + N0/(EA)                   pre-stretch,  L = ℓ/λ natural length (X ∈ [0, L])
 *   J = ρ diag(Ip, Ia, Ia, A, A, A)   inertia per natural length
 *   Σ = diag(G Ip, E Ia, E Ia, E A, κs G A, κs G A)   stiffness (κs: shear coefficient)
 *   κ = λ κs G A − N0                 the shear/bending coupling of (D6)
 * Losses (modal, §2): σ_j = σ0 + σ1 ω_j²; from T60 at two frequencies, σ = 3 ln 10 / T60. */
#ifndef REISSNER_BEAM_H
#define REISSNER_BEAM_H
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* SI parameters as a user gives them.  Section: either radius > 0 (solid circle: A = πR²,
 * Ia = πR⁴/4, Ip = 2 Ia), or radius = 0 and area, inertia, polar all > 0.  Shear modulus: shear > 0,
 * or shear = 0 and poisson ∈ (−1, 0.5] (G = E / (2 (1 + ν))).  yield = 0: no yield check. */
typedef struct {
    double length;      /* vibrating length ℓ = λ L [m] */
    double radius;      /* [m], 0 to give area/inertia/polar instead */
    double area;        /* A [m²] */
    double inertia;     /* Ia = I2 = I3 [m⁴] */
    double polar;       /* Ip [m⁴] */
    double density;     /* ρ [kg/m³] */
    double young;       /* E [Pa] */
    double shear;       /* G [Pa], 0 to derive from poisson */
    double poisson;     /* ν, used when shear = 0 */
    double shear_coef;  /* κs, scales GA (1 = none; 0.9 for a circle per Cowper) */
    double tension;     /* N0 [N] */
    double yield;       /* yield stress [Pa]; 0 = unchecked */
    double sigma0;      /* [1/s] */
    double sigma1;      /* [s] */
    reissner_twist twist;
} reissner_beam_params;

/* Derived model quantities (all SI, per natural length where it applies). */
typedef struct {
    reissner_beam_params p; /* the validated input */
    double rho, E, G, A, Ia, Ip, N0;
    double lambda;  /* pre-stretch */
    double L;       /* natural length */
    double ell;     /* vibrating length */
    double kappa;   /* λ κs G A − N0 */
    double J[6];    /* diagonal of J */
    double Sigma[6];/* diagonal of Σ */
    double sigma0, sigma1;
    reissner_twist twist;
} reissner_beam;

/* Accepted ranges (inclusive), also used by the scene parser and documented in the README. */
#define REISSNER_LENGTH_MIN 1e-3
#define REISSNER_LENGTH_MAX 100.0
#define REISSNER_RADIUS_MIN 1e-6
#define REISSNER_RADIUS_MAX 1.0
#define REISSNER_DENSITY_MIN 1.0
#define REISSNER_DENSITY_MAX 1e5
#define REISSNER_MODULUS_MIN 1e3
#define REISSNER_MODULUS_MAX 1e13
#define REISSNER_MAX_PRESTRAIN 0.2 /* N0/(EA) above this is outside small-strain elasticity */

/* Fill p with the default steel string (the steel-e2 preset's string and loss). */
REISSNER_API void reissner_beam_params_default(reissner_beam_params *p);

/* Validate p and derive b.  On error returns REISSNER_EINVAL and names the parameter, its value
 * and the accepted range in err (NaN, non-positive sizes, tension beyond yield or giving a
 * non-physical pre-stretch, negative losses, ...).  Nothing is clamped. */
REISSNER_API reissner_status reissner_beam_init(reissner_beam *b, const reissner_beam_params *p,
                                                char *err);

/* Loss coefficients from T60 [s] at two frequencies [Hz]: σ(f) = σ0 + σ1 (2πf)², σ = 3 ln10/T60.
 * Fails (EINVAL, message) if the pair needs σ0 < 0 or σ1 < 0, or on non-positive inputs. */
REISSNER_API reissner_status reissner_loss_from_t60(double t60_low, double f_low, double t60_high,
                                                    double f_high, double *sigma0, double *sigma1,
                                                    char *err);

#ifdef __cplusplus
}
#endif
#endif

/* libreissner — internal: the exact pointwise operators restricted to planar motion (operators.c). */
#ifndef REISSNER_OPERATORS_PLANAR_H
#define REISSNER_OPERATORS_PLANAR_H
#include "reissner/beam.h"

/* The weak vectors (P, Q) of reissner_exact_weak_vectors without a load, for a state in the e1–e2
 * plane (u = (0, 0, θ, b1, b2, 0), its rates likewise, which the model keeps in the plane): u, du,
 * ut, utt, P and Q hold the components (θ, b1, b2) = (a3, b1, b2); the other three components of
 * P and Q vanish.  The same closed forms, equal to rounding (MATH D5, D13). */
void rs_exact_weak_vectors_planar(const reissner_beam *b, const double u[3], const double du[3],
                                  const double ut[3], const double utt[3], double P[3],
                                  double Q[3]);
#endif

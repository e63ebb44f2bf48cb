/* libreissner — internal helpers shared by the implementation files (not installed). */
#ifndef REISSNER_INTERNAL_H
#define REISSNER_INTERNAL_H
#include <stdarg.h>
#include "reissner/common.h"

#define RS_PI 3.14159265358979323846264338327950288
#define RS_LN10 2.30258509299404568401799145468436421

/* Write a formatted message into err (REISSNER_ERRLEN bytes) if err != NULL; returns st. */
reissner_status rs_error(char *err, reissner_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Check lo <= v <= hi and finite; on failure write "<what> = <v> is out of range [lo, hi]". */
reissner_status rs_check_range(char *err, const char *what, double v, double lo, double hi);

/* Gauss–Legendre rule of n ≥ 1 points on [a, b]: nodes x (ascending) and weights w, by Newton's
 * iteration on the three-term recurrence of P_n in long double, w_i = 2/((1 − t_i²) P_n′(t_i)²)
 * scaled by (b − a)/2.  Accurate to a few ulps at any n (GSL's glfixed tables, outside their
 * stored sizes, carry weight errors near 1e-10: Σ w − (b − a) = 1.3e-10 at n = 258).
 * Returns 0, or −1 when x or w is NULL or n < 1. */
int rs_gauss_legendre(int n, double a, double b, double *x, double *w);
/* ASCII lower case; case-insensitive equality; a truncating copy into dst[n] (n ≥ 1). */
int rs_lower(int c);
int rs_eq_nocase(const char *a, const char *b);
void rs_copy_str(char *dst, size_t n, const char *src);
/* ASCII lower case; case-insensitive equality; a truncating copy into dst[n] (n ≥ 1). */
int rs_lower(int c);
int rs_eq_nocase(const char *a, const char *b);
void rs_copy_str(char *dst, size_t n, const char *src);

/* Real-time hygiene, shared by the order-1 bank and the Volterra runtime: pairs (x[i], v[i]) with
 * |x| + |v| < floor are flushed to exact zero (and acc[i], if acc is given), so that decayed
 * states never turn subnormal; returns Σ |x| + |v| before the flush (non-finite exactly when some
 * entry is). */
double rs_flush_tiny(double *x, double *v, double *acc, size_t n, double floor);
/* 1 if every value of the nch channels y[c] (n values each; NULL channels skipped) is finite:
 * y − y is 0 for finite y and NaN for ±Inf and NaN. */
int rs_all_finite(const double *const *y, int nch, size_t n);

/* The polynomial-hold moments of one resonator step (D12, resonator.c):
 * Γ_r = ∫0^h e^{A(h−τ)} e2 (τ/h)^r dτ (r = 0..3, gam[r] = (x, ẋ) rows) and Φ = e^{Ah} (row-major),
 * A = [[0, 1], [−ω², −2σ]]; ω, σ ≥ 0, h > 0 finite.  No allocation. */
reissner_status rs_resonator_moments(double omega, double sigma, double h, double phi[4],
                                     double gam[4][2], char *err);
#endif

/* libreissner — linear-phase FIR decimator (MATH §6, "Aliasing").
 *
 * The Volterra recursion runs oversampled by M (the order-n sources reach n times the highest
 * order-1 frequency); its outputs, and the reference's for any comparison, come back to the output
 * rate through this filter.  Kaiser-windowed sinc (D10):
 *   h[k] = (2 fc/fs_in) sinc(2 fc (k − D)/fs_in) · I0(β √(1 − ((k − D)/D)²)) / I0(β),
 *   k = 0 .. 2D, normalised to unit DC gain,
 * with fc the middle of the transition band [pass, fs_out − pass] (content there aliases above the
 * passband only), β and the length from Kaiser's formulas for the stopband attenuation A:
 *   β = 0.1102 (A − 8.7),  2D ≈ (A − 7.95) / (2.285 Δω),  Δω = 2π (fs_out − 2 pass)/fs_in.
 * D is rounded up to a multiple of M, so the delay is exactly D/M output samples.  M = 1 is a
 * pass-through with zero delay. */
#ifndef REISSNER_DECIMATOR_H
#define REISSNER_DECIMATOR_H
#include <stddef.h>
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct reissner_decimator reissner_decimator;

/* Plan a decimator by M (1..64) for `channels` (1..REISSNER_MAX_OUTPUTS-ish, ≥ 1) channels, output
 * rate fs_out > 0, passband edge 0 < pass < fs_out/2, stopband attenuation atten_db in [20, 200]. */
REISSNER_API reissner_status reissner_decimator_create(int M, int channels, double fs_out,
                                                       double pass, double atten_db,
                                                       reissner_decimator **out, char *err);
REISSNER_API void reissner_decimator_free(reissner_decimator *d);
REISSNER_API void reissner_decimator_reset(reissner_decimator *d);

/* Delay in output samples (an integer: D/M) and the filter length 2D + 1 (internal samples). */
REISSNER_API int reissner_decimator_delay(const reissner_decimator *d);
REISSNER_API int reissner_decimator_length(const reissner_decimator *d);
/* The taps (length entries). */
REISSNER_API const double *reissner_decimator_taps(const reissner_decimator *d);

/* Declare the internal index (mod M) of the next frame pushed (default 0, and after a reset the
 * value given here): outputs are written for the frames whose index is a multiple of M. */
REISSNER_API void reissner_decimator_align(reissner_decimator *d, int next_index);

/* Push one internal-rate frame x[channels] (internal index n, counted from 0 since creation or
 * reset); when n is a multiple of M, writes the output frame y[channels] for output index n/M
 * (which represents internal index n − D, i.e. output time n/M − delay) and returns 1, else 0.
 * Real-time safe (no allocation). */
REISSNER_API int reissner_decimator_push(reissner_decimator *d, const double *x, double *y);

#ifdef __cplusplus
}
#endif
#endif

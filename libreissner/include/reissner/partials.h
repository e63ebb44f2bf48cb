/* libreissner-analysis — partial estimation: damped sinusoids in a signal, partial tracks, the
 * stiff-string fit, matching against model frequencies and combination ("phantom") components.
 *
 * A library of its own (libreissner/analysis/): link -lreissner-analysis before -lreissner
 * (pkg-config reissner-analysis); the umbrella reissner/reissner.h does not include this header.
 *
 * Signal model (time t = n/fs, n = 0 the FIRST SAMPLE OF THE ARRAY passed in):
 *     x[n] = Σ_k a_k e^{−σ_k t} cos(2π f_k t + φ_k),
 * a_k > 0 the amplitude AT t = 0 (in the signal's units, peak, not RMS), φ_k the phase at t = 0,
 * σ_k the decay rate of the amplitude [1/s] and T60_k = 3 ln 10/σ_k the time the level takes to
 * fall by 60 dB (INFINITY when σ_k ≤ 0).
 *
 * Method (reissner_partials_estimate), plan then run:
 *  1. peaks: a Blackman–Harris-4 (−92 dB side lobes, main lobe ±4 bins) windowed FFT (FFTW,
 *     planned once) of the frame x[start .. start+N); local maxima of the magnitude above
 *     max − threshold_db within [fmin, fmax]; sub-bin frequency by the parabola through the log
 *     magnitudes of the three bins around the peak (exact for a Gaussian main lobe; the BH4 main
 *     lobe is close to it: bias < 0.02 bin);
 *  2. start values: the complex correlation c(τ) = Σ_m w[m] x[τ+m] e^{−iω(τ+m)/fs} at the frame
 *     and at a frame N/2 later gives σ = 2 fs ln(|c(0)|/|c(N/2)|)/N, and, with
 *     S = Σ_m w[m] e^{−σ(τ+m)/fs}, a = 2|c|/S and φ = arg c (both at t = 0);
 *  3. refinement: a weighted nonlinear least-squares fit of the sum of damped sinusoids to
 *     x[start .. start+M) (M = fit_length), residual r[n] = w_M[n] (x[n] − model[n]) with a
 *     Blackman–Harris weight w_M over the fit segment (so that partials left out of the model leak
 *     into the fit by −92 dB side lobes, not the −13 dB of a rectangular one), parameters
 *     (f, σ, A, B) per partial, model e^{−σt}(A cos ωt + B sin ωt).  Partials are grouped in
 *     clusters (neighbours closer than cluster_bins FFT bins); each cluster is fitted jointly by
 *     Levenberg–Marquardt (GSL multifit_nlinear, analytic Jacobian, Moré scaling) against the
 *     signal minus the current estimate of every other cluster, and the sweep over clusters is
 *     repeated (block coordinate descent) — a joint fit of all partials at once costs M·(4K)² per
 *     iteration, clusters keep it linear in K.  A partial whose fit leaves the ±2-bin
 *     neighbourhood of its peak, or whose amplitude or σ becomes non-finite, keeps its start
 *     values (flag `refined` = 0).  Why a time-domain fit: the interpolated peak of a decaying
 *     partial is biased by the window–decay product (cents for T60 < 1 s at N = 8192, 48 kHz),
 *     and neighbours' main lobes overlap; on a noise-free sum the fit converges to the exact
 *     parameters (measured: tests/test_partials.c, README).
 *
 * Not real-time safe (allocates in create, FFTW plans are made there; estimate allocates the
 * fit workspace).  An analyzer is not thread-safe; use one per thread.  Creating and freeing
 * analyzers calls FFTW's planner under the library-wide reissner_fftw_lock (common.h), so
 * analyzers, models and synths may be created and freed from several threads at once.  The
 * refinement switches GSL's error handler off and restores it (as modal.c does); that handler
 * is one process-wide variable, and no lock guards it. */
#ifndef REISSNER_PARTIALS_H
#define REISSNER_PARTIALS_H
#include <stddef.h>
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One estimated partial (see the model above). */
typedef struct {
    double freq;     /* f [Hz] */
    double amp;      /* a, amplitude at t = 0 (peak, signal units) */
    double phase;    /* φ [rad] at t = 0, in (−π, π] */
    double sigma;    /* σ [1/s] */
    double t60;      /* 3 ln 10/σ [s], INFINITY for σ ≤ 0 */
    double level_db; /* 20 log10(a) [dB re 1 signal unit] */
    int refined;     /* 1 if the least-squares fit converged for it, 0: start values only */
} reissner_partial;

/* Analyzer configuration; reissner_partials_config_default fills every field. */
typedef struct {
    double fs;            /* sample rate [Hz], > 0 */
    size_t window;        /* FFT frame length N, 64 .. 2^22 (default 8192) */
    size_t fit_length;    /* samples M in the least-squares fit, ≥ N (default 2N; 0 = 2N) */
    int max_partials;     /* the strongest peaks kept, 1 .. 4096 (default 64) */
    double threshold_db;  /* peaks within this of the strongest, (0, 200] (default 80) */
    double fmin, fmax;    /* band [Hz], 0 ≤ fmin < fmax ≤ fs/2 (default 20, fs/2; fmax 0 = fs/2) */
    int refine;           /* 1: least-squares refinement (default), 0: interpolation only */
    int sweeps;           /* cluster sweeps of the refinement, 1 .. 50 (default 4) */
    double cluster_bins;  /* partials closer than this (in bins fs/N) are fitted jointly (12) */
} reissner_partials_config;

REISSNER_API void reissner_partials_config_default(reissner_partials_config *c, double fs);

typedef struct reissner_analyzer reissner_analyzer;

/* Plan an analyzer (validates c; FFTW plans).  EINVAL names the field, its value and range. */
REISSNER_API reissner_status reissner_analyzer_create(const reissner_partials_config *c,
                                                      reissner_analyzer **out, char *err);
REISSNER_API void reissner_analyzer_free(reissner_analyzer *a);
REISSNER_API const reissner_partials_config *reissner_analyzer_config(const reissner_analyzer *a);

/* The windowed magnitude spectrum of the frame x[start .. start+N) (N = config window; samples
 * past n are taken as 0): mag[k] = |Σ_m w[m] x[start+m] e^{−2πikm/N}| · 2/Σw, k = 0 .. N/2, so
 * that a steady sinusoid of amplitude a centred on a bin reads a.  mag has N/2 + 1 entries. */
REISSNER_API reissner_status reissner_partials_spectrum(reissner_analyzer *a, const double *x,
                                                        size_t n, size_t start, double *mag,
                                                        char *err);

/* Estimate the partials of x[0 .. n) from the frame at `start` (see the method above; the fit
 * uses x[start .. start + M), cut at n).  Writes at most `max` partials, sorted by frequency, into
 * p and their number into *count.  n must be ≥ start + N.  A signal with no peak above the
 * threshold (e.g. all zeros) gives *count = 0 and REISSNER_OK. */
REISSNER_API reissner_status reissner_partials_estimate(reissner_analyzer *a, const double *x,
                                                        size_t n, size_t start, reissner_partial *p,
                                                        int max, int *count, char *err);

/* --- partial tracking over time --- */

/* One track: the peaks of successive frames linked by frequency.  Arrays of n_frames entries,
 * owned by the analyzer, valid until its next reissner_partials_track call or its free. */
typedef struct {
    double freq;        /* median of f over the track [Hz] */
    double amp;         /* amplitude at t = 0 from the fitted decay line [signal units] */
    double sigma;       /* −slope of the least-squares line through ln(amplitude) against t */
    double t60;         /* 3 ln 10/σ [s] (INFINITY for σ ≤ 0) */
    int n_frames;
    const double *t;    /* frame centre times [s] (t = 0 at x[0]) */
    const double *f;    /* interpolated peak frequency per frame [Hz] */
    const double *a_db; /* peak amplitude per frame [dB re 1 signal unit] */
} reissner_track;

/* Track partials: frames of N samples every `hop` (1 ≤ hop ≤ N) from x[0]; in each frame the
 * peaks (method step 1, amplitude from the interpolated peak), each linked to the nearest
 * track of the previous frame within `max_jump_hz` (> 0) — else a new track; at most max_tracks
 * tracks kept (the longest, then loudest), sorted by frequency; tracks shorter than 3 frames are
 * dropped.  *tracks points into the analyzer's storage. */
REISSNER_API reissner_status reissner_partials_track(reissner_analyzer *a, const double *x,
                                                     size_t n, size_t hop, double max_jump_hz,
                                                     int max_tracks, const reissner_track **tracks,
                                                     int *count, char *err);

/* --- stiff string, matching, phantoms --- */

/* Least-squares fit of the stiff-string law f_k = k f0 √(1 + B k²) to the partials with
 * k ≤ kmax (kmax ≥ 2; the law drifts above k ≈ 20 for a real string, MATH §4): in the variables
 * y = (f_k/k)², x = k² the law is the line y = f0² + f0² B x, fitted by ordinary least squares
 * (exact for exact data).  k[i] gives the partial numbers; k = NULL assigns them: f0 starts at
 * the lowest frequency, B at 0, and k_i = the nearest integer solution of the law, refitted
 * three times.  Needs at least 2 distinct k ≤ kmax.  Outputs: f0 [Hz], B, and the RMS
 * deviation of the used partials from the fitted law in cents (any may be NULL except f0, B);
 * n_used receives the number of partials used. */
REISSNER_API reissner_status reissner_partials_fit_stiff(const double *freq, const int *k, int n,
                                                         int kmax, double *f0, double *B,
                                                         double *rms_cents, int *n_used, char *err);

/* For each model frequency model_f[i] (Hz, > 0), the measured partial nearest in cents:
 * match[i] its index (or −1 if none lies within max_cents), cents[i] = 1200 log2(f_meas/f_model)
 * (NAN when unmatched).  Returns the number matched (≥ 0), or a negative status. */
REISSNER_API int reissner_partials_match(const reissner_partial *p, int n, const double *model_f,
                                         int nf, double max_cents, int *match, double *cents,
                                         char *err);

/* A combination component: measured partial `index` at f ≈ f_i + f_j (sign +1) or |f_i − f_j|
 * (sign −1) of the primary frequencies i ≤ j. */
typedef struct {
    int index;          /* the measured partial */
    int i, j, sign;     /* primaries and the combination */
    double freq;        /* measured frequency [Hz] */
    double predicted;   /* f_i ± f_j [Hz] */
    double cents;       /* 1200 log2(freq/predicted) */
    double level_db;    /* the measured partial's level [dB re 1 signal unit] */
} reissner_phantom;

/* Phantom partials: every measured partial whose frequency lies within tol_cents (> 0) of a sum
 * f_i + f_j (i ≤ j, 2f_i included) or a difference |f_i − f_j| (i < j) of the primaries; the
 * nearest combination is reported.  With a primary list, a measured partial within tol_cents of
 * a primary itself is that primary (a mode), not a phantom.  primary = NULL: the measured
 * partials themselves are the primaries (a partial is then never explained by a combination
 * involving itself).  Writes at
 * most max entries; *count the number written. */
REISSNER_API reissner_status reissner_partials_phantoms(const reissner_partial *p, int n,
                                                        const double *primary, int n_primary,
                                                        double tol_cents, reissner_phantom *out,
                                                        int max, int *count, char *err);

/* T60 = 3 ln 10/σ (INFINITY for σ ≤ 0). */
REISSNER_API double reissner_t60_from_sigma(double sigma);

#ifdef __cplusplus
}
#endif
#endif

/* libreissner — partial estimation (see reissner/partials.h for the model and the method). */
#include "reissner/partials.h"
#include <complex.h>
#include <fftw3.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define LN10 2.30258509299404568402

struct reissner_analyzer {
    reissner_partials_config c;
    size_t N, M;
    double *win, *wfit, wsum; /* BH4 over the frame and over the fit segment */
    double *fin;              /* FFT input (N) */
    fftw_complex *fout;       /* N/2 + 1 */
    fftw_plan plan;
    /* track storage */
    double *tr_t, *tr_f, *tr_a;
    reissner_track *tracks;
    size_t tr_cap;
};

static void seterr(char *err, const char *fmt, ...)
{
    if (!err) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, REISSNER_ERRLEN, fmt, ap);
    va_end(ap);
}

double reissner_t60_from_sigma(double sigma) { return sigma > 0 ? 3 * LN10 / sigma : INFINITY; }

void reissner_partials_config_default(reissner_partials_config *c, double fs)
{
    memset(c, 0, sizeof *c);
    c->fs = fs;
    c->window = 8192;
    c->fit_length = 0;
    c->max_partials = 64;
    c->threshold_db = 80;
    c->fmin = 20;
    c->fmax = 0;
    c->refine = 1;
    c->sweeps = 4;
    c->cluster_bins = 12;
}

/* Blackman–Harris 4-term, periodic over L. */
static void bh4(double *w, size_t L)
{
    for (size_t m = 0; m < L; m++) {
        double x = 2 * PI * (double)m / (double)L;
        w[m] = 0.35875 - 0.48829 * cos(x) + 0.14128 * cos(2 * x) - 0.01168 * cos(3 * x);
    }
}

reissner_status reissner_analyzer_create(const reissner_partials_config *c,
                                         reissner_analyzer **out, char *err)
{
    if (!out) return seterr(err, "reissner_analyzer_create: out is NULL"), REISSNER_EINVAL;
    *out = NULL;
    if (!c) return seterr(err, "reissner_analyzer_create: config is NULL"), REISSNER_EINVAL;
    if (!(c->fs > 0) || !isfinite(c->fs))
        return seterr(err, "partials: fs = %g out of range (accepted: finite > 0 Hz)", c->fs),
               REISSNER_EINVAL;
    if (c->window < 64 || c->window > ((size_t)1 << 22))
        return seterr(err, "partials: window = %zu out of range (accepted: 64 .. 4194304 samples)",
                      c->window),
               REISSNER_EINVAL;
    size_t M = c->fit_length ? c->fit_length : 2 * c->window;
    if (M < c->window || M > ((size_t)1 << 24))
        return seterr(err,
                      "partials: fit_length = %zu out of range (accepted: 0 = 2*window, or "
                      "window (%zu) .. 16777216)",
                      c->fit_length, c->window),
               REISSNER_EINVAL;
    if (c->max_partials < 1 || c->max_partials > 4096)
        return seterr(err, "partials: max_partials = %d out of range (accepted: 1 .. 4096)",
                      c->max_partials),
               REISSNER_EINVAL;
    if (!(c->threshold_db > 0 && c->threshold_db <= 200))
        return seterr(err, "partials: threshold_db = %g out of range (accepted: (0, 200] dB)",
                      c->threshold_db),
               REISSNER_EINVAL;
    double fmax = c->fmax == 0 ? c->fs / 2 : c->fmax;
    if (!(c->fmin >= 0 && c->fmin < fmax && fmax <= c->fs / 2))
        return seterr(err,
                      "partials: band fmin = %g, fmax = %g Hz out of range (accepted: 0 <= fmin < "
                      "fmax <= fs/2 = %g, fmax 0 = fs/2)",
                      c->fmin, c->fmax, c->fs / 2),
               REISSNER_EINVAL;
    if (c->refine != 0 && c->refine != 1)
        return seterr(err, "partials: refine = %d out of range (accepted: 0, 1)", c->refine),
               REISSNER_EINVAL;
    if (c->sweeps < 1 || c->sweeps > 50)
        return seterr(err, "partials: sweeps = %d out of range (accepted: 1 .. 50)", c->sweeps),
               REISSNER_EINVAL;
    if (!(c->cluster_bins >= 0 && c->cluster_bins <= 1e6))
        return seterr(err, "partials: cluster_bins = %g out of range (accepted: 0 .. 1e6)",
                      c->cluster_bins),
               REISSNER_EINVAL;
    reissner_analyzer *a = calloc(1, sizeof *a);
    if (!a) return seterr(err, "partials: out of memory"), REISSNER_ENOMEM;
    a->c = *c;
    a->c.fmax = fmax;
    a->c.fit_length = M;
    a->N = c->window;
    a->M = M;
    a->win = malloc(a->N * sizeof(double));
    a->wfit = malloc(M * sizeof(double));
    a->fin = fftw_malloc(a->N * sizeof(double));
    a->fout = fftw_malloc((a->N / 2 + 1) * sizeof(fftw_complex));
    if (!a->win || !a->wfit || !a->fin || !a->fout) {
        reissner_analyzer_free(a);
        return seterr(err, "partials: out of memory"), REISSNER_ENOMEM;
    }
    bh4(a->win, a->N);
    bh4(a->wfit, M);
    a->wsum = 0;
    for (size_t m = 0; m < a->N; m++) a->wsum += a->win[m];
    reissner_fftw_lock(); /* FFTW's planner is not thread-safe: the library-wide lock (common.h) */
    a->plan = fftw_plan_dft_r2c_1d((int)a->N, a->fin, a->fout, FFTW_ESTIMATE);
    reissner_fftw_unlock();
    if (!a->plan) {
        reissner_analyzer_free(a);
        return seterr(err, "partials: FFTW could not plan a transform of %zu points", a->N),
               REISSNER_ENOMEM;
    }
    *out = a;
    return REISSNER_OK;
}

void reissner_analyzer_free(reissner_analyzer *a)
{
    if (!a) return;
    if (a->plan) {
        reissner_fftw_lock();
        fftw_destroy_plan(a->plan);
        reissner_fftw_unlock();
    }
    fftw_free(a->fin);
    fftw_free(a->fout);
    free(a->win);
    free(a->wfit);
    free(a->tr_t);
    free(a->tr_f);
    free(a->tr_a);
    free(a->tracks);
    free(a);
}

const reissner_partials_config *reissner_analyzer_config(const reissner_analyzer *a)
{
    return a ? &a->c : NULL;
}

/* |FFT|·2/Σw of the windowed frame into mag (N/2+1). */
static void frame_spectrum(reissner_analyzer *a, const double *x, size_t n, size_t start,
                           double *mag)
{
    for (size_t m = 0; m < a->N; m++) a->fin[m] = start + m < n ? a->win[m] * x[start + m] : 0.0;
    fftw_execute(a->plan);
    for (size_t k = 0; k <= a->N / 2; k++)
        mag[k] = cabs(a->fout[k]) * 2.0 / a->wsum; /* complex.h first: native complex */
}

reissner_status reissner_partials_spectrum(reissner_analyzer *a, const double *x, size_t n,
                                           size_t start, double *mag, char *err)
{
    if (!a || !x || !mag)
        return seterr(err, "reissner_partials_spectrum: %s is NULL",
                      !a ? "analyzer" : !x ? "x" : "mag"),
               REISSNER_EINVAL;
    if (n == 0 || start >= n)
        return seterr(err, "reissner_partials_spectrum: start = %zu, n = %zu (accepted: start < n)",
                      start, n),
               REISSNER_EINVAL;
    frame_spectrum(a, x, n, start, mag);
    return REISSNER_OK;
}

typedef struct {
    double freq, mag; /* interpolated */
} peak;

static int cmp_peak_mag(const void *p, const void *q)
{
    double a = ((const peak *)p)->mag, b = ((const peak *)q)->mag;
    return a < b ? 1 : a > b ? -1 : 0;
}
static int cmp_partial_freq(const void *p, const void *q)
{
    double a = ((const reissner_partial *)p)->freq, b = ((const reissner_partial *)q)->freq;
    return a < b ? -1 : a > b ? 1 : 0;
}

/* Peaks of mag (N/2+1) in the band, above max − thr, interpolated; at most maxp, by magnitude. */
static int pick_peaks(const reissner_analyzer *a, const double *mag, peak *pk, int maxp)
{
    const size_t K = a->N / 2;
    const double df = a->c.fs / (double)a->N;
    double mx = 0;
    for (size_t k = 1; k < K; k++)
        if (k * df >= a->c.fmin && k * df <= a->c.fmax && mag[k] > mx) mx = mag[k];
    if (!(mx > 0)) return 0;
    double floor_ = mx * pow(10.0, -a->c.threshold_db / 20);
    int np = 0, cap = 4 * maxp + 16;
    peak *all = malloc((size_t)cap * sizeof *all);
    if (!all) return 0;
    for (size_t k = 1; k < K; k++) {
        double f = k * df;
        if (f < a->c.fmin || f > a->c.fmax) continue;
        if (!(mag[k] > mag[k - 1] && mag[k] >= mag[k + 1] && mag[k] > floor_)) continue;
        double al = log(fmax(mag[k - 1], 1e-300)), be = log(mag[k]), ga = log(fmax(mag[k + 1], 1e-300));
        double den = al - 2 * be + ga, p = den < 0 ? 0.5 * (al - ga) / den : 0.0;
        if (p > 0.5) p = 0.5;
        if (p < -0.5) p = -0.5;
        peak q = {((double)k + p) * df, exp(be - 0.25 * (al - ga) * p)};
        if (np == cap) { /* keep the strongest: sort and cut */
            qsort(all, (size_t)np, sizeof *all, cmp_peak_mag);
            np = maxp;
        }
        all[np++] = q;
    }
    qsort(all, (size_t)np, sizeof *all, cmp_peak_mag);
    if (np > maxp) np = maxp;
    memcpy(pk, all, (size_t)np * sizeof *pk);
    free(all);
    return np;
}

/* c = Σ_m w[m] x[s+m] e^{−iω(s+m)/fs} over the frame (zeros past n). */
static double complex correlate(const reissner_analyzer *a, const double *x, size_t n, size_t s,
                                double omega)
{
    double complex acc = 0;
    const double fs = a->c.fs;
    double complex z = cexp(-I * omega * (double)s / fs), r = cexp(-I * omega / fs);
    for (size_t m = 0; m < a->N && s + m < n; m++) {
        if ((m & 255) == 0) z = cexp(-I * omega * (double)(s + m) / fs);
        acc += a->win[m] * x[s + m] * z;
        z *= r;
    }
    return acc;
}

/* Start values from the correlations at the frame and half a frame later. */
static void start_values(const reissner_analyzer *a, const double *x, size_t n, size_t start,
                         double freq, reissner_partial *p)
{
    const double fs = a->c.fs, w = 2 * PI * freq;
    size_t hop = a->N / 2;
    double complex c0 = correlate(a, x, n, start, w);
    double sigma = 0;
    if (start + hop + a->N <= n) {
        double complex c1 = correlate(a, x, n, start + hop, w);
        if (cabs(c1) > 0 && cabs(c0) > 0) sigma = log(cabs(c0) / cabs(c1)) * fs / (double)hop;
    }
    if (!isfinite(sigma)) sigma = 0;
    double S = 0;
    for (size_t m = 0; m < a->N; m++) S += a->win[m] * exp(-sigma * (double)(start + m) / fs);
    p->freq = freq;
    p->sigma = sigma;
    p->amp = S > 0 ? 2 * cabs(c0) / S : 0;
    p->phase = carg(c0);
    p->refined = 0;
}

/* --- the least-squares refinement of one cluster --- */

typedef struct {
    const reissner_analyzer *a;
    size_t M;
    const double *y;  /* weighted target w (x − others) over the segment */
    const double *w;  /* the weight (Blackman–Harris over the segment) */
    int K;            /* partials in the cluster */
    double *bc, *bs;  /* basis e^{−στ} cos ωτ, e^{−στ} sin ωτ, K × M */
} fitctx;

/* e^{−στ} (cos ωτ, sin ωτ), τ = m/fs, m = 0..M−1, by a complex recursion re-anchored every 256. */
static void basis(double f, double sigma, double fs, size_t M, double *c, double *s)
{
    double complex step = cexp((-sigma + I * 2 * PI * f) / fs), z = 1;
    for (size_t m = 0; m < M; m++) {
        if ((m & 255) == 0) z = cexp((-sigma + I * 2 * PI * f) * (double)m / fs);
        c[m] = creal(z);
        s[m] = cimag(z);
        z *= step;
    }
}

static void fill_basis(fitctx *d, const gsl_vector *x)
{
    for (int k = 0; k < d->K; k++)
        basis(gsl_vector_get(x, 4 * k), gsl_vector_get(x, 4 * k + 1), d->a->c.fs, d->M,
              d->bc + (size_t)k * d->M, d->bs + (size_t)k * d->M);
}

static int fit_f(const gsl_vector *x, void *params, gsl_vector *r)
{
    fitctx *d = params;
    fill_basis(d, x);
    const double *w = d->w;
    for (size_t m = 0; m < d->M; m++) {
        double v = 0;
        for (int k = 0; k < d->K; k++)
            v += gsl_vector_get(x, 4 * k + 2) * d->bc[(size_t)k * d->M + m] +
                 gsl_vector_get(x, 4 * k + 3) * d->bs[(size_t)k * d->M + m];
        gsl_vector_set(r, m, d->y[m] - w[m] * v);
    }
    return GSL_SUCCESS;
}

static int fit_df(const gsl_vector *x, void *params, gsl_matrix *J)
{
    fitctx *d = params;
    fill_basis(d, x);
    const double *w = d->w, fs = d->a->c.fs;
    for (int k = 0; k < d->K; k++) {
        double A = gsl_vector_get(x, 4 * k + 2), B = gsl_vector_get(x, 4 * k + 3);
        const double *c = d->bc + (size_t)k * d->M, *s = d->bs + (size_t)k * d->M;
        for (size_t m = 0; m < d->M; m++) {
            double tau = (double)m / fs, ww = w[m];
            double val = A * c[m] + B * s[m];
            /* model = e^{−στ}(A cos ωτ + B sin ωτ), ω = 2πf; r = y − w model */
            gsl_matrix_set(J, m, 4 * k, -ww * 2 * PI * tau * (-A * s[m] + B * c[m]));
            gsl_matrix_set(J, m, 4 * k + 1, ww * tau * val);
            gsl_matrix_set(J, m, 4 * k + 2, -ww * c[m]);
            gsl_matrix_set(J, m, 4 * k + 3, -ww * s[m]);
        }
    }
    return GSL_SUCCESS;
}

/* Model of partial p on the segment [s0, s0+M) (unweighted), added with factor g into y. */
static void add_partial(const reissner_analyzer *a, const reissner_partial *p, size_t s0, size_t M,
                        double g, double *y)
{
    const double fs = a->c.fs;
    double t0 = (double)s0 / fs;
    double amp = p->amp * exp(-p->sigma * t0), ph = p->phase + 2 * PI * p->freq * t0;
    double complex step = cexp((-p->sigma + I * 2 * PI * p->freq) / fs), z = 1;
    double complex c = amp * cexp(I * ph);
    for (size_t m = 0; m < M; m++) {
        if ((m & 255) == 0) z = cexp((-p->sigma + I * 2 * PI * p->freq) * (double)m / fs);
        y[m] += g * creal(c * z);
        z *= step;
    }
}

/* Refine the partials p[0..np) (sorted by frequency) on x[s0, s0+M). */
static reissner_status refine(const reissner_analyzer *a, const double *x, size_t M, size_t s0,
                              reissner_partial *p, int np)
{
    const double fs = a->c.fs, bin = fs / (double)a->N;
    double *resid = malloc(M * sizeof(double)), *y = malloc(M * sizeof(double));
    /* the weight: the planned one, or one over a shorter segment at the end of the signal */
    double *wloc = M == a->M ? NULL : malloc(M * sizeof(double));
    if (wloc) bh4(wloc, M);
    const double *wf = M == a->M ? a->wfit : wloc;
    int *cl = malloc(((size_t)np + 1) * sizeof(int)); /* cluster starts */
    reissner_partial *p0 = malloc((size_t)np * sizeof *p0);
    int ncl = 0, kmax = 1;
    if (!resid || !y || !cl || !p0 || !wf) {
        free(resid), free(y), free(cl), free(p0), free(wloc);
        return REISSNER_ENOMEM;
    }
    memcpy(p0, p, (size_t)np * sizeof *p0);
    for (int i = 0; i < np; i++)
        if (i == 0 || p[i].freq - p[i - 1].freq > a->c.cluster_bins * bin) cl[ncl++] = i;
    cl[ncl] = np;
    for (int c = 0; c < ncl; c++)
        if (cl[c + 1] - cl[c] > kmax) kmax = cl[c + 1] - cl[c];
    double *bc = malloc((size_t)kmax * M * sizeof(double)), *bs = malloc((size_t)kmax * M * sizeof(double));
    if (!bc || !bs) {
        free(resid), free(y), free(cl), free(p0), free(bc), free(bs), free(wloc);
        return REISSNER_ENOMEM;
    }
    /* resid = x − all partials */
    for (size_t m = 0; m < M; m++) resid[m] = x[s0 + m];
    for (int i = 0; i < np; i++) add_partial(a, &p[i], s0, M, -1.0, resid);
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    const double t0 = (double)s0 / fs;
    for (int sweep = 0; sweep < a->c.sweeps; sweep++) {
        for (int c = 0; c < ncl; c++) {
            int i0 = cl[c], K = cl[c + 1] - cl[c];
            size_t P = 4 * (size_t)K;
            for (int i = i0; i < i0 + K; i++) add_partial(a, &p[i], s0, M, 1.0, resid);
            for (size_t m = 0; m < M; m++) y[m] = wf[m] * resid[m];
            fitctx d = {a, M, y, wf, K, bc, bs};
            gsl_multifit_nlinear_fdf fdf;
            memset(&fdf, 0, sizeof fdf);
            fdf.f = fit_f;
            fdf.df = fit_df;
            fdf.n = M;
            fdf.p = P;
            fdf.params = &d;
            gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
            prm.solver = gsl_multifit_nlinear_solver_cholesky;
            gsl_multifit_nlinear_workspace *w =
                gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, M, P);
            gsl_vector *x0 = gsl_vector_alloc(P);
            if (!w || !x0) {
                if (w) gsl_multifit_nlinear_free(w);
                if (x0) gsl_vector_free(x0);
                gsl_set_error_handler(old);
                free(resid), free(y), free(cl), free(p0), free(bc), free(bs), free(wloc);
                return REISSNER_ENOMEM;
            }
            for (int k = 0; k < K; k++) { /* parameters at the segment start */
                const reissner_partial *q = &p[i0 + k];
                double amp = q->amp * exp(-q->sigma * t0), ph = q->phase + 2 * PI * q->freq * t0;
                gsl_vector_set(x0, 4 * k, q->freq);
                gsl_vector_set(x0, 4 * k + 1, q->sigma);
                gsl_vector_set(x0, 4 * k + 2, amp * cos(ph));
                gsl_vector_set(x0, 4 * k + 3, -amp * sin(ph));
            }
            int info = 0;
            gsl_multifit_nlinear_init(x0, &fdf, w);
            gsl_multifit_nlinear_driver(60, 1e-13, 1e-13, 0.0, NULL, NULL, &info, w);
            const gsl_vector *xr = gsl_multifit_nlinear_position(w);
            for (int k = 0; k < K; k++) {
                reissner_partial *q = &p[i0 + k];
                const reissner_partial *q0 = &p0[i0 + k];
                double f = gsl_vector_get(xr, 4 * k), sg = gsl_vector_get(xr, 4 * k + 1),
                       A = gsl_vector_get(xr, 4 * k + 2), B = gsl_vector_get(xr, 4 * k + 3);
                double amp = hypot(A, B) * exp(sg * t0);
                if (isfinite(f) && isfinite(sg) && isfinite(amp) && amp > 0 &&
                    fabs(f - q0->freq) <= 2 * bin && sg > -fs / (double)M * 50) {
                    q->freq = f;
                    q->sigma = sg;
                    q->amp = amp;
                    q->phase = remainder(atan2(-B, A) - 2 * PI * f * t0, 2 * PI);
                    q->refined = 1;
                } else {
                    *q = *q0;
                }
            }
            gsl_vector_free(x0);
            gsl_multifit_nlinear_free(w);
            for (int i = i0; i < i0 + K; i++) add_partial(a, &p[i], s0, M, -1.0, resid);
        }
    }
    gsl_set_error_handler(old);
    free(resid), free(y), free(cl), free(p0), free(bc), free(bs), free(wloc);
    return REISSNER_OK;
}

reissner_status reissner_partials_estimate(reissner_analyzer *a, const double *x, size_t n,
                                           size_t start, reissner_partial *p, int max, int *count,
                                           char *err)
{
    if (count) *count = 0;
    if (!a || !x || !p || !count)
        return seterr(err, "reissner_partials_estimate: %s is NULL",
                      !a ? "analyzer" : !x ? "x" : !p ? "p" : "count"),
               REISSNER_EINVAL;
    if (max < 1)
        return seterr(err, "reissner_partials_estimate: max = %d (accepted: >= 1)", max),
               REISSNER_EINVAL;
    if (n == 0 || start + a->N > n)
        return seterr(err,
                      "reissner_partials_estimate: n = %zu samples from start = %zu (accepted: "
                      "n >= start + window = %zu)",
                      n, start, start + a->N),
               REISSNER_EINVAL;
    for (size_t i = start; i < n && i < start + a->M; i++)
        if (!isfinite(x[i]))
            return seterr(err, "reissner_partials_estimate: x[%zu] = %g (accepted: finite)", i,
                          x[i]),
                   REISSNER_EINVAL;
    double *mag = malloc((a->N / 2 + 1) * sizeof(double));
    int maxp = a->c.max_partials < max ? a->c.max_partials : max;
    peak *pk = malloc((size_t)maxp * sizeof *pk);
    if (!mag || !pk) {
        free(mag), free(pk);
        return seterr(err, "partials: out of memory"), REISSNER_ENOMEM;
    }
    frame_spectrum(a, x, n, start, mag);
    int np = pick_peaks(a, mag, pk, maxp);
    for (int i = 0; i < np; i++) start_values(a, x, n, start, pk[i].freq, &p[i]);
    free(mag);
    free(pk);
    qsort(p, (size_t)np, sizeof *p, cmp_partial_freq);
    if (a->c.refine && np > 0) {
        size_t M = a->M < n - start ? a->M : n - start;
        reissner_status st = refine(a, x, M, start, p, np);
        if (st) return seterr(err, "partials: out of memory"), st;
        qsort(p, (size_t)np, sizeof *p, cmp_partial_freq);
    }
    for (int i = 0; i < np; i++) {
        p[i].t60 = reissner_t60_from_sigma(p[i].sigma);
        p[i].level_db = 20 * log10(p[i].amp);
    }
    *count = np;
    return REISSNER_OK;
}

/* --- tracking --- */

typedef struct {
    int first, len, alive;
    size_t off; /* into the scratch point arrays */
    double lastf;
} rawtrack;

static int cmp_double(const void *p, const void *q)
{
    double a = *(const double *)p, b = *(const double *)q;
    return a < b ? -1 : a > b ? 1 : 0;
}

static int cmp_track(const void *p, const void *q)
{
    double a = ((const reissner_track *)p)->freq, b = ((const reissner_track *)q)->freq;
    return a < b ? -1 : a > b ? 1 : 0;
}

reissner_status reissner_partials_track(reissner_analyzer *a, const double *x, size_t n,
                                        size_t hop, double max_jump_hz, int max_tracks,
                                        const reissner_track **tracks, int *count, char *err)
{
    if (count) *count = 0;
    if (!a || !x || !tracks || !count)
        return seterr(err, "reissner_partials_track: %s is NULL",
                      !a ? "analyzer" : !x ? "x" : !tracks ? "tracks" : "count"),
               REISSNER_EINVAL;
    if (hop < 1 || hop > a->N)
        return seterr(err, "reissner_partials_track: hop = %zu (accepted: 1 .. window = %zu)", hop,
                      a->N),
               REISSNER_EINVAL;
    if (!(max_jump_hz > 0))
        return seterr(err, "reissner_partials_track: max_jump_hz = %g (accepted: > 0)",
                      max_jump_hz),
               REISSNER_EINVAL;
    if (max_tracks < 1)
        return seterr(err, "reissner_partials_track: max_tracks = %d (accepted: >= 1)",
                      max_tracks),
               REISSNER_EINVAL;
    if (n < a->N)
        return seterr(err, "reissner_partials_track: n = %zu (accepted: >= window = %zu)", n,
                      a->N),
               REISSNER_EINVAL;
    const size_t nfr = (n - a->N) / hop + 1;
    const int maxp = a->c.max_partials;
    const double fs = a->c.fs;
    /* scratch: each raw track owns a slot of nfr points (a track has at most one point per
     * frame); raw tracks at most maxp·nfr, allocated as they come */
    size_t rcap = (size_t)maxp * 4, nraw = 0;
    rawtrack *raw = malloc(rcap * sizeof *raw);
    double *pt_f = NULL, *pt_a = NULL;
    double *mag = malloc((a->N / 2 + 1) * sizeof(double));
    peak *pk = malloc((size_t)maxp * sizeof *pk);
    int *used = malloc((size_t)maxp * sizeof(int));
    size_t *act = malloc(rcap * sizeof(size_t));
    if (!raw || !mag || !pk || !used || !act) goto oom;
    pt_f = malloc(rcap * nfr * sizeof(double));
    pt_a = malloc(rcap * nfr * sizeof(double));
    if (!pt_f || !pt_a) goto oom;
    for (size_t fr = 0; fr < nfr; fr++) {
        frame_spectrum(a, x, n, fr * hop, mag);
        int np = pick_peaks(a, mag, pk, maxp);
        for (int i = 0; i < np; i++) used[i] = 0;
        /* extend alive tracks, nearest unused peak, greedily by track order */
        for (size_t r = 0; r < nraw; r++) {
            if (!raw[r].alive) continue;
            int best = -1;
            double bd = max_jump_hz;
            for (int i = 0; i < np; i++) {
                double dd = fabs(pk[i].freq - raw[r].lastf);
                if (!used[i] && dd <= bd) bd = dd, best = i;
            }
            if (best < 0 || raw[r].first + raw[r].len != (int)fr) {
                raw[r].alive = 0;
                continue;
            }
            used[best] = 1;
            pt_f[raw[r].off + (size_t)raw[r].len] = pk[best].freq;
            pt_a[raw[r].off + (size_t)raw[r].len] = 20 * log10(pk[best].mag);
            raw[r].len++;
            raw[r].lastf = pk[best].freq;
        }
        for (int i = 0; i < np; i++) {
            if (used[i]) continue;
            if (nraw == rcap) {
                size_t nc = rcap * 2;
                rawtrack *r2 = realloc(raw, nc * sizeof *raw);
                if (!r2) goto oom;
                raw = r2;
                double *f2 = realloc(pt_f, nc * nfr * sizeof(double));
                if (!f2) goto oom;
                pt_f = f2;
                double *a2 = realloc(pt_a, nc * nfr * sizeof(double));
                if (!a2) goto oom;
                pt_a = a2;
                size_t *ac2 = realloc(act, nc * sizeof(size_t));
                if (!ac2) goto oom;
                act = ac2;
                rcap = nc;
            }
            rawtrack *t = &raw[nraw];
            t->first = (int)fr;
            t->len = 1;
            t->alive = 1;
            t->off = nraw * nfr;
            t->lastf = pk[i].freq;
            pt_f[t->off] = pk[i].freq;
            pt_a[t->off] = 20 * log10(pk[i].mag);
            nraw++;
        }
    }
    /* keep tracks of >= 3 frames: the longest, then loudest */
    size_t nk = 0;
    for (size_t r = 0; r < nraw; r++)
        if (raw[r].len >= 3) act[nk++] = r;
    for (size_t i = 1; i < nk; i++) { /* insertion sort by (len desc, first amp desc) */
        size_t v = act[i], j = i;
        while (j > 0) {
            const rawtrack *p1 = &raw[act[j - 1]], *p2 = &raw[v];
            int better = p2->len > p1->len ||
                         (p2->len == p1->len && pt_a[p2->off] > pt_a[p1->off]);
            if (!better) break;
            act[j] = act[j - 1];
            j--;
        }
        act[j] = v;
    }
    if (nk > (size_t)max_tracks) nk = (size_t)max_tracks;
    size_t npts = 0;
    for (size_t i = 0; i < nk; i++) npts += (size_t)raw[act[i]].len;
    free(a->tr_t), free(a->tr_f), free(a->tr_a), free(a->tracks);
    a->tr_t = malloc((npts + 1) * sizeof(double));
    a->tr_f = malloc((npts + 1) * sizeof(double));
    a->tr_a = malloc((npts + 1) * sizeof(double));
    a->tracks = malloc((nk + 1) * sizeof *a->tracks);
    if (!a->tr_t || !a->tr_f || !a->tr_a || !a->tracks) goto oom;
    size_t o = 0;
    double *tmp = malloc((nfr + 1) * sizeof(double));
    if (!tmp) goto oom;
    for (size_t i = 0; i < nk; i++) {
        const rawtrack *r = &raw[act[i]];
        reissner_track *t = &a->tracks[i];
        t->n_frames = r->len;
        t->t = a->tr_t + o;
        t->f = a->tr_f + o;
        t->a_db = a->tr_a + o;
        double st = 0, sy = 0, stt = 0, sty = 0;
        for (int m = 0; m < r->len; m++) {
            double tc = ((double)(r->first + m) * (double)hop + 0.5 * (double)a->N) / fs;
            a->tr_t[o + (size_t)m] = tc;
            a->tr_f[o + (size_t)m] = pt_f[r->off + (size_t)m];
            a->tr_a[o + (size_t)m] = pt_a[r->off + (size_t)m];
            tmp[m] = pt_f[r->off + (size_t)m];
            double ly = pt_a[r->off + (size_t)m] * LN10 / 20;
            st += tc, sy += ly, stt += tc * tc, sty += tc * ly;
        }
        qsort(tmp, (size_t)r->len, sizeof(double), cmp_double);
        t->freq = r->len % 2 ? tmp[r->len / 2] : 0.5 * (tmp[r->len / 2 - 1] + tmp[r->len / 2]);
        double L = r->len, den = L * stt - st * st;
        double slope = den > 0 ? (L * sty - st * sy) / den : 0, icpt = (sy - slope * st) / L;
        t->sigma = -slope;
        t->t60 = reissner_t60_from_sigma(t->sigma);
        t->amp = exp(icpt);
        o += (size_t)r->len;
    }
    free(tmp);
    qsort(a->tracks, nk, sizeof *a->tracks, cmp_track);
    free(raw), free(pt_f), free(pt_a), free(mag), free(pk), free(used), free(act);
    *tracks = a->tracks;
    *count = (int)nk;
    return REISSNER_OK;
oom:
    free(raw), free(pt_f), free(pt_a), free(mag), free(pk), free(used), free(act);
    return seterr(err, "reissner_partials_track: out of memory"), REISSNER_ENOMEM;
}

/* --- stiff string --- */

static int line_fit(const double *freq, const int *k, int n, int kmax, double *f0, double *B,
                    double *rms, int *used)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0, kmin = 1 << 30, kmx = 0;
    for (int i = 0; i < n; i++) {
        if (k[i] < 1 || k[i] > kmax || !(freq[i] > 0)) continue;
        double xx = (double)k[i] * k[i], yy = (freq[i] / k[i]) * (freq[i] / k[i]);
        sx += xx, sy += yy, sxx += xx * xx, sxy += xx * yy, m++;
        if (k[i] < kmin) kmin = k[i];
        if (k[i] > kmx) kmx = k[i];
    }
    if (m < 2 || kmin == kmx) return -1;
    double den = m * sxx - sx * sx;
    double slope = (m * sxy - sx * sy) / den, icpt = (sy - slope * sx) / m;
    if (!(icpt > 0)) return -1;
    *f0 = sqrt(icpt);
    *B = slope / icpt;
    double e2 = 0;
    for (int i = 0; i < n; i++) {
        if (k[i] < 1 || k[i] > kmax || !(freq[i] > 0)) continue;
        double fk = k[i] * *f0 * sqrt(fmax(1 + *B * k[i] * k[i], 0));
        double c = 1200 * log2(freq[i] / fk);
        e2 += c * c;
    }
    *rms = sqrt(e2 / m);
    *used = m;
    return 0;
}

reissner_status reissner_partials_fit_stiff(const double *freq, const int *k, int n, int kmax,
                                            double *f0, double *B, double *rms_cents,
                                            int *n_used, char *err)
{
    if (!freq || !f0 || !B)
        return seterr(err, "reissner_partials_fit_stiff: %s is NULL",
                      !freq ? "freq" : !f0 ? "f0" : "B"),
               REISSNER_EINVAL;
    if (n < 2) return seterr(err, "reissner_partials_fit_stiff: n = %d (accepted: >= 2)", n), REISSNER_EINVAL;
    if (kmax < 2)
        return seterr(err, "reissner_partials_fit_stiff: kmax = %d (accepted: >= 2)", kmax),
               REISSNER_EINVAL;
    double rms = 0, ff0 = 0, bb = 0;
    int used = 0;
    int *kk = malloc((size_t)n * sizeof(int));
    if (!kk) return seterr(err, "reissner_partials_fit_stiff: out of memory"), REISSNER_ENOMEM;
    if (k) {
        memcpy(kk, k, (size_t)n * sizeof(int));
        if (line_fit(freq, kk, n, kmax, &ff0, &bb, &rms, &used)) {
            free(kk);
            return seterr(err, "reissner_partials_fit_stiff: fewer than 2 distinct partial "
                               "numbers in 1 .. kmax = %d with f > 0", kmax),
                   REISSNER_EINVAL;
        }
    } else {
        ff0 = INFINITY;
        for (int i = 0; i < n; i++)
            if (freq[i] > 0 && freq[i] < ff0) ff0 = freq[i];
        if (!isfinite(ff0)) {
            free(kk);
            return seterr(err, "reissner_partials_fit_stiff: no frequency > 0"), REISSNER_EINVAL;
        }
        bb = 0;
        /* widen the range of k as the estimate of B improves: k ≤ 4, 8, 16, .., kmax, then twice
         * more at kmax (a first guess with B = 0 misassigns k where B k² is not small) */
        int kcap = kmax < 4 ? kmax : 4, extra = 2;
        for (;;) {
            /* invert f = k f0 √(1 + B k²): k² = (−1 + √(1 + 4B (f/f0)²))/(2B) */
            for (int i = 0; i < n; i++) {
                double r = freq[i] / ff0, k2;
                k2 = fabs(bb) > 1e-14 ? (-1 + sqrt(fmax(1 + 4 * bb * r * r, 0))) / (2 * bb) : r * r;
                kk[i] = freq[i] > 0 && k2 > 0 ? (int)lround(sqrt(k2)) : 0;
            }
            double f1, b1, r1;
            int u1;
            if (line_fit(freq, kk, n, kcap, &f1, &b1, &r1, &u1)) {
                free(kk);
                return seterr(err, "reissner_partials_fit_stiff: fewer than 2 distinct partial "
                                   "numbers found in 1 .. kmax = %d", kmax),
                       REISSNER_EINVAL;
            }
            ff0 = f1, bb = b1, rms = r1, used = u1;
            if (kcap == kmax && extra-- == 0) break;
            kcap = 2 * kcap < kmax ? 2 * kcap : kmax;
        }
    }
    free(kk);
    *f0 = ff0;
    *B = bb;
    if (rms_cents) *rms_cents = rms;
    if (n_used) *n_used = used;
    return REISSNER_OK;
}

int reissner_partials_match(const reissner_partial *p, int n, const double *model_f, int nf,
                            double max_cents, int *match, double *cents, char *err)
{
    if ((!p && n > 0) || !model_f || !match || !cents)
        return seterr(err, "reissner_partials_match: an array is NULL"), REISSNER_EINVAL;
    if (n < 0 || nf < 0 || !(max_cents > 0))
        return seterr(err,
                      "reissner_partials_match: n = %d, nf = %d, max_cents = %g (accepted: "
                      "n, nf >= 0, max_cents > 0)",
                      n, nf, max_cents),
               REISSNER_EINVAL;
    int nm = 0;
    for (int i = 0; i < nf; i++) {
        match[i] = -1;
        cents[i] = NAN;
        if (!(model_f[i] > 0)) continue;
        double best = INFINITY;
        int bq = -1;
        for (int q = 0; q < n; q++) {
            if (!(p[q].freq > 0)) continue;
            double c = 1200 * log2(p[q].freq / model_f[i]);
            if (fabs(c) < fabs(best)) best = c, bq = q;
        }
        if (bq >= 0 && fabs(best) <= max_cents) match[i] = bq;
        if (match[i] >= 0) cents[i] = best, nm++;
    }
    return nm;
}

reissner_status reissner_partials_phantoms(const reissner_partial *p, int n, const double *primary,
                                           int n_primary, double tol_cents, reissner_phantom *out,
                                           int max, int *count, char *err)
{
    if (count) *count = 0;
    if ((!p && n > 0) || !count || (!out && max > 0))
        return seterr(err, "reissner_partials_phantoms: an argument is NULL"), REISSNER_EINVAL;
    if (!(tol_cents > 0) || n < 0 || max < 0 || (primary && n_primary < 0))
        return seterr(err,
                      "reissner_partials_phantoms: tol_cents = %g, n = %d, max = %d, n_primary = "
                      "%d (accepted: tol_cents > 0, counts >= 0)",
                      tol_cents, n, max, n_primary),
               REISSNER_EINVAL;
    int npr = primary ? n_primary : n, cnt = 0;
    for (int q = 0; q < n && cnt < max; q++) {
        double f = p[q].freq, bestc = tol_cents;
        int bi = -1, bj = -1, bs = 0, modal = 0;
        for (int i = 0; primary && i < npr; i++) /* a partial at a primary is that primary */
            if (primary[i] > 0 && fabs(1200 * log2(f / primary[i])) < tol_cents) modal = 1;
        if (modal) continue;
        for (int i = 0; i < npr; i++) {
            double fi = primary ? primary[i] : p[i].freq;
            if (!primary && i == q) continue;
            for (int j = i; j < npr; j++) {
                if (!primary && j == q) continue;
                double fj = primary ? primary[j] : p[j].freq;
                for (int sg = 1; sg >= -1; sg -= 2) {
                    if (sg < 0 && j == i) continue;
                    double pr = sg > 0 ? fi + fj : fabs(fi - fj);
                    if (!(pr > 0)) continue;
                    double c = 1200 * log2(f / pr);
                    if (fabs(c) < fabs(bestc)) bestc = c, bi = i, bj = j, bs = sg;
                }
            }
        }
        if (bi < 0) continue;
        reissner_phantom *ph = &out[cnt++];
        ph->index = q;
        ph->i = bi;
        ph->j = bj;
        ph->sign = bs;
        ph->freq = f;
        double fi = primary ? primary[bi] : p[bi].freq, fj = primary ? primary[bj] : p[bj].freq;
        ph->predicted = bs > 0 ? fi + fj : fabs(fi - fj);
        ph->cents = bestc;
        ph->level_db = p[q].level_db;
    }
    *count = cnt;
    return REISSNER_OK;
}

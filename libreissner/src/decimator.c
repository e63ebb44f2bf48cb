/* libreissner — linear-phase Kaiser FIR decimator (decimator.h, D10). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "reissner/decimator.h"

struct reissner_decimator {
    int M, ch, len, D, phase, phase0, pos;
    double *h;    /* taps, len */
    int nz;       /* the nonzero taps: their offsets in the window (oldest first) and values */
    int *zo;
    double *zh;
    double *buf;  /* ch × 2len ring (doubled, so a window is contiguous) */
};

/* Modified Bessel function I0 by its power series (converges for every x; x ≤ ~25 here). */
static double bessel_i0(double x)
{
    double s = 1, t = 1, q = 0.25 * x * x;
    for (int k = 1; k < 500; k++) {
        t *= q / ((double)k * k);
        s += t;
        if (t < 1e-17 * s) break;
    }
    return s;
}

reissner_status reissner_decimator_create(int M, int channels, double fs_out, double pass,
                                          double atten_db, reissner_decimator **out, char *err)
{
    if (!out) return rs_error(err, REISSNER_EINVAL, "decimator: NULL argument");
    *out = NULL;
    if (M < 1 || M > 64)
        return rs_error(err, REISSNER_EINVAL, "synth.oversample = %d is out of range (1 to 64)", M);
    if (channels < 1 || channels > 64)
        return rs_error(err, REISSNER_EINVAL, "decimator: channels = %d is out of range (1 to 64)",
                        channels);
    if (!(fs_out > 0 && isfinite(fs_out)))
        return rs_error(err, REISSNER_EINVAL, "decimator: fs_out = %g must be > 0", fs_out);
    if (!(pass > 0 && pass < 0.5 * fs_out))
        return rs_error(err, REISSNER_EINVAL,
                        "decimator: passband edge %g Hz is out of range (0 to %g Hz)", pass,
                        0.5 * fs_out);
    reissner_status st;
    if ((st = rs_check_range(err, "decimator: attenuation (dB)", atten_db, 20, 200))) return st;
    reissner_decimator *d = calloc(1, sizeof *d);
    if (!d) return rs_error(err, REISSNER_ENOMEM, "decimator: out of memory");
    d->M = M;
    d->ch = channels;
    if (M == 1) {
        d->D = 0;
        d->len = 1;
    } else {
        double fs_in = fs_out * M;
        double dw = 2.0 * RS_PI * (fs_out - 2.0 * pass) / fs_in;
        int twoD = (int)ceil((atten_db - 7.95) / (2.285 * dw));
        int D = (twoD + 1) / 2;
        D = ((D + M - 1) / M) * M; /* integer delay in output samples */
        d->D = D;
        d->len = 2 * D + 1;
    }
    d->h = calloc((size_t)d->len, sizeof *d->h);
    d->buf = calloc((size_t)channels * 2 * (size_t)d->len, sizeof *d->buf);
    if (!d->h || !d->buf) {
        int len = d->len;
        reissner_decimator_free(d);
        return rs_error(err, REISSNER_ENOMEM, "decimator: out of memory (%d taps)", len);
    }
    d->phase = d->phase0 = M - 1; /* the first frame (internal index 0) is on the output grid */
    if (M == 1) d->h[0] = 1.0;
    else {
        double fs_in = fs_out * M, fc = 0.5 * fs_out; /* middle of [pass, fs_out − pass] */
        double beta = atten_db > 50 ? 0.1102 * (atten_db - 8.7)
                      : atten_db >= 21 ? 0.5842 * pow(atten_db - 21, 0.4) + 0.07886 * (atten_db - 21)
                                       : 0.0;
        double i0b = bessel_i0(beta), sum = 0;
        for (int k = 0; k < d->len; k++) {
            double t = k - d->D, x = 2.0 * fc * t / fs_in;
            /* fc = fs_out/2: x = t/M, the sinc's zeros at the nonzero multiples of M exact
             * (sin(π k) is not 0 in floating point) */
            double sinc = t == 0 ? 1.0 : (k - d->D) % M == 0 ? 0.0 : sin(RS_PI * x) / (RS_PI * x);
            double r = t / d->D, w = bessel_i0(beta * sqrt(fmax(0.0, 1.0 - r * r))) / i0b;
            d->h[k] = 2.0 * fc / fs_in * sinc * w;
            sum += d->h[k];
        }
        for (int k = 0; k < d->len; k++) d->h[k] /= sum;
    }
    d->zo = calloc((size_t)d->len, sizeof *d->zo);
    d->zh = calloc((size_t)d->len, sizeof *d->zh);
    if (!d->zo || !d->zh) {
        reissner_decimator_free(d);
        return rs_error(err, REISSNER_ENOMEM, "decimator: out of memory");
    }
    for (int k = 0; k < d->len; k++) /* window offset k holds the input aged len − 1 − k */
        if (d->h[d->len - 1 - k] != 0) d->zo[d->nz] = k, d->zh[d->nz++] = d->h[d->len - 1 - k];
    *out = d;
    return REISSNER_OK;
}

void reissner_decimator_free(reissner_decimator *d)
{
    if (!d) return;
    free(d->h);
    free(d->zo);
    free(d->zh);
    free(d->buf);
    free(d);
}

void reissner_decimator_reset(reissner_decimator *d)
{
    if (!d) return;
    memset(d->buf, 0, (size_t)d->ch * 2 * (size_t)d->len * sizeof *d->buf);
    d->pos = 0;
    d->phase = d->phase0;
}

void reissner_decimator_align(reissner_decimator *d, int next_index)
{
    if (!d) return;
    int r = ((next_index % d->M) + d->M) % d->M;
    d->phase = d->phase0 = (d->M - 1 + r) % d->M;
}

int reissner_decimator_delay(const reissner_decimator *d) { return d ? d->D / d->M : 0; }
int reissner_decimator_length(const reissner_decimator *d) { return d ? d->len : 0; }
const double *reissner_decimator_taps(const reissner_decimator *d) { return d ? d->h : NULL; }

int reissner_decimator_push(reissner_decimator *d, const double *x, double *y)
{
    if (!d || !x || !y) return 0;
    const int L = d->len;
    /* ring of the last L inputs, stored twice so that buf[pos .. pos + L) is the window, oldest
     * first */
    for (int c = 0; c < d->ch; c++) {
        double *b = d->buf + (size_t)c * 2 * L;
        b[d->pos] = b[d->pos + L] = x[c];
    }
    d->pos = d->pos + 1 == L ? 0 : d->pos + 1;
    if (++d->phase < d->M) return 0;
    d->phase = 0;
    /* the nonzero taps only (a half-band at M = 2 has every other one zero), in four partial
     * sums (four independent chains instead of one) */
    const int nz = d->nz;
    const int *restrict zo = d->zo;
    const double *restrict zh = d->zh;
    for (int c = 0; c < d->ch; c++) {
        const double *restrict b = d->buf + (size_t)c * 2 * L + d->pos; /* oldest .. newest */
        double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
        int i = 0;
        for (; i + 3 < nz; i += 4) {
            a0 += zh[i] * b[zo[i]];
            a1 += zh[i + 1] * b[zo[i + 1]];
            a2 += zh[i + 2] * b[zo[i + 2]];
            a3 += zh[i + 3] * b[zo[i + 3]];
        }
        for (; i < nz; i++) a0 += zh[i] * b[zo[i]];
        y[c] = (a0 + a1) + (a2 + a3);
    }
    return 1;
}

/* libreissner — version, status strings and error helpers. */
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include "internal.h"

const char *reissner_version(void) { return "0.1.0"; }

/* The one FFTW planner lock (common.h): fieldgrid.c and libreissner-analysis plan through it. */
static pthread_mutex_t fftw_planner = PTHREAD_MUTEX_INITIALIZER;

void reissner_fftw_lock(void) { pthread_mutex_lock(&fftw_planner); }
void reissner_fftw_unlock(void) { pthread_mutex_unlock(&fftw_planner); }

const char *reissner_strerror(reissner_status st)
{
    switch (st) {
    case REISSNER_OK: return "ok";
    case REISSNER_EINVAL: return "invalid argument";
    case REISSNER_ENOMEM: return "out of memory";
    case REISSNER_EIO: return "input/output error";
    case REISSNER_EPARSE: return "parse error";
    case REISSNER_ENUM: return "numerical failure";
    case REISSNER_EUNSUP: return "unsupported combination";
    }
    return "unknown status";
}

reissner_status rs_error(char *err, reissner_status st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, REISSNER_ERRLEN, fmt, ap);
        va_end(ap);
        /* one line whatever the caller's text held: control characters become '?' */
        for (char *p = err; *p; p++)
            if ((unsigned char)*p < 32 || *p == 127) *p = '?';
    }
    return st;
}

reissner_status rs_check_range(char *err, const char *what, double v, double lo, double hi)
{
    if (!(v >= lo && v <= hi))
        return rs_error(err, REISSNER_EINVAL, "%s = %g is out of range (accepted: %g to %g)", what,
                        v, lo, hi);
    return REISSNER_OK;
}

int rs_gauss_legendre(int n, double a, double b, double *x, double *w)
{
    if (n < 1 || !x || !w) return -1;
    const long double pi = 3.141592653589793238462643383279502884L;
    const long double half = 0.5L * ((long double)b - a), mid = 0.5L * ((long double)b + a);
    for (int i = 0; i < (n + 1) / 2; i++) {
        /* root i of P_n from the top, Tricomi's initial guess, then Newton */
        long double t = cosl(pi * (i + 0.75L) / (n + 0.5L)), dp = 1;
        for (int it = 0; it < 100; it++) {
            long double p0 = 1, p1 = t;
            for (int k = 2; k <= n; k++) {
                long double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (t * p1 - p0) / (t * t - 1); /* P_n′ */
            long double dt = p1 / dp;
            t -= dt;
            if (fabsl(dt) <= 4 * LDBL_EPSILON * fabsl(t) + LDBL_MIN) {
                /* one more evaluation for P_n′ at the converged root */
                p0 = 1, p1 = t;
                for (int k = 2; k <= n; k++) {
                    long double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                    dp = n * (t * p1 - p0) / (t * t - 1);
                break;
            }
        }
        long double wt = 2.0L / ((1 - t * t) * dp * dp);
        x[n - 1 - i] = (double)(mid + half * t);
        x[i] = (double)(mid - half * t);
        w[i] = w[n - 1 - i] = (double)(half * wt);
    }
    return 0;
}

int rs_lower(int c) { return (c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c; }

int rs_eq_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (rs_lower((unsigned char)*a) != rs_lower((unsigned char)*b)) return 0;
    return *a == *b;
}

void rs_copy_str(char *dst, size_t n, const char *src)
{
    size_t l = strlen(src);
    if (l >= n) l = n - 1;
    memcpy(dst, src, l);
    dst[l] = '\0';
}

double rs_flush_tiny(double *x, double *v, double *acc, size_t n, double floor)
{
    double sum = 0;
    for (size_t i = 0; i < n; i++) {
        double a = fabs(x[i]) + fabs(v[i]);
        sum += a;
        if (a < floor) {
            x[i] = v[i] = 0;
            if (acc) acc[i] = 0;
        }
    }
    return sum;
}

int rs_all_finite(const double *const *y, int nch, size_t n)
{
    double c0 = 0, c1 = 0, c2 = 0, c3 = 0; /* four chains: ~1 cycle per sample, not 4 */
    for (int o = 0; o < nch && n > 0; o++) {
        const double *yo = y[o];
        if (!yo) continue;
        size_t t = 0;
        for (; t + 4 <= n; t += 4) {
            c0 += yo[t] - yo[t];
            c1 += yo[t + 1] - yo[t + 1];
            c2 += yo[t + 2] - yo[t + 2];
            c3 += yo[t + 3] - yo[t + 3];
        }
        for (; t < n; t++) c0 += yo[t] - yo[t];
    }
    return (c0 + c1) + (c2 + c3) == 0;
}

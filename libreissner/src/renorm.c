/* libreissner — the renormalised series (MATH §10): the resonant part of the cubic coupling,
 * Γ_kj (D40), by harmonic balance of the model's own sources. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "model.h"
#include "renorm.h"
#include "volterra.h"

#define NT 5 /* torus points per phase: exact for the harmonics |n| ≤ 2 of g2 and for the
                projection of the degree-3 g3 on harmonic 1 (no alias reaches it, D40) */

typedef struct {
    rs_volterra *v;
    const reissner_modal *mb; /* the order-3 plan's basis */
    int nf;
    double *x, *xd, *xa;      /* 3 × nf states (orders 1, 2) */
    double *g2;               /* NT² × nf: order-2 source on the torus */
    double complex *e2;       /* NT² × nf: harmonics of η2 */
    double *g;                /* nf */
    int noqs;                 /* synth.quasistatic = off: quasi-static modes dropped */
} hb_work;

/* The order-2 modal response per harmonic (D40): η̂ = ĝ/(ω² − Ω²) for a resonator, ĝ/ω² for a
 * quasi-static mode (as the runtime holds it), 0 for a dropped mode or ω = 0. */
static double complex hb_response(const hb_work *w, int m, double complex gh, double Om)
{
    const reissner_mode *md = &w->mb->modes[m];
    const double w2 = md->omega * md->omega;
    if (!(md->omega > 0)) return 0;
    if (!md->dynamic) return w->noqs ? 0 : gh / w2;
    double D = w2 - Om * Om;
    const double lim = 1e-6 * w2; /* an exact 1:2 internal resonance: held at 1e-6 */
    if (fabs(D) < lim) D = D < 0 ? -lim : lim;
    return gh / D;
}

/* Harmonic balance on the torus of the modes ia (and ib ≥ 0), unit amplitudes, phases θ_a, θ_b:
 * returns the cos θ_a (ca) and cos θ_b (cb) coefficients of the order-3 source of those modes. */
static void hb_torus(hb_work *w, int ia, double wa, int ib, double wb, double *ca, double *cb)
{
    const int nf = w->nf, P = ib >= 0 ? NT : 1, np = NT * P;
    const double dth = 2.0 * RS_PI / NT;
    /* order 1 on the grid and the order-2 source */
    for (int p = 0; p < NT; p++)
        for (int q = 0; q < P; q++) {
            memset(w->x, 0, 3 * (size_t)nf * sizeof(double));
            memset(w->xd, 0, 3 * (size_t)nf * sizeof(double));
            memset(w->xa, 0, 3 * (size_t)nf * sizeof(double));
            const double ta = p * dth, tb = q * dth;
            w->x[ia] = cos(ta), w->xd[ia] = -wa * sin(ta), w->xa[ia] = -wa * wa * cos(ta);
            if (ib >= 0)
                w->x[ib] = cos(tb), w->xd[ib] = -wb * sin(tb), w->xa[ib] = -wb * wb * cos(tb);
            rs_volterra_source_at(w->v, 2, w->x, w->xd, w->xa, 0.0, w->g2 + (size_t)(p * P + q) * nf);
        }
    /* harmonics n = (na, nb), na, nb ∈ −2..2 (a full DFT of the NT × P grid), the order-2
     * response per harmonic */
    const int Hb = ib >= 0 ? NT : 1;
    for (int h = 0; h < NT * Hb; h++) {
        const int na = h / Hb - 2, nb = ib >= 0 ? h % Hb - 2 : 0;
        const double Om = na * wa + nb * wb;
        double complex *eh = w->e2 + (size_t)h * nf;
        for (int m = 0; m < nf; m++) eh[m] = 0;
        for (int p = 0; p < NT; p++)
            for (int q = 0; q < P; q++) {
                const double complex ph = cexp(-I * dth * (na * p + nb * q)) / np;
                const double *gp = w->g2 + (size_t)(p * P + q) * nf;
                for (int m = 0; m < nf; m++) eh[m] += gp[m] * ph;
            }
        for (int m = 0; m < nf; m++) eh[m] = hb_response(w, m, eh[m], Om);
    }
    /* order 3 on the grid, with order 2 rebuilt from its harmonics; project on cos θ */
    double sa = 0, sb = 0;
    for (int p = 0; p < NT; p++)
        for (int q = 0; q < P; q++) {
            memset(w->x + nf, 0, (size_t)nf * sizeof(double));
            memset(w->xd + nf, 0, (size_t)nf * sizeof(double));
            memset(w->xa + nf, 0, (size_t)nf * sizeof(double));
            memset(w->x, 0, (size_t)nf * sizeof(double));
            memset(w->xd, 0, (size_t)nf * sizeof(double));
            memset(w->xa, 0, (size_t)nf * sizeof(double));
            const double ta = p * dth, tb = q * dth;
            w->x[ia] = cos(ta), w->xd[ia] = -wa * sin(ta), w->xa[ia] = -wa * wa * cos(ta);
            if (ib >= 0)
                w->x[ib] = cos(tb), w->xd[ib] = -wb * sin(tb), w->xa[ib] = -wb * wb * cos(tb);
            for (int h = 0; h < NT * Hb; h++) {
                const int na = h / Hb - 2, nb = ib >= 0 ? h % Hb - 2 : 0;
                const double Om = na * wa + nb * wb;
                const double complex ph = cexp(I * (na * ta + nb * tb));
                const double complex *eh = w->e2 + (size_t)h * nf;
                for (int m = 0; m < nf; m++) {
                    if (eh[m] == 0) continue;
                    const double complex e = eh[m] * ph;
                    w->x[nf + m] += creal(e);
                    w->xd[nf + m] += creal(I * Om * e);
                    w->xa[nf + m] += -Om * Om * creal(e);
                }
            }
            rs_volterra_source_at(w->v, 3, w->x, w->xd, w->xa, 0.0, w->g);
            sa += w->g[ia] * cos(ta);
            if (ib >= 0) sb += w->g[ib] * cos(tb);
        }
    *ca = 2.0 * sa / np;
    if (cb) *cb = ib >= 0 ? 2.0 * sb / np : 0.0;
}

/* The index in mb of the mode of (family, branch, k), -1 if absent. */
static int find_mode(const reissner_modal *mb, const reissner_mode *md)
{
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].family == md->family && mb->modes[j].branch == md->branch &&
            mb->modes[j].k == md->k)
            return j;
    return -1;
}

/* D40: Γ_aa from the torus of mode a alone (the Duffing self-term), Γ_ab from that of a and b
 * (the cos θ_a coefficient of g3_a is −(Γ_aa + Γ_ab) at unit amplitudes). */
reissner_status rs_renorm_gamma(const reissner_scene *scene, const reissner_modal *mb, int n,
                                const int *modes, double *gamma, char *err)
{
    reissner_status st;
    reissner_scene s3 = *scene;
    s3.order = 3;
    s3.tolerance = 0;    /* every mode feeds */
    s3.oversample = 1;   /* the rate does not enter the sources */
    reissner_model *m3 = NULL;
    hb_work w;
    memset(&w, 0, sizeof w);
    int *idx = NULL;
    memset(gamma, 0, (size_t)n * (size_t)n * sizeof *gamma);
    if (n <= 0) return REISSNER_OK;
    if ((st = rs_model_build(&s3, 0, &m3, err))) return st;
    if ((st = rs_volterra_create(m3, &w.v, err))) goto done;
    w.mb = reissner_model_modal(m3);
    w.nf = w.mb->n;
    w.noqs = s3.no_quasistatic;
    const size_t nf = (size_t)w.nf;
    w.x = calloc(3 * nf, sizeof(double));
    w.xd = calloc(3 * nf, sizeof(double));
    w.xa = calloc(3 * nf, sizeof(double));
    w.g = calloc(nf, sizeof(double));
    w.g2 = calloc(NT * NT * nf, sizeof(double));
    w.e2 = calloc(NT * NT * nf, sizeof(double complex));
    idx = calloc((size_t)n, sizeof *idx);
    if (!w.x || !w.xd || !w.xa || !w.g || !w.g2 || !w.e2 || !idx) {
        st = rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory (%d modes)", n);
        goto done;
    }
    for (int a = 0; a < n; a++) idx[a] = find_mode(w.mb, &mb->modes[modes[a]]);
    for (int a = 0; a < n; a++) {
        if (idx[a] < 0) continue;
        double c;
        hb_torus(&w, idx[a], w.mb->modes[idx[a]].omega, -1, 0, &c, NULL);
        gamma[(size_t)a * n + a] = -c;
    }
    for (int a = 0; a < n; a++)
        for (int b = a + 1; b < n; b++) {
            if (idx[a] < 0 || idx[b] < 0) continue;
            double ca, cb;
            hb_torus(&w, idx[a], w.mb->modes[idx[a]].omega, idx[b], w.mb->modes[idx[b]].omega,
                     &ca, &cb);
            gamma[(size_t)a * n + b] = -ca - gamma[(size_t)a * n + a];
            gamma[(size_t)b * n + a] = -cb - gamma[(size_t)b * n + b];
        }
done:
    free(idx);
    free(w.x), free(w.xd), free(w.xa), free(w.g), free(w.g2), free(w.e2);
    rs_volterra_free(w.v);
    reissner_model_free(m3);
    return st;
}

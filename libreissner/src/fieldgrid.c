/* libreissner — internal: modal fields on point sets (fieldgrid.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_integration.h>
#include "fieldgrid.h"
#include "internal.h"

reissner_status rs_grid_init(rs_grid *g, const reissner_modal *mb, int np, const double *X,
                             const double *w, char *err)
{
    memset(g, 0, sizeof *g);
    int kmax = 0;
    for (int j = 0; j < mb->n; j++) {
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
        for (int c = 0; c < 6; c++)
            if (mb->modes[j].coef[c] != 0) g->comp_used[c] = 1;
    }
    g->kmax = kmax;
    g->K1 = (size_t)kmax + 1;
    g->np = np;
    g->twist = mb->beam.twist;
    g->L = mb->beam.L;
    g->X = calloc((size_t)np, sizeof(double));
    g->w = calloc((size_t)np, sizeof(double));
    g->S = calloc(g->K1 * (size_t)np, sizeof(double));
    g->C = calloc(g->K1 * (size_t)np, sizeof(double));
    if (!g->X || !g->w || !g->S || !g->C) {
        rs_grid_free(g);
        return rs_error(err, REISSNER_ENOMEM, "fields: out of memory (%d points)", np);
    }
    if (X) {
        memcpy(g->X, X, (size_t)np * sizeof(double));
        if (w) memcpy(g->w, w, (size_t)np * sizeof(double));
    } else {
        gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc((size_t)np);
        if (!gl) {
            rs_grid_free(g);
            return rs_error(err, REISSNER_ENOMEM, "fields: out of memory (quadrature)");
        }
        for (int p = 0; p < np; p++)
            gsl_integration_glfixed_point(0.0, g->L, (size_t)p, &g->X[p], &g->w[p], gl);
        gsl_integration_glfixed_table_free(gl);
    }
    for (size_t k = 0; k < g->K1; k++)
        for (int p = 0; p < np; p++) {
            double q = (double)k * RS_PI / g->L;
            g->S[k * np + p] = sin(q * g->X[p]);
            g->C[k * np + p] = cos(q * g->X[p]);
        }
    return REISSNER_OK;
}

reissner_status rs_grid_init_load(rs_grid *g, const reissner_modal *mb, double position,
                                  double width, char *err)
{
    int kmax = 0;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
    double L = mb->beam.L, Xe = position * L;
    int nl = width <= 0 ? 1 : 32 + (int)(2.0 * kmax * width);
    double *Xl = calloc((size_t)nl, sizeof(double)), *wl = calloc((size_t)nl, sizeof(double));
    gsl_integration_glfixed_table *t = nl > 1 ? gsl_integration_glfixed_table_alloc((size_t)nl)
                                              : NULL;
    reissner_status st;
    if (!Xl || !wl || (nl > 1 && !t)) {
        st = rs_error(err, REISSNER_ENOMEM, "fields: out of memory (load nodes)");
    } else {
        if (nl == 1) Xl[0] = Xe, wl[0] = 1.0;
        else {
            double W = width * L;
            for (int i = 0; i < nl; i++) {
                double xi, wi;
                gsl_integration_glfixed_point(-0.5 * W, 0.5 * W, (size_t)i, &xi, &wi, t);
                Xl[i] = Xe + xi;
                wl[i] = wi * (1.0 + cos(2.0 * RS_PI * xi / W)) / W;
            }
        }
        st = rs_grid_init(g, mb, nl, Xl, wl, err);
    }
    if (t) gsl_integration_glfixed_table_free(t);
    free(Xl);
    free(wl);
    return st;
}

void rs_grid_free(rs_grid *g)
{
    free(g->X);
    free(g->w);
    free(g->S);
    free(g->C);
    memset(g, 0, sizeof *g);
}

void rs_grid_amp(const rs_grid *g, const reissner_modal *mb, const double *x, double *amp)
{
    memset(amp, 0, 6 * g->K1 * sizeof(double));
    for (int j = 0; j < mb->n; j++) {
        const reissner_mode *m = &mb->modes[j];
        if (x[j] == 0) continue;
        for (int c = 0; c < 6; c++)
            if (m->coef[c] != 0) amp[c * g->K1 + m->k] += m->coef[c] * x[j];
    }
}

void rs_grid_fields(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                    double *fld)
{
    rs_grid_fields_some(g, a0, a1, a2, fld, RS_F_ALL);
}

void rs_grid_fields_some(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                         double *fld, int want)
{
    const size_t np = (size_t)g->np, K1 = g->K1;
    for (int f = 0; f < 5; f++)
        if (want & (1 << f)) memset(fld + (size_t)f * 6 * np, 0, 6 * np * sizeof(double));
    if (!(want & (RS_F_UT))) a1 = NULL;
    if (!(want & (RS_F_UTT))) a2 = NULL;
    const int wu = want & RS_F_U, wdu = want & RS_F_DU, wddu = want & RS_F_DDU;
    for (int c = 0; c < 6; c++) {
        if (!g->comp_used[c]) continue;
        int isc = reissner_component_is_cos(g->twist, c);
        double *u = &fld[(0 * 6 + c) * np], *du = &fld[(1 * 6 + c) * np],
               *ddu = &fld[(2 * 6 + c) * np], *ut = &fld[(3 * 6 + c) * np],
               *utt = &fld[(4 * 6 + c) * np];
        for (size_t k = 0; k < K1; k++) {
            double b0 = a0[c * K1 + k], b1 = a1 ? a1[c * K1 + k] : 0, b2 = a2 ? a2[c * K1 + k] : 0;
            if (b0 == 0 && b1 == 0 && b2 == 0) continue;
            double q = (double)k * RS_PI / g->L;
            const double *T = isc ? &g->C[k * np] : &g->S[k * np]; /* the basis */
            const double *D = isc ? &g->S[k * np] : &g->C[k * np]; /* its derivative's trig */
            double dq = isc ? -q * b0 : q * b0, ddq = -q * q * b0;
            if (wu && b0 != 0)
                for (size_t p = 0; p < np; p++) u[p] += b0 * T[p];
            if (wdu && dq != 0)
                for (size_t p = 0; p < np; p++) du[p] += dq * D[p];
            if (wddu && ddq != 0)
                for (size_t p = 0; p < np; p++) ddu[p] += ddq * T[p];
            if (b1 != 0)
                for (size_t p = 0; p < np; p++) ut[p] += b1 * T[p];
            if (b2 != 0)
                for (size_t p = 0; p < np; p++) utt[p] += b2 * T[p];
        }
    }
}

void rs_grid_project(const rs_grid *g, const double *P, const double *Q, double *Rk)
{
    const size_t np = (size_t)g->np, K1 = g->K1;
    memset(Rk, 0, 6 * K1 * sizeof(double));
    for (int c = 0; c < 6; c++) {
        if (!g->comp_used[c]) continue;
        int isc = reissner_component_is_cos(g->twist, c);
        const double *Pc = &P[c * np], *Qc = Q ? &Q[c * np] : NULL;
        int zp = 1, zq = 1;
        for (size_t p = 0; p < np && zp; p++) zp = Pc[p] == 0.0;
        for (size_t p = 0; Qc && p < np && zq; p++) zq = Qc[p] == 0.0;
        if (zq) Qc = NULL;
        if (zp && zq) continue;
        for (size_t k = 0; k < K1; k++) {
            double q = (double)k * RS_PI / g->L;
            const double *T = isc ? &g->C[k * np] : &g->S[k * np];
            const double *D = isc ? &g->S[k * np] : &g->C[k * np];
            double sp = 0, sq = 0;
            if (!zp)
                for (size_t p = 0; p < np; p++) sp += T[p] * Pc[p];
            if (Qc)
                for (size_t p = 0; p < np; p++) sq += D[p] * Qc[p];
            Rk[c * K1 + k] = sp + (isc ? -q : q) * sq;
        }
    }
}

void rs_grid_modal(const rs_grid *g, const reissner_modal *mb, const double *Rk, double *r)
{
    for (int j = 0; j < mb->n; j++) {
        const reissner_mode *m = &mb->modes[j];
        double a = 0;
        for (int c = 0; c < 6; c++)
            if (m->coef[c] != 0) a += m->coef[c] * Rk[c * g->K1 + m->k];
        r[j] = a;
    }
}

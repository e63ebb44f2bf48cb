/* libreissner — internal: compiled pointwise polynomials of the order-n weak vectors (wpoly.h). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "reissner/jets.h"
#include "wpoly.h"

/* a variable: order m, field f (0 u, 1 u′, 3 u̇, 4 ü), component c */
typedef struct {
    int m, f, c;
} wvar;

/* What is compiled: the weak vectors (rs_wpoly_build) or any other function of the jets. */
typedef struct {
    const reissner_beam *b;
    rs_wpoly_fn fn;
    const void *ctx;
} wsrc;

/* p(values): the order-n coefficients of the 12 rows (P 0..5 and Q 6..11 for the weak vectors)
 * with the variables set. */
static void peval(const wsrc *src, int n, const wvar *v, const int *idx, const double *val,
                  int cnt, double out[12])
{
    const reissner_beam *b = src->b;
    reissner_jetpoint jp;
    memset(&jp, 0, sizeof jp);
    const double lam = b->lambda;
    for (int i = 0; i < cnt; i++) {
        const wvar *x = &v[idx[i]];
        reissner_jet6 *J = x->f == 0 ? &jp.u : x->f == 1 ? &jp.du : x->f == 3 ? &jp.ut : &jp.utt;
        J->c[x->m][x->c] += val[i];
        /* the variable of field 1 is the strain ε1 = u′ + ad_ξ0 u, ad_ξ0 u = (0, λ e1 × a):
         * u′ = ε1 − (0, 0, 0, 0, −λ a3, λ a2) */
        if (x->f == 0 && x->c == 2) jp.du.c[x->m][4] += lam * val[i];
        if (x->f == 0 && x->c == 1) jp.du.c[x->m][5] -= lam * val[i];
    }
    if (src->fn) {
        src->fn(src->ctx, n, &jp, out);
        return;
    }
    reissner_jet6 P, Q;
    reissner_jet_weak_vectors(b, n, &jp, NULL, &P, &Q);
    for (int c = 0; c < 6; c++) {
        out[c] = P.c[n][c];
        out[6 + c] = Q.c[n][c];
    }
}

typedef struct {
    int cap, cnt;
    int *out;
    double *coef;
    int (*fm)[3], (*frow)[3];
} tlist;

static int tl_push(tlist *t, int out, double coef, const wvar *a, const wvar *b, const wvar *c)
{
    if (t->cnt == t->cap) {
        int cap = t->cap ? 2 * t->cap : 64;
        int *o = realloc(t->out, (size_t)cap * sizeof *o);
        if (o) t->out = o;
        double *cf = realloc(t->coef, (size_t)cap * sizeof *cf);
        if (cf) t->coef = cf;
        int(*fm)[3] = realloc(t->fm, (size_t)cap * sizeof *fm);
        if (fm) t->fm = fm;
        int(*fr)[3] = realloc(t->frow, (size_t)cap * sizeof *fr);
        if (fr) t->frow = fr;
        if (!o || !cf || !fm || !fr) return -1;
        t->cap = cap;
    }
    int i = t->cnt++;
    t->out[i] = out;
    t->coef[i] = coef;
    const wvar *f[3] = {a, b, c};
    for (int k = 0; k < 3; k++) {
        t->fm[i][k] = f[k] ? f[k]->m : 0;
        t->frow[i][k] = f[k] ? f[k]->f * 6 + f[k]->c : 0;
    }
    return 0;
}

/* keep coefficient value (per output row) unless it is extraction noise below tol[row] */
static int tl_add(tlist *t, const int outs[6], const double val[12], const double tol[12],
                  const wvar *a, const wvar *b, const wvar *c)
{
    for (int r = 0; r < 12; r++) {
        if (!outs[r % 6]) continue;
        if (!(fabs(val[r]) > tol[r])) continue;
        if (tl_push(t, r, val[r], a, b, c)) return -1;
    }
    return 0;
}

static reissner_status wpoly_build(rs_wpoly *w, const wsrc *src, int n, int comps[4][6],
                                   const int outs[6], char *err);

reissner_status rs_wpoly_build(rs_wpoly *w, const reissner_beam *b, int n, int comps[4][6],
                               const int outs[6], char *err)
{
    const wsrc src = {b, NULL, NULL};
    return wpoly_build(w, &src, n, comps, outs, err);
}

reissner_status rs_wpoly_build_fn(rs_wpoly *w, const reissner_beam *b, int n, int comps[4][6],
                                  const int outs[6], rs_wpoly_fn fn, const void *ctx, char *err)
{
    const wsrc src = {b, fn, ctx};
    return wpoly_build(w, &src, n, comps, outs, err);
}

static reissner_status wpoly_build(rs_wpoly *w, const wsrc *src, int n, int comps[4][6],
                                   const int outs[6], char *err)
{
    memset(w, 0, sizeof *w);
    if (n != 2 && n != 3)
        return rs_error(err, REISSNER_EUNSUP, "wpoly: order %d (accepted: 2, 3)", n);
    w->n = n;
    static const int fields[4] = {0, 1, 3, 4};
    wvar v[2 * 24];
    int nv1 = 0, nv2 = 0;
    for (int m = 1; m < n; m++)
        for (int c = 0; c < 6; c++)
            if (comps[m][c])
                for (int k = 0; k < 4; k++) {
                    v[nv1 + nv2] = (wvar){m, fields[k], c};
                    if (m == 1) nv1++;
                    else nv2++;
                }
    const double tiny = 16.0 * DBL_EPSILON;
    tlist t = {0, 0, NULL, NULL, NULL, NULL};
    double *s1 = calloc((size_t)(nv1 > 0 ? nv1 : 1) * 12, sizeof(double));
    double *s2 = calloc((size_t)(nv1 > 0 ? nv1 * nv1 : 1) * 12, sizeof(double)); /* p(e_i+e_j) */
    double *s2m = calloc((size_t)(nv1 > 0 ? nv1 * nv1 : 1) * 12, sizeof(double)); /* p(−e_i+e_j) */
    if (!s1 || !s2 || !s2m) goto nomem;
    {
        double one[3] = {1, 1, 1}, pm[2] = {-1, 1}, val[12], tol[12];
        for (int i = 0; i < nv1; i++) {
            int id[1] = {i};
            peval(src, n, v, id, one, 1, s1 + 12 * i);
        }
        for (int i = 0; i < nv1; i++)
            for (int j = i + 1; j < nv1; j++) {
                int id[2] = {i, j};
                peval(src, n, v, id, one, 2, s2 + 12 * ((size_t)i * nv1 + j));
                if (n == 3) peval(src, n, v, id, pm, 2, s2m + 12 * ((size_t)i * nv1 + j));
            }
        if (n == 2) {
            for (int i = 0; i < nv1; i++) {
                for (int r = 0; r < 12; r++) tol[r] = 0;
                if (tl_add(&t, outs, s1 + 12 * i, tol, &v[i], &v[i], NULL)) goto nomem;
                for (int j = i + 1; j < nv1; j++) {
                    const double *pij = s2 + 12 * ((size_t)i * nv1 + j);
                    for (int r = 0; r < 12; r++) {
                        val[r] = pij[r] - s1[12 * i + r] - s1[12 * j + r];
                        tol[r] = tiny * (fabs(pij[r]) + fabs(s1[12 * i + r]) + fabs(s1[12 * j + r]));
                    }
                    if (tl_add(&t, outs, val, tol, &v[i], &v[j], NULL)) goto nomem;
                }
            }
        } else {
            /* cubic part in the order-1 variables */
            for (int i = 0; i < nv1; i++) {
                for (int r = 0; r < 12; r++) tol[r] = 0;
                if (tl_add(&t, outs, s1 + 12 * i, tol, &v[i], &v[i], &v[i])) goto nomem;
            }
            for (int i = 0; i < nv1; i++)
                for (int j = i + 1; j < nv1; j++) {
                    const double *pp = s2 + 12 * ((size_t)i * nv1 + j),
                                 *pmn = s2m + 12 * ((size_t)i * nv1 + j), *ai = s1 + 12 * i,
                                 *aj = s1 + 12 * j;
                    double v2[12], t2[12];
                    for (int r = 0; r < 12; r++) {
                        /* p(t e_i + e_j) = a t³ + b t² + c t + d: b = x_i² x_j, c = x_i x_j² */
                        double e = 0.5 * (pp[r] + pmn[r]), o = 0.5 * (pp[r] - pmn[r]);
                        val[r] = e - aj[r];
                        v2[r] = o - ai[r];
                        tol[r] = tiny * (fabs(pp[r]) + fabs(pmn[r]) + fabs(aj[r]));
                        t2[r] = tiny * (fabs(pp[r]) + fabs(pmn[r]) + fabs(ai[r]));
                    }
                    if (tl_add(&t, outs, val, tol, &v[i], &v[i], &v[j])) goto nomem;
                    if (tl_add(&t, outs, v2, t2, &v[i], &v[j], &v[j])) goto nomem;
                }
            for (int i = 0; i < nv1; i++)
                for (int j = i + 1; j < nv1; j++)
                    for (int k = j + 1; k < nv1; k++) {
                        int id[3] = {i, j, k};
                        double p3[12];
                        peval(src, n, v, id, one, 3, p3);
                        const double *pij = s2 + 12 * ((size_t)i * nv1 + j),
                                     *pik = s2 + 12 * ((size_t)i * nv1 + k),
                                     *pjk = s2 + 12 * ((size_t)j * nv1 + k);
                        for (int r = 0; r < 12; r++) {
                            val[r] = p3[r] - pij[r] - pik[r] - pjk[r] + s1[12 * i + r] +
                                     s1[12 * j + r] + s1[12 * k + r];
                            tol[r] = tiny * (fabs(p3[r]) + fabs(pij[r]) + fabs(pik[r]) +
                                             fabs(pjk[r]) + fabs(s1[12 * i + r]) +
                                             fabs(s1[12 * j + r]) + fabs(s1[12 * k + r]));
                        }
                        if (tl_add(&t, outs, val, tol, &v[i], &v[j], &v[k])) goto nomem;
                    }
            /* bilinear part z1 × z2 */
            for (int i = 0; i < nv1; i++)
                for (int l = nv1; l < nv1 + nv2; l++) {
                    int id[2] = {i, l};
                    double p2[12];
                    peval(src, n, v, id, one, 2, p2);
                    for (int r = 0; r < 12; r++) {
                        val[r] = p2[r] - s1[12 * i + r];
                        tol[r] = tiny * (fabs(p2[r]) + fabs(s1[12 * i + r]));
                    }
                    if (tl_add(&t, outs, val, tol, &v[i], &v[l], NULL)) goto nomem;
                }
        }
    }
    free(s1);
    free(s2);
    free(s2m);
    w->nterm = t.cnt;
    w->out = t.out;
    w->coef = t.coef;
    w->fm = t.fm;
    w->frow = t.frow;
    for (int i = 0; i < t.cnt; i++) {
        w->outs[t.out[i]] = 1;
        for (int k = 0; k < 3; k++)
            if (t.fm[i][k] > 0) w->rows[t.fm[i][k]] |= 1ul << t.frow[i][k];
    }
    return REISSNER_OK;
nomem:
    free(s1);
    free(s2);
    free(s2m);
    free(t.out);
    free(t.coef);
    free(t.fm);
    free(t.frow);
    return rs_error(err, REISSNER_ENOMEM, "wpoly: out of memory");
}

void rs_wpoly_free(rs_wpoly *w)
{
    free(w->out);
    free(w->coef);
    free(w->fm);
    free(w->frow);
    memset(w, 0, sizeof *w);
}

void rs_wpoly_eval(const rs_wpoly *w, const double *fld, size_t ld, size_t np, const double *wt,
                   double *PQ)
{
    for (int r = 0; r < 12; r++)
        if (!w->outs[r]) memset(PQ + (size_t)r * np, 0, np * sizeof(double));
    rs_wpoly_eval_some(w, fld, ld, np, wt, PQ);
}

void rs_wpoly_eval_some(const rs_wpoly *w, const double *fld, size_t ld, size_t np,
                        const double *wt, double *PQ)
{
    for (int r = 0; r < 12; r++)
        if (w->outs[r]) memset(PQ + (size_t)r * np, 0, np * sizeof(double));
    for (int t = 0; t < w->nterm; t++) {
        /* PQ and fld never overlap (the callers' separate work arrays): restrict lets the
         * compiler vectorise the point loops */
        double *restrict o = PQ + (size_t)w->out[t] * np;
        const double c = w->coef[t];
        const double *restrict a =
            fld + (size_t)(w->fm[t][0] - 1) * 30 * ld + (size_t)w->frow[t][0] * ld;
        const double *restrict b =
            fld + (size_t)(w->fm[t][1] - 1) * 30 * ld + (size_t)w->frow[t][1] * ld;
        if (w->fm[t][2] == 0) {
            for (size_t p = 0; p < np; p++) o[p] += c * a[p] * b[p];
        } else {
            const double *restrict d =
                fld + (size_t)(w->fm[t][2] - 1) * 30 * ld + (size_t)w->frow[t][2] * ld;
            for (size_t p = 0; p < np; p++) o[p] += c * a[p] * b[p] * d[p];
        }
    }
    for (int r = 0; r < 12; r++)
        if (w->outs[r]) {
            double *o = PQ + (size_t)r * np;
            for (size_t p = 0; p < np; p++) o[p] *= wt[p];
        }
}

void rs_wpoly_strain(double *fld, size_t ld, size_t np, double lambda)
{
    const double *a2 = fld + (size_t)(0 * 6 + 1) * ld, *a3 = fld + (size_t)(0 * 6 + 2) * ld;
    double *e2 = fld + (size_t)(1 * 6 + 4) * ld, *e3 = fld + (size_t)(1 * 6 + 5) * ld;
    for (size_t p = 0; p < np; p++) {
        e2[p] -= lambda * a3[p];
        e3[p] += lambda * a2[p];
    }
}

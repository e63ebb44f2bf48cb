/* libreissner — the output quantities, in one place (reissner/outputs.h, src/outputs.h,
 * MATH §7): their names, the linear coefficient of a mode (order 1), their jet expansion to
 * order N (the Volterra runtime; the order-2 kernel takes its ε² part) and their exact value (the
 * reference solver).  Adding an output: its kind in reissner/outputs.h, its name in
 * reissner_output_parse/_name, its evaluations here (linear, jet, exact; the compiled form
 * follows from the jet), and its tests. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "internal.h"
#include "outputs.h"
#include "wpoly.h"
#include "reissner/se3.h"

/* ---------------------------------------------------------------------------------------------
 * Names
 * ------------------------------------------------------------------------------------------- */

reissner_status reissner_output_parse(const char *name, reissner_output *o, char *err)
{
    reissner_output r;
    const char *p;
    if (!name || !o) return rs_error(err, REISSNER_EINVAL, "listen quantity: NULL argument");
    memset(&r, 0, sizeof r);
    r.position = o->position;
    if (!strncmp(name, "support.", 8) || !strncmp(name, "SUPPORT.", 8)) {
        p = name + 8;
        if ((rs_lower((unsigned char)p[0]) == 'f' || rs_lower((unsigned char)p[0]) == 'm') &&
            p[1] >= '1' && p[1] <= '3' && p[2] == '\0') {
            r.kind = REISSNER_OUT_SUPPORT;
            r.index = (rs_lower((unsigned char)p[0]) == 'm' ? 3 : 0) + (p[1] - '1');
            *o = r;
            return REISSNER_OK;
        }
        return rs_error(err, REISSNER_EINVAL,
                        "unknown listen quantity '%.40s': the support components are f1 f2 f3 "
                        "m1 m2 m3, without .vel/.acc (accepted: " REISSNER_OUTPUT_NAMES ")",
                        name);
    }
    p = name;
    {
        int c = rs_lower((unsigned char)p[0]);
        if (!((c == 'a' || c == 'b' || c == 'x') && p[1] >= '1' && p[1] <= '3'))
            return rs_error(err, REISSNER_EINVAL,
                            "unknown listen quantity '%.40s' (accepted: " REISSNER_OUTPUT_NAMES ")", name);
        if (c == 'x') {
            r.kind = REISSNER_OUT_X;
            r.index = p[1] - '1';
        } else {
            r.kind = REISSNER_OUT_U;
            r.index = (c == 'b' ? 3 : 0) + (p[1] - '1');
        }
    }
    p += 2;
    if (*p == '\0')
        r.deriv = 0;
    else if (rs_eq_nocase(p, ".vel"))
        r.deriv = 1;
    else if (rs_eq_nocase(p, ".acc"))
        r.deriv = 2;
    else if (*p == '.')
        return rs_error(err, REISSNER_EINVAL,
                        "unknown suffix '%.20s' in listen quantity '%.40s' (accepted: .vel, .acc)",
                        p, name);
    else
        return rs_error(err, REISSNER_EINVAL,
                        "unknown listen quantity '%.40s' (accepted: " REISSNER_OUTPUT_NAMES ")", name);
    *o = r;
    return REISSNER_OK;
}

int reissner_output_valid(const reissner_output *o)
{
    switch (o->kind) {
    case REISSNER_OUT_U: return o->index >= 0 && o->index < 6 && o->deriv >= 0 && o->deriv <= 2;
    case REISSNER_OUT_X: return o->index >= 0 && o->index < 3 && o->deriv >= 0 && o->deriv <= 2;
    case REISSNER_OUT_SUPPORT: return o->index >= 0 && o->index < 6 && o->deriv == 0;
    }
    return 0;
}

void reissner_output_name(const reissner_output *o, char *buf, size_t n)
{
    static const char *const sfx[3] = {"", ".vel", ".acc"};
    if (!buf || n == 0) return;
    if (!o || !reissner_output_valid(o)) {
        rs_copy_str(buf, n, "?");
        return;
    }
    switch (o->kind) {
    case REISSNER_OUT_U:
        snprintf(buf, n, "%c%d%s", o->index < 3 ? 'a' : 'b', o->index % 3 + 1, sfx[o->deriv]);
        break;
    case REISSNER_OUT_X: snprintf(buf, n, "x%d%s", o->index + 1, sfx[o->deriv]); break;
    case REISSNER_OUT_SUPPORT:
        snprintf(buf, n, "support.%c%d", o->index < 3 ? 'f' : 'm', o->index % 3 + 1);
        break;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Evaluations
 * ------------------------------------------------------------------------------------------- */

double reissner_mode_output_coef(const reissner_modal *mb, int j, const reissner_output *o)
{
    if (!mb || !o || j < 0 || j >= mb->n) return NAN;
    double phi[6], dphi[6];
    const reissner_beam *b = &mb->beam;
    switch (o->kind) {
    case REISSNER_OUT_U:
        reissner_mode_eval(mb, j, o->position * b->L, phi, NULL, NULL);
        return phi[o->index];
    case REISSNER_OUT_X: /* world displacement V(a) b, linear part b */
        reissner_mode_eval(mb, j, o->position * b->L, phi, NULL, NULL);
        return phi[3 + o->index];
    case REISSNER_OUT_SUPPORT: {
        reissner_mode_eval(mb, j, 0.0, phi, dphi, NULL);
        /* ε1 = (a1', a2', a3', b1', b2' − λ a3, b3' + λ a2)  (D3) */
        double e[6] = {dphi[0], dphi[1], dphi[2], dphi[3], dphi[4] - b->lambda * phi[2],
                       dphi[5] + b->lambda * phi[1]};
        if (o->index >= 3) return b->Sigma[o->index - 3] * e[o->index - 3];
        double f = b->Sigma[3 + o->index] * e[3 + o->index];
        /* + â (N0 e1) = N0 (0, a3, −a2) */
        if (o->index == 1) f += b->N0 * phi[2];
        if (o->index == 2) f -= b->N0 * phi[1];
        return f;
    }
    }
    return 0;
}

void rs_output_jet(const reissner_beam *b, const reissner_output *ou, const reissner_jetpoint *jp,
                   int N, double *yo)
{
    reissner_jet6 A, t, sum, tmp;
    memset(&A, 0, sizeof A);
    for (int k = 1; k <= N; k++)
        for (int c = 0; c < 3; c++) A.c[k][c] = jp->u.c[k][c]; /* (a, 0) */
    if (ou->kind == REISSNER_OUT_X) {
        /* V(a) b = Σ_q â^q b/(q+1)!: t_0 = (0, b), t_q = [A, t_{q−1}]/(q+1) (D3), with its
         * time derivatives by tangent propagation (A, t carried with their rates):
         *   ṫ_q = ([Ȧ, t_{q−1}] + [A, ṫ_{q−1}])/(q+1),
         *   ẗ_q = ([Ä, t_{q−1}] + 2[Ȧ, ṫ_{q−1}] + [A, ẗ_{q−1}])/(q+1) */
        reissner_jet6 Ad, Add, td, tdd, sd, sdd, tmp2;
        memset(&t, 0, sizeof t);
        memset(&Ad, 0, sizeof Ad);
        memset(&Add, 0, sizeof Add);
        memset(&td, 0, sizeof td);
        memset(&tdd, 0, sizeof tdd);
        for (int k = 1; k <= N; k++) {
            for (int c = 3; c < 6; c++) {
                t.c[k][c] = jp->u.c[k][c];
                td.c[k][c] = jp->ut.c[k][c];
                tdd.c[k][c] = jp->utt.c[k][c];
            }
            for (int c = 0; c < 3; c++) Ad.c[k][c] = jp->ut.c[k][c], Add.c[k][c] = jp->utt.c[k][c];
        }
        sum = t, sd = td, sdd = tdd;
        for (int q = 1; q < N; q++) {
            reissner_jet6 nt, ntd, ntdd;
            const double w = 1.0 / (q + 1);
            reissner_jet6_bracket(N, &A, &t, &nt);
            if (ou->deriv >= 1) {
                reissner_jet6_bracket(N, &Ad, &t, &ntd);
                reissner_jet6_bracket(N, &A, &td, &tmp);
                reissner_jet6_add(N, &ntd, &tmp, &ntd);
            }
            if (ou->deriv >= 2) {
                reissner_jet6_bracket(N, &Add, &t, &ntdd);
                reissner_jet6_bracket(N, &Ad, &td, &tmp);
                reissner_jet6_axpy(N, 2.0, &tmp, &ntdd);
                reissner_jet6_bracket(N, &A, &tdd, &tmp2);
                reissner_jet6_add(N, &ntdd, &tmp2, &ntdd);
            }
            reissner_jet6_scale(N, w, &nt, &t);
            reissner_jet6_add(N, &sum, &t, &sum);
            if (ou->deriv >= 1) {
                reissner_jet6_scale(N, w, &ntd, &td);
                reissner_jet6_add(N, &sd, &td, &sd);
            }
            if (ou->deriv >= 2) {
                reissner_jet6_scale(N, w, &ntdd, &tdd);
                reissner_jet6_add(N, &sdd, &tdd, &sdd);
            }
        }
        const reissner_jet6 *res = ou->deriv == 0 ? &sum : ou->deriv == 1 ? &sd : &sdd;
        for (int k = 1; k <= N; k++) yo[k - 1] = res->c[k][3 + ou->index];
        return;
    }
    /* support: R(0) Λ(0) − Λ0, Λ = Λ0 + Σ dexp_{-u} ε1, ε1 = u′ + [ξ0, u] (D3) */
    reissner_jet6 xi0, e1, de, lam, rot;
    memset(&xi0, 0, sizeof xi0);
    xi0.c[0][3] = b->lambda;
    reissner_jet6_bracket(N, &xi0, &jp->u, &e1);
    reissner_jet6_add(N, &e1, &jp->du, &e1);
    reissner_jet6_dexp_neg(N, &jp->u, &e1, &de);
    memset(&lam, 0, sizeof lam);
    for (int k = 1; k <= N; k++)
        for (int c = 0; c < 6; c++) lam.c[k][c] = b->Sigma[c] * de.c[k][c];
    lam.c[0][3] = b->N0;
    /* R v = Σ â^k v/k! for the force (v = n) or the moment (v = m): as translation parts */
    int mom = ou->index >= 3;
    memset(&t, 0, sizeof t);
    for (int k = 0; k <= N; k++)
        for (int c = 0; c < 3; c++) t.c[k][3 + c] = lam.c[k][(mom ? 0 : 3) + c];
    rot = t;
    for (int q = 1; q <= N; q++) {
        reissner_jet6_bracket(N, &A, &t, &tmp);
        reissner_jet6_scale(N, 1.0 / q, &tmp, &t);
        reissner_jet6_add(N, &rot, &t, &rot);
    }
    for (int k = 1; k <= N; k++) yo[k - 1] = rot.c[k][3 + ou->index % 3];
}

double rs_output_exact(const reissner_beam *b, const reissner_output *o, double X,
                       const reissner_point *p)
{
    switch (o->kind) {
    case REISSNER_OUT_U:
        return o->deriv == 0 ? p->u[o->index] : o->deriv == 1 ? p->ut[o->index] : p->utt[o->index];
    case REISSNER_OUT_X: {
        double x[3], R[9];
        reissner_exact_centroid(b, X, p->u, x, R);
        if (o->deriv == 0) return o->index == 0 ? x[0] - b->lambda * X : x[o->index];
        reissner_fields f;
        reissner_exact_fields(b, p, NULL, &f);
        double v[3];
        if (o->deriv == 1) memcpy(v, f.T + 3, sizeof v);
        else { /* d/dt (R T_v) = R (T_a × T_v + Ṫ_v) */
            const double *w = f.T, *tv = f.T + 3;
            v[0] = w[1] * tv[2] - w[2] * tv[1] + f.Tdot[3];
            v[1] = w[2] * tv[0] - w[0] * tv[2] + f.Tdot[4];
            v[2] = w[0] * tv[1] - w[1] * tv[0] + f.Tdot[5];
        }
        return R[3 * o->index] * v[0] + R[3 * o->index + 1] * v[1] + R[3 * o->index + 2] * v[2];
    }
    case REISSNER_OUT_SUPPORT: {
        reissner_fields f;
        double R[9];
        reissner_exact_fields(b, p, NULL, &f);
        reissner_so3_exp(p->u, R);
        int off = o->index < 3 ? 3 : 0, i = o->index % 3;
        double val = R[3 * i] * f.Lam[off] + R[3 * i + 1] * f.Lam[off + 1] +
                     R[3 * i + 2] * f.Lam[off + 2];
        if (o->index == 0) val -= b->N0;
        return val;
    }
    }
    return 0;
}

typedef struct {
    const reissner_beam *b;
    const reissner_output *o;
} ojet_ctx;

/* rs_wpoly_fn: the order-n coefficient of the output's jet expansion, in row 0 */
static void ojet_fn(const void *ctx, int n, const reissner_jetpoint *jp, double out[12])
{
    const ojet_ctx *c = ctx;
    double y[4] = {0, 0, 0, 0};
    rs_output_jet(c->b, c->o, jp, n, y);
    for (int r = 0; r < 12; r++) out[r] = 0;
    out[0] = y[n - 1];
}

reissner_status rs_output_compile(rs_wpoly *w, const reissner_beam *b, const reissner_output *o,
                                  int n, int comps[4][6], char *err)
{
    static const int row0[6] = {1, 0, 0, 0, 0, 0};
    const ojet_ctx ctx = {b, o};
    return rs_wpoly_build_fn(w, b, n, comps, row0, ojet_fn, &ctx, err);
}

/* libreissner — the order-2 Volterra kernel in the frequency domain (see reissner/kernel.h).
 * Built on its own code path (mode tables from reissner_mode_eval, its own quadrature), like the
 * prediction of tests/test_kernel.c, so that it can check the time-domain runtime. */
#include "reissner/kernel.h"
#include <complex.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "outputs.h"
#include "reissner/jets.h"

typedef struct {
    double f;                /* frequency of the cached fields, NAN = empty */
    double complex *u, *du;  /* np × 6 each */
    double complex *uo, *duo;/* 6 each: at the output point */
} kfield;

struct reissner_kernel {
    const reissner_model *m;
    const reissner_modal *mb;
    reissner_output out;
    int o, n, np, nq;       /* nodes: nq quadrature nodes, then the load nodes */
    double *X, *w;
    int *act, nact;         /* modes driven at order 1 (p_j ≠ 0) */
    int *obs, nobs;         /* modes read by the output (c_oj ≠ 0) */
    double *pj, *cj;        /* projection and output coefficient, per mode */
    double *tact;           /* [p][a][12]: φ, φ′ of the active modes at node p */
    double *tobs;           /* [p][b][12]: φ, φ′ of the observed modes */
    double *tout;           /* [a][12] at the output point */
    double complex *P, *Q;  /* np × 6 pointwise bilinear vectors */
    kfield cache[2];
    int next;
    int vanishes;           /* 1: the output's family is not reached at order 2 (parity) */
};

void reissner_kernel_free(reissner_kernel *k)
{
    if (!k) return;
    free(k->X), free(k->w), free(k->act), free(k->obs), free(k->pj), free(k->cj);
    free(k->tact), free(k->tobs), free(k->tout), free(k->P), free(k->Q);
    for (int i = 0; i < 2; i++) free(k->cache[i].u), free(k->cache[i].du), free(k->cache[i].uo);
    free(k);
}

reissner_status reissner_kernel_create(const reissner_model *m, int output, reissner_kernel **out,
                                       char *err)
{
    if (!out) return rs_error(err, REISSNER_EINVAL, "reissner_kernel_create: out is NULL");
    *out = NULL;
    if (!m) return rs_error(err, REISSNER_EINVAL, "reissner_kernel_create: model is NULL");
    const reissner_scene *s = reissner_model_scene(m);
    if (output < 0 || output >= reissner_model_n_outputs(m))
        return rs_error(err, REISSNER_EINVAL,
                        "reissner_kernel_create: output = %d out of range (accepted: 0 .. %d)",
                        output, reissner_model_n_outputs(m) - 1);
    if (s->order < 2)
        return rs_error(err, REISSNER_EUNSUP,
                        "reissner_kernel_create: synth.order = %d: the order-2 kernel needs the "
                        "mode set of a model planned at synth.order >= 2 (set synth.order = 2)",
                        s->order);
    if (s->engine != REISSNER_ENGINE_VOLTERRA)
        return rs_error(err, REISSNER_EUNSUP,
                        "reissner_kernel_create: synth.engine = reference (accepted: volterra)");
    const reissner_modal *mb = reissner_model_modal(m);
    reissner_kernel *k = calloc(1, sizeof *k);
    if (!k) return rs_error(err, REISSNER_ENOMEM, "kernel: out of memory");
    k->m = m;
    k->mb = mb;
    k->o = output;
    k->out = s->outputs[output];
    k->n = mb->n;
    /* the order-2 integrand is a trigonometric polynomial of wavenumber ≤ D = 2 K1 + K2 (two
     * order-1 fields of wavenumber ≤ K1 times an observed mode of wavenumber ≤ K2): the rule
     * πD/4 + 9 D^{1/3} of the reference solver integrates it to rounding */
    int kmax = 1, k1 = 0, k2 = 0;
    for (int j = 0; j < mb->n; j++) {
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
        if (reissner_model_projection(m, j) != 0 && mb->modes[j].k > k1) k1 = mb->modes[j].k;
        if (reissner_model_output_coef(m, output, j) != 0 && mb->modes[j].k > k2) k2 = mb->modes[j].k;
    }
    double Pd = fmax(2.0 * k1 + k2, 8.0);
    k->nq = (int)ceil(RS_PI * Pd / 4 + 9 * cbrt(Pd));
    int nl = s->excite_width > 0 ? 32 + (int)(2.0 * kmax * s->excite_width) : 1;
    k->np = k->nq + nl;
    const int n = mb->n, np = k->np;
    k->X = malloc((size_t)np * sizeof(double));
    k->w = malloc((size_t)np * sizeof(double));
    k->act = malloc((size_t)n * sizeof(int));
    k->obs = malloc((size_t)n * sizeof(int));
    k->pj = malloc((size_t)n * sizeof(double));
    k->cj = malloc((size_t)n * sizeof(double));
    k->P = malloc((size_t)np * 6 * sizeof(double complex));
    k->Q = malloc((size_t)np * 6 * sizeof(double complex));
    if (!k->X || !k->w || !k->act || !k->obs || !k->pj || !k->cj || !k->P || !k->Q) goto oom;
    gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc((size_t)k->nq);
    if (!gl) goto oom;
    for (int p = 0; p < k->nq; p++)
        gsl_integration_glfixed_point(0, mb->beam.L, (size_t)p, &k->X[p], &k->w[p], gl);
    gsl_integration_glfixed_table_free(gl);
    double Xe = s->excite_position * mb->beam.L;
    if (nl == 1) {
        k->X[k->nq] = Xe, k->w[k->nq] = 1.0;
    } else {
        double W = s->excite_width * mb->beam.L;
        gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc((size_t)nl);
        if (!t) goto oom;
        for (int i = 0; i < nl; i++) {
            double xi, wi;
            gsl_integration_glfixed_point(-0.5 * W, 0.5 * W, (size_t)i, &xi, &wi, t);
            k->X[k->nq + i] = Xe + xi;
            k->w[k->nq + i] = wi * (1.0 + cos(2.0 * RS_PI * xi / W)) / W;
        }
        gsl_integration_glfixed_table_free(t);
    }
    /* parity: order 2 reaches the classes p_a XOR p_b of the input families a, b; the output
     * reads one family (u and x components, wrench components as the loads of modal.h) */
    {
        const unsigned reach =
            reissner_parity_classes(reissner_input_families(s->load_type, s->excite_direction), 2);
        reissner_family fo;
        const double e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        int ix = k->out.index;
        if (k->out.kind == REISSNER_OUT_U) fo = reissner_component_family(ix);
        else if (k->out.kind == REISSNER_OUT_X) fo = reissner_component_family(3 + ix);
        else { /* a force (f1 f2 f3) or moment (m1 m2 m3) component has the parity of that load */
            unsigned fm = reissner_input_families(ix < 3 ? REISSNER_LOAD_FORCE : REISSNER_LOAD_TORQUE, e[ix % 3]);
            fo = REISSNER_FAM_AXIAL;
            for (int f = 0; f < REISSNER_NFAM; f++)
                if (fm & (1u << f)) fo = (reissner_family)f;
        }
        k->vanishes = !(reach & (1u << reissner_family_parity(fo)));
    }
    for (int j = 0; j < n; j++) {
        k->pj[j] = reissner_model_projection(m, j);
        k->cj[j] = reissner_model_output_coef(m, output, j);
        if (k->pj[j] != 0) k->act[k->nact++] = j;
        if (k->cj[j] != 0) k->obs[k->nobs++] = j;
    }
    k->tact = malloc(((size_t)np * k->nact + 1) * 12 * sizeof(double));
    k->tobs = malloc(((size_t)np * k->nobs + 1) * 12 * sizeof(double));
    k->tout = malloc(((size_t)k->nact + 1) * 12 * sizeof(double));
    if (!k->tact || !k->tobs || !k->tout) goto oom;
    double Xo = k->out.kind == REISSNER_OUT_SUPPORT ? 0.0 : k->out.position * mb->beam.L;
    for (int a = 0; a < k->nact; a++)
        reissner_mode_eval(mb, k->act[a], Xo, k->tout + (size_t)a * 12, k->tout + (size_t)a * 12 + 6,
                           NULL);
    for (int p = 0; p < np; p++) {
        for (int a = 0; a < k->nact; a++) {
            double *t = k->tact + ((size_t)p * k->nact + a) * 12;
            reissner_mode_eval(mb, k->act[a], k->X[p], t, t + 6, NULL);
        }
        for (int b = 0; b < k->nobs; b++) {
            double *t = k->tobs + ((size_t)p * k->nobs + b) * 12;
            reissner_mode_eval(mb, k->obs[b], k->X[p], t, t + 6, NULL);
        }
    }
    for (int i = 0; i < 2; i++) {
        k->cache[i].f = NAN;
        k->cache[i].u = malloc((size_t)np * 6 * sizeof(double complex));
        k->cache[i].du = malloc((size_t)np * 6 * sizeof(double complex));
        k->cache[i].uo = malloc(12 * sizeof(double complex));
        if (!k->cache[i].u || !k->cache[i].du || !k->cache[i].uo) goto oom;
        k->cache[i].duo = k->cache[i].uo + 6;
    }
    *out = k;
    return REISSNER_OK;
oom:
    reissner_kernel_free(k);
    return rs_error(err, REISSNER_ENOMEM, "kernel: out of memory");
}

/* The order-1 fields for frequency f (cached). */
static const kfield *fields(reissner_kernel *k, double f, const kfield *keep)
{
    for (int i = 0; i < 2; i++)
        if (k->cache[i].f == f) return &k->cache[i];
    kfield *c = &k->cache[k->next];
    if (c == keep) c = &k->cache[k->next ^ 1];
    k->next = (int)(c - k->cache) ^ 1;
    const reissner_modal *mb = k->mb;
    const double complex s = I * 2 * RS_PI * f;
    double complex *U = malloc(((size_t)k->nact + 1) * sizeof *U);
    if (!U) return NULL;
    for (int a = 0; a < k->nact; a++) {
        const reissner_mode *md = &mb->modes[k->act[a]];
        U[a] = k->pj[k->act[a]] / (s * s + 2 * md->sigma * s + md->omega * md->omega);
    }
    for (int p = 0; p < k->np; p++) {
        double complex u[6] = {0}, du[6] = {0};
        const double *t = k->tact + (size_t)p * k->nact * 12;
        for (int a = 0; a < k->nact; a++, t += 12)
            for (int q = 0; q < 6; q++) u[q] += U[a] * t[q], du[q] += U[a] * t[6 + q];
        memcpy(c->u + (size_t)p * 6, u, sizeof u);
        memcpy(c->du + (size_t)p * 6, du, sizeof du);
    }
    for (int q = 0; q < 12; q++) c->uo[q] = 0;
    for (int a = 0; a < k->nact; a++)
        for (int q = 0; q < 12; q++) c->uo[q] += U[a] * k->tout[(size_t)a * 12 + q];
    free(U);
    c->f = f;
    return c;
}

/* Real quadratic parts at one node: the ε² coefficients of P, Q for order-1 data x (u, u′, u̇,
 * ü, 6 each) and load scale F (load nodes only). */
static void quad_node(const reissner_kernel *k, int load, const double *x, double F, double *P2,
                      double *Q2)
{
    const reissner_scene *s = reissner_model_scene(k->m);
    reissner_jetpoint jp;
    memset(&jp, 0, sizeof jp);
    for (int q = 0; q < 6; q++) {
        jp.u.c[1][q] = x[q];
        jp.du.c[1][q] = x[6 + q];
        jp.ut.c[1][q] = x[12 + q];
        jp.utt.c[1][q] = x[18 + q];
    }
    reissner_jet6 P, Q;
    if (!load) {
        reissner_jet_weak_vectors(&k->mb->beam, 2, &jp, NULL, &P, &Q);
        for (int q = 0; q < 6; q++) P2[q] = P.c[2][q], Q2[q] = Q.c[2][q];
        return;
    }
    /* the load's own order-2 term: P = −dexp_{-u}ᵀ W, Q = 0 (weak form, D5) */
    reissner_jetload ld;
    memset(&ld, 0, sizeof ld);
    ld.follower = s->load_frame == REISSNER_LOAD_FOLLOWER;
    for (int q = 0; q < 3; q++) {
        if (s->load_type == REISSNER_LOAD_FORCE) ld.f[q] = F * s->excite_direction[q];
        else ld.tau[q] = F * s->excite_direction[q];
    }
    reissner_jet6 W;
    reissner_jet_load_wrench(2, &jp.u, &ld, &W);
    reissner_jet6_dexp_neg_T(2, &jp.u, &W, &P);
    for (int q = 0; q < 6; q++) P2[q] = -P.c[2][q], Q2[q] = 0;
}

/* The ε² coefficient of output o for order-1 data u, u′ at the output point (order-2 field 0):
 * the order-2 part of the output's jet expansion (outputs.c). */
static double quad_output(const reissner_kernel *k, const double *u, const double *du)
{
    const reissner_output *ou = &k->out;
    if (ou->kind == REISSNER_OUT_U) return 0.0;
    reissner_jetpoint jp;
    memset(&jp, 0, sizeof jp);
    for (int c = 0; c < 6; c++) jp.u.c[1][c] = u[c], jp.du.c[1][c] = du[c];
    double y[2];
    rs_output_jet(&k->mb->beam, ou, &jp, 2, y);
    return y[1];
}

reissner_status reissner_kernel_h2(reissner_kernel *k, double f1, double f2, double *re,
                                   double *im, char *err)
{
    if (!k || !re || !im)
        return rs_error(err, REISSNER_EINVAL, "reissner_kernel_h2: %s is NULL",
                        !k ? "kernel" : !re ? "re" : "im");
    if (!isfinite(f1) || !isfinite(f2))
        return rs_error(err, REISSNER_EINVAL,
                        "reissner_kernel_h2: f1 = %g, f2 = %g Hz (accepted: finite)", f1, f2);
    if (k->vanishes) {
        *re = *im = 0.0;
        return REISSNER_OK;
    }
    const kfield *A = fields(k, f1, NULL);
    const kfield *Bf = A ? fields(k, f2, A) : NULL;
    if (!A || !Bf) return rs_error(err, REISSNER_ENOMEM, "kernel: out of memory");
    const double complex s1 = I * 2 * RS_PI * f1, s2 = I * 2 * RS_PI * f2, S = s1 + s2;
    /* pointwise complex bilinear vectors */
    for (int p = 0; p < k->np; p++) {
        int load = p >= k->nq;
        double complex za[24], zb[24];
        for (int q = 0; q < 6; q++) {
            double complex ua = A->u[(size_t)p * 6 + q], ub = Bf->u[(size_t)p * 6 + q];
            za[q] = ua, za[6 + q] = A->du[(size_t)p * 6 + q], za[12 + q] = s1 * ua, za[18 + q] = s1 * s1 * ua;
            zb[q] = ub, zb[6 + q] = Bf->du[(size_t)p * 6 + q], zb[12 + q] = s2 * ub, zb[18 + q] = s2 * s2 * ub;
        }
        double complex Pc[6] = {0}, Qc[6] = {0};
        /* B(za, zb) = B(ar, br) − B(ai, bi) + i [B(ar, bi) + B(ai, br)],
         * B(x, y) = [Q(x + y) − Q(x − y)]/4; unit complex input amplitudes (F = 1 each) */
        for (int part = 0; part < 4; part++) {
            int ia = part & 1, ib = part >> 1;
            double x[24], y[24], xp[24], xm[24], Pp[6], Qp[6], Pm[6], Qm[6];
            for (int q = 0; q < 24; q++) {
                x[q] = ia ? cimag(za[q]) : creal(za[q]);
                y[q] = ib ? cimag(zb[q]) : creal(zb[q]);
                xp[q] = x[q] + y[q], xm[q] = x[q] - y[q];
            }
            double Fx = ia ? 0.0 : 1.0, Fy = ib ? 0.0 : 1.0;
            quad_node(k, load, xp, Fx + Fy, Pp, Qp);
            quad_node(k, load, xm, Fx - Fy, Pm, Qm);
            double complex wgt = part == 0 ? 1.0 : part == 3 ? -1.0 : I;
            for (int q = 0; q < 6; q++) {
                Pc[q] += wgt * 0.25 * (Pp[q] - Pm[q]);
                Qc[q] += wgt * 0.25 * (Qp[q] - Qm[q]);
            }
        }
        for (int q = 0; q < 6; q++) {
            k->P[(size_t)p * 6 + q] = k->w[p] * Pc[q];
            k->Q[(size_t)p * 6 + q] = k->w[p] * Qc[q];
        }
    }
    /* project onto the observed modes and apply H1(s1 + s2) */
    double complex Y = 0;
    for (int b = 0; b < k->nobs; b++) {
        const int j = k->obs[b];
        const reissner_mode *md = &k->mb->modes[j];
        double complex G = 0;
        for (int p = 0; p < k->np; p++) {
            const double *t = k->tobs + ((size_t)p * k->nobs + b) * 12;
            const double complex *P = k->P + (size_t)p * 6, *Q = k->Q + (size_t)p * 6;
            for (int q = 0; q < 6; q++) G += t[q] * P[q] + t[6 + q] * Q[q];
        }
        Y += k->cj[j] * (-G) / (S * S + 2 * md->sigma * S + md->omega * md->omega);
    }
    /* the output's own quadratic term */
    if (k->out.kind != REISSNER_OUT_U) {
        double complex Bo = 0;
        for (int part = 0; part < 4; part++) {
            int ia = part & 1, ib = part >> 1;
            double xp[12], xm[12];
            for (int q = 0; q < 12; q++) {
                double x = ia ? cimag(A->uo[q]) : creal(A->uo[q]);
                double y = ib ? cimag(Bf->uo[q]) : creal(Bf->uo[q]);
                xp[q] = x + y, xm[q] = x - y;
            }
            double v = 0.25 * (quad_output(k, xp, xp + 6) - quad_output(k, xm, xm + 6));
            Bo += (part == 0 ? 1.0 : part == 3 ? -1.0 : I) * v;
        }
        Y += Bo;
    }
    for (int d = 0; d < k->out.deriv; d++) Y *= S;
    *re = creal(Y);
    *im = cimag(Y);
    return REISSNER_OK;
}

int reissner_kernel_vanishes(const reissner_kernel *k) { return k ? k->vanishes : 0; }

reissner_status reissner_kernel_h2_once(const reissner_model *m, int output, double f1, double f2,
                                        double *re, double *im, char *err)
{
    reissner_kernel *k;
    reissner_status st = reissner_kernel_create(m, output, &k, err);
    if (st) return st;
    st = reissner_kernel_h2(k, f1, f2, re, im, err);
    reissner_kernel_free(k);
    return st;
}

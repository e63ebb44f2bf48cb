/* libreissner — the Volterra runtime, orders 1..N sample by sample (DESIGN §5, §6).
 *
 * Every order n obeys the same modal resonators, η̈_n + 2σ η̇_n + ω² η_n = g_n (D8), with
 *   g_1 = p F,   g_n,j = −∫ (φ_j·P_n + φ_j′·Q_n) dX − (load term),   n ≥ 2,            (D11)
 * P_n, Q_n the order-n Taylor coefficients of the weak vectors (jets.h) evaluated with the
 * order-n inputs zeroed ("u_n := 0") and orders 1..n−1 from the resonator states, at the
 * internal rate M·fs.  Explicit: order n at t_{k+1} uses orders < n already advanced to t_{k+1};
 * the internal sources are held by the scene's synth.hold (FOH: linear between the step's start
 * and end values).  Quasi-static modes (above the cutoff): η = g/ω², rates 0 (residual
 * flexibility, §6).  Outputs are jet-expanded (u components linear; world displacement V(a) b
 * and support wrench R(0) Λ(0) − Λ0 to order N) and decimated per order by the linear-phase
 * decimator.  Evaluation strategy: Gauss–Legendre quadrature (any twist BC). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fieldgrid.h"
#include "internal.h"
#include "reissner/decimator.h"
#include "reissner/jets.h"
#include "reissner/resonator.h"
#include "vruntime.h"

struct rs_volterra {
    const reissner_model *m;
    const reissner_modal *mb;
    const reissner_scene *sc;
    reissner_beam beam;
    int N, M, n, n_out;
    double fsi, hi;
    reissner_resonator *res1, *resn; /* per mode at hi: input hold (order 1), synth hold */
    double *proj;
    double *x, *v, *acc, *gs;       /* N × n: states, accelerations, source at step start */
    rs_grid grid, lgrid, ogrid;     /* quadrature, load nodes, output points */
    size_t K1;
    double *amp;                    /* 3 × 6 × K1 work */
    double *fld, *lfld, *ofld;      /* N × 5×6×np, N × 5×6×nl, N × 5×6×n_out */
    double *PQ, *Rk, *r;
    double *ybuf, *ydec;            /* n_out × N internal-rate outputs, decimated */
    double *outc;                   /* n_out × n linear output coefficients (U outputs) */
    reissner_decimator *dec;
    double fprev;
    reissner_jetload unit;
    double enorm[4], eleak; /* leaky averages of the modal energy norm per order, and the pole */
};

reissner_status rs_volterra_check(const reissner_scene *s, char *err)
{
    if (s->order > 3)
        return rs_error(err, REISSNER_EUNSUP, "synth.order = %d is out of range (accepted: 1 to 3)",
                        s->order);
    if (s->strategy == REISSNER_STRATEGY_FFT || s->strategy == REISSNER_STRATEGY_TENSOR)
        return rs_error(err, REISSNER_EUNSUP,
                        "synth.strategy = %s is not available yet (accepted: auto, quadrature)",
                        s->strategy == REISSNER_STRATEGY_FFT ? "fft" : "tensor");
    for (int o = 0; o < s->n_outputs; o++)
        if (s->order > 1 && s->outputs[o].kind == REISSNER_OUT_X && s->outputs[o].deriv > 0) {
            char name[32];
            reissner_output_name(&s->outputs[o], name, sizeof name);
            return rs_error(err, REISSNER_EUNSUP,
                            "listen.quantity = %s is not available at synth.order >= 2 yet "
                            "(accepted: x1..x3, u components with rates, support.*)",
                            name);
        }
    return REISSNER_OK;
}

void rs_volterra_free(rs_volterra *v)
{
    if (!v) return;
    rs_grid_free(&v->grid);
    rs_grid_free(&v->lgrid);
    rs_grid_free(&v->ogrid);
    reissner_decimator_free(v->dec);
    void *p[] = {v->res1, v->resn, v->proj, v->x,  v->v,  v->acc,  v->gs,   v->amp, v->fld,
                 v->lfld, v->ofld, v->PQ,   v->Rk, v->r,  v->ybuf, v->ydec, v->outc};
    for (size_t i = 0; i < sizeof p / sizeof p[0]; i++) free(p[i]);
    free(v);
}

void rs_volterra_reset(rs_volterra *v)
{
    size_t nn = (size_t)v->N * v->n;
    memset(v->x, 0, nn * sizeof(double));
    memset(v->v, 0, nn * sizeof(double));
    memset(v->acc, 0, nn * sizeof(double));
    memset(v->gs, 0, nn * sizeof(double));
    reissner_decimator_reset(v->dec);
    v->fprev = 0;
    memset(v->enorm, 0, sizeof v->enorm);
}

double rs_volterra_rho31(const rs_volterra *v)
{
    if (v->N < 3 || !(v->enorm[1] > 0)) return 0.0;
    return sqrt(v->enorm[3] / v->enorm[1]);
}

int rs_volterra_latency(const rs_volterra *v) { return reissner_decimator_delay(v->dec); }

void rs_volterra_order1(const rs_volterra *v, const double **x, const double **xd)
{
    *x = v->x;
    *xd = v->v;
}

void rs_volterra_set_order1(rs_volterra *v, const double *x, const double *xd)
{
    size_t nn = (size_t)v->N * v->n;
    memset(v->x, 0, nn * sizeof(double));
    memset(v->v, 0, nn * sizeof(double));
    memset(v->acc, 0, nn * sizeof(double));
    memset(v->gs, 0, nn * sizeof(double));
    for (int j = 0; j < v->n; j++) {
        const reissner_mode *md = &v->mb->modes[j];
        if (!md->dynamic) continue;
        v->x[j] = x[j];
        v->v[j] = xd[j];
        v->acc[j] = -2.0 * md->sigma * xd[j] - md->omega * md->omega * x[j];
    }
}

reissner_status rs_volterra_create(const reissner_model *m, rs_volterra **out, char *err)
{
    reissner_status st;
    *out = NULL;
    rs_volterra *v = calloc(1, sizeof *v);
    if (!v) return rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
    v->m = m;
    v->mb = reissner_model_modal(m);
    v->sc = reissner_model_scene(m);
    v->beam = v->mb->beam;
    const reissner_scene *s = v->sc;
    v->N = s->order;
    v->M = s->oversample > 0 ? s->oversample : s->order;
    v->n = v->mb->n;
    v->n_out = s->n_outputs;
    v->fsi = s->sample_rate * v->M;
    v->hi = 1.0 / v->fsi;
    const int n = v->n, N = v->N;
    int kmax = 0, K = v->mb->set.K;
    for (int j = 0; j < n; j++)
        if (v->mb->modes[j].k > kmax) kmax = v->mb->modes[j].k;
    /* quadrature: factors of an order-n source reach n K, the test function kmax (§6) */
    double P = N * (K > 0 ? K : 1) + kmax;
    int np = (int)ceil(RS_PI * P / 4.0 + 9.0 * cbrt(P));
    if (np < 16) np = 16;
    if ((st = rs_grid_init(&v->grid, v->mb, np, NULL, NULL, err))) goto fail;
    v->K1 = v->grid.K1;
    if ((st = rs_grid_init_load(&v->lgrid, v->mb, s->excite_position, s->excite_width, err)))
        goto fail;
    {
        double L = v->beam.L;
        double Xo[REISSNER_MAX_OUTPUTS];
        for (int o = 0; o < v->n_out; o++)
            Xo[o] = s->outputs[o].kind == REISSNER_OUT_SUPPORT ? 0.0 : s->outputs[o].position * L;
        if ((st = rs_grid_init(&v->ogrid, v->mb, v->n_out > 0 ? v->n_out : 1, Xo, NULL, err)))
            goto fail;
    }
    size_t nn = (size_t)N * n, npz = (size_t)v->grid.np, nlz = (size_t)v->lgrid.np;
    v->res1 = calloc((size_t)n, sizeof *v->res1);
    v->resn = calloc((size_t)n, sizeof *v->resn);
    v->proj = calloc((size_t)n, sizeof(double));
    v->x = calloc(nn, sizeof(double));
    v->v = calloc(nn, sizeof(double));
    v->acc = calloc(nn, sizeof(double));
    v->gs = calloc(nn, sizeof(double));
    v->amp = calloc(3 * 6 * v->K1, sizeof(double));
    v->fld = calloc((size_t)N * 30 * npz, sizeof(double));
    v->lfld = calloc((size_t)N * 30 * nlz, sizeof(double));
    v->ofld = calloc((size_t)N * 30 * (size_t)v->ogrid.np, sizeof(double));
    v->PQ = calloc(12 * (npz > nlz ? npz : nlz), sizeof(double));
    v->Rk = calloc(6 * v->K1, sizeof(double));
    v->r = calloc((size_t)n, sizeof(double));
    v->ybuf = calloc((size_t)(v->n_out + 1) * N, sizeof(double));
    v->ydec = calloc((size_t)(v->n_out + 1) * N, sizeof(double));
    v->outc = calloc((size_t)(v->n_out + 1) * n, sizeof(double));
    if (!v->res1 || !v->resn || !v->proj || !v->x || !v->v || !v->acc || !v->gs || !v->amp ||
        !v->fld || !v->lfld || !v->ofld || !v->PQ || !v->Rk || !v->r || !v->ybuf || !v->ydec ||
        !v->outc) {
        st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory (%d modes, %d points)", n, np);
        goto fail;
    }
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &v->mb->modes[j];
        v->proj[j] = reissner_model_projection(m, j);
        for (int o = 0; o < v->n_out; o++) v->outc[(size_t)o * n + j] = reissner_model_output_coef(m, o, j);
        if (!md->dynamic) continue;
        if ((st = reissner_resonator_design(md->omega, md->sigma, v->hi, s->excite_hold,
                                            &v->res1[j], err)) ||
            (st = reissner_resonator_design(md->omega, md->sigma, v->hi, s->synth_hold,
                                            &v->resn[j], err)))
            goto fail;
    }
    double cut = reissner_model_cutoff(m), pass = fmin(cut, 0.45 * s->sample_rate);
    if ((st = reissner_decimator_create(v->M, (v->n_out > 0 ? v->n_out : 1) * N, s->sample_rate,
                                        pass, 120.0, &v->dec, err)))
        goto fail;
    /* the frames pushed for output sample t are internal times 3t − (M − 1) .. 3t (M = 3): the
     * first is index 1 − M ≡ 1 (mod M), and output t is the decimated frame at index tM */
    reissner_decimator_align(v->dec, 1);
    v->eleak = exp(-1.0 / (0.05 * s->sample_rate));
    memset(&v->unit, 0, sizeof v->unit);
    v->unit.follower = s->load_frame == REISSNER_LOAD_FOLLOWER;
    *out = v;
    return REISSNER_OK;
fail:
    rs_volterra_free(v);
    return st;
}

/* Fields of order k (1-based) on grid g into dst: the `want` subset of (u, u′, u″, u̇, ü). */
static void order_fields(rs_volterra *v, const rs_grid *g, int k, double *dst, int want)
{
    const size_t K1 = v->K1;
    const double *x = v->x + (size_t)(k - 1) * v->n, *xd = v->v + (size_t)(k - 1) * v->n,
                 *xa = v->acc + (size_t)(k - 1) * v->n;
    rs_grid_amp(g, v->mb, x, v->amp);
    rs_grid_amp(g, v->mb, xd, v->amp + 6 * K1);
    rs_grid_amp(g, v->mb, xa, v->amp + 12 * K1);
    rs_grid_fields_some(g, v->amp, v->amp + 6 * K1, v->amp + 12 * K1, dst, want);
}

/* The jet point at node p of a grid from the per-order fields (orders 1..upto). */
static void jet_at(const double *fld, size_t np, size_t p, int upto, reissner_jetpoint *jp)
{
    memset(jp, 0, sizeof *jp);
    for (int k = 1; k <= upto; k++) {
        const double *f = fld + (size_t)(k - 1) * 30 * np;
        for (int c = 0; c < 6; c++) {
            jp->u.c[k][c] = f[(0 * 6 + c) * np + p];
            jp->du.c[k][c] = f[(1 * 6 + c) * np + p];
            jp->ddu.c[k][c] = f[(2 * 6 + c) * np + p];
            jp->ut.c[k][c] = f[(3 * 6 + c) * np + p];
            jp->utt.c[k][c] = f[(4 * 6 + c) * np + p];
        }
    }
}

/* The order-n source g_n (D11) into v->r, from orders 1..n−1 (fields current) and the input F. */
static void source(rs_volterra *v, int nord, double F)
{
    const size_t np = (size_t)v->grid.np, nl = (size_t)v->lgrid.np;
    for (size_t p = 0; p < np; p++) {
        reissner_jetpoint jp;
        reissner_jet6 P, Q;
        jet_at(v->fld, np, p, nord - 1, &jp);
        reissner_jet_weak_vectors(&v->beam, nord, &jp, NULL, &P, &Q);
        for (int c = 0; c < 6; c++) {
            v->PQ[c * np + p] = v->grid.w[p] * P.c[nord][c];
            v->PQ[(6 + c) * np + p] = v->grid.w[p] * Q.c[nord][c];
        }
    }
    rs_grid_project(&v->grid, v->PQ, v->PQ + 6 * np, v->Rk);
    rs_grid_modal(&v->grid, v->mb, v->Rk, v->r);
    if (F != 0) {
        /* load term: −∫ φ·(dexp_{-u}ᵀ W)_n on the load nodes, W of the order-1 load F (τ, f) */
        reissner_jetload ld = v->unit;
        const reissner_scene *s = v->sc;
        for (int i = 0; i < 3; i++) {
            if (s->load_type == REISSNER_LOAD_FORCE) ld.f[i] = F * s->excite_direction[i];
            else ld.tau[i] = F * s->excite_direction[i];
        }
        for (size_t i = 0; i < nl; i++) {
            reissner_jetpoint jp;
            reissner_jet6 W, Wt;
            jet_at(v->lfld, nl, i, nord - 1, &jp);
            reissner_jet_load_wrench(nord, &jp.u, &ld, &W);
            reissner_jet6_dexp_neg_T(nord, &jp.u, &W, &Wt);
            for (int c = 0; c < 6; c++) v->PQ[c * nl + i] = -v->lgrid.w[i] * Wt.c[nord][c];
        }
        rs_grid_project(&v->lgrid, v->PQ, NULL, v->Rk);
        double *rl = v->PQ + 6 * nl;
        rs_grid_modal(&v->lgrid, v->mb, v->Rk, rl);
        for (int j = 0; j < v->n; j++) v->r[j] += rl[j];
    }
    for (int j = 0; j < v->n; j++) v->r[j] = -v->r[j];
}

/* Advance order k's bank over one internal step with sources g0 (start) and g1 (end). */
static void bank_advance(rs_volterra *v, int k, const reissner_resonator *res, const double *g0,
                         const double *g1)
{
    double *x = v->x + (size_t)(k - 1) * v->n, *xd = v->v + (size_t)(k - 1) * v->n,
           *xa = v->acc + (size_t)(k - 1) * v->n;
    for (int j = 0; j < v->n; j++) {
        const reissner_mode *md = &v->mb->modes[j];
        if (md->dynamic) {
            reissner_resonator_step(&res[j], &x[j], &xd[j], g0[j], g1[j]);
            xa[j] = g1[j] - 2.0 * md->sigma * xd[j] - md->omega * md->omega * x[j];
        } else { /* quasi-static: η = g/ω² (or dropped, synth.quasistatic = off) */
            x[j] = md->omega > 0 && !v->sc->no_quasistatic ? g1[j] / (md->omega * md->omega) : 0.0;
            xd[j] = xa[j] = 0.0;
        }
    }
}

/* Order-k parts of every output at the current state (fields on the output grid current). */
static void outputs(rs_volterra *v, double *y)
{
    const int N = v->N, n = v->n;
    const reissner_scene *s = v->sc;
    const reissner_beam *b = &v->beam;
    const size_t no = (size_t)v->ogrid.np;
    for (int o = 0; o < v->n_out; o++) {
        const reissner_output *ou = &s->outputs[o];
        double *yo = y + (size_t)o * N;
        if (ou->kind == REISSNER_OUT_U) {
            const double *c = v->outc + (size_t)o * n;
            for (int k = 1; k <= N; k++) {
                const double *src = ou->deriv == 0 ? v->x : ou->deriv == 1 ? v->v : v->acc;
                src += (size_t)(k - 1) * n;
                double a = 0;
                for (int j = 0; j < n; j++) a += c[j] * src[j];
                yo[k - 1] = a;
            }
            continue;
        }
        reissner_jetpoint jp;
        jet_at(v->ofld, no, (size_t)o, N, &jp);
        reissner_jet6 A, t, sum, tmp;
        memset(&A, 0, sizeof A);
        for (int k = 1; k <= N; k++)
            for (int c = 0; c < 3; c++) A.c[k][c] = jp.u.c[k][c]; /* (a, 0) */
        if (ou->kind == REISSNER_OUT_X) {
            /* V(a) b = Σ_k â^k b/(k+1)!: t_0 = (0, b), t_k = [A, t_{k−1}]/(k+1) */
            memset(&t, 0, sizeof t);
            for (int k = 1; k <= N; k++)
                for (int c = 3; c < 6; c++) t.c[k][c] = jp.u.c[k][c];
            sum = t;
            for (int q = 1; q < N; q++) {
                reissner_jet6_bracket(N, &A, &t, &tmp);
                reissner_jet6_scale(N, 1.0 / (q + 1), &tmp, &t);
                reissner_jet6_add(N, &sum, &t, &sum);
            }
            for (int k = 1; k <= N; k++) yo[k - 1] = sum.c[k][3 + ou->index];
            continue;
        }
        /* support: R(0) Λ(0) − Λ0, Λ = Λ0 + Σ dexp_{-u} ε1, ε1 = u′ + [ξ0, u] (D3) */
        reissner_jet6 xi0, e1, de, lam, rot;
        memset(&xi0, 0, sizeof xi0);
        xi0.c[0][3] = b->lambda;
        reissner_jet6_bracket(N, &xi0, &jp.u, &e1);
        reissner_jet6_add(N, &e1, &jp.du, &e1);
        reissner_jet6_dexp_neg(N, &jp.u, &e1, &de);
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
}

reissner_status rs_volterra_process(rs_volterra *v, const double *in, double *const *out,
                                    double *const *out_orders, size_t n, unsigned long *faults)
{
    const int N = v->N, M = v->M, nm = v->n;
    const size_t np = (size_t)v->grid.np, nl = (size_t)v->lgrid.np, no = (size_t)v->ogrid.np;
    reissner_status st = REISSNER_OK;
    double *g1 = v->r; /* order-1 end source lives in r while order 1 advances */
    for (size_t t = 0; t < n; t++) {
        double f = in ? in[t] : 0.0;
        if (!isfinite(f)) {
            rs_volterra_reset(v);
            f = 0.0;
            (*faults)++;
            st = REISSNER_ENUM;
        }
        const double f0 = v->fprev;
        const int foh = v->sc->excite_hold == REISSNER_HOLD_FOH;
        for (int sub = 1; sub <= M; sub++) {
            double ta = (double)(sub - 1) / M, tb = (double)sub / M;
            double Fa = foh ? f0 + (f - f0) * ta : f0, Fb = foh ? f0 + (f - f0) * tb : f0;
            /* right limit at the sample instant for the outputs (ZOH jumps to f there) */
            double Fout = sub == M ? f : Fb;
            /* order 1 */
            double *gs1 = v->gs;
            for (int j = 0; j < nm; j++) gs1[j] = v->proj[j] * Fa, g1[j] = v->proj[j] * Fb;
            bank_advance(v, 1, v->res1, gs1, g1);
            order_fields(v, &v->grid, 1, v->fld, RS_F_ALL & ~RS_F_DDU);
            order_fields(v, &v->lgrid, 1, v->lfld, RS_F_U);
            /* orders 2..N */
            for (int k = 2; k <= N; k++) {
                source(v, k, Fb);
                double *gsk = v->gs + (size_t)(k - 1) * nm;
                bank_advance(v, k, v->resn, gsk, v->r);
                memcpy(gsk, v->r, (size_t)nm * sizeof(double));
                if (k < N) {
                    order_fields(v, &v->grid, k, v->fld + (size_t)(k - 1) * 30 * np,
                                 RS_F_ALL & ~RS_F_DDU);
                    order_fields(v, &v->lgrid, k, v->lfld + (size_t)(k - 1) * 30 * nl, RS_F_U);
                }
            }
            /* outputs (order-1 accelerations and quasi-static modes with the right limit) */
            if (Fout != Fb)
                for (int j = 0; j < nm; j++) {
                    const reissner_mode *md = &v->mb->modes[j];
                    double d = v->proj[j] * (Fout - Fb);
                    if (md->dynamic) v->acc[j] += d;
                    else if (md->omega > 0 && !v->sc->no_quasistatic)
                        v->x[j] += d / (md->omega * md->omega);
                }
            for (int k = 1; k <= N; k++)
                order_fields(v, &v->ogrid, k, v->ofld + (size_t)(k - 1) * 30 * no, RS_F_ALL);
            outputs(v, v->ybuf);
            if (Fout != Fb) /* back to the left limit for the next step's state */
                for (int j = 0; j < nm; j++) {
                    const reissner_mode *md = &v->mb->modes[j];
                    double d = v->proj[j] * (Fout - Fb);
                    if (md->dynamic) v->acc[j] -= d;
                    else if (md->omega > 0 && !v->sc->no_quasistatic)
                        v->x[j] -= d / (md->omega * md->omega);
                }
            if (reissner_decimator_push(v->dec, v->ybuf, v->ydec)) {
                for (int o = 0; o < v->n_out; o++) {
                    double sum = 0;
                    for (int k = 0; k < N; k++) {
                        double y = v->ydec[(size_t)o * N + k];
                        sum += y;
                        if (out_orders) out_orders[(size_t)o * N + k][t] = y;
                    }
                    if (out) out[o][t] = sum;
                }
            }
        }
        v->fprev = f;
        /* the modal energy norm of each order, leaky-averaged (convergence margin, §5) */
        for (int k = 1; k <= N && k <= 3; k++) {
            const double *x = v->x + (size_t)(k - 1) * nm, *xd = v->v + (size_t)(k - 1) * nm;
            double e = 0;
            for (int j = 0; j < nm; j++) {
                double w = v->mb->modes[j].omega;
                e += w * w * x[j] * x[j] + xd[j] * xd[j];
            }
            v->enorm[k] = v->eleak * v->enorm[k] + (1.0 - v->eleak) * e;
            if (v->enorm[k] < 1e-250) v->enorm[k] = 0;
        }
        /* flush decayed states to exact zero before they (or the products of the order-n
         * sources, up to cubes: 1e-300) turn subnormal (robustness: issue #9) */
        for (size_t i = 0; i < (size_t)N * nm; i++)
            if (fabs(v->x[i]) + fabs(v->v[i]) < 1e-100) v->x[i] = v->v[i] = v->acc[i] = 0;
    }
    /* non-finite states or outputs (y − y is NaN exactly for ±Inf, NaN): back to silence,
     * report */
    double chk = 0;
    for (size_t i = 0; i < (size_t)N * nm; i++) chk += v->x[i] + v->v[i];
    for (int o = 0; o < v->n_out; o++)
        for (size_t t = 0; t < n; t++) {
            if (out) chk += out[o][t] - out[o][t];
            if (out_orders)
                for (int k = 0; k < N; k++)
                    chk += out_orders[(size_t)o * N + k][t] - out_orders[(size_t)o * N + k][t];
        }
    if (!isfinite(chk)) {
        rs_volterra_reset(v);
        for (int o = 0; o < v->n_out; o++) {
            if (out) memset(out[o], 0, n * sizeof(double));
            if (out_orders)
                for (int k = 0; k < N; k++) memset(out_orders[(size_t)o * N + k], 0, n * sizeof(double));
        }
        (*faults)++;
        st = REISSNER_ENUM;
    }
    return st;
}

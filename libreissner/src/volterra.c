/* libreissner — the Volterra runtime, orders 1..N sample by sample (MATH §5, §6).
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
 * decimator.  The sources are evaluated through a strategy (strategy.h: quadrature, fft or
 * tensor); the output quantities are outputs.c's. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime (profiling only) */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "fieldgrid.h"
#include "internal.h"
#include "reissner/decimator.h"
#include "reissner/jets.h"
#include "reissner/resonator.h"
#include "model.h"
#include "outputs.h"
#include "strategy.h"
#include "volterra.h"

struct rs_volterra {
    const reissner_model *m;
    const reissner_modal *mb;       /* the runtime's basis: &rb */
    reissner_modal rb;              /* the model's modes that take part at some order (MATH §6):
                                       order-1 families' k ≤ n·Kfeed where order n reaches them,
                                       the families first reached at order n ≥ 2 */
    int *full;                      /* n_modes: the model's index of runtime mode i */
    int n_model;                    /* the model's modes */
    int *act[4], nact[4];           /* per order k = 1..N: the runtime modes active at order k */
    const reissner_scene *sc;
    reissner_beam beam;
    int N;                          /* synth.order: orders 1..N */
    int M;                          /* oversampling: internal steps per output sample */
    int n_modes;                    /* runtime modes (dynamic and quasi-static) */
    int n_out;                      /* output channels */
    int nch;                        /* decimated channels: n_out × (N − 1), orders ≥ 2 (at least 1):
                                       channel o·(N − 1) + k − 2 is order k of output o */
    double fsi, hi;                 /* internal rate M·fs and its step */
    reissner_resonator *res1, *resn; /* per mode at hi: input hold (order 1), synth hold */
    double *proj, *sig;             /* p_j, σ_j (the light settings in force) */
    double *x, *v, *acc, *gs;       /* N × n_modes: states, accelerations, source at step start */
    double *g1;                     /* n_modes: the order-1 source p F at the step's end */
    double *r;                      /* n_modes: the order-n source g_n being formed */
    const rs_strategy *strat;       /* how the sources are evaluated (strategy.h) */
    rs_eval ev;                     /* its rule, polynomials, field rows and work */
    rs_grid lgrid, ogrid;           /* load nodes, output points */
    size_t K1;
    double *amp;                    /* N × 3 × 6 × K1: amplitudes of η, η̇, η̈ per order */
    double *lfld, *ofld;            /* N × 5×6×nl, N × 5×6×n_out */
    double *PQ, *Rk;                /* work: 12 × max(np, nl) weak vectors, 6 × K1 projections */
    double *ybuf, *ydec;            /* nch internal-rate outputs (orders ≥ 2), decimated */
    double *outc;                   /* n_out × n_modes linear output coefficients (U outputs) */
    reissner_decimator *dec;
    double fprev;
    double xe;                      /* the load's position (fraction of the length) */
    reissner_jetload unit;
    double enorm[4], eleak8; /* leaky averages of the modal energy norm per order, their pole per
                               8 samples */
    unsigned tick;          /* output samples, for the every-8 updates */
    unsigned long orows;    /* the rows of orders < N the compiled outputs read at their points */
    rs_wpoly opoly[REISSNER_MAX_OUTPUTS][4]; /* per nonlinear output and order n ≥ 2: its order-n
                                                part less the linear term (outputs.c) */
    double *opq, *ones;     /* 12 × n_out work, n_out weights of 1 */
    unsigned long lrows;    /* the rows the load nodes need (u) */
    /* Source interval and the cubic hold (D12): the sources of orders ≥ 2 are evaluated every D
     * internal steps (a chunk); while the input has been silent for the last four evaluations
     * (quiet ≥ 3D + 2 steps) each order's chunk integrates the cubic through its last four
     * evaluations exactly (weights W), otherwise the chunk replays its steps with the FOH from
     * the order-1 states it saved (c1, cF). */
    int D, cubic, ph, Lx;   /* interval, cubic on, phase in the chunk, extra latency (samples) */
    unsigned long quiet;    /* internal steps since the input was last nonzero */
    double *c1, *cF;        /* D × 3 × nact[1] saved order-1 states (before a jump), D × 2 (Fb, Fout) */
    double *c1s;            /* 3 × nact[1]: the order-1 states at a lazy chunk's start */
    int lazy;               /* every step of the chunk so far was silent (silent_step): its slots
                               are not saved but regenerated from c1s if a replay needs them */
    double *w2m;           /* n_modes: the order-1 resonators' Ω² in force (ω² unless
                              rs_volterra_set_omega1 renormalised them, MATH §10) */
    double *om1;           /* n_modes: Ω = √Ω², the frequency res1 is designed at (ω) */
    double *w2p;           /* n_modes: Ω² pending for the next chunk's start */
    int w1pending;         /* w2p holds values not yet applied */
    int *rn3, nrn3;        /* synth.series = renormalised, N ≥ 3: the order-1 resonators active at
                              order 3, whose order-3 source takes back the shift the bank moved into
                              their frequencies, + (Ω_F² − ω²) η1 (D27) */
    double *tb, *tbp;      /* n_modes: Ω_F² − ω² in force and pending (the feeding modes' share
                              of the shift: rs_volterra_set_omega1's om2f) */
    int *dyn1, ndyn1;       /* the order-1 resonators (runtime indices) */
    /* per order k, its amplitudes by target (amp_plan): target i is amp index at_t[k][i], the sum
     * of at_c·x[at_j] over entries at_o[k][i] .. at_o[k][i + 1] (in the grid's entry order) */
    int nat[4], *at_t[4], *at_o[4], *at_j[4];
    double *at_c[4];
    int nolazy;             /* tests: save every slot (rs_volterra_lazy) */
    unsigned long lazy_fills; /* regenerations so far (tests) */
    double *gh, *yh;        /* (N+1) × 4 × n_modes sources (a ring per order: gring, gh_at),
                               (N+1) × 4 × n_out output-polynomial parts (oldest first) at the
                               last four evaluations */
    int gring[4];           /* per order: the ring slot of the oldest source */
    double *ypoly;          /* (N+1) × n_out: the output-polynomial parts at the current step */
    double *W;              /* n_modes × D × 4 × 2: the cubic-hold weights (dynamic modes) */
    unsigned char *ckind[4]; /* per order k, per active mode: 0 resonator, 1 quasi-static, 2 none,
                                3 asymptotic (a resonator above the sources' Nyquist, D12) */
    double *cw2[4];         /* per order k, per active mode: ω² */
    int *cdyn[4], ncdyn[4]; /* per order k: the runtime modes of kind 0 (resonators stepped) */
    int *cqs[4], ncqs[4];   /* per order k: the active indices q of kinds 1 and 3 */
    double *qh;             /* (N+1) × 4 × 3 × n_out: the kinds 1 and 3's output sums at the
                               last four evaluations (Σ c g/ω², Σ c 2σ g/ω⁴, Σ c g/ω⁴) */
    double *fb;             /* n_modes × 4: the FOH's bias per unit g'' and g''' (D12), removed at a switch */
    int was_cubic;          /* the last chunk ran the cubic */
    double ld[5][16][4];    /* the Lagrange basis' derivatives of order 0..4 at each step's end
                               (the third constant, the fourth zero) */
    double *ylin;           /* D × nch: linear output parts per step of a cubic chunk */
    double *fifo;           /* FN × nch decimated outputs, in order */
    int FN, fw, fr;
    int prof;               /* profiling on: time the sections of each internal step */
    double prof_ns[RS_PROF_N];
    unsigned long prof_steps;
};

/* Monotonic time in ns (profiling only; clock_gettime is a vDSO call: no lock, no allocation). */
static double prof_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}
#define PROF_MARK(sec)                                                                             \
    do {                                                                                           \
        if (v->prof) {                                                                             \
            double t_ = prof_now();                                                                \
            v->prof_ns[sec] += t_ - prof_t;                                                        \
            prof_t = t_;                                                                           \
        }                                                                                          \
    } while (0)

void rs_volterra_opcount(const rs_volterra *v, double *ops)
{
    const int N = v->N;
    const rs_grid *g = &v->ev.grid;
    for (int i = 0; i < RS_PROF_N; i++) ops[i] = 0;
    /* resonators: 4 state coefficients + 4 input coefficients + the acceleration (D8), per
     * active mode and order */
    for (int k = 1; k <= N; k++)
        for (int q = 0; q < v->nact[k]; q++)
            ops[RS_PROF_RESONATORS] += v->mb->modes[v->act[k][q]].dynamic ? 20.0 : 2.0;
    for (int m = 1; m <= N; m++) {
        if (m < N) ops[RS_PROF_FIELDS] += v->strat->field_ops(&v->ev, v->ev.rows[m]);
        if (m >= 2) ops[RS_PROF_SOURCES] += v->strat->source_ops(&v->ev, m);
    }
    int orows = 0;
    for (int b = 0; b < 30; b++) orows += (v->orows >> b) & 1u;
    ops[RS_PROF_OUTPUTS] =
        N * (2.0 * orows * (double)g->K1 * v->ogrid.np + 2.0 * v->n_modes * v->n_out);
    ops[RS_PROF_DECIMATION] =
        2.0 * reissner_decimator_length(v->dec) * v->nch / v->M;
}

void rs_volterra_profile(rs_volterra *v, int on, double *ns, unsigned long *steps)
{
    if (on >= 0) {
        v->prof = on;
        memset(v->prof_ns, 0, sizeof v->prof_ns);
        v->prof_steps = 0;
    }
    if (ns) memcpy(ns, v->prof_ns, sizeof v->prof_ns);
    if (steps) *steps = v->prof_steps;
}

void rs_volterra_free(rs_volterra *v)
{
    if (!v) return;
    if (v->strat) v->strat->free(&v->ev);
    rs_grid_free(&v->ev.grid);
    rs_grid_free(&v->lgrid);
    rs_grid_free(&v->ogrid);
    reissner_decimator_free(v->dec);
    for (int k = 0; k < 4; k++)
        rs_wpoly_free(&v->ev.wp[k]), free(v->act[k]), free(v->ckind[k]), free(v->cw2[k]),
            free(v->cdyn[k]), free(v->cqs[k]), free(v->at_t[k]), free(v->at_o[k]),
            free(v->at_j[k]), free(v->at_c[k]);
    for (int o = 0; o < REISSNER_MAX_OUTPUTS; o++)
        for (int k = 0; k < 4; k++) rs_wpoly_free(&v->opoly[o][k]);
    free(v->opq);
    free(v->ones);
    free(v->rb.modes);
    free(v->full);
    void *p[] = {v->res1, v->resn, v->proj, v->sig,  v->x,    v->v,    v->acc,
                 v->gs,   v->g1,   v->amp,  v->ev.fld, v->lfld, v->ofld, v->PQ,
                 v->Rk,   v->r,    v->ybuf, v->ydec, v->outc, v->c1, v->cF, v->gh,
                 v->yh,   v->ypoly, v->W, v->ylin, v->fifo, v->fb, v->qh, v->c1s, v->w2m, v->dyn1,
                 v->om1,  v->w2p, v->rn3, v->tb, v->tbp};
    for (size_t i = 0; i < sizeof p / sizeof p[0]; i++) free(p[i]);
    free(v);
}

/* The chunk state (D12): phase, silence count, histories, and the output FIFO holding Lx samples
 * of silence (the chunk's extra latency). */
static void chunk_reset(rs_volterra *v)
{
    const size_t N1 = (size_t)v->N + 1, no = (size_t)(v->n_out > 0 ? v->n_out : 1);
    v->ph = 0;
    v->lazy = 0;
    v->quiet = 0;
    v->was_cubic = 0;
    memset(v->gh, 0, N1 * 4 * (size_t)v->n_modes * sizeof(double));
    memset(v->gring, 0, sizeof v->gring);
    memset(v->yh, 0, N1 * 4 * no * sizeof(double));
    if (v->qh) memset(v->qh, 0, N1 * 4 * 3 * no * sizeof(double));
    memset(v->fifo, 0, (size_t)v->FN * (size_t)v->nch * sizeof(double));
    v->fr = 0;
    v->fw = v->Lx;
}

void rs_volterra_reset(rs_volterra *v)
{
    size_t nn = (size_t)v->N * v->n_modes;
    memset(v->x, 0, nn * sizeof(double));
    memset(v->v, 0, nn * sizeof(double));
    memset(v->acc, 0, nn * sizeof(double));
    memset(v->gs, 0, nn * sizeof(double));
    reissner_decimator_reset(v->dec);
    v->fprev = 0;
    memset(v->enorm, 0, sizeof v->enorm);
    chunk_reset(v);
}

double rs_volterra_rho31(const rs_volterra *v)
{
    if (v->N < 3 || !(v->enorm[1] > 0)) return 0.0;
    return sqrt(v->enorm[3] / v->enorm[1]);
}

int rs_volterra_latency(const rs_volterra *v) { return reissner_decimator_delay(v->dec) + v->Lx; }

void rs_volterra_get_state(const rs_volterra *v, int order, double *x, double *xd)
{
    const size_t nm = (size_t)v->n_modes, o = (size_t)(order - 1);
    for (int j = 0; j < v->n_model; j++) {
        if (x) x[j] = 0.0;
        if (xd) xd[j] = 0.0;
    }
    for (size_t i = 0; i < nm; i++) {
        if (!v->mb->modes[i].dynamic) continue;
        if (x) x[v->full[i]] = v->x[o * nm + i];
        if (xd) xd[v->full[i]] = v->v[o * nm + i];
    }
}

void rs_volterra_set_order1(rs_volterra *v, const double *x, const double *xd)
{
    size_t nn = (size_t)v->N * v->n_modes;
    memset(v->x, 0, nn * sizeof(double));
    memset(v->v, 0, nn * sizeof(double));
    memset(v->acc, 0, nn * sizeof(double));
    memset(v->gs, 0, nn * sizeof(double));
    chunk_reset(v);
    for (int q = 0; q < v->nact[1]; q++) {
        const int i = v->act[1][q], j = v->full[i];
        const reissner_mode *md = &v->mb->modes[i];
        if (!md->dynamic) continue;
        v->x[i] = x[j];
        v->v[i] = xd[j];
        v->acc[i] = -2.0 * v->sig[i] * xd[j] - v->w2m[i] * x[j];
    }
}


/* The cubic hold of a chunk (D12).  The evaluations sit at T_i = (i − 3)·D internal steps from
 * the chunk's end (i = 0..3, oldest first); step jj of the chunk spans [a, a + 1], a = jj − D.
 * The Lagrange basis L_i(a + s) = Σ_r c_r s^r (s = τ/h) gives the step's weights
 * W_{jj,i} = Σ_r c_r Γ_r (rs_resonator_moments) and the values and rates at its end. */
static void lagrange_coefs(int D, int jj, int i, double c[4])
{
    double T[4], a = (double)(jj - D);
    for (int q = 0; q < 4; q++) T[q] = (double)((q - 3) * D);
    c[0] = 1, c[1] = c[2] = c[3] = 0;
    int deg = 0;
    for (int q = 0; q < 4; q++) {
        if (q == i) continue;
        /* multiply by (s + a − T_q)/(T_i − T_q) */
        const double den = T[i] - T[q], b = (a - T[q]) / den, e = 1.0 / den;
        for (int r = deg + 1; r >= 0; r--) c[r] = c[r] * b + (r > 0 ? c[r - 1] * e : 0.0);
        deg++;
    }
}

static void cubic_tables(rs_volterra *v)
{
    for (int jj = 0; jj < v->D; jj++)
        for (int i = 0; i < 4; i++) {
            double c[4];
            lagrange_coefs(v->D, jj, i, c);
            v->ld[0][jj][i] = c[0] + c[1] + c[2] + c[3];
            v->ld[1][jj][i] = (c[1] + 2 * c[2] + 3 * c[3]) * v->fsi;
            v->ld[2][jj][i] = (2 * c[2] + 6 * c[3]) * v->fsi * v->fsi;
            v->ld[3][jj][i] = 6 * c[3] * v->fsi * v->fsi * v->fsi;
            v->ld[4][jj][i] = 0.0;
        }
}

static reissner_status cubic_weights(rs_volterra *v, int j, double sigma, char *err)
{
    const reissner_mode *md = &v->mb->modes[j];
    double phi[4], gam[4][2];
    reissner_status st = rs_resonator_moments(md->omega, sigma, v->hi, phi, gam, err);
    if (st) return st;
    /* The FOH's steady bias for a locally cubic source (D12): the step's interpolation error
     * g_lin − g = τ(h − τ)/2 g″_n + τ(h² − τ²)/6 g‴ responds as ℓ_n = L2 g″_n + L3 g‴,
     * L2 = (h²/2)(Γ1 − Γ2), L3 = (h³/6)(Γ1 − Γ3); the bias at the nodes is δ2 g″ + δ3 g‴ with
     * (I − Φ) δ2 = L2, (I − Φ) δ3 = L3 − h δ2 (none for Φ ≈ I: the free mass). */
    {
        const double h = v->hi;
        const double L2[2] = {0.5 * h * h * (gam[1][0] - gam[2][0]),
                              0.5 * h * h * (gam[1][1] - gam[2][1])};
        const double a = 1 - phi[0], b = -phi[1], c = -phi[2], d = 1 - phi[3], det = a * d - b * c;
        double *f = v->fb + 4 * (size_t)j;
        if (fabs(det) > 1e-9 * (fabs(a * d) + fabs(b * c))) {
            f[0] = (d * L2[0] - b * L2[1]) / det;
            f[1] = (-c * L2[0] + a * L2[1]) / det;
            const double L3[2] = {h * h * h / 6 * (gam[1][0] - gam[3][0]) - h * f[0],
                                  h * h * h / 6 * (gam[1][1] - gam[3][1]) - h * f[1]};
            f[2] = (d * L3[0] - b * L3[1]) / det;
            f[3] = (-c * L3[0] + a * L3[1]) / det;
        } else {
            f[0] = f[1] = f[2] = f[3] = 0;
        }
    }
    for (int jj = 0; jj < v->D; jj++)
        for (int i = 0; i < 4; i++) {
            double c[4];
            lagrange_coefs(v->D, jj, i, c);
            double *w = v->W + (((size_t)j * v->D + jj) * 4 + i) * 2;
            w[0] = w[1] = 0;
            for (int r = 0; r < 4; r++) w[0] += c[r] * gam[r][0], w[1] += c[r] * gam[r][1];
        }
    return REISSNER_OK;
}

/* The runtime's basis (MATH §6): mode j of the model takes part at order k when its family's
 * parity class is reached at order k and k_j ≤ k·Kfeed (the products of the feeding modes reach
 * no higher wavenumber); the runtime keeps the modes that take part at some order. */
static reissner_status runtime_basis(rs_volterra *v, const reissner_modal *mbm, char *err)
{
    const reissner_scene *s = v->sc;
    const unsigned fam_in = reissner_input_families(s->load_type, s->excite_direction);
    const int N = v->N;
    v->n_model = mbm->n;
    v->rb = *mbm;
    v->rb.modes = calloc((size_t)(mbm->n > 0 ? mbm->n : 1), sizeof *v->rb.modes);
    v->full = calloc((size_t)(mbm->n > 0 ? mbm->n : 1), sizeof *v->full);
    for (int k = 1; k <= N; k++) v->act[k] = calloc((size_t)(mbm->n > 0 ? mbm->n : 1), sizeof(int));
    if (!v->rb.modes || !v->full || !v->act[1] || (N >= 2 && !v->act[2]) || (N >= 3 && !v->act[3]))
        return rs_error(err, REISSNER_ENOMEM, "volterra: out of memory (%d modes)", mbm->n);
    int nr = 0, ndyn = 0;
    for (int j = 0; j < mbm->n; j++) {
        const reissner_mode *md = &mbm->modes[j];
        int any = 0;
        for (int k = 1; k <= N; k++)
            if (reissner_mode_reached(mbm, fam_in, j, k)) {
                v->act[k][v->nact[k]++] = nr;
                any = 1;
            }
        if (!any) continue;
        v->rb.modes[nr] = *md;
        v->full[nr] = j;
        ndyn += md->dynamic;
        nr++;
    }
    v->rb.n = nr;
    v->rb.n_dynamic = ndyn;
    return REISSNER_OK;
}

static reissner_status amp_plan(rs_volterra *v, int k, char *err);

reissner_status rs_volterra_create(const reissner_model *m, rs_volterra **out, char *err)
{
    reissner_status st;
    *out = NULL;
    rs_volterra *v = calloc(1, sizeof *v);
    if (!v) return rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
    v->m = m;
    v->sc = reissner_model_scene(m);
    const reissner_scene *s = v->sc;
    v->N = s->order;
    v->M = reissner_model_oversample(m);
    if ((st = runtime_basis(v, reissner_model_modal(m), err))) goto fail;
    v->mb = &v->rb;
    v->beam = v->mb->beam;
    v->n_modes = v->mb->n;
    v->n_out = s->n_outputs;
    v->fsi = s->sample_rate * v->M;
    v->hi = 1.0 / v->fsi;
    const int n = v->n_modes, N = v->N;
    int np;
    v->strat = rs_strategy_choose(v->mb, s, &np);
    rs_eval *ev = &v->ev;
    ev->mb = v->mb;
    ev->lambda = v->beam.lambda;
    ev->n_modes = n;
    ev->order = N;
    if ((st = v->strat->plan(ev, np, err))) goto fail;
    v->K1 = ev->grid.K1;
    if ((st = rs_grid_init_load(&v->lgrid, v->mb, s->excite_position, s->excite_width, err)))
        goto fail;
    v->xe = s->excite_position;
    {
        double L = v->beam.L;
        double Xo[REISSNER_MAX_OUTPUTS];
        for (int o = 0; o < v->n_out; o++)
            Xo[o] = s->outputs[o].kind == REISSNER_OUT_SUPPORT ? 0.0 : s->outputs[o].position * L;
        if ((st = rs_grid_init(&v->ogrid, v->mb, v->n_out > 0 ? v->n_out : 1, Xo, NULL, err)))
            goto fail;
    }
    size_t nn = (size_t)N * n, npz = (size_t)ev->grid.np, nlz = (size_t)v->lgrid.np;
    v->res1 = calloc((size_t)n, sizeof *v->res1);
    v->resn = calloc((size_t)n, sizeof *v->resn);
    v->proj = calloc((size_t)n, sizeof(double));
    v->sig = calloc((size_t)n, sizeof(double));
    v->x = calloc(nn, sizeof(double));
    v->v = calloc(nn, sizeof(double));
    v->acc = calloc(nn, sizeof(double));
    v->gs = calloc(nn, sizeof(double));
    v->g1 = calloc((size_t)n, sizeof(double));
    v->amp = calloc((size_t)N * 3 * 6 * v->K1, sizeof(double));
    ev->fld = calloc((size_t)N * 30 * npz, sizeof(double));
    v->lfld = calloc((size_t)N * 30 * nlz, sizeof(double));
    v->ofld = calloc((size_t)N * 30 * (size_t)v->ogrid.np, sizeof(double));
    v->PQ = calloc(12 * (npz > nlz ? npz : nlz), sizeof(double));
    v->Rk = calloc(6 * v->K1, sizeof(double));
    v->r = calloc((size_t)n, sizeof(double));
    v->nch = v->n_out * (N - 1) > 0 ? v->n_out * (N - 1) : 1;
    v->ybuf = calloc((size_t)v->nch, sizeof(double));
    v->ydec = calloc((size_t)v->nch, sizeof(double));
    v->outc = calloc((size_t)(v->n_out + 1) * n, sizeof(double));
    v->D = reissner_model_source_interval(m, NULL);
    if (v->D < 1) v->D = 1;
    v->cubic = s->synth_hold == REISSNER_HOLD_CUBIC && N >= 2;
    if (!v->cubic) v->D = 1;
    v->Lx = (v->D - 1 + v->M - 1) / v->M;
    v->FN = v->Lx + v->D + 4;
    {
        const size_t no1 = (size_t)(v->n_out > 0 ? v->n_out : 1), N1 = (size_t)N + 1;
        v->c1 = calloc((size_t)v->D * 3 * (size_t)(v->nact[1] > 0 ? v->nact[1] : 1), sizeof(double));
        v->c1s = calloc(3 * (size_t)(v->nact[1] > 0 ? v->nact[1] : 1), sizeof(double));
        v->w2m = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
        v->om1 = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
        v->w2p = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
        v->dyn1 = calloc((size_t)(v->nact[1] > 0 ? v->nact[1] : 1), sizeof(int));
        v->cF = calloc(2 * (size_t)v->D, sizeof(double));
        v->gh = calloc(N1 * 4 * (size_t)n, sizeof(double));
        v->yh = calloc(N1 * 4 * no1, sizeof(double));
        v->ypoly = calloc(N1 * no1, sizeof(double));
        v->W = calloc((size_t)n * (size_t)v->D * 8, sizeof(double));
        v->fb = calloc((size_t)n * 4, sizeof(double));
        v->ylin = calloc((size_t)v->D * (size_t)v->nch, sizeof(double));
        v->fifo = calloc((size_t)v->FN * (size_t)v->nch, sizeof(double));
    }
    if (!v->res1 || !v->resn || !v->proj || !v->sig || !v->x || !v->v || !v->acc || !v->gs ||
        !v->g1 || !v->amp || !ev->fld || !v->lfld || !v->ofld || !v->PQ || !v->Rk || !v->r ||
        !v->ybuf || !v->ydec || !v->outc || !v->c1 || !v->cF || !v->gh || !v->yh || !v->ypoly ||
        !v->W || !v->ylin || !v->fifo || !v->fb || !v->c1s || !v->w2m || !v->dyn1 ||
        !v->om1 || !v->w2p) {
        st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory (%d modes, %d points)", n, np);
        goto fail;
    }
    ev->PQ = v->PQ;
    ev->Rk = v->Rk;
    ev->x = v->x;
    ev->xd = v->v;
    ev->xa = v->acc;
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &v->mb->modes[j];
        v->proj[j] = reissner_model_projection(m, v->full[j]);
        v->sig[j] = md->sigma;
        for (int o = 0; o < v->n_out; o++)
            v->outc[(size_t)o * n + j] = reissner_model_output_coef(m, o, v->full[j]);
        if (!md->dynamic) continue;
        if ((st = reissner_resonator_design(md->omega, md->sigma, v->hi, s->excite_hold,
                                            &v->res1[j], err)) ||
            (st = reissner_resonator_design(md->omega, md->sigma, v->hi, s->synth_hold == REISSNER_HOLD_CUBIC ? REISSNER_HOLD_FOH : s->synth_hold,
                                            &v->resn[j], err)) ||
            (v->cubic && (st = cubic_weights(v, j, md->sigma, err))))
            goto fail;
    }
    if (v->cubic) cubic_tables(v);
    for (int k = 1; k <= N; k++)
        if ((st = amp_plan(v, k, err))) goto fail;
    for (int j = 0; j < n; j++) {
        v->w2m[j] = v->w2p[j] = v->mb->modes[j].omega * v->mb->modes[j].omega;
        v->om1[j] = v->mb->modes[j].omega;
    }
    for (int q = 0; q < v->nact[1]; q++)
        if (v->mb->modes[v->act[1][q]].dynamic) v->dyn1[v->ndyn1++] = v->act[1][q];
    if (N >= 3 && s->series == REISSNER_SERIES_RENORMALISED) {
        /* the order-1 resonators that order 3 reaches too (D27) */
        v->rn3 = malloc((size_t)(v->ndyn1 > 0 ? v->ndyn1 : 1) * sizeof(int));
        if (!v->rn3) {
            st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
            goto fail;
        }
        unsigned char *on3 = calloc((size_t)(n > 0 ? n : 1), 1);
        v->tb = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
        v->tbp = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
        if (!on3 || !v->tb || !v->tbp) {
            free(on3);
            st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
            goto fail;
        }
        for (int q = 0; q < v->nact[3]; q++) on3[v->act[3][q]] = 1;
        for (int q = 0; q < v->ndyn1; q++)
            if (on3[v->dyn1[q]]) v->rn3[v->nrn3++] = v->dyn1[q];
        free(on3);
    }
    /* The cubic chunks' per-mode tables (D12): a resonator of an order ≥ 2 above the sources'
     * Nyquist frequency (ω > π fsi/D: its source, sampled every D steps, has no content there, or
     * D fails its measurement) follows the source asymptotically in the chunks, kind 3 (D23). */
    for (int k = 2; k <= N; k++) {
        const size_t na = (size_t)(v->nact[k] > 0 ? v->nact[k] : 1);
        v->ckind[k] = malloc(na);
        v->cw2[k] = malloc(na * sizeof(double));
        v->cdyn[k] = malloc(na * sizeof(int));
        v->cqs[k] = malloc(na * sizeof(int));
        if (!v->ckind[k] || !v->cw2[k] || !v->cdyn[k] || !v->cqs[k]) {
            st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
            goto fail;
        }
        const double wnyq = RS_PI * v->fsi / v->D;
        for (int q = 0; q < v->nact[k]; q++) {
            const int j = v->act[k][q];
            const reissner_mode *md = &v->mb->modes[j];
            const int kind = md->dynamic ? (v->D > 1 && md->omega > wnyq ? 3 : 0)
                             : md->omega > 0 && !s->no_quasistatic ? 1
                                                                   : 2;
            v->ckind[k][q] = (unsigned char)kind;
            v->cw2[k][q] = md->omega * md->omega;
            if (kind == 0) v->cdyn[k][v->ncdyn[k]++] = j;
            if (kind == 1 || kind == 3) v->cqs[k][v->ncqs[k]++] = q;
        }
    }
    v->qh = calloc(((size_t)N + 1) * 4 * 3 * (size_t)(v->n_out > 0 ? v->n_out : 1), sizeof(double));
    if (!v->qh) {
        st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
        goto fail;
    }
    {
        /* a component may be nonzero at order m only if its family is present and its parity
         * class reached at order m (MATH §5) */
        const unsigned fam_in = reissner_input_families(s->load_type, s->excite_direction);
        int comps[4][6];
        memset(comps, 0, sizeof comps);
        for (int k = 1; k <= 3; k++) {
            const unsigned reach = reissner_parity_classes(fam_in, k);
            for (int c = 0; c < 6; c++)
                comps[k][c] = ev->grid.comp_used[c] &&
                              (reach >> reissner_family_parity(reissner_component_family(c)) & 1u);
        }
        for (int k = 2; k <= N; k++)
            if ((st = rs_wpoly_build(&ev->wp[k], &v->beam, k, comps, comps[k], err))) goto fail;
        /* fields computed per step: what the polynomials read (u of a2/a3 too where the strains
         * b3′ + λ a2, b2′ − λ a3 are read), the load nodes' u, the output points' u and u′ */
        for (int k = 2; k <= N; k++)
            for (int mm = 1; mm < k; mm++) ev->rows[mm] |= ev->wp[k].rows[mm];
        for (int mm = 1; mm <= 3; mm++) {
            if (ev->rows[mm] & RS_ROW(1, 4)) ev->rows[mm] |= RS_ROW(0, 2);
            if (ev->rows[mm] & RS_ROW(1, 5)) ev->rows[mm] |= RS_ROW(0, 1);
        }
        if (v->strat->prepare && (st = v->strat->prepare(ev, err))) goto fail;
        v->lrows = RS_ROWS_FIELD(0);
        /* the nonlinear outputs compiled like the sources; the rows they read at their points
         * (u of a2/a3 too where the strains are read) */
        for (int o = 0; o < v->n_out; o++) {
            if (s->outputs[o].kind == REISSNER_OUT_U) continue;
            for (int k = 2; k <= N; k++) {
                if ((st = rs_output_compile(&v->opoly[o][k], &v->beam, &s->outputs[o], k, comps,
                                            err)))
                    goto fail;
                for (int mm = 1; mm < k; mm++) v->orows |= v->opoly[o][k].rows[mm];
            }
        }
        if (v->orows & RS_ROW(1, 4)) v->orows |= RS_ROW(0, 2);
        if (v->orows & RS_ROW(1, 5)) v->orows |= RS_ROW(0, 1);
        v->opq = calloc(12 * (size_t)(v->n_out > 0 ? v->n_out : 1), sizeof(double));
        v->ones = calloc((size_t)(v->n_out > 0 ? v->n_out : 1), sizeof(double));
        if (!v->opq || !v->ones) {
            st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
            goto fail;
        }
        for (int o = 0; o < v->n_out; o++) v->ones[o] = 1.0;
    }
    double cut = reissner_model_cutoff(m), pass = fmin(cut, 0.45 * s->sample_rate);
    if ((st = reissner_decimator_create(v->M, v->nch, s->sample_rate,
                                        pass, 120.0, &v->dec, err)))
        goto fail;
    /* the frames pushed for output sample t are internal times 3t − (M − 1) .. 3t (M = 3): the
     * first is index 1 − M ≡ 1 (mod M), and output t is the decimated frame at index tM */
    reissner_decimator_align(v->dec, 1);
    chunk_reset(v);
    v->eleak8 = exp(-8.0 / (0.05 * s->sample_rate));
    memset(&v->unit, 0, sizeof v->unit);
    v->unit.follower = s->load_frame == REISSNER_LOAD_FOLLOWER;
    *out = v;
    return REISSNER_OK;
fail:
    rs_volterra_free(v);
    return st;
}

/* Order k's amplitude plan (fieldgrid.h's A_c[k] = Σ_{j: k_j = k} η_j coef_{j,c}, over the modes
 * active at order k): the grid's sparse entries of those modes grouped by target, each target's in
 * the grid's order (the same sums as rs_grid_amp).  The other targets stay 0 (calloc). */
static reissner_status amp_plan(rs_volterra *v, int k, char *err)
{
    const rs_grid *g = &v->ev.grid;
    const size_t nt = 6 * g->K1;
    int *on = calloc((size_t)v->n_modes + 1, sizeof(int)), *cnt = calloc(nt, sizeof(int));
    v->at_t[k] = malloc((nt > 0 ? nt : 1) * sizeof(int));
    v->at_o[k] = malloc((nt + 1) * sizeof(int));
    v->at_j[k] = malloc((size_t)(g->ne > 0 ? g->ne : 1) * sizeof(int));
    v->at_c[k] = malloc((size_t)(g->ne > 0 ? g->ne : 1) * sizeof(double));
    if (!on || !cnt || !v->at_t[k] || !v->at_o[k] || !v->at_j[k] || !v->at_c[k]) {
        free(on), free(cnt);
        return rs_error(err, REISSNER_ENOMEM, "volterra: out of memory");
    }
    for (int q = 0; q < v->nact[k]; q++) on[v->act[k][q]] = 1;
    for (int e = 0; e < g->ne; e++)
        if (on[g->ej[e]]) cnt[g->eidx[e]]++;
    int n = 0, o = 0;
    for (size_t t = 0; t < nt; t++) {
        if (!cnt[t]) continue;
        v->at_t[k][n] = (int)t, v->at_o[k][n] = o;
        for (int e = 0; e < g->ne; e++)
            if (on[g->ej[e]] && (size_t)g->eidx[e] == t)
                v->at_j[k][o] = g->ej[e], v->at_c[k][o] = g->ecoef[e], o++;
        n++;
    }
    v->at_o[k][n] = o;
    v->nat[k] = n;
    free(on), free(cnt);
    return REISSNER_OK;
}

/* The amplitudes of a modal vector x of order k into amp (6 × K1) by its plan. */
static void amp_run(const rs_volterra *v, int k, const double *restrict x, double *restrict amp)
{
    const int *restrict t = v->at_t[k], *restrict o = v->at_o[k], *restrict j = v->at_j[k];
    const double *restrict c = v->at_c[k];
    for (int i = 0; i < v->nat[k]; i++) {
        double a = 0;
        for (int e = o[i]; e < o[i + 1]; e++) a += c[e] * x[j[e]];
        amp[t[i]] = a;
    }
}

/* The per-wavenumber amplitudes of order k's η, η̇, η̈ (every grid shares them: same basis), as
 * far as the field rows `rows` read them (η for u, u′, u″; η̇ for u̇; η̈ for ü). */
static void order_amp(rs_volterra *v, int k, unsigned long rows)
{
    const size_t K1 = v->K1;
    const size_t nm = (size_t)v->n_modes;
    const double *x = v->x + (size_t)(k - 1) * nm, *xd = v->v + (size_t)(k - 1) * nm,
                 *xa = v->acc + (size_t)(k - 1) * nm;
    double *a = v->amp + (size_t)(k - 1) * 18 * K1;

    if (rows & (RS_ROWS_FIELD(0) | RS_ROWS_FIELD(1) | RS_ROWS_FIELD(2)))
        amp_run(v, k, x, a);
    if (rows & RS_ROWS_FIELD(3)) amp_run(v, k, xd, a + 6 * K1);
    if (rows & RS_ROWS_FIELD(4)) amp_run(v, k, xa, a + 12 * K1);
}

/* After order k's state changed: its amplitudes (for every grid's rows) and, with `fields`, its
 * rows on the strategy's grid with the strains formed (what the sources of the orders above
 * read). */
static void order_grid(rs_volterra *v, int k, int fields);

/* Fields of order k (1-based) on grid g into dst from the current amplitudes: the given rows. */
static void order_fields(rs_volterra *v, const rs_grid *g, int k, double *dst, unsigned long rows)
{
    const size_t K1 = v->K1;
    const double *a = v->amp + (size_t)(k - 1) * 18 * K1;
    if (rows) rs_grid_fields_rows(g, a, a + 6 * K1, a + 12 * K1, dst, rows);
}

static void order_grid(rs_volterra *v, int k, int fields)
{
    order_amp(v, k, v->ev.rows[k] | v->lrows | v->orows);
    if (fields) v->strat->fields(&v->ev, k, v->amp + (size_t)(k - 1) * 18 * v->K1);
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
    const size_t nl = (size_t)v->lgrid.np;
    v->strat->source(&v->ev, nord, v->r);
    if (F != 0) {
        /* load term: −∫ φ·(dexp_{-u}ᵀ W)_n on the load nodes, W of the order-1 load F (τ, f) */
        for (int k = 1; k < nord; k++)
            order_fields(v, &v->lgrid, k, v->lfld + (size_t)(k - 1) * 30 * nl, v->lrows);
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
        for (int j = 0; j < v->n_modes; j++) v->r[j] += rl[j];
    }
    for (int j = 0; j < v->n_modes; j++) v->r[j] = -v->r[j];
    /* The renormalised order 3 (D27): η̈3 + 2σ η̇3 + ω² η3 = g3(η1, η2) + (Ω_F² − ω²) η1, the
     * resonant part of g3 (−Σ_{j feeds} Γ_kj A_j² η1_k, which the order-1 resonators carry as
     * their glide) taken back, so that order 3 is the fast, non-resonant correction. */
    if (nord == 3)
        for (int q = 0; q < v->nrn3; q++) {
            const int j = v->rn3[q];
            v->r[j] += v->tb[j] * v->x[j];
        }
}

reissner_status rs_volterra_retune(rs_volterra *v, const reissner_scene *s2, const double *proj,
                                   const double *outc, const double *sig, char *err)
{
    const int n = v->n_modes;
    /* σ_j ≥ 0 and finite (checked by the caller): the designs cannot fail */
    const int nm = v->n_model;
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &v->mb->modes[j];
        const int jm = v->full[j];
        v->proj[j] = proj[jm];
        v->sig[j] = sig[jm];
        for (int o = 0; o < v->n_out; o++) v->outc[(size_t)o * n + j] = outc[(size_t)o * nm + jm];
        if (!md->dynamic) continue;
        reissner_status st;
        if ((st = reissner_resonator_design(v->om1[j], sig[jm], v->hi, v->sc->excite_hold,
                                            &v->res1[j], err)) ||
            (st = reissner_resonator_design(md->omega, sig[jm], v->hi,
                                            v->sc->synth_hold == REISSNER_HOLD_CUBIC ? REISSNER_HOLD_FOH : v->sc->synth_hold,
                                            &v->resn[j], err)) ||
            (v->cubic && (st = cubic_weights(v, j, sig[jm], err))))
            return st;
    }
    /* the load nodes move with the load; the output points with the outputs */
    const double L = v->beam.L, dX = (s2->excite_position - v->xe) * L;
    if (dX != 0) {
        for (int i = 0; i < v->lgrid.np; i++) v->lgrid.X[i] += dX;
        rs_grid_set_points(&v->lgrid, v->lgrid.X);
        v->xe = s2->excite_position;
    }
    double Xo[REISSNER_MAX_OUTPUTS];
    for (int o = 0; o < v->n_out; o++)
        Xo[o] = s2->outputs[o].kind == REISSNER_OUT_SUPPORT ? 0.0 : s2->outputs[o].position * L;
    if (v->n_out > 0) rs_grid_set_points(&v->ogrid, Xo);
    return REISSNER_OK;
}

void rs_volterra_source_at(rs_volterra *v, int nord, const double *x, const double *xd,
                           const double *xa, double F, double *g)
{
    const size_t nm = (size_t)v->n_modes, nf = (size_t)v->n_model;
    for (int k = 1; k < nord; k++)
        for (int q = 0; q < v->nact[k]; q++) {
            const size_t i = (size_t)v->act[k][q], j = (size_t)v->full[i], o = (size_t)(k - 1);
            v->x[o * nm + i] = x[o * nf + j];
            v->v[o * nm + i] = xd[o * nf + j];
            v->acc[o * nm + i] = xa[o * nf + j];
        }
    for (int k = 1; k < nord; k++) order_grid(v, k, 1);
    source(v, nord, F);
    for (size_t j = 0; j < nf; j++) g[j] = 0.0;
    for (size_t i = 0; i < nm; i++) g[v->full[i]] = v->r[i];
    rs_volterra_reset(v);
}

/* Advance order k's bank over one internal step with sources g0 (start) and g1 (end). */
static void bank_advance(rs_volterra *v, int k, const reissner_resonator *res, const double *g0,
                         const double *g1)
{
    const size_t nm = (size_t)v->n_modes;
    double *x = v->x + (size_t)(k - 1) * nm, *xd = v->v + (size_t)(k - 1) * nm,
           *xa = v->acc + (size_t)(k - 1) * nm;
    const int *act = v->act[k];
    for (int q = 0; q < v->nact[k]; q++) {
        const int j = act[q];
        const reissner_mode *md = &v->mb->modes[j];
        if (md->dynamic) {
            reissner_resonator_step(&res[j], &x[j], &xd[j], g0[j], g1[j]);
            /* order 1 at the Ω² in force (renormalised: rs_volterra_set_omega1), ω² above */
            const double w2 = k == 1 ? v->w2m[j] : md->omega * md->omega;
            xa[j] = g1[j] - 2.0 * v->sig[j] * xd[j] - w2 * x[j];
        } else if (md->omega > 0 && !v->sc->no_quasistatic) {
            /* quasi-static: η = g/ω², and at orders ≥ 2 (whose axial modes carry most of the
             * stretching) its rates from the held source: η̇ = ġ/ω² with ġ the FOH slope
             * (g1 − g0)/h, η̈ the change of that slope over the step (a backward difference).
             * At order 1 (p Ḟ/ω² of the MHz shear branch) the rates are left out.  (The next
             * term below resonance, −(g̈ + 2σ ġ)/ω⁴, from these backward differences cost the
             * 8-mode scene's order-2 support.f1 4 dB at M = 1, 0.1 N, against the reference;
             * the cubic chunks' asymptotic modes, kind 3, take it from the cubic.) */
            x[j] = g1[j] / (md->omega * md->omega);
            if (k >= 2) {
                double rate = (g1[j] - g0[j]) * v->fsi / (md->omega * md->omega);
                xa[j] = (rate - xd[j]) * v->fsi;
                xd[j] = rate;
            } else {
                xd[j] = xa[j] = 0.0;
            }
        } else { /* dropped (synth.quasistatic = off) */
            x[j] = xd[j] = xa[j] = 0.0;
        }
    }
}

/* The derivative order an output's linear term reads (η, η̇, η̈; a support output η). */
static int out_deriv(const rs_volterra *v, int o)
{
    const reissner_output *ou = &v->sc->outputs[o];
    return ou->kind == REISSNER_OUT_SUPPORT ? 0 : ou->deriv;
}

/* The linear term of order k of every output at the current state (η_k, or its rates for .vel,
 * .acc; a support output reads η_k): yl[o]. */
static void out_lin(const rs_volterra *v, int k, double *yl)
{
    const int n = v->n_modes; /* the modes active at order k carry its state */
    for (int o = 0; o < v->n_out; o++) {
        const double *c = v->outc + (size_t)o * n;
        const int d = out_deriv(v, o);
        const double *src = (d == 0 ? v->x : d == 1 ? v->v : v->acc) + (size_t)(k - 1) * n;
        const int *act = v->act[k];
        double a = 0;
        for (int q = 0; q < v->nact[k]; q++) a += c[act[q]] * src[act[q]];
        yl[o] = a;
    }
}

/* The compiled polynomial part of order k of every output (outputs.c: x and the support; 0 for
 * u outputs) from the orders below on the output grid (v->ofld current): yp[o]. */
static void out_poly(rs_volterra *v, int k, double *yp)
{
    const size_t no = (size_t)v->ogrid.np;
    for (int o = 0; o < v->n_out; o++) {
        yp[o] = 0.0;
        if (v->sc->outputs[o].kind == REISSNER_OUT_U) continue;
        rs_wpoly_eval(&v->opoly[o][k], v->ofld, no, no, v->ones, v->opq);
        yp[o] = v->opq[o];
    }
}

/* Order-k parts (k ≥ 2) of every output at the current state into y (n_out × N, order 1's slot
 * 0), the polynomial parts also into v->ypoly (for the cubic chunks' history). */
static void outputs(rs_volterra *v, double *y)
{
    const int N = v->N, no = v->n_out;
    double yl[REISSNER_MAX_OUTPUTS];
    for (int k = 2; k <= N; k++) {
        double *yp = v->ypoly + (size_t)k * (no > 0 ? no : 1);
        out_lin(v, k, yl);
        out_poly(v, k, yp);
        for (int o = 0; o < no; o++) y[(size_t)o * (N - 1) + k - 2] = yl[o] + yp[o];
    }
}

/* The output grid's fields of orders 1..upto (strains formed), for the compiled outputs. */
static void output_fields(rs_volterra *v, int upto)
{
    if (!v->orows) return;
    const size_t no = (size_t)v->ogrid.np;
    for (int k = 1; k <= upto; k++) {
        double *f = v->ofld + (size_t)(k - 1) * 30 * no;
        order_fields(v, &v->ogrid, k, f, v->orows);
        rs_wpoly_strain(f, no, no, v->beam.lambda);
    }
}

/* One internal-rate frame (n_out × N) into the decimator; a decimated output goes to the FIFO. */
static void push_frame(rs_volterra *v, const double *frame)
{
    const size_t S = (size_t)v->nch;
    if (reissner_decimator_push(v->dec, frame, v->ydec)) {
        memcpy(v->fifo + (size_t)(v->fw % v->FN) * S, v->ydec, S * sizeof(double));
        v->fw++;
    }
}

/* The order-1 states of the active modes: save to / restore from chunk slot jj. */
static void order1_slot(rs_volterra *v, int jj, int save)
{
    const int na = v->nact[1];
    double *c = v->c1 + (size_t)jj * 3 * (size_t)na;
    for (int q = 0; q < na; q++) {
        const int j = v->act[1][q];
        if (save) c[q] = v->x[j], c[na + q] = v->v[j], c[2 * na + q] = v->acc[j];
        else v->x[j] = c[q], v->v[j] = c[na + q], v->acc[j] = c[2 * na + q];
    }
}

/* The order-1 states of the active modes at a lazy chunk's start: save to / restore from c1s. */
static void order1_start(rs_volterra *v, int save)
{
    const int na = v->nact[1];
    double *c = v->c1s;
    for (int q = 0; q < na; q++) {
        const int j = v->act[1][q];
        if (save) c[q] = v->x[j], c[na + q] = v->v[j], c[2 * na + q] = v->acc[j];
        else v->x[j] = c[q], v->v[j] = c[na + q], v->acc[j] = c[2 * na + q];
    }
}

/* One internal step of order 1 with the input silent over it and over the step before (its
 * quasi-static modes are 0 already and stay 0): the free resonators, η̈ = −2σ η̇ − ω² η.  The
 * same numbers as bank_advance with zero sources (adding the zero input terms changes no bit). */
static void silent_step(rs_volterra *v)
{
    const int *restrict dyn = v->dyn1;
    const reissner_resonator *restrict res = v->res1;
    const double *restrict sig = v->sig, *restrict w2 = v->w2m;
    double *restrict x = v->x, *restrict xd = v->v, *restrict xa = v->acc;
    for (int q = 0; q < v->ndyn1; q++) {
        const int j = dyn[q];
        const double *ph = res[j].phi, x0 = x[j], v0 = xd[j];
        const double xn = ph[0] * x0 + ph[1] * v0, vn = ph[2] * x0 + ph[3] * v0;
        x[j] = xn, xd[j] = vn;
        xa[j] = -(2.0 * sig[j] * vn) - w2[j] * xn;
    }
}

/* A lazy chunk's slots 0..upto−1 regenerated when a replay needs them: the current state (after
 * step upto − 1, silent: no jump) is slot upto − 1; the others by its silent steps again from
 * the chunk's start (the same arithmetic: the same numbers). */
static void lazy_fill(rs_volterra *v, int upto)
{
    order1_slot(v, upto - 1, 1);
    order1_start(v, 0);
    for (int jj = 0; jj + 1 < upto; jj++) {
        silent_step(v);
        order1_slot(v, jj, 1);
    }
    order1_slot(v, upto - 1, 0);
    v->lazy = 0;
    v->lazy_fills++;
}

unsigned long rs_volterra_lazy(rs_volterra *v, int on)
{
    if (on >= 0) v->nolazy = !on;
    return v->lazy_fills;
}

/* A ZOH input's jump from Fb to Fout at a sample instant, order 1: η̈ of the resonators and η of
 * the quasi-static modes jump with p (Fout − Fb). */
static void order1_jump(rs_volterra *v, double Fb, double Fout)
{
    for (int q = 0; q < v->nact[1]; q++) {
        const int j = v->act[1][q];
        const reissner_mode *md = &v->mb->modes[j];
        double d = v->proj[j] * (Fout - Fb);
        if (md->dynamic) v->acc[j] += d;
        else if (md->omega > 0 && !v->sc->no_quasistatic) v->x[j] += d / (md->omega * md->omega);
    }
}

/* The chunk's D steps of orders 2..N one by one, the FOH of the sources (the exact replay of the
 * steps: order 1 from the saved states, the input's jumps at the sample instants). */
static void chunk_steps(rs_volterra *v, double *prof_tp)
{
    const int N = v->N, nm = v->n_modes;
    double prof_t = *prof_tp;
    for (int jj = 0; jj < v->D; jj++) {
        const double Fb = v->cF[2 * jj], Fout = v->cF[2 * jj + 1];
        order1_slot(v, jj, 0);
        order_grid(v, 1, N > 1);
        PROF_MARK(RS_PROF_FIELDS);
        for (int k = 2; k <= N; k++) {
            source(v, k, Fb);
            PROF_MARK(RS_PROF_SOURCES);
            double *gsk = v->gs + (size_t)(k - 1) * nm;
            bank_advance(v, k, v->resn, gsk, v->r);
            memcpy(gsk, v->r, (size_t)nm * sizeof(double));
            PROF_MARK(RS_PROF_RESONATORS);
            if (k < N) {
                order_grid(v, k, 1);
                PROF_MARK(RS_PROF_FIELDS);
            }
        }
        /* A held (ZOH) input jumps from Fb to Fout at the sample instant: η̈ and the
         * quasi-static modes of order 1 jump with it, and so do the sources of the higher
         * orders (they contain f and ü, §6).  Move every order to its right limit: the
         * outputs are those at t_n after F[n], and the next step starts from it, its
         * internal sources from their right limits (the FOH of g_n joins the right limit at
         * the step's start to the left limit at its end). */
        if (Fout != Fb) {
            order1_jump(v, Fb, Fout);
            order_grid(v, 1, N > 1);
            for (int k = 2; k <= N; k++) {
                source(v, k, Fout);
                double *gsk = v->gs + (size_t)(k - 1) * nm, *x = v->x + (size_t)(k - 1) * nm,
                       *xd = v->v + (size_t)(k - 1) * nm, *xa = v->acc + (size_t)(k - 1) * nm;
                memcpy(gsk, v->r, (size_t)nm * sizeof(double));
                for (int q = 0; q < v->nact[k]; q++) {
                    const int j = v->act[k][q];
                    const reissner_mode *md = &v->mb->modes[j];
                    if (md->dynamic)
                        xa[j] = v->r[j] - 2.0 * v->sig[j] * xd[j] - md->omega * md->omega * x[j];
                    else
                        x[j] = md->omega > 0 && !v->sc->no_quasistatic
                                   ? v->r[j] / (md->omega * md->omega)
                                   : 0.0;
                }
                if (k < N) order_grid(v, k, 1);
            }
            PROF_MARK(RS_PROF_SOURCES);
        }
        output_fields(v, N - 1);
        outputs(v, v->ybuf);
        PROF_MARK(RS_PROF_OUTPUTS);
        push_frame(v, v->ybuf);
        PROF_MARK(RS_PROF_DECIMATION);
    }
    *prof_tp = prof_t;
}

/* Order k's source at the history's evaluation i (0 the oldest .. 3 the newest). */
static const double *gh_at(const rs_volterra *v, int k, int i)
{
    return v->gh + ((size_t)k * 4 + (size_t)((v->gring[k] + i) & 3)) * (size_t)v->n_modes;
}

/* Order k's newest source g into the ring (over the oldest). */
static void gh_push(rs_volterra *v, int k, const double *g)
{
    memcpy(v->gh + ((size_t)k * 4 + (size_t)v->gring[k]) * (size_t)v->n_modes, g,
           (size_t)v->n_modes * sizeof(double));
    v->gring[k] = (v->gring[k] + 1) & 3;
}

/* Shift a 4-deep history of `len` values (oldest first) and put `now` last. */
static void hist_push(double *h, size_t len, const double *now)
{
    memmove(h, h + len, 3 * len * sizeof(double));
    memcpy(h + 3 * len, now, len * sizeof(double));
}

/* The output sums of order k's quasi-static and asymptotic modes (kinds 1, 3) for a source g:
 * per output o, s[3o] = Σ c g/ω², s[3o+1] = Σ_{kind 3} c 2σ g/ω⁴, s[3o+2] = Σ_{kind 3} c g/ω⁴
 * (D12: η = g/ω² for kind 1, as in the replay; D23: η = (g − (g̈ + 2σ ġ)/ω²)/ω², the response
 * below resonance, for kind 3; so an output's η^(d) part is Σ_i L_i^(d) s0_i − L_i^(d+1) s1_i −
 * L_i^(d+2) s2_i over the four evaluations). */
static void qs_sums(const rs_volterra *v, int k, const double *g, double *s)
{
    const int n = v->n_modes, no = v->n_out;
    const int *act = v->act[k], *cq = v->cqs[k];
    const unsigned char *kind = v->ckind[k];
    const double *cw2 = v->cw2[k];
    for (int o = 0; o < no; o++) {
        const double *c = v->outc + (size_t)o * n;
        double s0 = 0, s1 = 0, s2 = 0;
        for (int i = 0; i < v->ncqs[k]; i++) {
            const int q = cq[i], j = act[q];
            const double a = c[j] * g[j] / cw2[q];
            s0 += a;
            if (kind[q] == 3) {
                const double b = a / cw2[q];
                s1 += 2.0 * v->sig[j] * b;
                s2 += b;
            }
        }
        s[3 * o] = s0, s[3 * o + 1] = s1, s[3 * o + 2] = s2;
    }
}

/* A silent chunk (D12): per order 2..N one source evaluation at the chunk's end, then its D steps
 * by the cubic through the last four evaluations: the resonators (kind 0) integrate it exactly
 * (W); the quasi-static and asymptotic modes (kinds 1, 3) follow it, their states set at the
 * chunk's end and their output parts interpolated from the histories' sums (qs_sums); the
 * outputs' polynomial parts interpolated by the same cubic. */
static void chunk_cubic(rs_volterra *v, double *prof_tp)
{
    const int N = v->N, nm = v->n_modes, D = v->D, no = v->n_out;
    const size_t no1 = (size_t)(no > 0 ? no : 1);
    double prof_t = *prof_tp;
    order_grid(v, 1, 1);
    output_fields(v, 1);
    PROF_MARK(RS_PROF_FIELDS);
    for (int k = 2; k <= N; k++) {
        source(v, k, 0.0);
        double *yh = v->yh + (size_t)k * 4 * no1, *qh = v->qh + (size_t)k * 4 * 3 * no1;
        gh_push(v, k, v->r);
        memcpy(v->gs + (size_t)(k - 1) * nm, v->r, (size_t)nm * sizeof(double));
        double yp[REISSNER_MAX_OUTPUTS], sq[3 * REISSNER_MAX_OUTPUTS];
        out_poly(v, k, yp);
        hist_push(yh, no1, yp);
        qs_sums(v, k, v->r, sq);
        hist_push(qh, 3 * no1, sq);
        PROF_MARK(RS_PROF_SOURCES);
        double *x = v->x + (size_t)(k - 1) * nm, *xd = v->v + (size_t)(k - 1) * nm,
               *xa = v->acc + (size_t)(k - 1) * nm;
        const double *g0 = gh_at(v, k, 0), *g1 = gh_at(v, k, 1), *g2 = gh_at(v, k, 2),
                     *g3 = gh_at(v, k, 3);
        const int *dyn = v->cdyn[k], nd = v->ncdyn[k];
        for (int jj = 0; jj < D; jj++) {
            const double *l = v->ld[0][jj];
            for (int q = 0; q < nd; q++) {
                const int j = dyn[q];
                const double gi = l[0] * g0[j] + l[1] * g1[j] + l[2] * g2[j] + l[3] * g3[j];
                const double *ph = v->resn[j].phi;
                const double *w = v->W + ((size_t)j * D + jj) * 8;
                const double xn = ph[0] * x[j] + ph[1] * xd[j] + w[0] * g0[j] + w[2] * g1[j] +
                                  w[4] * g2[j] + w[6] * g3[j];
                const double vn = ph[2] * x[j] + ph[3] * xd[j] + w[1] * g0[j] + w[3] * g1[j] +
                                  w[5] * g2[j] + w[7] * g3[j];
                const double om = v->mb->modes[j].omega;
                x[j] = xn, xd[j] = vn;
                xa[j] = gi - 2.0 * v->sig[j] * vn - om * om * xn;
            }
            for (int o = 0; o < no; o++) {
                const double *c = v->outc + (size_t)o * nm;
                const int d = out_deriv(v, o);
                const double *src = d == 0 ? x : d == 1 ? xd : xa;
                double a = 0;
                for (int q = 0; q < nd; q++) a += c[dyn[q]] * src[dyn[q]];
                const double *L0 = v->ld[d][jj], *L1 = v->ld[d + 1][jj], *L2 = v->ld[d + 2][jj];
                for (int i = 0; i < 4; i++) {
                    const double *si = qh + (size_t)i * 3 * no1 + 3 * (size_t)o;
                    a += L0[i] * si[0] - L1[i] * si[1] - L2[i] * si[2];
                }
                v->ylin[(size_t)jj * v->nch + (size_t)o * (N - 1) + k - 2] = a;
            }
        }
        /* the chunk's end: the quasi-static and asymptotic states from the cubic there */
        {
            const double *l0 = v->ld[0][D - 1], *l1 = v->ld[1][D - 1], *l2 = v->ld[2][D - 1],
                         *l3 = v->ld[3][D - 1];
            const unsigned char *kind = v->ckind[k];
            const double *cw2 = v->cw2[k];
            for (int i = 0; i < v->ncqs[k]; i++) {
                const int q = v->cqs[k][i], j = v->act[k][q];
                double gd[4];
                for (int e = 0; e < 4; e++) {
                    const double *le = e == 0 ? l0 : e == 1 ? l1 : e == 2 ? l2 : l3;
                    gd[e] = le[0] * g0[j] + le[1] * g1[j] + le[2] * g2[j] + le[3] * g3[j];
                }
                const double iw = 1.0 / cw2[q];
                if (kind[q] == 1) { /* quasi-static, as bank_advance */
                    x[j] = gd[0] * iw, xd[j] = gd[1] * iw, xa[j] = gd[2] * iw;
                } else {
                    const double s2 = 2.0 * v->sig[j];
                    x[j] = (gd[0] - (gd[2] + s2 * gd[1]) * iw) * iw;
                    xd[j] = (gd[1] - (gd[3] + s2 * gd[2]) * iw) * iw;
                    xa[j] = (gd[2] - s2 * gd[3] * iw) * iw;
                }
            }
        }
        PROF_MARK(RS_PROF_RESONATORS);
        if (k < N) {
            order_grid(v, k, 1);
            output_fields(v, k);
            PROF_MARK(RS_PROF_FIELDS);
        }
    }
    for (int jj = 0; jj < D; jj++) {
        const double *l = v->ld[0][jj];
        double *fr = v->ybuf;
        for (int o = 0; o < no; o++) {
            for (int k = 2; k <= N; k++) {
                const double *yh = v->yh + (size_t)k * 4 * no1;
                const size_t c = (size_t)o * (N - 1) + k - 2;
                fr[c] = v->ylin[(size_t)jj * v->nch + c] +
                                            (l[0] * yh[o] + l[1] * yh[no1 + o] +
                                             l[2] * yh[2 * no1 + o] + l[3] * yh[3 * no1 + o]);
            }
        }
        PROF_MARK(RS_PROF_OUTPUTS);
        push_frame(v, fr);
        PROF_MARK(RS_PROF_DECIMATION);
    }
    *prof_tp = prof_t;
}

/* A chunk is complete: cubic if the input has been silent over the four evaluations' span, else
 * the FOH replay; then the history takes the sources and output parts at its end. */
/* At a switch between the FOH replay and the cubic: move the resonators of orders ≥ 2 off
 * (sign −1) or onto (+1) the FOH's steady bias, δ g'' with g'' of the cubic through the history
 * at its newest point (D12).  The asymptotic modes (kind 3) are resonators only in the replay:
 * onto the bias with it; off it they take the cubic's asymptotic state at the chunk's end. */
static void foh_bias(rs_volterra *v, double sign)
{
    const int nm = v->n_modes, D = v->D;
    const double *l = v->ld[2][D - 1], *l3 = v->ld[3][D - 1];
    for (int k = 2; k <= v->N; k++) {
        const double *h0 = gh_at(v, k, 0), *h1 = gh_at(v, k, 1), *h2 = gh_at(v, k, 2),
                     *h3 = gh_at(v, k, 3);
        double *x = v->x + (size_t)(k - 1) * nm, *xd = v->v + (size_t)(k - 1) * nm;
        for (int q = 0; q < v->nact[k]; q++) {
            const int j = v->act[k][q], kind = v->ckind[k][q];
            if (!(kind == 0 || (kind == 3 && sign > 0))) continue;
            const double g2 = l[0] * h0[j] + l[1] * h1[j] + l[2] * h2[j] + l[3] * h3[j];
            const double g3 = l3[0] * h0[j] + l3[1] * h1[j] + l3[2] * h2[j] + l3[3] * h3[j];
            const double *f = v->fb + 4 * (size_t)j;
            x[j] += sign * (f[0] * g2 + f[2] * g3);
            xd[j] += sign * (f[1] * g2 + f[3] * g3);
        }
    }
}

static void chunk_run(rs_volterra *v, double *prof_t)
{
    if (v->cubic && v->quiet >= 3ul * (unsigned long)v->D + 2ul) {
        if (!v->was_cubic) foh_bias(v, -1.0);
        v->was_cubic = 1;
        chunk_cubic(v, prof_t);
        v->lazy = 0;
        return;
    }
    if (v->lazy) lazy_fill(v, v->D);
    if (v->was_cubic) foh_bias(v, 1.0);
    v->was_cubic = 0;
    chunk_steps(v, prof_t);
    if (!v->cubic) return;
    const int nm = v->n_modes, no = v->n_out;
    const size_t no1 = (size_t)(no > 0 ? no : 1);
    for (int k = 2; k <= v->N; k++) {
        gh_push(v, k, v->gs + (size_t)(k - 1) * nm);
        hist_push(v->yh + (size_t)k * 4 * no1, no1, v->ypoly + (size_t)k * no1);
        double sq[3 * REISSNER_MAX_OUTPUTS];
        qs_sums(v, k, v->gs + (size_t)(k - 1) * nm, sq);
        hist_push(v->qh + (size_t)k * 4 * 3 * no1, 3 * no1, sq);
    }
}

void rs_volterra_set_omega1(rs_volterra *v, const double *om2, const double *om2f)
{
    for (int q = 0; q < v->ndyn1; q++) {
        const int j = v->dyn1[q];
        const double W2 = om2[v->full[j]];
        if (W2 > 0 && isfinite(W2)) v->w2p[j] = W2;
    }
    if (!om2f) om2f = om2;
    for (int q = 0; q < v->nrn3; q++) {
        const int j = v->rn3[q];
        const double W2 = om2f[v->full[j]];
        if (isfinite(W2)) v->tbp[j] = W2 - v->mb->modes[j].omega * v->mb->modes[j].omega;
    }
    v->w1pending = 1;
}

/* The pending Ω² at a chunk's start (ph = 0): the order-1 resonators redesigned at h/M (D8) where
 * Ω² changed, so that the chunk's replay and its lazy regeneration (silent_step, which read res1
 * and w2m) step with the coefficients the real-time steps used.  No allocation. */
static void omega1_apply(rs_volterra *v)
{
    for (int q = 0; q < v->ndyn1; q++) {
        const int j = v->dyn1[q];
        const double W2 = v->w2p[j];
        if (W2 == v->w2m[j]) continue;
        const reissner_mode *md = &v->mb->modes[j];
        const double om = W2 == md->omega * md->omega ? md->omega : sqrt(W2);
        reissner_resonator r;
        /* finite, Ω > 0, σ ≥ 0: the design cannot fail; if it did, the old one is kept */
        if (reissner_resonator_design(om, v->sig[j], v->hi, v->sc->excite_hold, &r, NULL))
            continue;
        v->res1[j] = r;
        v->w2m[j] = W2;
        v->om1[j] = om;
    }
    for (int q = 0; q < v->nrn3; q++) v->tb[v->rn3[q]] = v->tbp[v->rn3[q]];
    v->w1pending = 0;
}

reissner_status rs_volterra_process(rs_volterra *v, const double *in, double *const *out,
                                    double *const *out_orders, size_t n_samples,
                                    unsigned long *faults)
{
    const int N = v->N, M = v->M, nm = v->n_modes;
    const size_t S = (size_t)v->nch;
    reissner_status st = REISSNER_OK;
    double *g1 = v->g1;
    for (size_t t = 0; t < n_samples; t++) {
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
            double prof_t = v->prof ? prof_now() : 0.0;
            double ta = (double)(sub - 1) / M, tb = (double)sub / M;
            double Fa = foh ? f0 + (f - f0) * ta : f0, Fb = foh ? f0 + (f - f0) * tb : f0;
            /* right limit at the sample instant for the outputs (ZOH jumps to f there) */
            double Fout = sub == M ? f : Fb;
            /* order 1, in real time; its state before the jump saved for the chunk (a chunk
             * silent so far saves only its start: lazy_fill) */
            const int silent = Fa == 0 && Fb == 0 && Fout == 0 && v->quiet > 0;
            if (v->ph == 0 && v->w1pending) omega1_apply(v);
            if (v->ph == 0 && v->cubic && silent && !v->nolazy) {
                v->lazy = 1;
                order1_start(v, 1);
            } else if (v->lazy && !silent) {
                lazy_fill(v, v->ph);
            }
            if (silent) {
                silent_step(v);
            } else {
                double *gs1 = v->gs;
                for (int q = 0; q < v->nact[1]; q++) {
                    const int j = v->act[1][q];
                    gs1[j] = v->proj[j] * Fa, g1[j] = v->proj[j] * Fb;
                }
                bank_advance(v, 1, v->res1, gs1, g1);
            }
            if (!v->lazy) order1_slot(v, v->ph, 1);
            v->cF[2 * v->ph] = Fb, v->cF[2 * v->ph + 1] = Fout;
            if (Fout != Fb) order1_jump(v, Fb, Fout);
            if (Fa != 0 || Fb != 0 || Fout != 0) v->quiet = 0;
            else if (v->quiet < 1000000ul) v->quiet++;
            PROF_MARK(RS_PROF_RESONATORS);
            if (++v->ph == v->D) {
                v->ph = 0;
                chunk_run(v, &prof_t);
            }
            v->prof_steps++;
        }
        v->fprev = f;
        /* the output sample t of orders ≥ 2: the FIFO's oldest (Lx samples late besides the
         * decimator's delay) */
        {
            const double *yd = v->fifo + (size_t)(v->fr % v->FN) * S;
            v->fr++;
            for (int o = 0; o < v->n_out; o++) {
                double sum = 0;
                for (int k = 1; k < N; k++) {
                    double y = yd[(size_t)o * (N - 1) + k - 1];
                    sum += y;
                    if (out_orders) out_orders[(size_t)o * N + k][t] = y;
                }
                if (out) out[o][t] += sum;
            }
        }
        /* every 8 output samples: the modal energy norm of each order, leaky-averaged
         * (convergence margin, §5; the pole per 8 samples), and the flush of decayed states to
         * exact zero before they (or the products of the order-n sources, up to cubes: 1e-300)
         * turn subnormal (robustness: issue #9; a state decays by far less than 1e-100 in 8
         * samples) */
        if ((++v->tick & 7u) == 0) {
            for (int k = 1; k <= N && k <= 3; k++) {
                const double *x = v->x + (size_t)(k - 1) * nm, *xd = v->v + (size_t)(k - 1) * nm;
                double e = 0;
                for (int j = 0; j < nm; j++) {
                    double w = v->mb->modes[j].omega;
                    e += w * w * x[j] * x[j] + xd[j] * xd[j];
                }
                v->enorm[k] = v->eleak8 * v->enorm[k] + (1.0 - v->eleak8) * e;
                if (v->enorm[k] < 1e-250) v->enorm[k] = 0;
            }
            rs_flush_tiny(v->x, v->v, v->acc, (size_t)N * nm, 1e-100);
        }
    }
    /* non-finite states or outputs: back to silence, report */
    const double *st2[2] = {v->x, v->v};
    const int ok = rs_all_finite(st2, 2, (size_t)N * nm) &&
                   (!out || rs_all_finite((const double *const *)out, v->n_out, n_samples)) &&
                   (!out_orders ||
                    rs_all_finite((const double *const *)out_orders, v->n_out * N, n_samples));
    if (!ok) {
        rs_volterra_reset(v);
        for (int o = 0; o < v->n_out; o++) {
            if (out) memset(out[o], 0, n_samples * sizeof(double));
            if (out_orders)
                for (int k = 0; k < N; k++) memset(out_orders[(size_t)o * N + k], 0, n_samples * sizeof(double));
        }
        (*faults)++;
        st = REISSNER_ENUM;
    }
    return st;
}

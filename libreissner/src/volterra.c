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
 * decimator.  Evaluation strategies (rs_volterra_strategy): Gauss–Legendre quadrature (any twist
 * BC) or FFTW r2r transforms on a uniform grid (exact when the sin/cos parity holds); either way
 * the pointwise algebra is the compiled polynomial of wpoly.h. */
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
#include "vruntime.h"
#include "wpoly.h"

struct rs_volterra {
    const reissner_model *m;
    const reissner_modal *mb;
    const reissner_scene *sc;
    reissner_beam beam;
    int N, M, n, n_out;
    double fsi, hi;
    reissner_resonator *res1, *resn; /* per mode at hi: input hold (order 1), synth hold */
    double *proj, *sig;             /* p_j, σ_j (the light settings in force) */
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
    double xe;                      /* the load's position (fraction of the length) */
    reissner_jetload unit;
    double enorm[4], eleak; /* leaky averages of the modal energy norm per order, and the pole */
    rs_wpoly wp[4];         /* compiled order-n weak vectors (n = 2, 3) */
    /* strategy tensor (order 2): g_2,j = −Σ_e T_e ξ_a[i_e] ξ_b[k_e], ξ = η, η̇ or η̈ of order 1 */
    int ntens, *tj, *ti, *tk;
    unsigned char *tka, *tkb;
    double *tval;
    unsigned long rows[4];  /* per order: the field rows the quadrature grid needs */
    unsigned long orows;    /* the rows the output points need (u, u′ for x and support) */
    unsigned long lrows;    /* the rows the load nodes need (u) */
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
    const rs_grid *g = &v->grid;
    const double np = g->np;
    /* a real transform of the doubled (even/odd extended) sequence: ~2.5 n log2 n flops */
    const double n2 = 2.0 * (g->nint > 0 ? g->nint : 1), tf = 2.5 * n2 * log2(n2);
    int ndyn = 0;
    for (int j = 0; j < v->n; j++) ndyn += v->mb->modes[j].dynamic;
    for (int i = 0; i < RS_PROF_N; i++) ops[i] = 0;
    /* resonators: 4 state coefficients + 4 input coefficients + the acceleration (D8) */
    ops[RS_PROF_RESONATORS] = N * (20.0 * ndyn + 2.0 * (v->n - ndyn));
    for (int m = 1; m <= N; m++) {
        unsigned long r = v->rows[m];
        int nrows = 0;
        for (int b = 0; b < 30; b++) nrows += (r >> b) & 1u;
        if (m < N) {
            int arrays = ((r & (RS_ROWS_FIELD(0) | RS_ROWS_FIELD(1))) != 0) +
                         ((r & RS_ROWS_FIELD(3)) != 0) + ((r & RS_ROWS_FIELD(4)) != 0);
            ops[RS_PROF_FIELDS] += 2.0 * g->ne * arrays +
                                   nrows * (g->nint > 0 ? tf : 2.0 * (double)g->K1 * np);
        }
        if (m >= 2) {
            const rs_wpoly *w = &v->wp[m];
            double pw = 0;
            int prow = 0;
            for (int t = 0; t < w->nterm; t++) pw += w->fm[t][2] ? 4 : 3;
            for (int o = 0; o < 12; o++) prow += w->outs[o];
            ops[RS_PROF_SOURCES] += np * (pw + prow) +
                                    prow * (g->nint > 0 ? tf : 4.0 * (double)g->K1 * np) +
                                    2.0 * g->ne;
        }
    }
    int orows = 0;
    for (int b = 0; b < 30; b++) orows += (v->orows >> b) & 1u;
    ops[RS_PROF_OUTPUTS] = N * (2.0 * orows * (double)g->K1 * v->ogrid.np + 2.0 * v->n * v->n_out);
    ops[RS_PROF_DECIMATION] =
        2.0 * reissner_decimator_length(v->dec) * (v->n_out > 0 ? v->n_out : 1) * N / v->M;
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

reissner_status rs_volterra_check(const reissner_scene *s, char *err)
{
    if (s->order > 3)
        return rs_error(err, REISSNER_EUNSUP, "synth.order = %d is out of range (accepted: 1 to 3)",
                        s->order);
    if (s->strategy == REISSNER_STRATEGY_TENSOR && s->order != 2)
        return rs_error(err, REISSNER_EUNSUP,
                        "synth.strategy = tensor needs synth.order = 2 (the sparse tensors are the "
                        "order-2 couplings; accepted at order %d: auto, quadrature, fft)",
                        s->order);
    return REISSNER_OK;
}

void rs_volterra_free(rs_volterra *v)
{
    if (!v) return;
    rs_grid_free(&v->grid);
    rs_grid_free(&v->lgrid);
    rs_grid_free(&v->ogrid);
    reissner_decimator_free(v->dec);
    for (int k = 0; k < 4; k++) rs_wpoly_free(&v->wp[k]);
    free(v->tj);
    free(v->ti);
    free(v->tk);
    free(v->tka);
    free(v->tkb);
    free(v->tval);
    void *p[] = {v->res1, v->resn, v->proj, v->sig, v->x,  v->v,  v->acc,  v->gs,   v->amp, v->fld,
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
        v->acc[j] = -2.0 * v->sig[j] * xd[j] - md->omega * md->omega * x[j];
    }
}

/* The order-2 coupling tensors (strategy tensor, D11 with the compiled polynomial of wpoly.h):
 *   r_j = Σ_t c_t Σ_{i,k} ξ^{(a_t)}_i ξ^{(b_t)}_k ∫ ψ_{j,t} α_{i,t} β_{k,t} dX,  g_2,j = −r_j,
 * ψ the test function of term t's output row (φ_j,c for P, φ′_j,c for Q), α, β mode i's and k's
 * shape in the term's field rows (u or the strain ε1 = u′ + ad_ξ0 u: its shape φ′ + ad_ξ0 φ).
 * Each integral is a product of three trigonometric functions: nonzero only for k_k = |k_j ± k_i|
 * (the selection rule), evaluated exactly by the uniform grid's trapezoid rule (parity kept:
 * twist free or no torsion family).  Entries of the same (j, i, k, kinds) are merged. */
typedef struct {
    int j, i, k, ka, kb;
    double val;
} tent;

static int tent_cmp(const void *a, const void *b)
{
    const tent *x = a, *y = b;
    if (x->j != y->j) return x->j < y->j ? -1 : 1;
    if (x->ka != y->ka) return x->ka < y->ka ? -1 : 1;
    if (x->kb != y->kb) return x->kb < y->kb ? -1 : 1;
    if (x->i != y->i) return x->i < y->i ? -1 : 1;
    if (x->k != y->k) return x->k < y->k ? -1 : 1;
    return 0;
}

static reissner_status tensor_build(rs_volterra *v, char *err)
{
    const reissner_modal *mb = v->mb;
    const rs_wpoly *w = &v->wp[2];
    const rs_grid *g = &v->grid;
    const int n = mb->n, np = g->np;
    const double lam = v->beam.lambda;
    /* shapes on the grid: φ (6 rows) and the field-1 rows (ε1 shapes; P tests use φ′ via dphi) */
    double *phi = malloc((size_t)n * 6 * np * sizeof(double)),
           *dphi = malloc((size_t)n * 6 * np * sizeof(double)),
           *eps = malloc((size_t)n * 6 * np * sizeof(double));
    int *byk = malloc((size_t)(g->K1 + 1) * 8 * sizeof(int)); /* modes per wavenumber: 6 at most */
    size_t cap = 1024, cnt = 0;
    tent *e = malloc(cap * sizeof *e);
    reissner_status st = REISSNER_OK;
    if (!phi || !dphi || !eps || !byk || !e) goto nomem;
    for (size_t q = 0; q < (g->K1 + 1) * 8; q++) byk[q] = -1;
    for (int j = 0; j < n; j++) {
        int kk = mb->modes[j].k;
        for (int s = 0; s < 8; s++)
            if (byk[kk * 8 + s] < 0) {
                byk[kk * 8 + s] = j;
                break;
            }
        for (int p = 0; p < np; p++) {
            double f[6], df[6];
            reissner_mode_eval(mb, j, g->X[p], f, df, NULL);
            for (int c = 0; c < 6; c++) {
                phi[((size_t)j * 6 + c) * np + p] = f[c];
                dphi[((size_t)j * 6 + c) * np + p] = df[c];
                eps[((size_t)j * 6 + c) * np + p] = df[c];
            }
            eps[((size_t)j * 6 + 4) * np + p] -= lam * f[2]; /* b2′ − λ a3 */
            eps[((size_t)j * 6 + 5) * np + p] += lam * f[1]; /* b3′ + λ a2 */
        }
    }
    for (int t = 0; t < w->nterm; t++) {
        const int ro = w->out[t], co = ro % 6;
        const int ra = w->frow[t][0], rb = w->frow[t][1];
        const int fa = ra / 6, ca = ra % 6, fb = rb / 6, cb = rb % 6;
        const int ka = fa == 3 ? 1 : fa == 4 ? 2 : 0, kb = fb == 3 ? 1 : fb == 4 ? 2 : 0;
        for (int j = 0; j < n; j++) {
            if (mb->modes[j].coef[co] == 0) continue;
            const double *psi = (ro < 6 ? phi : dphi) + ((size_t)j * 6 + co) * np;
            for (int i = 0; i < n; i++) {
                if (mb->modes[i].coef[ca] == 0) continue;
                const double *al = (fa == 1 ? eps : phi) + ((size_t)i * 6 + ca) * np;
                const int kj = mb->modes[j].k, ki = mb->modes[i].k;
                const int cand[2] = {kj > ki ? kj - ki : ki - kj, kj + ki};
                for (int cidx = 0; cidx < 2; cidx++) {
                    if (cidx == 1 && cand[1] == cand[0]) continue;
                    const int kk = cand[cidx];
                    if (kk > g->kmax) continue;
                    for (int s = 0; s < 8; s++) {
                        const int k = byk[kk * 8 + s];
                        if (k < 0) break;
                        if (mb->modes[k].coef[cb] == 0) continue;
                        const double *be = (fb == 1 ? eps : phi) + ((size_t)k * 6 + cb) * np;
                        double sum = 0, mag = 0;
                        for (int p = 0; p < np; p++) {
                            double x = g->w[p] * psi[p] * al[p] * be[p];
                            sum += x;
                            mag += fabs(x);
                        }
                        if (!(fabs(sum) > 1e-13 * mag)) continue; /* a cancelled integral */
                        if (cnt == cap) {
                            tent *ne = realloc(e, 2 * cap * sizeof *e);
                            if (!ne) goto nomem;
                            e = ne, cap *= 2;
                        }
                        e[cnt++] = (tent){j, i, k, ka, kb, w->coef[t] * sum};
                    }
                }
            }
        }
    }
    qsort(e, cnt, sizeof *e, tent_cmp);
    size_t m = 0;
    for (size_t q = 0; q < cnt; q++) {
        if (m > 0 && tent_cmp(&e[m - 1], &e[q]) == 0) e[m - 1].val += e[q].val;
        else e[m++] = e[q];
    }
    v->ntens = (int)m;
    v->tj = malloc((m ? m : 1) * sizeof(int));
    v->ti = malloc((m ? m : 1) * sizeof(int));
    v->tk = malloc((m ? m : 1) * sizeof(int));
    v->tka = malloc(m ? m : 1);
    v->tkb = malloc(m ? m : 1);
    v->tval = malloc((m ? m : 1) * sizeof(double));
    if (!v->tj || !v->ti || !v->tk || !v->tka || !v->tkb || !v->tval) goto nomem;
    for (size_t q = 0; q < m; q++) {
        v->tj[q] = e[q].j, v->ti[q] = e[q].i, v->tk[q] = e[q].k;
        v->tka[q] = (unsigned char)e[q].ka, v->tkb[q] = (unsigned char)e[q].kb;
        v->tval[q] = e[q].val;
    }
    goto done;
nomem:
    st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory (order-2 tensors)");
done:
    free(phi);
    free(dphi);
    free(eps);
    free(byk);
    free(e);
    return st;
}

reissner_strategy rs_volterra_strategy(const reissner_model *m, int *npoints)
{
    const reissner_modal *mb = reissner_model_modal(m);
    const reissner_scene *s = reissner_model_scene(m);
    int kmax = 0, K = mb->set.K, torsion = 0;
    for (int j = 0; j < mb->n; j++) {
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
        torsion |= mb->modes[j].family == REISSNER_FAM_TORSION;
    }
    /* the integrand's wavenumber reach: factors of an order-n source reach n K, the test
     * function kmax (§6) */
    int P = s->order * (K > 0 ? K : 1) + kmax;
    reissner_strategy st = s->strategy;
    if (st == REISSNER_STRATEGY_AUTO)
        st = (mb->beam.twist == REISSNER_TWIST_FREE || !torsion) ? REISSNER_STRATEGY_FFT
                                                                  : REISSNER_STRATEGY_QUADRATURE;
    if (st == REISSNER_STRATEGY_TENSOR) {
        /* the tensors are integrated on the uniform grid at plan time (exact, as for fft) */
        *npoints = rs_fft_size(P / 2 + 1) + 1;
        return st;
    }
    if (st == REISSNER_STRATEGY_FFT) {
        /* trapezoid on nint intervals: exact for cosine series of degree < 2 nint */
        *npoints = rs_fft_size(P / 2 + 1) + 1;
    } else {
        /* Gauss–Legendre: about πP/4 + 9 P^{1/3} points for ~1e-13 (§6) */
        int np = (int)ceil(RS_PI * P / 4.0 + 9.0 * cbrt((double)P));
        *npoints = np < 16 ? 16 : np;
        st = REISSNER_STRATEGY_QUADRATURE;
    }
    return st;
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
    int np;
    const reissner_strategy strat = rs_volterra_strategy(m, &np);
    if (strat == REISSNER_STRATEGY_FFT || strat == REISSNER_STRATEGY_TENSOR)
        st = rs_grid_init_uniform(&v->grid, v->mb, np - 1, err);
    else
        st = rs_grid_init(&v->grid, v->mb, np, NULL, NULL, err);
    if (st) goto fail;
    v->K1 = v->grid.K1;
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
    size_t nn = (size_t)N * n, npz = (size_t)v->grid.np, nlz = (size_t)v->lgrid.np;
    v->res1 = calloc((size_t)n, sizeof *v->res1);
    v->resn = calloc((size_t)n, sizeof *v->resn);
    v->proj = calloc((size_t)n, sizeof(double));
    v->sig = calloc((size_t)n, sizeof(double));
    v->x = calloc(nn, sizeof(double));
    v->v = calloc(nn, sizeof(double));
    v->acc = calloc(nn, sizeof(double));
    v->gs = calloc(nn, sizeof(double));
    v->amp = calloc((size_t)N * 3 * 6 * v->K1, sizeof(double));
    v->fld = calloc((size_t)N * 30 * npz, sizeof(double));
    v->lfld = calloc((size_t)N * 30 * nlz, sizeof(double));
    v->ofld = calloc((size_t)N * 30 * (size_t)v->ogrid.np, sizeof(double));
    v->PQ = calloc(12 * (npz > nlz ? npz : nlz), sizeof(double));
    v->Rk = calloc(6 * v->K1, sizeof(double));
    v->r = calloc((size_t)n, sizeof(double));
    v->ybuf = calloc((size_t)(v->n_out + 1) * N, sizeof(double));
    v->ydec = calloc((size_t)(v->n_out + 1) * N, sizeof(double));
    v->outc = calloc((size_t)(v->n_out + 1) * n, sizeof(double));
    if (!v->res1 || !v->resn || !v->proj || !v->sig || !v->x || !v->v || !v->acc || !v->gs || !v->amp ||
        !v->fld || !v->lfld || !v->ofld || !v->PQ || !v->Rk || !v->r || !v->ybuf || !v->ydec ||
        !v->outc) {
        st = rs_error(err, REISSNER_ENOMEM, "volterra: out of memory (%d modes, %d points)", n, np);
        goto fail;
    }
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &v->mb->modes[j];
        v->proj[j] = reissner_model_projection(m, j);
        v->sig[j] = md->sigma;
        for (int o = 0; o < v->n_out; o++) v->outc[(size_t)o * n + j] = reissner_model_output_coef(m, o, j);
        if (!md->dynamic) continue;
        if ((st = reissner_resonator_design(md->omega, md->sigma, v->hi, s->excite_hold,
                                            &v->res1[j], err)) ||
            (st = reissner_resonator_design(md->omega, md->sigma, v->hi, s->synth_hold,
                                            &v->resn[j], err)))
            goto fail;
    }
    {
        /* parity classes reached at each order (DESIGN §5): S_1 = the input's, S_n = S_{n−1} ⊕ S_1;
         * a component may be nonzero at order m only if its family is present and reached */
        unsigned s1 = 0, reach[4] = {0, 0, 0, 0};
        unsigned fam_in = reissner_input_families(s->load_type, s->excite_direction);
        for (int f = 0; f < REISSNER_NFAM; f++)
            if (fam_in & (1u << f)) s1 |= 1u << reissner_family_parity((reissner_family)f);
        reach[1] = s1;
        for (int k = 2; k <= 3; k++)
            for (int a = 0; a < 4; a++)
                if (reach[k - 1] & (1u << a))
                    for (int c = 0; c < 4; c++)
                        if (s1 & (1u << c)) reach[k] |= 1u << (a ^ c);
        int comps[4][6];
        memset(comps, 0, sizeof comps);
        for (int k = 1; k <= 3; k++)
            for (int c = 0; c < 6; c++)
                comps[k][c] = v->grid.comp_used[c] &&
                              (reach[k] >> reissner_family_parity(reissner_component_family(c)) & 1u);
        for (int k = 2; k <= N; k++)
            if ((st = rs_wpoly_build(&v->wp[k], &v->beam, k, comps, comps[k], err))) goto fail;
        /* fields computed per step: what the polynomials read (u of a2/a3 too where the strains
         * b3′ + λ a2, b2′ − λ a3 are read), the load nodes' u, the output points' u and u′ */
        for (int k = 2; k <= N; k++)
            for (int mm = 1; mm < k; mm++) v->rows[mm] |= v->wp[k].rows[mm];
        for (int mm = 1; mm <= 3; mm++) {
            if (v->rows[mm] & RS_ROW(1, 4)) v->rows[mm] |= RS_ROW(0, 2);
            if (v->rows[mm] & RS_ROW(1, 5)) v->rows[mm] |= RS_ROW(0, 1);
        }
        if (strat == REISSNER_STRATEGY_TENSOR) {
            if ((st = tensor_build(v, err))) goto fail;
            v->rows[1] = 0; /* no fields on the grid: the tensors read the modal states */
        }
        v->lrows = RS_ROWS_FIELD(0);
        for (int o = 0; o < v->n_out; o++)
            if (s->outputs[o].kind != REISSNER_OUT_U) {
                v->orows |= RS_ROWS_FIELD(0) | RS_ROWS_FIELD(1);
                /* the rates of the world displacement: u̇ (and ü) at the point */
                if (s->outputs[o].kind == REISSNER_OUT_X && s->outputs[o].deriv >= 1)
                    v->orows |= RS_ROWS_FIELD(3);
                if (s->outputs[o].kind == REISSNER_OUT_X && s->outputs[o].deriv >= 2)
                    v->orows |= RS_ROWS_FIELD(4);
            }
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

/* The per-wavenumber amplitudes of order k's η, η̇, η̈ (every grid shares them: same basis), as
 * far as the field rows `rows` read them (η for u, u′, u″; η̇ for u̇; η̈ for ü). */
static void order_amp(rs_volterra *v, int k, unsigned long rows)
{
    const size_t K1 = v->K1;
    const double *x = v->x + (size_t)(k - 1) * v->n, *xd = v->v + (size_t)(k - 1) * v->n,
                 *xa = v->acc + (size_t)(k - 1) * v->n;
    double *a = v->amp + (size_t)(k - 1) * 18 * K1;
    if (rows & (RS_ROWS_FIELD(0) | RS_ROWS_FIELD(1) | RS_ROWS_FIELD(2)))
        rs_grid_amp(&v->grid, v->mb, x, a);
    if (rows & RS_ROWS_FIELD(3)) rs_grid_amp(&v->grid, v->mb, xd, a + 6 * K1);
    if (rows & RS_ROWS_FIELD(4)) rs_grid_amp(&v->grid, v->mb, xa, a + 12 * K1);
}

/* After order k's state changed: its amplitudes (for every grid's rows) and, with `fields`, its
 * rows on the quadrature/uniform grid with the strains formed (what the sources of the orders
 * above read). */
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
    const size_t np = (size_t)v->grid.np;
    order_amp(v, k, v->rows[k] | v->lrows | v->orows);
    if (!fields) return;
    double *f = v->fld + (size_t)(k - 1) * 30 * np;
    order_fields(v, &v->grid, k, f, v->rows[k]);
    rs_wpoly_strain(f, np, np, v->beam.lambda);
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
    if (nord == 2 && v->tval) {
        const double *xi[3] = {v->x, v->v, v->acc}; /* order 1 */
        memset(v->r, 0, (size_t)v->n * sizeof(double));
        for (int q = 0; q < v->ntens; q++)
            v->r[v->tj[q]] += v->tval[q] * xi[v->tka[q]][v->ti[q]] * xi[v->tkb[q]][v->tk[q]];
    } else {
        rs_wpoly_eval(&v->wp[nord], v->fld, np, np, v->grid.w, v->PQ);
        rs_grid_project(&v->grid, v->PQ, v->PQ + 6 * np, v->Rk);
        rs_grid_modal(&v->grid, v->mb, v->Rk, v->r);
    }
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
        for (int j = 0; j < v->n; j++) v->r[j] += rl[j];
    }
    for (int j = 0; j < v->n; j++) v->r[j] = -v->r[j];
}

reissner_status rs_volterra_retune(rs_volterra *v, const reissner_scene *s2, const double *proj,
                                   const double *outc, const double *sig, char *err)
{
    const int n = v->n;
    /* σ_j ≥ 0 and finite (checked by the caller): the designs cannot fail */
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &v->mb->modes[j];
        v->proj[j] = proj[j];
        v->sig[j] = sig[j];
        for (int o = 0; o < v->n_out; o++) v->outc[(size_t)o * n + j] = outc[(size_t)o * n + j];
        if (!md->dynamic) continue;
        reissner_status st;
        if ((st = reissner_resonator_design(md->omega, sig[j], v->hi, v->sc->excite_hold,
                                            &v->res1[j], err)) ||
            (st = reissner_resonator_design(md->omega, sig[j], v->hi, v->sc->synth_hold,
                                            &v->resn[j], err)))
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
    const size_t nm = (size_t)v->n;
    memcpy(v->x, x, (size_t)(nord - 1) * nm * sizeof(double));
    memcpy(v->v, xd, (size_t)(nord - 1) * nm * sizeof(double));
    memcpy(v->acc, xa, (size_t)(nord - 1) * nm * sizeof(double));
    for (int k = 1; k < nord; k++) order_grid(v, k, 1);
    source(v, nord, F);
    memcpy(g, v->r, nm * sizeof(double));
    rs_volterra_reset(v);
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
            xa[j] = g1[j] - 2.0 * v->sig[j] * xd[j] - md->omega * md->omega * x[j];
        } else if (md->omega > 0 && !v->sc->no_quasistatic) {
            /* quasi-static: η = g/ω², and at orders ≥ 2 (whose axial modes carry most of the
             * stretching) its rates from the held source: η̇ = ġ/ω² with ġ the FOH slope
             * (g1 − g0)/h, η̈ the change of that slope over the step (a backward difference).
             * At order 1 (p Ḟ/ω² of the MHz shear branch) the rates are left out. */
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
                    t.c[k][c] = jp.u.c[k][c];
                    td.c[k][c] = jp.ut.c[k][c];
                    tdd.c[k][c] = jp.utt.c[k][c];
                }
                for (int c = 0; c < 3; c++) Ad.c[k][c] = jp.ut.c[k][c], Add.c[k][c] = jp.utt.c[k][c];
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
    const size_t no = (size_t)v->ogrid.np;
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
            double prof_t = v->prof ? prof_now() : 0.0;
            double ta = (double)(sub - 1) / M, tb = (double)sub / M;
            double Fa = foh ? f0 + (f - f0) * ta : f0, Fb = foh ? f0 + (f - f0) * tb : f0;
            /* right limit at the sample instant for the outputs (ZOH jumps to f there) */
            double Fout = sub == M ? f : Fb;
            /* order 1 */
            double *gs1 = v->gs;
            for (int j = 0; j < nm; j++) gs1[j] = v->proj[j] * Fa, g1[j] = v->proj[j] * Fb;
            bank_advance(v, 1, v->res1, gs1, g1);
            PROF_MARK(RS_PROF_RESONATORS);
            order_grid(v, 1, N > 1);
            PROF_MARK(RS_PROF_FIELDS);
            /* orders 2..N */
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
                for (int j = 0; j < nm; j++) {
                    const reissner_mode *md = &v->mb->modes[j];
                    double d = v->proj[j] * (Fout - Fb);
                    if (md->dynamic) v->acc[j] += d;
                    else if (md->omega > 0 && !v->sc->no_quasistatic)
                        v->x[j] += d / (md->omega * md->omega);
                }
                order_grid(v, 1, N > 1);
                for (int k = 2; k <= N; k++) {
                    source(v, k, Fout);
                    double *gsk = v->gs + (size_t)(k - 1) * nm, *x = v->x + (size_t)(k - 1) * nm,
                           *xd = v->v + (size_t)(k - 1) * nm, *xa = v->acc + (size_t)(k - 1) * nm;
                    for (int j = 0; j < nm; j++) {
                        const reissner_mode *md = &v->mb->modes[j];
                        gsk[j] = v->r[j];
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
            if (v->orows) { /* orders < N have current amplitudes (order_grid); order N: */
                if (N > 1) order_amp(v, N, v->orows);
                for (int k = 1; k <= N; k++)
                    order_fields(v, &v->ogrid, k, v->ofld + (size_t)(k - 1) * 30 * no, v->orows);
            }
            outputs(v, v->ybuf);
            PROF_MARK(RS_PROF_OUTPUTS);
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
            PROF_MARK(RS_PROF_DECIMATION);
            v->prof_steps++;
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

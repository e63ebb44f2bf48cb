/* libreissner — the tensor strategy (strategy.h, MATH §6): the order-2 source as sparse coupling
 * tensors of the order-1 modal states, integrated at plan time on the uniform grid. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "strategy.h"

typedef struct {
    /* g_2,j = −Σ_e T_e ξ_a[i_e] ξ_b[k_e], ξ = η, η̇ or η̈ of order 1 */
    int ntens, *tj, *ti, *tk;
    unsigned char *tka, *tkb;
    double *tval;
} tensors;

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

static reissner_status tensor_build(rs_eval *ev, tensors *v, char *err)
{
    const reissner_modal *mb = ev->mb;
    const rs_wpoly *w = &ev->wp[2];
    const rs_grid *g = &ev->grid;
    const int n = mb->n, np = g->np;
    const double lam = ev->lambda;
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

static void tensor_free(rs_eval *e)
{
    tensors *t = e->data;
    if (!t) return;
    free(t->tj);
    free(t->ti);
    free(t->tk);
    free(t->tka);
    free(t->tkb);
    free(t->tval);
    free(t);
    e->data = NULL;
}

static reissner_status tensor_prepare(rs_eval *e, char *err)
{
    tensors *t = calloc(1, sizeof *t);
    if (!t) return rs_error(err, REISSNER_ENOMEM, "volterra: out of memory (order-2 tensors)");
    e->data = t;
    reissner_status st = tensor_build(e, t, err);
    if (st) return st;
    e->rows[1] = 0; /* no fields on the grid: the tensors read the modal states */
    return REISSNER_OK;
}

static void tensor_fields(rs_eval *e, int k, const double *a) { (void)e, (void)k, (void)a; }

static void tensor_source(rs_eval *e, int n, double *r)
{
    const tensors *t = e->data;
    const double *xi[3] = {e->x, e->xd, e->xa}; /* order 1 */
    (void)n;
    memset(r, 0, (size_t)e->n_modes * sizeof(double));
    for (int q = 0; q < t->ntens; q++)
        r[t->tj[q]] += t->tval[q] * xi[t->tka[q]][t->ti[q]] * xi[t->tkb[q]][t->tk[q]];
}

static double tensor_field_ops(const rs_eval *e, unsigned long rows)
{
    (void)e, (void)rows;
    return 0.0;
}

/* two products and a sum per entry */
static double tensor_source_ops(const rs_eval *e, int n)
{
    (void)n;
    return 3.0 * ((const tensors *)e->data)->ntens;
}

const rs_strategy rs_strategy_tensor = {
    REISSNER_STRATEGY_TENSOR, "tensor", "order-2 tensors integrated on a uniform grid", 2, 1,
    rs_strategy_uniform_points, rs_strategy_uniform_plan, tensor_prepare, tensor_fields,
    tensor_source, tensor_field_ops, tensor_source_ops, tensor_free};

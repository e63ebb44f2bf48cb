/* libreissner — the evaluation strategies' table and the two grid strategies, quadrature and
 * fft (strategy.h, MATH §6): fields of the lower orders on the rule's points, the compiled
 * pointwise polynomials (wpoly.h), projection back onto the modes (D11). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "strategy.h"

/* Gauss–Legendre: about πP/4 + 9 P^{1/3} points for ~1e-13 (MATH §6), at least 16. */
static int quadrature_points(int P, int kmax)
{
    (void)kmax;
    int np = (int)ceil(RS_PI * P / 4.0 + 9.0 * cbrt((double)P));
    return np < 16 ? 16 : np;
}

/* The trapezoid rule on nint intervals is exact for cosine series of degree < 2 nint: nint an
 * FFTW-friendly size above P/2 (and above kmax: the grid carries every wavenumber of the basis),
 * nint + 1 points. */
int rs_strategy_uniform_points(int P, int kmax)
{
    return rs_fft_size(P / 2 + 1 > kmax + 1 ? P / 2 + 1 : kmax + 1) + 1;
}

static reissner_status quadrature_plan(rs_eval *e, int np, char *err)
{
    return rs_grid_init(&e->grid, e->mb, np, NULL, NULL, err);
}

reissner_status rs_strategy_uniform_plan(rs_eval *e, int np, char *err)
{
    return rs_grid_init_uniform(&e->grid, e->mb, np - 1, err);
}

static void grid_fields(rs_eval *e, int k, const double *a)
{
    const size_t np = (size_t)e->grid.np, K1 = e->grid.K1;
    double *f = e->fld + (size_t)(k - 1) * 30 * np;
    if (e->rows[k]) rs_grid_fields_rows(&e->grid, a, a + 6 * K1, a + 12 * K1, f, e->rows[k]);
    rs_wpoly_strain(f, np, np, e->lambda);
}

static void grid_source(rs_eval *e, int n, double *r)
{
    const size_t np = (size_t)e->grid.np;
    rs_wpoly_eval_some(&e->wp[n], e->fld, np, np, e->grid.w, e->PQ);
    rs_grid_project_some(&e->grid, e->PQ, e->PQ + 6 * np, e->wp[n].outs, e->Rk);
    rs_grid_modal(&e->grid, e->mb, e->Rk, r);
}

/* a real transform of the doubled (even/odd extended) sequence: ~2.5 n log2 n flops; table sums
 * 2 K1 np per row */
static double row_ops(const rs_grid *g, int per_point)
{
    const double n2 = 2.0 * (g->nint > 0 ? g->nint : 1);
    return g->nint > 0 ? 2.5 * n2 * log2(n2) : per_point * (double)g->K1 * g->np;
}

static double grid_field_ops(const rs_eval *e, unsigned long r)
{
    const rs_grid *g = &e->grid;
    int nrows = 0;
    for (int b = 0; b < 30; b++) nrows += (r >> b) & 1u;
    int arrays = ((r & (RS_ROWS_FIELD(0) | RS_ROWS_FIELD(1))) != 0) + ((r & RS_ROWS_FIELD(3)) != 0) +
                 ((r & RS_ROWS_FIELD(4)) != 0);
    return 2.0 * g->ne * arrays + nrows * row_ops(g, 2);
}

static double grid_source_ops(const rs_eval *e, int n)
{
    const rs_wpoly *w = &e->wp[n];
    const rs_grid *g = &e->grid;
    double pw = 0;
    int prow = 0;
    for (int t = 0; t < w->nterm; t++) pw += w->fm[t][2] ? 4 : 3;
    for (int o = 0; o < 12; o++) prow += w->outs[o];
    return g->np * (pw + prow) + prow * row_ops(g, 4) + 2.0 * g->ne;
}

static void grid_free(rs_eval *e) { (void)e; }

static const rs_strategy rs_strategy_quadrature = {
    REISSNER_STRATEGY_QUADRATURE, "quadrature", "Gauss-Legendre", 3, 0, quadrature_points,
    quadrature_plan, NULL, grid_fields, grid_source, grid_field_ops, grid_source_ops, grid_free};

static const rs_strategy rs_strategy_fft = {
    REISSNER_STRATEGY_FFT, "fft", "uniform grid, DCT-I/DST-I", 3, 1,
    rs_strategy_uniform_points, rs_strategy_uniform_plan, NULL, grid_fields, grid_source,
    grid_field_ops, grid_source_ops, grid_free};

/* Every strategy, auto's preference order first (the first exact one is chosen). */
static const rs_strategy *const rs_strategies[] = {&rs_strategy_fft, &rs_strategy_quadrature,
                                                   &rs_strategy_tensor, NULL};

const rs_strategy *rs_strategy_get(reissner_strategy id)
{
    for (int i = 0; rs_strategies[i]; i++)
        if (rs_strategies[i]->id == id) return rs_strategies[i];
    return NULL;
}

int rs_strategy_parity_holds(const reissner_modal *mb)
{
    if (mb->beam.twist == REISSNER_TWIST_FREE) return 1;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].family == REISSNER_FAM_TORSION) return 0;
    return 1;
}

const rs_strategy *rs_strategy_choose(const reissner_modal *mb, const reissner_scene *s,
                                      int *npoints)
{
    int kmax = 0, K = mb->set.Kfeed; /* the wavenumber reach of the feeding modes */
    const unsigned fam_in = reissner_input_families(s->load_type, s->excite_direction);
    for (int j = 0; j < mb->n; j++) /* the modes the runtime carries (MATH §6) */
        for (int k = 1; k <= s->order; k++)
            if (mb->modes[j].k > kmax && reissner_mode_reached(mb, fam_in, j, k))
                kmax = mb->modes[j].k;
    /* the integrand's wavenumber reach: factors of an order-n source reach n K, the test
     * function kmax (MATH §6) */
    const int P = s->order * (K > 0 ? K : 1) + kmax;
    const rs_strategy *st = rs_strategy_get(s->strategy);
    if (!st) { /* auto: the first in preference order that is exact here (tensor never: slower) */
        const int parity = rs_strategy_parity_holds(mb);
        for (int i = 0; rs_strategies[i]; i++)
            if (rs_strategies[i]->id != REISSNER_STRATEGY_TENSOR &&
                s->order <= rs_strategies[i]->max_order &&
                (parity || !rs_strategies[i]->needs_parity)) {
                st = rs_strategies[i];
                break;
            }
    }
    *npoints = st->points(P, kmax);
    return st;
}

reissner_status rs_strategy_check_bc(const reissner_scene *s, char *err)
{
    const rs_strategy *st = rs_strategy_get(s->strategy);
    if (st && st->needs_parity && s->beam.twist != REISSNER_TWIST_FREE)
        return rs_error(err, REISSNER_EUNSUP,
                        "synth.strategy = %s needs string.twist = free (accepted with twist = "
                        "fixed: auto, quadrature)",
                        st->name);
    return REISSNER_OK;
}

reissner_status rs_strategy_check_order(const reissner_scene *s, char *err)
{
    const rs_strategy *st = rs_strategy_get(s->strategy);
    if (st && (s->order > st->max_order || (st->max_order < 3 && s->order < st->max_order)))
        return rs_error(err, REISSNER_EUNSUP,
                        "synth.strategy = %s needs synth.order = %d (the sparse tensors are the "
                        "order-2 couplings; accepted at order %d: auto, quadrature, fft)",
                        st->name, st->max_order, s->order);
    return REISSNER_OK;
}

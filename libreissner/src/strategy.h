/* libreissner — internal: the evaluation strategies of the nonlinear sources (MATH §6), one
 * table per strategy, selected the way libsamplerate selects its converters: by an id from the
 * scene (synth.strategy), or for auto the first exact one in preference order.
 *
 * A strategy turns the lower orders' modal states into the order-n weak projection
 *   r_j = ∫ (φ_j·P_n + φ_j′·Q_n) dX,   P_n, Q_n the compiled polynomials of wpoly.h   (D11)
 * (the load term and the sign are the runtime's).  It owns a rule (points and weights) and how
 * fields and projections are computed on it:
 *   quadrature  Gauss–Legendre on [0, L], table sums (any twist BC)
 *   fft         the trapezoid rule on a uniform grid, DCT-I/DST-I (exact when the sin/cos parity
 *               holds: twist = free, or no torsion family)
 *   tensor      order 2 only: sparse coupling tensors integrated on the uniform grid at plan time,
 *               run time reads the order-1 modal states directly (same exactness as fft)
 * Adding a strategy: a new table (a file strategy_NAME.c), its entry in rs_strategies
 * (strategy.c), its id and name in scene.h/scene.c, and its tests. */
#ifndef REISSNER_STRATEGY_H
#define REISSNER_STRATEGY_H
#include "fieldgrid.h"
#include "reissner/scene.h"
#include "wpoly.h"

/* What the runtime and a strategy share: the rule, the compiled polynomials, the per-order field
 * rows, the work arrays and (read-only) the runtime's modal states. */
typedef struct rs_eval {
    const reissner_modal *mb;
    double lambda;             /* pre-stretch (the strains ε1 = u′ + ad_ξ0 u, D3) */
    int n_modes;               /* mb->n */
    int order;                 /* N: sources of orders 2..N */
    rs_grid grid;              /* the rule's points and weights */
    rs_wpoly wp[4];            /* compiled order-n weak vectors, n = 2..N */
    unsigned long rows[4];     /* per order m: the field rows the sources of orders > m read */
    double *fld;               /* N × 30 × np: fields of each order on the grid (fieldgrid.h) */
    double *PQ;                /* 12 × np work: the pointwise weak vectors */
    double *Rk;                /* 6 × K1 work: projections per wavenumber */
    const double *x, *xd, *xa; /* the runtime's states η, η̇, η̈ (order m at (m − 1)·n_modes) */
    void *data;                /* the strategy's own */
} rs_eval;

typedef struct rs_strategy rs_strategy;
struct rs_strategy {
    reissner_strategy id;
    const char *name;        /* its synth.strategy value */
    const char *rule;        /* for the summary: "uniform grid, DCT-I/DST-I" */
    int max_order;           /* highest order it evaluates */
    int needs_parity;        /* exact only when every term keeps the sin/cos parity */
    /* points of a rule exact for integrands of wavenumber reach P (MATH §6) on a basis of
     * wavenumbers up to kmax */
    int (*points)(int P, int kmax);
    /* build the rule's grid of np points (the runtime then sizes e->fld etc. from it and builds
     * e->wp and e->rows from the grid's components) */
    reissner_status (*plan)(rs_eval *e, int np, char *err);
    /* precompute from the polynomials (may adjust e->rows); NULL: nothing to do */
    reissner_status (*prepare)(rs_eval *e, char *err);
    /* order k's field rows e->rows[k] on the grid from its amplitudes a (3 × 6 × K1: η, η̇, η̈),
     * strains formed (rs_wpoly_strain) */
    void (*fields)(rs_eval *e, int k, const double *a);
    /* r (n_modes) = the order-n weak projection (D11, without load term and sign) */
    void (*source)(rs_eval *e, int n, double *r);
    /* estimated flops per internal step: fields of order k (rows r), source of order n */
    double (*field_ops)(const rs_eval *e, unsigned long rows);
    double (*source_ops)(const rs_eval *e, int n);
    void (*free)(rs_eval *e);
};

/* The table of strategy id (NULL for auto or an unknown id). */
const rs_strategy *rs_strategy_get(reissner_strategy id);
/* Whether the sin/cos parity holds for a basis: twist = free, or no torsion family. */
int rs_strategy_parity_holds(const reissner_modal *mb);
/* The strategy a scene's runtime uses on basis mb (synth.strategy, or for auto the first exact
 * one in preference order: fft, quadrature) and its point count for the order's reach
 * P = N·K + kmax (MATH §6). */
const rs_strategy *rs_strategy_choose(const reissner_modal *mb, const reissner_scene *s,
                                      int *npoints);
/* Check a scene's explicit choice against what the strategy can do: the twist BC of an
 * exact-only-with-parity strategy, decided on the BC alone before the basis exists (scene
 * validation), and the order (planning). */
reissner_status rs_strategy_check_bc(const reissner_scene *s, char *err);
reissner_status rs_strategy_check_order(const reissner_scene *s, char *err);

/* The points of the uniform grid (fft, and the tensors' integration): nint + 1 with nint an
 * FFTW-friendly size above P/2 and above kmax. */
int rs_strategy_uniform_points(int P, int kmax);
/* The uniform grid of np points (rs_grid_init_uniform), the plan of fft and tensor. */
reissner_status rs_strategy_uniform_plan(rs_eval *e, int np, char *err);

/* The tensor strategy's table (strategy_tensor.c). */
extern const rs_strategy rs_strategy_tensor;
#endif

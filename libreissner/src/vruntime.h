/* libreissner — internal: the Volterra runtime for orders ≥ 2 and oversampled runs (DESIGN §5,
 * §6).  synth.c dispatches to it; order 1 without oversampling keeps its fast bank. */
#ifndef REISSNER_VRUNTIME_H
#define REISSNER_VRUNTIME_H
#include "reissner/volterra.h"

typedef struct rs_volterra rs_volterra;

/* Light changes in place (reissner_synth_retune): new p_j, output coefficients (n_out × n) and
 * σ_j; the load nodes and output points moved to s2's positions.  No allocation. */
reissner_status rs_volterra_retune(rs_volterra *v, const reissner_scene *s2, const double *proj,
                                   const double *outc, const double *sig, char *err);

/* The order-nord source g (n entries, D11) that the runtime computes from given lower-order
 * states (x, xd, xa: N × n arrays, orders 1..nord−1 read) and input F, through the same fields,
 * polynomials and projections as a step (for tests); the runtime is left at rest. */
void rs_volterra_source_at(rs_volterra *v, int nord, const double *x, const double *xd,
                           const double *xa, double F, double *g);

/* Profile sections (the order of reissner_synth_profile's fields). */
enum { RS_PROF_RESONATORS, RS_PROF_FIELDS, RS_PROF_SOURCES, RS_PROF_OUTPUTS, RS_PROF_DECIMATION,
       RS_PROF_N };
/* on = 1/0: switch profiling and clear the counters; on = −1: leave it.  ns (RS_PROF_N) and
 * steps (internal steps timed) receive the cumulative figures (either may be NULL). */
void rs_volterra_profile(rs_volterra *v, int on, double *ns, unsigned long *steps);
/* Estimated floating-point operations per internal step and section, from the plan: resonator
 * steps, amplitude gathers and transforms (or table sums) per field row, polynomial terms per
 * point, projections, output fields, decimator taps. */
void rs_volterra_opcount(const rs_volterra *v, double *ops);

/* Check at plan time that the scene is supported by the runtime (outputs, orders). */
reissner_status rs_volterra_check(const reissner_scene *s, char *err);
/* The evaluation strategy the runtime uses for a model (DESIGN §6): synth.strategy, or for auto
 * the r2r transforms (REISSNER_STRATEGY_FFT) whenever they are exact (twist = free, or no
 * torsion family), else Gauss–Legendre quadrature; *npoints receives the grid's point count. */
reissner_strategy rs_volterra_strategy(const reissner_model *m, int *npoints);
reissner_status rs_volterra_create(const reissner_model *m, rs_volterra **out, char *err);
void rs_volterra_free(rs_volterra *v);
void rs_volterra_reset(rs_volterra *v);
/* out_orders: n_out × N channel pointers (channel o, order k at o*N + k − 1), or NULL; out: the
 * sum over orders, or NULL. */
reissner_status rs_volterra_process(rs_volterra *v, const double *in, double *const *out,
                                    double *const *out_orders, size_t n, unsigned long *faults);
int rs_volterra_latency(const rs_volterra *v);
/* ρ31 = √(⟨E3⟩/⟨E1⟩) of the leaky-averaged modal energy norms (0 if N < 3 or at rest). */
double rs_volterra_rho31(const rs_volterra *v);
/* The states: N × n arrays (order k at (k − 1)·n), the order-1 state first. */
void rs_volterra_order1(const rs_volterra *v, const double **x, const double **xd);
/* Set the order-1 state of the dynamic modes (η, η̇ over the model's modes; quasi-static entries
 * ignored) and zero orders ≥ 2 (their sources restart from the new order-1 state). */
void rs_volterra_set_order1(rs_volterra *v, const double *x, const double *xd);
#endif

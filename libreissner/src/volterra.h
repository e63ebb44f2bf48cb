/* libreissner — internal: the Volterra runtime for orders ≥ 2 and oversampled runs (MATH §5,
 * §6), implemented by volterra.c.  synth.c dispatches to it; order 1 without oversampling keeps
 * its fast bank.  It reads the planned model (model.h) and evaluates its sources through a
 * strategy (strategy.h). */
#ifndef REISSNER_VOLTERRA_INTERNAL_H
#define REISSNER_VOLTERRA_INTERNAL_H
#include "reissner/model.h"

typedef struct rs_volterra rs_volterra;

/* Light changes in place (reissner_synth_retune): new p_j, output coefficients and σ_j over the
 * model's modes (outc: n_out × the model's modes); the load nodes and output points moved to
 * s2's positions.  No allocation. */
reissner_status rs_volterra_retune(rs_volterra *v, const reissner_scene *s2, const double *proj,
                                   const double *outc, const double *sig, char *err);

/* The order-nord source g (over the model's modes, D11) that the runtime computes from given
 * lower-order states (x, xd, xa: N × (the model's modes) arrays, orders 1..nord−1 read, as far
 * as the runtime carries them: the feeding modes at order 1) and input F, through the same fields,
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

reissner_status rs_volterra_create(const reissner_model *m, rs_volterra **out, char *err);
void rs_volterra_free(rs_volterra *v);
/* Tests: with on = 0 every chunk saves its order-1 slots (no lazy chunks: a chunk silent so far
 * saves only its start and regenerates the slots when a replay needs them); on < 0 leaves it.
 * Returns the regenerations so far. */
unsigned long rs_volterra_lazy(rs_volterra *v, int on);
void rs_volterra_reset(rs_volterra *v);
/* n_samples output samples of orders 2..N (order 1 is the synth's bank at fs, every mode):
 * out_orders: n_out × N channel pointers (channel o, order k at o*N + k − 1; the order-1 slots
 * are not written), or NULL; out: orders 2..N are ADDED to it, or NULL.  The outputs are
 * latency samples late (the decimator's delay). */
reissner_status rs_volterra_process(rs_volterra *v, const double *in, double *const *out,
                                    double *const *out_orders, size_t n_samples,
                                    unsigned long *faults);
int rs_volterra_latency(const rs_volterra *v);
/* ρ31 = √(⟨E3⟩/⟨E1⟩) of the leaky-averaged modal energy norms (0 if N < 3 or at rest). */
double rs_volterra_rho31(const rs_volterra *v);
/* The state of order `order` (1..N) over the model's modes (η, η̇; 0 for modes the runtime does
 * not carry and for quasi-static modes); either array may be NULL. */
void rs_volterra_get_state(const rs_volterra *v, int order, double *x, double *xd);
/* Set the order-1 state of the feeding modes (η, η̇ over the model's modes; quasi-static and
 * non-feeding entries ignored) and zero orders ≥ 2 (their sources restart from the new order-1
 * state). */
void rs_volterra_set_order1(rs_volterra *v, const double *x, const double *xd);
/* The renormalised series (MATH §10): Ω² over the model's modes (om2, n_model entries; only the
 * order-1 resonators read, a non-positive or non-finite entry ignored) for the order-1 resonators
 * of the feeding modes, applied at the next chunk's start (res1 redesigned at h/M, and the ω² of
 * the order-1 accelerations), so that a chunk's replay reproduces its real-time steps.  The
 * truncated series never calls it.  om2f (NULL: om2): ω² plus the share of the shift that the
 * order-3 source, which reads the feeding modes only, holds of the resonant part; at order 3 it
 * takes (om2f − ω²) η1 back (D27), applied with om2.  No allocation. */
void rs_volterra_set_omega1(rs_volterra *v, const double *om2, const double *om2f);
#endif

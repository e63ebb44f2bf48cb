/* libreissner — internal: the planned model (reissner/model.h), as the synth and the Volterra
 * runtime read it. */
#ifndef REISSNER_MODEL_INTERNAL_H
#define REISSNER_MODEL_INTERNAL_H
#include "reissner/model.h"
#include "reissner/resonator.h"

struct reissner_model {
    reissner_scene scene;
    reissner_modal modal;
    double fs, cutoff;
    int n_out;
    double *proj;  /* p_j, n */
    double *outc;  /* n_out × n linear output coefficients */
    reissner_resonator *res; /* per mode at fs (dynamic modes only are meaningful) */
    double *kc_w;  /* per mode: Σ_transverse (coef_b q)², the weight of its mean slope² */
    double kc_c;   /* max over transverse modes of q²/(2λρAωσ) · EA/(2λ²L) · L/4 (INF: σ = 0) */
    int spin_j;    /* the rigid spin (dynamic torsion mode k = 0, twist free), -1: none */
    /* the feeding set (MATH §6): modes of the input families with k ≤ modal.set.Kfeed feed the
     * products of orders ≥ 2; feed_drop the share of the design strike's slope energy left out */
    double feed_drop;
    int n_feed;    /* modes that feed */
    double feed_budget; /* the share of slope energy the runtime accepts outside them */
    double feed_err_db; /* the feeding set's error measured at plan time, dB re the output
                           (-INFINITY: every mode feeds, or synth.feed gave the set) */
    int M;         /* internal steps per output sample (synth.oversample, or auto: MATH §6) */
    /* synth.series = renormalised (MATH §10): the rn_n modes that glide (model indices) and
     * Γ (rn_n × rn_n, D20); rn_linear the order-1 resonators that stay linear (ω = 0, or
     * over-damped: ω ≤ σ) */
    int rn_n, rn_linear;
    int *rn_mode;
    double *rn_gamma;
    int rn_pairs;       /* pairs j < k whose Γ_kj, Γ_jk were computed (D26), of rn_n(rn_n − 1)/2 */
    double rn_budget_db; /* the skipped pairs' budget (D26), dB re the output; -INF: every pair */
    double *rn_e3; /* rn_n × rn_n: the non-resonant order-3 energy's coefficients (D25) */
    int D;         /* internal steps between source evaluations (synth.source_interval, or auto) */
    double time_err_db; /* the measured error of (M, D) against M = N, D = 1 (plan.c), dB re the
                           output; -INF when not measured */
};

/* Plan the model of a scene with the input families' modes k ≤ kfeed feeding the products
 * (kfeed ≤ 0 or ≥ K: every mode feeds); the families first reached at order n keep
 * k ≤ n·kfeed; M > 0 overrides the internal rate factor (0: synth.oversample, or N).
 * reissner_model_create (plan.c) chooses kfeed, M and D. */
reissner_status rs_model_build(const reissner_scene *scene, int kfeed, int M,
                               reissner_model **out, char *err);
/* rs_model_build, taking Γ (D20, D26) from prev (a model of the same scene, NULL: none) instead
 * of computing it when prev's renormalised modes are this plan's (family, branch, k, in order):
 * Γ does not depend on the feeding set (it is computed on the every-mode-feeding order-3 plan)
 * nor on M, so plan.c computes it once per plan. */
reissner_status rs_model_rebuild(const reissner_scene *scene, int kfeed, int M,
                                 const reissner_model *prev, reissner_model **out, char *err);

/* The slope weight of a mode, (q max_c |coef_c|)²: its slope energy per squared amplitude (the
 * feeding share, MATH §6). */
double rs_mode_slope_weight(const reissner_mode *md);
/* The source interval's share of synth.tolerance, dB re the output (plan.c, D12): the tolerance
 * the feeding set's measured error leaves (in power), less 3 dB; -INFINITY if none is left;
 * feed_err_db = -INFINITY (no feeding error: every mode feeds, or synth.feed gave the set)
 * leaves all of it. */
double rs_interval_budget_db(double tolerance_db, double feed_err_db);
/* The feeding set's share of synth.tolerance, dB re the output (plan.c): tolerance − 3 dB. */
double rs_feeding_budget_db(double tolerance_db);
/* The renormalised series' skipped pairs' share of synth.tolerance (plan.c, D26), dB re the
 * output: tolerance − 6 dB (a quarter of its error power). */
double rs_gamma_budget_db(double tolerance_db);

/* Kirchhoff–Carrier ratio max_j δω_j/σ_j (MATH §5) from a modal state: count entries x[i], v[i]
 * of mode idx[i] (idx = NULL: mode i, the model's order), with the coefficient kc_c. */
double rs_kc_ratio(const reissner_model *m, double kc_c, const double *x, const double *v,
                   const int *idx, int count);
/* The Kirchhoff–Carrier weight of mode j with decay rate sigma (MATH §5): q²/(2λρA ω σ) ·
 * EA/(2λ²L) · L/4 for a dynamic transverse main-branch mode (INF for σ = 0), else 0. */
double rs_kc_coef(const reissner_modal *mb, int j, double sigma);
#endif

/* libreissner — internal: the renormalised series (MATH §10, D20–D22), implemented by renorm.c.
 *
 * Γ_kj (D20): the frequency shift of mode k per squared amplitude of mode j, Ω_k² = ω_k² +
 * Σ_j Γ_kj A_j², computed at plan time by a harmonic-balance projection of the model's own
 * order-2 and order-3 sources (rs_volterra_source_at of an order-3 plan of the same scene). */
#ifndef REISSNER_RENORM_INTERNAL_H
#define REISSNER_RENORM_INTERNAL_H
#include "reissner/model.h"

/* Γ over n modes of the basis mb (their indices modes[0..n-1] in mb, matched in the order-3 plan
 * by family, branch and wavenumber): gamma[a * n + b] = Γ_{modes[a], modes[b]}, in 1/(s²·η²)
 * (η the mass-normalised modal coordinate).  A mode that cannot be found in the order-3 plan, or
 * whose harmonic balance is singular, gets a zero row and column.  Plans and frees its own
 * order-3 model (FFTW plans, rule): O(n² · 50) source evaluations.
 *
 * e3 (n × n, or NULL: not computed), in the same harmonic balance (D25): the energy norm of the
 * steady non-resonant order-3 response of every mode of the plan, E3 = Σ_a A_a⁴ Σ_b e3[a·n + b]
 * A_b² (e3[a·n + a] the coefficient of A_a⁶, e3[a·n + b] that of A_a⁴A_b²), in 1/(s²·η⁴): the
 * renormalised engine's own indicator of its remaining error, ρ_rn = √(E3/E1), E1 = Σ ω_a² A_a².
 * A pair (a, b) left out (zero Γ_ab, Γ_ba) leaves e3[a·n + b] = e3[b·n + a] = 0. */
reissner_status rs_renorm_gamma(const reissner_scene *scene, const reissner_modal *mb, int n,
                                const int *modes, double *gamma, double *e3, char *err);

/* The design strike's weights for skipping pairs (D26), per renormalised mode a (n of them):
 * a2[a] = A_a² (its free amplitude after the design strike, η²), tau[a] the horizon of its phase
 * error (s, the RMS time of the error's weight, 1/√(2σ² + 3/H²)), share[c·n + a] its share of
 * channel c's power (the outputs' linear terms and the slope energy, n_ch channels), and the
 * budget: the relative L2 error (amplitude) the skipped pairs may cost any channel. */
typedef struct {
    int n_ch;
    const double *share, *a2, *tau;
    double budget;
} rs_renorm_select;

/* The estimate of |Γ_kj| for a pair not computed (D26): RS_RENORM_GEST R_kj √|Γ_kk Γ_jj|, R_kj
 * the resonance factor of the pair's order-2 response at ω_k ± ω_j, max(1, max_m ω_m²/|ω_m² −
 * Ω²|) over the resonators of the families reached at orders ≥ 2.  The Kirchhoff–Carrier Γ gives
 * 2/3 R⁰ (equal b2 coefficients); the largest |Γ_kj|/(R_kj √|Γ_kk Γ_jj|) measured over the full
 * Γ of steel-e2 (64 modes), nylon-g3 (81) and steel-bar (16) is 2.54 (nylon-g3; without R_kj the
 * ratio reaches 103 there, near internal resonances through an axial mode): three times that. */
#define RS_RENORM_GEST 8.0

/* rs_renorm_gamma with pairs skipped (D26): Γ_kk for every mode, then, for sel non-NULL, the pairs
 * whose estimated rendering error (RS_RENORM_GEST, sel's weights) fits sel->budget, cheapest first,
 * get Γ_kj = Γ_jk = 0 and are not computed (and e3 of the pair 0).  sel NULL: every pair
 * (exactly rs_renorm_gamma).
 * *pairs (if non-NULL) receives the pairs computed, of n(n−1)/2. */
reissner_status rs_renorm_gamma_select(const reissner_scene *scene, const reissner_modal *mb,
                                       int n, const int *modes, const rs_renorm_select *sel,
                                       double *gamma, double *e3, int *pairs, char *err);
#endif

/* The runtime of the renormalised order-1 bank (D21, D22): it rewrites the Ω-dependent
 * coefficients of the synth's bank in place.  The view holds the bank's arrays (per dynamic mode
 * i of the bank: Φ, the hold weights times p_j, the state, and the output weights on x). */
typedef struct {
    int nd;                              /* dynamic modes of the bank */
    const int *idx;                      /* model index of bank mode i */
    double *p00, *p01, *p10, *p11;       /* Φ */
    double *a0x, *a0v, *a1x, *a1v;       /* γ0 p_j, γ1 p_j */
    double *x, *v;                       /* state (a degenerate pair's is turned, D28) */
    double *cx;                          /* n_out × nd output weights on x */
    int n_out, n_model;                  /* output channels, the model's modes */
    const unsigned char *acc;            /* n_out: 1 if channel o reads η̈ (its cx holds −Ω² c) */
    const double *outc;                  /* n_out × (model modes) linear output coefficients */
    const double *proj, *sig;            /* per model mode: p_j, σ_j (the light settings) */
    double *cv;                          /* n_out × nd output weights on v */
} rs_bank_view;

typedef struct rs_renorm rs_renorm;

/* The runtime of model m (planned with synth.series = renormalised) over the bank of view b
 * (whose pointers must stay valid).  Allocates; the process routine does not. */
reissner_status rs_renorm_create(const reissner_model *m, const rs_bank_view *b, rs_renorm **out,
                                 char *err);
void rs_renorm_free(rs_renorm *r);
/* Base values anew from the view's σ_j, p_j (after a retune); Ω back to ω.  No allocation. */
void rs_renorm_rebase(rs_renorm *r);
/* Back to rest: Ω = ω, coefficients of the linear bank, the countdown restarted. */
void rs_renorm_reset(rs_renorm *r);
/* Before the step from t_n to t_{n+1} with inputs f0 = F[n], f1 = F[n+1]: while the input is
 * active (either nonzero) the instantaneous coupling (D22) every RS_RENORM_AINTERVAL samples
 * (call it every active sample), else the amplitude estimate (D21), and the coefficients
 * recomputed.  Returns the number of following samples for which, as long as the input stays
 * zero, the caller may skip the call: 0 while active (so that the first sample after the input
 * updates at once), RS_RENORM_INTERVAL − 1 after an update on a zero input.  No allocation. */
int rs_renorm_tick(rs_renorm *r, double f0, double f1);
/* Counters: shifts clamped to the stable range since creation (or reset), and the largest
 * |shift| in cents, max_k 1200 log2(Ω_k/ω_k), at the last update. */
unsigned long rs_renorm_clamps(const rs_renorm *r);
double rs_renorm_cents(const rs_renorm *r);
/* The renormalised engine's own indicator of its remaining error (D25), ρ_rn = √(E3/E1): the
 * energy norm of the fast, non-resonant order-3 response it leaves out against that of its
 * motion, at the last evaluation (after the input on the amplitudes of D21, see
 * RS_RENORM_RHO_EVERY; while the input is active on the state's amplitude estimate); 0 at
 * rest. */
double rs_renorm_rho(const rs_renorm *r);
/* Ω² in force per renormalised mode a (the model's mode m->rn_mode[a]), and how many updates
 * (ticks that rewrote the coefficients) since creation: a caller polls it to follow Ω². */
const double *rs_renorm_omega2(const rs_renorm *r);
/* ω_a² plus the share of mode a's shift that comes from the modes feeding orders ≥ 2 (k ≤ Kfeed:
 * Σ_{j feeds} Γ_aj A_j², or the instantaneous K_aj q̄_j², scaled like a clamped shift): what the
 * order-3 source of the runtime, which reads only the feeding modes, holds of the resonant part
 * and takes back (D27).  Equal to rs_renorm_omega2 when every mode feeds. */
const double *rs_renorm_omega2_feeding(const rs_renorm *r);
unsigned long rs_renorm_updates(const rs_renorm *r);
/* The update interval after the input (samples), and the largest angle step ω_d h the cheap
 * update continues from the last exact cos/sin (beyond it: recomputed exactly, D21). */
#define RS_RENORM_INTERVAL 256
#define RS_RENORM_AINTERVAL 8
#define RS_RENORM_DTH 0.05
/* The indicator ρ_rn (D25, O(n²)) is evaluated at the first update after the input and then at
 * every RS_RENORM_RHO_EVERY-th (every 1024 samples, 21 ms at 48 kHz; while the input is active,
 * every RS_RENORM_INTERVAL · RS_RENORM_RHO_EVERY samples). */
#define RS_RENORM_RHO_EVERY 4
/* For measurements (tests, bench): updates every `interval` samples after the input and every
 * `ainterval` samples while it is active, and the cheap (1) or exact (0) coefficients; the
 * defaults are RS_RENORM_INTERVAL, RS_RENORM_AINTERVAL and cheap. */
void rs_renorm_configure(rs_renorm *r, int interval, int ainterval, int cheap);
/* Degenerate polarisations (D28): the pairs found (b2 and b3 of one wavenumber, one frequency,
 * symmetric Γ), and for measurements the turn into the principal axes switched off (0: the
 * pair's two modes held as independent modes, D21/D22 alone) or on (1, the default). */
int rs_renorm_pairs(const rs_renorm *r);
/* The bank's order-1 state (eta, etadot over the model's modes, either NULL) as read in the
 * pairs' turned frames, turned back into the model's frame; and, after the caller set the bank's
 * state in the model's frame, the frames back to it (weights rewritten).  No allocation. */
void rs_renorm_state_to_model(const rs_renorm *r, double *eta, double *etadot);
void rs_renorm_state_set(rs_renorm *r);
void rs_renorm_set_polar(rs_renorm *r, int on);
/* Ω² per renormalised mode a in the model's own (unturned) frame, for the runtime of orders
 * ≥ 2 (D24): rs_renorm_omega2's, except that both modes of a turned pair get its mean weighted
 * by the principal squared amplitudes (exact for a linearly polarised pair, D28). */
const double *rs_renorm_omega2_model(const rs_renorm *r);
/* The renormalised runtime of a synth (NULL for the truncated series), for measurements; synth.c */
struct reissner_synth;
rs_renorm *rs_synth_renorm(struct reissner_synth *s);

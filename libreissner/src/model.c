/* libreissner — planning a model from a scene (reissner/model.h, MATH §4–§7): the mode set, the
 * projections, the output coefficients, the order-1 resonators at fs and the convergence
 * indicators' coefficients. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "model.h"
#include "renorm.h"
#include "strategy.h"

/* Kirchhoff–Carrier ratio max_j δω_j/σ_j from a modal state: count entries x[i], v[i] of mode
 * idx[i] (idx = NULL: mode i, the model's order). */
double rs_kc_ratio(const reissner_model *m, double kc_c, const double *x, const double *v,
                       const int *idx, int count)
{
    double S = 0;
    for (int i = 0; i < count; i++) {
        int j = idx ? idx[i] : i;
        const reissner_mode *md = &m->modal.modes[j];
        if (m->kc_w[j] == 0 || md->omega <= 0) continue;
        double a = v[i] / md->omega;
        S += m->kc_w[j] * (x[i] * x[i] + a * a);
    }
    return S == 0 ? 0.0 : kc_c * S;
}

/* The Kirchhoff–Carrier weight of mode j with decay rate sigma: q²/(2λρA ω σ) · EA/(2λ²L) · L/4
 * for a dynamic transverse main-branch mode (INF for σ = 0), else 0. */
double rs_kc_coef(const reissner_modal *mb, int j, double sigma)
{
    const reissner_mode *md = &mb->modes[j];
    const reissner_beam *b = &mb->beam;
    if ((md->family != REISSNER_FAM_PLANE2 && md->family != REISSNER_FAM_PLANE3) ||
        md->branch != REISSNER_BRANCH_MAIN || !md->dynamic || !(md->omega > 0))
        return 0.0;
    double c = md->q * md->q / (2.0 * b->lambda * b->J[3] * md->omega) * b->Sigma[3] /
               (2.0 * b->lambda * b->lambda * b->L) * b->L / 4.0;
    return sigma > 0 ? c / sigma : INFINITY;
}

/* |F̂(ω)| of the raised-cosine strike F(t) = ½ (1 − cos(Ωt)), 0 ≤ t ≤ T, Ω = 2π/T, unit
 * amplitude:  |F̂| = |sin(ωT/2)| Ω² / (ω |ω² − Ω²|)  (T/4 at ω = Ω, T/2 at ω = 0). */
static double strike_spectrum(double omega, double T)
{
    const double W = 2.0 * RS_PI / T;
    if (omega < 1e-9 * W) return 0.5 * T;
    if (fabs(omega - W) < 1e-6 * W) return 0.25 * T;
    return fabs(sin(0.5 * omega * T)) * W * W / (omega * fabs(omega * omega - W * W));
}

/* The envelope of |F̂(ω)| (strike_spectrum without its zeros |sin(ωT/2)| = 0), bounded by
 * ∫F dt = T/2: min(T/2, Ω²/(ω |ω² − Ω²|)). */
static double strike_envelope(double omega, double T)
{
    const double W = 2.0 * RS_PI / T, d = omega * fabs(omega * omega - W * W);
    return d > W * W / (0.5 * T) ? W * W / d : 0.5 * T;
}

double rs_mode_slope_weight(const reissner_mode *md)
{
    double c = 0;
    for (int i = 0; i < 6; i++) c = fmax(c, fabs(md->coef[i]));
    return md->q * md->q * c * c;
}

/* The slope energy of mode j after the design excitation (the scene's strike: its duration;
 * amplitude and the modes' σ cancel in the shares): the free oscillation's squared amplitude
 * (p_j |F̂(ω_j)|/ω_j)² times the mode's slope weight (MATH §6). */
static double feed_weight(const reissner_modal *mb, int j, double pj, double T)
{
    const reissner_mode *md = &mb->modes[j];
    if (!(md->omega > 0)) return 0.0;
    const double a = pj * strike_spectrum(md->omega, T) / md->omega;
    return a * a * rs_mode_slope_weight(md);
}

/* The design strike's slope energy outside the feeding set k ≤ Kfeed, as a share of the input
 * families' (MATH §6), and the runtime's budget for it: 10 dB above the design strike's share
 * (an input with more energy in the modes that do not feed is not what the set was measured
 * for).  Fills m->feed_drop, m->feed_budget, m->n_feed. */
static void feeding_share(reissner_model *m)
{
    const reissner_scene *s = &m->scene;
    const reissner_modal *mb = &m->modal;
    const reissner_modeset *set = &mb->set;
    double total = 0, out = 0;
    m->n_feed = 0;
    for (int j = 0; j < mb->n; j++) {
        const reissner_mode *md = &mb->modes[j];
        if (set->first_order[md->family] != 1) continue;
        double w = feed_weight(mb, j, m->proj[j], s->excite_duration);
        if (!isfinite(w)) w = 0;
        total += w;
        if (md->k <= set->Kfeed) m->n_feed++;
        else out += w;
    }
    m->feed_drop = total > 0 ? out / total : 0;
    m->feed_budget = m->feed_drop > 0 ? 10.0 * m->feed_drop : INFINITY;
}

void reissner_model_free(reissner_model *m)
{
    if (!m) return;
    reissner_modal_free(&m->modal);
    free(m->proj);
    free(m->outc);
    free(m->res);
    free(m->kc_w);
    free(m->rn_mode);
    free(m->rn_gamma);
    free(m->rn_e3);
    free(m);
}

/* Everything of the plan that follows from the basis (MATH §4-§6): the internal rate, which
 * modes are resonators, the rigid spin, the projections, the output coefficients, the order-1
 * resonators at fs and the Kirchhoff-Carrier coefficients.  Frees what a previous call made. */
static reissner_status model_arrays(reissner_model *m, char *err)
{
    reissner_status st = REISSNER_OK;
    const reissner_scene *s = &m->scene;
    const reissner_modeset set = m->modal.set;
    free(m->proj), free(m->outc), free(m->res), free(m->kc_w);
    m->proj = m->outc = m->kc_w = NULL;
    m->res = NULL;
    m->kc_c = 0;
    /* Internal rate: synth.oversample, or the order (auto).  Running the recursion at fs when the
     * feeding band allows it (MATH §6's alternative) was measured and not taken as the default:
     * steel-e2, 8 modes, 0.03 N, support.f1 against the reference at the same rate, -65 dB at
     * M = 1 (axial modes quasi-static above 0.45 fs; -50 dB with all of them resonators) against
     * -81 dB at M = 2: the first-order hold of the internal sources at fs leaves the floor. */
    if (m->M <= 0) m->M = s->oversample > 0 ? s->oversample : s->order;
    if (s->order > 1) {
        /* Families reached only at order n ≥ 2 are driven up to n times the band: their modes
         * are resonators up to the internal band (0.45 of the internal rate), quasi-static only
         * beyond.  (Quasi-static axial modes just above the output band left a −60 dB floor on
         * the order-2 axial force against the reference; dynamic ones follow the F² law.) */
        double wint = 2.0 * RS_PI * 0.45 * m->fs * m->M;
        m->modal.n_dynamic = 0;
        for (int j = 0; j < m->modal.n; j++) {
            reissner_mode *md = &m->modal.modes[j];
            if (set.first_order[md->family] >= 2 && md->omega < wint) md->dynamic = 1;
            m->modal.n_dynamic += md->dynamic;
        }
    }
    int n = m->modal.n;
    m->n_out = s->n_outputs;
    m->spin_j = -1;
    for (int j = 0; j < n; j++)
        if (m->modal.modes[j].family == REISSNER_FAM_TORSION && m->modal.modes[j].k == 0 &&
            m->modal.modes[j].dynamic)
            m->spin_j = j;
    m->proj = calloc((size_t)(n > 0 ? n : 1), sizeof *m->proj);
    m->outc = calloc((size_t)(n > 0 ? n : 1) * (size_t)(m->n_out > 0 ? m->n_out : 1),
                     sizeof *m->outc);
    m->res = calloc((size_t)(n > 0 ? n : 1), sizeof *m->res);
    m->kc_w = calloc((size_t)(n > 0 ? n : 1), sizeof *m->kc_w);
    if (!m->proj || !m->outc || !m->res || !m->kc_w) {
        return rs_error(err, REISSNER_ENOMEM, "model: out of memory (%d modes)", n);
    }
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &m->modal.modes[j];
        m->proj[j] = reissner_mode_project_load(&m->modal, j, s->load_type, s->excite_direction,
                                                s->excite_position, s->excite_width);
        if (!isfinite(m->proj[j])) {
            return rs_error(err, REISSNER_ENUM, "model: projection of mode %d is not finite", j);
        }
        for (int o = 0; o < m->n_out; o++)
            m->outc[(size_t)o * n + j] = reissner_mode_output_coef(&m->modal, j, &s->outputs[o]);
        if (md->dynamic &&
            (st = reissner_resonator_design(md->omega, md->sigma, 1.0 / m->fs, s->excite_hold,
                                            &m->res[j], err)))
            return st;
        if (md->family == REISSNER_FAM_PLANE2 || md->family == REISSNER_FAM_PLANE3) {
            double cb = md->coef[4] + md->coef[5]; /* one of them is zero */
            m->kc_w[j] = cb * cb * md->q * md->q;
            double c = rs_kc_coef(&m->modal, j, md->sigma);
            if (c > m->kc_c) m->kc_c = c;
        }
    }
    return st;
}

/* synth.series = renormalised (MATH §10): the order-1 resonators of the input families that can
 * glide (ω > σ: under-damped, the rigid spin ω = 0 excluded) and their Γ (D20).  Orders 2 and 3
 * run on the renormalised state (the runtime's order-1 resonators glide with the bank, D24; order
 * 3 is the non-resonant correction, D27). */
/* D26: the design strike's weights for skipping pairs (rs_renorm_select) of the renormalised
 * modes, into w (3 + n_out + 1 arrays of rn_n): A_a² of the design strike (its amplitude,
 * duration, position: p_a |F̂|/ω_a, with the strike spectrum's envelope: a mode near one of its
 * zeros glides off it, and the duration is a light change), the horizon τ_a = 1/√(2σ_a² + 3/H²) (the RMS time of
 * a phase error's weight e^{−2σt} over the mode's decay, and over the first H = 2 s of a
 * lossless one), and per channel the mode's share of its power: each output's linear term
 * (|c_oa| A_a ω_a^d, d its derivative order) and the slope energy (A_a² times the slope
 * weight, as feed_weight: what orders ≥ 2 and a support force see, and what does not depend on
 * the listening position). */
#define RN_HORIZON 2.0
static void renorm_weights(const reissner_model *m, double *w, rs_renorm_select *sel)
{
    const reissner_scene *s = &m->scene;
    const reissner_modal *mb = &m->modal;
    const int n = m->rn_n, nch = m->n_out + 1;
    double *a2 = w, *tau = w + n, *sh = w + 2 * (size_t)n;
    for (int a = 0; a < n; a++) {
        const int j = m->rn_mode[a];
        const reissner_mode *md = &mb->modes[j];
        const double A = s->excite_amplitude * m->proj[j] *
                         strike_envelope(md->omega, s->excite_duration) / md->omega;
        a2[a] = A * A;
        tau[a] = 1.0 / sqrt(2.0 * md->sigma * md->sigma + 3.0 / (RN_HORIZON * RN_HORIZON));
        for (int o = 0; o < m->n_out; o++) {
            const reissner_output *ou = &s->outputs[o];
            const int d = ou->kind == REISSNER_OUT_SUPPORT ? 0 : ou->deriv;
            const double y = m->outc[(size_t)o * mb->n + j] * A * pow(md->omega, d);
            sh[(size_t)o * n + a] = y * y;
        }
        sh[(size_t)m->n_out * n + a] = A * A * rs_mode_slope_weight(md);
    }
    for (int c = 0; c < nch; c++) {
        double t = 0;
        for (int a = 0; a < n; a++) t += isfinite(sh[(size_t)c * n + a]) ? sh[(size_t)c * n + a] : 0;
        for (int a = 0; a < n; a++) {
            double *x = &sh[(size_t)c * n + a];
            *x = !isfinite(*x) ? 1.0 : t > 0 ? *x / t : 0.0;
        }
    }
    sel->n_ch = nch;
    sel->a2 = a2, sel->tau = tau, sel->share = sh;
    sel->budget = pow(10.0, rs_gamma_budget_db(s->tolerance) / 20.0);
}

/* Γ from prev when its renormalised modes are m's (family, branch, k, in order): 1, else 0. */
static int renorm_take(reissner_model *m, const reissner_model *prev)
{
    if (!prev || !prev->rn_gamma || prev->rn_n != m->rn_n) return 0;
    for (int a = 0; a < m->rn_n; a++) {
        const reissner_mode *p = &prev->modal.modes[prev->rn_mode[a]];
        const reissner_mode *q = &m->modal.modes[m->rn_mode[a]];
        if (p->family != q->family || p->branch != q->branch || p->k != q->k) return 0;
    }
    memcpy(m->rn_gamma, prev->rn_gamma, (size_t)m->rn_n * (size_t)m->rn_n * sizeof *m->rn_gamma);
    if (prev->rn_e3)
        memcpy(m->rn_e3, prev->rn_e3, (size_t)m->rn_n * (size_t)m->rn_n * sizeof *m->rn_e3);
    m->rn_pairs = prev->rn_pairs;
    m->rn_budget_db = prev->rn_budget_db;
    return 1;
}

static reissner_status renorm_plan(reissner_model *m, const reissner_model *prev, char *err)
{
    const reissner_scene *s = &m->scene;
    /* (at order 1 an oversampled run only delays the bank's outputs by the decimator's latency,
     * to compare with an oversampled reference: the renormalised bank itself runs at fs) */
    const reissner_modal *mb = &m->modal;
    m->rn_mode = calloc((size_t)(mb->n > 0 ? mb->n : 1), sizeof *m->rn_mode);
    if (!m->rn_mode) return rs_error(err, REISSNER_ENOMEM, "model: out of memory");
    m->rn_n = m->rn_linear = 0;
    for (int j = 0; j < mb->n; j++) {
        const reissner_mode *md = &mb->modes[j];
        if (!md->dynamic || mb->set.first_order[md->family] != 1) continue;
        if (md->omega > md->sigma) m->rn_mode[m->rn_n++] = j;
        else m->rn_linear++;
    }
    const size_t nn = (size_t)(m->rn_n > 0 ? m->rn_n : 1);
    m->rn_gamma = calloc(nn * nn, sizeof *m->rn_gamma);
    m->rn_e3 = calloc(nn * nn, sizeof *m->rn_e3);
    if (!m->rn_gamma || !m->rn_e3) return rs_error(err, REISSNER_ENOMEM, "model: out of memory");
    m->rn_pairs = m->rn_n * (m->rn_n - 1) / 2;
    m->rn_budget_db = -INFINITY;
    if (renorm_take(m, prev)) return REISSNER_OK;
    /* D26: pairs skipped within synth.tolerance's share for the design strike; every pair at
     * synth.tolerance = 0 and for a continuous input (excite.kind = signal: no design strike,
     * any mode may be driven at resonance) */
    if (s->tolerance == 0 || s->excite_kind != REISSNER_EXCITE_STRIKE)
        return rs_renorm_gamma(s, mb, m->rn_n, m->rn_mode, m->rn_gamma, m->rn_e3, err);
    double *w = malloc((3 + (size_t)m->n_out) * nn * sizeof *w);
    if (!w) return rs_error(err, REISSNER_ENOMEM, "model: out of memory");
    rs_renorm_select sel;
    renorm_weights(m, w, &sel);
    m->rn_budget_db = rs_gamma_budget_db(s->tolerance);
    reissner_status st = rs_renorm_gamma_select(s, mb, m->rn_n, m->rn_mode, &sel, m->rn_gamma,
                                                m->rn_e3, &m->rn_pairs, err);
    free(w);
    return st;
}

reissner_status rs_model_build(const reissner_scene *scene, int kfeed, int M,
                               reissner_model **out, char *err)
{
    return rs_model_rebuild(scene, kfeed, M, NULL, out, err);
}

reissner_status rs_model_rebuild(const reissner_scene *scene, int kfeed, int M,
                                 const reissner_model *prev, reissner_model **out, char *err)
{
    reissner_status st;
    if (!scene || !out) return rs_error(err, REISSNER_EINVAL, "model: NULL argument");
    *out = NULL;
    reissner_model *m = calloc(1, sizeof *m);
    if (!m) return rs_error(err, REISSNER_ENOMEM, "model: out of memory");
    m->scene = *scene;
    m->M = M;
    if ((st = reissner_scene_validate(&m->scene, err))) goto fail;
    m->D = m->scene.source_interval > 0 ? m->scene.source_interval : 1;
    m->time_err_db = -INFINITY;
    const reissner_scene *s = &m->scene;
    if (s->order > 3) {
        st = rs_error(err, REISSNER_EUNSUP, "synth.order = %d is out of range (accepted: 1 to 3)",
                      s->order);
        goto fail;
    }
    if ((st = rs_strategy_check_order(s, err))) goto fail;
    reissner_beam beam;
    if ((st = reissner_beam_init(&beam, &s->beam, err))) goto fail;
    m->fs = s->sample_rate;
    m->cutoff = reissner_scene_effective_cutoff(s);
    if (m->cutoff >= 0.5 * m->fs) {
        st = rs_error(err, REISSNER_EINVAL,
                      "synth.cutoff = %g Hz is at or above the Nyquist frequency %g Hz of "
                      "synth.sample_rate = %g Hz (accepted: below %g Hz)",
                      m->cutoff, 0.5 * m->fs, m->fs, 0.5 * m->fs);
        goto fail;
    }
    unsigned fam = reissner_input_families(s->load_type, s->excite_direction);
    reissner_modeset set;
    if ((st = reissner_modeset_rule(&beam, fam, s->order, m->cutoff, s->modes, s->ref_cap,
                                    s->all_families, &set, err)))
        goto fail;
    if ((st = reissner_modal_build(&m->modal, &beam, &set, err))) goto fail;
    if (kfeed > 0 && kfeed < set.K) { /* the families first reached at order n keep k ≤ n·Kfeed */
        set.Kfeed = kfeed;
        for (int f = 0; f < REISSNER_NFAM; f++) {
            const int n = set.first_order[f];
            if (n >= 2 && set.kmax[f] > n * kfeed) set.kmax[f] = n * kfeed;
        }
        reissner_modal_free(&m->modal);
        if ((st = reissner_modal_build(&m->modal, &beam, &set, err))) goto fail;
    }
    if ((st = model_arrays(m, err))) goto fail;
    if (s->series == REISSNER_SERIES_RENORMALISED && (st = renorm_plan(m, prev, err))) goto fail;
    m->feed_err_db = -INFINITY;
    feeding_share(m);
    *out = m;
    return REISSNER_OK;
fail:
    reissner_model_free(m);
    return st;
}

/* Accessors: NULL models give NULL, 0 or NaN; indices out of range give NaN. */
const reissner_scene *reissner_model_scene(const reissner_model *m) { return m ? &m->scene : NULL; }
const reissner_modal *reissner_model_modal(const reissner_model *m) { return m ? &m->modal : NULL; }
int reissner_model_n_outputs(const reissner_model *m) { return m ? m->n_out : 0; }
double reissner_model_sample_rate(const reissner_model *m) { return m ? m->fs : NAN; }
double reissner_model_cutoff(const reissner_model *m) { return m ? m->cutoff : NAN; }
double reissner_model_projection(const reissner_model *m, int j)
{
    return m && j >= 0 && j < m->modal.n ? m->proj[j] : NAN;
}
double reissner_model_output_coef(const reissner_model *m, int o, int j)
{
    if (!m || o < 0 || o >= m->n_out || j < 0 || j >= m->modal.n) return NAN;
    return m->outc[(size_t)o * m->modal.n + j];
}

void reissner_model_print_summary(const reissner_model *m, FILE *f)
{
    if (!m || !f) return;
    const reissner_modal *mb = &m->modal;
    const reissner_beam *b = &mb->beam;
    int over = m->M;
    fprintf(f, "scene: preset %s, order %d, %g Hz (internal %g Hz), cutoff %g Hz\n",
            m->scene.preset, m->scene.order, m->fs, m->fs * over, m->cutoff);
    fprintf(f, "beam: L = %.6g m (vibrating %.6g m), lambda = 1 + %.3e, kappa = %.6g N\n", b->L,
            b->ell, b->lambda - 1.0, b->kappa);
    for (int fam = 0; fam < REISSNER_NFAM; fam++) {
        if (mb->set.kmax[fam] < 0) continue;
        for (int br = 0; br < 2; br++) {
            int cnt = 0, dyn = 0;
            double fmin = INFINITY, fmax = 0;
            for (int j = 0; j < mb->n; j++) {
                const reissner_mode *md = &mb->modes[j];
                if ((int)md->family != fam || (int)md->branch != br) continue;
                cnt++;
                dyn += md->dynamic;
                double fr = md->omega / (2.0 * RS_PI);
                if (fr < fmin) fmin = fr;
                if (fr > fmax) fmax = fr;
            }
            if (!cnt) continue;
            fprintf(f, "  %-8s %-7s %4d modes (%d dynamic, %d quasi-static), %.6g .. %.6g Hz, "
                       "first reached at order %d\n",
                    reissner_family_name((reissner_family)fam), br ? "shear" : "main", cnt, dyn,
                    cnt - dyn, fmin, fmax, mb->set.first_order[fam]);
        }
    }
    if (m->scene.series == REISSNER_SERIES_RENORMALISED) {
        double gmin = INFINITY, gmax = -INFINITY;
        for (int a = 0; a < m->rn_n; a++) {
            const double g = m->rn_gamma[(size_t)a * m->rn_n + a];
            if (g < gmin) gmin = g;
            if (g > gmax) gmax = g;
        }
        fprintf(f, "series: renormalised, %d modes glide (Gamma_kk %.4g .. %.4g /s^2), %d stay "
                   "linear (omega = 0 or over-damped)",
                m->rn_n, m->rn_n ? gmin : 0.0, m->rn_n ? gmax : 0.0, m->rn_linear);
        for (int j = 0, shown = 0; j < mb->n && m->rn_linear > 0; j++) {
            const reissner_mode *md = &mb->modes[j];
            if (!md->dynamic || mb->set.first_order[md->family] != 1 || md->omega > md->sigma)
                continue;
            fprintf(f, "%s %s k=%d", shown++ ? "," : ":", reissner_family_name(md->family), md->k);
        }
        const int tp = m->rn_n * (m->rn_n - 1) / 2;
        if (isfinite(m->rn_budget_db))
            fprintf(f, "; Gamma_kj of %d of %d pairs (the others' estimated error within %.1f dB "
                       "re the output for the design strike: synth.tolerance = %g dB less 6 dB)",
                    m->rn_pairs, tp, m->rn_budget_db, m->scene.tolerance);
        else
            fprintf(f, "; Gamma_kj of every pair (%d: %s)", tp,
                    m->scene.tolerance == 0 ? "synth.tolerance = 0" : "excite.kind = signal");
        fprintf(f, "\n");
    }
    if (m->scene.order > 1) {
        if (m->scene.feed > 0)
            fprintf(f, "feeding: k <= %d, %d modes feed orders >= 2 (given: synth.feed = %d, not "
                       "measured); the design strike's slope energy left out %.1f dB\n",
                    mb->set.Kfeed, m->n_feed, m->scene.feed,
                    m->feed_drop > 0 ? 10.0 * log10(m->feed_drop) : -INFINITY);
        else if (m->scene.tolerance != 0)
            fprintf(f, "feeding: k <= %d, %d modes feed orders >= 2 (synth.tolerance = %g dB); "
                       "the design strike's slope energy left out %.1f dB; error measured "
                       "against every mode feeding %.1f dB re the output\n",
                    mb->set.Kfeed, m->n_feed, m->scene.tolerance,
                    m->feed_drop > 0 ? 10.0 * log10(m->feed_drop) : -INFINITY, m->feed_err_db);
        else
            fprintf(f, "feeding: every mode feeds orders >= 2 (synth.tolerance = 0)\n");
        if (m->scene.synth_hold == REISSNER_HOLD_CUBIC)
            fprintf(f, "source interval: %d internal step%s (cubic hold while the input is "
                       "silent, FOH while it is not; synth.source_interval = %d%s)%s",
                    m->D, m->D == 1 ? "" : "s", m->scene.source_interval,
                    m->scene.source_interval == 0 ? ", auto" : "",
                    isfinite(m->time_err_db) ? "" : "\n");
        if (m->scene.synth_hold == REISSNER_HOLD_CUBIC && isfinite(m->time_err_db)) {
            fprintf(f, "; error measured against every step %.1f dB re the output", m->time_err_db);
            if (m->scene.source_interval == 0)
                fprintf(f, " (budget %.1f dB: %s, less 3 dB)",
                        rs_interval_budget_db(m->scene.tolerance, m->feed_err_db),
                        m->scene.feed > 0 ? "all of the tolerance, the feeding set given"
                                          : "the tolerance the feeding set leaves");
            fprintf(f, "\n");
        }
        int np;
        const rs_strategy *st = rs_strategy_choose(&m->modal, &m->scene, &np);
        fprintf(f, "strategy: %s (%d points%s%s)\n", st->name, np,
                st->id == REISSNER_STRATEGY_TENSOR ? ": " : ", ", st->rule);
    }
}

int reissner_model_feeding(const reissner_model *m, int *kfeed, double *dropped_db,
                           double *predicted_db)
{
    if (!m) return 0;
    const double d = m->feed_drop > 0 ? 10.0 * log10(m->feed_drop) : -INFINITY;
    if (kfeed) *kfeed = m->modal.set.Kfeed;
    if (dropped_db) *dropped_db = d;
    if (predicted_db) *predicted_db = m->feed_err_db;
    return m->n_feed;
}

int reissner_model_oversample(const reissner_model *m) { return m ? m->M : 0; }

int reissner_model_source_interval(const reissner_model *m, double *err_db)
{
    if (err_db) *err_db = m ? m->time_err_db : -INFINITY;
    return m ? m->D : 0;
}

int reissner_model_renormalised(const reissner_model *m) { return m ? m->rn_n : 0; }

int reissner_model_renormalised_mode(const reissner_model *m, int a)
{
    return m && a >= 0 && a < m->rn_n ? m->rn_mode[a] : -1;
}

/* Γ_kj of the plan (D20) by model indices. */
double reissner_model_gamma(const reissner_model *m, int k, int j)
{
    if (!m) return NAN;
    int a = -1, b = -1;
    for (int i = 0; i < m->rn_n; i++) {
        if (m->rn_mode[i] == k) a = i;
        if (m->rn_mode[i] == j) b = i;
    }
    return a < 0 || b < 0 ? NAN : m->rn_gamma[(size_t)a * m->rn_n + b];
}

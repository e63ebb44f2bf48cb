/* libreissner — the synth: running a planned model (reissner/synth.h, MATH §5–§7).  Order 1: exact modal
 * resonators (D8) in structure-of-arrays form, so the inner loops vectorise. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "reissner/resonator.h"
#include "model.h"
#include "reissner/synth.h"
#include "renorm.h"
#include "volterra.h"

struct reissner_synth {
    const reissner_model *m;
    int nd;         /* dynamic modes */
    int n_out;
    int *idx;       /* model index of dynamic mode i */
    double *p00, *p01, *p10, *p11;   /* Φ */
    double *a0x, *a0v, *a1x, *a1v;   /* γ0 p_j, γ1 p_j */
    double *x, *v;                   /* state */
    double *cx, *cv;                 /* n_out × nd output weights on x and v */
    double *dfeed;                   /* n_out direct feed-through of the input */
    double fprev;                    /* previous input sample */
    reissner_synth_status status;
    void *block;                     /* one allocation holding every array */
    rs_volterra *vol;                /* orders >= 2 or oversampled: the Volterra runtime, for
                                        orders 2..N (order 1 is this bank, every mode, at fs) */
    double *dl;                      /* n_out × dlen: the bank's outputs delayed by the runtime's
                                        latency (its decimator's delay), a ring */
    int dlen, dpos;
    /* the light settings in force (reissner_synth_retune): per mode p_j, σ_j, output
     * coefficients (n_out × n), and the Kirchhoff–Carrier coefficient */
    double *proj, *sig, *outc, kc_c;
    reissner_scene light;            /* the scene of the light settings */
    int spin_i;                      /* dynamic index of the rigid spin, -1: none */
    /* per dynamic mode of the input families: its slope weight q² c² (0 elsewhere) and whether it
     * feeds the products (the feeding share of the status) */
    double *sw;
    unsigned char *feeds;
    rs_renorm *rn;                   /* synth.series = renormalised: the gliding bank (MATH §10) */
    int rn_skip;                     /* samples of zero input before its next tick */
    unsigned long rn_seen;           /* with orders ≥ 2: the schedule's updates passed on to the
                                        runtime (rs_volterra_set_omega1) */
    double *rn_om2;                  /* with orders ≥ 2: Ω² over the model's modes (ω² where
                                        nothing glides), then ω² + the feeding modes' share of
                                        the shift (D27), for the runtime */
    unsigned char acc[REISSNER_MAX_OUTPUTS]; /* channel o reads η̈ (its weights hold −Ω² c) */
};

void reissner_synth_free(reissner_synth *s)
{
    if (!s) return;
    rs_volterra_free(s->vol);
    rs_renorm_free(s->rn);
    free(s->rn_om2);
    free(s->dl);
    free(s->sw);
    free(s->feeds);
    free(s->block);
    free(s->proj);
    free(s->sig);
    free(s->outc);
    free(s);
}

/* The fast bank's coefficients from resonators res[j] (per model mode, at fs; NULL: designed
 * here from σ_j) and the synth's light settings (p_j, σ_j, output coefficients): Φ, γ·p, the
 * output weights on x and v, the direct feed-through. */
static reissner_status bank_fill(reissner_synth *s, const reissner_resonator *res, char *err)
{
    const reissner_model *m = s->m;
    const size_t nn = (size_t)(s->nd > 0 ? s->nd : 1);
    memset(s->dfeed, 0, (size_t)(s->n_out + 1) * sizeof(double));
    memset(s->cx, 0, (size_t)s->n_out * nn * sizeof(double));
    memset(s->cv, 0, (size_t)s->n_out * nn * sizeof(double));
    int i = 0;
    for (int j = 0; j < m->modal.n; j++) {
        const reissner_mode *md = &m->modal.modes[j];
        const reissner_resonator *r = res ? &res[j] : NULL;
        double pj = s->proj[j];
        if (!md->dynamic) {
            /* quasi-static mode (above the cutoff): η_j = p_j F/ω_j², residual flexibility (§6),
             * a direct feed-through of the input into value outputs.  Its rates (p_j Ḟ/ω_j²)
             * are left out: they are below the rounding of the dynamic part at audio rates. */
            for (int o = 0; o < s->n_out; o++) {
                const reissner_output *ou = &m->scene.outputs[o];
                int d = ou->kind == REISSNER_OUT_SUPPORT ? 0 : ou->deriv;
                if (d == 0 && md->omega > 0 && !m->scene.no_quasistatic)
                    s->dfeed[o] += s->outc[(size_t)o * m->modal.n + j] * pj / (md->omega * md->omega);
            }
            continue;
        }
        reissner_resonator rd;
        if (!res) {
            reissner_status st = reissner_resonator_design(md->omega, s->sig[j], 1.0 / m->fs,
                                                           m->scene.excite_hold, &rd, err);
            if (st) return st;
            r = &rd;
        }
        s->idx[i] = j;
        s->p00[i] = r->phi[0];
        s->p01[i] = r->phi[1];
        s->p10[i] = r->phi[2];
        s->p11[i] = r->phi[3];
        s->a0x[i] = r->g0[0] * pj;
        s->a0v[i] = r->g0[1] * pj;
        s->a1x[i] = r->g1[0] * pj;
        s->a1v[i] = r->g1[1] * pj;
        for (int o = 0; o < s->n_out; o++) {
            double c = s->outc[(size_t)o * m->modal.n + j];
            int d = m->scene.outputs[o].kind == REISSNER_OUT_SUPPORT ? 0
                                                                      : m->scene.outputs[o].deriv;
            size_t k = (size_t)o * nn + (size_t)i;
            if (d == 0) s->cx[k] = c;
            else if (d == 1) s->cv[k] = c;
            else { /* η̈ = p F − 2σ η̇ − ω² η */
                s->cx[k] = -md->omega * md->omega * c;
                s->cv[k] = -2.0 * s->sig[j] * c;
                s->dfeed[o] += c * pj;
            }
        }
        i++;
    }
    return REISSNER_OK;
}

reissner_status reissner_synth_create(const reissner_model *m, reissner_synth **out, char *err)
{
    if (!m || !out) return rs_error(err, REISSNER_EINVAL, "synth: NULL argument");
    *out = NULL;
    reissner_synth *s = calloc(1, sizeof *s);
    if (!s) return rs_error(err, REISSNER_ENOMEM, "synth: out of memory");
    s->m = m;
    s->n_out = m->n_out;
    if (m->scene.order > 1 || m->scene.oversample > 1) {
        reissner_status st = rs_volterra_create(m, &s->vol, err);
        if (st) {
            free(s);
            return st;
        }
        s->dlen = rs_volterra_latency(s->vol);
        s->dl = calloc((size_t)(s->n_out > 0 ? s->n_out : 1) * (size_t)(s->dlen > 0 ? s->dlen : 1),
                       sizeof(double));
        if (!s->dl) {
            rs_volterra_free(s->vol);
            free(s);
            return rs_error(err, REISSNER_ENOMEM, "synth: out of memory");
        }
    }
    int nd = 0;
    for (int j = 0; j < m->modal.n; j++) nd += m->modal.modes[j].dynamic;
    s->nd = nd;
    size_t nn = (size_t)(nd > 0 ? nd : 1);
    size_t nvec = 10 + 2 * (size_t)s->n_out; /* arrays of nd doubles */
    size_t bytes = nvec * nn * sizeof(double) + (size_t)(s->n_out + 1) * sizeof(double) +
                   nn * sizeof(int);
    s->block = calloc(1, bytes);
    if (!s->block) {
        free(s);
        return rs_error(err, REISSNER_ENOMEM, "synth: out of memory (%d modes)", nd);
    }
    double *p = s->block;
    double **arrs[] = {&s->p00, &s->p01, &s->p10, &s->p11, &s->a0x,
                       &s->a0v, &s->a1x, &s->a1v, &s->x,   &s->v};
    for (size_t i = 0; i < 10; i++, p += nn) *arrs[i] = p;
    s->cx = p;
    p += (size_t)s->n_out * nn;
    s->cv = p;
    p += (size_t)s->n_out * nn;
    s->dfeed = p;
    p += s->n_out + 1;
    s->idx = (int *)p;
    const int n = m->modal.n;
    s->proj = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
    s->sig = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
    s->outc = calloc((size_t)(n > 0 ? n : 1) * (size_t)(s->n_out > 0 ? s->n_out : 1),
                     sizeof(double));
    if (!s->proj || !s->sig || !s->outc) {
        reissner_synth_free(s);
        return rs_error(err, REISSNER_ENOMEM, "synth: out of memory (%d modes)", n);
    }
    for (int j = 0; j < n; j++) {
        s->proj[j] = m->proj[j];
        s->sig[j] = m->modal.modes[j].sigma;
        for (int o = 0; o < s->n_out; o++)
            s->outc[(size_t)o * n + j] = m->outc[(size_t)o * n + j];
    }
    s->kc_c = m->kc_c;
    s->light = m->scene;
    bank_fill(s, m->res, NULL);
    s->spin_i = -1; /* the rigid spin's index among the dynamic modes */
    for (int i = 0; i < s->nd; i++)
        if (s->idx[i] == m->spin_j) s->spin_i = i;
    s->sw = calloc(nn, sizeof *s->sw);
    s->feeds = calloc(nn, 1);
    if (!s->sw || !s->feeds) {
        reissner_synth_free(s);
        return rs_error(err, REISSNER_ENOMEM, "synth: out of memory (%d modes)", nd);
    }
    for (int i = 0; i < s->nd; i++) {
        const reissner_mode *md = &m->modal.modes[s->idx[i]];
        if (m->modal.set.first_order[md->family] != 1 || !(md->omega > 0)) continue;
        s->sw[i] = rs_mode_slope_weight(md);
        s->feeds[i] = md->k <= m->modal.set.Kfeed;
    }
    s->status.feed_budget = m->feed_budget;
    if (m->scene.series == REISSNER_SERIES_RENORMALISED) {
        for (int o = 0; o < s->n_out; o++)
            s->acc[o] = m->scene.outputs[o].kind != REISSNER_OUT_SUPPORT &&
                        m->scene.outputs[o].deriv == 2;
        const rs_bank_view bv = {s->nd, s->idx, s->p00, s->p01, s->p10, s->p11, s->a0x, s->a0v,
                                 s->a1x, s->a1v, s->x, s->v, s->cx, s->n_out, m->modal.n, s->acc,
                                 s->outc, s->proj, s->sig, s->cv};
        reissner_status st = rs_renorm_create(m, &bv, &s->rn, err);
        if (st) {
            reissner_synth_free(s);
            return st;
        }
        s->rn_seen = rs_renorm_updates(s->rn);
        if (s->vol) { /* the runtime's order-1 resonators glide with the bank (MATH §10) */
            s->rn_om2 = calloc(2 * (size_t)(n > 0 ? n : 1), sizeof *s->rn_om2);
            if (!s->rn_om2) {
                reissner_synth_free(s);
                return rs_error(err, REISSNER_ENOMEM, "synth: out of memory (%d modes)", n);
            }
            for (int j = 0; j < n; j++)
                s->rn_om2[j] = s->rn_om2[n + j] =
                    m->modal.modes[j].omega * m->modal.modes[j].omega;
        }
    }
    *out = s;
    return REISSNER_OK;
}

/* The bank at rest: its states, the delayed outputs, the previous input sample. */
static void bank_rest(reissner_synth *s)
{
    memset(s->x, 0, (size_t)s->nd * sizeof(double));
    memset(s->v, 0, (size_t)s->nd * sizeof(double));
    if (s->dl) memset(s->dl, 0, (size_t)s->n_out * (size_t)s->dlen * sizeof(double));
    s->dpos = 0;
    s->fprev = 0;
}

void reissner_synth_reset(reissner_synth *s)
{
    if (!s) return;
    if (s->vol) rs_volterra_reset(s->vol);
    s->status.kc_ratio = s->status.kc_ratio_max = 0;
    s->status.rho31 = s->status.rho31_max = 0;
    s->status.spin = s->status.spin_max = 0;
    s->status.feed_share = s->status.feed_share_max = 0;
    s->status.renorm_cents = s->status.renorm_cents_max = 0;
    s->status.renorm_rho = s->status.renorm_rho_max = 0;
    bank_rest(s);
    if (s->rn) rs_renorm_reset(s->rn);
    s->rn_skip = 0;
}

void reissner_synth_get_status(const reissner_synth *s, reissner_synth_status *st)
{
    if (s && st) *st = s->status;
}

reissner_status reissner_synth_get_state(const reissner_synth *s, int order, double *eta,
                                         double *etadot)
{
    if (!s || order < 1 || order > s->m->scene.order) return REISSNER_EINVAL;
    int n = s->m->modal.n;
    if (order >= 2) { /* the runtime's orders (quasi-static modes report 0) */
        rs_volterra_get_state(s->vol, order, eta, etadot);
        return REISSNER_OK;
    }
    if (eta) memset(eta, 0, (size_t)n * sizeof(double));
    if (etadot) memset(etadot, 0, (size_t)n * sizeof(double));
    for (int i = 0; i < s->nd; i++) {
        if (eta) eta[s->idx[i]] = s->x[i];
        if (etadot) etadot[s->idx[i]] = s->v[i];
    }
    if (s->rn) rs_renorm_state_to_model(s->rn, eta, etadot); /* turned pairs (MATH D28) */
    return REISSNER_OK;
}

reissner_status reissner_synth_retune(reissner_synth *s, const reissner_scene *scene, char *err)
{
    if (!s || !scene) return rs_error(err, REISSNER_EINVAL, "retune: NULL argument");
    const reissner_model *m = s->m;
    reissner_scene t = *scene;
    reissner_status st;
    if ((st = reissner_scene_validate(&t, err))) return st;
    /* the light keys are those of the scene's key table (reissner_scene_key_weight) */
    const int heavy = reissner_scene_heavy_difference(&m->scene, &t);
    if (heavy >= 0) {
        char key[48], light[400];
        return rs_error(err, REISSNER_EUNSUP,
                        "retune: %s differs from the planned scene (accepted without a new plan: "
                        "%s)",
                        reissner_scene_key_name(heavy, key, sizeof key),
                        reissner_scene_light_keys_text(light, sizeof light));
    }
    const reissner_modal *mb = &m->modal;
    const int n = mb->n, no = s->n_out;
    const double s0 = t.beam.sigma0, s1 = t.beam.sigma1;
    if (!(s0 >= 0 && s1 >= 0 && isfinite(s0) && isfinite(s1)))
        return rs_error(err, REISSNER_EINVAL, "retune: loss sigma0 = %g, sigma1 = %g (accepted: "
                        "finite, >= 0)", s0, s1);
    /* the light settings of every mode: σ_j = σ0 + σ1 ω_j² (as the basis), p_j, outputs */
    double kc = 0;
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &mb->modes[j];
        double sg = s0 + s1 * md->omega * md->omega;
        /* (a windowed load's projection allocates: it cannot move here, its position is heavy) */
        double pj = t.excite_position == s->light.excite_position
                        ? s->proj[j]
                        : reissner_mode_project_load(mb, j, t.load_type, t.excite_direction,
                                                     t.excite_position, t.excite_width);
        if (!isfinite(sg) || !isfinite(pj))
            return rs_error(err, REISSNER_ENUM, "retune: mode %d: decay rate %g, projection %g",
                            j, sg, pj);
        s->sig[j] = sg;
        s->proj[j] = pj;
        for (int o = 0; o < no; o++)
            s->outc[(size_t)o * n + j] = reissner_mode_output_coef(mb, j, &t.outputs[o]);
        double c = rs_kc_coef(mb, j, sg);
        if (c > kc) kc = c;
    }
    s->kc_c = kc;
    s->light = t;
    if (s->vol && (st = rs_volterra_retune(s->vol, &t, s->proj, s->outc, s->sig, err))) return st;
    st = bank_fill(s, NULL, err); /* the fast bank: its resonators at fs, every coefficient */
    if (!st && s->rn) { /* the gliding coefficients at the new loss */
        rs_renorm_rebase(s->rn);
        s->rn_skip = 0;
    }
    return st;
}

const reissner_scene *reissner_synth_scene(const reissner_synth *s)
{
    return s ? &s->light : NULL;
}

const reissner_model *reissner_synth_model(const reissner_synth *s) { return s ? s->m : NULL; }

rs_renorm *rs_synth_renorm(reissner_synth *s) { return s ? s->rn : NULL; }

reissner_status reissner_synth_set_profiling(reissner_synth *s, int on)
{
    if (!s || (on != 0 && on != 1)) return REISSNER_EINVAL;
    if (s->vol) rs_volterra_profile(s->vol, on, NULL, NULL);
    return REISSNER_OK;
}

reissner_status reissner_synth_get_profile(const reissner_synth *s, reissner_synth_profile *p)
{
    if (!s || !p) return REISSNER_EINVAL;
    memset(p, 0, sizeof *p);
    if (!s->vol) return REISSNER_OK;
    double ns[RS_PROF_N];
    rs_volterra_profile(s->vol, -1, ns, &p->steps);
    p->resonators_ns = ns[RS_PROF_RESONATORS];
    p->fields_ns = ns[RS_PROF_FIELDS];
    p->sources_ns = ns[RS_PROF_SOURCES];
    p->outputs_ns = ns[RS_PROF_OUTPUTS];
    p->decimation_ns = ns[RS_PROF_DECIMATION];
    double ops[RS_PROF_N];
    rs_volterra_opcount(s->vol, ops);
    p->resonators_ops = ops[RS_PROF_RESONATORS];
    p->fields_ops = ops[RS_PROF_FIELDS];
    p->sources_ops = ops[RS_PROF_SOURCES];
    p->outputs_ops = ops[RS_PROF_OUTPUTS];
    p->decimation_ops = ops[RS_PROF_DECIMATION];
    return REISSNER_OK;
}

reissner_status reissner_synth_set_state(reissner_synth *s, int order, const double *eta,
                                         const double *etadot)
{
    if (!s || order != 1 || !eta || !etadot) return REISSNER_EINVAL;
    const int n = s->m->modal.n;
    for (int j = 0; j < n; j++)
        if (!isfinite(eta[j]) || !isfinite(etadot[j])) return REISSNER_EINVAL;
    if (s->vol) rs_volterra_set_order1(s->vol, eta, etadot);
    for (int i = 0; i < s->nd; i++) {
        s->x[i] = eta[s->idx[i]];
        s->v[i] = etadot[s->idx[i]];
    }
    if (s->rn) rs_renorm_state_set(s->rn); /* the pairs' frames back to the model's (D28) */
    return REISSNER_OK;
}

/* The order-1 runtime (D8), per sample and mode:  s_n = Φ s_{n−1} + γ0 p F[n−1] + γ1 p F[n],
 * and per output  y_o[n] = cx_o·x + cv_o·v + d_o F[n].
 *
 * The mode loops take the modes in pairs, written out, so that GCC's vectoriser at -O2 (whose
 * "very cheap" cost model refuses any loop that would need a scalar epilogue) turns each pair into
 * one SSE2 vector, with two partial sums for the output; an odd last mode is done on its own.  The
 * first output is accumulated in the same pass as the state update.  Each state component is
 * computed with exactly the operations, in the order, of the plain formula, so the states are
 * bit-identical to a naive loop (up to the sign of zero); only the outputs are summed in another
 * order (pairs), which changes them by rounding.  bank_step is specialised through constant flags
 * after inlining: `drive` 0 skips the input terms (F[n−1] = F[n] = 0: the free decay after a
 * strike), `foh` 0 skips the γ1 terms (zero-order hold: γ1 = 0), `out1` 1 returns output 0. */
#if defined(__GNUC__)
#define RS_KERNEL static inline __attribute__((always_inline))
#else
#define RS_KERNEL static inline
#endif

RS_KERNEL double bank_step(const reissner_synth *restrict s, double f0, double f1,
                           const int drive, const int foh, const int out1)
{
    const int nd = s->nd;
    const double *restrict p00 = s->p00, *restrict p01 = s->p01, *restrict p10 = s->p10,
                           *restrict p11 = s->p11, *restrict a0x = s->a0x, *restrict a0v = s->a0v,
                           *restrict a1x = s->a1x, *restrict a1v = s->a1v, *restrict cx = s->cx,
                           *restrict cv = s->cv;
    double *restrict x = s->x, *restrict v = s->v;
    double acc0 = 0.0, acc1 = 0.0;
    int i = 0;
    for (; i + 1 < nd; i += 2) {
        const double x0 = x[i], v0 = v[i], x1 = x[i + 1], v1 = v[i + 1];
        double xn0 = p00[i] * x0 + p01[i] * v0, xn1 = p00[i + 1] * x1 + p01[i + 1] * v1;
        double vn0 = p10[i] * x0 + p11[i] * v0, vn1 = p10[i + 1] * x1 + p11[i + 1] * v1;
        if (drive) {
            xn0 += a0x[i] * f0, xn1 += a0x[i + 1] * f0;
            vn0 += a0v[i] * f0, vn1 += a0v[i + 1] * f0;
            if (foh) {
                xn0 += a1x[i] * f1, xn1 += a1x[i + 1] * f1;
                vn0 += a1v[i] * f1, vn1 += a1v[i + 1] * f1;
            }
        }
        x[i] = xn0, x[i + 1] = xn1;
        v[i] = vn0, v[i + 1] = vn1;
        if (out1) {
            acc0 += cx[i] * xn0 + cv[i] * vn0;
            acc1 += cx[i + 1] * xn1 + cv[i + 1] * vn1;
        }
    }
    if (i < nd) {
        const double x0 = x[i], v0 = v[i];
        double xn0 = p00[i] * x0 + p01[i] * v0, vn0 = p10[i] * x0 + p11[i] * v0;
        if (drive) {
            xn0 += a0x[i] * f0, vn0 += a0v[i] * f0;
            if (foh) xn0 += a1x[i] * f1, vn0 += a1v[i] * f1;
        }
        x[i] = xn0, v[i] = vn0;
        if (out1) acc0 += cx[i] * xn0 + cv[i] * vn0;
    }
    return acc0 + acc1;
}

/* cx·x + cv·v, two partial sums (vectorised like bank_step). */
static double dot2(const double *restrict cx, const double *restrict x, const double *restrict cv,
                   const double *restrict v, int n)
{
    double acc0 = 0.0, acc1 = 0.0;
    int i = 0;
    for (; i + 1 < n; i += 2) {
        acc0 += cx[i] * x[i] + cv[i] * v[i];
        acc1 += cx[i + 1] * x[i + 1] + cv[i + 1] * v[i + 1];
    }
    if (i < n) acc0 += cx[i] * x[i] + cv[i] * v[i];
    return acc0 + acc1;
}

static int all_zero(const double *a, int n)
{
    for (int i = 0; i < n; i++)
        if (a[i] != 0.0) return 0;
    return 1;
}

/* One sample: the state update and output 0 (if out1) in one pass. */
static double bank_step_any(const reissner_synth *s, double f0, double f1, int foh, int out1)
{
    if (f0 == 0.0 && f1 == 0.0)
        return out1 ? bank_step(s, 0, 0, 0, 0, 1) : bank_step(s, 0, 0, 0, 0, 0);
    if (foh) return out1 ? bank_step(s, f0, f1, 1, 1, 1) : bank_step(s, f0, f1, 1, 1, 0);
    return out1 ? bank_step(s, f0, f1, 1, 0, 1) : bank_step(s, f0, f1, 1, 0, 0);
}

/* The convergence indicator at the end of a block (O(modes), no allocation). */
static void update_kc(reissner_synth *s)
{
    const reissner_model *m = s->m;
    s->status.kc_ratio = rs_kc_ratio(m, s->kc_c, s->x, s->v, s->idx, s->nd);
    if (s->status.kc_ratio > s->status.kc_ratio_max) s->status.kc_ratio_max = s->status.kc_ratio;
    s->status.rho31 = s->vol ? rs_volterra_rho31(s->vol) : 0.0;
    if (s->status.rho31 > s->status.rho31_max) s->status.rho31_max = s->status.rho31;
    if (s->status.kc_ratio > 1.0 && !s->rn) s->status.kc_warnings++; /* the truncated series' */
    if (s->status.rho31 > (s->rn ? REISSNER_RHO31_RENORM_LIMIT : REISSNER_RHO31_LIMIT))
        s->status.rho31_warnings++;
    if (s->vol) { /* the share of the order-1 slope energy outside the feeding set */
        double all = 0, out = 0;
        for (int i = 0; i < s->nd; i++) {
            if (s->sw[i] == 0) continue;
            const double w = m->modal.modes[s->idx[i]].omega, a = s->v[i] / w;
            const double e = s->sw[i] * (s->x[i] * s->x[i] + a * a);
            all += e;
            if (!s->feeds[i]) out += e;
        }
        s->status.feed_share = all > 0 ? out / all : 0.0;
        if (s->status.feed_share > s->status.feed_share_max)
            s->status.feed_share_max = s->status.feed_share;
        if (s->status.feed_share > s->status.feed_budget) s->status.feed_warnings++;
    }
    if (m->spin_j >= 0 && s->spin_i >= 0) { /* the rigid spin's angle: a1 = coef · η */
        s->status.spin = fabs(m->modal.modes[m->spin_j].coef[0] * s->x[s->spin_i]);
        if (s->status.spin > s->status.spin_max) s->status.spin_max = s->status.spin;
        if (s->status.spin > 1.0) s->status.spin_warnings++;
    }
}

int reissner_synth_latency(const reissner_synth *s)
{
    return s && s->vol ? rs_volterra_latency(s->vol) : 0;
}

static reissner_status process_chunks(reissner_synth *s, const double *in, double *const *out,
                                      double *const *out_orders, size_t n);

reissner_status reissner_synth_process_orders(reissner_synth *s, const double *in,
                                              double *const *out_orders, size_t n)
{
    if (!s || (!out_orders && n > 0)) return REISSNER_EINVAL;
    if (!s->vol) return reissner_synth_process(s, in, out_orders, n); /* one part per channel */
    const int N = s->m->scene.order;
    for (int o = 0; o < s->n_out * N && n > 0; o++)
        if (!out_orders[o]) return REISSNER_EINVAL;
    double *first[REISSNER_MAX_OUTPUTS]; /* order 1 of each channel */
    for (int o = 0; o < s->n_out; o++) first[o] = out_orders[(size_t)o * N];
    return process_chunks(s, in, first, out_orders, n);
}


/* Blocks longer than this are processed in pieces, so that the per-block checks (non-finite
 * values, the flush of decayed states before they turn subnormal) run at least this often. */
#define RS_MAX_BLOCK 4096

reissner_status reissner_synth_process(reissner_synth *s, const double *in, double *const *out,
                                       size_t n)
{
    if (!s || (!out && n > 0)) return REISSNER_EINVAL;
    for (int o = 0; o < s->n_out && n > 0; o++)
        if (!out[o]) return REISSNER_EINVAL;
    return process_chunks(s, in, out, NULL, n);
}

static reissner_status process_block(reissner_synth *s, const double *in, double *const *out,
                                     double *const *out_orders, size_t n);

/* Blocks of at most RS_MAX_BLOCK samples: out receives the sum of the orders (or, with
 * out_orders, order 1, the other orders going to out_orders). */
static reissner_status process_chunks(reissner_synth *s, const double *in, double *const *out,
                                      double *const *out_orders, size_t n)
{
    if (n <= RS_MAX_BLOCK) return process_block(s, in, out, out_orders, n);
    reissner_status st = REISSNER_OK;
    const int N = s->m->scene.order;
    double *op[REISSNER_MAX_OUTPUTS], *oq[REISSNER_MAX_OUTPUTS * 3];
    for (size_t pos = 0; pos < n; pos += RS_MAX_BLOCK) {
        size_t len = n - pos < RS_MAX_BLOCK ? n - pos : RS_MAX_BLOCK;
        for (int o = 0; o < s->n_out; o++) op[o] = out[o] + pos;
        if (out_orders)
            for (int q = 0; q < s->n_out * N; q++) oq[q] = out_orders[q] + pos;
        reissner_status r = process_block(s, in ? in + pos : NULL, op, out_orders ? oq : NULL, len);
        if (r != REISSNER_OK) st = r;
    }
    return st;
}

/* The bank's outputs delayed by the runtime's latency (a ring of dlen samples per channel), so
 * that order 1 lines up with the decimated orders 2..N. */
static void delay_outputs(reissner_synth *s, double *const *out, size_t n)
{
    const int D = s->dlen;
    if (D <= 0) return;
    for (int o = 0; o < s->n_out; o++) {
        double *ring = s->dl + (size_t)o * (size_t)D, *y = out[o];
        int pos = s->dpos;
        for (size_t t = 0; t < n; t++) {
            double d = ring[pos];
            ring[pos] = y[t];
            y[t] = d;
            if (++pos == D) pos = 0;
        }
    }
    s->dpos = (int)((s->dpos + n) % (size_t)D);
}

/* The schedule's Ω² to the runtime of orders ≥ 2 (applied at its next chunk's start). */
static void rn_push(reissner_synth *s)
{
    const double *w2 = rs_renorm_omega2_model(s->rn), *w2f = rs_renorm_omega2_feeding(s->rn);
    const reissner_model *m = s->m;
    const int nm = m->modal.n;
    for (int a = 0; a < m->rn_n; a++)
        s->rn_om2[m->rn_mode[a]] = w2[a], s->rn_om2[nm + m->rn_mode[a]] = w2f[a];
    rs_volterra_set_omega1(s->vol, s->rn_om2, s->rn_om2 + nm);
    s->rn_seen = rs_renorm_updates(s->rn);
}

static reissner_status process_block(reissner_synth *s, const double *in, double *const *out,
                                     double *const *out_orders, size_t n)
{
    const size_t nn = (size_t)(s->nd > 0 ? s->nd : 1);
    const int n_out = s->n_out;
    /* γ1 = 0 for every mode under a zero-order hold: skip those terms */
    const int foh = n > 0 && !(all_zero(s->a1x, s->nd) && all_zero(s->a1v, s->nd));
    /* a copy of the struct (its array pointers) that nothing in the loop can modify, so that they
     * are loaded once per call rather than once per sample */
    const reissner_synth bank = *s;
    double fprev = s->fprev;
    int rn_skip = s->rn_skip;
    unsigned long bad_input = 0;
    reissner_status vst = REISSNER_OK;
    /* With the runtime of orders ≥ 2 on the renormalised series, the block is cut where the
     * schedule rewrites Ω² (MATH §10): the runtime runs up to that sample with the Ω² before it,
     * then takes the new ones (rs_volterra_set_omega1).  Otherwise one segment. */
    const int rn_vol = s->rn && s->vol;
    int ticked = 0; /* the tick of sample t (the segment's first) was done already */
    for (size_t seg = 0, t = 0; seg < n; seg = t) {
        unsigned long bad_seg = 0;
        for (t = seg; t < n; t++) {
            double f = in ? in[t] : 0.0;
            const int bad = !isfinite(f);
            if (bad) { /* synth.h: reset to silence, count (below), report REISSNER_ENUM (the
                          runtime of orders ≥ 2 sees the same sample and resets itself) */
                memset(s->x, 0, (size_t)s->nd * sizeof(double));
                memset(s->v, 0, (size_t)s->nd * sizeof(double));
                fprev = f = 0.0;
            }
            if (s->rn) { /* the gliding coefficients: every sample of input, then at intervals */
                if (ticked) ticked = 0;
                else if (f != 0.0 || fprev != 0.0 || rn_skip <= 0) {
                    rn_skip = rs_renorm_tick(s->rn, fprev, f);
                    if (rn_vol && rs_renorm_updates(s->rn) != s->rn_seen) {
                        if (t > seg) { /* the runtime first runs up to t (t again, next) */
                            ticked = 1;
                            break;
                        }
                        rn_push(s);
                    }
                } else rn_skip--;
            }
            if (bad) s->status.faults++, bad_input++, bad_seg++;
            double y0 = bank_step_any(&bank, fprev, f, foh, n_out > 0);
            fprev = f;
            if (n_out > 0) out[0][t] = y0 + s->dfeed[0] * f;
            for (int o = 1; o < n_out; o++)
                out[o][t] = dot2(s->cx + (size_t)o * nn, s->x, s->cv + (size_t)o * nn, s->v,
                                 s->nd) +
                            s->dfeed[o] * f;
        }
        if (s->vol && t > seg) { /* orders 2..N, added to the delayed order 1 */
            const size_t len = t - seg;
            const int N = s->m->scene.order;
            double *op[REISSNER_MAX_OUTPUTS], *oq[REISSNER_MAX_OUTPUTS * 3];
            for (int o = 0; o < n_out; o++) op[o] = out[o] + seg;
            if (out_orders)
                for (int q = 0; q < n_out * N; q++) oq[q] = out_orders[q] + seg;
            delay_outputs(s, op, len);
            unsigned long vf = 0; /* its faults, less the input samples counted above */
            reissner_status r = rs_volterra_process(s->vol, in ? in + seg : NULL,
                                                    out_orders ? NULL : op,
                                                    out_orders ? oq : NULL, len, &vf);
            if (r != REISSNER_OK) vst = r;
            if (vf > bad_seg) { /* the runtime recovered from a fault: the whole synth does */
                s->status.faults += vf - bad_seg;
                bank_rest(s);
                fprev = 0.0;
                for (int o = 0; o < n_out; o++) memset(op[o], 0, len * sizeof(double));
            }
        }
        if (ticked) rn_push(s); /* the new Ω² from sample t on */
    }
    s->fprev = fprev;
    s->rn_skip = rn_skip;
    s->status.samples += n;
    /* Per block: detect non-finite states (recover to silence) and flush states that decayed
     * far below any audible level, so that they never become denormal. */
    const double sum = rs_flush_tiny(s->x, s->v, NULL, (size_t)s->nd, 1e-200);
    /* Finite states can still give non-finite outputs (a huge input times a large output
     * coefficient, ω² on .acc): nothing non-finite is ever emitted. */
    const int out_ok = rs_all_finite((const double *const *)out, n > 0 ? n_out : 0, n);
    if (!isfinite(sum) || !out_ok) {
        reissner_synth_reset(s);
        for (int o = 0; o < s->n_out; o++) memset(out[o], 0, n * sizeof(double));
        s->status.faults++;
        return REISSNER_ENUM;
    }
    if (n > 0) update_kc(s);
    if (s->rn) {
        s->status.renorm_clamps = rs_renorm_clamps(s->rn);
        s->status.renorm_cents = rs_renorm_cents(s->rn);
        if (s->status.renorm_cents > s->status.renorm_cents_max)
            s->status.renorm_cents_max = s->status.renorm_cents;
        s->status.renorm_rho = rs_renorm_rho(s->rn);
        if (s->status.renorm_rho > s->status.renorm_rho_max)
            s->status.renorm_rho_max = s->status.renorm_rho;
        if (n > 0 && s->status.renorm_rho > REISSNER_RENORM_RHO_LIMIT)
            s->status.renorm_rho_warnings++;
    }
    return bad_input || vst != REISSNER_OK ? REISSNER_ENUM : REISSNER_OK;
}

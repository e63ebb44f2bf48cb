/* libreissner — reissner_model_create (reissner/model.h): the plan of a scene, with the feeding
 * set chosen by measurement (MATH §6) unless synth.feed gives it.  It sits above the synth: it
 * builds the model with every mode feeding (model.c), runs the synth on the design strike to
 * measure candidate feeding sets, then builds the model of the chosen one. */
#include <math.h>
#include <stdlib.h>
#include "internal.h"
#include "model.h"
#include "reissner/synth.h"

/* The error of a feeding set, measured (MATH §6): the model's synth with modes k ≤ kf feeding,
 * against every mode feeding (ref, the outputs' orders ≥ 2 and their totals, n_out × ns each),
 * over the design strike and its first ring-out; max over the outputs of ‖Δ(orders ≥ 2)‖ / ‖output‖.
 * With ref NULL: render the reference into nl, tot instead. */
static reissner_status feeding_trial(reissner_model *m, int kf, const double *in, size_t ns,
                                     double *nl, double *tot, const double *ref_nl,
                                     const double *ref_tot, int *lat, double *errmax, char *err)
{
    const int N = m->scene.order, no = m->n_out;
    m->modal.set.Kfeed = kf;
    reissner_synth *sy;
    reissner_status st = reissner_synth_create(m, &sy, err);
    if (st) return st;
    double *parts = malloc((size_t)no * N * ns * sizeof *parts);
    double *op[REISSNER_MAX_OUTPUTS * 3];
    if (!parts) {
        reissner_synth_free(sy);
        return rs_error(err, REISSNER_ENOMEM, "model: out of memory (feeding set)");
    }
    for (int q = 0; q < no * N; q++) op[q] = parts + (size_t)q * ns;
    reissner_synth_process_orders(sy, in, op, ns);
    /* a run later than the reference (a source interval's chunk, D12) is compared shifted */
    const int L = reissner_synth_latency(sy);
    size_t sh = 0;
    if (ref_nl && L > *lat) sh = (size_t)(L - *lat);
    if (!ref_nl) *lat = L;
    reissner_synth_free(sy);
    double emax = 0;
    for (int o = 0; o < no; o++) {
        double e = 0, a = 0;
        for (size_t i = 0; i + sh < ns; i++) {
            double y = 0, t = parts[(size_t)(o * N) * ns + i + sh];
            for (int k = 2; k <= N; k++) y += parts[(size_t)(o * N + k - 1) * ns + i + sh];
            t += y;
            if (ref_nl) {
                const double d = y - ref_nl[(size_t)o * ns + i];
                e += d * d;
                a += ref_tot[(size_t)o * ns + i] * ref_tot[(size_t)o * ns + i];
            } else {
                nl[(size_t)o * ns + i] = y;
                tot[(size_t)o * ns + i] = t;
            }
        }
        if (ref_nl && a > 0 && sqrt(e / a) > emax) emax = sqrt(e / a);
        if (ref_nl && !(e == e)) emax = INFINITY; /* a non-finite trial never qualifies */
    }
    free(parts);
    *errmax = emax;
    return REISSNER_OK;
}

/* The plan's design window (MATH §6): the scene's strike and the 20 ms after it, ns samples at
 * fs into *in, and *buf for two n_out × ns records (a trial's orders >= 2 and totals); what names
 * the measurement in the out-of-memory message.  Both freed by the caller (free(NULL) too). */
static reissner_status design_window(const reissner_model *m, size_t *ns, double **in, double **buf,
                                     const char *what, char *err)
{
    const reissner_scene *s = &m->scene;
    *ns = (size_t)ceil(s->excite_duration * m->fs) + (size_t)ceil(0.02 * m->fs);
    *in = malloc(*ns * sizeof **in);
    *buf = malloc(2 * (size_t)m->n_out * *ns * sizeof **buf);
    if (!*in || !*buf) return rs_error(err, REISSNER_ENOMEM, "model: out of memory (%s)", what);
    for (size_t i = 0; i < *ns; i++)
        (*in)[i] = reissner_strike_force((double)i / m->fs, s->excite_amplitude, s->excite_duration);
    return REISSNER_OK;
}

/* The feeding set's share of synth.tolerance: half its error power (−3 dB), the rest is the
 * source interval's (rs_interval_budget_db).  Split so, the interval keeps a budget whatever set
 * the bisection lands on: with all of the tolerance to the feeding set, a set just within it
 * (steel-e2 struck at 0.1 of the length, loss.sigma0 = 2: −60.1 dB) left the interval −79 dB,
 * and D = 1 — four times the cost of the D = 4 beside it. */
double rs_feeding_budget_db(double tolerance_db) { return tolerance_db - 3.0; }

/* The renormalised series' share of synth.tolerance for the pairs whose Γ it does not compute
 * (D26): a quarter of its error power (−6 dB).  With the feeding set's measured error f ≤ 1/2
 * (its budget) and the interval's (1 − f)/2 (what the feeding set leaves, less 3 dB), the three
 * add in power to at most f + (1 − f)/2 + 1/4 = 3/4 + f/2 ≤ 1 of the tolerance's. */
double rs_gamma_budget_db(double tolerance_db) { return tolerance_db - 6.0; }

/* Choose the feeding set from synth.tolerance by measurement (MATH §6): the smallest Kfeed whose
 * error on the outputs, against every mode feeding, is within its budget (rs_feeding_budget_db:
 * half of synth.tolerance's error power) over the design
 * strike (the scene's: its amplitude, duration, position) and the 20 ms after it; bisection on
 * Kfeed.  An energy-share rule with a fixed margin was tried first and failed: the margin that
 * held for steel-e2 (22-30 dB at order 2) left -41.5 dB for a -60 dB tolerance on nylon-g3,
 * whose axial modes are resonant in the band.  *kf receives the choice, m->feed_err_db its
 * measured error. */
static reissner_status feeding_measure(reissner_model *m, int *kf, char *err)
{
    const reissner_scene *s = &m->scene;
    const int K = m->modal.set.K, no = m->n_out;
    size_t ns;
    double *in, *buf;
    reissner_status st = design_window(m, &ns, &in, &buf, "feeding set", err);
    if (st) goto done;
    double *rnl = buf, *rtot = buf + (size_t)no * ns, e;
    int lat = 0;
    if ((st = feeding_trial(m, K, in, ns, rnl, rtot, NULL, NULL, &lat, &e, err))) goto done;
    const double tol = pow(10.0, rs_feeding_budget_db(s->tolerance) / 20.0);
    int lo = 1, hi = K;
    double ehi = 0;
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if ((st = feeding_trial(m, mid, in, ns, NULL, NULL, rnl, rtot, &lat, &e, err))) goto done;
        if (e <= tol) hi = mid, ehi = e;
        else lo = mid + 1;
    }
    *kf = hi;
    m->feed_err_db = ehi > 0 ? 20.0 * log10(ehi) : -INFINITY;
done:
    m->modal.set.Kfeed = K;
    free(in);
    free(buf);
    return st;
}

/* The source interval's share of synth.tolerance (D12): what the feeding set's measured error
 * leaves of it, the two errors adding in power (they come from different approximations:
 * uncorrelated), less 3 dB for other strikes and windows than the design's; in dB re the output.
 * -INFINITY when the feeding set used it all.  feed_err_db = -INFINITY (no feeding error: every
 * mode feeds, or synth.feed gave the set, which the interval is then measured against) leaves
 * the interval all of it: tolerance - 3 dB. */
double rs_interval_budget_db(double tolerance_db, double feed_err_db)
{
    const double rest = pow(10.0, tolerance_db / 10.0) -
                        (isfinite(feed_err_db) ? pow(10.0, feed_err_db / 10.0) : 0.0);
    return rest > 0 ? 10.0 * log10(rest) - 3.0 : -INFINITY;
}

/* Choose the source interval D by measurement (D12): with synth.hold = cubic and
 * synth.source_interval = 0 (auto), the largest D of 2, 3, 4, 5, 6, 8, 10, 12, 16 (taken in that
 * order, stopping at the first that fails) whose outputs' orders ≥ 2 stay within the interval's
 * budget (rs_interval_budget_db: the tolerance the feeding set left, less 3 dB) of D = 1's with
 * the same feeding set, over the design strike and the 20 ms after it (the feeding set's window,
 * feeding_measure).  Sets m->D and m->time_err_db. */
static reissner_status interval_measure(reissner_model *m, char *err)
{
    const reissner_scene *s = &m->scene;
    const int no = m->n_out, kf = m->modal.set.Kfeed;
    size_t ns;
    double *in, *buf;
    m->D = 1;
    reissner_status st = design_window(m, &ns, &in, &buf, "source interval", err);
    if (st) goto done;
    double *rnl = buf, *rtot = buf + (size_t)no * ns, e;
    int lat = 0;
    if ((st = feeding_trial(m, kf, in, ns, rnl, rtot, NULL, NULL, &lat, &e, err))) goto done;
    const double tol = pow(10.0, rs_interval_budget_db(s->tolerance, m->feed_err_db) / 20.0);
    static const int cand[] = {2, 3, 4, 5, 6, 8, 10, 12, 16};
    int best = 1;
    double ebest = 0;
    for (size_t c = 0; c < sizeof cand / sizeof cand[0]; c++) {
        m->D = cand[c];
        if ((st = feeding_trial(m, kf, in, ns, NULL, NULL, rnl, rtot, &lat, &e, err))) goto done;
        if (!(e <= tol)) break;
        best = cand[c], ebest = e;
    }
    m->D = best;
    m->time_err_db = ebest > 0 ? 20.0 * log10(ebest) : -INFINITY;
done:
    if (st) m->D = 1;
    free(in);
    free(buf);
    return st;
}

reissner_status reissner_model_create(const reissner_scene *scene, reissner_model **out,
                                      char *err)
{
    if (!scene || !out) return rs_error(err, REISSNER_EINVAL, "model: NULL argument");
    reissner_model *m;
    /* synth.feed > 0 gives the feeding set: built with it, not measured (no feeding error is
     * charged to synth.tolerance, which is the source interval's alone then) */
    const int given = scene->order >= 2 ? scene->feed : 0;
    reissner_status st = rs_model_build(scene, given, 0, &m, err);
    if (st) return st;
    const reissner_scene *s = &m->scene;
    if (s->order < 2 || s->tolerance == 0) {
        *out = m;
        return REISSNER_OK;
    }
    int kf = 0;
    if (!given && (st = feeding_measure(m, &kf, err))) {
        reissner_model_free(m);
        return st;
    }
    const double measured = m->feed_err_db;
    if (!given && kf < m->modal.set.K) {
        /* the chosen set's model, with the first build's Γ (computed once per plan) */
        reissner_model *m2;
        st = rs_model_rebuild(scene, kf, 0, m, &m2, err);
        reissner_model_free(m);
        if (st) return st;
        m = m2;
    }
    m->feed_err_db = measured;
    if (m->scene.synth_hold == REISSNER_HOLD_CUBIC && m->scene.source_interval == 0 &&
        (st = interval_measure(m, err))) {
        reissner_model_free(m);
        return st;
    }
    *out = m;
    return REISSNER_OK;
}

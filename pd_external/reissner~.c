/* reissner~ — the nonlinear Reissner string/beam of libreissner, played live in Pure Data.
 *
 *   [reissner~ [-outs N] [PRESET | SCENE.ini]]
 *
 * Inlet: force in N (or torque in N·m, excite.type), plus messages (README "Pure Data external").
 * Outlets: one signal per listen quantity (N fixed at creation), then a control outlet (status).
 *
 * Real time.  Pd runs message methods on its audio thread, so nothing that plans runs there:
 *
 *   message thread (= audio thread)        worker thread (one per object)
 *   -------------------------------        -------------------------------
 *   parse, apply to the scene, validate    wait for a request (or 20 ms)
 *   request: malloc + atomic exchange      free the retired slots (dead stack)
 *     (a pending one is freed: latest      take the latest request, plan it (model, synth,
 *     wins), sem_post                        mode index) under a global planner lock
 *                                          publish: atomic exchange into `ready` (an unclaimed
 *   perform (block boundary):                older plan is freed: latest wins)
 *     not crossfading? take `ready` with an atomic exchange; carry the order-1 state into it by
 *     projection (reissner_synth_transfer_indexed, no allocation); keep the old synth running
 *     and crossfade 10 ms old -> new; then push the old slot onto the lock-free dead stack,
 *     which only the worker frees.
 *
 * The perform routine never allocates, locks, prints, waits or makes a system call; it reports
 * through a Pd clock (clock_delay), whose callback posts and writes to the control outlet. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <semaphore.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "m_pd.h"
#include "reissner_msg.h"

#define CHUNK 64           /* internal processing chunk (any Pd block size works) */
#define MAXSTRIKES 8       /* overlapping strikes */
#define XFADE_S 0.010      /* crossfade between plans */
#define WORKER_POLL_NS 20000000L
#define RS_PI 3.14159265358979323846

static t_class *reissner_class;
/* Planning one model at a time across every reissner~ object (FFTW-style planners are not
 * reentrant; taken only by workers and at creation, never by perform). */
static pthread_mutex_t plan_lock = PTHREAD_MUTEX_INITIALIZER;

typedef struct rslot {
    struct rslot *next;       /* dead stack link */
    reissner_model *model;
    reissner_synth *synth;
    reissner_mode_index *ix;
    unsigned long gen;        /* request generation */
    double plan_ms;
    int n_out, n_dyn, n_modes, latency;
    int failed;
    char err[REISSNER_ERRLEN];
} rslot;

typedef struct rreq {
    reissner_scene scene;     /* validated, at Pd's rate, outputs fitted to the outlets */
    unsigned long gen;
} rreq;

typedef struct {
    double amp, dur;
    long pos;
    int on;
} rstrike;

typedef struct {
    t_object obj;
    t_float f;
    t_canvas *canvas;
    int nouts;
    t_outlet *ctl;
    t_sample *sig_in, *sig_out[REISSNER_MAX_OUTPUTS];

    reissner_scene scene;     /* the accepted scene (message thread) */
    reissner_scene pscene;    /* the same, prepared (Pd's rate, outputs fitted): what the
                                 running synth is retuned to (light changes, swaps) */
    int pscene_ok;
    double sr;
    unsigned long gen;

    /* audio-thread state (perform, messages and the clock run mutually exclusively) */
    rslot *cur, *old;
    long xf_pos, xf_len;
    rstrike strikes[MAXSTRIKES];
    double fin[CHUNK];
    double obuf[2][REISSNER_MAX_OUTPUTS][CHUNK];
    unsigned long last_faults, faults_total, faults_reported;
    long fault_hold;          /* samples before the next fault report (at most one a second) */
    int kc_over;
    int rn_over;              /* the renormalised series' indicator is above its limit */
    int feed_over;            /* the feeding share is above the plan's budget */

    /* events for the clock callback */
    t_clock *clk;
    int ev_swap, ev_fault, ev_kc, ev_rn, ev_load, ev_feed, load_warned;
    int sync;                 /* -sync: plans on the message thread (submit) */
    double load;              /* perform time / block duration, smoothed over ~1 s */
    double load_last;
    double win_t, win_n, load_win; /* perform time and samples of the current 1 s window; the
                                      last full window's ratio (what the load warning reports) */
    rslot *errslot;
    reissner_transfer_info tinfo;
    int tinfo_valid;
    double ev_kc_ratio;
    double ev_rn_rho;         /* renorm_rho when it crossed above REISSNER_RENORM_RHO_LIMIT */
    double ev_feed_share, ev_feed_budget;

    /* shared with the worker */
    _Atomic(rreq *) req;
    _Atomic(rslot *) ready;
    _Atomic(rslot *) dead;
    atomic_int quit;
    atomic_long live;
    atomic_ulong n_planned, n_coalesced, n_failed;
    sem_t wake;
    pthread_t th;
    int th_ok;
} t_reissner;

/* ------------------------------------------------------------------------------------------ */
/* slots */

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}

static void slot_free(t_reissner *x, rslot *s)
{
    if (!s) return;
    reissner_mode_index_free(s->ix);
    reissner_synth_free(s->synth);
    reissner_model_free(s->model);
    free(s);
    atomic_fetch_sub(&x->live, 1);
}

/* Plan a slot (allocates; never on the perform path).  Returns NULL only when out of memory. */
static rslot *slot_plan(t_reissner *x, const reissner_scene *sc, unsigned long gen)
{
    rslot *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    atomic_fetch_add(&x->live, 1);
    s->gen = gen;
    double t0 = now_ms();
    pthread_mutex_lock(&plan_lock);
    reissner_status st = reissner_model_create(sc, &s->model, s->err);
    if (!st) st = reissner_synth_create(s->model, &s->synth, s->err);
    if (!st) st = reissner_mode_index_create(s->model, &s->ix, s->err);
    pthread_mutex_unlock(&plan_lock);
    s->plan_ms = now_ms() - t0;
    if (st) {
        s->failed = 1;
        reissner_mode_index_free(s->ix);
        reissner_synth_free(s->synth);
        reissner_model_free(s->model);
        s->ix = NULL, s->synth = NULL, s->model = NULL;
        atomic_fetch_add(&x->n_failed, 1);
        return s;
    }
    const reissner_modal *mb = reissner_model_modal(s->model);
    s->n_out = reissner_model_n_outputs(s->model);
    s->n_dyn = mb->n_dynamic;
    s->n_modes = mb->n;
    s->latency = reissner_synth_latency(s->synth);
    atomic_fetch_add(&x->n_planned, 1);
    return s;
}

/* Lock-free push onto the dead stack (perform, clock, messages). */
static void slot_retire(t_reissner *x, rslot *s)
{
    if (!s) return;
    rslot *h = atomic_load(&x->dead);
    do s->next = h;
    while (!atomic_compare_exchange_weak(&x->dead, &h, s));
}

static void free_dead(t_reissner *x)
{
    rslot *d = atomic_exchange(&x->dead, NULL);
    while (d) {
        rslot *n = d->next;
        slot_free(x, d);
        d = n;
    }
}

/* ------------------------------------------------------------------------------------------ */
/* the worker */

static void *worker(void *arg)
{
    t_reissner *x = arg;
    while (!atomic_load(&x->quit)) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += WORKER_POLL_NS;
        if (ts.tv_nsec >= 1000000000L) ts.tv_sec++, ts.tv_nsec -= 1000000000L;
        while (sem_timedwait(&x->wake, &ts) < 0 && errno == EINTR) {}
        free_dead(x);
        if (atomic_load(&x->quit)) break;
        rreq *r = atomic_exchange(&x->req, NULL);
        if (!r) continue;
        rslot *s = slot_plan(x, &r->scene, r->gen);
        free(r);
        if (!s) continue;
        rslot *prev = atomic_exchange(&x->ready, s);
        if (prev) { /* never claimed: the newer plan replaces it */
            slot_free(x, prev);
            atomic_fetch_add(&x->n_coalesced, 1);
        }
    }
    free_dead(x);
    return NULL;
}

/* ------------------------------------------------------------------------------------------ */
/* scenes and requests (message thread) */

/* The scene to plan: validated at Pd's rate with the outputs fitted to the outlets. */
static reissner_status prepare(t_reissner *x, const reissner_scene *in, reissner_scene *out,
                               int *trimmed, char *err)
{
    *out = *in;
    out->sample_rate = x->sr;
    if (trimmed) *trimmed = 0;
    if (reissner_scene_validate(out, err)) return REISSNER_EINVAL;
    double fc = reissner_scene_effective_cutoff(out);
    if (fc >= 0.5 * x->sr) {
        snprintf(err, REISSNER_ERRLEN,
                 "synth.cutoff = %g Hz is at or above the Nyquist frequency %g Hz of Pd's sample "
                 "rate %g Hz (accepted: 0, or 1 Hz to below %g Hz)",
                 fc, 0.5 * x->sr, x->sr, 0.5 * x->sr);
        return REISSNER_EINVAL;
    }
    if (out->n_outputs > x->nouts) {
        if (trimmed) *trimmed = out->n_outputs;
        out->n_outputs = x->nouts;
    }
    return REISSNER_OK;
}

static void warn_trimmed(t_reissner *x, int had)
{
    if (had)
        post("reissner~: warning: [listen] has %d quantities but the object has %d signal "
             "outlets (fixed at creation, -outs N): the first %d are played",
             had, x->nouts, x->nouts);
}

/* Validate a scene for planning; on success *r is a request for it (allocated). */
static reissner_status make_request(t_reissner *x, const reissner_scene *sc, rreq **r, char *err)
{
    int trimmed;
    *r = malloc(sizeof **r);
    if (!*r) {
        snprintf(err, REISSNER_ERRLEN, "out of memory for a plan request");
        return REISSNER_ENOMEM;
    }
    if (prepare(x, sc, &(*r)->scene, &trimmed, err)) {
        free(*r);
        *r = NULL;
        return REISSNER_EINVAL;
    }
    warn_trimmed(x, trimmed);
    return REISSNER_OK;
}

/* Hand a request to the worker (latest wins: a request it has not taken yet is dropped). */
static void submit(t_reissner *x, rreq *r)
{
    r->gen = ++x->gen;
    if (x->sync) {
        /* -sync: plan here, on the message thread, so that the plan is ready at the next block
         * (reproducible renders in pd -batch; in real time the audio waits for the plan) */
        rslot *s = slot_plan(x, &r->scene, r->gen);
        free(r);
        if (!s) return;
        rslot *prev = atomic_exchange(&x->ready, s);
        if (prev) {
            slot_free(x, prev);
            atomic_fetch_add(&x->n_coalesced, 1);
        }
        return;
    }
    rreq *old = atomic_exchange(&x->req, r);
    if (old) {
        free(old);
        atomic_fetch_add(&x->n_coalesced, 1);
    }
    sem_post(&x->wake);
}

/* ------------------------------------------------------------------------------------------ */
/* perform */

static void take_ready(t_reissner *x)
{
    rslot *n = atomic_exchange(&x->ready, NULL);
    if (!n) return;
    if (n->failed) {
        if (x->errslot) slot_retire(x, x->errslot);
        x->errslot = n;
        clock_delay(x->clk, 0);
        return;
    }
    x->tinfo_valid = 0;
    if (x->cur) {
        if (reissner_synth_transfer_indexed(n->synth, n->ix, x->cur->synth, x->cur->ix,
                                            &x->tinfo) == REISSNER_OK)
            x->tinfo_valid = 1;
        x->old = x->cur;
        x->xf_pos = 0;
    }
    x->cur = n;
    /* a plan made from an older scene: bring its light settings (positions, loss) up to date;
     * heavier differences mean a newer request is on its way */
    if (x->pscene_ok) reissner_synth_retune(n->synth, &x->pscene, NULL);
    x->load_warned = 0;
    x->win_t = x->win_n = 0;
    x->last_faults = 0;
    x->kc_over = 0;
    x->rn_over = 0;
    x->ev_swap = 1;
    clock_delay(x->clk, 0);
}

static double strike_sample(t_reissner *x)
{
    double f = 0.0;
    for (int k = 0; k < MAXSTRIKES; k++) {
        rstrike *s = &x->strikes[k];
        if (!s->on) continue;
        double t = (double)s->pos / x->sr; /* as reissner_scene_excitation: t = n/fs */
        f += reissner_strike_force(t, s->amp, s->dur);
        if (t > s->dur) s->on = 0;
        s->pos++;
    }
    return f;
}

static t_int *reissner_perform(t_int *w)
{
    t_reissner *x = (t_reissner *)(w[1]);
    const int n = (int)(w[2]);
    struct timespec t0, t1; /* CLOCK_MONOTONIC is read through the vDSO: no system call */
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (!x->old) take_ready(x);
    rslot *cur = x->cur, *old = x->old;
    double *o0[REISSNER_MAX_OUTPUTS], *o1[REISSNER_MAX_OUTPUTS];
    for (int o = 0; o < REISSNER_MAX_OUTPUTS; o++) o0[o] = x->obuf[0][o], o1[o] = x->obuf[1][o];
    for (int off = 0; off < n; off += CHUNK) {
        const int m = n - off < CHUNK ? n - off : CHUNK;
        for (int i = 0; i < m; i++) x->fin[i] = (double)x->sig_in[off + i] + strike_sample(x);
        int nc = cur ? cur->n_out : 0, no = 0;
        if (cur) reissner_synth_process(cur->synth, x->fin, o0, (size_t)m);
        if (old) {
            no = old->n_out;
            reissner_synth_process(old->synth, x->fin, o1, (size_t)m);
            for (int o = 0; o < x->nouts; o++) {
                for (int i = 0; i < m; i++) {
                    double a = x->xf_pos + i >= x->xf_len
                                   ? 1.0
                                   : 0.5 * (1.0 - cos(RS_PI * (double)(x->xf_pos + i) /
                                                      (double)x->xf_len));
                    double yn = o < nc ? o0[o][i] : 0.0, yo = o < no ? o1[o][i] : 0.0;
                    x->sig_out[o][off + i] = (t_sample)(yo + a * (yn - yo));
                }
            }
            x->xf_pos += m;
            if (x->xf_pos >= x->xf_len) {
                slot_retire(x, old);
                x->old = old = NULL;
            }
        } else {
            for (int o = 0; o < x->nouts; o++) {
                t_sample *y = x->sig_out[o] + off;
                if (o < nc)
                    for (int i = 0; i < m; i++) y[i] = (t_sample)o0[o][i];
                else
                    for (int i = 0; i < m; i++) y[i] = 0;
            }
        }
    }
    if (cur) {
        reissner_synth_status st;
        reissner_synth_get_status(cur->synth, &st);
        if (st.faults != x->last_faults) {
            x->faults_total += st.faults - x->last_faults;
            x->last_faults = st.faults;
        }
        /* the Kirchhoff-Carrier ratio is the truncated series' domain; the renormalised one
         * (synth.series, MATH §10) glides instead */
        int over = st.kc_ratio > 1.0 &&
                   reissner_model_scene(cur->model)->series == REISSNER_SERIES_TRUNCATED;
        if (over && !x->kc_over) {
            x->ev_kc = 1;
            x->ev_kc_ratio = st.kc_ratio;
            clock_delay(x->clk, 0);
        }
        x->kc_over = over;
        /* its own indicator of its remaining error (MATH D25) */
        int rover = st.renorm_rho > REISSNER_RENORM_RHO_LIMIT;
        if (rover && !x->rn_over) {
            x->ev_rn = 1;
            x->ev_rn_rho = st.renorm_rho;
            clock_delay(x->clk, 0);
        }
        x->rn_over = rover;
        int fover = st.feed_share > st.feed_budget;
        if (fover && !x->feed_over) {
            x->ev_feed = 1;
            x->ev_feed_share = st.feed_share;
            x->ev_feed_budget = st.feed_budget;
            clock_delay(x->clk, 0);
        }
        x->feed_over = fover;
    }
    x->fault_hold -= n;
    if (x->faults_total != x->faults_reported && x->fault_hold <= 0) {
        x->faults_reported = x->faults_total;
        x->fault_hold = (long)x->sr;
        x->ev_fault = 1;
        clock_delay(x->clk, 0);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double dt = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    double r = dt * x->sr / n, a = fmin(1.0, (double)n / x->sr); /* ~1 s time constant */
    x->load_last = r;
    x->load += a * (r - x->load);
    /* the warning reports a measured figure: the ratio over a whole second of blocks (the
     * smoothed value only just passes 1 when it crosses it) */
    x->win_t += dt;
    x->win_n += n;
    if (x->win_n >= x->sr) {
        x->load_win = x->win_t * x->sr / x->win_n;
        x->win_t = x->win_n = 0;
        if (x->load_win > 1.0 && !x->load_warned) {
            x->load_warned = 1;
            x->ev_load = 1;
            clock_delay(x->clk, 0);
        }
    }
    return w + 3;
}

static void reissner_dsp(t_reissner *x, t_signal **sp)
{
    double sr = sp[0]->s_sr;
    x->sig_in = sp[0]->s_vec;
    for (int o = 0; o < x->nouts; o++) x->sig_out[o] = sp[1 + o]->s_vec;
    if (sr > 0 && sr != x->sr) {
        x->sr = sr;
        x->scene.sample_rate = sr;
        x->xf_len = (long)(XFADE_S * sr + 0.5);
        char err[REISSNER_ERRLEN];
        rreq *r;
        if (make_request(x, &x->scene, &r, err))
            pd_error(x, "reissner~: at Pd's sample rate %g Hz: %s (the current plan keeps "
                        "running)", sr, err);
        else {
            x->pscene = r->scene;
            x->pscene_ok = 1;
            submit(x, r);
        }
    }
    dsp_add(reissner_perform, 2, x, (t_int)sp[0]->s_n);
}

/* ------------------------------------------------------------------------------------------ */
/* the clock: reports from the audio thread, on the message side */

static void out_status(t_reissner *x, const char *sel, int argc, const double *v)
{
    t_atom a[8];
    for (int i = 0; i < argc && i < 8; i++) SETFLOAT(&a[i], (t_float)v[i]);
    outlet_anything(x->ctl, gensym(sel), argc, a);
}

static void out_modes(t_reissner *x)
{
    if (!x->cur) return;
    double v[3] = {x->cur->n_dyn, x->cur->n_modes, x->cur->latency};
    out_status(x, "modes", 3, v);
}

static void reissner_tick(t_reissner *x)
{
    if (x->errslot) {
        rslot *e = x->errslot;
        x->errslot = NULL;
        int latest = e->gen == x->gen && x->cur;
        if (latest) { /* nothing newer is on its way: back to the scene that is playing */
            x->scene = *reissner_synth_scene(x->cur->synth); /* with its light settings */
            x->scene.sample_rate = x->sr;
            x->pscene = x->scene;
            x->pscene_ok = 1;
        }
        pd_error(x, "reissner~: plan failed: %s (the current plan keeps running%s)", e->err,
                 latest ? "; the scene is back to the one playing" : "");
        t_atom a;
        SETSYMBOL(&a, gensym(e->err));
        outlet_anything(x->ctl, gensym("error"), 1, &a);
        slot_retire(x, e);
    }
    if (x->ev_swap) {
        x->ev_swap = 0;
        out_modes(x);
        double v[4] = {x->cur ? x->cur->plan_ms : 0, x->tinfo_valid ? x->tinfo.carried : 0,
                       x->tinfo_valid ? x->tinfo.dropped : 0,
                       x->tinfo_valid && x->tinfo.e_src > 0 ? x->tinfo.e_dropped / x->tinfo.e_src
                                                             : 0};
        out_status(x, "plan", 4, v);
    }
    if (x->ev_fault) {
        x->ev_fault = 0;
        pd_error(x, "reissner~: a non-finite input or state was met: reset to silence (%lu "
                    "recovered faults so far; reported at most once a second)",
                 x->faults_reported);
        double v[1] = {(double)x->faults_reported};
        out_status(x, "fault", 1, v);
    }
    if (x->ev_load) {
        x->ev_load = 0;
        post("reissner~: warning: the synth needs %.0f%% of real time (measured over the last "
             "second; order %d, %d modes): Pd's audio will drop out (lower the order, "
             "synth.modes or cutoff, or raise synth.tolerance)",
             100 * x->load_win, x->cur ? reissner_model_scene(x->cur->model)->order : 0,
             x->cur ? x->cur->n_dyn : 0);
        double v[1] = {x->load_win};
        out_status(x, "load", 1, v);
    }
    if (x->ev_feed) {
        x->ev_feed = 0;
        post("reissner~: warning: the input put %.1f dB of the order-1 slope energy outside the "
             "modes that feed orders >= 2 (the plan allows %.1f dB): the products miss more than "
             "synth.tolerance; set a lower synth.tolerance (0: every mode feeds) or the strike "
             "you play",
             10 * log10(x->ev_feed_share), 10 * log10(x->ev_feed_budget));
        reissner_synth_status st;
        reissner_synth_get_status(x->cur->synth, &st);
        double v[2] = {10 * log10(x->ev_feed_share), (double)st.feed_warnings};
        out_status(x, "feeding", 2, v);
    }
    if (x->ev_kc) {
        x->ev_kc = 0;
        post("reissner~: warning: convergence: Kirchhoff-Carrier pitch-glide ratio %g > 1: the "
             "Volterra series is outside its domain (set synth.series renormalised at order "
             "1 or 2, strike softer, or raise the loss)",
             x->ev_kc_ratio);
        reissner_synth_status st;
        reissner_synth_get_status(x->cur->synth, &st);
        double v[2] = {x->ev_kc_ratio, (double)st.kc_warnings};
        out_status(x, "convergence", 2, v);
    }
    if (x->ev_rn) {
        x->ev_rn = 0;
        post("reissner~: warning: renormalised series: its remaining-error indicator rho_rn %g "
             "> %g, " REISSNER_RENORM_RHO_MEANING "; strike softer (rho_rn grows as the force "
             "squared: amplitude x %.2g brings it to the limit), or render synth.engine "
             "reference for the exact sound",
             x->ev_rn_rho, REISSNER_RENORM_RHO_LIMIT, sqrt(REISSNER_RENORM_RHO_LIMIT / x->ev_rn_rho));
        reissner_synth_status st;
        reissner_synth_get_status(x->cur->synth, &st);
        double v[2] = {x->ev_rn_rho, (double)st.renorm_rho_warnings};
        out_status(x, "renormalised", 2, v);
    }
}

/* ------------------------------------------------------------------------------------------ */
/* messages */

static void print_info(t_reissner *x)
{
    if (!x->cur) {
        post("reissner~: no plan");
        return;
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (f) {
        reissner_model_print_summary(x->cur->model, f);
        fclose(f);
        for (char *line = buf, *nl; line && *line; line = nl ? nl + 1 : NULL) {
            nl = strchr(line, '\n');
            if (nl) *nl = 0;
            post("reissner~: %s", line);
        }
        free(buf);
    }
    reissner_synth_status st;
    reissner_synth_get_status(x->cur->synth, &st);
    post("reissner~: outlets %d, latency %d samples, plan %.3f ms; faults %lu; convergence: "
         "Kirchhoff-Carrier ratio %g (max %g, %lu blocks above 1), rho31 %g",
         x->nouts, x->cur->latency, x->cur->plan_ms, x->faults_total, st.kc_ratio,
         st.kc_ratio_max, st.kc_warnings, st.rho31);
    if (reissner_model_scene(x->cur->model)->series == REISSNER_SERIES_RENORMALISED)
        post("reissner~: renormalised series: largest frequency shift %g cents (max %g), %lu "
             "clamps; remaining-error indicator rho_rn %g (max %g, %lu blocks above %g, "
             REISSNER_RENORM_RHO_MEANING "); the Kirchhoff-Carrier ratio is the truncated "
             "series' domain, not this one's",
             st.renorm_cents, st.renorm_cents_max, st.renorm_clamps, st.renorm_rho,
             st.renorm_rho_max, st.renorm_rho_warnings, REISSNER_RENORM_RHO_LIMIT);
    if (reissner_model_scene(x->cur->model)->order > 1)
        post("reissner~: feeding: %.1f dB of the order-1 slope energy outside the feeding modes "
             "(max %.1f, budget %.1f dB, %lu blocks above)",
             10 * log10(st.feed_share + 1e-300), 10 * log10(st.feed_share_max + 1e-300),
             10 * log10(st.feed_budget), st.feed_warnings);
    post("reissner~: cost: %.2f%% of real time (smoothed over about 1 s; last block %.2f%%)",
         100 * x->load, 100 * x->load_last);
    post("reissner~: plans: %lu made, %lu coalesced (superseded), %lu failed; %ld alive; "
         "request pending: %s, crossfading: %s",
         (unsigned long)atomic_load(&x->n_planned), (unsigned long)atomic_load(&x->n_coalesced),
         (unsigned long)atomic_load(&x->n_failed), (long)atomic_load(&x->live),
         atomic_load(&x->req) || atomic_load(&x->ready) ? "yes" : "no", x->old ? "yes" : "no");
    out_modes(x);
    double v[3] = {st.kc_ratio, (double)st.kc_warnings, (double)x->faults_total};
    out_status(x, "convergence", 2, v);
    if (reissner_model_scene(x->cur->model)->series == REISSNER_SERIES_RENORMALISED) {
        double r[2] = {st.renorm_rho, (double)st.renorm_rho_warnings};
        out_status(x, "renormalised", 2, r);
    }
    out_status(x, "fault", 1, v + 2);
    double p[3] = {(double)atomic_load(&x->n_planned), (double)atomic_load(&x->n_coalesced),
                   (double)atomic_load(&x->live)};
    out_status(x, "plans", 3, p);
}

static void do_strike(t_reissner *x, double amp, double dur)
{
    int k, best = 0;
    for (k = 0; k < MAXSTRIKES; k++)
        if (!x->strikes[k].on) break;
    if (k == MAXSTRIKES) { /* all busy: replace the oldest */
        for (int j = 1; j < MAXSTRIKES; j++)
            if (x->strikes[j].pos > x->strikes[best].pos) best = j;
        k = best;
    }
    x->strikes[k].amp = amp;
    x->strikes[k].dur = dur;
    x->strikes[k].pos = 0; /* the next perform starts it at its first sample: a block boundary */
    x->strikes[k].on = 1;
}

static void reissner_message(t_reissner *x, t_symbol *s, int argc, t_atom *argv)
{
    char err[REISSNER_ERRLEN];
    rmsg_atom at[RMSG_MAXATOMS];
    if (argc > RMSG_MAXATOMS) {
        pd_error(x, "reissner~: %s: %d atoms (accepted: at most %d)", s->s_name, argc,
                 RMSG_MAXATOMS);
        return;
    }
    for (int i = 0; i < argc; i++) {
        at[i].is_float = argv[i].a_type == A_FLOAT;
        at[i].f = at[i].is_float ? argv[i].a_w.w_float : 0.0;
        at[i].s = argv[i].a_type == A_SYMBOL ? argv[i].a_w.w_symbol->s_name
                                              : at[i].is_float ? NULL : "(pointer)";
    }
    rmsg_action a;
    if (rmsg_parse(s->s_name, argc, at, &a, err)) {
        pd_error(x, "reissner~: %s", err);
        return;
    }
    switch (a.kind) {
    case RMSG_STRIKE:
        do_strike(x, a.has_amp ? a.amp : x->scene.excite_amplitude,
                  a.has_dur ? a.dur : x->scene.excite_duration);
        return;
    case RMSG_RESET:
        for (int k = 0; k < MAXSTRIKES; k++) x->strikes[k].on = 0;
        if (x->old) {
            slot_retire(x, x->old);
            x->old = NULL;
        }
        if (x->cur) reissner_synth_reset(x->cur->synth);
        return;
    case RMSG_INFO:
        print_info(x);
        return;
    case RMSG_SET:
    case RMSG_PRESET: {
        reissner_scene sc = x->scene;
        int replan = 0;
        if (rmsg_apply(&a, &sc, &replan, err)) {
            pd_error(x, "reissner~: %s", err);
            return;
        }
        sc.sample_rate = x->sr;
        rreq *r = NULL;
        if (replan) {
            /* light changes (a point load's position, listening positions, loss) retune the
             * running synth in place, from the next block, with no plan (real-time safe) */
            reissner_scene ps;
            int trimmed;
            if (x->cur && prepare(x, &sc, &ps, &trimmed, err) == REISSNER_OK &&
                reissner_synth_retune(x->cur->synth, &ps, NULL) == REISSNER_OK) {
                x->scene = sc;
                x->pscene = ps;
                x->pscene_ok = 1;
                return;
            }
            if (make_request(x, &sc, &r, err)) {
                /* refused as a whole: the scene and the plan stay as they were */
                pd_error(x, "reissner~: %s (refused; the current plan keeps running)", err);
                return;
            }
            x->pscene = r->scene;
            x->pscene_ok = 1;
        }
        x->scene = sc;
        if (r) submit(x, r);
        return;
    }
    }
}

static void reissner_bang(t_reissner *x)
{
    do_strike(x, x->scene.excite_amplitude, x->scene.excite_duration);
}

/* ------------------------------------------------------------------------------------------ */
/* creation */

static int is_preset(const char *name)
{
    for (const char *const *p = reissner_preset_names(); *p; p++)
        if (!strcmp(*p, name)) return 1;
    return 0;
}

static void *reissner_new(t_symbol *sel, int argc, t_atom *argv)
{
    (void)sel;
    char err[REISSNER_ERRLEN];
    int nouts = 0, sync = 0;
    const char *name = NULL;
    for (int i = 0; i < argc; i++) {
        if (argv[i].a_type == A_SYMBOL && !strcmp(argv[i].a_w.w_symbol->s_name, "-outs")) {
            if (i + 1 >= argc || argv[i + 1].a_type != A_FLOAT ||
                argv[i + 1].a_w.w_float != (int)argv[i + 1].a_w.w_float ||
                argv[i + 1].a_w.w_float < 1 || argv[i + 1].a_w.w_float > REISSNER_MAX_OUTPUTS) {
                pd_error(NULL, "reissner~: -outs needs an integer 1 to %d (the number of signal "
                               "outlets)", REISSNER_MAX_OUTPUTS);
                return NULL;
            }
            nouts = (int)argv[++i].a_w.w_float;
        } else if (argv[i].a_type == A_SYMBOL && !strcmp(argv[i].a_w.w_symbol->s_name, "-sync")) {
            sync = 1;
        } else if (argv[i].a_type == A_SYMBOL && !name) {
            name = argv[i].a_w.w_symbol->s_name;
        } else {
            char t[64];
            atom_string(&argv[i], t, sizeof t);
            pd_error(NULL, "reissner~: creation argument '%s' not understood (accepted: "
                           "[-outs N] [-sync] [PRESET | SCENE.ini])", t);
            return NULL;
        }
    }
    t_canvas *canvas = canvas_getcurrent();
    reissner_scene scene;
    reissner_scene_default(&scene);
    if (name && is_preset(name)) {
        if (reissner_scene_preset(&scene, name, err)) {
            pd_error(NULL, "reissner~: %s", err);
            return NULL;
        }
    } else if (name) {
        char dir[MAXPDSTRING], path[2 * MAXPDSTRING + 2], *base;
        int fd = canvas_open(canvas, name, "", dir, &base, MAXPDSTRING, 1);
        if (fd < 0) {
            pd_error(NULL, "reissner~: '%s' is neither a preset (%s) nor a scene file found "
                           "from the patch's directory or Pd's search path",
                     name, "steel-e2 steel-e4 piano-c4 nylon-g3 steel-bar rubber-bar");
            return NULL;
        }
        sys_close(fd);
        snprintf(path, sizeof path, "%s/%s", dir, base);
        if (reissner_scene_load_file(&scene, path, err)) {
            pd_error(NULL, "reissner~: %s", err);
            return NULL;
        }
    }
    double sr = sys_getsr();
    if (!(sr > 0)) sr = 44100;

    t_reissner *x = (t_reissner *)pd_new(reissner_class);
    x->canvas = canvas;
    x->sr = sr;
    x->xf_len = (long)(XFADE_S * sr + 0.5);
    scene.sample_rate = sr;
    x->scene = scene;
    x->sync = sync;
    x->nouts = nouts ? nouts : (scene.n_outputs >= 1 ? scene.n_outputs : 1);
    if (x->nouts > REISSNER_MAX_OUTPUTS) x->nouts = REISSNER_MAX_OUTPUTS;
    atomic_init(&x->req, NULL);
    atomic_init(&x->ready, NULL);
    atomic_init(&x->dead, NULL);
    atomic_init(&x->quit, 0);
    atomic_init(&x->live, 0);
    atomic_init(&x->n_planned, 0);
    atomic_init(&x->n_coalesced, 0);
    atomic_init(&x->n_failed, 0);

    /* the first plan, synchronously (creation is on the message side, and the object must exist
     * with a model or not at all) */
    reissner_scene ps;
    int trimmed;
    if (prepare(x, &x->scene, &ps, &trimmed, err)) {
        pd_error(NULL, "reissner~: %s", err);
        pd_free((t_pd *)x); /* reissner_free copes with a half-made object */
        return NULL;
    }
    warn_trimmed(x, trimmed);
    rslot *s = slot_plan(x, &ps, 0);
    if (!s || s->failed) {
        pd_error(NULL, "reissner~: %s", s ? s->err : "out of memory");
        slot_free(x, s);
        pd_free((t_pd *)x);
        return NULL;
    }
    x->cur = s;
    for (int o = 0; o < x->nouts; o++) outlet_new(&x->obj, &s_signal);
    x->ctl = outlet_new(&x->obj, 0);
    x->clk = clock_new(x, (t_method)reissner_tick);
    if (sem_init(&x->wake, 0, 0) == 0 && pthread_create(&x->th, NULL, worker, x) == 0)
        x->th_ok = 1;
    else
        pd_error(x, "reissner~: could not start the planning thread: changes will not be "
                    "planned");
    x->ev_swap = 1;
    clock_delay(x->clk, 0);
    return x;
}

static void reissner_free(t_reissner *x)
{
    if (x->th_ok) {
        atomic_store(&x->quit, 1);
        sem_post(&x->wake);
        pthread_join(x->th, NULL);
        sem_destroy(&x->wake);
    }
    free(atomic_exchange(&x->req, NULL));
    slot_free(x, atomic_exchange(&x->ready, NULL));
    free_dead(x);
    slot_free(x, x->cur);
    slot_free(x, x->old);
    slot_free(x, x->errslot);
    if (x->clk) clock_free(x->clk);
}

#if defined(__GNUC__)
__attribute__((visibility("default")))
#endif
void reissner_tilde_setup(void)
{
    reissner_class = class_new(gensym("reissner~"), (t_newmethod)reissner_new,
                               (t_method)reissner_free, sizeof(t_reissner), CLASS_DEFAULT,
                               A_GIMME, 0);
    CLASS_MAINSIGNALIN(reissner_class, t_reissner, f);
    class_addmethod(reissner_class, (t_method)reissner_dsp, gensym("dsp"), A_CANT, 0);
    class_addbang(reissner_class, reissner_bang);
    static const char *const sels[] = {"strike", "set",    "preset", "order", "cutoff",
                                       "excite", "listen", "reset",  "info",  NULL};
    for (int i = 0; sels[i]; i++)
        class_addmethod(reissner_class, (t_method)reissner_message, gensym(sels[i]), A_GIMME,
                        0);
    class_addanything(reissner_class, reissner_message);
    post("reissner~ %s: nonlinear Reissner string/beam (libreissner)", reissner_version());
}

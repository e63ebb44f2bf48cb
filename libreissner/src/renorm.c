/* libreissner — the renormalised series (MATH §10): the resonant part of the cubic coupling,
 * Γ_kj (D20), by harmonic balance of the model's own sources. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "model.h"
#include "renorm.h"
#include "volterra.h"

#define NT 5 /* torus points per phase: exact for the harmonics |n| ≤ 2 of g2 and for the
                projection of the degree-3 g3 on harmonic 1 (no alias reaches it, D20) */

typedef struct {
    rs_volterra *v;
    const reissner_modal *mb; /* the order-3 plan's basis */
    int nf;
    double *x, *xd, *xa;      /* 3 × nf states (orders 1, 2) */
    double *g2;               /* NT² × nf: order-2 source on the torus */
    double complex *e2;       /* NT² × nf: harmonics of η2 */
    double *g;                /* nf */
    int noqs;                 /* synth.quasistatic = off: quasi-static modes dropped */
    int *act;                 /* nf: the modes the order-2 source reaches (work) */
    double g3a[NT * NT], g3b[NT * NT]; /* per torus point: g3 of mode a, b (D20's parity) */
    int parity;
    double *g3;               /* NT² × nf: order-3 source on the torus (NULL: not kept, D25) */
    double complex *cb;       /* 6 × nf: its harmonics (work, D25) */
    double complex tab[NT];   /* e^{2πi k/NT} */
} hb_work;

/* D20's parity: the model's sources are even in the velocities (time reversal of a conservative
 * beam), so the torus point −θ (index (NT − p) mod NT, (P − q) mod P) has the sources of θ: the
 * point of the smaller index is evaluated, the other copies it (3 of 5 points, 13 of 25).
 * Returns the mirror's index when it was evaluated before r, else -1. */
static int hb_mirror(const hb_work *w, int p, int q, int P)
{
    const int r = p * P + q, m = ((NT - p) % NT) * P + (P - q) % P;
    return w->parity && m < r ? m : -1;
}

/* The order-2 modal response per harmonic (D20): η̂ = ĝ/(ω² − Ω²) for a resonator, ĝ/ω² for a
 * quasi-static mode (as the runtime holds it), 0 for a dropped mode or ω = 0. */
static double complex hb_response(const hb_work *w, int m, double complex gh, double Om)
{
    const reissner_mode *md = &w->mb->modes[m];
    const double w2 = md->omega * md->omega;
    if (!(md->omega > 0)) return 0;
    if (!md->dynamic) return w->noqs ? 0 : gh / w2;
    double D = w2 - Om * Om;
    const double lim = 1e-6 * w2; /* an exact 1:2 internal resonance: held at 1e-6 */
    if (fabs(D) < lim) D = D < 0 ? -lim : lim;
    return gh / D;
}

/* Harmonic balance on the torus of the modes ia (and ib ≥ 0), unit amplitudes, phases θ_a, θ_b:
 * returns the cos θ_a (ca) and cos θ_b (cb) coefficients of the order-3 source of those modes. */
static void hb_torus(hb_work *w, int ia, double wa, int ib, double wb, double *ca, double *cb)
{
    const int nf = w->nf, P = ib >= 0 ? NT : 1, np = NT * P;
    const double dth = 2.0 * RS_PI / NT;
    /* order 1 on the grid and the order-2 source */
    for (int p = 0; p < NT; p++)
        for (int q = 0; q < P; q++) {
            const int rm = hb_mirror(w, p, q, P);
            if (rm >= 0) {
                memcpy(w->g2 + (size_t)(p * P + q) * nf, w->g2 + (size_t)rm * nf,
                       (size_t)nf * sizeof(double));
                continue;
            }
            memset(w->x, 0, 3 * (size_t)nf * sizeof(double));
            memset(w->xd, 0, 3 * (size_t)nf * sizeof(double));
            memset(w->xa, 0, 3 * (size_t)nf * sizeof(double));
            const double ta = p * dth, tb = q * dth;
            w->x[ia] = cos(ta), w->xd[ia] = -wa * sin(ta), w->xa[ia] = -wa * wa * cos(ta);
            if (ib >= 0)
                w->x[ib] = cos(tb), w->xd[ib] = -wb * sin(tb), w->xa[ib] = -wb * wb * cos(tb);
            rs_volterra_source_at(w->v, 2, w->x, w->xd, w->xa, 0.0, w->g2 + (size_t)(p * P + q) * nf);
        }
    /* the modes the order-2 source reaches (parity leaves the rest exactly zero) */
    int na_act = 0;
    for (int m = 0; m < nf; m++) {
        int nz = 0;
        for (int p = 0; p < np && !nz; p++) nz = w->g2[(size_t)p * nf + m] != 0.0;
        if (nz) w->act[na_act++] = m;
    }
    /* e^{2πi k/NT}, k = 0..NT−1 */
    double complex tab[NT];
    for (int k = 0; k < NT; k++) tab[k] = cexp(I * dth * k);
    /* harmonics n = (na, nb), na, nb ∈ −2..2 (a full DFT of the NT × P grid), the order-2
     * response per harmonic */
    const int Hb = ib >= 0 ? NT : 1;
    for (int h = 0; h < NT * Hb; h++) {
        const int na = h / Hb - 2, nb = ib >= 0 ? h % Hb - 2 : 0;
        const double Om = na * wa + nb * wb;
        double complex *eh = w->e2 + (size_t)h * nf;
        for (int q = 0; q < na_act; q++) eh[w->act[q]] = 0;
        for (int p = 0; p < NT; p++)
            for (int q = 0; q < P; q++) {
                const int k = ((-(na * p + nb * q)) % NT + NT) % NT;
                const double complex ph = tab[k] / np;
                const double *gp = w->g2 + (size_t)(p * P + q) * nf;
                for (int t = 0; t < na_act; t++) eh[w->act[t]] += gp[w->act[t]] * ph;
            }
        for (int t = 0; t < na_act; t++) {
            const int m = w->act[t];
            eh[m] = hb_response(w, m, eh[m], Om);
        }
    }
    /* order 3 on the grid, with order 2 rebuilt from its harmonics; project on cos θ */
    double sa = 0, sb = 0;
    for (int p = 0; p < NT; p++)
        for (int q = 0; q < P; q++) {
            const int rm = hb_mirror(w, p, q, P);
            if (rm >= 0) {
                sa += w->g3a[rm] * cos(p * dth);
                if (ib >= 0) sb += w->g3b[rm] * cos(q * dth);
                w->g3a[p * P + q] = w->g3a[rm];
                if (ib >= 0) w->g3b[p * P + q] = w->g3b[rm];
                /* g3 is even in the velocities too: the mirror's every mode (D25) */
                if (w->g3)
                    memcpy(w->g3 + (size_t)(p * P + q) * nf, w->g3 + (size_t)rm * nf,
                           (size_t)nf * sizeof(double));
                continue;
            }
            memset(w->x + nf, 0, (size_t)nf * sizeof(double));
            memset(w->xd + nf, 0, (size_t)nf * sizeof(double));
            memset(w->xa + nf, 0, (size_t)nf * sizeof(double));
            memset(w->x, 0, (size_t)nf * sizeof(double));
            memset(w->xd, 0, (size_t)nf * sizeof(double));
            memset(w->xa, 0, (size_t)nf * sizeof(double));
            const double ta = p * dth, tb = q * dth;
            w->x[ia] = cos(ta), w->xd[ia] = -wa * sin(ta), w->xa[ia] = -wa * wa * cos(ta);
            if (ib >= 0)
                w->x[ib] = cos(tb), w->xd[ib] = -wb * sin(tb), w->xa[ib] = -wb * wb * cos(tb);
            for (int h = 0; h < NT * Hb; h++) {
                const int na = h / Hb - 2, nb = ib >= 0 ? h % Hb - 2 : 0;
                const double Om = na * wa + nb * wb;
                const double complex ph = tab[((na * p + nb * q) % NT + NT) % NT];
                const double complex *eh = w->e2 + (size_t)h * nf;
                for (int t = 0; t < na_act; t++) {
                    const int m = w->act[t];
                    const double complex e = eh[m] * ph;
                    w->x[nf + m] += creal(e);
                    w->xd[nf + m] += creal(I * Om * e);
                    w->xa[nf + m] += -Om * Om * creal(e);
                }
            }
            rs_volterra_source_at(w->v, 3, w->x, w->xd, w->xa, 0.0, w->g);
            w->g3a[p * P + q] = w->g[ia];
            if (ib >= 0) w->g3b[p * P + q] = w->g[ib];
            if (w->g3) memcpy(w->g3 + (size_t)(p * P + q) * nf, w->g, (size_t)nf * sizeof(double));
            sa += w->g[ia] * cos(ta);
            if (ib >= 0) sb += w->g[ib] * cos(tb);
        }
    *ca = 2.0 * sa / np;
    if (cb) *cb = ib >= 0 ? 2.0 * sb / np : 0.0;
}

/* D25: the harmonics n_i = (na[i], nb[i]), i < nb_, of every mode's order-3 source kept by the
 * last hb_torus (w->g3, on its NT × P grid): out[i · nf + m] = ĝ3_m(n_i) = (1/np) Σ g3_m
 * e^{−i(na θ_p + nb θ_q)}.  g3 is of degree 3, so its harmonics are (±1, 0), (0, ±1), (±3, 0),
 * (0, ±3), (±2, ±1), (±1, ±2): (3, 0) and (0, 3) alias onto (−2, 0) and (0, −2), which g3 does not
 * have, so every bin is exact.  Modes whose source is zero on the whole grid are skipped (w->act
 * lists the others, na_act of them). */
static void hb_g3_bins(hb_work *w, int P, int nbin, const int *na, const int *nb,
                       double complex *out)
{
    const int nf = w->nf, np = NT * P;
    int n_act = 0;
    for (int m = 0; m < nf; m++) {
        int nz = 0;
        for (int p = 0; p < np && !nz; p++) nz = w->g3[(size_t)p * nf + m] != 0.0;
        if (nz) w->act[n_act++] = m;
    }
    memset(out, 0, (size_t)nbin * (size_t)nf * sizeof *out);
    for (int p = 0; p < NT; p++)
        for (int q = 0; q < P; q++) {
            const double *g = w->g3 + (size_t)(p * P + q) * nf;
            for (int i = 0; i < nbin; i++) {
                const double complex ph = w->tab[((-(na[i] * p + nb[i] * q)) % NT + NT) % NT] / np;
                double complex *o = out + (size_t)i * nf;
                for (int t = 0; t < n_act; t++) o[w->act[t]] += g[w->act[t]] * ph;
            }
        }
}

/* D25: the time-mean energy norm, 2(ω_m² + Ω²)|η̂|², of the pair of harmonics ±n of mode m's
 * steady non-resonant response η̂ = ĝ/(ω_m² − Ω²) (hb_response: quasi-static ĝ/ω_m²). */
static double hb_energy(const hb_work *w, int m, double complex gh, double Om)
{
    const double wm = w->mb->modes[m].omega;
    const double complex e = hb_response(w, m, gh, Om);
    return 2.0 * (wm * wm + Om * Om) * creal(e * conj(e));
}

/* D25, the torus of mode a alone (after hb_torus(w, ia, ..., -1, ...)): the coefficient of A_a⁶
 * in the energy norm of the non-resonant order-3 response, e_aa = Σ_m E_m(3 θ_a) +
 * Σ_{m ≠ a} E_m(θ_a); c1[m] receives ĝ3_m(1), mode m's harmonic θ_a (the pairs' cross terms). */
static double hb_e3_self(hb_work *w, int ia, double wa, double complex *c1)
{
    static const int na[2] = {3, 1}, nb[2] = {0, 0};
    const int nf = w->nf;
    hb_g3_bins(w, 1, 2, na, nb, w->cb);
    double e = 0;
    for (int m = 0; m < nf; m++) {
        e += hb_energy(w, m, w->cb[m], 3.0 * wa);
        c1[m] = w->cb[nf + m];
        if (m != ia) e += hb_energy(w, m, c1[m], wa);
    }
    return e;
}

/* D25, the torus of the pair a, b (after hb_torus(w, ia, .., ib, ..)): the coefficients e_ab of
 * A_a⁴A_b² and e_ba of A_a²A_b⁴ in the energy norm of the non-resonant order-3 response: the
 * mixed harmonics (2, ±1) and (1, ±2) of every mode, and the pair's part of the harmonics θ_a of
 * the modes m ≠ a (ĝ = ĝ_aa A_a³ + ĝ_ab A_a A_b², ĝ_aa = c1a[m] from a's own torus; |η̂|²
 * gives 2 Re(η̂_aa η̂_ab*) to e_ab and |η̂_ab|² to e_ba), likewise θ_b for m ≠ b. */
static void hb_e3_pair(hb_work *w, int ia, double wa, int ib, double wb,
                       const double complex *c1a, const double complex *c1b, double *eab,
                       double *eba)
{
    static const int na[6] = {2, 2, 1, -1, 1, 0}, nb[6] = {1, -1, 2, 2, 0, 1};
    const int nf = w->nf;
    hb_g3_bins(w, NT, 6, na, nb, w->cb);
    double ea = 0, eb = 0;
    for (int m = 0; m < nf; m++) {
        const double complex *c = w->cb + m;
        ea += hb_energy(w, m, c[0], 2.0 * wa + wb) + hb_energy(w, m, c[(size_t)nf], 2.0 * wa - wb);
        eb += hb_energy(w, m, c[2 * (size_t)nf], wa + 2.0 * wb) +
              hb_energy(w, m, c[3 * (size_t)nf], 2.0 * wb - wa);
        const double wm2 = w->mb->modes[m].omega * w->mb->modes[m].omega;
        if (m != ia) {
            const double complex ra = hb_response(w, m, c1a[m], wa),
                                 rx = hb_response(w, m, c[4 * (size_t)nf] - c1a[m], wa);
            const double W = 2.0 * (wm2 + wa * wa);
            ea += W * 2.0 * creal(ra * conj(rx));
            eb += W * creal(rx * conj(rx));
        }
        if (m != ib) {
            const double complex rb = hb_response(w, m, c1b[m], wb),
                                 rx = hb_response(w, m, c[5 * (size_t)nf] - c1b[m], wb);
            const double W = 2.0 * (wm2 + wb * wb);
            eb += W * 2.0 * creal(rb * conj(rx));
            ea += W * creal(rx * conj(rx));
        }
    }
    *eab = ea, *eba = eb;
}

/* The index in mb of the mode of (family, branch, k), -1 if absent. */
static int find_mode(const reissner_modal *mb, const reissner_mode *md)
{
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].family == md->family && mb->modes[j].branch == md->branch &&
            mb->modes[j].k == md->k)
            return j;
    return -1;
}

/* D26: a pair (a, b) of the cost order (qsort), its estimated |Γ| (ge) */
typedef struct {
    double c, ge;
    int a, b;
} rn_pair;

static int pair_cmp(const void *x, const void *y)
{
    const rn_pair *p = x, *q = y;
    if (p->c != q->c) return p->c < q->c ? -1 : 1;
    return p->a != q->a ? p->a - q->a : p->b - q->b; /* a total order: the same set everywhere */
}

/* D26: the resonance factor of the order-2 response at Ω, max(1, max_m ω_m²/|ω_m² − Ω²|) over the
 * resonators m of the families first reached at orders ≥ 2 in the order-3 plan w->mb (held at
 * 1e6, as hb_response holds an exact resonance; quasi-static modes respond as ĝ/ω_m²: 1). */
static double hb_resonance(const hb_work *w, double Om)
{
    const reissner_modal *mb = w->mb;
    double r = 1.0;
    for (int m = 0; m < mb->n; m++) {
        const reissner_mode *md = &mb->modes[m];
        if (mb->set.first_order[md->family] < 2 || !md->dynamic || !(md->omega > 0)) continue;
        const double w2 = md->omega * md->omega;
        const double d = fmax(fabs(w2 - Om * Om), 1e-6 * w2);
        r = fmax(r, w2 / d);
    }
    return r;
}

/* D26: φ_ab, the relative error of mode a's signal for Γ_ab (estimated ge) left out */
static double pair_phase(const rs_renorm_select *sel, double ge, double wa, int a, int b)
{
    return fmin(2.0, ge * sel->a2[b] * sel->tau[a] / (2.0 * wa));
}

/* D26: mark in skip[a·n + b] (a < b) the pairs whose Γ need not be computed.  Leaving out Γ_ab
 * shifts mode a's Ω by δω_a = Γ_ab A_b²/(2ω_a), so its phase by δω_a t: the error of mode a's
 * signal, relative to it, is φ_ab = min(2, |Γ̂_ab| A_b² τ_a/(2ω_a)) (2: a phase error never costs
 * more than twice the signal), with the estimate |Γ̂_ab| = RS_RENORM_GEST R_ab √|Γ_aa Γ_bb|, R_ab
 * the resonance factor of the pair's order-2 response at ω_a ± ω_b (hb_resonance); the phase
 * errors of one mode's skipped partners add (Φ_a = Σ_b φ_ab, the worst case: all of one sign),
 * the modes' errors add in power, so channel c's relative error power is E_c = Σ_a s_ca Φ_a².
 * The pairs are taken cheapest first (by the largest over the channels of s_ca φ_ab² +
 * s_cb φ_ba²), each while every E_c, updated exactly, stays within budget²; the first that does
 * not fit ends the list.  om[a]: ω of mode a.  Returns the pairs to compute, -1 out of memory. */
static int skip_pairs(const hb_work *w, const rs_renorm_select *sel, int n, const double *om,
                      const double *gamma, unsigned char *skip)
{
    const size_t np = (size_t)n * (size_t)(n - 1) / 2;
    const int nch = sel->n_ch;
    rn_pair *P = malloc((np > 0 ? np : 1) * sizeof *P);
    double *E = calloc((size_t)(nch > 0 ? nch : 1) + (size_t)n, sizeof *E), *Phi = E + nch;
    if (!P || !E) {
        free(P), free(E);
        return -1;
    }
    size_t q = 0;
    for (int a = 0; a < n; a++)
        for (int b = a + 1; b < n; b++) {
            const double R = fmax(hb_resonance(w, om[a] + om[b]), hb_resonance(w, om[a] - om[b]));
            const double ge = RS_RENORM_GEST * R *
                              sqrt(fabs(gamma[(size_t)a * n + a] * gamma[(size_t)b * n + b]));
            const double pab = pair_phase(sel, ge, om[a], a, b);
            const double pba = pair_phase(sel, ge, om[b], b, a);
            double c = 0;
            for (int ch = 0; ch < nch; ch++) {
                const double *sh = sel->share + (size_t)ch * n;
                c = fmax(c, sh[a] * pab * pab + sh[b] * pba * pba);
            }
            P[q].c = isfinite(c) ? c : INFINITY, P[q].ge = ge, P[q].a = a, P[q].b = b;
            q++;
        }
    qsort(P, np, sizeof *P, pair_cmp);
    const double lim = sel->budget * sel->budget;
    size_t k = 0;
    for (; k < np && isfinite(P[k].c); k++) {
        const int a = P[k].a, b = P[k].b;
        const double pa = Phi[a] + pair_phase(sel, P[k].ge, om[a], a, b);
        const double pb = Phi[b] + pair_phase(sel, P[k].ge, om[b], b, a);
        int fits = 1;
        for (int ch = 0; ch < nch && fits; ch++) {
            const double *sh = sel->share + (size_t)ch * n;
            fits = E[ch] + sh[a] * (pa * pa - Phi[a] * Phi[a]) +
                       sh[b] * (pb * pb - Phi[b] * Phi[b]) <= lim;
        }
        if (!fits) break;
        for (int ch = 0; ch < nch; ch++) {
            const double *sh = sel->share + (size_t)ch * n;
            E[ch] += sh[a] * (pa * pa - Phi[a] * Phi[a]) + sh[b] * (pb * pb - Phi[b] * Phi[b]);
        }
        Phi[a] = pa, Phi[b] = pb;
        skip[(size_t)a * n + b] = 1;
    }
    free(P), free(E);
    return (int)(np - k);
}

reissner_status rs_renorm_gamma(const reissner_scene *scene, const reissner_modal *mb, int n,
                                const int *modes, double *gamma, double *e3, char *err)
{
    return rs_renorm_gamma_select(scene, mb, n, modes, NULL, gamma, e3, NULL, err);
}

/* D20: Γ_aa from the torus of mode a alone (the Duffing self-term), Γ_ab from that of a and b
 * (the cos θ_a coefficient of g3_a is −(Γ_aa + Γ_ab) at unit amplitudes); D26: with sel, the
 * pairs that cannot matter to the design strike's rendering are left at 0 (skip_pairs). */
reissner_status rs_renorm_gamma_select(const reissner_scene *scene, const reissner_modal *mb,
                                       int n, const int *modes, const rs_renorm_select *sel,
                                       double *gamma, double *e3, int *pairs, char *err)
{
    reissner_status st;
    reissner_scene s3 = *scene;
    s3.order = 3;
    s3.series = REISSNER_SERIES_TRUNCATED;
    s3.tolerance = 0;    /* every mode feeds */
    s3.oversample = 1;   /* the rate does not enter the sources */
    reissner_model *m3 = NULL;
    hb_work w;
    memset(&w, 0, sizeof w);
    int *idx = NULL;
    unsigned char *skip = NULL;
    memset(gamma, 0, (size_t)n * (size_t)n * sizeof *gamma);
    if (pairs) *pairs = 0;
    double complex *c1 = NULL; /* n × nf: each mode's own torus, harmonic θ_a of every mode (D25) */
    if (e3) memset(e3, 0, (size_t)n * (size_t)n * sizeof *e3);
    if (n <= 0) return REISSNER_OK;
    if ((st = rs_model_build(&s3, 0, 1, &m3, err))) return st;
    if ((st = rs_volterra_create(m3, &w.v, err))) goto done;
    w.mb = reissner_model_modal(m3);
    w.nf = w.mb->n;
    w.noqs = s3.no_quasistatic;
    w.parity = 1;
    const size_t nf = (size_t)w.nf;
    w.x = calloc(3 * nf, sizeof(double));
    w.xd = calloc(3 * nf, sizeof(double));
    w.xa = calloc(3 * nf, sizeof(double));
    w.g = calloc(nf, sizeof(double));
    w.g2 = calloc(NT * NT * nf, sizeof(double));
    w.e2 = calloc(NT * NT * nf, sizeof(double complex));
    idx = calloc((size_t)n, sizeof *idx);
    w.act = calloc(nf, sizeof *w.act);
    if (e3) {
        w.g3 = calloc(NT * NT * nf, sizeof(double));
        w.cb = calloc(6 * nf, sizeof(double complex));
        c1 = calloc((size_t)n * nf, sizeof *c1);
    }
    for (int k = 0; k < NT; k++) w.tab[k] = cexp(I * (2.0 * RS_PI / NT) * k);
    if (!w.act || !w.xd || !w.xa || !w.g || !w.g2 || !w.e2 || !idx ||
        (e3 && (!w.g3 || !w.cb || !c1))) {
        st = rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory (%d modes)", n);
        goto done;
    }
    for (int a = 0; a < n; a++) idx[a] = find_mode(w.mb, &mb->modes[modes[a]]);
    for (int a = 0; a < n; a++) {
        if (idx[a] < 0) continue;
        double c;
        const double wa = w.mb->modes[idx[a]].omega;
        hb_torus(&w, idx[a], wa, -1, 0, &c, NULL);
        gamma[(size_t)a * n + a] = -c;
        if (e3) e3[(size_t)a * n + a] = hb_e3_self(&w, idx[a], wa, c1 + (size_t)a * nf);
    }
    int np = n * (n - 1) / 2;
    if (sel) {
        skip = calloc((size_t)n * (size_t)n, 1);
        double *om = malloc((size_t)n * sizeof *om);
        if (om)
            for (int a = 0; a < n; a++) om[a] = mb->modes[modes[a]].omega;
        if (!skip || !om || (np = skip_pairs(&w, sel, n, om, gamma, skip)) < 0) {
            free(om);
            st = rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory (%d modes)", n);
            goto done;
        }
        free(om);
    }
    if (pairs) *pairs = np;
    for (int a = 0; a < n; a++)
        for (int b = a + 1; b < n; b++) {
            if (idx[a] < 0 || idx[b] < 0 || (skip && skip[(size_t)a * n + b])) continue;
            double ca, cb;
            hb_torus(&w, idx[a], w.mb->modes[idx[a]].omega, idx[b], w.mb->modes[idx[b]].omega,
                     &ca, &cb);
            gamma[(size_t)a * n + b] = -ca - gamma[(size_t)a * n + a];
            gamma[(size_t)b * n + a] = -cb - gamma[(size_t)b * n + b];
            if (e3)
                hb_e3_pair(&w, idx[a], w.mb->modes[idx[a]].omega, idx[b],
                           w.mb->modes[idx[b]].omega, c1 + (size_t)a * nf, c1 + (size_t)b * nf,
                           &e3[(size_t)a * n + b], &e3[(size_t)b * n + a]);
        }
done:
    free(idx);
    free(skip);
    free(c1), free(w.g3), free(w.cb);
    free(w.x), free(w.xd), free(w.xa), free(w.g), free(w.g2), free(w.e2), free(w.act);
    rs_volterra_free(w.v);
    reissner_model_free(m3);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * The renormalised order-1 bank (D21, D22)
 * ------------------------------------------------------------------------------------------- */

struct rs_renorm {
    rs_bank_view b;
    int n;              /* renormalised modes */
    int *bi;            /* their bank index */
    int *mj;            /* their model index */
    const double *G;    /* n × n: Γ (the model's) */
    double *K;          /* n × n: the instantaneous coupling, 2Γ_kj (j ≠ k), 4/3 Γ_kk (D22) */
    double *w02, *sg, *r, *om2, *w, *lo2, *hi2; /* per mode: ω², σ, e^{−σh}, Ω², work, limits */
    double *rmid;       /* per mode: e^{−σ I h}, A²'s decay to the middle of an interval */
    int *fidx, nfeed;   /* the renormalised modes that feed orders ≥ 2 (k ≤ Kfeed) */
    double *om2f;       /* per mode: ω² + the shift's share from the feeding modes (D27) */
    double *th_e, *c_e, *s_e; /* per mode: the angle ω_d h of the last exact cos/sin, and them */
    double h, ih;       /* the step, 1/h */
    double hmid;        /* half the active interval, ainterval h/2 */
    int foh;
    int acount;         /* while the input is active: samples to the next update */
    int interval;       /* updates after the input: every `interval` samples */
    int ainterval;      /* updates while the input is active: every `ainterval` samples */
    int cheap;          /* 1: cos/sin continued from the last exact pair (D21's cheap update) */
    unsigned long clamps;
    unsigned long updates; /* ticks that rewrote the coefficients */
    double cents;
    const double *E3;   /* n × n: the non-resonant order-3 energy's coefficients (D25) */
    double *u;          /* per mode: A² from the state while the input is active (work) */
    int icount;         /* while the input is active: samples to the next indicator */
    int rcount;         /* after it: updates to the next indicator (0: at the next) */
    double rho;         /* ρ_rn at the last evaluation (D25) */
    /* degenerate polarisations (D28) */
    double *pj;         /* per mode: its input projection in the current (turned) frame */
    double *oc;         /* n_out × n: its output coefficients in the current frame */
    int *od;            /* n_out: the derivative an output reads (0 for the support) */
    int npair, polar;   /* pairs; 1: turned into their principal axes at every update */
    int *pa;            /* 2 × npair: the pair's modes (b2's, b3's) */
    double *pc, *ps;    /* per pair: cos, sin of the frame's angle (slot a holds u, b holds v) */
    double *pl;         /* per mode: the principal squared amplitude of its slot */
    double *Gp;         /* n × n: Γ with the pair's cross-term of the principal frame */
    double *om2m;       /* per mode: Ω² in the model's frame (the pair's mean), for D24 */
};

void rs_renorm_free(rs_renorm *r)
{
    if (!r) return;
    free(r->bi), free(r->mj), free(r->K), free(r->w02), free(r->th_e), free(r->fidx);
    free(r->pj), free(r->od), free(r->pa), free(r->pc), free(r->Gp);
    free(r);
}

unsigned long rs_renorm_clamps(const rs_renorm *r) { return r ? r->clamps : 0; }
double rs_renorm_cents(const rs_renorm *r) { return r ? r->cents : 0.0; }
const double *rs_renorm_omega2(const rs_renorm *r) { return r->om2; }
const double *rs_renorm_omega2_feeding(const rs_renorm *r) { return r->om2f; }
unsigned long rs_renorm_updates(const rs_renorm *r) { return r->updates; }
double rs_renorm_rho(const rs_renorm *r) { return r ? r->rho : 0.0; }

/* Σ_c g[c] w[c] in four partial sums, so that the row product vectorises (Γ's rows, D21; the
 * indicator's, D25). */
static double row_dot(const double *restrict g, const double *restrict w, int n)
{
    double d0 = 0, d1 = 0, d2 = 0, d3 = 0;
    int c = 0;
    for (; c + 3 < n; c += 4) {
        d0 += g[c] * w[c], d1 += g[c + 1] * w[c + 1];
        d2 += g[c + 2] * w[c + 2], d3 += g[c + 3] * w[c + 3];
    }
    for (; c < n; c++) d0 += g[c] * w[c];
    return (d0 + d1) + (d2 + d3);
}

/* D25: ρ_rn = √(E3/E1), E3 = Σ_a u_a² Σ_b e_ab u_b (the non-resonant order-3 response's energy
 * norm, by the plan's harmonic balance), E1 = Σ_a ω_a² u_a, u_a = A_a² (0 at rest; E3 < 0, which
 * only the pairs' truncated cross terms can give, counts as 0).  O(n²), no allocation. */
static double rn_rho(const rs_renorm *r, const double *u)
{
    const int n = r->n;
    double e1 = 0, e3 = 0;
    for (int a = 0; a < n; a++) {
        if (u[a] == 0.0) continue;
        e3 += u[a] * u[a] * row_dot(r->E3 + (size_t)a * n, u, n);
        e1 += r->w02[a] * u[a];
    }
    return e1 > 0 && e3 > 0 ? sqrt(e3 / e1) : 0.0;
}

/* The exact coefficients of mode a at Ω² (D21): Φ from r = e^{−σh}, ω_d = √(Ω² − σ²),
 * c = cos ω_d h, S = sin(ω_d h)/ω_d; the hold weights (inputs = 1) when `inputs`. */
static void coefs(rs_renorm *r, int a, double W2, int inputs)
{
    const rs_bank_view *b = &r->b;
    const int i = r->bi[a];
    const double sg = r->sg[a], rr = r->r[a], h = r->h;
    const double wd = sqrt(W2 - sg * sg), th = wd * h;
    double c, sn;
    const double d = th - r->th_e[a];
    if (r->cheap && fabs(d) <= RS_RENORM_DTH) {
        /* the cheap update (D21): rotate the last exact (cos, sin) by d with cos d ≈ 1 − d²/2,
         * sin d ≈ d − d³/6 (angle error O(d⁵)), and renormalise to first order (|(c, s)| =
         * 1 − O(d⁸) ≤ 1: never a growing step) */
        const double C = 1.0 - 0.5 * d * d, Sd = d * (1.0 - d * d / 6.0);
        const double cc = r->c_e[a] * C - r->s_e[a] * Sd, ss = r->s_e[a] * C + r->c_e[a] * Sd;
        const double k = 1.5 - 0.5 * (cc * cc + ss * ss);
        c = cc * k, sn = ss * k;
    } else {
        c = cos(th), sn = sin(th);
        r->th_e[a] = th, r->c_e[a] = c, r->s_e[a] = sn;
    }
    const double S = sn / wd, iW2 = 1.0 / W2;
    const double f00 = rr * (c + sg * S), f01 = rr * S;
    b->p00[i] = f00;
    b->p01[i] = f01;
    b->p10[i] = -W2 * rr * S;
    b->p11[i] = rr * (c - sg * S);
    if (inputs) {
        /* ZOH: γ = A⁻¹(Φ − I)e2 = ((1 − Φ00)/Ω², Φ01); FOH: γ1 = A⁻¹(γ/h − e2), γ0 = γ − γ1.
         * 1 − Φ00 loses (Ω h)² of relative precision (1e-4 at 82 Hz: 1e-12 relative). */
        const double p = r->pj[a];
        const double gx = (1.0 - f00) * iW2, gv = f01;
        if (r->foh) {
            const double y0 = gx * r->ih, y1 = gv * r->ih - 1.0;
            const double g1x = (-2.0 * sg * y0 - y1) * iW2, g1v = y0;
            b->a0x[i] = (gx - g1x) * p, b->a0v[i] = (gv - g1v) * p;
            b->a1x[i] = g1x * p, b->a1v[i] = g1v * p;
        } else {
            b->a0x[i] = gx * p, b->a0v[i] = gv * p;
        }
    }
    for (int o = 0; o < b->n_out; o++)
        if (b->acc[o]) b->cx[(size_t)o * b->nd + i] = -W2 * r->oc[(size_t)o * r->n + a];
}


/* ---- degenerate polarisations (D28) ----------------------------------------------------------
 * A pair (a, b) of modes of one frequency (b2 and b3 of one wavenumber of a round section) is
 * carried in a turned frame: slot a holds the coordinate u along cos α φ_a + sin α φ_b, slot b the
 * coordinate v along −sin α φ_a + cos α φ_b.  At every update the frame turns into the principal
 * axes of the pair's amplitude tensor P = Re(Z Z^H) (Z the complex amplitudes), where the resonant
 * cubic term of the pair, Γ_c (Z^H Z) Z + (Γ_s − Γ_c)(Z^T Z) Z̄, is diagonal. */

/* The input projection and output coefficients of every mode in its current frame, and the bank's
 * output weights on x (value outputs) and v (rate and acceleration outputs) of the pairs' slots
 * (an acceleration output's weight on x, −Ω² c, is coefs'). */
static void polar_weights(rs_renorm *r)
{
    const rs_bank_view *b = &r->b;
    const int n = r->n;
    for (int a = 0; a < n; a++) {
        r->pj[a] = b->proj[r->mj[a]];
        for (int o = 0; o < b->n_out; o++)
            r->oc[(size_t)o * n + a] = b->outc[(size_t)o * b->n_model + r->mj[a]];
    }
    for (int q = 0; q < r->npair; q++) {
        const int a = r->pa[2 * q], c = r->pa[2 * q + 1];
        const double co = r->pc[q], si = r->ps[q];
        const double pa = r->pj[a], pb = r->pj[c];
        r->pj[a] = co * pa + si * pb, r->pj[c] = -si * pa + co * pb;
        for (int o = 0; o < b->n_out; o++) {
            double *ca = &r->oc[(size_t)o * n + a], *cb = &r->oc[(size_t)o * n + c];
            const double u = co * *ca + si * *cb, v = -si * *ca + co * *cb;
            *ca = u, *cb = v;
            for (int t = 0; t < 2; t++) {
                const int m = t ? c : a, i = r->bi[m];
                const double w = t ? v : u;
                const size_t k = (size_t)o * b->nd + (size_t)i;
                if (r->od[o] == 0) b->cx[k] = w;
                else if (r->od[o] == 1) b->cv[k] = w;
                else b->cv[k] = -2.0 * r->sg[m] * w;
            }
        }
    }
}

/* Turn every pair into the principal axes of P (D28): from the slots' states, with the squared
 * amplitudes of D21 (x² + ((ẋ + σx)/ω_d)² per slot, ω_d the slot's current one) generalised to
 * the tensor P = X X^T + Y Y^T, X = (x_a, x_b), Y = ((ẋ + σx)/ω_d)_{a,b}; the turn δ with
 * tan 2δ = 2 P_ab/(P_aa − P_bb) (u the major axis), applied to the states and the frame; the
 * principal values to r->pl.  No turn when P is isotropic to 1e-12 (any frame is principal) or
 * |δ| ≤ 5e-9 rad (principal to that; the weights are not rewritten: a leak out of the
 * principal plane below −160 dB). */
static void polar_align(rs_renorm *r)
{
    rs_bank_view *b = &r->b;
    int turned = 0;
    for (int q = 0; q < r->npair; q++) {
        const int a = r->pa[2 * q], c = r->pa[2 * q + 1], ia = r->bi[a], ic = r->bi[c];
        const double sg = r->sg[a];
        const double xa = b->x[ia], xc = b->x[ic];
        const double ya = (b->v[ia] + sg * xa) / sqrt(r->om2[a] - sg * sg),
                     yc = (b->v[ic] + sg * xc) / sqrt(r->om2[c] - sg * sg);
        const double paa = xa * xa + ya * ya, pcc = xc * xc + yc * yc, pac = xa * xc + ya * yc;
        const double dd = paa - pcc, hh = sqrt(dd * dd + 4.0 * pac * pac), tr = paa + pcc;
        r->pl[a] = 0.5 * (tr + hh), r->pl[c] = 0.5 * (tr - hh);
        if (!(hh > 1e-12 * tr) || pac == 0.0) {
            r->pl[a] = paa, r->pl[c] = pcc; /* isotropic, or principal already */
            continue;
        }
        /* cos δ, sin δ from cos 2δ = dd/hh, sin 2δ = 2 pac/hh (|δ| ≤ π/2) */
        const double c2 = dd / hh;
        if (dd > 0 && fabs(pac) <= 0.5e-8 * hh) continue; /* |δ| ≤ 5e-9: principal already */
        const double cd = sqrt(0.5 * (1.0 + c2)), sd = (pac < 0 ? -1.0 : 1.0) * sqrt(0.5 * (1.0 - c2));
        const double va = b->v[ia], vc = b->v[ic];
        b->x[ia] = cd * xa + sd * xc, b->x[ic] = -sd * xa + cd * xc;
        b->v[ia] = cd * va + sd * vc, b->v[ic] = -sd * va + cd * vc;
        /* the frame's angle α + δ, renormalised (no drift of |(cos, sin)|) */
        double co = r->pc[q] * cd - r->ps[q] * sd, si = r->ps[q] * cd + r->pc[q] * sd;
        const double k = 1.0 / sqrt(co * co + si * si);
        r->pc[q] = co * k, r->ps[q] = si * k;
        turned = 1;
    }
    if (turned) polar_weights(r);
}

/* After the input: the pairs' squared amplitudes of D21 are their principal values (at the middle
 * of the coming interval, as D21's). */
static void polar_amplitudes(const rs_renorm *r, double *w)
{
    for (int q = 0; q < r->npair; q++)
        for (int t = 0; t < 2; t++) {
            const int a = r->pa[2 * q + t];
            w[a] = r->pl[a] * r->rmid[a];
        }
}

/* Ω² in the model's frame: a pair's mean over its principal squared amplitudes (D24's runtime
 * carries the pair unturned: exact for a linearly polarised pair, whose minor amplitude is 0). */
static void polar_model_omega(rs_renorm *r)
{
    memcpy(r->om2m, r->om2, (size_t)r->n * sizeof *r->om2m);
    for (int q = 0; q < r->npair; q++) {
        const int a = r->pa[2 * q], c = r->pa[2 * q + 1];
        const double s = r->pl[a] + r->pl[c];
        const double m = s > 0 ? (r->pl[a] * r->om2[a] + r->pl[c] * r->om2[c]) / s
                               : 0.5 * (r->om2[a] + r->om2[c]);
        r->om2m[a] = r->om2m[c] = m;
        /* and the feeding modes' share that order 3 takes back (D27), the same mean */
        const double mf = s > 0 ? (r->pl[a] * r->om2f[a] + r->pl[c] * r->om2f[c]) / s
                                : 0.5 * (r->om2f[a] + r->om2f[c]);
        r->om2f[a] = r->om2f[c] = mf;
    }
}

/* Back to the model's own frame (reset, or the turn switched off): the states turned back. */
static void polar_unturn(rs_renorm *r)
{
    rs_bank_view *b = &r->b;
    for (int q = 0; q < r->npair; q++) {
        const int ia = r->bi[r->pa[2 * q]], ic = r->bi[r->pa[2 * q + 1]];
        const double co = r->pc[q], si = r->ps[q];
        const double xa = b->x[ia], xc = b->x[ic], va = b->v[ia], vc = b->v[ic];
        b->x[ia] = co * xa - si * xc, b->x[ic] = si * xa + co * xc;
        b->v[ia] = co * va - si * vc, b->v[ic] = si * va + co * vc;
        r->pc[q] = 1.0, r->ps[q] = 0.0;
        r->pl[r->pa[2 * q]] = r->pl[r->pa[2 * q + 1]] = 0.0;
    }
    polar_weights(r);
}

/* The degenerate pairs of the renormalised modes (D28): modes of the two bending families, same
 * branch and wavenumber, ω equal within 1e-9 and σ alike, with Γ symmetric under the exchange
 * (Γ_aa = Γ_bb, Γ_ab = Γ_ba and every other mode's row and column alike, within 1e-6 of the
 * row's largest: the section's symmetry).  Allocates r->pa (may be empty). */
static int polar_find(rs_renorm *r, const reissner_model *m)
{
    const int n = r->n;
    const double *G = m->rn_gamma;
    r->pa = calloc((size_t)(n > 0 ? n : 1), sizeof *r->pa);
    if (!r->pa) return -1;
    int *used = calloc((size_t)(n > 0 ? n : 1), sizeof *used);
    if (!used) return -1;
    for (int a = 0; a < n; a++) {
        const reissner_mode *ma = &m->modal.modes[r->mj[a]];
        if (ma->family != REISSNER_FAM_PLANE2 || used[a]) continue;
        for (int c = 0; c < n; c++) {
            const reissner_mode *mc = &m->modal.modes[r->mj[c]];
            if (mc->family != REISSNER_FAM_PLANE3 || used[c] || mc->branch != ma->branch ||
                mc->k != ma->k || !(fabs(mc->omega - ma->omega) <= 1e-9 * ma->omega) ||
                !(fabs(r->sg[a] - r->sg[c]) <= 1e-9 * (r->sg[a] + ma->omega)))
                continue;
            double big = 0;
            for (int e = 0; e < n; e++)
                big = fmax(big, fmax(fabs(G[(size_t)a * n + e]), fabs(G[(size_t)c * n + e])));
            int sym = big > 0;
            const double tol = 1e-6 * big;
            sym = sym && fabs(G[(size_t)a * n + a] - G[(size_t)c * n + c]) <= tol &&
                  fabs(G[(size_t)a * n + c] - G[(size_t)c * n + a]) <= tol;
            for (int e = 0; e < n && sym; e++) {
                if (e == a || e == c) continue;
                /* a mode of another family sees a and b alike and they see it alike (the
                 * bending modes' rows are the other pairs': alike by the same symmetry) */
                const int fe = m->modal.modes[r->mj[e]].family;
                if (fe == REISSNER_FAM_PLANE2 || fe == REISSNER_FAM_PLANE3) continue;
                sym = fabs(G[(size_t)a * n + e] - G[(size_t)c * n + e]) <= tol &&
                      fabs(G[(size_t)e * n + a] - G[(size_t)e * n + c]) <= tol;
            }
            if (!sym) continue;
            r->pa[2 * r->npair] = a, r->pa[2 * r->npair + 1] = c;
            r->npair++;
            used[a] = used[c] = 1;
            break;
        }
    }
    free(used);
    return 0;
}

int rs_renorm_pairs(const rs_renorm *r) { return r ? r->npair : 0; }

void rs_renorm_state_to_model(const rs_renorm *r, double *eta, double *etadot)
{
    for (int q = 0; q < r->npair; q++) {
        const int ja = r->mj[r->pa[2 * q]], jc = r->mj[r->pa[2 * q + 1]];
        const double co = r->pc[q], si = r->ps[q];
        double *z[2] = {eta, etadot};
        for (int t = 0; t < 2; t++) {
            if (!z[t]) continue;
            const double u = z[t][ja], v = z[t][jc];
            z[t][ja] = co * u - si * v, z[t][jc] = si * u + co * v;
        }
    }
}

void rs_renorm_state_set(rs_renorm *r)
{
    if (!r->npair) return;
    for (int q = 0; q < r->npair; q++) r->pc[q] = 1.0, r->ps[q] = 0.0;
    polar_weights(r);
    for (int a = 0; a < r->n; a++) coefs(r, a, r->om2[a], 1);
}

void rs_renorm_set_polar(rs_renorm *r, int on)
{
    if (!r) return;
    if (!on && r->polar) polar_unturn(r);
    r->polar = on != 0;
    for (int a = 0; a < r->n; a++) coefs(r, a, r->om2[a], 1);
}

const double *rs_renorm_omega2_model(const rs_renorm *r) { return r->npair ? r->om2m : r->om2; }

void rs_renorm_rebase(rs_renorm *r)
{
    polar_weights(r); /* the view's p_j and output coefficients, in the pairs' frames */
    const rs_bank_view *b = &r->b;
    for (int a = 0; a < r->n; a++) {
        const double sg = b->sig[r->mj[a]], w02 = r->w02[a];
        r->sg[a] = sg;
        r->r[a] = exp(-sg * r->h);
        r->rmid[a] = exp(-sg * r->h * r->interval);
        /* the stable range: ω_d at least 1/10 of its linear value and ω_d h ≤ 0.9π */
        const double wd02 = w02 - sg * sg, wmax = 0.9 * RS_PI / r->h;
        r->lo2[a] = sg * sg + 0.01 * (wd02 > 0 ? wd02 : 0);
        r->hi2[a] = sg * sg + wmax * wmax;
        if (r->om2[a] < r->lo2[a]) r->om2[a] = r->lo2[a];
        if (r->om2[a] > r->hi2[a]) r->om2[a] = r->hi2[a];
        if (r->nfeed == r->n) r->om2f[a] = r->om2[a];
        coefs(r, a, r->om2[a], 1);
    }
    r->updates++;
}

void rs_renorm_reset(rs_renorm *r)
{
    if (r->npair) polar_unturn(r); /* (the caller zeroes the states) */
    for (int a = 0; a < r->n; a++) {
        r->om2[a] = r->om2f[a] = r->w02[a];
        coefs(r, a, r->w02[a], 1);
    }
    r->updates++;
    r->acount = 0;
    r->icount = 0;
    r->rcount = 0;
    r->cents = 0;
    r->rho = 0;
}

int rs_renorm_tick(rs_renorm *r, double f0, double f1)
{
    const int active = f0 != 0.0 || f1 != 0.0;
    if (active) {
        if (--r->acount > 0) return 0;
        r->acount = r->ainterval;
    } else {
        r->acount = 0; /* the next input's first sample updates */
    }
    const rs_bank_view *b = &r->b;
    const int n = r->n;
    double *w = r->w;
    if (r->npair && r->polar) polar_align(r); /* degenerate pairs: principal axes (D28) */
    /* the weights of the coupling: q_j² (instantaneous, D22) or A_j² (D21) */
    for (int a = 0; a < n; a++) {
        const double x = b->x[r->bi[a]], v = b->v[r->bi[a]];
        if (active) {
            /* q_j² at the middle of the coming interval, q + q̇ I_a h/2 (D22) */
            const double xm = x + v * r->hmid;
            w[a] = xm * xm;
        }
        else {
            /* at the middle of the coming interval: a free mode's A² decays as e^{−2σt}, so
             * e^{−σ I h} (the coefficients are held over I samples: no lag of I/2) */
            const double y = v + r->sg[a] * x;
            w[a] = (x * x + y * y / (r->om2[a] - r->sg[a] * r->sg[a])) * r->rmid[a];
        }
    }
    if (r->npair && r->polar && !active) polar_amplitudes(r, w);
    /* the indicator (D25): on the amplitudes of this update after the input; while it is
     * active, every `interval` samples on the state's amplitude estimate (a continuous input
     * gets one at the free rate; a strike shorter than that is held until its end) */
    if (!active) {
        if (--r->rcount <= 0) r->rho = rn_rho(r, w), r->rcount = RS_RENORM_RHO_EVERY;
    } else {
        r->rcount = 0;
        if ((r->icount -= r->ainterval) <= 0) {
            r->icount = r->interval * RS_RENORM_RHO_EVERY;
            for (int a = 0; a < n; a++) {
                const double x = b->x[r->bi[a]], y = b->v[r->bi[a]] + r->sg[a] * x;
                r->u[a] = x * x + y * y / (r->om2[a] - r->sg[a] * r->sg[a]);
            }
            r->rho = rn_rho(r, r->u);
        }
    }
    const double *G = active ? r->K : r->npair && r->polar ? r->Gp : r->G;
    double rmax = 1.0, rmin = 1.0;
    for (int a = 0; a < n; a++) {
        const double *g = G + (size_t)a * n;
        const double d = row_dot(g, w, n);
        double W2 = r->w02[a] + d;
        if (!(W2 >= r->lo2[a])) W2 = r->lo2[a], r->clamps++; /* NaN lands here too */
        else if (W2 > r->hi2[a]) W2 = r->hi2[a], r->clamps++;
        r->om2[a] = W2;
        /* the feeding modes' share of the shift in force (D27: what the order-3 source of the
         * feeding modes holds, and takes back) */
        if (r->nfeed < n) {
            double df = 0;
            for (int q = 0; q < r->nfeed; q++) df += g[r->fidx[q]] * w[r->fidx[q]];
            r->om2f[a] = d != 0 ? r->w02[a] + df * ((W2 - r->w02[a]) / d) : r->w02[a];
        } else {
            r->om2f[a] = W2;
        }
        coefs(r, a, W2, active);
        const double q = W2 / r->w02[a];
        if (q > rmax) rmax = q;
        if (q < rmin) rmin = q;
    }
    r->cents = 600.0 * fmax(log2(rmax), -log2(rmin));
    if (r->npair) polar_model_omega(r);
    r->updates++;
    return active ? 0 : r->interval - 1;
}

reissner_status rs_renorm_create(const reissner_model *m, const rs_bank_view *b, rs_renorm **out,
                                 char *err)
{
    *out = NULL;
    rs_renorm *r = calloc(1, sizeof *r);
    if (!r) return rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory");
    const int n = m->rn_n;
    const size_t nn = (size_t)(n > 0 ? n : 1);
    r->b = *b;
    r->n = n;
    r->G = m->rn_gamma;
    r->E3 = m->rn_e3;
    r->h = 1.0 / m->fs;
    r->foh = m->scene.excite_hold == REISSNER_HOLD_FOH;
    r->bi = calloc(nn, sizeof *r->bi);
    r->mj = calloc(nn, sizeof *r->mj);
    r->K = calloc(nn * nn, sizeof *r->K);
    r->w02 = calloc(10 * nn, sizeof *r->w02);
    r->fidx = calloc(nn, sizeof *r->fidx);
    r->th_e = calloc(4 * nn, sizeof *r->th_e);
    r->ih = m->fs;
    r->interval = RS_RENORM_INTERVAL;
    r->ainterval = RS_RENORM_AINTERVAL;
    r->hmid = 0.5 * r->h * r->ainterval;
    r->cheap = 1;
    if (!r->bi || !r->mj || !r->K || !r->w02 || !r->th_e || !r->fidx) {
        rs_renorm_free(r);
        return rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory (%d modes)", n);
    }
    r->sg = r->w02 + nn, r->r = r->sg + nn, r->om2 = r->r + nn, r->w = r->om2 + nn;
    r->lo2 = r->w + nn, r->hi2 = r->lo2 + nn, r->om2f = r->hi2 + nn, r->u = r->om2f + nn;
    r->c_e = r->th_e + nn, r->s_e = r->c_e + nn, r->rmid = r->s_e + nn;
    /* D28: the frames (identity), the current weights, the outputs' derivatives */
    const size_t no = (size_t)(b->n_out > 0 ? b->n_out : 1);
    r->pj = calloc(nn * (3 + no), sizeof *r->pj);
    r->od = calloc(no, sizeof *r->od);
    r->Gp = calloc(nn * nn, sizeof *r->Gp);
    if (!r->pj || !r->od || !r->Gp) {
        rs_renorm_free(r);
        return rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory (%d modes)", n);
    }
    r->pl = r->pj + nn, r->om2m = r->pl + nn, r->oc = r->om2m + nn;
    for (int o = 0; o < b->n_out; o++) {
        const reissner_output *ou = &m->scene.outputs[o];
        r->od[o] = ou->kind == REISSNER_OUT_SUPPORT ? 0 : ou->deriv;
    }
    r->polar = 1;
    for (int a = 0; a < n; a++) r->th_e[a] = -1.0; /* no exact pair yet */
    for (int a = 0; a < n; a++) {
        const int j = m->rn_mode[a];
        r->mj[a] = j;
        r->bi[a] = -1;
        for (int i = 0; i < b->nd; i++)
            if (b->idx[i] == j) r->bi[a] = i;
        if (r->bi[a] < 0) {
            rs_renorm_free(r);
            return rs_error(err, REISSNER_EINVAL, "renormalised series: mode %d is not a resonator", j);
        }
        r->w02[a] = m->modal.modes[j].omega * m->modal.modes[j].omega;
        r->om2[a] = r->om2f[a] = r->w02[a];
        if (m->modal.modes[j].k <= m->modal.set.Kfeed) r->fidx[r->nfeed++] = a;
        for (int c = 0; c < n; c++)
            r->K[(size_t)a * n + c] = (a == c ? 4.0 / 3.0 : 2.0) * m->rn_gamma[(size_t)a * n + c];
        r->sg[a] = b->sig[j];
    }
    memcpy(r->Gp, m->rn_gamma, nn * nn * sizeof *r->Gp);
    if (polar_find(r, m)) {
        rs_renorm_free(r);
        return rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory (%d modes)", n);
    }
    r->pc = calloc(2 * (size_t)(r->npair > 0 ? r->npair : 1), sizeof *r->pc);
    if (!r->pc) {
        rs_renorm_free(r);
        return rs_error(err, REISSNER_ENOMEM, "renormalised series: out of memory (%d modes)", n);
    }
    r->ps = r->pc + (r->npair > 0 ? r->npair : 1);
    for (int q = 0; q < r->npair; q++) {
        /* the pair's cross-term in its principal frame, 2Γ_c − Γ_s (D28) */
        const int a = r->pa[2 * q], c = r->pa[2 * q + 1];
        r->pc[q] = 1.0;
        r->Gp[(size_t)a * n + c] = 2.0 * m->rn_gamma[(size_t)a * n + c] - m->rn_gamma[(size_t)a * n + a];
        r->Gp[(size_t)c * n + a] = 2.0 * m->rn_gamma[(size_t)c * n + a] - m->rn_gamma[(size_t)c * n + c];
    }
    rs_renorm_rebase(r);
    r->clamps = 0;
    *out = r;
    return REISSNER_OK;
}

void rs_renorm_configure(rs_renorm *r, int interval, int ainterval, int cheap)
{
    if (!r) return;
    r->interval = interval > 0 ? interval : 1;
    r->ainterval = ainterval > 0 ? ainterval : 1;
    r->hmid = 0.5 * r->h * r->ainterval;
    r->acount = 0;
    r->icount = r->rcount = 0;
    r->cheap = cheap != 0;
    for (int a = 0; a < r->n; a++) r->rmid[a] = exp(-r->sg[a] * r->h * r->interval);
}

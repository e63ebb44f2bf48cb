/* libreissner — the exact reference solver (MATH §3, §6; reference.h).
 *
 * Exponential Radau collocation, s = 2 nodes c = (1/3, 1) per internal step h (D9):
 *   on [t0, t0 + h] the forcing of mode j is the polynomial g_j(τ) = β0_j + β1_j τ through
 *   p_j F(τ) + N_j(τ_i) at the nodes (F linear for either hold), and the mode's linear flow is
 *   integrated exactly:  s(τ) = Φ(τ) s0 + Γ0(τ) β0 + Γ1(τ) β1,  Γ0 = ZOH weight, Γ1 = τ·γ1(FOH)
 *   (resonator.h, D8).  The node values N(τ_i) = N(s(τ_i), η̈(τ_i)) are a fixed point, iterated
 *   to convergence.  Classical order 3 (2s − 1); stiffly accurate, exact linear flow. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef REF_TRACE
#include <stdio.h>
#endif
#include "fieldgrid.h"
#include "operators_planar.h"
#include "outputs.h"
#include "internal.h"
#include "reissner/decimator.h"
#include "reissner/operators.h"
#include "reissner/reference.h"
#include "reissner/resonator.h"
#include "reissner/se3.h"
#include "reissner/synth.h"

#define NODES 2    /* the collocation integrator (D9) */
#define SNODES 3   /* the stiff integrator (D13) */
/* the stiff integrator's initial guess: N at the next step's nodes extrapolated by the polynomial
 * through the last REF_EXTP node values of the last REF_HIST steps of equal length (D13) */
#define REF_HIST 2
#ifndef REF_EXTP
#define REF_EXTP 5
#endif
#define REF_CAP_DEFAULT 512
#define FP_MAXIT 60
#ifndef AA_M
#define AA_M 6
#endif
/* the stiff integrator's Anderson memory (its history is carried across steps, D13): measured
 * on the default scene, 6 / 12 / 20 / 32 give 3.85 / 3.40 / 3.22 / 3.12 iterations per step at
 * 0.3 N and 17.7 / 13.1 / 10.0 / 8.1 at 10 N (73, 1, 0, 0 refined steps); 20 costs least */
#ifndef AA_MS
#define AA_MS 20
#endif
#define AA_MAX (AA_M > AA_MS ? AA_M : AA_MS)

struct reissner_reference {
    reissner_scene scene;
    reissner_modal modal;
    reissner_beam beam;
    int n;            /* modes */
    int kmax;         /* largest wavenumber in the set */
    double fs;        /* sample rate of process() */
    int substeps;
    double h;         /* internal step */
    /* per mode, per target τ ∈ {c1 h, c2 h, h}: Φ (4), Γ0 (2), Γ1 (2) */
    double *stepc;    /* n × 3 × 8 */
    double *proj;     /* p_j */
    double *r0;       /* r_j at rest: the quadrature's residual of the prestress, subtracted */
    /* quadrature and load nodes */
    int np, nl;
    rs_grid grid, lgrid;
    reissner_load unit_load;
    /* state */
    double *eta, *etad;
    double *bN0, *bN1; /* previous step's N polynomial (for the initial guess) */
    double fprev;
    /* work */
    double *N, *Nnew, *nodeeta, *nodeetad, *nodeacc, *beta0, *beta1;
    double *amp;      /* 3 fields × 6 comps × (kmax+1) */
    double *fld;      /* 5 fields × 6 comps × np */
    double *fldl;     /* 5 fields × 6 comps × nl */
    double *PQ;       /* 2 × 6 × np */
    double *Rk;       /* 6 × (kmax+1) */
    /* Anderson acceleration of the fixed point (memory AA_M), in weighted coordinates */
    double *wscale;   /* w_j = 1/(ω_j² + ω_ref²): N in displacement-like units */
    double *aaF, *aaG; /* AA_M × (NODES n): differences of residuals f = g(x) − x and of g(x) */
    double *aaf, *aag; /* previous f and g */
    reissner_reference_stats stats;
    /* the stiff integrator (D13): per mode, per node i, rows (x, v) of
     * [x0, v0, g_0 .. g_{s-1}] → (x_i, v_i); the previous step's node values of N */
    int ns, nn;       /* nodes (2 or 3), ns × n */
    double c[SNODES]; /* node positions in the step */
    double *tab;      /* REF_LEVELS × n × ns × 2 × (2 + ns): level l for the step h/2^l */
    double Lc[SNODES * SNODES]; /* Lagrange basis through the nodes, monomial coefficients */
    double hprev;     /* the last step's length (the extrapolation of N) */
    double *save;     /* REF_LEVELS × n × (2 + ns): the state before a step, for a retry */
    double *Nprev;    /* 2 × ns × n: the last step's node values of N, then the step's before */
    int nhist;        /* how many of those steps (0, 1, 2) had the length hprev */
    double extw[SNODES * REF_HIST * SNODES]; /* that extrapolation to the next step's nodes */
    int n_stiff;      /* modes integrated by the L-stable collocation (ω h > REF_THETA) */
    int aa_slot, aa_have; /* the stiff integrator's carried Anderson history */
    double aa_gram[AA_MS * AA_MS]; /* ΔF_a · ΔF_c by physical slot, kept as slots are written */
    int plane;        /* 2: every mode in the e1–e2 plane (a3, b1, b2), 1: e1–e3; 0: 3D */
    int uniform;      /* the rule is the uniform grid's trapezoid rule (FFT transforms) */
    double rule_error; /* the doubling check's relative error of N (NaN: not checked) */
    double *symw;     /* work of the symmetric fields and projection (NULL: not used) */
    double *symbuf;   /* its allocation */
    /* input and output at the scene's rate: M internal samples per output sample (D10) */
    int M;
    double fs_out, fout_prev;
    reissner_decimator *dec; /* NULL for M = 1 */
    double *frame, *yout;
    double *outphi;   /* n_outputs × n × 18: φ, φ′, φ″ of every mode at each output's point */
};

static void residual(reissner_reference *r, const double *x, const double *xd, const double *xa,
                     double F, double *rj);
static void nonlinear(reissner_reference *r, const double *x, const double *xd, const double *xa,
                      double F, double *Nout, double *lin);
static int grid_symmetric(const rs_grid *g);

/* Radau IIA nodes: the last node is the step end (stiffly accurate), so the stiff shear and
 * axial modes end each step on the collocation forcing rather than on an extrapolation of it.
 * (Gauss nodes, tried first, kick undamped MHz shear modes at every step and go unstable.) */
static const double gl_c[NODES] = {1.0 / 3.0, 1.0};

void reissner_reference_free(reissner_reference *r)
{
    if (!r) return;
    reissner_modal_free(&r->modal);
    rs_grid_free(&r->grid);
    rs_grid_free(&r->lgrid);
    reissner_decimator_free(r->dec);
    double *arrs[] = {r->outphi, r->stepc, r->tab, r->save, r->Nprev, r->symbuf, r->frame, r->yout, r->proj, r->r0, r->fldl,
                      r->eta, r->etad, r->bN0, r->bN1, r->N, r->Nnew, r->nodeeta, r->nodeetad,
                      r->nodeacc, r->beta0, r->beta1, r->amp, r->fld, r->PQ, r->Rk,
                      r->wscale, r->aaF, r->aaG, r->aaf, r->aag};
    for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) free(arrs[i]);
    free(r);
}

/* The point an output reads: X = 0 for the support wrench. */
static double output_x(const reissner_reference *r, const reissner_output *o)
{
    return o->kind == REISSNER_OUT_SUPPORT ? 0.0 : o->position * r->beam.L;
}

static double *alloc0(size_t n, int *fail)
{
    double *p = calloc(n ? n : 1, sizeof(double));
    if (!p) *fail = 1;
    return p;
}

/* ---------------------------------------------------------------------------------------------
 * The stiff integrator's per-mode step tables (D13) */

/* Modes with ω h above this are integrated by the L-stable collocation; at or below it their
 * linear flow is exact.  Below π with a margin: exponential collocation resonates with the node
 * sampling near ω h = π (D9), and the classical collocation damps free oscillations of modes
 * it does not resolve. */
#ifndef REF_THETA
#define REF_THETA 2.0
#endif
/* A step whose fixed point does not converge within FP_COARSE iterations is redone as two of
 * half the length, down to h/2^(REF_LEVELS − 1) (there FP_MAXIT iterations, then counted). */
#define REF_LEVELS 6
#define FP_COARSE 30
/* The stiff fixed point's tolerance, relative to the linear terms, is reference.tolerance (D13;
 * default 1e-9; the collocation integrator keeps 1e-12).  Measured, 1e-9 against 1e-12: the outputs
 * equal to -168 dB (8-mode scene, 0.3 N, 20 ms), the same distance to the collocation integrator
 * (-132.1 dB) and to 8x the substeps on the default scene (-89.2 dB at one step per sample),
 * energy drift 9.5e-10 over 1 s lossless; 1.3 to 3x fewer iterations. */

/* Γ_m(τ) = ∫0^τ e^{A(τ−u)} e2 u^m du for A = [[0, 1], [−ω², −2σ]], m = 0 … mmax (D13):
 * the series Σ_n A^n e2 τ^{n+m+1} m!/(n+m+1)! while ρ = (ω + 2σ) τ ≤ 2 (or ω = 0), else the
 * recursion Γ_0 = A⁻¹(Φ − I) e2, Γ_m = A⁻¹(m Γ_{m−1} − τ^m e2) (no cancellation for ρ > 2). */
static void gamma_moments(double om, double sig, double tau, const double phi[4], int mmax,
                          double G[][2])
{
    double rho = (om + 2.0 * sig) * tau;
    if (om == 0.0 || rho <= 2.0) {
        for (int m = 0; m <= mmax; m++) {
            double w0 = 0.0, w1 = 1.0; /* A^n e2 τ^n */
            double coef = tau;         /* τ^{m+1} m!/(n+m+1)! at n = 0: τ^{m+1}/(m+1) */
            for (int q = 0; q < m; q++) coef *= tau;
            coef /= (m + 1);
            double s0 = 0, s1 = 0;
            for (int nn = 0; nn < 400; nn++) {
                s0 += coef * w0;
                s1 += coef * w1;
                double t0 = tau * w1, t1 = tau * (-om * om * w0 - 2.0 * sig * w1);
                w0 = t0, w1 = t1;
                coef /= (nn + m + 2);
                if (nn > 8 && fabs(coef * w0) <= 1e-18 * fabs(s0) &&
                    fabs(coef * w1) <= 1e-18 * fabs(s1))
                    break;
            }
            G[m][0] = s0, G[m][1] = s1;
        }
        return;
    }
    const double iw2 = 1.0 / (om * om); /* A⁻¹ = [[−2σ, −1], [ω², 0]] / ω² */
    double y0 = phi[1], y1 = phi[3] - 1.0; /* (Φ − I) e2 */
    G[0][0] = iw2 * (-2.0 * sig * y0 - y1);
    G[0][1] = y0;
    double tm = 1.0;
    for (int m = 1; m <= mmax; m++) {
        tm *= tau;
        double z0 = m * G[m - 1][0], z1 = m * G[m - 1][1] - tm;
        G[m][0] = iw2 * (-2.0 * sig * z0 - z1);
        G[m][1] = z0;
    }
}

/* Solve the s × s system S y = b in place (partial pivoting, s ≤ SNODES; several right sides). */
static int small_solve(int s, double *S, double *B, int nrhs)
{
    for (int k = 0; k < s; k++) {
        int piv = k;
        for (int i = k + 1; i < s; i++)
            if (fabs(S[i * s + k]) > fabs(S[piv * s + k])) piv = i;
        if (!(fabs(S[piv * s + k]) > 0)) return -1;
        if (piv != k) {
            for (int q = 0; q < s; q++) {
                double t = S[k * s + q]; S[k * s + q] = S[piv * s + q]; S[piv * s + q] = t;
            }
            for (int q = 0; q < nrhs; q++) {
                double t = B[k * nrhs + q]; B[k * nrhs + q] = B[piv * nrhs + q];
                B[piv * nrhs + q] = t;
            }
        }
        for (int i = k + 1; i < s; i++) {
            double f = S[i * s + k] / S[k * s + k];
            for (int q = k; q < s; q++) S[i * s + q] -= f * S[k * s + q];
            for (int q = 0; q < nrhs; q++) B[i * nrhs + q] -= f * B[k * nrhs + q];
        }
    }
    for (int k = s - 1; k >= 0; k--)
        for (int q = 0; q < nrhs; q++) {
            double v = B[k * nrhs + q];
            for (int i = k + 1; i < s; i++) v -= S[k * s + i] * B[i * nrhs + q];
            B[k * nrhs + q] = v / S[k * s + k];
        }
    return 0;
}

/* The step table of one mode (D13): T[(i·2 + row)·(2 + s) + col], col 0, 1: x0, v0; col 2 + k:
 * the node value g_k of the forcing.  Exponential (the forcing the Lagrange polynomial through
 * the node values, the flow exact) when ω h ≤ REF_THETA, else the classical Radau IIA
 * collocation of the mode (its stage equations solved exactly: (I + 2σhA + ω²h²A²) V =
 * v0 1 − ω² h x0 A 1 + h A g, X = x0 1 + h A V).  Returns 1 for a stiff mode. */
static int mode_table(const reissner_reference *r, double h, const reissner_mode *m,
                      const double A[], const double L[], double *T, char *err,
                      reissner_status *st)
{
    const int S = r->ns, W = 2 + S;
    const double om = m->omega, sig = m->sigma;
    *st = REISSNER_OK;
    if (om * h <= REF_THETA) {
        for (int i = 0; i < S; i++) {
            double tau = r->c[i] * h, G[SNODES][2];
            reissner_resonator z;
            if ((*st = reissner_resonator_design(om, sig, tau, REISSNER_HOLD_ZOH, &z, err)))
                return 0;
            gamma_moments(om, sig, tau, z.phi, S - 1, G);
            for (int row = 0; row < 2; row++) {
                double *t = &T[(i * 2 + row) * W];
                t[0] = z.phi[2 * row];
                t[1] = z.phi[2 * row + 1];
                for (int k = 0; k < S; k++) {
                    double a = 0, hm = 1.0;
                    for (int q = 0; q < S; q++, hm *= h) a += L[k * S + q] * G[q][row] / hm;
                    t[2 + k] = a;
                }
            }
        }
        return 0;
    }
    double Smat[SNODES * SNODES], B[SNODES * (2 + SNODES)];
    for (int i = 0; i < S; i++)
        for (int j = 0; j < S; j++) {
            double a2 = 0;
            for (int q = 0; q < S; q++) a2 += A[i * S + q] * A[q * S + j];
            Smat[i * S + j] = (i == j) + 2.0 * sig * h * A[i * S + j] + om * om * h * h * a2;
        }
    for (int i = 0; i < S; i++) {
        double ra = 0;
        for (int q = 0; q < S; q++) ra += A[i * S + q];
        B[i * W + 0] = -om * om * h * ra; /* x0 */
        B[i * W + 1] = 1.0;               /* v0 */
        for (int k = 0; k < S; k++) B[i * W + 2 + k] = h * A[i * S + k];
    }
    if (small_solve(S, Smat, B, W)) {
        *st = rs_error(err, REISSNER_ENUM, "reference: singular stage matrix (omega %g, h %g)",
                       om, h);
        return 0;
    }
    for (int i = 0; i < S; i++) {
        double *tx = &T[(i * 2 + 0) * W], *tv = &T[(i * 2 + 1) * W];
        for (int q = 0; q < W; q++) {
            double a = 0;
            for (int k = 0; k < S; k++) a += A[i * S + k] * B[k * W + q];
            tv[q] = B[i * W + q];
            tx[q] = h * a + (q == 0);
        }
    }
    return 1;
}

/* Nodes, Butcher matrix and Lagrange basis of the stiff integrator, and every mode's table at
 * every refinement level (D13). */
static reissner_status stiff_plan(reissner_reference *r, char *err)
{
    const int S = r->ns = SNODES;
    r->nn = S * r->n;
    const double q6 = sqrt(6.0);
    r->c[0] = (4.0 - q6) / 10.0, r->c[1] = (4.0 + q6) / 10.0, r->c[2] = 1.0;
    const double A[SNODES * SNODES] = {
        (88.0 - 7.0 * q6) / 360.0,    (296.0 - 169.0 * q6) / 1800.0, (-2.0 + 3.0 * q6) / 225.0,
        (296.0 + 169.0 * q6) / 1800.0, (88.0 + 7.0 * q6) / 360.0,    (-2.0 - 3.0 * q6) / 225.0,
        (16.0 - q6) / 36.0,           (16.0 + q6) / 36.0,            1.0 / 9.0};
    /* Lagrange basis ℓ_k(u) = Σ_q L[k s + q] u^q through the nodes */
    double L[SNODES * SNODES];
    for (int k = 0; k < S; k++) {
        double p[SNODES + 1] = {1.0}, den = 1.0;
        int deg = 0;
        for (int m = 0; m < S; m++) {
            if (m == k) continue;
            for (int q = deg + 1; q > 0; q--) p[q] = p[q - 1] - r->c[m] * p[q];
            p[0] = -r->c[m] * p[0];
            deg++;
            den *= r->c[k] - r->c[m];
        }
        for (int q = 0; q < S; q++) L[k * S + q] = p[q] / den;
    }
    memcpy(r->Lc, L, sizeof L);
    /* the initial guess's weights: from the last REF_HIST steps' nodes (c_k − 1 for the last,
     * c_k − 2 for the one before, in units of the step) to the next step's c_i, through the most
     * recent REF_EXTP of them (the last step's nodes, then the one's before from its end back) */
    {
        const int H = REF_HIST * S;
        double t[REF_HIST * SNODES];
        int use[REF_HIST * SNODES];
        for (int m = 0; m < H; m++) {
            const int q = m / S, k = m % S;
            t[m] = r->c[k] - 1.0 - q;
            use[m] = q == 0 || q * S + (S - 1 - k) < REF_EXTP;
        }
        for (int i = 0; i < S; i++)
            for (int m = 0; m < H; m++) {
                double w = use[m];
                for (int l = 0; l < H && w != 0; l++)
                    if (l != m && use[l]) w *= (r->c[i] - t[l]) / (t[m] - t[l]);
                r->extw[i * H + m] = w;
            }
    }
    r->n_stiff = 0;
    const size_t per = (size_t)S * 2 * (2 + S);
    for (int l = 0; l < REF_LEVELS; l++)
        for (int j = 0; j < r->n; j++) {
            reissner_status st;
            int k = mode_table(r, ldexp(r->h, -l), &r->modal.modes[j], A, L,
                               &r->tab[((size_t)l * r->n + j) * per], err, &st);
            if (st) return st;
            if (l == 0) r->n_stiff += k;
        }
    r->hprev = r->h;
    return REISSNER_OK;
}

/* Every term of the weak integrand keeps the sin/cos parity of its component (twist = free, or no
 * torsion mode): its even extension is smooth and 2L-periodic, so the trapezoid rule of a uniform
 * grid converges geometrically (§6), its fields and projections by r2r transforms. */
static int parity_kept(const reissner_modal *mb)
{
    if (mb->beam.twist == REISSNER_TWIST_FREE) return 1;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].family == REISSNER_FAM_TORSION) return 0;
    return 1;
}

/* The plane every mode moves in: 2 when no mode has an a1, a2 or b3 component (the e1–e2 plane),
 * 1 when none has a1, a3 or b2 (e1–e3); 0 otherwise.  The model keeps a planar state planar (an
 * isotropic section), so the residual may use the planar operators there. */
static int planar(const reissner_modal *mb)
{
    int used[6] = {0};
    for (int j = 0; j < mb->n; j++)
        for (int c = 0; c < 6; c++) used[c] |= mb->modes[j].coef[c] != 0;
    if (used[0]) return 0;
    if (!used[1] && !used[5]) return 2;
    if (!used[2] && !used[4]) return 1;
    return 0;
}

static int gl_points(double P)
{
    int np = (int)ceil(RS_PI * P / 4.0 + 9.0 * cbrt(P));
    return np < 16 ? 16 : np;
}

/* N at a state by a Gauss–Legendre rule of np points (the rule's own rest residual subtracted);
 * the reference's grid is that rule on return. */
static reissner_status rule_nonlinear(reissner_reference *r, int np, const double *x,
                                      const double *xd, const double *xa, double F, double *Nout,
                                      double *lin, char *err)
{
    reissner_status st;
    rs_grid_free(&r->grid);
    if (r->uniform) {
        if ((st = rs_grid_init_uniform(&r->grid, &r->modal, np, err))) return st;
        r->np = np + 1;
        r->symw = NULL;
    } else {
        r->np = np;
        if ((st = rs_grid_init(&r->grid, &r->modal, np, NULL, NULL, err))) return st;
        r->symw = grid_symmetric(&r->grid) ? r->symbuf : NULL;
    }
    memset(r->r0, 0, (size_t)r->n * sizeof(double));
    residual(r, r->eta, r->etad, r->eta, 0.0, r->r0);
    nonlinear(r, x, xd, xa, F, Nout, lin);
    return REISSNER_OK;
}

/* The pointwise rule checked, not assumed (§6): the integrand of r_j is not a trigonometric
 * polynomial, so the rule is compared with one of twice the points at a test state, the static
 * deflection under twice the scene's force amplitude with the velocity and acceleration of a
 * free oscillation of that size (η_j = A p_j/ω_j², η̇_j = A p_j/ω_j, η̈_j = −A p_j: every mode
 * the load reaches, high ones overweighted against a strike's spectrum).  The rule grows by half
 * until N agrees with the doubled rule within REF_RULE_TOL of its size (weighted as the fixed
 * point) or within 1e-13 of the linear terms (their rounding floor), at most np_max points; the error is reported (reissner_reference_rule_error). */
#define REF_RULE_TOL 1e-9
#ifndef REF_RULE_P0
#define REF_RULE_P0 2.0 /* the first rule tried: P = 2 kmax */
#endif
static reissner_status size_rule(reissner_reference *r, int np_max, char *err)
{
    const int n = r->n;
    double A = 2.0 * fabs(r->scene.excite_amplitude);
    if (!(A > 0)) A = 1.0;
    double *x = r->nodeeta, *xd = r->nodeetad, *xa = r->nodeacc; /* 3n each: n used */
    double *Na = r->N, *Nb = r->Nnew;
    for (int j = 0; j < n; j++) {
        const reissner_mode *m = &r->modal.modes[j];
        double p = A * r->proj[j];
        x[j] = m->omega > 0 ? p / (m->omega * m->omega) : 0.0;
        xd[j] = m->omega > 0 ? p / m->omega : 0.0;
        xa[j] = m->omega > 0 ? -p : 0.0;
    }
    reissner_status st;
    int np = r->uniform ? r->grid.nint : r->np;
    double e = INFINITY;
    for (;;) {
        double lin;
        if ((st = rule_nonlinear(r, r->uniform ? rs_fft_size(2 * np) : 2 * np, x, xd, xa, A, Nb, &lin, err)) ||
            (st = rule_nonlinear(r, np, x, xd, xa, A, Na, &lin, err)))
            return st;
        double d = 0, sz = 0;
        for (int j = 0; j < n; j++) {
            d = fmax(d, r->wscale[j] * fabs(Na[j] - Nb[j]));
            sz = fmax(sz, r->wscale[j] * fabs(Nb[j]));
        }
        e = sz > 0 ? d / sz : 0.0;
        /* done when within the tolerance, or below the rounding floor of the linear terms (at
         * tiny amplitudes N is itself mostly that floor: the fixed point's own limit, D9) */
#ifdef REF_TRACE
        fprintf(stderr, "rule %d: e %.3g d/lin %.3g\n", np, e, d / lin);
#endif
        if (e <= REF_RULE_TOL || d <= 1e-13 * lin || np >= np_max) break;
        np = (int)ceil(1.5 * np);
        if (r->uniform) np = rs_fft_size(np);
        if (np > np_max) np = np_max;
    }
    r->rule_error = e;
    memset(r->N, 0, (size_t)r->nn * sizeof(double));
    memset(r->Nnew, 0, (size_t)r->nn * sizeof(double));
    return REISSNER_OK;
}

reissner_status reissner_reference_create(const reissner_scene *scene, reissner_reference **out,
                                          char *err)
{
    reissner_status st;
    if (!scene || !out) return rs_error(err, REISSNER_EINVAL, "reference: NULL argument");
    *out = NULL;
    reissner_reference *r = calloc(1, sizeof *r);
    if (!r) return rs_error(err, REISSNER_ENOMEM, "reference: out of memory");
    r->scene = *scene;
    r->rule_error = NAN;
    if ((st = reissner_scene_validate(&r->scene, err))) goto fail;
    const reissner_scene *s = &r->scene;
    if ((st = reissner_beam_init(&r->beam, &s->beam, err))) goto fail;
    int over = s->oversample > 0 ? s->oversample : s->order;
    r->fs = s->sample_rate * over;
    r->M = over;
    r->fs_out = s->sample_rate;
    double cutoff = reissner_scene_effective_cutoff(s);
    unsigned fam = reissner_input_families(s->load_type, s->excite_direction);
    reissner_modeset set;
    int cap = s->ref_cap > 0 ? s->ref_cap : REF_CAP_DEFAULT;
    if ((st = reissner_modeset_rule(&r->beam, fam, s->ref_order, cutoff, s->modes, cap,
                                    s->all_families, &set, err)))
        goto fail;
    if ((st = reissner_modal_build(&r->modal, &r->beam, &set, err))) goto fail;
    const int n = r->n = r->modal.n;
    int kmax = 0;
    for (int j = 0; j < n; j++) {
        r->modal.modes[j].dynamic = 1; /* the reference integrates every mode */
        if (r->modal.modes[j].k > kmax) kmax = r->modal.modes[j].k;
    }
    r->kmax = kmax;
    /* substeps: every mode must be either resolved (ω_j h ≤ 1) or damped within a step
     * (σ_j h ≥ 1).  A weakly damped mode with ω_j h near π resonates with the node sampling of
     * the nonlinear forcing and grows (measured: an undamped axial mode at ω h = 3.05); the
     * highest source frequency (order × cutoff) is resolved likewise. */
    if (s->ref_substeps > 0) r->substeps = s->ref_substeps;
    else if (s->ref_integrator == REISSNER_REF_STIFF) {
        /* the stiff integrator (D13): every mode of the audio band (up to the cutoff) is
         * integrated exactly, ω h ≤ REF_THETA; a step whose fixed point does not converge is
         * refined (stiff_advance) */
        double om = 2.0 * RS_PI * cutoff;
        r->substeps = (int)ceil(om / (r->fs * REF_THETA));
        if (r->substeps < 1) r->substeps = 1;
    } else {
        double om = 2.0 * RS_PI * s->ref_order * cutoff;
        int msub = 0;
        for (int mm = (int)ceil(om / r->fs); mm <= 4096 && !msub; mm++) {
            double hh = 1.0 / (r->fs * (mm > 0 ? mm : 1));
            int good = 1;
            for (int j = 0; j < n && good; j++) {
                const reissner_mode *md = &r->modal.modes[j];
                if (!(md->omega * hh <= 1.0 || md->sigma * hh >= 1.0)) good = 0;
            }
            if (good) msub = mm > 0 ? mm : 1;
        }
        r->substeps = msub ? msub : 4096;
    }
    r->h = 1.0 / (r->fs * r->substeps);
    r->ns = NODES;
    r->nn = NODES * n;

    /* quadrature: P = (order + 2) kmax, about πP/4 + 9 P^{1/3} Gauss–Legendre points (§6), for
     * the collocation integrator; the stiff one sizes its rule by a doubling check below, from
     * P = 2 kmax (the linear terms exactly) up to at most 4× the points of P = (order + 2) kmax */
    double P = (s->ref_order + 2.0) * (kmax > 0 ? kmax : 1);
    r->np = gl_points(P);
    const int np_max = 4 * r->np;
    if (s->ref_integrator == REISSNER_REF_STIFF) r->np = gl_points(REF_RULE_P0 * (kmax > 0 ? kmax : 1));
    r->uniform = s->ref_integrator == REISSNER_REF_STIFF && parity_kept(&r->modal);
    r->plane = s->ref_integrator == REISSNER_REF_STIFF ? planar(&r->modal) : 0;
    int fail = 0;
    /* work buffers: the check's doubled rule too (a uniform one of rs_fft_size(2 nint) + 1) */
    const size_t K1 = (size_t)kmax + 1, np = (size_t)rs_fft_size(2 * np_max) + 1;
    if (r->uniform) {
        if ((st = rs_grid_init_uniform(&r->grid, &r->modal, rs_fft_size(kmax + 1), err))) goto fail;
        r->np = r->grid.np;
    } else if ((st = rs_grid_init(&r->grid, &r->modal, r->np, NULL, NULL, err))) goto fail;
    if ((st = rs_grid_init_load(&r->lgrid, &r->modal, s->excite_position, s->excite_width, err)))
        goto fail;
    r->nl = r->lgrid.np;
    r->stepc = alloc0((size_t)n * 3 * 8, &fail);
    r->proj = alloc0((size_t)n, &fail);
    r->r0 = alloc0((size_t)n, &fail);
    r->eta = alloc0((size_t)n, &fail);
    r->etad = alloc0((size_t)n, &fail);
    r->bN0 = alloc0((size_t)n, &fail);
    r->bN1 = alloc0((size_t)n, &fail);
    r->N = alloc0((size_t)n * SNODES, &fail);
    r->Nnew = alloc0((size_t)n * SNODES, &fail);
    r->nodeeta = alloc0((size_t)n * SNODES, &fail);
    r->nodeetad = alloc0((size_t)n * SNODES, &fail);
    r->nodeacc = alloc0((size_t)n * SNODES, &fail);
    r->tab = alloc0((size_t)REF_LEVELS * n * SNODES * 2 * (2 + SNODES), &fail);
    r->save = alloc0((size_t)REF_LEVELS * n * (2 + REF_HIST * SNODES), &fail);
    r->Nprev = alloc0((size_t)n * REF_HIST * SNODES, &fail);
    r->symbuf = alloc0(10 * (np / 2 + 1), &fail);
    r->frame = alloc0(REISSNER_MAX_OUTPUTS, &fail);
    r->outphi = alloc0((size_t)(s->n_outputs > 0 ? s->n_outputs : 1) * n * 18, &fail);
    r->yout = alloc0(REISSNER_MAX_OUTPUTS, &fail);
    r->beta0 = alloc0((size_t)n, &fail);
    r->beta1 = alloc0((size_t)n, &fail);
    r->amp = alloc0(3 * 6 * K1, &fail);
    r->fld = alloc0(5 * 6 * np, &fail);
    r->fldl = alloc0(5 * 6 * (size_t)r->nl, &fail);
    r->PQ = alloc0(2 * 6 * (np > (size_t)r->nl ? np : (size_t)r->nl), &fail);
    r->Rk = alloc0(6 * K1, &fail);
    r->wscale = alloc0((size_t)n, &fail);
    r->aaF = alloc0((size_t)AA_MAX * SNODES * n, &fail);
    r->aaG = alloc0((size_t)AA_MAX * SNODES * n, &fail);
    r->aaf = alloc0((size_t)SNODES * n, &fail);
    r->aag = alloc0((size_t)SNODES * n, &fail);
    if (fail) {
        st = rs_error(err, REISSNER_ENOMEM, "reference: out of memory (%d modes, %d points)", n,
                      r->np);
        goto fail;
    }
    if (r->M > 1) {
        /* the synth's decimator (D10): same passband, attenuation and alignment (the frames of
         * output sample t are internal instants tM − M + 1 .. tM; output t is the one at tM) */
        double pass = fmin(cutoff, 0.45 * s->sample_rate);
        int nch = s->n_outputs > 0 ? s->n_outputs : 1;
        if ((st = reissner_decimator_create(r->M, nch, s->sample_rate, pass, 120.0, &r->dec, err)))
            goto fail;
        reissner_decimator_align(r->dec, 1);
    }
    /* the stiff integrator folds the symmetric Gauss grid (the collocation one stays as it was) */
    if (s->ref_integrator == REISSNER_REF_STIFF && !r->uniform && grid_symmetric(&r->grid)) r->symw = r->symbuf;
    memset(&r->unit_load, 0, sizeof r->unit_load);
    r->unit_load.follower = s->load_frame == REISSNER_LOAD_FOLLOWER;
    for (int i = 0; i < 3; i++) {
        if (s->load_type == REISSNER_LOAD_FORCE) r->unit_load.f[i] = s->excite_direction[i];
        else r->unit_load.tau[i] = s->excite_direction[i];
    }
    for (int o = 0; o < s->n_outputs; o++)
        for (int j = 0; j < n; j++) {
            double *ph = &r->outphi[((size_t)o * n + j) * 18];
            reissner_mode_eval(&r->modal, j, output_x(r, &s->outputs[o]), ph, ph + 6, ph + 12);
        }
    /* per-mode step coefficients and projections */
    for (int j = 0; j < n; j++) {
        const reissner_mode *m = &r->modal.modes[j];
        double wref = 2.0 * RS_PI * 100.0;
        r->wscale[j] = 1.0 / (m->omega * m->omega + wref * wref);
        r->proj[j] = reissner_mode_project_load(&r->modal, j, s->load_type, s->excite_direction,
                                                s->excite_position, s->excite_width);
        for (int t = 0; t < 3; t++) {
            double tau = (t < NODES ? gl_c[t] : 1.0) * r->h;
            reissner_resonator z, f;
            if ((st = reissner_resonator_design(m->omega, m->sigma, tau, REISSNER_HOLD_ZOH, &z,
                                                err)) ||
                (st = reissner_resonator_design(m->omega, m->sigma, tau, REISSNER_HOLD_FOH, &f,
                                                err)))
                goto fail;
            double *c = &r->stepc[((size_t)j * 3 + t) * 8];
            memcpy(c, z.phi, 4 * sizeof(double));
            c[4] = z.g0[0];
            c[5] = z.g0[1];
            c[6] = tau * f.g1[0];
            c[7] = tau * f.g1[1];
        }
    }
    if (s->ref_integrator == REISSNER_REF_STIFF &&
        ((st = stiff_plan(r, err)) || (st = size_rule(r, np_max, err))))
        goto fail;
    /* the rest residual (zero but for rounding of the prestress terms) */
    residual(r, r->eta, r->etad, r->eta, 0.0, r->r0);
    *out = r;
    return REISSNER_OK;
fail:
    reissner_reference_free(r);
    return st;
}

void reissner_reference_reset(reissner_reference *r)
{
    if (!r) return;
    size_t n = (size_t)r->n;
    memset(r->eta, 0, n * sizeof(double));
    memset(r->etad, 0, n * sizeof(double));
    memset(r->bN0, 0, n * sizeof(double));
    memset(r->bN1, 0, n * sizeof(double));
    memset(r->Nprev, 0, n * REF_HIST * SNODES * sizeof(double));
    r->nhist = 0;
    r->hprev = r->h;
    r->fprev = 0;
    r->fout_prev = 0;
    r->aa_slot = r->aa_have = 0;
    if (r->dec) {
        reissner_decimator_reset(r->dec);
        reissner_decimator_align(r->dec, 1);
    }
}

/* Accessors of a NULL reference give NULL, NaN or 0. */
const reissner_modal *reissner_reference_modal(const reissner_reference *r)
{
    return r ? &r->modal : NULL;
}
double reissner_reference_sample_rate(const reissner_reference *r) { return r ? r->fs_out : NAN; }
double reissner_reference_internal_rate(const reissner_reference *r) { return r ? r->fs : NAN; }
int reissner_reference_latency(const reissner_reference *r)
{
    return r && r->dec ? reissner_decimator_delay(r->dec) : 0;
}
int reissner_reference_substeps(const reissner_reference *r) { return r ? r->substeps : 0; }
int reissner_reference_n_points(const reissner_reference *r) { return r ? r->np : 0; }
double reissner_reference_rule_error(const reissner_reference *r) { return r ? r->rule_error : NAN; }
int reissner_reference_stiff_modes(const reissner_reference *r) { return r ? r->n_stiff : 0; }

void reissner_reference_get_state(const reissner_reference *r, double *eta, double *etadot)
{
    if (!r) return;
    if (eta) memcpy(eta, r->eta, (size_t)r->n * sizeof(double));
    if (etadot) memcpy(etadot, r->etad, (size_t)r->n * sizeof(double));
}

void reissner_reference_set_state(reissner_reference *r, const double *eta, const double *etadot)
{
    if (!r) return;
    if (eta) memcpy(r->eta, eta, (size_t)r->n * sizeof(double));
    if (etadot) memcpy(r->etad, etadot, (size_t)r->n * sizeof(double));
    memset(r->bN0, 0, (size_t)r->n * sizeof(double));
    memset(r->bN1, 0, (size_t)r->n * sizeof(double));
    memset(r->Nprev, 0, (size_t)r->n * REF_HIST * SNODES * sizeof(double));
    r->nhist = 0;
    r->aa_have = 0;
}

void reissner_reference_get_stats(const reissner_reference *r, reissner_reference_stats *st)
{
    if (r && st) *st = r->stats;
}

/* ---------------------------------------------------------------------------------------------
 * fields from modal amplitudes */

/* Fields (u, u′, u″, u̇, ü) on grid g from the modal vectors (xd, xa may be NULL). */
static void grid_fields(reissner_reference *r, const rs_grid *g, const double *x, const double *xd,
                        const double *xa, double *fld, unsigned long rows)
{
    const size_t K1 = (size_t)r->kmax + 1;
    double *a0 = r->amp, *a1 = r->amp + 6 * K1, *a2 = r->amp + 12 * K1;
    rs_grid_amp(g, &r->modal, x, a0);
    if (xd) rs_grid_amp(g, &r->modal, xd, a1);
    if (xa) rs_grid_amp(g, &r->modal, xa, a2);
    rs_grid_fields_rows(g, a0, xd ? a1 : NULL, xa ? a2 : NULL, fld, rows);
}
/* every field but u″, which the weak vectors do not read (it enters Ξ′ only) */
#define REF_ROWS_WEAK (RS_ROWS_FIELD(0) | RS_ROWS_FIELD(1) | RS_ROWS_FIELD(3) | RS_ROWS_FIELD(4))
#define REF_ROWS_ALL (REF_ROWS_WEAK | RS_ROWS_FIELD(2))

static void point_at(const double *fld, size_t np, size_t p, reissner_point *pt)
{
    for (int c = 0; c < 6; c++) {
        pt->u[c] = fld[(0 * 6 + c) * np + p];
        pt->du[c] = fld[(1 * 6 + c) * np + p];
        pt->ddu[c] = fld[(2 * 6 + c) * np + p];
        pt->ut[c] = fld[(3 * 6 + c) * np + p];
        pt->utt[c] = fld[(4 * 6 + c) * np + p];
    }
}

/* The main grid's fields and projection by its mirror symmetry (Gauss–Legendre points are
 * symmetric about L/2): trig(q_k (L − X)) = ±(−1)^k trig(q_k X) (+ for cos, − for sin), so each
 * row is the sum E + O of its even- and odd-k parts on the first half of the points and
 * ±(E − O) on the mirrored half; the projection likewise folds the integrand.  The same sums as
 * rs_grid_fields / rs_grid_project (fieldgrid.h) in half the operations. */
static int grid_symmetric(const rs_grid *g)
{
    for (int p = 0; p < g->np; p++)
        if (fabs(g->X[p] + g->X[g->np - 1 - p] - g->L) > 1e-13 * g->L ||
            g->w[p] != g->w[g->np - 1 - p])
            return 0;
    return 1;
}

static void sym_fields(reissner_reference *r, const double *a0, const double *a1,
                       const double *a2, double *fld)
{
    const rs_grid *g = &r->grid;
    const size_t np = (size_t)g->np, K1 = g->K1, hc = (np + 1) / 2, h2 = np / 2;
    double *acc = r->symw; /* 5 rows × {E, O} × hc */
    for (int c = 0; c < 6; c++) {
        double *rows[5];
        for (int f = 0; f < 5; f++) rows[f] = &fld[(size_t)(f * 6 + c) * np];
        if (!g->comp_used[c]) {
            for (int f = 0; f < 5; f++) memset(rows[f], 0, np * sizeof(double));
            continue;
        }
        const int isc = reissner_component_is_cos(g->twist, c);
        memset(acc, 0, 10 * hc * sizeof(double));
        for (size_t k = 0; k < K1; k++) {
            double b0 = a0[c * K1 + k], b1 = a1 ? a1[c * K1 + k] : 0, b2 = a2 ? a2[c * K1 + k] : 0;
            if (b0 == 0 && b1 == 0 && b2 == 0) continue;
            const double q = (double)k * RS_PI / g->L;
            const double *T = isc ? &g->C[k * np] : &g->S[k * np];
            const double *D = isc ? &g->S[k * np] : &g->C[k * np];
            const double dq = isc ? -q * b0 : q * b0, ddq = -q * q * b0;
            double *e = acc + (k & 1) * hc; /* row f's E or O: acc + (2f + parity) hc */
            double *u = e, *du = e + 2 * hc, *ddu = e + 4 * hc, *ut = e + 6 * hc,
                   *utt = e + 8 * hc;
            if (b0 != 0)
                for (size_t p = 0; p < hc; p++) {
                    u[p] += b0 * T[p];
                    du[p] += dq * D[p];
                    ddu[p] += ddq * T[p];
                }
            if (b1 != 0)
                for (size_t p = 0; p < hc; p++) ut[p] += b1 * T[p];
            if (b2 != 0)
                for (size_t p = 0; p < hc; p++) utt[p] += b2 * T[p];
        }
        for (int f = 0; f < 5; f++) {
            /* the row's trig: the basis for u, u″, u̇, ü; the other one for u′ */
            const int cosrow = (f == 1) ? !isc : isc;
            const double sg = cosrow ? 1.0 : -1.0;
            const double *E = acc + (size_t)(2 * f) * hc, *O = E + hc;
            double *d = rows[f];
            for (size_t p = 0; p < h2; p++) {
                d[p] = E[p] + O[p];
                d[np - 1 - p] = sg * (E[p] - O[p]);
            }
            if (hc > h2) d[h2] = E[h2] + O[h2];
        }
    }
}

static void sym_project(reissner_reference *r, const double *P, const double *Q, double *Rk)
{
    const rs_grid *g = &r->grid;
    const size_t np = (size_t)g->np, K1 = g->K1, hc = (np + 1) / 2, h2 = np / 2;
    double *fw = r->symw; /* P even/odd, Q even/odd folds: 4 × hc */
    memset(Rk, 0, 6 * K1 * sizeof(double));
    for (int c = 0; c < 6; c++) {
        if (!g->comp_used[c]) continue;
        const int isc = reissner_component_is_cos(g->twist, c);
        const double *Pc = &P[c * np], *Qc = &Q[c * np];
        int zp = 1, zq = 1;
        for (size_t p = 0; p < np && zp; p++) zp = Pc[p] == 0.0;
        for (size_t p = 0; p < np && zq; p++) zq = Qc[p] == 0.0;
        if (zp && zq) continue;
        const double sP = isc ? 1.0 : -1.0, sQ = -sP; /* P meets the basis, Q its derivative */
        double *PE = fw, *PO = fw + hc, *QE = fw + 2 * hc, *QO = fw + 3 * hc;
        for (size_t p = 0; p < h2; p++) {
            PE[p] = Pc[p] + sP * Pc[np - 1 - p];
            PO[p] = Pc[p] - sP * Pc[np - 1 - p];
            QE[p] = Qc[p] + sQ * Qc[np - 1 - p];
            QO[p] = Qc[p] - sQ * Qc[np - 1 - p];
        }
        if (hc > h2) PE[h2] = PO[h2] = Pc[h2], QE[h2] = QO[h2] = Qc[h2];
        for (size_t k = 0; k < K1; k++) {
            const double q = (double)k * RS_PI / g->L;
            const double *T = isc ? &g->C[k * np] : &g->S[k * np];
            const double *D = isc ? &g->S[k * np] : &g->C[k * np];
            const double *pp = (k & 1) ? PO : PE, *qq = (k & 1) ? QO : QE;
            double sp = 0, sq = 0;
            if (!zp)
                for (size_t p = 0; p < hc; p++) sp += T[p] * pp[p];
            if (!zq)
                for (size_t p = 0; p < hc; p++) sq += D[p] * qq[p];
            Rk[c * K1 + k] = sp + (isc ? -q : q) * sq;
        }
    }
}

/* The exact projected weak residual r_j (D5) for modal state (x, xd, xa) and input force F. */
static void residual(reissner_reference *r, const double *x, const double *xd, const double *xa,
                     double F, double *rj)
{
    const size_t np = (size_t)r->np, nl = (size_t)r->nl, K1 = (size_t)r->kmax + 1;
    if (r->symw) {
        double *a0 = r->amp, *a1 = r->amp + 6 * K1, *a2 = r->amp + 12 * K1;
        rs_grid_amp(&r->grid, &r->modal, x, a0);
        if (xd) rs_grid_amp(&r->grid, &r->modal, xd, a1);
        if (xa) rs_grid_amp(&r->grid, &r->modal, xa, a2);
        sym_fields(r, a0, xd ? a1 : NULL, xa ? a2 : NULL, r->fld);
    } else
        grid_fields(r, &r->grid, x, xd, xa, r->fld, REF_ROWS_WEAK);
    if (r->plane) { /* a planar state: the restricted operators, components (ca, b1, cb) */
        const int ca = r->plane == 2 ? 2 : 1, cb = r->plane == 2 ? 4 : 5;
        const double sa = r->plane == 2 ? 1.0 : -1.0; /* the e1–e3 plane turned onto e1–e2 */
        const double *f = r->fld;
        for (size_t p = 0; p < np; p++) {
            double u[4][3], P[3], Q[3];
            static const int fr[4] = {0, 1, 3, 4}; /* u, u′, u̇, ü */
            for (int q = 0; q < 4; q++) {
                u[q][0] = sa * f[(size_t)(fr[q] * 6 + ca) * np + p];
                u[q][1] = f[(size_t)(fr[q] * 6 + 3) * np + p];
                u[q][2] = f[(size_t)(fr[q] * 6 + cb) * np + p];
            }
            rs_exact_weak_vectors_planar(&r->beam, u[0], u[1], u[2], u[3], P, Q);
            const double w = r->grid.w[p];
            r->PQ[ca * np + p] = sa * w * P[0];
            r->PQ[3 * np + p] = w * P[1];
            r->PQ[cb * np + p] = w * P[2];
            r->PQ[(6 + ca) * np + p] = sa * w * Q[0];
            r->PQ[(6 + 3) * np + p] = w * Q[1];
            r->PQ[(6 + cb) * np + p] = w * Q[2];
        }
    } else
        for (size_t p = 0; p < np; p++) {
            reissner_point pt;
            double P[6], Q[6];
            point_at(r->fld, np, p, &pt);
            reissner_exact_weak_vectors(&r->beam, &pt, NULL, P, Q);
            for (int c = 0; c < 6; c++) {
                r->PQ[c * np + p] = r->grid.w[p] * P[c];
                r->PQ[(6 + c) * np + p] = r->grid.w[p] * Q[c];
            }
        }
    if (r->symw) sym_project(r, r->PQ, r->PQ + 6 * np, r->Rk);
    else rs_grid_project(&r->grid, r->PQ, r->PQ + 6 * np, r->Rk);
    /* the load, on its own nodes: −∫ η·W = −∫ φ·dexp_{-u}ᵀ W(u) */
    if (F != 0) {
        grid_fields(r, &r->lgrid, x, NULL, NULL, r->fldl, RS_ROWS_FIELD(0));
        double *V = r->PQ; /* 6 × nl, reused */
        for (size_t i = 0; i < nl; i++) {
            reissner_point pt;
            memset(&pt, 0, sizeof pt);
            for (int c = 0; c < 6; c++) pt.u[c] = r->fldl[c * nl + i];
            reissner_fields f;
            reissner_exact_fields(&r->beam, &pt, &r->unit_load, &f);
            double D[36];
            reissner_se3_dexp_neg(pt.u, D);
            for (int c = 0; c < 6; c++) {
                double a = 0;
                for (int k = 0; k < 6; k++) a += D[6 * k + c] * f.W[k];
                V[c * nl + i] = -a * F * r->lgrid.w[i];
            }
        }
        double *Rl = r->amp; /* 6 × K1, reused */
        rs_grid_project(&r->lgrid, V, NULL, Rl);
        for (size_t k = 0; k < 6 * K1; k++) r->Rk[k] += Rl[k];
    }
    rs_grid_modal(&r->grid, &r->modal, r->Rk, rj);
}

/* N_j = −(r_j − η̈_j − ω_j² η_j + p_j F): the nonlinear remainder; *lin gets a scale of the
 * linear terms (for the convergence test). */
static void nonlinear(reissner_reference *r, const double *x, const double *xd, const double *xa,
                      double F, double *Nout, double *lin)
{
    residual(r, x, xd, xa, F, Nout);
    for (int j = 0; j < r->n; j++) Nout[j] -= r->r0[j];
    double ls = 0;
    for (int j = 0; j < r->n; j++) {
        const reissner_mode *m = &r->modal.modes[j];
        double l = xa[j] + m->omega * m->omega * x[j] - r->proj[j] * F;
        Nout[j] = -(Nout[j] - l);
        double s = r->wscale[j] *
                   (fabs(xa[j]) + fabs(m->omega * m->omega * x[j]) + fabs(r->proj[j] * F));
        if (s > ls) ls = s;
    }
    *lin = ls;
}

/* State of mode j at target t (0, 1: nodes; 2: step end) given β0, β1. */
static inline void mode_state(const reissner_reference *r, int j, int t, double b0, double b1,
                              double *x, double *v)
{
    const double *c = &r->stepc[((size_t)j * 3 + t) * 8];
    double x0 = r->eta[j], v0 = r->etad[j];
    *x = c[0] * x0 + c[1] * v0 + c[4] * b0 + c[6] * b1;
    *v = c[2] * x0 + c[3] * v0 + c[5] * b0 + c[7] * b1;
}

/* Anderson acceleration (type II, memory AA_M) of the node fixed point N = g(N): with
 * f_k = g(x_k) − x_k in the weighted norm, γ = argmin ‖f_k − ΔF γ‖ (normal equations, m ≤ 6,
 * lightly regularised), x_{k+1} = g(x_k) − ΔG γ.  The plain iteration is not a contraction when
 * the stiff shear modes couple to bending through the nonlinear mass (normalised coupling
 * ~ |b|/R), while AA converges in a few iterations (measured). */
/* One fixed-point sweep's nonlinear forcing at the step's nodes (both integrators, D9, D13):
 * Nnew at node i from the node states, the input force Fa + Fs c_i h; *lmax the largest linear
 * term seen, *dmax and *nmax the largest weighted change and value (the convergence test). */
static void node_residual(reissner_reference *r, int nodes, const double *c, double Fa, double Fs,
                          double h, double *lmax, double *dmax, double *nmax)
{
    const int n = r->n;
    for (int i = 0; i < nodes; i++) {
        double lin;
        nonlinear(r, &r->nodeeta[i * n], &r->nodeetad[i * n], &r->nodeacc[i * n],
                  Fa + Fs * c[i] * h, &r->Nnew[i * n], &lin);
        if (lin > *lmax) *lmax = lin;
    }
    for (int k = 0; k < nodes * n; k++) {
        double w = r->wscale[k % n];
        double d = w * fabs(r->Nnew[k] - r->N[k]);
        if (d > *dmax) *dmax = d;
        if (w * fabs(r->Nnew[k]) > *nmax) *nmax = w * fabs(r->Nnew[k]);
    }
}

/* The mixing step both Anderson accelerations share (D9, D13): the Gram matrix A (m × m, row
 * stride ld, symmetric) regularised by 1e-12 of its trace, A γ = b solved by Cholesky, and
 * N = f − Σ_a γ_a G[idx[a]].  Returns 0 (N untouched) when A is not positive definite. */
static int anderson_mix(reissner_reference *r, double *A, int ld, const double *bvec, int m,
                        const int *idx, const double *f)
{
    const int nn = r->nn;
    double Lc[AA_MS * AA_MS], gam[AA_MS];
    double tr = 0;
    for (int a = 0; a < m; a++) tr += A[a * ld + a];
    for (int a = 0; a < m; a++) A[a * ld + a] += 1e-12 * tr + 1e-300;
    for (int a = 0; a < m; a++)
        for (int c = 0; c <= a; c++) {
            double sum = A[a * ld + c];
            for (int k = 0; k < c; k++) sum -= Lc[a * ld + k] * Lc[c * ld + k];
            if (a == c) {
                if (!(sum > 0)) return 0;
                Lc[a * ld + a] = sqrt(sum);
            } else Lc[a * ld + c] = sum / Lc[c * ld + c];
        }
    for (int a = 0; a < m; a++) {
        double sum = bvec[a];
        for (int k = 0; k < a; k++) sum -= Lc[a * ld + k] * gam[k];
        gam[a] = sum / Lc[a * ld + a];
    }
    for (int a = m - 1; a >= 0; a--) {
        double sum = gam[a];
        for (int k = a + 1; k < m; k++) sum -= Lc[k * ld + a] * gam[k];
        gam[a] = sum / Lc[a * ld + a];
    }
    for (int k = 0; k < nn; k++) {
        double x = f[k];
        for (int a = 0; a < m; a++) x -= r->aaG[(size_t)idx[a] * nn + k] * gam[a];
        r->N[k] = x;
    }
    return 1;
}

static void anderson_update(reissner_reference *r, int it)
{
    const int nn = r->nn;
    double *f = r->Nnew; /* becomes f_k below, g_k kept in aag after */
    int m = it < AA_M ? it : AA_M;
    int slot = it % AA_M;
    /* f_k = w (g − x) ; store differences */
    for (int k = 0; k < nn; k++) {
        double w = r->wscale[k % r->n];
        double fk = w * (f[k] - r->N[k]), gk = f[k];
        if (it > 0) {
            r->aaF[(size_t)slot * nn + k] = fk - r->aaf[k];
            r->aaG[(size_t)slot * nn + k] = gk - r->aag[k];
        }
        r->aaf[k] = fk;
        r->aag[k] = gk;
    }
    if (it == 0) {
        memcpy(r->N, f, (size_t)nn * sizeof(double));
        return;
    }
    /* slots holding valid differences: the last m written (it-m+1 .. it) mod AA_M */
    double A[AA_M * AA_M], bvec[AA_M];
    int idx[AA_M];
    for (int a = 0; a < m; a++) idx[a] = (it - a) % AA_M;
    for (int a = 0; a < m; a++) {
        const double *Fa = &r->aaF[(size_t)idx[a] * nn];
        double sb = 0;
        for (int k = 0; k < nn; k++) sb += Fa[k] * r->aaf[k];
        bvec[a] = sb;
        for (int c = 0; c <= a; c++) {
            const double *Fc = &r->aaF[(size_t)idx[c] * nn];
            double sa = 0;
            for (int k = 0; k < nn; k++) sa += Fa[k] * Fc[k];
            A[a * AA_M + c] = A[c * AA_M + a] = sa;
        }
    }
    if (!anderson_mix(r, A, AA_M, bvec, m, idx, f)) memcpy(r->N, f, (size_t)nn * sizeof(double));
}

/* One internal step; input force linear over the step: F(τ) = Fa + Fs τ. */
static int ref_step(reissner_reference *r, double Fa, double Fs)
{
    const int n = r->n;
    const double h = r->h;
    /* initial guess: the previous step's N polynomial, extrapolated */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < NODES; i++) r->N[i * n + j] = r->bN0[j] + r->bN1[j] * (h + gl_c[i] * h);
    int it, ok = 0;
    double resid = 0, dprev = INFINITY;
    for (it = 0; it < FP_MAXIT; it++) {
        double dmax = 0, nmax = 0, lmax = 0;
        for (int j = 0; j < n; j++) {
            const reissner_mode *m = &r->modal.modes[j];
            double b1N = (r->N[n + j] - r->N[j]) / ((gl_c[1] - gl_c[0]) * h);
            double b0N = r->N[j] - b1N * gl_c[0] * h;
            r->beta0[j] = r->proj[j] * Fa + b0N;
            r->beta1[j] = r->proj[j] * Fs + b1N;
            for (int i = 0; i < NODES; i++) {
                double xx, vv;
                mode_state(r, j, i, r->beta0[j], r->beta1[j], &xx, &vv);
                double g = r->beta0[j] + r->beta1[j] * gl_c[i] * h;
                r->nodeeta[i * n + j] = xx;
                r->nodeetad[i * n + j] = vv;
                r->nodeacc[i * n + j] = g - 2.0 * m->sigma * vv - m->omega * m->omega * xx;
            }
        }
        node_residual(r, NODES, gl_c, Fa, Fs, h, &lmax, &dmax, &nmax);
        resid = dmax;
#ifdef REF_TRACE
        fprintf(stderr, "step %lu it %d dmax/nmax %.3e dmax/lmax %.3e\n", r->stats.steps, it,
                dmax / nmax, dmax / lmax);
#endif
        if (!isfinite(dmax)) break;
        /* converged: changes below 1e-12 of N or of the linear terms (an error of N that size
         * moves the outputs by ~1e-12 relative); or stagnating (no halving) at the rounding
         * floor of N, which the cancellation of the large shear-stiffness terms sets at
         * 1e-16..1e-12 of the linear terms (measured; relatively larger at small amplitude) */
        if (dmax <= 1e-12 * (nmax + lmax) ||
            (it >= 2 && dmax > 0.5 * dprev && dmax <= 1e-6 * nmax + 1e-10 * lmax)) {
            memcpy(r->N, r->Nnew, (size_t)(NODES * n) * sizeof(double));
            ok = 1;
            break;
        }
        dprev = dmax;
        anderson_update(r, it);
    }
    r->stats.steps++;
    r->stats.iterations += (unsigned long)(it + 1);
    if (resid > r->stats.max_residual) r->stats.max_residual = resid;
    /* advance with the converged (or last) polynomial */
    for (int j = 0; j < n; j++) {
        double b1N = (r->N[n + j] - r->N[j]) / ((gl_c[1] - gl_c[0]) * h);
        double b0N = r->N[j] - b1N * gl_c[0] * h;
        double b0 = r->proj[j] * Fa + b0N, b1 = r->proj[j] * Fs + b1N, xx, vv;
        mode_state(r, j, 2, b0, b1, &xx, &vv);
        r->eta[j] = xx;
        r->etad[j] = vv;
        /* N polynomial re-based at the new step start, for the next guess */
        r->bN0[j] = b0N + b1N * h;
        r->bN1[j] = b1N;
        r->beta0[j] = b0 + b1 * h; /* forcing at the step end, for the outputs */
    }
    if (!ok) r->stats.failures++;

    return ok;
}

/* The stiff integrator's Anderson update (D13): as anderson_update, but the history of
 * differences (ΔF, ΔG) is carried from step to step (the fixed point's slow directions change
 * little between neighbouring steps), so that the first update of a step already uses them; a
 * new difference is formed only between two iterates of the same step.  Slots: a ring of AA_MS
 * written at r->aa_slot, r->aa_have of them valid; reset with the state. */
static void anderson_carry(reissner_reference *r, int first)
{
    const int nn = r->nn;
    double *f = r->Nnew;
    if (!first) {
        const int slot = r->aa_slot;
        for (int k = 0; k < nn; k++) {
            double w = r->wscale[k % r->n];
            r->aaF[(size_t)slot * nn + k] = w * (f[k] - r->N[k]) - r->aaf[k];
            r->aaG[(size_t)slot * nn + k] = f[k] - r->aag[k];
        }
        r->aa_slot = (slot + 1) % AA_MS;
        if (r->aa_have < AA_MS) r->aa_have++;
        /* the new slot's row of the Gram matrix, against the slots still valid */
        const double *Fs = &r->aaF[(size_t)slot * nn];
        for (int a = 0; a < r->aa_have; a++) {
            const int c = (slot - a + AA_MS) % AA_MS;
            const double *Fc = &r->aaF[(size_t)c * nn];
            double sa = 0;
            for (int k = 0; k < nn; k++) sa += Fs[k] * Fc[k];
            r->aa_gram[slot * AA_MS + c] = r->aa_gram[c * AA_MS + slot] = sa;
        }
    }
    for (int k = 0; k < nn; k++) {
        r->aaf[k] = r->wscale[k % r->n] * (f[k] - r->N[k]);
        r->aag[k] = f[k];
    }
    const int m = r->aa_have;
    if (m == 0) {
        memcpy(r->N, f, (size_t)nn * sizeof(double));
        return;
    }
    double A[AA_MS * AA_MS], bvec[AA_MS];
    int idx[AA_MS];
    for (int a = 0; a < m; a++) idx[a] = (r->aa_slot - 1 - a + 2 * AA_MS) % AA_MS;
    for (int a = 0; a < m; a++) {
        const double *Fa = &r->aaF[(size_t)idx[a] * nn];
        double sb = 0;
        for (int k = 0; k < nn; k++) sb += Fa[k] * r->aaf[k];
        bvec[a] = sb;
        for (int c = 0; c <= a; c++)
            A[a * AA_MS + c] = A[c * AA_MS + a] = r->aa_gram[idx[a] * AA_MS + idx[c]];
    }
    if (!anderson_mix(r, A, AA_MS, bvec, m, idx, f)) {
        memcpy(r->N, f, (size_t)nn * sizeof(double));
        r->aa_have = 0; /* a degenerate history: start it again */
    }
}

/* One internal step of the stiff integrator (D13); input force linear over the step,
 * F(τ) = Fa + Fs τ.  Every mode's node states are linear in its start state and the node values
 * g_k = p_j F(c_k h) + N_j(c_k h) of its forcing (the table of mode_table); the node values of N
 * are the fixed point, solved as for D9. */
static int stiff_step(reissner_reference *r, int level, double Fa, double Fs, int maxit)
{
    const int n = r->n, S = SNODES, W = 2 + S;
    const double h = ldexp(r->h, -level);
    const size_t per = (size_t)S * 2 * W;
    const double *tab = &r->tab[(size_t)level * n * per];
    /* initial guess: after REF_HIST steps of this length, the node values of N extrapolated by
     * the polynomial through the last REF_EXTP of theirs (extw); else the previous step's, by
     * their Lagrange polynomial (rescaled when the previous step had another length: then the
     * carried Anderson history, which belongs to that length, is dropped too) */
    if (h != r->hprev) r->aa_have = 0;
    double ext[SNODES * REF_HIST * SNODES];
    int K = REF_HIST * S;
    if (r->nhist >= REF_HIST && h == r->hprev)
        memcpy(ext, r->extw, sizeof ext);
    else {
        K = S;
        for (int i = 0; i < S; i++)
            for (int k = 0; k < S; k++) {
                double u = 1.0 + r->c[i] * h / r->hprev, v = 0, um = 1.0;
                for (int q = 0; q < S; q++, um *= u) v += r->Lc[k * S + q] * um;
                ext[i * S + k] = v;
            }
    }
    for (int i = 0; i < S; i++)
        for (int j = 0; j < n; j++) {
            double v = 0;
            for (int k = 0; k < K; k++) v += ext[i * K + k] * r->Nprev[k * n + j];
            r->N[i * n + j] = v;
        }
    int it, ok = 0;
    double resid = 0, dprev = INFINITY;
    for (it = 0; it < maxit; it++) {
        double dmax = 0, nmax = 0, lmax = 0;
        for (int j = 0; j < n; j++) {
            const reissner_mode *m = &r->modal.modes[j];
            const double *T = &tab[(size_t)j * per];
            double g[SNODES];
            for (int k = 0; k < S; k++) g[k] = r->proj[j] * (Fa + Fs * r->c[k] * h) + r->N[k * n + j];
            for (int i = 0; i < S; i++) {
                const double *tx = &T[(i * 2) * W], *tv = &T[(i * 2 + 1) * W];
                double xx = tx[0] * r->eta[j] + tx[1] * r->etad[j];
                double vv = tv[0] * r->eta[j] + tv[1] * r->etad[j];
                for (int k = 0; k < S; k++) xx += tx[2 + k] * g[k], vv += tv[2 + k] * g[k];
                r->nodeeta[i * n + j] = xx;
                r->nodeetad[i * n + j] = vv;
                r->nodeacc[i * n + j] = g[i] - 2.0 * m->sigma * vv - m->omega * m->omega * xx;
            }
        }
        node_residual(r, S, r->c, Fa, Fs, h, &lmax, &dmax, &nmax);
        resid = dmax;
#ifdef REF_TRACE
        {
            int kb = 0;
            for (int k = 0; k < S * n; k++)
                if (r->wscale[k % n] * fabs(r->Nnew[k] - r->N[k]) >=
                    r->wscale[kb % n] * fabs(r->Nnew[kb] - r->N[kb]))
                    kb = k;
            const reissner_mode *mb = &r->modal.modes[kb % n];
            fprintf(stderr, "stiff step %lu it %d dmax/(nmax+lmax) %.3e nmax/lmax %.3e worst: node %d fam %d br %d k %d wh %.2f\n",
                    r->stats.steps, it, dmax / (nmax + lmax), nmax / lmax, kb / n, mb->family,
                    mb->branch, mb->k, mb->omega * h);
        }
#endif
        if (!isfinite(dmax)) break;
        /* the convergence test of D9 */
        if (dmax <= r->scene.ref_tolerance * (nmax + lmax) ||
            (it >= 2 && dmax > 0.5 * dprev && dmax <= 1e-6 * nmax + 1e-10 * lmax)) {
            memcpy(r->N, r->Nnew, (size_t)(S * n) * sizeof(double));
            ok = 1;
            break;
        }
        dprev = dmax;
        anderson_carry(r, it == 0);
    }
    r->stats.steps++;
    r->stats.iterations += (unsigned long)(it + 1);
    /* a step about to be redone shorter does not count for the residual */
    if ((ok || maxit == FP_MAXIT) && resid > r->stats.max_residual) r->stats.max_residual = resid;
    /* advance with the converged (or last) node values: the last node is the step's end */
    for (int j = 0; j < n; j++) {
        const double *T = &tab[(size_t)j * per];
        const double *tx = &T[((S - 1) * 2) * W], *tv = &T[((S - 1) * 2 + 1) * W];
        double g[SNODES];
        for (int k = 0; k < S; k++) g[k] = r->proj[j] * (Fa + Fs * r->c[k] * h) + r->N[k * n + j];
        double xx = tx[0] * r->eta[j] + tx[1] * r->etad[j];
        double vv = tv[0] * r->eta[j] + tv[1] * r->etad[j];
        for (int k = 0; k < S; k++) xx += tx[2 + k] * g[k], vv += tv[2 + k] * g[k];
        r->eta[j] = xx;
        r->etad[j] = vv;
        r->beta0[j] = g[S - 1]; /* forcing at the step end, for the outputs */
        for (int k = REF_HIST * S - 1; k >= S; k--) r->Nprev[k * n + j] = r->Nprev[(k - S) * n + j];
        for (int k = 0; k < S; k++) r->Nprev[k * n + j] = r->N[k * n + j];
    }
    r->nhist = h == r->hprev ? (r->nhist < REF_HIST ? r->nhist + 1 : REF_HIST) : 1;
    r->hprev = h;
    return ok;
}

/* Advance by h/2^level from the current state (F(τ) = Fa + Fs τ): one step, or, when its fixed
 * point does not converge, the same interval again as two steps of half the length (D13). */
static int stiff_advance(reissner_reference *r, int level, double Fa, double Fs)
{
    const int n = r->n, S = r->ns, fine = level + 1 >= REF_LEVELS;
    double *sv = &r->save[(size_t)level * n * (2 + REF_HIST * S)];
    const double hp = r->hprev;
    const int nh = r->nhist;
    memcpy(sv, r->eta, (size_t)n * sizeof(double));
    memcpy(sv + n, r->etad, (size_t)n * sizeof(double));
    memcpy(sv + 2 * n, r->Nprev, (size_t)(REF_HIST * S * n) * sizeof(double));
    if (stiff_step(r, level, Fa, Fs, fine ? FP_MAXIT : FP_COARSE)) return 1;
    if (fine) {
        r->stats.failures++; /* kept, and counted: an unconverged step */
        return 0;
    }
    memcpy(r->eta, sv, (size_t)n * sizeof(double));
    memcpy(r->etad, sv + n, (size_t)n * sizeof(double));
    memcpy(r->Nprev, sv + 2 * n, (size_t)(REF_HIST * S * n) * sizeof(double));
    r->hprev = hp;
    r->nhist = nh;
    r->aa_have = 0;
    r->stats.refined++;
    const double hh = ldexp(r->h, -level - 1);
    int ok = stiff_advance(r, level + 1, Fa, Fs);
    return stiff_advance(r, level + 1, Fa + Fs * hh, Fs) && ok;
}

/* Fields (u, u′, u″, u̇, ü) at output o's point from the modal state, by the modes' values there
 * (outphi: φ, φ′, φ″ of every mode, tabulated at plan time). */
static void state_point(const reissner_reference *r, int o, const double *acc, reissner_point *pt)
{
    memset(pt, 0, sizeof *pt);
    const double *ph = &r->outphi[(size_t)o * r->n * 18];
    for (int j = 0; j < r->n; j++, ph += 18) {
        const double *phi = ph, *dphi = ph + 6, *ddphi = ph + 12;
        for (int c = 0; c < 6; c++) {
            pt->u[c] += r->eta[j] * phi[c];
            pt->du[c] += r->eta[j] * dphi[c];
            pt->ddu[c] += r->eta[j] * ddphi[c];
            pt->ut[c] += r->etad[j] * phi[c];
            if (acc) pt->utt[c] += acc[j] * phi[c];
        }
    }
}

static double output_value(const reissner_reference *r, int o, const double *acc)
{
    reissner_point pt;
    state_point(r, o, acc, &pt);
    return rs_output_exact(&r->beam, &r->scene.outputs[o], output_x(r, &r->scene.outputs[o]), &pt);
}

/* One internal sample: advance to the next internal instant with the input's value f there (the
 * hold of the scene over the interval), and write the exact outputs at that instant into frame.
 * 1 if every step converged and everything stayed finite; a non-finite state resets to rest. */
static int internal_sample(reissner_reference *r, double f, double *frame, int *nonfinite)
{
    const int m = r->substeps;
    const double hs = 1.0 / r->fs;
    double *acc = r->nodeacc; /* reuse: accelerations at the sample instant */
    int ok = 1;
    /* input over [t_{n−1}, t_n]: ZOH holds F[n−1]; FOH is linear F[n−1] → F[n] */
    double f0 = r->fprev, slope = 0;
    if (r->scene.excite_hold == REISSNER_HOLD_FOH) slope = (f - f0) / hs;
    for (int k = 0; k < m; k++)
        if (!(r->ns == SNODES ? stiff_advance(r, 0, f0 + slope * k * r->h, slope)
                              : ref_step(r, f0 + slope * k * r->h, slope)))
            ok = 0;
    r->fprev = f;
    /* outputs at t_n: η̈ from the collocation forcing at the step end, with the input's right
     * limit F[n] (for ZOH the force jumps to F[n] at t_n) */
    for (int j = 0; j < r->n; j++) {
        const reissner_mode *md = &r->modal.modes[j];
        double g = r->beta0[j] + r->proj[j] * (f - (f0 + slope * hs));
        acc[j] = g - 2.0 * md->sigma * r->etad[j] - md->omega * md->omega * r->eta[j];
    }
    double chk = 0;
    for (int o = 0; o < r->scene.n_outputs; o++) {
        frame[o] = output_value(r, o, acc);
        chk += frame[o] - frame[o]; /* NaN for a non-finite output */
    }
    for (int j = 0; j < r->n; j++) chk += r->eta[j] + r->etad[j];
    *nonfinite = !isfinite(chk);
    return ok && !*nonfinite;
}

/* Back to rest after a non-finite value, the decimator's history included. */
static void nonfinite_reset(reissner_reference *r)
{
    reissner_reference_reset(r);
    r->stats.resets++;
}

reissner_status reissner_reference_process(reissner_reference *r, const double *in,
                                           double *const *out, size_t n)
{
    if (!r || (!out && n > 0)) return REISSNER_EINVAL;
    reissner_status st = REISSNER_OK;
    const int M = r->M, no = r->scene.n_outputs;
    const int foh = r->scene.excite_hold == REISSNER_HOLD_FOH;
    for (size_t t = 0; t < n; t++) {
        double f = in ? in[t] : 0.0;
        if (!isfinite(f)) { /* as the synth: back to rest, report (the sample is taken as 0) */
            nonfinite_reset(r);
            f = 0;
            st = REISSNER_ENUM;
        }
        /* the output interval [t − 1, t] is M internal samples; the input at internal instant
         * t − 1 + sub/M: FOH linear from the previous output sample, ZOH held, with the new
         * sample's value only at the interval's end (its right limit, as the synth's runtime) */
        const double fa = r->fout_prev;
        int bad = 0;
        for (int sub = 1; sub <= M; sub++) {
            double fi = foh ? fa + (f - fa) * sub / M : (sub < M ? fa : f), *fr = r->frame;
            int nf;
            if (!internal_sample(r, fi, fr, &nf)) st = REISSNER_ENUM;
            if (nf) {
                nonfinite_reset(r);
                bad = 1;
                break;
            }
            if (M == 1) {
                for (int o = 0; o < no; o++) out[o][t] = fr[o];
            } else if (reissner_decimator_push(r->dec, fr, r->yout)) {
                for (int o = 0; o < no; o++) out[o][t] = r->yout[o];
            }
        }
        if (bad)
            for (int o = 0; o < no; o++) out[o][t] = 0;
        r->fout_prev = bad ? 0.0 : f;
    }
    return st;
}

double reissner_reference_energy(const reissner_reference *r)
{
    if (!r) return NAN;
    reissner_reference *rw = (reissner_reference *)r; /* work buffers only */
    const size_t np = (size_t)r->np;
    grid_fields(rw, &r->grid, r->eta, r->etad, NULL, rw->fld, REF_ROWS_ALL);
    double e = 0;
    for (size_t p = 0; p < np; p++) {
        reissner_point pt;
        point_at(r->fld, np, p, &pt);
        e += r->grid.w[p] * reissner_exact_energy_density(&r->beam, &pt);
    }
    return e - 0.5 * r->beam.Sigma[3] * pow(r->beam.lambda - 1.0, 2) * r->beam.L;
}

void reissner_reference_angular_momentum(const reissner_reference *r, double Lw[3])
{
    if (!r || !Lw) {
        if (Lw) Lw[0] = Lw[1] = Lw[2] = NAN;
        return;
    }
    reissner_reference *rw = (reissner_reference *)r;
    const size_t np = (size_t)r->np;
    const reissner_beam *b = &r->beam;
    grid_fields(rw, &r->grid, r->eta, r->etad, NULL, rw->fld, REF_ROWS_ALL);
    Lw[0] = Lw[1] = Lw[2] = 0;
    for (size_t p = 0; p < np; p++) {
        reissner_point pt;
        point_at(r->fld, np, p, &pt);
        memset(pt.utt, 0, sizeof pt.utt);
        reissner_fields f;
        reissner_exact_fields(b, &pt, NULL, &f);
        double x[3], R[9], v[3], s[3];
        reissner_exact_centroid(b, r->grid.X[p], pt.u, x, R);
        for (int i = 0; i < 3; i++) {
            v[i] = b->J[3] * (R[3 * i] * f.T[3] + R[3 * i + 1] * f.T[4] + R[3 * i + 2] * f.T[5]);
            s[i] = R[3 * i] * b->J[0] * f.T[0] + R[3 * i + 1] * b->J[1] * f.T[1] +
                   R[3 * i + 2] * b->J[2] * f.T[2];
        }
        double c[3] = {x[1] * v[2] - x[2] * v[1], x[2] * v[0] - x[0] * v[2],
                       x[0] * v[1] - x[1] * v[0]};
        for (int i = 0; i < 3; i++) Lw[i] += r->grid.w[p] * (c[i] + s[i]);
    }
}

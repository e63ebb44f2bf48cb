/* libreissner — internal: modal fields on a set of points (quadrature nodes, load nodes, output
 * points), shared by the reference solver and the Volterra runtime.
 *
 *   u_c(X_p) = Σ_j η_j coef_{j,c} trig_c(q_j X_p),  trig_c = sin or cos (modal.h),
 * evaluated through per-component, per-wavenumber amplitudes A_c[k] = Σ_{j: k_j = k} η_j coef_{j,c}
 * and tables of sin(q_k X_p), cos(q_k X_p); the projection r_j = Σ_p (φ_j·P_p + φ_j′·Q_p) is the
 * transpose (weights folded into P and Q by the caller). */
#ifndef REISSNER_FIELDGRID_H
#define REISSNER_FIELDGRID_H
#include <fftw3.h>
#include "reissner/modal.h"

typedef struct {
    int kmax, np;
    size_t K1;                 /* kmax + 1 */
    reissner_twist twist;
    double L;
    double *X, *w;             /* points and weights (w may be all zero for output points) */
    double *S, *C;             /* K1 × np: sin(q_k X_p), cos(q_k X_p) */
    int comp_used[6];          /* components some mode uses */
    /* the basis as a sparse list, ordered by mode: entry e is mode ej[e], index eidx[e] =
     * c·K1 + k of its component c at wavenumber k, coefficient ecoef[e] */
    int ne, *ej, *eidx;
    double *ecoef;
    /* uniform grid (rs_grid_init_uniform): fields and projections by FFTW r2r transforms */
    int nint;                  /* intervals (0: not uniform); np = nint + 1 points X_i = i L/nint */
    int direct_max;            /* rows of at most this many wavenumbers take table sums */
    /* DCT-I (nint + 1 points) and DST-I (nint − 1 points) by one real DFT (R2HC) of nint points
     * with FFTPACK's pre- and post-processing (FFTW's redft00e-r2hc, done here): FFTW's own
     * REDFT00/RODFT00 plans allocate a buffer inside every execute, the out-of-place R2HC of
     * every 2^a 3^b 5^c 7^d length does not (tests/noalloc.c) */
    fftw_plan rfft;            /* R2HC of nint points (the DCT-I/DST-I by FFTPACK's trick) */
    double *tin, *tout;        /* nint + 1 each (fftw_malloc) */
    double *tx, *tr;           /* nint each: the folded sequence and its half-complex DFT */
    double *tws, *twc;         /* nint each: 2 sin(πj/nint), cos(πj/nint) */
} rs_grid;

/* Points: Gauss–Legendre with np nodes on [0, L] (X = NULL), or the given nodes and weights. */
reissner_status rs_grid_init(rs_grid *g, const reissner_modal *mb, int np, const double *X,
                             const double *w, char *err);
void rs_grid_free(rs_grid *g);

/* Move the points to X (np entries; may be g->X itself), weights unchanged: the trig tables are
 * recomputed in place (no allocation). */
void rs_grid_set_points(rs_grid *g, const double *X);

/* The uniform grid X_i = i L/nint, i = 0..nint, trapezoid weights (L/nint, halved at the ends),
 * with FFTW r2r plans (MATH §6 strategy b): fields by DCT-I (cos series) and DST-I (sin series,
 * zero at the ends), projections by their transposes.  The trapezoid rule integrates
 * cos(pπX/L) exactly for p < 2·nint (p not a nonzero multiple of 2 nint), so it is exact for an
 * integrand that is a cosine series of degree P < 2·nint: every product term keeps the sin/cos
 * parity, which holds for twist = free and whenever the torsion family is absent.  Requires
 * kmax < nint.  FFTW planning is serialised by the library-wide lock (reissner_fftw_lock);
 * FFTW_ESTIMATE plans: the same arithmetic in every process.  Executing the plan allocates
 * nothing. */
reissner_status rs_grid_init_uniform(rs_grid *g, const reissner_modal *mb, int nint, char *err);
/* The smallest 2^a 3^b 5^c 7^d ≥ n (FFTW's fast sizes). */
int rs_fft_size(int n);

/* The load's nodes: one node of weight 1 at the excitation point (a point load), or
 * Gauss–Legendre on the raised-cosine window's support with the window folded into the weights
 * (32 + 2·kmax·width nodes). */
reissner_status rs_grid_init_load(rs_grid *g, const reissner_modal *mb, double position,
                                  double width, char *err);

/* Amplitudes (6 × K1) of a modal vector x (n entries) into amp. */
void rs_grid_amp(const rs_grid *g, const reissner_modal *mb, const double *x, double *amp);

/* Fields at the points from the amplitudes of η (a0), η̇ (a1, may be NULL) and η̈ (a2, may be
 * NULL): fld[f][c][p], f = 0 u, 1 u′, 2 u″, 3 u̇, 4 ü (5 × 6 × np). */
void rs_grid_fields(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                    double *fld);
/* The same for a subset of the five fields: bit f of `want` selects field f (RS_F_ALL = 31);
 * the others are left as they are (zero them once if they are read). */
#define RS_F_U 1
#define RS_F_DU 2
#define RS_F_DDU 4
#define RS_F_UT 8
#define RS_F_UTT 16
#define RS_F_ALL 31
void rs_grid_fields_some(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                         double *fld, int want);
/* The same for a set of rows: bit f·6 + c of `rows` selects field f of component c (others are
 * left as they are).  Rows of components no mode uses are zeroed. */
#define RS_ROW(f, c) (1ul << ((f) * 6 + (c)))
#define RS_ROWS_FIELD(f) (0x3Ful << ((f) * 6))
void rs_grid_fields_rows(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                         double *fld, unsigned long rows);

/* Projection: Rk[c][k] = Σ_p trig_c(k, p) P[c][p] + ∂X trig_c(k, p) Q[c][p]  (Q may be NULL).
 * Components whose P and Q vanish at every point are skipped (parity zeros cost nothing). */
void rs_grid_project(const rs_grid *g, const double *P, const double *Q, double *Rk);
/* The same with live[r] (r < 12: P rows 0..5, Q rows 6..11) saying which rows may be nonzero: the
 * others are taken as 0 without being read (the rows rs_wpoly_eval_some leaves); live NULL: all. */
void rs_grid_project_some(const rs_grid *g, const double *P, const double *Q, const int *live,
                          double *Rk);

/* r_j = Σ_c coef_{j,c} Rk[c][k_j] for every mode. */
void rs_grid_modal(const rs_grid *g, const reissner_modal *mb, const double *Rk, double *r);
#endif

/* libreissner — internal: modal fields on point sets (fieldgrid.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fieldgrid.h"
#include "internal.h"

reissner_status rs_grid_init(rs_grid *g, const reissner_modal *mb, int np, const double *X,
                             const double *w, char *err)
{
    memset(g, 0, sizeof *g);
    int kmax = 0;
    for (int j = 0; j < mb->n; j++) {
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
        for (int c = 0; c < 6; c++)
            if (mb->modes[j].coef[c] != 0) g->comp_used[c] = 1;
    }
    g->kmax = kmax;
    g->K1 = (size_t)kmax + 1;
    g->np = np;
    g->twist = mb->beam.twist;
    g->L = mb->beam.L;
    g->X = calloc((size_t)np, sizeof(double));
    g->w = calloc((size_t)np, sizeof(double));
    g->S = calloc(g->K1 * (size_t)np, sizeof(double));
    g->C = calloc(g->K1 * (size_t)np, sizeof(double));
    int ne = 0;
    for (int j = 0; j < mb->n; j++)
        for (int c = 0; c < 6; c++) ne += mb->modes[j].coef[c] != 0;
    g->ej = calloc((size_t)(ne > 0 ? ne : 1), sizeof(int));
    g->eidx = calloc((size_t)(ne > 0 ? ne : 1), sizeof(int));
    g->ecoef = calloc((size_t)(ne > 0 ? ne : 1), sizeof(double));
    if (g->ej && g->eidx && g->ecoef) {
        for (int j = 0; j < mb->n; j++)
            for (int c = 0; c < 6; c++)
                if (mb->modes[j].coef[c] != 0) {
                    g->ej[g->ne] = j;
                    g->eidx[g->ne] = c * (int)g->K1 + mb->modes[j].k;
                    g->ecoef[g->ne] = mb->modes[j].coef[c];
                    g->ne++;
                }
    }
    if (!g->X || !g->w || !g->S || !g->C || !g->ej || !g->eidx || !g->ecoef) {
        rs_grid_free(g);
        return rs_error(err, REISSNER_ENOMEM, "fields: out of memory (%d points)", np);
    }
    if (X) {
        memcpy(g->X, X, (size_t)np * sizeof(double));
        if (w) memcpy(g->w, w, (size_t)np * sizeof(double));
    } else {
        rs_gauss_legendre(np, 0.0, g->L, g->X, g->w);
    }
    rs_grid_set_points(g, g->X); /* the trig tables */
    return REISSNER_OK;
}

void rs_grid_set_points(rs_grid *g, const double *X)
{
    const int np = g->np;
    if (X != g->X) memmove(g->X, X, (size_t)np * sizeof(double));
    for (size_t k = 0; k < g->K1; k++)
        for (int p = 0; p < np; p++) {
            double q = (double)k * RS_PI / g->L;
            g->S[k * np + p] = sin(q * g->X[p]);
            g->C[k * np + p] = cos(q * g->X[p]);
        }
}

reissner_status rs_grid_init_load(rs_grid *g, const reissner_modal *mb, double position,
                                  double width, char *err)
{
    int kmax = 0;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
    double L = mb->beam.L, Xe = position * L;
    int nl = width <= 0 ? 1 : 32 + (int)(2.0 * kmax * width);
    double *Xl = calloc((size_t)nl, sizeof(double)), *wl = calloc((size_t)nl, sizeof(double));
    double *xg = calloc((size_t)nl, sizeof(double)), *wg = calloc((size_t)nl, sizeof(double));
    reissner_status st;
    if (!Xl || !wl || !xg || !wg) {
        st = rs_error(err, REISSNER_ENOMEM, "fields: out of memory (load nodes)");
    } else {
        if (nl == 1) Xl[0] = Xe, wl[0] = 1.0;
        else {
            double W = width * L;
            rs_gauss_legendre(nl, -0.5 * W, 0.5 * W, xg, wg);
            for (int i = 0; i < nl; i++) {
                double xi = xg[i], wi = wg[i];
                Xl[i] = Xe + xi;
                wl[i] = wi * (1.0 + cos(2.0 * RS_PI * xi / W)) / W;
            }
        }
        st = rs_grid_init(g, mb, nl, Xl, wl, err);
    }
    free(xg);
    free(wg);
    free(Xl);
    free(wl);
    return st;
}

int rs_fft_size(int n)
{
    for (int m = n > 1 ? n : 1;; m++) {
        int r = m;
        static const int pr[4] = {2, 3, 5, 7};
        for (int i = 0; i < 4; i++)
            while (r % pr[i] == 0) r /= pr[i];
        if (r == 1) return m;
    }
}

reissner_status rs_grid_init_uniform(rs_grid *g, const reissner_modal *mb, int nint, char *err)
{
    int kmax = 0;
    for (int j = 0; j < mb->n; j++)
        if (mb->modes[j].k > kmax) kmax = mb->modes[j].k;
    if (nint < 2 || nint <= kmax)
        return rs_error(err, REISSNER_EINVAL,
                        "fields: a uniform grid of %d intervals cannot carry wavenumber %d", nint,
                        kmax);
    const int np = nint + 1;
    double L = mb->beam.L, h = L / nint;
    double *X = calloc((size_t)np, sizeof(double)), *w = calloc((size_t)np, sizeof(double));
    if (!X || !w) {
        free(X);
        free(w);
        return rs_error(err, REISSNER_ENOMEM, "fields: out of memory (%d points)", np);
    }
    for (int i = 0; i < np; i++) {
        X[i] = i * h;
        w[i] = (i == 0 || i == nint) ? 0.5 * h : h;
    }
    reissner_status st = rs_grid_init(g, mb, np, X, w, err);
    free(X);
    free(w);
    if (st) return st;
    g->nint = nint;
    g->direct_max = (int)(2.5 * log2(2.0 * nint)); /* use_direct */
    g->tin = fftw_malloc((size_t)np * sizeof(double));
    g->tout = fftw_malloc((size_t)np * sizeof(double));
    if (!g->tin || !g->tout) {
        rs_grid_free(g);
        return rs_error(err, REISSNER_ENOMEM, "fields: out of memory (transforms)");
    }
    g->tx = fftw_malloc((size_t)nint * sizeof(double));
    g->tr = fftw_malloc((size_t)nint * sizeof(double));
    g->tws = malloc((size_t)nint * sizeof(double));
    g->twc = malloc((size_t)nint * sizeof(double));
    if (!g->tx || !g->tr || !g->tws || !g->twc) {
        rs_grid_free(g);
        return rs_error(err, REISSNER_ENOMEM, "fields: out of memory (transforms)");
    }
    for (int j = 0; j < nint; j++) {
        g->tws[j] = 2.0 * sin(RS_PI * j / nint);
        g->twc[j] = cos(RS_PI * j / nint);
    }
    reissner_fftw_lock(); /* FFTW's planner is not thread-safe (common.h) */
    g->rfft = fftw_plan_r2r_1d(nint, g->tx, g->tr, FFTW_R2HC, FFTW_ESTIMATE);
    reissner_fftw_unlock();
    if (!g->rfft) {
        rs_grid_free(g);
        return rs_error(err, REISSNER_ENUM, "fields: FFTW could not plan r2r transforms of %d points",
                        np);
    }
    return REISSNER_OK;
}

void rs_grid_free(rs_grid *g)
{
    if (g->rfft) {
        reissner_fftw_lock();
        fftw_destroy_plan(g->rfft);
        reissner_fftw_unlock();
    }
    if (g->tin) fftw_free(g->tin);
    if (g->tout) fftw_free(g->tout);
    if (g->tx) fftw_free(g->tx);
    if (g->tr) fftw_free(g->tr);
    free(g->tws);
    free(g->twc);
    free(g->X);
    free(g->w);
    free(g->S);
    free(g->C);
    free(g->ej);
    free(g->eidx);
    free(g->ecoef);
    memset(g, 0, sizeof *g);
}

void rs_grid_amp(const rs_grid *g, const reissner_modal *mb, const double *x, double *amp)
{
    (void)mb; /* the grid's sparse list was built from it */
    for (int c = 0; c < 6; c++)
        if (g->comp_used[c]) memset(amp + c * g->K1, 0, g->K1 * sizeof(double));
    for (int e = 0; e < g->ne; e++) amp[g->eidx[e]] += g->ecoef[e] * x[g->ej[e]];
}

void rs_grid_fields(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                    double *fld)
{
    rs_grid_fields_some(g, a0, a1, a2, fld, RS_F_ALL);
}

/* DCT-I of in[0..N] (FFTW's REDFT00: out_k = in_0 + (−1)^k in_N + 2 Σ_{0<j<N} in_j cos(πjk/N))
 * by one real DFT of N points (FFTPACK's trick, FFTW's redft00e-r2hc): with a_j = x_j + x_{N−j},
 * b_j = x_j − x_{N−j}, the sequence y_0 = x_0 + x_N, y_j = a_j − 2 sin(πj/N) b_j has
 * Re Y_k = out_{2k} and Im Y_k = out_{2k−1} − out_{2k+1}, and out_1 = x_0 − x_N + Σ b_j cos(πj/N)
 * (MATH §6).  Half the transform of the even extension of 2N points. */
static void dct1(const rs_grid *g, const double *in, double *out)
{
    const int N = g->nint;
    double *restrict y = g->tx;
    const double *restrict ws = g->tws, *restrict wc = g->twc, *restrict r = g->tr;
    double c1a = in[0] - in[N], c1b = 0; /* out_1 in two partial sums: two chains, not one */
    y[0] = in[0] + in[N];
    int j = 1;
    for (; j + 1 < N; j += 2) {
        const double a0 = in[j] + in[N - j], b0 = in[j] - in[N - j];
        const double a1 = in[j + 1] + in[N - j - 1], b1 = in[j + 1] - in[N - j - 1];
        y[j] = a0 - ws[j] * b0;
        y[j + 1] = a1 - ws[j + 1] * b1;
        c1a += wc[j] * b0;
        c1b += wc[j + 1] * b1;
    }
    for (; j < N; j++) {
        const double a = in[j] + in[N - j], b = in[j] - in[N - j];
        y[j] = a - ws[j] * b;
        c1a += wc[j] * b;
    }
    const double c1 = c1a + c1b;
    fftw_execute(g->rfft);
    out[0] = r[0];
    if (N >= 1) out[1] = c1;
    for (int k = 1; 2 * k <= N; k++) out[2 * k] = r[k];
    for (int k = 1; 2 * k + 1 <= N; k++) out[2 * k + 1] = out[2 * k - 1] - r[N - k];
}

/* DST-I of in[0..N−2] (FFTW's RODFT00: out_{k−1} = 2 Σ_{0<j<N} in_{j−1} sin(πjk/N)) by one real
 * DFT of N points (FFTW's rodft00e-r2hc): with a_j, b_j as above, y_0 = 0,
 * y_j = 2 sin(πj/N) a_j + b_j has Im Y_k = −S_{2k} and Re Y_k = S_{2k+1} − S_{2k−1}, S_1 = Re Y_0/2
 * (S_m = out_{m−1}). */
static void dst1(const rs_grid *g, const double *in, double *out)
{
    const int N = g->nint;
    double *restrict y = g->tx;
    const double *restrict ws = g->tws, *restrict r = g->tr;
    y[0] = 0;
    for (int j = 1; j < N; j++) {
        const double xj = in[j - 1], xm = in[N - j - 1];
        y[j] = ws[j] * (xj + xm) + (xj - xm);
    }
    fftw_execute(g->rfft);
    if (N < 2) return;
    out[0] = 0.5 * r[0];
    for (int k = 1; 2 * k <= N - 1; k++) out[2 * k - 1] = -r[N - k];
    for (int k = 1; 2 * k + 1 <= N - 1; k++) out[2 * k] = out[2 * k - 2] + r[k];
}

/* One field row by a transform: dst[i] = Σ_k mult_k a[k] trig(q_k X_i), trig = cos (DCT-I) or
 * sin (DST-I), mult_k = s2 q_k² if s2 ≠ 0, else s1 q_k if s1 ≠ 0, else 1; the row is zeroed
 * when every a[k] is 0. */
/* Table sums for few wavenumbers: dst[p] = Σ_{k ≤ kn} c_k T[k·np + p] (T = the C or S table),
 * taken in pairs of points so that GCC's SLP vectoriser at -O2 turns each pair into one SSE2
 * operation. */
static void direct_row(const rs_grid *g, const double *c, int kn, const double *T, double *dst)
{
    const size_t np = (size_t)g->np;
    memset(dst, 0, np * sizeof(double));
    for (int k = 0; k <= kn; k++) {
        const double ck = c[k];
        if (ck == 0) continue;
        const double *restrict t = T + (size_t)k * np;
        double *restrict d = dst;
        size_t p = 0;
        for (; p + 1 < np; p += 2) {
            d[p] += ck * t[p];
            d[p + 1] += ck * t[p + 1];
        }
        if (p < np) d[p] += ck * t[p];
    }
}

/* A transform pays off over table sums above about 2.5 log2(2 nint) wavenumbers (its flops,
 * 2.5 n log2 n for the doubled length, against 2 per wavenumber and point). */
static int use_direct(const rs_grid *g, int kn)
{
    return kn + 1 <= g->direct_max;
}

static void fft_row(const rs_grid *g, const double *a, int cosine, double s1, double s2,
                    double *dst)
{
    const int N = g->nint, kmax = g->kmax;
    const double dq = RS_PI / g->L;
    int kn = -1; /* the highest nonzero amplitude */
    for (int k = kmax; k >= 0; k--)
        if (a[k] != 0) {
            kn = k;
            break;
        }
    if (kn < 0) {
        memset(dst, 0, (size_t)g->np * sizeof(double));
        return;
    }
    if (use_direct(g, kn)) {
        double *c = g->tin;
        for (int k = 0; k <= kn; k++) {
            double q = k * dq, m = s2 != 0 ? s2 * q * q : s1 != 0 ? s1 * q : 1.0;
            c[k] = m * a[k];
        }
        direct_row(g, c, kn, cosine ? g->C : g->S, dst);
        return;
    }
    /* the series' coefficients up to the highest nonzero one, halved but for k = 0 (DCT-I's
     * convention), times 1, s1 q_k or s2 q_k² (one loop each: no branch per k) */
    double *restrict in = g->tin;
    const int o = cosine ? 0 : 1; /* in[k − o]: the DST-I starts at k = 1 */
    if (cosine) in[0] = s2 != 0 || s1 != 0 ? 0.0 * a[0] : a[0]; /* q_0 = 0 */
    if (s2 != 0)
        for (int k = 1; k <= kn; k++) {
            const double q = k * dq;
            in[k - o] = 0.5 * (s2 * q * q) * a[k];
        }
    else if (s1 != 0)
        for (int k = 1; k <= kn; k++) in[k - o] = 0.5 * (s1 * (k * dq)) * a[k];
    else
        for (int k = 1; k <= kn; k++) in[k - o] = 0.5 * a[k];
    if (cosine) { /* the transforms write the row itself */
        for (int k = kn + 1; k <= N; k++) in[k] = 0;
        dct1(g, in, dst);
    } else {
        for (int k = kn; k < N - 1; k++) in[k] = 0;
        dst1(g, in, dst + 1);
        dst[0] = dst[N] = 0;
    }
}

static void fields_fft(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                       double *fld, unsigned long rows)
{
    const size_t np = (size_t)g->np, K1 = g->K1;
    for (int c = 0; c < 6; c++) {
        double *row[5];
        for (int f = 0; f < 5; f++) row[f] = &fld[(size_t)(f * 6 + c) * np];
        if (!g->comp_used[c]) {
            for (int f = 0; f < 5; f++)
                if (rows & RS_ROW(f, c)) memset(row[f], 0, np * sizeof(double));
            continue;
        }
        const int isc = reissner_component_is_cos(g->twist, c);
        const double *b0 = a0 + c * K1;
        if (rows & RS_ROW(0, c)) fft_row(g, b0, isc, 0, 0, row[0]);
        if (rows & RS_ROW(1, c)) fft_row(g, b0, !isc, isc ? -1.0 : 1.0, 0, row[1]);
        if (rows & RS_ROW(2, c)) fft_row(g, b0, isc, 0, -1.0, row[2]);
        if (rows & RS_ROW(3, c)) {
            if (a1) fft_row(g, a1 + c * K1, isc, 0, 0, row[3]);
            else memset(row[3], 0, np * sizeof(double));
        }
        if (rows & RS_ROW(4, c)) {
            if (a2) fft_row(g, a2 + c * K1, isc, 0, 0, row[4]);
            else memset(row[4], 0, np * sizeof(double));
        }
    }
}

void rs_grid_fields_some(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                         double *fld, int want)
{
    unsigned long rows = 0;
    for (int f = 0; f < 5; f++)
        if (want & (1 << f)) rows |= RS_ROWS_FIELD(f);
    rs_grid_fields_rows(g, a0, a1, a2, fld, rows);
}

void rs_grid_fields_rows(const rs_grid *g, const double *a0, const double *a1, const double *a2,
                         double *fld, unsigned long rows)
{
    if (g->nint) {
        fields_fft(g, a0, a1, a2, fld, rows);
        return;
    }
    const size_t np = (size_t)g->np, K1 = g->K1;
    for (int r = 0; r < 30; r++)
        if (rows & (1ul << r)) memset(fld + (size_t)r * np, 0, np * sizeof(double));
    if (np <= 4) { /* a few points (outputs, a point load): dot products over k */
        const double dqk = RS_PI / g->L;
        for (int c = 0; c < 6; c++) {
            if (!g->comp_used[c]) continue;
            const int isc = reissner_component_is_cos(g->twist, c);
            for (int f = 0; f < 5; f++) {
                if (!(rows & RS_ROW(f, c))) continue;
                const double *a = f == 3 ? a1 : f == 4 ? a2 : a0;
                if (!a) continue;
                a += c * K1;
                /* trig of the row: u, u″, u̇, ü the basis; u′ the other one, times ∓q */
                const int sine = (f == 1) == isc;
                const double *T = sine ? g->S : g->C;
                double *dst = &fld[(size_t)(f * 6 + c) * np];
                for (size_t p = 0; p < np; p++) {
                    if (sine && (g->X[p] == 0 || g->X[p] == g->L)) { /* sin(q_k X) = 0 */
                        dst[p] = 0;
                        continue;
                    }
                    /* four partial sums: four chains instead of one */
                    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
                    const double *t = T + p;
                    size_t k = 0;
                    if (f == 1) {
                        for (; k + 3 < K1; k += 4) {
                            s0 += (double)k * a[k] * t[k * np];
                            s1 += (double)(k + 1) * a[k + 1] * t[(k + 1) * np];
                            s2 += (double)(k + 2) * a[k + 2] * t[(k + 2) * np];
                            s3 += (double)(k + 3) * a[k + 3] * t[(k + 3) * np];
                        }
                        for (; k < K1; k++) s0 += (double)k * a[k] * t[k * np];
                    } else if (f == 2) {
                        for (; k + 3 < K1; k += 4) {
                            s0 += (double)(k * k) * a[k] * t[k * np];
                            s1 += (double)((k + 1) * (k + 1)) * a[k + 1] * t[(k + 1) * np];
                            s2 += (double)((k + 2) * (k + 2)) * a[k + 2] * t[(k + 2) * np];
                            s3 += (double)((k + 3) * (k + 3)) * a[k + 3] * t[(k + 3) * np];
                        }
                        for (; k < K1; k++) s0 += (double)(k * k) * a[k] * t[k * np];
                    } else {
                        for (; k + 3 < K1; k += 4) {
                            s0 += a[k] * t[k * np];
                            s1 += a[k + 1] * t[(k + 1) * np];
                            s2 += a[k + 2] * t[(k + 2) * np];
                            s3 += a[k + 3] * t[(k + 3) * np];
                        }
                        for (; k < K1; k++) s0 += a[k] * t[k * np];
                    }
                    const double sum = (s0 + s1) + (s2 + s3);
                    dst[p] = f == 1   ? (isc ? -dqk : dqk) * sum
                             : f == 2 ? -dqk * dqk * sum
                                      : sum;
                }
            }
        }
        return;
    }
    for (int c = 0; c < 6; c++) {
        if (!g->comp_used[c]) continue;
        const double *a1c = (rows & RS_ROW(3, c)) ? a1 : NULL,
                     *a2c = (rows & RS_ROW(4, c)) ? a2 : NULL;
        const int wu = (rows & RS_ROW(0, c)) != 0, wdu = (rows & RS_ROW(1, c)) != 0,
                  wddu = (rows & RS_ROW(2, c)) != 0;
        if (!wu && !wdu && !wddu && !a1c && !a2c) continue;
        int isc = reissner_component_is_cos(g->twist, c);
        double *u = &fld[(0 * 6 + c) * np], *du = &fld[(1 * 6 + c) * np],
               *ddu = &fld[(2 * 6 + c) * np], *ut = &fld[(3 * 6 + c) * np],
               *utt = &fld[(4 * 6 + c) * np];
        for (size_t k = 0; k < K1; k++) {
            double b0 = (wu || wdu || wddu) ? a0[c * K1 + k] : 0, b1 = a1c ? a1c[c * K1 + k] : 0,
                   b2 = a2c ? a2c[c * K1 + k] : 0;
            if (b0 == 0 && b1 == 0 && b2 == 0) continue;
            double q = (double)k * RS_PI / g->L;
            const double *T = isc ? &g->C[k * np] : &g->S[k * np]; /* the basis */
            const double *D = isc ? &g->S[k * np] : &g->C[k * np]; /* its derivative's trig */
            double dq = isc ? -q * b0 : q * b0, ddq = -q * q * b0;
            if (wu && b0 != 0)
                for (size_t p = 0; p < np; p++) u[p] += b0 * T[p];
            if (wdu && dq != 0)
                for (size_t p = 0; p < np; p++) du[p] += dq * D[p];
            if (wddu && ddq != 0)
                for (size_t p = 0; p < np; p++) ddu[p] += ddq * T[p];
            if (b1 != 0)
                for (size_t p = 0; p < np; p++) ut[p] += b1 * T[p];
            if (b2 != 0)
                for (size_t p = 0; p < np; p++) utt[p] += b2 * T[p];
        }
    }
}

/* Transposed transforms: cs[k] = Σ_i cos(q_k X_i) y_i (all points), or sn[k] = Σ_i sin(q_k X_i) y_i
 * (interior points), k = 0..kmax, added times `scale` into dst (scale(k) = s0 or s1·q_k). */
static void fft_proj(const rs_grid *g, const double *y, int cosine, double s0, double s1,
                     double *dst)
{
    const int N = g->nint, kmax = g->kmax;
    const double dq = RS_PI / g->L;
    double *in = g->tin, *out = g->tout;
    if (use_direct(g, kmax)) { /* dot products with the tables, two partial sums */
        const size_t np = (size_t)g->np;
        const double *T = cosine ? g->C : g->S;
        for (int k = 0; k <= kmax; k++) {
            const double *restrict t = T + (size_t)k * np;
            double a0 = 0, a1 = 0;
            size_t p = 0;
            for (; p + 1 < np; p += 2) {
                a0 += t[p] * y[p];
                a1 += t[p + 1] * y[p + 1];
            }
            if (p < np) a0 += t[p] * y[p];
            dst[k] += (s1 != 0 ? s1 * k * dq : s0) * (a0 + a1);
        }
        return;
    }
    if (cosine) {
        in[0] = y[0];
        in[N] = y[N];
        for (int i = 1; i < N; i++) in[i] = 0.5 * y[i];
        dct1(g, in, out);
        for (int k = 0; k <= kmax; k++) dst[k] += (s1 != 0 ? s1 * k * dq : s0) * out[k];
    } else {
        for (int i = 1; i < N; i++) in[i - 1] = 0.5 * y[i];
        dst1(g, in, out);
        for (int k = 1; k <= kmax; k++) dst[k] += (s1 != 0 ? s1 * k * dq : s0) * out[k - 1];
    }
}

static int row_zero(const double *y, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (y[i] != 0.0) return 0;
    return 1;
}

void rs_grid_project(const rs_grid *g, const double *P, const double *Q, double *Rk)
{
    rs_grid_project_some(g, P, Q, NULL, Rk);
}

void rs_grid_project_some(const rs_grid *g, const double *P, const double *Q, const int *live,
                          double *Rk)
{
    const size_t np = (size_t)g->np, K1 = g->K1;
    memset(Rk, 0, 6 * K1 * sizeof(double));
    if (g->nint) {
        for (int c = 0; c < 6; c++) {
            if (!g->comp_used[c]) continue;
            const int isc = reissner_component_is_cos(g->twist, c);
            const double *Pc = live && !live[c] ? NULL : &P[c * np],
                         *Qc = !Q || (live && !live[6 + c]) ? NULL : &Q[c * np];
            if (Pc && row_zero(Pc, np)) Pc = NULL;
            if (Qc && row_zero(Qc, np)) Qc = NULL;
            /* Rk = Σ trig P + ∂X trig · Q:  cos: Σ cos P − q Σ sin Q;  sin: Σ sin P + q Σ cos Q */
            if (Pc) fft_proj(g, Pc, isc, 1.0, 0, Rk + c * K1);
            if (Qc) fft_proj(g, Qc, !isc, 0, isc ? -1.0 : 1.0, Rk + c * K1);
        }
        return;
    }
    for (int c = 0; c < 6; c++) {
        if (!g->comp_used[c]) continue;
        int isc = reissner_component_is_cos(g->twist, c);
        const double *Pc = &P[c * np], *Qc = Q ? &Q[c * np] : NULL;
        int zp = 1, zq = 1;
        if (live && !live[c]) Pc = NULL;
        if (live && !live[6 + c]) Qc = NULL;
        for (size_t p = 0; Pc && p < np && zp; p++) zp = Pc[p] == 0.0;
        for (size_t p = 0; Qc && p < np && zq; p++) zq = Qc[p] == 0.0;
        if (zq) Qc = NULL;
        if (zp && zq) continue;
        for (size_t k = 0; k < K1; k++) {
            double q = (double)k * RS_PI / g->L;
            const double *T = isc ? &g->C[k * np] : &g->S[k * np];
            const double *D = isc ? &g->S[k * np] : &g->C[k * np];
            double sp = 0, sq = 0;
            if (!zp)
                for (size_t p = 0; p < np; p++) sp += T[p] * Pc[p];
            if (Qc)
                for (size_t p = 0; p < np; p++) sq += D[p] * Qc[p];
            Rk[c * K1 + k] = sp + (isc ? -q : q) * sq;
        }
    }
}

void rs_grid_modal(const rs_grid *g, const reissner_modal *mb, const double *Rk, double *r)
{
    memset(r, 0, (size_t)mb->n * sizeof(double));
    for (int e = 0; e < g->ne; e++) r[g->ej[e]] += g->ecoef[e] * Rk[g->eidx[e]];
}

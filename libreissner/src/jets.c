/* libreissner — Taylor-truncated ("jet") weak-form operators (MATH §5; D1–D5, D7).
 *
 * Every kernel carries the lowest order that can be non-zero ("lo") of its operands, so products
 * skip the known-zero coefficients: u has lo = 1 (expansion about H0), (ad_u)^k w has lo ≥ k,
 * ad_Tᵀ J T has lo = 2, the load lo = 1, the prestress Λ0 is the only order-0 wrench. */
#include <assert.h>
#include <string.h>
#include "reissner/jets.h"

#define JM REISSNER_JET_MAX
typedef double v6[6];

/* The kernels are instantiated per operation (bracket or adᵀ) by inlining. */
#if defined(__GNUC__)
#define JET_INLINE static inline __attribute__((always_inline))
#else
#define JET_INLINE static inline
#endif

/* o += s [x, y] = s (ax × ay, ax × by + bx × ay) */
static inline void br1(const double *restrict x, const double *restrict y, double s,
                       double *restrict o)
{
    o[0] += s * (x[1] * y[2] - x[2] * y[1]);
    o[1] += s * (x[2] * y[0] - x[0] * y[2]);
    o[2] += s * (x[0] * y[1] - x[1] * y[0]);
    o[3] += s * (x[1] * y[5] - x[2] * y[4] + x[4] * y[2] - x[5] * y[1]);
    o[4] += s * (x[2] * y[3] - x[0] * y[5] + x[5] * y[0] - x[3] * y[2]);
    o[5] += s * (x[0] * y[4] - x[1] * y[3] + x[3] * y[1] - x[4] * y[0]);
}

/* o += s ad_xᵀ y = s (ya × ax + yb × bx, yb × ax) */
static inline void adT1(const double *restrict x, const double *restrict y, double s,
                        double *restrict o)
{
    o[0] += s * (y[1] * x[2] - y[2] * x[1] + y[4] * x[5] - y[5] * x[4]);
    o[1] += s * (y[2] * x[0] - y[0] * x[2] + y[5] * x[3] - y[3] * x[5]);
    o[2] += s * (y[0] * x[1] - y[1] * x[0] + y[3] * x[4] - y[4] * x[3]);
    o[3] += s * (y[4] * x[2] - y[5] * x[1]);
    o[4] += s * (y[5] * x[0] - y[3] * x[2]);
    o[5] += s * (y[3] * x[1] - y[4] * x[0]);
}

/* o_n += s Σ_{i} op(x_i, y_{n−i}) for the orders lx + ly ≤ n ≤ N (op = bracket or adᵀ). */
JET_INLINE void op_acc(int tr, int N, const double *x, int lx, const double *y, int ly,
                          double s, double *o)
{
    for (int n = lx + ly; n <= N; n++)
        for (int i = lx; i <= n - ly; i++) {
            if (tr)
                adT1(x + 6 * i, y + 6 * (n - i), s, o + 6 * n);
            else
                br1(x + 6 * i, y + 6 * (n - i), s, o + 6 * n);
        }
}

static inline void zero_from(int N, int lo, double *o)
{
    if (lo <= N) memset(o + 6 * lo, 0, (size_t)(N + 1 - lo) * sizeof(v6));
}

/* o = x on the orders lo..N, 0 below */
static inline void copy_from(int N, int lo, const double *x, double *o)
{
    if (lo > 0) memset(o, 0, (size_t)(lo < N + 1 ? lo : N + 1) * sizeof(v6));
    if (lo <= N) memcpy(o + 6 * lo, x + 6 * lo, (size_t)(N + 1 - lo) * sizeof(v6));
}

static inline void add_from(int N, int lo, const double *x, double *o)
{
    for (int k = 6 * lo; k < 6 * (N + 1); k++) o[k] += x[k];
}

/* out = Σ_k (−op_u)^k w/(k+1)!  (op = ad or adᵀ, D1/D2); u has lo 1, w lo lw; out lo lw. */
JET_INLINE void dexp_series(int tr, int N, const double *u, const double *w, int lw, double *out)
{
    v6 buf[2][JM + 1];
    copy_from(N, lw, w, out);
    const double *cur = w;
    for (int k = 1; lw + k <= N; k++) {
        double *nxt = buf[k & 1][0];
        zero_from(N, lw + k, nxt);
        op_acc(tr, N, u, 1, cur, lw + k - 1, -1.0 / (k + 1), nxt);
        add_from(N, lw + k, nxt, out);
        cur = nxt;
    }
}

/* Value and tangent of Σ_k (−op_u)^k w/(k+1)! along s (∂s u = du, ∂s w = dw):
 *   v_k = −op_u v_{k−1}/(k+1),  v̇_k = −(op_u v̇_{k−1} + op_du v_{k−1})/(k+1).
 * u, du lo 1; w lo lw; dw lo ldw (> N: dw = 0, may be NULL).  out lo lw, dout lo min(lw+1, ldw). */
JET_INLINE void dexp_series_tangent(int tr, int N, const double *u, const double *du,
                                const double *w, int lw, const double *dw, int ldw, double *out,
                                double *dout)
{
    v6 br[2][JM + 1], bd[2][JM + 1];
    copy_from(N, lw, w, out);
    if (ldw <= N)
        copy_from(N, ldw, dw, dout);
    else
        zero_from(N, 0, dout);
    const double *cr = w, *cd = dw;
    int lr = lw, ld = ldw;
    for (int k = 1; (lr < ld ? lr : ld) + 1 <= N; k++) {
        double *nr = br[k & 1][0], *nd = bd[k & 1][0];
        double s = -1.0 / (k + 1);
        int nlr = lr + 1, nld = (lr < ld ? lr : ld) + 1;
        zero_from(N, nlr, nr);
        op_acc(tr, N, u, 1, cr, lr, s, nr);
        zero_from(N, nld, nd);
        if (ld <= N) op_acc(tr, N, u, 1, cd, ld, s, nd);
        op_acc(tr, N, du, 1, cr, lr, s, nd);
        add_from(N, nlr, nr, out);
        add_from(N, nld, nd, dout);
        cr = nr;
        cd = nd;
        lr = nlr;
        ld = nld;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Public elementary operations */

void reissner_jet_add(int N, const reissner_jet *x, const reissner_jet *y, reissner_jet *out)
{
    assert(N >= 0 && N <= JM);
    for (int n = 0; n <= N; n++) out->c[n] = x->c[n] + y->c[n];
}

void reissner_jet_scale(int N, double s, const reissner_jet *x, reissner_jet *out)
{
    assert(N >= 0 && N <= JM);
    for (int n = 0; n <= N; n++) out->c[n] = s * x->c[n];
}

void reissner_jet_mul(int N, const reissner_jet *x, const reissner_jet *y, reissner_jet *out)
{
    assert(N >= 0 && N <= JM);
    for (int n = 0; n <= N; n++) {
        double a = 0;
        for (int i = 0; i <= n; i++) a += x->c[i] * y->c[n - i];
        out->c[n] = a;
    }
}

void reissner_jet6_add(int N, const reissner_jet6 *x, const reissner_jet6 *y, reissner_jet6 *out)
{
    assert(N >= 0 && N <= JM);
    for (int n = 0; n <= N; n++)
        for (int i = 0; i < 6; i++) out->c[n][i] = x->c[n][i] + y->c[n][i];
}

void reissner_jet6_scale(int N, double s, const reissner_jet6 *x, reissner_jet6 *out)
{
    assert(N >= 0 && N <= JM);
    for (int n = 0; n <= N; n++)
        for (int i = 0; i < 6; i++) out->c[n][i] = s * x->c[n][i];
}

void reissner_jet6_axpy(int N, double s, const reissner_jet6 *x, reissner_jet6 *y)
{
    assert(N >= 0 && N <= JM);
    for (int n = 0; n <= N; n++)
        for (int i = 0; i < 6; i++) y->c[n][i] += s * x->c[n][i];
}

void reissner_jet6_bracket(int N, const reissner_jet6 *x, const reissner_jet6 *y,
                           reissner_jet6 *out)
{
    assert(N >= 0 && N <= JM);
    zero_from(N, 0, out->c[0]);
    op_acc(0, N, x->c[0], 0, y->c[0], 0, 1.0, out->c[0]);
}

void reissner_jet6_adT(int N, const reissner_jet6 *x, const reissner_jet6 *y, reissner_jet6 *out)
{
    assert(N >= 0 && N <= JM);
    zero_from(N, 0, out->c[0]);
    op_acc(1, N, x->c[0], 0, y->c[0], 0, 1.0, out->c[0]);
}

void reissner_jet6_dexp_neg(int N, const reissner_jet6 *u, const reissner_jet6 *w,
                            reissner_jet6 *out)
{
    assert(N >= 0 && N <= JM);
    dexp_series(0, N, u->c[0], w->c[0], 0, out->c[0]);
}

void reissner_jet6_dexp_neg_T(int N, const reissner_jet6 *u, const reissner_jet6 *w,
                              reissner_jet6 *out)
{
    assert(N >= 0 && N <= JM);
    dexp_series(1, N, u->c[0], w->c[0], 0, out->c[0]);
}

void reissner_jet6_dexp_neg_tangent(int N, const reissner_jet6 *u, const reissner_jet6 *du,
                                    const reissner_jet6 *w, const reissner_jet6 *dw,
                                    reissner_jet6 *out, reissner_jet6 *dout)
{
    assert(N >= 0 && N <= JM);
    dexp_series_tangent(0, N, u->c[0], du->c[0], w->c[0], 0, dw ? dw->c[0] : NULL, dw ? 0 : N + 1,
                        out->c[0], dout->c[0]);
}

void reissner_jet6_dexp_neg_T_tangent(int N, const reissner_jet6 *u, const reissner_jet6 *du,
                                      const reissner_jet6 *w, const reissner_jet6 *dw,
                                      reissner_jet6 *out, reissner_jet6 *dout)
{
    assert(N >= 0 && N <= JM);
    dexp_series_tangent(1, N, u->c[0], du->c[0], w->c[0], 0, dw ? dw->c[0] : NULL, dw ? 0 : N + 1,
                        out->c[0], dout->c[0]);
}

/* W = (Rᵀ τ, Rᵀ f) for the order-1 load ε (τ, f): Rᵀ x = Σ_k (−â)^k x/k!, computed as
 * v_1 = (τ, f) at order 1, v_k = −a × v_{k−1}/k (blockwise, Cauchy), W = Σ v_k. */
static void load_wrench(int N, const double *u, const reissner_jetload *ld, double *W)
{
    zero_from(N, 0, W);
    if (!ld || N < 1) return;
    int ht = ld->tau[0] != 0 || ld->tau[1] != 0 || ld->tau[2] != 0;
    int hf = ld->f[0] != 0 || ld->f[1] != 0 || ld->f[2] != 0;
    if (!ht && !hf) return;
    memcpy(W + 6, ld->tau, 3 * sizeof(double));
    memcpy(W + 9, ld->f, 3 * sizeof(double));
    if (ld->follower) return;
    v6 buf[2][JM + 1];
    const double *cur = W; /* v_0 = W at this point: only its order 1 is non-zero */
    for (int k = 1; k + 1 <= N; k++) {
        double *nxt = buf[k & 1][0];
        double s = -1.0 / k;
        for (int n = k + 1; n <= N; n++) {
            double *o = nxt + 6 * n;
            memset(o, 0, sizeof(v6));
            for (int i = 1; i <= n - k; i++) {
                const double *a = u + 6 * i, *v = cur + 6 * (n - i);
                for (int blk = 0; blk < 6; blk += 3) {
                    if (blk == 0 ? !ht : !hf) continue;
                    o[blk + 0] += s * (a[1] * v[blk + 2] - a[2] * v[blk + 1]);
                    o[blk + 1] += s * (a[2] * v[blk + 0] - a[0] * v[blk + 2]);
                    o[blk + 2] += s * (a[0] * v[blk + 1] - a[1] * v[blk + 0]);
                }
            }
        }
        add_from(N, k + 1, nxt, W);
        cur = nxt;
    }
}

void reissner_jet_load_wrench(int N, const reissner_jet6 *u, const reissner_jetload *ld,
                              reissner_jet6 *W)
{
    assert(N >= 0 && N <= JM);
    load_wrench(N, u->c[0], ld, W->c[0]);
}

/* ---------------------------------------------------------------------------------------------
 * The beam operators */

/* Common part: T, Ṫ (D1), E = dexp_{-u} ε1 (and E′ if dE), Λ − Λ0 = Σ E, F0 = J Ṫ − ad_Tᵀ J T
 * + ad_Ξᵀ Λ − W.  All lo 1 (F0 lo 1). */
typedef struct {
    v6 E[JM + 1], dE[JM + 1], F[JM + 1];
} jet_work;

static void fields(const reissner_beam *b, int N, const reissner_jetpoint *p,
                   const reissner_jetload *ld, int strong, jet_work *w)
{
    const double lam = b->lambda, N0 = b->N0;
    const double *J = b->J, *Sg = b->Sigma;
    v6 T[JM + 1], Td[JM + 1], e1[JM + 1], de1[JM + 1], W[JM + 1];

    /* T = dexp_{-u} u̇, Ṫ = ∂t(dexp_{-u} u̇) (D1) */
    dexp_series_tangent(0, N, p->u.c[0], p->ut.c[0], p->ut.c[0], 1, p->utt.c[0], 1, T[0], Td[0]);

    /* ε1 = u′ + ad_{ξ0} u, ad_{ξ0} u = (0, λ e1 × a) = (0, 0, 0, 0, −λ a3, λ a2) (D3) */
    for (int n = 1; n <= N; n++) {
        const double *a = p->u.c[n], *d = p->du.c[n];
        e1[n][0] = d[0];
        e1[n][1] = d[1];
        e1[n][2] = d[2];
        e1[n][3] = d[3];
        e1[n][4] = d[4] - lam * a[2];
        e1[n][5] = d[5] + lam * a[1];
    }
    /* E = Ξ − ξ0 = dexp_{-u} ε1, and for the strong form Ξ′ = ∂X(dexp_{-u} ε1),
     * ε1′ = u″ + ad_{ξ0} u′ */
    if (strong) {
        for (int n = 1; n <= N; n++) {
            const double *a = p->du.c[n], *d = p->ddu.c[n];
            de1[n][0] = d[0];
            de1[n][1] = d[1];
            de1[n][2] = d[2];
            de1[n][3] = d[3];
            de1[n][4] = d[4] - lam * a[2];
            de1[n][5] = d[5] + lam * a[1];
        }
        dexp_series_tangent(0, N, p->u.c[0], p->du.c[0], e1[0], 1, de1[0], 1, w->E[0], w->dE[0]);
    } else {
        dexp_series(0, N, p->u.c[0], e1[0], 1, w->E[0]);
    }

    load_wrench(N, p->u.c[0], ld, W[0]);

    /* F = J Ṫ − W − ad_Tᵀ J T + ad_Ξᵀ Λ with Ξ = ξ0 + E, Λ = Λ0 + Σ E:
     * ad_Ξᵀ Λ = ad_{ξ0}ᵀ Σ E + ad_Eᵀ Λ0 + ad_Eᵀ Σ E  (ad_{ξ0}ᵀ Λ0 = 0),
     * ad_{ξ0}ᵀ y = (λ yb × e1, 0) = λ (0, y5, −y4, 0, 0, 0),
     * ad_Eᵀ Λ0 = (N0 e1 × Eb, N0 e1 × Ea), e1 × v = (0, −v3, v2). */
    v6 SE[JM + 1], JT[JM + 1];
    v6 *F = w->F;
    memset(F[0], 0, sizeof(v6));
    for (int n = 1; n <= N; n++) {
        const double *E = w->E[n];
        for (int i = 0; i < 6; i++) {
            SE[n][i] = Sg[i] * E[i];
            JT[n][i] = J[i] * T[n][i];
            F[n][i] = J[i] * Td[n][i] - W[n][i];
        }
        F[n][1] += lam * SE[n][5] - N0 * E[5];
        F[n][2] += -lam * SE[n][4] + N0 * E[4];
        F[n][4] += -N0 * E[2];
        F[n][5] += N0 * E[1];
    }
    op_acc(1, N, T[0], 1, JT[0], 1, -1.0, F[0]);
    op_acc(1, N, w->E[0], 1, SE[0], 1, 1.0, F[0]);
}

void reissner_jet_weak_vectors(const reissner_beam *b, int N, const reissner_jetpoint *p,
                               const reissner_jetload *ld, reissner_jet6 *P, reissner_jet6 *Q)
{
    assert(N >= 0 && N <= JM);
    jet_work w;
    fields(b, N, p, ld, 0, &w);
    /* Λ = Λ0 + Σ E (lo 0) */
    v6 Lam[JM + 1];
    memset(Lam[0], 0, sizeof(v6));
    Lam[0][3] = b->N0;
    for (int n = 1; n <= N; n++)
        for (int i = 0; i < 6; i++) Lam[n][i] = b->Sigma[i] * w.E[n][i];
    /* One tangent pass of the transposed series with du = u′, w = Λ, dw = F:
     *   Q = dexp_{-u}ᵀ Λ,  P = (∂X dexp_{-u})ᵀ Λ + dexp_{-u}ᵀ F   (D5). */
    dexp_series_tangent(1, N, p->u.c[0], p->du.c[0], Lam[0], 0, w.F[0], 1, Q->c[0], P->c[0]);
}

void reissner_jet_strong_residual(const reissner_beam *b, int N, const reissner_jetpoint *p,
                                  const reissner_jetload *ld, reissner_jet6 *R)
{
    assert(N >= 0 && N <= JM);
    jet_work w;
    fields(b, N, p, ld, 1, &w);
    /* R = F − Λ′, Λ′ = Σ Ξ′ (D4) */
    memset(R->c[0], 0, sizeof(v6));
    for (int n = 1; n <= N; n++)
        for (int i = 0; i < 6; i++) R->c[n][i] = w.F[n][i] - b->Sigma[i] * w.dE[n][i];
}

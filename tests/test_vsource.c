/* The runtime's order-n sources (D11: fields of the lower orders on the grid, compiled pointwise
 * polynomials, projection, modal gather; libreissner/src/volterra.c through
 * rs_volterra_source_at) against the Taylor coefficients of the EXACT projected weak residual
 * (D5, reissner_exact_weak_vectors, no jets involved) on random modal states:
 *   r_j(ε) = ∫ φ_j·P(u(ε)) + φ_j′·Q(u(ε)) dX,  u(ε) = Σ_{m<n} ε^m u_m,  g_n,j = −[ε^n] r_j(ε),
 * with u_m, u_m′, u̇_m, ü_m summed mode by mode (reissner_mode_eval), the integral by an own
 * Gauss–Legendre rule of 400 points (exact for the coefficient's trigonometric degree), and the
 * coefficient by Chebyshev interpolation of degree 15 on ε ∈ [−0.25, 0.25] (the method and
 * its measured error budget of tests/test_jets.c: rounding e0^−n, aliasing e0^{16−n}).
 * Cases: the default string with a planar strike (both strategies: fft on its uniform grid,
 * quadrature), and a twist-free string under an oblique force (every family), orders 2 and 3.
 * Random states: transverse displacements ~1 mm at the realistic amplitude ε = 1, rates ω η,
 * accelerations ω² η; order-2 states 1e-3 of that.  Tolerance 1e-9 of the largest |g_n,j|:
 * measured 0.8e-12 … 2.1e-12 in every case (the Chebyshev extraction's budget, test_jets.c, is
 * 1e-11 … 1e-8 at n = 2, 3); any missing or wrong term moves some g_n,j by O(1) of itself. */
#include <string.h>
#include "testutil.h"
#include "internal.h"
#include "reissner/operators.h"
#include "reissner/synth.h"
#include "volterra.h"

#define NQ 400
#define FM 15
#define E0 0.25

typedef struct {
    const reissner_modal *mb;
    const reissner_beam *b;
    int nord;
    const double *x, *xd, *xa; /* N × n */
    double X[NQ], w[NQ];
    double *phi, *dphi;         /* n × NQ × 6 */
} sctx;

/* r_j(ε) for every mode */
static void resid(const sctx *c, double eps, double *r)
{
    const int n = c->mb->n;
    memset(r, 0, (size_t)n * sizeof(double));
    for (int p = 0; p < NQ; p++) {
        reissner_point pt;
        memset(&pt, 0, sizeof pt);
        double em = 1;
        for (int m = 1; m < c->nord; m++) {
            em *= eps;
            for (int j = 0; j < n; j++) {
                const double *ph = c->phi + ((size_t)j * NQ + p) * 6,
                             *dph = c->dphi + ((size_t)j * NQ + p) * 6;
                double a = em * c->x[(m - 1) * n + j], ad = em * c->xd[(m - 1) * n + j],
                       aa = em * c->xa[(m - 1) * n + j];
                for (int i = 0; i < 6; i++) {
                    pt.u[i] += a * ph[i];
                    pt.du[i] += a * dph[i];
                    pt.ut[i] += ad * ph[i];
                    pt.utt[i] += aa * ph[i];
                }
            }
        }
        double P[6], Q[6];
        reissner_exact_weak_vectors(c->b, &pt, NULL, P, Q);
        for (int j = 0; j < n; j++) {
            const double *ph = c->phi + ((size_t)j * NQ + p) * 6,
                         *dph = c->dphi + ((size_t)j * NQ + p) * 6;
            double s = 0;
            for (int i = 0; i < 6; i++) s += ph[i] * P[i] + dph[i] * Q[i];
            r[j] += c->w[p] * s;
        }
    }
}

/* [ε^nord] r_j by Chebyshev interpolation (as test_jets.c cheb_fit) */
static void taylor(const sctx *c, double *coef)
{
    const int n = c->mb->n, M = FM, nord = c->nord;
    double *f = calloc((size_t)(M + 1) * n, sizeof(double)), *a = calloc((size_t)(M + 1) * n, sizeof(double));
    for (int k = 0; k <= M; k++) resid(c, E0 * cos(RS_PI * (k + 0.5) / (M + 1)), f + (size_t)k * n);
    for (int jj = 0; jj <= M; jj++)
        for (int i = 0; i < n; i++) {
            double s = 0;
            for (int k = 0; k <= M; k++) s += f[(size_t)k * n + i] * cos(RS_PI * jj * (k + 0.5) / (M + 1));
            a[(size_t)jj * n + i] = s * (jj ? 2.0 : 1.0) / (M + 1);
        }
    double T[FM + 1][FM + 1];
    memset(T, 0, sizeof T);
    T[0][0] = 1;
    T[1][1] = 1;
    for (int jj = 1; jj < M; jj++)
        for (int m = 0; m <= jj + 1; m++) T[jj + 1][m] = (m ? 2 * T[jj][m - 1] : 0) - T[jj - 1][m];
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int jj = nord; jj <= M; jj++) s += a[(size_t)jj * n + i] * T[jj][nord];
        coef[i] = s * pow(E0, -nord);
    }
    free(f);
    free(a);
}

static void source_case(const char *const (*kv)[2], int nkv, const char *strategy)
{
    char err[REISSNER_ERRLEN];
    reissner_scene s;
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.order", "3", err), 0);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.modes", "4", err), 0);
    ck_assert_int_eq(reissner_scene_set(&s, "synth.strategy", strategy, err), 0);
    for (int i = 0; i < nkv; i++)
        ck_assert_msg(reissner_scene_set(&s, kv[i][0], kv[i][1], err) == 0, "%s", err);
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&s, &m, err) == 0, "%s", err);
    rs_volterra *v;
    ck_assert_msg(rs_volterra_create(m, &v, err) == 0, "%s", err);
    const reissner_modal *mb = reissner_model_modal(m);
    const int n = mb->n;
    sctx c;
    c.mb = mb;
    c.b = &mb->beam;
    ck_assert_int_eq(rs_gauss_legendre(NQ, 0.0, mb->beam.L, c.X, c.w), 0);
    c.phi = calloc((size_t)n * NQ * 6, sizeof(double));
    c.dphi = calloc((size_t)n * NQ * 6, sizeof(double));
    for (int j = 0; j < n; j++)
        for (int p = 0; p < NQ; p++)
            reissner_mode_eval(mb, j, c.X[p], c.phi + ((size_t)j * NQ + p) * 6,
                               c.dphi + ((size_t)j * NQ + p) * 6, NULL);
    double *x = calloc(3 * (size_t)n, sizeof(double)), *xd = calloc(3 * (size_t)n, sizeof(double)),
           *xa = calloc(3 * (size_t)n, sizeof(double)), *g = calloc((size_t)n, sizeof(double)),
           *t = calloc((size_t)n, sizeof(double));
    unsigned long long seed = 77;
    /* random states in the families each order reaches (the runtime's convention: a family
     * unreachable at order m is exactly zero there) */
    const reissner_modeset *ms = &mb->set;
    for (int m = 1; m <= 2; m++)
        for (int j = 0; j < n; j++) {
            const reissner_mode *md = &mb->modes[j];
            int fo = ms->first_order[md->family];
            int reach = fo > 0 && fo <= m && ((m - fo) % 2 == 0);
            if (!reach || md->branch != 0) continue;
            double amp = (m == 1 ? 1e-3 : 1e-6) / (1 + md->k);
            x[(m - 1) * n + j] = tu_rand(&seed, -amp, amp);
            xd[(m - 1) * n + j] = md->omega * tu_rand(&seed, -amp, amp);
            xa[(m - 1) * n + j] = md->omega * md->omega * tu_rand(&seed, -amp, amp);
        }
    for (int nord = 2; nord <= 3; nord++) {
        c.nord = nord;
        c.x = x;
        c.xd = xd;
        c.xa = xa;
        rs_volterra_source_at(v, nord, x, xd, xa, 0.0, g);
        taylor(&c, t);
        double gmax = 0, emax = 0;
        for (int j = 0; j < n; j++) gmax = fmax(gmax, fabs(t[j]));
        for (int j = 0; j < n; j++) emax = fmax(emax, fabs(g[j] + t[j]));
        if (getenv("REISSNER_VERBOSE"))
            fprintf(stderr, "source %s order %d (%d modes): max |g| %.3e, max |g + [eps^n] r| %.3e (%.2e)\n",
                    strategy, nord, n, gmax, emax, emax / gmax);
        ck_assert(gmax > 0);
        ck_assert_msg(emax <= 1e-9 * gmax, "order %d: error %g of %g", nord, emax, gmax);
    }
    free(x);
    free(xd);
    free(xa);
    free(g);
    free(t);
    free(c.phi);
    free(c.dphi);
    rs_volterra_free(v);
    reissner_model_free(m);
}

START_TEST(source_planar)
{
    static const char *const kv[][2] = {{"excite.kind", "signal"}};
    source_case(kv, 1, "auto");
    source_case(kv, 1, "quadrature");
}
END_TEST

START_TEST(source_oblique)
{
    static const char *const kv[][2] = {{"string.twist", "free"}, {"excite.direction", "0, 1, 0.7"}};
    source_case(kv, 2, "fft");
}
END_TEST

/* The lazy chunks (volterra.c): a chunk silent so far saves only its start and regenerates its
 * order-1 slots when an input arriving in it forces the FOH replay.  Against every slot saved,
 * bit for bit: strikes that begin at every phase of the chunk (D = 4, M = 2: output samples fall
 * on phases 0 and 2; odd delays of the onset's first nonzero internal step reach 1 and 3 through
 * the FOH's ramp), each after a silence long enough for the cubic, orders 2 and 3. */
START_TEST(lazy_chunks_exact)
{
    enum { NL = 6000 };
    static double in[NL], ya[2][NL], yb[2][NL];
    for (int order = 2; order <= 3; order++) {
        reissner_scene s;
        char err[REISSNER_ERRLEN];
        reissner_scene_default(&s);
        tu_set(&s, "synth.order", order == 2 ? "2" : "3");
        tu_set(&s, "synth.modes", "16");
        tu_set(&s, "synth.source_interval", "4");
        tu_set(&s, "synth.oversample", "2");
        memset(in, 0, sizeof in);
        static const int onset[] = {0, 1201, 2402, 3603, 4805};
        for (int e = 0; e < 5; e++)
            for (int i = 0; i < 48 && onset[e] + i < NL; i++)
                in[onset[e] + i] = reissner_strike_force(i / 48000.0, 0.3, 1e-3);
        reissner_model *m;
        ck_assert_int_eq(reissner_model_create(&s, &m, err), REISSNER_OK);
        rs_volterra *va, *vb;
        ck_assert_int_eq(rs_volterra_create(m, &va, err), REISSNER_OK);
        ck_assert_int_eq(rs_volterra_create(m, &vb, err), REISSNER_OK);
        rs_volterra_lazy(vb, 0);
        memset(ya, 0, sizeof ya), memset(yb, 0, sizeof yb);
        double *oa[2] = {ya[0], ya[1]}, *ob[2] = {yb[0], yb[1]};
        unsigned long fa = 0, fb = 0;
        for (int t = 0; t < NL; t += 64) {
            double *pa[2] = {oa[0] + t, oa[1] + t}, *pb[2] = {ob[0] + t, ob[1] + t};
            rs_volterra_process(va, in + t, pa, NULL, NL - t < 64 ? NL - t : 64, &fa);
            rs_volterra_process(vb, in + t, pb, NULL, NL - t < 64 ? NL - t : 64, &fb);
        }
        ck_assert_uint_gt(rs_volterra_lazy(va, -1), 0); /* the regeneration was exercised */
        ck_assert_uint_eq(rs_volterra_lazy(vb, -1), 0);
        double peak = 0;
        for (int c = 0; c < 2; c++)
            for (int i = 0; i < NL; i++) {
                ck_assert_msg(ya[c][i] == yb[c][i], "order %d channel %d sample %d: %.17g vs %.17g",
                              order, c, i, ya[c][i], yb[c][i]);
                if (fabs(ya[c][i]) > peak) peak = fabs(ya[c][i]);
            }
        ck_assert(peak > 0);
        rs_volterra_free(va);
        rs_volterra_free(vb);
        reissner_model_free(m);
    }
}
END_TEST

Suite *vsource_suite(void)
{
    Suite *s = suite_create("vsource");
    TCase *tc = tcase_create("vsource");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, source_planar);
    tcase_add_test(tc, source_oblique);
    tcase_add_test(tc, lazy_chunks_exact);
    suite_add_tcase(s, tc);
    return s;
}

/* libreissner — linear modal model (MATH §4, D6; mode-set rule §6). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include "internal.h"
#include "reissner/modal.h"

#define MODAL_KMAX_LIMIT 100000

int reissner_component_is_cos(reissner_twist twist, int c)
{
    if (c == 0) return twist == REISSNER_TWIST_FREE;
    return c == 1 || c == 2;
}

reissner_family reissner_component_family(int c)
{
    switch (c) {
    case 0: return REISSNER_FAM_TORSION;
    case 1: return REISSNER_FAM_PLANE3;
    case 2: return REISSNER_FAM_PLANE2;
    case 3: return REISSNER_FAM_AXIAL;
    case 4: return REISSNER_FAM_PLANE2;
    default: return REISSNER_FAM_PLANE3;
    }
}

int reissner_family_parity(reissner_family f)
{
    /* x2-mirror flips (a1, a3, b2); x3-mirror flips (a1, a2, b3). */
    switch (f) {
    case REISSNER_FAM_AXIAL: return 0;
    case REISSNER_FAM_PLANE2: return 1;
    case REISSNER_FAM_PLANE3: return 2;
    default: return 3;
    }
}

/* Parity classes reached at order n: S_1 = the input families' classes, S_n = S_{n−1} ⊕ S_1
 * (MATH §5). */
unsigned reissner_parity_classes(unsigned input_families, int order)
{
    unsigned s1 = 0, sn;
    for (int f = 0; f < REISSNER_NFAM; f++)
        if (input_families & (1u << f)) s1 |= 1u << reissner_family_parity((reissner_family)f);
    sn = s1;
    for (int n = 2; n <= order; n++) {
        unsigned next = 0;
        for (int a = 0; a < 4; a++)
            if (sn & (1u << a))
                for (int c = 0; c < 4; c++)
                    if (s1 & (1u << c)) next |= 1u << (a ^ c);
        sn = next;
    }
    return order >= 1 ? sn : 0u;
}

int reissner_mode_reached(const reissner_modal *mb, unsigned input_families, int j, int order)
{
    if (!mb || j < 0 || j >= mb->n || order < 1) return 0;
    const reissner_mode *md = &mb->modes[j];
    const unsigned cls = 1u << reissner_family_parity(md->family);
    return (reissner_parity_classes(input_families, order) & cls) && md->k <= order * mb->set.Kfeed;
}

const char *reissner_family_name(reissner_family f)
{
    static const char *names[] = {"axial", "plane2", "plane3", "torsion"};
    return (f >= 0 && f < REISSNER_NFAM) ? names[f] : "?";
}

unsigned reissner_input_families(reissner_load_type type, const double d[3])
{
    unsigned m = 0;
    if (!d) return 0;
    if (type == REISSNER_LOAD_FORCE) {
        if (d[0] != 0) m |= 1u << REISSNER_FAM_AXIAL;
        if (d[1] != 0) m |= 1u << REISSNER_FAM_PLANE2;
        if (d[2] != 0) m |= 1u << REISSNER_FAM_PLANE3;
    } else {
        if (d[0] != 0) m |= 1u << REISSNER_FAM_TORSION;
        if (d[1] != 0) m |= 1u << REISSNER_FAM_PLANE3;
        if (d[2] != 0) m |= 1u << REISSNER_FAM_PLANE2;
    }
    return m;
}

/* The 2x2 PLANE block (D6): M = diag(m1, m2), K = [[k11, k12], [k12, k22]], k12 = ∓κq. */
static void plane_block(const reissner_beam *b, reissner_family f, int k, double M[2], double K[3])
{
    double q = k * RS_PI / b->L;
    double s = (f == REISSNER_FAM_PLANE2) ? -1.0 : 1.0;
    M[0] = b->J[3];
    M[1] = b->J[1];
    K[0] = b->Sigma[4] * q * q;
    K[1] = s * b->kappa * q;
    K[2] = b->Sigma[1] * q * q + b->lambda * b->kappa;
}

int reissner_block_omegas(const reissner_beam *b, reissner_family f, int k, double omega[2])
{
    if (!b || !omega || k < 0) return 0;
    double q = k * RS_PI / b->L;
    if (f == REISSNER_FAM_AXIAL) {
        if (k < 1) return 0;
        omega[0] = q * sqrt(b->Sigma[3] / b->J[3]);
        return 1;
    }
    if (f == REISSNER_FAM_TORSION) {
        if (k < (b->twist == REISSNER_TWIST_FREE ? 0 : 1)) return 0;
        omega[0] = q * sqrt(b->Sigma[0] / b->J[0]);
        return 1;
    }
    double M[2], K[3];
    plane_block(b, f, k, M, K);
    if (k == 0) { /* constant a: pure shear, ω² = λκ/(ρ Ia) */
        omega[0] = sqrt(K[2] / M[1]);
        return 1;
    }
    /* m1 m2 ω⁴ − (m1 k22 + m2 k11) ω² + det K = 0; small root from the product of the roots. */
    double tr = M[0] * K[2] + M[1] * K[0];
    double det = K[0] * K[2] - K[1] * K[1];
    double mm = M[0] * M[1];
    double disc = sqrt(fmax(tr * tr - 4.0 * mm * det, 0.0));
    double big = (tr + disc) / (2.0 * mm);
    double small = det / (mm * big);
    omega[0] = sqrt(small);
    omega[1] = sqrt(big);
    return 2;
}

static double main_omega(const reissner_beam *b, reissner_family f, int k)
{
    double w[2];
    int n = reissner_block_omegas(b, f, k, w);
    if (n == 0) return 0;
    if (f == REISSNER_FAM_PLANE2 || f == REISSNER_FAM_PLANE3) return k == 0 ? INFINITY : w[0];
    return w[0];
}

reissner_status reissner_modeset_rule(const reissner_beam *b, unsigned input_families, int order,
                                      double cutoff_hz, int modes_cap, int cap, int all_families,
                                      reissner_modeset *ms, char *err)
{
    reissner_status st;
    if (!b || !ms) return rs_error(err, REISSNER_EINVAL, "modeset: NULL argument");
    if (order < 1 || order > 9)
        return rs_error(err, REISSNER_EINVAL, "synth.order = %d is out of range (accepted: 1 to 9)",
                        order);
    if ((st = rs_check_range(err, "synth.cutoff", cutoff_hz, 1.0, 1e7))) return st;
    if (modes_cap < 0 || modes_cap > MODAL_KMAX_LIMIT)
        return rs_error(err, REISSNER_EINVAL, "synth.modes = %d is out of range (0 to %d)",
                        modes_cap, MODAL_KMAX_LIMIT);
    if (cap < 0 || cap > MODAL_KMAX_LIMIT)
        return rs_error(err, REISSNER_EINVAL, "reference.cap = %d is out of range (0 to %d)", cap,
                        MODAL_KMAX_LIMIT);
    if (!(input_families & 0xFu))
        return rs_error(err, REISSNER_EINVAL, "excite.direction reaches no family (zero load)");
    memset(ms, 0, sizeof *ms);
    ms->omega_cut = 2.0 * RS_PI * cutoff_hz;

    for (int f = 0; f < REISSNER_NFAM; f++) ms->first_order[f] = 0;
    for (int n = 1; n <= order; n++) {
        unsigned sn = reissner_parity_classes(input_families, n);
        for (int f = 0; f < REISSNER_NFAM; f++)
            if (!ms->first_order[f] && (sn & (1u << reissner_family_parity((reissner_family)f))))
                ms->first_order[f] = n;
    }
    /* Families carrying the input: K_f from the cutoff on the main branch. */
    int K = 0;
    for (int f = 0; f < REISSNER_NFAM; f++) {
        ms->kmax[f] = -1;
        if (ms->first_order[f] != 1) continue;
        int k = 1;
        while (main_omega(b, (reissner_family)f, k) < ms->omega_cut) {
            if (++k > MODAL_KMAX_LIMIT)
                return rs_error(err, REISSNER_EINVAL,
                                "synth.cutoff = %g Hz keeps more than %d %s modes (set synth.modes "
                                "or lower the cutoff)",
                                cutoff_hz, MODAL_KMAX_LIMIT, reissner_family_name((reissner_family)f));
        }
        int kf = k - 1;
        /* A family that carries the input keeps at least its first mode, quasi-static when it
         * lies above the cutoff (a short or stiff bar): its residual flexibility is the whole
         * response then, where an empty set would render silence without a word. */
        if (kf < 1) kf = 1;
        if (modes_cap > 0 && kf > modes_cap) kf = modes_cap;
        ms->kmax[f] = kf;
        if (kf > K) K = kf;
    }
    ms->K = K;
    ms->Kfeed = K;
    for (int f = 0; f < REISSNER_NFAM; f++) {
        if (ms->first_order[f] == 1) continue;
        int n = ms->first_order[f];
        if (!n && all_families) n = order;
        if (!n) continue;
        int kf = n * K;
        if (cap > 0 && kf > cap) kf = cap;
        ms->kmax[f] = kf;
    }
    return REISSNER_OK;
}

/* Mass normalisation factor ∫0^L trig² dX. */
static double trig_norm(const reissner_beam *b, int k, int is_cos)
{
    return (k == 0 && is_cos) ? b->L : 0.5 * b->L;
}

reissner_status reissner_modal_build(reissner_modal *mb, const reissner_beam *b,
                                     const reissner_modeset *set, char *err)
{
    memset(mb, 0, sizeof *mb);
    mb->beam = *b;
    mb->set = *set;
    int cap = 0;
    for (int f = 0; f < REISSNER_NFAM; f++)
        if (set->kmax[f] >= 0) cap += 2 * (set->kmax[f] + 1);
    mb->modes = calloc(cap > 0 ? (size_t)cap : 1, sizeof *mb->modes);
    if (!mb->modes) return rs_error(err, REISSNER_ENOMEM, "modal: out of memory (%d modes)", cap);

    gsl_error_handler_t *old = gsl_set_error_handler_off();
    gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc(2);
    gsl_matrix *A = gsl_matrix_alloc(2, 2), *B = gsl_matrix_alloc(2, 2), *V = gsl_matrix_alloc(2, 2);
    gsl_vector *ev = gsl_vector_alloc(2);
    reissner_status st = REISSNER_OK;
    if (!ws || !A || !B || !V || !ev) {
        st = rs_error(err, REISSNER_ENOMEM, "modal: out of memory");
        goto done;
    }
    int n = 0;
    for (int f = 0; f < REISSNER_NFAM; f++) {
        for (int k = 0; k <= set->kmax[f]; k++) {
            double q = k * RS_PI / b->L;
            if (f == REISSNER_FAM_AXIAL || f == REISSNER_FAM_TORSION) {
                double w[2];
                if (!reissner_block_omegas(b, (reissner_family)f, k, w)) continue;
                int c = (f == REISSNER_FAM_AXIAL) ? 3 : 0;
                reissner_mode *m = &mb->modes[n++];
                m->family = (reissner_family)f;
                m->branch = REISSNER_BRANCH_MAIN;
                m->k = k;
                m->q = q;
                m->omega = w[0];
                m->coef[c] =
                    1.0 / sqrt(b->J[c] * trig_norm(b, k, reissner_component_is_cos(b->twist, c)));
                continue;
            }
            /* PLANE2: (b2, a3) = components (4, 2); PLANE3: (b3, a2) = (5, 1). */
            int cb = (f == REISSNER_FAM_PLANE2) ? 4 : 5, ca = (f == REISSNER_FAM_PLANE2) ? 2 : 1;
            double M[2], K[3];
            plane_block(b, (reissner_family)f, k, M, K);
            if (k == 0) {
                reissner_mode *m = &mb->modes[n++];
                m->family = (reissner_family)f;
                m->branch = REISSNER_BRANCH_SHEAR;
                m->k = 0;
                m->q = 0;
                m->omega = sqrt(K[2] / M[1]);
                m->coef[ca] = 1.0 / sqrt(M[1] * b->L);
                continue;
            }
            /* Generalised symmetric eigenproblem K v = ω² M v (GSL), scaled to unit mass. */
            gsl_matrix_set(A, 0, 0, K[0]);
            gsl_matrix_set(A, 0, 1, K[1]);
            gsl_matrix_set(A, 1, 0, K[1]);
            gsl_matrix_set(A, 1, 1, K[2]);
            gsl_matrix_set(B, 0, 0, M[0]);
            gsl_matrix_set(B, 0, 1, 0.0);
            gsl_matrix_set(B, 1, 0, 0.0);
            gsl_matrix_set(B, 1, 1, M[1]);
            if (gsl_eigen_gensymmv(A, B, ev, V, ws) != GSL_SUCCESS) {
                st = rs_error(err, REISSNER_ENUM, "modal: eigensolver failed for %s k = %d",
                              reissner_family_name((reissner_family)f), k);
                goto done;
            }
            gsl_eigen_gensymmv_sort(ev, V, GSL_EIGEN_SORT_VAL_ASC);
            for (int br = 0; br < 2; br++) {
                double lam = gsl_vector_get(ev, br);
                double vb = gsl_matrix_get(V, 0, br), va = gsl_matrix_get(V, 1, br);
                double mass = (M[0] * vb * vb + M[1] * va * va) * 0.5 * b->L;
                double s = 1.0 / sqrt(mass);
                /* sign: bending branch with positive translation, shear with positive rotation */
                double lead = br == 0 ? vb : va;
                if (lead < 0) s = -s;
                if (!(lam > 0) || !isfinite(s)) {
                    st = rs_error(err, REISSNER_ENUM,
                                  "modal: non-positive eigenvalue %g for %s k = %d", lam,
                                  reissner_family_name((reissner_family)f), k);
                    goto done;
                }
                reissner_mode *m = &mb->modes[n++];
                m->family = (reissner_family)f;
                m->branch = br ? REISSNER_BRANCH_SHEAR : REISSNER_BRANCH_MAIN;
                m->k = k;
                m->q = q;
                m->omega = sqrt(lam);
                m->coef[cb] = vb * s;
                m->coef[ca] = va * s;
            }
        }
    }
    mb->n = n;
    mb->n_dynamic = 0;
    for (int j = 0; j < n; j++) {
        reissner_mode *m = &mb->modes[j];
        m->sigma = b->sigma0 + b->sigma1 * m->omega * m->omega;
        m->dynamic = m->omega < set->omega_cut;
        mb->n_dynamic += m->dynamic;
    }
done:
    gsl_vector_free(ev);
    gsl_matrix_free(V);
    gsl_matrix_free(B);
    gsl_matrix_free(A);
    if (ws) gsl_eigen_gensymmv_free(ws);
    gsl_set_error_handler(old);
    if (st != REISSNER_OK) reissner_modal_free(mb);
    return st;
}

void reissner_modal_free(reissner_modal *mb)
{
    if (!mb) return;
    free(mb->modes);
    mb->modes = NULL;
    mb->n = 0;
}

void reissner_mode_eval(const reissner_modal *mb, int j, double X, double phi[6], double dphi[6],
                        double ddphi[6])
{
    if (!mb || j < 0 || j >= mb->n) { /* out of range: NaN, never a read past the modes */
        for (int i = 0; i < 6; i++) {
            if (phi) phi[i] = NAN;
            if (dphi) dphi[i] = NAN;
            if (ddphi) ddphi[i] = NAN;
        }
        return;
    }
    const reissner_mode *m = &mb->modes[j];
    double s = sin(m->q * X), c = cos(m->q * X), q = m->q;
    for (int i = 0; i < 6; i++) {
        double a = m->coef[i];
        int isc = reissner_component_is_cos(mb->beam.twist, i);
        if (phi) phi[i] = a * (isc ? c : s);
        if (dphi) dphi[i] = a * q * (isc ? -s : c);
        if (ddphi) ddphi[i] = -a * q * q * (isc ? c : s);
    }
}

double reissner_mode_project_load(const reissner_modal *mb, int j, reissner_load_type type,
                                  const double d[3], double xe, double w)
{
    if (!mb || !d || j < 0 || j >= mb->n) return NAN;
    int off = (type == REISSNER_LOAD_FORCE) ? 3 : 0;
    double L = mb->beam.L, Xe = xe * L;
    double phi[6];
    if (w <= 0) {
        reissner_mode_eval(mb, j, Xe, phi, NULL, NULL);
        return phi[off] * d[0] + phi[off + 1] * d[1] + phi[off + 2] * d[2];
    }
    /* Raised-cosine window of width W = wL and unit integral: (1 + cos(2π s/W))/W, |s| < W/2.
     * Gauss–Legendre on its support, with enough points for the oscillation of φ_j. */
    double W = w * L;
    size_t npts = 32 + (size_t)(2.0 * mb->modes[j].q * W / RS_PI);
    double *xg = malloc(npts * sizeof(double)), *wg = malloc(npts * sizeof(double));
    if (!xg || !wg) {
        free(xg);
        free(wg);
        return NAN;
    }
    rs_gauss_legendre((int)npts, -0.5 * W, 0.5 * W, xg, wg);
    double sum = 0;
    for (size_t i = 0; i < npts; i++) {
        double xi = xg[i], wi = wg[i];
        reissner_mode_eval(mb, j, Xe + xi, phi, NULL, NULL);
        double win = (1.0 + cos(2.0 * RS_PI * xi / W)) / W;
        sum += wi * win * (phi[off] * d[0] + phi[off + 1] * d[1] + phi[off + 2] * d[2]);
    }
    free(xg);
    free(wg);
    return sum;
}

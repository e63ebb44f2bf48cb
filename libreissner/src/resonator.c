/* libreissner — exact discretisation of one modal resonator (D8; MATH §5, §6).
 *
 * Formulation.  In the step-scaled time τ = t/h with state (x, y = h·ẋ) the resonator reads
 *   d/dτ (x, y) = M (x, y) + (0, h² g),   M = [[0, 1], [−w, −2u]],   u = σh, w = (ωh)²,
 * with eigenvalues a, b = −u ± ρ, ρ² = z = u² − w (real for z > 0, a complex pair for z < 0).
 * For an entire function f, f(M) = α_f I + β_f M with β_f = f[a, b], the divided difference, and
 *   f(M) e2 = (f[a, b], (x f)[a, b]).
 * Hence, with φ1(x) = (eˣ − 1)/x, φ2(x) = (eˣ − 1 − x)/x², ψ = φ1 − φ2 = ((x − 1)eˣ + 1)/x²,
 *   Φ   = [[α0, h β0], [−ω² h β0, Φ3]],  α0 = e^{−u}(C + uS), β0 = e^{−u} S, Φ3 = e^{−u}(C − uS),
 *         C = cosh √z, S = sinh(√z)/√z (entire in z, valid for both signs),
 *   ZOH  γ0 = (h² φ1[a,b], h β0),                                     γ1 = 0,
 *   FOH  γ0 = (h² ψ[a,b], h (xψ)[a,b]),                               γ1 = (h² φ2[a,b], h φ1[a,b]),
 * using x φ1 = eˣ − 1, x φ2 = φ1 − 1, x ψ = eˣ − φ1 (so (xψ)[a,b] = β0 − φ1[a,b]; that difference
 * is formed only where it cannot cancel systematically — for real roots and σh ≫ 1 both terms are
 * ≈ 1/(2ρ) — and (xψ)[a,b] is evaluated directly there).  FOH with g0 = g1 equals ZOH.
 *
 * Evaluation (all in long double), chosen so that no formula cancels except where the
 * coefficient itself passes through zero as a function of (ω, σ, h):
 *  (M) |z| ≤ 1 — near-critical damping of any u, small ωh and σh, ω = 0 with σh ≤ 1, σ = 0 with
 *      ωh ≤ 1.  Midpoint expansion f[−u+ρ, −u−ρ] = Σ_j f^{(2j+1)}(−u) z^j/(2j+1)!, an entire
 *      function of z with no branch: C, S are their Taylor series, and for φ1, ψ the derivatives
 *      are the moments J_n(u) = ∫₀¹ sⁿ e^{−us} ds (φ1^{(n)}(−u) = J_n, ψ^{(n)}(−u) = J_{n+1}),
 *      computed without cancellation (positive series + downward recursion, or the upward
 *      recursion when u ≥ 2n).  φ2[a,b] = φ1[a,b] − ψ[a,b] loses at most a factor ~3 here.
 *  (E) z > 1, real eigenvalues a = −w/(u+ρ) (no cancellation), b = −(u+ρ), a − b = 2ρ ≥ 2:
 *      divided differences (f(a) − f(b))/(2ρ) written with e^{a}, e^{b} only (e^{−u}·cosh would
 *      overflow and cancel for big σh; e^{b} may underflow to 0, harmlessly).  When a ≤ −1
 *      (near-critical with large u: f(a) ≈ f(b) for the 1/x-like tails of φ_k) the rational parts
 *      are split off and taken in closed form: φ1 = eˣ/x − 1/x with (−1/x)[a,b] = 1/w, etc.
 *  (E) z < −1, complex pair, θ = √−z ≥ 1: f[a, ā] = Im f(a)/θ with the same split; closed forms
 *      in cos θ, sin θ, e^{−u}.
 * Measured against 150-digit references (about 2000 random and edge cases, σh up to 2e8, ωh up to
 * 1e6): every coefficient within 2 ulp of its own value for ωh ≤ 100, except at a genuine zero
 * crossing of the coefficient (e.g. Φ3 = e^{−u}(1 − u) at σ = ω, u = 1), where the error stays a
 * few ulp of its terms.  For ωh ≫ 1 the phase θ = ωh carries the long-double rounding of the
 * product, ~5e-20·θ rad (5e-17 at ωh = 1e3).  Where long double is only double the same
 * formulas lose at most a small factor (phase error then ~1e-16·θ).
 *
 * Beyond D8: returns REISSNER_ENUM (with a message) if a weight is not representable in double
 * (e.g. h²/2 for ω = σ = 0, h = 1e300); the coefficients then are not written. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "internal.h"
#include "reissner/resonator.h"

typedef long double ld;

#define RES_JTERMS 13                    /* terms j = 0..12 of the z-series, |z| ≤ 1: 1/25! */
#define RES_NMOM (2 * RES_JTERMS + 1)    /* moments J_0 .. J_{2·12+2} */

/* J_n(u) = ∫₀¹ sⁿ e^{−us} ds for n = 0..nmax (u ≥ 0), without cancellation. */
static void res_moments(ld u, int nmax, ld *J)
{
    ld eu = expl(-u);
    int n;
    if (u >= 2.0L * nmax) {
        /* Upward: J_n = (n J_{n−1} − e^{−u})/u; the error shrinks by n/u ≤ 1/2 per step and
         * e^{−u} ≪ n J_{n−1} ≈ n!/uⁿ when u ≥ 2n. */
        J[0] = -expm1l(-u) / u;
        for (n = 1; n <= nmax; n++) J[n] = (n * J[n - 1] - eu) / u;
    } else {
        /* J_N = e^{−u} Σ_m u^m N!/(m+N+1)!, positive terms (≤ ~u + 40 of them), then downward
         * J_{n−1} = (u J_n + e^{−u})/n, a sum of positive terms. */
        ld t = 1.0L / (nmax + 1), s = t;
        int m;
        for (m = 1; m < 100000; m++) {
            t *= u / (m + nmax + 1);
            s += t;
            if (t <= s * 1e-22L) break;
        }
        J[nmax] = eu * s;
        for (n = nmax; n >= 1; n--) J[n - 1] = (u * J[n] + eu) / n;
    }
}

/* φ1, φ2, ψ at a real x ≤ 0, accurate to a few ulp (Taylor series for |x| < 1). */
static ld res_phi1(ld x)
{
    if (fabsl(x) < 1.0L) {
        ld t = 1.0L, s = 1.0L;
        int k;
        for (k = 1; k < 30; k++) {
            t *= x / (k + 1);
            s += t;
        }
        return s;
    }
    return expm1l(x) / x;
}

static ld res_phi2(ld x)
{
    if (fabsl(x) < 1.0L) {
        ld t = 0.5L, s = 0.5L;
        int k;
        for (k = 1; k < 30; k++) {
            t *= x / (k + 2);
            s += t;
        }
        return s;
    }
    return (expm1l(x) - x) / (x * x);
}

static ld res_psi(ld x)
{
    if (fabsl(x) < 1.0L) {
        /* ψ = Σ x^k (k+1)/(k+2)! */
        ld t = 0.5L, s = 0.5L; /* t = x^k/(k+2)! */
        int k;
        for (k = 1; k < 30; k++) {
            t *= x / (k + 2);
            s += t * (k + 1);
        }
        return s;
    }
    return ((x - 1.0L) * expl(x) + 1.0L) / (x * x);
}

/* xψ(x) = eˣ − φ1(x) = ((x − 1)eˣ + 1)/x at a real x ≤ 0. */
static ld res_xpsi(ld x)
{
    if (fabsl(x) < 1.0L) return x * res_psi(x);
    return ((x - 1.0L) * expl(x) + 1.0L) / x;
}

/* The scaled quantities of the header comment. */
typedef struct {
    ld alpha0, beta0, phi3;      /* Φ entries (scaled) */
    ld dphi1, dphi2, dpsi, dxpsi; /* φ1[a,b], φ2[a,b], ψ[a,b], (xψ)[a,b] = β0 − φ1[a,b] */
} res_coef;

static void res_series(ld u, ld z, res_coef *c)
{
    ld J[RES_NMOM + 1];
    ld C = 0, S = 0, P1 = 0, Ppsi = 0, zj = 1.0L, f2 = 1.0L; /* f2 = (2j)! */
    ld eu = expl(-u);
    int j;
    res_moments(u, RES_NMOM, J);
    for (j = 0; j < RES_JTERMS; j++) {
        ld f3 = f2 * (2 * j + 1); /* (2j+1)! */
        C += zj / f2;
        S += zj / f3;
        P1 += zj / f3 * J[2 * j + 1];
        Ppsi += zj / f3 * J[2 * j + 2];
        zj *= z;
        f2 = f3 * (2 * j + 2);
    }
    c->beta0 = eu * S;
    c->alpha0 = eu * (C + u * S);
    c->phi3 = eu * (C - u * S);
    c->dphi1 = P1;
    c->dpsi = Ppsi;
    c->dphi2 = P1 - Ppsi;
    c->dxpsi = c->beta0 - P1;
}

static void res_real(ld u, ld w, ld z, res_coef *c)
{
    ld rho = sqrtl(z), sum = u + rho, two = 2.0L * rho;
    ld a = -w / sum, b = -sum;
    ld ea = expl(a), eb = expl(b);
    c->beta0 = -ea * expm1l(-two) / two;
    c->alpha0 = (-b * ea + a * eb) / two;
    c->phi3 = (a * ea - b * eb) / two;
    if (a > -1.0L) {
        c->dphi1 = (res_phi1(a) - res_phi1(b)) / two;
        c->dphi2 = (res_phi2(a) - res_phi2(b)) / two;
        c->dpsi = (res_psi(a) - res_psi(b)) / two;
        c->dxpsi = (res_xpsi(a) - res_xpsi(b)) / two;
    } else {
        /* Split off the rational parts: (1/x)[a,b] = −1/w, (1/x²)[a,b] = 2u/w². */
        ld w2 = w * w;
        c->dphi1 = (ea / a - eb / b) / two + 1.0L / w;
        c->dphi2 = (ea / (a * a) - eb / (b * b)) / two + (w - 2.0L * u) / w2;
        c->dpsi = (ea * (a - 1.0L) / (a * a) - eb * (b - 1.0L) / (b * b)) / two + 2.0L * u / w2;
        c->dxpsi = (ea * (a - 1.0L) / a - eb * (b - 1.0L) / b) / two - 1.0L / w;
    }
}

static void res_complex(ld u, ld w, ld z, res_coef *c)
{
    ld th = sqrtl(-z), eu = expl(-u), co = cosl(th), sn = sinl(th), sth = sn / th;
    ld w2 = w * w;
    /* Im(e^a/a²)/θ with a = −u + iθ, |a|² = w. */
    ld e2 = eu * (2.0L * u * co + (u * u - th * th) * sth);
    c->beta0 = eu * sth;
    c->alpha0 = eu * (co + u * sth);
    c->phi3 = eu * (co - u * sth);
    c->dphi1 = (1.0L - c->alpha0) / w;                    /* (eˣ/x)[a,ā] = −α0/w */
    c->dphi2 = (w - 2.0L * u + e2) / w2;
    c->dpsi = (2.0L * u - w * c->alpha0 - e2) / w2;
    c->dxpsi = c->beta0 - c->dphi1;
}

static reissner_status res_bad(char *err, const char *what, double v, const char *range)
{
    if (err)
        snprintf(err, REISSNER_ERRLEN, "resonator: %s = %.17g is out of range (must be %s)", what,
                 v, range);
    return REISSNER_EINVAL;
}

reissner_status reissner_resonator_design(double omega, double sigma, double h,
                                          reissner_hold hold, reissner_resonator *r, char *err)
{
    res_coef c;
    ld u, w, z, hl = h, ol = omega;
    double out[8];
    int i;

    if (!(isfinite(omega) && omega >= 0))
        return res_bad(err, "omega", omega, "finite and >= 0");
    if (!(isfinite(sigma) && sigma >= 0))
        return res_bad(err, "sigma", sigma, "finite and >= 0");
    if (!(isfinite(h) && h > 0)) return res_bad(err, "h", h, "finite and > 0");
    if (hold != REISSNER_HOLD_ZOH && hold != REISSNER_HOLD_FOH) {
        if (err)
            snprintf(err, REISSNER_ERRLEN,
                     "resonator: hold = %d is out of range (must be REISSNER_HOLD_ZOH = %d or "
                     "REISSNER_HOLD_FOH = %d)",
                     (int)hold, (int)REISSNER_HOLD_ZOH, (int)REISSNER_HOLD_FOH);
        return REISSNER_EINVAL;
    }
    if (!r) {
        if (err) snprintf(err, REISSNER_ERRLEN, "resonator: r is NULL (must point to storage)");
        return REISSNER_EINVAL;
    }

    u = (ld)sigma * hl;
    w = (ol * hl) * (ol * hl);
    /* z = u² − w without cancellation: (σ − ω) is exact or correctly rounded in long double. */
    z = (((ld)sigma - ol) * hl) * (((ld)sigma + ol) * hl);
    if (fabsl(z) <= 1.0L)
        res_series(u, z, &c);
    else if (z > 0)
        res_real(u, w, z, &c);
    else
        res_complex(u, w, z, &c);

    out[0] = (double)c.alpha0;
    out[1] = (double)(hl * c.beta0);
    out[2] = (double)(-(ol * ol * hl) * c.beta0);
    out[3] = (double)c.phi3;
    if (hold == REISSNER_HOLD_ZOH) {
        out[4] = (double)(hl * hl * c.dphi1);
        out[5] = (double)(hl * c.beta0);
        out[6] = 0.0;
        out[7] = 0.0;
    } else {
        out[4] = (double)(hl * hl * c.dpsi);
        out[5] = (double)(hl * c.dxpsi);
        out[6] = (double)(hl * hl * c.dphi2);
        out[7] = (double)(hl * c.dphi1);
    }
    for (i = 0; i < 8; i++) {
        if (!isfinite(out[i])) {
            if (err)
                snprintf(err, REISSNER_ERRLEN,
                         "resonator: a step weight overflows double for omega = %.17g, "
                         "sigma = %.17g, h = %.17g (h is too large for this mode)",
                         omega, sigma, h);
            return REISSNER_ENUM;
        }
    }
    for (i = 0; i < 4; i++) r->phi[i] = out[i];
    r->g0[0] = out[4];
    r->g0[1] = out[5];
    r->g1[0] = out[6];
    r->g1[1] = out[7];
    return REISSNER_OK;
}

/* The polynomial-hold moments of one step (D12):
 *   Γ_r = ∫0^h e^{A(h−τ)} e2 (τ/h)^r dτ,  r = 0..3,  A = [[0, 1], [−ω², −2σ]],
 * with Φ = e^{Ah}, from the exponential of the Van Loan augmented matrix
 *   B = [[hA, h e2 e_w0ᵀ], [0, S]],  S the shift w0′ = w1, w1′ = w2, w2′ = w3, w3′ = 0,
 * whose block exp(B)[0:2, 2 + r] is the response to the input s^r / r! (s = τ/h).  The
 * exponential by scaling and squaring of a degree-18 Taylor polynomial (‖B/2^q‖ ≤ 1/2): every
 * regime alike (ω = 0, σ = 0, over-damped), accurate to a few ulp of ‖Γ‖ for ωh ≲ 30.  No
 * allocation (retunes call it). */
reissner_status rs_resonator_moments(double omega, double sigma, double h, double phi[4],
                                     double gam[4][2], char *err)
{
    if (!(isfinite(omega) && omega >= 0)) return res_bad(err, "omega", omega, "finite and >= 0");
    if (!(isfinite(sigma) && sigma >= 0)) return res_bad(err, "sigma", sigma, "finite and >= 0");
    if (!(isfinite(h) && h > 0)) return res_bad(err, "h", h, "finite and > 0");
    enum { NB = 6 };
    double B[NB][NB] = {{0}}, E[NB][NB], T[NB][NB], P[NB][NB];
    /* balanced coordinates X = (d x, ẋ), d = max(ω, 1/h): the blocks are O(ωh, σh, 1) */
    const double d = fmax(omega, 1.0 / h);
    B[0][1] = d * h;
    B[1][0] = -omega * (omega / d) * h;
    B[1][1] = -2.0 * sigma * h;
    B[1][2] = h;
    B[2][3] = B[3][4] = B[4][5] = 1.0;
    double nrm = 0;
    for (int i = 0; i < NB; i++) {
        double r = 0;
        for (int j = 0; j < NB; j++) r += fabs(B[i][j]);
        if (r > nrm) nrm = r;
    }
    int q = 0;
    while (nrm > 0.5 && q < 200) nrm *= 0.5, q++;
    const double sc = ldexp(1.0, -q);
    for (int i = 0; i < NB; i++)
        for (int j = 0; j < NB; j++) B[i][j] *= sc;
    /* E = Σ_{k ≤ 18} B^k / k! (Horner) */
    for (int i = 0; i < NB; i++)
        for (int j = 0; j < NB; j++) E[i][j] = i == j;
    for (int k = 18; k >= 1; k--) {
        for (int i = 0; i < NB; i++)
            for (int j = 0; j < NB; j++) {
                double s = 0;
                for (int l = 0; l < NB; l++) s += B[i][l] * E[l][j];
                T[i][j] = s / k + (i == j);
            }
        memcpy(E, T, sizeof E);
    }
    for (int s = 0; s < q; s++) {
        for (int i = 0; i < NB; i++)
            for (int j = 0; j < NB; j++) {
                double a = 0;
                for (int l = 0; l < NB; l++) a += E[i][l] * E[l][j];
                P[i][j] = a;
            }
        memcpy(E, P, sizeof E);
    }
    const double fact[4] = {1, 1, 2, 6};
    for (int r = 0; r < 4; r++) {
        gam[r][0] = fact[r] * E[0][2 + r] / d;
        gam[r][1] = fact[r] * E[1][2 + r];
    }
    phi[0] = E[0][0], phi[1] = E[0][1] / d, phi[2] = E[1][0] * d, phi[3] = E[1][1];
    for (int r = 0; r < 4; r++)
        if (!isfinite(gam[r][0]) || !isfinite(gam[r][1]))
            return rs_error(err, REISSNER_ENUM,
                            "resonator: a hold moment overflows double for omega = %.17g, sigma = "
                            "%.17g, h = %.17g",
                            omega, sigma, h);
    return REISSNER_OK;
}

/* libreissner — SE(3) / se(3) utilities (MATH §1, D1, D2).
 *
 * Everything is expressed through a handful of scalar functions of θ = |a| (t = θ²):
 *   F1 = sin θ/θ,                 C1 = c1 = (1 − cos θ)/θ²,      C2 = c2 = (θ − sin θ)/θ³,
 *   C3 = c3 = (θ² + 2 cos θ − 2)/(2θ⁴),   C4 = c4 = (2θ − 3 sin θ + θ cos θ)/(2θ⁵)     (D2),
 *   E1 = (1/θ) dc1/dθ = 2c3 − c2 = (θ sin θ + 2 cos θ − 2)/θ⁴,
 *   E4 = (1/θ) dc4/dθ = (15 sin θ − 8θ − 7θ cos θ − θ² sin θ)/(2θ⁷),
 *   EE1 = (1/θ) dE1/dθ = (θ² cos θ − 5θ sin θ + 8(1 − cos θ))/θ⁶,
 *   DI = (1 − (θ/2) cot(θ/2))/θ²   (the â² coefficient of V⁻¹).
 * The derivative identities used below: (1/θ) dc2/dθ = −2 c4, (1/θ) dF1/dθ = −(c1 − c2),
 * c3 θ² = ½ − c1, c2 − c4 θ² = ½ (c1 − c2).
 * Each function is its Taylor series in t (exact rational coefficients rounded to double) below a
 * switch angle, and its closed form above.  The closed forms lose about eps/θ^(2k) to
 * cancellation near 0; the series lose accuracy as θ grows (alternating terms).  Each switch angle
 * is where the two error curves cross, found offline (relative error against 50-digit values on
 * 2·10⁴ angles in [0.5, 6]) and checked by tests/test_se3.c; worst relative error (units of
 * DBL_EPSILON) within a relative 5e-4 of the switch, measured by the test:
 *   function  switch θ   series just below / closed form just above
 *   F1        1.25       0.48 / 0.58  (closed form has no cancellation; the series avoids 0/0)
 *   C1        2.0        0.76 / 1.48  (likewise: 1 − cos θ is evaluated as 2 sin²(θ/2))
 *   C2        2.5        0.79 / 0.85
 *   C3        3.0        0.95 / 1.26  (only exported, by reissner_se3_coefficients)
 *   C4        4.0        1.11 / 1.87
 *   E1        3.25       1.52 / 1.44
 *   E4        5.0        1.98 / 2.39
 *   EE1       4.25       1.99 / 2.19
 *   DI        2.25       0.60 / 1.67  (series radius 2π; all its terms are positive)
 * Over all of [0, 6] every function stays within 3.1 eps.  (The 6x6 and 4x4 results are far less
 * sensitive: each c_k multiplies θ^k, so normwise they stay at a few eps for any switch angle in
 * [0.5, 5]; below ~0.3 the closed forms show there too.)
 * Number of series terms: the full table length makes the dropped tail < 0.05 ulp at the switch
 * angle; for t ≤ 0.01 five terms and for t ≤ 0.25 eight terms already do (same criterion).
 *
 * Block structure (dual-number view: ad_u = â + ε b̂, so f(ad_u) = f(â) + ε Df(â)[b̂]):
 *   A(a)   = I − c1 â + c2 â² = F1 I + c2 a aᵀ − c1 â,
 *   Q(a,b) = the Q of D2 = D A(a)[b]; with â b̂ = b aᵀ − (a·b) I, â b̂ â = −(a·b) â,
 *            â² b̂ = (a × b) aᵀ − (a·b) â, b̂ â² = −a (a × b)ᵀ − (a·b) â, and a(a×b)ᵀ − (a×b)aᵀ =
 *            θ² b̂ − (a·b) â, D2 reduces exactly to
 *            Q = −c1 b̂ − E1 s â + c2 (b aᵀ + a bᵀ) − (c1 − c2) s I − 2 c4 s a aᵀ,  s = a·b.
 *   dexp_{-u} = [[A, 0], [Q, A]];  its s-derivative along w = (wa, wb) is
 *   [[A', 0], [Q', A']], A' = Q(a, wa), Q' = Q(a, wb) + H(a; b, wa), H = D²A(a)[b, wa]. */
#include "reissner/se3.h"

#include <math.h>
#include <string.h>

/* Taylor coefficients in t = θ² (index k ↔ t^k), generated from exact rationals:
 *   F1: (−1)^k/(2k+1)!          C1: (−1)^k/(2k+2)!          C2: (−1)^k/(2k+3)!
 *   C3: (−1)^k/(2k+4)!
 *   C4: (−1)^k (k+1)/(2k+5)!    E1: (−1)^(k+1) (2k+2)/(2k+4)!
 *   E4: (−1)^(k+1) 2(k+1)(k+2)/(2k+7)!                      EE1: (−1)^k 4(k+1)(k+2)/(2k+6)!
 *   DI: |B_(2k+2)|/(2k+2)!  (Bernoulli numbers). */
static const double SER_F1[11] = {
    1.0, -0.16666666666666666, 0.008333333333333333, -0.0001984126984126984,
    2.7557319223985893e-06, -2.505210838544172e-08, 1.6059043836821613e-10,
    -7.647163731819816e-13, 2.8114572543455206e-15, -8.22063524662433e-18, 1.9572941063391263e-20,
};
static const double SER_C1[13] = {
    0.5, -0.041666666666666664, 0.001388888888888889, -2.48015873015873e-05,
    2.755731922398589e-07, -2.08767569878681e-09, 1.1470745597729725e-11, -4.779477332387385e-14,
    1.5619206968586225e-16, -4.110317623312165e-19, 8.896791392450574e-22,
    -1.6117375710961184e-24, 2.4795962632247976e-27,
};
static const double SER_C2[13] = {
    0.16666666666666666, -0.008333333333333333, 0.0001984126984126984, -2.7557319223985893e-06,
    2.505210838544172e-08, -1.6059043836821613e-10, 7.647163731819816e-13,
    -2.8114572543455206e-15, 8.22063524662433e-18, -1.9572941063391263e-20, 3.868170170630684e-23,
    -6.446950284384474e-26, 9.183689863795546e-29,
};
static const double SER_C3[14] = {
    0.041666666666666664, -0.001388888888888889, 2.48015873015873e-05, -2.755731922398589e-07,
    2.08767569878681e-09, -1.1470745597729725e-11, 4.779477332387385e-14, -1.5619206968586225e-16,
    4.110317623312165e-19, -8.896791392450574e-22, 1.6117375710961184e-24,
    -2.4795962632247976e-27, 3.279889237069838e-30, -3.7699876288159054e-33,
};
static const double SER_C4[16] = {
    0.008333333333333333, -0.0003968253968253968, 8.267195767195768e-06, -1.0020843354176688e-07,
    8.029521918410807e-10, -4.58829823909189e-12, 1.9680200780418645e-14, -6.576508197299464e-17,
    1.7615646957052136e-19, -3.868170170630684e-22, 7.091645312822921e-25,
    -1.1020427836554655e-27, 1.4702951752382032e-30, -1.7025750581749252e-33,
    1.7274503431157927e-36, -1.5484148733811025e-39,
};
static const double SER_E1[15] = {
    -0.08333333333333333, 0.005555555555555556, -0.00014880952380952382, 2.204585537918871e-06,
    -2.08767569878681e-08, 1.376489471727567e-10, -6.691268265342339e-13, 2.499073114973796e-15,
    -7.398571721961897e-18, 1.7793582784901146e-20, -3.54582265641146e-23, 5.951031031739514e-26,
    -8.527712016381578e-29, 1.0555965360684537e-31, -1.140117226456423e-34,
};
static const double SER_E4[17] = {
    -0.0007936507936507937, 3.306878306878307e-05, -6.012506012506013e-07, 6.423617534728646e-09,
    -4.58829823909189e-11, 2.3616240936502375e-13, -9.207111476219249e-16, 2.8185035131283417e-18,
    -6.962706307135231e-21, 1.418329062564584e-23, -2.424494124042024e-26, 3.5287084205716874e-29,
    -4.4266951512548055e-32, 4.836860960724219e-35, -4.6452446201433075e-38,
    3.952410337459271e-41, -3.0003114909862885e-44,
};
static const double SER_EE1[16] = {
    0.011111111111111112, -0.0005952380952380953, 1.3227513227513228e-05, -1.670140559029448e-07,
    1.376489471727567e-09, -8.029521918410807e-12, 3.498702360963315e-14, -1.1837714755139035e-16,
    3.2028449012822063e-19, -7.091645312822921e-22, 1.309226826982693e-24, -2.046650883931579e-27,
    2.744550993777979e-30, -3.192328234077984e-33, 3.251671234100315e-36, -2.9247836497198605e-39,
};
static const double SER_DI[20] = {
    0.08333333333333333, 0.001388888888888889, 3.306878306878307e-05, 8.267195767195768e-07,
    2.08767569878681e-08, 5.284190138687493e-10, 1.3382536530684679e-11, 3.3896802963225827e-13,
    8.586062056277845e-15, 2.174868698558062e-16, 5.5090028283602295e-18, 1.3954464685812522e-19,
    3.534707039629467e-21, 8.953517427037546e-23, 2.267952452337683e-24, 5.744790668872202e-26,
    1.455172475614865e-27, 3.6859949406653103e-29, 9.336734257095045e-31, 2.36502241570063e-32,
};

/* Switch angles (see the table above), as squares. */
#define SW2_F1 (1.25 * 1.25)
#define SW2_C1 (2.0 * 2.0)
#define SW2_C2 (2.5 * 2.5)
#define SW2_C3 (3.0 * 3.0)
#define SW2_C4 (4.0 * 4.0)
#define SW2_E1 (3.25 * 3.25)
#define SW2_E4 (5.0 * 5.0)
#define SW2_EE1 (4.25 * 4.25)
#define SW2_DI (2.25 * 2.25)
#define SW2_MIN SW2_F1 /* the smallest switch: below it no closed form is used, no trigonometry */

#define NTERMS(tab) ((int)(sizeof(tab) / sizeof((tab)[0])))

/* Horner in t over the first n terms, n chosen by the size of t (see the header comment). */
static double series(const double *c, int nfull, double t)
{
    int n = t <= 0.01 ? 5 : (t <= 0.25 ? 8 : nfull);
    double r = c[n - 1];
    for (int k = n - 2; k >= 0; k--) r = r * t + c[k];
    return r;
}

/* The angle and its trigonometric values (computed only when a closed form may be needed). */
typedef struct {
    double t, th, s, c, sh; /* θ², θ, sin θ, cos θ, sin(θ/2) */
} angle;

static double dot3(const double x[3], const double y[3])
{
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
}

static void angle_from_t(angle *g, double t)
{
    g->t = t;
    if (g->t >= SW2_MIN) {
        g->th = sqrt(g->t);
        g->s = sin(g->th);
        g->c = cos(g->th);
        g->sh = sin(0.5 * g->th);
    } else {
        g->th = g->s = g->c = g->sh = 0.0;
    }
}

static void angle_init(angle *g, const double a[3])
{
    angle_from_t(g, dot3(a, a));
}

static double fn_F1(const angle *g)
{
    return g->t < SW2_F1 ? series(SER_F1, NTERMS(SER_F1), g->t) : g->s / g->th;
}
static double fn_C1(const angle *g)
{
    return g->t < SW2_C1 ? series(SER_C1, NTERMS(SER_C1), g->t) : 2.0 * g->sh * g->sh / g->t;
}
static double fn_C2(const angle *g)
{
    return g->t < SW2_C2 ? series(SER_C2, NTERMS(SER_C2), g->t)
                         : (g->th - g->s) / (g->t * g->th);
}
static double fn_C3(const angle *g)
{
    return g->t < SW2_C3 ? series(SER_C3, NTERMS(SER_C3), g->t)
                         : (g->t - 4.0 * g->sh * g->sh) / (2.0 * g->t * g->t);
}
static double fn_C4(const angle *g)
{
    return g->t < SW2_C4 ? series(SER_C4, NTERMS(SER_C4), g->t)
                         : (2.0 * g->th - 3.0 * g->s + g->th * g->c) / (2.0 * g->t * g->t * g->th);
}
static double fn_E1(const angle *g)
{
    return g->t < SW2_E1 ? series(SER_E1, NTERMS(SER_E1), g->t)
                         : (g->th * g->s - 4.0 * g->sh * g->sh) / (g->t * g->t);
}
static double fn_E4(const angle *g)
{
    return g->t < SW2_E4
               ? series(SER_E4, NTERMS(SER_E4), g->t)
               : (15.0 * g->s - 8.0 * g->th - 7.0 * g->th * g->c - g->t * g->s) /
                     (2.0 * g->t * g->t * g->t * g->th);
}
static double fn_EE1(const angle *g)
{
    return g->t < SW2_EE1
               ? series(SER_EE1, NTERMS(SER_EE1), g->t)
               : (g->t * g->c - 5.0 * g->th * g->s + 16.0 * g->sh * g->sh) / (g->t * g->t * g->t);
}
static double fn_DI(const angle *g)
{
    /* (θ/2) cot(θ/2) = θ sin θ/(4 sin²(θ/2)): finite at θ = π, singular at θ = 2π. */
    return g->t < SW2_DI ? series(SER_DI, NTERMS(SER_DI), g->t)
                         : (1.0 - g->th * g->s / (4.0 * g->sh * g->sh)) / g->t;
}

void reissner_se3_coefficients(double theta, double k[9])
{
    angle g;
    angle_from_t(&g, theta * theta);
    k[0] = fn_F1(&g);
    k[1] = fn_C1(&g);
    k[2] = fn_C2(&g);
    k[3] = fn_C3(&g);
    k[4] = fn_C4(&g);
    k[5] = fn_E1(&g);
    k[6] = fn_E4(&g);
    k[7] = fn_EE1(&g);
    k[8] = fn_DI(&g);
}

/* ---------------------------------------------------------------------------------------------
 * skew / hat */

void reissner_skew(const double a[3], double S[9])
{
    S[0] = 0.0;   S[1] = -a[2]; S[2] = a[1];
    S[3] = a[2];  S[4] = 0.0;   S[5] = -a[0];
    S[6] = -a[1]; S[7] = a[0];  S[8] = 0.0;
}

void reissner_unskew(const double S[9], double a[3])
{
    a[0] = 0.5 * (S[7] - S[5]);
    a[1] = 0.5 * (S[2] - S[6]);
    a[2] = 0.5 * (S[3] - S[1]);
}

void reissner_se3_hat(const double u[6], double H[16])
{
    H[0] = 0.0;   H[1] = -u[2]; H[2] = u[1];  H[3] = u[3];
    H[4] = u[2];  H[5] = 0.0;   H[6] = -u[0]; H[7] = u[4];
    H[8] = -u[1]; H[9] = u[0];  H[10] = 0.0;  H[11] = u[5];
    H[12] = 0.0;  H[13] = 0.0;  H[14] = 0.0;  H[15] = 0.0;
}

void reissner_se3_vee(const double H[16], double u[6])
{
    u[0] = 0.5 * (H[9] - H[6]);
    u[1] = 0.5 * (H[2] - H[8]);
    u[2] = 0.5 * (H[4] - H[1]);
    u[3] = H[3];
    u[4] = H[7];
    u[5] = H[11];
}

/* M = d I + e x yᵀ + f skew(z) (3x3), the shape of every block below. */
static void mat3_form(double d, double e, const double x[3], const double y[3], double f,
                      const double z[3], double M[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[3 * i + j] = e * x[i] * y[j];
    M[0] += d; M[4] += d; M[8] += d;
    M[1] -= f * z[2]; M[2] += f * z[1];
    M[3] += f * z[2]; M[5] -= f * z[0];
    M[6] -= f * z[1]; M[7] += f * z[0];
}

/* C = A B (3x3). */
static void mat3_mul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* Place 3x3 block B at block (bi, bj) of the 6x6 M. */
static void put_block(double M[36], int bi, int bj, const double B[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[6 * (3 * bi + i) + 3 * bj + j] = B[3 * i + j];
}

static void zero_block(double M[36], int bi, int bj)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[6 * (3 * bi + i) + 3 * bj + j] = 0.0;
}

/* ---------------------------------------------------------------------------------------------
 * SO(3) */

void reissner_so3_exp(const double a[3], double R[9])
{
    angle g;
    angle_init(&g, a);
    double c1 = fn_C1(&g);
    /* R = I + F1 â + c1 â² = (1 − c1 θ²) I + c1 a aᵀ + F1 â. */
    mat3_form(1.0 - c1 * g.t, c1, a, a, fn_F1(&g), a, R);
}

void reissner_so3_left_jacobian(const double a[3], double V[9])
{
    angle g;
    angle_init(&g, a);
    /* V = I + c1 â + c2 â² = F1 I + c2 a aᵀ + c1 â  (1 − c2 θ² = sin θ/θ). */
    mat3_form(fn_F1(&g), fn_C2(&g), a, a, fn_C1(&g), a, V);
}

/* Below this cos θ the axis comes from the symmetric part of R (error ~ eps/(1 − cos θ)), above
 * it from the antisymmetric part (error ~ eps/sin θ).  Measured on rotations rounded from 40-digit
 * values: the antisymmetric route stays within 2 eps up to θ ≈ 2.2 (then 1e9 eps at π − 1e-10),
 * the symmetric one within 2 eps from θ ≈ 1 up to π; the switch at θ = 2π/3 sits in the overlap. */
#define SO3_LOG_SYM_COS (-0.5)

void reissner_so3_log(const double R[9], double a[3])
{
    double v[3] = {0.5 * (R[7] - R[5]), 0.5 * (R[2] - R[6]), 0.5 * (R[3] - R[1])}; /* sin θ n */
    double c = 0.5 * (R[0] + R[4] + R[8] - 1.0);                                    /* cos θ */
    double sn = sqrt(dot3(v, v));
    double th = atan2(sn, c);
    if (c >= SO3_LOG_SYM_COS) {
        double f = sn > 0.0 ? th / sn : 1.0; /* θ/sin θ, → 1 as θ → 0 (no cancellation) */
        a[0] = f * v[0];
        a[1] = f * v[1];
        a[2] = f * v[2];
        return;
    }
    /* Symmetric part: ½(R + Rᵀ) − cos θ I = (1 − cos θ) n nᵀ.  Take its row of largest
     * diagonal (|n_k|² ≥ 1/3), normalise it, and orient it along sin θ n. */
    double B[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) B[3 * i + j] = 0.5 * (R[3 * i + j] + R[3 * j + i]);
    B[0] -= c; B[4] -= c; B[8] -= c;
    int k = 0;
    if (B[4] > B[3 * k + k]) k = 1;
    if (B[8] > B[3 * k + k]) k = 2;
    double n[3] = {B[3 * k], B[3 * k + 1], B[3 * k + 2]};
    double nn = sqrt(dot3(n, n));
    double f = (dot3(n, v) < 0.0 ? -th : th) / nn;
    a[0] = f * n[0];
    a[1] = f * n[1];
    a[2] = f * n[2];
}

/* ---------------------------------------------------------------------------------------------
 * SE(3) */

void reissner_se3_exp(const double u[6], double G[16])
{
    const double *a = u, *b = u + 3;
    angle g;
    angle_init(&g, a);
    double f1 = fn_F1(&g), c1 = fn_C1(&g), c2 = fn_C2(&g);
    double R[9], V[9];
    mat3_form(1.0 - c1 * g.t, c1, a, a, f1, a, R);
    mat3_form(f1, c2, a, a, c1, a, V);
    for (int i = 0; i < 3; i++) {
        G[4 * i] = R[3 * i];
        G[4 * i + 1] = R[3 * i + 1];
        G[4 * i + 2] = R[3 * i + 2];
        G[4 * i + 3] = V[3 * i] * b[0] + V[3 * i + 1] * b[1] + V[3 * i + 2] * b[2];
    }
    G[12] = G[13] = G[14] = 0.0;
    G[15] = 1.0;
}

void reissner_se3_log(const double G[16], double u[6])
{
    double R[9] = {G[0], G[1], G[2], G[4], G[5], G[6], G[8], G[9], G[10]};
    double r[3] = {G[3], G[7], G[11]};
    double a[3];
    reissner_so3_log(R, a);
    angle g;
    angle_init(&g, a);
    double di = fn_DI(&g);
    /* V⁻¹ = I − ½ â + DI â² = (1 − DI θ²) I + DI a aᵀ − ½ â. */
    double Vi[9];
    mat3_form(1.0 - di * g.t, di, a, a, -0.5, a, Vi);
    u[0] = a[0];
    u[1] = a[1];
    u[2] = a[2];
    for (int i = 0; i < 3; i++)
        u[3 + i] = Vi[3 * i] * r[0] + Vi[3 * i + 1] * r[1] + Vi[3 * i + 2] * r[2];
}

void reissner_se3_ad(const double u[6], double M[36])
{
    double S[9];
    reissner_skew(u, S);
    put_block(M, 0, 0, S);
    put_block(M, 1, 1, S);
    zero_block(M, 0, 1);
    reissner_skew(u + 3, S);
    put_block(M, 1, 0, S);
}

static void cross3(const double x[3], const double y[3], double z[3])
{
    double z0 = x[1] * y[2] - x[2] * y[1];
    double z1 = x[2] * y[0] - x[0] * y[2];
    double z2 = x[0] * y[1] - x[1] * y[0];
    z[0] = z0;
    z[1] = z1;
    z[2] = z2;
}

void reissner_se3_bracket(const double u[6], const double w[6], double out[6])
{
    /* [u, w] = (a × wa, a × wb + b × wa). */
    double r[6], t[3];
    cross3(u, w, r);
    cross3(u, w + 3, r + 3);
    cross3(u + 3, w, t);
    r[3] += t[0];
    r[4] += t[1];
    r[5] += t[2];
    memcpy(out, r, sizeof r);
}

void reissner_se3_adT(const double u[6], const double w[6], double out[6])
{
    /* ad_uᵀ w = [[âᵀ, b̂ᵀ], [0, âᵀ]] w = (wa × a + wb × b, wb × a). */
    double r[6], t[3];
    cross3(w, u, r);
    cross3(w + 3, u + 3, t);
    cross3(w + 3, u, r + 3);
    r[0] += t[0];
    r[1] += t[1];
    r[2] += t[2];
    memcpy(out, r, sizeof r);
}

void reissner_se3_Ad(const double G[16], double M[36])
{
    double R[9] = {G[0], G[1], G[2], G[4], G[5], G[6], G[8], G[9], G[10]};
    double r[3] = {G[3], G[7], G[11]};
    double S[9], SR[9];
    reissner_skew(r, S);
    mat3_mul(S, R, SR);
    put_block(M, 0, 0, R);
    put_block(M, 1, 1, R);
    zero_block(M, 0, 1);
    put_block(M, 1, 0, SR);
}

/* The scalar coefficients one dexp block needs. */
typedef struct {
    double t, f1, c1, c2, c4, e1;
} dexp_coef;

static void dexp_coef_init(dexp_coef *k, const double a[3])
{
    angle g;
    angle_init(&g, a);
    k->t = g.t;
    k->f1 = fn_F1(&g);
    k->c1 = fn_C1(&g);
    k->c2 = fn_C2(&g);
    k->c4 = fn_C4(&g);
    k->e1 = fn_E1(&g);
}

/* A(a) = F1 I + c2 a aᵀ − c1 â. */
static void block_A(const dexp_coef *k, const double a[3], double A[9])
{
    mat3_form(k->f1, k->c2, a, a, -k->c1, a, A);
}

/* Q(a, b) = −c1 b̂ − E1 s â + c2 (b aᵀ + a bᵀ) − (c1 − c2) s I − 2 c4 s a aᵀ, s = a·b (D2). */
static void block_Q(const dexp_coef *k, const double a[3], const double b[3], double Q[9])
{
    double s = dot3(a, b);
    double d = -(k->c1 - k->c2) * s, e = -2.0 * k->c4 * s, f = -k->e1 * s;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Q[3 * i + j] = k->c2 * (b[i] * a[j] + a[i] * b[j]) + e * a[i] * a[j];
    Q[0] += d; Q[4] += d; Q[8] += d;
    /* −c1 b̂ + f â */
    double z[3] = {f * a[0] - k->c1 * b[0], f * a[1] - k->c1 * b[1], f * a[2] - k->c1 * b[2]};
    Q[1] -= z[2]; Q[2] += z[1];
    Q[3] += z[2]; Q[5] -= z[0];
    Q[6] -= z[1]; Q[7] += z[0];
}

void reissner_se3_dexp_neg(const double u[6], double M[36])
{
    dexp_coef k;
    dexp_coef_init(&k, u);
    double A[9], Q[9];
    block_A(&k, u, A);
    block_Q(&k, u, u + 3, Q);
    put_block(M, 0, 0, A);
    put_block(M, 1, 1, A);
    zero_block(M, 0, 1);
    put_block(M, 1, 0, Q);
}

void reissner_se3_dexp_pos(const double u[6], double M[36])
{
    double v[6] = {-u[0], -u[1], -u[2], -u[3], -u[4], -u[5]};
    reissner_se3_dexp_neg(v, M);
}

void reissner_se3_dexp_neg_inv(const double u[6], double M[36])
{
    const double *a = u;
    dexp_coef k;
    dexp_coef_init(&k, a);
    angle g;
    angle_init(&g, a);
    double di = fn_DI(&g);
    /* A⁻¹ = V(−a)⁻¹ = I + ½ â + DI â² = (1 − DI θ²) I + DI a aᵀ + ½ â;
     * [[A, 0], [Q, A]]⁻¹ = [[A⁻¹, 0], [−A⁻¹ Q A⁻¹, A⁻¹]]. */
    double Ai[9], Q[9], T[9], B[9];
    mat3_form(1.0 - di * g.t, di, a, a, 0.5, a, Ai);
    block_Q(&k, a, u + 3, Q);
    mat3_mul(Ai, Q, T);
    mat3_mul(T, Ai, B);
    for (int i = 0; i < 9; i++) B[i] = -B[i];
    put_block(M, 0, 0, Ai);
    put_block(M, 1, 1, Ai);
    zero_block(M, 0, 1);
    put_block(M, 1, 0, B);
}

void reissner_se3_dexp_neg_deriv(const double u[6], const double w[6], double D[36])
{
    const double *a = u, *b = u + 3, *wa = w, *wb = w + 3;
    angle g;
    angle_init(&g, a);
    dexp_coef k;
    k.t = g.t;
    k.f1 = 0.0; /* unused by block_Q */
    k.c1 = fn_C1(&g);
    k.c2 = fn_C2(&g);
    k.c4 = fn_C4(&g);
    k.e1 = fn_E1(&g);
    double e4 = fn_E4(&g), ee1 = fn_EE1(&g);

    /* A' = D A(a)[wa] = Q(a, wa). */
    double Ad[9], Qd[9];
    block_Q(&k, a, wa, Ad);
    /* Q' = Q(a, wb) + H(a; b, wa), with p = a·wa, s = a·b, q = wa·b (c_i' = E_i p, c2' = −2c4 p):
     * H = −E1 (p b̂ + s ŵa) − (EE1 p s + E1 q) â − 2 c4 (p (b aᵀ + a bᵀ) + s (wa aᵀ + a waᵀ))
     *     + c2 (b waᵀ + wa bᵀ) − ((E1 + 2 c4) p s + (c1 − c2) q) I − 2 (E4 p s + c4 q) a aᵀ. */
    block_Q(&k, a, wb, Qd);
    double p = dot3(a, wa), s = dot3(a, b), q = dot3(wa, b);
    double ps = p * s;
    double dI = -((k.e1 + 2.0 * k.c4) * ps + (k.c1 - k.c2) * q);
    double eaa = -2.0 * (e4 * ps + k.c4 * q);
    double fp = -2.0 * k.c4 * p, fs = -2.0 * k.c4 * s;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Qd[3 * i + j] += fp * (b[i] * a[j] + a[i] * b[j]) + fs * (wa[i] * a[j] + a[i] * wa[j]) +
                             k.c2 * (b[i] * wa[j] + wa[i] * b[j]) + eaa * a[i] * a[j];
    Qd[0] += dI; Qd[4] += dI; Qd[8] += dI;
    double fa = -(ee1 * ps + k.e1 * q);
    double z[3];
    for (int i = 0; i < 3; i++) z[i] = -k.e1 * (p * b[i] + s * wa[i]) + fa * a[i];
    Qd[1] -= z[2]; Qd[2] += z[1];
    Qd[3] += z[2]; Qd[5] -= z[0];
    Qd[6] -= z[1]; Qd[7] += z[0];

    put_block(D, 0, 0, Ad);
    put_block(D, 1, 1, Ad);
    zero_block(D, 0, 1);
    put_block(D, 1, 0, Qd);
}

/* ---------------------------------------------------------------------------------------------
 * 6x6 helpers */

void reissner_mat6_vec(const double M[36], const double x[6], double y[6])
{
    double r[6];
    for (int i = 0; i < 6; i++) {
        double acc = 0.0;
        for (int j = 0; j < 6; j++) acc += M[6 * i + j] * x[j];
        r[i] = acc;
    }
    memcpy(y, r, sizeof r);
}

void reissner_mat6_mul(const double A[36], const double B[36], double C[36])
{
    double r[36];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double acc = 0.0;
            for (int k = 0; k < 6; k++) acc += A[6 * i + k] * B[6 * k + j];
            r[6 * i + j] = acc;
        }
    memcpy(C, r, sizeof r);
}

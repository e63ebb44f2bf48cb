/* libreissner — the linear modal model of the pinned prestressed beam (MATH §4, §6).
 *
 * Basis per wavenumber k, q = kπ/L on X ∈ [0, L] (natural length):
 *   b1, b2, b3 ∝ sin(qX) (k ≥ 1);  a2, a3 ∝ cos(qX) (k ≥ 0);
 *   a1 ∝ sin(qX) (k ≥ 1) for twist = fixed, cos(qX) (k ≥ 0) for twist = free.
 * Families (the blocks of D6):
 *   AXIAL   b1:        ω = q √(E/ρ)
 *   PLANE2  (b2, a3):  M = diag(ρA, ρIa), K = [[GA q², −κq], [−κq, EIa q² + λκ]]   (D6)
 *   PLANE3  (b3, a2):  the same with the sign of the κ coupling reversed
 *   TORSION a1:        ω = q √(G/ρ)  (k = 0 for twist free: rigid spin, ω = 0)
 * Each PLANE block has a main (bending) branch and a shear branch (k = 0: pure shear, a only).
 * Modes are mass-normalised: ∫0^L φ_j·J φ_j dX = 1, so η̈_j + 2σ_j η̇_j + ω_j² η_j = ∫ φ_j·W dX,
 * with the modal loss σ_j = σ0 + σ1 ω_j² (MATH §2). */
#ifndef REISSNER_MODAL_H
#define REISSNER_MODAL_H
#include "beam.h"
#include "common.h"
#include "scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    REISSNER_FAM_AXIAL = 0,
    REISSNER_FAM_PLANE2 = 1, /* b2, a3: motion in the e1-e2 plane */
    REISSNER_FAM_PLANE3 = 2, /* b3, a2: motion in the e1-e3 plane */
    REISSNER_FAM_TORSION = 3,
    REISSNER_NFAM = 4
} reissner_family;

typedef enum {
    REISSNER_BRANCH_MAIN = 0, /* axial, torsion, or the bending branch of a PLANE block */
    REISSNER_BRANCH_SHEAR = 1 /* the shear branch of a PLANE block */
} reissner_branch;

typedef struct {
    reissner_family family;
    reissner_branch branch;
    int k;          /* wavenumber index */
    double q;       /* kπ/L [1/m] */
    double omega;   /* angular frequency [rad/s] */
    double sigma;   /* modal decay rate σ0 + σ1 ω² [1/s] */
    double coef[6]; /* φ_c(X) = coef[c] · (cos or sin)(qX), see reissner_component_is_cos */
    int dynamic;    /* 1: a resonator (below the cutoff); 0: quasi-static η = g/ω² */
} reissner_mode;

/* The mode-set rule of a scene (MATH §6): which families are present and their wavenumber
 * limits.  A family carrying the input at order 1 keeps k ≤ K_f, the largest k whose main-branch
 * frequency is below the cutoff (capped by `modes`); a family first reached at order n ≥ 2 keeps
 * k ≤ n·K, K = max K_f over the input families (capped by `cap`). */
typedef struct {
    int first_order[REISSNER_NFAM]; /* order at which the family is first reached, 0 = never */
    int kmax[REISSNER_NFAM];        /* inclusive wavenumber limit, -1 = family absent */
    int K;                          /* max K_f over the families carrying the input */
    int Kfeed;                      /* the modes that feed the products of orders ≥ 2: the input
                                       families' k ≤ Kfeed (= K unless synth.tolerance selects
                                       fewer, MATH §6); the families first reached at order n
                                       keep k ≤ n·Kfeed */
    double omega_cut;               /* the cutoff [rad/s] */
} reissner_modeset;

/* A built modal basis. */
typedef struct {
    reissner_beam beam;
    reissner_modeset set;
    int n;                 /* number of modes */
    reissner_mode *modes;  /* ordered by family, then k, then branch */
    int n_dynamic;
} reissner_modal;

/* 1 if component c (0..5 = a1 a2 a3 b1 b2 b3) uses cos(qX) under `twist`, 0 for sin(qX). */
REISSNER_API int reissner_component_is_cos(reissner_twist twist, int c);

/* Family of component c (0..5). */
REISSNER_API reissner_family reissner_component_family(int c);

/* Parity class of a family under the mirrors x2 → −x2 and x3 → −x3 (bit 0: odd under the first,
 * bit 1: odd under the second).  AXIAL 0, PLANE2 1, PLANE3 2, TORSION 3.  Orders multiply as XOR,
 * so the families reached at order n are the XOR-products of n input classes. */
REISSNER_API int reissner_family_parity(reissner_family f);
/* The parity classes (bit c: class c) reached at order n ≥ 1 by an input on the families
 * input_families (bit f: family f): S_1 the inputs' classes, S_n = S_{n−1} ⊕ S_1 (MATH §5);
 * 0 for n < 1. */
REISSNER_API unsigned reissner_parity_classes(unsigned input_families, int order);
/* 1 if mode j takes part at order n ≥ 1 of a run driven on input_families: its family's parity
 * class is reached at order n and k_j ≤ n·Kfeed (the products of the feeding modes reach no
 * higher wavenumber, MATH §6); 0 otherwise. */
REISSNER_API int reissner_mode_reached(const reissner_modal *mb, unsigned input_families, int j,
                                       int order);

/* Families that carry an input of a given type and world direction at order 1, as a bit mask
 * (bit f set for family f): force d1 → AXIAL, d2 → PLANE2, d3 → PLANE3; torque d1 → TORSION,
 * d2 → PLANE3, d3 → PLANE2. */
REISSNER_API unsigned reissner_input_families(reissner_load_type type, const double d[3]);

/* Frequencies of one wavenumber's block, in ascending order: n_out = 1 (AXIAL, TORSION) or 2
 * (PLANE: main then shear; k = 0 has only the shear mode).  Closed forms (D6).  Returns the count. */
REISSNER_API int reissner_block_omegas(const reissner_beam *b, reissner_family f, int k,
                                       double omega[2]);

/* The mode-set rule above.  `order` is the highest Volterra (or reference) order considered,
 * cutoff_hz > 0, modes_cap ≥ 0 (0 = none, caps K_f), cap ≥ 0 (caps n·K, 0 = none);
 * all_families forces every family on with kmax = order·K. */
REISSNER_API reissner_status reissner_modeset_rule(const reissner_beam *b, unsigned input_families,
                                                   int order, double cutoff_hz, int modes_cap,
                                                   int cap, int all_families, reissner_modeset *ms,
                                                   char *err);

/* Build the basis for a mode set: per-wavenumber generalised symmetric eigenproblems (GSL),
 * mass-normalised; mode j is dynamic iff ω_j < set->omega_cut.  Free with reissner_modal_free. */
REISSNER_API reissner_status reissner_modal_build(reissner_modal *mb, const reissner_beam *b,
                                                  const reissner_modeset *set, char *err);
REISSNER_API void reissner_modal_free(reissner_modal *mb);

/* φ_j and its first two X-derivatives at natural coordinate X (6-vectors; any may be NULL). */
REISSNER_API void reissner_mode_eval(const reissner_modal *mb, int j, double X, double phi[6],
                                     double dphi[6], double ddphi[6]);

/* Projection g_j = ∫ φ_j·W dX of a unit load: force (W = (0, d)) or torque (W = (d, 0)), unit
 * direction d, at fraction xe of the length, raised-cosine window of width w (fraction; 0 = point
 * load) normalised to unit integral. */
REISSNER_API double reissner_mode_project_load(const reissner_modal *mb, int j,
                                               reissner_load_type type, const double d[3],
                                               double xe, double w);

/* Linear (order-1) output coefficient: the value of output o per unit η_j (o->deriv is ignored:
 * apply it to η_j).  u components and world displacement at o->position read φ_j; the support
 * wrench at X = 0 reads R(0)(Λ0 + Σ ε1) − Λ0 linearised: (Σ ε1)(φ_j) + â × (N0 e1) (MATH §7).
 * Defined in outputs.c, with the other evaluations of the output quantities. */
REISSNER_API double reissner_mode_output_coef(const reissner_modal *mb, int j,
                                              const reissner_output *o);

/* Name of a family ("axial", "plane2", ...). */
REISSNER_API const char *reissner_family_name(reissner_family f);

#ifdef __cplusplus
}
#endif
#endif

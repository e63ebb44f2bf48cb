/* libreissner — carrying a ringing state from one plan to another (the Pd external's re-plans).
 *
 * When a scene changes (tension, loss, cutoff, positions, sample rate, ...) a new model is
 * planned and a new synth created at rest.  reissner_synth_transfer sets the new synth's order-1
 * modal state from the old one's, so that the string keeps ringing through the change.
 *
 * The map is a projection of the displacement and velocity fields, not a copy of numbers: points
 * are identified by their fraction s = X/L of the natural length (which moves when the tension
 * changes), and within one family and wavenumber k the modes of both models share the same
 * trigonometric function of s, so the L2 projection in the new mass metric is block-diagonal:
 *
 *   η'_i = Σ_j P_ij η_j,   P_ij = L' Σ_c φ'_i[c] J'_c φ_j[c] w_c(k),
 *
 * over the modes i (new) and j (old) of the same (family, k), both branches (main and shear);
 * w_c = 1/2 for k ≥ 1, for k = 0 1 on a cos component and 0 on a sin one; a component whose
 * sin/cos parity differs between the two models (torsion under another string.twist) is not
 * carried.  The same for η̇.  When only positions, loss or the sample rate change, P is the
 * identity (to rounding) and the state is carried exactly.  New modes with no counterpart start at
 * rest; old modes with no counterpart are dropped (the Pd external crossfades to hide that).
 * Only the order-1 state is carried: orders ≥ 2 restart from it (reissner_synth_set_state).
 * Quasi-static modes have no state of their own and are neither read nor written. */
#ifndef REISSNER_TRANSFER_H
#define REISSNER_TRANSFER_H
#include "common.h"
#include "modal.h"
#include "synth.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A model's modes indexed by (family, k), with scratch state arrays of the model's size, so that
 * a transfer allocates nothing.  Create it where allocation is allowed (with the model); the model
 * must outlive it.  The scratch makes an index usable by one transfer at a time. */
typedef struct reissner_mode_index reissner_mode_index;

REISSNER_API reissner_status reissner_mode_index_create(const reissner_model *m,
                                                        reissner_mode_index **out, char *err);
REISSNER_API void reissner_mode_index_free(reissner_mode_index *ix);

/* Index of the mode (family f, branch b, wavenumber k) of the index's model, -1 if absent. */
REISSNER_API int reissner_mode_index_find(const reissner_mode_index *ix, reissner_family f,
                                          reissner_branch b, int k);

/* What a transfer did. */
typedef struct {
    int carried;      /* dynamic modes of dst that received a state from src */
    int dropped;      /* dynamic modes of src with no dynamic counterpart in dst */
    double e_src;     /* order-1 modal energy norm Σ ω² η² + η̇² of src (dynamic modes) */
    double e_dropped; /* the part of e_src on the dropped modes */
} reissner_transfer_info;

/* Set dst's order-1 state to the projection of src's (above).  dix must index dst's model and six
 * src's model, and the two must be different index objects.  Real-time safe: no allocation, no
 * lock, O(modes).  info may be NULL.  EINVAL on NULL or equal indices; a non-finite src state
 * leaves dst unchanged and returns REISSNER_ENUM. */
REISSNER_API reissner_status reissner_synth_transfer_indexed(reissner_synth *dst,
                                                             reissner_mode_index *dix,
                                                             const reissner_synth *src,
                                                             reissner_mode_index *six,
                                                             reissner_transfer_info *info);

/* The same for occasional use: builds both indices, transfers, frees them (allocates: not for the
 * audio thread).  dm and sm are the models of dst and src. */
REISSNER_API reissner_status reissner_synth_transfer(reissner_synth *dst, const reissner_model *dm,
                                                     const reissner_synth *src,
                                                     const reissner_model *sm,
                                                     reissner_transfer_info *info, char *err);

#ifdef __cplusplus
}
#endif
#endif

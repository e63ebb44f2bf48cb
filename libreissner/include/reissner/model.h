/* libreissner — plan: the model of a scene (MATH §4–§7), built once, then run by any number of
 * synths (synth.h).
 *
 *   reissner_model_create(scene)  — validate, beam, mode set, projections, output coefficients
 *   reissner_synth_create(model)  — run state (synth.h); reissner_synth_process per block */
#ifndef REISSNER_MODEL_H
#define REISSNER_MODEL_H
#include <stdio.h>
#include "common.h"
#include "modal.h"
#include "scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct reissner_model reissner_model;

/* Plan a model from a scene (validated first).  The scene is copied. */
REISSNER_API reissner_status reissner_model_create(const reissner_scene *scene,
                                                   reissner_model **out, char *err);
REISSNER_API void reissner_model_free(reissner_model *m);

/* The scene the model was planned from (validated copy) and its modal basis. */
REISSNER_API const reissner_scene *reissner_model_scene(const reissner_model *m);
REISSNER_API const reissner_modal *reissner_model_modal(const reissner_model *m);
REISSNER_API int reissner_model_n_outputs(const reissner_model *m);
REISSNER_API double reissner_model_sample_rate(const reissner_model *m);

/* The effective cutoff in Hz (scene value, or min(20 kHz, 0.45 fs)). */
REISSNER_API double reissner_model_cutoff(const reissner_model *m);
/* Accessors of a NULL model give NULL, 0 or NaN; an index out of range gives NaN. */
/* Projected unit load p_j of mode j. */
REISSNER_API double reissner_model_projection(const reissner_model *m, int j);
/* Linear output coefficient of mode j for output channel o (see reissner_mode_output_coef). */
REISSNER_API double reissner_model_output_coef(const reissner_model *m, int o, int j);

/* The feeding set (MATH §6): the number of modes that feed the products of orders ≥ 2 (0 for a
 * NULL model), *kfeed their wavenumber limit (measured from synth.tolerance, or synth.feed's
 * value capped at the scene's K), *dropped_db the share of the design strike's slope
 * energy they leave out, in dB (−inf when none is left out), *predicted_db the error the plan
 * measured for the set: the outputs' orders ≥ 2 against every mode feeding, over the design
 * strike and 20 ms after it, relative to the output (≤ synth.tolerance − 3 dB; −inf when every
 * mode feeds or synth.feed gave the set).  Any pointer may be NULL. */
REISSNER_API int reissner_model_feeding(const reissner_model *m, int *kfeed, double *dropped_db,
                                        double *predicted_db);

/* Internal steps per output sample of the recursion: synth.oversample, or for 0 (auto) the order
 * (MATH §6); 0 for a NULL model. */
REISSNER_API int reissner_model_oversample(const reissner_model *m);
/* Internal steps between evaluations of the sources of orders ≥ 2 (D12: synth.source_interval,
 * or the plan's measured choice for 0 = auto; 1 with synth.hold = zoh or foh); 0 for NULL.
 * *err_db (may be NULL) receives the error the plan measured for the choice: the outputs' orders
 * ≥ 2 against D = 1 over the design strike and 20 ms after it, dB re the output (within the
 * interval's budget: what the feeding set's error leaves of synth.tolerance, less 3 dB; −inf
 * when not measured). */
REISSNER_API int reissner_model_source_interval(const reissner_model *m, double *err_db);

/* synth.series = renormalised (MATH §10, D20): the number of modes whose frequency glides
 * (0 for the truncated series or a NULL model); the model index of the a-th of them (-1 out of
 * range); and Γ_kj over model indices k, j, the shift of Ω_k² per squared amplitude of mode j
 * (1/(s²·η²), η the mass-normalised modal coordinate: Ω_k² = ω_k² + Σ_j Γ_kj A_j²), NaN unless
 * both modes glide; 0 for a pair k ≠ j the plan left out (D26: it cannot matter to the scene's
 * strike within synth.tolerance − 6 dB; synth.tolerance = 0 computes every pair). */
REISSNER_API int reissner_model_renormalised(const reissner_model *m);
REISSNER_API int reissner_model_renormalised_mode(const reissner_model *m, int a);
REISSNER_API double reissner_model_gamma(const reissner_model *m, int k, int j);

/* Print what was kept (modes per family with frequency range, dynamic/quasi-static). */
REISSNER_API void reissner_model_print_summary(const reissner_model *m, FILE *f);

#ifdef __cplusplus
}
#endif
#endif

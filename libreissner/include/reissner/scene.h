/* libreissner — scenes: everything a rendering needs, from presets and INI files (MATH §7).
 *
 * A scene starts from the default preset (steel-e2), or from `preset = NAME` when a file sets it
 * (it must come first, outside any section or in [scene]), and every key then overrides one
 * value.  The same key setter serves scene files, `reissner-render --set section.key=value` and the
 * Pd `set` message.  Keys and their units, defaults and ranges are listed in README.md; the
 * parsing rules (syntax, pairing, validation) in docs/SCENES.md. */
#ifndef REISSNER_SCENE_H
#define REISSNER_SCENE_H
#include <stdio.h>
#include "beam.h"
#include "common.h"
#include "outputs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define REISSNER_MAX_OUTPUTS 16
#define REISSNER_NAMELEN 64

typedef enum { REISSNER_EXCITE_STRIKE = 0, REISSNER_EXCITE_SIGNAL = 1 } reissner_excite_kind;
typedef enum { REISSNER_LOAD_DEAD = 0, REISSNER_LOAD_FOLLOWER = 1 } reissner_load_frame;
typedef enum { REISSNER_LOAD_FORCE = 0, REISSNER_LOAD_TORQUE = 1 } reissner_load_type;

typedef enum { REISSNER_LOSS_SIGMA = 0, REISSNER_LOSS_T60 = 1 } reissner_loss_mode;
typedef enum { REISSNER_ENGINE_VOLTERRA = 0, REISSNER_ENGINE_REFERENCE = 1 } reissner_engine;
/* synth.series (MATH §10): the truncated Volterra series, or the renormalised one whose order-1
 * resonators glide with the resonant part of the cubic coupling (Ω_k² = ω_k² + Σ_j Γ_kj A_j²). */
typedef enum { REISSNER_SERIES_TRUNCATED = 0, REISSNER_SERIES_RENORMALISED = 1 } reissner_series;
typedef enum {
    REISSNER_STRATEGY_AUTO = 0,
    REISSNER_STRATEGY_QUADRATURE = 1, /* Gauss–Legendre, any twist BC */
    REISSNER_STRATEGY_FFT = 2,        /* FFTW r2r on a de-aliased grid, twist free only */
    REISSNER_STRATEGY_TENSOR = 3      /* sparse order-2 coupling tensors, twist free only */
} reissner_strategy;
/* The reference solver's time integrator (reference.h, MATH D9, D13). */
typedef enum {
    REISSNER_REF_COLLOCATION = 0, /* exponential Radau collocation, 2 nodes, every mode resolved */
    REISSNER_REF_STIFF = 1        /* 3-node Radau IIA: exponential where resolved, L-stable above */
} reissner_ref_integrator;

typedef struct {
    char preset[REISSNER_NAMELEN]; /* the preset the scene started from */

    /* [string] */
    reissner_beam_params beam;     /* length radius density young shear poisson shear_coef
                                      tension yield twist (+ area inertia polar) */
    /* [loss] */
    reissner_loss_mode loss_mode;  /* which pair is authoritative */
    double t60_low, f_low, t60_high, f_high; /* [s], [Hz] */
    /* (σ0, σ1 live in beam.sigma0/sigma1; in T60 mode they are derived on validation) */

    /* [excite] */
    reissner_excite_kind excite_kind;
    reissner_load_type load_type;  /* force (N) or torque (N·m) */
    reissner_load_frame load_frame;/* dead (fixed in space) or follower (body frame) */
    double excite_position;        /* fraction of the length, (0, 1) */
    double excite_direction[3];    /* normalised on validation; world axes (e1 = string axis) */
    double excite_amplitude;       /* peak force [N] (strike) or gain (signal) */
    double excite_duration;        /* raised-cosine pulse length [s] (strike) */
    double excite_width;           /* spatial raised-cosine window, fraction of length, 0 = point */
    double excite_time;            /* strike onset [s] */
    reissner_hold excite_hold;     /* input reconstruction, synth and reference alike */
    char excite_file[256];         /* audio file for kind = signal (render tool), may be empty */

    /* [listen] */
    int n_outputs;
    reissner_output outputs[REISSNER_MAX_OUTPUTS];

    /* [synth] */
    int order;            /* Volterra order N, 1..3 */
    double cutoff;        /* [Hz], 0 = default min(20 kHz, 0.45 fs) */
    int modes;            /* cap on modes per family, 0 = no cap */
    double sample_rate;   /* [Hz] */
    double duration;      /* [s] */
    int oversample;       /* 0 = default (N) */
    int source_interval;  /* internal steps between source evaluations (synth.hold = cubic); 0 = auto */
    reissner_hold synth_hold;  /* hold of the internal sources of orders >= 2 */
    reissner_engine engine;
    reissner_strategy strategy;
    int all_families;     /* 1: simulate every family even if unreachable (tests) */
    int no_quasistatic;   /* 1 (synth.quasistatic = off): drop the quasi-static modes (tests) */
    double tolerance;     /* synth.tolerance [dB re the output]: the error budget of the modes
                             that feed the products of orders >= 2 (MATH §6); 0 = every mode */
    int feed;             /* synth.feed: the input families' modes k <= feed feed the products of
                             orders >= 2, given instead of measured from synth.tolerance; 0 = auto */
    reissner_series series; /* synth.series: truncated (default) or renormalised (MATH §10) */

    /* [reference] */
    int ref_order;        /* families reached up to this order set the reference mode set */
    int ref_cap;          /* cap on reference modes per family, 0 = default */
    int ref_substeps;     /* internal steps per (internal) sample, 0 = automatic */
    reissner_ref_integrator ref_integrator; /* the reference's time integrator */
    double ref_tolerance; /* the stiff integrator's fixed-point tolerance (relative) */

    /* [listen] pending position list.  `listen.position` and `listen.quantity` are separate keys
     * that may come in either order, so the last position list given is kept here until it is
     * paired with the quantity list (a single value applies to every quantity); the pairing is
     * resolved into outputs[i].position by the setters when the counts allow, at the end of
     * reissner_scene_load_* and by reissner_scene_validate, which then reset the count to 0.
     * 0 = nothing pending (presets, validated scenes): outputs[i].position is authoritative.
     * Code that fills outputs[] directly leaves these alone. */
    int n_listen_positions;
    double listen_positions[REISSNER_MAX_OUTPUTS];
} reissner_scene;

/* Names of the built-in presets, NULL-terminated. */
REISSNER_API const char *const *reissner_preset_names(void);

/* Fill s with the default scene (preset steel-e2). */
REISSNER_API void reissner_scene_default(reissner_scene *s);

/* Fill s with preset `name`.  Unknown name: EINVAL, the message lists the known presets. */
REISSNER_API reissner_status reissner_scene_preset(reissner_scene *s, const char *name, char *err);

/* Set one key, "section.key" (e.g. "string.tension") to a textual value, with full validation of
 * that value's type and range (cross-field checks happen in reissner_scene_validate).  Unknown
 * sections/keys, wrong types and out-of-range values give EINVAL with a message naming the key,
 * the value and what is accepted.  `preset` as a key ("scene.preset" or "preset") resets s to that
 * preset. */
REISSNER_API reissner_status reissner_scene_set(reissner_scene *s, const char *key,
                                                const char *value, char *err);

/* Parse an INI scene file on top of s (normally a default scene); errors name the file and line. */
REISSNER_API reissner_status reissner_scene_load_file(reissner_scene *s, const char *path,
                                                      char *err);
/* The same from a string held in memory (name is used in messages). */
REISSNER_API reissner_status reissner_scene_load_string(reissner_scene *s, const char *text,
                                                        const char *name, char *err);

/* Cross-field validation, then derivation of σ0/σ1 (T60 mode) and the normalised direction; also
 * validates the beam (reissner_beam_init).  Call before planning; planning calls it too. */
REISSNER_API reissner_status reissner_scene_validate(reissner_scene *s, char *err);

/* Write the complete scene as an INI file that reissner_scene_load_* reads back to an equal scene
 * (every key, full precision).  Used for cache keys and `info`. */
REISSNER_API void reissner_scene_write(const reissner_scene *s, FILE *f);

/* The keys, in the order reissner_scene_write gives them (scene.preset first): i = 0 ..
 * reissner_scene_key_count() − 1.  reissner_scene_key_name writes "section.key" of key i into buf
 * (n bytes; "" for an i out of range) and returns buf; 48 bytes hold every name. */
REISSNER_API int reissner_scene_key_count(void);
REISSNER_API const char *reissner_scene_key_name(int i, char *buf, size_t n);

/* Light and heavy keys.  A key is light when a change of its value needs no new plan: the planned
 * model (its beam, mode set, families, runtime) does not read it, and a running synth takes it
 * in place (reissner_synth_retune); every other key is heavy.  Light: scene.preset, string.yield
 * (it only bounds the tension in validation), every loss.* key, excite.kind, amplitude, duration,
 * time and file (the input the caller feeds), listen.position (with the same listen.quantity),
 * synth.duration, reference.order and reference.substeps (the reference solver's only; not
 * reference.cap, which also caps the synth's modes of families reached at orders >= 2).
 * excite.position is light for a point load only (excite.width = 0 in both scenes: a windowed
 * load's projection is heavy). */
typedef enum {
    REISSNER_KEY_HEAVY = 0,
    REISSNER_KEY_LIGHT = 1,
    REISSNER_KEY_LIGHT_POINT = 2 /* light when excite.width = 0 in both scenes, else heavy */
} reissner_key_weight;
/* The weight of key i (HEAVY for an i out of range). */
REISSNER_API reissner_key_weight reissner_scene_key_weight(int i);
/* The index of the first key, in key order, whose values differ between a and b and that is
 * not light for these two scenes; -1 if there is none (b runs on a's plan; also for a NULL
 * argument).  Compares every field a key sets, exactly (pass validated scenes: validation derives
 * σ0/σ1 from T60 and normalises the direction).  No allocation: real-time safe. */
REISSNER_API int reissner_scene_heavy_difference(const reissner_scene *a, const reissner_scene *b);
/* The light keys as a line of text into buf (n bytes, truncated to fit), returns buf: sections
 * whose keys are all light as "section.*", the others' light keys as "section.a/b/c". */
REISSNER_API const char *reissner_scene_light_keys_text(char *buf, size_t n);


/* The effective cutoff of a scene in Hz: synth.cutoff, or min(20 kHz, 0.45 fs) when it is 0. */
REISSNER_API double reissner_scene_effective_cutoff(const reissner_scene *s);

/* The raised-cosine strike pulse (MATH §7): F(t) = A ½ (1 − cos(2π t/T)) for 0 ≤ t ≤ T. */
REISSNER_API double reissner_strike_force(double t, double amplitude, double duration);

/* Render samples [start, start + n) of the scene's built-in excitation at sample rate fs into
 * buf (a strike at excite.time; zeros for kind = signal). */
REISSNER_API void reissner_scene_excitation(const reissner_scene *s, double fs, size_t start,
                                            size_t n, double *buf);

#ifdef __cplusplus
}
#endif
#endif

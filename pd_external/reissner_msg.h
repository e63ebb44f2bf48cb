/* reissner~ — the messages of the Pd external as plain C (no Pd dependency), so that they can be
 * unit-tested and fuzzed (fuzz/fuzz_pdmsg.c).
 *
 *   rmsg_parse:  selector + atoms (floats or symbols, as Pd delivers them) -> an action
 *   rmsg_apply:  an action's scene keys applied to a copy of a scene (all or nothing)
 *
 * Every error message names the parameter, the value given and what is accepted; the external
 * prefixes it with "reissner~: " and posts it with pd_error. */
#ifndef REISSNER_MSG_H
#define REISSNER_MSG_H
#include <reissner/reissner.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RMSG_MAXATOMS 64
#define RMSG_KEYLEN 64
#define RMSG_VALLEN 1024
#define RMSG_MAXPAIRS 2

/* One Pd atom: a float (Pd's t_float, passed as double) or a symbol. */
typedef struct {
    int is_float;
    double f;
    const char *s;
} rmsg_atom;

typedef enum {
    RMSG_STRIKE = 0, /* strike [amp [dur]] */
    RMSG_SET,        /* set / order / cutoff / excite / listen: scene keys in `key`, `value` */
    RMSG_PRESET,     /* preset name: the whole scene from a preset */
    RMSG_RESET,      /* reset: state to rest */
    RMSG_INFO        /* info: print the model summary */
} rmsg_kind;

typedef struct {
    rmsg_kind kind;
    /* strike: has_amp / has_dur say whether they were given (else the scene's excite.amplitude
     * and excite.duration are used) */
    int has_amp, has_dur;
    double amp, dur;
    /* set: npairs keys, applied in order */
    int npairs;
    char key[RMSG_MAXPAIRS][RMSG_KEYLEN];
    char value[RMSG_MAXPAIRS][RMSG_VALLEN];
    /* preset */
    char preset[REISSNER_NAMELEN];
} rmsg_action;

/* The selectors understood, space-separated (for messages and the help patch). */
extern const char *const rmsg_selectors;

/* Parse one message.  REISSNER_OK and *a filled, or EINVAL with err (REISSNER_ERRLEN bytes). */
reissner_status rmsg_parse(const char *sel, int argc, const rmsg_atom *argv, rmsg_action *a,
                           char *err);

/* Keys that never need a new plan in the external (the strike's amplitude and duration, and the
 * keys reissner~ does not use: excite.time, excite.kind, excite.file, synth.duration). */
int rmsg_key_is_light(const char *key);

/* Apply the keys of an RMSG_SET or RMSG_PRESET action to *scene, all or nothing: on error *scene
 * is unchanged.  *replan (may be NULL) is set to 1 when a key other than the light ones was
 * applied.  Keys reissner~ refuses: synth.sample_rate (Pd's rate rules) and synth.engine =
 * reference (far from real time; use reissner-render). */
reissner_status rmsg_apply(const rmsg_action *a, reissner_scene *scene, int *replan, char *err);

/* Split a text line "selector atom atom ..." in place (spaces and tabs; a trailing ';' is dropped)
 * into *sel and up to max atoms, numbers becoming floats as Pd would read them (single
 * precision).  Returns the number of atoms, or -1 for an empty line or too many atoms. */
int rmsg_tokenize(char *line, const char **sel, rmsg_atom *atoms, int max);

/* A float atom as the shortest text that reads back to the same single-precision value. */
void rmsg_format_float(double f, char *buf, size_t n);

#ifdef __cplusplus
}
#endif
#endif

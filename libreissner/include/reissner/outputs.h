/* libreissner — the output quantities a scene may listen to (MATH §7): components of u, the
 * world displacement of the centroid and its rates, the wrench on the support.  Their
 * evaluations (linear, jet-expanded, exact) live in one file, outputs.c. */
#ifndef REISSNER_OUTPUTS_H
#define REISSNER_OUTPUTS_H
#include <stddef.h>
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What an output channel reads. */
typedef enum {
    REISSNER_OUT_U = 0,       /* component `index` (0..5 = a1 a2 a3 b1 b2 b3) of u at X */
    REISSNER_OUT_X = 1,       /* world displacement of the centroid, index 0..2 = x1 x2 x3 */
    REISSNER_OUT_SUPPORT = 2  /* wrench on the support at X = 0, world axes, minus prestress:
                                 index 0..5 = f1 f2 f3 m1 m2 m3 (f1 axial) */
} reissner_out_kind;

typedef struct {
    reissner_out_kind kind;
    int index;        /* component, see above */
    int deriv;        /* 0 value, 1 velocity (.vel), 2 acceleration (.acc); 0 for support */
    double position;  /* fraction of the length in [0, 1] (ignored for support) */
} reissner_output;

/* The accepted listen quantity names, as text for messages. */
#define REISSNER_OUTPUT_NAMES                                                                              \
    "a1 a2 a3 b1 b2 b3 x1 x2 x3, each optionally with .vel or .acc, and support.f1 support.f2 "   \
    "support.f3 support.m1 support.m2 support.m3"

/* 1 if o is a valid quantity (kind, index and derivative in range), else 0. */
REISSNER_API int reissner_output_valid(const reissner_output *o);

/* Parse a listen quantity name ("b2", "x1.vel", "support.f1", ...) into o (position untouched). */
REISSNER_API reissner_status reissner_output_parse(const char *name, reissner_output *o, char *err);
/* The canonical name of an output quantity into buf (>= 32 bytes). */
REISSNER_API void reissner_output_name(const reissner_output *o, char *buf, size_t n);

#ifdef __cplusplus
}
#endif
#endif

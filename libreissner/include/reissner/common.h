/* libreissner — common definitions: status codes, error buffers, shared enums.
 *
 * Conventions (MATH §1): a twist is a 6-vector (ω, v), rotation part first; matrices are
 * row-major double arrays (3x3 = double[9], 4x4 = double[16], 6x6 = double[36]).
 *
 * Errors: functions that can fail return a reissner_status and, when given a non-NULL
 * `char *err`, write a one-line message of at most REISSNER_ERRLEN bytes (including the NUL) that
 * names the parameter, its value and the accepted range. */
#ifndef REISSNER_COMMON_H
#define REISSNER_COMMON_H
#include <stddef.h>

/* REISSNER_API marks what the shared libraries export (as Opus's OPUS_EXPORT does).  The library
 * objects are compiled with -fvisibility=hidden and -DREISSNER_BUILD: whatever a public header
 * does not declare with REISSNER_API (the internal rs_* functions) stays inside the library.
 * On Windows the same mark is __declspec(dllexport) while the library is built and
 * __declspec(dllimport) for its users (define REISSNER_STATIC when linking the static library).
 * Every function a public header declares carries it (scripts/add-export-macro.sh puts it in);
 * `make check` (check-boundaries) checks that libreissner.so exports exactly those. */
#ifndef REISSNER_API
#if defined(_WIN32) || defined(__CYGWIN__)
#if defined(REISSNER_STATIC)
#define REISSNER_API
#elif defined(REISSNER_BUILD)
#define REISSNER_API __declspec(dllexport)
#else
#define REISSNER_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) && __GNUC__ >= 4
#define REISSNER_API __attribute__((visibility("default")))
#else
#define REISSNER_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define REISSNER_ERRLEN 512

typedef enum {
    REISSNER_OK = 0,
    REISSNER_EINVAL = -1,   /* an argument or parameter out of its accepted range */
    REISSNER_ENOMEM = -2,   /* allocation failed */
    REISSNER_EIO = -3,      /* file could not be read or written */
    REISSNER_EPARSE = -4,   /* syntax error in a scene file */
    REISSNER_ENUM = -5,     /* a numerical failure (eigen-solver, non-finite state, ...) */
    REISSNER_EUNSUP = -6    /* a combination of settings that is not supported */
} reissner_status;

/* How a sampled signal is reconstructed between samples (MATH §6). */
typedef enum {
    REISSNER_HOLD_ZOH = 0,  /* zero-order hold: constant over [t_n, t_{n+1}) */
    REISSNER_HOLD_FOH = 1,  /* first-order hold: linear between t_n and t_{n+1} */
    REISSNER_HOLD_CUBIC = 2 /* internal sources only (synth.hold): the cubic through the last four
                               source evaluations while the input is silent, FOH while it is not
                               (MATH §6, D12) */
} reissner_hold;

/* Twist boundary condition at both ends (MATH §2). */
typedef enum {
    REISSNER_TWIST_FIXED = 0, /* a1 = 0 at the ends: a1 ∝ sin(qX) */
    REISSNER_TWIST_FREE = 1   /* ball joint: a1 ∝ cos(qX), k = 0 is the rigid spin */
} reissner_twist;

/* Library version string, e.g. "0.1.0". */
REISSNER_API const char *reissner_version(void);

/* Human-readable name of a status code (never NULL). */
REISSNER_API const char *reissner_strerror(reissner_status st);

/* The FFTW planner lock.  FFTW's planner is not thread-safe (only fftw_execute is): every FFTW
 * planner call of libreissner and libreissner-analysis (plan creation and destruction) is made
 * between reissner_fftw_lock() and reissner_fftw_unlock(), so that models, synths and analyzers
 * may be created and freed from several threads at once.  An application that plans or destroys
 * FFTW plans itself, in threads that may run while it creates or frees libreissner objects,
 * takes the same lock around those calls.  One process-wide mutex, not recursive: never create
 * or free a libreissner object while holding it. */
REISSNER_API void reissner_fftw_lock(void);
REISSNER_API void reissner_fftw_unlock(void);

#ifdef __cplusplus
}
#endif
#endif

/* libreissner — internal helpers shared by the implementation files (not installed). */
#ifndef REISSNER_INTERNAL_H
#define REISSNER_INTERNAL_H
#include <stdarg.h>
#include "reissner/common.h"

#define RS_PI 3.14159265358979323846264338327950288
#define RS_LN10 2.30258509299404568401799145468436421

/* Write a formatted message into err (REISSNER_ERRLEN bytes) if err != NULL; returns st. */
reissner_status rs_error(char *err, reissner_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Check lo <= v <= hi and finite; on failure write "<what> = <v> is out of range [lo, hi]". */
reissner_status rs_check_range(char *err, const char *what, double v, double lo, double hi);
#endif

/* libreissner — version, status strings and error helpers. */
#include <math.h>
#include <stdio.h>
#include "internal.h"

const char *reissner_version(void) { return "0.1.0"; }

const char *reissner_strerror(reissner_status st)
{
    switch (st) {
    case REISSNER_OK: return "ok";
    case REISSNER_EINVAL: return "invalid argument";
    case REISSNER_ENOMEM: return "out of memory";
    case REISSNER_EIO: return "input/output error";
    case REISSNER_EPARSE: return "parse error";
    case REISSNER_ENUM: return "numerical failure";
    case REISSNER_EUNSUP: return "unsupported combination";
    }
    return "unknown status";
}

reissner_status rs_error(char *err, reissner_status st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, REISSNER_ERRLEN, fmt, ap);
        va_end(ap);
        /* one line whatever the caller's text held: control characters become '?' */
        for (char *p = err; *p; p++)
            if ((unsigned char)*p < 32 || *p == 127) *p = '?';
    }
    return st;
}

reissner_status rs_check_range(char *err, const char *what, double v, double lo, double hi)
{
    if (!(v >= lo && v <= hi))
        return rs_error(err, REISSNER_EINVAL, "%s = %g is out of range (accepted: %g to %g)", what,
                        v, lo, hi);
    return REISSNER_OK;
}

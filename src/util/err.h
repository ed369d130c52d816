/* err.h — the one writer of a message into a caller's err buffer for the
 * library's functions that return a status or an object: formatted, cut to
 * errlen, nothing written when the buffer is NULL or empty. */
#ifndef SPURDYN_UTIL_ERR_H
#define SPURDYN_UTIL_ERR_H

#include "spurdyn/status.h"

#include <stdarg.h>
#include <stdio.h>

/* Returns SD_ERR_INPUT, so that a check can end in `return sd_err(...)`. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static inline int sd_err(char *err, size_t errlen, const char *fmt, ...)
{
    if (err && errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return SD_ERR_INPUT;
}

/* The same for a function that returns an object: NULL. */
#define sd_err_null(...) (sd_err(__VA_ARGS__), NULL)

#endif

/* err.h — the one writer of a message into a caller's err buffer for the
 * lower layers (util, geometry, stiffness, friction): formatted, cut to
 * errlen, nothing written when the buffer is NULL or empty. */
#ifndef SPURDYN_UTIL_ERR_H
#define SPURDYN_UTIL_ERR_H

#include "spurdyn/status.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#if defined(__GNUC__)
#define SD_ERR_FORMAT __attribute__((format(printf, 3, 4)))
#else
#define SD_ERR_FORMAT
#endif

static inline void sd_verr(char *err, size_t errlen, const char *fmt, va_list ap)
{
    if (err && errlen) vsnprintf(err, errlen, fmt, ap);
}

/* Returns SD_ERR_INPUT, so that a check can end in `return sd_err(...)`. */
SD_ERR_FORMAT static inline int sd_err(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sd_verr(err, errlen, fmt, ap);
    va_end(ap);
    return SD_ERR_INPUT;
}

/* The same for a function that returns an object: NULL. */
SD_ERR_FORMAT static inline void *sd_err_null(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sd_verr(err, errlen, fmt, ap);
    va_end(ap);
    return NULL;
}

#endif

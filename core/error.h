/* error.h (internal): the one helper that records a failure in an osdm_error. */
#ifndef OSDM_INTERNAL_ERROR_H
#define OSDM_INTERNAL_ERROR_H

#include "osdm/osdm_error.h"

#if defined(__GNUC__)
#define OSDM_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define OSDM_PRINTF(a, b)
#endif

/* Fills err (if not NULL) with status s and a printf-formatted one-line message; returns s. */
osdm_status osdm_fail(osdm_error *err, osdm_status s, const char *fmt, ...) OSDM_PRINTF(3, 4);

#endif

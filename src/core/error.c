/* Status names and error formatting. */
#include "core.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

const char *srm_status_str(srm_status status)
{
    switch (status) {
    case SRM_OK: return "ok";
    case SRM_ERR_IO: return "i/o error";
    case SRM_ERR_PARSE: return "parse error";
    case SRM_ERR_INVALID: return "invalid argument";
    case SRM_ERR_NOMEM: return "out of memory";
    case SRM_ERR_TOPOLOGY: return "unsupported topology";
    case SRM_ERR_UNSUPPORTED: return "unsupported";
    case SRM_ERR_NUMERIC: return "numerical failure";
    case SRM_ERR_INTERNAL: return "internal error";
    }
    return "unknown status";
}

void srm_error_clear(srm_error *err)
{
    if (!err) return;
    memset(err, 0, sizeof *err);
    err->offset = -1;
}

srm_status srm_vfail(srm_error *err, srm_status status, const char *fmt, va_list ap)
{
    if (err) {
        err->status = status;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
    }
    return status;
}

srm_status srm_fail(srm_error *err, srm_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    srm_vfail(err, status, fmt, ap);
    va_end(ap);
    return status;
}

srm_status srm_fail_at(srm_error *err, srm_status status, const char *file, long line,
                       long long offset, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    srm_vfail(err, status, fmt, ap);
    va_end(ap);
    if (err) {
        snprintf(err->file, sizeof err->file, "%s", file ? file : "");
        err->line = line;
        err->offset = offset;
    }
    return status;
}

double srm_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

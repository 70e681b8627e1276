/* Atomic output files: write to a temporary file in the target's directory, then rename it
 * into place, so a failure never leaves a partial file nor damages an existing one. */
#ifndef SRM_ATOMIC_H
#define SRM_ATOMIC_H

#include <stdio.h>

#include "core.h"

typedef struct srm_atomic_file {
    FILE *fp;          /* write here */
    char path[4096];   /* final name */
    char tmp[4096];    /* temporary name */
} srm_atomic_file;

/* Creates the temporary file. Fails with SRM_ERR_IO and a message naming `path`. */
srm_status srm_atomic_begin(srm_atomic_file *af, const char *path, srm_error *err);
/* Flushes, closes and renames into place; on any write error removes the temporary file and
 * fails (the destination is untouched). */
srm_status srm_atomic_commit(srm_atomic_file *af, srm_error *err);
/* Closes and removes the temporary file; NULL-safe and idempotent. */
void srm_atomic_abort(srm_atomic_file *af);

#endif

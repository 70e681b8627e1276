/* Atomic output files (see atomic.h). The temporary file lives beside the destination so that
 * rename(2) stays within one file system and is atomic. */
#include "atomic.h"

#include <errno.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

srm_status srm_atomic_begin(srm_atomic_file *af, const char *path, srm_error *err)
{
    memset(af, 0, sizeof *af);
    size_t n = strlen(path);
    if (n == 0 || n + 16 >= sizeof af->path)
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1, "%s: output path is empty or too long", path);
    memcpy(af->path, path, n + 1);
    snprintf(af->tmp, sizeof af->tmp, "%s.tmpXXXXXX", path);
    int fd = mkstemp(af->tmp);
    if (fd < 0) {
        int e = errno;
        af->tmp[0] = 0;
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1, "%s: cannot create output file: %s", path, strerror(e));
    }
    af->fp = fdopen(fd, "wb");
    if (!af->fp) {
        int e = errno;
        close(fd);
        unlink(af->tmp);
        af->tmp[0] = 0;
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1, "%s: cannot open output file: %s", path, strerror(e));
    }
    return SRM_OK;
}

srm_status srm_atomic_commit(srm_atomic_file *af, srm_error *err)
{
    int bad = ferror(af->fp);
    int e = errno;
    if (fflush(af->fp) != 0) bad = 1, e = errno;
    /* the mode of mkstemp (0600) is too strict for an ordinary output file */
    mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fileno(af->fp), 0666 & ~mask) != 0) bad = 1, e = errno;
    if (fclose(af->fp) != 0) bad = 1, e = errno;
    af->fp = NULL;
    if (!bad && rename(af->tmp, af->path) != 0) bad = 1, e = errno;
    if (bad) {
        unlink(af->tmp);
        af->tmp[0] = 0;
        return srm_fail_at(err, SRM_ERR_IO, af->path, 0, -1, "%s: writing failed: %s", af->path, strerror(e));
    }
    af->tmp[0] = 0;
    return SRM_OK;
}

void srm_atomic_abort(srm_atomic_file *af)
{
    if (!af) return;
    if (af->fp) fclose(af->fp);
    af->fp = NULL;
    if (af->tmp[0]) unlink(af->tmp);
    af->tmp[0] = 0;
}

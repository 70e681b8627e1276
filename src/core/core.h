/* Internal helpers shared by every stage: allocation through the user hooks, error reporting,
 * checked size arithmetic, timing. Not installed. */
#ifndef SRM_CORE_H
#define SRM_CORE_H

#include "srmesh.h"

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define SRM_NONE UINT32_MAX /* "no index" marker for uint32_t indices */

#if defined(__GNUC__)
#define SRM_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define SRM_PRINTF(fmt, args)
#endif

/* Allocation through the hooks of srm_set_allocator. srm_alloc_array fails (returns NULL)
 * when count * size overflows; zero-sized requests return a valid unique pointer. */
void *srm_alloc(size_t size);
void *srm_calloc(size_t count, size_t size);
void *srm_alloc_array(size_t count, size_t size);
void *srm_realloc_array(void *ptr, size_t count, size_t size);
void srm_free(void *ptr);

/* Formats a message into err (when non-NULL), records the status and returns it, so callers
 * write `return srm_fail(err, SRM_ERR_PARSE, "...", ...);`. */
srm_status srm_fail(srm_error *err, srm_status status, const char *fmt, ...) SRM_PRINTF(3, 4);
srm_status srm_vfail(srm_error *err, srm_status status, const char *fmt, va_list ap);
/* Like srm_fail, also recording the file name and a line (text) or byte offset (binary);
 * pass line 0 or offset -1 when it does not apply. The message should already name them. */
srm_status srm_fail_at(srm_error *err, srm_status status, const char *file, long line,
                       long long offset, const char *fmt, ...) SRM_PRINTF(6, 7);
/* Resets err to "no error". NULL-safe. */
void srm_error_clear(srm_error *err);

/* Overflow-checked arithmetic: return false on overflow. */
bool srm_mul_size(size_t a, size_t b, size_t *out);
bool srm_add_size(size_t a, size_t b, size_t *out);

/* The faces around each vertex of mesh (CSR): vertex v's faces, in increasing order, are
 * faces[start[v] .. start[v+1]); start has vertex_count + 1 entries, faces 3 face_count. When
 * slot is non-NULL it receives, per face corner 3f + c, the place of f in its vertex's list.
 * SRM_ERR_NOMEM (nothing left allocated) when memory runs out; the caller frees the arrays. */
srm_status srm_mesh_vertex_faces(const srm_mesh *mesh, uint32_t **start, uint32_t **faces,
                                 uint32_t **slot);

/* Monotonic wall clock in seconds. */
double srm_now(void);

#endif

/* srmesh — semi-regular remeshing of triangle meshes.
 *
 * The one public header of libsrmesh. Data structs are plain and transparent; every struct that
 * owns memory has a NULL-safe srm_*_free. Every fallible function returns srm_status and fills an
 * optional srm_error. The library never prints, exits or aborts on bad input.
 *
 * Conventions: positions are double[3] per vertex, triangles uint32_t[3] per face, counter-
 * clockwise seen from outside. Indices are 0-based.
 */
#ifndef SRMESH_H
#define SRMESH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SRM_VERSION_MAJOR 0
#define SRM_VERSION_MINOR 1
#define SRM_VERSION_PATCH 0
#define SRM_VERSION_STRING "0.1.0"

/* ------------------------------------------------------------------------------------------ */
/* Status and errors                                                                          */
/* ------------------------------------------------------------------------------------------ */

typedef enum srm_status {
    SRM_OK = 0,
    SRM_ERR_IO,          /* a file could not be opened, read or written */
    SRM_ERR_PARSE,       /* malformed file content */
    SRM_ERR_INVALID,     /* invalid argument or option value */
    SRM_ERR_NOMEM,       /* an allocation failed */
    SRM_ERR_TOPOLOGY,    /* the mesh's topology is not supported by the requested operation */
    SRM_ERR_UNSUPPORTED, /* a valid but unsupported feature (file variant, property type) */
    SRM_ERR_NUMERIC,     /* a numerical method failed (singular system, no convergence) */
    SRM_ERR_INTERNAL     /* a broken internal invariant: a bug, please report it */
} srm_status;

/* A short constant English name of a status, e.g. "parse error". */
const char *srm_status_str(srm_status status);

/* Filled by failing functions when the caller passes one. `message` is a complete sentence
 * that names the file, the place (line or byte offset) and the problem where they apply. */
typedef struct srm_error {
    srm_status status;
    char message[1024];
    char file[512]; /* file name, empty when not about a file */
    long line;      /* 1-based text line, 0 when not applicable */
    long long offset; /* byte offset in a binary file, -1 when not applicable */
} srm_error;

/* ------------------------------------------------------------------------------------------ */
/* Memory                                                                                     */
/* ------------------------------------------------------------------------------------------ */

/* Every allocation of the library goes through these hooks. Set them before any other call
 * (process-wide; meant for embedding applications and for failure-injection tests). NULL
 * restores the C library's malloc/realloc/free. */
typedef struct srm_allocator {
    void *(*malloc_fn)(size_t size, void *user);
    void *(*realloc_fn)(void *ptr, size_t size, void *user);
    void (*free_fn)(void *ptr, void *user);
    void *user;
} srm_allocator;
void srm_set_allocator(const srm_allocator *allocator);

/* ------------------------------------------------------------------------------------------ */
/* Mesh                                                                                       */
/* ------------------------------------------------------------------------------------------ */

typedef struct srm_mesh {
    size_t vertex_count;
    size_t face_count;
    double *positions;   /* 3 * vertex_count */
    uint32_t *triangles; /* 3 * face_count */
    double *texcoords;   /* optional (NULL): 2 per vertex */
    uint8_t *colors;     /* optional (NULL): RGB per vertex */
} srm_mesh;

/* Allocates positions and triangles (uninitialized) for the given counts; optional arrays
 * stay NULL. On failure the mesh is left empty. */
srm_status srm_mesh_init(srm_mesh *mesh, size_t vertex_count, size_t face_count);
/* Frees all arrays and zeroes the struct; NULL-safe. */
void srm_mesh_free(srm_mesh *mesh);
/* Deep copy (including optional arrays). */
srm_status srm_mesh_copy(srm_mesh *dst, const srm_mesh *src);

/* SRM_SECTION_IO */

/* SRM_SECTION_TOPOLOGY */

/* SRM_SECTION_METRIC */

/* SRM_SECTION_RENDER */

/* SRM_SECTION_REMESH */

#ifdef __cplusplus
}
#endif
#endif /* SRMESH_H */

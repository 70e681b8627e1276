/* Internal helpers of the measures in src/metric (DESIGN.md §7): the undirected edge table
 * of a triangle soup and mesh checks shared by distance.c, quality.c and flipped.c. */
#ifndef SRM_METRIC_H
#define SRM_METRIC_H

#include "core/core.h"

/* Unique undirected edges of a triangle soup, sorted by (v0, v1) with v0 < v1. Edges of faces
 * that repeat an index (a == b) are skipped. */
typedef struct srm_edge_table {
    size_t count;
    uint32_t *v;     /* 2 * count */
    uint32_t *faces; /* count: number of face sides on the edge (1 = boundary, >2 non-manifold) */
} srm_edge_table;

srm_status srm_edge_table_build(srm_edge_table *edges, const uint32_t *triangles,
                                size_t face_count);
void srm_edge_table_free(srm_edge_table *edges);

/* SRM_ERR_INVALID (naming `what`, e.g. "mesh A") when the mesh has no faces, an index out of
 * range, or a non-finite coordinate on a used vertex. */
srm_status srm_metric_check_mesh(const srm_mesh *mesh, const char *what, srm_error *err);

/* Bounding-box diagonal of the vertices used by faces (0 when there are none). */
double srm_metric_used_diagonal(const srm_mesh *mesh);

/* Number of OpenMP threads to use for a `threads` option (0 = the OpenMP default). */
int srm_metric_threads(int threads);

#endif

/* Double-precision bounding-volume hierarchies over triangles, shared by the stages:
 *  - srm_bvh3: closest point on a 3D triangle surface (surface distance, DESIGN.md §7; flipped
 *    triangle counts; resampling fallbacks);
 *  - srm_bvh2: point location in 2D triangles (the image of a chart under ρ_b, paper §3.4 /
 *    DESIGN.md §5.6) with a nearest-triangle fallback for points outside all of them.
 *
 * Both are built once (binned SAH over triangle centroids, O(n log n)) and then read-only:
 * any number of threads may query one tree at the same time. The trees copy the triangle
 * corners they need, so the caller's arrays may be freed after the build. */
#ifndef SRM_BVH_H
#define SRM_BVH_H

#include "core.h"

/* ---------------------------------------------------------------------------------------- */
/* Exact closest points on single triangles (used by the trees, exposed for tests and for  */
/* callers that already know the triangle).                                                */
/* ---------------------------------------------------------------------------------------- */

/* Closest point of triangle (a, b, c) to p in 3D: writes the point and its barycentric
 * coordinates (w.r.t. a, b, c; each in [0, 1], summing to 1) and returns the squared distance.
 * Degenerate triangles (collinear or coincident corners) are handled as the segments they
 * are, without NaN. */
double srm_closest_point_triangle3(const double p[3], const double a[3], const double b[3],
                                   const double c[3], double closest[3], double bary[3]);

/* The same in 2D. */
double srm_closest_point_triangle2(const double p[2], const double a[2], const double b[2],
                                   const double c[2], double closest[2], double bary[3]);

/* ---------------------------------------------------------------------------------------- */
/* 3D: closest point on a triangle surface                                                  */
/* ---------------------------------------------------------------------------------------- */

typedef struct srm_bvh_node3 {
    double lo[3], hi[3];
    uint32_t start; /* leaf: first triangle slot; inner: index of the second child */
    uint32_t count; /* leaf: number of triangles (> 0); inner: 0 (first child is this + 1) */
} srm_bvh_node3;

typedef struct srm_bvh3 {
    srm_bvh_node3 *nodes;
    uint32_t node_count;
    uint32_t tri_count; /* triangles in the tree */
    uint32_t *face;     /* tri_count: caller's face index of each slot (leaf order) */
    double *corners;    /* 9 * tri_count: corner positions of each slot */
} srm_bvh3;

typedef struct srm_bvh3_hit {
    uint32_t face;   /* caller's face index, SRM_NONE when nothing was found */
    double point[3]; /* closest point */
    double bary[3];  /* its barycentric coordinates w.r.t. the face's corners, in order */
    double dist2;    /* squared distance */
} srm_bvh3_hit;

/* Builds a tree over the faces `subset[0..subset_count)` of (positions, triangles), or over
 * all face_count faces when subset is NULL. Indices are checked against vertex_count and
 * face_count (SRM_ERR_INVALID). An empty set gives a valid tree whose queries find nothing. */
srm_status srm_bvh3_build(srm_bvh3 *bvh, const double *positions, size_t vertex_count,
                          const uint32_t *triangles, size_t face_count, const uint32_t *subset,
                          size_t subset_count, srm_error *err);
void srm_bvh3_free(srm_bvh3 *bvh);

/* Closest point of the surface to p among points closer than sqrt(max_dist2) (pass INFINITY
 * for no bound). Returns false (hit->face = SRM_NONE) when there is none. Ties between
 * triangles at equal distance go to the first one met; the answer is deterministic. */
bool srm_bvh3_closest(const srm_bvh3 *bvh, const double p[3], double max_dist2, srm_bvh3_hit *hit);

/* ---------------------------------------------------------------------------------------- */
/* 2D: point location                                                                       */
/* ---------------------------------------------------------------------------------------- */

typedef struct srm_bvh_node2 {
    double lo[2], hi[2];
    uint32_t start, count; /* as in srm_bvh_node3 */
} srm_bvh_node2;

typedef struct srm_bvh2 {
    srm_bvh_node2 *nodes;
    uint32_t node_count;
    uint32_t tri_count;
    uint32_t *face;
    double *corners;   /* 6 * tri_count */
    double max_extent; /* largest bounding-box side of any triangle (pads location boxes) */
} srm_bvh2;

typedef struct srm_bvh2_hit {
    uint32_t face;  /* caller's face index, SRM_NONE when nothing was found */
    double bary[3]; /* barycentric coordinates of the point (locate: may be slightly < 0
                     * within the tolerance; nearest: of the closest point) */
    double dist2;   /* nearest: squared distance to the triangle; locate: 0 */
} srm_bvh2_hit;

/* Builds a 2D tree from `uv` (2 per vertex) as srm_bvh3_build does. */
srm_status srm_bvh2_build(srm_bvh2 *bvh, const double *uv, size_t vertex_count,
                          const uint32_t *triangles, size_t face_count, const uint32_t *subset,
                          size_t subset_count, srm_error *err);
void srm_bvh2_free(srm_bvh2 *bvh);

/* Finds a triangle that contains q: one whose barycentric coordinates of q are all >= -tol
 * (tol is relative, e.g. 1e-10; 0 means exact). A point on an edge or vertex shared by several
 * triangles is found in one of them, never missed: the edge functions are evaluated in a
 * canonical vertex order, so the two triangles of a shared edge see exactly opposite values.
 * The first triangle met that contains q exactly (all coordinates >= 0) wins; otherwise the
 * one within the tolerance where q is deepest (largest smallest coordinate). Triangles with
 * (numerically) zero area never contain anything. Either orientation of the triangles is
 * accepted. Returns false (hit->face = SRM_NONE) when no triangle contains q. */
bool srm_bvh2_locate(const srm_bvh2 *bvh, const double q[2], double tol, srm_bvh2_hit *hit);

/* The triangle nearest to q (distance 0 when q is inside one) with the barycentric
 * coordinates of the closest point; the fallback for points outside all triangles. Returns
 * false only for an empty tree. */
bool srm_bvh2_nearest(const srm_bvh2 *bvh, const double q[2], srm_bvh2_hit *hit);

/* ---------------------------------------------------------------------------------------- */
/* Internal to bvh.c / bvh2.c: the shared builder.                                          */
/* ---------------------------------------------------------------------------------------- */

/* Closest point of p on the three edges of (a, b, c) (a degenerate triangle is the union of
 * its edges; outside a 2D triangle the closest point lies on an edge), with the barycentric
 * coordinates of that point; returns the squared distance. 2D callers pass z = 0. */
double srm_closest_on_edges3(const double p[3], const double a[3], const double b[3],
                             const double c[3], double closest[3], double bary[3]);

/* Builds the node hierarchy over n items of dimension dim (2 or 3) given their boxes
 * (box[2*dim*i .. ]: dim lows then dim highs). Writes the item order of the leaf slots into
 * order (n entries) and the nodes (at most 2n - 1, in srm_bvh_node3 layout; for dim 2 the z
 * bounds are 0). */
srm_status srm_bvh_build_nodes(int dim, uint32_t n, const double *box, uint32_t *order,
                               srm_bvh_node3 **nodes, uint32_t *node_count);

#endif

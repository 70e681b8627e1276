/* Half-edge view of a manifold, consistently oriented triangle mesh: what every algorithm
 * stage walks (one-rings in CCW order, edges, boundary loops, components).
 *
 * Half-edge h = 3f + k runs from triangles[h] to triangles[3f + (k+1)%3]; face(h) = h/3.
 * twin[h] is the opposite half-edge, or SRM_NONE on a surface boundary. For every used vertex
 * out[v] is an outgoing half-edge; on a boundary vertex it is the one whose twin is SRM_NONE,
 * so that rotating CCW from it (srm_topo_ccw) visits the whole fan. Unused vertices have
 * out[v] == SRM_NONE. */
#ifndef SRM_TOPO_H
#define SRM_TOPO_H

#include "core.h"

typedef struct srm_topo {
    uint32_t vertex_count;
    uint32_t face_count;
    uint32_t edge_count;
    const uint32_t *tri; /* the mesh's triangles (borrowed) */
    uint32_t *twin;      /* 3F */
    uint32_t *out;       /* V */
    uint32_t *edge_of;   /* 3F: undirected edge id of each half-edge */
    uint32_t *edge_he;   /* E: one half-edge of each edge (the one without twin on a boundary) */
} srm_topo;

static inline uint32_t srm_he_next(uint32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
static inline uint32_t srm_he_prev(uint32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }
static inline uint32_t srm_he_face(uint32_t h) { return h / 3; }
static inline uint32_t srm_he_src(const srm_topo *t, uint32_t h) { return t->tri[h]; }
static inline uint32_t srm_he_dst(const srm_topo *t, uint32_t h) { return t->tri[srm_he_next(h)]; }

/* Next outgoing half-edge of the same source vertex, counter-clockwise; SRM_NONE past the
 * last face of a boundary fan. */
static inline uint32_t srm_topo_ccw(const srm_topo *t, uint32_t h)
{
    return t->twin[srm_he_prev(h)];
}
/* Previous outgoing half-edge, clockwise; SRM_NONE before the first face of a boundary fan. */
static inline uint32_t srm_topo_cw(const srm_topo *t, uint32_t h)
{
    uint32_t o = t->twin[h];
    return o == SRM_NONE ? SRM_NONE : srm_he_next(o);
}
static inline bool srm_topo_is_boundary_vertex(const srm_topo *t, uint32_t v)
{
    return t->out[v] != SRM_NONE && t->twin[t->out[v]] == SRM_NONE;
}

/* Builds the structure. Fails with SRM_ERR_TOPOLOGY (and a message naming the first offending
 * edge or vertex) when the mesh is not edge-manifold, has a pinched vertex, is inconsistently
 * oriented, or has a face with a repeated or out-of-range vertex. */
srm_status srm_topo_build(srm_topo *topo, const uint32_t *triangles, size_t face_count,
                          size_t vertex_count, srm_error *err);
void srm_topo_free(srm_topo *topo);

/* Number of faces around a used vertex (0 for unused ones). */
uint32_t srm_topo_face_degree(const srm_topo *t, uint32_t v);
/* Number of neighbouring vertices (= faces, +1 on the boundary). */
uint32_t srm_topo_valence(const srm_topo *t, uint32_t v);
/* Writes the one-ring of v in CCW order into ring (capacity cap); returns the valence (which
 * may exceed cap: then only cap entries are written). On a boundary vertex the ring runs from
 * the neighbour across the boundary edge out[v] to the neighbour across the other one. */
uint32_t srm_topo_ring(const srm_topo *t, uint32_t v, uint32_t *ring, uint32_t cap);

/* Boundary loops: loop_start has loop_count + 1 entries into he (boundary half-edges in
 * order, each one's dst is the next one's src). Caller frees with srm_free. */
srm_status srm_topo_boundary_loops(const srm_topo *t, uint32_t **loop_start, uint32_t **he,
                                   uint32_t *loop_count);

/* The sum of the angles of v's faces at v (2π at a flat interior vertex, π on a straight
 * stretch of the boundary, small at the tip of a spike; 0 at an unused vertex). */
double srm_topo_angle_sum(const srm_topo *t, const double *x, uint32_t v);
/* The turn of the surface boundary at v: π minus the sum of v's face angles (0 on a straight
 * stretch of the boundary and at an interior vertex, > 0 at a convex corner, < 0 at a notch). */
double srm_topo_boundary_turn(const srm_topo *t, const double *x, uint32_t v);
/* |turn| where v is a corner of the surface boundary, else 0: a turn of at least π/4 with less
 * than half of it at either boundary neighbour, so that a boundary that bends evenly, or zigzags
 * (a scan's holes), has no corners, and a sheet's corners are ones. */
double srm_topo_boundary_corner(const srm_topo *t, const double *x, uint32_t v);

/* Component label (0..count-1) of every face, by face adjacency. Caller frees. */
srm_status srm_topo_face_components(const srm_topo *t, uint32_t **label, uint32_t *count);

/* The relative sampling density w_f ≥ 1 of every face (core/density.c): 1 up to the curvature
 * of the SRM_DENSITY_QUANTILE share of the area, then proportional to the face's curvature, at
 * most max_ratio (≤ 1: all 1). face_area holds each face's area. */
srm_status srm_density_weights(const srm_topo *mesh_topo, const double *positions,
                               const double *face_area, double max_ratio, double *w,
                               srm_error *err);
/* The same per vertex: the area-weighted mean of the weights of its faces (1 for a vertex no
 * face with area uses). vw holds vertex_count entries. */
srm_status srm_density_vertex_weights(const srm_topo *mesh_topo, const double *positions,
                                      double max_ratio, double *vw, srm_error *err);

#endif

/* The base mesh B dual to a chartification (paper §2, end; DESIGN.md §1): what the
 * parameterization stage consumes. Internal API of src/base.
 *
 * Given the srm_tiling of chart/chart.h (tile of every input vertex, seed of every tile):
 * - base vertex b = tile b, placed at the input position of seed[b];
 * - base face F = a tile corner: the input triangle corner_face[F] = (x, y, z) whose three
 *   vertices lie in three different tiles; mesh.triangles[3F + k] is the tile of the input
 *   triangle's vertex k, so the base face has the input triangle's orientation (and B is oriented
 *   like the input). Base faces are numbered in the order of their input triangles;
 * - base edge e (numbering of topo.edge_he) = one tile-boundary curve between the tiles
 *   edge_tile[2e] = src(topo.edge_he[e]) and edge_tile[2e+1] = dst(topo.edge_he[e]). On a base
 *   boundary edge, edge_he[e] is the half-edge without twin (its face is the edge's only face)
 *   and the curve runs from the surface boundary into the surface;
 * - for each base edge, the input edges its curve crosses, in order: items
 *   curve_start[e] .. curve_start[e+1]), item i crossing the input edge
 *   (curve_in[i] in tile edge_tile[2e], curve_out[i] in tile edge_tile[2e+1]) and then running
 *   through the input face curve_face[i]. The curve is oriented with tile edge_tile[2e] on its
 *   left: it starts at the corner of the base face on the other side (face of the twin of
 *   edge_he[e]) — or, on a boundary edge, at the midpoint of its first crossed edge, which is the
 *   surface-boundary edge where the two tiles meet (boundary_node_in/out below) — and ends at the
 *   corner of face(edge_he[e]): its last curve_face is corner_face[face(edge_he[e])].
 *   As a polyline: [centroid(start corner)], mid(edge 0), centroid(curve_face[0]), mid(edge 1),
 *   ..., mid(edge n-1), centroid(curve_face[n-1]) = centroid(end corner).
 * - boundary_node_in/out[e]: for a base boundary edge, the surface-boundary input edge (vertex in
 *   edge_tile[2e], vertex in edge_tile[2e+1]) whose midpoint is where the two tiles meet on the
 *   surface boundary; SRM_NONE for interior base edges.
 * The tiles themselves (vertex lists, seeds, flooding distance) are in the srm_tiling. */
#ifndef SRM_BASE_H
#define SRM_BASE_H

#include "chart/chart.h"

typedef struct srm_base {
    srm_mesh mesh;         /* B: vertex per tile, face per corner (triangles CCW like the input) */
    srm_topo topo;         /* half-edge structure of mesh.triangles */
    uint32_t *corner_face; /* F_B: input triangle of each base face's tile corner */
    uint32_t *edge_tile; /* 2 E_B: the two tiles of each base edge (src, dst of topo.edge_he[e]) */
    uint32_t *curve_start; /* E_B + 1 */
    uint32_t *curve_in;    /* crossed input edges: vertex in edge_tile[2e] */
    uint32_t *curve_out;   /*                      vertex in edge_tile[2e+1] */
    uint32_t *curve_face;  /* input face after each crossed edge (SRM_NONE never occurs here) */
    uint32_t *boundary_node_in, *boundary_node_out; /* E_B; SRM_NONE for interior edges */
    uint32_t boundary_loop_count;
    long euler; /* V_B − E_B + F_B (= the input's) */
} srm_base;

void srm_base_free(srm_base *b);

/* Builds B from a tiling of the mesh (topo = srm_topo of mesh) and validates it: manifold
 * (srm_topo_build), the input's Euler characteristic (V − E + F of the used vertices) and number
 * of boundary loops, no repeated vertex in a face, no two faces on the same three vertices, no
 * face whose seeds are collinear (|(b−a)×(c−a)| ≤ 1e-12 · longest edge²). Any failure is
 * SRM_ERR_TOPOLOGY with a message naming the failing condition and where. The tiling must
 * satisfy the conditions of chart.h (srm_chart_tile's result does). */
srm_status srm_base_build(const srm_mesh *mesh, const srm_topo *topo, const srm_tiling *tiling,
                          srm_base *base, srm_error *err);

#endif

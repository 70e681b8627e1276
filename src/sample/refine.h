/* 1-to-4 refinement of the base mesh to level L with the hierarchical output order of
 * DESIGN.md §5.7 (paper §3.4: "the base mesh is recursively refined by one-to-four splits").
 *
 * Every output vertex is a point of the level-L barycentric grid of a base face: weights
 * (n−i−j, i, j)/n for the face's corners (triangles[3f+0], [3f+1], [3f+2]), n = 2^L. Points on
 * base edges and base vertices exist once, so every level is watertight.
 *
 * Vertex order is level-major: the V0 base vertices first (same indices), then the vertices new
 * at level 1 (edge midpoints by base edge, then face-interior points by base face), and so on:
 * the level-l mesh uses exactly the first level_vertex_count[l] vertices. Faces come in F0
 * blocks of 4^l, one per base face, in recursive 1-to-4 order, so that faces 4i…4i+3 of level
 * l+1 are the children of face i of level l. */
#ifndef SRM_REFINE_H
#define SRM_REFINE_H

#include "core/topo.h"

typedef struct srm_sample_site {
    uint32_t face;  /* a base face containing the point */
    uint16_t i, j;  /* grid coordinates: barycentric (n−i−j, i, j)/n in that face */
} srm_sample_site;

typedef struct srm_refinement {
    uint32_t level; /* L */
    uint32_t n;     /* 2^L */
    uint32_t base_vertex_count, base_face_count;
    uint32_t vertex_count;                          /* V_L */
    uint32_t level_vertex_count[SRM_MAX_LEVELS + 1]; /* V_l, l = 0..L */
    srm_sample_site *site;                          /* vertex_count */
    const uint32_t *base_tri;                       /* borrowed */
    const srm_topo *base_topo;                      /* borrowed */
    uint32_t *edge_vertex;                          /* E0 * (n−1): ids along each base edge */
    uint32_t *face_vertex;                          /* F0 * interior points per face */
} srm_refinement;

/* Builds the numbering. base_topo must outlive the refinement. */
srm_status srm_refine_build(srm_refinement *ref, const srm_topo *base_topo, uint32_t level,
                            srm_error *err);
void srm_refine_free(srm_refinement *ref);

/* Faces of level l ≤ L in hierarchical order: 3 * F0 * 4^l indices into the first V_l
 * vertices. */
size_t srm_refine_face_count(const srm_refinement *ref, uint32_t level);
void srm_refine_faces(const srm_refinement *ref, uint32_t level, uint32_t *triangles);

/* Global vertex id of grid point (i, j) of base face f (i, j ≥ 0, i + j ≤ n). */
uint32_t srm_refine_vertex(const srm_refinement *ref, uint32_t face, uint32_t i, uint32_t j);

#endif

/* Unfolding the resampled mesh (beyond the paper). Where the parameterization is strongly
 * anisotropic (a domain direction squeezed several times more than the other), three samples
 * that form a proper triangle in the domain can land almost on a line on the surface, on
 * different input triangles, and the output triangle then faces against the input: a few
 * faces in 10^4 on real models, at every level. Such a face is detected from the input
 * triangles its vertices were sampled from (their normals); a face of zero area counts as one.
 * It is repaired by moving its movable
 * vertices (not base vertices, not on the surface boundary) to the centroid of their output
 * neighbours and back onto the input surface (closest point), a move kept only when the faces
 * around get folded less deeply; where that does not help (next to a sharp crease of the input,
 * or in a tangle), the closest point of the input to one of 48 points around the vertex that
 * leaves its faces folded least, except where the input itself folds back (a flap, whose fold
 * the output's follows); then patches of 1–8 rings together; last, a one-ring patch
 * that may move base vertices too (a face at a sharp tip that holds one). Up to 20 rounds, and
 * none after 4 rounds in a row without fewer folds. The output stays on the input surface and
 * keeps its connectivity and hierarchy. */
#ifndef SRM_UNFOLD_H
#define SRM_UNFOLD_H

#include "core/core.h"
#include "core/topo.h"

typedef struct srm_unfold_stats {
    uint32_t folded_before; /* output faces facing against their source triangles, or of zero
                             * area */
    uint32_t folded_after;
    uint32_t moved;         /* vertex moves kept */
    uint32_t rounds;
} srm_unfold_stats;

/* out: the resampled mesh (positions are changed in place); source[v]: the input face output
 * vertex v was sampled from (SRM_NONE: unknown, such a vertex counts as agreeing);
 * fixed_count: the first vertices (base vertices), moved only by the last resort. input must be the mesh the
 * samples were taken from (same positions), input_topo its half-edges. Moves project onto the
 * input faces near the folds (a tree over those only). */
srm_status srm_unfold(const srm_mesh *input, const srm_topo *input_topo, srm_mesh *out, uint32_t *source,
                      uint32_t fixed_count, srm_unfold_stats *stats, srm_error *err);

#endif

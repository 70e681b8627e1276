/* Local, conforming refinement of a triangle mesh at its edge midpoints. The surface does not
 * change (a midpoint lies on its edge), only its sampling: chartification splits faces 1-to-4 to
 * give tiles squeezed by the topology (a thin neck or fin of a scan) enough vertices, and the
 * remesher splits edges longer than a share of a tile (needles no chart holds). */
#ifndef SRM_SPLIT_H
#define SRM_SPLIT_H

#include "topo.h"

/* Splits the faces marked in `marked` (topo->face_count entries) 1-to-4, and as many more as
 * needed to stay conforming: a face with two split edges gets its third split too, and a face
 * with one split edge is halved across it. A face that came out of such a halving, or is a
 * piece of one that did (`halved`, nullable, one flag per face: they are similar to a half), is
 * split 1-to-4 instead of being halved again, so along any lineage an angle is cut at most once
 * (red-green refinement without merging the halves back: a halved equilateral triangle keeps
 * 30°). `out` gets a new mesh: the original
 * vertices with their indices and positions, then the midpoints; the faces in their order,
 * each replaced by its first piece, the other pieces appended; orientation is kept.
 * *halved_out (nullable) gets the flags of the new faces for the next round. `shape`
 * (nullable, 3V) is a second coordinate set (the exaggerated mesh of the anisotropic
 * extension), extended the same way into *shape_out. */
srm_status srm_split_marked_faces(const srm_topo *topo, const double *positions, const double *shape,
                                  const uint8_t *marked, const uint8_t *halved, srm_mesh *out,
                                  double **shape_out, uint8_t **halved_out, srm_error *err);

/* Splits the edges flagged in `split` (topo->edge_count entries) at their midpoints, in one
 * pass: a face with one such edge is halved across it, one with two has the corner between
 * them cut off and the rest split along the shorter diagonal, one with three is split 1-to-4.
 * No new edge is longer than the longest edge of its face, and where the split edges are those
 * longer than some limit L, the longest edge still above L shortens by at least 13 % (the
 * shorter diagonal d of a face with edges a ≤ L and b, c split: d² ≤ (4a² + b² + c²) / 8), so
 * repeated passes bring every edge under L: a needle triangle as long as a chart becomes a row
 * of shorter ones, not 4 needles. `out` as above. */
srm_status srm_split_marked_edges(const srm_topo *topo, const double *positions,
                                  const uint8_t *split, srm_mesh *out, srm_error *err);

#endif

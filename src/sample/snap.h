/* Snapping output samples onto input vertices and edges (beyond the paper).
 *
 * Blending reproduces an input vertex exactly only where a sample falls on its parameter value
 * u(v) (paper §3.4: the error "will be zero on the vertices of the original mesh"). On a scan,
 * input vertices stick out of the plane of their ring (noise), and grid samples around such a
 * vertex cut its tip off: on the bunny, 64 % of the squared input-to-output distance comes from
 * the 15 % of input vertices that stick out most. Here every input vertex v moves the output
 * vertex of the grid point nearest to u(v) to u(v), where the blend is v's position: the
 * output stays on the input and passes through v.
 *
 * No domain triangle is inverted or squashed: every grid triangle keeps at least a third of its
 * area in the equilateral layout of its base face (unit grid triangles). A third is what a lone
 * move inside a grid point's Voronoi cell keeps (the cell, at most 1/sqrt(3) from the point,
 * has the centroids of the grid triangles as corners), so input vertices are taken nearest
 * first, each by the nearest of the grid points around u(v) whose move keeps the rule with its
 * neighbours where they are by then (an input vertex whose nearest grid point is taken may take
 * the next one). A grid point on a base edge, whose star spans two faces, moves only for an
 * input vertex whose nearest grid point it is, and only while none of its neighbours has moved. On
 * the surface too, each output triangle around a moved vertex keeps a third of its resampled area
 * (where the map bends, three input vertices in a line can sit at the corners of one grid
 * triangle), and none is left turned over against the input faces under its corners unless it
 * already was (and then no worse). And a move must pay: the tip it removes (the input point's
 * distance to the resampled star) must be at least the sagitta it adds by lengthening the star's
 * edges on a curved surface (curvature k, a chord of length L stands off by k L^2 / 8): on a scan's
 * noise it snaps, on a smooth surface that an input vertex barely leaves it keeps the grid. Base
 * vertices are not moved; a grid point on the surface boundary takes only boundary input vertices,
 * an interior one only interior ones.
 *
 * Then, when edge_radius > 0, output vertices still in place (off base vertices and the surface
 * boundary; one on a base edge within the face of its grid point, the triangles across unfolded
 * for the area rule) move onto an edge of the input face under them within edge_radius grid
 * steps in the domain (that face unfolded across a base edge when it reaches over one), nearest
 * first and under the same rules, to the point of the edge whose u is nearest; of several edges
 * within reach, onto the
 * one whose move gains most (tip removed less sagitta added), which near a corner of the face
 * is the crease rather than the nearest edge. Output edges then follow the input's creases
 * instead of cutting them (closer to the input, less round triangles). */
#ifndef SRM_SNAP_H
#define SRM_SNAP_H

#include "param/param.h"
#include "sample/refine.h"

typedef struct srm_snap_stats {
    uint32_t candidates;       /* input vertices whose nearest grid point is within radius */
    uint32_t snapped;          /* output vertices moved onto an input vertex */
    uint32_t snapped_to_edges; /* output vertices moved onto an input edge */
} srm_snap_stats;

/* Moves output vertices of ref (out: the resampled mesh, positions changed in place) onto the
 * vertices 0..vertex_count-1 of input whose nearest grid point is at most radius grid steps away
 * (uv: the input's parameter values, input_topo: its half-edges), then, when edge_radius > 0,
 * onto input edges. source: the input face each output vertex was sampled from (SRM_NONE:
 * unknown), kept up to date for the moved ones (a face around v, the face of the edge). */
srm_status srm_snap_samples(const srm_refinement *ref, const srm_mesh *input,
                            const srm_topo *input_topo, const srm_uv *uv, uint32_t vertex_count,
                            double radius, double edge_radius, srm_mesh *out, uint32_t *source,
                            srm_snap_stats *stats, srm_error *err);

#endif

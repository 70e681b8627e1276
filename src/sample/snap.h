/* Snapping output samples onto input vertices (beyond the paper).
 *
 * Blending reproduces an input vertex exactly only where a sample falls on its parameter value
 * u(v) (paper §3.4: the error "will be zero on the vertices of the original mesh"). On a scan,
 * input vertices stick out of the plane of their ring (noise), and grid samples around such a
 * vertex cut its tip off: on the bunny, 64 % of the squared input-to-output distance comes from
 * the 15 % of input vertices that stick out most. Here every input vertex v moves the output
 * vertex of the grid point nearest to u(v) to u(v), where the blend is v's position: the
 * output stays on the input and passes through v.
 *
 * No domain triangle is inverted. Measured in the equilateral layout of the base face (unit
 * grid triangles), the nearest grid point is at most 1/sqrt(3) away: u(v) lies in its Voronoi
 * cell, a hexagon inside the star of its six grid neighbours. A grid point is moved only while
 * none of its neighbours is, nearest input vertices first, so each moved point stays inside the
 * star of fixed neighbours. Cells do not cross base edges, so the grid points of u(v)'s base
 * face (its edges included) are the only candidates. Base vertices are not moved; a grid point
 * on the surface boundary takes only boundary input vertices, an interior one interior ones. */
#ifndef SRM_SNAP_H
#define SRM_SNAP_H

#include "param/param.h"
#include "sample/refine.h"

typedef struct srm_snap_stats {
    uint32_t candidates; /* input vertices within radius of a movable nearest grid point */
    uint32_t snapped;    /* output vertices moved onto an input vertex */
} srm_snap_stats;

/* Moves output vertices of ref (out: the resampled mesh, positions changed in place) onto input
 * vertices 0..vertex_count-1 whose nearest grid point is at most radius grid steps away (uv: their parameter values, positions: theirs; input_topo: the
 * input's half-edges). source (nullable): the input face each output vertex was sampled from,
 * set to a face around v for the moved ones. */
srm_status srm_snap_samples(const srm_refinement *ref, const srm_topo *input_topo, const srm_uv *uv,
                            const double *positions, uint32_t vertex_count, double radius,
                            srm_mesh *out, uint32_t *source, srm_snap_stats *stats, srm_error *err);

#endif

/* Internal pieces of the anisotropic extension (paper §5): the discrete operators of the
 * implicit mean-curvature flow, exposed for the tests. Not installed. */
#ifndef SRM_ANISO_H
#define SRM_ANISO_H

#include "core/topo.h"

/* Cotangent weight of every edge, w_e = (cot α + cot β) / 2 over the one or two corners
 * opposite the edge. Exact (possibly negative) for proper triangles; a sliver (a corner with
 * |cot| >= max_weight, or a zero-length side) has its three cotangents clamped to
 * [0, max_weight] (see flow.c). clamped[e] (edge_count bytes) is set to 1 for the edges of
 * slivers, 0 otherwise; returns their number. positions are 3 per vertex. */
size_t srm_cot_weights(const srm_topo *t, const double *positions, double max_weight,
                       double *weight, uint8_t *clamped);

/* Lumped mixed-Voronoi mass of every vertex (Meyer et al. 2003): the Voronoi area inside
 * non-obtuse triangles, half / a quarter of the area for the obtuse corner / the others.
 * Sums to the surface area. Unused vertices get 0. */
void srm_mixed_voronoi_mass(const srm_topo *t, const double *positions, double *mass);

#endif

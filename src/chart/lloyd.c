/* Lloyd re-seeding (paper §2): every seed moves to the vertex of its tile closest to the tile's
 * area-weighted 3D centroid. A tile that touches the surface boundary keeps its seed on the
 * boundary (the closest boundary vertex of the tile), otherwise re-seeding would undo the EB
 * repair at every round; and where the tile holds a corner of the boundary (a sheet's corner),
 * on its sharpest corner: the output passes through base vertices, and a corner that is none
 * would be cut off (by one input edge on a flat grid, the largest error of the output). One
 * pass over the vertices for the centroids, one for the choice. */
#include "chart.h"

#include <math.h>
#include <string.h>

uint32_t srm_chart_lloyd(const srm_topo *topo, const double *p, const double *varea,
                         const double *corner, const srm_tiling *t, uint32_t *seeds)
{
    uint32_t moved = 0;
    for (uint32_t T = 0; T < t->tile_count; T++) {
        double c[3] = {0, 0, 0}, w = 0.0;
        bool boundary = false;
        for (uint32_t i = t->tile_start[T]; i < t->tile_start[T + 1]; i++) {
            uint32_t v = t->tile_vertex[i];
            for (int k = 0; k < 3; k++)
                c[k] += varea[v] * p[3 * (size_t)v + k];
            w += varea[v];
            if (srm_topo_is_boundary_vertex(topo, v)) boundary = true;
        }
        if (!(w > 0)) continue;
        for (int k = 0; k < 3; k++)
            c[k] /= w;
        uint32_t best = seeds[T];
        double bd = INFINITY, sharpest = 0.0;
        for (uint32_t i = t->tile_start[T]; boundary && corner && i < t->tile_start[T + 1]; i++)
            if (corner[t->tile_vertex[i]] > sharpest) sharpest = corner[t->tile_vertex[i]];
        for (uint32_t i = t->tile_start[T]; i < t->tile_start[T + 1]; i++) {
            uint32_t v = t->tile_vertex[i];
            if (boundary && !srm_topo_is_boundary_vertex(topo, v)) continue;
            if (sharpest > 0.0 && corner[v] < sharpest) continue;
            double dx = p[3 * (size_t)v] - c[0], dy = p[3 * (size_t)v + 1] - c[1],
                   dz = p[3 * (size_t)v + 2] - c[2];
            double d = dx * dx + dy * dy + dz * dz;
            if (d < bd) { /* ascending vertex order: the lowest index wins ties */
                bd = d;
                best = v;
            }
        }
        if (best != seeds[T]) {
            seeds[T] = best;
            moved++;
        }
    }
    return moved;
}

/* Snapping output samples onto input vertices (beyond the paper; snap.h). */
#include "sample/snap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct snap_candidate {
    double dist;     /* in grid steps, in the equilateral metric of the base face */
    uint32_t input;  /* input vertex */
    uint32_t output; /* output vertex at the nearest grid point */
} snap_candidate;

static int by_distance(const void *a, const void *b)
{
    const snap_candidate *x = a, *y = b;
    if (x->dist != y->dist) return x->dist < y->dist ? -1 : 1;
    return x->input < y->input ? -1 : x->input > y->input;
}

/* Squared distance in grid steps between barycentric grid offsets (di, dj) when the base face
 * is laid out equilateral: the metric in which every grid triangle has unit edges. */
static double grid_dist2(double di, double dj) { return di * di + di * dj + dj * dj; }

/* Which base edges of face f the grid point (i, j) lies on: bit k for half-edge 3f + k. */
static unsigned grid_edges(uint32_t n, uint32_t i, uint32_t j)
{
    return (j == 0 ? 1u : 0u) | (i + j == n ? 2u : 0u) | (i == 0 ? 4u : 0u);
}

static bool on_base_boundary(const srm_refinement *ref, uint32_t f, unsigned edges)
{
    for (unsigned k = 0; k < 3; k++)
        if ((edges >> k & 1u) && ref->base_topo->twin[3 * f + k] == SRM_NONE) return true;
    return false;
}

/* The grid point of u's base face nearest to u: one corner of the grid triangle holding it. */
static void nearest_grid_point(uint32_t n, const srm_uv *u, uint32_t *gi, uint32_t *gj, double *dist)
{
    double ri = u->bary[1] * n, rj = u->bary[2] * n;
    double fi = floor(ri), fj = floor(rj), best = INFINITY;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            double i = fi + a, j = fj + b;
            if (i < 0 || j < 0 || i + j > n) continue;
            double d2 = grid_dist2(ri - i, rj - j);
            if (d2 < best) best = d2, *gi = (uint32_t)i, *gj = (uint32_t)j;
        }
    *dist = sqrt(best);
}

static uint32_t collect(const srm_refinement *ref, const srm_topo *input_topo, const srm_uv *uv,
                        uint32_t vertex_count, double radius, snap_candidate *cand)
{
    uint32_t count = 0, n = ref->n;
    for (uint32_t v = 0; v < vertex_count; v++) {
        if (input_topo->out[v] == SRM_NONE || uv[v].face == SRM_NONE) continue;
        uint32_t i = 0, j = 0, f = uv[v].face;
        double d;
        nearest_grid_point(n, &uv[v], &i, &j, &d);
        if (!(d <= radius)) continue; /* also: no grid point (u(v) far outside its face) */
        unsigned edges = grid_edges(n, i, j);
        if (edges == 3u || edges == 5u || edges == 6u) continue; /* a base vertex: fixed */
        if (on_base_boundary(ref, f, edges) != srm_topo_is_boundary_vertex(input_topo, v)) continue;
        cand[count++] = (snap_candidate){d, v, srm_refine_vertex(ref, f, i, j)};
    }
    return count;
}

/* Output vertex adjacency (CSR) from the output triangles. */
static srm_status build_neighbours(const srm_mesh *out, uint32_t **start, uint32_t **adj)
{
    size_t nv = out->vertex_count, nf = out->face_count;
    *start = srm_alloc_array(nv + 1, sizeof **start);
    *adj = srm_alloc_array(6 * nf, sizeof **adj);
    if (!*start || !*adj) return SRM_ERR_NOMEM;
    memset(*start, 0, (nv + 1) * sizeof **start);
    for (size_t k = 0; k < 3 * nf; k++) (*start)[out->triangles[k] + 1] += 2;
    for (size_t v = 0; v < nv; v++) (*start)[v + 1] += (*start)[v];
    uint32_t *fill = srm_alloc_array(nv, sizeof *fill);
    if (!fill) return SRM_ERR_NOMEM;
    memcpy(fill, *start, nv * sizeof *fill);
    for (size_t f = 0; f < nf; f++)
        for (unsigned k = 0; k < 3; k++) {
            uint32_t a = out->triangles[3 * f + k];
            (*adj)[fill[a]++] = out->triangles[3 * f + (k + 1) % 3];
            (*adj)[fill[a]++] = out->triangles[3 * f + (k + 2) % 3];
        }
    srm_free(fill);
    return SRM_OK;
}

static bool neighbour_taken(const uint32_t *start, const uint32_t *adj, const uint8_t *taken, uint32_t w)
{
    for (uint32_t k = start[w]; k < start[w + 1]; k++)
        if (taken[adj[k]]) return true;
    return false;
}

srm_status srm_snap_samples(const srm_refinement *ref, const srm_topo *input_topo, const srm_uv *uv,
                            const double *positions, uint32_t vertex_count, double radius,
                            srm_mesh *out, uint32_t *source, srm_snap_stats *stats, srm_error *err)
{
    memset(stats, 0, sizeof *stats);
    snap_candidate *cand = srm_alloc_array(vertex_count ? vertex_count : 1, sizeof *cand);
    uint8_t *taken = srm_alloc_array(out->vertex_count, 1);
    uint32_t *start = NULL, *adj = NULL;
    srm_status st = cand && taken ? build_neighbours(out, &start, &adj) : SRM_ERR_NOMEM;
    if (st == SRM_OK) {
        uint32_t count = collect(ref, input_topo, uv, vertex_count, radius, cand);
        qsort(cand, count, sizeof *cand, by_distance);
        memset(taken, 0, out->vertex_count);
        for (uint32_t k = 0; k < count; k++) {
            uint32_t w = cand[k].output, v = cand[k].input;
            if (taken[w] || neighbour_taken(start, adj, taken, w)) continue;
            taken[w] = 1;
            memcpy(out->positions + 3 * (size_t)w, positions + 3 * (size_t)v, 3 * sizeof(double));
            if (source) source[w] = srm_he_face(input_topo->out[v]);
            stats->snapped++;
        }
        stats->candidates = count;
    }
    srm_free(cand);
    srm_free(taken);
    srm_free(start);
    srm_free(adj);
    if (st != SRM_OK) return srm_fail(err, st, "out of memory for snapping the samples");
    return SRM_OK;
}

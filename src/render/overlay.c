/* The overlay of srm_render (e.g. a base mesh over its input, the paper's Fig. 1(b,d)): the
 * overlay's unique edges as polylines, optionally snapped onto the rendered surface. A base
 * mesh's straight edges are chords that dive under a curved surface, so each edge is split
 * into short pieces whose points move to their closest point on the surface (core/bvh.h):
 * the edges then show as curves on the surface and pass the depth test with a small bias. */
#include "render/render.h"

#include <math.h>
#include <stdlib.h>

#include "core/bvh.h"
#include "core/validate.h"

void srm_polylines_free(srm_polylines *p)
{
    srm_free(p->points);
    srm_free(p->segments);
    p->points = NULL;
    p->segments = NULL;
    p->point_count = p->segment_count = 0;
}

static int compare_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Unique undirected edges (lo << 32 | hi), sorted; returns their count. */
static size_t unique_edges(const srm_mesh *m, uint64_t *keys)
{
    size_t n = 0;
    for (size_t h = 0; h < 3 * m->face_count; h++) {
        uint32_t a = m->triangles[h], b = m->triangles[h % 3 == 2 ? h - 2 : h + 1];
        if (a == b) continue;
        keys[n++] = (uint64_t)(a < b ? a : b) << 32 | (a < b ? b : a);
    }
    qsort(keys, n, sizeof *keys, compare_u64);
    size_t u = 0;
    for (size_t i = 0; i < n; i++)
        if (u == 0 || keys[i] != keys[u - 1]) keys[u++] = keys[i];
    return u;
}


static void snap_points(const srm_bvh3 *bvh, double *points, size_t first, size_t count)
{
    long long n = (long long)count;
#pragma omp parallel for schedule(dynamic, 256)
    for (long long i = 0; i < n; i++) {
        double *p = points + 3 * (first + (size_t)i);
        srm_bvh3_hit hit;
        if (srm_bvh3_closest(bvh, p, INFINITY, &hit))
            for (int k = 0; k < 3; k++) p[k] = hit.point[k];
    }
}

/* Points: the overlay's vertices first, then each edge's interior points in edge order. */
static srm_status build(const srm_mesh *ov, const uint64_t *keys, size_t edges, double piece,
                        srm_polylines *out, srm_error *err)
{
    size_t interior = 0, segments = 0;
    for (size_t e = 0; e < edges; e++) {
        const double *a = ov->positions + 3 * (keys[e] >> 32);
        const double *b = ov->positions + 3 * (keys[e] & 0xffffffffu);
        double k = piece > 0 ? ceil(srm_distance3(a, b) / piece) : 1;
        size_t pieces = k < 1 ? 1 : k > 4096 ? 4096 : (size_t)k;
        interior += pieces - 1;
        segments += pieces;
    }
    out->point_count = ov->vertex_count + interior;
    out->segment_count = segments;
    out->points = srm_alloc_array(3 * out->point_count + 1, sizeof *out->points);
    out->segments = srm_alloc_array(2 * segments + 1, sizeof *out->segments);
    if (!out->points || !out->segments || out->point_count > UINT32_MAX) {
        srm_polylines_free(out);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for %zu overlay segments", segments);
    }
    for (size_t i = 0; i < 3 * ov->vertex_count; i++) out->points[i] = ov->positions[i];
    size_t p = ov->vertex_count, s = 0;
    for (size_t e = 0; e < edges; e++) {
        uint32_t ia = (uint32_t)(keys[e] >> 32), ib = (uint32_t)(keys[e] & 0xffffffffu);
        const double *a = ov->positions + 3 * (size_t)ia, *b = ov->positions + 3 * (size_t)ib;
        double k = piece > 0 ? ceil(srm_distance3(a, b) / piece) : 1;
        size_t pieces = k < 1 ? 1 : k > 4096 ? 4096 : (size_t)k;
        uint32_t prev = ia;
        for (size_t i = 1; i < pieces; i++, p++) {
            double t = (double)i / (double)pieces;
            for (int c = 0; c < 3; c++) out->points[3 * p + c] = (1 - t) * a[c] + t * b[c];
            out->segments[2 * s] = prev;
            out->segments[2 * s++ + 1] = (uint32_t)p;
            prev = (uint32_t)p;
        }
        out->segments[2 * s] = prev;
        out->segments[2 * s++ + 1] = ib;
    }
    return SRM_OK;
}

srm_status srm_overlay_polylines(const srm_mesh *overlay, const srm_mesh *surface, int snap,
                                 double piece, srm_polylines *out, srm_error *err)
{
    out->points = NULL;
    out->segments = NULL;
    out->point_count = out->segment_count = 0;
    uint64_t *keys = srm_alloc_array(3 * overlay->face_count + 1, sizeof *keys);
    if (!keys) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for overlay edges");
    size_t edges = unique_edges(overlay, keys);
    srm_status st = build(overlay, keys, edges, snap ? piece : 0, out, err);
    srm_free(keys);
    if (st != SRM_OK || !snap || surface->face_count == 0) return st;
    srm_bvh3 bvh;
    st = srm_bvh3_build(&bvh, surface->positions, surface->vertex_count, surface->triangles,
                        surface->face_count, NULL, 0, err);
    if (st != SRM_OK) {
        srm_polylines_free(out);
        return st;
    }
    snap_points(&bvh, out->points, 0, out->point_count);
    srm_bvh3_free(&bvh);
    return SRM_OK;
}

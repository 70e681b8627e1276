/* 1-to-4 refinement numbering (see refine.h). A grid point of resolution n = 2^L is new at
 * level l when its coordinates are multiples of 2^(L−l) but not all of 2^(L−l+1). Points on a
 * base edge are numbered along the edge's canonical half-edge (topo->edge_he), so both faces of
 * the edge find the same vertex. */
#include "refine.h"

#include <string.h>

static uint32_t interior_per_face(uint32_t n)
{
    return n < 2 ? 0 : (n - 1) * (n - 2) / 2;
}

/* Index of interior point (i, j), i, j ≥ 1, i + j ≤ n − 1, row by row in j. */
static uint32_t interior_index(uint32_t n, uint32_t i, uint32_t j)
{
    return (j - 1) * (n - 1) - (j - 1) * j / 2 + (i - 1);
}

static uint32_t point_level(uint32_t L, uint32_t i, uint32_t j)
{
    uint32_t tz = L;
    for (uint32_t s = 0; s < L; s++)
        if (((i | j) >> s) & 1u) {
            tz = s;
            break;
        }
    return L - tz;
}

/* Grid coordinates in face(h) of the point at parameter p (0..n) along half-edge h. */
static void halfedge_point(uint32_t h, uint32_t n, uint32_t p, uint16_t *i, uint16_t *j)
{
    switch (h % 3) {
    case 0: *i = (uint16_t)p, *j = 0; break;
    case 1: *i = (uint16_t)(n - p), *j = (uint16_t)p; break;
    default: *i = 0, *j = (uint16_t)(n - p); break;
    }
}

void srm_refine_free(srm_refinement *ref)
{
    if (!ref) return;
    srm_free(ref->site);
    srm_free(ref->edge_vertex);
    srm_free(ref->face_vertex);
    memset(ref, 0, sizeof *ref);
}

static srm_status number_base_vertices(srm_refinement *ref, srm_error *err)
{
    const srm_topo *t = ref->base_topo;
    for (uint32_t v = 0; v < t->vertex_count; v++) {
        uint32_t h = t->out[v];
        if (h == SRM_NONE)
            return srm_fail(err, SRM_ERR_INVALID, "base vertex %u is used by no base face", v);
        srm_sample_site *s = &ref->site[v];
        s->face = h / 3;
        halfedge_point(h, ref->n, 0, &s->i, &s->j);
    }
    return SRM_OK;
}

static void number_level(srm_refinement *ref, uint32_t l, uint32_t *next)
{
    const srm_topo *t = ref->base_topo;
    const uint32_t n = ref->n, L = ref->level, step = 1u << (L - l);
    for (uint32_t e = 0; e < t->edge_count; e++) {
        uint32_t h = t->edge_he[e];
        for (uint32_t p = step; p < n; p += 2 * step) {
            uint32_t id = (*next)++;
            ref->edge_vertex[(size_t)e * (n - 1) + p - 1] = id;
            ref->site[id].face = h / 3;
            halfedge_point(h, n, p, &ref->site[id].i, &ref->site[id].j);
        }
    }
    const uint32_t per_face = interior_per_face(n);
    for (uint32_t f = 0; f < ref->base_face_count; f++)
        for (uint32_t j = step; j < n; j += step)
            for (uint32_t i = step; i + j < n; i += step) {
                if (point_level(L, i, j) != l) continue;
                uint32_t id = (*next)++;
                ref->face_vertex[(size_t)f * per_face + interior_index(n, i, j)] = id;
                ref->site[id] = (srm_sample_site){f, (uint16_t)i, (uint16_t)j};
            }
}

srm_status srm_refine_build(srm_refinement *ref, const srm_topo *topo, uint32_t level,
                            srm_error *err)
{
    memset(ref, 0, sizeof *ref);
    if (level > SRM_MAX_LEVELS)
        return srm_fail(err, SRM_ERR_INVALID, "level %u is above the maximum %d", level, SRM_MAX_LEVELS);
    const uint64_t n = 1u << level, V0 = topo->vertex_count, E0 = topo->edge_count,
                   F0 = topo->face_count;
    const uint64_t total = V0 + E0 * (n - 1) + F0 * ((n - 1) * (n > 1 ? n - 2 : 0) / 2);
    if (total > UINT32_MAX || F0 * n * n > UINT32_MAX / 3)
        return srm_fail(err, SRM_ERR_INVALID, "level %u of a %llu-face base mesh has too many elements (%llu vertices)", level, (unsigned long long)F0, (unsigned long long)total);
    ref->level = level;
    ref->n = (uint32_t)n;
    ref->base_vertex_count = (uint32_t)V0;
    ref->base_face_count = (uint32_t)F0;
    ref->base_tri = topo->tri;
    ref->base_topo = topo;
    ref->vertex_count = (uint32_t)total;
    ref->site = srm_alloc_array(total, sizeof *ref->site);
    ref->edge_vertex = srm_alloc_array(E0 * (n - 1), sizeof(uint32_t));
    ref->face_vertex = srm_alloc_array(F0 * interior_per_face((uint32_t)n), sizeof(uint32_t));
    if (!ref->site || !ref->edge_vertex || !ref->face_vertex) {
        srm_refine_free(ref);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory refining the base mesh to level %u", level);
    }
    srm_status st = number_base_vertices(ref, err);
    if (st != SRM_OK) {
        srm_refine_free(ref);
        return st;
    }
    uint32_t next = (uint32_t)V0;
    ref->level_vertex_count[0] = next;
    for (uint32_t l = 1; l <= level; l++) {
        number_level(ref, l, &next);
        ref->level_vertex_count[l] = next;
    }
    return next == total ? SRM_OK : srm_fail(err, SRM_ERR_INTERNAL, "refinement numbered %u of %llu vertices", next, (unsigned long long)total);
}

uint32_t srm_refine_vertex(const srm_refinement *ref, uint32_t f, uint32_t i, uint32_t j)
{
    const uint32_t n = ref->n, k = n - i - j;
    const uint32_t *c = ref->base_tri + 3 * (size_t)f;
    if (i == n) return c[1];
    if (j == n) return c[2];
    if (k == n) return c[0];
    uint32_t h, p;
    if (j == 0)
        h = 3 * f, p = i;
    else if (k == 0)
        h = 3 * f + 1, p = j;
    else if (i == 0)
        h = 3 * f + 2, p = k;
    else
        return ref->face_vertex[(size_t)f * interior_per_face(n) + interior_index(n, i, j)];
    const srm_topo *t = ref->base_topo;
    uint32_t e = t->edge_of[h];
    uint32_t q = t->edge_he[e] == h ? p : n - p;
    return ref->edge_vertex[(size_t)e * (n - 1) + q - 1];
}

size_t srm_refine_face_count(const srm_refinement *ref, uint32_t level)
{
    return (size_t)ref->base_face_count << (2 * level);
}

typedef struct grid_point {
    uint32_t i, j;
} grid_point;

static grid_point midpoint(grid_point a, grid_point b)
{
    return (grid_point){(a.i + b.i) / 2, (a.j + b.j) / 2};
}

/* Depth-first 1-to-4 split: children (A,ab,ca), (ab,B,bc), (ca,bc,C), (ab,bc,ca). */
static uint32_t *emit(const srm_refinement *ref, uint32_t f, grid_point a, grid_point b,
                      grid_point c, uint32_t depth, uint32_t *out)
{
    if (depth == 0) {
        *out++ = srm_refine_vertex(ref, f, a.i, a.j);
        *out++ = srm_refine_vertex(ref, f, b.i, b.j);
        *out++ = srm_refine_vertex(ref, f, c.i, c.j);
        return out;
    }
    grid_point ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out = emit(ref, f, a, ab, ca, depth - 1, out);
    out = emit(ref, f, ab, b, bc, depth - 1, out);
    out = emit(ref, f, ca, bc, c, depth - 1, out);
    return emit(ref, f, ab, bc, ca, depth - 1, out);
}

void srm_refine_faces(const srm_refinement *ref, uint32_t level, uint32_t *triangles)
{
    const uint32_t n = ref->n;
    for (uint32_t f = 0; f < ref->base_face_count; f++)
        triangles = emit(ref, f, (grid_point){0, 0}, (grid_point){n, 0}, (grid_point){0, n},
                         level, triangles);
}

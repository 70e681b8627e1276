/* Connected components of a triangle soup by union-find over vertices (faces connect their
 * three corners, as in srm_mesh_analyze), and the split of a mesh into its large and small
 * components (components.h). */
#include "components.h"

#include "core/core.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint32_t find(uint32_t *parent, uint32_t v)
{
    while (parent[v] != v) {
        parent[v] = parent[parent[v]]; /* path halving */
        v = parent[v];
    }
    return v;
}

static void unite(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = find(parent, a);
    b = find(parent, b);
    if (a != b) parent[a > b ? a : b] = a < b ? a : b; /* the smaller index is the root: deterministic */
}

/* Copies the faces with keep[f] == want, renumbering their vertices in input order. */
static srm_status extract(const srm_mesh *in, const uint8_t *keep, uint8_t want, uint32_t *map, srm_mesh *out)
{
    const uint32_t unused = UINT32_MAX, used = UINT32_MAX - 1;
    size_t nf = 0, nv = 0;
    for (size_t v = 0; v < in->vertex_count; v++) map[v] = unused;
    for (size_t f = 0; f < in->face_count; f++)
        if (keep[f] == want) {
            nf++;
            for (int k = 0; k < 3; k++) map[in->triangles[3 * f + k]] = used;
        }
    for (size_t v = 0; v < in->vertex_count; v++)
        if (map[v] == used) map[v] = (uint32_t)nv++;
    srm_status st = srm_mesh_init(out, nv, nf);
    if (st != SRM_OK) return st;
    for (size_t v = 0; v < in->vertex_count; v++)
        if (map[v] != unused) memcpy(out->positions + 3 * (size_t)map[v], in->positions + 3 * v, 3 * sizeof(double));
    size_t w = 0;
    for (size_t f = 0; f < in->face_count; f++)
        if (keep[f] == want) {
            for (int k = 0; k < 3; k++) out->triangles[3 * w + k] = map[in->triangles[3 * f + k]];
            w++;
        }
    return SRM_OK;
}

srm_status cli_split_components(const srm_mesh *in, size_t min_vertices, srm_mesh *big, srm_mesh *small,
                                cli_component_split *info, srm_error *err)
{
    memset(big, 0, sizeof *big);
    memset(small, 0, sizeof *small);
    memset(info, 0, sizeof *info);
    const size_t nv = in->vertex_count;
    if (nv >= UINT32_MAX - 1) return srm_fail(err, SRM_ERR_INVALID, "mesh too large to split (%zu vertices)", nv);
    uint32_t *parent = malloc((nv + 1) * sizeof *parent), *size = calloc(nv + 1, sizeof *size);
    uint8_t *used = calloc(nv + 1, 1), *is_big = malloc(in->face_count + 1);
    srm_status st = parent && size && used && is_big ? SRM_OK : SRM_ERR_NOMEM;
    if (st == SRM_OK) {
        for (uint32_t v = 0; v < nv; v++) parent[v] = v;
        for (size_t f = 0; f < in->face_count; f++) {
            const uint32_t *t = in->triangles + 3 * f;
            unite(parent, t[0], t[1]);
            unite(parent, t[1], t[2]);
            for (int k = 0; k < 3; k++) used[t[k]] = 1;
        }
        for (uint32_t v = 0; v < nv; v++)
            if (used[v]) size[find(parent, v)]++;
        for (uint32_t v = 0; v < nv; v++)
            if (size[v]) {
                info->components++;
                if (size[v] < min_vertices) {
                    info->small_components++;
                    info->small_vertices += size[v];
                }
            }
        for (size_t f = 0; f < in->face_count; f++) {
            is_big[f] = size[find(parent, in->triangles[3 * f])] >= min_vertices;
            info->small_faces += !is_big[f];
        }
        st = extract(in, is_big, 1, parent, big); /* parent is free now: reused as the map */
        if (st == SRM_OK) st = extract(in, is_big, 0, parent, small);
    }
    free(parent);
    free(size);
    free(used);
    free(is_big);
    if (st != SRM_OK) {
        srm_mesh_free(big);
        srm_mesh_free(small);
        return srm_fail(err, st, "out of memory splitting the mesh into components");
    }
    return SRM_OK;
}

srm_status cli_join_meshes(const srm_mesh *a, const srm_mesh *b, srm_mesh *out, srm_error *err)
{
    srm_status st = srm_mesh_init(out, a->vertex_count + b->vertex_count, a->face_count + b->face_count);
    if (st != SRM_OK) return srm_fail(err, st, "out of memory joining meshes");
    memcpy(out->positions, a->positions, 3 * sizeof(double) * a->vertex_count);
    memcpy(out->positions + 3 * a->vertex_count, b->positions, 3 * sizeof(double) * b->vertex_count);
    memcpy(out->triangles, a->triangles, 3 * sizeof(uint32_t) * a->face_count);
    for (size_t i = 0; i < 3 * b->face_count; i++)
        out->triangles[3 * a->face_count + i] = (uint32_t)(b->triangles[i] + a->vertex_count);
    return SRM_OK;
}

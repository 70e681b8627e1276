/* srm_mesh lifetime: allocation, copy, free; the faces around each vertex. */
#include "core.h"

#include <string.h>

srm_status srm_mesh_init(srm_mesh *mesh, size_t vertex_count, size_t face_count)
{
    memset(mesh, 0, sizeof *mesh);
    if (vertex_count > UINT32_MAX || face_count > SIZE_MAX / 3) return SRM_ERR_NOMEM;
    mesh->positions = srm_alloc_array(vertex_count, 3 * sizeof(double));
    mesh->triangles = srm_alloc_array(face_count, 3 * sizeof(uint32_t));
    if (!mesh->positions || !mesh->triangles) {
        srm_mesh_free(mesh);
        return SRM_ERR_NOMEM;
    }
    mesh->vertex_count = vertex_count;
    mesh->face_count = face_count;
    return SRM_OK;
}

void srm_mesh_free(srm_mesh *mesh)
{
    if (!mesh) return;
    srm_free(mesh->positions);
    srm_free(mesh->triangles);
    srm_free(mesh->texcoords);
    srm_free(mesh->colors);
    memset(mesh, 0, sizeof *mesh);
}

static void *dup_array(const void *src, size_t count, size_t size, bool *failed)
{
    if (!src) return NULL;
    void *dst = srm_alloc_array(count, size);
    if (!dst) {
        *failed = true;
        return NULL;
    }
    memcpy(dst, src, count * size);
    return dst;
}

srm_status srm_mesh_copy(srm_mesh *dst, const srm_mesh *src)
{
    bool failed = false;
    memset(dst, 0, sizeof *dst);
    dst->vertex_count = src->vertex_count;
    dst->face_count = src->face_count;
    dst->positions = dup_array(src->positions, src->vertex_count, 3 * sizeof(double), &failed);
    dst->triangles = dup_array(src->triangles, src->face_count, 3 * sizeof(uint32_t), &failed);
    dst->texcoords = dup_array(src->texcoords, src->vertex_count, 2 * sizeof(double), &failed);
    dst->colors = dup_array(src->colors, src->vertex_count, 3, &failed);
    if (failed) {
        srm_mesh_free(dst);
        return SRM_ERR_NOMEM;
    }
    return SRM_OK;
}

srm_status srm_mesh_vertex_faces(const srm_mesh *mesh, uint32_t **start, uint32_t **faces,
                                 uint32_t **slot)
{
    const size_t nv = mesh->vertex_count, corners = 3 * mesh->face_count;
    *start = srm_calloc(nv + 1, sizeof **start);
    *faces = srm_alloc_array(corners + 1, sizeof **faces);
    uint32_t *fill = srm_alloc_array(nv + 1, sizeof *fill), *at = NULL;
    if (slot) at = *slot = srm_alloc_array(corners + 1, sizeof **slot);
    if (!*start || !*faces || !fill || (slot && !at)) {
        srm_free(*start);
        srm_free(*faces);
        srm_free(fill);
        srm_free(at);
        *start = *faces = NULL;
        if (slot) *slot = NULL;
        return SRM_ERR_NOMEM;
    }
    for (size_t k = 0; k < corners; k++)
        (*start)[mesh->triangles[k] + 1]++;
    for (size_t v = 0; v < nv; v++)
        (*start)[v + 1] += (*start)[v];
    memcpy(fill, *start, nv * sizeof *fill);
    for (size_t k = 0; k < corners; k++) {
        const uint32_t place = fill[mesh->triangles[k]]++;
        (*faces)[place] = (uint32_t)(k / 3);
        if (at) at[k] = place;
    }
    srm_free(fill);
    return SRM_OK;
}

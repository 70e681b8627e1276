/* Growable vertex/triangle arrays for the readers, with fan triangulation of polygons.
 * Growth is geometric and driven by parsed data only, so memory stays proportional to the
 * input; counts announced by headers are checked against the input size by the readers before
 * they reserve. */
#include "io.h"

#include <string.h>

srm_status srm_grow(void **ptr, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap) return SRM_OK;
    size_t n = *cap < 16 ? 16 : *cap;
    while (n < need) {
        if (n > SIZE_MAX / 2) {
            n = need;
            break;
        }
        n *= 2;
    }
    void *p = srm_realloc_array(*ptr, n, size);
    if (!p) return SRM_ERR_NOMEM;
    *ptr = p;
    *cap = n;
    return SRM_OK;
}

srm_status srm_builder_reserve(srm_builder *b, size_t vertices, size_t faces)
{
    if (vertices >= SRM_NONE) return SRM_ERR_UNSUPPORTED;
    void *p = b->positions;
    if (srm_grow(&p, &b->vertex_cap, vertices, 3 * sizeof(double)) != SRM_OK)
        return SRM_ERR_NOMEM;
    b->positions = p;
    p = b->triangles;
    if (srm_grow(&p, &b->face_cap, faces, 3 * sizeof(uint32_t)) != SRM_OK) return SRM_ERR_NOMEM;
    b->triangles = p;
    return SRM_OK;
}

srm_status srm_builder_add_vertex(srm_builder *b, double x, double y, double z)
{
    if (b->vertex_count == b->vertex_cap) {
        if (b->vertex_count >= SRM_NONE - 1) return SRM_ERR_UNSUPPORTED;
        void *p = b->positions;
        if (srm_grow(&p, &b->vertex_cap, b->vertex_count + 1, 3 * sizeof(double)) != SRM_OK)
            return SRM_ERR_NOMEM;
        b->positions = p;
    }
    double *d = b->positions + 3 * b->vertex_count++;
    d[0] = x;
    d[1] = y;
    d[2] = z;
    return SRM_OK;
}

srm_status srm_builder_poly_reserve(srm_builder *b, size_t n)
{
    void *p = b->poly;
    srm_status st = srm_grow(&p, &b->poly_cap, n, sizeof(uint32_t));
    b->poly = p;
    return st;
}

srm_status srm_builder_add_polygon(srm_builder *b, const uint32_t *idx, size_t n,
                                   srm_read_report *report)
{
    size_t tris = n - 2, need;
    if (!srm_add_size(b->face_count, tris, &need) || need > SIZE_MAX / 3) return SRM_ERR_NOMEM;
    if (need > b->face_cap) {
        void *p = b->triangles;
        if (srm_grow(&p, &b->face_cap, need, 3 * sizeof(uint32_t)) != SRM_OK)
            return SRM_ERR_NOMEM;
        b->triangles = p;
    }
    uint32_t *t = b->triangles + 3 * b->face_count;
    for (size_t i = 1; i + 1 < n; i++, t += 3) {
        t[0] = idx[0];
        t[1] = idx[i];
        t[2] = idx[i + 1];
    }
    b->face_count = need;
    if (n > 3) report->polygons_triangulated++;
    return SRM_OK;
}

/* Shrinks an array to its used size; keeps the larger block when realloc fails. */
static void *shrink(void *ptr, size_t count, size_t size)
{
    void *p = srm_realloc_array(ptr, count ? count : 1, size);
    return p ? p : ptr;
}

srm_status srm_builder_finish(srm_builder *b, srm_mesh *mesh)
{
    memset(mesh, 0, sizeof *mesh);
    if (!b->positions) b->positions = srm_alloc(1);
    if (!b->triangles) b->triangles = srm_alloc(1);
    if (!b->positions || !b->triangles) {
        srm_builder_free(b);
        return SRM_ERR_NOMEM;
    }
    mesh->positions = shrink(b->positions, b->vertex_count, 3 * sizeof(double));
    mesh->triangles = shrink(b->triangles, b->face_count, 3 * sizeof(uint32_t));
    mesh->vertex_count = b->vertex_count;
    mesh->face_count = b->face_count;
    b->positions = NULL;
    b->triangles = NULL;
    srm_builder_free(b);
    return SRM_OK;
}

void srm_builder_free(srm_builder *b)
{
    srm_free(b->positions);
    srm_free(b->triangles);
    srm_free(b->poly);
    memset(b, 0, sizeof *b);
}

uint8_t srm_color_byte(double c)
{
    if (!(c > 0)) return 0;
    if (c >= 1) return 255;
    return (uint8_t)(c * 255.0 + 0.5);
}

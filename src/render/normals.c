/* Shading normals of srm_render: per face corner, the area-weighted mean of the normals of
 * the faces around the corner's vertex that meet the corner's face at less than the crease
 * angle. Smooth surfaces shade smoothly while sharp features (CAD edges, a cube's edges)
 * stay sharp; faces wound against their neighbours (messy scans) simply do not blend. */
#include "render/render.h"

#include <math.h>

static void face_normal(const srm_mesh *m, size_t f, double n[3])
{
    const uint32_t *t = m->triangles + 3 * f;
    const double *a = m->positions + 3 * (size_t)t[0], *b = m->positions + 3 * (size_t)t[1];
    const double *c = m->positions + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1]; /* length = twice the area: the weight */
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
}

/* Faces around each vertex (CSR: first[v] .. first[v + 1] into faces), in face order. */
static srm_status vertex_faces(const srm_mesh *m, uint32_t **first, uint32_t **faces,
                               srm_error *err)
{
    size_t n = m->vertex_count, corners = 3 * m->face_count;
    *first = srm_calloc(n + 2, sizeof **first);
    *faces = srm_alloc_array(corners + 1, sizeof **faces);
    if (!*first || !*faces || corners > UINT32_MAX)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for vertex-face adjacency");
    for (size_t i = 0; i < corners; i++) (*first)[m->triangles[i] + 2]++;
    for (size_t v = 0; v < n; v++) (*first)[v + 2] += (*first)[v + 1];
    for (size_t i = 0; i < corners; i++) (*faces)[(*first)[m->triangles[i] + 1]++] = (uint32_t)(i / 3);
    return SRM_OK; /* first[v + 1] now ends v's list, first[v] starts it */
}

/* Mean normal of the fan of v, and whether every face of the fan is within half the crease
 * angle of it: then any two are within the crease angle, every corner of v blends the whole
 * fan, and the per-corner test can be skipped (the common case on smooth surfaces). */
static int smooth_vertex(const double *fn, const uint32_t *first, const uint32_t *faces,
                         uint32_t v, double cos_half, float out[3])
{
    double sum[3] = {0, 0, 0};
    for (uint32_t i = first[v]; i < first[v + 1]; i++) {
        const double *g = fn + 4 * (size_t)faces[i];
        for (int c = 0; c < 3; c++) sum[c] += g[3] * g[c];
    }
    double len = sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
    if (!(len > 0)) return 0;
    for (int c = 0; c < 3; c++) sum[c] /= len;
    for (uint32_t i = first[v]; i < first[v + 1]; i++) {
        const double *g = fn + 4 * (size_t)faces[i];
        if (g[0] * sum[0] + g[1] * sum[1] + g[2] * sum[2] < cos_half) return 0;
    }
    for (int c = 0; c < 3; c++) out[c] = (float)sum[c];
    return 1;
}

/* The exact rule for one corner: faces of v within the crease angle of face f. */
static void corner_normal(const double *fn, const uint32_t *first, const uint32_t *faces,
                          uint32_t v, uint32_t f, double cos_crease, float out[3])
{
    const double *own = fn + 4 * (size_t)f;
    double sum[3] = {0, 0, 0};
    for (uint32_t i = first[v]; i < first[v + 1]; i++) {
        const double *g = fn + 4 * (size_t)faces[i];
        if (faces[i] == f || own[0] * g[0] + own[1] * g[1] + own[2] * g[2] >= cos_crease)
            for (int c = 0; c < 3; c++) sum[c] += g[3] * g[c];
    }
    double len = sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
    for (int c = 0; c < 3; c++) out[c] = len > 0 ? (float)(sum[c] / len) : 0.0f;
}

srm_status srm_corner_normals(const srm_mesh *m, double crease_degrees, float *normals,
                              srm_error *err)
{
    size_t nf = m->face_count, nv = m->vertex_count;
    double *fn = srm_alloc_array(4 * nf + 1, sizeof *fn); /* unit normal, then its weight */
    float *vn = srm_alloc_array(3 * nv + 1, sizeof *vn);
    uint8_t *smooth = srm_alloc(nv + 1);
    uint32_t *first = NULL, *faces = NULL;
    srm_status st = fn && vn && smooth
                        ? vertex_faces(m, &first, &faces, err)
                        : srm_fail(err, SRM_ERR_NOMEM, "out of memory for normals");
    if (st == SRM_OK) {
        const double rad = 3.14159265358979323846 / 180.0;
        double cos_crease = cos(crease_degrees * rad), cos_half = cos(0.5 * crease_degrees * rad);
        long long count = (long long)nf, vcount = (long long)nv;
#pragma omp parallel for schedule(static)
        for (long long f = 0; f < count; f++) {
            double *n = fn + 4 * f;
            face_normal(m, (size_t)f, n);
            n[3] = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int c = 0; c < 3; c++) n[c] = n[3] > 0 ? n[c] / n[3] : 0;
        }
#pragma omp parallel for schedule(static)
        for (long long v = 0; v < vcount; v++)
            smooth[v] = (uint8_t)smooth_vertex(fn, first, faces, (uint32_t)v, cos_half, vn + 3 * v);
#pragma omp parallel for schedule(static)
        for (long long f = 0; f < count; f++)
            for (int k = 0; k < 3; k++) {
                uint32_t v = m->triangles[3 * f + k];
                float *out = normals + 9 * f + 3 * k;
                if (smooth[v])
                    for (int c = 0; c < 3; c++) out[c] = vn[3 * (size_t)v + (size_t)c];
                else
                    corner_normal(fn, first, faces, v, (uint32_t)f, cos_crease, out);
            }
    }
    srm_free(fn);
    srm_free(vn);
    srm_free(smooth);
    srm_free(first);
    srm_free(faces);
    return st;
}

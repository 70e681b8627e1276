/* Shading normals of srm_render: per face corner, the area-weighted mean of the normals of
 * the faces around the corner's vertex that meet the corner's face at less than the crease
 * angle. Smooth surfaces shade smoothly while sharp features (CAD edges, a cube's edges)
 * stay sharp; faces wound against their neighbours (messy scans) simply do not blend. */
#include "render/render.h"

#include <math.h>

static void face_normal(const srm_mesh *m, size_t f, float n[4])
{
    const uint32_t *t = m->triangles + 3 * f;
    const double *a = m->positions + 3 * (size_t)t[0], *b = m->positions + 3 * (size_t)t[1];
    const double *c = m->positions + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double len = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); /* twice the area: the weight */
    for (int k = 0; k < 3; k++) n[k] = len > 0 ? (float)(x[k] / len) : 0.0f;
    n[3] = (float)len;
}

srm_status srm_vertex_faces(const srm_mesh *m, uint32_t **first, uint32_t **faces,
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

/* The exact rule for one corner: faces of v within the crease angle of face f. */
static void corner_normal(const float *fn, const uint32_t *first, const uint32_t *faces,
                          uint32_t v, uint32_t f, double cos_crease, float out[3])
{
    const float *own = fn + 4 * (size_t)f;
    double sum[3] = {0, 0, 0};
    for (uint32_t i = first[v]; i < first[v + 1]; i++) {
        const float *g = fn + 4 * (size_t)faces[i];
        if (faces[i] == f || (double)own[0] * g[0] + (double)own[1] * g[1] +
                                     (double)own[2] * g[2] >= cos_crease)
            for (int c = 0; c < 3; c++) sum[c] += (double)g[3] * g[c];
    }
    double len = sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
    for (int c = 0; c < 3; c++) out[c] = len > 0 ? (float)(sum[c] / len) : 0.0f;
}

/* Area-weighted mean normal of every vertex (into vn), and whether every face around it is
 * within half the crease angle of that mean: then any two of them are within the crease
 * angle, so every corner of the vertex blends its whole fan into exactly the mean (the common
 * case on smooth surfaces, which then needs no adjacency at all). Returns the number of
 * vertices that are not smooth. */
static size_t vertex_normals(const srm_mesh *m, const float *fn, double cos_half, float *vn,
                             uint8_t *smooth)
{
    size_t nv = m->vertex_count, nf = m->face_count, rough = 0;
    for (size_t i = 0; i < 3 * nv; i++) vn[i] = 0;
    for (size_t i = 0; i < 3 * nf; i++) { /* serial scatter: a fixed summation order */
        const float *g = fn + 4 * (i / 3);
        float *s = vn + 3 * (size_t)m->triangles[i];
        for (int c = 0; c < 3; c++) s[c] += g[3] * g[c];
    }
    for (size_t v = 0; v < nv; v++) {
        float *s = vn + 3 * v;
        double len = sqrt((double)s[0] * s[0] + (double)s[1] * s[1] + (double)s[2] * s[2]);
        smooth[v] = len > 0;
        for (int c = 0; c < 3; c++) s[c] = len > 0 ? (float)(s[c] / len) : 0.0f;
    }
    for (size_t i = 0; i < 3 * nf; i++) {
        const float *g = fn + 4 * (i / 3);
        uint32_t v = m->triangles[i];
        const float *n = vn + 3 * (size_t)v;
        if ((double)g[0] * n[0] + (double)g[1] * n[1] + (double)g[2] * n[2] < cos_half)
            smooth[v] = 0;
    }
    for (size_t v = 0; v < nv; v++) rough += !smooth[v];
    return rough;
}

void srm_normals_free(srm_normals *n)
{
    srm_free(n->normals);
    srm_free(n->corner);
    n->normals = NULL;
    n->corner = NULL;
}

/* Corners at rough vertices get their own normals after the vertex normals; every corner
 * then indexes its normal. */
static srm_status rough_corners(const srm_mesh *m, const float *fn, const uint8_t *smooth,
                                double cos_crease, srm_normals *out, srm_error *err)
{
    size_t nv = m->vertex_count, nf = m->face_count, extra = 0;
    for (size_t i = 0; i < 3 * nf; i++) extra += !smooth[m->triangles[i]];
    uint32_t *first = NULL, *faces = NULL;
    float *grown = srm_realloc_array(out->normals, 3 * (nv + extra) + 1, sizeof *grown);
    if (!grown) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for corner normals");
    out->normals = grown;
    out->corner = srm_alloc_array(3 * nf + 1, sizeof *out->corner);
    if (!out->corner || nv + extra > UINT32_MAX)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for corner normals");
    srm_status st = srm_vertex_faces(m, &first, &faces, err);
    if (st == SRM_OK) {
        size_t next = nv;
        for (size_t i = 0; i < 3 * nf; i++) {
            uint32_t v = m->triangles[i];
            out->corner[i] = smooth[v] ? v : (uint32_t)next++;
        }
        long long count = (long long)nf;
#pragma omp parallel for schedule(static)
        for (long long f = 0; f < count; f++)
            for (int k = 0; k < 3; k++) {
                uint32_t v = m->triangles[3 * f + k], slot = out->corner[3 * f + k];
                if (!smooth[v])
                    corner_normal(fn, first, faces, v, (uint32_t)f, cos_crease,
                                  out->normals + 3 * (size_t)slot);
            }
    }
    srm_free(first);
    srm_free(faces);
    return st;
}

srm_status srm_corner_normals(const srm_mesh *m, double crease_degrees, srm_normals *out,
                              srm_error *err)
{
    size_t nf = m->face_count, nv = m->vertex_count;
    out->normals = srm_alloc_array(3 * nv + 1, sizeof *out->normals);
    out->corner = NULL;
    float *fn = srm_alloc_array(4 * nf + 1, sizeof *fn); /* unit normal, then its weight */
    uint8_t *smooth = srm_alloc(nv + 1);
    srm_status st = SRM_OK;
    if (!fn || !smooth || !out->normals)
        st = srm_fail(err, SRM_ERR_NOMEM, "out of memory for normals");
    const double rad = 3.14159265358979323846 / 180.0;
    double cos_crease = cos(crease_degrees * rad), cos_half = cos(0.5 * crease_degrees * rad);
    if (st == SRM_OK) {
        long long count = (long long)nf;
#pragma omp parallel for schedule(static)
        for (long long f = 0; f < count; f++) face_normal(m, (size_t)f, fn + 4 * f);
        if (vertex_normals(m, fn, cos_half, out->normals, smooth) > 0)
            st = rough_corners(m, fn, smooth, cos_crease, out, err);
    }
    srm_free(fn);
    srm_free(smooth);
    if (st != SRM_OK) srm_normals_free(out);
    return st;
}

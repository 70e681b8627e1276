/* Undirected edge table of a triangle soup (LSD radix sort of packed vertex pairs, so it is
 * O(F) and needs no manifoldness), and the input checks of the metric functions. */
#include "metric.h"

#include <math.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* Sorts n 64-bit keys with four 16-bit counting passes (tmp: n scratch entries). */
static void radix_sort64(uint64_t *keys, uint64_t *tmp, size_t n, size_t *count /* 65536 */)
{
    for (int pass = 0; pass < 4; pass++) {
        int shift = 16 * pass;
        memset(count, 0, 65536 * sizeof(size_t));
        for (size_t i = 0; i < n; i++)
            count[(keys[i] >> shift) & 0xffff]++;
        size_t sum = 0;
        for (size_t d = 0; d < 65536; d++) {
            size_t c = count[d];
            count[d] = sum;
            sum += c;
        }
        for (size_t i = 0; i < n; i++)
            tmp[count[(keys[i] >> shift) & 0xffff]++] = keys[i];
        memcpy(keys, tmp, n * sizeof(uint64_t));
    }
}

srm_status srm_edge_table_build(srm_edge_table *edges, const uint32_t *triangles, size_t face_count)
{
    memset(edges, 0, sizeof *edges);
    size_t n = 0;
    uint64_t *keys = srm_alloc_array(face_count, 3 * sizeof(uint64_t));
    uint64_t *tmp = srm_alloc_array(face_count, 3 * sizeof(uint64_t));
    size_t *count = srm_alloc_array(65536, sizeof(size_t));
    if (!keys || !tmp || !count) goto nomem;
    for (size_t f = 0; f < face_count; f++)
        for (int k = 0; k < 3; k++) {
            uint32_t a = triangles[3 * f + k], b = triangles[3 * f + (k + 1) % 3];
            if (a == b) continue;
            if (a > b) {
                uint32_t t = a;
                a = b;
                b = t;
            }
            keys[n++] = (uint64_t)a << 32 | b;
        }
    radix_sort64(keys, tmp, n, count);
    size_t unique = 0;
    for (size_t i = 0; i < n; i++)
        if (i == 0 || keys[i] != keys[i - 1]) unique++;
    edges->v = srm_alloc_array(unique, 2 * sizeof(uint32_t));
    edges->faces = srm_alloc_array(unique, sizeof(uint32_t));
    if (!edges->v || !edges->faces) goto nomem;
    size_t e = 0;
    for (size_t i = 0; i < n; i++) {
        if (i == 0 || keys[i] != keys[i - 1]) {
            edges->v[2 * e] = (uint32_t)(keys[i] >> 32);
            edges->v[2 * e + 1] = (uint32_t)keys[i];
            edges->faces[e++] = 1;
        } else {
            edges->faces[e - 1]++;
        }
    }
    edges->count = unique;
    srm_free(keys);
    srm_free(tmp);
    srm_free(count);
    return SRM_OK;
nomem:
    srm_free(keys);
    srm_free(tmp);
    srm_free(count);
    srm_edge_table_free(edges);
    return SRM_ERR_NOMEM;
}

void srm_edge_table_free(srm_edge_table *edges)
{
    if (!edges) return;
    srm_free(edges->v);
    srm_free(edges->faces);
    memset(edges, 0, sizeof *edges);
}

srm_status srm_metric_check_mesh(const srm_mesh *mesh, const char *what, srm_error *err)
{
    if (!mesh || mesh->face_count == 0 || !mesh->triangles || !mesh->positions)
        return srm_fail(err, SRM_ERR_INVALID, "%s has no faces", what);
    if (mesh->vertex_count > UINT32_MAX)
        return srm_fail(err, SRM_ERR_INVALID, "%s has too many vertices (%zu)", what,
                        mesh->vertex_count);
    for (size_t i = 0; i < 3 * mesh->face_count; i++) {
        uint32_t v = mesh->triangles[i];
        if (v >= mesh->vertex_count)
            return srm_fail(err, SRM_ERR_INVALID,
                            "%s: face %zu uses vertex %u, out of range (%zu vertices)", what, i / 3,
                            v, mesh->vertex_count);
        const double *x = mesh->positions + 3 * (size_t)v;
        if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
            return srm_fail(err, SRM_ERR_INVALID, "%s: vertex %u has a non-finite coordinate", what,
                            v);
    }
    return SRM_OK;
}

double srm_metric_used_diagonal(const srm_mesh *mesh)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * mesh->face_count; i++) {
        const double *x = mesh->positions + 3 * (size_t)mesh->triangles[i];
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], x[k]);
            hi[k] = fmax(hi[k], x[k]);
        }
    }
    if (!(hi[0] >= lo[0])) return 0;
    double d2 = 0;
    for (int k = 0; k < 3; k++)
        d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return sqrt(d2);
}

int srm_metric_threads(int threads)
{
#ifdef _OPENMP
    return threads > 0 ? threads : omp_get_max_threads();
#else
    (void)threads;
    return 1;
#endif
}

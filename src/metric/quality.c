/* Triangle and vertex quality (DESIGN.md §7): roundness 2·r_in/r_circ (1 for an equilateral
 * triangle, 0 for a degenerate one), face area relative to the mean, and valence, with
 * interior and boundary vertices told apart (a semi-regular mesh has valence 6 inside and 4 on
 * the boundary everywhere but at the base vertices). Works on any triangle soup. */
#include "srmesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/validate.h"
#include "metric.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorts values (in place) and fills min, median, mean, max and a histogram over [lo, hi]. */
static void value_stats(double *values, size_t n, double lo, double hi, srm_value_stats *st)
{
    memset(st, 0, sizeof *st);
    st->hist.lo = lo;
    st->hist.hi = hi;
    st->count = n;
    if (n == 0) return;
    qsort(values, n, sizeof *values, cmp_double);
    double sum = 0;
    double w = (hi - lo) / SRM_HISTOGRAM_BINS;
    for (size_t i = 0; i < n; i++) {
        sum += values[i];
        double x = (values[i] - lo) / w;
        /* !(x > 0): NaN (from overflowing coordinates) too, whose (int) cast is undefined */
        int bin = !(x > 0) ? 0 : (x >= SRM_HISTOGRAM_BINS ? SRM_HISTOGRAM_BINS - 1 : (int)x);
        st->hist.count[bin]++;
    }
    st->min = values[0];
    st->max = values[n - 1];
    st->median = values[(n - 1) / 2];
    st->mean = sum / (double)n;
}

/* Roundness 2 r / R = 8 A^2 / (s a b c) (s the half perimeter) and area A of a face. */
static void face_shape(const double *p, const uint32_t *t, double *roundness, double *area)
{
    const double *x0 = p + 3 * (size_t)t[0], *x1 = p + 3 * (size_t)t[1], *x2 = p + 3 * (size_t)t[2];
    double u[3], v[3], w[3];
    for (int k = 0; k < 3; k++) {
        u[k] = x1[k] - x0[k];
        v[k] = x2[k] - x0[k];
        w[k] = x2[k] - x1[k];
    }
    double n0 = u[1] * v[2] - u[2] * v[1], n1 = u[2] * v[0] - u[0] * v[2],
           n2 = u[0] * v[1] - u[1] * v[0];
    double a = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    double b = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double c = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double A = 0.5 * sqrt(n0 * n0 + n1 * n1 + n2 * n2);
    double s = 0.5 * (a + b + c);
    double den = s * a * b * c;
    double r = den > 0 ? 8 * A * A / den : 0;
    *roundness = r > 1 ? 1 : r;
    *area = A;
}

static void face_measures(const srm_mesh *m, srm_quality_result *q, double *buf)
{
    size_t nf = m->face_count, good = 0;
    double *area = buf + nf;
    double total = 0;
    for (size_t f = 0; f < nf; f++) {
        const uint32_t *t = m->triangles + 3 * f;
        double r, a;
        face_shape(m->positions, t, &r, &a);
        area[f] = a;
        total += a;
        if (srm_face_repeats_index(t) || srm_face_has_zero_area(m->positions, t))
            q->degenerate_faces++;
        else
            buf[good++] = r;
    }
    value_stats(buf, good, 0, 1, &q->roundness);
    double mean = total / (double)nf;
    for (size_t f = 0; f < nf; f++)
        area[f] = mean > 0 ? area[f] / mean : 0;
    value_stats(area, nf, 0, 4, &q->area);
}

static srm_status vertex_measures(const srm_mesh *m, srm_quality_result *q, double *buf)
{
    size_t nv = m->vertex_count;
    srm_edge_table edges;
    uint32_t *valence = srm_calloc(nv, sizeof(uint32_t));
    uint8_t *flags = srm_calloc(nv, 1); /* 1 used, 2 boundary */
    if (!valence || !flags || srm_edge_table_build(&edges, m->triangles, m->face_count) != SRM_OK) {
        srm_free(valence);
        srm_free(flags);
        return SRM_ERR_NOMEM;
    }
    for (size_t i = 0; i < 3 * m->face_count; i++)
        flags[m->triangles[i]] |= 1;
    for (size_t e = 0; e < edges.count; e++) {
        for (int j = 0; j < 2; j++) {
            uint32_t v = edges.v[2 * e + j];
            valence[v]++;
            if (edges.faces[e] == 1) flags[v] |= 2;
        }
    }
    srm_edge_table_free(&edges);
    /* buf has room for 2 * face_count >= used vertices values; fill all, interior, boundary. */
    size_t n = 0, regular = 0, regular_boundary = 0;
    for (size_t v = 0; v < nv; v++)
        if (flags[v]) buf[n++] = valence[v];
    value_stats(buf, n, 0, SRM_HISTOGRAM_BINS, &q->valence);
    q->vertices = n;
    n = 0;
    for (size_t v = 0; v < nv; v++)
        if (flags[v] == 1) {
            buf[n++] = valence[v];
            regular += valence[v] == 6;
        }
    value_stats(buf, n, 0, SRM_HISTOGRAM_BINS, &q->valence_interior);
    q->interior_vertices = n;
    q->regular_fraction = n ? (double)regular / (double)n : 0;
    n = 0;
    for (size_t v = 0; v < nv; v++)
        if (flags[v] == 3) {
            buf[n++] = valence[v];
            regular_boundary += valence[v] == 4;
        }
    value_stats(buf, n, 0, SRM_HISTOGRAM_BINS, &q->valence_boundary);
    q->boundary_vertices = n;
    q->regular_boundary_fraction = n ? (double)regular_boundary / (double)n : 0;
    srm_free(valence);
    srm_free(flags);
    return SRM_OK;
}

srm_status srm_mesh_quality(const srm_mesh *mesh, srm_quality_result *result, srm_error *err)
{
    memset(result, 0, sizeof *result);
    srm_status rc = srm_metric_check_mesh(mesh, "mesh", err);
    if (rc != SRM_OK) return rc;
    /* One scratch buffer serves every statistic: the face measures need 2F values, and a
     * soup's used vertices never outnumber 3F. */
    size_t cap = 3 * mesh->face_count;
    double *buf = srm_alloc_array(cap, sizeof(double));
    if (!buf) return srm_fail(err, SRM_ERR_NOMEM, "out of memory measuring quality");
    result->faces = mesh->face_count;
    face_measures(mesh, result, buf);
    rc = vertex_measures(mesh, result, buf);
    srm_free(buf);
    if (rc != SRM_OK) {
        memset(result, 0, sizeof *result);
        return srm_fail(err, rc, "out of memory measuring quality");
    }
    return SRM_OK;
}

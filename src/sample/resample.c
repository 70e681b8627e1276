/* Resampling by blending chart inverses (paper §3.4; see resample.h). */
#include "resample.h"

#include <math.h>
#include <string.h>

/* Location tolerance (relative barycentric): a sample on an edge of D_b's image is found. */
#define LOCATE_TOL 1e-9

static void chart_image_free(srm_chart_image *c)
{
    srm_free(c->vertex);
    srm_free(c->rho);
    srm_free(c->face);
    srm_free(c->tri);
    srm_bvh2_free(&c->bvh);
    memset(c, 0, sizeof *c);
}

void srm_chart_images_free(srm_chart_images *ci)
{
    if (!ci) return;
    for (uint32_t b = 0; b < ci->chart_count && ci->chart; b++) chart_image_free(&ci->chart[b]);
    srm_free(ci->chart);
    memset(ci, 0, sizeof *ci);
}

/* Chart membership in CSR form: the charts (corners with a positive coordinate) of every
 * input vertex are at most three, so vertex v's charts are member[3v .. 3v+3), SRM_NONE-padded. */
static void vertex_charts(const srm_atlas *a, const srm_uv *uv, uint32_t v, uint32_t out[3])
{
    out[0] = out[1] = out[2] = SRM_NONE;
    if (uv[v].face == SRM_NONE) return;
    for (unsigned k = 0; k < 3; k++)
        if (uv[v].bary[k] > 0.0) out[k] = a->tri[3 * (size_t)uv[v].face + k];
}

static bool has_chart(const uint32_t c[3], uint32_t b)
{
    return c[0] == b || c[1] == b || c[2] == b;
}

/* Counts the local vertices and triangles of every chart. */
static void count_members(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv,
                          uint32_t *nv, uint32_t *nf)
{
    uint32_t c[3], c1[3], c2[3];
    for (uint32_t v = 0; v < mt->vertex_count; v++) {
        vertex_charts(a, uv, v, c);
        for (int k = 0; k < 3; k++)
            if (c[k] != SRM_NONE) nv[c[k]]++;
    }
    for (uint32_t f = 0; f < mt->face_count; f++) {
        vertex_charts(a, uv, mt->tri[3 * f], c);
        vertex_charts(a, uv, mt->tri[3 * f + 1], c1);
        vertex_charts(a, uv, mt->tri[3 * f + 2], c2);
        for (int k = 0; k < 3; k++)
            if (c[k] != SRM_NONE && has_chart(c1, c[k]) && has_chart(c2, c[k])) nf[c[k]]++;
    }
}

static srm_status alloc_chart(srm_chart_image *c, uint32_t nv, uint32_t nf)
{
    c->vertex = srm_alloc_array(nv, sizeof *c->vertex);
    c->rho = srm_alloc_array(nv, 2 * sizeof *c->rho);
    c->face = srm_alloc_array(nf, sizeof *c->face);
    c->tri = srm_alloc_array(nf, 3 * sizeof *c->tri);
    return c->vertex && c->rho && c->face && c->tri ? SRM_OK : SRM_ERR_NOMEM;
}

/* Fills vertices (with ρ_b) and triangles; local[v] is scratch (input vertex → local index of
 * the chart being filled) that is reset afterwards. */
static void fill_members(srm_chart_images *ci, const srm_topo *mt, const srm_atlas *a,
                         const srm_uv *uv, uint32_t **local)
{
    uint32_t c[3], c1[3], c2[3];
    for (uint32_t v = 0; v < mt->vertex_count; v++) {
        vertex_charts(a, uv, v, c);
        for (int k = 0; k < 3; k++) {
            if (c[k] == SRM_NONE) continue;
            srm_chart_image *ch = &ci->chart[c[k]];
            uint32_t i = ch->vertex_count++;
            ch->vertex[i] = v;
            local[k][v] = i;
            srm_chart_map_corner(a, uv[v].face, (unsigned)k, uv[v].bary, ch->rho + 2 * i);
        }
    }
    for (uint32_t f = 0; f < mt->face_count; f++) {
        const uint32_t *t = mt->tri + 3 * (size_t)f;
        vertex_charts(a, uv, t[0], c);
        vertex_charts(a, uv, t[1], c1);
        vertex_charts(a, uv, t[2], c2);
        for (int k = 0; k < 3; k++) {
            uint32_t b = c[k];
            if (b == SRM_NONE || !has_chart(c1, b) || !has_chart(c2, b)) continue;
            srm_chart_image *ch = &ci->chart[b];
            uint32_t i = ch->face_count++;
            ch->face[i] = f;
            for (int j = 0; j < 3; j++) {
                /* the slot of b among t[j]'s charts tells which local[] holds its index */
                uint32_t cj[3];
                vertex_charts(a, uv, t[j], cj);
                int slot = cj[0] == b ? 0 : cj[1] == b ? 1 : 2;
                ch->tri[3 * i + j] = local[slot][t[j]];
            }
        }
    }
}

srm_status srm_chart_images_build(srm_chart_images *ci, const srm_topo *mt, const srm_atlas *a,
                                  const srm_uv *uv, srm_error *err)
{
    memset(ci, 0, sizeof *ci);
    const uint32_t nb = a->vertex_count;
    uint32_t *nv = srm_calloc(nb, sizeof *nv), *nf = srm_calloc(nb, sizeof *nf);
    uint32_t *local[3] = {srm_alloc_array(mt->vertex_count, sizeof(uint32_t)),
                          srm_alloc_array(mt->vertex_count, sizeof(uint32_t)),
                          srm_alloc_array(mt->vertex_count, sizeof(uint32_t))};
    ci->chart = srm_calloc(nb, sizeof *ci->chart);
    ci->chart_count = nb;
    srm_status st = nv && nf && local[0] && local[1] && local[2] && ci->chart ? SRM_OK : SRM_ERR_NOMEM;
    if (st == SRM_OK) count_members(mt, a, uv, nv, nf);
    for (uint32_t b = 0; st == SRM_OK && b < nb; b++) st = alloc_chart(&ci->chart[b], nv[b], nf[b]);
    if (st == SRM_OK) fill_members(ci, mt, a, uv, local);
    int failed = st != SRM_OK;
    /* the bound is taken out of the loop: inside it `failed` is the reduction's private copy,
     * which starts at 0 */
    const uint32_t todo = failed ? 0 : nb;
#pragma omp parallel for schedule(dynamic, 4) reduction(| : failed)
    for (uint32_t b = 0; b < todo; b++) {
        srm_chart_image *c = &ci->chart[b];
        failed |= srm_bvh2_build(&c->bvh, c->rho, c->vertex_count, c->tri, c->face_count, NULL, 0,
                                 NULL) != SRM_OK;
    }
    srm_free(nv);
    srm_free(nf);
    for (int k = 0; k < 3; k++) srm_free(local[k]);
    if (failed) {
        srm_chart_images_free(ci);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory building the chart images");
    }
    return SRM_OK;
}

/* Position on the input surface of chart point q in chart c (hit from the BVH). */
static void interpolate(const srm_chart_image *c, const srm_bvh2_hit *hit, const double *positions,
                        const uint32_t *input_tri, double p[3])
{
    const uint32_t *t = input_tri + 3 * (size_t)c->face[hit->face];
    double w[3] = {hit->bary[0], hit->bary[1], hit->bary[2]};
    double s = 0.0;
    for (int k = 0; k < 3; k++) {
        if (w[k] < 0.0) w[k] = 0.0; /* within the location tolerance */
        s += w[k];
    }
    for (int d = 0; d < 3; d++)
        p[d] = (w[0] * positions[3 * (size_t)t[0] + d] + w[1] * positions[3 * (size_t)t[1] + d] +
                w[2] * positions[3 * (size_t)t[2] + d]) / s;
}

/* The triangle corners as the BVH stores them follow the local triangle's order, so the hit's
 * barycentrics refer to input_tri[3 face + 0..2] in that order as well. */
static int sample_one(const srm_chart_images *ci, const srm_atlas *a, const double *positions,
                      const uint32_t *input_tri, const srm_refinement *ref, uint32_t v, double out[3])
{
    const srm_sample_site *s = &ref->site[v];
    const double n = (double)ref->n;
    const double bary[3] = {(n - s->i - s->j) / n, s->i / n, s->j / n};
    double acc[3] = {0, 0, 0}, wsum = 0.0, wmax = -1.0, wall = 0.0;
    unsigned kmax = 0;
    for (unsigned k = 0; k < 3; k++) {
        double w = srm_beta(srm_corner_dist(k, bary), a->params.delta0, a->params.delta1);
        if (w <= 0.0) continue;
        wall += w;
        if (w > wmax) wmax = w, kmax = k;
        const srm_chart_image *c = &ci->chart[a->tri[3 * (size_t)s->face + k]];
        double q[2], p[3];
        srm_chart_map_corner(a, s->face, k, bary, q);
        srm_bvh2_hit hit;
        if (!srm_bvh2_locate(&c->bvh, q, LOCATE_TOL, &hit)) continue;
        interpolate(c, &hit, positions, input_tri, p);
        for (int d = 0; d < 3; d++) acc[d] += w * p[d];
        wsum += w;
    }
    if (wsum > 0.0) {
        for (int d = 0; d < 3; d++) out[d] = acc[d] / wsum;
        return wsum < wall ? 1 : 0;
    }
    /* No chart with a positive weight holds the sample. A corner chart of weight 0 may still
     * hold it (e.g. on a base boundary edge spanned by one long input edge of the far chart):
     * its inverse is as exact as any. */
    srm_bvh2_hit hit;
    double q[2];
    for (unsigned k = 0; k < 3; k++) {
        const srm_chart_image *c = &ci->chart[a->tri[3 * (size_t)s->face + k]];
        srm_chart_map_corner(a, s->face, k, bary, q);
        if (srm_bvh2_locate(&c->bvh, q, LOCATE_TOL, &hit)) {
            interpolate(c, &hit, positions, input_tri, out);
            return 1;
        }
    }
    /* uncovered: the nearest triangle of the heaviest chart */
    const srm_chart_image *c = &ci->chart[a->tri[3 * (size_t)s->face + kmax]];
    srm_chart_map_corner(a, s->face, kmax, bary, q);
    if (srm_bvh2_nearest(&c->bvh, q, &hit))
        interpolate(c, &hit, positions, input_tri, out);
    else /* an empty chart: nothing to interpolate; reported as an error by the caller */
        out[0] = out[1] = out[2] = NAN;
    return 2;
}

srm_status srm_resample(const srm_chart_images *ci, const srm_atlas *a, const double *positions,
                        const uint32_t *input_tri, const srm_refinement *ref, double *out,
                        srm_resample_stats *stats, srm_error *err)
{
    uint32_t uncovered = 0, partial = 0, empty = 0;
    const int64_t nv = ref->vertex_count;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : uncovered, partial, empty)
    for (int64_t v = 0; v < nv; v++) {
        int r = sample_one(ci, a, positions, input_tri, ref, (uint32_t)v, out + 3 * v);
        uncovered += r == 2;
        partial += r == 1;
        empty += r == 2 && isnan(out[3 * v]);
    }
    if (stats) {
        stats->samples = ref->vertex_count;
        stats->uncovered_samples = uncovered;
        stats->partial_samples = partial;
    }
    if (empty)
        return srm_fail(err, SRM_ERR_INTERNAL, "%u samples fell into charts without any input triangle", empty);
    return SRM_OK;
}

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
    srm_bvh2_free(&c->rim);
    memset(c, 0, sizeof *c);
}

void srm_chart_images_free(srm_chart_images *ci)
{
    if (!ci) return;
    for (uint32_t b = 0; b < ci->chart_count && ci->chart; b++) chart_image_free(&ci->chart[b]);
    srm_free(ci->chart);
    memset(ci, 0, sizeof *ci);
}

/* Chart membership, with R_b extended across the edges opposite b. The charts of input vertex
 * v are the corners of its base face F' (star charts; a corner with coordinate 0 too: v is
 * then on the edge opposite it) and, for each edge of F', the corner b opposite that edge in
 * the neighbouring face F (extension charts). R_b is extended to F' by reflecting F' across the
 * shared edge in F's equilateral domain: the point keeps non-negative coordinates at F's other
 * two corners, so its image lies in F's wedge, beyond the image of F, and the extended chart
 * stays injective. Without the extension, an input triangle that reaches out of b's star is
 * missing from D_b although w_b is positive under its part inside the star: a hole where the
 * sample loses chart b's share of the blend (a jump), or finds no chart at all. */
#define STAR_SLOTS 3  /* slots 0..2: the corners of v's face; then the extension charts */
#define CHART_SLOTS 6

typedef struct vertex_charts {
    unsigned count;
    uint32_t chart[CHART_SLOTS];
    bool in_star[CHART_SLOTS]; /* b is a corner of v's face with a positive coordinate */
    double rho[CHART_SLOTS][2]; /* ρ_b(v), filled when asked for */
} vertex_charts;

static int chart_slot(const vertex_charts *c, uint32_t b)
{
    for (unsigned i = 0; i < c->count; i++)
        if (c->chart[i] == b) return (int)i;
    return -1;
}

/* The coordinates in face F (half-edge o = twin of F''s half-edge j) of the point with
 * coordinates bary in F', reflected across their shared edge; returns b's corner in F. */
static unsigned reflect_into(uint32_t o, unsigned j, const double bary[3], double out[3])
{
    const double far = bary[(j + 2) % 3]; /* the corner of F' off the shared edge */
    out[o % 3] = bary[(j + 1) % 3] + far;          /* o starts at F''s corner j + 1 */
    out[srm_he_next(o) % 3] = bary[j] + far;       /* and ends at F''s corner j */
    out[srm_he_prev(o) % 3] = -far;                /* b: the corner of F off the edge */
    return srm_he_prev(o) % 3;
}

static void list_charts(const srm_atlas *a, const srm_uv *uv, uint32_t v, bool images,
                        vertex_charts *c)
{
    c->count = 0;
    const uint32_t f = uv[v].face;
    if (f == SRM_NONE) return;
    const uint32_t *t = a->tri + 3 * (size_t)f;
    for (unsigned k = 0; k < 3; k++) {
        c->chart[c->count] = t[k];
        c->in_star[c->count] = uv[v].bary[k] > 0.0;
        if (images) srm_chart_map_corner(a, f, k, uv[v].bary, c->rho[c->count]);
        c->count++;
    }
    for (unsigned j = 0; j < 3; j++) {
        const uint32_t o = a->topo->twin[3 * f + j];
        if (o == SRM_NONE) continue;
        const uint32_t b = a->tri[srm_he_prev(o)];
        if (chart_slot(c, b) >= 0) continue; /* a corner of F' too, or reached across two edges */
        c->chart[c->count] = b;
        c->in_star[c->count] = false;
        if (images) {
            double bary[3];
            unsigned k = reflect_into(o, j, uv[v].bary, bary);
            srm_chart_map_corner(a, o / 3, k, bary, c->rho[c->count]);
        }
        c->count++;
    }
}

/* Chart b's image holds the input triangles whose three corners are in chart b, one of them
 * inside b's star: D_b when all three are inside, the rim when some lie on the star's edge or
 * in the extension. */
static bool triangle_in_chart(const vertex_charts c[3], uint32_t b, int slot[3])
{
    bool inside = false;
    for (int j = 0; j < 3; j++) {
        slot[j] = chart_slot(&c[j], b);
        if (slot[j] < 0) return false;
        inside |= c[j].in_star[slot[j]];
    }
    return inside;
}

/* The candidate charts of triangle t: the star charts of its corners (each once). */
static unsigned triangle_candidates(const vertex_charts c[3], uint32_t out[9])
{
    unsigned n = 0;
    for (int j = 0; j < 3; j++)
        for (unsigned i = 0; i < c[j].count; i++) {
            if (!c[j].in_star[i]) continue;
            unsigned m = 0;
            while (m < n && out[m] != c[j].chart[i]) m++;
            if (m == n) out[n++] = c[j].chart[i];
        }
    return n;
}

/* A triangle that reaches into the extension must keep its orientation there: far from b's
 * star the extension is no longer a faithful picture of the surface (e.g. around a base vertex
 * of valence 3 whose two fans meet), and a flipped image could capture samples. */
static bool image_positive(const srm_chart_image *ch, const uint32_t local[3], const int slot[3])
{
    bool extension = false;
    for (int j = 0; j < 3; j++) extension |= slot[j] >= STAR_SLOTS;
    if (!extension) return true;
    const double *p = ch->rho + 2 * (size_t)local[0], *q = ch->rho + 2 * (size_t)local[1],
                 *r = ch->rho + 2 * (size_t)local[2];
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) > 0.0;
}

/* Counts the local vertices and triangles of every chart (triangles as upper bounds: the
 * orientation test of image_positive needs the images and is made when filling). */
static void count_members(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv,
                          uint32_t *nv, uint32_t *nf)
{
    vertex_charts c[3];
    for (uint32_t v = 0; v < mt->vertex_count; v++) {
        list_charts(a, uv, v, false, &c[0]);
        for (unsigned k = 0; k < c[0].count; k++) nv[c[0].chart[k]]++;
    }
    for (uint32_t f = 0; f < mt->face_count; f++) {
        for (int j = 0; j < 3; j++) list_charts(a, uv, mt->tri[3 * (size_t)f + j], false, &c[j]);
        uint32_t cand[9];
        int slot[3];
        unsigned n = triangle_candidates(c, cand);
        for (unsigned i = 0; i < n; i++)
            if (triangle_in_chart(c, cand[i], slot)) nf[cand[i]]++;
    }
}

static srm_status alloc_chart(srm_chart_image *c, uint32_t nv, uint32_t nf)
{
    c->vertex = srm_alloc_array(nv, sizeof *c->vertex);
    c->rho = srm_alloc_array(nv, 2 * sizeof *c->rho);
    c->face = srm_alloc_array(nf, sizeof *c->face);
    c->tri = srm_alloc_array(nf, 3 * sizeof *c->tri);
    c->capacity = nf;
    return c->vertex && c->rho && c->face && c->tri ? SRM_OK : SRM_ERR_NOMEM;
}

/* Fills vertices (with ρ_b) and triangles; local[slot][v] is the local index of v in its
 * slot-th chart. */
static void fill_members(srm_chart_images *ci, const srm_topo *mt, const srm_atlas *a,
                         const srm_uv *uv, uint32_t **local)
{
    vertex_charts c[3];
    for (uint32_t v = 0; v < mt->vertex_count; v++) {
        list_charts(a, uv, v, true, &c[0]);
        for (unsigned k = 0; k < c[0].count; k++) {
            srm_chart_image *ch = &ci->chart[c[0].chart[k]];
            uint32_t i = ch->vertex_count++;
            ch->vertex[i] = v;
            local[k][v] = i;
            memcpy(ch->rho + 2 * i, c[0].rho[k], sizeof c[0].rho[k]);
        }
    }
    for (uint32_t b = 0; b < ci->chart_count; b++) ci->chart[b].rim_slot = ci->chart[b].capacity;
    for (uint32_t f = 0; f < mt->face_count; f++) {
        const uint32_t *t = mt->tri + 3 * (size_t)f;
        for (int j = 0; j < 3; j++) list_charts(a, uv, t[j], false, &c[j]); /* images: in ch->rho */
        uint32_t cand[9];
        int slot[3];
        unsigned n = triangle_candidates(c, cand);
        for (unsigned i = 0; i < n; i++) {
            if (!triangle_in_chart(c, cand[i], slot)) continue;
            srm_chart_image *ch = &ci->chart[cand[i]];
            const uint32_t lv[3] = {local[slot[0]][t[0]], local[slot[1]][t[1]], local[slot[2]][t[2]]};
            if (!image_positive(ch, lv, slot)) continue;
            bool core = true;
            for (int j = 0; j < 3; j++) core &= c[j].in_star[slot[j]];
            uint32_t k = core ? ch->face_count++ : --ch->rim_slot; /* core from the front, rim from the back */
            ch->face[k] = f;
            for (int j = 0; j < 3; j++) ch->tri[3 * k + j] = lv[j];
        }
    }
    /* close the gap the orientation test left between the two blocks */
    for (uint32_t b = 0; b < ci->chart_count; b++) {
        srm_chart_image *ch = &ci->chart[b];
        uint32_t rim = ch->capacity - ch->rim_slot;
        memmove(ch->face + ch->face_count, ch->face + ch->rim_slot, rim * sizeof *ch->face);
        memmove(ch->tri + 3 * (size_t)ch->face_count, ch->tri + 3 * (size_t)ch->rim_slot, 3 * (size_t)rim * sizeof *ch->tri);
        ch->core_count = ch->face_count;
        ch->face_count += rim;
    }
}

/* The two trees of a chart: D_b (triangles inside b's star) and its rim (in the extension). */
static srm_status build_trees(srm_chart_image *c)
{
    uint32_t *index = srm_alloc_array((size_t)c->face_count + 1, sizeof *index);
    if (!index) return SRM_ERR_NOMEM;
    for (uint32_t i = 0; i < c->face_count; i++) index[i] = i;
    srm_status st = srm_bvh2_build(&c->bvh, c->rho, c->vertex_count, c->tri, c->face_count, index,
                                   c->core_count, NULL);
    if (st == SRM_OK)
        st = srm_bvh2_build(&c->rim, c->rho, c->vertex_count, c->tri, c->face_count,
                            index + c->core_count, c->face_count - c->core_count, NULL);
    srm_free(index);
    return st;
}

srm_status srm_chart_images_build(srm_chart_images *ci, const srm_topo *mt, const srm_atlas *a,
                                  const srm_uv *uv, srm_error *err)
{
    memset(ci, 0, sizeof *ci);
    const uint32_t nb = a->vertex_count;
    uint32_t *nv = srm_calloc(nb, sizeof *nv), *nf = srm_calloc(nb, sizeof *nf);
    uint32_t *local[CHART_SLOTS];
    bool have_local = true;
    for (int k = 0; k < CHART_SLOTS; k++) {
        local[k] = srm_alloc_array(mt->vertex_count, sizeof(uint32_t));
        have_local &= local[k] != NULL;
    }
    ci->chart = srm_calloc(nb, sizeof *ci->chart);
    ci->chart_count = nb;
    srm_status st = nv && nf && have_local && ci->chart ? SRM_OK : SRM_ERR_NOMEM;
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
        failed |= build_trees(c) != SRM_OK;
    }
    srm_free(nv);
    srm_free(nf);
    for (int k = 0; k < CHART_SLOTS; k++) srm_free(local[k]);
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

/* Locates q in D_b, else in the rim: the rim only fills D_b's holes (input triangles that
 * reach out of the star), it never overrides D_b. */
static bool locate(const srm_chart_image *c, const double q[2], srm_bvh2_hit *hit)
{
    return srm_bvh2_locate(&c->bvh, q, LOCATE_TOL, hit) || srm_bvh2_locate(&c->rim, q, LOCATE_TOL, hit);
}

/* The triangle corners as the BVH stores them follow the local triangle's order, so the hit's
 * barycentrics refer to input_tri[3 face + 0..2] in that order as well. */
static int sample_one(const srm_chart_images *ci, const srm_atlas *a, const double *positions,
                      const uint32_t *input_tri, const srm_refinement *ref, uint32_t v, double out[3],
                      uint32_t *source)
{
    const srm_sample_site *s = &ref->site[v];
    const double n = (double)ref->n;
    const double bary[3] = {(n - s->i - s->j) / n, s->i / n, s->j / n};
    double acc[3] = {0, 0, 0}, wsum = 0.0, wmax = -1.0, wall = 0.0, whit = 0.0;
    unsigned kmax = 0;
    *source = SRM_NONE;
    for (unsigned k = 0; k < 3; k++) {
        double w = srm_beta(srm_corner_dist(k, bary), a->params.delta0, a->params.delta1);
        if (w <= 0.0) continue;
        wall += w;
        if (w > wmax) wmax = w, kmax = k;
        const srm_chart_image *c = &ci->chart[a->tri[3 * (size_t)s->face + k]];
        double q[2], p[3];
        srm_chart_map_corner(a, s->face, k, bary, q);
        srm_bvh2_hit hit;
        if (!locate(c, q, &hit)) continue;
        interpolate(c, &hit, positions, input_tri, p);
        for (int d = 0; d < 3; d++) acc[d] += w * p[d];
        wsum += w;
        if (w > whit) whit = w, *source = c->face[hit.face]; /* the heaviest chart's triangle */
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
        if (locate(c, q, &hit)) {
            interpolate(c, &hit, positions, input_tri, out);
            *source = c->face[hit.face];
            return 1;
        }
    }
    /* uncovered: the nearest triangle of the heaviest chart */
    const srm_chart_image *c = &ci->chart[a->tri[3 * (size_t)s->face + kmax]];
    srm_chart_map_corner(a, s->face, kmax, bary, q);
    if (srm_bvh2_nearest(&c->bvh, q, &hit) || srm_bvh2_nearest(&c->rim, q, &hit)) {
        interpolate(c, &hit, positions, input_tri, out);
        *source = c->face[hit.face];
    } else /* an empty chart: nothing to interpolate; reported as an error by the caller */
        out[0] = out[1] = out[2] = NAN;
    return 2;
}

srm_status srm_resample(const srm_chart_images *ci, const srm_atlas *a, const double *positions,
                        const uint32_t *input_tri, const srm_refinement *ref, double *out,
                        uint32_t *source, srm_resample_stats *stats, srm_error *err)
{
    uint32_t uncovered = 0, partial = 0, empty = 0;
    const int64_t nv = ref->vertex_count;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : uncovered, partial, empty)
    for (int64_t v = 0; v < nv; v++) {
        uint32_t src;
        int r = sample_one(ci, a, positions, input_tri, ref, (uint32_t)v, out + 3 * v, &src);
        if (source) source[v] = src;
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

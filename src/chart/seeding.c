/* Initial seeds of chartification (paper §2: "randomly distributed set of seed vertices"):
 * counts per connected component in proportion to area, then random vertices drawn with
 * probability proportional to vertex area (so that irregular sampling does not crowd the seeds
 * where the mesh is dense), or farthest-point sampling as an option. The RNG is explicit. */
#include "chart.h"

#include <math.h>
#include <string.h>

void srm_chart_vertex_areas(const srm_topo *t, const double *p, double *out)
{
    for (uint32_t v = 0; v < t->vertex_count; v++)
        out[v] = 0.0;
    for (uint32_t f = 0; f < t->face_count; f++) {
        const uint32_t *v = t->tri + 3 * (size_t)f;
        const double *a = p + 3 * (size_t)v[0], *b = p + 3 * (size_t)v[1],
                     *c = p + 3 * (size_t)v[2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                       u[0] * w[1] - u[1] * w[0]};
        double third = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 6.0;
        out[v[0]] += third;
        out[v[1]] += third;
        out[v[2]] += third;
    }
}

/* Seeds per component: largest remainder of count * area share, at least 1, at most V_c. */
static void distribute(uint32_t count, uint32_t comps, const double *area, const uint32_t *verts,
                       uint32_t *n)
{
    double total = 0.0;
    for (uint32_t c = 0; c < comps; c++)
        total += area[c];
    uint32_t given = 0;
    for (uint32_t c = 0; c < comps; c++) {
        double share = total > 0 ? count * area[c] / total : (double)count / comps;
        n[c] = (uint32_t)floor(share);
        given += n[c];
    }
    while (given < count) { /* largest fractional part first, lowest index on ties */
        uint32_t best = 0;
        double bf = -1.0;
        for (uint32_t c = 0; c < comps; c++) {
            double share = total > 0 ? count * area[c] / total : (double)count / comps;
            double frac = share - n[c];
            if (frac > bf) {
                bf = frac;
                best = c;
            }
        }
        n[best]++;
        given++;
    }
    for (uint32_t c = 0; c < comps; c++) {
        if (n[c] < 1) n[c] = 1;
        if (n[c] > verts[c]) n[c] = verts[c];
    }
}

/* Draws a free vertex of the list with probability ∝ cum (cumulative vertex areas). */
static uint32_t draw(srm_chart_rng *rng, const uint32_t *list, const double *cum, uint32_t n,
                     const uint8_t *taken)
{
    for (int tries = 0; tries < 64; tries++) {
        double u = srm_chart_rng_unit(rng) * cum[n - 1];
        uint32_t lo = 0, hi = n - 1;
        while (lo < hi) {
            uint32_t mid = lo + (hi - lo) / 2;
            if (cum[mid] > u)
                hi = mid;
            else
                lo = mid + 1;
        }
        if (!taken[list[lo]]) return list[lo];
    }
    for (uint32_t i = 0; i < n; i++) /* dense request: the first free vertex */
        if (!taken[list[i]]) return list[i];
    return SRM_NONE;
}

typedef struct seeding_scratch {
    uint32_t *comp_of_vertex, *comp_start, *comp_vertex, *per_comp;
    double *comp_area, *varea, *cum, *dist;
    uint32_t *label;
    uint8_t *taken;
    srm_flood_heap heap;
} seeding_scratch;

static void scratch_free(seeding_scratch *s)
{
    srm_free(s->comp_of_vertex);
    srm_free(s->comp_start);
    srm_free(s->comp_vertex);
    srm_free(s->per_comp);
    srm_free(s->comp_area);
    srm_free(s->varea);
    srm_free(s->cum);
    srm_free(s->dist);
    srm_free(s->label);
    srm_free(s->taken);
    srm_flood_heap_free(&s->heap);
}

/* Vertices grouped by face component (CSR), in ascending order inside each. */
static srm_status group_components(const srm_topo *t, uint32_t *comps, seeding_scratch *s)
{
    uint32_t *face_comp = NULL;
    if (srm_topo_face_components(t, &face_comp, comps) != SRM_OK) return SRM_ERR_NOMEM;
    const uint32_t nv = t->vertex_count, nc = *comps;
    s->comp_of_vertex = srm_alloc_array(nv + 1, sizeof *s->comp_of_vertex);
    s->comp_start = srm_calloc((size_t)nc + 2, sizeof *s->comp_start);
    s->comp_vertex = srm_alloc_array(nv + 1, sizeof *s->comp_vertex);
    s->comp_area = srm_calloc((size_t)nc + 1, sizeof *s->comp_area);
    if (!s->comp_of_vertex || !s->comp_start || !s->comp_vertex || !s->comp_area) {
        srm_free(face_comp);
        return SRM_ERR_NOMEM;
    }
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t c = t->out[v] == SRM_NONE ? SRM_NONE : face_comp[srm_he_face(t->out[v])];
        s->comp_of_vertex[v] = c;
        if (c != SRM_NONE) {
            s->comp_start[c + 1]++;
            s->comp_area[c] += s->varea[v];
        }
    }
    for (uint32_t c = 0; c < nc; c++)
        s->comp_start[c + 1] += s->comp_start[c];
    uint32_t *cursor = srm_alloc_array((size_t)nc + 1, sizeof *cursor);
    if (!cursor) {
        srm_free(face_comp);
        return SRM_ERR_NOMEM;
    }
    memcpy(cursor, s->comp_start, (size_t)nc * sizeof *cursor);
    for (uint32_t v = 0; v < nv; v++)
        if (s->comp_of_vertex[v] != SRM_NONE) s->comp_vertex[cursor[s->comp_of_vertex[v]]++] = v;
    srm_free(cursor);
    srm_free(face_comp);
    return SRM_OK;
}

/* Farthest-point sampling inside one component after its first seed. */
static srm_status farthest_points(const srm_edge_graph *g, seeding_scratch *s, const uint32_t *list,
                                  uint32_t n, uint32_t want, uint32_t *seeds, uint32_t *count)
{
    for (uint32_t k = 1; k < want; k++) {
        uint32_t best = SRM_NONE;
        double bd = -1.0;
        for (uint32_t i = 0; i < n; i++)
            if (!s->taken[list[i]] && s->dist[list[i]] > bd) {
                bd = s->dist[list[i]];
                best = list[i];
            }
        if (best == SRM_NONE) break;
        s->taken[best] = 1;
        seeds[(*count)++] = best;
        if (srm_flood_add(g, best, *count - 1, &s->heap, s->label, s->dist) != SRM_OK)
            return SRM_ERR_NOMEM;
    }
    return SRM_OK;
}

srm_status srm_chart_initial_seeds(const srm_topo *t, const srm_edge_graph *g, const double *p,
                                   uint32_t count, int farthest, uint64_t rng_seed,
                                   uint32_t **seeds_out, uint32_t *seed_count, srm_error *err)
{
    seeding_scratch s = {0};
    uint32_t comps = 0, *seeds = NULL, n = 0;
    srm_chart_rng rng = {rng_seed};
    const uint32_t nv = t->vertex_count;
    srm_status st = SRM_ERR_NOMEM;
    s.varea = srm_alloc_array(nv + 1, sizeof *s.varea);
    s.taken = srm_calloc(nv + 1, 1);
    s.cum = srm_alloc_array(nv + 1, sizeof *s.cum);
    s.dist = srm_alloc_array(nv + 1, sizeof *s.dist);
    s.label = srm_alloc_array(nv + 1, sizeof *s.label);
    if (!s.varea || !s.taken || !s.cum || !s.dist || !s.label) goto fail;
    srm_chart_vertex_areas(t, p, s.varea);
    if (group_components(t, &comps, &s) != SRM_OK) goto fail;
    if (comps == 0) {
        scratch_free(&s);
        return srm_fail(err, SRM_ERR_INVALID, "cannot chartify a mesh without faces");
    }
    s.per_comp = srm_alloc_array(comps, sizeof *s.per_comp);
    if (!s.per_comp) goto fail;
    uint32_t *verts = srm_alloc_array(comps, sizeof *verts);
    if (!verts) goto fail;
    for (uint32_t c = 0; c < comps; c++)
        verts[c] = s.comp_start[c + 1] - s.comp_start[c];
    distribute(count, comps, s.comp_area, verts, s.per_comp);
    srm_free(verts);
    uint32_t total = 0;
    for (uint32_t c = 0; c < comps; c++)
        total += s.per_comp[c];
    seeds = srm_alloc_array((size_t)total + 1, sizeof *seeds);
    if (!seeds) goto fail;
    for (uint32_t v = 0; v < nv; v++) {
        s.dist[v] = INFINITY;
        s.label[v] = SRM_NONE;
    }
    for (uint32_t c = 0; c < comps; c++) {
        const uint32_t *list = s.comp_vertex + s.comp_start[c];
        uint32_t m = s.comp_start[c + 1] - s.comp_start[c];
        double acc = 0.0;
        for (uint32_t i = 0; i < m; i++)
            s.cum[i] = acc += s.varea[list[i]] > 0 ? s.varea[list[i]] : 1e-300;
        uint32_t want = s.per_comp[c];
        for (uint32_t k = 0; k < (farthest ? 1u : want); k++) {
            uint32_t v = draw(&rng, list, s.cum, m, s.taken);
            if (v == SRM_NONE) break;
            s.taken[v] = 1;
            seeds[n++] = v;
        }
        if (farthest && n > 0) {
            if (srm_flood_add(g, seeds[n - 1], n - 1, &s.heap, s.label, s.dist) != SRM_OK)
                goto fail;
            if (farthest_points(g, &s, list, m, want, seeds, &n) != SRM_OK) goto fail;
        }
    }
    scratch_free(&s);
    *seeds_out = seeds;
    *seed_count = n;
    return SRM_OK;
fail:
    scratch_free(&s);
    srm_free(seeds);
    return srm_fail(err, st, "out of memory choosing the initial seeds");
}

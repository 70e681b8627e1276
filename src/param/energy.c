/* The global smoothness energy J(u) of the parameterization (paper §4.2, DESIGN §5.5) and the
 * exact bookkeeping that lets a region step be accepted or undone: the change of the terms of J
 * it affects and the chart triangles it flips.
 *
 *     J(u) = Σ_v Σ_{b: v and its ring ⊂ u⁻¹(Ω_b)} σ(v) w_b(u(v)) |R_b(u(v)) − Σ_{v'} a_{vv'}
 * R_b(u(v'))|²
 *
 * over the input vertices with an MVP row (interior vertices). A chart b holding v is a corner
 * of v's face with a positive coordinate, so at most three charts are tried per vertex; terms
 * with w_b = 0 are skipped without looking at the ring (they are zero whatever it holds). */
#include "param.h"

#include <assert.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* Where the R_b images of the parameters come from: computed when asked (no table), or looked
 * up in a step check's table, which holds them for its vertices, each for the corners of its
 * face with a positive coordinate (a vertex is asked for the same images by every term and
 * face around it: the table computes each once). */
typedef struct image_table {
    const uint32_t *slot; /* open addressing: 2^bits slots of vertex indices, SRM_NONE = free;
                             NULL: the table has a row for every vertex, in vertex order */
    const uint32_t *index; /* per slot: the vertex's row of image */
    unsigned bits;
    const double (*image)[3][2];
} image_table;

static uint32_t slot_of(uint32_t v, unsigned bits)
{
    return (uint32_t)((v * 2654435761u) >> (32 - bits)); /* Fibonacci hashing */
}

static uint32_t table_index(const image_table *t, uint32_t v)
{
    if (!t->slot) return v;
    const uint32_t mask = (1u << t->bits) - 1;
    uint32_t h = slot_of(v, t->bits);
    while (t->slot[h] != v) {
        assert(t->slot[h] != SRM_NONE && "a step check asked for a vertex it lacks");
        h = (h + 1) & mask;
    }
    return t->index[h];
}

/* R_b of vertex v's parameter, b corner k of its face (where its coordinate is positive). */
static void corner_image(const srm_atlas *a, const srm_uv *uv, const image_table *t, uint32_t v,
                         unsigned k, double r[2])
{
    if (!t) {
        srm_chart_map_corner(a, uv[v].face, k, uv[v].bary, r);
        return;
    }
    const double *p = t->image[table_index(t, v)][k];
    r[0] = p[0], r[1] = p[1];
}

/* The R_b image of vertex v's parameter when it lies in Ω_b (b a corner of its face with a
 * positive coordinate). */
static bool chart_image(const srm_atlas *a, uint32_t b, const srm_uv *uv, const image_table *t,
                        uint32_t v, double r[2])
{
    const srm_uv *q = &uv[v];
    unsigned k = srm_face_corner(a->tri, q->face, b);
    if (k > 2 || !(q->bary[k] > 0.0)) return false;
    corner_image(a, uv, t, v, k, r);
    return true;
}

static double energy_vertex(const srm_mvp *mvp, const srm_atlas *atlas, const srm_uv *uv,
                            const image_table *t, uint32_t v)
{
    uint32_t s = mvp->start[v], e = mvp->start[v + 1];
    const srm_uv *c = &uv[v];
    if (s == e || c->face == SRM_NONE) return 0.0;
    double d0 = atlas->params.delta0, d1 = atlas->params.delta1, sum = 0.0;
    for (unsigned k = 0; k < 3; k++) {
        if (!(c->bary[k] > 0.0)) continue;
        double w = srm_beta(srm_corner_dist(k, c->bary), d0, d1);
        if (w == 0.0) continue;
        uint32_t b = atlas->tri[3 * (size_t)c->face + k];
        double r[2];
        corner_image(atlas, uv, t, v, k, r);
        bool held = true;
        for (uint32_t j = s; j < e && held; j++) {
            double rq[2];
            held = chart_image(atlas, b, uv, t, mvp->nbr[j], rq);
            r[0] -= mvp->weight[j] * rq[0];
            r[1] -= mvp->weight[j] * rq[1];
        }
        if (held) sum += w * (r[0] * r[0] + r[1] * r[1]);
    }
    return mvp->area[v] * sum;
}

double srm_energy_vertex(const srm_mvp *mvp, const srm_atlas *atlas, const srm_uv *uv, uint32_t v)
{
    return energy_vertex(mvp, atlas, uv, NULL, v);
}

/* A partition of the vertices that does not depend on the thread count. */
enum { ENERGY_BLOCKS = 256 };

double srm_energy(const srm_mvp *mvp, const srm_atlas *atlas, const srm_uv *uv, int threads)
{
    double block_sum[ENERGY_BLOCKS];
    uint32_t nv = mvp->vertex_count;
    uint32_t size = nv / ENERGY_BLOCKS + 1;
    int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 4) num_threads(nt)
    for (int blk = 0; blk < ENERGY_BLOCKS; blk++) {
        uint64_t lo = (uint64_t)blk * size, hi = lo + size;
        if (hi > nv) hi = nv;
        double s = 0.0;
        for (uint64_t v = lo; v < hi; v++)
            s += srm_energy_vertex(mvp, atlas, uv, (uint32_t)v);
        block_sum[blk] = s;
    }
    double total = 0.0;
    for (int blk = 0; blk < ENERGY_BLOCKS; blk++)
        total += block_sum[blk];
    return total;
}

/* ---- chart triangles ---- */

static bool triangle_area(const srm_atlas *a, uint32_t b, const srm_uv *uv, const image_table *t,
                          const uint32_t v[3], double *area)
{
    double p[3][2];
    for (int i = 0; i < 3; i++)
        if (!chart_image(a, b, uv, t, v[i], p[i])) return false;
    *area = 0.5 *
            ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
    return true;
}

bool srm_chart_triangle_area(const srm_atlas *a, uint32_t b, const srm_uv *uv, const uint32_t v[3],
                             double *area)
{
    return triangle_area(a, b, uv, NULL, v, area);
}

static void face_charts(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv,
                        const image_table *t, uint32_t f, uint32_t chart[3], uint8_t positive[3])
{
    const uint32_t *v = mt->tri + 3 * (size_t)f;
    const srm_uv *q = &uv[v[0]];
    for (unsigned k = 0; k < 3; k++) {
        chart[k] = SRM_NONE;
        positive[k] = 0;
        if (q->face == SRM_NONE || !(q->bary[k] > 0.0)) continue;
        uint32_t b = a->tri[3 * (size_t)q->face + k];
        double area;
        if (!triangle_area(a, b, uv, t, v, &area)) continue;
        chart[k] = b;
        positive[k] = area > 0.0;
    }
}

void srm_face_charts(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv, uint32_t f,
                     uint32_t chart[3], uint8_t positive[3])
{
    face_charts(mt, a, uv, NULL, f, chart, positive);
}

/* The images of vertex v's parameter at the corners of its face where it is positive. */
static void corner_images(const srm_atlas *a, const srm_uv *q, double image[3][2])
{
    if (q->face == SRM_NONE) return;
    for (unsigned k = 0; k < 3; k++)
        if (q->bary[k] > 0.0) srm_chart_map_corner(a, q->face, k, q->bary, image[k]);
}

void srm_vertex_chart_images(const srm_atlas *a, const srm_uv *uv, uint32_t n,
                             double (*image)[3][2])
{
#pragma omp parallel for schedule(static)
    for (int64_t v = 0; v < (int64_t)n; v++)
        corner_images(a, &uv[v], image[v]);
}

void srm_face_charts_from(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv,
                          const double (*image)[3][2], uint32_t f, uint32_t chart[3],
                          uint8_t positive[3])
{
    const image_table t = {NULL, NULL, 0, image};
    face_charts(mt, a, uv, &t, f, chart, positive);
}

uint32_t srm_count_chart_flips(const srm_topo *mesh_topo, const srm_atlas *atlas, const srm_uv *uv)
{
    uint32_t flips = 0;
    for (uint32_t f = 0; f < mesh_topo->face_count; f++) {
        uint32_t chart[3];
        uint8_t positive[3];
        srm_face_charts(mesh_topo, atlas, uv, f, chart, positive);
        bool flipped = false;
        for (int k = 0; k < 3; k++)
            flipped = flipped || (chart[k] != SRM_NONE && !positive[k]);
        flips += flipped;
    }
    return flips;
}

/* ---- step check ---- */

/* Sorts v ascending: least significant byte first, a counting pass per byte, skipping the bytes
 * that all keys share (vertex and face indices rarely use the top one); tmp has room for n. */
static void radix_sort(uint32_t *v, uint32_t *tmp, uint32_t n)
{
    uint32_t *from = v, *to = tmp;
    for (unsigned shift = 0; shift < 32 && n > 1; shift += 8) {
        uint32_t start[257] = {0};
        for (uint32_t i = 0; i < n; i++)
            start[(from[i] >> shift & 255u) + 1]++;
        if (start[(from[0] >> shift & 255u) + 1] == n) continue; /* one byte value: in order */
        for (unsigned d = 0; d < 256; d++)
            start[d + 1] += start[d];
        for (uint32_t i = 0; i < n; i++)
            to[start[from[i] >> shift & 255u]++] = from[i];
        uint32_t *swap = from;
        from = to, to = swap;
    }
    if (from != v) memcpy(v, from, (size_t)n * sizeof *v);
}

/* Sorts v and drops repeats (tmp: room for n); returns the count left. */
static uint32_t sort_unique(uint32_t *v, uint32_t *tmp, uint32_t n)
{
    if (n == 0) return 0;
    radix_sort(v, tmp, n);
    uint32_t m = 1;
    for (uint32_t i = 1; i < n; i++)
        if (v[i] != v[m - 1]) v[m++] = v[i];
    return m;
}

void srm_step_check_free(srm_step_check *c)
{
    if (!c) return;
    srm_free(c->centre);
    srm_free(c->face);
    srm_free(c->chart);
    srm_free(c->positive);
    srm_free(c->flipped);
    srm_free(c->vertex);
    srm_free(c->image);
    srm_free(c->moved);
    srm_free(c->slot);
    memset(c, 0, sizeof *c);
}

/* Faces around v (its whole fan, boundary or not). */
static uint32_t collect_faces(const srm_topo *mt, uint32_t v, uint32_t *out)
{
    uint32_t h0 = mt->out[v], n = 0;
    if (h0 == SRM_NONE) return 0;
    for (uint32_t h = h0; h != SRM_NONE;) {
        out[n++] = h / 3;
        h = srm_topo_ccw(mt, h);
        if (h == h0) break;
    }
    return n;
}

static image_table table_of(const srm_step_check *c)
{
    return (image_table){c->slot, c->slot + ((size_t)1 << c->slot_bits), c->slot_bits,
                         (const double(*)[3][2])c->image};
}

/* The hash table of c's vertices, at most half full. */
static bool index_table(srm_step_check *c)
{
    unsigned bits = 4;
    while (((size_t)1 << bits) < 2 * (size_t)c->vertex_count) bits++;
    const size_t n = (size_t)1 << bits;
    c->slot = srm_alloc_array(2 * n, sizeof *c->slot);
    if (!c->slot) return false;
    c->slot_bits = bits;
    uint32_t *index = c->slot + n;
    memset(c->slot, 0xff, n * sizeof *c->slot); /* SRM_NONE */
    for (uint32_t i = 0; i < c->vertex_count; i++) {
        uint32_t h = slot_of(c->vertex[i], bits);
        while (c->slot[h] != SRM_NONE) h = (h + 1) & (uint32_t)(n - 1);
        c->slot[h] = c->vertex[i];
        index[h] = i;
    }
    return true;
}

/* The table's vertices: the centres, their MVP neighbours and the faces' corners. */
static bool build_table(srm_step_check *c, const srm_topo *mt, const srm_mvp *mvp,
                        const srm_atlas *a, const srm_uv *uv)
{
    size_t n = c->centre_count + 3 * (size_t)c->face_count;
    for (uint32_t i = 0; i < c->centre_count; i++)
        n += mvp->start[c->centre[i] + 1] - mvp->start[c->centre[i]];
    uint32_t *v = srm_alloc_array(n, sizeof *v), *tmp = srm_alloc_array(n, sizeof *tmp), m = 0;
    if (!v || !tmp) {
        srm_free(v);
        srm_free(tmp);
        return false;
    }
    for (uint32_t i = 0; i < c->centre_count; i++) {
        uint32_t x = c->centre[i];
        v[m++] = x;
        for (uint32_t j = mvp->start[x]; j < mvp->start[x + 1]; j++)
            v[m++] = mvp->nbr[j];
    }
    for (uint32_t i = 0; i < c->face_count; i++)
        for (int k = 0; k < 3; k++)
            v[m++] = mt->tri[3 * (size_t)c->face[i] + k];
    c->vertex = v;
    c->vertex_count = sort_unique(v, tmp, m);
    srm_free(tmp);
    c->image = srm_alloc_array(c->vertex_count, sizeof *c->image);
    if (!c->image || !index_table(c)) return false;
    for (uint32_t i = 0; i < c->vertex_count; i++)
        corner_images(a, &uv[v[i]], c->image[i]);
    return true;
}

srm_status srm_step_check_begin(srm_step_check *c, const srm_topo *mesh_topo, const srm_mvp *mvp,
                                const srm_atlas *atlas, const srm_uv *uv, const uint32_t *moved,
                                uint32_t moved_count, srm_error *err)
{
    memset(c, 0, sizeof *c);
    c->mesh_topo = mesh_topo;
    size_t ncent = moved_count, nface = 0;
    for (uint32_t i = 0; i < moved_count; i++) {
        uint32_t v = moved[i];
        ncent += mvp->start[v + 1] - mvp->start[v];
        nface += srm_topo_face_degree(mesh_topo, v);
    }
    c->centre = srm_alloc_array(ncent, sizeof *c->centre);
    c->face = srm_alloc_array(nface, sizeof *c->face);
    c->moved = srm_alloc_array(moved_count, sizeof *c->moved);
    uint32_t *tmp = srm_alloc_array(ncent > nface ? ncent : nface, sizeof *tmp); /* for sorting */
    if (!c->centre || !c->face || !c->moved || !tmp) goto nomem;
    uint32_t nc = 0, nf = 0;
    for (uint32_t i = 0; i < moved_count; i++) {
        uint32_t v = moved[i];
        c->centre[nc++] = v;
        for (uint32_t j = mvp->start[v]; j < mvp->start[v + 1]; j++)
            c->centre[nc++] = mvp->nbr[j];
        nf += collect_faces(mesh_topo, v, c->face + nf);
    }
    c->centre_count = sort_unique(c->centre, tmp, nc);
    c->face_count = sort_unique(c->face, tmp, nf);
    c->chart = srm_alloc_array(c->face_count, sizeof *c->chart);
    c->positive = srm_alloc_array(c->face_count, sizeof *c->positive);
    c->flipped = srm_calloc(c->face_count, sizeof *c->flipped);
    srm_free(tmp);
    tmp = NULL;
    if (!c->chart || !c->positive || !c->flipped || !build_table(c, mesh_topo, mvp, atlas, uv))
        goto nomem;
    const image_table t = table_of(c);
    for (uint32_t i = 0; i < moved_count; i++)
        c->moved[i] = table_index(&t, moved[i]);
    c->moved_count = moved_count;
    for (uint32_t i = 0; i < c->face_count; i++)
        face_charts(mesh_topo, atlas, uv, &t, c->face[i], c->chart[i], c->positive[i]);
    double e = 0.0;
    for (uint32_t i = 0; i < c->centre_count; i++)
        e += energy_vertex(mvp, atlas, uv, &t, c->centre[i]);
    c->energy_before = e;
    return SRM_OK;
nomem:
    srm_free(tmp);
    srm_step_check_free(c);
    return srm_fail(err, SRM_ERR_NOMEM, "out of memory checking a region step");
}

/* Whether chart b held the face before with a non-positive area (an old flip, not ours). */
static bool was_flipped_in(const srm_step_check *c, uint32_t i, uint32_t b)
{
    for (int k = 0; k < 3; k++)
        if (c->chart[i][k] == b) return !c->positive[i][k];
    return false;
}

uint32_t srm_step_check_end(srm_step_check *c, const srm_mvp *mvp, const srm_atlas *atlas,
                            const srm_uv *uv, double *energy_after)
{
    for (uint32_t i = 0; i < c->moved_count; i++) /* only they have new parameters */
        corner_images(atlas, &uv[c->vertex[c->moved[i]]], c->image[c->moved[i]]);
    const image_table t = table_of(c);
    double e = 0.0;
    for (uint32_t i = 0; i < c->centre_count; i++)
        e += energy_vertex(mvp, atlas, uv, &t, c->centre[i]);
    *energy_after = e;
    uint32_t flips = 0;
    for (uint32_t i = 0; i < c->face_count; i++) {
        uint32_t chart[3];
        uint8_t positive[3];
        face_charts(c->mesh_topo, atlas, uv, &t, c->face[i], chart, positive);
        c->flipped[i] = 0;
        for (int k = 0; k < 3; k++)
            if (chart[k] != SRM_NONE && !positive[k] && !was_flipped_in(c, i, chart[k])) {
                flips++;
                c->flipped[i] = 1;
                break;
            }
    }
    return flips;
}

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

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* The ρ_b image of the parameter q when it lies in Ω_b (b a corner of its face with a positive
 * coordinate). */
static bool chart_image(const srm_atlas *a, uint32_t b, const srm_uv *q, double r[2])
{
    unsigned k = srm_face_corner(a->tri, q->face, b);
    if (k > 2 || !(q->bary[k] > 0.0)) return false;
    srm_chart_map_corner(a, q->face, k, q->bary, r);
    return true;
}

double srm_energy_vertex(const srm_mvp *mvp, const srm_atlas *atlas, const srm_uv *uv, uint32_t v)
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
        srm_chart_map_corner(atlas, c->face, k, c->bary, r);
        bool held = true;
        for (uint32_t j = s; j < e && held; j++) {
            double rq[2];
            held = chart_image(atlas, b, &uv[mvp->nbr[j]], rq);
            r[0] -= mvp->weight[j] * rq[0];
            r[1] -= mvp->weight[j] * rq[1];
        }
        if (held) sum += w * (r[0] * r[0] + r[1] * r[1]);
    }
    return mvp->area[v] * sum;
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

bool srm_chart_triangle_area(const srm_atlas *a, uint32_t b, const srm_uv *uv, const uint32_t v[3],
                             double *area)
{
    double p[3][2];
    for (int i = 0; i < 3; i++)
        if (!chart_image(a, b, &uv[v[i]], p[i])) return false;
    *area = 0.5 *
            ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
    return true;
}

void srm_face_charts(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv, uint32_t f,
                     uint32_t chart[3], uint8_t positive[3])
{
    const uint32_t *v = mt->tri + 3 * (size_t)f;
    const srm_uv *q = &uv[v[0]];
    for (unsigned k = 0; k < 3; k++) {
        chart[k] = SRM_NONE;
        positive[k] = 0;
        if (q->face == SRM_NONE || !(q->bary[k] > 0.0)) continue;
        uint32_t b = a->tri[3 * (size_t)q->face + k];
        double area;
        if (!srm_chart_triangle_area(a, b, uv, v, &area)) continue;
        chart[k] = b;
        positive[k] = area > 0.0;
    }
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

static int cmp_u32(const void *x, const void *y)
{
    uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
    return (a > b) - (a < b);
}

static uint32_t sort_unique(uint32_t *v, uint32_t n)
{
    if (n == 0) return 0;
    qsort(v, n, sizeof *v, cmp_u32);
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
    if (!c->centre || !c->face) goto nomem;
    uint32_t nc = 0, nf = 0;
    for (uint32_t i = 0; i < moved_count; i++) {
        uint32_t v = moved[i];
        c->centre[nc++] = v;
        for (uint32_t j = mvp->start[v]; j < mvp->start[v + 1]; j++)
            c->centre[nc++] = mvp->nbr[j];
        nf += collect_faces(mesh_topo, v, c->face + nf);
    }
    c->centre_count = sort_unique(c->centre, nc);
    c->face_count = sort_unique(c->face, nf);
    c->chart = srm_alloc_array(c->face_count, sizeof *c->chart);
    c->positive = srm_alloc_array(c->face_count, sizeof *c->positive);
    c->flipped = srm_calloc(c->face_count, sizeof *c->flipped);
    if (!c->chart || !c->positive || !c->flipped) goto nomem;
    for (uint32_t i = 0; i < c->face_count; i++)
        srm_face_charts(mesh_topo, atlas, uv, c->face[i], c->chart[i], c->positive[i]);
    double e = 0.0;
    for (uint32_t i = 0; i < c->centre_count; i++)
        e += srm_energy_vertex(mvp, atlas, uv, c->centre[i]);
    c->energy_before = e;
    return SRM_OK;
nomem:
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
    double e = 0.0;
    for (uint32_t i = 0; i < c->centre_count; i++)
        e += srm_energy_vertex(mvp, atlas, uv, c->centre[i]);
    *energy_after = e;
    uint32_t flips = 0;
    for (uint32_t i = 0; i < c->face_count; i++) {
        uint32_t chart[3];
        uint8_t positive[3];
        srm_face_charts(c->mesh_topo, atlas, uv, c->face[i], chart, positive);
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

/* 2D triangle tree: point location with watertight edge tests and a nearest-triangle
 * fallback. Used to find, for a sample q = R_b(s), the input triangle of chart b whose image
 * contains q (paper §3.4, DESIGN.md §5.6). Edge functions are evaluated with the edge's
 * endpoints in a canonical (lexicographic) order, the trick of watertight rasterizers: two
 * triangles sharing an edge then compute exactly opposite values for it, so a point on the
 * edge cannot fall outside both. */
#include "bvh.h"

#include <math.h>
#include <string.h>

enum { BVH2_STACK = 128 };

/* Twice the signed area of (u, v, q), positive when counter-clockwise. */
static double orient2(const double *u, const double *v, const double *q)
{
    return (v[0] - u[0]) * (q[1] - u[1]) - (v[1] - u[1]) * (q[0] - u[0]);
}

static bool lex_less(const double *u, const double *v)
{
    return u[0] < v[0] || (u[0] == v[0] && u[1] < v[1]);
}

/* orient2(u, v, q) computed from the endpoints in canonical order, so that
 * edge_fn(u, v, q) == -edge_fn(v, u, q) exactly. */
static double edge_fn(const double *u, const double *v, const double *q)
{
    return lex_less(u, v) ? orient2(u, v, q) : -orient2(v, u, q);
}

static double extent2(const double *a, const double *b, const double *c)
{
    double e = 0;
    for (int k = 0; k < 2; k++) {
        double lo = fmin(a[k], fmin(b[k], c[k])), hi = fmax(a[k], fmax(b[k], c[k]));
        e = fmax(e, hi - lo);
    }
    return e;
}

/* Barycentric coordinates of q in (a, b, c); false for a (numerically) zero-area triangle. */
static bool bary2(const double *q, const double *a, const double *b, const double *c,
                  double bary[3])
{
    double ext = extent2(a, b, c);
    double det = orient2(a, b, c);
    if (!(fabs(det) > 1e-14 * ext * ext)) return false;
    double ea = edge_fn(b, c, q), eb = edge_fn(c, a, q), ec = edge_fn(a, b, q);
    double sum = ea + eb + ec;
    if (sum == 0 || (sum > 0) != (det > 0)) sum = det; /* q far away: cancellation in sum */
    bary[0] = ea / sum;
    bary[1] = eb / sum;
    bary[2] = ec / sum;
    return true;
}

double srm_closest_point_triangle2(const double p[2], const double a[2], const double b[2],
                                   const double c[2], double closest[2], double bary[3])
{
    if (bary2(p, a, b, c, bary) && bary[0] >= 0 && bary[1] >= 0 && bary[2] >= 0) {
        closest[0] = p[0];
        closest[1] = p[1];
        return 0;
    }
    /* Outside (or degenerate): the closest point lies on an edge; the 3D search in z = 0. */
    const double p3[3] = {p[0], p[1], 0}, a3[3] = {a[0], a[1], 0}, b3[3] = {b[0], b[1], 0},
                 c3[3] = {c[0], c[1], 0};
    double q[3];
    double d2 = srm_closest_on_edges3(p3, a3, b3, c3, q, bary);
    closest[0] = q[0];
    closest[1] = q[1];
    return d2;
}

void srm_bvh2_free(srm_bvh2 *bvh)
{
    if (!bvh) return;
    srm_free(bvh->nodes);
    srm_free(bvh->face);
    srm_free(bvh->corners);
    memset(bvh, 0, sizeof *bvh);
}

static srm_status check_faces2(const double *uv, const uint32_t *triangles, size_t face_count,
                               size_t vertex_count, const uint32_t *subset, size_t n,
                               srm_error *err)
{
    if (n > UINT32_MAX / 2)
        return srm_fail(err, SRM_ERR_INVALID, "2D BVH: too many triangles (%zu)", n);
    for (size_t i = 0; i < n; i++) {
        size_t f = subset ? subset[i] : i;
        if (f >= face_count)
            return srm_fail(err, SRM_ERR_INVALID, "2D BVH: face %zu out of range (%zu faces)", f,
                            face_count);
        for (int k = 0; k < 3; k++) {
            uint32_t v = triangles[3 * f + k];
            if (v >= vertex_count)
                return srm_fail(err, SRM_ERR_INVALID,
                                "2D BVH: face %zu uses vertex %u out of range (%zu vertices)", f, v,
                                vertex_count);
            if (!isfinite(uv[2 * (size_t)v]) || !isfinite(uv[2 * (size_t)v + 1]))
                return srm_fail(err, SRM_ERR_INVALID,
                                "2D BVH: vertex %u has a non-finite coordinate", v);
        }
    }
    return SRM_OK;
}

srm_status srm_bvh2_build(srm_bvh2 *bvh, const double *uv, size_t vertex_count,
                          const uint32_t *triangles, size_t face_count, const uint32_t *subset,
                          size_t subset_count, srm_error *err)
{
    memset(bvh, 0, sizeof *bvh);
    size_t n = subset ? subset_count : face_count;
    srm_status st = check_faces2(uv, triangles, face_count, vertex_count, subset, n, err);
    if (st != SRM_OK) return st;
    double *box = srm_alloc_array(n, 4 * sizeof(double));
    uint32_t *order = srm_alloc_array(n, sizeof(uint32_t));
    srm_bvh_node3 *nodes3 = NULL;
    uint32_t node_count = 0;
    bvh->face = srm_alloc_array(n, sizeof(uint32_t));
    bvh->corners = srm_alloc_array(n, 6 * sizeof(double));
    if (!box || !order || !bvh->face || !bvh->corners) goto nomem;
    for (size_t i = 0; i < n; i++) {
        size_t f = subset ? subset[i] : i;
        const double *a = uv + 2 * (size_t)triangles[3 * f],
                     *b = uv + 2 * (size_t)triangles[3 * f + 1],
                     *c = uv + 2 * (size_t)triangles[3 * f + 2];
        for (int k = 0; k < 2; k++) {
            box[4 * i + k] = fmin(a[k], fmin(b[k], c[k]));
            box[4 * i + 2 + k] = fmax(a[k], fmax(b[k], c[k]));
        }
        bvh->max_extent = fmax(bvh->max_extent, extent2(a, b, c));
    }
    if (srm_bvh_build_nodes(2, (uint32_t)n, box, order, &nodes3, &node_count) != SRM_OK) goto nomem;
    bvh->nodes = srm_alloc_array(node_count, sizeof(srm_bvh_node2));
    if (!bvh->nodes) goto nomem;
    for (uint32_t i = 0; i < node_count; i++) {
        srm_bvh_node2 *d = &bvh->nodes[i];
        const srm_bvh_node3 *s = &nodes3[i];
        d->lo[0] = s->lo[0];
        d->lo[1] = s->lo[1];
        d->hi[0] = s->hi[0];
        d->hi[1] = s->hi[1];
        d->start = s->start;
        d->count = s->count;
    }
    bvh->node_count = node_count;
    for (size_t s = 0; s < n; s++) {
        size_t f = subset ? subset[order[s]] : order[s];
        bvh->face[s] = (uint32_t)f;
        for (int j = 0; j < 3; j++)
            memcpy(bvh->corners + 6 * s + 2 * j, uv + 2 * (size_t)triangles[3 * f + j],
                   2 * sizeof(double));
    }
    bvh->tri_count = (uint32_t)n;
    srm_free(box);
    srm_free(order);
    srm_free(nodes3);
    return SRM_OK;
nomem:
    srm_free(box);
    srm_free(order);
    srm_free(nodes3);
    srm_bvh2_free(bvh);
    return srm_fail(err, SRM_ERR_NOMEM, "2D BVH: out of memory for %zu triangles", n);
}

static bool box_contains2(const srm_bvh_node2 *nd, const double q[2], double pad)
{
    return q[0] >= nd->lo[0] - pad && q[0] <= nd->hi[0] + pad && q[1] >= nd->lo[1] - pad &&
           q[1] <= nd->hi[1] + pad;
}

bool srm_bvh2_locate(const srm_bvh2 *bvh, const double q[2], double tol, srm_bvh2_hit *hit)
{
    hit->face = SRM_NONE;
    hit->dist2 = 0;
    if (bvh->node_count == 0) return false;
    if (!(tol >= 0)) tol = 0;
    /* A point with a coordinate >= -tol lies within tol * (height) <= tol * extent of its
     * triangle, so boxes padded that much cannot miss it. */
    double pad = tol * bvh->max_extent;
    double best = -INFINITY; /* smallest coordinate of the best candidate */
    uint32_t best_slot = SRM_NONE;
    uint32_t stack[BVH2_STACK];
    int top = 0;
    if (box_contains2(&bvh->nodes[0], q, pad)) stack[top++] = 0;
    while (top > 0) {
        const srm_bvh_node2 *nd = &bvh->nodes[stack[--top]];
        if (!nd->count) {
            /* Visit the first child first: push it last. */
            if (box_contains2(&bvh->nodes[nd->start], q, pad)) stack[top++] = nd->start;
            uint32_t first = (uint32_t)(nd - bvh->nodes) + 1;
            if (box_contains2(&bvh->nodes[first], q, pad)) stack[top++] = first;
            continue;
        }
        for (uint32_t s = nd->start; s < nd->start + nd->count; s++) {
            const double *c = bvh->corners + 6 * (size_t)s;
            double w[3];
            if (!bary2(q, c, c + 2, c + 4, w)) continue;
            double m = fmin(w[0], fmin(w[1], w[2]));
            if (m >= -tol && m > best) {
                best = m;
                best_slot = s;
                memcpy(hit->bary, w, sizeof w);
                if (m >= 0) goto found;
            }
        }
    }
    if (best_slot == SRM_NONE) return false;
found:
    hit->face = bvh->face[best_slot];
    return true;
}

static double box_dist2_2(const srm_bvh_node2 *nd, const double p[2])
{
    double d2 = 0;
    for (int k = 0; k < 2; k++) {
        double d = nd->lo[k] - p[k];
        if (d < 0) d = p[k] - nd->hi[k];
        if (d > 0) d2 += d * d;
    }
    return d2;
}

bool srm_bvh2_nearest(const srm_bvh2 *bvh, const double q[2], srm_bvh2_hit *hit)
{
    hit->face = SRM_NONE;
    hit->dist2 = INFINITY;
    if (bvh->node_count == 0) return false;
    double best = INFINITY;
    uint32_t best_slot = SRM_NONE;
    struct {
        uint32_t node;
        double dist2;
    } stack[BVH2_STACK];
    int top = 0;
    stack[top].node = 0;
    stack[top++].dist2 = box_dist2_2(&bvh->nodes[0], q);
    while (top > 0) {
        top--;
        if (!(stack[top].dist2 < best) && best_slot != SRM_NONE) continue;
        uint32_t node = stack[top].node;
        for (;;) {
            const srm_bvh_node2 *nd = &bvh->nodes[node];
            if (nd->count) {
                for (uint32_t s = nd->start; s < nd->start + nd->count; s++) {
                    const double *c = bvh->corners + 6 * (size_t)s;
                    double cp[2], w[3];
                    double d2 = srm_closest_point_triangle2(q, c, c + 2, c + 4, cp, w);
                    if (d2 < best || best_slot == SRM_NONE) {
                        best = d2;
                        best_slot = s;
                        memcpy(hit->bary, w, sizeof w);
                    }
                }
                break;
            }
            uint32_t near = node + 1, far = nd->start;
            double dn = box_dist2_2(&bvh->nodes[near], q), df = box_dist2_2(&bvh->nodes[far], q);
            if (df < dn) {
                uint32_t t = near;
                near = far;
                far = t;
                double td = dn;
                dn = df;
                df = td;
            }
            if (df < best) {
                stack[top].node = far;
                stack[top++].dist2 = df;
            }
            if (!(dn < best)) break;
            node = near;
        }
    }
    hit->face = bvh->face[best_slot];
    hit->dist2 = best;
    return true;
}

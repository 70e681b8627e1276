/* Bounding-volume hierarchy: the shared builder (binned surface-area heuristic over item
 * centroids, Wald 2007 "On fast construction of SAH-based bounding volume hierarchies"), exact
 * closest points on triangles (Voronoi-region walk, Ericson, "Real-Time Collision Detection"
 * §5.1.5, guarded against degenerate triangles), and the 3D closest-point tree with
 * nearest-child-first traversal and box-distance pruning. The 2D tree is in bvh2.c. */
#include "bvh.h"

#include <math.h>
#include <string.h>

enum {
    BVH_BINS = 16,
    BVH_LEAF_MIN = 2,   /* never split fewer items (leaves hold at most this many) */
    BVH_SAH_DEPTH = 48, /* below this depth, object-median splits bound the depth by log2 n */
    BVH_SAH_MIN = 64,   /* smaller ranges too: there clearing and sweeping the 16 bins per axis
                         * cost more than the items, and the split quality hardly matters
                         * (chart images of the horse: tree building 0.136 -> 0.10 s, the same
                         * triangles found) */
    BVH_STACK = 128     /* > BVH_SAH_DEPTH + 32: enough for any tree we build */
};

/* ---------------------------------------------------------------------------------------- */
/* Builder                                                                                  */
/* ---------------------------------------------------------------------------------------- */

typedef struct builder {
    int dim;
    const double *box; /* 2*dim per item */
    double *cen;       /* dim per item */
    uint32_t *order;
    srm_bvh_node3 *nodes;
    uint32_t node_count;
} builder;

/* Half the surface area of a box (3D) or half its perimeter (2D): the SAH's cost measure. */
static double box_measure(int dim, const double *lo, const double *hi)
{
    double e[3] = {0, 0, 0};
    for (int k = 0; k < dim; k++)
        e[k] = hi[k] > lo[k] ? hi[k] - lo[k] : 0;
    if (dim == 2) return e[0] + e[1];
    return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
}

static void box_empty(double *lo, double *hi)
{
    for (int k = 0; k < 3; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
}

static void box_grow(int dim, double *lo, double *hi, const double *ilo, const double *ihi)
{
    for (int k = 0; k < dim; k++) {
        if (ilo[k] < lo[k]) lo[k] = ilo[k];
        if (ihi[k] > hi[k]) hi[k] = ihi[k];
    }
}

static const double *item_lo(const builder *b, uint32_t item)
{
    return b->box + (size_t)2 * b->dim * item;
}

static const double *item_hi(const builder *b, uint32_t item)
{
    return b->box + (size_t)2 * b->dim * item + b->dim;
}

static double item_cen(const builder *b, uint32_t item, int axis)
{
    return b->cen[(size_t)b->dim * item + axis];
}

/* Reorders order[start, start+count) so that the item at position start + count/2 has the
 * median centroid along axis, smaller ones before it, larger ones after it (quickselect). */
static void select_median(builder *b, uint32_t start, uint32_t count, int axis)
{
    uint32_t *o = b->order;
    size_t lo = start, hi = (size_t)start + count - 1, k = start + count / 2;
    while (lo < hi) {
        double x = item_cen(b, o[lo], axis), y = item_cen(b, o[(lo + hi) / 2], axis),
               z = item_cen(b, o[hi], axis);
        double pivot = x < y ? (y < z ? y : (x < z ? z : x)) : (x < z ? x : (y < z ? z : y));
        size_t i = lo, j = hi;
        while (i <= j) {
            while (item_cen(b, o[i], axis) < pivot)
                i++;
            while (item_cen(b, o[j], axis) > pivot)
                j--;
            if (i <= j) {
                uint32_t t = o[i];
                o[i] = o[j];
                o[j] = t;
                i++;
                if (j == 0) break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
}

typedef struct split {
    int axis; /* -1: no useful SAH split */
    int bin;  /* items in bins <= bin go left */
    double cost;
    double cmin, scale; /* bin mapping along the axis */
} split;

static int bin_of(double c, double cmin, double scale)
{
    int k = (int)((c - cmin) * scale);
    return k < 0 ? 0 : (k >= BVH_BINS ? BVH_BINS - 1 : k);
}

/* Bins of every axis filled in one pass over the range (the items' boxes are read once);
 * DIM is a constant where it is inlined, so the box loops unroll. */
typedef struct bins {
    uint32_t n[3][BVH_BINS];
    double lo[3][BVH_BINS][3], hi[3][BVH_BINS][3];
    double scale[3];
} bins;

static inline void fill_bins(const builder *b, uint32_t start, uint32_t count, const double *clo,
                             const bool *usable, bins *bn, const int DIM)
{
    for (uint32_t i = start; i < start + count; i++) {
        const uint32_t it = b->order[i];
        const double *ilo = item_lo(b, it), *ihi = item_hi(b, it), *c = b->cen + (size_t)DIM * it;
        for (int axis = 0; axis < DIM; axis++) {
            if (!usable[axis]) continue;
            const int k = bin_of(c[axis], clo[axis], bn->scale[axis]);
            bn->n[axis][k]++;
            box_grow(DIM, bn->lo[axis][k], bn->hi[axis][k], ilo, ihi);
        }
    }
}

/* The cheapest split over the bins of one axis, improving *best. */
static void sweep_axis(const builder *b, const bins *bn, uint32_t count, int axis, double cmin,
                       split *best)
{
    double right_cost[BVH_BINS];
    double rlo[3], rhi[3];
    box_empty(rlo, rhi);
    uint32_t rn = 0;
    for (int i = BVH_BINS - 1; i > 0; i--) {
        rn += bn->n[axis][i];
        if (bn->n[axis][i]) box_grow(b->dim, rlo, rhi, bn->lo[axis][i], bn->hi[axis][i]);
        right_cost[i] = rn ? rn * box_measure(b->dim, rlo, rhi) : 0;
    }
    double llo[3], lhi[3];
    box_empty(llo, lhi);
    uint32_t ln = 0;
    for (int i = 0; i < BVH_BINS - 1; i++) {
        ln += bn->n[axis][i];
        if (bn->n[axis][i]) box_grow(b->dim, llo, lhi, bn->lo[axis][i], bn->hi[axis][i]);
        if (ln == 0 || ln == count) continue;
        double cost = ln * box_measure(b->dim, llo, lhi) + right_cost[i + 1];
        if (cost < best->cost) *best = (split){axis, i, cost, cmin, bn->scale[axis]};
    }
}

/* Best binned-SAH split of the range over every axis, improving *best. */
static void sah_split(const builder *b, uint32_t start, uint32_t count, const double *clo,
                      const double *chi, split *best)
{
    bins bn;
    bool usable[3] = {false, false, false};
    for (int axis = 0; axis < b->dim; axis++) {
        usable[axis] = chi[axis] > clo[axis];
        bn.scale[axis] = usable[axis] ? BVH_BINS / (chi[axis] - clo[axis]) * (1 - 1e-12) : 0.0;
        for (int i = 0; i < BVH_BINS; i++) {
            bn.n[axis][i] = 0;
            box_empty(bn.lo[axis][i], bn.hi[axis][i]);
        }
    }
    if (b->dim == 3)
        fill_bins(b, start, count, clo, usable, &bn, 3);
    else
        fill_bins(b, start, count, clo, usable, &bn, 2);
    for (int axis = 0; axis < b->dim; axis++)
        if (usable[axis]) sweep_axis(b, &bn, count, axis, clo[axis], best);
}

/* Moves the items of bins <= s->bin to the front; returns the first index of the right side. */
static uint32_t partition_bins(builder *b, uint32_t start, uint32_t count, const split *s)
{
    uint32_t i = start, j = start + count;
    while (i < j) {
        if (bin_of(item_cen(b, b->order[i], s->axis), s->cmin, s->scale) <= s->bin) {
            i++;
        } else {
            j--;
            uint32_t t = b->order[i];
            b->order[i] = b->order[j];
            b->order[j] = t;
        }
    }
    return i;
}

static uint32_t build_range(builder *b, uint32_t start, uint32_t count, int depth)
{
    uint32_t idx = b->node_count++;
    srm_bvh_node3 *node = &b->nodes[idx];
    double clo[3], chi[3];
    box_empty(node->lo, node->hi);
    box_empty(clo, chi);
    for (uint32_t i = start; i < start + count; i++) {
        uint32_t it = b->order[i];
        box_grow(b->dim, node->lo, node->hi, item_lo(b, it), item_hi(b, it));
        const double *c = b->cen + (size_t)b->dim * it;
        box_grow(b->dim, clo, chi, c, c);
    }
    for (int k = b->dim; k < 3; k++)
        node->lo[k] = node->hi[k] = 0;
    node->start = start;
    node->count = count;
    if (count <= BVH_LEAF_MIN) return idx;

    uint32_t mid = start;
    if (depth < BVH_SAH_DEPTH && count >= BVH_SAH_MIN) {
        split s = {-1, 0, INFINITY, 0, 0};
        sah_split(b, start, count, clo, chi, &s);
        if (s.axis >= 0) mid = partition_bins(b, start, count, &s);
    }
    if (mid == start || mid == start + count) {
        /* No usable SAH split (coincident centroids, deep, or small): halve by the object median
         * along the widest centroid axis. */
        int axis = 0;
        for (int k = 1; k < b->dim; k++)
            if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
        select_median(b, start, count, axis);
        mid = start + count / 2;
    }
    build_range(b, start, mid - start, depth + 1);
    uint32_t right = build_range(b, mid, start + count - mid, depth + 1);
    node = &b->nodes[idx];
    node->start = right;
    node->count = 0;
    return idx;
}

srm_status srm_bvh_build_nodes(int dim, uint32_t n, const double *box, uint32_t *order,
                               srm_bvh_node3 **nodes, uint32_t *node_count)
{
    *nodes = NULL;
    *node_count = 0;
    if (n == 0) return SRM_OK;
    builder b = {dim, box, NULL, order, NULL, 0};
    b.cen = srm_alloc_array(n, (size_t)dim * sizeof(double));
    b.nodes = srm_alloc_array((size_t)2 * n - 1, sizeof(srm_bvh_node3));
    if (!b.cen || !b.nodes) {
        srm_free(b.cen);
        srm_free(b.nodes);
        return SRM_ERR_NOMEM;
    }
    for (uint32_t i = 0; i < n; i++) {
        order[i] = i;
        for (int k = 0; k < dim; k++)
            b.cen[(size_t)dim * i + k] = 0.5 * (item_lo(&b, i)[k] + item_hi(&b, i)[k]);
    }
    build_range(&b, 0, n, 0);
    srm_free(b.cen);
    srm_bvh_node3 *shrunk = srm_realloc_array(b.nodes, b.node_count, sizeof(srm_bvh_node3));
    *nodes = shrunk ? shrunk : b.nodes;
    *node_count = b.node_count;
    return SRM_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Closest point on a triangle                                                              */
/* ---------------------------------------------------------------------------------------- */

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void sub3(double *r, const double *a, const double *b)
{
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}

/* a + s (b - a) + t (c - a), with the barycentric coordinates (1 - s - t, s, t). */
static double finish3(const double p[3], const double a[3], const double b[3], const double c[3],
                      double s, double t, double closest[3], double bary[3])
{
    bary[0] = 1 - s - t;
    bary[1] = s;
    bary[2] = t;
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        closest[k] = bary[0] * a[k] + s * b[k] + t * c[k]; /* exact at the corners */
        double d = p[k] - closest[k];
        d2 += d * d;
    }
    return d2;
}

/* Parameter in [0, 1] of the closest point of segment a + t (b - a) to p. */
static double segment_param3(const double p[3], const double a[3], const double b[3])
{
    double ab[3], ap[3];
    sub3(ab, b, a);
    sub3(ap, p, a);
    double len2 = dot3(ab, ab), t = dot3(ap, ab);
    if (!(len2 > 0) || t <= 0) return 0;
    return t >= len2 ? 1 : t / len2;
}

/* A degenerate triangle is the union of its three edges. */
double srm_closest_on_edges3(const double p[3], const double a[3], const double b[3],
                                const double c[3], double closest[3], double bary[3])
{
    double q[3], w[3];
    double t = segment_param3(p, a, b);
    double best = finish3(p, a, b, c, t, 0, closest, bary);
    t = segment_param3(p, b, c);
    double d2 = finish3(p, a, b, c, 1 - t, t, q, w);
    if (d2 < best) {
        best = d2;
        memcpy(closest, q, sizeof q);
        memcpy(bary, w, sizeof w);
    }
    t = segment_param3(p, c, a);
    d2 = finish3(p, a, b, c, 0, 1 - t, q, w);
    if (d2 < best) {
        best = d2;
        memcpy(closest, q, sizeof q);
        memcpy(bary, w, sizeof w);
    }
    return best;
}

double srm_closest_point_triangle3(const double p[3], const double a[3], const double b[3],
                                   const double c[3], double closest[3], double bary[3])
{
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    sub3(ab, b, a);
    sub3(ac, c, a);
    double ab2 = dot3(ab, ab), ac2 = dot3(ac, ac), abac = dot3(ab, ac);
    double n2 = ab2 * ac2 - abac * abac; /* |ab x ac|^2 */
    if (!(n2 > 1e-24 * ab2 * ac2)) return srm_closest_on_edges3(p, a, b, c, closest, bary);

    sub3(ap, p, a);
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    if (d1 <= 0 && d2 <= 0) return finish3(p, a, b, c, 0, 0, closest, bary);
    sub3(bp, p, b);
    double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    if (d3 >= 0 && d4 <= d3) return finish3(p, a, b, c, 1, 0, closest, bary);
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        double s = d1 - d3 > 0 ? d1 / (d1 - d3) : 0;
        return finish3(p, a, b, c, s, 0, closest, bary);
    }
    sub3(cp, p, c);
    double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    if (d6 >= 0 && d5 <= d6) return finish3(p, a, b, c, 0, 1, closest, bary);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        double t = d2 - d6 > 0 ? d2 / (d2 - d6) : 0;
        return finish3(p, a, b, c, 0, t, closest, bary);
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        double den = (d4 - d3) + (d5 - d6);
        double t = den > 0 ? (d4 - d3) / den : 0;
        return finish3(p, a, b, c, 1 - t, t, closest, bary);
    }
    double den = va + vb + vc;
    if (!(den > 0)) return srm_closest_on_edges3(p, a, b, c, closest, bary);
    return finish3(p, a, b, c, vb / den, vc / den, closest, bary);
}

/* ---------------------------------------------------------------------------------------- */
/* 3D tree                                                                                  */
/* ---------------------------------------------------------------------------------------- */

static srm_status check_faces(const uint32_t *triangles, size_t face_count, size_t vertex_count,
                              const uint32_t *subset, size_t n, srm_error *err)
{
    if (n > UINT32_MAX / 2)
        return srm_fail(err, SRM_ERR_INVALID, "BVH: too many triangles (%zu)", n);
    for (size_t i = 0; i < n; i++) {
        size_t f = subset ? subset[i] : i;
        if (f >= face_count)
            return srm_fail(err, SRM_ERR_INVALID, "BVH: face %zu out of range (%zu faces)", f,
                            face_count);
        for (int k = 0; k < 3; k++)
            if (triangles[3 * f + k] >= vertex_count)
                return srm_fail(err, SRM_ERR_INVALID,
                                "BVH: face %zu uses vertex %u out of range (%zu vertices)", f,
                                triangles[3 * f + k], vertex_count);
    }
    return SRM_OK;
}

void srm_bvh3_free(srm_bvh3 *bvh)
{
    if (!bvh) return;
    srm_free(bvh->nodes);
    srm_free(bvh->face);
    srm_free(bvh->corners);
    memset(bvh, 0, sizeof *bvh);
}

srm_status srm_bvh3_build(srm_bvh3 *bvh, const double *positions, size_t vertex_count,
                          const uint32_t *triangles, size_t face_count, const uint32_t *subset,
                          size_t subset_count, srm_error *err)
{
    memset(bvh, 0, sizeof *bvh);
    size_t n = subset ? subset_count : face_count;
    srm_status st = check_faces(triangles, face_count, vertex_count, subset, n, err);
    if (st != SRM_OK) return st;
    double *box = srm_alloc_array(n, 6 * sizeof(double));
    uint32_t *order = srm_alloc_array(n, sizeof(uint32_t));
    bvh->face = srm_alloc_array(n, sizeof(uint32_t));
    bvh->corners = srm_alloc_array(n, 9 * sizeof(double));
    if (!box || !order || !bvh->face || !bvh->corners) {
        st = srm_fail(err, SRM_ERR_NOMEM, "BVH: out of memory for %zu triangles", n);
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        size_t f = subset ? subset[i] : i;
        double *lo = box + 6 * i, *hi = lo + 3;
        box_empty(lo, hi);
        for (int j = 0; j < 3; j++) {
            const double *x = positions + 3 * (size_t)triangles[3 * f + j];
            if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2])) {
                st = srm_fail(err, SRM_ERR_INVALID, "BVH: vertex %u has a non-finite coordinate",
                              triangles[3 * f + j]);
                goto done;
            }
            box_grow(3, lo, hi, x, x);
        }
    }
    st = srm_bvh_build_nodes(3, (uint32_t)n, box, order, &bvh->nodes, &bvh->node_count);
    if (st != SRM_OK) {
        st = srm_fail(err, st, "BVH: out of memory for %zu triangles", n);
        goto done;
    }
    for (size_t s = 0; s < n; s++) {
        size_t f = subset ? subset[order[s]] : order[s];
        bvh->face[s] = (uint32_t)f;
        for (int j = 0; j < 3; j++)
            memcpy(bvh->corners + 9 * s + 3 * j, positions + 3 * (size_t)triangles[3 * f + j],
                   3 * sizeof(double));
    }
    bvh->tri_count = (uint32_t)n;
done:
    srm_free(box);
    srm_free(order);
    if (st != SRM_OK) srm_bvh3_free(bvh);
    return st;
}

static double box_dist2_3(const srm_bvh_node3 *nd, const double p[3])
{
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        double d = nd->lo[k] - p[k];
        if (d < 0) d = p[k] - nd->hi[k];
        if (d > 0) d2 += d * d;
    }
    return d2;
}

typedef struct stack_entry {
    uint32_t node;
    double dist2;
} stack_entry;

bool srm_bvh3_closest(const srm_bvh3 *bvh, const double p[3], double max_dist2, srm_bvh3_hit *hit)
{
    hit->face = SRM_NONE;
    hit->dist2 = max_dist2;
    if (bvh->node_count == 0) return false;
    double best = max_dist2;
    uint32_t best_slot = SRM_NONE;
    stack_entry stack[BVH_STACK];
    int top = 0;
    uint32_t node = 0;
    if (!(box_dist2_3(&bvh->nodes[0], p) < best)) return false;
    for (;;) {
        const srm_bvh_node3 *nd = &bvh->nodes[node];
        if (nd->count) {
            for (uint32_t s = nd->start; s < nd->start + nd->count; s++) {
                const double *c = bvh->corners + 9 * (size_t)s;
                double q[3], w[3];
                double d2 = srm_closest_point_triangle3(p, c, c + 3, c + 6, q, w);
                if (d2 < best) {
                    best = d2;
                    best_slot = s;
                    memcpy(hit->point, q, sizeof q);
                    memcpy(hit->bary, w, sizeof w);
                }
            }
        } else {
            uint32_t near = node + 1, far = nd->start;
            double dn = box_dist2_3(&bvh->nodes[near], p), df = box_dist2_3(&bvh->nodes[far], p);
            if (df < dn) {
                uint32_t t = near;
                near = far;
                far = t;
                double td = dn;
                dn = df;
                df = td;
            }
            if (df < best) stack[top++] = (stack_entry){far, df};
            if (dn < best) {
                node = near;
                continue;
            }
        }
        for (;;) {
            if (top == 0) goto finished;
            stack_entry e = stack[--top];
            if (e.dist2 < best) {
                node = e.node;
                break;
            }
        }
    }
finished:
    if (best_slot == SRM_NONE) return false;
    hit->face = bvh->face[best_slot];
    hit->dist2 = best;
    return true;
}

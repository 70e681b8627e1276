/* Half-edge construction in O(n): outgoing half-edges are bucketed per source vertex (counting
 * sort), and each half-edge a→b finds its twin b→a in b's bucket. A directed edge used twice
 * means a non-manifold edge or an orientation flip; a vertex whose faces form more than one fan
 * is pinched. Both are reported, never repaired here (that is validation's job). */
#include "topo.h"

#include <math.h>
#include <string.h>

void srm_topo_free(srm_topo *topo)
{
    if (!topo) return;
    srm_free(topo->twin);
    srm_free(topo->out);
    srm_free(topo->edge_of);
    srm_free(topo->edge_he);
    memset(topo, 0, sizeof *topo);
}

/* CSR of outgoing half-edges per vertex. */
static srm_status bucket_outgoing(const uint32_t *tri, uint32_t nh, uint32_t nv, uint32_t **start,
                                  uint32_t **list)
{
    uint32_t *s = srm_calloc((size_t)nv + 1, sizeof *s);
    uint32_t *l = srm_alloc_array(nh, sizeof *l);
    if (!s || !l) {
        srm_free(s);
        srm_free(l);
        return SRM_ERR_NOMEM;
    }
    for (uint32_t h = 0; h < nh; h++) s[tri[h] + 1]++;
    for (uint32_t v = 0; v < nv; v++) s[v + 1] += s[v];
    for (uint32_t h = 0; h < nh; h++) l[s[tri[h]]++] = h;
    for (uint32_t v = nv; v > 0; v--) s[v] = s[v - 1];
    s[0] = 0;
    *start = s;
    *list = l;
    return SRM_OK;
}

static srm_status check_faces(const uint32_t *tri, uint32_t nf, uint32_t nv, srm_error *err)
{
    for (uint32_t f = 0; f < nf; f++) {
        const uint32_t *t = tri + 3 * (size_t)f;
        for (int k = 0; k < 3; k++)
            if (t[k] >= nv)
                return srm_fail(err, SRM_ERR_INVALID, "face %u refers to vertex %u, but there are only %u vertices", f, t[k], nv);
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
            return srm_fail(err, SRM_ERR_TOPOLOGY, "face %u (%u %u %u) repeats a vertex", f, t[0], t[1], t[2]);
    }
    return SRM_OK;
}

static srm_status link_twins(srm_topo *t, const uint32_t *start, const uint32_t *list, srm_error *err)
{
    const uint32_t nh = 3 * t->face_count;
    for (uint32_t h = 0; h < nh; h++) {
        uint32_t a = t->tri[h], b = t->tri[srm_he_next(h)];
        uint32_t same = 0, twin = SRM_NONE, twins = 0, other = SRM_NONE;
        for (uint32_t i = start[a]; i < start[a + 1]; i++)
            if (t->tri[srm_he_next(list[i])] == b) {
                same++;
                if (list[i] != h) other = list[i];
            }
        for (uint32_t i = start[b]; i < start[b + 1]; i++)
            if (t->tri[srm_he_next(list[i])] == a) {
                twin = list[i];
                twins++;
            }
        if (same + twins > 2)
            return srm_fail(err, SRM_ERR_TOPOLOGY, "edge (%u, %u) is shared by %u faces (non-manifold edge)", a, b, same + twins);
        if (same > 1)
            return srm_fail(err, SRM_ERR_TOPOLOGY, "edge (%u, %u) is used in the same direction by faces %u and %u (inconsistent orientation)", a, b, h / 3, other / 3);
        t->twin[h] = twin;
    }
    return SRM_OK;
}

/* Picks out[v] (the boundary half-edge if any) and checks that each vertex has one fan. */
static srm_status pick_outgoing(srm_topo *t, const uint32_t *start, const uint32_t *list, srm_error *err)
{
    for (uint32_t v = 0; v < t->vertex_count; v++) {
        uint32_t deg = start[v + 1] - start[v];
        t->out[v] = SRM_NONE;
        if (deg == 0) continue;
        uint32_t h0 = list[start[v]], boundary = 0;
        for (uint32_t i = start[v]; i < start[v + 1]; i++)
            if (t->twin[list[i]] == SRM_NONE) {
                if (!boundary) h0 = list[i];
                boundary++;
            }
        t->out[v] = h0;
        uint32_t n = 0;
        for (uint32_t h = h0; h != SRM_NONE && n <= deg; h = srm_topo_ccw(t, h)) {
            n++;
            if (!boundary && srm_topo_ccw(t, h) == h0) break;
        }
        if (n != deg || boundary > 1)
            return srm_fail(err, SRM_ERR_TOPOLOGY, "vertex %u is pinched: its %u faces form more than one fan (non-manifold vertex)", v, deg);
    }
    return SRM_OK;
}

static void number_edges(srm_topo *t)
{
    const uint32_t nh = 3 * t->face_count;
    uint32_t ne = 0;
    for (uint32_t h = 0; h < nh; h++) {
        uint32_t o = t->twin[h];
        if (o == SRM_NONE || o > h) {
            t->edge_of[h] = ne;
            t->edge_he[ne++] = h;
        } else {
            t->edge_of[h] = t->edge_of[o];
        }
    }
    for (uint32_t h = 0; h < nh; h++) /* keep the twin-less half-edge for boundary edges */
        if (t->twin[h] == SRM_NONE) t->edge_he[t->edge_of[h]] = h;
    t->edge_count = ne;
}

srm_status srm_topo_build(srm_topo *t, const uint32_t *tri, size_t face_count, size_t vertex_count,
                          srm_error *err)
{
    memset(t, 0, sizeof *t);
    if (face_count > UINT32_MAX / 3 || vertex_count >= UINT32_MAX)
        return srm_fail(err, SRM_ERR_INVALID, "mesh too large (%zu faces, %zu vertices)", face_count, vertex_count);
    t->vertex_count = (uint32_t)vertex_count;
    t->face_count = (uint32_t)face_count;
    t->tri = tri;
    srm_status st = check_faces(tri, t->face_count, t->vertex_count, err);
    if (st != SRM_OK) return st;
    const uint32_t nh = 3 * t->face_count;
    uint32_t *start = NULL, *list = NULL;
    t->twin = srm_alloc_array(nh, sizeof *t->twin);
    t->out = srm_alloc_array(vertex_count, sizeof *t->out);
    t->edge_of = srm_alloc_array(nh, sizeof *t->edge_of);
    t->edge_he = srm_alloc_array(nh, sizeof *t->edge_he);
    if (!t->twin || !t->out || !t->edge_of || !t->edge_he ||
        bucket_outgoing(tri, nh, t->vertex_count, &start, &list) != SRM_OK) {
        st = srm_fail(err, SRM_ERR_NOMEM, "out of memory building the half-edge structure");
        goto done;
    }
    st = link_twins(t, start, list, err);
    if (st == SRM_OK) st = pick_outgoing(t, start, list, err);
    if (st == SRM_OK) number_edges(t);
done:
    srm_free(start);
    srm_free(list);
    if (st != SRM_OK) srm_topo_free(t);
    return st;
}

uint32_t srm_topo_face_degree(const srm_topo *t, uint32_t v)
{
    uint32_t h0 = t->out[v], n = 0;
    if (h0 == SRM_NONE) return 0;
    for (uint32_t h = h0; h != SRM_NONE; h = srm_topo_ccw(t, h)) {
        n++;
        if (srm_topo_ccw(t, h) == h0) break;
    }
    return n;
}

uint32_t srm_topo_valence(const srm_topo *t, uint32_t v)
{
    uint32_t d = srm_topo_face_degree(t, v);
    return d + (srm_topo_is_boundary_vertex(t, v) ? 1 : 0);
}

uint32_t srm_topo_ring(const srm_topo *t, uint32_t v, uint32_t *ring, uint32_t cap)
{
    uint32_t h0 = t->out[v], n = 0, last = SRM_NONE;
    if (h0 == SRM_NONE) return 0;
    for (uint32_t h = h0; h != SRM_NONE; h = srm_topo_ccw(t, h)) {
        if (n < cap) ring[n] = srm_he_dst(t, h);
        n++;
        last = h;
        if (srm_topo_ccw(t, h) == h0) return n;
    }
    /* boundary fan: the last face's third vertex closes the ring */
    if (n < cap) ring[n] = srm_he_src(t, srm_he_prev(last));
    return n + 1;
}

srm_status srm_topo_boundary_loops(const srm_topo *t, uint32_t **loop_start, uint32_t **he,
                                   uint32_t *loop_count)
{
    const uint32_t nh = 3 * t->face_count;
    uint32_t nb = 0;
    for (uint32_t h = 0; h < nh; h++) nb += t->twin[h] == SRM_NONE;
    /* the per-half-edge flags only where there is a boundary to walk (chartification asks
     * every round, mostly of closed meshes) */
    uint8_t *seen = nb ? srm_calloc(nh, 1) : NULL;
    uint32_t *list = srm_alloc_array(nb ? nb : 1, sizeof *list);
    uint32_t *starts = srm_alloc_array((size_t)nb + 1, sizeof *starts);
    if ((nb && !seen) || !list || !starts) {
        srm_free(seen);
        srm_free(list);
        srm_free(starts);
        return SRM_ERR_NOMEM;
    }
    uint32_t n = 0, loops = 0;
    for (uint32_t h = 0; h < nh && nb; h++) {
        if (t->twin[h] != SRM_NONE || seen[h]) continue;
        starts[loops++] = n;
        /* the next boundary half-edge starts at dst(h): it is out[dst(h)] */
        for (uint32_t g = h; !seen[g]; g = t->out[srm_he_dst(t, g)]) {
            seen[g] = 1;
            list[n++] = g;
        }
    }
    starts[loops] = n;
    srm_free(seen);
    *loop_start = starts;
    *he = list;
    *loop_count = loops;
    return SRM_OK;
}

srm_status srm_topo_face_components(const srm_topo *t, uint32_t **label_out, uint32_t *count)
{
    const uint32_t nf = t->face_count;
    uint32_t *label = srm_alloc_array(nf, sizeof *label);
    uint32_t *stack = srm_alloc_array(nf, sizeof *stack);
    if (!label || !stack) {
        srm_free(label);
        srm_free(stack);
        return SRM_ERR_NOMEM;
    }
    for (uint32_t f = 0; f < nf; f++) label[f] = SRM_NONE;
    uint32_t c = 0;
    for (uint32_t f0 = 0; f0 < nf; f0++) {
        if (label[f0] != SRM_NONE) continue;
        uint32_t top = 0;
        stack[top++] = f0;
        label[f0] = c;
        while (top) {
            uint32_t f = stack[--top];
            for (int k = 0; k < 3; k++) {
                uint32_t o = t->twin[3 * f + k];
                if (o != SRM_NONE && label[o / 3] == SRM_NONE) {
                    label[o / 3] = c;
                    stack[top++] = o / 3;
                }
            }
        }
        c++;
    }
    srm_free(stack);
    *label_out = label;
    *count = c;
    return SRM_OK;
}

double srm_topo_angle_sum(const srm_topo *t, const double *x, uint32_t v)
{
    double sum = 0.0;
    const uint32_t first = t->out[v];
    for (uint32_t h = first; h != SRM_NONE;) {
        const double *o = x + 3 * (size_t)v, *a = x + 3 * (size_t)srm_he_dst(t, h),
                     *b = x + 3 * (size_t)t->tri[srm_he_prev(h)];
        double u[3] = {a[0] - o[0], a[1] - o[1], a[2] - o[2]}, w[3] = {b[0] - o[0], b[1] - o[1], b[2] - o[2]};
        double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        sum += atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
        h = srm_topo_ccw(t, h);
        if (h == first) break;
    }
    return sum;
}

double srm_topo_boundary_turn(const srm_topo *t, const double *x, uint32_t v)
{
    if (!srm_topo_is_boundary_vertex(t, v)) return 0.0;
    return 3.14159265358979323846 - srm_topo_angle_sum(t, x, v);
}

double srm_topo_boundary_corner(const srm_topo *t, const double *x, uint32_t v)
{
    double turn = fabs(srm_topo_boundary_turn(t, x, v));
    if (!(turn >= 0.25 * 3.14159265358979323846)) return 0.0;
    uint32_t next = srm_he_dst(t, t->out[v]), prev = SRM_NONE;
    for (uint32_t h = t->out[v]; h != SRM_NONE; h = srm_topo_ccw(t, h)) prev = t->tri[srm_he_prev(h)];
    bool sharper = fabs(srm_topo_boundary_turn(t, x, next)) < 0.5 * turn &&
                   fabs(srm_topo_boundary_turn(t, x, prev)) < 0.5 * turn;
    return sharper ? turn : 0.0;
}

/* Tile boundaries of a vertex-labelled tiling (paper §2; definitions in chart.h): every tile's
 * boundary loops traced as sequences of crossed input edges, cut into tile-boundary curves at
 * corners (triangles with three labels) and boundary nodes (surface-boundary edges with two
 * labels).
 *
 * Walking the boundary of tile T with T on the left: the divider of half-edge h = (s→d),
 * L(s) = T ≠ L(d), runs from mid(h) to the centroid of face(h) with s on its left. In that face
 * the walk leaves along the divider of g = next(h) when the opposite vertex o is in T, else
 * g = prev(h); g runs from outside T into T, and the face is a corner when L(o) ∉ {T, L(d)}. The
 * walk then enters twin(g) — or, when g is a surface-boundary edge, follows T's run along the
 * surface boundary to the boundary edge where the next label starts. Each crossing half-edge
 * with its source in T is visited once, so the whole trace is O(crossing half-edges). */
#include "chart.h"

#include <math.h>
#include <string.h>

enum { CUT_NONE = 0, CUT_CORNER = 1, CUT_BOUNDARY = 2 };

void srm_tile_curves_free(srm_tile_curves *c)
{
    if (!c) return;
    srm_free(c->tile);
    srm_free(c->neighbour);
    srm_free(c->begin_corner);
    srm_free(c->end_corner);
    srm_free(c->item_start);
    srm_free(c->item_in);
    srm_free(c->item_out);
    srm_free(c->item_face);
    srm_free(c->loops);
    srm_free(c->runs);
    srm_free(c->corners);
    srm_free(c->closed_curves);
    srm_free(c->curve_first);
    srm_free(c->curve_end);
    memset(c, 0, sizeof *c);
}

/* One traced loop before it is cut into curves. */
typedef struct loop_buffer {
    uint32_t *in, *out, *face;
    uint8_t *cut;
    uint32_t n;
} loop_buffer;

static void centroid(const srm_topo *t, const double *p, uint32_t f, double out[3])
{
    for (int k = 0; k < 3; k++) {
        const double *a = p + 3 * (size_t)t->tri[3 * (size_t)f];
        const double *b = p + 3 * (size_t)t->tri[3 * (size_t)f + 1];
        const double *c = p + 3 * (size_t)t->tri[3 * (size_t)f + 2];
        out[k] = (a[k] + b[k] + c[k]) / 3.0;
    }
}

static void midpoint(const double *p, uint32_t a, uint32_t b, double out[3])
{
    for (int k = 0; k < 3; k++)
        out[k] = 0.5 * (p[3 * (size_t)a + k] + p[3 * (size_t)b + k]);
}

static double dist3(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

double srm_tile_curve_length(const srm_tile_curves *c, uint32_t k)
{
    const srm_topo *t = c->topo;
    const double *p = c->positions;
    double prev[3], q[3], len = 0.0;
    int have = 0;
    if (c->begin_corner[k] != SRM_NONE) {
        centroid(t, p, c->begin_corner[k], prev);
        have = 1;
    }
    for (uint32_t i = c->item_start[k]; i < c->item_start[k + 1]; i++) {
        midpoint(p, c->item_in[i], c->item_out[i], q);
        if (have) len += dist3(prev, q);
        memcpy(prev, q, sizeof q);
        have = 1;
        if (c->item_face[i] != SRM_NONE) {
            centroid(t, p, c->item_face[i], q);
            len += dist3(prev, q);
            memcpy(prev, q, sizeof q);
        }
    }
    return len;
}

static void push_item(loop_buffer *b, uint32_t in, uint32_t out, uint32_t face)
{
    b->in[b->n] = in;
    b->out[b->n] = out;
    b->face[b->n] = face;
    b->cut[b->n] = CUT_NONE;
    b->n++;
}

/* Traces the loop of tile T through crossing half-edge h0 into b. Returns false when the walk
 * breaks the invariants (a bug or a non-manifold input). */
static bool trace_loop(const srm_topo *t, const uint32_t *label, uint32_t h0, uint8_t *visited,
                       uint32_t capacity, loop_buffer *b, uint32_t *corners, uint32_t *runs)
{
    const uint32_t T = label[t->tri[h0]];
    uint32_t h = h0;
    b->n = 0;
    do {
        if (visited[h] || b->n + 2 > capacity) return false;
        visited[h] = 1;
        uint32_t s = srm_he_src(t, h), d = srm_he_dst(t, h), o = t->tri[srm_he_prev(h)];
        push_item(b, s, d, srm_he_face(h));
        uint32_t lo = label[o];
        uint32_t g = lo == T ? srm_he_next(h) : srm_he_prev(h);
        if (lo != T && lo != label[d]) {
            b->cut[b->n - 1] = CUT_CORNER;
            (*corners)++;
        }
        if (t->twin[g] != SRM_NONE) {
            h = t->twin[g];
            continue;
        }
        /* g = (x→y) is a surface-boundary edge: the curve ends at its midpoint */
        push_item(b, srm_he_dst(t, g), srm_he_src(t, g), SRM_NONE);
        b->cut[b->n - 1] = CUT_BOUNDARY;
        (*runs)++;
        uint32_t bh = t->out[srm_he_dst(t, g)];
        uint32_t guard = 0;
        while (label[srm_he_dst(t, bh)] == T) {
            bh = t->out[srm_he_dst(t, bh)];
            if (++guard > t->face_count * 3u) return false;
        }
        h = bh;
    } while (h != h0);
    return true;
}

/* Appends the curves of a traced loop (rotated to start right after a cut). */
static void emit_loop(const loop_buffer *b, uint32_t T, const uint32_t *label, srm_tile_curves *c,
                      uint32_t *closed)
{
    uint32_t first_cut = SRM_NONE;
    for (uint32_t i = 0; i < b->n; i++)
        if (b->cut[i] != CUT_NONE) {
            first_cut = i;
            break;
        }
    uint32_t start = first_cut == SRM_NONE ? 0 : (first_cut + 1) % b->n;
    uint32_t begin = SRM_NONE;
    if (first_cut != SRM_NONE && b->cut[first_cut] == CUT_CORNER) begin = b->face[first_cut];
    uint32_t k = c->curve_count;
    c->item_start[k] = c->item_count;
    for (uint32_t j = 0; j < b->n; j++) {
        uint32_t i = (start + j) % b->n;
        uint32_t m = c->item_count++;
        c->item_in[m] = b->in[i];
        c->item_out[m] = b->out[i];
        c->item_face[m] = b->face[i];
        bool last = j + 1 == b->n;
        if (b->cut[i] == CUT_NONE && !last) continue;
        k = c->curve_count++;
        c->tile[k] = T;
        c->neighbour[k] = label[c->item_out[c->item_start[k]]];
        c->begin_corner[k] = begin;
        c->end_corner[k] = b->cut[i] == CUT_CORNER ? b->face[i] : SRM_NONE;
        c->item_start[k + 1] = c->item_count;
        begin = c->end_corner[k];
    }
    if (first_cut == SRM_NONE) (*closed)++;
}

/* Crossing half-edges bucketed by the tile of their source (counting sort). */
static srm_status bucket_crossings(const srm_topo *t, const uint32_t *label, uint32_t tiles,
                                   uint32_t **start_out, uint32_t **list_out, uint32_t *count_out)
{
    uint32_t *start = srm_calloc((size_t)tiles + 1, sizeof *start);
    if (!start) return SRM_ERR_NOMEM;
    /* per face: its three labels once (most faces lie inside one tile) */
    uint32_t n = 0;
    const uint32_t nf = t->face_count;
    for (uint32_t f = 0; f < nf; f++) {
        const uint32_t *v = t->tri + 3 * (size_t)f;
        uint32_t l0 = label[v[0]], l1 = label[v[1]], l2 = label[v[2]];
        if (l0 == l1 && l1 == l2) continue;
        if (l0 != l1) start[l0 + 1]++, n++;
        if (l1 != l2) start[l1 + 1]++, n++;
        if (l2 != l0) start[l2 + 1]++, n++;
    }
    for (uint32_t k = 0; k < tiles; k++)
        start[k + 1] += start[k];
    uint32_t *list = srm_alloc_array(n ? n : 1, sizeof *list);
    if (!list) {
        srm_free(start);
        return SRM_ERR_NOMEM;
    }
    for (uint32_t f = 0; f < nf; f++) {
        const uint32_t *v = t->tri + 3 * (size_t)f;
        uint32_t l0 = label[v[0]], l1 = label[v[1]], l2 = label[v[2]];
        if (l0 == l1 && l1 == l2) continue;
        if (l0 != l1) list[start[l0]++] = 3 * f;
        if (l1 != l2) list[start[l1]++] = 3 * f + 1;
        if (l2 != l0) list[start[l2]++] = 3 * f + 2;
    }
    for (uint32_t k = tiles; k > 0; k--)
        start[k] = start[k - 1];
    start[0] = 0;
    *start_out = start;
    *list_out = list;
    *count_out = n;
    return SRM_OK;
}

static srm_status alloc_curves(srm_tile_curves *c, uint32_t items, uint32_t tiles)
{
    size_t ni = items ? items : 1;
    c->tile_count = tiles;
    c->tile = srm_alloc_array(ni, sizeof *c->tile);
    c->neighbour = srm_alloc_array(ni, sizeof *c->neighbour);
    c->begin_corner = srm_alloc_array(ni, sizeof *c->begin_corner);
    c->end_corner = srm_alloc_array(ni, sizeof *c->end_corner);
    c->item_start = srm_alloc_array(ni + 1, sizeof *c->item_start);
    c->item_in = srm_alloc_array(ni, sizeof *c->item_in);
    c->item_out = srm_alloc_array(ni, sizeof *c->item_out);
    c->item_face = srm_alloc_array(ni, sizeof *c->item_face);
    c->loops = srm_calloc((size_t)tiles + 1, sizeof *c->loops);
    c->runs = srm_calloc((size_t)tiles + 1, sizeof *c->runs);
    c->corners = srm_calloc((size_t)tiles + 1, sizeof *c->corners);
    c->closed_curves = srm_calloc((size_t)tiles + 1, sizeof *c->closed_curves);
    c->curve_first = srm_calloc((size_t)tiles + 1, sizeof *c->curve_first);
    c->curve_end = srm_calloc((size_t)tiles + 1, sizeof *c->curve_end);
    if (!c->tile || !c->neighbour || !c->begin_corner || !c->end_corner || !c->item_start ||
        !c->item_in || !c->item_out || !c->item_face || !c->loops || !c->runs ||
        !c->corners || !c->closed_curves || !c->curve_first || !c->curve_end)
        return SRM_ERR_NOMEM;
    c->item_start[0] = 0;
    return SRM_OK;
}

/* Surface-boundary loops that lie inside a single tile add a boundary loop (and run) to it. */
static srm_status count_whole_boundary_loops(const srm_topo *t, const uint32_t *label,
                                             srm_tile_curves *c)
{
    uint32_t *loop_start = NULL, *he = NULL, loop_count = 0;
    if (srm_topo_boundary_loops(t, &loop_start, &he, &loop_count) != SRM_OK) return SRM_ERR_NOMEM;
    for (uint32_t l = 0; l < loop_count; l++) {
        uint32_t T = label[t->tri[he[loop_start[l]]]];
        bool same = true;
        for (uint32_t i = loop_start[l]; i < loop_start[l + 1] && same; i++)
            same = label[t->tri[he[i]]] == T;
        if (same) {
            c->loops[T]++;
            c->runs[T]++;
        }
    }
    srm_free(loop_start);
    srm_free(he);
    return SRM_OK;
}

srm_status srm_tile_curves_build(const srm_topo *t, const double *positions, const uint32_t *label,
                                 uint32_t tiles, srm_tile_curves *c)
{
    memset(c, 0, sizeof *c);
    uint32_t *start = NULL, *list = NULL, crossings = 0;
    uint8_t *visited = NULL;
    loop_buffer b = {0};
    srm_status st = bucket_crossings(t, label, tiles, &start, &list, &crossings);
    if (st != SRM_OK) return st;
    /* items: every crossing half-edge once, plus each surface-boundary crossing edge once more */
    uint32_t items = crossings;
    for (uint32_t i = 0; i < crossings; i++)
        if (t->twin[list[i]] == SRM_NONE) items++;
    visited = srm_calloc(3 * (size_t)t->face_count + 1, 1);
    b.in = srm_alloc_array((size_t)items + 2, sizeof *b.in);
    b.out = srm_alloc_array((size_t)items + 2, sizeof *b.out);
    b.face = srm_alloc_array((size_t)items + 2, sizeof *b.face);
    b.cut = srm_alloc_array((size_t)items + 2, 1);
    st = SRM_ERR_NOMEM;
    if (!visited || !b.in || !b.out || !b.face || !b.cut || alloc_curves(c, items, tiles) != SRM_OK)
        goto done;
    st = SRM_OK;
    for (uint32_t T = 0; T < tiles && st == SRM_OK; T++) {
        c->curve_first[T] = c->curve_count;
        for (uint32_t i = start[T]; i < start[T + 1]; i++) {
            uint32_t h = list[i];
            if (visited[h]) continue;
            if (!trace_loop(t, label, h, visited, items + 2, &b, &c->corners[T], &c->runs[T])) {
                st = SRM_ERR_INTERNAL;
                break;
            }
            c->loops[T]++;
            emit_loop(&b, T, label, c, &c->closed_curves[T]);
        }
        c->curve_end[T] = c->curve_count;
    }
    if (st == SRM_OK) st = count_whole_boundary_loops(t, label, c);
    c->topo = t;
    c->positions = positions;
done:
    srm_free(start);
    srm_free(list);
    srm_free(visited);
    srm_free(b.in);
    srm_free(b.out);
    srm_free(b.face);
    srm_free(b.cut);
    if (st != SRM_OK) srm_tile_curves_free(c);
    return st;
}

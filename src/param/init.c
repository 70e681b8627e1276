/* The initial parameterization (paper §4.1, DESIGN §5.4): every input vertex of tile T_b gets a
 * value ρ(v) in the plane of R_b, and u(v) = R_b⁻¹(ρ(v)).
 *
 * - Tile-boundary vertices (a ring neighbour in another tile: the loop of the tile). The curve
 *   of base edge e is the polyline through the midpoints of its crossed input edges and the
 *   centroids of the faces between them; it maps by arclength onto Γ_e = c(t_start) → c(e) →
 *   c(t_end) (only c(e) → c(t_end) on a base boundary edge, which starts at the boundary node).
 *   Each crossed edge i gets the point Γ_e(τ_i) of its midpoint's normalized arclength τ_i; a
 *   loop vertex takes the mean of its crossed edges' points in its own chart, and a vertex of a
 *   tile corner triangle takes the corner's face barycenter c(F) instead (the tile corner lands
 *   on c(F)).
 * - Surface-boundary vertices (the one boundary run of a tile, condition MB): by arclength onto
 *   c(e_prev) → b → c(e_next) along the two base boundary edges at b, the real axis of R_b's
 *   half plane, so that the base boundary is covered.
 * - Every other vertex solves Floater's mean-value system ρ(v) = Σ a_{vv'} ρ(v') with the loop
 *   fixed: one sparse LU per tile (KLU: the systems are small and many), the tiles in parallel,
 *   the result independent of the thread count.
 * The Voronoi cell of b bounded by the Γ paths is not convex in R_b's plane (at c(e) when
 * n(b) > 6 with h = 1), and averaging can put loop vertices out of order, so Floater's theorem
 * would not apply to those values directly. Instead the loop keeps only the *angles* of its
 * points, made increasing along the loop, and the system is solved with the loop on a circle
 * (convex: an embedding); the solution is then mapped onto the cell by a radial scaling (relaxed
 * toward the circle where a thin triangle would flip at a kink of the cell) and shrunk toward b
 * by a homothety of half an input edge in base units, so that the input triangles straddling two
 * tiles get a positive area in both charts (on Γ itself they would be degenerate in every chart).
 * See the section "the tile's boundary loop in a convex layout" below. */
#include "param.h"

#include "base/base.h"
#include "core/validate.h"

#include <math.h>
#include <string.h>

static const double PI = 3.14159265358979323846;
static const double INV_SQRT3 = 0.57735026918962576451; /* |Γ| of an interior base edge */

enum { KIND_UNUSED = 0, KIND_FREE, KIND_CURVE, KIND_RUN, KIND_UNMATCHED };

/* Working state shared by the steps. */
typedef struct init_work {
    const srm_topo *topo;
    const double *x;
    const srm_tiling *tiling;
    const srm_base *base;
    const srm_atlas *atlas;
    const srm_mvp *mvp;
    uint8_t *kind;     /* V */
    double *rho;       /* 2V: value in the own tile's chart */
    double *inset;     /* V: summed inset distances of the crossed edges */
    uint32_t *count;   /* V: crossed edges summed */
    double *corner;    /* 2V: summed chart images of the barycenters of the corners at v */
    uint32_t *corners; /* V: corner triangles at v */
    uint8_t *mark;     /* V: scratch of the walks (each vertex belongs to one tile's walk) */
    uint32_t *slot;    /* V: scratch of the walks */
} init_work;


static void midpoint3(const double *x, uint32_t a, uint32_t b, double m[3])
{
    for (int k = 0; k < 3; k++)
        m[k] = 0.5 * (x[3 * (size_t)a + k] + x[3 * (size_t)b + k]);
}

static void centroid3(const double *x, const uint32_t *tri, uint32_t f, double c[3])
{
    const uint32_t *v = tri + 3 * (size_t)f;
    for (int k = 0; k < 3; k++)
        c[k] = (x[3 * (size_t)v[0] + k] + x[3 * (size_t)v[1] + k] + x[3 * (size_t)v[2] + k]) / 3.0;
}

/* ---- classification ---- */

static void classify(init_work *w, srm_param_init_stats *st)
{
    const srm_topo *t = w->topo;
    const uint32_t *label = w->tiling->label;
    for (uint32_t v = 0; v < t->vertex_count; v++) {
        uint32_t h0 = t->out[v];
        if (h0 == SRM_NONE || label[v] == SRM_NONE) {
            w->kind[v] = KIND_UNUSED;
            continue;
        }
        if (t->twin[h0] == SRM_NONE) {
            w->kind[v] = KIND_RUN;
            st->run_vertices++;
            continue;
        }
        uint8_t kind = KIND_FREE;
        uint32_t h = h0;
        do {
            if (label[srm_he_dst(t, h)] != label[v]) kind = KIND_CURVE;
            h = srm_topo_ccw(t, h);
        } while (h != h0 && h != SRM_NONE);
        w->kind[v] = kind;
    }
}

/* ---- tile-boundary curves onto the Γ paths ---- */

/* Γ_e(τ) of base edge e (oriented by edge_he[e]: from the start corner through c(e) to the end
 * corner face(edge_he[e]); from c(e) on a boundary edge), by base arclength. */
static srm_uv gamma_point(const srm_base *base, uint32_t e, double tau)
{
    uint32_t h = base->topo.edge_he[e], o = base->topo.twin[h];
    if (o == SRM_NONE) {
        srm_uv a = srm_uv_on_half_edge(h, 0.5), c = srm_uv_face_center(h / 3);
        return srm_uv_lerp(&a, &c, tau);
    }
    if (tau < 0.5) {
        srm_uv c = srm_uv_face_center(o / 3), a = srm_uv_on_half_edge(o, 0.5);
        return srm_uv_lerp(&c, &a, 2.0 * tau);
    }
    srm_uv a = srm_uv_on_half_edge(h, 0.5), c = srm_uv_face_center(h / 3);
    return srm_uv_lerp(&a, &c, 2.0 * tau - 1.0);
}

/* Adds the Γ point of one crossed edge to the tile-boundary vertex v (in v's own chart). */
static void add_curve_point(init_work *w, uint32_t v, const srm_uv *p, double inset)
{
    if (w->kind[v] != KIND_CURVE) return;
    w->inset[v] += inset;
    w->count[v]++;
    if (w->corners[v]) return; /* a corner vertex: placed at its corner's barycenter */
    double r[2];
    if (!srm_chart_map(w->atlas, w->tiling->label[v], p, r)) return; /* v's tile is not on e */
    w->rho[2 * (size_t)v] += r[0];
    w->rho[2 * (size_t)v + 1] += r[1];
}

/* The vertices of tile corner F's triangle get c(F) (mapped into their own charts): the tile
 * corner maps to the base face barycenter (paper §4.1). With the insets toward the three
 * corners of F, the corner triangle's image in F then contains c(F) (the three points are
 * c(F) + δ_k d_k with unit directions d_k toward the corners, Σ d_k = 0). */
static void map_corners(init_work *w)
{
    const srm_base *base = w->base;
    for (uint32_t F = 0; F < base->topo.face_count; F++) {
        const uint32_t *v = w->topo->tri + 3 * (size_t)base->corner_face[F];
        for (int k = 0; k < 3; k++)
            w->corners[v[k]]++;
    }
    for (uint32_t F = 0; F < base->topo.face_count; F++) {
        const uint32_t *v = w->topo->tri + 3 * (size_t)base->corner_face[F];
        srm_uv c = srm_uv_face_center(F);
        for (unsigned k = 0; k < 3; k++) {
            if (w->kind[v[k]] != KIND_CURVE) continue;
            double r[2];
            srm_chart_map_corner(w->atlas, F, k, c.bary, r); /* corner k of F is v[k]'s tile */
            w->corner[2 * (size_t)v[k]] += r[0];
            w->corner[2 * (size_t)v[k] + 1] += r[1];
        }
    }
}

/* Arclength positions of the crossed edges' midpoints along the curve of e (s[i], and the total
 * length returned). */
static double curve_arclengths(const init_work *w, uint32_t e, double *s)
{
    const srm_base *base = w->base;
    const uint32_t *tri = w->topo->tri;
    uint32_t first = base->curve_start[e], n = base->curve_start[e + 1] - first;
    uint32_t h = base->topo.edge_he[e], o = base->topo.twin[h];
    double prev[3], mid[3], cen[3], len = 0.0;
    if (o != SRM_NONE) {
        centroid3(w->x, tri, base->corner_face[o / 3], prev);
    } else {
        midpoint3(w->x, base->curve_in[first], base->curve_out[first], prev);
    }
    for (uint32_t i = 0; i < n; i++) {
        midpoint3(w->x, base->curve_in[first + i], base->curve_out[first + i], mid);
        len += srm_distance3(prev, mid);
        s[i] = len;
        centroid3(w->x, tri, base->curve_face[first + i], cen);
        len += srm_distance3(mid, cen);
        memcpy(prev, cen, sizeof prev);
    }
    return len;
}

static srm_status map_curves(init_work *w, srm_error *err)
{
    const srm_base *base = w->base;
    uint32_t longest = 0;
    for (uint32_t e = 0; e < base->topo.edge_count; e++)
        if (base->curve_start[e + 1] - base->curve_start[e] > longest)
            longest = base->curve_start[e + 1] - base->curve_start[e];
    double *s = srm_alloc_array((size_t)longest + 1, sizeof *s);
    if (!s) return srm_fail(err, SRM_ERR_NOMEM, "out of memory mapping the tile-boundary curves");
    for (uint32_t e = 0; e < base->topo.edge_count; e++) {
        uint32_t first = base->curve_start[e], n = base->curve_start[e + 1] - first;
        if (n == 0) continue;
        double len = curve_arclengths(w, e, s);
        bool boundary = base->topo.twin[base->topo.edge_he[e]] == SRM_NONE;
        double gamma_len = boundary ? 0.5 * INV_SQRT3 : INV_SQRT3;
        for (uint32_t i = 0; i < n; i++) {
            uint32_t a = base->curve_in[first + i], b = base->curve_out[first + i];
            double tau = len > 0.0 ? s[i] / len : (i + 0.5) / n;
            double edge3 = srm_distance3(w->x + 3 * (size_t)a, w->x + 3 * (size_t)b);
            double inset = len > 0.0 ? SRM_INIT_INSET_FACTOR * edge3 * gamma_len / len : 0.0;
            srm_uv p = gamma_point(base, e, tau);
            add_curve_point(w, a, &p, inset);
            add_curve_point(w, b, &p, inset);
        }
    }
    srm_free(s);
    return SRM_OK;
}

/* Mean of the Γ points (or of the corner barycenters) and of the insets of each tile-boundary
 * vertex; only the angle of the mean is used (see order_loop). */
static void finish_curve_vertices(init_work *w, srm_param_init_stats *st)
{
    for (uint32_t v = 0; v < w->topo->vertex_count; v++) {
        if (w->kind[v] != KIND_CURVE) continue;
        if (w->count[v] == 0) {
            w->kind[v] = KIND_UNMATCHED;
            st->unmatched_vertices++;
            continue;
        }
        st->curve_vertices++;
        double *r = w->rho + 2 * (size_t)v, inv = 1.0 / (double)w->count[v];
        if (w->corners[v]) {
            double ic = 1.0 / (double)w->corners[v];
            r[0] = w->corner[2 * (size_t)v] * ic;
            r[1] = w->corner[2 * (size_t)v + 1] * ic;
        } else {
            r[0] *= inv;
            r[1] *= inv;
        }
        w->inset[v] *= inv;
    }
}

/* ---- surface-boundary runs onto the base boundary edges ---- */

/* Places the run loop[i0 .. i0 + k) (indices mod n into the loop's vertices), whose neighbours
 * along the loop are in other tiles, on the real axis of its tile's half plane. */
static void place_run(init_work *w, const uint32_t *lv, uint32_t n, uint32_t i0, uint32_t k)
{
    uint32_t p = lv[(i0 + n - 1) % n], q = lv[(i0 + k) % n], v0 = lv[i0];
    uint32_t b = w->tiling->label[v0];
    double expo = srm_atlas_radial_exponent(w->atlas, b);
    double prev[3], cur[3], len = 0.0;
    midpoint3(w->x, p, v0, prev);
    /* first pass: arclength of every run vertex into rho[2v] (temporarily) */
    for (uint32_t j = 0; j < k; j++) {
        uint32_t v = lv[(i0 + j) % n];
        memcpy(cur, w->x + 3 * (size_t)v, sizeof cur);
        len += srm_distance3(prev, cur);
        w->rho[2 * (size_t)v] = len;
        memcpy(prev, cur, sizeof prev);
    }
    midpoint3(w->x, lv[(i0 + k - 1) % n], q, cur);
    len += srm_distance3(prev, cur);
    /* A seed on a corner of the surface boundary (chart/lloyd.c puts it there) goes to b, each
     * side of it by arclength onto its own base edge, so that the output's base vertex is the
     * corner and the corner is kept; elsewhere the run's middle goes to b, which spreads the
     * samples evenly (pinning every seed folded output faces next to off-centre seeds). */
    uint32_t seed = w->tiling->seed[b];
    bool corner = w->tiling->label[seed] == b && srm_topo_boundary_corner(w->topo, w->x, seed) > 0.0;
    double at = corner ? w->rho[2 * (size_t)seed] : -1.0;
    for (uint32_t j = 0; j < k; j++) {
        uint32_t v = lv[(i0 + j) % n];
        double s = w->rho[2 * (size_t)v], xb; /* base arclength from b along the boundary: c(e) at ±½ */
        if (at > 0.0 && at < len)
            xb = s <= at ? 0.5 * (s / at - 1.0) : 0.5 * (s - at) / (len - at);
        else
            xb = (len > 0.0 ? s / len : (j + 0.5) / k) - 0.5;
        double mag = pow(fabs(xb), expo);
        w->rho[2 * (size_t)v] = xb < 0.0 ? -mag : mag;
        w->rho[2 * (size_t)v + 1] = 0.0;
    }
}

static srm_status map_runs(init_work *w, srm_error *err)
{
    const uint32_t *label = w->tiling->label;
    uint32_t *loop_start = NULL, *loop_he = NULL, loops = 0;
    if (srm_topo_boundary_loops(w->topo, &loop_start, &loop_he, &loops) != SRM_OK)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory walking the surface boundary");
    srm_status st = SRM_OK;
    for (uint32_t l = 0; l < loops && st == SRM_OK; l++) {
        const uint32_t *he = loop_he + loop_start[l];
        uint32_t n = loop_start[l + 1] - loop_start[l];
        uint32_t *lv = srm_alloc_array((size_t)n + 1, sizeof *lv);
        if (!lv) {
            st = srm_fail(err, SRM_ERR_NOMEM, "out of memory walking the surface boundary");
            break;
        }
        for (uint32_t i = 0; i < n; i++)
            lv[i] = srm_he_src(w->topo, he[i]);
        uint32_t changes = 0;
        for (uint32_t i = 0; i < n; i++)
            if (label[lv[i]] != label[lv[(i + n - 1) % n]]) changes++;
        if (changes == 0)
            st = srm_fail(
                err, SRM_ERR_TOPOLOGY,
                "surface boundary loop %u (through vertex %u) lies in one tile %u: the tiling "
                "violates MB",
                l, lv[0], label[lv[0]]);
        for (uint32_t i = 0; i < n && st == SRM_OK; i++) {
            if (label[lv[i]] == label[lv[(i + n - 1) % n]]) continue; /* not a run start */
            uint32_t k = 1;
            while (k < n && label[lv[(i + k) % n]] == label[lv[i]])
                k++;
            if (!w->atlas->boundary[label[lv[i]]])
                st = srm_fail(
                    err, SRM_ERR_TOPOLOGY,
                    "tile %u touches the surface boundary at vertex %u but its base vertex is "
                    "not on the base boundary",
                    label[lv[i]], lv[i]);
            else
                place_run(w, lv, n, i, k);
        }
        srm_free(lv);
    }
    srm_free(loop_start);
    srm_free(loop_he);
    return st;
}

/* ---- the tile's boundary loop in a convex layout ----
 *
 * Floater's theorem needs the loop vertices on a convex polygon, in their cyclic order. The
 * Voronoi cell of b in R_b's plane (bounded by the images of the Γ paths) is star-shaped around
 * the origin but not convex in general, and averaging can put neighbouring loop vertices out of
 * order. So the loop is walked in its order (the curves of b's fan edges, CCW), each vertex keeps
 * the angle of its Γ point, the angles are made increasing (pool-adjacent-violators), and the
 * mean-value system is solved with the loop on a circle (a half circle plus the boundary run for
 * a boundary base vertex). The solution is mapped onto the cell by the radial scaling
 * r → r · r_cell(θ) / r_circle, which fixes angles and has positive Jacobian, and finally shrunk
 * toward b by a homothety (the inset of the design: half an input edge in base units), so that
 * the triangles straddling two tiles get positive area in both charts. */

/* Appends the tile-boundary vertices of the curve of e to the walk (forward: b on its left). */
static void walk_curve(const init_work *w, uint32_t e, bool forward, uint32_t *walk,
                       uint32_t *count)
{
    const srm_base *base = w->base;
    uint32_t first = base->curve_start[e], n = base->curve_start[e + 1] - first;
    for (uint32_t j = 0; j < n; j++) {
        uint32_t i = first + (forward ? j : n - 1 - j);
        uint32_t v = forward ? base->curve_in[i] : base->curve_out[i];
        if (w->kind[v] != KIND_CURVE || (*count > 0 && walk[*count - 1] == v)) continue;
        walk[(*count)++] = v;
    }
}

/* Items on the curves of b's fan edges (an upper bound of the walk's length). */
static uint32_t fan_items(const init_work *w, uint32_t b)
{
    const srm_atlas *a = w->atlas;
    const srm_topo *bt = &w->base->topo;
    uint32_t items = 0, faces = srm_atlas_fan_size(a, b);
    for (uint32_t m = 0; m < faces; m++) {
        uint32_t h = a->fan_he[a->fan_start[b] + m];
        for (int k = 0; k < 2; k++) { /* the fan edge and the face's edge after it */
            uint32_t e = bt->edge_of[k == 0 ? h : srm_he_prev(h)];
            items += w->base->curve_start[e + 1] - w->base->curve_start[e];
        }
    }
    return items;
}

/* The loop vertices of tile b in CCW order (from the boundary edge out[b] on a boundary b). */
static uint32_t walk_loop(const init_work *w, uint32_t b, uint32_t *walk)
{
    const srm_atlas *a = w->atlas;
    const srm_topo *bt = &w->base->topo;
    uint32_t faces = srm_atlas_fan_size(a, b), count = 0;
    for (uint32_t m = 0; m <= faces; m++) {
        uint32_t h;
        if (m < faces)
            h = a->fan_he[a->fan_start[b] + m];
        else if (a->boundary[b])
            h = srm_he_prev(a->fan_he[a->fan_start[b] + faces - 1]); /* b_F → b, no twin */
        else
            break;
        uint32_t e = bt->edge_of[h];
        walk_curve(w, e, bt->edge_he[e] == h && bt->tri[h] == b, walk, &count);
    }
    if (!a->boundary[b] && count > 1 && walk[count - 1] == walk[0]) count--;
    return count;
}

static double wrap_angle(double d)
{
    while (d > PI)
        d -= 2.0 * PI;
    while (d <= -PI)
        d += 2.0 * PI;
    return d;
}

/* Weighted pool-adjacent-violators: the non-decreasing sequence closest to t in the weighted
 * least-squares sense, in place; then the members of every pooled block are spread inside the
 * gap to the neighbouring blocks, so that the result is strictly increasing. A block holding an
 * anchor (weight > 1: a corner vertex, which must stay at its face barycenter) keeps the anchor
 * at the block's value and spreads the others on either side. Returns whether anything was out
 * of order. */
static bool make_increasing(double *t, const double *wt, uint32_t n, double lo, double hi,
                            double *val, double *bw, uint32_t *len)
{
    uint32_t blocks = 0;
    bool changed = false;
    for (uint32_t i = 0; i < n; i++) {
        val[blocks] = t[i];
        bw[blocks] = wt[i];
        len[blocks++] = 1;
        while (blocks > 1 && val[blocks - 2] >= val[blocks - 1]) {
            double w = bw[blocks - 2] + bw[blocks - 1];
            val[blocks - 2] =
                (val[blocks - 2] * bw[blocks - 2] + val[blocks - 1] * bw[blocks - 1]) / w;
            bw[blocks - 2] = w;
            len[blocks - 2] += len[blocks - 1];
            blocks--;
            changed = true;
        }
    }
    uint32_t at = 0;
    for (uint32_t k = 0; k < blocks; k++) {
        double left = k > 0 ? 0.5 * (val[k - 1] + val[k]) : lo;
        double right = k + 1 < blocks ? 0.5 * (val[k] + val[k + 1]) : hi;
        double v = fmin(fmax(val[k], lo), hi);
        uint32_t anchor = len[k];
        for (uint32_t j = 0; j < len[k] && anchor == len[k]; j++)
            if (wt[at + j] > 1.0) anchor = j;
        if (len[k] == 1) {
            t[at++] = v;
            continue;
        }
        if (anchor == len[k]) { /* no anchor: evenly over the gap */
            for (uint32_t j = 0; j < len[k]; j++)
                t[at + j] = left + (right - left) * (double)(j + 1) / (double)(len[k] + 1);
        } else {
            for (uint32_t j = 0; j < len[k]; j++)
                t[at + j] =
                    j < anchor ? v - (v - left) * (double)(anchor - j) / (double)(anchor + 1)
                    : j == anchor
                        ? v
                        : v + (right - v) * (double)(j - anchor) / (double)(len[k] - anchor);
        }
        at += len[k];
    }
    return changed;
}

/* Angles of the loop vertices, increasing along the walk: in (θ_0, θ_0 + 2π) for an interior
 * b, in (0, π) for a boundary b. Returns 1 when they had to be reordered, 2 when an interior
 * tile's loop has fewer than three vertices and the angles were spread evenly instead. */
static int order_loop(const init_work *w, uint32_t b, const uint32_t *walk, uint32_t n, double *t,
                      double *wt, double *val, double *bw, uint32_t *len)
{
    bool boundary = w->atlas->boundary[b];
    for (uint32_t i = 0; i < n; i++) {
        wt[i] = w->corners[walk[i]] == 1 ? 1e6 : 1.0; /* a vertex at two corners is free to move */
        const double *r = w->rho + 2 * (size_t)walk[i];
        t[i] = atan2(r[1], r[0]);
        if (boundary && t[i] < -0.5 * PI) t[i] += 2.0 * PI; /* just below −π: the end at π */
    }
    const double margin = 1e-9;
    if (boundary) return make_increasing(t, wt, n, margin, PI - margin, val, bw, len) ? 1 : 0;
    for (uint32_t i = 1; i < n; i++) /* unwrap */
        t[i] = t[i - 1] + wrap_angle(t[i] - t[i - 1]);
    if (n < 3) {
        for (uint32_t i = 1; i < n; i++)
            t[i] = t[0] + 2.0 * PI * (double)i / (double)n;
        return 2;
    }
    /* t[0] (a corner vertex) stays; the others in (t0, t0 + 2π) */
    double t0 = t[0];
    for (uint32_t i = 1; i < n; i++)
        t[i] = fmin(fmax(t[i], t0 + margin), t0 + 2.0 * PI - margin);
    bool changed =
        make_increasing(t + 1, wt + 1, n - 1, t0 + margin, t0 + 2.0 * PI - margin, val, bw, len);
    return changed ? 1 : 0;
}

/* Radius of the Voronoi cell of b in R_b's plane at angle θ: the image of Γ, which in each fan
 * face is the two segments from the edge midpoints to the barycenter (Re z = ½ and its mirror). */
static double cell_radius(const srm_atlas *a, uint32_t b, double theta)
{
    double u = theta * (double)a->n[b] / (2.0 * PI);
    double psi = (u - floor(u)) * (PI / 3.0);
    if (psi > PI / 6.0) psi = PI / 3.0 - psi;
    return pow(0.5 / cos(psi), srm_atlas_radial_exponent(a, b));
}

/* Homothety factor (in R_b's plane) of the inset: the mean inset of the loop vertices in base
 * units, measured at the edge midpoints (base distance ½), at most SRM_INIT_INSET_MAX_FRACTION. */
static double inset_scale(const init_work *w, uint32_t b, const uint32_t *walk, uint32_t n)
{
    double sum = 0.0;
    for (uint32_t i = 0; i < n; i++)
        sum += w->inset[walk[i]];
    double frac = n > 0 ? (sum / n) / 0.5 : 0.0;
    if (frac > SRM_INIT_INSET_MAX_FRACTION) frac = SRM_INIT_INSET_MAX_FRACTION;
    return pow(1.0 - frac, srm_atlas_radial_exponent(w->atlas, b));
}

/* ---- the mean-value solves ---- */

typedef struct tile_system {
    int n;
    int *Ap, *Ai;
    double *Ax, *B;
} tile_system;

static void tile_system_free(tile_system *s)
{
    srm_free(s->Ap);
    srm_free(s->Ai);
    srm_free(s->Ax);
    srm_free(s->B);
}

/* Sorts one row's (column, value) pairs by column (rows are short: insertion sort). */
static void sort_row(int *col, double *val, int count)
{
    for (int i = 1; i < count; i++) {
        int c = col[i];
        double x = val[i];
        int j = i - 1;
        while (j >= 0 && col[j] > c) {
            col[j + 1] = col[j];
            val[j + 1] = val[j];
            j--;
        }
        col[j + 1] = c;
        val[j + 1] = x;
    }
}

/* Sum of the mean-value weights of v's neighbours inside tile b (1 unless v is unmatched). */
static double in_tile_weight(const init_work *w, uint32_t v, uint32_t b)
{
    double s = 0.0;
    for (uint32_t j = w->mvp->start[v]; j < w->mvp->start[v + 1]; j++)
        if (w->tiling->label[w->mvp->nbr[j]] == b) s += w->mvp->weight[j];
    return s;
}

/* Rows (I − A_ff) of the free vertices, stored by rows (= the columns of the transpose) with
 * the right-hand sides A_fc ρ_c. local[v] is v's unknown index. */
static srm_status build_system(const init_work *w, uint32_t b, const uint32_t *verts,
                               uint32_t count, const uint32_t *local, tile_system *s)
{
    const srm_mvp *mvp = w->mvp;
    size_t nnz = 0;
    for (uint32_t i = 0; i < count; i++)
        nnz += 1 + mvp->start[verts[i] + 1] - mvp->start[verts[i]];
    s->n = (int)count;
    s->Ap = srm_alloc_array((size_t)count + 1, sizeof *s->Ap);
    s->Ai = srm_alloc_array(nnz, sizeof *s->Ai);
    s->Ax = srm_alloc_array(nnz, sizeof *s->Ax);
    s->B = srm_calloc(2 * (size_t)count, sizeof *s->B);
    if (!s->Ap || !s->Ai || !s->Ax || !s->B) return SRM_ERR_NOMEM;
    int at = 0;
    for (uint32_t i = 0; i < count; i++) {
        uint32_t v = verts[i];
        s->Ap[i] = at;
        s->Ai[at] = (int)i;
        s->Ax[at++] = 1.0;
        double norm = 1.0;
        if (w->kind[v] == KIND_UNMATCHED) {
            norm = in_tile_weight(w, v, b);
            if (!(norm > 0.0)) continue; /* isolated: stays at the origin (identity row) */
        }
        for (uint32_t j = mvp->start[v]; j < mvp->start[v + 1]; j++) {
            uint32_t x = mvp->nbr[j];
            if (w->tiling->label[x] != b) continue;
            double a = mvp->weight[j] / norm;
            if (w->kind[x] == KIND_FREE || w->kind[x] == KIND_UNMATCHED) {
                s->Ai[at] = (int)local[x];
                s->Ax[at++] = -a;
            } else {
                s->B[i] += a * w->rho[2 * (size_t)x];
                s->B[count + i] += a * w->rho[2 * (size_t)x + 1];
            }
        }
        sort_row(s->Ai + s->Ap[i], s->Ax + s->Ap[i], at - s->Ap[i]);
    }
    s->Ap[count] = at;
    return SRM_OK;
}

/* Factorizes and solves one tile's system with KLU (srm_mvp_solve). */
static srm_status solve_system(tile_system *s)
{
    return srm_mvp_solve(s->n, s->Ap, s->Ai, s->Ax, s->B);
}

/* A triangle with three surface-boundary vertices of one tile: all three lie on the real axis of
 * the half plane (the base boundary), so it is degenerate in every chart whatever is done. */
static bool is_boundary_ear(const init_work *w, const uint32_t *v)
{
    return w->kind[v[0]] == KIND_RUN && w->kind[v[1]] == KIND_RUN && w->kind[v[2]] == KIND_RUN;
}

/* Whether every triangle of the tile but its boundary ears is positively oriented (not degenerate)
 * in the plane. */
static bool tile_embedded(const init_work *w, const uint32_t *faces, uint32_t count)
{
    for (uint32_t i = 0; i < count; i++) {
        const uint32_t *v = w->topo->tri + 3 * (size_t)faces[i];
        if (is_boundary_ear(w, v)) continue;
        const double *p = w->rho + 2 * (size_t)v[0], *q = w->rho + 2 * (size_t)v[1],
                     *r = w->rho + 2 * (size_t)v[2];
        double a2 = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
        double l = fmax(fmax((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]),
                             (r[0] - q[0]) * (r[0] - q[0]) + (r[1] - q[1]) * (r[1] - q[1])),
                        (p[0] - r[0]) * (p[0] - r[0]) + (p[1] - r[1]) * (p[1] - r[1]));
        if (!(a2 > SRM_FLIP_REL_EPS * l)) return false;
    }
    return true;
}

/* From the circle layout onto the cell by the radial scaling, then the inset homothety. The
 * cell has kinks (at the barycenters and edge midpoints), where thin triangles straddling the
 * kink's ray can flip; then the scaling is relaxed toward the circle (r_cell → r0 + κ (r_cell −
 * r0), κ = 1, ½, ¼, 0), which at κ = 0 is the circle itself: an embedding by Floater's theorem.
 * *relax receives the step taken (0: the cell; 3: the circle; 4: not embedded even then). */
static srm_status map_onto_cell(init_work *w, uint32_t b, double r0, double scale,
                                const uint32_t *faces, uint32_t face_count, int *relax)
{
    const srm_tiling *t = w->tiling;
    uint32_t begin = t->tile_start[b], end = t->tile_start[b + 1];
    double *circle = srm_alloc_array(2 * (size_t)(end - begin) + 1, sizeof *circle);
    if (!circle) return SRM_ERR_NOMEM;
    for (uint32_t i = begin; i < end; i++)
        memcpy(circle + 2 * (size_t)(i - begin), w->rho + 2 * (size_t)t->tile_vertex[i],
               2 * sizeof *circle);
    static const double kappa[4] = {1.0, 0.5, 0.25, 0.0};
    for (int k = 0; k < 4; k++) {
        for (uint32_t i = begin; i < end; i++) {
            const double *c = circle + 2 * (size_t)(i - begin);
            double *r = w->rho + 2 * (size_t)t->tile_vertex[i];
            double cell = cell_radius(w->atlas, b, atan2(c[1], c[0]));
            double f = scale * (r0 + kappa[k] * (cell - r0)) / r0;
            r[0] = c[0] * f;
            r[1] = c[1] * f;
        }
        *relax = k;
        if (tile_embedded(w, faces, face_count)) break;
        if (k == 3) *relax = 4;
    }
    srm_free(circle);
    return SRM_OK;
}

/* Rotates a closed walk to start at the vertex of a single corner (an anchor, which keeps its
 * angle), else of any corner; scratch: n entries. */
static void start_at_corner(const init_work *w, uint32_t *walk, uint32_t n, uint32_t *scratch)
{
    uint32_t r = 0;
    while (r < n && w->corners[walk[r]] != 1)
        r++;
    if (r == n) {
        r = 0;
        while (r < n && !w->corners[walk[r]])
            r++;
    }
    if (r == 0 || r == n) return;
    for (uint32_t i = 0; i < n; i++)
        scratch[i] = walk[(i + r) % n];
    memcpy(walk, scratch, n * sizeof *walk);
}

/* How far the angle of walk[i] is from lying between its walk neighbours' (0 when it does). */
static double misplacement(const init_work *w, const uint32_t *walk, uint32_t n, uint32_t i)
{
    const double *r = w->rho + 2 * (size_t)walk[i];
    const double *p = w->rho + 2 * (size_t)walk[(i + n - 1) % n];
    const double *q = w->rho + 2 * (size_t)walk[(i + 1) % n];
    double a = atan2(r[1], r[0]), ap = atan2(p[1], p[0]), aq = atan2(q[1], q[0]);
    return fabs(wrap_angle(a - ap)) + fabs(wrap_angle(aq - a)) - fabs(wrap_angle(aq - ap));
}

/* Keeps one visit of every vertex of the walk: a vertex next to two curves near a corner, or at
 * a pinch of the loop, is visited more than once but can have one angle only. The visit kept
 * is the one whose angle fits best between its neighbours' (the first among equals). */
static uint32_t drop_repeats(init_work *w, uint32_t *walk, uint32_t n)
{
    bool repeats = false;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t v = walk[i];
        if (w->mark[v]) repeats = true;
        w->mark[v] = 1;
        w->slot[v] = SRM_NONE;
    }
    if (repeats) {
        for (uint32_t i = 0; i < n; i++) /* 1 + visits (capped) */
            if (w->mark[walk[i]] < 255) w->mark[walk[i]]++;
        for (uint32_t i = 0; i < n; i++) {
            uint32_t v = walk[i];
            if (w->mark[v] <= 2) continue;
            if (w->slot[v] == SRM_NONE ||
                misplacement(w, walk, n, i) < misplacement(w, walk, n, w->slot[v]) - 1e-12)
                w->slot[v] = i;
        }
    }
    uint32_t kept = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t v = walk[i];
        bool keep = w->mark[v] <= 2 ? true : w->slot[v] == i;
        if (keep) walk[kept++] = v;
    }
    for (uint32_t i = 0; i < kept; i++)
        w->mark[walk[i]] = 0;
    return kept;
}

/* Puts b's loop on the circle of radius r0 (in walk order, *order: see order_loop). */
static srm_status place_loop(init_work *w, uint32_t b, double r0, double *scale, int *order)
{
    uint32_t cap = fan_items(w, b) + 1;
    uint32_t *walk = srm_alloc_array(cap, sizeof *walk), *len = srm_alloc_array(cap, sizeof *len);
    double *t = srm_alloc_array(cap, sizeof *t), *val = srm_alloc_array(cap, sizeof *val);
    double *wt = srm_alloc_array(cap, sizeof *wt), *bw = srm_alloc_array(cap, sizeof *bw);
    srm_status st = SRM_OK;
    if (!walk || !len || !t || !val || !wt || !bw) {
        st = SRM_ERR_NOMEM;
    } else {
        uint32_t n = walk_loop(w, b, walk);
        if (!w->atlas->boundary[b]) start_at_corner(w, walk, n, len);
        n = drop_repeats(w, walk, n);
        *order = order_loop(w, b, walk, n, t, wt, val, bw, len);
        for (uint32_t i = 0; i < n; i++) {
            w->rho[2 * (size_t)walk[i]] = r0 * cos(t[i]);
            w->rho[2 * (size_t)walk[i] + 1] = r0 * sin(t[i]);
        }
        *scale = inset_scale(w, b, walk, n);
    }
    srm_free(walk);
    srm_free(len);
    srm_free(t);
    srm_free(val);
    srm_free(wt);
    srm_free(bw);
    return st;
}

static srm_status solve_tile(init_work *w, uint32_t b, const uint32_t *local,
                             const uint32_t *tile_faces, uint32_t tile_face_count,
                             uint32_t *free_count, int *order, int *relax)
{
    const srm_tiling *t = w->tiling;
    uint32_t begin = t->tile_start[b], end = t->tile_start[b + 1], count = 0;
    double r0 = pow(0.5, srm_atlas_radial_exponent(w->atlas, b)), scale = 1.0;
    srm_status st = place_loop(w, b, r0, &scale, order);
    if (st != SRM_OK) return st;
    for (uint32_t i = begin; i < end; i++) {
        uint8_t k = w->kind[t->tile_vertex[i]];
        count += k == KIND_FREE || k == KIND_UNMATCHED;
    }
    *free_count = count;
    uint32_t *verts = srm_alloc_array((size_t)count + 1, sizeof *verts);
    if (!verts) return SRM_ERR_NOMEM;
    count = 0;
    for (uint32_t i = begin; i < end; i++) {
        uint8_t k = w->kind[t->tile_vertex[i]];
        if (k == KIND_FREE || k == KIND_UNMATCHED) verts[count++] = t->tile_vertex[i];
    }
    tile_system s;
    memset(&s, 0, sizeof s);
    if (count > 0) {
        st = build_system(w, b, verts, count, local, &s);
        if (st == SRM_OK) st = solve_system(&s);
        if (st == SRM_OK)
            for (uint32_t i = 0; i < count; i++) {
                w->rho[2 * (size_t)verts[i]] = s.B[i];
                w->rho[2 * (size_t)verts[i] + 1] = s.B[count + i];
            }
    }
    tile_system_free(&s);
    srm_free(verts);
    if (st == SRM_OK) st = map_onto_cell(w, b, r0, scale, tile_faces, tile_face_count, relax);
    return st;
}

/* The triangles of every tile (all three vertices labelled b), CSR. */
static uint32_t tile_face_lists(const init_work *w, uint32_t *start, uint32_t *faces)
{
    uint32_t ears = 0;
    const uint32_t *label = w->tiling->label, *tri = w->topo->tri;
    uint32_t nt = w->tiling->tile_count, nf = w->topo->face_count;
    for (uint32_t f = 0; f < nf; f++) {
        uint32_t b = label[tri[3 * (size_t)f]];
        if (b != SRM_NONE && label[tri[3 * (size_t)f + 1]] == b &&
            label[tri[3 * (size_t)f + 2]] == b)
            start[b + 2]++;
    }
    for (uint32_t b = 0; b < nt; b++)
        start[b + 2] += start[b + 1];
    for (uint32_t f = 0; f < nf; f++) {
        uint32_t b = label[tri[3 * (size_t)f]];
        if (b != SRM_NONE && label[tri[3 * (size_t)f + 1]] == b &&
            label[tri[3 * (size_t)f + 2]] == b)
            faces[start[b + 1]++] = f;
        if (is_boundary_ear(w, tri + 3 * (size_t)f) && b != SRM_NONE &&
            label[tri[3 * (size_t)f + 1]] == b && label[tri[3 * (size_t)f + 2]] == b)
            ears++;
    }
    return ears;
}

static srm_status solve_tiles(init_work *w, srm_param_init_stats *stats, srm_error *err)
{
    const srm_tiling *t = w->tiling;
    uint32_t nv = w->topo->vertex_count, nt = t->tile_count;
    uint32_t *local = srm_alloc_array((size_t)nv + 1, sizeof *local);
    srm_status *status = srm_alloc_array((size_t)nt + 1, sizeof *status);
    uint32_t *free_count = srm_calloc((size_t)nt + 1, sizeof *free_count);
    int *order = srm_calloc((size_t)nt + 1, sizeof *order);
    int *relax = srm_calloc((size_t)nt + 1, sizeof *relax);
    uint32_t *face_start = srm_calloc((size_t)nt + 2, sizeof *face_start);
    uint32_t *tile_faces = srm_alloc_array((size_t)w->topo->face_count + 1, sizeof *tile_faces);
    if (!local || !status || !free_count || !order || !relax || !face_start || !tile_faces) {
        srm_free(order);
        srm_free(relax);
        srm_free(face_start);
        srm_free(tile_faces);
        srm_free(local);
        srm_free(status);
        srm_free(free_count);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the tile systems");
    }
    stats->boundary_ears = tile_face_lists(w, face_start, tile_faces);
    for (uint32_t b = 0; b < nt; b++) {
        uint32_t n = 0;
        for (uint32_t i = t->tile_start[b]; i < t->tile_start[b + 1]; i++) {
            uint32_t v = t->tile_vertex[i];
            if (w->kind[v] == KIND_FREE || w->kind[v] == KIND_UNMATCHED) local[v] = n++;
        }
    }
#pragma omp parallel for schedule(dynamic, 1)
    for (long b = 0; b < (long)nt; b++)
        status[b] =
            solve_tile(w, (uint32_t)b, local, tile_faces + face_start[b],
                       face_start[b + 1] - face_start[b], free_count + b, order + b, relax + b);
    srm_status st = SRM_OK;
    for (uint32_t b = 0; b < nt; b++) {
        stats->free_vertices += free_count[b];
        stats->solved_tiles += free_count[b] > 0;
        stats->reordered_tiles += order[b] == 1;
        stats->fallback_tiles += order[b] == 2;
        stats->relaxed_tiles += relax[b] > 0;
        stats->circle_tiles += relax[b] >= 3;
        stats->tangled_tiles += relax[b] > 3;
        if (free_count[b] > stats->largest_system) stats->largest_system = free_count[b];
        if (st == SRM_OK && status[b] != SRM_OK)
            st =
                status[b] == SRM_ERR_NOMEM
                    ? srm_fail(err, SRM_ERR_NOMEM, "out of memory solving the system of tile %u", b)
                    : srm_fail(err, SRM_ERR_NUMERIC,
                               "the mean-value system of tile %u (%u unknowns) is singular", b,
                               free_count[b]);
    }
    srm_free(local);
    srm_free(status);
    srm_free(free_count);
    srm_free(order);
    srm_free(relax);
    srm_free(face_start);
    srm_free(tile_faces);
    return st;
}

/* ---- driver ---- */

static void unmap_all(const init_work *w, srm_uv *uv, srm_param_init_stats *st)
{
    for (uint32_t v = 0; v < w->topo->vertex_count; v++) {
        if (w->kind[v] == KIND_UNUSED) {
            uv[v].face = SRM_NONE;
            uv[v].bary[0] = uv[v].bary[1] = uv[v].bary[2] = 0.0;
            continue;
        }
        unsigned flags =
            srm_chart_unmap(w->atlas, w->tiling->label[v], w->rho + 2 * (size_t)v, uv + v);
        /* tiny negative coordinates of points on fan edges are rounding; larger ones count */
        if (srm_uv_normalize(uv + v) > 1e-9 || (flags & SRM_CHART_OUTSIDE_RADIUS))
            st->outside_values++;
    }
}

srm_status srm_param_init(const srm_topo *mesh_topo, const double *positions, const srm_mvp *mvp,
                          const struct srm_tiling *tiling, const struct srm_base *base,
                          const srm_atlas *atlas, srm_uv *uv, srm_param_init_stats *stats_out,
                          srm_error *err)
{
    double t0 = srm_now();
    srm_param_init_stats local_stats;
    srm_param_init_stats *st = stats_out ? stats_out : &local_stats;
    memset(st, 0, sizeof *st);
    if (!mesh_topo || !positions || !tiling || !base || !atlas || !mvp || !uv)
        return srm_fail(err, SRM_ERR_INVALID, "srm_param_init: an argument is NULL");
    if (tiling->vertex_count != mesh_topo->vertex_count ||
        atlas->vertex_count != tiling->tile_count || mvp->vertex_count != mesh_topo->vertex_count)
        return srm_fail(
            err, SRM_ERR_INVALID,
            "srm_param_init: the mesh (%u vertices), tiling (%u vertices, %u tiles), atlas (%u "
            "base vertices) and mean-value weights (%u vertices) do not belong together",
            mesh_topo->vertex_count, tiling->vertex_count, tiling->tile_count, atlas->vertex_count,
            mvp->vertex_count);
    uint32_t nv = mesh_topo->vertex_count;
    init_work w = {mesh_topo, positions, tiling, base, atlas, mvp,  NULL,
                   NULL,      NULL,      NULL,   NULL, NULL,  NULL, NULL};
    w.kind = srm_calloc((size_t)nv + 1, sizeof *w.kind);
    w.rho = srm_calloc(2 * (size_t)nv + 1, sizeof *w.rho);
    w.inset = srm_calloc((size_t)nv + 1, sizeof *w.inset);
    w.count = srm_calloc((size_t)nv + 1, sizeof *w.count);
    w.corner = srm_calloc(2 * (size_t)nv + 1, sizeof *w.corner);
    w.corners = srm_calloc((size_t)nv + 1, sizeof *w.corners);
    w.mark = srm_calloc((size_t)nv + 1, sizeof *w.mark);
    w.slot = srm_alloc_array((size_t)nv + 1, sizeof *w.slot);
    srm_status s = SRM_OK;
    if (!w.kind || !w.rho || !w.inset || !w.count || !w.corner || !w.corners || !w.mark || !w.slot)
        s = srm_fail(err, SRM_ERR_NOMEM, "out of memory for the initial parameterization");
    st->tiles = tiling->tile_count;
    if (s == SRM_OK) {
        classify(&w, st);
        map_corners(&w);
        s = map_curves(&w, err);
    }
    if (s == SRM_OK) {
        finish_curve_vertices(&w, st);
        s = map_runs(&w, err);
    }
    if (s == SRM_OK) s = solve_tiles(&w, st, err);
    if (s == SRM_OK) unmap_all(&w, uv, st);
    srm_free(w.kind);
    srm_free(w.rho);
    srm_free(w.inset);
    srm_free(w.count);
    srm_free(w.corner);
    srm_free(w.corners);
    srm_free(w.mark);
    srm_free(w.slot);
    st->seconds = srm_now() - t0;
    return s;
}

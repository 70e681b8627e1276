/* Snapping output samples onto input vertices and edges (beyond the paper; snap.h). */
#include "sample/snap.h"

#include "core/bvh.h"
#include "core/validate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A moved grid point keeps every grid triangle around it at least this share of its area (in
 * the equilateral layout): what a lone move inside the point's Voronoi cell always keeps (the
 * cell's corners are the centroids of the grid triangles). The small slack absorbs rounding
 * at those corners. The same share is asked of each output triangle around a moved vertex on
 * the surface (against its area as resampled): the domain rule alone lets three snapped
 * corners of one triangle land on three nearly collinear input vertices where the piecewise
 * linear map bends, a sliver that faces nowhere. */
#define SNAP_MIN_AREA_SHARE (1.0 / 3.0 - 1e-9)
#define SQRT3_2 0.86602540378443865

typedef struct snap_candidate {
    double dist; /* to the nearest grid point (edge point), in grid steps (equilateral metric) */
    uint32_t id; /* input vertex (output vertex) */
} snap_candidate;

/* Faces around an output vertex: 6 (4 on the boundary) off the base vertices, which never move;
 * a larger star is not moved either. */
#define SNAP_MAX_STAR 16

typedef struct snap_state {
    const srm_refinement *ref;
    const srm_mesh *input;
    const srm_topo *input_topo;
    const srm_uv *uv;
    double radius;
    uint32_t *owner;     /* per output vertex: the input vertex it was moved onto, or SRM_NONE */
    const srm_mesh *out; /* the output, positions as moved so far */
    double *resampled;   /* its positions before snapping */
    uint32_t *source;    /* the input face under each output vertex, kept up to date */
    uint32_t *start, *faces; /* the output faces around each output vertex (CSR) */
    double *on_edge;         /* nullable: per output vertex, the grid coordinates (i, j) it was
                              * moved to on an input edge, NAN while it was not */
    double *curvature;       /* per output vertex: its resampled star's (move_gain), NAN until
                              * first needed */
    double *input_normals;   /* unit normal of each input face (srm_normal_agreement) */
    double *area2;           /* per output face: twice its resampled area, NAN until needed */
    uint8_t *moved_near;     /* per output vertex: 1 once a vertex of its star has moved */
    uint32_t *rank;          /* per output vertex: its place in the edge phase's order, or
                              * SRM_NONE (not a candidate, or decided) */
} snap_state;

/* A grid point of base face f: barycentric (n − i − j, i, j) / n. */
typedef struct grid_point {
    uint32_t i, j;
    double dist; /* from u(v), in grid steps */
} grid_point;

/* Sorts candidates listed in increasing id by distance, ties by id: a
 * stable radix sort on the bits of the distance (non-negative doubles order as their bit
 * patterns), 8 bits a pass; tmp has room for count entries. */
static void sort_by_distance(snap_candidate *cand, uint32_t count, snap_candidate *tmp)
{
    snap_candidate *from = cand, *to = tmp;
    for (unsigned shift = 0; shift < 64; shift += 8) {
        uint32_t start[257] = {0};
        for (uint32_t k = 0; k < count; k++) {
            uint64_t bits;
            double d = from[k].dist + 0.0; /* −0 → +0 */
            memcpy(&bits, &d, sizeof bits);
            start[(bits >> shift & 0xffu) + 1]++;
        }
        if (start[1] == count) continue; /* every key has this byte 0: nothing to move */
        for (int b = 0; b < 256; b++) start[b + 1] += start[b];
        for (uint32_t k = 0; k < count; k++) {
            uint64_t bits;
            double d = from[k].dist + 0.0;
            memcpy(&bits, &d, sizeof bits);
            to[start[bits >> shift & 0xffu]++] = from[k];
        }
        snap_candidate *t = from;
        from = to;
        to = t;
    }
    if (from != cand) memcpy(cand, from, count * sizeof *cand);
}

/* Distance in grid steps between barycentric grid offsets (di, dj) when the base face is laid
 * out equilateral: the metric in which every grid triangle has unit edges. */
static double grid_dist(double di, double dj)
{
    return sqrt(di * di + di * dj + dj * dj);
}

/* Which base edges of face f the grid point (i, j) lies on: bit k for half-edge 3f + k. */
static unsigned grid_edges(uint32_t n, uint32_t i, uint32_t j)
{
    return (j == 0 ? 1u : 0u) | (i + j == n ? 2u : 0u) | (i == 0 ? 4u : 0u);
}

static bool on_base_boundary(const srm_refinement *ref, uint32_t f, unsigned edges)
{
    for (unsigned k = 0; k < 3; k++)
        if ((edges >> k & 1u) && ref->base_topo->twin[3 * f + k] == SRM_NONE) return true;
    return false;
}

/* The grid points of u's base face around u (the corners of the grid rhombus holding it),
 * nearest first; returns how many. */
static unsigned grid_points_around(uint32_t n, const srm_uv *u, grid_point out[4])
{
    double ri = u->bary[1] * n, rj = u->bary[2] * n;
    double fi = floor(ri), fj = floor(rj);
    unsigned count = 0;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            double i = fi + a, j = fj + b;
            if (!(i >= 0 && j >= 0 && i + j <= n)) continue;
            grid_point g = {(uint32_t)i, (uint32_t)j, grid_dist(ri - i, rj - j)};
            unsigned k = count++;
            for (; k > 0 && out[k - 1].dist > g.dist; k--)
                out[k] = out[k - 1];
            out[k] = g;
        }
    return count;
}

static double distance2(const double a[3], const double b[3])
{
    const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

/* Whether an output vertex around w has moved, onto an input vertex or an input edge. */
static bool neighbour_moved(const snap_state *s, uint32_t w)
{
    return s->moved_near[w] != 0;
}

/* Records that w moved, for neighbour_moved of the vertices around it. Two vertices of one
 * round of the edge phase may share a neighbour: the flag is written atomically. */
static void record_move(snap_state *s, uint32_t w)
{
    for (uint32_t k = s->start[w]; k < s->start[w + 1]; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[k];
        for (int c = 0; c < 3; c++)
            if (t[c] != w) {
#pragma omp atomic write
                s->moved_near[t[c]] = 1;
            }
    }
}

/* The curvature of output vertex w's resampled star, for move_gain: the largest angle between
 * the normals of its faces over their mean edge length (opposite faces of a star have centroids
 * about one edge length apart); INFINITY when it has no edge to measure or more than
 * SNAP_MAX_STAR faces (then it is not moved). Computed once per vertex: the resampled positions
 * do not change. */
static double star_curvature(snap_state *s, uint32_t w)
{
    if (!isnan(s->curvature[w])) return s->curvature[w];
    if (s->start[w + 1] - s->start[w] > SNAP_MAX_STAR) return s->curvature[w] = INFINITY;
    const double *r = s->resampled;
    double length = 0, min_cos = 1, normal[SNAP_MAX_STAR][3];
    uint32_t spokes = 0, faces = 0, degenerate = 0;
    for (uint32_t k = s->start[w]; k < s->start[w + 1]; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[k];
        for (int c = 0; c < 3; c++)
            if (t[c] != w)
                length += srm_distance3(r + 3 * (size_t)w, r + 3 * (size_t)t[c]), spokes++;
        double *n = normal[faces];
        srm_face_normal(r, t, n);
        double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(l > 0)) { /* no normal: as if at right angles to every other face */
            degenerate++;
            continue;
        }
        n[0] /= l, n[1] /= l, n[2] /= l;
        for (uint32_t m = 0; m < faces; m++)
            min_cos =
                fmin(min_cos, n[0] * normal[m][0] + n[1] * normal[m][1] + n[2] * normal[m][2]);
        faces++;
    }
    if (degenerate && faces + degenerate > 1) min_cos = fmin(min_cos, 0);
    /* no star or no length: no move can be judged, so none pays */
    s->curvature[w] =
        spokes && length > 0 ? acos(fmax(-1.0, min_cos)) / (length / spokes) : INFINITY;
    return s->curvature[w];
}

/* What moving output vertex w (at most SNAP_MAX_STAR faces around it) to p removes less what it
 * adds; the move pays when this is >= 0. A gain below floor is returned as soon as that is
 * known, as some value below floor. It removes the tip the grid samples cut off: p's
 * distance to w's resampled star. It adds sagitta: a chord of length L on a surface of curvature
 * k stands off it by k L^2 / 8, and the move lengthens the star's edges from l0 to l1. On a
 * smooth surface that an input vertex barely leaves this keeps the grid; on a scan's noise it
 * snaps. */
static double move_gain(snap_state *s, uint32_t w, const double p[3], double floor)
{
    const double curvature = star_curvature(s, w), *r = s->resampled;
    if (!(curvature < INFINITY)) return -INFINITY;
    double growth = 0;
    for (uint32_t k = s->start[w]; k < s->start[w + 1]; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[k];
        for (int c = 0; c < 3; c++)
            if (t[c] != w)
                growth = fmax(growth, distance2(p, s->out->positions + 3 * (size_t)t[c]) -
                                          distance2(r + 3 * (size_t)w, r + 3 * (size_t)t[c]));
    }
    const double cost = curvature * growth / 8, enough = floor + cost;
    double cut2 = INFINITY;
    for (uint32_t k = s->start[w]; k < s->start[w + 1]; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[k];
        double q[3], bary[3];
        cut2 = fmin(cut2, srm_closest_point_triangle3(p, r + 3 * (size_t)t[0], r + 3 * (size_t)t[1],
                                                      r + 3 * (size_t)t[2], q, bary));
        if (enough > 0 && cut2 < enough * enough) break; /* below floor already */
    }
    return sqrt(cut2) - cost;
}

/* Twice the area of output face f as resampled (computed once: those positions do not change). */
static double resampled_area2(snap_state *s, uint32_t f)
{
    if (isnan(s->area2[f])) {
        double n[3];
        srm_face_normal(s->resampled, s->out->triangles + 3 * (size_t)f, n);
        s->area2[f] = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    return s->area2[f];
}

/* Moves output vertex w to p (on input face `face`; the caller has found that the move pays)
 * when it keeps every output triangle around it, on the surface, at SNAP_MIN_AREA_SHARE of its
 * resampled area, and leaves none turned over against the input (srm_normal_agreement, the
 * unfolding's test) unless it already was, and then no worse; otherwise leaves it where it
 * was. */
static bool try_surface_move(snap_state *s, uint32_t w, const double p[3], uint32_t face)
{
    const uint32_t first = s->start[w], count = s->start[w + 1] - first;
    if (count > SNAP_MAX_STAR) return false;
    double *x = s->out->positions + 3 * (size_t)w, old[3], moved[3];
    const uint32_t old_face = s->source[w];
    memcpy(old, x, sizeof old);
    memcpy(x, p, sizeof old);
    s->source[w] = face;
    bool keeps = true;
    for (uint32_t k = 0; k < count && keeps; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[first + k];
        double after[3];
        srm_face_normal(s->out->positions, t, after);
        const double area_before = resampled_area2(s, s->faces[first + k]);
        const double area_after =
            sqrt(after[0] * after[0] + after[1] * after[1] + after[2] * after[2]);
        /* degenerate as resampled: no area to keep, but the turn is still judged */
        if (area_before > 0 && !(area_after >= SNAP_MIN_AREA_SHARE * area_before)) keeps = false;
        const double agreement = srm_normal_agreement(after, t, s->input_normals, s->source);
        if (keeps && agreement < 0) { /* turned over: only as far as it already was */
            double before[3];
            memcpy(moved, x, sizeof moved);
            memcpy(x, old, sizeof old);
            s->source[w] = old_face;
            srm_face_normal(s->out->positions, t, before);
            keeps = !(agreement < srm_normal_agreement(before, t, s->input_normals, s->source));
            memcpy(x, moved, sizeof moved);
            s->source[w] = face;
        }
    }
    if (!keeps) {
        memcpy(x, old, sizeof old);
        s->source[w] = old_face;
    }
    return keeps;
}

/* Base point u in the grid coordinates of base face f, when u lies in f or in a face across an
 * edge of f: that face is unfolded into f's equilateral layout, where its corner opposite the
 * shared edge sits at a + b - c (a, b the shared corners, c f's third one). False otherwise. */
static bool grid_position_in(const srm_refinement *ref, uint32_t f, const srm_uv *u, double out[2])
{
    double bary[3] = {u->bary[0], u->bary[1], u->bary[2]};
    if (u->face != f) {
        const uint32_t *tf = ref->base_tri + 3 * (size_t)f,
                       *tu = ref->base_tri + 3 * (size_t)u->face;
        int third = -1;
        for (int k = 0; k < 3; k++) {
            uint32_t twin = ref->base_topo->twin[3 * (size_t)f + k];
            if (twin != SRM_NONE && twin / 3 == u->face) third = (k + 2) % 3;
        }
        if (third < 0) return false;
        bary[0] = bary[1] = bary[2] = 0;
        for (int c = 0; c < 3; c++) {
            int at = -1;
            for (int k = 0; k < 3; k++)
                if (tf[k] == tu[c] && k != third) at = k;
            for (int k = 0; k < 3; k++)
                bary[k] += (at >= 0 ? (k == at) : (k == third ? -1.0 : 1.0)) * u->bary[c];
        }
    }
    out[0] = bary[1] * ref->n, out[1] = bary[2] * ref->n;
    return true;
}

/* The twin of the one base edge (half-edge 3 face + *k) that grid point g lies on; SRM_NONE for a
 * point on no base edge, a base vertex, or the surface boundary. */
static uint32_t base_edge_twin(const srm_refinement *ref, const srm_sample_site *g, unsigned *k)
{
    const unsigned edges = grid_edges(ref->n, g->i, g->j);
    if (edges != 1u && edges != 2u && edges != 4u) return SRM_NONE; /* none, or a base vertex */
    *k = edges == 1u ? 0 : edges == 2u ? 1 : 2;
    return ref->base_topo->twin[3 * (size_t)g->face + *k];
}

/* A grid point on a base edge of its site's face, as a point of the face across that edge (in
 * *u, which holds it in the site's face); false for a point on no base edge or on the boundary. */
static bool in_face_across(const srm_refinement *ref, const srm_sample_site *g, srm_uv *u)
{
    unsigned k;
    const uint32_t twin = base_edge_twin(ref, g, &k);
    if (twin == SRM_NONE) return false;
    const uint32_t *from = ref->base_tri + 3 * (size_t)g->face,
                   *to = ref->base_tri + 3 * (size_t)(twin / 3);
    srm_uv across = {twin / 3, {0, 0, 0}};
    for (int c = 0; c < 3; c++)
        for (int d = 0; d < 3; d++)
            if (to[d] == from[c]) across.bary[d] = u->bary[c]; /* the shared corners carry it all */
    *u = across;
    return true;
}

/* Output vertex x's position now in the equilateral layout of base face f (grid units): its grid
 * point, or u of the input vertex it was moved onto, or the point of the input edge it was moved
 * onto (kept in its grid point's face); a face across an edge of f is unfolded into it
 * (grid_position_in); a point still in place on a base edge of a third face is taken as a point
 * of the face across that edge. False when the position lies in no such face (a neighbour that
 * moved into a third face, next to a base vertex); the move is then refused. */
static bool layout_position(const snap_state *s, uint32_t f, uint32_t x, double xy[2])
{
    const srm_sample_site *g = &s->ref->site[x];
    const double n = s->ref->n;
    const bool on_edge = s->on_edge && !isnan(s->on_edge[2 * (size_t)x]);
    if (g->face == f && s->owner[x] == SRM_NONE && !on_edge) { /* most neighbours: in place */
        xy[0] = g->i + 0.5 * g->j, xy[1] = SQRT3_2 * g->j;
        return true;
    }
    if (x < s->ref->base_vertex_count) /* never moves; its site may be any face around it */
        for (int k = 0; k < 3; k++)
            if (s->ref->base_tri[3 * (size_t)f + k] == x) {
                xy[0] = k == 1 ? n : k == 2 ? 0.5 * n : 0, xy[1] = k == 2 ? SQRT3_2 * n : 0;
                return true;
            }
    srm_uv at;
    if (s->owner[x] != SRM_NONE) {
        at = s->uv[s->owner[x]];
    } else {
        double i = g->i, j = g->j; /* k / n is exact: n is a power of two */
        if (on_edge) i = s->on_edge[2 * (size_t)x], j = s->on_edge[2 * (size_t)x + 1];
        at = (srm_uv){g->face, {(n - i - j) / n, i / n, j / n}};
    }
    double ij[2];
    if (!grid_position_in(s->ref, f, &at, ij) &&
        (s->owner[x] != SRM_NONE || on_edge || !in_face_across(s->ref, g, &at) ||
         !grid_position_in(s->ref, f, &at, ij)))
        return false;
    xy[0] = ij[0] + 0.5 * ij[1], xy[1] = SQRT3_2 * ij[1];
    return true;
}

/* Whether moving output vertex w to grid coordinates `target` of base face f (the face of its
 * grid point) keeps every output triangle around it, with its neighbours where they are now, at
 * SNAP_MIN_AREA_SHARE of a grid triangle's area in f's equilateral layout; for a point on a base
 * edge the triangles in the face across are unfolded into that layout. */
static bool star_keeps_area(const snap_state *s, uint32_t w, uint32_t f, const double target[2])
{
    const double min_area = SNAP_MIN_AREA_SHARE * 0.5 * SQRT3_2; /* grid triangle: sqrt(3)/4 */
    const double px = target[0] + 0.5 * target[1], py = SQRT3_2 * target[1];
    if (s->start[w + 1] - s->start[w] > SNAP_MAX_STAR) return false;
    const srm_sample_site *g = &s->ref->site[w];
    /* No neighbour moved: a move by at most 1/sqrt(3) brings w at most 2/3 of the altitude
     * (sqrt(3)/2) closer to the opposite edge of each grid triangle, which keeps a third of it
     * (the lattice is regular across a base edge too, in the unfolded layout). */
    if (grid_dist(target[0] - g->i, target[1] - g->j) <= SRM_SNAP_ALL && !neighbour_moved(s, w))
        return true;
    uint32_t id[2 * SNAP_MAX_STAR], known = 0; /* each neighbour is in two triangles: once */
    double at[2 * SNAP_MAX_STAR][2];
    for (uint32_t k = s->start[w]; k < s->start[w + 1]; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[k];
        const int c = t[0] == w ? 0 : t[1] == w ? 1 : 2;
        const double *corner[2];
        for (int e = 0; e < 2; e++) {
            const uint32_t x = t[(c + 1 + e) % 3];
            uint32_t m = 0;
            while (m < known && id[m] != x)
                m++;
            if (m == known) {
                if (!layout_position(s, f, x, at[m])) return false;
                id[known++] = x;
            }
            corner[e] = at[m];
        }
        const double *a = corner[0], *b = corner[1];
        double area = 0.5 * ((a[0] - px) * (b[1] - py) - (a[1] - py) * (b[0] - px));
        if (!(area >= min_area)) return false;
    }
    return true;
}

/* Moves grid point g of v's face onto v when it may (nearest: g is v's nearest one); returns
 * whether it did. A point on a base edge moves only for an input vertex whose nearest grid
 * point it is, and only while its neighbours (in two faces) stay: then it stays inside its
 * Voronoi cell. An interior point moves when the area rule holds around it. */
static bool try_vertex_move(snap_state *s, uint32_t v, const grid_point *g, bool nearest,
                            uint32_t *w)
{
    uint32_t f = s->uv[v].face, n = s->ref->n;
    unsigned edges = grid_edges(n, g->i, g->j);
    if (edges == 3u || edges == 5u || edges == 6u) return false; /* a base vertex: fixed */
    if (on_base_boundary(s->ref, f, edges) != srm_topo_is_boundary_vertex(s->input_topo, v))
        return false;
    *w = srm_refine_vertex(s->ref, f, g->i, g->j);
    if (s->owner[*w] != SRM_NONE) return false;
    const double target[2] = {s->uv[v].bary[1] * n, s->uv[v].bary[2] * n};
    bool domain_ok = edges ? nearest && !neighbour_moved(s, *w) : star_keeps_area(s, *w, f, target);
    const double *p = s->input->positions + 3 * (size_t)v;
    return domain_ok && move_gain(s, *w, p, 0) >= 0 &&
           try_surface_move(s, *w, p, srm_he_face(s->input_topo->out[v]));
}

/* Moves the grid point nearest to u(v) that may move, within the radius; returns it or
 * SRM_NONE. */
static uint32_t snap_one(snap_state *s, uint32_t v)
{
    grid_point around[4];
    unsigned count = grid_points_around(s->ref->n, &s->uv[v], around);
    for (unsigned k = 0; k < count && around[k].dist <= s->radius; k++) {
        uint32_t w;
        if (try_vertex_move(s, v, &around[k], k == 0, &w)) {
            s->owner[w] = v;
            record_move(s, w);
            return w;
        }
    }
    return SRM_NONE;
}

static uint32_t collect(const snap_state *s, uint32_t vertex_count, snap_candidate *cand)
{
    uint32_t count = 0;
    if (!(s->radius > 0)) return 0; /* off: not even exact hits (edges may still be asked for) */
    for (uint32_t v = 0; v < vertex_count; v++) {
        if (s->input_topo->out[v] == SRM_NONE || s->uv[v].face == SRM_NONE) continue;
        grid_point around[4];
        if (grid_points_around(s->ref->n, &s->uv[v], around) == 0 || !(around[0].dist <= s->radius))
            continue;
        cand[count++] = (snap_candidate){around[0].dist, v};
    }
    return count;
}

/* A move of a grid point onto an input edge. */
typedef struct edge_move {
    double dist;      /* in grid steps, INFINITY when there is none */
    double target[2]; /* grid coordinates in the point's face (its site's) */
    double p[3];      /* the point of the edge */
    double gain;      /* move_gain of the move, NAN when not computed (a lone edge) */
} edge_move;

/* Whether grid coordinates t of the site's face lie in that face or, for a site on one base edge
 * of it (not a base vertex, not the boundary), in the face across that edge, unfolded: such a
 * point's star spans both faces, and a crease just across the edge is its to take. */
static bool target_in_reach(const srm_refinement *ref, const srm_sample_site *g, const double t[2])
{
    const double n = ref->n, b[3] = {n - t[0] - t[1], t[0], t[1]};
    if (b[0] >= 0 && b[1] >= 0 && b[2] >= 0) return true;
    unsigned k;
    if (base_edge_twin(ref, g, &k) == SRM_NONE) return false;
    const unsigned zero = (k + 2) % 3; /* the coordinate that is 0 on that edge */
    /* in the unfolded face, the coordinates are b[zero + 1] + b[zero], b[zero + 2] + b[zero]
     * and −b[zero] (its far corner sits at a + b − c) */
    return b[(zero + 1) % 3] + b[zero] >= 0 && b[(zero + 2) % 3] + b[zero] >= 0;
}

/* The move of grid point w onto an edge of input face t within radius grid steps (the
 * nearest point of each edge, in the equilateral metric of w's face, with t unfolded into it
 * when it reaches across a base edge; only points target_in_reach are taken). An edge counts
 * when both its ends can be laid out, even if t's third corner lies in a third base face: on
 * 3holes a crease edge 4.7 grid steps long had no output vertex on it for that reason. Of
 * several, the one that gains most (move_gain): near a corner of the face the nearest edge need
 * not be the crease. */
static edge_move edge_move_onto(snap_state *s, uint32_t w, uint32_t t, double radius)
{
    const srm_sample_site *g = &s->ref->site[w];
    const uint32_t *tri = s->input->triangles + 3 * (size_t)t;
    edge_move best = {INFINITY, {0, 0}, {0, 0, 0}, NAN};
    double corner[3][2];
    bool placed[3];
    unsigned count = 0;
    for (int k = 0; k < 3; k++)
        placed[k] = grid_position_in(s->ref, g->face, &s->uv[tri[k]], corner[k]);
    for (int k = 0; k < 3; k++) {
        if (!placed[k] || !placed[(k + 1) % 3]) continue; /* a corner in a third base face */
        const double *p = corner[k], *q = corner[(k + 1) % 3];
        double di = q[0] - p[0], dj = q[1] - p[1], ei = g->i - p[0], ej = g->j - p[1];
        double len2 = grid_dist(di, dj) * grid_dist(di, dj);
        if (!(len2 > 0)) continue;
        /* projection in the equilateral metric: <e, d> = ei di + (ei dj + ej di) / 2 + ej dj */
        double x = (ei * di + 0.5 * (ei * dj + ej * di) + ej * dj) / len2;
        x = x < 0 ? 0 : x > 1 ? 1 : x;
        edge_move m = {grid_dist(p[0] + x * di - g->i, p[1] + x * dj - g->j),
                       {p[0] + x * di, p[1] + x * dj},
                       {0, 0, 0},
                       NAN};
        if (!(m.dist <= radius) || !target_in_reach(s->ref, g, m.target)) continue;
        for (int c = 0; c < 3; c++)
            m.p[c] = (1 - x) * s->input->positions[3 * (size_t)tri[k] + c] +
                     x * s->input->positions[3 * (size_t)tri[(k + 1) % 3] + c];
        if (count++ == 0) { /* a lone edge needs no gain to be chosen */
            best = m;
            continue;
        }
        if (count == 2) best.gain = move_gain(s, w, best.p, -INFINITY);
        m.gain = move_gain(s, w, m.p, best.gain);
        if (m.gain > best.gain) best = m;
    }
    return best;
}

/* Output vertices that snapping onto a vertex left where they were, off the base vertices and
 * the surface boundary, within radius of an edge of their input face: candidates for moving onto
 * that edge. A point on a base edge moves within the face of its site or the face across, laid
 * out in the site's face with the triangles across unfolded for the area rule. Found in
 * parallel (each vertex writes only its own slots: cand[w], its star curvature) and then listed
 * in vertex order. */
static uint32_t collect_edge_candidates(snap_state *s, double radius, snap_candidate *cand)
{
    const uint32_t n = s->ref->n, first = s->ref->base_vertex_count;
    const uint32_t nv = (uint32_t)s->out->vertex_count;
#pragma omp parallel for schedule(dynamic, 1024)
    for (uint32_t w = first; w < nv; w++) {
        const srm_sample_site *g = &s->ref->site[w];
        const unsigned edges = grid_edges(n, g->i, g->j);
        cand[w] = (snap_candidate){INFINITY, w};
        if (s->owner[w] != SRM_NONE || (edges && on_base_boundary(s->ref, g->face, edges)) ||
            s->source[w] == SRM_NONE || s->start[w + 1] - s->start[w] > SNAP_MAX_STAR)
            continue;
        edge_move m = edge_move_onto(s, w, s->source[w], radius);
        if (m.dist <= radius) cand[w].dist = m.dist;
    }
    uint32_t count = 0;
    for (uint32_t w = first; w < nv; w++)
        if (cand[w].dist <= radius) cand[count++] = cand[w];
    return count;
}

/* Moves w onto an edge of its input face when that is in reach and passes the rules of the
 * vertex moves; returns whether it moved. It reads and writes w's star only. */
static bool snap_one_onto_edge(snap_state *s, uint32_t w, double radius)
{
    const uint32_t t = s->source[w];
    const srm_sample_site *g = &s->ref->site[w];
    edge_move m = edge_move_onto(s, w, t, radius); /* neighbours may have moved */
    if (!(m.dist <= radius) || !star_keeps_area(s, w, g->face, m.target) ||
        !((isnan(m.gain) ? move_gain(s, w, m.p, 0) : m.gain) >= 0) ||
        !try_surface_move(s, w, m.p, t))
        return false;
    s->on_edge[2 * (size_t)w] = m.target[0], s->on_edge[2 * (size_t)w + 1] = m.target[1];
    record_move(s, w);
    return true;
}

/* Whether no neighbour of w that comes before it in the order is still undecided. */
static bool first_among_neighbours(const snap_state *s, uint32_t w)
{
    const uint32_t r = s->rank[w];
    for (uint32_t k = s->start[w]; k < s->start[w + 1]; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[k];
        for (int c = 0; c < 3; c++)
            if (s->rank[t[c]] < r) return false; /* SRM_NONE (decided) is never below */
    }
    return true;
}

/* Moves the candidates onto an edge of their input face, nearest first, with the same result
 * as one sequential pass in that order, but in rounds that run in parallel: a candidate is
 * decided once every neighbour before it in the order is decided, and then no neighbour after
 * it is (they wait for it), so it sees what the sequential pass would. The candidates of one
 * round are not neighbours, and a decision reads and writes its own star only, so they do not
 * interfere. sort_tmp and pending: room for count entries. Returns how many moved. */
static uint32_t snap_onto_edges(snap_state *s, double radius, snap_candidate *cand,
                                snap_candidate *sort_tmp, uint32_t *pending)
{
    uint32_t count = collect_edge_candidates(s, radius, cand), moved = 0;
    sort_by_distance(cand, count, sort_tmp);
    for (uint32_t k = 0; k < count; k++) {
        s->rank[cand[k].id] = k;
        pending[k] = cand[k].id;
    }
    uint8_t *ready = (uint8_t *)cand; /* the distances are no longer needed */
    while (count > 0) {
#pragma omp parallel for schedule(dynamic, 512)
        for (uint32_t k = 0; k < count; k++)
            ready[k] = first_among_neighbours(s, pending[k]);
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : moved)
        for (uint32_t k = 0; k < count; k++)
            if (ready[k]) moved += snap_one_onto_edge(s, pending[k], radius);
        uint32_t left = 0;
        for (uint32_t k = 0; k < count; k++) {
            if (ready[k])
                s->rank[pending[k]] = SRM_NONE;
            else
                pending[left++] = pending[k];
        }
        count = left;
    }
    return moved;
}

srm_status srm_snap_samples(const srm_refinement *ref, const srm_mesh *input,
                            const srm_topo *input_topo, const srm_uv *uv, uint32_t vertex_count,
                            double radius, double edge_radius, srm_mesh *out, uint32_t *source,
                            srm_snap_stats *stats, srm_error *err)
{
    memset(stats, 0, sizeof *stats);
    snap_state s = {.ref = ref,
                    .input = input,
                    .input_topo = input_topo,
                    .uv = uv,
                    .radius = radius,
                    .out = out,
                    .source = source};
    const bool edges = edge_radius > 0;
    size_t slots = edges && out->vertex_count > vertex_count ? out->vertex_count : vertex_count;
    snap_candidate *cand = srm_alloc_array(slots ? slots : 1, sizeof *cand);
    snap_candidate *sort_tmp = srm_alloc_array(slots ? slots : 1, sizeof *sort_tmp);
    s.owner = srm_alloc_array(out->vertex_count, sizeof *s.owner);
    s.resampled = srm_alloc_array(out->vertex_count, 3 * sizeof *s.resampled);
    s.curvature = srm_alloc_array(out->vertex_count, sizeof *s.curvature);
    s.input_normals =
        srm_alloc_array(input->face_count ? input->face_count : 1, 3 * sizeof(double));
    s.area2 = srm_alloc_array(out->face_count ? out->face_count : 1, sizeof *s.area2);
    s.moved_near = srm_calloc(out->vertex_count ? out->vertex_count : 1, 1);
    uint32_t *pending = NULL;
    if (edges) {
        s.on_edge = srm_alloc_array(out->vertex_count, 2 * sizeof *s.on_edge);
        s.rank = srm_alloc_array(out->vertex_count, sizeof *s.rank);
        pending = srm_alloc_array(out->vertex_count, sizeof *pending);
    }
    srm_status st = cand && sort_tmp && s.owner && s.resampled && s.curvature && s.input_normals &&
                            s.area2 && s.moved_near && (!edges || (s.on_edge && s.rank && pending))
                        ? srm_mesh_vertex_faces(out, &s.start, &s.faces, NULL)
                        : SRM_ERR_NOMEM;
    if (st == SRM_OK) {
        /* in parallel: the first touch of these fresh pages is most of their cost */
        const int64_t nv = (int64_t)out->vertex_count, nf = (int64_t)out->face_count;
#pragma omp parallel for schedule(static)
        for (int64_t w = 0; w < nv; w++) {
            s.owner[w] = SRM_NONE, s.curvature[w] = NAN;
            memcpy(s.resampled + 3 * w, out->positions + 3 * w, 3 * sizeof *s.resampled);
            if (edges) s.on_edge[2 * w] = s.on_edge[2 * w + 1] = NAN, s.rank[w] = SRM_NONE;
        }
#pragma omp parallel for schedule(static)
        for (int64_t f = 0; f < nf; f++)
            s.area2[f] = NAN;
        srm_face_unit_normals(input, s.input_normals);
        uint32_t count = collect(&s, vertex_count, cand);
        sort_by_distance(cand, count, sort_tmp);
        for (uint32_t k = 0; k < count; k++) {
            if (snap_one(&s, cand[k].id) != SRM_NONE) stats->snapped++;
        }
        stats->candidates = count;
        if (edges)
            stats->snapped_to_edges = snap_onto_edges(&s, edge_radius, cand, sort_tmp, pending);
    }
    srm_free(cand);
    srm_free(sort_tmp);
    srm_free(s.owner);
    srm_free(s.resampled);
    srm_free(s.start);
    srm_free(s.faces);
    srm_free(s.on_edge);
    srm_free(s.curvature);
    srm_free(s.input_normals);
    srm_free(s.area2);
    srm_free(s.moved_near);
    srm_free(s.rank);
    srm_free(pending);
    if (st != SRM_OK) return srm_fail(err, st, "out of memory for snapping the samples");
    return SRM_OK;
}

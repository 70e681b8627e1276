/* Unfolding the resampled mesh (see unfold.h). */
#include "unfold.h"

#include "core/bvh.h"
#include "core/topo.h"
#include "core/validate.h"

#include <math.h>
#include <string.h>

#define SRM_UNFOLD_ROUNDS 20
/* Rounds without fewer folds after which the rest are given up: moves that only make a fold
 * shallower can go on for every remaining round (on max-planck at level 5, 14 rounds of about
 * 8 such moves each left its 21 folds as they were, 0.4 s). */
#define SRM_UNFOLD_STALL 4
#define SRM_UNFOLD_PATCH_RINGS 8
/* A patch folded deeper than this (about as many faces turned right over) is a cluster: see
 * unfold_round. 8, 16, 32, 64: a thin torus (@torus:1,0.01, level 3) 11, 19, 45, 56 s (55 s
 * without); max-planck level 5 with seeds 1 and 2 leaves 7 and 40, 7 and 35, 7 and 34, 7
 * and 34 folds (7 and 34 without). */
#define SRM_UNFOLD_CLUSTER 16.0

/* The sum of the cosines between output face f's normal and the normals of its vertices'
 * source triangles: f is folded when it is negative (one without sources gives 0 and does not
 * count). A face of zero area (srm_face_has_zero_area: two samples on one point, three on one
 * line, where samples no chart covered fell back onto the nearest chart boundary) has no
 * normal; it counts as a fold of depth 1, so that its vertices are moved apart like a fold's. */
static double agreement(const srm_mesh *in, const srm_mesh *out, const uint32_t *source, size_t f)
{
    const uint32_t *t = out->triangles + 3 * f;
    if (srm_face_has_zero_area(out->positions, t)) return -1.0;
    return srm_face_agreement(out->positions, t, in, source);
}

static bool folded(const srm_mesh *in, const srm_mesh *out, const uint32_t *source, size_t f)
{
    return agreement(in, out, source, f) < 0.0;
}

/* Faces around each output vertex (CSR), and which vertices lie on the surface boundary. */
typedef struct adjacency {
    uint32_t *start, *face;
    uint8_t *boundary;
} adjacency;

static void adjacency_free(adjacency *a)
{
    srm_free(a->start);
    srm_free(a->face);
    srm_free(a->boundary);
}

/* A vertex is on the boundary when the faces around it do not close a fan: some neighbour
 * occurs in only one of them. */
static void mark_boundary(const srm_mesh *out, adjacency *a, uint32_t v)
{
    for (uint32_t i = a->start[v]; i < a->start[v + 1] && !a->boundary[v]; i++) {
        const uint32_t *t = out->triangles + 3 * (size_t)a->face[i];
        for (int k = 0; k < 3; k++) {
            uint32_t w = t[k], seen = 0;
            if (w == v) continue;
            for (uint32_t j = a->start[v]; j < a->start[v + 1]; j++) {
                const uint32_t *s = out->triangles + 3 * (size_t)a->face[j];
                seen += s[0] == w || s[1] == w || s[2] == w;
            }
            if (seen < 2) a->boundary[v] = 1;
        }
    }
}

static bool adjacency_build(const srm_mesh *out, adjacency *a)
{
    a->boundary = srm_calloc(out->vertex_count + 1, 1);
    return a->boundary && srm_mesh_vertex_faces(out, &a->start, &a->face, NULL) == SRM_OK;
}

/* How deep the faces around v are folded: the sum of their negative agreements (0: none). */
static double fold_depth(const srm_mesh *in, const srm_mesh *out, const uint32_t *source,
                         const adjacency *a, uint32_t v)
{
    double d = 0.0;
    for (uint32_t i = a->start[v]; i < a->start[v + 1]; i++) d += fmin(0.0, agreement(in, out, source, a->face[i]));
    return d;
}

/* The centroid of v's neighbours (each counted once per face it shares with v) projected onto
 * the input; false when v has no face or the input none. */
static bool relaxed_point(const srm_bvh3 *bvh, const srm_mesh *out, const adjacency *a, uint32_t v,
                          srm_bvh3_hit *hit)
{
    double c[3] = {0.0, 0.0, 0.0};
    uint32_t m = 0;
    for (uint32_t i = a->start[v]; i < a->start[v + 1]; i++) {
        const uint32_t *t = out->triangles + 3 * (size_t)a->face[i];
        for (int k = 0; k < 3; k++) {
            if (t[k] == v) continue;
            for (int d = 0; d < 3; d++) c[d] += out->positions[3 * (size_t)t[k] + d];
            m++;
        }
    }
    if (!m) return false;
    for (int d = 0; d < 3; d++) c[d] /= (double)m;
    return srm_bvh3_closest(bvh, c, INFINITY, hit);
}

/* Whether v, now away from `sampled` (the point of the input where it was resampled, before
 * any move), cuts off part of the surface: the displacement's component along the normal of
 * the faces now around v exceeds SRM_UNFOLD_CUT times their mean edge length. Sliding along
 * the surface is what opens a fold; relaxing towards the neighbours' centroid at a thin tip (an
 * ear) would instead pull its vertices down to its base and shave it off. Measured from the
 * resampled position, so that many small moves cannot add up to a cut either. */
#define SRM_UNFOLD_CUT 0.5
static bool cuts_off(const srm_mesh *out, const adjacency *a, uint32_t v, const double sampled[3])
{
    double n[3] = {0.0, 0.0, 0.0}, len = 0.0;
    uint32_t edges = 0;
    for (uint32_t i = a->start[v]; i < a->start[v + 1]; i++) {
        const uint32_t *t = out->triangles + 3 * (size_t)a->face[i];
        double fn[3];
        srm_face_normal(out->positions, t, fn);
        for (int d = 0; d < 3; d++) n[d] += fn[d];
        const double *p[3];
        for (int k = 0; k < 3; k++) p[k] = out->positions + 3 * (size_t)t[k];
        for (int k = 0; k < 3; k++) {
            const double *q = p[k], *r = p[(k + 1) % 3];
            len += sqrt((q[0] - r[0]) * (q[0] - r[0]) + (q[1] - r[1]) * (q[1] - r[1]) + (q[2] - r[2]) * (q[2] - r[2]));
            edges++;
        }
    }
    double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!edges || !(nn > 0.0)) return false;
    const double *x = out->positions + 3 * (size_t)v;
    double h = fabs(n[0] * (sampled[0] - x[0]) + n[1] * (sampled[1] - x[1]) + n[2] * (sampled[2] - x[2])) / nn;
    return h > SRM_UNFOLD_CUT * len / edges;
}

/* Moves v to the centroid of its neighbours projected onto the input; kept when the faces
 * around v are folded less deeply (a cluster of folds may need several moves before one of its
 * faces turns over). */
static bool relax_vertex(const srm_mesh *in, const srm_bvh3 *bvh, srm_mesh *out, uint32_t *source,
                         const adjacency *a, const double *sampled, uint32_t v)
{
    srm_bvh3_hit hit;
    if (!relaxed_point(bvh, out, a, v, &hit)) return false;
    const double before = fold_depth(in, out, source, a, v);
    const uint32_t old_source = source[v];
    double old[3];
    memcpy(old, out->positions + 3 * (size_t)v, sizeof old);
    memcpy(out->positions + 3 * (size_t)v, hit.point, sizeof old);
    source[v] = hit.face;
    if (fold_depth(in, out, source, a, v) > before && !cuts_off(out, a, v, sampled + 3 * (size_t)v))
        return true;
    memcpy(out->positions + 3 * (size_t)v, old, sizeof old);
    source[v] = old_source;
    return false;
}

/* Twice the smallest and the mean area of the faces around v. */
static void star_areas(const srm_mesh *out, const adjacency *a, uint32_t v, double *min2, double *mean2)
{
    double lo = INFINITY, sum = 0.0;
    for (uint32_t i = a->start[v]; i < a->start[v + 1]; i++) {
        double n[3];
        srm_face_normal(out->positions, out->triangles + 3 * (size_t)a->face[i], n);
        double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        lo = fmin(lo, l), sum += l;
    }
    *min2 = lo;
    *mean2 = a->start[v + 1] > a->start[v] ? sum / (a->start[v + 1] - a->start[v]) : 0.0;
}

/* The mean length of the edges from v to its neighbours (0 when it has none). */
static double spoke_length(const srm_mesh *out, const adjacency *a, uint32_t v)
{
    double len = 0.0;
    uint32_t spokes = 0;
    for (uint32_t i = a->start[v]; i < a->start[v + 1]; i++)
        for (int k = 0; k < 3; k++) {
            const uint32_t w = out->triangles[3 * (size_t)a->face[i] + k];
            if (w != v) len += srm_distance3(out->positions + 3 * (size_t)v, out->positions + 3 * (size_t)w), spokes++;
        }
    return spokes ? len / spokes : 0.0;
}

/* Two unit vectors spanning the plane of input face f; false when f is degenerate. */
static bool face_plane(const srm_mesh *in, uint32_t f, double t1[3], double t2[3])
{
    double n[3];
    srm_face_normal(in->positions, in->triangles + 3 * (size_t)f, n);
    const double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(nl > 0.0)) return false;
    for (int d = 0; d < 3; d++) n[d] /= nl;
    /* n × (the coordinate axis least aligned with n, of x and y), then n × t1 */
    const bool x_across = fabs(n[0]) < 0.6;
    t1[0] = x_across ? 0.0 : -n[2], t1[1] = x_across ? n[2] : 0.0, t1[2] = x_across ? -n[1] : n[0];
    const double tl = sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
    for (int d = 0; d < 3; d++) t1[d] /= tl;
    t2[0] = n[1] * t1[2] - n[2] * t1[1], t2[1] = n[2] * t1[0] - n[0] * t1[2], t2[2] = n[0] * t1[1] - n[1] * t1[0];
    return true;
}

/* Whether the input folds back on itself under v's star: a face v or a neighbour was sampled
 * from meets a face across one of its edges at more than 120° (a flap, a spike's tip). There
 * the output's fold follows the input's, and opening it would drop that part of the surface. */
#define SEARCH_INPUT_FOLD_COS (-0.5)
static bool input_folds_under(const srm_mesh *in, const srm_topo *in_topo, const srm_mesh *out,
                              const uint32_t *source, const adjacency *a, uint32_t v)
{
    for (uint32_t i = a->start[v]; i < a->start[v + 1]; i++)
        for (int k = 0; k < 3; k++) {
            const uint32_t f = source[out->triangles[3 * (size_t)a->face[i] + k]];
            if (f == SRM_NONE) continue;
            double n[3];
            srm_face_normal(in->positions, in->triangles + 3 * (size_t)f, n);
            for (int e = 0; e < 3; e++) {
                const uint32_t o = in_topo->twin[3 * f + (uint32_t)e];
                if (o == SRM_NONE) continue;
                double m[3];
                srm_face_normal(in->positions, in->triangles + 3 * (size_t)srm_he_face(o), m);
                const double nm = n[0] * m[0] + n[1] * m[1] + n[2] * m[2];
                const double ll = sqrt((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) * (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]));
                /* convex: the far corner of the face across lies below f's plane */
                const double *p = in->positions + 3 * (size_t)in_topo->tri[3 * f + (uint32_t)e];
                const double *q = in->positions + 3 * (size_t)in_topo->tri[srm_he_prev(o)];
                const double below = n[0] * (q[0] - p[0]) + n[1] * (q[1] - p[1]) + n[2] * (q[2] - p[2]);
                if (ll > 0.0 && nm < SEARCH_INPUT_FOLD_COS * ll && below < 0.0) return true;
            }
        }
    return false;
}

/* Where moving v to its neighbours' centroid does not open its folds (next to a crease of the
 * input the centroid lies inside the solid, and its closest point of the surface may be on the
 * crease's wrong side; at a tangle the centroid itself is on the wrong side), points around v
 * are tried: rings in the plane of v's source face, SEARCH_RADII times the star's mean edge
 * length away in SEARCH_DIRECTIONS directions, each projected onto the input. v goes to the
 * one where its faces are folded least, when that is less than now, no face around v falls
 * below SEARCH_MIN_AREA of their mean area (degenerate faces do not count as folded) and v does
 * not cut off part of the surface (cuts_off); not where the input itself folds back
 * (input_folds_under). At level 5 with the default options this leaves 5 of the horse's 34
 * resampled folds (18 with the relaxations alone), 2 of the bunny's 21 (5) and 7 of
 * max-planck's 217 (11); the search without that last rule opened max-planck's folds but
 * shaved a flap of its input (max error 0.247 % → 0.345 %). */
#define SEARCH_MIN_AREA 0.2
#define SEARCH_DIRECTIONS 12
static const double SEARCH_RADII[] = {0.15, 0.3, 0.5, 0.75};

static bool search_vertex(const srm_mesh *in, const srm_topo *in_topo, const srm_bvh3 *bvh, srm_mesh *out,
                          uint32_t *source, const adjacency *a, const double *sampled, uint32_t v)
{
    double *x = out->positions + 3 * (size_t)v, old[3], t1[3], t2[3];
    const uint32_t old_source = source[v];
    const double len = spoke_length(out, a, v);
    if (old_source == SRM_NONE || !(len > 0.0) || !face_plane(in, old_source, t1, t2) ||
        input_folds_under(in, in_topo, out, source, a, v))
        return false;
    memcpy(old, x, sizeof old);
    double best = fold_depth(in, out, source, a, v), best_point[3];
    uint32_t best_face = SRM_NONE;
    for (size_t r = 0; r < sizeof SEARCH_RADII / sizeof *SEARCH_RADII; r++)
        for (int j = 0; j < SEARCH_DIRECTIONS; j++) {
            const double angle = 2.0 * 3.14159265358979323846 * j / SEARCH_DIRECTIONS;
            const double c = SEARCH_RADII[r] * len * cos(angle), s = SEARCH_RADII[r] * len * sin(angle);
            double q[3] = {old[0] + c * t1[0] + s * t2[0], old[1] + c * t1[1] + s * t2[1], old[2] + c * t1[2] + s * t2[2]};
            srm_bvh3_hit hit;
            if (!srm_bvh3_closest(bvh, q, INFINITY, &hit)) continue;
            memcpy(x, hit.point, sizeof old);
            source[v] = hit.face;
            const double depth = fold_depth(in, out, source, a, v);
            if (!(depth > best)) continue;
            double min2, mean2;
            star_areas(out, a, v, &min2, &mean2);
            if (min2 < SEARCH_MIN_AREA * mean2 || cuts_off(out, a, v, sampled + 3 * (size_t)v)) continue;
            best = depth, best_face = hit.face;
            memcpy(best_point, hit.point, sizeof best_point);
        }
    memcpy(x, best_face == SRM_NONE ? old : best_point, sizeof old);
    source[v] = best_face == SRM_NONE ? old_source : best_face;
    return best_face != SRM_NONE;
}

/* Scratch of the patch relaxation. */
typedef struct patch {
    uint32_t *mark, *face_mark, stamp; /* V, F */
    uint32_t *vertex, *face, nv, nf;   /* the patch and the faces touching it */
    double *saved;                     /* 3 per patch vertex */
    uint32_t *saved_source;
    srm_bvh3_hit *hit;
    double depth; /* patch_depth before the last relaxation */
} patch;

static void patch_free(patch *p)
{
    srm_free(p->mark);
    srm_free(p->face_mark);
    srm_free(p->vertex);
    srm_free(p->face);
    srm_free(p->saved);
    srm_free(p->saved_source);
    srm_free(p->hit);
}

static bool patch_init(patch *p, const srm_mesh *out)
{
    memset(p, 0, sizeof *p);
    p->mark = srm_calloc(out->vertex_count + 1, sizeof *p->mark);
    p->face_mark = srm_calloc(out->face_count + 1, sizeof *p->face_mark);
    p->vertex = srm_alloc_array(out->vertex_count + 1, sizeof *p->vertex);
    p->face = srm_alloc_array(out->face_count + 1, sizeof *p->face);
    p->saved = srm_alloc_array(out->vertex_count + 1, 3 * sizeof *p->saved);
    p->saved_source = srm_alloc_array(out->vertex_count + 1, sizeof *p->saved_source);
    p->hit = srm_alloc_array(out->vertex_count + 1, sizeof *p->hit);
    return p->mark && p->face_mark && p->vertex && p->face && p->saved && p->saved_source && p->hit;
}

/* The vertices within `rings` rings of face f, and the faces touching them. */
static void patch_collect(patch *p, const srm_mesh *out, const adjacency *a, size_t f, uint32_t rings)
{
    p->stamp++;
    p->nv = p->nf = 0;
    for (int k = 0; k < 3; k++) {
        uint32_t v = out->triangles[3 * f + k];
        if (p->mark[v] != p->stamp) p->mark[v] = p->stamp, p->vertex[p->nv++] = v;
    }
    for (uint32_t r = 0, begin = 0; r <= rings; r++) {
        const uint32_t end = p->nv;
        for (uint32_t i = begin; i < end; i++)
            for (uint32_t j = a->start[p->vertex[i]]; j < a->start[p->vertex[i] + 1]; j++) {
                const uint32_t g = a->face[j];
                if (p->face_mark[g] != p->stamp) p->face_mark[g] = p->stamp, p->face[p->nf++] = g;
                for (int k = 0; k < 3 && r < rings; k++) {
                    uint32_t w = out->triangles[3 * (size_t)g + k];
                    if (p->mark[w] != p->stamp) p->mark[w] = p->stamp, p->vertex[p->nv++] = w;
                }
            }
        begin = end;
    }
}

static double patch_depth(const patch *p, const srm_mesh *in, const srm_mesh *out, const uint32_t *source)
{
    double d = 0.0;
    for (uint32_t i = 0; i < p->nf; i++) d += fmin(0.0, agreement(in, out, source, p->face[i]));
    return d;
}

/* A few Jacobi steps of the same relaxation on every movable vertex within `rings` rings of
 * face f, kept when the faces touching them are folded less deeply: a squeezed stretch of
 * samples that single moves cannot open (each vertex's neighbours lie on the same line). */
enum { PATCH_STEPS = 6 };

static bool relax_patch(patch *p, const srm_mesh *in, const srm_bvh3 *bvh, srm_mesh *out, uint32_t *source,
                        adjacency *a, const double *sampled, uint32_t fixed_count, size_t f, uint32_t rings)
{
    patch_collect(p, out, a, f, rings);
    const double before = p->depth = patch_depth(p, in, out, source);
    for (uint32_t i = 0; i < p->nv; i++) {
        memcpy(p->saved + 3 * (size_t)i, out->positions + 3 * (size_t)p->vertex[i], 3 * sizeof(double));
        p->saved_source[i] = source[p->vertex[i]];
        mark_boundary(out, a, p->vertex[i]);
    }
    for (int step = 0; step < PATCH_STEPS; step++) {
        for (uint32_t i = 0; i < p->nv; i++) {
            const uint32_t v = p->vertex[i];
            p->hit[i].face = SRM_NONE;
            if (v >= fixed_count && !a->boundary[v]) relaxed_point(bvh, out, a, v, &p->hit[i]);
        }
        for (uint32_t i = 0; i < p->nv; i++) {
            if (p->hit[i].face == SRM_NONE) continue;
            memcpy(out->positions + 3 * (size_t)p->vertex[i], p->hit[i].point, 3 * sizeof(double));
            source[p->vertex[i]] = p->hit[i].face;
        }
    }
    bool keep = patch_depth(p, in, out, source) > before;
    for (uint32_t i = 0; i < p->nv && keep; i++) keep = !cuts_off(out, a, p->vertex[i], sampled + 3 * (size_t)p->vertex[i]);
    if (keep) return true;
    for (uint32_t i = 0; i < p->nv; i++) {
        memcpy(out->positions + 3 * (size_t)p->vertex[i], p->saved + 3 * (size_t)i, 3 * sizeof(double));
        source[p->vertex[i]] = p->saved_source[i];
    }
    return false;
}

static uint32_t count_folds(const srm_mesh *in, const srm_mesh *out, const uint32_t *source)
{
    uint32_t n = 0;
    const long nf = (long)out->face_count;
#pragma omp parallel for schedule(static) reduction(+ : n)
    for (long f = 0; f < nf; f++) n += folded(in, out, source, (size_t)f);
    return n;
}

/* A growable list of faces, each at most once (stamp per face). */
typedef struct face_list {
    uint32_t *face, count, capacity;
} face_list;

static bool list_add(face_list *l, uint32_t *stamp, uint32_t now, uint32_t f)
{
    if (stamp[f] == now) return true;
    if (l->count == l->capacity) {
        uint32_t cap = l->capacity ? 2 * l->capacity : 256;
        uint32_t *g = srm_realloc_array(l->face, cap, sizeof *g);
        if (!g) return false;
        l->face = g;
        l->capacity = cap;
    }
    stamp[f] = now;
    l->face[l->count++] = f;
    return true;
}

static bool add_faces_around(face_list *l, uint32_t *stamp, uint32_t now, const adjacency *a, uint32_t v)
{
    bool ok = true;
    for (uint32_t i = a->start[v]; i < a->start[v + 1] && ok; i++) ok = list_add(l, stamp, now, a->face[i]);
    return ok;
}

typedef struct unfold_state {
    const srm_mesh *in;
    const srm_topo *in_topo;
    srm_mesh *out;
    uint32_t *source, fixed_count;
    double *sampled; /* 3 per output vertex: the positions as resampled */
    adjacency a;
    srm_bvh3 bvh;
    patch pt;
    face_list folds, touched;
    uint32_t *stamp, now; /* F */
    uint32_t *patched, round; /* F: the last round whose patches covered each face */
} unfold_state;

/* One round over the folded faces: single vertex moves, else patches; the faces around every
 * move go to `touched`. Returns the moves kept, or UINT32_MAX when out of memory. */
static uint32_t unfold_round(unfold_state *u)
{
    uint32_t moved = 0;
    bool ok = true;
    u->touched.count = 0;
    u->now++;
    for (uint32_t i = 0; i < u->folds.count && ok; i++) {
        const uint32_t f = u->folds.face[i];
        if (!folded(u->in, u->out, u->source, f)) continue;
        for (int k = 0; k < 3 && ok; k++) {
            uint32_t v = u->out->triangles[3 * (size_t)f + k];
            if (v < u->fixed_count) continue;
            mark_boundary(u->out, &u->a, v);
            if (u->a.boundary[v]) continue;
            if (!relax_vertex(u->in, &u->bvh, u->out, u->source, &u->a, u->sampled, v) &&
                !search_vertex(u->in, u->in_topo, &u->bvh, u->out, u->source, &u->a, u->sampled, v)) continue;
            moved++;
            ok = add_faces_around(&u->touched, u->stamp, u->now, &u->a, v);
        }
    }
    /* where single moves did not open the fold, patches of 1 to SRM_UNFOLD_PATCH_RINGS rings;
     * a fold inside a patch that failed this round, folded deeper than SRM_UNFOLD_CLUSTER,
     * waits for the next round (in a cluster of thousands of folds, on a surface the
     * parameterization could not lay out, every fold's patches would otherwise relax the same
     * faces again: 45 s of a thin torus's 48 at level 3) */
    u->round++;
    for (uint32_t i = 0; i < u->folds.count && ok; i++) {
        const uint32_t f = u->folds.face[i];
        if (u->patched[f] == u->round) continue;
        /* the last try may move base vertices too: a face at a sharp tip that holds one */
        for (uint32_t rings = 1; rings <= SRM_UNFOLD_PATCH_RINGS + 1 && folded(u->in, u->out, u->source, f); rings++) {
            const bool last = rings > SRM_UNFOLD_PATCH_RINGS;
            if (!relax_patch(&u->pt, u->in, &u->bvh, u->out, u->source, &u->a, u->sampled, last ? 0 : u->fixed_count, f,
                             last ? 1 : rings)) {
                if (u->pt.depth < -SRM_UNFOLD_CLUSTER)
                    for (uint32_t j = 0; j < u->pt.nf; j++) u->patched[u->pt.face[j]] = u->round;
                continue;
            }
            moved++;
            for (uint32_t j = 0; j < u->pt.nf && ok; j++) ok = list_add(&u->touched, u->stamp, u->now, u->pt.face[j]);
        }
    }
    return ok ? moved : UINT32_MAX;
}

/* The folded faces among the old folds and the touched faces (folds change only there). */
static bool refresh_folds(unfold_state *u)
{
    bool ok = true;
    for (uint32_t i = 0; i < u->folds.count && ok; i++) ok = list_add(&u->touched, u->stamp, u->now, u->folds.face[i]);
    u->folds.count = 0;
    u->now++;
    for (uint32_t i = 0; i < u->touched.count && ok; i++)
        if (folded(u->in, u->out, u->source, u->touched.face[i]))
            ok = list_add(&u->folds, u->stamp, u->now, u->touched.face[i]);
    return ok;
}

/* The input faces the moves can project onto: the source faces of the output vertices within
 * SRM_UNFOLD_REACH rings of a folded face, grown by two rings of input faces. The tree over
 * them is a small part of the input's (a 655K-vertex sphere: 170 MB and 2 s for the whole). */
#define SRM_UNFOLD_REACH 6

static void add_input_face(uint32_t f, uint8_t *taken, uint32_t *list, uint32_t *n)
{
    if (f == SRM_NONE || taken[f]) return;
    taken[f] = 1;
    list[(*n)++] = f;
}

static bool near_faces(const unfold_state *u, const srm_topo *in_topo, uint32_t **subset, uint32_t *count)
{
    const size_t nv = u->out->vertex_count, nf = in_topo->face_count;
    uint8_t *seen = srm_calloc(nv + 1, 1), *taken = srm_calloc(nf + 1, 1);
    uint32_t *ring = srm_alloc_array(nv + 1, sizeof *ring), *list = srm_alloc_array(nf + 1, sizeof *list);
    if (!seen || !taken || !ring || !list) {
        srm_free(seen);
        srm_free(taken);
        srm_free(ring);
        srm_free(list);
        return false;
    }
    uint32_t nr = 0, n = 0;
    for (uint32_t i = 0; i < u->folds.count; i++)
        for (int k = 0; k < 3; k++) {
            uint32_t v = u->out->triangles[3 * (size_t)u->folds.face[i] + k];
            if (!seen[v]) seen[v] = 1, ring[nr++] = v;
        }
    for (uint32_t r = 0, begin = 0; r < SRM_UNFOLD_REACH; r++) {
        const uint32_t end = nr;
        for (uint32_t i = begin; i < end; i++)
            for (uint32_t j = u->a.start[ring[i]]; j < u->a.start[ring[i] + 1]; j++)
                for (int k = 0; k < 3; k++) {
                    uint32_t w = u->out->triangles[3 * (size_t)u->a.face[j] + k];
                    if (!seen[w]) seen[w] = 1, ring[nr++] = w;
                }
        begin = end;
    }
    for (uint32_t i = 0; i < nr; i++) add_input_face(u->source[ring[i]], taken, list, &n);
    for (int grow = 0; grow < 2; grow++) {
        const uint32_t end = n;
        for (uint32_t i = 0; i < end; i++)
            for (int k = 0; k < 3; k++) {
                const uint32_t c = in_topo->tri[3 * (size_t)list[i] + k], h0 = in_topo->out[c];
                for (uint32_t h = h0; h != SRM_NONE;) { /* the fan of c */
                    add_input_face(h / 3, taken, list, &n);
                    h = srm_topo_ccw(in_topo, h);
                    if (h == h0) break;
                }
            }
    }
    srm_free(seen);
    srm_free(taken);
    srm_free(ring);
    *subset = list;
    *count = n;
    return true;
}

srm_status srm_unfold(const srm_mesh *in, const srm_topo *in_topo, srm_mesh *out, uint32_t *source,
                      uint32_t fixed_count, srm_unfold_stats *stats, srm_error *err)
{
    memset(stats, 0, sizeof *stats);
    stats->folded_before = stats->folded_after = count_folds(in, out, source);
    if (!stats->folded_before) return SRM_OK;
    unfold_state u;
    memset(&u, 0, sizeof u);
    u.in = in;
    u.in_topo = in_topo;
    u.out = out;
    u.source = source;
    u.fixed_count = fixed_count;
    u.stamp = srm_calloc(out->face_count + 1, sizeof *u.stamp);
    u.patched = srm_calloc(out->face_count + 1, sizeof *u.patched);
    u.sampled = srm_alloc_array(out->vertex_count + 1, 3 * sizeof *u.sampled);
    if (u.sampled) memcpy(u.sampled, out->positions, 3 * out->vertex_count * sizeof *u.sampled);
    bool ok = u.stamp && u.patched && u.sampled && adjacency_build(out, &u.a) && patch_init(&u.pt, out);
    srm_status st = ok ? SRM_OK : SRM_ERR_NOMEM;
    u.now = 1;
    for (size_t f = 0; st == SRM_OK && f < out->face_count; f++)
        if (folded(in, out, source, f) && !list_add(&u.folds, u.stamp, u.now, (uint32_t)f)) st = SRM_ERR_NOMEM;
    uint32_t *subset = NULL, subset_count = 0;
    if (st == SRM_OK && !near_faces(&u, in_topo, &subset, &subset_count)) st = SRM_ERR_NOMEM;
    if (st == SRM_OK)
        st = srm_bvh3_build(&u.bvh, in->positions, in->vertex_count, in->triangles, in->face_count, subset,
                            subset_count, err);
    srm_free(subset);
    uint32_t fewest = u.folds.count, progress = 0; /* the round that last lowered the count */
    for (uint32_t round = 0; st == SRM_OK && round < SRM_UNFOLD_ROUNDS && u.folds.count; round++) {
        uint32_t moved = unfold_round(&u);
        if (moved == UINT32_MAX || !refresh_folds(&u)) st = SRM_ERR_NOMEM;
        if (st != SRM_OK) break;
        stats->moved += moved;
        stats->rounds = round + 1;
        if (u.folds.count < fewest) fewest = u.folds.count, progress = round;
        if (!moved || round - progress >= SRM_UNFOLD_STALL) break;
    }
    stats->folded_after = u.folds.count;
    srm_bvh3_free(&u.bvh);
    adjacency_free(&u.a);
    patch_free(&u.pt);
    srm_free(u.folds.face);
    srm_free(u.touched.face);
    srm_free(u.stamp);
    srm_free(u.patched);
    srm_free(u.sampled);
    if (st == SRM_ERR_NOMEM) return srm_fail(err, st, "out of memory unfolding the output mesh");
    return st;
}

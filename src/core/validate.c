/* Validation of an arbitrary triangle soup (srm_mesh_analyze): counts, defects, topology
 * (edges, fans, components, boundary loops, Euler characteristic, genus), signed volume and
 * bounding box, without assuming the mesh is manifold (srm_topo_build may fail on it).
 *
 * Everything is O(n) expected: half-edges are bucketed by their smaller endpoint (counting
 * sort) and each bucket, which holds one vertex's edges, is sorted on its own; fans, components
 * and boundary chains are union-find over corners and vertices. Definitions of every count are
 * in srmesh.h beside srm_mesh_report. */
#include "validate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { FACE_PROPER = 1, FACE_REPEATED = 2, FACE_INVALID = 3 };
enum { V_USED = 1, V_PROPER = 2, V_NONFINITE = 4, V_BOUNDARY = 8 };

/* ---- union-find with path halving; the root is the smallest index (deterministic) ---- */

static uint32_t uf_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

static bool uf_union(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = uf_find(parent, a);
    b = uf_find(parent, b);
    if (a == b) return false;
    if (a < b)
        parent[b] = a;
    else
        parent[a] = b;
    return true;
}

/* ---- shared predicates ---- */

void srm_face_normal(const double *p, const uint32_t *t, double n[3])
{
    const double *a = p + 3 * (size_t)t[0], *b = p + 3 * (size_t)t[1], *c = p + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
           v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
}

double srm_mesh_area(const srm_mesh *m)
{
    double area = 0.0;
    for (size_t f = 0; f < m->face_count; f++) {
        double n[3];
        srm_face_normal(m->positions, m->triangles + 3 * f, n);
        area += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    return area;
}

/* Face t's normal over its length, or zero for a degenerate face. */
static void unit_face_normal(const double *positions, const uint32_t *t, double n[3])
{
    srm_face_normal(positions, t, n);
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++)
        n[k] = l > 0.0 ? n[k] / l : 0.0;
}

void srm_face_unit_normals(const srm_mesh *m, double *unit_normals)
{
    for (size_t f = 0; f < m->face_count; f++)
        unit_face_normal(m->positions, m->triangles + 3 * f, unit_normals + 3 * f);
}

double srm_normal_agreement(const double n[3], const uint32_t *t, const double *unit_normals,
                            const uint32_t *face)
{
    double sum = 0.0, l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(l > 0.0)) return 0.0;
    for (int k = 0; k < 3; k++) {
        if (face[t[k]] == SRM_NONE) continue;
        const double *m = unit_normals + 3 * (size_t)face[t[k]];
        sum += (n[0] * m[0] + n[1] * m[1] + n[2] * m[2]) / l;
    }
    return sum;
}

double srm_face_agreement(const double *positions, const uint32_t *t, const srm_mesh *input,
                          const uint32_t *face)
{
    /* the three corners' input normals, found here, as the unit normals of "faces" 0, 1, 2 */
    static const uint32_t corner[3] = {0, 1, 2};
    uint32_t local[3];
    double n[3], m[3][3];
    srm_face_normal(positions, t, n);
    for (int k = 0; k < 3; k++) {
        local[k] = face[t[k]] == SRM_NONE ? SRM_NONE : (uint32_t)k;
        if (local[k] != SRM_NONE)
            unit_face_normal(input->positions, input->triangles + 3 * (size_t)face[t[k]], m[k]);
    }
    return srm_normal_agreement(n, corner, &m[0][0], local);
}

bool srm_face_has_zero_area(const double *p, const uint32_t *t)
{
    const double *a = p + 3 * (size_t)t[0], *b = p + 3 * (size_t)t[1], *c = p + 3 * (size_t)t[2];
    double u[3], v[3], w[3], n[3];
    for (int k = 0; k < 3; k++) {
        u[k] = b[k] - a[k];
        v[k] = c[k] - a[k];
        w[k] = c[k] - b[k];
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    double area2 = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double lu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    double lv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    double lw = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    double lmax = fmax(lu, fmax(lv, lw));
    if (!isfinite(area2) || !isfinite(lmax)) return false;
    return area2 <= SRM_DEGENERATE_TOLERANCE * lmax;
}

typedef struct bucket_entry {
    uint32_t key;  /* what the bucket is sorted by */
    uint32_t key2; /* second key (duplicate faces), 0 otherwise */
    uint32_t id;   /* half-edge or face */
} bucket_entry;

static int entry_cmp(const void *pa, const void *pb)
{
    const bucket_entry *a = pa, *b = pb;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    if (a->key2 != b->key2) return a->key2 < b->key2 ? -1 : 1;
    return a->id < b->id ? -1 : a->id > b->id;
}

/* Sorts one small bucket (insertion sort; qsort for the rare large one). */
static void sort_bucket(bucket_entry *e, size_t n)
{
    if (n > 24) {
        qsort(e, n, sizeof *e, entry_cmp);
        return;
    }
    for (size_t i = 1; i < n; i++) {
        bucket_entry x = e[i];
        size_t j = i;
        while (j > 0 && entry_cmp(&e[j - 1], &x) > 0) {
            e[j] = e[j - 1];
            j--;
        }
        e[j] = x;
    }
}

/* Produces item i: false to skip it, else its bucket and entry. */
typedef bool (*bucket_item_fn)(const void *ctx, uint32_t i, uint32_t *bucket, bucket_entry *entry);

/* Counting sort of items 0..n-1 into CSR buckets (start[b]..start[b+1] in sorted), each bucket
 * then sorted by its entries' keys. Items are generated twice (count, place) rather than
 * stored, which halves the memory touched on large meshes. */
static srm_status bucket_sort(bucket_item_fn item, const void *ctx, uint32_t n, uint32_t nbuckets,
                              uint32_t **start_out, bucket_entry **sorted_out)
{
    uint32_t *start = srm_calloc((size_t)nbuckets + 1, sizeof *start);
    if (!start) return SRM_ERR_NOMEM;
    uint32_t b, total = 0;
    bucket_entry e;
    for (uint32_t i = 0; i < n; i++)
        if (item(ctx, i, &b, &e)) start[b + 1]++, total++;
    bucket_entry *sorted = srm_alloc_array(total ? total : 1, sizeof *sorted);
    if (!sorted) {
        srm_free(start);
        return SRM_ERR_NOMEM;
    }
    for (uint32_t k = 0; k < nbuckets; k++)
        start[k + 1] += start[k];
    for (uint32_t i = 0; i < n; i++)
        if (item(ctx, i, &b, &e)) sorted[start[b]++] = e;
    for (uint32_t k = nbuckets; k > 0; k--)
        start[k] = start[k - 1];
    start[0] = 0;
    for (uint32_t k = 0; k < nbuckets; k++)
        sort_bucket(sorted + start[k], start[k + 1] - start[k]);
    *start_out = start;
    *sorted_out = sorted;
    return SRM_OK;
}

static void sort3(const uint32_t *t, uint32_t s[3])
{
    uint32_t a = t[0], b = t[1], c = t[2], x;
    if (a > b) x = a, a = b, b = x;
    if (b > c) x = b, b = c, c = x;
    if (a > b) x = a, a = b, b = x;
    s[0] = a, s[1] = b, s[2] = c;
}

typedef struct face_set {
    const uint32_t *tri;
    size_t nv;
} face_set;

/* Face f by its sorted vertex set: bucket = smallest vertex, keys = the other two. */
static bool face_item(const void *ctx, uint32_t f, uint32_t *bucket, bucket_entry *e)
{
    const face_set *fs = ctx;
    const uint32_t *t = fs->tri + 3 * (size_t)f;
    if (t[0] >= fs->nv || t[1] >= fs->nv || t[2] >= fs->nv) return false;
    uint32_t s[3];
    sort3(t, s);
    *bucket = s[0];
    *e = (bucket_entry){s[1], s[2], f};
    return true;
}

srm_status srm_mark_duplicate_faces(const uint32_t *tri, size_t nf, size_t nv, uint8_t *dup,
                                    size_t *count)
{
    *count = 0;
    memset(dup, 0, nf);
    if (nf == 0) return SRM_OK;
    if (nv >= UINT32_MAX || nf >= UINT32_MAX) return SRM_ERR_INVALID;
    uint32_t *start;
    bucket_entry *sorted;
    face_set fs = {tri, nv};
    srm_status st = bucket_sort(face_item, &fs, (uint32_t)nf, (uint32_t)nv, &start, &sorted);
    if (st != SRM_OK) return st;
    for (size_t b = 0; b < nv; b++)
        for (uint32_t i = start[b] + 1; i < start[b + 1]; i++)
            if (sorted[i - 1].key == sorted[i].key && sorted[i - 1].key2 == sorted[i].key2) {
                dup[sorted[i].id] = 1;
                (*count)++;
            }
    srm_free(start);
    srm_free(sorted);
    return SRM_OK;
}

/* ---- coincident positions: open addressing on the coordinates' bits ---- */

static uint64_t coord_bits(double x)
{
    uint64_t u;
    if (x == 0.0) x = 0.0; /* -0.0 == +0.0 */
    memcpy(&u, &x, sizeof u);
    return u;
}

static uint64_t hash_position(const double *p)
{
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (int k = 0; k < 3; k++) {
        h ^= coord_bits(p[k]) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        h *= 0xff51afd7ed558ccdull;
        h ^= h >> 33;
    }
    return h;
}

srm_status srm_coincident_vertices(const double *pos, size_t nv, uint32_t *rep, size_t *count)
{
    *count = 0;
    size_t cap = 16;
    while (cap < 2 * nv) {
        if (cap > SIZE_MAX / 4) return SRM_ERR_NOMEM;
        cap *= 2;
    }
    uint32_t *table = srm_alloc_array(cap, sizeof *table);
    if (!table) return SRM_ERR_NOMEM;
    for (size_t i = 0; i < cap; i++)
        table[i] = SRM_NONE;
    for (size_t v = 0; v < nv; v++) {
        const double *p = pos + 3 * v;
        rep[v] = (uint32_t)v;
        if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) continue;
        size_t slot = (size_t)hash_position(p) & (cap - 1);
        while (table[slot] != SRM_NONE) {
            const double *q = pos + 3 * (size_t)table[slot];
            if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) break;
            slot = (slot + 1) & (cap - 1);
        }
        if (table[slot] == SRM_NONE) {
            table[slot] = (uint32_t)v;
            continue;
        }
        rep[v] = table[slot];
        (*count)++;
    }
    srm_free(table);
    return SRM_OK;
}

/* ---- the analysis ---- */

typedef struct analysis {
    srm_mesh_report *r;
    const double *pos;
    const uint32_t *tri;
    uint32_t nv, nf;
    uint8_t *face_kind;
    uint8_t *vflag;
    uint32_t *vparent;       /* components: vertices joined by proper faces */
    uint32_t *bparent;       /* boundary chains: vertices joined by boundary edges */
    uint32_t *comp_of;       /* component id of every vertex of a proper face */
    uint32_t *corner_parent; /* fans: corners joined through edges around their vertex */
    uint32_t *fan_unions;    /* successful corner unions per vertex */
    uint32_t *corners;       /* proper-face corners per vertex */
    srm_component_report *comp;
    uint32_t *comp_defects; /* non-manifold or inconsistent elements per component */
    uint32_t ncomp;
    double center[3];
} analysis;

static void set_none_examples(srm_mesh_report *r)
{
    r->example_non_manifold_edge[0] = r->example_non_manifold_edge[1] = SRM_NONE;
    r->example_inconsistent_edge[0] = r->example_inconsistent_edge[1] = SRM_NONE;
    r->example_non_manifold_vertex = SRM_NONE;
    r->example_degenerate_face = SRM_NONE;
    r->example_duplicate_face = SRM_NONE;
    r->example_unreferenced_vertex = SRM_NONE;
    r->example_nonfinite_vertex = SRM_NONE;
    r->example_invalid_face = SRM_NONE;
}

static void classify_faces(analysis *a)
{
    srm_mesh_report *r = a->r;
    for (uint32_t f = 0; f < a->nf; f++) {
        const uint32_t *t = a->tri + 3 * (size_t)f;
        if (t[0] >= a->nv || t[1] >= a->nv || t[2] >= a->nv) {
            a->face_kind[f] = FACE_INVALID;
            if (!r->invalid_face_count++) r->example_invalid_face = f;
            continue;
        }
        bool repeated = srm_face_repeats_index(t);
        a->face_kind[f] = repeated ? FACE_REPEATED : FACE_PROPER;
        for (int k = 0; k < 3; k++) {
            a->vflag[t[k]] |= V_USED | (repeated ? 0 : V_PROPER);
            if (!repeated) a->corners[t[k]]++;
        }
        if (repeated) {
            r->repeated_index_face_count++;
            if (!r->degenerate_face_count++) r->example_degenerate_face = f;
        }
    }
}

static void scan_vertices(analysis *a)
{
    srm_mesh_report *r = a->r;
    bool any = false;
    for (uint32_t v = 0; v < a->nv; v++) {
        const double *p = a->pos + 3 * (size_t)v;
        bool finite = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
        if (!finite) {
            a->vflag[v] |= V_NONFINITE;
            if (!r->nonfinite_vertex_count++) r->example_nonfinite_vertex = v;
        }
        if (a->vflag[v] & V_USED) {
            r->used_vertex_count++;
        } else if (!r->unreferenced_vertex_count++) {
            r->example_unreferenced_vertex = v;
        }
        if (!finite || !(a->vflag[v] & V_USED)) continue;
        for (int k = 0; k < 3; k++) {
            if (!any || p[k] < r->bbox_min[k]) r->bbox_min[k] = p[k];
            if (!any || p[k] > r->bbox_max[k]) r->bbox_max[k] = p[k];
        }
        any = true;
    }
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        double d = r->bbox_max[k] - r->bbox_min[k];
        d2 += d * d;
        a->center[k] = 0.5 * (r->bbox_min[k] + r->bbox_max[k]);
    }
    r->bbox_diagonal = sqrt(d2);
}

static bool face_is_finite(const analysis *a, const uint32_t *t)
{
    return !((a->vflag[t[0]] | a->vflag[t[1]] | a->vflag[t[2]]) & V_NONFINITE);
}

/* Signed volume of the tetrahedron (center, a, b, c); center reduces cancellation. */
static double face_volume(const analysis *a, const uint32_t *t)
{
    double p[3][3];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            p[i][k] = a->pos[3 * (size_t)t[i] + k] - a->center[k];
    double cx = p[1][1] * p[2][2] - p[1][2] * p[2][1];
    double cy = p[1][2] * p[2][0] - p[1][0] * p[2][2];
    double cz = p[1][0] * p[2][1] - p[1][1] * p[2][0];
    return (p[0][0] * cx + p[0][1] * cy + p[0][2] * cz) / 6.0;
}

static void find_zero_area_faces(analysis *a)
{
    srm_mesh_report *r = a->r;
    for (uint32_t f = 0; f < a->nf; f++) {
        const uint32_t *t = a->tri + 3 * (size_t)f;
        if (a->face_kind[f] != FACE_PROPER || !face_is_finite(a, t)) continue;
        if (srm_face_has_zero_area(a->pos, t) && !r->degenerate_face_count++)
            r->example_degenerate_face = f;
    }
}

/* Components by vertex connectivity; ids in order of their smallest vertex. */
static srm_status build_components(analysis *a)
{
    for (uint32_t v = 0; v < a->nv; v++)
        a->vparent[v] = v;
    for (uint32_t f = 0; f < a->nf; f++) {
        if (a->face_kind[f] != FACE_PROPER) continue;
        const uint32_t *t = a->tri + 3 * (size_t)f;
        uf_union(a->vparent, t[0], t[1]);
        uf_union(a->vparent, t[0], t[2]);
    }
    uint32_t n = 0;
    for (uint32_t v = 0; v < a->nv; v++) {
        if (!(a->vflag[v] & V_PROPER)) {
            a->comp_of[v] = SRM_NONE;
            continue;
        }
        uint32_t root = uf_find(a->vparent, v);
        a->comp_of[v] = root == v ? n++ : a->comp_of[root]; /* the root is the smallest index */
    }
    a->ncomp = n;
    a->comp = srm_calloc(n ? n : 1, sizeof *a->comp);
    a->comp_defects = srm_calloc(n ? n : 1, sizeof *a->comp_defects);
    if (!a->comp || !a->comp_defects) return SRM_ERR_NOMEM;
    for (uint32_t v = 0; v < a->nv; v++)
        if (a->comp_of[v] != SRM_NONE) a->comp[a->comp_of[v]].vertex_count++;
    for (uint32_t f = 0; f < a->nf; f++) {
        const uint32_t *t = a->tri + 3 * (size_t)f;
        if (a->face_kind[f] != FACE_PROPER) continue;
        srm_component_report *c = &a->comp[a->comp_of[t[0]]];
        c->face_count++;
        if (face_is_finite(a, t)) c->signed_volume += face_volume(a, t);
    }
    return SRM_OK;
}

/* The corner of half-edge h's face at vertex v (an endpoint of h). */
static uint32_t corner_at(const analysis *a, uint32_t h, uint32_t v)
{
    return a->tri[h] == v ? h : (h % 3 == 2 ? h - 2 : h + 1);
}

/* One undirected edge (lo, hi) and its half-edges he[0..n). */
static void classify_edge(analysis *a, uint32_t lo, uint32_t hi, const bucket_entry *he, uint32_t n,
                          double *length_sum, size_t *length_count)
{
    srm_mesh_report *r = a->r;
    uint32_t c = a->comp_of[lo];
    r->edge_count++;
    a->comp[c].edge_count++;
    if (!((a->vflag[lo] | a->vflag[hi]) & V_NONFINITE)) {
        const double *p = a->pos + 3 * (size_t)lo, *q = a->pos + 3 * (size_t)hi;
        *length_sum += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                            (p[2] - q[2]) * (p[2] - q[2]));
        (*length_count)++;
    }
    if (n == 1) {
        r->boundary_edge_count++;
        a->vflag[lo] |= V_BOUNDARY;
        a->vflag[hi] |= V_BOUNDARY;
        uf_union(a->bparent, lo, hi);
        return;
    }
    if (n > 2) {
        if (!r->non_manifold_edge_count++) {
            r->example_non_manifold_edge[0] = lo;
            r->example_non_manifold_edge[1] = hi;
        }
        a->comp_defects[c]++;
    } else if ((a->tri[he[0].id] == lo) == (a->tri[he[1].id] == lo)) {
        if (!r->inconsistent_edge_count++) {
            r->example_inconsistent_edge[0] = a->tri[he[0].id];
            r->example_inconsistent_edge[1] = a->tri[he[0].id] == lo ? hi : lo;
        }
        a->comp_defects[c]++;
    }
    /* the faces on an edge are in one fan at each of its endpoints */
    for (uint32_t i = 1; i < n; i++) {
        if (uf_union(a->corner_parent, corner_at(a, he[0].id, lo), corner_at(a, he[i].id, lo)))
            a->fan_unions[lo]++;
        if (uf_union(a->corner_parent, corner_at(a, he[0].id, hi), corner_at(a, he[i].id, hi)))
            a->fan_unions[hi]++;
    }
}

/* Half-edge h of a proper face: bucket = its smaller endpoint, key = the larger one. */
static bool half_edge_item(const void *ctx, uint32_t h, uint32_t *bucket, bucket_entry *e)
{
    const analysis *a = ctx;
    if (a->face_kind[h / 3] != FACE_PROPER) return false;
    uint32_t u = a->tri[h], w = a->tri[h % 3 == 2 ? h - 2 : h + 1];
    *bucket = u < w ? u : w;
    *e = (bucket_entry){u < w ? w : u, 0, h};
    return true;
}

static srm_status analyze_edges(analysis *a)
{
    uint32_t nh = 3 * a->nf, *start;
    bucket_entry *sorted;
    for (uint32_t h = 0; h < nh; h++)
        a->corner_parent[h] = h;
    srm_status st = bucket_sort(half_edge_item, a, nh, a->nv, &start, &sorted);
    if (st != SRM_OK) return st;
    double length_sum = 0;
    size_t length_count = 0;
    for (uint32_t lo = 0; lo < a->nv; lo++) {
        for (uint32_t i = start[lo]; i < start[lo + 1];) {
            uint32_t j = i + 1;
            while (j < start[lo + 1] && sorted[j].key == sorted[i].key)
                j++;
            classify_edge(a, lo, sorted[i].key, sorted + i, j - i, &length_sum, &length_count);
            i = j;
        }
    }
    a->r->mean_edge_length = length_count ? length_sum / (double)length_count : 0.0;
    srm_free(start);
    srm_free(sorted);
    return SRM_OK;
}

/* A vertex whose corners did not all merge into one fan is pinched. */
static void count_pinched_vertices(analysis *a)
{
    srm_mesh_report *r = a->r;
    for (uint32_t v = 0; v < a->nv; v++) {
        if (a->corners[v] == 0 || a->corners[v] - a->fan_unions[v] <= 1) continue;
        if (!r->non_manifold_vertex_count++) r->example_non_manifold_vertex = v;
        a->comp_defects[a->comp_of[v]]++;
    }
}

static void count_boundary_loops(analysis *a)
{
    for (uint32_t v = 0; v < a->nv; v++) {
        if (!(a->vflag[v] & V_BOUNDARY) || uf_find(a->bparent, v) != v) continue;
        a->r->boundary_loop_count++;
        a->comp[a->comp_of[v]].boundary_loop_count++;
    }
}

static srm_status find_duplicates_and_coincident(analysis *a, const srm_mesh *mesh)
{
    srm_mesh_report *r = a->r;
    uint8_t *dup = srm_alloc(a->nf ? a->nf : 1);
    uint32_t *rep = srm_alloc_array(a->nv ? a->nv : 1, sizeof *rep);
    srm_status st = SRM_ERR_NOMEM;
    if (dup && rep)
        st = srm_mark_duplicate_faces(a->tri, a->nf, a->nv, dup, &r->duplicate_face_count);
    if (st == SRM_OK) {
        for (uint32_t f = 0; f < a->nf; f++)
            if (dup[f]) {
                r->example_duplicate_face = f;
                break;
            }
        st = srm_coincident_vertices(mesh->positions, a->nv, rep, &r->coincident_vertex_count);
    }
    srm_free(dup);
    srm_free(rep);
    return st;
}

typedef struct ranked_component {
    srm_component_report c;
    uint32_t id;
} ranked_component;

static int compare_components(const void *pa, const void *pb)
{
    const ranked_component *a = pa, *b = pb;
    if (a->c.face_count != b->c.face_count) return a->c.face_count > b->c.face_count ? -1 : 1;
    if (a->c.vertex_count != b->c.vertex_count)
        return a->c.vertex_count > b->c.vertex_count ? -1 : 1;
    return a->id < b->id ? -1 : a->id > b->id;
}

/* Largest (by faces) first; ties in the order of their smallest vertex. */
static srm_status sort_components(analysis *a)
{
    ranked_component *rank = srm_alloc_array(a->ncomp ? a->ncomp : 1, sizeof *rank);
    if (!rank) return SRM_ERR_NOMEM;
    for (uint32_t c = 0; c < a->ncomp; c++)
        rank[c] = (ranked_component){a->comp[c], c};
    qsort(rank, a->ncomp, sizeof *rank, compare_components);
    for (uint32_t c = 0; c < a->ncomp; c++)
        a->comp[c] = rank[c].c;
    srm_free(rank);
    return SRM_OK;
}

/* Euler characteristic, genus, orientation; components sorted largest first. */
static srm_status summarize(analysis *a)
{
    srm_status st;
    srm_mesh_report *r = a->r;
    size_t proper_vertices = 0, proper_faces = 0;
    double volume = 0;
    for (uint32_t c = 0; c < a->ncomp; c++) {
        srm_component_report *k = &a->comp[c];
        k->euler = (long)k->vertex_count - (long)k->edge_count + (long)k->face_count;
        long twice = 2 - k->euler - (long)k->boundary_loop_count;
        k->genus_defined = a->comp_defects[c] == 0 && twice >= 0 && twice % 2 == 0;
        k->genus = k->genus_defined ? twice / 2 : -1;
        proper_vertices += k->vertex_count;
        proper_faces += k->face_count;
        volume += k->signed_volume;
    }
    st = sort_components(a);
    if (st != SRM_OK) return st;
    r->component_count = a->ncomp;
    r->components = a->comp;
    a->comp = NULL;
    r->euler = (long)proper_vertices - (long)r->edge_count + (long)proper_faces;
    r->signed_volume = volume;
    r->manifold = r->non_manifold_edge_count == 0 && r->non_manifold_vertex_count == 0 &&
                  r->invalid_face_count == 0;
    r->oriented = r->inconsistent_edge_count == 0;
    r->closed = proper_faces > 0 && r->boundary_edge_count == 0;
    r->genus_defined = r->component_count == 1 && r->manifold && r->components[0].genus_defined;
    r->genus = r->genus_defined ? r->components[0].genus : -1;
    if (!r->closed || r->non_manifold_edge_count)
        r->orientation = SRM_ORIENTATION_OPEN;
    else if (!r->oriented || volume == 0 || !isfinite(volume)) /* overflow says nothing */
        r->orientation = SRM_ORIENTATION_UNKNOWN;
    else
        r->orientation = volume > 0 ? SRM_ORIENTATION_OUT : SRM_ORIENTATION_IN;
    return SRM_OK;
}

static void free_analysis(analysis *a)
{
    srm_free(a->face_kind);
    srm_free(a->vflag);
    srm_free(a->vparent);
    srm_free(a->bparent);
    srm_free(a->comp_of);
    srm_free(a->corner_parent);
    srm_free(a->fan_unions);
    srm_free(a->corners);
    srm_free(a->comp);
    srm_free(a->comp_defects);
}

static srm_status allocate_analysis(analysis *a)
{
    size_t nv = a->nv ? a->nv : 1, nf = a->nf ? a->nf : 1;
    a->face_kind = srm_alloc(nf);
    a->vflag = srm_calloc(nv, 1);
    a->vparent = srm_alloc_array(nv, sizeof(uint32_t));
    a->bparent = srm_alloc_array(nv, sizeof(uint32_t));
    a->comp_of = srm_alloc_array(nv, sizeof(uint32_t));
    a->corner_parent = srm_alloc_array(nf, 3 * sizeof(uint32_t));
    a->fan_unions = srm_calloc(nv, sizeof(uint32_t));
    a->corners = srm_calloc(nv, sizeof(uint32_t));
    if (!a->face_kind || !a->vflag || !a->vparent || !a->bparent || !a->comp_of ||
        !a->corner_parent || !a->fan_unions || !a->corners)
        return SRM_ERR_NOMEM;
    for (uint32_t v = 0; v < a->nv; v++)
        a->bparent[v] = v;
    return SRM_OK;
}

srm_status srm_mesh_analyze(const srm_mesh *mesh, srm_mesh_report *report, srm_error *err)
{
    memset(report, 0, sizeof *report);
    set_none_examples(report);
    report->genus = -1;
    if (mesh->vertex_count >= UINT32_MAX || mesh->face_count >= UINT32_MAX / 3)
        return srm_fail(err, SRM_ERR_INVALID, "mesh too large to analyze (%zu vertices, %zu faces)",
                        mesh->vertex_count, mesh->face_count);
    if ((mesh->vertex_count && !mesh->positions) || (mesh->face_count && !mesh->triangles))
        return srm_fail(err, SRM_ERR_INVALID, "mesh has counts but no arrays");
    analysis a = {.r = report,
                  .pos = mesh->positions,
                  .tri = mesh->triangles,
                  .nv = (uint32_t)mesh->vertex_count,
                  .nf = (uint32_t)mesh->face_count};
    report->vertex_count = mesh->vertex_count;
    report->face_count = mesh->face_count;
    srm_status st = allocate_analysis(&a);
    if (st == SRM_OK) {
        classify_faces(&a);
        scan_vertices(&a);
        find_zero_area_faces(&a);
        st = build_components(&a);
    }
    if (st == SRM_OK) st = analyze_edges(&a);
    if (st == SRM_OK) {
        count_pinched_vertices(&a);
        count_boundary_loops(&a);
        st = find_duplicates_and_coincident(&a, mesh);
    }
    if (st == SRM_OK) st = summarize(&a);
    free_analysis(&a);
    if (st != SRM_OK) {
        srm_mesh_report_free(report);
        return srm_fail(err, st, "out of memory analyzing a mesh of %zu vertices and %zu faces",
                        mesh->vertex_count, mesh->face_count);
    }
    return SRM_OK;
}

void srm_mesh_report_free(srm_mesh_report *report)
{
    if (!report) return;
    srm_free(report->components);
    memset(report, 0, sizeof *report);
    set_none_examples(report);
    report->genus = -1;
}

const char *srm_orientation_str(srm_orientation o)
{
    switch (o) {
    case SRM_ORIENTATION_OPEN:
        return "open";
    case SRM_ORIENTATION_OUT:
        return "out";
    case SRM_ORIENTATION_IN:
        return "in";
    case SRM_ORIENTATION_UNKNOWN:
        return "unknown";
    }
    return "unknown";
}

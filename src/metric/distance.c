/* Two-sided sampled surface distance, after Metro (Cignoni, Rocchini, Scopigno 1998: "Metro:
 * measuring error on simplified surfaces"), the tool the paper's §6 uses; DESIGN.md §7.
 *
 * Each mesh gets N samples: its used vertices (at most N/10, strided when there are more),
 * N/10 points along its edges stratified by length, and the rest over its faces stratified by
 * area (uniform inside each face). The exact distance of every sample to the other surface
 * comes from the 3D BVH. Sample k is a pure function of (seed, direction, k), and sums are
 * accumulated per fixed block of samples and then over blocks in order, so the numbers are
 * bit-identical for every thread count. The max is then refined around the largest samples
 * (refined_max). */
#include "srmesh.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/bvh.h"
#include "metric.h"

enum { BLOCK = 2048 };

void srm_distance_options_default(srm_distance_options *opt)
{
    opt->samples = 0;
    opt->seed = 1;
    opt->threads = 0;
}

/* ---- deterministic per-sample random numbers -------------------------------------------- */

static uint64_t mix64(uint64_t x) /* splitmix64 finalizer */
{
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

/* Uniform in [0, 1), the j-th number of sample k of a stream. */
static double sample_uniform(uint64_t stream, size_t k, int j)
{
    uint64_t h = mix64(stream ^ mix64((uint64_t)k * 4 + (uint64_t)j));
    return (double)(h >> 11) * 0x1.0p-53;
}

/* ---- the sampling plan of one mesh --------------------------------------------------------- */

typedef struct sampler {
    const srm_mesh *mesh;
    uint32_t *used; /* used vertices in index order */
    size_t used_count;
    srm_edge_table edges;
    double *edge_cum; /* edges.count + 1 prefix sums of edge lengths */
    double *face_cum; /* face_count + 1 prefix sums of face areas */
    size_t n_vert, n_edge, n_face;
    uint64_t stream;
} sampler;

static void sampler_free(sampler *s)
{
    srm_free(s->used);
    srm_edge_table_free(&s->edges);
    srm_free(s->edge_cum);
    srm_free(s->face_cum);
    memset(s, 0, sizeof *s);
}

static double face_area(const srm_mesh *m, size_t f)
{
    const double *a = m->positions + 3 * (size_t)m->triangles[3 * f],
                 *b = m->positions + 3 * (size_t)m->triangles[3 * f + 1],
                 *c = m->positions + 3 * (size_t)m->triangles[3 * f + 2];
    double u[3], v[3];
    for (int k = 0; k < 3; k++) {
        u[k] = b[k] - a[k];
        v[k] = c[k] - a[k];
    }
    double n0 = u[1] * v[2] - u[2] * v[1], n1 = u[2] * v[0] - u[0] * v[2],
           n2 = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(n0 * n0 + n1 * n1 + n2 * n2);
}

static srm_status sampler_init(sampler *s, const srm_mesh *m, size_t n, uint64_t stream,
                               const char *what, srm_error *err)
{
    memset(s, 0, sizeof *s);
    s->mesh = m;
    s->stream = stream;
    uint8_t *mark = srm_calloc(m->vertex_count, 1);
    s->face_cum = srm_alloc_array(m->face_count + 1, sizeof(double));
    if (!mark || !s->face_cum) goto nomem;
    for (size_t i = 0; i < 3 * m->face_count; i++)
        mark[m->triangles[i]] = 1;
    for (size_t v = 0; v < m->vertex_count; v++)
        s->used_count += mark[v];
    s->used = srm_alloc_array(s->used_count, sizeof(uint32_t));
    if (!s->used) goto nomem;
    for (size_t v = 0, j = 0; v < m->vertex_count; v++)
        if (mark[v]) s->used[j++] = (uint32_t)v;
    srm_free(mark);
    mark = NULL;

    s->face_cum[0] = 0;
    for (size_t f = 0; f < m->face_count; f++)
        s->face_cum[f + 1] = s->face_cum[f] + face_area(m, f);
    if (!(s->face_cum[m->face_count] > 0)) {
        sampler_free(s);
        return srm_fail(err, SRM_ERR_INVALID, "%s has zero surface area", what);
    }
    if (srm_edge_table_build(&s->edges, m->triangles, m->face_count) != SRM_OK) goto nomem;
    s->edge_cum = srm_alloc_array(s->edges.count + 1, sizeof(double));
    if (!s->edge_cum) goto nomem;
    s->edge_cum[0] = 0;
    for (size_t e = 0; e < s->edges.count; e++) {
        const double *a = m->positions + 3 * (size_t)s->edges.v[2 * e],
                     *b = m->positions + 3 * (size_t)s->edges.v[2 * e + 1];
        double d2 = 0;
        for (int k = 0; k < 3; k++)
            d2 += (b[k] - a[k]) * (b[k] - a[k]);
        s->edge_cum[e + 1] = s->edge_cum[e] + sqrt(d2);
    }
    s->n_vert = s->used_count < n / 10 ? s->used_count : n / 10;
    s->n_edge = s->edge_cum[s->edges.count] > 0 ? n / 10 : 0;
    s->n_face = n - s->n_vert - s->n_edge;
    return SRM_OK;
nomem:
    srm_free(mark);
    sampler_free(s);
    return srm_fail(err, SRM_ERR_NOMEM, "out of memory while sampling %s", what);
}

/* Index i in [0, n) with cum[i] <= t < cum[i+1] (cum has n + 1 entries, increasing). */
static size_t find_interval(const double *cum, size_t n, double t)
{
    size_t lo = 0, hi = n; /* invariant: cum[lo] <= t, answer < hi */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (cum[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* Sample k at p; returns its face for a face sample, else SIZE_MAX. */
static size_t sample_point(const sampler *s, size_t k, double p[3])
{
    const srm_mesh *m = s->mesh;
    if (k < s->n_vert) {
        size_t j = s->n_vert == s->used_count ? k : (size_t)((double)k * s->used_count / s->n_vert);
        memcpy(p, m->positions + 3 * (size_t)s->used[j], 3 * sizeof(double));
        return SIZE_MAX;
    }
    k -= s->n_vert;
    if (k < s->n_edge) {
        size_t ne = s->edges.count;
        double total = s->edge_cum[ne];
        double t = ((double)k + sample_uniform(s->stream, k, 0)) / (double)s->n_edge * total;
        size_t e = find_interval(s->edge_cum, ne, t);
        double len = s->edge_cum[e + 1] - s->edge_cum[e];
        double u = len > 0 ? (t - s->edge_cum[e]) / len : 0;
        u = fmin(fmax(u, 0), 1);
        const double *a = m->positions + 3 * (size_t)s->edges.v[2 * e],
                     *b = m->positions + 3 * (size_t)s->edges.v[2 * e + 1];
        for (int c = 0; c < 3; c++)
            p[c] = a[c] + u * (b[c] - a[c]);
        return SIZE_MAX;
    }
    k -= s->n_edge;
    double total = s->face_cum[m->face_count];
    double t = ((double)k + sample_uniform(s->stream, k, 1)) / (double)s->n_face * total;
    size_t f = find_interval(s->face_cum, m->face_count, t);
    /* Uniform point in the triangle: sqrt warping of two uniforms. */
    double r1 = sqrt(sample_uniform(s->stream, k, 2)), r2 = sample_uniform(s->stream, k, 3);
    double w0 = 1 - r1, w1 = r1 * (1 - r2), w2 = r1 * r2;
    const double *a = m->positions + 3 * (size_t)m->triangles[3 * f],
                 *b = m->positions + 3 * (size_t)m->triangles[3 * f + 1],
                 *c = m->positions + 3 * (size_t)m->triangles[3 * f + 2];
    for (int d = 0; d < 3; d++)
        p[d] = w0 * a[d] + w1 * b[d] + w2 * c[d];
    return f;
}

/* ---- one direction ---------------------------------------------------------------------- */

typedef struct block_sum {
    double sum, sum2, max;
    double face_max; /* the block's largest distance at a face sample, and that face */
    size_t face;
} block_sum;

/* The max refined (beyond Metro, whose max is the largest sample): the faces of the largest
 * face samples of REFINE_FACES blocks are sampled densely on a grid of REFINE_GRID steps per
 * edge, then the best grid point is polished by a pattern search in barycentric coordinates
 * (REFINE_ROUNDS halvings of the step). The sampled max moved by about ±10 % between sampling
 * seeds at levels 3–4 of Table 1; the refined one is a maximum found, not a sample's luck. */
enum { REFINE_FACES = 64, REFINE_GRID = 16, REFINE_ROUNDS = 12 };

static double distance_at(const srm_bvh3 *target, const double *a, const double *b,
                          const double *c, double w1, double w2)
{
    double p[3];
    for (int d = 0; d < 3; d++) p[d] = a[d] + w1 * (b[d] - a[d]) + w2 * (c[d] - a[d]);
    srm_bvh3_hit h;
    srm_bvh3_closest(target, p, INFINITY, &h);
    return sqrt(h.dist2);
}

/* The largest distance found on face f of mesh m: the grid, then the pattern search. */
static double refine_face(const srm_mesh *m, size_t f, const srm_bvh3 *target)
{
    const double *a = m->positions + 3 * (size_t)m->triangles[3 * f],
                 *b = m->positions + 3 * (size_t)m->triangles[3 * f + 1],
                 *c = m->positions + 3 * (size_t)m->triangles[3 * f + 2];
    double best = -1, w[2] = {0, 0};
    for (int i = 0; i <= REFINE_GRID; i++)
        for (int j = 0; i + j <= REFINE_GRID; j++) {
            double d = distance_at(target, a, b, c, (double)i / REFINE_GRID, (double)j / REFINE_GRID);
            if (d > best) best = d, w[0] = (double)i / REFINE_GRID, w[1] = (double)j / REFINE_GRID;
        }
    static const double dir[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, -1}, {-1, 1}};
    double step = 1.0 / REFINE_GRID;
    for (int round = 0; round < REFINE_ROUNDS; round++, step *= 0.5)
        for (bool moved = true; moved;) {
            moved = false;
            for (int k = 0; k < 6; k++) {
                double u = w[0] + step * dir[k][0], v = w[1] + step * dir[k][1];
                if (u < 0 || v < 0 || u + v > 1) continue;
                double d = distance_at(target, a, b, c, u, v);
                if (d > best) best = d, w[0] = u, w[1] = v, moved = true;
            }
        }
    return best;
}

static int by_face_max(const void *x, const void *y)
{
    const block_sum *p = x, *q = y;
    if (p->face_max != q->face_max) return p->face_max < q->face_max ? 1 : -1;
    return (p->face > q->face) - (p->face < q->face);
}

/* The max over the samples (max_in) and over the refined faces of the blocks' best face
 * samples (bs is reordered). Deterministic: the faces are taken in a fixed order and each is
 * refined on its own. */
static double refined_max(const srm_mesh *m, block_sum *bs, size_t blocks, double max_in,
                          const srm_bvh3 *target, int threads)
{
    qsort(bs, blocks, sizeof *bs, by_face_max);
    size_t n = 0;
    while (n < blocks && n < REFINE_FACES && bs[n].face_max >= 0) n++;
    double found[REFINE_FACES];
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < (long)n; i++)
        found[i] = refine_face(m, bs[i].face, target);
    double max = max_in;
    for (size_t i = 0; i < n; i++)
        if (found[i] > max) max = found[i];
    return max;
}

static srm_status measure(const sampler *s, const srm_bvh3 *target, int threads,
                          srm_distance_stats *st, srm_error *err)
{
    size_t n = s->n_vert + s->n_edge + s->n_face;
    size_t blocks = (n + BLOCK - 1) / BLOCK;
    block_sum *bs = srm_alloc_array(blocks ? blocks : 1, sizeof(block_sum));
    if (!bs) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for %zu samples", n);
    long nb = (long)blocks;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long bi = 0; bi < nb; bi++) {
        block_sum acc = {0, 0, 0, -1, 0};
        size_t end = ((size_t)bi + 1) * BLOCK < n ? ((size_t)bi + 1) * BLOCK : n;
        for (size_t k = (size_t)bi * BLOCK; k < end; k++) {
            double p[3];
            size_t face = sample_point(s, k, p);
            srm_bvh3_hit h;
            srm_bvh3_closest(target, p, INFINITY, &h);
            double d = sqrt(h.dist2);
            acc.sum += d;
            acc.sum2 += h.dist2;
            if (d > acc.max) acc.max = d;
            if (face != SIZE_MAX && d > acc.face_max) acc.face_max = d, acc.face = face;
        }
        bs[bi] = acc;
    }
    double sum = 0, sum2 = 0, max = 0;
    for (size_t i = 0; i < blocks; i++) {
        sum += bs[i].sum;
        sum2 += bs[i].sum2;
        if (bs[i].max > max) max = bs[i].max;
    }
    max = refined_max(s->mesh, bs, blocks, max, target, threads);
    srm_free(bs);
    memset(st, 0, sizeof *st);
    st->samples = n;
    st->max = max;
    st->mean = n ? sum / (double)n : 0;
    st->rms = n ? sqrt(sum2 / (double)n) : 0;
    return SRM_OK;
}

static void fill_relative(srm_distance_stats *st, double diag)
{
    st->max_rel = diag > 0 ? st->max / diag : 0;
    st->mean_rel = diag > 0 ? st->mean / diag : 0;
    st->rms_rel = diag > 0 ? st->rms / diag : 0;
    st->psnr = st->rms > 0 ? 20 * log10(diag / st->rms) : INFINITY;
}

static size_t default_samples(const srm_mesh *a, const srm_mesh *b)
{
    size_t f = a->face_count > b->face_count ? a->face_count : b->face_count;
    return f > SIZE_MAX / 10 ? SIZE_MAX : 10 * f;
}

static uint64_t stream_of(uint64_t seed, int direction)
{
    return mix64(seed * 2 + (uint64_t)direction);
}

/* Samples `from` with stream `direction` and measures against `to`. */
static srm_status one_sided(const srm_mesh *from, const srm_mesh *to, const srm_distance_options *o,
                            size_t n, int direction, double diag, srm_distance_stats *st,
                            srm_error *err)
{
    sampler s;
    srm_bvh3 bvh;
    srm_status rc = sampler_init(&s, from, n, stream_of(o->seed, direction),
                                 direction ? "mesh B" : "mesh A", err);
    if (rc != SRM_OK) return rc;
    rc = srm_bvh3_build(&bvh, to->positions, to->vertex_count, to->triangles, to->face_count, NULL,
                        0, err);
    if (rc == SRM_OK) {
        rc = measure(&s, &bvh, srm_metric_threads(o->threads), st, err);
        srm_bvh3_free(&bvh);
    }
    sampler_free(&s);
    if (rc == SRM_OK) fill_relative(st, diag);
    return rc;
}

srm_status srm_mesh_distance_one_sided(const srm_mesh *from, const srm_mesh *to,
                                       const srm_distance_options *opt, double diag,
                                       srm_distance_stats *stats, srm_error *err)
{
    srm_distance_options o;
    srm_distance_options_default(&o);
    if (opt) o = *opt;
    memset(stats, 0, sizeof *stats);
    srm_status rc = srm_metric_check_mesh(from, "mesh A", err);
    if (rc == SRM_OK) rc = srm_metric_check_mesh(to, "mesh B", err);
    if (rc != SRM_OK) return rc;
    size_t n = o.samples ? o.samples : default_samples(from, to);
    return one_sided(from, to, &o, n, 0, diag, stats, err);
}

srm_status srm_mesh_distance(const srm_mesh *a, const srm_mesh *b, const srm_distance_options *opt,
                             srm_distance_result *result, srm_error *err)
{
    double t0 = srm_now();
    srm_distance_options o;
    srm_distance_options_default(&o);
    if (opt) o = *opt;
    memset(result, 0, sizeof *result);
    srm_status rc = srm_metric_check_mesh(a, "mesh A", err);
    if (rc == SRM_OK) rc = srm_metric_check_mesh(b, "mesh B", err);
    if (rc != SRM_OK) return rc;
    size_t n = o.samples ? o.samples : default_samples(a, b);
    double diag = srm_metric_used_diagonal(a);
    rc = one_sided(a, b, &o, n, 0, diag, &result->forward, err);
    if (rc == SRM_OK) rc = one_sided(b, a, &o, n, 1, diag, &result->backward, err);
    if (rc != SRM_OK) {
        memset(result, 0, sizeof *result);
        return rc;
    }
    const srm_distance_stats *f = &result->forward, *g = &result->backward;
    srm_distance_stats *both = &result->both;
    both->max = fmax(f->max, g->max);
    both->mean = fmax(f->mean, g->mean);
    both->rms = fmax(f->rms, g->rms);
    both->samples = f->samples + g->samples;
    fill_relative(both, diag);
    result->diag = diag;
    result->seconds = srm_now() - t0;
    return SRM_OK;
}

srm_status srm_vertex_distances(const srm_mesh *from, const srm_mesh *to, int threads, double *dist,
                                srm_error *err)
{
    if (!from || (from->vertex_count && !from->positions))
        return srm_fail(err, SRM_ERR_INVALID, "vertex distances: no source vertices");
    srm_status rc = srm_metric_check_mesh(to, "target mesh", err);
    if (rc != SRM_OK) return rc;
    srm_bvh3 bvh;
    rc = srm_bvh3_build(&bvh, to->positions, to->vertex_count, to->triangles, to->face_count, NULL,
                        0, err);
    if (rc != SRM_OK) return rc;
    long nv = (long)from->vertex_count;
#pragma omp parallel for schedule(dynamic, 256) num_threads(srm_metric_threads(threads))
    for (long v = 0; v < nv; v++) {
        srm_bvh3_hit h;
        srm_bvh3_closest(&bvh, from->positions + 3 * (size_t)v, INFINITY, &h);
        dist[v] = sqrt(h.dist2);
    }
    srm_bvh3_free(&bvh);
    return SRM_OK;
}

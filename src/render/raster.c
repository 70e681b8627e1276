/* Z-buffer rasterization of srm_render: triangles by edge functions at sample centres, and
 * constant-width edges (capsules around each segment) with a depth test that lets a face's
 * own edges win over the face. */
#include "render/render.h"

#include <math.h>

/* min/max of finite values, inlined (fmin/fmax are library calls that handle NaN) */
static inline double min2(double a, double b)
{
    return a < b ? a : b;
}

static inline double max2(double a, double b)
{
    return a > b ? a : b;
}

srm_status srm_samples_init(srm_samples *s, int width, int height, srm_error *err)
{
    size_t n = (size_t)width * (size_t)height;
    s->width = width;
    s->height = height;
    s->depth = srm_alloc_array(n, sizeof *s->depth);
    s->face = srm_alloc_array(n, sizeof *s->face);
    s->wire = srm_calloc(n, 1);
    if (!s->depth || !s->face || !s->wire) {
        srm_samples_free(s);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for a %d x %d sample buffer", width,
                        height);
    }
    for (size_t i = 0; i < n; i++) {
        s->depth[i] = -INFINITY;
        s->face[i] = SRM_NONE;
    }
    return SRM_OK;
}

void srm_samples_free(srm_samples *s)
{
    srm_free(s->depth);
    srm_free(s->face);
    srm_free(s->wire);
    s->depth = NULL;
    s->face = NULL;
    s->wire = NULL;
}

/* Index range of sample centres (i + 0.5) inside [lo, hi], clamped to [0, limit). */
static int span(double lo, double hi, int limit, int *first, int *last)
{
    double a = ceil(lo - 0.5), b = floor(hi - 0.5);
    if (a < 0) a = 0;
    if (b > limit - 1) b = limit - 1;
    if (!(a <= b)) return 0;
    *first = (int)a;
    *last = (int)b;
    return 1;
}

static double edge_fn(const double *a, const double *b, double x, double y)
{
    return (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
}

static void raster_face(srm_samples *s, const double *a, const double *b, const double *c,
                        uint32_t f, int row0, int row1)
{
    double area = edge_fn(a, b, c[0], c[1]);
    if (area == 0 || !isfinite(area)) return;
    if (area < 0) { /* either orientation: lighting is two-sided */
        const double *t = b;
        b = c;
        c = t;
        area = -area;
    }
    int x0, x1, y0, y1;
    if (!span(min2(a[0], min2(b[0], c[0])), max2(a[0], max2(b[0], c[0])), s->width, &x0, &x1))
        return;
    if (!span(max2(min2(a[1], min2(b[1], c[1])), row0), min2(max2(a[1], max2(b[1], c[1])), row1),
              s->height, &y0, &y1))
        return;
    if (y0 < row0) y0 = row0;
    if (y1 > row1 - 1) y1 = row1 - 1;
    double inv = 1.0 / area;
    for (int y = y0; y <= y1; y++) {
        double py = y + 0.5;
        size_t row = (size_t)y * (size_t)s->width;
        for (int x = x0; x <= x1; x++) {
            double px = x + 0.5;
            double w0 = edge_fn(b, c, px, py), w1 = edge_fn(c, a, px, py);
            double w2 = edge_fn(a, b, px, py);
            if (w0 < 0 || w1 < 0 || w2 < 0) continue;
            float z = (float)((w0 * a[2] + w1 * b[2] + w2 * c[2]) * inv);
            if (z > s->depth[row + (size_t)x]) {
                s->depth[row + (size_t)x] = z;
                s->face[row + (size_t)x] = f;
            }
        }
    }
}

void srm_raster_faces(srm_samples *s, const double *screen, const uint32_t *triangles,
                      size_t face_count, int row0, int row1)
{
    for (size_t f = 0; f < face_count; f++) {
        const uint32_t *t = triangles + 3 * f;
        const double *a = screen + 3 * (size_t)t[0], *b = screen + 3 * (size_t)t[1];
        const double *c = screen + 3 * (size_t)t[2];
        /* cheap reject of faces outside the band before the full setup */
        double ymin = min2(a[1], min2(b[1], c[1])), ymax = max2(a[1], max2(b[1], c[1]));
        if (ymax < row0 || ymin > row1) continue;
        raster_face(s, a, b, c, (uint32_t)f, row0, row1);
    }
}

typedef struct edge_job {
    srm_samples *s;
    double half_width, bias;
    const uint32_t *triangles; /* NULL: no test of the sample's face */
    uint32_t a, b;             /* the edge's vertices */
    uint8_t mark;
    int row0, row1;
} edge_job;

/* Whether the face has both vertices of the edge, i.e. is one of the edge's own faces. */
static int face_has_edge(const edge_job *job, uint32_t f)
{
    const uint32_t *t = job->triangles + 3 * (size_t)f;
    int a = t[0] == job->a || t[1] == job->a || t[2] == job->a;
    return a && (t[0] == job->b || t[1] == job->b || t[2] == job->b);
}

/* A segment prepared for the per-sample distance test. */
typedef struct segment {
    double px, py, pz, dx, dy, dz, inv_len2, hw2;
} segment;

static void mark_sample(const edge_job *job, const segment *g, int x, int y)
{
    double px = x + 0.5 - g->px, py = y + 0.5 - g->py;
    double t = (px * g->dx + py * g->dy) * g->inv_len2;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double ex = px - t * g->dx, ey = py - t * g->dy;
    if (ex * ex + ey * ey > g->hw2) return;
    size_t i = (size_t)y * (size_t)job->s->width + (size_t)x;
    uint32_t f = job->s->face[i];
    if (f == SRM_NONE || g->pz + t * g->dz + job->bias >= job->s->depth[i] ||
        (job->triangles && face_has_edge(job, f)))
        job->s->wire[i] = job->mark;
}

/* Visits, column by column along the segment's major axis, the samples that can lie within
 * half_width of it: within half_width * len/|major| (the strip around the line, cut by the
 * column) of the line's point in that column, clamped to the segment (the end caps). */
static void raster_segment(const edge_job *job, const double *p, const double *q)
{
    double dx = q[0] - p[0], dy = q[1] - p[1], len2 = dx * dx + dy * dy, hw = job->half_width;
    segment g = {p[0], p[1], p[2], dx, dy, q[2] - p[2], len2 > 0 ? 1.0 / len2 : 0, hw * hw};
    int along_x = fabs(dx) >= fabs(dy);
    double major = along_x ? dx : dy, major_p = along_x ? p[0] : p[1];
    double major_q = along_x ? q[0] : q[1];
    int first, last;
    double lo = min2(major_p, major_q) - hw, hi = max2(major_p, major_q) + hw;
    if (!along_x) {
        lo = max2(lo, job->row0);
        hi = min2(hi, job->row1);
    }
    if (!span(lo, hi, along_x ? job->s->width : job->row1, &first, &last)) return;
    double reach = (major != 0 ? hw * sqrt(len2) / fabs(major) : hw) * (1 + 1e-9) + 1e-9;
    double inv_major = major != 0 ? 1.0 / major : 0;
    for (int i = first; i <= last; i++) {
        double t = (i + 0.5 - major_p) * inv_major;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        double m = along_x ? p[1] + t * dy : p[0] + t * dx;
        double mlo = m - reach, mhi = m + reach;
        int j0, j1;
        if (along_x) {
            mlo = max2(mlo, job->row0);
            mhi = min2(mhi, job->row1);
            if (!span(mlo, mhi, job->row1, &j0, &j1)) continue;
            for (int j = j0; j <= j1; j++) mark_sample(job, &g, i, j);
        } else {
            if (!span(mlo, mhi, job->s->width, &j0, &j1)) continue;
            for (int j = j0; j <= j1; j++) mark_sample(job, &g, j, i);
        }
    }
}

void srm_raster_edges(srm_samples *s, const double *screen, const uint32_t *triangles,
                      size_t face_count, const uint8_t *owned, double half_width,
                      double bias, uint8_t mark, int row0, int row1)
{
    edge_job job = {s, half_width, bias, triangles, 0, 0, mark, row0, row1};
    for (size_t f = 0; f < face_count; f++) {
        if (!owned[f]) continue;
        const uint32_t *t = triangles + 3 * f;
        const double *v[3] = {screen + 3 * (size_t)t[0], screen + 3 * (size_t)t[1],
                              screen + 3 * (size_t)t[2]};
        double ymin = min2(v[0][1], min2(v[1][1], v[2][1])) - half_width;
        double ymax = max2(v[0][1], max2(v[1][1], v[2][1])) + half_width;
        if (ymax < row0 || ymin > row1) continue;
        for (int k = 0; k < 3; k++) {
            if (!(owned[f] & (1u << k))) continue;
            job.a = t[k];
            job.b = t[(k + 1) % 3];
            raster_segment(&job, v[k], v[(k + 1) % 3]);
        }
    }
}

srm_status srm_edge_owners(const srm_mesh *m, uint8_t *owned, srm_error *err)
{
    uint32_t *first = NULL, *faces = NULL;
    srm_status st = srm_vertex_faces(m, &first, &faces, err);
    if (st == SRM_OK) {
        long long n = (long long)m->face_count;
#pragma omp parallel for schedule(static)
        for (long long f = 0; f < n; f++) {
            const uint32_t *t = m->triangles + 3 * f;
            uint8_t bits = 0;
            for (int k = 0; k < 3; k++) {
                uint32_t a = t[k], b = t[(k + 1) % 3];
                if (a == b) continue; /* a degenerate face's collapsed side */
                /* the first face around a (faces are listed in index order) that has b */
                for (uint32_t i = first[a]; i < first[a + 1]; i++) {
                    const uint32_t *g = m->triangles + 3 * (size_t)faces[i];
                    if (g[0] == b || g[1] == b || g[2] == b) {
                        if (faces[i] == (uint32_t)f) bits |= (uint8_t)(1u << k);
                        break;
                    }
                }
            }
            owned[f] = bits;
        }
    }
    srm_free(first);
    srm_free(faces);
    return st;
}

void srm_raster_segments(srm_samples *s, const double *screen, const uint32_t *segments,
                         size_t segment_count, double half_width, double bias, uint8_t mark,
                         int row0, int row1)
{
    edge_job job = {s, half_width, bias, NULL, 0, 0, mark, row0, row1};
    for (size_t i = 0; i < segment_count; i++) {
        const double *p = screen + 3 * (size_t)segments[2 * i];
        const double *q = screen + 3 * (size_t)segments[2 * i + 1];
        if (max2(p[1], q[1]) + half_width < row0 || min2(p[1], q[1]) - half_width > row1)
            continue;
        raster_segment(&job, p, q);
    }
}

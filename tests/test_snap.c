/* Snapping output samples onto input vertices (src/sample/snap.c).
 *
 * On a planar square split into two base faces the parameterization is the identity, so the
 * output is its own domain: every claim of snap.h can be checked exactly. Moved vertices sit
 * bit for bit on input vertices whose nearest grid point they are (at most 1/sqrt(3) grid steps
 * away in the equilateral metric); no output triangle turns over or degenerates; no two moved
 * vertices are neighbours, base vertices stay, boundary stays boundary; and the greedy choice is
 * maximal: an input vertex is left out only when its grid point or a neighbour of it is taken.
 * End to end, a noisy sphere's output passes through as many input vertices as were snapped,
 * and is closer to the input's vertices than without snapping. */
#include "testutil.h"

#include "remesh_check.h"
#include "sample/snap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double SQUARE[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
static const uint32_t SQUARE_TRI[6] = {0, 1, 2, 0, 2, 3};

static double hash01(uint32_t k)
{
    k ^= k >> 16, k *= 0x7feb352du, k ^= k >> 15, k *= 0x846ca68bu, k ^= k >> 16;
    return (k & 0xffffff) / 16777216.0;
}

/* An m x m grid of the unit square, interior vertices jittered by up to `jitter` cells and
 * boundary vertices along their side (corners fixed). */
static void jittered_grid(uint32_t m, double jitter, srm_mesh *in)
{
    SRM_ASSERT_OK(srm_mesh_init(in, (size_t)m * m, 2 * (size_t)(m - 1) * (m - 1)));
    for (uint32_t j = 0; j < m; j++)
        for (uint32_t i = 0; i < m; i++) {
            uint32_t v = j * m + i;
            double dx = (2 * hash01(2 * v) - 1) * jitter, dy = (2 * hash01(2 * v + 1) - 1) * jitter;
            if (i == 0 || i == m - 1) dx = 0;
            if (j == 0 || j == m - 1) dy = 0;
            double *p = in->positions + 3 * (size_t)v;
            p[0] = (i + dx) / (m - 1), p[1] = (j + dy) / (m - 1), p[2] = 0;
        }
    uint32_t *t = in->triangles;
    for (uint32_t j = 0; j + 1 < m; j++)
        for (uint32_t i = 0; i + 1 < m; i++) {
            uint32_t a = j * m + i, b = a + 1, c = a + m, d = c + 1;
            *t++ = a, *t++ = b, *t++ = d, *t++ = a, *t++ = d, *t++ = c;
        }
}

/* Barycentric coordinates of (x, y) in base face f of the square. */
static void square_bary(uint32_t f, double x, double y, double b[3])
{
    if (f == 0) b[0] = 1 - x, b[1] = x - y, b[2] = y;
    else b[0] = 1 - y, b[1] = x, b[2] = y - x;
}

static srm_uv square_uv(double x, double y)
{
    srm_uv u = {y <= x ? 0u : 1u, {0, 0, 0}};
    square_bary(u.face, x, y, u.bary);
    return u;
}

static void site_position(const srm_refinement *ref, uint32_t w, double p[3])
{
    const srm_sample_site *s = &ref->site[w];
    double b[3] = {(double)(ref->n - s->i - s->j) / ref->n, (double)s->i / ref->n, (double)s->j / ref->n};
    p[0] = p[1] = p[2] = 0;
    for (int k = 0; k < 3; k++) {
        const double *c = SQUARE[SQUARE_TRI[3 * s->face + k]];
        p[0] += b[k] * c[0], p[1] += b[k] * c[1];
    }
}

static double signed_area(const double *P, const uint32_t *t)
{
    const double *a = P + 3 * (size_t)t[0], *b = P + 3 * (size_t)t[1], *c = P + 3 * (size_t)t[2];
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

/* Grid-step distance in the equilateral metric of face f between two points of the plane. */
static double grid_distance(uint32_t f, uint32_t n, const double p[2], const double q[2])
{
    double bp[3], bq[3];
    square_bary(f, p[0], p[1], bp);
    square_bary(f, q[0], q[1], bq);
    double di = (bp[1] - bq[1]) * n, dj = (bp[2] - bq[2]) * n;
    return sqrt(di * di + di * dj + dj * dj);
}

static bool in_face(uint32_t f, const double p[2])
{
    double b[3];
    square_bary(f, p[0], p[1], b);
    return b[0] >= -1e-12 && b[1] >= -1e-12 && b[2] >= -1e-12;
}

static bool on_square_boundary(const double p[2])
{
    return p[0] == 0 || p[0] == 1 || p[1] == 0 || p[1] == 1;
}

typedef struct planar_case {
    srm_mesh in, out;
    srm_topo in_topo, base_topo;
    srm_refinement ref;
    srm_uv *uv;
    double *grid; /* output positions before snapping */
    uint32_t *source;
    srm_snap_stats stats;
} planar_case;

static void planar_setup(planar_case *c, uint32_t m, double jitter, uint32_t level, double radius)
{
    memset(c, 0, sizeof *c);
    jittered_grid(m, jitter, &c->in);
    SRM_ASSERT_OK(srm_topo_build(&c->in_topo, c->in.triangles, c->in.face_count, c->in.vertex_count, NULL));
    SRM_ASSERT_OK(srm_topo_build(&c->base_topo, SQUARE_TRI, 2, 4, NULL));
    SRM_ASSERT_OK(srm_refine_build(&c->ref, &c->base_topo, level, NULL));
    c->uv = malloc(c->in.vertex_count * sizeof *c->uv);
    for (size_t v = 0; v < c->in.vertex_count; v++)
        c->uv[v] = square_uv(c->in.positions[3 * v], c->in.positions[3 * v + 1]);
    SRM_ASSERT_OK(srm_mesh_init(&c->out, c->ref.vertex_count, srm_refine_face_count(&c->ref, level)));
    srm_refine_faces(&c->ref, level, c->out.triangles);
    for (uint32_t w = 0; w < c->ref.vertex_count; w++) site_position(&c->ref, w, c->out.positions + 3 * (size_t)w);
    c->grid = malloc(3 * c->out.vertex_count * sizeof *c->grid);
    memcpy(c->grid, c->out.positions, 3 * c->out.vertex_count * sizeof *c->grid);
    c->source = malloc(c->out.vertex_count * sizeof *c->source);
    for (size_t w = 0; w < c->out.vertex_count; w++) c->source[w] = SRM_NONE;
    SRM_ASSERT_OK(srm_snap_samples(&c->ref, &c->in_topo, c->uv, c->in.positions, (uint32_t)c->in.vertex_count,
                                   radius, &c->out, c->source, &c->stats, NULL));
}

static void planar_free(planar_case *c)
{
    srm_mesh_free(&c->in);
    srm_mesh_free(&c->out);
    srm_topo_free(&c->in_topo);
    srm_topo_free(&c->base_topo);
    srm_refine_free(&c->ref);
    free(c->uv);
    free(c->grid);
    free(c->source);
}

static bool moved(const planar_case *c, uint32_t w)
{
    return memcmp(c->out.positions + 3 * (size_t)w, c->grid + 3 * (size_t)w, 3 * sizeof(double)) != 0;
}

/* The input vertex an output vertex was moved onto (bitwise equal position), or SRM_NONE. */
static uint32_t snapped_input(const planar_case *c, uint32_t w)
{
    for (uint32_t v = 0; v < c->in.vertex_count; v++)
        if (!memcmp(c->out.positions + 3 * (size_t)w, c->in.positions + 3 * (size_t)v, 3 * sizeof(double))) return v;
    return SRM_NONE;
}

static bool adjacent(const srm_mesh *m, uint32_t a, uint32_t b)
{
    for (size_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = m->triangles + 3 * f;
        bool ha = t[0] == a || t[1] == a || t[2] == a, hb = t[0] == b || t[1] == b || t[2] == b;
        if (ha && hb) return true;
    }
    return false;
}

static bool neighbour_moved(const planar_case *c, uint32_t w)
{
    for (size_t f = 0; f < c->out.face_count; f++) {
        const uint32_t *t = c->out.triangles + 3 * f;
        if (t[0] != w && t[1] != w && t[2] != w) continue;
        for (int k = 0; k < 3; k++)
            if (t[k] != w && moved(c, t[k])) return true;
    }
    return false;
}

/* The grid point nearest to input vertex v in its base face, by brute force. */
static uint32_t nearest_grid(const planar_case *c, uint32_t v, double *dist)
{
    const double *p = c->in.positions + 3 * (size_t)v;
    uint32_t best = SRM_NONE, f = c->uv[v].face;
    *dist = INFINITY;
    for (uint32_t w = 0; w < c->out.vertex_count; w++) {
        const double *g = c->grid + 3 * (size_t)w;
        if (!in_face(f, g)) continue;
        double d = grid_distance(f, c->ref.n, p, g);
        if (d < *dist - 1e-12) *dist = d, best = w;
    }
    return best;
}

static void check_planar(uint32_t m, double jitter, uint32_t level, double radius)
{
    planar_case c;
    planar_setup(&c, m, jitter, level, radius);
    uint32_t count = 0;
    double min_area = INFINITY;
    for (size_t f = 0; f < c.out.face_count; f++) {
        double before = signed_area(c.grid, c.out.triangles + 3 * f);
        double after = signed_area(c.out.positions, c.out.triangles + 3 * f);
        min_area = fmin(min_area, after / before);
    }
    assert_true(min_area > 0); /* nothing turned over or collapsed */
    for (uint32_t w = 0; w < c.out.vertex_count; w++) {
        if (!moved(&c, w)) continue;
        count++;
        assert_true(w >= c.ref.base_vertex_count);
        uint32_t v = snapped_input(&c, w);
        assert_int_not_equal(v, SRM_NONE);
        double d;
        assert_int_equal(nearest_grid(&c, v, &d), w);
        assert_true(d <= fmin(radius, 1 / sqrt(3.0)) + 1e-9);
        assert_int_equal(on_square_boundary(c.grid + 3 * (size_t)w), on_square_boundary(c.in.positions + 3 * (size_t)v));
        const uint32_t *t = c.in.triangles + 3 * (size_t)c.source[w];
        assert_true(t[0] == v || t[1] == v || t[2] == v);
        for (uint32_t x = 0; x < w; x++)
            if (moved(&c, x)) assert_false(adjacent(&c.out, w, x));
    }
    assert_int_equal(count, c.stats.snapped);
    assert_true(c.stats.snapped <= c.stats.candidates && c.stats.snapped > 0);
    /* maximal: an input vertex is left out only for a taken grid point or neighbour */
    for (uint32_t v = 0; v < c.in.vertex_count; v++) {
        double d;
        uint32_t w = nearest_grid(&c, v, &d);
        const double *p = c.in.positions + 3 * (size_t)v;
        if (d > radius || w < c.ref.base_vertex_count || on_square_boundary(c.grid + 3 * (size_t)w) != on_square_boundary(p))
            continue;
        if (memcmp(c.out.positions + 3 * (size_t)w, p, sizeof(double[3])))
            assert_true(moved(&c, w) || neighbour_moved(&c, w));
    }
    planar_free(&c);
}

/* Grid coarser than the input, similar, and finer: several input vertices per grid point,
 * about one, and several grid points per input vertex. */
static void test_planar_coarse_grid(void **state)
{
    (void)state;
    check_planar(17, 0.3, 2, SRM_SNAP_ALL);
}

static void test_planar_similar_grid(void **state)
{
    (void)state;
    check_planar(17, 0.3, 4, SRM_SNAP_ALL);
}

static void test_planar_fine_grid(void **state)
{
    (void)state;
    check_planar(9, 0.45, 5, SRM_SNAP_ALL);
}

/* A smaller radius takes only the input vertices that close to their grid point, all of them
 * that it can (the same maximality). */
static void test_planar_radius(void **state)
{
    (void)state;
    check_planar(17, 0.3, 4, 0.25);
}

/* An interior input vertex next to the boundary does not pull a boundary grid point inside (it
 * would notch the boundary): the square's four corners and one vertex 0.02 above the bottom side,
 * whose nearest grid point is on that side. */
static void test_boundary_kept(void **state)
{
    (void)state;
    static const double P[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.3, 0.02, 0}};
    static const uint32_t T[12] = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    planar_case c;
    memset(&c, 0, sizeof c);
    SRM_ASSERT_OK(srm_mesh_init(&c.in, 5, 4));
    memcpy(c.in.positions, P, sizeof P);
    memcpy(c.in.triangles, T, sizeof T);
    SRM_ASSERT_OK(srm_topo_build(&c.in_topo, T, 4, 5, NULL));
    SRM_ASSERT_OK(srm_topo_build(&c.base_topo, SQUARE_TRI, 2, 4, NULL));
    SRM_ASSERT_OK(srm_refine_build(&c.ref, &c.base_topo, 2, NULL));
    srm_uv uv[5];
    for (int v = 0; v < 5; v++) uv[v] = square_uv(P[v][0], P[v][1]);
    SRM_ASSERT_OK(srm_mesh_init(&c.out, c.ref.vertex_count, srm_refine_face_count(&c.ref, 2)));
    srm_refine_faces(&c.ref, 2, c.out.triangles);
    for (uint32_t w = 0; w < c.ref.vertex_count; w++) site_position(&c.ref, w, c.out.positions + 3 * (size_t)w);
    double before[3 * 25];
    assert_true(c.out.vertex_count <= 25);
    memcpy(before, c.out.positions, 3 * c.out.vertex_count * sizeof(double));
    SRM_ASSERT_OK(srm_snap_samples(&c.ref, &c.in_topo, uv, c.in.positions, 5, SRM_SNAP_ALL, &c.out, NULL, &c.stats, NULL));
    assert_int_equal(c.stats.snapped, 0);
    assert_memory_equal(before, c.out.positions, 3 * c.out.vertex_count * sizeof(double));
    /* moved up to 0.2, its nearest grid point is interior and it is taken */
    double up[3] = {0.3, 0.2, 0};
    memcpy(c.in.positions + 12, up, sizeof up);
    uv[4] = square_uv(up[0], up[1]);
    SRM_ASSERT_OK(srm_snap_samples(&c.ref, &c.in_topo, uv, c.in.positions, 5, SRM_SNAP_ALL, &c.out, NULL, &c.stats, NULL));
    assert_int_equal(c.stats.snapped, 1);
    srm_topo_free(&c.in_topo);
    srm_topo_free(&c.base_topo);
    srm_refine_free(&c.ref);
    srm_mesh_free(&c.in);
    srm_mesh_free(&c.out);
}

/* A grid point already on an input vertex is not moved, and snapping twice changes nothing. */
static void test_idempotent(void **state)
{
    (void)state;
    planar_case c;
    planar_setup(&c, 13, 0.3, 4, SRM_SNAP_ALL);
    double *once = malloc(3 * c.out.vertex_count * sizeof *once);
    memcpy(once, c.out.positions, 3 * c.out.vertex_count * sizeof *once);
    srm_snap_stats again;
    SRM_ASSERT_OK(srm_snap_samples(&c.ref, &c.in_topo, c.uv, c.in.positions, (uint32_t)c.in.vertex_count,
                                   SRM_SNAP_ALL, &c.out, NULL, &again, NULL));
    assert_memory_equal(once, c.out.positions, 3 * c.out.vertex_count * sizeof *once);
    free(once);
    planar_free(&c);
}

/* An icosphere with every vertex pushed radially by up to ±1 %: noise the output would cut. */
static void noisy_sphere(srm_mesh *m)
{
    SRM_ASSERT_OK(srm_procedural("@icosphere:4", m, NULL));
    for (size_t v = 0; v < m->vertex_count; v++) {
        double s = 1 + 0.01 * (2 * hash01((uint32_t)v + 7u) - 1);
        for (int k = 0; k < 3; k++) m->positions[3 * v + k] *= s;
    }
}

static double rms_at_input_vertices(const srm_mesh *in, const srm_mesh *out, uint32_t *exact, double tol)
{
    double *d = malloc(in->vertex_count * sizeof *d), sum = 0;
    SRM_ASSERT_OK(srm_vertex_distances(in, out, 1, d, NULL));
    *exact = 0;
    for (size_t v = 0; v < in->vertex_count; v++) {
        sum += d[v] * d[v];
        if (d[v] <= tol) (*exact)++;
    }
    free(d);
    return sqrt(sum / in->vertex_count);
}

static void test_remesh_passes_through_input(void **state)
{
    (void)state;
    srm_mesh in = {0};
    noisy_sphere(&in);
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 60;
    opt.level = 4; /* ~4x the input's vertices */
    srm_result *with = NULL, *without = NULL;
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &with, NULL));
    opt.snap = 0;
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &without, NULL));
    srm_result *bad = NULL;
    srm_error err;
    srm_error_clear(&err);
    opt.snap = 1.5; /* beyond any grid point's neighbours */
    assert_int_equal(srm_remesh(&in, &opt, &bad, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "snapping radius"));
    assert_null(bad);
    check_remesh_invariants(&in, with);
    assert_int_equal(without->stats.output.snapped_vertices, 0);
    assert_true(with->stats.output.snapped_vertices > in.vertex_count / 2);
    uint32_t exact_with, exact_without;
    double rms_with = rms_at_input_vertices(&in, &with->mesh, &exact_with, 1e-12);
    double rms_without = rms_at_input_vertices(&in, &without->mesh, &exact_without, 1e-12);
    /* each snapped output vertex lies on its own input vertex (the unfolding may move a few) */
    assert_true(exact_with + with->stats.output.unfolded_vertices >= with->stats.output.snapped_vertices);
    assert_true(exact_with > exact_without + with->stats.output.snapped_vertices / 2);
    assert_true(rms_with < 0.5 * rms_without);
    srm_result_free(with);
    srm_result_free(without);
    srm_mesh_free(&in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planar_coarse_grid),
        cmocka_unit_test(test_planar_similar_grid),
        cmocka_unit_test(test_planar_fine_grid),
        cmocka_unit_test(test_planar_radius),
        cmocka_unit_test(test_boundary_kept),
        cmocka_unit_test(test_idempotent),
        cmocka_unit_test(test_remesh_passes_through_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

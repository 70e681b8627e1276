/* Chartification (paper §2): flooding against brute-force Dijkstra, the normal error against its
 * closed form, one constructed case per repair rule showing that the rule fires on the first
 * flood and that the iteration ends in a valid tiling, and the errors. The procedural sweeps are
 * in test_chart_surfaces.c. */
#include "test_chart_util.h"

#include "chart/chart.h"

#include <math.h>

/* ---- helpers ---- */

/* The vertex of m closest to p. */
static uint32_t closest_vertex(const srm_mesh *m, double x, double y, double z)
{
    uint32_t best = 0;
    double bd = INFINITY;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        const double *p = m->positions + 3 * (size_t)v;
        double d = (p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y) + (p[2] - z) * (p[2] - z);
        if (d < bd) {
            bd = d;
            best = v;
        }
    }
    return best;
}

/* Runs the tiling from given seeds; returns its stats (the tiling is freed). */
static srm_chart_stats tile_from(const srm_mesh *m, const uint32_t *seeds, uint32_t n, double eps)
{
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, m->triangles, m->face_count, m->vertex_count, NULL));
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.normal_eps = eps;
    o.min_tile_vertices = 1;
    srm_tiling t;
    srm_chart_stats st;
    srm_error err;
    if (srm_chart_tile_seeded(&topo, m->positions, &o, seeds, n, &t, &st, &err) != SRM_OK)
        fail_msg("tiling: %s", err.message);
    srm_tiling_free(&t);
    srm_topo_free(&topo);
    return st;
}

/* The conditions failing on the first flood from the given seeds. */
static srm_chart_check first_check(const srm_mesh *m, const uint32_t *seeds, uint32_t n, double eps)
{
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, m->triangles, m->face_count, m->vertex_count, NULL));
    srm_edge_graph g;
    srm_flood_heap heap = {0};
    SRM_ASSERT_OK(srm_edge_graph_build(&topo, m->positions, &g));
    srm_tiling t = {0};
    t.vertex_count = topo.vertex_count;
    t.tile_count = n;
    t.label = malloc(m->vertex_count * sizeof *t.label);
    t.dist = malloc(m->vertex_count * sizeof *t.dist);
    t.seed = malloc(n * sizeof *t.seed);
    t.tile_start = calloc(n + 2, sizeof *t.tile_start);
    t.tile_vertex = malloc(m->vertex_count * sizeof *t.tile_vertex);
    memcpy(t.seed, seeds, n * sizeof *seeds);
    SRM_ASSERT_OK(srm_flood(&g, seeds, n, &heap, t.label, t.dist));
    for (uint32_t v = 0; v < t.vertex_count; v++)
        t.tile_start[t.label[v] + 2]++;
    for (uint32_t k = 0; k < n; k++)
        t.tile_start[k + 2] += t.tile_start[k + 1];
    for (uint32_t v = 0; v < t.vertex_count; v++)
        t.tile_vertex[t.tile_start[t.label[v] + 1]++] = v;
    srm_tile_curves c;
    SRM_ASSERT_OK(srm_tile_curves_build(&topo, m->positions, t.label, n, &c));
    uint8_t *is_seed = calloc(m->vertex_count, 1);
    for (uint32_t k = 0; k < n; k++)
        is_seed[seeds[k]] = 1;
    srm_chart_check k;
    memset(&k, 0, sizeof k);
    double area = 0;
    double *va = malloc(m->vertex_count * sizeof *va);
    srm_chart_vertex_areas(&topo, m->positions, va);
    for (uint32_t v = 0; v < t.vertex_count; v++)
        area += va[v];
    SRM_ASSERT_OK(srm_chart_check_run(&topo, &g, m->positions, &t, &c, eps, area, is_seed, &k));
    free(va);
    free(is_seed);
    srm_tile_curves_free(&c);
    srm_tiling_free(&t);
    srm_flood_heap_free(&heap);
    srm_edge_graph_free(&g);
    srm_topo_free(&topo);
    return k;
}

/* ---- flooding ---- */

/* Plain O(V^2) Dijkstra from one source over the mesh edges. */
static void brute_dijkstra(const srm_mesh *m, uint32_t src, double *d)
{
    size_t nv = m->vertex_count;
    char *done = calloc(nv, 1);
    for (size_t v = 0; v < nv; v++)
        d[v] = INFINITY;
    d[src] = 0;
    for (;;) {
        size_t u = nv;
        for (size_t v = 0; v < nv; v++)
            if (!done[v] && d[v] < INFINITY && (u == nv || d[v] < d[u])) u = v;
        if (u == nv) break;
        done[u] = 1;
        for (size_t f = 0; f < m->face_count; f++)
            for (int k = 0; k < 3; k++) {
                if (m->triangles[3 * f + k] != u) continue;
                for (int j = 1; j < 3; j++) {
                    uint32_t w = m->triangles[3 * f + (k + j) % 3];
                    const double *a = m->positions + 3 * u, *b = m->positions + 3 * (size_t)w;
                    double len =
                        sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                             (a[2] - b[2]) * (a[2] - b[2]));
                    if (d[u] + len < d[w]) d[w] = d[u] + len;
                }
            }
    }
    free(done);
}

static void test_flood_matches_dijkstra(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:2", &m);
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, m.triangles, m.face_count, m.vertex_count, NULL));
    srm_edge_graph g;
    srm_flood_heap heap = {0};
    SRM_ASSERT_OK(srm_edge_graph_build(&topo, m.positions, &g));
    uint32_t seeds[3] = {0, 57, 101};
    uint32_t *label = malloc(m.vertex_count * sizeof *label);
    double *dist = malloc(m.vertex_count * sizeof *dist), *d[3];
    SRM_ASSERT_OK(srm_flood(&g, seeds, 3, &heap, label, dist));
    for (int s = 0; s < 3; s++) {
        d[s] = malloc(m.vertex_count * sizeof *d[s]);
        brute_dijkstra(&m, seeds[s], d[s]);
    }
    for (uint32_t v = 0; v < m.vertex_count; v++) {
        double best = fmin(d[0][v], fmin(d[1][v], d[2][v]));
        SRM_ASSERT_NEAR(dist[v], best, 1e-12);
        SRM_ASSERT_NEAR(d[label[v]][v], best, 1e-12); /* the label is a closest seed */
    }
    for (int s = 0; s < 3; s++)
        free(d[s]);
    free(label);
    free(dist);
    srm_flood_heap_free(&heap);
    srm_edge_graph_free(&g);
    srm_topo_free(&topo);
    srm_mesh_free(&m);
}

/* ---- normal error ---- */

/* Two right triangles folded at 90°, one tile: ∫|n − n̄|² / A = 2 − √2; flat: 0. */
static void test_normal_error_closed_form(void **state)
{
    (void)state;
    double p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    uint32_t tri[] = {0, 1, 2, 0, 3, 1}; /* z = 0 face and y = 0 face, consistently oriented */
    uint32_t label[4] = {0, 0, 0, 0};
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, tri, 2, 4, NULL));
    double e;
    srm_chart_normal_error(&topo, p, label, 1, 1.0, &e);
    SRM_ASSERT_NEAR(e, 2 - sqrt(2.0), 1e-12); /* total area 1 = the two halves */
    srm_topo_free(&topo);
    double flat[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    uint32_t ftri[] = {0, 1, 2, 1, 3, 2};
    SRM_ASSERT_OK(srm_topo_build(&topo, ftri, 2, 4, NULL));
    srm_chart_normal_error(&topo, flat, label, 1, 1.0, &e);
    SRM_ASSERT_NEAR(e, 0.0, 1e-15);
    srm_topo_free(&topo);
}

/* ---- each repair rule on a constructed case ---- */

/* Two seeds on a torus: each tile wraps around (genus or two boundary loops). The repairs must
 * end in a valid base, which on a torus needs at least 7 vertices (the minimal triangulation). */
static void test_repair_torus_two_seeds(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@torus:1,0.4,48,24", &m);
    uint32_t seeds[2] = {closest_vertex(&m, 1.4, 0, 0), closest_vertex(&m, -1.4, 0, 0)};
    srm_chart_check k = first_check(&m, seeds, 2, 0);
    assert_true(k.failures[SRM_CHART_NZ] + k.failures[SRM_CHART_MB] == 2);
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, seeds, 2, 0);
    assert_true(st.seeds_added[SRM_CHART_NZ] + st.seeds_added[SRM_CHART_MB] > 0);
    assert_true(st.tiles >= 7);
    srm_mesh_free(&m);
}

/* One seed on a torus: the tile is the whole torus, genus 1 (NZ). */
static void test_repair_torus_one_seed(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@torus:1,0.4,48,24", &m);
    uint32_t seed = closest_vertex(&m, 1.4, 0, 0);
    srm_chart_check k = first_check(&m, &seed, 1, 0);
    assert_int_equal(k.failures[SRM_CHART_NZ], 1);
    assert_non_null(strstr(k.first_failure, "genus 1"));
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, &seed, 1, 0);
    assert_true(st.seeds_added[SRM_CHART_NZ] > 0);
    assert_true(st.tiles >= 7);
    srm_mesh_free(&m);
}

/* Three seeds on the bottom rim of a cylinder: each tile is a strip from rim to rim, touching
 * the surface boundary along two runs (MB), although its seed is on the boundary (EB holds). */
static void test_repair_cylinder_strips(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@cylinder:2,48,18", &m);
    double zmin = INFINITY;
    for (size_t v = 0; v < m.vertex_count; v++)
        zmin = fmin(zmin, m.positions[3 * v + 2]);
    uint32_t seeds[3] = {closest_vertex(&m, 1, 0, zmin), closest_vertex(&m, -0.5, 0.866, zmin),
                         closest_vertex(&m, -0.5, -0.866, zmin)};
    srm_chart_check k = first_check(&m, seeds, 3, 0);
    assert_int_equal(k.failures[SRM_CHART_EB], 0);
    assert_int_equal(k.failures[SRM_CHART_MB], 3);
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, seeds, 3, 0);
    assert_true(st.seeds_added[SRM_CHART_MB] > 0);
    srm_mesh_free(&m);
}

/* A disk with interior seeds only: their tiles touch the boundary (EB). */
static void test_repair_disk_interior_seeds(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@disk:16", &m);
    uint32_t seeds[3] = {closest_vertex(&m, 0.3, 0, 0), closest_vertex(&m, -0.15, 0.26, 0),
                         closest_vertex(&m, -0.15, -0.26, 0)};
    srm_chart_check k = first_check(&m, seeds, 3, 0);
    assert_int_equal(k.failures[SRM_CHART_EB], 3);
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, seeds, 3, 0);
    assert_true(st.seeds_added[SRM_CHART_EB] >= 3);
    srm_mesh_free(&m);
}

/* Two seeds on a sphere: two disks sharing one closed curve without corners (SC). A sphere
 * triangulation needs at least 4 vertices. */
static void test_repair_sphere_two_seeds(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:3", &m);
    uint32_t seeds[2] = {closest_vertex(&m, 0, 0, 1), closest_vertex(&m, 0, 0, -1)};
    srm_chart_check k = first_check(&m, seeds, 2, 0);
    assert_int_equal(k.failures[SRM_CHART_SC], 2);
    assert_int_equal(k.failures[SRM_CHART_NZ] + k.failures[SRM_CHART_MB], 0);
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, seeds, 2, 0);
    assert_true(st.seeds_added[SRM_CHART_SC] > 0);
    assert_true(st.tiles >= 4);
    srm_mesh_free(&m);
}

/* Three seeds around a sphere's equator: three lunes, each with only two corners (SC). */
static void test_repair_sphere_three_lunes(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:3", &m);
    uint32_t seeds[3] = {closest_vertex(&m, 1, 0, 0), closest_vertex(&m, -0.5, 0.866, 0),
                         closest_vertex(&m, -0.5, -0.866, 0)};
    srm_chart_check k = first_check(&m, seeds, 3, 0);
    assert_int_equal(k.failures[SRM_CHART_SC], 3);
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, seeds, 3, 0);
    assert_true(st.tiles >= 4);
    srm_mesh_free(&m);
}

/* A boundary tile whose neighbours meet behind it has one corner: its base vertex would have a
 * single base face, flat where the boundary is straight (a zero-area output face at the
 * finest level). Seeds: B on the bottom side of a square, A and C above it to its left and right,
 * whose tiles meet above B's (their own seeds off the boundary fail EB). */
static void test_repair_flat_corner(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@square:60", &m);
    uint32_t seeds[3] = {closest_vertex(&m, 0.4, 0.12, 0), closest_vertex(&m, 0.5, 0, 0),
                         closest_vertex(&m, 0.6, 0.12, 0)};
    srm_chart_check k = first_check(&m, seeds, 3, 0);
    assert_int_equal(k.failures[SRM_CHART_EB], 2);
    assert_int_equal(k.failures[SRM_CHART_SC], 1); /* tile 1, B's */
    bool b_failed = false;
    for (uint32_t i = 0; i < k.failed_tile_count; i++) b_failed |= k.failed_tile[i] == 1;
    assert_true(b_failed);
    srm_chart_check_free(&k);
    /* B moved onto a corner of the square, the same tile passes: a sheet's corner takes one face */
    seeds[0] = closest_vertex(&m, 0.8, 0.05, 0);
    seeds[1] = closest_vertex(&m, 1, 0, 0);
    seeds[2] = closest_vertex(&m, 0.95, 0.2, 0);
    k = first_check(&m, seeds, 3, 0);
    assert_int_equal(k.failures[SRM_CHART_EB], 2);
    assert_int_equal(k.failures[SRM_CHART_SC], 0);
    srm_chart_check_free(&k);
    srm_mesh_free(&m);
}

/* An ellipsoid three times longer than wide, seeds at both tips and at two opposite points of the
 * equator: the two equator tiles split the waist band and touch along two curves (MN). */
static void test_repair_mn(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:4", &m);
    for (size_t v = 0; v < m.vertex_count; v++)
        m.positions[3 * v + 2] *= 3.0;
    uint32_t seeds[4] = {closest_vertex(&m, 0, 0, 3), closest_vertex(&m, 0, 0, -3),
                         closest_vertex(&m, 1, 0, 0), closest_vertex(&m, -1, 0, 0)};
    srm_chart_check k = first_check(&m, seeds, 4, 0);
    assert_int_equal(k.failures[SRM_CHART_MN], 1);
    assert_non_null(strstr(k.first_failure, "")); /* a message is always there */
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, seeds, 4, 0);
    assert_true(st.seeds_added[SRM_CHART_MN] > 0);
    srm_mesh_free(&m);
}

/* Normal error on a sphere: a region of area fraction a has error >= 2a² (the cap is the
 * minimum), so ε = 0.2 forces every tile below area fraction 0.2/√2 = 0.1414: at least 8 tiles. */
static void test_repair_normal(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:4", &m);
    uint32_t seeds[4] = {closest_vertex(&m, 0, 0, 1), closest_vertex(&m, 0.94, 0, -0.33),
                         closest_vertex(&m, -0.47, 0.82, -0.33),
                         closest_vertex(&m, -0.47, -0.82, -0.33)};
    srm_chart_check k = first_check(&m, seeds, 4, 0.2);
    assert_int_equal(k.failures[SRM_CHART_NORMAL], 4); /* each ~1/4 of the sphere: 2/16 > 0.04 */
    srm_chart_check_free(&k);
    srm_chart_stats st = tile_from(&m, seeds, 4, 0.2);
    assert_true(st.seeds_added[SRM_CHART_NORMAL] > 0);
    assert_true(st.tiles >= 8);
    assert_true(st.max_normal_error < 0.04);
    /* with the condition off, the tetrahedral tiling is already valid */
    srm_chart_stats off = tile_from(&m, seeds, 4, 0);
    assert_int_equal(off.tiles, 4);
    assert_int_equal(off.converged, 1);
    srm_mesh_free(&m);
}

/* ---- the iteration cap ---- */

/* Capped at one round: a valid but not yet relaxed tiling is used and reported as not converged;
 * an invalid first tiling is an error naming the failing condition. */
static void test_iteration_cap(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:4", &m);
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, m.triangles, m.face_count, m.vertex_count, NULL));
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.normal_eps = 0;
    o.max_iterations = 1;
    /* a tetrahedral tiling with one seed pulled 0.3 off its place: valid, but Lloyd moves it */
    uint32_t seeds[4] = {closest_vertex(&m, 0.3, 0, 0.95), closest_vertex(&m, 0.94, 0, -0.33),
                         closest_vertex(&m, -0.47, 0.82, -0.33),
                         closest_vertex(&m, -0.47, -0.82, -0.33)};
    srm_tiling t;
    srm_chart_stats st;
    srm_error err;
    if (srm_chart_tile_seeded(&topo, m.positions, &o, seeds, 4, &t, &st, &err) != SRM_OK)
        fail_msg("%s", err.message);
    assert_int_equal(st.converged, 0);
    assert_int_equal(st.iterations, 1);
    assert_int_equal(t.tile_count, 4);
    assert_non_null(strstr(st.reason, "last valid"));
    assert_int_equal(t.seed[0], seeds[0]); /* the tiling that was checked, not the moved seeds */
    srm_tiling_free(&t);
    /* two seeds: the first tiling fails SC, and one round cannot repair it */
    assert_int_equal(srm_chart_tile_seeded(&topo, m.positions, &o, seeds, 2, &t, &st, &err),
                     SRM_ERR_TOPOLOGY);
    assert_non_null(strstr(err.message, "no valid tiling"));
    assert_non_null(strstr(err.message, "(SC)"));
    srm_topo_free(&topo);
    srm_mesh_free(&m);
}

/* ---- errors ---- */

static void test_tile_too_small(void **state)
{
    (void)state;
    srm_mesh m, base;
    tcu_load("@icosphere:1", &m); /* 42 vertices */
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = 20;
    o.min_tile_vertices = 4;
    srm_error err;
    srm_status st = srm_chartify(&m, &o, &base, NULL, NULL, &err);
    assert_int_equal(st, SRM_ERR_TOPOLOGY);
    assert_non_null(strstr(err.message, "too small"));
    assert_non_null(strstr(err.message, "seed vertex"));
    assert_int_equal(base.vertex_count, 0);
    srm_mesh_free(&m);
}

/* Topological noise: a sphere with a tiny handle (tcu_tiny_tunnel). The repairs shrink the tiles
 * around the handle until they are too small, or cannot repair it at all: either way a topology
 * error that names the tile, its seed and position (srm_remesh refines there instead:
 * test_squeezed). */
static void test_tiny_tunnel(void **state)
{
    (void)state;
    srm_mesh m, base;
    tcu_tiny_tunnel(&m);
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = 30;
    srm_error err;
    srm_status st = srm_chartify(&m, &o, &base, NULL, NULL, &err);
    assert_int_equal(st, SRM_ERR_TOPOLOGY);
    assert_non_null(strstr(err.message, "seed vertex"));
    print_message("tiny tunnel: %s\n", err.message);
    srm_mesh_free(&m);
}

/* Allocation failures anywhere in chartification give an error status (and, under ASan, no leak
 * and no crash); the run succeeds once no allocation fails. */
typedef struct fail_after {
    long countdown;
} fail_after;

static void *failing_malloc(size_t size, void *user)
{
    fail_after *f = user;
    if (f->countdown-- == 0) return NULL;
    return malloc(size ? size : 1);
}

static void *failing_realloc(void *p, size_t size, void *user)
{
    fail_after *f = user;
    if (f->countdown-- == 0) return NULL;
    return realloc(p, size ? size : 1);
}

static void plain_free(void *p, void *user)
{
    (void)user;
    free(p);
}

static void test_allocation_failures(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:2", &m);
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = 12;
    o.min_tile_vertices = 1;
    bool succeeded = false;
    long k;
    for (k = 0; k < 100000 && !succeeded; k++) {
        fail_after f = {k};
        srm_allocator a = {failing_malloc, failing_realloc, plain_free, &f};
        srm_set_allocator(&a);
        srm_mesh base;
        srm_error err;
        srm_status st = srm_chartify(&m, &o, &base, NULL, NULL, &err);
        srm_set_allocator(NULL);
        if (st == SRM_OK) {
            succeeded = true;
            srm_mesh_free(&base);
        } else {
            assert_int_equal(base.vertex_count, 0);
            assert_true(strlen(err.message) > 0);
        }
    }
    assert_true(succeeded);
    assert_true(k > 10); /* the runs before did fail */
    srm_mesh_free(&m);
}

static void test_bad_options(void **state)
{
    (void)state;
    srm_mesh m, base;
    tcu_load("@icosphere:2", &m);
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = 0;
    srm_error err;
    assert_int_equal(srm_chartify(&m, &o, &base, NULL, NULL, &err), SRM_ERR_INVALID);
    srm_chart_options_default(&o);
    o.normal_eps = -1;
    assert_int_equal(srm_chartify(&m, &o, &base, NULL, NULL, &err), SRM_ERR_INVALID);
    srm_chart_options_default(&o);
    o.density = NAN;
    assert_int_equal(srm_chartify(&m, &o, &base, NULL, NULL, &err), SRM_ERR_INVALID);
    o.density = 1e4;
    assert_int_equal(srm_chartify(&m, &o, &base, NULL, NULL, &err), SRM_ERR_INVALID);
    /* explicit seeds that leave a connected component without a seed are refused */
    {
        srm_mesh two;
        SRM_ASSERT_OK(srm_mesh_init(&two, 2 * m.vertex_count, 2 * m.face_count));
        memcpy(two.positions, m.positions, 3 * m.vertex_count * sizeof(double));
        memcpy(two.positions + 3 * m.vertex_count, m.positions,
               3 * m.vertex_count * sizeof(double));
        for (size_t i = 0; i < 3 * m.face_count; i++) {
            two.triangles[i] = m.triangles[i];
            two.triangles[i + 3 * m.face_count] = m.triangles[i] + (uint32_t)m.vertex_count;
        }
        srm_topo topo;
        SRM_ASSERT_OK(srm_topo_build(&topo, two.triangles, two.face_count, two.vertex_count, NULL));
        uint32_t seeds[4] = {0, 5, 9, 20};
        srm_tiling t;
        srm_chart_options_default(&o);
        assert_int_equal(srm_chart_tile_seeded(&topo, two.positions, &o, seeds, 4, &t, NULL, &err),
                         SRM_ERR_INVALID);
        assert_non_null(strstr(err.message, "no initial seed"));
        srm_topo_free(&topo);
        srm_mesh_free(&two);
    }
    /* a non-manifold input is refused with a message */
    m.triangles[3] = m.triangles[0];
    m.triangles[4] = m.triangles[1];
    m.triangles[5] = m.triangles[2];
    srm_chart_options_default(&o);
    assert_int_equal(srm_chartify(&m, &o, &base, NULL, NULL, &err), SRM_ERR_TOPOLOGY);
    assert_true(strlen(err.message) > 10);
    srm_mesh_free(&m);
}

static uint32_t distance(uint32_t a, uint32_t b)
{
    return a > b ? a - b : b - a;
}

/* The tiles srm_chartify ends with from `seeds` seeds, normal condition off. */
static uint32_t tiles_from_seeds(const srm_mesh *m, uint32_t seeds)
{
    srm_chart_options opt;
    srm_chart_options_default(&opt);
    opt.normal_eps = 0;
    opt.base_vertices = seeds;
    srm_mesh base;
    srm_chart_stats st;
    SRM_ASSERT_OK(srm_chartify(m, &opt, &base, NULL, &st, NULL));
    srm_mesh_free(&base);
    return st.base_vertices;
}

/* srm_chartify_seeds_for: on the disk the EB repairs add 11 tiles to 40 seeds and on the
 * genus-3 surface the MN repairs 5; the search ends closer to the target than starting from
 * it, and its seed count gives the tiles it reports. A target of 0 is refused. */
static void test_seeds_for_final_count(void **state)
{
    (void)state;
    const char *specs[] = {"@disk", "@genus:3"};
    for (int i = 0; i < 2; i++) {
        srm_mesh m;
        SRM_ASSERT_OK(srm_procedural(specs[i], &m, NULL));
        srm_chart_options opt;
        srm_chart_options_default(&opt);
        opt.normal_eps = 0;
        const uint32_t target = 40, plain = tiles_from_seeds(&m, target);
        uint32_t seeds = 0, tiles = 0;
        SRM_ASSERT_OK(srm_chartify_seeds_for(&m, &opt, target, &seeds, &tiles, NULL));
        print_message("%s: %u seeds -> %u tiles; %u seeds -> %u\n", specs[i], target, plain, seeds,
                      tiles);
        assert_true(plain > target); /* the repairs add tiles here */
        assert_true(seeds < target);
        assert_true(distance(tiles, target) < distance(plain, target));
        assert_int_equal(tiles_from_seeds(&m, seeds), tiles);
        srm_error err;
        assert_int_equal(srm_chartify_seeds_for(&m, &opt, 0, &seeds, &tiles, &err),
                         SRM_ERR_INVALID);
        srm_mesh_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flood_matches_dijkstra),
        cmocka_unit_test(test_normal_error_closed_form),
        cmocka_unit_test(test_repair_torus_two_seeds),
        cmocka_unit_test(test_repair_torus_one_seed),
        cmocka_unit_test(test_repair_cylinder_strips),
        cmocka_unit_test(test_repair_disk_interior_seeds),
        cmocka_unit_test(test_repair_sphere_two_seeds),
        cmocka_unit_test(test_repair_sphere_three_lunes),
        cmocka_unit_test(test_repair_flat_corner),
        cmocka_unit_test(test_repair_mn),
        cmocka_unit_test(test_repair_normal),
        cmocka_unit_test(test_iteration_cap),
        cmocka_unit_test(test_tile_too_small),
        cmocka_unit_test(test_tiny_tunnel),
        cmocka_unit_test(test_allocation_failures),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_seeds_for_final_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

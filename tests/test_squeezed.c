/* Local refinement where the topology squeezes tiles: srm_split_marked_faces keeps the surface
 * and its topology exactly and stays conforming; srm_remesh refines around a tiny tunnel that
 * chartification alone refuses (test_chart's test_tiny_tunnel) and keeps the genus. */
#include "remesh_check.h"
#include "test_chart_util.h"

#include "chart/chart.h"
#include "core/split.h"
#include "core/validate.h"

#include <math.h>
#include <string.h>

/* Σ over faces of the cross product: twice the vector area, which only a change of the surface
 * or of its orientation can change. */
static void vector_area(const srm_mesh *m, double out[3])
{
    out[0] = out[1] = out[2] = 0.0;
    for (size_t f = 0; f < m->face_count; f++) {
        double n[3];
        srm_face_normal(m->positions, m->triangles + 3 * f, n);
        for (int k = 0; k < 3; k++) out[k] += n[k];
    }
}

/* Whether x is the midpoint of an edge of m (brute force: small meshes). */
static bool is_edge_midpoint(const srm_mesh *m, const double *x)
{
    for (size_t f = 0; f < m->face_count; f++)
        for (int k = 0; k < 3; k++) {
            const double *a = m->positions + 3 * (size_t)m->triangles[3 * f + k];
            const double *b = m->positions + 3 * (size_t)m->triangles[3 * f + (k + 1) % 3];
            if (fabs(0.5 * (a[0] + b[0]) - x[0]) + fabs(0.5 * (a[1] + b[1]) - x[1]) +
                    fabs(0.5 * (a[2] + b[2]) - x[2]) < 1e-15)
                return true;
        }
    return false;
}

/* What a split must not change: the original vertices (bit for bit), the area and vector area
 * (same surface, same orientation), the Euler characteristic and the boundary loops (a
 * T-junction would open a slit: more loops, another χ), manifoldness; and every new vertex is
 * an edge midpoint of m, no face degenerate. */
static void check_same_surface(const srm_mesh *m, const srm_mesh *fine)
{
    assert_memory_equal(fine->positions, m->positions, 3 * sizeof(double) * m->vertex_count);
    for (size_t v = m->vertex_count; v < fine->vertex_count; v++)
        assert_true(is_edge_midpoint(m, fine->positions + 3 * v));
    SRM_ASSERT_NEAR(srm_mesh_area(fine), srm_mesh_area(m), 1e-12 * srm_mesh_area(m));
    double a0[3], a1[3];
    vector_area(m, a0);
    vector_area(fine, a1);
    for (int k = 0; k < 3; k++) SRM_ASSERT_NEAR(a1[k], a0[k], 1e-12 * srm_mesh_area(m));
    long chi0, loops0, chi1, loops1;
    tcu_topology(m, &chi0, &loops0);
    tcu_topology(fine, &chi1, &loops1);
    assert_int_equal(chi1, chi0);
    assert_int_equal(loops1, loops0);
    srm_mesh_report rep;
    SRM_ASSERT_OK(srm_mesh_analyze(fine, &rep, NULL));
    assert_true(rep.manifold && rep.oriented);
    assert_int_equal(rep.degenerate_face_count, 0);
    srm_mesh_report_free(&rep);
}

/* Splits the faces of `spec` chosen by `pick`, checks check_same_surface and that every marked
 * face was split. Returns the refined mesh. */
static void check_split(const char *spec, bool (*pick)(const double *centroid), srm_mesh *fine)
{
    srm_mesh m;
    tcu_load(spec, &m);
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    uint8_t *marked = calloc(m.face_count + 1, 1);
    size_t marked_count = 0;
    for (size_t f = 0; f < m.face_count; f++) {
        double c[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) c[d] += m.positions[3 * (size_t)m.triangles[3 * f + k] + d] / 3;
        marked[f] = pick(c);
        marked_count += marked[f];
    }
    assert_true(marked_count > 0 && marked_count < m.face_count);
    SRM_ASSERT_OK(srm_split_marked_faces(&t, m.positions, NULL, marked, NULL, fine, NULL, NULL, NULL));
    check_same_surface(&m, fine);
    /* a marked face is split 1-to-4: its three edge midpoints are all vertices now */
    for (size_t f = 0; f < m.face_count; f++) {
        if (!marked[f]) continue;
        for (int k = 0; k < 3; k++) {
            const double *a = m.positions + 3 * (size_t)m.triangles[3 * f + k];
            const double *b = m.positions + 3 * (size_t)m.triangles[3 * f + (k + 1) % 3];
            bool found = false;
            for (size_t v = m.vertex_count; v < fine->vertex_count && !found; v++) {
                const double *x = fine->positions + 3 * v;
                found = x[0] == 0.5 * (a[0] + b[0]) && x[1] == 0.5 * (a[1] + b[1]) && x[2] == 0.5 * (a[2] + b[2]);
            }
            assert_true(found);
        }
    }
    free(marked);
    srm_topo_free(&t);
    srm_mesh_free(&m);
}

static bool left_half(const double *c) { return c[0] < 0.0; }
static bool thin_band(const double *c) { return fabs(c[0] - 0.1) < 0.05; }

static void test_split_disk_half(void **state)
{
    (void)state;
    srm_mesh fine;
    check_split("@disk:6", left_half, &fine);
    srm_mesh_free(&fine);
}

/* a band one or two faces wide: the closure (faces with two split edges get the third) and the
 * halved faces on both of its sides */
static void test_split_torus_band(void **state)
{
    (void)state;
    srm_mesh fine;
    check_split("@torus:1,0.4,24,12", thin_band, &fine);
    srm_mesh_free(&fine);
}

/* Marking every face is the plain 1-to-4 subdivision: V + E vertices, 4F faces. */
static void test_split_everything(void **state)
{
    (void)state;
    srm_mesh m, fine;
    tcu_load("@icosphere:1", &m);
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    uint8_t *marked = calloc(m.face_count, 1);
    memset(marked, 1, m.face_count);
    SRM_ASSERT_OK(srm_split_marked_faces(&t, m.positions, NULL, marked, NULL, &fine, NULL, NULL, NULL));
    assert_int_equal(fine.vertex_count, m.vertex_count + t.edge_count);
    assert_int_equal(fine.face_count, 4 * m.face_count);
    srm_mesh_free(&fine);
    /* the second coordinate set is extended with its own midpoints */
    double *shape = malloc(3 * sizeof(double) * m.vertex_count), *fine_shape = NULL;
    for (size_t i = 0; i < 3 * m.vertex_count; i++) shape[i] = 2.0 * m.positions[i];
    SRM_ASSERT_OK(srm_split_marked_faces(&t, m.positions, shape, marked, NULL, &fine, &fine_shape, NULL, NULL));
    for (size_t i = 0; i < 3 * fine.vertex_count; i++) assert_true(fine_shape[i] == 2.0 * fine.positions[i]);
    srm_free(fine_shape);
    free(shape);
    free(marked);
    srm_mesh_free(&fine);
    srm_topo_free(&t);
    srm_mesh_free(&m);
}

static double longest_edge(const srm_mesh *m)
{
    double longest = 0.0;
    for (size_t f = 0; f < m->face_count; f++)
        for (int k = 0; k < 3; k++) {
            const double d = srm_distance3(m->positions + 3 * (size_t)m->triangles[3 * f + k],
                                           m->positions + 3 * (size_t)m->triangles[3 * f + (k + 1) % 3]);
            if (d > longest) longest = d;
        }
    return longest;
}

/* Flags the edges of (t, x) longer than limit; returns how many. */
static uint32_t flag_long_edges(const srm_topo *t, const double *x, double limit, uint8_t *flag)
{
    uint32_t n = 0;
    for (uint32_t e = 0; e < t->edge_count; e++) {
        const uint32_t h = t->edge_he[e];
        flag[e] = srm_distance3(x + 3 * (size_t)t->tri[h], x + 3 * (size_t)t->tri[srm_he_next(h)]) > limit;
        n += flag[e];
    }
    return n;
}

/* One pass of srm_split_marked_edges over the edges longer than limit. */
static uint32_t split_long(const srm_mesh *m, double limit, srm_mesh *fine)
{
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m->triangles, m->face_count, m->vertex_count, NULL));
    uint8_t *flag = malloc(t.edge_count + 1);
    const uint32_t n = flag_long_edges(&t, m->positions, limit, flag);
    SRM_ASSERT_OK(srm_split_marked_edges(&t, m->positions, flag, fine, NULL));
    free(flag);
    srm_topo_free(&t);
    return n;
}

/* Splits the long edges of `spec` pass after pass: each pass keeps the surface
 * (check_same_surface), adds one vertex per flagged edge, and shortens the longest edge still
 * too long by at least 13 % (the bound of split.h: the diagonal of a face with two split
 * edges); at the end no edge is longer than `limit`. Returns the passes. */
static int check_long_edge_passes(const char *spec, double limit)
{
    srm_mesh m;
    tcu_load(spec, &m);
    int passes = 0;
    for (;; passes++) {
        assert_true(passes < 40);
        srm_mesh fine;
        const uint32_t split = split_long(&m, limit, &fine);
        assert_int_equal(fine.vertex_count, m.vertex_count + split);
        check_same_surface(&m, &fine);
        const double before = longest_edge(&m), after = longest_edge(&fine);
        srm_mesh_free(&m);
        m = fine;
        if (!split) break;
        assert_true(after <= fmax(limit, 0.87 * before));
    }
    assert_true(longest_edge(&m) <= limit);
    srm_mesh_free(&m);
    return passes;
}

/* A tube tessellated in strips (triangles 1.18 x 0.065 with a diagonal: two long edges per
 * face, the corner-cut template) and a sphere at the median edge length (faces with one, two
 * and three long edges side by side). */
static void test_split_long_edges(void **state)
{
    (void)state;
    const int tube = check_long_edge_passes("@cylinder:40,96,35", 0.3);
    assert_int_equal(tube, 2); /* 1.18 / 4 = 0.295 ≤ 0.3: two halvings, the diagonals with them */
    check_long_edge_passes("@bumpy:2,0.3,3", 0.12);
    check_long_edge_passes("@disk:6", 0.1);
    /* one face (a, b, o) with |bo| = √8 and |oa| = √13 over the limit: the corner at o is cut,
     * the rest split along the shorter diagonal, b to the midpoint of oa (√1.25, not √5 from a
     * to that of bo), so the longest edge left is half of oa */
    srm_mesh m, fine;
    SRM_ASSERT_OK(srm_mesh_init(&m, 3, 1));
    const double x[9] = {0, 0, 0, 1, 0, 0, 3, 2, 0};
    memcpy(m.positions, x, sizeof x);
    for (uint32_t k = 0; k < 3; k++) m.triangles[k] = k;
    assert_int_equal(split_long(&m, 1.5, &fine), 2);
    assert_int_equal(fine.face_count, 3);
    check_same_surface(&m, &fine);
    SRM_ASSERT_NEAR(longest_edge(&fine), 0.5 * sqrt(13.0), 1e-15);
    srm_mesh_free(&fine);
    srm_mesh_free(&m);
}

/* The angle at corner a of triangle (a, b, c), in degrees. */
static double corner_angle(const double *a, const double *b, const double *c)
{
    double uv = 0, uu = 0, vv = 0;
    for (int d = 0; d < 3; d++) {
        uv += (b[d] - a[d]) * (c[d] - a[d]);
        uu += (b[d] - a[d]) * (b[d] - a[d]);
        vv += (c[d] - a[d]) * (c[d] - a[d]);
    }
    return acos(uv / sqrt(uu * vv)) * 45.0 / atan(1.0);
}

static double triangle_min_angle(const double *a, const double *b, const double *c)
{
    return fmin(corner_angle(a, b, c), fmin(corner_angle(b, c, a), corner_angle(c, a, b)));
}

/* The smallest corner angle of a mesh; with `halving`, the smallest angle any face would have
 * after one halving across any of its edges (what a single cut can do to this mesh). */
static double min_angle(const srm_mesh *m, bool halving)
{
    double worst = 180.0;
    for (size_t f = 0; f < m->face_count; f++)
        for (int k = 0; k < 3; k++) {
            const double *a = m->positions + 3 * (size_t)m->triangles[3 * f + k];
            const double *b = m->positions + 3 * (size_t)m->triangles[3 * f + (k + 1) % 3];
            const double *c = m->positions + 3 * (size_t)m->triangles[3 * f + (k + 2) % 3];
            if (!halving) {
                worst = fmin(worst, corner_angle(a, b, c));
                continue;
            }
            double mid[3];
            for (int d = 0; d < 3; d++) mid[d] = 0.5 * (a[d] + b[d]);
            worst = fmin(worst, fmin(triangle_min_angle(a, mid, c), triangle_min_angle(mid, b, c)));
        }
    return worst;
}

/* Four rounds on a disk, each splitting the faces within 0.3 of a centre that moves by 0.15,
 * so that every round's boundary crosses the faces the previous one halved. With the halved
 * faces' flags passed on, no lineage is halved twice: the smallest angle stays at least what
 * one halving of an input face gives. Without them it keeps falling (the scenario does
 * exercise it). *once gets that bound. */
static double rounds_min_angle(bool pass_flags, double *once)
{
    srm_mesh m;
    tcu_load("@disk:8", &m);
    *once = min_angle(&m, true);
    uint8_t *halved = NULL;
    for (int round = 0; round < 4; round++) {
        srm_topo t;
        SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
        uint8_t *marked = calloc(m.face_count, 1);
        for (size_t f = 0; f < m.face_count; f++) {
            double c[2] = {0, 0};
            for (int k = 0; k < 3; k++)
                for (int d = 0; d < 2; d++) c[d] += m.positions[3 * (size_t)m.triangles[3 * f + k] + d] / 3;
            marked[f] = hypot(c[0] - 0.15 * round, c[1]) < 0.3;
        }
        srm_mesh fine;
        uint8_t *fine_halved = NULL;
        SRM_ASSERT_OK(srm_split_marked_faces(&t, m.positions, NULL, marked, pass_flags ? halved : NULL, &fine, NULL,
                                             &fine_halved, NULL));
        free(marked);
        srm_free(halved);
        halved = fine_halved;
        srm_topo_free(&t);
        srm_mesh_free(&m);
        m = fine;
    }
    double a = min_angle(&m, false);
    srm_free(halved);
    srm_mesh_free(&m);
    return a;
}

static void test_split_rounds_keep_angles(void **state)
{
    (void)state;
    double once;
    const double with = rounds_min_angle(true, &once), without = rounds_min_angle(false, &once);
    print_message("smallest angle after 4 rounds: %.2f° with the halved flags, %.2f° without; one halving: %.2f°\n",
                  with, without, once);
    assert_true(with >= once - 1e-9);
    assert_true(without < once - 1.0);
}

/* Remeshes m, which must need local refinement, and checks what the refinement promises. */
static srm_result *remesh_refined(const srm_mesh *m, uint32_t base, uint32_t level, const char *what)
{
    srm_result *r = remesh_or_fail(m, base, level, what);
    const srm_chart_stats *c = &r->stats.chart;
    print_message("%u refinements, %u vertices added, %u tiles, smallest %u\n", c->refine_rounds,
                  c->refined_vertices, c->tiles, c->min_tile_size);
    assert_true(c->refine_rounds >= 1 && c->refine_rounds <= SRM_CHART_REFINE_ROUNDS);
    assert_true(c->refined_vertices > 0);
    assert_true(c->min_tile_size >= 4); /* the default min_tile_vertices */
    assert_int_equal(r->stats.input.vertices, m->vertex_count); /* the caller's input */
    /* per-vertex tiles for exactly the caller's vertices; base vertices on the input */
    for (size_t v = 0; v < m->vertex_count; v++) assert_true(r->tile_of_vertex[v] < r->base.vertex_count);
    double *d = malloc(sizeof(double) * r->base.vertex_count);
    SRM_ASSERT_OK(srm_vertex_distances(&r->base, m, 1, d, NULL));
    for (size_t b = 0; b < r->base.vertex_count; b++) assert_true(d[b] < 1e-12);
    free(d);
    return r;
}

/* A thin tube of four vertices around: no tile may wrap around it, so chartification alone
 * ends with tiles of one vertex (`srmesh chartify` refuses it). The remesher splits its edges
 * around (0.157 long, over a third of the tiles of 20 base vertices), which gives the tiles
 * enough vertices without the local refinement, and keeps every invariant, the genus included,
 * and without the fit its output lies on the input. The tube's creases are right angles, where an output face
 * spanning one may face away from the input face nearest to it (srm_count_flipped_faces'
 * caveat): one face in 10880 did, hence a bound. */
static void test_remesh_thin_torus(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@torus:1,0.1,48,4", &m);
    srm_result *r = remesh_fit_or_fail(&m, 20, 3, 0, "@torus:1,0.1,48,4 without the fit");
    assert_true(r->stats.long_edges_split > 0);
    check_remesh_invariants_flips(&m, r, 2e-4);
    double *d = malloc(sizeof(double) * r->mesh.vertex_count);
    SRM_ASSERT_OK(srm_vertex_distances(&r->mesh, &m, 1, d, NULL));
    double worst = 0;
    for (size_t v = 0; v < r->mesh.vertex_count; v++) worst = fmax(worst, d[v]);
    print_message("thin torus: output vertices within %g of the input\n", worst);
    /* the tube's radius is 0.1; the blend of the chart inverses cuts its right-angle creases
     * by about 1 % of it (1.27e-3 since its 192 edges around, 0.157 long, are split first for
     * tiles of 0.42; under 1e-3 before) */
    assert_true(worst < 2e-3);
    free(d);
    srm_result_free(r);
    srm_mesh_free(&m);
}

/* The sphere with a tiny squashed tunnel that test_chart's chartification refuses: remeshed,
 * genus kept. The tube's walls lie a few hundredths apart, and there the unfolding cannot tell
 * the sheets apart (9 of 2752 faces fold, all in the tube): the folds are bounded, not 0. */
static void test_remesh_tiny_tunnel(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_tiny_tunnel(&m);
    srm_result *r = remesh_refined(&m, 30, 2, "the tiny tunnel");
    check_remesh_invariants_flips(&m, r, 0.01);
    /* local: the tunnel and two rings around its tiles, not the sphere (2562 vertices) */
    assert_true(r->stats.chart.refined_vertices < m.vertex_count / 4);
    srm_result_free(r);
    srm_mesh_free(&m);
}

/* A tube three vertices around and 0.005 thick is too thin for the paper's Euclidean tiles
 * (density 1) even after 4 refinements: the error says how much was refined, and a seed it
 * names is one of the caller's vertices or is called a refinement midpoint, never a vertex
 * number the input does not have. (With the default density the same tube is remeshed after
 * 2 refinements, with 1894 base vertices.) */
static void test_refining_gives_up_clearly(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@torus:1,0.005,600,3", &m);
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 60;
    opt.density = 1.0;
    srm_result *r = NULL;
    srm_error err;
    srm_error_clear(&err);
    assert_int_equal(srm_remesh(&m, &opt, &r, &err), SRM_ERR_TOPOLOGY);
    assert_null(r);
    print_message("%s\n", err.message);
    assert_non_null(strstr(err.message, "after refining the input there 4 times"));
    const char *v = strstr(err.message, "seed vertex ");
    if (v) assert_true(strtoul(v + 12, NULL, 10) < m.vertex_count);
    else assert_non_null(strstr(err.message, "seed (a refinement midpoint)"));
    srm_mesh_free(&m);
}

/* Every allocation of the refining chartification fails once in turn, with the exaggerated
 * shape as its own array (the anisotropic path) and following the positions: each run ends in
 * SRM_ERR_NOMEM with a message or in success, and once the caller has freed its mesh, topology
 * and shape (which the call may have replaced by refined ones) no block is left. Everything
 * is allocated through the hooks, so the count covers the replaced arrays too. */
static void test_refining_allocation_failures(void **state)
{
    (void)state;
    for (int separate = 0; separate < 2; separate++) {
        size_t runs = 0, nomem = 0;
        bool succeeded = false;
        for (size_t n = 1; !succeeded; n++) {
            srm_test_counting_hooks f = {0, 0, 0, 0};
            srm_allocator a = srm_test_counting_allocator(&f);
            srm_set_allocator(&a);
            srm_mesh m;
            tcu_load("@torus:1,0.1,48,4", &m);
            srm_topo t;
            SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
            double *shape = m.positions;
            if (separate) {
                shape = srm_alloc_array(m.vertex_count, 3 * sizeof(double));
                for (size_t k = 0; k < 3 * m.vertex_count; k++) shape[k] = 1.5 * m.positions[k];
            }
            srm_chart_options o;
            srm_chart_options_default(&o);
            o.base_vertices = 12;
            srm_tiling tiling;
            srm_chart_stats stats;
            srm_error err;
            srm_error_clear(&err);
            f.fail_at = f.calls + n;
            srm_status st = srm_chart_tile_refining(&m, &t, &shape, &o, &tiling, &stats, &err);
            const size_t failed = f.failed;
            f.fail_at = 0;
            if (st == SRM_OK) srm_tiling_free(&tiling);
            if (separate) srm_free(shape);
            srm_topo_free(&t);
            srm_mesh_free(&m);
            srm_set_allocator(NULL);
            runs++;
            if (f.live != 0) fail_msg("allocation %zu failing leaks %ld blocks (%s)", n, f.live, err.message);
            if (st == SRM_OK) {
                succeeded = failed == 0;
                assert_true(stats.refine_rounds >= 1);
            } else {
                assert_int_equal(st, SRM_ERR_NOMEM);
                assert_true(err.message[0] != '\0');
                nomem++;
            }
        }
        print_message("refining chartification (%s shape): %zu runs, %zu out of memory\n",
                      separate ? "separate" : "following", runs, nomem);
        assert_true(nomem > runs / 2);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_split_disk_half),
        cmocka_unit_test(test_split_torus_band),
        cmocka_unit_test(test_split_everything),
        cmocka_unit_test(test_split_rounds_keep_angles),
        cmocka_unit_test(test_split_long_edges),
        cmocka_unit_test(test_remesh_thin_torus),
        cmocka_unit_test(test_remesh_tiny_tunnel),
        cmocka_unit_test(test_refining_allocation_failures),
        cmocka_unit_test(test_refining_gives_up_clearly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

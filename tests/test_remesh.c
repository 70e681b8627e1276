/* The whole remesher on built-in models: the invariants of remesh_check.h, a sphere staying on
 * the sphere, determinism, and clear errors for input it cannot handle. */
#include "remesh_check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static srm_result *remesh(const char *spec, uint32_t base, uint32_t level, srm_mesh *in)
{
    SRM_ASSERT_OK(srm_procedural(spec, in, NULL));
    return remesh_or_fail(in, base, level, spec);
}

static void check_model(const char *spec, uint32_t base, uint32_t level)
{
    srm_mesh in;
    srm_result *r = remesh(spec, base, level, &in);
    check_remesh_invariants(&in, r);
    srm_result_free(r);
    srm_mesh_free(&in);
}

static void test_icosphere(void **state)
{
    (void)state;
    check_model("@icosphere:4", 40, 3);
}

static void test_torus(void **state)
{
    (void)state;
    check_model("@torus", 40, 3);
}

static void test_genus2(void **state)
{
    (void)state;
    check_model("@genus:2", 60, 2);
}

static void test_disk(void **state)
{
    (void)state;
    check_model("@disk", 20, 3);
}

static void test_cylinder(void **state)
{
    (void)state;
    check_model("@cylinder", 30, 3);
}

/* A tube of 20 x 1 tessellated in strips 1.18 long (48 around, 18 rings) against tiles about
 * 1.6 across (base 50): each strip triangle lies in no chart whole, so unsplit the output
 * folded 26 of 1616 faces, with 45 samples in no chart. Its long edges are split first: no
 * fold, every sample covered (check_remesh_invariants), without the fit every output vertex on the input, whose
 * faces lie between radius cos(π/48) (the middle of a chord) and 1. */
static void test_needle_strips_split(void **state)
{
    (void)state;
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural("@cylinder:20,48,18", &in, NULL));
    srm_result *r = remesh_fit_or_fail(&in, 50, 2, 0, "@cylinder:20,48,18 without the fit");
    check_remesh_invariants(&in, r);
    assert_true(r->stats.long_edges_split > 0);
    assert_int_equal(r->stats.long_edges_kept, 0);
    for (size_t v = 0; v < r->mesh.vertex_count; v++) {
        const double *x = r->mesh.positions + 3 * v, radius = hypot(x[0], x[1]);
        assert_true(radius > cos(3.14159265358979323846 / 48) - 1e-9 && radius < 1 + 1e-9);
        assert_true(fabs(x[2]) < 10 + 1e-9);
    }
    srm_result_free(r);
    srm_mesh_free(&in);
}

/* n points of the unit circle at height z, from angle 0 counterclockwise, into x (3n). */
static void put_circle(double *x, uint32_t n, double z)
{
    for (uint32_t k = 0; k < n; k++, x += 3) {
        const double a = 2 * 3.14159265358979323846 * k / n;
        x[0] = cos(a), x[1] = sin(a), x[2] = z;
    }
}

/* A CAD export: a cylinder of radius 1 and height 3, its 64 sides single quads (two triangles
 * 3 long), its caps fans from their centres. Its 130 vertices hold 8 tiles of the 16 vertices
 * each a tile needs; split for 40 base vertices, it gets them (the normal condition makes them
 * 93 at its rims, past twice 40, so the edges are split again for those), and at level 2 the
 * output keeps the rims: every input vertex within 2 % of the diagonal of it (1.1 %; unsplit,
 * 8 base vertices cut the rims by 6.2 %). */
static void test_cad_cylinder(void **state)
{
    (void)state;
    const uint32_t n = 64;
    srm_mesh in;
    SRM_ASSERT_OK(srm_mesh_init(&in, 2 * n + 2, 4 * n));
    put_circle(in.positions, n, 0.0);
    put_circle(in.positions + 3 * n, n, 3.0);
    double *c = in.positions + 6 * n;
    c[0] = c[1] = c[2] = c[3] = c[4] = 0.0, c[5] = 3.0;
    for (uint32_t i = 0; i < n; i++) {
        const uint32_t j = (i + 1) % n, t[4][3] = {{i, j, n + j}, {i, n + j, n + i}, {2 * n, j, i}, {2 * n + 1, n + i, n + j}};
        memcpy(in.triangles + 12 * i, t, sizeof t);
    }
    srm_result *r = remesh_or_fail(&in, 40, 2, "a CAD cylinder");
    check_remesh_invariants(&in, r);
    assert_true(r->stats.long_edges_split > 0);
    assert_int_equal(r->stats.chart.initial_seeds, 40);
    assert_int_equal(r->stats.chart_reruns, 1);
    double *d = malloc(sizeof(double) * in.vertex_count), worst = 0.0;
    SRM_ASSERT_OK(srm_vertex_distances(&in, &r->mesh, 1, d, NULL));
    for (size_t v = 0; v < in.vertex_count; v++) worst = fmax(worst, d[v]);
    print_message("CAD cylinder: %u edges split, input vertices within %g of the output\n",
                  r->stats.long_edges_split, worst);
    assert_true(worst < 0.02 * sqrt(4 + 4 + 9));
    free(d);
    srm_result_free(r);
    srm_mesh_free(&in);
}

/* A cone of radius 1 and height 20 (64 sides, a fan base), as sharp at its tip (18° in all) as
 * a scan's spike but 2π around, 7.7 tiles: no spike, so its sides are split like every other
 * edge, which would take more vertices than allowed for 100 base vertices, so none is (its
 * base split alone, the tip's sides kept, ended with 9 % of max error, against 1.6 % left
 * whole). */
static void test_needle_cone_is_no_spike(void **state)
{
    (void)state;
    const uint32_t n = 64;
    srm_mesh in;
    SRM_ASSERT_OK(srm_mesh_init(&in, n + 2, 2 * n));
    put_circle(in.positions, n, 0.0);
    double *c = in.positions + 3 * n;
    c[0] = c[1] = 0.0, c[2] = 20.0, c[3] = c[4] = c[5] = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        const uint32_t j = (i + 1) % n, t[2][3] = {{i, j, n}, {n + 1, j, i}};
        memcpy(in.triangles + 6 * i, t, sizeof t);
    }
    srm_result *r = remesh_or_fail(&in, 100, 0, "a needle cone");
    assert_int_equal(r->stats.long_edges_split, 0);
    assert_true(r->stats.long_edges_kept > 0);
    srm_result_free(r);
    srm_mesh_free(&in);
}

/* A flat square sheet is reproduced exactly: every output vertex on the square, the output's
 * area that of the square (a corner cut off by one input edge would miss 1/2N² = 5e-5), its
 * four corners output vertices, no face of zero area. Two of the corners are ears (one input
 * face each): split first, they would otherwise have no area in any chart; and the corner
 * tiles are small enough to be pruned, but their seeds stay. */
static void test_square_keeps_corners(void **state)
{
    (void)state;
    srm_mesh in;
    srm_result *r = remesh("@square:100", 40, 2, &in); /* its corner tiles are small */
    check_remesh_invariants(&in, r);
    assert_int_equal(r->stats.ears_split, 2);
    const srm_mesh *out = &r->mesh;
    double area = 0.0;
    for (size_t f = 0; f < out->face_count; f++) {
        const uint32_t *t = out->triangles + 3 * f;
        const double *a = out->positions + 3 * (size_t)t[0], *b = out->positions + 3 * (size_t)t[1],
                     *c = out->positions + 3 * (size_t)t[2];
        double twice = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        assert_true(twice > 1e-12); /* facing +z like the input, none of zero area */
        area += 0.5 * twice;
    }
    assert_true(fabs(area - 1.0) < 1e-9);
    int corners = 0;
    for (size_t v = 0; v < out->vertex_count; v++) {
        const double *x = out->positions + 3 * v;
        assert_true(fabs(x[2]) < 1e-12 && x[0] > -1e-12 && x[0] < 1 + 1e-12 && x[1] > -1e-12 && x[1] < 1 + 1e-12);
        corners += (fabs(x[0]) < 1e-12 || fabs(x[0] - 1) < 1e-12) && (fabs(x[1]) < 1e-12 || fabs(x[1] - 1) < 1e-12);
    }
    assert_int_equal(corners, 4);
    srm_result_free(r);
    srm_mesh_free(&in);
}

/* An ear narrower than 45° is a spike, left to be cut off; a sheet's 90° corner is split. The
 * square's ear at (1, 0) is pulled out along its diagonal until it is 23° wide. */
static void test_narrow_ear_not_split(void **state)
{
    (void)state;
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural("@square:20", &in, NULL));
    double *ear = in.positions + 3 * 20; /* vertex (1, 0) */
    assert_true(ear[0] == 1.0 && ear[1] == 0.0);
    ear[0] = 1.1, ear[1] = -0.1;
    srm_result *r = remesh_or_fail(&in, 20, 1, "@square:20 with a spike");
    assert_int_equal(r->stats.ears_split, 1); /* the other ear, (0, 1) */
    srm_result_free(r);
    srm_mesh_free(&in);
}

/* Every level-4 vertex of a remeshed fine icosphere lies within 1e-3 of the unit sphere (the
 * input's flat triangles of @icosphere:5 sag by at most ~3e-4). */
static void test_sphere_stays_on_sphere(void **state)
{
    (void)state;
    srm_mesh in;
    srm_result *r = remesh("@icosphere:5", 60, 4, &in);
    for (size_t v = 0; v < r->mesh.vertex_count; v++) {
        const double *p = r->mesh.positions + 3 * v;
        SRM_ASSERT_NEAR(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 1e-3);
    }
    srm_result_free(r);
    srm_mesh_free(&in);
}

/* The anisotropic path keeps every invariant of the isotropic one. */
static void test_anisotropic(void **state)
{
    (void)state;
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural("@bumpy:4", &in, NULL));
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 40;
    opt.level = 2;
    srm_result *aniso = NULL;
    opt.aniso = 1.0;
    srm_error err;
    srm_error_clear(&err);
    if (srm_remesh(&in, &opt, &aniso, &err) != SRM_OK) fail_msg("aniso remesh: %s", err.message);
    check_remesh_invariants(&in, aniso);
    srm_result_free(aniso);
    srm_mesh_free(&in);
}

static void test_deterministic(void **state)
{
    (void)state;
    srm_mesh in1, in2;
    srm_result *a = remesh("@bumpy:4", 40, 2, &in1);
    srm_result *b = remesh("@bumpy:4", 40, 2, &in2);
    assert_int_equal(a->mesh.vertex_count, b->mesh.vertex_count);
    assert_memory_equal(a->mesh.positions, b->mesh.positions, 3 * sizeof(double) * a->mesh.vertex_count);
    assert_memory_equal(a->mesh.triangles, b->mesh.triangles, 3 * sizeof(uint32_t) * a->mesh.face_count);
    srm_result_free(a);
    srm_result_free(b);
    srm_mesh_free(&in1);
    srm_mesh_free(&in2);
}

/* A closed mesh too coarse for a base mesh (a regular tetrahedron: 4 vertices, a base needs 12)
 * is split 1-to-4 twice (4 -> 10 -> 34 vertices) and remeshed: the invariants hold, with the
 * fit and without, and without it every output vertex lies on the tetrahedron (on the plane of one of its faces, inside the
 * circumsphere), and each of its four corners is within an eighth of an edge of the output. */
static void test_remeshes_tetrahedron(void **state)
{
    (void)state;
    srm_mesh in;
    SRM_ASSERT_OK(srm_mesh_init(&in, 4, 4));
    const double c[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    const uint32_t t[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    memcpy(in.positions, c, sizeof c);
    memcpy(in.triangles, t, sizeof t);
    srm_options opt;
    srm_options_default(&opt);
    opt.level = 2;
    srm_result *r = NULL;
    /* fitted (the default): no output face turns against the input at the sharp corners, where
     * a face already 50 degrees off may not turn the guard's other 60 */
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &r, NULL));
    assert_int_equal(r->stats.coarse_rounds, 2);
    check_remesh_invariants(&in, r);
    assert_true(r->stats.fit.moved > 0);
    srm_result_free(r);
    opt.fit = 0;
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &r, NULL));
    check_remesh_invariants(&in, r);
    for (size_t v = 0; v < r->mesh.vertex_count; v++) {
        const double *p = r->mesh.positions + 3 * v;
        /* the face opposite corner c_k lies on the plane c_k . x = -1 (c_j . c_k = -1, j != k) */
        double best = INFINITY;
        for (int k = 0; k < 4; k++) {
            const double *o = c + 3 * (size_t)k;
            best = fmin(best, fabs(o[0] * p[0] + o[1] * p[1] + o[2] * p[2] + 1.0));
        }
        assert_true(best < 1e-9);
        assert_true(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 3.0 + 1e-9);
    }
    for (int k = 0; k < 4; k++) {
        double near = INFINITY;
        for (size_t v = 0; v < r->mesh.vertex_count; v++) {
            const double *p = r->mesh.positions + 3 * v, *q = c + 3 * k;
            near = fmin(near, sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2])));
        }
        assert_true(near < sqrt(8.0) / 8);
    }
    srm_result_free(r);
    srm_mesh_free(&in);
}

static void test_rejects_non_manifold(void **state)
{
    (void)state;
    srm_mesh m;
    SRM_ASSERT_OK(srm_mesh_init(&m, 5, 3));
    const uint32_t tri[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    memcpy(m.triangles, tri, sizeof tri);
    for (int i = 0; i < 15; i++) m.positions[i] = (double)((i * 7) % 5);
    srm_result *r = NULL;
    srm_error err;
    srm_error_clear(&err);
    assert_int_equal(srm_remesh(&m, NULL, &r, &err), SRM_ERR_TOPOLOGY);
    assert_null(r);
    assert_non_null(strstr(err.message, "manifold"));
    srm_mesh_free(&m);
}

static void test_rejects_bad_options(void **state)
{
    (void)state;
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", &in, NULL));
    srm_options opt;
    srm_options_default(&opt);
    opt.level = SRM_MAX_LEVELS + 1;
    srm_result *r = NULL;
    assert_int_equal(srm_remesh(&in, &opt, &r, NULL), SRM_ERR_INVALID);
    srm_options_default(&opt);
    opt.delta0 = 0.8;
    assert_int_equal(srm_remesh(&in, &opt, &r, NULL), SRM_ERR_INVALID);
    assert_null(r);
    srm_mesh_free(&in);
}

/* A level whose output would not fit the memory limit is refused before the parameterization,
 * naming the highest level that fits; that level runs, and the output's vertex count (the
 * refinement's own) is the count the estimate used: V + E (2^L − 1) + F (2^L − 1)(2^L − 2)/2,
 * at 420 bytes each with the fit (the default), within the limit, while the next level's is not. */
static void test_refuses_output_beyond_memory(void **state)
{
    (void)state;
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural("@icosphere:3", &in, NULL));
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 20;
    opt.level = 7;
    opt.memory_limit = 2e6;
    srm_result *r = NULL;
    srm_error err;
    srm_error_clear(&err);
    assert_int_equal(srm_remesh(&in, &opt, &r, &err), SRM_ERR_NOMEM);
    assert_null(r);
    const char *fits = strstr(err.message, "; level ");
    assert_non_null(strstr(err.message, "level 7 on "));
    assert_non_null(fits);
    unsigned level = 99;
    assert_int_equal(sscanf(fits, "; level %u fits", &level), 1);
    assert_true(level < 7);
    opt.level = level;
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &r, &err));
    const srm_remesh_stats *s = &r->stats;
    const double n = (double)(1u << level), m = 2.0 * n;
    const double v = s->base.vertices + s->base.edges * (n - 1) + s->base.faces * (n - 1) * (n - 2) / 2;
    const double next = s->base.vertices + s->base.edges * (m - 1) + s->base.faces * (m - 1) * (m - 2) / 2;
    assert_true(r->mesh.vertex_count == (size_t)v);
    assert_true(opt.fit);     /* the default */
    const double bytes = 420; /* per output vertex with the fit, srmesh.h */
    assert_true(v * bytes <= opt.memory_limit);
    assert_true(next * bytes > opt.memory_limit);
    srm_result_free(r);
    opt.memory_limit = -1.0;
    assert_int_equal(srm_remesh(&in, &opt, &r, NULL), SRM_ERR_INVALID);
    srm_mesh_free(&in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_icosphere),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_genus2),
        cmocka_unit_test(test_disk),
        cmocka_unit_test(test_square_keeps_corners),
        cmocka_unit_test(test_needle_strips_split),
        cmocka_unit_test(test_cad_cylinder),
        cmocka_unit_test(test_needle_cone_is_no_spike),
        cmocka_unit_test(test_narrow_ear_not_split),
        cmocka_unit_test(test_cylinder),
        cmocka_unit_test(test_sphere_stays_on_sphere),
        cmocka_unit_test(test_anisotropic),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_remeshes_tetrahedron),
        cmocka_unit_test(test_rejects_non_manifold),
        cmocka_unit_test(test_rejects_bad_options),
        cmocka_unit_test(test_refuses_output_beyond_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

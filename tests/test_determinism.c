/* Determinism of the whole remesher (issue 10, DESIGN.md §3): for the same input, options and
 * seed, srm_remesh gives bit-identical results — output positions and faces, the base mesh, the
 * tile labels, the level offsets and every statistic but the timings — across repeated runs and
 * across one and two worker threads. A different seed must change the chartification (else the
 * comparison could not tell anything). Units do not matter: the same mesh scaled by a power of
 * two gives exactly the scaled result, and in other units (x 1e-3, x 1e3) a result on the same
 * surface. */
#include "testutil.h"

#include <math.h>
#include <stdbool.h>

static srm_result *run_aniso(const srm_mesh *in, uint32_t base, uint64_t seed, int threads, double aniso)
{
    srm_options opt;
    srm_options_default(&opt);
    opt.aniso = aniso;
    opt.chart.base_vertices = base;
    opt.chart.seed = seed;
    opt.level = 2;
    opt.passes = 1;
    opt.threads = threads;
    srm_result *r = NULL;
    srm_error err;
    srm_status st = srm_remesh(in, &opt, &r, &err);
    if (st != SRM_OK) fail_msg("srm_remesh (seed %llu, %d threads): %s", (unsigned long long)seed, threads, err.message);
    return r;
}

static srm_result *run(const srm_mesh *in, uint32_t base, uint64_t seed, int threads)
{
    return run_aniso(in, base, seed, threads, 0.0);
}

static bool same_mesh(const srm_mesh *a, const srm_mesh *b)
{
    return a->vertex_count == b->vertex_count && a->face_count == b->face_count &&
           !memcmp(a->positions, b->positions, 3 * sizeof(double) * a->vertex_count) &&
           !memcmp(a->triangles, b->triangles, 3 * sizeof(uint32_t) * a->face_count);
}

/* Everything but the wall-clock times (stats.seconds and stats.chart.seconds). */
static void assert_same_result(const srm_result *a, const srm_result *b, size_t input_vertices, const char *what)
{
    if (!same_mesh(&a->mesh, &b->mesh)) fail_msg("%s: the output meshes differ", what);
    if (!same_mesh(&a->base, &b->base)) fail_msg("%s: the base meshes differ", what);
    if (memcmp(a->tile_of_vertex, b->tile_of_vertex, input_vertices * sizeof *a->tile_of_vertex))
        fail_msg("%s: the tile labels differ", what);
    assert_int_equal(a->level, b->level);
    assert_memory_equal(a->level_vertex_count, b->level_vertex_count, sizeof a->level_vertex_count);
    srm_remesh_stats sa = a->stats, sb = b->stats;
    memset(&sa.seconds, 0, sizeof sa.seconds);
    memset(&sb.seconds, 0, sizeof sb.seconds);
    sa.chart.seconds = sb.chart.seconds = 0;
    assert_memory_equal(&sa.input, &sb.input, sizeof sa.input);
    assert_memory_equal(&sa.base, &sb.base, sizeof sa.base);
    assert_memory_equal(&sa.output, &sb.output, sizeof sa.output);
    if (memcmp(&sa.param, &sb.param, sizeof sa.param))
        fail_msg("%s: param stats differ (energy %.17g vs %.17g, flips %u vs %u, rejected %u vs %u)", what,
                 sa.param.energy_final, sb.param.energy_final, sa.param.flipped_triangles,
                 sb.param.flipped_triangles, sa.param.rejected_regions, sb.param.rejected_regions);
    assert_memory_equal(&sa.chart, &sb.chart, sizeof sa.chart);
}

static void check_model(const char *spec, uint32_t base, double aniso)
{
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural(spec, &in, NULL));
    srm_result *one = run_aniso(&in, base, 3, 1, aniso);
    srm_result *again = run_aniso(&in, base, 3, 1, aniso);
    srm_result *two = run_aniso(&in, base, 3, 2, aniso);
    assert_same_result(one, again, in.vertex_count, "two runs on 1 thread");
    assert_same_result(one, two, in.vertex_count, "1 thread against 2 threads");
    srm_result *other = run_aniso(&in, base, 4, 2, aniso);
    assert_false(same_mesh(&one->base, &other->base) &&
                 !memcmp(one->tile_of_vertex, other->tile_of_vertex, in.vertex_count * sizeof(uint32_t)));
    srm_result_free(one);
    srm_result_free(again);
    srm_result_free(two);
    srm_result_free(other);
    srm_mesh_free(&in);
}

static void test_bumpy(void **state)
{
    (void)state;
    check_model("@bumpy:3", 20, 0.0);
}

static void test_torus(void **state)
{
    (void)state;
    check_model("@torus:1,0.4,48,24", 20, 0.0);
}

/* The exaggerated positions (a Cholesky-based flow) feed the chartification and MVP weights. */
static void test_bumpy_anisotropic(void **state)
{
    (void)state;
    check_model("@bumpy:3", 20, 1.0);
}

static void scale_mesh(srm_mesh *m, double s)
{
    for (size_t i = 0; i < 3 * m->vertex_count; i++) m->positions[i] *= s;
}

static void test_power_of_two_units(void **state)
{
    (void)state;
    srm_mesh in, big;
    SRM_ASSERT_OK(srm_procedural("@bumpy:3", &in, NULL));
    SRM_ASSERT_OK(srm_mesh_copy(&big, &in));
    scale_mesh(&big, 1024.0);
    srm_result *a = run(&in, 20, 3, 2), *b = run(&big, 20, 3, 2);
    scale_mesh(&a->mesh, 1024.0);
    scale_mesh(&a->base, 1024.0);
    assert_true(same_mesh(&a->mesh, &b->mesh));
    assert_true(same_mesh(&a->base, &b->base));
    assert_memory_equal(a->tile_of_vertex, b->tile_of_vertex, in.vertex_count * sizeof(uint32_t));
    srm_result_free(a);
    srm_result_free(b);
    srm_mesh_free(&in);
    srm_mesh_free(&big);
}

/* Every output vertex of a sphere of radius s lies on it (level 2 of @icosphere:3: the input's
 * flat faces sag by ~1.2e-2 s at most, the samples are on them and the fit moves them out by
 * a part of the output's sagitta) */
static void test_other_units(void **state)
{
    (void)state;
    const double scales[] = {1e-3, 1e3, 1e-60, 1e60};
    for (size_t k = 0; k < sizeof scales / sizeof scales[0]; k++) {
        srm_mesh in;
        SRM_ASSERT_OK(srm_procedural("@icosphere:3", &in, NULL));
        scale_mesh(&in, scales[k]);
        srm_result *r = run(&in, 20, 1, 2);
        for (size_t v = 0; v < r->mesh.vertex_count; v++) {
            const double *p = r->mesh.positions + 3 * v;
            double x = p[0] / scales[k], y = p[1] / scales[k], z = p[2] / scales[k];
            double radius = sqrt(x * x + y * y + z * z);
            if (!(fabs(radius - 1) < 2e-2)) /* chords inside, fitted outward by part of that */
                fail_msg("scale %g: output vertex %zu at radius %.17g of the unit sphere", scales[k], v, radius);
        }
        srm_result_free(r);
        srm_mesh_free(&in);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bumpy),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_bumpy_anisotropic),
        cmocka_unit_test(test_power_of_two_units),
        cmocka_unit_test(test_other_units),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

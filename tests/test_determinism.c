/* Determinism of the whole remesher (issue 10, DESIGN.md §3): for the same input, options and
 * seed, srm_remesh gives bit-identical results — output positions and faces, the base mesh, the
 * tile labels, the level offsets and every statistic but the timings — across repeated runs and
 * across one and two worker threads. A different seed must change the chartification (else the
 * comparison could not tell anything). */
#include "testutil.h"

#include <stdbool.h>

static srm_result *run(const srm_mesh *in, uint32_t base, uint64_t seed, int threads)
{
    srm_options opt;
    srm_options_default(&opt);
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

static void check_model(const char *spec, uint32_t base)
{
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural(spec, &in, NULL));
    srm_result *one = run(&in, base, 3, 1);
    srm_result *again = run(&in, base, 3, 1);
    srm_result *two = run(&in, base, 3, 2);
    assert_same_result(one, again, in.vertex_count, "two runs on 1 thread");
    assert_same_result(one, two, in.vertex_count, "1 thread against 2 threads");
    srm_result *other = run(&in, base, 4, 2);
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
    check_model("@bumpy:3", 20);
}

static void test_torus(void **state)
{
    (void)state;
    check_model("@torus:1,0.4,48,24", 20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bumpy),
        cmocka_unit_test(test_torus),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

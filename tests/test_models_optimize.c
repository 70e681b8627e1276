/* The optimizer (paper §4.2–4.3; issue 7) after the real pipeline (clean → chartify → base →
 * initial parameterization) on the built-in surfaces and, when ../shared/models is there, on
 * bunny, horse and 3holes: one pass lowers J, every vertex keeps a valid parameter, no new
 * triangle flips in any chart, the statistics are consistent, and 1 and 2 threads give
 * bit-identical parameterizations. */
#include "testutil.h"

#include "base/base.h"
#include "param/param.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct pipeline {
    srm_mesh mesh;
    srm_topo topo;
    srm_tiling tiling;
    srm_base base;
    srm_atlas atlas;
    srm_mvp mvp;
    srm_uv *uv;
} pipeline;

static void pipeline_build(pipeline *p, const char *spec, uint32_t n)
{
    memset(p, 0, sizeof *p);
    srm_error err;
    if (srm_load_mesh(spec, &p->mesh, NULL, &err) != SRM_OK)
        fail_msg("load %s: %s", spec, err.message);
    SRM_ASSERT_OK(srm_mesh_clean(&p->mesh, NULL, NULL, &err));
    SRM_ASSERT_OK(srm_topo_build(&p->topo, p->mesh.triangles, p->mesh.face_count,
                                 p->mesh.vertex_count, &err));
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = n;
    if (srm_chart_tile(&p->topo, p->mesh.positions, &o, &p->tiling, NULL, &err) != SRM_OK)
        fail_msg("tile %s: %s", spec, err.message);
    if (srm_base_build(&p->mesh, &p->topo, &p->tiling, &p->base, &err) != SRM_OK)
        fail_msg("base %s: %s", spec, err.message);
    srm_chart_params params;
    srm_chart_params_default(&params);
    SRM_ASSERT_OK(srm_atlas_build(&p->atlas, &p->base.topo, &params, &err));
    SRM_ASSERT_OK(srm_mvp_build(&p->mvp, &p->topo, p->mesh.positions, &err));
    p->uv = malloc((p->mesh.vertex_count + 1) * sizeof *p->uv);
    assert_non_null(p->uv);
    if (srm_param_init(&p->topo, p->mesh.positions, &p->mvp, &p->tiling, &p->base, &p->atlas, p->uv,
                       NULL, &err) != SRM_OK)
        fail_msg("init %s: %s", spec, err.message);
}

static void pipeline_free(pipeline *p)
{
    free(p->uv);
    srm_mvp_free(&p->mvp);
    srm_atlas_free(&p->atlas);
    srm_base_free(&p->base);
    srm_tiling_free(&p->tiling);
    srm_topo_free(&p->topo);
    srm_mesh_free(&p->mesh);
}

static void check_model(const char *spec, uint32_t n)
{
    pipeline p;
    pipeline_build(&p, spec, n);
    uint32_t flips0 = srm_count_chart_flips(&p.topo, &p.atlas, p.uv);
    srm_flip_count fc0, fc1;
    srm_param_count_flips(&p.topo, &p.atlas, p.uv, NULL, &fc0, NULL, NULL);
    srm_optimize_stats st;
    srm_error err;
    srm_optimize_options oo = {1, 0, SRM_DEFAULT_STRETCH, SRM_DEFAULT_DENSITY};
    if (srm_param_optimize(&p.topo, p.mesh.positions, &p.mvp, &p.atlas, p.uv, &oo, &st, &err) !=
        SRM_OK)
        fail_msg("optimize %s: %s", spec, err.message);
    uint32_t flips1 = srm_count_chart_flips(&p.topo, &p.atlas, p.uv);
    srm_param_count_flips(&p.topo, &p.atlas, p.uv, NULL, &fc1, NULL, NULL);
    printf("%s (base %u): J %.6g -> %.6g, %u edge + %u vertex regions, %u rejected, %llu L-BFGS "
           "iterations, %.2f + %.2f s; chart flips %u -> %u\n",
           spec, p.atlas.vertex_count, st.energy_initial, st.energy_final, st.edge_regions,
           st.vertex_regions, st.rejected_regions, (unsigned long long)st.lbfgs_iterations,
           st.seconds_edge, st.seconds_vertex, flips0, flips1);
    assert_true(st.energy_final < st.energy_initial);
    SRM_ASSERT_NEAR(st.energy_final, srm_energy(&p.mvp, &p.atlas, p.uv, 1),
                    1e-12 * st.energy_initial);
    assert_true(flips1 <= flips0);
    assert_true(fc1.flipped <= fc0.flipped);
    assert_true(st.edge_regions > 0 && st.edge_regions <= p.base.topo.edge_count);
    assert_true(st.vertex_regions <= p.base.topo.vertex_count);
    uint32_t first;
    uint32_t bad = srm_param_count_invalid(&p.topo, p.base.topo.face_count, p.uv, 1e-12, &first);
    if (bad)
        fail_msg("%s: %u vertices with an invalid u after optimizing (first %u)", spec, bad, first);
    pipeline_free(&p);
}

static void test_bumpy(void **state)
{
    (void)state;
    check_model("@bumpy", 30);
}

static void test_torus(void **state)
{
    (void)state;
    check_model("@torus", 30);
}

static void test_genus2(void **state)
{
    (void)state;
    check_model("@genus:2", 30);
}

/* The real pipeline's parameterization optimized with 1 and 2 threads: bit-identical. */
/* Field by field (srm_uv has padding after face). */
static void assert_same_uv(const srm_uv *a, const srm_uv *b, size_t n)
{
    for (size_t v = 0; v < n; v++) {
        assert_int_equal(a[v].face, b[v].face);
        assert_memory_equal(a[v].bary, b[v].bary, sizeof a[v].bary);
    }
}

static void test_threads_bit_identical(void **state)
{
    (void)state;
    pipeline a, b;
    pipeline_build(&a, "@torus", 30);
    pipeline_build(&b, "@torus", 30);
    assert_same_uv(a.uv, b.uv, a.mesh.vertex_count);
    srm_optimize_stats sa, sb;
    srm_optimize_options one = {1, 1, SRM_DEFAULT_STRETCH, SRM_DEFAULT_DENSITY},
                         two = {1, 2, SRM_DEFAULT_STRETCH, SRM_DEFAULT_DENSITY};
    SRM_ASSERT_OK(srm_param_optimize(&a.topo, a.mesh.positions, &a.mvp, &a.atlas, a.uv, &one,
                                     &sa, NULL));
    SRM_ASSERT_OK(srm_param_optimize(&b.topo, b.mesh.positions, &b.mvp, &b.atlas, b.uv, &two,
                                     &sb, NULL));
    assert_same_uv(a.uv, b.uv, a.mesh.vertex_count);
    assert_memory_equal(&sa.energy_final, &sb.energy_final, sizeof(double));
    assert_int_equal(sa.rejected_regions, sb.rejected_regions);
    pipeline_free(&a);
    pipeline_free(&b);
}

static void model(const char *file, uint32_t n)
{
    const char *path = srm_test_model_path(file);
    if (!path) {
        printf("skipped: %s not found\n", file);
        skip();
    }
    check_model(path, n);
}

static void test_bunny(void **state)
{
    (void)state;
    model("bunny.obj", 149);
}

static void test_horse(void **state)
{
    (void)state;
    model("horse.off", 180);
}

static void test_3holes(void **state)
{
    (void)state;
    model("3holes.off", 60);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bumpy),  cmocka_unit_test(test_torus),
        cmocka_unit_test(test_genus2), cmocka_unit_test(test_threads_bit_identical),
        cmocka_unit_test(test_bunny),  cmocka_unit_test(test_horse),
        cmocka_unit_test(test_3holes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

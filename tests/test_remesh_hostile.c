/* srm_remesh on hostile input through the library API (issue 10): meshes that no reader would
 * produce (indices out of range, NaN positions, nothing at all) and nonsensical options must give
 * a clear error — a status, a message, no result — and never crash or read out of bounds. */
#include "testutil.h"

#include <math.h>

/* An icosphere of 162 vertices: small, closed, genus 0. */
static void sphere(srm_mesh *m)
{
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", m, NULL));
}

static srm_options small_options(void)
{
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 8;
    opt.level = 1;
    opt.threads = 1;
    return opt;
}

/* srm_remesh must fail with `want` and a message containing `text`. */
static void expect_error(const srm_mesh *m, const srm_options *opt, srm_status want, const char *text)
{
    srm_result *r = (srm_result *)&r; /* must be reset to NULL */
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_status st = srm_remesh(m, opt, &r, &err);
    if (st != want) fail_msg("expected %s, got %s: %s", srm_status_str(want), srm_status_str(st), err.message);
    assert_null(r);
    if (!strstr(err.message, text)) fail_msg("the message '%s' does not say '%s'", err.message, text);
}

static void test_index_out_of_range(void **state)
{
    (void)state;
    srm_mesh m;
    sphere(&m);
    srm_options opt = small_options();
    m.triangles[7] = (uint32_t)m.vertex_count; /* one past the end */
    expect_error(&m, &opt, SRM_ERR_INVALID, "face 2 refers to vertex 162, but there are only 162 vertices");
    m.triangles[7] = UINT32_MAX;
    expect_error(&m, &opt, SRM_ERR_INVALID, "refers to vertex");
    srm_mesh_free(&m);
}

static void test_non_finite_positions(void **state)
{
    (void)state;
    srm_mesh m;
    sphere(&m);
    srm_options opt = small_options();
    m.positions[3 * 5 + 1] = NAN;
    expect_error(&m, &opt, SRM_ERR_INVALID, "vertex 5 has a non-finite coordinate");
    m.positions[3 * 5 + 1] = INFINITY;
    expect_error(&m, &opt, SRM_ERR_INVALID, "non-finite");
    opt.aniso = 1.0; /* the exaggeration runs first: it must not see them either */
    expect_error(&m, &opt, SRM_ERR_INVALID, "non-finite");
    srm_mesh_free(&m);
}

static void test_nothing(void **state)
{
    (void)state;
    srm_mesh m;
    memset(&m, 0, sizeof m);
    srm_options opt = small_options();
    expect_error(&m, &opt, SRM_ERR_TOPOLOGY, "no faces");
    SRM_ASSERT_OK(srm_mesh_init(&m, 3, 0));
    for (int i = 0; i < 9; i++) m.positions[i] = i;
    expect_error(&m, &opt, SRM_ERR_TOPOLOGY, "no faces");
    srm_mesh_free(&m);
    assert_int_equal(srm_remesh(NULL, &opt, NULL, NULL), SRM_ERR_INVALID);
}

/* The geometry collapses to a point, or to a segment (every face of zero area). */
static void test_no_area(void **state)
{
    (void)state;
    srm_mesh m;
    sphere(&m);
    srm_options opt = small_options();
    for (size_t v = 0; v < m.vertex_count; v++) {
        m.positions[3 * v] = 2.0;
        m.positions[3 * v + 1] = 0.0;
        m.positions[3 * v + 2] = -1.0;
    }
    expect_error(&m, &opt, SRM_ERR_TOPOLOGY, "no area");
    for (size_t v = 0; v < m.vertex_count; v++) m.positions[3 * v] = (double)v;
    srm_result *r = NULL;
    srm_error err;
    srm_status st = srm_remesh(&m, &opt, &r, &err);
    assert_int_not_equal(st, SRM_OK);
    assert_null(r);
    assert_true(err.message[0] != '\0');
    srm_mesh_free(&m);
}

static void test_bad_options(void **state)
{
    (void)state;
    srm_mesh m;
    sphere(&m);
    srm_options opt = small_options();
    opt.chart.base_vertices = 0;
    expect_error(&m, &opt, SRM_ERR_INVALID, "base vertex count");
    opt = small_options();
    opt.chart.max_iterations = 0;
    expect_error(&m, &opt, SRM_ERR_INVALID, "iteration");
    opt = small_options();
    opt.chart.normal_eps = NAN;
    expect_error(&m, &opt, SRM_ERR_INVALID, "normal");
    opt = small_options();
    opt.aniso = NAN;
    expect_error(&m, &opt, SRM_ERR_INVALID, "anisotropy");
    opt = small_options();
    opt.h = NAN;
    srm_result *r = NULL;
    assert_int_equal(srm_remesh(&m, &opt, &r, NULL), SRM_ERR_INVALID);
    opt = small_options();
    opt.delta0 = NAN;
    assert_int_equal(srm_remesh(&m, &opt, &r, NULL), SRM_ERR_INVALID);
    opt = small_options();
    opt.threads = -3;
    expect_error(&m, &opt, SRM_ERR_INVALID, "thread");
    assert_null(r);
    srm_mesh_free(&m);
}

/* A request far above what the mesh can hold is lowered, not refused. */
static void test_base_cap(void **state)
{
    (void)state;
    srm_mesh m;
    sphere(&m); /* 162 vertices: at most 10 initial seeds */
    srm_options opt = small_options();
    opt.chart.base_vertices = 100000;
    srm_result *r = NULL;
    srm_error err;
    srm_status st = srm_remesh(&m, &opt, &r, &err);
    if (st != SRM_OK) fail_msg("%s", err.message);
    assert_int_equal(r->stats.chart.initial_seeds, 162 / 16);
    assert_int_equal(r->base.vertex_count - r->base.face_count / 2, 2); /* V - E + F = 2, 3F = 2E */
    srm_result_free(r);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_index_out_of_range),
        cmocka_unit_test(test_non_finite_positions),
        cmocka_unit_test(test_nothing),
        cmocka_unit_test(test_no_area),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_base_cap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

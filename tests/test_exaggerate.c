/* Exaggerated positions X~ = (1 + a) X - a X_a (src/aniso/exaggerate.c): identity at a = 0,
 * a sphere is pushed outward by the analytic amount, the boundary and unused vertices stay,
 * bad anisotropy values are rejected. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>

#include "core/topo.h"

static void make(const char *spec, srm_mesh *m)
{
    srm_error err;
    srm_status st = srm_procedural(spec, m, &err);
    if (st != SRM_OK) fail_msg("srm_procedural(%s): %s", spec, err.message);
}

static double *alloc_positions(const srm_mesh *m)
{
    double *x = malloc((3 * m->vertex_count + 1) * sizeof *x);
    assert_non_null(x);
    return x;
}

static double norm3(const double *p) { return sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }

static void test_zero_is_identity(void **state)
{
    (void)state;
    srm_mesh m;
    make("@bumpy:2", &m);
    double *x = alloc_positions(&m);
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_exaggerate(&m, 0.0, NULL, x, &rep, NULL));
    assert_memory_equal(x, m.positions, 3 * m.vertex_count * sizeof *x);
    assert_int_equal(rep.steps, 0); /* no flow was run */
    free(x);
    srm_mesh_free(&m);
}

/* On a round sphere of normalized radius r0 the flow gives r_a (semi-implicit recursion, which
 * the flow follows to ~1e-7, see test_flow), so every vertex must land at
 * r~ = r0 + a (r0 - r_a) > r0, in the original scale. */
static void check_sphere(double a, double time_scale)
{
    srm_mesh m;
    make("@icosphere:3", &m);
    double *x = alloc_positions(&m);
    srm_flow_options opt;
    srm_flow_options_default(&opt);
    opt.time_scale = time_scale;
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_exaggerate(&m, a, &opt, x, &rep, NULL));
    assert_int_equal(rep.steps, SRM_FLOW_DEFAULT_STEPS);
    double diag = rep.bbox_diagonal, r0 = 1.0 / diag; /* unit sphere */
    double ra = r0, dt = a * time_scale / rep.steps;
    for (uint32_t k = 0; k < rep.steps; k++) ra /= 1 + 2 * dt / (ra * ra);
    double expect = (r0 + a * (r0 - ra)) * diag;
    for (size_t v = 0; v < m.vertex_count; v++) {
        double r = norm3(x + 3 * v);
        assert_true(r > norm3(m.positions + 3 * v));
        SRM_ASSERT_NEAR(r / expect, 1.0, 1e-5);
    }
    free(x);
    srm_mesh_free(&m);
}

static void test_sphere_pushed_outward(void **state)
{
    (void)state;
    check_sphere(0.005, 1.0); /* t = a, as in the paper: small a on the unit-diagonal scale */
    check_sphere(0.5, 0.01);  /* stronger extrapolation from a shorter flow */
}

/* Boundary vertices are fixed by the flow, so X_a = X there and X~ = X bit for bit; the
 * interior of a paraboloid cap is pushed away from the boundary plane (downwards). */
static void test_boundary_and_unused_unchanged(void **state)
{
    (void)state;
    srm_mesh m;
    make("@disk:6", &m);
    for (size_t v = 0; v < m.vertex_count; v++) {
        double *p = m.positions + 3 * v;
        p[2] = 0.5 * (p[0] * p[0] + p[1] * p[1]);
    }
    m.positions = realloc(m.positions, 3 * (m.vertex_count + 1) * sizeof *m.positions);
    assert_non_null(m.positions);
    const double far[3] = {9, -9, 9};
    memcpy(m.positions + 3 * m.vertex_count, far, sizeof far);
    m.vertex_count++;
    double *x = alloc_positions(&m);
    SRM_ASSERT_OK(srm_exaggerate(&m, 0.01, NULL, x, NULL, NULL));
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    for (uint32_t v = 0; v < t.vertex_count; v++) {
        const double *p = m.positions + 3 * (size_t)v, *q = x + 3 * (size_t)v;
        if (t.out[v] == SRM_NONE || srm_topo_is_boundary_vertex(&t, v))
            assert_memory_equal(p, q, 3 * sizeof *p);
        else
            assert_true(q[2] < p[2]);
    }
    srm_topo_free(&t);
    free(x);
    srm_mesh_free(&m);
}

static void test_rejects_bad_anisotropy(void **state)
{
    (void)state;
    srm_mesh m;
    make("@icosphere:1", &m);
    double *x = alloc_positions(&m);
    srm_error err;
    assert_int_equal(srm_exaggerate(&m, -0.1, NULL, x, NULL, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "anisotropy"));
    assert_int_equal(srm_exaggerate(&m, NAN, NULL, x, NULL, &err), SRM_ERR_INVALID);
    assert_int_equal(srm_exaggerate(&m, INFINITY, NULL, x, NULL, &err), SRM_ERR_INVALID);
    assert_int_equal(srm_exaggerate(&m, 0.1, NULL, m.positions, NULL, &err), SRM_ERR_INVALID);
    srm_flow_options opt;
    srm_flow_options_default(&opt);
    opt.time_scale = 0;
    assert_int_equal(srm_exaggerate(&m, 0.1, &opt, x, NULL, &err), SRM_ERR_INVALID);
    free(x);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_is_identity),
        cmocka_unit_test(test_sphere_pushed_outward),
        cmocka_unit_test(test_boundary_and_unused_unchanged),
        cmocka_unit_test(test_rejects_bad_anisotropy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

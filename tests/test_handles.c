/* Handle removal (srm_remove_handles): a torus becomes a sphere and a genus-3 surface too, each
 * removed handle raising the Euler characteristic by 2, the result a closed, manifold,
 * consistently oriented surface in one piece (two handles cut in one sweep must not split the
 * torus); handles larger than the radius and handle-free surfaces are left exactly as they
 * were; the radius must be positive and finite. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct outcome {
    size_t removed;
    srm_mesh_report before, after;
} outcome;

/* Removes the handles within radius_rel of the bounding-box diagonal and drops the vertices
 * left unused. */
static void run(srm_mesh *m, double radius_rel, outcome *o)
{
    SRM_ASSERT_OK(srm_mesh_analyze(m, &o->before, NULL));
    SRM_ASSERT_OK(srm_remove_handles(m, radius_rel * o->before.bbox_diagonal, &o->removed, NULL));
    SRM_ASSERT_OK(srm_mesh_clean(m, NULL, NULL, NULL));
    SRM_ASSERT_OK(srm_mesh_analyze(m, &o->after, NULL));
}

static void done(srm_mesh *m, outcome *o)
{
    srm_mesh_report_free(&o->before);
    srm_mesh_report_free(&o->after);
    srm_mesh_free(m);
}

static void assert_closed_surface(const srm_mesh_report *r)
{
    assert_true(r->manifold && r->oriented);
    assert_int_equal(r->boundary_loop_count, 0);
    assert_int_equal(r->component_count, 1);
}

static void check_becomes_sphere(const char *spec, double radius_rel, size_t handles)
{
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural(spec, &m, NULL));
    outcome o;
    run(&m, radius_rel, &o);
    if (o.removed != handles) fail_msg("%s: %zu handles removed, expected %zu", spec, o.removed, handles);
    assert_int_equal(o.before.euler, 2 - 2 * (long)handles);
    assert_int_equal(o.after.euler, 2);
    assert_closed_surface(&o.after);
    done(&m, &o);
}

static void test_torus_becomes_sphere(void **state)
{
    (void)state;
    /* the tube (radius 0.4) is π·0.4 ≈ 1.26 around half-way: a ball of 0.35 diagonals
     * (1.41) wraps it */
    check_becomes_sphere("@torus", 0.35, 1);
}

static void test_genus3_becomes_sphere(void **state)
{
    (void)state;
    check_becomes_sphere("@genus:3", 0.3, 3);
}

/* Too small a radius, or no handle: nothing changes, bit for bit. */
static void check_unchanged(const char *spec, double radius_rel)
{
    srm_mesh m, copy;
    SRM_ASSERT_OK(srm_procedural(spec, &m, NULL));
    SRM_ASSERT_OK(srm_procedural(spec, &copy, NULL));
    outcome o;
    run(&m, radius_rel, &o);
    assert_int_equal(o.removed, 0);
    assert_int_equal(m.vertex_count, copy.vertex_count);
    assert_int_equal(m.face_count, copy.face_count);
    assert_memory_equal(m.triangles, copy.triangles, 3 * m.face_count * sizeof *m.triangles);
    assert_memory_equal(m.positions, copy.positions, 3 * m.vertex_count * sizeof *m.positions);
    srm_mesh_free(&copy);
    done(&m, &o);
}

static void test_large_handles_and_spheres_stay(void **state)
{
    (void)state;
    check_unchanged("@torus", 0.1);
    check_unchanged("@genus:2", 0.05);
    check_unchanged("@icosphere", 0.3);
    check_unchanged("@disk", 0.3); /* balls on the surface boundary are left alone */
}

static void test_bad_radius(void **state)
{
    (void)state;
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural("@torus", &m, NULL));
    size_t n = 7;
    srm_error err;
    assert_int_equal(srm_remove_handles(&m, 0.0, &n, &err), SRM_ERR_INVALID);
    assert_int_equal(n, 0);
    assert_int_equal(srm_remove_handles(&m, NAN, &n, &err), SRM_ERR_INVALID);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus_becomes_sphere),
        cmocka_unit_test(test_genus3_becomes_sphere),
        cmocka_unit_test(test_large_handles_and_spheres_stay),
        cmocka_unit_test(test_bad_radius),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

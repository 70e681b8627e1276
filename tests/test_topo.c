/* Half-edge structure: twins, CCW one-rings, boundary loops, components, and the rejection of
 * non-manifold and inconsistently oriented input. */
#include "testutil.h"

#include "core/topo.h"

#include <math.h>
#include <stdbool.h>

/* Octahedron: 6 vertices, 8 faces, closed, outward. */
static const uint32_t octa[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};

static void test_octahedron_closed(void **state)
{
    (void)state;
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, octa, 8, 6, NULL));
    assert_int_equal(t.edge_count, 12);
    for (uint32_t h = 0; h < 24; h++) {
        assert_int_not_equal(t.twin[h], SRM_NONE);
        assert_int_equal(t.twin[t.twin[h]], h);
        assert_int_equal(srm_he_src(&t, t.twin[h]), srm_he_dst(&t, h));
    }
    for (uint32_t v = 0; v < 6; v++) {
        assert_int_equal(srm_topo_valence(&t, v), 4);
        assert_false(srm_topo_is_boundary_vertex(&t, v));
    }
    /* vertex 4 (apex) has neighbours 0,2,1,3 around it; CCW seen from outside (+z) */
    uint32_t ring[8];
    assert_int_equal(srm_topo_ring(&t, 4, ring, 8), 4);
    uint32_t i0 = 0;
    while (ring[i0] != 0) i0++;
    assert_int_equal(ring[(i0 + 1) % 4], 2);
    assert_int_equal(ring[(i0 + 2) % 4], 1);
    assert_int_equal(ring[(i0 + 3) % 4], 3);
    uint32_t *ls, *he, nl;
    SRM_ASSERT_OK(srm_topo_boundary_loops(&t, &ls, &he, &nl));
    assert_int_equal(nl, 0);
    srm_free(ls);
    srm_free(he);
    srm_topo_free(&t);
}

static void test_open_fan_boundary(void **state)
{
    (void)state;
    /* square split into 4 triangles around centre 4: corners 0..3 CCW */
    const uint32_t tri[] = {4, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0};
    const uint32_t open[] = {4, 0, 1, 4, 1, 2, 4, 2, 3}; /* one triangle removed */
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, tri, 4, 5, NULL));
    assert_false(srm_topo_is_boundary_vertex(&t, 4));
    assert_true(srm_topo_is_boundary_vertex(&t, 0));
    assert_int_equal(srm_topo_valence(&t, 0), 3);
    uint32_t *ls, *he, nl;
    SRM_ASSERT_OK(srm_topo_boundary_loops(&t, &ls, &he, &nl));
    assert_int_equal(nl, 1);
    assert_int_equal(ls[1] - ls[0], 4);
    for (uint32_t i = 0; i < 4; i++) /* consecutive boundary half-edges chain up */
        assert_int_equal(srm_he_dst(&t, he[i]), srm_he_src(&t, he[(i + 1) % 4]));
    srm_free(ls);
    srm_free(he);
    srm_topo_free(&t);

    SRM_ASSERT_OK(srm_topo_build(&t, open, 3, 5, NULL));
    assert_true(srm_topo_is_boundary_vertex(&t, 4));
    uint32_t ring[8];
    /* CCW from the boundary edge: 0, 1, 2, 3 */
    assert_int_equal(srm_topo_ring(&t, 4, ring, 8), 4);
    for (uint32_t i = 0; i < 4; i++) assert_int_equal(ring[i], i);
    assert_int_equal(t.edge_count, 3 + 4 - 1 + 1);
    srm_topo_free(&t);
}

static void test_components(void **state)
{
    (void)state;
    const uint32_t tri[] = {0, 1, 2, 3, 4, 5, 1, 6, 2};
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, tri, 3, 7, NULL));
    uint32_t *label, n;
    SRM_ASSERT_OK(srm_topo_face_components(&t, &label, &n));
    assert_int_equal(n, 2);
    assert_int_equal(label[0], label[2]);
    assert_int_not_equal(label[0], label[1]);
    srm_free(label);
    srm_topo_free(&t);
}

static void test_rejects_bad_topology(void **state)
{
    (void)state;
    srm_topo t;
    srm_error err;
    const uint32_t nonmanifold[] = {0, 1, 2, 1, 0, 3, 0, 1, 4}; /* edge 0-1 in three faces */
    assert_int_equal(srm_topo_build(&t, nonmanifold, 3, 5, &err), SRM_ERR_TOPOLOGY);
    assert_non_null(strstr(err.message, "non-manifold edge"));
    const uint32_t flipped[] = {4, 5, 6, 0, 1, 2, 4, 6, 7, 0, 1, 3}; /* faces 1 and 3 use 0→1 */
    assert_int_equal(srm_topo_build(&t, flipped, 4, 8, &err), SRM_ERR_TOPOLOGY);
    assert_non_null(strstr(err.message, "orientation"));
    assert_non_null(strstr(err.message, "faces 1 and 3")); /* both named, in the input's numbers */
    const uint32_t pinched[] = {0, 1, 2, 0, 3, 4}; /* two fans meet at vertex 0 */
    assert_int_equal(srm_topo_build(&t, pinched, 2, 5, &err), SRM_ERR_TOPOLOGY);
    assert_non_null(strstr(err.message, "pinched"));
    const uint32_t out_of_range[] = {0, 1, 9};
    assert_int_equal(srm_topo_build(&t, out_of_range, 1, 3, &err), SRM_ERR_INVALID);
    const uint32_t repeated[] = {0, 1, 1};
    assert_int_equal(srm_topo_build(&t, repeated, 1, 3, &err), SRM_ERR_TOPOLOGY);
}

/* The boundary turn (π minus the face angles' sum) against its values on a square sheet: π/2 at
 * the four corners (two of them ears, with one face), 0 along the sides and inside; the corners
 * are the only ones. A 48-gon disk turns by 2π/48 at every boundary vertex: no corner. */
static void test_boundary_turns(void **state)
{
    (void)state;
    const double pi = 3.14159265358979323846;
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural("@square:6", &m, NULL));
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    for (uint32_t v = 0; v < t.vertex_count; v++) {
        const double *x = m.positions + 3 * (size_t)v;
        bool corner = (x[0] == 0.0 || x[0] == 1.0) && (x[1] == 0.0 || x[1] == 1.0);
        double want = corner ? pi / 2 : 0.0;
        assert_true(fabs(srm_topo_boundary_turn(&t, m.positions, v) - want) < 1e-12);
        assert_true(fabs(srm_topo_boundary_corner(&t, m.positions, v) - want) < 1e-12);
    }
    assert_int_equal(srm_topo_face_degree(&t, 6), 1); /* (1, 0): an ear */
    srm_topo_free(&t);
    srm_mesh_free(&m);
    SRM_ASSERT_OK(srm_procedural("@disk:8", &m, NULL));
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    uint32_t boundary = 0;
    for (uint32_t v = 0; v < t.vertex_count; v++) {
        if (!srm_topo_is_boundary_vertex(&t, v)) continue;
        boundary++;
        assert_true(fabs(srm_topo_boundary_turn(&t, m.positions, v) - 2 * pi / 48) < 1e-9);
        assert_true(srm_topo_boundary_corner(&t, m.positions, v) == 0.0);
    }
    assert_int_equal(boundary, 48);
    srm_topo_free(&t);
    srm_mesh_free(&m);
}

/* The angle sum at a vertex: 4 · 60° = 4π/3 at each vertex of the octahedron (closed fans),
 * 5 · 60° at the icosahedron's, 2π at the interior vertices of a flat square sheet and π/2 at
 * its corners; a vertex of no face has none. */
static void test_angle_sums(void **state)
{
    (void)state;
    const double pi = 3.14159265358979323846;
    const double ox[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 5, 5, 5};
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, octa, 8, 7, NULL)); /* vertex 6 is unused */
    for (uint32_t v = 0; v < 6; v++) assert_true(fabs(srm_topo_angle_sum(&t, ox, v) - 4 * pi / 3) < 1e-12);
    assert_true(srm_topo_angle_sum(&t, ox, 6) == 0.0);
    srm_topo_free(&t);
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural("@icosphere:0", &m, NULL));
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    for (uint32_t v = 0; v < t.vertex_count; v++)
        assert_true(fabs(srm_topo_angle_sum(&t, m.positions, v) - 5 * pi / 3) < 1e-12);
    srm_topo_free(&t);
    srm_mesh_free(&m);
    SRM_ASSERT_OK(srm_procedural("@square:6", &m, NULL));
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    for (uint32_t v = 0; v < t.vertex_count; v++) {
        const double *x = m.positions + 3 * (size_t)v;
        const bool side_x = x[0] == 0.0 || x[0] == 1.0, side_y = x[1] == 0.0 || x[1] == 1.0;
        const double want = side_x && side_y ? pi / 2 : side_x || side_y ? pi : 2 * pi;
        assert_true(fabs(srm_topo_angle_sum(&t, m.positions, v) - want) < 1e-12);
    }
    srm_topo_free(&t);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_octahedron_closed),
        cmocka_unit_test(test_boundary_turns),
        cmocka_unit_test(test_angle_sums),
        cmocka_unit_test(test_open_fan_boundary),
        cmocka_unit_test(test_components),
        cmocka_unit_test(test_rejects_bad_topology),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The base mesh data the parameterization consumes (src/base/base.h): corners, edge tiles, the
 * tile-boundary curve of every base edge (crossed input edges in order, faces between them, ends
 * at the right corners), boundary nodes; and clear errors, never crashes, on invalid tilings. */
#include "test_chart_util.h"

#include "base/base.h"

typedef struct fixture {
    srm_mesh mesh;
    srm_topo topo;
    srm_tiling tiling;
    srm_base base;
} fixture;

static void build(fixture *fx, const char *spec, uint32_t n)
{
    memset(fx, 0, sizeof *fx);
    tcu_load(spec, &fx->mesh);
    SRM_ASSERT_OK(srm_topo_build(&fx->topo, fx->mesh.triangles, fx->mesh.face_count,
                                 fx->mesh.vertex_count, NULL));
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = n;
    srm_error err;
    if (srm_chart_tile(&fx->topo, fx->mesh.positions, &o, &fx->tiling, NULL, &err) != SRM_OK)
        fail_msg("%s: %s", spec, err.message);
    if (srm_base_build(&fx->mesh, &fx->topo, &fx->tiling, &fx->base, &err) != SRM_OK)
        fail_msg("%s: %s", spec, err.message);
}

static void release(fixture *fx)
{
    srm_base_free(&fx->base);
    srm_tiling_free(&fx->tiling);
    srm_topo_free(&fx->topo);
    srm_mesh_free(&fx->mesh);
}

static bool face_has_edge(const srm_mesh *m, uint32_t f, uint32_t a, uint32_t b)
{
    const uint32_t *t = m->triangles + 3 * (size_t)f;
    bool ha = t[0] == a || t[1] == a || t[2] == a, hb = t[0] == b || t[1] == b || t[2] == b;
    return ha && hb && a != b;
}

static bool is_boundary_edge(const srm_topo *t, uint32_t a, uint32_t b)
{
    uint32_t h = t->out[a];
    return h != SRM_NONE && t->twin[h] == SRM_NONE && srm_he_dst(t, h) == b;
}

static void check_corners(const fixture *fx)
{
    const srm_mesh *B = &fx->base.mesh;
    const uint32_t *L = fx->tiling.label;
    size_t corners = 0;
    for (size_t f = 0; f < fx->mesh.face_count; f++) {
        const uint32_t *t = fx->mesh.triangles + 3 * f;
        corners += L[t[0]] != L[t[1]] && L[t[1]] != L[t[2]] && L[t[2]] != L[t[0]];
    }
    assert_int_equal(B->face_count, corners);
    for (size_t F = 0; F < B->face_count; F++) {
        const uint32_t *t = fx->mesh.triangles + 3 * (size_t)fx->base.corner_face[F];
        for (int k = 0; k < 3; k++)
            assert_int_equal(L[t[k]], B->triangles[3 * F + k]);
        if (F) assert_true(fx->base.corner_face[F] > fx->base.corner_face[F - 1]);
    }
    for (uint32_t b = 0; b < B->vertex_count; b++) {
        const double *p = fx->mesh.positions + 3 * (size_t)fx->tiling.seed[b];
        assert_memory_equal(p, B->positions + 3 * (size_t)b, 3 * sizeof(double));
        assert_int_equal(L[fx->tiling.seed[b]], b);
    }
}

/* Every curve: items in the right tiles, real input edges, consecutive items joined by their
 * face, ends at the corners of the base faces on each side (or on the surface boundary). */
static void check_curves(const fixture *fx)
{
    const srm_base *b = &fx->base;
    const uint32_t *L = fx->tiling.label;
    size_t crossings = 0, boundary_crossings = 0, items = 0, boundary_edges = 0;
    for (uint32_t e = 0; e < fx->topo.edge_count; e++) {
        uint32_t h = fx->topo.edge_he[e];
        if (L[srm_he_src(&fx->topo, h)] == L[srm_he_dst(&fx->topo, h)]) continue;
        crossings++;
        boundary_crossings += fx->topo.twin[h] == SRM_NONE;
    }
    for (uint32_t e = 0; e < b->topo.edge_count; e++) {
        uint32_t h = b->topo.edge_he[e], b0 = b->edge_tile[2 * e], b1 = b->edge_tile[2 * e + 1];
        assert_int_equal(b0, srm_he_src(&b->topo, h));
        assert_int_equal(b1, srm_he_dst(&b->topo, h));
        uint32_t first = b->curve_start[e], end = b->curve_start[e + 1];
        assert_true(end > first);
        items += end - first;
        for (uint32_t i = first; i < end; i++) {
            assert_int_equal(L[b->curve_in[i]], b0);
            assert_int_equal(L[b->curve_out[i]], b1);
            assert_true(b->curve_face[i] != SRM_NONE);
            assert_true(
                face_has_edge(&fx->mesh, b->curve_face[i], b->curve_in[i], b->curve_out[i]));
            if (i + 1 < end)
                assert_true(face_has_edge(&fx->mesh, b->curve_face[i], b->curve_in[i + 1],
                                          b->curve_out[i + 1]));
        }
        assert_int_equal(b->curve_face[end - 1], b->corner_face[srm_he_face(h)]);
        if (b->topo.twin[h] != SRM_NONE) {
            uint32_t start_corner = b->corner_face[srm_he_face(b->topo.twin[h])];
            assert_true(
                face_has_edge(&fx->mesh, start_corner, b->curve_in[first], b->curve_out[first]));
            assert_int_equal(b->boundary_node_in[e], SRM_NONE);
        } else {
            boundary_edges++;
            uint32_t x = b->curve_in[first], y = b->curve_out[first];
            assert_true(is_boundary_edge(&fx->topo, x, y) || is_boundary_edge(&fx->topo, y, x));
            assert_int_equal(b->boundary_node_in[e], x);
            assert_int_equal(b->boundary_node_out[e], y);
        }
    }
    /* each crossed input edge lies on exactly one curve */
    assert_int_equal(items, crossings);
    assert_int_equal(boundary_edges, boundary_crossings);
}

/* A base vertex is on the base boundary exactly when its tile touches the surface boundary. */
static void check_boundary_tiles(const fixture *fx)
{
    const srm_base *b = &fx->base;
    for (uint32_t t = 0; t < b->mesh.vertex_count; t++) {
        bool touches = false;
        for (uint32_t i = fx->tiling.tile_start[t]; i < fx->tiling.tile_start[t + 1]; i++)
            touches |= srm_topo_is_boundary_vertex(&fx->topo, fx->tiling.tile_vertex[i]);
        assert_int_equal(touches, srm_topo_is_boundary_vertex(&b->topo, t));
        if (touches)
            assert_true(srm_topo_is_boundary_vertex(&fx->topo, fx->tiling.seed[t])); /* EB */
    }
}

static void check_spec(const char *spec, uint32_t n)
{
    fixture fx;
    build(&fx, spec, n);
    check_corners(&fx);
    check_curves(&fx);
    check_boundary_tiles(&fx);
    long chi, loops;
    tcu_topology(&fx.mesh, &chi, &loops);
    assert_int_equal(fx.base.euler, chi);
    assert_int_equal(fx.base.boundary_loop_count, loops);
    release(&fx);
}

static void test_sphere(void **state)
{
    (void)state;
    check_spec("@icosphere:4", 30);
}

static void test_torus(void **state)
{
    (void)state;
    check_spec("@torus", 40);
}

static void test_genus2(void **state)
{
    (void)state;
    check_spec("@genus:2", 30);
}

static void test_disk(void **state)
{
    (void)state;
    check_spec("@disk", 20);
}

static void test_cylinder(void **state)
{
    (void)state;
    check_spec("@cylinder", 25);
}

/* Invalid tilings give SRM_ERR_TOPOLOGY with a message, never a crash: two hemispheres (no
 * corner at all) and three lunes (two faces on the same three tiles). */
static void bad_tiling(const char *name, uint32_t (*tile_of)(const double *))
{
    srm_mesh m;
    tcu_load("@icosphere:3", &m);
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, m.triangles, m.face_count, m.vertex_count, NULL));
    srm_tiling t = {0};
    t.vertex_count = (uint32_t)m.vertex_count;
    t.label = malloc(m.vertex_count * sizeof *t.label);
    uint32_t n = 0;
    for (uint32_t v = 0; v < m.vertex_count; v++) {
        t.label[v] = tile_of(m.positions + 3 * (size_t)v);
        if (t.label[v] + 1 > n) n = t.label[v] + 1;
    }
    t.tile_count = n;
    t.seed = malloc(n * sizeof *t.seed);
    for (uint32_t v = 0; v < m.vertex_count; v++)
        t.seed[t.label[v]] = v;
    srm_base b;
    srm_error err;
    srm_error_clear(&err);
    srm_status st = srm_base_build(&m, &topo, &t, &b, &err);
    if (st != SRM_ERR_TOPOLOGY)
        fail_msg("%s: expected a topology error, got %s", name, srm_status_str(st));
    assert_true(strstr(err.message, "base mesh") != NULL);
    free(t.label);
    free(t.seed);
    srm_topo_free(&topo);
    srm_mesh_free(&m);
}

static uint32_t hemisphere(const double *p)
{
    return p[2] > 0.01 ? 1 : 0;
}

static uint32_t lune(const double *p)
{
    double a = atan2(p[1], p[0]) + 3.14159265358979 + 0.1;
    uint32_t k = (uint32_t)(a / (2 * 3.14159265358979 / 3));
    return k % 3;
}

static void test_invalid_tilings(void **state)
{
    (void)state;
    bad_tiling("two hemispheres", hemisphere);
    bad_tiling("three lunes", lune);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere),   cmocka_unit_test(test_torus),
        cmocka_unit_test(test_genus2),   cmocka_unit_test(test_disk),
        cmocka_unit_test(test_cylinder), cmocka_unit_test(test_invalid_tilings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

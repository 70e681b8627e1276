/* Cleaning (srm_mesh_clean): each step removes exactly its defect and nothing else, keeps the
 * geometry (positions, texcoords and colors follow their vertex), reports what it did, and an
 * inward-wound closed mesh is flipped while an open one is left alone. */
#include "testutil.h"

#include "core/core.h"

#include <math.h>
#include <stdlib.h>

static const double tet_pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const uint32_t tet_tri[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

static void make(srm_mesh *m, const double *pos, size_t nv, const uint32_t *tri, size_t nf)
{
    SRM_ASSERT_OK(srm_mesh_init(m, nv, nf));
    memcpy(m->positions, pos, 3 * nv * sizeof *pos);
    memcpy(m->triangles, tri, 3 * nf * sizeof *tri);
}

static void assert_same_corner_positions(const srm_mesh *a, size_t fa, const srm_mesh *b, size_t fb)
{
    for (int k = 0; k < 3; k++)
        assert_memory_equal(a->positions + 3 * a->triangles[3 * fa + k],
                            b->positions + 3 * b->triangles[3 * fb + k], 3 * sizeof(double));
}

static void test_nothing_to_do(void **state)
{
    (void)state;
    srm_mesh m, orig;
    SRM_ASSERT_OK(srm_procedural("@torus:1,0.4,16,8", &m, NULL));
    SRM_ASSERT_OK(srm_mesh_copy(&orig, &m));
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL));
    assert_int_equal(rep.welded_vertices + rep.removed_degenerate_faces +
                         rep.removed_duplicate_faces + rep.removed_unreferenced_vertices,
                     0);
    assert_false(rep.flipped);
    assert_true(rep.signed_volume_before > 0 &&
                rep.signed_volume_after == rep.signed_volume_before);
    assert_int_equal(m.vertex_count, orig.vertex_count);
    assert_int_equal(m.face_count, orig.face_count);
    assert_memory_equal(m.positions, orig.positions, 3 * m.vertex_count * sizeof(double));
    assert_memory_equal(m.triangles, orig.triangles, 3 * m.face_count * sizeof(uint32_t));
    srm_mesh_free(&m);
    srm_mesh_free(&orig);
}

static void test_unreferenced_vertices_with_attributes(void **state)
{
    (void)state;
    /* vertices 1 and 4 of 6 are unused; tetrahedron on 0, 2, 3, 5 */
    const double pos[] = {0, 0, 0, 9, 9, 9, 1, 0, 0, 0, 1, 0, 8, 8, 8, 0, 0, 1};
    const uint32_t tri[] = {0, 3, 2, 0, 2, 5, 0, 5, 3, 2, 3, 5};
    srm_mesh m, orig;
    make(&m, pos, 6, tri, 4);
    m.texcoords = srm_calloc(12, sizeof(double));
    m.colors = srm_calloc(18, 1);
    for (int v = 0; v < 6; v++) {
        m.texcoords[2 * v] = v;
        m.texcoords[2 * v + 1] = 10 * v;
        for (int k = 0; k < 3; k++)
            m.colors[3 * v + k] = (uint8_t)(20 * v + k);
    }
    SRM_ASSERT_OK(srm_mesh_copy(&orig, &m));
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL));
    assert_int_equal(rep.removed_unreferenced_vertices, 2);
    assert_int_equal(m.vertex_count, 4);
    assert_int_equal(m.face_count, 4);
    const int kept[] = {0, 2, 3, 5}; /* relative order kept */
    for (int i = 0; i < 4; i++) {
        assert_memory_equal(m.positions + 3 * i, pos + 3 * kept[i], 3 * sizeof(double));
        assert_true(m.texcoords[2 * i] == kept[i] && m.texcoords[2 * i + 1] == 10 * kept[i]);
        assert_int_equal(m.colors[3 * i + 2], 20 * kept[i] + 2);
    }
    for (size_t f = 0; f < 4; f++)
        assert_same_corner_positions(&m, f, &orig, f);
    srm_mesh_report r;
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_int_equal(r.unreferenced_vertex_count, 0);
    SRM_ASSERT_NEAR(r.signed_volume, 1.0 / 6.0, 1e-15);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
    srm_mesh_free(&orig);
}

static void test_duplicate_faces(void **state)
{
    (void)state;
    uint32_t tri[21];
    memcpy(tri, tet_tri, sizeof tet_tri);
    const uint32_t extra[] = {2, 1, 0, 1, 0, 3, 3, 0, 1}; /* copies of faces 0, 1, 1 */
    memcpy(tri + 12, extra, sizeof extra);
    srm_mesh m;
    make(&m, tet_pos, 4, tri, 7);
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL));
    assert_int_equal(rep.removed_duplicate_faces, 3);
    assert_int_equal(m.face_count, 4);
    assert_memory_equal(m.triangles, tet_tri, sizeof tet_tri); /* the first copies, in order */
    srm_mesh_report r;
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_true(r.manifold && r.oriented && r.closed);
    assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void test_degenerate_faces_optional(void **state)
{
    (void)state;
    const double pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 2, 2, 2, 3, 3, 3, 5, 5, 5};
    uint32_t tri[18];
    memcpy(tri, tet_tri, sizeof tet_tri);
    const uint32_t extra[] = {1, 1, 2, 4, 5, 6};
    memcpy(tri + 12, extra, sizeof extra);
    srm_mesh m;
    make(&m, pos, 7, tri, 6);
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL)); /* off by default */
    assert_int_equal(rep.removed_degenerate_faces, 0);
    assert_int_equal(m.face_count, 6);
    srm_clean_options opt;
    srm_clean_options_default(&opt);
    opt.drop_degenerate_faces = 1;
    SRM_ASSERT_OK(srm_mesh_clean(&m, &opt, &rep, NULL));
    assert_int_equal(rep.removed_degenerate_faces, 2);
    assert_int_equal(rep.removed_unreferenced_vertices, 3); /* 4, 5, 6 were only in the sliver */
    assert_int_equal(m.face_count, 4);
    assert_int_equal(m.vertex_count, 4);
    assert_memory_equal(m.triangles, tet_tri, sizeof tet_tri);
    assert_memory_equal(m.positions, tet_pos, sizeof tet_pos);
    srm_mesh_free(&m);
}

static void test_inward_closed_mesh_is_flipped(void **state)
{
    (void)state;
    srm_mesh m, orig;
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", &m, NULL));
    for (size_t f = 0; f < m.face_count; f++) { /* wind every face inward, like horse.off */
        uint32_t x = m.triangles[3 * f + 1];
        m.triangles[3 * f + 1] = m.triangles[3 * f + 2];
        m.triangles[3 * f + 2] = x;
    }
    SRM_ASSERT_OK(srm_mesh_copy(&orig, &m));
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL));
    assert_true(rep.flipped);
    assert_true(rep.signed_volume_before < 0);
    SRM_ASSERT_NEAR(rep.signed_volume_after, -rep.signed_volume_before, 1e-15);
    srm_mesh_report r;
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
    assert_true(r.signed_volume > 4.0); /* close to 4 pi / 3 */
    srm_mesh_report_free(&r);
    for (size_t f = 0; f < m.face_count; f++) { /* same triangles, other winding */
        assert_int_equal(m.triangles[3 * f], orig.triangles[3 * f]);
        assert_int_equal(m.triangles[3 * f + 1], orig.triangles[3 * f + 2]);
    }
    /* orientation fix can be turned off */
    srm_clean_options opt;
    srm_clean_options_default(&opt);
    opt.orient_outward = 0;
    SRM_ASSERT_OK(srm_mesh_clean(&orig, &opt, &rep, NULL));
    assert_false(rep.flipped);
    assert_true(rep.signed_volume_after < 0);
    srm_mesh_free(&m);
    srm_mesh_free(&orig);
}

static void test_open_mesh_is_not_flipped(void **state)
{
    (void)state;
    /* a tetrahedron without its bottom face, wound inward: open, so left as it is */
    uint32_t tri[9];
    for (int f = 0; f < 3; f++) {
        tri[3 * f] = tet_tri[3 * (f + 1)];
        tri[3 * f + 1] = tet_tri[3 * (f + 1) + 2];
        tri[3 * f + 2] = tet_tri[3 * (f + 1) + 1];
    }
    srm_mesh m;
    make(&m, tet_pos, 4, tri, 3);
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL));
    assert_false(rep.flipped);
    assert_memory_equal(m.triangles, tri, sizeof tri);
    srm_mesh_free(&m);
}

static void test_weld_coincident_vertices(void **state)
{
    (void)state;
    /* two triangles of a square, each with its own corners (as STL stores them) */
    const double pos[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
    const uint32_t tri[] = {0, 1, 2, 3, 4, 5};
    srm_mesh m;
    make(&m, pos, 6, tri, 2);
    srm_mesh_report r;
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_int_equal(r.component_count, 2);
    srm_mesh_report_free(&r);
    srm_clean_options opt;
    srm_clean_options_default(&opt);
    opt.weld_coincident_vertices = 1;
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, &opt, &rep, NULL));
    assert_int_equal(rep.welded_vertices, 2);
    assert_int_equal(rep.removed_unreferenced_vertices, 2);
    assert_int_equal(m.vertex_count, 4);
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_int_equal(r.component_count, 1);
    assert_int_equal(r.boundary_loop_count, 1);
    assert_int_equal(r.edge_count, 5);
    assert_int_equal(r.euler, 1);
    assert_int_equal(r.coincident_vertex_count, 0);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void test_invalid_index_is_refused(void **state)
{
    (void)state;
    uint32_t tri[12];
    memcpy(tri, tet_tri, sizeof tri);
    tri[5] = 4;
    srm_mesh m;
    make(&m, tet_pos, 4, tri, 4);
    srm_error err;
    memset(&err, 0, sizeof err);
    assert_int_equal(srm_mesh_clean(&m, NULL, NULL, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "vertex 4"));
    assert_int_equal(m.face_count, 4);
    assert_memory_equal(m.triangles, tri, sizeof tri);
    srm_mesh_free(&m);
}

typedef struct fail_after {
    long remaining;
} fail_after;

static void *failing_malloc(size_t size, void *user)
{
    fail_after *f = user;
    return f->remaining-- <= 0 ? NULL : malloc(size);
}

static void *failing_realloc(void *p, size_t size, void *user)
{
    fail_after *f = user;
    return f->remaining-- <= 0 ? NULL : realloc(p, size);
}

static void plain_free(void *p, void *user)
{
    (void)user;
    free(p);
}

/* Every allocation failure gives NOMEM and leaves a mesh that can still be freed. */
static void test_allocation_failures(void **state)
{
    (void)state;
    srm_clean_options opt;
    srm_clean_options_default(&opt);
    opt.weld_coincident_vertices = opt.drop_degenerate_faces = 1;
    int failures = 0, successes = 0;
    for (long n = 0; n < 40; n++) {
        srm_mesh m;
        SRM_ASSERT_OK(srm_procedural("@icosphere:1", &m, NULL));
        fail_after f = {n};
        srm_allocator a = {failing_malloc, failing_realloc, plain_free, &f};
        srm_set_allocator(&a);
        srm_status st = srm_mesh_clean(&m, &opt, NULL, NULL);
        srm_set_allocator(NULL);
        if (st == SRM_OK)
            successes++;
        else
            failures++, assert_int_equal(st, SRM_ERR_NOMEM);
        srm_mesh_free(&m);
    }
    assert_true(failures > 0 && successes > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nothing_to_do),
        cmocka_unit_test(test_unreferenced_vertices_with_attributes),
        cmocka_unit_test(test_duplicate_faces),
        cmocka_unit_test(test_degenerate_faces_optional),
        cmocka_unit_test(test_inward_closed_mesh_is_flipped),
        cmocka_unit_test(test_open_mesh_is_not_flipped),
        cmocka_unit_test(test_weld_coincident_vertices),
        cmocka_unit_test(test_invalid_index_is_refused),
        cmocka_unit_test(test_allocation_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

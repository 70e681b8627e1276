/* Validation (srm_mesh_analyze) on hand-built soups, one defect each, with the count that
 * defect must produce; plus the exact volume, bounding box and topology of small solids, the
 * empty mesh, and allocation failures (no crash, no leak). */
#include "testutil.h"

#include "core/validate.h"

#include <math.h>
#include <stdlib.h>

/* Unit right tetrahedron, outward: volume exactly 1/6. */
static const double tet_pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const uint32_t tet_tri[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

static void make(srm_mesh *m, const double *pos, size_t nv, const uint32_t *tri, size_t nf)
{
    SRM_ASSERT_OK(srm_mesh_init(m, nv, nf));
    memcpy(m->positions, pos, 3 * nv * sizeof *pos);
    memcpy(m->triangles, tri, 3 * nf * sizeof *tri);
}

static void analyze(const double *pos, size_t nv, const uint32_t *tri, size_t nf,
                    srm_mesh_report *r)
{
    srm_mesh m;
    make(&m, pos, nv, tri, nf);
    SRM_ASSERT_OK(srm_mesh_analyze(&m, r, NULL));
    srm_mesh_free(&m);
}

/* Only the listed defect may be present. */
static void assert_only(const srm_mesh_report *r, size_t nm_edges, size_t nm_vertices,
                        size_t inconsistent, size_t degenerate, size_t duplicate,
                        size_t unreferenced, size_t nonfinite)
{
    assert_int_equal(r->non_manifold_edge_count, nm_edges);
    assert_int_equal(r->non_manifold_vertex_count, nm_vertices);
    assert_int_equal(r->inconsistent_edge_count, inconsistent);
    assert_int_equal(r->degenerate_face_count, degenerate);
    assert_int_equal(r->duplicate_face_count, duplicate);
    assert_int_equal(r->unreferenced_vertex_count, unreferenced);
    assert_int_equal(r->nonfinite_vertex_count, nonfinite);
}

static void test_tetrahedron(void **state)
{
    (void)state;
    srm_mesh_report r;
    analyze(tet_pos, 4, tet_tri, 4, &r);
    assert_only(&r, 0, 0, 0, 0, 0, 0, 0);
    assert_int_equal(r.vertex_count, 4);
    assert_int_equal(r.used_vertex_count, 4);
    assert_int_equal(r.face_count, 4);
    assert_int_equal(r.edge_count, 6);
    assert_int_equal(r.boundary_edge_count, 0);
    assert_int_equal(r.component_count, 1);
    assert_int_equal(r.boundary_loop_count, 0);
    assert_int_equal(r.euler, 2);
    assert_true(r.manifold && r.oriented && r.closed && r.genus_defined);
    assert_int_equal(r.genus, 0);
    SRM_ASSERT_NEAR(r.signed_volume, 1.0 / 6.0, 1e-15);
    assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
    assert_string_equal(srm_orientation_str(r.orientation), "out");
    SRM_ASSERT_NEAR(r.bbox_diagonal, sqrt(3.0), 1e-15);
    for (int k = 0; k < 3; k++) {
        assert_true(r.bbox_min[k] == 0.0);
        assert_true(r.bbox_max[k] == 1.0);
    }
    SRM_ASSERT_NEAR(r.mean_edge_length, (3 + 3 * sqrt(2.0)) / 6, 1e-15);
    assert_int_equal(r.components[0].face_count, 4);
    assert_int_equal(r.components[0].genus, 0);
    srm_mesh_report_free(&r);
}

static void test_inward_tetrahedron(void **state)
{
    (void)state;
    uint32_t tri[12];
    for (int f = 0; f < 4; f++) { /* every face reversed */
        tri[3 * f] = tet_tri[3 * f];
        tri[3 * f + 1] = tet_tri[3 * f + 2];
        tri[3 * f + 2] = tet_tri[3 * f + 1];
    }
    srm_mesh_report r;
    analyze(tet_pos, 4, tri, 4, &r);
    assert_only(&r, 0, 0, 0, 0, 0, 0, 0);
    SRM_ASSERT_NEAR(r.signed_volume, -1.0 / 6.0, 1e-15);
    assert_int_equal(r.orientation, SRM_ORIENTATION_IN);
    assert_int_equal(r.genus, 0);
    srm_mesh_report_free(&r);
}

static void test_non_manifold_edge(void **state)
{
    (void)state;
    /* three triangles on edge (0,1), fins towards 2, 3, 4 */
    const double pos[] = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1};
    const uint32_t tri[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    srm_mesh_report r;
    analyze(pos, 5, tri, 3, &r);
    assert_only(&r, 1, 0, 0, 0, 0, 0, 0);
    assert_int_equal(r.example_non_manifold_edge[0], 0);
    assert_int_equal(r.example_non_manifold_edge[1], 1);
    assert_int_equal(r.edge_count, 7);
    assert_int_equal(r.boundary_edge_count, 6);
    assert_false(r.manifold);
    assert_false(r.genus_defined);
    assert_int_equal(r.genus, -1);
    assert_int_equal(r.orientation, SRM_ORIENTATION_OPEN);
    assert_int_equal(r.component_count, 1);
    srm_mesh_report_free(&r);
}

static void test_pinched_vertex(void **state)
{
    (void)state;
    /* bowtie: two triangles touching at vertex 0 (two boundary fans at one vertex) */
    const double pos[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
    const uint32_t bowtie[] = {0, 1, 2, 0, 3, 4};
    srm_mesh_report r;
    analyze(pos, 5, bowtie, 2, &r);
    assert_only(&r, 0, 1, 0, 0, 0, 0, 0);
    assert_int_equal(r.example_non_manifold_vertex, 0);
    assert_false(r.manifold);
    assert_int_equal(r.component_count, 1);
    srm_mesh_report_free(&r);

    /* two closed tetrahedra sharing only vertex 0 */
    double pos2[21];
    uint32_t tri2[24];
    memcpy(pos2, tet_pos, sizeof tet_pos);
    for (int v = 1; v < 4; v++)
        for (int k = 0; k < 3; k++)
            pos2[3 * (v + 3) + k] = -tet_pos[3 * v + k];
    for (int i = 0; i < 12; i++) {
        tri2[i] = tet_tri[i];
        tri2[12 + i] = tet_tri[i] == 0 ? 0 : tet_tri[i] + 3;
    }
    analyze(pos2, 7, tri2, 8, &r);
    assert_only(&r, 0, 1, 0, 0, 0, 0, 0);
    assert_int_equal(r.example_non_manifold_vertex, 0);
    assert_int_equal(r.euler, 7 - 12 + 8);
    assert_int_equal(r.component_count, 1); /* connected through the vertex */
    assert_false(r.genus_defined);
    srm_mesh_report_free(&r);
}

static void test_flipped_face(void **state)
{
    (void)state;
    uint32_t tri[12];
    memcpy(tri, tet_tri, sizeof tri);
    tri[1] = tet_tri[2]; /* face 0 reversed: its three edges now run like their neighbours' */
    tri[2] = tet_tri[1];
    srm_mesh_report r;
    analyze(tet_pos, 4, tri, 4, &r);
    assert_only(&r, 0, 0, 3, 0, 0, 0, 0);
    assert_false(r.oriented);
    assert_true(r.manifold && r.closed);
    assert_int_equal(r.orientation, SRM_ORIENTATION_UNKNOWN);
    assert_false(r.genus_defined);
    /* the example is an edge of face 0 as it runs in both faces */
    uint32_t a = r.example_inconsistent_edge[0], b = r.example_inconsistent_edge[1];
    int found = 0;
    for (int k = 0; k < 3; k++)
        found += tri[k] == a && tri[(k + 1) % 3] == b;
    assert_int_equal(found, 1);
    srm_mesh_report_free(&r);
}

static void test_degenerate_faces(void **state)
{
    (void)state;
    /* tetrahedron + a face repeating an index + a zero-area face on collinear points 4,5,6 */
    const double pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 2, 2, 2, 3, 3, 3, 5, 5, 5};
    uint32_t tri[18];
    memcpy(tri, tet_tri, sizeof tet_tri);
    const uint32_t extra[] = {1, 1, 2, 4, 5, 6};
    memcpy(tri + 12, extra, sizeof extra);
    srm_mesh_report r;
    analyze(pos, 7, tri, 6, &r);
    assert_int_equal(r.degenerate_face_count, 2);
    assert_int_equal(r.repeated_index_face_count, 1);
    assert_int_equal(r.example_degenerate_face, 4);
    assert_int_equal(r.non_manifold_vertex_count, 0);
    assert_int_equal(r.duplicate_face_count, 0);
    srm_mesh_report_free(&r);

    /* a thin but real triangle (height 1e-6 of its length) is not degenerate */
    const double thin[] = {0, 0, 0, 1, 0, 0, 0.5, 1e-6, 0};
    const uint32_t one[] = {0, 1, 2};
    analyze(thin, 3, one, 1, &r);
    assert_int_equal(r.degenerate_face_count, 0);
    srm_mesh_report_free(&r);
    const double flat[] = {0, 0, 0, 1, 0, 0, 0.5, 1e-14, 0};
    analyze(flat, 3, one, 1, &r);
    assert_int_equal(r.degenerate_face_count, 1);
    srm_mesh_report_free(&r);
}

static void test_duplicate_faces(void **state)
{
    (void)state;
    uint32_t tri[18];
    memcpy(tri, tet_tri, sizeof tet_tri);
    const uint32_t extra[] = {2, 1, 0, 1, 0, 3}; /* copy of face 0 rotated, face 1 reversed */
    memcpy(tri + 12, extra, sizeof extra);
    srm_mesh_report r;
    analyze(tet_pos, 4, tri, 6, &r);
    assert_int_equal(r.duplicate_face_count, 2);
    assert_int_equal(r.example_duplicate_face, 4);
    assert_int_equal(r.degenerate_face_count, 0);
    /* faces 0 and 1 share edge (0,1): 3 + 3 edges, one in common, get extra faces */
    assert_int_equal(r.non_manifold_edge_count, 5);
    assert_int_equal(r.edge_count, 6);
    srm_mesh_report_free(&r);
}

static void test_unreferenced_and_nonfinite(void **state)
{
    (void)state;
    double pos[18];
    memcpy(pos, tet_pos, sizeof tet_pos);
    const double extra[] = {7, 7, 7, -9, 0, 0};
    memcpy(pos + 12, extra, sizeof extra);
    srm_mesh_report r;
    analyze(pos, 6, tet_tri, 4, &r);
    assert_only(&r, 0, 0, 0, 0, 0, 2, 0);
    assert_int_equal(r.used_vertex_count, 4);
    assert_int_equal(r.example_unreferenced_vertex, 4);
    assert_int_equal(r.euler, 2); /* counts used vertices only */
    assert_int_equal(r.genus, 0);
    SRM_ASSERT_NEAR(r.bbox_diagonal, sqrt(3.0), 1e-15); /* over used vertices */
    srm_mesh_report_free(&r);

    memcpy(pos, tet_pos, sizeof tet_pos);
    pos[3 * 3 + 1] = NAN;
    analyze(pos, 4, tet_tri, 4, &r);
    assert_int_equal(r.nonfinite_vertex_count, 1);
    assert_int_equal(r.example_nonfinite_vertex, 3);
    assert_int_equal(r.degenerate_face_count, 0);
    assert_int_equal(r.euler, 2);
    assert_true(isfinite(r.signed_volume) && isfinite(r.bbox_diagonal));
    SRM_ASSERT_NEAR(r.bbox_diagonal, sqrt(2.0), 1e-15); /* vertex 3 is left out */
    srm_mesh_report_free(&r);
    pos[3 * 3 + 1] = INFINITY;
    analyze(pos, 4, tet_tri, 4, &r);
    assert_int_equal(r.nonfinite_vertex_count, 1);
    srm_mesh_report_free(&r);
}

static void test_two_components(void **state)
{
    (void)state;
    double pos[24];
    uint32_t tri[24];
    memcpy(pos, tet_pos, sizeof tet_pos);
    for (int i = 0; i < 12; i++) {
        pos[12 + i] = 2 * tet_pos[i] + 5; /* twice as big, 8 times the volume */
        tri[i] = tet_tri[i];
        tri[12 + i] = tet_tri[i] + 4;
    }
    srm_mesh_report r;
    analyze(pos, 8, tri, 8, &r);
    assert_only(&r, 0, 0, 0, 0, 0, 0, 0);
    assert_int_equal(r.component_count, 2);
    assert_int_equal(r.euler, 4);
    assert_false(r.genus_defined); /* several components: per component only */
    for (int c = 0; c < 2; c++) {
        assert_true(r.components[c].genus_defined);
        assert_int_equal(r.components[c].genus, 0);
        assert_int_equal(r.components[c].euler, 2);
        assert_int_equal(r.components[c].vertex_count, 4);
        assert_int_equal(r.components[c].edge_count, 6);
    }
    SRM_ASSERT_NEAR(r.signed_volume, 9.0 / 6.0, 1e-12);
    SRM_ASSERT_NEAR(r.components[0].signed_volume + r.components[1].signed_volume, 1.5, 1e-12);
    assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
    srm_mesh_report_free(&r);
}

static void test_annulus_boundary_loops(void **state)
{
    (void)state;
    /* square annulus: outer 0-3, inner 4-7, 8 triangles facing +z; chi = 0, two loops */
    const double pos[] = {-2, -2, 0, 2, -2, 0, 2, 2, 0, -2, 2, 0,
                          -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const uint32_t tri[] = {0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    srm_mesh_report r;
    analyze(pos, 8, tri, 8, &r);
    assert_only(&r, 0, 0, 0, 0, 0, 0, 0);
    assert_int_equal(r.boundary_loop_count, 2);
    assert_int_equal(r.boundary_edge_count, 8);
    assert_int_equal(r.euler, 0);
    assert_true(r.genus_defined);
    assert_int_equal(r.genus, 0);
    assert_false(r.closed);
    assert_int_equal(r.orientation, SRM_ORIENTATION_OPEN);
    srm_mesh_report_free(&r);
}

static void test_invalid_index_and_coincident(void **state)
{
    (void)state;
    uint32_t tri[15];
    memcpy(tri, tet_tri, sizeof tet_tri);
    tri[12] = 0, tri[13] = 1, tri[14] = 99;
    srm_mesh_report r;
    analyze(tet_pos, 4, tri, 5, &r);
    assert_int_equal(r.invalid_face_count, 1);
    assert_int_equal(r.example_invalid_face, 4);
    assert_false(r.manifold);
    assert_int_equal(r.euler, 2); /* the invalid face is left out of the topology */
    srm_mesh_report_free(&r);

    /* three vertices at one place (one of them at -0.0), two more at another */
    const double pos[] = {0, 0, 0, -0.0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 2, 2, 2};
    const uint32_t one[] = {0, 3, 5};
    analyze(pos, 6, one, 1, &r);
    assert_int_equal(r.coincident_vertex_count, 3); /* 6 vertices, 3 distinct positions */
    srm_mesh_report_free(&r);
}

static void test_empty_mesh(void **state)
{
    (void)state;
    srm_mesh m = {0};
    srm_mesh_report r;
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_int_equal(r.vertex_count, 0);
    assert_int_equal(r.component_count, 0);
    assert_int_equal(r.euler, 0);
    assert_false(r.closed);
    assert_false(r.genus_defined);
    srm_mesh_report_free(&r);
    srm_mesh_report_free(NULL);
}

static void test_procedural_has_no_findings(void **state)
{
    (void)state;
    /* the analysis agrees with srm_topo_build's stricter checks on a larger mesh */
    srm_mesh m;
    srm_mesh_report r;
    SRM_ASSERT_OK(srm_procedural("@genus:2", &m, NULL));
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_only(&r, 0, 0, 0, 0, 0, 0, 0);
    assert_int_equal(r.edge_count, 3 * m.face_count / 2);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

/* Random soups (deterministic LCG): indices in and out of range, repeated indices, NaNs. The
 * analysis must not crash and its counts must agree with each other. */
static uint32_t lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)(*s >> 33);
}

static void test_random_soups_are_consistent(void **state)
{
    (void)state;
    uint64_t seed = 12345;
    for (int round = 0; round < 200; round++) {
        size_t nv = 1 + lcg(&seed) % 30, nf = lcg(&seed) % 60;
        srm_mesh m;
        SRM_ASSERT_OK(srm_mesh_init(&m, nv, nf));
        for (size_t i = 0; i < 3 * nv; i++)
            m.positions[i] = lcg(&seed) % 50 == 0 ? NAN : (double)(lcg(&seed) % 5);
        for (size_t i = 0; i < 3 * nf; i++)
            m.triangles[i] = lcg(&seed) % 40 == 0 ? (uint32_t)nv + 3 : lcg(&seed) % (uint32_t)nv;
        srm_mesh_report r;
        SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
        assert_int_equal(r.used_vertex_count + r.unreferenced_vertex_count, nv);
        assert_true(r.boundary_edge_count + r.non_manifold_edge_count <= r.edge_count);
        assert_true(r.repeated_index_face_count <= r.degenerate_face_count);
        assert_true(r.degenerate_face_count + r.invalid_face_count <= nf);
        long euler = 0;
        size_t faces = 0, vertices = 0, edges = 0, loops = 0;
        for (size_t c = 0; c < r.component_count; c++) {
            euler += r.components[c].euler;
            faces += r.components[c].face_count;
            vertices += r.components[c].vertex_count;
            edges += r.components[c].edge_count;
            loops += r.components[c].boundary_loop_count;
            if (c) assert_true(r.components[c - 1].face_count >= r.components[c].face_count);
        }
        assert_int_equal(euler, r.euler);
        assert_int_equal(faces, nf - r.invalid_face_count - r.repeated_index_face_count);
        assert_true(vertices <= r.used_vertex_count);
        assert_int_equal(edges, r.edge_count);
        assert_int_equal(loops, r.boundary_loop_count);
        assert_true(r.coincident_vertex_count < nv);
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
}

/* ---- allocation failures: every failure point gives NOMEM and leaks nothing ---- */

typedef struct fail_after {
    long remaining;
} fail_after;

static void *failing_malloc(size_t size, void *user)
{
    fail_after *f = user;
    if (f->remaining-- <= 0) return NULL;
    return malloc(size);
}

static void *failing_realloc(void *p, size_t size, void *user)
{
    fail_after *f = user;
    if (f->remaining-- <= 0) return NULL;
    return realloc(p, size);
}

static void plain_free(void *p, void *user)
{
    (void)user;
    free(p);
}

static void test_allocation_failures(void **state)
{
    (void)state;
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural("@torus:1,0.4,12,6", &m, NULL));
    int failures = 0, successes = 0;
    for (long n = 0; n < 64; n++) {
        fail_after f = {n};
        srm_allocator a = {failing_malloc, failing_realloc, plain_free, &f};
        srm_set_allocator(&a);
        srm_mesh_report r;
        srm_status st = srm_mesh_analyze(&m, &r, NULL);
        srm_set_allocator(NULL);
        if (st == SRM_OK) {
            successes++;
            assert_int_equal(r.genus, 1);
        } else {
            failures++;
            assert_int_equal(st, SRM_ERR_NOMEM);
            assert_null(r.components);
        }
        srm_mesh_report_free(&r);
    }
    assert_true(failures > 0 && successes > 0);
    srm_mesh_free(&m);
}

/* The agreement of a face with an input, from precomputed unit normals, equals the one that
 * computes the input normals itself, for random faces against the tetrahedron's faces (some
 * corners without one); a face on its own input face agrees 3 (turned over: -3), a degenerate
 * face 0. */
static void test_agreement_from_unit_normals(void **state)
{
    (void)state;
    srm_mesh m;
    make(&m, tet_pos, 4, tet_tri, 4);
    double unit[12];
    srm_face_unit_normals(&m, unit);
    for (int f = 0; f < 4; f++) /* unit length */
        assert_true(fabs(unit[3 * f] * unit[3 * f] + unit[3 * f + 1] * unit[3 * f + 1] +
                         unit[3 * f + 2] * unit[3 * f + 2] - 1) < 1e-12);
    uint32_t face[4] = {0, 0, 1, 3}; /* a face under each corner */
    uint64_t r = 12345;
    for (int trial = 0; trial < 2000; trial++) {
        double pos[12];
        for (int k = 0; k < 12; k++) {
            r = r * 6364136223846793005ULL + 1442695040888963407ULL;
            pos[k] = (double)(r >> 11) / 9007199254740992.0 - 0.5;
        }
        uint32_t t[3] = {trial % 4, (trial + 1) % 4, (trial + 2) % 4};
        if (trial % 7 == 0)
            face[trial / 7 % 4] = SRM_NONE;
        else
            face[trial % 4] = (uint32_t)(trial % 4);
        double n[3];
        srm_face_normal(pos, t, n);
        double a = srm_face_agreement(pos, t, &m, face), b = srm_normal_agreement(n, t, unit, face);
        assert_true(fabs(a - b) < 1e-12);
    }
    const uint32_t own[4] = {0, 1, 2, 3};
    double n[3];
    srm_face_normal(m.positions, tet_tri, n);
    const uint32_t under[4] = {0, 0, 0, 0}; /* every corner on face 0: its own face */
    assert_true(fabs(srm_normal_agreement(n, tet_tri, unit, under) - 3) < 1e-12);
    const double flipped[3] = {-n[0], -n[1], -n[2]};
    assert_true(fabs(srm_normal_agreement(flipped, tet_tri, unit, under) + 3) < 1e-12);
    const double zero[3] = {0, 0, 0};
    assert_true(srm_normal_agreement(zero, tet_tri, unit, own) == 0);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_agreement_from_unit_normals),
        cmocka_unit_test(test_tetrahedron),
        cmocka_unit_test(test_inward_tetrahedron),
        cmocka_unit_test(test_non_manifold_edge),
        cmocka_unit_test(test_pinched_vertex),
        cmocka_unit_test(test_flipped_face),
        cmocka_unit_test(test_degenerate_faces),
        cmocka_unit_test(test_duplicate_faces),
        cmocka_unit_test(test_unreferenced_and_nonfinite),
        cmocka_unit_test(test_two_components),
        cmocka_unit_test(test_annulus_boundary_loops),
        cmocka_unit_test(test_invalid_index_and_coincident),
        cmocka_unit_test(test_empty_mesh),
        cmocka_unit_test(test_procedural_has_no_findings),
        cmocka_unit_test(test_random_soups_are_consistent),
        cmocka_unit_test(test_allocation_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

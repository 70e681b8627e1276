/* 1-to-4 refinement: counts of DESIGN.md §5.7, watertight manifold output with the base's χ,
 * valence 6 (interior) / 4 (boundary) for every non-base vertex, shared edge points agreeing
 * from both faces, and the hierarchy's prefix and parent/child properties. */
#include "testutil.h"

#include "core/topo.h"
#include "sample/refine.h"

#include <math.h>
#include <stdlib.h>

static const double octa_pos[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
static const uint32_t octa_tri[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                    2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
/* an open square fan (disk): centre 4, corners 0..3 */
static const double fan_pos[] = {1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0, 0, 0};
static const uint32_t fan_tri[] = {4, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0};

static void site_position(const srm_refinement *r, const double *pos, uint32_t f, uint32_t i,
                          uint32_t j, double p[3])
{
    const uint32_t *c = r->base_tri + 3 * f;
    double w[3] = {(double)(r->n - i - j) / r->n, (double)i / r->n, (double)j / r->n};
    for (int d = 0; d < 3; d++)
        p[d] = w[0] * pos[3 * c[0] + d] + w[1] * pos[3 * c[1] + d] + w[2] * pos[3 * c[2] + d];
}

static void check_level(const double *pos, const uint32_t *tri, uint32_t nv, uint32_t nf,
                        uint32_t L, int closed)
{
    srm_topo base;
    SRM_ASSERT_OK(srm_topo_build(&base, tri, nf, nv, NULL));
    srm_refinement r;
    SRM_ASSERT_OK(srm_refine_build(&r, &base, L, NULL));
    const uint32_t V0 = nv, E0 = base.edge_count, F0 = nf;
    for (uint32_t l = 0; l <= L; l++) {
        uint64_t m = 1u << l;
        uint64_t expect = V0 + E0 * (m - 1) + F0 * (m - 1) * (m > 1 ? m - 2 : 0) / 2;
        assert_int_equal(r.level_vertex_count[l], expect);
        assert_int_equal(srm_refine_face_count(&r, l), F0 << (2 * l));
    }
    size_t nfl = srm_refine_face_count(&r, L);
    uint32_t *faces = malloc(3 * nfl * sizeof *faces);
    srm_refine_faces(&r, L, faces);
    srm_topo out;
    SRM_ASSERT_OK(srm_topo_build(&out, faces, nfl, r.vertex_count, NULL));
    long chi = (long)r.vertex_count - (long)out.edge_count + (long)nfl;
    assert_int_equal(chi, (long)V0 - (long)E0 + (long)F0);
    for (uint32_t v = V0; v < r.vertex_count; v++)
        assert_int_equal(srm_topo_valence(&out, v), srm_topo_is_boundary_vertex(&out, v) ? 4 : 6);
    if (closed)
        for (uint32_t h = 0; h < 3 * nfl; h++) assert_int_not_equal(out.twin[h], SRM_NONE);
    /* every grid point of every face is the same point as its vertex's site */
    for (uint32_t f = 0; f < F0; f++)
        for (uint32_t j = 0; j <= r.n; j++)
            for (uint32_t i = 0; i + j <= r.n; i++) {
                uint32_t id = srm_refine_vertex(&r, f, i, j);
                assert_true(id < r.vertex_count);
                double a[3], b[3];
                site_position(&r, pos, f, i, j, a);
                site_position(&r, pos, r.site[id].face, r.site[id].i, r.site[id].j, b);
                for (int d = 0; d < 3; d++) SRM_ASSERT_NEAR(a[d], b[d], 1e-12);
            }
    /* hierarchy: coarser levels use a prefix of the vertices; corners of children rebuild parents */
    uint32_t *coarse = malloc(3 * nfl * sizeof *coarse), *fine = malloc(3 * nfl * sizeof *fine);
    for (uint32_t l = 0; l < L; l++) {
        size_t nc = srm_refine_face_count(&r, l);
        srm_refine_faces(&r, l, coarse);
        srm_refine_faces(&r, l + 1, fine);
        for (size_t k = 0; k < 3 * nc; k++) assert_true(coarse[k] < r.level_vertex_count[l]);
        for (size_t fc = 0; fc < nc; fc++)
            for (int c = 0; c < 3; c++)
                assert_int_equal(coarse[3 * fc + c], fine[3 * (4 * fc + c) + c]);
    }
    free(coarse);
    free(fine);
    free(faces);
    srm_topo_free(&out);
    srm_refine_free(&r);
    srm_topo_free(&base);
}

static void test_octahedron_levels(void **state)
{
    (void)state;
    for (uint32_t L = 0; L <= 5; L++) check_level(octa_pos, octa_tri, 6, 8, L, 1);
}

static void test_open_fan_levels(void **state)
{
    (void)state;
    for (uint32_t L = 0; L <= 5; L++) check_level(fan_pos, fan_tri, 5, 4, L, 0);
}

static void test_rejects_huge_level(void **state)
{
    (void)state;
    srm_topo base;
    SRM_ASSERT_OK(srm_topo_build(&base, octa_tri, 8, 6, NULL));
    srm_refinement r;
    srm_error err;
    assert_int_equal(srm_refine_build(&r, &base, SRM_MAX_LEVELS + 1, &err), SRM_ERR_INVALID);
    srm_topo_free(&base);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_octahedron_levels),
        cmocka_unit_test(test_open_fan_levels),
        cmocka_unit_test(test_rejects_huge_level),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

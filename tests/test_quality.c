/* Mesh quality tests against analytic truths: roundness of equilateral and right isosceles
 * triangles, valence of a regular grid (6 inside, 4 along the sides, 2 or 3 at the corners)
 * and of an icosphere (twelve 5s), relative areas, degenerate faces, histograms, the PNG. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The n x n grid over [0,1]^2, every square split along the same diagonal. */
static void make_grid(srm_mesh *m, int n)
{
    SRM_ASSERT_OK(srm_mesh_init(m, (size_t)(n + 1) * (n + 1), (size_t)2 * n * n));
    for (int i = 0; i <= n; i++)
        for (int j = 0; j <= n; j++) {
            double *p = m->positions + 3 * ((size_t)i * (n + 1) + j);
            p[0] = (double)j / n;
            p[1] = (double)i / n;
            p[2] = 0;
        }
    size_t f = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            uint32_t a = (uint32_t)(i * (n + 1) + j), b = a + 1, c = a + (uint32_t)(n + 1),
                     d = c + 1;
            uint32_t *t = m->triangles + 3 * f;
            t[0] = a, t[1] = b, t[2] = d, t[3] = a, t[4] = d, t[5] = c;
            f += 2;
        }
}

static size_t hist_total(const srm_histogram *h)
{
    size_t n = 0;
    for (int i = 0; i < SRM_HISTOGRAM_BINS; i++)
        n += h->count[i];
    return n;
}

static void test_equilateral_roundness(void **state)
{
    (void)state;
    srm_mesh m;
    SRM_ASSERT_OK(srm_mesh_init(&m, 3, 1));
    const double p[9] = {0, 0, 0, 2, 0, 0, 1, sqrt(3.0), 0};
    memcpy(m.positions, p, sizeof p);
    m.triangles[0] = 0, m.triangles[1] = 1, m.triangles[2] = 2;
    srm_quality_result q;
    SRM_ASSERT_OK(srm_mesh_quality(&m, &q, NULL));
    SRM_ASSERT_NEAR(q.roundness.min, 1.0, 1e-14);
    SRM_ASSERT_NEAR(q.roundness.max, 1.0, 1e-14);
    assert_int_equal(q.roundness.hist.count[SRM_HISTOGRAM_BINS - 1], 1);
    SRM_ASSERT_NEAR(q.area.mean, 1.0, 1e-15);
    assert_int_equal(q.degenerate_faces, 0);
    /* a lone triangle: three boundary vertices of valence 2 */
    assert_int_equal(q.boundary_vertices, 3);
    assert_int_equal(q.interior_vertices, 0);
    SRM_ASSERT_NEAR(q.valence.max, 2.0, 0);
    srm_mesh_free(&m);
}

static void test_grid(void **state)
{
    (void)state;
    const int n = 16; /* a power of two: exact coordinates and areas */
    srm_mesh m;
    make_grid(&m, n);
    srm_quality_result q;
    SRM_ASSERT_OK(srm_mesh_quality(&m, &q, NULL));
    assert_int_equal(q.faces, 2 * n * n);
    assert_int_equal(q.vertices, (n + 1) * (n + 1));
    assert_int_equal(q.interior_vertices, (n - 1) * (n - 1));
    assert_int_equal(q.boundary_vertices, 4 * n);
    /* interior valence 6 everywhere */
    SRM_ASSERT_NEAR(q.regular_fraction, 1.0, 0);
    SRM_ASSERT_NEAR(q.valence_interior.min, 6.0, 0);
    SRM_ASSERT_NEAR(q.valence_interior.max, 6.0, 0);
    assert_int_equal(q.valence_interior.hist.count[6], (n - 1) * (n - 1));
    /* boundary: 4 along the sides, the corners 2 (two of them) and 3 (the diagonal's ends) */
    SRM_ASSERT_NEAR(q.regular_boundary_fraction, (double)(4 * (n - 1)) / (4 * n), 1e-15);
    assert_int_equal(q.valence_boundary.hist.count[2], 2);
    assert_int_equal(q.valence_boundary.hist.count[3], 2);
    SRM_ASSERT_NEAR(q.valence.median, 6.0, 0);
    /* all faces are right isosceles: 2r/R = 2 sqrt(2) - 2, all of the mean area */
    SRM_ASSERT_NEAR(q.roundness.min, 2 * sqrt(2.0) - 2, 1e-14);
    SRM_ASSERT_NEAR(q.roundness.max, 2 * sqrt(2.0) - 2, 1e-14);
    assert_int_equal(q.roundness.hist.count[16], 2 * n * n); /* 0.828 in [0.80, 0.85) */
    SRM_ASSERT_NEAR(q.area.min, 1.0, 1e-12);
    SRM_ASSERT_NEAR(q.area.max, 1.0, 1e-12);
    assert_int_equal(q.area.hist.count[5], 2 * n * n); /* [1.0, 1.2) */
    assert_int_equal(hist_total(&q.valence.hist), q.vertices);
    srm_mesh_free(&m);
}

static void test_icosphere_valence(void **state)
{
    (void)state;
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", &m, NULL));
    srm_quality_result q;
    SRM_ASSERT_OK(srm_mesh_quality(&m, &q, NULL));
    assert_int_equal(q.boundary_vertices, 0);
    assert_int_equal(q.valence_interior.hist.count[5], 12);
    assert_int_equal(q.valence_interior.hist.count[6], m.vertex_count - 12);
    SRM_ASSERT_NEAR(q.regular_fraction, (double)(m.vertex_count - 12) / m.vertex_count, 1e-15);
    /* an icosphere's triangles are nearly equilateral */
    assert_true(q.roundness.min > 0.9 && q.roundness.max <= 1.0);
    srm_mesh_free(&m);
}

static void test_degenerate_and_relative_area(void **state)
{
    (void)state;
    /* Two unit right triangles, one of twice their area, and a zero-area sliver. */
    srm_mesh m;
    SRM_ASSERT_OK(srm_mesh_init(&m, 7, 4));
    const double p[21] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 7, 0, 0, 5, 2, 0, 6, 0, 0};
    const uint32_t t[12] = {0, 1, 2, 1, 0, 2 /* same shape, flipped */, 3, 4, 5, 3, 6, 4};
    memcpy(m.positions, p, sizeof p);
    memcpy(m.triangles, t, sizeof t);
    srm_quality_result q;
    SRM_ASSERT_OK(srm_mesh_quality(&m, &q, NULL));
    assert_int_equal(q.degenerate_faces, 1);
    assert_int_equal(q.roundness.count, 3); /* the sliver has no roundness */
    /* areas 0.5, 0.5, 2, 0 -> mean 0.75 */
    SRM_ASSERT_NEAR(q.area.max, 2 / 0.75, 1e-15);
    SRM_ASSERT_NEAR(q.area.min, 0.0, 0);
    SRM_ASSERT_NEAR(q.area.mean, 1.0, 1e-15);
    assert_int_equal(hist_total(&q.area.hist), 4);
    assert_int_equal(q.area.hist.count[13], 1); /* 2.67 in [2.6, 2.8) */
    srm_mesh_free(&m);
}

static void test_invalid(void **state)
{
    (void)state;
    srm_mesh empty = {0};
    srm_quality_result q;
    srm_error err;
    assert_int_equal(srm_mesh_quality(&empty, &q, &err), SRM_ERR_INVALID);
    srm_mesh m;
    make_grid(&m, 2);
    m.triangles[7] = 1000;
    assert_int_equal(srm_mesh_quality(&m, &q, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "out of range"));
    srm_mesh_free(&m);
}

static void test_png(void **state)
{
    (void)state;
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural("@disk:6", &m, NULL));
    srm_quality_result q;
    SRM_ASSERT_OK(srm_mesh_quality(&m, &q, NULL));
    const char *path = srm_test_tmpfile("quality.png");
    SRM_ASSERT_OK(srm_quality_write_png(&q, path, NULL));
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    unsigned char head[24];
    assert_int_equal(fread(head, 1, sizeof head, f), sizeof head);
    fclose(f);
    assert_memory_equal(head, "\x89PNG\r\n\x1a\n", 8);
    /* IHDR width and height (big endian) */
    unsigned w = (unsigned)head[16] << 24 | head[17] << 16 | head[18] << 8 | head[19];
    unsigned h = (unsigned)head[20] << 24 | head[21] << 16 | head[22] << 8 | head[23];
    assert_true(w >= 600 && h >= 200);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_equilateral_roundness),
        cmocka_unit_test(test_grid),
        cmocka_unit_test(test_icosphere_valence),
        cmocka_unit_test(test_degenerate_and_relative_area),
        cmocka_unit_test(test_invalid),
        cmocka_unit_test(test_png),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

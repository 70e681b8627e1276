/* Surface distance tests against analytic truths: sphere vs the sphere scaled by 1.01, a
 * planar grid vs the grid lifted by a constant and tilted by a known slope, identical meshes,
 * one vertex moved by d; the max refined inside a face; determinism across thread counts;
 * flipped-face counts. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>

/* The unit square [0,1]^2 in the plane z = 0 as an n x n grid of squares split in two. */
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

static void scale_mesh(srm_mesh *m, double s)
{
    for (size_t i = 0; i < 3 * m->vertex_count; i++)
        m->positions[i] *= s;
}

static srm_distance_result distance(const srm_mesh *a, const srm_mesh *b, size_t samples,
                                    int threads)
{
    srm_distance_options opt;
    srm_distance_options_default(&opt);
    opt.samples = samples;
    opt.threads = threads;
    srm_distance_result r;
    SRM_ASSERT_OK(srm_mesh_distance(a, b, &opt, &r, NULL));
    return r;
}

static void test_sphere_scaled(void **state)
{
    (void)state;
    srm_mesh a, b;
    SRM_ASSERT_OK(srm_procedural("@icosphere:4", &a, NULL));
    SRM_ASSERT_OK(srm_mesh_copy(&b, &a));
    scale_mesh(&b, 1.01);
    srm_distance_result r = distance(&a, &b, 0, 0);
    /* Every point of A lies between the two concentric polyhedra: its distance to B is 0.01
     * times its radius (in [inradius, 1]) up to the tiny tilt of the faces. */
    SRM_ASSERT_NEAR(r.both.max, 0.01, 0.0002);
    SRM_ASSERT_NEAR(r.both.mean, 0.01, 0.0002);
    SRM_ASSERT_NEAR(r.forward.max, 0.01, 0.0002);
    SRM_ASSERT_NEAR(r.backward.mean, 0.01, 0.0002);
    assert_true(r.forward.max <= 0.01 + 1e-12);   /* A's vertices are at radius 1 */
    SRM_ASSERT_NEAR(r.diag, 2 * sqrt(3.0), 0.01); /* box of the unit sphere */
    SRM_ASSERT_NEAR(r.both.max_rel, r.both.max / r.diag, 1e-15);
    SRM_ASSERT_NEAR(r.both.psnr, 20 * log10(r.diag / r.both.rms), 1e-12);
    assert_int_equal(r.forward.samples, 10 * a.face_count);
    assert_int_equal(r.both.samples, 20 * a.face_count);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

static void test_grid_constant_offset(void **state)
{
    (void)state;
    srm_mesh a, b;
    make_grid(&a, 16);
    SRM_ASSERT_OK(srm_mesh_copy(&b, &a));
    const double h = 0.03;
    for (size_t v = 0; v < b.vertex_count; v++)
        b.positions[3 * v + 2] = h;
    srm_distance_result r = distance(&a, &b, 20000, 0);
    /* Every point is exactly h above or below the other sheet. */
    SRM_ASSERT_NEAR(r.both.max, h, 1e-15);
    SRM_ASSERT_NEAR(r.both.mean, h, 1e-15);
    SRM_ASSERT_NEAR(r.both.rms, h, 1e-15);
    SRM_ASSERT_NEAR(r.forward.mean, h, 1e-15);
    SRM_ASSERT_NEAR(r.backward.rms, h, 1e-15);
    SRM_ASSERT_NEAR(r.diag, sqrt(2.0), 1e-15);
    SRM_ASSERT_NEAR(r.both.rms_rel, h / sqrt(2.0), 1e-15);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

static void test_grid_tilt(void **state)
{
    (void)state;
    srm_mesh a, b;
    make_grid(&a, 20);
    SRM_ASSERT_OK(srm_mesh_copy(&b, &a));
    const double s = 0.1; /* B: z = s x */
    for (size_t v = 0; v < b.vertex_count; v++)
        b.positions[3 * v + 2] = s * b.positions[3 * v];
    srm_distance_result r = distance(&a, &b, 0, 0);
    /* Backward: (x, y, s x) is s x above the plane z = 0, x uniform in [0, 1] by area:
     * max s, mean s / 2, rms s / sqrt(3). */
    SRM_ASSERT_NEAR(r.backward.max, s, 1e-15);
    SRM_ASSERT_NEAR(r.backward.mean, s / 2, 0.002 * s);
    SRM_ASSERT_NEAR(r.backward.rms, s / sqrt(3.0), 0.002 * s);
    /* Forward: (x, y, 0) is s x / sqrt(1 + s^2) from the tilted plane, whose foot point
     * (x / (1 + s^2), y) stays inside the square. */
    double k = 1 / sqrt(1 + s * s);
    SRM_ASSERT_NEAR(r.forward.max, s * k, 1e-15);
    SRM_ASSERT_NEAR(r.forward.mean, s * k / 2, 0.002 * s);
    SRM_ASSERT_NEAR(r.forward.rms, s * k / sqrt(3.0), 0.002 * s);
    /* Two-sided values are the larger ones. */
    assert_true(r.both.max == r.backward.max);
    assert_true(r.both.mean == fmax(r.forward.mean, r.backward.mean));
    assert_true(r.both.rms == fmax(r.forward.rms, r.backward.rms));
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

static void test_identical(void **state)
{
    (void)state;
    srm_mesh a;
    SRM_ASSERT_OK(srm_procedural("@torus", &a, NULL));
    srm_distance_result r = distance(&a, &a, 0, 0);
    /* Samples lie on the other mesh's triangles: only rounding of the projection remains. */
    assert_true(r.both.max <= 1e-14 * r.diag);
    assert_true(r.both.rms <= 1e-14 * r.diag);
    assert_true(r.both.psnr > 250);
    srm_mesh_free(&a);
}

static void test_one_vertex_moved(void **state)
{
    (void)state;
    srm_mesh a, b;
    make_grid(&a, 10);
    SRM_ASSERT_OK(srm_mesh_copy(&b, &a));
    const double d = 0.05;
    size_t moved = 5 * 11 + 4; /* an interior vertex */
    b.positions[3 * moved + 2] = d;
    srm_distance_result r = distance(&a, &b, 0, 0);
    /* The moved vertex is a sample of B at distance exactly d from the plane of A; nothing is
     * farther. A's points are closer than d to the tent over the moved vertex. */
    assert_true(r.backward.max == d);
    assert_true(r.both.max == d);
    assert_true(r.forward.max < d && r.forward.max > 0);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

static void test_deterministic_across_threads(void **state)
{
    (void)state;
    srm_mesh a, b;
    SRM_ASSERT_OK(srm_procedural("@bumpy", &a, NULL));
    SRM_ASSERT_OK(srm_procedural("@icosphere:3", &b, NULL));
    srm_distance_result r1 = distance(&a, &b, 30011, 1);
    srm_distance_result r2 = distance(&a, &b, 30011, 2);
    srm_distance_result r3 = distance(&a, &b, 30011, 3);
    r1.seconds = r2.seconds = r3.seconds = 0;
    assert_memory_equal(&r1, &r2, sizeof r1);
    assert_memory_equal(&r1, &r3, sizeof r1);
    assert_true(r1.both.max > 0);
    /* Another seed samples other points. */
    srm_distance_options opt;
    srm_distance_options_default(&opt);
    opt.samples = 30011;
    opt.seed = 7;
    srm_distance_result r4;
    SRM_ASSERT_OK(srm_mesh_distance(&a, &b, &opt, &r4, NULL));
    assert_true(r4.forward.mean != r1.forward.mean);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

static void test_one_sided_and_vertex_distances(void **state)
{
    (void)state;
    srm_mesh a, b;
    make_grid(&a, 8);
    SRM_ASSERT_OK(srm_mesh_copy(&b, &a));
    for (size_t v = 0; v < b.vertex_count; v++)
        b.positions[3 * v + 2] = -0.25;
    srm_distance_stats st;
    SRM_ASSERT_OK(srm_mesh_distance_one_sided(&a, &b, NULL, 2.0, &st, NULL));
    SRM_ASSERT_NEAR(st.max, 0.25, 1e-15);
    SRM_ASSERT_NEAR(st.max_rel, 0.125, 1e-15);
    double *dist = malloc(a.vertex_count * sizeof(double));
    SRM_ASSERT_OK(srm_vertex_distances(&a, &b, 2, dist, NULL));
    for (size_t v = 0; v < a.vertex_count; v++)
        SRM_ASSERT_NEAR(dist[v], 0.25, 1e-15);
    free(dist);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

/* Triangle (a, b, c) subdivided K times along each edge: its vertices are the barycentric grid
 * (i, j) / K. */
static void make_subdivided_triangle(srm_mesh *m, const double a[3], const double b[3],
                                     const double c[3], int K)
{
    SRM_ASSERT_OK(srm_mesh_init(m, (size_t)(K + 1) * (K + 2) / 2, (size_t)K * K));
    uint32_t *id = malloc((size_t)(K + 1) * (K + 1) * sizeof *id), v = 0;
    for (int i = 0; i <= K; i++)
        for (int j = 0; i + j <= K; j++) {
            double u = (double)i / K, w = (double)j / K;
            for (int d = 0; d < 3; d++)
                m->positions[3 * (size_t)v + d] = a[d] + u * (b[d] - a[d]) + w * (c[d] - a[d]);
            id[i * (K + 1) + j] = v++;
        }
    size_t f = 0;
    for (int i = 0; i < K; i++)
        for (int j = 0; i + j < K; j++) {
            uint32_t *t = m->triangles + 3 * f++;
            t[0] = id[i * (K + 1) + j], t[1] = id[(i + 1) * (K + 1) + j],
            t[2] = id[i * (K + 1) + j + 1];
            if (i + j + 1 < K) {
                t = m->triangles + 3 * f++;
                t[0] = id[(i + 1) * (K + 1) + j], t[1] = id[(i + 1) * (K + 1) + j + 1],
                t[2] = id[i * (K + 1) + j + 1];
            }
        }
    free(id);
}

/* A triangle inside a sphere of radius 2: its distance to the sphere, 2 − |p| up to the
 * facets, is largest inside the face, near the foot of the centre. With only 30 samples the
 * refined max still reaches what a 20 301-point grid on the triangle finds. */
static void test_max_refined_inside_a_face(void **state)
{
    (void)state;
    const double a[3] = {-0.5, -0.4, 0.3}, b[3] = {0.6, -0.3, 0.3}, c[3] = {-0.1, 0.7, 0.3};
    srm_mesh tri, dense, sphere;
    make_subdivided_triangle(&tri, a, b, c, 1);
    make_subdivided_triangle(&dense, a, b, c, 200);
    SRM_ASSERT_OK(srm_procedural("@icosphere:4", &sphere, NULL));
    scale_mesh(&sphere, 2.0);
    double *d = malloc(dense.vertex_count * sizeof *d), want = 0;
    SRM_ASSERT_OK(srm_vertex_distances(&dense, &sphere, 0, d, NULL));
    for (size_t v = 0; v < dense.vertex_count; v++)
        want = fmax(want, d[v]);
    assert_true(want > 1.6 && want < 1.8); /* about 2 − 0.3 */
    srm_distance_stats st;
    srm_distance_options opt;
    srm_distance_options_default(&opt);
    opt.samples = 30;
    SRM_ASSERT_OK(srm_mesh_distance_one_sided(&tri, &sphere, &opt, 1.0, &st, NULL));
    if (!(st.max >= want - 1e-12 && st.max <= want + 1e-4))
        fail_msg("refined max %.12g, dense grid %.12g", st.max, want);
    free(d);
    srm_mesh_free(&tri);
    srm_mesh_free(&dense);
    srm_mesh_free(&sphere);
}

static void test_invalid_inputs(void **state)
{
    (void)state;
    srm_mesh a, empty = {0};
    make_grid(&a, 2);
    srm_distance_result r;
    srm_error err;
    assert_int_equal(srm_mesh_distance(&a, &empty, NULL, &r, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "mesh B has no faces"));
    a.triangles[4] = 99;
    assert_int_equal(srm_mesh_distance(&a, &a, NULL, &r, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "out of range"));
    a.triangles[4] = 0;
    /* All faces collapsed to a point: no area to sample. */
    srm_mesh z;
    SRM_ASSERT_OK(srm_mesh_copy(&z, &a));
    memset(z.positions, 0, 3 * z.vertex_count * sizeof(double));
    assert_int_equal(srm_mesh_distance(&z, &a, NULL, &r, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "zero surface area"));
    srm_mesh_free(&z);
    srm_mesh_free(&a);
}

static void test_flipped_faces(void **state)
{
    (void)state;
    srm_mesh a, b;
    SRM_ASSERT_OK(srm_procedural("@icosphere:3", &a, NULL));
    SRM_ASSERT_OK(srm_mesh_copy(&b, &a));
    size_t flipped;
    SRM_ASSERT_OK(srm_count_flipped_faces(&b, &a, 0, &flipped, NULL, NULL));
    assert_int_equal(flipped, 0);
    /* Reverse every 7th face of the copy (and shrink it a little so it is a different mesh). */
    scale_mesh(&b, 0.99);
    size_t reversed = 0;
    for (size_t f = 0; f < b.face_count; f += 7, reversed++) {
        uint32_t t = b.triangles[3 * f + 1];
        b.triangles[3 * f + 1] = b.triangles[3 * f + 2];
        b.triangles[3 * f + 2] = t;
    }
    uint8_t *flags = calloc(b.face_count, 1);
    SRM_ASSERT_OK(srm_count_flipped_faces(&b, &a, 2, &flipped, flags, NULL));
    assert_int_equal(flipped, reversed);
    for (size_t f = 0; f < b.face_count; f++)
        assert_int_equal(flags[f], f % 7 == 0);
    free(flags);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_scaled),
        cmocka_unit_test(test_grid_constant_offset),
        cmocka_unit_test(test_grid_tilt),
        cmocka_unit_test(test_identical),
        cmocka_unit_test(test_one_vertex_moved),
        cmocka_unit_test(test_deterministic_across_threads),
        cmocka_unit_test(test_one_sided_and_vertex_distances),
        cmocka_unit_test(test_max_refined_inside_a_face),
        cmocka_unit_test(test_invalid_inputs),
        cmocka_unit_test(test_flipped_faces),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* BVH tests: exact closest points on triangles (analytic cases, degenerate triangles), the 3D
 * tree against brute force and against the analytic distance to a cube, and 2D point location
 * on grids (every vertex and edge point found, barycentric reconstruction). */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>

#include "core/bvh.h"

/* ---- small deterministic helpers ------------------------------------------------------- */

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;

static double urand(void) /* uniform in [0, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * 0x1.0p-53;
}

static double urange(double lo, double hi)
{
    return lo + (hi - lo) * urand();
}

/* Surface of the unit cube [0,1]^3, each face a k x k grid of squares split in two. */
static void make_cube(int k, double **pos, uint32_t **tri, size_t *nv, size_t *nf)
{
    size_t per = (size_t)(k + 1) * (k + 1);
    *nv = 6 * per;
    *nf = 6 * (size_t)k * k * 2;
    *pos = malloc(*nv * 3 * sizeof(double));
    *tri = malloc(*nf * 3 * sizeof(uint32_t));
    size_t v = 0, f = 0;
    for (int face = 0; face < 6; face++) {
        int axis = face / 2;
        double side = face % 2;
        size_t base = v;
        for (int i = 0; i <= k; i++)
            for (int j = 0; j <= k; j++) {
                double *p = *pos + 3 * v++;
                p[axis] = side;
                p[(axis + 1) % 3] = (double)i / k;
                p[(axis + 2) % 3] = (double)j / k;
            }
        for (int i = 0; i < k; i++)
            for (int j = 0; j < k; j++) {
                uint32_t a = (uint32_t)(base + (size_t)i * (k + 1) + j), b = a + 1,
                         c = a + (uint32_t)(k + 1), d = c + 1;
                uint32_t *t = *tri + 3 * f;
                t[0] = a, t[1] = c, t[2] = d, t[3] = a, t[4] = d, t[5] = b;
                f += 2;
            }
    }
}

/* A random soup of n triangles in [0,1]^3 of size about s, a few of them degenerate. */
static void make_soup(size_t n, double s, double **pos, uint32_t **tri)
{
    *pos = malloc(n * 9 * sizeof(double));
    *tri = malloc(n * 3 * sizeof(uint32_t));
    for (size_t f = 0; f < n; f++) {
        double c[3] = {urand(), urand(), urand()};
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                (*pos)[9 * f + 3 * j + k] = c[k] + urange(-s, s);
        if (f % 50 == 7) /* collinear corners */
            for (int k = 0; k < 3; k++)
                (*pos)[9 * f + 6 + k] = 0.5 * ((*pos)[9 * f + k] + (*pos)[9 * f + 3 + k]);
        if (f % 50 == 13) /* two coincident corners */
            for (int k = 0; k < 3; k++)
                (*pos)[9 * f + 3 + k] = (*pos)[9 * f + k];
        for (int j = 0; j < 3; j++)
            (*tri)[3 * f + j] = (uint32_t)(3 * f + j);
    }
}

static double brute_closest(const double *pos, const uint32_t *tri, size_t nf, const double p[3],
                            size_t *face)
{
    double best = INFINITY;
    for (size_t f = 0; f < nf; f++) {
        double q[3], w[3];
        double d2 = srm_closest_point_triangle3(p, pos + 3 * tri[3 * f], pos + 3 * tri[3 * f + 1],
                                                pos + 3 * tri[3 * f + 2], q, w);
        if (d2 < best) {
            best = d2;
            *face = f;
        }
    }
    return best;
}

static void assert_hit_consistent(const double *pos, const uint32_t *tri, const double p[3],
                                  const srm_bvh3_hit *h)
{
    double r[3] = {0, 0, 0}, sum = 0;
    for (int j = 0; j < 3; j++) {
        assert_true(h->bary[j] >= -1e-15 && h->bary[j] <= 1 + 1e-15);
        sum += h->bary[j];
        for (int k = 0; k < 3; k++)
            r[k] += h->bary[j] * pos[3 * tri[3 * h->face + j] + k];
    }
    SRM_ASSERT_NEAR(sum, 1.0, 1e-14);
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        SRM_ASSERT_NEAR(r[k], h->point[k], 1e-13);
        d2 += (p[k] - h->point[k]) * (p[k] - h->point[k]);
    }
    SRM_ASSERT_NEAR(d2, h->dist2, 1e-13);
}

/* ---- closest point on one triangle ------------------------------------------------------ */

static void test_triangle_regions(void **state)
{
    (void)state;
    const double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {0, 2, 0};
    double q[3], w[3];
    /* above the interior: the orthogonal projection */
    const double p1[3] = {0.5, 0.5, 3};
    SRM_ASSERT_NEAR(srm_closest_point_triangle3(p1, a, b, c, q, w), 9.0, 1e-15);
    SRM_ASSERT_NEAR(q[0], 0.5, 1e-15);
    SRM_ASSERT_NEAR(q[1], 0.5, 1e-15);
    SRM_ASSERT_NEAR(w[1], 0.25, 1e-15);
    SRM_ASSERT_NEAR(w[2], 0.25, 1e-15);
    /* beyond a corner */
    const double p2[3] = {-1, -1, 1};
    SRM_ASSERT_NEAR(srm_closest_point_triangle3(p2, a, b, c, q, w), 3.0, 1e-15);
    assert_true(w[0] == 1 && w[1] == 0 && w[2] == 0);
    const double p3[3] = {3, -1, 0};
    SRM_ASSERT_NEAR(srm_closest_point_triangle3(p3, a, b, c, q, w), 2.0, 1e-15);
    assert_true(w[1] == 1);
    /* beyond the hypotenuse: closest point (1.5, 0.5, 0), distance^2 = 0.5 + 4 */
    const double p4[3] = {2, 1, 2};
    SRM_ASSERT_NEAR(srm_closest_point_triangle3(p4, a, b, c, q, w), 4.5, 1e-14);
    SRM_ASSERT_NEAR(q[0], 1.5, 1e-15);
    SRM_ASSERT_NEAR(q[1], 0.5, 1e-15);
    SRM_ASSERT_NEAR(w[0], 0.0, 1e-15);
    /* beyond edge ab */
    const double p5[3] = {1, -2, 0};
    SRM_ASSERT_NEAR(srm_closest_point_triangle3(p5, a, b, c, q, w), 4.0, 1e-15);
    SRM_ASSERT_NEAR(w[1], 0.5, 1e-15);
}

static void test_triangle_degenerate(void **state)
{
    (void)state;
    double q[3], w[3];
    /* collinear corners: the segment (0,0,0)-(2,0,0) */
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {2, 0, 0};
    const double p[3] = {1.5, 1, 0};
    double d2 = srm_closest_point_triangle3(p, a, b, c, q, w);
    SRM_ASSERT_NEAR(d2, 1.0, 1e-15);
    SRM_ASSERT_NEAR(q[0], 1.5, 1e-15);
    assert_true(isfinite(w[0]) && isfinite(w[1]) && isfinite(w[2]));
    /* all corners coincident */
    const double p2[3] = {1, 2, 2};
    d2 = srm_closest_point_triangle3(p2, a, a, a, q, w);
    SRM_ASSERT_NEAR(d2, 9.0, 1e-15);
    SRM_ASSERT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-15);
    /* two coincident corners */
    const double p3[3] = {-1, 0, 0};
    d2 = srm_closest_point_triangle3(p3, b, b, c, q, w);
    SRM_ASSERT_NEAR(d2, 4.0, 1e-15);
    /* 2D versions */
    const double a2[2] = {0, 0}, b2[2] = {1, 1}, c2[2] = {2, 2}, p4[2] = {2, 0};
    double q2[2];
    d2 = srm_closest_point_triangle2(p4, a2, b2, c2, q2, w);
    SRM_ASSERT_NEAR(d2, 2.0, 1e-15);
    SRM_ASSERT_NEAR(q2[0], 1.0, 1e-15);
    assert_true(isfinite(w[0]) && isfinite(w[1]) && isfinite(w[2]));
}

/* ---- 3D tree ---------------------------------------------------------------------------- */

/* Exact distance from p to the surface of the unit cube. */
static double cube_distance(const double p[3])
{
    bool inside = true;
    double out2 = 0, in = INFINITY;
    for (int k = 0; k < 3; k++) {
        double c = fmin(fmax(p[k], 0), 1);
        out2 += (p[k] - c) * (p[k] - c);
        if (p[k] < 0 || p[k] > 1) inside = false;
        in = fmin(in, fmin(p[k], 1 - p[k]));
    }
    return inside ? in : sqrt(out2);
}

static void test_cube_analytic(void **state)
{
    (void)state;
    double *pos;
    uint32_t *tri;
    size_t nv, nf;
    make_cube(7, &pos, &tri, &nv, &nf);
    srm_bvh3 bvh;
    SRM_ASSERT_OK(srm_bvh3_build(&bvh, pos, nv, tri, nf, NULL, 0, NULL));
    assert_int_equal(bvh.tri_count, nf);
    for (int i = 0; i < 3000; i++) {
        double p[3] = {urange(-1, 2), urange(-1, 2), urange(-1, 2)};
        if (i % 3 == 0) /* many points close to the surface */
            p[i % 9 / 3] = (i % 2) + urange(-1e-3, 1e-3);
        srm_bvh3_hit h;
        assert_true(srm_bvh3_closest(&bvh, p, INFINITY, &h));
        SRM_ASSERT_NEAR(sqrt(h.dist2), cube_distance(p), 1e-12);
        assert_hit_consistent(pos, tri, p, &h);
    }
    srm_bvh3_free(&bvh);
    free(pos);
    free(tri);
}

static void test_soup_brute_force(void **state)
{
    (void)state;
    const size_t n = 3000;
    double *pos;
    uint32_t *tri;
    make_soup(n, 0.05, &pos, &tri);
    srm_bvh3 bvh;
    SRM_ASSERT_OK(srm_bvh3_build(&bvh, pos, 3 * n, tri, n, NULL, 0, NULL));
    for (int i = 0; i < 1500; i++) {
        double p[3] = {urange(-0.5, 1.5), urange(-0.5, 1.5), urange(-0.5, 1.5)};
        if (i % 4 == 0) /* on a triangle's corner */
            for (int k = 0; k < 3; k++)
                p[k] = pos[9 * (size_t)(i % n) + k];
        size_t bf;
        double d2 = brute_closest(pos, tri, n, p, &bf);
        srm_bvh3_hit h;
        assert_true(srm_bvh3_closest(&bvh, p, INFINITY, &h));
        SRM_ASSERT_NEAR(h.dist2, d2, 1e-12);
        assert_hit_consistent(pos, tri, p, &h);
    }
    srm_bvh3_free(&bvh);
    free(pos);
    free(tri);
}

static void test_icosphere_brute_force(void **state)
{
    (void)state;
    srm_mesh m;
    SRM_ASSERT_OK(srm_procedural("@icosphere:3", &m, NULL));
    srm_bvh3 bvh;
    SRM_ASSERT_OK(srm_bvh3_build(&bvh, m.positions, m.vertex_count, m.triangles, m.face_count, NULL,
                                 0, NULL));
    for (int i = 0; i < 1500; i++) {
        /* directions on the sphere at radii from the centre to well outside */
        double d[3] = {urange(-1, 1), urange(-1, 1), urange(-1, 1)};
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-300;
        double r = i % 3 == 0 ? 1 + urange(-1e-3, 1e-3) : urange(0, 2);
        double p[3] = {d[0] / len * r, d[1] / len * r, d[2] / len * r};
        size_t bf;
        double d2 = brute_closest(m.positions, m.triangles, m.face_count, p, &bf);
        srm_bvh3_hit h;
        assert_true(srm_bvh3_closest(&bvh, p, INFINITY, &h));
        SRM_ASSERT_NEAR(h.dist2, d2, 1e-12);
        assert_hit_consistent(m.positions, m.triangles, p, &h);
        /* the polyhedron is inscribed in the unit sphere: no point is farther than |r - 1|
         * from the sphere's surface plus the inradius gap */
        assert_true(sqrt(h.dist2) <= fabs(r - 1) + 0.01);
    }
    srm_bvh3_free(&bvh);
    srm_mesh_free(&m);
}

static void test_subset_bound_and_empty(void **state)
{
    (void)state;
    double *pos;
    uint32_t *tri;
    size_t nv, nf;
    make_cube(3, &pos, &tri, &nv, &nf);
    /* Only the faces of the side x = 0 (the first 18 faces). */
    uint32_t subset[18];
    for (uint32_t i = 0; i < 18; i++)
        subset[i] = i;
    srm_bvh3 bvh;
    SRM_ASSERT_OK(srm_bvh3_build(&bvh, pos, nv, tri, nf, subset, 18, NULL));
    const double p[3] = {0.9, 0.5, 0.5};
    srm_bvh3_hit h;
    assert_true(srm_bvh3_closest(&bvh, p, INFINITY, &h));
    SRM_ASSERT_NEAR(h.dist2, 0.81, 1e-14);
    assert_true(h.face < 18);
    SRM_ASSERT_NEAR(h.point[0], 0.0, 0);
    /* A bound smaller than the distance finds nothing. */
    assert_false(srm_bvh3_closest(&bvh, p, 0.8, &h));
    assert_int_equal(h.face, SRM_NONE);
    assert_true(srm_bvh3_closest(&bvh, p, 0.82, &h));
    srm_bvh3_free(&bvh);

    SRM_ASSERT_OK(srm_bvh3_build(&bvh, pos, nv, tri, nf, subset, 0, NULL));
    assert_false(srm_bvh3_closest(&bvh, p, INFINITY, &h));
    srm_bvh3_free(&bvh);

    /* Out-of-range indices are rejected with a message. */
    srm_error err;
    uint32_t bad[1] = {(uint32_t)nf};
    assert_int_equal(srm_bvh3_build(&bvh, pos, nv, tri, nf, bad, 1, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "out of range"));
    tri[5] = (uint32_t)nv;
    assert_int_equal(srm_bvh3_build(&bvh, pos, nv, tri, nf, NULL, 0, &err), SRM_ERR_INVALID);
    free(pos);
    free(tri);
}

static void test_coincident_centroids(void **state)
{
    (void)state;
    /* Many copies of one triangle (all centroids equal): the builder must still split and
     * queries must work. */
    const size_t n = 500;
    double pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t *tri = malloc(n * 3 * sizeof(uint32_t));
    for (size_t f = 0; f < n; f++)
        tri[3 * f] = 0, tri[3 * f + 1] = 1, tri[3 * f + 2] = 2;
    srm_bvh3 bvh;
    SRM_ASSERT_OK(srm_bvh3_build(&bvh, pos, 3, tri, n, NULL, 0, NULL));
    const double p[3] = {0.25, 0.25, -2};
    srm_bvh3_hit h;
    assert_true(srm_bvh3_closest(&bvh, p, INFINITY, &h));
    SRM_ASSERT_NEAR(h.dist2, 4.0, 1e-15);
    assert_true(h.face < n); /* all copies are at the same distance */
    srm_bvh3_free(&bvh);
    free(tri);
}

static void test_parallel_queries(void **state)
{
    (void)state;
    double *pos;
    uint32_t *tri;
    size_t nv, nf;
    make_cube(10, &pos, &tri, &nv, &nf);
    srm_bvh3 bvh;
    SRM_ASSERT_OK(srm_bvh3_build(&bvh, pos, nv, tri, nf, NULL, 0, NULL));
    enum { Q = 4000 };
    static double pts[Q][3], serial[Q], parallel[Q];
    for (int i = 0; i < Q; i++)
        for (int k = 0; k < 3; k++)
            pts[i][k] = urange(-0.5, 1.5);
    for (int i = 0; i < Q; i++) {
        srm_bvh3_hit h;
        srm_bvh3_closest(&bvh, pts[i], INFINITY, &h);
        serial[i] = h.dist2;
    }
#pragma omp parallel for num_threads(2)
    for (int i = 0; i < Q; i++) {
        srm_bvh3_hit h;
        srm_bvh3_closest(&bvh, pts[i], INFINITY, &h);
        parallel[i] = h.dist2;
    }
    for (int i = 0; i < Q; i++)
        assert_true(serial[i] == parallel[i]);
    srm_bvh3_free(&bvh);
    free(pos);
    free(tri);
}

/* ---- 2D tree ---------------------------------------------------------------------------- */

/* An n x n grid over [0,1]^2 with jittered interior vertices and alternating diagonals. */
static void make_grid2(int n, double jitter, double **uv, uint32_t **tri, size_t *nv, size_t *nf)
{
    *nv = (size_t)(n + 1) * (n + 1);
    *nf = (size_t)2 * n * n;
    *uv = malloc(*nv * 2 * sizeof(double));
    *tri = malloc(*nf * 3 * sizeof(uint32_t));
    for (int i = 0; i <= n; i++)
        for (int j = 0; j <= n; j++) {
            double *p = *uv + 2 * ((size_t)i * (n + 1) + j);
            p[0] = (double)j / n;
            p[1] = (double)i / n;
            if (i > 0 && i < n && j > 0 && j < n) {
                p[0] += jitter * urange(-1, 1) / n;
                p[1] += jitter * urange(-1, 1) / n;
            }
        }
    size_t f = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            uint32_t a = (uint32_t)(i * (n + 1) + j), b = a + 1, c = a + (uint32_t)(n + 1),
                     d = c + 1;
            uint32_t *t = *tri + 3 * f;
            if ((i + j) % 2) {
                t[0] = a, t[1] = b, t[2] = d, t[3] = a, t[4] = d, t[5] = c;
            } else { /* clockwise on purpose: either orientation must work */
                t[0] = a, t[1] = c, t[2] = b, t[3] = b, t[4] = c, t[5] = d;
            }
            f += 2;
        }
}

static void assert_located(const srm_bvh2 *bvh, const double *uv, const uint32_t *tri,
                           const double q[2], double tol)
{
    srm_bvh2_hit h;
    if (!srm_bvh2_locate(bvh, q, tol, &h)) fail_msg("point (%.17g, %.17g) not located", q[0], q[1]);
    double r[2] = {0, 0};
    for (int j = 0; j < 3; j++) {
        assert_true(h.bary[j] >= -tol - 1e-15);
        for (int k = 0; k < 2; k++)
            r[k] += h.bary[j] * uv[2 * tri[3 * h.face + j] + k];
    }
    SRM_ASSERT_NEAR(h.bary[0] + h.bary[1] + h.bary[2], 1.0, 1e-13);
    SRM_ASSERT_NEAR(r[0], q[0], 1e-13);
    SRM_ASSERT_NEAR(r[1], q[1], 1e-13);
}

static void test_locate_grid_vertices_edges(void **state)
{
    (void)state;
    for (int pass = 0; pass < 2; pass++) {
        double jitter = pass ? 0.3 : 0.0;
        double *uv;
        uint32_t *tri;
        size_t nv, nf;
        make_grid2(24, jitter, &uv, &tri, &nv, &nf);
        srm_bvh2 bvh;
        SRM_ASSERT_OK(srm_bvh2_build(&bvh, uv, nv, tri, nf, NULL, 0, NULL));
        /* every vertex, exactly (tolerance 0) */
        for (size_t v = 0; v < nv; v++)
            assert_located(&bvh, uv, tri, uv + 2 * v, 0);
        /* points on every edge, exactly (tolerance 0) */
        for (size_t f = 0; f < nf; f++)
            for (int j = 0; j < 3; j++) {
                const double *a = uv + 2 * tri[3 * f + j], *b = uv + 2 * tri[3 * f + (j + 1) % 3];
                for (int s = 1; s < 4; s++) {
                    double t = s == 1 ? 0.5 : urand();
                    double q[2] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
                    assert_located(&bvh, uv, tri, q, 0);
                }
            }
        /* random interior points, and points within 1e-14 of a vertex with a tolerance */
        for (int i = 0; i < 2000; i++) {
            double q[2] = {urand(), urand()};
            assert_located(&bvh, uv, tri, q, 0);
            const double *v = uv + 2 * (size_t)(i % nv);
            double q2[2] = {fmin(fmax(v[0] + urange(-1e-14, 1e-14), 0), 1),
                            fmin(fmax(v[1] + urange(-1e-14, 1e-14), 0), 1)};
            assert_located(&bvh, uv, tri, q2, 1e-9);
        }
        srm_bvh2_free(&bvh);
        free(uv);
        free(tri);
    }
}

static void test_locate_outside_and_nearest(void **state)
{
    (void)state;
    double *uv;
    uint32_t *tri;
    size_t nv, nf;
    make_grid2(10, 0.2, &uv, &tri, &nv, &nf);
    srm_bvh2 bvh;
    SRM_ASSERT_OK(srm_bvh2_build(&bvh, uv, nv, tri, nf, NULL, 0, NULL));
    for (int i = 0; i < 2000; i++) {
        double q[2] = {urange(-1, 2), urange(-1, 2)};
        double cx = fmin(fmax(q[0], 0), 1), cy = fmin(fmax(q[1], 0), 1);
        double d2 = (q[0] - cx) * (q[0] - cx) + (q[1] - cy) * (q[1] - cy);
        srm_bvh2_hit h;
        bool inside = d2 == 0;
        if (!inside) assert_false(srm_bvh2_locate(&bvh, q, 1e-12, &h));
        assert_true(srm_bvh2_nearest(&bvh, q, &h));
        SRM_ASSERT_NEAR(h.dist2, d2, 1e-13);
        /* the barycentric coordinates give the closest point */
        double r[2] = {0, 0};
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 2; k++)
                r[k] += h.bary[j] * uv[2 * tri[3 * h.face + j] + k];
        SRM_ASSERT_NEAR(r[0], inside ? q[0] : cx, 1e-13);
        SRM_ASSERT_NEAR(r[1], inside ? q[1] : cy, 1e-13);
    }
    /* A point just outside the boundary is located with a tolerance, not without. */
    const double q[2] = {0.5, -1e-13};
    srm_bvh2_hit h;
    assert_false(srm_bvh2_locate(&bvh, q, 0, &h));
    assert_true(srm_bvh2_locate(&bvh, q, 1e-9, &h));
    srm_bvh2_free(&bvh);

    /* A subset: the first triangle only. */
    uint32_t one = 0;
    SRM_ASSERT_OK(srm_bvh2_build(&bvh, uv, nv, tri, nf, &one, 1, NULL));
    const double far[2] = {0.9, 0.9};
    assert_false(srm_bvh2_locate(&bvh, far, 1e-9, &h));
    assert_true(srm_bvh2_nearest(&bvh, far, &h));
    assert_int_equal(h.face, 0);
    srm_bvh2_free(&bvh);
    free(uv);
    free(tri);
}

static void test_locate_degenerate_triangle_skipped(void **state)
{
    (void)state;
    /* A zero-area triangle on the diagonal of a unit square made of two good triangles. */
    const double uv[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    const uint32_t tri[9] = {0, 1, 2, 0, 2, 3, 0, 2, 2};
    srm_bvh2 bvh;
    SRM_ASSERT_OK(srm_bvh2_build(&bvh, uv, 4, tri, 3, NULL, 0, NULL));
    const double q[2] = {0.5, 0.5};
    srm_bvh2_hit h;
    assert_true(srm_bvh2_locate(&bvh, q, 0, &h));
    assert_true(h.face < 2);
    assert_true(isfinite(h.bary[0]));
    srm_bvh2_free(&bvh);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_triangle_regions),
        cmocka_unit_test(test_triangle_degenerate),
        cmocka_unit_test(test_cube_analytic),
        cmocka_unit_test(test_soup_brute_force),
        cmocka_unit_test(test_icosphere_brute_force),
        cmocka_unit_test(test_subset_bound_and_empty),
        cmocka_unit_test(test_coincident_centroids),
        cmocka_unit_test(test_parallel_queries),
        cmocka_unit_test(test_locate_grid_vertices_edges),
        cmocka_unit_test(test_locate_outside_and_nearest),
        cmocka_unit_test(test_locate_degenerate_triangle_skipped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

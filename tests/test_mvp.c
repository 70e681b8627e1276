/* Mean-value weights and vertex areas (DESIGN §5.3): linear precision on planar rings and
 * meshes in arbitrary planes of R³, positivity, symmetry of regular rings, invariance under
 * similarity transforms, σ summing to the surface area, and the degenerate-ring guards. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>

#include "param/param.h"

static const double PI = 3.14159265358979323846;

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static double rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* A random rotation (from a random unit quaternion) and offset: plane z = 0 → any plane. */
typedef struct frame {
    double r[3][3], o[3], scale;
} frame;
static void random_frame(frame *f)
{
    double q[4], n = 0;
    for (int i = 0; i < 4; i++) {
        q[i] = rnd() - 0.5;
        n += q[i] * q[i];
    }
    n = sqrt(n);
    double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
    double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                      {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                      {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    memcpy(f->r, m, sizeof m);
    for (int i = 0; i < 3; i++)
        f->o[i] = 10 * (rnd() - 0.5);
    f->scale = 0.01 + 100 * rnd();
}
static void apply(const frame *f, double u, double v, double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = f->o[i] + f->scale * (f->r[i][0] * u + f->r[i][1] * v);
}

/* d ring points around a centre in the kernel of a star-shaped polygon: sorted random angles
 * with gaps below π, random radii. */
static void random_star(uint32_t d, double (*uv)[2])
{
    double ang[32];
    for (;;) {
        for (uint32_t j = 0; j < d; j++)
            ang[j] = 2 * PI * rnd();
        for (uint32_t i = 1; i < d; i++) /* insertion sort */
            for (uint32_t j = i; j > 0 && ang[j] < ang[j - 1]; j--) {
                double t = ang[j];
                ang[j] = ang[j - 1];
                ang[j - 1] = t;
            }
        bool ok = true;
        for (uint32_t j = 0; j < d && ok; j++) {
            double gap = (j + 1 < d ? ang[j + 1] : ang[0] + 2 * PI) - ang[j];
            ok = gap < 0.95 * PI && gap > 1e-3;
        }
        if (ok) break;
    }
    for (uint32_t j = 0; j < d; j++) {
        double r = 0.2 + rnd();
        uv[j][0] = r * cos(ang[j]);
        uv[j][1] = r * sin(ang[j]);
    }
}

static void test_linear_precision_random_rings(void **state)
{
    (void)state;
    for (int trial = 0; trial < 2000; trial++) {
        uint32_t d = 3 + (uint32_t)(rnd() * 14);
        double uv[32][2], ring[32 * 3], w[32], x[3], centre_uv[2] = {0, 0};
        random_star(d, uv);
        frame f;
        random_frame(&f);
        /* shift the ring so the centre is not at the frame origin */
        double sx = 0.05 * (rnd() - 0.5), sy = 0.05 * (rnd() - 0.5);
        for (uint32_t j = 0; j < d; j++)
            apply(&f, uv[j][0] + sx, uv[j][1] + sy, ring + 3 * j);
        apply(&f, centre_uv[0] + sx, centre_uv[1] + sy, x);
        bool uniform = true;
        assert_int_equal(srm_mvp_ring_weights(x, ring, d, w, &uniform), 0);
        assert_false(uniform);
        double sum = 0, p[3] = {0, 0, 0};
        for (uint32_t j = 0; j < d; j++) {
            assert_true(w[j] > 0.0);
            sum += w[j];
            for (int i = 0; i < 3; i++)
                p[i] += w[j] * ring[3 * j + i];
        }
        SRM_ASSERT_NEAR(sum, 1.0, 1e-14);
        /* Σ a_j x_j = x, relative to the ring's size */
        for (int i = 0; i < 3; i++)
            SRM_ASSERT_NEAR(p[i], x[i], 1e-12 * f.scale * (1 + fabs(x[i]) / f.scale));
    }
}

static void test_regular_ring_uniform(void **state)
{
    (void)state;
    for (uint32_t d = 3; d <= 12; d++) {
        double ring[12 * 3], w[12], x[3] = {0, 0, 0};
        for (uint32_t j = 0; j < d; j++) {
            ring[3 * j] = cos(2 * PI * j / d);
            ring[3 * j + 1] = sin(2 * PI * j / d);
            ring[3 * j + 2] = 0.0;
        }
        srm_mvp_ring_weights(x, ring, d, w, NULL);
        for (uint32_t j = 0; j < d; j++)
            SRM_ASSERT_NEAR(w[j], 1.0 / d, 1e-15);
        /* a cone over the ring (3D, non-planar): still symmetric */
        x[2] = 0.7;
        srm_mvp_ring_weights(x, ring, d, w, NULL);
        for (uint32_t j = 0; j < d; j++)
            SRM_ASSERT_NEAR(w[j], 1.0 / d, 1e-15);
        x[2] = 0.0;
    }
}

/* Floater's weights for a square ring: (tan 45° + tan 45°)/|e| with unequal lengths. */
static void test_known_weights(void **state)
{
    (void)state;
    /* ring (1,0), (0,2), (−1,0), (0,−2) around the origin: angles 90°, tan 45° = 1;
     * w = 2/1, 2/2, 2/1, 2/2 → normalized 1/3, 1/6, 1/3, 1/6 */
    const double ring[] = {1, 0, 0, 0, 2, 0, -1, 0, 0, 0, -2, 0}, x[3] = {0, 0, 0};
    double w[4];
    srm_mvp_ring_weights(x, ring, 4, w, NULL);
    SRM_ASSERT_NEAR(w[0], 1.0 / 3, 1e-15);
    SRM_ASSERT_NEAR(w[1], 1.0 / 6, 1e-15);
    SRM_ASSERT_NEAR(w[2], 1.0 / 3, 1e-15);
    SRM_ASSERT_NEAR(w[3], 1.0 / 6, 1e-15);
}

/* A planar (k+1)² grid with jittered interior vertices, placed in a random plane. */
static void make_planar_grid(srm_mesh *m, uint32_t k, const frame *f, double (*uv)[2])
{
    SRM_ASSERT_OK(srm_mesh_init(m, (k + 1) * (k + 1), 2 * k * k));
    for (uint32_t j = 0; j <= k; j++)
        for (uint32_t i = 0; i <= k; i++) {
            uint32_t v = j * (k + 1) + i;
            bool inner = i > 0 && j > 0 && i < k && j < k;
            uv[v][0] = i + (inner ? 0.4 * (rnd() - 0.5) : 0.0);
            uv[v][1] = j + (inner ? 0.4 * (rnd() - 0.5) : 0.0);
            apply(f, uv[v][0], uv[v][1], m->positions + 3 * v);
        }
    uint32_t t = 0;
    for (uint32_t j = 0; j < k; j++)
        for (uint32_t i = 0; i < k; i++) {
            uint32_t v00 = j * (k + 1) + i, v10 = v00 + 1, v01 = v00 + k + 1, v11 = v01 + 1;
            bool flip = rnd() < 0.5; /* either diagonal: valences 4..8 */
            uint32_t a[6] = {v00, v10, v11, v00, v11, v01}, b[6] = {v00, v10, v01, v10, v11, v01};
            memcpy(m->triangles + 3 * t, flip ? b : a, sizeof a);
            t += 2;
        }
}

static void test_planar_mesh(void **state)
{
    (void)state;
    for (int trial = 0; trial < 5; trial++) {
        const uint32_t k = 12;
        double uv[13 * 13][2];
        frame f;
        random_frame(&f);
        srm_mesh m;
        make_planar_grid(&m, k, &f, uv);
        srm_topo t;
        SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
        srm_mvp mvp;
        SRM_ASSERT_OK(srm_mvp_build(&mvp, &t, m.positions, NULL));
        assert_int_equal(mvp.guarded_angles, 0);
        assert_int_equal(mvp.guarded_vertices, 0);
        double area = 0;
        for (uint32_t v = 0; v < mvp.vertex_count; v++) {
            area += mvp.area[v];
            uint32_t d = mvp.start[v + 1] - mvp.start[v];
            if (srm_topo_is_boundary_vertex(&t, v)) {
                assert_int_equal(d, 0);
                continue;
            }
            assert_int_equal(d, srm_topo_valence(&t, v));
            uint32_t ring[16];
            srm_topo_ring(&t, v, ring, 16);
            double sum = 0, p[2] = {0, 0};
            for (uint32_t j = 0; j < d; j++) {
                uint32_t n = mvp.nbr[mvp.start[v] + j];
                double w = mvp.weight[mvp.start[v] + j];
                assert_int_equal(n, ring[j]);
                assert_true(w > 0.0);
                sum += w;
                p[0] += w * uv[n][0];
                p[1] += w * uv[n][1];
            }
            SRM_ASSERT_NEAR(sum, 1.0, 1e-14);
            /* the weights, computed in 3D, reproduce the plane coordinates */
            SRM_ASSERT_NEAR(p[0], uv[v][0], 1e-12);
            SRM_ASSERT_NEAR(p[1], uv[v][1], 1e-12);
        }
        /* the grid covers the square [0, k]², scaled by the frame */
        SRM_ASSERT_NEAR(area, k * k * f.scale * f.scale, 1e-10 * k * k * f.scale * f.scale);

        /* similarity invariance: the weights from scaled, moved positions are the same */
        double *moved = malloc(sizeof(double) * 3 * m.vertex_count);
        for (size_t i = 0; i < 3 * m.vertex_count; i++)
            moved[i] = 3.0 * m.positions[i] + (i % 3 == 1 ? 5.0 : -2.0);
        srm_mvp mvp2;
        SRM_ASSERT_OK(srm_mvp_build(&mvp2, &t, moved, NULL));
        for (uint32_t i = 0; i < mvp.start[mvp.vertex_count]; i++)
            SRM_ASSERT_NEAR(mvp2.weight[i], mvp.weight[i], 1e-13);
        for (uint32_t v = 0; v < mvp.vertex_count; v++)
            SRM_ASSERT_NEAR(mvp2.area[v], 9.0 * mvp.area[v], 1e-9 * mvp2.area[v]);
        free(moved);
        srm_mvp_free(&mvp2);
        srm_mvp_free(&mvp);
        srm_topo_free(&t);
        srm_mesh_free(&m);
    }
}

static void test_octahedron_areas(void **state)
{
    (void)state;
    const uint32_t tri[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    const double pos[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, tri, 8, 6, NULL));
    srm_mvp mvp;
    SRM_ASSERT_OK(srm_mvp_build(&mvp, &t, pos, NULL));
    /* faces of edge √2: area √3/2 each, 4 per vertex, a third each */
    for (uint32_t v = 0; v < 6; v++) {
        SRM_ASSERT_NEAR(mvp.area[v], 4 * (sqrt(3.0) / 2) / 3, 1e-15);
        assert_int_equal(mvp.start[v + 1] - mvp.start[v], 4);
        for (uint32_t j = mvp.start[v]; j < mvp.start[v + 1]; j++)
            SRM_ASSERT_NEAR(mvp.weight[j], 0.25, 1e-15);
    }
    srm_mvp_free(&mvp);
    srm_topo_free(&t);
}

static void assert_finite_weights(const double *w, uint32_t d)
{
    double sum = 0;
    for (uint32_t j = 0; j < d; j++) {
        assert_true(isfinite(w[j]) && w[j] >= 0.0);
        sum += w[j];
    }
    SRM_ASSERT_NEAR(sum, 1.0, 1e-14);
}

static void test_degenerate_rings(void **state)
{
    (void)state;
    const double x[3] = {0, 0, 0};
    double w[4];
    bool uniform;
    /* the centre on the segment between ring points 0 and 1: that angle is exactly π */
    const double straight[] = {1, 0, 0, -1, 0, 0, 0, -1, 0, 0.5, -1, 0};
    assert_int_equal(srm_mvp_ring_weights(x, straight, 4, w, &uniform), 1);
    assert_false(uniform);
    assert_finite_weights(w, 4);
    /* nearly π (1e-12 off): capped too, still finite */
    const double nearly[] = {1, 0, 0, -1, 1e-12, 0, 0, -1, 0, 0.5, -1, 0};
    assert_int_equal(srm_mvp_ring_weights(x, nearly, 4, w, &uniform), 1);
    assert_finite_weights(w, 4);
    /* a neighbour on top of the centre: uniform fallback */
    const double coincident[] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 0, -1, 0};
    assert_int_equal(srm_mvp_ring_weights(x, coincident, 4, w, &uniform), 0);
    assert_true(uniform);
    for (int j = 0; j < 4; j++)
        SRM_ASSERT_NEAR(w[j], 0.25, 0.0);
    /* all ring points in one direction: every angle 0, sum 0 → uniform */
    const double folded[] = {1, 0, 0, 2, 0, 0, 3, 0, 0};
    srm_mvp_ring_weights(x, folded, 3, w, &uniform);
    assert_true(uniform);
    assert_finite_weights(w, 3);

    /* srm_mvp_build counts them: a square fan whose centre sits on a rim edge */
    const uint32_t tri[] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1};
    const double pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    double flat[15];
    memcpy(flat, pos, sizeof pos);
    flat[3 * 2 + 1] = 0.0; /* vertex 2 onto the centre */
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, tri, 4, 5, NULL));
    srm_mvp mvp;
    SRM_ASSERT_OK(srm_mvp_build(&mvp, &t, flat, NULL));
    assert_int_equal(mvp.guarded_vertices, 1);
    assert_finite_weights(mvp.weight, 4);
    srm_mvp_free(&mvp);
    srm_topo_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_precision_random_rings),
        cmocka_unit_test(test_regular_ring_uniform),
        cmocka_unit_test(test_known_weights),
        cmocka_unit_test(test_planar_mesh),
        cmocka_unit_test(test_octahedron_areas),
        cmocka_unit_test(test_degenerate_rings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

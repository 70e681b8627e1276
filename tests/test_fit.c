/* The least-squares fit of the output to the input (src/sample/fit.c), against analytic truths:
 * - a chord mesh of the unit sphere (its vertices on a fine sphere mesh) moves every vertex
 *   outward, by less than the largest chord gap; the RMS distance to the sphere falls below
 *   0.35 of what it was and the largest below 0.8 (for a triangle of a sphere the best constant
 *   offset leaves 1/4 of the RMS and 2/3 of the largest gap; the damping leaves a little more);
 * - on a plane nothing moves, bit for bit;
 * - scaling the meshes by 1024 scales the offsets by 1024;
 * - on a rough input with sliver output triangles, the guard cuts offsets back and no face
 *   turns by more than 60 degrees or loses half its area;
 * - end to end (srm_options.fit), a remesh of a bumpy sphere gets closer to the input, keeps its
 *   connectivity, and is the same on 1 and 2 threads. */
#include "testutil.h"

#include "core/bvh.h"
#include "core/topo.h"
#include "core/validate.h"
#include "sample/fit.h"

#include <math.h>
#include <stdlib.h>

/* The input face each output vertex lies on (closest face), as the resampling reports it. */
static uint32_t *sources_of(const srm_mesh *in, const srm_mesh *out)
{
    srm_bvh3 tree;
    SRM_ASSERT_OK(srm_bvh3_build(&tree, in->positions, in->vertex_count, in->triangles,
                                 in->face_count, NULL, 0, NULL));
    uint32_t *source = malloc(out->vertex_count * sizeof *source);
    for (size_t v = 0; v < out->vertex_count; v++) {
        srm_bvh3_hit hit;
        assert_true(srm_bvh3_closest(&tree, out->positions + 3 * v, INFINITY, &hit));
        source[v] = hit.face;
    }
    srm_bvh3_free(&tree);
    return source;
}

static srm_fit_stats fit(const srm_mesh *in, srm_mesh *out)
{
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, in->triangles, in->face_count, in->vertex_count, NULL));
    uint32_t *source = sources_of(in, out);
    srm_fit_stats st;
    SRM_ASSERT_OK(srm_fit_to_surface(in, &topo, source, out, &st, NULL));
    free(source);
    srm_topo_free(&topo);
    return st;
}

/* RMS and largest | |p| - 1 | over points spread evenly on the faces of m (the centroids of
 * the 36 upright triangles of each face's 8 x 8 subdivision, weighted by area), and at the
 * vertices for the largest. */
static void sphere_gap(const srm_mesh *m, double *rms, double *max)
{
    double sum = 0, area = 0;
    *max = 0;
    for (size_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = m->triangles + 3 * f;
        double n[3];
        srm_face_normal(m->positions, t, n);
        const double a = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int i = 0; i < 8; i++)
            for (int j = 0; i + j < 8; j++) {
                const double b[3] = {(8.0 - i - j - 2.0 / 3) / 8, (i + 1.0 / 3) / 8,
                                     (j + 1.0 / 3) / 8};
                double p[3] = {0, 0, 0};
                for (int k = 0; k < 3; k++)
                    for (int c = 0; c < 3; c++)
                        p[c] += b[k] * m->positions[3 * (size_t)t[k] + c];
                const double g = fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1.0);
                sum += a * g * g, area += a;
                *max = fmax(*max, g);
            }
    }
    *rms = sqrt(sum / area);
    for (size_t v = 0; v < m->vertex_count; v++) {
        const double *p = m->positions + 3 * v;
        *max = fmax(*max, fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1.0));
    }
}

static void test_sphere_chords_move_out(void **state)
{
    (void)state;
    srm_mesh in, out;
    SRM_ASSERT_OK(srm_procedural("@icosphere:5", &in, NULL));
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", &out, NULL));
    double rms0, max0, rms1, max1;
    sphere_gap(&out, &rms0, &max0);
    srm_fit_stats st = fit(&in, &out);
    sphere_gap(&out, &rms1, &max1);
    print_message("sphere gap: rms %.3e -> %.3e, max %.3e -> %.3e\n", rms0, rms1, max0, max1);
    assert_int_equal(st.moved, out.vertex_count);
    assert_int_equal(st.limited, 0);
    for (size_t v = 0; v < out.vertex_count; v++) {
        const double *p = out.positions + 3 * v;
        const double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        assert_true(r > 1.0);        /* chords lie inside: out */
        assert_true(r - 1.0 < max0); /* by less than the largest gap */
    }
    assert_true(rms1 < 0.35 * rms0);
    assert_true(max1 < 0.8 * max0);
    /* the samples' distance to the input, before: about the chords' gap (the input is a
     * sphere mesh too, 8 times finer) */
    assert_true(st.rms_before > 0.5 * rms0 && st.rms_before < 1.5 * rms0);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

/* A grid of (n+1)^2 vertices over [0,1]^2 at z = height(x, y), cells split along a diagonal;
 * the x step is 1/n, the y step 1/(n * aspect). */
static void grid(srm_mesh *m, int n, double aspect, double (*height)(double, double))
{
    const int ny = (int)(n * aspect);
    SRM_ASSERT_OK(srm_mesh_init(m, (size_t)(n + 1) * (ny + 1), 2 * (size_t)n * ny));
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= n; i++) {
            double *p = m->positions + 3 * (size_t)(j * (n + 1) + i);
            p[0] = (double)i / n, p[1] = (double)j / ny, p[2] = height(p[0], p[1]);
        }
    uint32_t *t = m->triangles;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1, c = a + (uint32_t)n + 1, d = c + 1;
            *t++ = a, *t++ = b, *t++ = d;
            *t++ = a, *t++ = d, *t++ = c;
        }
}

static double flat(double x, double y)
{
    (void)x, (void)y;
    return 0.0;
}

static void test_plane_does_not_move(void **state)
{
    (void)state;
    srm_mesh in, out;
    grid(&in, 24, 1.0, flat);
    grid(&out, 10, 1.0, flat);
    double *before = malloc(3 * out.vertex_count * sizeof *before);
    memcpy(before, out.positions, 3 * out.vertex_count * sizeof *before);
    srm_fit_stats st = fit(&in, &out);
    assert_int_equal(st.moved, 0);
    assert_memory_equal(before, out.positions, 3 * out.vertex_count * sizeof *before);
    free(before);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

static void scale(srm_mesh *m, double s)
{
    for (size_t k = 0; k < 3 * m->vertex_count; k++)
        m->positions[k] *= s;
}

static void test_scale_invariant(void **state)
{
    (void)state;
    srm_mesh in, out, big_in, big_out;
    SRM_ASSERT_OK(srm_procedural("@icosphere:4", &in, NULL));
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", &out, NULL));
    SRM_ASSERT_OK(srm_procedural("@icosphere:4", &big_in, NULL));
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", &big_out, NULL));
    scale(&big_in, 1024.0);
    scale(&big_out, 1024.0);
    srm_fit_stats a = fit(&in, &out), b = fit(&big_in, &big_out);
    SRM_ASSERT_NEAR(b.offset_max, 1024.0 * a.offset_max, 1e-9 * b.offset_max);
    for (size_t k = 0; k < 3 * out.vertex_count; k++)
        SRM_ASSERT_NEAR(big_out.positions[k], 1024.0 * out.positions[k], 1e-9 * 1024.0);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
    srm_mesh_free(&big_in);
    srm_mesh_free(&big_out);
}

/* heights of a rough surface: a hash of the position, up to 0.05 (the input's step is 1/60) */
static double rough(double x, double y)
{
    uint64_t h = (uint64_t)llround(x * 6000) * 0x9E3779B97F4A7C15ull ^
                 (uint64_t)llround(y * 6000) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    return 0.05 * (double)(h % 1000) / 1000.0;
}

/* Whether every face of b keeps cos(turn) >= 1/2 and half its area against a. */
static uint32_t faces_kept(const srm_mesh *a, const srm_mesh *b)
{
    uint32_t bad = 0;
    for (size_t f = 0; f < a->face_count; f++) {
        double n0[3], n1[3];
        srm_face_normal(a->positions, a->triangles + 3 * f, n0);
        srm_face_normal(b->positions, b->triangles + 3 * f, n1);
        const double l0 = sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
        const double l1 = sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
        const double dot = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
        if (!(l1 >= 0.5 * l0 && dot >= 0.5 * l0 * l1)) bad++;
    }
    return bad;
}

static void test_guard_keeps_slivers(void **state)
{
    (void)state;
    srm_mesh in, out, before;
    grid(&in, 60, 1.0, rough);
    /* output vertices on input vertices: x step 1/60 as the input's, y step 1/3: slivers 20
     * times longer than wide, over 20 rows of rough input each */
    grid(&out, 60, 0.05, rough);
    grid(&before, 60, 0.05, rough);
    srm_fit_stats st = fit(&in, &out);
    print_message("rough: %u moved, %u limited\n", st.moved, st.limited);
    assert_true(st.moved > 0);
    assert_true(st.limited > 0); /* the guard had work here */
    assert_int_equal(faces_kept(&before, &out), 0);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
    srm_mesh_free(&before);
}

static srm_result *remesh(const srm_mesh *in, int fit_on, int threads)
{
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 40;
    opt.level = 3;
    opt.threads = threads;
    opt.fit = fit_on;
    srm_result *r = NULL;
    srm_error err;
    if (srm_remesh(in, &opt, &r, &err) != SRM_OK) fail_msg("srm_remesh: %s", err.message);
    return r;
}

static double rms_to(const srm_mesh *a, const srm_mesh *b, double *max)
{
    srm_distance_result d;
    SRM_ASSERT_OK(srm_mesh_distance(a, b, NULL, &d, NULL));
    *max = d.both.max_rel;
    return d.both.rms_rel;
}

static void test_remesh_gets_closer(void **state)
{
    (void)state;
    srm_mesh in;
    SRM_ASSERT_OK(srm_procedural("@bumpy:5,0.3,6", &in, NULL));
    srm_result *plain = remesh(&in, 0, 0), *fitted = remesh(&in, 1, 1), *two = remesh(&in, 1, 2);
    double max0, max1;
    const double rms0 = rms_to(&in, &plain->mesh, &max0), rms1 = rms_to(&in, &fitted->mesh, &max1);
    print_message("bumpy L3: rms %.3e -> %.3e, max %.3e -> %.3e\n", rms0, rms1, max0, max1);
    assert_true(rms1 < 0.85 * rms0);
    assert_true(max1 < max0);
    assert_int_equal(fitted->stats.fit.moved, fitted->mesh.vertex_count);
    assert_int_equal(plain->stats.fit.moved, 0);
    assert_true(fitted->stats.seconds.fit <= fitted->stats.seconds.resample);
    /* the same connectivity and hierarchy; every vertex moved by at most the offset reported */
    assert_int_equal(plain->mesh.face_count, fitted->mesh.face_count);
    assert_memory_equal(plain->mesh.triangles, fitted->mesh.triangles,
                        3 * sizeof(uint32_t) * plain->mesh.face_count);
    const double diag = in.vertex_count ? fitted->stats.input.bbox_diagonal : 0;
    for (size_t v = 0; v < plain->mesh.vertex_count; v++)
        assert_true(srm_distance3(plain->mesh.positions + 3 * v, fitted->mesh.positions + 3 * v) <=
                    (1 + 1e-9) * fitted->stats.fit.offset_max_rel * diag);
    /* the same on 2 threads, bit for bit */
    assert_memory_equal(fitted->mesh.positions, two->mesh.positions,
                        3 * sizeof(double) * fitted->mesh.vertex_count);
    srm_result_free(plain);
    srm_result_free(fitted);
    srm_result_free(two);
    srm_mesh_free(&in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_chords_move_out), cmocka_unit_test(test_plane_does_not_move),
        cmocka_unit_test(test_scale_invariant),        cmocka_unit_test(test_guard_keeps_slivers),
        cmocka_unit_test(test_remesh_gets_closer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

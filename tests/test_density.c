/* The curvature-adaptive sampling density (param/density.c): weights 1 where the surface is
 * flat or uniformly curved, above 1 only near where it bends, at most the bound, the same at
 * any scale; and srm_remesh puts more of its samples where they are above 1. */
#include "remesh_check.h"

#include "core/bvh.h"
#include "core/topo.h"
#include "core/validate.h"
#include "param/param.h"

#include <math.h>
#include <stdlib.h>

static double face_area(const srm_mesh *m, size_t f)
{
    double n[3];
    srm_face_normal(m->positions, m->triangles + 3 * f, n);
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* srm_density_weights of the mesh, one per face (caller frees) */
static double *weights_of(const srm_mesh *m, double max_ratio)
{
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m->triangles, m->face_count, m->vertex_count, NULL));
    double *area = malloc(m->face_count * sizeof *area), *w = malloc(m->face_count * sizeof *w);
    assert_non_null(area);
    assert_non_null(w);
    for (size_t f = 0; f < m->face_count; f++)
        area[f] = face_area(m, f);
    SRM_ASSERT_OK(srm_density_weights(&t, m->positions, area, max_ratio, w, NULL));
    free(area);
    srm_topo_free(&t);
    return w;
}

static void load(const char *spec, srm_mesh *m)
{
    SRM_ASSERT_OK(srm_load_mesh(spec, m, NULL, NULL));
}

/* the disk folded along the line x = 0 by the angle atan(slope): z = slope |x| */
static void fold(srm_mesh *m, double slope)
{
    for (size_t v = 0; v < m->vertex_count; v++)
        m->positions[3 * v + 2] = slope * fabs(m->positions[3 * v]);
}

static double centroid_x(const srm_mesh *m, size_t f)
{
    double x = 0.0;
    for (int k = 0; k < 3; k++)
        x += m->positions[3 * (size_t)m->triangles[3 * f + k]] / 3.0;
    return x;
}

static double longest_edge(const srm_mesh *m)
{
    double best = 0.0;
    for (size_t f = 0; f < m->face_count; f++)
        for (int k = 0; k < 3; k++) {
            const double *a = m->positions + 3 * (size_t)m->triangles[3 * f + k];
            const double *b = m->positions + 3 * (size_t)m->triangles[3 * f + (k + 1) % 3];
            double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                            (a[2] - b[2]) * (a[2] - b[2]));
            if (d > best) best = d;
        }
    return best;
}

/* A plane has no curvature: every weight is 1, whatever the bound. */
static void test_flat_is_uniform(void **state)
{
    (void)state;
    srm_mesh m;
    load("@disk:30", &m);
    double *w = weights_of(&m, 8.0);
    for (size_t f = 0; f < m.face_count; f++)
        assert_true(w[f] == 1.0);
    free(w);
    srm_mesh_free(&m);
}

/* A fold: the faces beside it get more than 1, up to the bound, the faces three edges away or
 * more (whose neighbours' neighbours all lie in one plane) exactly 1; a sharper fold weighs
 * more; a bound ≤ 1 turns it off. */
static void test_fold_is_denser(void **state)
{
    (void)state;
    srm_mesh m;
    load("@disk:30", &m);
    double h = longest_edge(&m);
    double previous = 0.0;
    for (double slope = 0.05; slope < 2.0; slope *= 3.0) {
        fold(&m, slope);
        double *w = weights_of(&m, 8.0), fold_max = 0.0;
        for (size_t f = 0; f < m.face_count; f++) {
            double x = fabs(centroid_x(&m, f));
            assert_true(w[f] >= 1.0 && w[f] <= 8.0);
            if (x > 3.0 * h) assert_true(w[f] == 1.0);
            if (x < 0.25 * h && w[f] > fold_max) fold_max = w[f];
        }
        assert_true(fold_max > 1.0);
        assert_true(fold_max >= previous);
        if (slope > 1.0) assert_true(fold_max == 8.0); /* a 54° fold reaches the bound */
        previous = fold_max;
        free(w);
        double *off = weights_of(&m, 1.0);
        for (size_t f = 0; f < m.face_count; f++)
            assert_true(off[f] == 1.0);
        free(off);
    }
    srm_mesh_free(&m);
}

/* A sphere bends the same everywhere: the density stays (almost) uniform. */
static void test_sphere_is_nearly_uniform(void **state)
{
    (void)state;
    srm_mesh m;
    load("@icosphere:4", &m);
    double *w = weights_of(&m, 8.0), top = 0.0;
    for (size_t f = 0; f < m.face_count; f++)
        if (w[f] > top) top = w[f];
    assert_true(top < 1.1);
    free(w);
    srm_mesh_free(&m);
}

/* Curvature over its quantile (or over the sphere of the same area) is scale-free. */
static void test_scale_invariant(void **state)
{
    (void)state;
    srm_mesh m;
    load("@bumpy:3", &m);
    double *w = weights_of(&m, 8.0);
    for (size_t i = 0; i < 3 * m.vertex_count; i++)
        m.positions[i] *= 1000.0;
    double *w2 = weights_of(&m, 8.0);
    for (size_t f = 0; f < m.face_count; f++)
        assert_true(fabs(w[f] - w2[f]) <= 1e-9 * w[f]);
    free(w);
    free(w2);
    srm_mesh_free(&m);
}

/* the share of the output's vertices whose nearest input face has a weight above 1 (the most curved
 * tenth of the area) */
static double share_on_curved(const srm_mesh *in, const double *w, const srm_mesh *out)
{
    srm_bvh3 tree;
    SRM_ASSERT_OK(srm_bvh3_build(&tree, in->positions, in->vertex_count, in->triangles,
                                 in->face_count, NULL, 0, NULL));
    size_t on = 0;
    for (size_t v = 0; v < out->vertex_count; v++) {
        srm_bvh3_hit hit;
        assert_true(srm_bvh3_closest(&tree, out->positions + 3 * v, INFINITY, &hit));
        on += w[hit.face] > 1.0;
    }
    srm_bvh3_free(&tree);
    return (double)on / (double)out->vertex_count;
}

static srm_result *remesh_with_density(const srm_mesh *in, double density)
{
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 40;
    opt.level = 3;
    opt.density = density;
    srm_result *r = NULL;
    srm_error err;
    if (srm_remesh(in, &opt, &r, &err) != SRM_OK) fail_msg("remesh: %s", err.message);
    check_remesh_invariants(in, r);
    return r;
}

/* End to end: on a disk folded by 45° the remesher puts a larger share of its vertices on the
 * faces along the fold than with a uniform density, and its errors fall. */
static void test_remesh_follows_density(void **state)
{
    (void)state;
    srm_mesh in;
    load("@disk:30", &in);
    fold(&in, 1.0);
    double *w = weights_of(&in, SRM_DEFAULT_DENSITY);
    srm_result *uniform = remesh_with_density(&in, 1.0),
               *adapted = remesh_with_density(&in, SRM_DEFAULT_DENSITY);
    double s1 = share_on_curved(&in, w, &uniform->mesh),
           s8 = share_on_curved(&in, w, &adapted->mesh);
    srm_distance_result d1, d8;
    SRM_ASSERT_OK(srm_mesh_distance(&in, &uniform->mesh, NULL, &d1, NULL));
    SRM_ASSERT_OK(srm_mesh_distance(&in, &adapted->mesh, NULL, &d8, NULL));
    /* measured: 8.7 % → 11.4 % of the vertices, RMS 9.3e-5 → 7.0e-5, max 3.4e-3 → 3.3e-3 */
    assert_true(s8 > 1.2 * s1);
    assert_true(d8.both.rms < 0.9 * d1.both.rms);
    assert_true(d8.both.max < d1.both.max);
    srm_result_free(uniform);
    srm_result_free(adapted);
    free(w);
    srm_mesh_free(&in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_is_uniform),          cmocka_unit_test(test_fold_is_denser),
        cmocka_unit_test(test_sphere_is_nearly_uniform), cmocka_unit_test(test_scale_invariant),
        cmocka_unit_test(test_remesh_follows_density),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

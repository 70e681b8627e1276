/* The curvature-adaptive sampling density (core/density.c): weights 1 where the surface is
 * flat or uniformly curved, above 1 only near where it bends, at most the bound, the same at
 * any scale; the chartification makes its tiles smaller there; and srm_remesh puts more of its
 * samples where they are above 1. */
#include "remesh_check.h"

#include "core/bvh.h"
#include "core/topo.h"
#include "core/validate.h"
#include "chart/chart.h"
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

/* A vertex's weight is the area-weighted mean of its faces' weights. */
static void test_vertex_weights_average_faces(void **state)
{
    (void)state;
    srm_mesh m;
    load("@disk:30", &m);
    fold(&m, 1.0);
    double *w = weights_of(&m, 8.0);
    double *sum = calloc(m.vertex_count, sizeof *sum), *area = calloc(m.vertex_count, sizeof *area);
    double *vw = malloc(m.vertex_count * sizeof *vw);
    assert_non_null(sum);
    assert_non_null(area);
    assert_non_null(vw);
    for (size_t f = 0; f < m.face_count; f++)
        for (int k = 0; k < 3; k++) {
            sum[m.triangles[3 * f + k]] += w[f] * face_area(&m, f);
            area[m.triangles[3 * f + k]] += face_area(&m, f);
        }
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    SRM_ASSERT_OK(srm_density_vertex_weights(&t, m.positions, 8.0, vw, NULL));
    size_t above = 0;
    for (size_t v = 0; v < m.vertex_count; v++) {
        assert_true(fabs(vw[v] - sum[v] / area[v]) <= 1e-12 * vw[v]);
        above += vw[v] > 1.0;
    }
    assert_true(above > 0 && above < m.vertex_count / 4);
    srm_topo_free(&t);
    free(sum);
    free(area);
    free(vw);
    free(w);
    srm_mesh_free(&m);
}

/* the mean area of the tiles whose seed lies within `band` of the fold line x = 0, over the
 * mean area of the others */
static double fold_tile_area_ratio(const srm_mesh *m, const srm_tiling *t, double band)
{
    double near = 0.0, far = 0.0;
    uint32_t n_near = 0, n_far = 0;
    double *area = calloc(t->tile_count, sizeof *area);
    assert_non_null(area);
    for (size_t f = 0; f < m->face_count; f++) /* a third of each face to each corner's tile */
        for (int k = 0; k < 3; k++) area[t->label[m->triangles[3 * f + k]]] += face_area(m, f) / 3.0;
    for (uint32_t T = 0; T < t->tile_count; T++) {
        bool is_near = fabs(m->positions[3 * (size_t)t->seed[T]]) < band;
        if (is_near) near += area[T], n_near++;
        else far += area[T], n_far++;
    }
    free(area);
    assert_true(n_near > 0 && n_far > 0);
    return (near / n_near) / (far / n_far);
}

/* The tiles are smaller along a fold with the density on, and the same size on either side of
 * it without (srm_chart_options.density, chart/tiling.c). */
static void test_tiles_follow_density(void **state)
{
    (void)state;
    srm_mesh m;
    load("@disk:30", &m);
    fold(&m, 1.0);
    double band = 2.0 * longest_edge(&m);
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    double ratio[2];
    const double density[2] = {1.0, SRM_DEFAULT_DENSITY};
    for (int i = 0; i < 2; i++) {
        srm_chart_options o;
        srm_chart_options_default(&o);
        o.base_vertices = 40;
        o.normal_eps = 0.0;
        o.density = density[i];
        srm_tiling tiling;
        SRM_ASSERT_OK(srm_chart_tile(&t, m.positions, &o, &tiling, NULL, NULL));
        ratio[i] = fold_tile_area_ratio(&m, &tiling, band);
        srm_tiling_free(&tiling);
    }
    print_message("tile area along the fold / elsewhere: %.2f uniform, %.2f with the density\n",
                  ratio[0], ratio[1]);
    assert_true(ratio[0] > 0.75);
    assert_true(ratio[1] < 0.85 * ratio[0]); /* measured: 1.00 and 0.75 */
    srm_topo_free(&t);
    srm_mesh_free(&m);
}

/* the share of the output's vertices whose nearest input face has a weight above 1 (the most curved
 * quarter of the area) */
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
    print_message("on the fold: %.1f %% -> %.1f %% of the vertices; RMS %.2e -> %.2e, max %.2e -> %.2e\n",
                  100 * s1, 100 * s8, d1.both.rms, d8.both.rms, d1.both.max, d8.both.max);
    /* measured: 8.6 % → 13.7 % of the vertices, RMS 2.78e-4 → 2.12e-4, max 1.03e-2 → 8.8e-3
     * (absolute distances) */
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
        cmocka_unit_test(test_vertex_weights_average_faces),
        cmocka_unit_test(test_tiles_follow_density),
        cmocka_unit_test(test_remesh_follows_density),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

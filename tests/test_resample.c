/* Resampling by blending chart inverses, on a parameterization known exactly: the input is
 * the octahedron refined to level K with its vertices pushed onto the unit sphere, and the
 * parameter of each input vertex is its refinement site on the octahedron base mesh.
 * Then (a) resampling at level K reproduces the input vertices exactly (each sample is an
 * input vertex, whatever chart locates it), (b) at finer levels every sample lies on the input
 * surface between the inscribed radius of its triangles and 1, and (c) no sample is uncovered.
 * (d) At K = 1 the middle input triangle of every base face has its corners on the three base
 * edges, so no star holds it (D_b has a hole at every face centre); the rim of the chart
 * images (corners on the star's edge or across it) covers it, and every sample is found in a
 * chart of positive weight, still on the surface. */
#include "testutil.h"

#include "core/topo.h"
#include "param/param.h"
#include "sample/refine.h"
#include "sample/resample.h"

#include <math.h>
#include <stdlib.h>

static const double octa_pos[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
static const uint32_t octa_tri[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                    2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};

typedef struct fixture {
    srm_topo base_topo;
    srm_atlas atlas;
    srm_refinement input_ref;
    srm_mesh input;
    srm_topo input_topo;
    srm_uv *uv;
    srm_chart_images charts;
} fixture;

static void site_point(const srm_refinement *r, const double *pos, const srm_sample_site *s,
                       double p[3], double bary[3])
{
    const uint32_t *c = r->base_tri + 3 * s->face;
    bary[0] = (double)(r->n - s->i - s->j) / r->n;
    bary[1] = (double)s->i / r->n;
    bary[2] = (double)s->j / r->n;
    for (int d = 0; d < 3; d++)
        p[d] = bary[0] * pos[3 * c[0] + d] + bary[1] * pos[3 * c[1] + d] + bary[2] * pos[3 * c[2] + d];
}

static void fixture_build(fixture *fx, uint32_t K, double h)
{
    SRM_ASSERT_OK(srm_topo_build(&fx->base_topo, octa_tri, 8, 6, NULL));
    srm_chart_params params;
    srm_chart_params_default(&params);
    params.h = h;
    SRM_ASSERT_OK(srm_atlas_build(&fx->atlas, &fx->base_topo, &params, NULL));
    SRM_ASSERT_OK(srm_refine_build(&fx->input_ref, &fx->base_topo, K, NULL));
    size_t nf = srm_refine_face_count(&fx->input_ref, K);
    SRM_ASSERT_OK(srm_mesh_init(&fx->input, fx->input_ref.vertex_count, nf));
    srm_refine_faces(&fx->input_ref, K, fx->input.triangles);
    fx->uv = calloc(fx->input.vertex_count, sizeof *fx->uv);
    for (uint32_t v = 0; v < fx->input.vertex_count; v++) {
        double p[3], bary[3];
        site_point(&fx->input_ref, octa_pos, &fx->input_ref.site[v], p, bary);
        double len = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (int d = 0; d < 3; d++) fx->input.positions[3 * v + d] = p[d] / len;
        fx->uv[v].face = fx->input_ref.site[v].face;
        for (int k = 0; k < 3; k++) fx->uv[v].bary[k] = bary[k];
    }
    SRM_ASSERT_OK(srm_topo_build(&fx->input_topo, fx->input.triangles, nf, fx->input.vertex_count, NULL));
    SRM_ASSERT_OK(srm_chart_images_build(&fx->charts, &fx->input_topo, &fx->atlas, fx->uv, NULL));
}

static void fixture_free(fixture *fx)
{
    srm_chart_images_free(&fx->charts);
    srm_topo_free(&fx->input_topo);
    free(fx->uv);
    srm_mesh_free(&fx->input);
    srm_refine_free(&fx->input_ref);
    srm_atlas_free(&fx->atlas);
    srm_topo_free(&fx->base_topo);
}

static double *resample_level(fixture *fx, uint32_t L, srm_refinement *ref, srm_resample_stats *st)
{
    SRM_ASSERT_OK(srm_refine_build(ref, &fx->base_topo, L, NULL));
    double *out = malloc(3 * sizeof(double) * ref->vertex_count);
    SRM_ASSERT_OK(srm_resample(&fx->charts, &fx->atlas, fx->input.positions, fx->input.triangles,
                               ref, out, NULL, st, NULL));
    return out;
}

static void test_reproduces_input_vertices(void **state)
{
    (void)state;
    const double hs[] = {0.0, 1.0};
    for (int hi = 0; hi < 2; hi++) {
        fixture fx;
        fixture_build(&fx, 3, hs[hi]);
        srm_refinement ref;
        srm_resample_stats st;
        double *out = resample_level(&fx, 3, &ref, &st);
        assert_int_equal(st.uncovered_samples, 0);
        /* same refinement of the same base: output vertex v is input vertex v */
        for (uint32_t v = 0; v < ref.vertex_count; v++)
            for (int d = 0; d < 3; d++)
                SRM_ASSERT_NEAR(out[3 * v + d], fx.input.positions[3 * v + d], 1e-9);
        free(out);
        srm_refine_free(&ref);
        fixture_free(&fx);
    }
}

static void test_finer_samples_stay_on_surface(void **state)
{
    (void)state;
    fixture fx;
    fixture_build(&fx, 3, 1.0);
    /* a level-3 octahedron sphere: its flat triangles are at least this far from the centre */
    const double inner = 0.95;
    srm_refinement ref;
    srm_resample_stats st;
    double *out = resample_level(&fx, 5, &ref, &st);
    assert_int_equal(st.uncovered_samples, 0);
    for (uint32_t v = 0; v < ref.vertex_count; v++) {
        double r = sqrt(out[3 * v] * out[3 * v] + out[3 * v + 1] * out[3 * v + 1] + out[3 * v + 2] * out[3 * v + 2]);
        assert_true(r <= 1.0 + 1e-12);
        assert_true(r >= inner);
    }
    free(out);
    srm_refine_free(&ref);
    fixture_free(&fx);
}

static void test_rim_covers_triangles_out_of_every_star(void **state)
{
    (void)state;
    fixture fx;
    fixture_build(&fx, 1, 1.0);
    srm_refinement ref;
    srm_resample_stats st;
    double *out = resample_level(&fx, 4, &ref, &st);
    assert_int_equal(st.uncovered_samples, 0);
    assert_int_equal(st.partial_samples, 0);
    const double inner = 1.0 / sqrt(3.0); /* the centre of the level-1 flat triangles */
    for (uint32_t v = 0; v < ref.vertex_count; v++) {
        double r = sqrt(out[3 * v] * out[3 * v] + out[3 * v + 1] * out[3 * v + 1] + out[3 * v + 2] * out[3 * v + 2]);
        assert_true(r <= 1.0 + 1e-12);
        assert_true(r >= inner - 1e-12);
    }
    free(out);
    srm_refine_free(&ref);
    fixture_free(&fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reproduces_input_vertices),
        cmocka_unit_test(test_finer_samples_stay_on_surface),
        cmocka_unit_test(test_rim_covers_triangles_out_of_every_star),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

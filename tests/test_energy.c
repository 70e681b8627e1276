/* The global energy J (paper §4.2, DESIGN §5.5) on parameterizations known exactly: against a
 * brute-force evaluation of the definition (every base vertex tried as a chart), zero on the
 * flat torus with uniform weights, bit-identical for any thread count, and the step check's
 * exact bookkeeping (affected terms = the whole change of J; flips detected). */
#include "test_opt_fixture.h"

/* J straight from the definition: every base vertex b, membership by srm_uv_in_chart. */
static double brute_energy(const opt_fixture *fx)
{
    const srm_mvp *m = &fx->mvp;
    double total = 0.0;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        if (m->start[v] == m->start[v + 1]) continue;
        for (uint32_t b = 0; b < fx->atlas.vertex_count; b++) {
            bool held = srm_uv_in_chart(fx->atlas.tri, &fx->uv[v], b);
            for (uint32_t j = m->start[v]; j < m->start[v + 1] && held; j++)
                held = srm_uv_in_chart(fx->atlas.tri, &fx->uv[m->nbr[j]], b);
            if (!held) continue;
            double r[2], q[2];
            assert_true(srm_chart_map(&fx->atlas, b, &fx->uv[v], r));
            for (uint32_t j = m->start[v]; j < m->start[v + 1]; j++) {
                assert_true(srm_chart_map(&fx->atlas, b, &fx->uv[m->nbr[j]], q));
                r[0] -= m->weight[j] * q[0];
                r[1] -= m->weight[j] * q[1];
            }
            total += m->area[v] * srm_atlas_weight(&fx->atlas, &fx->uv[v], b) *
                     (r[0] * r[0] + r[1] * r[1]);
        }
    }
    return total;
}

static void test_matches_definition(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_ICOSA, FX_PYRAMID};
    const double hs[] = {0.0, 0.5, 1.0};
    for (int ki = 0; ki < 3; ki++)
        for (int hi = 0; hi < 3; hi++) {
            opt_fixture fx;
            fx_build(&fx, kinds[ki], 3, hs[hi]);
            for (int round = 0; round < 2; round++) {
                double j = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1), ref = brute_energy(&fx);
                assert_true(j > 0.0);
                SRM_ASSERT_NEAR(j, ref, 1e-12 * ref);
                fx_perturb_all(&fx, 0.3);
            }
            fx_free(&fx);
        }
}

static void test_flat_torus_is_zero(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_TORUS, 3, 1.0);
    double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
    assert_true(j0 < 1e-24);
    fx_perturb_all(&fx, 0.2);
    assert_true(srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1) > 1e-8);
    fx_free(&fx);
}

static void test_threads_bit_identical(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_ICOSA, 4, 1.0);
    fx_perturb_all(&fx, 0.3);
    double a = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1),
           b = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 2),
           c = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 3);
    assert_memory_equal(&a, &b, sizeof a);
    assert_memory_equal(&a, &c, sizeof a);
    fx_free(&fx);
}

static void test_boundary_vertices_have_no_terms(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_PYRAMID, 3, 1.0);
    uint32_t boundary = 0;
    for (uint32_t v = 0; v < fx.topo.vertex_count; v++)
        if (srm_topo_is_boundary_vertex(&fx.topo, v)) {
            boundary++;
            assert_true(srm_energy_vertex(&fx.mvp, &fx.atlas, fx.uv, v) == 0.0);
        }
    assert_true(boundary > 0);
    fx_free(&fx);
}

/* Moving a few vertices: the affected terms account for the whole change of J. */
static void test_step_check_is_exact(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_OCTA, 3, 1.0);
    fx_perturb_all(&fx, 0.2);
    uint32_t moved[] = {40, 41, 77, 100};
    double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
    srm_step_check chk;
    SRM_ASSERT_OK(srm_step_check_begin(&chk, &fx.topo, &fx.mvp, &fx.atlas, fx.uv, moved, 4, NULL));
    for (int i = 0; i < 4; i++)
        fx_perturb_vertex(&fx.uv[moved[i]], 0.1 / fx.ref.n);
    double after, j1 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
    assert_int_equal(srm_step_check_end(&chk, &fx.mvp, &fx.atlas, fx.uv, &after), 0);
    assert_true(j1 != j0);
    SRM_ASSERT_NEAR(after - chk.energy_before, j1 - j0, 1e-12 * j0);
    /* its table of chart images gives the terms exactly as computed one by one, after the
     * moves (the moved vertices' images recomputed) */
    double sum = 0.0;
    for (uint32_t i = 0; i < chk.centre_count; i++)
        sum += srm_energy_vertex(&fx.mvp, &fx.atlas, fx.uv, chk.centre[i]);
    assert_true(sum == after);
    srm_step_check_free(&chk);
    fx_free(&fx);
}

/* Putting a vertex onto the far side of its ring flips its triangles. */
static void test_step_check_sees_flips(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_OCTA, 3, 1.0);
    assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
    /* a face-interior vertex reflected through its first neighbour, landing in the same face */
    uint32_t v = 0;
    srm_uv s;
    for (;; v++) {
        assert_true(v < fx.topo.vertex_count);
        if (fx.mvp.start[v + 1] == fx.mvp.start[v]) continue;
        srm_uv in;
        uint32_t w = fx.mvp.nbr[fx.mvp.start[v]];
        if (!srm_uv_in_face(fx.atlas.tri, &fx.uv[w], fx.uv[v].face, 1e-12, &in)) continue;
        s = fx.uv[v];
        bool inside = true;
        for (int k = 0; k < 3; k++) {
            s.bary[k] = 2 * in.bary[k] - fx.uv[v].bary[k];
            inside = inside && s.bary[k] > 0.0 && fx.uv[v].bary[k] > 0.0;
        }
        if (inside) break;
    }
    srm_step_check chk;
    SRM_ASSERT_OK(srm_step_check_begin(&chk, &fx.topo, &fx.mvp, &fx.atlas, fx.uv, &v, 1, NULL));
    fx.uv[v] = s;
    double after;
    assert_true(srm_step_check_end(&chk, &fx.mvp, &fx.atlas, fx.uv, &after) > 0);
    assert_true(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv) > 0);
    /* the faces marked as newly flipped are faces of v */
    uint32_t marked = 0;
    for (uint32_t i = 0; i < chk.face_count; i++) {
        if (!chk.flipped[i]) continue;
        const uint32_t *t = fx.topo.tri + 3 * chk.face[i];
        assert_true(t[0] == v || t[1] == v || t[2] == v);
        marked++;
    }
    assert_true(marked > 0);
    srm_step_check_free(&chk);
    fx_free(&fx);
}

/* The charts of every face from the vertices' images computed once are the charts computed
 * face by face, flipped faces included. */
static void test_face_charts_from_images(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_OCTA, 3, 1.0);
    fx_perturb_all(&fx, 0.6); /* far enough to flip some */
    double(*image)[3][2] = malloc(fx.topo.vertex_count * sizeof *image);
    srm_vertex_chart_images(&fx.atlas, fx.uv, fx.topo.vertex_count, image);
    uint32_t flipped = 0;
    for (uint32_t f = 0; f < fx.topo.face_count; f++) {
        uint32_t c0[3], c1[3];
        uint8_t p0[3], p1[3];
        srm_face_charts(&fx.topo, &fx.atlas, fx.uv, f, c0, p0);
        srm_face_charts_from(&fx.topo, &fx.atlas, fx.uv, (const double(*)[3][2])image, f, c1, p1);
        assert_memory_equal(c0, c1, sizeof c0);
        for (int k = 0; k < 3; k++) {
            if (c0[k] != SRM_NONE) assert_int_equal(p0[k], p1[k]);
            flipped += c0[k] != SRM_NONE && !p0[k];
        }
    }
    assert_true(flipped > 0);
    free(image);
    fx_free(&fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_definition),
        cmocka_unit_test(test_flat_torus_is_zero),
        cmocka_unit_test(test_threads_bit_identical),
        cmocka_unit_test(test_boundary_vertices_have_no_terms),
        cmocka_unit_test(test_step_check_is_exact),
        cmocka_unit_test(test_step_check_sees_flips),
        cmocka_unit_test(test_face_charts_from_images),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

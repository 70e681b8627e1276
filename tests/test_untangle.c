/* Untangling: a vertex pushed across its ring flips triangles in the charts; the local
 * mean-value re-solve removes every flip, and on the flat torus (where the exact
 * parameterization is the unique mean-value solution) it restores the exact parameters. */
#include "test_opt_fixture.h"

/* An input vertex strictly inside a base face, two grid steps from its edges. */
static uint32_t interior_vertex(const opt_fixture *fx)
{
    const uint32_t n = fx->ref.n;
    for (uint32_t v = 0; v < fx->ref.vertex_count; v++) {
        const srm_sample_site *s = &fx->ref.site[v];
        if (s->i >= 2 && s->j >= 2 && (uint32_t)s->i + s->j + 2 <= n) return v;
    }
    fail_msg("no interior vertex");
    return 0;
}

/* Moves v's parameter past its neighbour at grid offset (+1, 0): 2.5 grid steps along i. */
static void fold_vertex(opt_fixture *fx, uint32_t v)
{
    const double step = 1.0 / fx->ref.n;
    srm_uv *s = &fx->uv[v];
    s->bary[1] += 2.5 * step;
    s->bary[0] -= 2.5 * step;
    assert_true(s->bary[0] > 0.0);
}

static void check_untangles(fx_kind kind, bool exact)
{
    opt_fixture fx;
    fx_build(&fx, kind, 3, 1.0);
    uint32_t v = interior_vertex(&fx);
    assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
    fold_vertex(&fx, v);
    assert_true(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv) > 0);
    srm_untangle_stats st;
    SRM_ASSERT_OK(srm_param_untangle(&fx.topo, &fx.mvp, &fx.atlas, fx.uv, &st, NULL));
    assert_true(st.flips_before > 0);
    assert_int_equal(st.flips_after, 0);
    assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
    assert_true(st.repaired_regions >= 1);
    assert_int_equal(srm_param_count_invalid(&fx.topo, fx.base.face_count, fx.uv, 1e-9, NULL), 0);
    if (exact) assert_true(fx_max_error(&fx) < 1e-9);
    fx_free(&fx);
}

static void test_sphere_fold_removed(void **state)
{
    (void)state;
    check_untangles(FX_ICOSA, false);
}

static void test_flat_torus_fold_restored_exactly(void **state)
{
    (void)state;
    check_untangles(FX_TORUS, true);
}

static void test_nothing_to_do(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_OCTA, 3, 1.0);
    srm_untangle_stats st;
    SRM_ASSERT_OK(srm_param_untangle(&fx.topo, &fx.mvp, &fx.atlas, fx.uv, &st, NULL));
    assert_int_equal(st.flips_before, 0);
    assert_int_equal(st.repaired_regions, 0);
    fx_assert_same_uv(fx.uv, fx.exact, fx.ref.vertex_count);
    fx_free(&fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_fold_removed),
        cmocka_unit_test(test_flat_torus_fold_restored_exactly),
        cmocka_unit_test(test_nothing_to_do),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

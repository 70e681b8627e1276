/* Untangling: a vertex pushed across its ring flips triangles in the charts; the local
 * mean-value re-solve removes every flip, and on the flat torus (where the exact
 * parameterization is the unique mean-value solution) it restores the exact parameters. A face
 * degenerate in the domain only is repaired too. */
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

/* Twice the area of face f at the exact parameters in the unit equilateral layout of their base
 * face, when all three corners lie in one base face. */
static bool exact_area2(const opt_fixture *fx, uint32_t f, double *area2)
{
    const uint32_t *v = fx->topo.tri + 3 * (size_t)f;
    const srm_uv *s = fx->exact;
    if (s[v[0]].face != s[v[1]].face || s[v[0]].face != s[v[2]].face) return false;
    double p[3][2];
    for (int k = 0; k < 3; k++) {
        const double *b = s[v[k]].bary;
        p[k][0] = b[1] + 0.5 * b[2];
        p[k][1] = 0.8660254037844386 * b[2];
    }
    *area2 = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
    return true;
}

/* Moves corner k of face f to the midpoint of the other two (a straight line of the domain);
 * true when every chart holding the face still sees it positive. */
static bool flatten_unseen(opt_fixture *fx, uint32_t f, int k)
{
    const uint32_t *v = fx->topo.tri + 3 * (size_t)f;
    const srm_uv a = fx->uv[v[(k + 1) % 3]], b = fx->uv[v[(k + 2) % 3]], old = fx->uv[v[k]];
    if (a.face != b.face) return false;
    srm_uv *m = &fx->uv[v[k]];
    m->face = a.face;
    for (int c = 0; c < 3; c++)
        m->bary[c] = 0.5 * (a.bary[c] + b.bary[c]);
    uint32_t chart[3];
    uint8_t positive[3];
    srm_face_charts(&fx->topo, &fx->atlas, fx->uv, f, chart, positive);
    bool unseen = srm_count_chart_flips(&fx->topo, &fx->atlas, fx->uv) == 0;
    for (int c = 0; c < 3; c++)
        unseen = unseen && (chart[c] == SRM_NONE || positive[c]);
    if (!unseen) fx->uv[v[k]] = old;
    return unseen;
}

/* srm_domain_triangle measures the domain: on the icosahedron (valence 5, so R_b bends straight
 * lines) the exact parameterization's faces have their equilateral-layout area. A face put on
 * one straight line of the domain (a corner moved to the midpoint of the other two, where no
 * chart sees a flip) is degenerate there; untangling repairs it. */
static void test_degenerate_in_domain_repaired(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_ICOSA, 3, 1.0);
    uint32_t target = SRM_NONE, checked = 0;
    for (uint32_t f = 0; f < fx.topo.face_count; f++) {
        double want, area2, longest2;
        if (!exact_area2(&fx, f, &want)) continue;
        const uint32_t *v = fx.topo.tri + 3 * (size_t)f;
        if (!srm_domain_triangle(&fx.atlas, fx.uv, v, &area2, &longest2)) continue; /* at b */
        SRM_ASSERT_NEAR(area2, want, 1e-12);
        checked++;
    }
    assert_true(checked > fx.topo.face_count / 2);
    for (uint32_t f = 0; f < fx.topo.face_count && target == SRM_NONE; f++)
        for (int k = 0; k < 3 && target == SRM_NONE; k++)
            if (fx.mvp.start[fx.topo.tri[3 * f + k]] < fx.mvp.start[fx.topo.tri[3 * f + k] + 1] &&
                flatten_unseen(&fx, f, k))
                target = f;
    assert_true(target != SRM_NONE);
    const uint32_t *v = fx.topo.tri + 3 * (size_t)target;
    double area2, longest2;
    assert_true(srm_domain_triangle(&fx.atlas, fx.uv, v, &area2, &longest2));
    assert_true(fabs(area2) <= 1e-12 * longest2);
    srm_untangle_stats st;
    SRM_ASSERT_OK(srm_param_untangle(&fx.topo, &fx.mvp, &fx.atlas, fx.uv, &st, NULL));
    assert_int_equal(st.flips_before, 0);
    assert_true(st.repaired_regions >= 1);
    assert_true(srm_domain_triangle(&fx.atlas, fx.uv, v, &area2, &longest2));
    assert_true(area2 > 1e-3 * longest2);
    assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
    for (uint32_t f = 0; f < fx.topo.face_count; f++)
        if (srm_domain_triangle(&fx.atlas, fx.uv, fx.topo.tri + 3 * (size_t)f, &area2, &longest2))
            assert_true(area2 > SRM_FLIP_REL_EPS * longest2);
    fx_free(&fx);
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
        cmocka_unit_test(test_degenerate_in_domain_repaired),
        cmocka_unit_test(test_nothing_to_do),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The optimization schedule (paper §4.3, DESIGN §5.5) on parameterizations known exactly:
 * one pass lowers J on perturbed spheres and an open pyramid and leaves no flipped triangle;
 * on the flat torus (J = 0 exactly at the exact parameterization) it restores the perturbed
 * parameterization and leaves the exact one fixed; passes = 0 changes nothing; 1 and 2 threads
 * give bit-identical results; the statistics add up; allocation failures are reported cleanly. */
#include "test_opt_fixture.h"

static void run_stretch(opt_fixture *fx, uint32_t passes, int threads, double stretch,
                        srm_optimize_stats *st)
{
    srm_optimize_options o = {passes, threads, stretch, SRM_DEFAULT_DENSITY};
    SRM_ASSERT_OK(
        srm_param_optimize(&fx->topo, fx->input.positions, &fx->mvp, &fx->atlas, fx->uv, &o, st, NULL));
}

/* The paper's energy alone (stretch 0): the exact parameterizations below minimize it. */
static void run(opt_fixture *fx, uint32_t passes, int threads, srm_optimize_stats *st)
{
    run_stretch(fx, passes, threads, 0.0, st);
}

/* The same pass with the stretch term (the default): J still falls and nothing flips. */
static void test_one_pass_with_stretch_lowers_energy(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_ICOSA, FX_PYRAMID};
    for (int ki = 0; ki < 3; ki++) {
        opt_fixture fx;
        fx_build(&fx, kinds[ki], 3, 1.0);
        fx_perturb_all(&fx, 0.3);
        srm_optimize_stats st;
        run_stretch(&fx, 1, 1, SRM_DEFAULT_STRETCH, &st);
        assert_true(st.energy_final < 0.5 * st.energy_initial);
        assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
        fx_free(&fx);
    }
}

static void test_one_pass_lowers_energy(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_ICOSA, FX_PYRAMID};
    const double hs[] = {0.5, 1.0};
    for (int ki = 0; ki < 3; ki++)
        for (int hi = 0; hi < 2; hi++) {
            opt_fixture fx;
            fx_build(&fx, kinds[ki], 3, hs[hi]);
            fx_perturb_all(&fx, 0.3);
            assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
            double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
            srm_optimize_stats st;
            run(&fx, 1, 1, &st);
            SRM_ASSERT_NEAR(st.energy_initial, j0, 0.0);
            SRM_ASSERT_NEAR(st.energy_final, srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1), 0.0);
            assert_true(st.energy_final < 0.5 * st.energy_initial);
            assert_int_equal(st.edge_regions, fx.base_topo.edge_count);
            assert_true(st.vertex_regions > 0 && st.vertex_regions <= fx.base_topo.vertex_count);
            assert_true(st.lbfgs_iterations > 0);
            assert_true(st.rejected_regions <= st.edge_regions + st.vertex_regions);
            assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
            for (uint32_t v = 0; v < fx.topo.vertex_count; v++) {
                double s = fx.uv[v].bary[0] + fx.uv[v].bary[1] + fx.uv[v].bary[2];
                SRM_ASSERT_NEAR(s, 1.0, 1e-12);
                for (int k = 0; k < 3; k++)
                    assert_true(fx.uv[v].bary[k] >= 0.0);
            }
            fx_free(&fx);
        }
}

static void test_more_passes_lower_more(void **state)
{
    (void)state;
    opt_fixture a, b;
    fx_build(&a, FX_ICOSA, 3, 1.0);
    fx_perturb_all(&a, 0.3);
    fx_build(&b, FX_ICOSA, 3, 1.0);
    memcpy(b.uv, a.uv, a.ref.vertex_count * sizeof *a.uv);
    srm_optimize_stats s1, s2;
    run(&a, 1, 1, &s1);
    run(&b, 2, 1, &s2);
    assert_true(s2.energy_final <= s1.energy_final);
    fx_free(&a);
    fx_free(&b);
}

static void test_zero_passes_change_nothing(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_OCTA, 3, 1.0);
    fx_perturb_all(&fx, 0.3);
    srm_uv *before = malloc(fx.ref.vertex_count * sizeof *before);
    memcpy(before, fx.uv, fx.ref.vertex_count * sizeof *before);
    srm_optimize_stats st;
    run(&fx, 0, 1, &st);
    fx_assert_same_uv(before, fx.uv, fx.ref.vertex_count);
    assert_true(st.energy_initial == st.energy_final);
    assert_true(st.energy_initial > 0.0);
    assert_int_equal(st.edge_regions + st.vertex_regions + st.rejected_regions, 0);
    free(before);
    fx_free(&fx);
}

static void test_threads_bit_identical(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_ICOSA, FX_PYRAMID};
    for (int ki = 0; ki < 2; ki++) {
        opt_fixture a, b;
        fx_build(&a, kinds[ki], 3, 1.0);
        fx_perturb_all(&a, 0.3);
        fx_build(&b, kinds[ki], 3, 1.0);
        memcpy(b.uv, a.uv, a.ref.vertex_count * sizeof *a.uv);
        srm_optimize_stats s1, s2;
        run(&a, 1, 1, &s1);
        run(&b, 1, 2, &s2);
        fx_assert_same_uv(a.uv, b.uv, a.ref.vertex_count);
        assert_memory_equal(&s1.energy_final, &s2.energy_final, sizeof(double));
        assert_int_equal(s1.rejected_regions, s2.rejected_regions);
        assert_true(s1.lbfgs_iterations == s2.lbfgs_iterations);
        fx_free(&a);
        fx_free(&b);
    }
}

/* Flat torus, uniform weights: J = 0 exactly at the exact parameterization, which is the
 * strict minimizer of every region whose fixed vertices are exact. Perturbing the vertices
 * near one base vertex, two passes remove almost all of J and halve the largest distance to
 * the exact parameterization (the remaining error is smooth and decays slowly over further
 * passes, as for any local relaxation). */
static void test_flat_torus_restored(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_TORUS, 3, 1.0);
    fx_rng = 0x9E3779B97F4A7C15ull;
    for (uint32_t v = 0; v < fx.ref.vertex_count; v++)
        if (srm_atlas_dist(&fx.atlas, &fx.uv[v], 7) < 0.6)
            fx_perturb_vertex(&fx.uv[v], 0.25 / fx.ref.n);
    double err0 = fx_max_error(&fx);
    assert_true(err0 > 0.05 / fx.ref.n);
    srm_optimize_stats st;
    run(&fx, 2, 2, &st);
    double err = fx_max_error(&fx);
    if (!(st.energy_final < 0.01 * st.energy_initial) || !(err < 0.5 * err0))
        fail_msg("J %g -> %g, distance %g -> %g", st.energy_initial, st.energy_final, err0, err);
    assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
    fx_free(&fx);
}

static void test_flat_torus_exact_stays(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_TORUS, 3, 1.0);
    srm_optimize_stats st;
    run(&fx, 1, 1, &st);
    assert_true(st.energy_final <= st.energy_initial);
    assert_true(fx_max_error(&fx) < 1e-12);
    fx_free(&fx);
}

/* ---- allocation failures ---- */

static long fail_countdown = -1; /* fail the allocation when it reaches 0 */
static bool should_fail(void)
{
    if (fail_countdown < 0) return false;
    return fail_countdown-- == 0;
}
static void *hook_malloc(size_t size, void *user)
{
    (void)user;
    return should_fail() ? NULL : malloc(size);
}
static void *hook_realloc(void *ptr, size_t size, void *user)
{
    (void)user;
    return should_fail() ? NULL : realloc(ptr, size);
}
static void hook_free(void *ptr, void *user)
{
    (void)user;
    free(ptr);
}

/* Every allocation of a pass failing in turn: SRM_ERR_NOMEM with a message, no leak (ASan),
 * and the parameterization stays valid with J not above its initial value (region steps are
 * atomic). */
static void test_allocation_failures(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_PYRAMID, 2, 1.0);
    fx_perturb_all(&fx, 0.3);
    srm_uv *start = malloc(fx.ref.vertex_count * sizeof *start);
    memcpy(start, fx.uv, fx.ref.vertex_count * sizeof *start);
    double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
    const srm_allocator hooks = {hook_malloc, hook_realloc, hook_free, NULL};
    srm_set_allocator(&hooks);
    long n = 0;
    for (;; n++) {
        memcpy(fx.uv, start, fx.ref.vertex_count * sizeof *start);
        fail_countdown = n;
        srm_error err;
        srm_error_clear(&err);
        srm_optimize_options o = {1, 1, SRM_DEFAULT_STRETCH, SRM_DEFAULT_DENSITY};
        srm_status st = srm_param_optimize(&fx.topo, fx.input.positions, &fx.mvp, &fx.atlas, fx.uv,
                                           &o, NULL, &err);
        bool failed = fail_countdown < 0;
        fail_countdown = -1;
        if (!failed) {
            SRM_ASSERT_OK(st);
            break;
        }
        assert_int_equal(st, SRM_ERR_NOMEM);
        assert_true(err.message[0] != '\0');
        for (uint32_t v = 0; v < fx.topo.vertex_count; v++) {
            double sum = fx.uv[v].bary[0] + fx.uv[v].bary[1] + fx.uv[v].bary[2];
            SRM_ASSERT_NEAR(sum, 1.0, 1e-12);
        }
        assert_true(srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1) <= j0 * (1 + 1e-12));
        assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
    }
    srm_set_allocator(NULL);
    assert_true(n > 10);
    free(start);
    fx_free(&fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_pass_lowers_energy),
        cmocka_unit_test(test_one_pass_with_stretch_lowers_energy),
        cmocka_unit_test(test_more_passes_lower_more),
        cmocka_unit_test(test_zero_passes_change_nothing),
        cmocka_unit_test(test_threads_bit_identical),
        cmocka_unit_test(test_flat_torus_restored),
        cmocka_unit_test(test_flat_torus_exact_stays),
        cmocka_unit_test(test_allocation_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

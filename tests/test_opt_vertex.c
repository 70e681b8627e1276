/* Vertex regions Λ'_b (paper §4.3, DESIGN §5.5): the linear MVP solve in the plane of R_b
 * reproduces the exact parameterization of the flat torus (uniform weights: the exact values
 * satisfy the MVP system in the affine chart) after the region's free vertices were perturbed,
 * and on curved meshes a step never raises J nor flips a triangle. A vertex that no region of
 * the paper's schedule can free (its ring spans two faces of b's star that share no edge, and it
 * lies beyond Δ0) is freed by the region of b and restored with its neighbours. */
#include "test_opt_fixture.h"

/* Perturbs the vertices within dist < Δ0 of b whose ring is there too (the region's free
 * vertices) and returns how many. */
static uint32_t perturb_region(opt_fixture *fx, uint32_t b, double amp)
{
    uint32_t n = 0;
    double d0 = fx->atlas.params.delta0;
    srm_uv *orig = malloc(fx->ref.vertex_count * sizeof *orig);
    memcpy(orig, fx->uv, fx->ref.vertex_count * sizeof *orig);
    for (uint32_t v = 0; v < fx->ref.vertex_count; v++) {
        if (fx->mvp.start[v] == fx->mvp.start[v + 1]) continue;
        bool inside = srm_atlas_dist(&fx->atlas, &orig[v], b) < d0 - 2.0 / fx->ref.n;
        if (!inside) continue;
        fx_perturb_vertex(&fx->uv[v], amp);
        n++;
    }
    free(orig);
    return n;
}

static void test_flat_torus_solve_is_exact(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_TORUS, 4, 1.0);
    region_env env;
    env_init(&env, &fx);
    for (uint32_t b = 0; b < fx.base_topo.vertex_count; b += 6) {
        assert_true(perturb_region(&fx, b, 0.3 / fx.ref.n) > 10);
        assert_true(fx_max_error(&fx) > 0.02 / fx.ref.n);
        srm_opt_problem_index(&env.p);
        srm_region_result res;
        SRM_ASSERT_OK(srm_opt_vertex_region(&env.p, b, &env.ws, &res, NULL));
        assert_true(res.free_count > 10);
        assert_true(res.accepted);
        double err = fx_max_error(&fx);
        if (!(err < 1e-12)) fail_msg("base vertex %u: distance to the exact solution %g", b, err);
    }
    assert_true(srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1) < 1e-20);
    env_free(&env);
    fx_free(&fx);
}

static void test_steps_never_raise_energy(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_ICOSA, FX_PYRAMID};
    for (int ki = 0; ki < 3; ki++) {
        opt_fixture fx;
        fx_build(&fx, kinds[ki], 4, 1.0);
        fx_perturb_all(&fx, 0.3);
        region_env env;
        env_init(&env, &fx);
        uint32_t stepped = 0;
        for (uint32_t b = 0; b < fx.base_topo.vertex_count; b++) {
            double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
            srm_region_result res;
            SRM_ASSERT_OK(srm_opt_vertex_region(&env.p, b, &env.ws, &res, NULL));
            double j1 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
            assert_true(j1 <= j0 * (1 + 1e-12));
            stepped += res.accepted;
            if (res.accepted) assert_true(res.energy_after <= res.energy_before);
            assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
            srm_opt_problem_index(&env.p);
        }
        assert_true(stepped > 0);
        for (uint32_t v = 0; v < fx.topo.vertex_count; v++)
            assert_int_equal(env.ws.local[v], SRM_NONE);
        env_free(&env);
        fx_free(&fx);
    }
}

/* Moves one vertex of b's star, beyond Δ0 from b, two fan faces further round b (rotated by
 * 2·2π/6 in the affine chart of the flat torus): its ring stays behind, in faces that share no
 * edge with its new face, so no closed diamond and no Λ'_c holds it with its ring, and the
 * same holds for its neighbours, whose rings now contain it. */
static uint32_t displace_two_faces(opt_fixture *fx, uint32_t b)
{
    const double PI = 3.14159265358979323846, d0 = fx->atlas.params.delta0;
    for (uint32_t v = 0; v < fx->ref.vertex_count; v++) {
        double r[2];
        if (fx->mvp.start[v] == fx->mvp.start[v + 1] || !srm_uv_in_chart(fx->atlas.tri, &fx->uv[v], b))
            continue;
        double d = srm_atlas_dist(&fx->atlas, &fx->uv[v], b);
        if (d < d0 + 0.1 || d > d0 + 0.2) continue;
        srm_chart_map(&fx->atlas, b, &fx->uv[v], r);
        const double a = 2.0 * (2.0 * PI / 6.0), c = cos(a), s = sin(a);
        const double q[2] = {c * r[0] - s * r[1], s * r[0] + c * r[1]};
        srm_chart_unmap(&fx->atlas, b, q, &fx->uv[v]);
        srm_uv_normalize(&fx->uv[v]);
        return v;
    }
    fail_msg("no vertex of base vertex %u's star at distance %g..%g", b, d0 + 0.1, d0 + 0.2);
    return SRM_NONE;
}

static void test_vertex_out_of_every_paper_region_is_restored(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_TORUS, 4, 1.0);
    region_env env;
    env_init(&env, &fx);
    const uint32_t b = 7;
    uint32_t v = displace_two_faces(&fx, b);
    assert_true(fx_max_error(&fx) > 0.5);
    srm_opt_problem_index(&env.p);
    /* no edge region frees it: their steps (on a copy) leave it where it is */
    const size_t nv = fx.ref.vertex_count;
    srm_uv *saved = malloc(nv * sizeof *saved), moved = fx.uv[v];
    memcpy(saved, fx.uv, nv * sizeof *saved);
    for (uint32_t e = 0; e < fx.base_topo.edge_count; e++) {
        srm_region_result res;
        SRM_ASSERT_OK(srm_opt_edge_region(&env.p, e, &env.ws, &res, NULL));
        srm_opt_problem_index(&env.p);
    }
    fx_assert_same_uv(&fx.uv[v], &moved, 1);
    memcpy(fx.uv, saved, nv * sizeof *saved);
    free(saved);
    srm_opt_problem_index(&env.p);
    srm_region_result res;
    SRM_ASSERT_OK(srm_opt_vertex_region(&env.p, b, &env.ws, &res, NULL));
    assert_true(res.accepted);
    double err = fx_max_error(&fx);
    if (!(err < 1e-9)) fail_msg("vertex %u: distance to the exact solution %g after the region step", v, err);
    assert_true(srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1) < 1e-18);
    env_free(&env);
    fx_free(&fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_torus_solve_is_exact),
        cmocka_unit_test(test_steps_never_raise_energy),
        cmocka_unit_test(test_vertex_out_of_every_paper_region_is_restored),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

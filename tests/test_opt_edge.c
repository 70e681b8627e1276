/* Edge-diamond regions (paper §4.3, Appendix A; DESIGN §5.5): the analytic gradient of F
 * against central finite differences for h = 0, 0.5, 1 on base meshes of valence 4, 5 and with
 * boundary edges, without and with the stretch term; F is exactly the part of J that depends
 * on the free vertices; F is +∞ outside the diamond; a region step never raises F or J and
 * never flips; on the flat torus with uniform weights a perturbed diamond is restored to the
 * exact parameterization. The stretch term alone: 0 with zero gradient at the centre of a
 * regular hexagon, positive elsewhere, +∞ once a face turns over; a step with it leaves a
 * squeezed fan less stretched than a step with F alone, and neither raises J. */
#include "test_opt_fixture.h"

/* max_i |g_i − fd_i| / max_i |g_i| over a random point near y0. */
static double gradient_error(srm_edge_region *r, double amp)
{
    uint32_t n = 2 * r->free_count;
    double *y = malloc(n * sizeof *y), *g = malloc(n * sizeof *g);
    for (uint32_t i = 0; i < n; i++)
        y[i] = r->y0[i];
    /* a random point near y0, kept in the diamond */
    for (uint32_t i = 0; i < r->free_count; i++) {
        double t[2] = {y[2 * i] + amp * (2 * fx_rnd() - 1),
                       y[2 * i + 1] + amp * (2 * fx_rnd() - 1)};
        if (srm_diamond_contains(&r->d, t, -1e-3)) y[2 * i] = t[0], y[2 * i + 1] = t[1];
    }
    double f = srm_edge_region_energy(r, y, g);
    assert_true(isfinite(f) && f > 0.0);
    double gmax = 0.0, emax = 0.0;
    for (uint32_t i = 0; i < n; i++)
        gmax = fmax(gmax, fabs(g[i]));
    const double step = 1e-6;
    for (uint32_t i = 0; i < n; i++) {
        double yi = y[i];
        y[i] = yi + step;
        double fp = srm_edge_region_energy(r, y, NULL);
        y[i] = yi - step;
        double fm = srm_edge_region_energy(r, y, NULL);
        y[i] = yi;
        emax = fmax(emax, fabs((fp - fm) / (2 * step) - g[i]));
    }
    free(y);
    free(g);
    return emax / gmax;
}

static void test_gradient_matches_finite_differences(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_ICOSA, FX_PYRAMID};
    const double hs[] = {0.0, 0.5, 1.0};
    for (int ki = 0; ki < 3; ki++)
        for (int hi = 0; hi < 3; hi++)
            for (int si = 0; si < 2; si++) {
            opt_fixture fx;
            fx_build(&fx, kinds[ki], 3, hs[hi]);
            fx_perturb_all(&fx, 0.3);
            region_env env;
            env_init_stretch(&env, &fx, si ? 3.0 : 0.0);
            uint32_t boundary_seen = 0;
            for (uint32_t e = 0; e < fx.base_topo.edge_count; e++) {
                srm_edge_region r;
                SRM_ASSERT_OK(srm_edge_region_build(&r, &env.p, e, &env.ws, NULL));
                assert_true(r.free_count > 0);
                assert_true(si ? r.stretch_count > 0 : r.stretch_count == 0);
                boundary_seen += srm_diamond_is_boundary(&r.d);
                double err = gradient_error(&r, 0.2 / fx.ref.n);
                if (!(err < 1e-6))
                    fail_msg("kind %d h %g stretch %d edge %u: relative gradient error %g", ki,
                             hs[hi], si, e, err);
                srm_edge_region_free(&r);
            }
            if (kinds[ki] == FX_PYRAMID) assert_true(boundary_seen > 0);
            env_free(&env);
            fx_free(&fx);
        }
}

/* F(y) − F(y0) equals the change of the whole J when the free vertices are moved to y. */
static void test_energy_is_the_dependent_part_of_J(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_ICOSA, 3, 1.0);
    fx_perturb_all(&fx, 0.3);
    region_env env;
    env_init(&env, &fx);
    for (uint32_t e = 0; e < fx.base_topo.edge_count; e += 7) {
        srm_edge_region r;
        SRM_ASSERT_OK(srm_edge_region_build(&r, &env.p, e, &env.ws, NULL));
        uint32_t n = r.free_count;
        double *y = malloc(2 * n * sizeof *y);
        srm_uv *old = malloc(n * sizeof *old);
        for (uint32_t i = 0; i < n; i++) {
            y[2 * i] = r.y0[2 * i] + 0.1 / fx.ref.n * (2 * fx_rnd() - 1);
            y[2 * i + 1] = r.y0[2 * i + 1] + 0.1 / fx.ref.n * (2 * fx_rnd() - 1);
            if (!srm_diamond_contains(&r.d, y + 2 * i, -1e-3))
                y[2 * i] = r.y0[2 * i], y[2 * i + 1] = r.y0[2 * i + 1];
        }
        double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
        double f0 = srm_edge_region_energy(&r, r.y0, NULL),
               f1 = srm_edge_region_energy(&r, y, NULL);
        for (uint32_t i = 0; i < n; i++) {
            old[i] = fx.uv[r.free_vertex[i]];
            assert_true(srm_diamond_from_y(&r.d, y + 2 * i, &fx.uv[r.free_vertex[i]]));
        }
        double j1 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
        SRM_ASSERT_NEAR(f1 - f0, j1 - j0, 1e-10 * j0);
        assert_true(f1 != f0);
        for (uint32_t i = 0; i < n; i++)
            fx.uv[r.free_vertex[i]] = old[i];
        free(y);
        free(old);
        srm_edge_region_free(&r);
    }
    env_free(&env);
    fx_free(&fx);
}

static void test_outside_is_infinite(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_OCTA, 3, 1.0);
    region_env env;
    env_init(&env, &fx);
    srm_edge_region r;
    SRM_ASSERT_OK(srm_edge_region_build(&r, &env.p, 0, &env.ws, NULL));
    double *y = malloc(2 * r.free_count * sizeof *y);
    memcpy(y, r.y0, 2 * r.free_count * sizeof *y);
    assert_true(isfinite(srm_edge_region_energy(&r, y, NULL)));
    y[0] = 0.8; /* beyond |y1| + |y2|/√3 ≤ ½ */
    y[1] = 0.0;
    assert_true(srm_edge_region_energy(&r, y, NULL) == INFINITY);
    free(y);
    srm_edge_region_free(&r);
    env_free(&env);
    fx_free(&fx);
}

/* Every region step: F and J never rise, nothing flips, vertices stay valid. */
static void test_steps_never_raise_energy(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_PYRAMID};
    for (int ki = 0; ki < 2; ki++) {
        opt_fixture fx;
        fx_build(&fx, kinds[ki], 3, 1.0);
        fx_perturb_all(&fx, 0.3);
        assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
        region_env env;
        env_init(&env, &fx);
        uint32_t improved = 0;
        for (uint32_t e = 0; e < fx.base_topo.edge_count; e++) {
            double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
            srm_region_result res;
            SRM_ASSERT_OK(srm_opt_edge_region(&env.p, e, &env.ws, &res, NULL));
            double j1 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
            assert_true(j1 <= j0 * (1 + 1e-12));
            assert_true(res.energy_after <= res.energy_before);
            improved += res.accepted;
            assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
            srm_opt_problem_index(&env.p);
        }
        assert_true(improved > 0);
        for (uint32_t v = 0; v < fx.topo.vertex_count; v++)
            assert_int_equal(env.ws.local[v], SRM_NONE);
        env_free(&env);
        fx_free(&fx);
    }
}

static const double PI = 3.14159265358979323846;

/* One face, all corners fixed: the domain triangle (0,0), (1,0), (0,1) onto the surface
 * triangle (0,0,0), (k,0,0), (0,1/k,0), a stretch by k and a squeeze by 1/k that keeps the area.
 * Its singular values are Γ = k, γ = 1/k, so the term is c / (2 A_f) · (Γ² + γ²) with A_f = 1/2:
 * c (k² + 1/k²). An area-only term would be the same for every k; the L2 stretch grows with
 * the shear, and is 2c, its minimum, for the conformal k = 1. */
static void test_stretch_of_an_area_preserving_shear(void **state)
{
    (void)state;
    const double c = 0.7;
    for (double k = 1.0; k <= 4.0; k *= 2.0) {
        const double x[3][3] = {{0, 0, 0}, {k, 0, 0}, {0, 1.0 / k, 0}};
        const uint32_t corners[3] = {0, 1, 2};
        srm_stretch_face f;
        memset(&f, 0, sizeof f);
        srm_stretch_face_set(&f, c, &x[0][0], corners);
        const double y[3][2] = {{0, 0}, {1, 0}, {0, 1}};
        for (int j = 0; j < 3; j++) {
            f.var[j] = SRM_NONE;
            f.y[j][0] = y[j][0];
            f.y[j][1] = y[j][1];
        }
        SRM_ASSERT_NEAR(srm_stretch_energy(&f, 1, 0.0, NULL, NULL), c * (k * k + 1.0 / (k * k)), 1e-12);
    }
}

/* Six faces of equal weight around one free vertex, ring on the unit hexagon; on the surface
 * the same hexagon in the plane z = 1 (an isometry at the centre). */
static void hexagon_fan(srm_stretch_face f[6])
{
    double x[7][3] = {{0.0, 0.0, 1.0}};
    for (int k = 0; k < 6; k++)
        x[k + 1][0] = cos(k * PI / 3), x[k + 1][1] = sin(k * PI / 3), x[k + 1][2] = 1.0;
    for (int k = 0; k < 6; k++) {
        f[k].var[0] = 0;
        f[k].var[1] = f[k].var[2] = SRM_NONE;
        for (int j = 0; j < 2; j++) {
            f[k].y[1 + j][0] = x[1 + (k + j) % 6][0];
            f[k].y[1 + j][1] = x[1 + (k + j) % 6][1];
        }
        const uint32_t corners[3] = {0, 1 + (uint32_t)k, 1 + (uint32_t)(k + 1) % 6};
        srm_stretch_face_set(&f[k], 0.7, &x[0][0], corners);
    }
}

/* At the hexagon's centre every face is conformal with the same c_f / d_f, where AM–GM and
 * Cauchy–Schwarz are both tight: the term equals its floor (0) and is stationary; anywhere else
 * inside it is positive and grows towards the rim (the barrier); past a side a face turns over
 * and the term is +∞. */
static void test_stretch_term_on_hexagon(void **state)
{
    (void)state;
    srm_stretch_face f[6];
    hexagon_fan(f);
    double centre[2] = {0.0, 0.0}, g[2] = {0.0, 0.0};
    double floor = srm_stretch_floor(f, 6, centre);
    SRM_ASSERT_NEAR(floor, pow(6 * sqrt(0.7), 2) / (6 * sqrt(3) / 4), 1e-12);
    SRM_ASSERT_NEAR(srm_stretch_energy(f, 6, floor, centre, g), 0.0, 1e-12);
    SRM_ASSERT_NEAR(g[0], 0.0, 1e-12);
    SRM_ASSERT_NEAR(g[1], 0.0, 1e-12);
    /* rays towards the middle of a side (π/6, length √3/2) and towards corners (0, 2π/3, 1) */
    const double angle[3] = {PI / 6, 0.0, 2 * PI / 3}, reach[3] = {0.866, 1.0, 1.0};
    for (int r = 0; r < 3; r++) {
        double last = 0.0;
        for (int i = 1; i <= 9; i++) {
            double t = 0.1 * reach[r] * i, y[2] = {t * cos(angle[r]), t * sin(angle[r])};
            double gy[2] = {0, 0}, e = srm_stretch_energy(f, 6, floor, y, gy);
            assert_true(e > last);
            assert_true(gy[0] * y[0] + gy[1] * y[1] > 0.0); /* the gradient points outwards */
            last = e;
        }
    }
    double out[2] = {cos(PI / 6), sin(PI / 6)}; /* beyond that side, at distance √3/2 */
    assert_true(srm_stretch_energy(f, 6, floor, out, NULL) == INFINITY);
}

/* The stretch term of edge e's region under env, without subtracting its floor. */
static double stretch_cost(region_env *env, uint32_t e)
{
    srm_opt_problem_index(&env->p);
    srm_edge_region r;
    SRM_ASSERT_OK(srm_edge_region_build(&r, &env->p, e, &env->ws, NULL));
    double s = srm_stretch_energy(r.stretch, r.stretch_count, 0.0, r.y0, NULL);
    srm_edge_region_free(&r);
    return s;
}

typedef struct edge_cost_ctx {
    region_env *env; /* with the stretch term */
    uint32_t e;
} edge_cost_ctx;

static double edge_stretch_now(void *ctx)
{
    edge_cost_ctx *c = ctx;
    return stretch_cost(c->env, c->e);
}

/* A fan squeezed against one side: a step with the stretch term (F + S) ends with a lower S
 * than a step with the paper's F alone (at the two minima F + S ≤ F' + S' and F' ≤ F, so
 * S ≤ S'), and neither raises J (the acceptance test is the paper's). */
static void test_stretch_step_spreads_squeezed_fan(void **state)
{
    (void)state;
    const uint32_t e = 5;
    opt_fixture fx;
    fx_build(&fx, FX_ICOSA, 3, 1.0);
    region_env with, without;
    env_init_stretch(&with, &fx, 3.0);
    env_init_stretch(&without, &fx, 0.0);
    srm_edge_region r;
    SRM_ASSERT_OK(srm_edge_region_build(&r, &with.p, e, &with.ws, NULL));
    assert_true(r.free_count > 0 && r.stretch_count > 0);
    /* move free vertex 0 nine tenths of the way to a ring neighbour (inside its star: no flip) */
    double target[2] = {0.0, 0.0}, tmp[3][2];
    bool found = false;
    for (uint32_t i = 0; i < r.stretch_count && !found; i++)
        for (int k = 0; k < 3 && !found; k++)
            if (r.stretch[i].var[k] == 0) {
                srm_stretch_area2(&r.stretch[i], r.y0, tmp);
                target[0] = tmp[(k + 1) % 3][0], target[1] = tmp[(k + 1) % 3][1];
                found = true;
            }
    assert_true(found);
    double y[2] = {r.y0[0] + 0.9 * (target[0] - r.y0[0]), r.y0[1] + 0.9 * (target[1] - r.y0[1])};
    assert_true(srm_diamond_from_y(&r.d, y, &fx.uv[r.free_vertex[0]]));
    srm_uv_normalize(&fx.uv[r.free_vertex[0]]);
    srm_edge_region_free(&r);
    edge_cost_ctx ctx = {&with, e};
    check_squeeze_relieved(&fx, &without, &with, srm_opt_edge_region, e, edge_stretch_now, &ctx);
    env_free(&with);
    env_free(&without);
    fx_free(&fx);
}

/* Flat torus, uniform weights: the exact parameterization is the unique minimizer of every
 * region (its fixed vertices pin it), so a perturbed diamond comes back to it. */
static void test_flat_torus_diamond_restored(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_TORUS, 3, 1.0);
    region_env env;
    env_init(&env, &fx);
    srm_edge_region r;
    SRM_ASSERT_OK(srm_edge_region_build(&r, &env.p, 3, &env.ws, NULL));
    for (uint32_t i = 0; i < r.free_count; i++)
        fx_perturb_vertex(&fx.uv[r.free_vertex[i]], 0.3 / fx.ref.n);
    srm_edge_region_free(&r);
    double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
    assert_true(fx_max_error(&fx) > 0.02 / fx.ref.n);
    srm_region_result res;
    SRM_ASSERT_OK(srm_opt_edge_region(&env.p, 3, &env.ws, &res, NULL));
    assert_true(res.accepted);
    double j1 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
    assert_true(j1 < 1e-6 * j0);
    double err = fx_max_error(&fx);
    if (!(err < 1e-3 / fx.ref.n)) fail_msg("distance to the exact parameterization %g", err);
    env_free(&env);
    fx_free(&fx);
}

/* The exact flat torus is a minimum already: a step changes nothing. */
static void test_flat_torus_exact_stays(void **state)
{
    (void)state;
    opt_fixture fx;
    fx_build(&fx, FX_TORUS, 3, 0.5);
    region_env env;
    env_init(&env, &fx);
    for (uint32_t e = 0; e < fx.base_topo.edge_count; e++) {
        srm_region_result res;
        SRM_ASSERT_OK(srm_opt_edge_region(&env.p, e, &env.ws, &res, NULL));
    }
    assert_true(fx_max_error(&fx) < 1e-12);
    env_free(&env);
    fx_free(&fx);
}


/* The preconditioner changes the path, not the problem: from the same start, one sweep over
 * the edge regions with it and one without never raise J, end at about the same J, and with it
 * L-BFGS needs fewer iterations. */
static void test_preconditioner_changes_path_not_problem(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_PYRAMID};
    for (int ki = 0; ki < 2; ki++)
        for (int si = 0; si < 2; si++) {
            double j_end[2];
            uint64_t iterations[2] = {0, 0};
            for (int plain = 0; plain < 2; plain++) {
                opt_fixture fx;
                fx_build(&fx, kinds[ki], 4, 1.0);
                fx_rng = 0x9E3779B97F4A7C15ull; /* the same start for both */
                fx_perturb_all(&fx, 0.3);
                region_env env;
                env_init_stretch(&env, &fx, si ? 3.0 : 0.0);
                env.p.plain_lbfgs = plain;
                for (uint32_t e = 0; e < fx.base_topo.edge_count; e++) {
                    double j0 = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
                    srm_region_result res;
                    SRM_ASSERT_OK(srm_opt_edge_region(&env.p, e, &env.ws, &res, NULL));
                    assert_true(srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1) <= j0 * (1 + 1e-12));
                    iterations[plain] += (uint64_t)res.iterations;
                    srm_opt_problem_index(&env.p);
                }
                assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
                j_end[plain] = srm_energy(&fx.mvp, &fx.atlas, fx.uv, 1);
                env_free(&env);
                fx_free(&fx);
            }
            /* seen: J within −0.1 % and +3.7 %, 9 to 14 times fewer iterations without the
             * stretch term, 1.5 with it */
            assert_true(j_end[0] <= 1.05 * j_end[1]);
            assert_true(3 * iterations[0] < 2 * iterations[1]);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gradient_matches_finite_differences),
        cmocka_unit_test(test_energy_is_the_dependent_part_of_J),
        cmocka_unit_test(test_outside_is_infinite),
        cmocka_unit_test(test_steps_never_raise_energy),
        cmocka_unit_test(test_stretch_of_an_area_preserving_shear),
        cmocka_unit_test(test_stretch_term_on_hexagon),
        cmocka_unit_test(test_stretch_step_spreads_squeezed_fan),
        cmocka_unit_test(test_flat_torus_diamond_restored),
        cmocka_unit_test(test_flat_torus_exact_stays),
        cmocka_unit_test(test_preconditioner_changes_path_not_problem),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

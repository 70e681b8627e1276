/* Vertex regions Λ'_b (paper §4.3, DESIGN §5.5): the linear MVP solve in the plane of R_b
 * reproduces the exact parameterization of the flat torus (uniform weights: the exact values
 * satisfy the MVP system in the affine chart) after the region's free vertices were perturbed,
 * and on curved meshes a step never raises J nor flips a triangle, with the stretch term too. A
 * vertex that no region of the paper's schedule can free (its ring spans two faces of b's star that
 * share no edge, and it lies beyond Δ0) is freed by the region of b and restored with its
 * neighbours. The stretch term: its gradient matches finite differences, and a step with it spreads
 * a squeezed vertex further than the mean-value solve alone. */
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
    for (int ki = 0; ki < 6; ki++) {
        opt_fixture fx;
        fx_build(&fx, kinds[ki % 3], 4, 1.0);
        fx_perturb_all(&fx, 0.3);
        region_env env;
        env_init_stretch(&env, &fx, ki < 3 ? 0.0 : SRM_DEFAULT_STRETCH);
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

/* ---- the stretch term (opt_vertex_stretch.c) ---- */

/* The stretch term of b's region over the vertices within radius of b whose ring lies in b's
 * star (members: every vertex in the star), with x the R_b images of those free vertices. */
typedef struct vstretch_case {
    srm_vertex_stretch vs;
    uint32_t *local, *var, *free_vertex, n;
    double *x;
} vstretch_case;

static void vstretch_build(vstretch_case *c, opt_fixture *fx, region_env *env, uint32_t b,
                           double radius)
{
    const uint32_t nv = fx->topo.vertex_count;
    c->local = malloc(nv * sizeof *c->local);
    c->var = malloc(nv * sizeof *c->var);
    c->free_vertex = malloc(nv * sizeof *c->free_vertex);
    c->x = malloc(2 * nv * sizeof *c->x);
    uint32_t members = 0;
    c->n = 0;
    for (uint32_t v = 0; v < nv; v++)
        c->local[v] = srm_uv_in_chart(fx->atlas.tri, &fx->uv[v], b) ? members++ : SRM_NONE;
    for (uint32_t v = 0; v < nv; v++) {
        if (c->local[v] == SRM_NONE) continue;
        bool free_v = fx->mvp.start[v] < fx->mvp.start[v + 1] &&
                      srm_atlas_dist(&fx->atlas, &fx->uv[v], b) < radius;
        for (uint32_t j = fx->mvp.start[v]; j < fx->mvp.start[v + 1] && free_v; j++)
            free_v = c->local[fx->mvp.nbr[j]] != SRM_NONE;
        c->var[c->local[v]] = free_v ? c->n : SRM_NONE;
        if (!free_v) continue;
        assert_true(srm_chart_map(&fx->atlas, b, &fx->uv[v], c->x + 2 * (size_t)c->n));
        c->free_vertex[c->n++] = v;
    }
    assert_true(
        srm_vertex_stretch_build(&c->vs, &env->p, b, c->local, c->var, c->free_vertex, c->n));
}

static void vstretch_free(vstretch_case *c)
{
    srm_vertex_stretch_free(&c->vs);
    free(c->local);
    free(c->var);
    free(c->free_vertex);
    free(c->x);
}

/* The analytic gradient of S − floor against central differences, in the plane of R_b, near
 * the region's start on perturbed octahedra, icosahedra and pyramids (valences 4 and 5, and
 * boundary base vertices, whose R_b is a half plane), for h = 0, 0.5, 1; at the start itself
 * the energy lays each face out as the build did. */
static void test_stretch_gradient_matches_finite_differences(void **state)
{
    (void)state;
    const fx_kind kinds[] = {FX_OCTA, FX_ICOSA, FX_PYRAMID};
    const double hs[] = {0.0, 0.5, 1.0};
    for (int ki = 0; ki < 3; ki++)
        for (int hi = 0; hi < 3; hi++) {
            opt_fixture fx;
            fx_build(&fx, kinds[ki], 3, hs[hi]);
            fx_perturb_all(&fx, 0.2);
            region_env env;
            env_init_stretch(&env, &fx, SRM_DEFAULT_STRETCH);
            for (uint32_t b = 0; b < fx.base_topo.vertex_count; b++) {
                vstretch_case c;
                vstretch_build(&c, &fx, &env, b, fx.atlas.params.delta0);
                assert_true(c.n > 0 && c.vs.count > 0);
                /* at the start the per-unknown turns reproduce the build's layout of every face
                 * (srm_chart_to_domain with the face's own reference angle, kept in y) */
                double laid_out = -c.vs.floor;
                for (uint32_t i = 0; i < c.vs.count; i++) {
                    double y[3][2];
                    memcpy(y, c.vs.face[i].y, sizeof y);
                    laid_out += srm_stretch_face_energy(&c.vs.face[i], y, NULL);
                }
                SRM_ASSERT_NEAR(srm_vertex_stretch_energy(&c.vs, c.x, NULL), laid_out,
                                1e-9 * (fabs(laid_out) + c.vs.floor));
                uint32_t m = 2 * c.n;
                for (uint32_t i = 0; i < m; i++)
                    c.x[i] += 0.05 / fx.ref.n * (2 * fx_rnd() - 1);
                double *g = calloc(m, sizeof *g), gmax = 0.0, emax = 0.0;
                double f = srm_vertex_stretch_energy(&c.vs, c.x, g);
                assert_true(isfinite(f));
                for (uint32_t i = 0; i < m; i++)
                    gmax = fmax(gmax, fabs(g[i]));
                const double step = 1e-7;
                for (uint32_t i = 0; i < m; i++) {
                    double xi = c.x[i];
                    c.x[i] = xi + step;
                    double fp = srm_vertex_stretch_energy(&c.vs, c.x, NULL);
                    c.x[i] = xi - step;
                    double fm = srm_vertex_stretch_energy(&c.vs, c.x, NULL);
                    c.x[i] = xi;
                    emax = fmax(emax, fabs((fp - fm) / (2 * step) - g[i]));
                }
                if (!(gmax > 0.0 && emax < 1e-6 * gmax))
                    fail_msg("kind %d h %g base vertex %u: gradient error %g of %g", ki, hs[hi], b,
                             emax, gmax);
                free(g);
                vstretch_free(&c);
            }
            env_free(&env);
            fx_free(&fx);
        }
}

/* S − floor over c's faces (its floor fixed) with its free vertices where they are now. */
static double stretch_now(vstretch_case *c, const opt_fixture *fx, uint32_t b)
{
    for (uint32_t i = 0; i < c->n; i++)
        assert_true(srm_chart_map(&fx->atlas, b, &fx->uv[c->free_vertex[i]], c->x + 2 * (size_t)i));
    return srm_vertex_stretch_energy(&c->vs, c->x, NULL);
}

typedef struct vertex_cost_ctx {
    vstretch_case *c;
    const opt_fixture *fx;
    uint32_t b;
} vertex_cost_ctx;

static double vertex_stretch_now(void *ctx)
{
    vertex_cost_ctx *v = ctx;
    return stretch_now(v->c, v->fx, v->b);
}

/* A vertex near b squeezed toward a ring neighbour: a step with the stretch term ends less
 * stretched than the paper's mean-value solve alone (at the minima Q + S ≤ S' with Q' = 0), which
 * is less stretched than the squeeze; neither raises J. */
static void test_stretch_step_spreads_squeezed_vertex(void **state)
{
    (void)state;
    const uint32_t b = 3;
    opt_fixture fx;
    fx_build(&fx, FX_ICOSA, 3, 1.0);
    region_env with, without;
    env_init_stretch(&with, &fx, SRM_DEFAULT_STRETCH);
    env_init_stretch(&without, &fx, 0.0);
    uint32_t v = SRM_NONE;
    for (uint32_t w = 0; w < fx.ref.vertex_count && v == SRM_NONE; w++) {
        double d = srm_atlas_dist(&fx.atlas, &fx.uv[w], b);
        if (fx.mvp.start[w] < fx.mvp.start[w + 1] && d > 0.15 && d < 0.3) v = w;
    }
    assert_true(v != SRM_NONE);
    double r[2], q[2];
    const srm_uv *nb = &fx.uv[fx.mvp.nbr[fx.mvp.start[v]]];
    assert_true(srm_chart_map(&fx.atlas, b, &fx.uv[v], r) && srm_chart_map(&fx.atlas, b, nb, q));
    const double t[2] = {r[0] + 0.85 * (q[0] - r[0]), r[1] + 0.85 * (q[1] - r[1])};
    srm_chart_unmap(&fx.atlas, b, t, &fx.uv[v]);
    srm_uv_normalize(&fx.uv[v]);
    assert_int_equal(srm_count_chart_flips(&fx.topo, &fx.atlas, fx.uv), 0);
    vstretch_case c; /* every vertex a region step of b can move is free in it */
    vstretch_build(&c, &fx, &with, b, INFINITY);
    vertex_cost_ctx ctx = {&c, &fx, b};
    check_squeeze_relieved(&fx, &without, &with, srm_opt_vertex_region, b, vertex_stretch_now,
                           &ctx);
    vstretch_free(&c);
    env_free(&with);
    env_free(&without);
    fx_free(&fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_torus_solve_is_exact),
        cmocka_unit_test(test_steps_never_raise_energy),
        cmocka_unit_test(test_vertex_out_of_every_paper_region_is_restored),
        cmocka_unit_test(test_stretch_gradient_matches_finite_differences),
        cmocka_unit_test(test_stretch_step_spreads_squeezed_vertex),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

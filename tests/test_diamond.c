/* Edge-diamond regions (DESIGN §5.5): the closed-form charts ζ_k against the generic
 * R_{b_k}(ξ⁻¹(y)) on every diamond of many base meshes (boundary edges, valences 3…10), their
 * Jacobians and the weight gradients against central finite differences for h = 0, 0.5, 1, and
 * the hinge map ξ. */
#include "testutil.h"

#include <math.h>

#include "param/param.h"

#include "test_base_meshes.h"

/* A random point of the diamond: a random face, random barycentrics. */
static void random_point(const srm_diamond *d, srm_uv *s)
{
    unsigned j = srm_diamond_is_boundary(d) || rnd() < 0.5 ? 0 : 1;
    s->face = d->face[j];
    rnd_bary(s->bary);
}

/* ζ_k(ξ(s)) = R_{b_k}(s) wherever b_k's chart holds s. */
static void check_zeta_at(const srm_diamond *d, const srm_atlas *a, const srm_uv *s,
                          uint32_t *count)
{
    double y[2];
    assert_true(srm_diamond_to_y(d, a, s, y));
    for (unsigned k = 0; k < 4; k++) {
        if (d->b[k] == SRM_NONE) continue;
        bool in_face = srm_face_corner(a->tri, s->face, d->b[k]) < 3;
        bool on_edge = fabs(y[1]) < 1e-15;
        if (!in_face && !on_edge) {
            assert_false(srm_diamond_corner_covers(d, k, y, 0.0));
            continue;
        }
        if (!srm_diamond_corner_covers(d, k, y, 1e-15))
            fail_msg("corner %u should cover y = (%g, %g)", k, y[0], y[1]);
        double z[2], r[2];
        srm_diamond_zeta(d, k, y, z, NULL);
        assert_true(srm_chart_map(a, d->b[k], s, r));
        if (!(fabs(z[0] - r[0]) <= 1e-12 && fabs(z[1] - r[1]) <= 1e-12))
            fail_msg("zeta_%u(%g, %g) = (%.17g, %.17g) but R_b = (%.17g, %.17g) (edge %u, he %u)",
                     k, y[0], y[1], z[0], z[1], r[0], r[1], d->edge, d->he);
        (*count)++;
    }
}

static void test_zeta_matches_chart(void **state)
{
    (void)state;
    uint32_t count = 0, boundary = 0;
    for (unsigned hi = 0; hi < 3; hi++) {
        base bs[MAX_BASES];
        uint32_t nb = make_all(bs, H_VALUES[hi]);
        for (uint32_t i = 0; i < nb; i++) {
            const srm_atlas *a = &bs[i].atlas;
            for (uint32_t he = 0; he < 3 * a->face_count; he++) {
                srm_diamond d;
                SRM_ASSERT_OK(srm_diamond_init(&d, a, he, NULL));
                boundary += srm_diamond_is_boundary(&d);
                for (int s = 0; s < 40; s++) {
                    srm_uv p;
                    random_point(&d, &p);
                    check_zeta_at(&d, a, &p, &count);
                }
                /* points on e, given in t1 and (if any) t2, and the corners */
                for (int s = 0; s < 5; s++) {
                    double t = s == 0 ? 0.0 : s == 1 ? 1.0 : rnd();
                    for (unsigned j = 0; j < (srm_diamond_is_boundary(&d) ? 1u : 2u); j++) {
                        srm_uv p = {d.face[j], {0, 0, 0}};
                        for (unsigned c = 0; c < 3; c++) {
                            unsigned k = d.corner_k[j][c];
                            p.bary[c] = k == 0 ? 1 - t : k == 1 ? t : 0.0;
                        }
                        check_zeta_at(&d, a, &p, &count);
                    }
                }
            }
        }
        free_all(bs, nb);
    }
    assert_true(count > 100000);
    assert_true(boundary > 50);
}

/* Relative Frobenius error of a 2×2 Jacobian against central differences. */
static double jacobian_error(const srm_diamond *d, unsigned k, const double y[2])
{
    double z[2], jac[2][2], fd[2][2];
    srm_diamond_zeta(d, k, y, z, jac);
    const double e = 1e-6;
    for (int j = 0; j < 2; j++) {
        double yp[2] = {y[0], y[1]}, ym[2] = {y[0], y[1]}, zp[2], zm[2];
        yp[j] += e;
        ym[j] -= e;
        srm_diamond_zeta(d, k, yp, zp, NULL);
        srm_diamond_zeta(d, k, ym, zm, NULL);
        fd[0][j] = (zp[0] - zm[0]) / (2 * e);
        fd[1][j] = (zp[1] - zm[1]) / (2 * e);
    }
    double num = 0, den = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            num += (jac[i][j] - fd[i][j]) * (jac[i][j] - fd[i][j]);
            den += jac[i][j] * jac[i][j];
        }
    return sqrt(num / den);
}

static void test_zeta_jacobian(void **state)
{
    (void)state;
    double worst = 0;
    uint32_t count = 0;
    for (unsigned hi = 0; hi < 3; hi++) {
        base bs[MAX_BASES];
        uint32_t nb = make_all(bs, H_VALUES[hi]);
        for (uint32_t i = 0; i < nb; i++) {
            const srm_atlas *a = &bs[i].atlas;
            for (uint32_t he = 0; he < 3 * a->face_count; he++) {
                srm_diamond d;
                SRM_ASSERT_OK(srm_diamond_init(&d, a, he, NULL));
                for (int s = 0; s < 10; s++) {
                    srm_uv p;
                    double y[2];
                    random_point(&d, &p);
                    assert_true(srm_diamond_to_y(&d, a, &p, y));
                    for (unsigned k = 0; k < 4; k++) {
                        if (!srm_diamond_corner_covers(&d, k, y, 0.0)) continue;
                        const double *c = srm_diamond_corner_y[k];
                        if (hypot(y[0] - c[0], y[1] - c[1]) < 0.05) continue; /* singular corner */
                        double err = jacobian_error(&d, k, y);
                        if (err > worst) worst = err;
                        if (!(err < 1e-6))
                            fail_msg("h = %g, corner %u, y = (%g, %g): relative Jacobian error %g",
                                     H_VALUES[hi], k, y[0], y[1], err);
                        count++;
                    }
                }
            }
        }
        free_all(bs, nb);
    }
    assert_true(count > 10000);
    print_message("zeta Jacobian: %u points, worst relative error %.3g\n", count, worst);
}

/* Jacobian at a corner stays finite; for α = 1, h = 0 (valence 6) it is the rotation·A. */
static void test_zeta_jacobian_at_corner(void **state)
{
    (void)state;
    base bs[MAX_BASES];
    uint32_t nb = make_all(bs, 0.0);
    for (uint32_t i = 0; i < nb; i++) {
        const srm_atlas *a = &bs[i].atlas;
        for (uint32_t he = 0; he < 3 * a->face_count; he++) {
            srm_diamond d;
            SRM_ASSERT_OK(srm_diamond_init(&d, a, he, NULL));
            for (unsigned k = 0; k < 4; k++) {
                if (d.b[k] == SRM_NONE) continue;
                double z[2], jac[2][2];
                srm_diamond_zeta(&d, k, srm_diamond_corner_y[k], z, jac);
                assert_true(z[0] == 0.0 && z[1] == 0.0);
                for (int r = 0; r < 4; r++)
                    assert_true(isfinite(jac[r / 2][r % 2]));
            }
        }
    }
    free_all(bs, nb);
    base g;
    make_grid(&g, 2, 0.0); /* centre vertex 4 has valence 6 */
    const srm_atlas *a = &g.atlas;
    for (uint32_t h = a->fan_start[4]; h < a->fan_start[5]; h++) {
        srm_diamond d;
        SRM_ASSERT_OK(srm_diamond_init(&d, a, a->fan_he[h], NULL));
        double z[2], jac[2][2];
        srm_diamond_zeta(&d, 0, srm_diamond_corner_y[0], z, jac);
        /* ζ_1(y) = e^{iθ}(Y + ½): Jacobian is the rotation matrix */
        SRM_ASSERT_NEAR(jac[0][0], d.rot[0][0], 1e-12);
        SRM_ASSERT_NEAR(jac[1][0], d.rot[0][1], 1e-12);
        SRM_ASSERT_NEAR(jac[0][1], -d.rot[0][1], 1e-12);
        SRM_ASSERT_NEAR(jac[1][1], d.rot[0][0], 1e-12);
    }
    base_free(&g);
}

static void test_weight_gradient(void **state)
{
    (void)state;
    uint32_t nonzero = 0;
    base ico;
    make_icosahedron(&ico, 1.0);
    base fan;
    make_fan(&fan, 4, false, 1.0);
    const base *bases[2] = {&ico, &fan};
    for (int bi = 0; bi < 2; bi++) {
        const srm_atlas *a = &bases[bi]->atlas;
        for (uint32_t he = 0; he < 3 * a->face_count; he++) {
            srm_diamond d;
            SRM_ASSERT_OK(srm_diamond_init(&d, a, he, NULL));
            for (int s = 0; s < 50; s++) {
                srm_uv p;
                double y[2];
                random_point(&d, &p);
                assert_true(srm_diamond_to_y(&d, a, &p, y));
                for (unsigned k = 0; k < 4; k++) {
                    const double *c = srm_diamond_corner_y[k];
                    double r = hypot(y[0] - c[0], y[1] - c[1]);
                    if (fabs(r - d.delta0) < 1e-4 || fabs(r - d.delta1) < 1e-4) continue;
                    double g[2], w = srm_diamond_weight(&d, k, y, g);
                    bool covers = srm_diamond_corner_covers(&d, k, y, 0.0);
                    SRM_ASSERT_NEAR(w, covers ? srm_beta(r, d.delta0, d.delta1) : 0.0, 1e-14);
                    const double e = 1e-6;
                    for (int j = 0; j < 2; j++) {
                        double yp[2] = {y[0], y[1]}, ym[2] = {y[0], y[1]};
                        yp[j] += e;
                        ym[j] -= e;
                        double fd = (srm_diamond_weight(&d, k, yp, NULL) -
                                     srm_diamond_weight(&d, k, ym, NULL)) /
                                    (2 * e);
                        double scale = fabs(g[j]) > 1e-3 ? fabs(g[j]) : 1e-3;
                        if (!(fabs(fd - g[j]) <= 1e-6 * scale))
                            fail_msg(
                                "corner %u, y = (%g, %g): dw/dy%d = %.12g, finite difference %.12g",
                                k, y[0], y[1], j, g[j], fd);
                    }
                    nonzero += g[0] != 0.0 || g[1] != 0.0;
                }
            }
        }
    }
    assert_true(nonzero > 1000);
    base_free(&ico);
    base_free(&fan);
}

/* ---- hinge map ---- */

static void test_hinge_map(void **state)
{
    (void)state;
    base bs[MAX_BASES];
    uint32_t nb = make_all(bs, 1.0);
    for (uint32_t i = 0; i < nb; i++) {
        const srm_atlas *a = &bs[i].atlas;
        for (uint32_t he = 0; he < 3 * a->face_count; he++) {
            srm_diamond d;
            SRM_ASSERT_OK(srm_diamond_init(&d, a, he, NULL));
            assert_int_equal(d.b[0], a->tri[he]);
            assert_int_equal(d.b[1], a->tri[srm_he_next(he)]);
            assert_int_equal(d.edge, bs[i].topo.edge_of[he]);
            /* corners: ξ(b_k), also for b_k stored in a face outside the diamond */
            for (unsigned k = 0; k < 4; k++) {
                if (d.b[k] == SRM_NONE) continue;
                const srm_atlas *aa = a;
                for (uint32_t m = aa->fan_start[d.b[k]]; m < aa->fan_start[d.b[k] + 1]; m++) {
                    uint32_t h = aa->fan_he[m];
                    srm_uv c = {h / 3, {0, 0, 0}};
                    c.bary[h % 3] = 1.0;
                    double y[2];
                    assert_true(srm_diamond_to_y(&d, a, &c, y));
                    SRM_ASSERT_NEAR(y[0], srm_diamond_corner_y[k][0], 1e-15);
                    SRM_ASSERT_NEAR(y[1], srm_diamond_corner_y[k][1], 1e-15);
                }
            }
            for (int s = 0; s < 20; s++) {
                srm_uv p, back;
                double y[2];
                random_point(&d, &p);
                assert_true(srm_diamond_to_y(&d, a, &p, y));
                assert_true(srm_diamond_contains(&d, y, 1e-15));
                assert_true(srm_diamond_from_y(&d, y, &back));
                assert_int_equal(back.face, p.face);
                for (int c = 0; c < 3; c++)
                    SRM_ASSERT_NEAR(back.bary[c], p.bary[c], 1e-15);
                /* the diamond's chart domains agree with the open stars of the base mesh */
                for (unsigned k = 0; k < 4; k++) {
                    bool in = d.b[k] != SRM_NONE && srm_uv_in_chart(a->tri, &p, d.b[k]);
                    assert_int_equal(srm_diamond_in_chart(&d, k, y), in);
                }
                /* ξ is an isometry on each face: base distance to b1 = |y − ξ(b1)| */
                SRM_ASSERT_NEAR(srm_atlas_dist(a, &p, d.b[0]), hypot(y[0] + 0.5, y[1]), 1e-14);
            }
            /* on the far edges (b2, b3) and (b2, b4) a point is outside b1's chart, inside b2's;
             * on e it is in b1's and b2's but in neither b3's nor b4's */
            double far3[2] = {0.25, 0.5 * sqrt(3.0) / 2}, far4[2] = {0.25, -0.5 * sqrt(3.0) / 2};
            double on_e[2] = {0.1, 0.0};
            assert_false(srm_diamond_in_chart(&d, 0, far3));
            assert_true(srm_diamond_in_chart(&d, 1, far3) && srm_diamond_in_chart(&d, 2, far3));
            assert_int_equal(srm_diamond_in_chart(&d, 1, far4), !srm_diamond_is_boundary(&d));
            assert_false(srm_diamond_in_chart(&d, 0, far4));
            assert_true(srm_diamond_in_chart(&d, 0, on_e) && srm_diamond_in_chart(&d, 1, on_e));
            assert_false(srm_diamond_in_chart(&d, 2, on_e) || srm_diamond_in_chart(&d, 3, on_e));
            /* outside */
            double out[2] = {0.3, 0.6}, below[2] = {0.0, -0.2};
            srm_uv s;
            assert_false(srm_diamond_contains(&d, out, 1e-9));
            assert_false(srm_diamond_from_y(&d, out, &s));
            assert_int_equal(srm_diamond_contains(&d, below, 0.0), !srm_diamond_is_boundary(&d));
            assert_int_equal(srm_diamond_from_y(&d, below, &s), !srm_diamond_is_boundary(&d));
            assert_int_equal(srm_diamond_corner_covers(&d, 3, below, 0.0),
                             !srm_diamond_is_boundary(&d));
            assert_false(srm_diamond_corner_covers(&d, 2, below, 0.0));
            /* a point inside a face outside the diamond is not in it */
            for (uint32_t f = 0; f < a->face_count; f++) {
                if (f == d.face[0] || f == d.face[1]) continue;
                srm_uv q = {f, {0.2, 0.3, 0.5}};
                double y[2];
                assert_false(srm_diamond_to_y(&d, a, &q, y));
                break;
            }
        }
    }
    free_all(bs, nb);
}

static void test_diamond_errors(void **state)
{
    (void)state;
    base pillow; /* two faces sharing all three vertices */
    base_alloc(&pillow, 3, 2, "pillow");
    for (uint32_t v = 0; v < 3; v++)
        set_pos(&pillow, v, v, v * v, 0);
    set_tri(&pillow, 0, 0, 1, 2);
    set_tri(&pillow, 1, 1, 0, 2);
    base_finish(&pillow, 1.0);
    srm_diamond d;
    srm_error err;
    assert_int_equal(srm_diamond_init(&d, &pillow.atlas, 0, &err), SRM_ERR_TOPOLOGY);
    assert_int_equal(srm_diamond_init(&d, &pillow.atlas, 6, &err), SRM_ERR_INVALID);
    assert_int_equal(srm_diamond_init_edge(&d, &pillow.atlas, 3, &err), SRM_ERR_INVALID);
    base_free(&pillow);
    base fan;
    make_fan(&fan, 3, true, 1.0);
    for (uint32_t e = 0; e < fan.topo.edge_count; e++) {
        SRM_ASSERT_OK(srm_diamond_init_edge(&d, &fan.atlas, e, NULL));
        /* rim edges are boundary edges, spokes are not */
        assert_int_equal(srm_diamond_is_boundary(&d), d.b[0] != 0 && d.b[1] != 0);
    }
    base_free(&fan);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zeta_matches_chart),
        cmocka_unit_test(test_zeta_jacobian),
        cmocka_unit_test(test_zeta_jacobian_at_corner),
        cmocka_unit_test(test_weight_gradient),
        cmocka_unit_test(test_hinge_map),
        cmocka_unit_test(test_diamond_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* Differential structure of the base mesh (DESIGN §5.1–5.2): base fans, R_b and R_b⁻¹ against
 * analytic truths (continuity across fan edges, inverse, h = 0 polar map via complex cpow,
 * |R_b| = |z| for h = 1, boundary charts in the upper half plane, the valence-6 hexagon, the
 * layout of the plane of R_b back in the domain an isometry on two fan faces),
 * the base metric, β and β', and the srm_uv helpers. */
#include "testutil.h"

#include <complex.h>
#include <math.h>

#include "param/param.h"

#include "test_base_meshes.h"

/* ---- fans ---- */

static void test_fans(void **state)
{
    (void)state;
    base bs[MAX_BASES];
    uint32_t nb = make_all(bs, 1.0);
    for (uint32_t i = 0; i < nb; i++) {
        const srm_atlas *a = &bs[i].atlas;
        const srm_topo *t = &bs[i].topo;
        for (uint32_t b = 0; b < a->vertex_count; b++) {
            uint32_t F = srm_atlas_fan_size(a, b);
            assert_int_equal(F, srm_topo_face_degree(t, b));
            bool bd = srm_topo_is_boundary_vertex(t, b);
            assert_int_equal(a->boundary[b], bd);
            assert_int_equal(a->n[b],
                             bd ? 2 * (srm_topo_valence(t, b) - 1) : srm_topo_valence(t, b));
            for (uint32_t m = 0; m < F; m++) {
                uint32_t h = a->fan_he[a->fan_start[b] + m];
                assert_int_equal(a->tri[h], b);
                assert_int_equal(a->fan_index[h], m);
                assert_int_equal(srm_atlas_fan_face(a, b, m), h / 3);
                /* τ_m = (b, b_m, b_{m+1}) and τ_{m+1} starts with b_{m+1} */
                if (m + 1 < F || !bd) {
                    uint32_t h1 = a->fan_he[a->fan_start[b] + (m + 1) % F];
                    assert_int_equal(a->tri[srm_he_prev(h)], a->tri[srm_he_next(h1)]);
                }
            }
            if (bd) {
                assert_int_equal(t->twin[a->fan_he[a->fan_start[b]]], SRM_NONE);
                assert_int_equal(t->twin[srm_he_prev(a->fan_he[a->fan_start[b] + F - 1])],
                                 SRM_NONE);
            }
        }
    }
    free_all(bs, nb);
}

/* ---- R_b ---- */

/* R_b of the point (1 − λ) b + λ b_{m+1} on the fan edge between τ_m and τ_{m+1}, computed in
 * face τ_m (side 0) or τ_{m+1} (side 1). */
static void edge_point(const srm_atlas *a, uint32_t b, uint32_t m, double lam, int side,
                       double r[2])
{
    uint32_t F = srm_atlas_fan_size(a, b);
    uint32_t h = a->fan_he[a->fan_start[b] + (m + (uint32_t)side) % F];
    unsigned k = h % 3;
    double bary[3];
    bary[k] = 1.0 - lam;
    bary[(k + 1) % 3] = side ? lam : 0.0; /* b_{m+1} is τ_{m+1}'s first neighbour */
    bary[(k + 2) % 3] = side ? 0.0 : lam;
    srm_chart_map_corner(a, h / 3, k, bary, r);
}

static void test_continuity_across_fan_edges(void **state)
{
    (void)state;
    for (unsigned hi = 0; hi < 3; hi++) {
        base bs[MAX_BASES];
        uint32_t nb = make_all(bs, H_VALUES[hi]);
        for (uint32_t i = 0; i < nb; i++) {
            const srm_atlas *a = &bs[i].atlas;
            for (uint32_t b = 0; b < a->vertex_count; b++) {
                uint32_t F = srm_atlas_fan_size(a, b);
                uint32_t edges = a->boundary[b] ? F - 1 : F; /* interior: includes τ_{n−1} | τ_0 */
                for (uint32_t m = 0; m < edges; m++)
                    for (int s = 0; s < 8; s++) {
                        double lam = s == 0 ? 1.0 : rnd(), r0[2], r1[2];
                        edge_point(a, b, m, lam, 0, r0);
                        edge_point(a, b, m, lam, 1, r1);
                        SRM_ASSERT_NEAR(r0[0], r1[0], 1e-12);
                        SRM_ASSERT_NEAR(r0[1], r1[1], 1e-12);
                    }
            }
        }
        free_all(bs, nb);
    }
}

/* A random point of fan face τ_{m mod F} of b, as a base point and as its exact position in the
 * domain laid out about b: gm e^{imπ/3} + gp e^{i(m+1)π/3} (gm, gp its coordinates at b_m and
 * b_{m+1}; each face spans a sixth of a turn, whatever the valence). */
static void fan_point(const srm_atlas *a, uint32_t b, uint32_t m, srm_uv *s, double z[2])
{
    uint32_t F = srm_atlas_fan_size(a, b), h = a->fan_he[a->fan_start[b] + m % F];
    unsigned k = h % 3;
    double gm = rnd(), gp = rnd() * (1.0 - gm);
    s->face = h / 3;
    s->bary[k] = 1.0 - gm - gp;
    s->bary[(k + 1) % 3] = gm;
    s->bary[(k + 2) % 3] = gp;
    const double t0 = m * PI / 3.0, t1 = (m + 1) * PI / 3.0;
    z[0] = gm * cos(t0) + gp * cos(t1);
    z[1] = gm * sin(t0) + gp * sin(t1);
}

/* srm_chart_to_domain lays out two fan faces sharing an edge (τ_m, τ_{m+1}, across the seam
 * of an interior fan too) isometrically: distances between their points are the domain's, for
 * every valence, boundary fans and h = 0, 0.5, 1, whichever point gives the reference angle,
 * as long as R_b keeps the two within a half turn of each other. */
static void test_chart_to_domain_is_isometric(void **state)
{
    (void)state;
    for (unsigned hi = 0; hi < 3; hi++) {
        base bs[MAX_BASES];
        uint32_t nb = make_all(bs, H_VALUES[hi]);
        for (uint32_t i = 0; i < nb; i++) {
            const srm_atlas *a = &bs[i].atlas;
            for (uint32_t b = 0; b < a->vertex_count; b++) {
                uint32_t F = srm_atlas_fan_size(a, b);
                uint32_t pairs = a->boundary[b] ? F - 1 : F;
                for (uint32_t m = 0; m < F; m++)
                    for (int t = 0; t < 8; t++) {
                        uint32_t m2 = m + (uint32_t)(t % 2); /* same face, or the next */
                        if (m2 != m && m >= pairs) continue;
                        srm_uv p, q;
                        double zp[2], zq[2], rp[2], rq[2], dp[2], dq[2];
                        fan_point(a, b, m, &p, zp);
                        fan_point(a, b, m2, &q, zq);
                        /* R_b turns their angle by α: beyond a half turn there is no layout */
                        double turn = fabs(
                            atan2(zp[0] * zq[1] - zp[1] * zq[0], zp[0] * zq[0] + zp[1] * zq[1]));
                        if (srm_atlas_alpha(a, b) * turn >= PI - 1e-9) continue;
                        assert_true(srm_chart_map(a, b, &p, rp) && srm_chart_map(a, b, &q, rq));
                        double phi0 = t < 4 ? atan2(rp[1], rp[0]) : atan2(rq[1], rq[0]);
                        srm_chart_to_domain(a, b, rp, phi0, dp);
                        srm_chart_to_domain(a, b, rq, phi0, dq);
                        SRM_ASSERT_NEAR(hypot(dp[0] - dq[0], dp[1] - dq[1]),
                                        hypot(zp[0] - zq[0], zp[1] - zq[1]), 1e-12);
                        SRM_ASSERT_NEAR(hypot(dp[0], dp[1]), hypot(zp[0], zp[1]), 1e-12);
                    }
            }
        }
        free_all(bs, nb);
    }
}

/* Same base point? (compares after re-expressing t in s's face) */
static void assert_same_point(const uint32_t *tri, const srm_uv *s, const srm_uv *t, double tol)
{
    srm_uv u;
    if (!srm_uv_in_face(tri, t, s->face, 1e-9, &u))
        fail_msg("points in faces %u and %u do not coincide", s->face, t->face);
    for (int k = 0; k < 3; k++)
        SRM_ASSERT_NEAR(u.bary[k], s->bary[k], tol);
}

static void test_inverse_roundtrip(void **state)
{
    (void)state;
    for (unsigned hi = 0; hi < 3; hi++) {
        base bs[MAX_BASES];
        uint32_t nb = make_all(bs, H_VALUES[hi]);
        for (uint32_t i = 0; i < nb; i++) {
            const srm_atlas *a = &bs[i].atlas;
            for (uint32_t f = 0; f < a->face_count; f++)
                for (int s = 0; s < 20; s++) {
                    srm_uv p = {f, {0, 0, 0}};
                    rnd_bary(p.bary);
                    if (s == 0) p.bary[0] = 1.0, p.bary[1] = p.bary[2] = 0.0;      /* a corner */
                    if (s == 1) p.bary[0] = 0.0, p.bary[1] = 0.4, p.bary[2] = 0.6; /* an edge */
                    if (s == 2) p.bary[0] = 0.3, p.bary[1] = 0.7, p.bary[2] = 0.0;
                    for (unsigned k = 0; k < 3; k++) {
                        uint32_t b = a->tri[3 * f + k];
                        double r[2];
                        srm_uv back;
                        assert_true(srm_chart_map(a, b, &p, r));
                        assert_int_equal(srm_chart_unmap(a, b, r, &back), SRM_CHART_INSIDE);
                        assert_same_point(a->tri, &p, &back, 1e-12);
                    }
                }
        }
        free_all(bs, nb);
    }
}

/* h = 0: R_b = z^α e^{2πim/n} with the C library's principal complex power. */
static void test_h0_is_polar_map(void **state)
{
    (void)state;
    base bs[MAX_BASES];
    uint32_t nb = make_all(bs, 0.0);
    for (uint32_t i = 0; i < nb; i++) {
        const srm_atlas *a = &bs[i].atlas;
        for (uint32_t h = 0; h < 3 * a->face_count; h++)
            for (int s = 0; s < 10; s++) {
                uint32_t f = h / 3, b = a->tri[h];
                unsigned k = h % 3;
                double bary[3], r[2];
                rnd_bary(bary);
                srm_chart_map_corner(a, f, k, bary, r);
                double complex z = bary[(k + 1) % 3] + bary[(k + 2) % 3] * cexp(I * PI / 3);
                double n = a->n[b];
                double complex want = cpow(z, 6.0 / n) * cexp(2 * PI * I * a->fan_index[h] / n);
                SRM_ASSERT_NEAR(r[0], creal(want), 1e-12);
                SRM_ASSERT_NEAR(r[1], cimag(want), 1e-12);
            }
    }
    free_all(bs, nb);
}

/* h = 1: |R_b(s)| = |z| = the Euclidean distance from b in an explicit unit triangle. */
static void test_h1_preserves_magnitude(void **state)
{
    (void)state;
    base bs[MAX_BASES];
    uint32_t nb = make_all(bs, 1.0);
    for (uint32_t i = 0; i < nb; i++) {
        const srm_atlas *a = &bs[i].atlas;
        for (uint32_t h = 0; h < 3 * a->face_count; h++)
            for (int s = 0; s < 10; s++) {
                srm_uv p = {h / 3, {0, 0, 0}};
                rnd_bary(p.bary);
                unsigned k = h % 3;
                /* corners b = (0,0), next = (1,0), after = (1/2, √3/2) */
                double x = p.bary[(k + 1) % 3] + 0.5 * p.bary[(k + 2) % 3];
                double y = p.bary[(k + 2) % 3] * sqrt(3.0) / 2;
                double r[2];
                assert_true(srm_chart_map(a, a->tri[h], &p, r));
                SRM_ASSERT_NEAR(hypot(r[0], r[1]), hypot(x, y), 1e-12);
                SRM_ASSERT_NEAR(srm_atlas_dist(a, &p, a->tri[h]), hypot(x, y), 1e-12);
            }
    }
    free_all(bs, nb);
}

static void test_boundary_upper_half_plane(void **state)
{
    (void)state;
    for (unsigned hi = 0; hi < 3; hi++) {
        base bs[MAX_BASES];
        uint32_t nb = make_all(bs, H_VALUES[hi]);
        uint32_t checked = 0;
        for (uint32_t i = 0; i < nb; i++) {
            const srm_atlas *a = &bs[i].atlas;
            for (uint32_t b = 0; b < a->vertex_count; b++) {
                if (!a->boundary[b]) continue;
                uint32_t F = srm_atlas_fan_size(a, b);
                for (uint32_t m = 0; m < F; m++) {
                    uint32_t h = a->fan_he[a->fan_start[b] + m];
                    for (int s = 0; s < 20; s++) {
                        double bary[3], r[2];
                        rnd_bary(bary);
                        srm_chart_map_corner(a, h / 3, h % 3, bary, r);
                        assert_true(r[1] >= 0.0);
                        checked++;
                    }
                }
                /* the boundary edges go to the positive and the negative real axis */
                double lam = 0.3 + 0.6 * rnd(), r[2];
                edge_point(a, b, F - 1, lam, 0, r); /* τ_{F−1}'s edge to b_F */
                SRM_ASSERT_NEAR(r[1], 0.0, 1e-12);
                assert_true(r[0] < 0.0);
                uint32_t h0 = a->fan_he[a->fan_start[b]];
                double bary[3];
                bary[h0 % 3] = 1 - lam;
                bary[(h0 + 1) % 3] = lam;
                bary[(h0 + 2) % 3] = 0;
                srm_chart_map_corner(a, h0 / 3, h0 % 3, bary, r);
                assert_true(r[1] == 0.0 && r[0] > 0.0);
            }
        }
        assert_true(checked > 100);
        free_all(bs, nb);
    }
}

/* α = 1 (interior valence 6): R_b is the linear map onto the regular hexagon, for every h. */
static void test_valence6_hexagon(void **state)
{
    (void)state;
    for (unsigned hi = 0; hi < 3; hi++) {
        base g;
        make_grid(&g, 4, H_VALUES[hi]);
        const srm_atlas *a = &g.atlas;
        uint32_t interior = 0;
        for (uint32_t b = 0; b < a->vertex_count; b++) {
            if (a->boundary[b]) continue;
            assert_int_equal(a->n[b], 6);
            interior++;
            for (uint32_t m = 0; m < 6; m++) {
                uint32_t h = a->fan_he[a->fan_start[b] + m];
                for (int s = 0; s < 10; s++) {
                    double bary[3], r[2];
                    rnd_bary(bary);
                    srm_chart_map_corner(a, h / 3, h % 3, bary, r);
                    double gm = bary[(h + 1) % 3], gp = bary[(h + 2) % 3];
                    double x = gm * cos(PI * m / 3) + gp * cos(PI * (m + 1) / 3);
                    double y = gm * sin(PI * m / 3) + gp * sin(PI * (m + 1) / 3);
                    SRM_ASSERT_NEAR(r[0], x, 1e-12);
                    SRM_ASSERT_NEAR(r[1], y, 1e-12);
                }
            }
        }
        assert_int_equal(interior, 9);
        base_free(&g);
    }
}

static void test_unmap_outside(void **state)
{
    (void)state;
    base fan;
    make_fan(&fan, 3, false, 1.0); /* centre 0 on the boundary, 3 faces, n = 6, α = 1 */
    const srm_atlas *a = &fan.atlas;
    srm_uv s;
    double below_right[2] = {0.5, -1e-3}, below_left[2] = {-0.5, -1e-3};
    assert_int_equal(srm_chart_unmap(a, 0, below_right, &s), SRM_CHART_OUTSIDE_ANGLE);
    double r[2];
    assert_true(srm_chart_map(a, 0, &s, r));        /* clamped onto the boundary edge at angle 0 */
    SRM_ASSERT_NEAR(r[0], hypot(0.5, 1e-3), 1e-12); /* the radius is kept */
    SRM_ASSERT_NEAR(r[1], 0.0, 1e-12);
    assert_int_equal(srm_chart_unmap(a, 0, below_left, &s), SRM_CHART_OUTSIDE_ANGLE);
    assert_true(srm_chart_map(a, 0, &s, r));
    SRM_ASSERT_NEAR(r[0], -hypot(0.5, 1e-3), 1e-12);
    SRM_ASSERT_NEAR(r[1], 0.0, 1e-12);
    double far[2] = {0.0, 2.0};
    assert_int_equal(srm_chart_unmap(a, 0, far, &s), SRM_CHART_OUTSIDE_RADIUS);
    assert_true(s.bary[srm_face_corner(a->tri, s.face, 0)] < 0.0);
    double both[2] = {3.0, -0.5};
    assert_int_equal(srm_chart_unmap(a, 0, both, &s),
                     SRM_CHART_OUTSIDE_ANGLE | SRM_CHART_OUTSIDE_RADIUS);
    double origin[2] = {0.0, 0.0};
    assert_int_equal(srm_chart_unmap(a, 0, origin, &s), SRM_CHART_INSIDE);
    SRM_ASSERT_NEAR(s.bary[srm_face_corner(a->tri, s.face, 0)], 1.0, 0.0);
    base_free(&fan);
}

/* A point on an edge or vertex of b's star stored in a face outside the star still maps. */
static void test_map_reexpresses_neighbour_face(void **state)
{
    (void)state;
    base ico;
    make_icosahedron(&ico, 1.0);
    const srm_atlas *a = &ico.atlas;
    /* face 1 = (u0, l0, u1) does not hold the top vertex 0; its edge (u0, u1) is shared with
     * face 0 = (0, u0, u1) */
    srm_uv s = {1, {0.25, 0.0, 0.75}}, in;
    double r[2], r0[2];
    assert_true(srm_chart_map(a, 0, &s, r));
    srm_uv s0 = {0, {0.0, 0.25, 0.75}};
    assert_true(srm_chart_map(a, 0, &s0, r0));
    SRM_ASSERT_NEAR(r[0], r0[0], 1e-15);
    SRM_ASSERT_NEAR(r[1], r0[1], 1e-15);
    /* apex to the point 3/4 along the opposite edge of a unit triangle: √(3/4 + (3/4 − 1/2)²) */
    SRM_ASSERT_NEAR(srm_atlas_dist(a, &s, 0), sqrt(0.75 + 0.0625), 1e-15);
    /* a point inside face 1 is not in the star of vertex 0 */
    srm_uv inside = {1, {0.2, 0.3, 0.5}};
    assert_false(srm_chart_map(a, 0, &inside, r));
    assert_false(srm_atlas_uv_in_star(a, 0, &inside, SRM_UV_TOL, &in));
    assert_true(isinf(srm_atlas_dist(a, &inside, 0)));
    assert_true(srm_atlas_weight(a, &inside, 0) == 0.0);
    /* the vertex u0 stored in face 1 is in the star of vertex 0, at distance 1 */
    srm_uv vtx = {1, {1.0, 0.0, 0.0}};
    assert_true(srm_atlas_uv_in_star(a, 0, &vtx, SRM_UV_TOL, &in));
    SRM_ASSERT_NEAR(srm_atlas_dist(a, &vtx, 0), 1.0, 1e-15);
    base_free(&ico);
}

/* ---- base metric and β ---- */

static void test_corner_dist(void **state)
{
    (void)state;
    const double centre[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3}, mid[3] = {0.5, 0.5, 0.0};
    for (unsigned k = 0; k < 3; k++)
        SRM_ASSERT_NEAR(srm_corner_dist(k, centre), sqrt(3.0) / 3, 1e-15);
    SRM_ASSERT_NEAR(srm_corner_dist(0, mid), 0.5, 1e-15);
    SRM_ASSERT_NEAR(srm_corner_dist(1, mid), 0.5, 1e-15);
    SRM_ASSERT_NEAR(srm_corner_dist(2, mid), sqrt(3.0) / 2, 1e-15);
    const double corner[3] = {0, 1, 0};
    SRM_ASSERT_NEAR(srm_corner_dist(1, corner), 0.0, 0.0);
    SRM_ASSERT_NEAR(srm_corner_dist(0, corner), 1.0, 1e-15);
}

static void test_beta(void **state)
{
    (void)state;
    const double d0 = 0.4, d1 = 0.75;
    SRM_ASSERT_NEAR(srm_beta(0.0, d0, d1), 1.0, 0.0);
    SRM_ASSERT_NEAR(srm_beta(d0, d0, d1), 1.0, 1e-15);
    SRM_ASSERT_NEAR(srm_beta(d1, d0, d1), 0.0, 1e-15);
    SRM_ASSERT_NEAR(srm_beta(0.5 * (d0 + d1), d0, d1), 0.5, 1e-15);
    SRM_ASSERT_NEAR(srm_beta(0.9, d0, d1), 0.0, 0.0);
    SRM_ASSERT_NEAR(srm_beta_deriv(d0, d0, d1), 0.0, 1e-15);
    SRM_ASSERT_NEAR(srm_beta_deriv(d1, d0, d1), 0.0, 1e-15);
    double prev = 1.0;
    for (int i = 0; i < 1000; i++) {
        double r = 1.2 * rnd();
        const double e = 1e-6;
        double fd = (srm_beta(r + e, d0, d1) - srm_beta(r - e, d0, d1)) / (2 * e);
        /* the cubic has β'' jumps at the knots: stay a few steps away from them */
        if (fabs(r - d0) > 1e-4 && fabs(r - d1) > 1e-4)
            SRM_ASSERT_NEAR(srm_beta_deriv(r, d0, d1), fd, 1e-8);
        assert_true(srm_beta_deriv(r, d0, d1) <= 0.0);
    }
    for (double r = 0.0; r <= 1.0; r += 0.01) {
        double b = srm_beta(r, d0, d1);
        assert_true(b <= prev + 1e-15 && b >= 0.0 && b <= 1.0);
        prev = b;
    }
    /* other radii */
    SRM_ASSERT_NEAR(srm_beta(0.35, 0.2, 0.5), 0.5, 1e-15);
}

static void test_weights_on_base(void **state)
{
    (void)state;
    base ico;
    make_icosahedron(&ico, 1.0);
    const srm_atlas *a = &ico.atlas;
    srm_uv c = {7, {1.0 / 3, 1.0 / 3, 1.0 / 3}};
    for (unsigned k = 0; k < 3; k++) /* √3/3 ≈ 0.577 lies inside (Δ0, Δ1) */
        SRM_ASSERT_NEAR(srm_atlas_weight(a, &c, a->tri[3 * 7 + k]),
                        srm_beta(sqrt(3.0) / 3, 0.4, 0.75), 1e-15);
    srm_uv corner = {7, {1, 0, 0}};
    SRM_ASSERT_NEAR(srm_atlas_weight(a, &corner, a->tri[21]), 1.0, 0.0);
    SRM_ASSERT_NEAR(srm_atlas_weight(a, &corner, a->tri[22]), 0.0, 0.0);
    base_free(&ico);
}

/* ---- srm_uv helpers and parameters ---- */

static void test_uv_helpers(void **state)
{
    (void)state;
    srm_uv s = {0, {-1e-14, 0.5, 0.5 + 1e-14}};
    assert_true(srm_uv_normalize(&s) <= 1.1e-14);
    assert_true(s.bary[0] == 0.0);
    SRM_ASSERT_NEAR(s.bary[1] + s.bary[2], 1.0, 1e-15);
    srm_uv bad = {0, {-1, -1, -1}};
    assert_true(srm_uv_normalize(&bad) >= 1.0);
    SRM_ASSERT_NEAR(bad.bary[0], 1.0 / 3, 1e-15);
    srm_uv nan = {0, {NAN, 0.5, 0.5}};
    srm_uv_normalize(&nan);
    assert_true(nan.bary[0] == 0.0 && nan.bary[1] == 0.5);

    const uint32_t tri[] = {0, 1, 2, 2, 1, 3, 3, 4, 2};
    srm_uv e = {0, {0.0, 0.3, 0.7}}, out; /* on edge (1, 2) */
    assert_true(srm_uv_in_face(tri, &e, 1, SRM_UV_TOL, &out));
    assert_int_equal(out.face, 1);
    SRM_ASSERT_NEAR(out.bary[0], 0.7, 1e-15);
    SRM_ASSERT_NEAR(out.bary[1], 0.3, 1e-15);
    SRM_ASSERT_NEAR(out.bary[2], 0.0, 0.0);
    assert_false(srm_uv_in_face(tri, &e, 2, SRM_UV_TOL, &out)); /* face 2 only has vertex 2 */
    srm_uv v2 = {0, {1e-13, -1e-13, 1.0}};                      /* vertex 2 */
    assert_true(srm_uv_in_face(tri, &v2, 2, SRM_UV_TOL, &out));
    SRM_ASSERT_NEAR(out.bary[2], 1.0, 1e-12);
    /* chart domains are open stars */
    assert_true(srm_uv_in_chart(tri, &e, 1) && srm_uv_in_chart(tri, &e, 2));
    assert_false(srm_uv_in_chart(tri, &e, 0)); /* on the edge opposite vertex 0 */
    assert_false(srm_uv_in_chart(tri, &e, 3)); /* not a corner of face 0 */
    srm_uv c = srm_uv_face_center(1);
    assert_true(c.face == 1 && srm_uv_in_chart(tri, &c, 3));
    SRM_ASSERT_NEAR(srm_corner_dist(0, c.bary), sqrt(3.0) / 3, 1e-15);
    srm_uv mid = srm_uv_on_half_edge(3 * 1 + 1, 0.5); /* half-edge 1 → 3 of face 1 */
    SRM_ASSERT_NEAR(mid.bary[1], 0.5, 0.0);
    SRM_ASSERT_NEAR(mid.bary[2], 0.5, 0.0);
    SRM_ASSERT_NEAR(mid.bary[0], 0.0, 0.0);
    /* Γ's half c(t) → c(e): length √3/6 (inradius), and lerp is linear in arclength */
    srm_uv q = srm_uv_lerp(&c, &mid, 0.25);
    /* in a unit triangle with corners (0,0), (1,0), (1/2, √3/2) */
    double xc = c.bary[1] + 0.5 * c.bary[2], yc = c.bary[2] * sqrt(3.0) / 2;
    double xm = mid.bary[1] + 0.5 * mid.bary[2], ym = mid.bary[2] * sqrt(3.0) / 2;
    double xq = q.bary[1] + 0.5 * q.bary[2], yq = q.bary[2] * sqrt(3.0) / 2;
    double lc = hypot(xm - xc, ym - yc), lq = hypot(xq - xc, yq - yc);
    SRM_ASSERT_NEAR(lc, sqrt(3.0) / 6, 1e-15);
    SRM_ASSERT_NEAR(lq / lc, 0.25, 1e-15);
    srm_uv inner = {0, {0.2, 0.3, 0.5}};
    assert_false(srm_uv_in_face(tri, &inner, 1, SRM_UV_TOL, &out));
    assert_int_equal(srm_face_corner(tri, 1, 3), 2);
    assert_int_equal(srm_face_corner(tri, 1, 0), 3);
}

static void test_params(void **state)
{
    (void)state;
    srm_chart_params p;
    srm_chart_params_default(&p);
    assert_true(p.h == 1.0 && p.delta0 == 0.4 && p.delta1 == 0.75);
    SRM_ASSERT_OK(srm_chart_params_check(&p, NULL));
    srm_error err;
    p.h = 1.5;
    assert_int_equal(srm_chart_params_check(&p, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "h = 1.5"));
    p.h = NAN;
    assert_int_equal(srm_chart_params_check(&p, NULL), SRM_ERR_INVALID);
    srm_chart_params_default(&p);
    p.delta0 = 0.8;
    assert_int_equal(srm_chart_params_check(&p, &err), SRM_ERR_INVALID);
    p.delta0 = 0.4;
    p.delta1 = 1.0;
    assert_int_equal(srm_chart_params_check(&p, NULL), SRM_ERR_INVALID);
    /* srm_atlas_build validates too */
    base g;
    make_grid(&g, 1, 1.0);
    srm_atlas a;
    assert_int_equal(srm_atlas_build(&a, &g.topo, &p, &err), SRM_ERR_INVALID);
    base_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fans),
        cmocka_unit_test(test_continuity_across_fan_edges),
        cmocka_unit_test(test_chart_to_domain_is_isometric),
        cmocka_unit_test(test_inverse_roundtrip),
        cmocka_unit_test(test_h0_is_polar_map),
        cmocka_unit_test(test_h1_preserves_magnitude),
        cmocka_unit_test(test_boundary_upper_half_plane),
        cmocka_unit_test(test_valence6_hexagon),
        cmocka_unit_test(test_unmap_outside),
        cmocka_unit_test(test_map_reexpresses_neighbour_face),
        cmocka_unit_test(test_corner_dist),
        cmocka_unit_test(test_beta),
        cmocka_unit_test(test_weights_on_base),
        cmocka_unit_test(test_uv_helpers),
        cmocka_unit_test(test_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

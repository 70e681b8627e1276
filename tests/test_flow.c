/* Implicit mean-curvature flow (src/aniso/flow.c) against analytic truths: a round sphere
 * shrinks uniformly with r² = r0² - 4t (time on the unit-diagonal scale), a plane does not move,
 * boundary vertices stay put, slivers do not break the solve, bad input is rejected. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>

#include "aniso/aniso.h"

static void make(const char *spec, srm_mesh *m)
{
    srm_error err;
    srm_status st = srm_procedural(spec, m, &err);
    if (st != SRM_OK) fail_msg("srm_procedural(%s): %s", spec, err.message);
}

static double *alloc_positions(const srm_mesh *m)
{
    double *x = malloc((3 * m->vertex_count + 1) * sizeof *x);
    assert_non_null(x);
    return x;
}

static double bbox_diagonal(const srm_mesh *m)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t v = 0; v < m->vertex_count; v++)
        for (int d = 0; d < 3; d++) {
            double x = m->positions[3 * v + d];
            lo[d] = x < lo[d] ? x : lo[d];
            hi[d] = x > hi[d] ? x : hi[d];
        }
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* Mean and relative spread (max - min) / mean of the distances to the origin. */
static void radii(const double *x, size_t n, double *mean, double *spread)
{
    double lo = INFINITY, hi = 0, sum = 0;
    for (size_t v = 0; v < n; v++) {
        const double *p = x + 3 * v;
        double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        sum += r;
        lo = r < lo ? r : lo;
        hi = r > hi ? r : hi;
    }
    *mean = sum / n;
    *spread = (hi - lo) / *mean;
}

/* The semi-implicit step on a round sphere of radius r (Δ evaluated on it: ΔX = -2X/r²)
 * gives X' = X / (1 + 2 dt / r²) exactly; its limit for dt -> 0 is r² = r0² - 4t. */
static double implicit_sphere_radius(double r, double time, unsigned steps)
{
    double dt = time / steps;
    for (unsigned k = 0; k < steps; k++) r /= 1 + 2 * dt / (r * r);
    return r;
}

/* The icosahedron is vertex-transitive: every vertex sees the same neighbourhood, so the flow
 * must keep all 12 at one common radius (up to rounding), strictly smaller than before. */
static void test_icosahedron_shrinks_uniformly(void **state)
{
    (void)state;
    srm_mesh m;
    make("@icosphere:0", &m);
    double *x = alloc_positions(&m);
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.005, NULL, x, &rep, NULL));
    assert_int_equal(rep.steps, SRM_FLOW_DEFAULT_STEPS);
    assert_int_equal(rep.free_vertex_count, 12);
    assert_int_equal(rep.fixed_vertex_count, 0);
    assert_int_equal(rep.clamped_edge_count, 0);
    double r0, s0, r, s;
    radii(m.positions, m.vertex_count, &r0, &s0);
    radii(x, m.vertex_count, &r, &s);
    assert_true(s < 1e-12);
    assert_true(r < r0 * (1 - 1e-3));
    /* and, inscribed and symmetric, it follows the semi-implicit recursion of the round sphere
     * (next test) to rounding */
    SRM_ASSERT_NEAR(r / bbox_diagonal(&m), implicit_sphere_radius(r0 / bbox_diagonal(&m), 0.005, SRM_FLOW_DEFAULT_STEPS), 1e-12);
    double c[3] = {0, 0, 0};
    for (size_t v = 0; v < 12; v++)
        for (int d = 0; d < 3; d++) c[d] += x[3 * v + d] / 12;
    for (int d = 0; d < 3; d++) SRM_ASSERT_NEAR(c[d], 0.0, 1e-12);
    free(x);
    srm_mesh_free(&m);
}

/* Flows @icosphere:LEVEL for `time` in `steps` steps; returns the error of r² against the
 * law r0² - 4t relative to r0², after checking the uniformity and the semi-implicit recursion. */
static double check_sphere_law(const char *spec, unsigned steps, double time, double tol_spread,
                               double tol_recursion)
{
    srm_mesh m;
    make(spec, &m);
    double *x = alloc_positions(&m);
    srm_flow_options opt;
    srm_flow_options_default(&opt);
    opt.steps = steps;
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, time, &opt, x, &rep, NULL));
    assert_int_equal(rep.steps, steps);
    assert_int_equal(rep.clamped_edge_count, 0);
    double diag = bbox_diagonal(&m);
    SRM_ASSERT_NEAR(rep.bbox_diagonal, diag, 1e-15 * diag);
    double r0, s0, r, s;
    radii(m.positions, m.vertex_count, &r0, &s0);
    radii(x, m.vertex_count, &r, &s);
    r0 /= diag; /* normalized units, where time is measured */
    r /= diag;
    assert_true(r < r0);
    /* uniform: the icosphere's vertices are not all alike, so their discrete mean curvatures
     * differ slightly; the radii must still agree far better than the shrinkage (~13 %) */
    if (!(s < tol_spread)) fail_msg("%s: radius spread %g exceeds %g", spec, s, tol_spread);
    double expect = implicit_sphere_radius(r0, time, steps);
    SRM_ASSERT_NEAR(r / expect, 1.0, tol_recursion);
    free(x);
    srm_mesh_free(&m);
    return fabs(r * r - (r0 * r0 - 4 * time)) / (r0 * r0);
}

/* The discrete curvature of the cotangent Laplacian with mixed-Voronoi mass is accurate to
 * ~1e-7 on these spheres, so the flow follows the exact semi-implicit recursion that closely;
 * the recursion itself approaches r² = r0² - 4t with error O(dt): 20 steps give ~3e-3 of r0²
 * here, 200 steps ten times less. */
static void test_icosphere_follows_sphere_law(void **state)
{
    (void)state;
    const double r0 = 0.5 / sqrt(3.0);      /* unit sphere in its cube: radius / diagonal */
    const double time = 0.25 * r0 * r0 / 4; /* a quarter of the way to collapse */
    double e20 = check_sphere_law("@icosphere:4", 20, time, 1e-5, 1e-6);
    double e200 = check_sphere_law("@icosphere:3", 200, time, 1e-5, 1e-6);
    assert_true(e20 < 5e-3);
    assert_true(e200 < 5e-4);
    assert_true(e200 < 0.2 * e20); /* first order in dt */
}

/* Time is measured on the unit-diagonal copy: scaling and moving the mesh scales and moves the
 * result the same way. */
static void test_flow_is_scale_free(void **state)
{
    (void)state;
    srm_mesh a, b;
    make("@bumpy:2", &a);
    SRM_ASSERT_OK(srm_mesh_copy(&b, &a));
    const double k = 1234.5, shift[3] = {5, -3, 2};
    for (size_t i = 0; i < 3 * b.vertex_count; i++) b.positions[i] = k * b.positions[i] + shift[i % 3];
    double *xa = alloc_positions(&a), *xb = alloc_positions(&b);
    SRM_ASSERT_OK(srm_mean_curvature_flow(&a, 0.003, NULL, xa, NULL, NULL));
    SRM_ASSERT_OK(srm_mean_curvature_flow(&b, 0.003, NULL, xb, NULL, NULL));
    double moved = 0;
    for (size_t i = 0; i < 3 * a.vertex_count; i++) {
        SRM_ASSERT_NEAR((xb[i] - shift[i % 3]) / k, xa[i], 1e-9);
        moved = fmax(moved, fabs(xa[i] - a.positions[i]));
    }
    assert_true(moved > 1e-3);
    free(xa);
    free(xb);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

/* A flat mesh has zero mean curvature: the cotangent Laplacian of a planar mesh vanishes on
 * linear functions (also across its non-Delaunay edges, whose negative weights are kept), and
 * the boundary is fixed, so nothing moves. */
static void test_plane_does_not_move(void **state)
{
    (void)state;
    srm_mesh m;
    make("@disk:12", &m);
    double *x = alloc_positions(&m);
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.01, NULL, x, &rep, NULL));
    assert_true(rep.free_vertex_count > 0);
    assert_true(rep.fixed_vertex_count == 72); /* the outer ring */
    for (size_t i = 0; i < 3 * m.vertex_count; i++) SRM_ASSERT_NEAR(x[i], m.positions[i], 1e-12);
    free(x);
    srm_mesh_free(&m);
}

/* A paraboloid cap over the disk: its boundary is kept bit for bit and the interior flattens
 * towards the boundary plane (mean curvature points up inside the cap). */
static void test_boundary_stays(void **state)
{
    (void)state;
    srm_mesh m;
    make("@disk:8", &m);
    for (size_t v = 0; v < m.vertex_count; v++) {
        double *p = m.positions + 3 * v;
        p[2] = 0.5 * (p[0] * p[0] + p[1] * p[1]);
    }
    double *x = alloc_positions(&m);
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.01, NULL, x, &rep, NULL));
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    size_t boundary = 0;
    for (uint32_t v = 0; v < t.vertex_count; v++) {
        const double *p = m.positions + 3 * (size_t)v, *q = x + 3 * (size_t)v;
        if (srm_topo_is_boundary_vertex(&t, v)) {
            boundary++;
            assert_memory_equal(p, q, 3 * sizeof *p);
        } else {
            assert_true(q[2] > p[2]);
            assert_true(q[2] < 0.5 + 1e-12);
        }
    }
    assert_int_equal(boundary, rep.fixed_vertex_count);
    srm_topo_free(&t);
    free(x);
    srm_mesh_free(&m);
}

/* Replaces face f = (a, b, c) by a fan around a new vertex placed at barycentric (wa, wb, wc):
 * with wc tiny, (a, b, p) is a sliver whose angle at p is nearly 180 degrees. */
static void split_face(srm_mesh *m, size_t f, double wa, double wb, double wc)
{
    size_t nv = m->vertex_count, nf = m->face_count;
    m->positions = realloc(m->positions, 3 * (nv + 1) * sizeof *m->positions);
    m->triangles = realloc(m->triangles, 3 * (nf + 2) * sizeof *m->triangles);
    assert_non_null(m->positions);
    assert_non_null(m->triangles);
    uint32_t a = m->triangles[3 * f], b = m->triangles[3 * f + 1], c = m->triangles[3 * f + 2];
    for (int d = 0; d < 3; d++)
        m->positions[3 * nv + d] = wa * m->positions[3 * a + d] + wb * m->positions[3 * b + d] +
                                   wc * m->positions[3 * c + d];
    uint32_t p = (uint32_t)nv, tri[9] = {a, b, p, b, c, p, c, a, p};
    memcpy(m->triangles + 3 * f, tri, 3 * sizeof *tri);
    memcpy(m->triangles + 3 * nf, tri + 3, 6 * sizeof *tri);
    m->vertex_count = nv + 1;
    m->face_count = nf + 2;
}

static void test_slivers_are_clamped(void **state)
{
    (void)state;
    srm_mesh m;
    make("@icosphere:2", &m);
    split_face(&m, 0, 0.5, 0.5 - 1e-9, 1e-9); /* needle-thin */
    split_face(&m, 7, 0.5, 0.5, 0.0);         /* on the edge: zero area up to rounding */
    split_face(&m, 30, 1.0 - 2e-12, 1e-12, 1e-12); /* next to a vertex */
    double *x = alloc_positions(&m);
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.002, NULL, x, &rep, NULL));
    for (size_t i = 0; i < 3 * m.vertex_count; i++) assert_true(isfinite(x[i]));
    assert_true(rep.clamped_edge_count >= 6);
    assert_true(rep.clamped_edge_max >= 6);
    /* still a shrinking sphere overall */
    double r0, s0, r, s;
    radii(m.positions, m.vertex_count, &r0, &s0);
    radii(x, m.vertex_count, &r, &s);
    assert_true(r < r0);
    free(x);
    srm_mesh_free(&m);
}

/* Every triangle degenerate: the disk squashed onto the x axis. All cotangents are clamped to
 * [0, max], so M - dt L is an M-matrix and each new x is a convex combination of old ones and
 * the fixed boundary: finite, on the axis, inside [-1, 1]. */
static void test_collapsed_mesh_stays_finite(void **state)
{
    (void)state;
    srm_mesh m;
    make("@disk:3", &m);
    for (size_t v = 0; v < m.vertex_count; v++) m.positions[3 * v + 1] = m.positions[3 * v + 2] = 0;
    double *x = alloc_positions(&m);
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.01, NULL, x, &rep, NULL));
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, m.triangles, m.face_count, m.vertex_count, NULL));
    assert_int_equal(rep.clamped_edge_count, t.edge_count);
    for (size_t v = 0; v < m.vertex_count; v++) {
        assert_true(isfinite(x[3 * v]) && fabs(x[3 * v]) <= 1 + 1e-12);
        assert_true(x[3 * v + 1] == 0 && x[3 * v + 2] == 0);
    }
    srm_topo_free(&t);
    free(x);
    srm_mesh_free(&m);
}

/* Operators on a regular hexagon fan (7 vertices, unit sides): every interior edge has two
 * 60-degree opposite angles (w = cot 60° = 1/√3), every rim edge one (w = 1/(2√3)); the mass
 * is the Voronoi area: a hexagon of circumradius 1/√3 at the centre, and sums to the area. */
static void test_operators_on_hexagon(void **state)
{
    (void)state;
    const double pi = 3.14159265358979323846;
    double pos[21] = {0, 0, 0};
    uint32_t tri[18];
    for (int i = 0; i < 6; i++) {
        pos[3 * (i + 1)] = cos(i * pi / 3);
        pos[3 * (i + 1) + 1] = sin(i * pi / 3);
        pos[3 * (i + 1) + 2] = 0;
        tri[3 * i] = 0;
        tri[3 * i + 1] = (uint32_t)i + 1;
        tri[3 * i + 2] = (uint32_t)(i + 1) % 6 + 1;
    }
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, tri, 6, 7, NULL));
    double w[12], mass[7];
    uint8_t clamped[12];
    assert_int_equal(srm_cot_weights(&t, pos, 1e4, w, clamped), 0);
    for (uint32_t e = 0; e < t.edge_count; e++) {
        uint32_t h = t.edge_he[e];
        bool spoke = srm_he_src(&t, h) == 0 || srm_he_dst(&t, h) == 0;
        SRM_ASSERT_NEAR(w[e], spoke ? 1 / sqrt(3.0) : 0.5 / sqrt(3.0), 1e-14);
        assert_int_equal(clamped[e], 0);
    }
    srm_mixed_voronoi_mass(&t, pos, mass);
    double total = 0;
    for (int v = 0; v < 7; v++) total += mass[v];
    SRM_ASSERT_NEAR(total, 6 * sqrt(3.0) / 4, 1e-14);
    SRM_ASSERT_NEAR(mass[0], 6 * sqrt(3.0) / 4 / 3, 1e-14); /* hexagon of circumradius 1/√3 */
    /* obtuse corners: the mixed mass still sums to the area */
    pos[3] = 0.2;
    srm_cot_weights(&t, pos, 1e4, w, clamped);
    for (uint32_t e = 0; e < t.edge_count; e++) assert_true(w[e] >= 0);
    srm_mixed_voronoi_mass(&t, pos, mass);
    total = 0;
    for (int v = 0; v < 7; v++) total += mass[v];
    double area = 0;
    for (int f = 0; f < 6; f++) {
        const double *a = pos + 3 * tri[3 * f], *b = pos + 3 * tri[3 * f + 1], *c = pos + 3 * tri[3 * f + 2];
        area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    }
    SRM_ASSERT_NEAR(total, area, 1e-14);
    srm_topo_free(&t);
}

/* A flat rhombus split along its long diagonal AB: both angles opposite AB are obtuse, so
 * w_AB = cot C < 0. It is exact and kept (each triangle's stiffness is still semi-definite). */
static void test_negative_weight_is_kept(void **state)
{
    (void)state;
    const double pos[12] = {-1, 0, 0, 1, 0, 0, 0, 0.2, 0, 0, -0.2, 0};
    const uint32_t tri[6] = {0, 1, 2, 1, 0, 3};
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, tri, 2, 4, NULL));
    double w[5];
    uint8_t clamped[5];
    assert_int_equal(srm_cot_weights(&t, pos, 1e4, w, clamped), 0);
    for (uint32_t e = 0; e < t.edge_count; e++) {
        uint32_t h = t.edge_he[e], a = srm_he_src(&t, h), b = srm_he_dst(&t, h);
        bool diagonal = (a == 0 && b == 1) || (a == 1 && b == 0);
        /* cot C = (CA.CB)/|CA x CB| = -0.96/0.4 on both sides; cot A = 1/0.2 */
        SRM_ASSERT_NEAR(w[e], diagonal ? -2.4 : 2.5, 1e-13);
    }
    srm_topo_free(&t);
}

/* A needle: the angles at A and B are 1e-9 rad (cot 1e9), the one at C nearly 180 degrees.
 * Its cotangents are clamped to [0, max]: w_BC = w_CA = max / 2, w_AB = 0. */
static void test_sliver_weights_are_clamped(void **state)
{
    (void)state;
    const double pos[9] = {0, 0, 0, 1, 0, 0, 0.5, 0.5e-9, 0};
    const uint32_t tri[3] = {0, 1, 2};
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, tri, 1, 3, NULL));
    double w[3];
    uint8_t clamped[3];
    assert_int_equal(srm_cot_weights(&t, pos, 100.0, w, clamped), 3);
    for (uint32_t e = 0; e < 3; e++) {
        uint32_t h = t.edge_he[e], a = srm_he_src(&t, h), b = srm_he_dst(&t, h);
        assert_int_equal(clamped[e], 1);
        SRM_ASSERT_NEAR(w[e], a + b == 1 ? 0.0 : 50.0, 0);
    }
    srm_topo_free(&t);
}

static void test_preserve_volume(void **state)
{
    (void)state;
    srm_mesh m;
    make("@bumpy:2", &m);
    double *x = alloc_positions(&m);
    srm_flow_options opt;
    srm_flow_options_default(&opt);
    opt.preserve_volume = 1;
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.005, &opt, x, &rep, NULL));
    assert_int_equal(rep.volume_preserved, 1);
    double v0 = 0, v1 = 0;
    for (size_t f = 0; f < m.face_count; f++) {
        const uint32_t *t = m.triangles + 3 * f;
        const double *p[2][3] = {{m.positions + 3 * t[0], m.positions + 3 * t[1], m.positions + 3 * t[2]},
                                 {x + 3 * t[0], x + 3 * t[1], x + 3 * t[2]}};
        for (int k = 0; k < 2; k++) {
            const double *a = p[k][0], *b = p[k][1], *c = p[k][2];
            double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                         a[2] * (b[0] * c[1] - b[1] * c[0]);
            *(k ? &v1 : &v0) += det / 6;
        }
    }
    SRM_ASSERT_NEAR(v1 / v0, 1.0, 1e-9);
    /* and on a mesh with boundary it is not applied (the boundary is fixed) */
    srm_mesh d;
    make("@disk:4", &d);
    double *y = alloc_positions(&d);
    SRM_ASSERT_OK(srm_mean_curvature_flow(&d, 0.005, &opt, y, &rep, NULL));
    assert_int_equal(rep.volume_preserved, 0);
    free(y);
    srm_mesh_free(&d);
    free(x);
    srm_mesh_free(&m);
}

/* time 0 is an exact copy; vertices used by no face keep their position. */
static void test_time_zero_and_unused(void **state)
{
    (void)state;
    srm_mesh m;
    make("@icosphere:1", &m);
    double *x = alloc_positions(&m);
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.0, NULL, x, NULL, NULL));
    assert_memory_equal(x, m.positions, 3 * m.vertex_count * sizeof *x);
    free(x);
    m.positions = realloc(m.positions, 3 * (m.vertex_count + 1) * sizeof *m.positions);
    assert_non_null(m.positions);
    double far[3] = {70, 80, 90};
    memcpy(m.positions + 3 * m.vertex_count, far, sizeof far);
    m.vertex_count++;
    x = alloc_positions(&m);
    srm_flow_report rep;
    SRM_ASSERT_OK(srm_mean_curvature_flow(&m, 0.002, NULL, x, &rep, NULL));
    assert_memory_equal(x + 3 * (m.vertex_count - 1), far, sizeof far);
    assert_int_equal(rep.free_vertex_count, m.vertex_count - 1);
    assert_true(rep.bbox_diagonal < 2 * sqrt(3.0) + 1e-9); /* the unused far vertex is ignored */
    free(x);
    srm_mesh_free(&m);
}

static void test_rejects_bad_input(void **state)
{
    (void)state;
    srm_mesh m;
    make("@icosphere:1", &m);
    double *x = alloc_positions(&m);
    srm_error err;
    assert_int_equal(srm_mean_curvature_flow(&m, -1.0, NULL, x, NULL, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "time"));
    assert_int_equal(srm_mean_curvature_flow(&m, NAN, NULL, x, NULL, &err), SRM_ERR_INVALID);
    assert_int_equal(srm_mean_curvature_flow(&m, 0.1, NULL, NULL, NULL, &err), SRM_ERR_INVALID);
    assert_int_equal(srm_mean_curvature_flow(&m, 0.1, NULL, m.positions, NULL, &err), SRM_ERR_INVALID);
    srm_flow_options opt;
    srm_flow_options_default(&opt);
    opt.max_cot_weight = -1;
    assert_int_equal(srm_mean_curvature_flow(&m, 0.1, &opt, x, NULL, &err), SRM_ERR_INVALID);
    m.positions[4] = NAN;
    assert_int_equal(srm_mean_curvature_flow(&m, 0.1, NULL, x, NULL, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "vertex 1"));
    free(x);
    srm_mesh_free(&m);

    /* three faces on the edge (0, 1): not manifold */
    double pos[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
    uint32_t tri[9] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    srm_mesh nm = {5, 3, pos, tri, NULL, NULL};
    double y[15];
    assert_int_equal(srm_mean_curvature_flow(&nm, 0.1, NULL, y, NULL, &err), SRM_ERR_TOPOLOGY);
    assert_non_null(strstr(err.message, "manifold"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_icosahedron_shrinks_uniformly),
        cmocka_unit_test(test_icosphere_follows_sphere_law),
        cmocka_unit_test(test_flow_is_scale_free),
        cmocka_unit_test(test_plane_does_not_move),
        cmocka_unit_test(test_boundary_stays),
        cmocka_unit_test(test_slivers_are_clamped),
        cmocka_unit_test(test_collapsed_mesh_stays_finite),
        cmocka_unit_test(test_operators_on_hexagon),
        cmocka_unit_test(test_negative_weight_is_kept),
        cmocka_unit_test(test_sliver_weights_are_clamped),
        cmocka_unit_test(test_preserve_volume),
        cmocka_unit_test(test_time_zero_and_unused),
        cmocka_unit_test(test_rejects_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

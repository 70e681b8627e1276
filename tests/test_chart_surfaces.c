/* Chartification on the procedural surfaces (paper §2; tests of issue 3): for several base
 * counts and seeds the base mesh is valid — manifold, oriented, no degenerate or duplicate face,
 * and the input's Euler characteristic and boundary loops, both counted independently of the
 * library — plus orientation, determinism and several components. */
#include "test_chart_util.h"

static void chartify_ok(const srm_mesh *m, uint32_t n, uint64_t seed, srm_chart_stats *stats,
                        srm_mesh *base, uint32_t *label)
{
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = n;
    o.seed = seed;
    srm_error err;
    srm_status st = srm_chartify(m, &o, base, label, stats, &err);
    if (st != SRM_OK)
        fail_msg("chartify N=%u seed=%llu: %s", n, (unsigned long long)seed, err.message);
}

static void check_spec(const char *spec, const uint32_t *counts, int ncounts, int nseeds)
{
    srm_mesh m;
    tcu_load(spec, &m);
    uint32_t *label = malloc(m.vertex_count * sizeof *label);
    assert_non_null(label);
    for (int i = 0; i < ncounts; i++)
        for (int s = 1; s <= nseeds; s++) {
            srm_mesh base;
            srm_chart_stats st;
            chartify_ok(&m, counts[i], (uint64_t)s, &st, &base, label);
            tcu_check_base(&m, &base, label);
            assert_true(base.vertex_count >= counts[i]);
            assert_int_equal(st.base_vertices, base.vertex_count);
            assert_int_equal(st.base_faces, base.face_count);
            srm_mesh_free(&base);
        }
    free(label);
    srm_mesh_free(&m);
}

/* ---- valid base meshes ---- */

static void test_icosphere(void **state)
{
    (void)state;
    const uint32_t n[] = {4, 12, 30, 100};
    check_spec("@icosphere:4", n, 4, 2);
}

static void test_icosphere_300(void **state)
{
    (void)state;
    const uint32_t n[] = {300};
    check_spec("@icosphere:5", n, 1, 1);
}

static void test_torus(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 30, 100};
    check_spec("@torus", n, 3, 2);
}

static void test_genus2(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 30, 100};
    check_spec("@genus:2", n, 3, 2);
}

static void test_genus3(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 30};
    check_spec("@genus:3", n, 2, 2);
}

static void test_disk(void **state)
{
    (void)state;
    const uint32_t n[] = {3, 12, 30, 100};
    check_spec("@disk", n, 4, 2);
}

static void test_cylinder(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 30, 100};
    check_spec("@cylinder", n, 3, 2);
}

static void test_bumpy_farthest(void **state)
{
    (void)state;
    srm_mesh m, base;
    tcu_load("@bumpy:4", &m);
    uint32_t *label = malloc(m.vertex_count * sizeof *label);
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = 40;
    o.seeding = SRM_SEEDING_FARTHEST;
    srm_chart_stats st;
    SRM_ASSERT_OK(srm_chartify(&m, &o, &base, label, &st, NULL));
    tcu_check_base(&m, &base, label);
    srm_mesh_free(&base);
    free(label);
    srm_mesh_free(&m);
}

/* A closed surface wound outward gives a base mesh wound outward (positive volume). */
static void test_orientation_follows_input(void **state)
{
    (void)state;
    srm_mesh m, base;
    tcu_load("@icosphere:4", &m);
    uint32_t *label = malloc(m.vertex_count * sizeof *label);
    srm_chart_stats st;
    chartify_ok(&m, 30, 3, &st, &base, label);
    srm_mesh_report rep;
    SRM_ASSERT_OK(srm_mesh_analyze(&base, &rep, NULL));
    assert_true(rep.signed_volume > 0);
    srm_mesh_report_free(&rep);
    srm_mesh_free(&base);
    /* flip the input: the base flips too */
    for (size_t f = 0; f < m.face_count; f++) {
        uint32_t x = m.triangles[3 * f + 1];
        m.triangles[3 * f + 1] = m.triangles[3 * f + 2];
        m.triangles[3 * f + 2] = x;
    }
    chartify_ok(&m, 30, 3, &st, &base, label);
    SRM_ASSERT_OK(srm_mesh_analyze(&base, &rep, NULL));
    assert_true(rep.signed_volume < 0);
    srm_mesh_report_free(&rep);
    srm_mesh_free(&base);
    free(label);
    srm_mesh_free(&m);
}

/* Same seed, same base mesh (byte for byte); another seed, other seeds. */
static void test_deterministic(void **state)
{
    (void)state;
    srm_mesh m, a, b, c;
    tcu_load("@genus:2", &m);
    uint32_t *la = malloc(m.vertex_count * sizeof *la), *lb = malloc(m.vertex_count * sizeof *lb);
    srm_chart_stats st;
    chartify_ok(&m, 30, 7, &st, &a, la);
    chartify_ok(&m, 30, 7, &st, &b, lb);
    assert_int_equal(a.vertex_count, b.vertex_count);
    assert_int_equal(a.face_count, b.face_count);
    assert_memory_equal(a.positions, b.positions, 3 * a.vertex_count * sizeof(double));
    assert_memory_equal(a.triangles, b.triangles, 3 * a.face_count * sizeof(uint32_t));
    assert_memory_equal(la, lb, m.vertex_count * sizeof *la);
    chartify_ok(&m, 30, 8, &st, &c, lb);
    assert_true(c.vertex_count != a.vertex_count ||
                memcmp(a.positions, c.positions, 3 * a.vertex_count * sizeof(double)) != 0);
    srm_mesh_free(&a);
    srm_mesh_free(&b);
    srm_mesh_free(&c);
    free(la);
    free(lb);
    srm_mesh_free(&m);
}

/* Two spheres in one mesh: both are chartified, each gets its own base component. */
static void test_two_components(void **state)
{
    (void)state;
    srm_mesh s, m, base;
    tcu_load("@icosphere:3", &s);
    SRM_ASSERT_OK(srm_mesh_init(&m, 2 * s.vertex_count, 2 * s.face_count));
    for (size_t v = 0; v < s.vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            m.positions[3 * v + k] = s.positions[3 * v + k];
            m.positions[3 * (v + s.vertex_count) + k] =
                s.positions[3 * v + k] * 0.5 + (k == 0 ? 5.0 : 0.0);
        }
    for (size_t f = 0; f < 3 * s.face_count; f++) {
        m.triangles[f] = s.triangles[f];
        m.triangles[f + 3 * s.face_count] = s.triangles[f] + (uint32_t)s.vertex_count;
    }
    uint32_t *label = malloc(m.vertex_count * sizeof *label);
    srm_chart_stats st;
    chartify_ok(&m, 20, 1, &st, &base, label);
    tcu_check_base(&m, &base, label);
    long chi, loops;
    tcu_topology(&base, &chi, &loops);
    assert_int_equal(chi, 4);
    /* area 1 : 0.25 → 16 : 4 initial seeds */
    assert_int_equal(st.initial_seeds, 20);
    srm_mesh_free(&base);
    free(label);
    srm_mesh_free(&m);
    srm_mesh_free(&s);
}

/* A spike (one vertex pulled out to three times the radius) gives even a one-vertex tile a
 * large normal error; such small tiles are exempt from the normal condition, so chartification
 * still succeeds at small ε (it used to get stuck with nothing left to split). */
static void test_spike_small_normal_eps(void **state)
{
    (void)state;
    srm_mesh m;
    tcu_load("@icosphere:4", &m);
    uint32_t top = 0;
    for (uint32_t v = 0; v < m.vertex_count; v++)
        if (m.positions[3 * (size_t)v + 2] > m.positions[3 * (size_t)top + 2]) top = v;
    for (int k = 0; k < 3; k++) m.positions[3 * (size_t)top + k] *= 3.0;
    const double eps[] = {0.05, 0.01};
    uint32_t *label = malloc(m.vertex_count * sizeof *label);
    assert_non_null(label);
    for (int i = 0; i < 2; i++) {
        srm_chart_options o;
        srm_chart_options_default(&o);
        o.base_vertices = 40;
        o.normal_eps = eps[i];
        srm_mesh base;
        srm_chart_stats st;
        srm_error err;
        if (srm_chartify(&m, &o, &base, label, &st, &err) != SRM_OK) fail_msg("eps %g: %s", eps[i], err.message);
        tcu_check_base(&m, &base, label);
        assert_true(st.seeds_added[SRM_CHART_NORMAL] > 0); /* the condition is active */
        srm_mesh_free(&base);
    }
    free(label);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_icosphere),
        cmocka_unit_test(test_icosphere_300),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_genus2),
        cmocka_unit_test(test_genus3),
        cmocka_unit_test(test_disk),
        cmocka_unit_test(test_cylinder),
        cmocka_unit_test(test_bumpy_farthest),
        cmocka_unit_test(test_orientation_follows_input),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_two_components),
        cmocka_unit_test(test_spike_small_normal_eps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* Chartification of the real models in ../shared/models (skipped when absent): after cleaning
 * (bunny has unreferenced vertices, horse is wound inward), the base mesh is valid with the
 * input's Euler characteristic and boundary loops (counted independently), for the paper's base
 * counts and a few others, and several seeds. */
#include "test_chart_util.h"

static void check_model(const char *file, const uint32_t *counts, int ncounts, int nseeds,
                        long chi_expected, long loops_expected)
{
    const char *path = srm_test_model_path(file);
    if (!path) {
        skip();
        return;
    }
    srm_mesh m;
    tcu_load(path, &m);
    long chi, loops;
    tcu_topology(&m, &chi, &loops);
    assert_int_equal(chi, chi_expected); /* SOURCES.md */
    assert_int_equal(loops, loops_expected);
    uint32_t *label = malloc(m.vertex_count * sizeof *label);
    assert_non_null(label);
    for (int i = 0; i < ncounts; i++)
        for (int s = 1; s <= nseeds; s++) {
            srm_chart_options o;
            srm_chart_options_default(&o);
            o.base_vertices = counts[i];
            o.seed = (uint64_t)s;
            srm_mesh base;
            srm_chart_stats st;
            srm_error err;
            if (srm_chartify(&m, &o, &base, label, &st, &err) != SRM_OK)
                fail_msg("%s N=%u seed %d: %s", file, counts[i], s, err.message);
            tcu_check_base(&m, &base, label);
            assert_true(base.vertex_count >= counts[i]);
            print_message("%s N=%u seed %d: %zu base vertices, %u iterations, %s\n", file,
                          counts[i], s, base.vertex_count, st.iterations,
                          st.converged ? "converged" : st.reason);
            srm_mesh_free(&base);
        }
    free(label);
    srm_mesh_free(&m);
}

static void test_bunny(void **state)
{
    (void)state;
    const uint32_t n[] = {149, 300};
    check_model("bunny.obj", n, 2, 2, -3, 5);
}

static void test_horse(void **state)
{
    (void)state;
    const uint32_t n[] = {180};
    check_model("horse.off", n, 1, 2, 2, 0);
}

static void test_3holes(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 27, 100};
    check_model("3holes.off", n, 3, 2, -4, 0);
}

static void test_eight(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 30};
    check_model("eight.off", n, 2, 3, -2, 0);
}

static void test_camelhead(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 30, 100};
    check_model("camelhead.off", n, 3, 2, 1, 1);
}

static void test_face(void **state)
{
    (void)state;
    const uint32_t n[] = {30, 100};
    check_model("face.obj", n, 2, 2, 1, 1);
}

static void test_fandisk(void **state)
{
    (void)state;
    const uint32_t n[] = {12, 30, 100};
    check_model("fandisk.obj", n, 3, 2, 2, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bunny),     cmocka_unit_test(test_horse),
        cmocka_unit_test(test_3holes),    cmocka_unit_test(test_eight),
        cmocka_unit_test(test_camelhead), cmocka_unit_test(test_face),
        cmocka_unit_test(test_fandisk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

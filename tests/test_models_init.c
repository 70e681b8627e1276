/* Initial parameterization on the real test models (issue 4): bunny (base 149, open: 5 holes),
 * horse (180, closed), 3holes (genus 3), camelhead (disk): every used vertex has a valid u in its
 * tile's star, tile corners land on base face barycenters (all but at most 1 in 100: where a
 * convoluted tile boundary meets two corners in the wrong order, measured: bunny 0 of 397,
 * horse 1 of 508, 3holes 0 of 160, camelhead 1 of 249), and no triangle is flipped in its
 * tile's chart. Skipped when ../shared/models is absent. */
#include "test_init_util.h"

static void check_model(const char *file, uint32_t n)
{
    const char *path = srm_test_model_path(file);
    if (!path) {
        skip();
        return;
    }
    tiu_run r;
    tiu_run_init(&r, path, n, 1);
    tiu_check_valid(&r);
    uint32_t misplaced, eligible = tiu_check_corners(&r, &misplaced);
    assert_true(2 * eligible >= r.base.topo.face_count);
    if (100 * misplaced > eligible) fail_msg("%s: %u of %u tile corners off their barycenter", file, misplaced, eligible);
    tiu_check_tile_flips(&r, file);
    assert_int_equal(r.stats.unmatched_vertices, 0);
    assert_int_equal(r.stats.tangled_tiles, 0);
    assert_int_equal(r.stats.outside_values, 0);
    tiu_run_free(&r);
}

static void test_bunny(void **state)
{
    (void)state;
    check_model("bunny.obj", 149);
}

static void test_horse(void **state)
{
    (void)state;
    check_model("horse.off", 180);
}

static void test_3holes(void **state)
{
    (void)state;
    check_model("3holes.off", 60);
}

static void test_camelhead(void **state)
{
    (void)state;
    check_model("camelhead.off", 100);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bunny),
        cmocka_unit_test(test_horse),
        cmocka_unit_test(test_3holes),
        cmocka_unit_test(test_camelhead),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

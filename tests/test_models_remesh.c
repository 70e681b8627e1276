/* The remesher on the real models of ../shared/models (skipped when absent): the invariants of
 * remesh_check.h at the paper's base counts (bunny 149, horse 180, Holes3-like 3holes 27) and
 * on the open camel head, with at most two output faces in 10⁴ flipped against the input
 * (srm_count_flipped_faces) after the unfolding. At level 3 the folds go from 1 (bunny), 6
 * (horse), 0 (3holes), 5 (camelhead) to 0, 3, 0, 0: the unfolding leaves a fold at a thin tip
 * (a horse ear, a hoof's lip) rather than shave the tip off, which cost horse 1.8 % of the
 * diagonal in max distance at level 3. */
#include "remesh_check.h"

static void check_file(const char *name, uint32_t base, uint32_t level)
{
    const char *path = srm_test_model_path(name);
    if (!path) skip();
    srm_mesh in;
    srm_error err;
    srm_error_clear(&err);
    SRM_ASSERT_OK(srm_load_mesh(path, &in, NULL, &err));
    SRM_ASSERT_OK(srm_mesh_clean(&in, NULL, NULL, &err));
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = base;
    opt.level = level;
    srm_result *r = NULL;
    srm_status st = srm_remesh(&in, &opt, &r, &err);
    if (st != SRM_OK) fail_msg("remesh %s: %s", name, err.message);
    /* a fold at a thin tip the unfolding may not shave off (unfold.c, cuts_off) */
    check_remesh_invariants_flips(&in, r, 2e-4);
    srm_result_free(r);
    srm_mesh_free(&in);
}

static void test_bunny(void **state)
{
    (void)state;
    check_file("bunny.obj", 149, 3);
}

static void test_horse(void **state)
{
    (void)state;
    check_file("horse.off", 180, 3);
}

static void test_3holes(void **state)
{
    (void)state;
    check_file("3holes.off", 27, 3);
}

static void test_camelhead(void **state)
{
    (void)state;
    check_file("camelhead.off", 100, 3);
}

/* Issue 7's measurement: one optimization pass brings the horse at level 4 closer to its
 * input than the initial parameterization, in RMS and in max distance. With the paper's
 * energy alone it does not (RMS +19 %, max +58 %: the smooth map squeezes the ear tips); the
 * stretch term is what makes it hold. */
static void test_horse_closer_after_one_pass(void **state)
{
    (void)state;
    const char *path = srm_test_model_path("horse.off");
    if (!path) skip();
    srm_mesh in;
    SRM_ASSERT_OK(srm_load_mesh(path, &in, NULL, NULL));
    SRM_ASSERT_OK(srm_mesh_clean(&in, NULL, NULL, NULL));
    srm_distance_options dopt;
    srm_distance_options_default(&dopt);
    dopt.samples = 400000;
    srm_distance_result d[2];
    for (uint32_t passes = 0; passes < 2; passes++) {
        srm_options opt;
        srm_options_default(&opt);
        opt.chart.base_vertices = 180;
        opt.level = 4;
        opt.passes = passes;
        srm_result *r = NULL;
        SRM_ASSERT_OK(srm_remesh(&in, &opt, &r, NULL));
        SRM_ASSERT_OK(srm_mesh_distance(&in, &r->mesh, &dopt, &d[passes], NULL));
        srm_result_free(r);
    }
    if (!(d[1].both.rms < d[0].both.rms && d[1].both.max < d[0].both.max))
        fail_msg("passes 0 -> 1: rms %g -> %g, max %g -> %g (relative)", d[0].both.rms_rel,
                 d[1].both.rms_rel, d[0].both.max_rel, d[1].both.max_rel);
    srm_mesh_free(&in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bunny),
        cmocka_unit_test(test_horse),
        cmocka_unit_test(test_3holes),
        cmocka_unit_test(test_camelhead),
        cmocka_unit_test(test_horse_closer_after_one_pass),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

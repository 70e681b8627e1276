/* Failure safety of the whole remesher under memory exhaustion (issue 10): srm_remesh on a small
 * model with the Nth allocation of the library failing, for N = 1, 2, 3, ... up to the total
 * count of a successful run (with a stride, to stay fast). Every run must return a clean error
 * (SRM_ERR_NOMEM, or another status with a message) and no result, and must free everything it
 * allocated: the hook counts live blocks, so a leak shows up in the very run that caused it
 * (and ASan's leak checker catches memory that bypasses the hooks). The run is on one thread,
 * so that the Nth allocation is the same one every time. */
#include "testutil.h"

#include "core/core.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

static void options(srm_options *opt)
{
    srm_options_default(opt);
    opt->chart.base_vertices = 12;
    opt->level = 2;
    opt->passes = 1;
    opt->threads = 1;
    opt->fit = 1; /* the last stage too */
}

/* Runs srm_remesh with the hooks failing at call fail_at (0: never); returns its status and
 * leaves the hooks' counters for the caller. */
static srm_status remesh_with_hooks(const srm_mesh *in, srm_test_counting_hooks *h, size_t fail_at, srm_error *err)
{
    srm_options opt;
    options(&opt);
    *h = (srm_test_counting_hooks){0, fail_at, 0, 0};
    srm_allocator a = srm_test_counting_allocator(h);
    srm_result *r = NULL;
    srm_error_clear(err);
    srm_set_allocator(&a);
    srm_status st = srm_remesh(in, &opt, &r, err);
    if (st != SRM_OK) assert_null(r);
    srm_result_free(r);
    srm_set_allocator(NULL);
    return st;
}

static void check_model(const char *spec, size_t max_runs)
{
    srm_mesh in;
    srm_error err;
    SRM_ASSERT_OK(srm_procedural(spec, &in, &err));
    srm_test_counting_hooks h;
    srm_status st = remesh_with_hooks(&in, &h, 0, &err);
    if (st != SRM_OK) fail_msg("%s: the run without failures failed: %s", spec, err.message);
    assert_int_equal(h.live, 0);
    const size_t total = h.calls;
    assert_true(total > 10);
    /* every call of the first 64 (set-up and the early stages), then a stride over the rest */
    size_t stride = total / max_runs + 1, runs = 0, nomem = 0, other = 0, ok = 0;
    for (size_t n = 1; n <= total; n += n < 64 ? 1 : stride) {
        st = remesh_with_hooks(&in, &h, n, &err);
        runs++;
        if (h.live != 0) fail_msg("%s: allocation %zu failing leaks %ld blocks (%s)", spec, n, h.live, err.message);
        if (h.failed == 0) fail_msg("%s: allocation %zu was never made (%zu calls): not deterministic", spec, n, h.calls);
        if (st == SRM_OK) {
            ok++; /* the failure was absorbed (a fallback); the result was valid and freed */
            print_message("%s: allocation %zu failing was absorbed\n", spec, n);
            continue;
        }
        if (err.message[0] == '\0') fail_msg("%s: allocation %zu failing gives %s without a message", spec, n, srm_status_str(st));
        if (err.status != st)
            fail_msg("%s: allocation %zu: returned %s but the error says %s", spec, n, srm_status_str(st),
                     srm_status_str(err.status));
        if (st == SRM_ERR_NOMEM) {
            nomem++;
        } else {
            other++;
            print_message("%s: allocation %zu failing gives %s: %s\n", spec, n, srm_status_str(st), err.message);
        }
    }
    print_message("%s: %zu allocations in a full run; %zu failure runs: %zu NOMEM, %zu other errors, %zu absorbed\n",
                  spec, total, runs, nomem, other, ok);
    /* an allocation failure is reported as what it is */
    assert_int_equal(other, 0);
    assert_true(nomem > runs / 2);
    srm_mesh_free(&in);
}

static void test_sphere(void **state)
{
    (void)state;
    check_model("@icosphere:2", 300);
}

static void test_torus(void **state)
{
    (void)state;
    check_model("@torus:1,0.4,24,12", 300);
}

/* a tube four vertices around: chartification refines it (src/chart/squeezed.c) */
static void test_thin_torus(void **state)
{
    (void)state;
    check_model("@torus:1,0.1,48,4", 300);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_thin_torus),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

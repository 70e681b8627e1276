/* Built-in models: counts by formula, Euler characteristic, boundary loops and genus against
 * the analytic topology of each shape, geometry (radii, planarity, volume), orientation,
 * triangle shape, and clear errors for bad specs. */
#include "testutil.h"

#include "core/core.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

static void load(const char *spec, srm_mesh *m, srm_mesh_report *r)
{
    srm_error err;
    srm_error_clear(&err);
    srm_status st = srm_procedural(spec, m, &err);
    if (st != SRM_OK) fail_msg("%s: %s", spec, err.message);
    SRM_ASSERT_OK(srm_mesh_analyze(m, r, NULL));
}

/* Every built-in model must be a clean, consistently oriented manifold. */
static void assert_clean_manifold(const char *spec, const srm_mesh_report *r)
{
    if (!r->manifold || !r->oriented || r->degenerate_face_count || r->duplicate_face_count ||
        r->unreferenced_vertex_count || r->nonfinite_vertex_count || r->component_count != 1 ||
        r->coincident_vertex_count)
        fail_msg("%s: manifold %d oriented %d degenerate %zu duplicate %zu unreferenced %zu "
                 "components %zu coincident %zu",
                 spec, r->manifold, r->oriented, r->degenerate_face_count, r->duplicate_face_count,
                 r->unreferenced_vertex_count, r->component_count, r->coincident_vertex_count);
}

static void assert_topology(const char *spec, const srm_mesh_report *r, long euler, size_t loops,
                            long genus)
{
    if (r->euler != euler || r->boundary_loop_count != loops || !r->genus_defined ||
        r->genus != genus)
        fail_msg(
            "%s: euler %ld (expected %ld), loops %zu (expected %zu), genus %ld/%d (expected %ld)",
            spec, r->euler, euler, r->boundary_loop_count, loops, r->genus, r->genus_defined,
            genus);
}

static double smallest_angle_deg(const srm_mesh *m)
{
    double worst = 180;
    for (size_t f = 0; f < m->face_count; f++)
        for (int k = 0; k < 3; k++) {
            const double *a = m->positions + 3 * m->triangles[3 * f + k];
            const double *b = m->positions + 3 * m->triangles[3 * f + (k + 1) % 3];
            const double *c = m->positions + 3 * m->triangles[3 * f + (k + 2) % 3];
            double u[3], v[3], uu = 0, vv = 0, uv = 0;
            for (int i = 0; i < 3; i++) {
                u[i] = b[i] - a[i];
                v[i] = c[i] - a[i];
                uu += u[i] * u[i];
                vv += v[i] * v[i];
                uv += u[i] * v[i];
            }
            double ang = acos(fmax(-1.0, fmin(1.0, uv / sqrt(uu * vv)))) * 180 / PI;
            if (ang < worst) worst = ang;
        }
    return worst;
}

static void face_normal(const srm_mesh *m, size_t f, double n[3], double centroid[3])
{
    const double *a = m->positions + 3 * m->triangles[3 * f],
                 *b = m->positions + 3 * m->triangles[3 * f + 1],
                 *c = m->positions + 3 * m->triangles[3 * f + 2];
    double u[3], v[3];
    for (int i = 0; i < 3; i++) {
        u[i] = b[i] - a[i];
        v[i] = c[i] - a[i];
        centroid[i] = (a[i] + b[i] + c[i]) / 3;
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
}

static void test_icosphere_counts_and_radius(void **state)
{
    (void)state;
    for (int k = 0; k <= 4; k++) {
        char spec[32];
        snprintf(spec, sizeof spec, "@icosphere:%d", k);
        srm_mesh m;
        srm_mesh_report r;
        load(spec, &m, &r);
        size_t pow4 = (size_t)1 << (2 * k);
        assert_int_equal(m.vertex_count, 10 * pow4 + 2);
        assert_int_equal(m.face_count, 20 * pow4);
        assert_int_equal(r.edge_count, 30 * pow4);
        assert_clean_manifold(spec, &r);
        assert_topology(spec, &r, 2, 0, 0);
        assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
        for (size_t v = 0; v < m.vertex_count; v++) {
            const double *p = m.positions + 3 * v;
            SRM_ASSERT_NEAR(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 1e-12);
        }
        /* inscribed polyhedron: volume below the ball's, approaching it */
        assert_true(r.signed_volume < 4 * PI / 3);
        if (k == 4) assert_true(r.signed_volume > 0.99 * 4 * PI / 3);
        assert_true(smallest_angle_deg(&m) > 30);
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
    srm_mesh m;
    srm_mesh_report r;
    load("@icosphere", &m, &r); /* default SUBDIV 4, as documented */
    assert_int_equal(m.vertex_count, 10 * 256 + 2);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void test_torus(void **state)
{
    (void)state;
    const char *specs[] = {"@torus", "@torus:2,0.5,60,20", "@torus:,0.2"};
    const double R[] = {1, 2, 1}, rr[] = {0.4, 0.5, 0.2};
    for (int i = 0; i < 3; i++) {
        srm_mesh m;
        srm_mesh_report r;
        load(specs[i], &m, &r);
        assert_clean_manifold(specs[i], &r);
        assert_topology(specs[i], &r, 0, 0, 1);
        assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
        double exact = 2 * PI * PI * R[i] * rr[i] * rr[i];
        SRM_ASSERT_NEAR(r.signed_volume / exact, 1.0, 0.03); /* inscribed polyhedron */
        SRM_ASSERT_NEAR(r.bbox_max[0], R[i] + rr[i], 1e-12);
        SRM_ASSERT_NEAR(r.bbox_max[2], rr[i], 0.01 * rr[i]);
        if (i < 2) assert_true(smallest_angle_deg(&m) > 20); /* the thin one has long cells */
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
    srm_mesh m;
    srm_mesh_report r;
    load("@torus:1,0.4,30,12", &m, &r);
    assert_int_equal(m.vertex_count, 30 * 12);
    assert_int_equal(m.face_count, 2 * 30 * 12);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void test_genus(void **state)
{
    (void)state;
    for (long g = 0; g <= 4; g++) {
        char spec[32];
        snprintf(spec, sizeof spec, "@genus:%ld", g);
        srm_mesh m;
        srm_mesh_report r;
        load(spec, &m, &r);
        assert_clean_manifold(spec, &r);
        assert_topology(spec, &r, 2 - 2 * g, 0, g);
        assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
        double angle = smallest_angle_deg(&m);
        if (angle < 20) fail_msg("%s: smallest angle %.2f degrees", spec, angle);
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
    /* levels keep the topology: the coarse polyhedron already has the right chi */
    for (long levels = 0; levels <= 2; levels++) {
        char spec[32];
        snprintf(spec, sizeof spec, "@genus:3,%ld", levels);
        srm_mesh m;
        srm_mesh_report r;
        load(spec, &m, &r);
        assert_clean_manifold(spec, &r);
        assert_topology(spec, &r, -4, 0, 3);
        assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
}

static void test_disk(void **state)
{
    (void)state;
    const int rings[] = {1, 2, 5, 40};
    for (int i = 0; i < 4; i++) {
        char spec[32];
        snprintf(spec, sizeof spec, "@disk:%d", rings[i]);
        srm_mesh m;
        srm_mesh_report r;
        load(spec, &m, &r);
        size_t n = (size_t)rings[i];
        assert_int_equal(m.vertex_count, 1 + 3 * n * (n + 1));
        assert_clean_manifold(spec, &r);
        assert_topology(spec, &r, 1, 1, 0);
        assert_int_equal(r.boundary_edge_count, 6 * n);
        assert_int_equal(r.orientation, SRM_ORIENTATION_OPEN);
        size_t on_circle = 0;
        for (size_t v = 0; v < m.vertex_count; v++) {
            const double *p = m.positions + 3 * v;
            assert_true(p[2] == 0.0);
            double rad = sqrt(p[0] * p[0] + p[1] * p[1]);
            assert_true(rad <= 1 + 1e-12);
            on_circle += fabs(rad - 1) < 1e-12;
        }
        assert_int_equal(on_circle, 6 * n);
        for (size_t f = 0; f < m.face_count; f++) { /* all CCW seen from +z */
            double nrm[3], c[3];
            face_normal(&m, f, nrm, c);
            assert_true(nrm[2] > 0);
        }
        assert_true(smallest_angle_deg(&m) > 25);
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
}

static void test_cylinder(void **state)
{
    (void)state;
    const char *specs[] = {"@cylinder", "@cylinder:1,12,4"};
    const double height[] = {2, 1};
    for (int i = 0; i < 2; i++) {
        srm_mesh m;
        srm_mesh_report r;
        load(specs[i], &m, &r);
        assert_clean_manifold(specs[i], &r);
        assert_topology(specs[i], &r, 0, 2, 0);
        for (size_t v = 0; v < m.vertex_count; v++) {
            const double *p = m.positions + 3 * v;
            SRM_ASSERT_NEAR(p[0] * p[0] + p[1] * p[1], 1.0, 1e-12);
            assert_true(fabs(p[2]) <= 0.5 * height[i] + 1e-12);
        }
        SRM_ASSERT_NEAR(r.bbox_max[2] - r.bbox_min[2], height[i], 1e-12);
        for (size_t f = 0; f < m.face_count; f++) { /* normals point away from the axis */
            double nrm[3], c[3];
            face_normal(&m, f, nrm, c);
            assert_true(nrm[0] * c[0] + nrm[1] * c[1] > 0);
        }
        assert_true(smallest_angle_deg(&m) > 25);
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
    srm_mesh m;
    srm_mesh_report r;
    load("@cylinder:1,12,4", &m, &r);
    assert_int_equal(m.vertex_count, 48);
    assert_int_equal(m.face_count, 2 * 12 * 3);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void test_bumpy(void **state)
{
    (void)state;
    const char *specs[] = {"@bumpy", "@bumpy:3,0.3,6", "@bumpy:2,0"};
    const double amp[] = {0.2, 0.3, 0};
    for (int i = 0; i < 3; i++) {
        srm_mesh m;
        srm_mesh_report r;
        load(specs[i], &m, &r);
        assert_clean_manifold(specs[i], &r);
        assert_topology(specs[i], &r, 2, 0, 0);
        assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
        double rmin = 2, rmax = 0;
        for (size_t v = 0; v < m.vertex_count; v++) {
            const double *p = m.positions + 3 * v;
            double rad = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            rmin = fmin(rmin, rad);
            rmax = fmax(rmax, rad);
        }
        assert_true(rmin >= 1 - amp[i] - 1e-12 && rmax <= 1 + amp[i] + 1e-12);
        if (amp[i] > 0) assert_true(rmax - rmin > amp[i]); /* the bumps are really there */
        for (size_t f = 0; f < m.face_count; f++) { /* star-shaped: every face looks outward */
            double nrm[3], c[3];
            face_normal(&m, f, nrm, c);
            assert_true(nrm[0] * c[0] + nrm[1] * c[1] + nrm[2] * c[2] > 0);
        }
        assert_true(smallest_angle_deg(&m) > 20);
        srm_mesh_report_free(&r);
        srm_mesh_free(&m);
    }
}

static void test_bad_specs(void **state)
{
    (void)state;
    const char *bad[] = {"@nosuch",
                         "@icosphere:20",
                         "@icosphere:2.5",
                         "@icosphere:x",
                         "@icosphere:-1",
                         "@torus:1,2",
                         "@torus:1,0.5,2",
                         "@genus:1,2,3",
                         "@genus:-1",
                         "@genus:33",
                         "@disk:0",
                         "@cylinder:0",
                         "@bumpy:3,0.9",
                         "icosphere",
                         "@",
                         "@torus:1,0.4,4096,4096",
                         "@icosphere:",
                         "@icosphere:1e400",
                         "@icosphere:nan"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        srm_mesh m;
        srm_error err;
        srm_error_clear(&err);
        srm_status st = srm_procedural(bad[i], &m, &err);
        if (!strcmp(bad[i], "@icosphere:")) { /* an empty parameter is the default */
            assert_int_equal(st, SRM_OK);
            srm_mesh_free(&m);
            continue;
        }
        if (st != SRM_ERR_INVALID) fail_msg("%s: status %s", bad[i], srm_status_str(st));
        assert_true(strlen(err.message) > 10);
        assert_non_null(strstr(err.message, bad[i]));
        assert_int_equal(m.vertex_count, 0);
        assert_null(m.positions);
    }
    srm_mesh m;
    srm_error err;
    srm_error_clear(&err);
    assert_int_equal(srm_procedural("@icosphere:20", &m, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "SUBDIV"));
    assert_int_equal(srm_procedural("@nosuch", &m, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "@genus")); /* lists what exists */
}

static void test_help_lists_every_model(void **state)
{
    (void)state;
    const char *help = srm_procedural_help();
    const char *names[] = {"@icosphere", "@torus", "@genus", "@disk", "@cylinder", "@bumpy"};
    for (int i = 0; i < 6; i++) {
        assert_non_null(strstr(help, names[i]));
        /* and each one listed builds with its defaults */
        srm_mesh m;
        SRM_ASSERT_OK(srm_procedural(names[i], &m, NULL));
        assert_true(m.vertex_count >= 2000 && m.vertex_count <= 12000);
        srm_mesh_free(&m);
    }
}

static void test_deterministic(void **state)
{
    (void)state;
    srm_mesh a, b;
    SRM_ASSERT_OK(srm_procedural("@genus:2", &a, NULL));
    SRM_ASSERT_OK(srm_procedural("@genus:2", &b, NULL));
    assert_int_equal(a.vertex_count, b.vertex_count);
    assert_memory_equal(a.positions, b.positions, 3 * a.vertex_count * sizeof(double));
    assert_memory_equal(a.triangles, b.triangles, 3 * a.face_count * sizeof(uint32_t));
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

/* ---- allocation failures: NOMEM, an empty mesh, no leak ---- */

typedef struct fail_after {
    long remaining;
} fail_after;

static void *failing_malloc(size_t size, void *user)
{
    fail_after *f = user;
    return f->remaining-- <= 0 ? NULL : malloc(size);
}

static void *failing_realloc(void *p, size_t size, void *user)
{
    fail_after *f = user;
    return f->remaining-- <= 0 ? NULL : realloc(p, size);
}

static void plain_free(void *p, void *user)
{
    (void)user;
    free(p);
}

static void test_allocation_failures(void **state)
{
    (void)state;
    const char *specs[] = {"@genus:1,2", "@bumpy:2", "@disk:3", "@torus:1,0.4,8,4",
                           "@cylinder:1,8,3"};
    for (size_t i = 0; i < sizeof specs / sizeof specs[0]; i++) {
        int failures = 0, successes = 0;
        for (long n = 0; n < 40; n++) {
            fail_after f = {n};
            srm_allocator a = {failing_malloc, failing_realloc, plain_free, &f};
            srm_mesh m;
            srm_error err;
            srm_error_clear(&err);
            srm_set_allocator(&a);
            srm_status st = srm_procedural(specs[i], &m, &err);
            srm_set_allocator(NULL);
            if (st == SRM_OK) {
                successes++;
                srm_mesh_free(&m);
                continue;
            }
            failures++;
            assert_int_equal(st, SRM_ERR_NOMEM);
            assert_true(err.message[0] != 0);
            assert_null(m.positions);
            assert_null(m.triangles);
        }
        assert_true(failures > 0 && successes > 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_icosphere_counts_and_radius),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_genus),
        cmocka_unit_test(test_disk),
        cmocka_unit_test(test_cylinder),
        cmocka_unit_test(test_bumpy),
        cmocka_unit_test(test_bad_specs),
        cmocka_unit_test(test_help_lists_every_model),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_allocation_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

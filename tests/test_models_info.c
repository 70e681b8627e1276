/* srm_mesh_analyze on every file of ../shared/models against the table of SOURCES.md (counts,
 * Euler characteristic, boundary loops, genus, orientation), which was computed by an
 * independent script; horse.off is the closed mesh wound inward that cleaning must flip.
 * Skipped when the models folder is absent. */
#include "testutil.h"

#include <stdbool.h>
#include <stdio.h>

typedef struct expected_model {
    const char *file;
    size_t vertices, used_vertices, faces;
    long euler;
    size_t boundary_loops;
    long genus;           /* -1: not given (several components) */
    int orientation_sign; /* +1 out, -1 in, 0 not given ("(open)") */
    size_t components;
} expected_model;

/* SOURCES.md table (shared/models/SOURCES.md): V (used), F, chi, b, g, orient.; components from
 * the notes (one each except the dragon's 151). */
static const expected_model models[] = {
    {"bunny.obj", 35947, 34834, 69451, -3, 5, 0, +1, 1},
    {"horse.off", 48485, 48485, 96966, 2, 0, 0, -1, 1},
    {"fandisk.obj", 6475, 6475, 12946, 2, 0, 0, +1, 1},
    {"spot.off", 2930, 2930, 5856, 2, 0, 0, +1, 1},
    {"max-planck-decimated.obj", 5272, 5272, 10540, 2, 0, 0, +1, 1},
    {"3holes.off", 3596, 3596, 7200, -4, 0, 3, +1, 1},
    {"eight.off", 766, 766, 1536, -2, 0, 2, +1, 1},
    {"camelhead.off", 11381, 11381, 22704, 1, 1, 0, 0, 1},
    {"face.obj", 25905, 25905, 51712, 1, 1, 0, 0, 1},
    {"dragon.off", 437645, 437645, 871414, -197, 407, -1, +1, 151},
};

static bool load(const char *name, srm_mesh *m, srm_mesh_report *r)
{
    const char *path = srm_test_model_path(name);
    if (!path) return false;
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_status st = srm_read_mesh(path, m, NULL, &err);
    if (st != SRM_OK) fail_msg("%s: %s", name, err.message);
    SRM_ASSERT_OK(srm_mesh_analyze(m, r, NULL));
    return true;
}

static void check_report(const expected_model *e, const srm_mesh_report *rp);

static void check_model(const expected_model *e)
{
    srm_mesh m;
    srm_mesh_report r;
    if (!strcmp(e->file, "dragon.off")) return; /* read once, in test_dragon_components */
    if (!load(e->file, &m, &r)) {
        printf("skipping %s: not in the models folder\n", e->file);
        return;
    }
    check_report(e, &r);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void check_report(const expected_model *e, const srm_mesh_report *rp)
{
    srm_mesh_report r = *rp;
    printf("%s: V %zu (%zu used) F %zu E %zu chi %ld b %zu genus %ld components %zu\n", e->file,
           r.vertex_count, r.used_vertex_count, r.face_count, r.edge_count, r.euler,
           r.boundary_loop_count, r.genus, r.component_count);
    assert_int_equal(r.vertex_count, e->vertices);
    assert_int_equal(r.used_vertex_count, e->used_vertices);
    assert_int_equal(r.unreferenced_vertex_count, e->vertices - e->used_vertices);
    assert_int_equal(r.face_count, e->faces);
    assert_int_equal(r.euler, e->euler);
    assert_int_equal(r.edge_count,
                     (long)e->used_vertices + (long)e->faces - e->euler); /* chi = V - E + F */
    assert_int_equal(r.boundary_loop_count, e->boundary_loops);
    assert_int_equal(r.component_count, e->components);
    if (e->genus >= 0) {
        assert_true(r.genus_defined);
        assert_int_equal(r.genus, e->genus);
    } else {
        assert_false(r.genus_defined);
    }
    /* SOURCES.md: edge- and vertex-manifold, consistently oriented, no repeated-index faces */
    assert_true(r.manifold);
    assert_int_equal(r.non_manifold_edge_count, 0);
    assert_int_equal(r.non_manifold_vertex_count, 0);
    assert_true(r.oriented);
    assert_int_equal(r.repeated_index_face_count, 0);
    assert_int_equal(r.duplicate_face_count, 0);
    assert_int_equal(r.nonfinite_vertex_count, 0);
    if (e->orientation_sign)
        assert_true(e->orientation_sign > 0 ? r.signed_volume > 0 : r.signed_volume < 0);
    if (e->boundary_loops == 0 && e->components == 1)
        assert_int_equal(r.orientation,
                         e->orientation_sign > 0 ? SRM_ORIENTATION_OUT : SRM_ORIENTATION_IN);
    else
        assert_int_equal(r.orientation, SRM_ORIENTATION_OPEN);
    if (strcmp(e->file, "dragon.off")) {
        /* "no exactly coincident vertex positions", "no degenerate faces" */
        assert_int_equal(r.coincident_vertex_count, 0);
        assert_int_equal(r.degenerate_face_count, 0);
    }
}

static void test_all_models(void **state)
{
    (void)state;
    if (!srm_test_models_dir()) skip();
    for (size_t i = 0; i < sizeof models / sizeof models[0]; i++)
        check_model(&models[i]);
}

static void test_dragon_components(void **state)
{
    (void)state;
    srm_mesh m;
    srm_mesh_report r;
    if (!load("dragon.off", &m, &r)) skip();
    check_report(&models[sizeof models / sizeof models[0] - 1], &r);
    /* SOURCES.md: largest component 436846 V, 870887 F, chi = -347, 257 loops, genus 46; the
     * other 150 components have at most 85 faces; 2100 vertices repeat another's position. */
    const srm_component_report *c = &r.components[0];
    assert_int_equal(c->vertex_count, 436846);
    assert_int_equal(c->face_count, 870887);
    assert_int_equal(c->euler, -347);
    assert_int_equal(c->boundary_loop_count, 257);
    assert_true(c->genus_defined);
    assert_int_equal(c->genus, 46);
    for (size_t i = 1; i < r.component_count; i++)
        assert_true(r.components[i].face_count <= 85);
    assert_int_equal(r.coincident_vertex_count, 2100);
    /* Not in SOURCES.md (its "no degenerate faces" is about repeated indices): the scan has
     * faces with two corners at the same position, hence zero area. A separate script over
     * the file's coordinates counts 108 of them (all with an exactly zero cross product). */
    assert_int_equal(r.degenerate_face_count, 108);
    assert_int_equal(r.repeated_index_face_count, 0);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void test_horse_is_flipped_outward(void **state)
{
    (void)state;
    srm_mesh m;
    srm_mesh_report r;
    if (!load("horse.off", &m, &r)) skip();
    assert_int_equal(r.orientation, SRM_ORIENTATION_IN); /* SOURCES.md: "face inward" */
    double before = r.signed_volume;
    srm_mesh_report_free(&r);
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL));
    assert_true(rep.flipped);
    assert_int_equal(rep.removed_unreferenced_vertices + rep.removed_duplicate_faces, 0);
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_int_equal(r.orientation, SRM_ORIENTATION_OUT);
    SRM_ASSERT_NEAR(r.signed_volume, -before, 1e-12 * -before);
    assert_int_equal(r.vertex_count, 48485);
    assert_int_equal(r.face_count, 96966);
    assert_int_equal(r.genus, 0);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

static void test_bunny_cleaning_drops_unreferenced(void **state)
{
    (void)state;
    srm_mesh m;
    srm_mesh_report r;
    if (!load("bunny.obj", &m, &r)) skip();
    srm_mesh_report_free(&r);
    srm_clean_report rep;
    SRM_ASSERT_OK(srm_mesh_clean(&m, NULL, &rep, NULL));
    assert_int_equal(rep.removed_unreferenced_vertices, 35947 - 34834); /* SOURCES.md */
    assert_false(rep.flipped);                                          /* open: left alone */
    SRM_ASSERT_OK(srm_mesh_analyze(&m, &r, NULL));
    assert_int_equal(r.vertex_count, 34834);
    assert_int_equal(r.unreferenced_vertex_count, 0);
    assert_int_equal(r.euler, -3);
    assert_int_equal(r.boundary_loop_count, 5);
    assert_int_equal(r.genus, 0);
    srm_mesh_report_free(&r);
    srm_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_models),
        cmocka_unit_test(test_dragon_components),
        cmocka_unit_test(test_horse_is_flipped_outward),
        cmocka_unit_test(test_bunny_cleaning_drops_unreferenced),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* Reads every model of ../shared/models and checks the vertex, face and used-vertex counts
 * against the table of SOURCES.md (computed independently of this code). Round trips the
 * largest models through the binary PLY and OBJ writers. Skips when the folder is absent. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>

typedef struct model {
    const char *name;
    size_t vertices, used, faces;
} model;

static const model models[] = {
    {"bunny.obj", 35947, 34834, 69451},     {"horse.off", 48485, 48485, 96966},
    {"fandisk.obj", 6475, 6475, 12946},     {"spot.off", 2930, 2930, 5856},
    {"max-planck-decimated.obj", 5272, 5272, 10540},
    {"3holes.off", 3596, 3596, 7200},       {"eight.off", 766, 766, 1536},
    {"camelhead.off", 11381, 11381, 22704}, {"face.obj", 25905, 25905, 51712},
    {"dragon.off", 437645, 437645, 871414},
};

static size_t used_vertices(const srm_mesh *m)
{
    unsigned char *used = calloc(m->vertex_count ? m->vertex_count : 1, 1);
    assert_non_null(used);
    for (size_t i = 0; i < 3 * m->face_count; i++) {
        assert_true(m->triangles[i] < m->vertex_count);
        used[m->triangles[i]] = 1;
    }
    size_t n = 0;
    for (size_t v = 0; v < m->vertex_count; v++) n += used[v];
    free(used);
    return n;
}

static void every_model_matches_sources(void **state)
{
    (void)state;
    if (!srm_test_models_dir()) skip();
    for (size_t i = 0; i < sizeof models / sizeof models[0]; i++) {
        const char *path = srm_test_model_path(models[i].name);
        if (!path) fail_msg("%s missing from the models folder", models[i].name);
        srm_mesh m;
        srm_read_report rep;
        srm_error err;
        if (srm_read_mesh(path, &m, &rep, &err) != SRM_OK) fail_msg("%s", err.message);
        if (m.vertex_count != models[i].vertices || m.face_count != models[i].faces)
            fail_msg("%s: %zu vertices, %zu faces; SOURCES.md says %zu, %zu", models[i].name,
                     m.vertex_count, m.face_count, models[i].vertices, models[i].faces);
        assert_int_equal(used_vertices(&m), models[i].used);
        assert_int_equal(rep.polygons_triangulated, 0);
        srm_mesh_free(&m);
    }
}

static void round_trip(const char *model_name, const char *out_name)
{
    const char *path = srm_test_model_path(model_name);
    if (!path) skip();
    srm_mesh a, b;
    srm_error err;
    SRM_ASSERT_OK(srm_read_mesh(path, &a, NULL, &err));
    const char *out = srm_test_tmpfile(out_name);
    SRM_ASSERT_OK(srm_write_mesh(out, &a, NULL, &err));
    SRM_ASSERT_OK(srm_read_mesh(out, &b, NULL, &err));
    assert_int_equal(a.vertex_count, b.vertex_count);
    assert_int_equal(a.face_count, b.face_count);
    assert_memory_equal(a.positions, b.positions, 3 * a.vertex_count * sizeof(double));
    assert_memory_equal(a.triangles, b.triangles, 3 * a.face_count * sizeof(uint32_t));
    srm_mesh_free(&a);
    srm_mesh_free(&b);
}

static void dragon_through_binary_ply(void **state)
{
    (void)state;
    round_trip("dragon.off", "dragon.ply");
}

static void bunny_through_obj_and_off(void **state)
{
    (void)state;
    round_trip("bunny.obj", "bunny.obj");
    round_trip("bunny.obj", "bunny.off");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_model_matches_sources),
        cmocka_unit_test(dragon_through_binary_ply),
        cmocka_unit_test(bunny_through_obj_and_off),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

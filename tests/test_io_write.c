/* Writers: round trips through every writer give back exactly the same positions, triangles,
 * texture coordinates and colours (STL: float32 positions); failed writes leave an existing
 * file untouched and no temporary file behind. */
#include "testutil.h"

#include <dirent.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

static srm_mesh in, out;
static srm_error err;
static srm_read_report rep;

static int teardown(void **state)
{
    (void)state;
    srm_mesh_free(&in);
    srm_mesh_free(&out);
    return 0;
}

/* A tetrahedron whose coordinates need all 17 digits, or are extreme, or -0. The triangles
 * first use the vertices in order 0,1,2,3, so welding (STL) keeps the numbering. */
static void make_tetrahedron(srm_mesh *m, bool float_exact)
{
    SRM_ASSERT_OK(srm_mesh_init(m, 4, 4));
    const double awkward[12] = {0.1, 1.0 / 3.0, -0.0, 12345.678901234567, -2.5e-300, 1e300,
                                3.141592653589793, -1.7976931348623157e308, 4.9e-324,
                                0.30000000000000004, 2.0 / 3.0, 123456789012345678.0};
    for (int i = 0; i < 12; i++)
        m->positions[i] = float_exact ? i * 0.375 - 1.5 : awkward[i];
    const uint32_t tris[12] = {0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3};
    memcpy(m->triangles, tris, sizeof tris);
}

static void add_attributes(srm_mesh *m)
{
    m->texcoords = malloc(2 * m->vertex_count * sizeof(double));
    m->colors = malloc(3 * m->vertex_count);
    assert_non_null(m->texcoords);
    assert_non_null(m->colors);
    for (size_t i = 0; i < 2 * m->vertex_count; i++) m->texcoords[i] = 0.1 * (double)i + 1.0 / 3.0;
    for (size_t i = 0; i < 3 * m->vertex_count; i++) m->colors[i] = (uint8_t)(i * 37 + 1);
}

static void assert_same_mesh(const srm_mesh *a, const srm_mesh *b, bool attributes)
{
    assert_int_equal(a->vertex_count, b->vertex_count);
    assert_int_equal(a->face_count, b->face_count);
    for (size_t i = 0; i < 3 * a->vertex_count; i++)
        if (!(a->positions[i] == b->positions[i] &&
              signbit(a->positions[i]) == signbit(b->positions[i])))
            fail_msg("position %zu: %.17g != %.17g", i, a->positions[i], b->positions[i]);
    assert_memory_equal(a->triangles, b->triangles, 3 * a->face_count * sizeof(uint32_t));
    if (!attributes) return;
    assert_non_null(b->texcoords);
    assert_non_null(b->colors);
    for (size_t i = 0; i < 2 * a->vertex_count; i++) assert_true(a->texcoords[i] == b->texcoords[i]);
    assert_memory_equal(a->colors, b->colors, 3 * a->vertex_count);
}

static void round_trip(const char *name, int ascii, bool attributes)
{
    srm_write_options opt;
    srm_write_options_default(&opt);
    opt.ascii = ascii;
    const char *path = srm_test_tmpfile(name);
    srm_status st = srm_write_mesh(path, &in, &opt, &err);
    if (st != SRM_OK) fail_msg("writing %s: %s", name, err.message);
    srm_mesh_free(&out);
    st = srm_read_mesh(path, &out, &rep, &err);
    if (st != SRM_OK) fail_msg("reading %s back: %s", name, err.message);
    assert_same_mesh(&in, &out, attributes);
}

static void exact_round_trips(void **state)
{
    (void)state;
    make_tetrahedron(&in, false);
    round_trip("t.obj", 0, false);
    round_trip("t.off", 0, false);
    round_trip("t.ply", 0, false);
    assert_int_equal(rep.binary, 1);
    round_trip("ta.ply", 1, false);
    assert_int_equal(rep.binary, 0);
    assert_null(out.texcoords);
    assert_null(out.colors);
}

static void stl_round_trip_of_float_positions(void **state)
{
    (void)state;
    make_tetrahedron(&in, true);
    round_trip("t.stl", 0, false);
    assert_int_equal(rep.binary, 1);
    assert_int_equal(rep.welded_vertices, 12 - 4);
}

static void attributes_round_trip(void **state)
{
    (void)state;
    make_tetrahedron(&in, false);
    add_attributes(&in);
    round_trip("a.obj", 0, true);
    round_trip("a.off", 0, true);
    round_trip("a.ply", 0, true);
    round_trip("aa.ply", 1, true);
}

static void procedural_round_trip(void **state)
{
    (void)state;
    SRM_ASSERT_OK(srm_procedural("@torus", &in, &err));
    round_trip("torus.obj", 0, false);
    round_trip("torus.ply", 0, false);
    round_trip("torus.off", 0, false);
}

static void shortest_digits(void **state)
{
    (void)state;
    /* 0.1 is written as "0.1", not 0.10000000000000001 */
    SRM_ASSERT_OK(srm_mesh_init(&in, 1, 0));
    in.positions[0] = 0.1;
    in.positions[1] = -2;
    in.positions[2] = 1e-7;
    const char *path = srm_test_tmpfile("s.off");
    SRM_ASSERT_OK(srm_write_mesh(path, &in, NULL, &err));
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char text[256] = {0};
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    assert_true(n > 0);
    assert_string_equal(text, "OFF\n1 0 0\n0.1 -2 1e-07\n");
}

static size_t count_files(void)
{
    DIR *d = opendir(srm_test_tmpdir());
    assert_non_null(d);
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    closedir(d);
    return n;
}

static void read_whole(const char *path, char *buf, size_t cap)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = 0;
    fclose(f);
}

static void failed_write_leaves_existing_file(void **state)
{
    (void)state;
    const char *path = srm_test_tmpfile("keep.obj");
    const char *original = "# precious\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    srm_test_write_text(path, original);
    size_t files = count_files();
    char now[256];

    /* invalid mesh: an index out of range */
    make_tetrahedron(&in, false);
    in.triangles[5] = 9;
    assert_int_equal(srm_write_mesh(path, &in, NULL, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "face 1 uses vertex 9"));
    read_whole(path, now, sizeof now);
    assert_string_equal(now, original);

    /* a non-finite coordinate */
    in.triangles[5] = 1;
    in.positions[4] = NAN;
    assert_int_equal(srm_write_mesh(path, &in, NULL, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "non-finite"));
    read_whole(path, now, sizeof now);
    assert_string_equal(now, original);
    assert_int_equal(count_files(), files);

    /* unknown extension, missing directory */
    in.positions[4] = 0;
    assert_int_equal(srm_write_mesh(srm_test_tmpfile("x.xyz"), &in, NULL, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "cannot tell the output format"));
    assert_int_equal(srm_write_mesh(srm_test_tmpfile("no/such/dir.obj"), &in, NULL, &err), SRM_ERR_IO);
    assert_int_equal(count_files(), files);

    /* a successful write replaces it completely */
    SRM_ASSERT_OK(srm_write_mesh(path, &in, NULL, &err));
    SRM_ASSERT_OK(srm_read_mesh(path, &out, &rep, &err));
    assert_same_mesh(&in, &out, false);
    assert_int_equal(count_files(), files);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(exact_round_trips, teardown),
        cmocka_unit_test_teardown(stl_round_trip_of_float_positions, teardown),
        cmocka_unit_test_teardown(attributes_round_trip, teardown),
        cmocka_unit_test_teardown(procedural_round_trip, teardown),
        cmocka_unit_test_teardown(shortest_digits, teardown),
        cmocka_unit_test_teardown(failed_write_leaves_existing_file, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

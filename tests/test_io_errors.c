/* One broken file per kind of error: each must fail with its own message, naming the file
 * and the line (text) or byte offset (binary) where the problem is, and recording them in
 * srm_error. Header counts that the file cannot hold must fail before any large allocation
 * (measured through the allocation hooks). Every allocation failure is handled (failure
 * injection), with no leak (ASan). */
#include "testutil.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

static srm_mesh mesh;
static srm_read_report rep;
static srm_error err;

/* ---- allocation hooks: largest request, and failure injection ---- */
static size_t largest_request;
static long fail_countdown = -1; /* fail the allocation when it reaches 0 */

static bool should_fail(size_t size)
{
    if (size > largest_request) largest_request = size;
    if (fail_countdown < 0) return false;
    return fail_countdown-- == 0;
}
static void *hook_malloc(size_t size, void *user)
{
    (void)user;
    return should_fail(size) ? NULL : malloc(size);
}
static void *hook_realloc(void *ptr, size_t size, void *user)
{
    (void)user;
    return should_fail(size) ? NULL : realloc(ptr, size);
}
static void hook_free(void *ptr, void *user)
{
    (void)user;
    free(ptr);
}
static const srm_allocator hooks = {hook_malloc, hook_realloc, hook_free, NULL};

static int setup(void **state)
{
    (void)state;
    srm_set_allocator(&hooks);
    largest_request = 0;
    fail_countdown = -1;
    return 0;
}
static int teardown(void **state)
{
    (void)state;
    srm_mesh_free(&mesh);
    srm_set_allocator(NULL);
    return 0;
}

/* Reads `data` from a file named `name` and checks the failure. line/offset: expected
 * values in srm_error (0 / -1 when not applicable). */
static void expect_failure(const char *name, const void *data, size_t size, srm_status status,
                           const char *text, long line, long long offset)
{
    const char *path = srm_test_tmpfile(name);
    srm_test_write_file(path, data, size);
    srm_mesh_free(&mesh);
    memset(&err, 0, sizeof err);
    srm_status st = srm_read_mesh(path, &mesh, &rep, &err);
    if (st != status)
        fail_msg("%s: status %s, expected %s (message: %s)", name, srm_status_str(st),
                 srm_status_str(status), err.message);
    if (!strstr(err.message, text)) fail_msg("%s: message '%s' lacks '%s'", name, err.message, text);
    if (!strstr(err.message, path)) fail_msg("%s: message '%s' does not name the file", name, err.message);
    assert_string_equal(err.file, path);
    if (err.line != line) fail_msg("%s: line %ld, expected %ld (%s)", name, err.line, line, err.message);
    if (err.offset != offset)
        fail_msg("%s: offset %lld, expected %lld (%s)", name, err.offset, offset, err.message);
    if (line > 0) {
        char where[64];
        snprintf(where, sizeof where, ":%ld: ", line);
        if (!strstr(err.message, where)) fail_msg("%s: message '%s' lacks the line", name, err.message);
    }
    if (offset > 0) {
        char where[64];
        snprintf(where, sizeof where, "byte %lld", offset);
        if (!strstr(err.message, where)) fail_msg("%s: message '%s' lacks the offset", name, err.message);
    }
    assert_int_equal(mesh.vertex_count, 0);
    assert_null(mesh.positions);
    assert_null(mesh.triangles);
}

static void expect_text_failure(const char *name, const char *text, srm_status status,
                                const char *msg, long line)
{
    expect_failure(name, text, strlen(text), status, msg, line, -1);
}

/* ------------------------------------------------------------------------ empty, missing */

static void empty_files(void **state)
{
    (void)state;
    expect_failure("empty.obj", "", 0, SRM_ERR_PARSE, "empty file", 0, 0);
    expect_failure("blank.off", " \n\n \t\n", 5, SRM_ERR_PARSE, "empty file", 0, 0);
    expect_failure("empty.stl", "", 0, SRM_ERR_PARSE, "empty file", 0, 0);
    expect_failure("empty.ply", "\n", 1, SRM_ERR_PARSE, "empty file", 0, 0);
}

static void missing_or_not_a_file(void **state)
{
    (void)state;
    memset(&err, 0, sizeof err);
    const char *path = srm_test_tmpfile("does-not-exist.off");
    assert_int_equal(srm_read_mesh(path, &mesh, &rep, &err), SRM_ERR_IO);
    assert_non_null(strstr(err.message, "cannot open"));
    assert_non_null(strstr(err.message, path));
    assert_int_equal(srm_read_mesh(srm_test_tmpdir(), &mesh, &rep, &err), SRM_ERR_IO);
    assert_non_null(strstr(err.message, "not a regular file"));
}

static void unknown_format(void **state)
{
    (void)state;
    expect_text_failure("mesh.xyz", "hello world\n", SRM_ERR_UNSUPPORTED, "unknown mesh format", 0);
    expect_text_failure("bad.off", "OFX\n3 1 0\n", SRM_ERR_PARSE, "expected the 'OFF' keyword, found 'OFX'", 1);
    expect_text_failure("bad.ply", "plyx\nformat ascii 1.0\n", SRM_ERR_PARSE, "not a PLY file", 1);
    expect_text_failure("bad.obj", "# only comments\n\n", SRM_ERR_PARSE, "no vertex ('v') or face ('f') statements", 2);
    expect_text_failure("4d.off", "4OFF\n1 0 0\n0 0 0 0\n", SRM_ERR_UNSUPPORTED, "unsupported OFF variant '4OFF'", 1);
}

/* ------------------------------------------------------------------------ truncated */

static void truncated_text(void **state)
{
    (void)state;
    expect_text_failure("t.off", "OFF\n3 1 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1\n",
                        SRM_ERR_PARSE, "unexpected end of file where a vertex index was expected (truncated data)", 6);
    expect_text_failure("t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                 "property float y\nproperty float z\nend_header\n"
                                 "0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0\n",
                        SRM_ERR_PARSE, "unexpected end of file in 'vertex' element 2 (truncated data)", 10);
    expect_text_failure("t.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                 "vertex 1 0 0\nvertex 0 1 0\n",
                        SRM_ERR_PARSE, "unexpected end of file where 'endloop' was expected", 6);
    expect_text_failure("h.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", SRM_ERR_PARSE,
                        "no 'end_header' line", 3);
}

static void truncated_binary(void **state)
{
    (void)state;
    /* binary STL: 2 triangles declared, 1.5 present */
    unsigned char stl[84 + 75];
    memset(stl, 0, sizeof stl);
    stl[80] = 2;
    expect_failure("t.stl", stl, sizeof stl, SRM_ERR_PARSE, "declares 2 triangles, which take 184 bytes, but the file has 159 bytes (truncated data)", 0, 159);
    /* binary PLY: a quad whose last index is cut */
    const char *h = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty uchar x\n"
                    "property uchar y\nproperty uchar z\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n";
    unsigned char ply[512];
    size_t n = strlen(h);
    memcpy(ply, h, n);
    memset(ply + n, 0, 12);
    n += 12;
    size_t face = n;
    ply[n++] = 4;
    memset(ply + n, 0, 14); /* 3.5 indices */
    n += 14;
    expect_failure("t.ply", ply, n, SRM_ERR_PARSE, "truncated data in 'face' element 0", 0, (long long)face + 1);
    /* a list longer than the least the size check assumes, then a fixed-size element that
     * no longer fits (found by fuzzing: it was skipped past the end) */
    const char *h2 = "ply\nformat binary_little_endian 1.0\nelement a 1\nproperty list uchar uchar l\n"
                     "element b 2\nproperty int q\nelement vertex 0\nproperty float x\n"
                     "property float y\nproperty float z\nend_header\n";
    n = strlen(h2);
    memcpy(ply, h2, n);
    const unsigned char body[9] = {5, 1, 2, 3, 4, 5, 0, 0, 0};
    memcpy(ply + n, body, sizeof body);
    expect_failure("s.ply", ply, n + sizeof body, SRM_ERR_PARSE, "truncated data in 'b' element 0", 0, (long long)n + 6);
}

/* ------------------------------------------------------------------------ header counts */

static void header_counts_beyond_file_size(void **state)
{
    (void)state;
    expect_text_failure("huge.off", "OFF\n4 1000000000000 0\n0 0 0\n", SRM_ERR_PARSE,
                        "header declares 4 vertices and 1000000000000 faces", 2);
    assert_true(largest_request < 4096);
    largest_request = 0;
    char h[512];
    snprintf(h, sizeof h, "ply\nformat binary_little_endian 1.0\nelement vertex %llu\n"
                          "property float x\nproperty float y\nproperty float z\n"
                          "element face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n0123456789abcdef",
             1ULL << 40);
    expect_text_failure("huge.ply", h, SRM_ERR_PARSE, "header declares 1099511627776 'vertex' elements", 3);
    assert_true(largest_request < 4096);
    largest_request = 0;
    snprintf(h, sizeof h, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 1000000000000\n"
                          "property list uchar int vertex_indices\nend_header\n0 0 0\n3 0 0 0\n");
    expect_text_failure("huge2.ply", h, SRM_ERR_PARSE, "header declares 1000000000000 'face' elements", 7);
    assert_true(largest_request < 4096);
    largest_request = 0;
    /* counts beyond 2^62 */
    snprintf(h, sizeof h, "ply\nformat binary_big_endian 1.0\nelement nothing 18446744073709551615\n"
                          "end_header\n");
    expect_text_failure("big.ply", h, SRM_ERR_PARSE, "an element count '18446744073709551615' is too large", 3);
    /* a huge element without properties takes no bytes: read at once, not spun through */
    unsigned char b[256];
    snprintf(h, sizeof h, "ply\nformat binary_big_endian 1.0\nelement nothing 1000000000000000\n"
                          "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                          "end_header\n");
    size_t n = strlen(h);
    memcpy(b, h, n);
    memset(b + n, 0, 12);
    srm_test_write_file(srm_test_tmpfile("void.ply"), b, n + 12);
    SRM_ASSERT_OK(srm_read_mesh(srm_test_tmpfile("void.ply"), &mesh, &rep, &err));
    assert_int_equal(mesh.vertex_count, 1);
    srm_mesh_free(&mesh);
    /* an OFF polygon claiming more corners than the file has bytes */
    expect_text_failure("poly.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n",
                        SRM_ERR_PARSE, "face 0 declares 4000000000 vertices but the file ends first", 6);
    assert_true(largest_request < 4096);
}

/* ascii PLY: a stray value, a missing one and a count too low are named on their own line, not
 * where the misaligned records run out */
static void ply_records_end_with_their_lines(void **state)
{
    (void)state;
#define PLY_HEAD "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n" \
                 "property float z\nelement face %s\nproperty list uchar int vertex_indices\nend_header\n"
    char ply[512];
    snprintf(ply, sizeof ply, PLY_HEAD "0 0 0\n1 0 0 7\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n", "2");
    expect_text_failure("stray.ply", ply, SRM_ERR_PARSE, "'7' after the last value of 'vertex' element 1", 11);
    snprintf(ply, sizeof ply, PLY_HEAD "0.0 0.0 0.0\n1.0 0.0\n0.0 1.0 0.0\n0.0 0.0 1.0\n3 0 2 1\n3 0 1 3\n", "2");
    expect_text_failure("missing.ply", ply, SRM_ERR_PARSE,
                        "'vertex' element 1 has too few values on this line (the header declares 3 "
                        "properties; it ran onto line 12", 11);
    snprintf(ply, sizeof ply, PLY_HEAD "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n", "1");
    expect_text_failure("low.ply", ply, SRM_ERR_PARSE, "data after the 1 'face' elements the header declares", 15);
    /* a record may still run over several lines */
    snprintf(ply, sizeof ply, PLY_HEAD "0 0\n0\n1 0 0\n0 1 0\n0 0 1\n3 0 2\n1\n3 0 1 3\n\n", "2");
    srm_test_write_file(srm_test_tmpfile("split.ply"), ply, strlen(ply));
    SRM_ASSERT_OK(srm_read_mesh(srm_test_tmpfile("split.ply"), &mesh, NULL, NULL));
    assert_int_equal(mesh.face_count, 2);
    assert_int_equal(mesh.triangles[2], 1);
    srm_mesh_free(&mesh);
#undef PLY_HEAD
}

/* ------------------------------------------------------------------------ indices */

static void index_out_of_range(void **state)
{
    (void)state;
    expect_text_failure("i.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", SRM_ERR_PARSE,
                        "vertex index 3 out of range (the file has 3 vertices", 6);
    expect_text_failure("n.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", SRM_ERR_PARSE,
                        "vertex index -1 out of range", 6);
    /* a face count too low: the face after it is data the header does not declare */
    expect_text_failure("more.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n# the last\n3 1 3 2\n",
                        SRM_ERR_PARSE, "data after the 1 faces the header declares", 9);
    expect_text_failure("i.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n", SRM_ERR_PARSE,
                        "vertex index 4 out of range (the file has 3 vertices)", 5);
    expect_text_failure("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", SRM_ERR_PARSE,
                        "relative vertex index -4 out of range (only 3 defined before this line)", 4);
    expect_text_failure("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", SRM_ERR_PARSE,
                        "vertex index 0 is invalid", 4);
    expect_text_failure("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", SRM_ERR_PARSE,
                        "texture coordinate index 2 out of range", 5);
    expect_text_failure("f.obj", "f 1 2 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", SRM_ERR_PARSE,
                        "vertex index 9 out of range (the file has 3 vertices)", 1);
    expect_text_failure("i.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                 "property float y\nproperty float z\nelement face 1\n"
                                 "property list uchar int vertex_indices\nend_header\n"
                                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
                        SRM_ERR_PARSE, "vertex index 7 out of range in face 0 (the file has 3 vertices)", 13);
    const char *h = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty uchar x\n"
                    "property uchar y\nproperty uchar z\nelement face 1\n"
                    "property list uchar ushort vertex_indices\nend_header\n";
    unsigned char ply[512];
    size_t n = strlen(h);
    memcpy(ply, h, n);
    memset(ply + n, 0, 9);
    n += 9;
    const unsigned char face[] = {3, 0, 0, 0, 1, 0x01, 0x00};
    memcpy(ply + n, face, sizeof face);
    expect_failure("i.ply", ply, n + sizeof face, SRM_ERR_PARSE,
                   "vertex index 256 out of range in face 0", 0, (long long)n + 5);
}

/* ------------------------------------------------------------------------ numbers */

static void non_numeric_and_non_finite(void **state)
{
    (void)state;
    expect_text_failure("a.off", "OFF\n3 1 0\n0 abc 0\n1 0 0\n0 1 0\n3 0 1 2\n", SRM_ERR_PARSE,
                        "non-numeric token 'abc' where a vertex coordinate was expected", 3);
    expect_text_failure("a.obj", "v 0 0 0\nv 1 0 0x10\n", SRM_ERR_PARSE,
                        "non-numeric token '0x10' where a vertex coordinate was expected", 2);
    expect_text_failure("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 two\n", SRM_ERR_PARSE,
                        "non-numeric token 'two' where a vertex index was expected", 6);
    expect_text_failure("n.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", SRM_ERR_PARSE,
                        "a vertex coordinate 'nan' is not a finite number", 4);
    expect_text_failure("i.obj", "v 0 0 0\nv 1 -Infinity 0\n", SRM_ERR_PARSE,
                        "a vertex coordinate '-Infinity' is not a finite number", 2);
    expect_text_failure("o.obj", "v 0 0 0\nv 1 0 1e999\n", SRM_ERR_PARSE,
                        "a vertex coordinate '1e999' is not a finite number (NaN/Inf or overflow)", 2);
    expect_text_failure("n.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                 "property float y\nproperty float z\nend_header\n1 2 zz\n",
                        SRM_ERR_PARSE, "non-numeric token 'zz' where a vertex coordinate was expected", 8);
    /* binary: NaN in a float vertex of a PLY, Inf in an STL */
    const char *h = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n";
    unsigned char buf[512];
    size_t n = strlen(h);
    memcpy(buf, h, n);
    memset(buf + n, 0, 24);
    const unsigned char qnan[4] = {0, 0, 0xc0, 0x7f};
    memcpy(buf + n + 12 + 4, qnan, 4);
    expect_failure("n.ply", buf, n + 24, SRM_ERR_PARSE, "vertex 1 has a non-finite coordinate (NaN/Inf)", 0, (long long)n + 12);
    unsigned char stl[84 + 50];
    memset(stl, 0, sizeof stl);
    stl[80] = 1;
    const unsigned char inf[4] = {0, 0, 0x80, 0x7f};
    memcpy(stl + 84 + 12 + 4 * 5, inf, 4);
    expect_failure("i.stl", stl, sizeof stl, SRM_ERR_PARSE, "triangle 0 has a non-finite coordinate", 0, 84 + 12 + 20);
}

/* ------------------------------------------------------------------------ faces */

static void faces_with_fewer_than_three_vertices(void **state)
{
    (void)state;
    expect_text_failure("f.off", "OFF\n3 1 0\n0.0 0 0\n1.0 0 0\n0 1.0 0\n2 0 1\n", SRM_ERR_PARSE,
                        "face 0 has 2 vertices; at least 3 are needed", 6);
    expect_text_failure("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", SRM_ERR_PARSE,
                        "face has 2 vertices; at least 3 are needed", 4);
    expect_text_failure("f.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                 "property float y\nproperty float z\nelement face 1\n"
                                 "property list uchar int vertex_indices\nend_header\n"
                                 "0 0 0\n1 0 0\n0 1 0\n2 0 1 0\n",
                        SRM_ERR_PARSE, "face 0 has 2 vertices; at least 3 are needed", 13);
    expect_text_failure("f.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                 "vertex 1 0 0\nendloop\nendfacet\nendsolid x\n",
                        SRM_ERR_PARSE, "facet has 2 vertices; at least 3 are needed", 3);
    const char *h = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty uchar x\n"
                    "property uchar y\nproperty uchar z\nelement face 1\n"
                    "property list int uchar vertex_indices\nend_header\n";
    unsigned char buf[512];
    size_t n = strlen(h);
    memcpy(buf, h, n);
    memset(buf + n, 0, 9 + 7);
    buf[n + 9] = 1; /* count 1 (int32 LE) */
    expect_failure("f.ply", buf, n + 16, SRM_ERR_PARSE, "face 0 has 1 vertices; at least 3 are needed", 0, (long long)n + 9);
    memset(buf + n + 9, 0xff, 4); /* count -1 */
    expect_failure("l.ply", buf, n + 16, SRM_ERR_PARSE, "negative list length -1 in 'face' element 0", 0, (long long)n + 9);
}

/* ------------------------------------------------------------------------ PLY header */

static void unsupported_ply_features(void **state)
{
    (void)state;
    expect_text_failure("t.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int64 x\n",
                        SRM_ERR_UNSUPPORTED, "unsupported property type 'int64'", 4);
    expect_text_failure("f.ply", "ply\nformat binary_middle_endian 1.0\n", SRM_ERR_UNSUPPORTED,
                        "unsupported PLY format 'binary_middle_endian'", 2);
    expect_text_failure("c.ply", "ply\nformat ascii 1.0\nelement face 1\n"
                                 "property list float int vertex_indices\n",
                        SRM_ERR_UNSUPPORTED, "unsupported list count type (must be an integer type) 'float'", 4);
    expect_text_failure("i.ply", "ply\nformat ascii 1.0\nelement face 1\n"
                                 "property list uchar float vertex_indices\n",
                        SRM_ERR_UNSUPPORTED, "unsupported face index type (float)", 4);
    expect_text_failure("x.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                 "property float y\nend_header\n0 0\n",
                        SRM_ERR_PARSE, "the vertex element lacks an x, y or z property", 3);
    expect_text_failure("k.ply", "ply\nformat ascii 1.0\nelemnt vertex 1\n", SRM_ERR_PARSE,
                        "unknown PLY header keyword 'elemnt'", 3);
    expect_text_failure("n.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                 "property float y\nproperty float z\nelement face 0\n"
                                 "property list uchar int other\nend_header\n0 0 0\n",
                        SRM_ERR_PARSE, "the face element has no 'vertex_indices' list", 7);
}

static void stl_structure_errors(void **state)
{
    (void)state;
    expect_text_failure("k.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                 "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacett\nendsolid\n",
                        SRM_ERR_PARSE, "expected 'endfacet', found 'endfacett'", 8);
    unsigned char tiny[40];
    memset(tiny, 1, sizeof tiny);
    expect_failure("tiny.stl", tiny, sizeof tiny, SRM_ERR_PARSE, "shorter than the 84-byte header", 0, 40);
    unsigned char extra[84 + 50 + 3];
    memset(extra, 0, sizeof extra);
    extra[80] = 1;
    expect_failure("extra.stl", extra, sizeof extra, SRM_ERR_PARSE, "extra data after the triangles", 0, 134);
}

/* ------------------------------------------------------------------------ allocation failures */

static void every_allocation_failure_is_handled(void **state)
{
    (void)state;
    static const struct {
        const char *name, *text;
    } files[] = {
        {"m.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 1 1 1 1\nvt 0 0\nvt 1 0\n"
                  "vt 0 1\nvt 1 1\nf 1/1 2/2 3/3 4/4\nf 4/4 3/3 2/2\n"},
        {"m.off", "STCOFF\n4 2 0\n0 0 0 1 0 0 1 0 0\n1 0 0 0 1 0 1 1 0\n0 1 0 0 0 1 1 0 1\n"
                  "1 1 1 1 1 1 1 1 1\n4 0 1 2 3\n3 3 2 1\n"},
        {"m.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                  "property float z\nproperty uchar red\nproperty uchar green\n"
                  "property uchar blue\nproperty float s\nproperty float t\nelement face 2\n"
                  "property list uchar int vertex_indices\nend_header\n0 0 0 1 2 3 0 0\n"
                  "1 0 0 1 2 3 1 0\n0 1 0 1 2 3 0 1\n1 1 1 1 2 3 1 1\n4 0 1 2 3\n3 3 2 1\n"},
        {"m.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                  "vertex 0 1 0\nvertex 1 1 1\nendloop\nendfacet\nendsolid\n"},
    };
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        const char *path = srm_test_tmpfile(files[f].name);
        srm_test_write_text(path, files[f].text);
        bool succeeded = false;
        for (long n = 0; n < 200 && !succeeded; n++) {
            fail_countdown = n;
            memset(&err, 0, sizeof err);
            srm_status st = srm_read_mesh(path, &mesh, &rep, &err);
            fail_countdown = -1;
            if (st == SRM_OK) {
                succeeded = true;
                assert_int_equal(mesh.vertex_count, 4);
                srm_mesh_free(&mesh);
            } else {
                if (st != SRM_ERR_NOMEM)
                    fail_msg("%s, allocation %ld failing: %s (%s)", files[f].name, n,
                             srm_status_str(st), err.message);
                assert_non_null(strstr(err.message, "out of memory"));
                assert_null(mesh.positions);
            }
        }
        assert_true(succeeded);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(empty_files, setup, teardown),
        cmocka_unit_test_setup_teardown(missing_or_not_a_file, setup, teardown),
        cmocka_unit_test_setup_teardown(unknown_format, setup, teardown),
        cmocka_unit_test_setup_teardown(truncated_text, setup, teardown),
        cmocka_unit_test_setup_teardown(truncated_binary, setup, teardown),
        cmocka_unit_test_setup_teardown(header_counts_beyond_file_size, setup, teardown),
        cmocka_unit_test_setup_teardown(index_out_of_range, setup, teardown),
        cmocka_unit_test_setup_teardown(ply_records_end_with_their_lines, setup, teardown),
        cmocka_unit_test_setup_teardown(non_numeric_and_non_finite, setup, teardown),
        cmocka_unit_test_setup_teardown(faces_with_fewer_than_three_vertices, setup, teardown),
        cmocka_unit_test_setup_teardown(unsupported_ply_features, setup, teardown),
        cmocka_unit_test_setup_teardown(stl_structure_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(every_allocation_failure_is_handled, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

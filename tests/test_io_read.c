/* Readers on hand-written files: OBJ (polygons, negative indices, v/vt/vn forms, seams,
 * colours), OFF (variants, comments, colours), PLY (ascii, both binary endians, every scalar
 * type, any element order, skipped elements and properties), STL (ascii, binary, welding).
 * Expected values are the ones written into the files. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>

static srm_mesh mesh;
static srm_read_report rep;
static srm_error err;

static int teardown(void **state)
{
    (void)state;
    srm_mesh_free(&mesh);
    return 0;
}

static srm_status read_text(const char *name, const char *text)
{
    const char *path = srm_test_tmpfile(name);
    srm_test_write_text(path, text);
    srm_mesh_free(&mesh);
    return srm_read_mesh(path, &mesh, &rep, &err);
}

static srm_status read_bytes(const char *name, const void *data, size_t size)
{
    const char *path = srm_test_tmpfile(name);
    srm_test_write_file(path, data, size);
    srm_mesh_free(&mesh);
    return srm_read_mesh(path, &mesh, &rep, &err);
}

static void assert_tri(size_t f, uint32_t a, uint32_t b, uint32_t c)
{
    assert_true(f < mesh.face_count);
    assert_int_equal(mesh.triangles[3 * f], a);
    assert_int_equal(mesh.triangles[3 * f + 1], b);
    assert_int_equal(mesh.triangles[3 * f + 2], c);
}

static void assert_pos(size_t v, double x, double y, double z)
{
    assert_true(v < mesh.vertex_count);
    assert_true(mesh.positions[3 * v] == x);
    assert_true(mesh.positions[3 * v + 1] == y);
    assert_true(mesh.positions[3 * v + 2] == z);
}

/* ------------------------------------------------------------------------------- OBJ */

static void obj_polygons_and_corner_forms(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("a.obj", "# a unit square and a triangle\n"
                                     "mtllib x.mtl\no square\ng group\nusemtl red\ns 1\n"
                                     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1.25\n"
                                     "vn 0 0 1\n"
                                     "f 1//1 2//1 3//1 4//1\n"
                                     "f 1 2 5 # trailing comment\n"
                                     "l 1 2\n"));
    assert_int_equal(mesh.vertex_count, 5);
    assert_int_equal(mesh.face_count, 3);
    assert_tri(0, 0, 1, 2);
    assert_tri(1, 0, 2, 3);
    assert_tri(2, 0, 1, 4);
    assert_pos(4, 0.5, 0.5, 1.25);
    assert_int_equal(rep.polygons_triangulated, 1);
    assert_int_equal(rep.format, SRM_FORMAT_OBJ);
    assert_null(mesh.texcoords);
    assert_null(mesh.colors);
}

static void obj_negative_indices(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
                                       "v 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\nf -6 -5 -1\n"));
    assert_int_equal(mesh.face_count, 3);
    assert_tri(0, 0, 1, 2);
    assert_tri(1, 3, 4, 5);
    assert_tri(2, 0, 1, 5);
}

static void obj_texcoords_per_vertex(void **state)
{
    (void)state;
    /* vt 2 and 4 have the same value: no seam */
    SRM_ASSERT_OK(read_text("uv.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                      "vt 0 0\nvt 1 0\nvt 1 1\nvt 1 0\nvt 0 1\n"
                                      "f 1/1/1 2/2/1 3/3/1\nf 1/1 3/3 4/5\nf 3/-3 2/4 4/-1\n"));
    assert_int_equal(rep.has_texcoords, 1);
    assert_int_equal(rep.texcoords_dropped, 0);
    assert_non_null(mesh.texcoords);
    double want[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    for (int i = 0; i < 8; i++) assert_true(mesh.texcoords[i] == want[i]);
}

static void obj_texture_seam_drops_texcoords(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("seam.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                                        "f 1/1 2/2 3/3\nf 1/5 3/3 4/4\n"));
    assert_null(mesh.texcoords);
    assert_int_equal(rep.has_texcoords, 0);
    assert_int_equal(rep.texcoords_dropped, 1);
    assert_int_equal(mesh.face_count, 2);
    /* vt on some corners only */
    SRM_ASSERT_OK(read_text("partial.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\n"
                                           "vt 0 1\nf 1/1 2/2 3\n"));
    assert_null(mesh.texcoords);
    assert_int_equal(rep.texcoords_dropped, 1);
}

static void obj_vertex_colors(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("c.obj", "v 0 0 0 1 0 0.5\nv 1 0 0 0 1 0\nv 0 1 0 0.2 0.4 1\n"
                                     "f 1 2 3\n"));
    assert_non_null(mesh.colors);
    assert_int_equal(rep.has_colors, 1);
    const uint8_t want[9] = {255, 0, 128, 0, 255, 0, 51, 102, 255};
    assert_memory_equal(mesh.colors, want, 9);
    /* "v x y z w": no colours; colours on some vertices only: dropped */
    SRM_ASSERT_OK(read_text("w.obj", "v 0 0 0 1\nv 1 0 0 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    assert_null(mesh.colors);
    assert_pos(0, 0, 0, 0);
}

static void obj_forward_references_and_continuation(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("fwd.obj", "f 1 2 \\\n 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
    assert_int_equal(mesh.face_count, 1);
    assert_tri(0, 0, 1, 2);
    assert_int_equal(mesh.vertex_count, 3);
}

static void obj_crlf_line_ends(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("crlf.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvt 0 0\r\nvt 1 0\r\n"
                                        "vt 0 1\r\nf 1/1 2/2 3/3\r\n"));
    assert_int_equal(mesh.face_count, 1);
    assert_non_null(mesh.texcoords);
    assert_true(mesh.texcoords[5] == 1);
}

static void obj_keeps_unreferenced_and_degenerate(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("deg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\n"
                                       "f 1 2 3\nf 1 2 3\nf 1 1 2\n"));
    assert_int_equal(mesh.vertex_count, 4);
    assert_int_equal(mesh.face_count, 3);
    assert_tri(2, 0, 0, 1);
}

/* ------------------------------------------------------------------------------- OFF */

static void off_basic_with_comments(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("a.off", "OFF # header\n# a comment line\n\n5 2 0\n"
                                     "0 0 0\n1 0 0\n1 1 0 # comment\n0 1 0\n"
                                     "  -1.5e-3 2.5E+2 .5\n"
                                     "4 0 1 2 3\n3 0 1 4 255 0 0\n"));
    assert_int_equal(mesh.vertex_count, 5);
    assert_int_equal(mesh.face_count, 3);
    assert_pos(4, -1.5e-3, 250, 0.5);
    assert_tri(0, 0, 1, 2);
    assert_tri(1, 0, 2, 3);
    assert_tri(2, 0, 1, 4);
    assert_int_equal(rep.polygons_triangulated, 1);
    assert_null(mesh.colors);
}

static void off_header_variants(void **state)
{
    (void)state;
    /* counts on the keyword line, CRLF line ends */
    SRM_ASSERT_OK(read_text("b.off", "OFF 3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n"));
    assert_int_equal(mesh.face_count, 1);
    /* no keyword */
    SRM_ASSERT_OK(read_text("c.off", "3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 2 1 0\n"));
    assert_tri(0, 2, 1, 0);
    /* NOFF: normals ignored */
    SRM_ASSERT_OK(read_text("n.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n"
                                     "3 0 1 2\n"));
    assert_pos(1, 1, 0, 0);
    assert_null(mesh.colors);
}

static void off_colors_and_texcoords(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("c.off", "COFF\n3 1 0\n0 0 0 255 0 10 255\n1 0 0 0 255 0\n"
                                     "0 1 0 0 0 255 128\n3 0 1 2\n"));
    assert_non_null(mesh.colors);
    const uint8_t want[9] = {255, 0, 10, 0, 255, 0, 0, 0, 255};
    assert_memory_equal(mesh.colors, want, 9);
    SRM_ASSERT_OK(read_text("f.off", "COFF\n3 1 0\n0 0 0 1.0 0 0.5 1\n1 0 0 0 1.0 0 1\n"
                                     "0 1 0 0 0 1.0 1\n3 0 1 2\n"));
    assert_int_equal(mesh.colors[0], 255);
    assert_int_equal(mesh.colors[2], 128);
    SRM_ASSERT_OK(read_text("st.off", "STCNOFF\n3 1 0\n0 0 0 0 0 1 1 1 1 1 0.25 0.75\n"
                                      "1 0 0 0 0 1 1 1 1 1 1 0\n0 1 0 0 0 1 1 1 1 1 0 1\n"
                                      "3 0 1 2\n"));
    assert_non_null(mesh.texcoords);
    assert_true(mesh.texcoords[0] == 0.25 && mesh.texcoords[1] == 0.75);
    assert_true(mesh.texcoords[2] == 1 && mesh.texcoords[5] == 1);
    assert_int_equal(rep.has_texcoords, 1);
}

static void off_empty_mesh(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("e.off", "OFF\n0 0 0\n"));
    assert_int_equal(mesh.vertex_count, 0);
    assert_int_equal(mesh.face_count, 0);
}

/* ------------------------------------------------------------------------------- PLY */

static void ply_ascii_any_order(void **state)
{
    (void)state;
    /* faces before vertices, an extra element with a list, extra properties everywhere */
    SRM_ASSERT_OK(read_text("a.ply", "ply\nformat ascii 1.0\ncomment hand-written\n"
                                     "obj_info nothing\n"
                                     "element face 2\nproperty uchar flags\n"
                                     "property list uchar int vertex_indices\n"
                                     "property list uchar float texcoord\n"
                                     "element vertex 4\nproperty float confidence\n"
                                     "property double z\nproperty float y\nproperty float x\n"
                                     "property uchar red\nproperty uchar green\n"
                                     "property uchar blue\nproperty uchar alpha\n"
                                     "property float u\nproperty float v\n"
                                     "element edge 1\nproperty list int int pair\n"
                                     "end_header\n"
                                     "7 4 0 1 2 3 2 0.5 0.5\n9 3 0 2 1 0\n"
                                     "1 0 0 0 10 20 30 255 0 0\n1 0 0 1 40 50 60 255 1 0\n"
                                     "1 0 1 1 70 80 90 255 1 1\n1 0.25 1 0 100 110 120 255 0 1\n"
                                     "2 0 1\n"));
    assert_int_equal(mesh.vertex_count, 4);
    assert_int_equal(mesh.face_count, 3);
    assert_tri(0, 0, 1, 2);
    assert_tri(1, 0, 2, 3);
    assert_tri(2, 0, 2, 1);
    assert_pos(1, 1, 0, 0);
    assert_pos(2, 1, 1, 0);
    assert_pos(3, 0, 1, 0.25);
    assert_int_equal(rep.polygons_triangulated, 1);
    assert_non_null(mesh.colors);
    const uint8_t want[12] = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
    assert_memory_equal(mesh.colors, want, 12);
    assert_non_null(mesh.texcoords);
    assert_true(mesh.texcoords[2] == 1 && mesh.texcoords[3] == 0);
    assert_int_equal(rep.binary, 0);
}

/* A tiny binary PLY builder with a chosen byte order. */
typedef struct bytes {
    unsigned char data[4096];
    size_t n;
    int big;
} bytes;

static void put_raw(bytes *b, const void *p, size_t n)
{
    assert_true(b->n + n <= sizeof b->data);
    const unsigned char *s = p;
    for (size_t i = 0; i < n; i++) b->data[b->n + i] = s[b->big ? n - 1 - i : i];
    b->n += n;
}

static void put_text(bytes *b, const char *s)
{
    size_t n = strlen(s);
    memcpy(b->data + b->n, s, n);
    b->n += n;
}

/* Value v stored as PLY type `type`. Assumes a little-endian host for the raw bytes. */
static void put_typed(bytes *b, const char *type, double v)
{
    if (!strcmp(type, "char") || !strcmp(type, "int8")) { int8_t x = (int8_t)v; put_raw(b, &x, 1); }
    else if (!strcmp(type, "uchar") || !strcmp(type, "uint8")) { uint8_t x = (uint8_t)v; put_raw(b, &x, 1); }
    else if (!strcmp(type, "short") || !strcmp(type, "int16")) { int16_t x = (int16_t)v; put_raw(b, &x, 2); }
    else if (!strcmp(type, "ushort") || !strcmp(type, "uint16")) { uint16_t x = (uint16_t)v; put_raw(b, &x, 2); }
    else if (!strcmp(type, "int") || !strcmp(type, "int32")) { int32_t x = (int32_t)v; put_raw(b, &x, 4); }
    else if (!strcmp(type, "uint") || !strcmp(type, "uint32")) { uint32_t x = (uint32_t)v; put_raw(b, &x, 4); }
    else if (!strcmp(type, "float") || !strcmp(type, "float32")) { float x = (float)v; put_raw(b, &x, 4); }
    else if (!strcmp(type, "double") || !strcmp(type, "float64")) { put_raw(b, &v, 8); }
    else fail_msg("bad type %s", type);
}

static const char *const all_types[] = {"char",  "uchar",  "short", "ushort", "int",   "uint",
                                        "float", "double", "int8",  "uint8",  "int16", "uint16",
                                        "int32", "uint32", "float32", "float64"};
static const int type_count = (int)(sizeof all_types / sizeof all_types[0]);

static int is_unsigned(const char *t)
{
    return t[0] == 'u';
}

/* Square with 4 vertices as two triangles; x in `xtype`, y/z in other types; face list with
 * the given count/index types; an extra per-face scalar and an extra element after. */
static void build_binary_ply(bytes *b, int big, const char *xtype, const char *ctype,
                             const char *itype)
{
    char header[1024];
    memset(b, 0, sizeof *b);
    b->big = big;
    snprintf(header, sizeof header,
             "ply\nformat %s 1.0\nelement vertex 4\nproperty %s x\nproperty double y\n"
             "property short z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
             "element face 2\nproperty list %s %s vertex_index\nproperty int flags\n"
             "element extra 2\nproperty list uchar double values\nproperty ushort id\n"
             "end_header\n",
             big ? "binary_big_endian" : "binary_little_endian", xtype, ctype, itype);
    put_text(b, header);
    const double xs[4] = {0, 1, 1, 0}, ys[4] = {0, 0, 1.5, 1.5};
    for (int v = 0; v < 4; v++) {
        put_typed(b, xtype, is_unsigned(xtype) ? xs[v] : xs[v] - 1);
        put_typed(b, "double", ys[v]);
        put_typed(b, "short", -v);
        for (int k = 0; k < 3; k++) put_typed(b, "uchar", 10 * v + k);
    }
    const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (int f = 0; f < 2; f++) {
        put_typed(b, ctype, 3);
        for (int k = 0; k < 3; k++) put_typed(b, itype, faces[f][k]);
        put_typed(b, "int", -7);
    }
    for (int e = 0; e < 2; e++) {
        put_typed(b, "uchar", e + 1);
        for (int k = 0; k <= e; k++) put_typed(b, "double", 1e300);
        put_typed(b, "ushort", 65535);
    }
}

static void check_square(const char *xtype)
{
    double off = is_unsigned(xtype) ? 0 : -1;
    assert_int_equal(mesh.vertex_count, 4);
    assert_int_equal(mesh.face_count, 2);
    assert_pos(0, 0 + off, 0, 0);
    assert_pos(2, 1 + off, 1.5, -2);
    assert_tri(1, 0, 2, 3);
    assert_non_null(mesh.colors);
    assert_int_equal(mesh.colors[3 * 3 + 2], 32);
    assert_int_equal(rep.binary, 1);
}

static void ply_binary_every_type_both_endians(void **state)
{
    (void)state;
    static const char *const index_types[] = {"char", "uchar", "short", "ushort", "int", "uint"};
    bytes b;
    for (int big = 0; big <= 1; big++)
        for (int t = 0; t < type_count; t++)
            for (int c = 0; c < 6; c++) {
                const char *ct = index_types[c], *it = index_types[(c + t) % 6];
                build_binary_ply(&b, big, all_types[t], ct, it);
                srm_status st = read_bytes("t.ply", b.data, b.n);
                if (st != SRM_OK)
                    fail_msg("%s x=%s count=%s index=%s: %s", big ? "BE" : "LE", all_types[t],
                             ct, it, err.message);
                check_square(all_types[t]);
            }
}

static void ply_float_colors_and_st(void **state)
{
    (void)state;
    bytes b;
    memset(&b, 0, sizeof b);
    put_text(&b, "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 3\r\n"
                 "property float x\r\nproperty float y\r\nproperty float z\r\n"
                 "property float red\r\nproperty float green\r\nproperty float blue\r\n"
                 "property double s\r\nproperty double t\r\n"
                 "element face 1\r\nproperty list uchar uint vertex_indices\r\nend_header\r\n");
    for (int v = 0; v < 3; v++) {
        put_typed(&b, "float", v);
        put_typed(&b, "float", 0);
        put_typed(&b, "float", 0);
        put_typed(&b, "float", 1.0);
        put_typed(&b, "float", 0.5);
        put_typed(&b, "float", 0);
        put_typed(&b, "double", 0.125 * v);
        put_typed(&b, "double", 1 - 0.125 * v);
    }
    put_typed(&b, "uchar", 3);
    for (int k = 0; k < 3; k++) put_typed(&b, "uint", k);
    SRM_ASSERT_OK(read_bytes("f.ply", b.data, b.n));
    assert_int_equal(mesh.colors[0], 255);
    assert_int_equal(mesh.colors[1], 128);
    assert_int_equal(mesh.colors[2], 0);
    assert_true(mesh.texcoords[4] == 0.25 && mesh.texcoords[5] == 0.75);
}

static void ply_point_cloud_without_faces(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("p.ply", "ply\nformat ascii 1.0\nelement vertex 2\n"
                                     "property float x\nproperty float y\nproperty float z\n"
                                     "end_header\n1 2 3\n4 5 6\n"));
    assert_int_equal(mesh.vertex_count, 2);
    assert_int_equal(mesh.face_count, 0);
    assert_pos(1, 4, 5, 6);
}

/* ------------------------------------------------------------------------------- STL */

static void stl_ascii_welded(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("a.stl", "solid square\n"
                                     " facet normal 0 0 1\n  outer loop\n"
                                     "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n"
                                     "  endloop\n endfacet\n"
                                     " FACET NORMAL nan nan nan\n  OUTER LOOP\n"
                                     "   VERTEX -0 0 0\n   VERTEX 1 1 0\n   VERTEX 0 1 0\n"
                                     "  ENDLOOP\n ENDFACET\n"
                                     "endsolid square\n"
                                     "solid second\nfacet normal 0 0 1\nouter loop\n"
                                     "vertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\n"
                                     "endfacet\nendsolid\n"));
    assert_int_equal(mesh.vertex_count, 5);
    assert_int_equal(mesh.face_count, 3);
    assert_int_equal(rep.welded_vertices, 4);
    assert_tri(0, 0, 1, 2);
    assert_tri(1, 0, 2, 3);
    assert_tri(2, 0, 1, 4);
    assert_int_equal(rep.binary, 0);
}

/* upper-case keywords throughout, "SOLID" included: still ASCII, not a binary header */
static void stl_ascii_upper_case(void **state)
{
    (void)state;
    SRM_ASSERT_OK(read_text("a.stl", "SOLID UP\nFACET NORMAL 0 0 1\nOUTER LOOP\n"
                                     "VERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 1 1 0\nENDLOOP\nENDFACET\nENDSOLID UP\n"));
    assert_int_equal(mesh.vertex_count, 3);
    assert_int_equal(mesh.face_count, 1);
    assert_int_equal(rep.binary, 0);
    assert_pos(2, 1, 1, 0);
}

static void put_f32(unsigned char *p, float f)
{
    memcpy(p, &f, 4); /* little-endian host */
}

static size_t binary_stl(unsigned char *buf, const char *title, const float (*tri)[9], uint32_t n)
{
    memset(buf, 0, 84);
    memcpy(buf, title, strlen(title));
    memcpy(buf + 80, &n, 4);
    for (uint32_t t = 0; t < n; t++) {
        unsigned char *rec = buf + 84 + 50 * t;
        memset(rec, 0, 50);
        for (int k = 0; k < 9; k++) put_f32(rec + 12 + 4 * k, tri[t][k]);
    }
    return 84 + 50 * (size_t)n;
}

static void stl_binary_detected_by_size(void **state)
{
    (void)state;
    const float tris[2][9] = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}};
    unsigned char buf[200];
    /* a binary file whose header starts with "solid", as many exporters write */
    size_t n = binary_stl(buf, "solid exported by a CAD tool", tris, 2);
    SRM_ASSERT_OK(read_bytes("b.stl", buf, n));
    assert_int_equal(mesh.vertex_count, 4);
    assert_int_equal(mesh.face_count, 2);
    assert_int_equal(rep.welded_vertices, 2);
    assert_int_equal(rep.binary, 1);
    assert_pos(2, 1, 1, 0);
    assert_tri(1, 0, 2, 3);
    /* from memory with format detection */
    srm_mesh_free(&mesh);
    SRM_ASSERT_OK(srm_read_mesh_memory(buf, n, SRM_FORMAT_AUTO, "mem", &mesh, &rep, &err));
    assert_int_equal(rep.format, SRM_FORMAT_STL);
    assert_int_equal(mesh.face_count, 2);
}

/* ------------------------------------------------------------------------------- misc */

static void format_from_path_and_sniffing(void **state)
{
    (void)state;
    assert_int_equal(srm_format_from_path("a/b.OBJ"), SRM_FORMAT_OBJ);
    assert_int_equal(srm_format_from_path("x.Off"), SRM_FORMAT_OFF);
    assert_int_equal(srm_format_from_path("x.ply"), SRM_FORMAT_PLY);
    assert_int_equal(srm_format_from_path("x.stl"), SRM_FORMAT_STL);
    assert_int_equal(srm_format_from_path("x.ply/readme"), SRM_FORMAT_AUTO);
    assert_int_equal(srm_format_from_path("x.objx"), SRM_FORMAT_AUTO);
    assert_int_equal(srm_format_from_path("noext"), SRM_FORMAT_AUTO);
    /* unknown extension: the content decides */
    SRM_ASSERT_OK(read_text("mesh.txt", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    assert_int_equal(rep.format, SRM_FORMAT_OFF);
    SRM_ASSERT_OK(read_text("mesh.dat", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    assert_int_equal(rep.format, SRM_FORMAT_OBJ);
    const char *ply = "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n";
    srm_mesh_free(&mesh);
    SRM_ASSERT_OK(srm_read_mesh_memory(ply, strlen(ply), SRM_FORMAT_AUTO, NULL, &mesh, NULL, NULL));
    assert_int_equal(mesh.vertex_count, 0);
}

static void load_mesh_procedural_and_file(void **state)
{
    (void)state;
    srm_mesh_free(&mesh);
    SRM_ASSERT_OK(srm_load_mesh("@icosphere", &mesh, &rep, &err));
    assert_true(mesh.vertex_count > 0 && mesh.face_count > 0);
    srm_mesh_free(&mesh);
    assert_int_equal(srm_load_mesh("@no-such-model", &mesh, &rep, &err), SRM_ERR_INVALID);
    assert_int_equal(mesh.vertex_count, 0);
    const char *path = srm_test_tmpfile("l.obj");
    srm_test_write_text(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    SRM_ASSERT_OK(srm_load_mesh(path, &mesh, &rep, &err));
    assert_int_equal(mesh.face_count, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(obj_polygons_and_corner_forms, teardown),
        cmocka_unit_test_teardown(obj_negative_indices, teardown),
        cmocka_unit_test_teardown(obj_texcoords_per_vertex, teardown),
        cmocka_unit_test_teardown(obj_texture_seam_drops_texcoords, teardown),
        cmocka_unit_test_teardown(obj_vertex_colors, teardown),
        cmocka_unit_test_teardown(obj_forward_references_and_continuation, teardown),
        cmocka_unit_test_teardown(obj_crlf_line_ends, teardown),
        cmocka_unit_test_teardown(obj_keeps_unreferenced_and_degenerate, teardown),
        cmocka_unit_test_teardown(off_basic_with_comments, teardown),
        cmocka_unit_test_teardown(off_header_variants, teardown),
        cmocka_unit_test_teardown(off_colors_and_texcoords, teardown),
        cmocka_unit_test_teardown(off_empty_mesh, teardown),
        cmocka_unit_test_teardown(ply_ascii_any_order, teardown),
        cmocka_unit_test_teardown(ply_binary_every_type_both_endians, teardown),
        cmocka_unit_test_teardown(ply_float_colors_and_st, teardown),
        cmocka_unit_test_teardown(ply_point_cloud_without_faces, teardown),
        cmocka_unit_test_teardown(stl_ascii_welded, teardown),
        cmocka_unit_test_teardown(stl_ascii_upper_case, teardown),
        cmocka_unit_test_teardown(stl_binary_detected_by_size, teardown),
        cmocka_unit_test_teardown(format_from_path_and_sniffing, teardown),
        cmocka_unit_test_teardown(load_mesh_procedural_and_file, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

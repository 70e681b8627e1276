/* STL reader, ASCII ("solid ... facet normal ... outer loop vertex x y z ... endloop endfacet
 * ... endsolid") and binary (80-byte header, uint32 count, 50 bytes per triangle, little
 * endian). Binary is recognised by its exact size 84 + 50 n, not by the "solid" keyword (many
 * binary files start with it), or by the absence of ASCII structure. STL stores every triangle
 * with its own three corners, so corners with exactly equal positions are welded into one
 * vertex (hash table on the coordinate bits; -0 and +0 are equal) and counted. Normals are
 * ignored (they are recomputed from the winding when needed). */
#include "io.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------- welding */

static uint64_t mix(uint64_t h)
{
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    h ^= h >> 33;
    return h;
}

static uint64_t hash_position(const double *p)
{
    uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (int k = 0; k < 3; k++) {
        double v = p[k] == 0 ? 0.0 : p[k]; /* -0 == +0 */
        uint64_t bits;
        memcpy(&bits, &v, sizeof bits);
        h = mix(h ^ bits);
    }
    return h;
}

/* corners: 3 doubles per corner, 3 corners per triangle. Builds the mesh in place. */
static srm_status weld(const double *corners, size_t corner_count, srm_mesh *mesh,
                       srm_read_report *report)
{
    size_t cap = 16;
    while (cap < 2 * corner_count) cap *= 2;
    uint32_t *table = srm_alloc_array(cap, sizeof(uint32_t));
    double *pos = srm_alloc_array(corner_count ? corner_count : 1, 3 * sizeof(double));
    uint32_t *tri = srm_alloc_array(corner_count ? corner_count : 1, sizeof(uint32_t));
    if (!table || !pos || !tri) {
        srm_free(table);
        srm_free(pos);
        srm_free(tri);
        return SRM_ERR_NOMEM;
    }
    for (size_t i = 0; i < cap; i++) table[i] = SRM_NONE;
    size_t unique = 0;
    for (size_t c = 0; c < corner_count; c++) {
        const double *p = corners + 3 * c;
        size_t slot = (size_t)hash_position(p) & (cap - 1);
        for (;; slot = (slot + 1) & (cap - 1)) {
            uint32_t v = table[slot];
            if (v == SRM_NONE) {
                table[slot] = (uint32_t)unique;
                memcpy(pos + 3 * unique, p, 3 * sizeof(double));
                tri[c] = (uint32_t)unique++;
                break;
            }
            const double *q = pos + 3 * v;
            if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
                tri[c] = v;
                break;
            }
        }
    }
    srm_free(table);
    double *shrunk = srm_realloc_array(pos, unique ? unique : 1, 3 * sizeof(double));
    memset(mesh, 0, sizeof *mesh);
    mesh->positions = shrunk ? shrunk : pos;
    mesh->triangles = tri;
    mesh->vertex_count = unique;
    mesh->face_count = corner_count / 3;
    report->welded_vertices = corner_count - unique;
    return SRM_OK;
}

/* ---------------------------------------------------------------- binary */

static uint32_t load_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static double load_f32(const unsigned char *p)
{
    uint32_t bits = load_u32(p);
    float f;
    memcpy(&f, &bits, sizeof f);
    return (double)f;
}

static srm_status read_binary(const char *data, size_t size, const char *name, srm_mesh *mesh,
                              srm_read_report *report, srm_error *err)
{
    const unsigned char *d = (const unsigned char *)data;
    if (size < 84)
        return srm_io_fail_offset(err, SRM_ERR_PARSE, name, (long long)size,
                                  "neither ASCII STL (no 'solid' keyword) nor binary STL (%zu "
                                  "bytes, shorter than the 84-byte header): truncated data",
                                  size);
    uint64_t n = load_u32(d + 80), expected = 84 + 50 * n;
    if (expected != size)
        return srm_io_fail_offset(err, SRM_ERR_PARSE, name, (long long)(size < expected ? size : expected),
                                  "binary STL header declares %llu triangles, which take %llu "
                                  "bytes, but the file has %zu bytes (%s)",
                                  (unsigned long long)n, (unsigned long long)expected, size,
                                  size < expected ? "truncated data" : "extra data after the triangles");
    report->binary = 1;
    if (3 * n >= SRM_NONE)
        return srm_io_fail_offset(err, SRM_ERR_UNSUPPORTED, name, 80,
                                  "too many triangles (%llu)", (unsigned long long)n);
    double *corners = srm_alloc_array(n ? 9 * n : 1, sizeof(double));
    if (!corners) return srm_fail_at(err, SRM_ERR_NOMEM, name, 0, -1, "%s: out of memory", name);
    for (uint64_t t = 0; t < n; t++) {
        const unsigned char *rec = d + 84 + 50 * t + 12;
        for (int k = 0; k < 9; k++) {
            double v = load_f32(rec + 4 * k);
            if (!isfinite(v)) {
                srm_free(corners);
                return srm_io_fail_offset(err, SRM_ERR_PARSE, name,
                                          (long long)(84 + 50 * t + 12 + 4 * (uint64_t)k),
                                          "triangle %llu has a non-finite coordinate (NaN/Inf)",
                                          (unsigned long long)t);
            }
            corners[9 * t + (uint64_t)k] = v;
        }
    }
    srm_status st = weld(corners, (size_t)(3 * n), mesh, report);
    srm_free(corners);
    if (st != SRM_OK) return srm_fail_at(err, st, name, 0, -1, "%s: out of memory", name);
    return SRM_OK;
}

/* ---------------------------------------------------------------- ascii */

typedef struct stl_ascii {
    srm_text t;
    double *corners;
    size_t corner_count, corner_cap;
    srm_error *err;
} stl_ascii;

static srm_status expect(stl_ascii *s, const char *word)
{
    srm_text *t = &s->t;
    srm_text_skip_space(t, 0);
    if (!srm_text_word_is(t, word)) {
        char tok[64];
        if (t->p >= t->end)
            return srm_io_fail_line(s->err, SRM_ERR_PARSE, t->name, srm_text_error_line(t),
                                    "unexpected end of file where '%s' was expected (truncated "
                                    "data)",
                                    word);
        return srm_io_fail_line(s->err, SRM_ERR_PARSE, t->name, t->line,
                                "expected '%s', found '%s'", word,
                                srm_io_token_text(t->p, t->end, tok, sizeof tok));
    }
    t->p += strlen(word);
    return SRM_OK;
}

static srm_status add_corner(stl_ascii *s, const double *p)
{
    void *q = s->corners;
    if (srm_grow(&q, &s->corner_cap, s->corner_count + 1, 3 * sizeof(double)) != SRM_OK)
        return srm_io_fail_line(s->err, SRM_ERR_NOMEM, s->t.name, s->t.line, "out of memory");
    s->corners = q;
    memcpy(s->corners + 3 * s->corner_count++, p, 3 * sizeof(double));
    return SRM_OK;
}

/* "outer loop vertex.. endloop": 3 or more corners, fan-triangulated. */
static srm_status parse_loop(stl_ascii *s, srm_read_report *report)
{
    srm_status st;
    if ((st = expect(s, "outer")) != SRM_OK || (st = expect(s, "loop")) != SRM_OK) return st;
    double first[3], prev[3], p[3];
    size_t n = 0;
    long line = s->t.line;
    for (;;) {
        srm_text_skip_space(&s->t, 0);
        if (!srm_text_word_is(&s->t, "vertex")) break;
        s->t.p += 6;
        for (int k = 0; k < 3; k++) {
            srm_text_skip_space(&s->t, 0);
            if ((st = srm_text_double(&s->t, 0, "a vertex coordinate", &p[k], s->err)) != SRM_OK)
                return st;
        }
        if (n >= 2 && ((st = add_corner(s, first)) != SRM_OK || (st = add_corner(s, prev)) != SRM_OK ||
                       (st = add_corner(s, p)) != SRM_OK))
            return st;
        if (n == 0) memcpy(first, p, sizeof p);
        memcpy(prev, p, sizeof p);
        n++;
    }
    if (n < 3)
        return srm_io_fail_line(s->err, SRM_ERR_PARSE, s->t.name, line,
                                "facet has %zu vertices; at least 3 are needed", n);
    if (n > 3) report->polygons_triangulated++;
    return expect(s, "endloop");
}

static srm_status parse_solids(stl_ascii *s, srm_read_report *report)
{
    srm_text *t = &s->t;
    srm_status st;
    int solids = 0;
    for (;;) {
        srm_text_skip_space(t, 0);
        if (t->p >= t->end && solids > 0) return SRM_OK;
        if ((st = expect(s, "solid")) != SRM_OK) return st;
        srm_text_skip_line(t); /* the solid's name */
        solids++;
        for (;;) {
            srm_text_skip_space(t, 0);
            if (srm_text_word_is(t, "endsolid")) {
                srm_text_skip_line(t);
                break;
            }
            if ((st = expect(s, "facet")) != SRM_OK) return st;
            if ((st = expect(s, "normal")) != SRM_OK) return st;
            for (int k = 0; k < 3; k++) { /* some writers put nan here: ignored */
                srm_text_skip_space(t, 0);
                srm_text_skip_token(t);
            }
            if ((st = parse_loop(s, report)) != SRM_OK || (st = expect(s, "endfacet")) != SRM_OK)
                return st;
        }
    }
}

static srm_status read_ascii(const char *data, size_t size, const char *name, srm_mesh *mesh,
                             srm_read_report *report, srm_error *err)
{
    stl_ascii s;
    memset(&s, 0, sizeof s);
    srm_text_init(&s.t, data, size, name);
    s.err = err;
    srm_status st = parse_solids(&s, report);
    if (st == SRM_OK && s.corner_count >= SRM_NONE)
        st = srm_io_fail_line(err, SRM_ERR_UNSUPPORTED, name, s.t.line, "too many triangles");
    if (st == SRM_OK && (st = weld(s.corners, s.corner_count, mesh, report)) != SRM_OK)
        srm_fail_at(err, st, name, 0, -1, "%s: out of memory", name);
    srm_free(s.corners);
    return st;
}

/* ---------------------------------------------------------------- entry */

static bool looks_ascii(const char *data, size_t size)
{
    size_t i = 0;
    while (i < size && srm_is_space(data[i])) i++;
    if (size - i < 5) return false;
    for (int k = 0; k < 5; k++) /* keywords in any case, as the ASCII parser reads them */
        if ((data[i + k] | 0x20) != "solid"[k]) return false;
    return memchr(data, 0, size) == NULL; /* binary headers may say "solid" too */
}

srm_status srm_read_stl(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err)
{
    if (size >= 84 && 84 + 50 * (uint64_t)load_u32((const unsigned char *)data + 80) == size)
        return read_binary(data, size, name, mesh, report, err);
    if (looks_ascii(data, size)) return read_ascii(data, size, name, mesh, report, err);
    return read_binary(data, size, name, mesh, report, err);
}

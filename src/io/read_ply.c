/* PLY reader (Greg Turk's polygon file format): ascii, binary_little_endian and
 * binary_big_endian; elements and properties in any order with any scalar type (char/int8,
 * uchar/uint8, short/int16, ushort/uint16, int/int32, uint/uint32, float/float32,
 * double/float64) and list properties with any integer count/index types. Used: vertex x/y/z,
 * red/green/blue (diffuse_* too), s/t, u/v, texture_u/texture_v (texture_s/texture_t); face
 * vertex_indices or vertex_index (polygons fan-triangulated). Everything else is skipped. The
 * element counts of the header are checked against the size of the data before allocating. */
#include "io.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef enum ply_type {
    PLY_NONE = 0, PLY_I8, PLY_U8, PLY_I16, PLY_U16, PLY_I32, PLY_U32, PLY_F32, PLY_F64
} ply_type;
static const size_t type_size[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};

typedef enum ply_role {
    ROLE_SKIP = 0, ROLE_X, ROLE_Y, ROLE_Z, ROLE_R, ROLE_G, ROLE_B, ROLE_S, ROLE_T, ROLE_FACE
} ply_role;

typedef enum ply_encoding { PLY_ASCII, PLY_LE, PLY_BE } ply_encoding;

typedef struct ply_property {
    ply_type type;       /* scalar type, or item type of a list */
    ply_type count_type; /* PLY_NONE for scalars */
    ply_role role;
    long line; /* header line, for messages */
} ply_property;

typedef enum ply_kind { KIND_OTHER, KIND_VERTEX, KIND_FACE } ply_kind;

typedef struct ply_element {
    char name[64];
    uint64_t count;
    ply_kind kind;
    ply_property *props;
    size_t prop_count, prop_cap;
    unsigned roles; /* bit per ply_role already taken (headers may be huge: no rescans) */
    long line;
} ply_element;

typedef struct ply_reader {
    const char *data;
    size_t size;
    const char *name;
    ply_encoding encoding;
    bool has_format;
    ply_element *elements;
    size_t element_count, element_cap;
    unsigned kinds_seen; /* bit per ply_kind */
    size_t body;      /* offset of the first data byte */
    long body_line;   /* line of the first data byte (ascii) */
    uint64_t vertices; /* header count of the vertex element */
    bool want_colors, want_texcoords;
    srm_builder b;
    uint8_t *colors;
    double *texcoords;
    srm_read_report *report;
    srm_error *err;
} ply_reader;

/* ---------------------------------------------------------------- header */

static ply_type parse_type(const char *w, size_t n)
{
    static const struct {
        const char *name;
        ply_type type;
    } names[] = {{"char", PLY_I8},    {"int8", PLY_I8},     {"uchar", PLY_U8},   {"uint8", PLY_U8},
                 {"short", PLY_I16},  {"int16", PLY_I16},   {"ushort", PLY_U16}, {"uint16", PLY_U16},
                 {"int", PLY_I32},    {"int32", PLY_I32},   {"uint", PLY_U32},   {"uint32", PLY_U32},
                 {"float", PLY_F32},  {"float32", PLY_F32}, {"double", PLY_F64}, {"float64", PLY_F64}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strlen(names[i].name) == n && memcmp(names[i].name, w, n) == 0) return names[i].type;
    return PLY_NONE;
}

static bool is_integer_type(ply_type t)
{
    return t != PLY_NONE && t != PLY_F32 && t != PLY_F64;
}

static bool word_eq(const char *w, size_t n, const char *s)
{
    return strlen(s) == n && memcmp(w, s, n) == 0;
}

static ply_role vertex_role(const char *w, size_t n)
{
    static const struct {
        const char *name;
        ply_role role;
    } names[] = {{"x", ROLE_X},         {"y", ROLE_Y},           {"z", ROLE_Z},
                 {"red", ROLE_R},       {"green", ROLE_G},       {"blue", ROLE_B},
                 {"diffuse_red", ROLE_R}, {"diffuse_green", ROLE_G}, {"diffuse_blue", ROLE_B},
                 {"s", ROLE_S},         {"t", ROLE_T},           {"u", ROLE_S},
                 {"v", ROLE_T},         {"texture_u", ROLE_S},   {"texture_v", ROLE_T},
                 {"texture_s", ROLE_S}, {"texture_t", ROLE_T}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (word_eq(w, n, names[i].name)) return names[i].role;
    return ROLE_SKIP;
}

/* Next blank-separated word of the header line; length 0 at the end of the line. */
static const char *next_word(srm_text *t, size_t *n)
{
    srm_text_skip_blank(t);
    const char *w = t->p;
    srm_text_skip_token(t);
    *n = (size_t)(t->p - w);
    return w;
}

static srm_status header_fail(ply_reader *r, long line, srm_status st, const char *what,
                              const char *w, size_t n)
{
    char tok[64];
    char word[64];
    size_t k = n < sizeof word - 1 ? n : sizeof word - 1;
    memcpy(word, w, k);
    word[k] = 0;
    return srm_io_fail_line(r->err, st, r->name, line, "%s '%s'", what,
                            srm_io_token_text(word, word + k, tok, sizeof tok));
}

static srm_status parse_format(ply_reader *r, srm_text *t)
{
    size_t n;
    const char *w = next_word(t, &n);
    if (word_eq(w, n, "ascii"))
        r->encoding = PLY_ASCII;
    else if (word_eq(w, n, "binary_little_endian"))
        r->encoding = PLY_LE;
    else if (word_eq(w, n, "binary_big_endian"))
        r->encoding = PLY_BE;
    else
        return header_fail(r, t->line, SRM_ERR_UNSUPPORTED, "unsupported PLY format", w, n);
    r->has_format = true;
    return SRM_OK;
}

static srm_status parse_element(ply_reader *r, srm_text *t)
{
    size_t n;
    const char *w = next_word(t, &n);
    if (n == 0) return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line, "element without a name");
    void *p = r->elements;
    if (srm_grow(&p, &r->element_cap, r->element_count + 1, sizeof(ply_element)) != SRM_OK)
        return SRM_ERR_NOMEM;
    r->elements = p;
    ply_element *e = &r->elements[r->element_count++];
    memset(e, 0, sizeof *e);
    memcpy(e->name, w, n < sizeof e->name - 1 ? n : sizeof e->name - 1);
    e->line = t->line;
    e->kind = word_eq(w, n, "vertex") ? KIND_VERTEX : word_eq(w, n, "face") ? KIND_FACE : KIND_OTHER;
    if (e->kind != KIND_OTHER) {
        if (r->kinds_seen & (1u << e->kind))
            return header_fail(r, t->line, SRM_ERR_PARSE, "second element named", w, n);
        r->kinds_seen |= 1u << e->kind;
    }
    srm_text_skip_blank(t);
    int64_t count;
    srm_status st = srm_text_int(t, 0, "an element count", &count, r->err);
    if (st != SRM_OK) return st;
    if (count < 0)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line, "negative element count");
    e->count = (uint64_t)count;
    return SRM_OK;
}

static srm_status add_property(ply_reader *r, srm_text *t, ply_property prop, const char *name,
                               size_t n)
{
    if (r->element_count == 0)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line,
                                "property before any element");
    ply_element *e = &r->elements[r->element_count - 1];
    if (e->kind == KIND_VERTEX && prop.count_type == PLY_NONE) prop.role = vertex_role(name, n);
    if (e->kind == KIND_FACE && prop.count_type != PLY_NONE &&
        (word_eq(name, n, "vertex_indices") || word_eq(name, n, "vertex_index"))) {
        if (!is_integer_type(prop.type))
            return srm_io_fail_line(r->err, SRM_ERR_UNSUPPORTED, r->name, t->line,
                                    "unsupported face index type (float); indices must be integers");
        prop.role = ROLE_FACE;
    }
    if (e->roles & (1u << prop.role)) prop.role = ROLE_SKIP; /* the first of synonyms wins */
    if (prop.role != ROLE_SKIP) e->roles |= 1u << prop.role;
    void *p = e->props;
    if (srm_grow(&p, &e->prop_cap, e->prop_count + 1, sizeof(ply_property)) != SRM_OK)
        return SRM_ERR_NOMEM;
    e->props = p;
    e->props[e->prop_count++] = prop;
    return SRM_OK;
}

static srm_status parse_property(ply_reader *r, srm_text *t)
{
    ply_property prop = {PLY_NONE, PLY_NONE, ROLE_SKIP, t->line};
    size_t n;
    const char *w = next_word(t, &n);
    if (word_eq(w, n, "list")) {
        w = next_word(t, &n);
        prop.count_type = parse_type(w, n);
        if (prop.count_type == PLY_NONE)
            return header_fail(r, t->line, SRM_ERR_UNSUPPORTED, "unsupported property type", w, n);
        if (!is_integer_type(prop.count_type))
            return header_fail(r, t->line, SRM_ERR_UNSUPPORTED,
                               "unsupported list count type (must be an integer type)", w, n);
        w = next_word(t, &n);
    }
    prop.type = parse_type(w, n);
    if (prop.type == PLY_NONE)
        return header_fail(r, t->line, SRM_ERR_UNSUPPORTED, "unsupported property type", w, n);
    const char *name = next_word(t, &n);
    if (n == 0)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line, "property without a name");
    return add_property(r, t, prop, name, n);
}

static srm_status parse_header(ply_reader *r)
{
    srm_text t;
    srm_text_init(&t, r->data, r->size, r->name);
    if (!(r->size >= 4 && memcmp(r->data, "ply", 3) == 0 &&
          (r->data[3] == '\n' || (r->data[3] == '\r' && r->size > 4 && r->data[4] == '\n'))))
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, 1,
                                "not a PLY file (the first line is not 'ply')");
    srm_text_skip_line(&t);
    while (t.p < t.end) {
        size_t n;
        const char *w = next_word(&t, &n);
        srm_status st = SRM_OK;
        if (word_eq(w, n, "format"))
            st = parse_format(r, &t);
        else if (word_eq(w, n, "element"))
            st = parse_element(r, &t);
        else if (word_eq(w, n, "property"))
            st = parse_property(r, &t);
        else if (word_eq(w, n, "end_header")) {
            if (!r->has_format)
                return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t.line,
                                        "header has no 'format' line");
            srm_text_skip_line(&t);
            r->body = (size_t)(t.p - t.begin);
            r->body_line = t.line;
            return SRM_OK;
        } else if (!(n == 0 || word_eq(w, n, "comment") || word_eq(w, n, "obj_info")))
            st = header_fail(r, t.line, SRM_ERR_PARSE, "unknown PLY header keyword", w, n);
        if (st == SRM_ERR_NOMEM)
            return srm_io_fail_line(r->err, st, r->name, t.line, "out of memory reading the header");
        if (st != SRM_OK) return st;
        srm_text_skip_line(&t);
    }
    return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, srm_text_error_line(&t),
                            "the header has no 'end_header' line (truncated file?)");
}

/* Which vertex data exist; faces need a vertex element. */
static srm_status check_elements(ply_reader *r)
{
    bool roles[ROLE_FACE + 1] = {false};
    bool have_vertex = false;
    for (size_t i = 0; i < r->element_count; i++) {
        ply_element *e = &r->elements[i];
        for (size_t k = 0; k < e->prop_count; k++) roles[e->props[k].role] = true;
        if (e->kind == KIND_VERTEX) {
            have_vertex = true;
            r->vertices = e->count;
            if (!roles[ROLE_X] || !roles[ROLE_Y] || !roles[ROLE_Z])
                return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, e->line,
                                        "the vertex element lacks an x, y or z property");
        }
        if (e->kind == KIND_FACE && !roles[ROLE_FACE])
            return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, e->line,
                                    "the face element has no 'vertex_indices' list");
    }
    if (!have_vertex)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, r->body_line,
                                "the header declares no vertex element");
    r->want_colors = roles[ROLE_R] && roles[ROLE_G] && roles[ROLE_B];
    r->want_texcoords = roles[ROLE_S] && roles[ROLE_T];
    return SRM_OK;
}

/* Least number of bytes an element record can take: binary sizes, or for ascii 2 bytes per
 * token (a digit and a separator). Faces need at least 3 indices. */
static uint64_t min_record_size(const ply_reader *r, const ply_element *e)
{
    uint64_t bytes = 0;
    for (size_t k = 0; k < e->prop_count; k++) {
        const ply_property *p = &e->props[k];
        uint64_t items = p->role == ROLE_FACE ? 3 : 0;
        if (r->encoding == PLY_ASCII)
            bytes += 2 * (1 + items);
        else if (p->count_type != PLY_NONE)
            bytes += type_size[p->count_type] + items * type_size[p->type];
        else
            bytes += type_size[p->type];
    }
    return bytes;
}

static srm_status check_sizes(ply_reader *r)
{
    uint64_t need = 0, have = (uint64_t)(r->size - r->body);
    for (size_t i = 0; i < r->element_count; i++) {
        const ply_element *e = &r->elements[i];
        uint64_t rec = min_record_size(r, e);
        bool overflow = rec && e->count > UINT64_MAX / rec;
        uint64_t bytes = overflow ? UINT64_MAX : rec * e->count;
        need = need > UINT64_MAX - bytes ? UINT64_MAX : need + bytes;
        if (need > have + (r->encoding == PLY_ASCII)) {
            char needed[32];
            if (need == UINT64_MAX)
                snprintf(needed, sizeof needed, "more than 2^64");
            else
                snprintf(needed, sizeof needed, "%llu", (unsigned long long)need);
            return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, e->line,
                                    "header declares %llu '%s' elements; with the elements "
                                    "before them they need at least %s bytes, but only %llu "
                                    "bytes of data follow the header (truncated file or wrong "
                                    "header)",
                                    (unsigned long long)e->count, e->name, needed,
                                    (unsigned long long)have);
        }
    }
    return SRM_OK;
}

/* ---------------------------------------------------------------- shared */

typedef struct vertex_values {
    double v[ROLE_FACE];
} vertex_values;

static srm_status store_vertex(ply_reader *r, const vertex_values *vv, ply_type color_type[3])
{
    size_t i = r->b.vertex_count;
    srm_builder_add_vertex(&r->b, vv->v[ROLE_X], vv->v[ROLE_Y], vv->v[ROLE_Z]); /* reserved */
    if (r->colors)
        for (int k = 0; k < 3; k++) {
            double c = vv->v[ROLE_R + k];
            r->colors[3 * i + (size_t)k] = is_integer_type(color_type[k])
                                               ? (uint8_t)(c < 0 ? 0 : c > 255 ? 255 : c)
                                               : srm_color_byte(c);
        }
    if (r->texcoords) {
        r->texcoords[2 * i] = vv->v[ROLE_S];
        r->texcoords[2 * i + 1] = vv->v[ROLE_T];
    }
    return SRM_OK;
}

static bool finite_vertex(const ply_reader *r, const vertex_values *vv)
{
    return isfinite(vv->v[ROLE_X]) && isfinite(vv->v[ROLE_Y]) && isfinite(vv->v[ROLE_Z]) &&
           (!r->texcoords || (isfinite(vv->v[ROLE_S]) && isfinite(vv->v[ROLE_T])));
}

static void color_types(const ply_element *e, ply_type out[3])
{
    for (size_t k = 0; k < e->prop_count; k++)
        if (e->props[k].role >= ROLE_R && e->props[k].role <= ROLE_B)
            out[e->props[k].role - ROLE_R] = e->props[k].type;
}

/* ---------------------------------------------------------------- binary */

static uint64_t load_uint(const unsigned char *p, size_t n, bool big)
{
    uint64_t v = 0;
    for (size_t i = 0; i < n; i++) v |= (uint64_t)p[big ? i : n - 1 - i] << (8 * (n - 1 - i));
    return v;
}

static double load_value(const unsigned char *p, ply_type type, bool big)
{
    uint64_t u = load_uint(p, type_size[type], big);
    switch (type) {
    case PLY_I8: return (double)(int8_t)(uint8_t)u;
    case PLY_U8: return (double)u;
    case PLY_I16: return (double)(int16_t)(uint16_t)u;
    case PLY_U16: return (double)u;
    case PLY_I32: return (double)(int32_t)(uint32_t)u;
    case PLY_U32: return (double)u;
    case PLY_F32: {
        uint32_t b32 = (uint32_t)u;
        float f;
        memcpy(&f, &b32, sizeof f);
        return (double)f;
    }
    case PLY_F64: {
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    case PLY_NONE: break;
    }
    return 0;
}

static int64_t load_int(const unsigned char *p, ply_type type, bool big)
{
    uint64_t u = load_uint(p, type_size[type], big);
    switch (type) {
    case PLY_I8: return (int8_t)(uint8_t)u;
    case PLY_I16: return (int16_t)(uint16_t)u;
    case PLY_I32: return (int32_t)(uint32_t)u;
    default: return (int64_t)u;
    }
}

typedef struct bin_cursor {
    const unsigned char *base;
    size_t pos, size;
    bool big;
} bin_cursor;

static srm_status truncated(ply_reader *r, const bin_cursor *c, const ply_element *e, uint64_t i)
{
    return srm_io_fail_offset(r->err, SRM_ERR_PARSE, r->name, (long long)c->pos,
                              "truncated data in '%s' element %llu (the file ends at byte %zu)",
                              e->name, (unsigned long long)i, c->size);
}

static srm_status bin_face(ply_reader *r, bin_cursor *c, const ply_property *p, int64_t n,
                           size_t at, uint64_t face)
{
    if (n < 3)
        return srm_io_fail_offset(r->err, SRM_ERR_PARSE, r->name, (long long)at,
                                  "face %llu has %lld vertices; at least 3 are needed",
                                  (unsigned long long)face, (long long)n);
    if (srm_builder_poly_reserve(&r->b, (size_t)n) != SRM_OK) return SRM_ERR_NOMEM;
    size_t sz = type_size[p->type];
    for (int64_t k = 0; k < n; k++, c->pos += sz) {
        int64_t index = load_int(c->base + c->pos, p->type, c->big);
        if (index < 0 || (uint64_t)index >= r->vertices)
            return srm_io_fail_offset(r->err, SRM_ERR_PARSE, r->name, (long long)c->pos,
                                      "vertex index %lld out of range in face %llu (the file "
                                      "has %llu vertices)",
                                      (long long)index, (unsigned long long)face,
                                      (unsigned long long)r->vertices);
        r->b.poly[k] = (uint32_t)index;
    }
    return srm_builder_add_polygon(&r->b, r->b.poly, (size_t)n, r->report);
}

static srm_status bin_list(ply_reader *r, bin_cursor *c, const ply_element *e,
                           const ply_property *p, uint64_t i)
{
    size_t cs = type_size[p->count_type], at = c->pos;
    if (c->size - c->pos < cs) return truncated(r, c, e, i);
    int64_t n = load_int(c->base + c->pos, p->count_type, c->big);
    c->pos += cs;
    if (n < 0)
        return srm_io_fail_offset(r->err, SRM_ERR_PARSE, r->name, (long long)at,
                                  "negative list length %lld in '%s' element %llu", (long long)n,
                                  e->name, (unsigned long long)i);
    if ((uint64_t)n > (c->size - c->pos) / type_size[p->type]) return truncated(r, c, e, i);
    if (p->role == ROLE_FACE) return bin_face(r, c, p, n, at, i);
    c->pos += (size_t)n * type_size[p->type];
    return SRM_OK;
}

static srm_status bin_element(ply_reader *r, bin_cursor *c, const ply_element *e)
{
    bool fixed = true;
    size_t record = 0;
    for (size_t k = 0; k < e->prop_count; k++) {
        if (e->props[k].count_type != PLY_NONE) fixed = false;
        record += type_size[e->props[k].type];
    }
    if (e->kind == KIND_OTHER && fixed) { /* skipped at once (lists before may have used more
                                            * than check_sizes assumed, so check again) */
        if (record && e->count > (c->size - c->pos) / record) {
            size_t fit = (c->size - c->pos) / record;
            c->pos += fit * record;
            return truncated(r, c, e, fit);
        }
        c->pos += (size_t)e->count * record;
        return SRM_OK;
    }
    ply_type ctype[3] = {PLY_U8, PLY_U8, PLY_U8};
    color_types(e, ctype);
    for (uint64_t i = 0; i < e->count; i++) {
        vertex_values vv = {{0}};
        size_t start = c->pos;
        for (size_t k = 0; k < e->prop_count; k++) {
            const ply_property *p = &e->props[k];
            if (p->count_type != PLY_NONE) {
                srm_status st = bin_list(r, c, e, p, i);
                if (st != SRM_OK) return st;
                continue;
            }
            size_t sz = type_size[p->type];
            if (c->size - c->pos < sz) return truncated(r, c, e, i);
            if (p->role != ROLE_SKIP) vv.v[p->role] = load_value(c->base + c->pos, p->type, c->big);
            c->pos += sz;
        }
        if (e->kind == KIND_VERTEX) {
            if (!finite_vertex(r, &vv))
                return srm_io_fail_offset(r->err, SRM_ERR_PARSE, r->name, (long long)start,
                                          "vertex %llu has a non-finite coordinate (NaN/Inf)",
                                          (unsigned long long)i);
            store_vertex(r, &vv, ctype);
        }
    }
    return SRM_OK;
}

static srm_status parse_binary(ply_reader *r)
{
    bin_cursor c = {(const unsigned char *)r->data, r->body, r->size, r->encoding == PLY_BE};
    for (size_t i = 0; i < r->element_count; i++) {
        srm_status st = bin_element(r, &c, &r->elements[i]);
        if (st != SRM_OK) return st;
    }
    return SRM_OK;
}

/* ---------------------------------------------------------------- ascii */

static srm_status ascii_token_check(ply_reader *r, srm_text *t, const ply_element *e, uint64_t i)
{
    srm_text_skip_space(t, 0);
    if (t->p >= t->end)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, srm_text_error_line(t),
                                "unexpected end of file in '%s' element %llu (truncated data)",
                                e->name, (unsigned long long)i);
    return SRM_OK;
}

static srm_status ascii_list(ply_reader *r, srm_text *t, const ply_element *e,
                             const ply_property *p, uint64_t i)
{
    int64_t n;
    srm_status st = ascii_token_check(r, t, e, i);
    if (st != SRM_OK || (st = srm_text_int(t, 0, "a list length", &n, r->err)) != SRM_OK) return st;
    if (n < 0)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line,
                                "negative list length %lld in '%s' element %llu", (long long)n,
                                e->name, (unsigned long long)i);
    if ((uint64_t)n > (uint64_t)(t->end - t->p) / 2 + 1)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line,
                                "list length %lld in '%s' element %llu is longer than the rest "
                                "of the file (truncated data)",
                                (long long)n, e->name, (unsigned long long)i);
    if (p->role != ROLE_FACE) {
        for (int64_t k = 0; k < n; k++) {
            if ((st = ascii_token_check(r, t, e, i)) != SRM_OK) return st;
            srm_text_skip_token(t);
        }
        return SRM_OK;
    }
    if (n < 3)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line,
                                "face %llu has %lld vertices; at least 3 are needed",
                                (unsigned long long)i, (long long)n);
    if (srm_builder_poly_reserve(&r->b, (size_t)n) != SRM_OK) return SRM_ERR_NOMEM;
    for (int64_t k = 0; k < n; k++) {
        int64_t index;
        if ((st = ascii_token_check(r, t, e, i)) != SRM_OK ||
            (st = srm_text_int(t, 0, "a vertex index", &index, r->err)) != SRM_OK)
            return st;
        if (index < 0 || (uint64_t)index >= r->vertices)
            return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line,
                                    "vertex index %lld out of range in face %llu (the file has "
                                    "%llu vertices)",
                                    (long long)index, (unsigned long long)i,
                                    (unsigned long long)r->vertices);
        r->b.poly[k] = (uint32_t)index;
    }
    return srm_builder_add_polygon(&r->b, r->b.poly, (size_t)n, r->report);
}

/* A record may run over several lines, but none ends inside a line: every writer puts one per
 * line, so a value left on the line is a stray token or a property the header does not declare,
 * or the record began on an earlier line that misses a value; reading on would misalign every
 * later record and name the wrong line. */
static srm_status ascii_record_end(ply_reader *r, srm_text *t, const ply_element *e, uint64_t i,
                                   long first_line)
{
    srm_text_skip_blank(t);
    if (srm_text_at_eol(t, 0)) return SRM_OK;
    char tok[64];
    const char *plural = e->prop_count == 1 ? "y" : "ies";
    srm_io_token_text(t->p, t->end, tok, sizeof tok);
    if (first_line != t->line)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, first_line,
                                "'%s' element %llu has too few values on this line (the header "
                                "declares %zu propert%s; it ran onto line %ld, leaving '%s' there)",
                                e->name, (unsigned long long)i, e->prop_count, plural, t->line, tok);
    return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t->line,
                            "'%s' after the last value of '%s' element %llu (the header declares "
                            "%zu propert%s; one record per line)",
                            tok, e->name, (unsigned long long)i, e->prop_count, plural);
}

static srm_status ascii_element(ply_reader *r, srm_text *t, const ply_element *e)
{
    if (e->prop_count == 0) return SRM_OK;
    ply_type ctype[3] = {PLY_U8, PLY_U8, PLY_U8};
    color_types(e, ctype);
    for (uint64_t i = 0; i < e->count; i++) {
        vertex_values vv = {{0}};
        srm_text_skip_space(t, 0);
        long first_line = t->line;
        for (size_t k = 0; k < e->prop_count; k++) {
            const ply_property *p = &e->props[k];
            srm_status st;
            if (p->count_type != PLY_NONE) {
                if ((st = ascii_list(r, t, e, p, i)) != SRM_OK) return st;
                continue;
            }
            if ((st = ascii_token_check(r, t, e, i)) != SRM_OK) return st;
            if (p->role == ROLE_SKIP) {
                srm_text_skip_token(t);
                continue;
            }
            const char *what = p->role <= ROLE_Z ? "a vertex coordinate" : "a vertex property";
            if ((st = srm_text_double(t, 0, what, &vv.v[p->role], r->err)) != SRM_OK) return st;
        }
        if (e->kind == KIND_VERTEX) store_vertex(r, &vv, ctype);
        srm_status st = ascii_record_end(r, t, e, i, first_line);
        if (st != SRM_OK) return st;
    }
    return SRM_OK;
}

static srm_status parse_ascii(ply_reader *r)
{
    srm_text t;
    srm_text_init(&t, r->data, r->size, r->name);
    t.p = r->data + r->body;
    t.line = r->body_line;
    for (size_t i = 0; i < r->element_count; i++) {
        srm_status st = ascii_element(r, &t, &r->elements[i]);
        if (st != SRM_OK) return st;
    }
    /* as in OFF: a count one too low would drop the last records silently */
    srm_text_skip_space(&t, 0);
    if (t.p < t.end) {
        const ply_element *last = &r->elements[r->element_count - 1];
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->name, t.line,
                                "data after the %llu '%s' elements the header declares (is its "
                                "count too low?)",
                                (unsigned long long)last->count, last->name);
    }
    return SRM_OK;
}

/* ---------------------------------------------------------------- entry */

static srm_status parse(ply_reader *r)
{
    srm_status st;
    if ((st = parse_header(r)) != SRM_OK || (st = check_elements(r)) != SRM_OK ||
        (st = check_sizes(r)) != SRM_OK)
        return st;
    uint64_t faces = 0;
    for (size_t i = 0; i < r->element_count; i++) {
        const ply_element *e = &r->elements[i];
        if (e->kind == KIND_FACE) faces = e->count;
        if (e->kind == KIND_VERTEX && e->count >= SRM_NONE)
            return srm_io_fail_line(r->err, SRM_ERR_UNSUPPORTED, r->name, e->line,
                                    "too many vertices (%llu; at most 2^32-2 are supported)",
                                    (unsigned long long)e->count);
    }
    size_t nv = (size_t)r->vertices;
    if (srm_builder_reserve(&r->b, nv, (size_t)faces) != SRM_OK) return SRM_ERR_NOMEM;
    if (r->want_colors && !(r->colors = srm_alloc_array(nv ? nv : 1, 3))) return SRM_ERR_NOMEM;
    if (r->want_texcoords && !(r->texcoords = srm_alloc_array(nv ? nv : 1, 2 * sizeof(double))))
        return SRM_ERR_NOMEM;
    r->report->binary = r->encoding != PLY_ASCII;
    return r->encoding == PLY_ASCII ? parse_ascii(r) : parse_binary(r);
}

static void free_reader(ply_reader *r)
{
    for (size_t i = 0; i < r->element_count; i++) srm_free(r->elements[i].props);
    srm_free(r->elements);
    srm_builder_free(&r->b);
    srm_free(r->colors);
    srm_free(r->texcoords);
}

srm_status srm_read_ply(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err)
{
    ply_reader r;
    memset(&r, 0, sizeof r);
    r.data = data;
    r.size = size;
    r.name = name;
    r.report = report;
    r.err = err;
    srm_status st = parse(&r);
    if (st == SRM_OK) st = srm_builder_finish(&r.b, mesh);
    if (st != SRM_OK) {
        if (st == SRM_ERR_NOMEM)
            srm_fail_at(err, st, name, 0, -1, "%s: out of memory reading the mesh", name);
        free_reader(&r);
        return st;
    }
    mesh->colors = r.colors;
    mesh->texcoords = r.texcoords;
    report->has_colors = r.colors != NULL;
    report->has_texcoords = r.texcoords != NULL;
    r.colors = NULL;
    r.texcoords = NULL;
    free_reader(&r);
    return SRM_OK;
}

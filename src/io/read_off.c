/* OFF reader (Geomview "Object File Format"): header [ST][C][N][n]OFF (the keyword may be
 * omitted), counts "V F [E]", V vertex records "x y z [nx ny nz] [r g b [a]] [s t]" and F
 * polygons "n i1 .. in [face colour ...]". '#' starts a comment. Polygons are fan-triangulated;
 * per-vertex colours (COFF, integers 0..255 or floats 0..1) and texture coordinates (STOFF) are
 * read; normals and per-face colours are ignored. Records are line-based: values after the
 * expected ones on the same line are ignored; records after the declared faces are an error. */
#include "io.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef struct off_header {
    bool st, color, normal;
    int64_t vertices, faces;
} off_header;

typedef struct off_reader {
    srm_text t;
    off_header h;
    srm_builder b;
    double *texcoords;
    uint8_t *colors;
    srm_read_report *report;
    srm_error *err;
} off_reader;

static srm_status fail(off_reader *r, srm_status st, const char *fmt, ...) SRM_PRINTF(3, 4);
static srm_status fail(off_reader *r, srm_status st, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return srm_io_fail_line(r->err, st, r->t.name, r->t.line, "%s", msg);
}

/* Keyword with its prefix letters, or no keyword at all (the file starts with the counts). */
static srm_status parse_keyword(off_reader *r)
{
    srm_text *t = &r->t;
    srm_text_skip_space(t, '#');
    const char *w = t->p;
    srm_text_skip_token(t);
    bool digits = t->p > w;
    for (const char *c = w; c < t->p; c++)
        if (*c < '0' || *c > '9') digits = false;
    if (digits) { /* no keyword: the file starts with the counts */
        t->p = w;
        return SRM_OK;
    }
    size_t n = (size_t)(t->p - w);
    char tok[64];
    if (n < 3 || n > 9 || memcmp(t->p - 3, "OFF", 3) != 0)
        return fail(r, SRM_ERR_PARSE, "not an OFF file: expected the 'OFF' keyword, found '%s'",
                    srm_io_token_text(w, t->end, tok, sizeof tok));
    bool dimension = false;
    for (const char *c = w; c < t->p - 3; c++) {
        if (c[0] == 'S' && c + 1 < t->p - 3 && c[1] == 'T') {
            r->h.st = true;
            c++;
        } else if (*c == 'C') {
            r->h.color = true;
        } else if (*c == 'N') {
            r->h.normal = true;
        } else if (*c == 'n') {
            dimension = true;
        } else {
            return fail(r, SRM_ERR_UNSUPPORTED,
                        "unsupported OFF variant '%s' (only [ST][C][N][n]OFF in 3D)",
                        srm_io_token_text(w, t->end, tok, sizeof tok));
        }
    }
    if (dimension) {
        int64_t dim;
        srm_text_skip_space(t, '#');
        srm_status st = srm_text_int(t, 0, "the dimension of an nOFF file", &dim, r->err);
        if (st != SRM_OK) return st;
        if (dim != 3) return fail(r, SRM_ERR_UNSUPPORTED, "unsupported OFF dimension %s (only 3)",
                                  srm_io_token_text(t->p - 1, t->end, tok, sizeof tok));
    }
    return SRM_OK;
}

static srm_status parse_counts(off_reader *r)
{
    srm_text *t = &r->t;
    srm_status st;
    srm_text_skip_space(t, '#');
    if ((st = srm_text_int(t, 0, "the vertex count", &r->h.vertices, r->err)) != SRM_OK) return st;
    srm_text_skip_space(t, '#');
    if ((st = srm_text_int(t, 0, "the face count", &r->h.faces, r->err)) != SRM_OK) return st;
    if (r->h.vertices < 0 || r->h.faces < 0)
        return fail(r, SRM_ERR_PARSE, "negative vertex or face count in the header");
    if (r->h.vertices >= (int64_t)SRM_NONE)
        return fail(r, SRM_ERR_UNSUPPORTED, "too many vertices (at most 2^32-2 are supported)");
    long header_line = t->line;
    /* the edge count is optional and ignored; it must be on the same line */
    srm_text_skip_line(t);
    /* Each vertex needs at least 3 one-character numbers and separators, each face at least
     * 4 such tokens: check before reserving anything. */
    uint64_t need = (uint64_t)r->h.vertices * 6 + (uint64_t)r->h.faces * 8;
    uint64_t have = (uint64_t)(t->end - t->p) + 1;
    if (need > have) {
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, header_line,
                                "header declares %lld vertices and %lld faces, which need at "
                                "least %llu bytes, but only %llu bytes follow its line (truncated "
                                "file, wrong header, or records not on lines of their own)",
                                (long long)r->h.vertices, (long long)r->h.faces,
                                (unsigned long long)need, (unsigned long long)(have - 1));
    }
    return SRM_OK;
}

static srm_status number(off_reader *r, const char *what, double *out)
{
    srm_text_skip_space(&r->t, '#');
    return srm_text_double(&r->t, 0, what, out, r->err);
}

/* COFF colour: 3 or 4 values on the rest of the line (before s t when STOFF). */
static srm_status parse_color(off_reader *r, size_t v)
{
    double c[6];
    bool fraction[6] = {false}; /* written with a '.' or exponent: a float colour in 0..1 */
    int n = 0;
    srm_text *t = &r->t;
    for (srm_text_skip_blank(t); !srm_text_at_eol(t, '#') && n < 6; srm_text_skip_blank(t)) {
        const char *w = t->p;
        srm_status st = srm_text_double(t, 0, "a colour value", &c[n], r->err);
        if (st != SRM_OK) return st;
        for (; w < t->p; w++)
            if (*w == '.' || *w == 'e' || *w == 'E') fraction[n] = true;
        n++;
    }
    int colors = n - (r->h.st ? 2 : 0);
    if (colors != 3 && colors != 4)
        return fail(r, SRM_ERR_PARSE, "a COFF vertex needs 3 or 4 colour values%s",
                    r->h.st ? " followed by 2 texture coordinates" : "");
    bool is_float = false;
    for (int k = 0; k < colors; k++) is_float = is_float || fraction[k];
    for (int k = 0; k < 3; k++)
        r->colors[3 * v + (size_t)k] = is_float ? srm_color_byte(c[k])
                                                : srm_color_byte(c[k] / 255.0);
    if (r->h.st) {
        r->texcoords[2 * v] = c[n - 2];
        r->texcoords[2 * v + 1] = c[n - 1];
    }
    return SRM_OK;
}

static srm_status parse_vertices(off_reader *r)
{
    srm_status st;
    for (size_t v = 0; v < (size_t)r->h.vertices; v++) {
        double x, y, z, ignored;
        if ((st = number(r, "a vertex coordinate", &x)) != SRM_OK ||
            (st = number(r, "a vertex coordinate", &y)) != SRM_OK ||
            (st = number(r, "a vertex coordinate", &z)) != SRM_OK)
            return st;
        if (r->h.normal)
            for (int k = 0; k < 3; k++)
                if ((st = number(r, "a vertex normal", &ignored)) != SRM_OK) return st;
        if (r->h.color) {
            if ((st = parse_color(r, v)) != SRM_OK) return st;
        } else if (r->h.st) {
            if ((st = number(r, "a texture coordinate", &r->texcoords[2 * v])) != SRM_OK ||
                (st = number(r, "a texture coordinate", &r->texcoords[2 * v + 1])) != SRM_OK)
                return st;
        }
        srm_builder_add_vertex(&r->b, x, y, z); /* reserved: cannot fail */
        srm_text_skip_line(&r->t);
    }
    return SRM_OK;
}

static srm_status parse_faces(off_reader *r)
{
    srm_text *t = &r->t;
    srm_status st;
    for (int64_t f = 0; f < r->h.faces; f++) {
        int64_t n, index;
        srm_text_skip_space(t, '#');
        if ((st = srm_text_int(t, 0, "a face's vertex count", &n, r->err)) != SRM_OK) return st;
        if (n < 3)
            return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                    "face %lld has %lld vertices; at least 3 are needed",
                                    (long long)f, (long long)n);
        if ((uint64_t)n > (uint64_t)(t->end - t->p) / 2 + 1)
            return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                    "face %lld declares %lld vertices but the file ends first "
                                    "(truncated data)",
                                    (long long)f, (long long)n);
        if (srm_builder_poly_reserve(&r->b, (size_t)n) != SRM_OK) return SRM_ERR_NOMEM;
        for (int64_t k = 0; k < n; k++) {
            srm_text_skip_space(t, '#');
            if ((st = srm_text_int(t, 0, "a vertex index", &index, r->err)) != SRM_OK) return st;
            if (index < 0 || index >= r->h.vertices)
                return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                        "vertex index %lld out of range (the file has %lld "
                                        "vertices, indices start at 0)",
                                        (long long)index, (long long)r->h.vertices);
            r->b.poly[k] = (uint32_t)index;
        }
        if (srm_builder_add_polygon(&r->b, r->b.poly, (size_t)n, r->report) != SRM_OK)
            return SRM_ERR_NOMEM;
        srm_text_skip_line(t); /* per-face colours */
    }
    return SRM_OK;
}

static srm_status parse(off_reader *r)
{
    srm_status st;
    if ((st = parse_keyword(r)) != SRM_OK || (st = parse_counts(r)) != SRM_OK) return st;
    size_t nv = (size_t)r->h.vertices;
    if (srm_builder_reserve(&r->b, nv, (size_t)r->h.faces) != SRM_OK) return SRM_ERR_NOMEM;
    if (r->h.st && !(r->texcoords = srm_calloc(nv ? nv : 1, 2 * sizeof(double))))
        return SRM_ERR_NOMEM;
    if (r->h.color && !(r->colors = srm_calloc(nv ? nv : 1, 3))) return SRM_ERR_NOMEM;
    if ((st = parse_vertices(r)) != SRM_OK || (st = parse_faces(r)) != SRM_OK) return st;
    /* more records than the header counts: a header written before the last faces were added
     * (reading on would only guess); the rest would be dropped without a word */
    srm_text_skip_space(&r->t, '#');
    if (r->t.p < r->t.end)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->t.name, r->t.line,
                                "data after the %lld faces the header declares (is its face count too low?)",
                                (long long)r->h.faces);
    return SRM_OK;
}

srm_status srm_read_off(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err)
{
    off_reader r;
    memset(&r, 0, sizeof r);
    srm_text_init(&r.t, data, size, name);
    if (size >= 3 && !memcmp(data, "\xEF\xBB\xBF", 3)) r.t.p += 3; /* a UTF-8 byte-order mark */
    r.report = report;
    r.err = err;
    srm_status st = parse(&r);
    if (st == SRM_OK) st = srm_builder_finish(&r.b, mesh);
    if (st != SRM_OK) {
        if (st == SRM_ERR_NOMEM)
            srm_io_fail_line(err, st, name, r.t.line, "out of memory reading the mesh");
        srm_builder_free(&r.b);
        srm_free(r.texcoords);
        srm_free(r.colors);
        return st;
    }
    mesh->texcoords = r.texcoords;
    mesh->colors = r.colors;
    report->has_texcoords = r.texcoords != NULL;
    report->has_colors = r.colors != NULL;
    return SRM_OK;
}

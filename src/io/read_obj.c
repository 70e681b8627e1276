/* Wavefront OBJ reader: "v x y z [w | r g b]", "vt u [v [w]]", "f" with corners v, v/vt,
 * v//vn or v/vt/vn, 1-based or negative (relative to the elements defined so far) indices,
 * polygons fan-triangulated. Normals, groups, materials, smoothing groups and free-form
 * statements are ignored. Texture coordinates become per-vertex texcoords only when every
 * corner of each used vertex refers to the same (u,v); otherwise (texture seams) they are
 * dropped and counted. Vertex colours are kept when every vertex has them. A line ending in
 * a backslash continues on the next line. */
#include "io.h"

#include <string.h>

typedef struct obj_reader {
    srm_text t;
    srm_builder b;
    double *vt; /* 2 per texture vertex */
    size_t vt_count, vt_cap;
    double *rgb; /* 3 per vertex, valid for the first rgb_count vertices if all had colours */
    size_t rgb_cap, colored;
    uint32_t *corner_vt; /* parallel to b.triangles once any corner has a vt (else NULL) */
    size_t corner_vt_cap;
    uint32_t *poly_vt; /* scratch: vt of each polygon corner */
    size_t poly_vt_cap;
    size_t statements;
    /* the largest positive index that was beyond the count at its place (checked at the end,
     * since some writers define vertices after the faces that use them) */
    int64_t forward_v, forward_vt;
    long forward_v_line, forward_vt_line;
    srm_read_report *report;
    srm_error *err;
} obj_reader;

/* Blanks within a statement, including backslash line continuations. */
static void skip_blank(srm_text *t)
{
    for (;;) {
        srm_text_skip_blank(t);
        if (t->p < t->end && *t->p == '\\') {
            const char *q = t->p + 1;
            if (q < t->end && *q == '\r') q++;
            if (q < t->end && *q == '\n') {
                t->p = q + 1;
                t->line++;
                continue;
            }
        }
        return;
    }
}

static bool at_eol(const srm_text *t)
{
    return srm_text_at_eol(t, '#');
}

static srm_status nomem(obj_reader *r)
{
    return srm_io_fail_line(r->err, SRM_ERR_NOMEM, r->t.name, r->t.line,
                            "out of memory reading the mesh");
}

static srm_status parse_vertex(obj_reader *r)
{
    srm_text *t = &r->t;
    double c[7];
    int n = 0;
    for (skip_blank(t); !at_eol(t) && n < 7; skip_blank(t)) {
        srm_status st = srm_text_double(t, 0, "a vertex coordinate", &c[n++], r->err);
        if (st != SRM_OK) return st;
    }
    if (n < 3)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                "vertex has %d coordinates; 3 are needed", n);
    size_t v = r->b.vertex_count;
    srm_status st = srm_builder_add_vertex(&r->b, c[0], c[1], c[2]);
    if (st == SRM_ERR_UNSUPPORTED)
        return srm_io_fail_line(r->err, st, t->name, t->line,
                                "too many vertices (at most 2^32-2 are supported)");
    if (st != SRM_OK) return nomem(r);
    if (n == 6 && r->colored == v) { /* "v x y z r g b" */
        void *p = r->rgb;
        if (srm_grow(&p, &r->rgb_cap, v + 1, 3 * sizeof(double)) != SRM_OK) return nomem(r);
        r->rgb = p;
        memcpy(r->rgb + 3 * v, c + 3, 3 * sizeof(double));
        r->colored++;
    }
    return SRM_OK;
}

static srm_status parse_texcoord(obj_reader *r)
{
    srm_text *t = &r->t;
    double c[3] = {0, 0, 0};
    int n = 0;
    for (skip_blank(t); !at_eol(t) && n < 3; skip_blank(t)) {
        srm_status st = srm_text_double(t, 0, "a texture coordinate", &c[n++], r->err);
        if (st != SRM_OK) return st;
    }
    if (n < 1)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                "texture vertex 'vt' without coordinates");
    void *p = r->vt;
    if (srm_grow(&p, &r->vt_cap, r->vt_count + 1, 2 * sizeof(double)) != SRM_OK) return nomem(r);
    r->vt = p;
    r->vt[2 * r->vt_count] = c[0];
    r->vt[2 * r->vt_count + 1] = c[1];
    r->vt_count++;
    return SRM_OK;
}

/* Resolves a 1-based or negative index against `count` elements defined so far. */
static srm_status resolve(obj_reader *r, int64_t index, size_t count, const char *kind,
                          int64_t *forward, long *forward_line, uint32_t *out)
{
    srm_text *t = &r->t;
    if (index == 0)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                "%s index 0 is invalid (OBJ indices start at 1; negative ones "
                                "count back from the last element)",
                                kind);
    if (index < 0) {
        if ((uint64_t)-index > count)
            return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                    "relative %s index %lld out of range (only %zu defined "
                                    "before this line)",
                                    kind, (long long)index, count);
        *out = (uint32_t)(count - (size_t)-index);
        return SRM_OK;
    }
    if (index >= (int64_t)SRM_NONE)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                "%s index %lld out of range", kind, (long long)index);
    if ((uint64_t)index > count && index > *forward) {
        *forward = index;
        *forward_line = t->line;
    }
    *out = (uint32_t)(index - 1);
    return SRM_OK;
}

/* One corner "v", "v/vt", "v//vn" or "v/vt/vn". */
static srm_status parse_corner(obj_reader *r, uint32_t *v, uint32_t *vt)
{
    srm_text *t = &r->t;
    int64_t index;
    srm_status st = srm_text_int(t, '/', "a vertex index", &index, r->err);
    if (st != SRM_OK) return st;
    if ((st = resolve(r, index, r->b.vertex_count, "vertex", &r->forward_v, &r->forward_v_line,
                      v)) != SRM_OK)
        return st;
    *vt = SRM_NONE;
    if (t->p < t->end && *t->p == '/') {
        t->p++;
        if (t->p < t->end && *t->p != '/') {
            if ((st = srm_text_int(t, '/', "a texture coordinate index", &index, r->err)) != SRM_OK)
                return st;
            if ((st = resolve(r, index, r->vt_count, "texture coordinate", &r->forward_vt,
                              &r->forward_vt_line, vt)) != SRM_OK)
                return st;
        }
        if (t->p < t->end && *t->p == '/') {
            t->p++;
            if ((st = srm_text_int(t, 0, "a normal index", &index, r->err)) != SRM_OK) return st;
        }
    }
    return SRM_OK;
}

/* Records the vt of each new triangle corner (fan order, as in srm_builder_add_polygon). */
static srm_status record_corner_vt(obj_reader *r, size_t first_face, size_t n, bool any_vt)
{
    if (!any_vt && !r->corner_vt) return SRM_OK;
    void *p = r->corner_vt;
    if (srm_grow(&p, &r->corner_vt_cap, 3 * r->b.face_count, sizeof(uint32_t)) != SRM_OK)
        return nomem(r);
    if (!r->corner_vt) /* faces before the first one with vt have none */
        for (size_t i = 0; i < 3 * first_face; i++) ((uint32_t *)p)[i] = SRM_NONE;
    r->corner_vt = p;
    uint32_t *c = r->corner_vt + 3 * first_face;
    for (size_t i = 1; i + 1 < n; i++, c += 3) {
        c[0] = r->poly_vt[0];
        c[1] = r->poly_vt[i];
        c[2] = r->poly_vt[i + 1];
    }
    return SRM_OK;
}

static srm_status parse_face(obj_reader *r)
{
    srm_text *t = &r->t;
    size_t n = 0;
    bool any_vt = false;
    for (skip_blank(t); !at_eol(t); skip_blank(t)) {
        if (srm_builder_poly_reserve(&r->b, n + 1) != SRM_OK) return nomem(r);
        void *p = r->poly_vt;
        if (srm_grow(&p, &r->poly_vt_cap, n + 1, sizeof(uint32_t)) != SRM_OK) return nomem(r);
        r->poly_vt = p;
        srm_status st = parse_corner(r, &r->b.poly[n], &r->poly_vt[n]);
        if (st != SRM_OK) return st;
        if (r->poly_vt[n] != SRM_NONE) any_vt = true;
        n++;
    }
    if (n < 3)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, t->name, t->line,
                                "face has %zu vertices; at least 3 are needed", n);
    size_t first = r->b.face_count;
    if (srm_builder_add_polygon(&r->b, r->b.poly, n, r->report) != SRM_OK) return nomem(r);
    return record_corner_vt(r, first, n, any_vt);
}

static bool keyword(const srm_text *t, const char *w, size_t len)
{
    return (size_t)(t->end - t->p) > len && memcmp(t->p, w, len) == 0 &&
           (srm_is_blank(t->p[len]) || t->p[len] == '\n' || t->p[len] == '\\');
}

static srm_status parse_statements(obj_reader *r)
{
    srm_text *t = &r->t;
    while (t->p < t->end) {
        srm_text_skip_blank(t);
        srm_status st = SRM_OK;
        if (keyword(t, "v", 1)) {
            t->p += 1;
            st = parse_vertex(r);
            r->statements++;
        } else if (keyword(t, "f", 1)) {
            t->p += 1;
            st = parse_face(r);
            r->statements++;
        } else if (keyword(t, "vt", 2)) {
            t->p += 2;
            st = parse_texcoord(r);
        }
        if (st != SRM_OK) return st;
        srm_text_skip_line(t); /* the rest: comments, ignored statements */
    }
    return SRM_OK;
}

static srm_status check_forward_references(obj_reader *r)
{
    if (r->forward_v > (int64_t)r->b.vertex_count)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->t.name, r->forward_v_line,
                                "vertex index %lld out of range (the file has %zu vertices)",
                                (long long)r->forward_v, r->b.vertex_count);
    if (r->forward_vt > (int64_t)r->vt_count)
        return srm_io_fail_line(r->err, SRM_ERR_PARSE, r->t.name, r->forward_vt_line,
                                "texture coordinate index %lld out of range (the file has %zu "
                                "texture vertices)",
                                (long long)r->forward_vt, r->vt_count);
    return SRM_OK;
}

/* Per-vertex texcoords when every corner of a vertex has the same (u,v); else NULL. */
static srm_status texcoords_per_vertex(obj_reader *r, double **out)
{
    *out = NULL;
    if (!r->corner_vt) return SRM_OK;
    size_t nv = r->b.vertex_count;
    uint32_t *of = srm_alloc_array(nv ? nv : 1, sizeof(uint32_t));
    if (!of) return SRM_ERR_NOMEM;
    for (size_t v = 0; v < nv; v++) of[v] = SRM_NONE;
    const uint32_t conflict = SRM_NONE - 1;
    size_t conflicts = 0;
    for (size_t c = 0; c < 3 * r->b.face_count; c++) {
        uint32_t v = r->b.triangles[c], vt = r->corner_vt[c];
        if (of[v] == conflict) continue;
        bool same = of[v] == SRM_NONE || (vt != SRM_NONE && of[v] != SRM_NONE &&
                                          r->vt[2 * of[v]] == r->vt[2 * vt] &&
                                          r->vt[2 * of[v] + 1] == r->vt[2 * vt + 1]);
        if (vt == SRM_NONE || !same) {
            of[v] = conflict;
            conflicts++;
        } else {
            of[v] = vt;
        }
    }
    r->report->texcoords_dropped = conflicts;
    if (conflicts == 0) {
        double *tc = srm_calloc(nv ? nv : 1, 2 * sizeof(double));
        if (!tc) {
            srm_free(of);
            return SRM_ERR_NOMEM;
        }
        for (size_t v = 0; v < nv; v++)
            if (of[v] != SRM_NONE) {
                tc[2 * v] = r->vt[2 * of[v]];
                tc[2 * v + 1] = r->vt[2 * of[v] + 1];
            }
        *out = tc;
    }
    srm_free(of);
    return SRM_OK;
}

static srm_status colors_per_vertex(obj_reader *r, uint8_t **out)
{
    *out = NULL;
    size_t nv = r->b.vertex_count;
    if (nv == 0 || r->colored != nv) return SRM_OK;
    uint8_t *c = srm_alloc_array(nv, 3);
    if (!c) return SRM_ERR_NOMEM;
    for (size_t i = 0; i < 3 * nv; i++) c[i] = srm_color_byte(r->rgb[i]);
    *out = c;
    return SRM_OK;
}

static void free_reader(obj_reader *r)
{
    srm_builder_free(&r->b);
    srm_free(r->vt);
    srm_free(r->rgb);
    srm_free(r->corner_vt);
    srm_free(r->poly_vt);
}

srm_status srm_read_obj(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err)
{
    obj_reader r;
    memset(&r, 0, sizeof r);
    srm_text_init(&r.t, data, size, name);
    if (size >= 3 && !memcmp(data, "\xEF\xBB\xBF", 3)) r.t.p += 3; /* a UTF-8 byte-order mark */
    r.report = report;
    r.err = err;
    srm_status st = parse_statements(&r);
    if (st == SRM_OK && r.statements == 0)
        st = srm_io_fail_line(err, SRM_ERR_PARSE, name, srm_text_error_line(&r.t),
                              "no vertex ('v') or face ('f') statements: not an OBJ mesh");
    if (st == SRM_OK) st = check_forward_references(&r);
    double *tc = NULL;
    uint8_t *colors = NULL;
    if (st == SRM_OK && (texcoords_per_vertex(&r, &tc) != SRM_OK ||
                         colors_per_vertex(&r, &colors) != SRM_OK))
        st = nomem(&r);
    if (st == SRM_OK) st = srm_builder_finish(&r.b, mesh);
    if (st != SRM_OK) {
        if (st == SRM_ERR_NOMEM) nomem(&r);
        srm_free(tc);
        srm_free(colors);
        free_reader(&r);
        return st;
    }
    mesh->texcoords = tc;
    mesh->colors = colors;
    report->has_texcoords = tc != NULL;
    report->has_colors = colors != NULL;
    free_reader(&r);
    return SRM_OK;
}

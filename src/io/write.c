/* Mesh writers: OBJ, OFF, PLY (binary little endian or ascii), binary STL. Every file goes
 * through srm_atomic_* (temporary file renamed into place), so a failure never leaves a partial
 * file. ASCII numbers use the fewest significant digits that read back to the same double
 * (so text round trips are exact); PLY stores positions as double. Optional texcoords and
 * colours are written when present. */
#include "io.h"

#include "core/atomic.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void srm_write_options_default(srm_write_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->ascii = 0;
}

int srm_format_double(char *buf, double v)
{
    int n = 0;
    for (int precision = 15; precision <= 17; precision++) {
        n = snprintf(buf, 32, "%.*g", precision, v);
        if (strtod(buf, NULL) == v) break;
    }
    return n;
}

/* Appends `count` doubles to out, each preceded by a space except the first when !lead;
 * returns the bytes written (at most 25 per number). */
static size_t put_numbers(char *out, const double *v, int count, bool lead)
{
    size_t n = 0;
    for (int k = 0; k < count; k++) {
        if (k || lead) out[n++] = ' ';
        n += (size_t)srm_format_double(out + n, v[k]);
    }
    return n;
}

/* Appends " a b c" (decimal); returns the bytes written. */
static size_t put_indices(char *out, const uint32_t t[3], unsigned long offset, bool twice)
{
    size_t n = 0;
    for (int k = 0; k < 3; k++) {
        char digits[12];
        int d = 0;
        unsigned long x = t[k] + offset;
        do digits[d++] = (char)('0' + x % 10); while ((x /= 10) > 0);
        for (int rep = 0; rep < (twice ? 2 : 1); rep++) {
            out[n++] = rep ? '/' : ' ';
            for (int j = d - 1; j >= 0; j--) out[n++] = digits[j];
        }
    }
    return n;
}

static size_t put_colour(char *out, const uint8_t *c)
{
    return (size_t)snprintf(out, 16, " %u %u %u", c[0], c[1], c[2]);
}

/* One text line of an element: line i of a mesh into out (at most LINE_BYTES), its length. */
typedef size_t (*line_writer)(const srm_mesh *m, size_t i, char *out);
#define LINE_BYTES 256

/* Writes lines 0..count-1: formatting (the shortest round-trip digits, the bulk of the time)
 * runs in parallel over chunks, the chunks go out in order. Each thread formats in the C
 * locale (uselocale is per thread). Without memory for the chunk buffers: one line at a time. */
static void put_lines(FILE *f, const srm_mesh *m, size_t count, line_writer fn)
{
    enum { CHUNK = 4096, MAX_CHUNKS = 16 };
    char *buf = count > CHUNK ? srm_alloc_array(MAX_CHUNKS, (size_t)CHUNK * LINE_BYTES) : NULL;
    size_t len[MAX_CHUNKS];
    if (!buf) {
        char line[LINE_BYTES];
        for (size_t i = 0; i < count; i++) fwrite(line, 1, fn(m, i, line), f);
        return;
    }
    for (size_t start = 0; start < count; start += (size_t)CHUNK * MAX_CHUNKS) {
        const size_t left = (count - start + CHUNK - 1) / CHUNK;
        const int chunks = left < MAX_CHUNKS ? (int)left : MAX_CHUNKS;
#pragma omp parallel
        {
            srm_c_locale loc;
            srm_c_locale_enter(&loc);
#pragma omp for schedule(static)
            for (int c = 0; c < chunks; c++) {
                char *out = buf + (size_t)c * CHUNK * LINE_BYTES;
                size_t n = 0, first = start + (size_t)c * CHUNK;
                size_t last = first + CHUNK < count ? first + CHUNK : count;
                for (size_t i = first; i < last; i++) n += fn(m, i, out + n);
                len[c] = n;
            }
            srm_c_locale_leave(&loc);
        }
        for (int c = 0; c < chunks; c++) fwrite(buf + (size_t)c * CHUNK * LINE_BYTES, 1, len[c], f);
    }
    srm_free(buf);
}

/* ---------------------------------------------------------------- OBJ */

static size_t obj_vertex(const srm_mesh *m, size_t i, char *out)
{
    size_t n = 0;
    out[n++] = 'v';
    n += put_numbers(out + n, m->positions + 3 * i, 3, true);
    if (m->colors) {
        double c[3];
        for (int k = 0; k < 3; k++) c[k] = m->colors[3 * i + (size_t)k] / 255.0;
        n += put_numbers(out + n, c, 3, true);
    }
    out[n++] = '\n';
    return n;
}

static size_t obj_texcoord(const srm_mesh *m, size_t i, char *out)
{
    size_t n = 0;
    out[n++] = 'v';
    out[n++] = 't';
    n += put_numbers(out + n, m->texcoords + 2 * i, 2, true);
    out[n++] = '\n';
    return n;
}

static size_t obj_face(const srm_mesh *m, size_t i, char *out)
{
    size_t n = 0;
    out[n++] = 'f';
    n += put_indices(out + n, m->triangles + 3 * i, 1, m->texcoords != NULL);
    out[n++] = '\n';
    return n;
}

static void write_obj(FILE *f, const srm_mesh *m)
{
    fprintf(f, "# srmesh %s: %zu vertices, %zu triangles\n", SRM_VERSION_STRING, m->vertex_count,
            m->face_count);
    put_lines(f, m, m->vertex_count, obj_vertex);
    if (m->texcoords) put_lines(f, m, m->vertex_count, obj_texcoord);
    put_lines(f, m, m->face_count, obj_face);
}

/* ---------------------------------------------------------------- OFF and ASCII PLY */

/* "3 a b c": the face line of OFF and of ASCII PLY */
static size_t indexed_face(const srm_mesh *m, size_t i, char *out)
{
    size_t n = 0;
    out[n++] = '3';
    n += put_indices(out + n, m->triangles + 3 * i, 0, false);
    out[n++] = '\n';
    return n;
}

static size_t off_vertex(const srm_mesh *m, size_t i, char *out)
{
    /* [ST][C]OFF: per vertex x y z [r g b a] [s t], the order of Geomview's format */
    size_t n = put_numbers(out, m->positions + 3 * i, 3, false);
    if (m->colors) {
        n += put_colour(out + n, m->colors + 3 * i);
        memcpy(out + n, " 255", 4);
        n += 4;
    }
    if (m->texcoords) n += put_numbers(out + n, m->texcoords + 2 * i, 2, true);
    out[n++] = '\n';
    return n;
}

static void write_off(FILE *f, const srm_mesh *m)
{
    fprintf(f, "%s%sOFF\n%zu %zu 0\n", m->texcoords ? "ST" : "", m->colors ? "C" : "",
            m->vertex_count, m->face_count);
    put_lines(f, m, m->vertex_count, off_vertex);
    put_lines(f, m, m->face_count, indexed_face);
}

static size_t ply_vertex(const srm_mesh *m, size_t i, char *out)
{
    size_t n = put_numbers(out, m->positions + 3 * i, 3, false);
    if (m->colors) n += put_colour(out + n, m->colors + 3 * i);
    if (m->texcoords) n += put_numbers(out + n, m->texcoords + 2 * i, 2, true);
    out[n++] = '\n';
    return n;
}

/* ---------------------------------------------------------------- PLY */

static void put_le(unsigned char *p, uint64_t v, int bytes)
{
    for (int k = 0; k < bytes; k++) p[k] = (unsigned char)(v >> (8 * k));
}

static void put_le_double(unsigned char *p, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    put_le(p, bits, 8);
}

static void write_ply(FILE *f, const srm_mesh *m, bool ascii)
{
    fprintf(f, "ply\nformat %s 1.0\ncomment written by srmesh %s\nelement vertex %zu\n"
               "property double x\nproperty double y\nproperty double z\n",
            ascii ? "ascii" : "binary_little_endian", SRM_VERSION_STRING, m->vertex_count);
    if (m->colors) fputs("property uchar red\nproperty uchar green\nproperty uchar blue\n", f);
    if (m->texcoords) fputs("property double s\nproperty double t\n", f);
    fprintf(f, "element face %zu\nproperty list uchar uint vertex_indices\nend_header\n",
            m->face_count);
    if (ascii) {
        put_lines(f, m, m->vertex_count, ply_vertex);
        put_lines(f, m, m->face_count, indexed_face);
        return;
    }
    for (size_t i = 0; i < m->vertex_count; i++) {
        const uint8_t *c = m->colors ? m->colors + 3 * i : NULL;
        unsigned char rec[8 * 5 + 3];
        size_t n = 0;
        for (int k = 0; k < 3; k++, n += 8) put_le_double(rec + n, m->positions[3 * i + (size_t)k]);
        if (c)
            for (int k = 0; k < 3; k++) rec[n++] = c[k];
        if (m->texcoords)
            for (int k = 0; k < 2; k++, n += 8)
                put_le_double(rec + n, m->texcoords[2 * i + (size_t)k]);
        fwrite(rec, 1, n, f);
    }
    for (size_t i = 0; i < m->face_count; i++) {
        const uint32_t *t = m->triangles + 3 * i;
        unsigned char rec[13] = {3};
        for (int k = 0; k < 3; k++) put_le(rec + 1 + 4 * k, t[k], 4);
        fwrite(rec, 1, sizeof rec, f);
    }
}

/* ---------------------------------------------------------------- STL */

static void put_le_float(unsigned char *p, double v)
{
    float fl = (float)v;
    uint32_t bits;
    memcpy(&bits, &fl, sizeof bits);
    put_le(p, bits, 4);
}

static void write_stl(FILE *f, const srm_mesh *m)
{
    unsigned char header[84];
    memset(header, ' ', 80);
    const char *title = "binary STL written by srmesh";
    memcpy(header, title, strlen(title));
    put_le(header + 80, m->face_count, 4);
    fwrite(header, 1, sizeof header, f);
    for (size_t i = 0; i < m->face_count; i++) {
        const double *p[3];
        for (int k = 0; k < 3; k++) p[k] = m->positions + 3 * m->triangles[3 * i + (size_t)k];
        double e1[3], e2[3], nrm[3];
        for (int k = 0; k < 3; k++) e1[k] = p[1][k] - p[0][k], e2[k] = p[2][k] - p[0][k];
        nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
        nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
        nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        unsigned char rec[50] = {0};
        for (int k = 0; k < 3; k++) put_le_float(rec + 4 * k, len > 0 ? nrm[k] / len : 0.0);
        for (int v = 0; v < 3; v++)
            for (int k = 0; k < 3; k++) put_le_float(rec + 12 + 12 * v + 4 * k, p[v][k]);
        fwrite(rec, 1, sizeof rec, f);
    }
}

/* ---------------------------------------------------------------- entry */

static srm_status check_mesh(const char *path, const srm_mesh *m, srm_format format,
                             srm_error *err)
{
    if (m->vertex_count >= SRM_NONE || (format == SRM_FORMAT_STL && m->face_count > UINT32_MAX))
        return srm_fail_at(err, SRM_ERR_INVALID, path, 0, -1,
                           "%s: the mesh is too large for the format", path);
    if ((m->vertex_count && !m->positions) || (m->face_count && !m->triangles))
        return srm_fail_at(err, SRM_ERR_INVALID, path, 0, -1, "%s: the mesh has no arrays", path);
    for (size_t i = 0; i < 3 * m->vertex_count; i++)
        if (!isfinite(m->positions[i]))
            return srm_fail_at(err, SRM_ERR_INVALID, path, 0, -1,
                               "%s: vertex %zu has a non-finite coordinate; not written", path,
                               i / 3);
    for (size_t i = 0; i < 3 * m->face_count; i++)
        if (m->triangles[i] >= m->vertex_count)
            return srm_fail_at(err, SRM_ERR_INVALID, path, 0, -1,
                               "%s: face %zu uses vertex %lu, but the mesh has %zu vertices; "
                               "not written",
                               path, i / 3, (unsigned long)m->triangles[i], m->vertex_count);
    return SRM_OK;
}

srm_status srm_write_mesh(const char *path, const srm_mesh *mesh, const srm_write_options *opt,
                          srm_error *err)
{
    srm_write_options defaults;
    if (!opt) {
        srm_write_options_default(&defaults);
        opt = &defaults;
    }
    if (!path || !*path) return srm_fail(err, SRM_ERR_INVALID, "no output file name given");
    srm_format format = srm_format_from_path(path);
    if (format == SRM_FORMAT_AUTO)
        return srm_fail_at(err, SRM_ERR_INVALID, path, 0, -1,
                           "%s: cannot tell the output format from the extension (use .obj, "
                           ".off, .ply or .stl)",
                           path);
    srm_status st = check_mesh(path, mesh, format, err);
    if (st != SRM_OK) return st;
    srm_atomic_file af;
    if ((st = srm_atomic_begin(&af, path, err)) != SRM_OK) return st;
    srm_c_locale loc;
    srm_c_locale_enter(&loc);
    switch (format) {
    case SRM_FORMAT_OBJ: write_obj(af.fp, mesh); break;
    case SRM_FORMAT_OFF: write_off(af.fp, mesh); break;
    case SRM_FORMAT_PLY: write_ply(af.fp, mesh, opt->ascii != 0); break;
    case SRM_FORMAT_STL: write_stl(af.fp, mesh); break;
    case SRM_FORMAT_AUTO: break;
    }
    srm_c_locale_leave(&loc);
    return srm_atomic_commit(&af, err);
}

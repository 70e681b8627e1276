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

/* Writes the significant digits d[0..count) (count >= 1, no trailing zeros), value
 * 0.d × 10^(exponent + 1), as printf's %.{precision}g would; returns the length. */
static int put_g(char *buf, bool negative, const char *d, int count, int exponent, int precision)
{
    int n = 0;
    if (negative) buf[n++] = '-';
    if (exponent < -4 || exponent >= precision) { /* d.ddd e±XX */
        buf[n++] = d[0];
        if (count > 1) buf[n++] = '.';
        for (int k = 1; k < count; k++) buf[n++] = d[k];
        return n + snprintf(buf + n, 8, "e%c%02d", exponent < 0 ? '-' : '+', abs(exponent));
    }
    if (exponent < 0) { /* 0.000ddd */
        buf[n++] = '0', buf[n++] = '.';
        for (int k = -1; k > exponent; k--) buf[n++] = '0';
        for (int k = 0; k < count; k++) buf[n++] = d[k];
        buf[n] = '\0';
        return n;
    }
    for (int k = 0; k <= exponent; k++) buf[n++] = k < count ? d[k] : '0';
    if (count > exponent + 1) buf[n++] = '.';
    for (int k = exponent + 1; k < count; k++) buf[n++] = d[k];
    buf[n] = '\0';
    return n;
}

/* The first `keep` of the 17 digits d, rounded up when up (a carry past the first digit
 * raises *exponent), into out without trailing zeros; returns how many are left. */
static int round_digits(const char *d, int keep, bool up, char *out, int *exponent)
{
    memcpy(out, d, (size_t)keep);
    for (int k = keep - 1; up && k >= 0; k--) {
        up = out[k] == '9';
        out[k] = up ? '0' : (char)(out[k] + 1);
    }
    if (up) { /* 99…9 became 00…0: the value is 10^(exponent + 1) */
        out[0] = '1';
        ++*exponent;
        return 1;
    }
    while (keep > 1 && out[keep - 1] == '0') keep--;
    return keep;
}

/* The keep digits of "%.{keep-1}e" text into out and its exponent; returns how many are left
 * without trailing zeros. */
static int exact_digits(double v, int keep, char *out, int *exponent)
{
    char text[40];
    snprintf(text, sizeof text, "%.*e", keep - 1, v);
    const char *t = text + (text[0] == '-');
    out[0] = t[0];
    memcpy(out + 1, t + 2, (size_t)keep - 1);
    *exponent = atoi(t + keep + 2);
    while (keep > 1 && out[keep - 1] == '0') keep--;
    return keep;
}

/* The shortest of 15, 16 or 17 significant digits that reads back to v (17 always do). The 17
 * digits come from one correctly rounded printf and 15 and 16 by rounding those, except at a
 * decimal tie (the dropped digits exactly 5 or 50: the 17 were rounded already), where printf
 * rounds again. One printf instead of three: formatting is the bulk of writing a large mesh. */
int srm_format_double(char *buf, double v)
{
    if (!isfinite(v) || v == 0) return snprintf(buf, 32, "%.17g", v);
    char digits[17], shorter[17];
    int exponent, significant = exact_digits(v, 17, digits, &exponent);
    const bool negative = v < 0;
    for (int keep = 15; keep <= 16; keep++) {
        const char *rest = digits + keep;
        int e = exponent, count;
        if (rest[0] == '5' && (keep == 16 || rest[1] == '0'))
            count = exact_digits(v, keep, shorter, &e);
        else
            count = round_digits(digits, keep, rest[0] >= '5', shorter, &e);
        int n = put_g(buf, negative, shorter, count, e, keep);
        const char *stop;
        double back;
        if (srm_parse_decimal(buf, buf + n, &stop, &back) == 0 && back == v) return n;
    }
    return put_g(buf, negative, digits, significant, exponent, 17);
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

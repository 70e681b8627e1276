/* Format dispatch for reading: extension and content sniffing, reading a whole file into a
 * NUL-terminated buffer, and the error/locale helpers every reader and writer uses. */
#include "io.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* ---- errors ---- */

static srm_status fail_with_prefix(srm_error *err, srm_status st, const char *name, long line,
                                   long long offset, const char *prefix, const char *fmt,
                                   va_list ap)
{
    if (!err) return st;
    char msg[sizeof err->message];
    vsnprintf(msg, sizeof msg, fmt, ap);
    return srm_fail_at(err, st, name, line, offset, "%s%s", prefix, msg);
}

srm_status srm_io_fail_line(srm_error *err, srm_status st, const char *name, long line,
                            const char *fmt, ...)
{
    char prefix[600];
    snprintf(prefix, sizeof prefix, "%s:%ld: ", name, line);
    va_list ap;
    va_start(ap, fmt);
    fail_with_prefix(err, st, name, line, -1, prefix, fmt, ap);
    va_end(ap);
    return st;
}

srm_status srm_io_fail_offset(srm_error *err, srm_status st, const char *name, long long offset,
                              const char *fmt, ...)
{
    char prefix[600];
    snprintf(prefix, sizeof prefix, "%s: byte %lld: ", name, offset);
    va_list ap;
    va_start(ap, fmt);
    fail_with_prefix(err, st, name, 0, offset, prefix, fmt, ap);
    va_end(ap);
    return st;
}

const char *srm_io_token_text(const char *p, const char *end, char *buf, size_t bufsize)
{
    size_t n = 0, shown = 0;
    for (; p < end && !srm_is_space(*p) && shown < 40 && n + 8 < bufsize; p++, shown++) {
        unsigned char c = (unsigned char)*p;
        if (c >= 0x20 && c < 0x7f && c != '\'')
            buf[n++] = (char)c;
        else
            n += (size_t)snprintf(buf + n, bufsize - n, "\\x%02x", c);
    }
    if (p < end && !srm_is_space(*p) && n + 4 < bufsize) {
        memcpy(buf + n, "...", 3);
        n += 3;
    }
    buf[n] = 0;
    return buf;
}

/* ---- locale ---- */

void srm_c_locale_enter(srm_c_locale *l)
{
    l->c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    l->saved = l->c ? uselocale(l->c) : (locale_t)0;
}

void srm_c_locale_leave(srm_c_locale *l)
{
    if (!l->c) return;
    uselocale(l->saved);
    freelocale(l->c);
    l->c = (locale_t)0;
}

/* ---- formats ---- */

static char lower(char c)
{
    return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c;
}

srm_format srm_format_from_path(const char *path)
{
    if (!path) return SRM_FORMAT_AUTO;
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash) || strlen(dot) != 4) return SRM_FORMAT_AUTO;
    char ext[4] = {lower(dot[1]), lower(dot[2]), lower(dot[3]), 0};
    if (!strcmp(ext, "obj")) return SRM_FORMAT_OBJ;
    if (!strcmp(ext, "off")) return SRM_FORMAT_OFF;
    if (!strcmp(ext, "ply")) return SRM_FORMAT_PLY;
    if (!strcmp(ext, "stl")) return SRM_FORMAT_STL;
    return SRM_FORMAT_AUTO;
}

const char *srm_format_name(srm_format format)
{
    switch (format) {
    case SRM_FORMAT_OBJ: return "obj";
    case SRM_FORMAT_OFF: return "off";
    case SRM_FORMAT_PLY: return "ply";
    case SRM_FORMAT_STL: return "stl";
    case SRM_FORMAT_AUTO: break;
    }
    return "auto";
}

static bool starts_with(const char *p, size_t size, const char *word)
{
    size_t n = strlen(word);
    return size >= n && memcmp(p, word, n) == 0;
}

/* [ST][C][N][4][n]OFF, followed by whitespace or the end. */
static bool is_off_keyword(const char *p, size_t size)
{
    size_t i = 0;
    while (i < size && i < 8 && p[i] && strchr("STCN4n", p[i])) i++;
    return starts_with(p + i, size - i, "OFF") &&
           (size == i + 3 || srm_is_space(p[i + 3]) || p[i + 3] == '#');
}

srm_format srm_format_sniff(const char *data, size_t size)
{
    if (size >= 84) {
        uint32_t n = (uint32_t)(unsigned char)data[80] | (uint32_t)(unsigned char)data[81] << 8 |
                     (uint32_t)(unsigned char)data[82] << 16 |
                     (uint32_t)(unsigned char)data[83] << 24;
        if ((uint64_t)n * 50 + 84 == size) return SRM_FORMAT_STL;
    }
    if (starts_with(data, size, "ply") && size > 3 && (data[3] == '\n' || data[3] == '\r'))
        return SRM_FORMAT_PLY;
    size_t i = 0;
    while (i < size && srm_is_space(data[i])) i++;
    const char *p = data + i;
    size_t rest = size - i;
    if (is_off_keyword(p, rest)) return SRM_FORMAT_OFF;
    if (starts_with(p, rest, "solid") && (rest == 5 || srm_is_space(p[5]))) return SRM_FORMAT_STL;
    static const char *const obj_words[] = {"v ", "v\t", "f ", "vt ", "vn ", "o ", "g ",
                                            "mtllib ", "usemtl ", "s ", "#"};
    for (size_t k = 0; k < sizeof obj_words / sizeof obj_words[0]; k++)
        if (starts_with(p, rest, obj_words[k])) return SRM_FORMAT_OBJ;
    return SRM_FORMAT_AUTO;
}

/* ---- reading ---- */

static bool only_whitespace(const char *data, size_t size)
{
    for (size_t i = 0; i < size; i++)
        if (!srm_is_space(data[i])) return false;
    return true;
}

/* Parses a NUL-terminated buffer (buf[size] == 0). */
static srm_status read_buffer(const char *buf, size_t size, srm_format format, const char *name,
                              srm_mesh *mesh, srm_read_report *report, srm_error *err)
{
    srm_read_report local;
    if (!report) report = &local;
    memset(report, 0, sizeof *report);
    report->bytes = size;
    if (only_whitespace(buf, size))
        return srm_fail_at(err, SRM_ERR_PARSE, name, 0, 0, "%s: empty file", name);
    if (format == SRM_FORMAT_AUTO) format = srm_format_sniff(buf, size);
    report->format = format;
    srm_c_locale loc;
    srm_c_locale_enter(&loc);
    srm_status st;
    switch (format) {
    case SRM_FORMAT_OBJ: st = srm_read_obj(buf, size, name, mesh, report, err); break;
    case SRM_FORMAT_OFF: st = srm_read_off(buf, size, name, mesh, report, err); break;
    case SRM_FORMAT_PLY: st = srm_read_ply(buf, size, name, mesh, report, err); break;
    case SRM_FORMAT_STL: st = srm_read_stl(buf, size, name, mesh, report, err); break;
    default:
        st = srm_fail_at(err, SRM_ERR_UNSUPPORTED, name, 0, -1,
                         "%s: unknown mesh format (neither the extension nor the content says "
                         "OBJ, OFF, PLY or STL)",
                         name);
    }
    srm_c_locale_leave(&loc);
    return st;
}

srm_status srm_read_mesh_memory(const void *data, size_t size, srm_format format, const char *name,
                                srm_mesh *mesh, srm_read_report *report, srm_error *err)
{
    memset(mesh, 0, sizeof *mesh);
    if (!name) name = "<memory>";
    if (size == SIZE_MAX)
        return srm_fail_at(err, SRM_ERR_NOMEM, name, 0, -1, "%s: input too large", name);
    char *buf = srm_alloc(size + 1);
    if (!buf)
        return srm_fail_at(err, SRM_ERR_NOMEM, name, 0, -1,
                           "%s: out of memory copying %zu bytes", name, size);
    if (size) memcpy(buf, data, size);
    buf[size] = 0;
    srm_status st = read_buffer(buf, size, format, name, mesh, report, err);
    srm_free(buf);
    return st;
}

/* Reads a regular file whole into a NUL-terminated buffer. */
static srm_status slurp(const char *path, char **out, size_t *out_size, srm_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1, "%s: cannot open: %s", path,
                           strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1, "%s: not a regular file", path);
    }
    if (st.st_size < 0 || (uint64_t)st.st_size >= SIZE_MAX) {
        fclose(f);
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1, "%s: file too large", path);
    }
    size_t size = (size_t)st.st_size;
    char *buf = srm_alloc(size + 1);
    if (!buf) {
        fclose(f);
        return srm_fail_at(err, SRM_ERR_NOMEM, path, 0, -1,
                           "%s: out of memory reading %zu bytes", path, size);
    }
    size_t got = size ? fread(buf, 1, size, f) : 0;
    int bad = ferror(f);
    fclose(f);
    if (got != size || bad) {
        srm_free(buf);
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1,
                           "%s: read error (got %zu of %zu bytes)", path, got, size);
    }
    buf[size] = 0;
    *out = buf;
    *out_size = size;
    return SRM_OK;
}

srm_status srm_read_mesh(const char *path, srm_mesh *mesh, srm_read_report *report,
                         srm_error *err)
{
    memset(mesh, 0, sizeof *mesh);
    if (report) memset(report, 0, sizeof *report);
    if (!path || !*path) return srm_fail(err, SRM_ERR_INVALID, "no input file name given");
    char *buf = NULL;
    size_t size = 0;
    srm_status st = slurp(path, &buf, &size, err);
    if (st != SRM_OK) return st;
    st = read_buffer(buf, size, srm_format_from_path(path), path, mesh, report, err);
    srm_free(buf);
    return st;
}

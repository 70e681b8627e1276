/* Messages, number parsing and JSON string output shared by the subcommands. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "srmesh %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

void cli_report(const char *cmd, srm_status st, const srm_error *err)
{
    if (err && err->message[0])
        cli_error(cmd, "%s", err->message);
    else
        cli_error(cmd, "%s", srm_status_str(st));
}

void cli_report_file(const char *cmd, const char *path, srm_status st, const srm_error *err)
{
    const char *what = err && err->message[0] ? err->message : srm_status_str(st);
    const size_t n = strlen(path); /* the readers' messages start with "PATH: " or "PATH:LINE: " */
    if (!strncmp(what, path, n) && what[n] == ':')
        cli_error(cmd, "%s", what);
    else
        cli_error(cmd, "%s: %s", path, what);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "srmesh %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(see 'srmesh %s --help')\n", cmd);
    return EXIT_USAGE;
}

bool cli_parse_long(const char *text, long min, long max, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (errno || end == text || *end || v < min || v > max) return false;
    *out = v;
    return true;
}

bool cli_parse_double(const char *text, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    /* ERANGE on underflow (1e-320, a denormal or 0) still gives the nearest value: accepted */
    if ((errno && !(errno == ERANGE && fabs(v) < 1.0)) || end == text || *end || !isfinite(v)) return false;
    *out = v;
    return true;
}

void cli_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20)
            fprintf(f, "\\u%04x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

bool cli_stderr_is_tty(void)
{
    return isatty(STDERR_FILENO) != 0;
}

/* HSV (h in [0,1)) to RGB bytes. */
static void hsv(double h, double s, double v, uint8_t *rgb)
{
    double i = floor(h * 6), f = h * 6 - i, p = v * (1 - s), q = v * (1 - f * s),
           t = v * (1 - (1 - f) * s);
    double c[3];
    switch ((int)i % 6) {
    case 0:
        c[0] = v, c[1] = t, c[2] = p;
        break;
    case 1:
        c[0] = q, c[1] = v, c[2] = p;
        break;
    case 2:
        c[0] = p, c[1] = v, c[2] = t;
        break;
    case 3:
        c[0] = p, c[1] = q, c[2] = v;
        break;
    case 4:
        c[0] = t, c[1] = p, c[2] = v;
        break;
    default:
        c[0] = v, c[1] = p, c[2] = q;
        break;
    }
    for (int k = 0; k < 3; k++)
        rgb[k] = (uint8_t)lround(255 * c[k]);
}

/* Tile colours: a greedy colouring of the base mesh's vertex graph with a palette of 24
 * well-separated colours (neighbouring tiles never share one while the palette lasts), in tile
 * order, so the result is deterministic. */
static uint8_t *tile_colours(const srm_mesh *base)
{
    enum { PALETTE = 24 };
    uint8_t palette[PALETTE][3];
    for (int k = 0; k < PALETTE; k++)
        hsv(fmod(k * 0.618033988749895, 1.0), k % 3 == 2 ? 0.45 : 0.8, k % 2 ? 0.75 : 0.95,
            palette[k]);
    size_t n = base->vertex_count;
    uint8_t *rgb = malloc(3 * n + 3);
    int *colour = malloc((n + 1) * sizeof *colour);
    if (!rgb || !colour) {
        free(rgb);
        free(colour);
        return NULL;
    }
    for (size_t b = 0; b < n; b++)
        colour[b] = -1;
    for (size_t b = 0; b < n; b++) {
        unsigned long long used = 0;
        for (size_t f = 0; f < base->face_count; f++) {
            const uint32_t *t = base->triangles + 3 * f;
            if (t[0] != b && t[1] != b && t[2] != b) continue;
            for (int k = 0; k < 3; k++)
                if (t[k] != b && colour[t[k]] >= 0) used |= 1ull << colour[t[k]];
        }
        int c = 0;
        while (c < PALETTE && (used >> c & 1))
            c++;
        colour[b] = c < PALETTE ? c : (int)(b % PALETTE);
        memcpy(rgb + 3 * b, palette[colour[b]], 3);
    }
    free(colour);
    return rgb;
}

srm_status cli_write_tiles(const char *path, const srm_mesh *mesh, const srm_mesh *base,
                           const uint32_t *label, srm_error *err)
{
    uint8_t *rgb = tile_colours(base);
    uint8_t *colors = malloc(3 * mesh->vertex_count + 3);
    if (!rgb || !colors) {
        free(rgb);
        free(colors);
        return SRM_ERR_NOMEM;
    }
    for (size_t v = 0; v < mesh->vertex_count; v++) {
        static const uint8_t grey[3] = {128, 128, 128};
        memcpy(colors + 3 * v, label[v] < base->vertex_count ? rgb + 3 * (size_t)label[v] : grey,
               3);
    }
    free(rgb);
    srm_mesh m = *mesh; /* the input's own colours and texcoords are not written */
    m.colors = colors;
    m.texcoords = NULL;
    srm_status st = srm_write_mesh(path, &m, NULL, err);
    free(colors);
    return st;
}

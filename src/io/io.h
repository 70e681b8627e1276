/* Internal pieces shared by the mesh readers and writers: a text cursor with line tracking and
 * exact number parsing, error messages that name file and line/offset, a growable mesh builder
 * with fan triangulation, and the per-format entry points. Not installed. */
#ifndef SRM_IO_H
#define SRM_IO_H

#include <locale.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/core.h"

/* ---- per-format readers. `data[size]` must be a readable NUL byte (text parsers rely on a
 * terminator after the last token); `name` appears in messages. The report is zeroed by the
 * caller. On failure nothing is left allocated and `mesh` is untouched. ---- */
srm_status srm_read_obj(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err);
srm_status srm_read_off(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err);
srm_status srm_read_ply(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err);
srm_status srm_read_stl(const char *data, size_t size, const char *name, srm_mesh *mesh,
                        srm_read_report *report, srm_error *err);

/* Guess the format from the first bytes (AUTO when nothing matches). */
srm_format srm_format_sniff(const char *data, size_t size);

/* ---- locale: number parsing and printing must use '.' whatever the host application set ---- */
typedef struct srm_c_locale {
    locale_t c, saved;
} srm_c_locale;
void srm_c_locale_enter(srm_c_locale *l);
void srm_c_locale_leave(srm_c_locale *l);

/* ---- errors ---- */
/* "NAME:LINE: message", recorded with the line. */
srm_status srm_io_fail_line(srm_error *err, srm_status st, const char *name, long line,
                            const char *fmt, ...) SRM_PRINTF(5, 6);
/* "NAME: byte OFFSET: message", recorded with the offset. */
srm_status srm_io_fail_offset(srm_error *err, srm_status st, const char *name, long long offset,
                              const char *fmt, ...) SRM_PRINTF(5, 6);
/* Copies at most 40 characters of the token at p (up to whitespace) into buf, escaping
 * non-printable bytes, for quoting in messages. Returns buf. */
const char *srm_io_token_text(const char *p, const char *end, char *buf, size_t bufsize);

/* ---- text cursor ---- */
typedef struct srm_text {
    const char *p;     /* current position */
    const char *begin; /* start of the buffer (for offsets) */
    const char *end;   /* one past the last byte; *end is a NUL */
    const char *name;  /* file name for messages */
    long line;         /* 1-based line of p */
} srm_text;

void srm_text_init(srm_text *t, const char *data, size_t size, const char *name);

static inline bool srm_is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}
static inline bool srm_is_space(char c)
{
    return srm_is_blank(c) || c == '\n';
}
/* Skips blanks within the line. */
static inline void srm_text_skip_blank(srm_text *t)
{
    while (t->p < t->end && srm_is_blank(*t->p)) t->p++;
}
/* Skips blanks and newlines (counting lines) and, when `comment` is nonzero, comments that run
 * from that character to the end of the line. */
void srm_text_skip_space(srm_text *t, char comment);
/* Moves past the next newline (or to the end). */
void srm_text_skip_line(srm_text *t);
/* True at the end of the buffer or of the line (newline or a `comment` character). */
static inline bool srm_text_at_eol(const srm_text *t, char comment)
{
    return t->p >= t->end || *t->p == '\n' || (comment && *t->p == comment);
}
/* The line to name for an error at p: at the end of a file that ends with a newline, the last
 * line rather than the empty one after it. */
static inline long srm_text_error_line(const srm_text *t)
{
    return t->line - (t->p >= t->end && t->p > t->begin && t->p[-1] == '\n' && t->line > 1);
}
/* True when the word at p equals `word` (case-insensitively) followed by whitespace or end. */
bool srm_text_word_is(const srm_text *t, const char *word);
/* Advances over a token (up to whitespace). */
void srm_text_skip_token(srm_text *t);

/* Parses a decimal floating-point number at p (no leading whitespace) ending before whitespace
 * or `stop` (0 for none). Correctly rounded (fast exact path, strtod for the hard cases).
 * Errors: "non-numeric token 'x' where WHAT was expected" and non-finite values
 * ("... is not a finite number"); `what` names the expected value, e.g. "a vertex coordinate". */
srm_status srm_text_double(srm_text *t, char stop, const char *what, double *out, srm_error *err);
/* Parses a decimal integer (optional sign) the same way; values beyond ±2^62 are an error. */
srm_status srm_text_int(srm_text *t, char stop, const char *what, int64_t *out, srm_error *err);

/* The raw number parser behind srm_text_double: returns 0 and sets *stop past the number, or -1
 * when there is no decimal number at p. *out may be ±inf on overflow. p..end must be followed
 * by a NUL or a non-number character (strtod is used for hard cases). */
int srm_parse_decimal(const char *p, const char *end, const char **stop, double *out);

/* ---- mesh builder ---- */
typedef struct srm_builder {
    double *positions; /* 3 per vertex */
    size_t vertex_count, vertex_cap;
    uint32_t *triangles; /* 3 per face */
    size_t face_count, face_cap;
    uint32_t *poly; /* scratch for one polygon's corners */
    size_t poly_cap;
} srm_builder;

/* Reserves room for the given counts (exact when known from a header). */
srm_status srm_builder_reserve(srm_builder *b, size_t vertices, size_t faces);
srm_status srm_builder_add_vertex(srm_builder *b, double x, double y, double z);
/* Makes b->poly hold at least n entries. */
srm_status srm_builder_poly_reserve(srm_builder *b, size_t n);
/* Appends the fan triangulation of the polygon idx[0..n) (n >= 3); counts polygons. */
srm_status srm_builder_add_polygon(srm_builder *b, const uint32_t *idx, size_t n,
                                   srm_read_report *report);
/* Moves the arrays into mesh (shrunk to size) and frees the builder. */
srm_status srm_builder_finish(srm_builder *b, srm_mesh *mesh);
void srm_builder_free(srm_builder *b);

/* Growable array helper: makes *ptr hold at least `need` elements of `size` bytes, growing
 * geometrically. */
srm_status srm_grow(void **ptr, size_t *cap, size_t need, size_t size);

/* Float colour channel in [0,1] to a byte (rounded, clamped). */
uint8_t srm_color_byte(double c);

/* ---- writers (write.c) ---- */
/* Formats v with the fewest significant digits (up to 17) that read back to exactly v. Returns
 * the length. buf needs 32 bytes. */
int srm_format_double(char *buf, double v);

#endif

/* Text cursor for the ASCII readers: whitespace and comment skipping with line counting, and
 * correctly rounded decimal number parsing. The fast path is Clinger's: a mantissa of at most
 * 2^53 (every 15-digit one, most 16-digit ones) and a power of ten of magnitude at most 22 are
 * both exact doubles, so one multiplication or division rounds correctly. Everything else goes
 * to strtod (the buffer is NUL-terminated and the token was validated first, so strtod parses
 * exactly that token). */
#include "io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double exact_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

void srm_text_init(srm_text *t, const char *data, size_t size, const char *name)
{
    t->begin = data;
    t->p = data;
    t->end = data + size;
    t->name = name;
    t->line = 1;
}

void srm_text_skip_space(srm_text *t, char comment)
{
    const char *p = t->p, *end = t->end;
    while (p < end) {
        char c = *p;
        if (c == '\n') {
            t->line++;
            p++;
        } else if (srm_is_blank(c)) {
            p++;
        } else if (comment && c == comment) {
            while (p < end && *p != '\n') p++;
        } else {
            break;
        }
    }
    t->p = p;
}

void srm_text_skip_line(srm_text *t)
{
    const char *nl = memchr(t->p, '\n', (size_t)(t->end - t->p));
    if (nl) {
        t->p = nl + 1;
        t->line++;
    } else {
        t->p = t->end;
    }
}

void srm_text_skip_token(srm_text *t)
{
    while (t->p < t->end && !srm_is_space(*t->p)) t->p++;
}

static char lower(char c)
{
    return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c;
}

bool srm_text_word_is(const srm_text *t, const char *word)
{
    const char *p = t->p;
    for (; *word; word++, p++)
        if (p >= t->end || lower(*p) != *word) return false;
    return p >= t->end || srm_is_space(*p);
}

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

int srm_parse_decimal(const char *p, const char *end, const char **stop, double *out)
{
    const char *start = p;
    bool negative = false;
    if (p < end && (*p == '+' || *p == '-')) negative = *p++ == '-';
    uint64_t mantissa = 0;
    int significant = 0; /* digits in mantissa, leading zeros excluded */
    int dropped = 0;     /* significant digits beyond 19 (the value needs strtod) */
    long exponent = 0;   /* value = mantissa * 10^exponent */
    int digits = 0;
    for (; p < end && is_digit(*p); p++, digits++) {
        if (significant < 19) {
            mantissa = mantissa * 10 + (uint64_t)(*p - '0');
            if (mantissa) significant++;
        } else {
            dropped++;
            exponent++;
        }
    }
    if (p < end && *p == '.') {
        p++;
        for (; p < end && is_digit(*p); p++, digits++) {
            if (significant < 19) {
                mantissa = mantissa * 10 + (uint64_t)(*p - '0');
                if (mantissa) significant++;
                exponent--;
            } else {
                dropped++;
            }
        }
    }
    if (digits == 0) return -1;
    if (p < end && (*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        bool eneg = false;
        if (q < end && (*q == '+' || *q == '-')) eneg = *q++ == '-';
        if (q < end && is_digit(*q)) {
            long e = 0;
            for (; q < end && is_digit(*q); q++)
                if (e < 100000) e = e * 10 + (*q - '0');
            exponent += eneg ? -e : e;
            p = q;
        }
    }
    *stop = p;
    if (mantissa == 0 && dropped == 0) {
        *out = negative ? -0.0 : 0.0;
        return 0;
    }
    /* Clinger's fast path: an exact mantissa (at most 2^53) times or over an exact power of ten
     * (at most 10^22) is one correctly rounded operation */
    if (dropped == 0 && mantissa <= (UINT64_C(1) << 53) && exponent >= -22 && exponent <= 22) {
        double v = (double)mantissa;
        v = exponent >= 0 ? v * exact_pow10[exponent] : v / exact_pow10[-exponent];
        *out = negative ? -v : v;
        return 0;
    }
    char *strtod_end;
    *out = strtod(start, &strtod_end);
    if (strtod_end != p) return -1; /* cannot happen for a validated token; stay safe */
    return 0;
}

static bool ends_token(const srm_text *t, const char *p, char stop)
{
    return p >= t->end || srm_is_space(*p) || (stop && *p == stop);
}

static srm_status not_a_number(srm_text *t, const char *what, srm_error *err)
{
    char tok[64];
    if (t->p >= t->end) /* name the last line, not the empty one after the final newline */
        return srm_io_fail_line(err, SRM_ERR_PARSE, t->name, srm_text_error_line(t),
                                "unexpected end of file where %s was expected (truncated data)",
                                what);
    return srm_io_fail_line(err, SRM_ERR_PARSE, t->name, t->line,
                            "non-numeric token '%s' where %s was expected",
                            srm_io_token_text(t->p, t->end, tok, sizeof tok), what);
}

/* Words that strtod would take for non-finite values: reported as such, not as garbage. */
static bool is_nonfinite_word(const srm_text *t)
{
    const char *p = t->p;
    if (p < t->end && (*p == '+' || *p == '-')) p++;
    srm_text probe = *t;
    probe.p = p;
    return srm_text_word_is(&probe, "nan") || srm_text_word_is(&probe, "inf") ||
           srm_text_word_is(&probe, "infinity") ||
           srm_text_word_is(&probe, "1.#inf") || srm_text_word_is(&probe, "1.#qnan") ||
           srm_text_word_is(&probe, "1.#ind");
}

srm_status srm_text_double(srm_text *t, char stop, const char *what, double *out, srm_error *err)
{
    const char *q;
    double v;
    if (srm_parse_decimal(t->p, t->end, &q, &v) != 0 || !ends_token(t, q, stop)) {
        if (is_nonfinite_word(t)) {
            char tok[64];
            return srm_io_fail_line(err, SRM_ERR_PARSE, t->name, t->line,
                                    "%s '%s' is not a finite number (NaN/Inf)", what,
                                    srm_io_token_text(t->p, t->end, tok, sizeof tok));
        }
        return not_a_number(t, what, err);
    }
    if (!isfinite(v)) {
        char tok[64];
        return srm_io_fail_line(err, SRM_ERR_PARSE, t->name, t->line,
                                "%s '%s' is not a finite number (NaN/Inf or overflow)", what,
                                srm_io_token_text(t->p, t->end, tok, sizeof tok));
    }
    t->p = q;
    *out = v;
    return SRM_OK;
}

srm_status srm_text_int(srm_text *t, char stop, const char *what, int64_t *out, srm_error *err)
{
    const char *p = t->p;
    bool negative = false;
    if (p < t->end && (*p == '+' || *p == '-')) negative = *p++ == '-';
    const char *digits = p;
    int64_t v = 0;
    bool huge = false;
    for (; p < t->end && is_digit(*p); p++) {
        if (v > ((int64_t)1 << 62) / 10)
            huge = true;
        else
            v = v * 10 + (*p - '0');
    }
    if (p == digits || !ends_token(t, p, stop)) return not_a_number(t, what, err);
    if (huge) {
        char tok[64];
        return srm_io_fail_line(err, SRM_ERR_PARSE, t->name, t->line, "%s '%s' is too large",
                                what, srm_io_token_text(t->p, t->end, tok, sizeof tok));
    }
    t->p = p;
    *out = negative ? -v : v;
    return SRM_OK;
}

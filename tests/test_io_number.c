/* The readers' decimal parser must be correctly rounded: it is compared bit for bit with the C
 * library's strtod (correctly rounded in glibc) on random and on known-hard inputs. The writers'
 * shortest formatting must read back exactly for random bit patterns and give printf's text. */
#include "testutil.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

#include "io/io.h"

static uint64_t rng_state = 0x243f6a8885a308d3ULL;
static uint64_t next_random(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

static void check_same_as_strtod(const char *s)
{
    const char *stop;
    double mine;
    size_t n = strlen(s);
    if (srm_parse_decimal(s, s + n, &stop, &mine) != 0) fail_msg("'%s' rejected", s);
    char *end;
    double ref = strtod(s, &end);
    if (stop != end) fail_msg("'%s': stopped after %td chars, strtod after %td", s, stop - s, end - s);
    if (memcmp(&mine, &ref, sizeof mine) != 0)
        fail_msg("'%s': %.17g (parser) != %.17g (strtod)", s, mine, ref);
}

static void hard_cases(void **state)
{
    (void)state;
    static const char *const cases[] = {
        "0", "-0", "+0", "0.0", "00000.00000", "1", "-1", ".5", "5.", "0.1", "0.2", "0.3",
        "1e23", "8.98846567431158e307", "1.7976931348623157e308", "1.7976931348623158e308",
        "2.2250738585072011e-308", "2.2250738585072012e-308", "4.9406564584124654e-324",
        "2.4703282292062327e-324", "2.4703282292062328e-324", "1e-400", "9007199254740993",
        "9007199254740992.9999999999999999999", "123456789012345678901234567890",
        "0.000000000000000000000000000000000000001234", "3.14159265358979323846264338327950288",
        "1.00000000000000011102230246251565404236316680908203125",
        "1.00000000000000011102230246251565404236316680908203124",
        "1.00000000000000011102230246251565404236316680908203126", "7.038531e-26",
        "1448997445238699", "1e22", "1e-22", "123456789012345e22", "1E5", "1e+5", "1e-5",
        "-0.0000001", "0.08156099999999999", "48.399078000000003", "4.7425100000000002",
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) check_same_as_strtod(cases[i]);
}

static void random_decimals(void **state)
{
    (void)state;
    char s[96];
    for (int i = 0; i < 200000; i++) {
        uint64_t r = next_random();
        int digits = 1 + (int)(r % 25);
        int point = (int)((r >> 8) % (uint64_t)(digits + 1));
        int exponent = (int)((r >> 16) % 700) - 350;
        bool use_exp = (r >> 32) & 1;
        size_t n = 0;
        if ((r >> 33) & 1) s[n++] = '-';
        for (int d = 0; d < digits; d++) {
            if (d == point && d > 0) s[n++] = '.';
            s[n++] = (char)('0' + next_random() % 10);
        }
        if (use_exp) n += (size_t)snprintf(s + n, sizeof s - n, "e%d", exponent);
        s[n] = 0;
        check_same_as_strtod(s);
    }
}

/* Sixteen and seventeen digits with small exponents: the fast path takes mantissas up to 2^53
 * (9007199254740992), strtod the rest; both must agree with strtod on either side. */
static void sixteen_digit_mantissas(void **state)
{
    (void)state;
    char s[64];
    for (int i = 0; i < 200000; i++) {
        uint64_t r = next_random();
        uint64_t mantissa = (i % 2 ? UINT64_C(9007199254740992) - 50000 + r % 100000
                                   : UINT64_C(1000000000000000) + r % UINT64_C(9000000000000000));
        int exponent = (int)((r >> 54) % 49) - 24;
        snprintf(s, sizeof s, "%llue%d", (unsigned long long)mantissa, exponent);
        check_same_as_strtod(s);
    }
}

static void rejects_non_numbers(void **state)
{
    (void)state;
    static const char *const bad[] = {"", "-", "+", ".", "e5", "-.e1", "nan", "inf", "x1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const char *stop;
        double v;
        if (srm_parse_decimal(bad[i], bad[i] + strlen(bad[i]), &stop, &v) == 0)
            fail_msg("'%s' accepted", bad[i]);
    }
    /* the number stops before what cannot belong to it */
    const char *s = "1.5e+x", *stop;
    double v;
    assert_int_equal(srm_parse_decimal(s, s + strlen(s), &stop, &v), 0);
    assert_true(v == 1.5);
    assert_int_equal(stop - s, 3);
    s = "12/7";
    assert_int_equal(srm_parse_decimal(s, s + 4, &stop, &v), 0);
    assert_int_equal(stop - s, 2);
}

static void shortest_formatting_round_trips(void **state)
{
    (void)state;
    char buf[32];
    for (int i = 0; i < 100000; i++) {
        uint64_t bits = next_random();
        double v;
        memcpy(&v, &bits, sizeof v);
        if (!isfinite(v)) continue;
        int n = srm_format_double(buf, v);
        assert_true(n > 0 && n < 32);
        double back = strtod(buf, NULL);
        if (memcmp(&back, &v, sizeof v) != 0) fail_msg("%.17g written as %s", v, buf);
    }
    srm_format_double(buf, 0.1);
    assert_string_equal(buf, "0.1");
    srm_format_double(buf, 1e-5);
    assert_string_equal(buf, "1e-05");
    srm_format_double(buf, 1e16);
    assert_string_equal(buf, "1e+16");
    srm_format_double(buf, 0.0001);
    assert_string_equal(buf, "0.0001");
    srm_format_double(buf, 123456.5);
    assert_string_equal(buf, "123456.5");
    srm_format_double(buf, 1.0 / 3.0);
    assert_string_equal(buf, "0.3333333333333333");
    srm_format_double(buf, -0.0);
    assert_string_equal(buf, "-0");
}

/* The reference: printf at 15, 16, then 17 digits, the first that reads back. */
static int printf_shortest(char *buf, double v)
{
    int n = 0;
    for (int precision = 15; precision <= 17; precision++) {
        n = snprintf(buf, 32, "%.*g", precision, v);
        if (strtod(buf, NULL) == v) break;
    }
    return n;
}

/* The writer rounds one printf's 17 digits to 15 and 16 itself: it must give printf's own text
 * at every precision, also at decimal ties and carries (…9995 → …000), for bit patterns, short
 * decimals, quarters and values across the exponent range. */
static void shortest_formatting_matches_printf(void **state)
{
    (void)state;
    char mine[32], ref[32];
    for (int i = 0; i < 400000; i++) {
        uint64_t r = next_random();
        double v, unit = (double)(r >> 11) / 9007199254740992.0;
        switch (i % 5) {
        case 0: memcpy(&v, &r, sizeof v); break;
        case 1: v = (unit - 0.5) * pow(10, (int)(r % 17) - 8); break;
        case 2: v = round(unit * 1e6) / 1e6; break;                  /* short decimals */
        case 3: v = (double)(r % 2000001) - 1e6 + (double)(r >> 61) * 0.125; break;
        default: v = (1 - pow(10, -(double)(r % 18))) * pow(10, (int)((r >> 8) % 40) - 20);
        }
        if (!isfinite(v)) continue;
        int n = srm_format_double(mine, v), m = printf_shortest(ref, v);
        if (n != m || strcmp(mine, ref) != 0) fail_msg("%.17g written as %s, printf %s", v, mine, ref);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hard_cases),
        cmocka_unit_test(random_decimals),
        cmocka_unit_test(sixteen_digit_mantissas),
        cmocka_unit_test(rejects_non_numbers),
        cmocka_unit_test(shortest_formatting_round_trips),
        cmocka_unit_test(shortest_formatting_matches_printf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* SPDX-License-Identifier: MIT */
/* test_utf8: well-formed UTF-8 as RFC 3629 defines it, and the JSON writer
 * that must never emit anything else. */
#include "testutil.h"
#include "report.h"
#include "utf8.h"

#include <locale.h>
#include <stdlib.h>
#include <string.h>

static void utf8_accepts_ascii_and_every_sequence_length(void **state)
{
    (void)state;
    assert_int_equal(utf8_valid_prefix("plain ascii"), 11);
    assert_int_equal(utf8_sequence("\xC3\xB6"), 2);           /* U+00F6 */
    assert_int_equal(utf8_sequence("\xE2\x82\xAC"), 3);       /* U+20AC */
    assert_int_equal(utf8_sequence("\xF0\x9F\x94\xA7"), 4);   /* U+1F527 */
    assert_int_equal(utf8_sequence("\xF4\x8F\xBF\xBF"), 4);   /* U+10FFFF, the last */
    assert_int_equal(utf8_sequence("\xED\x9F\xBF"), 3);       /* U+D7FF, before the surrogates */
    const char *s = "Gr\xC3\xB6\xC3\x9F" "e \xE2\x82\xAC";
    assert_int_equal(utf8_valid_prefix(s), strlen(s));
}

static void utf8_refuses_stray_overlong_surrogate_and_too_large_sequences(void **state)
{
    (void)state;
    assert_int_equal(utf8_sequence("\xFF"), 0);
    assert_int_equal(utf8_sequence("\x80"), 0);               /* a lone continuation byte */
    assert_int_equal(utf8_sequence("\xC0\x80"), 0);           /* overlong NUL */
    assert_int_equal(utf8_sequence("\xC1\xBF"), 0);           /* overlong */
    assert_int_equal(utf8_sequence("\xE0\x9F\xBF"), 0);       /* overlong 3-byte */
    assert_int_equal(utf8_sequence("\xF0\x8F\xBF\xBF"), 0);   /* overlong 4-byte */
    assert_int_equal(utf8_sequence("\xED\xA0\x80"), 0);       /* U+D800, a surrogate */
    assert_int_equal(utf8_sequence("\xF4\x90\x80\x80"), 0);   /* U+110000 */
    assert_int_equal(utf8_sequence("\xF5\x80\x80\x80"), 0);
    assert_int_equal(utf8_sequence("\xE2\x82"), 0);           /* cut short by the NUL */
    assert_int_equal(utf8_sequence("\xE2\x82x"), 0);
    assert_int_equal(utf8_valid_prefix("caf\xE9 au lait"), 3);
    assert_int_equal(utf8_valid_prefix("ok \xE2\x82\xAC \xFF"), 7);
}

static void json_string_turns_bytes_that_are_not_utf8_into_replacement_characters(void **state)
{
    (void)state;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    report_json_string(f, "a\xFF" "b \xE2\x82\xAC \"q\" \x01 \xE2\x82");
    fclose(f);
    assert_string_equal(buf, "\"a\\ufffdb \xE2\x82\xAC \\\"q\\\" \\u0001 \\ufffd\\ufffd\"");
    free(buf);
}

/* Terminal cells as wcwidth counts them in a UTF-8 locale (the screen's):
 * U+592A U+967D (CJK, East Asian Wide) take 2 each, a combining acute
 * accent 0, the degree and ohm signs 1; a cut never splits a character,
 * nor separates a combining mark from its letter. */
static void cells_count_wide_characters_twice_and_combining_marks_not_at_all(void **state)
{
    (void)state;
    if (!setlocale(LC_CTYPE, "C.UTF-8") && !setlocale(LC_CTYPE, "en_US.UTF-8"))
        fail_msg("no UTF-8 locale to test wcwidth in");
    const char *sun = "\xE5\xA4\xAA\xE9\x99\xBD";          /* 2 wide characters, 6 bytes */
    const char *e_acute = "e\xCC\x81";                      /* e + U+0301 */
    assert_int_equal(utf8_cells(sun, strlen(sun)), 4);
    assert_int_equal(utf8_cells(e_acute, strlen(e_acute)), 1);
    assert_int_equal(utf8_cells("\xC2\xB0/s \xCE\xA9", 99), 5);
    int used;
    /* 3 cells hold one wide character and not half of the next */
    assert_int_equal(utf8_fit(sun, strlen(sun), 3, &used), 3);
    assert_int_equal(used, 2);
    assert_int_equal(utf8_fit(sun, strlen(sun), 1, &used), 0);
    /* "cafe" + combining acute in 4 cells: the mark stays with its e */
    const char *cafe = "cafe\xCC\x81!";
    assert_int_equal(utf8_fit(cafe, strlen(cafe), 4, &used), 6);
    assert_int_equal(used, 4);
    /* a stray byte is one cell, not a reason to stop */
    assert_int_equal(utf8_cells("a\xFF" "b", 3), 3);
    setlocale(LC_CTYPE, "C");
}

/* Text for a terminal: control characters (C0, DEL, C1) and stray bytes
 * escaped, valid UTF-8 (CJK, accents) and backslashes kept; a cut never
 * splits an escape or a character. */
static void escape_shows_control_characters_and_keeps_utf8_text(void **state)
{
    (void)state;
    char buf[UTF8_ESCAPED_MAX(64)];
    assert_string_equal(utf8_escape("\x1b]0;pwned\x07\x1b[31mRED", buf, sizeof buf),
                        "\\x1b]0;pwned\\x07\\x1b[31mRED");
    assert_string_equal(utf8_escape("a\tb\nc\rd\x7f" "e\\", buf, sizeof buf), "a\\tb\\nc\\rd\\x7fe\\");
    assert_string_equal(utf8_escape("csi \xC2\x9B" "1m \xC2\xA0 \xFF", buf, sizeof buf),
                        "csi \\u009b1m \xC2\xA0 \\xff");
    const char *jp = "\xE5\xA4\xAA\xE9\x99\xBD \xC3\xB6 \xE2\x82\xAC";
    assert_string_equal(utf8_escape(jp, buf, sizeof buf), jp);
    assert_string_equal(utf8_escape("ab\x1b", buf, 6), "ab");    /* not "ab\x1" */
    assert_string_equal(utf8_escape("a\xE5\xA4\xAA", buf, 3), "a"); /* not half of U+592A */
    assert_string_equal(utf8_escape("", buf, 1), "");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cells_count_wide_characters_twice_and_combining_marks_not_at_all),
        cmocka_unit_test(utf8_accepts_ascii_and_every_sequence_length),
        cmocka_unit_test(utf8_refuses_stray_overlong_surrogate_and_too_large_sequences),
        cmocka_unit_test(json_string_turns_bytes_that_are_not_utf8_into_replacement_characters),
        cmocka_unit_test(escape_shows_control_characters_and_keeps_utf8_text),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

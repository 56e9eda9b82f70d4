/* SPDX-License-Identifier: MIT */
/* utf8: checking text for well-formed UTF-8 (RFC 3629: no overlong forms,
 * no surrogates, nothing above U+10FFFF), so that what a design file holds
 * can be written into JSON, which must be UTF-8; and the width of text in
 * terminal cells (wcwidth: a wide CJK character 2, a combining mark 0). */
#ifndef DEPLOYSIM_UTF8_H
#define DEPLOYSIM_UTF8_H

#include <stddef.h>

/* The length in bytes of the well-formed sequence at S (1 to 4), or 0 when
 * S does not start one (a stray continuation byte, an overlong form, a
 * truncated sequence, a surrogate, a code point beyond U+10FFFF).  S must be
 * NUL-terminated; *S must not be NUL. */
size_t utf8_sequence(const char *s);

/* The length of the longest well-formed prefix of S: strlen(S) when all
 * of S is valid UTF-8, else the offset of the first bad byte. */
size_t utf8_valid_prefix(const char *s);

/* The cells the character at S (not NUL) takes in a terminal, by the C
 * library's wcwidth() in the present locale (LC_CTYPE: a UTF-8 locale for
 * the screen): 2 for a wide character, 0 for a combining mark, 1 for one
 * it does not know or a byte that starts no well-formed sequence; a C0
 * control takes 0.  *LEN: the bytes it takes (1 for a bad byte). */
int utf8_char_cells(const char *s, size_t *len);

/* The bytes of the longest prefix of the first N bytes of S (or up to its
 * NUL) that takes at most WIDTH cells, never cut inside a character; a
 * zero-width mark after the last character that fits stays with it.  The
 * cells it takes into *CELLS (if not NULL). */
size_t utf8_fit(const char *s, size_t n, int width, int *cells);

/* The cells of the first N bytes of S (or up to its NUL). */
int utf8_cells(const char *s, size_t n);

/* S made safe to show on a terminal or in a text document (a design
 * file's names and sources, paths, messages): each C0 control and DEL as
 * its C escape (\t, \n, \r) or \xNN, each C1 control (U+0080..U+009F) as
 * \u00NN, each byte that starts no well-formed sequence as \xNN; valid
 * UTF-8 text (and '\\') unchanged.  Into BUF of LEN > 0 bytes, NUL-
 * terminated, cut between whole characters and escapes when it does not
 * fit (UTF8_ESCAPED_MAX(strlen(S)) always fits); returns BUF. */
#define UTF8_ESCAPED_MAX(n) (4 * (n) + 1)
char *utf8_escape(const char *s, char *buf, size_t len);

#endif

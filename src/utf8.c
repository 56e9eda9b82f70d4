/* SPDX-License-Identifier: MIT */
/* utf8: well-formed UTF-8 (see include/utf8.h).  The table of RFC 3629
 * section 4: the second byte's range depends on the first byte,
 *   00-7F
 *   C2-DF 80-BF
 *   E0    A0-BF 80-BF      (no overlong forms)
 *   E1-EC 80-BF 80-BF
 *   ED    80-9F 80-BF      (no surrogates D800-DFFF)
 *   EE-EF 80-BF 80-BF
 *   F0    90-BF 80-BF 80-BF
 *   F1-F3 80-BF 80-BF 80-BF
 *   F4    80-8F 80-BF 80-BF (nothing above U+10FFFF)
 */
#ifndef _XOPEN_SOURCE
#define _XOPEN_SOURCE 700 /* wcwidth(); the ncursesw flags may already set it */
#endif
#include "utf8.h"

#include <stdio.h>
#include <string.h>
#include <wchar.h>

static int in(unsigned char c, unsigned lo, unsigned hi)
{
    return c >= lo && c <= hi;
}

size_t utf8_sequence(const char *str)
{
    const unsigned char *s = (const unsigned char *)str;
    unsigned char c = s[0];
    unsigned lo = 0x80, hi = 0xBF;
    size_t n;
    if (c < 0x80)
        return 1;
    if (in(c, 0xC2, 0xDF))
        n = 2;
    else if (in(c, 0xE0, 0xEF))
        n = 3;
    else if (in(c, 0xF0, 0xF4))
        n = 4;
    else
        return 0;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
    if (!in(s[1], lo, hi))
        return 0; /* also stops at the NUL */
    for (size_t k = 2; k < n; k++)
        if (!in(s[k], 0x80, 0xBF))
            return 0;
    return n;
}

size_t utf8_valid_prefix(const char *s)
{
    size_t at = 0;
    while (s[at]) {
        size_t n = utf8_sequence(s + at);
        if (!n)
            return at;
        at += n;
    }
    return at;
}

int utf8_char_cells(const char *str, size_t *len)
{
    const unsigned char *s = (const unsigned char *)str;
    size_t n = utf8_sequence(str);
    if (n <= 1) {
        *len = 1; /* ASCII, or a stray byte: one cell, as a replacement */
        return s[0] < 0x20 || s[0] == 0x7f ? 0 : 1;
    }
    unsigned long cp = s[0] & (0x7Fu >> n);
    for (size_t k = 1; k < n; k++)
        cp = cp << 6 | (s[k] & 0x3Fu);
    *len = n;
    /* the C library's table, as ncursesw's own drawing uses it; -1 (not
       printable, or a locale without the character): one cell */
    int w = wcwidth((wchar_t)cp);
    return w < 0 ? 1 : w;
}

size_t utf8_fit(const char *s, size_t n, int width, int *cells)
{
    size_t at = 0;
    int used = 0;
    while (at < n && s[at]) {
        size_t len;
        int w = utf8_char_cells(s + at, &len);
        if (used + w > width || at + len > n)
            break; /* a zero-width mark after the last character stays */
        used += w;
        at += len;
    }
    if (cells)
        *cells = used;
    return at;
}

int utf8_cells(const char *s, size_t n)
{
    int used;
    utf8_fit(s, n, 1 << 30, &used);
    return used;
}

/* The escape of the character (or bad byte) at S of LEN bytes into OUT
 * (8 bytes), or 0 when it shows as itself. */
static int escape_one(const unsigned char *s, size_t len, char out[8])
{
    if (len == 0)
        return snprintf(out, 8, "\\x%02x", s[0]);
    if (len == 1 && (s[0] < 0x20 || s[0] == 0x7f)) {
        if (s[0] == '\t' || s[0] == '\n' || s[0] == '\r')
            return snprintf(out, 8, "\\%c", s[0] == '\t' ? 't' : s[0] == '\n' ? 'n' : 'r');
        return snprintf(out, 8, "\\x%02x", s[0]);
    }
    if (len == 2 && s[0] == 0xC2 && s[1] < 0xA0) /* U+0080..U+009F */
        return snprintf(out, 8, "\\u%04x", (unsigned)(s[1] & 0x3F) | 0x80u);
    return 0;
}

char *utf8_escape(const char *str, char *buf, size_t len)
{
    const unsigned char *s = (const unsigned char *)str;
    size_t at = 0;
    while (*s) {
        size_t n = utf8_sequence((const char *)s);
        char esc[8];
        int e = escape_one(s, n, esc);
        size_t take = e ? (size_t)e : n;
        if (at + take >= len)
            break;
        memcpy(buf + at, e ? (const unsigned char *)esc : s, take);
        at += take;
        s += n ? n : 1;
    }
    buf[at] = '\0';
    return buf;
}

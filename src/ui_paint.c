/* SPDX-License-Identifier: MIT */
/* ui_paint: what every view of the screen draws with (see
 * include/ui_paint.h): the colours as roles and their schemes, the glyphs,
 * text clipped and wrapped to cells, a plot grid copied to the screen, a
 * frame, the screen's numbers. */
#include "ui_paint.h"

#include <stdlib.h>
#include <string.h>

#include "sheet.h"
#include "textwrap.h"
#include "utf8.h"

typedef struct scheme_entry {
    short fg, bg;   /* curses colours (-1: terminal default)        */
    attr_t attr;    /* attributes added to the pair                  */
} scheme_entry;

/* [0]: colour terminals; [1]: monochrome (NO_COLOR, or no colours) */
static const scheme_entry schemes[2][UI_PAINT_COUNT] = {
    {
        [UI_PAINT_NORMAL] = { -1, -1, A_NORMAL },
        [UI_PAINT_TITLE] = { COLOR_BLACK, COLOR_CYAN, A_NORMAL },
        [UI_PAINT_HEADING] = { COLOR_CYAN, -1, A_BOLD },
        [UI_PAINT_CURSOR] = { COLOR_BLACK, COLOR_YELLOW, A_NORMAL },
        [UI_PAINT_DERIVED] = { COLOR_BLUE, -1, A_NORMAL },
        [UI_PAINT_RESULT] = { COLOR_GREEN, -1, A_BOLD },
        [UI_PAINT_WARNING] = { COLOR_YELLOW, -1, A_BOLD },
        [UI_PAINT_ERROR] = { COLOR_RED, -1, A_BOLD },
        [UI_PAINT_AXIS] = { -1, -1, A_DIM },
        [UI_PAINT_TICK] = { -1, -1, A_NORMAL },
        [UI_PAINT_REFLINE] = { COLOR_RED, -1, A_NORMAL },
        [UI_PAINT_LEGEND] = { -1, -1, A_NORMAL },
        [UI_PAINT_CURRENT] = { COLOR_YELLOW, -1, A_BOLD },
        [UI_PAINT_MARK] = { COLOR_YELLOW, -1, A_NORMAL },
        [UI_PAINT_PCURSOR] = { COLOR_WHITE, -1, A_BOLD },
        [UI_PAINT_PASS] = { COLOR_GREEN, -1, A_NORMAL },
        [UI_PAINT_FAIL] = { COLOR_RED, -1, A_BOLD },
        [UI_PAINT_SUMMARY] = { -1, -1, A_BOLD },
        [UI_PAINT_STALE] = { COLOR_WHITE, -1, A_DIM },
        [UI_PAINT_SERIES0 + 0] = { COLOR_CYAN, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 1] = { COLOR_MAGENTA, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 2] = { COLOR_GREEN, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 3] = { COLOR_BLUE, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 4] = { COLOR_RED, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 5] = { COLOR_WHITE, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 6] = { COLOR_CYAN, -1, A_DIM },
        [UI_PAINT_SERIES0 + 7] = { COLOR_MAGENTA, -1, A_DIM },
    },
    {
        [UI_PAINT_NORMAL] = { -1, -1, A_NORMAL },
        [UI_PAINT_TITLE] = { -1, -1, A_REVERSE },
        [UI_PAINT_HEADING] = { -1, -1, A_BOLD },
        [UI_PAINT_CURSOR] = { -1, -1, A_REVERSE },
        [UI_PAINT_DERIVED] = { -1, -1, A_DIM },
        [UI_PAINT_RESULT] = { -1, -1, A_BOLD },
        [UI_PAINT_WARNING] = { -1, -1, A_BOLD },
        [UI_PAINT_ERROR] = { -1, -1, A_BOLD | A_UNDERLINE },
        [UI_PAINT_AXIS] = { -1, -1, A_NORMAL },
        [UI_PAINT_TICK] = { -1, -1, A_NORMAL },
        [UI_PAINT_REFLINE] = { -1, -1, A_NORMAL },
        [UI_PAINT_LEGEND] = { -1, -1, A_NORMAL },
        [UI_PAINT_CURRENT] = { -1, -1, A_BOLD },
        [UI_PAINT_MARK] = { -1, -1, A_NORMAL },
        [UI_PAINT_PCURSOR] = { -1, -1, A_BOLD },
        [UI_PAINT_PASS] = { -1, -1, A_NORMAL },
        [UI_PAINT_FAIL] = { -1, -1, A_BOLD },
        [UI_PAINT_SUMMARY] = { -1, -1, A_BOLD },
        [UI_PAINT_STALE] = { -1, -1, A_DIM }, /* the words say it too */
        [UI_PAINT_SERIES0 + 0] = { -1, -1, A_NORMAL }, [UI_PAINT_SERIES0 + 1] = { -1, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 2] = { -1, -1, A_NORMAL }, [UI_PAINT_SERIES0 + 3] = { -1, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 4] = { -1, -1, A_NORMAL }, [UI_PAINT_SERIES0 + 5] = { -1, -1, A_NORMAL },
        [UI_PAINT_SERIES0 + 6] = { -1, -1, A_NORMAL }, [UI_PAINT_SERIES0 + 7] = { -1, -1, A_NORMAL },
    },
};

static int g_color; /* 1: colour scheme with pairs initialised */

int ui_paint_has_color(void)
{
    return g_color;
}

attr_t ui_paint_attr(ui_paint_role r)
{
    const scheme_entry *s = &schemes[g_color ? 0 : 1][r];
    return s->attr | (g_color ? COLOR_PAIR(r + 1) : 0);
}

void ui_paint_init(void)
{
    g_color = 0;
    if (getenv("NO_COLOR") && getenv("NO_COLOR")[0])
        return;
    if (!has_colors() || start_color() == ERR)
        return;
    use_default_colors();
    if (COLOR_PAIRS < UI_PAINT_COUNT + 1)
        return;
    for (int r = 0; r < UI_PAINT_COUNT; r++)
        init_pair((short)(r + 1), schemes[0][r].fg, schemes[0][r].bg);
    g_color = 1;
}

ui_paint_role ui_paint_plot_role(plot_role r)
{
    switch (r) {
    case PLOT_ROLE_AXIS: return UI_PAINT_AXIS;
    case PLOT_ROLE_TICK_LABEL: return UI_PAINT_TICK;
    case PLOT_ROLE_TITLE: return UI_PAINT_HEADING;
    case PLOT_ROLE_REFLINE: return UI_PAINT_REFLINE;
    case PLOT_ROLE_LEGEND: return UI_PAINT_LEGEND;
    case PLOT_ROLE_CURRENT: return UI_PAINT_CURRENT;
    case PLOT_ROLE_MARK: return UI_PAINT_MARK;
    case PLOT_ROLE_CURSOR: return UI_PAINT_PCURSOR;
    default:
        if (r >= PLOT_ROLE_SERIES0 && r <= PLOT_ROLE_SERIES_LAST)
            return (ui_paint_role)(UI_PAINT_SERIES0 + (r - PLOT_ROLE_SERIES0));
        return UI_PAINT_NORMAL;
    }
}


static const ui_paint_glyph_row glyph_rows[2] = {
    { "ohm", "deg", "deg/s", "[modified]", " | ", "!", "+", "x" },
    { "\xce\xa9", "\xc2\xb0", "\xc2\xb0/s", "\xe2\x97\x8f modified", " \xe2\x94\x82 ", "\xe2\x9a\xa0",
      "\xe2\x9c\x93", "\xe2\x9c\x97" },
};

const ui_paint_glyph_row *ui_paint_glyphs(const ui_app *app)
{
    return &glyph_rows[app->utf8 ? 1 : 0];
}


/* Whether the results shown are of the design before: its change runs on
 * the worker and they have not been adopted yet (none yet: nothing). */
int ui_paint_stale(const ui_app *app)
{
    return app->sh.runs_pending && app->sh.ncases > 0;
}

/* Cells taken by the first N bytes of UTF-8 text S (a wide character 2, a
 * combining mark 0: utf8.h). */
int ui_paint_cells(const char *s, size_t n)
{
    return utf8_cells(s, n);
}

/* S in at most W cells from (Y, X): cut between characters, never inside
 * one (nor a wide character in half); returns the cells drawn. */
int ui_paint_clipped(int y, int x, int w, const char *s)
{
    int used;
    size_t n = utf8_fit(s, (size_t)-1, w < 0 ? 0 : w, &used);
    mvaddnstr(y, x, s, (int)n);
    return used;
}

/* Draw TEXT wrapped at word boundaries into rows Y0.. of W cells from
 * column X (the first line after PREFIX, the others indented to match);
 * at most MAXROWS rows.  Returns the rows used. */
int ui_paint_wrapped(int y0, int x, int w, int maxrows, const char *prefix, const char *text)
{
    int pw = textwrap_cells(prefix, strlen(prefix));
    int rows = 0;
    size_t off = 0, next;
    if (w - pw < 4)
        pw = 0;
    while (rows < maxrows && text[off]) {
        size_t n = textwrap_line(text + off, w - pw, &next);
        if (rows == 0 && pw)
            mvaddstr(y0, x, prefix);
        mvaddnstr(y0 + rows, x + pw, text + off, (int)n);
        rows++;
        if (!next)
            break;
        off += next;
    }
    return rows;
}

int ui_paint_wrapped_rows(int w, const char *prefix, const char *text)
{
    int pw = textwrap_cells(prefix, strlen(prefix));
    if (w - pw < 4)
        pw = 0;
    return textwrap_count(text, w - pw);
}

/* Copy a plot grid to the screen at (y0, x0); STALE: all of it in
 * UI_PAINT_STALE (the runs of the design before). */
void ui_paint_grid(const plot_grid *g, int y0, int x0, int is_stale)
{
    for (int y = 0; y < g->height; y++) {
        for (int x = 0; x < g->width; x++) {
            const plot_cell *c = plot_grid_cell(g, x, y);
            if (c->role == PLOT_ROLE_EMPTY && c->glyph[0] == ' ')
                continue;
            attrset(ui_paint_attr(is_stale ? UI_PAINT_STALE : ui_paint_plot_role(c->role)));
            mvaddstr(y0 + y, x0 + x, c->glyph);
        }
    }
    attrset(A_NORMAL);
}

/* A box of ACS lines (ASCII on terminals without them). */
void ui_paint_frame(int y0, int x0, int h, int w)
{
    mvaddch(y0, x0, ACS_ULCORNER);
    mvhline(y0, x0 + 1, ACS_HLINE, w - 2);
    mvaddch(y0, x0 + w - 1, ACS_URCORNER);
    mvvline(y0 + 1, x0, ACS_VLINE, h - 2);
    mvvline(y0 + 1, x0 + w - 1, ACS_VLINE, h - 2);
    mvaddch(y0 + h - 1, x0, ACS_LLCORNER);
    mvhline(y0 + h - 1, x0 + 1, ACS_HLINE, w - 2);
    mvaddch(y0 + h - 1, x0 + w - 1, ACS_LRCORNER);
}

void ui_paint_num(char *buf, size_t len, double v)
{
    sheet_format_number(v, 0, buf, len);
}

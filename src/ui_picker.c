/* SPDX-License-Identifier: MIT */
/* ui_app_picker: the preset picker (keys m, g, p): the presets of a kind on
 * the search path, filtered as the user types, the one chosen loaded into
 * the sheet (see include/ui_picker.h).  It changes state; it never draws
 * (src/ui.c draws it). */
#include "ui_picker.h"

#include <ctype.h>
#include <curses.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design_read.h"

#define CTRL(c) ((c) & 0x1f)

static int contains_ci(const char *hay, const char *needle)
{
    size_t n = strlen(needle);
    if (n == 0)
        return 1;
    for (; *hay; hay++) {
        size_t k = 0;
        while (k < n && hay[k] && tolower((unsigned char)hay[k]) == tolower((unsigned char)needle[k]))
            k++;
        if (k == n)
            return 1;
    }
    return 0;
}

void ui_picker_filter(ui_app_picker *pk)
{
    pk->nshown = 0;
    for (size_t k = 0; k < pk->n; k++) {
        const preset_info *p = &pk->list[k];
        if (!p->error[0] && (contains_ci(p->name, pk->filter) || contains_ci(p->title, pk->filter)))
            pk->shown[pk->nshown++] = k;
    }
    if (pk->sel >= pk->nshown)
        pk->sel = pk->nshown ? pk->nshown - 1 : 0;
}

void ui_picker_close(ui_app *app)
{
    free(app->picker.list);
    free(app->picker.shown);
    memset(&app->picker, 0, sizeof app->picker);
    app->mode = MODE_NORMAL;
}

unsigned ui_picker_open(ui_app *app, preset_kind kind)
{
    ui_app_picker *pk = &app->picker;
    diag e = { "" };
    memset(pk, 0, sizeof *pk);
    pk->kind = kind;
    if (preset_list((int)kind, app->sh.path, &pk->list, &pk->n, &e) != DS_OK) {
        ui_app_set_message(app, 1, "%s", e.msg);
        return UI_REDRAW;
    }
    pk->shown = calloc(pk->n ? pk->n : 1, sizeof *pk->shown);
    if (!pk->shown) {
        ui_picker_close(app);
        ui_app_set_message(app, 1, "out of memory");
        return UI_REDRAW;
    }
    ui_picker_filter(pk);
    if (pk->nshown == 0) {
        ui_picker_close(app);
        ui_app_set_message(app, 1, "no %s presets on the search path (see deploysim --list-presets)",
                       preset_kind_name(kind));
        return UI_REDRAW;
    }
    /* start on the preset in use */
    const char *cur = app->sh.d.preset[kind];
    for (size_t k = 0; k < pk->nshown; k++)
        if (strcmp(pk->list[pk->shown[k]].name, cur) == 0)
            pk->sel = k;
    app->mode = MODE_PICKER;
    return UI_REDRAW;
}

unsigned ui_picker_key(ui_app *app, int key)
{
    ui_app_picker *pk = &app->picker;
    size_t len = strlen(pk->filter);
    switch (key) {
    case 27: /* Esc */
        ui_picker_close(app);
        ui_app_set_message(app, 0, "cancelled");
        return UI_REDRAW;
    case KEY_UP:
        if (pk->sel > 0) pk->sel--;
        return UI_REDRAW;
    case KEY_DOWN:
        if (pk->sel + 1 < pk->nshown) pk->sel++;
        return UI_REDRAW;
    case KEY_BACKSPACE:
    case 127:
    case CTRL('h'):
        while (len > 0 && ((unsigned char)pk->filter[len - 1] & 0xC0) == 0x80) /* UTF-8 */
            len--;
        if (len > 0) len--;
        pk->filter[len] = '\0';
        ui_picker_filter(pk);
        return UI_REDRAW;
    case '\n':
    case '\r':
    case KEY_ENTER: {
        if (pk->nshown == 0) {
            ui_app_set_message(app, 1, "no %s preset matches \"%s\": Backspace widens the filter, Esc cancels",
                           preset_kind_name(pk->kind), pk->filter);
            return UI_REDRAW;
        }
        const preset_info *p = &pk->list[pk->shown[pk->sel]];
        design next = app->sh.d;
        diag e = { "" };
        char name[64];
        snprintf(name, sizeof name, "%s", p->name);
        preset_kind kind = pk->kind;
        ds_status st = design_load_preset_file(&next, preset_kind_group(kind), p->path, p->name, "the picker", &e);
        ui_picker_close(app);
        if (st != DS_OK || sheet_replace(&app->sh, &next, &e) != DS_OK) {
            ui_app_set_message(app, 1, "%s", e.msg);
            return UI_REDRAW;
        }
        ui_app_set_message(app, 0, "%s: preset %s", preset_kind_group(kind), name);
        return UI_RERUN;
    }
    default:
        if (((key >= 0x20 && key < 0x7f) || (key >= 0x80 && key <= 0xff)) && len + 1 < sizeof pk->filter) {
            pk->filter[len] = (char)key;
            pk->filter[len + 1] = '\0';
            pk->sel = 0;
            ui_picker_filter(pk);
        }
        return UI_REDRAW;
    }
}

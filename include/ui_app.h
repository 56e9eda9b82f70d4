/* SPDX-License-Identifier: MIT */
/* ui_app: the interactive screen's state -- the app: a sheet, the mode, the
 * line editor, the preset picker, the status line's message and the log of
 * the session's messages and warnings.  No drawing and no keys here. */
#ifndef DEPLOYSIM_UI_APP_H
#define DEPLOYSIM_UI_APP_H

#include <stddef.h>

#include "design_read.h"
#include "preset.h"
#include "sheet.h"
#include "sheet_sens.h"
#include "sheet_select.h"
#include "ui_recovery.h"

/* What a key handler asks of the main loop (only the loop draws). */
enum ui_flags {
    UI_NONE = 0,
    UI_REDRAW = 1u << 0,
    UI_RERUN = 1u << 1 | 1u << 0, /* a rerun always redraws */
    UI_QUIT = 1u << 2
};

typedef enum ui_app_mode {
    MODE_NORMAL,
    MODE_EDIT,      /* editing the value under the cursor in place      */
    MODE_PROMPT,    /* a line of input on the status line               */
    MODE_CONFIRM,   /* a y/n question on the status line                */
    MODE_HELP,      /* the key table                                    */
    MODE_PICKER,    /* a preset list with type-to-filter                */
    MODE_LOG,       /* the session's messages, scrollable               */
    MODE_TABLE,     /* the results of the whole family                  */
    MODE_TORNADO,   /* the sensitivities' tornado (T), kept current     */
    MODE_TRADE      /* the hardware trade's ranked table (H)            */
} ui_app_mode;

#define UI_APP_LOG_MAX 256       /* messages kept in the log (oldest dropped)  */
#define UI_APP_LOG_LEN 1100

typedef enum ui_app_prompt_kind {
    PROMPT_WRITE, PROMPT_OPEN, PROMPT_FAMILY, PROMPT_SOLVE, PROMPT_SEARCH
} ui_app_prompt_kind;
/* CONFIRM_CHANGED: the design's own file changed on disk since it was read
 * (another session wrote it): r reload, o overwrite, e write elsewhere. */
typedef enum ui_app_confirm_kind { CONFIRM_OVERWRITE, CONFIRM_QUIT, CONFIRM_OPEN, CONFIRM_CHANGED } ui_app_confirm_kind;

/* The line editor of MODE_EDIT and MODE_PROMPT. */
typedef struct ui_app_line {
    char buf[1024];
    size_t len, pos;    /* bytes; the editor keeps to ASCII input         */
} ui_app_line;

/* The preset picker: the same list as --list-presets, filtered as typed. */
typedef struct ui_app_picker {
    preset_kind kind;
    preset_info *list;       /* from preset_list()                       */
    size_t n;
    size_t *shown;           /* indices into list that match the filter  */
    size_t nshown;
    size_t sel;              /* index into shown                         */
    char filter[64];
} ui_app_picker;


typedef struct ui_app {
    sheet sh;
    ui_app_mode mode;
    ui_app_line line;
    char edit_orig[1024];    /* the text MODE_EDIT started with         */
    ui_app_prompt_kind prompt;
    ui_app_confirm_kind confirm;
    char pending_path[1024]; /* the file a confirmation is about        */
    char message[1024];      /* the status line's last message          */
    int message_is_error;
    int utf8;                /* UTF-8 glyphs                            */
    int braille;             /* braille plots (UTF-8, not the Linux console) */
    int color;               /* colour scheme in use (else monochrome)  */
    int show_current;        /* third plot: i(t)                        */
    int show_margin;         /* the plots show the motorisation margins
                                over the travel instead (margin.h)      */
    size_t top;              /* first sheet row shown                   */
    char default_path[1024]; /* the shipped default design's path       */
    char origin[1200];       /* where a design without a path comes from
                                ("case ground of FILE"), or ""          */
    ui_app_picker picker;
    char log[UI_APP_LOG_MAX][UI_APP_LOG_LEN]; /* every message of the session     */
    size_t log_n;            /* entries in log (a ring once full)        */
    size_t log_total;        /* messages ever logged                     */
    size_t log_top;          /* MODE_LOG: first line shown               */
    size_t help_top;         /* MODE_HELP: first line shown              */
    diag_warnings logged;    /* the warnings last put in the log          */
    diag_warnings logged_family; /* the family runs' ones                 */
    char recovery_file[1024];/* the recovery notice's file (o offers it)  */
    char recovered_from[1024];/* the recovery file whose changes are on
                                 the sheet: removed once written back     */
    int zoom;                /* plots' time axis: the current design only */
    int cursor_on;           /* the plots' read-out cursor is shown       */
    double cursor_t;         /* its time, s                              */
    char last_target[128];   /* the solve key's last target             */
    ui_recovery recovery;    /* this session's recovery file             */
    char search[128];        /* the last search (/), repeated by n and N  */
    int page;                /* rows PgUp/PgDn move: the sheet's height  */
    struct ui_job *job;      /* the background W or solve, or NULL       */
    struct ui_job *sweep_job;/* the sweep view's runs, or NULL           */
    struct ui_job *rerun_job;/* the design's own runs, or NULL           */
    int rerun_again;         /* the design changed while they ran: run it
                                again when they have stopped           */
    struct ui_job *sens_job; /* the tornado's runs (T), or NULL          */
    sheet_sens sens;         /* the tornado's data (sheet_sens.h)        */
    int sens_q;              /* the quantity it shows (a sens_qty)       */
    size_t sens_top;         /* its first key shown                      */
    sheet_select trade;       /* H: the hardware trade's table            */
} ui_app;

/* The I-th oldest message kept in the log. */
const char *ui_app_log_entry(const ui_app *app, size_t i);

/* Log the current warnings (the design's and its run's, then the family
 * runs') that were not in the previous batch. */
void ui_app_log_new_warnings(ui_app *app);

/* Add each of W's warnings to the log, after WHAT ("warning (W)"). */
void ui_app_log_warnings(ui_app *app, const diag_warnings *w, const char *what);

void ui_app_set_message(ui_app *app, int is_error, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif

/* SPDX-License-Identifier: MIT */
/* ui_recovery: the screen's recovery file (see include/ui_recovery.h). */
#include "ui_recovery.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "design_write.h"
#include "outfile.h"

/* The state folder into BUF: 0, -1 when neither variable is set, -2 (WHY
 * saying so) when the one in use is too long for the folder's name. */
static int state_dir(char *buf, size_t len, char *why, size_t wlen)
{
    const char *state = getenv("XDG_STATE_HOME");
    const char *home = getenv("HOME");
    const char *var = "XDG_STATE_HOME", *val = state, *tail = "/deploysim";
    if (!(state && state[0] == '/')) {
        var = "HOME";
        val = home;
        tail = "/.local/state/deploysim";
    }
    if (!val || !val[0])
        return -1;
    /* never a cut name: that would be another folder */
    int n = snprintf(buf, len, "%s%s", val, tail);
    if (n < 0 || (size_t)n >= len) {
        buf[0] = '\0';
        snprintf(why, wlen, "%s: %zu characters, too long for the recovery file's folder (at most %zu); "
                 "set a shorter one", var, strlen(val), len - 1 - strlen(tail));
        return -2;
    }
    return 0;
}

int ui_recovery_init(ui_recovery *r, const char *design_path, time_t start, long pid)
{
    char base[64] = "new-design", stamp[32] = "0";
    struct tm tmv;
    memset(r, 0, sizeof *r);
    if (design_path && design_path[0]) {
        char *real = realpath(design_path, NULL);
        snprintf(r->design, sizeof r->design, "%s", real ? real : design_path);
        free(real);
        /* the file's name without folder and .cfg, in safe characters */
        const char *b = strrchr(r->design, '/');
        b = b ? b + 1 : r->design;
        size_t n = 0;
        for (; *b && n + 1 < sizeof base && strcmp(b, ".cfg") != 0; b++)
            base[n++] = (*b >= 'a' && *b <= 'z') || (*b >= 'A' && *b <= 'Z') || (*b >= '0' && *b <= '9') ||
                                *b == '-' || *b == '_' ? *b : '_';
        base[n] = '\0';
        if (!n)
            snprintf(base, sizeof base, "design");
    }
    if (gmtime_r(&start, &tmv))
        strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tmv);
    int sd = state_dir(r->dir, sizeof r->dir, r->why, sizeof r->why);
    if (sd != 0) {
        r->dir[0] = '\0';
        return sd;
    }
    snprintf(r->path, sizeof r->path, "%.900s/recovery-%s-%s-%ld.cfg", r->dir, base, stamp, pid);
    return 0;
}

/* mkdir -p DIR (0700), then check that it is a folder of the user's, not a
 * symbolic link to one. */
static ds_status make_dir(const char *dir, diag *e)
{
    char p[900];
    struct stat st;
    snprintf(p, sizeof p, "%s", dir);
    for (char *c = p + 1; *c; c++) {
        if (*c == '/') {
            *c = '\0';
            mkdir(p, 0700);
            *c = '/';
        }
    }
    if (mkdir(p, 0700) != 0 && errno != EEXIST)
        return diag_fail(e, DS_ERR_IO, "%s: cannot make the folder: %s", dir, strerror(errno));
    if (lstat(p, &st) != 0)
        return diag_fail(e, DS_ERR_IO, "%s: %s", dir, strerror(errno));
    if (!S_ISDIR(st.st_mode))
        return diag_fail(e, DS_ERR_IO, "%s: not a folder (a symbolic link or a file): not written through", dir);
    if (st.st_uid != getuid())
        return diag_fail(e, DS_ERR_IO, "%s: the folder is not yours: not written there", dir);
    return DS_OK;
}

ds_status ui_recovery_write(const ui_recovery *r, const design *d, diag *e)
{
    outfile o;
    ds_status st;
    char when[40] = "?";
    time_t now = time(NULL);
    struct tm tmv;
    if (!r->path[0])
        return diag_fail(e, DS_ERR_IO, "%s", r->why[0] ? r->why
                         : "no folder for a recovery file (neither XDG_STATE_HOME nor HOME is set)");
    if ((st = make_dir(r->dir, e)) != DS_OK)
        return st;
    /* a new file only: a name already there (a symbolic link planted at
     * it, say) is refused, never written through */
    if ((st = outfile_open(&o, r->path, 0, e)) != DS_OK)
        return st;
    if (gmtime_r(&now, &tmv))
        strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
    fprintf(o.fp, "%s%s\n# written %s by process %ld when the screen was hung up or killed with unsaved "
            "changes\n", UI_RECOVERY_HEADER, r->design[0] ? r->design : "(a new design)", when, (long)getpid());
    if ((st = design_write(d, o.fp, e)) != DS_OK) {
        outfile_abort(&o);
        return st;
    }
    return outfile_commit(&o, e);
}

int ui_recovery_design_of(const char *path, char *buf, size_t len)
{
    FILE *f = fopen(path, "r");
    char line[1200];
    int ok = 0;
    if (!f)
        return 0;
    if (fgets(line, sizeof line, f) && strncmp(line, UI_RECOVERY_HEADER, strlen(UI_RECOVERY_HEADER)) == 0) {
        char *v = line + strlen(UI_RECOVERY_HEADER);
        v[strcspn(v, "\n")] = '\0';
        snprintf(buf, len, "%s", v);
        ok = 1;
    }
    fclose(f);
    return ok;
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), t = strlen(tail);
    return n >= t && strcmp(s + n - t, tail) == 0;
}

size_t ui_recovery_list(const ui_recovery *r, ui_recovery_name *names, size_t max)
{
    DIR *dir = r->dir[0] ? opendir(r->dir) : NULL;
    struct dirent *de;
    time_t when[UI_RECOVERY_LIST_MAX];
    size_t n = 0;
    const char *want = r->design[0] ? r->design : "(a new design)";
    if (!dir)
        return 0;
    if (max > UI_RECOVERY_LIST_MAX)
        max = UI_RECOVERY_LIST_MAX;
    while ((de = readdir(dir)) != NULL) {
        char p[1300], of[1200];
        struct stat st;
        /* (a *.seen.cfg is one an earlier version renamed once offered) */
        if (strncmp(de->d_name, "recovery-", 9) != 0 || !ends_with(de->d_name, ".cfg"))
            continue;
        int w = snprintf(p, sizeof p, "%s/%s", r->dir, de->d_name);
        if (w < 0 || (size_t)w >= sizeof names[0].path || strcmp(p, r->path) == 0 || lstat(p, &st) != 0 ||
            !S_ISREG(st.st_mode))
            continue;
        if (!ui_recovery_design_of(p, of, sizeof of) || strcmp(of, want) != 0)
            continue;
        /* newest first (insertion; the oldest dropped past MAX) */
        size_t at = n;
        while (at > 0 && (when[at - 1] < st.st_mtime ||
                          (when[at - 1] == st.st_mtime && strcmp(names[at - 1].path, p) < 0)))
            at--;
        if (at >= max)
            continue;
        size_t last = n < max ? n : max - 1;
        for (size_t k = last; k > at; k--) {
            names[k] = names[k - 1];
            when[k] = when[k - 1];
        }
        memcpy(names[at].path, p, (size_t)w + 1);
        when[at] = st.st_mtime;
        if (n < max)
            n++;
    }
    closedir(dir);
    return n;
}

int ui_recovery_remove(const char *path)
{
    char of[1200];
    struct stat st;
    if (lstat(path, &st) != 0 || !S_ISREG(st.st_mode) || !ui_recovery_design_of(path, of, sizeof of))
        return -1;
    return unlink(path) == 0 ? 0 : -1;
}

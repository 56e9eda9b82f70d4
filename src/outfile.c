/* SPDX-License-Identifier: MIT */
/* outfile: atomic file replacement (see include/outfile.h). */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE /* renameat2(), realpath(); the ncursesw flags may set it */
#endif

#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- the temp-file guard --------------------------------------------------
 * The temporary files open now, in slots the signal handler reads: a slot's
 * name is written before it is marked used, and unmarked only after the file
 * is renamed or removed, so the handler unlinks only whole names (at worst a
 * name that is gone already). */
#define GUARD_SLOTS 16
static struct {
    volatile sig_atomic_t used;
    char tmp[1040];
} g_slot[GUARD_SLOTS];
static const int g_signals[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT };
#define NSIGNALS (sizeof g_signals / sizeof g_signals[0])
static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;

static void on_fatal(int sig)
{
    int saved = errno;
    for (size_t k = 0; k < GUARD_SLOTS; k++)
        if (g_slot[k].used)
            unlink(g_slot[k].tmp);
    /* then what the signal would have done without the guard */
    signal(sig, SIG_DFL);
    raise(sig);
    errno = saved;
}

/* Take over each guarded signal whose action is the default, at every open
 * (the guard's handler, once there, stays: after removing the files it does
 * what the default would). */
static void guard_install(void)
{
    for (size_t k = 0; k < NSIGNALS; k++) {
        struct sigaction old, sa;
        if (sigaction(g_signals[k], NULL, &old) != 0 || (old.sa_flags & SA_SIGINFO) ||
            old.sa_handler != SIG_DFL)
            continue; /* ours already, ignored (nohup) or the program's own: kept */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal;
        sigemptyset(&sa.sa_mask);
        for (size_t j = 0; j < NSIGNALS; j++)
            sigaddset(&sa.sa_mask, g_signals[j]);
        sigaction(g_signals[k], &sa, NULL);
    }
}

/* Block the guarded signals in this thread (OLD receives the mask). */
static void guard_block(sigset_t *old)
{
    sigset_t set;
    sigemptyset(&set);
    for (size_t k = 0; k < NSIGNALS; k++)
        sigaddset(&set, g_signals[k]);
    pthread_sigmask(SIG_BLOCK, &set, old);
}

/* mkstemp O->tmp under the guard: the name is in a slot before a signal
 * can arrive.  Returns the descriptor, or -1 with errno set. */
static int guarded_mkstemp(outfile *o)
{
    sigset_t old;
    int fd = -1, slot = -1;
    guard_install();
    guard_block(&old);
    pthread_mutex_lock(&g_lock);
    for (int k = 0; k < GUARD_SLOTS && slot < 0; k++)
        if (!g_slot[k].used)
            slot = k;
    if (slot < 0) {
        errno = EMFILE;
    } else if ((fd = mkstemp(o->tmp)) >= 0) {
        memcpy(g_slot[slot].tmp, o->tmp, sizeof o->tmp);
        g_slot[slot].used = 1;
        o->guard = slot + 1;
    }
    int err = errno;
    pthread_mutex_unlock(&g_lock);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    errno = err;
    return fd;
}

/* O's temporary file is renamed or removed: its slot is free. */
static void guard_release(outfile *o)
{
    if (o->guard <= 0)
        return;
    pthread_mutex_lock(&g_lock);
    g_slot[o->guard - 1].used = 0;
    pthread_mutex_unlock(&g_lock);
    o->guard = 0;
}

/* Whether the open file FD is the file ST describes. */
static int fd_is(int fd, const struct stat *st)
{
    struct stat f;
    return fstat(fd, &f) == 0 && f.st_dev == st->st_dev && f.st_ino == st->st_ino;
}

/* What outfile_open refuses before it makes anything: *EXISTS and ST from
 * stat(), *DANGLING and LST from lstat() for a link that leads nowhere. */
static ds_status check_target(const char *path, int force, struct stat *st, int *exists, struct stat *lst,
                              int *dangling, diag *e)
{
    *dangling = 0;
    if (!path[0])
        return diag_fail(e, DS_ERR_INPUT, "an empty file name");
    if (strlen(path) >= sizeof ((outfile *)0)->path)
        return diag_fail(e, DS_ERR_INPUT, "%.60s...: path too long", path);
    *exists = stat(path, st) == 0;
    int serr = errno;
    if (!*exists && lstat(path, lst) == 0) {
        /* a symbolic link that leads nowhere: still a file that exists */
        const char *what = serr == ELOOP ? "a symbolic link loop" : "a symbolic link to a missing file";
        if (!force)
            return diag_fail(e, DS_ERR_IO, "%s: exists (%s); use --force to overwrite", path, what);
        *dangling = 1;
    }
    if (*exists && !S_ISREG(st->st_mode))
        return diag_fail(e, DS_ERR_IO, "%s: not a regular file; not replaced", path);
    if (*exists && (fd_is(STDOUT_FILENO, st) || fd_is(STDERR_FILENO, st)))
        return diag_fail(e, DS_ERR_IO, "%s: is this program's own standard %s; not replaced", path,
                         fd_is(STDOUT_FILENO, st) ? "output" : "error");
    if (*exists && !force)
        return diag_fail(e, DS_ERR_IO, "%s: exists; use --force to overwrite", path);
    return DS_OK;
}

ds_status outfile_check(const char *path, int force, diag *e)
{
    struct stat st, lst;
    int exists, dangling;
    return check_target(path, force, &st, &exists, &lst, &dangling, e);
}

ds_status outfile_open(outfile *o, const char *path, int force, diag *e)
{
    struct stat st, lst;
    int exists, dangling;
    memset(o, 0, sizeof *o);
    ds_status cs = check_target(path, force, &st, &exists, &lst, &dangling, e);
    if (cs != DS_OK)
        return cs;
    snprintf(o->path, sizeof o->path, "%s", path);
    if (dangling) {
        /* with --force the link itself is replaced */
        o->replace = 1;
        o->dev = lst.st_dev;
        o->ino = lst.st_ino;
    }
    if (exists) {
        o->replace = 1;
        o->dev = st.st_dev;
        o->ino = st.st_ino;
        /* replacing a symbolic link writes its target, so the link stays */
        char *real = realpath(path, NULL);
        if (real) {
            if (strlen(real) < sizeof o->path)
                snprintf(o->path, sizeof o->path, "%s", real);
            free(real);
        }
    }
    snprintf(o->tmp, sizeof o->tmp, "%s.XXXXXX", o->path);
    int fd = guarded_mkstemp(o);
    if (fd < 0) {
        int err = errno;
        o->tmp[0] = '\0';
        return diag_fail(e, DS_ERR_IO, "%s: %s", path, strerror(err));
    }
    /* mkstemp makes the file 0600; give it the mode a plain fopen would,
     * or the mode of the file it replaces */
    mode_t mode;
    if (exists) {
        mode = st.st_mode & 07777;
    } else {
        mode_t mask = umask(077);
        umask(mask);
        mode = 0666 & ~mask;
    }
    if (fchmod(fd, mode) != 0 || !(o->fp = fdopen(fd, "w"))) {
        int err = errno;
        close(fd);
        unlink(o->tmp);
        guard_release(o);
        o->tmp[0] = '\0';
        return diag_fail(e, DS_ERR_IO, "%s: %s", path, strerror(err));
    }
    return DS_OK;
}

/* Make a rename durable: fsync the folder (best effort). */
static void sync_folder(const char *path)
{
    const char *slash = strrchr(path, '/');
    char dir[1024];
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash == path ? 1 : slash - path), path);
    else
        snprintf(dir, sizeof dir, ".");
    int dfd = open(dir, O_RDONLY);
    if (dfd >= 0) {
        (void)fsync(dfd);
        close(dfd);
    }
}

/* Move TMP to the new name PATH without replacing anything: link() fails
 * with EEXIST if PATH exists by now.  Where hard links are not supported,
 * renameat2(RENAME_NOREPLACE) does the same.  Returns 0 or an errno. */
static int move_noreplace(const char *tmp, const char *path)
{
    if (link(tmp, path) == 0) {
        unlink(tmp);
        return 0;
    }
    int err = errno;
#ifdef RENAME_NOREPLACE
    if (err == EPERM || err == EOPNOTSUPP || err == ENOSYS || err == EMLINK || err == EXDEV) {
        if (renameat2(AT_FDCWD, tmp, AT_FDCWD, path, RENAME_NOREPLACE) == 0)
            return 0;
        err = errno;
    }
#endif
    return err;
}

ds_status outfile_commit(outfile *o, diag *e)
{
    int err = 0;
    const char *why = NULL;
    if (!o->fp)
        return diag_fail(e, DS_ERR_IO, "%s: not open", o->path);
    errno = 0;
    if (fflush(o->fp) != 0 || ferror(o->fp) || fsync(fileno(o->fp)) != 0)
        err = errno ? errno : EIO;
    if (fclose(o->fp) != 0 && !err)
        err = errno;
    o->fp = NULL;
    if (!err && o->replace) {
        /* still the file that was checked at open? */
        struct stat st;
        int there = lstat(o->path, &st) == 0;
        int same = there && st.st_dev == o->dev && st.st_ino == o->ino;
        /* a link whose target realpath() could not name: the target counts */
        if (!same && there && S_ISLNK(st.st_mode) && stat(o->path, &st) == 0)
            same = st.st_dev == o->dev && st.st_ino == o->ino;
        if (!same)
            why = "was replaced by another file while this one was written; not overwritten";
        else if (rename(o->tmp, o->path) != 0)
            err = errno;
    } else if (!err) {
        err = move_noreplace(o->tmp, o->path);
        if (err == EEXIST) {
            err = 0;
            why = "appeared while this file was written (another program or output wrote it); "
                  "not overwritten";
        }
    }
    if (err || why) {
        unlink(o->tmp);
        guard_release(o);
        o->tmp[0] = '\0';
        if (why)
            return diag_fail(e, DS_ERR_IO, "%s: %s", o->path, why);
        return diag_fail(e, DS_ERR_IO, "%s: %s", o->path, strerror(err));
    }
    guard_release(o);
    o->tmp[0] = '\0';
    sync_folder(o->path);
    return DS_OK;
}

void outfile_abort(outfile *o)
{
    if (o->fp) {
        fclose(o->fp);
        o->fp = NULL;
    }
    if (o->tmp[0]) {
        unlink(o->tmp);
        guard_release(o);
        o->tmp[0] = '\0';
    }
}

/* Where PATH leads: the file's device and inode when it exists (*NAME
 * empty), else its folder's and its last name (following symbolic links
 * that lead nowhere).  Returns -1 when neither can be found. */
static int identity(const char *path, dev_t *dev, ino_t *ino, char *name, size_t len)
{
    struct stat st;
    char cur[PATH_MAX], link[PATH_MAX];
    if (stat(path, &st) == 0) {
        *dev = st.st_dev;
        *ino = st.st_ino;
        name[0] = '\0';
        return 0;
    }
    if (strlen(path) >= sizeof cur)
        return -1;
    snprintf(cur, sizeof cur, "%s", path);
    for (int hop = 0; hop < 40; hop++) {
        ssize_t n = readlink(cur, link, sizeof link - 1);
        if (n < 0)
            break;
        link[n] = '\0';
        const char *slash = strrchr(cur, '/');
        char next[PATH_MAX];
        int w;
        if (link[0] == '/' || !slash)
            w = snprintf(next, sizeof next, "%s", link);
        else
            w = snprintf(next, sizeof next, "%.*s/%s", (int)(slash - cur), cur, link);
        if (w < 0 || (size_t)w >= sizeof next)
            return -1;
        memcpy(cur, next, (size_t)w + 1);
    }
    const char *slash = strrchr(cur, '/');
    char dir[PATH_MAX];
    const char *base = slash ? slash + 1 : cur;
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash == cur ? 1 : slash - cur) : 1, slash ? cur : ".");
    if (stat(dir, &st) != 0)
        return -1;
    size_t bl = strlen(base);
    if (bl >= len)
        return -1;
    *dev = st.st_dev;
    *ino = st.st_ino;
    memcpy(name, base, bl + 1);
    return 0;
}

int outfile_same_target(const char *a, const char *b)
{
    dev_t da, db;
    ino_t ia, ib;
    char na[NAME_MAX + 1], nb[NAME_MAX + 1];
    if (identity(a, &da, &ia, na, sizeof na) != 0 || identity(b, &db, &ib, nb, sizeof nb) != 0)
        return strcmp(a, b) == 0;
    return da == db && ia == ib && strcmp(na, nb) == 0;
}

ds_status outfile_check_distinct(const outfile_name *names, size_t n, diag *e)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; names[i].path && j < n; j++) {
            const outfile_name *a = &names[i], *b = &names[j];
            if (!b->path || !outfile_same_target(a->path, b->path))
                continue;
            return diag_fail(e, DS_ERR_INPUT, "%s %s and %s %s name the same file; nothing written", a->option,
                             a->note ? a->note : a->path, b->option, b->note ? b->note : b->path);
        }
    return DS_OK;
}

ds_status outfile_failed(const outfile *o, ds_status st, diag *e)
{
    char msg[sizeof e->msg];
    /* a writer on O's stream knows no path: its message never names it */
    if (st != DS_ERR_IO)
        return st; /* not a write error */
    snprintf(msg, sizeof msg, "%s", e->msg[0] ? e->msg : "write error");
    diag_fail(e, st, "%s: %s", o->path, msg);
    return st;
}

int outfile_fingerprint(const char *path, unsigned long long *fp)
{
    FILE *f = fopen(path, "rb");
    unsigned char buf[8192];
    unsigned long long h = 14695981039346656037ULL, n = 0;
    size_t got;
    if (!f)
        return -1;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0) {
        for (size_t k = 0; k < got; k++)
            h = (h ^ buf[k]) * 1099511628211ULL;
        n += got;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad)
        return -1;
    *fp = h ^ (n * 0x9E3779B97F4A7C15ULL);
    return 0;
}

/* outfile: atomic file replacement (see include/outfile.h). */
#ifndef _XOPEN_SOURCE
#define _XOPEN_SOURCE 700 /* realpath(); the ncursesw flags may already set it */
#endif

#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

ds_status outfile_open(outfile *o, const char *path, int force, diag *e)
{
    struct stat st;
    memset(o, 0, sizeof *o);
    if (strlen(path) >= sizeof o->path)
        return diag_fail(e, DS_ERR_INPUT, "%.60s...: path too long", path);
    snprintf(o->path, sizeof o->path, "%s", path);
    int exists = stat(path, &st) == 0;
    if (exists && !S_ISREG(st.st_mode))
        return diag_fail(e, DS_ERR_IO, "%s: not a regular file; not replaced", path);
    if (exists && !force)
        return diag_fail(e, DS_ERR_IO, "%s: exists; use --force to overwrite", path);
    /* replacing a symbolic link writes its target, so the link stays */
    char *real = exists ? realpath(path, NULL) : NULL;
    if (real) {
        if (strlen(real) < sizeof o->path)
            snprintf(o->path, sizeof o->path, "%s", real);
        free(real);
    }
    snprintf(o->tmp, sizeof o->tmp, "%s.XXXXXX", o->path);
    int fd = mkstemp(o->tmp);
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

ds_status outfile_commit(outfile *o, diag *e)
{
    int err = 0;
    if (!o->fp)
        return diag_fail(e, DS_ERR_IO, "%s: not open", o->path);
    errno = 0;
    if (fflush(o->fp) != 0 || ferror(o->fp) || fsync(fileno(o->fp)) != 0)
        err = errno ? errno : EIO;
    if (fclose(o->fp) != 0 && !err)
        err = errno;
    o->fp = NULL;
    if (!err && rename(o->tmp, o->path) != 0)
        err = errno;
    if (err) {
        unlink(o->tmp);
        o->tmp[0] = '\0';
        return diag_fail(e, DS_ERR_IO, "%s: %s", o->path, strerror(err));
    }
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
        o->tmp[0] = '\0';
    }
}

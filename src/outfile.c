/* outfile: atomic file replacement (see include/outfile.h). */
#include "outfile.h"

#include <errno.h>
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
    if (!force && stat(path, &st) == 0)
        return diag_fail(e, DS_ERR_INPUT, "%s: exists; use --force to overwrite", path);
    snprintf(o->tmp, sizeof o->tmp, "%s.XXXXXX", path);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        int err = errno;
        o->tmp[0] = '\0';
        return diag_fail(e, DS_ERR_IO, "%s: cannot write: %s", path, strerror(err));
    }
    /* mkstemp makes the file 0600; a design file is ordinary data */
    mode_t mask = umask(0);
    umask(mask);
    (void)fchmod(fd, 0666 & ~mask);
    o->fp = fdopen(fd, "w");
    if (!o->fp) {
        int err = errno;
        close(fd);
        unlink(o->tmp);
        o->tmp[0] = '\0';
        return diag_fail(e, DS_ERR_IO, "%s: cannot write: %s", path, strerror(err));
    }
    return DS_OK;
}

ds_status outfile_commit(outfile *o, diag *e)
{
    int err = 0;
    if (!o->fp)
        return diag_fail(e, DS_ERR_IO, "%s: not open", o->path);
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
        return diag_fail(e, DS_ERR_IO, "%s: cannot write: %s", o->path, strerror(err));
    }
    o->tmp[0] = '\0';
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

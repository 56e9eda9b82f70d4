/* SPDX-License-Identifier: MIT */
/* test_outfile: the atomic writer: a new target is committed without
 * replacing anything, an existing one only with force and only if it is
 * still the file checked; symbolic links and the process's own outputs;
 * the same-file test by device and inode. */
#include "testutil.h"
#include "outfile.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[256];

static const char *in_dir(const char *rel)
{
    static char buf[8][512];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, rel);
    return buf[k];
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static const char *slurp(const char *path)
{
    static char buf[4096];
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

/* Files in DIR (temporary files included). */
static int entries(void)
{
    int n = 0;
    DIR *dp = opendir(dir);
    struct dirent *de;
    assert_non_null(dp);
    while ((de = readdir(dp)) != NULL)
        if (de->d_name[0] != '.')
            n++;
    closedir(dp);
    return n;
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/deploysim-test-outfile-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    DIR *dp = opendir(dir);
    struct dirent *de;
    while (dp && (de = readdir(dp)) != NULL)
        if (de->d_name[0] != '.')
            unlink(in_dir(de->d_name));
    if (dp)
        closedir(dp);
    rmdir(dir);
    return 0;
}

static void outfile_commits_a_new_file(void **state)
{
    (void)state;
    outfile o;
    diag e = { "" };
    const char *p = in_dir("new.txt");
    assert_int_equal(outfile_open(&o, p, 0, &e), DS_OK);
    fputs("hello\n", o.fp);
    assert_int_equal(outfile_commit(&o, &e), DS_OK);
    assert_string_equal(slurp(p), "hello\n");
    assert_int_equal(entries(), 1);
    unlink(p);
}

static void outfile_refuses_a_target_that_appeared_after_the_check(void **state)
{
    (void)state;
    outfile o;
    diag e = { "" };
    const char *p = in_dir("late.txt");
    for (int force = 0; force <= 1; force++) {
        unlink(p);
        assert_int_equal(outfile_open(&o, p, force, &e), DS_OK);
        fputs("mine\n", o.fp);
        put(p, "theirs\n"); /* another writer got there first */
        assert_int_equal(outfile_commit(&o, &e), DS_ERR_IO);
        assert_non_null(strstr(e.msg, "appeared while this file was written"));
        assert_string_equal(slurp(p), "theirs\n");
        assert_int_equal(entries(), 1); /* no temporary file left */
    }
    unlink(p);
}

static void outfile_with_force_refuses_a_target_replaced_meanwhile(void **state)
{
    (void)state;
    outfile o;
    diag e = { "" };
    const char *p = in_dir("swap.txt"), *q = in_dir("other.txt");
    put(p, "old\n");
    assert_int_equal(outfile_open(&o, p, 1, &e), DS_OK);
    fputs("new\n", o.fp);
    put(q, "swapped in\n");
    assert_int_equal(rename(q, p), 0);
    assert_int_equal(outfile_commit(&o, &e), DS_ERR_IO);
    assert_non_null(strstr(e.msg, "was replaced by another file"));
    assert_string_equal(slurp(p), "swapped in\n");
    assert_int_equal(outfile_open(&o, p, 1, &e), DS_OK);
    fputs("new\n", o.fp);
    assert_int_equal(outfile_commit(&o, &e), DS_OK);
    assert_string_equal(slurp(p), "new\n");
    assert_int_equal(entries(), 1);
    unlink(p);
}

static void outfile_takes_dangling_links_and_loops_for_existing_files(void **state)
{
    (void)state;
    outfile o;
    diag e = { "" };
    const char *dangling = in_dir("dangling"), *l1 = in_dir("loop1"), *l2 = in_dir("loop2");
    assert_int_equal(symlink("nowhere", dangling), 0);
    assert_int_equal(symlink("loop2", l1), 0);
    assert_int_equal(symlink("loop1", l2), 0);
    assert_int_equal(outfile_open(&o, dangling, 0, &e), DS_ERR_IO);
    assert_non_null(strstr(e.msg, "exists (a symbolic link to a missing file); use --force"));
    assert_int_equal(outfile_open(&o, l1, 0, &e), DS_ERR_IO);
    assert_non_null(strstr(e.msg, "exists (a symbolic link loop); use --force"));
    struct stat st;
    assert_int_equal(lstat(dangling, &st), 0);
    assert_true(S_ISLNK(st.st_mode)); /* untouched */
    /* with force the link itself is replaced by the file */
    assert_int_equal(outfile_open(&o, dangling, 1, &e), DS_OK);
    fputs("x\n", o.fp);
    assert_int_equal(outfile_commit(&o, &e), DS_OK);
    assert_int_equal(lstat(dangling, &st), 0);
    assert_true(S_ISREG(st.st_mode));
    unlink(dangling);
    unlink(l1);
    unlink(l2);
    assert_int_equal(entries(), 0);
}

static void outfile_refuses_the_processs_own_standard_output_even_with_force(void **state)
{
    (void)state;
    outfile o;
    diag e = { "" };
    const char *p = in_dir("so.txt");
    put(p, "results\n");
    fflush(stdout);
    int saved = dup(STDOUT_FILENO), fd = open(p, O_WRONLY | O_APPEND);
    assert_true(saved >= 0 && fd >= 0);
    dup2(fd, STDOUT_FILENO);
    ds_status st = outfile_open(&o, "/dev/stdout", 1, &e);
    ds_status st2 = outfile_open(&o, p, 1, &e);
    dup2(saved, STDOUT_FILENO);
    close(saved);
    close(fd);
    assert_int_equal(st, DS_ERR_IO);
    assert_int_equal(st2, DS_ERR_IO);
    assert_non_null(strstr(e.msg, "is this program's own standard output; not replaced"));
    assert_string_equal(slurp(p), "results\n");
    unlink(p);
}

static void outfile_same_target_compares_files_not_names(void **state)
{
    (void)state;
    char cwd[1024], rel[600];
    assert_non_null(getcwd(cwd, sizeof cwd));
    /* not existing yet: the same name in the same folder */
    assert_int_equal(chdir(dir), 0);
    assert_true(outfile_same_target("out.cfg", "./out.cfg"));
    assert_true(outfile_same_target("out.cfg", in_dir("out.cfg")));
    assert_false(outfile_same_target("out.cfg", "out2.cfg"));
    /* a dangling link leads to the name it names */
    assert_int_equal(symlink("out.cfg", "link.cfg"), 0);
    assert_true(outfile_same_target("link.cfg", "out.cfg"));
    /* existing: device and inode, through links and hard links */
    put(in_dir("out.cfg"), "x\n");
    assert_int_equal(link("out.cfg", "hard.cfg"), 0);
    assert_true(outfile_same_target("link.cfg", "hard.cfg"));
    snprintf(rel, sizeof rel, "../%s/out.cfg", strrchr(dir, '/') + 1);
    assert_true(outfile_same_target(rel, "out.cfg"));
    assert_false(outfile_same_target("out.cfg", "other.cfg"));
    unlink("link.cfg");
    unlink("hard.cfg");
    unlink("out.cfg");
    assert_int_equal(chdir(cwd), 0);
}

/* Several processes commit one new name at once: exactly one wins. */
static void outfile_of_concurrent_writers_exactly_one_wins(void **state)
{
    (void)state;
    const char *p = in_dir("race.txt");
    enum { N = 8 };
    int go[2];
    pid_t pid[N];
    assert_int_equal(pipe(go), 0);
    for (int k = 0; k < N; k++) {
        pid[k] = fork();
        assert_true(pid[k] >= 0);
        if (pid[k] == 0) {
            outfile o;
            diag e = { "" };
            char c;
            close(go[1]);
            if (outfile_open(&o, p, 0, &e) != DS_OK)
                _exit(3);
            fprintf(o.fp, "writer %d\n", k);
            /* all open before any commits: EOF once the parent closes */
            if (read(go[0], &c, 1) < 0)
                _exit(4);
            _exit(outfile_commit(&o, &e) == DS_OK ? 0 : 2);
        }
    }
    close(go[0]);
    usleep(200000);
    close(go[1]);
    int won = 0, lost = 0;
    for (int k = 0; k < N; k++) {
        int status;
        assert_int_equal(waitpid(pid[k], &status, 0), pid[k]);
        assert_true(WIFEXITED(status));
        won += WEXITSTATUS(status) == 0;
        lost += WEXITSTATUS(status) == 2;
    }
    assert_int_equal(won, 1);
    assert_int_equal(lost, N - 1);
    assert_non_null(strstr(slurp(p), "writer "));
    assert_int_equal(entries(), 1);
    unlink(p);
}

static volatile sig_atomic_t g_caught;
static void flag(int sig)
{
    g_caught = sig;
}

/* A child opens three outputs in DIR, writes, and raises SIG with its
 * action set to HOW (SIG_DFL, SIG_IGN or a handler of its own); then it
 * commits the first and aborts the others if it is still alive.  Returns
 * the child's wait status. */
static int child_raises(int sig, void (*how)(int))
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        struct rlimit no_core = { 0, 0 };
        setrlimit(RLIMIT_CORE, &no_core);
        signal(sig, how);
        outfile o[3];
        diag e = { "" };
        const char *names[3] = { "a.md", "a-deployment.svg", "t.csv" };
        for (int k = 0; k < 3; k++) {
            if (outfile_open(&o[k], in_dir(names[k]), 0, &e) != DS_OK)
                _exit(3);
            fputs("half a file\n", o[k].fp);
        }
        raise(sig);
        if (how == flag && g_caught != sig)
            _exit(4); /* the program's own handler was not kept */
        int ok = outfile_commit(&o[0], &e) == DS_OK;
        outfile_abort(&o[1]);
        outfile_abort(&o[2]);
        _exit(ok ? 0 : 5);
    }
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    return status;
}

static void outfile_a_signal_with_its_default_action_removes_every_temporary_file(void **state)
{
    (void)state;
    const int sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT };
    for (size_t k = 0; k < 4; k++) {
        int status = child_raises(sigs[k], SIG_DFL);
        assert_true(WIFSIGNALED(status));
        assert_int_equal(WTERMSIG(status), sigs[k]);
        assert_int_equal(entries(), 0); /* no NAME.XXXXXX left */
    }
}

static void outfile_an_ignored_or_handled_signal_is_left_to_the_program(void **state)
{
    (void)state;
    /* nohup: SIGHUP ignored stays ignored; the run finishes and commits */
    int status = child_raises(SIGHUP, SIG_IGN);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    assert_int_equal(entries(), 1);
    unlink(in_dir("a.md"));
    /* a handler of the program's own (progress.c's Ctrl-C, the screen's) is
     * kept: it ends through the normal path */
    status = child_raises(SIGINT, flag);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    assert_int_equal(entries(), 1);
    unlink(in_dir("a.md"));
}

static void outfile_check_distinct_names_both_options_of_one_file(void **state)
{
    (void)state;
    diag e = { "" };
    char a[600], b[600];
    snprintf(a, sizeof a, "%s/./r.md", dir);
    snprintf(b, sizeof b, "%s/r.md", dir);
    outfile_name same[3] = { { "--export", a, NULL }, { "--trajectory", NULL, NULL }, { "--report", b, NULL } };
    assert_int_equal(outfile_check_distinct(same, 3, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "--export"));
    assert_non_null(strstr(e.msg, "--report"));
    assert_non_null(strstr(e.msg, "name the same file"));
    outfile_name fig[2] = { { "--plot", b, NULL }, { "--report", a, "r.md's figure r.md" } };
    assert_int_equal(outfile_check_distinct(fig, 2, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "--report r.md's figure r.md"));
    snprintf(b, sizeof b, "%s/s.md", dir);
    outfile_name other[2] = { { "--export", a, NULL }, { "--report", b, NULL } };
    assert_int_equal(outfile_check_distinct(other, 2, &e), DS_OK);
    assert_int_equal(entries(), 0); /* nothing written by the check */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(outfile_commits_a_new_file),
        cmocka_unit_test(outfile_refuses_a_target_that_appeared_after_the_check),
        cmocka_unit_test(outfile_with_force_refuses_a_target_replaced_meanwhile),
        cmocka_unit_test(outfile_takes_dangling_links_and_loops_for_existing_files),
        cmocka_unit_test(outfile_refuses_the_processs_own_standard_output_even_with_force),
        cmocka_unit_test(outfile_same_target_compares_files_not_names),
        cmocka_unit_test(outfile_of_concurrent_writers_exactly_one_wins),
        cmocka_unit_test(outfile_a_signal_with_its_default_action_removes_every_temporary_file),
        cmocka_unit_test(outfile_an_ignored_or_handled_signal_is_left_to_the_program),
        cmocka_unit_test(outfile_check_distinct_names_both_options_of_one_file),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}

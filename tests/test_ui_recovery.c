/* SPDX-License-Identifier: MIT */
/* test_ui_recovery: the screen's recovery file is one per session, names
 * its design, is offered to that design only, is never written through a
 * symbolic link and says why when it cannot be written. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "design_read.h"
#include "ui_recovery.h"

static char g_dir[] = "/tmp/deploysim-recovery-XXXXXX";

static void load(design *d, const char *path)
{
    diag e = { "" };
    design_init(d);
    if (design_load(d, path, &e) != DS_OK)
        fail_msg("%s", e.msg);
}

static int setup(void **state)
{
    (void)state;
    strcpy(g_dir, "/tmp/deploysim-recovery-XXXXXX");
    if (!mkdtemp(g_dir))
        return -1;
    setenv("XDG_STATE_HOME", g_dir, 1);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void two_sessions_get_two_files_each_naming_its_design(void **state)
{
    (void)state;
    ui_recovery a, b;
    design d;
    diag e = { "" };
    char buf[1200], line[1200];
    load(&d, "configs/default.cfg");
    assert_int_equal(ui_recovery_init(&a, "configs/default.cfg", 1000000000, 101), 0);
    assert_int_equal(ui_recovery_init(&b, "configs/default.cfg", 1000000000, 102), 0);
    assert_string_not_equal(a.path, b.path);
    assert_non_null(strstr(a.path, "recovery-default-20010909T014640Z-101.cfg"));
    assert_int_equal(ui_recovery_write(&a, &d, &e), DS_OK);
    assert_int_equal(ui_recovery_write(&b, &d, &e), DS_OK);
    /* the header names the design by its absolute path */
    FILE *f = fopen(a.path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    char *real = realpath("configs/default.cfg", NULL);
    snprintf(buf, sizeof buf, "%s%s\n", UI_RECOVERY_HEADER, real);
    assert_string_equal(line, buf);
    /* and it loads back as the design */
    design back;
    load(&back, a.path);
    assert_memory_equal(back.num, d.num, sizeof d.num);
    /* folder 0700 */
    struct stat st;
    assert_int_equal(stat(a.dir, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0700);
    /* a later session of the same design lists both, every time, and
       not its own; another design none */
    static ui_recovery_name names[UI_RECOVERY_LIST_MAX];
    ui_recovery c, other;
    ui_recovery_init(&c, "configs/default.cfg", 1000000100, 103);
    for (int again = 0; again < 2; again++) {
        assert_int_equal(ui_recovery_list(&c, names, UI_RECOVERY_LIST_MAX), 2);
        assert_true(strcmp(names[0].path, a.path) == 0 || strcmp(names[0].path, b.path) == 0);
        assert_true(strcmp(names[1].path, a.path) == 0 || strcmp(names[1].path, b.path) == 0);
        assert_string_not_equal(names[0].path, names[1].path);
    }
    assert_int_equal(ui_recovery_list(&a, names, UI_RECOVERY_LIST_MAX), 1);
    assert_string_equal(names[0].path, b.path);
    ui_recovery_init(&other, "configs/paper-table1.cfg", 1000000100, 104);
    assert_int_equal(ui_recovery_list(&other, names, UI_RECOVERY_LIST_MAX), 0);
    /* the design each names; written back, one is removed and the other
       still listed; a file that is not a recovery file is never removed */
    assert_int_equal(ui_recovery_design_of(a.path, buf, sizeof buf), 1);
    assert_string_equal(buf, real);
    assert_int_equal(ui_recovery_design_of("configs/default.cfg", buf, sizeof buf), 0);
    assert_int_equal(ui_recovery_remove("configs/default.cfg"), -1);
    assert_int_equal(access("configs/default.cfg", R_OK), 0);
    assert_int_equal(ui_recovery_remove(a.path), 0);
    assert_int_equal(ui_recovery_list(&c, names, UI_RECOVERY_LIST_MAX), 1);
    assert_string_equal(names[0].path, b.path);
    free(real);
}

static void a_symbolic_link_at_the_name_is_refused_and_its_target_untouched(void **state)
{
    (void)state;
    ui_recovery r;
    design d;
    diag e = { "" };
    char target[300];
    load(&d, "configs/default.cfg");
    ui_recovery_init(&r, "configs/default.cfg", 1000000000, 201);
    mkdir(r.dir, 0700);
    snprintf(target, sizeof target, "%s/victim", g_dir);
    FILE *f = fopen(target, "w");
    fputs("precious\n", f);
    fclose(f);
    assert_int_equal(symlink(target, r.path), 0);
    assert_int_not_equal(ui_recovery_write(&r, &d, &e), DS_OK);
    assert_non_null(strstr(e.msg, r.path));
    char line[64] = "";
    f = fopen(target, "r");
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    assert_string_equal(line, "precious\n");
}

static void an_unwritable_place_says_why(void **state)
{
    (void)state;
    ui_recovery r;
    design d;
    diag e = { "" };
    char file[300];
    load(&d, "configs/default.cfg");
    /* the state folder's place is a file: nothing can be made there */
    snprintf(file, sizeof file, "%s/blocked", g_dir);
    FILE *f = fopen(file, "w");
    fclose(f);
    setenv("XDG_STATE_HOME", file, 1);
    ui_recovery_init(&r, NULL, 1000000000, 301);
    assert_int_not_equal(ui_recovery_write(&r, &d, &e), DS_OK);
    assert_non_null(strstr(e.msg, "blocked"));
    /* an XDG_STATE_HOME too long for the folder's name: no name (never a
     * cut one, another folder), and the write says which variable */
    char longdir[896];
    memset(longdir, 'a', sizeof longdir - 1);
    longdir[0] = '/';
    longdir[sizeof longdir - 1] = '\0';
    setenv("XDG_STATE_HOME", longdir, 1);
    assert_int_equal(ui_recovery_init(&r, NULL, 1000000000, 303), -2);
    assert_string_equal(r.path, "");
    assert_int_not_equal(ui_recovery_write(&r, &d, &e), DS_OK);
    assert_non_null(strstr(e.msg, "XDG_STATE_HOME: 895 characters"));
    /* no HOME and no XDG_STATE_HOME: no name, and the write says so */
    char *home = getenv("HOME") ? strdup(getenv("HOME")) : NULL;
    unsetenv("XDG_STATE_HOME");
    unsetenv("HOME");
    assert_int_equal(ui_recovery_init(&r, NULL, 1000000000, 302), -1);
    assert_int_not_equal(ui_recovery_write(&r, &d, &e), DS_OK);
    assert_non_null(strstr(e.msg, "HOME"));
    if (home)
        setenv("HOME", home, 1);
    free(home);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(two_sessions_get_two_files_each_naming_its_design, setup, teardown),
        cmocka_unit_test_setup_teardown(a_symbolic_link_at_the_name_is_refused_and_its_target_untouched, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(an_unwritable_place_says_why, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_install: make install into a temporary prefix; the installed program
# finds its default design and presets in share/deploysim from anywhere.
. tests/tap.sh
# make install with ARGS and nothing of a make that runs this test (make
# check, or debian/rules' dh_auto_test with ZSHCOMPDIR=...vendor-completions):
# make hands its command line on in MAKEFLAGS (MAKEOVERRIDES, MFLAGS) and
# exports those variables, and the Makefile's ?= install paths would take
# them from the environment.  The user's CC and CFLAGS stay; with no CFLAGS
# of the user's the build is -O0 (what it installs is the test, not its
# speed: a third of the -O2 build's time).
install_into() {
    (unset MAKEFLAGS MAKEOVERRIDES MFLAGS MAKELEVEL DESTDIR BASHCOMPDIR ZSHCOMPDIR
     exec make -s -j2 install BUILD="$T/build" PROG="$T/deploysim" SAN= CFLAGS="${CFLAGS--O0 -g}" "$@") >"$T/log" 2>&1
}
if install_into PREFIX="$T/usr"; then
    ok "make_install_into_a_prefix"
else no "make_install_into_a_prefix" "$(tail -5 "$T/log")"; exit 0; fi
for f in bin/deploysim share/man/man1/deploysim.1 share/deploysim/default.cfg \
         share/deploysim/motors/faulhaber-2232u012sr.cfg share/deploysim/gearheads/faulhaber-22-7-159.cfg \
         share/bash-completion/completions/deploysim share/zsh/site-functions/_deploysim; do
    [ -e "$T/usr/$f" ] || missing="$missing $f"
done
if [ -z "$missing" ]; then ok "install_puts_binary_man_page_designs_presets_and_completion_in_place"
else no "install_puts_binary_man_page_designs_presets_and_completion_in_place" "missing:$missing"; fi
# as the Debian package installs: staged in DESTDIR, zsh completion in the
# ZSHCOMPDIR given (the build above is reused: the same share directory)
S=$T/stage$T/usr
if ! install_into PREFIX="$T/usr" DESTDIR="$T/stage" ZSHCOMPDIR="$T/usr/share/zsh/vendor-completions"; then
    no "destdir_and_zshcompdir_are_honoured" "$(tail -5 "$T/log")"
elif [ -x "$S/bin/deploysim" ] && [ -e "$S/share/zsh/vendor-completions/_deploysim" ] &&
     [ -e "$S/share/bash-completion/completions/deploysim" ] && [ ! -e "$S/share/zsh/site-functions" ]; then
    ok "destdir_and_zshcompdir_are_honoured"
else no "destdir_and_zshcompdir_are_honoured" "$(cd "$T/stage" && find . -name '*deploysim' | sort)"; fi
out=$(cd / && HOME="$T" XDG_CONFIG_HOME= "$T/usr/bin/deploysim" --batch --format json 2>&1)
if printf '%s' "$out" | grep -q '"deployed":true' && printf '%s' "$out" | grep -q 'preset faulhaber-2232u012sr'; then
    ok "installed_program_runs_the_default_design_from_share"
else no "installed_program_runs_the_default_design_from_share" "$out"; fi
if (cd / && HOME="$T" "$T/usr/bin/deploysim" --list-presets motor 2>&1) | grep -q "$T/usr/share/deploysim/motors\|maxon-re25-118752"; then
    ok "installed_program_lists_the_installed_presets"
else no "installed_program_lists_the_installed_presets"; fi
if grep -q "$T/usr/share/deploysim" "$T/usr/share/man/man1/deploysim.1"; then ok "installed_man_page_names_the_share_directory"
else no "installed_man_page_names_the_share_directory"; fi
# the search path: $XDG_CONFIG_DIRS in order (relative entries ignored),
# /etc/xdg without it; a source tree's configs/ before the installed share
P=$T/usr/bin/deploysim
mkdir -p "$T/site1/deploysim/motors" "$T/site2/deploysim/motors"
sed 's/^name = .*/name = "site one";/' configs/motors/maxon-re25-118752.cfg >"$T/site1/deploysim/motors/site-motor.cfg"
sed 's/^name = .*/name = "site two";/' configs/motors/maxon-re25-118752.cfg >"$T/site2/deploysim/motors/site-motor.cfg"
out=$(cd / && HOME="$T" XDG_CONFIG_DIRS="rel/dir:$T/site1:$T/site2" "$P" --list-presets motor --format json 2>&1)
case $out in
*'"name":"site-motor","kind":"motor","path":"'"$T"'/site1/deploysim/motors/site-motor.cfg"'*)
    ok "xdg_config_dirs_are_searched_in_order" ;;
*) no "xdg_config_dirs_are_searched_in_order" "$(printf '%s\n' "$out" | grep site)" ;;
esac
out=$(cd / && HOME="$T" XDG_CONFIG_DIRS= "$P" --batch --set motor=nonesuch 2>&1)
case $out in
*"/etc/xdg/deploysim/motors"*) ok "without_xdg_config_dirs_etc_xdg_is_searched" ;;
*) no "without_xdg_config_dirs_etc_xdg_is_searched" "$out" ;;
esac
# $T/deploysim is the build's program (SHAREDIR $T/usr/share/deploysim);
# with configs/ beside it, it runs from a tree
sed 's/terminal_resistance = "4.09 ohm"/terminal_resistance = "9.99 ohm"/' configs/motors/faulhaber-2232u012sr.cfg \
    >"$T/usr/share/deploysim/motors/faulhaber-2232u012sr.cfg"
ln -s "$(pwd)/configs" "$T/configs"
tree=$(cd / && HOME="$T" "$T/deploysim" --list-presets motor --format json 2>&1 | grep '"name":"faulhaber-2232u012sr"')
inst=$(cd / && HOME="$T" "$P" --list-presets motor --format json 2>&1 | grep '"name":"faulhaber-2232u012sr"')
case "$tree|$inst" in
*'"path":"'"$T"'/configs/motors/'*'|'*'"terminal_resistance_ohm":9.99'*)
    ok "a_source_trees_presets_win_over_the_installed_share" ;;
*) no "a_source_trees_presets_win_over_the_installed_share" "$tree
$inst" ;;
esac
exit 0

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_keep: the screen keeps the user's work (issue 27), in a real
# terminal (tmux): w saves a change to a design with cases and tolerances,
# changing that line alone (item 1); w after picking a preset over a file
# that gives the motor's values (item 3), the comments written for the motor
# before marked (item 11); two sessions on one file: the
# second w asks (reload, overwrite, write elsewhere) instead of putting back
# its old values (item 4); values shown without binary noise (item 10).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
case "$D" in /*) ;; *) D="$(pwd)/$D" ;; esac
S="keep-$$"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
H="$T/home"
mkdir -p "$H"
cp configs/default.cfg configs/cases-example.cfg configs/ground-vs-orbit.cfg configs/paper-table1.cfg "$H/"
start() { # start SESSION FILE: the screen on FILE in a session of its own
    tmux new-session -d -s "$1" -x 110 -y 40 \
        "HOME='$H' LANG=C.UTF-8 NO_COLOR=1 XDG_STATE_HOME='$T/state-$1' '$D' '$2'; sleep 60"
    S=$1
    wait_for 'deploy [0-9]' >/dev/null
}
# write_own: w, Enter on the offered name (the design's own file)
write_own() {
    tmux send-keys -t "$S" w
    wait_for 'write to:' >/dev/null
    tmux send-keys -t "$S" Enter
}
# nudge_and_write KEY FROM TO: find KEY (group.name), check its info line
# reads FROM, nudge it up (Right) to TO, and write over the design's file
nudge_and_write() {
    tmux send-keys -t "$S" / "${1#*.}" Enter
    wait_for "^ $(printf '%s' "$1" | sed 's/\./\\./') = $2" >/dev/null
    tmux send-keys -t "$S" Right
    wait_for "^ $(printf '%s' "$1" | sed 's/\./\\./') = $3" >/dev/null
    write_own
    wait_for 'overwrite\?' >/dev/null
    tmux send-keys -t "$S" y
}
# lines_gone ORIG NEW: how many lines of ORIG are not in NEW (diff's)
lines_gone() { diff "$1" "$2" | grep -c '^<'; }

# ---- item 1: a file with cases and tolerances -------------------------------
start cases "$H/cases-example.cfg"
nudge_and_write requirements.deploy_time_max '2 s' '2\.02 s'
if wait_for 'wrote .*1 value changed|write failed' && grep -q 'wrote ' "$T/screen" &&
   [ "$(lines_gone configs/cases-example.cfg "$H/cases-example.cfg")" = 1 ] &&
   diff configs/cases-example.cfg "$H/cases-example.cfg" | grep -q '^>   deploy_time_max = "2.02 s";$'; then
    ok "w_saves_a_change_to_cases_example_changing_that_line_alone"
else no "w_saves_a_change_to_cases_example_changing_that_line_alone" "$(tail -n 4 "$T/screen"; diff configs/cases-example.cfg "$H/cases-example.cfg")"; fi
# R_ext: the file does not set it (default.cfg does): added at its end, the
# cases, tolerances, comments and @include as they were
tmux send-keys -t "$S" +
wait_for 'R_ext 51 ' >/dev/null
cp "$H/cases-example.cfg" "$T/before.cfg"
write_own
wait_for 'overwrite\?' >/dev/null
tmux send-keys -t "$S" y
if wait_for 'wrote .*1 value changed|write failed' && grep -q 'wrote ' "$T/screen" &&
   [ "$(lines_gone "$T/before.cfg" "$H/cases-example.cfg")" = 0 ] &&
   grep -q '^    external_resistance = "51 ohm";' "$H/cases-example.cfg" &&
   "$D" --batch "$H/cases-example.cfg" --worst-case >"$T/wc.txt" 2>&1 &&
   grep -q '^verdict: ' "$T/wc.txt" && grep -Eq '^ +51 +full' "$T/wc.txt"; then
    ok "w_adds_a_key_to_a_file_with_cases_keeping_them"
else no "w_adds_a_key_to_a_file_with_cases_keeping_them" "$(tail -n 4 "$T/screen"; diff "$T/before.cfg" "$H/cases-example.cfg"; head -n 5 "$T/wc.txt")"; fi
tmux kill-session -t "$S"

start ground "$H/ground-vs-orbit.cfg"
nudge_and_write panel.hinge_span '0\.1 m' '0\.101 m'
if wait_for 'wrote .*1 value changed|write failed' && grep -q 'wrote ' "$T/screen" &&
   [ "$(lines_gone configs/ground-vs-orbit.cfg "$H/ground-vs-orbit.cfg")" = 1 ] &&
   grep -q '^  hinge_span = "0.101 m";             # illustrative$' "$H/ground-vs-orbit.cfg"; then
    ok "w_saves_a_change_to_ground_vs_orbit_in_its_unit_with_its_comment"
else no "w_saves_a_change_to_ground_vs_orbit_in_its_unit_with_its_comment" "$(tail -n 4 "$T/screen"; diff configs/ground-vs-orbit.cfg "$H/ground-vs-orbit.cfg")"; fi
tmux kill-session -t "$S"

# ---- item 3: a preset picked over the paper's own values --------------------
start preset "$H/paper-table1.cfg"
# item 10: the paper's 18e-5 H is shown exactly without noise (0.00018 H,
# not 180.00000000000003 uH)
tmux send-keys -t "$S" / "inductance" Enter
if wait_for '^ motor\.inductance = ' && grep -q '^ motor\.inductance = 0\.00018 H  \[' "$T/screen"; then
    ok "a_value_is_shown_without_binary_noise"
else no "a_value_is_shown_without_binary_noise" "$(grep 'motor\.inductance' "$T/screen")"; fi
tmux send-keys -t "$S" m C-u r e 2 5 Enter
wait_for 'preset maxon-re25' >/dev/null
write_own
wait_for 'overwrite\?' >/dev/null
tmux send-keys -t "$S" y
if wait_for 'wrote |write failed' && grep -q 'wrote ' "$T/screen" &&
   grep -q 'preset = "maxon-re25-118752";' "$H/paper-table1.cfg" &&
   ! grep -q 'viscous_friction = "3.77e-7' "$H/paper-table1.cfg" &&
   "$D" --batch "$H/paper-table1.cfg" --format json 2>/dev/null | grep -q '"maxon RE 25 118752"\|deploy_time_s'; then
    ok "w_after_picking_a_preset_writes_what_the_preset_derives"
else no "w_after_picking_a_preset_writes_what_the_preset_derives" "$(tail -n 4 "$T/screen"; diff configs/paper-table1.cfg "$H/paper-table1.cfg")"; fi
# item 11: no comment written for the paper's motor is left beside the
# preset's values: each says the preset and what the line was and said; the
# heading, which names the paper's motor, gets a line saying it is replaced
if grep -q '^  terminal_resistance = "2.32 ohm";     # from preset maxon-re25-118752 (was "4.09 ohm": Table I: R = 4.09 ohm)$' "$H/paper-table1.cfg" &&
   grep -q '^# (deploysim: the motor is now preset maxon-re25-118752, "maxon RE 25 118752"; the lines above were written for the motor before it)$' "$H/paper-table1.cfg" &&
   ! grep -Eq ';  *# Table I: (R|L|k_e|k_t|J) = ' "$H/paper-table1.cfg" &&
   grep -q '^  ratio = 159;                          # Table I: n = 159:1$' "$H/paper-table1.cfg"; then
    ok "w_after_picking_a_preset_marks_the_comments_of_the_part_before"
else no "w_after_picking_a_preset_marks_the_comments_of_the_part_before" "$(diff configs/paper-table1.cfg "$H/paper-table1.cfg")"; fi
tmux kill-session -t "$S"

# ---- item 4: two sessions on one file ---------------------------------------
cp configs/paper-table1.cfg "$H/two.cfg"
start a "$H/two.cfg"
start b "$H/two.cfg"
S=a
tmux send-keys -t a + + +
wait_for 'R_ext 53 ' >/dev/null
write_own
wait_for 'overwrite\?' >/dev/null
tmux send-keys -t a y
wait_for 'wrote ' >/dev/null
grep -q 'external_resistance = "53 ohm"' "$H/two.cfg" || no "session_a_writes_53_ohm" "$(grep external "$H/two.cfg")"
# b changes another value and writes: asked, not silently back to 50 ohm
S=b
tmux send-keys -t b / "preload_angle" Enter
wait_for '^ spring\.preload_angle = 180 deg' >/dev/null
tmux send-keys -t b Right
wait_for '^ spring\.preload_angle = 181 deg' >/dev/null
write_own
if wait_for 'changed on disk since it was read|overwrite\?' &&
   grep -q 'changed on disk since it was read: r reload, o overwrite, e write elsewhere, Esc cancel (' "$T/screen" &&
   grep -q 'external_resistance = "53 ohm"' "$H/two.cfg"; then
    ok "a_file_written_by_another_session_is_not_written_over_silently"
else no "a_file_written_by_another_session_is_not_written_over_silently" "$(tail -n 3 "$T/screen")"; fi
# e: write elsewhere
tmux send-keys -t b e
wait_for 'write to:' >/dev/null
tmux send-keys -t b C-u "$H/b.cfg" Enter
if wait_for 'wrote ' && grep -q 'preload_angle = "181 deg"' "$H/b.cfg" &&
   grep -q 'external_resistance = "53 ohm"' "$H/two.cfg" && grep -q 'preload_angle = "180 deg"' "$H/two.cfg"; then
    ok "e_writes_elsewhere_and_leaves_the_file_as_the_other_session_wrote_it"
else no "e_writes_elsewhere_and_leaves_the_file_as_the_other_session_wrote_it" "$(tail -n 3 "$T/screen")"; fi
tmux kill-session -t b
# r: reload; u brings back this session's design
start c "$H/two.cfg"
S=a
tmux send-keys -t a +
wait_for 'R_ext 54 ' >/dev/null
write_own
wait_for 'overwrite\?' >/dev/null
tmux send-keys -t a y
wait_for 'wrote ' >/dev/null
S=c
tmux send-keys -t c -
wait_for 'R_ext 52 ' >/dev/null
write_own
wait_for 'changed on disk since it was read' >/dev/null
tmux send-keys -t c r
if wait_for 'reloaded .*two\.cfg' && wait_for 'R_ext 54 '; then ok "r_reloads_the_file_as_it_is_on_disk"
else no "r_reloads_the_file_as_it_is_on_disk" "$(tail -n 4 "$T/screen")"; fi
tmux send-keys -t c u
if wait_for 'R_ext 52 '; then ok "u_after_a_reload_brings_back_the_sessions_design"
else no "u_after_a_reload_brings_back_the_sessions_design" "$(tail -n 4 "$T/screen")"; fi
# the reloaded file is the one read now: w asks the usual question
write_own
if wait_for 'overwrite\?|changed on disk' && grep -q 'exists: overwrite?' "$T/screen"; then
    tmux send-keys -t c y
    wait_for 'wrote ' >/dev/null
    ok "after_a_reload_w_writes_without_the_changed_question"
else no "after_a_reload_w_writes_without_the_changed_question" "$(tail -n 3 "$T/screen")"; fi
# o: overwrite, as asked (a's file was written by c meanwhile)
S=a
tmux send-keys -t a +
wait_for 'R_ext 55 ' >/dev/null
write_own
wait_for 'changed on disk since it was read' >/dev/null
tmux send-keys -t a o
if wait_for 'wrote ' && grep -q 'external_resistance = "55 ohm"' "$H/two.cfg"; then ok "o_overwrites_when_asked"
else no "o_overwrites_when_asked" "$(tail -n 3 "$T/screen"; grep external "$H/two.cfg")"; fi
# ---- item 7: --case NAME opens the screen on that case ------------------
# the ground case of ground-vs-orbit, as --batch --case ground runs it; the
# title says so, and w asks where to write it (never over the nominal file)
want=$("$D" --batch "$H/ground-vs-orbit.cfg" --case ground --format csv 2>/dev/null | sed -n 2p | cut -d, -f5)
want=$(printf '%.5g' "$want")
cp "$H/ground-vs-orbit.cfg" "$T/gvo.cfg"
tmux new-session -d -s gcase -x 110 -y 40 \
    "HOME='$H' LANG=C.UTF-8 NO_COLOR=1 XDG_STATE_HOME='$T/state-gcase' '$D' '$H/ground-vs-orbit.cfg' --case ground; sleep 60"
S=gcase
if wait_for "deploy $want s" && grep -q "new design: case ground of $H/ground-vs-orbit.cfg" "$T/screen"; then
    ok "case_NAME_opens_the_screen_on_that_case_and_the_title_says_so"
else no "case_NAME_opens_the_screen_on_that_case_and_the_title_says_so" "want deploy $want s; $(head -n 2 "$T/screen"; tail -n 3 "$T/screen")"; fi
tmux send-keys -t gcase w
if wait_for 'write to:' && ! grep -q "write to: $H/ground-vs-orbit.cfg" "$T/screen"; then
    tmux send-keys -t gcase Escape
    ok "w_on_a_case_asks_where_and_offers_not_the_nominal_file"
else no "w_on_a_case_asks_where_and_offers_not_the_nominal_file" "$(tail -n 3 "$T/screen")"; fi
tmux send-keys -t gcase q
if cmp -s "$T/gvo.cfg" "$H/ground-vs-orbit.cfg"; then ok "the_case_leaves_the_design_file_as_it_was"
else no "the_case_leaves_the_design_file_as_it_was"; fi
out=$("$D" "$H/ground-vs-orbit.cfg" --case nonesuch </dev/null 2>&1); rc=$?
case "$out" in *"--case nonesuch"*"no such case"*"ground, orbit"*) [ "$rc" -eq 2 ] && ok "an_unknown_case_on_the_screen_is_exit_2_naming_the_cases" ||
    no "an_unknown_case_on_the_screen_is_exit_2_naming_the_cases" "rc $rc" ;;
*) no "an_unknown_case_on_the_screen_is_exit_2_naming_the_cases" "$out" ;; esac
echo "1..$n"

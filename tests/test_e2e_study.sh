#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_study: the screen's design answers in a real terminal (tmux):
# the requirements check rows, the sweep view (s), the solve key (=) with
# its undo, and an unreachable target that changes nothing.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
S="deploysim-e2e-study-$$"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
# at the motor's reference temperature (22 C): R and k as the sheet prints them
tmux -f /dev/null new-session -d -s "$S" -x 110 -y 34 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$(pwd)/configs/default.cfg' --set requirements.deploy_time_max=8s --set requirements.latch_speed_max=10deg/s --set environment.temperature=22C; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" End
if wait_for '✗ ?latch_speed_max' && grep -Eq '✓ ?deploy_time_max' "$T/screen"; then
    ok "requirement_rows_carry_a_pass_or_fail_glyph_without_colour"
else no "requirement_rows_carry_a_pass_or_fail_glyph_without_colour" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" s
if wait_for 'sweep of R_ext' && grep -q 'feasible' "$T/screen" && grep -q 'max 8 s' "$T/screen"; then
    ok "s_shows_the_sweep_view_with_limits_and_the_feasible_band"
else no "s_shows_the_sweep_view_with_limits_and_the_feasible_band" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" = C-u 'deploy_time=5s' Enter
if wait_for 'R_ext 6.190[0-9]* Ω │ deploy 5 s'; then ok "the_solve_key_sets_rext_to_the_answer"
else no "the_solve_key_sets_rext_to_the_answer" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" u
if wait_for 'R_ext 50 Ω │ deploy 1.5775 s'; then ok "one_undo_restores_the_old_rext"
else no "one_undo_restores_the_old_rext" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" = C-u 'deploy_time=30s' Enter
if wait_for 'not reachable' && grep -q 'R_ext 50 Ω │' "$T/screen"; then ok "an_unreachable_target_says_why_and_changes_nothing"
else no "an_unreachable_target_says_why_and_changes_nothing" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" s
if wait_for 'theta \['; then ok "s_again_returns_to_the_time_plots"
else no "s_again_returns_to_the_time_plots" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" q
tmux kill-session -t "$S" 2>/dev/null

# the summary leads with the verdict; undo says what it undid; / finds a
# row; an edit field says its unit; the family takes a range
S="verdict"
tmux -f /dev/null new-session -d -s "$S" -x 110 -y 34 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$(pwd)/configs/default.cfg' --set requirements.latch_speed_max=10deg/s; sleep 30"
if wait_for '✗ R_ext 50 Ω │ deploy 1.5777 s' && grep -q 'FAIL latch_speed_max' "$T/screen"; then
    ok "a_failing_requirement_makes_the_summary_say_FAIL"
else no "a_failing_requirement_makes_the_summary_say_FAIL" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" + u
if wait_for 'undone: circuit.external_resistance 51 -> 50 ohm'; then ok "undo_says_what_it_changed"
else no "undo_says_what_it_changed" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" / i n d u c t Enter
if wait_for '^ motor\.inductance = 180 uH'; then ok "slash_finds_a_row_by_its_key"
else no "slash_finds_a_row_by_its_key" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Enter
if wait_for 'uH here \(12 = 12 uH\) or any inductance unit'; then ok "an_edit_field_says_its_unit_and_forms"
else no "an_edit_field_says_its_unit_and_forms" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape f C-u '0:100:1' Enter
if wait_for 'gives 101 values; the family holds at most 8'; then ok "a_family_range_too_long_says_so"
else no "a_family_range_too_long_says_so" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" f C-u '0:40:20' Enter
if wait_for '\* 50 Ω +o 0 Ω +\+ 20 Ω +x 40 Ω'; then ok "the_family_takes_a_range"
else no "the_family_takes_a_range" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null

# the sweep view's runs on the worker thread: a stiff compliant latch on the
# step-by-step rodas4 makes each of its 190 runs slow (some seconds in all;
# the exact solver would finish before a key lands), and the screen stays live
S="sweepbg"
rm -f "$T/exit"
tmux -f /dev/null new-session -d -s "$S" -x 110 -y 34 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$(pwd)/configs/default.cfg' --set simulation.solver=rodas4 --set latch.stiffness=1e6 --set requirements.deploy_time_max=8s 2>'$T/sweep.err'; echo \"EXIT=\$?\" >'$T/exit'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" s
if wait_for 'sweep: computing [0-9]+ of 190 runs' && grep -q 'sweep: [0-9]* of 190 runs \.\.\. (Esc stops' "$T/screen"; then
    ok "s_computes_the_sweep_on_the_worker_with_its_progress"
else no "s_computes_the_sweep_on_the_worker_with_its_progress" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" +
if wait_for 'R_ext 51 Ω │' 40 && grep -q 'sweep: [0-9]* of 190 runs' "$T/screen"; then ok "keys_work_while_the_sweep_runs"
else no "keys_work_while_the_sweep_runs" "$(cat "$T/screen")"; fi
tmux resize-window -t "$S" -x 50 -y 12
if wait_for 'too small' 40; then ok "a_resize_during_the_sweep_is_redrawn"; else no "a_resize_during_the_sweep_is_redrawn" "$(cat "$T/screen")"; fi
tmux resize-window -t "$S" -x 110 -y 34
# another value changes the design: the runs under way are dropped and the
# sweep starts again for the new design (never drawn as the old one's)
tmux send-keys -t "$S" / s p r i n g . s t i f f Enter
wait_for '^ spring\.stiffness = ' 40 >/dev/null
wait_for 'sweep: [0-9]* of 190 runs' 40 >/dev/null
before=$(sed -n 's/.*sweep: \([0-9]*\) of 190 runs.*/\1/p' "$T/screen" | head -n 1)
tmux send-keys -t "$S" Right
if wait_for 'stiffness +0\.1515' 40 && wait_for 'sweep: [0-9]+ of 190 runs \.\.\. \(Esc' 40; then
    after=$(sed -n 's/.*sweep: \([0-9]*\) of 190 runs.*/\1/p' "$T/screen" | head -n 1)
    if [ -n "$before" ] && [ -n "$after" ] && [ "$after" -le "$before" ] && grep -q 'sweep: computing' "$T/screen"; then
        ok "a_change_restarts_the_sweep_for_the_new_design_${before}_then_${after}"
    else no "a_change_restarts_the_sweep_for_the_new_design" "before $before after $after; $(cat "$T/screen")"; fi
else no "a_change_restarts_the_sweep_for_the_new_design" "$(cat "$T/screen")"; fi
wait_for 'sweep: [0-9]* of 190 runs' 40 >/dev/null
t0=$(date +%s%N)
tmux send-keys -t "$S" Escape
wait_for 'stopping the sweep|stopped: the sweep' 100 >/dev/null
t1=$(date +%s%N)
ms=$(( (t1 - t0) / 1000000 ))
if wait_for 'stopped: the sweep view (keeps its first [0-9]+ of 150 points|stopped before its first point)' 100 &&
   grep -q 'sweep stopped at [0-9]* of 150 points' "$T/screen" && ! grep -q 'error:' "$T/screen"; then
    ok "esc_stops_the_sweep_keeping_what_is_done_and_says_stopped_${ms}_ms"
else no "esc_stops_the_sweep_keeping_what_is_done_and_says_stopped" "${ms} ms; $(cat "$T/screen")"; fi
# stopped stays stopped (no new runs) until the view is asked for again
sleep 0.3
screen >"$T/screen"
if ! grep -q 'sweep: [0-9]* of 190 runs' "$T/screen"; then ok "a_stopped_sweep_does_not_start_again_by_itself"
else no "a_stopped_sweep_does_not_start_again_by_itself" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" s s
wait_for 'sweep: [0-9]+ of 190 runs' >/dev/null
pid=$(pgrep -P "$(tmux display-message -p -t "$S" '#{pane_pid}')" | head -n 1)
t0=$(date +%s%N)
[ -n "$pid" ] && kill -TERM "$pid"
wait_file "$T/exit"
t1=$(date +%s%N)
ms=$(( (t1 - t0) / 1000000 ))
# the time is said, not judged (a loaded machine can take any time); that it
# comes before the sweep's end is: the 190 runs take some 13 s on an idle
# machine, so 10 s is a bound that only waiting for them would cross
if grep -q 'EXIT=143' "$T/exit" 2>/dev/null && [ "$ms" -lt 10000 ] && grep -q 'unsaved changes were written' "$T/sweep.err"; then
    ok "sigterm_during_the_sweep_saves_and_exits_${ms}_ms"
else no "sigterm_during_the_sweep_saves_and_exits" "${ms} ms; $(cat "$T/exit" "$T/sweep.err" 2>&1)"; fi
tmux kill-session -t "$S" 2>/dev/null

# text the user typed in wide characters (2 cells each) and with a combining
# mark is cut in terminal cells: the plot's axis stays in its column
S="wide"
tmux -f /dev/null new-session -d -s "$S" -x 110 -y 34 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$(pwd)/configs/default.cfg' --set 'motor.name=太陽パネル駆動モータ二号機用減速器付' --set 'motor.source=café ｆｕｌｌ ｗｉｄｔｈ source text'; sleep 30"
if wait_for '太陽パネル' && wait_for 'inductance'; then
    cols=$(python3 -c '
import sys, unicodedata
def w(s): return sum(0 if unicodedata.combining(c) else 2 if unicodedata.east_asian_width(c) in "WF" else 1 for c in s)
for l in open(sys.argv[1], encoding="utf-8"):
    if "太陽" in l or " source " in l or "inductance" in l:
        i = min([i for i, c in enumerate(l) if c in "│┤"] or [len(l)])
        name = l.split()[0]
        print("%s:%d" % (name, w(l[:i])), end=" ")
' "$T/screen")
    set -- $cols
    # the name row has no axis of its own (the legend's line): its cut
    # text must end before the axis column of the rows below
    src=${2#*:}; ind=${3#*:}
    if [ "$src" = "$ind" ] && grep -q '太陽パネル駆動モータ~' "$T/screen"; then
        ok "wide_characters_are_cut_in_cells_and_the_columns_line_up"
    else no "wide_characters_are_cut_in_cells_and_the_columns_line_up" "$cols; $(cat "$T/screen")"; fi
else no "wide_characters_are_cut_in_cells_and_the_columns_line_up" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null
# a file name in wide characters longer than the title line: cut there, in
# cells (cut in characters it would run over into the sheet's first line)
W="$T/太陽パネル駆動モータ二号機用減速器付太陽パネル駆動モータ二号機用減速器付太陽パネル駆動モータ二号機用減速器付"
mkdir -p "$W" && cp configs/default.cfg "$W/設計.cfg"
S="widename"
tmux -f /dev/null new-session -d -s "$S" -x 110 -y 34 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$W/設計.cfg'; sleep 30"
if wait_for 'deploy [0-9]' && sed -n 2p "$T/screen" | grep -q '^motor ' && sed -n 1p "$T/screen" | grep -q '太陽パネル'; then
    ok "a_wide_file_name_is_cut_at_the_title_line_in_cells"
else no "a_wide_file_name_is_cut_at_the_title_line_in_cells" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null
exit 0

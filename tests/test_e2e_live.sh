#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_live: the screen never freezes and keeps dropped sessions' work
# (issue 27), in a real terminal (tmux).  Item 2: a legal design whose own
# run takes minutes (an undamped pendulum on dp45 to a long max_time) runs
# on the worker: the screen shows a progress line, takes keys, and q,
# SIGTERM and SIGHUP end it while the run is still under way.  Item 6: W on
# that design says what it does before it knows its total (not "0 of 0"),
# and Esc, Ctrl-C, q and SIGHUP stop it mid-run.  Item 5: every recovery
# file of the design is listed at every start; opening one puts its
# changes on the design it names, w writes them there and removes it.
# Item 11: while a change runs, what is shown of the design before says so.
#
# No wall-clock time is asserted: "at once" is shown by the process ending
# (its exit status) while the run is provably unfinished -- the screen's
# last words name the work stopped and the simulated time it had reached,
# short of the design's max_time.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
case "$D" in /*) ;; *) D="$(pwd)/$D" ;; esac
S="live-$$" H="$T/home"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
mkdir -p "$H" && cp configs/default.cfg "$H/d.cfg"
# the slow design (tests/tmux.sh): minutes of work on any machine
slow_design "$H/slow.cfg"
check "the_slow_design_is_made" grep -q '^    max_time = 1000000.0;' "$H/slow.cfg"

pid_of() { pgrep -P "$(tmux display-message -p -t "$1" '#{pane_pid}')" 2>/dev/null | head -n 1; }
# start SESSION FILE: the screen on FILE; its stderr in $T/SESSION.err, its
# exit status in $T/SESSION.exit
start() {
    rm -f "$T/$1.exit"
    tmux new-session -d -s "$1" -x 100 -y 30 \
        "HOME='$H' LANG=C.UTF-8 NO_COLOR=1 XDG_STATE_HOME='$T/state' '$D' '$2' 2>'$T/$1.err'; echo \"EXIT=\$?\" >'$T/$1.exit'; sleep 60"
    S=$1
}
RUN='running the design: t = [0-9.e+]+ s of at most 1e\+06 s simulated'
UNFINISHED='stopped unfinished: running the design: t = [0-9.e+]+ s of at most 1e\+06 s'
# ended SESSION STATUS PATTERN: it exited with STATUS, its stderr matching
ended() { wait_file "$T/$1.exit" && grep -q "EXIT=$2" "$T/$1.exit" && grep -Eq "$3" "$T/$1.err"; }
said() { printf '%s\n' "$(cat "$T/$1.exit" "$T/$1.err" 2>&1)"; }

# ---- item 2: the design's own run on the worker -------------------------------
start run "$H/slow.cfg"
if wait_for "$RUN" && grep -q 'running the design \.\.\.' "$T/screen"; then
    ok "a_long_run_shows_a_progress_line_and_the_screen"
else no "a_long_run_shows_a_progress_line_and_the_screen" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" / induct Enter
if wait_for '^ motor\.inductance = ' && grep -Eq "$RUN" "$T/screen"; then ok "keys_work_while_the_run_goes_on"
else no "keys_work_while_the_run_goes_on" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" q
if ended run 0 "$UNFINISHED"; then ok "q_ends_the_screen_while_the_run_is_under_way"
else no "q_ends_the_screen_while_the_run_is_under_way" "$(said run)"; fi
tmux kill-session -t "$S" 2>/dev/null

# signal_ends SESSION SIGNAL STATUS NAME [PATTERN]: SIGNAL to the screen
# of SESSION ends it with STATUS, its stderr naming the unfinished work
# (and matching PATTERN)
signal_ends() {
    p=$(pid_of "$1"); [ -n "$p" ] && kill "-$2" "$p"
    if ended "$1" "$3" "$UNFINISHED" && grep -q "${5:-}" "$T/$1.err"; then ok "$4"
    else no "$4" "$(said "$1")"; fi
    tmux kill-session -t "$1" 2>/dev/null
}
start term "$H/slow.cfg"
wait_for "$RUN" >/dev/null
signal_ends term TERM 143 sigterm_ends_the_screen_while_the_run_is_under_way 'Terminated: no unsaved changes'

start hup "$H/slow.cfg"
wait_for "$RUN" >/dev/null
tmux send-keys -t "$S" /
wait_for 'search rows' >/dev/null
tmux send-keys -t "$S" hinge_tilt Enter
wait_for '^ environment\.hinge_tilt = ' >/dev/null
tmux send-keys -t "$S" Left
wait_for '● modified' >/dev/null
wait_for "$RUN" >/dev/null
signal_ends hup HUP 129 sighup_saves_the_change_and_ends_while_the_run_is_under_way \
    'unsaved changes were written to .*recovery-slow-'
rm -f "$T"/state/deploysim/recovery-slow-*

# ---- item 6: a long W -------------------------------------------------------------
W_NOMINAL='W: worst case: the nominal runs first, t = [0-9.e+]+ s'
# w_running SESSION: the design's run stopped (Esc), then W under way
w_running() {
    start "$1" "$H/slow.cfg"
    wait_for "$RUN" >/dev/null
    tmux send-keys -t "$S" Escape
    wait_for "stopped: the design.s run was stopped at t = " >/dev/null
    tmux send-keys -t "$S" W
    wait_for "$W_NOMINAL"
}
if w_running wesc && ! grep -q '0 of 0' "$T/screen"; then ok "w_says_it_runs_the_nominal_design_first_not_0_of_0"
else no "w_says_it_runs_the_nominal_design_first_not_0_of_0" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape
if wait_for 'stopped: the worst case was stopped' && ! grep -q 'W: worst case' "$T/screen"; then
    ok "esc_stops_a_long_w_mid_run"
else no "esc_stops_a_long_w_mid_run" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" q
ended wesc 0 '' >/dev/null
tmux kill-session -t "$S" 2>/dev/null

W_UNFINISHED='stopped unfinished: W: worst case: the nominal runs first, t = [0-9.e+]+ s'
w_running wint >/dev/null
tmux send-keys -t "$S" C-c
if ended wint 130 "$W_UNFINISHED"; then ok "ctrl_c_ends_the_screen_while_w_is_under_way"
else no "ctrl_c_ends_the_screen_while_w_is_under_way" "$(said wint)"; fi
tmux kill-session -t "$S" 2>/dev/null

w_running wq >/dev/null
tmux send-keys -t "$S" q
if ended wq 0 "$W_UNFINISHED"; then ok "q_ends_the_screen_while_w_is_under_way"
else no "q_ends_the_screen_while_w_is_under_way" "$(said wq)"; fi
tmux kill-session -t "$S" 2>/dev/null

w_running whup >/dev/null
p=$(pid_of whup); [ -n "$p" ] && kill -HUP "$p"
if ended whup 129 "$W_UNFINISHED"; then ok "sighup_ends_the_screen_while_w_is_under_way"
else no "sighup_ends_the_screen_while_w_is_under_way" "$(said whup)"; fi
tmux kill-session -t "$S" 2>/dev/null

# ---- item 5: every recovery file, written back into its design ----------------------
start r51 "$H/d.cfg"; wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t r51 +
wait_for 'R_ext 51 ' >/dev/null
start r49 "$H/d.cfg"; wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t r49 -
wait_for 'R_ext 49 ' >/dev/null
p1=$(pid_of r51); p2=$(pid_of r49)
[ -n "$p1" ] && [ -n "$p2" ] && kill -HUP "$p1" "$p2"
wait_until '[ -s "$T/r51.exit" ] && [ -s "$T/r49.exit" ]'
tmux kill-session -t r51 2>/dev/null; tmux kill-session -t r49 2>/dev/null
nrec() { ls "$T/state/deploysim/" 2>/dev/null | grep -c '^recovery-d-.*\.cfg$'; }
check "two_dropped_sessions_leave_two_recovery_files" [ "$(nrec)" = 2 ]
joined() { tr -s ' \n' '  ' <"$T/screen"; }
LISTED='2 dropped sessions.* were saved: [^ ]*/recovery-d-[0-9TZ-]+\.cfg, [^ ]*/recovery-d-[0-9TZ-]+\.cfg \(o opens the newest'
for k in 1 2; do
    start "again$k" "$H/d.cfg"
    if wait_until 'joined | grep -Eq "$LISTED"' && [ "$(nrec)" = 2 ] &&
       ! ls "$T/state/deploysim/" | grep -q 'seen'; then
        ok "start_${k}_lists_both_recovery_files"
    else no "start_${k}_lists_both_recovery_files" "$(cat "$T/screen"; ls "$T/state/deploysim/")"; fi
    [ "$k" = 2 ] || { tmux send-keys -t "$S" q; wait_file "$T/again$k.exit"; tmux kill-session -t "$S"; }
done
# the log (L) has each
tmux send-keys -t "$S" L
if wait_for 'messages of this session' && wait_for 'recovery file of this design:' &&
   [ "$(grep -c 'recovery file of this design:' "$T/screen")" = 2 ]; then ok "the_log_lists_each_recovery_file"
else no "the_log_lists_each_recovery_file" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" o
wait_for 'open: .*recovery-d-' >/dev/null
# the file o offers (the newest by the program's own order: two written in
# one second are told apart by it, not by ls -t)
newest="$T/state/deploysim/$(grep 'open: ' "$T/screen" | grep -o 'recovery-d-[0-9A-Z]*-[0-9]*\.cfg' | head -n 1)"
tmux send-keys -t "$S" Enter
if wait_until 'joined | grep -q "opened the recovery of $H/d.cfg"' && wait_for '\* (49|51) Ω' &&
   grep -q '● modified' "$T/screen"; then ok "o_opens_the_recovery_over_its_design"
else no "o_opens_the_recovery_over_its_design" "$(cat "$T/screen")"; fi
r=$(sed -n 's/.*\* \(49\|51\) Ω.*/\1/p' "$T/screen" | head -n 1)
tmux send-keys -t "$S" w
if wait_for "write to: $H/d\\.cfg" && ! grep -q 'write to: .*state' "$T/screen"; then
    ok "w_after_opening_a_recovery_offers_the_original_design"
else no "w_after_opening_a_recovery_offers_the_original_design" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Enter
wait_for 'overwrite\?' >/dev/null
tmux send-keys -t "$S" y
if wait_until 'joined | grep -q "the recovery file is removed"' && [ -n "$r" ] &&
   grep -q "^  external_resistance = \"$r ohm\";" "$H/d.cfg" && [ ! -e "$newest" ] && [ "$(nrec)" = 1 ]; then
    ok "w_writes_the_recovered_change_into_the_design_and_removes_that_file"
else no "w_writes_the_recovered_change_into_the_design_and_removes_that_file" "r=$r; $(cat "$T/screen"; grep -n external "$H/d.cfg"; ls "$T/state/deploysim/")"; fi
tmux kill-session -t "$S" 2>/dev/null
start again3 "$H/d.cfg"
if wait_until 'joined | grep -Eq "a dropped session.s unsaved changes to this design were saved to [^ ]*/recovery-d-"'; then
    ok "the_other_recovery_file_is_still_listed"
else no "the_other_recovery_file_is_still_listed" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null

# ---- item 11: what is still the design before's, marked while it runs again -------
# slow1.cfg runs 1 s of simulated time (fast); its max_time made 1e6 s runs
# for minutes: meanwhile the plot, the results, the info line and r say they
# are the design before's; undone, the new results are taken and the marks go
sed 's/^    max_time = 1000000\.0;/    max_time = 1.0;/' "$H/slow.cfg" >"$H/slow1.cfg"
STALE='previous design, rerunning'
start stale "$H/slow1.cfg"
wait_for '│ timeout at [0-9.]+ ° │' >/dev/null
check "nothing_is_marked_before_a_change" sh -c "! grep -q '$STALE' '$T/screen'"
tmux send-keys -t "$S" / max_time Enter
wait_for '^ simulation\.max_time = ' >/dev/null
key_wait true Enter
tmux send-keys -t "$S" C-u '1e6 s' Enter
wait_for "$RUN" >/dev/null
if LC_ALL=C.UTF-8 grep -q "theta \[°\]  ($STALE)" "$T/screen"; then ok "the_plot_title_says_it_is_the_design_before"
else no "the_plot_title_says_it_is_the_design_before" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" / results Enter
wait_for '^ .*outcome = ' >/dev/null
if grep -q "^results ($STALE)" "$T/screen" && grep -q "^ $STALE: outcome = timeout at" "$T/screen"; then
    ok "the_results_heading_and_info_line_say_they_are_the_design_before"
else no "the_results_heading_and_info_line_say_they_are_the_design_before" "$(cat "$T/screen")"; fi
# the results line shows no figure of the run before, as the summary
if ! grep -Eq 'latch KE|peak I ' "$T/screen"; then ok "the_results_line_shows_no_figure_of_the_design_before"
else no "the_results_line_shows_no_figure_of_the_design_before" "$(cat "$T/screen")"; fi
# drawn dim (CR_STALE; NO_COLOR too), the words saying it without
if tmux capture-pane -e -p -t "$S" | grep 'outcome  ' | grep -q "$(printf '\033')\[2m"; then
    ok "the_results_of_the_design_before_are_dim"
else no "the_results_of_the_design_before_are_dim" "$(tmux capture-pane -e -p -t "$S" | grep 'outcome' | od -c | head)"; fi
tmux send-keys -t "$S" r
wait_for 'results of the R_ext family' >/dev/null
if grep -q "results of the R_ext family, $STALE (" "$T/screen" && ! grep -q '(this design)' "$T/screen"; then ok "the_r_table_says_it_is_the_design_before"
else no "the_r_table_says_it_is_the_design_before" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Space
wait_for '^results' >/dev/null
tmux send-keys -t "$S" u
if wait_for '│ timeout at [0-9.]+ ° │' && ! grep -q "$STALE" "$T/screen" && grep -q 'latch KE' "$T/screen"; then ok "the_marks_go_when_the_new_results_are_taken"
else no "the_marks_go_when_the_new_results_are_taken" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null
echo "1..$n"

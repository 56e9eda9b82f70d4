#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_tolerance: the screen's cases overlay (C) and its worst case /
# Monte Carlo table (W) in a real terminal (tmux).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
S="deploysim-e2e-tol-$$"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
tmux -f /dev/null new-session -d -s "$S" -x 120 -y 50 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$(pwd)/configs/cases-example.cfg'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" C
if wait_for 'nominal +o cold +\+ hot'; then ok "C_overlays_the_named_cases_with_the_legend"
else no "C_overlays_the_named_cases_with_the_legend" "$(cat "$T/screen")"; fi
# r with the cases overlaid: one named row per case and a column per
# requirement, each judged as --cases judges it (issue 27, item 8)
"$D" --batch configs/cases-example.cfg --cases --format json 2>/dev/null >"$T/cases.json"
key_wait 'grep -q "results of the named cases" "$T/screen"' r
if python3 - "$T/screen" "$T/cases.json" <<'PY'
import json, re, sys
scr = open(sys.argv[1]).read().splitlines()
head = [l for l in scr if l.lstrip().startswith("case ")]
assert head and "deploy_time_max s" in head[0] and "latch_speed_max deg/s" in head[0], head
for l in open(sys.argv[2]):
    row = json.loads(l)
    line = [x for x in scr if x.split()[:1] == [row["case"]]]
    assert line, row["case"]
    cells = re.findall(r"([+-][0-9.e+-]+) (ok|FAIL)", line[0])
    want = [(q["margin"], q["pass"]) for q in row["requirements"]]
    assert len(cells) == len(want) == 2, (cells, want)
    scale = {"deploy_time_max": 1.0, "latch_speed_max": 3.141592653589793 / 180}
    for (m, v), q in zip(cells, row["requirements"]):
        assert (v == "ok") == q["pass"], (row["case"], q)
        assert abs(float(m) * scale[q["name"]] - q["margin"]) <= 1e-4 * abs(q["margin"]), (m, q)
PY
then ok "r_with_the_cases_names_each_row_and_judges_each_requirement"
else no "r_with_the_cases_names_each_row_and_judges_each_requirement" "$(cat "$T/screen")"; fi
key_wait '! grep -q "results of the named cases" "$T/screen"' Escape
tmux send-keys -t "$S" W
if wait_for 'longest deployment \(cold\) +1\.96' && grep -q 'MC deployed  *100 %' "$T/screen"; then
    ok "W_fills_the_worst_case_and_monte_carlo_table"
else no "W_fills_the_worst_case_and_monte_carlo_table" "$(cat "$T/screen")"; fi
# batch --worst-case marks 4 of the 5 worst cases FAIL at 50 ohm: so does the
# screen, with the glyph (NO_COLOR) and the heading; the yield says what it covers
if grep -q '✗ highest latch speed (hot) *86.86' "$T/screen" && grep -q '✓ longest deployment (cold)' "$T/screen" &&
   grep -q '4 of 5 worst cases FAIL' "$T/screen"; then ok "W_marks_each_worst_case_pass_or_FAIL_as_batch_does"
else no "W_marks_each_worst_case_pass_or_FAIL_as_batch_does" "$(cat "$T/screen")"; fi
if grep -q 'MC yield, nominal' "$T/screen"; then ok "the_yield_says_it_covers_the_nominal_case"
else no "the_yield_says_it_covers_the_nominal_case" "$(cat "$T/screen")"; fi
# a cross only where the row's own quantity fails its limit: the hot
# corner of highest latch energy fails latch_speed_max, and nothing limits
# the latch energy: the warning glyph there, ⚠ (! in ASCII) (issue 27, item 9); the summary line never
# looks passed beside a failing study: a cross, and the count
if grep -Eq '^(!|⚠) highest latch energy \(hot\)' "$T/screen" && grep -Eq '^(!|⚠) largest peak current \(nominal\)' "$T/screen" &&
   ! grep -q '✗ highest latch energy' "$T/screen" &&
   grep -Eq '^ ✗ R_ext 50 Ω .*4 of 5 worst cases FAIL' "$T/screen"; then
    ok "W_crosses_only_a_failing_quantity_and_the_summary_says_the_study_fails"
else no "W_crosses_only_a_failing_quantity_and_the_summary_says_the_study_fails" "$(cat "$T/screen")"; fi
# batch agrees, row by row
"$D" --batch configs/cases-example.cfg --worst-case 2>/dev/null >"$T/wc.txt"
nf=$(grep -v '^verdict:' "$T/wc.txt" | grep -c 'FAIL')
if [ "$nf" = 4 ] && grep -q '^verdict: 4 of 5 worst cases FAIL' "$T/wc.txt"; then ok "batch_marks_the_same_4_worst_cases_FAIL"; else no "batch_marks_the_same_4_worst_cases_FAIL" "$(cat "$T/wc.txt")"; fi
# the views keep the table: s and C rerun the design without changing it
tmux send-keys -t "$S" s
wait_for 'sweep of R_ext' >/dev/null
tmux send-keys -t "$S" s C
if wait_for '50 Ω +o 0 Ω' && grep -q '✗ highest latch speed (hot) *86.86' "$T/screen"; then
    ok "C_again_returns_to_the_rext_family_and_s_C_keep_the_W_table"
else no "C_again_returns_to_the_rext_family_and_s_C_keep_the_W_table" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" q
tmux kill-session -t "$S" 2>/dev/null
# in colour: a failing worst case is red (SGR 31) and the summary line's
# colour follows the verdict (red: the hot case is not the summary's; at
# 50 ohm nominal passes: green, SGR 32)
S=colour
tmux -f /dev/null new-session -d -s "$S" -x 120 -y 50 \
    "TERM=xterm-256color LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$(pwd)/configs/cases-example.cfg'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux capture-pane -e -p -t "$S" >"$T/colour0"
tmux send-keys -t "$S" W
wait_for 'worst cases FAIL' >/dev/null
wait_for 'R_ext 50 Ω .*worst cases FAIL' >/dev/null
tmux capture-pane -e -p -t "$S" >"$T/colour"
if grep 'highest latch speed (hot)' "$T/colour" | grep -q '\[[0-9;]*31m'; then ok "a_failing_worst_case_is_red"
else no "a_failing_worst_case_is_red" "$(grep 'highest latch' "$T/colour" | od -c | head -5)"; fi
if grep 'R_ext 50' "$T/colour0" | grep -q '\[[0-9;]*32m'; then ok "a_passing_summary_is_green"
else no "a_passing_summary_is_green" "$(grep 'R_ext 50' "$T/colour0" | od -c | head -5)"; fi
if grep 'R_ext 50' "$T/colour" | grep -q '\[[0-9;]*31m' && ! grep 'R_ext 50' "$T/colour" | grep -q '\[[0-9;]*32m'; then
    ok "the_summary_turns_red_when_the_shown_worst_case_fails"
else no "the_summary_turns_red_when_the_shown_worst_case_fails" "$(grep 'R_ext 50' "$T/colour" | od -c | head -5)"; fi
tmux send-keys -t "$S" q
tmux kill-session -t "$S" 2>/dev/null

# W on a design of 2^12 corners in 4 cases (16384 corners, about 21000 runs
# with the grid and the search inside), long enough for the keys below to
# land while it runs and short enough for it to end within the waits: a
# compliant latch makes each run some 0.6 ms on exact, so W takes seconds
# (rigid on rodas4 it took under a second on two threads, the cases each on
# its own, and could end before the Esc below arrived); under
# ThreadSanitizer, ten times slower, rigid on rodas4 takes about as long.
# The screen stays live -- resize, keys, Esc -- and a hangup writes the
# recovery file at once
cat >"$T/long.cfg" <<EOF
@include "$(pwd)/configs/default.cfg"
requirements = { deploy_time_max = "2 s"; latch_speed_max = "85 deg/s"; };
cases = {
  cold = { environment = { temperature = "-40 C"; }; };
  hot = { environment = { temperature = "+85 C"; }; };
  warm = { environment = { temperature = "+40 C"; }; };
};
tolerances = {
  spring = { stiffness = "10 %"; preload_angle = "2 deg"; };
  panel = { inertia = "5 %"; hinge_friction = "10 %"; };
  motor = { terminal_resistance = "8 %"; back_emf_constant = "3 %"; torque_constant = "3 %";
            rotor_inertia = "5 %"; inductance = "5 %"; };
  gearbox = { backdrive_efficiency = "0.05"; ratio = "1 %"; efficiency = "0.05"; };
};
EOF
if tsan; then slow="--set simulation.solver=rodas4"
else slow="--set 'latch.stiffness=1e4 N m/rad' --set 'latch.damping=1 N m s/rad'"; fi
S=long
rm -f "$T/exit"
tmux -f /dev/null new-session -d -s "$S" -x 110 -y 34 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$T/long.cfg' $slow 2>'$T/long.err'; echo \"EXIT=\$?\" >'$T/exit'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" W
if wait_for 'W: worst case runs [0-9]+ of [0-9]+'; then ok "W_shows_its_progress_on_the_status_line"
else no "W_shows_its_progress_on_the_status_line" "$(cat "$T/screen")"; fi
tmux resize-window -t "$S" -x 50 -y 12
if wait_for 'too small' 40; then ok "a_resize_during_W_is_redrawn"; else no "a_resize_during_W_is_redrawn" "$(cat "$T/screen")"; fi
tmux resize-window -t "$S" -x 110 -y 34
tmux send-keys -t "$S" +
if wait_for 'R_ext 51 ' 40 && grep -q 'W: worst case runs' "$T/screen"; then ok "keys_work_while_W_runs"
else no "keys_work_while_W_runs" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape
if wait_for 'stopped: the worst case was stopped' 40 && ! grep -q 'error:' "$T/screen"; then
    ok "esc_during_the_corners_stops_W_and_says_stopped"
else no "esc_during_the_corners_stops_W_and_says_stopped" "$(cat "$T/screen")"; fi
# Esc once W reaches its samples: the finished worst case stays.  Here the
# 2000 samples take some 70 ms on 2 cores, less than one poll of the screen,
# so the Esc may come during them or after them (then all is shown); the
# mcstop session below makes each sample slow and stops part way for sure.
# A taller window, so the results below the latch rows stay in view.
tmux resize-window -t "$S" -x 110 -y 60
tmux send-keys -t "$S" W
if wait_for 'Monte Carlo samples [0-9]+ of 2000|and 2000 Monte Carlo samples of' 2400; then  # 120 s: W's corners first, on a loaded machine
    tmux send-keys -t "$S" Escape
    # the rows stay (the samples may have finished before the Esc arrived)
    if wait_for '[0-9] of [0-9] worst cases FAIL' 100 && wait_for 'MC samples( \(stopped at [0-9]+ of 2000\))? +[0-9]+' 100; then
        ok "esc_during_the_samples_keeps_the_worst_case"
    else no "esc_during_the_samples_keeps_the_worst_case" "$(cat "$T/screen")"; fi
else no "esc_during_the_samples_keeps_the_worst_case" "never reached the samples: $(cat "$T/screen")"; fi
# W and the sweep view together: s while W runs shows the sweep at once
tmux send-keys -t "$S" W
wait_for 'W: worst case runs' >/dev/null
tmux send-keys -t "$S" s
if wait_for 'deploy time \[s\]' 100 && grep -q 'W: worst case runs' "$T/screen"; then ok "the_sweep_view_runs_beside_W"
else no "the_sweep_view_runs_beside_W" "$(cat "$T/screen")"; fi
# (Esc's stop is waited for before W: an Esc and a key in one write read
# as Alt and the key)
tmux send-keys -t "$S" s Escape
wait_until 'grep -q "stopped: the worst case" "$T/screen" && ! grep -q "W: worst case runs" "$T/screen"'
tmux send-keys -t "$S" W
wait_for 'W: worst case runs' || no "W_runs_again_after_a_stop" "$(cat "$T/screen")"
pid=$(pgrep -P "$(tmux display-message -p -t "$S" '#{pane_pid}')" | head -n 1)
t0=$(date +%s%N)
[ -n "$pid" ] && kill -HUP "$pid"
wait_until 'ls "$T/state/deploysim"/recovery-long-*.cfg >/dev/null 2>&1'
t1=$(date +%s%N)
ms=$(( (t1 - t0) / 1000000 ))
wait_file "$T/exit"
# the time is said, not judged (a loaded machine can take any time): 10 s
# only guards against a hangup that waits for W to end
if ls "$T/state/deploysim"/recovery-long-*.cfg >/dev/null 2>&1 && [ "$ms" -lt 10000 ] && grep -q 'EXIT=129' "$T/exit"; then
    ok "a_hangup_during_W_writes_the_recovery_file_at_once_${ms}_ms"
else no "a_hangup_during_W_writes_the_recovery_file_at_once" "${ms} ms; $(cat "$T/exit" "$T/long.err" 2>&1)"; fi

# a Monte Carlo stopped part way keeps the samples done: a stiff compliant
# latch makes each sample slow (a tenth of a second), one tolerance keeps
# the worst case short
S=mcstop
tmux -f /dev/null new-session -d -s "$S" -x 110 -y 60 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$(pwd)/configs/default.cfg' --set simulation.solver=rodas4 --set latch.stiffness=1e6 --set 'tolerances.spring.stiffness=10 %' --set requirements.deploy_time_max=8s; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" W
if wait_for 'Monte Carlo samples [1-9][0-9]* of 2000' 600; then
    t0=$(date +%s%N)
    tmux send-keys -t "$S" Escape
    if wait_for 'MC samples \(stopped at [0-9]+ of 2000\) +[0-9]+' 100; then
        t1=$(date +%s%N)
        ms=$(( (t1 - t0) / 1000000 ))
        set -- $(sed -n 's/.*MC samples (stopped at \([0-9]*\) of 2000) *\([0-9]*\).*/\1 \2/p' "$T/screen")
        if [ "$1" = "$2" ] && [ "$1" -gt 0 ] && grep -Eq '(✓|✗) MC deployed +[0-9.]+ %' "$T/screen" &&
           grep -Eq 'worst case, Monte Carlo \(W\): ([0-9]+ of [0-9]+ worst cases FAIL|all [0-9]+ worst cases pass)' "$T/screen" &&
           grep -Eq '(✓|✗) longest deployment \([a-z]+\) +[0-9.]+ s' "$T/screen" &&
           grep -Eq 'MC deploy p99 +[0-9.]+ s' "$T/screen" && ! grep -q '2000 samples' "$T/screen"; then
            ok "esc_during_the_samples_keeps_the_worst_case_and_${1}_samples_judged_with_their_count_${ms}_ms"
        else no "esc_during_the_samples_keeps_the_samples_done_judged_with_their_count" "$(cat "$T/screen")"; fi
        tmux send-keys -t "$S" End
        if wait_for 'on the first [0-9]+ samples of 2000 \(stopped' 40; then ok "the_info_line_says_the_yield_is_of_the_samples_done"
        else no "the_info_line_says_the_yield_is_of_the_samples_done" "$(cat "$T/screen")"; fi
        tmux send-keys -t "$S" L
        if wait_for 'stopped: the worst case over [0-9]+ runs and the Monte Carlo.s first [0-9]+ samples of 2000 are in' 40; then
            ok "the_log_says_how_many_samples_were_kept"
        else no "the_log_says_how_many_samples_were_kept" "$(cat "$T/screen")"; fi
    else no "esc_during_the_samples_keeps_the_samples_done_judged_with_their_count" "$(cat "$T/screen")"; fi
else no "esc_during_the_samples_keeps_the_samples_done_judged_with_their_count" "never reached the samples: $(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null
exit 0

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_small: the screen on a small terminal and the last details of
# issue 27 (item 11), in a real terminal (tmux): at 60x20 a cut label ends
# in '~' (the sheet's rows and the worst-case rows); the help's "more" mark
# never covers help text; the outcome says ° (deg in ASCII) in the screen's
# 5 digits, batch mode's text as it was; / finds section headings; on a
# terminal without an alternate screen (TERM=vt100) q leaves it clean.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
case "$D" in /*) ;; *) D="$(pwd)/$D" ;; esac
S="small-$$"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
# start SESSION W H ENV FILE [ARG...]: the screen on FILE in a session of
# its own
start() {
    ses=$1 sw=$2 sh=$3 env=$4; shift 4
    tmux new-session -d -s "$ses" -x "$sw" -y "$sh" \
        "LANG=C.UTF-8 NO_COLOR=1 XDG_STATE_HOME='$T/state-$ses' $env '$D' $*; sleep 60"
    S=$ses
    wait_for 'R_ext [0-9.]+ (Ω|ohm) ' >/dev/null # the summary line: a run that rests has no "deploy"
}
# no_label_cut_bare: no label is cut without its '~' (a label column of 13
# cells at 60 columns: "terminal_resi", "highest latch" were the bare cuts)
no_label_cut_bare() {
    ! LC_ALL=C.UTF-8 grep -Eq '^.  (terminal_resi|back_emf_cons|highest latch|largest peak )' "$T/screen"
}

# ---- (a) a cut label ends in '~' -------------------------------------------
start small 60 20 "" configs/cases-example.cfg
if grep -Eq '^  terminal_res~ ' "$T/screen" && grep -Eq '^  back_emf_con~ ' "$T/screen" &&
   no_label_cut_bare; then
    ok "at_60x20_a_cut_row_label_ends_in_tilde"
else no "at_60x20_a_cut_row_label_ends_in_tilde" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" W
wait_for 'worst case: [0-9]+ runs' >/dev/null
key_wait 'grep -q "MC samples" "$T/screen"' End
if LC_ALL=C.UTF-8 grep -Eq '^. highest latc~ ' "$T/screen" && no_label_cut_bare; then
    ok "at_60x20_a_cut_worst_case_label_ends_in_tilde"
else no "at_60x20_a_cut_worst_case_label_ends_in_tilde" "$(cat "$T/screen")"; fi

# ---- (b) the help's more mark has a row of its own -------------------------
key_wait 'grep -q "more" "$T/screen"' '?'
if LC_ALL=C.UTF-8 grep -Eq '^ *▼more$' "$T/screen"; then
    ok "the_help_more_mark_covers_no_help_text"
else no "the_help_more_mark_covers_no_help_text" "$(cat "$T/screen")"; fi
key_wait 'grep -q "more" "$T/screen"' Down
if LC_ALL=C.UTF-8 grep -Eq '^ *▼more$' "$T/screen"; then
    ok "the_help_more_mark_covers_no_help_text_when_scrolled"
else no "the_help_more_mark_covers_no_help_text_when_scrolled" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S"
# ---- (c) the outcome in the screen's degree text and digits ----------------
# 0.3 N m of hinge friction: the panel rests short of the latch, at
# 70.43263 deg (batch mode's text, unchanged)
start rests 100 30 "" configs/default.cfg --set panel.hinge_friction_torque=0.3Nm
if LC_ALL=C.UTF-8 grep -q '│ rests at 70\.433 ° │' "$T/screen" && ! grep -q 'rests at 70\.43 deg' "$T/screen"; then
    ok "the_summary_says_rests_at_in_degrees_and_5_digits"
else no "the_summary_says_rests_at_in_degrees_and_5_digits" "$(cat "$T/screen")"; fi
key_wait 'grep -q "^ outcome = " "$T/screen"' / outcome Enter
if LC_ALL=C.UTF-8 grep -q '^ outcome = rests at 70\.433 °' "$T/screen"; then
    ok "the_outcome_row_says_rests_at_in_degrees_and_5_digits"
else no "the_outcome_row_says_rests_at_in_degrees_and_5_digits" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S"
start rests_ascii 100 30 "" configs/default.cfg --ascii --set panel.hinge_friction_torque=0.3Nm
if grep -q '| rests at 70\.433 deg |' "$T/screen"; then
    ok "the_summary_says_deg_in_ascii"
else no "the_summary_says_deg_in_ascii" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S"
out=$("$D" --batch configs/default.cfg --set panel.hinge_friction_torque=0.3Nm 2>&1)
case "$out" in *"rests at 70.43263 deg after"*) ok "batch_mode_keeps_its_outcome_text" ;;
*) no "batch_mode_keeps_its_outcome_text" "$out" ;; esac
# ---- (d) / finds a section heading: at its first row ------------------------
start find 100 30 "" configs/default.cfg
key_wait 'grep -q "^ requirements\\.\\|search\\|no row" "$T/screen"' / 'requirements ch' Enter
if grep -q '^ requirements\.deploy_time_min: ' "$T/screen"; then
    ok "slash_finds_a_section_heading_at_its_first_row"
else no "slash_finds_a_section_heading_at_its_first_row" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S"
# ---- (e) a terminal without an alternate screen is left clean ---------------
# TERM=vt100 has no smcup/rmcup: what the screen drew stays after endwin
# unless it clears it; the shell's next words then come on a clean screen,
# at its bottom (where the cursor is left)
tmux new-session -d -s vt100 -x 80 -y 24 \
    "TERM=vt100 LANG=C.UTF-8 NO_COLOR=1 XDG_STATE_HOME='$T/state-vt100' '$D' configs/default.cfg; echo AFTER-QUIT; sleep 60"
S=vt100
wait_for 'R_ext [0-9.]+ (Ω|ohm) ' >/dev/null
tmux send-keys -t "$S" q
wait_for '^AFTER-QUIT' >/dev/null
# the screen's rows are gone, and the words after it are on the last rows
# (nothing else left on the screen)
if ! grep -Eq 'terminal_resistance|R_ext|theta|Enter edit' "$T/screen" &&
   [ "$(grep -c . "$T/screen")" -eq 1 ] && grep -n '^AFTER-QUIT' "$T/screen" | grep -Eq '^2[34]:'; then
    ok "quit_on_vt100_leaves_a_clean_screen_with_the_prompt_at_the_bottom"
else no "quit_on_vt100_leaves_a_clean_screen_with_the_prompt_at_the_bottom" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S"
echo "1..$n"

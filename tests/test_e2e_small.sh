#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_small: the screen on a small terminal and the last details of
# issue 27 (item 11), in a real terminal (tmux): at 60x20 a cut label ends
# in '~' (the sheet's rows and the worst-case rows); the help's "more" mark
# never covers help text.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
case "$D" in /*) ;; *) D="$(pwd)/$D" ;; esac
S="small-$$"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
# start SESSION W H [ENV] FILE: the screen on FILE in a session of its own
start() {
    tmux new-session -d -s "$1" -x "$2" -y "$3" \
        "LANG=C.UTF-8 NO_COLOR=1 XDG_STATE_HOME='$T/state-$1' $4 '$D' '$5'; sleep 60"
    S=$1
    wait_for 'deploy [0-9]' >/dev/null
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
echo "1..$n"

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_warnings: the screen is one more face that shows a design's
# warnings as the batch faces do (issue 32, item 1; test_faces_warnings.sh
# has the batch faces).  configs/cases-example.cfg with k_e 1.25 x k_t: the
# design's warning (k_e against k_t) is in the log in batch mode's words,
# and after W the Monte Carlo's run warning (the energy balance in every
# sample) is there as --monte-carlo 2000 says it.  In a real terminal
# (tmux), a server of its own; waits are for the screen to change.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
case "$D" in /*) ;; *) D="$(pwd)/$D" ;; esac
CFG="$(pwd)/configs/cases-example.cfg"
SET='motor.back_emf_constant=0.02 V s/rad'
W='motor.back_emf_constant (0.02 V s/rad) is 1.25 x motor.torque_constant (0.016 N m/A); in SI they are equal: check both against the datasheet'
S="warn"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
"$D" --batch --quiet "$CFG" --set "$SET" --monte-carlo 2000 --seed 1 2>&1 >/dev/null |
    sed -n 's/^deploysim: warning: //p' | grep '^monte carlo: ' >"$T/mc"
tmux new-session -d -s "$S" -x 250 -y 50 \
    "LANG=C.UTF-8 NO_COLOR=1 XDG_STATE_HOME='$T/state' '$D' '$CFG' --set '$SET'; sleep 60"
wait_for 'R_ext [0-9.]+ (Ω|ohm) ' >/dev/null
tmux send-keys -t "$S" W
wait_for 'worst case: [0-9]+ runs' >/dev/null
key_wait 'grep -q "messages of this session" "$T/screen"' L
if grep -qF "warning: $W" "$T/screen"; then ok "the_screen_logs_the_designs_warning_in_batch_modes_words"
else no "the_screen_logs_the_designs_warning_in_batch_modes_words" "$(cat "$T/screen")"; fi
if [ -s "$T/mc" ] && grep -qF "warning (W): $(cat "$T/mc")" "$T/screen"; then
    ok "w_logs_its_monte_carlos_run_warnings_as_monte_carlo_2000_says_them"
else no "w_logs_its_monte_carlos_run_warnings_as_monte_carlo_2000_says_them" "$(cat "$T/mc" "$T/screen")"; fi

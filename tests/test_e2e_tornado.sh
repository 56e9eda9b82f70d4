#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_tornado: the screen's tornado view (T) in a real terminal (tmux)
# on the shipped configs/cases-example.cfg: every bar's key, order, end
# values (on the side of the bar's glyph: low end or high end), swing and
# elasticity are --batch --sensitivity --format json's numbers in the
# screen's 5 digits, for deploy time and, after Tab, latch speed; + moves
# R_ext and the view follows on the worker (the numbers then are batch
# mode's at 51 ohm); Esc and q go back to the sheet; on a design whose runs
# take minutes the view stays live and Esc stops its runs.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
case "$D" in /*) ;; *) D="$(pwd)/$D" ;; esac
S="tornado-$$"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
CFG="$(pwd)/configs/cases-example.cfg"

# matches QUANTITY JSON: the screen's bars against batch mode's JSON lines
# of QUANTITY (their order is the sort by swing), on $T/screen
matches() {
    python3 - "$T/screen" "$2" "$1" <<'PY'
import json, re, sys
screen = open(sys.argv[1], encoding="utf-8").read().splitlines()
rows = [json.loads(l) for l in open(sys.argv[2]) if l.strip()]
rows = [r for r in rows if r["quantity"] == sys.argv[3]]
five = lambda v: float("%.5g" % v)
bad, order = [], []
for line in screen:
    m = re.match(r"^(\S+)\s+(\S+) ([░█│]+) (\S+)\s+(\S+)\s+(\S+)\s*$", line)
    if m and "." in m.group(1):
        order.append(m)
if [m.group(1) for m in order] != [r["key"] for r in rows]:
    bad.append("order %s, batch %s" % ([m.group(1) for m in order], [r["key"] for r in rows]))
for m, r in zip(order, rows):
    left, bar, right = float(m.group(2)), m.group(3), float(m.group(4))
    # the low end's glyph is on the low end's side of the nominal line
    nom = bar.index("│")
    low_left = "░" in bar[:nom] or ("░" not in bar[nom:] and "█" in bar[nom:])
    lo, hi = (left, right) if low_left else (right, left)
    num = lambda t: None if t == "-" else float(t)
    for what, got, want in (("low", lo, r["low"]), ("high", hi, r["high"]), ("swing", num(m.group(5)), r["swing"]),
                            ("elasticity", num(m.group(6)), r["elasticity"])):
        if got != (None if want is None else five(want)):
            bad.append("%s %s: screen %r, batch %r" % (r["key"], what, got, want))
if not rows or bad:
    print("\n".join(bad) or "no rows")
    sys.exit(1)
PY
}

"$D" --batch --quiet "$CFG" --sensitivity --format json >"$T/sens50.json"
"$D" --batch --quiet "$CFG" --set circuit.external_resistance=51ohm --sensitivity --format json >"$T/sens51.json"
"$D" --batch --quiet configs/default.cfg --sensitivity-all 10% --format json >"$T/all.json" 2>/dev/null
check "batch_mode_gives_the_sensitivities" test -s "$T/sens51.json"

# open SESSION FILE: the screen on FILE at 110x34 (S is SESSION)
open_screen() {
    S=$1
    tmux new-session -d -s "$S" -x 110 -y 34 "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$2'; sleep 60"
}
open_screen "tornado-$$" "$CFG"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" T
if wait_for '^spring\.stiffness .*│' && grep -q 'tornado of deploy time \[s\]: nominal 1.5777 s at R_ext 50 Ω' "$T/screen" &&
   grep -q '4 toleranced keys, each at the ends of its band' "$T/screen"; then
    ok "T_shows_the_tornado_of_the_deploy_time"
else no "T_shows_the_tornado_of_the_deploy_time" "$(cat "$T/screen")"; fi
if out=$(matches deploy_time_s "$T/sens50.json"); then ok "its_bars_end_values_and_order_are_batch_modes"
else no "its_bars_end_values_and_order_are_batch_modes" "$out
$(cat "$T/screen")"; fi
if key_wait 'grep -q "tornado of latch speed" "$T/screen"' Tab && grep -q '\[latch speed\]' "$T/screen" &&
   out=$(matches latch_speed_deg_s "$T/sens50.json"); then ok "tab_cycles_the_quantity_to_the_latch_speed"
else no "tab_cycles_the_quantity_to_the_latch_speed" "$out
$(cat "$T/screen")"; fi
tmux send-keys -t "$S" BTab
wait_for 'tornado of deploy time' >/dev/null
# R_ext moves in the view: the bars follow, computed on the worker
tmux send-keys -t "$S" +
if wait_for 'tornado of deploy time \[s\]: nominal [0-9.]+ s at R_ext 51 Ω' && ! grep -q 'recomputing' "$T/screen" &&
   out=$(matches deploy_time_s "$T/sens51.json"); then ok "plus_recomputes_the_tornado_for_51_ohm_as_batch_mode"
else no "plus_recomputes_the_tornado_for_51_ohm_as_batch_mode" "$out
$(cat "$T/screen")"; fi
if key_wait 'grep -q "theta \[" "$T/screen"' Escape && grep -q 'R_ext 51 Ω │' "$T/screen"; then
    ok "esc_goes_back_to_the_sheet"
else no "esc_goes_back_to_the_sheet" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" T
if wait_for 'at R_ext 51 Ω' && key_wait 'grep -q "theta \[" "$T/screen"' q && ! grep -q 'tornado of' "$T/screen"; then
    ok "q_in_the_view_goes_back_to_the_sheet_not_out"
else no "q_in_the_view_goes_back_to_the_sheet_not_out" "$(cat "$T/screen")"; fi
# undo in the view: back to 50 ohm and its numbers
tmux send-keys -t "$S" T u
if wait_for 'at R_ext 50 Ω' && out=$(matches deploy_time_s "$T/sens50.json"); then
    ok "undo_in_the_view_brings_back_the_50_ohm_bars"
else no "undo_in_the_view_brings_back_the_50_ohm_bars" "$out
$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null

# without tolerances: every numeric key at +-10 %, and it says so; the
# bars are --sensitivity-all 10%'s (25 keys: they fit in 34 rows)
open_screen "notol-$$" "$(pwd)/configs/default.cfg"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" T
if wait_for 'no tolerances in the design: [0-9]+ numeric keys at -10 % and \+10 % of their values \(as --sensitivity-all 10%\)' &&
   wait_for '^spring\.preload_angle .*│'; then ok "without_tolerances_every_numeric_key_at_10_percent_said"
else no "without_tolerances_every_numeric_key_at_10_percent_said" "$(cat "$T/screen")"; fi
if out=$(matches deploy_time_s "$T/all.json"); then ok "its_bars_are_sensitivity_all_10_percents"
else no "its_bars_are_sensitivity_all_10_percents" "$out
$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null

# a design whose runs take minutes (test_e2e_live's pendulum): the view
# says what runs, keys still work, Esc stops the tornado's runs
H="$T/home"; mkdir -p "$H"
slow_design "$H/slow.cfg"
open_screen "slow-$$" "$H/slow.cfg"
wait_for 'running the design' >/dev/null
tmux send-keys -t "$S" T
if wait_for 'tornado: the nominal runs first, t = [0-9.e+]+ s \.\.\. \(Esc stops' &&
   grep -q 'computing the sensitivities' "$T/screen"; then ok "a_long_tornado_shows_its_progress"
else no "a_long_tornado_shows_its_progress" "$(cat "$T/screen")"; fi
if key_wait 'grep -q "in the tornado: Tab / Shift-Tab the quantity" "$T/screen"' x; then ok "keys_work_while_the_tornado_runs"
else no "keys_work_while_the_tornado_runs" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape
if wait_for 'stopped: the tornado stopped before its first key' && grep -q 'tornado of\|computing the sensitivities\|stopped before the first key' "$T/screen"; then
    ok "esc_in_the_view_stops_the_tornado_and_stays"
else no "esc_in_the_view_stops_the_tornado_and_stays" "$(cat "$T/screen")"; fi
if key_wait 'grep -q "deploysim  tornado" "$T/before" && ! grep -q "deploysim  tornado" "$T/screen" && grep -q "running the design" "$T/screen"' Escape; then
    ok "esc_again_goes_back_to_the_sheet"
else no "esc_again_goes_back_to_the_sheet" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null

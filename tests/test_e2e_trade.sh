#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e_trade: the screen's hardware trade (H, issue 28 item 3) in a real
# terminal (tmux): it runs in the background (the screen answers keys
# meanwhile), its ranked table is --batch --select's on the same design row
# by row with the verdict marks, Enter loads the chosen row (motor,
# gearhead, ratio, R_ext) and u undoes it, Esc stops it keeping the rows
# judged, and the help lists the key.  Waits are for the screen, never for
# time (tests/tmux.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
case $D in /*) ;; *) D=$(pwd)/$D ;; esac
S="deploysim-e2e-trade-$$"
. "$(dirname "$0")/tmux.sh"
REQ='--set requirements.deploy_time_max=8s --set requirements.latch_speed_max=10deg/s'
start() { # SESSION: the default design with the README's requirements, 200x50, monochrome
    tmux new-session -d -s "$1" -x 200 -y 50 \
        "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' $REQ; sleep 30"
}
"$D" --batch --quiet $REQ --select >"$T/batch.txt" 2>/dev/null &
bpid=$!
start "$S"
wait_for 'deploy [0-9]' >/dev/null

# H starts the trade; the screen takes keys while it runs: q returns to the
# sheet, whose status line shows the trade's progress, and H shows it again
tmux send-keys -t "$S" H
if wait_for 'H: the hardware trade: [0-9]+ of [0-9]+ combinations judged' &&
   key_wait 'grep -q "H: the hardware trade: .* combinations judged" "$T/screen" && grep -q "motor" "$T/screen" && ! grep -q "ranked as --batch --select" "$T/screen"' q &&
   key_wait 'grep -q "ranked as --batch --select" "$T/screen"' H; then
    ok "H_runs_the_trade_in_the_background_and_the_screen_takes_keys_meanwhile"
else no "H_runs_the_trade_in_the_background_and_the_screen_takes_keys_meanwhile" "$(cat "$T/screen")"; fi

# the table, when done, is --batch --select's on the same design, row by row
wait_for 'H: [0-9]+ combinations judged, [0-9]+ pass' >/dev/null
cp "$T/screen" "$T/top"
key_wait 'grep -q "^. *1060" "$T/screen"' End
cp "$T/screen" "$T/bottom"
wait "$bpid"
if python3 - "$T/top" "$T/bottom" "$T/batch.txt" <<'PY'
import re, sys
row = re.compile(r"^ *[0-9]+[! ] ")
batch = [l.rstrip() for l in open(sys.argv[3]) if row.match(l)]
assert len(batch) > 100, len(batch)
marks = {"passes": "✓", "fails": "✗", "unreachable": "-"}
shown = 0
for f in sys.argv[1:3]:
    for l in open(f).read().splitlines():
        if len(l) > 2 and l[1] == " " and row.match(l[2:]):
            text = l[2:].rstrip()
            k = int(text.split()[0].rstrip("!"))
            assert text == batch[k - 1], (text, batch[k - 1])
            assert l[0] == marks[text.split()[1]], l
            shown += 1
assert shown >= 80, shown
top = open(sys.argv[1]).read()
n = {v: sum(1 for b in batch if b.split()[1] == v) for v in marks}
assert "%d combinations: %d pass, %d fail, %d unreachable" % (len(batch), n["passes"], n["fails"], n["unreachable"]) in top, n
PY
then ok "the_screens_table_is_batch_selects_row_by_row_with_its_verdict_marks"
else no "the_screens_table_is_batch_selects_row_by_row_with_its_verdict_marks" "$(cat "$T/top")"; fi

# Enter loads the chosen row (Home, then two down: row 3) into the sheet; u undoes it
r3=$(grep -E '^ +3[! ] ' "$T/batch.txt")
m3=$(echo "$r3" | awk '{print $3}'); g3=$(echo "$r3" | awk '{print $4}'); n3=$(echo "$r3" | awk '{print $5}')
"$D" --batch --quiet $REQ --set motor="$m3" --set gearbox="$g3" --format json 2>/dev/null | head -n 1 >"$T/m3.json"
tmux send-keys -t "$S" Home Down Down
key_wait 'grep -q "row 3 loaded" "$T/screen"' Enter
if grep -q "row 3 loaded: motor $m3, gearbox $g3 ($n3:1)" "$T/screen" &&
   python3 - "$T/screen" "$T/batch.txt" <<'PY'
import re, sys
scr = open(sys.argv[1]).read()
b = [l for l in open(sys.argv[2]) if re.match(r"^ +3[! ] ", l)][0].split()
ratio, rext = b[4], b[9]
assert re.search(r"^  ratio +%s\b" % re.escape(ratio), scr, re.M), ratio
m = re.search(r"R_ext ([0-9.e+-]+) Ω │", scr)
assert m and abs(float(m.group(1)) - float(rext)) <= 1e-3 * max(1, float(rext)), (m and m.group(1), rext)
PY
then ok "enter_loads_the_rows_motor_gearhead_ratio_and_r_ext"
else no "enter_loads_the_rows_motor_gearhead_ratio_and_r_ext" "$(cat "$T/screen")"; fi
key_wait 'grep -q "undone: motor.name" "$T/screen"' u
if grep -q 'FAULHABER 2232 U 012 SR' "$T/screen" && grep -q 'R_ext 50 Ω' "$T/screen"; then
    ok "u_undoes_the_load_in_one_step"
else no "u_undoes_the_load_in_one_step" "$(cat "$T/screen")"; fi

# the help lists H (the one key table drives it)
key_wait 'grep -q "deploysim keys" "$T/screen"' '?'
if grep -Eq '^ H +hardware trade' "$T/screen"; then ok "the_help_lists_H"
else no "the_help_lists_H" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S"

# Esc stops the trade, keeping the rows judged, ranked among themselves
start "$S-esc"
S="$S-esc"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" H
wait_for 'H: the hardware trade: [1-9][0-9]* of [0-9]+ combinations judged' >/dev/null
tmux send-keys -t "$S" Escape
if wait_for 'stopped: the trade judged [0-9]+ of 1060 combinations' &&
   python3 - "$T/screen" <<'PY'
import re, sys
scr = open(sys.argv[1]).read()
m = re.search(r"stopped: the trade judged ([0-9]+) of 1060 combinations", scr)
n = int(m.group(1))
assert 0 < n < 1060, n
assert "(stopped: %d of 1060 judged)" % n in scr, scr
ranks = [int(l[2:].split()[0].rstrip("!")) for l in scr.splitlines() if re.match(r"^. +[0-9]+[! ] ", l)]
assert ranks == list(range(1, len(ranks) + 1)) and len(ranks) == min(n, 44), (ranks, n)
PY
then ok "esc_stops_the_trade_keeping_the_rows_judged"
else no "esc_stops_the_trade_keeping_the_rows_judged" "$(cat "$T/screen")"; fi

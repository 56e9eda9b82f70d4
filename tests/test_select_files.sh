#!/bin/sh
# SPDX-License-Identifier: MIT
# test_select_files: what --select writes besides its table (issue 28):
# the design report's "Hardware trade" section (--report FILE --select),
# checked against the trade's own JSON row by row; --pick N --export FILE
# over a design file with comments, an @include and units, kept as the
# screen's w keeps them; the progress line and Ctrl-C; each row's design
# warnings.  Prints "ok N - name" or "not ok N - name" per check.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
pycheck() { name=$1; shift; if python3 -c "$@" 2>"$T/pyerr"; then ok "$name"; else no "$name" "$(cat "$T/pyerr")"; fi; }

REQ='--set requirements.deploy_time_max=8s --set requirements.latch_speed_max=10deg/s'
# the trade over the paper's own 2232 U and 2224 U motors on the 22/7
sel() { "$D" --batch --select --motors 'faulhaber-22*' --gearheads 'faulhaber-22-7*' $REQ "$@"; }

# -- the report's hardware trade ---------------------------------------------------------------
sel --quiet --report "$T/r.md" --format json >"$T/r.json" 2>"$T/err"; rc=$?
check "report_with_select_exits_0_and_writes_the_report" sh -c "[ $rc -eq 0 ] && [ -s '$T/r.md' ] && [ -s '$T/r-deployment.svg' ]"
pycheck "the_reports_hardware_trade_table_is_the_trades_json_row_by_row" '
import json, re, sys
md = open(sys.argv[1], encoding="utf-8").read()
assert "[Hardware trade](#hardware-trade)" in md
sec = md.split("\n## Hardware trade\n", 1)[1].split("\n## ", 1)[0]
rows = [json.loads(l) for l in open(sys.argv[2])]
cells = [[c.strip() for c in l.strip().strip("|").split("|")] for l in sec.splitlines() if re.match(r"^\| [0-9]+ \|", l)]
assert len(cells) == len(rows) == 3, (len(cells), len(rows))
unesc = lambda s: s.replace("\\", "")
g = lambda x: "-" if x is None else "%.4g" % x
for c, r in zip(cells, rows):
    assert int(c[0]) == r["rank"]
    assert c[1].strip("*") in (r["verdict"],) or (c[1] == "**fails**" and r["verdict"] == "fails"), (c, r)
    assert unesc(c[2]) == r["motor"] and unesc(c[3]) == r["gearhead"], c
    assert float(c[4]) == r["ratio"]
    assert c[5] == "%.4g" % r["short_circuit_damping_nms_rad"], (c[5], r)
    assert c[6] == ("-" if r["window"] is None else "%.4g .. %.4g" % tuple(r["window"])), (c[6], r["window"])
    assert c[7] == g(r["r_ext_ohm"]), (c[7], r["r_ext_ohm"])
    assert c[9] == ("rigid latch" if r["rigid_latch"] else g(r["gear_torque_nm"])), c[9]
    if r["fails"]:
        assert unesc(r["fails"]).replace(">", "&gt;").replace("<", "&lt;") in unesc(sec), r["fails"]
cmds = re.search(r"```sh\n(.*?)```", sec, re.S).group(1).splitlines()
for r in rows:
    assert r["command"] in cmds, r["command"]
    for c in r["case_commands"]:
        assert c in cmds, c
assert "damping of" in sec and "rigid" in sec   # the trade notes
' "$T/r.md" "$T/r.json"
"$D" --batch --quiet $REQ --report "$T/plain.md" >/dev/null 2>&1
pycheck "the_rest_of_the_report_is_the_plain_reports" '
import sys
a = open(sys.argv[1]).read().split("\n## ")
b = open(sys.argv[2]).read().split("\n## ")
a = [s for s in a if not s.startswith("Hardware trade")]
strip = lambda p: [s for s in p[1:] if not s.startswith("Plots")]
assert strip(a) == strip(b), [x[:60] for x in strip(a)]
' "$T/r.md" "$T/plain.md"
: >"$T/taken.md"
sel --quiet --report "$T/taken.md" >"$T/out" 2>"$T/err"; rc=$?
check "an_existing_report_is_refused_before_the_trade_runs" sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q -- '--report.*exists' '$T/err' && [ ! -s '$T/taken.md' ]"

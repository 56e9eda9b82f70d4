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
cells = [[c.strip() for c in l.strip().strip("|").split("|")] for l in sec.splitlines() if re.match(r"^\| [0-9]+( !)? \|", l)]
assert len(cells) == len(rows) == 3, (len(cells), len(rows))
unesc = lambda s: s.replace("\\", "")
g = lambda x: "-" if x is None else "%.4g" % x
for c, r in zip(cells, rows):
    assert int(c[0].rstrip(" !")) == r["rank"] and c[0].endswith("!") == bool(r["warnings"]), (c[0], r["warnings"])
    for w in r["warnings"]:
        assert unesc(w) in unesc(sec), w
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

# -- --pick N --export FILE: the user's file edited, as w edits it -----------------------------------
mkdir -p "$T/e/sub"
printf '# the panel we always use\npanel = "paper-honeycomb-60x60";\n' >"$T/e/common.cfg"
cat >"$T/e/my.cfg" <<'CFG'
# my deployment: the paper's hinge
@include "common.cfg"
motor = "faulhaber-2232u012sr";   # the motor we have now
gearbox = "faulhaber-22-7-159";
spring = {
  stiffness = "150 mN m/rad";  # measured 2026-11
  preload_angle = "180 deg";
};
circuit = { external_resistance = "50 ohm"; };  # to be chosen
requirements = {
  deploy_time_max = "8 s";
  latch_speed_max = "10 deg/s";   # the latch's rating
};
CFG
for g in 'faulhaber-22-7*' 'maxon-gp16*'; do
    k=$((k + 1))
    "$D" --batch "$T/e/my.cfg" --select --motors 'faulhaber-2232*' --gearheads "$g" --pick 1 --export "$T/e/out$k.cfg" \
        --format json >"$T/e/sel$k.json" 2>"$T/e/err$k"; rc=$?
    # the exported design runs as the row's own command at its R_ext
    python3 -c '
import json, shlex, sys
r = json.loads(open(sys.argv[1]).readline())
print(" ".join(shlex.quote(w) for w in shlex.split(r["command"])[1:-1] + ["--rext", "%.17g" % r["r_ext_ohm"]]))
' "$T/e/sel$k.json" >"$T/e/words$k"
    eval "\"\$D\" $(cat "$T/e/words$k") --format json --quiet" 2>/dev/null | head -n 1 >"$T/e/row$k.json"
    "$D" --batch "$T/e/out$k.cfg" --format json --quiet 2>/dev/null | head -n 1 >"$T/e/exp$k.json"
    pycheck "the_export_${k}_keeps_every_comment_the_include_and_unchanged_line_and_runs_as_the_rows_command" '
import json, sys
assert sys.argv[5] == "0", "exit status " + sys.argv[5]
old = open(sys.argv[1]).read().splitlines(); new = open(sys.argv[2]).read().splitlines()
for l in old:
    if l.lstrip().startswith("#") or l.startswith("@include"):
        assert l in new, l
    if "#" in l:
        assert l.split("#", 1)[1] in "\n".join(new), l   # a rewritten line keeps its comment
changed = [l for l in old if l not in new]
assert all(("motor" in l or "gearbox" in l or "external_resistance" in l) for l in changed), changed
assert len(changed) <= 3, changed
assert any("150 mN m/rad" in l for l in new) and any("\"10 deg/s\"" in l for l in new)   # units as typed
# the row JSON gives R_ext to 10 digits: the runs agree to about that
def same(a, b, at):
    if isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= 1e-7 * max(abs(a), abs(b)) + 1e-9, (at, a, b)
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), at
        for k in a: same(a[k], b[k], at + "." + k)
    elif isinstance(a, list):
        assert len(a) == len(b), at
        for i, (x, y) in enumerate(zip(a, b)): same(x, y, "%s[%d]" % (at, i))
    else:
        assert a == b, (at, a, b)
same(json.loads(open(sys.argv[3]).read()), json.loads(open(sys.argv[4]).read()), "run")
' "$T/e/my.cfg" "$T/e/out$k.cfg" "$T/e/row$k.json" "$T/e/exp$k.json" $rc
done
"$D" --batch "$T/e/my.cfg" --select --motors 'faulhaber-2232*' --gearheads 'faulhaber-22-7*' --pick 2 --export "$T/e/sub/out.cfg" \
    >/dev/null 2>"$T/e/err"; rc=$?
check "an_export_where_the_include_does_not_resolve_is_the_generated_form_with_a_warning" sh -c "[ $rc -eq 0 ] && grep -q 'warning: --export .*generated form.*common.cfg' '$T/e/err' && '$D' --batch '$T/e/sub/out.cfg' --quiet >/dev/null 2>&1"

# -- the progress line, --quiet, and Ctrl-C --------------------------------------------------------------
STOP="python3 $(pwd)/tests/stopstudy.py"
case $D in /*) DA=$D ;; *) DA=$(pwd)/$D ;; esac
mkdir -p "$T/p1" "$T/p2"
$STOP "$T/p1" "deploysim: --select: " none -- "$DA" --batch $REQ --select --motors 'faulhaber-22*' >"$T/p1.json"
$STOP "$T/p2" "deploysim: --select: " none -- "$DA" --batch $REQ --select --motors 'faulhaber-22*' --quiet >"$T/p2.json"
pycheck "the_progress_line_is_on_the_terminal_and_quiet_drops_it" '
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a["status"] == 0 and a["seen"] and "combinations judged" in a["err"] and "Ctrl-C stops" in a["err"], a
assert b["status"] == 0 and not b["seen"] and "--select:" not in b["err"], b
' "$T/p1.json" "$T/p2.json"
for sig in INT:130 TERM:143; do
    d="$T/s${sig%%:*}"; mkdir -p "$d"
    $STOP "$d" "deploysim: --select: " "${sig%%:*}" -- "$DA" --batch $REQ --select --pick 1 --export x.cfg --report r.md >"$d.json"
    pycheck "${sig%%:*}_stops_the_trade_with_${sig#*:}_naming_what_was_done_and_writes_no_file" '
import json, os, re, sys
r = json.load(open(sys.argv[1])); d = sys.argv[2]; st = int(sys.argv[3])
assert r["seen"] and r["sent"] and r["status"] == st, r
m = re.search(r"--select stopped: ([0-9]+) of ([0-9]+) combinations judged; the table above holds those", r["err"])
assert m and int(m.group(1)) < int(m.group(2)), r["err"]
assert "the export is not written" in r["err"] and "the report is not written" in r["err"], r["err"]
rows = [l for l in open(os.path.join(d, "stdout")) if re.match(r"^ *[0-9]+[! ] ", l)]
assert len(rows) == int(m.group(1)), (len(rows), m.group(1))
assert sorted(os.listdir(d)) == ["stdout"], os.listdir(d)   # no export, report, figure or temporary file
' "$d.json" "$d" "${sig#*:}"
done

# -- each row carries its design warnings ------------------------------------------------------------------
for f in json csv text; do
    "$D" --batch --quiet $REQ --select --motors 'faulhaber-22*' --gearheads 'faulhaber-22-7*' --format $f >"$T/w.$f" 2>/dev/null
done
pycheck "each_row_carries_its_designs_warnings_in_json_csv_and_a_mark_in_text" '
import csv, json, re, shlex, subprocess, sys
D = sys.argv[4]
js = [json.loads(l) for l in open(sys.argv[1])]
cs = list(csv.DictReader(open(sys.argv[2])))
tx = [l for l in open(sys.argv[3]) if re.match(r"^ +[0-9]+[! ] ", l)]
assert len(js) == len(cs) == len(tx) == 3
assert any(r["warnings"] for r in js) and not all(r["warnings"] for r in js), [r["warnings"] for r in js]
for r, c, t in zip(js, cs, tx):
    assert c["warnings"] == "; ".join(r["warnings"]), (c["warnings"], r["warnings"])
    assert (t.split()[0].endswith("!")) == bool(r["warnings"]), (t, r["warnings"])
    words = shlex.split(r["command"])[1:-1]
    if r["r_ext_ohm"] is not None:
        words += ["--rext", "%.17g" % r["r_ext_ohm"]]
    err = subprocess.run([D] + words, capture_output=True, text=True).stderr
    said = [l[len("deploysim: warning: "):] for l in err.splitlines() if l.startswith("deploysim: warning: ")]
    for w in r["warnings"]:
        assert w in said, (w, said)
' "$T/w.json" "$T/w.csv" "$T/w.text" "$D"

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_hardening3: what the third fuzzing and fault-injection campaign found
# (issue 30), one section an item.  Prints "ok N - name" or "not ok N - name"
# per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
case $D in /*) ;; *) D=$(pwd)/$D ;; esac
C=$(pwd)/configs
. tests/tap.sh

# (the sections, by item of issue 30, go here, each ending with a blank line)

# item 1: long work shows signs of life and says why it is long; a quantity
# that cannot depend on the key is said at once
STOP="python3 $(pwd)/tests/stopstudy.py"
LATCH='--set latch.stiffness=1e6'
mkdir -p "$T/i1"
"$D" --batch --solve latch_speed=50deg/s --for latch.stiffness --within 0:1e9 >"$T/i1/out" 2>"$T/i1/err"; rc=$?
"$D" --batch --format json --set latch.stiffness=0 >"$T/i1/k0.json" 2>/dev/null
"$D" --batch --format json --set latch.stiffness=1e9 >"$T/i1/k9.json" 2>/dev/null
if [ $rc -eq 2 ] && [ ! -s "$T/i1/out" ] && grep -q 'latch_speed does not depend on latch.stiffness' "$T/i1/err" &&
   python3 - "$T/i1/k0.json" "$T/i1/k9.json" <<'PY'
import json, sys
a, b = (json.loads(open(f).readline()) for f in sys.argv[1:])
# the claim, checked on the runs: the same arrival with a rigid and the stiffest latch
assert a["latch_impacts"] is None and b["latch_impacts"] > 10, (a["latch_impacts"], b["latch_impacts"])
for k in ("deploy_time_s", "latch_speed_deg_s", "latch_kinetic_energy_j"):
    assert a[k] == b[k], (k, a[k], b[k])
PY
then ok "item 1: a solve of a quantity that cannot depend on the key is refused at once, and the runs agree"
else no "item 1: a solve of a quantity that cannot depend on the key is refused at once, and the runs agree" \
    "rc=$rc $(cat "$T/i1/err")"; fi
# so does a calibration of a key no measurement depends on (it ran 27 s)
"$D" --batch --calibrate latch.stiffness --measured r_ext=50ohm,deploy_time=1.3618s >"$T/i1/cout" 2>"$T/i1/cerr"; rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/i1/cout" ] && grep -q 'no measurement depends on it' "$T/i1/cerr"; then
    ok "item 1: a calibration of a key no measurement depends on is refused at once"
else no "item 1: a calibration of a key no measurement depends on is refused at once" "rc=$rc $(cat "$T/i1/cerr")"; fi
# every study draws its progress line on a terminal (from its first run, with
# DEPLOYSIM_PROGRESS_AFTER=0) and ends well
for m in "--solve|--solve deploy_time=8s" "--design-window|$C/cases-example.cfg --design-window" \
         "--worst-case|$C/cases-example.cfg --worst-case" "--monte-carlo|$C/cases-example.cfg --monte-carlo 2000" \
         "--report|$C/cases-example.cfg --report r.md" \
         "--calibrate|--calibrate gearbox.backdrive_efficiency --measured deploy_time=2s"; do
    what=${m%%|*}; rm -rf "$T/i1/p"; mkdir -p "$T/i1/p"
    res=$($STOP "$T/i1/p" "deploysim: $what: " none -- "$D" --batch ${m#*|})
    if printf '%s' "$res" | python3 -c '
import json, sys
r = json.load(sys.stdin)
assert r["status"] == 0 and r["seen"] and "Ctrl-C stops" in r["err"] and not r["left"], r' 2>"$T/i1/why"
    then ok "item 1: $what shows its progress on a terminal"
    else no "item 1: $what shows its progress on a terminal" "$(cat "$T/i1/why")"; fi
done
# a search whose runs are slow says so at once, with why (dp45 on the stiff
# full model), and stops on Ctrl-C with what it did
rm -rf "$T/i1/p"; mkdir -p "$T/i1/p"
res=$($STOP "$T/i1/p" "note: --solve: a run takes" INT -- "$D" --batch --solve deploy_time=8s --solver dp45 \
      --within 500:2000)
if printf '%s' "$res" | python3 -c '
import json, sys
r = json.load(sys.stdin)
e = r["err"]
assert r["status"] == 130 and r["seen"], r
assert "dp45, the full model" in e and "The full model is stiff" in e and "min more" in e, e
assert "interrupted: --solve stopped after" in e and "no answer" in e, e' 2>"$T/i1/why"
then ok "item 1: a search of slow runs says how long it takes and why"
else no "item 1: a search of slow runs says how long it takes and why" "$(cat "$T/i1/why")"; fi

# item 2: SIGINT, SIGTERM, SIGHUP in every study: what is done is said (a
# Monte Carlo's finished samples are the exact Monte Carlo of that many), no
# temporary file is left, the status is 128 + the signal
mkdir -p "$T/i2"
stopcheck() { # NAME MARKER SIGNAL STATUS PYTHON-ASSERTS ARGS...
    name=$1 marker=$2 sig=$3 st=$4 py=$5; shift 5
    rm -rf "$T/i2/p"; mkdir -p "$T/i2/p"
    res=$($STOP "$T/i2/p" "$marker" "$sig" -- "$D" --batch "$@")
    if printf '%s' "$res" | python3 -c "
import json, os, sys
r = json.load(sys.stdin)
e, out = r['err'], open('$T/i2/p/stdout').read()
assert r['seen'] and r['status'] == $st and not r['left'], r
$py" 2>"$T/i2/why"
    then ok "item 2: $name"
    else no "item 2: $name" "$(cat "$T/i2/why")"; fi
}
stopcheck "ctrl_c_stops_a_worst_case_saying_how_far_it_came" "deploysim: --worst-case: " INT 130 '
assert "interrupted: the worst-case search stopped after" in e and "no worst case" in e, e
assert out == "", out' "$C/cases-example.cfg" $LATCH --worst-case --format json
stopcheck "sigterm_stops_a_monte_carlo_with_the_samples_done_as_its_summary" " samples, about " TERM 143 '
import re, subprocess
k = int(re.search(r"terminated: (\d+) of 20000 samples done", e).group(1))
assert 0 < k < 20000, e
assert "exactly the Monte Carlo of that many samples" in e and "--sample-range %d:20000" % k in e, e
# the summary of the k samples done is the Monte Carlo of k samples, run whole
whole = subprocess.run(["'"$D"'", "--batch", "'"$C"'/cases-example.cfg", "--set", "latch.stiffness=1e6",
                        "--monte-carlo", str(k)], capture_output=True, text=True, check=True).stdout
assert out == whole, (out, whole)
rows = open("'"$T"'/i2/p/s.csv").read().splitlines()
assert rows[0].endswith(" range=0:%d" % k) or " range=0:%d " % k in rows[0], rows[0]
assert [int(l.split(",")[0]) for l in rows[3:]] == list(range(k)), rows[3:5]' \
    "$C/cases-example.cfg" $LATCH --monte-carlo 20000 --samples-out s.csv
stopcheck "sighup_stops_a_solve_and_writes_no_export" "deploysim: --solve: " HUP 129 '
assert "hung up: --solve stopped after" in e and "the export is not written" in e, e
assert not os.path.exists("'"$T"'/i2/p/e.cfg") and out == "", os.listdir("'"$T"'/i2/p")' \
    --solve deploy_time=8s --solver dp45 --export e.cfg
stopcheck "ctrl_c_stops_a_design_window" "deploysim: --design-window: " INT 130 '
assert "interrupted: --design-window stopped after" in e and "no answer" in e, e' \
    "$C/cases-example.cfg" --design-window --solver dp45
stopcheck "ctrl_c_stops_a_calibration_with_no_fit_and_no_export" "deploysim: --calibrate: " INT 130 '
assert "interrupted: --calibrate: the fit stopped after" in e and "no fit, nothing exported" in e, e
assert sorted(os.listdir("'"$T"'/i2/p")) == ["stdout"] and out == "", (os.listdir("'"$T"'/i2/p"), out)' \
    --calibrate gearbox.backdrive_efficiency --measured deploy_time=2s --solver dp45 --export e.cfg
stopcheck "ctrl_c_stops_a_report_and_writes_none_of_its_files" "deploysim: --report: " INT 130 '
assert "interrupted: --report stopped" in e and "not written" in e, e
assert sorted(os.listdir("'"$T"'/i2/p")) == ["stdout"], os.listdir("'"$T"'/i2/p")' \
    "$C/cases-example.cfg" $LATCH --report r.md --plot p.svg


# item 3: hostile text (control characters, HTML, Markdown) from design files
# and presets reaches no terminal or document raw; valid UTF-8 stays as it is
HOSTILE='\x1b]0;pwned\x07\x1b[31mRED <script>alert(1)</script> *x* _y_ [l](u) | z'
mkdir -p "$T/xdg/deploysim/motors"
{ printf 'motor = {\n  name = "%s";\n  source = "src %s \\xc2\\x9b";\n' "$HOSTILE" "$HOSTILE"
  grep -v -e '^motor = {' -e '^  name = ' -e '^  source = ' "$C/motors/faulhaber-2232u012sr.cfg"
} >"$T/xdg/deploysim/motors/evil.cfg"
printf '@include "%s/default.cfg"\nmotor = "evil";\n' "$C" >"$T/h.cfg"
# a path with control characters and markup (the reports' and plots' titles)
HP="$T/$(printf 'p\033[2J\007<i>&')"
mkdir -p "$HP" && cp "$T/h.cfg" "$HP/h.cfg"
# a design naming Japanese text: kept as it is everywhere
printf '@include "%s/default.cfg"\nmotor = { name = "太陽モーター"; source = "データシート 第2版"; };\n' "$C" >"$T/jp.cfg"
export XDG_CONFIG_HOME="$T/xdg"
raw() { LC_ALL=C grep -q "$(printf '[\001-\010\013-\037\177]')" "$1" ||
        python3 -c 'import sys; sys.exit(0 if b"\xc2\x9b" in open(sys.argv[1], "rb").read() else 1)' "$1"; }
shows() { grep -qF -- "$2" "$1"; }   # FILE TEXT: TEXT in FILE as it is
(cd "$T" && "$D" --batch "$HP/h.cfg" >text.out 2>text.err)
if ! raw "$T/text.out" && ! raw "$T/text.err" && shows "$T/text.err" 'source: src \x1b]0;pwned\x07\x1b[31mRED' &&
   shows "$T/text.err" '\u009b' && shows "$T/text.out" 'deploysim: '"$T"'/p\x1b[2J\x07<i>&/h.cfg'; then
    ok "text_output_shows_control_characters_escaped"
else no "text_output_shows_control_characters_escaped" "$(cat -v "$T/text.out" "$T/text.err" | grep -a -e note: -e deploysim: | head -3)"; fi
"$D" --batch "$T/h.cfg" --format json >"$T/json.out" 2>&1
if python3 - "$T/json.out" <<'PY'
import json, sys
want = "src \x1b]0;pwned\x07\x1b[31mRED <script>alert(1)</script> *x* _y_ [l](u) | z \x9b"
rows = [json.loads(l) for l in open(sys.argv[1], encoding="utf-8")]
sys.exit(0 if any(n == "motor: preset evil; source: " + want for n in rows[0]["notes"]) else 1)
PY
then ok "json_notes_carry_the_source_exactly_as_valid_json"
else no "json_notes_carry_the_source_exactly_as_valid_json" "$(cat -v "$T/json.out" | head -c 600)"; fi
"$D" --batch "$HP/h.cfg" --format csv >"$T/csv.out" 2>"$T/csv.err"
if ! raw "$T/csv.out" && ! raw "$T/csv.err" && python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1], encoding="utf-8", newline="")))
sys.exit(0 if len(rows) == 2 and len(rows[0]) == len(rows[1]) else 1)' "$T/csv.out"
then ok "csv_output_is_quoted_without_raw_control_bytes"
else no "csv_output_is_quoted_without_raw_control_bytes" "$(cat -v "$T/csv.out" "$T/csv.err" | head -c 600)"; fi
rm -f "$T"/*.md "$T"/*.svg
(cd "$T" && "$D" --batch "$HP/h.cfg" --report r.md --plot p.svg >/dev/null 2>&1)
if [ -s "$T/r.md" ] && ! raw "$T/r.md" && ! grep -q '<script>\|<i>' "$T/r.md" &&
   shows "$T/r.md" '| motor.name | \\x1b\]0;pwned\\x07\\x1b\[31mRED &lt;script&gt;alert(1)&lt;/script&gt; \*x\* \_y\_ \[l\](u) \| z |' &&
   shows "$T/r.md" '# Design report: '"$T"'/p\\x1b\[2J\\x07&lt;i&gt;&amp;/h.cfg'; then
    ok "report_escapes_control_characters_html_and_markdown_in_design_text"
else no "report_escapes_control_characters_html_and_markdown_in_design_text" "$(grep -a -e motor.name -e '^# ' "$T/r.md" | cat -v)"; fi
if python3 - "$T/p.svg" "$T/r-deployment.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
for f in sys.argv[1:]:
    raw = open(f, "rb").read()
    if any(b < 0x20 and b not in b"\t\n\r" for b in raw):
        sys.exit(1)
    title = ET.parse(f).getroot().find("{http://www.w3.org/2000/svg}title")
    if title is None or "/p\\x1b[2J\\x07<i>&/h.cfg" not in title.text:
        sys.exit(1)
PY
then ok "svg_titles_are_xml_escaped_with_control_characters_shown"
else no "svg_titles_are_xml_escaped_with_control_characters_shown" "$(grep -a -m2 '<title' "$T/p.svg" | cat -v)"; fi
"$D" --list-presets motor >"$T/list.out" 2>&1
if ! raw "$T/list.out" && shows "$T/list.out" 'evil                       motor     \x1b]0;pwned\x07\x1b[31mRED <scr ' &&
   shows "$T/list.out" "source: src \\x1b]0;pwned\\x07\\x1b[31mRED <script>alert(1)</script> *x* _y_ [l](u) | z \\u009b"; then
    ok "list_presets_text_shows_control_characters_escaped"
else no "list_presets_text_shows_control_characters_escaped" "$(grep -a evil -A1 "$T/list.out" | cat -v)"; fi
"$D" --list-presets motor --format json >"$T/list.json" 2>&1
if python3 - "$T/list.json" <<'PY'
import json, sys
want = "\x1b]0;pwned\x07\x1b[31mRED <script>alert(1)</script> *x* _y_ [l](u) | z"
rows = [json.loads(l) for l in open(sys.argv[1], encoding="utf-8")]
evil = [r for r in rows if r["name"] == "evil"]
sys.exit(0 if evil and evil[0]["title"] == want and evil[0]["source"] == "src " + want + " \x9b" else 1)
PY
then ok "list_presets_json_carries_the_text_exactly"
else no "list_presets_json_carries_the_text_exactly" "$(grep -a evil "$T/list.json" | cat -v)"; fi
# a message quoting a hostile value (an error on stderr)
"$D" --batch "$T/h.cfg" --set "motor.terminal_resistance=$(printf '\033]0;pwned\007') ohm" >"$T/err.out" 2>&1
if ! raw "$T/err.out" && shows "$T/err.out" '\x1b]0;pwned\x07'; then ok "messages_show_control_characters_escaped"
else no "messages_show_control_characters_escaped" "$(cat -v "$T/err.out")"; fi
rm -f "$T"/*.md "$T"/*.svg
(cd "$T" && "$D" --batch jp.cfg --report r.md >jp.out 2>&1)
if shows "$T/jp.out" 'source: データシート 第2版' && shows "$T/r.md" '| motor.name | 太陽モーター |'; then
    ok "utf8_names_stay_as_they_are"
else no "utf8_names_stay_as_they_are" "$(grep -a -e note -e motor.name "$T/jp.out" "$T/r.md")"; fi
# the screen: the name escaped and cut inside its column (ncurses' own ^[ took
# cells the cut did not count), the path in the title escaped
S="hostile"
. tests/tmux.sh
tmux new-session -d -s "$S" -x 120 -y 30 \
    "NO_COLOR=1 LANG=C.UTF-8 XDG_STATE_HOME='$T/state' XDG_CONFIG_HOME='$T/xdg' '$D' '$HP/h.cfg'; sleep 30"
if wait_for '^  name ' && grep -qF '  name                          \x1b]0;pwned\x07\x1b~ ' "$T/screen" &&
   grep -qF 'p\x1b[2J\x07<i>&/h.cfg' "$T/screen"; then ok "screen_shows_control_characters_escaped"
else no "screen_shows_control_characters_escaped" "$(grep -e deploysim -e '^  name' "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null
unset XDG_CONFIG_HOME

# (found beside item 3) a preset that leaves a key figure out lists it as
# null, not nan: the listing stays JSON
mkdir -p "$T/xdg-half/deploysim/motors"
printf 'motor = { name = "half"; terminal_resistance = 4.0; };\n' >"$T/xdg-half/deploysim/motors/half.cfg"
XDG_CONFIG_HOME="$T/xdg-half" "$D" --list-presets motor --format json >"$T/half.json" 2>&1
if python3 -c '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
h = [r for r in rows if r["name"] == "half"][0]
sys.exit(0 if h["torque_constant_n_m_a"] is None and h["terminal_resistance_ohm"] == 4 else 1)' "$T/half.json" 2>/dev/null
then ok "a_preset_missing_a_figure_lists_it_as_null_in_json"
else no "a_preset_missing_a_figure_lists_it_as_null_in_json" "$(grep half "$T/half.json")"; fi
# item 8: a reader that goes away stops deploysim quietly: no message, the
# status of a SIGPIPE death (141), no temporary file left (text, JSON, CSV,
# --sweep; --trajectory and --monte-carlo's --samples-out beside the pipe)
# (READER: head -n 2, or true for a reader gone before the first write)
# (in a folder of its own, P: what other sections wrote stays in $T)
P=$T/pipe
mkdir -p "$P"
pipe_quiet() {
    what=$1
    reader=$2
    shift 2
    rm -f "$T/err" "$T/rc"
    { "$D" "$@" 2>"$T/err"; echo $? >"$T/rc"; } | $reader >/dev/null
    rc=$(cat "$T/rc")
    left=$(ls -A "$P")
    if [ "$rc" = 141 ] && [ ! -s "$T/err" ] && [ -z "$left" ]; then
        ok "item 8: $what to a closed pipe: quiet, status 141, no file left"
    else
        no "item 8: $what to a closed pipe: quiet, status 141, no file left" \
            "status $rc; stderr: $(head -c 300 "$T/err"); files left: $left"
    fi
}
pipe_quiet "--rext text" "head -n 2" --batch --rext 0:100:0.01
pipe_quiet "--rext json" "head -n 2" --batch --rext 0:100:0.01 --format json
pipe_quiet "--rext csv" "head -n 2" --batch --rext 0:100:0.01 --format csv
pipe_quiet "--sweep" "head -n 2" --batch --sweep panel.inertia=0.05:0.5:0.0001 --rext 50
pipe_quiet "--rext with --trajectory" "head -n 2" --batch --rext 0:100:0.01 --format csv \
    --trajectory "$P/tr.csv"
pipe_quiet "--monte-carlo json" true --batch "$C/cases-example.cfg" --monte-carlo 2000 --seed 1 --threads 1 \
    --format json --samples-out "$P/mc.csv"

# item 9: from:to:step gives the decimals the user wrote (the nearest double
# to 0.06, not 0.060000000000000005), in runs and output, with a unit too
# (the --rext ranges' values: tests/test_study.c, as the output rounds R_ext)
inertia_sweep() {
    got=$("$D" --batch --sweep "panel.inertia=$1" --rext 50 --format json 2>&1 |
        sed -n 's/.*"panel.inertia":\([^,}]*\).*/\1/p' | tr '\n' ' ')
    if [ "$got" = "0.05 0.06 0.07 0.08 0.09 0.1 " ]; then
        ok "item 9: --sweep panel.inertia=$1 runs 0.05 .. 0.1 kg m^2 as written"
    else
        no "item 9: --sweep panel.inertia=$1 runs 0.05 .. 0.1 kg m^2 as written" "got: $got"
    fi
}
inertia_sweep 0.05:0.1:0.01
inertia_sweep '50:100:10 g*m^2'
# item 4: --plot/--report refuse an existing file, and --rext beyond 64
# values, before the first run: nothing on stdout, exit 2, the option named
# (in a folder of its own, Q: other sections wrote r.md into $T)
Q=$T/item4
mkdir -p "$Q"
L65=$(seq -s, 0 64)
: >"$Q/taken.svg"
"$D" --batch "$C/default.cfg" --rext 0,10,20 --plot "$Q/taken.svg" >"$Q/4a.out" 2>"$Q/4a.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$Q/4a.out" ] && grep -q -- "--plot $Q/taken.svg: exists" "$Q/4a.err"; then
    ok "item 4: --plot on an existing file is refused before any run"
else
    no "item 4: --plot on an existing file is refused before any run" "exit $rc; $(head -c 300 "$Q/4a.out"; cat "$Q/4a.err")"
fi
: >"$Q/r-deployment.svg"
"$D" --batch "$C/default.cfg" --report "$Q/r.md" >"$Q/4b.out" 2>"$Q/4b.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$Q/4b.out" ] && grep -q -- "--report .*r-deployment.svg: exists" "$Q/4b.err" \
    && [ ! -e "$Q/r.md" ]; then
    ok "item 4: --report with its figure's file taken is refused before any run"
else
    no "item 4: --report with its figure's file taken is refused before any run" "exit $rc; $(head -c 300 "$Q/4b.out"; cat "$Q/4b.err")"
fi
"$D" --batch "$C/default.cfg" --rext "$L65" --plot "$Q/new.svg" >"$Q/4c.out" 2>"$Q/4c.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$Q/4c.out" ] && grep -q -- "--rext: at most 64 values" "$Q/4c.err" && [ ! -e "$Q/new.svg" ]; then
    ok "item 4: 65 --rext values with --plot are refused before any run"
else
    no "item 4: 65 --rext values with --plot are refused before any run" "exit $rc; $(head -c 300 "$Q/4c.out"; cat "$Q/4c.err")"
fi
"$D" --calibrate gearbox.backdrive_efficiency --measured 'deploy_time=10s' --export "$Q/taken.svg" \
    >"$Q/4d.out" 2>"$Q/4d.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$Q/4d.out" ] && grep -q "taken.svg: exists" "$Q/4d.err"; then
    ok "item 4: --calibrate refuses an existing --export file before the fit"
else
    no "item 4: --calibrate refuses an existing --export file before the fit" "exit $rc; $(head -c 300 "$Q/4d.out"; cat "$Q/4d.err")"
fi

# item 5: --measured-trajectory with more distinct r_ext_ohm values than a
# fit runs (64: each evaluation runs the model once at each) is refused at
# the sample that brings the 65th, before the fit, naming the file, line,
# column and limit; within the limit the samples are grouped per R_ext once:
# data made by the model at a known gearbox.viscous_friction, 64 R_ext
# values with their rows shuffled, fit back to that value
# (in a folder of its own, M)
M=$T/item5
mkdir -p "$M"
python3 -c '
print("t_s,theta_deg,r_ext_ohm")
for k in range(2000):
    print("0.5,10,%g" % (20 + k / 100))' >"$M/2000.csv"
"$D" --batch --calibrate gearbox.viscous_friction --measured-trajectory "$M/2000.csv" >"$M/5a.out" 2>"$M/5a.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$M/5a.out" ] &&
   grep -q "^deploysim: $M/2000.csv:66: r_ext_ohm 20.64: more than 64 distinct R_ext values" "$M/5a.err"; then
    ok "item 5: 2000 distinct r_ext_ohm values are refused at the 65th, before the fit"
else
    no "item 5: 2000 distinct r_ext_ohm values are refused at the 65th, before the fit" \
        "exit $rc; $(head -c 300 "$M/5a.out"; cat "$M/5a.err")"
fi
(cd "$M" && "$D" --batch --rext 10:73:1 --set "gearbox.viscous_friction=0.02 N m s/rad" --trajectory tr.csv \
    --trajectory-dt 0.05 >/dev/null 2>&1)
python3 -c '
import random, sys
rows = open(sys.argv[1]).read().splitlines()
body = rows[1:]
random.Random(1).shuffle(body)
print("\n".join(rows[:1] + body))' "$M/tr.csv" >"$M/64.csv"
nr=$(cut -d, -f1 "$M/64.csv" | sed 1d | sort -u | wc -l)
got=$("$D" --calibrate gearbox.viscous_friction --measured-trajectory "$M/64.csv" --format json 2>"$M/5b.err" |
    sed -n 1p | sed -n 's/^{"calibrated":{"gearbox.viscous_friction":\([^}]*\)}.*/\1/p')
if [ "$nr" -eq 64 ] && awk -v g="$got" 'BEGIN { exit !(g != "" && g / 0.02 - 1 < 1e-6 && 1 - g / 0.02 < 1e-6) }'; then
    ok "item 5: 64 R_ext values, rows shuffled, fit back to the viscous friction that made them"
else
    no "item 5: 64 R_ext values, rows shuffled, fit back to the viscous friction that made them" \
        "$nr R_ext values; fitted: $got; $(head -c 300 "$M/5b.err")"
fi

# item 6: a latch of 5e8 and 1e9 N m/rad with other keys at their range ends
# (damping 1e6 N m s/rad, free play 30 deg, panel inertia 1e-9 and 1e6 kg m^2,
# spring 1e6 N m/rad, max_time 1e6 s, air drag: rodas4) latches and settles
# in a bounded number of steps (at most 1e5; they take 7 .. 24,129), at rest
# within the 0.01 deg band of the statics, 90 deg + 90 deg k_s / (k_s + k):
# the spring's preload (180 deg) against the stop (no free play, no
# gravity: the pawl holds nothing).  The one slow kind left -- no latch
# damping on a panel so heavy that the motor barely damps it, run for 1e6
# s: it chatters across the stop (about 40 steps a simulated second) or
# bounces between stop and pawl up to simulation.max_steps (5e6: 17-28 s
# exact, 36-53 s dp45) -- stops at the limit and says so (docs/lock-up.md;
# a closed form of the chatter is the solver's to do)
# (in a folder of its own, L)
L=$T/item6
mkdir -p "$L"
settles() {
    k=$1; ks=$2; what=$3; shift 3
    timeout 120 "$D" --batch --format csv --set "latch.stiffness=$k N m/rad" --set "spring.stiffness=$ks N m/rad" \
        "$@" >"$L/6.csv" 2>"$L/6.err"
    rc=$?
    if why=$(python3 - "$L/6.csv" "$k" "$ks" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
k, ks = float(sys.argv[2]), float(sys.argv[3])
if len(rows) != 1:
    sys.exit("no row")
r = rows[0]
rest = 90 + 90 * ks / (ks + k)
steps = int(r["steps"])
bad = []
if r["outcome"] != "latched" or r["latch_settle_time_s"] == "":
    bad.append("outcome %s, settle time '%s'" % (r["outcome"], r["latch_settle_time_s"]))
if steps > 100000:
    bad.append("%d steps" % steps)
if not abs(float(r["final_angle_deg"]) - rest) <= 0.01:
    bad.append("at rest at %s deg, the statics %.9g deg" % (r["final_angle_deg"], rest))
if bad:
    sys.exit("; ".join(bad) + " (solver %s)" % r["solver"])
PY
    ) && [ $rc -eq 0 ]; then
        ok "item 6: latch $k N m/rad, $what: settles in at most 1e5 steps, at rest at the statics"
    else
        no "item 6: latch $k N m/rad, $what: settles in at most 1e5 steps, at rest at the statics" \
            "exit $rc; $why; $(head -c 300 "$L/6.err")"
    fi
}
for k in 5e8 1e9; do
    settles $k 0.15 "the default design"
    settles $k 0.15 "damping 1e6" --set "latch.damping=1e6 N m s/rad"
    settles $k 0.15 "free play 30 deg, max_time 1e6 s" --set "latch.free_play=30 deg" --set "simulation.max_time=1e6 s"
    settles $k 1e6 "panel inertia 1e-9, spring 1e6, max_time 1e6 s" --set "panel.inertia=1e-9 kg*m^2" \
        --set "simulation.max_time=1e6 s"
    settles $k 1e6 "panel inertia 1e6, damping 1e6, spring 1e6, max_time 1e6 s" --set "panel.inertia=1e6 kg*m^2" \
        --set "latch.damping=1e6 N m s/rad" --set "simulation.max_time=1e6 s"
    settles $k 1e6 "air drag (rodas4), panel inertia 1e-9, spring 1e6" --set "panel.inertia=1e-9 kg*m^2" \
        --set "environment.air_density=2000 kg/m^3" --set "panel.width=1 m" --set "panel.length=1 m"
done
timeout 120 "$D" --batch --set "latch.stiffness=1e9 N m/rad" --set "panel.inertia=1e6 kg*m^2" \
    --set "simulation.max_time=1e6 s" --set simulation.max_steps=100000 >"$L/6c.out" 2>"$L/6c.err"
rc=$?
# (and why: the latch bounces without end; the tolerances, which the exact
# solver's steps do not depend on, are not the advice)
if [ $rc -eq 1 ] && grep -q "step limit reached (100000 steps.*simulation.max_steps" "$L/6c.err" &&
   grep -q "needs latch.damping" "$L/6c.err" && ! grep -q "loosen simulation.rtol" "$L/6c.err"; then
    ok "item 6: a panel chattering on the stop for 1e6 s stops at simulation.max_steps, saying so"
else
    no "item 6: a panel chattering on the stop for 1e6 s stops at simulation.max_steps, saying so" \
        "exit $rc; $(head -c 300 "$L/6c.err")"
fi

# item 7: a subnormal efficiency refused at its key; --trajectory-dt alone
# refused; a too-long XDG_STATE_HOME refused by the screen, naming it; the
# k_e/k_t warning's ratio never cut
sed 's/^  efficiency = 1; .*/  efficiency = 1e-310;/' "$C/paper-table1.cfg" >"$T/sub.cfg"
line=$(grep -n '^  efficiency = 1e-310;' "$T/sub.cfg" | cut -d: -f1)
"$D" --batch "$T/sub.cfg" >"$T/7a.out" 2>"$T/7a.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/7a.out" ] && grep -q "sub.cfg:$line: gearbox.efficiency: 1e-310 is out of range" "$T/7a.err"; then
    ok "item 7: a subnormal efficiency is refused at its key"
else
    no "item 7: a subnormal efficiency is refused at its key" "exit $rc; $(cat "$T/7a.err")"
fi
"$D" --batch "$C/default.cfg" --trajectory-dt 0.1 >"$T/7b.out" 2>"$T/7b.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/7b.out" ] && grep -q -- "--trajectory-dt goes with --trajectory" "$T/7b.err"; then
    ok "item 7: --trajectory-dt without --trajectory is refused"
else
    no "item 7: --trajectory-dt without --trajectory is refused" "exit $rc; $(cat "$T/7b.err")"
fi
long=$T/$(printf '%0*d' $((895 - ${#T} - 1)) 0)
HOME=$T XDG_STATE_HOME=$long timeout 120 script -qec "'$D' '$C/default.cfg' 2>'$T/7c.err'; echo \$? >'$T/7c.rc'" /dev/null \
    </dev/null >/dev/null 2>&1
rc=$(cat "$T/7c.rc" 2>/dev/null)
if [ ${#long} -eq 895 ] && [ "$rc" = 2 ] && grep -q "XDG_STATE_HOME: 895 characters" "$T/7c.err"; then
    ok "item 7: an XDG_STATE_HOME too long for the recovery file is refused, naming it"
else
    no "item 7: an XDG_STATE_HOME too long for the recovery file is refused, naming it" "exit ${rc:-none (timeout)}; $(cat "$T/7c.err" 2>/dev/null)"
fi
"$D" --batch "$C/default.cfg" --set "motor.torque_constant=1e-290 N m/A" >"$T/7d.out" 2>&1
if grep -q "back_emf_constant (0.01604 V s/rad) is 1.6e+288 x motor.torque_constant" "$T/7d.out"; then
    ok "item 7: the k_e/k_t warning gives a huge ratio whole"
else
    no "item 7: the k_e/k_t warning gives a huge ratio whole" "$(grep back_emf "$T/7d.out" | cut -c1-200)"
fi

# make fuzz's mutation test of the command line (tests/fuzz/cmdline.py): it
# flags each kind of fault in a stand-in program that has it, and a
# deterministic slice of it -- the corpus, the kept regressions and 100
# mutated command lines of seed 1 -- finds nothing in deploysim
# (in a folder of its own, F)
F=$T/cmdline
mkdir -p "$F"
cat >"$F/fake" <<'SH'
#!/bin/sh
[ "$1" = --help ] && { echo "--batch --rext"; exit 0; }
case $FAKE in
segv) kill -SEGV $$ ;;
exit3) echo "deploysim: three" >&2; exit 3 ;;
nomsg) exit 2 ;;
temp) : >out.cfg.a1B2c3; echo "deploysim: failed" >&2; exit 1 ;;
left) : >out.cfg; echo "deploysim: refused" >&2; exit 2 ;;
san) echo "==12==ERROR: AddressSanitizer: heap-buffer-overflow" >&2; exit 86 ;;
spin) while :; do :; done ;;
hang) sleep 1000 ;;
esac
exit 0
SH
chmod +x "$F/fake"
flags() {
    fake=$1; want=$2; shift 2
    out=$(FAKE=$fake /usr/bin/python3 tests/fuzz/cmdline.py --no-corpus --cases 1 "$@" "$F/fake" 2>&1)
    rc=$?
    if [ $rc -eq 1 ] && printf '%s\n' "$out" | grep -q "^cmdline: case 0 (seed 1): $want"; then
        ok "cmdline.py flags a stand-in program ($fake): $want"
    else
        no "cmdline.py flags a stand-in program ($fake): $want" "exit $rc; $out"
    fi
}
flags segv "crash: killed by SIGSEGV"
flags exit3 "exit status 3"
flags nomsg "status 2 without a message"
flags temp "a temporary file left: out.cfg.a1B2c3"
flags left "refused (status 2) yet left out.cfg"
flags san "sanitizer report"
flags spin "over the CPU limit" --limit 1 --wall 600
flags hang "over the wall guard" --wall 2
out=$(/usr/bin/python3 tests/fuzz/cmdline.py --cases 100 --seed 1 --limit 20 --wall 600 \
    --replay tests/fuzz/regressions/cmdline "$D" 2>&1)
rc=$?
lines=$(grep -c -v -e '^#' -e '^ *$' tests/fuzz/cmdline.corpus)
kept=$(ls tests/fuzz/regressions/cmdline/*.json 2>/dev/null | wc -l)
if [ $rc -eq 0 ] && printf '%s\n' "$out" | grep -q "^cmdline: $((lines + kept + 100)) cases (seed 1) .*nothing found\$"; then
    ok "cmdline.py: the corpus and 100 mutated command lines (seed 1) find nothing"
else
    no "cmdline.py: the corpus and 100 mutated command lines (seed 1) find nothing" "exit $rc; $out"
fi

# (found beside issue 30) a terminal that hangs up while the screen's
# program is not in its foreground group gets no SIGHUP: the program saw
# getch fail at once, time after time, and spun at full CPU for ever (an
# orphan of a CI run did, 12 minutes); it leaves as on SIGHUP
out=$(python3 tests/hangup.py "$D" "$C/default.cfg" 2>&1)
if [ "$out" = exited ]; then ok "the_screen_leaves_a_terminal_that_hung_up_without_a_sighup"
else no "the_screen_leaves_a_terminal_that_hung_up_without_a_sighup" "$out"; fi

exit 0

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_row_texts: one judgement of a design everywhere.  A row that runs a
# design of its own (a case under --cases, a swept key other than R_ext, a
# worst case's corner) carries that design's warnings, the same ones a
# plain run of the same design prints (--case NAME, --set KEY=VALUE);
# and a requirement's text cell says what its pass flag says.
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
C=configs/cases-example.cfg
COLD="cases.cold.panel.hinge_friction_torque=0.05 N m"

# the warnings of the one JSON row of a plain run, sorted
warn_of() { "$D" --batch "$@" --format json | python3 -c '
import json, sys
for l in sys.stdin:
    o = json.loads(l)
    if "warnings" in o:
        print("\n".join(sorted(o["warnings"])))' ; }

# 1. --cases: each case's row has the warnings --case NAME prints
"$D" --batch "$C" --set "$COLD" --cases --format json >"$T/cases.json" 2>&1
bad=""
for c in nominal cold hot; do
    if [ "$c" = nominal ]; then warn_of "$C" --set "$COLD" >"$T/want"; else warn_of "$C" --set "$COLD" --case "$c" >"$T/want"; fi
    python3 -c '
import json, sys
for l in open(sys.argv[1]):
    o = json.loads(l)
    if o.get("case") == sys.argv[2]:
        print("\n".join(sorted(o["warnings"])))' "$T/cases.json" "$c" >"$T/got"
    cmp -s "$T/want" "$T/got" || bad="$bad $c: $(cat "$T/got" | tr '\n' '|') vs $(cat "$T/want" | tr '\n' '|')"
done
if [ -z "$bad" ] && python3 -c '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{\"r_ext")]
cold = [o for o in rows if o["case"] == "cold"][0]
assert any("motorisation margin" in w for w in cold["warnings"]), cold["warnings"]
nom = [o for o in rows if o["case"] == "nominal"][0]
assert not any("motorisation margin" in w for w in nom["warnings"]), nom["warnings"]' "$T/cases.json"; then
    ok "cases_rows_carry_the_warnings_of_their_own_case"
else
    no "cases_rows_carry_the_warnings_of_their_own_case" "$bad"
fi

# 2. the text format names the case a warning belongs to
"$D" --batch "$C" --set "$COLD" --cases --rext 50 >"$T/cases.txt" 2>&1
if grep -q "^deploysim: warning: case cold: motorisation margin" "$T/cases.txt" &&
   ! grep -q "warning: motorisation margin" "$T/cases.txt"; then
    ok "cases_text_names_the_case_of_each_design_warning"
else
    no "cases_text_names_the_case_of_each_design_warning" "$(grep -E '^deploysim: (warning|note)' "$T/cases.txt")"
fi

# 3. --sweep of a key other than R_ext: each row as --set KEY=VALUE
"$D" --batch --sweep 'panel.harness_torque=0,0.05N*m' --format json >"$T/sweep.json"
bad=""
for v in 0 0.05; do
    warn_of --set "panel.harness_torque=$v N m" >"$T/want"
    python3 -c '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{\"r_ext")]
o = rows[0 if sys.argv[2] == "0" else 1]
print("\n".join(sorted(o["warnings"])))' "$T/sweep.json" "$v" >"$T/got"
    cmp -s "$T/want" "$T/got" || bad="$bad $v: $(tr '\n' '|' <"$T/got") vs $(tr '\n' '|' <"$T/want")"
done
if [ -z "$bad" ] && [ -s "$T/want" ]; then
    ok "sweep_rows_carry_the_warnings_of_their_own_value"
else
    no "sweep_rows_carry_the_warnings_of_their_own_value" "$bad"
fi

# 4. --worst-case: each row as its case with its corner's values set
"$D" --batch "$C" --set "$COLD" --worst-case --format json >"$T/wc.json" 2>&1
python3 -c '
import json, sys
for l in open(sys.argv[1]):
    if not l.startswith("{\"r_ext"):
        continue
    o = json.loads(l)
    args = ["--case", o["case"]] if o["case"] != "nominal" else []
    for k, v in o["values"].items():
        args += ["--set", "%s=%r" % (k, v)]
    print("\t".join(args) + "\t#" + "|".join(sorted(o["warnings"])))' "$T/wc.json" >"$T/rows"
bad=""; rows=0; marg=0
while IFS= read -r line; do
    rows=$((rows + 1))
    got=${line##*#}
    args=${line%	#*}
    old_ifs=$IFS; IFS='	'; set -- $args; IFS=$old_ifs
    want=$(warn_of "$C" --set "$COLD" "$@" | paste -sd'|' -)
    [ "$got" = "$want" ] || bad="$bad [$args] $got vs $want"
    case $got in *"motorisation margin"*) marg=$((marg + 1)) ;; esac
done <"$T/rows"
if [ -z "$bad" ] && [ "$rows" -ge 5 ] && [ "$marg" -ge 1 ]; then
    ok "worst_case_rows_carry_the_warnings_of_their_own_corner ($rows rows)"
else
    no "worst_case_rows_carry_the_warnings_of_their_own_corner" "rows $rows, with the margin warning $marg;$bad"
fi

# 5. an infinite margin that passes reads "ok" in the text, as JSON's pass
"$D" --batch --set requirements.motorisation_margin_min=0.5 >"$T/inf.txt"
pass=$("$D" --batch --set requirements.motorisation_margin_min=0.5 --format json | python3 -c '
import json, sys
o = json.loads(sys.stdin.readline())
print([q for q in o["requirements"] if q["name"] == "motorisation_margin_min"][0]["pass"])')
if [ "$pass" = True ] && sed -n 4p "$T/inf.txt" | grep -q "+inf ok" && ! grep -q FAIL "$T/inf.txt"; then
    ok "a_passing_infinite_margin_reads_ok_in_the_text_table"
else
    no "a_passing_infinite_margin_reads_ok_in_the_text_table" "pass=$pass; $(sed -n 4p "$T/inf.txt")"
fi
# 6. the report's warnings name the case (and worst case) of each design's
"$D" --batch "$C" --set "$COLD" --report "$T/r.md" >/dev/null 2>&1
cold=$(warn_of "$C" --set "$COLD" --case cold)
if sed -n '/^## Warnings/,/^## Notes/p' "$T/r.md" | grep -qF -- "- case cold: $cold" &&
   ! sed -n '/^## Warnings/,/^## Notes/p' "$T/r.md" | grep -q -- "^- motorisation margin"; then
    ok "the_report_names_the_case_of_each_design_warning"
else
    no "the_report_names_the_case_of_each_design_warning" "$(sed -n '/^## Warnings/,/^## Notes/p' "$T/r.md")"
fi
# 7. a design window says what it does not cover, and it is true: a value
# inside the nominal window fails in a case the window names as not covered
"$D" --batch "$C" --design-window --format json | head -n 1 >"$T/win.json"
"$D" --batch "$C" --design-window >"$T/win.txt"
if python3 - "$T/win.json" "$D" "$C" <<'PY'
import json, subprocess, sys
w = json.loads(open(sys.argv[1]).readline())
assert w["case"] == "nominal" and w["cases_not_covered"] == ["cold", "hot"], w
assert w["tolerances_not_covered"] == 4, w
lo, hi = w["windows"][0]
bad = None
for k in range(1, 40):
    x = lo + (hi - lo) * k / 40
    out = subprocess.run([sys.argv[2], "--batch", sys.argv[3], "--rext", repr(x), "--cases", "--format", "json"],
                         capture_output=True, text=True).stdout
    rows = [json.loads(l) for l in out.splitlines() if l.startswith('{"r_ext')]
    nom = [r for r in rows if r["case"] == "nominal"][0]
    assert all(q["pass"] for q in nom["requirements"]), (x, nom["requirements"])
    if any(not all(q["pass"] for q in r["requirements"]) for r in rows if r["case"] != "nominal"):
        bad = x
        break
assert bad is not None, "every case passes in the nominal window: this test needs a design where one fails"
PY
then
    if grep -q "^design window: for the nominal design only; not covered: the cases cold, hot" "$T/win.txt"; then
        ok "a_design_window_says_which_cases_and_tolerances_it_does_not_cover"
    else
        no "a_design_window_says_which_cases_and_tolerances_it_does_not_cover" "$(grep 'design window' "$T/win.txt")"
    fi
else
    no "a_design_window_says_which_cases_and_tolerances_it_does_not_cover" "$(cat "$T/win.json")"
fi
# 8. a sweep computes the margins once per design (they do not depend on
# R_ext): each row's margins are a single run's of the same design
if python3 - "$D" <<'PY'
import json, subprocess, sys
D = sys.argv[1]
def rows(*args):
    out = subprocess.run([D, "--batch", "--set", "panel.harness_torque=0.01 N m", *args, "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    return [json.loads(l) for l in out.splitlines() if l.startswith('{"r_ext')]
grid = rows("--sweep", "spring.stiffness=0.1,0.15", "--rext", "0,50,1000")
assert len(grid) == 6, len(grid)
for r in grid:
    one = rows("--set", "spring.stiffness=%r" % r["sweep"]["spring.stiffness"], "--rext", repr(r["r_ext_ohm"]))[0]
    assert r["margins"] == one["margins"], (r["margins"], one["margins"])
assert grid[0]["margins"] != grid[3]["margins"]
PY
then ok "sweep_rows_carry_the_margins_of_a_single_run_of_their_design"
else no "sweep_rows_carry_the_margins_of_a_single_run_of_their_design"
fi
# 9. without motorisation_margin_min, --worst-case still searches the
# standards' bound (margin >= 0) over the tolerances: a brute force across
# the band (configs/default.cfg's spring.stiffness 0.15 N m/rad +-10 %)
# finds the same lowest margin, below 0
"$D" --batch --set "panel.harness_torque=0.04 N m" --set "tolerances.spring.stiffness=10%" --worst-case >"$T/mz.txt" 2>&1
if python3 - "$D" "$T/mz.txt" <<'PY'
import json, re, subprocess, sys
D = sys.argv[1]
vals = []
for j in range(21):
    x = 0.15 * (0.9 + 0.2 * j / 20)
    o = json.loads(subprocess.run([D, "--batch", "--set", "panel.harness_torque=0.04 N m", "--set",
                                   "spring.stiffness=%r" % x, "--format", "json"],
                                  capture_output=True, text=True).stdout.splitlines()[0])
    m = o["margins"]
    vals.append(min(m["ecss_e_st_33_01c"]["min"], m["nasa_std_5017b"]["min"]))
lo = min(vals)
w = re.search(r"motorisation margin falls to (-?[0-9.e+-]+) within the tolerances", open(sys.argv[2]).read())
assert w and lo < 0, (w, lo)
assert abs(float(w.group(1)) - lo) <= 5e-3 * abs(lo), (w.group(1), lo)
PY
then ok "worst_case_without_a_margin_requirement_warns_of_a_negative_margin_at_a_corner"
else no "worst_case_without_a_margin_requirement_warns_of_a_negative_margin_at_a_corner" "$(grep -i margin "$T/mz.txt")"
fi

# 10. a band that leaves its key's range is exit 2 with nothing on stdout
"$D" --batch "$C" --set "tolerances.panel.hinge_friction_torque=0.001" --worst-case >"$T/bad.out" 2>"$T/bad.err"; rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/bad.out" ] && grep -q "out of range" "$T/bad.err"; then
    ok "a_worst_case_band_out_of_range_is_exit_2_with_nothing_half_printed"
else
    no "a_worst_case_band_out_of_range_is_exit_2_with_nothing_half_printed" "rc $rc; $(head -3 "$T/bad.out")"
fi
# 11. a requirement only one case sets: its own column, and every cell of
# the text and CSV tables is the row's requirement of the column's key (a
# case's deploy_time_min never lands under deploy_time_max), as JSON says
OWN="cases.cold.requirements.deploy_time_min=1.75 s"
for f in json csv text; do
    "$D" --batch "$C" --set "$OWN" --cases --rext 50 --format $f >"$T/own.$f" 2>/dev/null
done
if python3 - "$T/own.json" "$T/own.csv" "$T/own.text" <<'PY'
import csv, json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith('{"r_ext')]
want = {o["case"]: {q["name"]: q for q in o["requirements"]} for o in rows}
assert "deploy_time_min" in want["cold"] and "deploy_time_min" not in want["nominal"], want
assert not want["cold"]["deploy_time_min"]["pass"]  # 1.711 s < 1.75 s
names = sorted({n for r in want.values() for n in r})
# CSV: each requirement's five cells, by name, in its quantity's CSV unit
# (deploy_time_s, latch_speed_deg_s); JSON is in SI
unit = {"deploy_time_min": ("_s", 1.0), "deploy_time_max": ("_s", 1.0),
        "latch_speed_max": ("_deg_s", 3.141592653589793 / 180)}
assert sorted(unit) == names, names
table = list(csv.DictReader(open(sys.argv[2])))
assert len(table) == 3
for r in table:
    for n in names:
        q = want[r["case"]].get(n)
        u, si = unit[n]
        if q is None:
            assert r[n + "_limit" + u] == r[n + "_pass"] == "", (r["case"], n, r[n + "_limit" + u])
        else:
            m = q["margin"] / si
            assert abs(float(r[n + "_margin" + u]) - m) <= 1e-9 * max(1, abs(m)), (r["case"], n)
            assert r[n + "_pass"] == ("true" if q["pass"] else "false"), (r["case"], n)
# text: the cell right-aligned under each requirement's name
lines = open(sys.argv[3]).read().splitlines()
head = lines[1]
for line in lines[3:6]:
    case = line.split()[-1]
    for n in names:
        end = head.index(n) + len(n)
        cell = line[end - 16:end].strip()
        q = want[case].get(n)
        if q is None:
            assert cell == "-", (case, n, cell)
        else:
            assert cell.endswith("ok" if q["pass"] else "FAIL"), (case, n, cell)
PY
then ok "a_requirement_only_one_case_sets_has_its_column_and_every_cell_is_its_rows_own"
else no "a_requirement_only_one_case_sets_has_its_column_and_every_cell_is_its_rows_own" "$(cat "$T/own.text" | head -6)"
fi
# 12. the command line has the last word: a --set of a key a case sets,
# and --rext, reach that case too (they were silently ignored there: a
# tilted ground test passed at the case's own 0 deg), and a note says so;
# the same run as --set cases.NAME.KEY=VALUE
G=configs/ground-vs-orbit.cfg
"$D" --batch "$G" --case ground --set environment.hinge_tilt=30deg --format json >"$T/lw1.json" 2>&1
"$D" --batch "$G" --case ground --set cases.ground.environment.hinge_tilt=30deg --format json >"$T/lw2.json" 2>&1
"$D" --batch "$C" --set cases.hot.circuit.external_resistance=30 --cases --rext 10 --format csv >"$T/lw3.csv" 2>&1
"$D" --batch "$C" --set cases.hot.circuit.external_resistance=30 --worst-case --rext 10 --format csv >"$T/lw4.csv" 2>&1
if python3 - "$T/lw1.json" "$T/lw2.json" "$T/lw3.csv" "$T/lw4.csv" <<'PY'
import csv, json, sys
def row(p):
    return [json.loads(l) for l in open(p) if l.startswith('{"r_ext')][0]
a, b = row(sys.argv[1]), row(sys.argv[2])
for k in ("outcome", "final_angle_deg", "peak_speed_deg_s", "steps"):
    assert a[k] == b[k], (k, a[k], b[k])
assert a["outcome"] != "latched"
assert any("replaces the value environment.hinge_tilt of case ground" in n for n in a["notes"]), a["notes"]
for p in sys.argv[3:]:
    rows = list(csv.DictReader(l for l in open(p) if not l.startswith(("warning", "note", "deploysim"))))
    hot = [r for r in rows if r["case"] == "hot"]
    assert hot and all(float(r["r_ext_ohm"]) == 10 for r in hot), (p, [r["r_ext_ohm"] for r in hot])
PY
then ok "a_command_line_set_and_rext_reach_the_cases_that_set_the_key_and_say_so"
else no "a_command_line_set_and_rext_reach_the_cases_that_set_the_key_and_say_so" "$(head -c 600 "$T/lw1.json"; tail -3 "$T/lw4.csv")"
fi

# the report lists every warning --worst-case prints for the same design (its
# rows' runs, a margin below 0 within the tolerances), and its Monte Carlo
# table has the lock-up rows --monte-carlo prints (issue 26, item 4)
HW="panel.harness_torque=0.3 N m"
mkdir -p "$T/rep"
"$D" --batch --set "$HW" --set "tolerances.motor.terminal_resistance=5 %" --worst-case 2>&1 |
    sed -n 's/^deploysim: warning: //p' | sort -u >"$T/rep/want"
(cd "$T/rep" && "$D" --batch --set "$HW" --set "tolerances.motor.terminal_resistance=5 %" --report r.md >/dev/null 2>&1)
(cd "$T/rep" && "$D" --batch --set latch.stiffness=1e3 --set "tolerances.spring.stiffness=5 %" --report l.md \
     >/dev/null 2>&1)
if python3 - "$T/rep/want" "$T/rep/r.md" "$T/rep/l.md" <<'PY'
import html, re, sys
want = [l.rstrip("\n") for l in open(sys.argv[1]) if l.strip()]
md = open(sys.argv[2]).read()
sec = md[md.index("## Warnings"):md.index("## Notes")]
have = {html.unescape(re.sub(r"\\([\\`*_\[\]|~])", r"\1", l[2:])) for l in sec.splitlines() if l.startswith("- ")}
missing = [w for w in want if w not in have]
assert len(want) >= 5 and not missing, (missing, have)
lock = open(sys.argv[3]).read()
assert "| latch peak torque [N m] |" in lock and "| gear peak torque [N m] |" in lock, lock[lock.find("### Monte"):][:900]
PY
then ok "the_report_lists_every_warning_the_worst_case_prints_and_the_lock_up_rows"
else no "the_report_lists_every_warning_the_worst_case_prints_and_the_lock_up_rows"; fi
exit 0

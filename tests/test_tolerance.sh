#!/bin/sh
# SPDX-License-Identifier: MIT
# test_tolerance: batch mode's cases, worst case and Monte Carlo: rows
# labelled by case, worst-case rows with their values, the same seed giving
# byte-identical summaries for 1 and 2 threads and for a run split into
# three sample ranges and summarised, and bad input exit 2.
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
pycheck() { name=$1; shift; if python3 -c "$@" 2>"$T/pyerr"; then ok "$name"; else no "$name" "$(cat "$T/pyerr")"; fi; }

CASES='--set cases.cold.environment.temperature=-40C --set cases.hot.environment.temperature=+85C'
TOL='--set tolerances.spring.stiffness=10% --set tolerances.panel.inertia=5%normal --set tolerances.motor.terminal_resistance=8% --set tolerances.gearbox.backdrive_efficiency=0.05'

# -- cases ------------------------------------------------------------------------
"$D" --batch $CASES --cases --rext 10,50 --format json >"$T/cases.json" 2>"$T/err"; rc=$?
check "cases_run_exits_0" [ $rc -eq 0 ]
pycheck "cases_label_every_row_nominal_first_and_cold_is_slower" '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert [(r["case"], r["r_ext_ohm"]) for r in rows] == [("nominal", 10), ("nominal", 50), ("cold", 10), ("cold", 50), ("hot", 10), ("hot", 50)], rows
t = {(r["case"], r["r_ext_ohm"]): r["deploy_time_s"] for r in rows}
for R in (10, 50):
    assert t[("cold", R)] > t[("nominal", R)] > t[("hot", R)], t
' "$T/cases.json"
"$D" --batch $CASES --case cold --format csv >"$T/cold.csv" 2>&1
check "case_name_runs_one_case_with_a_case_column" sh -c "head -1 '$T/cold.csv' | grep -q ',case\$' && [ \$(wc -l <'$T/cold.csv') -eq 2 ] && tail -1 '$T/cold.csv' | grep -q ',cold\$'"
"$D" --batch $CASES --case windy >/dev/null 2>"$T/err"; rc=$?
check "an_unknown_case_is_exit_2_naming_it" sh -c "[ $rc -eq 2 ] && grep -q 'windy' '$T/err'"
"$D" --batch --set cases.cold.environment.temperature=-40 >/dev/null 2>"$T/err"; rc=$?
check "a_bare_case_temperature_is_exit_2_asking_for_a_unit" sh -c "[ $rc -eq 2 ] && grep -q 'cases.cold.environment.temperature=-40: .*needs a unit' '$T/err'"
printf '@include "%s/configs/default.cfg"\ncases = {\n  cold = {\n    gearbox = { efficiency = "150 %%"; };\n  };\n};\n' "$(pwd)" >"$T/bad.cfg"
"$D" --batch "$T/bad.cfg" >/dev/null 2>"$T/err"; rc=$?
check "a_bad_case_value_in_a_file_is_exit_2_with_file_line_case_and_key" sh -c "[ $rc -eq 2 ] && grep -q 'bad.cfg:4: cases.cold.gearbox.efficiency: ' '$T/err'"

"$D" --batch --sweep "environment.temperature=-40:85:25 C" --format json >"$T/tsweep.json" 2>&1
pycheck "a_temperature_sweep_steps_in_kelvin_and_colder_is_slower" '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
T = [r["sweep"]["environment.temperature"] for r in rows]
assert len(T) == 6 and all(abs(a - b) < 1e-9 for a, b in zip(T, [233.15 + 25 * k for k in range(6)])), T
t = [r["deploy_time_s"] for r in rows]
assert all(a > b for a, b in zip(t, t[1:])), t
' "$T/tsweep.json"

# -- worst case --------------------------------------------------------------------
"$D" --batch $TOL $CASES --worst-case --format json >"$T/wc.json" 2>"$T/err"; rc=$?
check "worst_case_exits_0" [ $rc -eq 0 ]
pycheck "worst_case_rows_name_the_goal_case_and_values_and_are_extreme" '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
names = [r["worst_case"] for r in rows]
assert names == ["longest_deploy_time", "shortest_deploy_time", "highest_latch_speed", "highest_latch_energy", "largest_peak_current"], names
keys = ["motor.terminal_resistance", "gearbox.backdrive_efficiency", "panel.inertia", "spring.stiffness"]
for r in rows:
    assert list(r["values"]) == keys, r["values"]
    assert r["case"] in ("nominal", "cold", "hot")
w = {r["worst_case"]: r for r in rows}
assert w["longest_deploy_time"]["case"] == "cold" and w["shortest_deploy_time"]["case"] == "hot"
assert w["longest_deploy_time"]["deploy_time_s"] > w["shortest_deploy_time"]["deploy_time_s"]
v = w["shortest_deploy_time"]["values"]
assert abs(v["spring.stiffness"] - 0.165) < 1e-12 and abs(v["panel.inertia"] - 0.171) < 1e-12, v
' "$T/wc.json"
"$D" --batch $TOL --worst-case >"$T/wc.txt" 2>&1
check "worst_case_text_names_the_values_of_each_worst_case" sh -c "grep -q '^shortest_deploy_time (nominal): motor.terminal_resistance = 4.4172 ohm, gearbox.backdrive_efficiency = 0.65, panel.inertia = 0.171 kg m^2, spring.stiffness = 0.165 N m/rad' '$T/wc.txt' && grep -q 'all 2^4 corners' '$T/wc.txt'"
# a requirement no fixed goal looks at (latch_speed_min): its own goal, against
# every corner of every case run here one by one
LS='--set tolerances.panel.inertia=20% --set requirements.latch_speed_min=51.2deg/s'
"$D" --batch configs/cases-example.cfg $LS --worst-case --format json >"$T/ls.json" 2>"$T/err"; rc=$?
"$D" --batch configs/cases-example.cfg $LS --worst-case >"$T/ls.txt" 2>&1
pycheck "lowest_latch_speed_is_no_higher_than_every_corner_and_fails_latch_speed_min" '
import itertools, json, subprocess, sys
D, f, rc = sys.argv[1], sys.argv[2], int(sys.argv[3])
assert rc == 0, rc
rows = {r["worst_case"]: r for r in map(json.loads, open(f))}
w = rows["lowest_latch_speed"]
req = {q["name"]: q for q in w["requirements"]}
assert req["latch_speed_min"]["pass"] is False, req
# configs/cases-example.cfg: the bands about the presets values; back-driving
# defaults to gearbox.efficiency, 60 % (50 % in the cold case)
nom = {"motor.terminal_resistance": (4.09, 0.08, 1), "gearbox.backdrive_efficiency": (0.6, 0.05, 0),
       "panel.inertia": (0.18, 0.20, 1), "spring.stiffness": (0.15, 0.10, 1)}
assert list(w["values"]) == list(nom), w["values"]
low = None
for case in ("nominal", "cold", "hot"):
    nom["gearbox.backdrive_efficiency"] = (0.5 if case == "cold" else 0.6, 0.05, 0)
    for signs in itertools.product((-1, 1), repeat=4):
        sets = []
        for (k, (x, b, rel)), s in zip(nom.items(), signs):
            sets += ["--set", "%s=%.12g" % (k, x * (1 + s * b) if rel else x + s * b)]
        args = [D, "--batch", "configs/cases-example.cfg", "--set", "requirements.latch_speed_min=51.2deg/s",
                "--format", "json"] + sets + ([] if case == "nominal" else ["--case", case])
        r = json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout.splitlines()[0])
        low = r["latch_speed_deg_s"] if low is None else min(low, r["latch_speed_deg_s"])
assert low < 51.2, low
assert w["latch_speed_deg_s"] <= low * (1 + 1e-9), (w["latch_speed_deg_s"], low)
' "$D" "$T/ls.json" "$rc"
check "the_verdict_line_names_the_failing_worst_case_and_requirement" grep -q '^verdict: [0-9]* of [0-9]* worst cases FAIL: .*lowest_latch_speed (cold) fails latch_speed_min' "$T/ls.txt"
"$D" --batch --worst-case >/dev/null 2>"$T/err"; rc=$?
check "worst_case_without_tolerances_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'no tolerances' '$T/err'"

# -- Monte Carlo ---------------------------------------------------------------------
"$D" --batch $TOL --monte-carlo 300 --seed 5 --threads 1 --format json >"$T/mc1.json" 2>"$T/err"; rc=$?
check "monte_carlo_exits_0" [ $rc -eq 0 ]
"$D" --batch $TOL --monte-carlo 300 --seed 5 --threads 2 --format json >"$T/mc2.json" 2>&1
check "one_and_two_threads_give_byte_identical_summaries" cmp -s "$T/mc1.json" "$T/mc2.json"
for r in 0:100 100:200 200:300; do
    "$D" --batch $TOL --monte-carlo 300 --seed 5 --sample-range $r --samples-out "$T/s$r.csv" >/dev/null 2>"$T/err" || cat "$T/err"
done
"$D" --batch --summarize "$T/s200:300.csv" "$T/s0:100.csv" "$T/s100:200.csv" --format json >"$T/sum.json" 2>"$T/err"
check "three_ranges_summarised_equal_one_run_byte_for_byte" cmp -s "$T/mc1.json" "$T/sum.json"
pycheck "monte_carlo_json_has_the_summary_fields" '
import json, sys
m = json.load(open(sys.argv[1]))["monte_carlo"]
assert m["samples"] == 300 and m["seed"] == 5 and m["deployed_fraction"] == 1 and m["yield"] is None
for q in ("deploy_time_s", "latch_speed_deg_s", "latch_kinetic_energy_j", "peak_current_a"):
    s = m[q]
    assert list(s) == ["min", "p01", "median", "mean", "p99", "max"], list(s)
    assert s["min"] <= s["p01"] <= s["median"] <= s["p99"] <= s["max"] and s["min"] <= s["mean"] <= s["max"]
' "$T/mc1.json"
"$D" --batch $TOL --monte-carlo 300 --seed 6 --format json --set requirements.deploy_time_max=1.6s --set requirements.latch_speed_max=80deg/s >"$T/y.json" 2>&1
pycheck "yield_is_the_fraction_passing_every_requirement_and_names_the_worst" '
import json, sys
m = json.load(open(sys.argv[1]))["monte_carlo"]
f = m["requirement_fail_fraction"]
assert 0 < m["yield"] < 1 and m["yield"] <= 1 - max(f.values()) + 1e-12, m
assert m["most_failed_requirement"] == max(f, key=f.get)
' "$T/y.json"
"$D" --batch --summarize "$T/s0:100.csv" "$T/s100:200.csv" "$T/s200:300.csv" --format csv >"$T/sum.csv" 2>&1
pycheck "the_csv_summary_has_one_row_per_quantity_matching_the_json" '
import csv, json, sys
m = json.load(open(sys.argv[1]))["monte_carlo"]
rows = list(csv.DictReader(open(sys.argv[2])))
assert [r["quantity"] for r in rows] == ["deploy_time_s", "latch_speed_deg_s", "latch_kinetic_energy_j", "peak_current_a"]
for r in rows:
    for k in ("min", "p01", "median", "mean", "p99", "max"):
        assert float(r[k]) == m[r["quantity"]][k], (r, k)
    assert r["samples"] == "300" and r["seed"] == "5" and r["defined"] == "300"
' "$T/mc1.json" "$T/sum.csv"
"$D" --batch --summarize "$T/s0:100.csv" "$T/s200:300.csv" >/dev/null 2>"$T/err"; rc=$?
check "summarising_with_a_range_missing_is_exit_2_naming_it" sh -c "[ $rc -eq 2 ] && grep -q 'sample 100 is missing' '$T/err'"
"$D" --batch --summarize "$T/s0:100.csv" "$T/s0:100.csv" "$T/s100:200.csv" "$T/s200:300.csv" >/dev/null 2>"$T/err"; rc=$?
check "summarising_overlapping_ranges_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'appears twice' '$T/err'"
"$D" --batch $TOL --set tolerances.panel.hinge_friction=5% --monte-carlo 300 --seed 5 --sample-range 200:300 --samples-out "$T/other.csv" >/dev/null 2>&1
"$D" --batch --summarize "$T/s0:100.csv" "$T/s100:200.csv" "$T/other.csv" >/dev/null 2>"$T/err"; rc=$?
check "summarising_slices_of_other_tolerances_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'another design' '$T/err'"
"$D" --batch $TOL --set spring.stiffness=0.16 --monte-carlo 300 --seed 5 --sample-range 200:300 --samples-out "$T/other2.csv" >/dev/null 2>&1
"$D" --batch --summarize "$T/s0:100.csv" "$T/s100:200.csv" "$T/other2.csv" >/dev/null 2>"$T/err"; rc=$?
check "summarising_slices_of_another_design_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'another design' '$T/err'"
"$D" --batch $TOL --monte-carlo 10 --sample-range 5:20 >/dev/null 2>"$T/err"; rc=$?
check "a_sample_range_beyond_n_is_exit_2" [ $rc -eq 2 ]
"$D" --batch --monte-carlo 10 >/dev/null 2>"$T/err"; rc=$?
check "monte_carlo_without_tolerances_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'no tolerances' '$T/err'"
"$D" --batch --set tolerances.gearbox.efficiency=0.5 --monte-carlo 10 >/dev/null 2>"$T/err"; rc=$?
check "a_band_leaving_the_range_is_exit_2_naming_the_tolerance" sh -c "[ $rc -eq 2 ] && grep -q 'tolerances.gearbox.efficiency (--set)' '$T/err'"
# the worst-case search's guarantee (a region worse than the answer that holds
# a cube of the box grid's spacing cannot be missed), against a brute force
# written here: gravity on a tilted hinge makes the latch speed peak inside the
# down angle's band (corners at -130 and 250 deg: one does not latch)
G="--set environment.gravity=9.81m/s^2 --set environment.hinge_tilt=5deg --set panel.cg_distance=0.3m"
G="$G --set environment.down_angle=60deg"
"$D" --batch $G --set tolerances.environment.down_angle=190deg --set tolerances.spring.stiffness=10% \
     --worst-case --format json >"$T/gw.json" 2>/dev/null
"$D" --batch $G --worst-case --set tolerances.environment.down_angle=190deg --set tolerances.spring.stiffness=10% \
     2>/dev/null | grep '^worst case' >"$T/gw.txt"
"$D" --batch $G --sweep "environment.down_angle=-130:250:2deg" --sweep "spring.stiffness=0.135:0.165*7N*m/rad" \
     --format csv >"$T/gb.csv" 2>/dev/null
pycheck "the_worst_case_is_no_better_than_a_brute_force_over_the_box_and_names_its_grid" '
import csv, json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
w = {r["worst_case"]: r for r in rows if "worst_case" in r}
bf = [r for r in csv.DictReader(open(sys.argv[2])) if r["outcome"] == "latched"]
top = max(float(r["latch_speed_deg_s"]) for r in bf)
low = min(float(r["deploy_time_s"]) for r in bf)
assert w["highest_latch_speed"]["latch_speed_deg_s"] >= top * (1 - 1e-6), (w["highest_latch_speed"], top)
assert w["highest_latch_speed"]["method"] == "corners+interior", w["highest_latch_speed"]["method"]
assert w["shortest_deploy_time"]["deploy_time_s"] <= low * (1 + 1e-6), (w["shortest_deploy_time"], low)
line = open(sys.argv[3]).read()
assert "a grid of 32 values a key over the box (1/31 of each band apart)" in line, line
' "$T/gw.json" "$T/gb.csv" "$T/gw.txt"
# --threads goes with --worst-case: one thread and two give the same bytes
# (the cases on threads of their own, the margin's search on the memo)
for t in 1 2; do
    "$D" --batch configs/cases-example.cfg --worst-case --threads $t --format json >"$T/wt$t.json" 2>"$T/wt$t.err"
    echo "rc $?" >>"$T/wt$t.json"
done
if cmp -s "$T/wt1.json" "$T/wt2.json" && grep -q '"worst_case":"longest_deploy_time"' "$T/wt1.json" \
   && grep -q '^rc 0$' "$T/wt1.json"; then
    ok "worst_case_on_one_thread_and_on_two_prints_the_same_bytes"
else
    no "worst_case_on_one_thread_and_on_two_prints_the_same_bytes" "$(diff "$T/wt1.json" "$T/wt2.json" | head -5)"
fi
exit 0

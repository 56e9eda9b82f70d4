#!/bin/sh
# SPDX-License-Identifier: MIT
# test_ground: the ground test and orbit from the command line: the shipped
# configs/ground-vs-orbit.cfg, its cases, the ledger's entries, calibration
# to the ground case and the orbit prediction of the fitted design, the
# report's side-by-side table, and bad input naming the key.
D=${DEPLOYSIM:-./deploysim}
C=configs/ground-vs-orbit.cfg
. tests/tap.sh
py() { python3 -c "$@"; }

# k_t = k_e in SI (the ledger closes only then) and a tight tolerance
"$D" --batch "$C" --cases --format json --set motor.torque_constant="1.68 mV/rpm" \
    --set simulation.rtol=1e-10 >"$T/cases.json" 2>"$T/err"; rc=$?
check "the_shipped_ground_vs_orbit_design_runs_its_cases" [ $rc -eq 0 ]
if py '
import json, sys
rows = {r["case"]: r for r in map(json.loads, open(sys.argv[1]))}
g, o, nom = rows["ground"], rows["orbit"], rows["nominal"]
assert g["deployed"] and o["deployed"]
# the test is slower than orbit: air, trolley and bearings only take energy
assert g["deploy_time_s"] > o["deploy_time_s"] and g["latch_speed_deg_s"] < o["latch_speed_deg_s"]
assert g["energy_air_drag_j"] > 0 and g["energy_offload_rig_j"] > 0
assert o["energy_air_drag_j"] == 0 and o["energy_offload_rig_j"] == 0 and o["energy_gravity_j"] == 0
# a vertical axis: gravity does no work, it loads the bearings
assert g["energy_gravity_j"] == 0
for r in (g, o):
    assert abs(r["energy_imbalance"]) < 1e-8, r["energy_imbalance"]
# orbit is the nominal design (the orbit case restates its zeros)
assert o["deploy_time_s"] == nom["deploy_time_s"]
' "$T/cases.json" 2>"$T/py"; then ok "ground_is_slower_than_orbit_and_the_ledger_names_air_and_rig"
else no "ground_is_slower_than_orbit_and_the_ledger_names_air_and_rig" "$(cat "$T/py")"; fi

"$D" --batch "$C" --cases --format csv >"$T/cases.csv" 2>"$T/err"
check "csv_rows_carry_the_ground_entries" py '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert {r["case"] for r in rows} == {"nominal", "ground", "orbit"}
g = [r for r in rows if r["case"] == "ground"][0]
assert float(g["energy_air_drag_j"]) > 0 and float(g["energy_offload_rig_j"]) > 0
' "$T/cases.csv"

# calibrate the hinge friction to a ground test, then predict orbit with it
"$D" --calibrate panel.hinge_friction_torque --case ground --measured 'r_ext=50ohm,deploy_time=2.3s' \
    "$C" --export "$T/fitted.cfg" >"$T/cal" 2>"$T/err"; rc=$?
check "calibration_to_the_ground_case_exits_0" [ $rc -eq 0 ]
check "calibration_to_the_ground_case_meets_the_measurement" grep -q 'measured 2.3 s, model 2.3 s' "$T/cal"
"$D" --batch "$T/fitted.cfg" --case ground --format json >"$T/g.json" 2>"$T/err"
"$D" --batch "$T/fitted.cfg" --case orbit --format json >"$T/o.json" 2>"$T/err"
check "the_fitted_design_keeps_its_cases_and_reproduces_the_test" py '
import json, sys
g = json.loads(open(sys.argv[1]).readline()); o = json.loads(open(sys.argv[2]).readline())
assert abs(g["deploy_time_s"] - 2.3) < 1e-6, g["deploy_time_s"]
assert o["deployed"] and o["deploy_time_s"] < g["deploy_time_s"]
' "$T/g.json" "$T/o.json"
check "the_fitted_value_is_the_designs_not_the_cases" sh -c "grep -q 'hinge_friction_torque = 0.1' '$T/fitted.cfg' && grep -q 'ground = {' '$T/fitted.cfg'"

"$D" --calibrate environment.gravity --case ground --measured 'deploy_time=2.3s' "$C" >"$T/out" 2>"$T/err"; rc=$?
check "calibrating_a_key_the_case_sets_is_exit_2_naming_it" sh -c "[ $rc -eq 2 ] && grep -q 'environment.gravity' '$T/err' && grep -q 'ground-vs-orbit.cfg:' '$T/err'"
"$D" --calibrate panel.inertia --case nosuch --measured 'deploy_time=2.3s' "$C" >"$T/out" 2>"$T/err"; rc=$?
check "calibrating_to_an_unknown_case_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'nosuch' '$T/err'"

"$D" --batch "$C" --report "$T/r.md" >/dev/null 2>"$T/err"; rc=$?
check "the_report_puts_test_and_orbit_side_by_side" sh -c "[ $rc -eq 0 ] && grep -q '| quantity | test prediction | orbit prediction |' '$T/r.md'"

# bad input: the key, file and line; exit 2
cat >"$T/bad.cfg" <<'CFG'
@include "CONFIGS/default.cfg"
environment = { gravity = "9.81 m/s"; };
CFG
sed -i "s|CONFIGS|$(pwd)/configs|" "$T/bad.cfg"
"$D" --batch "$T/bad.cfg" >"$T/out" 2>"$T/err"; rc=$?
check "a_gravity_in_the_wrong_unit_is_exit_2_naming_file_line_and_key" sh -c "[ $rc -eq 2 ] && grep -q 'bad.cfg:2' '$T/err' && grep -q 'gravity' '$T/err'"
"$D" --batch "$C" --case ground --set panel.hinge_span=0 >"$T/out" 2>"$T/err"; rc=$?
check "a_bearing_moment_over_no_span_is_exit_2_naming_the_key" sh -c "[ $rc -eq 2 ] && grep -q 'panel.hinge_span' '$T/err'"
"$D" --batch --set environment.air_density=1.2 --set panel.width="0.6 m" --set panel.length="0.6 m" \
    --format json >"$T/air.json" 2>"$T/err"; rc=$?
check "set_reaches_the_new_keys" sh -c "[ $rc -eq 0 ] && grep -q '\"energy_air_drag_j\":0\\.0' '$T/air.json'"
sed 's/hinge_span = "0.1 m"/hinge_span = "0 m"/' "$C" >"$T/span.cfg"
sed -i "s|@include \"default.cfg\"|@include \"$(pwd)/configs/default.cfg\"|" "$T/span.cfg"
"$D" --batch "$T/span.cfg" --case ground >"$T/out" 2>"$T/err"; rc=$?
check "a_span_of_0_in_a_file_is_exit_2_naming_file_line_and_key" sh -c "[ $rc -eq 2 ] && grep -q 'span.cfg:[0-9]*: panel.hinge_span' '$T/err'"

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_batch: the batch interface: formats, exit codes, errors that name
# file:line and key, export round trip and atomicity.  Prints "ok N - name"
# or "not ok N - name" per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
py() { python3 -c "$@"; }

# -- usage ------------------------------------------------------------------
"$D" --help >"$T/out" 2>&1; check "help_exits_zero_and_shows_usage" [ $? -eq 0 ] && grep -q -- '--batch' "$T/out"
"$D" --version >"$T/out" 2>&1; check "version_exits_zero" [ $? -eq 0 ]
"$D" --batch --frobnicate >"$T/out" 2>"$T/err"; rc=$?
check "unknown_option_is_a_usage_error" [ $rc -eq 2 ]
check "unknown_option_message_names_it" grep -q -- '--frobnicate' "$T/err"

# -- default design, formats -------------------------------------------------
"$D" --batch >"$T/out" 2>"$T/err"; rc=$?
check "default_design_runs_and_latches" sh -c "[ $rc -eq 0 ] && grep -q latched '$T/out'"

"$D" --batch --rext 0,10,20,30,50 --format json >"$T/json" 2>"$T/err"; rc=$?
check "json_run_exits_zero" [ $rc -eq 0 ]
check "json_gives_one_line_per_rext" [ "$(wc -l <"$T/json")" -eq 5 ]
if py '
import json, sys
keys = ["r_ext_ohm","model","deployed","deploy_time_s","latch_speed_deg_s","peak_speed_deg_s",
        "peak_current_a","final_angle_deg","latch_kinetic_energy_j","energy_external_resistor_j",
        "energy_winding_j","steps","rhs_evals","warnings"]
rows = [json.loads(l) for l in open(sys.argv[1])]
assert [r["r_ext_ohm"] for r in rows] == [0,10,20,30,50], "order"
for r in rows:
    for k in keys: assert k in r, k
    assert r["deployed"] is True and isinstance(r["warnings"], list)
    assert abs(r["final_angle_deg"] - 90) < 1e-6
t = [r["deploy_time_s"] for r in rows]
# lower R_ext: more current, more damping, slower deployment
assert all(a > b for a, b in zip(t, t[1:])), t
' "$T/json" 2>"$T/pyerr"; then ok "json_rows_have_the_fields_in_order_and_slow_down_with_less_resistance"
else no "json_rows_have_the_fields_in_order_and_slow_down_with_less_resistance" "$(cat "$T/pyerr")"; fi

"$D" --batch --rext 0,50 --format csv >"$T/csv" 2>&1
check "csv_has_a_header_and_one_row_per_run" sh -c "[ \$(wc -l <'$T/csv') -eq 3 ] && head -1 '$T/csv' | grep -q '^r_ext_ohm,model,'"
check "csv_adds_the_solver_and_margins_after_the_columns_it_had" \
    sh -c "head -1 '$T/csv' | grep -q '^r_ext_ohm,model,outcome,deployed,deploy_time_s,.*,rhs_evals,.*,warnings,solver,margin_ecss_min,margin_ecss_angle_deg,margin_nasa_min,margin_nasa_angle_deg,margin_factors,latch_peak_torque_nm,' && tail -1 '$T/csv' | grep -q ',exact,'"
check "csv_adds_the_lock_up_after_the_margins" \
    sh -c "head -1 '$T/csv' | grep -q ',margin_factors,latch_peak_torque_nm,gear_peak_torque_nm,latch_rebound_deg,latch_impacts,latch_settle_time_s,energy_latch_elastic_j,energy_latch_damping_j,energy_latch_cam_j,energy_air_drag_j,energy_gravity_j,energy_offload_rig_j,energy_harness_j\$'"
"$D" --batch --rext 0,50 --format text >"$T/txt" 2>&1
check "text_table_lists_both_runs" sh -c "grep -q '^ *0 ' '$T/txt' && grep -q '^ *50 ' '$T/txt'"

# -- full vs reduced --------------------------------------------------------
"$D" --batch --rext 20 --format json --model full >"$T/full" 2>&1
"$D" --batch --rext 20 --format json --model full --solver dp45 >"$T/full45" 2>&1
"$D" --batch --rext 20 --format json --model reduced >"$T/red" 2>&1
if py '
import json, sys
f = json.loads(open(sys.argv[1]).read()); r = json.loads(open(sys.argv[2]).read())
e = json.loads(open(sys.argv[3]).read())
assert f["model"] == "full" and r["model"] == "reduced" and e["model"] == "full"
assert f["solver"] == "exact" and r["solver"] == "exact" and e["solver"] == "dp45"
assert abs(f["deploy_time_s"] - r["deploy_time_s"]) <= 1e-4 * r["deploy_time_s"]
assert abs(f["deploy_time_s"] - e["deploy_time_s"]) <= 1e-7 * e["deploy_time_s"]
# stiff: the explicit method is held at its stability limit; the closed form
# takes one piece on either model
assert e["steps"] > 10000 and f["steps"] == 1 and r["steps"] == 1
' "$T/full" "$T/red" "$T/full45" 2>"$T/pyerr"; then ok "full_and_reduced_agree_and_full_is_stiff_for_dp45_only"
else no "full_and_reduced_agree_and_full_is_stiff_for_dp45_only" "$(cat "$T/pyerr")"; fi
"$D" --batch --format json >"$T/auto" 2>&1
check "auto_picks_the_full_model_and_the_exact_solver_for_the_default_design" \
    sh -c "grep -q '\"model\":\"full\",\"solver\":\"exact\"' '$T/auto'"
"$D" --batch --format json --set environment.air_density=1.2kg/m^3 --set panel.width=0.6m \
    --set panel.length=0.6m >"$T/air" 2>&1
check "auto_picks_the_stiff_solver_for_a_design_with_air_drag" \
    sh -c "grep -q '\"model\":\"full\",\"solver\":\"rodas4\"' '$T/air'"
"$D" --batch --format text --rext 0,50 >"$T/txt" 2>&1
check "text_summary_names_the_solver" sh -c "grep -q 'solver' '$T/txt' && grep -q ' exact ' '$T/txt'"
"$D" --batch --solver nonsense >/dev/null 2>"$T/err"; rc=$?
check "an_unknown_solver_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q -- '--solver' '$T/err'"
# issue 12.5: designs the reduced model runs must not fail under auto
"$D" --batch --format json --set motor.back_emf_constant=7.9 >"$T/out" 2>"$T/err"; rc=$?
check "heavy_damping_does_not_fail_under_auto" sh -c "[ $rc -eq 0 ] && grep -q '\"outcome\":\"latched\"' '$T/out'"
"$D" --batch configs/paper-table1.cfg --format json --set motor.terminal_resistance=0.0885 \
    --set 'motor.inductance=2.33 uH' --rext 0 >"$T/out" 2>"$T/err"; rc=$?
check "a_tiny_resistance_and_inductance_does_not_fail_under_auto" sh -c "[ $rc -eq 0 ] && grep -q '\"model\":\"full\"' '$T/out'"
# the safety net: a full model the solver cannot finish (here: DP45 on the
# stiff full model against a step limit the reduced model fits in) falls back
# to the reduced one, with a warning, and the trajectory holds only the run
# that counts
"$D" --batch --format json --solver dp45 --set simulation.max_steps=40 --trajectory "$T/fb.csv" >"$T/out" 2>"$T/err"; rc=$?
if [ $rc -eq 0 ] && py '
import json, sys, csv
r = json.loads(open(sys.argv[1]).read())
assert r["model"] == "reduced" and r["solver"] == "dp45" and r["outcome"] == "latched", r["model"]
assert any("reduced model" in w for w in r["warnings"]), r["warnings"]
t = [float(x[1]) for x in list(csv.reader(open(sys.argv[2])))[1:]]
assert t[0] == 0 and all(a < b for a, b in zip(t, t[1:])), "trajectory not one run"
' "$T/out" "$T/fb.csv" 2>"$T/pyerr"; then ok "auto_falls_back_to_the_reduced_model_when_the_full_one_fails"
else no "auto_falls_back_to_the_reduced_model_when_the_full_one_fails" "rc $rc $(cat "$T/pyerr" "$T/err")"; fi
"$D" --batch --format json --model full --solver dp45 --set simulation.max_steps=40 >/dev/null 2>"$T/err"; rc=$?
check "a_forced_full_model_does_not_fall_back" sh -c "[ $rc -eq 1 ] && grep -q 'step limit' '$T/err'"

# -- --set ------------------------------------------------------------------
"$D" --batch --format json --set spring.stiffness="0.075 N m/rad" >"$T/soft" 2>&1
if py '
import json, sys
a = json.loads(open(sys.argv[1]).read()); b = json.loads(open(sys.argv[2]).read())
assert b["deploy_time_s"] > a["deploy_time_s"]
' "$T/auto" "$T/soft" 2>"$T/pyerr"; then ok "a_softer_spring_deploys_slower"
else no "a_softer_spring_deploys_slower" "$(cat "$T/pyerr")"; fi
"$D" --batch --set motor.inductanse=1 >"$T/out" 2>"$T/err"; rc=$?
check "set_unknown_key_is_exit_2_with_suggestion" sh -c "[ $rc -eq 2 ] && grep -q 'motor.inductance' '$T/err'"

# -- trajectory -------------------------------------------------------------
"$D" --batch --rext 0,50 --trajectory "$T/traj.csv" >/dev/null 2>&1
if py '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert list(rows[0].keys()) == ["r_ext_ohm","t_s","theta_deg","omega_deg_s","current_a"]
for r_ext in ("0", "50"):
    run = [r for r in rows if r["r_ext_ohm"] == r_ext]
    assert float(run[0]["t_s"]) == 0 and abs(float(run[-1]["theta_deg"]) - 90) < 1e-6
    th = [float(r["theta_deg"]) for r in run]
    assert all(a <= b for a, b in zip(th, th[1:]))
    assert all(float(r["current_a"]) <= 0 for r in run)  # braking
' "$T/traj.csv" 2>"$T/pyerr"; then ok "trajectory_runs_from_rest_to_the_latch"
else no "trajectory_runs_from_rest_to_the_latch" "$(cat "$T/pyerr")"; fi

# -- export -----------------------------------------------------------------
"$D" --batch --rext 23.7 --set panel.inertia="0.2 kg m^2" --export "$T/exp.cfg" --format json >"$T/a" 2>&1; rc=$?
"$D" --batch "$T/exp.cfg" --format json >"$T/b" 2>&1
# identical results; the notes (which presets the values came from) are
# comments in the exported file, which stands alone
sed -i 's/,"notes":\[.*\]}$/}/' "$T/a" "$T/b"
check "export_loads_back_to_the_identical_result" sh -c "[ $rc -eq 0 ] && cmp -s '$T/a' '$T/b'"
check "export_says_which_preset_each_group_came_from" grep -q '# from preset "faulhaber-2232u012sr"' "$T/exp.cfg"
cp "$T/exp.cfg" "$T/exp.orig"
"$D" --batch --export "$T/exp.cfg" >/dev/null 2>"$T/err"; rc=$?
check "export_refuses_to_overwrite_without_force" sh -c "[ $rc -eq 2 ] && cmp -s '$T/exp.cfg' '$T/exp.orig' && grep -q -- '--force' '$T/err'"
"$D" --batch --export "$T/exp.cfg" --force >/dev/null 2>&1
check "export_overwrites_with_force" sh -c "! cmp -s '$T/exp.cfg' '$T/exp.orig'"
"$D" --batch --set motor.inductance="3 ohm" --export "$T/bad.cfg" >/dev/null 2>&1; rc=$?
check "export_writes_nothing_for_an_invalid_design" sh -c "[ $rc -eq 2 ] && [ ! -e '$T/bad.cfg' ]"
check "export_leaves_no_temporary_file" sh -c "[ -z \"\$(ls '$T' | grep 'exp.cfg.')\" ]"
"$D" --batch --rext 0,10 --export "$T/two.cfg" >/dev/null 2>&1; rc=$?
check "export_with_a_list_of_rext_is_a_usage_error" sh -c "[ $rc -eq 2 ] && [ ! -e '$T/two.cfg' ]"

# -- bad input names file, line and key ----------------------------------------
cat >"$T/bad1.cfg" <<'CFG'
motor = {
  terminal_resistance = "4.09 ohm";
  inductance = "3 ohm";
};
CFG
"$D" --batch "$T/bad1.cfg" >/dev/null 2>"$T/err"; rc=$?
check "wrong_dimension_is_exit_2" [ $rc -eq 2 ]
check "wrong_dimension_names_file_line_and_key" grep -q "bad1.cfg:3: motor.inductance" "$T/err"
cat >"$T/bad2.cfg" <<'CFG'
@include "PAPER"
spring = { preload_angle = 180; };
CFG
sed -i "s|PAPER|$(pwd)/configs/paper-table1.cfg|" "$T/bad2.cfg"
"$D" --batch "$T/bad2.cfg" >/dev/null 2>"$T/err"; rc=$?
check "bare_angle_is_an_error_with_line_and_key" sh -c "[ $rc -eq 2 ] && grep -q 'bad2.cfg:2: spring.preload_angle' '$T/err'"
printf 'motor = { terminal_resistance = "4.09 ohm" \n' >"$T/bad3.cfg"
"$D" --batch "$T/bad3.cfg" >/dev/null 2>"$T/err"; rc=$?
check "syntax_error_is_exit_2_with_file" sh -c "[ $rc -eq 2 ] && grep -q 'bad3.cfg' '$T/err'"
"$D" --batch "$T/missing.cfg" >/dev/null 2>"$T/err"; rc=$?
check "missing_file_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'missing.cfg' '$T/err'"
"$D" --batch --rext 5,-3 >/dev/null 2>"$T/err"; rc=$?
check "negative_rext_is_exit_2" [ $rc -eq 2 ]

# -- results that are not errors, and errors that are the solver's ------------
"$D" --batch --format json --set panel.hinge_friction_torque="0.5 N m" >"$T/out" 2>&1; rc=$?
check "a_panel_that_does_not_deploy_is_a_result" sh -c "[ $rc -eq 0 ] && grep -q '\"deployed\":false' '$T/out' && grep -q '\"deploy_time_s\":null' '$T/out'"
"$D" --batch --solver rodas4 --set simulation.max_steps=5 >/dev/null 2>"$T/err"; rc=$?
check "step_limit_is_exit_1_with_a_message" sh -c "[ $rc -eq 1 ] && grep -q 'step limit' '$T/err'"

# -- the paper's printed k_e ---------------------------------------------------
"$D" --batch configs/paper-table1.cfg --format json >"$T/paper" 2>&1
if py '
import json, sys
r = json.loads(open(sys.argv[1]).read())
w = " ".join(r["warnings"])
assert "2*pi" in w and "back_emf_constant" in w, w
assert "energy balance" in w, w
' "$T/paper" 2>"$T/pyerr"; then ok "paper_values_warn_about_the_2pi_in_k_e_and_the_energy_balance"
else no "paper_values_warn_about_the_2pi_in_k_e_and_the_energy_balance" "$(cat "$T/pyerr")"; fi
# -- presets ----------------------------------------------------------------
"$D" --list-presets --format json >"$T/presets" 2>"$T/err"; rc=$?
if [ $rc -eq 0 ] && py '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
kinds = {r["kind"] for r in rows}
assert kinds == {"motor", "gearhead", "panel"}, kinds
m = [r for r in rows if r["name"] == "faulhaber-2232u012sr"][0]
assert abs(m["terminal_resistance_ohm"] - 4.09) < 1e-12 and abs(m["torque_constant_n_m_a"] - 0.016) < 1e-15
assert all(r["source"] for r in rows)
' "$T/presets" 2>"$T/pyerr"; then ok "list_presets_gives_name_kind_source_and_figures"
else no "list_presets_gives_name_kind_source_and_figures" "$(cat "$T/err" "$T/pyerr")"; fi
"$D" --list-presets gearhead >"$T/out" 2>&1
check "list_presets_filters_by_kind" sh -c "grep -q faulhaber-22-7-159 '$T/out' && ! grep -q 'faulhaber-2232u012sr\|  motor  ' '$T/out'"
"$D" --batch --format json --set motor=maxon-re25-118752 >"$T/out" 2>&1; rc=$?
check "set_selects_a_motor_preset" sh -c "[ $rc -eq 0 ] && grep -q 'preset maxon-re25-118752' '$T/out'"
"$D" --batch --set motor=no-such-motor >/dev/null 2>"$T/err"; rc=$?
check "unknown_preset_is_exit_2_naming_the_search_path" sh -c "[ $rc -eq 2 ] && grep -q 'looked in' '$T/err'"
# -- inputs that used to slip through ------------------------------------------
printf 'circuit = { external_resistance = 5000000000; };\n' >"$T/wide.cfg"
"$D" --batch "$T/wide.cfg" >/dev/null 2>"$T/err"; rc=$?
check "integer_beyond_32_bits_is_refused_not_wrapped" sh -c "[ $rc -eq 2 ] && grep -q 'wide.cfg:1: 5000000000: too large' '$T/err'"
printf '@include "%s/configs/default.cfg"\n# a last comment without a newline' "$(pwd)" >"$T/eof.cfg"
"$D" --batch "$T/eof.cfg" >/dev/null 2>&1
check "a_final_comment_without_newline_loads" [ $? -eq 0 ]
printf '\357\273\277@include "%s/configs/default.cfg"\n' "$(pwd)" >"$T/bom.cfg"
"$D" --batch "$T/bom.cfg" >/dev/null 2>&1
check "a_byte_order_mark_is_skipped" [ $? -eq 0 ]
mkfifo "$T/fifo" 2>/dev/null
timeout 120 "$D" --batch "$T/fifo" >/dev/null 2>"$T/err"; rc=$?
check "a_fifo_is_refused_not_waited_on" sh -c "[ $rc -eq 2 ] && grep -q 'not a regular file' '$T/err'"
: >"$T/base.cfg"
awk -v b="$T/base.cfg" 'BEGIN { for (i = 0; i < 300; i++) printf "@include \"%s\"\n", b }' >"$T/many.cfg"
timeout 120 "$D" --batch "$T/many.cfg" >/dev/null 2>"$T/err"; rc=$?
check "include_count_is_bounded" sh -c "[ $rc -eq 2 ] && grep -q 'more than 256 files' '$T/err'"
"$D" --batch --rext "4,09 ohm" >/dev/null 2>"$T/err"; rc=$?
check "a_decimal_comma_in_rext_is_caught" sh -c "[ $rc -eq 2 ] && grep -q 'decimal' '$T/err'"
"$D" --batch --rext "0,,10" >/dev/null 2>&1
check "an_empty_rext_item_is_refused" [ $? -eq 2 ]
"$D" --batch >/dev/full 2>"$T/err"; rc=$?
check "a_failed_write_of_the_results_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'cannot write the results' '$T/err'"
"$D" --batch --export "$T/e1.cfg" --trajectory "$T/no/such/dir/t.csv" >/dev/null 2>&1; rc=$?
check "nothing_is_written_when_an_output_cannot_be_opened" sh -c "[ $rc -eq 2 ] && [ ! -e '$T/e1.cfg' ]"
"$D" --batch --set "motor.no_load_speed=163 s^-1" >/dev/null 2>"$T/err"; rc=$?
check "a_frequency_is_not_taken_for_a_speed" sh -c "[ $rc -eq 2 ] && grep -q 'frequency, not a speed' '$T/err'"
# tuned to the reduced model (the full one stalls 3e-5 deg short of the latch)
# at the motor's reference temperature (22 C: R, k as printed)
"$D" --batch --format json --model reduced --set "spring.preload_angle=83.566 deg" --set "environment.temperature=22 C" >"$T/out" 2>&1
check "a_panel_that_just_reaches_the_latch_latches" grep -q '"outcome":"latched"' "$T/out"
# -- motion in both directions: the issue's measured cases --------------------
# (measured at the motor's reference temperature, 22 C: R and k as printed)
TREF="--set environment.temperature=22C"
"$D" --batch $TREF --format json --rext 0 --model full --set motor.inductance="3 H" >"$T/o1" 2>&1
"$D" --batch $TREF --format json --set deployment.latch_angle="200 deg" >"$T/o2" 2>&1
for r in 0 0.05 0.2; do
    "$D" --batch $TREF --format json --rext $r --set panel.hinge_friction_torque="0.3 N m" || echo FAIL
done >"$T/o3" 2>&1
for rt in 1e-6 1e-10; do
    "$D" --batch $TREF --format json --model reduced --rext 0 --set panel.hinge_friction_torque="0.3 N m" --set simulation.rtol=$rt || echo FAIL
done >"$T/o4" 2>&1
if py '
import json, sys
rel = lambda a, b, t: abs(a - b) <= t * abs(b)
a = json.loads(open(sys.argv[1]).read())
assert a["outcome"] == "latched" and a["sticks"] == 1, a
assert rel(a["deploy_time_s"], 12.0233385, 1e-6) and abs(a["latch_speed_deg_s"] - 4.8948) < 5e-5, a
b = json.loads(open(sys.argv[2]).read())
assert b["outcome"] == "turned_back_rests" and abs(b["max_angle_deg"] - 193.9) < 0.05, b
assert b["rest_angle_deg"] == 180 and b["deploy_time_s"] is None, b
c = [json.loads(l) for l in open(sys.argv[3])]
assert len(c) == 3 and all(r["outcome"] == "rests" for r in c), c
assert all(rel(r["rest_angle_deg"], 65.40844, 1e-6) for r in c), c
d = [json.loads(l) for l in open(sys.argv[4])]
assert rel(d[0]["rest_time_s"], d[1]["rest_time_s"], 1e-6), d
assert rel(a["latch_kinetic_energy_panel_j"], 0.5 * 0.18 * (a["latch_speed_deg_s"] * 3.141592653589793 / 180) ** 2, 1e-9), a
' "$T/o1" "$T/o2" "$T/o3" "$T/o4" 2>"$T/pyerr"; then ok "the_measured_cases_latch_turn_back_and_rest_as_they_should"
else no "the_measured_cases_latch_turn_back_and_rest_as_they_should" "$(cat "$T/pyerr")"; fi
"$D" --batch $TREF --set deployment.latch_angle="200 deg" >"$T/txt" 2>&1
check "the_text_summary_uses_the_outcome_words" sh -c "grep -q ' turned_back_rests ' '$T/txt' && grep -q 'does not latch: turned_back_rests: turned back at 193.8[0-9] deg, rests at 180 deg' '$T/txt'"
"$D" --batch $TREF --format csv --set deployment.latch_angle="200 deg" >"$T/csv" 2>&1
if py '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows[0]["outcome"] == "turned_back_rests" and abs(float(rows[0]["max_angle_deg"]) - 193.86) < 0.01, rows
assert float(rows[0]["rest_angle_deg"]) == 180 and rows[0]["latch_kinetic_energy_panel_j"] == "", rows
' "$T/csv" 2>"$T/pyerr"; then ok "csv_carries_the_rest_and_turning_point_columns"
else no "csv_carries_the_rest_and_turning_point_columns" "$(cat "$T/pyerr")"; fi
exit 0

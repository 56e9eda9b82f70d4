#!/bin/sh
# SPDX-License-Identifier: MIT
# test_study: batch mode's design answers: requirements in every format,
# --rext ranges streamed with flat memory, --sweep grids, --solve (reruns
# meet the target), --design-window (edges where a margin crosses zero).
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
pycheck() { name=$1; shift; if python3 -c "$@" 2>"$T/pyerr"; then ok "$name"; else no "$name" "$(cat "$T/pyerr")"; fi; }
# Checks that need nothing from each other are queued and run at the end in
# one Python process (each interpreter start costs more than the check).
mkdir -p "$T/q"
pyq() {
    qd="$T/q/$(printf '%03d' "$(ls "$T/q" | wc -l)")"; mkdir -p "$qd"
    printf '%s' "$1" >"$qd/name"; printf '%s' "$2" >"$qd/code.py"; shift 2
    for a in "$@"; do printf '%s\n' "$a"; done >"$qd/args"
}
run_queue() {
    python3 - "$T/q" "$n" <<'PY'
import os, sys, traceback
q, n = sys.argv[1], int(sys.argv[2])
for d in sorted(os.listdir(q)):
    p = os.path.join(q, d)
    name = open(os.path.join(p, "name")).read()
    code = open(os.path.join(p, "code.py")).read()
    sys.argv = ["check"] + open(os.path.join(p, "args")).read().splitlines()
    n += 1
    try:
        exec(compile(code, name, "exec"), {"__name__": "__check__"})
        print("ok %d - %s" % (n, name))
    except BaseException:
        print("not ok %d - %s" % (n, name))
        print("#   " + traceback.format_exc().rstrip().replace("\n", "\n#   "))
PY
}

REQ="--set requirements.deploy_time_max=20s --set requirements.latch_speed_max=5deg/s --set requirements.peak_current_max=0.2A"
# -- requirements ---------------------------------------------------------------
"$D" --batch $REQ --rext 0,50 --format json >"$T/req.json" 2>"$T/err"; rc=$?
check "a_failed_requirement_is_a_result_exit_0" [ $rc -eq 0 ]
pyq "requirements_json_has_limit_value_margins_and_pass_in_si" '
import json, sys, math
rows = [json.loads(l) for l in open(sys.argv[1])]
for r in rows:
    q = {x["name"]: x for x in r["requirements"]}
    assert [x["name"] for x in r["requirements"]] == ["deploy_time_max", "latch_speed_max", "peak_current_max"]
    for x in r["requirements"]:
        assert sorted(x) == ["limit", "margin", "margin_rel", "name", "pass", "value"], sorted(x)
    t = q["deploy_time_max"]
    assert t["limit"] == 20 and abs(t["value"] - r["deploy_time_s"]) < 1e-9 * t["value"]
    assert abs(t["margin"] - (20 - t["value"])) < 1e-8 and abs(t["margin_rel"] - t["margin"] / 20) < 1e-9
    s = q["latch_speed_max"]
    assert abs(s["limit"] - 5 * math.pi / 180) < 1e-12           # SI: rad/s
    assert abs(s["value"] - r["latch_speed_deg_s"] * math.pi / 180) < 1e-9
    assert s["pass"] == (s["margin"] >= 0)
a, b = rows
assert {x["name"]: x["pass"] for x in b["requirements"]}["latch_speed_max"] is False
' "$T/req.json"
"$D" --batch $REQ --set panel.hinge_friction_torque="0.5 N m" --format json >"$T/stall.json" 2>&1
pyq "a_panel_that_does_not_latch_fails_the_time_and_speed_requirements" '
import json, sys
r = json.loads(open(sys.argv[1]).read())
q = {x["name"]: x for x in r["requirements"]}
assert r["deployed"] is False
assert q["deploy_time_max"]["pass"] is False and q["deploy_time_max"]["margin"] is None
assert q["latch_speed_max"]["pass"] is False
assert q["peak_current_max"]["pass"] is True
' "$T/stall.json"
"$D" --batch $REQ --rext 0,50 --format csv >"$T/req.csv" 2>&1
pyq "csv_gets_requirement_columns" '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows[0]["deploy_time_max_limit_s"] == "20" and rows[1]["latch_speed_max_pass"] == "false"
assert float(rows[0]["deploy_time_max_margin_s"]) == 20 - float(rows[0]["deploy_time_s"]) or \
       abs(float(rows[0]["deploy_time_max_margin_s"]) - (20 - float(rows[0]["deploy_time_s"]))) < 1e-8
' "$T/req.csv"
# every requirement kind, on a compliant latch so that the lock-up's have values
ALLREQ="--set requirements.deploy_time_min=1s --set requirements.deploy_time_max=20s
 --set requirements.latch_speed_max=80deg/s --set requirements.latch_speed_min=10deg/s
 --set requirements.latch_energy_max=500mJ --set requirements.latch_energy_min=20mJ
 --set requirements.peak_current_max=0.2A --set requirements.peak_speed_max=100deg/s
 --set requirements.motorisation_margin_min=0.5 --set requirements.latch_torque_max=30Nm
 --set requirements.gear_torque_max=10Nm --set requirements.latch_rebound_max=1deg"
"$D" --batch $ALLREQ --set 'latch.stiffness=1e4 N m/rad' --set 'latch.damping=1 N m s/rad' --format csv \
    >"$T/allreq.csv" 2>&1
"$D" --batch $ALLREQ --set 'latch.stiffness=1e4 N m/rad' --set 'latch.damping=1 N m s/rad' --format json \
    >"$T/allreq.json" 2>&1
pyq "csv_requirement_columns_are_in_their_quantitys_csv_unit" '
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 1, rows
r = rows[0]
# name: (the quantity column of the CSV, its unit suffix, the limit as set, a minimum?)
want = {
    "deploy_time_min": ("deploy_time_s", "_s", 1, 1), "deploy_time_max": ("deploy_time_s", "_s", 20, 0),
    "latch_speed_max": ("latch_speed_deg_s", "_deg_s", 80, 0),
    "latch_energy_max": ("latch_kinetic_energy_j", "_j", 0.5, 0),
    "peak_current_max": ("peak_current_a", "_a", 0.2, 0),
    "peak_speed_max": ("peak_speed_deg_s", "_deg_s", 100, 0),
    "motorisation_margin_min": (None, "", 0.5, 1),
    "latch_speed_min": ("latch_speed_deg_s", "_deg_s", 10, 1),
    "latch_energy_min": ("latch_kinetic_energy_j", "_j", 0.02, 1),
    "latch_torque_max": ("latch_peak_torque_nm", "_nm", 30, 0),
    "gear_torque_max": ("gear_peak_torque_nm", "_nm", 10, 0),
    "latch_rebound_max": ("latch_rebound_deg", "_deg", 1, 0),
}
cols = list(r)
first = cols.index("energy_harness_j") + 1
expect = []
for n, (qc, u, lim, is_min) in want.items():
    expect += [n + "_limit" + u, n + "_value" + u, n + "_margin" + u, n + "_margin_rel", n + "_pass"]
assert cols[first:] == expect, cols[first:]
for n, (qc, u, lim, is_min) in want.items():
    limit, margin = float(r[n + "_limit" + u]), r[n + "_margin" + u]
    assert limit == lim, (n, limit, lim)               # 80 deg/s reads 80, not 1.396 (rad/s)
    if qc is None:                                     # the motorisation margin: the smaller standard
        ms = [float(r[c]) for c in ("margin_ecss_min", "margin_nasa_min") if r[c]]
        if not ms:
            assert r[n + "_value" + u] == "" and r[n + "_pass"] == "true", r
            continue
        q = min(ms)
    else:
        q = float(r[qc])
    v = float(r[n + "_value" + u])
    assert abs(v - q) <= 1e-9 * abs(q), (n, v, qc, q)  # the same scale as the quantity column
    m = (v - limit) if is_min else (limit - v)
    assert abs(float(margin) - m) <= 1e-8 * max(abs(m), abs(limit)), (n, margin, m)
    assert abs(float(r[n + "_margin_rel"]) - m / abs(limit)) <= 1e-8, n
    assert r[n + "_pass"] == ("true" if m >= 0 else "false"), n
# JSON keeps its names and SI
j = json.loads(open(sys.argv[2]).readline())
q = {x["name"]: x for x in j["requirements"]}
assert list(q) == list(want), list(q)
for x in j["requirements"]:
    assert sorted(x) == ["limit", "margin", "margin_rel", "name", "pass", "value"], sorted(x)
for n, si in (("latch_speed_max", 80 * math.pi / 180), ("latch_energy_max", 0.5), ("latch_rebound_max", math.pi / 180)):
    assert abs(q[n]["limit"] - si) <= 1e-9 * si, (n, q[n]["limit"], si)  # rad/s, J, rad: 10 digits
' "$T/allreq.csv" "$T/allreq.json"
"$D" --batch $REQ --rext 0,50 >"$T/req.txt" 2>&1
check "text_gets_requirement_columns_with_pass_and_fail" sh -c "grep -q 'latch_speed_max' '$T/req.txt' && grep -q 'FAIL' '$T/req.txt' && grep -q ' ok' '$T/req.txt'"
"$D" --batch $REQ --export "$T/req.cfg" >/dev/null 2>&1
"$D" --batch "$T/req.cfg" --format json >"$T/req2.json" 2>&1
check "requirements_are_exported_and_load_back" sh -c "grep -q 'deploy_time_max = 20.0' '$T/req.cfg' && grep -q '\"name\":\"peak_current_max\"' '$T/req2.json'"
"$D" --batch --set requirements.deploy_time_max=20A >/dev/null 2>"$T/err"; rc=$?
check "a_requirement_in_the_wrong_unit_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'requirements.deploy_time_max' '$T/err'"

# -- ranges and streaming -------------------------------------------------------
"$D" --batch --rext 0:100:0.5 --format csv >"$T/r.csv" 2>&1
check "rext_step_range_is_inclusive_of_its_end" sh -c "[ \$(wc -l <'$T/r.csv') -eq 202 ] && tail -1 '$T/r.csv' | grep -q '^100,'"
"$D" --batch --rext 1:1000*40 --format json >"$T/log.json" 2>&1
pyq "rext_log_range_gives_count_values_spaced_in_log" '
import json, sys
x = [json.loads(l)["r_ext_ohm"] for l in open(sys.argv[1])]
assert len(x) == 40 and x[0] == 1 and x[-1] == 1000
q = [b / a for a, b in zip(x, x[1:])]
assert max(q) / min(q) < 1 + 1e-8
' "$T/log.json"
pycheck "a_long_rext_range_streams_with_flat_memory" '
import resource, subprocess, sys
def rss(count):
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    p = subprocess.run([sys.argv[1], "--batch", "--rext", "0:%d:1" % (count - 1), "--format", "csv",
                        "--set", "simulation.rtol=1e-5", "--set", "simulation.atol=1e-7"],
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    assert p.returncode == 0, p.returncode
    lines = p.stdout.count(b"\n")
    assert lines == count + 1, lines
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
small = rss(100)      # max RSS so far (KiB): the small run
big = rss(100000)     # the largest of both: grows only if the big one grew
assert big - small < 2048, (small, big)
' "$D"

# -- sweeps ------------------------------------------------------------------------
"$D" --batch --sweep 'spring.stiffness=0.1,0.15 N m/rad' --rext 0,50 --format json >"$T/grid.json" 2>"$T/err"; rc=$?
pyq "sweep_and_rext_make_a_grid_and_rows_name_the_swept_keys" '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert [(r["sweep"]["spring.stiffness"], r["sweep"]["circuit.external_resistance"]) for r in rows] == \
       [(0.1, 0), (0.1, 50), (0.15, 0), (0.15, 50)]
assert all(r["r_ext_ohm"] == r["sweep"]["circuit.external_resistance"] for r in rows)
# a stiffer spring deploys faster
assert rows[2]["deploy_time_s"] < rows[0]["deploy_time_s"]
' "$T/grid.json"
"$D" --batch --sweep spring.stiffness=0.05:0.3:0.05N*m/rad --sweep gearbox.efficiency=50:100:25% --format csv >"$T/g2.csv" 2>&1
pyq "two_sweeps_with_units_attached_give_the_grid_in_csv" '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 18, len(rows)
assert [float(r["gearbox.efficiency"]) for r in rows[:3]] == [0.5, 0.75, 1.0]
assert abs(float(rows[-1]["spring.stiffness"]) - 0.3) < 1e-15
' "$T/g2.csv"
"$D" --batch --sweep spring.stifness=1:2:1 >/dev/null 2>"$T/err"; rc=$?
check "sweep_of_an_unknown_key_suggests_one" sh -c "[ $rc -eq 2 ] && grep -q 'did you mean spring.stiffness' '$T/err'"
"$D" --batch --sweep gearbox.efficiency=0.5:1.5:0.5 >/dev/null 2>"$T/err"; rc=$?
check "sweep_out_of_the_keys_range_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'out of range' '$T/err'"
"$D" --batch --sweep "deployment.latch_angle=-10:90:50 deg" --format csv >"$T/out" 2>"$T/err"; rc=$?
check "a_sweep_point_breaking_a_cross_key_rule_is_exit_2_before_any_row" sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'latch_angle (-10 deg, the sweep) must be beyond' '$T/err'"
"$D" --batch --sweep circuit.external_resistance=0,1 --rext 5 >/dev/null 2>"$T/err"; rc=$?
check "rext_given_twice_is_a_usage_error" sh -c "[ $rc -eq 2 ] && grep -q 'give R_ext once' '$T/err'"
"$D" --batch --sweep spring.stiffness=0.1,0.2 --export "$T/x.cfg" >/dev/null 2>&1; rc=$?
check "export_with_a_sweep_is_a_usage_error" sh -c "[ $rc -eq 2 ] && [ ! -e '$T/x.cfg' ]"

# -- solve ------------------------------------------------------------------------
"$D" --batch --solve deploy_time=10s --format json >"$T/solve.json" 2>"$T/err"; rc=$?
r=$(python3 -c 'import json,sys; print(repr(json.loads(open(sys.argv[1]).read())["solved"]["value"]))' "$T/solve.json" 2>/dev/null)
"$D" --batch --rext "$r" --format json >"$T/rerun.json" 2>&1
pyq "solved_rext_rerun_in_batch_meets_the_target_to_1e-6" '
import json, sys
s = json.loads(open(sys.argv[1]).read()); r = json.loads(open(sys.argv[2]).read())
assert s["solved"]["key"] == "circuit.external_resistance" and s["solved"]["target"] == 10
assert s["r_ext_ohm"] == r["r_ext_ohm"]
assert abs(r["deploy_time_s"] - 10) <= 1e-6 * 10, r["deploy_time_s"]
assert abs(s["solved"]["residual"]) <= 1e-6 * 10
' "$T/solve.json" "$T/rerun.json"
"$D" --batch --solve latch_energy=2mJ --format json >"$T/se.json" 2>&1
r=$(python3 -c 'import json,sys; print(repr(json.loads(open(sys.argv[1]).read())["solved"]["value"]))' "$T/se.json" 2>/dev/null)
"$D" --batch --rext "$r" --format json >"$T/rerun2.json" 2>&1
pyq "a_latch_energy_target_reruns_to_1e-6" '
import json, sys
r = json.loads(open(sys.argv[1]).read())
assert abs(r["latch_kinetic_energy_j"] - 2e-3) <= 1e-6 * 2e-3, r["latch_kinetic_energy_j"]
' "$T/rerun2.json"
"$D" --batch --solve deploy_time=3s --for spring.stiffness --within 0.05:1N*m/rad --format json >"$T/sk.json" 2>&1
pyq "solve_for_another_key_within_a_range" '
import json, sys
s = json.loads(open(sys.argv[1]).read())
assert s["solved"]["key"] == "spring.stiffness" and 0.05 <= s["solved"]["value"] <= 1
assert abs(s["deploy_time_s"] - 3) <= 3e-6
' "$T/sk.json"
# peak current against the gear ratio rises (more back-EMF) then falls (the
# panel is slowed to a crawl): two roots, each reproduced by a rerun
"$D" --batch --solve peak_current=0.05A --for gearbox.ratio --format json >"$T/two.json" 2>&1
pyq "a_non_monotone_response_gives_every_root_and_each_reruns_to_1e-6" '
import json, subprocess, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 2, len(rows)
n = [r["solved"]["value"] for r in rows]
assert n[0] < n[1]
for v in n:
    out = subprocess.run([sys.argv[2], "--batch", "--set", "gearbox.ratio=%r" % v, "--format", "json"],
                         stdout=subprocess.PIPE, check=True).stdout
    i = json.loads(out)["peak_current_a"]
    assert abs(i - 0.05) <= 1e-6 * 0.05, (v, i)
' "$T/two.json" "$D"
"$D" --batch --solve deploy_time=30s >/dev/null 2>"$T/err"; rc=$?
check "an_unreachable_target_is_exit_2_naming_the_reachable_range" sh -c "[ $rc -eq 2 ] && grep -q 'not reachable' '$T/err' && grep -q 'ranges from .* (at 10000 ohm) to .* (at 0 ohm)' '$T/err'"
"$D" --batch --solve deploy_tim=3s >/dev/null 2>"$T/err"; rc=$?
check "an_unknown_target_quantity_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'deploy_time' '$T/err'"
"$D" --batch --solve deploy_time=3s --rext 0,10 >/dev/null 2>&1
check "solve_with_a_rext_list_is_a_usage_error" [ $? -eq 2 ]

# -- design window -------------------------------------------------------------------
W="--set requirements.deploy_time_max=8s --set requirements.latch_speed_max=10deg/s"
"$D" --batch $W --design-window --format json >"$T/win.json" 2>"$T/err"; rc=$?
pycheck "design_window_json_is_one_object_then_the_run_at_the_recommended_value" '
import json, sys
lines = open(sys.argv[1]).read().splitlines()
w = json.loads(lines[0]); r = json.loads(lines[1])
assert sorted(w) == ["case", "cases_not_covered", "key", "min_margin_rel", "recommended", "recommended_cliff",
                     "resolution", "runs", "solver_failures", "tolerances_not_covered", "windows"], sorted(w)
assert w["recommended_cliff"] is None, w  # no cliff at the window edges
assert w["solver_failures"] == 0, w
assert w["case"] == "nominal" and w["cases_not_covered"] == [] and w["tolerances_not_covered"] == 0, w
assert w["key"] == "circuit.external_resistance" and len(w["windows"]) == 1
a, b = w["windows"][0]
assert a < w["recommended"] < b
assert abs(r["r_ext_ohm"] - w["recommended"]) <= 1e-9 * w["recommended"]
assert abs(min(x["margin_rel"] for x in r["requirements"]) - w["min_margin_rel"]) < 1e-8
print(repr(a), repr(b), file=open(sys.argv[2], "w"))
' "$T/win.json" "$T/edges"
set -- $(cat "$T/edges" 2>/dev/null)
"$D" --batch $W --rext "$1,$2" --format json >"$T/edges.json" 2>&1
pyq "design_window_edges_are_where_a_margin_crosses_zero" '
import json, sys
a, b = [json.loads(l) for l in open(sys.argv[1])]
qa = {x["name"]: x for x in a["requirements"]}; qb = {x["name"]: x for x in b["requirements"]}
assert abs(a["deploy_time_s"] - 8) <= 1e-6 * 8 and qa["deploy_time_max"]["pass"], a["deploy_time_s"]
assert abs(b["latch_speed_deg_s"] - 10) <= 1e-6 * 10 and qb["latch_speed_max"]["pass"], b["latch_speed_deg_s"]
' "$T/edges.json"
"$D" --batch --set requirements.deploy_time_max=5s --set requirements.latch_speed_max=10deg/s --design-window --format json >"$T/none.json" 2>"$T/err"; rc=$?
check "an_empty_window_says_which_requirement_excludes_what" sh -c "[ $rc -eq 0 ] && grep -q '\"windows\":\[\]' '$T/none.json' && grep -q 'deploy_time_max fails on 0 ohm' '$T/err' && grep -q 'latch_speed_max fails on' '$T/err'"
"$D" --batch --design-window >/dev/null 2>"$T/err"; rc=$?
check "a_design_window_without_requirements_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'no requirement' '$T/err'"
# nothing resists: the motorisation margin is infinite, a pass (margin.h), so
# it does not close the window; the deployment-time limit alone sets it
"$D" --batch --design-window --set requirements.deploy_time_max=20s --set requirements.motorisation_margin_min=0 \
     --format json >"$T/inf.json" 2>"$T/err"; rc=$?
pycheck "an_infinite_motorisation_margin_passes_in_the_design_window" '
import json, sys
w = json.loads(open(sys.argv[1]).readline())
assert w["windows"] == [[0, 10000]], w
assert w["min_margin_rel"] is not None and w["min_margin_rel"] > 0, w
' "$T/inf.json"
# a window that ends where the solver fails says so: the run just below
# its lower edge is a solver failure, not a failing requirement
M="--set simulation.solver=rodas4 --set simulation.max_steps=60 --set requirements.deploy_time_max=3s --set requirements.latch_speed_max=80deg/s"
"$D" --batch $M --design-window --format json 2>/dev/null | head -n 1 >"$T/sf.json"
"$D" --batch $M --design-window 2>/dev/null | grep '^design window' >"$T/sf.txt"
lo=$(python3 -c 'import json,sys; print(json.loads(open(sys.argv[1]).readline())["windows"][0][0] * 0.99)' "$T/sf.json")
"$D" --batch $M --rext "$lo" >/dev/null 2>"$T/sf.err"; rc=$?
check "a_window_edge_at_solver_failures_says_it_is_the_solver_s" sh -c "[ $rc -eq 1 ] && grep -q 'step limit' '$T/sf.err' &&
    grep -q 'failed in the solver' '$T/sf.txt' && grep -q '\"solver_failures\":[1-9]' '$T/sf.json'"
# a key whose value is 0, searched over its whole valid range (harness
# stiffness 0 .. 1e6 N m/rad; the panel latches only below ~0.23): the window
# is found where it latches, its edges agree with a bisection written here on
# plain runs, and the resolution is stated for the latching stretch too
HW="--set requirements.deploy_time_min=1.60148747s --set requirements.deploy_time_max=1.614145001s"
"$D" --batch $HW --design-window --for panel.harness_stiffness --format json 2>"$T/hw.err" | head -n 1 >"$T/hw.json"
pycheck "a_window_in_a_sliver_of_a_whole_range_search_is_found_and_its_edges_agree_with_a_bisection" '
import json, subprocess, sys
w = json.loads(open(sys.argv[1]).readline())
assert len(w["windows"]) == 1, w
lo, hi = w["windows"][0]
def t(k):
    out = subprocess.run([sys.argv[2], "--batch", "--format", "json", "--set", "panel.harness_stiffness=%.17g" % k],
                         capture_output=True, text=True, check=True).stdout
    r = json.loads(out.splitlines()[0])
    return r["deploy_time_s"]
def cross(target, a, b):  # deploy time rises with the harness stiffness here
    assert t(a) < target < t(b), (a, b, target)
    for _ in range(60):
        m = 0.5 * (a + b)
        if t(m) < target: a = m
        else: b = m
        if b - a < 1e-12: break
    return 0.5 * (a + b)
true_lo, true_hi = cross(1.60148747, 0.0, 0.1), cross(1.614145001, 0.0, 0.1)
assert abs(lo - true_lo) < 1e-9 and abs(hi - true_hi) < 1e-9, (lo, hi, true_lo, true_hi)
fine = w["resolution"]
assert fine["latching"]["from"] == 0 and 0.2 < fine["latching"]["to"] < 0.25, fine
assert fine["latching"]["absolute"] < 1e-6, fine
' "$T/hw.json" "$D"
# an empty window's exclusions cover the whole range (they never leave a gap
# that no window fills), here and on the sliver search with limits no value meets
"$D" --batch --set requirements.deploy_time_max=5s --set requirements.latch_speed_max=10deg/s --design-window \
     --format json 2>/dev/null | head -n 1 >"$T/ex1.json"
"$D" --batch --set requirements.deploy_time_min=1.61s --set requirements.deploy_time_max=1.605s \
     --design-window --for panel.harness_stiffness --format json 2>/dev/null | head -n 1 >"$T/ex2.json"
pycheck "an_empty_window_s_exclusions_cover_the_whole_range" '
import json, sys
for f, (a, b) in zip(sys.argv[1:], ((0, 1e4), (0, 1e6))):
    w = json.loads(open(f).readline())
    assert w["windows"] == [], w
    iv = sorted(tuple(x) for e in w["excluded"] for x in e["fails"])
    reach = a
    for lo, hi in iv:
        assert lo <= reach + 1e-9 * (b - a), (f, reach, lo, iv)
        reach = max(reach, hi)
    assert reach >= b, (f, reach, iv)
' "$T/ex1.json" "$T/ex2.json"
# a window whose lower edge is a latching cliff (the pawl's cam stops a slow
# panel): the recommendation keeps 10 % of its value from the cliff, which a
# bisection written here on plain runs locates
CAM="--set latch.engage_torque=0.5N*m --set latch.engage_travel=5deg --set requirements.latch_speed_max=200deg/s"
"$D" --batch $CAM --design-window --format json 2>/dev/null | head -n 1 >"$T/cam.json"
pycheck "a_recommended_value_keeps_its_distance_from_a_latching_cliff" '
import json, subprocess, sys
w = json.loads(open(sys.argv[1]).readline())
def latches(r):
    out = subprocess.run([sys.argv[2], "--batch", "--format", "json", "--rext", "%.17g" % r] + sys.argv[3:],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out.splitlines()[0])["outcome"] == "latched"
a, b = 0.0, 100.0
assert not latches(a) and latches(b)
while b - a > 1e-9 * b:
    m = 0.5 * (a + b)
    if latches(m): b = m
    else: a = m
assert abs(w["windows"][0][0] - b) < 1e-6 * b, (w["windows"], b)
assert abs(w["recommended_cliff"] - b) < 1e-6 * b, w
assert w["recommended"] >= 1.1 * b * (1 - 1e-8), (w["recommended"], b)  # (b: to 1e-9)
assert latches(w["recommended"])
' "$T/cam.json" "$D" $CAM
# with --case NAME the default search range of --for KEY starts from the
# case's value of KEY (the ground case's gravity, 9.81 m/s^2: 1/1000 of it up
# to the key's bound), not the nominal design's (0: the whole range)
"$D" --batch configs/ground-vs-orbit.cfg --case ground --solve deploy_time=100s --for environment.gravity \
     >/dev/null 2>"$T/cg.err"; rc=$?
check "a_case_s_own_value_of_the_searched_key_sets_the_default_range" sh -c \
    "[ $rc -eq 2 ] && grep -q 'over environment.gravity 0.00981 m/s^2 .. 100 m/s^2' '$T/cg.err'"
# a lock-up quantity on a rigid latch has no value at any R_ext: the solve
# says why and what to set (it said "the panel does not latch anywhere")
for q in "latch_torque=10 N m" "gear_torque=1 N m" "latch_rebound=1 deg"; do
    "$D" --batch configs/default.cfg --solve "$q" >/dev/null 2>"$T/rigid.err"; rc=$?
    check "solving_${q%%=*}_on_a_rigid_latch_says_the_latch_is_rigid" sh -c \
        "[ $rc -eq 2 ] && grep -q 'latch is rigid (latch.stiffness = 0): set latch.stiffness' '$T/rigid.err' &&
         ! grep -q 'does not latch' '$T/rigid.err'"
done
run_queue
exit 0

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_latch: the lock-up through the program (latch.* keys, issue 18):
# the new fields in every format, null with a rigid latch; requirements and
# their margins; the gearhead rating's warning; the worst case's lock-up
# goals; the impact figure; bad input.  Prints "ok N - name" / "not ok N -
# name" per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
pycheck() { name=$1; shift; if python3 -c "$@" 2>"$T/pyerr"; then ok "$name"; else no "$name" "$(cat "$T/pyerr")"; fi; }
K='latch.stiffness=1e4 N m/rad'
DM='latch.damping=1 N m s/rad'

"$D" --batch --format json >"$T/rigid" 2>&1
"$D" --batch --format json --set "$K" --set "$DM" >"$T/soft" 2>&1
pycheck "a_rigid_latch_reports_the_lock_up_fields_as_null" '
import json, sys
r = json.loads(open(sys.argv[1]).readline())
for k in ["latch_peak_torque_nm", "gear_peak_torque_nm", "latch_rebound_deg", "latch_impacts", "latch_settle_time_s"]:
    assert k in r and r[k] is None, (k, r.get(k))
assert r["energy_latch_damping_j"] == 0 and r["energy_latch_elastic_j"] == 0 and r["energy_latch_cam_j"] == 0
assert r["final_angle_deg"] == 90 and r["outcome"] == "latched"
' "$T/rigid"
pycheck "a_compliant_latch_runs_on_through_the_impacts_until_it_settles" '
import json, sys
a = json.loads(open(sys.argv[1]).readline()); b = json.loads(open(sys.argv[2]).readline())
assert b["outcome"] == "latched" and b["latch_impacts"] >= 1
# the same approach: the first contact is the rigid run latch (to the solver tolerance)
assert abs(b["deploy_time_s"] - a["deploy_time_s"]) <= 1e-7 * a["deploy_time_s"], (a["deploy_time_s"], b["deploy_time_s"])
assert abs(b["latch_kinetic_energy_j"] - a["latch_kinetic_energy_j"]) <= 1e-6 * a["latch_kinetic_energy_j"]
assert b["latch_settle_time_s"] > b["deploy_time_s"] and b["final_time_s"] == b["latch_settle_time_s"]
# settled within 0.01 deg of the stop (k_s / k puts the rest 1e-3 deg past it)
assert abs(b["final_angle_deg"] - 90) < 0.01 + 2e-3
# no more than an undamped impact of this energy could give: 2 (T_s + sqrt(T_s^2 + 2 k E))
# (the law at most doubles the elastic torque), and more than the rigid-body floor sqrt(2 k E) / 2
E, Ts, k = b["latch_kinetic_energy_j"], 0.15 * 3.141592653589793 / 2, 1e4
assert (2 * k * E) ** 0.5 / 2 < b["latch_peak_torque_nm"] < 2 * (Ts + (Ts * Ts + 2 * k * E) ** 0.5)
assert 0 < b["gear_peak_torque_nm"] < b["latch_peak_torque_nm"]
assert b["energy_latch_damping_j"] > 0
' "$T/rigid" "$T/soft"

"$D" --batch --format csv --set "$K" --set "$DM" >"$T/csv" 2>&1
pycheck "csv_carries_the_lock_up_after_every_older_column_with_the_json_values" '
import csv, json, sys
rows = list(csv.reader(open(sys.argv[1])))
h, v = rows[0], rows[1]
new = ["latch_peak_torque_nm", "gear_peak_torque_nm", "latch_rebound_deg", "latch_impacts", "latch_settle_time_s",
       "energy_latch_elastic_j", "energy_latch_damping_j", "energy_latch_cam_j"]
ground = ["energy_air_drag_j", "energy_gravity_j", "energy_offload_rig_j", "energy_harness_j"]
assert h[-12:-4] == new and h[-4:] == ground, h[-12:]  # the ground test ledger after the lock-up
assert h[4] == "deploy_time_s"  # docs/paper-reproduction.md reads column 5
j = json.loads(open(sys.argv[2]).readline())
for k in new:
    x = float(v[h.index(k)])
    assert abs(x - j[k]) <= 1e-9 * abs(j[k]) + 1e-300, (k, x, j[k])
' "$T/csv" "$T/soft"
"$D" --batch --format csv >"$T/csv0" 2>&1
check "csv_cells_of_a_rigid_latch_are_empty" sh -c "tail -1 '$T/csv0' | grep -q ',,,,,0,0,0,0,0,0,0\$'"

"$D" --batch --set "$K" --set "$DM" >"$T/txt" 2>&1
"$D" --batch >"$T/txt0" 2>&1
check "text_table_shows_latch_and_gear_torque" sh -c "grep -q 'latch T' '$T/txt' && grep -q 'gear T' '$T/txt' \
    && grep '^ *50 ' '$T/txt' | grep -Eq '[0-9.]+ +[0-9.]+\$' && grep '^ *50 ' '$T/txt0' | grep -q ' -  *- *\$'"

# -- requirements --------------------------------------------------------------
"$D" --batch --format json --set "$K" --set "$DM" --set 'requirements.latch_torque_max=30 N m' \
    --set 'requirements.latch_energy_min=200 mJ' --set 'requirements.gear_torque_max=10 N m' \
    --set 'requirements.latch_rebound_max=1 deg' --set 'requirements.latch_speed_min=10 deg/s' >"$T/req" 2>&1
pycheck "lock_up_requirements_are_judged_with_signed_margins" '
import json, sys
r = json.loads(open(sys.argv[1]).readline())
q = {x["name"]: x for x in r["requirements"]}
t = q["latch_torque_max"]
assert abs(t["value"] - r["latch_peak_torque_nm"]) <= 1e-9 * t["value"] and t["limit"] == 30
assert abs(t["margin"] - (30 - t["value"])) < 1e-9 and t["pass"] is False  # about 55 N m
e = q["latch_energy_min"]
assert abs(e["limit"] - 0.2) < 1e-12 and abs(e["margin"] - (e["value"] - 0.2)) < 1e-9 and e["pass"] is False
g = q["gear_torque_max"]
assert g["pass"] is True and abs(g["value"] - r["gear_peak_torque_nm"]) <= 1e-9 * g["value"]
b = q["latch_rebound_max"]
assert abs(b["limit"] - 3.141592653589793 / 180) < 1e-10 and b["pass"] is True
s = q["latch_speed_min"]
assert s["pass"] is True and s["margin"] > 0
' "$T/req"
"$D" --batch --format json --set 'requirements.latch_torque_max=30 N m' >"$T/req0" 2>&1
pycheck "a_lock_up_requirement_on_a_rigid_latch_has_no_value_and_fails" '
import json, sys
r = json.loads(open(sys.argv[1]).readline())
q = r["requirements"][0]
assert q["name"] == "latch_torque_max" and q["value"] is None and q["pass"] is False
' "$T/req0"

# -- the gearhead's rating ---------------------------------------------------------
"$D" --batch --set "$K" --set "$DM" --set 'gearbox.peak_torque=1 N m' >"$T/warn" 2>&1
check "exceeding_the_gearheads_peak_rating_is_a_warning" \
    sh -c "grep -q 'warning: .*gearhead reaches .* above its peak rating gearbox.peak_torque = 1 N m' '$T/warn'"
"$D" --batch --set "$K" --set "$DM" --set 'gearbox.rated_torque=100 N m' >"$T/nowarn" 2>&1
check "a_rating_above_the_peak_is_no_warning" sh -c "! grep -q 'gearhead reaches' '$T/nowarn'"

# -- worst case ------------------------------------------------------------------
cat >"$T/tol.cfg" <<EOF
@include "$(pwd)/configs/default.cfg"
latch = { stiffness = "1e4 N m/rad"; damping = "1 N m s/rad"; };
tolerances = { spring = { stiffness = "10 %"; }; panel = { inertia = "5 %"; }; };
EOF
"$D" --batch "$T/tol.cfg" --worst-case --format json >"$T/wc" 2>"$T/wcerr"
pycheck "worst_case_finds_the_lock_up_corners" '
import json, sys
rows = {r["worst_case"]: r for r in map(json.loads, open(sys.argv[1]))}
for g in ["highest_latch_torque", "highest_gear_torque", "lowest_latch_energy"]:
    assert g in rows, (g, list(rows))
lt = rows["highest_latch_torque"]["latch_peak_torque_nm"]
assert all(r["latch_peak_torque_nm"] <= lt for r in rows.values())
assert all(r["gear_peak_torque_nm"] <= rows["highest_gear_torque"]["gear_peak_torque_nm"] for r in rows.values())
le = rows["lowest_latch_energy"]["latch_kinetic_energy_j"]
assert all(r["latch_kinetic_energy_j"] >= le for r in rows.values())
# the stiffer spring and the heavier panel hit hardest (all 4 corners run)
v = rows["highest_latch_torque"]["values"]
assert v["spring.stiffness"] > 0.15 and v["panel.inertia"] > 0.18, v
' "$T/wc"

"$D" --batch "$T/tol.cfg" --monte-carlo 24 --threads 2 --format json --samples-out "$T/mc.csv" >"$T/mc" 2>"$T/mcerr"
"$D" --batch --summarize "$T/mc.csv" --format json >"$T/mcsum" 2>&1
"$D" --batch --monte-carlo 8 --format json --set 'tolerances.spring.stiffness=10 %' >"$T/mc0" 2>&1
pycheck "monte_carlo_summarises_the_lock_up_within_the_worst_corners" '
import json, sys
m = json.loads(open(sys.argv[1]).read())["monte_carlo"]
rows = {r["worst_case"]: r for r in map(json.loads, open(sys.argv[2]))}
lt, gt = m["latch_peak_torque_nm"], m["gear_peak_torque_nm"]
# inside the tolerance box: no sample beyond the worst corners (the peaks grow with k_s and J)
assert lt["max"] <= rows["highest_latch_torque"]["latch_peak_torque_nm"] * (1 + 1e-9), (lt, rows["highest_latch_torque"])
assert gt["max"] <= rows["highest_gear_torque"]["gear_peak_torque_nm"] * (1 + 1e-9)
assert m["latch_kinetic_energy_j"]["min"] >= rows["lowest_latch_energy"]["latch_kinetic_energy_j"] * (1 - 1e-9)
assert 0 < lt["min"] <= lt["median"] <= lt["max"]
s = json.loads(open(sys.argv[3]).read())["monte_carlo"]
assert s == m, "the sample file summarises to the same"
r = json.loads(open(sys.argv[4]).read())["monte_carlo"]
assert "latch_peak_torque_nm" not in r and "gear_peak_torque_nm" not in r  # rigid: as before
' "$T/mc" "$T/wc" "$T/mcsum" "$T/mc0"

# -- the impact figure -------------------------------------------------------------
"$D" --batch --set "$K" --set "$DM" --set 'latch.free_play=0.2 deg' --plot "$T/imp.svg" >/dev/null 2>&1
"$D" --batch --plot "$T/rigid.svg" >/dev/null 2>&1
pycheck "plot_adds_the_impact_about_the_stop_and_its_contact_torque" '
import re, sys
s = open(sys.argv[1]).read(); r = open(sys.argv[2]).read()
assert len(re.findall("<g class=\"panel\"", s)) == 4 and len(re.findall("<g class=\"panel\"", r)) == 2
assert "time after the first contact [ms]" in s and "contact torque [N m]" in s
assert "pawl (free play 0.2 deg)" in s and "stop (latch 90 deg)" in s
' "$T/imp.svg" "$T/rigid.svg"

# -- bad input ---------------------------------------------------------------------
printf 'latch = {\n  stiffness = "-1 N m/rad";\n};\n' >"$T/bad.cfg"
"$D" --batch "$T/bad.cfg" >"$T/out" 2>"$T/err"; rc=$?
check "a_negative_stiffness_is_exit_2_naming_file_line_and_key" \
    sh -c "[ $rc -eq 2 ] && grep -q 'bad.cfg:2' '$T/err' && grep -q 'latch.stiffness' '$T/err'"
"$D" --batch --set "$K" --export "$T/exp.cfg" >/dev/null 2>&1
check "export_writes_the_latch_group" sh -c "grep -q 'stiffness = \"10000 N m/rad\"' '$T/exp.cfg' || grep -A3 '^latch' '$T/exp.cfg' | grep -q stiffness"

# --solve next to the latching cliff of a compliant latch with a cam
# (impacts, rebounds, sticks change near it): the cliff is found by the
# test's own bisection on "latches" over R_ext, and a latch speed just
# above 0 is reached there (it was "not reachable": the refinement's budget
# went to the other changes).  --design-window shares the scan and its
# cliff bisection (src/study_search.c, study_search_scan_cliffs); a 1e3
# N m/rad latch keeps the runs short
LC="--set latch.stiffness=1e3N*m/rad --set latch.damping=1N*m*s/rad --set latch.free_play=0.2deg --set latch.engage_torque=0.26N*m --set latch.engage_travel=5deg"
"$D" --batch $LC --solve latch_speed=0.001deg/s --format json >"$T/cliff.json" 2>"$T/cliff.err"
if python3 - "$D" "$T/cliff.json" "$LC" <<'PY' 2>"$T/pyerr"
import json, subprocess, sys
D, LC = sys.argv[1], sys.argv[3].split()
def run(r):
    o = json.loads(subprocess.run([D, "--batch"] + LC + ["--rext", "%.17g" % r, "--format", "json"],
                                  capture_output=True, text=True).stdout.splitlines()[0])
    return o
a, b = 11.9, 12.1
assert not run(a)["deployed"] and run(b)["deployed"], "the cliff is not in [11.9, 12.1] ohm"
while b - a > 1e-9 * b:
    m = 0.5 * (a + b)
    if run(m)["deployed"]: b = m
    else: a = m
rows = [json.loads(l) for l in open(sys.argv[2]) if l.startswith('{"r_ext')]
assert rows, "no root: " + open(sys.argv[2]).read()[:300]
x = rows[0]["solved"]["value"]
assert abs(run(x)["latch_speed_deg_s"] - 0.001) <= 1e-4, run(x)["latch_speed_deg_s"]
assert b <= x <= b * (1 + 1e-3), (x, b)
PY
then ok "solve_next_to_a_compliant_latchs_cliff_agrees_with_a_bisection"
else no "solve_next_to_a_compliant_latchs_cliff_agrees_with_a_bisection" "$(cat "$T/pyerr" "$T/cliff.err" | head -20)"
fi
# a compliant latch the panel never reaches (it rests first: a harness torque
# above the spring's at the latch) has no peak torque, rebound, impacts or
# settle time: null in JSON, empty in CSV, not 0 (issue 26, item 8)
NR="--set latch.stiffness=1e5 --set panel.harness_torque=0.3N*m"
"$D" --batch $NR --format json 2>/dev/null | head -n 1 >"$T/nr.json"
"$D" --batch $NR --format csv 2>/dev/null >"$T/nr.csv"
pycheck "a_compliant_latch_never_reached_reports_null_not_0" '
import csv, json, sys
r = json.loads(open(sys.argv[1]).readline())
assert r["outcome"] == "rests", r["outcome"]
for k in ("latch_peak_torque_nm", "latch_rebound_deg", "latch_impacts", "latch_settle_time_s"):
    assert r[k] is None, (k, r[k])
assert r["gear_peak_torque_nm"] > 0, r["gear_peak_torque_nm"]  # the gear turns all the same
c = next(csv.DictReader(open(sys.argv[2])))
assert c["latch_peak_torque_nm"] == "" and c["latch_impacts"] == "" and c["latch_rebound_deg"] == "", c
' "$T/nr.json" "$T/nr.csv"
# the audit's design (issue 26, item 7): gravity of 42.4 N m pressing a 1e5 N m/rad
# stop, no Coulomb friction.  The settle rule without gravity never met its
# band and ran to max_time (600 s, reversals by the thousand at the rounding
# level); it settles within seconds, within 0.01 deg of the rest where the
# spring, gravity and the stop balance (bisected here: m 2 kg, r 0.3 m)
AU="--set environment.gravity=100 --set environment.hinge_tilt=45deg --set panel.cg_distance=0.3
 --set environment.down_angle=120deg --set latch.stiffness=1e5 --set latch.damping=0.1 --set latch.free_play=2deg"
for m in "reduced dp45" "reduced rodas4" "full rodas4"; do
    set -- $m
    timeout 60 "$D" --batch $AU --model "$1" --solver "$2" --format json 2>/dev/null | head -n 1 >"$T/au-$1-$2.json"
done
pycheck "the_audits_gravity_design_settles_within_seconds_at_its_rest" '
import json, math, sys
m, g, r, tilt, d, ks, k = 2.0, 100.0, 0.3, math.radians(45), math.radians(120), 0.15, 1e5
G = m * g * r * math.sin(tilt)
f = lambda th: ks * (math.pi - th) - G * math.sin(th - d) - k * max(th - math.pi / 2, 0.0)
a, b = math.pi / 2 - 0.1, math.pi / 2 + 0.1
for _ in range(200):
    c = 0.5 * (a + b)
    if f(c) > 0: a = c
    else: b = c
rest = math.degrees(a)
for p in sys.argv[1:]:
    j = json.loads(open(p).readline())
    assert j["outcome"] == "latched", (p, j["outcome"])
    t = j["latch_settle_time_s"]
    assert t is not None and 0 < t < 10 and j["final_time_s"] == t, (p, t)
    assert abs(j["final_angle_deg"] - rest) < 0.01, (p, j["final_angle_deg"], rest)
    assert j["reversals"] < 1000 and j["steps"] < 100000, (p, j["reversals"], j["steps"])
' "$T/au-reduced-dp45.json" "$T/au-reduced-rodas4.json" "$T/au-full-rodas4.json"
# Issue 26, item 8: the energy ledger's closure with a compliant latch, as
# docs/lock-up.md states it, over a corpus generated here: k 1e3 .. 1e7
# N m/rad (5, log), d 0, 0.1, 1, 10 N m s/rad, free play 0, 0.5, 3 deg,
# R_ext 10 and 50 ohm (120 designs a solver and model), k_e = k_t so that
# it can close.  The truth is the ledger's own sum: |energy_imbalance| of
# the spring energy, at the default tolerances (rtol 1e-8, atol 1e-10).
cat >"$T/ledger.py" <<'PY'
import json, subprocess, sys
D = sys.argv[1]
BOUND = {("exact", "full"): 1e-11, ("exact", "reduced"): 1e-11, ("rodas4", "full"): 1.5e-7,
         ("rodas4", "reduced"): 1.5e-7, ("dp45", "reduced"): 4e-7}
bad = []
for (solver, model), bound in BOUND.items():
    rows = []
    for fp in ("0deg", "0.5deg", "3deg"):
        p = subprocess.run([D, "--batch", "--set", "motor.back_emf_constant=0.016 V s/rad", "--solver", solver,
                            "--model", model, "--sweep", "latch.stiffness=1e3:1e7*5N*m/rad",
                            "--sweep", "latch.damping=0,0.1,1,10N*m*s/rad", "--rext", "10,50",
                            "--set", "latch.free_play=" + fp, "--format", "json"], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        rows += [json.loads(l) for l in p.stdout.splitlines() if l.startswith('{"r_ext')]
    assert len(rows) == 120, (solver, model, len(rows))
    assert all(r["outcome"] == "latched" and r["latch_impacts"] >= 1 for r in rows), (solver, model)
    worst = max(rows, key=lambda r: abs(r["energy_imbalance"]))
    if not abs(worst["energy_imbalance"]) <= bound:
        bad.append("%s/%s: %.3g > %.3g at %s" % (solver, model, worst["energy_imbalance"], bound, worst["sweep"]))
assert not bad, "; ".join(bad)
PY
if python3 "$T/ledger.py" "$D" 2>"$T/pyerr"; then ok "the_ledger_closes_within_the_stated_bound_per_solver_over_a_corpus"
else no "the_ledger_closes_within_the_stated_bound_per_solver_over_a_corpus" "$(cat "$T/pyerr")"; fi

exit 0

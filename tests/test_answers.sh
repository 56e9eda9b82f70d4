#!/bin/sh
# SPDX-License-Identifier: MIT
# test_answers: the design answers from the command line: margins on every
# run, --calibrate with --measured / --measured-trajectory (JSON shape,
# export round trip, unreachable data), --plot (the SVG parses as XML and
# its curves span the data) and --report (every section).  Prints
# "ok N - name" or "not ok N - name" per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
py() { python3 -c "$@"; }

# -- margins -------------------------------------------------------------------
"$D" --batch --rext 0,50 --format json --set panel.hinge_friction_torque="0.02 N m" >"$T/m.json" 2>"$T/err"
check "every_json_run_carries_both_margins_with_edition_and_factors" py '
import json, sys, math
for l in open(sys.argv[1]):
    m = json.loads(l)["margins"]
    e, n = m["ecss_e_st_33_01c"], m["nasa_std_5017b"]
    assert e["factors"] == n["factors"] == "theoretical"
    assert "6 March 2009" in e["standard"] and "NASA-STD-5017B" in n["standard"]
    # k_s (th_pre - th_latch) / (3 T_f) - 1 and 0.8 of that over 2 x 3 T_f
    s = 0.15 * math.pi / 2
    assert abs(n["min"] - (s / 0.06 - 1)) < 1e-8, n
    assert abs(e["min"] - (0.8 * s / 0.12 - 1)) < 1e-8, e
    assert abs(n["angle_deg"] - 90) < 1e-9
' "$T/m.json"
"$D" --batch --format csv --set panel.harness_torque="0.01 N m" --set margins.factors=measured >"$T/m.csv" 2>"$T/err"
check "csv_has_margin_columns" py '
import csv, sys, math
r = list(csv.DictReader(open(sys.argv[1])))[0]
assert r["margin_factors"] == "measured"
assert abs(float(r["margin_nasa_min"]) - (0.15 * math.pi / 2 / (2.5 * 0.01) - 1)) < 1e-8
' "$T/m.csv"

# -- calibration ---------------------------------------------------------------
"$D" --calibrate gearbox.backdrive_efficiency --measured 'r_ext=50ohm,deploy_time=10s' --format json \
     --export "$T/cal.cfg" >"$T/c.json" 2>"$T/err"; rc=$?
check "calibration_exits_zero" [ $rc -eq 0 ]
check "calibration_json_is_one_object_then_the_runs" py '
import json, sys
lines = open(sys.argv[1]).read().splitlines()
c = json.loads(lines[0])
assert set(["calibrated", "uncertainty", "residuals", "identifiable"]) <= set(c), c
eta = c["calibrated"]["gearbox.backdrive_efficiency"]
assert 0 < eta < 0.6
assert c["identifiable"] is True
assert abs(c["residuals"][0]["measured"] - 10) < 1e-12 and abs(c["residuals"][0]["residual"]) < 1e-6
runs = [json.loads(l) for l in lines[1:]]
assert len(runs) == 1 and abs(runs[0]["deploy_time_s"] - 10) < 1e-5, runs
' "$T/c.json"
"$D" --batch "$T/cal.cfg" --format json >"$T/r.json" 2>"$T/err"
check "exported_calibrated_design_deploys_in_the_measured_time" py '
import json, sys
r = json.loads(open(sys.argv[1]).readline())
assert abs(r["deploy_time_s"] - 10) < 1e-5, r["deploy_time_s"]
' "$T/r.json"
"$D" --calibrate gearbox.backdrive_efficiency --measured 'r_ext=50ohm,deploy_time=0.5s' >"$T/out" 2>"$T/err"; rc=$?
check "unreachable_time_exits_2" [ $rc -eq 2 ]
check "unreachable_time_message_names_measurement_and_key" sh -c \
    "grep -q 'cannot be reached' '$T/err' && grep -q 'backdrive_efficiency' '$T/err' && grep -q -- '--measured #1' '$T/err'"
"$D" --calibrate gearbox.backdrive_efficencY --measured 'deploy_time=3s' >"$T/out" 2>"$T/err"; rc=$?
check "unknown_calibration_key_suggests_the_close_one" sh -c "[ $rc -eq 2 ] && grep -q 'did you mean gearbox.backdrive_efficiency' '$T/err'"
"$D" --batch --measured 'deploy_time=3s' >"$T/out" 2>"$T/err"; rc=$?
check "measured_without_calibrate_is_a_usage_error" [ $rc -eq 2 ]
# a trajectory the program wrote itself, at a known back-drive efficiency
"$D" --batch --set gearbox.backdrive_efficiency=0.3 --rext 20 --trajectory "$T/traj.csv" \
     --trajectory-dt 0.05 >/dev/null 2>"$T/err"
"$D" --calibrate gearbox.backdrive_efficiency --measured-trajectory "$T/traj.csv" --format json \
     >"$T/t.json" 2>"$T/err"; rc=$?
check "trajectory_calibration_recovers_the_efficiency" py '
import json, sys
c = json.loads(open(sys.argv[1]).readline())
eta = c["calibrated"]["gearbox.backdrive_efficiency"]
assert abs(eta / 0.3 - 1) < 1e-6, eta
assert c["uncertainty"]["gearbox.backdrive_efficiency"] is not None
assert all(r["quantity"] == "theta" and r["r_ext_ohm"] == 20 for r in c["residuals"])
' "$T/t.json"
printf 't_s,theta_deg\n0,0\n1,x\n' >"$T/bad.csv"
"$D" --calibrate gearbox.backdrive_efficiency --measured-trajectory "$T/bad.csv" >"$T/out" 2>"$T/err"; rc=$?
check "bad_trajectory_names_file_line_and_column" sh -c "[ $rc -eq 2 ] && grep -q 'bad.csv:3: theta_deg' '$T/err'"

# -- plot and report -------------------------------------------------------------
mkdir -p "$T/rep"
"$D" --batch --rext 0,20,50 --format json --set panel.hinge_friction_torque="0.02 N m" \
     --set requirements.deploy_time_max=10s --set requirements.latch_speed_max="20 deg/s" \
     --plot "$T/fam.svg" --report "$T/rep/review.md" >"$T/p.json" 2>"$T/err"; rc=$?
check "plot_and_report_exit_zero" [ $rc -eq 0 ]
# the curves' pixel extents against the data: t from 0 to the deploy time,
# theta from the start (0) to the latch (90 deg), mapped by the panel's own
# data range and pixel rectangle; within a pixel
check "svg_parses_and_its_curves_span_the_data_within_a_pixel" py '
import json, sys
import xml.etree.ElementTree as ET
ns = "{http://www.w3.org/2000/svg}"
runs = [json.loads(l) for l in open(sys.argv[2])]
root = ET.parse(sys.argv[1]).getroot()
assert root.tag == ns + "svg"
panels = root.findall(ns + "g[@class=\"panel\"]")
assert len(panels) == 2, len(panels)
th = panels[0]
a = {k: float(th.get("data-" + k)) for k in ("x-min", "x-max", "y-min", "y-max", "px-left", "px-top", "px-width", "px-height")}
X = lambda x: a["px-left"] + (x - a["x-min"]) / (a["x-max"] - a["x-min"]) * a["px-width"]
Y = lambda y: a["px-top"] + a["px-height"] - (y - a["y-min"]) / (a["y-max"] - a["y-min"]) * a["px-height"]
lines = th.findall(ns + "polyline")
assert len(lines) == len(runs) == 3
for pl, r in zip(lines, runs):
    pts = [tuple(map(float, p.split(","))) for p in pl.get("points").split()]
    xs = [p[0] for p in pts]; ys = [p[1] for p in pts]
    assert abs(min(xs) - X(0)) <= 1 and abs(max(xs) - X(r["deploy_time_s"])) <= 1, (min(xs), max(xs), r["deploy_time_s"])
    assert abs(max(ys) - Y(0)) <= 1 and abs(min(ys) - Y(90)) <= 1, (min(ys), max(ys))
text = " ".join(t.text or "" for t in root.iter(ns + "text"))
for want in ("R_ext = 0 ohm", "R_ext = 50 ohm", "time t [s]", "angle theta [deg]", "speed omega [deg/s]",
             "latch 90 deg", "deploy_time_max 10 s", "latch_speed_max 20 deg/s"):
    assert want in text, want
' "$T/fam.svg" "$T/p.json"
check "report_has_every_section_and_its_figures" py '
import sys, os
import xml.etree.ElementTree as ET
md = open(sys.argv[1]).read()
for s in ("# Design report", "## Design", "## Results for the family", "## Requirements",
          "## Motorisation margins", "## Cases, worst case and Monte Carlo", "## Warnings", "## Notes",
          "## Plots", "ECSS-E-ST-33-01C (6 March 2009)", "NASA-STD-5017B (6 December 2022)",
          "theoretical", "deploy_time_max", "**FAIL**", "typed (--set)", "datasheet:",
          "default: follows gearbox.efficiency", "](review-deployment.svg)", "](review-margins.svg)"):
    assert s in md, s
d = os.path.dirname(sys.argv[1])
for f in ("review-deployment.svg", "review-margins.svg"):
    ET.parse(os.path.join(d, f))
' "$T/rep/review.md"
check "a_design_without_cases_or_tolerances_says_so_in_one_sentence" py '
import sys
md = open(sys.argv[1]).read()
sec = md.split("## Cases, worst case and Monte Carlo\n\n", 1)[1].split("\n## ", 1)[0]
assert sec.strip().startswith("The design has no named cases") and sec.count(".") == 1, sec
assert "version" not in sec and "###" not in sec, sec
' "$T/rep/review.md"
# a design with cases and tolerances: each subsection, a row per case, a row
# per worst case naming its case, and the same Monte Carlo numbers as
# --monte-carlo 2000 --seed 1 prints (batch_tol.c, read back from its JSON);
# deploy_time_max 1.6 s fails the cold case (1.71 s) only
CT="--set requirements.deploy_time_max=1.6s"
"$D" --batch configs/cases-example.cfg $CT --report "$T/cases.md" >/dev/null 2>"$T/err"; rc=$?
"$D" --batch configs/cases-example.cfg $CT --monte-carlo 2000 --seed 1 --format json >"$T/mc.json" 2>>"$T/err"
"$D" --batch configs/cases-example.cfg $CT --worst-case --format json >"$T/wc.json" 2>>"$T/err"
"$D" --batch configs/cases-example.cfg $CT --cases --format json >"$T/cs.json" 2>>"$T/err"
check "a_design_with_cases_and_tolerances_reports_cases_worst_case_and_monte_carlo" py '
import sys, json
md = open(sys.argv[1]).read()
sec = md.split("## Cases, worst case and Monte Carlo\n\n", 1)[1].split("\n## ", 1)[0]
part = {}
for chunk in sec.split("### ")[1:]:
    title, body = chunk.split("\n", 1)
    part[title] = [l for l in body.splitlines() if l.startswith("| ") and not l.startswith("|---")]
assert list(part) == ["Cases", "Worst case", "Monte Carlo"], list(part)
rows = lambda t: {l.split("|")[1].strip(): [c.strip() for c in l.split("|")[2:-1]] for l in part[t][1:]}
cases = rows("Cases")
want = {}
for l in open(sys.argv[4]):
    r = json.loads(l)
    want[r["case"]] = r
assert set(cases) == {"nominal", "cold", "hot"} == set(want), (cases, want)
for name, r in want.items():
    c = cases[name]
    assert c[0] == r["outcome"], (name, c, r["outcome"])
    assert abs(float(c[1]) - r["deploy_time_s"]) <= 1e-3 * r["deploy_time_s"], (name, c)
    assert abs(float(c[2]) - r["latch_speed_deg_s"]) <= 1e-3 * r["latch_speed_deg_s"], (name, c)
    assert [x for x in c[5:]] == ["pass" if q["pass"] else "**FAIL**" for q in r["requirements"]], (name, c)
assert cases["cold"][5] == "**FAIL**" and cases["nominal"][5] == "pass", cases
worst = rows("Worst case")
wc = [json.loads(l) for l in open(sys.argv[3])]
assert set(worst) == {r["worst_case"] for r in wc}, (worst, wc)
for r in wc:
    assert worst[r["worst_case"]][0] == r["case"], (r["worst_case"], worst[r["worst_case"]], r["case"])
mc = json.loads(open(sys.argv[2]).readline())["monte_carlo"]
assert "2000 samples" in sec and "seed 1" in sec and "yield" in sec and "Deployed:" in sec
stats = rows("Monte Carlo")
dt = stats["deploy time [s]"]
ref = mc["deploy_time_s"]
for k, v in zip(("min", "p01", "median", "mean", "p99", "max"), dt):
    assert abs(float(v) - ref[k]) <= 1e-4 * abs(ref[k]), (k, v, ref[k])
' "$T/cases.md" "$T/mc.json" "$T/wc.json" "$T/cs.json"
[ $rc -eq 0 ] || no "cases_report_exit_zero" "$(cat "$T/err")"
"$D" --batch --report "$T/rep/review.md" >/dev/null 2>"$T/err"; rc=$?
check "report_does_not_overwrite_without_force" sh -c "[ $rc -eq 2 ] && grep -q 'force' '$T/err'"
rm -f "$T/rep/review-deployment.svg"
"$D" --batch --report "$T/rep/review.md" >/dev/null 2>"$T/err"
check "a_refused_report_leaves_no_figure_half_written" sh -c "[ ! -e '$T/rep/review-deployment.svg' ] && ! ls '$T/rep' | grep -q tmp"
"$D" --calibrate gearbox.backdrive_efficiency --measured 'r_ext=50ohm,deploy_time=10s' \
     --rext 0,50 --report "$T/cal.md" >/dev/null 2>"$T/err"; rc=$?
check "a_calibrated_design_report_names_the_calibrated_value" sh -c \
    "[ $rc -eq 0 ] && grep -q 'calibrated to test data' '$T/cal.md' && grep -q '^## Calibration to test data' '$T/cal.md' && grep -q 'deploy_time at R_ext 50 ohm: measured 10 s' '$T/cal.md'"
# --plot, --report and --calibrate run the design's own family: with --solve,
# --design-window or --sweep they would show the unsolved design, so refused
"$D" --batch --solve deploy_time=8s --report "$T/solved.md" >/dev/null 2>"$T/err"; rc=$?
check "report_with_solve_is_refused_not_written_for_the_unsolved_design" sh -c \
    "[ $rc -eq 2 ] && grep -q -- '--report' '$T/err' && [ ! -e '$T/solved.md' ]"
"$D" --batch --sweep spring.stiffness=0.05,0.1N*m/rad --plot "$T/swept.svg" >/dev/null 2>"$T/err"; rc=$?
check "plot_with_sweep_is_refused" sh -c "[ $rc -eq 2 ] && [ ! -e '$T/swept.svg' ]"
"$D" --calibrate gearbox.backdrive_efficiency --measured 'r_ext=50ohm,deploy_time=10s' \
     --design-window >/dev/null 2>"$T/err"; rc=$?
check "calibrate_with_design_window_is_refused" sh -c "[ $rc -eq 2 ] && grep -q -- '--calibrate' '$T/err'"
# the fit's runs follow "auto" as every other run does: a full model the
# solver cannot finish (a step limit the reduced model fits in) falls back
"$D" --calibrate gearbox.backdrive_efficiency --measured 'r_ext=50ohm,deploy_time=10s' \
     --set simulation.max_steps=300 --format json >"$T/fb.json" 2>"$T/err"; rc=$?
check "calibration_under_auto_falls_back_to_the_reduced_model_like_every_run" py '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert abs(rows[0]["residuals"][0]["model"] - 10) < 1e-6, rows[0]
assert rows[1]["outcome"] == "latched", rows[1]
' "$T/fb.json"
# the calibrated design's runs are judged against its requirements, as batch
# rows are: a 20 s limit on the 10 s measured deployment leaves 10 s
"$D" --calibrate gearbox.backdrive_efficiency --measured 'r_ext=50ohm,deploy_time=10s' \
     --set requirements.deploy_time_max=20s --format json >"$T/cr.json" 2>"$T/err"
check "calibrated_runs_carry_the_designs_requirements" py '
import json, sys
q = [json.loads(l) for l in open(sys.argv[1])][1]["requirements"][0]
assert q["name"] == "deploy_time_max" and q["pass"] is True, q
assert abs(q["margin"] - (20 - 10)) < 1e-6 and abs(q["margin_rel"] - 0.5) < 1e-6, q
' "$T/cr.json"

# --calibrate --format csv is one table: every row as wide as the header, the
# fit on each (its value the JSON's) (issue 33, item 2)
CAL="--calibrate gearbox.backdrive_efficiency --measured deploy_time=2s --measured r_ext=20ohm,deploy_time=3s"
"$D" --batch $CAL --format csv >"$T/cal.csv" 2>/dev/null
"$D" --batch $CAL --format json 2>/dev/null | head -n 1 >"$T/cal.json"
if python3 - "$T/cal.csv" "$T/cal.json" <<'PY'
import csv, json, sys
rows = list(csv.reader(open(sys.argv[1])))
assert len(rows) == 3 and all(len(r) == len(rows[0]) for r in rows), [len(r) for r in rows]
d = [dict(zip(rows[0], r)) for r in rows[1:]]
fit = json.loads(open(sys.argv[2]).readline())
v = fit["calibrated"]["gearbox.backdrive_efficiency"]
assert all(abs(float(r["gearbox.backdrive_efficiency"]) - v) <= 1e-9 * v for r in d), (d, v)  # (JSON: 10 digits)
assert sorted(float(r["r_ext_ohm"]) for r in d) == [20, 50] and all(r["identifiable"] == "true" for r in d)
PY
then ok "calibrate_csv_is_one_table_with_the_fit_on_every_row"
else no "calibrate_csv_is_one_table_with_the_fit_on_every_row"; fi
# the reference lines' labels sit where no curve passes (issue 33, item 6):
# each label's box (its text at 7.2 px a character, 12 px tall, from the SVG)
# meets no segment of its panel's polylines, in --plot and the report's figure
mkdir -p "$T/lab"
(cd "$T/lab" && "$D" --batch --rext 0,10,20,30,50 --set requirements.latch_speed_max=80deg/s \
     --set requirements.deploy_time_max=10s --plot p.svg --report r.md >/dev/null 2>&1 &&
 "$D" --batch --rext 0,10,20,30,50 --set requirements.latch_speed_max=30deg/s \
     --set requirements.deploy_time_max=2s --plot q.svg >/dev/null 2>&1)
if python3 - "$T/lab/p.svg" "$T/lab/r-deployment.svg" "$T/lab/q.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
NS = "{http://www.w3.org/2000/svg}"
def seg_box(a, b, r):  # Liang-Barsky: does segment a-b meet box r?
    (ax, ay), (bx, by) = a, b
    t0, t1, dx, dy = 0.0, 1.0, bx - ax, by - ay
    for p, q in ((-dx, ax - r[0]), (dx, r[2] - ax), (-dy, ay - r[1]), (dy, r[3] - ay)):
        if p == 0:
            if q < 0: return False
            continue
        t = q / p
        if p < 0:
            if t > t1: return False
            t0 = max(t0, t)
        else:
            if t < t0: return False
            t1 = min(t1, t)
    return True
n = 0
for f in sys.argv[1:]:
    for g in ET.parse(f).getroot().iter(NS + "g"):
        if g.get("class") != "panel": continue
        segs = []
        for pl in g.iter(NS + "polyline"):
            pts = [tuple(map(float, p.split(","))) for p in pl.get("points").split()]
            segs += list(zip(pts, pts[1:]))
        for t in g.iter(NS + "text"):
            if t.get("class") != "ref-label": continue
            x, y, w = float(t.get("x")), float(t.get("y")), 7.2 * len(t.text)
            box = (x, y - 9.5, x + w, y + 2.5)
            bad = [s for s in segs if seg_box(s[0], s[1], box)]
            assert not bad, (f, t.text, box, bad[:2])
            n += 1
assert n >= 6, n
PY
then ok "reference_labels_sit_where_no_curve_passes"
else no "reference_labels_sit_where_no_curve_passes"; fi
exit 0

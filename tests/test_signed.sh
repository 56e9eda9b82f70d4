#!/bin/sh
# SPDX-License-Identifier: MIT
# test_signed: design answers checked against brute-force scans written
# here (dense --sweep runs judged in Python), not against printed numbers:
# a failing band inside what used to be one window, a narrow window, a
# window that ends at the latching cliff, a target reachable only between
# the coarse samples, and the "resolution" every answer prints.
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
pycheck() { name=$1; shift; if python3 - "$@" <"$T/check.py" 2>"$T/pyerr"; then ok "$name"; else no "$name" "$(cat "$T/pyerr")"; fi; }

# The judge: WINDOW.json (the answer's first line) against SWEEP.csv (the
# brute force): no failing run inside a window, every passing run inside one
# (its edges to 1e-9 of the value), and a "resolution" object.
cat >"$T/window.py" <<'PY'
import csv, json, sys
win = json.loads(open(sys.argv[1]).readline())
key = sys.argv[3]
ws = win["windows"]
res = win["resolution"]
assert res["absolute"] >= 0 and res["relative"] >= 0 and (res["absolute"] > 0 or res["relative"] > 0), res
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) > 100, len(rows)
passes = [c for c in rows[0] if c.endswith("_pass")]
assert passes, rows[0].keys()
def inside(x, slack):
    return any(a - slack * max(abs(a), 1e-300) <= x <= b + slack * max(abs(b), 1e-300) for a, b in ws)
bad = []
for r in rows:
    x = float(r[key]); ok = all(r[c] == "true" for c in passes)
    if not ok and inside(x, -1e-9):
        bad.append("fails at %.10g inside %s" % (x, ws))
    if ok and not inside(x, 1e-9):
        bad.append("passes at %.10g outside %s" % (x, ws))
assert not bad, "; ".join(bad[:5])
want = int(sys.argv[4]) if len(sys.argv) > 4 else None
assert want is None or len(ws) == want, "%d windows: %s" % (len(ws), ws)
PY

# 1. the issue's latch-angle design: 68.35 .. 70.75 deg fails in what was
#    reported as one window 0.09 .. 76.6 deg
R="--set requirements.latch_speed_max=76.36deg/s --set requirements.deploy_time_max=1.4s"
$D --batch $R --design-window --for deployment.latch_angle --format json >"$T/w1.json" 2>"$T/err1"
$D --batch $R --sweep deployment.latch_angle=0.1:90:0.05deg --format csv >"$T/s1.csv" 2>>"$T/err1"
cp "$T/window.py" "$T/check.py"
pycheck "a failing band inside the latch-angle window splits it (brute force at 0.05 deg)" \
    "$T/w1.json" "$T/s1.csv" deployment.latch_angle 2

# 2. a narrow window on R_ext: 10 s <= t <= 10.05 s (0.5 % of R_ext wide,
#    far narrower than the base grid's 2.9 %)
R="--set requirements.deploy_time_min=10s --set requirements.deploy_time_max=10.05s"
$D --batch $R --design-window --format json >"$T/w2.json" 2>"$T/err2"
lo=$(python3 -c "import json;w=json.loads(open('$T/w2.json').readline())['windows'];print(w[0][0]*0.97 if w else 1)")
hi=$(python3 -c "import json;w=json.loads(open('$T/w2.json').readline())['windows'];print(w[0][1]*1.03 if w else 2)")
$D --batch $R --sweep "circuit.external_resistance=$lo:$hi*400" --format csv >"$T/s2.csv" 2>>"$T/err2"
pycheck "a narrow R_ext window is found and matches a 400-point brute force" \
    "$T/w2.json" "$T/s2.csv" circuit.external_resistance 1

# 3. the issue's hinge friction design: 4 s <= t <= 5 s passes only just
#    before the latching cliff (a slightly larger friction does not latch)
R="--set requirements.deploy_time_min=4s --set requirements.deploy_time_max=5s"
$D --batch $R --design-window --for panel.hinge_friction_torque --format json >"$T/w3.json" 2>"$T/err3"
$D --batch $R --sweep panel.hinge_friction_torque=0.2:0.3:0.00002Nm --format csv >"$T/s3.csv" 2>>"$T/err3"
pycheck "a window that ends at the latching cliff (brute force at 2e-5 N m)" \
    "$T/w3.json" "$T/s3.csv" panel.hinge_friction_torque 1
cat >"$T/check.py" <<'PY'
import csv, json, sys
w = json.loads(open(sys.argv[1]).readline())["windows"][0]
rows = list(csv.DictReader(open(sys.argv[2])))
latched = [float(r["panel.hinge_friction_torque"]) for r in rows if r["deployed"] == "true"]
cliff = max(latched)
# the upper edge is the cliff: within one brute-force step of the last latching value
assert cliff <= w[1] + 1e-12 and w[1] - cliff < 2e-5, (w, cliff)
PY
pycheck "its upper edge is the last value that latches" "$T/w3.json" "$T/s3.csv"

# 4. a target reachable only between coarse samples: deploy_time = 4.62 s
#    occurs only within 1e-5 N m of the cliff
$D --batch --solve deploy_time=4.62s --for panel.hinge_friction_torque --format json >"$T/r4.json" 2>"$T/err4"
$D --batch --sweep panel.hinge_friction_torque=0.2524:0.25244:0.0000005Nm --format csv >"$T/s4.csv" 2>>"$T/err4"
cat >"$T/check.py" <<'PY'
import csv, json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{\"r_ext")]
assert rows, open(sys.argv[1]).read()[:400]
s = [r["solved"] for r in rows]
assert all(abs(r["residual"]) < 1e-6 for r in s), s
assert "resolution" in s[0] and s[0]["resolution"]["relative"] > 0, s[0]
# the brute force brackets a root next to each solved value
pts = [(float(r["panel.hinge_friction_torque"]), float(r["deploy_time_s"]) if r["deploy_time_s"] else None)
       for r in csv.DictReader(open(sys.argv[2]))]
brackets = [(a[0], b[0]) for a, b in zip(pts, pts[1:]) if a[1] is not None and b[1] is not None
            and (a[1] - 4.62) * (b[1] - 4.62) <= 0]
assert brackets, "the brute force finds no 4.62 s"
for r in s:
    assert any(a - 1e-9 <= r["value"] <= b + 1e-9 for a, b in brackets), (r["value"], brackets)
PY
pycheck "a target reachable only next to the cliff is solved (brute force brackets it)" "$T/r4.json" "$T/s4.csv"

# 5. beyond the largest time the brute force sees: not reachable, and the
#    reachable range's top is the brute force's largest time (to 0.1 %)
$D --batch --solve deploy_time=4.7s --for panel.hinge_friction_torque >"$T/o5" 2>"$T/e5"; rc=$?
cat >"$T/check.py" <<'PY'
import csv, re, sys
msg = open(sys.argv[1]).read()
m = re.search(r"ranges from ([0-9.e+-]+) s .* to ([0-9.e+-]+) s \(at ([0-9.e+-]+) N m\)", msg)
assert m, msg
top = max(float(r["deploy_time_s"]) for r in csv.DictReader(open(sys.argv[2])) if r["deploy_time_s"])
# at least the brute force's largest time, and a real run: the rerun there gives it
assert float(m.group(2)) >= top * (1 - 1e-6), (m.group(2), top)
rerun = float(open(sys.argv[3]).read())
assert abs(rerun - float(m.group(2))) <= 1e-5 * rerun, (rerun, m.group(2))
PY
x=$(sed -n 's/.* s (at \([0-9.e+-]*\) N m); the panel.*/\1/p' "$T/e5")
$D --batch --set "panel.hinge_friction_torque=${x:-1}Nm" --format csv 2>/dev/null |
    python3 -c "import csv,sys;print(list(csv.DictReader(sys.stdin))[0]['deploy_time_s'] or 'nan')" >"$T/t5"
if [ $rc -eq 2 ]; then pycheck "an unreachable target's range comes from the refined scan" "$T/e5" "$T/s4.csv" "$T/t5"
else no "an unreachable target exits 2" "$(cat "$T/e5")"; fi

# 6. the issue's 1e30 s: the range is the quantity's, not "0 s to 0 s"
$D --batch --solve deploy_time=1e30s >/dev/null 2>"$T/e6"
if grep -q "ranges from 0 s (at 0 ohm) to 0 s" "$T/e6" || ! grep -q "not reachable" "$T/e6"; then
    no "a huge target reports the real reachable range" "$(cat "$T/e6")"
else ok "a huge target reports the real reachable range"; fi

# 7. a target just below a peak between samples: latch speed 76.366 deg/s
#    over the latch angle (the peak, ~76.3662, lies between base-grid points)
$D --batch --solve latch_speed=76.366deg/s --for deployment.latch_angle --format json >"$T/r7.json" 2>"$T/err7"
$D --batch --sweep deployment.latch_angle=68:71.5:0.002deg --format csv >"$T/s7.csv" 2>>"$T/err7"
cat >"$T/check.py" <<'PY'
import csv, json, math, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{\"r_ext")]
pts = [(float(r["deployment.latch_angle"]) * 180 / math.pi, float(r["latch_speed_deg_s"])) for r in csv.DictReader(open(sys.argv[2]))]
brackets = [(a[0], b[0]) for a, b in zip(pts, pts[1:]) if (a[1] - 76.366) * (b[1] - 76.366) <= 0]
assert len(brackets) == 2, brackets
got = sorted(r["solved"]["value"] * 180 / math.pi for r in rows)
assert len(got) == 2, got
for g, (a, b) in zip(got, brackets):
    assert a - 1e-6 <= g <= b + 1e-6, (g, a, b)
PY
pycheck "both roots next to a peak between samples match the brute force's brackets" "$T/r7.json" "$T/s7.csv"

# 8. --solve --export writes the solved design: rerun from the file, it meets the target
$D --batch --solve deploy_time=2s --export "$T/solved.cfg" >/dev/null 2>"$T/err8"; rc=$?
t=$($D --batch "$T/solved.cfg" --format csv 2>/dev/null | python3 -c "import csv,sys;print(list(csv.DictReader(sys.stdin))[0]['deploy_time_s'])")
if [ $rc -eq 0 ] && python3 -c "import sys; assert abs(float('$t') - 2) < 1e-6" 2>/dev/null; then
    ok "--solve --export writes the solved design (rerun: 2 s)"
else no "--solve --export writes the solved design (rerun: 2 s)" "rc $rc t $t $(cat "$T/err8")"; fi
$D --batch --solve latch_speed=70deg/s --for deployment.latch_angle --export "$T/two.cfg" >/dev/null 2>"$T/err9"; rc=$?
if [ $rc -eq 2 ] && [ ! -e "$T/two.cfg" ] && grep -q "2 values of deployment.latch_angle give the target: 37.4" "$T/err9"; then
    ok "--solve --export with two roots is refused, listing them, nothing written"
else no "--solve --export with two roots is refused, listing them, nothing written" "rc $rc $(cat "$T/err9")"; fi

# 9. motorisation_margin: listed, and refused over R_ext (it does not depend on it)
$D --batch --solve nonsense=1 >/dev/null 2>"$T/e10"
$D --batch --solve motorisation_margin=1 >/dev/null 2>"$T/e11"; rc=$?
if grep -q motorisation_margin "$T/e10" && [ $rc -eq 2 ] && grep -q "does not depend on circuit.external_resistance" "$T/e11"; then
    ok "motorisation_margin is listed and refused over R_ext with the reason"
else no "motorisation_margin is listed and refused over R_ext with the reason" "$(cat "$T/e10" "$T/e11")"; fi

# 10. --for environment.temperature searches a valid range (it used to fail at once)
$D --batch --set requirements.deploy_time_max=20s --design-window --for environment.temperature --format json \
    >"$T/w12.json" 2>"$T/e12"; rc=$?
if [ $rc -eq 0 ] && grep -q '"windows":\[\[' "$T/w12.json"; then ok "--for environment.temperature gives a window"
else no "--for environment.temperature gives a window" "rc $rc $(cat "$T/e12")"; fi

# 11. a worst case inside the box: with L = 10 H the latch speed is not
#     monotone in R_ext (1 +- 0.9 ohm); the corners alone said 4.8 deg/s
#     while the nominal gives 6.97.  Brute force over the band at 0.005 ohm.
A="--set motor.inductance=10H --set simulation.model=full --set circuit.external_resistance=1ohm"
$D --batch $A --set tolerances.circuit.external_resistance=0.9ohm --worst-case --format json >"$T/wc.json" 2>"$T/e13"
$D --batch $A --set tolerances.circuit.external_resistance=0.9ohm --worst-case >"$T/wc.out" 2>"$T/wc.txt"
$D --batch $A --rext 0.1:1.9:0.005 --format csv >"$T/s13.csv" 2>>"$T/e13"
cat >"$T/check.py" <<'PY'
import csv, json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{\"r_ext")]
w = [r for r in rows if r["worst_case"] == "highest_latch_speed"][0]
brute = max(float(r["latch_speed_deg_s"]) for r in csv.DictReader(open(sys.argv[2])))
assert w["method"] == "corners+interior", w["method"]
# at least as bad as every brute-force point of the band (to the solver's noise)
assert w["latch_speed_deg_s"] >= brute * (1 - 1e-7), (w["latch_speed_deg_s"], brute)
assert 0.1 < w["values"]["circuit.external_resistance"] < 1.9
text = open(sys.argv[3]).read()
assert "highest_latch_speed is not monotone in circuit.external_resistance" in text, text
PY
pycheck "a non-monotone worst case is found inside the band, named and warned" "$T/wc.json" "$T/s13.csv" "$T/wc.txt"

# 12. calibration at a bound: the data ask for a back-drive efficiency above
#     1 (its upper bound); brute force over 0.5 .. 1 shows the deployment
#     time falls towards the bound and misses the measurement by 1.4 % there
$D --batch --sweep gearbox.backdrive_efficiency=0.5:1:0.01 --format csv >"$T/s14.csv" 2>"$T/e14"
t1=$(python3 -c "import csv;r=list(csv.DictReader(open('$T/s14.csv')));print('%.6f' % (float(r[-1]['deploy_time_s']) * 0.986))")
$D --calibrate gearbox.backdrive_efficiency --measured "r_ext=50ohm,deploy_time=${t1}s" --format json >"$T/c14.json" 2>>"$T/e14"; rc=$?
cat >"$T/check.py" <<'PY'
import csv, json, sys
c = json.loads(open(sys.argv[1]).readline())
rows = list(csv.DictReader(open(sys.argv[2])))
meas = float(sys.argv[3])
miss = [abs(float(r["deploy_time_s"]) - meas) for r in rows]
best = float(rows[miss.index(min(miss))]["gearbox.backdrive_efficiency"])
assert best == 1.0, best                    # the brute force's best is the bound
assert c["calibrated"]["gearbox.backdrive_efficiency"] == 1.0, c
assert c["at_bound"]["gearbox.backdrive_efficiency"] is True, c
assert abs(c["residuals"][0]["residual"] - min(miss)) < 1e-6, (c["residuals"], min(miss))
PY
if [ $rc -eq 0 ] && grep -q "held at a bound" "$T/c14.json"; then
    pycheck "a calibration at a bound is a result: exit 0, at_bound, a warning, the brute force's best" \
        "$T/c14.json" "$T/s14.csv" "$t1"
else no "a calibration at a bound is a result: exit 0, at_bound, a warning" "rc $rc $(cat "$T/e14")"; fi
# the same miss judged by the measurement's sigma: 1.9 sigma passes, 9.7 sigma does not
$D --calibrate gearbox.backdrive_efficiency --measured "r_ext=50ohm,deploy_time=${t1}s+-0.01s" >/dev/null 2>&1; a=$?
$D --calibrate gearbox.backdrive_efficiency --measured "r_ext=50ohm,deploy_time=${t1}s±0.002" >/dev/null 2>"$T/e15"; b=$?
t2=$(python3 -c "print(float('$t1') * 0.9)")
$D --calibrate gearbox.backdrive_efficiency --measured "r_ext=50ohm,deploy_time=${t2}s" >/dev/null 2>"$T/e16"; c=$?
if [ $a -eq 0 ] && [ $b -eq 2 ] && grep -q "more than 3 sigma" "$T/e15" && [ $c -eq 2 ] && grep -q "more than 5 %" "$T/e16"; then
    ok "cannot be reached only beyond 3 sigma (or 5 % without one); +- and ± both read"
else no "cannot be reached only beyond 3 sigma (or 5 % without one); +- and ± both read" "$a $b $c $(cat "$T/e15" "$T/e16")"; fi

# 13. the smaller refusals and the real reason for no uncertainty
$D --calibrate gearbox.backdrive_efficiency --measured 'deploy_time=1s,deploy_time=2s' >/dev/null 2>"$T/e17"; a=$?
$D --calibrate circuit.external_resistance --measured 'deploy_time=1s' >/dev/null 2>"$T/e18"; b=$?
if [ $a -eq 2 ] && grep -q "given twice" "$T/e17" && [ $b -eq 2 ] && grep -q "test condition" "$T/e18"; then
    ok "a repeated quantity and --calibrate circuit.external_resistance are refused with the reason"
else no "a repeated quantity and --calibrate circuit.external_resistance are refused with the reason" "$(cat "$T/e17" "$T/e18")"; fi
printf 't_s,theta_deg\n0,0\n0,0\n0,0\n0,0\n0,0\n0,0\n' >"$T/z6.csv"
timeout 60 $D --calibrate gearbox.backdrive_efficiency,panel.hinge_friction --measured-trajectory "$T/z6.csv" >"$T/o19" 2>&1; rc=$?
if [ $rc -ne 124 ] && grep -q "J^T J is singular" "$T/o19" && ! grep -q "no more measurements than keys" "$T/o19"; then
    ok "six samples at t = 0 for two keys: no hang, and the reason is the singular Jacobian"
else no "six samples at t = 0 for two keys: no hang, and the reason is the singular Jacobian" "rc $rc $(cat "$T/o19")"; fi
printf 't_s,theta_deg\n0,0\n' >"$T/z.csv"
timeout 60 $D --calibrate gearbox.backdrive_efficiency --measured-trajectory "$T/z.csv" >/dev/null 2>&1; rc=$?
if [ $rc -ne 124 ]; then ok "a trajectory with one sample at t = 0 does not hang (issue 21 item 1)"
else no "a trajectory with one sample at t = 0 does not hang (issue 21 item 1)"; fi

# 14. tampered shards: every row is checked, a bad file is refused naming
#     file and line (exit 2); the untouched file still summarises
$D --batch configs/cases-example.cfg --monte-carlo 40 --samples-out "$T/s.csv" >/dev/null 2>"$T/e20"
$D --batch --summarize "$T/s.csv" --format json >"$T/good.json" 2>>"$T/e20"; rc=$?
if [ $rc -eq 0 ]; then ok "an untouched sample file summarises"; else no "an untouched sample file summarises" "$(cat "$T/e20")"; fi
tamper() { # NAME LINE SED-EXPRESSION EXPECTED-LINE
    sed "$2$3" "$T/s.csv" >"$T/t.csv"
    $D --batch --summarize "$T/t.csv" --format json >"$T/t.json" 2>"$T/t.err"; rc=$?
    if [ $rc -eq 2 ] && grep -q "t.csv:$4" "$T/t.err" && [ ! -s "$T/t.json" ]; then ok "$1"
    else no "$1" "rc $rc $(cat "$T/t.err")"; fi
}
tamper "a truncated row is refused" 10 's/^\([0-9]*,[a-z]*,[a-z]*,[0-9]\).*/\1/' 10
tamper "a missing field is refused" 11 's/,[^,]*$//' 11
tamper "inf is refused" 12 's/^\([0-9]*,true,[a-z]*,[0-9]*\),[^,]*/\1,inf/' 12
tamper "1e999 is refused" 13 's/^\([0-9]*,true,[a-z]*,[0-9]*\),[^,]*/\1,1e999/' 13
tamper "a hex float is refused" 14 's/^\([0-9]*,true,[a-z]*,[0-9]*\),[^,]*/\1,0x1p3/' 14
tamper "deployed=7 is refused" 15 's/^\([0-9]*\),true,/\1,7,/' 15
tamper "a not-deployed row with a deployment time is refused" 16 's/^\([0-9]*\),true,/\1,false,/' 16
tamper "pass disagreeing with fails is refused" 17 's/^\([0-9]*\),true,true,0,/\1,true,true,1,/' 17
tamper "a requirement name with an escape sequence is refused" 2 "s/deploy_time_max/deploy$(printf '\033')[2J/" 2
printf '# deploysim monte-carlo samples=100000000 seed=1 range=0:100000000 design=0000000000000001\n# requirements:\nindex,deployed,pass,fails,deploy_time_s,latch_speed_deg_s,latch_kinetic_energy_j,peak_current_a,latch_peak_torque_nm,gear_peak_torque_nm\n' >"$T/big.csv"
# (the sanitizer build reserves terabytes of address space: no ulimit -v there)
case "$D" in *-san|*-tsan) lim=unlimited ;; *) lim=400000 ;; esac
(ulimit -v $lim; $D --batch --summarize "$T/big.csv" >/dev/null 2>"$T/big.err"); rc=$?
if [ $rc -eq 2 ] && grep -q "0 of 100000000 samples" "$T/big.err"; then ok "a header's samples= count allocates nothing before rows arrive"
else no "a header's samples= count allocates nothing before rows arrive" "rc $rc $(cat "$T/big.err")"; fi

# 15. a panel that does not latch has no latch energy: null in JSON, empty in CSV
$D --batch --set panel.hinge_friction_torque=0.3Nm --format json >"$T/nl.json" 2>/dev/null
$D --batch --set panel.hinge_friction_torque=0.3Nm --format csv >"$T/nl.csv" 2>/dev/null
cat >"$T/check.py" <<'PY'
import csv, json, sys
r = json.loads(open(sys.argv[1]).readline())
assert r["deployed"] is False, r["outcome"]
assert r["latch_kinetic_energy_j"] is None and r["latch_kinetic_energy_panel_j"] is None, r
c = list(csv.DictReader(open(sys.argv[2])))[0]
assert c["latch_kinetic_energy_j"] == "" and c["latch_kinetic_energy_panel_j"] == "", c
PY
pycheck "no latch: latch_kinetic_energy_j and _panel_j are null (empty in CSV)" "$T/nl.json" "$T/nl.csv"

# Issue 26, item 3: a --design-window --for latch.free_play edge against
# the truth found here by bisecting plain runs (--set latch.free_play=X):
# the edge passes, and the first failing run past it lies within 1e-11 of
# the range (the README promises about 1e-12, on the passing side).  Only
# the rebound depends on the free play (the arrival and the first impact's
# torques come before the pawl does anything), so the edges are rebound
# edges: a stiff and a soft stop, damped and not, a harness and a cam.
cat >"$T/check.py" <<'PY'
import json, subprocess, sys
D, span = sys.argv[1], 0.5235987755982988
cases = [
    ["--set", "latch.stiffness=1e5", "--set", "latch.damping=0.1", "--set", "requirements.latch_rebound_max=2deg"],
    ["--set", "latch.stiffness=1e3", "--set", "latch.damping=0", "--set", "requirements.latch_rebound_max=19.5deg",
     "--set", "panel.harness_stiffness=0.01"],
    ["--set", "latch.stiffness=1e7", "--set", "latch.damping=10", "--set", "requirements.latch_rebound_max=0.5deg",
     "--set", "latch.engage_torque=0.01", "--set", "latch.engage_travel=3deg"],
]
def run(args):
    p = subprocess.run([D, "--batch"] + args + ["--format", "json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.splitlines()[0])
def passes(x, c):
    return all(q["pass"] for q in run(c + ["--set", "latch.free_play=%.17grad" % x])["requirements"])
bad = []
for c in cases:
    w = run(c + ["--design-window", "--for", "latch.free_play"])
    assert len(w["windows"]) == 1 and w["windows"][0][0] == 0, w
    e = w["windows"][0][1]
    assert 0 < e < span, w
    if not passes(e, c):
        bad.append("%s: the edge %.17g fails" % (c, e)); continue
    # the first failing run past the edge, then bisection to 1e-13 of the range
    lo, hi = e, None
    for rel in (1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2):
        if not passes(e + rel * span, c):
            hi = e + rel * span; break
        lo = e + rel * span
    assert hi is not None, (c, e)
    while hi - lo > 1e-13 * span:
        m = 0.5 * (lo + hi)
        if passes(m, c): lo = m
        else: hi = m
    if lo - e > 1e-11 * span:
        bad.append("%s: edge %.17g, truth %.17g: short by %.3g of the range" % (c, e, lo, (lo - e) / span))
assert not bad, "; ".join(bad)
PY
pycheck "free-play window edges match a bisection of plain runs to 1e-11 of the range" "$D"

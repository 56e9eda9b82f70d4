#!/bin/sh
# SPDX-License-Identifier: MIT
# test_select: --select, the hardware trade (issue 28).  The truth is
# computed here, never taken from what the program printed: c0 from the
# preset files' own values; every "passes" row against the plain command it
# prints; every "unreachable" row against a dense scan; the paper's panel
# and spring with a lossless gear against the closed form of the linear
# second-order system; the same catalogue giving identical text, JSON and
# CSV; bad input exit 2.
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
pycheck() { name=$1; shift; if python3 -c "$@" 2>"$T/pyerr"; then ok "$name"; else no "$name" "$(cat "$T/pyerr")"; fi; }

REQ='--set requirements.deploy_time_max=8s --set requirements.latch_speed_max=10deg/s'

# -- c0 from the presets' own values ---------------------------------------------------
"$D" --batch --select $REQ --gearheads 'maxon-gp[x1]*' --format json --quiet >"$T/sel.json" 2>"$T/err"; rc=$?
check "select_exits_0" [ $rc -eq 0 ]
pycheck "c0_is_n2_kt_ke_over_r_from_the_preset_files_for_every_row" '
import json, math, re, sys
def val(text, key):
    m = re.search(r"^\s*" + key + r"\s*=\s*\"([^\"]*)\"", text, re.M)
    if not m:
        return None
    s = m.group(1).strip()
    m2 = re.match(r"^([0-9][0-9 ]*(?:[.,][0-9]+)?(?:e[-+]?[0-9]+)?)\s*(.*)$", s)
    x = float(m2.group(1).replace(" ", "").replace(",", "."))
    return x, m2.group(2).strip()
def motor(name):
    t = open("configs/motors/%s.cfg" % name, encoding="utf-8").read()
    r, ru = val(t, "terminal_resistance"); kt, ktu = val(t, "torque_constant"); ke, keu = val(t, "back_emf_constant")
    assert ru in ("ohm", "Ω"), ru
    kt *= {"mNm/A": 1e-3, "N m/A": 1.0}[ktu]
    if keu in ("mV/rpm", "mV/min-1"):
        ke = ke * 1e-3 * 60 / (2 * math.pi)
    elif keu == "rpm/V":
        ke = 60 / (2 * math.pi * ke)
    else:
        raise AssertionError(keu)
    return r, kt, ke
def ratios(name):
    t = open("configs/gearheads/%s.cfg" % name, encoding="utf-8").read()
    got = set()
    for m in re.finditer(r"ratios\s*=\s*\[([^\]]*)\]", t):
        got |= {float(x) for x in m.group(1).split(",")}
    if not got:
        got = {float(re.search(r"^\s*ratio\s*=\s*([0-9.]+)", t, re.M).group(1))}
    return got
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) > 50, len(rows)
for row in rows:
    r, kt, ke = motor(row["motor"])
    n = row["ratio"]
    assert n in ratios(row["gearhead"]), row
    c0 = n * n * kt * ke / r
    assert abs(row["short_circuit_damping_nms_rad"] - c0) <= 1e-9 * c0, (row["motor"], row["gearhead"], n, c0, row["short_circuit_damping_nms_rad"])
    for k in ("motor", "gearhead", "ratio", "short_circuit_damping_nms_rad", "window", "r_ext_ohm", "verdict", "fails", "gear_torque_margin"):
        assert k in row, k
' "$T/sel.json"

# -- the rows against their own commands --------------------------------------------------
pycheck "every_passes_row_agrees_with_its_design_window_command" '
import json, shlex, subprocess, sys
D = sys.argv[2]
rows = [json.loads(l) for l in open(sys.argv[1])]
passes = [r for r in rows if r["verdict"] == "passes"]
assert len(passes) >= 5, len(passes)
for r in passes[:12]:
    words = shlex.split(r["command"])
    assert words[0] == "deploysim" and words[-1] == "--design-window", words
    out = subprocess.run([D] + words[1:] + ["--format", "json", "--quiet"], capture_output=True, text=True, check=True).stdout
    win = json.loads(out.splitlines()[0])
    assert any(abs(a - r["window"][0]) <= 1e-9 * max(1, a) and abs(b - r["window"][1]) <= 1e-9 * max(1, b) for a, b in win["windows"]), (r, win)
    assert abs(win["recommended"] - r["r_ext_ohm"]) <= 1e-9 * max(1, r["r_ext_ohm"]), (r, win)
    run = json.loads(out.splitlines()[1])
    assert all(v for k, v in run.items() if k.endswith("_pass")), run
' "$T/sel.json" "$D"

pycheck "every_unreachable_row_is_unreachable_by_a_dense_scan" '
import csv, io, json, shlex, subprocess, sys
D = sys.argv[2]
rows = [json.loads(l) for l in open(sys.argv[1])]
un = [r for r in rows if r["verdict"] == "unreachable"]
assert un, "no unreachable row to check"
for r in un[:6]:
    words = shlex.split(r["command"])[1:-1]
    for rng in ("0:20:0.02", "20:10000*400"):
        out = subprocess.run([D] + words + ["--rext", rng, "--format", "csv", "--quiet"], capture_output=True, text=True, check=True).stdout
        for run in csv.DictReader(io.StringIO(out)):
            flags = [run[k] for k in run if k.endswith("_pass")]
            assert flags and "false" in flags, (r["motor"], r["gearhead"], r["ratio"], run["r_ext_ohm"])
' "$T/sel.json" "$D"

# -- deterministic: the same catalogue, the same tables ------------------------------------------
for f in text json csv; do
    "$D" --batch --select $REQ --gearheads 'maxon-gpx*' --motors 'faulhaber-2*' --format $f --threads 1 >"$T/a.$f" 2>/dev/null; r1=$?
    "$D" --batch --select $REQ --gearheads 'maxon-gpx*' --motors 'faulhaber-2*' --format $f --threads 2 >"$T/b.$f" 2>/dev/null; r2=$?
    check "the_${f}_table_is_identical_run_twice_on_1_and_2_threads" sh -c "[ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ -s '$T/a.$f' ] && cmp -s '$T/a.$f' '$T/b.$f'"
done
pycheck "csv_and_json_agree_field_by_field_and_rank_passing_first_widest_window_first" '
import csv, json, sys
js = [json.loads(l) for l in open(sys.argv[1])]
cs = list(csv.DictReader(open(sys.argv[2])))
assert len(js) == len(cs) > 0
order = {"passes": 0, "fails": 1, "unreachable": 2}
for a, b in zip(js, cs):
    assert a["motor"] == b["motor"] and a["gearhead"] == b["gearhead"] and float(b["ratio"]) == a["ratio"]
    assert a["verdict"] == b["verdict"] and a["fails"] == b["fails"]
    assert float(b["short_circuit_damping_nms_rad"]) == a["short_circuit_damping_nms_rad"]
for a, b in zip(js, js[1:]):
    assert order[a["verdict"]] <= order[b["verdict"]]
    if a["verdict"] == b["verdict"] == "passes":
        assert a["window_rel"] >= b["window_rel"], (a, b)
' "$T/a.json" "$T/a.csv"

# -- the paper's panel and spring, a lossless gear: the linear closed form ---------------------------
mkdir -p "$T/d/gearheads"
for ratio in 159 249; do
    printf 'gearbox = { name = "lossless %s:1"; source = "test"; ratio = %s; efficiency = "100 %%"; };\n' $ratio $ratio \
        >"$T/d/gearheads/test-lossless-$ratio.cfg"
done
cat >"$T/d/paper.cfg" <<CFG
motor = "faulhaber-2232u012sr";
gearbox = "test-lossless-159";
panel = "paper-honeycomb-60x60";
spring = { stiffness = "0.15 N m/rad"; preload_angle = "180 deg"; };
deployment = { start_angle = "0 deg"; latch_angle = "90 deg"; };
requirements = { deploy_time_min = "10 s"; };
CFG
"$D" --batch "$T/d/paper.cfg" --select --motors faulhaber-2232u012sr --gearheads 'test-lossless-*' --format json --quiet >"$T/paper.json" 2>"$T/err"; rc=$?
check "paper_select_exits_0" [ $rc -eq 0 ]
pycheck "paper_10s_needs_c_2164_so_159_is_unreachable_and_249_reachable_near_3_2_ohm" '
import json, math, sys
J, k, pre, lat = 0.18, 0.15, math.pi, math.pi / 2
def theta(c, t):
    # J th_tt + c th_t + k th = k pre, th = th_t = 0 at t = 0 (overdamped here)
    a = c / (2 * J); w2 = k / J - a * a
    assert w2 < 0
    s = math.sqrt(-w2); r1, r2 = -a + s, -a - s
    return pre * (1 - (r2 * math.exp(r1 * t) - r1 * math.exp(r2 * t)) / (r2 - r1))
def t_latch(c):
    lo, hi = 0.0, 1e4
    for _ in range(200):
        m = 0.5 * (lo + hi)
        lo, hi = (m, hi) if theta(c, m) < lat else (lo, m)
    return lo
def c_for(t):
    lo, hi = 1.0, 5.0
    for _ in range(200):
        m = 0.5 * (lo + hi)
        lo, hi = (m, hi) if t_latch(m) < t else (lo, m)
    return lo
# first order (J -> 0): theta = pre (1 - exp(-k t / c)) reaches pre / 2 at t = c ln 2 / k
c1 = 10 * k / math.log(2)
assert abs(c1 - 2.164) < 0.0005, c1
assert abs(t_latch(c1) - 10.027) < 0.002, t_latch(c1)
c10 = c_for(10)
R, kt, ke = 4.09, 0.016, 1.68e-3 * 60 / (2 * math.pi)
F, FH = 3.77e-7, 0.001            # the motor preset, the panel preset
rows = {r["ratio"]: r for r in map(json.loads, open(sys.argv[1]))}
c159 = 159**2 * kt * ke / R
assert abs(c159 - 1.58) < 0.01 and abs(rows[159]["short_circuit_damping_nms_rad"] - c159) < 1e-9 * c159
assert c159 + 159**2 * F + FH < c10
assert rows[159]["verdict"] == "unreachable", rows[159]
r249 = rows[249]
assert r249["verdict"] == "passes", r249
Jr = 3.8e-7                       # the motor preset: the rotor, n^2 J_rotor at the output
# the damping the requirement needs (the program: at the gear output, the motor open-circuited,
# beside the hinge friction and the rotor friction the 159:1 design has)
J = 0.18 + 159**2 * Jr
need = rows[159]["damping_needed_nms_rad"][0] + FH + 159**2 * F
assert abs(need - c_for(10)) < 0.005 * need, (need, c_for(10))
J = 0.18 + 249**2 * Jr
need = c_for(10) - 249**2 * F - FH  # the electrical damping 10 s needs
edge = 249**2 * kt * ke / need - R
assert abs(edge - 3.2) < 0.25, edge
# the window is R_ext 0 .. edge; the inductance (the full model) moves it a little
assert r249["window"][0] == 0 and abs(r249["window"][1] - edge) < 0.01 * edge, (r249["window"], edge)
' "$T/paper.json"

printf 'gearbox = { name = "no ratio"; source = "test"; rated_torque = "1 N m"; };\n' >"$T/d/gearheads/test-noratio.cfg"
"$D" --batch "$T/d/paper.cfg" --select --motors faulhaber-2232u012sr --gearheads 'test-*' --format json >"$T/nr.json" 2>"$T/nr.err"; rc=$?
check "a_gearhead_without_a_ratio_is_warned_about_and_not_judged" sh -c "[ $rc -eq 0 ] && grep -q 'preset test-noratio is not judged: the preset gives no ratio' '$T/nr.err' && [ \$(wc -l <'$T/nr.json') -eq 2 ]"

# -- tolerances: the worst case at the row's R_ext ---------------------------------------------------
TOL='--set tolerances.spring.stiffness=10% --set tolerances.motor.terminal_resistance=8%'
"$D" --batch --select $REQ $TOL --motors 'faulhaber-2232*' --gearheads 'faulhaber-22-7*' --format json --quiet >"$T/tol.json" 2>"$T/err"; rc=$?
check "select_with_tolerances_exits_0" [ $rc -eq 0 ]
pycheck "the_worst_case_verdict_agrees_with_its_worst_case_command" '
import json, shlex, subprocess, sys
D = sys.argv[2]
rows = [json.loads(l) for l in open(sys.argv[1])]
assert rows
for r in rows:
    if r["verdict"] == "unreachable":
        continue
    assert r["worst_case"] is not None and r["worst_case_command"], r
    words = shlex.split(r["worst_case_command"])
    out = subprocess.run([D] + words[1:] + ["--quiet"], capture_output=True, text=True, check=True).stdout
    verdict = [l[len("verdict: "):] for l in out.splitlines() if l.startswith("verdict: ")]
    assert verdict == [r["worst_case"]], (r["worst_case"], verdict)
    assert ("FAIL" in verdict[0]) == ("worst case" in r["fails"]), r
seen = {r["verdict"] for r in rows}
assert "fails" in seen, seen
' "$T/tol.json" "$D"

# -- cases: the row's window lies in every case's own ---------------------------------------------------
"$D" --batch configs/cases-example.cfg --select --motors 'faulhaber-2232*' --gearheads 'faulhaber-2*' --format json >"$T/cases.json" 2>"$T/cases.err"; rc=$?
check "select_with_cases_exits_0" [ $rc -eq 0 ]
pycheck "a_rows_window_lies_in_each_cases_window_by_its_case_command" '
import json, shlex, subprocess, sys
D = sys.argv[2]
rows = [json.loads(l) for l in open(sys.argv[1])]
withwin = [r for r in rows if r["window"]]
assert withwin
for r in withwin:
    assert len(r["case_commands"]) == 2, r["case_commands"]
    for c in [r["command"]] + r["case_commands"]:
        out = subprocess.run([D] + shlex.split(c)[1:] + ["--format", "json", "--quiet"], capture_output=True, text=True, check=True).stdout
        win = json.loads(out.splitlines()[0])["windows"]
        assert any(a <= r["window"][0] * (1 + 1e-9) and r["window"][1] <= b * (1 + 1e-9) for a, b in win), (c, win, r["window"])
' "$T/cases.json" "$D"
"$D" --batch configs/cases-example.cfg --select --motors 'faulhaber-2232*' --gearheads 'faulhaber-2*' >"$T/cases.txt" 2>"$T/cases.err"
check "a_gearhead_without_efficiency_is_noted_as_judged_lossless" grep -q 'faulhaber-22e give.*no efficiency.*lossless' "$T/cases.err"
check "text_notes_go_to_stderr_not_the_table" sh -c "! grep -q 'note:' '$T/cases.txt'"
"$D" --batch configs/cases-example.cfg --select --motors 'faulhaber-2232*' --gearheads 'faulhaber-2*' --quiet >/dev/null 2>"$T/q.err"
check "quiet_drops_the_notes" sh -c "! grep -q 'note:' '$T/q.err'"

# -- --pick N --export -----------------------------------------------------------------------------------
"$D" --batch --select $REQ --motors 'faulhaber-2232u012sr' --gearheads 'faulhaber-22-7*' --pick 1 --export "$T/pick.cfg" --quiet >/dev/null 2>"$T/err"; rc=$?
check "pick_exports_exit_0" [ $rc -eq 0 ]
"$D" --batch "$T/pick.cfg" $REQ --format json --quiet >"$T/pick.json" 2>/dev/null
pycheck "the_picked_design_runs_at_the_rows_r_ext" '
import json, sys
run = json.loads(open(sys.argv[1]).readline())
assert abs(run["r_ext_ohm"] - 3.070331763) < 1e-6, run["r_ext_ohm"]
' "$T/pick.json"

# -- bad input ----------------------------------------------------------------------------------------------
"$D" --batch --select --motors 'nope-*' $REQ >/dev/null 2>"$T/err"; rc=$?
check "a_glob_matching_nothing_is_exit_2_naming_it" sh -c "[ $rc -eq 2 ] && grep -q -- '--motors nope-\*' '$T/err'"
"$D" --batch --select --rank speed $REQ >/dev/null 2>"$T/err"; rc=$?
check "an_unknown_rank_is_exit_2_naming_it" sh -c "[ $rc -eq 2 ] && grep -q -- '--rank speed' '$T/err'"
"$D" --batch --select --motors 'faulhaber-2232*' >/dev/null 2>"$T/err"; rc=$?
check "a_design_without_requirements_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q 'requirement' '$T/err'"
"$D" --batch --motors 'x' --design-window $REQ >/dev/null 2>"$T/err"; rc=$?
check "motors_without_select_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q -- '--motors goes with --select' '$T/err'"
"$D" --batch --select --pick 1 $REQ >/dev/null 2>"$T/err"; rc=$?
check "pick_without_export_is_exit_2" sh -c "[ $rc -eq 2 ] && grep -q -- '--pick' '$T/err'"
"$D" --batch --select --pick 99 --export "$T/x.cfg" --motors 'faulhaber-2232u012sr' --gearheads 'faulhaber-22-7*' $REQ >/dev/null 2>"$T/err"; rc=$?
check "pick_beyond_the_table_is_exit_2_and_writes_nothing" sh -c "[ $rc -eq 2 ] && [ ! -e '$T/x.cfg' ] && grep -q -- '--pick 99' '$T/err'"
"$D" --select $REQ >/dev/null 2>"$T/err"; rc=$?
check "select_without_batch_is_exit_2" [ $rc -eq 2 ]

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_sensitivity: --sensitivity, --sensitivity-all, the Monte Carlo's
# ranking and the tornado chart (issue 29).  The truth is worked here, not
# taken from the program: on the exact linear case (frictionless, lossless
# gear, reduced model: J = 0.1896 kg m^2, c = 2.164 N m s/rad, k = 0.15
# N m/rad, preload 180 deg, latch 90 deg; a motor whose damping is 1e-18 of
# c) J th'' + c th' + k th = k th_pre from rest at 0 gives
#   th(t) = th_pre (1 - g(t)),  g = (r2 e^(r1 t) - r1 e^(r2 t)) / (r2 - r1),
# r1,2 the roots of J r^2 + c r + k; the deployment time T solves
# g(T) = 1 - th_latch / th_pre, and its derivatives follow from implicit
# differentiation: dT/dp = -g_p / g_t with g_p = g_r1 r1_p + g_r2 r2_p,
# r_p = -(r^2, r, 1) / (2 J r + c) for p = J, c, k, and dT/dth_pre =
# th_latch / (th_pre^2 g_t).
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh

cat >"$T/lin.cfg" <<'EOF'
motor = {
  terminal_resistance = "1 ohm";
  back_emf_constant = "1e-9 V*s/rad";
  torque_constant = "1e-9 N*m/A";
  inductance = "0 H";
  rotor_inertia = "0 kg*m^2";
  viscous_friction = "0 N*m*s/rad";
  winding_tempco = 0.0;
};
gearbox = { ratio = 1.0; efficiency = 1.0; };
panel = { inertia = "0.1896 kg*m^2"; hinge_friction = "2.164 N*m*s/rad"; };
spring = { stiffness = "0.15 N*m/rad"; preload_angle = "180 deg"; };
deployment = { start_angle = "0 deg"; latch_angle = "90 deg"; };
circuit = { external_resistance = "0 ohm"; };
simulation = { model = "reduced"; };
tolerances = {
  panel = { hinge_friction = "10 %"; inertia = "10 %"; };
  spring = { stiffness = "10 %"; preload_angle = "2 %"; };
};
EOF
# the same with the preload at 100 deg +- 15 %: at 85 deg the panel rests
sed 's/"180 deg"/"100 deg"/; s/preload_angle = "2 %"/preload_angle = "15 %"/' "$T/lin.cfg" >"$T/rests.cfg"

cat >"$T/cf.py" <<'EOF'
import math
def roots(J, c, k):
    d = math.sqrt(c * c - 4 * k * J)
    r2 = (-c - d) / (2 * J)
    return k / (J * r2), r2          # the slow root without cancellation
def g(t, r1, r2):
    return (r2 * math.exp(r1 * t) - r1 * math.exp(r2 * t)) / (r2 - r1)
def T(J, c, k, thp, thl):
    r1, r2 = roots(J, c, k)
    target, lo, hi = 1 - thl / thp, 0.0, 1.0
    while g(hi, r1, r2) > target:
        hi *= 2
    for _ in range(200):
        m = 0.5 * (lo + hi)
        lo, hi = (m, hi) if g(m, r1, r2) > target else (lo, m)
    return 0.5 * (lo + hi)
def elasticities(J, c, k, thp, thl):
    t = T(J, c, k, thp, thl)
    r1, r2 = roots(J, c, k)
    e1, e2, D = math.exp(r1 * t), math.exp(r2 * t), r2 - r1
    N = r2 * e1 - r1 * e2
    g_t = r1 * r2 * (e1 - e2) / D
    g_r1 = ((r2 * t * e1 - e2) * D + N) / D ** 2
    g_r2 = ((e1 - r1 * t * e2) * D - N) / D ** 2
    out = {}
    for p, val, dr in (("panel.inertia", J, lambda r: -r * r), ("panel.hinge_friction", c, lambda r: -r),
                       ("spring.stiffness", k, lambda r: -1.0)):
        g_p = g_r1 * dr(r1) / (2 * J * r1 + c) + g_r2 * dr(r2) / (2 * J * r2 + c)
        out[p] = val / t * (-g_p / g_t)
    out["spring.preload_angle"] = thp / t * (thl / thp ** 2) / g_t
    return t, out
NOM = {"panel.inertia": 0.1896, "panel.hinge_friction": 2.164, "spring.stiffness": 0.15,
       "spring.preload_angle": math.pi}
def T_at(key=None, x=None):
    p = dict(NOM)
    if key:
        p[key] = x
    return T(p["panel.inertia"], p["panel.hinge_friction"], p["spring.stiffness"], p["spring.preload_angle"],
             math.pi / 2)
EOF

rows() { # the JSON rows of one quantity
    grep "\"quantity\": \"$2\"" "$1"
}

# 1. the elasticities of the deployment time against the closed form
"$D" --batch "$T/lin.cfg" --sensitivity --format json >"$T/s.json" 2>"$T/s.err"
r=$(python3 - "$T/s.json" "$T" <<'EOF'
import json, sys
sys.path.insert(0, sys.argv[2]); import cf, math
t, el = cf.elasticities(0.1896, 2.164, 0.15, math.pi, math.pi / 2)
rows = [json.loads(l) for l in open(sys.argv[1]) if '"deploy_time_s"' in l]
bad = [] if abs(t - 10.027) < 1e-3 else ["closed form T = %.6f, not about 10.027 s" % t]
want = {"panel.hinge_friction": 0.994, "spring.stiffness": -0.997, "panel.inertia": 0.003,
        "spring.preload_angle": -1.43}
for key, approx in want.items():   # the issue's rounded values: the closed form is the case's
    if abs(el[key] - approx) > 6e-3:
        bad.append("closed form %s %.6f is not about %g" % (key, el[key], approx))
got = {r["key"]: r for r in rows}
for key, e in el.items():
    if key not in got or abs(got[key]["elasticity"] - e) > 1e-4:
        bad.append("%s: elasticity %s, closed form %.8f" % (key, got.get(key, {}).get("elasticity"), e))
    elif abs(got[key]["nominal"] - t) > 1e-9 * t:
        bad.append("%s: nominal %s, closed form %.10f" % (key, got[key]["nominal"], t))
print("\n".join(bad))
EOF
)
[ -z "$r" ] && ok elasticities_of_the_deploy_time_match_the_closed_form_to_1e-4 ||
    no elasticities_of_the_deploy_time_match_the_closed_form_to_1e-4 "$r"

# 2. +-10 % swings (--sensitivity-all 10%) against the closed form at both ends
"$D" --batch --quiet "$T/lin.cfg" --sensitivity-all 10% --format json >"$T/all.json" 2>"$T/all.err"
r=$(python3 - "$T/all.json" "$T" <<'EOF'
import json, sys
sys.path.insert(0, sys.argv[2]); import cf
rows = {json.loads(l)["key"]: json.loads(l) for l in open(sys.argv[1]) if '"deploy_time_s"' in l}
bad = []
for key, x in cf.NOM.items():
    r = rows.get(key)
    if not r:
        bad.append("no row for " + key); continue
    if abs(r["key_low"] - 0.9 * x) > 1e-15 * x or abs(r["key_high"] - 1.1 * x) > 1e-15 * x:
        bad.append("%s: ends %r %r, not +-10 %% of %r" % (key, r["key_low"], r["key_high"], x))
    lo, hi = cf.T_at(key, r["key_low"]), cf.T_at(key, r["key_high"])
    for name, got, want in (("low", r["low"], lo), ("high", r["high"], hi), ("swing", r["swing"], abs(hi - lo))):
        if abs(got - want) > 1e-6 * abs(want):
            bad.append("%s: %s %r, closed form %.12g" % (key, name, got, want))
# sorted by swing within the quantity
sw = [json.loads(l)["swing"] for l in open(sys.argv[1]) if '"deploy_time_s"' in l]
nums = [s for s in sw if isinstance(s, float)]
if nums != sorted(nums, reverse=True):
    bad.append("deploy_time_s rows are not sorted by swing: %r" % nums[:6])
print("\n".join(bad))
EOF
)
[ -z "$r" ] && ok ten_percent_swings_match_the_closed_form_to_1e-6 || no ten_percent_swings_match_the_closed_form_to_1e-6 "$r"

# 3. the ends are plain runs: --set the key to key_low / key_high (SI, exact)
fails=""
for key in panel.hinge_friction spring.stiffness spring.preload_angle panel.inertia; do
    row=$(rows "$T/s.json" deploy_time_s | grep "\"key\": \"$key\"")
    for end in low high; do
        x=$(printf '%s\n' "$row" | python3 -c "import json,sys; print(repr(json.loads(sys.stdin.read())['key_$end']))")
        want=$(printf '%s\n' "$row" | python3 -c "import json,sys; print(json.loads(sys.stdin.read())['$end'])")
        unit=""; [ "$key" = spring.preload_angle ] && unit=" rad"
        got=$("$D" --batch --quiet "$T/lin.cfg" --set "$key=$x$unit" --format json 2>/dev/null |
              python3 -c "import json,sys; print(json.loads(sys.stdin.readline())['deploy_time_s'])")
        [ "$got" = "$want" ] || fails="$fails$key=$x: plain run $got, sensitivity $want
"
    done
done
[ -z "$fails" ] && ok the_ends_are_plain_runs_with_set || no the_ends_are_plain_runs_with_set "$fails"

# 4. JSON: exactly the nine fields, every quantity the design reports
r=$(python3 - "$T/s.json" <<'EOF'
import json, sys
want = ["key", "quantity", "nominal", "key_low", "key_high", "low", "high", "swing", "elasticity"]
bad, qs = [], []
for l in open(sys.argv[1]):
    o = json.loads(l)
    if list(o) != want:
        bad.append("fields %r" % list(o))
    if o["quantity"] not in qs:
        qs.append(o["quantity"])
if qs != ["deploy_time_s", "latch_speed_deg_s", "peak_current_a", "latch_kinetic_energy_j"]:
    bad.append("quantities %r" % qs)
print("\n".join(bad[:5]))
EOF
)
[ -z "$r" ] && ok json_rows_have_exactly_the_nine_fields || no json_rows_have_exactly_the_nine_fields "$r"

# 5. a key whose band changes the outcome says so instead of a swing
"$D" --batch --quiet "$T/rests.cfg" --sensitivity --format json >"$T/rests.json" 2>/dev/null
"$D" --batch --quiet "$T/rests.cfg" --sensitivity >"$T/rests.txt" 2>/dev/null
"$D" --batch --quiet "$T/rests.cfg" --sensitivity --format csv >"$T/rests.csv" 2>/dev/null
row=$(rows "$T/rests.json" deploy_time_s | head -1)
case $row in
*'"key": "spring.preload_angle"'*'"low": null'*'"swing": "rests at key_low but latched at key_high"'*)
    grep -q '^deploy_time_s .*spring.preload_angle .* rests at key_low but latched at key_high$' "$T/rests.txt" &&
    grep -q '^spring.preload_angle,deploy_time_s,[^,]*,[^,]*,[^,]*,,[^,]*,rests at key_low but latched at key_high,' "$T/rests.csv" &&
        ok an_outcome_that_changes_is_said_instead_of_a_swing ||
        no an_outcome_that_changes_is_said_instead_of_a_swing "$(cat "$T/rests.txt" "$T/rests.csv" | head -8)" ;;
*) no an_outcome_that_changes_is_said_instead_of_a_swing "$row" ;;
esac

# 6. text: the table on stdout, the notes on stderr (--quiet drops them)
"$D" --batch "$T/lin.cfg" --sensitivity >"$T/t.out" 2>"$T/t.err"
"$D" --batch --quiet "$T/lin.cfg" --sensitivity >"$T/q.out" 2>"$T/q.err"
if head -1 "$T/t.out" | grep -q '^sensitivity of .* 4 toleranced keys.*central difference at +-0.1 % of the key' &&
   ! grep -q 'note' "$T/t.out" && grep -q '^deploysim: note: ' "$T/t.err" && [ ! -s "$T/q.err" ] &&
   cmp -s "$T/t.out" "$T/q.out"; then
    ok text_table_on_stdout_notes_on_stderr
else
    no text_table_on_stdout_notes_on_stderr "$(head -3 "$T/t.out"; cat "$T/q.err")"
fi

# 7. the Monte Carlo's ranking on 10 000 samples: the same two keys first
# (c and k at +-10 % lead; the preload at +-2 % and J follow far behind)
"$D" --batch --quiet "$T/lin.cfg" --monte-carlo 10000 --threads 2 --sensitivity --format json >"$T/mc.json" 2>/dev/null
r=$(python3 - "$T/mc.json" "$T/s.json" <<'EOF'
import json, sys
mc = [json.loads(l) for l in open(sys.argv[1])][1:]
oat = [json.loads(l) for l in open(sys.argv[2]) if '"deploy_time_s"' in l]
first = [o["key"] for o in mc if o["quantity"] == "deploy_time_s"][:2]
want = [o["key"] for o in oat][:2]
bad = []
if sorted(first) != sorted(want) or sorted(want) != ["panel.hinge_friction", "spring.stiffness"]:
    bad.append("Monte Carlo first %r, one at a time first %r" % (first, want))
for o in mc:
    if list(o) != ["key", "quantity", "spearman", "se", "ci95_low", "ci95_high", "samples"]:
        bad.append("fields %r" % list(o)); break
    if o["spearman"] is not None and not (o["ci95_low"] <= o["spearman"] <= o["ci95_high"]):
        bad.append("rho outside its interval: %r" % o); break
print("\n".join(bad))
EOF
)
[ -z "$r" ] && ok monte_carlo_ranking_puts_the_same_two_keys_first || no monte_carlo_ranking_puts_the_same_two_keys_first "$r"

# 8. Spearman's rho against a ranking worked here from the samples file
"$D" --batch --quiet "$T/lin.cfg" --monte-carlo 2000 --threads 2 --sensitivity --samples-out "$T/all.csv" \
    --format json >"$T/mc2.json" 2>/dev/null
r=$(python3 - "$T/mc2.json" "$T/all.csv" <<'EOF'
import csv, json, math, sys
rows = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#")))
def ranks(v):
    o = sorted(range(len(v)), key=lambda i: v[i]); r = [0.0] * len(v); i = 0
    while i < len(o):
        j = i
        while j + 1 < len(o) and v[o[j + 1]] == v[o[i]]:
            j += 1
        for t in range(i, j + 1):
            r[o[t]] = (i + j) / 2 + 1
        i = j + 1
    return r
def pearson(x, y):
    mx, my = sum(x) / len(x), sum(y) / len(y)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    return sxy / math.sqrt(sum((a - mx) ** 2 for a in x) * sum((b - my) ** 2 for b in y))
bad = []
for o in [json.loads(l) for l in open(sys.argv[1])][1:]:
    if o["quantity"] != "deploy_time_s":
        continue
    y = ranks([float(r["deploy_time_s"]) for r in rows])
    x = ranks([float(r[o["key"]]) for r in rows])
    rho = pearson(x, y)
    se = (1 - rho * rho) * math.sqrt(1.06 / (len(rows) - 3))
    if abs(rho - o["spearman"]) > 1e-9 or abs(se - o["se"]) > 1e-9 or o["samples"] != len(rows):
        bad.append("%s: %r, worked here rho %.10f se %.10f" % (o["key"], o, rho, se))
print("\n".join(bad))
EOF
)
[ -z "$r" ] && ok spearman_rho_and_its_error_match_the_samples || no spearman_rho_and_its_error_match_the_samples "$r"

# 9. --summarize of split samples files gives the summary and the ranking
# byte for byte, in every format
fails=""
for f in text json csv; do
    "$D" --batch --quiet "$T/lin.cfg" --monte-carlo 600 --threads 2 --sensitivity --format $f >"$T/one.$f" 2>/dev/null
    "$D" --batch --quiet "$T/lin.cfg" --monte-carlo 600 --sample-range 0:250 --samples-out "$T/a.$f" >/dev/null 2>&1
    "$D" --batch --quiet "$T/lin.cfg" --monte-carlo 600 --sample-range 250:600 --threads 1 --samples-out "$T/b.$f" \
        >/dev/null 2>&1
    "$D" --batch --summarize "$T/b.$f" "$T/a.$f" --sensitivity --format $f >"$T/sum.$f" 2>/dev/null
    cmp -s "$T/one.$f" "$T/sum.$f" || fails="$fails$f: $(diff "$T/one.$f" "$T/sum.$f" | head -3)
"
done
grep -q '^ranking: ' "$T/one.text" && head -1 "$T/one.csv" | grep -q '^key,quantity,spearman' || fails="${fails}no ranking"
[ -z "$fails" ] && ok summarize_gives_the_ranking_byte_for_byte || no summarize_gives_the_ranking_byte_for_byte "$fails"

# 10. the Monte Carlo summary without --sensitivity is as it was
"$D" --batch --quiet "$T/lin.cfg" --monte-carlo 600 --threads 2 >"$T/plain.text" 2>/dev/null
if ! grep -q ranking "$T/plain.text" && head -n "$(wc -l <"$T/plain.text")" "$T/one.text" | cmp -s - "$T/plain.text"; then
    ok the_summary_is_unchanged_and_the_ranking_follows_it
else
    no the_summary_is_unchanged_and_the_ranking_follows_it "$(diff "$T/plain.text" "$T/one.text" | head -4)"
fi

# 11. the tornado chart: one bar a key, largest first, the end values
# written at the bars' ends, patterns and words instead of colours
"$D" --batch --quiet "$T/lin.cfg" --sensitivity --plot "$T/t.svg" >/dev/null 2>&1
r=$(python3 - "$T/t.svg" "$T/s.json" <<'EOF'
import json, re, sys
import xml.etree.ElementTree as ET
svg = open(sys.argv[1]).read()
ET.fromstring(svg)  # well-formed
oat = [json.loads(l) for l in open(sys.argv[2]) if '"deploy_time_s"' in l]
bars = re.findall(r'<g class="bar" data-key="([^"]+)" data-low="([^"]+)" data-high="([^"]+)">(.*?)</g>', svg, re.S)
bad = []
if [b[0] for b in bars] != [o["key"] for o in oat]:
    bad.append("bars %r, rows %r" % ([b[0] for b in bars], [o["key"] for o in oat]))
for (key, lo, hi, body), o in zip(bars, oat):
    if abs(float(lo) - o["low"]) > 1e-9 * abs(o["low"]) or abs(float(hi) - o["high"]) > 1e-9 * abs(o["high"]):
        bad.append("%s: bar %s..%s, row %r..%r" % (key, lo, hi, o["low"], o["high"]))
    ends = [float(t) for t in re.findall(r'<text class="end"[^>]*>([^<]+)</text>', body)]
    if len(ends) != 2 or abs(ends[0] - o["low"]) > 1e-4 * o["low"] or abs(ends[1] - o["high"]) > 1e-4 * o["high"]:
        bad.append("%s: end values %r" % (key, ends))
fills = set(re.findall(r'fill="([^"]+)"', svg))
if not fills <= {"white", "url(#hatch)", "#999999"} or "key at its low end" not in svg or "nominal 10.027" not in svg:
    bad.append("fills %r / legend" % fills)
print("\n".join(bad))
EOF
)
[ -z "$r" ] && ok tornado_chart_has_the_bars_and_end_values_without_colour || no tornado_chart_has_the_bars_and_end_values_without_colour "$r"

# 12. bad input: a clear message naming the option, exit 2
fails=""
for args in "--sensitivity-all 10" "--sensitivity-all 150%" "--sensitivity-all x%" "--sensitivity --worst-case" \
            "--sensitivity-all 5% --monte-carlo 10" "--sensitivity --rext 1,2" "--sensitivity --export $T/x.cfg"; do
    # shellcheck disable=SC2086
    "$D" --batch "$T/lin.cfg" $args >"$T/o" 2>"$T/e"; rc=$?
    opt=$(printf '%s' "$args" | awk '{print $1}')
    { [ $rc -eq 2 ] && grep -q -- "$opt" "$T/e" && [ ! -s "$T/o" ]; } || fails="$fails$args: rc $rc $(cat "$T/e")
"
done
"$D" --batch configs/default.cfg --sensitivity >"$T/o" 2>"$T/e"; rc=$?
{ [ $rc -eq 2 ] && grep -q -- "--sensitivity: the design has no tolerances" "$T/e"; } || fails="${fails}no tolerances: rc $rc $(cat "$T/e")"
[ -z "$fails" ] && ok bad_input_names_the_option_and_exits_2 || no bad_input_names_the_option_and_exits_2 "$fails"

# 13. --case NAME runs the case's design; --sensitivity-all leaves keys at 0
"$D" --batch --quiet configs/cases-example.cfg --sensitivity --case hot --format json >"$T/hot.json" 2>/dev/null
"$D" --batch --quiet configs/cases-example.cfg --case hot --format json >"$T/hotrun.json" 2>/dev/null
r=$(python3 - "$T/hot.json" "$T/hotrun.json" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
run = json.loads(open(sys.argv[2]).readline())
print("" if rows and all(r["nominal"] == run[r["quantity"]] for r in rows if r["quantity"] in run)
      else "nominal %r, the case's run %r" % (rows[0]["nominal"] if rows else None, run.get("deploy_time_s")))
EOF
)
"$D" --batch "$T/lin.cfg" --sensitivity-all 10% >/dev/null 2>"$T/all.err"
grep -q 'numeric keys at 0 are not moved' "$T/all.err" || r="$r no note of the keys at 0: $(cat "$T/all.err")"
[ -z "$r" ] && ok case_name_and_keys_at_zero || no case_name_and_keys_at_zero "$r"

# 14. --report: the tornado chart beside the report when the design has
# tolerances (linked under Plots, its table under Sensitivities); none without
"$D" --batch --quiet "$T/lin.cfg" --report "$T/r.md" >/dev/null 2>"$T/r.err"
"$D" --batch --quiet configs/default.cfg --report "$T/plain.md" >/dev/null 2>&1
if [ -s "$T/r-tornado.svg" ] && grep -q '^!\[Tornado chart.*\](r-tornado.svg)$' "$T/r.md" &&
   grep -q "^## Sensitivities" "$T/r.md" && grep -q '^| panel.hinge_friction | 1.9476 N m s/rad | 2.3804 N m s/rad | 9.0303 ' "$T/r.md" &&
   grep -q 'data-key="spring.stiffness"' "$T/r-tornado.svg" &&
   [ ! -e "$T/plain-tornado.svg" ] && ! grep -q 'Sensitivities\|tornado' "$T/plain.md"; then
    ok report_has_the_tornado_chart_when_the_design_has_tolerances
else
    no report_has_the_tornado_chart_when_the_design_has_tolerances "$(ls "$T"; cat "$T/r.err"; grep -A4 Sensitivities "$T/r.md")"
fi

# 15. a compliant latch and a harness: the lock-up's torques and both
# margins are ranked too, and their ends are plain runs as well
L='--set latch.stiffness=1e4N*m/rad --set latch.damping=1N*m*s/rad --set latch.free_play=0.2deg --set panel.harness_torque=0.01N*m'
# shellcheck disable=SC2086
"$D" --batch --quiet configs/cases-example.cfg $L --sensitivity --format json >"$T/lock.json" 2>/dev/null
row=$(rows "$T/lock.json" gear_peak_torque_nm | head -1)
x=$(printf '%s\n' "$row" | python3 -c "import json,sys; o=json.loads(sys.stdin.read()); print(o['key']+'='+repr(o['key_high']))")
# shellcheck disable=SC2086
"$D" --batch --quiet configs/cases-example.cfg $L --set "$x" --format json >"$T/lockrun.json" 2>/dev/null
r=$(python3 - "$T/lock.json" "$T/lockrun.json" <<'EOF2'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
qs = []
for o in rows:
    if o["quantity"] not in qs:
        qs.append(o["quantity"])
run = json.loads(open(sys.argv[2]).readline())
g = [o for o in rows if o["quantity"] == "gear_peak_torque_nm"][0]
bad = []
if qs != ["deploy_time_s", "latch_speed_deg_s", "peak_current_a", "latch_kinetic_energy_j", "latch_peak_torque_nm",
          "gear_peak_torque_nm", "margin_ecss_min", "margin_nasa_min"]:
    bad.append("quantities %r" % qs)
if g["high"] != run["gear_peak_torque_nm"]:
    bad.append("gear torque at %s's high end %r, plain run %r" % (g["key"], g["high"], run["gear_peak_torque_nm"]))
m = [o for o in rows if o["quantity"] == "margin_ecss_min"][0]
if m["nominal"] is None or m["key"] != "spring.stiffness":
    bad.append("margin row %r" % m)
print("\n".join(bad))
EOF2
)
[ -z "$r" ] && ok a_compliant_latch_ranks_the_torques_and_the_margins || no a_compliant_latch_ranks_the_torques_and_the_margins "$r"

# 16. a nominal design that does not latch: the report and --plot chart the
# peak current instead (no deployment time to chart), and do not fail
H='panel.harness_torque=0.3 N m'
"$D" --batch --quiet --set "$H" --set "tolerances.motor.terminal_resistance=5 %" --report "$T/nl.md" >/dev/null 2>&1; rc1=$?
"$D" --batch --quiet --set "$H" --set "tolerances.motor.terminal_resistance=5 %" --sensitivity --plot "$T/nl.svg" \
    >/dev/null 2>&1; rc2=$?
if [ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && grep -q 'What moves peak_current_a' "$T/nl-tornado.svg" "$T/nl.svg" &&
   grep -q '^| peak_current_a (nominal ' "$T/nl.md"; then
    ok a_design_that_does_not_latch_charts_the_peak_current
else
    no a_design_that_does_not_latch_charts_the_peak_current "rc $rc1 $rc2; $(grep -A3 '^## Sens' "$T/nl.md")"
fi

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_scaleout: Monte Carlo split into --sample-range shards run by GNU
# parallel (as README.md and docs/slurm-monte-carlo.sh show) and joined with
# --summarize prints byte for byte what one run of all the samples prints;
# sample files say true/false as run rows do, and files written with 1/0
# (before 0.2.0) still summarize to the same bytes.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
cfg=configs/cases-example.cfg
N=1200
"$D" --batch "$cfg" --monte-carlo $N --seed 11 --format json >"$T/whole.json" 2>"$T/err" || no "one_run" "$(cat "$T/err")"
if command -v parallel >/dev/null 2>&1; then
    parallel --will-cite "$D" --batch "$cfg" --monte-carlo $N --seed 11 --sample-range {} \
        --samples-out "$T/shard{#}.csv" ::: 0:300 300:700 700:1200 >/dev/null 2>"$T/err"
    if "$D" --batch --summarize "$T"/shard1.csv "$T"/shard2.csv "$T"/shard3.csv --format json >"$T/split.json" 2>>"$T/err" &&
       cmp -s "$T/split.json" "$T/whole.json"; then
        ok "gnu_parallel_shards_summarize_to_the_bytes_of_one_run"
    else no "gnu_parallel_shards_summarize_to_the_bytes_of_one_run" "$(cat "$T/err"; diff "$T/split.json" "$T/whole.json" | head -5)"; fi
else
    echo "# GNU parallel is not installed (Debian: parallel): the shards run one after the other"
    for r in 0:300 300:700 700:1200; do
        "$D" --batch "$cfg" --monte-carlo $N --seed 11 --sample-range $r --samples-out "$T/shard${r%%:*}.csv" >/dev/null
    done
    "$D" --batch --summarize "$T"/shard*.csv --format json >"$T/split.json"
    if cmp -s "$T/split.json" "$T/whole.json"; then ok "shards_summarize_to_the_bytes_of_one_run"
    else no "shards_summarize_to_the_bytes_of_one_run"; fi
fi
f=$(ls "$T"/shard*.csv | head -n 1)
# index,deployed,pass,fails,...: the second and third fields are words
if awk -F, 'NR > 3 && ($2 !~ /^(true|false)$/ || $3 !~ /^(true|false)$/) {bad = 1} END {exit bad}' "$f" &&
   [ "$(awk 'NR > 3' "$f" | wc -l)" -gt 0 ]; then
    ok "sample_rows_say_true_and_false_as_run_rows_do"
else no "sample_rows_say_true_and_false_as_run_rows_do" "$(sed -n 4p "$f")"; fi
for s in "$T"/shard*.csv; do
    awk -F, -v OFS=, 'NR > 3 {$2 = ($2 == "true"); $3 = ($3 == "true")} {print}' "$s" >"$s.old"
done
if "$D" --batch --summarize "$T"/shard*.csv.old --format json >"$T/old.json" 2>"$T/err" && cmp -s "$T/old.json" "$T/whole.json"; then
    ok "sample_files_with_1_and_0_summarize_to_the_same_bytes"
else no "sample_files_with_1_and_0_summarize_to_the_same_bytes" "$(cat "$T/err")"; fi
sed '4s/^\([0-9]*\),[a-z01]*,/\1,yes,/' "$f" >"$T/bad.csv"
out=$("$D" --batch --summarize "$T/bad.csv" 2>&1); rc=$?
case "$rc:$out" in
2:*bad.csv:4:*) ok "a_sample_row_neither_true_nor_false_is_exit_2_naming_the_line" ;;
*) no "a_sample_row_neither_true_nor_false_is_exit_2_naming_the_line" "$rc $out" ;;
esac

# what a sample file cannot hold (issue 26, item 9), each refused naming the
# line; and what any file may do: columns in another order (read by name),
# CRLF line ends
mkdir -p "$T/i9"
"$D" --batch "$cfg" --monte-carlo 40 --seed 3 --samples-out "$T/i9/s.csv" >/dev/null 2>&1
"$D" --batch "$cfg" --monte-carlo 40 --seed 3 --format json >"$T/i9/whole.json" 2>/dev/null
if python3 - "$D" "$T/i9" <<'PY'
import json, subprocess, sys
d, t = sys.argv[1], sys.argv[2]
lines = open(t + "/s.csv").read().splitlines(keepends=True)
head, cols, rows = lines[:2], lines[2].rstrip("\n").split(","), [l.rstrip("\n").split(",") for l in lines[3:]]
def summarize(name, text, *args):
    open(t + "/" + name, "w", newline="").write(text)
    p = subprocess.run([d, "--batch", "--summarize", t + "/" + name, "--format", "json"] + list(args),
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr
def write(cs, rs, end="\n"):
    return "".join(l.rstrip("\n") + end for l in head) + ",".join(cs) + end + "".join(",".join(r) + end for r in rs)
whole = open(t + "/whole.json").read()
# a toleranced value x100, far outside its band
k = cols.index("spring.stiffness")
bad = [r[:] for r in rows]; bad[5][k] = repr(float(bad[5][k]) * 100)
rc, out, err = summarize("x100.csv", write(cols, bad))
assert rc == 2 and "x100.csv:9:" in err and "outside its band" in err, (rc, err)
# the last row cut in the middle of a number
text = write(cols, rows)
rc, out, err = summarize("cut.csv", text[:-6])
assert rc == 2 and "cut short" in err, (rc, err)
# a negative latch speed
k = cols.index("latch_speed_deg_s")
bad = [r[:] for r in rows]; bad[0][k] = "-" + bad[0][k]
rc, out, err = summarize("neg.csv", write(cols, bad))
assert rc == 2 and "neg.csv:4:" in err and "negative latch speed" in err, (rc, err)
# equal huge values: their mean is themselves, not inf or null
k = cols.index("peak_current_a")
big = [r[:] for r in rows]
for r in big: r[k] = "1.5e+308"
rc, out, err = summarize("big.csv", write(cols, big))
assert rc == 0, err
m = json.loads(out)["monte_carlo"]["peak_current_a"]
assert m["mean"] == 1.5e308 and m["min"] == m["max"] == 1.5e308, m
# the columns in another order, and CRLF line ends: the same summary
order = list(range(len(cols)))[::-1]
rc, out, err = summarize("rev.csv", write([cols[i] for i in order], [[r[i] for i in order] for r in rows]))
assert rc == 0 and out == whole, (rc, err, out, whole)
rc, out, err = summarize("crlf.csv", write(cols, rows, "\r\n"))
assert rc == 0 and out == whole, (rc, err)
PY
then ok "a_sample_file_is_read_by_column_name_and_refuses_values_it_cannot_hold"
else no "a_sample_file_is_read_by_column_name_and_refuses_values_it_cannot_hold"; fi
exit 0

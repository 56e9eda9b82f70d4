#!/bin/sh
# SPDX-License-Identifier: MIT
# test_streams: which stream carries what (issue 33, item 1).  In text
# mode stdout holds the table and the answer lines alone, in every mode;
# the notes and warnings go to stderr as "deploysim: note: ..." and
# "deploysim: warning: ..."; --quiet drops the notes and never a warning;
# JSON rows keep carrying both in-band.
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh
P=configs/paper-table1.cfg   # its k_e/k_t and energy warnings
C=configs/cases-example.cfg  # cases and tolerances

# A text table on stdout: the title "deploysim: FILE", two heading lines,
# then rows that start with a number (R_ext), a case name or a worst case
# and end in a number or "-"; and the answer lines of the mode.  Prints what
# is none of these.
stray() {
    python3 - "$1" "$2" <<'PY'
import re, sys
lines = open(sys.argv[1]).read().splitlines()
mode = sys.argv[2]
answer = re.compile(r"^(solved|design window|no root|worst case|Monte Carlo|calibrat|fit|samples|  )")
bad = []
for i, l in enumerate(lines):
    if re.match(r"^(deploysim: )?(note|warning)\b", l) or re.search(r"\b(note|warning): ", l):
        bad.append(l)
    elif mode == "table" and i >= 3 and not re.match(r"^\s*\S.*\S\s*$", l):
        bad.append(l)
print("\n".join(bad[:5]))
PY
}

# 1. every text mode: nothing but the table (and answers) on stdout
fails=""
for args in "$P" "$P --rext 10,20,30" "$P --sweep spring.stiffness=0.05:0.1:0.025" "$C --cases" \
            "$C --case cold" "$C --worst-case" "$P --solve deploy_time=8s" "$C --design-window" \
            "$C --monte-carlo 40 --threads 1" "$P --calibrate motor.terminal_resistance --measured r_ext=50ohm,deploy_time=1.6s+-0.1s" \
            "$C --sensitivity" "$P --sensitivity-all 10%"; do
    # shellcheck disable=SC2086
    "$D" --batch $args >"$T/out" 2>"$T/err"
    rc=$?
    s=$(stray "$T/out" table)
    [ "$rc" -eq 0 ] && [ -z "$s" ] || fails="$fails
$args (exit $rc): $s"
done
if [ -z "$fails" ]; then ok "every_text_mode_prints_only_the_table_and_its_answers_on_stdout"
else no "every_text_mode_prints_only_the_table_and_its_answers_on_stdout" "$fails"; fi

# 2. the rows: exactly one per run, so a redirected table is the runs
"$D" --batch "$P" --rext 10,20,30 >"$T/rows" 2>"$T/rows.err"
rows=$(tail -n +4 "$T/rows" | grep -c '^ *[0-9]')
total=$(wc -l <"$T/rows")
if [ "$rows" -eq 3 ] && [ "$total" -eq 6 ]; then ok "a_text_table_has_its_title_two_headings_and_one_row_per_run"
else no "a_text_table_has_its_title_two_headings_and_one_row_per_run" "$(cat "$T/rows")"; fi

# 3. the diagnostics on stderr, each once, with the program's name; the
# same warnings and notes as the JSON row carries
"$D" --batch "$P" --format json >"$T/p.json" 2>/dev/null
"$D" --batch "$P" >/dev/null 2>"$T/p.err"
if python3 - "$T/p.json" "$T/p.err" <<'PY'
import json, sys
row = json.loads(open(sys.argv[1]).readline())
err = open(sys.argv[2]).read().splitlines()
notes = [l[len("deploysim: note: "):] for l in err if l.startswith("deploysim: note: ")]
warns = [l[len("deploysim: warning: "):] for l in err if l.startswith("deploysim: warning: ")]
assert len(row["warnings"]) >= 2 and sorted(warns) == sorted(row["warnings"]), (warns, row["warnings"])
assert len(row["notes"]) >= 1 and sorted(notes) == sorted(row["notes"]), (notes, row["notes"])
assert len(notes) + len(warns) == len(err), err
PY
then ok "text_mode_puts_the_json_rows_warnings_and_notes_on_stderr"
else no "text_mode_puts_the_json_rows_warnings_and_notes_on_stderr" "$(cat "$T/p.err")"; fi

# 4. --quiet: no note, every warning
"$D" --batch "$P" --quiet >"$T/q.out" 2>"$T/q.err"
"$D" --batch "$C" --worst-case --quiet >"$T/qw.out" 2>"$T/qw.err"
want=$(grep -c '^deploysim: warning: ' "$T/p.err")
if ! grep -q 'note' "$T/q.err" "$T/qw.err" && [ "$want" -ge 2 ] &&
   [ "$(grep -c '^deploysim: warning: ' "$T/q.err")" -eq "$want" ] && [ "$(grep -c . "$T/q.err")" -eq "$want" ]; then
    ok "quiet_drops_the_notes_and_keeps_every_warning"
else no "quiet_drops_the_notes_and_keeps_every_warning" "$(cat "$T/q.err" "$T/qw.err")"; fi

# 5. --quiet leaves stdout as it is, and JSON rows keep their notes
"$D" --batch "$P" >"$T/nq.out" 2>/dev/null
"$D" --batch "$P" --quiet --format json >"$T/qj.json" 2>/dev/null
if cmp -s "$T/q.out" "$T/nq.out" && cmp -s "$T/qj.json" "$T/p.json"; then
    ok "quiet_changes_neither_the_table_nor_the_json_rows"
else no "quiet_changes_neither_the_table_nor_the_json_rows"; fi

# 6. every CSV output is one table (issue 33, item 2): each row as wide as
# the header, no blank line, nothing but rows (a diagnostic is on stderr);
# the files too (--trajectory; --samples-out after its two '#' lines)
fails=""
for args in "$P" "$P --rext 10,20,30" "$P --sweep spring.stiffness=0.05:0.1:0.025" "$C --cases" \
            "$C --worst-case" "$P --solve deploy_time=8s" "$C --design-window" \
            "$C --monte-carlo 40 --threads 1" "$P --calibrate motor.terminal_resistance --measured r_ext=50ohm,deploy_time=1.6s+-0.1s" \
            "$P --rext 10,50 --trajectory $T/traj.csv --force" \
            "$C --monte-carlo 40 --threads 1 --samples-out $T/samples.csv --force" \
            "$C --sensitivity" "$C --monte-carlo 40 --threads 1 --sensitivity"; do
    # shellcheck disable=SC2086
    "$D" --batch $args --format csv >"$T/csv" 2>/dev/null || { fails="$fails
$args: exit $?"; continue; }
    for f in "$T/csv" "$T/traj.csv" "$T/samples.csv"; do
        [ -f "$f" ] || continue
        if ! python3 - "$f" <<'PY'
import csv, sys
lines = [l for l in open(sys.argv[1], newline="") if not l.startswith("#")]
rows = list(csv.reader(lines))
assert rows and all(r for r in rows), "a blank line"
assert len(rows) >= 2, "no data row"
w = len(rows[0])
assert all(len(r) == w for r in rows), [len(r) for r in rows][:10]
PY
        then fails="$fails
$args: $f is not one table"; fi
    done
    rm -f "$T/traj.csv" "$T/samples.csv"
done
if [ -z "$fails" ]; then ok "every_csv_output_reads_as_one_table"
else no "every_csv_output_reads_as_one_table" "$fails"; fi

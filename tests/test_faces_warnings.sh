#!/bin/sh
# SPDX-License-Identifier: MIT
# test_faces_warnings: every face shows the same warnings for the same
# design (issue 32, item 1).  configs/cases-example.cfg with k_e 1.25 x
# k_t: a design warning (k_e against k_t) and a run warning in every run
# (the energy balance).  The batch run, --cases, --worst-case, the Monte
# Carlo and the report each give the design's warning once, in the same
# words, and the run warning (the Monte Carlo as a count of its samples,
# which it used to leave out, and the report's Monte Carlo alike); the
# screen's are test_warning_codes'.
. tests/tap.sh
P=./deploysim
CFG=configs/cases-example.cfg
SET='motor.back_emf_constant=0.02 V s/rad'
W='motor.back_emf_constant (0.02 V s/rad) is 1.25 x motor.torque_constant (0.016 N m/A); in SI they are equal: check both against the datasheet'
face() { # NAME ARGS...: the face's warnings, one a line, into $T/NAME
    name=$1; shift
    "$P" --batch --quiet "$CFG" --set "$SET" "$@" 2>&1 >/dev/null | sed -n 's/^deploysim: warning: //p' >"$T/$name"
}
face batch
face cases --cases
face worst --worst-case
face mc --monte-carlo 40 --seed 1
"$P" --batch --quiet "$CFG" --set "$SET" --report "$T/r.md" >/dev/null 2>&1
sed -n '/^## Warnings/,/^## /s/^- //p' "$T/r.md" | sed 's/\\_/_/g' >"$T/report"
for f in batch cases worst mc report; do
    if [ "$(grep -cxF "$W" "$T/$f")" = 1 ]; then ok "the_${f}_face_gives_the_designs_warning_once_in_the_same_words"
    else no "the_${f}_face_gives_the_designs_warning_once_in_the_same_words" "$(cat "$T/$f")"; fi
    if grep -q 'the energy balance is off by' "$T/$f"; then ok "the_${f}_face_gives_the_runs_warning"
    else no "the_${f}_face_gives_the_runs_warning" "$(cat "$T/$f")"; fi
done
if grep -qx 'monte carlo: 40 of 40 samples (100 %): the energy balance is off by more than 1% of the spring energy (k_e and k_t disagree in SI) (the first: sample 0)' "$T/mc"
then ok "the_monte_carlo_counts_its_samples_with_each_run_warning"
else no "the_monte_carlo_counts_its_samples_with_each_run_warning" "$(cat "$T/mc")"; fi
# the report's Monte Carlo (2000 samples, seed 1) counts as --monte-carlo does
face mc2000 --monte-carlo 2000 --seed 1
if grep '^monte carlo: ' "$T/report" >"$T/report.mc" && [ -s "$T/report.mc" ] &&
   grep '^monte carlo: ' "$T/mc2000" | cmp -s - "$T/report.mc"; then
    ok "the_reports_monte_carlo_counts_its_run_warnings_as_the_batch_one"
else no "the_reports_monte_carlo_counts_its_run_warnings_as_the_batch_one" "$(cat "$T/report.mc" "$T/mc2000")"; fi
# the summary on stdout is what --summarize gives, warnings or not
"$P" --batch --quiet "$CFG" --set "$SET" --monte-carlo 40 --seed 1 --samples-out "$T/s.csv" >"$T/mc.out" 2>/dev/null
"$P" --batch --summarize "$T/s.csv" >"$T/sum.out" 2>"$T/sum.err"
if cmp -s "$T/mc.out" "$T/sum.out" && ! grep -q 'samples (' "$T/sum.err"; then
    ok "the_summary_stays_what_summarize_gives"
else no "the_summary_stays_what_summarize_gives" "$(diff "$T/mc.out" "$T/sum.out"; cat "$T/sum.err")"; fi

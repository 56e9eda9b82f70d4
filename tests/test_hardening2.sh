#!/bin/sh
# SPDX-License-Identifier: MIT
# test_hardening2: what the second fuzzing campaign found (issue 21): outputs
# that are one file across every kind of output, temporary files left by
# signals, exit statuses, messages.  Prints "ok N - name" or "not ok N - name"
# per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
case $D in /*) ;; *) D=$(pwd)/$D ;; esac
C=$(pwd)/configs
SIGMID="python3 $(pwd)/tests/sigmid.py"
. tests/tap.sh
# no temporary files (NAME.XXXXXX) left in $T
no_temp() { [ -z "$(ls "$T" | grep -E '\.[A-Za-z0-9]{6}$')" ]; }
# the folder $T holds exactly the files named (sorted), e.g. only "keep"
holds() { [ "$(ls "$T" | tr '\n' ' ')" = "$1" ]; }

# -- 2: every output of one command against every other, by file ---------------------
# (spelled differently; each pair refused with exit 2 naming both options, nothing written)
pair() { # NAME EXPECT-IN-MESSAGE ARGS...
    name=$1; want=$2; shift 2
    rm -rf "$T"/*; mkdir "$T/sub"; : >"$T/keep"
    (cd "$T" && "$D" --batch "$@" >/dev/null 2>err); rc=$?
    msg=$(cat "$T/err"); rm -f "$T/err"
    if [ $rc -eq 2 ] && printf '%s' "$msg" | grep -q -- "$want" && holds "keep sub "; then ok "$name"
    else no "$name" "rc=$rc: $msg; left: $(ls "$T" | tr '\n' ' ')"; fi
}
pair "export_and_report_as_one_new_file_are_refused_even_with_force" \
    "--export ./r.md and --report r.md name the same file; nothing written" --export ./r.md --report r.md --force
pair "plot_and_report_as_one_new_file_are_refused" \
    "--plot ./r.md and --report r.md name the same file" --plot ./r.md --report r.md
pair "plot_and_the_reports_figure_are_refused" \
    "--plot sub/../r-deployment.svg and --report r.md's figure r-deployment.svg" --plot sub/../r-deployment.svg --report r.md
pair "trajectory_and_the_reports_margins_figure_are_refused" \
    "--trajectory ./r-margins.svg and --report r.md's figure r-margins.svg" --trajectory ./r-margins.svg --report r.md
pair "trajectory_and_plot_are_refused" "--trajectory sub/../p.svg and --plot p.svg" --trajectory sub/../p.svg --plot p.svg
pair "calibration_export_and_the_reports_figure_are_refused" "--export ./c-deployment.svg and --report c.md's figure" \
    --calibrate gearbox.backdrive_efficiency --measured deploy_time=2s --export ./c-deployment.svg --report c.md
pair "calibration_export_and_plot_are_refused" "--export ./c.cfg and --plot c.cfg" \
    --calibrate gearbox.backdrive_efficiency --measured deploy_time=2s --export ./c.cfg --plot c.cfg
# an existing file reached through a link: one file by device and inode
rm -rf "$T"/*; echo keep >"$T/real.md"; ln -s real.md "$T/alias.md"
(cd "$T" && "$D" --batch --force --plot alias.md --report real.md >/dev/null 2>err); rc=$?
check "plot_through_a_link_to_the_existing_report_is_refused_with_force_and_the_file_kept" \
    sh -c "[ $rc -eq 2 ] && [ \"\$(cat '$T/real.md')\" = keep ] && grep -q 'name the same file' '$T/err'"
rm -rf "$T"/*
(cd "$T" && "$D" --batch --export e.cfg --trajectory t.csv --plot p.svg --report r.md >/dev/null 2>err); rc=$?
check "distinct_outputs_are_all_written" \
    sh -c "[ $rc -eq 0 ] && [ -s '$T/e.cfg' ] && [ -s '$T/t.csv' ] && [ -s '$T/p.svg' ] && [ -s '$T/r.md' ] &&
           [ -s '$T/r-deployment.svg' ]"
rm -rf "$T"/*

# -- 3: a signal during any output leaves no temporary file ---------------------------
# (tests/sigmid.py stops the program as soon as a NAME.XXXXXX file exists, sends
# the signal, and lists what is left)
sigcheck() { # NAME SIGNAL ARGS...
    name=$1; sig=$2; shift 2
    rm -rf "$T"/*
    res=$($SIGMID "$T" $sig -- "$D" --batch "$@" 2>&1)
    # killed by it, or (SIGINT, SIGTERM, SIGHUP: progress.h) stopped cleanly
    # with 128 + its number
    case $sig in INT) st=130 ;; TERM) st=143 ;; HUP) st=129 ;; *) st=none ;; esac
    case $res in
    "caught=1 signal=$sig left=" | "caught=1 status=$st left=") ok "$name" ;;
    *) no "$name" "$res" ;;
    esac
}
REPORT="$C/cases-example.cfg --report r.md --plot p.svg --export e.cfg"
for sig in INT TERM HUP QUIT; do
    sigcheck "sig${sig}_during_a_report_and_plot_leaves_no_temporary_file" $sig $REPORT
done
for sig in QUIT TERM HUP; do
    sigcheck "sig${sig}_during_a_trajectory_leaves_no_temporary_file" $sig --rext 1:100*30 --trajectory t.csv
    sigcheck "sig${sig}_during_samples_out_leaves_no_temporary_file" $sig \
        "$C/cases-example.cfg" --monte-carlo 20000 --threads 2 --samples-out s.csv
done
# Ctrl-C during a batch run: progress.c's handler stops the runs cleanly (130)
sigcheck "sigINT_during_a_trajectory_exits_130_and_leaves_no_temporary_file" INT --rext 1:100*30 --trajectory t.csv
# nohup: an ignored SIGHUP stays ignored, the run finishes and writes its file
rm -rf "$T"/*
res=$($SIGMID "$T" HUP --ignore-hup -- "$D" --batch --rext 1:100*30 --trajectory t.csv 2>&1)
check "an_ignored_sighup_stays_ignored_and_the_trajectory_is_written" \
    sh -c "[ '$res' = 'caught=1 status=0 left=' ] && [ \$(wc -l <'$T/t.csv') -gt 1000 ]"
rm -rf "$T"/*

# -- 6: exit statuses: every run a solver failure is 1 in every mode -----------------
FAIL="--set simulation.max_steps=10 --set simulation.solver=rodas4"
for mode in "" "--solve deploy_time=1s" "$C/cases-example.cfg --design-window" "--plot p.svg" "--report r.md" \
            "$C/cases-example.cfg --worst-case" "$C/cases-example.cfg --monte-carlo 10" "--sweep spring.stiffness=1:2*2" \
            "$C/cases-example.cfg --cases" "--calibrate gearbox.backdrive_efficiency --measured deploy_time=2s"; do
    rm -rf "$T"/*
    (cd "$T" && "$D" --batch $FAIL $mode >/dev/null 2>err); rc=$?
    name=$(printf '%s' "${mode:-plain}" | sed 's|[^ ]*/||; s/=.*//; s/^--//; s/ --*/_/g; s/[^a-z_]/_/g')
    check "every_run_failing_in_the_solver_is_exit_1_in_${name}" \
        sh -c "[ $rc -eq 1 ] && grep -q 'step limit' '$T/err' && [ \"\$(ls '$T')\" = err ]"
done
rm -rf "$T"/*
# a failed write to stdout: non-zero, and no file is committed beside results not written
for a in --help --version --print-man-files --print-man-keys --print-man-quantities; do
    "$D" $a >/dev/full 2>"$T/err"; rc=$?
    check "${a#--}_into_a_full_disk_is_exit_2" \
        sh -c "[ $rc -eq 2 ] && grep -q '^deploysim: cannot write to standard output: ' '$T/err'"
done
# the same write error reads the same, however long the output (--help's
# failed while printing, --version's only at the end)
for a in --help --version --print-man-files --print-man-keys --print-man-quantities; do "$D" $a >/dev/full 2>>"$T/errs"; done
check "a_full_disk_reads_the_same_for_every_informational_option" sh -c \
    "[ \$(sort -u '$T/errs' | wc -l) -eq 1 ] && grep -q 'No space left on device' '$T/errs'"
rm -f "$T/err" "$T/errs"
full() { # NAME ARGS...: run into /dev/full in $T; nothing is left there
    name=$1; shift
    (cd "$T" && "$D" --batch "$@" >/dev/full 2>../err.$$); rc=$?
    if [ $rc -eq 2 ] && grep -q 'cannot write the results' "$T/../err.$$" && [ -z "$(ls "$T")" ]; then ok "$name"
    else no "$name" "rc=$rc $(cat "$T/../err.$$"); left: $(ls "$T" | tr '\n' ' ')"; fi
    rm -f "$T/../err.$$"; rm -rf "$T"/*
}
full "results_into_a_full_disk_commit_no_export_trajectory_plot_or_report" \
    --export e.cfg --trajectory t.csv --plot p.svg --report r.md
full "a_monte_carlo_summary_into_a_full_disk_commits_no_samples_file" \
    "$C/cases-example.cfg" --monte-carlo 20 --samples-out s.csv
full "a_calibration_into_a_full_disk_commits_no_export_or_plot" \
    --calibrate gearbox.backdrive_efficiency --measured deploy_time=9s --export e.cfg --plot p.svg

# -- 8: messages ------------------------------------------------------------------------
if tsan; then skip "an_svg_that_cannot_be_written_is_named" "ThreadSanitizer under ulimit -f"; else
(cd "$T" && ulimit -f 8 && "$D" --batch --plot p.svg >/dev/null 2>err); rc=$?
check "an_svg_that_cannot_be_written_is_named" \
    sh -c "[ $rc -eq 2 ] && grep -q '^deploysim: p.svg: cannot write the SVG: File too large' '$T/err' && [ \"\$(ls '$T')\" = err ]"
fi
rm -rf "$T"/*
printf 't_s,theta_deg\n0,0\n0.5,1\0002\n' >"$T/nul.csv"
"$D" --batch --calibrate gearbox.backdrive_efficiency --measured-trajectory "$T/nul.csv" >"$T/out" 2>"$T/err"; rc=$?
check "a_nul_byte_in_a_measured_trajectory_has_its_own_message" \
    sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'nul.csv:3: a NUL byte' '$T/err'"
for r in '1e-310:1*4' '1e-310:1e300*4' '0:1e308:1e307'; do
    "$D" --batch --rext "$r" --format json >"$T/out" 2>"$T/err"; rc=$?
    # a log range whose ends' ratio overflows is valid (all four values finite, in order)
    if [ "$r" = '1e-310:1*4' ]; then
        check "the_range_${r}_runs_four_finite_ordered_values" python3 -c '
import json, math, sys
v = [json.loads(l)["r_ext_ohm"] for l in open(sys.argv[1]) if l.startswith("{\"r_ext_ohm\"")]
assert len(v) == 4 and v == sorted(v) and v[0] == 1e-310 and v[-1] == 1, v
# evenly spaced in log: log10 at -310, -310 + 310/3, ...
assert all(abs(math.log10(x) - (-310 + 310 * k / 3)) < 1e-9 for k, x in enumerate(v)), v
' "$T/out"
    else
        check "the_range_${r}_is_refused_before_any_run" \
            sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -qF -- '--rext $r: circuit.external_resistance: value' '$T/err'"
    fi
done

# -- 9: libconfig's leak at a string: exit 2 under the sanitizer, no report, no LSAN_OPTIONS --
k=0
for text in 'motor = { name "abc"; };' 'spring = { stiffness = 1 "x"; };' 'cases = { cold = { "x" }; };' \
            'motor = { source = "a" "b"; }; "c"'; do
    k=$((k + 1))
    printf '@include "%s/default.cfg"\n%s\n' "$C" "$text" >"$T/leak.cfg"
    "$D" --batch "$T/leak.cfg" >/dev/null 2>"$T/err"; rc=$?
    check "a_syntax_error_at_a_string_is_exit_2_without_a_leak_$k" \
        sh -c "[ $rc -eq 2 ] && grep -q '^deploysim: $T/leak.cfg:2: syntax error\$' '$T/err' && ! grep -q Sanitizer '$T/err'"
done
rm -f "$T/leak.cfg" "$T/err"

exit 0

#!/bin/sh
# test_hardening: what a fuzzing campaign found (issue 12): outputs that are
# one file, racing writers, symbolic links, closed pipes and the file size
# limit, oversized and pathological designs, loose command-line edges.
# Prints "ok N - name" or "not ok N - name" per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
case $D in /*) ;; *) D=$(pwd)/$D ;; esac
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
n=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
no() { n=$((n + 1)); echo "not ok $n - $1"; [ -n "$2" ] && printf '%s\n' "$2" | sed 's/^/#   /'; }
check() { name=$1; shift; if "$@"; then ok "$name"; else no "$name"; fi; }
# no temporary files (NAME.XXXXXX) left in $T
no_temp() { [ -z "$(ls "$T" | grep -E '\.[A-Za-z0-9]{6}$')" ]; }

# -- 2: outputs compared by file, not by name ------------------------------------
(cd "$T" && "$D" --batch --rext 30 --export out.cfg --trajectory ./out.cfg >/dev/null 2>err); rc=$?
check "export_and_trajectory_naming_one_new_file_differently_are_refused" \
    sh -c "[ $rc -eq 2 ] && [ ! -e '$T/out.cfg' ] && grep -q 'name the same file' '$T/err'"
"$D" --batch --export "$T/real.cfg" >/dev/null 2>&1
ln -s real.cfg "$T/alias.cfg"
"$D" --batch --force --export "$T/real.cfg" --trajectory "$T/alias.cfg" >/dev/null 2>"$T/err"; rc=$?
check "outputs_that_are_one_file_through_a_link_are_refused_even_with_force" \
    sh -c "[ $rc -eq 2 ] && grep -q '^# deploysim design' '$T/real.cfg' && grep -q 'name the same file' '$T/err'"
rm -f "$T/real.cfg" "$T/alias.cfg"

# -- 3: racing writers of one new file: exactly one wins ---------------------------
for k in 1 2 3 4 5 6; do
    ("$D" --batch --export "$T/race.cfg" >/dev/null 2>"$T/race.err$k"; echo $? >"$T/race.rc$k") &
done
wait
wins=$(cat "$T"/race.rc* | grep -c '^0$'); losses=$(cat "$T"/race.rc* | grep -c '^2$')
check "concurrent_exports_to_one_new_file_one_wins_the_others_exit_2" \
    sh -c "[ $wins -eq 1 ] && [ $losses -eq 5 ] && grep -q '^# deploysim design' '$T/race.cfg'"
rm -f "$T"/race.*
check "concurrent_exports_leave_no_temporary_file" no_temp

# -- 8: symbolic links and the program's own outputs -------------------------------
ln -s nowhere "$T/dangling.cfg"; ln -s loop2 "$T/loop1"; ln -s loop1 "$T/loop2"
"$D" --batch --export "$T/dangling.cfg" >/dev/null 2>"$T/err"; rc=$?
check "export_to_a_dangling_link_without_force_is_refused" \
    sh -c "[ $rc -eq 2 ] && [ -L '$T/dangling.cfg' ] && [ ! -e '$T/nowhere' ] && grep -q 'exists' '$T/err'"
"$D" --batch --trajectory "$T/loop1" >/dev/null 2>"$T/err"; rc=$?
check "trajectory_to_a_link_loop_without_force_is_refused" \
    sh -c "[ $rc -eq 2 ] && [ -L '$T/loop1' ] && grep -q 'symbolic link loop' '$T/err'"
rm -f "$T/dangling.cfg" "$T/loop1" "$T/loop2"
"$D" --batch --trajectory /dev/stdout --force >"$T/so.txt" 2>"$T/err"; rc=$?
check "trajectory_onto_the_programs_own_stdout_is_refused_even_with_force" \
    sh -c "[ $rc -eq 2 ] && grep -q 'own standard output' '$T/err'"
rm -f "$T/so.txt"

# -- 7: a closed pipe, the file size limit: the error path cleans up ------------------
R=$(seq -s, 0 2 126)
{ "$D" --batch --rext "$R" --format json --trajectory "$T/pipe.csv" 2>"$T/err"; echo $? >"$T/rc"; } | head -c 10 >/dev/null
rc=$(cat "$T/rc"); rm -f "$T/rc"
check "results_into_a_closed_pipe_are_exit_2_and_leave_no_temporary_file" \
    sh -c "[ $rc -eq 2 ] && [ ! -e '$T/pipe.csv' ] && grep -q 'Broken pipe' '$T/err'"
check "a_closed_pipe_leaves_no_temporary_file" no_temp
(ulimit -f 16; "$D" --batch --trajectory "$T/big.csv" --trajectory-dt 1e-5 >/dev/null 2>"$T/err"); rc=$?
check "a_trajectory_past_the_file_size_limit_is_exit_2_and_leaves_nothing" \
    sh -c "[ $rc -eq 2 ] && [ ! -e '$T/big.csv' ] && grep -q 'File too large' '$T/err'"
check "the_file_size_limit_leaves_no_temporary_file" no_temp
exit 0

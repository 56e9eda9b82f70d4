#!/bin/sh
# SPDX-License-Identifier: MIT
# The test runner behind make check: one test at a time, so that make runs
# them in parallel (make -j2 check) and runs any one (make check
# TESTS=test_latch.sh), then the summary.
#   run.sh one BUILD PROGRAM TEST   run TEST (a program of BUILD/tests, or
#       tests/TEST.sh), print its result lines at once, keep its whole
#       output in BUILD/check/TEST.log and "PASSED FAILED SECONDS" in
#       TEST.res
#   run.sh summary BUILD TEST ...   each failing test's name and the lines
#       that explain its failures, then "N passed, N failed" (exit 1 on any
#       failure, or on a test that left no result)
# A test that exits non-zero with no failing check counts one failure (a
# crash); a hang is one too: each test has 600 s.
mode=$1; build=$2
case "$mode" in
one)
    prog=$3; t=$4
    export DEPLOYSIM="$(cd "$(dirname "$prog")" && pwd)/$(basename "$prog")"
    export DEPLOYSIM_BUILD="$build"   # tests/test_fuzz.sh runs $build/fuzz/fuzz_*
    mkdir -p "$build/check"
    # the tests' python3 is Debian's, which make check installs: a shim
    # first on PATH (pyenv's costs 0.3 s a start, the tests start it
    # hundreds of times) is passed over
    if [ -x /usr/bin/python3 ]; then
        mkdir -p "$build/check/bin"
        [ -e "$build/check/bin/python3" ] || ln -s /usr/bin/python3 "$build/check/bin/python3" 2>/dev/null
        PATH="$(cd "$build/check/bin" && pwd):$PATH"; export PATH
    fi
    log="$build/check/$t.log"
    t0=$(date +%s.%N)
    case "$t" in
    *.sh) timeout 600 sh "tests/$t" >"$log" 2>&1; rc=$?
          p=$(grep -c '^ok ' "$log"); f=$(grep -c '^not ok ' "$log")
          shown=$(sed "s|^|$t: |" "$log") ;;
    *)    timeout 600 "$build/tests/$t" >"$log" 2>&1; rc=$?
          p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
          f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
          shown=$(grep -E '^\[ +(OK|FAILED|PASSED|  ERROR) +\]|^\[ (ERROR|SKIPPED) ' "$log" | sed "s/^/$t: /") ;;
    esac
    p=${p:-0}; f=${f:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1; shown="$shown
$t: exit status $rc with no failing check (a crash, or 124: a hang)"
    fi
    printf '%s\n' "$shown"
    echo "$p $f $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')" >"$build/check/$t.res"
    ;;
summary)
    shift 2
    passed=0; failed=0; broken=""
    for t in "$@"; do
        res="$build/check/$t.res"; log="$build/check/$t.log"
        if [ ! -s "$res" ]; then
            echo "== $t left no result (no such test, or it was not run)"
            broken="$broken $t"; failed=$((failed + 1)); continue
        fi
        read -r p f _ <"$res"
        passed=$((passed + p)); failed=$((failed + f))
        [ "$f" -eq 0 ] && continue
        broken="$broken $t"
        # the lines that explain it: TAP's "not ok" and its "#" lines,
        # cmocka's failures with the lines before them, or the last lines
        echo "== $t failed ($log):"
        case "$t" in
        *.sh) awk '/^not ok /{s=1; print; next} s && /^#/{print; next} {s=0}' "$log" | head -n 60 ;;
        *)    grep -B 4 -E '^\[  (FAILED|ERROR) ' "$log" | grep -v '^\[ RUN' | head -n 60 ;;
        esac
        grep -qE '^not ok |^\[  FAILED  \]' "$log" || tail -n 20 "$log"
    done
    # the slowest five (what make -j2 check's time is made of)
    for t in "$@"; do
        [ -s "$build/check/$t.res" ] && echo "$(cut -d' ' -f3 "$build/check/$t.res") $t"
    done | sort -rn | head -n 5 | awk '{ s = s sep $2 " " $1 " s"; sep = ", " } END { if (s != "") print "slowest: " s }'
    [ -n "$broken" ] && echo "failing:$broken"
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
    ;;
*)
    echo "usage: run.sh one BUILD PROGRAM TEST | run.sh summary BUILD TEST ..." >&2
    exit 2 ;;
esac

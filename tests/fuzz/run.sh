#!/bin/sh
# SPDX-License-Identifier: MIT
# make fuzz: run each libFuzzer target for SECONDS, one after the other,
# on its corpus (kept in BUILD/corpus/TARGET) with the seeds and the kept
# regression inputs; every crash, timeout or out-of-memory input found is
# copied into tests/fuzz/regressions/TARGET/, which make check replays.
#   usage: run.sh BUILD SECONDS TARGET...
build=$1; seconds=$2; shift 2
# no LSAN_OPTIONS: the one leak suppressed (libconfig 1.5's at a syntax
# error at a string) is built into the targets (src/design_read.c)
found=0
for t in "$@"; do
    case $t in
    units)  seeds="tests/fuzz/seeds/units" ;;
    design) seeds="configs configs/motors configs/gearheads configs/panels" ;;
    set)    seeds="tests/fuzz/seeds/set" ;;
    cli)    seeds="tests/fuzz/seeds/cli" ;;
    *)      seeds="tests/fuzz/seeds/$t" ;;
    esac
    corpus="$build/corpus/$t"; art="$build/artifacts/$t"
    mkdir -p "$corpus" "$art" "tests/fuzz/regressions/$t"
    echo "== fuzz_$t for $seconds s"
    "$build/fuzz_$t" "$corpus" $seeds "tests/fuzz/regressions/$t" \
        -dict="$build/deploysim.dict" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len=8192 -artifact_prefix="$art/" -print_final_stats=1 2>"$build/fuzz_$t.log"
    rc=$?; here=0
    grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb)' "$build/fuzz_$t.log"
    for a in "$art"/crash-* "$art"/timeout-* "$art"/oom-* "$art"/leak-* "$art"/slow-unit-*; do
        [ -e "$a" ] || continue
        cp "$a" "tests/fuzz/regressions/$t/" && rm -f "$a"
        echo "fuzz_$t: found $(basename "$a"): kept as tests/fuzz/regressions/$t/$(basename "$a")"
        found=1; here=1
    done
    if [ "$rc" -ne 0 ] && [ "$here" -eq 0 ]; then
        tail -n 30 "$build/fuzz_$t.log"; found=1
    fi
done
[ "$found" -eq 0 ] && echo "fuzz: nothing found"
[ "$found" -eq 0 ]

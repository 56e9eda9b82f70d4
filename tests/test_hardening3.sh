#!/bin/sh
# SPDX-License-Identifier: MIT
# test_hardening3: what the third fuzzing and fault-injection campaign found
# (issue 30), one section an item.  Prints "ok N - name" or "not ok N - name"
# per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
case $D in /*) ;; *) D=$(pwd)/$D ;; esac
C=$(pwd)/configs
. tests/tap.sh

# (the sections, by item of issue 30, go here, each ending with a blank line)

# item 8: a reader that goes away stops deploysim quietly: no message, the
# status of a SIGPIPE death (141), no temporary file left (text, JSON, CSV,
# --sweep; --trajectory and --monte-carlo's --samples-out beside the pipe)
# (READER: head -n 2, or true for a reader gone before the first write)
pipe_quiet() {
    what=$1
    reader=$2
    shift 2
    rm -f "$T/err" "$T/rc"
    { "$D" "$@" 2>"$T/err"; echo $? >"$T/rc"; } | $reader >/dev/null
    rc=$(cat "$T/rc")
    left=$(ls -A "$T" | grep -v '^err$' | grep -v '^rc$')
    if [ "$rc" = 141 ] && [ ! -s "$T/err" ] && [ -z "$left" ]; then
        ok "item 8: $what to a closed pipe: quiet, status 141, no file left"
    else
        no "item 8: $what to a closed pipe: quiet, status 141, no file left" \
            "status $rc; stderr: $(head -c 300 "$T/err"); files left: $left"
    fi
}
pipe_quiet "--rext text" "head -n 2" --batch --rext 0:100:0.01
pipe_quiet "--rext json" "head -n 2" --batch --rext 0:100:0.01 --format json
pipe_quiet "--rext csv" "head -n 2" --batch --rext 0:100:0.01 --format csv
pipe_quiet "--sweep" "head -n 2" --batch --sweep panel.inertia=0.05:0.5:0.0001 --rext 50
pipe_quiet "--rext with --trajectory" "head -n 2" --batch --rext 0:100:0.01 --format csv \
    --trajectory "$T/tr.csv"
pipe_quiet "--monte-carlo json" true --batch "$C/cases-example.cfg" --monte-carlo 2000 --seed 1 --threads 1 \
    --format json --samples-out "$T/mc.csv"

# item 9: from:to:step gives the decimals the user wrote (the nearest double
# to 0.06, not 0.060000000000000005), in runs and output, with a unit too
# (the --rext ranges' values: tests/test_study.c, as the output rounds R_ext)
inertia_sweep() {
    got=$("$D" --batch --sweep "panel.inertia=$1" --rext 50 --format json 2>&1 |
        sed -n 's/.*"panel.inertia":\([^,}]*\).*/\1/p' | tr '\n' ' ')
    if [ "$got" = "0.05 0.06 0.07 0.08 0.09 0.1 " ]; then
        ok "item 9: --sweep panel.inertia=$1 runs 0.05 .. 0.1 kg m^2 as written"
    else
        no "item 9: --sweep panel.inertia=$1 runs 0.05 .. 0.1 kg m^2 as written" "got: $got"
    fi
}
inertia_sweep 0.05:0.1:0.01
inertia_sweep '50:100:10 g*m^2'

exit 0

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

exit 0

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

# item 4: --plot/--report refuse an existing file, and --rext beyond 64
# values, before the first run: nothing on stdout, exit 2, the option named
L65=$(seq -s, 0 64)
: >"$T/taken.svg"
"$D" --batch "$C/default.cfg" --rext 0,10,20 --plot "$T/taken.svg" >"$T/4a.out" 2>"$T/4a.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/4a.out" ] && grep -q -- "--plot $T/taken.svg: exists" "$T/4a.err"; then
    ok "item 4: --plot on an existing file is refused before any run"
else
    no "item 4: --plot on an existing file is refused before any run" "exit $rc; $(head -c 300 "$T/4a.out"; cat "$T/4a.err")"
fi
: >"$T/r-deployment.svg"
"$D" --batch "$C/default.cfg" --report "$T/r.md" >"$T/4b.out" 2>"$T/4b.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/4b.out" ] && grep -q -- "--report .*r-deployment.svg: exists" "$T/4b.err" \
    && [ ! -e "$T/r.md" ]; then
    ok "item 4: --report with its figure's file taken is refused before any run"
else
    no "item 4: --report with its figure's file taken is refused before any run" "exit $rc; $(head -c 300 "$T/4b.out"; cat "$T/4b.err")"
fi
"$D" --batch "$C/default.cfg" --rext "$L65" --plot "$T/new.svg" >"$T/4c.out" 2>"$T/4c.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/4c.out" ] && grep -q -- "--rext: at most 64 values" "$T/4c.err" && [ ! -e "$T/new.svg" ]; then
    ok "item 4: 65 --rext values with --plot are refused before any run"
else
    no "item 4: 65 --rext values with --plot are refused before any run" "exit $rc; $(head -c 300 "$T/4c.out"; cat "$T/4c.err")"
fi
"$D" --calibrate gearbox.backdrive_efficiency --measured 'deploy_time=10s' --export "$T/taken.svg" \
    >"$T/4d.out" 2>"$T/4d.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/4d.out" ] && grep -q "taken.svg: exists" "$T/4d.err"; then
    ok "item 4: --calibrate refuses an existing --export file before the fit"
else
    no "item 4: --calibrate refuses an existing --export file before the fit" "exit $rc; $(head -c 300 "$T/4d.out"; cat "$T/4d.err")"
fi

exit 0

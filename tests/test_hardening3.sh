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

# item 7: a subnormal efficiency refused at its key; --trajectory-dt alone
# refused; a too-long XDG_STATE_HOME refused by the screen, naming it; the
# k_e/k_t warning's ratio never cut
sed 's/^  efficiency = 1; .*/  efficiency = 1e-310;/' "$C/paper-table1.cfg" >"$T/sub.cfg"
line=$(grep -n '^  efficiency = 1e-310;' "$T/sub.cfg" | cut -d: -f1)
"$D" --batch "$T/sub.cfg" >"$T/7a.out" 2>"$T/7a.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/7a.out" ] && grep -q "sub.cfg:$line: gearbox.efficiency: 1e-310 is out of range" "$T/7a.err"; then
    ok "item 7: a subnormal efficiency is refused at its key"
else
    no "item 7: a subnormal efficiency is refused at its key" "exit $rc; $(cat "$T/7a.err")"
fi
"$D" --batch "$C/default.cfg" --trajectory-dt 0.1 >"$T/7b.out" 2>"$T/7b.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/7b.out" ] && grep -q -- "--trajectory-dt goes with --trajectory" "$T/7b.err"; then
    ok "item 7: --trajectory-dt without --trajectory is refused"
else
    no "item 7: --trajectory-dt without --trajectory is refused" "exit $rc; $(cat "$T/7b.err")"
fi
long=$T/$(printf '%0*d' $((895 - ${#T} - 1)) 0)
HOME=$T XDG_STATE_HOME=$long timeout 20 script -qec "'$D' '$C/default.cfg' 2>'$T/7c.err'; echo \$? >'$T/7c.rc'" /dev/null \
    </dev/null >/dev/null 2>&1
rc=$(cat "$T/7c.rc" 2>/dev/null)
if [ ${#long} -eq 895 ] && [ "$rc" = 2 ] && grep -q "XDG_STATE_HOME: 895 characters" "$T/7c.err"; then
    ok "item 7: an XDG_STATE_HOME too long for the recovery file is refused, naming it"
else
    no "item 7: an XDG_STATE_HOME too long for the recovery file is refused, naming it" "exit ${rc:-none (timeout)}; $(cat "$T/7c.err" 2>/dev/null)"
fi
"$D" --batch "$C/default.cfg" --set "motor.torque_constant=1e-290 N m/A" >"$T/7d.out" 2>&1
if grep -q "back_emf_constant (0.01604 V s/rad) is 1.6e+288 x motor.torque_constant" "$T/7d.out"; then
    ok "item 7: the k_e/k_t warning gives a huge ratio whole"
else
    no "item 7: the k_e/k_t warning gives a huge ratio whole" "$(grep back_emf "$T/7d.out" | cut -c1-200)"
fi

exit 0

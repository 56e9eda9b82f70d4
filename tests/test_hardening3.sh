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

exit 0

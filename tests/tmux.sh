# SPDX-License-Identifier: MIT
# tests/tmux.sh: the screen tests' terminal, sourced by tests/test_e2e*.sh
# after they set T (a private temporary folder) and S (the session).
#
# - Each test runs its own tmux server: a socket of its own (-L) in its own
#   TMUX_TMPDIR, started once and kept up by a session that only sleeps, so
#   that a session killed between checks never takes the server down while
#   the next one starts (the "no server running" race on a loaded machine).
# - Waits are for the change a key makes, never for time: wait_for polls the
#   screen until it matches; key_wait captures the screen, sends the keys and
#   waits until the screen differs from the one before them and passes a
#   check.  The only limit is a guard against a hang (SCREEN_GUARD seconds,
#   120 by default), never a bet on how fast the machine is.
export TMUX_TMPDIR="$T"
SCREEN_SOCK="ds-$$"
SCREEN_GUARD=${SCREEN_GUARD:-120}
tmux() { command tmux -L "$SCREEN_SOCK" -f /dev/null "$@"; }
tmux new-session -d -s keep -x 20 -y 5 "sleep 100000"
screen_cleanup() { tmux kill-server >/dev/null 2>&1; rm -rf "$T"; }
trap screen_cleanup EXIT
screen() { tmux capture-pane -p -t "$S"; }
# seconds since the epoch (the hang guard's clock)
now_s() { date +%s; }
# wait_until CMD: until CMD (eval'd here, so it may call the test's shell
# functions; the screen is in $T/screen) succeeds
wait_until() {
    end=$(($(now_s) + SCREEN_GUARD))
    while :; do
        screen >"$T/screen" 2>/dev/null
        eval "$1" && return 0
        if [ "$(now_s)" -ge "$end" ]; then
            echo "# (a wait gave up after $SCREEN_GUARD s: $1)" >&2; return 1
        fi
        sleep 0.05
    done
}
# wait_for ERE: until the screen matches ERE (the second argument of the
# former polling count is accepted and ignored: the guard is the limit)
wait_for() { wait_pat=$1; wait_until 'grep -Eq "$wait_pat" "$T/screen"'; }
# key_wait CHECK KEY...: send KEY... and wait until the screen differs from
# the one before them and CHECK (a command on $T/screen) succeeds
key_wait() {
    check=$1; shift
    screen >"$T/before" 2>/dev/null
    tmux send-keys -t "$S" "$@"
    wait_until '! cmp -s "$T/screen" "$T/before" && { eval "$check"; }'
}
# slow_design FILE: the design whose runs take minutes on any machine (a
# pendulum: gravity on a horizontal hinge, the centre of mass off the axis,
# nothing to damp it, the latch out of reach, on dp45 to 1e6 s: tens of
# millions of steps), with a tolerance band, written to FILE
slow_design() {
    "$D" --batch configs/default.cfg --set environment.gravity=9.81 --set environment.hinge_tilt=90deg \
        --set panel.cg_distance=0.3 --set environment.down_angle=60deg --set panel.hinge_friction=0 \
        --set motor.viscous_friction=0 --set circuit.external_resistance=1e9 --set spring.stiffness=1e-6 \
        --set deployment.latch_angle=150deg --set gearbox.efficiency=1 --set simulation.max_steps=1e8 \
        --set simulation.max_time=1s --set simulation.solver=dp45 --set 'tolerances.spring.stiffness=10 %' \
        --export "$1" >/dev/null 2>&1
    sed -i 's/^    max_time = 1\.0;/    max_time = 1000000.0;/' "$1"
}
# wait_file F: until the file F exists and is not empty
wait_file() { wait_f=$1; wait_until '[ -s "$wait_f" ]'; }

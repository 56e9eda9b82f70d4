#!/bin/sh
# SPDX-License-Identifier: MIT
# bench_vs_rev.sh: a run's CPU cost with this tree's program against the
# program built from another revision (default ca3f1fc, main when issue 25
# was filed), both timed in one run, interleaved round by round.
#
#   bench/bench_vs_rev.sh [REV] [ROUNDS]      (from the top of the tree)
#   STUDIES=1 bench/bench_vs_rev.sh ...         also the studies (below)
#
# Each binary runs one command line twice: with N values of R_ext and with
# one (the first of them); the difference over N - 1 is a run's cost with
# the start-up, the config's reading and the output taken off.  CPU time
# (user + system) of the child, from python3's resource module.  Every round
# also checks that both give the same deployment times and latch speeds
# (to 1e-5 relative: rodas4 at its default tolerance against the closed
# form), so the two measure the same physics.
#
# Rows: the compliant latch of issue 25 (1e6 N m/rad, 1 N m s/rad) on the
# default design, old rodas4 against new exact and new rodas4.  (Not the
# rigid design: a run of a few microseconds is below what the difference of
# two processes' CPU times resolves, and a CSV row costs more than it;
# bench_exact_quick times those in process against GSL.)
#
# With STUDIES=1, also the studies issue 25 timed with a compliant latch
# (--solve, --design-window, --worst-case on configs/cases-example.cfg with
# that latch), each once with the old program and three times with the new
# (the median), wall and CPU time of the whole command.  Their answers are
# not compared: the new searches' grids and refinements differ (NEWS).
set -eu
REV=${1:-ca3f1fc}
ROUNDS=${2:-5}
top=$(pwd)
[ -f "$top/src/main.c" ] || { echo "bench_vs_rev.sh: run it from the top of the tree" >&2; exit 2; }
git -C "$top" rev-parse --verify -q "$REV^{commit}" >/dev/null ||
    { echo "bench_vs_rev.sh: $REV: not a revision of this checkout (it needs the git history)" >&2; exit 2; }
W=$(mktemp -d "${TMPDIR:-/tmp}/bench_vs_rev.XXXXXX")
trap 'rm -rf "$W"' EXIT INT TERM
echo "bench_vs_rev: building $REV in $W/old and this tree ..." >&2
mkdir "$W/old"
git -C "$top" archive "$REV" | tar -x -C "$W/old"
make -C "$W/old" -j2 deploysim >"$W/old.log" 2>&1 || { cat "$W/old.log" >&2; exit 1; }
make -C "$top" -j2 deploysim >"$W/new.log" 2>&1 || { cat "$W/new.log" >&2; exit 1; }
OLD=$W/old/deploysim NEW=$top/deploysim CFG=$top/configs/default.cfg REV=$REV ROUNDS=$ROUNDS \
CASES=$top/configs/cases-example.cfg STUDIES=${STUDIES:-0} \
exec python3 - <<'EOF'
import os, resource, subprocess, sys

old, new, cfg, rounds = os.environ["OLD"], os.environ["NEW"], os.environ["CFG"], int(os.environ["ROUNDS"])
latch = ["--set", "latch.stiffness=1e6 N m/rad", "--set", "latch.damping=1 N m s/rad"]
N = 21
many, one = "0:100:5", "0"


def run(prog, args, rext):
    """CPU seconds of one child, and its (deploy_time, latch_speed) rows"""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([prog, "--batch", cfg, "--rext", rext, "--format", "csv"] + args,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode not in (0, 1):
        sys.exit("bench_vs_rev: %s %s: exit %d: %s" % (prog, " ".join(args), p.returncode, p.stderr))
    lines = [l for l in p.stdout.splitlines() if l and not l.startswith("#")]
    head = lines[0].split(",")
    it, il = head.index("deploy_time_s"), head.index("latch_speed_deg_s")
    rows = [(float(l.split(",")[it]), float(l.split(",")[il])) for l in lines[1:]]
    return (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime), rows


def per_run(prog, args):
    t_many, rows = run(prog, args, many)
    t_one, _ = run(prog, args, one)
    assert len(rows) == N, (prog, len(rows))
    return (t_many - t_one) / (N - 1), rows


cases = [
    ("compliant latch, old rodas4", old, latch + ["--solver", "rodas4"]),
    ("compliant latch, new rodas4", new, latch + ["--solver", "rodas4"]),
    ("compliant latch, new exact", new, latch + ["--solver", "exact"]),
]
cost = {c[0]: [] for c in cases}
for r in range(rounds):
    got = {}
    for name, prog, args in cases:
        t, rows = per_run(prog, args)
        cost[name].append(t)
        got[name] = rows
    # the same physics: each new row against the old one
    for a, b in (("compliant latch, old rodas4", "compliant latch, new exact"),
                 ("compliant latch, old rodas4", "compliant latch, new rodas4")):
        for (ta, wa), (tb, wb) in zip(got[a], got[b]):
            for x, y in ((ta, tb), (wa, wb)):
                if not abs(x - y) <= 1e-5 * abs(x):
                    sys.exit("bench_vs_rev: %s and %s differ: %r against %r" % (a, b, x, y))
    print("round %d of %d done" % (r + 1, rounds), file=sys.stderr)

med = {k: sorted(v)[len(v) // 2] for k, v in cost.items()}
print("bench_vs_rev: %s (old) against this tree (new); per run, CPU, the median of %d rounds"
      " (%d runs less 1, interleaved)" % (os.environ["REV"], rounds, N))
print("| run | us | x old rodas4 |")
print("|---|---:|---:|")
for name, _, _ in cases:
    ref = med["compliant latch, old rodas4"]
    print("| %s | %.1f | %.4f |" % (name, med[name] * 1e6, med[name] / ref))
print("(rows min-max us: %s)" % "; ".join("%s %.1f-%.1f" % (k, min(v) * 1e6, max(v) * 1e6) for k, v in cost.items()))

if os.environ["STUDIES"] == "1":
    import time

    def whole(prog, args):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        w0 = time.monotonic()
        p = subprocess.run([prog, "--batch", os.environ["CASES"]] + latch + args,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        w1 = time.monotonic()
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        if p.returncode not in (0, 1):
            sys.exit("bench_vs_rev: %s %s: exit %d: %s" % (prog, " ".join(args), p.returncode, p.stderr))
        return w1 - w0, (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)

    print()
    print("| study (configs/cases-example.cfg, compliant latch) | old wall s | old CPU s | new wall s | new CPU s |")
    print("|---|---:|---:|---:|---:|")
    for args in (["--solve", "deploy_time=3s"], ["--design-window"], ["--worst-case"]):
        ow, oc = whole(old, args)
        news = sorted(whole(new, args) for _ in range(3))
        nw, nc = news[1]
        print("| `%s` | %.1f | %.1f | %.2f | %.2f |" % (" ".join(args), ow, oc, nw, nc))
        print("%s done" % " ".join(args), file=sys.stderr)
EOF

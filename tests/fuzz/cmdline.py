#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""cmdline: a mutation test of deploysim's whole command line (make fuzz).

    cmdline.py [--cases N] [--seconds S] [--seed S] [--limit L] [--wall W]
               [--jobs J] [--keep DIR] [--replay DIR] [--quiet] PROGRAM

Takes the valid command lines of tests/fuzz/cmdline.corpus, runs each as it
is, then runs N mutated ones (case k of seed S is always the same command
line: `--seed S --only k` reruns it): one to three of drop, duplicate or
swap arguments, splice in or cross over with another line's, an extreme
number (overflow, subnormal, nan, inf, -0, 400 digits) for a value or for a
number inside one, another or an unknown unit, an empty string, control
characters and bytes that are not UTF-8, another option or key of the
program's own (--help, include/settings.h), a 5,000-character argument, a
cut argument, --opt=value and abbreviated options.

Each case runs in an empty folder of its own (its cwd, HOME, TMPDIR and
XDG_* folders), stdin /dev/null, stdout /dev/null, under `timeout`.

THE LIMIT, and what it guarantees: a case may take at most LIMIT seconds
of CPU time (user + system, every thread; default 20 s, for the
sanitizer build of make fuzz: the normal build takes under 1 s for every
corpus line) and WALL seconds of wall time (default 3 LIMIT + 10: a hang
guard for a machine shared by others).  RLIMIT_CPU stops a case at LIMIT
(SIGXCPU, which deploysim does not catch; SIGKILL one second later should
it survive that), `timeout` at WALL (SIGTERM, SIGKILL 5 s later); such a
case is flagged.  So a run of N cases takes at most N WALL seconds, and no command
line the corpus and mutations reach makes deploysim work (or hang) longer
than LIMIT without being reported.

Flagged (a finding; exit status 1):
  - a crash: death by a signal the test did not send (SIGSEGV, SIGABRT ...);
  - a sanitizer report (ASan, UBSan, LSan: "==N==ERROR:", "SUMMARY: ...
    Sanitizer", "runtime error:"; the sanitizers' exit status is set to 86);
  - an exit status deploysim(1) does not document: anything but 0, 1, 2
    (130 and 141 are documented for Ctrl-C and a closed pipe, which the
    test never sends or makes: flagged as well);
  - status 1 or 2 without a "deploysim: " message on stderr;
  - a run over the CPU limit or the wall guard;
  - a temporary file left behind (NAME.XXXXXX, as src/outfile.c makes
    them beside an output NAME), or any file left by a command line
    refused with status 2 (not judged for a case the CPU limit stopped:
    SIGXCPU and SIGKILL leave deploysim no chance to clean up; the wall guard's
    SIGTERM does, and deploysim must).
Each finding is printed with the case and its command line, and with
--keep DIR written there as case-SEED-K.json ({"argv", "why"}, {C} and {R}
standing for the configs folder and the repository); --replay DIR runs
those kept cases (make check replays tests/fuzz/regressions/cmdline).
"""
import argparse
import json
import os
import random
import re
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CORPUS = os.path.join(HERE, "cmdline.corpus")
SAN_EXIT = 86
DOCUMENTED = {0, 1, 2}
SAN_RE = re.compile(r"^==\d+==ERROR: |^SUMMARY: \w*Sanitizer|: runtime error: |^==\d+==WARNING: \w*Sanitizer",
                    re.M)
TEMP_RE = re.compile(r"^(.*)\.[A-Za-z0-9]{6}$")

EXTREMES = ["0", "-0", "1e308", "-1e308", "1e309", "-1e309", "inf", "-inf", "nan", "-nan", "NaN", "1e-320",
            "4.9e-324", "2.2250738585072014e-308", "-1", "0.0000001", "2147483648", "-2147483649",
            "4294967296", "9223372036854775808", "18446744073709551616", "1" + "0" * 400,
            "0." + "0" * 400 + "1", "0x10", "1e", "1e+", ".", "-", "+", "1,", ",", ",,", ":", "::", "*",
            "1..2", "1e5000", "0:0:0", "5:1:1", "1:2:-1", "0:1e9:1e-9", "1:1000*0", "1:1000*-3", "0:1*2",
            "1e308:1e308:1", "-1e308:1e308:1e300", "nan:1:0.1", "0:inf:1"]
UNITS = ["ohm", "kohm", "Mohm", "mohm", "s", "ms", "min", "h", "deg", "rad", "deg/s", "rad/s", "rpm", "N*m", "N m",
         "mNm", "N m/rad", "N*m/rad", "N m s/rad", "kg*m^2", "g*cm^2", "gcm^2", "kg", "g", "K", "C", "degC",
         "mV/rpm", "V*s/rad", "uH", "mH", "H", "A", "mA", "J", "mJ", "V", "m", "mm", "m/s^2", "kg/m^3",
         "1/K", "ppm/K", "%", "furlong", "ohm/ohm", "s^-1", "s^999999", "m^-0", "\u00b5H", "\u2126", "e9"]
CONTROL = ["\x01", "\x07", "\x08", "\x1b[2J", "\x1b]0;pwned\x07", "\x1b[31m", "\x7f", "\t", "\n", "\r",
           "\r\n", "\u009b", "\udcff", "\udcc3", "\udce2\udc80", "\u00e9", "\u202e", "\ufeff", "%s%n%x",
           "\\", "'", "\"", "$(true)", "`", "..", "/dev/stdout", "-"]


def settings_keys():
    keys = []
    pat = re.compile(r'^\s*X\([A-Z_0-9]+,\s*"([a-z]+)",\s*"([a-z_0-9]+)"')
    try:
        with open(os.path.join(ROOT, "include", "settings.h")) as f:
            for line in f:
                m = pat.match(line)
                if m:
                    keys.append(m.group(1) + "." + m.group(2))
    except OSError:
        pass
    return keys or ["circuit.external_resistance"]


def load_corpus(path):
    lines = []
    with open(path, encoding="utf-8") as f:
        for raw in f:
            raw = raw.strip()
            if raw and not raw.startswith("#"):
                lines.append(shlex.split(raw))
    return lines


class Mutator:
    def __init__(self, corpus, options, keys):
        self.corpus = corpus
        self.options = options
        self.keys = keys
        self.values = sorted({a for line in corpus for a in line if not a.startswith("--")})

    def mutate(self, rng, argv):
        a = list(argv)
        for _ in range(rng.choice((1, 1, 2, 2, 3))):
            op = rng.choice(self.OPS)
            a = op(self, rng, a)
        return a

    def _i(self, rng, a):
        return rng.randrange(len(a)) if a else None

    def drop(self, rng, a):
        i = self._i(rng, a)
        return a if i is None else a[:i] + a[i + 1:]

    def duplicate(self, rng, a):
        i = self._i(rng, a)
        if i is None:
            return a
        j = rng.randrange(len(a) + 1)
        return a[:j] + [a[i]] + a[j:]

    def swap(self, rng, a):
        if len(a) < 2:
            return a
        i, j = rng.sample(range(len(a)), 2)
        a[i], a[j] = a[j], a[i]
        return a

    def splice(self, rng, a):
        other = rng.choice(self.corpus)
        if not other:
            return a
        tok = rng.choice(other)
        j = rng.randrange(len(a) + 1)
        if a and rng.random() < 0.5:
            a[min(j, len(a) - 1)] = tok
            return a
        return a[:j] + [tok] + a[j:]

    def cross(self, rng, a):
        other = rng.choice(self.corpus)
        i = rng.randrange(len(a) + 1)
        j = rng.randrange(len(other) + 1)
        return a[:i] + other[j:]

    def extreme(self, rng, a):
        vals = [k for k, t in enumerate(a) if not t.startswith("--")]
        e = rng.choice(EXTREMES)
        if not vals:
            return a + [e]
        a[rng.choice(vals)] = e
        return a

    def number(self, rng, a):
        spots = [(k, m) for k, t in enumerate(a) for m in re.finditer(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?", t)]
        if not spots:
            return self.extreme(rng, a)
        k, m = rng.choice(spots)
        a[k] = a[k][:m.start()] + rng.choice(EXTREMES) + a[k][m.end():]
        return a

    def unit(self, rng, a):
        spots = [(k, m) for k, t in enumerate(a) for m in re.finditer(r"(?<=[\d ])[A-Za-z\u00b5\u2126%][\w*/^ -]*", t)]
        u = rng.choice(UNITS)
        if not spots:
            vals = [k for k, t in enumerate(a) if not t.startswith("--")]
            if vals:
                k = rng.choice(vals)
                a[k] = a[k] + rng.choice(("", " ")) + u
            return a
        k, m = rng.choice(spots)
        a[k] = a[k][:m.start()] + u + a[k][m.end():]
        return a

    def empty(self, rng, a):
        i = self._i(rng, a)
        if i is None:
            return [""]
        a[i] = ""
        return a

    def control(self, rng, a):
        i = self._i(rng, a)
        c = rng.choice(CONTROL)
        if i is None:
            return [c]
        p = rng.randrange(len(a[i]) + 1)
        a[i] = a[i][:p] + c + a[i][p:]
        return a

    def option(self, rng, a):
        j = rng.randrange(len(a) + 1)
        add = [rng.choice(self.options)]
        if rng.random() < 0.7:
            add.append(rng.choice(self.values + EXTREMES))
        return a[:j] + add + a[j:]

    def key(self, rng, a):
        spots = [k for k, t in enumerate(a) if re.match(r"^[a-z_]+\.[a-z_0-9]+(=|$)", t)]
        key = rng.choice(self.keys)
        if not spots:
            j = rng.randrange(len(a) + 1)
            return a[:j] + [rng.choice(("--set", "--sweep", "--for")),
                            key + rng.choice(("", "=1", "=0:1:0.5", "=" + rng.choice(EXTREMES)))] + a[j:]
        k = rng.choice(spots)
        a[k] = key + a[k][a[k].find("=") if "=" in a[k] else len(a[k]):]
        return a

    def long(self, rng, a):
        i = self._i(rng, a)
        if i is None or not a[i]:
            return a + ["9" * 5000]
        a[i] = (a[i] * (5000 // len(a[i]) + 1))[:5000]
        return a

    def cut(self, rng, a):
        i = self._i(rng, a)
        if i is None or not a[i]:
            return a
        a[i] = a[i][:rng.randrange(len(a[i]))]
        return a

    def form(self, rng, a):
        opts = [k for k, t in enumerate(a) if t.startswith("--") and len(t) > 3]
        if not opts:
            return a
        k = rng.choice(opts)
        if k + 1 < len(a) and rng.random() < 0.5 and "=" not in a[k]:
            return a[:k] + [a[k] + "=" + a[k + 1]] + a[k + 2:]
        a[k] = a[k][:rng.randrange(3, len(a[k]))]  # an abbreviation (getopt_long)
        return a

    OPS = [drop, duplicate, swap, splice, cross, extreme, number, number, unit, empty, control, option, key,
           long, cut, form]


def program_options(prog):
    """The long options --help names (the program's own list)."""
    try:
        out = subprocess.run([prog, "--help"], capture_output=True, timeout=60).stdout.decode("utf-8", "replace")
    except (OSError, subprocess.SubprocessError):
        out = ""
    opts = sorted(set(re.findall(r"--[a-z][a-z-]*[a-z]", out)))
    return opts or ["--batch", "--rext", "--set"]


# What {C} and {R} hold: a copy of these, made for each case inside its own
# folder (a mutated --export --force may replace any file a command line
# names, and the repository's must stay as they are)
INPUTS = ["configs", "docs/examples", "tests/fuzz/seeds/samples"]


def inputs(base):
    """The copy of INPUTS that each case's copy is made from."""
    src = os.path.join(base, "in")
    for rel in INPUTS:
        shutil.copytree(os.path.join(ROOT, rel), os.path.join(src, rel), symlinks=True)
    return src


def expand(argv, d):
    c, r = os.path.join(d, "in", "configs"), os.path.join(d, "in")
    return [t.replace("{C}", c).replace("{R}", r) for t in argv]


def shown(argv):
    """ARGV as a shell line, control characters and stray bytes escaped."""
    out = []
    for t in argv:
        b = os.fsencode(t)
        if all(32 <= x < 127 for x in b):
            out.append(shlex.quote(t))
        else:
            out.append("$'" + "".join(chr(x) if 32 <= x < 127 and x not in (39, 92) else "\\x%02x" % x
                                      for x in b) + "'")
    return " ".join(out)


def esc(text):
    """TEXT with control characters escaped, for a terminal."""
    return "".join(ch if ch.isprintable() else "\\x%02x" % ord(ch) if ord(ch) < 256 else "\\u%04x" % ord(ch)
                   for ch in text)


class Case:
    def __init__(self, label, argv):
        self.label = label
        self.argv = argv          # with {C} and {R}
        self.why = []
        self.cpu = 0.0
        self.wall = 0.0
        self.status = None


def start(prog, case, base, limit, wall):
    d = tempfile.mkdtemp(prefix="case-", dir=base)
    shutil.copytree(os.path.join(base, "in"), os.path.join(d, "in"), symlinks=True)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("DEPLOYSIM", "XDG_"))}
    for k in ("HOME", "TMPDIR", "XDG_CONFIG_HOME", "XDG_STATE_HOME", "XDG_DATA_HOME", "XDG_CACHE_HOME"):
        env[k] = d
    env["LC_ALL"] = "C.UTF-8"
    for k in ("ASAN_OPTIONS", "UBSAN_OPTIONS", "LSAN_OPTIONS"):
        env[k] = ":".join(x for x in (os.environ.get(k, ""), "exitcode=%d" % SAN_EXIT) if x)
    err = open(os.path.join(d, ".stderr"), "wb")
    cpu = max(1, int(limit + 0.999))

    def limits():
        # (the soft limit's SIGXCPU names the cause whatever the rusage
        # says; the hard limit's SIGKILL alone does not: the kernel counts
        # the limit in clock ticks, and on a loaded machine a spinning
        # case was killed there with 0.59 s of its 1 s in the rusage)
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    argv = [os.fsencode(t) for t in expand(case.argv, d)]
    p = subprocess.Popen([b"timeout", b"-s", b"TERM", b"-k", b"5", str(wall).encode(), os.fsencode(prog)] + argv,
                         cwd=d, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=err,
                         preexec_fn=limits)
    err.close()
    return p, d, time.monotonic()


def judge(case, status, ru, d, limit):
    """The findings of a finished case into case.why."""
    case.cpu = ru.ru_utime + ru.ru_stime
    with open(os.path.join(d, ".stderr"), "rb") as f:
        err = f.read().decode("utf-8", "replace")
    case.stderr = err
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        rc = -sig
    else:
        rc = os.WEXITSTATUS(status)
    case.status = rc
    # (SIGXCPU comes from RLIMIT_CPU's soft limit; SIGKILL from its hard
    # limit, a second later, which counts in clock ticks, ahead of the
    # rusage; or from the kernel short of memory)
    if rc == -signal.SIGXCPU or case.cpu >= limit or rc == -signal.SIGKILL and case.cpu >= 0.8 * limit:
        case.why.append("over the CPU limit of %g s (stopped there; %.1f s counted)" % (limit, case.cpu))
    elif rc == -signal.SIGKILL:
        case.why.append("killed by SIGKILL after %.1f s CPU: out of memory?" % case.cpu)
    elif rc in (124, 137):
        case.why.append("over the wall guard (%.0f s wall, %.1f s CPU): a hang?" % (case.wall, case.cpu))
    elif rc == SAN_EXIT or SAN_RE.search(err):
        case.why.append("sanitizer report (status %d)" % rc)
    elif rc < 0:
        case.why.append("crash: killed by %s" % signal.Signals(-rc).name)
    elif rc not in DOCUMENTED:
        case.why.append("exit status %d (not one deploysim(1) documents for this)" % rc)
    elif rc in (1, 2) and not re.search(r"^deploysim: ", err, re.M):
        case.why.append("status %d without a message" % rc)
    if SAN_RE.search(err) and not any(w.startswith("sanitizer") for w in case.why):
        case.why.append("sanitizer report (status %d)" % rc)
    # (a case the CPU limit stopped had SIGXCPU or SIGKILL, which deploysim
    # does not clean up after: its files are not judged)
    killed = any(w.startswith("over the CPU limit") for w in case.why)
    names = {os.path.basename(t) for t in expand(case.argv, d) if t}
    left = []
    for top, dirs, files in os.walk(d):
        for f in files:
            rel = os.path.relpath(os.path.join(top, f), d)
            if rel == ".stderr" or (rel.startswith("in" + os.sep) and not TEMP_RE.match(f)):
                continue
            left.append(rel)
            if TEMP_RE.match(f) and f not in names and not killed:
                case.why.append("a temporary file left: %s" % rel)
    if rc == 2 and left and not case.why and not killed:
        case.why.append("refused (status 2) yet left %s" % ", ".join(sorted(left)[:5]))


def run_all(prog, cases, limit, wall, jobs, budget, quiet, base):
    """Run CASES, JOBS at a time; returns those run (fewer when BUDGET s ran out)."""
    running = {}
    try:
        return run_cases(prog, cases, limit, wall, jobs, budget, quiet, base, running)
    finally:
        for p, _, _, _ in running.values():  # (the test stopped: its cases too)
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except OSError:
                pass


def run_cases(prog, cases, limit, wall, jobs, budget, quiet, base, running):
    done = []
    t0 = time.monotonic()
    it = iter(cases)
    exhausted = False
    while True:
        while not exhausted and len(running) < jobs:
            if budget and time.monotonic() - t0 >= budget:
                exhausted = True
                break
            c = next(it, None)
            if c is None:
                exhausted = True
                break
            p, d, ts = start(prog, c, base, limit, wall)
            running[p.pid] = (p, c, d, ts)
        if not running:
            break
        pid, status, ru = os.wait4(-1, 0)
        if pid not in running:
            continue
        p, c, d, ts = running.pop(pid)
        p.returncode = 0  # reaped here: keep Popen from waiting for it
        c.wall = time.monotonic() - ts
        judge(c, status, ru, d, limit)
        shutil.rmtree(d, ignore_errors=True)
        done.append(c)
        if c.why:
            print("cmdline: %s: %s: %s" % (c.label, "; ".join(c.why), shown(c.argv)), flush=True)
            for line in c.stderr.strip().splitlines()[-6:]:
                print("#   " + esc(line)[:300], flush=True)
        elif not quiet and len(done) % 500 == 0:
            print("cmdline: %d cases so far, %d flagged" % (len(done), sum(1 for x in done if x.why)), flush=True)
    return done


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("program")
    ap.add_argument("--cases", type=int, default=1000, help="mutated cases (default 1000)")
    ap.add_argument("--seconds", type=float, default=0, help="stop starting cases after this long (0: no limit)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", type=int, default=None, help="run mutated case K of the seed alone")
    ap.add_argument("--limit", type=float, default=20.0, help="CPU seconds a case may take (default 20)")
    ap.add_argument("--wall", type=float, default=None, help="wall seconds a case may take (default 3 LIMIT + 10)")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--keep", default=None, help="write each finding into this folder as JSON")
    ap.add_argument("--replay", default=None, help="run the cases kept in this folder, then the rest")
    ap.add_argument("--no-corpus", action="store_true", help="do not run the corpus lines unmutated")
    ap.add_argument("--quiet", action="store_true")
    o = ap.parse_args()
    wall = o.wall if o.wall else 3 * o.limit + 10
    prog = os.path.abspath(o.program)
    corpus = load_corpus(CORPUS)
    mut = Mutator(corpus, program_options(prog), settings_keys())

    def cases():
        if o.replay and os.path.isdir(o.replay):
            for name in sorted(os.listdir(o.replay)):
                if name.endswith(".json"):
                    with open(os.path.join(o.replay, name), encoding="utf-8") as f:
                        kept = json.load(f)
                    yield Case("kept %s" % name, kept["argv"])
        if o.only is None and not o.no_corpus:
            for k, line in enumerate(corpus):
                yield Case("corpus line %d" % (k + 1), line)
        for k in ([o.only] if o.only is not None else range(o.cases)):
            rng = random.Random("%d:%d" % (o.seed, k))
            yield Case("case %d (seed %d)" % (k, o.seed), mut.mutate(rng, rng.choice(corpus)))

    base = tempfile.mkdtemp(prefix="deploysim-cmdline-")
    t0 = time.monotonic()
    # SIGTERM and SIGHUP end the test as Ctrl-C does: its folder removed
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, lambda s, f: sys.exit(128 + s))
    try:
        inputs(base)
        done = run_all(prog, cases(), o.limit, wall, max(1, o.jobs), o.seconds, o.quiet, base)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    flagged = [c for c in done if c.why]
    if o.keep:
        for c in flagged:
            if c.label.startswith("case "):
                os.makedirs(o.keep, exist_ok=True)
                k = c.label.split()[1]
                with open(os.path.join(o.keep, "case-%d-%s.json" % (o.seed, k)), "w", encoding="utf-8") as f:
                    json.dump({"argv": c.argv, "why": "; ".join(c.why)}, f, ensure_ascii=True)
                    f.write("\n")
    slow = max(done, key=lambda c: c.cpu) if done else None
    statuses = {}
    for c in done:
        statuses[c.status] = statuses.get(c.status, 0) + 1
    print("cmdline: %d cases (seed %d) in %.0f s, limit %g s CPU and %g s wall a case; statuses %s; "
          "slowest %.2f s CPU (%s); %s" %
          (len(done), o.seed, time.monotonic() - t0, o.limit, wall,
           ", ".join("%s: %d" % (k, v) for k, v in sorted(statuses.items(), key=lambda kv: str(kv[0]))),
           slow.cpu if slow else 0, slow.label if slow else "-",
           "%d flagged" % len(flagged) if flagged else "nothing found"))
    return 1 if flagged else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The docs test: run the commands README.md and docs/*.md show and compare
what they print with what the documents show.

  usage: docs.py PROGRAM [--update] [FILE.md ...]

Grammar, in indented (4 spaces) and fenced code blocks:
  * a line "$ COMMAND" (a trailing backslash continues it on the next line)
    is run with sh from a scratch copy of the repository's configs/ and docs/
    (so it reads configs/..., docs/examples/... as from the repository root,
    and what it writes stays there), with PROGRAM copied in as ./deploysim;
    HOME is an empty folder there, NO_COLOR is set, TERM=dumb, LANG C.UTF-8.
    The lines after it, up to the next "$ " line or the end of the block, are
    what it prints (stdout and stderr together), compared exactly, trailing
    blanks aside.  A shown output line ending in "  # timing" is
    timing-dependent: any line matches it (and --update keeps it).  The
    command must exit 0, unless it ends in "# exit N" (then it must exit
    N): an example shows an error only when it says it is about one.
  * an indented block of commands shown without output (its first line but
    comments starts "./deploysim "): every line is run and must succeed,
    unless it ends in "# exit N" (then it must exit N).
Commands of one file run in order in one scratch folder, so a file one
writes can be read by the next.  Each file gets its own folder.

A reader runs them by hand from the repository root, every document in the
same folder, so the files a document writes (new files in its folder) must
be ones the repository's .gitignore lists (a run leaves nothing untracked),
and no two documents may write a file of the same name (the second would
meet the first's: "exists; use --force").  Each file adds a test for the
first, and a last test checks the second.

--update rewrites the shown outputs in place from what the commands print
(make docs-update); it prints which blocks changed.

Prints TAP lines (ok N - FILE:LINE: COMMAND) for tests/run.sh.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import fnmatch

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMING = "  # timing"


def blocks(lines):
    """Yield (kind, [(index, text-without-indent)], indent) per code block."""
    i, n = 0, len(lines)
    while i < n:
        line = lines[i]
        m = re.match(r"^(\s*)(```|~~~)", line)
        if m:
            fence, ind = m.group(2), m.group(1)
            body = []
            i += 1
            while i < n and not lines[i].lstrip().startswith(fence):
                t = lines[i]
                body.append((i, t[len(ind):] if t.startswith(ind) else t.lstrip()))
                i += 1
            yield "fenced", body, ind
            i += 1
            continue
        if line.startswith("    ") and (i == 0 or not lines[i - 1].strip()):
            body = []
            while i < n and (lines[i].startswith("    ") or not lines[i].strip()):
                if not lines[i].strip():
                    # a blank line belongs to the block only when it goes on
                    j = i
                    while j < n and not lines[j].strip():
                        j += 1
                    if j >= n or not lines[j].startswith("    "):
                        break
                body.append((i, lines[i][4:]))
                i += 1
            yield "indented", body, "    "
            continue
        i += 1


def commands(lines):
    """Yield dicts: line (0-based), cmd, out_range (first, end) line indices
    of the shown output in LINES, shown [str], indent, check ('output' or
    'status'), status."""
    for kind, body, ind in blocks(lines):
        k = 0
        # a block of commands shown without output: its first line that is
        # not a comment starts with ./deploysim
        first = next((t for _, t in body if t.strip() and not t.startswith("#")), "")
        runnable = first.startswith("./deploysim ")
        while k < len(body):
            idx, text = body[k]
            if text.startswith("$ "):
                cmd = text[2:]
                while cmd.endswith("\\") and k + 1 < len(body):
                    k += 1
                    cmd = cmd + "\n" + body[k][1]
                k += 1
                first = k
                while k < len(body) and not body[k][1].startswith("$ "):
                    k += 1
                shown = [t for _, t in body[first:k]]
                while shown and not shown[-1].strip():
                    shown.pop()
                start = body[first][0] if first < len(body) else body[k - 1][0] + 1
                m = re.search(r"#\s*exit (\d+)\s*$", cmd)
                yield {"line": idx, "cmd": cmd, "first": start, "end": start + len(shown),
                       "shown": shown, "indent": ind, "check": "output", "status": int(m.group(1)) if m else 0}
                continue
            if kind == "indented" and runnable and text.strip() and not text.startswith("#"):
                cmd = text
                while cmd.rstrip().endswith("\\") and k + 1 < len(body):
                    k += 1
                    cmd = cmd.rstrip() + "\n" + body[k][1]
                m = re.search(r"#\s*exit (\d+)\s*$", cmd)
                yield {"line": idx, "cmd": cmd, "check": "status", "status": int(m.group(1)) if m else 0}
            k += 1


def run(cmd, cwd, env):
    p = subprocess.run(["sh", "-c", cmd], cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=120)
    out = p.stdout.decode("utf-8", "replace").split("\n")
    if out and out[-1] == "":
        out.pop()
    return p.returncode, [o.rstrip() for o in out]


def ignore_patterns():
    """The patterns of ROOT/.gitignore: [(pattern, anchored, dir_only)]
    (comments, blanks and negations, which the repository does not use,
    are left out)."""
    pats = []
    try:
        with open(os.path.join(ROOT, ".gitignore"), encoding="utf-8") as fh:
            for line in fh:
                line = line.rstrip("\n").rstrip()
                if not line or line.startswith("#") or line.startswith("!"):
                    continue
                dir_only = line.endswith("/")
                line = line.rstrip("/")
                anchored = "/" in line
                pats.append((line.lstrip("/"), anchored, dir_only))
    except OSError:
        pass
    return pats


def ignored(rel, pats):
    """Whether the file REL (a path relative to the root) is ignored."""
    parts = rel.split("/")
    for pat, anchored, dir_only in pats:
        # the file itself, or a folder it is in
        for k in range(len(parts), 0, -1):
            if dir_only and k == len(parts):
                continue
            if anchored:
                if fnmatch.fnmatchcase("/".join(parts[:k]), pat):
                    return True
            elif fnmatch.fnmatchcase(parts[k - 1], pat):
                return True
    return False


def tree(top):
    """The files below TOP, as paths relative to it (HOME and the program
    left out)."""
    out = set()
    for d, dirs, names in os.walk(top):
        rel = os.path.relpath(d, top)
        if rel == "home" or rel.startswith("home" + os.sep):
            continue
        for n in names:
            r = os.path.normpath(os.path.join(rel, n)).replace(os.sep, "/")
            if r != "deploysim":
                out.add(r)
    return out


def matches(shown, got):
    if len(shown) != len(got):
        return False
    return all(s.endswith(TIMING) or s.rstrip() == g for s, g in zip(shown, got))


def main():
    args = sys.argv[1:]
    update = "--update" in args
    args = [a for a in args if a != "--update"]
    prog = os.path.abspath(args[0])
    files = args[1:] or ["README.md"] + sorted(
        os.path.join("docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "LANG": "C.UTF-8", "LC_ALL": "C.UTF-8",
           "TERM": "dumb", "NO_COLOR": "1"}
    for k in ("ASAN_OPTIONS", "LSAN_OPTIONS", "UBSAN_OPTIONS"):
        if k in os.environ:
            env[k] = os.environ[k]
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda f: check_file(f, prog, dict(env), update), files))
    # no two documents write a file of the same name
    writers = {}
    for f, (_, wrote) in zip(files, results):
        for w in wrote:
            writers.setdefault(w, []).append(f)
    shared = sorted((w, fs) for w, fs in writers.items() if len(fs) > 1)
    n = failed = 0
    for f, (rows, _) in zip(files, results):
        for good, name, detail in rows:
            n += 1
            failed += not good
            print("%s %d - %s" % ("ok" if good else "not ok", n, name))
            for line in detail:
                print("#   " + line)
    if len(files) > 1:
        n += 1
        failed += bool(shared)
        print("%s %d - no two documents write a file of the same name (%d files written)"
              % ("not ok" if shared else "ok", n, len(writers)))
        for w, fs in shared:
            print("#   %s: written by %s" % (w, ", ".join(fs)))
    if update:
        print("# docs updated: review with git diff")
    return 1 if failed else 0


def check_file(f, prog, env, update):
    """Run file F's commands: ([(good, name, detail lines)], the files
    they wrote); with UPDATE, rewrite its shown outputs."""
    rows, wrote = [], []
    path = os.path.join(ROOT, f)
    with open(path, encoding="utf-8") as fh:
        lines = fh.read().split("\n")
    scratch = tempfile.mkdtemp(prefix="docs.")
    try:
        for d in ("configs", "docs"):
            shutil.copytree(os.path.join(ROOT, d), os.path.join(scratch, d), symlinks=True)
        # the program under test as ./deploysim, configs/ beside it
        shutil.copy2(prog, os.path.join(scratch, "deploysim"))
        os.makedirs(os.path.join(scratch, "home"))
        env["HOME"] = os.path.join(scratch, "home")
        edits = []
        before = tree(scratch)
        for c in commands(lines):
            name = "%s:%d: %s" % (f, c["line"] + 1, c["cmd"].split("\n")[0][:70])
            try:
                rc, got = run(c["cmd"], scratch, env)
            except subprocess.TimeoutExpired:
                rc, got = None, ["(timed out)"]
            if c["check"] == "status":
                if rc == c["status"]:
                    rows.append((True, name, []))
                else:
                    rows.append((False, name, ["exit %s, expected %d" % (rc, c["status"])] + got[-5:]))
                continue
            bad_status = [] if rc == c["status"] else [
                "exit %s, expected %d (an example about its error ends in '# exit N')" % (rc, c["status"])]
            if matches(c["shown"], got):
                rows.append((not bad_status, name, bad_status + (got[-5:] if bad_status else [])))
                continue
            if update:
                keep = [s if s.endswith(TIMING) else None for s in c["shown"]]
                out = [keep[k] if k < len(keep) and keep[k] else g for k, g in enumerate(got)]
                edits.append((c["first"], c["end"], [(c["indent"] + o).rstrip() for o in out]))
                rows.append((not bad_status, name + " # updated", bad_status))
                continue
            rows.append((False, name, bad_status + difflines(c["shown"], got)))
        if update and edits:
            for first, end, new in sorted(edits, reverse=True):
                lines[first:end] = new
            with open(path, "w", encoding="utf-8") as fh:
                fh.write("\n".join(lines))
            rows.append((True, "%s: %d output(s) rewritten" % (f, len(edits)), []))
        wrote = sorted(tree(scratch) - before)
        pats = ignore_patterns()
        loose = [w for w in wrote if not ignored(w, pats)]
        rows.append((not loose, "%s: the %d file(s) it writes are in .gitignore" % (f, len(wrote)),
                     ["%s: not in .gitignore (a reader's run leaves it untracked)" % w for w in loose]))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return rows, wrote


def difflines(shown, got):
    import difflib
    d = list(difflib.unified_diff([s.rstrip() for s in shown], got, "shown", "printed", lineterm="", n=1))
    return d[:40] + (["... (%d more lines)" % (len(d) - 40)] if len(d) > 40 else [])


if __name__ == "__main__":
    sys.exit(main())

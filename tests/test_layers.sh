#!/bin/sh
# SPDX-License-Identifier: MIT
# test_layers: the house's rules, read from the #include lines of src/ and
# include/ (README "Layout"): every src/x.c has its include/x.h; no include
# circle among the rooms; no room includes a header of a layer above its
# own.  A room is x (src/x.c with include/x.h); x depends on y when either
# of x's files includes "y.h".
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
python3 - <<'PY'
import glob, os, re, sys

# The layers, lowest first (the README's "Layout" lists the same).
LAYERS = [
    ("base", "diag utf8 units fmtnum textwrap outfile progress fileprompt plot_tick plot settings cpus"),
    ("design", "preset preset_family design design_file design_cases design_read design_write design_scan design_value_text design_diff design_edit ground margin"),
    ("ode", "ode lti lti_root lti_quad"),
    ("model", "model_params model_sys model_event model_ode model_exact model"),
    ("run", "run"),
    ("study", "study_range study_search study tol_goal tol_memo tol_threads tolerance montecarlo mcrank sensitivity calibrate calib_stats select"),
    ("output", "report svg tornado sensreport mdreport selreport mc_print mc_file calib_read"),
    ("faces", "sheet_tol sheet_sens sheet_select sheet_sweep sheet_nudge sheet sheet_row ui_sweep ui_tornado ui_recovery ui_app ui_job ui_cases ui_picker ui_keys ui_paint ui_plots ui_overlay ui cli batch_tol batch_select batch_calib batch_files batch main"),
]
rank = {}
for r, (_, names) in enumerate(LAYERS):
    for m in names.split():
        rank[m] = r

n = 0
def report(ok, name, detail=""):
    global n
    n += 1
    print(("ok %d - %s" if ok else "not ok %d - %s") % (n, name))
    if not ok and detail:
        for line in detail.splitlines():
            print("#   " + line)

deps = {}
for f in sorted(glob.glob("src/*.c") + glob.glob("include/*.h")):
    m = os.path.splitext(os.path.basename(f))[0]
    text = open(f, encoding="utf-8", errors="replace").read()
    deps.setdefault(m, set()).update(
        y for y in re.findall(r'^\s*#\s*include\s+"([^"/]+)\.h"', text, re.M) if y != m)

missing = [os.path.basename(c) for c in sorted(glob.glob("src/*.c"))
           if os.path.basename(c) != "main.c"
           and not os.path.exists("include/" + os.path.basename(c)[:-2] + ".h")]
report(not missing, "every_src_file_has_its_own_header", "no header: " + " ".join(missing))

unplaced = sorted(m for m in deps if m not in rank)
report(not unplaced, "every_room_has_a_layer", "not in LAYERS: " + " ".join(unplaced))

# circles: strongly connected components of more than one room
index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]
sys.setrecursionlimit(10000)
def visit(v):
    index[v] = low[v] = counter[0]; counter[0] += 1
    stack.append(v); on.add(v)
    for w in deps.get(v, ()):
        if w not in deps:
            continue
        if w not in index:
            visit(w); low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop(); on.discard(w); comp.append(w)
            if w == v:
                break
        if len(comp) > 1:
            comps.append(sorted(comp))
for v in sorted(deps):
    if v not in index:
        visit(v)
report(not comps, "no_include_circle_among_the_rooms", "\n".join(" <-> ".join(c) for c in comps))

up = ["%s (%s) includes %s.h (%s)" % (m, LAYERS[rank[m]][0], y, LAYERS[rank[y]][0])
      for m in sorted(deps) if m in rank
      for y in sorted(deps[m]) if y in rank and rank[y] > rank[m]]
report(not up, "no_room_includes_a_header_of_a_layer_above_its_own", "\n".join(up))

# the rules the rooms keep (README "Layout")
screen = ["sheet", "sheet_tol", "ui", "ui_app", "ui_cases", "ui_keys", "ui_picker", "ui_paint", "ui_plots", "ui_overlay", "ui_sweep"]
bad = ["%s includes %s.h" % (m, y) for m in screen for y in ("cli", "batch", "batch_tol", "batch_select", "batch_calib", "batch_files", "report")
       if y in deps.get(m, ())]
report(not bad, "the_screen_knows_no_command_line_and_no_batch_format", "\n".join(bad))
# main hands the options to each face: no face dispatches to another
# (issue 32, item 3)
FACES = ("batch", "batch_tol", "batch_calib", "batch_select")
bad = ["%s includes %s.h" % (m, y) for m in FACES for y in FACES if y != m and y in deps.get(m, ())]
report(not bad, "main_hands_the_options_to_each_batch_face", "\n".join(bad))
# the parser's header includes only what its declarations need: the
# option values of the study's types are declared there by name (issue 32,
# item 3)
text = open("include/cli.h", encoding="utf-8").read()
bad = [h for h in ("model.h", "report.h", "study.h") if re.search(r'#\s*include\s+"%s"' % re.escape(h), text)]
report(not bad, "the_parsers_header_includes_no_model_report_or_study", "cli.h includes " + " ".join(bad))
src = {os.path.basename(f): open(f, encoding="utf-8", errors="replace").read() for f in glob.glob("src/*.c")}
# (model_params.c defines it, model.c's model_run calls it: no other room
# names it)
bad = [f for f, t in sorted(src.items()) if f not in ("model.c", "model_params.c")
       and re.search(r"\bmodel_params_fall_back\s*\(", t)]
bad += ["model_params.c calls it"] if re.search(r"[^\n]\bmodel_params_fall_back\s*\((?!model_params \*)",
                                               src.get("model_params.c", "")) else []
report(not bad, "the_auto_fall_back_is_applied_only_inside_the_model", " ".join(bad))
# the margins are the run layer's (run_result): the model's result has none
# and the model's files name neither margin.h nor its types
room = dict(src)
for h in ("ode.h",):
    room[h] = open("include/" + h, encoding="utf-8", errors="replace").read()
MODEL = LAYERS[rank["model"]][1].split()
for m in MODEL:
    if os.path.exists("include/%s.h" % m):
        room[m + ".h"] = open("include/%s.h" % m, encoding="utf-8", errors="replace").read()
bad = [f for f in [m + x for m in MODEL for x in (".c", ".h")] + ["ode.c", "ode.h"]
       if re.search(r'#\s*include\s+"margin\.h"|\bmargin_\w+', room.get(f, ""))]
report(not bad, "the_model_knows_no_margins", " ".join(bad))
lines = src.get("design.c", "").count("\n")
report(lines < 1000, "design_values_stay_under_1000_lines", "src/design.c: %d lines" % lines)
# a design's values change through its setters (design.h): no room but
# the design's own writes num[] or given[] (issue 32, item 8)
ALLOW = set()
bad = ["%s: %s" % (f, m.group(0).strip()) for f, t in sorted(src.items())
       if not f.startswith("design") and f not in ALLOW
       for m in re.finditer(r"[>.](num|given)\[(?:[^][]|\[[^]]*\])*\]\s*=[^=][^;]*;", t)]
report(not bad, "only_the_design_room_writes_a_designs_values", "\n".join(bad))
# every shell test shares tests/tap.sh's preamble (issue 32, item 7)
bad = [f for f in sorted(glob.glob("tests/test_*.sh"))
       if re.search(r"^(ok|no)\(\) \{", open(f, encoding="utf-8").read(), re.M)]
report(not bad, "no_shell_test_copies_the_tap_preamble", " ".join(bad))
# the study layer and the judged run write and read no stream: no FILE *,
# no stdout or stderr, no fopen or printf (formatting into a buffer,
# snprintf, is theirs); the samples file, the summaries' printers and the
# measured trajectory's reader are output rooms (issue 32, item 4)
STUDY = [m for m in LAYERS[rank["study"]][1].split()] + ["run"]
stream = re.compile(r"\bFILE\b|\bstd(out|err|in)\b|\bf(open|close|printf|puts|putc|write|read|gets|flush)\b"
                    r"|\bv?printf\s*\(|\b(puts|putchar|getc|fgetc|getchar|perror)\s*\(")
bad = []
for m in STUDY:
    for f in ("src/%s.c" % m, "include/%s.h" % m):
        if not os.path.exists(f):
            continue
        for k, line in enumerate(open(f, encoding="utf-8", errors="replace"), 1):
            code = re.sub(r'/\*.*?\*/|//.*$|"(?:[^"\\]|\\.)*"', "", line)
            if stream.search(code) and not code.lstrip().startswith("*"):
                bad.append("%s:%d: %s" % (f, k, line.strip()))
report(not bad, "the_study_layer_writes_and_reads_no_stream", "\n".join(bad))
# a room's exported names carry its prefix: run.h's functions, types and
# constants are run_* / RUN_* (a reader who greps run_requirements_eval
# opens run.c) and tolerance.h has no alias of run_design (issue 32, item 3)
text = open("include/run.h", encoding="utf-8").read()
code = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
names = re.findall(r"^[A-Za-z_][\w \t\*]*?\b([A-Za-z_]\w*)\s*\(", code, re.M)
names += re.findall(r"^typedef\s+(?:struct|enum)\s+(\w+)", code, re.M)
names += re.findall(r"^#define\s+(\w+)", code, re.M)
bad = [n for n in names if not re.match(r"(run_|RUN_|DEPLOYSIM_RUN_H$)", n)]
bad += ["tolerance.h: tol_run"] if re.search(r"\btol_run\s*\(", open("include/tolerance.h").read()) else []
report(names and not bad, "the_run_rooms_names_carry_its_prefix", " ".join(bad))
# no room over 1,000 lines and no function over 150 (issue 32, item 5);
# a data table (a top-level initialiser "... = {" to "};") does not count
# towards its room.  The rooms and functions not yet split are named here,
# each on its own line, and leave the list when they are split.
ROOM_EXCEPT = set()   # e.g. {"x.c"}
FUNC_EXCEPT = set()   # e.g. {"x.c:some_function"}
def code_lines(lines):
    n, table = 0, False
    for line in lines:
        if not table and re.match(r"^[A-Za-z_].*=\s*\{\s*$", line):
            table = True
        if not table:
            n += 1
        if table and re.match(r"^\};", line):
            table = False
    return n
def functions(lines):
    """(name, length) of each top-level function: its head to its closing brace"""
    out = []
    for i, line in enumerate(lines):
        if not (line.startswith("{") or re.match(r"^[A-Za-z_].*\)\s*\{\s*$", line)):
            continue
        k, name = i, None
        while k >= max(0, i - 6):
            m = re.findall(r"^[\w\s\*]*?\b(\w+)\s*\(", lines[k])
            if m and not lines[k][:1].isspace():
                name = m[0]
                break
            k -= 1
        j = i + 1
        while j < len(lines) and not lines[j].startswith("}"):
            j += 1
        if name:
            out.append((name, j - k + 1))
    return out
big, long_fn, stale = [], [], []
for f, t in sorted(src.items()):
    lines = t.split("\n")
    size = code_lines(lines)
    if size > 1000 and f not in ROOM_EXCEPT:
        big.append("src/%s: %d lines" % (f, size))
    if size <= 1000 and f in ROOM_EXCEPT:
        stale.append("%s is %d lines: take it off ROOM_EXCEPT" % (f, size))
    for name, length in functions(lines):
        key = "%s:%s" % (f, name)
        if length > 150 and key not in FUNC_EXCEPT:
            long_fn.append("%s: %d lines" % (key, length))
for key in sorted(FUNC_EXCEPT):
    f, name = key.split(":")
    if not any(nm == name and ln > 150 for nm, ln in functions(src.get(f, "").split("\n"))):
        stale.append("%s is short now (or gone): take it off FUNC_EXCEPT" % key)
report(not big, "no_room_is_over_1000_lines_but_the_named_exceptions", "\n".join(big))
report(not long_fn, "no_function_is_over_150_lines_but_the_named_exceptions", "\n".join(long_fn))
report(not stale, "every_named_exception_is_still_one", "\n".join(stale))
# every room's exported names carry its prefix (issue 32, item 3): the
# functions a header declares, its typedefs and its macros start with the
# room's name and "_" (or the room's prefix below, for a room whose name is
# long); the names kept for their callers are named here, room by room,
# and leave the list when renamed
PREFIX = {
    "calibrate": "calib_", "montecarlo": "mc_", "select": "sel_", "sensitivity": "sens_",
    "tolerance": "tol_", "batch_tol": "batch_tolerance_",
    # the model's types and its public names (model.h includes model_params.h)
    "model_params": "model_",
}
PREFIX_EXCEPT = {
    # the loader's entry points, kept for their callers
    "design_read": "DESIGN_LOAD_BYTES_MAX DESIGN_LOAD_ENTRIES_MAX DESIGN_LOAD_FILES_MAX design_assignment_key "
                   "design_load design_load_preset_file design_load_string design_set_assignment "
                   "design_use_preset preset_figures_text preset_info preset_list",
    # the program's status codes (ds_: deploysim)
    "diag": "ds_status",
}
def exported(text):
    code = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    code = re.sub(r"^static inline\b.*?^\}", "", code, flags=re.S | re.M)
    while True:                                     # struct and enum bodies
        less = re.sub(r"\{[^{}]*\}", " ", code)
        if less == code:
            break
        code = less
    out = re.findall(r"^(?!typedef)[A-Za-z_][\w \t\*]*?\b([A-Za-z_]\w*)\s*\(", code, re.M)
    out += re.findall(r"^typedef\s+(?:struct|enum|union)\s+(\w+)", code, re.M)
    out += re.findall(r"^typedef[^;(]*?\b(\w+)\s*;", code, re.M)
    out += re.findall(r"^typedef[^;]*?\(\s*\*\s*(\w+)\s*\)", code, re.M)
    out += re.findall(r"^#define\s+(\w+)", code, re.M)
    return sorted(set(out))
bad, stale = [], []
for h in sorted(glob.glob("include/*.h")):
    m = os.path.splitext(os.path.basename(h))[0]
    pre = PREFIX.get(m, m + "_")
    allowed = set(PREFIX_EXCEPT.get(m, "").split())
    for name in exported(open(h, encoding="utf-8", errors="replace").read()):
        if name == m or name.lower().startswith(pre) or name == "DEPLOYSIM_%s_H" % m.upper():
            if name in allowed:
                stale.append("%s: %s carries the prefix now: take it off PREFIX_EXCEPT" % (m, name))
            continue
        if name not in allowed:
            bad.append("%s.h: %s (the room's prefix: %s)" % (m, name, pre))
report(not bad, "every_rooms_exported_names_carry_its_prefix", "\n".join(bad))
report(not stale, "every_prefix_exception_is_still_one", "\n".join(stale))
PY

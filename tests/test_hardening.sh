#!/bin/sh
# SPDX-License-Identifier: MIT
# test_hardening: what a fuzzing campaign found (issue 12): outputs that are
# one file, racing writers, symbolic links, closed pipes and the file size
# limit, oversized and pathological designs, loose command-line edges.
# Prints "ok N - name" or "not ok N - name" per check (counted by tests/run.sh).
D=${DEPLOYSIM:-./deploysim}
case $D in /*) ;; *) D=$(pwd)/$D ;; esac
. tests/tap.sh
# no temporary files (NAME.XXXXXX) left in $T
no_temp() { [ -z "$(ls "$T" | grep -E '\.[A-Za-z0-9]{6}$')" ]; }

# -- 2: outputs compared by file, not by name ------------------------------------
(cd "$T" && "$D" --batch --rext 30 --export out.cfg --trajectory ./out.cfg >/dev/null 2>err); rc=$?
check "export_and_trajectory_naming_one_new_file_differently_are_refused" \
    sh -c "[ $rc -eq 2 ] && [ ! -e '$T/out.cfg' ] && grep -q 'name the same file' '$T/err'"
"$D" --batch --export "$T/real.cfg" >/dev/null 2>&1
ln -s real.cfg "$T/alias.cfg"
"$D" --batch --force --export "$T/real.cfg" --trajectory "$T/alias.cfg" >/dev/null 2>"$T/err"; rc=$?
check "outputs_that_are_one_file_through_a_link_are_refused_even_with_force" \
    sh -c "[ $rc -eq 2 ] && grep -q '^# deploysim design' '$T/real.cfg' && grep -q 'name the same file' '$T/err'"
rm -f "$T/real.cfg" "$T/alias.cfg"

# -- 3: racing writers of one new file: exactly one wins ---------------------------
for k in 1 2 3 4 5 6; do
    ("$D" --batch --export "$T/race.cfg" >/dev/null 2>"$T/race.err$k"; echo $? >"$T/race.rc$k") &
done
wait
wins=$(cat "$T"/race.rc* | grep -c '^0$'); losses=$(cat "$T"/race.rc* | grep -c '^2$')
check "concurrent_exports_to_one_new_file_one_wins_the_others_exit_2" \
    sh -c "[ $wins -eq 1 ] && [ $losses -eq 5 ] && grep -q '^# deploysim design' '$T/race.cfg'"
rm -f "$T"/race.*
check "concurrent_exports_leave_no_temporary_file" no_temp

# -- 8: symbolic links and the program's own outputs -------------------------------
ln -s nowhere "$T/dangling.cfg"; ln -s loop2 "$T/loop1"; ln -s loop1 "$T/loop2"
"$D" --batch --export "$T/dangling.cfg" >/dev/null 2>"$T/err"; rc=$?
check "export_to_a_dangling_link_without_force_is_refused" \
    sh -c "[ $rc -eq 2 ] && [ -L '$T/dangling.cfg' ] && [ ! -e '$T/nowhere' ] && grep -q 'exists' '$T/err'"
"$D" --batch --trajectory "$T/loop1" >/dev/null 2>"$T/err"; rc=$?
check "trajectory_to_a_link_loop_without_force_is_refused" \
    sh -c "[ $rc -eq 2 ] && [ -L '$T/loop1' ] && grep -q 'symbolic link loop' '$T/err'"
rm -f "$T/dangling.cfg" "$T/loop1" "$T/loop2"
"$D" --batch --trajectory /dev/stdout --force >"$T/so.txt" 2>"$T/err"; rc=$?
check "trajectory_onto_the_programs_own_stdout_is_refused_even_with_force" \
    sh -c "[ $rc -eq 2 ] && grep -q 'own standard output' '$T/err'"
rm -f "$T/so.txt"

# -- 7: a closed pipe, the file size limit: the error path cleans up ------------------
R=$(seq -s, 0 2 126)
{ "$D" --batch --rext "$R" --format json --trajectory "$T/pipe.csv" 2>"$T/err"; echo $? >"$T/rc"; } | head -c 10 >/dev/null
rc=$(cat "$T/rc"); rm -f "$T/rc"
check "results_into_a_closed_pipe_stop_quietly_by_sigpipe_and_leave_no_temporary_file" \
    sh -c "[ $rc -eq 141 ] && [ ! -e '$T/pipe.csv' ] && [ ! -s '$T/err' ]"
check "a_closed_pipe_leaves_no_temporary_file" no_temp
if tsan; then
    skip "a_trajectory_past_the_file_size_limit_is_exit_2_and_leaves_nothing" "ThreadSanitizer under ulimit -f"
    skip "the_file_size_limit_leaves_no_temporary_file" "ThreadSanitizer under ulimit -f"
else
(ulimit -f 16; "$D" --batch --trajectory "$T/big.csv" --trajectory-dt 1e-5 >/dev/null 2>"$T/err"); rc=$?
check "a_trajectory_past_the_file_size_limit_is_exit_2_and_leaves_nothing" \
    sh -c "[ $rc -eq 2 ] && [ ! -e '$T/big.csv' ] && grep -q 'File too large' '$T/err'"
check "the_file_size_limit_leaves_no_temporary_file" no_temp
fi
"$D" --list-presets >/dev/full 2>"$T/err"; rc=$?
check "a_preset_listing_that_cannot_be_written_is_exit_2" \
    sh -c "[ $rc -eq 2 ] && grep -q 'cannot write the listing' '$T/err'"

# -- 1: one read budget for a whole load, presets included --------------------------
# presets that each include a file 255 times that names the next preset: with
# a fresh budget per preset this is 255^3 loads (hours)
M="$T/xdg/deploysim/motors"; mkdir -p "$M"
for l in 0 1 2; do
    awk -v f="i$l.cfg" 'BEGIN { for (i = 0; i < 255; i++) printf "@include \"%s\"\n", f }' >"$M/p$l.cfg"
    echo "motor = \"p$((l + 1))\";" >"$M/i$l.cfg"
done
cp configs/motors/faulhaber-2232u012sr.cfg "$M/p3.cfg"
printf '@include "%s/configs/default.cfg"\nmotor = "p0";\n' "$(pwd)" >"$T/nest.cfg"
XDG_CONFIG_HOME="$T/xdg" timeout 120 "$D" --batch "$T/nest.cfg" >/dev/null 2>"$T/err"; rc=$?
check "nested_include_presets_fail_fast_with_one_budget_per_design" \
    sh -c "[ $rc -eq 2 ] && grep -q 'more than 256 files read for one design (includes and presets in all)' '$T/err'"
XDG_CONFIG_HOME="$T/xdg" timeout 120 "$D" --list-presets motor >"$T/out" 2>"$T/err"; rc=$?
check "nested_include_presets_fail_alone_in_the_preset_listing" \
    sh -c "[ $rc -eq 2 ] && grep -q 'motor preset p0: .*more than 256 files read for one design' '$T/err' &&
           grep -q '^p3 ' '$T/out' && grep -q '^faulhaber-2232u012sr ' '$T/out'"
# twenty such presets: the listing's own budget (4096 files) stops it at once
for k in $(seq 10 29); do cp "$M/p0.cfg" "$M/q$k.cfg"; done
XDG_CONFIG_HOME="$T/xdg" timeout 120 "$D" --list-presets motor >"$T/out" 2>"$T/err"; rc=$?
check "many_such_presets_stop_the_listing_with_one_message" \
    sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$T/err') -eq 1 ] && [ ! -s '$T/out' ] &&
           grep -q 'more than 4096 files read for the preset listing' '$T/err'"
rm -rf "$T/xdg" "$T/nest.cfg"

# -- 4: designs larger than a design can be -----------------------------------------
awk 'BEGIN { print "motor = {"; for (i = 0; i < 25000; i++) printf "  k%d = 1;\n", i; print "};" }' >"$T/keys.cfg"
timeout 120 "$D" --batch "$T/keys.cfg" >/dev/null 2>"$T/err"; rc=$?
check "a_design_with_25000_keys_is_refused_before_parsing" \
    sh -c "[ $rc -eq 2 ] && grep -q 'keys.cfg:4097: more than 4096 settings and list items in one file' '$T/err'"
awk 'BEGIN { for (i = 0; i < 22000; i++) printf "# %s\n", "padding padding padding padding padding padding" }' >"$T/big.cfg"
timeout 120 "$D" --batch "$T/big.cfg" >/dev/null 2>"$T/err"; rc=$?
check "a_design_file_over_1_MB_is_refused" \
    sh -c "[ $rc -eq 2 ] && grep -q 'big.cfg: larger than a design file can be (more than 1 MB)' '$T/err'"
rm -f "$T/keys.cfg" "$T/big.cfg"

# -- 6: hexadecimal integers do not wrap ---------------------------------------------
for v in 0x100000005 0xFFFFFFFF 0x8000000000000000L 99999999999999999999L; do
    printf '@include "%s/configs/default.cfg"\nspring = { stiffness = %s; };\n' "$(pwd)" "$v" >"$T/hex.cfg"
    "$D" --batch "$T/hex.cfg" >/dev/null 2>"$T/err"; rc=$?
    check "integer_literal_${v}_is_refused_not_wrapped" \
        sh -c "[ $rc -eq 2 ] && grep -q 'hex.cfg:2: ${v%L}: too large for a whole number' '$T/err'"
done
printf '@include "%s/configs/default.cfg"\ngearbox = { ratio = 0x2B; };\n' "$(pwd)" >"$T/hex.cfg"
"$D" --batch --format json "$T/hex.cfg" >/dev/null 2>"$T/err"
check "a_hexadecimal_integer_that_fits_is_taken" [ $? -eq 0 ]
rm -f "$T/hex.cfg"

# -- 9: text that is not UTF-8 ------------------------------------------------------
printf '@include "%s/configs/default.cfg"\nmotor = { source = "caf\351 \377"; };\n' "$(pwd)" >"$T/latin1.cfg"
"$D" --batch --format json "$T/latin1.cfg" >/dev/null 2>"$T/err"; rc=$?
check "text_that_is_not_utf8_is_refused_at_load_naming_file_line_and_key" \
    sh -c "[ $rc -eq 2 ] && grep -q 'latin1.cfg:2: motor.source: not valid UTF-8 text (byte 0xE9' '$T/err'"
"$D" --batch --format json --set "$(printf 'motor.name=\377')" >/dev/null 2>"$T/err"; rc=$?
check "a_set_text_that_is_not_utf8_is_refused" sh -c "[ $rc -eq 2 ] && grep -q 'not valid UTF-8' '$T/err'"
printf '@include "%s/configs/default.cfg"\nmotor = { source = "Gr\303\266\303\237e \342\202\254 \360\237\224\247"; };\n' "$(pwd)" >"$T/utf8.cfg"
"$D" --batch --format json "$T/utf8.cfg" >"$T/out" 2>&1
check "utf8_text_goes_into_json_as_valid_json" python3 -c '
import json, sys
r = json.loads(open(sys.argv[1], encoding="utf-8").read())
assert any("Gr\u00f6\u00dfe \u20ac \U0001f527" in n for n in r["notes"]), r["notes"]
' "$T/out"
rm -f "$T/latin1.cfg" "$T/utf8.cfg"
# -- 10: libconfig's own leak does not turn exit 2 into 1 under the sanitizer ---------
for s in '"abc"' '""'; do
    printf 'motor = { name %s; };\n' "$s" >"$T/leak.cfg"
    "$D" --batch "$T/leak.cfg" >/dev/null 2>"$T/err"; rc=$?
    check "a_syntax_error_at_the_string_${s}_is_exit_2_under_the_sanitizer_too" \
        sh -c "[ $rc -eq 2 ] && grep -q 'leak.cfg:1: syntax error' '$T/err' && ! grep -q Sanitizer '$T/err'"
done
rm -f "$T/leak.cfg"
# -- 11: loose command-line edges, each refused up front naming the option -----------
"$D" --batch --set simulation.max_steps="100 %" >"$T/out" 2>"$T/err"; rc=$?
check "a_count_with_a_unit_is_refused" \
    sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q -- '--set simulation.max_steps=100 %: .*plain whole number' '$T/err'"
"$D" --list-presets nonsense >"$T/out" 2>"$T/err"; rc=$?
check "list_presets_with_an_unknown_kind_is_exit_2" \
    sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q -- '--list-presets: \"nonsense\"' '$T/err'"
"$D" --list-presets configs/default.cfg >"$T/out" 2>&1
check "list_presets_still_takes_a_design_file" sh -c "[ $? -eq 0 ] && grep -q faulhaber-2232u012sr '$T/out'"
"$D" --list-presets --format csv >"$T/out" 2>"$T/err"; rc=$?
check "list_presets_refuses_csv" \
    sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q -- '--list-presets: --format csv' '$T/err'"
for opt in --trajectory --export --set --rext --model --format --trajectory-dt; do
    "$D" --batch "$opt=" >"$T/out" 2>"$T/err"; rc=$?
    check "an_empty_${opt#--}_value_is_refused_up_front" \
        sh -c "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q -- '^deploysim: $opt' '$T/err'"
done
# -- 12: progress on a terminal, Ctrl-C stops cleanly with what is done ----------------
SLOW="--batch configs/default.cfg --model full --solver dp45 --set motor.inductance=10uH --format json"
if python3 - "$D" "$T" $SLOW <<'PY' 2>"$T/pyerr"
import os, pty, subprocess, sys, time
d, t, args = sys.argv[1], sys.argv[2], sys.argv[3:]
# stderr on a pseudo-terminal: a run that takes over a second shows progress
master, slave = pty.openpty()
env = dict(os.environ, DEPLOYSIM_PROGRESS_AFTER="0.05")  # the run takes ~0.3 s
p = subprocess.Popen([d] + args + ["--rext", "0"], stdout=subprocess.DEVNULL, stderr=slave, env=env)
os.close(slave)
seen = b""
while True:
    try:
        chunk = os.read(master, 4096)
    except OSError:
        break
    if not chunk:
        break
    seen += chunk
p.wait()
assert p.returncode == 0, p.returncode
assert b"deploysim: run 1 of 1 (R_ext 0 ohm): t = " in seen, seen
assert seen.endswith(b"\r\x1b[K"), seen[-40:]  # the line is cleared at the end
PY
then ok "a_run_over_a_second_shows_progress_on_a_terminal_and_clears_it"
else no "a_run_over_a_second_shows_progress_on_a_terminal_and_clears_it" "$(cat "$T/pyerr")"; fi
if python3 - "$D" "$T" $SLOW <<'PY' 2>"$T/pyerr"
import json, os, signal, subprocess, sys, time
d, t, args = sys.argv[1], sys.argv[2], sys.argv[3:]
dfl = lambda: signal.signal(signal.SIGINT, signal.SIG_DFL)
# three quick runs, then slow ones: Ctrl-C during the first slow one
cmd = [d] + args + ["--rext", "50,50,50,0,0,0,0", "--trajectory", t + "/int.csv"]
p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=dfl)
# wait until the runs write rows (the temporary trajectory grows), however
# loaded the machine is, then press Ctrl-C
deadline = time.time() + 20
while time.time() < deadline:
    tmp = [f for f in os.listdir(t) if f.startswith("int.csv.")]
    if tmp and os.path.getsize(os.path.join(t, tmp[0])) > 0:
        break
    time.sleep(0.02)
p.send_signal(signal.SIGINT)
out, err = p.communicate(timeout=20)
assert p.returncode == 130, (p.returncode, err)
rows = [json.loads(l) for l in out.decode().splitlines()]
assert all(r["outcome"] == "latched" for r in rows)
assert b"interrupted: %d of 7 runs done; the trajectory is not written" % len(rows) in err, err
assert len(rows) < 7
assert not any(f.startswith("int.csv") for f in os.listdir(t)), os.listdir(t)
# pressed twice: stop at once, still without leaving the temporary file
p = subprocess.Popen(cmd[:-4] + ["--rext", "0,0", "--trajectory", t + "/int.csv"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=dfl)
time.sleep(0.15)
p.send_signal(signal.SIGINT)
time.sleep(0.01)
p.send_signal(signal.SIGINT)
p.communicate(timeout=20)
assert p.returncode in (-signal.SIGINT, 130), p.returncode
assert not any(f.startswith("int.csv") for f in os.listdir(t)), os.listdir(t)
PY
then ok "ctrl_c_prints_the_runs_done_exits_130_and_leaves_no_temporary_file"
else no "ctrl_c_prints_the_runs_done_exits_130_and_leaves_no_temporary_file" "$(cat "$T/pyerr")"; fi
exit 0

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_e2e: the interactive screen in a real terminal (tmux): start on the
# default design at 100x30, press +, compare the screen with batch mode,
# write with w and load the file back, resize, quit with q.
D=${DEPLOYSIM:-./deploysim}
. tests/tap.sh   # T, ok, no, check
if ! command -v tmux >/dev/null 2>&1; then no "tmux_is_installed"; exit 0; fi
S="deploysim-e2e-$$"
. "$(dirname "$0")/tmux.sh"   # a private tmux server; waits for changes
summary() { grep -E 'R_ext [0-9.]+ (ohm|Ω)' "$T/screen" | tail -n 1; }
rext_of() { summary | sed -E 's/.*R_ext ([0-9.]+) .*/\1/'; }
deploy_of() { summary | sed -E 's/.*deploy ([0-9.e+-]+) s.*/\1/'; }

cd "$T" || exit 1
tmux -f /dev/null new-session -d -s "$S" -x 100 -y 30 \
    "stty -g >'$T/stty.before'; LANG=C.UTF-8 XDG_STATE_HOME='$T/state' '$D' '$OLDPWD/configs/default.cfg'; echo \"EXIT=\$?\" >'$T/exit'; stty -g >'$T/stty.after'; sleep 30"
if wait_for 'deploy [0-9]'; then ok "screen_opens_on_the_default_design"
else no "screen_opens_on_the_default_design" "$(cat "$T/screen")"; fi
r0=$(rext_of); d0=$(deploy_of)

tmux send-keys -t "$S" +
wait_for "R_ext $(awk "BEGIN{print $r0 + 1}") " >/dev/null
r1=$(rext_of); d1=$(deploy_of)
if [ -n "$r0" ] && [ "$r1" != "$r0" ] && [ "$d1" != "$d0" ]; then ok "plus_changes_r_ext_and_the_deploy_time"
else no "plus_changes_r_ext_and_the_deploy_time" "before: $r0 $d0, after: $r1 $d1"; fi

"$D" --batch "$OLDPWD/configs/default.cfg" --rext "$r1" --format json >"$T/batch.json" 2>&1
want=$(python3 -c 'import json,sys; print("%.5g" % json.loads(open(sys.argv[1]).read())["deploy_time_s"])' "$T/batch.json")
if [ -n "$want" ] && [ "$d1" = "$want" ]; then ok "screen_deploy_time_equals_batch_mode"
else no "screen_deploy_time_equals_batch_mode" "screen $d1, batch $want"; fi

# the motor picker lists exactly what --list-presets lists
"$D" --list-presets motor --format json >"$T/presets.json" 2>/dev/null
last=$(python3 -c 'import json,sys; print([json.loads(l)["name"] for l in open(sys.argv[1])][-1])' "$T/presets.json")
tmux send-keys -t "$S" m
# the picker is drawn once its last row is (a capture can catch it half drawn)
wait_for "$last" 200 >/dev/null
missing=$(python3 -c '
import json, sys
names = [json.loads(l)["name"] for l in open(sys.argv[1])]
screen = open(sys.argv[2]).read()
rows = [l for l in screen.splitlines() if any(n in l for n in names)]
print(" ".join(n for n in names if n not in screen) or ("" if len(rows) == len(names) else "extra rows"))
' "$T/presets.json" "$T/screen")
if [ -s "$T/presets.json" ] && [ -z "$missing" ]; then ok "motor_picker_lists_what_list_presets_lists"
else no "motor_picker_lists_what_list_presets_lists" "missing: $missing"; fi
# a framed table; a filter with no match says so, and so does Enter
if grep -q '┌─ motor presets' "$T/screen" && grep -q '└──' "$T/screen"; then ok "the_picker_is_a_framed_table"
else no "the_picker_is_a_framed_table" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" x y z q
if wait_for 'no preset matches "xyzq"'; then ok "a_filter_with_no_match_says_so"
else no "a_filter_with_no_match_says_so" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape
wait_for 'cancelled' >/dev/null

# write: w, clear the offered name, type ours, Enter
tmux send-keys -t "$S" w
wait_for 'write to:' >/dev/null
tmux send-keys -t "$S" C-u "$T/written.cfg" Enter
wait_for 'wrote ' >/dev/null
if [ -f "$T/written.cfg" ]; then ok "w_writes_the_design"; else no "w_writes_the_design" "$(cat "$T/screen")"; fi
"$D" --batch "$T/written.cfg" --format json >"$T/back.json" 2>&1
# the same results; only the notes differ (the written file stands alone: it
# names its presets in comments, with every value written out)
strip_notes() { sed 's/,"notes":\[.*\]}$/}/' "$1"; }
if [ "$(strip_notes "$T/batch.json")" = "$(strip_notes "$T/back.json")" ]; then ok "written_design_loads_back_to_the_same_result"
else no "written_design_loads_back_to_the_same_result" "$(cat "$T/batch.json" "$T/back.json")"; fi

# M shows the motorisation margins in place of the plots (the default
# design has no Coulomb torque: infinite margins), and M again goes back
tmux send-keys -t "$S" M
if wait_for 'motorisation margins: infinite'; then ok "M_shows_the_motorisation_margins"
else no "M_shows_the_motorisation_margins" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" M
if wait_for 'theta \['; then ok "M_again_shows_the_plots"; else no "M_again_shows_the_plots" "$(cat "$T/screen")"; fi

# resize at any moment
alive=1
# (each size is waited for: the screen redrawn at it, its last row that
# size's key line or the too-small notice)
for size in "60 20" "40 12" "100 30"; do
    set -- $size
    tmux resize-window -t "$S" -x "$1" -y "$2" 2>/dev/null
    wait_until '[ "$(wc -l <"$T/screen")" -eq '"$2"' ] && grep -Eq "help|too small" "$T/screen"' || alive=0
    [ -e "$T/exit" ] && alive=0
done
tmux resize-window -t "$S" -x 40 -y 12
wait_for 'too small' >/dev/null
cp "$T/screen" "$T/small"
tmux resize-window -t "$S" -x 100 -y 30
if [ $alive -eq 1 ] && [ ! -e "$T/exit" ]; then ok "resizing_does_not_crash"; else no "resizing_does_not_crash"; fi
if grep -q 'too small' "$T/small"; then ok "a_too_small_terminal_says_so"; else no "a_too_small_terminal_says_so" "$(cat "$T/small")"; fi
if wait_for 'deploy [0-9]'; then ok "screen_redraws_after_growing_back"; else no "screen_redraws_after_growing_back" "$(cat "$T/screen")"; fi

tmux send-keys -t "$S" q
wait_file "$T/exit"
if grep -q 'EXIT=0' "$T/exit" 2>/dev/null; then ok "q_gives_the_shell_back_with_status_0"
else no "q_gives_the_shell_back_with_status_0" "$(cat "$T/exit" 2>/dev/null) $(screen)"; fi
wait_file "$T/stty.after"
if [ -s "$T/stty.before" ] && cmp -s "$T/stty.before" "$T/stty.after"; then ok "terminal_modes_are_restored_after_q"
else no "terminal_modes_are_restored_after_q"; fi
tmux kill-session -t "$S" 2>/dev/null

# paper-table1 at 80x24: every warning batch mode prints is on the sheet in
# full, wrapped at word boundaries (End shows the last rows), and in the log
S="paper"
tmux -f /dev/null new-session -d -s "$S" -x 80 -y 24 \
    "LANG=C.UTF-8 XDG_STATE_HOME='$T/state2' '$D' '$OLDPWD/configs/paper-table1.cfg'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
key_wait 'grep -q disagree "$T/screen"' End
"$D" --batch "$OLDPWD/configs/paper-table1.cfg" --format json 2>/dev/null >"$T/paper.json"
missing=$(python3 -c '
import json, sys, re
ws = json.loads(open(sys.argv[1]).read())["warnings"]
lines = [l[:45].lstrip("!\u26a0=") for l in open(sys.argv[2], encoding="utf-8").read().splitlines()]
text = re.sub(r"\s+", " ", " ".join(lines))
print(" | ".join(w for w in ws if re.sub(r"\s+", " ", w) not in text))
' "$T/paper.json" "$T/screen")
if [ -s "$T/paper.json" ] && [ -z "$missing" ]; then ok "warnings_batch_prints_are_on_the_sheet_in_full_at_80x24"
else no "warnings_batch_prints_are_on_the_sheet_in_full_at_80x24" "missing: $missing
$(cat "$T/screen")"; fi
# the rows the warnings are about are marked
if grep -Eq '^(!|⚠) back_emf_constant' "$T/screen" || key_wait 'grep -Eq "^(!|⚠) back_emf_constant" "$T/screen"' Home; then
    ok "rows_a_warning_is_about_are_marked"
else no "rows_a_warning_is_about_are_marked" "$(screen)"; fi
tmux send-keys -t "$S" L
wait_for 'messages of this session' >/dev/null
if grep -q 'energy balance' "$T/screen" && grep -q 'back_emf_constant' "$T/screen" &&
   grep -q 'warning (family): R_ext 0 ohm' "$T/screen"; then ok "L_lists_the_session_messages"
else no "L_lists_the_session_messages" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" q
# the results pane at 80x24: zeta, latch energy, peak current, warnings
wait_until '! grep -q "messages of this session" "$T/screen" && grep -Eq "deploy [0-9]" "$T/screen"'
if grep -q 'latch KE' "$T/screen" && grep -Eq '(ζ|zeta) [0-9]' "$T/screen" && grep -q '2 warnings' "$T/screen"; then
    ok "results_pane_is_visible_at_80x24"
else no "results_pane_is_visible_at_80x24" "$(cat "$T/screen")"; fi
# at 80 columns the summary and key lines drop whole fields, never cut one
sum=$(grep -E '^ R_ext [0-9.]+ Ω' "$T/screen" | tail -n 1 | sed 's/ *$//')
keys=$(tail -n 1 "$T/screen" | sed 's/ *$//')
if printf '%s' "$sum" | grep -Eq '(°/s|model|[0-9] s)$' && printf '%s' "$keys" | grep -q '? help$'; then
    ok "summary_and_key_lines_keep_whole_fields_at_80_columns"
else no "summary_and_key_lines_keep_whole_fields_at_80_columns" "[$sum] [$keys]"; fi
# a value with an exponent keeps it at 80 columns (the maxon RE 25's
# derived viscous friction was shown as "8.62493e-")
tmux send-keys -t "$S" m C-u r e 2 5 Enter
wait_for 'preset maxon-re25' >/dev/null
if grep -Eq 'viscous_friction +[0-9.]+e-[0-9]+ N m s/rad' "$T/screen"; then ok "an_exponent_is_never_cut_at_80_columns"
else no "an_exponent_is_never_cut_at_80_columns" "$(cat "$T/screen")"; fi
# a value derived from datasheet figures is marked in the margin, colour or not
if grep -Eq '^= viscous_friction' "$T/screen"; then ok "derived_rows_are_marked_without_colour"
else no "derived_rows_are_marked_without_colour" "$(cat "$T/screen")"; fi
# a family typed with blanks is taken
tmux send-keys -t "$S" f C-u "0 10 20" Enter
if wait_for '20 Ω' && ! grep -q 'unknown unit' "$T/screen"; then ok "a_family_typed_with_blanks_is_taken"
else no "a_family_typed_with_blanks_is_taken" "$(cat "$T/screen")"; fi
# the read-out cursor and zoom
tmux send-keys -t "$S" ']'
if wait_for 'cursor t [0-9.]+ s'; then ok "the_plot_cursor_reads_out_t_theta_omega"
else no "the_plot_cursor_reads_out_t_theta_omega" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape z
if wait_for 'zoom: z'; then ok "z_zooms_the_time_axis_to_the_current_design"
else no "z_zooms_the_time_axis_to_the_current_design" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null

# w over an existing design keeps the file as written, changing only the
# value that changed, in its unit; the file prompts expand ~, complete with
# Tab, and say why nothing was written
mkdir -p "$T/home"
cp "$OLDPWD/configs/paper-table1.cfg" "$T/home/mine.cfg"
: >"$T/home/abc-design.cfg"
S="edit"
tmux -f /dev/null new-session -d -s "$S" -x 100 -y 30 \
    "HOME='$T/home' LANG=C.UTF-8 XDG_STATE_HOME='$T/state3' '$D' '$T/home/mine.cfg'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" +
wait_for 'R_ext 51 ' >/dev/null
tmux send-keys -t "$S" w
wait_for 'write to:' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'overwrite\?' >/dev/null
tmux send-keys -t "$S" y
wait_for 'wrote ' >/dev/null
changed=$(diff "$OLDPWD/configs/paper-table1.cfg" "$T/home/mine.cfg" | grep -c '^[<>]')
if [ "$changed" -eq 2 ] && grep -q '^  external_resistance = "51 ohm";       # sec. VI-B' "$T/home/mine.cfg"; then
    ok "w_over_a_design_changes_only_the_changed_value_in_its_unit"
else no "w_over_a_design_changes_only_the_changed_value_in_its_unit" "$(diff "$OLDPWD/configs/paper-table1.cfg" "$T/home/mine.cfg")"; fi
tmux send-keys -t "$S" w C-u '~/abc' Tab
if wait_for 'write to: ~/abc-design\.cfg'; then ok "tab_completes_a_file_name_after_tilde"
else no "tab_completes_a_file_name_after_tilde" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" C-u Enter
if wait_for 'no file name given'; then ok "an_empty_file_name_says_so"
else no "an_empty_file_name_says_so" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" w C-u '~' Enter
if wait_for 'is a folder: nothing written'; then ok "writing_to_a_folder_refuses_at_once"
else no "writing_to_a_folder_refuses_at_once" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" w C-u '/proc/x.cfg' Enter
if wait_for 'write failed'; then ok "a_failed_write_says_it_failed_and_why"
else no "a_failed_write_says_it_failed_and_why" "$(cat "$T/screen")"; fi
# several completions are listed above the prompt
: >"$T/home/two-a.cfg"; : >"$T/home/two-b.cfg"
tmux send-keys -t "$S" w C-u '~/two' Tab
if wait_for '2 matches: ' && grep -q 'two-a\.cfg' "$T/screen" && grep -q 'two-b\.cfg' "$T/screen" &&
   grep -q 'write to: ~/two-' "$T/screen"; then ok "tab_lists_several_matches"
else no "tab_lists_several_matches" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Escape
tmux kill-session -t "$S" 2>/dev/null

# a design in C: its temperatures are shown, nudged and written in C
{ cat "$OLDPWD/configs/default.cfg"; echo 'environment = { temperature = "-40 C"; };  # cold soak'; } >"$T/home/cold.cfg"
S="celsius"
tmux -f /dev/null new-session -d -s "$S" -x 100 -y 30 \
    "LANG=C.UTF-8 XDG_STATE_HOME='$T/state3' '$D' '$T/home/cold.cfg'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" / e n v i r o n m e n t . t e m p Enter
if wait_for '^ environment\.temperature = -40 C = 233\.15 K'; then ok "a_temperature_is_shown_in_the_files_unit"
else no "a_temperature_is_shown_in_the_files_unit" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" Right
wait_for '^ environment\.temperature = -39 C' >/dev/null
tmux send-keys -t "$S" w
wait_for 'write to:' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'overwrite\?' >/dev/null
tmux send-keys -t "$S" y
if wait_for 'wrote .*1 value changed' && grep -q '^environment = { temperature = "-39 C"; };  # cold soak$' "$T/home/cold.cfg"; then
    ok "w_writes_a_changed_temperature_in_C_in_place"
else no "w_writes_a_changed_temperature_in_C_in_place" "$(cat "$T/screen"; tail -n 2 "$T/home/cold.cfg")"; fi
tmux kill-session -t "$S" 2>/dev/null

# every terminal type users log in with, with and without colour: Home/End
# jump (tmux sends \e[1~ and \e[4~ whatever TERM says), PgDn scrolls a page,
# F1 is help, q quits
for term in xterm xterm-256color screen screen-256color tmux-256color vt100 linux; do
    rm -f "$T/exit"
    tmux -f /dev/null new-session -d -s "t-$term" -x 80 -y 24 \
        "TERM=$term NO_COLOR=$([ $term = vt100 ] && echo 1) '$D' '$OLDPWD/configs/default.cfg'; echo \"EXIT=\$?\" >'$T/exit'; sleep 30"
    S="t-$term"
    keys=ok
    if wait_for 'deploy [0-9]'; then
        tmux send-keys -t "$S" End
        wait_for '^ *MC yield.*\[?' 40 >/dev/null || keys="End: $(tail -n 6 "$T/screen")"
        tmux send-keys -t "$S" Home
        wait_for '^ motor\.name = ' 40 >/dev/null || keys="$keys Home: $(tail -n 6 "$T/screen")"
        # PgDn: a page on, the first row gone (the screen before the key
        # has motor rows too: wait for both)
        tmux send-keys -t "$S" NPage
        wait_until 'grep -Eq "^ (gearbox|motor)\.[a-z_]+ = " "$T/screen" && ! grep -q "^ motor\.name = " "$T/screen"' ||
            keys="$keys PgDn: $(tail -n 6 "$T/screen")"
        tmux send-keys -t "$S" F1
        wait_for 'deploysim keys' 40 >/dev/null || keys="$keys F1: $(head -n 2 "$T/screen")"
        if [ $term = xterm ]; then
            # at 80 columns the picker's figures are cut between figures, never inside a number
            tmux send-keys -t "$S" x
            wait_for 'deploy [0-9]' >/dev/null
            tmux send-keys -t "$S" g
            # (wait for the rows too: a picker captured half drawn has its frame only)
            if wait_for 'gearhead presets' 40 && wait_for 'ratio 159, ' 40 &&
               ! grep -Eq '(ratio|efficiency|back-drive) [0-9.]*[0-9.] *│' "$T/screen" &&
               ! grep -Eq '[0-9]\. *│' "$T/screen"; then ok "the_picker_never_cuts_a_number_at_80_columns"
            else no "the_picker_never_cuts_a_number_at_80_columns" "$(cat "$T/screen")"; fi
            tmux send-keys -t "$S" Escape F1
            wait_for 'deploysim keys' 40 >/dev/null
        fi
        tmux send-keys -t "$S" x
        wait_for 'deploy [0-9]' >/dev/null
        tmux send-keys -t "$S" q
        wait_file "$T/exit"
    fi
    if grep -q 'EXIT=0' "$T/exit" 2>/dev/null; then ok "runs_and_quits_on_TERM_$term"
    else no "runs_and_quits_on_TERM_$term" "$(cat "$T/screen")"; fi
    if [ "$keys" = ok ]; then ok "home_end_pgdn_f1_work_on_TERM_$term"
    else no "home_end_pgdn_f1_work_on_TERM_$term" "$keys"; fi
    tmux kill-session -t "$S" 2>/dev/null
done

# a dropped connection (SIGHUP) with unsaved changes leaves a recovery file of
# that session, naming its design; two sessions dropped together leave two
rm -f "$T/exit" "$T/exit2"
pid_of() { pgrep -P "$(tmux display-message -p -t "$1" '#{pane_pid}')" 2>/dev/null | head -n 1; }
tmux -f /dev/null new-session -d -s hup -x 100 -y 30 \
    "XDG_STATE_HOME='$T/state' '$D' '$OLDPWD/configs/default.cfg' 2>'$T/hup.err'; echo \"EXIT=\$?\" >'$T/exit'; sleep 30"
tmux -f /dev/null new-session -d -s hup2 -x 100 -y 30 \
    "XDG_STATE_HOME='$T/state' '$D' '$OLDPWD/configs/default.cfg'; echo \"EXIT=\$?\" >'$T/exit2'; sleep 30"
S=hup; wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t hup + +
wait_for 'R_ext 52 ' >/dev/null
S=hup2; wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t hup2 -
wait_for 'R_ext 49 ' >/dev/null
p1=$(pid_of hup); p2=$(pid_of hup2)
[ -n "$p1" ] && [ -n "$p2" ] && kill -HUP "$p1" "$p2"
wait_until '[ -s "$T/exit" ] && [ -s "$T/exit2" ]'
nrec=$(ls "$T/state/deploysim/" 2>/dev/null | grep -c '^recovery-default-.*\.cfg$')
r52=""; r49=""
for f in "$T/state/deploysim"/recovery-default-*.cfg; do
    [ -f "$f" ] || continue
    j=$("$D" --batch "$f" --format json 2>/dev/null)
    case "$j" in *'"r_ext_ohm":52,'*) r52=$f ;; *'"r_ext_ohm":49,'*) r49=$f ;; esac
done
if [ "$nrec" = 2 ] && [ -n "$r52" ] && [ -n "$r49" ]; then
    ok "two_sessions_hung_up_together_leave_one_recovery_file_each"
else no "two_sessions_hung_up_together_leave_one_recovery_file_each" "pids $p1 $p2; $(ls -l "$T/state/deploysim" 2>&1)"; fi
if head -n 1 "$r52" 2>/dev/null | grep -q "^# deploysim recovery file of: .*/configs/default.cfg$"; then
    ok "the_recovery_file_names_its_design"
else no "the_recovery_file_names_its_design" "$(head -n 2 "$r52" 2>&1)"; fi
if grep -q 'SIGHUP\|Hangup' "$T/hup.err" && grep -q 'written to .*recovery-default-' "$T/hup.err"; then
    ok "the_hangup_says_where_the_changes_went"
else no "the_hangup_says_where_the_changes_went" "$(cat "$T/hup.err")"; fi
tmux kill-session -t hup 2>/dev/null; tmux kill-session -t hup2 2>/dev/null
S="again"
tmux -f /dev/null new-session -d -s "$S" -x 100 -y 30 \
    "XDG_STATE_HOME='$T/state' '$D' '$OLDPWD/configs/default.cfg'; sleep 30"
# the notice is wrapped over lines, in full, with the file's name
joined() { tr -s ' \n' '  ' <"$T/screen"; }
# (both files: issue 27 item 5)
pat='2 dropped sessions.* were saved: .*recovery-default-[0-9TZ-]+\.cfg, .*recovery-default-[0-9TZ-]+\.cfg \(o opens the newest'
wait_until 'joined | grep -Eq "$pat"'
if joined | grep -Eq "$pat"; then ok "the_next_start_says_where_the_recovery_files_are"
else no "the_next_start_says_where_the_recovery_file_is" "$(cat "$T/screen")"; fi
tmux send-keys -t "$S" o
if wait_for 'open: .*recovery-default-[0-9TZ-]+\.cfg'; then ok "o_after_the_recovery_notice_offers_that_file"
else no "o_after_the_recovery_notice_offers_that_file" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null
# another design is not offered this design's file
S="other"
tmux -f /dev/null new-session -d -s "$S" -x 100 -y 30 \
    "XDG_STATE_HOME='$T/state' '$D' '$OLDPWD/configs/paper-table1.cfg'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
if ! joined | grep -q 'recovery'; then ok "another_design_is_not_offered_the_recovery_file"
else no "another_design_is_not_offered_the_recovery_file" "$(cat "$T/screen")"; fi
tmux kill-session -t "$S" 2>/dev/null

# where no recovery file can be written, SIGTERM says so (not a silent 143)
rm -f "$T/exit"
: >"$T/blocked"
S="term"
tmux -f /dev/null new-session -d -s "$S" -x 100 -y 30 \
    "XDG_STATE_HOME='$T/blocked' '$D' '$OLDPWD/configs/default.cfg' 2>'$T/term.err'; echo \"EXIT=\$?\" >'$T/exit'; sleep 30"
wait_for 'deploy [0-9]' >/dev/null
tmux send-keys -t "$S" +
wait_for 'R_ext 51 ' >/dev/null
p=$(pid_of "$S"); [ -n "$p" ] && kill -TERM "$p"
wait_file "$T/exit"
if grep -q 'EXIT=143' "$T/exit" 2>/dev/null && grep -q 'could NOT be saved: .*blocked' "$T/term.err"; then
    ok "an_unwritable_recovery_file_is_reported_on_sigterm"
else no "an_unwritable_recovery_file_is_reported_on_sigterm" "$(cat "$T/exit" "$T/term.err" 2>&1)"; fi
tmux kill-session -t "$S" 2>/dev/null
exit 0

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_cli: the one option parser (src/cli.c, getopt_long): "--" ends the
# options, whole names only, "--opt value" and "--opt=value" alike, a value
# option given twice is refused (exit 2) unless it is repeatable, and
# combinations that would do nothing are refused with the reason.
# Prints "ok N - name" or "not ok N - name" per check (counted by run.sh).
D=${DEPLOYSIM:-./deploysim}
case $D in /*) ;; *) D=$(pwd)/$D ;; esac
. tests/tap.sh
# refused NAME PATTERN ARGS...: exit 2, PATTERN in the message, no output
refused() {
    name=$1; pat=$2; shift 2
    "$D" "$@" >"$T/out" 2>"$T/err"; rc=$?
    if [ "$rc" -eq 2 ] && grep -q -- "$pat" "$T/err" && [ ! -s "$T/out" ]; then ok "$name"
    else no "$name" "rc=$rc $(cat "$T/err")"; fi
}

CFG=$(pwd)/configs/default.cfg
cp "$CFG" "$T/-dash.cfg"
(cd "$T" && "$D" --batch --rext 50 -- -dash.cfg >out 2>err); rc=$?
if [ "$rc" -eq 0 ] && grep -q -- '-dash.cfg' "$T/out"; then ok "double_dash_ends_the_options_so_a_design_may_start_with_a_dash"
else no "double_dash_ends_the_options_so_a_design_may_start_with_a_dash" "rc=$rc $(cat "$T/err")"; fi
refused "a_word_starting_with_a_dash_before_double_dash_is_an_unknown_option" "unknown option -dash.cfg" \
    --batch -dash.cfg

"$D" --batch --rext 50 --format json "$CFG" >"$T/a" 2>&1
"$D" --batch --rext=50 --format=json "$CFG" >"$T/b" 2>&1
if cmp -s "$T/a" "$T/b" && [ -s "$T/a" ]; then ok "opt_value_and_opt_equals_value_are_the_same"
else no "opt_value_and_opt_equals_value_are_the_same"; fi

refused "an_abbreviated_option_is_unknown" "unknown option --bat " --bat "$CFG"
refused "a_flag_with_a_value_is_unknown" "unknown option --batch=1" --batch=1 "$CFG"
refused "a_missing_value_is_named" "--rext needs a value" --batch "$CFG" --rext
refused "an_empty_value_is_named" "--trajectory: an empty value" --batch "$CFG" --trajectory=

for opt in "--trajectory $T/t1.csv --trajectory $T/t2.csv" "--export $T/e1.cfg --export $T/e2.cfg" \
           "--format json --format csv" "--rext 10 --rext 20" "--model full --model reduced" \
           "--report $T/r1.md --report $T/r2.md"; do
    first=$(printf '%s' "$opt" | cut -d' ' -f1)
    # shellcheck disable=SC2086
    refused "repeated_${first#--}_is_refused" "$first given twice: it takes one value" --batch "$CFG" $opt
done
if [ ! -e "$T/t1.csv" ] && [ ! -e "$T/t2.csv" ] && [ ! -e "$T/e1.cfg" ] && [ ! -e "$T/r1.md" ]; then
    ok "a_refused_command_line_writes_nothing"
else no "a_refused_command_line_writes_nothing"; fi

"$D" --batch --rext 50 "$CFG" --set spring.stiffness=0.2 --set "spring.stiffness=0.15 N m/rad" \
    --format json >"$T/s" 2>&1; rc=$?
"$D" --batch --rext 50 "$CFG" --format json >"$T/s0" 2>&1
if [ "$rc" -eq 0 ] && cmp -s "$T/s" "$T/s0"; then ok "set_is_repeatable_and_the_last_assignment_wins"
else no "set_is_repeatable_and_the_last_assignment_wins" "$(cat "$T/s")"; fi

M="r_ext=50ohm,deploy_time=10s"
refused "calibrate_with_monte_carlo_is_refused_with_the_reason" "--calibrate fits the design itself.*not with --monte-carlo" \
    --batch "$CFG" --calibrate spring.stiffness --measured "$M" --monte-carlo 10
refused "calibrate_with_cases_is_refused_with_the_reason" "not with --cases" \
    --batch "$CFG" --calibrate spring.stiffness --measured "$M" --cases
refused "calibrate_with_worst_case_is_refused_with_the_reason" "not with --worst-case" \
    --batch "$CFG" --calibrate spring.stiffness --measured "$M" --worst-case
refused "report_with_monte_carlo_is_refused_with_the_reason" "--report draws the design's --rext family: not with --monte-carlo" \
    --batch "$CFG" --report "$T/r.md" --monte-carlo 10
# --list-cases: the design's case names, one a line (after --set), running
# nothing; JSON one object per case; csv, --list-presets and a design that
# does not load refused naming the file
out=$("$D" --list-cases configs/cases-example.cfg --set cases.windy.environment.air_density=1.2 2>"$T/err"); rc=$?
if [ "$rc" -eq 0 ] && [ "$out" = "cold
hot
windy" ] && [ ! -s "$T/err" ]; then ok "list_cases_prints_the_case_names_one_a_line"
else no "list_cases_prints_the_case_names_one_a_line" "rc=$rc $out $(cat "$T/err")"; fi
out=$("$D" --list-cases configs/ground-vs-orbit.cfg --format json | sed -n 2p)
if [ "$out" = '{"case":"orbit","sets":{"environment.gravity":0,"environment.air_density":0,"offloader.mass":0,"offloader.friction":0}}' ]
then ok "list_cases_in_json_gives_each_case_with_the_values_it_sets"
else no "list_cases_in_json_gives_each_case_with_the_values_it_sets" "$out"; fi
out=$("$D" --list-cases "$CFG" 2>&1); rc=$?
if [ "$rc" -eq 0 ] && [ -z "$out" ]; then ok "list_cases_prints_nothing_for_a_design_without_cases"
else no "list_cases_prints_nothing_for_a_design_without_cases" "rc=$rc $out"; fi
refused "list_cases_in_csv_is_refused" "--list-cases: --format csv is not supported" --list-cases --format csv
refused "list_cases_with_list_presets_is_refused" "one at a time" --list-cases --list-presets
printf 'cases = { cold = { spring = { stifness = 0.1; }; }; };\n' >"$T/badcase.cfg"
refused "list_cases_of_a_bad_design_names_file_line_and_key" "badcase.cfg:1: cases.cold.spring.stifness: unknown key" \
    --list-cases "$T/badcase.cfg"

# the screen refuses what it would ignore (issue 27, item 7): every option
# only batch mode takes, given without --batch, is exit 2 naming it (and
# what the screen has instead), before anything runs; what the screen
# honours (--set, --ascii, --model, --solver, one --rext) still reaches it
bad=""
for args in "--sweep spring.stiffness=0.1:0.2:0.05" "--solve deploy_time=8s" "--design-window" "--cases" \
            "--worst-case" "--monte-carlo 10" "--format json" "--quiet" "--trajectory $T/t.csv" \
            "--export $T/e.cfg" "--rext 10,20" "--sensitivity" "--sensitivity-all 10%"; do
    opt=${args%% *}
    # shellcheck disable=SC2086
    out=$("$D" configs/cases-example.cfg $args </dev/null 2>&1); rc=$?
    case "$out" in *"$opt"*"--batch"*|*"$opt:"*"screen"*) ;; *) bad="$bad
$args: $out" ;; esac
    [ "$rc" -eq 2 ] || bad="$bad
$args: exit $rc"
done
[ ! -e "$T/t.csv" ] && [ ! -e "$T/e.cfg" ] || bad="$bad
a file was written"
if [ -z "$bad" ]; then ok "the_screen_refuses_every_batch_only_option_naming_it"
else no "the_screen_refuses_every_batch_only_option_naming_it" "$bad"; fi
out=$("$D" configs/cases-example.cfg --set spring.stiffness=0.1 --ascii --model full --solver exact --rext 30 \
      </dev/null 2>&1)
case "$out" in *"needs a terminal"*) ok "the_screen_takes_set_ascii_model_solver_and_one_rext" ;;
*) no "the_screen_takes_set_ascii_model_solver_and_one_rext" "$out" ;; esac

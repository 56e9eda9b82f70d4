#!/bin/sh
# SPDX-License-Identifier: MIT
# test_completion: the bash and zsh completion generated from the program's
# tables (completion/gen.sh) offer the options, the keys with their units
# (only where the number typed is in the key's range in them: never -40 K),
# the choices, the preset names, the --solve quantities, the case names of
# the design on the command line (--case, --set cases.NAME.), the keys of a
# case and of the tolerances, the --format words and files; and the options
# they know are exactly those the parser takes.
D=${DEPLOYSIM:-./deploysim}
export LC_ALL=C
. tests/tap.sh
check() { if [ "$2" = "$3" ]; then ok "$1"; else no "$1" "expected: $3
got:      $2"; fi; }

if sh completion/gen.sh "$D" bash >"$T/deploysim.bash" 2>"$T/err" && bash -n "$T/deploysim.bash"; then
    ok "bash_completion_is_generated_and_parses"
else no "bash_completion_is_generated_and_parses" "$(cat "$T/err")"; exit 0; fi

# every option the parser source names ("--x" literals, getopt_long rows)
# is in --help, and so in the completion; every option --help shows is one
# the parser takes (not "unknown option")
src=$( { grep -oh '"--[a-z][a-z-]*"' src/cli.c src/batch_calib.c src/batch_files.c 2>/dev/null | tr -d '"';
         grep -oh '{ *"[a-z][a-z-]*", *\(no\|required\|optional\)_argument' src/*.c 2>/dev/null |
             sed 's/{ *"\([a-z-]*\)".*/--\1/'; } | grep -v '^--print-' | sort -u)
help=$("$D" --help | grep -o -- '--[a-z][a-z-]*' | sort -u)
missing=$(printf '%s\n' "$src" | while read -r o; do printf '%s\n' "$help" | grep -qx -- "$o" || echo "$o"; done)
if [ -n "$src" ] && [ -z "$missing" ]; then ok "every_option_the_parser_takes_is_in_help"
else no "every_option_the_parser_takes_is_in_help" "not in --help: $missing"; fi
unknown=$(printf '%s\n' "$help" | while read -r o; do
    "$D" "$o" </dev/null 2>&1 | grep -q 'unknown option' && echo "$o"; done)
if [ -z "$unknown" ]; then ok "every_option_in_help_is_one_the_parser_takes"
else no "every_option_in_help_is_one_the_parser_takes" "$unknown"; fi

# complete LINE (the cursor at its end, AFTER after it) as bash would, one
# reply a line
cat >"$T/run.bash" <<'EOF'
. "$1"
line=$2
COMP_LINE=$line$3; COMP_POINT=${#line}
read -ra COMP_WORDS <<<"$line"
COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
[[ $line == *' ' ]] && COMP_CWORD=$((COMP_CWORD + 1))
_deploysim
printf '%s\n' "${COMPREPLY[@]}" | sort
EOF
comp() { (cd "$T/cwd" && bash "$T/run.bash" "$T/deploysim.bash" "$D $1" "$2" | tr '\n' ' ' | sed 's/ $//'); }
mkdir -p "$T/cwd/sub" && : >"$T/cwd/design.cfg" && : >"$T/cwd/samples.csv"

opts=$(comp "--")
all=1
for o in $help; do case " $opts " in *" $o "*) ;; *) all=0; echo "# missing: $o" ;; esac; done
if [ "$all" = 1 ]; then ok "bash_offers_every_option_in_help"; else no "bash_offers_every_option_in_help"; fi
check "bash_completes_an_option_prefix" "$(comp "--monte")" "--monte-carlo"
check "bash_offers_the_format_words" "$(comp "--batch --format ")" "csv json text"
check "bash_completes_format_after_an_equals_sign" "$(comp "--format=j")" "json"
check "bash_offers_the_solvers" "$(comp "--solver ")" "auto dp45 exact rodas4"
check "bash_offers_the_preset_kinds_to_list" "$(comp "--list-presets g")" "gearhead"
check "bash_completes_a_set_key_with_an_equals_sign" "$(comp "--set spring.stiff")" "spring.stiffness="
# the units: the one it is shown in (uH), then SI (H), appended to the number
check "bash_offers_the_keys_units_after_a_number" "$(comp "--set motor.inductance=2")" "2H 2uH"
# 180 H is beyond the key's range (at most 10 H): 180 uH only
check "bash_offers_only_the_units_the_number_is_in_range_in" "$(comp "--set motor.inductance=180")" "180uH"
check "bash_offers_the_si_unit_of_a_key_shown_in_si" "$(comp "--set spring.stiffness=0.1")" "0.1N*m/rad"
# an empty value lists the units and leaves the line as it is (the empty
# reply keeps readline from inserting one)
check "bash_lists_a_keys_unit_without_inserting_it" "$(comp "--set spring.stiffness=")" " N*m/rad"
check "bash_offers_a_temperature_in_celsius_or_kelvin" "$(comp "--set environment.temperature=20")" "20C 20K"
# a unit is offered only where the number is in the key's range in it:
# -40 C is 233.15 K, -40 K is no temperature (issue 33, item 4)
check "bash_offers_a_negative_temperature_in_celsius_only" "$(comp "--set environment.temperature=-40")" "-40C"
check "bash_offers_no_unit_below_absolute_zero" "$(comp "--set environment.temperature=-300")" ""
check "bash_offers_no_unit_for_a_negative_stiffness" "$(comp "--set spring.stiffness=-1")" ""
check "bash_offers_a_swept_temperature_range_in_celsius_only" \
    "$(comp "--sweep environment.temperature=-40:85:5")" "5C"
# every temperature key of the settings table, in a case too: never -40K
temps=$("$D" --print-man-files | awk '/^\.B / { k = $2 } /^In K;/ { print k }')
bad=
for k in $temps; do
    for w in "--set $k=-40" "--set cases.cold.$k=-40" "--sweep $k=-40:0:1"; do
        case " $(comp "$w") " in *K\ *) bad="$bad
$w: $(comp "$w")" ;; esac
    done
done
if [ -n "$temps" ] && [ -z "$bad" ]; then ok "bash_never_offers_a_temperature_below_0_K"
else no "bash_never_offers_a_temperature_below_0_K" "keys: $temps$bad"; fi
check "bash_offers_a_choice_keys_words" "$(comp "--set simulation.model=")" "auto full reduced"
check "bash_completes_the_set_form_with_an_equals_sign" "$(comp "--set=simulation.solver=r")" "rodas4"
# preset names come from the program's listing
want=$("$D" --list-presets gearhead | awk 'NR > 1 && substr($0, 1, 1) != " " {print $1}' | sort | tr '\n' ' ' | sed 's/ $//')
check "bash_offers_the_gearhead_presets_for_set_gearbox" "$(comp "--set gearbox=")" "$want"
case " $(comp "--set motor=maxon") " in
*" maxon-re25-118752 "*) ok "bash_offers_a_motor_preset_by_prefix" ;;
*) no "bash_offers_a_motor_preset_by_prefix" "$(comp "--set motor=maxon")" ;;
esac
check "bash_sweeps_only_numeric_keys" "$(comp "--sweep simulation.")" \
    "simulation.atol= simulation.max_time= simulation.rtol="
check "bash_completes_the_last_key_of_a_calibrate_list" \
    "$(comp "--calibrate gearbox.backdrive_efficiency,panel.hinge_friction_t")" \
    "gearbox.backdrive_efficiency,panel.hinge_friction_torque"
check "bash_completes_design_files" "$(comp "--batch des")" "design.cfg"
check "bash_completes_a_samples_file" "$(comp "--summarize sam")" "samples.csv"
check "bash_offers_nothing_for_a_number" "$(comp "--rext ")" ""
# the solve quantities, from the program's own table (src/run.c)
quants=$(sed -n 's/^ *\[RUN_Q_[A-Z_]*\] = { "\([a-z_]*\)".*/\1/p' src/run.c | sort | tr '\n' ' ' | sed 's/ $//')
check "bash_offers_every_solve_quantity" "$(comp "--batch --solve " | sed 's/=//g')" "$quants"
check "bash_completes_a_solve_quantity" "$(comp "--batch --solve dep")" "deploy_time="
check "bash_completes_a_solve_quantity_after_an_equals_sign" "$(comp "--solve=latch_s")" "latch_speed="
check "bash_offers_a_solve_quantitys_unit" "$(comp "--solve deploy_time=8")" "8s"
# the design's cases, read from the design on the command line (the names
# taken here from the file itself: the groups directly inside cases = {})
cases_of() {
    awk '/^cases *= *\{/ { in_cases = 1; depth = 0 }
         in_cases { l = $0; sub(/#.*/, "", l)
                    if (depth == 1 && l ~ /^[ \t]*[A-Za-z][A-Za-z0-9_-]*[ \t]*=[ \t]*\{/) {
                        sub(/^[ \t]*/, "", l); sub(/[ \t=].*/, "", l); print l; l = $0; sub(/#.*/, "", l) }
                    depth += gsub(/\{/, "{", l) - gsub(/\}/, "}", l)
                    if (depth == 0) in_cases = 0 }' "$1" | sort | tr '\n' ' ' | sed 's/ $//'
}
for f in configs/cases-example.cfg configs/ground-vs-orbit.cfg; do
    cwant=$(cases_of "$f"); cfg="$PWD/$f"; name=$(basename "$f" .cfg)
    [ -n "$cwant" ] || no "the_test_finds_the_cases_of_$name"
    check "bash_offers_the_cases_of_${name}_after_case" "$(comp "--batch $cfg --case ")" "$cwant"
    check "bash_offers_the_cases_of_${name}_with_the_design_after_the_option" \
        "$(comp "--worst-case --case " " $cfg")" "$cwant"
    first=${cwant%% *}
    check "bash_completes_a_case_name_of_${name}" "$(comp "$cfg --case $(printf %.2s "$first")")" \
        "$(printf '%s\n' $cwant | grep "^$(printf %.2s "$first")" | tr '\n' ' ' | sed 's/ $//')"
    check "bash_offers_the_cases_of_${name}_for_set_cases" "$(comp "$cfg --set cases.")" \
        "$(printf 'cases.%s.\n' $cwant | tr '\n' ' ' | sed 's/ $//')"
done
check "bash_offers_no_case_of_a_design_without_cases" "$(comp "--batch --case ")" ""
check "bash_completes_a_key_of_a_case" \
    "$(comp "$PWD/configs/cases-example.cfg --set cases.cold.environment.temp")" \
    "cases.cold.environment.temperature="
check "bash_offers_a_case_keys_units" \
    "$(comp "$PWD/configs/cases-example.cfg --set cases.cold.environment.temperature=-40")" \
    "-40C"
check "bash_completes_a_tolerance_key" "$(comp "--set tolerances.spring.stiff")" "tolerances.spring.stiffness="
check "bash_offers_a_tolerance_bands_units" "$(comp "--set tolerances.spring.stiffness=10")" \
    "10% 10N*m/rad"
check "bash_offers_no_band_below_0" "$(comp "--set tolerances.spring.stiffness=-1")" ""
# a case and a tolerance take the numeric keys only (text keys are refused)
got=$(comp "--set cases.cold.motor." | tr ' ' '\n' | grep -c 'motor\.name=')
check "bash_offers_no_text_key_in_a_case" "$got" "0"
# --rank (and any option whose words hold '_'): the words --help gives
printf '#!/bin/sh\nif [ "$1" = --help ]; then "%s" --help; echo "  --rank window|margin|gear_torque|mass"; exit; fi\nexec "%s" "$@"\n' \
    "$D" "$D" >"$T/fake" && chmod +x "$T/fake"
sh completion/gen.sh "$T/fake" bash >"$T/fake.bash"
check "bash_offers_words_with_underscores" \
    "$(cd "$T/cwd" && bash "$T/run.bash" "$T/fake.bash" "$T/fake --rank g" | tr '\n' ' ' | sed 's/ $//')" "gear_torque"
# --select's --motors and --gearheads: the preset names of their kind
check "bash_offers_the_motor_presets_after_motors" "$(comp "--batch --select --motors faulhaber-2232")" \
    "faulhaber-2232u012sr faulhaber-2232u024sr"
check "bash_offers_the_gearhead_presets_after_gearheads" "$(comp "--select --gearheads=maxon-gpx")" \
    "maxon-gpx10a maxon-gpx16c"
# every key of the table, with its unit where it has one
keys=$("$D" --print-man-files | sed -n 's/^\.B //p' | sort)
got=$(comp "--set " | tr ' ' '\n' | sed 's/=$//' | grep '\.' | grep -v '^\(cases\|tolerances\)\.$' | sort)
check "bash_offers_every_key_of_the_settings_table" "$got" "$keys"

if command -v zsh >/dev/null 2>&1; then
    if sh completion/gen.sh "$D" zsh >"$T/_deploysim" && zsh -n "$T/_deploysim" &&
       head -n 1 "$T/_deploysim" | grep -q '^#compdef deploysim'; then
        ok "zsh_completion_is_generated_and_parses"
    else no "zsh_completion_is_generated_and_parses"; fi
    # the completion function run with compadd and friends recording
    cat >"$T/run.zsh" <<'EOF'
compadd() { local -a out; while [[ $1 == -* ]]; do case $1 in -a) out+=(${(P)2}); shift 2;; -S|-P) shift 2;; *) shift;; esac; done
            out+=("$@"); print -rl -- $out; }
compset() { return 1; }
_files() { print -r -- FILES; }
_message() { print -r -- "MESSAGE $*"; }
words=(${(z)2}); CURRENT=${#words}
[[ $2 == *' ' ]] && { words+=(""); CURRENT=$((CURRENT + 1)); }
source "$1"
EOF
    zcomp() { zsh "$T/run.zsh" "$T/_deploysim" "$D $1" | sort | tr '\n' ' ' | sed 's/ $//'; }
    check "zsh_offers_the_format_words" "$(zcomp "--format ")" "csv json text"
    check "zsh_says_a_keys_unit" "$(zcomp "--set motor.back_emf_constant=")" \
        "MESSAGE a number, in mV/rpm or V s/rad V*s/rad mV/rpm"
    check "zsh_offers_the_gearhead_presets" "$(zcomp "--set gearbox=")" "$want"
    check "zsh_completes_files_for_a_design" "$(zcomp "des")" "FILES"
    check "zsh_offers_the_gearhead_presets_after_gearheads" "$(zcomp "--select --gearheads ")" "$want"
    cfg=$PWD/configs/ground-vs-orbit.cfg
    check "zsh_offers_the_design_cases_after_case" "$(zcomp "$cfg --case ")" "$(cases_of "$cfg")"
    check "zsh_offers_the_solve_quantities" "$(zcomp "--solve ")" "$quants"
    check "zsh_offers_a_negative_temperature_in_celsius_only" "$(zcomp "--set environment.temperature=-40")" "C"
else
    echo "# zsh not installed: its completion is not tested"
fi
exit 0

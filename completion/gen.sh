#!/bin/sh
# SPDX-License-Identifier: MIT
# Generate deploysim's bash or zsh completion from the program's own tables:
# the options and their arguments from --help (cli_usage, which
# tests/test_completion.sh checks against the options the parser takes), the
# keys with their units, valid ranges and choices from --print-man-files (the
# settings table, as for the man page), the --solve quantities and their
# units from --print-man-quantities (run.h's table).  What depends on the
# files is asked of the program when completing: preset names
# (`deploysim --list-presets KIND`, so a user's own presets are offered too)
# and the case names of the design on the command line
# (`deploysim --list-cases DESIGN`, for --case and --set cases.NAME.).
#   usage: gen.sh ./deploysim bash|zsh > FILE
set -eu
prog=$1; shell=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$prog" --help >"$tmp/help"
"$prog" --print-man-files >"$tmp/keys"
"$prog" --print-man-quantities >"$tmp/quants"

# options: "NAME KIND ARG"; KIND is none, words (ARG a|b|c), optional
# words, or arg (ARG the metavariable)
awk '
function add(name, kind, arg) {
    if (!(name in kindof)) { order[++n] = name; kindof[name] = kind; argof[name] = arg; return }
    # words beat a metavariable, which beats nothing; word lists are merged
    if (kind ~ /words/ && kindof[name] ~ /words/) {
        m = split(arg, w, "|")
        for (j = 1; j <= m; j++) if (index("|" argof[name] "|", "|" w[j] "|") == 0) argof[name] = argof[name] "|" w[j]
    } else if (kind ~ /words/ || (kindof[name] == "none" && kind != "none")) { kindof[name] = kind; argof[name] = arg }
}
{
    for (i = 1; i <= NF; i++) {
        f = $i
        sub(/^\[+/, "", f)
        if (f !~ /^--[a-z][a-z-]*/) continue
        name = f; sub(/[^a-z-].*$/, "", name)
        if (f ~ /\]$/ || i == NF) { add(name, "none", ""); continue }
        a = $(i + 1)
        if (a ~ /^\[[a-z][a-z_|]*\|[a-z_|]*\]$/) { gsub(/[][]/, "", a); add(name, "optwords", a) }
        else if (a ~ /^[a-z][a-z0-9_]*(\|[a-z0-9_]+)+\]*$/) { gsub(/\]/, "", a); add(name, "words", a) }
        else if (a ~ /^[A-Z]/) { gsub(/[];]+$/, "", a); add(name, "arg", a) }
        else add(name, "none", "")
    }
}
END { for (k = 1; k <= n; k++) print order[k], kindof[order[k]], argof[order[k]] }
' "$tmp/help" >"$tmp/opts"

# keys: "KEY KIND UNITS RANGE" (KIND unit, choice, text or count; UNITS the
# unit it is shown in, then the SI one last, spaces written as *; or the
# choice words; RANGE the valid range in SI, e.g. (0,1000], for a unit)
awk '
function range(    r) {
    if (!match($0, /range [[(][^],)]*, [^])]*[])]/)) return "-"
    r = substr($0, RSTART + 6, RLENGTH - 6); gsub(/ /, "", r); return r
}
/^\.B / { key = $2; next }
key != "" && /^In / {
    si = $0; sub(/^In /, "", si); sub(/[;(].*$/, "", si); sub(/ +$/, "", si)
    shown = ""
    if (match($0, /shown in [^;.]*/)) shown = substr($0, RSTART + 9, RLENGTH - 9)
    gsub(/ /, "*", si); gsub(/ /, "*", shown)
    u = (shown != "" && shown != si) ? shown "," si : si
    if (si == "K") u = "C,K"      # a temperature: Celsius or kelvin
    print key, "unit", u, range(); key = ""; next
}
key != "" && /^Dimensionless/ { print key, "unit", "-", range(); key = ""; next }
key != "" && /^Whole number/ { print key, "count", "-"; key = ""; next }
key != "" && /^Text\./ { print key, "text", "-"; key = ""; next }
key != "" && /^One of: / {
    w = $0; sub(/^One of: /, "", w); sub(/\.$/, "", w); gsub(/ \(default\)/, "", w); gsub(/, /, ",", w)
    print key, "choice", w; key = ""; next
}
' "$tmp/keys" >"$tmp/keytab"

# quantities: "NAME UNITS" (the unit it is shown in, then SI; - for none)
awk '
/^\\fB[a-z_]+\\fP \(/ {
    name = $0; sub(/^\\fB/, "", name); sub(/\\fP.*/, "", name)
    u = $0; sub(/^[^(]*\(/, "", u); sub(/\).*/, "", u)
    if (u == "no unit") u = "-"
    else { sub(/^in /, "", u); gsub(/ or /, ",", u); gsub(/ /, "*", u) }
    print name, u
}
' "$tmp/quants" >"$tmp/quanttab"

[ -s "$tmp/opts" ] && [ -s "$tmp/keytab" ] && [ -s "$tmp/quanttab" ] ||
    { echo "gen.sh: no options, keys or quantities from $prog" >&2; exit 1; }

opts=$(awk '{printf "%s%s", sep, $1; sep = " "}' "$tmp/opts")
keys=$(awk '{printf "%s%s", sep, $1; sep = " "}' "$tmp/keytab")
numeric=$(awk '$2 == "unit" {printf "%s%s", sep, $1; sep = " "}' "$tmp/keytab")
# the keys a case may set: the numeric ones and the whole numbers
casekeys=$(awk '$2 == "unit" || $2 == "count" {printf "%s%s", sep, $1; sep = " "}' "$tmp/keytab")
quantities=$(awk '{printf "%s%s", sep, $1; sep = " "}' "$tmp/quanttab")
# the case arms: option -> what its argument is
optcase=$(awk '{
    if ($2 == "none") next
    a = $3
    if ($2 == "words") act = "words " a
    else if ($2 == "optwords") act = "optwords " a
    else if ($1 == "--case") act = "cases"
    else if ($1 == "--motors") act = "presets motor"
    else if ($1 == "--gearheads") act = "presets gearhead"
    else if (a ~ /^Q=VALUE/) act = "solve"
    else if (a ~ /^KEY=VALUE/) act = "set"
    else if (a ~ /^KEY=RANGE/) act = "sweep"
    else if (a ~ /^KEY/) act = "numkeys"
    else if (a ~ /^(FILE|CSV|DESIGN)/) act = "files"
    else act = "value"
    printf "        %s) echo \"%s\" ;;\n", $1, act
}' "$tmp/opts")
keycase=$(awk '{printf "        %s) echo \"%s %s %s\" ;;\n", $1, $2, $3, ($4 == "" ? "-" : $4)}' "$tmp/keytab")
quantcase=$(awk '{printf "        %s) echo \"%s\" ;;\n", $1, $2}' "$tmp/quanttab")

common() {
    cat <<EOF
# deploysim $shell completion, generated by completion/gen.sh from the
# program's --help and its settings table: do not edit.
_deploysim_options='$opts'
_deploysim_keys='$keys'
_deploysim_numeric_keys='$numeric'
_deploysim_case_keys='$casekeys'
_deploysim_quantities='$quantities'
# what an option's argument is: none (it takes none), value (nothing to
# offer), words W|W, optwords W|W (an optional one), set, sweep, numkeys,
# files, cases (the design's case names) or solve (QUANTITY=VALUE)
_deploysim_optarg() {
    case \$1 in
$optcase
        *) echo none ;;
    esac
}
# a key's kind, its units (shown unit first, then SI; * for a space) or
# choices, comma-separated, and for a unit its valid range in SI
_deploysim_key() {
    case \$1 in
$keycase
        motor|gearbox|panel) echo "preset - -" ;;
        *) echo "unknown - -" ;;
    esac
}
# a --solve quantity's units (shown unit first, then SI; - for none)
_deploysim_quantity() {
    case \$1 in
$quantcase
        *) echo - ;;
    esac
}
# the candidates for the value of --solve QUANTITY=VALUE: its units,
# appended to the typed number
_deploysim_quantity_values() {
    set -- "\$1" "\$2" \$(_deploysim_quantity "\$1")
    [ "\$3" = - ] && return 0
    case \$2 in
    ''|*[0-9.]) echo "\$3" | tr ',' '\n' | sed "s|^|\$2|" ;;
    esac
}
# the design file among the words of a command line after the program's
# name (the one under the cursor too): the last that is no option and no
# option's value, and is a file
_deploysim_design_in() {
    d=
    while [ \$# -gt 0 ]; do
        a=\$1; shift
        case \$a in
        --*=*|--) continue ;;
        -*)
            case \$(_deploysim_optarg "\$a") in none|optwords\ *) ;; *) [ \$# -gt 0 ] && shift ;; esac
            continue ;;
        esac
        case \$a in "~/"*) a=\$HOME/\${a#"~/"} ;; esac
        [ -f "\$a" ] && d=\$a
    done
    printf '%s\n' "\$d"
}
# the case names of design file \$2 (the default design without one), as
# the program lists them
_deploysim_case_names() {
    if [ -n "\$2" ]; then "\$1" --list-cases "\$2" 2>/dev/null; else "\$1" --list-cases 2>/dev/null; fi
}
# whether the number(s) of VALUE \$1 (one number for --set; for --sweep, \$4
# set, a RANGE: its list, or its FROM and TO) followed by UNIT \$2 can be in
# RANGE \$3, in SI (\$6 the SI unit; C is kelvin less 273.15; any other unit
# is a positive multiple of SI, so only the sign can be judged); with \$5
# set, a band (--set tolerances.KEY=): not negative, a percentage below 100
_deploysim_fits() {
    awk -v val="\$1" -v u="\$2" -v r="\$3" -v sweep="\$4" -v band="\$5" -v si="\$6" 'BEGIN {
        sub(/^["\047]/, "", val)
        if (sweep != "") {
            if (val ~ /:/) { n = split(val, f, /[:*]/); n = n < 2 ? n : 2 }
            else n = split(val, f, ",")
        } else { n = 1; f[1] = val; sub(/,/, ".", f[1]) }
        lo_open = substr(r, 1, 1) == "("; hi_open = substr(r, length(r), 1) == ")"
        split(substr(r, 2, length(r) - 2), b, ","); lo = b[1] + 0; hi = b[2] + 0
        for (i = 1; i <= n; i++) {
            if (f[i] !~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?\$/) exit 1
            x = f[i] + 0
            if (band) { if (x < 0 || (u == "%" && x >= 100)) exit 1; continue }
            if (r == "-") continue
            if (u == "C") x += 273.15
            if (u == "C" || u == si) {
                if (!(x > lo || (!lo_open && x == lo)) || !(x < hi || (!hi_open && x == hi))) exit 1
            } else if (x > 0 ? !(hi > 0) : x < 0 ? !(lo < 0) : !((lo < 0 || (lo == 0 && !lo_open)) && hi >= 0))
                exit 1
        }
        exit 0
    }'
}
# the names of the presets of one kind, as the program lists them
_deploysim_presets() {
    "\$1" --list-presets "\$2" 2>/dev/null | awk 'NR > 1 && substr(\$0, 1, 1) != " " {print \$1}'
}
# the settings key of a --set KEY: cases.NAME.KEY and tolerances.KEY are KEY
_deploysim_base_key() {
    case \$1 in
    cases.*.*) k=\${1#cases.}; echo "\${k#*.}" ;;
    tolerances.*) echo "\${1#tolerances.}" ;;
    *) echo "\$1" ;;
    esac
}
# the candidates for the value part of KEY=VALUE (one a line) of --set or
# --sweep (\$4): a preset name, a choice, or for a number its units where
# the number can be in the key's range in them, appended to it; for a band
# (tolerances.KEY) also %
_deploysim_values() {
    prog=\$1; key=\$2; val=\$3; sweep=; band=
    [ "\$4" = sweep ] && sweep=1
    case \$key in tolerances.*) band=1 ;; esac
    base=\$(_deploysim_base_key "\$key")
    set -- \$(_deploysim_key "\$base")
    case \$1 in
    preset)
        [ "\$key" = "\$base" ] || return 0
        kind=\$key; [ "\$kind" = gearbox ] && kind=gearhead
        _deploysim_presets "\$prog" "\$kind" ;;
    choice) [ "\$key" = "\$base" ] && echo "\$2" | tr ',' '\n' ;;
    unit)
        units=\$2; si=\${units##*,}; [ "\$units" = - ] && units=
        [ -n "\$band" ] && units="%\${units:+,\$units}"
        [ -z "\$units" ] && return 0
        case \$val in
        ''|*[0-9.])
            for u in \$(echo "\$units" | tr ',' ' '); do
                { [ -z "\$val" ] || _deploysim_fits "\$val" "\$u" "\$3" "\$sweep" "\$band" "\$si"; } &&
                    echo "\$val\$u"
            done ;;
        esac ;;
    esac
}
EOF
}

case $shell in
bash)
    common
    cat <<'EOF'
# Words are split at blanks only (COMP_LINE), so that --set KEY=VALUE and
# --sweep KEY=RANGE are one word whatever COMP_WORDBREAKS holds; the replies
# are then cut to the part readline replaces (after its last word break).
_deploysim() {
    local line=${COMP_LINE:0:COMP_POINT} prog=${COMP_WORDS[0]} cur prev c
    local -a w
    read -ra w <<<"$line"
    if [[ $line == *[[:blank:]] || ${#w[@]} -eq 0 ]]; then w+=(""); fi
    cur=${w[${#w[@]}-1]}
    prev=
    [ ${#w[@]} -gt 1 ] && prev=${w[${#w[@]}-2]}
    COMPREPLY=()
    local -a cands=()
    case $cur in
    --*=*)
        _deploysim_cands "$prog" "${cur%%=*}" "${cur#*=}" && cands=("${cands[@]/#/${cur%%=*}=}") ;;
    *)
        if ! _deploysim_cands "$prog" "$prev" "$cur"; then
            if [[ $cur == -* ]]; then
                cands=($(compgen -W "$_deploysim_options" -- "$cur"))
            else
                cands=($(compgen -f -- "$cur")); compopt -o filenames 2>/dev/null
            fi
        fi ;;
    esac
    # readline replaces the text after the last word break in the word
    local tail=$cur ch pre
    for ((c = 0; c < ${#cur}; c++)); do
        ch=${cur:c:1}
        [[ $COMP_WORDBREAKS == *"$ch"* && $ch != [[:blank:]] ]] && tail=${cur:c+1}
    done
    pre=${cur%"$tail"}
    for c in "${cands[@]}"; do
        [[ $c == "$pre"* ]] && COMPREPLY+=("${c#"$pre"}")
    done
}
# The design file named on the line (the words w up to the cursor, and
# those after it): the last word that is no option and no option's value,
# and is a file.
_deploysim_design() {
    local -a all=("${w[@]}") rest
    local after=${COMP_LINE:COMP_POINT}
    read -ra rest <<<"$after"
    # the rest of the word under the cursor is not a word of its own
    [[ -n $after && $after != [[:blank:]]* ]] && rest=("${rest[@]:1}")
    all+=("${rest[@]}")
    _deploysim_design_in "${all[@]:1}"
}
# Into cands: the candidates for WORD as the argument of option PREV (whole
# words); status 1 when PREV takes no argument.
_deploysim_cands() {
    local prog=$1 prev=$2 word=$3 act key val c
    act=$(_deploysim_optarg "$prev")
    case $act in
    none) return 1 ;;
    value) ;;
    cases)
        cands=($(compgen -W "$(_deploysim_case_names "$prog" "$(_deploysim_design)")" -- "$word")) ;;
    presets\ *)    # --motors, --gearheads: a glob, or one preset's name
        cands=($(compgen -W "$(_deploysim_presets "$prog" "${act#* }")" -- "$word")) ;;
    solve)
        if [[ $word == *=* ]]; then
            key=${word%%=*}; val=${word#*=}
            while IFS= read -r c; do
                [ -n "$c" ] && [[ $c == "$val"* ]] && cands+=("$key=$c")
            done < <(_deploysim_quantity_values "$key" "$val")
            [ ${#cands[@]} -eq 1 ] && [ -z "$val" ] && cands+=("$key=")
        else
            cands=($(compgen -W "$_deploysim_quantities" -S = -- "$word"))
            compopt -o nospace 2>/dev/null
        fi ;;
    words\ *|optwords\ *)
        cands=($(compgen -W "$(echo "${act#* }" | tr '|' ' ')" -- "$word"))
        [ "${act%% *}" = optwords ] && [ ${#cands[@]} -eq 0 ] && return 1 ;;
    files)
        cands=($(compgen -f -- "$word")); compopt -o filenames 2>/dev/null ;;
    numkeys)
        local head=
        [[ $word == *,* ]] && head=${word%,*},
        cands=($(compgen -W "$_deploysim_numeric_keys" -P "$head" -- "${word##*,}")) ;;
    set|sweep)
        if [[ $word == *=* ]]; then
            key=${word%%=*}; val=${word#*=}
            while IFS= read -r c; do
                [ -n "$c" ] && [[ $c == "$val"* ]] && cands+=("$key=$c")
            done < <(_deploysim_values "$prog" "$key" "$val" "$act")
            # a number's units: list them without changing what was typed
            # (readline inserts only the common prefix)
            [ ${#cands[@]} -eq 1 ] && [ -z "$val" ] &&
                [[ $(_deploysim_key "$(_deploysim_base_key "$key")") == unit* ]] && cands+=("$key=")
        else
            local list=$_deploysim_keys rest
            [ "$act" = sweep ] && list=$_deploysim_numeric_keys
            [ "$act" = set ] && list="$list motor gearbox panel"
            case $act:$word in
            set:cases.*.*)      # a key of one case: the numeric keys
                rest=${word#cases.}
                cands=($(compgen -W "$_deploysim_case_keys" -P "cases.${rest%%.*}." -S = -- "${rest#*.}")) ;;
            set:cases.*)        # the design's cases
                cands=($(compgen -W "$(_deploysim_case_names "$prog" "$(_deploysim_design)")" -P cases. -S . \
                    -- "${word#cases.}")) ;;
            set:tolerances.*)
                cands=($(compgen -W "$_deploysim_numeric_keys" -P tolerances. -S = -- "${word#tolerances.}")) ;;
            *)
                cands=($(compgen -W "$list" -S = -- "$word"))
                [ "$act" = set ] && cands+=($(compgen -W "cases. tolerances." -- "$word")) ;;
            esac
            compopt -o nospace 2>/dev/null
        fi ;;
    esac
    return 0
}
complete -F _deploysim deploysim ./deploysim
EOF
    ;;
zsh)
    printf '#compdef deploysim\n'
    common
    cat <<'EOF'
# The design file named on the line (all its words).
_deploysim_zdesign() {
    _deploysim_design_in "${(@)words[2,-1]}"
}
_deploysim_zsh() {
    local prog=${words[1]} cur=${words[CURRENT]} prev=${words[CURRENT-1]} act key val base
    local -a cands
    if [[ $cur == --*=* ]]; then
        prev=${cur%%=*}; cur=${cur#*=}; compset -P '*='
    fi
    act=$(_deploysim_optarg "$prev")
    case $act in
    value) _message "${prev#--} value"; return ;;
    words\ *|optwords\ *)
        cands=(${(s:|:)${act#* }}); compadd -a cands
        [[ ${act%% *} == optwords ]] || return ;;
    files) _files; return ;;
    presets\ *)
        cands=(${(f)"$(_deploysim_presets "$prog" "${act#* }")"})
        (( ${#cands} )) && compadd -a cands
        return ;;
    cases)
        cands=(${(f)"$(_deploysim_case_names "$prog" "$(_deploysim_zdesign)")"})
        (( ${#cands} )) && compadd -a cands
        return ;;
    solve)
        if [[ $cur == *=* ]]; then
            key=${cur%%=*}; val=${cur#*=}
            compset -P '*='
            cands=(${(f)"$(_deploysim_quantity_values "$key" "$val")"})
            compset -P "$val"
            cands=(${cands#$val})
            (( ${#cands} )) && compadd -a cands
        else
            cands=(${=_deploysim_quantities}); compadd -S = -a cands
        fi
        return ;;
    numkeys) compset -P '*,'; cands=(${=_deploysim_numeric_keys}); compadd -a cands; return ;;
    set|sweep)
        if [[ $cur == *=* ]]; then
            key=${cur%%=*}; val=${cur#*=}; base=$(_deploysim_base_key "$key")
            compset -P '*='
            cands=(${(f)"$(_deploysim_values "$prog" "$key" "$val" "$act")"})
            local -a units
            units=(${(s:,:)${$(_deploysim_key "$base")[2]}})
            [[ $(_deploysim_key "$base") == unit* && -z $val && ${units[1]} != - ]] && \
                _message "a number, in ${(j: or :)units//\*/ }"
            compset -P "$val"
            cands=(${cands#$val})
            (( ${#cands} )) && compadd -a cands
        else
            case $act:$cur in
            set:cases.*.*)      # a key of one case: the numeric keys
                compset -P 'cases.'; compset -P 1 '*.'
                cands=(${=_deploysim_case_keys}); compadd -S = -a cands ;;
            set:cases.*)        # the design's cases
                compset -P 'cases.'
                cands=(${(f)"$(_deploysim_case_names "$prog" "$(_deploysim_zdesign)")"})
                (( ${#cands} )) && compadd -S . -a cands ;;
            set:tolerances.*)
                compset -P 'tolerances.'
                cands=(${=_deploysim_numeric_keys}); compadd -S = -a cands ;;
            *)
                cands=(${=_deploysim_keys})
                [[ $act == sweep ]] && cands=(${=_deploysim_numeric_keys})
                [[ $act == set ]] && cands+=(motor gearbox panel)
                compadd -S = -a cands
                [[ $act == set ]] && compadd -S '' cases. tolerances. ;;
            esac
        fi
        return ;;
    esac
    if [[ $cur == -* ]]; then
        cands=(${=_deploysim_options}); compadd -a cands
    else
        _files
    fi
}
_deploysim_zsh "$@"
EOF
    ;;
*) echo "gen.sh: bash or zsh, not $shell" >&2; exit 2 ;;
esac

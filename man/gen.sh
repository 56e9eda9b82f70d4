#!/bin/sh
# SPDX-License-Identifier: MIT
# Generate man/deploysim.1 from man/deploysim.1.in: the KEYS and FILES
# sections and the --solve quantities come from the program's own key,
# settings and quantity tables.
#   usage: gen.sh ./deploysim VERSION SHAREDIR > man/deploysim.1
prog=$1; version=$2; sharedir=$3
in=$(dirname "$0")/deploysim.1.in
keys=$(mktemp); files=$(mktemp); quants=$(mktemp)
trap 'rm -f "$keys" "$files" "$quants"' EXIT
"$prog" --print-man-keys >"$keys" || exit 1
"$prog" --print-man-files >"$files" || exit 1
"$prog" --print-man-quantities >"$quants" || exit 1
# one pass: a line @KEYS@, @FILES@ or @QUANTITIES@ is that table, @VERSION@ and
# @SHAREDIR@ are replaced (as plain text: index and substr, not a regex)
awk -v keys="$keys" -v files="$files" -v quants="$quants" -v version="$version" -v sharedir="$sharedir" '
function subst(s, from, to,    i, out) {
    out = ""
    while ((i = index(s, from)) > 0) { out = out substr(s, 1, i - 1) to; s = substr(s, i + length(from)) }
    return out s
}
function cat(f,    l) { while ((getline l < f) > 0) print l; close(f) }
$0 == "@KEYS@" { cat(keys); next }
$0 == "@FILES@" { cat(files); next }
$0 == "@QUANTITIES@" { cat(quants); next }
{ print subst(subst($0, "@VERSION@", version), "@SHAREDIR@", sharedir) }
' "$in"

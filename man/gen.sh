#!/bin/sh
# SPDX-License-Identifier: MIT
# Generate man/deploysim.1 from man/deploysim.1.in: the KEYS and FILES
# sections come from the program's own key and settings tables.
#   usage: gen.sh ./deploysim VERSION SHAREDIR > man/deploysim.1
prog=$1; version=$2; sharedir=$3
in=$(dirname "$0")/deploysim.1.in
keys=$(mktemp); files=$(mktemp)
trap 'rm -f "$keys" "$files"' EXIT
"$prog" --print-man-keys >"$keys" || exit 1
"$prog" --print-man-files >"$files" || exit 1
# one pass: a line @KEYS@ or @FILES@ is that table, @VERSION@ and
# @SHAREDIR@ are replaced (as plain text: index and substr, not a regex)
awk -v keys="$keys" -v files="$files" -v version="$version" -v sharedir="$sharedir" '
function subst(s, from, to,    i, out) {
    out = ""
    while ((i = index(s, from)) > 0) { out = out substr(s, 1, i - 1) to; s = substr(s, i + length(from)) }
    return out s
}
function cat(f,    l) { while ((getline l < f) > 0) print l; close(f) }
$0 == "@KEYS@" { cat(keys); next }
$0 == "@FILES@" { cat(files); next }
{ print subst(subst($0, "@VERSION@", version), "@SHAREDIR@", sharedir) }
' "$in"

#!/bin/sh
# SPDX-License-Identifier: MIT
# test_docs: the commands README.md and docs/*.md show print what the
# documents show (tests/docs.py states the rules); `sh tests/test_docs.sh
# --update` (make docs-update) rewrites the shown outputs from the program.
# First the test tests itself on a document of its own.
cd "$(dirname "$0")/.." || exit 1
D=${DEPLOYSIM:-./deploysim}
if [ "$1" != --update ]; then
    T=$(mktemp -d)
    trap 'rm -rf "$T"' EXIT
    printf 'Text.\n\n    $ echo one; echo two\n    one\n    three\n\nMore.\n\n    $ ./deploysim --version | sed -n 1p\n    deploysim 0\n\nAnd:\n\n    ./deploysim --batch nonesuch.cfg   # exit 2\n' >"$T/doc.md"
    cp "$T/doc.md" "$T/orig.md"
    out=$(python3 tests/docs.py "$D" "$T/doc.md" 2>&1)
    if [ "$(printf '%s\n' "$out" | grep -c '^not ok')" = 2 ] && printf '%s\n' "$out" | grep -q '^ok 3 '; then
        echo "ok 1 - docs_test_fails_on_an_output_that_differs_and_checks_exit_statuses"
    else echo "not ok 1 - docs_test_fails_on_an_output_that_differs_and_checks_exit_statuses"; printf '%s\n' "$out" | sed 's/^/#   /'; fi
    python3 tests/docs.py "$D" --update "$T/doc.md" >/dev/null 2>&1
    v=$("$D" --version | sed -n 1p)
    if python3 tests/docs.py "$D" "$T/doc.md" >/dev/null 2>&1 &&
       [ "$(diff "$T/orig.md" "$T/doc.md" | grep -c '^[<>]')" = 4 ] && grep -q "^    two$" "$T/doc.md" &&
       grep -q "^    $v\$" "$T/doc.md" && grep -q '^More\.$' "$T/doc.md"; then
        echo "ok 2 - docs_update_rewrites_only_the_outputs_that_differ"
    else echo "not ok 2 - docs_update_rewrites_only_the_outputs_that_differ"; diff "$T/orig.md" "$T/doc.md" | sed 's/^/#   /'; fi
    # a file a document writes must be in .gitignore (*.tmp is), and no two
    # documents may write one of the same name
    printf 'A.\n\n    $ echo a > written-by-a-doc.txt; echo c > also.tmp\n\n' >"$T/a.md"
    cp "$T/a.md" "$T/b.md"
    printf 'C.\n\n    $ echo c > c.tmp\n\n' >"$T/c.md"
    out=$(python3 tests/docs.py "$D" "$T/a.md" "$T/b.md" "$T/c.md" 2>&1)
    if [ "$(printf '%s\n' "$out" | grep -c '^not ok')" = 3 ] &&
       printf '%s\n' "$out" | grep -q '^not ok 2 - .*a.md: the 2 file(s) it writes are in .gitignore' &&
       printf '%s\n' "$out" | grep -q '^#   written-by-a-doc.txt: not in .gitignore' &&
       ! printf '%s\n' "$out" | grep -q '^#   also.tmp: not in' &&
       printf '%s\n' "$out" | grep -q '^ok 6 - .*c.md: the 1 file(s) it writes are in .gitignore' &&
       printf '%s\n' "$out" | grep -q '^not ok 7 - no two documents write' &&
       printf '%s\n' "$out" | grep -q '^#   also.tmp: written by .*a.md, .*b.md'; then
        echo "ok 3 - docs_test_fails_on_a_written_file_git_would_track_or_two_documents_write"
    else echo "not ok 3 - docs_test_fails_on_a_written_file_git_would_track_or_two_documents_write"; printf '%s\n' "$out" | sed 's/^/#   /'; fi
    # a shown command must exit 0 unless it is marked "# exit N"
    printf 'E.\n\n    $ ./deploysim --batch nonesuch.cfg\n    deploysim: nonesuch.cfg: No such file or directory\n    $ ./deploysim --batch nonesuch.cfg   # exit 2\n    deploysim: nonesuch.cfg: No such file or directory\n    $ ./deploysim --version >/dev/null   # exit 2\n\n' >"$T/e.md"
    out=$(python3 tests/docs.py "$D" "$T/e.md" 2>&1)
    if printf '%s\n' "$out" | grep -q '^not ok 1 - ' && printf '%s\n' "$out" | grep -q '^#   exit 2, expected 0' &&
       printf '%s\n' "$out" | grep -q '^ok 2 - ' && printf '%s\n' "$out" | grep -q '^not ok 3 - ' &&
       printf '%s\n' "$out" | grep -q '^#   exit 0, expected 2'; then
        echo "ok 4 - docs_test_fails_on_a_shown_command_that_exits_otherwise_than_marked"
    else echo "not ok 4 - docs_test_fails_on_a_shown_command_that_exits_otherwise_than_marked"; printf '%s\n' "$out" | sed 's/^/#   /'; fi
fi
exec python3 tests/docs.py "$D" "$@"

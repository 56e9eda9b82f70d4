#!/bin/sh
# SPDX-License-Identifier: MIT
# test_warning_texts: no code reads a message back (issue 32, item 2).  A
# warning carries its code and the settings it concerns (diag.h), a status
# code says what happened: no src/ file searches a diag's or a warning's
# text (strstr, strncmp, strcasestr on a .msg or ->msg), the screen's
# nudge asks for a value on DS_ERR_NEEDS_VALUE, and the screen's marks come
# from the warnings' keys.  Exceptions would be named in EXCEPT (none:
# outfile_failed's check that a writer's message named its file, which a
# writer on a stream never does, is gone).
. tests/tap.sh
EXCEPT=''
bad=$(grep -nE '\bstr(str|ncmp|casestr)[[:space:]]*\([^;]*(\.|->)msg\b' src/*.c | while IFS= read -r line; do
    case " $EXCEPT " in *" ${line%%:*} "*) ;; *) printf '%s\n' "$line" ;; esac; done)
if [ -z "$bad" ]; then ok "no_code_searches_a_message_for_words"
else no "no_code_searches_a_message_for_words" "$bad"; fi
stale=$(for f in $EXCEPT; do
    grep -qE '\bstr(str|ncmp|casestr)[[:space:]]*\([^;]*(\.|->)msg\b' "$f" || echo "$f"; done)
if [ -z "$stale" ]; then ok "every_named_exception_is_still_one"
else no "every_named_exception_is_still_one" "take off EXCEPT: $stale"; fi
if grep -q 'DS_ERR_NEEDS_VALUE' src/ui_keys.c && grep -q 'DS_ERR_NEEDS_VALUE' src/sheet_nudge.c; then
    ok "a_nudge_with_nothing_to_size_a_step_says_so_by_its_status"
else no "a_nudge_with_nothing_to_size_a_step_says_so_by_its_status"; fi
if grep -q 'names_key\|strstr(m, ' src/sheet.c; then no "the_screen_marks_rows_from_the_warnings_keys"
else ok "the_screen_marks_rows_from_the_warnings_keys"; fi

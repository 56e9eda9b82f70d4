# SPDX-License-Identifier: MIT
# tap.sh: sourced by shell tests.  T is a scratch folder removed on exit;
# ok NAME / no NAME [DETAIL] print "ok N - NAME" / "not ok N - NAME" (the
# detail indented as a comment), as tests/run.sh counts them; check NAME
# CMD... is ok when CMD succeeds; skip NAME WHY says a check cannot run
# here (TAP's "# SKIP"); tsan is true for a ThreadSanitizer build, whose
# runtime cannot live under ulimit -f or -v.  Every shell test sources it (after
# setting D), from the top of the tree: . tests/tap.sh
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
n=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
no() { n=$((n + 1)); echo "not ok $n - $1"; [ -n "$2" ] && printf '%s\n' "$2" | sed 's/^/#   /'; }
check() { name=$1; shift; if "$@"; then ok "$name"; else no "$name"; fi; }
skip() { n=$((n + 1)); echo "ok $n - $1 # SKIP $2"; }
tsan() { case "${D:-}" in *-tsan) return 0 ;; *) return 1 ;; esac; }

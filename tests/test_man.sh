#!/bin/sh
# test_man: man/deploysim.1 is generated from the key and settings tables;
# fail when it is out of date (rerun `make man`).
D=${DEPLOYSIM:-./deploysim}
T=$(mktemp)
trap 'rm -f "$T"' EXIT
sh man/gen.sh "$D" "$(sed -n 's/^VERSION *= *//p' Makefile)" /usr/local/share/deploysim >"$T"
if cmp -s "$T" man/deploysim.1; then echo "ok 1 - man_page_is_generated_from_the_tables"
else echo "not ok 1 - man_page_is_generated_from_the_tables (run: make man)"; diff "$T" man/deploysim.1 | head -20 | sed 's/^/#   /'; fi
n=2
# every settings key is documented
missing=$(for k in $("$D" --print-man-files | sed -n 's/^\.B \([a-z_]*\.[a-z_]*\)$/\1/p'); do grep -q "^\.B $k\$" man/deploysim.1 || echo "$k"; done)
if [ -z "$missing" ]; then echo "ok $n - man_page_lists_every_design_key"; else echo "not ok $n - man_page_lists_every_design_key: $missing"; fi
exit 0

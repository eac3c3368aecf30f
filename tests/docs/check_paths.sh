#!/bin/bash
# Every repository path a doc cites in backquotes exists: a renamed or removed
# file makes this fail instead of leaving the doc pointing at nothing.
# Usage: check_paths.sh DOC REPO_ROOT. Placeholders (<name>) and DIR/... are skipped.
doc=$1 root=$2
[ -f "$doc" ] || { echo "no such doc: $doc"; exit 1; }
missing=0 checked=0
for p in $(grep -oE '`[A-Za-z0-9_./-]+/[A-Za-z0-9_./-]*`' "$doc" | tr -d '`' | sort -u); do
  case $p in DIR/*|*'<'*) continue ;; esac
  checked=$((checked + 1))
  [ -e "$root/$p" ] || { echo "$doc cites $p, which does not exist"; missing=$((missing + 1)); }
done
echo "$checked paths checked, $missing missing"
[ "$checked" -gt 0 ] && [ "$missing" -eq 0 ]

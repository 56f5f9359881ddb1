#!/usr/bin/env bash
# The README's and the manual's quick examples still work as written: every fenced block whose
# info string is `sh test` is run line by line (from a scratch folder where configs/ and
# build/release/mmrl are the source tree's and this build's), each within 60 s and exiting 0.
# Usage: docs_commands_test.sh MMRL SOURCE_DIR WORK_DIR
set -euo pipefail
mmrl=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/build/release" && cd "$work"
ln -s "$src/configs" configs
ln -s "$mmrl" build/release/mmrl
ran=0
for doc in "$src/README.md" "$src"/docs/*.md; do
  in_block=0
  while IFS= read -r line; do
    if [ $in_block = 0 ]; then
      [ "$line" = '```sh test' ] && in_block=1
      continue
    fi
    if [ "$line" = '```' ]; then in_block=0; continue; fi
    case "$line" in ''|'#'*) continue ;; esac
    if ! timeout 60 bash -c "$line" >out.txt 2>err.txt; then
      cat out.txt err.txt >&2
      echo "FAIL: ${doc#$src/}: $line" >&2
      exit 1
    fi
    ran=$((ran + 1))
  done <"$doc"
done
[ $ran -ge 5 ] || { echo "FAIL: only $ran documented commands found (blocks marked \`\`\`sh test)" >&2; exit 1; }
echo "documented commands: $ran ran as written"

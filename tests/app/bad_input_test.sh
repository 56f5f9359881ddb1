#!/usr/bin/env bash
# Bad input at the command line, as a careless or hostile user gives it: every case is refused
# with exit code 2 and a message naming the option, key or file and what was expected, before any
# work starts, and nothing is written where it should not be. Usage: bad_input_test.sh MMRL SOURCE_DIR WORK_DIR
set -euo pipefail
mmrl=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
smoke="$src/configs/smoke.yaml"
fail() { echo "FAIL: $*" >&2; exit 1; }
refused() {  # refused TEXT command...: exit code 2 within 20 s (no work done), stderr holds TEXT, no raw ESC
  local text=$1; shift
  local code=0
  timeout 20 "$@" >out.txt 2>err.txt || code=$?
  [ "$code" = 2 ] || { cat out.txt err.txt >&2; fail "exit code $code, expected 2 ($text): $*"; }
  grep -qF -- "$text" err.txt || { cat err.txt >&2; fail "error without '$text': $*"; }
  if grep -q $'\x1b' err.txt; then fail "a raw escape character reached the terminal: $*"; fi
  if grep -qE '[0-9]{40}' err.txt; then cat err.txt >&2; fail "a number of 40 or more digits in the message: $*"; fi
}

# Output locations: a name is a plain file name; a folder is new, empty or an mmrl output folder.
refused "--name: expected a plain name" "$mmrl" sweep "$smoke" gate.lambda=5,10 --name ../../escaped
[ ! -e ../../escaped ] && [ ! -e out ] || fail "a refused --name wrote something"
refused "--out /: " "$mmrl" run "$smoke" --out /  # not mmrl's folder (as root), or not writable (as a user)
[ ! -e /report.md ] || fail "wrote into /"
mkdir notes && echo precious >notes/thesis.tex
refused "--out notes: an existing folder that is not an mmrl output folder" "$mmrl" run "$smoke" --out notes
refused "--out notes: an existing folder that is not an mmrl output folder" "$mmrl" sweep "$smoke" gate.lambda=5,10 --out notes
refused "notes: a folder that holds other files and no meta.json" "$mmrl" export-mdp "$smoke" --out notes
[ "$(ls -A notes)" = thesis.tex ] || fail "a refused command wrote into notes/"
echo text >afile
refused "--out afile: exists and is not a folder" "$mmrl" run "$smoke" --out afile
refused "a folder, not a results store file" "$mmrl" sweep "$smoke" gate.lambda=5,10 --db notes -o fresh

# Counts: threads, trials, power.
refused "expected a whole number of worker threads from 0 (all cores) to 1024" "$mmrl" trials "$smoke" -j 100000
refused "got '\\x1b[31m'" "$mmrl" trials "$smoke" -j $'\x1b[31m'  # a command-line value echoed, escaped
refused "eval.trials: expected an integer in [1, 100000000]" "$mmrl" trials "$smoke" -n 2147483647
refused "--trials: expected a number > 0, got '0'" "$mmrl" trials "$smoke" -n 0
refused "--trials: expected a number > 0, got '-3'" "$mmrl" run "$smoke" --trials -3
refused "--traces: expected a number >= 0, got '-1'" "$mmrl" sweep "$smoke" gate.lambda=5,10 --traces -1
refused "--bandwidth-gbs: expected a number > 0, got 'inf'" "$mmrl" scaling nothing.db --bandwidth-gbs inf
refused "no experiment can" "$mmrl" power --p1 0.5 --p2 0.5000000001

# Files of the wrong kind or shape.
refused "a sweep file (it has base: and sweep:), not a config: run it with \`mmrl sweep" "$mmrl" run "$src/configs/sweep_gate.yaml"
printf 'seed: 1\n---\nseed: 2\n' >two.yaml
refused "two.yaml:2:1: a second YAML document" "$mmrl" check two.yaml
printf 'seed: 1\nname: a\nseed: 2\n' >twice.yaml
refused "twice.yaml:3:1: seed: set twice in this file (first at line 1)" "$mmrl" check twice.yaml
refused 'fie\x1bld: unknown key' "$mmrl" check "$smoke" $'fie\x1bld=3'
mkdir mdp && printf '%%%%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 nan\n' >mdp/Pb_0.mtx
cp mdp/Pb_0.mtx mdp/Po_0.mtx
refused "Pb_0.mtx:3: expected a probability in [0, 1], got 1 1 nan" "$mmrl" plan --mdp mdp
echo "bad input refused: all cases"

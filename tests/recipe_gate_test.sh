#!/usr/bin/env bash
# docs/extending.md's gate recipe, built as written: its header block becomes core/last_step_gate.h
# and its row is added to kGates in a copy of core/gate_registry.cpp; both are compiled with a small
# program against this build's core library (the copied registry takes the place of the library's
# own) which checks that the gate is registered, described in gate.kind's help, accepted by the
# config check and acts as the recipe says.
# Usage: recipe_gate_test.sh SOURCE_DIR WORK_DIR CXX CORE_LIB SOLVER_LIB COMMON_LIB
set -euo pipefail
src=$1 work=$2 cxx=$3 core=$4 solver=$5 common=$6
rm -rf "$work" && mkdir -p "$work/core"
doc="$src/docs/extending.md"
block() {  # the fenced block whose info string is "$1"
  awk -v info="$1" '$0 == "```" info { on = 1; next } on && $0 == "```" { exit } on { print }' "$doc"
}
block "cpp recipe=core/last_step_gate.h" >"$work/core/last_step_gate.h"
block "cpp recipe-row=core/gate_registry.cpp" >"$work/row.txt"
[ -s "$work/core/last_step_gate.h" ] && [ -s "$work/row.txt" ] || { echo "FAIL: the recipe's blocks are missing from docs/extending.md" >&2; exit 1; }
# The row goes before the line that closes kGates; the include after the registry's own includes.
awk -v rowfile="$work/row.txt" '
  /^constexpr GateRow kGates\[\] = \{/ { in_table = 1 }
  in_table && /^};/ { while ((getline line < rowfile) > 0) print line; in_table = 0 }
  { print }
  /^#include "core\/likelihood_gate.h"/ { print "#include \"core/last_step_gate.h\"" }
' "$src/core/gate_registry.cpp" >"$work/core/gate_registry.cpp"
grep -q '"last-step"' "$work/core/gate_registry.cpp" || { echo "FAIL: the row was not placed in kGates" >&2; exit 1; }
cat >"$work/main.cpp" <<'CPP'
#include <cstdio>
#include <string>
#include <vector>

#include "core/gate.h"
#include "core/learning_config.h"

int main() {
  using namespace mmrl::core;
  if (!IsKnownGate("last-step")) return std::puts("FAIL: not registered"), 1;
  if (std::string(GateKindDoc()).find("last-step: the module most probable") == std::string::npos)
    return std::puts("FAIL: gate.kind's help does not describe it"), 1;
  GateConfig config;
  config.kind = "last-step";
  config.Validate();  // the config check accepts the new kind
  auto gate = MakeGate(3, config);
  const std::vector<double> p = {0.1, 0.7, 0.2};
  gate->Observe(p);
  if (gate->Selected() != 1) return std::puts("FAIL: does not follow the last step"), 1;
  std::puts("recipe gate: registered, described, validated and acting");
  return 0;
}
CPP
cd "$work"
"$cxx" -std=c++20 -O1 -I"$work" -I"$src" -I/usr/include/eigen3 main.cpp core/gate_registry.cpp \
  "$core" "$solver" "$common" -lfmt -o recipe_gate
./recipe_gate

#!/usr/bin/env bash
# Set-up (Debian packages, if missing) and an incremental Release build into build/release:
#   ./scripts/build.sh            everything (the tool, the test suite, the benchmarks)
#   ./scripts/build.sh mmrl       only the targets named (the main job needs only the tool)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
if [ ! -f build/release/CMakeCache.txt ]; then
  cmake --preset release >/dev/null
fi
if [ "$#" -gt 0 ]; then
  cmake --build build/release -j"$(nproc)" --target "$@"
else
  cmake --build build/release -j"$(nproc)"
fi

#!/usr/bin/env bash
# Set-up (Debian packages, if missing) and an incremental Release build into build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
if [ ! -f build/release/CMakeCache.txt ]; then
  cmake --preset release >/dev/null
fi
cmake --build build/release -j"$(nproc)"

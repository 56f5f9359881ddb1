#!/usr/bin/env bash
# The README's test command: set-up, build, then the whole GoogleTest suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
ctest --preset release -j"$(nproc)" "$@"

#!/usr/bin/env bash
# The README's main command: set-up, build, then the paper's experiment and its report.
#   ./scripts/run.sh [CONFIG] [key=value ...] [--out DIR] [--threads K]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh mmrl  # the tool alone: the test suite is built by scripts/test.sh
config=${1:-configs/paper.yaml}
shift || true
exec ./build/release/mmrl run "$config" "$@"

#!/usr/bin/env bash
# The README's main command: set-up, build, then the main job on configs/paper.yaml.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
config=${1:-configs/paper.yaml}
shift || true
./build/release/mmrl trials "$config" --policy chaser "$@"
./build/release/mmrl trials "$config" --policy random "$@"

#!/usr/bin/env bash
# Builds and tests under a sanitizer preset (set-up first, as scripts/build.sh does):
#   ./scripts/sanitize.sh asan [ctest args]  whole suite, AddressSanitizer + UBSan, in build/asan
#   ./scripts/sanitize.sh tsan [ctest args]  runner, exploration and planner tests under
#                                            ThreadSanitizer, in build/tsan (the tsan test
#                                            preset's filter; see tests/tsan.supp for why
#                                            ParallelFor runs on std::threads there)
# Any sanitizer report fails the run: UBSan halts (-fno-sanitize-recover=undefined and
# UBSAN_OPTIONS=halt_on_error=1), ASan aborts by default, TSan exits non-zero after a report.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-}
case "$preset" in
  asan | tsan) shift ;;
  *) echo "usage: $0 asan|tsan [ctest args...]" >&2; exit 2 ;;
esac
./scripts/setup.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j"$(nproc)"
ctest --preset "$preset" -j"$(nproc)" "$@"

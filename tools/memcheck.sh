#!/usr/bin/env bash
# Every case in cases/, cut short, and checkpoint resumptions under valgrind's memcheck, on
# the Release build (tests/cli/test_memcheck.sh; also in the test suite, label memcheck).
#   tools/memcheck.sh [OUT_DIR]      keep the runs and valgrind's reports in OUT_DIR
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh"
exec bash "$root/tests/cli/test_memcheck.sh" "${BUILD_DIR:-$root/build}/viscogas" "$@"

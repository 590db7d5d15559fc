#!/usr/bin/env bash
# The whole test suite built with GCC's AddressSanitizer (out-of-bounds and use-after-free
# accesses, leaks at exit) and UndefinedBehaviorSanitizer (signed overflow, bad shifts and
# casts, misaligned or null accesses), with libstdc++'s bounds checks (_GLIBCXX_ASSERTIONS),
# in build-sanitize/ (RelWithDebInfo). Any finding aborts the process, so the test that
# trips it fails, with the report in its output.
# About 10 min to build and 10 min to test on 2 cores; not part of tools/test.sh.
#   tools/sanitize.sh              all tests
#   tools/sanitize.sh -L md        ctest's arguments are passed on
#   SANITIZE=undefined tools/sanitize.sh    another set (-fsanitize=...)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build-sanitize}"
BUILD_DIR="$build" VISCOGAS_BUILD_TYPE=RelWithDebInfo \
  VISCOGAS_SANITIZE="${SANITIZE:-address,undefined}" "$root/tools/setup.sh"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export ASAN_OPTIONS="detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
cd "$build"
# Without the memcheck label: valgrind cannot run a sanitized binary.
ctest --output-on-failure -j "$(nproc)" -LE memcheck "$@"

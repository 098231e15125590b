#!/usr/bin/env bash
# Sets Strata up (scripts/setup.sh) and runs the whole test suite through ctest; then
# builds the C++ tests and the extension again with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs the C++ tests and the bindings' fuzz suite there.
# Arguments go to the main ctest; STRATA_SANITIZE=0 skips the sanitizer build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
build="${STRATA_BUILD_DIR:-$root/build}"
cd "$build"
ctest --output-on-failure --timeout 1800 "$@"

[ "${STRATA_SANITIZE:-1}" != "0" ] || exit 0
# Only what the sanitizer tests run: no benches, no add-on package, no profile.
sanitize_build="$build/sanitize"
cmake -S "$root" -B "$sanitize_build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTRATA_PYTHON=/usr/bin/python3.11 \
  -DSTRATA_SANITIZE=ON -DSTRATA_BUILD_BENCH=OFF >/dev/null
cmake --build "$sanitize_build" --target strata_cpp_tests _core -j "$(nproc)"
# The fuzz suite sets its own sanitizer options (tests/fuzz/CMakeLists.txt). Left out:
# the test that the finest-level lookups equal OpenImageIO's bit for bit, which holds
# for the optimised build's arithmetic only (the main ctest above runs it).
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$sanitize_build" --output-on-failure --timeout 1800 -j "$(nproc)" -R '^(cpp\.|fuzz_bindings$)' \
    -E '^cpp\.FinestLevelImage\.ReturnsTheTextureSystemsValuesBitForBit$'

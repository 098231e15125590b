#!/usr/bin/env bash
# Sets Strata up (scripts/setup.sh) and runs the whole test suite through ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
cd "${STRATA_BUILD_DIR:-$root/build}"
ctest --output-on-failure --timeout 1800 "$@"

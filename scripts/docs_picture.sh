#!/usr/bin/env bash
# Renders docs/passes.png, the README's picture: blend_scenes/caustic.blend and its
# seven default path-class passes (scripts/docs_picture.py), 256 x 256 px, 64 samples,
# one thread, with the add-on of a build tree (STRATA_BUILD_DIR, default build/; build
# it first: scripts/setup.sh, or cmake as the README says).
#   bash scripts/docs_picture.sh [SIZE SAMPLES]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRATA_BUILD_DIR:-$root/build}"
[ -d "$build/blender_user_scripts/addons/strata" ] || {
  echo "docs_picture: no add-on in $build/blender_user_scripts (build first, or set STRATA_BUILD_DIR)" >&2
  exit 1
}
BLENDER_USER_SCRIPTS="$build/blender_user_scripts" \
  blender -b --factory-startup --addons strata "$root/blend_scenes/caustic.blend" \
  --python-exit-code 1 --python "$root/scripts/docs_picture.py" -- "$root/docs/passes.png" "$@"

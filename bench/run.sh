#!/usr/bin/env bash
# Runs the benchmarks against Cycles with the add-on of a build tree:
#   bench/run.sh [--quick] [compare_cycles.py options]
# 1. bench/compare_cycles.py: speed against error on every scene in blend_scenes/
#    (options are passed on; see its docstring);
# 2. bench/export_bvh.py: scene export + BVH build of a 1M-triangle mesh;
# 3. strata_embree_limit (bench/embree_limit.cpp): raw Embree rays per second on
#    a 1M-triangle scene, the limit Strata's own ray rate is measured against.
# Tables go to bench/results/*.md (and stdout), plots to bench/results/*.png,
# the cached Cycles references to bench/cache/. Build first (scripts/setup.sh or
# cmake); STRATA_BUILD_DIR selects the build tree (default: build/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRATA_BUILD_DIR:-$root/build}"
[ -d "$build/blender_user_scripts/addons/strata" ] || {
  echo "bench: no add-on in $build/blender_user_scripts (build first, or set STRATA_BUILD_DIR)" >&2
  exit 1
}
export BLENDER_USER_SCRIPTS="$build/blender_user_scripts"
quick=()
limit_args=(--threads 2)
for a in "$@"; do
  [ "$a" = "--quick" ] && { quick=(--quick); limit_args+=(--triangles 20000 --rays 100000); }
done
cd "$root"
blender -b --factory-startup --addons strata --python-exit-code 1 \
  --python bench/compare_cycles.py -- "$@"
STRATA_VERBOSE=1 blender -b --factory-startup --addons strata --python-exit-code 1 \
  --python bench/export_bvh.py -- "${quick[@]}"
limit="$build/bench/strata_embree_limit"
if [ -x "$limit" ]; then
  echo "bench: $limit ${limit_args[*]}"
  "$limit" "${limit_args[@]}"
else
  echo "bench: $limit not built; skipping the Embree limit" >&2
fi

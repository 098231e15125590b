#!/usr/bin/env bash
# Runs the benchmarks against Cycles with the add-on of a build tree:
#   bench/run.sh [--quick] [compare_cycles.py options]
# 1. bench/compare_cycles.py: speed against error on every scene in blend_scenes/
#    (options are passed on; see its docstring);
# 2. bench/export_bvh.py: scene export + BVH build of a 1M-triangle mesh;
#    and peak memory of one render of it (Strata's own figure, peak RSS, Cycles' peak);
# 3. bench/adaptive.py: adaptive sampling at noise thresholds 0.1 / 0.03 / 0.01,
#    time and true relMSE against Cycles' adaptive sampling;
# 4. bench/pass_cost.py: time per sample with 7 default + 4 custom path passes
#    against Combined alone, caustic scene;
# 5. bench/kernel_variants.py: the path tracer specialised for the Cornell box
#    against the general one and Cycles, rays/s against the scene's Embree limit.
# strata_embree_limit (bench/embree_limit.cpp: raw Embree rays per second on a
# 1M-triangle scene) runs first inside compare_cycles.py, which reports Strata's
# own ray rate against it.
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
for a in "$@"; do
  [ "$a" = "--quick" ] && quick=(--quick)
done
cd "$root"
limit="$build/bench/strata_embree_limit"
limit_opt=()
if [ -x "$limit" ]; then
  # compare_cycles.py runs it first and reports Strata's rays/s as a fraction of it.
  limit_opt=(--embree-limit "$limit")
else
  echo "bench: $limit not built; no Embree limit" >&2
fi
blender -b --factory-startup --addons strata --python-exit-code 1 \
  --python bench/compare_cycles.py -- "${limit_opt[@]}" "$@"
blender -b --factory-startup --addons strata --python-exit-code 1 \
  --python bench/adaptive.py -- "${quick[@]}"
blender -b --factory-startup --addons strata --python-exit-code 1 \
  --python bench/pass_cost.py -- "${quick[@]}"
blender -b --factory-startup --addons strata --python-exit-code 1 \
  --python bench/kernel_variants.py -- "${quick[@]}" "${limit_opt[@]}"
STRATA_VERBOSE=1 blender -b --factory-startup --addons strata --python-exit-code 1 \
  --python bench/export_bvh.py -- "${quick[@]}"

#!/usr/bin/env bash
# Installs what Strata needs from Debian's packages, builds it with CMake, and
# installs the add-on into the current user's Blender with it enabled, so that
# `blender -b file.blend -f 1` renders with Strata with no further flags.
# Safe to run again: it installs only what is missing and rebuilds incrementally.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRATA_BUILD_DIR:-$root/build}"

packages=(blender cmake g++ make git pkg-config
          libembree-dev libopenimageio-dev libopencolorio-dev libtbb-dev
          pybind11-dev python3-dev libgtest-dev openimageio-tools
          python3-numpy python3-pytest python3-matplotlib hyperfine)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "strata setup: installing ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Profile-guided optimisation: an instrumented add-on renders the bench scenes
# (scripts/profile_training.py, ~10 s), then the build compiles with the counts it
# wrote. Retrained whenever the instrumented extension was rebuilt; without counts
# (the training failed) the build is the same code, compiled without them.
profile_build="$build/profile-generate"
profile_dir="$build/profile-data"
cmake -S "$root" -B "$profile_build" -DCMAKE_BUILD_TYPE=Release -DSTRATA_PYTHON=/usr/bin/python3.11 \
  -DSTRATA_PROFILE=generate -DSTRATA_PROFILE_DIR="$profile_dir" \
  -DSTRATA_BUILD_TESTS=OFF -DSTRATA_BUILD_BENCH=OFF >/dev/null
cmake --build "$profile_build" --target strata_addon -j "$(nproc)"
profile=use
trained="$profile_dir/trained"
if [ ! -e "$trained" ] || [ -n "$(find "$profile_build/addon/strata" -name '_core*.so' -newer "$trained")" ]; then
  rm -rf "$profile_dir"
  mkdir -p "$profile_dir"
  echo "strata setup: profile training renders"
  if BLENDER_USER_SCRIPTS="$profile_build/blender_user_scripts" blender -b --factory-startup --addons strata \
      --python-exit-code 1 --python "$root/scripts/profile_training.py" >"$profile_dir/training.log" 2>&1; then
    touch "$trained"
  else
    echo "strata setup: the profile training failed (see $profile_dir/training.log); building without profile" >&2
    profile=""
  fi
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSTRATA_PYTHON=/usr/bin/python3.11 \
  -DSTRATA_PROFILE="$profile" -DSTRATA_PROFILE_DIR="$profile_dir" >/dev/null
cmake --build "$build" -j "$(nproc)"

# Install the add-on (Python files + compiled extension) into the user's scripts
# folder and enable it persistently in the user's preferences.
user_scripts="$(blender -b --factory-startup --python-expr \
  'import bpy; print("STRATA_USER_SCRIPTS=" + bpy.utils.resource_path("USER") + "/scripts")' 2>/dev/null \
  | sed -n 's/^STRATA_USER_SCRIPTS=//p')"
[ -n "$user_scripts" ] || { echo "strata setup: could not locate Blender's user scripts folder" >&2; exit 1; }
mkdir -p "$user_scripts/addons"
rm -rf "$user_scripts/addons/strata"
cp -r "$build/addon/strata" "$user_scripts/addons/strata"
blender -b --factory-startup --python-exit-code 1 --python-expr '
import addon_utils, bpy
addon_utils.enable("strata", default_set=True, handle_error=None)
assert "strata" in bpy.context.preferences.addons, "the strata add-on did not enable"
bpy.ops.wm.save_userpref()
' >/dev/null
echo "strata setup: add-on installed in $user_scripts/addons/strata and enabled; zip at $build/strata-addon.zip"

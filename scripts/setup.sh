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

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSTRATA_PYTHON=/usr/bin/python3.11 >/dev/null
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

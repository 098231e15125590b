#!/usr/bin/env bash
# Sets Strata up (scripts/setup.sh) and renders the demo scene
# blend_scenes/cornell.blend into out/: a multilayer EXR and a PNG through
# Blender's view transform.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
mkdir -p "$root/out"
blender -b "$root/blend_scenes/cornell.blend" -E STRATA --python-exit-code 1 \
  --python "$root/scripts/write_outputs.py" -- "$root/out/cornell"
echo "strata: wrote $root/out/cornell.exr and $root/out/cornell.png"

#!/usr/bin/env bash
# The lecture demo's reference pictures: each slide scene of meshes/scenes/demos.json as
# the solution draws it, at the scene's own size, on the demo's path (GL unless the demo
# asks for the software path or affine interpolation), into docs/slides/. The
# scenes README shows them; tests/test_demo_view.cpp checks that cg-view's window shows
# the same. Run it again after changing a slide scene (and look at the pictures).
#
#   scripts/slide-references.sh [BUILD_DIR]      (default build/dev)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/dev}"
render="$build/bin/cg-render"
[[ -x "$render" ]] || { echo "slide-references.sh: no $render: build first (cmake --build --preset dev)" >&2; exit 1; }
python3 - <<'PY' | while read -r scene path affine; do
import json
for demo in json.load(open("meshes/scenes/demos.json"))["demos"]:
    affine = demo.get("affine", False)
    path = "software" if affine else demo.get("path", "gl")
    print(demo["scene"], path, "--affine" if affine else "")
PY
  name="$(basename "$scene" .json)"
  "$render" "meshes/scenes/$scene" --impl solution --path "$path" $affine -o "docs/slides/$name.png"
  echo "docs/slides/$name.png"
done

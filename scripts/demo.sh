#!/usr/bin/env bash
# The main job on the bundled default lens (the Brendel tessar): build polyc, show the lens's
# paraxial data, compile all its light paths to a shared object, and render its lens flare.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
bin=build/release/tools
lens=lenses/brendel-tessar.lens
mkdir -p out
echo "== polyc info $lens"
"$bin/polyc/polyc" info "$lens"
echo "== polyc compile $lens -o out/brendel-tessar.so (image path + all two-bounce ghosts, degree 3,"
echo "   each path's error against exact tracing measured into the module)"
"$bin/polyc/polyc" compile "$lens" -o out/brendel-tessar.so --emit-header --time-passes --measure all
echo "== polyflare $lens: all ghosts of a light at (0.12, 0.07), 6-blade iris stopped down to 8 mm,"
echo "   degree 3, raised per ghost up to 9 where exact tracing says degree 3 is off; rasterized"
echo "   ghosts (noise-free), the light's image with the iris's starburst, exposed relative to the light"
"$bin/polyflare/polyflare" "$lens" --out out/flare.exr --light-dir 0.12,0.07 --blades 6 --iris-radius 8 \
  --max-degree 9
echo "wrote out/brendel-tessar.so, out/brendel-tessar.h, out/flare.exr and its preview out/flare.png"

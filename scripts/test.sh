#!/usr/bin/env bash
# Installs the dependencies, builds polyc (release preset) and runs every test with ctest, then
# builds the Python module with pip and runs its pytest suite (scripts/test-python.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake --preset release "${launcher[@]}"
cmake --build --preset release
ctest --preset release -j2 "$@"
./scripts/test-python.sh

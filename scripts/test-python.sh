#!/usr/bin/env bash
# The Python module's tests: a venv in build/venv (scikit-build-core, nanobind, NumPy and pytest
# from PyPI through pip's cache), the module built from this tree by pip without build isolation
# (build/python, ccache: the objects the release build made are reused), then pytest, which
# compares the module with the release tree's polyc (scripts/test.sh builds it first). Mitsuba's
# LLVM variants need Debian 12's libllvm19 (scripts/install-deps.sh); polyc.mitsuba finds it.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=build/venv
[ -x $venv/bin/python ] || python3 -m venv $venv
# mitsuba (3.9, with drjit) for polyc.mitsuba's tests; OpenEXR's bindings to read polyflare's EXR.
$venv/bin/python -m pip install -q --disable-pip-version-check "scikit-build-core>=0.10" "nanobind>=2.0" numpy pytest \
  "mitsuba==3.9.*" "OpenEXR>=3.2"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-C cmake.define.CMAKE_CXX_COMPILER_LAUNCHER=ccache -C cmake.define.CMAKE_C_COMPILER_LAUNCHER=ccache)
  # ccache keys on the compiler's path: name the release build's compilers (/usr/bin/c++, not the
  # g++ that pip's CMake would pick), so the libraries it compiled are cache hits here.
  for lang in C CXX; do
    compiler=$(sed -n "s/^CMAKE_${lang}_COMPILER:[A-Z]*=//p" build/release/CMakeCache.txt 2>/dev/null || true)
    [ -z "$compiler" ] || launcher+=(-C "cmake.define.CMAKE_${lang}_COMPILER=$compiler")
  done
fi
CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-2} \
  $venv/bin/python -m pip install -q --disable-pip-version-check --no-build-isolation "${launcher[@]}" .
# Run from tests/python, so that `import polyc` is the installed module, not python/polyc.
cd tests/python && ../../$venv/bin/python -m pytest -q "$@"

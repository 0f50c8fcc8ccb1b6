#!/usr/bin/env bash
# Installs polyc's build and test dependencies from Debian 12 packages (idempotent).
set -euo pipefail
packages=(
  cmake ninja-build g++ clang-15 lld-15 python3
  llvm-15-dev llvm-15-tools libllvmspirvlib-15-dev spirv-tools
  pocl-opencl-icd ocl-icd-opencl-dev opencl-headers clinfo
  libopenexr-dev openexr libpng-dev libfftw3-dev pkg-config catch2 libcli11-dev zlib1g-dev libzstd-dev
  clang-14 libclang-rt-14-dev clang-format
  ccache pkg-config python3-venv python3-dev python3-pip
  libllvm19
  python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

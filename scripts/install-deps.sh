#!/usr/bin/env bash
# Installs, with apt-get, exactly the Debian 12 packages that lcl's build, tests and demo need.
# Idempotent: when every package is already installed it only checks and returns.
set -euo pipefail

packages=(
  cmake ninja-build g++ clang-format
  libeigen3-dev        # core
  libsuitesparse-dev   # backend: CHOLMOD
  libopenblas0-serial  # backend: an optimized single-threaded BLAS for CHOLMOD's supernodes
  libceres-dev         # backend: Ceres adapter and reference solver
  libyaml-cpp-dev      # io: YAML configs
  libcli11-dev         # apps: command line
  libgtest-dev libgmock-dev libbenchmark-dev
  libpcl-dev           # frontends, io: point clouds and registration
  libopencv-core-dev libopencv-imgproc-dev  # eval: plots, drawn
  libpng-dev                              # eval: plots, encoded
  libopencv-imgcodecs-dev                 # tests/eval: the plot test decodes the PNG
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages and not root; run as root: sudo $0" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"

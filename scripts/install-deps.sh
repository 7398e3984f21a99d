#!/usr/bin/env bash
# Installs the Debian 12 packages nmc needs to build, test, benchmark and run
# its demo. Idempotent and quiet when everything is present; works as root or
# through sudo. Usage: scripts/install-deps.sh [--with-crosscheck]
#   --with-crosscheck also installs MeshLab and Xvfb for scripts/crosscheck-metric.sh.
set -euo pipefail

packages=(
  build-essential cmake make pkg-config
  clang libclang-rt-14-dev   # libFuzzer and sanitizer runtimes for the fuzz targets
  clang-format-14            # the house format (scripts/check-format.sh, a test)
  libeigen3-dev              # linear algebra, sparse solvers
  libembree-dev              # BVH point and ray queries
  libcli11-dev               # command-line parsing
  nlohmann-json3-dev         # JSON reports of the CLI
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev           # benchmarks
  draco                      # the peer codec, for rate-distortion comparisons
  gnuplot-nox                # rate-distortion plots (nmc rd writes rd.svg)
)
if [[ "${1:-}" == "--with-crosscheck" ]]; then
  packages+=(meshlab xvfb xauth)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

if [[ $(id -u) -eq 0 ]]; then
  sudo_cmd=()
elif command -v sudo >/dev/null 2>&1; then
  sudo_cmd=(sudo)
else
  echo "install-deps: missing packages (${missing[*]}) and neither root nor sudo" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq >/dev/null
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

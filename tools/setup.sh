#!/usr/bin/env bash
# Installs the Debian packages viscogas needs (only those missing), then configures
# and builds the project in build/ (Release). Idempotent and quiet when all is there.
#   tools/setup.sh            install + configure + build
#   BUILD_DIR=... tools/setup.sh
#   VISCOGAS_BUILD_TYPE=RelWithDebInfo VISCOGAS_SANITIZE=address BUILD_DIR=... tools/setup.sh
#   VISCOGAS_PARAVIEW=1 tools/setup.sh   also ParaView's pvpython and xvfb (~180 packages),
#                                        for the ParaView check of the XDMF files (test_xdmf.sh)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"

packages=(g++ cmake make pkg-config valgrind openmpi-bin libopenmpi-dev
  libsundials-dev libsuitesparse-dev libeigen3-dev libhdf5-dev
  catch2 libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  python3-matplotlib python3-h5py python3-numpy python3-scipy)
[ -n "${VISCOGAS_PARAVIEW:-}" ] && packages+=(paraview python3-paraview xvfb xauth)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null 2>&1
fi

# tools/sanitize.sh configures its own build directory through these two.
config=(-DCMAKE_BUILD_TYPE="${VISCOGAS_BUILD_TYPE:-Release}")
[ -n "${VISCOGAS_SANITIZE:-}" ] && config+=(-DVISCOGAS_SANITIZE="$VISCOGAS_SANITIZE")
if [ ! -f "$build/CMakeCache.txt" ] || [ -n "${VISCOGAS_BUILD_TYPE:-}${VISCOGAS_SANITIZE:-}" ]; then
  cmake -S "$root" -B "$build" "${config[@]}" >/dev/null
fi
cmake --build "$build" -j "$(nproc)" -- --no-print-directory >/dev/null || {
  # Show the compiler's complaint in full on failure.
  cmake --build "$build" -j 1
  exit 1
}

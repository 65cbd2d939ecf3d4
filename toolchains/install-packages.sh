#!/usr/bin/env bash
# Installs the Debian 12 packages otl needs, only those that are missing.
#   toolchains/install-packages.sh host   compilers, CMake, Ninja, Eigen, nanoflann, Catch2, stb (replay pictures),
#                                         headless Chromium (the report's 600 px rendering test)
#   toolchains/install-packages.sh all    host + clang/libFuzzer + ARM cross compilers + qemu
# Runs apt-get update first (a fresh machine's package lists are empty).  Needs root.
set -euo pipefail

HOST_PACKAGES=(cmake ninja-build g++ ccache libeigen3-dev libnanoflann-dev catch2 libstb-dev)
ALL_PACKAGES=("${HOST_PACKAGES[@]}" clang-14 libclang-rt-14-dev
  crossbuild-essential-arm64 crossbuild-essential-armhf qemu-user
  gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib picolibc-arm-none-eabi)
# qemu-system-arm's and chromium's recommends pull a GUI stack; the bare-metal runs and the
# headless screenshot need none of it (chromium alone installs in ~25 s).
HOST_NO_RECOMMENDS_PACKAGES=(chromium)
NO_RECOMMENDS_PACKAGES=("${HOST_NO_RECOMMENDS_PACKAGES[@]}" qemu-system-arm)

group="${1:-host}"
case "$group" in
  host) wanted=("${HOST_PACKAGES[@]}"); wanted_norec=("${HOST_NO_RECOMMENDS_PACKAGES[@]}") ;;
  all) wanted=("${ALL_PACKAGES[@]}"); wanted_norec=("${NO_RECOMMENDS_PACKAGES[@]}") ;;
  *) echo "usage: $0 host|all" >&2; exit 2 ;;
esac

missing() { for p in "$@"; do dpkg -s "$p" >/dev/null 2>&1 || echo "$p"; done; }
mapfile -t need < <(missing "${wanted[@]}")
mapfile -t need_norec < <(missing "${wanted_norec[@]}")
if [[ ${#need[@]} -eq 0 && ${#need_norec[@]} -eq 0 ]]; then
  echo "install-packages: all $group packages present"
  exit 0
fi
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install-packages: installing ${need[*]} ${need_norec[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
if [[ ${#need[@]} -gt 0 ]]; then $SUDO apt-get install -y -qq "${need[@]}" >/dev/null; fi
if [[ ${#need_norec[@]} -gt 0 ]]; then
  $SUDO apt-get install -y -qq --no-install-recommends "${need_norec[@]}" >/dev/null
fi
echo "install-packages: done"

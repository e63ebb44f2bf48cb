#!/usr/bin/env bash
# Installs the Debian packages libreissner needs, and does nothing when they are all present.
# Usage: scripts/install-deps.sh        (as root, or with sudo available)
set -eu
PKGS="build-essential pkg-config libgsl-dev libfftw3-dev libsndfile1-dev libinih-dev check \
libcairo2-dev puredata-dev puredata-core pd-lib-builder valgrind sndfile-programs parallel"
missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
if [ -z "$missing" ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing$missing"
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing

#!/usr/bin/env bash
# Installs the Debian 12 packages this project needs, if any is missing.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config git
      libeigen3-dev coinor-libipopt-dev libsundials-dev libsimbody-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
      libyaml-cpp-dev nlohmann-json3-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
      python3-matplotlib ${DIRCON_EXTRA_PACKAGES:-})
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

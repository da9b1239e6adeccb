#!/usr/bin/env bash
# Installs the Debian 12 packages this project needs, if any is missing.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config git
      libeigen3-dev coinor-libipopt-dev libsundials-dev libsimbody-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
      libyaml-cpp-dev nlohmann-json3-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
      libopenblas0-serial python3-matplotlib python3-pil
      slurm-wlm munge ${DIRCON_EXTRA_PACKAGES:-})  # slurm-wlm, munge: the single-node Slurm of tests/experiment/check_slurm.sh
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Ipopt's MUMPS spends a third of a biped3d solve in BLAS (dgemm, dtrsm);
# Debian's serial OpenBLAS replaces the netlib reference BLAS and LAPACK
# through the alternatives system (measured in bench/README.md, "Ipopt's
# linear algebra"). Serial: the solves are single-threaded and the machine is
# shared. The library actually loaded is recorded in each run's provenance.
multiarch="$(uname -m)-linux-gnu"
for lib in libblas.so.3 liblapack.so.3; do
  alt="/usr/lib/$multiarch/openblas-serial/$lib"
  now="$(update-alternatives --query "$lib-$multiarch" 2>/dev/null | sed -n 's/^Value: //p' || true)"
  if [ "$now" != "$alt" ]; then
    echo "selecting $alt for $lib"
    $SUDO update-alternatives --set "$lib-$multiarch" "$alt"
  fi
done

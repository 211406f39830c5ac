#!/usr/bin/env bash
# Installs what clshade needs from Debian 12's packages, if anything is missing.
# Runs apt-get as root (or through sudo). As root, also the single-node Slurm
# of the cluster test (tools/cluster/install_slurm.sh; the test is skipped
# when not root, so a user's machine is not given a scheduler it cannot use;
# CLSHADE_INSTALL_SLURM=0 leaves it out, e.g. in tools/cluster/Dockerfile).
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  pocl-opencl-icd ocl-icd-opencl-dev opencl-c-headers opencl-clhpp-headers
  libglm-dev libopenimageio-dev libopenmesh-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev
  fonts-dejavu-core  # the contact sheets' labels (clshade batch)
  libcgal-demo  # CGAL's meshes (armadillo, Chinese dragon) for the bench and tests/opencl/visibility_test; ~40 MB download with libcgal-dev's boost headers
  libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri  # the llvmpipe peer (tools/peer): headless EGL, GL 4.5, llvmpipe
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -q
  "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
if [ "$(id -u)" -eq 0 ] && [ "${CLSHADE_INSTALL_SLURM:-1}" != 0 ]; then
  "$(dirname "$0")/cluster/install_slurm.sh"
fi

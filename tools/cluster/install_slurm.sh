#!/usr/bin/env bash
# Installs Debian 12's single-node Slurm (slurmctld slurmd slurm-client munge)
# and jq, for tools/cluster/local_slurm.sh and the cluster test
# (tests/cluster/slurm_test.sh), if anything is missing. Needs root: the test
# runs the daemons as root and is skipped without it, so tools/install_deps.sh
# calls this only as root. The packages' own services are not started (the
# test starts its own daemons in a temporary folder).
set -euo pipefail
packages=(slurmctld slurmd slurm-client munge jq)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
[ "$(id -u)" -eq 0 ] || { echo "install_slurm.sh: needs root to install ${missing[*]}" >&2; exit 1; }
echo "installing: ${missing[*]}"
# policy-rc.d answering 101 tells the packages' scripts not to start their
# services; only for this install, and only where there is none already.
policy=/usr/sbin/policy-rc.d
if [ ! -e "$policy" ]; then
  trap 'rm -f "$policy"' EXIT
  printf '#!/bin/sh\nexit 101\n' > "$policy"
  chmod 755 "$policy"
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"

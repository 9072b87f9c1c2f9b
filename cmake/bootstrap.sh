#!/usr/bin/env bash
# Installs the Debian packages Furrow builds against; does nothing when they are all present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libboost-dev libboost-filesystem-dev libtomlplusplus-dev
  coinor-libipopt-dev libsuitesparse-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsodium-dev                                # the wire protocol's packet MAC
  python3 python3-matplotlib                   # furrow plot
  slurmctld slurmd slurm-client munge          # sweep shards through a batch scheduler
  clang-14 libclang-rt-14-dev                  # libFuzzer targets and sanitizer builds
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "bootstrap: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian 12 packages armap needs to build, test and run. Idempotent; downloads
# nothing but Debian packages. Run as root (or with sudo available).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config clang lld libclang-rt-14-dev ccache python3
  # libraries
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libpcap-dev libembree-dev libusb-1.0-0-dev
  libcli11-dev  # the tools' command lines (tools/common)
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  libsqlite3-dev  # robosense foreign-lidar test reads the Helios-16P ROS 2 bag
  liblzf-dev      # PCL's binary_compressed PCD
  # third-party tools the tests check our files with
  can-utils tshark
  iproute2  # the replay tests' network namespaces (tests/drivers/replay/run_in_netns.sh)
  pcl-tools python3-open3d  # our PCD/PLY opened by PCL and Open3D (tests/interop)
  # docs figures only (scripts/plot_topview.py); no build or test needs them
  python3-numpy python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# tshark asks whether non-root users may capture; answer for it so the install never blocks.
echo "wireshark-common wireshark-common/install-setuid boolean false" | $SUDO debconf-set-selections
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

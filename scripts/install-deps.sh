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
  libpng-dev    # PNG pictures: the mapper's topview.png, the evaluator's error maps and histograms (core/io)
  libjpeg62-turbo-dev  # the lens images, camera/<id>/lens<k>.jpg (core/io jpeg.hpp)
  libspdlog-dev libsystemd-dev  # armapd's logging and sd_notify (daemon/runtime)
  libpcl-dev    # PCL's GICP beside ours in bench/gicp (found there only); the mapping's PCL stages
  libceres-dev  # the offline mapping's pose graph and mount estimation (issue 10)
  libopen3d-dev # the map's Poisson mesh (core/mesh)
  cyclonedds-dev cyclonedds-tools  # the daemon <-> pad DDS messages; -tools has idlc (proto/)
  libssl-dev openssl  # DDS Security: the files checked before Cyclone's plugins (daemon/dds), the CAs made (scripts/dds-security)
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  colmap        # the COLMAP export read by COLMAP itself (tests/tools/armap-map/ar_map_browser_test.sh)
  chromium      # report.html rendered in a real headless browser (tests/tools/armap-map/ar_map_browser_test.sh)
  libsqlite3-dev  # robosense foreign-lidar test reads the Helios-16P ROS 2 bag
  liblzf-dev      # PCL's binary_compressed PCD
  # third-party tools the tests check our files with
  can-utils tshark
  systemd  # systemd-analyze, -sysusers, -tmpfiles, -notify check systemd/ (tests/systemd, tests/daemon)
  pcl-tools python3-open3d  # our PCD/PLY opened by PCL and Open3D (tests/interop)
  libfastrtps-dev libfastcdr-dev fastddsgen  # Fast DDS reads the daemon's state (tests/interop/fastdds)
  iproute2 util-linux  # ip and unshare: the DDS and HIL tests' private network namespaces (tests/daemon, tests/hil)
  python3-yaml  # the HIL tests derive desk rigs from a bundle's rig (tests/hil)
  # OpenCV's ORB and essential matrix on the simulator's lens images (tests/sim/camera, found there only)
  libopencv-features2d-dev libopencv-imgcodecs-dev libopencv-imgproc-dev libopencv-calib3d-dev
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

#!/usr/bin/env bash
# Installs everything skytrack needs on a fresh Debian 12 machine (run as root, or with sudo available).
# Idempotent: packages already present are left alone, so CI can call it on every run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git python3 clang-14 libclang-rt-14-dev lld-14
  # libraries
  libopencv-dev libopencv-contrib-dev libeigen3-dev libssl-dev libyaml-cpp-dev libcli11-dev libspdlog-dev
  libfmt-dev libexpected-dev nlohmann-json3-dev libasio-dev libsdl2-dev libncurses-dev libchafa-dev libglib2.0-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # live video (payload/video, protocol/video): GStreamer, its RTSP server, H.264 encode (x264) and decode (libav)
  libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev libgstrtspserver-1.0-dev gstreamer1.0-tools
  gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-plugins-ugly gstreamer1.0-libav
  # tests: real parts and their nearest stand-ins
  nodejs tmux socat can-utils xvfb xdotool x11-apps imagemagick opencv-doc xterm
  qemu-system-x86 busybox-static cpio valgrind
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
# npm: Debian's package only where the machine has none of its own (a newer npm may ship with Node.js).
command -v npm >/dev/null 2>&1 || "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends npm

# The independent MAVLink peer for the conformance tests (versions pinned in tests/conformance/package.json).
if [ -f "$here/tests/conformance/package.json" ]; then
  (cd "$here/tests/conformance" && npm install --no-audit --no-fund --loglevel=error)
fi
echo "setup: done"

#!/usr/bin/env bash
# Builds the local base image legwheel/bookworm-base:latest without any container registry:
# debootstrap a Debian bookworm root file system (with every build and run-time package the
# project needs already inside, so the Dockerfile needs no network), then `docker import` it.
#
#   sudo docker/make_base_image.sh                 # uses http://deb.debian.org/debian
#   sudo MIRROR=http://my-mirror/debian docker/make_base_image.sh
#
# Needs: root, debootstrap, docker. Takes a few minutes and ~1.5 GB of disk.
set -euo pipefail
MIRROR=${MIRROR:-http://deb.debian.org/debian}
IMAGE=${IMAGE:-legwheel/bookworm-base:latest}
PACKAGES=(
  build-essential cmake pkg-config ca-certificates
  libbullet-dev libbullet-extras-dev
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev
  python3 iproute2 procps
)
[ "$(id -u)" -eq 0 ] || { echo "make_base_image.sh: run as root (debootstrap needs it)" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "make_base_image.sh: install debootstrap first" >&2; exit 1; }
command -v docker >/dev/null || { echo "make_base_image.sh: docker not found" >&2; exit 1; }

root=$(mktemp -d /var/tmp/legwheel-rootfs.XXXXXX)
trap 'rm -rf "$root"' EXIT
include=$(IFS=,; echo "${PACKAGES[*]}")
debootstrap --variant=minbase --components=main --include="$include" bookworm "$root" "$MIRROR"
# Keep the image small: no apt lists or caches.
chroot "$root" apt-get clean
rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/*.bin
tar -C "$root" -c . | docker import \
  --change 'ENV LANG=C.UTF-8' \
  --change 'CMD ["/bin/bash"]' \
  - "$IMAGE"
echo "imported $IMAGE"

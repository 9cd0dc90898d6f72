#!/usr/bin/env bash
# Builds the two local base images without any container registry, from one debootstrap of
# Debian bookworm (minbase), then `docker import`:
#
#   legwheel/bookworm-run:latest    run-time libraries only (Bullet, Cyclone DDS, spdlog,
#                                   yaml-cpp): the base of the image that ships
#   legwheel/bookworm-build:latest  the same plus the compilers and -dev packages: the build
#                                   stage of docker/Dockerfile (which then needs no network)
#
#   sudo docker/make_base_image.sh                 # uses http://deb.debian.org/debian
#   sudo MIRROR=http://my-mirror/debian docker/make_base_image.sh
#
# Needs: root, debootstrap, docker (a running engine). About 4 min on 2 cores; ~1 GB of disk
# while it runs.
set -euo pipefail
MIRROR=${MIRROR:-http://deb.debian.org/debian}
PREFIX=${PREFIX:-legwheel/bookworm}
# What the two binaries link (ldd sim_server estimator_service), nothing else.
RUN_PACKAGES=(ca-certificates libbullet3.24 libddsc0debian libspdlog1.10 libyaml-cpp0.7)
BUILD_PACKAGES=(
  build-essential cmake pkg-config
  libbullet-dev                                 # the -float64 libraries and bullet-float64.pc
  cyclonedds-dev cyclonedds-tools               # C API and idlc
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev  # foxglove_bridge (header-only)
)
[ "$(id -u)" -eq 0 ] || { echo "make_base_image.sh: run as root (debootstrap needs it)" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "make_base_image.sh: install debootstrap first" >&2; exit 1; }
docker info >/dev/null 2>&1 || { echo "make_base_image.sh: no running docker engine" >&2; exit 1; }

root=$(mktemp -d /var/tmp/legwheel-rootfs.XXXXXX)
cleanup() {
  umount "$root/proc" 2>/dev/null || true
  rm -rf "$root"
}
trap cleanup EXIT

# Drops apt's lists and caches, docs (but the copyright files) and man pages, then imports the tree as $1.
import_tree() {
  chroot "$root" apt-get clean
  rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/*.bin \
         "$root"/usr/share/man/* "$root"/usr/share/info/*
  find "$root"/usr/share/doc -type f ! -name copyright -delete
  tar -C "$root" --exclude=./proc/* -c . | docker import \
    --change 'ENV LANG=C.UTF-8' \
    --change 'CMD ["/bin/bash"]' \
    - "$1"
  echo "make_base_image.sh: imported $1"
}

include=$(IFS=,; echo "${RUN_PACKAGES[*]}")
debootstrap --variant=minbase --components=main --include="$include" bookworm "$root" "$MIRROR"
# Never pull Recommends into the images (debootstrap itself only follows Depends).
echo 'APT::Install-Recommends "false";' > "$root/etc/apt/apt.conf.d/90legwheel-no-recommends"
import_tree "$PREFIX-run:latest"

# The build base: the same tree plus the tool chain, installed in the chroot.
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
chroot "$root" apt-get update -q
DEBIAN_FRONTEND=noninteractive chroot "$root" apt-get install -y -q "${BUILD_PACKAGES[@]}"
umount "$root/proc"
: > "$root/etc/resolv.conf"
import_tree "$PREFIX-build:latest"

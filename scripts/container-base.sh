#!/usr/bin/env bash
# Makes the base image docker.io/library/debian:bookworm locally, for machines
# that reach Debian's package mirror but no container registry, so that
# docker/Dockerfile's `FROM debian:bookworm` builds unchanged (podman build
# --pull=never).
#
#   scripts/container-base.sh
#
# Cached at two levels, so that only the first run on a machine takes long
# (debootstrap: about 60 s):
#   1. the image itself: when `podman image exists` says so, nothing is done;
#   2. the root file system as a tarball in $PARAPATH_CONTAINER_CACHE (default
#      /var/cache/parapath, outside the repository): `podman import` of it
#      takes a few seconds.
# Otherwise `debootstrap --variant=minbase bookworm` from the mirror that
# /etc/apt/sources.list.d/debian.sources names (else deb.debian.org), with the
# host's apt sources and apt.conf.d copied in (the same mirror and settings),
# writes the tarball and imports it. Delete the tarball to start afresh.
# Needs root and podman and debootstrap (scripts/install-test-deps.sh).
set -euo pipefail

IMAGE=docker.io/library/debian:bookworm
CACHE=${PARAPATH_CONTAINER_CACHE:-/var/cache/parapath}
TARBALL="$CACHE/debian-bookworm-minbase.tar"

if podman image exists "$IMAGE"; then
  echo "container-base: $IMAGE exists"
  exit 0
fi

mkdir -p "$CACHE"
if [ ! -s "$TARBALL" ]; then
  command -v debootstrap >/dev/null || {
    echo "container-base: no debootstrap (scripts/install-test-deps.sh)" >&2
    exit 1
  }
  mirror=""
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    # The URIs of the first deb822 stanza whose Suites include bookworm.
    mirror=$(awk '
      /^[[:space:]]*$/ { if (uri != "" && suites ~ /(^| )bookworm( |$)/) { print uri; exit }
                         uri = ""; suites = ""; next }
      /^URIs:/ { uri = $2 }
      /^Suites:/ { $1 = ""; suites = $0 " " }
      END { if (uri != "" && suites ~ /(^| )bookworm( |$)/) print uri }
    ' /etc/apt/sources.list.d/debian.sources | head -1)
  fi
  mirror=${mirror:-http://deb.debian.org/debian}
  rootfs=$(mktemp -d "$CACHE/rootfs.XXXXXX")
  trap 'rm -rf "$rootfs" "$TARBALL.part"' EXIT
  echo "container-base: debootstrap --variant=minbase bookworm from $mirror"
  start=$(date +%s)
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$CACHE/debootstrap.log" 2>&1 || {
    tail -20 "$CACHE/debootstrap.log" >&2
    exit 1
  }
  # The host's apt sources (not the ones it has disabled) and settings, so that
  # apt-get in the image reaches the same mirror the same way.
  rm -f "$rootfs"/etc/apt/sources.list
  for f in /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] && cp "$f" "$rootfs/etc/apt/sources.list.d/"
  done
  cp /etc/apt/apt.conf.d/* "$rootfs/etc/apt/apt.conf.d/" 2>/dev/null || true
  # As Debian's official images: no package lists or caches in the base.
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin \
    "$rootfs"/var/cache/apt/archives/*.deb
  tar -C "$rootfs" --numeric-owner -cf "$TARBALL.part" .
  mv "$TARBALL.part" "$TARBALL"
  echo "container-base: $TARBALL written in $(($(date +%s) - start)) s"
fi

podman import --change 'CMD ["/bin/bash"]' "$TARBALL" "$IMAGE" >/dev/null
echo "container-base: imported $IMAGE from $TARBALL"

#!/usr/bin/env bash
# Installs the Debian packages that only the tests need, not the build:
#   podman runc debootstrap   the container test (tests/container/), which builds
#                             docker/Dockerfile from a debian:bookworm base made
#                             locally with debootstrap (scripts/container-base.sh)
#   nginx                     the scale-out test (tests/integration/scale_out_test.py)
#                             runs Debian's nginx as a plain child process with its
#                             own config; the system service is never started
#   chromium                  the 3D viewer test (tests/integration/cli3_test.cc)
#                             opens `parapath plan --html` pages headless
# and, when podman is there, writes /etc/containers/containers.conf with the
# settings this kernel needs (runc, cgroupfs; crun fails on hybrid cgroups)
# unless that file already sets them.
# Idempotent: apt runs only when a package is missing. Without root (and no
# sudo) it warns and exits 0: the tests that need these tools then skip.
# scripts/install-deps.sh stays the one list of build dependencies.
set -euo pipefail

PACKAGES=(podman runc debootstrap nginx chromium)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
    SUDO="sudo"
  else
    echo "install-test-deps: not root and no sudo; the container and nginx tests may skip" >&2
    exit 0
  fi
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-test-deps: all ${#PACKAGES[@]} packages present"
else
  echo "install-test-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if ! { $SUDO apt-get update -qq &&
         $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; }; then
    echo "install-test-deps: WARNING: apt-get failed; the tests that need" \
         "${missing[*]} will skip" >&2
    exit 0
  fi
fi

# podman: runc as the runtime, cgroupfs as the cgroup manager, events to a file
# (no systemd journal), and a nofile limit no higher than the hard limit here.
conf=/etc/containers/containers.conf
if command -v podman >/dev/null; then
  if [ -f "$conf" ] && grep -Eq '^[[:space:]]*runtime[[:space:]]*=[[:space:]]*"runc"' "$conf" &&
     grep -Eq '^[[:space:]]*cgroup_manager[[:space:]]*=[[:space:]]*"cgroupfs"' "$conf"; then
    echo "install-test-deps: $conf already sets runc and cgroupfs"
  elif [ -f "$conf" ]; then
    echo "install-test-deps: WARNING: $conf exists but does not set" \
         'runtime = "runc" and cgroup_manager = "cgroupfs"; left as it is' >&2
  else
    nofile=$(ulimit -Hn)
    $SUDO mkdir -p /etc/containers
    $SUDO tee "$conf" >/dev/null <<CONF
# Written by parapath's scripts/install-test-deps.sh.
[containers]
default_ulimits = ["nofile=${nofile}:${nofile}", "nproc=32768:32768"]

[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
CONF
    echo "install-test-deps: wrote $conf (runc, cgroupfs, nofile=$nofile)"
  fi
fi

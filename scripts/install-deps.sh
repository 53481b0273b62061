#!/usr/bin/env bash
# Installs the Debian packages Parapath needs to build, test and run.
# Idempotent: packages already present are left alone, and apt runs only when
# something is missing.
#
#   scripts/install-deps.sh               everything: build, tests, format, lint, Node
#   scripts/install-deps.sh --build-only  only what compiling parapath and
#                                         parapath_server needs with
#                                         -DPARAPATH_BUILD_TESTS=OFF
#                                         -DPARAPATH_BUILD_BENCHMARKS=OFF
#                                         (docker/Dockerfile's builder stage)
set -euo pipefail

# Compiling the binaries.
PACKAGES=(
  cmake pkg-config g++ make
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  grpc-proto libabsl-dev
  golang-github-gogo-googleapis-dev  # google/rpc/status.proto (PlanBatchResponse.error)
  libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev
  libcgal-dev libboost-dev  # core/nav_mesh.cc: CGAL's triangulation, header-only
  libssl-dev libcivetweb-dev
  # core/io: map_server images (as nav2_map_server reads them), map YAML, meshes
  libgraphicsmagick++1-dev libyaml-cpp-dev libassimp-dev
  ccache  # docker/Dockerfile's builder compiles through it (a build cache mount)
)
if [ "${1:-}" != "--build-only" ]; then
  # Tests, benchmarks, the format check, clang-tidy and the sample clients.
  PACKAGES+=(
    clang-format clang-tidy
    libgtest-dev libgmock-dev googletest libbenchmark-dev
    python3-grpcio python3-protobuf
    libexpat1-dev  # tests/unit/render parse the SVG drawings as XML
    libompl-dev    # tests/bench/ompl_comparison, chain_vs_ompl (built only when present)
    openssl  # tests/integration make their TLS certificates at run time
  )
  # Node.js and npm for the sample Node client and buf (scripts/install-node-deps.sh):
  # whatever `node` and `npm` are on PATH (e.g. a newer Node from elsewhere) are
  # used; Debian's packages are installed only when none is found.
  command -v node >/dev/null || PACKAGES+=(nodejs)
  command -v npm >/dev/null || PACKAGES+=(npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

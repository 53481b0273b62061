# Parapath's container image: parapath_server (ENTRYPOINT, PID 1, listening on
# 0.0.0.0:50051), the parapath CLI and parapath_health_probe, as a non-root
# user, on Debian bookworm with only the runtime libraries.
#
#   podman build --format docker -f docker/Dockerfile -t parapath:latest .
#   podman run -d --name parapath -p 127.0.0.1:50051:50051 parapath:latest
#   podman stop -t 10 parapath          # SIGTERM: drain, then exit 0
#
# (docker build -f docker/Dockerfile -t parapath:latest . works the same.)
# --format docker keeps the HEALTHCHECK, which the OCI format has no field for.
# Server flags go after the image name and replace CMD, e.g.
#   podman run ... parapath:latest --listen 0.0.0.0:50051 --drain-delay-ms 5000
# and the CLI runs with --entrypoint parapath. docs/deploy.md has the rest
# (compose with nginx, Kubernetes, sizes and timings).

# --- builder: the project's own CMake build, tests and benchmarks off ------------
FROM debian:bookworm AS build
# The package list is scripts/install-deps.sh's (--build-only: no test, lint or
# Node packages). Copied alone first, so that this layer is reused until the
# list changes.
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*
# Only what the binaries are built from (add a folder here when CMakeLists.txt
# starts to use one), so that edits to docs/ or tests/ do not
# rebuild them.
COPY CMakeLists.txt /src/
COPY core /src/core
COPY proto /src/proto
COPY server /src/server
COPY client /src/client
COPY version /src/version
# When a source changes this step runs again; ccache, its cache kept between
# builds in a cache mount (podman/buildah and docker BuildKit), then compiles
# only the files that changed (a full compile is minutes on 2 cores).
RUN --mount=type=cache,target=/root/.cache/ccache,id=parapath-ccache \
    cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release \
          -DPARAPATH_BUILD_TESTS=OFF -DPARAPATH_BUILD_BENCHMARKS=OFF \
          -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null \
 && cmake --build /build -j"$(nproc)" \
          --target parapath_server parapath parapath_health_probe \
 && ccache --show-stats \
 && strip --strip-unneeded /build/parapath_server /build/parapath \
          /build/parapath_health_probe

# --- runtime: the shared libraries the binaries link, nothing else ---------------
FROM debian:bookworm
# The packages of the libraries `ldd` lists for the three binaries (dpkg -S);
# libc6, libgcc-s1, libstdc++6 and zlib1g are already in the base.
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 libre2-9 libc-ares2 \
      libspdlog1.10 libfmt9 libcivetweb1 libssl3 libstdc++6 \
      libgraphicsmagick++-q16-12 libyaml-cpp0.7 libassimp5 \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt /var/log/dpkg.log \
 && useradd --system --uid 10001 --user-group --no-create-home \
      --home-dir /nonexistent --shell /usr/sbin/nologin parapath
COPY --from=build /build/parapath_server /build/parapath /build/parapath_health_probe \
     /usr/local/bin/
LABEL org.opencontainers.image.title="parapath" \
      org.opencontainers.image.description="Parapath: collision-free parabolic paths by Geometry Mapping, over gRPC (parapath.v1.PlannerService)"
# Numeric, so that Kubernetes' runAsNonRoot can check it.
USER 10001:10001
EXPOSE 50051
# Exec form: parapath_server is PID 1 and receives SIGTERM itself (it blocks
# SIGTERM and SIGINT before gRPC starts its threads and waits for them).
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/parapath_server"]
CMD ["--listen", "0.0.0.0:50051"]
# SERVING, or unhealthy. While draining (SIGTERM) health is NOT_SERVING.
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["/usr/local/bin/parapath_health_probe", "--addr", "127.0.0.1:50051", "--timeout-ms", "2000"]

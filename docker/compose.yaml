# Three parapath_server replicas behind nginx (gRPC over HTTP/2, grpc_pass).
#
#   docker compose -f docker/compose.yaml up -d --build    # or: podman-compose
#   build/parapath plan examples/two_boxes.request.json --server 127.0.0.1:50051
#   docker compose -f docker/compose.yaml down               # SIGTERM: each replica drains
#
# nginx listens on 127.0.0.1:50051 of the host and spreads the calls over the
# replicas (round robin, one call at a time; docker/nginx.conf says how it
# treats a replica that fails). The replicas are reached only through it.
# docs/deploy.md has the details, the Kubernetes manifests (docker/k8s/) and
# the client-side alternative.

services:
  parapath:
    image: parapath:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command:
      - --listen
      - 0.0.0.0:50051
      - --threads
      - "2"  # = the CPU limit below
      # On SIGTERM: health NOT_SERVING, serve 2 s more, then refuse new calls
      # with UNAVAILABLE (the clients retry them on another replica) and let
      # the calls in flight finish within 10 s. stop_grace_period covers both.
      - --drain-delay-ms
      - "2000"
      - --shutdown-grace-ms
      - "10000"
      - --log-level
      - info
    expose:
      - "50051"
    stop_signal: SIGTERM
    stop_grace_period: 15s  # > drain delay 2 s + grace 10 s
    # The image's HEALTHCHECK, restated: parapath_health_probe, a
    # grpc.health.v1 Check, healthy when SERVING.
    healthcheck:
      test: ["CMD", "/usr/local/bin/parapath_health_probe", "--addr", "127.0.0.1:50051"]
      interval: 10s
      timeout: 3s
      start_period: 5s
      retries: 3
    restart: unless-stopped
    deploy:
      replicas: 3
      resources:
        limits:
          cpus: "2"
          memory: 1g
        reservations:
          cpus: "0.5"
          memory: 256m
    read_only: true
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]

  nginx:
    # Any nginx >= 1.13.10 with the gRPC module (the official image has it;
    # Debian bookworm's nginx is 1.22.1, the version the scale-out test runs).
    image: nginx:1.22
    ports:
      - "127.0.0.1:50051:50051"
    volumes:
      - ./nginx.conf:/etc/nginx/conf.d/default.conf:ro
    depends_on:
      parapath:
        # nginx resolves the replicas' addresses once, when it starts: start
        # it after all three answer SERVING.
        condition: service_healthy
    restart: unless-stopped
    deploy:
      resources:
        limits:
          cpus: "1"
          memory: 256m

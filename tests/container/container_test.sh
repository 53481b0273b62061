#!/usr/bin/env bash
# The container image, built and run with podman, called from the host.
#
#   container_test.sh --repo DIR --cli BUILD/parapath --probe BUILD/parapath_health_probe
#                     --stubs BUILD/python [--image NAME]
#
#  1. the base image debian:bookworm, made locally with debootstrap and cached
#     (scripts/container-base.sh: skipped when the image exists);
#  2. podman build of docker/Dockerfile (layers cached: a second run with the
#     same sources takes seconds); the image's size, user and entrypoint;
#  3. podman run -d -p 127.0.0.1::50051 (a free host port): the time until
#     grpc.health.v1 says SERVING (polled with parapath_health_probe from the
#     host build), then from the host: the Python sample client's `health`
#     prints SERVING; `parapath plan examples/two_boxes.request.json --server`
#     prints the embedded CLI's answer (apart from the stats timings); a
#     request whose start is outside the workspace is INVALID_ARGUMENT naming
#     `start` (Python client, exit 2); inside the container, PID 1 is
#     parapath_server, it runs as uid 10001, and the image's HEALTHCHECK
#     (`podman healthcheck run`) passes;
#  4. podman stop -t 10 (SIGTERM): the container exits 0, within 10 s, and
#     the server logged its drain.
# It prints the measured numbers. Exit codes for CTest: 0 passed, 1 failed,
# 77 skipped, with a message saying why: not root; no podman
# (scripts/install-test-deps.sh installs it); or a machine that cannot run
# containers (a trivial podman run fails, e.g. inside a container, where
# overlay over overlayfs is unsupported and mknod is not permitted).
set -euo pipefail

repo="" cli="" probe="" stubs="" image=localhost/parapath:test
while [ $# -gt 0 ]; do
  case "$1" in
    --repo) repo=$2; shift 2 ;;
    --cli) cli=$2; shift 2 ;;
    --probe) probe=$2; shift 2 ;;
    --stubs) stubs=$2; shift 2 ;;
    --image) image=$2; shift 2 ;;
    *) echo "container_test: unknown argument $1" >&2; exit 1 ;;
  esac
done
for v in repo cli probe stubs; do
  [ -n "${!v}" ] || { echo "container_test: --$v is required" >&2; exit 1; }
done

skip() { echo "SKIPPED: container_test: $*"; exit 77; }
fail() { echo "FAILED: container_test: $*" >&2; exit 1; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }

[ "$(id -u)" -eq 0 ] || skip "needs root (rootful podman with runc and cgroupfs)"
command -v podman >/dev/null || skip "no podman (apt-get install podman runc debootstrap, or scripts/install-test-deps.sh)"
python=/usr/bin/python3
[ -x "$python" ] || fail "no /usr/bin/python3"

tmp=$(mktemp -d /tmp/parapath_container_test.XXXXXX)
container=""
cleanup() {
  if [ -n "$container" ]; then podman rm -f "$container" >/dev/null 2>&1 || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
test_start=$(now)

# Can this machine run a container at all? Inside a container it often cannot:
# podman's overlay storage does not work over an overlayfs root, and mknod
# (for /dev in the container, and for debootstrap) is not permitted. Probe
# with the smallest container there is, a root file system of /bin/true and
# its libraries, independent of this project's image: when that fails, the
# machine cannot run containers, and the test skips saying why; when it runs,
# the test goes on and must pass.
echo "== probe: podman run --rootfs (only /bin/true)"
probe_rootfs="$tmp/probe-rootfs"
mkdir -p "$probe_rootfs/bin" "$probe_rootfs/dev" "$probe_rootfs/proc" "$probe_rootfs/sys" \
  "$probe_rootfs/etc" "$probe_rootfs/tmp" "$probe_rootfs/run"
cp /bin/true "$probe_rootfs/bin/true"
for lib in $(ldd /bin/true | grep -o '/[^ ]*'); do
  mkdir -p "$probe_rootfs$(dirname "$lib")"
  cp -L "$lib" "$probe_rootfs$lib"
done
touch "$probe_rootfs/etc/hosts" "$probe_rootfs/etc/resolv.conf" "$probe_rootfs/etc/hostname"
if ! podman run --rm --network none --rootfs "$probe_rootfs" /bin/true \
    >"$tmp/probe.log" 2>&1; then
  why=$(grep -v '^\s*$' "$tmp/probe.log" | tail -3 | tr '\n' ' ')
  case "$why" in
    *overlay*) reason="podman's overlay storage is not supported here (overlay over overlayfs)" ;;
    *mknod*|*"operation not permitted"*) reason="mknod or mounts are not permitted here" ;;
    *) reason="podman cannot run a container here" ;;
  esac
  skip "$reason: $why"
fi
if [ ! -s "${PARAPATH_CONTAINER_CACHE:-/var/cache/parapath}/debian-bookworm-minbase.tar" ] &&
   ! podman image exists docker.io/library/debian:bookworm; then
  # scripts/container-base.sh must debootstrap the base image, which makes
  # device nodes.
  if ! mknod "$tmp/null" c 1 3 2>"$tmp/mknod.log"; then
    skip "mknod is not permitted here, and debootstrap needs it to make the base image: $(cat "$tmp/mknod.log")"
  fi
fi
podman info >/dev/null 2>&1 || fail "podman info fails: $(podman info 2>&1 | tail -3)"

echo "== base image (scripts/container-base.sh)"
t=$(now)
"$repo/scripts/container-base.sh"
base_s=$(since "$t")

echo "== podman build -f docker/Dockerfile -t $image"
t=$(now)
if ! podman build --pull=never --layers --format docker -f "$repo/docker/Dockerfile" \
    -t "$image" "$repo" >"$tmp/build.log" 2>&1; then
  tail -40 "$tmp/build.log" >&2
  fail "podman build failed"
fi
build_s=$(since "$t")
cached_steps=$(grep -c -- '--> Using cache' "$tmp/build.log" || true)
size_bytes=$(podman image inspect --format '{{.Size}}' "$image")
size_mb=$(awk -v b="$size_bytes" 'BEGIN { printf "%.1f", b / 1e6 }')
user=$(podman image inspect --format '{{.Config.User}}' "$image")
entrypoint=$(podman image inspect --format '{{json .Config.Entrypoint}}' "$image")
echo "   built in ${build_s} s ($cached_steps steps from the layer cache); $size_mb MB; user $user; entrypoint $entrypoint"
[ "$user" = "10001:10001" ] || fail "image user is '$user', want 10001:10001"
[ "$entrypoint" = '["/usr/local/bin/parapath_server"]' ] || fail "entrypoint $entrypoint"

echo "== podman run -d -p 127.0.0.1::50051 $image"
t=$(now)
# (--health-interval=disable: no systemd timer for the HEALTHCHECK, which is
# run by hand below; podman still logs that it found no systemd, to run.err.)
container=$(podman run -d --health-interval=disable -p 127.0.0.1::50051 "$image" \
  2>"$tmp/run.err") || fail "podman run failed: $(cat "$tmp/run.err")"
port=$(podman port "$container" 50051/tcp | head -1 | sed 's/.*://')
[ -n "$port" ] || fail "no host port for 50051: $(podman port "$container")"
address=127.0.0.1:$port
serving=""
for _ in $(seq 300); do
  if "$probe" --addr "$address" --timeout-ms 500 >/dev/null 2>&1; then serving=yes; break; fi
  [ "$(podman inspect --format '{{.State.Running}}' "$container")" = true ] ||
    fail "the container exited: $(podman logs "$container" 2>&1 | tail -5)"
  sleep 0.05
done
startup_s=$(since "$t")
[ -n "$serving" ] || fail "health not SERVING within 15 s: $(podman logs "$container" 2>&1 | tail -5)"
echo "   SERVING on $address ${startup_s} s after podman run"

echo "== health (client/python/parapath_client.py)"
health=$("$python" "$repo/client/python/parapath_client.py" --stubs "$stubs" \
  --server "$address" health) || fail "python client health failed"
[ "$health" = SERVING ] || fail "health is '$health'"
echo "   $health"

echo "== parapath plan examples/two_boxes.request.json --server $address"
"$cli" plan "$repo/examples/two_boxes.request.json" --server "$address" >"$tmp/server.json" ||
  fail "parapath plan --server failed"
"$cli" plan "$repo/examples/two_boxes.request.json" --threads 1 >"$tmp/embedded.json" ||
  fail "embedded parapath plan failed"
"$python" - "$tmp/embedded.json" "$tmp/server.json" <<'EOF' || fail "the container's answer differs from the embedded one"
import json, sys
def load(path):
    with open(path) as f:
        d = json.load(f)
    for k in ("map_seconds", "select_seconds"):
        d.get("stats", {}).pop(k, None)
    return d
want, got = load(sys.argv[1]), load(sys.argv[2])
if want != got:
    print(f"embedded: {json.dumps(want)[:400]}\ncontainer: {json.dumps(got)[:400]}", file=sys.stderr)
    sys.exit(1)
if got.get("status") != "PLAN_STATUS_FOUND":
    print(f"status {got.get('status')}, want PLAN_STATUS_FOUND", file=sys.stderr)
    sys.exit(1)
print(f"   FOUND, the same as embedded (control point {got['path']['control']})")
EOF

echo "== bad input: start outside the workspace (python client)"
"$python" - "$repo/examples/two_boxes.request.json" "$tmp/bad.request.json" <<'EOF'
import json, sys
with open(sys.argv[1]) as f:
    request = json.load(f)
request["start"] = {"x": -5.0, "y": 5.0}
with open(sys.argv[2], "w") as f:
    json.dump(request, f)
EOF
set +e
"$python" "$repo/client/python/parapath_client.py" --stubs "$stubs" --server "$address" \
  plan "$tmp/bad.request.json" >/dev/null 2>"$tmp/bad.err"
bad_exit=$?
set -e
bad_message=$(cat "$tmp/bad.err")
echo "   exit $bad_exit: $bad_message"
[ "$bad_exit" -eq 2 ] || fail "bad input: exit $bad_exit, want 2"
grep -q "INVALID_ARGUMENT: start: " "$tmp/bad.err" || fail "bad input: no 'INVALID_ARGUMENT: start: ' in '$bad_message'"

echo "== inside the container"
pid1=$(podman exec "$container" cat /proc/1/cmdline | tr '\0' ' ')
uid=$(podman exec "$container" id -u)
echo "   PID 1: $pid1; uid $uid"
case "$pid1" in /usr/local/bin/parapath_server*) ;; *) fail "PID 1 is '$pid1'" ;; esac
[ "$uid" = 10001 ] || fail "runs as uid $uid"
podman healthcheck run "$container" >/dev/null 2>"$tmp/healthcheck.err" ||
  fail "podman healthcheck run: $(cat "$tmp/healthcheck.err")"
echo "   HEALTHCHECK (parapath_health_probe) healthy"

echo "== podman stop -t 10 (SIGTERM)"
t=$(now)
podman stop -t 10 "$container" >/dev/null 2>"$tmp/stop.err" ||
  fail "podman stop failed: $(cat "$tmp/stop.err")"
stop_s=$(since "$t")
exit_code=$(podman inspect --format '{{.State.ExitCode}}' "$container")
echo "   exit code $exit_code after ${stop_s} s"
podman logs "$container" >"$tmp/server.log" 2>&1
[ "$exit_code" = 0 ] || fail "exit code $exit_code, want 0; log: $(tail -5 "$tmp/server.log")"
awk -v s="$stop_s" 'BEGIN { exit !(s < 10) }' || fail "took ${stop_s} s to stop (podman kills at 10 s)"
grep -q "signal 15: shutting down" "$tmp/server.log" || fail "no SIGTERM in the server's log"
grep -q "\] stopped" "$tmp/server.log" || fail "no clean stop in the server's log"

echo "container_test: passed in $(since "$test_start") s: base image ${base_s} s, build" \
  "${build_s} s ($cached_steps cached steps), image $size_mb MB, start-up to SERVING" \
  "${startup_s} s, stop ${stop_s} s (exit 0)"

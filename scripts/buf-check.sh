#!/usr/bin/env bash
# Checks the parapath.v1 protos with buf (proto/buf.yaml):
#   lint      buf's STANDARD rules, no exceptions;
#   breaking  nothing of the published v1 API is broken (buf's FILE rules)
#             against proto/v1-image.binpb, the committed image of v1, so the
#             check runs offline and on a clone without git history.
#
#   scripts/buf-check.sh                 lint, then breaking
#   scripts/buf-check.sh --update-image  rewrite proto/v1-image.binpb from the
#                                        protos (after a compatible addition,
#                                        so that it is guarded from then on)
#
# The protos import google/rpc/status.proto, which buf cannot fetch here (no
# registry), so protoc builds an image from proto/ and the googleapis folder
# (Debian's golang-github-gogo-googleapis-dev, as in proto/CMakeLists.txt;
# $PARAPATH_GOOGLEAPIS overrides), and buf checks that image, limited to
# parapath/v1 with --path. buf is the pinned npm package in tools/buf
# (scripts/install-node-deps.sh; $BUF overrides). Exit 0 clean, 1 findings,
# 77 when buf, node, protoc or googleapis is missing (with a message).
set -euo pipefail
cd "$(dirname "$0")/.."
BUF=${BUF:-tools/buf/node_modules/.bin/buf}
GOOGLEAPIS=${PARAPATH_GOOGLEAPIS:-/usr/share/gocode/src/github.com/gogo/googleapis}
IMAGE=proto/v1-image.binpb

skip() {
  echo "buf-check: skipped: $*" >&2
  exit 77
}
[ -x "$BUF" ] || command -v "$BUF" >/dev/null ||
  skip "no buf at $BUF (scripts/install-node-deps.sh installs it)"
command -v node >/dev/null || skip "no node on PATH (buf's npm launcher needs it)"
command -v protoc >/dev/null || skip "no protoc (Debian: protobuf-compiler)"
[ -f "$GOOGLEAPIS/google/rpc/status.proto" ] ||
  skip "no $GOOGLEAPIS/google/rpc/status.proto (Debian: golang-github-gogo-googleapis-dev)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd proto && protoc -I . -I "$GOOGLEAPIS" --include_imports --include_source_info \
  -o "$work/image.binpb" parapath/v1/*.proto)

if [ "${1:-}" = "--update-image" ]; then
  # Without source info (comments and positions): what breaking compares.
  "$BUF" build "$work/image.binpb" --path parapath/v1 --exclude-source-info -o "$IMAGE"
  echo "buf-check: wrote $IMAGE"
  exit 0
fi

status=0
echo "buf-check: lint (STANDARD)"
"$BUF" lint "$work/image.binpb" --path parapath/v1 --config proto/buf.yaml || status=1
echo "buf-check: breaking against $IMAGE"
if [ -f "$IMAGE" ]; then
  "$BUF" breaking "$work/image.binpb" --path parapath/v1 --against "$IMAGE" \
    --config proto/buf.yaml || status=1
else
  echo "buf-check: no $IMAGE: make it with scripts/buf-check.sh --update-image" >&2
  status=1
fi
exit "$status"

#!/usr/bin/env bash
# Installs the pinned npm packages of the sample Node client (client/node:
# @grpc/grpc-js, @grpc/proto-loader) and of the buf CLI (tools/buf:
# @bufbuild/buf) and of the 3D viewer (tools/viewer: three, inlined into the
# CLI's `plan --html` page at build time) with `npm ci`, from their package-lock.json files.
# Idempotent: a folder is installed again only when its node_modules is missing
# or stale (package.json, package-lock.json or the Node.js version changed since
# the last install, recorded in node_modules/.parapath-stamp).
# Uses whatever `node` and `npm` are on PATH (scripts/install-deps.sh installs
# Debian's nodejs and npm when there are none). Without them, or when `npm ci`
# fails (e.g. no registry), it warns and exits 0, so that the C++ build goes
# on: the Node and buf tests then skip with a message.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "install-node-deps: no node/npm on PATH; skipping client/node and tools/buf" >&2
  exit 0
fi

for dir in client/node tools/buf tools/viewer; do
  stamp="$dir/node_modules/.parapath-stamp"
  want="$(cd "$dir" && cat package.json package-lock.json | sha256sum | cut -d' ' -f1) node $(node --version)"
  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
    echo "install-node-deps: $dir/node_modules up to date"
    continue
  fi
  echo "install-node-deps: npm ci in $dir"
  if (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error); then
    echo "$want" >"$stamp"
  else
    echo "install-node-deps: WARNING: npm ci failed in $dir; its tests will skip" >&2
    rm -rf "$dir/node_modules"  # nothing half-installed: the tests skip
  fi
done

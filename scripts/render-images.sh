#!/usr/bin/env bash
# Regenerates the pictures in docs/images/: `parapath plan|cps --svg` draws each
# answer (client/render/svg_render.h) and headless chromium screenshots the SVG.
#
#   two_boxes.png           plan examples/two_boxes.request.json --svg-bundle
#   hexagon_workspace.png   plan examples/hexagon_workspace.request.json
#   random_polygons_cps.png cps  RandomPolygons.request.json (the world's own
#                           start and goal: no parabola, a full CPS)
#   random_polygons_path.png plan of RandomPolygons.queries.json's query
#                           $RANDOM_POLYGONS_QUERY (default 1), FOUND
#   chain_<world>.png       plan of each OMPL world's own request with
#                           options.allow_chain: a G1 chain (FOUND_CHAIN)
#   map_circular.png        plan --map of ../shared/maps/map_circular.yaml
#                           (the cells, their polygons and the path)
#   map_100by100_10.png     plan --map of 100by100_10.yaml, its query 19 with
#                           --allow-chain (FOUND_CHAIN; about 20 s to plan)
#
# Needs a built parapath ($BUILD_DIR, default build/; scripts/build.sh),
# chromium on PATH (Debian: apt-get install chromium) and python3. The
# RandomPolygons pictures need ../shared/scenes/ompl ($PARAPATH_SHARED_SCENES)
# and are skipped with a note without it; its files are read in place, never
# copied into the repository. Not part of scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
PARAPATH="$BUILD_DIR/parapath"
CHROMIUM=${CHROMIUM:-chromium}
SCENES="${PARAPATH_SHARED_SCENES:-../shared/scenes}/ompl"
QUERY=${RANDOM_POLYGONS_QUERY:-1}
OUT=docs/images

if [ ! -x "$PARAPATH" ]; then
  echo "render-images: $PARAPATH not found; run scripts/build.sh first" >&2
  exit 1
fi
if ! command -v "$CHROMIUM" >/dev/null; then
  echo "render-images: $CHROMIUM not found (apt-get install chromium)" >&2
  exit 1
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$OUT"

# shoot SVG PNG: a screenshot of the whole drawing, at its own width and height.
shoot() {
  local svg=$1 png=$2 size
  size=$(sed -n 's/^<svg [^>]*width="\([0-9.]*\)" height="\([0-9.]*\)".*/\1,\2/p' "$svg")
  timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-quic \
    --no-first-run --disable-background-networking --disable-component-update \
    --disable-sync --hide-scrollbars --user-data-dir="$(mktemp -d -p "$tmp")" \
    --screenshot="$png" --window-size="${size:-1000,1050}" \
    "file://$(realpath "$svg")" >/dev/null 2>&1
  [ -s "$png" ] || { echo "render-images: chromium wrote no $png" >&2; exit 1; }
  echo "render-images: $png ($(stat -c %s "$svg") bytes of SVG)"
}

# draw NAME parapath-arguments...: NAME.svg in $tmp, then docs/images/NAME.png.
draw() {
  local name=$1
  shift
  "$PARAPATH" "$@" --svg "$tmp/$name.svg" >/dev/null
  shoot "$tmp/$name.svg" "$OUT/$name.png"
}

draw two_boxes plan examples/two_boxes.request.json --svg-bundle
draw hexagon_workspace plan examples/hexagon_workspace.request.json

if [ -d "$SCENES" ]; then
  draw random_polygons_cps cps "$SCENES/RandomPolygons.request.json"
  # A request of the world's scene and one of its random free query pairs.
  python3 - "$SCENES" "$QUERY" "$tmp/RandomPolygons.query$QUERY.request.json" <<'EOF'
import json, sys
scenes, index, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
with open(f"{scenes}/RandomPolygons.scene.json") as f:
    scene = json.load(f)
with open(f"{scenes}/RandomPolygons.queries.json") as f:
    query = json.load(f)["queries"][index]
with open(out, "w") as f:
    json.dump({"scene": scene, "start": query["start"], "goal": query["goal"]}, f)
EOF
  draw random_polygons_path plan "$tmp/RandomPolygons.query$QUERY.request.json"
  # The worlds' own problems have no single parabola: chains.
  for world in BugTrap Maze RandomPolygons UniqueSolutionMaze; do
    python3 - "$SCENES/$world.request.json" "$tmp/$world.chain.request.json" <<'EOF'
import json, sys
with open(sys.argv[1]) as f:
    request = json.load(f)
request.setdefault("options", {})["allow_chain"] = True
with open(sys.argv[2], "w") as f:
    json.dump(request, f)
EOF
    snake=$(echo "$world" | sed 's/\([a-z]\)\([A-Z]\)/\1_\2/g' | tr 'A-Z' 'a-z')
    draw "chain_$snake" plan "$tmp/$world.chain.request.json"
  done
else
  echo "render-images: $SCENES not found; RandomPolygons pictures skipped" >&2
fi

# Occupancy-grid maps, read in place from ../shared/maps (never copied).
MAPS="${PARAPATH_SHARED_MAPS:-../shared/maps}"
if [ -d "$MAPS" ]; then
  draw map_circular plan --map "$MAPS/map_circular.yaml" --start -2.2,0.05 --goal 2.2,0.05 \
    --allow-chain
  draw map_100by100_10 plan --map "$MAPS/100by100_10.yaml" --start 2.925,5.825 \
    --goal 91.675,98.275 --allow-chain
else
  echo "render-images: $MAPS not found; map pictures skipped" >&2
fi

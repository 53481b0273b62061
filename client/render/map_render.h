// Draws a plan on an occupancy-grid map as one self-contained SVG file (the
// CLI's `plan --map ... --svg`), from the parapath.v1 messages alone, so that a
// user sees the grid, the obstacle polygons made from it and the path
// together:
//
//   - the cells, as one embedded PNG <image> (a data: URI, base64; encoded by
//     GraphicsMagick, png_image.h) in three shades: free white, occupied
//     dark, unknown grey. One pixel is one cell; the image is placed by an
//     affine transform, so the map's origin and yaw are drawn as they are;
//   - over it the obstacle polygons (outlined, lightly filled, even-odd);
//   - start S, goal T and the path (every leg of a chain, and its joints).
//
// A scale bar in world units and a legend sit under the map. The drawing
// shows the part of the map that holds known cells, start, goal and path
// (with a margin, light blue-grey outside the grid's rectangle), unless
// crop_to_known is false.
//
// Elements a reader or test may look up by id:
//   g#panel-map      data-scale, data-origin-x, data-origin-y: world point
//                    (x, y) is at (origin-x + scale x, origin-y - scale y)
//   image#map-cells  data-cells-width, data-cells-height: the grid's size
//   path#obstacles, path#workspace, path#path-curve, g#chain-joints,
//   g#start-marker, g#goal-marker   transform="translate(X,Y)"
//   g#legend
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CLIENT_RENDER_MAP_RENDER_H_
#define PARAPATH_CLIENT_RENDER_MAP_RENDER_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "parapath/v1/geometry.pb.h"
#include "parapath/v1/map.pb.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/scene.pb.h"

namespace parapath::render {

struct MapDrawing {
  // The cells (data: one int8 a cell, row 0 along the origin).
  v1::OccupancyGrid grid;
  // Cells at or above this occupancy draw as occupied (1..100).
  uint32_t occupied_threshold = 65;
  // The imported scene; its obstacles are drawn over the cells.
  v1::Scene scene;
  // The import's numbers, for the header (may be empty).
  v1::ImportMapStats stats;
  v1::Point2 start;
  v1::Point2 goal;
  // The answer; nullptr draws the map, start and goal only.
  const v1::PlanPathResponse* response = nullptr;
};

struct MapSvgOptions {
  // Shown in the header. Escaped.
  std::string title;
  // Show only the part of the map with known cells (and start, goal, path).
  bool crop_to_known = true;
  // Width of the map panel, px.
  double panel_width = 960;
};

// INVALID_ARGUMENT when grid.data is not width * height bytes; INTERNAL when
// the PNG cannot be encoded.
[[nodiscard]] absl::StatusOr<std::string> RenderMapSvg(const MapDrawing& drawing,
                                                       const MapSvgOptions& options);

}  // namespace parapath::render

#endif  // PARAPATH_CLIENT_RENDER_MAP_RENDER_H_

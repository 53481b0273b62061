// ROS map_server maps: a YAML file and an image, read as nav2_map_server's
// map_io reads them (docs/maps.md).
//
// YAML fields: image (a relative path is relative to the YAML's folder),
// resolution (metres per cell), origin [x, y, yaw], negate (0/1),
// occupied_thresh, free_thresh, mode (trinary | scale | raw; default
// trinary); all but mode are required, as nav2 requires them. For each pixel
// x is its grey level, 0..255, as current nav2 computes it: the
// image converted to grayscale by GraphicsMagick (Rec. 601 luma of a colour
// pixel) and exported 8 bits a pixel (a 16-bit level v gives floor(v / 257)).
// In single precision, as nav2:
//   p = x / 255 when negate, else 1 - x / 255;
//   trinary: p >= occupied_thresh -> 100, p <= free_thresh -> 0, else -1;
//   scale:   as trinary, but between the thresholds the occupancy scales
//            linearly, round(100 * (p - free) / (occupied - free));
//   raw:     x itself when 0..100, else -1;
//   in trinary and scale modes a pixel whose alpha is below 255 is unknown
//   (-1); raw mode ignores alpha, as nav2 does.
// Image rows run top to bottom, so the image's last row is grid row 0.
// Images are decoded by GraphicsMagick (PGM 8/16-bit, PNG, BMP, ...).
// docs/maps.md says where older nav2 releases (e.g. Humble) differ.
//
// Errors are status values naming the field or file: a missing or ill-typed
// YAML field ("map.yaml: resolution: missing"), a threshold outside [0, 1] or
// free_thresh >= occupied_thresh, a NaN origin, a resolution <= 0, an image
// that does not exist or does not decode (NOT_FOUND / INVALID_ARGUMENT).
//
// Pure functions apart from reading files; thread-safe.

#ifndef PARAPATH_CORE_IO_MAP_FILE_H_
#define PARAPATH_CORE_IO_MAP_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/map/occupancy_grid.h"

namespace parapath {

enum class MapMode { kTrinary, kScale, kRaw };

// The YAML's fields, as map_server names them.
struct MapMetadata {
  std::string image;  // As written in the YAML (maybe relative).
  double resolution = 0.0;
  GridPose origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

// Checks the fields' values (resolution > 0 and finite, origin finite,
// thresholds in [0, 1] with free < occupied). Messages name the field below
// `field`: after it directly when it ends in '.' ("map." -> "map.resolution:
// ..."), else after ": " ("office.yaml" -> "office.yaml: resolution: ...").
[[nodiscard]] absl::Status ValidateMapMetadata(const MapMetadata& meta,
                                               absl::string_view field);

// Parses and validates map_server YAML text. `field` prefixes messages (e.g.
// the file name "office.yaml").
[[nodiscard]] absl::StatusOr<MapMetadata> ParseMapYaml(absl::string_view yaml,
                                                       absl::string_view field);

// Decodes an image file's bytes (any format GraphicsMagick reads) into an
// occupancy grid by `meta`'s rules. `field` names the image in messages
// ("image: does not decode as an image: ..."). An image over
// limits.max_cells is refused from its header, before it is decoded.
[[nodiscard]] absl::StatusOr<OccupancyGrid> DecodeMapImage(
    const std::string& image_bytes, const MapMetadata& meta,
    const GridLimits& limits = GridLimits(), absl::string_view field = "image");

// Reads a map_server YAML file and its image. Messages start with the YAML
// path ("maps/office.yaml: resolution: missing", "maps/office.yaml: image
// maps/office.pgm: no such file").
[[nodiscard]] absl::StatusOr<OccupancyGrid> LoadMapFile(
    const std::string& yaml_path, const GridLimits& limits = GridLimits());

}  // namespace parapath

#endif  // PARAPATH_CORE_IO_MAP_FILE_H_

// PNG files of 8-bit grey rasters, encoded by GraphicsMagick (the library
// the map import decodes with), for pictures that embed a raster (the map
// drawing of `plan --map --svg`, map_render.h).
//
// Thread-safe: GraphicsMagick is initialised once, on first use.

#ifndef PARAPATH_CLIENT_RENDER_PNG_IMAGE_H_
#define PARAPATH_CLIENT_RENDER_PNG_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace parapath::render {

// The bytes of a PNG file of a `width` x `height` grey image; `pixels` holds
// the rows top to bottom, `width` bytes each (0 black, 255 white).
// INTERNAL when GraphicsMagick fails; INVALID_ARGUMENT for a size mismatch.
[[nodiscard]] absl::StatusOr<std::string> EncodeGrayPng(
    uint32_t width, uint32_t height, const std::vector<uint8_t>& pixels);

}  // namespace parapath::render

#endif  // PARAPATH_CLIENT_RENDER_PNG_IMAGE_H_

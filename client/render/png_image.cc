#include "client/render/png_image.h"

#include <Magick++.h>

#include <exception>
#include <mutex>

#include "absl/strings/str_cat.h"

namespace parapath::render {

absl::StatusOr<std::string> EncodeGrayPng(uint32_t width, uint32_t height,
                                          const std::vector<uint8_t>& pixels) {
  if (width == 0 || height == 0 || pixels.size() != uint64_t{width} * height) {
    return absl::InvalidArgumentError(absl::StrCat(
        "png: ", pixels.size(), " pixels for a ", width, " x ", height, " image"));
  }
  static std::once_flag initialized;
  std::call_once(initialized, [] { Magick::InitializeMagick(nullptr); });
  try {
    Magick::Image image(width, height, "I", Magick::CharPixel, pixels.data());
    image.magick("PNG");
    image.type(Magick::GrayscaleType);
    image.depth(8);
    Magick::Blob blob;
    image.write(&blob);
    return std::string(static_cast<const char*>(blob.data()), blob.length());
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("png: GraphicsMagick: ", e.what()));
  }
}

}  // namespace parapath::render

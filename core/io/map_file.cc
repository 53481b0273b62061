#include "core/io/map_file.h"

#include <Magick++.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/io/file_bytes.h"
#include "core/map/field_path.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

void InitializeMagickOnce() {
  static std::once_flag once;
  std::call_once(once, [] { Magick::InitializeMagick(nullptr); });
}

// What names the whole document in messages: the file name, or the field
// path without its trailing dot.
std::string DocumentLabel(absl::string_view field) {
  if (field.empty()) return "map YAML";
  if (field.back() == '.') field.remove_suffix(1);
  return std::string(field);
}

// A scalar's text, quoted, for messages.
std::string Quoted(const YAML::Node& node) {
  return node.IsScalar() ? absl::StrCat("\"", node.Scalar(), "\"") : "not a scalar";
}

absl::Status Missing(absl::string_view field, absl::string_view key) {
  return absl::InvalidArgumentError(absl::StrCat(FieldPath(field, key), ": missing"));
}

absl::Status GetNumber(const YAML::Node& node, absl::string_view path, double* out) {
  if (node.IsScalar()) {
    try {
      *out = node.as<double>();
      return absl::OkStatus();
    } catch (const YAML::Exception&) {
      // Not a number: reported below.
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": must be a number, is ", Quoted(node)));
}

absl::Status GetRequiredNumber(const YAML::Node& doc, absl::string_view field,
                               const char* key, double* out) {
  const YAML::Node node = doc[key];
  if (!node.IsDefined() || node.IsNull()) return Missing(field, key);
  return GetNumber(node, FieldPath(field, key), out);
}

}  // namespace

absl::Status ValidateMapMetadata(const MapMetadata& meta, absl::string_view field) {
  if (!(std::isfinite(meta.resolution) && meta.resolution > 0)) {
    return absl::InvalidArgumentError(absl::StrCat(FieldPath(field, "resolution"),
                                                   ": must be positive and finite, is ",
                                                   meta.resolution));
  }
  const std::array<double, 3> origin = {meta.origin.x, meta.origin.y, meta.origin.yaw};
  for (size_t i = 0; i < origin.size(); ++i) {
    if (!std::isfinite(origin[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(field, absl::StrCat("origin[", i, "]")),
                       ": must be finite, is ", origin[i]));
    }
  }
  const std::array<std::pair<const char*, double>, 2> thresholds = {
      {{"occupied_thresh", meta.occupied_thresh}, {"free_thresh", meta.free_thresh}}};
  for (const auto& [name, value] : thresholds) {
    if (!(value >= 0 && value <= 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(field, name), ": ", value, " is outside [0, 1]"));
    }
  }
  if (!(meta.free_thresh < meta.occupied_thresh)) {
    return absl::InvalidArgumentError(
        absl::StrCat(FieldPath(field, "free_thresh"), ": ", meta.free_thresh,
                     " must be below occupied_thresh (", meta.occupied_thresh, ")"));
  }
  return absl::OkStatus();
}

absl::StatusOr<MapMetadata> ParseMapYaml(absl::string_view yaml,
                                         absl::string_view field) {
  YAML::Node doc;
  try {
    doc = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat(DocumentLabel(field), ": not valid YAML: ", e.msg, " (line ",
                     e.mark.line + 1, ", column ", e.mark.column + 1, ")"));
  }
  if (!doc.IsMap()) {
    return absl::InvalidArgumentError(
        absl::StrCat(DocumentLabel(field),
                     ": is not a YAML map of map_server fields (image, resolution, "
                     "origin, negate, occupied_thresh, free_thresh)"));
  }
  // The fields nav2_map_server's loadMapYaml requires, in its order; `mode`
  // is optional (trinary).
  MapMetadata meta;
  {
    const YAML::Node node = doc["image"];
    if (!node.IsDefined() || node.IsNull()) return Missing(field, "image");
    if (!node.IsScalar()) {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(field, "image"), ": must be a file name"));
    }
    meta.image = node.Scalar();
    if (meta.image.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(field, "image"), ": is empty"));
    }
  }
  RETURN_IF_ERROR(GetRequiredNumber(doc, field, "resolution", &meta.resolution));
  {
    const YAML::Node node = doc["origin"];
    if (!node.IsDefined() || node.IsNull()) return Missing(field, "origin");
    if (!node.IsSequence() || node.size() != 3) {
      return absl::InvalidArgumentError(absl::StrCat(
          FieldPath(field, "origin"), ": must be a list of 3 numbers [x, y, yaw], has ",
          node.IsSequence() ? absl::StrCat(node.size(), " elements") : "no list"));
    }
    std::array<double, 3> v{};
    for (size_t i = 0; i < 3; ++i) {
      RETURN_IF_ERROR(
          GetNumber(node[i], FieldPath(field, absl::StrCat("origin[", i, "]")), &v[i]));
    }
    meta.origin = {v[0], v[1], v[2]};
  }
  RETURN_IF_ERROR(GetRequiredNumber(doc, field, "free_thresh", &meta.free_thresh));
  RETURN_IF_ERROR(
      GetRequiredNumber(doc, field, "occupied_thresh", &meta.occupied_thresh));
  if (const YAML::Node node = doc["mode"]; node.IsDefined() && !node.IsNull()) {
    const std::string mode = node.IsScalar() ? node.Scalar() : "";
    if (mode == "trinary") {
      meta.mode = MapMode::kTrinary;
    } else if (mode == "scale") {
      meta.mode = MapMode::kScale;
    } else if (mode == "raw") {
      meta.mode = MapMode::kRaw;
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(field, "mode"), ": must be trinary, scale or raw, is ",
                       Quoted(node)));
    }
  }
  {
    // An integer (non-zero is true) or a boolean, as nav2 reads it.
    const YAML::Node node = doc["negate"];
    if (!node.IsDefined() || node.IsNull()) return Missing(field, "negate");
    bool parsed = false;
    if (node.IsScalar()) {
      try {
        meta.negate = node.as<int>() != 0;
        parsed = true;
      } catch (const YAML::Exception&) {
        try {
          meta.negate = node.as<bool>();
          parsed = true;
        } catch (const YAML::Exception&) {
          // Reported below.
        }
      }
    }
    if (!parsed) {
      return absl::InvalidArgumentError(absl::StrCat(FieldPath(field, "negate"),
                                                     ": must be 0, 1, true or false, is ",
                                                     Quoted(node)));
    }
  }
  RETURN_IF_ERROR(ValidateMapMetadata(meta, field));
  return meta;
}

absl::StatusOr<OccupancyGrid> DecodeMapImage(const std::string& image_bytes,
                                             const MapMetadata& meta,
                                             const GridLimits& limits,
                                             absl::string_view field) {
  RETURN_IF_ERROR(ValidateMapMetadata(meta, ""));
  if (image_bytes.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": is empty, not an image"));
  }
  InitializeMagickOnce();
  size_t width = 0;
  size_t height = 0;
  std::vector<uint8_t> level;
  std::vector<uint8_t> alpha;
  try {
    const Magick::Blob blob(image_bytes.data(), image_bytes.size());
    {
      // The size first, so that an image over the limit is never decoded.
      Magick::Image header;
      header.quiet(true);
      header.ping(blob);
      width = header.columns();
      height = header.rows();
    }
    if (width == 0 || height == 0) {
      return absl::InvalidArgumentError(absl::StrCat(field, ": has no pixels"));
    }
    const uint64_t count = static_cast<uint64_t>(width) * height;
    if (count > limits.max_cells || width > UINT32_MAX || height > UINT32_MAX) {
      return absl::ResourceExhaustedError(
          absl::StrCat(field, ": ", width, " x ", height, " = ", count,
                       " cells is over the limit max_cells = ", limits.max_cells));
    }
    Magick::Image image;
    image.quiet(true);
    image.read(blob);
    if (image.columns() != width || image.rows() != height) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": decodes to ", image.columns(), " x ", image.rows(),
                       " pixels, its header says ", width, " x ", height));
    }
    // As nav2_map_server's loadMapFromFile: the grey level of the image
    // converted to grayscale (Rec. 601 luma for colour), 8 bits a pixel, and
    // the alpha channel when the image has one.
    Magick::Image gray = image;
    gray.type(Magick::GrayscaleType);
    level.resize(static_cast<size_t>(count));
    gray.write(0, 0, static_cast<unsigned int>(width), static_cast<unsigned int>(height),
               "I", Magick::CharPixel, level.data());
    if (image.matte() && meta.mode != MapMode::kRaw) {
      alpha.resize(static_cast<size_t>(count));
      image.write(0, 0, static_cast<unsigned int>(width),
                  static_cast<unsigned int>(height), "A", Magick::CharPixel,
                  alpha.data());
    }
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": does not decode as an image: ", e.what()));
  }

  // nav2 computes in single precision: p = x / 255 (1 - x / 255 unless
  // negate), compared with the thresholds as floats.
  const auto occupied = static_cast<float>(meta.occupied_thresh);
  const auto free = static_cast<float>(meta.free_thresh);
  const auto span = static_cast<float>(meta.occupied_thresh - meta.free_thresh);
  std::array<int8_t, 256> lut{};
  for (int x = 0; x < 256; ++x) {
    if (meta.mode == MapMode::kRaw) {
      lut[x] = x <= 100 ? static_cast<int8_t>(x) : kUnknownCell;
      continue;
    }
    float p = static_cast<float>(x) / 255.0F;
    if (!meta.negate) p = 1.0F - p;
    int8_t cell = kUnknownCell;
    if (p >= occupied) cell = 100;
    if (p <= free) cell = 0;
    if (meta.mode == MapMode::kScale && p > free && p < occupied) {
      cell = static_cast<int8_t>(std::round((p - free) / span * 100.0F));
    }
    lut[x] = cell;
  }
  std::vector<int8_t> cells(width * height);
  for (size_t y = 0; y < height; ++y) {
    // Image rows run top to bottom; grid row 0 is the bottom.
    int8_t* out = &cells[(height - 1 - y) * width];
    const uint8_t* in = &level[y * width];
    const uint8_t* a = alpha.empty() ? nullptr : &alpha[y * width];
    for (size_t x = 0; x < width; ++x) {
      out[x] = (a != nullptr && a[x] < 255) ? kUnknownCell : lut[in[x]];
    }
  }
  return OccupancyGrid::Create(static_cast<uint32_t>(width),
                               static_cast<uint32_t>(height), meta.resolution,
                               meta.origin, std::move(cells), limits);
}

absl::StatusOr<OccupancyGrid> LoadMapFile(const std::string& yaml_path,
                                          const GridLimits& limits) {
  ASSIGN_OR_RETURN(std::string text, ReadFileBytes(yaml_path, yaml_path));
  ASSIGN_OR_RETURN(MapMetadata meta, ParseMapYaml(text, yaml_path));
  // As nav2: a relative image path is relative to the YAML file's folder.
  std::string image_path = meta.image;
  if (image_path.front() != '/') {
    std::string folder = std::filesystem::path(yaml_path).parent_path().string();
    if (folder.empty()) folder = ".";
    image_path = absl::StrCat(folder, "/", image_path);
  }
  const std::string label = absl::StrCat(yaml_path, ": image ", image_path);
  ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(image_path, label));
  return DecodeMapImage(bytes, meta, limits, label);
}

}  // namespace parapath

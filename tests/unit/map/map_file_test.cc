// Tests of core/io/map_file.h: map_server YAML fields and their errors, and
// images (PGM 8- and 16-bit written byte by byte, PNG and BMP written with
// GraphicsMagick) read as nav2_map_server reads them: each mode, negate,
// alpha, colour, the row order, and bad files.

#include "core/io/map_file.h"

#include <Magick++.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

namespace fs = std::filesystem;

constexpr const char* kYaml =
    "image: map.pgm\n"
    "resolution: 0.05\n"
    "origin: [-10.0, -5.5, 0.25]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

void ExpectError(const absl::Status& status, absl::StatusCode code,
                 const std::string& prefix) {
  EXPECT_EQ(status.code(), code) << status;
  EXPECT_TRUE(absl::StartsWith(status.message(), prefix))
      << "message: " << status.message() << "\nexpected prefix: " << prefix;
}

// A folder of its own under the test's temporary directory, removed after.
class MapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           absl::StrCat("parapath_map_file_test_", getpid(), "_",
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    static std::once_flag once;
    std::call_once(once, [] { Magick::InitializeMagick(nullptr); });
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& bytes) const {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  }

  fs::path dir_;
};

// An 8-bit binary PGM, rows top to bottom.
std::string Pgm8(uint32_t width, uint32_t height, const std::vector<uint8_t>& pixels) {
  std::string out = absl::StrCat("P5\n", width, " ", height, "\n255\n");
  out.append(pixels.begin(), pixels.end());
  return out;
}

// A 16-bit binary PGM (big-endian samples), rows top to bottom.
std::string Pgm16(uint32_t width, uint32_t height, const std::vector<uint16_t>& pixels) {
  std::string out = absl::StrCat("P5\n", width, " ", height, "\n65535\n");
  for (const uint16_t v : pixels) {
    out.push_back(static_cast<char>(v >> 8));
    out.push_back(static_cast<char>(v & 0xff));
  }
  return out;
}

struct Rgba {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
  uint8_t a = 255;
};

// An 8-bit level as a GraphicsMagick quantum (of whatever depth it was built
// with).
Magick::Quantum Level(int x) {
  return static_cast<Magick::Quantum>(static_cast<unsigned>(x) * (MaxRGB / 255U));
}

// An image written by GraphicsMagick itself in `format` (PNG, BMP), one row.
std::string MagickImage(const std::vector<Rgba>& pixels, const std::string& format,
                        bool alpha, bool gray) {
  Magick::Image image(Magick::Geometry(static_cast<unsigned>(pixels.size()), 1),
                      Magick::Color(0, 0, 0));
  image.type(alpha ? Magick::TrueColorMatteType : Magick::TrueColorType);
  image.matte(alpha);
  for (size_t x = 0; x < pixels.size(); ++x) {
    const Rgba p = pixels[x];
    image.pixelColor(static_cast<unsigned>(x), 0,
                     Magick::Color(Level(p.r), Level(p.g), Level(p.b), Level(255 - p.a)));
  }
  if (gray && !alpha) image.type(Magick::GrayscaleType);
  image.depth(8);
  image.magick(format);
  Magick::Blob blob;
  image.write(&blob);
  return std::string(static_cast<const char*>(blob.data()), blob.length());
}

MapMetadata Meta(MapMode mode = MapMode::kTrinary, bool negate = false) {
  MapMetadata meta;
  meta.image = "x";
  meta.resolution = 1;
  meta.mode = mode;
  meta.negate = negate;
  return meta;
}

// The cells of a one-row image, left to right.
std::vector<int> Row(const OccupancyGrid& grid) {
  std::vector<int> out;
  for (uint32_t c = 0; c < grid.width(); ++c) out.push_back(grid.at(0, c));
  return out;
}

TEST_F(MapFileTest, ParsesTheFields) {
  absl::StatusOr<MapMetadata> meta = ParseMapYaml(kYaml, "office.yaml");
  ASSERT_TRUE(meta.ok()) << meta.status();
  EXPECT_EQ(meta->image, "map.pgm");
  EXPECT_DOUBLE_EQ(meta->resolution, 0.05);
  EXPECT_DOUBLE_EQ(meta->origin.x, -10);
  EXPECT_DOUBLE_EQ(meta->origin.y, -5.5);
  EXPECT_DOUBLE_EQ(meta->origin.yaw, 0.25);
  EXPECT_FALSE(meta->negate);
  EXPECT_DOUBLE_EQ(meta->occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(meta->free_thresh, 0.196);
  EXPECT_EQ(meta->mode, MapMode::kTrinary);  // The default.
  for (const auto& [text, mode] :
       std::vector<std::pair<std::string, MapMode>>{{"trinary", MapMode::kTrinary},
                                                    {"scale", MapMode::kScale},
                                                    {"raw", MapMode::kRaw}}) {
    meta = ParseMapYaml(absl::StrCat(kYaml, "mode: ", text, "\n"), "office.yaml");
    ASSERT_TRUE(meta.ok()) << meta.status();
    EXPECT_EQ(meta->mode, mode);
  }
  // negate as an integer (non-zero is true) or a boolean, as nav2 reads it.
  for (const auto& [text, value] : std::vector<std::pair<std::string, bool>>{
           {"1", true}, {"0", false}, {"true", true}, {"false", false}, {"2", true}}) {
    std::string yaml = kYaml;
    yaml.replace(yaml.find("negate: 0"), 9, absl::StrCat("negate: ", text));
    meta = ParseMapYaml(yaml, "office.yaml");
    ASSERT_TRUE(meta.ok()) << meta.status();
    EXPECT_EQ(meta->negate, value) << text;
  }
}

TEST_F(MapFileTest, AMissingFieldIsNamed) {
  for (const std::string field :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    std::string yaml;
    for (const absl::string_view line : absl::StrSplit(kYaml, '\n')) {
      if (!line.empty() && !absl::StartsWith(line, field + ":"))
        absl::StrAppend(&yaml, line, "\n");
    }
    ExpectError(ParseMapYaml(yaml, "office.yaml").status(),
                absl::StatusCode::kInvalidArgument,
                absl::StrCat("office.yaml: ", field, ": missing"));
  }
}

TEST_F(MapFileTest, BadValuesAreNamed) {
  struct Bad {
    std::string from;
    std::string to;
    std::string prefix;
  };
  const std::vector<Bad> cases = {
      {"resolution: 0.05", "resolution: 0", "m.yaml: resolution: "},
      {"resolution: 0.05", "resolution: -1", "m.yaml: resolution: "},
      {"resolution: 0.05", "resolution: .nan", "m.yaml: resolution: "},
      {"resolution: 0.05", "resolution: abc", "m.yaml: resolution: must be a number"},
      {"origin: [-10.0, -5.5, 0.25]", "origin: [.nan, 0, 0]", "m.yaml: origin[0]: "},
      {"origin: [-10.0, -5.5, 0.25]", "origin: [0, .inf, 0]", "m.yaml: origin[1]: "},
      {"origin: [-10.0, -5.5, 0.25]", "origin: [0, 0, x]", "m.yaml: origin[2]: "},
      {"origin: [-10.0, -5.5, 0.25]", "origin: [0, 0]", "m.yaml: origin: "},
      {"origin: [-10.0, -5.5, 0.25]", "origin: 3", "m.yaml: origin: "},
      {"occupied_thresh: 0.65", "occupied_thresh: 1.5",
       "m.yaml: occupied_thresh: 1.5 is outside"},
      {"occupied_thresh: 0.65", "occupied_thresh: -0.1", "m.yaml: occupied_thresh: "},
      {"free_thresh: 0.196", "free_thresh: -0.5", "m.yaml: free_thresh: -0.5 is outside"},
      {"free_thresh: 0.196", "free_thresh: 0.7",
       "m.yaml: free_thresh: 0.7 must be below"},
      {"free_thresh: 0.196", "free_thresh: 0.65",
       "m.yaml: free_thresh: 0.65 must be below"},
      {"negate: 0", "negate: maybe", "m.yaml: negate: "},
      {"image: map.pgm", "image: \"\"", "m.yaml: image: is empty"},
      {"image: map.pgm", "image: [a, b]", "m.yaml: image: "},
  };
  for (const Bad& bad : cases) {
    SCOPED_TRACE(bad.to);
    std::string yaml = kYaml;
    ASSERT_NE(yaml.find(bad.from), std::string::npos);
    yaml.replace(yaml.find(bad.from), bad.from.size(), bad.to);
    ExpectError(ParseMapYaml(yaml, "m.yaml").status(), absl::StatusCode::kInvalidArgument,
                bad.prefix);
  }
  ExpectError(ParseMapYaml(absl::StrCat(kYaml, "mode: fancy\n"), "m.yaml").status(),
              absl::StatusCode::kInvalidArgument,
              "m.yaml: mode: must be trinary, scale or raw");
  ExpectError(ParseMapYaml("image: [unclosed", "m.yaml").status(),
              absl::StatusCode::kInvalidArgument, "m.yaml: not valid YAML");
  ExpectError(ParseMapYaml("- just\n- a list\n", "m.yaml").status(),
              absl::StatusCode::kInvalidArgument, "m.yaml: is not a YAML map");
}

TEST_F(MapFileTest, ValidateNamesFieldsBelowAPathPrefix) {
  MapMetadata meta = Meta();
  meta.resolution = 0;
  ExpectError(ValidateMapMetadata(meta, "map."), absl::StatusCode::kInvalidArgument,
              "map.resolution: ");
  meta = Meta();
  meta.origin.yaw = std::nan("");
  ExpectError(ValidateMapMetadata(meta, "map."), absl::StatusCode::kInvalidArgument,
              "map.origin[2]: ");
  EXPECT_TRUE(ValidateMapMetadata(Meta(), "map.").ok());
}

TEST_F(MapFileTest, TrinaryFollowsTheThresholdsOnEveryGreyLevel) {
  std::vector<uint8_t> pixels(256);
  for (int x = 0; x < 256; ++x) pixels[static_cast<size_t>(x)] = static_cast<uint8_t>(x);
  for (const bool negate : {false, true}) {
    SCOPED_TRACE(negate ? "negate" : "no negate");
    absl::StatusOr<OccupancyGrid> grid =
        DecodeMapImage(Pgm8(256, 1, pixels), Meta(MapMode::kTrinary, negate));
    ASSERT_TRUE(grid.ok()) << grid.status();
    for (int x = 0; x < 256; ++x) {
      // None of these 256 levels is within 1e-6 of 0.65 or 0.196, so the
      // rule in real numbers decides.
      const double p = negate ? x / 255.0 : 1 - x / 255.0;
      const int expected = p >= 0.65 ? 100 : p <= 0.196 ? 0 : -1;
      EXPECT_EQ(grid->at(0, static_cast<uint32_t>(x)), expected) << "x = " << x;
    }
  }
  // The ROS conventions: 0 occupied, 205 unknown, 254 free.
  absl::StatusOr<OccupancyGrid> grid = DecodeMapImage(Pgm8(3, 1, {0, 205, 254}), Meta());
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{100, -1, 0}));
}

TEST_F(MapFileTest, TrinaryThresholdsAreInclusiveInSinglePrecisionAsNav2) {
  // 153 / 255 = 0.6 and 51 / 255 = 0.2: with negate, p equals the
  // thresholds (as floats) and both comparisons include them.
  MapMetadata meta = Meta(MapMode::kTrinary, true);
  meta.occupied_thresh = 0.6;
  meta.free_thresh = 0.2;
  absl::StatusOr<OccupancyGrid> grid =
      DecodeMapImage(Pgm8(6, 1, {152, 153, 154, 50, 51, 52}), meta);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{-1, 100, 100, 0, 0, -1}));
  // Without negate, 1.0f - 102 / 255.0f rounds to 0.6f too: occupied.
  meta.negate = false;
  grid = DecodeMapImage(Pgm8(3, 1, {101, 102, 103}), meta);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{100, 100, -1}));
}

TEST_F(MapFileTest, ImageRowsRunTopToBottom) {
  // 2 x 3 image: top row occupied, middle unknown, bottom free.
  absl::StatusOr<OccupancyGrid> grid =
      DecodeMapImage(Pgm8(2, 3, {0, 0, 205, 205, 254, 254}), Meta());
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->at(0, 0), 0);
  EXPECT_EQ(grid->at(1, 1), -1);
  EXPECT_EQ(grid->at(2, 0), 100);
}

TEST_F(MapFileTest, ScaleModeScalesBetweenTheThresholds) {
  MapMetadata meta = Meta(MapMode::kScale, true);
  meta.occupied_thresh = 0.8;
  meta.free_thresh = 0.2;
  const std::vector<uint8_t> pixels = {0, 51, 60, 128, 200, 204, 255};
  absl::StatusOr<OccupancyGrid> grid = DecodeMapImage(Pgm8(7, 1, pixels), meta);
  ASSERT_TRUE(grid.ok());
  std::vector<int> expected;
  for (const uint8_t x : pixels) {
    const double p = x / 255.0;
    expected.push_back(p >= 0.8   ? 100
                       : p <= 0.2 ? 0
                                  : static_cast<int>(std::lround(100 * (p - 0.2) / 0.6)));
  }
  EXPECT_EQ(Row(*grid), expected);
  EXPECT_EQ(Row(*grid)[3], 50);  // 128 / 255 = 0.502 -> 50.
}

TEST_F(MapFileTest, RawModeTakesTheLevelItself) {
  absl::StatusOr<OccupancyGrid> grid =
      DecodeMapImage(Pgm8(6, 1, {0, 1, 65, 100, 101, 255}), Meta(MapMode::kRaw));
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{0, 1, 65, 100, -1, -1}));
  // negate does not apply in raw mode.
  grid = DecodeMapImage(Pgm8(2, 1, {0, 100}), Meta(MapMode::kRaw, true));
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{0, 100}));
}

TEST_F(MapFileTest, SixteenBitPgmIsScaledToEightBits) {
  // GraphicsMagick exports 16-bit level v as floor(v / 257): 52941 is still
  // 205 (unknown), 52942 is 206 (free).
  absl::StatusOr<OccupancyGrid> grid =
      DecodeMapImage(Pgm16(5, 1, {0, 52685, 52941, 52942, 65535}), Meta());
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_EQ(Row(*grid), (std::vector<int>{100, -1, -1, 0, 0}));
  grid = DecodeMapImage(Pgm16(3, 1, {0, 25700, 25957}), Meta(MapMode::kRaw));
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{0, 100, -1}));
}

TEST_F(MapFileTest, PngGrayAndColourAndBmp) {
  const std::vector<Rgba> gray = {{0, 0, 0}, {205, 205, 205}, {254, 254, 254}};
  for (const std::string format : {"PNG", "BMP"}) {
    SCOPED_TRACE(format);
    absl::StatusOr<OccupancyGrid> grid =
        DecodeMapImage(MagickImage(gray, format, false, format == "PNG"), Meta());
    ASSERT_TRUE(grid.ok()) << grid.status();
    EXPECT_EQ(Row(*grid), (std::vector<int>{100, -1, 0}));
  }
  // Colour: the Rec. 601 luma, 0.299 R + 0.587 G + 0.114 B: red 76 and blue
  // 29 are dark (occupied), green 149 is unknown, (250, 255, 250) is free.
  const std::vector<Rgba> colour = {
      {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {250, 255, 250}};
  for (const std::string format : {"PNG", "BMP"}) {
    SCOPED_TRACE(format);
    absl::StatusOr<OccupancyGrid> grid =
        DecodeMapImage(MagickImage(colour, format, false, false), Meta());
    ASSERT_TRUE(grid.ok()) << grid.status();
    EXPECT_EQ(Row(*grid), (std::vector<int>{100, -1, 100, 0}));
  }
}

TEST_F(MapFileTest, AlphaBelow255IsUnknownInTrinaryAndScaleButNotRaw) {
  const std::vector<Rgba> pixels = {{254, 254, 254, 255},
                                    {254, 254, 254, 254},
                                    {0, 0, 0, 0},
                                    {0, 0, 0, 255},
                                    {50, 50, 50, 10}};
  const std::string png = MagickImage(pixels, "PNG", true, false);
  absl::StatusOr<OccupancyGrid> grid = DecodeMapImage(png, Meta(MapMode::kTrinary));
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_EQ(Row(*grid), (std::vector<int>{0, -1, -1, 100, -1}));
  grid = DecodeMapImage(png, Meta(MapMode::kScale));
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{0, -1, -1, 100, -1}));
  grid = DecodeMapImage(png, Meta(MapMode::kRaw));
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(Row(*grid), (std::vector<int>{-1, -1, 0, 0, 50}));
}

TEST_F(MapFileTest, LoadMapFileReadsTheImageBesideTheYaml) {
  Write("maps/img/office.pgm", Pgm8(3, 2, {0, 205, 254, 254, 254, 0}));
  const std::string yaml_path =
      Write("maps/office.yaml", std::string(kYaml).replace(7, 7, "img/office.pgm"));
  absl::StatusOr<OccupancyGrid> grid = LoadMapFile(yaml_path);
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_EQ(grid->width(), 3u);
  EXPECT_EQ(grid->height(), 2u);
  EXPECT_DOUBLE_EQ(grid->resolution(), 0.05);
  EXPECT_DOUBLE_EQ(grid->origin().x, -10);
  EXPECT_DOUBLE_EQ(grid->origin().y, -5.5);
  EXPECT_DOUBLE_EQ(grid->origin().yaw, 0.25);
  EXPECT_EQ(grid->at(1, 0), 100);  // The image's top-left pixel.
  EXPECT_EQ(grid->at(0, 2), 100);
  EXPECT_EQ(grid->at(1, 1), -1);
  // An absolute image path is used as it is.
  const std::string abs_yaml =
      Write("elsewhere/abs.yaml",
            std::string(kYaml).replace(7, 7, (dir_ / "maps/img/office.pgm").string()));
  EXPECT_TRUE(LoadMapFile(abs_yaml).ok());
}

TEST_F(MapFileTest, LoadMapFileErrorsNameTheFiles) {
  const std::string missing_yaml = (dir_ / "none.yaml").string();
  ExpectError(LoadMapFile(missing_yaml).status(), absl::StatusCode::kNotFound,
              absl::StrCat(missing_yaml, ": no such file"));
  const std::string yaml_path = Write("m.yaml", kYaml);
  const absl::Status no_image = LoadMapFile(yaml_path).status();
  ExpectError(no_image, absl::StatusCode::kNotFound, absl::StrCat(yaml_path, ": image "));
  EXPECT_TRUE(absl::StrContains(no_image.message(), "map.pgm: no such file")) << no_image;

  Write("map.pgm", "this is not an image at all");
  ExpectError(LoadMapFile(yaml_path).status(), absl::StatusCode::kInvalidArgument,
              absl::StrCat(yaml_path, ": image "));
  EXPECT_TRUE(absl::StrContains(LoadMapFile(yaml_path).status().message(),
                                "does not decode as an image"));
  // A PGM cut short.
  std::string truncated = Pgm8(100, 100, std::vector<uint8_t>(10000, 254));
  truncated.resize(truncated.size() / 2);
  Write("map.pgm", truncated);
  ExpectError(LoadMapFile(yaml_path).status(), absl::StatusCode::kInvalidArgument,
              absl::StrCat(yaml_path, ": image "));
  // Over the cell limit: refused from the header, naming the limit.
  Write("map.pgm", Pgm8(100, 100, std::vector<uint8_t>(10000, 254)));
  GridLimits limits;
  limits.max_cells = 9999;
  const absl::Status big = LoadMapFile(yaml_path, limits).status();
  ExpectError(big, absl::StatusCode::kResourceExhausted,
              absl::StrCat(yaml_path, ": image "));
  EXPECT_TRUE(absl::StrContains(big.message(), "max_cells = 9999")) << big;
  limits.max_cells = 10000;
  EXPECT_TRUE(LoadMapFile(yaml_path, limits).ok());
  // A bad field in the YAML names the YAML file and the field.
  std::string zero = kYaml;
  zero.replace(zero.find("0.05"), 4, "0.0");
  const std::string bad = Write("bad.yaml", zero);
  ExpectError(LoadMapFile(bad).status(), absl::StatusCode::kInvalidArgument,
              absl::StrCat(bad, ": resolution: "));
}

TEST_F(MapFileTest, DecodeRejectsEmptyAndCorruptBytes) {
  ExpectError(DecodeMapImage("", Meta(), {}, "map.image").status(),
              absl::StatusCode::kInvalidArgument, "map.image: is empty");
  ExpectError(
      DecodeMapImage("\x89PNG\r\n\x1a\n garbage", Meta(), {}, "map.image").status(),
      absl::StatusCode::kInvalidArgument, "map.image: does not decode");
}

}  // namespace
}  // namespace parapath

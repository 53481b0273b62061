// The shared real maps (../shared/maps/*.yaml, from ROS 2 Navigation): each
// loads, its cells match a plain PGM reader written here that applies
// nav2's rule (so the import reads maps as nav2 does), and its polygons pass
// the independent checker of grid_checker.h (on every cell next to a
// free/non-free boundary and on a sample of the others). Prints the cell
// counts and the edges at a few simplification tolerances. Skips when the
// folder is absent.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/io/map_file.h"
#include "core/map/grid_polygons.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "gtest/gtest.h"
#include "tests/unit/map/grid_checker.h"

namespace parapath {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> SharedMaps() {
  std::vector<fs::path> out;
  const fs::path dir(PARAPATH_SHARED_MAPS);
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// "key: value" lines, enough for map_server's flat YAML.
std::map<std::string, std::string> FlatYaml(const fs::path& path) {
  std::ifstream in(path);
  std::map<std::string, std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    out[std::string(absl::StripAsciiWhitespace(line.substr(0, colon)))] =
        std::string(absl::StripAsciiWhitespace(line.substr(colon + 1)));
  }
  return out;
}

// A binary 8-bit PGM (P5, maxval 255), rows top to bottom.
struct Pgm {
  int64_t width = 0;
  int64_t height = 0;
  std::vector<uint8_t> pixels;
};

bool ReadPgm(const fs::path& path, Pgm* pgm) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)),
                    std::istreambuf_iterator<char>());
  size_t pos = 0;
  std::vector<int64_t> header;
  if (bytes.compare(0, 2, "P5") != 0) return false;
  pos = 2;
  while (header.size() < 3) {
    while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos])))
      ++pos;
    if (pos < bytes.size() && bytes[pos] == '#') {
      while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      continue;
    }
    int64_t value = 0;
    const size_t start = pos;
    while (pos < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[pos]))) {
      value = value * 10 + (bytes[pos++] - '0');
    }
    if (pos == start) return false;
    header.push_back(value);
  }
  ++pos;  // The single whitespace byte after maxval.
  if (header[2] != 255) return false;
  pgm->width = header[0];
  pgm->height = header[1];
  if (bytes.size() - pos < static_cast<size_t>(pgm->width * pgm->height)) return false;
  pgm->pixels.assign(
      bytes.begin() + static_cast<std::ptrdiff_t>(pos),
      bytes.begin() + static_cast<std::ptrdiff_t>(pos + pgm->width * pgm->height));
  return true;
}

TEST(SharedMaps, LoadAsNav2ReadsThemAndPassTheChecker) {
  const std::vector<fs::path> maps = SharedMaps();
  if (maps.empty()) {
    GTEST_SKIP() << "no shared maps in " << PARAPATH_SHARED_MAPS
                 << " (../shared/maps beside the clone); nothing to check";
  }
  for (const fs::path& yaml : maps) {
    SCOPED_TRACE(yaml.string());
    absl::StatusOr<OccupancyGrid> grid = LoadMapFile(yaml.string());
    ASSERT_TRUE(grid.ok()) << grid.status();

    // The reference: the PGM read byte by byte, nav2's trinary rule in
    // double precision.
    const std::map<std::string, std::string> fields = FlatYaml(yaml);
    ASSERT_TRUE(!fields.count("mode") || fields.at("mode") == "trinary");
    Pgm pgm;
    ASSERT_TRUE(ReadPgm(yaml.parent_path() / fields.at("image"), &pgm));
    double occupied = 0;
    double free = 0;
    int negate = 0;
    ASSERT_TRUE(absl::SimpleAtod(fields.at("occupied_thresh"), &occupied));
    ASSERT_TRUE(absl::SimpleAtod(fields.at("free_thresh"), &free));
    ASSERT_TRUE(absl::SimpleAtoi(fields.at("negate"), &negate));
    ASSERT_EQ(grid->width(), pgm.width);
    ASSERT_EQ(grid->height(), pgm.height);
    size_t counts[3] = {0, 0, 0};  // free, occupied, unknown
    size_t mismatches = 0;
    for (int64_t y = 0; y < pgm.height; ++y) {
      for (int64_t x = 0; x < pgm.width; ++x) {
        const uint8_t level = pgm.pixels[static_cast<size_t>(y * pgm.width + x)];
        const double p = negate != 0 ? level / 255.0 : 1 - level / 255.0;
        // No level sits on a threshold, where single and double precision
        // could differ.
        ASSERT_GT(std::abs(p - occupied), 1e-6);
        ASSERT_GT(std::abs(p - free), 1e-6);
        const int expected = p >= occupied ? 100 : p <= free ? 0 : -1;
        ++counts[expected == 0 ? 0 : expected == 100 ? 1 : 2];
        const int8_t cell =
            grid->at(static_cast<uint32_t>(pgm.height - 1 - y), static_cast<uint32_t>(x));
        if (cell != expected) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0u);
    std::printf("%s: %lld x %lld cells, %zu free, %zu occupied, %zu unknown\n",
                yaml.filename().c_str(), static_cast<long long>(pgm.width),
                static_cast<long long>(pgm.height), counts[0], counts[1], counts[2]);

    testing_map::RawGrid raw;
    raw.width = grid->width();
    raw.height = grid->height();
    raw.blocked.resize(grid->cells().size());
    for (size_t i = 0; i < raw.blocked.size(); ++i) {
      raw.blocked[i] = grid->cells()[i] < 0 || grid->cells()[i] >= 65;
    }
    // Every cell next to a change of free/non-free, and every 37th other.
    auto which = [&raw](int64_t row, int64_t col) {
      const bool b = raw.At(row, col);
      for (int64_t dr = -1; dr <= 1; ++dr) {
        for (int64_t dc = -1; dc <= 1; ++dc) {
          const int64_t r = row + dr;
          const int64_t c = col + dc;
          if (r >= 0 && c >= 0 && r < raw.height && c < raw.width && raw.At(r, c) != b) {
            return true;
          }
        }
      }
      return (row * raw.width + col) % 37 == 0;
    };
    const testing_map::GridCounts grid_counts = testing_map::CountGrid(raw);
    for (const double cells : {0.0, 0.5, 1.0}) {
      SCOPED_TRACE(absl::StrCat("simplify_tolerance ", cells, " cells"));
      GridPolygonOptions options;
      options.simplify_tolerance = cells * grid->resolution();
      absl::StatusOr<GridScene> scene = GridToPolygons(*grid, options);
      ASSERT_TRUE(scene.ok()) << scene.status();
      ASSERT_TRUE(ValidateScene(scene->workspace, scene->obstacles, {}).ok());
      const Scene built = Scene::Build(scene->workspace, scene->obstacles, {});
      EXPECT_EQ(built.num_edges(), 4 + scene->stats.edges);
      EXPECT_EQ(scene->stats.components, grid_counts.components);
      EXPECT_EQ(scene->stats.holes, grid_counts.holes);
      EXPECT_EQ(scene->stats.corner_joins, grid_counts.corner_joins);
      std::vector<std::vector<testing_map::LPoint>> rings;
      for (const Polygon2& o : scene->obstacles) {
        rings.emplace_back();
        for (const Point2 p : o.points) {
          rings.back().push_back(
              testing_map::WorldToLatticeRef(p, grid->origin().x, grid->origin().y,
                                             grid->origin().yaw, grid->resolution()));
        }
      }
      const testing_map::RingLocator locator(rings, 1e-9);
      EXPECT_EQ(
          testing_map::CheckCoverage(raw, locator, options.corner_join + cells, which),
          "");
      std::printf(
          "  simplify %.1f cells: %zu blocked cells, %zu obstacles, %zu holes, %zu "
          "corner joins, "
          "%zu edges exact, %zu edges, %.4f m^2 free area lost\n",
          cells, scene->stats.blocked_cells, scene->stats.components, scene->stats.holes,
          scene->stats.corner_joins, scene->stats.edges_exact, scene->stats.edges,
          scene->stats.free_area_lost);
    }
  }
}

}  // namespace
}  // namespace parapath

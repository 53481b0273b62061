#include "tests/reference/grid_path_check.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace parapath::reference {
namespace {

// Lattice coordinates (cells) of a world point.
void ToLattice(const RawGrid& g, double x, double y, double* u, double* v) {
  const double dx = x - g.origin_x;
  const double dy = y - g.origin_y;
  const double c = std::cos(g.yaw);
  const double s = std::sin(g.yaw);
  *u = (c * dx + s * dy) / g.resolution;
  *v = (-s * dx + c * dy) / g.resolution;
}

// Distance, in cells, from lattice point (u, v) to the square of cell
// (row, col).
double CellDistance(double u, double v, int64_t row, int64_t col) {
  const double du = std::max({static_cast<double>(col) - u, 0.0, u - (col + 1.0)});
  const double dv = std::max({static_cast<double>(row) - v, 0.0, v - (row + 1.0)});
  return std::hypot(du, dv);
}

std::string Trim(const std::string& s) {
  size_t a = 0;
  size_t b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// Next whitespace-separated header token of a PGM, skipping # comments.
bool PgmToken(const std::string& bytes, size_t* pos, std::string* token) {
  token->clear();
  while (*pos < bytes.size()) {
    const char c = bytes[*pos];
    if (c == '#') {
      while (*pos < bytes.size() && bytes[*pos] != '\n') ++*pos;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++*pos;
    } else {
      break;
    }
  }
  while (*pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[*pos]))) {
    token->push_back(bytes[(*pos)++]);
  }
  return !token->empty();
}

}  // namespace

bool RawGrid::Free(int64_t row, int64_t col) const {
  if (row < 0 || col < 0 || row >= height || col >= width) return false;
  const int8_t value = cells[static_cast<size_t>(row) * width + static_cast<size_t>(col)];
  if (value < 0) return unknown_is_free;
  return value < occupied_threshold;
}

void WorldToCell(const RawGrid& grid, double x, double y, int64_t* row, int64_t* col) {
  double u = 0.0;
  double v = 0.0;
  ToLattice(grid, x, y, &u, &v);
  *col = static_cast<int64_t>(std::floor(u));
  *row = static_cast<int64_t>(std::floor(v));
}

GridPathReport CheckGridPath(const RawGrid& grid, const std::vector<Leg>& legs,
                             const GridPathCheckOptions& options) {
  GridPathReport report;
  report.min_distance = HUGE_VAL;
  const double tol_cells = options.touch_tolerance / grid.resolution;
  for (const Leg& leg : legs) {
    const double bound = std::hypot(leg.qx - leg.sx, leg.qy - leg.sy) +
                         std::hypot(leg.tx - leg.qx, leg.ty - leg.qy);
    const double step = options.max_step_cells * grid.resolution;
    const auto n = static_cast<int64_t>(std::min(std::ceil(bound / step) + 1.0, 2e7));
    for (int64_t i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(n);
      const double a = (1 - t) * (1 - t);
      const double b = 2 * t * (1 - t);
      const double c = t * t;
      const double x = a * leg.sx + b * leg.qx + c * leg.tx;
      const double y = a * leg.sy + b * leg.qy + c * leg.ty;
      ++report.samples;
      double u = 0.0;
      double v = 0.0;
      ToLattice(grid, x, y, &u, &v);
      const auto col = static_cast<int64_t>(std::floor(u));
      const auto row = static_cast<int64_t>(std::floor(v));
      const int r = options.search_cells;
      for (int64_t rr = row - r; rr <= row + r; ++rr) {
        for (int64_t cc = col - r; cc <= col + r; ++cc) {
          if (grid.Free(rr, cc)) continue;
          const double d = CellDistance(u, v, rr, cc);
          report.min_distance = std::min(report.min_distance, d * grid.resolution);
          if (d <= tol_cells && !report.touches) {
            report.touches = true;
            report.touch_x = x;
            report.touch_y = y;
            report.touch_row = rr;
            report.touch_col = cc;
          }
        }
      }
    }
  }
  return report;
}

bool FreeConnected(const RawGrid& grid, int64_t row_a, int64_t col_a, int64_t row_b,
                   int64_t col_b) {
  if (!grid.Free(row_a, col_a) || !grid.Free(row_b, col_b)) return false;
  std::vector<uint8_t> seen(grid.cells.size(), 0);
  std::vector<std::pair<int64_t, int64_t>> stack = {{row_a, col_a}};
  seen[static_cast<size_t>(row_a) * grid.width + static_cast<size_t>(col_a)] = 1;
  while (!stack.empty()) {
    const auto [r, c] = stack.back();
    stack.pop_back();
    if (r == row_b && c == col_b) return true;
    for (const auto& [dr, dc] :
         {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int64_t nr = r + dr;
      const int64_t nc = c + dc;
      if (!grid.Free(nr, nc)) continue;
      uint8_t& s = seen[static_cast<size_t>(nr) * grid.width + static_cast<size_t>(nc)];
      if (s != 0) continue;
      s = 1;
      stack.emplace_back(nr, nc);
    }
  }
  return false;
}

bool ReadRawMap(const std::string& yaml_path, RawGrid* grid, std::string* error) {
  std::ifstream yaml(yaml_path);
  if (!yaml) {
    *error = "cannot read " + yaml_path;
    return false;
  }
  std::map<std::string, std::string> fields;
  std::string line;
  while (std::getline(yaml, line)) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    fields[Trim(line.substr(0, colon))] = Trim(line.substr(colon + 1));
  }
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    if (fields.count(key) == 0) {
      *error = yaml_path + ": no " + key;
      return false;
    }
  }
  if (fields.count("mode") != 0 && fields["mode"] != "trinary") {
    *error = yaml_path + ": only trinary mode is read here";
    return false;
  }
  std::string origin = fields["origin"];
  std::replace(origin.begin(), origin.end(), '[', ' ');
  std::replace(origin.begin(), origin.end(), ']', ' ');
  std::replace(origin.begin(), origin.end(), ',', ' ');
  std::istringstream origin_in(origin);
  origin_in >> grid->origin_x >> grid->origin_y >> grid->yaw;
  grid->resolution = std::stod(fields["resolution"]);
  const bool negate = std::stoi(fields["negate"]) != 0;
  const double occupied = std::stod(fields["occupied_thresh"]);
  const double free = std::stod(fields["free_thresh"]);

  std::string image = fields["image"];
  if (image.size() >= 2 && (image.front() == '"' || image.front() == '\'')) {
    image = image.substr(1, image.size() - 2);
  }
  if (image.empty() || image[0] != '/') {
    const size_t slash = yaml_path.rfind('/');
    if (slash != std::string::npos) image = yaml_path.substr(0, slash + 1) + image;
  }
  std::ifstream pgm(image, std::ios::binary);
  if (!pgm) {
    *error = "cannot read " + image;
    return false;
  }
  std::ostringstream buffer;
  buffer << pgm.rdbuf();
  const std::string bytes = buffer.str();
  size_t pos = 0;
  std::string magic;
  std::string w;
  std::string h;
  std::string maxval;
  if (!PgmToken(bytes, &pos, &magic) || magic != "P5" || !PgmToken(bytes, &pos, &w) ||
      !PgmToken(bytes, &pos, &h) || !PgmToken(bytes, &pos, &maxval) || maxval != "255") {
    *error = image + ": not an 8-bit binary PGM";
    return false;
  }
  ++pos;  // The single whitespace after maxval.
  grid->width = static_cast<uint32_t>(std::stoul(w));
  grid->height = static_cast<uint32_t>(std::stoul(h));
  const size_t n = static_cast<size_t>(grid->width) * grid->height;
  if (bytes.size() < pos + n) {
    *error = image + ": truncated";
    return false;
  }
  grid->cells.assign(n, -1);
  for (uint32_t image_row = 0; image_row < grid->height; ++image_row) {
    const uint32_t row = grid->height - 1 - image_row;
    for (uint32_t col = 0; col < grid->width; ++col) {
      const auto x = static_cast<unsigned char>(
          bytes[pos + static_cast<size_t>(image_row) * grid->width + col]);
      const double p = negate ? x / 255.0 : (255.0 - x) / 255.0;
      int8_t value = -1;
      if (p >= occupied) {
        value = 100;
      } else if (p <= free) {
        value = 0;
      }
      grid->cells[static_cast<size_t>(row) * grid->width + col] = value;
    }
  }
  return true;
}

}  // namespace parapath::reference

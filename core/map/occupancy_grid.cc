#include "core/map/occupancy_grid.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/map/field_path.h"

namespace parapath {
namespace {

// How far (in cells) a point may be from a cell boundary and still count as
// touching the cell on the other side.
constexpr double kBoundaryTolerance = 1e-9;

std::string PointText(Point2 p) { return absl::StrCat("(", p.x, ", ", p.y, ")"); }

// Why `value` is blocked under `rule`: "occupied (100 >= 65)" or "unknown (-1)".
std::string BlockedReason(int8_t value, const CellRule& rule) {
  if (value < 0) return absl::StrCat("unknown (", static_cast<int>(value), ")");
  return absl::StrCat("occupied (", static_cast<int>(value),
                      " >= ", rule.occupied_threshold, ")");
}

}  // namespace

absl::StatusOr<OccupancyGrid> OccupancyGrid::Create(uint32_t width, uint32_t height,
                                                    double resolution, GridPose origin,
                                                    std::vector<int8_t> cells,
                                                    const GridLimits& limits,
                                                    absl::string_view field) {
  if (width == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(FieldPath(field, "width"), ": must be positive, is 0"));
  }
  if (height == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(FieldPath(field, "height"), ": must be positive, is 0"));
  }
  const uint64_t count = static_cast<uint64_t>(width) * height;
  if (count > limits.max_cells) {
    return absl::ResourceExhaustedError(
        absl::StrCat(FieldPath(field, "cells"), ": ", width, " x ", height, " = ", count,
                     " cells is over the limit max_cells = ", limits.max_cells));
  }
  if (!(std::isfinite(resolution) && resolution > 0)) {
    return absl::InvalidArgumentError(absl::StrCat(FieldPath(field, "resolution"),
                                                   ": must be positive and finite, is ",
                                                   resolution));
  }
  const std::array<std::pair<const char*, double>, 3> pose = {
      {{"origin.x", origin.x}, {"origin.y", origin.y}, {"origin.yaw", origin.yaw}}};
  for (const auto& [name, value] : pose) {
    if (!std::isfinite(value)) {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(field, name), ": must be finite, is ", value));
    }
  }
  if (cells.size() != count) {
    return absl::InvalidArgumentError(absl::StrCat(FieldPath(field, "cells"), ": ",
                                                   cells.size(),
                                                   " values, width * height is ", count));
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    if (cells[i] < kUnknownCell || cells[i] > 100) {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(field, absl::StrCat("cells[", i, "]")), ": ",
                       static_cast<int>(cells[i]), " is not -1 (unknown) or 0..100"));
    }
  }
  OccupancyGrid grid;
  grid.width_ = width;
  grid.height_ = height;
  grid.resolution_ = resolution;
  grid.origin_ = origin;
  grid.cells_ = std::move(cells);
  return grid;
}

Point2 OccupancyGrid::LatticeToWorld(double u, double v) const {
  const double c = std::cos(origin_.yaw);
  const double s = std::sin(origin_.yaw);
  return {origin_.x + resolution_ * (c * u - s * v),
          origin_.y + resolution_ * (s * u + c * v)};
}

Point2 OccupancyGrid::WorldToLattice(Point2 world) const {
  const double c = std::cos(origin_.yaw);
  const double s = std::sin(origin_.yaw);
  const double dx = (world.x - origin_.x) / resolution_;
  const double dy = (world.y - origin_.y) / resolution_;
  return {c * dx + s * dy, -s * dx + c * dy};
}

std::optional<GridCell> OccupancyGrid::CellAt(Point2 world) const {
  const Point2 l = WorldToLattice(world);
  // Written so that NaN is outside.
  if (!(l.x >= 0 && l.y >= 0 && l.x < width_ && l.y < height_)) return std::nullopt;
  return GridCell{static_cast<int64_t>(std::floor(l.y)),
                  static_cast<int64_t>(std::floor(l.x))};
}

absl::Status ValidateCellRule(const CellRule& rule, absl::string_view field) {
  if (rule.occupied_threshold < 1 || rule.occupied_threshold > 100) {
    return absl::InvalidArgumentError(absl::StrCat(FieldPath(field, "occupied_threshold"),
                                                   ": ", rule.occupied_threshold,
                                                   " is outside 1..100"));
  }
  return absl::OkStatus();
}

absl::Status CheckEndpointCell(const OccupancyGrid& grid, const CellRule& rule, Point2 p,
                               absl::string_view field) {
  if (!IsFinite(p)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": ", PointText(p), " is not a finite point"));
  }
  const std::optional<GridCell> cell = grid.CellAt(p);
  if (!cell.has_value()) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", PointText(p),
                                                   " is outside the map (", grid.width(),
                                                   " x ", grid.height(), " cells)"));
  }
  const auto row = static_cast<uint32_t>(cell->row);
  const auto col = static_cast<uint32_t>(cell->col);
  if (const int8_t value = grid.at(row, col); rule.Blocked(value)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": ", PointText(p), " is in cell (row ", row, ", col ", col,
                     "), ", BlockedReason(value, rule)));
  }
  // On (or within rounding of) a cell boundary, the cells on the other side
  // touch p too.
  const Point2 l = grid.WorldToLattice(p);
  const double fu = l.x - col;
  const double fv = l.y - row;
  std::array<int64_t, 2> cols = {cell->col, cell->col};
  std::array<int64_t, 2> rows = {cell->row, cell->row};
  if (fu < kBoundaryTolerance) cols[1] = cell->col - 1;
  if (1.0 - fu < kBoundaryTolerance) cols[1] = cell->col + 1;
  if (fv < kBoundaryTolerance) rows[1] = cell->row - 1;
  if (1.0 - fv < kBoundaryTolerance) rows[1] = cell->row + 1;
  for (const int64_t r : rows) {
    for (const int64_t c : cols) {
      if (r < 0 || c < 0 || r >= grid.height() || c >= grid.width()) continue;
      const int8_t value = grid.at(static_cast<uint32_t>(r), static_cast<uint32_t>(c));
      if (rule.Blocked(value)) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ": ", PointText(p), " is on the boundary of cell (row ",
                         r, ", col ", c, "), ", BlockedReason(value, rule)));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace parapath

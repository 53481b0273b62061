#include "client/render/map_render.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "client/render/png_image.h"
#include "core/status_macros.h"

namespace parapath::render {
namespace {

// Shades of the cells (grey levels of the PNG) and colours of the rest.
constexpr uint8_t kFreeGray = 255;
constexpr uint8_t kOccupiedGray = 60;
constexpr uint8_t kUnknownGray = 178;
constexpr char kFreeFill[] = "#ffffff";
constexpr char kOccupiedFill[] = "#3c3c3c";
constexpr char kUnknownFill[] = "#b2b2b2";
constexpr char kObstacleStroke[] = "#e65100";
constexpr char kObstacleFill[] = "#ff9800";
constexpr char kPathStroke[] = "#1565c0";
constexpr char kStartColor[] = "#2e7d32";
constexpr char kGoalColor[] = "#6a1b9a";
constexpr char kInk[] = "#222222";
constexpr char kOutsideFill[] = "#e6ecf2";  // Around the grid's rectangle.

constexpr double kMargin = 20;  // Canvas edge to panel, px.
constexpr double kHeaderHeight = 64;
constexpr double kFooterHeight = 84;  // Scale bar and legend.
constexpr double kFontSize = 13;

// `v` to 0.01 px (or `decimals`), trailing zeros dropped; not finite as 0.
std::string Num(double v, int decimals = 2) {
  if (!std::isfinite(v)) v = 0.0;
  v = std::clamp(v, -1e9, 1e9);
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  std::string s(buf, static_cast<size_t>(r.ptr - buf));
  if (decimals > 0) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// `v` to `digits` significant digits, for text.
std::string Sig(double v, int digits = 4) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, digits);
  return std::string(buf, static_cast<size_t>(r.ptr - buf));
}

std::string Escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

struct Pt {
  double x = 0.0;
  double y = 0.0;
};

// World bounds, grown point by point.
struct Bounds {
  double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
  void Add(Pt p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  [[nodiscard]] bool empty() const { return !(x0 <= x1 && y0 <= y1); }
};

// The grid's lattice (u, v) in cells to world.
struct GridFrame {
  double ox, oy, c, s, res;
  [[nodiscard]] Pt World(double u, double v) const {
    return {ox + res * (c * u - s * v), oy + res * (s * u + c * v)};
  }
};

// World to canvas: (x, y) -> (x0 + k (x - wx0), y0 - k (y - wy0)).
struct View {
  double k, px0, py0, wx0, wy0;
  [[nodiscard]] Pt Screen(Pt w) const {
    return {px0 + k * (w.x - wx0), py0 - k * (w.y - wy0)};
  }
  [[nodiscard]] Pt Screen(const v1::Point2& p) const { return Screen(Pt{p.x(), p.y()}); }
};

std::string XY(Pt p) { return absl::StrCat(Num(p.x), " ", Num(p.y)); }

// The legs of the answer's path as (start, control, goal) triples.
std::vector<std::array<v1::Point2, 3>> Legs(const v1::PlanPathResponse* response) {
  std::vector<std::array<v1::Point2, 3>> legs;
  if (response == nullptr || !response->has_path() ||
      (response->status() != v1::PLAN_STATUS_FOUND &&
       response->status() != v1::PLAN_STATUS_FOUND_CHAIN)) {
    return legs;
  }
  const v1::Path& path = response->path();
  if (path.segments_size() == 0) {
    legs.push_back({path.start(), path.control(), path.goal()});
  }
  for (const v1::PathSegment& leg : path.segments()) {
    legs.push_back({leg.start(), leg.control(), leg.goal()});
  }
  return legs;
}

// A round length for the scale bar: 1, 2 or 5 times a power of ten, at most
// `limit`.
double RoundLength(double limit) {
  const double p = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= limit) return m * p;
  }
  return p;
}

}  // namespace

absl::StatusOr<std::string> RenderMapSvg(const MapDrawing& drawing,
                                         const MapSvgOptions& options) {
  const v1::OccupancyGrid& grid = drawing.grid;
  const uint32_t w = grid.width();
  const uint32_t h = grid.height();
  if (w == 0 || h == 0 || grid.data().size() != uint64_t{w} * h) {
    return absl::InvalidArgumentError(absl::StrCat("grid.data: ", grid.data().size(),
                                                   " bytes for ", w, " x ", h, " cells"));
  }
  const GridFrame frame{grid.origin().x(), grid.origin().y(),
                        std::cos(grid.origin().yaw()), std::sin(grid.origin().yaw()),
                        grid.resolution()};

  // The raster, image rows top to bottom (grid row h - 1 first), and the
  // lattice box of the known cells.
  std::vector<uint8_t> pixels(grid.data().size());
  uint32_t col0 = w, col1 = 0, row0 = h, row1 = 0;
  for (uint32_t row = 0; row < h; ++row) {
    for (uint32_t col = 0; col < w; ++col) {
      const auto value = static_cast<int8_t>(
          static_cast<uint8_t>(grid.data()[static_cast<size_t>(row) * w + col]));
      uint8_t gray = kUnknownGray;
      if (value >= 0) {
        gray = value >= static_cast<int>(drawing.occupied_threshold) ? kOccupiedGray
                                                                     : kFreeGray;
        col0 = std::min(col0, col);
        col1 = std::max(col1, col);
        row0 = std::min(row0, row);
        row1 = std::max(row1, row);
      }
      pixels[static_cast<size_t>(h - 1 - row) * w + col] = gray;
    }
  }
  ASSIGN_OR_RETURN(std::string png, EncodeGrayPng(w, h, pixels));

  // What to show, in world units.
  Bounds shown;
  const bool crop = options.crop_to_known && col0 <= col1;
  const double u0 = crop ? col0 : 0, u1 = crop ? col1 + 1.0 : w;
  const double v0 = crop ? row0 : 0, v1 = crop ? row1 + 1.0 : h;
  for (Pt corner : {frame.World(u0, v0), frame.World(u1, v0), frame.World(u1, v1),
                    frame.World(u0, v1)}) {
    shown.Add(corner);
  }
  shown.Add({drawing.start.x(), drawing.start.y()});
  shown.Add({drawing.goal.x(), drawing.goal.y()});
  const std::vector<std::array<v1::Point2, 3>> legs = Legs(drawing.response);
  for (const auto& leg : legs) {
    for (int i = 0; i <= 32; ++i) {  // The curve, not its control point.
      const double t = i / 32.0;
      const double a = (1 - t) * (1 - t), b = 2 * t * (1 - t), c = t * t;
      shown.Add({a * leg[0].x() + b * leg[1].x() + c * leg[2].x(),
                 a * leg[0].y() + b * leg[1].y() + c * leg[2].y()});
    }
  }
  if (shown.empty()) shown = Bounds{0, 0, 1, 1};
  const double pad = 0.03 * std::max({shown.x1 - shown.x0, shown.y1 - shown.y0, 1e-9});
  shown.x0 -= pad;
  shown.y0 -= pad;
  shown.x1 += pad;
  shown.y1 += pad;
  const double world_w = shown.x1 - shown.x0, world_h = shown.y1 - shown.y0;
  const double panel_w = options.panel_width;
  const double k = std::min(panel_w / world_w, 1.2 * panel_w / world_h);
  const double panel_h = k * world_h;
  const double draw_w = k * world_w;
  const double px = kMargin + (panel_w - draw_w) / 2, py = kHeaderHeight;
  const View view{k, px, py + panel_h, shown.x0, shown.y0};
  // Whole pixels, so that screenshot tools take the size as it is.
  const double canvas_w = std::ceil(panel_w + 2 * kMargin);
  const double canvas_h = std::ceil(kHeaderHeight + panel_h + kFooterHeight);

  std::string svg;
  absl::StrAppend(&svg, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" ",
                  "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"", Num(canvas_w),
                  "\" height=\"", Num(canvas_h), "\" viewBox=\"0 0 ", Num(canvas_w), " ",
                  Num(canvas_h), "\" font-family=\"sans-serif\" font-size=\"",
                  Num(kFontSize), "\">\n");
  absl::StrAppend(&svg, "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n");

  // Header: title, then the answer and the map's numbers.
  absl::StrAppend(&svg, "<text x=\"", Num(kMargin),
                  "\" y=\"24\" font-size=\"16\" fill=\"", kInk, "\">",
                  Escape(options.title), "</text>\n");
  std::string line;
  if (drawing.response != nullptr) {
    const v1::PlanPathResponse& r = *drawing.response;
    line = v1::PlanStatus_Name(r.status());
    if (!legs.empty()) {
      absl::StrAppend(&line, ", length ", Sig(r.path().length()), ", clearance ",
                      Sig(r.path().clearance()));
      if (r.path().segments_size() > 0) {
        absl::StrAppend(&line, ", ", r.path().segments_size(), " parabolas");
      }
    }
    line += " · ";
  }
  absl::StrAppend(&line, w, " x ", h, " cells of ", Sig(grid.resolution()));
  if (drawing.stats.cells() > 0) {
    absl::StrAppend(&line, ", ", drawing.stats.blocked_cells(), " blocked; ",
                    drawing.stats.obstacles(), " polygons, ", drawing.stats.edges(),
                    " edges");
  }
  absl::StrAppend(&svg, "<text x=\"", Num(kMargin), "\" y=\"46\" fill=\"", kInk, "\">",
                  Escape(line), "</text>\n");

  // The map panel, clipped to its frame.
  absl::StrAppend(&svg, "<clipPath id=\"map-clip\"><rect x=\"", Num(px), "\" y=\"",
                  Num(py), "\" width=\"", Num(draw_w), "\" height=\"", Num(panel_h),
                  "\"/></clipPath>\n");
  absl::StrAppend(&svg, "<g id=\"panel-map\" data-scale=\"", Sig(k, 12),
                  "\" data-origin-x=\"", Sig(view.px0 - k * view.wx0, 12),
                  "\" data-origin-y=\"", Sig(view.py0 + k * view.wy0, 12),
                  "\" clip-path=\"url(#map-clip)\">\n");
  absl::StrAppend(&svg, "<rect x=\"", Num(px), "\" y=\"", Num(py), "\" width=\"",
                  Num(draw_w), "\" height=\"", Num(panel_h), "\" fill=\"", kOutsideFill,
                  "\"/>\n");
  // Image pixel (i, j) (j down) is lattice (i, h - j): screen = M (i, j) + e.
  const double a = k * frame.res * frame.c, b = -k * frame.res * frame.s;
  const double c = k * frame.res * frame.s, d = k * frame.res * frame.c;
  const Pt top_left = view.Screen(frame.World(0, h));
  absl::StrAppend(
      &svg, "<image id=\"map-cells\" data-cells-width=\"", w, "\" data-cells-height=\"",
      h, "\" x=\"0\" y=\"0\" width=\"", w, "\" height=\"", h,
      "\" preserveAspectRatio=\"none\" image-rendering=\"optimizeSpeed\" "
      "style=\"image-rendering:pixelated\" transform=\"matrix(",
      Sig(a, 12), " ", Sig(b, 12), " ", Sig(c, 12), " ", Sig(d, 12), " ",
      Sig(top_left.x, 12), " ", Sig(top_left.y, 12),
      ")\" xlink:href=\"data:image/png;base64,", absl::Base64Escape(png), "\"/>\n");

  auto ring_path = [&view](const v1::Polygon2& ring, std::string* d_attr) {
    for (int i = 0; i < ring.points_size(); ++i) {
      absl::StrAppend(d_attr, i == 0 ? "M" : "L", XY(view.Screen(ring.points(i))));
    }
    if (ring.points_size() > 0) *d_attr += "Z";
  };
  std::string obstacles;
  for (const v1::Polygon2& ring : drawing.scene.obstacles()) ring_path(ring, &obstacles);
  absl::StrAppend(
      &svg, "<path id=\"obstacles\" d=\"", obstacles, "\" fill=\"", kObstacleFill,
      "\" fill-opacity=\"0.12\" fill-rule=\"evenodd\" stroke=\"", kObstacleStroke,
      "\" stroke-width=\"0.8\" stroke-linejoin=\"round\"/>\n");
  std::string workspace;
  ring_path(drawing.scene.workspace(), &workspace);
  absl::StrAppend(&svg, "<path id=\"workspace\" d=\"", workspace,
                  "\" fill=\"none\" stroke=\"", kInk, "\" stroke-width=\"1\"/>\n");

  std::string curve;
  for (const auto& leg : legs) {
    absl::StrAppend(&curve, "M", XY(view.Screen(leg[0])), "Q", XY(view.Screen(leg[1])),
                    " ", XY(view.Screen(leg[2])));
  }
  absl::StrAppend(&svg, "<path id=\"path-curve\" d=\"", curve,
                  "\" fill=\"none\" stroke=\"#ffffff\" stroke-width=\"5\" "
                  "stroke-linecap=\"round\"/>\n");
  absl::StrAppend(&svg, "<path d=\"", curve, "\" fill=\"none\" stroke=\"", kPathStroke,
                  "\" stroke-width=\"2.5\" stroke-linecap=\"round\"/>\n");
  absl::StrAppend(&svg, "<g id=\"chain-joints\" fill=\"", kPathStroke,
                  "\" stroke=\"#ffffff\" stroke-width=\"1\">");
  for (size_t i = 1; i < legs.size(); ++i) {
    const Pt p = view.Screen(legs[i][0]);
    absl::StrAppend(&svg, "<circle cx=\"", Num(p.x), "\" cy=\"", Num(p.y),
                    "\" r=\"3.5\"/>");
  }
  absl::StrAppend(&svg, "</g>\n");
  for (const auto& [id, point, color, label] :
       {std::tuple{"start-marker", drawing.start, kStartColor, "S"},
        std::tuple{"goal-marker", drawing.goal, kGoalColor, "T"}}) {
    const Pt p = view.Screen(point);
    absl::StrAppend(&svg, "<g id=\"", id, "\" transform=\"translate(", Num(p.x), ",",
                    Num(p.y), ")\"><circle r=\"6\" fill=\"", color,
                    "\" stroke=\"#ffffff\" stroke-width=\"1.5\"/><text x=\"9\" y=\"-8\" "
                    "font-weight=\"bold\" fill=\"",
                    color,
                    "\" stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\">",
                    label, "</text></g>\n");
  }
  absl::StrAppend(&svg, "</g>\n");
  absl::StrAppend(&svg, "<rect x=\"", Num(px), "\" y=\"", Num(py), "\" width=\"",
                  Num(draw_w), "\" height=\"", Num(panel_h),
                  "\" fill=\"none\" stroke=\"#9e9e9e\"/>\n");

  // Scale bar, then the legend.
  const double bar_world = RoundLength(0.25 * world_w);
  const double bar_y = py + panel_h + 24;
  absl::StrAppend(&svg, "<g id=\"scale-bar\"><path d=\"M", Num(px), " ", Num(bar_y), "h",
                  Num(k * bar_world), "\" stroke=\"", kInk,
                  "\" stroke-width=\"3\"/><text x=\"", Num(px + k * bar_world + 8),
                  "\" y=\"", Num(bar_y + 4), "\" fill=\"", kInk, "\">", Sig(bar_world),
                  " (world units: m for ROS maps)</text></g>\n");
  absl::StrAppend(&svg, "<g id=\"legend\" transform=\"translate(", Num(px), ",",
                  Num(bar_y + 28), ")\">");
  double x = 0;
  auto swatch = [&](const std::string& shape, const char* text) {
    absl::StrAppend(&svg, "<g transform=\"translate(", Num(x), ",0)\">", shape,
                    "<text x=\"22\" y=\"5\" fill=\"", kInk, "\">", text, "</text></g>");
    x += 28 + 7.2 * std::string_view(text).size();
  };
  auto box = [](const char* fill, const char* extra) {
    return absl::StrCat("<rect x=\"0\" y=\"-7\" width=\"16\" height=\"14\" fill=\"", fill,
                        "\" stroke=\"#9e9e9e\"", extra, "/>");
  };
  swatch(box(kFreeFill, ""), "free cell");
  swatch(box(kOccupiedFill, ""), "occupied cell");
  swatch(box(kUnknownFill, ""), "unknown cell");
  swatch(absl::StrCat("<rect x=\"0\" y=\"-7\" width=\"16\" height=\"14\" fill=\"",
                      kObstacleFill, "\" fill-opacity=\"0.12\" stroke=\"",
                      kObstacleStroke, "\"/>"),
         "obstacle polygon");
  swatch(absl::StrCat("<path d=\"M0 0h16\" stroke=\"", kPathStroke,
                      "\" stroke-width=\"2.5\"/>"),
         "path");
  absl::StrAppend(&svg, "</g>\n</svg>\n");
  return svg;
}

}  // namespace parapath::render

#include "client/render/svg_render.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "parapath/v1/geometry.pb.h"
#include "parapath/v1/scene.pb.h"

namespace parapath::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// Decimals of written coordinates: markers, curves, the scene and the
// outlines of panel b to 0.01 px; the chart to 0.1 px. Both CPS panels round
// rho to 0.1 px before they merge slices (see Quantize).
constexpr int kFine = 2;
constexpr int kCoarse = 1;
constexpr double kCoarseSteps = 10.0;  // 10^kCoarse

// ---- Layout, px ----------------------------------------------------------

struct Vec {
  double x = 0.0;
  double y = 0.0;
};
Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y}; }
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y}; }
Vec operator*(double k, Vec a) { return {k * a.x, k * a.y}; }
double Norm(Vec a) { return std::hypot(a.x, a.y); }

struct Box {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
  [[nodiscard]] double right() const { return x + w; }
  [[nodiscard]] double bottom() const { return y + h; }
  [[nodiscard]] Vec center() const { return {x + w / 2, y + h / 2}; }
};

constexpr double kCanvasWidth = 1000;
constexpr double kCanvasHeight = 1050;
constexpr Box kPanelWorkspace{20, 96, 470, 470};
constexpr Box kPanelPolar{510, 96, 470, 470};
constexpr Box kPanelChart{70, 660, 890, 220};
constexpr double kPolarMargin = 50;  // Frame edge to rim, for the rim labels.
constexpr double kLegendTop = 940;
constexpr double kFontSize = 13;

// ---- Colours -------------------------------------------------------------

constexpr char kInk[] = "#222222";
constexpr char kFrameStroke[] = "#9e9e9e";
constexpr char kOutsideFill[] = "#d6d6d6";
constexpr char kWorkspaceFill[] = "#ffffff";
constexpr char kWorkspaceStroke[] = "#333333";
constexpr char kObstacleFill[] = "#5f6577";
constexpr char kWallStroke[] = "#30343f";
constexpr char kPathStroke[] = "#1565c0";
constexpr char kTriangleStroke[] = "#1565c0";
constexpr char kBundleStroke[] = "#7e9bb8";
constexpr char kQColor[] = "#d32f2f";
constexpr char kStartColor[] = "#2e7d32";
constexpr char kGoalColor[] = "#6a1b9a";
constexpr char kBlockedFill[] = "#8a8fa8";
constexpr char kClearFill[] = "#eaf5e4";
constexpr char kLLine[] = "#e65100";

// ---- Numbers and XML -----------------------------------------------------

// `v` with `decimals` digits after the point, trailing zeros dropped; a value
// that is not finite writes as 0.
void AppendNumber(std::string* out, double v, int decimals) {
  if (!std::isfinite(v)) v = 0.0;
  v = std::clamp(v, -1e9, 1e9);
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  std::string_view s(buf, static_cast<size_t>(r.ptr - buf));
  if (decimals > 0) {
    while (s.back() == '0') s.remove_suffix(1);
    if (s.back() == '.') s.remove_suffix(1);
  }
  if (s == "-0") s = "0";
  out->append(s);
}

std::string Number(double v, int decimals) {
  std::string s;
  AppendNumber(&s, v, decimals);
  return s;
}

// `v` with exactly `decimals` digits after the point, for text.
std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof(buf), std::clamp(v, -1e12, 1e12),
                    std::chars_format::fixed, decimals);
  std::string s(buf, static_cast<size_t>(r.ptr - buf));
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

// `v` to `digits` significant digits, for text: "8.365", "6.571e-05".
std::string Significant(double v, int digits) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, digits);
  return std::string(buf, static_cast<size_t>(r.ptr - buf));
}

void AppendEscaped(std::string* out, std::string_view text) {
  for (char c : text) {
    switch (c) {
      case '&':
        out->append("&amp;");
        break;
      case '<':
        out->append("&lt;");
        break;
      case '>':
        out->append("&gt;");
        break;
      case '"':
        out->append("&quot;");
        break;
      case '\'':
        out->append("&apos;");
        break;
      default:
        // Control characters are not allowed in XML 1.0 text.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          out->push_back('?');
        } else {
          out->push_back(c);
        }
    }
  }
}

// SVG path data, absolute commands: "M1 2L3 4H5V6A7 7 0 0 0 8 9Q1 2 3 4Z".
class PathData {
 public:
  explicit PathData(int decimals) : decimals_(decimals) {}

  void MoveTo(Vec p) { Command('M', p); }
  void LineTo(Vec p) { Command('L', p); }
  void HorizontalTo(double x) {
    d_.push_back('H');
    AppendNumber(&d_, x, decimals_);
  }
  void VerticalTo(double y) {
    d_.push_back('V');
    AppendNumber(&d_, y, decimals_);
  }
  void QuadTo(Vec control, Vec p) {
    Command('Q', control);
    d_.push_back(' ');
    Point(p);
  }
  // An arc of a circle of radius r to p; `sweep` as SVG's sweep-flag.
  void ArcTo(double r, bool large, bool sweep, Vec p) {
    d_.push_back('A');
    AppendNumber(&d_, r, decimals_);
    d_.push_back(' ');
    AppendNumber(&d_, r, decimals_);
    d_.append(large ? " 0 1 " : " 0 0 ");
    d_.append(sweep ? "1 " : "0 ");
    Point(p);
  }
  void Close() { d_.push_back('Z'); }

  [[nodiscard]] bool empty() const { return d_.empty(); }
  [[nodiscard]] const std::string& str() const { return d_; }

 private:
  void Command(char c, Vec p) {
    d_.push_back(c);
    Point(p);
  }
  void Point(Vec p) {
    AppendNumber(&d_, p.x, decimals_);
    d_.push_back(' ');
    AppendNumber(&d_, p.y, decimals_);
  }

  int decimals_;
  std::string d_;
};

// One attribute: a name and its value, unescaped.
struct Attr {
  std::string_view name;
  std::string value;
};

class SvgWriter {
 public:
  // <tag a="..."...> with children to follow; close with End(tag).
  void Open(std::string_view tag, const std::vector<Attr>& attrs) {
    Start(tag, attrs);
    out_.append(">\n");
  }
  // <tag a="..."/>
  void Empty(std::string_view tag, const std::vector<Attr>& attrs) {
    Start(tag, attrs);
    out_.append("/>\n");
  }
  // <tag a="...">text</tag>
  void WithText(std::string_view tag, const std::vector<Attr>& attrs,
                std::string_view text) {
    Start(tag, attrs);
    out_.push_back('>');
    AppendEscaped(&out_, text);
    out_.append("</");
    out_.append(tag);
    out_.append(">\n");
  }
  void End(std::string_view tag) {
    out_.append("</");
    out_.append(tag);
    out_.append(">\n");
  }
  void Raw(std::string_view text) { out_.append(text); }

  [[nodiscard]] std::string Take() { return std::move(out_); }

 private:
  void Start(std::string_view tag, const std::vector<Attr>& attrs) {
    out_.push_back('<');
    out_.append(tag);
    for (const Attr& a : attrs) {
      out_.push_back(' ');
      out_.append(a.name);
      out_.append("=\"");
      AppendEscaped(&out_, a.value);
      out_.push_back('"');
    }
  }

  std::string out_;
};

std::string Px(double v) { return Number(v, kFine); }
std::string Translate(Vec p) { return "translate(" + Px(p.x) + "," + Px(p.y) + ")"; }

// Text at (x, y); `anchor` is start, middle or end.
void Text(SvgWriter& svg, Vec p, std::string_view text, std::string_view anchor = "start",
          double size = kFontSize, std::string_view extra_style = "") {
  std::vector<Attr> attrs = {{"x", Px(p.x)},
                             {"y", Px(p.y)},
                             {"font-size", Number(size, 1)},
                             {"text-anchor", std::string(anchor)}};
  if (!extra_style.empty()) attrs.push_back({"style", std::string(extra_style)});
  svg.WithText("text", attrs, text);
}

// A label with a white halo, kept inside `frame` (its width estimated from
// the character count).
void Label(SvgWriter& svg, Vec p, std::string_view text, const Box& frame,
           std::string_view anchor = "start", double size = kFontSize,
           std::string_view extra_style = "") {
  size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80 ? 1 : 0;  // UTF-8.
  const double width = 0.58 * size * static_cast<double>(chars);
  double left = anchor == "start" ? p.x : anchor == "end" ? p.x - width : p.x - width / 2;
  left = std::clamp(left, frame.x + 3, std::max(frame.x + 3, frame.right() - 3 - width));
  p.x = anchor == "start" ? left : anchor == "end" ? left + width : left + width / 2;
  p.y = std::clamp(p.y, frame.y + size, frame.bottom() - 3);
  std::string style = "paint-order:stroke;stroke:#ffffff;stroke-width:3px;";
  style.append(extra_style);
  Text(svg, p, text, anchor, size, style);
}

// ---- The query's frame ---------------------------------------------------

Vec FromProto(const v1::Point2& p) { return {p.x(), p.y()}; }

// S, T, C and the length of d(theta) (cps.proto), from the grid when there is
// one, else from the request.
struct QueryGeometry {
  Vec start;
  Vec goal;
  Vec center;
  double max_control_distance = 1.0;  // |d(theta)| = 2 R*.
  double l_angle = 0.0;               // Angle of L = T - S, radians.

  // The direction of d(theta) in the world, radians.
  [[nodiscard]] double Angle(double theta) const { return l_angle + theta; }
  // Q(theta, rho) = C + rho d(theta).
  [[nodiscard]] Vec Control(double theta, double rho) const {
    const double a = Angle(theta);
    return center + (rho * max_control_distance) * Vec{std::cos(a), std::sin(a)};
  }
};

QueryGeometry MakeGeometry(const v1::PlanPathRequest& request, const v1::CpsGrid* grid) {
  QueryGeometry g;
  const bool from_grid = grid != nullptr && grid->max_control_distance() > 0.0;
  g.start = FromProto(from_grid ? grid->start() : request.start());
  g.goal = FromProto(from_grid ? grid->goal() : request.goal());
  g.center = from_grid ? FromProto(grid->center()) : 0.5 * (g.start + g.goal);
  const Vec l = g.goal - g.start;
  g.l_angle = std::atan2(l.y, l.x);
  if (from_grid) {
    g.max_control_distance = grid->max_control_distance();
  } else {
    double r_star = 0.0;
    for (const v1::Point2& w : request.scene().workspace().points()) {
      r_star = std::max(r_star, Norm(FromProto(w) - g.center));
    }
    g.max_control_distance = r_star > 0.0 ? 2.0 * r_star : std::max(Norm(l), 1.0);
  }
  return g;
}

// The largest 1, 2 or 5 times a power of ten that is at most `target` > 0.
double NiceLength(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= target) return m * p;
  }
  return p;
}

// A scale bar of about a fifth of `frame`'s width at `px_per_unit`, under it.
void ScaleBar(SvgWriter& svg, std::string_view id, const Box& frame, double px_per_unit,
              std::string_view what) {
  const double length = NiceLength(0.2 * frame.w / px_per_unit);
  const double px = length * px_per_unit;
  const Vec a{frame.x + 4, frame.bottom() + 18};
  svg.Open("g", {{"id", std::string(id)}, {"data-length", Number(length, 6)}});
  PathData d(kFine);
  d.MoveTo({a.x, a.y - 5});
  d.VerticalTo(a.y);
  d.HorizontalTo(a.x + px);
  d.VerticalTo(a.y - 5);
  svg.Empty(
      "path",
      {{"d", d.str()}, {"fill", "none"}, {"stroke", kInk}, {"stroke-width", "1.5"}});
  std::string text = Number(length, 6) + " world units";
  if (!what.empty()) text.append(" (").append(what).append(")");
  Text(svg, {a.x + px + 8, a.y}, text, "start", 12);
  svg.End("g");
}

// ---- Markers ---------------------------------------------------------------

void StartMarker(SvgWriter& svg, std::string_view id, Vec p, double r = 5.5) {
  svg.Open("g", {{"id", std::string(id)}, {"transform", Translate(p)}});
  svg.Empty("circle", {{"r", Px(r)},
                       {"fill", kStartColor},
                       {"stroke", "#ffffff"},
                       {"stroke-width", "1.5"}});
  svg.End("g");
}

void GoalMarker(SvgWriter& svg, std::string_view id, Vec p, double half = 5.0) {
  svg.Open("g", {{"id", std::string(id)}, {"transform", Translate(p)}});
  svg.Empty("rect", {{"x", Px(-half)},
                     {"y", Px(-half)},
                     {"width", Px(2 * half)},
                     {"height", Px(2 * half)},
                     {"fill", kGoalColor},
                     {"stroke", "#ffffff"},
                     {"stroke-width", "1.5"}});
  svg.End("g");
}

void QMarker(SvgWriter& svg, std::string_view id, Vec p) {
  svg.Open("g", {{"id", std::string(id)}, {"transform", Translate(p)}});
  svg.Empty("circle",
            {{"r", "6"}, {"fill", "none"}, {"stroke", "#ffffff"}, {"stroke-width", "4"}});
  svg.Empty("circle",
            {{"r", "6"}, {"fill", "none"}, {"stroke", kQColor}, {"stroke-width", "2"}});
  svg.Empty("circle", {{"r", "1.8"}, {"fill", kQColor}});
  svg.End("g");
}

// ---- The CPS at a panel's resolution --------------------------------------

// Blocked rho-ranges of one slice in steps of 1 / `steps` (the complement of
// its clear ranges in [0, 1], rounded to the steps). Equal vectors draw the
// same, so runs of equal slices merge.
using Quantized = std::vector<std::pair<int64_t, int64_t>>;

Quantized Quantize(const v1::CpsSlice& slice, double steps) {
  const auto q = [steps](double rho) {
    return static_cast<int64_t>(std::llround(std::clamp(rho, 0.0, 1.0) * steps));
  };
  std::vector<std::pair<int64_t, int64_t>> clear;
  clear.reserve(static_cast<size_t>(slice.clear_size()));
  for (const v1::Interval& c : slice.clear()) {
    if (!(c.hi() >= c.lo())) continue;  // Also drops NaN.
    clear.emplace_back(q(c.lo()), q(c.hi()));
  }
  std::sort(clear.begin(), clear.end());
  const int64_t top = q(1.0);
  Quantized blocked;
  int64_t pos = 0;
  const auto block = [&blocked](int64_t lo, int64_t hi) {
    if (!blocked.empty() && blocked.back().second >= lo) {
      blocked.back().second = std::max(blocked.back().second, hi);
    } else {
      blocked.emplace_back(lo, hi);
    }
  };
  for (const auto& [lo, hi] : clear) {
    if (lo > pos) block(pos, lo);
    pos = std::max(pos, hi);
  }
  if (pos < top) block(pos, top);
  return blocked;
}

double ClearFraction(const v1::CpsGrid& grid) {
  if (grid.slices_size() == 0) return 0.0;
  double sum = 0.0;
  for (const v1::CpsSlice& s : grid.slices()) {
    for (const v1::Interval& c : s.clear()) {
      sum += std::max(0.0, std::min(c.hi(), 1.0) - std::max(c.lo(), 0.0));
    }
  }
  return sum / grid.slices_size();
}

// ---- Panel a: the workspace ------------------------------------------------

// World -> SVG: (origin.x + scale x, origin.y - scale y).
struct WorldView {
  double scale = 1.0;
  Vec origin;
  [[nodiscard]] Vec operator()(Vec p) const {
    return {origin.x + scale * p.x, origin.y - scale * p.y};
  }
  [[nodiscard]] Vec operator()(const v1::Point2& p) const {
    return (*this)(FromProto(p));
  }
};

WorldView FitView(const std::vector<Vec>& points, const Box& frame) {
  double x0 = points.front().x;
  double x1 = x0;
  double y0 = points.front().y;
  double y1 = y0;
  for (const Vec& p : points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const double span = std::max({x1 - x0, y1 - y0, 1e-9});
  const double pad = 0.04 * span;
  WorldView view;
  view.scale = std::min(frame.w / (x1 - x0 + 2 * pad), frame.h / (y1 - y0 + 2 * pad));
  const Vec mid{(x0 + x1) / 2, (y0 + y1) / 2};
  const Vec c = frame.center();
  view.origin = {c.x - view.scale * mid.x, c.y + view.scale * mid.y};
  return view;
}

// A ring's signed area (positive counter-clockwise), to orient rings alike.
double SignedArea(const v1::Polygon2& ring) {
  double a = 0.0;
  const int n = ring.points_size();
  for (int i = 0; i < n; ++i) {
    const v1::Point2& p = ring.points(i);
    const v1::Point2& q = ring.points((i + 1) % n);
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

void AppendRing(PathData& d, const v1::Polygon2& ring, const WorldView& view,
                bool reverse) {
  const int n = ring.points_size();
  if (n < 2) return;
  for (int i = 0; i < n; ++i) {
    const Vec p = view(ring.points(reverse ? n - 1 - i : i));
    if (i == 0) {
      d.MoveTo(p);
    } else {
      d.LineTo(p);
    }
  }
  d.Close();
}

struct Drawing {
  const v1::PlanPathRequest* request = nullptr;
  const v1::CpsGrid* grid = nullptr;  // May be null.
  const v1::Path* path = nullptr;     // May be null.
  bool chain = false;                 // path is a FOUND_CHAIN path: draw its segments.
  QueryGeometry geometry;
  SvgOptions options;
};

void PanelWorkspace(SvgWriter& svg, const Drawing& dr) {
  const Box& frame = kPanelWorkspace;
  const QueryGeometry& g = dr.geometry;
  const bool has_scene = dr.request->has_scene();
  const v1::Scene& scene = dr.request->scene();

  std::vector<Vec> points = {g.start, g.goal};
  if (has_scene) {
    for (const v1::Point2& p : scene.workspace().points()) points.push_back(FromProto(p));
    for (const v1::Polygon2& o : scene.obstacles()) {
      for (const v1::Point2& p : o.points()) points.push_back(FromProto(p));
    }
    for (const v1::Polyline2& w : scene.walls()) {
      for (const v1::Point2& p : w.points()) points.push_back(FromProto(p));
    }
  } else {
    // The workspace lies within R* = max_control_distance / 2 of C.
    const double r = g.max_control_distance / 2;
    points.push_back(g.center - Vec{r, r});
    points.push_back(g.center + Vec{r, r});
  }
  if (dr.path != nullptr) points.push_back(FromProto(dr.path->control()));
  if (dr.chain) {
    for (const v1::PathSegment& leg : dr.path->segments()) {
      points.push_back(FromProto(leg.control()));
    }
  }
  const WorldView view = FitView(points, frame);

  Text(svg, {frame.x, frame.y - 8}, "a. Workspace", "start", 14, "font-weight:bold");
  svg.Open("g", {{"id", "panel-workspace"},
                 {"data-scale", Number(view.scale, 9)},
                 {"data-origin-x", Number(view.origin.x, 9)},
                 {"data-origin-y", Number(view.origin.y, 9)}});
  svg.Open("clipPath", {{"id", "clip-workspace"}});
  svg.Empty("rect", {{"x", Px(frame.x)},
                     {"y", Px(frame.y)},
                     {"width", Px(frame.w)},
                     {"height", Px(frame.h)}});
  svg.End("clipPath");
  svg.Open("g", {{"clip-path", "url(#clip-workspace)"}});
  svg.Empty("rect", {{"x", Px(frame.x)},
                     {"y", Px(frame.y)},
                     {"width", Px(frame.w)},
                     {"height", Px(frame.h)},
                     {"fill", has_scene ? kOutsideFill : kWorkspaceFill}});
  if (has_scene) {
    PathData ws(kFine);
    AppendRing(ws, scene.workspace(), view, false);
    svg.Empty("path", {{"id", "workspace"},
                       {"d", ws.str()},
                       {"fill", kWorkspaceFill},
                       {"stroke", kWorkspaceStroke},
                       {"stroke-width", "1.5"},
                       {"stroke-linejoin", "round"}});
    // One path for all obstacles: each ring counter-clockwise, so that the
    // nonzero rule fills their union.
    PathData obstacles(kFine);
    for (const v1::Polygon2& o : scene.obstacles()) {
      AppendRing(obstacles, o, view, SignedArea(o) < 0);
    }
    if (!obstacles.empty()) {
      svg.Empty("path", {{"id", "obstacles"},
                         {"d", obstacles.str()},
                         {"fill", kObstacleFill},
                         {"stroke", kWallStroke},
                         {"stroke-width", "0.75"},
                         {"stroke-linejoin", "round"}});
    }
    PathData walls(kFine);
    for (const v1::Polyline2& w : scene.walls()) {
      for (int i = 0; i < w.points_size(); ++i) {
        if (i == 0) {
          walls.MoveTo(view(w.points(i)));
        } else {
          walls.LineTo(view(w.points(i)));
        }
      }
    }
    if (!walls.empty()) {
      svg.Empty("path", {{"id", "walls"},
                         {"d", walls.str()},
                         {"fill", "none"},
                         {"stroke", kWallStroke},
                         {"stroke-width", "1.5"},
                         {"stroke-linecap", "round"},
                         {"stroke-linejoin", "round"}});
    }
  } else {
    Label(svg, {frame.x + 8, frame.y + 20},
          "scene stored on the server (scene_id): not drawn", frame);
  }

  const Vec s = view(g.start);
  const Vec t = view(g.goal);
  if (dr.chain) {
    // A G1 chain: every leg's control triangle (dashed), the legs as one
    // path of quadratic Beziers, each leg's control point and the joints.
    PathData triangles(kFine);
    PathData curve(kFine);
    for (const v1::PathSegment& leg : dr.path->segments()) {
      triangles.MoveTo(view(FromProto(leg.start())));
      triangles.LineTo(view(FromProto(leg.control())));
      triangles.LineTo(view(FromProto(leg.goal())));
      curve.MoveTo(view(FromProto(leg.start())));
      curve.QuadTo(view(FromProto(leg.control())), view(FromProto(leg.goal())));
    }
    svg.Empty("path", {{"id", "control-triangles"},
                       {"d", triangles.str()},
                       {"fill", "none"},
                       {"stroke", kTriangleStroke},
                       {"stroke-width", "0.8"},
                       {"stroke-dasharray", "4 3"}});
    svg.Empty("path", {{"id", "path-curve"},
                       {"d", curve.str()},
                       {"fill", "none"},
                       {"stroke", kPathStroke},
                       {"stroke-width", "2.5"},
                       {"stroke-linecap", "round"},
                       {"stroke-linejoin", "round"}});
    svg.Open("g", {{"id", "chain-controls"}});
    for (const v1::PathSegment& leg : dr.path->segments()) {
      svg.Empty("circle", {{"cx", Px(view(FromProto(leg.control())).x)},
                           {"cy", Px(view(FromProto(leg.control())).y)},
                           {"r", "2.2"},
                           {"fill", kQColor}});
    }
    svg.End("g");
    svg.Open("g", {{"id", "chain-joints"}});
    for (int i = 0; i + 1 < dr.path->segments_size(); ++i) {
      const Vec w = view(FromProto(dr.path->segments(i).goal()));
      svg.Empty("circle", {{"cx", Px(w.x)},
                           {"cy", Px(w.y)},
                           {"r", "3"},
                           {"fill", "#ffffff"},
                           {"stroke", kPathStroke},
                           {"stroke-width", "1.5"}});
    }
    svg.End("g");
  } else if (dr.path != nullptr) {
    const v1::Path& path = *dr.path;
    if (dr.options.bundle) {
      // Paper Fig. 4: the parabolas of one theta, rho from 0.1 to 1. Each is a
      // quadratic Bezier; an affine map keeps its control point, so SVG's Q
      // draws it exactly.
      const int n = std::max(2, dr.options.bundle_curves);
      PathData bundle(kFine);
      for (int i = 0; i < n; ++i) {
        const double rho = 0.1 + 0.9 * i / (n - 1);
        bundle.MoveTo(s);
        bundle.QuadTo(view(g.Control(path.theta(), rho)), t);
      }
      svg.Empty("path", {{"id", "bundle"},
                         {"d", bundle.str()},
                         {"fill", "none"},
                         {"stroke", kBundleStroke},
                         {"stroke-width", "1"},
                         {"stroke-opacity", "0.7"}});
    }
    const Vec q = view(path.control());
    PathData triangle(kFine);
    triangle.MoveTo(s);
    triangle.LineTo(q);
    triangle.LineTo(t);
    svg.Empty("path", {{"id", "control-triangle"},
                       {"d", triangle.str()},
                       {"fill", "none"},
                       {"stroke", kTriangleStroke},
                       {"stroke-width", "1.2"},
                       {"stroke-dasharray", "6 4"}});
    PathData curve(kFine);
    curve.MoveTo(view(path.start()));
    curve.QuadTo(q, view(path.goal()));
    svg.Empty("path", {{"id", "path-curve"},
                       {"d", curve.str()},
                       {"fill", "none"},
                       {"stroke", kPathStroke},
                       {"stroke-width", "3"},
                       {"stroke-linecap", "round"}});
    QMarker(svg, "q-marker-workspace", q);
    Label(svg, q + Vec{9, -9}, "Q", frame, "start", 14, "font-weight:bold");
  }
  StartMarker(svg, "start-marker", s);
  GoalMarker(svg, "goal-marker", t);
  // S and T labels away from each other, along L.
  const Vec st = t - s;
  const double len = std::max(Norm(st), 1e-9);
  const Vec u = (1.0 / len) * st;
  Label(svg, s - 16.0 * u + Vec{0, 5}, "S", frame, "middle", 14, "font-weight:bold");
  Label(svg, t + 16.0 * u + Vec{0, 5}, "T", frame, "middle", 14, "font-weight:bold");
  svg.End("g");  // clip
  svg.Empty("rect", {{"x", Px(frame.x)},
                     {"y", Px(frame.y)},
                     {"width", Px(frame.w)},
                     {"height", Px(frame.h)},
                     {"fill", "none"},
                     {"stroke", kFrameStroke}});
  ScaleBar(svg, "scale-bar-workspace", frame, view.scale, "");
  svg.End("g");
}

// Draws "no CPS" in a panel frame.
void NoCps(SvgWriter& svg, const Box& frame) {
  svg.Empty("rect", {{"x", Px(frame.x)},
                     {"y", Px(frame.y)},
                     {"width", Px(frame.w)},
                     {"height", Px(frame.h)},
                     {"fill", "#fafafa"},
                     {"stroke", kFrameStroke}});
  Text(svg, frame.center(), "no CPS in the response", "middle");
}

// ---- Panel b: the control-point plane --------------------------------------

using Range = std::pair<int64_t, int64_t>;

// A blocked band of the CPS across consecutive columns (slices): ranges[i] is
// its range in column first + i. Consecutive ranges overlap, and each is the
// only range of its column that overlaps the next one, so a band is one
// simple staircase polygon and the outlines of two bands never overlap. A
// panel draws each band as one subpath: no edges inside the blocked area, so
// no anti-aliasing seams however thin the slices.
struct Band {
  int first = 0;
  std::vector<Range> ranges;
  [[nodiscard]] int end() const { return first + static_cast<int>(ranges.size()); }
};

std::vector<Band> TraceBands(const std::vector<const Quantized*>& columns) {
  std::vector<Band> done;
  std::vector<Band> open;  // Alive at the previous column, sorted by range.
  for (size_t c = 0; c < columns.size(); ++c) {
    const Quantized& cur = *columns[c];
    // Overlaps of the open bands' last ranges with this column's ranges, by a
    // sweep (both lists are sorted and disjoint).
    std::vector<int> band_hits(open.size(), 0);
    std::vector<size_t> band_partner(open.size(), 0);
    std::vector<int> range_hits(cur.size(), 0);
    for (size_t i = 0, j = 0; i < open.size() && j < cur.size();) {
      const Range& a = open[i].ranges.back();
      const Range& b = cur[j];
      if (a.first < b.second && b.first < a.second) {
        ++band_hits[i];
        band_partner[i] = j;
        ++range_hits[j];
      }
      if (a.second < b.second) {
        ++i;
      } else {
        ++j;
      }
    }
    std::vector<int> continues(cur.size(), -1);
    for (size_t i = 0; i < open.size(); ++i) {
      if (band_hits[i] == 1 && range_hits[band_partner[i]] == 1) {
        continues[band_partner[i]] = static_cast<int>(i);
      } else {
        done.push_back(std::move(open[i]));
      }
    }
    std::vector<Band> next;
    next.reserve(cur.size());
    for (size_t j = 0; j < cur.size(); ++j) {
      if (continues[j] >= 0) {
        next.push_back(std::move(open[static_cast<size_t>(continues[j])]));
        next.back().ranges.push_back(cur[j]);
      } else {
        next.push_back(Band{static_cast<int>(c), {cur[j]}});
      }
    }
    open = std::move(next);
  }
  for (Band& b : open) done.push_back(std::move(b));
  return done;
}

// The ends of `neighbour`'s ranges strictly inside (lo, hi), ascending. Where
// a band starts or ends, its edge along the column boundary passes through
// them, so that it shares every vertex with the neighbouring bands' edges on
// that boundary and they cancel exactly in the one path.
std::vector<int64_t> Breaks(const Quantized& neighbour, int64_t lo, int64_t hi) {
  std::vector<int64_t> out;
  for (const auto& [a, b] : neighbour) {
    if (a > lo && a < hi) out.push_back(a);
    if (b > lo && b < hi) out.push_back(b);
  }
  return out;
}

void PanelPolar(SvgWriter& svg, const Drawing& dr) {
  const Box& frame = kPanelPolar;
  Text(svg, {frame.x, frame.y - 8}, "b. CPS in the control-point plane around C", "start",
       14, "font-weight:bold");
  if (dr.grid == nullptr) {
    NoCps(svg, frame);
    return;
  }
  const v1::CpsGrid& grid = *dr.grid;
  const QueryGeometry& g = dr.geometry;
  const Vec c = frame.center();
  const double radius = frame.w / 2 - kPolarMargin;
  const double px_per_unit = radius / g.max_control_distance;
  // A point at distance r px from C in world direction `angle`.
  const auto at = [&c](double r, double angle) {
    return Vec{c.x + r * std::cos(angle), c.y - r * std::sin(angle)};
  };

  svg.Open("g", {{"id", "panel-cps-polar"},
                 {"data-center-x", Px(c.x)},
                 {"data-center-y", Px(c.y)},
                 {"data-radius", Px(radius)}});
  svg.Empty("rect", {{"x", Px(frame.x)},
                     {"y", Px(frame.y)},
                     {"width", Px(frame.w)},
                     {"height", Px(frame.h)},
                     {"fill", "#ffffff"},
                     {"stroke", kFrameStroke}});
  svg.Empty("circle", {{"id", "cps-polar-disk"},
                       {"cx", Px(c.x)},
                       {"cy", Px(c.y)},
                       {"r", Px(radius)},
                       {"fill", kClearFill}});

  // Slice k: the wedge of world angles within pi / N of l_angle + theta_k.
  // Boundary b (between slices b - 1 and b) is at l_angle + 2 pi (b - 1/2) / N,
  // computed from b mod N so that the two sides of a boundary share points.
  const int n = grid.slices_size();
  const double steps = radius * kCoarseSteps;
  std::vector<Quantized> states;
  states.reserve(static_cast<size_t>(n));
  for (const v1::CpsSlice& s : grid.slices()) states.push_back(Quantize(s, steps));
  const auto boundary_angle = [&](int b) {
    return g.l_angle + kTwoPi * (static_cast<double>(((b % n) + n) % n) - 0.5) / n;
  };
  // Bands traced from a slice where the number of ranges changes, if any, so
  // that few bands are cut where the trace starts.
  int start = 0;
  for (int k = 1; k < n; ++k) {
    if (states[static_cast<size_t>(k)].size() !=
        states[static_cast<size_t>(k - 1)].size()) {
      start = k;
      break;
    }
  }
  std::vector<const Quantized*> columns;
  columns.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    columns.push_back(&states[static_cast<size_t>((start + i) % n)]);
  }
  const auto state_of = [&](int b) -> const Quantized& {
    return states[static_cast<size_t>(((b % n) + n) % n)];
  };
  const auto r_of = [](int64_t q) { return static_cast<double>(q) / kCoarseSteps; };
  // Vertices to 0.01 px, though radii merge at 0.1 px: at thousands of
  // slices a slice is a fraction of a pixel wide near C.
  PathData blocked(kFine);
  // Along the circle of radius q from boundary b0 to b1 (either way), in
  // pieces of at most a quarter turn so that no arc is ambiguous; a piece
  // whose chord is within 0.05 px of it is the chord. Increasing world angle
  // runs counter-clockwise on the screen (the picture is not mirrored): SVG's
  // sweep-flag 0.
  const auto arc_run = [&](int64_t q, int b0, int b1) {
    if (q == 0 || b0 == b1) return;  // Radius 0: the point C.
    const double r = r_of(q);
    const bool reverse = b1 < b0;
    const double span = kTwoPi * std::abs(b1 - b0) / n;
    const int pieces = std::max(1, static_cast<int>(std::ceil(span / (kPi / 2) - 1e-9)));
    const double a0 = g.l_angle + kTwoPi * (b0 - 0.5) / n;
    for (int i = 1; i <= pieces; ++i) {
      const Vec p = i == pieces ? at(r, boundary_angle(b1))
                                : at(r, a0 + (reverse ? -span : span) * i / pieces);
      if (r * (1 - std::cos(span / pieces / 2)) < 0.05) {
        blocked.LineTo(p);
      } else {
        blocked.ArcTo(r, false, reverse, p);
      }
    }
  };
  // Each band: out along its first boundary, round its outer staircase, in
  // along its last boundary, back round its inner staircase.
  for (const Band& band : TraceBands(columns)) {
    const auto lo = [&band](int i) { return band.ranges[static_cast<size_t>(i)].first; };
    const auto hi = [&band](int i) { return band.ranges[static_cast<size_t>(i)].second; };
    const int m = static_cast<int>(band.ranges.size());
    const int b_first = start + band.first;  // Boundaries, not reduced mod N.
    const int b_end = start + band.end();
    blocked.MoveTo(at(r_of(lo(0)), boundary_angle(b_first)));
    for (int64_t q : Breaks(state_of(b_first - 1), lo(0), hi(0))) {
      blocked.LineTo(at(r_of(q), boundary_angle(b_first)));
    }
    blocked.LineTo(at(r_of(hi(0)), boundary_angle(b_first)));
    for (int i = 0; i < m;) {
      int j = i;
      while (j + 1 < m && hi(j + 1) == hi(i)) ++j;
      arc_run(hi(i), b_first + i, b_first + j + 1);
      if (j + 1 < m) blocked.LineTo(at(r_of(hi(j + 1)), boundary_angle(b_first + j + 1)));
      i = j + 1;
    }
    const std::vector<int64_t> down = Breaks(state_of(b_end), lo(m - 1), hi(m - 1));
    for (auto q = down.rbegin(); q != down.rend(); ++q) {
      blocked.LineTo(at(r_of(*q), boundary_angle(b_end)));
    }
    blocked.LineTo(at(r_of(lo(m - 1)), boundary_angle(b_end)));
    for (int i = m - 1; i >= 0;) {
      int j = i;
      while (j - 1 >= 0 && lo(j - 1) == lo(i)) --j;
      arc_run(lo(i), b_first + i + 1, b_first + j);
      if (j - 1 >= 0) blocked.LineTo(at(r_of(lo(j - 1)), boundary_angle(b_first + j)));
      i = j - 1;
    }
    blocked.Close();
  }
  if (!blocked.empty()) {
    svg.Empty(
        "path",
        {{"id", "cps-polar-blocked"}, {"d", blocked.str()}, {"fill", kBlockedFill}});
  }
  svg.Empty("circle", {{"cx", Px(c.x)},
                       {"cy", Px(c.y)},
                       {"r", Px(radius / 2)},
                       {"fill", "none"},
                       {"stroke", "#ffffff"},
                       {"stroke-opacity", "0.8"},
                       {"stroke-dasharray", "2 3"}});
  svg.Empty("circle", {{"id", "cps-polar-rim"},
                       {"cx", Px(c.x)},
                       {"cy", Px(c.y)},
                       {"r", Px(radius)},
                       {"fill", "none"},
                       {"stroke", kInk},
                       {"stroke-width", "1.2"}});

  // The line through C along L: theta = 0 towards T, pi towards S.
  PathData l_line(kFine);
  l_line.MoveTo(at(radius, g.l_angle + kPi));
  l_line.LineTo(at(radius, g.l_angle));
  svg.Empty("path", {{"id", "cps-polar-l-line"},
                     {"d", l_line.str()},
                     {"stroke", kLLine},
                     {"stroke-width", "1.5"},
                     {"stroke-dasharray", "8 4"}});
  const double half_l = Norm(g.goal - g.start) / 2 * px_per_unit;
  StartMarker(svg, "start-marker-polar", at(half_l, g.l_angle + kPi), 4);
  GoalMarker(svg, "goal-marker-polar", at(half_l, g.l_angle), 3.5);

  // Rim labels at theta = 0, pi/2, pi, 3 pi/2.
  const char* const kRimLabels[] = {"θ = 0", "θ = π/2", "θ = π", "θ = 3π/2"};
  for (int i = 0; i < 4; ++i) {
    const double a = g.Angle(i * kPi / 2);
    const Vec p = at(radius + 10, a);
    const double cx = std::cos(a);
    const std::string_view anchor = cx > 0.3 ? "start" : cx < -0.3 ? "end" : "middle";
    Label(svg, p + Vec{0, 4 - 8 * std::sin(a)}, kRimLabels[i], frame, anchor, 12);
  }
  // The halves are named in the frame's corners, outside the disk: the
  // upper half in the corner nearest the direction of theta = pi/2 (left of
  // S->T), the lower half in the opposite corner.
  const double up = g.Angle(kPi / 2);
  const Vec normal{std::cos(up), -std::sin(up)};  // Screen direction of pi/2.
  int best = 0;
  double best_dot = -2;
  for (int corner = 0; corner < 4; ++corner) {
    const Vec dir{corner % 2 == 0 ? -1.0 : 1.0, corner < 2 ? -1.0 : 1.0};
    const double dot = dir.x * normal.x + dir.y * normal.y;
    if (dot > best_dot + 1e-9) {
      best = corner;
      best_dot = dot;
    }
  }
  const auto corner_label = [&](int corner, std::string_view name,
                                std::string_view range) {
    const bool right = corner % 2 == 1;
    const bool bottom = corner >= 2;
    const double x = right ? frame.right() - 8 : frame.x + 8;
    const double y = bottom ? frame.bottom() - 24 : frame.y + 18;
    const std::string_view anchor = right ? "end" : "start";
    Text(svg, {x, y}, name, anchor, 12, "font-style:italic;font-weight:bold");
    Text(svg, {x, y + 15}, range, anchor, 12, "font-style:italic");
  };
  corner_label(best, "upper half", "θ∈(0,π): left of S→T");
  corner_label(3 - best, "lower half", "θ∈(π,2π): right of S→T");

  if (dr.path != nullptr && !dr.chain) {
    const v1::Path& path = *dr.path;
    PathData ray(kFine);
    ray.MoveTo(c);
    ray.LineTo(at(radius, g.Angle(path.theta())));
    svg.Empty("path", {{"id", "cps-polar-theta-ray"},
                       {"d", ray.str()},
                       {"stroke", kQColor},
                       {"stroke-width", "1"},
                       {"stroke-dasharray", "4 3"}});
    // Q = C + rho d(theta), at radius rho * (rim radius).
    const Vec q = at(path.rho() * radius, g.Angle(path.theta()));
    QMarker(svg, "q-marker-polar", q);
    Label(svg, q + Vec{9, -9}, "Q", frame, "start", 14, "font-weight:bold");
  }
  Label(svg, c + Vec{6, 14}, "C", frame, "start", 12);
  svg.Empty("circle", {{"cx", Px(c.x)}, {"cy", Px(c.y)}, {"r", "2"}, {"fill", kInk}});
  ScaleBar(svg, "scale-bar-polar", frame, px_per_unit, "rim: ρ = 1");
  svg.End("g");
}

// ---- Panel c: the theta-rho chart ------------------------------------------

void PanelChart(SvgWriter& svg, const Drawing& dr) {
  const Box& frame = kPanelChart;
  const int n = dr.grid != nullptr ? dr.grid->slices_size() : 0;
  std::string title = "c. CPS as a θ–ρ chart";
  if (dr.grid != nullptr) title += " (N = " + std::to_string(n) + " slices)";
  Text(svg, {frame.x, frame.y - 26}, title, "start", 14, "font-weight:bold");
  if (dr.grid == nullptr) {
    NoCps(svg, frame);
    return;
  }
  const double x0 = frame.x;
  const double y0 = frame.bottom();
  const auto x_at = [&](double theta) { return x0 + theta / kTwoPi * frame.w; };
  const auto y_at = [&](double rho) { return y0 - rho * frame.h; };

  svg.Open("g", {{"id", "panel-cps-chart"},
                 {"data-x0", Px(x0)},
                 {"data-y0", Px(y0)},
                 {"data-width", Px(frame.w)},
                 {"data-height", Px(frame.h)},
                 {"data-theta-slices", std::to_string(n)}});
  svg.Empty("rect", {{"id", "cps-chart-clear"},
                     {"x", Px(frame.x)},
                     {"y", Px(frame.y)},
                     {"width", Px(frame.w)},
                     {"height", Px(frame.h)},
                     {"fill", kClearFill}});
  // Columns, in slice units: slice k covers [k - 1/2, k + 1/2]; slice 0's left
  // half wraps to [N - 1/2, N]. Blocked ranges are traced into bands across
  // the columns, so equal columns merge.
  const double steps = frame.h * kCoarseSteps;
  std::vector<Quantized> states;
  states.reserve(static_cast<size_t>(n));
  for (const v1::CpsSlice& s : dr.grid->slices()) states.push_back(Quantize(s, steps));
  struct Column {
    int slice;
    double lo;
    double hi;
  };
  std::vector<Column> columns;
  if (n > 0) {
    columns.push_back({0, 0.0, 0.5});
    for (int k = 1; k < n; ++k) columns.push_back({k, k - 0.5, k + 0.5});
    columns.push_back({0, n - 0.5, static_cast<double>(n)});
  }
  std::vector<const Quantized*> column_states;
  for (const Column& c : columns) {
    column_states.push_back(&states[static_cast<size_t>(c.slice)]);
  }
  const auto x_of = [&](double slice_units) { return x0 + slice_units / n * frame.w; };
  const auto y_of = [&](int64_t q) { return y0 - static_cast<double>(q) / kCoarseSteps; };
  const Quantized none;
  const auto state_of = [&](int c) -> const Quantized& {
    return c < 0 || c >= static_cast<int>(columns.size())
               ? none
               : *column_states[static_cast<size_t>(c)];
  };
  PathData blocked(kCoarse);
  // Each band: up its left edge, right along its top, down its right edge,
  // left along its bottom.
  for (const Band& band : TraceBands(column_states)) {
    const auto lo = [&band](int i) { return band.ranges[static_cast<size_t>(i)].first; };
    const auto hi = [&band](int i) { return band.ranges[static_cast<size_t>(i)].second; };
    const auto col = [&](int i) -> const Column& {
      return columns[static_cast<size_t>(band.first + i)];
    };
    const int m = static_cast<int>(band.ranges.size());
    blocked.MoveTo({x_of(col(0).lo), y_of(lo(0))});
    for (int64_t q : Breaks(state_of(band.first - 1), lo(0), hi(0))) {
      blocked.VerticalTo(y_of(q));
    }
    blocked.VerticalTo(y_of(hi(0)));
    for (int i = 0; i < m;) {
      int j = i;
      while (j + 1 < m && hi(j + 1) == hi(i)) ++j;
      blocked.HorizontalTo(x_of(col(j).hi));
      if (j + 1 < m) blocked.VerticalTo(y_of(hi(j + 1)));
      i = j + 1;
    }
    const std::vector<int64_t> down = Breaks(state_of(band.end()), lo(m - 1), hi(m - 1));
    for (auto q = down.rbegin(); q != down.rend(); ++q) blocked.VerticalTo(y_of(*q));
    blocked.VerticalTo(y_of(lo(m - 1)));
    for (int i = m - 1; i >= 0;) {
      int j = i;
      while (j - 1 >= 0 && lo(j - 1) == lo(i)) --j;
      blocked.HorizontalTo(x_of(col(j).lo));
      if (j - 1 >= 0) blocked.VerticalTo(y_of(lo(j - 1)));
      i = j - 1;
    }
    blocked.Close();
  }
  if (!blocked.empty()) {
    svg.Empty(
        "path",
        {{"id", "cps-chart-blocked"}, {"d", blocked.str()}, {"fill", kBlockedFill}});
  }
  svg.Empty("rect", {{"x", Px(frame.x)},
                     {"y", Px(frame.y)},
                     {"width", Px(frame.w)},
                     {"height", Px(frame.h)},
                     {"fill", "none"},
                     {"stroke", kInk}});
  // theta = pi separates the halves.
  PathData half(kFine);
  half.MoveTo({x_at(kPi), frame.y});
  half.VerticalTo(y0);
  svg.Empty("path", {{"d", half.str()},
                     {"stroke", kLLine},
                     {"stroke-width", "1.5"},
                     {"stroke-dasharray", "8 4"}});
  Text(svg, {x_at(kPi / 2), frame.y - 8}, "upper half θ∈(0,π): left of S→T", "middle", 12,
       "font-style:italic");
  Text(svg, {x_at(3 * kPi / 2), frame.y - 8}, "lower half θ∈(π,2π): right of S→T",
       "middle", 12, "font-style:italic");

  // Axes: ticks and labels.
  PathData ticks(kFine);
  const char* const kThetaLabels[] = {"0", "π/2", "π", "3π/2", "2π"};
  for (int i = 0; i <= 4; ++i) {
    const double x = x_at(i * kPi / 2);
    ticks.MoveTo({x, y0});
    ticks.VerticalTo(y0 + 5);
    Text(svg, {x, y0 + 18}, kThetaLabels[i], "middle", 12);
  }
  for (int i = 0; i <= 4; ++i) {
    const double rho = i / 4.0;
    ticks.MoveTo({x0 - 5, y_at(rho)});
    ticks.HorizontalTo(x0);
    Text(svg, {x0 - 8, y_at(rho) + 4}, Fixed(rho, 2), "end", 12);
  }
  svg.Empty("path", {{"d", ticks.str()}, {"stroke", kInk}, {"stroke-width", "1"}});
  Text(svg, {x0 + frame.w / 2, y0 + 36}, "θ, radians (slice k at θ = 2πk/N)", "middle",
       13);
  svg.WithText("text",
               {{"x", "0"},
                {"y", "0"},
                {"font-size", "13"},
                {"text-anchor", "middle"},
                {"transform", "translate(" + Px(x0 - 44) + "," +
                                  Px(frame.y + frame.h / 2) + ") rotate(-90)"}},
               "ρ");

  if (dr.path != nullptr && !dr.chain) {
    const Vec q{x_at(dr.path->theta()), y_at(dr.path->rho())};
    QMarker(svg, "q-marker-chart", q);
    Label(svg, q + Vec{9, -9}, "Q", {frame.x, frame.y - 20, frame.w, frame.h + 20},
          "start", 14, "font-weight:bold");
  }
  svg.End("g");
}

// ---- Header and legend ------------------------------------------------------

void Header(SvgWriter& svg, const Drawing& dr, const v1::PlanPathResponse* response) {
  const std::string title =
      dr.options.title.empty() ? std::string("parapath") : dr.options.title;
  Text(svg, {20, 28}, title, "start", 17, "font-weight:bold");
  std::string status;
  if (response != nullptr) {
    status = v1::PlanStatus_Name(response->status());
    if (dr.chain) {
      const v1::Path& p = *dr.path;
      status += ": " + std::to_string(p.segments_size()) + " parabolas, length " +
                Significant(p.length(), 4) + " (visibility-graph bound " +
                Significant(response->stats().route_lower_bound(), 4) + "), clearance " +
                Significant(p.clearance(), 4) + ", max curvature " +
                Significant(p.max_curvature(), 3);
    } else if (dr.path != nullptr) {
      const v1::Path& p = *dr.path;
      status += ": θ = " + Fixed(p.theta(), 4) + " rad (" +
                Fixed(p.theta() * 180 / kPi, 1) + "°), ρ = " + Fixed(p.rho(), 4) +
                ", length " + Significant(p.length(), 4) + ", clearance " +
                Significant(p.clearance(), 4);
    } else if (response->status() == v1::PLAN_STATUS_NO_PARABOLIC_PATH) {
      status += ": no parabola joins S and T at this θ resolution";
    }
  } else {
    status = "CPS only (parapath cps chooses no path)";
  }
  Text(svg, {20, 50}, status, "start", 14);
  if (dr.grid != nullptr) {
    const QueryGeometry& g = dr.geometry;
    const std::string line =
        "CPS: N = " + std::to_string(dr.grid->slices_size()) + " slices, " +
        Fixed(100 * ClearFraction(*dr.grid), 1) + "% of (θ, ρ) clear; C = (" +
        Fixed(g.center.x, 3) + ", " + Fixed(g.center.y, 3) +
        "), |d(θ)| = 2R* = " + Fixed(g.max_control_distance, 3) +
        (dr.grid->straight_clear() ? "; straight segment ST clear"
                                   : "; straight segment ST blocked");
    Text(svg, {20, 70}, line, "start", 13);
  }
}

void Legend(SvgWriter& svg, const Drawing& dr) {
  using Swatch = std::function<void(Vec)>;  // Draws a 24 x 12 swatch at its centre.
  const auto rect = [&svg](const char* fill, const char* stroke) {
    return [&svg, fill, stroke](Vec p) {
      svg.Empty("rect", {{"x", Px(p.x - 12)},
                         {"y", Px(p.y - 6)},
                         {"width", "24"},
                         {"height", "12"},
                         {"fill", fill},
                         {"stroke", stroke}});
    };
  };
  const auto line = [&svg](const char* stroke, const char* width, const char* dash) {
    return [&svg, stroke, width, dash](Vec p) {
      PathData d(kFine);
      d.MoveTo({p.x - 12, p.y});
      d.HorizontalTo(p.x + 12);
      std::vector<Attr> attrs = {
          {"d", d.str()}, {"stroke", stroke}, {"stroke-width", width}};
      if (dash[0] != '\0') attrs.push_back({"stroke-dasharray", dash});
      svg.Empty("path", attrs);
    };
  };
  std::vector<std::pair<Swatch, std::string>> entries = {
      {rect(kWorkspaceFill, kWorkspaceStroke), "workspace"},
      {rect(kOutsideFill, kOutsideFill), "outside it (blocked)"},
      {rect(kObstacleFill, kWallStroke), "obstacle"},
      {line(kWallStroke, "1.5", ""), "wall"},
      {[&svg](Vec p) { StartMarker(svg, "legend-start", p); }, "start S"},
      {[&svg](Vec p) { GoalMarker(svg, "legend-goal", p); }, "goal T"},
  };
  // The path's entries only when there is a path to draw.
  if (dr.chain) {
    entries.emplace_back(line(kPathStroke, "2.5", ""), "G1 chain of parabolas");
    entries.emplace_back(line(kTriangleStroke, "0.8", "4 3"),
                         "each leg's control triangle");
    entries.emplace_back(
        [&svg](Vec p) {
          svg.Empty("circle",
                    {{"cx", Px(p.x)}, {"cy", Px(p.y)}, {"r", "2.2"}, {"fill", kQColor}});
        },
        "leg control points");
    entries.emplace_back(
        [&svg](Vec p) {
          svg.Empty("circle", {{"cx", Px(p.x)},
                               {"cy", Px(p.y)},
                               {"r", "3"},
                               {"fill", "#ffffff"},
                               {"stroke", kPathStroke},
                               {"stroke-width", "1.5"}});
        },
        "joints (tangent continuous)");
  } else if (dr.path != nullptr) {
    entries.emplace_back(line(kPathStroke, "3", ""), "parabola R(s)");
    entries.emplace_back(line(kTriangleStroke, "1.2", "6 4"), "control triangle S–Q–T");
    entries.emplace_back([&svg](Vec p) { QMarker(svg, "legend-q", p); },
                         "control point Q");
    if (dr.options.bundle) {
      entries.emplace_back(line(kBundleStroke, "1", ""), "bundle of θ, ρ = 0.1…1");
    }
  }
  entries.emplace_back(rect(kBlockedFill, kBlockedFill), "CPS blocked (obstacle images)");
  entries.emplace_back(rect(kClearFill, kFrameStroke), "CPS clear");
  entries.emplace_back(line(kLLine, "1.5", "8 4"), "line through C along L / θ = π");

  svg.Open("g", {{"id", "legend"}});
  constexpr int kPerRow = 4;
  constexpr double kColumnWidth = 240;
  for (size_t i = 0; i < entries.size(); ++i) {
    const double x = 20 + kColumnWidth * static_cast<double>(i % kPerRow);
    const double y = kLegendTop + 22 * static_cast<double>(i / kPerRow);
    entries[i].first({x + 12, y});
    Text(svg, {x + 30, y + 4.5}, entries[i].second, "start", 12);
  }
  svg.End("g");
}

std::string Render(const Drawing& dr, const v1::PlanPathResponse* response) {
  SvgWriter svg;
  svg.Raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  svg.Open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                   {"version", "1.1"},
                   {"width", Px(kCanvasWidth)},
                   {"height", Px(kCanvasHeight)},
                   {"viewBox", "0 0 " + Px(kCanvasWidth) + " " + Px(kCanvasHeight)},
                   {"font-family", "sans-serif"},
                   {"fill", kInk}});
  svg.WithText("title", {},
               dr.options.title.empty() ? std::string("parapath") : dr.options.title);
  svg.WithText("desc", {},
               "Parapath: a parabolic path by Geometry Mapping. a: the workspace; b: the "
               "Control Point Space around C (paper Fig. 6); c: the CPS as a theta-rho "
               "chart.");
  svg.Empty(
      "rect",
      {{"width", Px(kCanvasWidth)}, {"height", Px(kCanvasHeight)}, {"fill", "#ffffff"}});
  Header(svg, dr, response);
  PanelWorkspace(svg, dr);
  PanelPolar(svg, dr);
  PanelChart(svg, dr);
  Legend(svg, dr);
  svg.End("svg");
  return svg.Take();
}

}  // namespace

std::string RenderPlanSvg(const v1::PlanPathRequest& request,
                          const v1::PlanPathResponse& response,
                          const SvgOptions& options) {
  Drawing dr;
  dr.request = &request;
  // A grid without slices (FIRST_FOUND stopped before mapping them) draws as
  // no CPS: it says nothing of any slice.
  dr.grid =
      response.has_cps() && response.cps().slices_size() > 0 ? &response.cps() : nullptr;
  dr.path = response.status() == v1::PLAN_STATUS_FOUND && response.has_path()
                ? &response.path()
                : nullptr;
  if (response.status() == v1::PLAN_STATUS_FOUND_CHAIN && response.has_path() &&
      response.path().segments_size() > 0) {
    dr.path = &response.path();
    dr.chain = true;
  }
  dr.geometry = MakeGeometry(request, dr.grid);
  dr.options = options;
  return Render(dr, &response);
}

std::string RenderCpsSvg(const v1::PlanPathRequest& request, const v1::CpsGrid& grid,
                         const SvgOptions& options) {
  Drawing dr;
  dr.request = &request;
  dr.grid = &grid;
  dr.geometry = MakeGeometry(request, dr.grid);
  dr.options = options;
  return Render(dr, nullptr);
}

}  // namespace parapath::render

// make_corpus: seed corpora for the fuzz targets from PlanPathRequest JSON files
// (examples/*.request.json), written at build time into the build dir (binary
// corpora are not committed).
//
//   make_corpus OUT_DIR REQUEST.json...
//
// writes, for each request NAME.request.json,
//   OUT_DIR/plan_request/NAME.pb        the request in the protobuf wire format
//                                       (and variants: other objectives, a robot
//                                       radius, include_cps with a raster)
//   OUT_DIR/slice_kernel/NAME.<k>.bin   its scene's edges in the query's frame,
//                                       slices 0, 45, 90 and 180 of 360
//   OUT_DIR/bezier_segment/NAME.<i>.bin a curve of the query against edge i
// in the input formats of fuzz_plan_request, fuzz_slice_kernel and
// fuzz_bezier_segment (ByteWriter, fuzz_util.h).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>

#include "absl/status/statusor.h"
#include "core/geometry.h"
#include "core/query_frame.h"
#include "core/scene.h"
#include "parapath/v1/plan.pb.h"
#include "proto/convert.h"
#include "proto/json.h"
#include "tests/fuzz/fuzz_util.h"

namespace parapath::fuzz {
namespace {

namespace fs = std::filesystem;

bool WriteFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

// The largest coordinate magnitude in the scene and the query.
double Extent(const Scene& scene, Point2 start, Point2 goal) {
  double m = std::max(
      {std::abs(start.x), std::abs(start.y), std::abs(goal.x), std::abs(goal.y)});
  const EdgeArrays& e = scene.edges();
  for (size_t v = 0; v < e.num_vertices(); ++v) {
    m = std::max({m, std::abs(e.x[v]), std::abs(e.y[v])});
  }
  return m;
}

bool WriteSeeds(const fs::path& out_dir, const fs::path& json) {
  v1::PlanPathRequest request;
  if (absl::Status s = ReadJsonFile(json.string(), &request); !s.ok()) {
    std::cerr << "make_corpus: " << s << "\n";
    return false;
  }
  std::string name = json.filename().string();
  if (const size_t dot = name.find('.'); dot != std::string::npos) name.resize(dot);

  // fuzz_plan_request: the request and a few variants of its options.
  bool ok =
      WriteFile(out_dir / "plan_request" / (name + ".pb"), request.SerializeAsString());
  const v1::Objective objectives[] = {v1::OBJECTIVE_SAFEST, v1::OBJECTIVE_CPS_CENTER,
                                      v1::OBJECTIVE_WIDEST_RANGE,
                                      v1::OBJECTIVE_FIRST_FOUND};
  for (v1::Objective objective : objectives) {
    v1::PlanPathRequest variant = request;
    variant.mutable_options()->set_objective(objective);
    variant.mutable_options()->set_theta_slices(16);
    ok &= WriteFile(
        out_dir / "plan_request" / (name + "." + v1::Objective_Name(objective) + ".pb"),
        variant.SerializeAsString());
  }
  {
    v1::PlanPathRequest variant = request;
    variant.mutable_options()->set_robot_radius(0.05);
    variant.mutable_options()->set_include_cps(true);
    variant.mutable_options()->set_cps_raster_rho_cells(8);
    variant.mutable_options()->set_path_samples(5);
    variant.mutable_options()->set_theta_slices(12);
    ok &= WriteFile(out_dir / "plan_request" / (name + ".radius.pb"),
                    variant.SerializeAsString());
  }

  absl::StatusOr<PlanQuery> query = InlinePlanQueryFromProto(request);
  if (!query.ok()) {
    // Still a useful request seed (an error path); no geometry seeds.
    std::cerr << "make_corpus: " << json.string() << ": " << query.status()
              << " (request seed only)\n";
    return ok;
  }
  const Scene& scene = *query->scene;
  const QueryFrame frame =
      QueryFrame::Create(query->start, query->goal, scene.workspace());
  const EdgeArrays frame_edges = frame.ToFrame(scene.edges());
  constexpr size_t kMaxSeedEdges = 24;
  const size_t num_edges = std::min(frame_edges.num_edges(), kMaxSeedEdges);

  // fuzz_slice_kernel: k, ForIndex(index, 360), the edges as segments, probes.
  for (uint32_t index : {0u, 45u, 90u, 180u}) {
    ByteWriter w;
    w.Number(frame.k() - 1.0);
    w.U8(8);  // ForIndex with an explicit index.
    w.U32(360 - 4);
    w.U32(index);
    w.U8(static_cast<uint8_t>(num_edges));
    for (size_t i = 0; i < num_edges; ++i) {
      const Segment2 e = frame_edges.edge(i);
      w.U8(0);  // A segment.
      w.Number(e.a.x);
      w.Number(e.a.y);
      w.Number(e.b.x);
      w.Number(e.b.y);
    }
    for (double rho : {0.1, 0.5, 0.9}) w.Unit(rho);
    ok &= WriteFile(
        out_dir / "slice_kernel" / (name + "." + std::to_string(index) + ".bin"),
        w.bytes());
  }

  // fuzz_bezier_segment: the curve through C + 0.3 d(pi / 2) against each edge.
  const double extent = Extent(scene, query->start, query->goal);
  const Point2 control = frame.ControlPoint(0.5 * std::numbers::pi, 0.3);
  const double bound = std::max({extent, std::abs(control.x), std::abs(control.y), 1e-3});
  const int scale_byte =
      std::clamp(static_cast<int>(std::ceil(std::log2(bound))) + 12, 0, 62);
  for (size_t i = 0; i < num_edges; ++i) {
    const Segment2 e = scene.edges().edge(i);
    ByteWriter w;
    w.U8(static_cast<uint8_t>(scale_byte));
    w.U8(0);  // No mode bits.
    for (Point2 p : {query->start, control, query->goal, e.a, e.b}) {
      w.Number(p.x);
      w.Number(p.y);
    }
    ok &=
        WriteFile(out_dir / "bezier_segment" / (name + "." + std::to_string(i) + ".bin"),
                  w.bytes());
  }
  return ok;
}

}  // namespace
}  // namespace parapath::fuzz

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc < 3) {
    std::cerr << "usage: make_corpus OUT_DIR REQUEST.json...\n";
    return 2;
  }
  const fs::path out_dir = argv[1];
  for (const char* sub : {"plan_request", "slice_kernel", "bezier_segment"}) {
    fs::create_directories(out_dir / sub);
  }
  bool ok = true;
  for (int i = 2; i < argc; ++i) ok &= parapath::fuzz::WriteSeeds(out_dir, argv[i]);
  return ok ? 0 : 1;
}

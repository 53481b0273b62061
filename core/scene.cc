#include "core/scene.h"

#include <utility>

namespace parapath {

void EdgeArrays::AppendRing(const std::vector<Point2>& points) {
  const auto base = static_cast<uint32_t>(x.size());
  const auto n = static_cast<uint32_t>(points.size());
  for (uint32_t i = 0; i < n; ++i) {
    x.push_back(points[i].x);
    y.push_back(points[i].y);
    from.push_back(base + i);
    to.push_back(base + (i + 1) % n);
  }
}

void EdgeArrays::AppendChain(const std::vector<Point2>& points) {
  const auto base = static_cast<uint32_t>(x.size());
  const auto n = static_cast<uint32_t>(points.size());
  for (uint32_t i = 0; i < n; ++i) {
    x.push_back(points[i].x);
    y.push_back(points[i].y);
    if (i + 1 < n) {
      from.push_back(base + i);
      to.push_back(base + i + 1);
    }
  }
}

void EdgeArrays::AppendSegment(Point2 a, Point2 b) { AppendChain({a, b}); }

Scene Scene::Build(Polygon2 workspace, std::vector<Polygon2> obstacles,
                   std::vector<Polyline2> walls) {
  Scene scene;
  scene.workspace_ = std::move(workspace);
  scene.obstacles_ = std::move(obstacles);
  scene.walls_ = std::move(walls);
  scene.edges_.AppendRing(scene.workspace_.points);
  for (const Polygon2& o : scene.obstacles_) scene.edges_.AppendRing(o.points);
  for (const Polyline2& w : scene.walls_) scene.edges_.AppendChain(w.points);
  return scene;
}

size_t Scene::ByteSize() const {
  size_t points = workspace_.points.size();
  for (const Polygon2& o : obstacles_) points += o.points.size();
  for (const Polyline2& w : walls_) points += w.points.size();
  return sizeof(Scene) + points * sizeof(Point2) +
         edges_.num_vertices() * 2 * sizeof(double) +
         edges_.num_edges() * 2 * sizeof(uint32_t) +
         (obstacles_.size() + walls_.size()) * sizeof(Polygon2);
}

}  // namespace parapath

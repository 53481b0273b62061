#include "tests/reference/random_scene.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "tests/reference/brute_force_mapper.h"

namespace parapath::reference {

double Rng::Uniform(double lo, double hi) {
  const uint64_t a = gen_();
  const uint64_t b = gen_();
  // 53 random bits.
  const double u = static_cast<double>(((a << 21) ^ b) & ((uint64_t{1} << 53) - 1)) /
                   static_cast<double>(uint64_t{1} << 53);
  return lo + (hi - lo) * u;
}

int Rng::UniformInt(int lo, int hi) {
  const uint32_t span = static_cast<uint32_t>(hi - lo) + 1;
  return lo + static_cast<int>(gen_() % span);
}

std::vector<Point2> RandomStar(Rng& rng, Point2 center, double radius, int n,
                               double inner) {
  std::vector<Point2> ring;
  const double phase = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2.0 * std::numbers::pi * (i + rng.Uniform(0.1, 0.9)) / n;
    const double r = radius * rng.Uniform(inner, 1.0);
    ring.push_back({center.x + r * std::cos(a), center.y + r * std::sin(a)});
  }
  return ring;
}

bool IsFreeEndpoint(const Scene& scene, Point2 p, double margin) {
  if (!PointInRing(scene.workspace().points, p)) return false;
  for (const Polygon2& o : scene.obstacles()) {
    if (PointInRing(o.points, p)) return false;
  }
  for (const Segment2& e : SceneSegments(scene)) {
    if (DistanceToSegment(p, e.a, e.b) <= margin) return false;
  }
  return true;
}

RandomQuery MakeRandomQuery(uint32_t seed) {
  Rng rng(seed * 7919u + 17u);
  for (;;) {
    const Point2 offset{rng.Uniform(-30.0, 30.0), rng.Uniform(-30.0, 30.0)};
    Polygon2 workspace{
        RandomStar(rng, offset, rng.Uniform(7.0, 10.0), rng.UniformInt(5, 12), 0.6)};
    std::vector<Polygon2> obstacles;
    const int num_obstacles = rng.UniformInt(1, 4);
    for (int i = 0; i < num_obstacles; ++i) {
      const double a = rng.Uniform(0.0, 2.0 * std::numbers::pi);
      const double r = rng.Uniform(0.0, 5.0);
      const Point2 c{offset.x + r * std::cos(a), offset.y + r * std::sin(a)};
      obstacles.push_back(Polygon2{
          RandomStar(rng, c, rng.Uniform(0.5, 2.5), rng.UniformInt(5, 12), 0.35)});
    }
    std::vector<Polyline2> walls;
    const int num_walls = rng.UniformInt(0, 3);
    for (int i = 0; i < num_walls; ++i) {
      Polyline2 w;
      const double a = rng.Uniform(0.0, 2.0 * std::numbers::pi);
      const double r = rng.Uniform(0.0, 6.0);
      w.points.push_back({offset.x + r * std::cos(a), offset.y + r * std::sin(a)});
      const int n = rng.UniformInt(2, 4);
      for (int j = 1; j < n; ++j) {
        const double b = rng.Uniform(0.0, 2.0 * std::numbers::pi);
        const double len = rng.Uniform(0.5, 3.0);
        const Point2 q = w.points.back();
        w.points.push_back({q.x + len * std::cos(b), q.y + len * std::sin(b)});
      }
      walls.push_back(std::move(w));
    }
    Scene scene =
        Scene::Build(std::move(workspace), std::move(obstacles), std::move(walls));
    auto draw = [&](Point2* p) {
      for (int attempt = 0; attempt < 2000; ++attempt) {
        *p = {offset.x + rng.Uniform(-10.0, 10.0), offset.y + rng.Uniform(-10.0, 10.0)};
        if (IsFreeEndpoint(scene, *p, kEndpointMargin)) return true;
      }
      return false;
    };
    Point2 start;
    Point2 goal;
    bool ok = draw(&start);
    for (int attempt = 0; ok && attempt < 100; ++attempt) {
      ok = draw(&goal);
      if (ok && std::hypot(goal.x - start.x, goal.y - start.y) >= 1.0) {
        return {std::move(scene), start, goal};
      }
    }
  }
}

RandomQuery TransformQuery(const RandomQuery& q, const std::function<Point2(Point2)>& f) {
  auto map = [&](std::vector<Point2> pts) {
    for (Point2& p : pts) p = f(p);
    return pts;
  };
  Polygon2 workspace{map(q.scene.workspace().points)};
  std::vector<Polygon2> obstacles;
  for (const Polygon2& o : q.scene.obstacles()) obstacles.push_back({map(o.points)});
  std::vector<Polyline2> walls;
  for (const Polyline2& w : q.scene.walls()) walls.push_back({map(w.points)});
  return {Scene::Build(std::move(workspace), std::move(obstacles), std::move(walls)),
          f(q.start), f(q.goal)};
}

}  // namespace parapath::reference

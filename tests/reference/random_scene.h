// Fixed-seed random planning queries for the reference tests.
//
// A query is a random star-shaped workspace polygon (5-12 vertices), one to
// four random star-shaped (so mostly concave) obstacles with 5-12 vertices,
// zero to three random walls (open polylines of 2-4 points), and a start and
// goal strictly inside the workspace, outside every obstacle and more than
// kEndpointMargin from every edge -- checked with the reference's own
// point-in-ring and distance code, not core's. The generator draws from
// std::mt19937 and maps its 32-bit outputs to doubles itself, so a seed gives
// the same scene with any standard library.

#ifndef PARAPATH_TESTS_REFERENCE_RANDOM_SCENE_H_
#define PARAPATH_TESTS_REFERENCE_RANDOM_SCENE_H_

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "core/geometry.h"
#include "core/scene.h"

namespace parapath::reference {

inline constexpr double kEndpointMargin = 0.05;

struct RandomQuery {
  Scene scene;
  Point2 start;
  Point2 goal;
};

// Uniform draws from std::mt19937 that do not depend on the standard library.
class Rng {
 public:
  explicit Rng(uint32_t seed) : gen_(seed) {}
  // In [lo, hi).
  double Uniform(double lo, double hi);
  // In [lo, hi] (inclusive).
  int UniformInt(int lo, int hi);

 private:
  std::mt19937 gen_;
};

// A star-shaped ring around `center`: n vertices at increasing angles, radii in
// [inner * radius, radius].
[[nodiscard]] std::vector<Point2> RandomStar(Rng& rng, Point2 center, double radius,
                                             int n, double inner);

// The query for `seed`; always valid (ValidateScene and ValidateEndpoint pass).
[[nodiscard]] RandomQuery MakeRandomQuery(uint32_t seed);

// The whole query (start, goal and every point of the scene) mapped by f.
[[nodiscard]] RandomQuery TransformQuery(const RandomQuery& q,
                                         const std::function<Point2(Point2)>& f);

// True when p is strictly inside the workspace, outside every obstacle and
// more than `margin` from every edge of the scene.
[[nodiscard]] bool IsFreeEndpoint(const Scene& scene, Point2 p, double margin);

}  // namespace parapath::reference

#endif  // PARAPATH_TESTS_REFERENCE_RANDOM_SCENE_H_

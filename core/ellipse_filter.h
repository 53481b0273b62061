// The edges that meet an ellipse with foci S and T: the points P with
// |PS| + |PT| <= length.
//
// Any curve from S to T of length <= L lies in that ellipse: for a point P of
// the curve, its pieces from S to P and from P to T are at least |PS| and
// |PT| long. So only the edges that meet the ellipse of L can block a curve
// no longer than L (lazy_shortest.h).
//
// DistanceSum(seg) = min over P in seg of |PS| + |PT|, in closed form. The
// function f(P) = |PS| + |PT| is convex, so along the segment's line it is a
// convex function of the line's parameter, and its least value on the line is
//   - where the line crosses ST, when S and T lie strictly on opposite sides
//     of it (value |ST|, the least possible);
//   - otherwise where the line crosses the segment from S to T', T reflected
//     in the line (|PT| = |PT'| on the line, so f >= |ST'| there, with
//     equality on ST'); when S and T both lie on the line, at the end of the
//     segment nearest to ST, or anywhere on their overlap.
// On the segment the least value is at that point when it lies inside, else
// at an end (a convex function of one variable is monotone on each side of
// its minimum): min(f(A), f(B), f(P*)) with P* the line's minimiser clamped
// to the segment, which covers both.
//
// Rounding: DistanceSum's computed value exceeds the exact minimum by at most
// a few ulps of the coordinates' magnitude; EdgesMeetingEllipse keeps an edge
// whose computed DistanceSum exceeds `length` by less than 1e-9 of that
// magnitude, far more than the rounding, so it never drops an edge that meets
// the ellipse (it may keep a few that only come close: an edge kept in doubt
// costs time, never an answer).
//
// Edges with a spatial index (EdgeArrays::has_index, a built scene's) are
// found through it (EdgeIndex::ForEachInEllipse names a superset, DistanceSum
// decides), so the work follows the ellipse rather than the scene; the same
// edges come out, in the same order, as from the scan of edges without one.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_ELLIPSE_FILTER_H_
#define PARAPATH_CORE_ELLIPSE_FILTER_H_

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/scene.h"

namespace parapath {

// min over P in the closed segment of |PS| + |PT| (computed; see above).
[[nodiscard]] double DistanceSum(const Segment2& segment, Point2 s, Point2 t);

// Appends to `out` the index of every edge of `edges` that meets the ellipse
// |PS| + |PT| <= length (and possibly of a few that come within rounding of
// it), in increasing order. A test against the ellipse's box in its own axes
// settles most far edges before DistanceSum.
void EdgesMeetingEllipse(const EdgeArrays& edges, Point2 s, Point2 t, double length,
                         std::vector<uint32_t>* out);

// The same for many lengths with one pair of foci: built once (one pass over
// the edges computing, per edge, a lower bound of DistanceSum from the
// ellipse's box in its own axes: the least length whose box the edge's two
// ends do not both lie beyond on one side), so that each Select scans an
// array of those bounds and computes DistanceSum (kept for later calls) only
// for the edges that pass. Like EdgesMeetingEllipse it never drops an edge
// that meets the ellipse. Not thread-safe (Select fills a cache); `edges` must outlive
// it.
class EllipseEdgeFilter {
 public:
  EllipseEdgeFilter(const EdgeArrays& edges, Point2 s, Point2 t);

  // Edges whose lower bound is at most `length`: at least as many as Select
  // keeps (for a quick look at a level's size).
  [[nodiscard]] size_t CountCandidates(double length) const;
  // Appends, in increasing order, every edge that meets the ellipse (and
  // possibly a few within rounding of it), as EdgesMeetingEllipse.
  void Select(double length, std::vector<uint32_t>* out);

 private:
  const EdgeArrays& edges_;
  Point2 s_;
  Point2 t_;
  std::vector<double> bound_;  // Per edge: a lower bound of DistanceSum, squared.
  std::vector<double> sum_;    // Per edge: DistanceSum once computed, else -1.
};

}  // namespace parapath

#endif  // PARAPATH_CORE_ELLIPSE_FILTER_H_

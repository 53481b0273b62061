// Closed-form verification of a curve against every edge of a scene.
//
// A path is returned only after this check: the curve meets no edge (exact
// Bezier-segment intersection, a quadratic) and its clearance, the least
// distance from the curve to any edge (quadratic_bezier.h: a cubic per segment
// end, a curve end per segment, a tangency linear in s), is computed exactly.
// Edges whose bounding box is farther than the best distance so far from the
// curve's control-triangle box, or from every box of the curve's eight pieces
// (each a quadratic Bezier in its own control triangle), are skipped. The
// boxes are grown by 1e-12 of the coordinates' magnitude, far more than their
// rounding, so a skipped edge is farther than the best so far and the skip
// never changes the result (path_verifier_test compares it with no skipping).
//
// With the scene's spatial index (EdgeArrays::index, edge_index.h) the edges
// are taken nearest first, by the same lower bound, and the search stops once
// every edge left is provably farther than the best distance found: the cost
// follows the edges near the curve, not the scene. The result is the scan's,
// bit for bit (the same distance, nearest edge and collides flag: the least
// distance, the lowest edge index among edges at it); CheckCurveByScan, the
// plain scan, stays as the reference (path_verifier_test and
// tests/reference/edge_index_agreement_test compare them).
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_PATH_VERIFIER_H_
#define PARAPATH_CORE_PATH_VERIFIER_H_

#include <cstddef>
#include <optional>

#include "core/quadratic_bezier.h"
#include "core/scene.h"

namespace parapath {

struct CurveCheck {
  bool collides = false;   // The curve meets an edge (touching counts).
  double clearance = 0.0;  // Least distance to any edge; 0 when it collides.
  size_t nearest_edge = 0;
};

// Uses edges.index when edges.has_index(), else the scan.
[[nodiscard]] CurveCheck CheckCurve(const QuadraticBezier& curve,
                                    const EdgeArrays& edges);
// Every edge in order, skipping by boxes only: the reference for CheckCurve.
[[nodiscard]] CurveCheck CheckCurveByScan(const QuadraticBezier& curve,
                                          const EdgeArrays& edges);

// The clearance required of a returned path: > 0 (with a margin for rounding,
// relative to the scene's scale) and >= robot_radius.
[[nodiscard]] double RequiredClearance(double robot_radius, double scene_scale);

// The planner's verdict on one candidate curve (planner.h step 5), given its
// CheckCurve against the scene's own edges.
enum class CandidateVerdict {
  kAccepted,
  kTooClose,       // It meets an edge, or its clearance is below the required one.
  kOverCurvature,  // Clear enough, but its MaxCurvature() exceeds the bound.
};
[[nodiscard]] CandidateVerdict JudgeCandidate(const QuadraticBezier& curve,
                                              const CurveCheck& check,
                                              double required_clearance,
                                              std::optional<double> max_curvature);

}  // namespace parapath

#endif  // PARAPATH_CORE_PATH_VERIFIER_H_

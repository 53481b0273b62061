// Brute-force references for the heading ray and the curvature bound. They
// share no code with core/heading_kernel, core/curvature_bound,
// core/quadratic_bezier or core/query_frame: only the plain value types
// Point2, Segment2 and Interval come from core/.
//
// Heading ray (heading_kernel.h). The curves are
//   R(s; lambda) = (1 - s)^2 S + 2 s (1 - s) (S + lambda u) + s^2 T.
// For one edge, the edge is sampled densely (4097 uniform points plus points
// 2^-j and 1 - 2^-j from its ends, j = 13..52); at each sample P the one curve
// through P, if any, is found by solving P = R(s; lambda) for (s, lambda)
// (Cramer's rule on P - S = s^2 L + 2 lambda s (1 - s) u); the smallest and
// largest lambda over the samples are refined by golden-section search between
// their neighbours; where the samples leave the strip of curves (s -> 0 or 1)
// the crossing is found by bisection and the range runs off to +-infinity on
// the side of the crossing point. So each edge's blocked lambda-range is
// [min, max] over its points, by sampling, with no closed form.
//
// Curvature. The maximum curvature of the curve with control point Q is found
// by sampling kappa(s) = |R' x R''| / |R'|^3 at 1025 points of [0, 1] and a
// golden-section refinement around the largest sample; the control point of a
// slice is Q = C + rho (2 R* / |L|) Rot(theta) L, written here from
// docs/design.md section 1.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_TESTS_REFERENCE_BRUTE_FORCE_HEADING_H_
#define PARAPATH_TESTS_REFERENCE_BRUTE_FORCE_HEADING_H_

#include "core/geometry.h"
#include "core/interval_set.h"

namespace parapath::reference {

// The lambda-range the closed edge a-b blocks for the heading ray from s
// towards t along (cos heading, sin heading); Interval::Empty() for none.
[[nodiscard]] Interval SampledHeadingBlocked(Point2 s, Point2 t, double heading, Point2 a,
                                             Point2 b);

// True when the curve with control point q, drawn as `pieces` chords, touches
// or crosses the closed segment a-b (exact orientation tests).
[[nodiscard]] bool ChordsTouch(Point2 s, Point2 q, Point2 t, Point2 a, Point2 b,
                               int pieces);

// The maximum curvature of the quadratic Bezier s, q, t over [0, 1], sampled.
[[nodiscard]] double SampledMaxCurvature(Point2 s, Point2 q, Point2 t);

// Q(theta, rho) of docs/design.md section 1 for the workspace radius r_star.
[[nodiscard]] Point2 SliceControlPoint(Point2 s, Point2 t, double r_star, double theta,
                                       double rho);

}  // namespace parapath::reference

#endif  // PARAPATH_TESTS_REFERENCE_BRUTE_FORCE_HEADING_H_

// Removing from the CPS the curves that bend more than a curvature bound (for
// car-like robots with a least turning radius 1 / max_curvature).
//
// In the query's normalised frame (query_frame.h: S = (0, 0), T = (1, 0)) the
// curve of slice theta at rho has, in power form R(s) = S + B s + M s^2
// (quadratic_bezier.h),
//
//   B = (1, 0) + m e,  M = -m e,  e = (cos theta, sin theta),  m = 2 k rho.
//
// R' x R'' = 2 B x M = -2 m sin(theta) is constant, so the curvature is largest
// where the speed |R'| = |B + 2 M s| is least: at the parabola's vertex
// s* = (cos theta + m) / (2 m) when it lies in [0, 1], which is m >= |cos|,
// else at the nearer end. That gives, in frame units (1 / |L|),
//
//   kappa(m) = 2 m / sin^2(theta)                                 m >= |cos|,
//   kappa(m) = 2 m |sin| / (1 - 2 m |cos| + m^2)^(3/2)             m <  |cos|.
//
// Both branches agree at m = |cos| and kappa is nondecreasing in m: the first
// is linear; the second has derivative proportional to 1 + m |cos| - 2 m^2,
// which is >= 1 - m^2 >= 0 for m <= |cos| <= 1. So on every slice the bound
// kappa <= K = max_curvature |L| keeps exactly rho <= rho_cap(theta):
//
//   K >= 2 |cos| / sin^2:  m_cap = K sin^2 / 2                (closed form),
//   otherwise:             m_cap in [0, |cos|) where the second branch = K,
//                          found by bisection on the monotone function to the
//                          last bit (a certified root: the bracket always holds
//                          a sign change, and it ends 1 ulp wide).
//
// theta = 0 and pi (sin = 0) are straight curves; they keep m < 1 (no cusp).
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_CURVATURE_BOUND_H_
#define PARAPATH_CORE_CURVATURE_BOUND_H_

#include "core/cps.h"

namespace parapath {

// The largest rho of the slice whose curve has maximum curvature <= kappa
// (world units: 1 / length), possibly > 1. `k` = 2 R* / |L| and `length` =
// |L| as in query_frame.h.
// REQUIRES: kappa > 0, k > 0, length > 0.
[[nodiscard]] double CurvatureRhoCap(double sin_theta, double cos_theta, double k,
                                     double length, double kappa);

// One slice of `frame`'s CPS with its clear set cut to rho <= CurvatureRhoCap
// (what BoundCurvature does to every slice).
// REQUIRES: kappa > 0.
[[nodiscard]] CpsSlice BoundSliceCurvature(const CpsSlice& slice, const QueryFrame& frame,
                                           double kappa);

// The CPS with each slice's clear set cut to rho <= CurvatureRhoCap.
// REQUIRES: kappa > 0.
[[nodiscard]] Cps BoundCurvature(const Cps& cps, double kappa);

}  // namespace parapath

#endif  // PARAPATH_CORE_CURVATURE_BOUND_H_

// Real roots of quadratics and cubics in closed form, with the cancellation-free
// forms of the quadratic formula and a Newton polish of the cubic's roots.
//
// Pure functions; safe from any thread.

#ifndef PARAPATH_CORE_POLYNOMIAL_H_
#define PARAPATH_CORE_POLYNOMIAL_H_

namespace parapath {

// Real roots of a*x^2 + b*x + c = 0, written to roots[0..n), ascending.
// Degrades to the linear case when a == 0; returns 0 roots when all
// coefficients vanish (every x is a root: the caller handles that case).
// Coefficients are first scaled by a common power of two (exact), so tiny or
// huge ones (down to subnormals) give the same roots as moderate ones.
int SolveQuadratic(double a, double b, double c, double roots[2]);

// Real roots of a*x^3 + b*x^2 + c*x + d = 0, ascending, up to 3 of them.
// When |a| is negligible against the other coefficients the equation is
// treated as the quadratic it nearly is. Each root is polished by Newton steps
// on the original cubic.
int SolveCubic(double a, double b, double c, double d, double roots[3]);

}  // namespace parapath

#endif  // PARAPATH_CORE_POLYNOMIAL_H_

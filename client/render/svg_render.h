// Draws one query's scene, path and Control Point Space as a self-contained
// SVG file (the CLI's `plan --svg` and `cps --svg`), from the parapath.v1
// messages alone: the drawing needs no core/ code, so a response from a
// server draws exactly as an embedded one.
//
// Three panels, a header line and a legend:
//
//   a. "Workspace": the workspace polygon (outside it shaded: blocked), the
//      obstacles (filled), the walls (stroked), start S and goal T; the chosen
//      parabola R(s) = (1-s)^2 S + 2s(1-s) Q + s^2 T, its control triangle
//      S-Q-T (dashed) and Q; optionally the bundle of parabolas of the chosen
//      theta (paper Fig. 4), faint and clipped to the panel. For a
//      FOUND_CHAIN answer: every leg, each leg's control triangle (dashed)
//      and control point, and the joints (the CPS panels then show the full
//      CPS of S-T, without Q). A scale bar in world units sits under the
//      panel.
//   b. "CPS, control-point plane" (paper Fig. 6): the plane of Q around C,
//      same orientation and handedness as panel a. Slice k is the wedge of
//      directions within pi/N of the direction of d(theta_k), i.e. the angle
//      of L = T - S rotated by theta_k; rho maps to the distance
//      rho * max_control_distance from C. Blocked rho (obstacle images) is
//      filled, clear area light; the rim is rho = 1; the dashed line through
//      C along L separates the upper half (theta in (0, pi), left of S->T)
//      from the lower half. Q is marked at C + rho d(theta).
//   c. "CPS, theta-rho chart": the same grid with theta in [0, 2 pi] on x
//      (slice k is the column of width 2 pi / N centred on theta_k; the half
//      column left of 0 wraps to the right end) and rho in [0, 1] on y,
//      upwards. Q is marked at (theta, rho).
//
// Coordinates are SVG pixels with y pointing down, so world y is flipped.
// Numbers are rounded: markers, scene geometry and panel b to 0.01 px, the
// chart to 0.1 px. Both CPS panels round rho to 0.1 px and trace the blocked
// ranges across consecutive slices into bands: one closed staircase outline
// a band, so equal slices merge and nothing is drawn inside the blocked area
// (no anti-aliasing seams however thin the slices), and each colour is one
// <path> of many subpaths. A scene of thousands of edges at thousands of
// slices stays a file a browser opens at once: OMPL's RandomPolygons world
// (1,166 walls, 32 KB of them) draws in 40 to 131 KB at N = 360 to 3,600;
// 3,600 slices that all differ, four blocked ranges each, with 1,200 walls,
// in 350 KB.
//
// The file has no external references (no links, images or scripts; fonts
// by generic family only) and is well-formed XML. Elements a reader or test
// may look up by id:
//
//   g#panel-workspace   data-scale, data-origin-x, data-origin-y: world point
//                       (x, y) is at (origin-x + scale x, origin-y - scale y)
//   g#start-marker, g#goal-marker, g#q-marker-workspace,
//   g#q-marker-polar, g#q-marker-chart   transform="translate(X,Y)": the point
//   path#workspace, path#obstacles, path#walls, path#path-curve,
//   path#control-triangle, path#bundle
//   path#control-triangles, g#chain-controls, g#chain-joints (chains; the
//                       chain's legs are path#path-curve)
//   g#panel-cps-polar   data-center-x, data-center-y (C), data-radius (rho = 1)
//   path#cps-polar-blocked, circle#cps-polar-rim, path#cps-polar-l-line
//   g#panel-cps-chart   data-x0, data-y0 (theta = 0, rho = 0), data-width
//                       (2 pi), data-height (rho = 1), data-theta-slices (N)
//   path#cps-chart-blocked: one closed subpath a band, "M x y" then H and V
//                       only
//   g#legend
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CLIENT_RENDER_SVG_RENDER_H_
#define PARAPATH_CLIENT_RENDER_SVG_RENDER_H_

#include <string>

#include "parapath/v1/cps.pb.h"
#include "parapath/v1/plan.pb.h"

namespace parapath::render {

struct SvgOptions {
  // Shown in the header, e.g. "plan two_boxes.request.json". Escaped.
  std::string title;
  // Draw the bundle of parabolas of the path's theta in panel a (needs a
  // path; ignored without one).
  bool bundle = false;
  // Curves of the bundle, at rho evenly spaced over [0.1, 1]; at least 2.
  int bundle_curves = 12;
};

// The drawing of a `plan` answer. The scene comes from request.scene (a
// request by scene_id draws without it, and says so); the CPS from
// response.cps (without one, panels b and c say that there is none); the path
// from response.path when response.status is FOUND or FOUND_CHAIN.
[[nodiscard]] std::string RenderPlanSvg(const v1::PlanPathRequest& request,
                                        const v1::PlanPathResponse& response,
                                        const SvgOptions& options);

// The drawing of a `cps` answer: the scene, S and T, and the grid; no path.
[[nodiscard]] std::string RenderCpsSvg(const v1::PlanPathRequest& request,
                                       const v1::CpsGrid& grid,
                                       const SvgOptions& options);

}  // namespace parapath::render

#endif  // PARAPATH_CLIENT_RENDER_SVG_RENDER_H_

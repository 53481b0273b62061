// Pictures of a 3D answer, from the parapath.v1 messages alone:
//  - RenderPlane3Svg: the chosen plane's cross-section (the workspace
//    section and the obstacle edges the plane cut), S, T, the path and that
//    plane's (theta, rho) CPS, drawn by the 2D renderer (svg_render.h) in the
//    plane's coordinates;
//  - RenderViewerHtml (viewer3d.h) for the interactive 3D view.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CLIENT_RENDER_SVG_RENDER3_H_
#define PARAPATH_CLIENT_RENDER_SVG_RENDER3_H_

#include <string>

#include "client/render/svg_render.h"
#include "parapath/v1/plan3.pb.h"

namespace parapath::render {

// The plane drawn is the path's (phi_index) when FOUND, else plane 0.
// REQUIRES: response.cps has the planes (options.include_cps).
[[nodiscard]] std::string RenderPlane3Svg(const v1::PlanPath3Request& request,
                                          const v1::PlanPath3Response& response,
                                          const SvgOptions& options);

}  // namespace parapath::render

#endif  // PARAPATH_CLIENT_RENDER_SVG_RENDER3_H_

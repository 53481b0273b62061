// A self-contained HTML page that shows a 3D answer with three.js: the
// meshes and boxes, the workspace box (wireframe), start (green) and goal
// (red), the path (as a polyline of its exact control points' curve), and
// the chosen cutting plane (translucent, clipped to the workspace section).
// Drag to turn the view, wheel to zoom. The three.js source is inlined, so
// the page needs no network.
//
// Pure function; thread-safe.

#ifndef PARAPATH_CLIENT_RENDER_VIEWER3D_H_
#define PARAPATH_CLIENT_RENDER_VIEWER3D_H_

#include <string>

#include "absl/strings/string_view.h"
#include "parapath/v1/plan3.pb.h"

namespace parapath::render {

// `three_js` is the text of three.js's classic build (build/three.min.js,
// which defines the global THREE). The plane is drawn when response.cps has
// the path's plane.
[[nodiscard]] std::string RenderViewerHtml(const v1::PlanPath3Request& request,
                                           const v1::PlanPath3Response& response,
                                           absl::string_view three_js,
                                           absl::string_view title);

}  // namespace parapath::render

#endif  // PARAPATH_CLIENT_RENDER_VIEWER3D_H_

#include "client/render/viewer3d.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"

namespace parapath::render {
namespace {

void AppendPoint(const v1::Point3& p, std::string* out) {
  absl::StrAppend(out, p.x(), ",", p.y(), ",", p.z(), ",");
}

std::string Escape(absl::string_view text) {
  return absl::StrReplaceAll(text, {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}});
}

constexpr char kScript[] = R"JS(
(function () {
  const D = window.PARAPATH_DATA;
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  document.body.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f0);
  const lo = new THREE.Vector3(D.ws[0], D.ws[1], D.ws[2]);
  const hi = new THREE.Vector3(D.ws[3], D.ws[4], D.ws[5]);
  const center = lo.clone().add(hi).multiplyScalar(0.5);
  const size = hi.clone().sub(lo).length();
  const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight,
                                             size / 1000, size * 20);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(1, 0.6, 2);
  scene.add(sun);
  // Obstacles.
  for (const m of D.meshes) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(m.v, 3));
    g.setIndex(m.t);
    g.computeVertexNormals();
    scene.add(new THREE.Mesh(g, new THREE.MeshLambertMaterial(
        {color: 0x8899aa, side: THREE.DoubleSide, transparent: true, opacity: 0.3,
         depthWrite: false})));
  }
  // Workspace box.
  const wsGeom = new THREE.BoxGeometry(hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
  const wsBox = new THREE.LineSegments(new THREE.EdgesGeometry(wsGeom),
                                       new THREE.LineBasicMaterial({color: 0x333333}));
  wsBox.position.copy(center);
  scene.add(wsBox);
  // Start and goal.
  const r = size / 120;
  for (const [p, color] of [[D.start, 0x1a9850], [D.goal, 0xd73027]]) {
    const s = new THREE.Mesh(new THREE.SphereGeometry(r, 24, 16),
                             new THREE.MeshLambertMaterial({color: color}));
    s.position.set(p[0], p[1], p[2]);
    scene.add(s);
  }
  // The path: the quadratic Bezier curve S-Q-T.
  if (D.control) {
    const pts = [];
    for (let i = 0; i <= 200; ++i) {
      const s = i / 200, a = (1 - s) * (1 - s), b = 2 * s * (1 - s), c = s * s;
      pts.push(new THREE.Vector3(a * D.start[0] + b * D.control[0] + c * D.goal[0],
                                 a * D.start[1] + b * D.control[1] + c * D.goal[1],
                                 a * D.start[2] + b * D.control[2] + c * D.goal[2]));
    }
    const tube = new THREE.TubeGeometry(new THREE.CatmullRomCurve3(pts), 200, r / 3, 8);
    scene.add(new THREE.Mesh(tube, new THREE.MeshLambertMaterial({color: 0xe08214})));
  }
  // The cutting plane, as the workspace section polygon.
  if (D.plane) {
    const shape = [];
    const mid = [(D.start[0] + D.goal[0]) / 2, (D.start[1] + D.goal[1]) / 2,
                 (D.start[2] + D.goal[2]) / 2];
    const pos = [];
    const ring = D.plane.section;
    const n = ring.length / 2;
    const at = (k) => [mid[0] + ring[2 * k] * D.plane.u[0] + ring[2 * k + 1] * D.plane.v[0],
                       mid[1] + ring[2 * k] * D.plane.u[1] + ring[2 * k + 1] * D.plane.v[1],
                       mid[2] + ring[2 * k] * D.plane.u[2] + ring[2 * k + 1] * D.plane.v[2]];
    for (let k = 1; k + 1 < n; ++k) pos.push(...at(0), ...at(k), ...at(k + 1));
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    scene.add(new THREE.Mesh(g, new THREE.MeshBasicMaterial(
        {color: 0x4575b4, side: THREE.DoubleSide, transparent: true, opacity: 0.18,
         depthWrite: false})));
    const edge = [];
    for (let k = 0; k < n; ++k) edge.push(new THREE.Vector3(...at(k)));
    edge.push(new THREE.Vector3(...at(0)));
    scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(edge),
                             new THREE.LineBasicMaterial({color: 0x4575b4})));
  }
  // A camera on a sphere around the centre: drag turns, wheel zooms.
  let yaw = -1.1, pitch = 0.85, dist = size * 1.15;
  function place() {
    camera.position.set(center.x + dist * Math.cos(pitch) * Math.cos(yaw),
                        center.y + dist * Math.cos(pitch) * Math.sin(yaw),
                        center.z + dist * Math.sin(pitch));
    camera.lookAt(center);
    renderer.render(scene, camera);
  }
  let drag = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; });
  window.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('pointermove', (e) => {
    if (!drag) return;
    yaw -= (e.clientX - drag[0]) * 0.01;
    pitch = Math.max(-1.5, Math.min(1.5, pitch + (e.clientY - drag[1]) * 0.01));
    drag = [e.clientX, e.clientY];
    place();
  });
  renderer.domElement.addEventListener('wheel', (e) => {
    dist *= Math.exp(e.deltaY * 0.001);
    place();
    e.preventDefault();
  }, {passive: false});
  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    place();
  });
  place();
  document.title = document.title + ' (drawn)';
})();
)JS";

}  // namespace

std::string RenderViewerHtml(const v1::PlanPath3Request& request,
                             const v1::PlanPath3Response& response,
                             absl::string_view three_js, absl::string_view title) {
  std::string data = "window.PARAPATH_DATA = {ws: [";
  const v1::Box3& ws = request.scene().workspace();
  absl::StrAppend(&data, ws.min().x(), ",", ws.min().y(), ",", ws.min().z(), ",",
                  ws.max().x(), ",", ws.max().y(), ",", ws.max().z(), "], meshes: [");
  for (const v1::Mesh3& m : request.scene().meshes()) {
    data += "{v: [";
    for (const v1::Point3& p : m.vertices()) AppendPoint(p, &data);
    data += "], t: [";
    for (uint32_t i : m.triangles()) absl::StrAppend(&data, i, ",");
    data += "]},";
  }
  for (const v1::Box3& b : request.scene().boxes()) {
    // A box as a mesh of its 8 corners and 12 triangles.
    data += "{v: [";
    for (int i = 0; i < 8; ++i) {
      absl::StrAppend(&data, (i & 1) ? b.max().x() : b.min().x(), ",",
                      (i & 2) ? b.max().y() : b.min().y(), ",",
                      (i & 4) ? b.max().z() : b.min().z(), ",");
    }
    data +=
        "], t: "
        "[0,2,6,0,6,4,1,3,7,1,7,5,0,1,5,0,5,4,2,3,7,2,7,6,0,1,3,0,3,2,4,5,7,4,7,6]},";
  }
  data += "], start: [";
  AppendPoint(request.start(), &data);
  data += "], goal: [";
  AppendPoint(request.goal(), &data);
  data += "]";
  if (response.status() == v1::PLAN_STATUS_FOUND) {
    data += ", control: [";
    AppendPoint(response.path().control(), &data);
    data += "]";
    const uint32_t j = response.path().phi_index();
    if (static_cast<int>(j) < response.cps().planes_size()) {
      const v1::CpsPlane& plane = response.cps().planes(static_cast<int>(j));
      const double lx = request.goal().x() - request.start().x();
      const double ly = request.goal().y() - request.start().y();
      const double lz = request.goal().z() - request.start().z();
      const double len = std::sqrt(lx * lx + ly * ly + lz * lz);
      absl::StrAppend(&data, ", plane: {u: [", lx / len, ",", ly / len, ",", lz / len,
                      "], v: [");
      AppendPoint(plane.v_axis(), &data);
      data += "], section: [";
      for (const v1::Point2& q : plane.workspace_section()) {
        absl::StrAppend(&data, q.x(), ",", q.y(), ",");
      }
      data += "]}";
    }
  }
  data += "};\n";
  return absl::StrCat(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>", Escape(title),
      "</title>\n<style>html,body{margin:0;height:100%;overflow:hidden;font:13px "
      "sans-serif}"
      "#label{position:absolute;left:10px;top:8px;background:#fffc;padding:4px 8px}"
      "</style></head><body>\n<div id=\"label\">",
      Escape(title), "<br>green start, red goal, orange path, blue cutting plane</div>\n",
      "<script>\n", three_js, "\n</script>\n<script>\n", data, kScript,
      "</script>\n</body></html>\n");
}

}  // namespace parapath::render

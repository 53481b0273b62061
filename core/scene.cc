#include "core/scene.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <mutex>
#include <unordered_map>
#include <utility>

#include "core/robot_offset.h"

namespace parapath {

void EdgeArrays::AppendRing(const std::vector<Point2>& points) {
  const auto base = static_cast<uint32_t>(x.size());
  const auto n = static_cast<uint32_t>(points.size());
  for (uint32_t i = 0; i < n; ++i) {
    x.push_back(points[i].x);
    y.push_back(points[i].y);
    from.push_back(base + i);
    to.push_back(base + (i + 1) % n);
  }
}

void EdgeArrays::AppendChain(const std::vector<Point2>& points) {
  const auto base = static_cast<uint32_t>(x.size());
  const auto n = static_cast<uint32_t>(points.size());
  for (uint32_t i = 0; i < n; ++i) {
    x.push_back(points[i].x);
    y.push_back(points[i].y);
    if (i + 1 < n) {
      from.push_back(base + i);
      to.push_back(base + i + 1);
    }
  }
}

void EdgeArrays::AppendSegment(Point2 a, Point2 b) { AppendChain({a, b}); }

namespace {

// Interleaves the low 16 bits of x and y (a Morton code).
uint32_t Interleave(uint32_t x, uint32_t y) {
  auto spread = [](uint32_t v) {
    v &= 0xFFFF;
    v = (v | (v << 8)) & 0x00FF00FF;
    v = (v | (v << 4)) & 0x0F0F0F0F;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

// The chains of `c` reordered along a Morton curve of their first vertices,
// so that consecutive edges lie close together and a block of them has a
// small bounding box (the kernel culls whole blocks by it).
EdgeChains SortedSpatially(const EdgeArrays& edges, const EdgeChains& c) {
  struct Chain {
    uint32_t key;
    uint32_t begin;
    uint32_t end;  // one past the last vertex
  };
  std::vector<Chain> chains;
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
  if (edges.num_vertices() > 0) {
    const auto [xa, xb] = std::minmax_element(edges.x.begin(), edges.x.end());
    const auto [ya, yb] = std::minmax_element(edges.y.begin(), edges.y.end());
    x0 = *xa, x1 = *xb, y0 = *ya, y1 = *yb;
  }
  const double sx = x1 > x0 ? 65535.0 / (x1 - x0) : 0.0;
  const double sy = y1 > y0 ? 65535.0 / (y1 - y0) : 0.0;
  for (size_t j = 0; j < c.size();) {
    size_t k = j;
    while (c.link[k] != 0) ++k;
    const uint32_t v = c.vertex[j];
    const auto qx = static_cast<uint32_t>((edges.x[v] - x0) * sx);
    const auto qy = static_cast<uint32_t>((edges.y[v] - y0) * sy);
    chains.push_back(
        {Interleave(qx, qy), static_cast<uint32_t>(j), static_cast<uint32_t>(k + 1)});
    j = k + 1;
  }
  std::stable_sort(chains.begin(), chains.end(),
                   [](const Chain& a, const Chain& b) { return a.key < b.key; });
  EdgeChains out;
  out.vertex.reserve(c.size());
  out.link.reserve(c.size());
  for (const Chain& ch : chains) {
    out.vertex.insert(out.vertex.end(), c.vertex.begin() + ch.begin,
                      c.vertex.begin() + ch.end);
    out.link.insert(out.link.end(), c.link.begin() + ch.begin, c.link.begin() + ch.end);
  }
  return out;
}

}  // namespace

EdgeChains EdgeChains::Build(const EdgeArrays& edges) {
  const size_t nv = edges.num_vertices();
  const size_t ne = edges.num_edges();
  // Weld vertices with bit-identical coordinates (the same bits give the same
  // transform, so welding never changes a result).
  struct Key {
    uint64_t x, y;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return std::hash<uint64_t>()(k.x * 0x9E3779B97F4A7C15ull ^ k.y);
    }
  };
  std::unordered_map<Key, uint32_t, KeyHash> ids;
  ids.reserve(nv);
  std::vector<uint32_t> welded(nv);
  for (size_t v = 0; v < nv; ++v) {
    const Key key{std::bit_cast<uint64_t>(edges.x[v]),
                  std::bit_cast<uint64_t>(edges.y[v])};
    welded[v] = ids.try_emplace(key, static_cast<uint32_t>(ids.size())).first->second;
  }
  // Outgoing edges per welded vertex (CSR), in edge order.
  const size_t nw = ids.size();
  std::vector<uint32_t> start(nw + 1, 0);
  for (size_t i = 0; i < ne; ++i) ++start[welded[edges.from[i]] + 1];
  for (size_t w = 0; w < nw; ++w) start[w + 1] += start[w];
  std::vector<uint32_t> out(ne);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < ne; ++i)
    out[fill[welded[edges.from[i]]]++] = static_cast<uint32_t>(i);
  // Greedy walk: start a chain at the first unused edge and follow unused
  // outgoing edges of its head. `next` skips used edges, so the walk is O(E).
  std::vector<uint8_t> used(ne, 0);
  std::vector<uint32_t> next(start.begin(), start.end() - 1);
  EdgeChains c;
  c.vertex.reserve(ne + ne / 4 + 1);
  c.link.reserve(ne + ne / 4 + 1);
  // In-degrees: a chain should start where more edges leave than arrive
  // (every other start splits a path that could have been one chain).
  std::vector<int64_t> excess(nw, 0);  // out-degree - in-degree
  for (size_t i = 0; i < ne; ++i) {
    ++excess[welded[edges.from[i]]];
    --excess[welded[edges.to[i]]];
  }
  auto walk = [&](size_t e) {
    c.vertex.push_back(edges.from[e]);
    for (;;) {
      used[e] = 1;
      c.link.push_back(1);
      c.vertex.push_back(edges.to[e]);
      const uint32_t head = welded[edges.to[e]];
      uint32_t& k = next[head];
      while (k < start[head + 1] && used[out[k]]) ++k;
      if (k == start[head + 1]) break;
      e = out[k];
    }
    c.link.push_back(0);
  };
  for (size_t first = 0; first < ne; ++first) {
    const uint32_t tail = welded[edges.from[first]];
    if (!used[first] && excess[tail] > 0) {
      --excess[tail];
      walk(first);
    }
  }
  for (size_t first = 0; first < ne; ++first) {
    if (!used[first]) walk(first);
  }
  return SortedSpatially(edges, c);
}

struct Scene::LazyMesh {
  std::once_flag once;
  std::atomic<bool> built{false};
  NavMesh mesh;
};

struct Scene::GrownCache {
  std::mutex mu;
  double radius = 0.0;                      // GUARDED_BY(mu)
  std::shared_ptr<const EdgeArrays> edges;  // GUARDED_BY(mu): null until built.
};

Scene Scene::Build(Polygon2 workspace, std::vector<Polygon2> obstacles,
                   std::vector<Polyline2> walls) {
  Scene scene;
  scene.workspace_ = std::move(workspace);
  scene.obstacles_ = std::move(obstacles);
  scene.walls_ = std::move(walls);
  scene.edges_.AppendRing(scene.workspace_.points);
  std::vector<Box2> boxes;
  boxes.reserve(scene.obstacles_.size());
  scene.obstacle_edge_begin_.reserve(scene.obstacles_.size() + 1);
  for (const Polygon2& o : scene.obstacles_) {
    scene.obstacle_edge_begin_.push_back(static_cast<uint32_t>(scene.edges_.num_edges()));
    scene.edges_.AppendRing(o.points);
    Box2 b;
    for (const Point2& p : o.points) b.Extend(p);
    boxes.push_back(b);
  }
  scene.obstacle_edge_begin_.push_back(static_cast<uint32_t>(scene.edges_.num_edges()));
  for (const Polyline2& w : scene.walls_) scene.edges_.AppendChain(w.points);
  scene.edges_.x.shrink_to_fit();
  scene.edges_.y.shrink_to_fit();
  scene.edges_.from.shrink_to_fit();
  scene.edges_.to.shrink_to_fit();
  scene.edges_.chains = EdgeChains::Build(scene.edges_);
  scene.edges_.chains.vertex.shrink_to_fit();
  scene.edges_.chains.link.shrink_to_fit();
  scene.edges_.index = EdgeIndex::Build(scene.edges_);
  scene.obstacle_boxes_ = PackedRTree::Build(boxes);
  scene.edges_.free_sides = FreeSides(scene);
  scene.mesh_ = std::make_shared<LazyMesh>();
  scene.grown_ = std::make_shared<GrownCache>();
  return scene;
}

const NavMesh& Scene::nav_mesh() const {
  std::call_once(mesh_->once, [this] {
    mesh_->mesh = NavMesh::Build(edges_);
    mesh_->built.store(true, std::memory_order_release);
  });
  return mesh_->mesh;
}

std::shared_ptr<const EdgeArrays> Scene::GrownEdges(double r) const {
  std::lock_guard<std::mutex> lock(grown_->mu);
  if (grown_->edges == nullptr || grown_->radius != r) {
    auto grown = std::make_shared<EdgeArrays>(GrowEdges(edges_, r));
    grown->index = EdgeIndex::Build(*grown);
    grown_->edges = std::move(grown);
    grown_->radius = r;
  }
  return grown_->edges;
}

bool Scene::has_nav_mesh() const {
  return mesh_ != nullptr && mesh_->built.load(std::memory_order_acquire);
}

size_t Scene::ObstacleOfEdge(size_t e) const {
  // The first obstacle whose range ends after e.
  const auto it = std::upper_bound(obstacle_edge_begin_.begin() + 1,
                                   obstacle_edge_begin_.end(), static_cast<uint32_t>(e));
  const size_t i = static_cast<size_t>(it - obstacle_edge_begin_.begin()) - 1;
  if (i >= obstacles_.size() || e < obstacle_edge_begin_[0]) return obstacles_.size();
  return i;
}

size_t EdgeArrays::ByteSize() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(x) + bytes(y) + bytes(from) + bytes(to) + bytes(chains.vertex) +
         bytes(chains.link) + bytes(free_sides) + (index.ByteSize() - sizeof(EdgeIndex));
}

size_t Scene::ByteSize() const {
  size_t points = workspace_.points.capacity();
  for (const Polygon2& o : obstacles_) points += o.points.capacity();
  for (const Polyline2& w : walls_) points += w.points.capacity();
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  size_t grown = 0;
  if (grown_ != nullptr) {
    std::lock_guard<std::mutex> lock(grown_->mu);
    if (grown_->edges != nullptr) grown = sizeof(EdgeArrays) + grown_->edges->ByteSize();
  }
  return sizeof(Scene) + points * sizeof(Point2) + bytes(obstacles_) + bytes(walls_) +
         edges_.ByteSize() + bytes(obstacle_edge_begin_) +
         (obstacle_boxes_.ByteSize() - sizeof(PackedRTree)) +
         (has_nav_mesh() ? mesh_->mesh.ByteSize() : 0) + grown;
}

}  // namespace parapath

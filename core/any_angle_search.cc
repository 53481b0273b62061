#include "core/any_angle_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "core/scene.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Euclidean length (sqrt of the squares: coordinates are validated to at most
// 1e15, so the squares cannot overflow, and it is several times faster than
// hypot).
double Len(Point2 d) { return std::sqrt(d.x * d.x + d.y * d.y); }

// +1 when c lies left of the ray a -> b, -1 right, 0 on its line.
int Orient(Point2 a, Point2 b, Point2 c) {
  const double v = Cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}

// Where the line through c and d crosses the segment a-b (clamped to it).
Point2 Intersect(Point2 a, Point2 b, Point2 c, Point2 d) {
  const Point2 ab = b - a;
  const Point2 cd = d - c;
  const double den = Cross(ab, cd);
  if (den == 0.0) return a;
  const double t = std::clamp(Cross(c - a, cd) / den, 0.0, 1.0);
  return a + t * ab;
}

// The reflection of p across the line through a and b.
Point2 Reflect(Point2 p, Point2 a, Point2 b) {
  const Point2 d = b - a;
  const double len2 = Dot(d, d);
  if (!(len2 > 0.0)) return p;
  const Point2 foot = a + (Dot(p - a, d) / len2) * d;
  return 2.0 * foot - p;
}

// The length of the shortest way from root through the segment [l, r] to
// goal (a lower bound of every path through the interval; exact when the
// goal lies beyond it).
double Heuristic(Point2 root, Point2 goal, Point2 l, Point2 r) {
  if (root == l || root == r) return Len(goal - root);
  const Point2 lr = r - l;
  // The goal on root's side of the line: reflect it.
  const double side_root = Cross(lr, root - l);
  const double side_goal = Cross(lr, goal - l);
  if ((side_root > 0.0) == (side_goal > 0.0) && side_goal != 0.0) {
    goal = Reflect(goal, l, r);
  }
  const Point2 rg = goal - root;
  if (Cross(lr, rg) == 0.0) {
    // All on one line: through the end nearer the root.
    const double dl = Len(l - root);
    const double dr = Len(r - root);
    return dl < dr ? dl + Len(goal - l) : dr + Len(goal - r);
  }
  // Where root -> goal crosses the interval's line, as a fraction of l -> r:
  // root + s rg = l + u lr, crossed with rg.
  const double u = Cross(root - l, rg) / Cross(lr, rg);
  if (u < 0.0) return Len(l - root) + Len(goal - l);
  if (u > 1.0) return Len(r - root) + Len(goal - r);
  return Len(goal - root);
}

struct NodeKey {
  int64_t root;
  int32_t next;
  uint64_t lx, ly, rx, ry;
  bool operator==(const NodeKey&) const = default;
};
uint64_t Mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  return h ^ (h >> 33);
}

// The least g seen for each node key: open addressing, linear probing.
class SeenTable {
 public:
  // Records g for key; false when a g at most g + tolerance was there already.
  bool Offer(const NodeKey& key, double g, double tolerance) {
    if (2 * (size_ + 1) > slots_.size()) Grow();
    size_t i = Hash(key) & (slots_.size() - 1);
    for (;; i = (i + 1) & (slots_.size() - 1)) {
      Slot& s = slots_[i];
      if (!s.used) {
        s = {key, g, true};
        ++size_;
        return true;
      }
      if (s.key == key) {
        if (s.g <= g + tolerance) return false;
        s.g = g;
        return true;
      }
    }
  }

 private:
  struct Slot {
    NodeKey key;
    double g;
    bool used;
  };
  static uint64_t Hash(const NodeKey& k) {
    uint64_t h = Mix(static_cast<uint64_t>(k.root) ^
                     (static_cast<uint64_t>(static_cast<uint32_t>(k.next)) << 32));
    for (uint64_t v : {k.lx, k.ly, k.rx, k.ry}) h = Mix(h ^ v);
    return h;
  }
  void Grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(std::max<size_t>(1024, 2 * old.size()), Slot{{}, 0.0, false});
    size_ = 0;
    for (const Slot& s : old) {
      if (!s.used) continue;
      size_t i = Hash(s.key) & (slots_.size() - 1);
      while (slots_[i].used) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = s;
      ++size_;
    }
  }
  std::vector<Slot> slots_;
  size_t size_ = 0;
};

struct Node {
  int64_t root;          // Mesh vertex, or -1 for the start.
  Point2 left, right;    // The interval, as seen from the root.
  uint32_t left_vertex;  // The side's ends: left_vertex at the left.
  uint32_t right_vertex;
  int32_t next;  // The triangle beyond the interval.
  double g;
  double f;
  int32_t parent;  // Index in the node pool, -1 for none.
};

class Search {
 public:
  Search(const NavMesh& mesh, Point2 s, Point2 t, const AnyAngleOptions& options)
      : mesh_(mesh),
        s_(s),
        t_(t),
        options_(options),
        root_g_(mesh.num_vertices(), kInf) {}

  Point2 RootPoint(int64_t root) const {
    return root < 0 ? s_ : mesh_.vertex(static_cast<uint32_t>(root));
  }

  bool Open(int32_t tri, int side) const {
    if (!mesh_.traversable(tri, side)) return false;
    if (options_.min_side > 0.0) {
      const NavMesh::Triangle& tr = mesh_.triangle(tri);
      const Point2 a = mesh_.vertex(tr.v[side]);
      const Point2 b = mesh_.vertex(tr.v[(side + 1) % 3]);
      if (Len(b - a) < options_.min_side) return false;
    }
    return true;
  }

  // Pushes the node for interval (left, right) on side `side` of triangle
  // `tri`, with the given root and g; `parent` is the node expanded.
  void Push(int32_t tri, int side, Point2 left, Point2 right, int64_t root, double g,
            int32_t parent) {
    if (!Open(tri, side)) return;
    const NavMesh::Triangle& tr = mesh_.triangle(tri);
    const Point2 rp = RootPoint(root);
    // The interval must face the root from the right order (rounding can
    // swap the ends of a tiny one).
    if (Orient(rp, left, right) > 0) return;
    if (root >= 0) {
      double& best = root_g_[static_cast<size_t>(root)];
      if (g > best + Tolerance(g)) return;
      best = std::min(best, g);
    }
    // The same interval, root and triangle again (ties are common on grid
    // maps, where many paths have the same length): its successors would be
    // the same too.
    const NodeKey key{root,
                      tr.neighbour[side],
                      std::bit_cast<uint64_t>(left.x),
                      std::bit_cast<uint64_t>(left.y),
                      std::bit_cast<uint64_t>(right.x),
                      std::bit_cast<uint64_t>(right.y)};
    if (!seen_.Offer(key, g, Tolerance(g))) return;
    Node n;
    n.root = root;
    n.left = left;
    n.right = right;
    // In the neighbour's counter-clockwise order the side runs the other way.
    n.left_vertex = tr.v[(side + 1) % 3];
    n.right_vertex = tr.v[side];
    n.next = tr.neighbour[side];
    n.g = g;
    n.f = g + options_.weight * Heuristic(rp, t_, left, right);
    n.parent = parent;
    pool_.push_back(n);
    open_.push({n.f, -n.g, static_cast<int32_t>(pool_.size() - 1)});
  }

  double Tolerance(double g) const { return 1e-12 * (g + scale_); }

  void Start(const NavMesh::Location& at_s) {
    for (int32_t tri : at_s.triangles) {
      const NavMesh::Triangle& tr = mesh_.triangle(tri);
      for (int side = 0; side < 3; ++side) {
        const Point2 a = mesh_.vertex(tr.v[side]);
        const Point2 b = mesh_.vertex(tr.v[(side + 1) % 3]);
        if (Orient(a, b, s_) == 0) continue;  // S on this side: seen edge-on.
        Push(tri, side, b, a, -1, 0.0, -1);
      }
    }
  }

  // Successors of node `k` in its triangle.
  void Expand(int32_t k) {
    const Node n = pool_[static_cast<size_t>(k)];
    const NavMesh::Triangle& tr = mesh_.triangle(n.next);
    int i = 0;  // tr.v[i] = left_vertex, tr.v[i + 1] = right_vertex.
    while (tr.v[i] != n.left_vertex) ++i;
    const int side_12 = (i + 1) % 3;  // right vertex t1 -> middle t2.
    const int side_23 = (i + 2) % 3;  // middle t2 -> left vertex t3.
    const Point2 t1 = mesh_.vertex(n.right_vertex);
    const Point2 t2 = mesh_.vertex(tr.v[(i + 2) % 3]);
    const Point2 t3 = mesh_.vertex(n.left_vertex);
    const Point2 r = RootPoint(n.root);
    const Point2 l = n.left;
    const Point2 rt = n.right;
    const bool at_t3 = l == t3;
    const bool at_t1 = rt == t1;
    const double g_left = n.g + Len(l - r);
    const double g_right = n.g + Len(rt - r);

    if (r == l || r == rt || Orient(r, rt, l) == 0) {
      // The root sees the interval edge-on: the path can only go on by
      // turning at the nearer end, when that end is a vertex; from there the
      // whole triangle is visible.
      const bool use_left = r == l || (r != rt && Len(l - r) < Len(rt - r));
      if (use_left ? !at_t3 : !at_t1) return;
      const int64_t v = use_left ? n.left_vertex : n.right_vertex;
      const double g = use_left ? g_left : g_right;
      Push(n.next, side_12, t2, t1, v, g, k);
      Push(n.next, side_23, t3, t2, v, g, k);
      return;
    }

    switch (Orient(r, l, t2)) {
      case 1: {
        // t2 left of the left ray: both rays leave through side 1-2.
        const Point2 li = Intersect(t1, t2, r, l);
        const Point2 ri = at_t1 ? t1 : Intersect(t1, t2, r, rt);
        Push(n.next, side_12, li, ri, n.root, n.g, k);
        if (at_t3) {
          Push(n.next, side_12, t2, li, n.left_vertex, g_left, k);
          Push(n.next, side_23, t3, t2, n.left_vertex, g_left, k);
        }
        return;
      }
      case 0: {
        // The left ray runs through t2.
        const Point2 ri = at_t1 ? t1 : Intersect(t1, t2, r, rt);
        Push(n.next, side_12, t2, ri, n.root, n.g, k);
        if (at_t3) Push(n.next, side_23, t3, t2, n.left_vertex, g_left, k);
        return;
      }
      default:
        break;
    }
    // t2 right of the left ray: it leaves through side 2-3.
    const Point2 li = at_t3 ? t3 : Intersect(t2, t3, r, l);
    switch (Orient(r, rt, t2)) {
      case -1: {
        // Both leave through side 2-3.
        const Point2 ri = Intersect(t2, t3, r, rt);
        if (at_t1) {
          Push(n.next, side_12, t2, t1, n.right_vertex, g_right, k);
          Push(n.next, side_23, ri, t2, n.right_vertex, g_right, k);
        }
        Push(n.next, side_23, li, ri, n.root, n.g, k);
        return;
      }
      case 0:
        // The right ray runs through t2.
        if (at_t1) Push(n.next, side_12, t2, t1, n.right_vertex, g_right, k);
        Push(n.next, side_23, li, t2, n.root, n.g, k);
        return;
      default: {
        // The rays straddle t2: both far sides are seen.
        const Point2 ri = at_t1 ? t1 : Intersect(t1, t2, r, rt);
        Push(n.next, side_12, t2, ri, n.root, n.g, k);
        Push(n.next, side_23, li, t2, n.root, n.g, k);
        return;
      }
    }
  }

  absl::StatusOr<std::optional<AnyAnglePath>> Run(const NavMesh::Location& at_s,
                                                  const NavMesh::Location& at_t,
                                                  const StopToken& stop) {
    scale_ = std::max({std::abs(s_.x), std::abs(s_.y), std::abs(t_.x), std::abs(t_.y)});
    std::vector<int32_t> goal_triangles = at_t.triangles;
    std::sort(goal_triangles.begin(), goal_triangles.end());
    auto holds_goal = [&](int32_t tri) {
      return std::binary_search(goal_triangles.begin(), goal_triangles.end(), tri);
    };
    for (int32_t tri : at_s.triangles) {
      if (holds_goal(tri)) {
        // One convex triangle holds both: the straight segment.
        AnyAnglePath p;
        p.points = {s_, t_};
        p.vertex = {-1, -1};
        p.length = Len(t_ - s_);
        return p;
      }
    }
    Start(at_s);
    uint64_t popped = 0;
    while (!open_.empty()) {
      const int32_t k = open_.top().index;
      open_.pop();
      if ((++popped & 1023) == 0) {
        RETURN_IF_ERROR(stop.Check());
      }
      if (options_.max_nodes > 0 && popped > options_.max_nodes) {
        least_open_f_ = pool_[static_cast<size_t>(k)].f;  // The least f: just popped.
        return absl::ResourceExhaustedError("any-angle search: node budget reached");
      }
      const Node& n = pool_[static_cast<size_t>(k)];
      if (n.root >= 0 && n.g > root_g_[static_cast<size_t>(n.root)] + Tolerance(n.g)) {
        continue;  // A cheaper way to its root was found since.
      }
      if (holds_goal(n.next)) return Finish(k, popped);
      Expand(k);
    }
    return std::optional<AnyAnglePath>();
  }

  AnyAnglePath Finish(int32_t k, uint64_t popped) const {
    const Node& n = pool_[static_cast<size_t>(k)];
    const Point2 r = RootPoint(n.root);
    AnyAnglePath path;
    path.nodes_expanded = popped;
    path.exact = options_.weight == 1.0;
    // The goal outside the interval's view: the path turns at its end.
    std::vector<std::pair<Point2, int64_t>> tail{{t_, -1}};
    double length = n.g;
    if (!(r == n.left) && !(r == n.right) && Orient(r, n.left, t_) > 0) {
      const bool vertex = n.left == mesh_.vertex(n.left_vertex);
      tail.push_back({n.left, vertex ? static_cast<int64_t>(n.left_vertex) : -1});
      length += Len(n.left - r) + Len(t_ - n.left);
    } else if (!(r == n.left) && !(r == n.right) && Orient(r, n.right, t_) < 0) {
      const bool vertex = n.right == mesh_.vertex(n.right_vertex);
      tail.push_back({n.right, vertex ? static_cast<int64_t>(n.right_vertex) : -1});
      length += Len(n.right - r) + Len(t_ - n.right);
    } else {
      length += Len(t_ - r);
    }
    // The roots back to the start.
    int64_t last = -2;
    for (int32_t j = k; j >= 0; j = pool_[static_cast<size_t>(j)].parent) {
      const int64_t root = pool_[static_cast<size_t>(j)].root;
      if (root != last) tail.push_back({RootPoint(root), root});
      last = root;
    }
    std::reverse(tail.begin(), tail.end());
    for (const auto& [p, v] : tail) {
      if (!path.points.empty() && path.points.back() == p) continue;
      path.points.push_back(p);
      path.vertex.push_back(v);
    }
    path.length = length;
    path.lower_bound = path.exact ? length : 0.0;
    return path;
  }

  // After RESOURCE_EXHAUSTED: the least f on the open list when it stopped.
  [[nodiscard]] double least_open_f() const { return least_open_f_; }

 private:
  const NavMesh& mesh_;
  Point2 s_;
  Point2 t_;
  AnyAngleOptions options_;
  double scale_ = 0.0;
  double least_open_f_ = 0.0;
  std::vector<double> root_g_;
  SeenTable seen_;
  std::vector<Node> pool_;
  // Least f first; among equal f, the deepest (largest g) first, which heads
  // for the goal when many nodes share the answer's f (nearly straight paths
  // on grid maps).
  struct Item {
    double f;
    double minus_g;
    int32_t index;
    bool operator>(const Item& o) const {
      return f > o.f || (f == o.f && minus_g > o.minus_g);
    }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open_;
};

}  // namespace

absl::StatusOr<std::optional<AnyAnglePath>> ShortestMeshPath(
    const NavMesh& mesh, const EdgeArrays& edges, Point2 s, Point2 t,
    const AnyAngleOptions& options, const StopToken& stop) {
  if (mesh.num_triangles() == 0) return std::optional<AnyAnglePath>();
  const NavMesh::Location at_s = mesh.Locate(s, edges);
  const NavMesh::Location at_t = mesh.Locate(t, edges);
  if (at_s.triangles.empty() || at_t.triangles.empty()) {
    return std::optional<AnyAnglePath>();
  }
  Search search(mesh, s, t, options);
  return search.Run(at_s, at_t, stop);
}

absl::StatusOr<std::optional<AnyAnglePath>> ShortestOrBoundedPath(
    const NavMesh& mesh, const EdgeArrays& edges, Point2 s, Point2 t,
    const AnyAngleOptions& options, uint64_t exact_nodes, double weight,
    const StopToken& stop) {
  if (mesh.num_triangles() == 0) return std::optional<AnyAnglePath>();
  const NavMesh::Location at_s = mesh.Locate(s, edges);
  const NavMesh::Location at_t = mesh.Locate(t, edges);
  if (at_s.triangles.empty() || at_t.triangles.empty()) {
    return std::optional<AnyAnglePath>();
  }
  AnyAngleOptions exact = options;
  exact.weight = 1.0;
  exact.max_nodes = exact_nodes;
  Search first(mesh, s, t, exact);
  absl::StatusOr<std::optional<AnyAnglePath>> path = first.Run(at_s, at_t, stop);
  if (!absl::IsResourceExhausted(path.status())) return path;
  AnyAngleOptions weighted = options;
  weighted.weight = weight;
  weighted.max_nodes = 0;
  Search second(mesh, s, t, weighted);
  path = second.Run(at_s, at_t, stop);
  if (path.ok() && path->has_value()) {
    (*path)->lower_bound = std::min(first.least_open_f(), (*path)->length);
    (*path)->nodes_expanded += exact_nodes;
  }
  return path;
}

}  // namespace parapath

#include "core/slice_kernel.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string_view>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace parapath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Smallest rho whose degenerate curve reaches tau beyond the far end of ST
// (tau > 0 in units of |L|): (m + 1)^2 / (4 m) = 1 + tau with m = 2 k rho.
double DegenerateReachRho(double tau, double k) {
  const double m = 1.0 + 2.0 * tau + 2.0 * std::sqrt(tau * (1.0 + tau));
  return m / (2.0 * k);
}

// theta = 0 or pi: curves lie on the x'-axis.
Interval DegenerateEdgeInterval(Point2 a, Point2 b, const SliceParams& p) {
  // Where the edge meets the line y' = 0, as a range of x'.
  double sig_lo;
  double sig_hi;
  if (a.y == 0.0 && b.y == 0.0) {
    sig_lo = std::min(a.x, b.x);
    sig_hi = std::max(a.x, b.x);
  } else if ((a.y > 0.0 && b.y > 0.0) || (a.y < 0.0 && b.y < 0.0)) {
    return Interval::Empty();
  } else {
    const double t = a.y / (a.y - b.y);
    sig_lo = sig_hi = a.x + t * (b.x - a.x);
  }
  if (p.kind == SliceKind::kTowardGoal) {
    // Curves cover [0, sigma_max], sigma_max >= 1.
    if (sig_hi < 0.0) return Interval::Empty();
    if (sig_lo <= 1.0) return {-kInf, kInf};
    return {DegenerateReachRho(sig_lo - 1.0, p.k), kInf};
  }
  // kTowardStart: curves cover [sigma_min, 1], sigma_min <= 0.
  if (sig_lo > 1.0) return Interval::Empty();
  if (sig_hi >= 0.0) return {-kInf, kInf};
  return {DegenerateReachRho(-sig_hi, p.k), kInf};
}

// One end of an edge in slice coordinates: frame (x', y'), oblique s, and
// f = y' / (s (1 - s)) (read only when 0 < s < 1).
struct EdgeEnd {
  double x, y, s, f;
};

// The kernel proper. Returns the blocked range of f; rho = g f.
Interval EdgeBlockedF(const EdgeEnd& e0, const EdgeEnd& e1, const SliceParams& p) {
  const double s0 = e0.s;
  const double s1 = e1.s;
  if ((s0 <= 0.0 && s1 <= 0.0) || (s0 >= 1.0 && s1 >= 1.0)) return Interval::Empty();
  double lo = kInf;
  double hi = -kInf;
  auto take = [&](double f) {
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  };
  // Ends inside the strip: vertex contact (eqs. 7-8).
  if (s0 > 0.0 && s0 < 1.0) take(e0.f);
  if (s1 > 0.0 && s1 < 1.0) take(e1.f);
  const double ds = s1 - s0;
  if (ds == 0.0) return {lo, hi};  // Parallel to d: f is linear in y' on the edge.
  const double dx = e1.x - e0.x;
  const double dy = e1.y - e0.y;
  const bool inside = s0 > 0.0 && s0 < 1.0 && s1 > 0.0 && s1 < 1.0;
  if (inside) {
    // The common case. f' has at most one root in (0, 1), so the piece holds
    // the stationary point exactly when ds * f' changes sign between its ends:
    // ds * f'(s) ~ dy s(1 - s) - ds y (1 - 2 s), with no division.
    const double d0 = dy * s0 * (1.0 - s0) - ds * e0.y * (1.0 - 2.0 * s0);
    const double d1 = dy * s1 * (1.0 - s1) - ds * e1.y * (1.0 - 2.0 * s1);
    if (!(d0 * d1 < 0.0)) return {lo, hi};
  }
  // y' where the edge's line meets the strip's sides s = 0 (the line through S
  // along d) and s = 1 (through T): alpha = lambda sin(theta), with lambda the
  // distance along d from S (or T) to the crossing. Computed from the ends'
  // coordinates directly, this stays accurate when |cot theta| is huge, where
  // extrapolating y' along s from far-away ends would cancel.
  const double den = p.cos * dy - p.sin * dx;
  const double alpha = p.sin * (e0.x * dy - e0.y * dx) / den;
  const double gamma = p.sin * ((e0.x - 1.0) * dy - e0.y * dx) / den;
  if (!inside) {
    // A piece reaching the strip's sides runs off to +-infinity there.
    auto run_off = [&](double y_side) {
      if (y_side > 0.0) {
        hi = kInf;
      } else if (y_side < 0.0) {
        lo = -kInf;
      } else {
        lo = -kInf;  // Through S or T itself: block everything (conservative).
        hi = kInf;
      }
    };
    if ((s0 <= 0.0) != (s1 <= 0.0)) run_off(alpha);
    if ((s0 >= 1.0) != (s1 >= 1.0)) run_off(gamma);
  }
  // Tangency contact (eqs. 10-13): one stationary point when alpha gamma > 0,
  // at s* = |alpha| / (|alpha| + sqrt(alpha gamma)), with
  // f(s*) = sign(alpha) (sqrt|alpha| + sqrt|gamma|)^2 (eq. 12's larger root).
  if (alpha * gamma > 0.0) {
    const double abs_alpha = std::abs(alpha);
    const double root = std::sqrt(alpha * gamma);
    const double s_star = abs_alpha / (abs_alpha + root);
    if (s_star > std::min(s0, s1) && s_star < std::max(s0, s1)) {
      const double sum = std::sqrt(abs_alpha) + std::sqrt(std::abs(gamma));
      take(std::copysign(sum * sum, alpha));
    }
  }
  return {lo, hi};
}

double VertexF(double s, double y) { return y / (s * (1.0 - s)); }

Interval FToRho(Interval f, double g) {
  if (f.is_empty()) return f;
  const double a = g * f.lo;
  const double b = g * f.hi;
  return a <= b ? Interval{a, b} : Interval{b, a};
}

}  // namespace

SliceParams SliceParams::ForIndex(uint32_t index, uint32_t n, double k) {
  if (index == 0) return ForTheta(0.0, k);
  if (2 * static_cast<uint64_t>(index) == n) return ForTheta(std::numbers::pi, k);
  return ForTheta(2.0 * std::numbers::pi * index / n, k);
}

SliceParams SliceParams::ForTheta(double theta, double k) {
  if (theta == 0.0 || theta == std::numbers::pi) return FromTrig(theta, 0.0, 0.0, k);
  return FromTrig(theta, std::sin(theta), std::cos(theta), k);
}

SliceParams SliceParams::FromTrig(double theta, double sin, double cos, double k) {
  SliceParams p;
  p.theta = theta;
  p.k = k;
  if (theta == 0.0) {
    p.kind = SliceKind::kTowardGoal;
  } else if (theta == std::numbers::pi) {
    p.kind = SliceKind::kTowardStart;
  } else {
    p.sin = sin;
    p.cos = cos;
    if (std::abs(p.sin) < 1e-150) {
      // Within 1e-150 of 0 or pi the exact degenerate answer is the answer
      // to far below rounding, and 1 / sin would overflow.
      p.kind = p.cos > 0.0 ? SliceKind::kTowardGoal : SliceKind::kTowardStart;
    } else {
      p.cot = p.cos / p.sin;
      p.g = 1.0 / (2.0 * k * p.sin);
    }
  }
  return p;
}

Interval EdgeBlockedInterval(Point2 a, Point2 b, const SliceParams& p) {
  if (p.kind != SliceKind::kRegular) return DegenerateEdgeInterval(a, b, p);
  const double s0 = a.x - a.y * p.cot;
  const double s1 = b.x - b.y * p.cot;
  return FToRho(
      EdgeBlockedF({a.x, a.y, s0, VertexF(s0, a.y)}, {b.x, b.y, s1, VertexF(s1, b.y)}, p),
      p.g);
}

SliceEdges SliceEdges::Build(const EdgeArrays& frame_edges) {
  if (!frame_edges.chains.vertex.empty() || frame_edges.num_edges() == 0) {
    return Build(frame_edges, frame_edges.chains);
  }
  return Build(frame_edges, EdgeChains::Build(frame_edges));
}

namespace {

// SliceEdges::Build's one implementation: `vertex(v)` is vertex v's
// coordinates in the query's frame.
template <typename VertexFn>
SliceEdges BuildSliceEdges(const EdgeChains& chains, VertexFn vertex) {
  constexpr size_t kPad = SliceEdges::kPad;
  constexpr size_t kBlock = SliceEdges::kBlock;
  // Split the chains: a lone edge (a linked position between two unlinked
  // ones) goes to the segment section; its end is the next position, which
  // is not linked and so starts no lone edge itself.
  const size_t n = chains.size();
  std::vector<uint32_t> lone;  // stream positions of lone edges
  size_t chain_slots = 0;
  for (size_t j = 0; j < n; ++j) {
    if (chains.link[j] != 0 && (j == 0 || chains.link[j - 1] == 0) &&
        (j + 1 >= n || chains.link[j + 1] == 0)) {
      lone.push_back(static_cast<uint32_t>(j));
      ++j;  // Its end.
      continue;
    }
    ++chain_slots;
  }
  auto round_up = [](size_t v) { return (v + kPad - 1) / kPad * kPad; };
  SliceEdges out;
  out.chain_pairs = round_up(chain_slots);
  out.seg_begin = out.chain_pairs + kPad;
  out.seg_pairs = round_up(lone.size());
  const size_t slots = out.seg_begin + 2 * out.seg_pairs + kPad;
  out.x.assign(slots, 2.0);
  out.y.assign(slots, 0.0);
  out.link.assign(slots, 0);
  size_t c = 0;
  for (size_t j = 0, next_lone = 0; j < n; ++j) {
    if (next_lone < lone.size() && lone[next_lone] == j) {
      ++next_lone;
      ++j;  // The lone edge and its end go to the segment section below.
      continue;
    }
    const Point2 p = vertex(chains.vertex[j]);
    out.x[c] = p.x;
    out.y[c] = p.y;
    if (chains.link[j] != 0) {
      out.link[c] = ~uint64_t{0};
      ++out.num_edges;
    }
    ++c;
  }
  for (size_t i = 0; i < lone.size(); ++i) {
    const size_t a = out.seg_begin + i;
    const size_t b = a + out.seg_pairs;
    const Point2 pa = vertex(chains.vertex[lone[i]]);
    const Point2 pb = vertex(chains.vertex[lone[i] + 1]);
    out.x[a] = pa.x;
    out.y[a] = pa.y;
    out.x[b] = pb.x;
    out.y[b] = pb.y;
    out.link[a] = ~uint64_t{0};
    ++out.num_edges;
  }
  // Per block of pairs: the box of its edges' ends (the pair starting at slot
  // j ends at slot j + far; far is 1 in the chains, seg_pairs in the segments).
  out.boxes.reserve(4 * (out.chain_pairs + out.seg_pairs) / kBlock + 8);
  auto add_boxes = [&](size_t begin, size_t end, size_t far) {
    for (size_t b = begin; b < end; b += kBlock) {
      double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
      for (size_t j = b; j < std::min(end, b + kBlock); ++j) {
        if (out.link[j] == 0) continue;
        x0 = std::min({x0, out.x[j], out.x[j + far]});
        x1 = std::max({x1, out.x[j], out.x[j + far]});
        y0 = std::min({y0, out.y[j], out.y[j + far]});
        y1 = std::max({y1, out.y[j], out.y[j + far]});
      }
      out.boxes.insert(out.boxes.end(), {x0, x1, y0, y1});
    }
  };
  add_boxes(0, out.chain_pairs, 1);
  add_boxes(out.seg_begin, out.seg_begin + out.seg_pairs, out.seg_pairs);
  return out;
}

}  // namespace

SliceEdges SliceEdges::Build(const EdgeArrays& frame_edges, const EdgeChains& chains) {
  return BuildSliceEdges(chains, [&](uint32_t v) {
    return Point2{frame_edges.x[v], frame_edges.y[v]};
  });
}

SliceEdges SliceEdges::Build(const EdgeArrays& world_edges, const EdgeChains& chains,
                             const QueryFrame& frame) {
  return BuildSliceEdges(chains, [&](uint32_t v) {
    return frame.ToFrame(Point2{world_edges.x[v], world_edges.y[v]});
  });
}

bool SliceEdges::StraightClear() const {
  // Every edge once: the chains' pairs (j, j + 1), then the segments' pairs
  // (j, j + seg_pairs). ST is (0, 0)-(1, 0): an edge with both ends strictly on
  // one side of the x axis cannot meet it (Orientation against ST is the sign
  // of y' exactly), so only the others take the exact test.
  auto clear = [&](size_t begin, size_t end, size_t far) {
    for (size_t j = begin; j < end; ++j) {
      if (link[j] == 0) continue;
      const double ya = y[j];
      const double yb = y[j + far];
      if ((ya > 0.0 && yb > 0.0) || (ya < 0.0 && yb < 0.0)) continue;
      if (SegmentsIntersect({{0.0, 0.0}, {1.0, 0.0}}, {{x[j], ya}, {x[j + far], yb}})) {
        return false;
      }
    }
    return true;
  };
  return clear(0, chain_pairs, 1) && clear(seg_begin, seg_begin + seg_pairs, seg_pairs);
}

namespace {

// Margin of the triangle test: an end counts as outside a side of the
// triangle S, Q_max, T only when it is outside by a relative 1e-9, so that
// every culled edge blocks only rho >= 1 + 1e-9, far beyond rounding.
constexpr double kTriangleMargin = 1.0 + 1e-9;

// True when every edge of the block with bounding box `box` would be culled
// by the side test or the strip test (SliceEdges::kBlock).
bool BlockCulled(const double* box, const SliceParams& p) {
  const double x_min = box[0];
  const double x_max = box[1];
  const double y_min = box[2];
  const double y_max = box[3];
  if (p.g > 0.0 ? y_max < 0.0 : y_min > 0.0) return true;
  // s = x' - y' cot: largest at (x_max, y_min) when cot > 0, else at
  // (x_max, y_max); rounding is monotone, so the computed bound holds for
  // every vertex's computed s.
  const double s_max = x_max - (p.cot > 0.0 ? y_min : y_max) * p.cot;
  const double s_min = x_min - (p.cot > 0.0 ? y_max : y_min) * p.cot;
  return s_max <= 0.0 || s_min >= 1.0;
}

// Calls body(begin, end, off) for the pair range of every block that
// survives BlockCulled, chains first.
template <typename Body>
void ForLiveBlocks(const SliceEdges& e, const SliceParams& p, Body&& body) {
  const double* box = e.boxes.data();
  for (size_t b = 0; b < e.chain_pairs; b += SliceEdges::kBlock, box += 4) {
    if (!BlockCulled(box, p)) body(b, std::min(e.chain_pairs, b + SliceEdges::kBlock), 1);
  }
  const size_t seg_end = e.seg_begin + e.seg_pairs;
  for (size_t b = e.seg_begin; b < seg_end; b += SliceEdges::kBlock, box += 4) {
    if (!BlockCulled(box, p)) {
      body(b, std::min(seg_end, b + SliceEdges::kBlock), e.seg_pairs);
    }
  }
}

// The exact path for the pair starting at slot j (both ends' s and f already
// in the scratch).
void AddHardPair(const SliceEdges& e, size_t j, const SliceParams& p, const double* s,
                 const double* f, ClearSetBuilder* blocked) {
  const size_t k = e.far_end(j);
  blocked->Add(FToRho(
      EdgeBlockedF({e.x[j], e.y[j], s[j], f[j]}, {e.x[k], e.y[k], s[k], f[k]}, p), p.g));
}

// The scalar form of the vectorised kernel: the same operations in the same
// order, lane by lane, so the two give the same results bit for bit.
void MapPairsScalar(const SliceEdges& e, const SliceParams& p, SliceScratch* scratch) {
  ClearSetBuilder& blocked = scratch->blocked;
  double* s = scratch->s.data();
  double* f = scratch->f.data();
  const double cot = p.cot;
  for (size_t v = 0; v < e.x.size(); ++v) {
    s[v] = e.x[v] - e.y[v] * cot;
    f[v] = e.y[v] / (s[v] * (1.0 - s[v]));
  }
  const bool upper = p.g > 0.0;
  const double g = p.g;
  auto pairs = [&](size_t begin, size_t end, size_t off) {
    for (size_t j = begin; j < end; ++j) {
      if (e.link[j] == 0) continue;
      const double ya = e.y[j];
      const double yb = e.y[j + off];
      if (upper ? (ya < 0.0 && yb < 0.0) : (ya > 0.0 && yb > 0.0)) continue;
      const double sa = s[j];
      const double sb = s[j + off];
      if ((sa <= 0.0 && sb <= 0.0) || (sa >= 1.0 && sb >= 1.0)) continue;
      const double wa = g * ya;
      const double wb = g * yb;
      if ((wa > sa * kTriangleMargin && wb > sb * kTriangleMargin) ||
          (wa > (1.0 - sa) * kTriangleMargin && wb > (1.0 - sb) * kTriangleMargin)) {
        continue;
      }
      const bool inside = sa > 0.0 && sa < 1.0 && sb > 0.0 && sb < 1.0;
      if (!inside) {
        AddHardPair(e, j, p, s, f, &blocked);
        continue;
      }
      const double fa = f[j];
      const double fb = f[j + off];
      const double ds = sb - sa;
      const double dy = yb - ya;
      const double d0 = dy * sa * (1.0 - sa) - ds * ya * (1.0 - 2.0 * sa);
      const double d1 = dy * sb * (1.0 - sb) - ds * yb * (1.0 - 2.0 * sb);
      if (ds != 0.0 && d0 * d1 < 0.0) {
        AddHardPair(e, j, p, s, f, &blocked);
        continue;
      }
      const double lo = fb < fa ? fb : fa;
      const double hi = fb > fa ? fb : fa;
      const double ra = g * lo;
      const double rb = g * hi;
      const bool le = ra <= rb;
      const double rlo = le ? ra : rb;
      const double rhi = le ? rb : ra;
      if (!(rlo <= rhi) || rhi < 0.0 || rlo > 1.0) continue;
      if (rlo <= 0.0) {
        blocked.AddToZeroCap(rhi);
      } else if (rhi >= 1.0) {
        blocked.AddToOneCap(rlo);
      } else {
        blocked.AddMiddle({rlo, rhi});
      }
    }
  };
  ForLiveBlocks(e, p, pairs);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define PARAPATH_KERNEL_AVX2 1

// AVX2, 4 edges a step. Compiled for AVX2 through the target attribute alone
// (the rest of the build stays baseline x86-64) and called only when the CPU
// reports AVX2. No FMA: products and sums round exactly as in MapPairsScalar.
class Avx2Kernel {
 public:
  __attribute__((target("avx2")))
  Avx2Kernel(const SliceEdges& e, const SliceParams& p, SliceScratch* scratch)
      : e_(e),
        p_(p),
        scratch_(scratch),
        s_(scratch->s.data()),
        f_(scratch->f.data()),
        link_(reinterpret_cast<const double*>(e.link.data())),
        upper_(p.g > 0.0) {}

  __attribute__((target("avx2"))) void Run() {
    // Every pair may land in one of the two lists; one lane step of slack.
    const size_t pairs = e_.chain_pairs + e_.seg_pairs + 4;
    if (scratch_->hard.size() < pairs) scratch_->hard.resize(pairs);
    if (scratch_->middle.size() < pairs) scratch_->middle.resize(pairs);
    __m256d zero_cap = _mm256_set1_pd(-1.0);
    __m256d one_cap = _mm256_set1_pd(2.0);
    // Block by block, so that a block's s and f are still in L1 for its
    // pairs; every vertex of a live block is transformed once. A chain
    // block's pairs read up to slot end, so its vertex pass covers
    // [max(t, begin), end + 4) with t the end of the last pass.
    size_t t = 0;
    ForLiveBlocks(e_, p_, [&](size_t begin, size_t end, size_t off) {
      if (off == 1) {
        Transform(std::max(t, begin), end + 4);
        t = end + 4;
      } else {
        Transform(begin, end);
        Transform(begin + off, end + off);
      }
      Pairs(begin, end, off, &zero_cap, &one_cap);
    });
    ClearSetBuilder& blocked = scratch_->blocked;
    alignas(32) double caps[4];
    _mm256_store_pd(caps, zero_cap);
    for (double c : caps) blocked.AddToZeroCap(c);
    _mm256_store_pd(caps, one_cap);
    for (double c : caps) blocked.AddToOneCap(c);
    blocked.AddMiddle(scratch_->middle.data(), num_mid_);
    for (size_t i = 0; i < num_hard_; ++i) {
      AddHardPair(e_, scratch_->hard[i], p_, s_, f_, &blocked);
    }
  }

 private:
  // s and f of vertex slots [begin, end), a multiple of 4 apart.
  __attribute__((target("avx2"))) void Transform(size_t begin, size_t end) {
    const __m256d cot = _mm256_set1_pd(p_.cot);
    const __m256d one = _mm256_set1_pd(1.0);
    const double* x = e_.x.data();
    const double* y = e_.y.data();
    for (size_t v = begin; v < end; v += 4) {
      const __m256d yv = _mm256_loadu_pd(y + v);
      const __m256d sv = _mm256_sub_pd(_mm256_loadu_pd(x + v), _mm256_mul_pd(yv, cot));
      _mm256_storeu_pd(s_ + v, sv);
      _mm256_storeu_pd(f_ + v,
                       _mm256_div_pd(yv, _mm256_mul_pd(sv, _mm256_sub_pd(one, sv))));
    }
  }

  // The pairs starting at slots [begin, end), far ends `off` slots on.
  __attribute__((target("avx2"))) void Pairs(size_t begin, size_t end, size_t off,
                                             __m256d* zero_cap_io, __m256d* one_cap_io) {
    const __m256d g = _mm256_set1_pd(p_.g);
    const __m256d one = _mm256_set1_pd(1.0);
    const __m256d two = _mm256_set1_pd(2.0);
    const __m256d zero = _mm256_setzero_pd();
    const __m256d margin = _mm256_set1_pd(kTriangleMargin);
    const double* y = e_.y.data();
    // Room for every pair of the range plus one lane step.
    uint32_t* hard = scratch_->hard.data();
    size_t num_hard = num_hard_;
    Interval* mid = scratch_->middle.data();
    size_t num_mid = num_mid_;
    __m256d zero_cap = *zero_cap_io;
    __m256d one_cap = *one_cap_io;
    for (size_t j = begin; j < end; j += 4) {
      const __m256d valid = _mm256_loadu_pd(link_ + j);
      const __m256d ya = _mm256_loadu_pd(y + j);
      const __m256d yb = _mm256_loadu_pd(y + j + off);
      const __m256d side = upper_ ? _mm256_and_pd(_mm256_cmp_pd(ya, zero, _CMP_LT_OQ),
                                                  _mm256_cmp_pd(yb, zero, _CMP_LT_OQ))
                                  : _mm256_and_pd(_mm256_cmp_pd(ya, zero, _CMP_GT_OQ),
                                                  _mm256_cmp_pd(yb, zero, _CMP_GT_OQ));
      const __m256d sa = _mm256_loadu_pd(s_ + j);
      const __m256d sb = _mm256_loadu_pd(s_ + j + off);
      const __m256d strip =
          _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(sa, zero, _CMP_LE_OQ),
                                     _mm256_cmp_pd(sb, zero, _CMP_LE_OQ)),
                       _mm256_and_pd(_mm256_cmp_pd(sa, one, _CMP_GE_OQ),
                                     _mm256_cmp_pd(sb, one, _CMP_GE_OQ)));
      const __m256d wa = _mm256_mul_pd(g, ya);
      const __m256d wb = _mm256_mul_pd(g, yb);
      const __m256d left =
          _mm256_and_pd(_mm256_cmp_pd(wa, _mm256_mul_pd(sa, margin), _CMP_GT_OQ),
                        _mm256_cmp_pd(wb, _mm256_mul_pd(sb, margin), _CMP_GT_OQ));
      const __m256d right = _mm256_and_pd(
          _mm256_cmp_pd(wa, _mm256_mul_pd(_mm256_sub_pd(one, sa), margin), _CMP_GT_OQ),
          _mm256_cmp_pd(wb, _mm256_mul_pd(_mm256_sub_pd(one, sb), margin), _CMP_GT_OQ));
      const __m256d live = _mm256_andnot_pd(
          _mm256_or_pd(_mm256_or_pd(side, strip), _mm256_or_pd(left, right)), valid);
      if (_mm256_movemask_pd(live) == 0) continue;
      const __m256d inside =
          _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(sa, zero, _CMP_GT_OQ),
                                      _mm256_cmp_pd(sa, one, _CMP_LT_OQ)),
                        _mm256_and_pd(_mm256_cmp_pd(sb, zero, _CMP_GT_OQ),
                                      _mm256_cmp_pd(sb, one, _CMP_LT_OQ)));
      const __m256d ds = _mm256_sub_pd(sb, sa);
      const __m256d dy = _mm256_sub_pd(yb, ya);
      const __m256d d0 =
          _mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(dy, sa), _mm256_sub_pd(one, sa)),
                        _mm256_mul_pd(_mm256_mul_pd(ds, ya),
                                      _mm256_sub_pd(one, _mm256_mul_pd(two, sa))));
      const __m256d d1 =
          _mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(dy, sb), _mm256_sub_pd(one, sb)),
                        _mm256_mul_pd(_mm256_mul_pd(ds, yb),
                                      _mm256_sub_pd(one, _mm256_mul_pd(two, sb))));
      const __m256d tangent =
          _mm256_and_pd(_mm256_cmp_pd(ds, zero, _CMP_NEQ_UQ),
                        _mm256_cmp_pd(_mm256_mul_pd(d0, d1), zero, _CMP_LT_OQ));
      // easy: inside and not tangent; the rest of live takes the exact path.
      const __m256d easy = _mm256_and_pd(live, _mm256_andnot_pd(tangent, inside));
      // Branch-free appends: write every lane, advance past the ones kept.
      const auto hard_bits =
          static_cast<unsigned>(_mm256_movemask_pd(_mm256_andnot_pd(easy, live)));
      if (hard_bits != 0) {
        for (unsigned lane = 0; lane < 4; ++lane) {
          hard[num_hard] = static_cast<uint32_t>(j + lane);
          num_hard += (hard_bits >> lane) & 1u;
        }
      }
      if (_mm256_movemask_pd(easy) == 0) continue;
      const __m256d fa = _mm256_loadu_pd(f_ + j);
      const __m256d fb = _mm256_loadu_pd(f_ + j + off);
      // min_pd(a, b) is a < b ? a : b: the scalar fb < fa ? fb : fa.
      const __m256d lo = _mm256_min_pd(fb, fa);
      const __m256d hi = _mm256_max_pd(fb, fa);
      const __m256d ra = _mm256_mul_pd(g, lo);
      const __m256d rb = _mm256_mul_pd(g, hi);
      const __m256d le = _mm256_cmp_pd(ra, rb, _CMP_LE_OQ);
      const __m256d rlo = _mm256_blendv_pd(rb, ra, le);
      const __m256d rhi = _mm256_blendv_pd(ra, rb, le);
      // Add's classification.
      const __m256d keep =
          _mm256_andnot_pd(_mm256_or_pd(_mm256_cmp_pd(rhi, zero, _CMP_LT_OQ),
                                        _mm256_cmp_pd(rlo, one, _CMP_GT_OQ)),
                           _mm256_and_pd(easy, _mm256_cmp_pd(rlo, rhi, _CMP_LE_OQ)));
      const __m256d at_zero = _mm256_and_pd(keep, _mm256_cmp_pd(rlo, zero, _CMP_LE_OQ));
      const __m256d rest = _mm256_andnot_pd(at_zero, keep);
      const __m256d at_one = _mm256_and_pd(rest, _mm256_cmp_pd(rhi, one, _CMP_GE_OQ));
      const __m256d middle = _mm256_andnot_pd(at_one, rest);
      // max_pd(a, b) is a > b ? a : b: Add's `if (hi > cap) cap = hi`.
      zero_cap = _mm256_blendv_pd(zero_cap, _mm256_max_pd(rhi, zero_cap), at_zero);
      one_cap = _mm256_blendv_pd(one_cap, _mm256_min_pd(rlo, one_cap), at_one);
      const auto mid_bits = static_cast<unsigned>(_mm256_movemask_pd(middle));
      if (mid_bits != 0) {
        // (lo, hi) of lanes 0 and 2, and of lanes 1 and 3.
        const __m256d even = _mm256_unpacklo_pd(rlo, rhi);
        const __m256d odd = _mm256_unpackhi_pd(rlo, rhi);
        _mm_storeu_pd(&mid[num_mid].lo, _mm256_castpd256_pd128(even));
        num_mid += mid_bits & 1u;
        _mm_storeu_pd(&mid[num_mid].lo, _mm256_castpd256_pd128(odd));
        num_mid += (mid_bits >> 1) & 1u;
        _mm_storeu_pd(&mid[num_mid].lo, _mm256_extractf128_pd(even, 1));
        num_mid += (mid_bits >> 2) & 1u;
        _mm_storeu_pd(&mid[num_mid].lo, _mm256_extractf128_pd(odd, 1));
        num_mid += (mid_bits >> 3) & 1u;
      }
    }
    *zero_cap_io = zero_cap;
    *one_cap_io = one_cap;
    num_hard_ = num_hard;
    num_mid_ = num_mid;
  }

  const SliceEdges& e_;
  const SliceParams& p_;
  SliceScratch* scratch_;
  double* s_;
  double* f_;
  const double* link_;
  bool upper_;
  size_t num_hard_ = 0;
  size_t num_mid_ = 0;
};

// AVX-512 (F only), 8 edges a step: the same operations as Avx2Kernel with
// mask registers, and the middle intervals written by register compress.
class Avx512Kernel {
 public:
  __attribute__((target("avx512f")))
  Avx512Kernel(const SliceEdges& e, const SliceParams& p, SliceScratch* scratch)
      : e_(e),
        p_(p),
        scratch_(scratch),
        s_(scratch->s.data()),
        f_(scratch->f.data()),
        upper_(p.g > 0.0) {}

  __attribute__((target("avx512f"))) void Run() {
    const size_t pairs = e_.chain_pairs + e_.seg_pairs + 8;
    if (scratch_->hard.size() < pairs) scratch_->hard.resize(pairs);
    if (scratch_->middle.size() < pairs) scratch_->middle.resize(pairs);
    __m512d zero_cap = _mm512_set1_pd(-1.0);
    __m512d one_cap = _mm512_set1_pd(2.0);
    size_t t = 0;
    ForLiveBlocks(e_, p_, [&](size_t begin, size_t end, size_t off) {
      if (off == 1) {
        Transform(std::max(t, begin), end + 8);
        t = end + 8;
      } else {
        Transform(begin, end);
        Transform(begin + off, end + off);
      }
      Pairs(begin, end, off, &zero_cap, &one_cap);
    });
    ClearSetBuilder& blocked = scratch_->blocked;
    alignas(64) double caps[8];
    _mm512_store_pd(caps, zero_cap);
    for (double c : caps) blocked.AddToZeroCap(c);
    _mm512_store_pd(caps, one_cap);
    for (double c : caps) blocked.AddToOneCap(c);
    blocked.AddMiddle(scratch_->middle.data(), num_mid_);
    for (size_t i = 0; i < num_hard_; ++i) {
      AddHardPair(e_, scratch_->hard[i], p_, s_, f_, &blocked);
    }
  }

 private:
  __attribute__((target("avx512f"))) void Transform(size_t begin, size_t end) {
    const __m512d cot = _mm512_set1_pd(p_.cot);
    const __m512d one = _mm512_set1_pd(1.0);
    const double* x = e_.x.data();
    const double* y = e_.y.data();
    for (size_t v = begin; v < end; v += 8) {
      const __m512d yv = _mm512_loadu_pd(y + v);
      const __m512d sv = _mm512_sub_pd(_mm512_loadu_pd(x + v), _mm512_mul_pd(yv, cot));
      _mm512_storeu_pd(s_ + v, sv);
      _mm512_storeu_pd(f_ + v,
                       _mm512_div_pd(yv, _mm512_mul_pd(sv, _mm512_sub_pd(one, sv))));
    }
  }

  __attribute__((target("avx512f"))) void Pairs(size_t begin, size_t end, size_t off,
                                                __m512d* zero_cap_io,
                                                __m512d* one_cap_io) {
    const __m512d g = _mm512_set1_pd(p_.g);
    const __m512d one = _mm512_set1_pd(1.0);
    const __m512d two = _mm512_set1_pd(2.0);
    const __m512d zero = _mm512_setzero_pd();
    const __m512d margin = _mm512_set1_pd(kTriangleMargin);
    // (lo, hi) interleaved: lanes 0-3 of rlo and rhi, then lanes 4-7.
    const __m512i first_half = _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0);
    const __m512i second_half = _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4);
    const double* y = e_.y.data();
    const uint64_t* link = e_.link.data();
    uint32_t* hard = scratch_->hard.data();
    size_t num_hard = num_hard_;
    Interval* mid = scratch_->middle.data();
    size_t num_mid = num_mid_;
    __m512d zero_cap = *zero_cap_io;
    __m512d one_cap = *one_cap_io;
    for (size_t j = begin; j < end; j += 8) {
      const __mmask8 valid =
          _mm512_test_epi64_mask(_mm512_loadu_si512(link + j), _mm512_set1_epi64(-1));
      const __m512d ya = _mm512_loadu_pd(y + j);
      const __m512d yb = _mm512_loadu_pd(y + j + off);
      const __mmask8 side = upper_ ? (_mm512_cmp_pd_mask(ya, zero, _CMP_LT_OQ) &
                                      _mm512_cmp_pd_mask(yb, zero, _CMP_LT_OQ))
                                   : (_mm512_cmp_pd_mask(ya, zero, _CMP_GT_OQ) &
                                      _mm512_cmp_pd_mask(yb, zero, _CMP_GT_OQ));
      const __m512d sa = _mm512_loadu_pd(s_ + j);
      const __m512d sb = _mm512_loadu_pd(s_ + j + off);
      const __mmask8 strip = (_mm512_cmp_pd_mask(sa, zero, _CMP_LE_OQ) &
                              _mm512_cmp_pd_mask(sb, zero, _CMP_LE_OQ)) |
                             (_mm512_cmp_pd_mask(sa, one, _CMP_GE_OQ) &
                              _mm512_cmp_pd_mask(sb, one, _CMP_GE_OQ));
      const __m512d wa = _mm512_mul_pd(g, ya);
      const __m512d wb = _mm512_mul_pd(g, yb);
      const __mmask8 left =
          _mm512_cmp_pd_mask(wa, _mm512_mul_pd(sa, margin), _CMP_GT_OQ) &
          _mm512_cmp_pd_mask(wb, _mm512_mul_pd(sb, margin), _CMP_GT_OQ);
      const __mmask8 right =
          _mm512_cmp_pd_mask(wa, _mm512_mul_pd(_mm512_sub_pd(one, sa), margin),
                             _CMP_GT_OQ) &
          _mm512_cmp_pd_mask(wb, _mm512_mul_pd(_mm512_sub_pd(one, sb), margin),
                             _CMP_GT_OQ);
      const auto live = static_cast<__mmask8>(valid & ~(side | strip | left | right));
      if (live == 0) continue;
      const __mmask8 inside = _mm512_cmp_pd_mask(sa, zero, _CMP_GT_OQ) &
                              _mm512_cmp_pd_mask(sa, one, _CMP_LT_OQ) &
                              _mm512_cmp_pd_mask(sb, zero, _CMP_GT_OQ) &
                              _mm512_cmp_pd_mask(sb, one, _CMP_LT_OQ);
      const __m512d ds = _mm512_sub_pd(sb, sa);
      const __m512d dy = _mm512_sub_pd(yb, ya);
      const __m512d d0 =
          _mm512_sub_pd(_mm512_mul_pd(_mm512_mul_pd(dy, sa), _mm512_sub_pd(one, sa)),
                        _mm512_mul_pd(_mm512_mul_pd(ds, ya),
                                      _mm512_sub_pd(one, _mm512_mul_pd(two, sa))));
      const __m512d d1 =
          _mm512_sub_pd(_mm512_mul_pd(_mm512_mul_pd(dy, sb), _mm512_sub_pd(one, sb)),
                        _mm512_mul_pd(_mm512_mul_pd(ds, yb),
                                      _mm512_sub_pd(one, _mm512_mul_pd(two, sb))));
      const __mmask8 tangent =
          _mm512_cmp_pd_mask(ds, zero, _CMP_NEQ_UQ) &
          _mm512_cmp_pd_mask(_mm512_mul_pd(d0, d1), zero, _CMP_LT_OQ);
      const auto easy = static_cast<__mmask8>(live & inside & ~tangent);
      const unsigned hard_bits = static_cast<unsigned>(live & ~easy) & 0xFFu;
      if (hard_bits != 0) {
        for (unsigned lane = 0; lane < 8; ++lane) {
          hard[num_hard] = static_cast<uint32_t>(j + lane);
          num_hard += (hard_bits >> lane) & 1u;
        }
      }
      if (easy == 0) continue;
      const __m512d fa = _mm512_loadu_pd(f_ + j);
      const __m512d fb = _mm512_loadu_pd(f_ + j + off);
      const __m512d lo = _mm512_min_pd(fb, fa);
      const __m512d hi = _mm512_max_pd(fb, fa);
      const __m512d ra = _mm512_mul_pd(g, lo);
      const __m512d rb = _mm512_mul_pd(g, hi);
      const __mmask8 le = _mm512_cmp_pd_mask(ra, rb, _CMP_LE_OQ);
      // blend(k, a, b) takes b where k is set.
      const __m512d rlo = _mm512_mask_blend_pd(le, rb, ra);
      const __m512d rhi = _mm512_mask_blend_pd(le, ra, rb);
      const auto keep =
          static_cast<__mmask8>(easy & _mm512_cmp_pd_mask(rlo, rhi, _CMP_LE_OQ) &
                                ~(_mm512_cmp_pd_mask(rhi, zero, _CMP_LT_OQ) |
                                  _mm512_cmp_pd_mask(rlo, one, _CMP_GT_OQ)));
      const auto at_zero =
          static_cast<__mmask8>(keep & _mm512_cmp_pd_mask(rlo, zero, _CMP_LE_OQ));
      const auto rest = static_cast<__mmask8>(keep & ~at_zero);
      const auto at_one =
          static_cast<__mmask8>(rest & _mm512_cmp_pd_mask(rhi, one, _CMP_GE_OQ));
      const auto middle = static_cast<__mmask8>(rest & ~at_one);
      zero_cap = _mm512_mask_max_pd(zero_cap, at_zero, rhi, zero_cap);
      one_cap = _mm512_mask_min_pd(one_cap, at_one, rlo, one_cap);
      if (middle != 0) {
        // Each lane's bit twice: the mask of its (lo, hi) in the interleaved
        // vectors.
        const unsigned m = middle;
        const auto lo_mask = static_cast<__mmask8>(kDoubledBits[m & 0xFu]);
        const auto hi_mask = static_cast<__mmask8>(kDoubledBits[m >> 4]);
        _mm512_storeu_pd(&mid[num_mid].lo,
                         _mm512_maskz_compress_pd(
                             lo_mask, _mm512_permutex2var_pd(rlo, first_half, rhi)));
        num_mid += static_cast<size_t>(std::popcount(m & 0xFu));
        _mm512_storeu_pd(&mid[num_mid].lo,
                         _mm512_maskz_compress_pd(
                             hi_mask, _mm512_permutex2var_pd(rlo, second_half, rhi)));
        num_mid += static_cast<size_t>(std::popcount(m >> 4));
      }
    }
    *zero_cap_io = zero_cap;
    *one_cap_io = one_cap;
    num_hard_ = num_hard;
    num_mid_ = num_mid;
  }

  // kDoubledBits[b] has bits 2i and 2i + 1 set for each bit i of b.
  static constexpr uint8_t kDoubledBits[16] = {0x00, 0x03, 0x0C, 0x0F, 0x30, 0x33,
                                               0x3C, 0x3F, 0xC0, 0xC3, 0xCC, 0xCF,
                                               0xF0, 0xF3, 0xFC, 0xFF};

  const SliceEdges& e_;
  const SliceParams& p_;
  SliceScratch* scratch_;
  double* s_;
  double* f_;
  bool upper_;
  size_t num_hard_ = 0;
  size_t num_mid_ = 0;
};

bool CpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

bool CpuHasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}
#endif

}  // namespace

namespace internal {

bool KernelIsaSupported(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kScalar:
      return true;
#ifdef PARAPATH_KERNEL_AVX2
    case KernelIsa::kAvx2:
      return CpuHasAvx2();
    case KernelIsa::kAvx512:
      return CpuHasAvx512();
#endif
    default:
      return false;
  }
}

KernelIsa DefaultKernelIsa() {
  // PARAPATH_KERNEL_ISA=scalar|avx2|avx512 caps the choice (for comparisons).
  const char* cap = std::getenv("PARAPATH_KERNEL_ISA");
  const std::string_view want = cap == nullptr ? "" : cap;
  if (want != "scalar" && want != "avx2" && KernelIsaSupported(KernelIsa::kAvx512)) {
    return KernelIsa::kAvx512;
  }
  if (want != "scalar" && KernelIsaSupported(KernelIsa::kAvx2)) return KernelIsa::kAvx2;
  return KernelIsa::kScalar;
}

IntervalSet MapSliceWith(KernelIsa isa, const SliceEdges& e, const SliceParams& p,
                         SliceScratch* scratch) {
  ClearSetBuilder& blocked = scratch->blocked;
  blocked.Reset();
  if (p.kind != SliceKind::kRegular) {
    for (size_t j = 0; j < e.link.size(); ++j) {
      if (e.link[j] == 0) continue;
      const size_t k = e.far_end(j);
      blocked.Add(DegenerateEdgeInterval({e.x[j], e.y[j]}, {e.x[k], e.y[k]}, p));
    }
    return blocked.ClearSet();
  }
  if (scratch->s.size() < e.x.size()) {
    scratch->s.resize(e.x.size());
    scratch->f.resize(e.x.size());
  }
#ifdef PARAPATH_KERNEL_AVX2
  if (isa == KernelIsa::kAvx512) {
    Avx512Kernel(e, p, scratch).Run();
    return blocked.ClearSet();
  }
  if (isa == KernelIsa::kAvx2) {
    Avx2Kernel(e, p, scratch).Run();
    return blocked.ClearSet();
  }
#endif
  MapPairsScalar(e, p, scratch);
  return blocked.ClearSet();
}

}  // namespace internal

IntervalSet MapSlice(const SliceEdges& edges, const SliceParams& p,
                     SliceScratch* scratch) {
  static const internal::KernelIsa isa = internal::DefaultKernelIsa();
  return internal::MapSliceWith(isa, edges, p, scratch);
}

IntervalSet MapSlice(const EdgeArrays& frame_edges, const SliceParams& p,
                     SliceScratch* scratch) {
  scratch->edges = SliceEdges::Build(frame_edges);
  return MapSlice(scratch->edges, p, scratch);
}

}  // namespace parapath

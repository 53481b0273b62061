#include "core/shortest_merge.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

#include "core/path_selection.h"
#include "core/quadratic_bezier.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

// How far above the length of the best known candidate a level reaches when
// lists are mapped to pop it, as a fraction of its excess over |L|: room for
// the next candidates should this one fail verification.
constexpr double kLevelGrowth = 0.25;

double Slack(double length, double magnitude) { return MergeSlack(length, magnitude); }

bool SameCandidate(const MergeCandidate& a, const MergeCandidate& b) {
  return a.rho == b.rho && a.length == b.length;
}

}  // namespace

double MergeSlack(double length, double magnitude) {
  return kLengthSlack * (std::abs(length) + magnitude);
}

double LevelLengthFor(double target, double base, double magnitude) {
  return target +
         std::max(kLevelGrowth * (target - base), 4.0 * Slack(target, magnitude));
}

// An arc of a convex curve lies between its chord and its control polygon.
// In the frame, with m = 2 k rho (1), the blossom of the curve is
// P(a, b) = ((1 - a) b + a (1 - b)) Q + a b T, Q = (1/2, 0) + (m / 2) e; the
// quarter [a, b] has ends P(a, a), P(b, b) and control point P(a, b), and
// R(s) = P(s, s) = (s, 0) + m s (1 - s) e.
double LengthBelow(double sin_theta, double cos_theta, double k, double base,
                   double rho) {
  const double m = 2.0 * k * rho;
  auto norm = [](double x, double y) { return std::sqrt(x * x + y * y); };
  // R(1/4) - R(0), R(1/2) - R(1/4), ...: (1/4, 0) + m dw e, dw = 3/16, 1/16,
  // -1/16, -3/16.
  const double a = 0.1875 * m;
  const double b = 0.0625 * m;
  const double below = norm(0.25 + a * cos_theta, a * sin_theta) +
                       norm(0.25 + b * cos_theta, b * sin_theta) +
                       norm(0.25 - b * cos_theta, b * sin_theta) +
                       norm(0.25 - a * cos_theta, a * sin_theta);
  return below * base * (1.0 - 1e-12);
}

double LengthAbove(double sin_theta, double cos_theta, double k, double base,
                   double rho) {
  const double m = 2.0 * k * rho;
  const double qx = 0.5 + 0.5 * m * cos_theta;
  const double qy = 0.5 * m * sin_theta;
  auto norm = [](double x, double y) { return std::sqrt(x * x + y * y); };
  double above = 0.0;
  double ax = 0.0;
  double ay = 0.0;
  for (int i = 1; i <= 4; ++i) {
    const double a = 0.25 * (i - 1);
    const double b = 0.25 * i;
    const double w = (1.0 - a) * b + a * (1.0 - b);
    const double px = w * qx + a * b;
    const double py = w * qy;
    const double wb = 2.0 * b * (1.0 - b);
    const double bx = wb * qx + b * b;
    const double by = wb * qy;
    above += norm(px - ax, py - ay) + norm(bx - px, by - py);
    ax = bx;
    ay = by;
  }
  return above * base * (1.0 + 1e-12);
}

double CandidateLength(const QueryFrame& frame, double theta, double rho) {
  return QuadraticBezier(frame.start(), frame.ControlPoint(theta, rho), frame.goal())
      .ArcLength();
}

SliceKnowledge AnalyseSlice(const CpsSlice& slice, double sin_theta, double cos_theta,
                            bool straight_clear, double exact_length,
                            const QueryFrame& frame, double magnitude) {
  SliceKnowledge out;
  const double theta = slice.theta;
  const double base = frame.length();
  auto exact_at = [&](double rho) { return CandidateLength(frame, theta, rho); };
  auto push = [&](const Interval& iv) {
    double rho = 0.0;
    if (ShortestCandidateRho(iv, straight_clear, &rho)) {
      out.known.push_back({rho, exact_at(rho)});
    }
  };
  if (exact_length == kUnbounded) {
    for (const Interval& iv : slice.clear.intervals()) push(iv);
    out.bound = kUnbounded;
    return out;
  }
  const double k = frame.k();
  auto below_at = [&](double rho) {
    return LengthBelow(sin_theta, cos_theta, k, base, rho);
  };
  auto above_at = [&](double rho) {
    return LengthAbove(sin_theta, cos_theta, k, base, rho);
  };
  // The exact length, computed once per rho asked.
  double memo_rho = -1.0;
  double memo_length = 0.0;
  auto exact_once = [&](double rho) {
    if (rho != memo_rho) {
      memo_rho = rho;
      memo_length = exact_at(rho);
    }
    return memo_length;
  };
  // rho is certainly below rho_e (shortest_merge.h, 3) when its curve's
  // computed length is at most `inside`, or its upper bound below it.
  const double inside = exact_length - Slack(exact_length, magnitude);
  // The chord bound at the rho last asked (certainly_inside, then
  // lower_bound of the same rho).
  double below_rho = -1.0;
  double below = 0.0;
  auto below_once = [&](double rho) {
    if (rho != below_rho) {
      below_rho = rho;
      below = below_at(rho);
    }
    return below;
  };
  auto certainly_inside = [&](double rho) {
    if (rho == 0.0) return base <= inside;
    if (below_once(rho) > inside) return false;
    if (above_at(rho) <= inside) return true;
    return exact_once(rho) <= inside;
  };
  // A lower bound of every candidate's computed length at rho' > rho.
  auto lower_bound = [&](double rho) {
    if (rho == 0.0) return base - Slack(base, magnitude);
    const double b = below_once(rho);
    const double length = b > exact_length ? b : exact_once(rho);
    return length - Slack(length, magnitude);
  };
  // Every candidate of a component reaching beyond rho_e other than its
  // first lies beyond rho_e: longer than exact_length, so than `beyond`.
  const double beyond = inside - Slack(inside, magnitude);
  const std::vector<Interval>& intervals = slice.clear.intervals();
  for (size_t i = 0; i < intervals.size(); ++i) {
    const Interval& iv = intervals[i];
    // Every candidate from this component on has rho > iv.lo, so a computed
    // length above lower_bound(iv.lo) (1 and 3).
    if (!certainly_inside(iv.lo)) {
      out.bound = lower_bound(iv.lo);
      return out;
    }
    if (straight_clear && iv.lo == 0.0 && i + 1 == intervals.size()) {
      // The last component, starting at ST: no candidate of its own (ST is
      // shorter), and below rho_e nothing else; its length need not be known.
      out.bound = beyond;
      return out;
    }
    if (certainly_inside(iv.hi)) {
      push(iv);  // A component of the full clear set, bit for bit.
      continue;
    }
    // The component reaches rho_e: the full clear set has a component
    // [iv.lo, hi'] with hi' >= rho_e, and nothing else below rho_e here.
    if (straight_clear && iv.lo == 0.0) {
      out.bound = beyond;  // No candidate (ST is shorter); the rest lie beyond rho_e.
      return out;
    }
    // Its candidate is iv.lo + min(kEndInset, (hi' - iv.lo) / 4): known
    // when rho_e > iv.lo + 8 kEndInset, for then hi' - iv.lo > 4 kEndInset
    // after rounding too.
    const double probe = iv.lo + 8.0 * kEndInset;
    if (probe <= iv.hi && certainly_inside(probe)) {
      const double rho = iv.lo + kEndInset;
      out.known.push_back({rho, exact_at(rho)});
      out.bound = beyond;
      return out;
    }
    out.bound = lower_bound(iv.lo);
    return out;
  }
  out.bound = kUnbounded;
  return out;
}

absl::StatusOr<MergeOutcome> RunShortestMerge(const MergeConfig& config,
                                              MergeSource* source,
                                              const StopToken& stop) {
  const uint32_t n = config.theta_slices;
  const uint32_t planes = config.planes;
  const QueryFrame& frame = *config.frame;
  const double base = frame.length();
  auto slack = [&](double length) { return Slack(length, config.magnitude); };

  // Lists: plane p's slice k at p * (n + 1) + k, its ST at p * (n + 1) + n.
  struct List {
    std::vector<MergeCandidate> known;
    uint32_t next = 0;
    double bound = kUnbounded;
    double exact = -1.0;  // The level last mapped at; < 0: never mapped.
    double theta = 0.0;
    uint32_t version = 0;
    bool pooled = false;  // Never mapped nor bounded: shares unmapped_bound.
  };
  const size_t stride = static_cast<size_t>(n) + 1;
  std::vector<List> lists(static_cast<size_t>(planes) * stride);
  auto plane_of = [&](size_t id) { return static_cast<uint32_t>(id / stride); };
  auto slice_of = [&](size_t id) { return static_cast<uint32_t>(id % stride); };
  auto offered = [&](uint32_t k) { return k != 0 && 2 * static_cast<uint64_t>(k) != n; };

  struct Head {
    double length;
    uint32_t plane;
    double theta;
    double rho;
    size_t list;
  };
  // The full heap's order: shorter first, then the lower plane, theta, rho.
  auto worse = [](const Head& a, const Head& b) {
    if (a.length != b.length) return a.length > b.length;
    if (a.plane != b.plane) return a.plane > b.plane;
    if (a.theta != b.theta) return a.theta > b.theta;
    return a.rho > b.rho;
  };
  std::priority_queue<Head, std::vector<Head>, decltype(worse)> heads(worse);
  // Bounds of mapped lists whose known part is used up (entries go stale
  // when the list is mapped again: version).
  struct Bound {
    double bound;
    size_t list;
    uint32_t version;
  };
  auto larger = [](const Bound& a, const Bound& b) {
    if (a.bound != b.bound) return a.bound > b.bound;
    return a.list > b.list;
  };
  std::priority_queue<Bound, std::vector<Bound>, decltype(larger)> bounds(larger);
  // Lists never mapped nor bounded on their own share one bound.
  std::vector<size_t> unmapped;
  size_t unmapped_left = 0;
  double unmapped_bound = base - slack(base);  // No curve is shorter than ST.

  auto publish = [&](size_t id) {
    const List& l = lists[id];
    if (l.next < l.known.size()) {
      const MergeCandidate& c = l.known[l.next];
      heads.push({c.length, plane_of(id), l.theta, c.rho, id});
    } else if (l.bound < kUnbounded) {
      bounds.push({l.bound, id, l.version});
    }
  };
  for (uint32_t p = 0; p < planes; ++p) {
    for (uint32_t k = 0; k < n; ++k) {
      if (!offered(k)) continue;
      unmapped.push_back(p * stride + k);
      lists[p * stride + k].pooled = true;
    }
    if (config.straight_clear[p] != 0) {
      const size_t id = p * stride + n;
      lists[id].known.push_back({0.0, base});
      lists[id].exact = kUnbounded;
      publish(id);
    }
  }
  unmapped_left = unmapped.size();

  MergeOutcome out;
  bool inconsistent = false;
  // Maps `ids` so that each is exact at least to `length` (or above the
  // level it had), and takes in what they show.
  std::vector<std::pair<double, size_t>> requests;
  std::vector<MergeList> batch;
  std::vector<MergeSource::Mapped> mapped;
  auto map_lists = [&](double length, const std::vector<size_t>& ids) -> absl::Status {
    requests.clear();
    for (size_t id : ids) {
      const List& l = lists[id];
      double want = length;
      if (l.exact >= want) {
        // Mapped at this level already and still in the way (a component
        // whose candidate it could not settle): go higher.
        want = l.exact == kUnbounded
                   ? kUnbounded
                   : base + 2.0 * (l.exact - base) + 4.0 * slack(l.exact);
      }
      requests.emplace_back(want, id);
    }
    std::sort(requests.begin(), requests.end());
    for (size_t i = 0; i < requests.size();) {
      size_t j = i;
      batch.clear();
      while (j < requests.size() && requests[j].first == requests[i].first) {
        batch.push_back({plane_of(requests[j].second), slice_of(requests[j].second)});
        ++j;
      }
      mapped.clear();
      RETURN_IF_ERROR(source->Map(requests[i].first, batch, &mapped));
      out.mappings += static_cast<uint32_t>(batch.size());
      for (size_t b = 0; b < batch.size(); ++b) {
        const size_t id = requests[i + b].second;
        List& l = lists[id];
        SliceKnowledge k = AnalyseSlice(mapped[b].slice, mapped[b].sin, mapped[b].cos,
                                        config.straight_clear[plane_of(id)] != 0,
                                        mapped[b].exact_length, frame, config.magnitude);
        // A higher level only extends the exact prefix (3): the candidates
        // already known must come back bit for bit.
        bool same = k.known.size() >= l.known.size();
        for (size_t c = 0; same && c < l.known.size(); ++c) {
          same = SameCandidate(k.known[c], l.known[c]);
        }
        if (!same) inconsistent = true;
        if (l.pooled) {
          l.pooled = false;
          --unmapped_left;
        }
        l.known = std::move(k.known);
        l.bound = k.bound;
        l.exact = mapped[b].exact_length;
        l.theta = mapped[b].slice.theta;
        ++l.version;
        publish(id);
      }
      i = j;
    }
    return absl::OkStatus();
  };

  bool probing = !config.probe_order.empty();
  size_t probe_pos = 0;
  size_t probe_batch = 1;
  size_t probe_round = 0;
  const double last_probe_length =
      config.probe_lengths.empty() ? kUnbounded : config.probe_lengths.back();
  const size_t probe_end = std::min<size_t>(config.probe_order.size(), kMaxProbeSlices);
  std::vector<size_t> ids;
  while (true) {
    RETURN_IF_ERROR(stop.Check());
    if (inconsistent) {
      out.kind = MergeOutcome::Kind::kInconsistent;
      return out;
    }
    while (!bounds.empty()) {
      const Bound& b = bounds.top();
      const List& l = lists[b.list];
      if (l.version == b.version && l.next == l.known.size()) break;
      bounds.pop();  // Stale: the list was mapped again since.
    }
    const double lowest = std::min(bounds.empty() ? kUnbounded : bounds.top().bound,
                                   unmapped_left > 0 ? unmapped_bound : kUnbounded);
    if (!heads.empty() && heads.top().length <= lowest) {
      const Head h = heads.top();
      heads.pop();
      ++out.candidates_checked;
      if (source->Accept(h.plane, h.theta, h.rho)) {
        out.kind = MergeOutcome::Kind::kAccepted;
        out.plane = h.plane;
        out.theta = h.theta;
        out.rho = h.rho;
        out.length = h.length;
        return out;
      }
      ++lists[h.list].next;
      publish(h.list);
      continue;
    }
    if (heads.empty() && lowest == kUnbounded) {
      out.kind = MergeOutcome::Kind::kExhausted;
      return out;
    }
    ids.clear();
    double length = 0.0;
    if (heads.empty() && probing) {
      // No candidate known yet: the next batch of the probe, in every plane.
      const size_t end = std::min(probe_end, probe_pos + probe_batch);
      for (size_t i = probe_pos; i < end; ++i) {
        const uint32_t k = config.probe_order[i];
        if (!offered(k)) continue;
        for (uint32_t p = 0; p < planes; ++p) {
          const bool probed =
              config.probe_planes.empty() ||
              std::find(config.probe_planes.begin(), config.probe_planes.end(), p) !=
                  config.probe_planes.end();
          if (probed && lists[p * stride + k].pooled) ids.push_back(p * stride + k);
        }
      }
      probe_pos = end;
      probe_batch *= 2;
      probing = probe_pos < probe_end;
      length = probe_round < config.probe_lengths.size()
                   ? config.probe_lengths[probe_round]
                   : last_probe_length;
      ++probe_round;
    } else {
      if (heads.empty() && probe_round > 0) {
        out.kind = MergeOutcome::Kind::kNoCandidate;
        return out;
      }
      probing = false;
      // Every list whose bound is below `limit` is in the way.
      double limit = 0.0;
      if (!heads.empty()) {
        const double target = heads.top().length;
        limit = target;
        length = LevelLengthFor(target, base, config.magnitude);
      } else {
        length = std::max({base + 4.0 * (lowest - base), lowest + 4.0 * slack(lowest),
                           last_probe_length});
        limit = length;
      }
      while (!bounds.empty() && bounds.top().bound < limit) {
        const Bound b = bounds.top();
        bounds.pop();
        const List& l = lists[b.list];
        if (l.version != b.version || l.next != l.known.size()) continue;
        ids.push_back(b.list);
      }
      if (unmapped_left > 0 && unmapped_bound < limit) {
        const bool all_straight =
            std::all_of(config.straight_clear.begin(), config.straight_clear.end(),
                        [](uint8_t c) { return c != 0; });
        if (all_straight && source->LevelIsEmpty(length)) {
          // Every unmapped slice would be clear on [0, 1]: no candidate
          // below rho_e (ST is shorter), so AnalyseSlice's bound, without
          // mapping.
          const double inside = length - slack(length);
          unmapped_bound = inside - slack(inside);
        } else {
          for (size_t id : unmapped) {
            List& l = lists[id];
            if (!l.pooled) continue;
            // A bound found without mapping may already clear the limit (an
            // unbounded limit maps everything: the full CPS is wanted then).
            const double bound =
                limit == kUnbounded
                    ? unmapped_bound
                    : std::max(unmapped_bound,
                               source->SliceLowerBound({plane_of(id), slice_of(id)},
                                                       length, limit));
            if (bound >= limit) {
              l.pooled = false;
              --unmapped_left;
              l.bound = bound;
              ++l.version;
              publish(id);
            } else {
              ids.push_back(id);
            }
          }
        }
      }
    }
    if (ids.empty()) continue;
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    RETURN_IF_ERROR(map_lists(length, ids));
  }
}

}  // namespace parapath
